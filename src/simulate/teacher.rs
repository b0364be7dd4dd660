//! The simulated teacher: a belief about the reward, `j̃ = −w_s·s(x) − w_a·a(u) + w_p·p(x,u) + b`
//! plus Gaussian noise, with `s` the skill's state cost, `a` its action cost and
//! `p(x, u) = s(x) − s(x + u)` the progress an action makes. The ideal teacher has
//! `w_s = w_a = 1, w_p = b = 0` and no noise. Novices draw their misconceptions from a population;
//! a guided teacher moves its belief after each guided phase in the direction the phase teaches;
//! a control teacher only practises.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use super::Teacher;
use crate::math::{Action, Skill, State};
use crate::study::Session;
use crate::study::protocol::{PairSource, Phase};

/// A belief about the reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Belief {
    /// Weight of the state cost (ideal 1).
    pub w_s: f64,
    /// Weight of the action cost (ideal 1).
    pub w_a: f64,
    /// Reward for progress toward the target (ideal 0).
    pub w_p: f64,
    /// Offset (ideal 0).
    pub b: f64,
    /// Standard deviation of the noise (ideal 0).
    pub noise: f64,
}

impl Belief {
    /// The ideal teacher.
    pub const IDEAL: Belief = Belief {
        w_s: 1.0,
        w_a: 1.0,
        w_p: 0.0,
        b: 0.0,
        noise: 0.0,
    };

    /// The reward this belief gives without noise.
    pub fn reward(&self, skill: &Skill, x: State, u: Action) -> f64 {
        let s = skill.state_cost(x);
        let progress = s - skill.state_cost(x + u);
        -self.w_s * s - self.w_a * skill.action_cost(u) + self.w_p * progress + self.b
    }
}

/// A range to draw from uniformly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

impl Range {
    fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.max > self.min {
            rng.random_range(self.min..=self.max)
        } else {
            self.min
        }
    }
}

/// How fast guidance corrects each part of the belief, per lesson.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lessons {
    /// Equidistant states, equal moves (P3): the noise shrinks by this fraction.
    pub consistency: f64,
    /// One state, many directions (P4): `w_p` shrinks by this fraction.
    pub direction: f64,
    /// Receding states (P5): `w_s` moves this fraction of the way to 1.
    pub state: f64,
    /// Growing moves (P6): `w_a` moves this fraction of the way to 1.
    pub action: f64,
    /// Mixed pairs (P7): every part moves this fraction of the way to its ideal.
    pub everything: f64,
}

/// The teacher population, as data (`--teachers FILE`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Population {
    /// Novices' `w_s`: inconsistent scale.
    pub w_s: Range,
    /// Novices' `w_a`: big moves under-penalised.
    pub w_a: Range,
    /// Novices' `w_p`: direction matters, moves toward the target rewarded.
    pub w_p: Range,
    /// Novices' `b`: positive rewards for good moves.
    pub b: Range,
    /// Novices' noise.
    pub noise: Range,
    /// In a guided phase, how far the reward is pulled toward the ideal bar on screen (0 … 1).
    pub anchoring: f64,
    /// What guidance corrects after each guided phase.
    pub lessons: Lessons,
    /// A control teacher's noise shrinks by this fraction per training phase (practice).
    pub practice: f64,
    /// The slider's resolution (a step of the keys); 0 for none.
    pub resolution: f64,
    /// How much of what was learnt on the trained skill a teacher applies to a skill it never
    /// trained on (0: none, 1: all of it).
    pub transfer: f64,
    /// How the same teachers demonstrate actions (action phases).
    #[serde(default)]
    pub demonstrator: Demonstrators,
}

impl Default for Population {
    /// Set so that a simulated cohort shows effects of the size the paper reports (docs/simulation.md).
    fn default() -> Self {
        Population {
            w_s: Range { min: 0.3, max: 3.0 },
            w_a: Range { min: 0.0, max: 0.6 },
            w_p: Range { min: 0.5, max: 3.0 },
            b: Range {
                min: -10.0,
                max: 25.0,
            },
            noise: Range {
                min: 3.0,
                max: 12.0,
            },
            anchoring: 0.6,
            lessons: Lessons {
                consistency: 0.5,
                direction: 0.7,
                state: 0.65,
                action: 0.7,
                everything: 0.65,
            },
            practice: 0.05,
            resolution: 1.0,
            transfer: 0.93,
            demonstrator: Demonstrators::default(),
        }
    }
}

impl Population {
    /// A novice drawn from the population.
    pub fn novice(&self, rng: &mut impl Rng) -> Belief {
        Belief {
            w_s: self.w_s.draw(rng),
            w_a: self.w_a.draw(rng),
            w_p: self.w_p.draw(rng),
            b: self.b.draw(rng),
            noise: self.noise.draw(rng),
        }
    }
}

mod builtin;
mod demonstrator;
mod limits;

pub use limits::{MAX_OFFSET, MAX_WEIGHT};

pub use demonstrator::{DemoBelief, Demonstrators};

/// One simulated participant.
#[derive(Debug, Clone)]
pub struct SimTeacher {
    /// What it believes now.
    pub belief: Belief,
    /// What it believed at the start.
    pub initial: Belief,
    /// How it demonstrates now.
    pub demo_belief: DemoBelief,
    /// How it demonstrated at the start.
    pub demo_initial: DemoBelief,
    population: Population,
    rng: ChaCha8Rng,
    last_phase: Option<usize>,
    /// The skills of the guided phases met so far.
    trained: Vec<String>,
}

impl SimTeacher {
    /// A novice, drawn with its own seed.
    pub fn novice(population: Population, seed: u64) -> SimTeacher {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let belief = population.novice(&mut rng);
        let mut t = SimTeacher::with_belief(population, belief, seed);
        let d = population.demonstrator;
        t.demo_belief = DemoBelief {
            gain: d.gain.draw(&mut rng),
            angle: d.angle.draw(&mut rng),
            noise: d.noise.draw(&mut rng),
        };
        t.demo_initial = t.demo_belief;
        t
    }

    /// A teacher with a given belief.
    pub fn with_belief(population: Population, belief: Belief, seed: u64) -> SimTeacher {
        let perfect = DemoBelief {
            gain: 1.0,
            angle: 0.0,
            noise: 0.0,
        };
        SimTeacher {
            belief,
            initial: belief,
            demo_belief: perfect,
            demo_initial: perfect,
            population,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed),
            last_phase: None,
            trained: Vec::new(),
        }
    }

    /// The reward for a pair of `phase`, seeing `ideal` on screen when `guided`.
    pub fn reward_for(
        &mut self,
        phase: &Phase,
        x: State,
        u: Action,
        guided_ideal: Option<f64>,
    ) -> f64 {
        let belief = self.belief_for(&phase.spec.skill);
        let noise =
            Normal::new(0.0, belief.noise.max(0.0)).map_or(0.0, |n| n.sample(&mut self.rng));
        let mut r = belief.reward(&phase.skill, x, u) + noise;
        if let Some(ideal) = guided_ideal {
            r += self.population.anchoring * (ideal - r);
        }
        let step = self.population.resolution;
        if step > 0.0 {
            r = (r / step).round() * step;
        }
        r
    }

    /// The belief as applied to `skill`: on a skill never trained, only `transfer` of what was
    /// learnt carries over.
    pub fn belief_for(&self, skill: &str) -> Belief {
        if self.trained.is_empty() || self.trained.iter().any(|s| s == skill) {
            return self.belief;
        }
        let t = self.population.transfer;
        let mix = |now: f64, then: f64| then + t * (now - then);
        let (b, i) = (self.belief, self.initial);
        Belief {
            w_s: mix(b.w_s, i.w_s),
            w_a: mix(b.w_a, i.w_a),
            w_p: mix(b.w_p, i.w_p),
            b: mix(b.b, i.b),
            noise: mix(b.noise, i.noise),
        }
    }

    /// What a phase changes in the belief: a guided phase teaches its lesson; a training phase
    /// without guidance is practice only; a test teaches nothing.
    pub fn after_phase(&mut self, phase: &Phase, guided: bool) {
        use crate::study::protocol::PhaseKind;
        let b = &mut self.belief;
        if !guided {
            if phase.spec.kind == PhaseKind::Training {
                b.noise *= 1.0 - self.population.practice;
                self.demo_belief.noise *= 1.0 - self.population.practice;
            }
            return;
        }
        if !self.trained.contains(&phase.spec.skill) {
            self.trained.push(phase.spec.skill.clone());
        }
        if phase.spec.teach == crate::study::protocol::TeachMode::Actions {
            let r = self.population.demonstrator.lesson;
            let d = &mut self.demo_belief;
            d.gain += r * (1.0 - d.gain);
            d.angle *= 1.0 - r;
            d.noise *= 1.0 - r;
            return;
        }
        let b = &mut self.belief;
        let l = self.population.lessons;
        let toward = |v: f64, ideal: f64, r: f64| v + r * (ideal - v);
        match phase.spec.pairs {
            PairSource::Equidistant { .. } => b.noise *= 1.0 - l.consistency,
            PairSource::Directions { .. } => b.w_p *= 1.0 - l.direction,
            PairSource::Receding { .. } => b.w_s = toward(b.w_s, 1.0, l.state),
            PairSource::Growing { .. } => b.w_a = toward(b.w_a, 1.0, l.action),
            _ => {
                let r = l.everything;
                b.w_s = toward(b.w_s, 1.0, r);
                b.w_a = toward(b.w_a, 1.0, r);
                b.w_p = toward(b.w_p, 0.0, r);
                b.b = toward(b.b, 0.0, r);
                b.noise *= 1.0 - r;
            }
        }
    }
}

impl SimTeacher {
    /// Entering a new phase: first learn from the one just finished.
    fn enter(&mut self, session: &Session, phase: usize) {
        if self.last_phase != Some(phase) {
            if let Some(prev) = self.last_phase {
                let guided = session.record().phases[prev].guided;
                self.after_phase(&session.protocol().phases[prev], guided);
            }
            self.last_phase = Some(phase);
        }
    }
}

impl Teacher for SimTeacher {
    fn demonstrate(&mut self, session: &Session, phase: usize, pair: usize) -> Action {
        self.enter(session, phase);
        let shown = &session.record().phases[phase];
        // Copied only where it is in view while answering; feedback after teaches by lessons.
        let ideal = shown.pairs[pair]
            .ideal_action
            .filter(|_| shown.ideal_while_answering())
            .map(Action::from);
        let ph = &session.protocol().phases[phase];
        self.demo_for(ph, ph.pairs[pair].0, ideal)
    }

    fn reward(&mut self, session: &Session, phase: usize, pair: usize) -> f64 {
        let phases = &session.protocol().phases;
        self.enter(session, phase);
        let shown = &session.record().phases[phase];
        let ideal = shown
            .ideal_while_answering()
            .then_some(shown.pairs[pair].ideal_reward);
        let (x, u) = phases[phase].pairs[pair];
        self.reward_for(&phases[phase], x, u, ideal)
    }
}

#[cfg(test)]
mod tests;
