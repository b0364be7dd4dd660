//! `rewardlab diagnose`: the teacher model fitted to every reward phase of the given records,
//! as a table and as JSON Lines.

use serde::Serialize;

use crate::math::diagnose::{self, Fit, Rated, WEIGHTS};
use crate::study::protocol::TeachMode;
use crate::study::{Protocol, Record};

/// One participant's phase, diagnosed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The participant.
    pub participant: String,
    /// Their group.
    pub group: String,
    /// The phase.
    pub phase: crate::study::PhaseId,
    /// Its skill.
    pub skill: String,
    /// Weight of the state cost (null where the phase cannot identify it).
    pub w_s: Option<f64>,
    /// Weight of the action cost.
    pub w_a: Option<f64>,
    /// Reward for progress toward the target.
    pub w_p: Option<f64>,
    /// Offset.
    pub b: Option<f64>,
    /// Standard errors by weight.
    pub se: std::collections::BTreeMap<&'static str, Option<f64>>,
    /// Residual standard deviation.
    pub residual_sd: Option<f64>,
    /// R².
    pub r2: Option<f64>,
    /// Rank of the fit's design (4 when every weight is identified).
    pub rank: usize,
    /// Whether the robot's learner settled on this phase's answers (LSPI before its cap), as the
    /// record says; absent for a phase without a result.
    pub learner_converged: Option<bool>,
    /// The weights the phase identifies.
    pub identified: Vec<&'static str>,
    /// Weights it cannot tell apart.
    pub confounded: Vec<Vec<&'static str>>,
    /// The one-line reading.
    pub reading: String,
}

/// The rated pairs of a phase of a record.
pub fn rated(record: &Record, phase: usize) -> Vec<Rated> {
    crate::study::outcome::rated_pairs(record, phase)
}

/// Every answered reward phase of a record, diagnosed (its own protocol copy rebuilt).
pub fn diagnose_record(record: &Record) -> Result<Vec<Diagnosis>, crate::study::ProtocolError> {
    let protocol = Protocol::build(record.protocol.clone())?;
    Ok(diagnose_with(record, &protocol))
}

/// Every answered reward phase of a record of `protocol`, diagnosed.
pub fn diagnose_with(record: &Record, protocol: &Protocol) -> Vec<Diagnosis> {
    let mut out = Vec::new();
    for (i, (ph, rec)) in protocol.phases.iter().zip(&record.phases).enumerate() {
        if ph.spec.teach != TeachMode::Rewards {
            continue;
        }
        let pairs = rated(record, i);
        if pairs.len() < rec.pairs.len() || pairs.is_empty() {
            continue;
        }
        let f: Fit = diagnose::fit(&ph.skill, &pairs);
        let reading = diagnose::summary(&ph.skill, &pairs, &f);
        out.push(Diagnosis {
            participant: record.participant.clone(),
            group: record.group.map(|g| g.name()).unwrap_or_default().into(),
            phase: rec.id.clone(),
            skill: rec.skill.clone(),
            w_s: f.weights[0],
            w_a: f.weights[1],
            w_p: f.weights[2],
            b: f.weights[3],
            se: WEIGHTS.iter().zip(f.se).map(|(n, s)| (*n, s)).collect(),
            residual_sd: f.residual_sd,
            r2: f.r2,
            rank: f.rank,
            learner_converged: rec.result.as_ref().map(|r| r.converged),
            identified: f.identified,
            confounded: f.confounded,
            reading,
        });
    }
    out
}

/// The diagnoses as aligned text.
pub fn plain(rows: &[Diagnosis]) -> String {
    let v = |x: Option<f64>, se: Option<f64>| match (x, se) {
        (Some(x), Some(se)) => format!("{x:>6.2}±{se:<5.2}"),
        (Some(x), None) => format!("{x:>6.2}      "),
        (None, _) => "     —      ".into(),
    };
    let mut out = format!(
        "{:<22} {:<8} {:<5} {:<4} {:>12} {:>12} {:>12} {:>12} {:>6} {:>5} {:<7}  reading\n",
        "participant",
        "group",
        "phase",
        "skill",
        "w_s",
        "w_a",
        "w_p",
        "b",
        "resid",
        "R²",
        "settled"
    );
    for r in rows {
        out += &format!(
            "{:<22} {:<8} {:<5} {:<4} {} {} {} {} {:>6} {:>5} {:<7}  {}\n",
            r.participant,
            r.group,
            r.phase,
            r.skill,
            v(r.w_s, r.se["w_s"]),
            v(r.w_a, r.se["w_a"]),
            v(r.w_p, r.se["w_p"]),
            v(r.b, r.se["b"]),
            r.residual_sd.map_or("—".into(), |s| format!("{s:.1}")),
            r.r2.map_or("—".into(), |s| format!("{s:.2}")),
            match r.learner_converged {
                Some(true) => "yes",
                Some(false) => "no",
                None => "—",
            },
            r.reading
        );
    }
    out
}
