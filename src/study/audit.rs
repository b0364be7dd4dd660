//! The audit trail of a sessions folder: every ID refused, every session opened and every
//! take-over with how it ended, who asked (account, remote address) and when, one JSON object a
//! line in `audit.jsonl`, appended and never rewritten (docs/ssh.md;
//! `docs/records.md`). This module is the entries; the store appends and reads them.

use serde::{Deserialize, Serialize};

use super::chain::ChainBegun;
use crate::text::printable;

/// The log's name in the sessions folder (no record can have it: records end in `.json`).
pub const AUDIT_LOG: &str = "audit.jsonl";
/// The log is not written beyond this size (a script typing wrong IDs all day must not fill the
/// disk the records need); the last line then says so.
pub const MAX_AUDIT_BYTES: u64 = 64 << 20;
/// Most characters of an ID or account kept (an ID typed is at most twice the longest).
const MAX_FIELD_CHARS: usize = 80;
/// Most characters of a refusal's message kept.
pub(crate) const MAX_DETAIL_CHARS: usize = 1000;

/// Who is asking: the same for every entry of one run.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Origin {
    /// The login's user name as sshd or `login` set it (`USER`), if any.
    pub account: Option<String>,
    /// The process's real user ID (whatever `USER` says).
    pub uid: u32,
    /// The remote address and port, where sshd gives them (`SSH_CONNECTION`).
    pub from: Option<String>,
    /// This process.
    pub pid: u32,
}

impl Origin {
    /// The origin from the values of `USER` and `SSH_CONNECTION`, checked: an account is kept
    /// escaped and cut, an address only when it is one (`client-address client-port …`).
    pub fn new(user: Option<&str>, ssh_connection: Option<&str>, uid: u32, pid: u32) -> Origin {
        let from = ssh_connection.and_then(|c| {
            let mut words = c.split_whitespace();
            let address: std::net::IpAddr = words.next()?.parse().ok()?;
            let port: u16 = words.next()?.parse().ok()?;
            Some(std::net::SocketAddr::new(address, port).to_string())
        });
        Origin {
            account: user.filter(|u| !u.is_empty()).map(field),
            uid,
            from,
            pid,
        }
    }
}

/// What was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    /// Open (start or resume) a participant's session.
    Open,
    /// Take over a session another process holds.
    TakeOver,
    /// Mark a participant withdrawn (`rewardlab withdraw`).
    Withdraw,
    /// Exclude a record from the analysis (`rewardlab exclude`).
    Exclude,
}

/// How it ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// A new session was started.
    Started,
    /// An unfinished session was resumed.
    Resumed,
    /// The session was taken over from the process that held it.
    TakenOver,
    /// Another process holds the session (the screen then offers to take it over).
    InUse,
    /// The ID was refused (see `reason`).
    Refused,
    /// The take-over did not happen (see `reason`).
    Failed,
    /// The record was marked (withdrawn or excluded), its answers untouched.
    Marked,
    /// The log reached [`MAX_AUDIT_BYTES`]; nothing after this line is logged.
    LogFull,
}

/// One line of the log.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Entry {
    /// When, in RFC 3339 UTC to the millisecond.
    pub time: String,
    /// Who asked.
    #[serde(flatten)]
    pub origin: Origin,
    /// The ID as typed (escaped, cut to 80 characters).
    pub id: String,
    /// What was asked.
    pub action: Action,
    /// How it ended.
    pub outcome: Outcome,
    /// Why it was refused or failed, as a short code (`not-enrolled`, `finished`, …).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reason: Option<String>,
    /// What the participant was told, for a refusal.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub detail: Option<String>,
    /// The log's last line ended without its newline when this entry was written (a write cut
    /// short by a full disk or a kill): this entry began a line of its own after it.
    #[serde(skip_serializing_if = "std::ops::Not::not", default)]
    pub after_cut_line: bool,
    /// On the first linked line of a log begun before the hash chain: the lines before it.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub chain_begun: Option<ChainBegun>,
    /// The SHA-256 of the line before, hex (`study::chain`): set by the store as it appends.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub prev: Option<String>,
}

impl Entry {
    /// The entry for the ID `id` typed at `now_ms` (ms since the Unix epoch).
    pub fn new(origin: &Origin, now_ms: u64, id: &str, action: Action, outcome: Outcome) -> Entry {
        Entry {
            time: utc(now_ms),
            origin: origin.clone(),
            id: field(id),
            action,
            outcome,
            reason: None,
            detail: None,
            after_cut_line: false,
            chain_begun: None,
            prev: None,
        }
    }

    /// The line written: JSON, then a newline.
    pub fn line(&self) -> String {
        let mut line = serde_json::to_string(self).expect("an entry is plain data");
        line.push('\n');
        line
    }
}

/// This machine's name, as records keep it (escaped, cut).
pub fn host_name() -> Option<String> {
    let uname = rustix::system::uname();
    let name = uname.nodename().to_string_lossy();
    (!name.is_empty()).then(|| field(&name))
}

pub use super::time::utc;

/// A value from outside as the log keeps it: control characters escaped, cut.
pub(crate) fn field(s: &str) -> String {
    printable(s).chars().take(MAX_FIELD_CHARS).collect()
}

/// The entries in a log's text, skipping lines that are not entries (a line cut short by a full
/// disk, say); with how many were skipped.
pub fn parse(text: &str) -> (Vec<Entry>, usize) {
    let mut skipped = 0;
    let entries = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .filter_map(|l| {
            let entry = serde_json::from_str(l).ok();
            skipped += usize::from(entry.is_none());
            entry
        })
        .collect();
    (entries, skipped)
}

mod agree;

pub(crate) use agree::next_link;
pub use agree::{AuditLogError, AuditMarks, AuditProblem, MarkedRecord, check_chain};

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A participant's origin over SSH, for the entries of tests.
    pub(crate) fn origin() -> Origin {
        Origin::new(
            Some("participant"),
            Some("203.0.113.5 51234 192.0.2.1 22"),
            1001,
            42,
        )
    }

    #[test]
    fn the_origin_keeps_an_address_only_when_it_is_one_and_escapes_the_account() {
        assert_eq!(origin().from.as_deref(), Some("203.0.113.5:51234"));
        let v6 = Origin::new(None, Some("2001:db8::7 40000 ::1 22"), 0, 1);
        assert_eq!(v6.from.as_deref(), Some("[2001:db8::7]:40000"));
        assert_eq!(Origin::new(None, Some("not an address"), 0, 1).from, None);
        assert_eq!(Origin::new(None, Some("10.0.0.1 99999"), 0, 1).from, None);
        let odd = Origin::new(Some("a\u{1b}[2Jb"), None, 0, 1);
        assert_eq!(odd.account.as_deref(), Some("a\\u{1b}[2Jb"));
        assert_eq!(Origin::new(Some(""), None, 0, 1).account, None);
    }

    #[test]
    fn an_entry_is_one_line_of_json_with_a_utc_time_and_reads_back() {
        // 1 767 225 600 000 ms is 2026-01-01 00:00:00 UTC (56 years and 14 leap days after 1970:
        // (56·365 + 14)·86 400 s).
        let e = Entry::new(
            &origin(),
            1_767_225_600_123,
            "P07-K3M9-XT4Q",
            Action::Open,
            Outcome::Started,
        );
        assert_eq!(e.time, "2026-01-01T00:00:00.123Z");
        let line = e.line();
        assert!(line.ends_with('\n') && !line[..line.len() - 1].contains('\n'));
        let v: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(v["account"], "participant");
        assert_eq!(v["from"], "203.0.113.5:51234");
        assert_eq!(v["outcome"], "started");
        assert_eq!(v["action"], "open");
        assert!(v.get("reason").is_none());
        assert_eq!(parse(&line), (vec![e], 0));
    }

    #[test]
    fn an_id_with_escapes_is_kept_escaped_and_cut() {
        let typed = format!("\u{1b}]0;owned\u{7}{}", "x".repeat(200));
        let e = Entry::new(&origin(), 0, &typed, Action::Open, Outcome::Refused);
        assert!(!e.id.chars().any(char::is_control), "{}", e.id);
        assert_eq!(e.id.chars().count(), 80);
        assert!(e.id.starts_with("\\u{1b}]0;owned"));
    }

    #[test]
    fn lines_that_are_not_entries_are_skipped_and_counted() {
        let good = Entry::new(&origin(), 0, "P1", Action::Open, Outcome::Started).line();
        let text = format!("{good}{{\"time\": \"cut sh\n\n{good}");
        let (entries, skipped) = parse(&text);
        assert_eq!((entries.len(), skipped), (2, 1));
    }
}
