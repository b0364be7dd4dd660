//! Benchmarks of the teaching core: one phase evaluated, and `eval` over JSON Lines.

use std::hint::black_box;
use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Figure, Measure, median_of};
use rewardlab::eval;
use rewardlab::math::RewardLearner;

/// A P1-style dataset with noisy rewards, as one `eval` JSON line.
pub(super) fn dataset_line(rng: &mut ChaCha8Rng) -> String {
    let skill = if rng.random_bool(0.5) { "S1" } else { "S2" };
    let pairs: Vec<String> = (0..8)
        .map(|_| {
            let mut c = || rng.random_range(-35.0..35.0f64);
            let (s, a) = ([c(), c()], [c(), c()]);
            let ideal = -0.01 * (s[0] * s[0] + s[1] * s[1] + a[0] * a[0] + a[1] * a[1]);
            let reward = ideal + rng.random_range(-5.0..5.0);
            format!(
                r#"{{"state":[{:.2},{:.2}],"action":[{:.2},{:.2}],"reward":{reward:.3}}}"#,
                s[0], s[1], a[0], a[1]
            )
        })
        .collect();
    let seed = rng.random_range(0..1000u32);
    format!(
        r#"{{"skill":"{skill}","pairs":[{}],"seed":{seed}}}"#,
        pairs.join(",")
    )
}

/// Runs the benchmarks of the teaching core.
pub fn core_figures() -> Vec<Figure> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let lines: Vec<String> = (0..10_000).map(|_| dataset_line(&mut rng)).collect();
    let noisy: Vec<eval::Dataset> = lines[..64]
        .iter()
        .map(|l| eval::parse(l).unwrap())
        .collect();
    let mut ideal = noisy.clone();
    for d in &mut ideal {
        for p in &mut d.pairs {
            p.reward = d.skill.reward(p.state, p.action);
        }
    }
    let phase_with = |data: &[eval::Dataset], learner: RewardLearner| {
        let mut k = 0;
        median_of(4001, || {
            k = (k + 1) % data.len();
            black_box(eval::evaluate_with(black_box(&data[k]), learner));
        })
    };
    let phase = |data: &[eval::Dataset]| phase_with(data, RewardLearner::Lspi);
    let text = lines.join("\n");
    let jsonl = median_of(7, || {
        black_box(eval::run(text.as_bytes(), &mut std::io::sink(), &mut |_| {}).unwrap());
    });
    vec![
        Figure {
            name: "one phase, ideal rewards (LSPI + 2×100 rollouts of 100 steps + metrics)",
            value: Measure::Time(phase(&ideal)),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(50)),
            floor: None,
        },
        Figure {
            name: "one phase, rewards with uniform ±5 noise (half never converge)",
            value: Measure::Time(phase(&noisy)),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(50)),
            floor: None,
        },
        Figure {
            name: "one phase, the same noisy rewards, lspi-early (the issue's bound: 100 µs)",
            value: Measure::Time(phase_with(&noisy, RewardLearner::LspiEarly)),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(100)),
            floor: None,
        },
        Figure {
            name: "10,000 JSON Lines datasets through eval (parse, learn, measure, print)",
            value: Measure::Time(jsonl),
            samples: 7,
            goal: Measure::Time(Duration::from_secs(1)),
            floor: None,
        },
    ]
}
