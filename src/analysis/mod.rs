//! The experimenter's analysis: the paper's results table from the records, its statistics,
//! and its figures.

pub mod stats;
