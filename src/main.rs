//! The `rewardlab` command: parses the command line and hands off to a subcommand.

use std::io::{self, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

/// Runs the "Training People to Reward Robots" study and its analysis.
#[derive(Debug, Parser)]
#[command(name = "rewardlab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Learn from rated pairs and measure the result: JSON or JSON Lines in, JSON Lines out.
    Eval {
        /// The input file, or `-` for standard input.
        #[arg(default_value = "-")]
        input: PathBuf,
    },
    /// Measure the speed figures quoted in the README (medians; build with --release).
    Bench,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Eval { input }) => eval(&input),
        Some(Command::Bench) => bench(),
        None => eval_demo(),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("rewardlab: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn eval(input: &PathBuf) -> anyhow::Result<ExitCode> {
    let text = if input.as_os_str() == "-" {
        let mut s = String::new();
        io::stdin()
            .read_to_string(&mut s)
            .context("could not read standard input (is it UTF-8 JSON?)")?;
        s
    } else {
        std::fs::read_to_string(input).with_context(|| {
            format!(
                "could not read {}: check the path and permissions",
                input.display()
            )
        })?
    };
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let errors = rewardlab::eval::run(&text, &mut out)?;
    out.flush()?;
    for e in &errors {
        eprintln!("rewardlab eval: {}: {e}", input.display());
    }
    Ok(if errors.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

fn bench() -> anyhow::Result<ExitCode> {
    if cfg!(debug_assertions) {
        eprintln!("rewardlab bench: this is a debug build; run `cargo run --release -- bench`");
    }
    for f in rewardlab::bench::core_figures() {
        let verdict = if f.median <= f.goal {
            "ok"
        } else {
            "SLOWER THAN GOAL"
        };
        println!(
            "{:<75} median {:>12.3?} over {:>5} runs (goal ≤ {:?}: {verdict})",
            f.name, f.median, f.samples, f.goal
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn eval_demo() -> anyhow::Result<ExitCode> {
    let demo = r#"{"skill": "S1", "pairs": [
        {"state": [50, 50], "action": [-20, -20]}, {"state": [-40, 30], "action": [10, -15]},
        {"state": [20, -60], "action": [-5, 30]}, {"state": [-10, -10], "action": [8, 2]},
        {"state": [35, 0], "action": [-30, 10]}, {"state": [0, 45], "action": [12, -40]},
        {"state": [-55, -25], "action": [25, 25]}, {"state": [60, -35], "action": [-45, 5]}]}"#;
    let mut out = io::stdout().lock();
    rewardlab::eval::run(demo, &mut out)?;
    Ok(ExitCode::SUCCESS)
}
