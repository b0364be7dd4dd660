//! `rewardlab calibrate`: fits the simulated teachers to published results and reports how
//! close they come (docs/simulation.md, "Calibrating the teachers").

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use rewardlab::simulate::{
    CalibrationReport as Report, Study, Targets, cohort_seeds, fit_population, measure_population,
};
use std::io::Write as _;

use super::{OutputFile, Status, json_line};

#[derive(Debug, Args)]
pub(crate) struct CalibrateArgs {
    /// Results to fit: `paper` (the default: the paper's table and Fig. 7's crossovers),
    /// `paper-table` (the table alone), or a file (JSON, the format of the built-in paper's; see
    /// docs/simulation.md).
    #[arg(long, value_name = "paper|paper-table|FILE")]
    pub(crate) targets: Option<PathBuf>,
    /// The reward learner the simulated sessions run.
    #[arg(long, value_enum, default_value = "lspi")]
    pub(crate) learner: rewardlab::math::RewardLearner,
    /// Simulated cohorts (of the targets' size) behind each population's score.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub(crate) cohorts: u32,
    /// Populations to evaluate at most.
    #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) evaluations: u32,
    /// Fresh cohorts the fitted population is reported on (not those it was fitted on).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub(crate) check_cohorts: u32,
    /// Seed of the cohorts.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// The population to start from: `hand` (the default), `paper`, `paper-v1`, or a population
    /// file.
    #[arg(long, value_name = "paper|paper-v1|hand|FILE", default_value = "hand")]
    pub(crate) start: String,
    /// Where to write the fitted population (for `--teachers FILE`).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: PathBuf,
    /// Write the report as JSON.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write the fitted population's Fig. 7 (`horizon_<skill>.svg`, both teaching modes, mean ±
    /// s.d. over the fresh cohorts' guided participants) into this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) svg: Option<PathBuf>,
    /// With --svg: the figures as PNG too.
    #[arg(long, requires = "svg")]
    pub(crate) png: bool,
}

/// The report's JSON: what was fitted, how, and how close it came.
#[derive(serde::Serialize)]
struct ReportFile<'a> {
    learner: &'static str,
    seed: u64,
    fitted_on_cohorts: u32,
    evaluations: usize,
    loss: f64,
    start_loss: f64,
    /// How the particle swarm and Nelder–Mead ended, as argmin says.
    global_search_end: String,
    polish_end: String,
    unmatched: Vec<String>,
    population: &'a rewardlab::simulate::Population,
    #[serde(flatten)]
    report: &'a Report,
}

pub(crate) fn calibrate(args: &CalibrateArgs) -> anyhow::Result<Status> {
    // A name is matched whole; any other path (one that is not UTF-8 included) is a file.
    let targets = match args.targets.as_deref() {
        None => Targets::paper(),
        Some(p) if p.to_str() == Some("paper") => Targets::paper(),
        Some(p) if p.to_str() == Some("paper-table") => Targets::paper_table(),
        Some(path) => {
            let text = rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES)
                .with_context(|| format!("cannot read the targets file {}", path.display()))?;
            Targets::parse(&text)
                .map_err(|e| anyhow::anyhow!("targets file {}: {e}", path.display()))?
        }
    };
    let start = super::simulate::population(&args.start)?;
    // Both files are created before the work, so that a bad path is found at once.
    let out = OutputFile::create(&args.out)?;
    let json = args.json.as_deref().map(OutputFile::create).transpose()?;
    let learner = args.learner;
    let study = Study::built_in(learner);
    let bar = super::progress(u64::from(args.evaluations), "populations evaluated");
    let fit = fit_population(
        &study,
        &targets,
        start,
        args.cohorts as usize,
        args.evaluations as usize,
        args.seed,
        &|| bar.inc(1),
    );
    bar.finish_and_clear();
    let check = cohort_seeds(!args.seed, args.check_cohorts as usize);
    let report = Report::new(
        &targets,
        &measure_population(&study, &targets, fit.population, &check),
    );
    outln!(
        "fitted ({}, {} cohorts, {} populations): loss {:.3}, at the start {:.3}\n",
        learner.name(),
        args.cohorts,
        fit.evaluations,
        fit.loss,
        fit.start_loss
    );
    outln!(
        "the particle swarm ended: {}\nNelder–Mead ended: {}\n",
        fit.global_end,
        fit.polish_end
    );
    out!("{}", rewardlab::printable(&report.text()));
    let unmatched = report.unmatched();
    if !unmatched.is_empty() {
        outln!("\nnot matched by the fitted population (docs/simulation.md):");
        for u in &unmatched {
            outln!("  {}", rewardlab::printable(u));
        }
    }
    out.write(|f| {
        serde_json::to_writer_pretty(&mut *f, &fit.population)?;
        f.write_all(b"\n")
    })?;
    if let Some(json) = json {
        json.write(|f| {
            json_line(
                f,
                &ReportFile {
                    learner: learner.name(),
                    seed: args.seed,
                    fitted_on_cohorts: args.cohorts,
                    evaluations: fit.evaluations,
                    loss: fit.loss,
                    start_loss: fit.start_loss,
                    global_search_end: fit.global_end.to_string(),
                    polish_end: fit.polish_end.to_string(),
                    unmatched,
                    population: &fit.population,
                    report: &report,
                },
            )
        })?;
    }
    if let Some(dir) = &args.svg {
        let mut files =
            rewardlab::analysis::horizon_svg(&report.horizons, &report.horizon_crossovers(), dir)?;
        if args.png {
            let pngs = rewardlab::analysis::png_beside(dir, &files)?;
            files.extend(pngs);
        }
        note!(
            "rewardlab calibrate: {} figures in {}",
            files.len(),
            dir.display()
        );
    }
    note!(
        "rewardlab calibrate: the fitted population is in {} (use it with --teachers {})",
        args.out.display(),
        args.out.display()
    );
    Ok(Status::Done)
}
