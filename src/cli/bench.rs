//! `rewardlab bench`: the figures quoted in docs/measured-figures.md.

mod figures;

use super::Status;

pub(crate) fn bench() -> anyhow::Result<Status> {
    if cfg!(debug_assertions) {
        note!("rewardlab bench: this is a debug build; run `cargo run --release -- bench`");
    }
    // Memory first: the figure is this process's peak so far.
    let figures = figures::tui::memory_figure()
        .into_iter()
        .chain(figures::core::core_figures())
        .chain(figures::tui::tui_figures())
        .chain(figures::analysis::analysis_figures())
        .chain(figures::running::running_figures())
        .chain(figures::simulate::simulate_figures())
        .chain(std::iter::once(figures::simulate::design_figure()));
    for f in figures {
        let verdict = if f.ok() { "ok" } else { "MISSES GOAL" };
        outln!(
            "{:<88} {:>11} (n={:>4}, goal ≤ {}: {verdict})",
            f.name,
            f.value.to_string(),
            f.samples,
            f.goal
        );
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
    outln!("\nhow time and peak memory grow with the work (one run each, as a child process):");
    for s in figures::scale::scale_figures() {
        let rss = s
            .peak_rss
            .map_or("?".into(), |b| format!("{:.1} MiB", b as f64 / 1048576.0));
        outln!("{:<40} {:>9.2?}  peak {rss:>10}", s.name, s.time);
    }
    Ok(Status::Done)
}
