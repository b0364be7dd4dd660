//! The experimenter's live view of a running study (`rewardlab monitor`, `rewardlab status`):
//! who is where, answers so far, times, flags and marks, the allocation's balance and the audit
//! log's latest notices, read from the sessions folders without writing anything or taking any
//! lock (`docs/monitor.md`).

mod follow;
mod roster;
mod view;
mod watch;

pub use follow::{Change, Changes, Follower, How, POLL_PERIOD};
pub use roster::{
    Balance, Columns, Flag, Mark, Notice, Roster, Row, Seen, balance, duration, header,
    notice_text, row, sort, text,
};
pub use view::{
    Act, Binding, KEYS, Show, Sort, View, act_for, ascii, body_rows, clamp_scroll, render, shown,
    update,
};
pub use watch::{Watched, matters};

#[cfg(test)]
mod tests;
