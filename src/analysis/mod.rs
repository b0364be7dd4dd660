//! The experimenter's analysis: the paper's results table from the records, its statistics,
//! and its figures.

pub mod beliefs;
pub mod cohort;
pub mod diagnosis;
pub mod export;
pub mod horizon;
pub mod plots;
pub mod screen;
pub mod stats;
pub mod table;
pub mod table_text;
pub(crate) mod write_error;

pub use write_error::WriteError;
