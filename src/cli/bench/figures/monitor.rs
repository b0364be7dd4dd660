//! The monitor as an experimenter runs it: this binary's `monitor` on a pseudo-terminal of
//! 80×24 over a folder of 1,000 records with no allocation log, each with the lock file and
//! the last live report its sessions left, its screen read back through a
//! terminal emulator (vt100), its CPU from /proc (every thread's `schedstat`, in ns), and every
//! change made by another process: `exclude`, a whole headless session, a participant answering
//! at a terminal of their own twice a second. Each figure has its floor beside it: what the
//! same work costs without the monitor's part in it.

use std::ffi::OsStr;
use std::fs::File;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::screen::Screen;
use super::{
    Figure, Measure, command_time as run, median_of, process_alone, read_all, words as leak,
};

fn median(mut v: Vec<Duration>) -> Option<Duration> {
    v.sort();
    v.get(v.len() / 2).copied()
}

fn median_f(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// A share of a core as a figure's measure (ns of CPU per second).
fn share(s: f64) -> Measure {
    Measure::Share(s)
}

/// The keys of a whole session of the default protocol, control group.
fn session_keys() -> String {
    let pair = "PageDown Left Enter ";
    let mut keys = String::from("Enter\n");
    for _ in 0..9 {
        keys += &format!("Enter {} Enter\n", pair.repeat(8));
    }
    keys
}

/// Gives every record what a study leaves beside it: the lock file its sessions took and the
/// last report of its session, which said it ended (written as a session writes it).
fn as_a_study_leaves_it(sessions: &Path) -> Option<()> {
    use rewardlab::study::{Live, LiveScreen, Store};
    let store = Store::open(sessions).ok()?;
    for f in store.record_files() {
        let id = f.id.to_ascii_lowercase();
        File::create(sessions.join(format!(".{id}.lock"))).ok()?;
        let live = Live {
            participant: f.id.clone(),
            pid: std::process::id(),
            sitting_ms: 0,
            last_key_ms: 0,
            screen: LiveScreen::Finished,
            phase: None,
            pair: None,
            step: None,
            answers: 72,
            pairs: 72,
            ended_ms: Some(1),
        };
        store.write_live(&live).ok()?;
    }
    Some(())
}

/// The figures.
pub fn monitor_figures() -> Vec<Figure> {
    let dir = std::env::temp_dir().join(format!("rewardlab-bench-watch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let figures = measure(&dir).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    figures
}

fn measure(dir: &Path) -> Option<Vec<Figure>> {
    let sessions = dir.join("sessions");
    std::fs::create_dir_all(&sessions).ok()?;
    super::analysis::write_records(&sessions, 1000, 5).ok()?;
    as_a_study_leaves_it(&sessions)?;
    let watch: [&OsStr; 2] = ["monitor".as_ref(), sessions.as_os_str()];
    let mut figures = vec![first_frame(&sessions, &watch)?];
    let mut m = Screen::spawn(&watch)?;
    m.wait_for(Duration::from_secs(30), |t| t.contains("1000 participants"))?;
    figures.push(idle(&mut m)?);
    figures.push(an_exclusion(&mut m, &sessions)?);
    figures.extend(another_session(&mut m, dir, &sessions)?);
    figures.extend(a_participant_answering(&mut m, &sessions)?);
    drop(m);
    figures.extend(oversize(dir));
    Some(figures)
}

/// Started, every record read and checked, the rows on the screen.
fn first_frame(sessions: &Path, watch: &[&OsStr]) -> Option<Figure> {
    // The floors: the process alone, and the records' bytes from the page cache.
    let start_alone = process_alone()?;
    let bytes = read_all(sessions)?;
    let read = median_of(5, || {
        std::hint::black_box(read_all(sessions));
    });
    // First frame: started, every record read and checked, the rows on the screen.
    let mut starts = Vec::new();
    for _ in 0..3 {
        let mut m = Screen::spawn(watch)?;
        starts.push(m.wait_for(Duration::from_secs(30), |t| {
            t.contains("1000 participants") && t.contains("B0000")
        })?);
    }
    Some(Figure {
        name: "`monitor` on a terminal over 1,000 records: start to the first frame",
        value: Measure::Time(median(starts)?),
        samples: 3,
        goal: Measure::Time(Duration::from_millis(500)),
        floor: Some((
            Measure::Time(start_alone + read),
            leak(format!(
                "the process alone {start_alone:.1?} + the records' {:.0} MB from the page cache {read:.1?}",
                bytes as f64 / 1e6
            )),
        )),
    })
}

/// A frame a second with nothing changing.
fn idle(m: &mut Screen) -> Option<Figure> {
    m.watch_for(Duration::from_secs(2));
    let idle: Vec<f64> = (0..5)
        .filter_map(|_| m.core_share(Duration::from_secs(2)))
        .collect();
    Some(Figure {
        name: "`monitor` idle over 1,000 records (a frame a second: the clock, the lock table)",
        value: share(median_f(idle)?),
        samples: 5,
        goal: share(0.002),
        floor: Some((share(0.0), "nothing changes")),
    })
}

/// An exclusion made by another process, to the screen showing it.
fn an_exclusion(m: &mut Screen, sessions: &Path) -> Option<Figure> {
    let mut shown = Vec::new();
    let mut alone = Vec::new();
    for k in 0..7 {
        let id = format!("B{k:04}");
        let args: [&OsStr; 6] = [
            "exclude".as_ref(),
            id.as_ref(),
            "--reason".as_ref(),
            "bench".as_ref(),
            "--sessions".as_ref(),
            sessions.as_os_str(),
        ];
        let mut child = Command::new(std::env::current_exe().ok()?)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .ok()?;
        let seen = m.wait_for(Duration::from_secs(10), |t| {
            t.lines()
                .any(|l| l.starts_with(&id) && l.contains("excluded: bench"))
        })?;
        shown.push(seen);
        child.wait().ok()?;
        // The command's own time, with nothing to show: excluding a record off the screen.
        let other = format!("B{:04}", 900 + k);
        let args: [&OsStr; 6] = [
            "exclude".as_ref(),
            other.as_ref(),
            "--reason".as_ref(),
            "bench".as_ref(),
            "--sessions".as_ref(),
            sessions.as_os_str(),
        ];
        alone.push(run(&args)?);
        m.watch_for(Duration::from_millis(300));
    }
    Some(Figure {
        name: "an `exclude` by another process until the monitor's screen shows it",
        value: Measure::Time(median(shown)?),
        samples: 7,
        goal: Measure::Time(Duration::from_millis(500)),
        floor: Some((
            Measure::Time(median(alone)?),
            "the `exclude` command alone, start to exit",
        )),
    })
}

/// A whole headless session written into the folder by another process.
fn another_session(m: &mut Screen, dir: &Path, sessions: &Path) -> Option<Vec<Figure>> {
    let mut figures = Vec::new();
    let keys = dir.join("whole.keys");
    std::fs::write(&keys, session_keys()).ok()?;
    let session_args = |id: &str| -> Vec<std::ffi::OsString> {
        let mut a: Vec<std::ffi::OsString> = ["run", "--headless", "--group", "control"]
            .map(Into::into)
            .to_vec();
        a.extend(["--participant".into(), id.into(), "--keys".into()]);
        a.push(keys.clone().into());
        a.push("--sessions".into());
        a.push(sessions.into());
        a
    };
    let alone_session = median(
        ["Z7", "Z8", "Z9"]
            .iter()
            .filter_map(|id| {
                let args = session_args(id);
                let args: Vec<&OsStr> = args.iter().map(|a| a.as_os_str()).collect();
                run(&args)
            })
            .collect(),
    )?;
    m.watch_for(Duration::from_millis(500));
    let c0 = m.cpu_ns()?;
    let start = Instant::now();
    let args = session_args("A1");
    let mut child = Command::new(std::env::current_exe().ok()?)
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let seen = m.wait_for(Duration::from_secs(60), |t| {
        t.lines()
            .any(|l| l.starts_with("A1 ") && l.contains("finished"))
    })?;
    child.wait().ok()?;
    let during = (m.cpu_ns()? - c0) as f64 / start.elapsed().as_nanos() as f64;
    figures.push(Figure {
        name: "a whole headless session by another process until the screen shows it finished",
        value: Measure::Time(seen),
        samples: 1,
        goal: Measure::Time(alone_session + Duration::from_millis(500)),
        floor: Some((
            Measure::Time(alone_session),
            "the headless session alone, start to exit",
        )),
    });
    figures.push(Figure {
        name: "`monitor`'s share of a core while that session ran",
        value: share(during),
        samples: 1,
        goal: share(0.5),
        floor: Some((share(0.0), "the session's saves only need reading")),
    });
    Some(figures)
}

/// A participant at a terminal of their own, answering twice a second.
fn a_participant_answering(m: &mut Screen, sessions: &Path) -> Option<Vec<Figure>> {
    let mut figures = Vec::new();
    let mut answering = Vec::new();
    let mut after = Vec::new();
    for k in 0..3 {
        let id = format!("A{}", k + 2);
        let args: [&OsStr; 7] = [
            "run".as_ref(),
            "--participant".as_ref(),
            id.as_ref(),
            "--group".as_ref(),
            "control".as_ref(),
            "--sessions".as_ref(),
            sessions.as_os_str(),
        ];
        let mut p = Screen::spawn(&args)?;
        p.wait_for(Duration::from_secs(30), |t| t.contains("Welcome"))?;
        p.send(b"\r");
        p.watch_for(Duration::from_millis(500));
        p.send(b"\r");
        p.watch_for(Duration::from_millis(500));
        let c0 = m.cpu_ns()?;
        let t0 = Instant::now();
        for _ in 0..8 {
            p.send(b"\x1b[6~\r");
            let until = Instant::now() + Duration::from_millis(500);
            while Instant::now() < until {
                p.pump(Duration::from_millis(5));
                m.pump(Duration::from_millis(5));
            }
        }
        answering.push((m.cpu_ns()? - c0) as f64 / t0.elapsed().as_nanos() as f64);
        // Back to idle: the two seconds from 2 s after the last answer.
        m.watch_for(Duration::from_secs(2));
        after.push(m.core_share(Duration::from_secs(2))?);
        p.send(b"qy");
        p.watch_for(Duration::from_millis(500));
    }
    figures.push(Figure {
        name: "`monitor`'s share of a core while a participant answers twice a second",
        value: share(median_f(answering)?),
        samples: 3,
        goal: share(0.02),
        floor: Some((share(0.0), "two record saves a second to read")),
    });
    figures.push(Figure {
        name: "`monitor`'s share of a core 2–4 s after the last answer",
        value: share(median_f(after)?),
        samples: 3,
        goal: share(0.002),
        floor: Some((share(0.0), "nothing changes")),
    });
    Some(figures)
}

/// A 300 MB record (sparse): refused by its length before it is read, at the cost of an fstat.
fn oversize(dir: &Path) -> Vec<Figure> {
    let big = dir.join("big");
    let empty = dir.join("empty");
    let made = std::fs::create_dir_all(&big)
        .and_then(|()| std::fs::create_dir_all(&empty))
        .and_then(|()| File::create(big.join("p1.json")))
        .and_then(|f| f.set_len(300 << 20));
    if made.is_err() {
        return Vec::new();
    }
    let status = |d: &Path| {
        (0..11)
            .filter_map(|_| run(&["status".as_ref(), d.as_os_str()]))
            .collect::<Vec<_>>()
    };
    let (with, without) = (median(status(&big)), median(status(&empty)));
    let peak = |d: &Path| {
        let mut m = Screen::spawn(&["monitor".as_ref(), d.as_os_str()])?;
        m.wait_for(Duration::from_secs(30), |t| t.contains("participants in"))?;
        m.peak()
    };
    let mut figures = Vec::new();
    if let (Some(with), Some(without)) = (with, without) {
        figures.push(Figure {
            name: "`status` over a folder whose one record is 300 MB (refused by its length)",
            value: Measure::Time(with),
            samples: 11,
            goal: Measure::Time(without + Duration::from_millis(10)),
            floor: Some((Measure::Time(without), "`status` over an empty folder")),
        });
    }
    if let (Some(with), Some(without)) = (peak(&big), peak(&empty)) {
        figures.push(Figure {
            name: "`monitor`'s peak memory over that folder",
            value: Measure::Bytes(with),
            samples: 1,
            goal: Measure::Bytes(without + (1 << 20)),
            floor: Some((Measure::Bytes(without), "`monitor` over an empty folder")),
        });
    }
    figures
}
