//! The subcommands behind `main.rs`'s command line: each parses nothing itself and reports its
//! errors as `anyhow` errors for `main` to print.

pub mod analyze;
pub mod bench;
pub mod design;
pub mod diagnose;
pub mod eval;
pub mod robot;
pub mod run;
pub mod simulate;
