//! A terminal the test holds: a pseudo-terminal of 80×24 whose master the test reads and
//! writes, with a shell command running on its slave as the controlling terminal (`setsid -c`),
//! as sshd runs a participant's login; and the sessions running on this machine.

#![allow(dead_code)]

use std::io::{Read, Write};
use std::process::{Child, Command};
use std::time::Duration;

use serialport::{SerialPort, TTYPort};

/// The terminal and what runs on it.
pub struct Pty {
    /// The master side: what the participant's terminal emulator would hold.
    pub master: TTYPort,
    /// The shell running the command.
    pub child: Child,
    /// Everything the command wrote, so far.
    pub seen: Vec<u8>,
}

impl Pty {
    /// Runs `command` (bash) on a fresh 80×24 pseudo-terminal with `env` added.
    pub fn spawn(command: &str, env: &[(&str, &str)]) -> Pty {
        Pty::spawn_sized(command, env, 80, 24)
    }

    /// Runs `command` (bash) on a fresh pseudo-terminal of `cols`×`rows` with `env` added.
    pub fn spawn_sized(command: &str, env: &[(&str, &str)], cols: u16, rows: u16) -> Pty {
        let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
        master.set_timeout(Duration::from_millis(20)).unwrap();
        let path = slave.name().unwrap();
        // A new pseudo-terminal is 0×0.
        let (cols, rows) = (cols.to_string(), rows.to_string());
        let size = Command::new("stty")
            .args(["-F", &path, "cols", &cols, "rows", &rows])
            .status();
        assert!(
            size.unwrap().success(),
            "stty sets the pseudo-terminal's size"
        );
        let tty = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&path)
            .unwrap();
        // The master is inherited (it is not close-on-exec): the shell closes every descriptor
        // but the standard three, or the terminal could never go away.
        let inner = format!("for fd in $(seq 3 255); do eval \"exec $fd>&-\"; done; {command}");
        let child = Command::new("setsid")
            .args(["-c", "bash", "-c", &inner])
            .envs(env.iter().copied())
            .stdin(tty.try_clone().unwrap())
            .stdout(tty.try_clone().unwrap())
            .stderr(tty)
            .spawn()
            .expect("util-linux setsid");
        drop(slave);
        Pty {
            master,
            child,
            seen: Vec::new(),
        }
    }

    /// Reads what has come; answers a cursor-position query as a terminal emulator does.
    pub fn pump(&mut self, answer_cursor: bool) {
        let mut buf = [0u8; 4096];
        if let Ok(n) = self.master.read(&mut buf) {
            let from = self.seen.len().saturating_sub(3);
            self.seen.extend_from_slice(&buf[..n]);
            if answer_cursor && self.seen[from..].windows(4).any(|w| w == b"\x1b[6n") {
                self.master.write_all(b"\x1b[1;1R").unwrap();
            }
        }
    }

    /// Whether the output holds `bytes`.
    pub fn has(&self, bytes: &[u8]) -> bool {
        self.seen.windows(bytes.len()).any(|w| w == bytes)
    }
}

impl Pty {
    /// Waits until the output holds `text`, reading and answering cursor queries, for at most a
    /// minute; a timeout fails with what the terminal was sent.
    pub fn wait_text(&mut self, text: &str) {
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        while !self.has(text.as_bytes()) {
            assert!(
                std::time::Instant::now() < deadline,
                "timed out waiting for {text:?}; the terminal was sent {:?}",
                String::from_utf8_lossy(&self.seen)
            );
            self.pump(true);
        }
    }
}

/// The rewardlab processes running whose command line holds `needle` (a sessions folder).
pub fn sessions_running(needle: &str) -> Vec<u32> {
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let Ok(dir) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    dir.flatten()
        .filter_map(|e| {
            let pid: u32 = e.file_name().to_str()?.parse().ok()?;
            let cmd = std::fs::read(e.path().join("cmdline")).ok()?;
            let cmd = String::from_utf8_lossy(&cmd).replace('\0', " ");
            (cmd.starts_with(program) && cmd.contains(needle)).then_some(pid)
        })
        .collect()
}
