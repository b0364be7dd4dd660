//! The ideal policy: the discounted LQR gain of a skill (`x' = x + u`, discount γ, so
//! `A = B = √γ I` in the undiscounted Riccati equation).

use nalgebra::Matrix2;

use super::Skill;

/// The optimal gain `K*` (`u = K* (x − c)`) of the skill.
///
/// With `A = B = √γ I` and `R = β I`, every eigen-direction of `Q` is also one of the Riccati
/// solution `P`, so the matrix equation `P = Q + γP − γ²P(βI + γP)⁻¹P` splits into one scalar
/// equation per direction, `γp² + (β(1−γ) − γq) p − qβ = 0`, whose positive root is taken.
/// Solving per direction keeps the tiny weight along a target line exact (an iterative or
/// eigen-based solver would bury it in the rounding of the large one).
pub fn ideal_gain(skill: &Skill) -> Matrix2<f64> {
    let (beta, gamma) = (skill.beta(), skill.gamma());
    skill
        .principal_axes()
        .iter()
        .map(|a| {
            let p = riccati_root(a.weight, beta, gamma);
            let k = -gamma * p / (beta + gamma * p);
            a.axis * a.axis.transpose() * k
        })
        .sum()
}

/// The value matrix `P` (`V(x) = −rᵀPr`) of the skill's ideal policy.
#[cfg(test)]
pub fn value_matrix(skill: &Skill) -> Matrix2<f64> {
    let (beta, gamma) = (skill.beta(), skill.gamma());
    skill
        .principal_axes()
        .iter()
        .map(|a| a.axis * a.axis.transpose() * riccati_root(a.weight, beta, gamma))
        .sum()
}

/// The non-negative root of `γp² + (β(1−γ) − γq) p − qβ = 0`, in a form that does not cancel
/// when `q` is tiny.
fn riccati_root(q: f64, beta: f64, gamma: f64) -> f64 {
    let b = beta * (1.0 - gamma) - gamma * q;
    let disc = (b * b + 4.0 * gamma * q * beta).sqrt();
    if b > 0.0 {
        // p = 2qβ / (b + √disc): the same root, without subtracting nearly equal numbers.
        2.0 * q * beta / (b + disc)
    } else {
        (disc - b) / (2.0 * gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SkillParams;

    /// Iterates the general Riccati recursion to a fixed point: an independent route to `P`.
    fn iterate_riccati(skill: &Skill) -> Matrix2<f64> {
        let (q, r, g) = (skill.q(), Matrix2::identity() * skill.beta(), skill.gamma());
        let mut p = q;
        for _ in 0..20_000 {
            let inv = (r + p * g).try_inverse().unwrap();
            p = q + p * g - p * g * inv * p * g;
        }
        p
    }

    #[test]
    fn s1_gain_at_gamma_0_9_is_the_spec_figure() {
        let k = ideal_gain(&SkillParams::S1.validate().unwrap());
        assert!((k[(0, 0)] + 0.588403).abs() < 1e-6);
        assert!((k[(1, 1)] + 0.588403).abs() < 1e-6);
        assert_eq!(k[(0, 1)], 0.0);
    }

    #[test]
    fn closed_form_is_the_fixed_point_of_the_riccati_recursion() {
        for gamma in [0.5, 0.8, 0.9, 0.95] {
            for params in [
                SkillParams::Point {
                    target: [10.0, -5.0],
                    beta: 0.01,
                    gamma,
                },
                SkillParams::Line {
                    alpha: 0.7,
                    d: 3.0,
                    beta: 0.02,
                    epsilon: 0.3,
                    gamma,
                },
            ] {
                let skill = params.validate().unwrap();
                let p = value_matrix(&skill);
                let p_iter = iterate_riccati(&skill);
                assert!((p - p_iter).norm() < 1e-12 * p.norm(), "{params:?}");
            }
        }
    }

    #[test]
    fn s2_gain_moves_only_across_the_line() {
        let k = ideal_gain(&SkillParams::S2.validate().unwrap());
        // Across (r1): the S1 gain. Along (r2): weight εβ → p ≈ εβ/(1−γ), k ≈ −γp/β = −9e−15.
        assert!((k[(0, 0)] + 0.588403).abs() < 1e-6);
        assert!((k[(1, 1)] + 9e-15).abs() < 1e-20);
    }
}
