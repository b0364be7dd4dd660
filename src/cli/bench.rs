//! `rewardlab bench`: the figures quoted in docs/measured-figures.md.

mod figures;

use super::Status;

/// A part of the figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Part {
    /// The participant's session: memory, redraws, start.
    Session,
    /// The learner and `eval`.
    Learner,
    /// `analyze`, `simulate`, `power`, `design`.
    Analysis,
    /// Allocation with many records.
    Allocation,
    /// `monitor` on a terminal, with other processes changing its folder.
    Monitor,
    /// The learner's stability under a nudge of the rewards.
    Stability,
    /// How time and memory grow with the work.
    Scale,
}

#[derive(Debug, clap::Args)]
pub(crate) struct BenchArgs {
    /// Only these parts (all when none is named).
    #[arg(value_enum)]
    parts: Vec<Part>,
}

pub(crate) fn bench(args: &BenchArgs) -> anyhow::Result<Status> {
    if cfg!(debug_assertions) {
        note!("rewardlab bench: this is a debug build; run `cargo run --release -- bench`");
    }
    let want = |p: Part| args.parts.is_empty() || args.parts.contains(&p);
    // Memory first: the figure is this process's peak so far.
    let mut figures = Vec::new();
    if want(Part::Session) {
        figures.extend(figures::tui::memory_figure());
    }
    if want(Part::Learner) {
        figures.extend(figures::core::core_figures());
    }
    if want(Part::Session) {
        figures.extend(figures::tui::tui_figures());
    }
    if want(Part::Analysis) {
        figures.extend(figures::analysis::analysis_figures());
    }
    if want(Part::Allocation) {
        figures.extend(figures::running::running_figures());
    }
    if want(Part::Monitor) {
        figures.extend(figures::monitor::monitor_figures());
    }
    if want(Part::Analysis) {
        figures.extend(figures::simulate::simulate_figures());
        figures.push(figures::simulate::design_figure());
    }
    for f in figures {
        let verdict = if f.ok() { "ok" } else { "MISSES GOAL" };
        outln!(
            "{:<88} {:>11} (n={:>4}, goal ≤ {}: {verdict})",
            f.name,
            f.value.to_string(),
            f.samples,
            f.goal
        );
        if let Some((floor, what)) = &f.floor {
            outln!("{:<88} {:>11}   ({what})", "    floor", floor.to_string());
        }
    }
    if !want(Part::Stability) {
        return scale(want(Part::Scale));
    }
    outln!(
        "\nthe learner's answer under a 1e-9 nudge of every reward ({} random 8-pair sets each):",
        figures::stability::SETS
    );
    for r in figures::stability::stability_rows() {
        let f = r.figures;
        outln!(
            "{:<10} {} sigma {:>3}: ARMSE moved > 0.1 mm in {:5.1} % of sets; LSPI unsettled in {:5.1} % (of those: curvature sign flips {}, saturated at the cap {})",
            r.learner.name(),
            r.skill,
            r.sigma,
            f.moved_pct(),
            f.unconverged_pct(),
            f.curvature_flips,
            f.saturated
        );
    }
    outln!(
        "\nplain LSPI's settled sets by the iteration they settled at: settled the same nudged / settled ({} sets each):",
        figures::stability::SETS
    );
    for (skill, sigma, buckets) in figures::stability::settling_rows() {
        let cells: Vec<String> = buckets
            .iter()
            .map(|b| format!("{}-{}: {}/{}", b.first, b.last, b.same, b.settled))
            .collect();
        outln!("{skill} sigma {sigma:>3}: {}", cells.join("   "));
    }
    outln!(
        "\nsimulated cohorts ({} per group, default teachers), test phases whose ARMSE a 1e-9 nudge moves by > 0.1 mm:",
        figures::stability::COHORT_PER_GROUP
    );
    for row in figures::stability::cohort_rows() {
        let cells: Vec<String> = row
            .moved
            .iter()
            .map(|(l, all, informative)| format!("{} {all} ({informative} informative)", l.name()))
            .collect();
        outln!(
            "seed {:>2}: {} phases, {} with every reward 0; moved: {}",
            row.seed,
            row.phases,
            row.all_zero,
            cells.join(", ")
        );
    }
    scale(want(Part::Scale))
}

fn scale(wanted: bool) -> anyhow::Result<Status> {
    if !wanted {
        return Ok(Status::Done);
    }
    outln!("\nhow time and peak memory grow with the work (one run each, as a child process):");
    for s in figures::scale::scale_figures() {
        let rss = s
            .peak_rss
            .map_or("?".into(), |b| format!("{:.1} MiB", b as f64 / 1048576.0));
        outln!("{:<40} {:>9.2?}  peak {rss:>10}", s.name, s.time);
    }
    Ok(Status::Done)
}
