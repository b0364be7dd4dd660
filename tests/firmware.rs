//! The driver against the vendor's own Swift Pro firmware (V4.10.0) on a simulated board
//! (`tests/board`): every reply here is written by the vendor's code. What the board cannot do
//! (V3 firmware, garbage, floods, silence, power lost mid-run) is left to the emulator's tests
//! (`tests/uarm.rs`, `tests/session_uarm.rs`).

mod board;
mod common;

use std::io::{Read, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use board::Board;
use rewardlab::math::{State, WORKSPACE_HALF};
use rewardlab::robot::Calibration;
use rewardlab::robot::gcode::{self, Body, Line, Report};
use rewardlab::robot::{Outcome, Robot};
use rewardlab::robot::{Timeouts, Uarm, UarmError, open_port};

/// Generous: the board runs on a shared machine.
fn timeouts() -> Timeouts {
    Timeouts {
        command: Duration::from_secs(20),
        motion: Duration::from_secs(30),
        ready: Duration::from_secs(30),
    }
}

fn connect(board: &Board, calibration: Calibration) -> Uarm<Box<dyn serialport::SerialPort>> {
    Uarm::connect(
        open_port(board.port()).unwrap(),
        board.port(),
        calibration,
        timeouts(),
    )
    .unwrap()
}

fn rewardlab(args: &[&str]) -> std::process::Output {
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // A whole session on the simulated board takes tens of seconds idle and several times that
    // with the cores busy: only five minutes without an end is a hang.
    common::wait_at_most(child, 300)
}

/// `rewardlab run --headless` on the board: `script` as the key script, the record in `dir`.
fn run_on_board(
    board: &Board,
    dir: &std::path::Path,
    participant: &str,
    script: &str,
    extra: &[&str],
) -> std::process::Output {
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, script).unwrap();
    let robot = format!("uarm:{}", board.port());
    let mut args = vec![
        "run",
        "--robot",
        &robot,
        "--keys",
        keys.to_str().unwrap(),
        "--headless",
        "--allow-partial",
        "--participant",
        participant,
        "--sessions",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    rewardlab(&args)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn a_healthy_board_is_a_v4_arm_and_reports_where_it_was_sent_within_1_mm() {
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    let c = Calibration::default();
    let mut arm = connect(&board, c);
    assert_eq!(arm.version(), "V4.10.0");
    assert_eq!(arm.firmware(), gcode::Firmware::V4);
    assert_eq!(arm.device(), "SwiftPro");
    arm.check_reach().unwrap();
    let h = WORKSPACE_HALF;
    for x in [
        (0.0, 0.0),
        (-h, -h),
        (h, -h),
        (h, h),
        (-h, h),
        (20.0, -35.0),
    ] {
        let x = State::new(x.0, x.1);
        arm.move_to(x).unwrap();
        let (got, want) = (arm.position().unwrap(), c.to_robot(x));
        let off =
            ((got.x - want.x).powi(2) + (got.y - want.y).powi(2) + (got.z - want.z).powi(2)).sqrt();
        assert!(
            off <= 1.0,
            "at {x:?}: the firmware says {got:?}, sent {want:?}"
        );
    }
}

#[test]
fn robot_check_passes_on_a_healthy_board() {
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    let out = rewardlab(&["robot", "check", "--port", board.port()]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", text(&out.stderr));
    for words in [
        "SwiftPro",
        "V4.10.0",
        "external power: on",
        "four workspace corners reachable",
        "border: traced",
        "ready for a session",
    ] {
        assert!(stdout.contains(words), "{words}: {stdout}");
    }
}

#[test]
fn a_whole_headless_session_runs_on_the_board() {
    let Some(board) = Board::start(&[], 900) else {
        return;
    };
    let dir = common::Temp::new();
    let mut script = String::from("Enter\n");
    for phase in 0..9 {
        script += &common::phase_keys((2..=6).contains(&phase), "PageDown Left");
    }
    let started = Instant::now();
    let out = run_on_board(&board, &dir, "FW1", &script, &["--group", "target"]);
    let took = started.elapsed();
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let record: rewardlab::study::Record =
        serde_json::from_str(&std::fs::read_to_string(dir.join("FW1.json")).unwrap()).unwrap();
    assert_eq!(record.status, rewardlab::study::Status::Complete);
    for phase in &record.phases {
        let run = phase.result.as_ref().unwrap().robot.as_ref().unwrap();
        assert!(board::is_port(&run.robot, &board.port), "{}", run.robot);
        assert_eq!(run.outcome, rewardlab::robot::Outcome::Completed);
        assert_eq!(run.reached, run.planned.len());
        // What the arm was sent is clamped to the workspace the calibration places.
        assert!(
            run.planned
                .iter()
                .all(|p| p.iter().all(|v| v.abs() <= WORKSPACE_HALF))
        );
    }
    // Informational: the board free-running (about 3–4× a real arm).
    let _ = writeln!(
        std::io::stderr(),
        "board session: 9 phases in {:.1} s wall",
        took.as_secs_f64()
    );
}

#[test]
fn without_12_volts_the_session_is_refused_before_it_starts() {
    let Some(board) = Board::start(&["-P", "0"], 120) else {
        return;
    };
    let dir = common::Temp::new();
    let out = run_on_board(&board, &dir, "NP1", "Enter\n", &[]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("power supply"), "{stderr}");
    assert!(
        !dir.join("NP1.json").exists(),
        "no record for a session that never began"
    );
}

#[test]
fn the_board_unplugged_mid_run_is_a_fault_not_a_hang() {
    let Some(board) = Board::start(&[], 300) else {
        return;
    };
    let mut arm = connect(&board, Calibration::default());
    let board = Arc::new(Mutex::new(board));
    let h = WORKSPACE_HALF;
    let waypoints: Vec<State> = (0..40)
        .map(|k| {
            if k % 2 == 0 {
                State::new(-h, -h)
            } else {
                State::new(h, h)
            }
        })
        .collect();
    let unplugger = Arc::clone(&board);
    let started = Instant::now();
    let report = arm.follow(&waypoints, &mut |reached| {
        if reached == 2 {
            unplugger.lock().unwrap().unplug();
        }
        true
    });
    assert!(started.elapsed() < Duration::from_secs(120), "no hang");
    let Outcome::Fault(why) = &report.outcome else {
        panic!("{report:?}")
    };
    assert!(
        why.contains("connection to the arm was lost") || why.contains("did not answer"),
        "{why}"
    );
    assert!(
        report.reached >= 2 && report.reached < waypoints.len(),
        "{report:?}"
    );
}

#[test]
fn the_board_unplugged_during_a_session_is_the_fault_screen_and_the_session_resumes() {
    let dir = common::Temp::new();
    let log = dir.join("uart.log");
    let Some(board) = Board::start(&["-l", log.to_str().unwrap()], 300) else {
        return;
    };
    let arm = connect(&board, Calibration::default());
    let mut ctx = common::context(&dir, Some(rewardlab::study::Group::Control));
    ctx.arm().replace(Box::new(arm));
    // Pull the plug once the robot's run of P1 is under way (its third move sent).
    let board = Arc::new(Mutex::new(board));
    let unplugger = Arc::clone(&board);
    let watcher = std::thread::spawn(move || {
        let deadline = Instant::now() + Duration::from_secs(120);
        while Instant::now() < deadline {
            let sent = std::fs::read_to_string(&log).unwrap_or_default();
            if sent.lines().filter(|l| l.contains("G0 X")).count() >= 3 {
                unplugger.lock().unwrap().unplug();
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    });
    let p1 = "Enter Enter Enter Enter Enter Enter Enter Enter Enter Enter";
    let run = common::play(&mut ctx, Some("UP1"), p1, (80, 24)).unwrap();
    assert!(watcher.join().unwrap(), "the run never got under way");
    assert!(run.screen.contains("fault"), "{}", run.screen);
    let record = run.record.unwrap();
    let robot = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert!(
        robot.outcome.to_string().starts_with("fault: "),
        "{}",
        robot.outcome
    );
    assert!(robot.reached < robot.planned.len(), "{robot:?}");
    // Every answer is on disk, and the session resumes (with the simulated robot) at P2.
    drop(ctx);
    let saved: rewardlab::study::Record =
        serde_json::from_str(&std::fs::read_to_string(dir.join("UP1.json")).unwrap()).unwrap();
    assert!(saved.phases[0].pairs.iter().all(|p| p.reward.is_some()));
    let mut ctx = common::context(&dir, None);
    let resumed = common::play(&mut ctx, Some("UP1"), "", (80, 24)).unwrap();
    assert!(resumed.screen.contains("P2"), "{}", resumed.screen);
}

#[test]
fn a_corner_out_of_reach_is_named_with_what_to_change() {
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    // The workspace's centre 330 mm in front of the base: its far corners are out of reach.
    let c = Calibration {
        centre: [330.0, 0.0],
        ..Calibration::default()
    };
    let mut arm = connect(&board, c);
    let e = arm.check_reach().unwrap_err();
    assert!(matches!(e, UarmError::Unreachable(_)), "{e}");
    let message = e.to_string();
    assert!(
        message.contains("top right") && message.contains("top left"),
        "{message}"
    );
    assert!(
        !message.contains("bottom left"),
        "the near corners are in reach: {message}"
    );
    assert!(message.contains("--uarm-centre"), "{message}");
    drop(arm);
    drop(board);
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    let out = rewardlab(&[
        "robot",
        "check",
        "--port",
        board.port(),
        "--uarm-centre",
        "330,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("top right"),
        "{}",
        text(&out.stderr)
    );
}

/// The simulated time (s) of the first line of the board's UART log that contains `what`.
fn logged_at(log: &str, what: &str) -> Option<f64> {
    log.lines()
        .find(|l| l.contains(what))
        .and_then(|l| l.strip_prefix('[')?.split(']').next()?.trim().parse().ok())
}

#[test]
fn a_stop_during_a_move_halts_the_arm_within_0_3_s_short_of_its_target() {
    let dir = common::Temp::new();
    let log = dir.join("uart.log");
    let Some(board) = Board::start(&["-r", "-l", log.to_str().unwrap()], 120) else {
        return;
    };
    let c = Calibration::default();
    let mut arm = connect(&board, c);
    let h = WORKSPACE_HALF;
    arm.move_to(State::new(-h, -h)).unwrap();
    // Stop 150 ms into the second of three long moves, as Space would.
    let far = State::new(h, h);
    let mut first_arrival: Option<Instant> = None;
    let mut asked: Option<Duration> = None;
    let report = arm.follow(
        &[State::new(h, -h), far, State::new(-h, h)],
        &mut |reached| {
            if reached >= 1 {
                let at = *first_arrival.get_or_insert_with(Instant::now);
                let go_on = at.elapsed() < Duration::from_millis(150);
                if !go_on && asked.is_none() {
                    asked = Some(at.elapsed());
                }
                return go_on;
            }
            true
        },
    );
    assert_eq!(report.outcome, Outcome::Stopped, "{report:?}");
    assert_eq!(report.reached, 1, "{report:?}");
    let at = arm.position().unwrap();
    let target = c.to_robot(far);
    let left = ((at.x - target.x).powi(2) + (at.y - target.y).powi(2)).sqrt();
    assert!(
        left > 20.0,
        "stopped at {at:?}, not at the far corner {target:?}"
    );
    // It takes commands again.
    arm.move_to(State::zeros()).unwrap();
    drop(arm);
    drop(board);
    // In the board's own (simulated) time: the hold and reset arrive, and motion stops. The
    // board's log stamps the host's bytes by the chunk they came in, and the stop came in the
    // chunk of the second move's G0, `asked` later in wall time. The board runs at most at real
    // time (`-r`), so in its time the stop arrived at most `asked` after that stamp, however
    // late a busy machine made the driver ask: what remains is the halt itself.
    let asked = asked.expect("the stop was asked for").as_secs_f64();
    let log = std::fs::read_to_string(&log).unwrap();
    let sent = logged_at(&log, "!\\x18").unwrap_or_else(|| panic!("the stop was sent: {log}"));
    let halted = log
        .lines()
        .filter_map(|l| {
            Some((
                l.strip_prefix('[')?
                    .split(']')
                    .next()?
                    .trim()
                    .parse::<f64>()
                    .ok()?,
                l,
            ))
        })
        .find(|(t, l)| *t >= sent && l.contains("@9 V0"))
        .map(|(t, _)| t)
        .expect("the firmware said the motion stopped");
    assert!(
        halted - sent < asked + 0.3,
        "{:.3} s from the second move's command to the halt, the stop asked {asked:.3} s after it",
        halted - sent
    );
}

/// Raw lines to and from the board, for what the firmware itself does.
struct Raw {
    port: Box<dyn serialport::SerialPort>,
    buffer: Vec<u8>,
}

impl Raw {
    fn open(board: &Board) -> Raw {
        let mut raw = Raw {
            port: open_port(board.port()).unwrap(),
            buffer: Vec::new(),
        };
        // The banner ends with `@5 V1` once the board is up.
        raw.until(|l| l.starts_with("@5"));
        raw
    }

    fn send(&mut self, line: &str) {
        self.port.write_all(line.as_bytes()).unwrap();
        self.port.flush().unwrap();
    }

    /// Lines until one satisfies `last` (included), within a deadline.
    fn until(&mut self, last: impl Fn(&str) -> bool) -> Vec<String> {
        let deadline = Instant::now() + Duration::from_secs(30);
        let mut lines = Vec::new();
        loop {
            if let Some(end) = self.buffer.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.buffer.drain(..=end).collect();
                let line = String::from_utf8_lossy(&line).trim_end().to_string();
                let done = last(&line);
                lines.push(line);
                if done {
                    return lines;
                }
                continue;
            }
            assert!(Instant::now() < deadline, "no such line; got {lines:?}");
            let mut chunk = [0u8; 256];
            match self.port.read(&mut chunk) {
                Ok(n) => self.buffer.extend_from_slice(&chunk[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(e) => panic!("{e}"),
            }
        }
    }
}

#[test]
fn what_the_firmware_really_sends_is_read_as_the_driver_expects() {
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    let mut raw = Raw::open(&board);
    // A malformed line: the tag alone, no `ok` and no code; the driver calls it not understood.
    raw.send("#10 FOO BAR\n");
    let lines = raw.until(|l| l.starts_with("$10"));
    assert_eq!(
        gcode::parse_line(lines.last().unwrap()),
        Line::Reply {
            id: Some(10),
            body: Body::Empty
        }
    );
    // Values missing: a debug line first, then E21.
    raw.send("#12 M2222 X200\n");
    let lines = raw.until(|l| l.starts_with("$12"));
    assert!(lines.iter().any(|l| l == "sscanf 1"), "{lines:?}");
    for l in &lines[..lines.len() - 1] {
        assert!(matches!(gcode::parse_line(l), Line::Chatter(_)), "{l}");
    }
    assert_eq!(
        gcode::parse_line(lines.last().unwrap()),
        Line::Reply {
            id: Some(12),
            body: Body::Error(gcode::ErrorCode(21))
        }
    );
    // A line that starts with none of # G M P S $ gets no reply: the next request's reply is
    // the first line back.
    raw.send("hello there\n#13 P2203\n");
    let lines = raw.until(|l| l.starts_with("$13"));
    assert_eq!(lines, ["$13 ok V4.10.0"], "{lines:?}");
    // Position reports between replies, when reporting is on: reports, never replies.
    raw.send("#21 M2120 V0.2\n");
    raw.until(|l| l.starts_with("$21"));
    let lines = raw.until(|l| l.starts_with("@3"));
    assert!(matches!(
        gcode::parse_line(lines.last().unwrap()),
        Line::Report(Report::Position(_))
    ));
    raw.send("#22 M2120 V0\n");
    raw.until(|l| l.starts_with("$22"));
}

#[test]
fn real_time_bytes_act_anywhere_in_a_line_so_no_command_the_driver_builds_holds_one() {
    let Some(board) = Board::start(&[], 120) else {
        return;
    };
    let mut raw = Raw::open(&board);
    // `!` inside a line is taken out and acts as feed hold at once: `ok @9 V0`, as the
    // firmware's source says; the rest of the line is still a request.
    raw.send("#30 P22!03\n");
    let lines = raw.until(|l| l.starts_with("$30"));
    assert!(lines.iter().any(|l| l.contains("@9")), "{lines:?}");
    // Every command the driver builds is free of them, whatever the numbers.
    let p = gcode::Point {
        x: -123.456,
        y: 1e-9,
        z: 99.999,
    };
    for command in [
        gcode::move_to(p, 200.0),
        gcode::reachable(p, gcode::Firmware::V4),
        gcode::POSITION.to_string(),
        gcode::POWER.to_string(),
    ] {
        assert!(
            !command
                .bytes()
                .any(|b| matches!(b, b'?' | b'~' | b'!' | gcode::RESET)),
            "{command}"
        );
    }
}
