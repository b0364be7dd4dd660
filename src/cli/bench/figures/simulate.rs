//! Benchmarks of the simulated study: a cohort written to disk, and the power analysis.

use std::time::Duration;

use super::{Figure, Measure, median_of};

/// `simulate` of 1,000 participants with records written, and `power --per-group 10,20
/// --cohorts 250`, each as a user runs it; their floor is the learner's work alone: the phases
/// they learn, at one phase's median, over both cores.
pub fn simulate_figures() -> Vec<Figure> {
    let base = std::env::temp_dir().join(format!("rewardlab-bench-sim-{}", std::process::id()));
    let mut times = Vec::new();
    for run in 0..3 {
        let dir = base.join(run.to_string());
        let seed = run.to_string();
        let args: [&std::ffi::OsStr; 7] = [
            "simulate".as_ref(),
            "--per-group".as_ref(),
            "500".as_ref(),
            "--seed".as_ref(),
            seed.as_ref(),
            "--out".as_ref(),
            dir.as_os_str(),
        ];
        times.extend(super::command_time(&args));
    }
    times.sort();
    let bytes = super::read_all(&base.join("0")).unwrap_or(0);
    let _ = std::fs::remove_dir_all(&base);
    let power_time =
        super::command_median(3, &["power", "--per-group", "10,20", "--cohorts", "250"]);
    let phase = super::core::noisy_phase_time();
    let start = super::process_alone().unwrap_or_default();
    let floor = |phases: u32| start + phase * phases / 2;
    let mut figures = Vec::new();
    if let Some(&written) = times.get(times.len() / 2) {
        figures.push(Figure {
            name: "`simulate --per-group 500 --out DIR`: 1,000 participants, nine phases, records written",
            value: Measure::Time(written),
            samples: 3,
            goal: Measure::Time(Duration::from_secs(3)),
            floor: Some((
                Measure::Time(floor(9_000)),
                super::words(format!(
                    "the process alone + 9,000 phases at one noisy phase's {phase:.0?}, 2 cores (and {:.0} MB written)",
                    bytes as f64 / 1e6
                )),
            )),
        });
    }
    if let Some(power_time) = power_time {
        figures.push(Figure {
            name: "`power --per-group 10,20 --cohorts 250` (15,000 participants, analysis, tests)",
            value: Measure::Time(power_time),
            samples: 3,
            goal: Measure::Time(Duration::from_secs(10)),
            floor: Some((
                Measure::Time(floor(135_000)),
                "the process alone + 135,000 phases at one noisy phase's median, 2 cores",
            )),
        });
    }
    figures
}

/// `design` for one skill: the search, as the command runs it.
pub fn design_figure() -> Figure {
    use rewardlab::math::{Effort, Objective, design_search};
    let skill = rewardlab::math::SkillParams::S1.validate().expect("S1");
    let h = rewardlab::math::WORKSPACE_HALF;
    let mut seed = 0;
    let time = median_of(5, || {
        seed += 1;
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
        std::hint::black_box(design_search(
            &skill,
            8,
            Objective::Omega,
            &[-h, h, -h, h],
            -100.0,
            &mut rng,
            Effort::default(),
        ))
        .expect("S1's whole workspace has feasible pairs");
    });
    Figure {
        name: "design: the search for S1's 8 pairs (in process: what `design` runs)",
        value: Measure::Time(time),
        samples: 5,
        goal: Measure::Time(Duration::from_secs(10)),
        floor: None,
    }
}
