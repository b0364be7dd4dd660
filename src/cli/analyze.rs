//! `rewardlab analyze`: the results table, figures and exports from a folder of records.

use super::Status;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use rewardlab::analysis::Site;
use rewardlab::math::RewardLearner;
use rewardlab::study::Protocol;

use super::{OutputFile, json_line};
use rewardlab::printable;

#[derive(Debug, Args)]
pub(crate) struct AnalyzeArgs {
    /// The folders of session records, a site each, named by the folder (default: sessions).
    pub(crate) dirs: Vec<PathBuf>,
    /// A folder of session records, as `run --sessions` names it (may be repeated).
    #[arg(long = "sessions", value_name = "DIR")]
    pub(crate) sessions: Vec<PathBuf>,
    /// A site with a name of its own: NAME=DIR (may be repeated).
    #[arg(long = "site", value_name = "NAME=DIR", value_parser = parse_site)]
    pub(crate) sites: Vec<Site>,
    /// Count pilots' records (`run --pilot`) as participants.
    #[arg(long)]
    pub(crate) include_pilots: bool,
    /// The protocol analysed: by default the one the records ran (their own copy); where they
    /// ran several, the name of one of them, or a built-in name or a protocol file.
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) protocol: Option<String>,
    /// Print the table as plain text only (for scripts).
    #[arg(long)]
    pub(crate) plain: bool,
    /// Write every number of the table, with the values behind it, as JSON Lines.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write tidy CSV tables (participants.csv, demos.csv) into this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) csv: Option<PathBuf>,
    /// Write the figures (box plots, per-participant trajectories) as SVG into this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) svg: Option<PathBuf>,
    /// With --svg: every figure as PNG too (twice the size, for print).
    #[arg(long, requires = "svg")]
    pub(crate) png: bool,
    /// The reward learner the metrics are recomputed with: `lspi` (the paper's, whatever the
    /// sessions' robot ran), `lspi-early`, or `both` (the table with lspi, then the learnt
    /// policies' lines of both side by side).
    #[arg(long, value_enum, default_value = "lspi")]
    pub(crate) learner: AnalyzeLearner,
}

/// The reward learner(s) of an analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum AnalyzeLearner {
    /// The paper's: plain LSPI to its iteration cap.
    Lspi,
    /// Plain LSPI where it settles within 30 iterations; elsewhere its early, most
    /// self-consistent iterate (docs/learner.md).
    LspiEarly,
    /// The table with lspi, then both learners' policy lines side by side.
    Both,
}

impl AnalyzeLearner {
    /// The learner of the main table, and the one beside it, if any.
    fn learners(self) -> (RewardLearner, Option<RewardLearner>) {
        match self {
            AnalyzeLearner::Lspi => (RewardLearner::Lspi, None),
            AnalyzeLearner::LspiEarly => (RewardLearner::LspiEarly, None),
            AnalyzeLearner::Both => (RewardLearner::Lspi, Some(RewardLearner::LspiEarly)),
        }
    }
}

/// `NAME=DIR`: the name a site's rows carry, and its folder.
pub(crate) fn parse_site(s: &str) -> Result<Site, String> {
    let (name, dir) = s
        .split_once('=')
        .ok_or_else(|| format!("{s:?} is not NAME=DIR (for example --site lab=sessions-lab)"))?;
    let ok = !name.is_empty()
        && name.len() <= 32
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if !ok {
        return Err(format!(
            "site name {name:?} is not 1 to 32 letters, digits, '-' or '_'"
        ));
    }
    if dir.is_empty() {
        return Err(format!("site {name} names no folder"));
    }
    Ok(Site {
        name: name.to_string(),
        dir: PathBuf::from(dir),
    })
}

impl AnalyzeArgs {
    /// Every site asked for.
    pub(crate) fn sites(&self) -> anyhow::Result<Vec<Site>> {
        sites(&self.dirs, &self.sessions, &self.sites)
    }
}

/// Every site asked for, each folder once: positional folders and `--sessions` named by the
/// folder, `--site` by its name; `sessions` when none is given.
pub(crate) fn sites(
    dirs: &[PathBuf],
    sessions: &[PathBuf],
    named: &[Site],
) -> anyhow::Result<Vec<Site>> {
    let mut sites: Vec<Site> = dirs
        .iter()
        .chain(sessions)
        .map(|d| Site::of_dir(d))
        .chain(named.iter().cloned())
        .collect();
    if sites.is_empty() {
        sites.push(Site::of_dir(std::path::Path::new("sessions")));
    }
    for (i, a) in sites.iter().enumerate() {
        for b in &sites[i + 1..] {
            if a.dir == b.dir {
                anyhow::bail!("the folder {} is given twice", a.dir.display());
            }
            if a.name == b.name {
                anyhow::bail!(
                    "two sites are named {} ({} and {}); name them with --site NAME=DIR",
                    printable(&a.name),
                    a.dir.display(),
                    b.dir.display()
                );
            }
        }
    }
    Ok(sites)
}

pub(crate) fn analyze(args: &AnalyzeArgs) -> anyhow::Result<Status> {
    use rewardlab::analysis::{
        LoadOptions, between_groups, compare_horizons, horizon_curves, load_cohorts, table,
        write_csv,
    };
    let json_out = args.json.as_deref().map(OutputFile::create).transpose()?;
    let sites = args.sites()?;
    let protocol = analysed_protocol(args.protocol.as_deref(), &sites, "analyze", Several::Refuse)?;
    // The other built-in teaching mode in the same folder: the Fig. 7 comparison. The folder
    // is read once for both.
    let other = other_mode(&protocol.file.name)
        .map(Protocol::load)
        .transpose()?;
    let mut wanted = vec![&protocol];
    wanted.extend(other.as_ref());
    let (learner, beside) = args.learner.learners();
    if learner != RewardLearner::Lspi {
        note!(
            "rewardlab analyze: the reward phases' metrics are recomputed with {}, not the paper's lspi",
            learner.name()
        );
    }
    let options = |learner| LoadOptions {
        learner,
        include_pilots: args.include_pilots,
        figures: true,
    };
    let mut cohorts = load_cohorts(&sites, &wanted, options(learner))?;
    let cohort = cohorts.remove(0);
    let comparison = match (&other, cohorts.pop()) {
        (Some(p), Some(c)) => {
            (!c.participants.is_empty() && !cohort.participants.is_empty()).then(|| {
                let mut curves = horizon_curves(&cohort, &protocol);
                let theirs = horizon_curves(&c, p);
                let crossings = compare_horizons(&curves, &theirs);
                curves.extend(theirs);
                (curves, crossings)
            })
        }
        _ => None,
    };
    say_left_out(&cohort, other.as_ref(), comparison.is_some());
    if cohort.participants.is_empty() {
        // Nothing analysed: no table, no figures, no files that look like results.
        bail!(
            "no complete records of protocol `{}` in {}: nothing analysed",
            printable(&protocol.file.name),
            sites
                .iter()
                .map(|s| s.dir.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let mut lines = table(&cohort);
    lines.extend(between_groups(&cohort));
    // The other learner's table, from the same folder read again (records are not kept).
    let beside = beside
        .map(|l| {
            let c = load_cohorts(&sites, &[&protocol], options(l))?.remove(0);
            anyhow::Ok((l, table(&c)))
        })
        .transpose()?;
    let flow = cohort.flow(&protocol.file.name);
    print_results(
        args.plain,
        &cohort,
        &flow,
        &lines,
        learner,
        beside.as_ref(),
        comparison.as_ref(),
    )?;
    if let Some(json) = json_out {
        write_json(
            json,
            &flow,
            &lines,
            learner,
            beside.as_ref(),
            comparison.as_ref(),
        )?;
    }
    if let Some(dir) = &args.csv {
        write_csv(&cohort, dir)?;
    }
    if let Some(dir) = &args.svg {
        write_figures(
            dir,
            args.png,
            &cohort,
            &lines,
            &protocol,
            comparison.as_ref(),
        )?;
    }
    Ok(Status::Done)
}

/// The table, the flow, the beliefs, the other learner's lines and the horizon curves on
/// stdout: for a terminal, or `--plain` for a script (its text lines behind `# `).
fn print_results(
    plain: bool,
    cohort: &rewardlab::analysis::Cohort,
    flow: &rewardlab::analysis::Flow,
    lines: &[rewardlab::analysis::Line],
    learner: RewardLearner,
    beside: Option<&(RewardLearner, Vec<rewardlab::analysis::Line>)>,
    comparison: Option<&Comparison>,
) -> anyhow::Result<()> {
    use rewardlab::analysis::{
        beliefs_text, flow_text, horizon_text, side_by_side, table_screen, table_text,
    };
    let width = ratatui::crossterm::terminal::size().map_or(100, |(w, _)| w);
    // One minus sign throughout: the typographic one on a UTF-8 terminal, `-` elsewhere.
    let typographic = !plain && super::utf8_terminal();
    let shown = |s: &str| rewardlab::minus_signs(&printable(s), typographic);
    if plain {
        outln!("# {}", shown(&rewardlab::analysis::counts_line(cohort)));
        out!("{}", shown(&table_text(lines)));
    } else {
        out!("{}", shown(&table_screen(cohort, lines, width)));
    }
    if plain {
        for line in flow_text(flow).lines() {
            outln!("# {}", printable(line));
        }
    } else {
        outln!("\n{}", printable(flow_text(flow).trim_end()));
    }
    if !plain {
        let curves = beliefs_text(cohort);
        if !curves.is_empty() {
            outln!("\nwhat the groups believe about the reward, phase by phase:");
            out!("{}", shown(&curves));
        }
    }
    if let Some((other, other_lines)) = beside {
        outln!("\nthe learnt policies' lines under each reward learner (docs/learner.md):");
        out!(
            "{}",
            shown(&side_by_side(&[
                (learner.name(), lines),
                (other.name(), other_lines)
            ]))
        );
    }
    if let Some((curves, crossings)) = comparison {
        outln!("\nrewards vs actions, ARMSE against horizon (guided participants after training):");
        out!("{}", shown(&horizon_text(curves, crossings, width)));
    }
    Ok(())
}

/// The rewards-vs-actions comparison: the horizon curves and where they cross.
type Comparison = (
    Vec<rewardlab::analysis::Curve>,
    Vec<rewardlab::analysis::Crossover>,
);

/// The records left out, the logs' disagreements and a broken allocation log, each on stderr
/// (records of the other teaching mode, when they make the comparison, are not left out).
fn say_left_out(cohort: &rewardlab::analysis::Cohort, other: Option<&Protocol>, comparing: bool) {
    for (path, why) in &cohort.excluded {
        // Records of the other teaching mode are not left out: they are the comparison.
        let other_mode = matches!(
            (why, other),
            (rewardlab::analysis::Exclusion::OtherProtocol { theirs, .. }, Some(p)) if *theirs == p.file.name
        );
        if !(other_mode && comparing) {
            let why = format!("left out {}: {why}", path.display());
            note!("rewardlab analyze: {}", printable(&why));
        }
    }
    for why in &cohort.disagreements {
        note!("rewardlab analyze: {}", printable(why));
    }
    for (_, why) in &cohort.bad_logs {
        let why = format!("{why}; meanwhile the participant flow counts the records only");
        note!("rewardlab analyze: {}", printable(&why));
    }
}

/// The flow, the table's lines (and the other learner's policy lines) and the horizon curves,
/// one JSON value a line.
fn write_json(
    json: OutputFile,
    flow: &rewardlab::analysis::Flow,
    lines: &[rewardlab::analysis::Line],
    learner: RewardLearner,
    beside: Option<&(RewardLearner, Vec<rewardlab::analysis::Line>)>,
    comparison: Option<&Comparison>,
) -> anyhow::Result<()> {
    use rewardlab::analysis::write_json_lines;
    json.write(|file| {
        json_line(file, &serde_json::json!({ "flow": flow }))?;
        write_json_lines(lines, learner.name(), file)?;
        if let Some((other, other_lines)) = beside {
            let policy_lines: Vec<_> = other_lines
                .iter()
                .filter(|l| l.unconverged.is_some())
                .cloned()
                .collect();
            write_json_lines(&policy_lines, other.name(), file)?;
        }
        if let Some((curves, crossings)) = comparison {
            curves.iter().try_for_each(|c| json_line(file, c))?;
            crossings.iter().try_for_each(|x| json_line(file, x))?;
        }
        Ok(())
    })
}

/// The figures as SVG (and PNG beside them), said on stderr.
fn write_figures(
    dir: &std::path::Path,
    png: bool,
    cohort: &rewardlab::analysis::Cohort,
    lines: &[rewardlab::analysis::Line],
    protocol: &Protocol,
    comparison: Option<&Comparison>,
) -> anyhow::Result<()> {
    use rewardlab::analysis::{beliefs_svg, box_plots_svg, horizon_svg};
    let mut files = box_plots_svg(cohort, lines, &protocol.file.skills, dir)?;
    files.extend(beliefs_svg(cohort, dir)?);
    if let Some((curves, crossings)) = comparison {
        files.extend(horizon_svg(curves, crossings, dir)?);
    }
    if png {
        let pngs = rewardlab::analysis::png_beside(dir, &files)?;
        files.extend(pngs);
    }
    note!(
        "rewardlab analyze: {} figures in {}",
        files.len(),
        dir.display()
    );
    Ok(())
}

/// What an analysis does with records of several protocols when none is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Several {
    /// Refuses, naming them (`analyze`: one table is of one protocol).
    Refuse,
    /// Takes the one most records ran, saying so (`export`, whose other tables hold every
    /// record whatever its protocol).
    Largest,
}

/// The protocol an analysis of `sites` is of. Asked for by name: the records' own copy of the
/// protocol of that name they ran, else a built-in protocol or a protocol file. Not asked for:
/// the one the records ran (the built-in `rewards` where they ran it and `actions`, the Fig. 7
/// comparison). Of a name the records ran in several versions, the version most of them ran:
/// the analysis then refuses the others, naming the field that differs. Records that cannot be
/// read say no protocol: then the built-in `rewards`, so that the analysis names each of them.
pub(crate) fn analysed_protocol(
    asked: Option<&str>,
    sites: &[Site],
    command: &str,
    several: Several,
) -> anyhow::Result<Protocol> {
    let (ran, files) = rewardlab::analysis::record_protocols(sites)?;
    let folders = || {
        sites
            .iter()
            .map(|s| s.dir.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Per name: the version most records ran, and how many records ran any version.
    let mut names: Vec<(&rewardlab::study::ProtocolFile, usize, usize)> = Vec::new();
    for (file, n) in &ran {
        match names.iter_mut().find(|(f, _, _)| f.name == file.name) {
            Some(entry) => {
                entry.2 += n;
                if *n > entry.1 {
                    (entry.0, entry.1) = (file, *n);
                }
            }
            None => names.push((file, *n, *n)),
        }
    }
    let build = |file: &rewardlab::study::ProtocolFile| {
        Protocol::build(file.clone()).with_context(|| {
            format!(
                "the records' protocol `{}` does not build",
                printable(&file.name)
            )
        })
    };
    let of_name = |name: &str| names.iter().find(|(f, _, _)| f.name == name);
    if let Some(name) = asked {
        return match of_name(name) {
            Some((file, _, _)) => build(file),
            None => Ok(Protocol::load(name)?),
        };
    }
    if files == 0 {
        bail!(
            "{} holds no record: nothing to {command}; check the folders (or --sessions)",
            folders()
        );
    }
    match names.as_slice() {
        [] => Ok(Protocol::load("rewards")?),
        [(file, _, _)] => build(file),
        _ if names.len() == 2 && of_name("rewards").is_some() && of_name("actions").is_some() => {
            build(of_name("rewards").map(|(f, _, _)| *f).unwrap_or(names[0].0))
        }
        _ => {
            let list: Vec<String> = names
                .iter()
                .map(|(f, _, n)| format!("`{}` ({n} records)", printable(&f.name)))
                .collect();
            if several == Several::Largest {
                let (file, _, n) = names.iter().max_by_key(|(_, _, n)| *n).unwrap_or(&names[0]);
                note!(
                    "rewardlab {command}: the records ran {} protocols ({}); the tests table is of `{}` ({n} records): --protocol NAME for another",
                    names.len(),
                    list.join(", "),
                    printable(&file.name)
                );
                return build(file);
            }
            bail!(
                "the records in {} ran {} protocols: {}; {command} one at a time with --protocol NAME",
                folders(),
                names.len(),
                list.join(", ")
            )
        }
    }
}

/// The built-in protocol of the other teaching mode, for the rewards-vs-actions comparison.
fn other_mode(name: &str) -> Option<&'static str> {
    match name {
        "rewards" => Some("actions"),
        "actions" => Some("rewards"),
        _ => None,
    }
}
