//! Running a study at scale: a new participant's allocation in a folder of 2,000 records (the
//! log read, not the records), and the monitor over 1,000 records: its start, its work each
//! second while nothing changes, and how soon a session's change reaches it.

use std::time::{Duration, Instant};

use super::{Figure, Measure, median_of};
use rewardlab::analysis::Site;
use rewardlab::monitor::Watched;
use rewardlab::study::{
    ALLOCATION_LOG, AllocationEntry, AllocationLog, Live, LiveScreen, Protocol, Store,
};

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
        let entry = AllocationEntry::Allocated(a);
        text += &entry.line();
        log.push(entry).ok()?;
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
        });
        let _ = std::fs::remove_dir_all(&dir);
    }
    let Some(dir) = folder("monitor", 1000) else {
        return figures;
    };
    let sites = [Site::of_dir(&dir)];
    let open = median_of(3, || {
        std::hint::black_box(Watched::open(&sites, 300_000).expect("the folder"));
    });
    figures.push(Figure {
        name: "monitor start over 1,000 records (each read and checked once; both cores)",
        value: Measure::Time(open),
        samples: 3,
        goal: Measure::Time(Duration::from_secs(2)),
    });
    let mut w = Watched::open(&sites, 300_000).expect("the folder");
    let tick = median_of(21, || {
        std::hint::black_box(w.roster(rewardlab::tui::now_ms()));
    });
    figures.push(Figure {
        name: "monitor idle over 1,000 records: its work each second (lock table, rows, flags)",
        value: Measure::Time(tick),
        samples: 21,
        goal: Measure::Time(Duration::from_millis(20)),
    });
    if let Some(latency) = change_latency(&dir, &mut w) {
        figures.push(Figure {
            name: "a session's screen change to the monitor's rows (file watcher, re-read, roster)",
            value: Measure::Time(latency),
            samples: 21,
            goal: Measure::Time(Duration::from_secs(1)),
        });
    }
    let _ = std::fs::remove_dir_all(&dir);
    figures
}

/// From a live report written to the monitor's rows showing it, through the file watcher.
fn change_latency(dir: &std::path::Path, w: &mut Watched) -> Option<Duration> {
    use notify::Watcher as _;
    let (tx, rx) = std::sync::mpsc::channel();
    let mut watcher = notify::recommended_watcher(move |e: notify::Result<notify::Event>| {
        for p in e.map(|e| e.paths).unwrap_or_default() {
            if let Some(name) = p.file_name() {
                let _ = tx.send(name.to_string_lossy().into_owned());
            }
        }
    })
    .ok()?;
    watcher
        .watch(dir, notify::RecursiveMode::NonRecursive)
        .ok()?;
    let store = Store::open(dir).ok()?;
    let mut times = Vec::new();
    for k in 0..21 {
        let live = Live {
            participant: "B0001".into(),
            pid: std::process::id(),
            sitting_ms: 0,
            last_key_ms: k,
            screen: if k % 2 == 0 {
                LiveScreen::Answering
            } else {
                LiveScreen::Feedback
            },
            phase: None,
            pair: Some(1),
            step: None,
            answers: 0,
            pairs: 72,
            ended_ms: None,
        };
        let start = Instant::now();
        store.write_live(&live).ok()?;
        let deadline = start + Duration::from_secs(5);
        loop {
            let name = rx
                .recv_timeout(deadline.saturating_duration_since(Instant::now()))
                .ok()?;
            w.changed(0, &name);
            let r = w.roster(rewardlab::tui::now_ms());
            let row = r.rows.iter().find(|r| r.id == "B0001")?;
            if row.place.ends_with(live.screen.name()) {
                break;
            }
        }
        times.push(start.elapsed());
        while rx.try_recv().is_ok() {}
    }
    times.sort();
    Some(times[times.len() / 2])
}
