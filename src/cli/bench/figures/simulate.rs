//! Benchmarks of the simulated study: a cohort written to disk, and the power analysis.

use std::time::Duration;

use super::{Figure, Measure, median_of};
use rewardlab::simulate::Population;
use rewardlab::simulate::{power, save_all, simulate_cohort};
use rewardlab::study::{Protocol, Store};

/// `simulate` of 1,000 participants with records written, and `power --per-group 10,20
/// --cohorts 250`.
pub fn simulate_figures() -> Vec<Figure> {
    let protocol = Protocol::default_protocol();
    let base = std::env::temp_dir().join(format!("rewardlab-bench-sim-{}", std::process::id()));
    let mut run = 0;
    let written = median_of(3, || {
        run += 1;
        let dir = base.join(run.to_string());
        let store = Store::open(&dir).expect("a temporary folder");
        let records = simulate_cohort(&protocol, Population::default(), 500, run);
        save_all(
            &store,
            &store.lock_folder().expect("a free folder"),
            &records,
        )
        .expect("records written");
    });
    let _ = std::fs::remove_dir_all(&base);
    let power_time = median_of(3, || {
        std::hint::black_box(power(
            &protocol,
            Population::default(),
            &[10, 20],
            250,
            0.05,
            1,
        ));
    });
    vec![
        Figure {
            name: "simulate 1,000 participants, all nine phases, records written",
            value: Measure::Time(written),
            samples: 3,
            goal: Measure::Time(Duration::from_secs(3)),
            floor: None,
        },
        Figure {
            name: "power --per-group 10,20 --cohorts 250 (15,000 participants, analysis, tests)",
            value: Measure::Time(power_time),
            samples: 3,
            goal: Measure::Time(Duration::from_secs(10)),
            floor: None,
        },
    ]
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
        name: "design: the search for S1's 8 pairs (400 restarts, 10 refined × 6,000 moves)",
        value: Measure::Time(time),
        samples: 5,
        goal: Measure::Time(Duration::from_secs(10)),
        floor: None,
    }
}
