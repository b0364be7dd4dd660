//! `rewardlab simulate` and `rewardlab power`: simulated cohorts and power analysis.

use super::Status;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use rewardlab::simulate::Population;
use rewardlab::study::validate_id;
use rewardlab::study::{Protocol, Store};
use rewardlab::{printable, quoted};

/// What both `simulate` and `power` draw their teachers from.
#[derive(Debug, Args)]
pub(crate) struct CohortArgs {
    /// Seed of the teachers' draws.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// A built-in protocol (`rewards`) or a protocol file.
    #[arg(long, default_value = "rewards")]
    pub(crate) protocol: String,
    /// The teacher population: `paper` (the default: fitted by `rewardlab calibrate` to the
    /// paper's table and its magnitudes), `paper-v1` (the first fit, before the habits), `hand`
    /// (the earlier hand-tuned one), or a population file (JSON; see docs/simulation.md).
    #[arg(long, value_name = "paper|paper-v1|hand|FILE", default_value = "paper")]
    pub(crate) teachers: String,
}

#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    /// Participants per group.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) per_group: u32,
    #[command(flatten)]
    pub(crate) cohort: CohortArgs,
    /// Where to write the records (refuses to overwrite existing records).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
    /// The participant IDs' prefix: IDs are PREFIX-t0001, PREFIX-c0001, … (default
    /// `sim-<protocol>`, with `-s<seed>` for a seed other than 0). Give each site's simulation
    /// its own, or its own seed, to analyse them together.
    #[arg(long, value_name = "PREFIX")]
    pub(crate) prefix: Option<String>,
    /// Write into a folder that holds records not made by `simulate` (real participants' records
    /// would then share a cohort, and a balanced assignment's count, with simulated ones).
    #[arg(long)]
    pub(crate) force: bool,
}

/// Largest cohort per group a power analysis simulates: one that fits a lab machine's memory.
const MAX_POWER_PER_GROUP: i64 = 10_000;

#[derive(Debug, Args)]
pub(crate) struct PowerArgs {
    /// Cohort sizes per group, comma-separated, 1 to 10,000 each. Memory grows with the largest
    /// (measured: 44 MB at 3,200 per group, 126 MB at 10,000, where one simulated study takes
    /// about 40 s of a core).
    #[arg(long, value_delimiter = ',', default_value = "5,10,15,20,30", value_parser = clap::value_parser!(u32).range(1..=MAX_POWER_PER_GROUP))]
    pub(crate) per_group: Vec<u32>,
    /// Simulated studies per cohort size.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub(crate) cohorts: u32,
    /// Significance level.
    #[arg(long, default_value_t = 0.05)]
    pub(crate) alpha: f64,
    #[command(flatten)]
    pub(crate) cohort: CohortArgs,
    /// Write the power table as JSON Lines.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write the power curves as SVG.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// With --svg: the figure as PNG too, beside it (twice the size, for print).
    #[arg(long, requires = "svg")]
    pub(crate) png: bool,
    /// The reward learner of the simulated studies: `lspi` (the paper's, as `analyze` recomputes
    /// by default and as the `paper` teachers were fitted) or `lspi-early`.
    #[arg(long, value_enum, default_value = "lspi")]
    pub(crate) learner: rewardlab::math::RewardLearner,
}

pub(crate) fn population(name_or_file: &str) -> anyhow::Result<Population> {
    match name_or_file {
        "paper" => return Ok(Population::paper()),
        "paper-v1" => return Ok(Population::paper_v1()),
        "hand" => return Ok(Population::default()),
        _ => {}
    }
    let path = std::path::Path::new(name_or_file);
    let text = rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES)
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

pub(crate) fn simulate(args: &SimulateArgs) -> anyhow::Result<Status> {
    use rewardlab::simulate::sim_id;
    use rewardlab::study::Group;
    let protocol = Protocol::load(&args.cohort.protocol)?;
    let prefix = args.prefix.clone().unwrap_or_else(|| {
        rewardlab::simulate::default_prefix(&protocol.file.name, args.cohort.seed)
    });
    let longest = sim_id(&prefix, Group::Control, args.per_group as usize);
    if validate_id(&longest).is_err() {
        bail!(
            "{} cannot begin a simulated participant ID (such as {}): {}",
            quoted(&prefix),
            quoted(&longest),
            if args.prefix.is_some() {
                "give --prefix with letters, digits, '-' or '_', short enough that the ID stays within 32 characters"
            } else {
                "rename the protocol with up to 20 letters, digits, '-' or '_', or give --prefix"
            }
        );
    }
    let population = population(&args.cohort.teachers)?;
    let store = Store::open(&args.out)?;
    let lock = store.lock_folder()?;
    if !args.force {
        let foreign = store
            .records()
            .into_iter()
            .find(|(_, r)| !r.as_ref().is_ok_and(|r| r.simulated()));
        if let Some((path, _)) = foreign {
            bail!(
                "{} holds {}, which `simulate` did not make (a participant's record, or a file it cannot read); simulate into a folder of its own, or pass --force to mix them",
                args.out.display(),
                printable(&path.display().to_string())
            );
        }
    }
    let per_group = args.per_group as usize;
    let taken = (1..=per_group)
        .flat_map(|n| Group::ALL.map(|g| sim_id(&prefix, g, n)))
        .find(|id| store.has_record(id));
    if let Some(id) = taken {
        bail!(
            "{} already holds a record of {id}: simulate into an empty folder",
            args.out.display()
        );
    }
    let bar = super::progress(2 * per_group as u64, "simulating");
    let made = rewardlab::simulate::simulate_each(
        &protocol,
        population,
        (per_group, args.cohort.seed),
        &prefix,
        &|_, record| {
            bar.inc(1);
            store.save(&lock, &record)
        },
    )?;
    bar.finish_and_clear();
    note!(
        "rewardlab simulate: {made} records in {}",
        args.out.display()
    );
    Ok(Status::Done)
}

pub(crate) fn power(args: &PowerArgs) -> anyhow::Result<Status> {
    use rewardlab::simulate::{power_json_lines, power_svg, power_text, power_with_progress};
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        bail!("--alpha must be between 0 and 1 (got {})", args.alpha);
    }
    let mut protocol = Protocol::load(&args.cohort.protocol)?;
    protocol.file.learner = args.learner;
    let population = population(&args.cohort.teachers)?;
    let json_out = args
        .json
        .as_deref()
        .map(super::OutputFile::create)
        .transpose()?;
    let sizes: Vec<usize> = args.per_group.iter().map(|&n| n as usize).collect();
    let studies = (sizes.len() * args.cohorts as usize) as u64;
    let bar = super::progress(studies, "simulated studies");
    let table = power_with_progress(
        &protocol,
        population,
        &sizes,
        args.cohorts as usize,
        args.alpha,
        args.cohort.seed,
        &|| bar.inc(1),
    );
    bar.finish_and_clear();
    out!("{}", printable(&power_text(&table)));
    if let Some(json) = json_out {
        json.write(|file| power_json_lines(&table, file))?;
    }
    if let Some(path) = &args.svg {
        power_svg(&table, path)?;
        if args.png {
            let (dir, name) = (
                path.parent().filter(|p| !p.as_os_str().is_empty()),
                path.file_name().map(|n| n.to_string_lossy().into_owned()),
            );
            let dir = dir.unwrap_or(std::path::Path::new("."));
            let name = name.ok_or_else(|| anyhow::anyhow!("--svg names no file"))?;
            rewardlab::analysis::png_beside(dir, &[name])?;
        }
    }
    Ok(Status::Done)
}
