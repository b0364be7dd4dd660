//! The experimenter's live view of a running study (`rewardlab monitor`, `rewardlab status`):
//! who is where, answers so far, times and flags, and the allocation's balance, read from the
//! sessions folders without writing anything or taking any lock (`docs/monitor.md`).

mod roster;
mod view;
mod watch;

pub use roster::{
    Balance, Flag, Roster, Row, Seen, balance, duration, header, row, row_text, sort, text,
};
pub use view::{KEYS, ascii, body_rows, render};
pub use watch::Watched;

#[cfg(test)]
mod tests;
