//! A terminal the test holds: a pseudo-terminal of 80×24 whose master the test reads and
//! writes, with a shell command running on its slave as the controlling terminal (`setsid -c`),
//! as sshd runs a participant's login; and the sessions running on this machine.

#![allow(dead_code)]

use std::io::{Read, Write};
use std::process::{Child, Command};
use std::time::Duration;

use rustix::event::{PollFd, PollFlags, Timespec};
use rustix::pty::OpenptFlags;

/// A pseudo-terminal's master side: reads and writes wait at most 20 ms (a write that cannot go
/// now is `TimedOut`). Unlike a serial port's read, a read here still returns what the program
/// wrote after it has closed the terminal (its last line, written just before it ended).
pub struct Master {
    file: std::fs::File,
}

impl Master {
    /// Waits up to 20 ms for `flags`; whether the terminal is ready (or hung up).
    fn ready(&self, flags: PollFlags) -> bool {
        let mut fds = [PollFd::new(&self.file, flags)];
        let wait = Timespec {
            tv_sec: 0,
            tv_nsec: 20_000_000,
        };
        matches!(rustix::event::poll(&mut fds, Some(&wait)), Ok(n) if n > 0)
    }
}

impl Read for Master {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if !self.ready(PollFlags::IN) {
            return Err(std::io::ErrorKind::TimedOut.into());
        }
        self.file.read(buf)
    }
}

impl Write for Master {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if !self.ready(PollFlags::OUT) {
            return Err(std::io::ErrorKind::TimedOut.into());
        }
        self.file.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The terminal and what runs on it.
pub struct Pty {
    /// The master side: what the participant's terminal emulator would hold.
    pub master: Master,
    /// The shell running the command.
    pub child: Child,
    /// Everything the command wrote, so far.
    pub seen: Vec<u8>,
    /// The screen a terminal emulator would show after `seen` (for terminals small enough to
    /// hold in memory).
    pub screen: Option<vt100::Parser>,
}

impl Pty {
    /// Runs `command` (bash) on a fresh 80×24 pseudo-terminal with `env` added.
    pub fn spawn(command: &str, env: &[(&str, &str)]) -> Pty {
        Pty::spawn_sized(command, env, 80, 24)
    }

    /// Runs `command` (bash) on a fresh pseudo-terminal of `cols`×`rows` with `env` added.
    pub fn spawn_sized(command: &str, env: &[(&str, &str)], cols: u16, rows: u16) -> Pty {
        let flags = OpenptFlags::RDWR | OpenptFlags::NOCTTY | OpenptFlags::CLOEXEC;
        let fd = rustix::pty::openpt(flags).expect("a pseudo-terminal");
        rustix::pty::grantpt(&fd).unwrap();
        rustix::pty::unlockpt(&fd).unwrap();
        let path = rustix::pty::ptsname(&fd, Vec::new()).unwrap();
        let path = path.to_str().unwrap().to_string();
        let master = Master {
            file: std::fs::File::from(fd),
        };
        // A new pseudo-terminal is 0×0.
        let (col_text, row_text) = (cols.to_string(), rows.to_string());
        let size = Command::new("stty")
            .args(["-F", &path, "cols", &col_text, "rows", &row_text])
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
        // Every descriptor but the standard three is closed in the shell (the master is
        // close-on-exec already), or the terminal could never go away.
        let inner = format!("for fd in $(seq 3 255); do eval \"exec $fd>&-\"; done; {command}");
        let child = Command::new("setsid")
            .args(["-c", "bash", "-c", &inner])
            .envs(env.iter().copied())
            .stdin(tty.try_clone().unwrap())
            .stdout(tty.try_clone().unwrap())
            .stderr(tty)
            .spawn()
            .expect("util-linux setsid");
        let small = u32::from(cols) * u32::from(rows) <= 100_000;
        let nonzero = |n| std::num::NonZeroU16::new(n).expect("a terminal of at least 1×1");
        Pty {
            master,
            child,
            seen: Vec::new(),
            screen: small.then(|| vt100::Parser::new(nonzero(rows), nonzero(cols), 0)),
        }
    }

    /// Reads what has come; answers a cursor-position query as a terminal emulator does.
    pub fn pump(&mut self, answer_cursor: bool) {
        let mut buf = [0u8; 4096];
        if let Ok(n) = self.master.read(&mut buf) {
            let from = self.seen.len().saturating_sub(3);
            self.seen.extend_from_slice(&buf[..n]);
            if let Some(screen) = &mut self.screen {
                screen.process(&buf[..n]);
            }
            if answer_cursor && self.seen[from..].windows(4).any(|w| w == b"\x1b[6n") {
                self.master.write_all(b"\x1b[1;1R").unwrap();
            }
        }
    }

    /// Whether the output holds `bytes`.
    pub fn has(&self, bytes: &[u8]) -> bool {
        self.find(bytes).is_some()
    }

    /// Where in the output `bytes` first is.
    pub fn find(&self, bytes: &[u8]) -> Option<usize> {
        self.seen.windows(bytes.len()).position(|w| w == bytes)
    }
}

impl Pty {
    /// Row `row` of the screen as a terminal emulator shows it now.
    pub fn row(&self, row: u16) -> String {
        let screen = self
            .screen
            .as_ref()
            .expect("a terminal small enough to emulate");
        let (_, cols) = screen.screen().size();
        screen
            .screen()
            .rows(0, cols.get())
            .nth(usize::from(row))
            .unwrap_or_default()
    }

    /// Sends `bytes` as one burst, reading the program's output meanwhile (a program blocked
    /// writing its screen reads no more keys).
    pub fn send_burst(&mut self, mut bytes: &[u8]) {
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        while !bytes.is_empty() {
            assert!(
                std::time::Instant::now() < deadline,
                "the program stopped reading keys"
            );
            match self.master.write(bytes) {
                Ok(n) => bytes = &bytes[n..],
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(e) => panic!("writing to the terminal: {e}"),
            }
            self.pump(true);
        }
    }

    /// Waits until `ready` holds of the terminal, reading and answering cursor queries, for at
    /// most a minute; a timeout fails with the screen shown.
    pub fn wait_screen(&mut self, what: &str, ready: impl Fn(&Pty) -> bool) {
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        while !ready(self) {
            assert!(
                std::time::Instant::now() < deadline,
                "timed out waiting for {what}; the screen shows:\n{}",
                self.screen
                    .as_ref()
                    .map(|s| s.screen().contents())
                    .unwrap_or_default()
            );
            self.pump(true);
        }
    }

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

impl Pty {
    /// Waits at most 10 s for the program to end, reading its output meanwhile (a program
    /// blocked writing to its terminal never ends); its exit status.
    pub fn wait_exit(&mut self, what: &str) -> std::process::ExitStatus {
        let deadline = std::time::Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            assert!(
                std::time::Instant::now() < deadline,
                "{what} did not end it"
            );
            self.pump(false);
        }
    }
}
