//! A program of this binary on a pseudo-terminal of 80×24, as a user's terminal runs it: its
//! screen emulated (vt100), its CPU time and peak memory read from /proc.

use std::ffi::OsStr;
use std::fs::File;
use std::io::{Read, Write};
use std::num::NonZeroU16;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use rustix::pty::OpenptFlags;

/// A program of this binary on a pseudo-terminal of 80×24, its screen emulated.
pub(super) struct Screen {
    master: File,
    parser: vt100::Parser,
    child: Child,
}

impl Screen {
    /// Runs this binary with `args` as the session leader of a new pseudo-terminal.
    pub(super) fn spawn<S: AsRef<OsStr>>(args: &[S]) -> Option<Screen> {
        let flags = OpenptFlags::RDWR | OpenptFlags::NOCTTY | OpenptFlags::CLOEXEC;
        let master = rustix::pty::openpt(flags).ok()?;
        rustix::pty::grantpt(&master).ok()?;
        rustix::pty::unlockpt(&master).ok()?;
        let name = rustix::pty::ptsname(&master, Vec::new()).ok()?;
        let slave = File::options()
            .read(true)
            .write(true)
            .open(name.to_str().ok()?)
            .ok()?;
        let size = rustix::termios::Winsize {
            ws_row: 24,
            ws_col: 80,
            ws_xpixel: 0,
            ws_ypixel: 0,
        };
        rustix::termios::tcsetwinsize(&slave, size).ok()?;
        // util-linux's setsid makes the terminal the program's controlling one, as a login does
        // (no fork: a spawned child leads no process group, so the pid is the program's).
        let child = Command::new("setsid")
            .arg("-c")
            .arg(std::env::current_exe().ok()?)
            .args(args)
            .env("TERM", "xterm-256color")
            .stdin(slave.try_clone().ok()?)
            .stdout(slave.try_clone().ok()?)
            .stderr(slave)
            .spawn()
            .ok()?;
        Some(Screen {
            master: File::from(master),
            parser: vt100::Parser::new(NonZeroU16::new(24)?, NonZeroU16::new(80)?, 0),
            child,
        })
    }

    /// Reads what the program wrote, waiting at most `wait` for the first of it.
    pub(super) fn pump(&mut self, wait: Duration) {
        use rustix::event::{PollFd, PollFlags, Timespec};
        let mut fds = [PollFd::new(&self.master, PollFlags::IN)];
        let timeout = Timespec::try_from(wait).ok();
        if !matches!(rustix::event::poll(&mut fds, timeout.as_ref()), Ok(n) if n > 0) {
            return;
        }
        let mut buf = [0u8; 65536];
        if let Ok(n) = self.master.read(&mut buf) {
            self.parser.process(&buf[..n]);
        }
    }

    /// The screen's text.
    pub(super) fn text(&self) -> String {
        self.parser.screen().contents()
    }

    /// Waits at most `limit` until the screen satisfies `ready`; how long it took.
    pub(super) fn wait_for(
        &mut self,
        limit: Duration,
        ready: impl Fn(&str) -> bool,
    ) -> Option<Duration> {
        let start = Instant::now();
        while !ready(&self.text()) {
            if start.elapsed() > limit {
                return None;
            }
            self.pump(Duration::from_millis(2));
        }
        Some(start.elapsed())
    }

    /// Keeps the screen read for `d` (a program blocked writing to its terminal does nothing).
    pub(super) fn watch_for(&mut self, d: Duration) {
        let until = Instant::now() + d;
        while Instant::now() < until {
            self.pump(until.saturating_duration_since(Instant::now()));
        }
    }

    pub(super) fn send(&mut self, bytes: &[u8]) {
        let _ = self.master.write_all(bytes);
    }

    /// CPU time of every thread so far, ns.
    pub(super) fn cpu_ns(&self) -> Option<u64> {
        cpu_ns(self.child.id())
    }

    /// Peak resident memory so far, bytes.
    pub(super) fn peak(&self) -> Option<u64> {
        super::tui::peak_rss_of(&self.child.id().to_string())
    }

    /// The share of a core the program used over the next `d` (the screen read meanwhile).
    pub(super) fn core_share(&mut self, d: Duration) -> Option<f64> {
        let (c0, t0) = (self.cpu_ns()?, Instant::now());
        self.watch_for(d);
        let (c1, t1) = (self.cpu_ns()?, Instant::now());
        Some((c1 - c0) as f64 / (t1 - t0).as_nanos() as f64)
    }
}

impl Drop for Screen {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// CPU time of every thread of `pid` so far, ns (the first field of each thread's schedstat).
pub(super) fn cpu_ns(pid: u32) -> Option<u64> {
    let tasks = std::fs::read_dir(format!("/proc/{pid}/task")).ok()?;
    let mut ns = 0;
    for t in tasks.flatten() {
        let stat = std::fs::read_to_string(t.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns)
}
