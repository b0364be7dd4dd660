//! The subcommands behind `main.rs`'s command line: each parses nothing itself and reports its
//! errors as `anyhow` errors for `main` to print.

/// A line for the person at the terminal (stderr). A closed or full stderr (a dropped SSH
/// connection, `2>/dev/full`) must not turn a message into a panic, so a failed write is dropped.
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

/// Results on stdout; a failed write (a closed pipe, a full disk) is an error of the command.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($t)*).map_err($crate::cli::stdout_error)?
    }};
}

/// [`out!`] with a newline.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($t)*).map_err($crate::cli::stdout_error)?
    }};
}

/// The error of a failed write to standard output.
pub(crate) fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::anyhow!("cannot write the results to standard output: {e}")
}

pub mod analyze;
pub mod bench;
pub mod design;
pub mod diagnose;
pub mod eval;
pub mod robot;
pub mod run;
pub mod simulate;
