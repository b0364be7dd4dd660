//! The participant flow, CONSORT-style: of a protocol's records, per group, how many were
//! allocated, started, finished, withdrew (with reasons), were excluded (with reasons) and were
//! analysed; those who declined consent or await it before allocation; pilots, simulated
//! teachers and key-script runs counted apart.

use serde::Serialize;

use crate::study::record::{Assignment, Status};
use crate::study::{Allocation, Group, Record};

/// What the flow needs of one record: a few numbers, so that a folder of thousands is cheap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The participant.
    pub id: String,
    /// The site (the folder) it came from.
    pub site: String,
    /// The protocol's name.
    pub protocol: String,
    /// The group, once allocated.
    pub group: Option<Group>,
    /// In progress, complete or declined.
    pub status: Status,
    /// Answers saved (pairs and questionnaire items).
    pub answers: usize,
    /// Pairs answered, and the pairs there are.
    pub pairs: (usize, usize),
    /// Sittings so far.
    pub sittings: usize,
    /// When the record was created and last saved, ms since the Unix epoch.
    pub created_ms: u64,
    /// Last save.
    pub updated_ms: u64,
    /// A pilot's.
    pub pilot: bool,
    /// Every sitting a simulated teacher's.
    pub simulated: bool,
    /// Some sitting played by a key script.
    pub scripted: bool,
    /// Why they withdrew, if they did.
    pub withdrawn: Option<String>,
    /// Why the record is excluded, if it is.
    pub excluded: Option<String>,
    /// The position of the allocation sequence the record holds, if it holds one: checked
    /// against the folder's allocation log.
    #[serde(skip)]
    pub claim: Option<crate::study::Claim>,
}

impl Summary {
    /// A record's summary with nothing marked (one sitting, no pilot, no simulation, no script,
    /// no withdrawal or exclusion, times 0): for a flow built without records.
    pub fn unmarked(
        id: &str,
        site: &str,
        protocol: &str,
        group: Option<Group>,
        status: Status,
        answers: usize,
        pairs: (usize, usize),
    ) -> Summary {
        Summary {
            id: id.into(),
            site: site.into(),
            protocol: protocol.into(),
            group,
            status,
            answers,
            pairs,
            sittings: 1,
            created_ms: 0,
            updated_ms: 0,
            pilot: false,
            simulated: false,
            scripted: false,
            withdrawn: None,
            excluded: None,
            claim: None,
        }
    }

    /// What the audit log's check of marks needs of the record.
    pub fn marked(&self) -> crate::study::MarkedRecord {
        use crate::study::MarkKind;
        let kinds = [
            (self.withdrawn.is_some(), MarkKind::Withdrawn),
            (self.excluded.is_some(), MarkKind::Excluded),
        ];
        crate::study::MarkedRecord {
            file: crate::study::id::record_name(&self.id),
            participant: self.id.clone(),
            marks: kinds
                .iter()
                .filter(|(has, _)| *has)
                .map(|&(_, k)| k)
                .collect(),
        }
    }

    /// The summary of a record read from `site`.
    pub fn of(record: &Record, site: &str) -> Summary {
        let items = record
            .steps
            .iter()
            .flat_map(|s| &s.answers)
            .filter(|a| a.confirmed_ms.is_some())
            .count();
        let allocated =
            record.status != Status::Declined && record.assignment != Assignment::Pending;
        Summary {
            id: record.participant.clone(),
            site: site.to_string(),
            protocol: record.protocol.name.clone(),
            group: record.group.filter(|_| allocated),
            status: record.status,
            answers: record.answers().0 + items,
            pairs: record.answers(),
            sittings: record.sittings.len(),
            created_ms: record.created_ms,
            updated_ms: record.updated_ms,
            pilot: record.pilot,
            simulated: record.simulated(),
            scripted: record.scripted(),
            withdrawn: record.withdrawn().map(|m| m.reason.clone()),
            excluded: record.excluded().map(|m| m.reason.clone()),
            claim: crate::study::Claim::of(record),
        }
    }
}

/// One group's column of the flow.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GroupFlow {
    /// Allocated to the group.
    pub allocated: usize,
    /// With at least one answer saved.
    pub started: usize,
    /// Finished every phase.
    pub finished: usize,
    /// Withdrew: ID and reason.
    pub withdrawn: Vec<(String, String)>,
    /// Excluded: ID and reason.
    pub excluded: Vec<(String, String)>,
    /// Counted in the analysis.
    pub analysed: usize,
    /// Allocated in the folder's allocation log, with no record in the folder (deleted or
    /// moved by hand, or the sitting ended before its first save): IDs. Counted in
    /// `allocated`, and in no later stage.
    pub unrecorded: Vec<String>,
}

/// The flow of one protocol's records.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Flow {
    /// The protocol.
    pub protocol: String,
    /// Records of the protocol, pilots apart (or with them, when they are included).
    pub enrolled: usize,
    /// Declined consent (never allocated).
    pub declined: usize,
    /// Waiting for consent, not allocated yet.
    pub awaiting_consent: usize,
    /// Target, then control.
    pub target: GroupFlow,
    /// The control group.
    pub control: GroupFlow,
    /// Pilots' records, left out (unless included, then counted in the groups as well).
    pub pilots: usize,
    /// Whether pilots are in the groups.
    pub pilots_included: bool,
    /// Of the enrolled, records every sitting of which a simulated teacher sat.
    pub simulated: usize,
    /// Of the enrolled, records some sitting of which a key script played.
    pub scripted: usize,
    /// Files that could not be read or failed their check (named where the analysis says so).
    pub unreadable: usize,
}

impl Flow {
    /// The column of a group.
    pub fn group(&self, g: Group) -> &GroupFlow {
        match g {
            Group::Target => &self.target,
            Group::Control => &self.control,
        }
    }

    fn group_mut(&mut self, g: Group) -> &mut GroupFlow {
        match g {
            Group::Target => &mut self.target,
            Group::Control => &mut self.control,
        }
    }

    /// Counts positions of the allocation log whose participant has no record: they were
    /// allocated, whatever became of the file, so CONSORT's "allocated" keeps them. Positions
    /// of other protocols are left to their own flow.
    pub fn add_unrecorded<'a>(&mut self, allocations: impl IntoIterator<Item = &'a Allocation>) {
        for a in allocations {
            if a.protocol == self.protocol {
                let column = self.group_mut(a.group);
                column.allocated += 1;
                column.unrecorded.push(a.participant.clone());
            }
        }
    }
}

/// The flow of `protocol`'s records among `summaries`, with the analysed participants' groups.
pub fn flow<'a>(
    protocol: &str,
    summaries: impl IntoIterator<Item = &'a Summary>,
    analysed: impl IntoIterator<Item = Group>,
    include_pilots: bool,
    unreadable: usize,
) -> Flow {
    let mut f = Flow {
        protocol: protocol.to_string(),
        pilots_included: include_pilots,
        unreadable,
        ..Flow::default()
    };
    for s in summaries.into_iter().filter(|s| s.protocol == protocol) {
        if s.pilot {
            f.pilots += 1;
            if !include_pilots {
                continue;
            }
        }
        f.enrolled += 1;
        f.simulated += usize::from(s.simulated);
        f.scripted += usize::from(s.scripted);
        if s.status == Status::Declined {
            f.declined += 1;
            continue;
        }
        let Some(g) = s.group else {
            f.awaiting_consent += 1;
            continue;
        };
        let column = f.group_mut(g);
        column.allocated += 1;
        column.started += usize::from(s.answers > 0);
        column.finished += usize::from(s.status == Status::Complete);
        if let Some(why) = &s.withdrawn {
            column.withdrawn.push((s.id.clone(), why.clone()));
        }
        if let Some(why) = &s.excluded {
            column.excluded.push((s.id.clone(), why.clone()));
        }
    }
    for g in analysed {
        f.group_mut(g).analysed += 1;
    }
    f
}

/// The flow as text: a row per stage, a column per group, reasons under their row.
pub fn text(f: &Flow) -> String {
    let mut t = format!(
        "participant flow, protocol `{}` ({} records{}):\n",
        f.protocol,
        f.enrolled,
        if f.pilots_included {
            ", pilots included"
        } else {
            ""
        }
    );
    let before = [
        ("declined consent", f.declined),
        ("awaiting consent, not allocated", f.awaiting_consent),
    ];
    for (what, n) in before.iter().filter(|(_, n)| *n > 0) {
        t += &format!("  {what:<34}{n:>8}\n");
    }
    t += &format!("  {:<34}{:>8}{:>9}\n", "", "target", "control");
    let row = |what: &str, n: fn(&GroupFlow) -> usize| {
        format!("  {what:<34}{:>8}{:>9}\n", n(&f.target), n(&f.control))
    };
    t += &row("allocated", |g| g.allocated);
    if f.target.unrecorded.len() + f.control.unrecorded.len() > 0 {
        t += &row("  of them with no record", |g| g.unrecorded.len());
        t += &Group::ALL
            .iter()
            .flat_map(|&g| f.group(g).unrecorded.iter().map(move |id| (g, id)))
            .map(|(g, id)| format!("      {id} ({})\n", g.name()))
            .collect::<String>();
    }
    t += &row("started (an answer saved)", |g| g.started);
    t += &row("finished", |g| g.finished);
    t += &row("withdrew", |g| g.withdrawn.len());
    t += &reasons(f, |g| &g.withdrawn);
    t += &row("excluded", |g| g.excluded.len());
    t += &reasons(f, |g| &g.excluded);
    t += &row("analysed", |g| g.analysed);
    let mut apart = Vec::new();
    if f.pilots > 0 {
        apart.push(if f.pilots_included {
            format!("{} pilots (included)", f.pilots)
        } else {
            format!(
                "{} pilots left out (--include-pilots counts them)",
                f.pilots
            )
        });
    }
    if f.simulated > 0 {
        apart.push(format!("simulated teachers sat {} of them", f.simulated));
    }
    if f.scripted > 0 {
        apart.push(format!("key scripts played {}", f.scripted));
    }
    if f.unreadable > 0 {
        apart.push(format!("{} files unreadable or refused", f.unreadable));
    }
    if !apart.is_empty() {
        t += &format!("  apart: {}\n", apart.join("; "));
    }
    t
}

fn reasons(f: &Flow, list: fn(&GroupFlow) -> &Vec<(String, String)>) -> String {
    Group::ALL
        .iter()
        .flat_map(|&g| list(f.group(g)).iter().map(move |(id, why)| (g, id, why)))
        .map(|(g, id, why)| format!("    {id} ({}): {why}\n", g.name()))
        .collect()
}

#[cfg(test)]
mod tests;
