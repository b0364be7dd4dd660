//! The `rewardlab` command: parses the command line and hands off to a subcommand.

#[macro_use]
mod cli;

use std::io;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cli::Status;
use cli::allocation::{AllocationCommand, allocation};
use cli::analyze::{AnalyzeArgs, analyze};
use cli::bench::bench;
use cli::calibrate::{CalibrateArgs, calibrate};
use cli::design::{DesignArgs, design};
use cli::diagnose::{DiagnoseArgs, diagnose};
use cli::enroll::{EnrollArgs, enroll};
use cli::eval::eval;
use cli::export::{ExportArgs, export};
use cli::mark::{MarkArgs, mark};
use cli::monitor::{WatchArgs, monitor, status};
use cli::protocol::{ProtocolCommand, protocol};
use cli::robot::{RobotCommand, robot_check};
use cli::run::{RunArgs, run};
use cli::simulate::{PowerArgs, SimulateArgs, power, simulate};

/// Runs the "Training People to Reward Robots" study and its analysis. Without a subcommand it
/// runs a participant's session on the defaults (`rewardlab run`).
#[derive(Debug, Parser)]
#[command(
    name = "rewardlab",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a subcommand: `run`'s options, on their defaults unless given.
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a participant's session (the default).
    Run(RunArgs),
    /// Learn from rated pairs and measure the result: JSON or JSON Lines in, JSON Lines out.
    Eval {
        /// The input file, or `-` for standard input.
        #[arg(default_value = "-")]
        input: PathBuf,
        /// The reward learner.
        #[arg(long, value_enum, default_value = "lspi")]
        learner: rewardlab::math::RewardLearner,
    },
    /// The paper's results table, statistics and figures from the session records.
    Analyze(AnalyzeArgs),
    /// Every record as tidy CSV tables with a Frictionless Data Package codebook.
    Export(ExportArgs),
    /// Machine teaching for the pairs: the set that amplifies reward errors least.
    Design(DesignArgs),
    /// What each participant believes about the reward: the teacher model fitted per phase.
    Diagnose(DiagnoseArgs),
    /// Simulated teachers through the whole protocol: one real record per participant.
    Simulate(SimulateArgs),
    /// Power analysis: how often each test comes out significant, per cohort size.
    Power(PowerArgs),
    /// Fit the simulated teachers to published results (the paper's by default) and report.
    Calibrate(CalibrateArgs),
    /// The live view of a running study: who is where, answers, times, flags, the balance.
    Monitor(WatchArgs),
    /// The monitor's view printed once (text, or JSON with --json), with the participant flow.
    Status(WatchArgs),
    /// Mark a participant withdrawn: never reopened, left out of the analysis, answers kept.
    Withdraw(MarkArgs),
    /// Exclude a participant's record from the analysis (with the reason), answers kept.
    Exclude(MarkArgs),
    /// The allocation log: `repair` brings it back into agreement with the records.
    #[command(subcommand)]
    Allocation(AllocationCommand),
    /// Issue participant IDs that cannot be guessed, for `run --enrolled`.
    Enroll(EnrollArgs),
    /// Measure the speed figures of docs/measured-figures.md (medians; build with --release).
    Bench(cli::bench::BenchArgs),
    /// Protocols: print a built-in one to start from, or check a file and list its order.
    #[command(subcommand)]
    Protocol(ProtocolCommand),
    /// The uArm Swift Pro: list serial ports, or check an arm before a session.
    #[command(subcommand)]
    Robot(RobotCommand),
}

fn main() -> ExitCode {
    // A file grown past `ulimit -f` raises SIGXFSZ, whose default kills the process without a
    // word: with a handler instead, the write fails with EFBIG and is reported like any failed
    // save (the handler only sets a flag nobody reads).
    let _ = signal_hook::flag::register(
        signal_hook::consts::SIGXFSZ,
        std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)),
    );
    let cli = Cli::parse();
    // A command whose results go to standard output refuses to start with it closed (`>&-`):
    // its results would go nowhere while it said it had succeeded.
    let prints_results = matches!(
        cli.command,
        Some(
            Command::Eval { .. }
                | Command::Analyze(_)
                | Command::Diagnose(_)
                | Command::Design(_)
                | Command::Power(_)
                | Command::Calibrate(_)
                | Command::Bench(_)
                | Command::Robot(_)
                | Command::Protocol(_)
                | Command::Status(_)
                | Command::Allocation(_)
        )
    );
    if prints_results && let Err(e) = cli::check_stdout() {
        return exit_code(Err(e));
    }
    let result = match cli.command {
        Some(Command::Eval { input, learner }) => eval(&input, learner),
        Some(Command::Bench(args)) => bench(&args),
        Some(Command::Analyze(args)) => analyze(&args),
        Some(Command::Export(args)) => export(&args),
        Some(Command::Simulate(args)) => simulate(&args),
        Some(Command::Diagnose(args)) => diagnose(&args),
        Some(Command::Design(args)) => design(&args),
        Some(Command::Power(args)) => power(&args),
        Some(Command::Calibrate(args)) => calibrate(&args),
        Some(Command::Enroll(args)) => enroll(&args),
        Some(Command::Monitor(args)) => monitor(&args),
        Some(Command::Status(args)) => status(&args),
        Some(Command::Withdraw(args)) => mark(&args, rewardlab::study::MarkKind::Withdrawn),
        Some(Command::Exclude(args)) => mark(&args, rewardlab::study::MarkKind::Excluded),
        Some(Command::Run(args)) => run(args),
        Some(Command::Protocol(command)) => protocol(&command),
        Some(Command::Allocation(command)) => allocation(&command),
        Some(Command::Robot(RobotCommand::List)) => {
            rewardlab::robot::list_ports(&mut io::stdout().lock())
                .map(|_| Status::Done)
                .map_err(anyhow::Error::from)
        }
        Some(Command::Robot(RobotCommand::Check { port, calibration })) => {
            robot_check(&port, &calibration)
        }
        None => run(cli.run),
    };
    exit_code(result)
}

/// The one place where a way of ending becomes an exit status (the README's list).
fn exit_code(result: anyhow::Result<Status>) -> ExitCode {
    match result {
        Ok(Status::Done) => ExitCode::SUCCESS,
        Ok(Status::SaveFailed) => ExitCode::from(1),
        Ok(Status::SomeRefused) => ExitCode::from(2),
        Err(e) => {
            // Errors quote paths, records and ports: nothing from outside may drive the terminal.
            note!("rewardlab: {}", rewardlab::printable(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}
