//! The uArm driver against an emulated firmware on a pseudo-terminal: both reply styles, a
//! full trajectory, every fault, the emergency stop, and `rewardlab robot check`.

mod emulator;

use std::time::Duration;

use emulator::{Options, Style, start};
use rewardlab::math::State;
use rewardlab::robot::Calibration;
use rewardlab::robot::gcode::Firmware;
use rewardlab::robot::{Outcome, Robot};
use rewardlab::robot::{Timeouts, Uarm, UarmError, open_port};

/// Timeouts for tests that expect an answer: generous, since an answer ends the wait at once and
/// a busy machine can delay the emulator's thread by seconds.
fn patient() -> Timeouts {
    Timeouts {
        command: Duration::from_secs(10),
        motion: Duration::from_secs(10),
        ready: Duration::from_secs(20),
    }
}

/// Timeouts for tests whose point is that the wait runs out (silence, a mute arm).
fn impatient() -> Timeouts {
    Timeouts {
        command: Duration::from_millis(500),
        motion: Duration::from_millis(800),
        ready: Duration::from_millis(1500),
    }
}

fn connect(emu: &emulator::Emulator) -> Result<Uarm<Box<dyn serialport::SerialPort>>, UarmError> {
    connect_with(emu, patient())
}

fn connect_with(
    emu: &emulator::Emulator,
    timeouts: Timeouts,
) -> Result<Uarm<Box<dyn serialport::SerialPort>>, UarmError> {
    let port = open_port(&emu.path).expect("the pty opens like a serial port");
    Uarm::connect(port, &emu.path, Calibration::default(), timeouts)
}

fn trajectory() -> Vec<State> {
    // A spiral into the target, as a learnt policy would draw it.
    (0..100)
        .map(|k| {
            let a = k as f64 * 0.3;
            let r = 60.0 * 0.97f64.powi(k);
            State::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

#[test]
fn connects_to_v4_with_its_banner() {
    let emu = start(Options::default());
    let arm = connect(&emu).unwrap();
    assert_eq!(arm.version(), "V4.10.0");
    assert_eq!(arm.device(), "SwiftPro");
    assert_eq!(arm.firmware(), Firmware::V4);
}

#[test]
fn connects_to_v3_without_a_banner_and_uses_its_reach_flag() {
    let emu = start(Options {
        style: Style::V3,
        banner: false,
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    assert_eq!(arm.version(), "V3.2.0");
    assert_eq!(arm.firmware(), Firmware::V3);
    arm.check_reach().unwrap();
    assert!(
        emu.commands()
            .iter()
            .any(|c| c.starts_with("M2222") && c.ends_with("S0"))
    );
}

#[test]
fn follows_a_whole_trajectory_one_move_at_a_time_on_v4() {
    let emu = start(Options {
        move_time: Duration::from_millis(3),
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let mut seen = Vec::new();
    let report = arm.follow(&trajectory(), &mut |k| {
        seen.push(k);
        true
    });
    assert_eq!(report.outcome, Outcome::Completed);
    assert_eq!(report.reached, 100);
    // Asked while each move is under way too (a prompt stop): the counts rise one by one.
    seen.dedup();
    assert_eq!(seen, (0..=100).collect::<Vec<_>>());
    assert_eq!(emu.moves().len(), 100);
    // V4.10.0 answers the first of two queued moves only when both have arrived (seen on the
    // vendor's firmware, tests/firmware.rs): one at a time.
    let max = emu.log.lock().unwrap().max_outstanding;
    assert_eq!(max, 1, "outstanding moves: {max}");
    // The first waypoint (60, 0) maps to robot (200, −60) at Z = 100 (screen-right = −Y).
    assert_eq!(emu.moves()[0], "G0 X200.00 Y-60.00 Z100.00 F200.00");
}

#[test]
fn v3_waits_for_arrival_after_the_last_ok() {
    let emu = start(Options {
        style: Style::V3,
        banner: false,
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let report = arm.follow(&trajectory()[..10], &mut |_| true);
    assert_eq!(report.outcome, Outcome::Completed);
    assert!(
        emu.commands().last().unwrap().starts_with("P2220"),
        "polled the position"
    );
}

#[test]
fn waypoints_are_clamped_to_the_workspace() {
    let emu = start(Options::default());
    let mut arm = connect(&emu).unwrap();
    let report = arm.follow(&[State::new(500.0, -900.0)], &mut |_| true);
    assert_eq!(report.outcome, Outcome::Completed);
    // (70, −70) → robot X = 200 − 70, Y = 0 − 70.
    assert_eq!(emu.moves()[0], "G0 X130.00 Y-70.00 Z100.00 F200.00");
}

#[test]
fn unreachable_corners_are_refused_before_any_move() {
    let emu = start(Options {
        reach_x: (150.0, 400.0),
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let err = arm.check_reach().unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, UarmError::Unreachable(_)));
    assert!(
        msg.contains("bottom left (arm X130 Y70 Z100)") && msg.contains("--uarm-centre"),
        "{msg}"
    );
    assert!(emu.moves().is_empty());
}

#[test]
fn silence_and_garbage_are_not_a_uarm() {
    for opts in [
        Options {
            silent: true,
            ..Options::default()
        },
        Options {
            garbage: true,
            banner: false,
            ..Options::default()
        },
    ] {
        let emu = start(opts);
        let err = connect_with(&emu, impatient()).unwrap_err();
        assert!(matches!(err, UarmError::NotAUarm(_)), "{err}");
        assert!(err.to_string().contains("robot list"));
    }
}

#[test]
fn no_external_power_says_what_to_do() {
    let emu = start(Options {
        power: false,
        ..Options::default()
    });
    let err = connect(&emu).unwrap_err();
    assert!(err.to_string().contains("power supply"), "{err}");
}

#[test]
fn error_replies_become_faults_with_their_meaning() {
    for (code, words) in [
        (22, "out of the arm's reach"),
        (24, "no external power"),
        (27, "detached"),
        (25, "failed"),
    ] {
        let emu = start(Options {
            fail: Some(("G0".into(), code)),
            ..Options::default()
        });
        let mut arm = connect(&emu).unwrap();
        let report = arm.follow(&trajectory(), &mut |_| true);
        match report.outcome {
            Outcome::Fault(msg) => assert!(msg.contains(words), "E{code}: {msg}"),
            other => panic!("E{code}: {other:?}"),
        }
        assert_eq!(report.reached, 0);
    }
}

#[test]
fn chatter_and_replies_to_ids_never_sent_are_ignored() {
    let emu = start(Options {
        chatter: true,
        stray_replies: true,
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let report = arm.follow(&trajectory(), &mut |_| true);
    assert_eq!(report.outcome, Outcome::Completed);
    assert_eq!(report.reached, 100);
}

#[test]
fn a_port_that_vanishes_mid_trajectory_is_a_fault_that_says_so() {
    let emu = start(Options {
        hang_up_after_moves: Some(30),
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let report = arm.follow(&trajectory(), &mut |_| true);
    assert!(report.reached < 30, "reached {}", report.reached);
    match report.outcome {
        Outcome::Fault(msg) => assert!(
            msg.contains("connection to the arm was lost") && msg.contains("USB"),
            "{msg}"
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn no_reply_in_time_is_a_fault_that_says_so() {
    let emu = start(Options {
        mute_after_moves: Some(5),
        ..Options::default()
    });
    let mut arm = connect_with(&emu, impatient()).unwrap();
    let report = arm.follow(&trajectory(), &mut |_| true);
    assert_eq!(report.reached, 5);
    match report.outcome {
        Outcome::Fault(msg) => assert!(msg.contains("no reply from the arm"), "{msg}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_emergency_stop_halts_and_aborts_at_once() {
    let emu = start(Options {
        move_time: Duration::from_millis(2),
        ..Options::default()
    });
    let mut arm = connect(&emu).unwrap();
    let report = arm.follow(&trajectory(), &mut |k| k < 10);
    assert_eq!(report.outcome, Outcome::Stopped);
    assert_eq!(report.reached, 10);
    let commands = emu.commands();
    let hold = commands
        .iter()
        .position(|c| c == "HOLD")
        .expect("feed hold sent");
    assert_eq!(commands[hold + 1], "RESET", "then reset and abort");
    assert!(emu.moves().len() <= 12, "no more moves after the stop");
}

#[test]
fn a_port_that_does_not_exist_says_so() {
    let err = open_port("/dev/no-such-uarm").unwrap_err();
    assert!(err.to_string().contains("robot list"), "{err}");
}

#[test]
fn robot_check_connects_checks_reach_and_traces_the_border() {
    let emu = start(Options::default());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["robot", "check", "--port", &emu.path])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for words in ["SwiftPro", "V4.10.0", "power", "reach", "border", "centre"] {
        assert!(stdout.contains(words), "{words}: {stdout}");
    }
    let moves = emu.moves();
    // Centre, the four corners, the first corner again, the centre.
    assert_eq!(moves.len(), 7, "{moves:?}");
    assert_eq!(moves[0], "G0 X200.00 Y0.00 Z100.00 F200.00");
    assert_eq!(moves[6], moves[0]);
}

#[test]
fn robot_check_fails_when_the_workspace_is_out_of_reach() {
    let emu = start(Options {
        reach_x: (150.0, 400.0),
        ..Options::default()
    });
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["robot", "check", "--port", &emu.path])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be reached"));
    assert!(emu.moves().is_empty());
}

#[test]
fn a_headless_session_runs_on_the_arm_from_the_command_line() {
    let emu = start(Options::default());
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let keys = dir.join("keys");
    std::fs::write(
        &keys,
        "Enter Enter Enter Enter Enter Enter Enter Enter Enter Enter",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "run",
            "--participant",
            "C1",
            "--group",
            "control",
            "--headless",
            "--allow-partial",
            "--uarm-z",
            "120",
        ])
        .arg("--robot")
        .arg(format!("uarm:{}", emu.path))
        .arg("--keys")
        .arg(&keys)
        .arg("--sessions")
        .arg(dir.join("sessions"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sessions/C1.json")).unwrap())
            .unwrap();
    assert_eq!(
        record["phases"][0]["result"]["robot"]["outcome"],
        "completed"
    );
    assert_eq!(
        record["sittings"][0]["robot_settings"]["calibration"]["z"],
        120.0
    );
    assert!(emu.moves().iter().all(|m| m.contains("Z120.00")));
}

#[test]
fn a_robot_that_cannot_be_reached_stops_the_command_before_the_session() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "run",
            "--participant",
            "N1",
            "--robot",
            "uarm:/dev/no-such-arm",
            "--sessions",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("/dev/no-such-arm") && stderr.contains("robot list"),
        "{stderr}"
    );
    assert!(!dir.join("N1.json").exists());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "run",
            "--robot",
            "uarm:/dev/x",
            "--uarm-centre",
            "200",
            "--sessions",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--uarm-centre"));
}

#[test]
fn robot_list_runs_without_an_arm() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["robot", "list"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    // Either the ports found (each with its kind) or the plain statement that there are none.
    assert!(!stdout.trim().is_empty());
    assert!(
        stdout.contains("no serial ports found") || stdout.lines().all(|l| l.contains("  ")),
        "{stdout}"
    );
}
