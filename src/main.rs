//! The `rewardlab` command: parses the command line and hands off to a subcommand.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context as _, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::{event, execute};
use rewardlab::robot::Robot;
use rewardlab::robot::calibration::Calibration;
use rewardlab::robot::sim::SimRobot;
use rewardlab::robot::uarm::{Timeouts, Uarm, open_port};
use rewardlab::simulate::teacher::Population;
use rewardlab::study::{Group, Protocol, Store};
use rewardlab::tui::app::{self, Context, Events, Exit, ScriptEvents, TerminalEvents};
use rewardlab::tui::update::{Model, Screen};

/// Runs the "Training People to Reward Robots" study and its analysis. Without a subcommand it
/// runs a participant's session on the defaults (`rewardlab run`).
#[derive(Debug, Parser)]
#[command(name = "rewardlab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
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
    },
    /// The paper's results table, statistics and figures from the session records.
    Analyze(AnalyzeArgs),
    /// Simulated teachers through the whole protocol: one real record per participant.
    Simulate(SimulateArgs),
    /// Power analysis: how often each test comes out significant, per cohort size.
    Power(PowerArgs),
    /// Measure the speed figures quoted in the README (medians; build with --release).
    Bench,
    /// The uArm Swift Pro: list serial ports, or check an arm before a session.
    #[command(subcommand)]
    Robot(RobotCommand),
}

#[derive(Debug, Args)]
struct AnalyzeArgs {
    /// The folder of session records.
    #[arg(default_value = "sessions")]
    dir: PathBuf,
    /// The protocol the records must have run (built-in name or file).
    #[arg(long, default_value = "rewards")]
    protocol: String,
    /// Print the table as plain text only (for scripts).
    #[arg(long)]
    plain: bool,
    /// Write every number of the table, with the values behind it, as JSON Lines.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write tidy CSV tables (participants.csv, demos.csv) into this folder.
    #[arg(long, value_name = "DIR")]
    csv: Option<PathBuf>,
    /// Write the figures (box plots, per-participant trajectories) as SVG into this folder.
    #[arg(long, value_name = "DIR")]
    svg: Option<PathBuf>,
}

#[derive(Debug, Args)]
struct SimulateArgs {
    /// Participants per group.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    per_group: u32,
    /// Seed of the teachers' draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A built-in protocol (`rewards`) or a protocol file.
    #[arg(long, default_value = "rewards")]
    protocol: String,
    /// A teacher population file (JSON; see README, "Simulated teachers").
    #[arg(long, value_name = "FILE")]
    teachers: Option<PathBuf>,
    /// Where to write the records (refuses to overwrite existing records).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

#[derive(Debug, Args)]
struct PowerArgs {
    /// Cohort sizes per group, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "5,10,15,20,30")]
    per_group: Vec<u32>,
    /// Simulated studies per cohort size.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    cohorts: u32,
    /// Significance level.
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A built-in protocol (`rewards`) or a protocol file.
    #[arg(long, default_value = "rewards")]
    protocol: String,
    /// A teacher population file (JSON).
    #[arg(long, value_name = "FILE")]
    teachers: Option<PathBuf>,
    /// Write the power table as JSON Lines.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write the power curves as SVG.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
}

#[derive(Debug, Subcommand)]
enum RobotCommand {
    /// List serial ports, marking the Swift Pro's (USB 2341:0042).
    List,
    /// Connect, report device, firmware and power, check reach, trace the workspace's border.
    Check {
        /// The arm's serial port, e.g. /dev/ttyACM0.
        #[arg(long)]
        port: String,
        #[command(flatten)]
        calibration: CalibrationArgs,
    },
}

/// Where the workspace sits in the arm's frame.
#[derive(Debug, Args, Default, Clone)]
struct CalibrationArgs {
    /// A JSON calibration file: {"centre": [200, 0], "z": 100, "up": [1, 0], "right": [0, -1], "speed": 200}.
    #[arg(long, value_name = "FILE")]
    uarm_calibration: Option<PathBuf>,
    /// Robot X,Y of the workspace centre, mm (default 200,0).
    #[arg(long, value_name = "X,Y")]
    uarm_centre: Option<String>,
    /// Working height Z, mm (default 100).
    #[arg(long, value_name = "MM")]
    uarm_z: Option<f64>,
    /// Feed rate F of the moves (default 200).
    #[arg(long, value_name = "F")]
    uarm_speed: Option<f64>,
}

impl CalibrationArgs {
    fn build(&self) -> anyhow::Result<Calibration> {
        let mut c = match &self.uarm_calibration {
            Some(path) => {
                let text = std::fs::read_to_string(path).with_context(|| {
                    format!("cannot read the calibration file {}", path.display())
                })?;
                serde_json::from_str(&text)
                    .with_context(|| format!("calibration file {}", path.display()))?
            }
            None => Calibration::default(),
        };
        if let Some(centre) = &self.uarm_centre {
            let parts: Vec<f64> = centre
                .split(',')
                .map(|v| v.trim().parse())
                .collect::<Result<_, _>>()
                .ok()
                .filter(|v: &Vec<f64>| v.len() == 2)
                .with_context(|| {
                    format!("--uarm-centre {centre:?}: give two numbers, X,Y in mm (e.g. 200,0)")
                })?;
            c.centre = [parts[0], parts[1]];
        }
        c.z = self.uarm_z.unwrap_or(c.z);
        c.speed = self.uarm_speed.unwrap_or(c.speed);
        c.validate()
            .map_err(|e| anyhow::anyhow!("calibration: {e}"))?;
        Ok(c)
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum GroupArg {
    Target,
    Control,
}

#[derive(Debug, Args, Default)]
struct RunArgs {
    /// The participant's ID (letters, digits, '-', '_'; at most 32). Asked on screen if absent.
    #[arg(long)]
    participant: Option<String>,
    /// The group; balanced automatically (block randomisation) if absent.
    #[arg(long, value_enum)]
    group: Option<GroupArg>,
    /// A built-in protocol (`rewards`) or a protocol file.
    #[arg(long)]
    protocol: Option<String>,
    /// Where session records are kept.
    #[arg(long, default_value = "sessions")]
    sessions: PathBuf,
    /// The robot: `sim` (simulated) or `uarm:PORT` (a uArm Swift Pro, e.g. uarm:/dev/ttyACM0).
    #[arg(long, default_value = "sim")]
    robot: String,
    #[command(flatten)]
    calibration: CalibrationArgs,
    /// Play keys from this file instead of the keyboard (see README, "Scripted input").
    #[arg(long)]
    keys: Option<PathBuf>,
    /// Draw nothing: render into memory, finish animations at once, exit when the script ends.
    #[arg(long, requires = "keys")]
    headless: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Eval { input }) => eval(&input),
        Some(Command::Bench) => bench(),
        Some(Command::Analyze(args)) => analyze(&args),
        Some(Command::Simulate(args)) => simulate(&args),
        Some(Command::Power(args)) => power(&args),
        Some(Command::Run(args)) => run(args),
        Some(Command::Robot(RobotCommand::List)) => {
            rewardlab::robot::check::list(&mut io::stdout().lock())
                .map(|_| ExitCode::SUCCESS)
                .map_err(anyhow::Error::from)
        }
        Some(Command::Robot(RobotCommand::Check { port, calibration })) => {
            robot_check(&port, &calibration)
        }
        None => run(RunArgs {
            sessions: PathBuf::from("sessions"),
            robot: "sim".into(),
            ..RunArgs::default()
        }),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("rewardlab: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let protocol = match &args.protocol {
        Some(p) => Protocol::load(p).map_err(anyhow::Error::msg)?,
        None => Protocol::default_protocol(),
    };
    let store = Store::open(&args.sessions)?;
    let robot = make_robot(&args.robot, &args.calibration)?;
    let events: Box<dyn Events> = match &args.keys {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read the keys file {}", path.display()))?;
            let events = rewardlab::tui::script::parse(&text)
                .map_err(|e| anyhow::anyhow!("keys file {}: {e}", path.display()))?;
            Box::new(ScriptEvents::new(events))
        }
        None => Box::new(TerminalEvents),
    };
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
        signal_hook::consts::SIGINT,
    ] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("cannot watch for signals")?;
    }
    let group = args.group.map(|g| match g {
        GroupArg::Target => Group::Target,
        GroupArg::Control => Group::Control,
    });
    let protocol_given = args.protocol.is_some();
    let mut ctx = Context::new(
        store,
        protocol,
        protocol_given,
        group,
        robot,
        args.headless,
        stop,
    );
    let color = std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let mut model = Model::new(
        Screen::IdEntry {
            text: String::new(),
            error: None,
        },
        color,
        args.headless,
    );
    if let Some(id) = &args.participant {
        app::open_given(&mut ctx, id, &mut model).map_err(anyhow::Error::msg)?;
    }
    let mut events = events;
    let exit = if args.headless {
        let mut terminal = Terminal::new(TestBackend::new(80, 24))?;
        app::run(&mut terminal, events.as_mut(), &mut ctx, &mut model)?
    } else {
        interactive(events.as_mut(), &mut ctx, &mut model)?
    };
    report(&ctx, &model, &exit);
    Ok(if ctx.save_error.is_some() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Runs on the real terminal, which is restored on every way out: return, error, or panic
/// (ratatui's panic hook).
fn interactive(
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
) -> anyhow::Result<Exit> {
    watchdog(Arc::clone(&ctx.stop));
    let mut terminal = ratatui::try_init().context("cannot open the terminal")?;
    // Mouse reporting is optional: a terminal without it still works with the keys.
    let _ = execute!(io::stdout(), event::EnableMouseCapture);
    let result = app::run(&mut terminal, events, ctx, model);
    let _ = execute!(io::stdout(), event::DisableMouseCapture);
    ratatui::restore();
    Ok(result?)
}

/// Makes sure a signal ends the program. The loop notices the signal within half a second and
/// leaves cleanly; but when the terminal has gone away (a dropped SSH connection), crossterm's
/// read can spin on end-of-file and never return to the loop, so after a grace period this
/// thread restores what it can and exits. Every confirmed reward is already on disk, and a save
/// cut short leaves the previous whole record (the store's rename protocol).
fn watchdog(stop: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        while !stop.load(std::sync::atomic::Ordering::Relaxed) {
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        std::thread::sleep(std::time::Duration::from_millis(1500));
        let _ = execute!(io::stdout(), event::DisableMouseCapture);
        ratatui::restore();
        eprintln!("rewardlab: stopped by a signal; every confirmed reward is saved");
        std::process::exit(0);
    });
}

fn report(ctx: &Context, model: &Model, exit: &Exit) {
    if let Some(e) = &ctx.save_error {
        eprintln!("rewardlab: the last save failed: {e}");
    }
    if let Some(s) = model.session() {
        let r = s.record();
        let done = r.phases.iter().filter(|p| p.result.is_some()).count();
        let path = ctx.store.path(&r.participant);
        let why = match exit {
            Exit::Signal => " (stopped by a signal)",
            _ => "",
        };
        eprintln!(
            "rewardlab: participant {} ({} group): {done} of {} parts done, saved in {}{why}",
            r.participant,
            r.group.name(),
            r.phases.len(),
            path.display()
        );
    }
}

/// `sim`, or `uarm:PORT`: connected, powered and checked for reach before anyone starts.
fn make_robot(spec: &str, calibration: &CalibrationArgs) -> anyhow::Result<Box<dyn Robot>> {
    if spec == "sim" {
        return Ok(Box::new(SimRobot::default()));
    }
    let Some(port) = spec.strip_prefix("uarm:").filter(|p| !p.is_empty()) else {
        bail!(
            "unknown robot `{spec}`: use `sim` or `uarm:PORT` (e.g. uarm:/dev/ttyACM0; `rewardlab robot list` shows the ports)"
        );
    };
    let calibration = calibration.build()?;
    let link = open_port(port)?;
    let mut arm = Uarm::connect(link, port, calibration, Timeouts::default())?;
    arm.check_reach()?;
    Ok(Box::new(arm))
}

fn robot_check(port: &str, calibration: &CalibrationArgs) -> anyhow::Result<ExitCode> {
    let calibration = calibration.build()?;
    rewardlab::robot::check::check(port, calibration, &mut io::stdout().lock())?;
    Ok(ExitCode::SUCCESS)
}

fn analyze(args: &AnalyzeArgs) -> anyhow::Result<ExitCode> {
    use rewardlab::analysis::{cohort, export, plots, screen, table};
    let protocol = Protocol::load(&args.protocol).map_err(anyhow::Error::msg)?;
    let cohort = cohort::load(&args.dir, &protocol).map_err(anyhow::Error::msg)?;
    for (path, why) in &cohort.excluded {
        eprintln!("rewardlab analyze: left out {}: {why}", path.display());
    }
    let lines = table::table(&cohort);
    if args.plain {
        print!("{}", table::plain(&lines));
    } else {
        let width = ratatui::crossterm::terminal::size().map_or(100, |(w, _)| w);
        print!("{}", screen::render(&cohort, &lines, width));
    }
    if let Some(path) = &args.json {
        let mut file = io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot write {}", path.display()))?,
        );
        export::json_lines(&lines, &mut file)?;
        file.flush()?;
    }
    if let Some(dir) = &args.csv {
        export::csv(&cohort, dir).map_err(anyhow::Error::msg)?;
    }
    if let Some(dir) = &args.svg {
        let files = plots::svg(&cohort, &protocol.file.skills, dir).map_err(anyhow::Error::msg)?;
        eprintln!(
            "rewardlab analyze: {} figures in {}",
            files.len(),
            dir.display()
        );
    }
    if cohort.participants.is_empty() {
        eprintln!(
            "rewardlab analyze: no complete records of protocol `{}` in {}",
            protocol.file.name,
            args.dir.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn population(file: &Option<PathBuf>) -> anyhow::Result<Population> {
    let Some(path) = file else {
        return Ok(Population::default());
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the teachers file {}", path.display()))?;
    let mut json = serde_json::Deserializer::from_str(&text);
    let p: Population = serde_path_to_error::deserialize(&mut json).map_err(|e| {
        anyhow::anyhow!(
            "teachers file {}: field `{}`: {}",
            path.display(),
            e.path(),
            e.inner()
        )
    })?;
    p.validate()
        .map_err(|e| anyhow::anyhow!("teachers file {}: {e}", path.display()))?;
    Ok(p)
}

fn simulate(args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let protocol = Protocol::load(&args.protocol).map_err(anyhow::Error::msg)?;
    let population = population(&args.teachers)?;
    let store = Store::open(&args.out)?;
    let records = rewardlab::simulate::simulate_cohort(
        &protocol,
        population,
        args.per_group as usize,
        args.seed,
    );
    if let Some(r) = records.iter().find(|r| store.path(&r.participant).exists()) {
        bail!(
            "{} already holds a record of {}: simulate into an empty folder",
            args.out.display(),
            r.participant
        );
    }
    rewardlab::simulate::save_all(&store, &records).map_err(anyhow::Error::msg)?;
    eprintln!(
        "rewardlab simulate: {} records in {}",
        records.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn power(args: &PowerArgs) -> anyhow::Result<ExitCode> {
    use rewardlab::simulate::power;
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        bail!("--alpha must be between 0 and 1 (got {})", args.alpha);
    }
    if args.per_group.contains(&0) {
        bail!("--per-group sizes must be at least 1");
    }
    let protocol = Protocol::load(&args.protocol).map_err(anyhow::Error::msg)?;
    let population = population(&args.teachers)?;
    let sizes: Vec<usize> = args.per_group.iter().map(|&n| n as usize).collect();
    let table = power::power(
        &protocol,
        population,
        &sizes,
        args.cohorts as usize,
        args.alpha,
        args.seed,
    );
    print!("{}", power::plain(&table));
    if let Some(path) = &args.json {
        let mut file = io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot write {}", path.display()))?,
        );
        power::json_lines(&table, &mut file)?;
        file.flush()?;
    }
    if let Some(path) = &args.svg {
        power::svg(&table, path).map_err(anyhow::Error::msg)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn eval(input: &Path) -> anyhow::Result<ExitCode> {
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
    // Memory first: the figure is this process's peak so far.
    let figures = rewardlab::bench::tui::memory_figure()
        .into_iter()
        .chain(rewardlab::bench::core::core_figures())
        .chain(rewardlab::bench::tui::tui_figures())
        .chain(rewardlab::bench::analysis::analysis_figures())
        .chain(rewardlab::bench::simulate::simulate_figures());
    for f in figures {
        let verdict = if f.ok() { "ok" } else { "MISSES GOAL" };
        println!(
            "{:<88} {:>11} (n={:>4}, goal ≤ {}: {verdict})",
            f.name,
            f.value.to_string(),
            f.samples,
            f.goal
        );
    }
    Ok(ExitCode::SUCCESS)
}
