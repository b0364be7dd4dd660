//! The supervised learner of the action-demonstration mode: ridge regression of the
//! demonstrated actions on the shifted state, `u = K (x − c)`,
//! `K = (Σ u rᵀ)(Σ r rᵀ + λ I)⁺`, with the same pseudo-inverse tolerance and rank report as LSPI.

use nalgebra::Matrix2;

use super::lspi::RANK_TOLERANCE;
use super::{Action, Skill, State};

/// One demonstrated action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demo {
    /// The state shown.
    pub state: State,
    /// The action the teacher demonstrated.
    pub action: Action,
}

/// What ridge regression learnt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RidgeResult {
    /// The learnt gain.
    pub gain: Matrix2<f64>,
    /// Rank of `Σ r rᵀ` (2 when the states determine the gain).
    pub rank: usize,
}

/// Fits `u = K (x − c)` to the demos with regularisation `lambda ≥ 0`.
pub fn fit(skill: &Skill, demos: &[Demo], lambda: f64) -> RidgeResult {
    let c = skill.centre();
    let mut rr = Matrix2::zeros();
    let mut ur = Matrix2::zeros();
    for d in demos {
        let r = d.state - c;
        rr += r * r.transpose();
        ur += d.action * r.transpose();
    }
    let svd = rr.svd(false, false);
    let max = svd.singular_values.max();
    let rank = if max > 0.0 {
        svd.singular_values
            .iter()
            .filter(|&&s| s > RANK_TOLERANCE * max)
            .count()
    } else {
        0
    };
    let regularised = rr + Matrix2::identity() * lambda;
    let inverse = regularised
        .svd(true, true)
        .pseudo_inverse(RANK_TOLERANCE * regularised.norm().max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| Matrix2::zeros());
    RidgeResult {
        gain: ur * inverse,
        rank,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{SkillParams, ideal_gain};

    #[test]
    fn ideal_actions_give_back_the_lqr_gain() {
        for params in [SkillParams::S1, SkillParams::S2] {
            let skill = params.validate().unwrap();
            let k = ideal_gain(&skill);
            let demos: Vec<Demo> = [(30.0, -10.0), (-20.0, 25.0), (5.0, 40.0), (-35.0, -30.0)]
                .iter()
                .map(|&(a, b)| {
                    let state = State::new(a, b);
                    Demo {
                        state,
                        action: k * (state - skill.centre()),
                    }
                })
                .collect();
            let fit = fit(&skill, &demos, 0.0);
            assert_eq!(fit.rank, 2);
            assert!((fit.gain - k).abs().max() < 1e-12, "{params:?}");
        }
    }

    #[test]
    fn one_direction_of_states_is_rank_one_and_finite() {
        let skill = SkillParams::S1.validate().unwrap();
        let demos: Vec<Demo> = (1..=4)
            .map(|k| Demo {
                state: State::new(10.0 * k as f64, 10.0 * k as f64),
                action: State::new(-5.0, -5.0),
            })
            .collect();
        let fit = fit(&skill, &demos, 0.0);
        assert_eq!(fit.rank, 1);
        assert!(fit.gain.iter().all(|v| v.is_finite()));
        assert_eq!(super::fit(&skill, &[], 1e-3).rank, 0);
    }
}
