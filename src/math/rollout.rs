//! Executing a policy: the action clamped to the admissible box, then the simulated step
//! (position clamped to the workspace), as the metrics and the simulated robot both do it.

use rand::Rng;

use super::{Action, Policy, State, WORKSPACE_HALF, clamp_action, step};

/// The states a policy visits from a start, with the action actually applied at each:
/// `(x_k, ũ_k)` for `k = 0 .. steps`.
#[derive(Debug, Clone)]
pub struct Rollout<'p> {
    policy: &'p Policy,
    x: State,
    remaining: usize,
}

impl<'p> Rollout<'p> {
    /// A rollout of `steps` states from `start`.
    pub fn new(policy: &'p Policy, start: State, steps: usize) -> Self {
        Rollout {
            policy,
            x: start,
            remaining: steps,
        }
    }
}

impl Iterator for Rollout<'_> {
    type Item = (State, Action);

    fn next(&mut self) -> Option<Self::Item> {
        if self.remaining == 0 {
            return None;
        }
        self.remaining -= 1;
        let u = clamp_action(self.policy.act(self.x));
        let here = self.x;
        self.x = step(here, u);
        Some((here, u))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.remaining, Some(self.remaining))
    }
}

impl ExactSizeIterator for Rollout<'_> {}

/// `count` start states drawn uniformly in the workspace.
pub fn random_starts(rng: &mut impl Rng, count: usize) -> Vec<State> {
    (0..count)
        .map(|_| {
            State::new(
                rng.random_range(-WORKSPACE_HALF..=WORKSPACE_HALF),
                rng.random_range(-WORKSPACE_HALF..=WORKSPACE_HALF),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix2, Vector2};

    use super::*;

    #[test]
    fn applied_actions_are_clamped_and_positions_stay_in_the_workspace() {
        // u = 2 r: from (40, -30) it asks (80, -60), gets (50, -50), lands on (70, -70) clamped.
        let p = Policy::linear(Vector2::zeros(), Matrix2::identity() * 2.0);
        let steps: Vec<_> = Rollout::new(&p, State::new(40.0, -30.0), 3).collect();
        assert_eq!(steps.len(), 3);
        assert_eq!(
            steps[0],
            (State::new(40.0, -30.0), Action::new(50.0, -50.0))
        );
        assert_eq!(steps[1].0, State::new(70.0, -70.0));
        assert_eq!(steps[2].0, State::new(70.0, -70.0));
    }
}
