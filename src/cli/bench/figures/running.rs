//! Running a study at scale: a new participant's allocation in a folder of 2,000 records (the
//! log read, not the records). The monitor's figures are `monitor.rs`'s, from the program on a
//! terminal.

use std::time::Duration;

use super::{Figure, Measure, median_of};
use rewardlab::study::{ALLOCATION_LOG, AllocationEntry, AllocationLog, Protocol, Store};

/// A folder of `n` complete records and an allocation log of `n` positions.
fn folder(name: &str, n: usize) -> Option<std::path::PathBuf> {
    let dir = std::env::temp_dir().join(format!("rewardlab-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    super::analysis::write_records(&dir, n, 3).ok()?;
    let p = Protocol::default_protocol();
    let mut log = AllocationLog::default();
    let mut text = String::new();
    for i in 0..n {
        let a = log.next(
            &p,
            &format!("B{i:04}"),
            "2026-12-17T00:00:00.000Z".into(),
            None,
        );
        text += &log.push(AllocationEntry::Allocated(a)).ok()?;
    }
    std::fs::write(dir.join(ALLOCATION_LOG), text).ok()?;
    Some(dir)
}

/// The figures.
pub fn running_figures() -> Vec<Figure> {
    let mut figures = Vec::new();
    let p = Protocol::default_protocol();
    if let Some(dir) = folder("allocate", 2000) {
        let store = Store::open(&dir).expect("the folder");
        let mut k = 0;
        let time = median_of(21, || {
            k += 1;
            store
                .allocate(&p, &format!("N{k:03}"), None, 0)
                .expect("allocated");
        });
        figures.push(Figure {
            name: "a new participant allocated, 2,000 records and positions in the folder",
            value: Measure::Time(time),
            samples: 21,
            goal: Measure::Time(Duration::from_millis(100)),
            floor: None,
        });
        let _ = std::fs::remove_dir_all(&dir);
    }
    figures
}
