//! The study: protocols as data, the participant's session as a state machine, its record, and
//! where records are stored. Knows nothing of screens or hardware.

pub mod audit;
mod check;
mod drive;
mod engine;
pub mod enrolment;
pub mod open;
pub mod outcome;
mod phase_id;
pub mod protocol;
pub mod record;
pub mod store;

pub use check::{RecordError, check};
pub use drive::{Teacher, run_session};
pub use engine::{Effect, Input, Session, Slide, Stage};
pub use phase_id::PhaseId;
pub use protocol::{Group, Protocol};
pub use record::Record;
pub use store::Store;
