//! Where the loop's events come from: the real terminal's keyboard and mouse, or a key script
//! (paced so that it means one thing drawn or headless, or typed ahead).

use std::io;
use std::os::unix::net::UnixStream;
use std::time::Duration;

use ratatui::crossterm::event::{self, Event};

/// Where events come from.
pub trait Events {
    /// The next event, waiting at most `timeout`; `None` when none came.
    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>>;
    /// A script that has run out of events (the loop then ends).
    fn exhausted(&self) -> bool {
        false
    }
    /// Whether each event waits until the screen is ready for it: no drawing of the robot's
    /// run, no run under way. A key script is paced so that it means one thing drawn or
    /// headless (where runs are drawn at once); a keyboard is not (Space stops a run).
    fn paced(&self) -> bool {
        false
    }
    /// Whether a paste is wanted now (bracketed paste asked of the terminal): only where a
    /// paste is something to take and nothing can be lost, the ID screen.
    fn want_pastes(&mut self, _wanted: bool) {}
}

/// The keyboard and mouse of the real terminal.
///
/// The wait is `poll(2)` on the terminal and on a SIGWINCH pipe, and crossterm is asked for an
/// event only once the terminal has something. crossterm's own timed poll waits in whole
/// milliseconds and spins through the rest of its timeout in zero-timeout polls: up to a
/// millisecond of a core at the end of every wait, about 1 % of a core for a loop that waits
/// 100 ms at a time while nothing happens (measured on the monitor with `strace`).
#[derive(Debug, Default)]
pub struct TerminalEvents {
    /// What is waited on, made at the first wait (a run without a terminal fails where it
    /// opens the screen, with the words for that); `None` inside if it could not be made, and
    /// crossterm's own wait is used.
    waiter: Option<Option<Waiter>>,
    /// crossterm may hold events parsed from one read (a burst of keys, a paste): after an
    /// event, it is asked again before the terminal is waited on.
    ahead: bool,
    /// Whether the terminal was last asked to mark pastes.
    pastes: bool,
}

/// The terminal crossterm reads (standard input when it is one, else `/dev/tty`), and a pipe
/// written to on every SIGWINCH, so that a resize ends the wait.
#[derive(Debug)]
struct Waiter {
    tty: Option<std::fs::File>,
    resized: UnixStream,
}

/// How long crossterm is given to hand over what the terminal has: long enough that it looks
/// at least once, and spent only when an event is expected.
const ASK: Duration = Duration::from_millis(1);

impl Waiter {
    fn new() -> io::Result<Waiter> {
        let tty = if rustix::termios::isatty(rustix::stdio::stdin()) {
            None
        } else {
            Some(
                std::fs::OpenOptions::new()
                    .read(true)
                    .write(true)
                    .open("/dev/tty")?,
            )
        };
        let (resized, writer) = UnixStream::pair()?;
        resized.set_nonblocking(true)?;
        writer.set_nonblocking(true)?;
        signal_hook::low_level::pipe::register(signal_hook::consts::SIGWINCH, writer)?;
        Ok(Waiter { tty, resized })
    }

    /// Waits at most `timeout` for the terminal to have input or to be resized; whether it
    /// has. A terminal that has hung up waits out the timeout (the watchdog ends the program:
    /// `cli/terminal.rs`), so that nothing spins on its end of file.
    fn wait(&mut self, timeout: Duration) -> io::Result<bool> {
        use rustix::event::{PollFd, PollFlags, Timespec};
        let tty = match &self.tty {
            None => rustix::stdio::stdin(),
            Some(file) => std::os::fd::AsFd::as_fd(file),
        };
        let mut fds = [
            PollFd::new(&tty, PollFlags::IN),
            PollFd::new(&self.resized, PollFlags::IN),
        ];
        let wait = Timespec::try_from(timeout).unwrap_or(Timespec {
            tv_sec: i64::MAX,
            tv_nsec: 0,
        });
        match rustix::event::poll(&mut fds, Some(&wait)) {
            Ok(_) => {}
            // A signal: the loop looks at its flags.
            Err(rustix::io::Errno::INTR) => return Ok(false),
            Err(e) => return Err(e.into()),
        }
        let (input, resize) = (fds[0].revents(), fds[1].revents());
        if input.intersects(PollFlags::HUP | PollFlags::ERR | PollFlags::NVAL) {
            std::thread::sleep(timeout);
            return Ok(false);
        }
        if resize.contains(PollFlags::IN) {
            while io::Read::read(&mut self.resized, &mut [0; 64]).is_ok_and(|n| n > 0) {}
        }
        Ok(input.contains(PollFlags::IN) || resize.contains(PollFlags::IN))
    }
}

impl TerminalEvents {
    /// What crossterm has, waiting at most `timeout`.
    fn read(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        if event::poll(timeout)? {
            self.ahead = true;
            event::read().map(Some)
        } else {
            Ok(None)
        }
    }
}

impl Events for TerminalEvents {
    /// A bracketed paste whose end marker never comes (bytes lost on the way) makes crossterm
    /// hold every later key as part of it, and crossterm can neither time it out nor be told
    /// to drop it (crossterm-rs/crossterm#1060). So pastes are marked only on the ID screen,
    /// where nothing is lost if that happens; on every later screen a paste arrives as keys,
    /// which the deliberate-key rule keeps from answering (`update/session_keys.rs`).
    fn want_pastes(&mut self, wanted: bool) {
        if wanted != self.pastes {
            self.pastes = wanted;
            let _ = if wanted {
                ratatui::crossterm::execute!(io::stdout(), event::EnableBracketedPaste)
            } else {
                ratatui::crossterm::execute!(io::stdout(), event::DisableBracketedPaste)
            };
        }
    }

    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        if std::mem::take(&mut self.ahead)
            && let Some(e) = self.read(ASK)?
        {
            return Ok(Some(e));
        }
        match self.waiter.get_or_insert_with(|| Waiter::new().ok()) {
            Some(waiter) => {
                if waiter.wait(timeout)? {
                    self.read(ASK)
                } else {
                    Ok(None)
                }
            }
            None => self.read(timeout),
        }
    }
}

/// Events from a key script, then nothing.
#[derive(Debug)]
pub struct ScriptEvents {
    events: std::vec::IntoIter<Event>,
    done: bool,
    paced: bool,
}

impl ScriptEvents {
    /// Plays `events` in order, each once the screen is ready for it ([`Events::paced`]): what
    /// `--keys` plays.
    pub fn new(events: Vec<Event>) -> Self {
        ScriptEvents {
            events: events.into_iter(),
            done: false,
            paced: true,
        }
    }

    /// Plays `events` as fast as they are asked for, as keys typed ahead arrive, even while the
    /// robot's run is drawn (for tests of keys during a run).
    pub fn typed_ahead(events: Vec<Event>) -> Self {
        ScriptEvents {
            paced: false,
            ..ScriptEvents::new(events)
        }
    }
}

impl Events for ScriptEvents {
    fn next(&mut self, _timeout: Duration) -> io::Result<Option<Event>> {
        let e = self.events.next();
        self.done = e.is_none();
        Ok(e)
    }
    fn exhausted(&self) -> bool {
        self.done
    }
    fn paced(&self) -> bool {
        self.paced
    }
}
