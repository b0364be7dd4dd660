//! What a record must hold that its protocol alone does not say: the group its allocation
//! position draws, at least one sitting and times in order, and each answer as the engine leaves
//! it (the confirmed reward is where the slider last stood, a person's reward on the slider's
//! steps). A record edited against these is refused as the others are (`docs/records.md`).

use super::{RecordError, close, invalid};
use crate::study::allocation::block_group;
use crate::study::protocol::{Protocol, SliderSpec, TeachMode};
use crate::study::record::{Assignment, PairRecord, Record};

/// How far a wall clock may step back between two events of one record (an NTP correction, a
/// laptop's clock set by hand) before their order counts as edited, ms.
pub const CLOCK_STEP_MS: u64 = 60_000;

/// Whether `later` is not before `earlier`, but for a clock stepping back [`CLOCK_STEP_MS`].
fn in_order(earlier: u64, later: u64) -> bool {
    later.saturating_add(CLOCK_STEP_MS) >= earlier
}

/// The group follows from a balanced allocation, which follows the protocol's own; a record
/// that was never allocated (pending) holds none.
pub(super) fn assignment(record: &Record, protocol: &Protocol) -> Result<(), RecordError> {
    if record.assignment == Assignment::Pending {
        return pending(record);
    }
    let Some(group) = record.group else {
        return Err(invalid(
            "group",
            "none, but the record was allocated (only a pending or declined record has no group)",
        ));
    };
    let (position, block_size, seed) = match &record.assignment {
        Assignment::Balanced {
            position,
            block_size,
            seed,
        }
        | Assignment::Replacement {
            position,
            block_size,
            seed,
            ..
        } => (*position, *block_size, *seed),
        Assignment::Given => return Ok(()),
        Assignment::Random if record.pilot => return Ok(()),
        Assignment::Random => {
            return Err(invalid(
                "assignment",
                "drawn at random outside the sequence, which only a pilot's is",
            ));
        }
        Assignment::Pending => return pending(record),
    };
    let spec = protocol.file.assignment;
    if (block_size, seed) != (spec.block_size, spec.seed) {
        return Err(invalid(
            "assignment",
            format!(
                "block size {block_size} and seed {seed}, but its protocol allocates in blocks of {} with seed {}",
                spec.block_size, spec.seed
            ),
        ));
    }
    let drawn = block_group(position, block_size, seed);
    if drawn != group {
        return Err(invalid(
            "group",
            format!(
                "{}, but allocation position {position} draws {}",
                group.name(),
                drawn.name()
            ),
        ));
    }
    Ok(())
}

/// Withdrawals and exclusions: each at most once, with a reason given, and who sat each
/// sitting written as this program writes it (printable, short).
pub(super) fn marks(record: &Record) -> Result<(), RecordError> {
    use crate::study::record::MarkKind;
    for kind in [MarkKind::Withdrawn, MarkKind::Excluded] {
        if record.marks.iter().filter(|m| m.kind == kind).count() > 1 {
            return Err(invalid("marks", format!("{kind:?} twice")));
        }
    }
    for m in &record.marks {
        crate::study::allocation::check_reason(&m.reason)
            .map_err(|why| invalid("marks", why.to_string()))?;
    }
    let fields = record.sittings.iter().flat_map(|s| [&s.account, &s.host]);
    for f in fields.flatten() {
        if f.chars().count() > 80 || f.chars().any(char::is_control) {
            return Err(invalid(
                "sittings",
                "an account or host name that is not one (too long, or control characters)",
            ));
        }
    }
    Ok(())
}

/// A record not allocated yet is one whose consent is still to come: nothing answered, not
/// finished, and a protocol that allocates on consent.
fn pending(record: &Record) -> Result<(), RecordError> {
    let consented = record.steps.iter().any(|s| s.consent.is_some());
    if record.status == crate::study::record::Status::Complete
        || consented
        || record.answers().0 > 0
    {
        return Err(invalid(
            "assignment",
            "not allocated yet, but consent was given or answers saved (allocation comes with consent)",
        ));
    }
    if let Some(g) = record.group {
        return Err(invalid(
            "group",
            format!("{}, but the record is not allocated yet", g.name()),
        ));
    }
    Ok(())
}

/// At least one sitting, started in order, and the record's own times around them.
pub(super) fn sittings(record: &Record) -> Result<(), RecordError> {
    let Some(first) = record.sittings.first() else {
        return Err(invalid(
            "sittings",
            "none: every record is made by a sitting",
        ));
    };
    if let Some(k) = record
        .sittings
        .windows(2)
        .position(|w| !in_order(w[0].started_ms, w[1].started_ms))
    {
        return Err(invalid(
            format!("sittings[{}]", k + 1),
            "started before the sitting it follows",
        ));
    }
    if !in_order(record.created_ms, first.started_ms)
        || !in_order(first.started_ms, record.created_ms)
    {
        return Err(invalid("created_ms", "not when its first sitting started"));
    }
    if !in_order(record.created_ms, record.updated_ms) {
        return Err(invalid("updated_ms", "before the record was created"));
    }
    Ok(())
}

/// An answer as the engine leaves it: confirmed where the slider (or the arrow) last stood, a
/// person's reward on the slider's steps, and its times in order.
pub(super) fn answer(
    p: &PairRecord,
    teach: TeachMode,
    slider: &SliderSpec,
    person: bool,
    at: &str,
) -> Result<(), RecordError> {
    match teach {
        TeachMode::Rewards => {
            let stood = p.slider.last().map_or(p.slider_start, |m| m.value);
            if let Some(r) = p.reward
                && !close(r, stood)
            {
                return Err(invalid(
                    at,
                    format!("reward {r} is not where the slider last stood ({stood})"),
                ));
            }
        }
        TeachMode::Actions => {
            let stood = p.arrow.last().map_or([0.0, 0.0], |m| m.action);
            if let Some(u) = p.demo
                && !(close(u[0], stood[0]) && close(u[1], stood[1]))
            {
                return Err(invalid(
                    at,
                    format!(
                        "demonstrated action ({}, {}) is not where the arrow last stood",
                        u[0], u[1]
                    ),
                ));
            }
        }
    }
    if person && regular(slider) {
        // The keys move by steps from the middle, Home and End go to the ends and a click lands
        // on a step: only a simulated teacher answers between them.
        if let Some(v) = super::slider_values(p).find(|&v| !on_step(v, slider)) {
            return Err(invalid(
                at,
                format!(
                    "reward {v} is between the slider's steps of {} (a person's answer is always on one)",
                    slider.fine
                ),
            ));
        }
    }
    if let (Some(shown), Some(confirmed)) = (p.shown_ms, p.confirmed_ms)
        && !in_order(shown, confirmed)
    {
        return Err(invalid(at, "confirmed before it was shown"));
    }
    if p.revisions
        .iter()
        .any(|r| r.shown_ms.is_some_and(|s| !in_order(s, r.confirmed_ms)))
    {
        return Err(invalid(
            at,
            "an earlier answer was confirmed before it was shown",
        ));
    }
    // Every showing, and so all of the history, comes after the first.
    let first_shown = p.first_shown_ms.or(p.shown_ms);
    if let (Some(first), Some(shown)) = (p.first_shown_ms, p.shown_ms)
        && !in_order(first, shown)
    {
        return Err(invalid(at, "shown before it was first shown"));
    }
    let times: Vec<u64> = p.slider.iter().map(|m| m.t_ms).collect();
    let arrows: Vec<u64> = p.arrow.iter().map(|m| m.t_ms).collect();
    let revised: Vec<u64> = p.revisions.iter().map(|r| r.confirmed_ms).collect();
    for (what, t) in [("slider", times), ("arrow", arrows), ("revision", revised)] {
        if t.windows(2).any(|w| !in_order(w[0], w[1])) {
            return Err(invalid(
                at,
                format!("its {what} history is out of time order"),
            ));
        }
        let first_before_shown = first_shown
            .zip(t.first())
            .is_some_and(|(s, &f)| !in_order(s, f));
        if first_before_shown {
            return Err(invalid(
                at,
                format!("its {what} history starts before the pair was shown"),
            ));
        }
    }
    Ok(())
}

/// Whether `v` is a whole number of fine steps from the slider's lowest value.
fn on_step(v: f64, s: &SliderSpec) -> bool {
    whole((v - s.min) / s.fine)
}

fn whole(x: f64) -> bool {
    close(x, x.round())
}

/// Whether every value the keys and clicks reach is on one grid of fine steps: the scale is a
/// whole number of them, the coarse step too, and the middle (where the slider starts) is on one.
/// On other scales, a person's answers can fall between steps, and they are not checked.
fn regular(s: &SliderSpec) -> bool {
    let span = (s.max - s.min) / s.fine;
    whole(span) && whole(s.coarse / s.fine) && whole(span / 2.0)
}
