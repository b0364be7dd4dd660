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

/// How a command ended. Each way has one exit status, given in one place (`main`) and listed in
/// the README; an error of the command (a refused argument, file or record) is exit 2 as well.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    /// Everything asked for was done: exit 0.
    Done,
    /// Some inputs were refused, each named on stderr; the rest were done: exit 2.
    SomeRefused,
    /// A participant's confirmed answer could not be saved: exit 1.
    SaveFailed,
}

/// Comma-separated finite numbers (`200,0`), or `None` if any is not one.
pub(crate) fn numbers(s: &str) -> Option<Vec<f64>> {
    s.split(',')
        .map(|v| v.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

/// The error of a failed write to standard output.
pub(crate) fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::anyhow!("cannot write the results to standard output: {e}")
}

/// A results file named on the command line: started before the work (so a bad path is found
/// at once, not after it), written whole into a temporary file and renamed into place (a link at
/// the name is replaced, never written through; a FIFO or a folder there is refused), and every
/// failed write reported with its name.
pub(crate) struct OutputFile {
    path: std::path::PathBuf,
    pending: rewardlab::Pending,
}

impl OutputFile {
    /// Starts the file (a regular file already at the name is replaced when it is written).
    pub(crate) fn create(path: &std::path::Path) -> anyhow::Result<OutputFile> {
        use rewardlab::{Existing, output_place, temporary_name};
        let cannot =
            |e: rewardlab::ReadError| anyhow::anyhow!("cannot write {}: {e}", printable_path(path));
        let (folder, name) = output_place(path).map_err(cannot)?;
        let pending = folder
            .begin(&name, &temporary_name(&name), Existing::Replace)
            .map_err(cannot)?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            pending,
        })
    }

    /// Writes the contents and puts the file in place.
    pub(crate) fn write(
        mut self,
        contents: impl FnOnce(&mut std::io::BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
    ) -> anyhow::Result<()> {
        use std::io::Write as _;
        let cannot = |e: &dyn std::fmt::Display| {
            anyhow::anyhow!("cannot write {}: {e}", printable_path(&self.path))
        };
        let mut out = std::io::BufWriter::new(self.pending.file());
        contents(&mut out)
            .and_then(|()| out.flush())
            .map_err(|e| cannot(&e))?;
        drop(out);
        self.pending.commit().map_err(|e| cannot(&e))
    }
}

/// Whether standard output is a terminal with a UTF-8 locale (where the typographic minus sign
/// and other symbols show as themselves).
pub(crate) fn utf8_terminal() -> bool {
    use std::io::IsTerminal as _;
    let locale = ["LC_ALL", "LC_CTYPE", "LANG"]
        .iter()
        .find_map(|k| std::env::var(k).ok().filter(|v| !v.is_empty()))
        .unwrap_or_default()
        .to_ascii_lowercase();
    std::io::stdout().is_terminal() && (locale.contains("utf-8") || locale.contains("utf8"))
}

/// A path from the command line, escaped for printing.
pub(crate) fn printable_path(path: &std::path::Path) -> String {
    rewardlab::printable(&path.display().to_string()).into_owned()
}

/// One JSON value per line.
pub(crate) fn json_line(
    out: &mut impl std::io::Write,
    value: &impl serde::Serialize,
) -> std::io::Result<()> {
    serde_json::to_writer(&mut *out, value)?;
    out.write_all(b"\n")
}

/// A progress bar on stderr for a long run, drawn only when stderr is a terminal (scripts and
/// logs get nothing), at most a few times a second (cheap over SSH).
pub(crate) fn progress(total: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total),
        indicatif::ProgressDrawTarget::stderr_with_hz(4),
    );
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{what} {{bar:40}} {{pos}}/{{len}} ({{eta}} left)"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

pub mod allocation;
pub mod analyze;
pub mod bench;
pub mod calibrate;
pub mod design;
pub mod diagnose;
pub mod enroll;
pub mod eval;
pub mod export;
pub mod mark;
pub mod monitor;
pub mod protocol;
pub mod robot;
pub mod run;
pub mod simulate;
pub mod terminal;

/// Standard output must be open before an hour of computation goes to it (`eval >&-` would
/// otherwise lose every result).
pub(crate) fn check_stdout() -> anyhow::Result<()> {
    if stdout_was_closed() {
        anyhow::bail!("standard output is closed: give it a file or a pipe (`> results.txt`)");
    }
    Ok(())
}

/// Whether the program was started with standard output closed. Rust's runtime puts
/// `/dev/null` in place of a closed standard stream, opened read-write; a shell's `> /dev/null`
/// opens it write-only. So `/dev/null` read-write on descriptor 1 means it was closed.
#[cfg(target_os = "linux")]
fn stdout_was_closed() -> bool {
    use std::os::fd::AsFd;
    use std::os::unix::fs::MetadataExt;
    let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() else {
        return true;
    };
    let (Ok(out), Ok(null)) = (
        std::fs::File::from(fd).metadata(),
        std::fs::metadata("/dev/null"),
    ) else {
        return false;
    };
    if out.rdev() != null.rdev() || out.dev() != null.dev() || out.ino() != null.ino() {
        return false;
    }
    // fdinfo's flags are octal; the access mode is the low two bits (2 = read-write).
    std::fs::read_to_string("/proc/self/fdinfo/1")
        .ok()
        .and_then(|info| {
            let flags = info.lines().find_map(|l| l.strip_prefix("flags:"))?;
            u32::from_str_radix(flags.trim(), 8).ok()
        })
        .is_some_and(|flags| flags & 3 == 2)
}

#[cfg(not(target_os = "linux"))]
fn stdout_was_closed() -> bool {
    false
}
