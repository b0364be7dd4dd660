//! Benchmark of the analysis: 1,000 records read, recomputed and tested.

use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Figure, Measure, median_of};
use rewardlab::simulate::run_session;
use rewardlab::study::Assignment;
use rewardlab::study::StoreError;
use rewardlab::study::{Group, Protocol, Session, Store};

/// Writes `n` complete records (noisy teachers) into `dir`.
pub fn write_records(dir: &std::path::Path, n: usize, seed: u64) -> Result<(), StoreError> {
    write_records_from(dir, 0, n, seed)
}

/// Writes records `from..to` of the sequence [`write_records`] writes.
pub fn write_records_from(
    dir: &std::path::Path,
    from: usize,
    to: usize,
    seed: u64,
) -> Result<(), StoreError> {
    let store = Store::open(dir)?;
    let lock = store.lock_folder()?;
    let protocol = Protocol::default_protocol();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 0..to {
        let group = Group::ALL[i % 2];
        let noise = rng.random_range(2.0..15.0);
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ i as u64);
        let mut teacher = |s: &Session, phase: usize, pair: usize| {
            let ideal = s.record().phases[phase].pairs[pair].ideal_reward;
            (ideal + r.random_range(-noise..noise)).clamp(-100.0, 0.0)
        };
        if i < from {
            continue;
        }
        let record = run_session(
            &protocol,
            &format!("B{i:04}"),
            group,
            Assignment::Given,
            &mut teacher,
            0,
        );
        store.save(&lock, &record)?;
    }
    Ok(())
}

/// 1,000 records analysed: read, metrics recomputed with the core, the table and its tests.
pub fn analysis_figures() -> Vec<Figure> {
    let dir = std::env::temp_dir().join(format!("rewardlab-bench-analysis-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    if write_records(&dir, 1000, 5).is_err() {
        return Vec::new();
    }
    // `analyze DIR` as a user runs it; the floor is the process and the records' bytes.
    let time = super::command_median(5, &["analyze".as_ref(), dir.as_os_str()]);
    let start = super::process_alone().unwrap_or_default();
    let bytes = super::read_all(&dir).unwrap_or(0);
    let read = median_of(5, || {
        std::hint::black_box(super::read_all(&dir));
    });
    let _ = std::fs::remove_dir_all(&dir);
    time.map(|time| Figure {
        name: "`analyze DIR` of 1,000 records (read, checked, metrics recomputed, table, tests)",
        value: Measure::Time(time),
        samples: 5,
        goal: Measure::Time(Duration::from_secs(1)),
        floor: Some((
            Measure::Time(start + read),
            super::words(format!(
                "the process alone {start:.1?} + the records' {:.0} MB from the page cache {read:.1?}",
                bytes as f64 / 1e6
            )),
        )),
    })
    .into_iter()
    .collect()
}
