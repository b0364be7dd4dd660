//! The vendor's own uArm Swift Pro firmware (V4.10.0) on a simulated ATmega2560 board, its USB
//! serial port a pseudo-terminal: the most honest test partner the driver has. The board is not
//! part of the project: the program (`SWIFTPRO_SIM`, built from the workplace's harness) and the
//! firmware image (`SWIFTPRO_HEX`) are found through the environment, as `.ci/run` sets them.
//! Where they are missing the tests that need them say so on one line and do nothing else.

#![allow(dead_code)]

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Once;
use std::time::{Duration, Instant};

/// A running board; killed (and its pty link removed) when dropped.
pub struct Board {
    child: Option<Child>,
    /// The pty's path, as `--port` takes it.
    pub port: PathBuf,
    _dir: tempfile::TempDir,
}

/// The board's program and the firmware image, when this machine has both.
fn parts() -> Option<(PathBuf, PathBuf)> {
    let file = |var: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .filter(|p| p.is_file())
    };
    Some((file("SWIFTPRO_SIM")?, file("SWIFTPRO_HEX")?))
}

static SAID: Once = Once::new();

/// Says once, on the terminal itself (not captured by the test harness), why board tests did
/// nothing here.
fn say_skipped() {
    SAID.call_once(|| {
        let _ = writeln!(
            std::io::stderr(),
            "board tests skipped: set SWIFTPRO_SIM (the simulated Swift Pro board) and SWIFTPRO_HEX (its firmware image) to run them; .ci/run does (docs/arm.md, \"Testing without an arm\")"
        );
    });
}

impl Board {
    /// Starts a board with the firmware's `-w` (it waits for the host to open the port, so the
    /// whole banner is seen), bounded to `sim_seconds` of simulated time, with `extra` flags.
    /// `None` (after one line saying why) where the board is not available.
    pub fn start(extra: &[&str], sim_seconds: u32) -> Option<Board> {
        let Some((sim, hex)) = parts() else {
            say_skipped();
            return None;
        };
        let dir = tempfile::Builder::new()
            .prefix("rewardlab-board-")
            .tempdir()
            .unwrap();
        let port = dir.path().join("arm.pty");
        let child = Command::new(sim)
            .arg("-f")
            .arg(hex)
            .arg("-p")
            .arg(&port)
            .arg("-w")
            .arg("-t")
            .arg(sim_seconds.to_string())
            .args(extra)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the board's program starts");
        let mut board = Board {
            child: Some(child),
            port,
            _dir: dir,
        };
        board.wait_for_port();
        Some(board)
    }

    /// Polls (with a deadline) until the pty's link exists.
    fn wait_for_port(&mut self) {
        let deadline = Instant::now() + Duration::from_secs(30);
        while !self.port.exists() {
            if let Some(child) = self.child.as_mut()
                && let Ok(Some(status)) = child.try_wait()
            {
                panic!("the board exited before its port appeared: {status}");
            }
            assert!(Instant::now() < deadline, "the board's port never appeared");
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// The port's path as a string.
    pub fn port(&self) -> &str {
        self.port.to_str().unwrap()
    }

    /// Pulls the plug: the board's process is killed at once.
    pub fn unplug(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

impl Drop for Board {
    fn drop(&mut self) {
        self.unplug();
    }
}

/// Whether a path is the board's (for assertions on what a record names).
pub fn is_port(record_robot: &str, board: &Path) -> bool {
    record_robot.ends_with(board.to_str().unwrap())
}
