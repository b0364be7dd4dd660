//! One record's participant: its test phases recomputed from the recorded pairs and rewards
//! (or, for records made in this process, taken as the engine recorded them), or why the record
//! does not count.

use std::collections::BTreeMap;

use super::{
    AnsweredPair, Cohort, Comparison, Exclusion, LoadOptions, Participant, PhaseData, comparisons,
    first_difference,
};
use crate::analysis::diagnosis;
use crate::math::State;
use crate::study::Record;
use crate::study::outcome;
use crate::study::protocol::{Protocol, ProtocolFile};
use crate::study::record::Status;

/// A record's participant, or why the record does not count.
pub fn participant(
    record: &Record,
    protocol: &Protocol,
    comparisons: &[Comparison],
    options: LoadOptions,
) -> Result<Participant, Exclusion> {
    counts(record, options)?;
    same_protocol(record, protocol)?;
    // The record runs this very protocol (checked above): only its start states are its own.
    let mut own = protocol.clone();
    own.starts = record
        .evaluation_starts
        .iter()
        .map(|&s| State::from(s))
        .collect();
    let mut phases = BTreeMap::new();
    for id in comparisons.iter().flat_map(|c| [&c.before, &c.after]) {
        let i = own
            .phases
            .iter()
            .position(|p| &p.spec.id == id)
            .ok_or_else(|| Exclusion::Phase(format!("{id} is missing")))?;
        if !record.phases[i].pairs.iter().all(|p| p.answered()) {
            return Err(Exclusion::Phase(format!("{id} has unanswered pairs")));
        }
        phases.insert(id.clone(), Box::new(phase_data(record, &own, i, options)));
    }
    let group = record.group.ok_or_else(|| {
        Exclusion::Unreadable("it holds no group, though it is complete".to_string())
    })?;
    Ok(Participant {
        id: record.participant.clone(),
        site: String::new(),
        group,
        phases,
        beliefs: if options.figures {
            diagnosis::diagnose_with(record, &own)
        } else {
            Vec::new()
        },
    })
}

/// Whether the record counts at all: not declined, a pilot, withdrawn, excluded or unfinished.
fn counts(record: &Record, options: LoadOptions) -> Result<(), Exclusion> {
    if record.status == Status::Declined {
        return Err(Exclusion::Declined);
    }
    if record.pilot && !options.include_pilots {
        return Err(Exclusion::Pilot);
    }
    if let Some(m) = record.withdrawn() {
        return Err(Exclusion::Withdrawn(m.reason.clone()));
    }
    if let Some(m) = record.excluded() {
        return Err(Exclusion::Excluded(m.reason.clone()));
    }
    if record.status != Status::Complete {
        let done = record.phases.iter().filter(|p| p.result.is_some()).count();
        let (answered, pairs) = record.answers();
        return Err(Exclusion::Unfinished {
            done,
            of: record.phases.len(),
            answered,
            pairs,
        });
    }
    Ok(())
}

/// Whether the record ran this protocol.
fn same_protocol(record: &Record, protocol: &Protocol) -> Result<(), Exclusion> {
    // The learner the robot ran is not what the participant was asked: the analysis recomputes
    // every phase with one learner, so records that ran either count together.
    let asked = ProtocolFile {
        learner: protocol.file.learner,
        ..record.protocol.clone()
    };
    if asked != protocol.file {
        let same_name = record.protocol.name == protocol.file.name;
        return Err(Exclusion::OtherProtocol {
            theirs: record.protocol.name.clone(),
            ours: protocol.file.name.clone(),
            field: same_name
                .then(|| first_difference(&protocol.file, &asked))
                .flatten(),
        });
    }
    Ok(())
}

/// Phase `i` of the record recomputed with the analysis's learner: its scores, and for the
/// figures its answers, path and beliefs.
fn phase_data(record: &Record, own: &Protocol, i: usize, options: LoadOptions) -> PhaseData {
    let (result, _) = outcome::learn_phase_with(own, record, i, options.learner);
    let (trajectory, ideal) = if options.figures {
        outcome::trajectories(own, i, &result)
    } else {
        (Vec::new(), Vec::new())
    };
    let policy = outcome::policy(own, i, &result);
    // The answers as shown are for the figures and `analyze --csv` only: an export writes
    // them from the record itself, and keeps per participant only what its tests need.
    let (pairs, demos) = if options.figures {
        answers(&record.phases[i])
    } else {
        (Vec::new(), Vec::new())
    };
    PhaseData {
        skill: own.phases[i].spec.skill.clone(),
        scores: result.scores,
        converged: result.converged,
        pairs,
        errors: outcome::errors(record, i),
        demos,
        policy,
        trajectory,
        ideal,
    }
}

/// The participants of records made in this process (simulations, power analysis), taking the
/// learner's results as the engine recorded them rather than recomputing them: the engine
/// computed them with the same function on the same pairs and start states a moment ago.
pub fn from_records<R: std::borrow::Borrow<Record>>(
    records: impl IntoIterator<Item = R>,
    protocol: &Protocol,
) -> Cohort {
    let comparisons = comparisons(&protocol.file);
    let mut cohort = Cohort {
        participants: Vec::new(),
        excluded: Vec::new(),
        comparisons,
        summaries: Vec::new(),
        unrecorded: Vec::new(),
        bad_logs: Vec::new(),
        disagreements: Vec::new(),
        include_pilots: false,
        // The engine's results, computed with the protocol's own learner.
        learner: protocol.file.learner,
    };
    // One record at a time, reduced to its measures and dropped: a caller that makes records
    // lazily holds one at a time, however large the cohort.
    for r in records {
        let r: &Record = r.borrow();
        let mut phases = BTreeMap::new();
        for id in cohort
            .comparisons
            .iter()
            .flat_map(|c| [&c.before, &c.after])
        {
            let Some(ph) = r.phases.iter().find(|p| &p.id == id) else {
                continue;
            };
            let Some(result) = ph.result.as_ref() else {
                continue;
            };
            let (pairs, demos) = answers(ph);
            let i = r.phases.iter().position(|p| &p.id == id).unwrap_or(0);
            phases.insert(
                id.clone(),
                Box::new(PhaseData {
                    skill: ph.skill.clone(),
                    scores: result.scores,
                    converged: result.converged,
                    pairs,
                    errors: outcome::errors(r, i),
                    demos,
                    policy: outcome::policy(protocol, i, result),
                    // Paths are for figures, which no caller of this draws: left out, they
                    // are most of a participant's measures (power at 800 per group: 36 → 13 MB).
                    trajectory: Vec::new(),
                    ideal: Vec::new(),
                }),
            );
        }
        // A simulated teacher is always given its group.
        let Some(group) = r.group else { continue };
        cohort.participants.push(Participant {
            id: r.participant.clone(),
            site: String::new(),
            group,
            phases,
            // The power analysis needs no beliefs; simulate and analyze recompute them.
            beliefs: Vec::new(),
        });
    }
    cohort
}

/// A phase's answers: per pair as shown and answered, and for action phases (demonstrated
/// action, ideal action).
fn answers(ph: &crate::study::record::PhaseRecord) -> AnswerRows {
    let pairs = ph
        .pairs
        .iter()
        .map(|p| AnsweredPair {
            state: p.state,
            action: p.action,
            ideal_reward: p.ideal_reward,
            reward: p.reward.unwrap_or(f64::NAN),
        })
        .collect();
    let demos = ph
        .pairs
        .iter()
        .filter_map(|p| Some((p.demo?, p.ideal_action?)))
        .collect();
    (pairs, demos)
}

type AnswerRows = (Vec<AnsweredPair>, Vec<([f64; 2], [f64; 2])>);
