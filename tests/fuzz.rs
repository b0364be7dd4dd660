//! Every reader of outside input, fed thousands of seeded mutations of a valid input: none may
//! panic, and none may take longer than a bound far above its normal time (a case over it is a
//! hang: the test aborts with that case). Mutations are both byte-level (flips, insertions,
//! deletions, truncations) and structural (a number replaced by an extreme, an array emptied or
//! repeated, a field removed), so that inputs reach the checks behind the parser.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

/// Far above any case's normal time (milliseconds in a debug build), far below CI's patience.
const HANG: Duration = Duration::from_secs(30);

const EXTREMES: [f64; 12] = [
    0.0, -1.0, 1e308, -1e308, 1.79e308, 1e12, 1e100, -1e155, 4e-320, 71.0, 1e6, 0.5,
];

/// A byte-level mutation of `text`.
fn mutate_bytes(text: &[u8], rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut b = text.to_vec();
    for _ in 0..rng.random_range(1..4) {
        if b.is_empty() {
            break;
        }
        let i = rng.random_range(0..b.len());
        match rng.random_range(0..5) {
            0 => b[i] ^= 1 << rng.random_range(0..8),
            1 => b.insert(i, *b"{}[]\",:0-e9\\\xff\n".choose(rng).unwrap()),
            2 => {
                let end = (i + rng.random_range(1..20)).min(b.len());
                b.drain(i..end);
            }
            3 => b.truncate(i),
            _ => {
                let end = (i + rng.random_range(1..40)).min(b.len());
                let piece = b[i..end].to_vec();
                b.splice(i..i, piece);
            }
        }
    }
    b
}

/// Runs `cases` mutations of `seed` through `read`, each under a watchdog.
fn fuzz(name: &str, seed: &str, cases: usize, read: impl Fn(&[u8])) {
    let original: Value = serde_json::from_str(seed).ok().unwrap_or(Value::Null);
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed ^ name.len() as u64);
    let current = Arc::new(Mutex::new(Vec::new()));
    let started = Arc::new(AtomicU64::new(u64::MAX));
    let clock = Instant::now();
    let (watch_current, watch_started) = (Arc::clone(&current), Arc::clone(&started));
    let name_owned = name.to_string();
    let done = Arc::new(std::sync::atomic::AtomicBool::new(false));
    let watch_done = Arc::clone(&done);
    let watchdog = std::thread::spawn(move || {
        while !watch_done.load(Ordering::Relaxed) {
            let at = watch_started.load(Ordering::Relaxed);
            if at != u64::MAX && clock.elapsed().as_millis() as u64 > at + HANG.as_millis() as u64 {
                let input = watch_current.lock().unwrap().clone();
                eprintln!(
                    "{name_owned}: a case ran over {HANG:?} (a hang): {:?}",
                    String::from_utf8_lossy(&input)
                );
                std::process::abort();
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    });
    for case in 0..cases {
        let input = if case % 2 == 0 && original != Value::Null {
            let mut v = original.clone();
            for _ in 0..rng.random_range(1..4) {
                mutate_json(&mut v, &mut rng);
            }
            serde_json::to_vec_pretty(&v).unwrap()
        } else {
            mutate_bytes(seed.as_bytes(), &mut rng)
        };
        *current.lock().unwrap() = input.clone();
        started.store(clock.elapsed().as_millis() as u64, Ordering::Relaxed);
        let outcome = catch_unwind(AssertUnwindSafe(|| read(&input)));
        started.store(u64::MAX, Ordering::Relaxed);
        if outcome.is_err() {
            done.store(true, Ordering::Relaxed);
            panic!(
                "{name}: case {case} panicked on {:?}",
                String::from_utf8_lossy(&input)
            );
        }
    }
    done.store(true, Ordering::Relaxed);
    watchdog.join().unwrap();
}

/// One structural change: a random node of the tree replaced, emptied, repeated or removed.
fn mutate_json(v: &mut Value, rng: &mut ChaCha8Rng) {
    let count = nodes(v);
    let k = rng.random_range(0..count);
    change_nth(v, k, rng);
}

fn nodes(v: &Value) -> usize {
    1 + match v {
        Value::Array(a) => a.iter().map(nodes).sum(),
        Value::Object(o) => o.values().map(nodes).sum(),
        _ => 0,
    }
}

/// Changes the `k`th node (pre-order); returns how many nodes remain to skip.
fn change_nth(v: &mut Value, k: usize, rng: &mut ChaCha8Rng) -> Option<usize> {
    if k == 0 {
        change(v, rng);
        return None;
    }
    let mut left = k - 1;
    let children: Vec<&mut Value> = match v {
        Value::Array(a) => a.iter_mut().collect(),
        Value::Object(o) => o.values_mut().collect(),
        _ => return Some(left),
    };
    for child in children {
        match change_nth(child, left, rng) {
            None => return None,
            Some(rest) => left = rest,
        }
    }
    Some(left)
}

fn change(target: &mut Value, rng: &mut ChaCha8Rng) {
    match target {
        Value::Number(_) | Value::Bool(_) | Value::Null => {
            *target = match rng.random_range(0..4) {
                0 => Value::from(*EXTREMES.choose(rng).unwrap()),
                1 => Value::from(u64::MAX),
                2 => Value::from(1u64 << 63),
                _ => Value::from(rng.random_range(-1000i64..1000)),
            }
        }
        Value::String(s) => {
            *s = ["", "S1", "S9", "../x", "\u{1b}[2J", "actions", "P1"]
                .choose(rng)
                .unwrap()
                .to_string()
        }
        Value::Array(a) => match rng.random_range(0..3) {
            0 => a.clear(),
            1 if !a.is_empty() => {
                let first = a[0].clone();
                a.extend(std::iter::repeat_n(first, rng.random_range(1..50)));
            }
            _ => {
                a.pop();
            }
        },
        Value::Object(o) => {
            let keys: Vec<String> = o.keys().cloned().collect();
            if let Some(k) = keys.choose(rng) {
                o.remove(k);
            }
        }
    }
}

fn utf8(b: &[u8]) -> Option<&str> {
    std::str::from_utf8(b).ok()
}

#[test]
fn eval_input() {
    let seed = r#"{"skill": {"kind": "line", "alpha": 3.14, "d": 5, "beta": 0.01}, "pairs": [{"state": [10, -20], "action": [-5, 8], "reward": -7}, {"state": [30, 3], "action": [1, 2]}], "starts": [[30, 30], [-10, 4]], "seed": 4}"#;
    fuzz("eval", seed, 1500, |input| {
        let _ = rewardlab::eval::run(input, &mut std::io::sink(), &mut |_| {});
    });
}

#[test]
fn protocol_file() {
    fuzz(
        "protocol",
        rewardlab::study::DEFAULT_PROTOCOL,
        1500,
        |input| {
            if let Some(text) = utf8(input) {
                let _ = rewardlab::study::Protocol::parse(text);
            }
        },
    );
}

#[test]
fn teachers_file() {
    let seed = serde_json::to_string(&rewardlab::simulate::Population::default()).unwrap();
    fuzz("teachers", &seed, 3000, |input| {
        if let Ok(p) = serde_json::from_slice::<rewardlab::simulate::Population>(input)
            && p.validate().is_ok()
        {
            // A valid population must also simulate: draws and rewards stay finite.
            let protocol = rewardlab::study::Protocol::default_protocol();
            let mut t = rewardlab::simulate::SimTeacher::novice(p, 1);
            let _ = rewardlab::simulate::run_session(
                &protocol,
                "F1",
                rewardlab::study::Group::Target,
                rewardlab::study::Assignment::Given,
                &mut t,
                0,
            );
        }
    });
}

#[test]
fn session_record() {
    let protocol = rewardlab::study::Protocol::default_protocol();
    let record =
        common::complete_session(&protocol, "R1", rewardlab::study::Group::Target, &|_, i| {
            i.round()
        });
    let seed = serde_json::to_string(&record).unwrap();
    fuzz("record", &seed, 600, |input| {
        if let Ok(r) = serde_json::from_slice::<rewardlab::study::Record>(input)
            && rewardlab::study::check(&r).is_ok()
        {
            // A record that passes its check must resume and analyse.
            let _ = rewardlab::study::Session::resume(r.clone(), "sim", 0);
            let _ = rewardlab::analysis::diagnose_record(&r);
        }
    });
}

#[test]
fn key_script() {
    let seed = "# welcome\nEnter\nEnter Left S-Left C-c Click@10,20 PageUp ? q y\n";
    fuzz("keys", seed, 5000, |input| {
        if let Some(text) = utf8(input) {
            let _ = rewardlab::tui::parse_keys(text);
        }
    });
}

#[test]
fn calibration_file() {
    let seed = serde_json::to_string(&rewardlab::robot::Calibration::default()).unwrap();
    fuzz("calibration", &seed, 5000, |input| {
        if let Ok(c) = serde_json::from_slice::<rewardlab::robot::Calibration>(input)
            && c.validate().is_ok()
        {
            for (_, corner) in c.named_corners() {
                assert!(corner.x.is_finite() && corner.y.is_finite() && corner.z.is_finite());
            }
        }
    });
}
