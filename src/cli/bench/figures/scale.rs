//! How time and peak memory grow with the work: `eval` of 1,000 to 100,000 datasets, `analyze`
//! and `export` of 200 to 4,000 records and `simulate` of 200 to 4,000 participants, each run as a child
//! process of this binary (as a user runs it), its peak resident memory read from /proc while
//! it runs (Linux).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::tui::peak_rss_of;

/// One run of a command at one size.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// The command and its size.
    pub name: String,
    /// Wall time of the run.
    pub time: Duration,
    /// Peak resident memory, when /proc tells.
    pub peak_rss: Option<u64>,
}

/// Runs this binary with `args`, sampling the child's peak memory every 5 ms (`VmHWM` only
/// grows, so the last sample before it exits is its peak, to within the final 5 ms).
fn run_child(args: &[&str]) -> Option<(Duration, Option<u64>)> {
    let exe = std::env::current_exe().ok()?;
    let start = Instant::now();
    let mut child = Command::new(exe)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let pid = child.id().to_string();
    let mut peak = None;
    loop {
        if let Some(rss) = peak_rss_of(&pid) {
            peak = Some(peak.map_or(rss, |p: u64| p.max(rss)));
        }
        if child.try_wait().ok()?.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Some((start.elapsed(), peak))
}

/// The runs, smallest first.
pub fn scale_figures() -> Vec<Scaled> {
    let dir = std::env::temp_dir().join(format!("rewardlab-bench-scale-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    if std::fs::create_dir_all(&dir).is_err() {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let input = dir.join("datasets.jsonl");
    let mut text = String::new();
    let mut written = 0;
    for n in [1_000, 10_000, 100_000] {
        while written < n {
            text += &super::core::dataset_line(&mut rng);
            text.push('\n');
            written += 1;
        }
        if std::fs::write(&input, &text).is_err() {
            break;
        }
        if let Some((time, peak_rss)) = run_child(&["eval", input.to_str().unwrap_or("")]) {
            out.push(Scaled {
                name: format!("eval of {n} datasets"),
                time,
                peak_rss,
            });
        }
    }
    let records = dir.join("records");
    let mut made = 0;
    for n in [200, 1_000, 4_000] {
        if super::analysis::write_records_from(&records, made, n, 5).is_err() {
            break;
        }
        made = n;
        if let Some((time, peak_rss)) = run_child(&["analyze", records.to_str().unwrap_or("")]) {
            out.push(Scaled {
                name: format!("analyze of {n} records"),
                time,
                peak_rss,
            });
        }
        let export = dir.join(format!("export-{n}"));
        let args = [
            "export",
            records.to_str().unwrap_or(""),
            "--out",
            export.to_str().unwrap_or(""),
        ];
        if let Some((time, peak_rss)) = run_child(&args) {
            out.push(Scaled {
                name: format!("export of {n} records"),
                time,
                peak_rss,
            });
        }
        let _ = std::fs::remove_dir_all(&export);
    }
    for per_group in [100, 500, 2_000] {
        let sim = dir.join(format!("sim-{per_group}"));
        let args = ["simulate", "--per-group", &per_group.to_string(), "--out"];
        let mut args = args.to_vec();
        args.push(sim.to_str().unwrap_or(""));
        if let Some((time, peak_rss)) = run_child(&args) {
            out.push(Scaled {
                name: format!("simulate of {} participants", 2 * per_group),
                time,
                peak_rss,
            });
        }
        let _ = std::fs::remove_dir_all(&sim);
    }
    let _ = std::fs::remove_dir_all(&dir);
    out
}
