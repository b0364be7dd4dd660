//! Teacher diagnosis: what a participant believes about the reward. The rewards of a phase are
//! fitted by least squares to `j̃ ≈ −w_s·s(x) − w_a·a(u) + w_p·p(x, u) + b`, with `s` the
//! skill's state cost, `a` its action cost and `p(x, u) = s(x) − s(x + u)` the progress toward the
//! target. The ideal teacher has `w_s = w_a = 1`, `w_p = b = 0`. A curriculum phase may not tell
//! every weight apart (one state, one move size): those are named, not estimated. The readings
//! put the largest departures from the ideal into plain words.

use nalgebra::{Matrix4, SymmetricEigen, Vector4};
use serde::Serialize;

use super::{Action, Skill, State};

/// The weights' names, in the order of the fit.
pub const WEIGHTS: [&str; 4] = ["w_s", "w_a", "w_p", "b"];
/// The ideal teacher's weights.
pub const IDEAL: [f64; 4] = [1.0, 1.0, 0.0, 0.0];

/// A rated pair, as the learner sees it.
pub use super::Pair as Rated;

/// The fitted teacher model of one phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// The weights, `None` where the phase cannot identify them.
    pub weights: [Option<f64>; 4],
    /// Their standard errors (`None` where not identified or no residual degrees of freedom).
    pub se: [Option<f64>; 4],
    /// Standard deviation of the residuals (consistency), `None` without degrees of freedom.
    pub residual_sd: Option<f64>,
    /// R² of the fit (`None` when the rewards do not vary).
    pub r2: Option<f64>,
    /// Rank of the design (4 when every weight is identified).
    pub rank: usize,
    /// The weights the phase identifies.
    pub identified: Vec<&'static str>,
    /// Groups of weights the phase cannot tell apart.
    pub confounded: Vec<Vec<&'static str>>,
}

/// The model's four columns for one pair: `(−s, −a, p, 1)`.
fn row(skill: &Skill, x: State, u: Action) -> [f64; 4] {
    let s = skill.state_cost(x);
    [-s, -skill.action_cost(u), s - skill.state_cost(x + u), 1.0]
}

/// Least squares through the normal equations' eigen-decomposition: eigenvalues below
/// `1e−10 ·` the largest span the design's null space, and a weight with a component there is
/// not identified (it trades off against the others it shares that direction with).
pub fn fit(skill: &Skill, pairs: &[Rated]) -> Fit {
    let n = pairs.len();
    let rows: Vec<[f64; 4]> = pairs
        .iter()
        .map(|p| row(skill, p.state, p.action))
        .collect();
    let mut g = Matrix4::zeros();
    let mut xty = Vector4::zeros();
    for (r, p) in rows.iter().zip(pairs) {
        let v = Vector4::from(*r);
        g += v * v.transpose();
        xty += v * p.reward;
    }
    let eigen = SymmetricEigen::new(g);
    let max = eigen.eigenvalues.max().max(0.0);
    let tol = 1e-10 * max.max(f64::MIN_POSITIVE);
    let kept: Vec<usize> = (0..4).filter(|&k| eigen.eigenvalues[k] > tol).collect();
    let null: Vec<Vector4<f64>> = (0..4)
        .filter(|k| !kept.contains(k))
        .map(|k| eigen.eigenvectors.column(k).into_owned())
        .collect();
    let rank = kept.len();
    // G⁺ = Σ_kept v vᵀ / λ.
    let pinv: Matrix4<f64> = kept
        .iter()
        .map(|&k| {
            let v = eigen.eigenvectors.column(k);
            v * v.transpose() / eigen.eigenvalues[k]
        })
        .fold(Matrix4::zeros(), |acc, m| acc + m);
    let beta = pinv * xty;
    let in_null = |j: usize| null.iter().any(|v| v[j].abs() > 1e-6);
    let identified: Vec<usize> = (0..4).filter(|&j| !in_null(j)).collect();
    let mut confounded = Vec::new();
    for v in &null {
        let group: Vec<&'static str> = (0..4)
            .filter(|&j| v[j].abs() > 1e-6)
            .map(|j| WEIGHTS[j])
            .collect();
        if !group.is_empty() && !confounded.contains(&group) {
            confounded.push(group);
        }
    }
    let rss: f64 = rows
        .iter()
        .zip(pairs)
        .map(|(r, p)| (p.reward - Vector4::from(*r).dot(&beta)).powi(2))
        .sum();
    let dof = n.saturating_sub(rank);
    let sigma2 = (dof > 0).then(|| rss / dof as f64);
    let mean = pairs.iter().map(|p| p.reward).sum::<f64>() / n.max(1) as f64;
    let tss: f64 = pairs.iter().map(|p| (p.reward - mean).powi(2)).sum();
    let se = |j: usize| -> Option<f64> {
        let s2 = sigma2?;
        identified
            .contains(&j)
            .then(|| (s2 * pinv[(j, j)]).max(0.0).sqrt())
    };
    Fit {
        weights: std::array::from_fn(|j| identified.contains(&j).then(|| beta[j])),
        se: std::array::from_fn(se),
        residual_sd: sigma2.map(f64::sqrt),
        r2: (tss > 1e-12).then(|| 1.0 - rss / tss),
        rank,
        identified: identified.iter().map(|&j| WEIGHTS[j]).collect(),
        confounded,
    }
}

/// A reading of a fit in plain words, with the size of the departure it names (its share of
/// the phase's reward error) and the pair that shows it best.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reading {
    /// What the participant does, in plain words (English).
    pub text: String,
    /// Its name, by which a screen finds its words in the participant's language.
    pub key: &'static str,
    /// The numbers its words hold, by the names its words use.
    pub values: Vec<(&'static str, String)>,
    /// How much of the reward error it explains, summed over the phase's pairs.
    pub weight: f64,
    /// The pair (index in the phase) that shows it best.
    pub example: usize,
}

/// Every departure from the ideal the fit shows, largest first.
pub fn readings(skill: &Skill, pairs: &[Rated], fit: &Fit) -> Vec<Reading> {
    let rows: Vec<[f64; 4]> = pairs
        .iter()
        .map(|p| row(skill, p.state, p.action))
        .collect();
    let mut out = Vec::new();
    let mut push =
        |j: usize, key: &'static str, values: Vec<(&'static str, String)>, text: String| {
            let Some(w) = fit.weights[j] else { return };
            // Only a departure the data support: more than two standard errors from the ideal.
            if fit.se[j].is_some_and(|se| (w - IDEAL[j]).abs() <= 2.0 * se) {
                return;
            }
            let effects: Vec<f64> = rows.iter().map(|r| ((w - IDEAL[j]) * r[j]).abs()).collect();
            let (example, _) = effects
                .iter()
                .enumerate()
                .fold((0, f64::MIN), |m, (i, &e)| if e > m.1 { (i, e) } else { m });
            out.push(Reading {
                text,
                key,
                values,
                weight: effects.iter().sum(),
                example,
            });
        };
    if let Some(w) = fit.weights[2].filter(|w| w.abs() > 0.2) {
        let (key, text) = if w > 0.0 {
            (
                "toward_rewarded",
                "rewards moving toward the target, which the robot's reward does not care about: only where the hand is and how big the move is count",
            )
        } else {
            (
                "toward_punished",
                "punishes moving toward the target, which the robot's reward does not care about",
            )
        };
        push(2, key, vec![], text.into());
    }
    if let (Some(ws), Some(wa)) = (fit.weights[0], fit.weights[1]) {
        if wa < 0.6 * ws.max(1e-9) || wa < 0.6 {
            push(
                1,
                "big_moves_too_little",
                vec![],
                "penalises big moves too little: a big move should cost as much as being far away"
                    .into(),
            );
        } else if wa > 1.6 * ws.max(1e-9) && wa > 1.6 {
            push(
                1,
                "big_moves_too_much",
                vec![],
                "penalises big moves too much".into(),
            );
        }
        if ws < 0.6 {
            push(
                0,
                "far_too_little",
                vec![],
                "penalises being far from the target too little".into(),
            );
        } else if ws > 1.6 {
            push(
                0,
                "far_too_much",
                vec![],
                "penalises being far from the target too much: rewards are on too large a scale"
                    .into(),
            );
        }
    }
    if let Some(b) = fit.weights[3].filter(|b| b.abs() > 3.0) {
        let (key, dir) = if b > 0.0 {
            ("shifted_up", "upward")
        } else {
            ("shifted_down", "downward")
        };
        let amount = format!("{:.0}", b.abs());
        let text = format!("rewards are shifted {dir} by about {amount}");
        push(3, key, vec![("amount", amount)], text);
    }
    if let Some(sd) = fit.residual_sd.filter(|&sd| sd > 4.0) {
        let spread = format!("{sd:.0}");
        out.push(Reading {
            text: format!("inconsistent: similar pairs got very different rewards (typically {spread} apart from the pattern)"),
            key: "inconsistent",
            values: vec![("spread", spread)],
            weight: sd * pairs.len() as f64 * 0.8,
            example: 0,
        });
    }
    out.sort_by(|a, b| b.weight.total_cmp(&a.weight));
    out
}

/// The one-line reading of a fit: the largest departure, or praise.
pub fn summary(skill: &Skill, pairs: &[Rated], fit: &Fit) -> String {
    summary_reading(skill, pairs, fit).text
}

/// [`summary`] as a reading, with its name and numbers (its example the phase's first pair
/// where no departure points to one).
pub fn summary_reading(skill: &Skill, pairs: &[Rated], fit: &Fit) -> Reading {
    let plain = |key: &'static str, text: &str| Reading {
        text: text.to_string(),
        key,
        values: vec![],
        weight: 0.0,
        example: 0,
    };
    // NaN compares false with every threshold: without this, it would read as praise.
    let numbers = fit.weights.iter().flatten().chain(fit.residual_sd.iter());
    if numbers.into_iter().any(|v| !v.is_finite()) {
        return plain(
            "unfitted",
            "this phase could not be fitted: its rewards give numbers out of range",
        );
    }
    match readings(skill, pairs, fit).into_iter().next() {
        Some(r) => r,
        None if fit.identified.is_empty() => plain(
            "undetermined",
            "this phase cannot tell the weights apart: its pairs differ too little",
        ),
        None if fit.identified.len() < 4 => {
            let which = fit.identified.join(", ");
            Reading {
                text: format!(
                    "no clear departure from the ideal among what this phase can tell ({which})"
                ),
                key: "no_clear_departure",
                values: vec![("which", which)],
                weight: 0.0,
                example: 0,
            }
        }
        None => plain("close", "rewards close to the ideal"),
    }
}

#[cfg(test)]
mod tests;
