//! What the participant's screen shows, said to the experimenter's monitor: the model read as a
//! [`Live`] report, written beside the record whenever it changes (and the last key's time at
//! most once a second), never into the record (`docs/monitor.md`).

use crate::study::{Live, LivePlace, LiveScreen as Screen, Session, Store};
use crate::tui::update::Model;

/// The session's last report, and when the participant last pressed a key.
#[derive(Debug, Default)]
pub struct LiveReport {
    last: Option<Live>,
    written_ms: u64,
    /// When the participant last pressed a key (or clicked), ms since the Unix epoch.
    pub last_key_ms: u64,
}

/// How often a change of the last key's time alone is written, ms.
const KEY_TIME_EVERY_MS: u64 = 1_000;

impl LiveReport {
    /// Writes the report if the screen changed, or if only the last key's time did and a second
    /// has passed; `ended` says the program is leaving. A failed write is ignored: the
    /// monitor's view never stops a session.
    pub fn update(&mut self, store: &Store, model: &Model, now_ms: u64, ended: bool) {
        let Some(mut live) = of(model, self.last_key_ms) else {
            return;
        };
        if ended {
            live.ended_ms = Some(now_ms);
        }
        let same_screen = self.last.as_ref().is_some_and(|l| {
            Live {
                last_key_ms: live.last_key_ms,
                ..l.clone()
            } == live
        });
        let key_only = self
            .last
            .as_ref()
            .is_some_and(|l| l.last_key_ms != live.last_key_ms);
        let due = key_only && now_ms.saturating_sub(self.written_ms) >= KEY_TIME_EVERY_MS;
        if same_screen && !due {
            return;
        }
        let _ = store.write_live(&live);
        self.written_ms = now_ms;
        self.last = Some(live);
    }
}

/// The report of the model's session, if one is open.
pub fn of(model: &Model, last_key_ms: u64) -> Option<Live> {
    let s = model.session()?;
    let record = s.record();
    let (answers, pairs) = record.answers();
    let (screen, phase, pair, step) = place(model, s);
    Some(Live {
        participant: record.participant.clone(),
        pid: std::process::id(),
        sitting_ms: record.sittings.last().map_or(0, |x| x.started_ms),
        last_key_ms: last_key_ms.max(record.sittings.last().map_or(0, |x| x.started_ms)),
        screen,
        phase,
        pair,
        step,
        answers,
        pairs,
        ended_ms: None,
    })
}

/// Where the participant is: the session's own place, unless a failed save covers it.
fn place(model: &Model, s: &Session) -> LivePlace {
    if model.save_failure().is_some() {
        return (Screen::SaveFailed, None, None, None);
    }
    s.live_place()
}
