//! rewardlab: runs the study of "Training People to Reward Robots" — participants reward a
//! robot arm's state–action pairs, the robot learns with LSPI, machine teaching guides them.

// The library names itself as its users do, so that a test helper kept under `tests/` (the
// careful participant of `tests/common/drive.rs`) serves its unit tests too.
extern crate self as rewardlab;

// The library's surface is the eight areas below, each of which keeps its own modules private
// behind a list of what it offers, and the few utilities re-exported here that the command
// line's own I/O needs. Nothing else is public; `unnameable_types` (Cargo.toml) holds the lists
// complete and `tests/architecture.rs` holds them to this shape.
pub mod analysis;
pub mod eval;
pub mod math;
pub mod monitor;
pub mod robot;
pub mod simulate;
pub mod study;
pub mod tui;

mod folder;
mod lock_holder;
mod parallel;
mod safe_file;
mod text;

pub use folder::{Existing, Folder, Pending, Stamp, output_place, temporary_name, write_output};
pub use safe_file::{MAX_INPUT_BYTES, ReadError, open_regular, read_text};
pub use text::{QUOTE_CHARS, minus_signs, printable, quoted};
