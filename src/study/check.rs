//! A record checked against its own protocol before anything uses it (resume, analysis,
//! diagnosis, exports): its format, its phases and pairs, the ideal rewards recomputed from the
//! skills, every answer on the slider's scale or in the admissible box, and its evaluation starts
//! in the workspace. A record that fails is named with the reason and never rewritten
//! (`docs/records.md`).

use super::id::is_id;
use super::protocol::{Group, Protocol, SliderSpec, TeachMode};
use super::record::{FORMAT, Learner, MAX_HISTORY, PairRecord, PhaseRecord, Record, Status};
use crate::math::{ACTION_LIMIT, State, in_workspace};

mod consistency;
mod steps;

/// What is wrong with a record.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// Written by another version of the format.
    #[error(
        "format {found}, but this rewardlab reads format {FORMAT} only; analyse it with the version that wrote it"
    )]
    Format {
        /// The record's format.
        found: u32,
    },
    /// The participant field is not a valid ID.
    #[error("its participant {} is not a valid participant ID", crate::text::quoted(.0))]
    BadId(String),
    /// A stored phase result is not what the record's answers give (an edit by hand).
    #[error("a stored result is not what its own answers give: {0}")]
    Result(crate::study::outcome::ResultMismatch),
    /// Its own protocol copy does not validate.
    #[error("its protocol is not valid: {0}")]
    Protocol(String),
    /// Something in it is not what its protocol makes, or is out of range.
    #[error("{at}: {what}")]
    Invalid {
        /// Where: the phase and pair.
        at: String,
        /// What is wrong.
        what: String,
    },
}

fn invalid(at: impl Into<String>, what: impl Into<String>) -> RecordError {
    RecordError::Invalid {
        at: at.into(),
        what: what.into(),
    }
}

/// Whether two recomputed numbers agree (they come from the same formulas; the tolerance only
/// absorbs rounding differences between builds).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn in_box(u: [f64; 2]) -> bool {
    u.iter().all(|v| v.abs() <= ACTION_LIMIT)
}

/// Every value a pair's slider held: the reward, the earlier answers, the slider's history.
fn slider_values(p: &PairRecord) -> impl Iterator<Item = f64> + '_ {
    p.reward
        .iter()
        .chain(p.revisions.iter().filter_map(|r| r.reward.as_ref()))
        .chain(p.slider.iter().map(|m| &m.value))
        .copied()
}

fn on_scale(v: f64, s: &SliderSpec) -> bool {
    (s.min..=s.max).contains(&v)
}

/// Checks a record whole, returning its protocol (built from the record's own copy).
pub fn check(record: &Record) -> Result<Protocol, RecordError> {
    if record.format != FORMAT {
        return Err(RecordError::Format {
            found: record.format,
        });
    }
    if !is_id(&record.participant) {
        return Err(RecordError::BadId(record.participant.clone()));
    }
    let protocol = Protocol::build(record.protocol.clone())
        .map_err(|e| RecordError::Protocol(e.to_string()))?;
    // What this protocol makes for this participant: the pairs, ideal rewards and guidance.
    let expected = &Record::fresh(
        &protocol,
        &record.participant,
        // A record without a group (pending, declined) has its guidance computed as the
        // placeholder's; one that needs a group and lacks it is refused by the assignment check.
        record.group.unwrap_or(Group::Control),
        record.assignment.clone(),
        "",
        0,
    );
    steps::steps(record, &protocol)?;
    consistency::marks(record)?;
    if record.status == Status::Declined {
        consistency::sittings(record)?;
        return Ok(protocol);
    }
    if record.phases.len() != expected.phases.len() {
        return Err(invalid(
            "phases",
            format!(
                "{} phases, but its protocol has {}",
                record.phases.len(),
                expected.phases.len()
            ),
        ));
    }
    consistency::assignment(record, &protocol)?;
    consistency::sittings(record)?;
    for (i, (got, want)) in record.phases.iter().zip(&expected.phases).enumerate() {
        check_phase(record, &protocol, i, got, want)?;
    }
    if record.status == Status::Complete && record.phases.iter().any(|p| p.result.is_none()) {
        return Err(invalid("status", "complete, but a phase has no result"));
    }
    check_starts(record, &protocol, expected)?;
    Ok(protocol)
}

/// One phase against what its protocol makes: its kind, its pairs and their answers, and a
/// result only once every pair is answered, from the learner its protocol runs.
fn check_phase(
    record: &Record,
    protocol: &Protocol,
    i: usize,
    got: &PhaseRecord,
    want: &PhaseRecord,
) -> Result<(), RecordError> {
    let person = !record.sittings.iter().any(|s| s.simulated);
    let slider = protocol.file.slider;
    let at = format!("phases[{i}] ({})", want.id);
    let same_phase = got.id == want.id
        && got.skill == want.skill
        && got.teach == want.teach
        && got.guided == want.guided
        // Older records hold no timing; a record that holds one holds its protocol's.
        && (got.show_ideal.is_none() || got.show_ideal == want.show_ideal);
    if !same_phase {
        return Err(invalid(
            at,
            "its id, skill, teaching mode or guidance differs from its protocol's",
        ));
    }
    if got.pairs.len() != want.pairs.len() {
        return Err(invalid(
            at,
            format!(
                "{} pairs, but its protocol has {}",
                got.pairs.len(),
                want.pairs.len()
            ),
        ));
    }
    for (k, (p, w)) in got.pairs.iter().zip(&want.pairs).enumerate() {
        let at = format!("{at} pair {}", k + 1);
        check_pair(p, w, got.teach, &slider, &at)?;
        consistency::answer(p, got.teach, &slider, person, &at)?;
    }
    let all_answered = got.pairs.iter().all(PairRecord::answered);
    if got.result.is_some() && !all_answered {
        return Err(invalid(
            at,
            "it has a learner's result but unanswered pairs",
        ));
    }
    let learner = match got.teach {
        TeachMode::Rewards => Learner::Reward(protocol.file.learner),
        TeachMode::Actions => Learner::Ridge,
    };
    if got.result.as_ref().is_some_and(|r| r.learner != learner) {
        return Err(invalid(
            at,
            format!(
                "its result names a learner its protocol does not run (this one runs {} on rewards, ridge on actions)",
                protocol.file.learner.name()
            ),
        ));
    }
    Ok(())
}

/// The evaluation's start states: as many as the protocol asks for, each in the workspace and
/// the one its seed draws (recomputed, in `expected`).
fn check_starts(
    record: &Record,
    protocol: &Protocol,
    expected: &Record,
) -> Result<(), RecordError> {
    let starts = &record.evaluation_starts;
    if starts.len() != protocol.file.evaluation.starts {
        return Err(invalid(
            "evaluation_starts",
            format!(
                "{} start states, but its protocol asks for {}",
                starts.len(),
                protocol.file.evaluation.starts
            ),
        ));
    }
    if let Some(k) = starts.iter().position(|&s| !in_workspace(State::from(s))) {
        return Err(invalid(
            format!("evaluation_starts[{k}]"),
            "outside the workspace (±70 mm)",
        ));
    }
    // Drawn from the protocol's seed: every one can be drawn again.
    let drawn = &expected.evaluation_starts;
    let redrawn = |(a, b): (&[f64; 2], &[f64; 2])| close(a[0], b[0]) && close(a[1], b[1]);
    if let Some(k) = starts.iter().zip(drawn).position(|p| !redrawn(p)) {
        return Err(invalid(
            format!("evaluation_starts[{k}]"),
            "not the start state its protocol's seed draws",
        ));
    }
    Ok(())
}

/// One pair against what its protocol makes.
fn check_pair(
    p: &PairRecord,
    want: &PairRecord,
    teach: TeachMode,
    slider: &SliderSpec,
    at: &str,
) -> Result<(), RecordError> {
    if p.state != want.state || p.action != want.action {
        return Err(invalid(
            at,
            "its state or action is not the one its protocol makes",
        ));
    }
    if !close(p.ideal_reward, want.ideal_reward) {
        return Err(invalid(
            at,
            format!(
                "ideal reward {} is not the skill's reward for the pair ({})",
                p.ideal_reward, want.ideal_reward
            ),
        ));
    }
    let ideal_action_ok = match (p.ideal_action, want.ideal_action) {
        (None, None) => true,
        (Some(a), Some(b)) => close(a[0], b[0]) && close(a[1], b[1]),
        _ => false,
    };
    if !ideal_action_ok {
        return Err(invalid(
            at,
            "its ideal action is not the skill's ideal action for the state",
        ));
    }
    if !close(p.slider_start, want.slider_start) {
        return Err(invalid(
            at,
            format!(
                "slider start {} is not where its protocol starts the slider ({})",
                p.slider_start, want.slider_start
            ),
        ));
    }
    let scale = format!("the slider's scale ({} … {})", slider.min, slider.max);
    if let Some(r) = slider_values(p).find(|&r| !on_scale(r, slider)) {
        return Err(invalid(at, format!("reward {r} is off {scale}")));
    }
    let demos = p
        .demo
        .iter()
        .chain(p.revisions.iter().filter_map(|r| r.demo.as_ref()))
        .chain(p.arrow.iter().map(|m| &m.action));
    if let Some(u) = demos.into_iter().find(|&&u| !in_box(u)) {
        return Err(invalid(
            at,
            format!(
                "demonstrated action ({}, {}) is outside the admissible box (±{ACTION_LIMIT} mm)",
                u[0], u[1]
            ),
        ));
    }
    let over = [p.slider.len(), p.arrow.len(), p.revisions.len()];
    if over.iter().any(|&n| n > MAX_HISTORY) {
        return Err(invalid(
            at,
            format!(
                "a history longer than {MAX_HISTORY} entries (this program keeps at most that many)"
            ),
        ));
    }
    let wrong_kind = match teach {
        TeachMode::Rewards => p.demo.is_some(),
        TeachMode::Actions => p.reward.is_some(),
    };
    if wrong_kind {
        return Err(invalid(at, "its answer is of the other teaching mode"));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
