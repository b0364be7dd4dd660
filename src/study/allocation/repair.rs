//! What `rewardlab allocation repair` does, as a function of the log's text and the records'
//! claims: a log that reads whole but is behind the records gets the positions they hold
//! appended; a damaged log (a line cut short, edited or removed) is rebuilt from its readable
//! lines and the records together. No position any record holds is given to anyone else, no
//! position the log gave is given out again, and what cannot be settled (two records at one
//! position; an intact log and a record that name different holders) is refused, naming both.

use super::agree::{Claim, Disagreement, disagreements, twice};
use super::{Allocation, Log, LogEntry, Rebuilt, Repaired};

/// What the repair writes.
#[derive(Debug, Clone, PartialEq)]
pub enum Write {
    /// The log is as it should be.
    Nothing,
    /// Lines appended to the log, which stays byte for byte as it was before them.
    Append(String),
    /// The damaged log kept beside (its bytes unchanged) and this one put in its place.
    Replace(String),
}

/// A repair worked out.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// What to write.
    pub write: Write,
    /// What it does, a line each, for the experimenter.
    pub said: Vec<String>,
}

/// Who is repairing, when, and over how many records.
#[derive(Debug, Clone)]
pub struct Context<'a> {
    /// When, UTC.
    pub time: &'a str,
    /// The account, where known.
    pub by: Option<String>,
    /// Records read.
    pub records: usize,
    /// The name the damaged log is kept under, for a rebuild.
    pub damaged_name: &'a str,
}

/// The repair of the log `text` (`None`: there is none) against `claims`, or what stops it.
pub fn plan(text: Option<&str>, claims: &[Claim], cx: &Context) -> Result<Plan, Vec<Disagreement>> {
    let refs: Vec<&Claim> = claims.iter().collect();
    let two = twice(&refs);
    if !two.is_empty() {
        return Err(two);
    }
    match text.map(Log::parse) {
        Some(Ok(log)) => append(log, claims, cx),
        Some(Err(damage)) => Ok(rebuild(
            text.unwrap_or_default(),
            &damage.to_string(),
            claims,
            cx,
        )),
        None => Ok(rebuild("", "there is no log", claims, cx)),
    }
}

/// An intact log: the positions records hold and it lacks, appended.
fn append(mut log: Log, claims: &[Claim], cx: &Context) -> Result<Plan, Vec<Disagreement>> {
    let found = disagreements(&log, claims);
    let (missing, unsettled): (Vec<_>, Vec<_>) = found
        .into_iter()
        .partition(|d| matches!(d, Disagreement::Missing(_)));
    if !unsettled.is_empty() {
        return Err(unsettled);
    }
    let mut restore: Vec<Claim> = missing
        .into_iter()
        .filter_map(|d| match d {
            Disagreement::Missing(c) => Some(c),
            _ => None,
        })
        .collect();
    if restore.is_empty() {
        return Ok(Plan {
            write: Write::Nothing,
            said: vec![format!(
                "nothing to repair: the allocation log reads whole and agrees with the {} records",
                cx.records
            )],
        });
    }
    in_log_order(&mut restore);
    let mut lines = String::new();
    let mut said = Vec::new();
    let restored = restore_all(&mut log, &restore, &mut lines, &mut said);
    lines += &log
        .push(LogEntry::Repaired(Repaired {
            restored,
            records: cx.records,
            time: cx.time.to_string(),
            by: cx.by.clone(),
        }))
        .expect("a repair line follows any entry");
    Ok(Plan {
        write: Write::Append(lines),
        said,
    })
}

/// A damaged log: its readable lines replayed where no record contradicts them, then the
/// positions records hold that it lacks.
fn rebuild(text: &str, damage: &str, claims: &[Claim], cx: &Context) -> Plan {
    let mut log = Log::default();
    let readable = Log::readable_lines(text);
    let mut said = vec![if text.is_empty() {
        format!(
            "rebuilt the allocation log from the {} records ({damage})",
            cx.records
        )
    } else {
        format!(
            "the allocation log is damaged ({damage}): kept byte for byte as {}, and rebuilt from its {} readable lines and the {} records",
            cx.damaged_name,
            readable.len(),
            cx.records
        )
    }];
    let mut kept = Vec::new();
    for (line, entry) in readable {
        let entry = match entry {
            LogEntry::Allocated(a) => match contradicted(&a, claims) {
                Some(why) => {
                    said.push(format!("set aside line {line}: {why}"));
                    continue;
                }
                None => LogEntry::Allocated(Allocation { rebuilt: true, ..a }),
            },
            LogEntry::ReplacementRequested(r) => LogEntry::ReplacementRequested(r),
            // The new first line says the log was rebuilt, and from what.
            LogEntry::Rebuilt(_) | LogEntry::Repaired(_) => continue,
        };
        kept.push((line, entry));
    }
    let mut restore: Vec<Claim> = claims
        .iter()
        .filter(|c| {
            !kept.iter().any(|(_, e)| {
                matches!(e, LogEntry::Allocated(a) if a.participant.eq_ignore_ascii_case(&c.participant))
            })
        })
        .cloned()
        .collect();
    in_log_order(&mut restore);
    let allocations = kept
        .iter()
        .filter(|(_, e)| matches!(e, LogEntry::Allocated(_)))
        .count()
        + restore.len();
    let mut out = log
        .push(LogEntry::Rebuilt(Rebuilt {
            records: cx.records,
            allocations,
            time: cx.time.to_string(),
            damaged_log: (!text.is_empty()).then(|| cx.damaged_name.to_string()),
        }))
        .expect("a rebuild is the first line");
    for (line, entry) in kept {
        match log.push(entry) {
            Ok(l) => out += &l,
            Err(why) => said.push(format!("set aside line {line}: {why}")),
        }
    }
    restore_all(&mut log, &restore, &mut out, &mut said);
    Plan {
        write: Write::Replace(out),
        said,
    }
}

/// Appends to `log` (and its lines to `text`) the positions `claims` hold, each marked with the
/// record it was restored from, saying each in `said`; how many were.
fn restore_all(
    log: &mut Log,
    claims: &[Claim],
    text: &mut String,
    said: &mut Vec<String>,
) -> usize {
    let mut restored = 0;
    for c in claims {
        let a = Allocation {
            restored_from: Some(c.file.clone()),
            ..c.allocation()
        };
        match log.push(LogEntry::Allocated(a)) {
            Ok(line) => {
                restored += 1;
                *text += &line;
                said.push(format!(
                    "restored {}: {}, from {}",
                    c.participant,
                    c.place(),
                    c.file
                ));
            }
            Err(why) => said.push(format!("not restored {}: {why}", c.file)),
        }
    }
    restored
}

/// Why a damaged log's allocation cannot be kept: a record says otherwise.
fn contradicted(a: &Allocation, claims: &[Claim]) -> Option<String> {
    if let Some(own) = claims
        .iter()
        .find(|c| c.participant.eq_ignore_ascii_case(&a.participant))
    {
        let same = (
            own.protocol.as_str(),
            own.position,
            own.group,
            &own.replaces,
        ) == (a.protocol.as_str(), a.position, a.group, &a.replaces);
        return (!same).then(|| {
            format!(
                "it gives {} position {} of protocol \"{}\", but their record {} holds {}",
                a.participant,
                a.position,
                a.protocol,
                own.file,
                own.place()
            )
        });
    }
    claims
        .iter()
        .find(|c| {
            c.protocol == a.protocol
                && c.position == a.position
                && c.replaces.as_deref().map(str::to_ascii_lowercase)
                    == a.replaces.as_deref().map(str::to_ascii_lowercase)
        })
        .map(|holder| {
            format!(
                "it gives position {} of protocol \"{}\" to {}, but {} holds it",
                a.position, a.protocol, a.participant, holder.file
            )
        })
}

/// New positions before replacements, each protocol's in order, so that each dropout is in
/// the log before whoever replaces them.
fn in_log_order(claims: &mut [Claim]) {
    claims.sort_by(|a, b| {
        (&a.protocol, a.replaces.is_some(), a.position, &a.time).cmp(&(
            &b.protocol,
            b.replaces.is_some(),
            b.position,
            &b.time,
        ))
    });
}
