//! Where the loop's events come from: the real terminal's keyboard and mouse, or a key script
//! (paced so that it means one thing drawn or headless, or typed ahead).

use std::io;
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
}

/// The keyboard and mouse of the real terminal.
#[derive(Debug, Default)]
pub struct TerminalEvents;

impl Events for TerminalEvents {
    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        if event::poll(timeout)? {
            event::read().map(Some)
        } else {
            Ok(None)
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
