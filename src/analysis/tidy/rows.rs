//! The rows a record gives in each tidy table, and how a value is written in a cell: numbers as
//! Rust prints them (shortest round-trip, `.` decimals), empty for missing or not finite.

use super::Tables;
use crate::analysis::WriteError;
use crate::study::AnswerValue;
use crate::study::protocol::{Protocol, StepKind};
use crate::study::record::{Assignment, PairRecord, Record};

pub(super) fn num(x: f64) -> String {
    if x.is_finite() {
        x.to_string()
    } else {
        String::new()
    }
}
pub(super) fn opt_num(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}
pub(super) fn int(x: impl std::fmt::Display) -> String {
    x.to_string()
}
pub(super) fn opt_int<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}
pub(super) fn boolean(b: bool) -> String {
    if b { "true" } else { "false" }.into()
}
pub(super) fn text(s: &str) -> String {
    s.to_string()
}

/// Every row of one record, in every table.
pub(super) fn record_rows(
    t: &mut Tables,
    r: &Record,
    site: &str,
    analysed: bool,
) -> Result<(), WriteError> {
    participant_row(t, r, site, analysed)?;
    sitting_rows(t, r, site)?;
    phase_rows(t, r, site)?;
    step_rows(t, r, site)
}

/// The record's row of `participants`.
fn participant_row(
    t: &mut Tables,
    r: &Record,
    site: &str,
    analysed: bool,
) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site.to_string();
    let (assignment, position, replaces) = match &r.assignment {
        Assignment::Given => ("given", None, None),
        Assignment::Balanced { position, .. } => ("balanced", Some(*position), None),
        Assignment::Replacement {
            position, replaces, ..
        } => ("replacement", Some(*position), Some(replaces.clone())),
        Assignment::Pending => ("pending", None, None),
        Assignment::Random => ("random", None, None),
    };
    let allocated = !matches!(r.assignment, Assignment::Pending)
        && r.status != crate::study::record::Status::Declined;
    let status = serde_json::to_value(r.status)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let (answered, pairs) = r.answers();
    t.row(
        "participants",
        vec![
            id(),
            site(),
            text(&r.protocol.name),
            match r.group.filter(|_| allocated) {
                Some(g) => text(g.name()),
                None => String::new(),
            },
            text(assignment),
            opt_int(position),
            replaces.unwrap_or_default(),
            status,
            boolean(r.pilot),
            boolean(r.simulated()),
            boolean(r.scripted()),
            boolean(r.withdrawn().is_some()),
            r.withdrawn().map(|m| m.reason.clone()).unwrap_or_default(),
            boolean(r.excluded().is_some()),
            r.excluded().map(|m| m.reason.clone()).unwrap_or_default(),
            boolean(analysed),
            int(r.sittings.len()),
            int(r.created_ms),
            int(r.updated_ms),
            opt_int(r.declined_ms),
            int(answered),
            int(pairs),
            r.completion_code.clone().unwrap_or_default(),
        ],
    )?;
    Ok(())
}

/// A row of `sittings` per sitting.
fn sitting_rows(t: &mut Tables, r: &Record, site: &str) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site.to_string();
    for (k, s) in r.sittings.iter().enumerate() {
        t.row(
            "sittings",
            vec![
                id(),
                site(),
                int(k + 1),
                int(s.started_ms),
                text(&s.program),
                text(&s.robot),
                s.account.clone().unwrap_or_default(),
                s.host.clone().unwrap_or_default(),
                boolean(s.simulated),
                boolean(s.scripted),
            ],
        )?;
    }
    Ok(())
}

/// Each phase's ratings, its learner's result and the robot's run.
fn phase_rows(t: &mut Tables, r: &Record, site_name: &str) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site_name.to_string();
    // The record passed its check, so its protocol builds.
    let protocol = Protocol::build(r.protocol.clone()).ok();
    for (i, ph) in r.phases.iter().enumerate() {
        for (k, p) in ph.pairs.iter().enumerate() {
            rating_rows(t, r, i, k, p, &site())?;
        }
        let Some(res) = &ph.result else { continue };
        let gain = |a: usize, b: usize| opt_num(res.gain.map(|g| g[a][b]));
        let termination = res
            .termination
            .and_then(|x| serde_json::to_value(x).ok())
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        t.row(
            "phase_results",
            vec![
                id(),
                site(),
                ph.id.to_string(),
                text(&ph.skill),
                String::from(res.learner),
                res.learnt_from
                    .iter()
                    .map(|p| p.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
                int(res.iterations),
                boolean(res.converged),
                termination,
                int(res.rank),
                boolean(res.concave),
                gain(0, 0),
                gain(0, 1),
                gain(1, 0),
                gain(1, 1),
                num(res.scores.ade),
                num(res.scores.armse),
                num(res.scores.atr),
                num(res.scores.atr_ideal),
                num(res.scores.regret),
            ],
        )?;
        if let Some(run) = &res.robot {
            let skill = protocol.as_ref().map(|p| &p.phases[i].skill);
            robot_rows(t, r, site_name, &ph.id.to_string(), res, run, skill)?;
        }
    }
    Ok(())
}

/// A phase's rows of `robot_runs` and `robot_paths`.
fn robot_rows(
    t: &mut Tables,
    r: &Record,
    site: &str,
    phase: &str,
    res: &crate::study::PhaseResult,
    run: &crate::study::RobotRun,
    skill: Option<&crate::math::Skill>,
) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site.to_string();
    let end = run
        .reached
        .checked_sub(1)
        .and_then(|k| run.planned.get(k))
        .copied();
    let distance = end.zip(skill).map(|(e, s)| {
        let x = crate::math::State::new(e[0], e[1]);
        (x - s.nearest_target(x)).norm()
    });
    t.row(
        "robot_runs",
        vec![
            id(),
            site(),
            phase.to_string(),
            text(&run.robot),
            run.outcome.to_string(),
            int(run.planned.len()),
            int(run.reached),
            num(res.robot_start[0]),
            num(res.robot_start[1]),
            opt_num(end.map(|e| e[0])),
            opt_num(end.map(|e| e[1])),
            opt_num(distance),
        ],
    )?;
    for (k, x) in run.planned.iter().enumerate() {
        let ideal = run.ideal.get(k);
        t.row(
            "robot_paths",
            vec![
                id(),
                site(),
                phase.to_string(),
                int(k + 1),
                num(x[0]),
                num(x[1]),
                opt_num(ideal.map(|i| i[0])),
                opt_num(ideal.map(|i| i[1])),
                boolean(k < run.reached),
            ],
        )?;
    }
    Ok(())
}

/// The steps' rows: `consent`, and `answers` per questionnaire item.
fn step_rows(t: &mut Tables, r: &Record, site: &str) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site.to_string();
    for (j, step) in r.steps.iter().enumerate() {
        let Some(spec) = r.protocol.steps.get(j) else {
            continue;
        };
        match spec.kind {
            StepKind::Consent => t.row(
                "consent",
                vec![
                    id(),
                    site(),
                    text(&step.id),
                    opt_int(step.consent.as_ref().map(|c| c.agreed_ms)),
                    step.consent
                        .as_ref()
                        .map(|c| c.text_sha256.clone())
                        .unwrap_or_default(),
                    opt_int(r.declined_ms),
                ],
            )?,
            StepKind::Questionnaire => {
                for (a, item) in step.answers.iter().zip(&spec.items) {
                    let kind = serde_json::to_value(&item.answer)
                        .ok()
                        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(String::from))
                        .unwrap_or_default();
                    t.row(
                        "answers",
                        vec![
                            id(),
                            site(),
                            text(&step.id),
                            text(&a.item),
                            kind,
                            a.value.as_ref().map(value).unwrap_or_default(),
                            opt_int(a.shown_ms),
                            opt_int(a.confirmed_ms),
                            int(a.revisions.len() as u64 + a.revisions_dropped),
                        ],
                    )?;
                }
            }
            StepKind::Message | StepKind::Debrief => {}
        }
    }
    Ok(())
}

/// A questionnaire answer as one cell.
fn value(v: &AnswerValue) -> String {
    match v {
        AnswerValue::Likert(k) | AnswerValue::Choice(k) => k.to_string(),
        AnswerValue::Multi(ks) => ks
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(" "),
        AnswerValue::Number(x) => num(*x),
        AnswerValue::Text(s) => s.clone(),
    }
}

/// A pair's row, then its answer events and its revisions.
fn rating_rows(
    t: &mut Tables,
    r: &Record,
    phase: usize,
    k: usize,
    p: &PairRecord,
    site: &str,
) -> Result<(), WriteError> {
    let ph = &r.phases[phase];
    let teach = serde_json::to_value(ph.teach)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let response = p
        .confirmed_ms
        .zip(p.shown_ms)
        .map(|(c, s)| c.saturating_sub(s));
    let mut row = vec![
        r.participant.clone(),
        site.to_string(),
        ph.id.to_string(),
        int(phase + 1),
        text(&ph.skill),
        teach,
        boolean(ph.guided),
        int(k + 1),
        num(p.state[0]),
        num(p.state[1]),
        num(p.action[0]),
        num(p.action[1]),
        num(p.ideal_reward),
    ];
    row.extend([
        opt_num(p.reward),
        opt_num(p.reward.map(|x| (x - p.ideal_reward).abs())),
        num(p.slider_start),
        opt_num(p.demo.map(|d| d[0])),
        opt_num(p.demo.map(|d| d[1])),
        opt_num(p.ideal_action.map(|d| d[0])),
        opt_num(p.ideal_action.map(|d| d[1])),
        opt_int(p.first_shown_ms),
        opt_int(p.shown_ms),
        opt_int(p.confirmed_ms),
        opt_int(response),
        opt_int(p.confirmed_ms.map(|c| {
            // The last sitting begun by then (a clock stepped back counts in the first).
            r.sittings
                .iter()
                .filter(|s| s.started_ms <= c)
                .count()
                .max(1)
        })),
        int(p.revisions.len() as u64 + p.revisions_dropped),
        int(p.slider.len() as u64 + p.slider_dropped + p.arrow.len() as u64 + p.arrow_dropped),
    ]);
    t.row("ratings", row)?;
    let key = [
        r.participant.clone(),
        site.to_string(),
        ph.id.to_string(),
        int(k + 1),
    ];
    event_rows(t, &key, p)
}

/// A pair's answer events (the slider's moves, then the arrow's) and its revisions, each row
/// after the pair's `key` (participant, site, phase, pair).
fn event_rows(t: &mut Tables, key: &[String; 4], p: &PairRecord) -> Result<(), WriteError> {
    let key = || key.to_vec();
    let mut event = 0;
    for s in &p.slider {
        event += 1;
        let mut row = key();
        row.extend([
            int(event),
            int(s.t_ms),
            text("slider"),
            num(s.value),
            String::new(),
            String::new(),
        ]);
        t.row("answer_events", row)?;
    }
    for a in &p.arrow {
        event += 1;
        let mut row = key();
        row.extend([
            int(event),
            int(a.t_ms),
            text("arrow"),
            String::new(),
            num(a.action[0]),
            num(a.action[1]),
        ]);
        t.row("answer_events", row)?;
    }
    for (n, v) in p.revisions.iter().enumerate() {
        let mut row = key();
        row.extend([
            int(n + 1),
            opt_num(v.reward),
            opt_num(v.demo.map(|d| d[0])),
            opt_num(v.demo.map(|d| d[1])),
            opt_int(v.shown_ms),
            int(v.confirmed_ms),
        ]);
        t.row("revisions", row)?;
    }
    Ok(())
}
