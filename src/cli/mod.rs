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

/// The reward learner, as chosen on the command line.
#[derive(Debug, Clone, Copy, Default, clap::ValueEnum)]
pub(crate) enum LearnerArg {
    /// The paper's: plain LSPI to its iteration cap.
    #[default]
    Lspi,
    /// Plain LSPI where it settles within 30 iterations; elsewhere its early, most
    /// self-consistent iterate, a far steadier function of the rewards (docs/learner.md).
    LspiEarly,
}

impl From<LearnerArg> for rewardlab::math::RewardLearner {
    fn from(a: LearnerArg) -> Self {
        match a {
            LearnerArg::Lspi => rewardlab::math::RewardLearner::Lspi,
            LearnerArg::LspiEarly => rewardlab::math::RewardLearner::LspiEarly,
        }
    }
}

/// The error of a failed write to standard output.
pub(crate) fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::anyhow!("cannot write the results to standard output: {e}")
}

/// A results file named on the command line: created before the work (so a bad path is found
/// at once, not after it), and every failed write reported with its name.
pub(crate) struct OutputFile {
    path: std::path::PathBuf,
    file: std::io::BufWriter<std::fs::File>,
}

impl OutputFile {
    /// Creates (or truncates) the file.
    pub(crate) fn create(path: &std::path::Path) -> anyhow::Result<OutputFile> {
        use anyhow::Context as _;
        let file = std::fs::File::create(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            file: std::io::BufWriter::new(file),
        })
    }

    /// Writes the contents and flushes them to the file.
    pub(crate) fn write(
        mut self,
        contents: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
    ) -> anyhow::Result<()> {
        use anyhow::Context as _;
        use std::io::Write as _;
        contents(&mut self.file)
            .and_then(|()| self.file.flush())
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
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

pub mod analyze;
pub mod bench;
pub mod calibrate;
pub mod design;
pub mod diagnose;
pub mod enroll;
pub mod eval;
pub mod robot;
pub mod run;
pub mod simulate;
