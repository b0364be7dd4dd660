//! The experimenter's live view of a running study (`rewardlab monitor`, `rewardlab status`):
//! who is where, answers so far, times, flags and marks, the allocation's balance and the audit
//! log's latest notices, read from the sessions folders without writing anything or taking any
//! lock (`docs/monitor.md`).

mod follow;
mod keys;
mod lines;
mod roster;
mod view;
mod watch;

pub use follow::{Change, Changes, Follower, How, POLL_PERIOD};
pub use keys::{Act, Binding, KEYS, act_for};
pub use lines::{Columns, duration, header, notice_text, text};
pub use roster::{Balance, Flag, Mark, Notice, Roster, Row, Seen, balance, row, sort};
pub use view::{Show, Sort, View, ascii, body_rows, clamp_scroll, render, shown, update};
pub use watch::{Watched, matters};

#[cfg(test)]
mod tests;
