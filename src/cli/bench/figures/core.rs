//! Benchmarks of the teaching core: one phase evaluated, and `eval` over JSON Lines.

use std::hint::black_box;
use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Figure, Measure, command_median, median_of, process_alone, words};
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

/// One phase of noisy rewards with the built-in protocols' learner, median: the unit the
/// floors of the commands that learn many phases are counted in.
pub fn noisy_phase_time() -> Duration {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let noisy: Vec<eval::Dataset> = (0..64)
        .map(|_| eval::parse(&dataset_line(&mut rng)).unwrap())
        .collect();
    let mut k = 0;
    median_of(2001, || {
        k = (k + 1) % noisy.len();
        black_box(eval::evaluate_with(
            black_box(&noisy[k]),
            RewardLearner::LspiEarly,
        ));
    })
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
    let noisy_phase = phase(&noisy);
    // `eval` as a user runs it, on a file of the 10,000 lines.
    let file = std::env::temp_dir().join(format!("rewardlab-bench-eval-{}", std::process::id()));
    let jsonl = std::fs::write(&file, lines.join("\n"))
        .ok()
        .and_then(|()| command_median(7, &["eval".as_ref(), file.as_os_str()]));
    let _ = std::fs::remove_file(&file);
    let learning = noisy_phase * 10_000 / 2;
    let start = process_alone().unwrap_or_default();
    let rollouts = rollout_floor(&ideal);
    let noisy_rollouts = rollout_floor(&noisy);
    let rollout_words = "in process (`eval::evaluate_with`, as `eval` and a session call it); floor: its measuring alone, the 2×100 rollouts of the policy learnt";
    let mut figures = vec![
        Figure {
            name: "one phase, ideal rewards (LSPI + 2×100 rollouts of 100 steps + metrics)",
            value: Measure::Time(phase(&ideal)),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(50)),
            floor: Some((Measure::Time(rollouts), rollout_words)),
        },
        Figure {
            name: "one phase, rewards with uniform ±5 noise (half never converge)",
            value: Measure::Time(noisy_phase),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(50)),
            floor: Some((Measure::Time(noisy_rollouts), rollout_words)),
        },
        Figure {
            name: "one phase, the same noisy rewards, lspi-early (the issue's bound: 100 µs)",
            value: Measure::Time(phase_with(&noisy, RewardLearner::LspiEarly)),
            samples: 4001,
            goal: Measure::Time(Duration::from_micros(100)),
            floor: Some((Measure::Time(noisy_rollouts), rollout_words)),
        },
    ];
    if let Some(jsonl) = jsonl {
        figures.push(Figure {
            name: "`eval FILE` of 10,000 JSON Lines datasets (parse, learn, measure, print)",
            value: Measure::Time(jsonl),
            samples: 7,
            goal: Measure::Time(Duration::from_secs(1)),
            floor: Some((
                Measure::Time(start + learning),
                words(format!(
                    "the process alone {start:.1?} + 10,000 phases at the median above over 2 cores {learning:.0?}"
                )),
            )),
        });
    }
    figures
}

/// One phase's measuring alone, its learning left out: the metrics' 2×100 rollouts of the
/// policy learnt from each dataset (learnt once, before the timing).
fn rollout_floor(data: &[eval::Dataset]) -> Duration {
    let learnt: Vec<_> = data
        .iter()
        .map(|d| RewardLearner::Lspi.learn(&d.skill, &d.pairs).policy)
        .collect();
    let mut k = 0;
    median_of(4001, || {
        k = (k + 1) % data.len();
        let d = &data[k];
        black_box(rewardlab::math::evaluate(
            &d.skill,
            &d.pairs,
            black_box(&learnt[k]),
            &d.starts,
        ));
    })
}
