//! The records of a sessions folder, checked and recomputed: which participants count, what
//! each one's test phases measure (recomputed from the recorded pairs and rewards with the core,
//! so that a record is its own evidence), and which phases the study compares.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::flow::Summary;
use crate::study::protocol::{PhaseKind, Protocol, ProtocolFile};
use crate::study::{Group, PhaseId, Store};

mod participant;
mod sites;

pub use participant::{from_records, participant};
pub use sites::{LoadError, LoadOptions, NotAFolder, Site, first_difference};
use sites::{other_version, same_participant};

/// A before/after comparison of the study: a skill's first and last test phases.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comparison {
    /// `h1` for the trained skill, `h2`, `h3`… for the transfer skills.
    pub name: String,
    /// The skill's name.
    pub skill: String,
    /// The phase before training.
    pub before: PhaseId,
    /// The phase after training.
    pub after: PhaseId,
}

impl Comparison {
    /// `h1: P1 → P9 (S1)`.
    pub fn label(&self) -> String {
        format!(
            "{}: {} → {} ({})",
            self.name, self.before, self.after, self.skill
        )
    }
}

/// The comparisons a protocol makes: for each skill with two or more test phases, the first
/// against the last. The skill that is trained is h1.
pub fn comparisons(protocol: &ProtocolFile) -> Vec<Comparison> {
    let trained: Vec<&str> = protocol
        .phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Training)
        .map(|p| p.skill.as_str())
        .collect();
    let mut skills: Vec<&str> = Vec::new();
    for p in protocol.phases.iter().filter(|p| p.kind == PhaseKind::Test) {
        if !skills.contains(&p.skill.as_str()) {
            skills.push(&p.skill);
        }
    }
    skills.sort_by_key(|s| !trained.contains(s));
    let mut out = Vec::new();
    for skill in skills {
        let tests: Vec<&str> = protocol
            .phases
            .iter()
            .filter(|p| p.kind == PhaseKind::Test && p.skill == skill)
            .map(|p| p.id.as_str())
            .collect();
        if let [first, .., last] = tests[..] {
            out.push(Comparison {
                name: format!("h{}", out.len() + 1),
                skill: skill.to_string(),
                before: first.into(),
                after: last.into(),
            });
        }
    }
    out
}

/// One pair of a phase as it was shown and answered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnsweredPair {
    /// The state, mm.
    pub state: [f64; 2],
    /// The action shown (`[0, 0]` in an action phase, where none is).
    pub action: [f64; 2],
    /// The ideal reward of the pair.
    pub ideal_reward: f64,
    /// The reward given (NaN in an action phase, where none is).
    pub reward: f64,
}

/// What one test phase of one participant measures, recomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseData {
    /// The phase's skill.
    pub skill: String,
    /// The scores of the phase's result.
    pub scores: crate::math::Scores,
    /// Whether the learner settled (LSPI before its iteration cap; ridge always): where it did
    /// not, ARMSE, ATR and regret describe wherever the iteration stopped.
    pub converged: bool,
    /// Per pair, as shown and answered.
    pub pairs: Vec<AnsweredPair>,
    /// Per pair, the error of the answer (`|j̃ − j*|`, or `‖ũ − u*‖` for a demonstration).
    pub errors: Vec<f64>,
    /// Action phases: per pair, the demonstrated and the ideal action.
    pub demos: Vec<([f64; 2], [f64; 2])>,
    /// The learnt policy.
    pub policy: crate::math::Policy,
    /// The learnt policy's trajectory from the phase's robot start.
    pub trajectory: Vec<[f64; 2]>,
    /// The ideal policy's trajectory from there.
    pub ideal: Vec<[f64; 2]>,
}

/// One participant who counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Participant {
    /// The ID.
    pub id: String,
    /// The site (sessions folder) of the record.
    pub site: String,
    /// The group.
    pub group: Group,
    /// The compared phases, by id. Boxed because a map's node has room for eleven values
    /// and a participant has about four: unboxed, the empty slots were 3 KB a participant.
    pub phases: BTreeMap<PhaseId, Box<PhaseData>>,
    /// The teacher model fitted to each reward phase, in phase order.
    pub beliefs: Vec<super::diagnosis::Diagnosis>,
}

/// The participants of a folder (or several), and the records left out with why.
#[derive(Debug, Clone, PartialEq)]
pub struct Cohort {
    /// Who counts, in site then file-name order.
    pub participants: Vec<Participant>,
    /// Files left out, with the reason.
    pub excluded: Vec<(PathBuf, Exclusion)>,
    /// What the protocol compares.
    pub comparisons: Vec<Comparison>,
    /// Every readable record, summarised for the participant flow.
    pub summaries: Vec<Summary>,
    /// Positions of the sites' allocation logs whose participant has no record there.
    pub unrecorded: Vec<crate::study::Allocation>,
    /// Allocation logs that fail their check, with why (the flow then counts records only).
    pub bad_logs: Vec<(PathBuf, String)>,
    /// How the sites' records and allocation logs disagree, a line each naming both files.
    pub disagreements: Vec<String>,
    /// Whether pilots count.
    pub include_pilots: bool,
    /// The learner the reward phases' measures were computed with.
    pub learner: crate::math::RewardLearner,
}

impl Cohort {
    /// The participant flow of the cohort's protocol.
    pub fn flow(&self, protocol: &str) -> super::flow::Flow {
        let unreadable = self
            .excluded
            .iter()
            .filter(|(_, e)| matches!(e, Exclusion::Unreadable(_)))
            .count()
            + self.bad_logs.len();
        let mut flow = super::flow::flow(
            protocol,
            &self.summaries,
            self.participants.iter().map(|p| p.group),
            self.include_pilots,
            unreadable,
        );
        flow.add_unrecorded(&self.unrecorded);
        flow
    }
}

/// Reads every record of `dir`; complete records of `protocol` count, the rest are listed. The
/// reward phases are learnt with the protocol's own learner, as its sessions learnt them.
pub fn load(dir: &Path, protocol: &Protocol) -> Result<Cohort, LoadError> {
    let options = LoadOptions {
        learner: protocol.file.learner,
        include_pilots: false,
        figures: true,
    };
    Ok(load_all(&[Site::of_dir(dir)], &[protocol], options)?.remove(0))
}

/// The protocols the sites' records ran, each once, in the order first met, with how many
/// records ran each: the records' own copies, the robot's learner set aside (the analysis
/// recomputes every phase with one learner), and how many record files there are. Unreadable
/// records are left for the analysis to name.
pub fn record_protocols(sites: &[Site]) -> Result<(Vec<(ProtocolFile, usize)>, usize), LoadError> {
    let mut files = Vec::new();
    for site in sites {
        let folder = crate::folder::Folder::open(&site.dir).map_err(|cause| NotAFolder {
            path: site.dir.clone(),
            cause,
        })?;
        files.extend(Store::from_folder(folder).record_files());
    }
    // The protocols alone: each record is read, checked and learnt again by the analysis.
    let read: Vec<Option<ProtocolFile>> = crate::parallel::map(&files, |_, file| {
        file.protocol().map(|p| ProtocolFile {
            learner: Default::default(),
            ..p
        })
    });
    let mut seen: Vec<(ProtocolFile, usize)> = Vec::new();
    for p in read.into_iter().flatten() {
        match seen.iter_mut().find(|(q, _)| *q == p) {
            Some((_, n)) => *n += 1,
            None => seen.push((p, 1)),
        }
    }
    Ok((seen, files.len()))
}

/// The cohorts of several protocols from one pass over the sites' folders, the reward phases
/// learnt with the options' learner. Each record is read, checked and reduced to what the
/// analysis needs by one of the processor's cores, then dropped, so memory grows with the
/// participants' measures, not with their records. One participant ID in two sites, or two
/// sites' records of one protocol name with different contents, is refused.
pub fn load_all(
    sites: &[Site],
    protocols: &[&Protocol],
    options: LoadOptions,
) -> Result<Vec<Cohort>, LoadError> {
    let mut files = Vec::new();
    let mut unrecorded = Vec::new();
    let mut bad_logs = Vec::new();
    let mut logs = Vec::new();
    let mut audits = Vec::new();
    for site in sites {
        let folder = crate::folder::Folder::open(&site.dir).map_err(|cause| NotAFolder {
            path: site.dir.clone(),
            cause,
        })?;
        let store = Store::from_folder(folder);
        let records = store.record_files();
        match store.allocation_log() {
            Ok(log) => {
                let folded = crate::study::folded_ids(&records);
                let has_record = |id: &str| folded.contains(id);
                unrecorded.extend(log.iter().flat_map(|l| l.unrecorded(has_record)).cloned());
                logs.extend(log.map(|l| (site, l)));
            }
            Err(e) => bad_logs.push((
                store.dir().join(crate::study::ALLOCATION_LOG),
                e.to_string(),
            )),
        }
        audits.push((site, store.audit_marks()));
        files.extend(records.into_iter().map(|f| (site.name.clone(), f)));
    }
    same_participant(&files)?;
    let comparisons: Vec<Vec<Comparison>> =
        protocols.iter().map(|p| comparisons(&p.file)).collect();
    type Outcomes = Vec<Result<Participant, Exclusion>>;
    let checked: Vec<(PathBuf, Option<Summary>, Outcomes)> =
        crate::parallel::map(&files, |_, (site, file)| {
            let record = file
                .read()
                .map_err(|e| Exclusion::Unreadable(e.to_string()));
            let summary = record.as_ref().ok().map(|r| Summary::of(r, site));
            let outcomes = protocols
                .iter()
                .zip(&comparisons)
                .map(|(p, c)| match &record {
                    Ok(r) => participant(r, p, c, options).map(|part| Participant {
                        site: site.clone(),
                        ..part
                    }),
                    Err(e) => Err(e.clone()),
                })
                .collect();
            (file.path.clone(), summary, outcomes)
        });
    let mut cohorts: Vec<Cohort> = comparisons
        .into_iter()
        .map(|comparisons| Cohort {
            participants: Vec::new(),
            excluded: Vec::new(),
            comparisons,
            summaries: Vec::new(),
            unrecorded: unrecorded.clone(),
            bad_logs: bad_logs.clone(),
            disagreements: Vec::new(),
            include_pilots: options.include_pilots,
            learner: options.learner,
        })
        .collect();
    let mut summaries = Vec::new();
    for (path, summary, outcomes) in checked {
        summaries.extend(summary);
        for (cohort, r) in cohorts.iter_mut().zip(outcomes) {
            match r {
                Ok(p) => cohort.participants.push(p),
                Err(why) => cohort.excluded.push((path.clone(), why)),
            }
        }
    }
    if sites.len() > 1 {
        for (cohort, p) in cohorts.iter().zip(protocols) {
            other_version(cohort, p)?;
        }
    }
    let disagreements = disagreements(&audits, &logs, &summaries);
    for c in &mut cohorts {
        c.summaries = summaries.clone();
        c.disagreements = disagreements.clone();
    }
    Ok(cohorts)
}

/// How each site's records and logs disagree, a line each: the audit log's chain and marks,
/// and the allocation log's positions.
fn disagreements(
    audits: &[(&Site, (Option<String>, crate::study::AuditMarks))],
    logs: &[(&Site, crate::study::AllocationLog)],
    summaries: &[Summary],
) -> Vec<String> {
    let mut disagreements: Vec<String> = Vec::new();
    for (site, (chain, marks)) in audits {
        disagreements.extend(chain.iter().cloned());
        for s in summaries.iter().filter(|s| s.site == site.name) {
            disagreements.extend(marks.disagreements(&s.marked(), &site.dir));
        }
    }
    disagreements.extend(logs.iter().flat_map(|(site, log)| {
        let claims: Vec<_> = summaries
            .iter()
            .filter(|s| s.site == site.name)
            .filter_map(|s| s.claim.as_ref())
            .collect();
        let mut found = crate::study::disagreements(log, claims.iter().copied());
        if !found.is_empty() {
            // The log was read before the records: a start may have appended to it since (its
            // line comes before its record), so it is read again before anything is named.
            if let Ok(Some(now)) = Store::reader(&site.dir).and_then(|s| s.allocation_log()) {
                found = crate::study::disagreements(&now, claims.iter().copied());
            }
        }
        found.into_iter().map(|d| d.message(&site.dir))
    }));
    disagreements
}

/// Why a record does not count in a cohort.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Exclusion {
    /// It could not be read, or failed its check.
    #[error("{0}")]
    Unreadable(String),
    /// The participant declined consent (not a dropout: they never took part).
    #[error("declined consent")]
    Declined,
    /// A pilot's record (counted only with `--include-pilots`).
    #[error("a pilot's record (--include-pilots counts it)")]
    Pilot,
    /// The participant withdrew.
    #[error("withdrew: {}", crate::text::printable(.0))]
    Withdrawn(String),
    /// The experimenter excluded the record.
    #[error("excluded: {}", crate::text::printable(.0))]
    Excluded(String),
    /// The participant has not finished.
    #[error("unfinished ({done} of {of} phases, {answered} of {pairs} answers)")]
    Unfinished {
        /// Phases with a result.
        done: usize,
        /// Phases in all.
        of: usize,
        /// Pairs answered.
        answered: usize,
        /// Pairs in all.
        pairs: usize,
    },
    /// It ran another protocol.
    #[error(
        "it ran {}{} (pass --protocol with the file it ran)",
        crate::study::open::other_protocol(.theirs, .ours),
        .field.as_ref().map(|f| format!(": `{f}` differs")).unwrap_or_default()
    )]
    OtherProtocol {
        /// The record's protocol.
        theirs: String,
        /// The analysed one.
        ours: String,
        /// Where a protocol of the same name differs.
        field: Option<String>,
    },
    /// A compared phase is not in it, or not answered.
    #[error("phase {0}")]
    Phase(String),
}
