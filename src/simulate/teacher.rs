//! The simulated teacher: a belief about the reward,
//! `j̃ = scale · (−w_s·s(x) − w_a·a(u) + w_p·p(x,u) + b)` plus Gaussian noise, with `s` the
//! skill's state cost, `a` its action cost, `p(x, u) = s(x) − s(x + u)` the progress an action
//! makes and `scale` the share of the slider's range the rater uses. The ideal teacher has
//! `w_s = w_a = scale = 1, w_p = b = 0` and no noise. Novices draw their misconceptions and habits
//! from a population (`teacher/population.rs`); a guided teacher moves its belief after each
//! guided phase in the direction the phase teaches, at its own share of the population's rates;
//! a control teacher only practises.

use rand::SeedableRng;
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
    /// Share of the slider's range used: the belief's reward comes out multiplied by it (ideal
    /// 1). It changes what the rewards say, not what they teach: the greedy policy of
    /// `scale · j` is that of `j`.
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

impl Belief {
    /// The ideal teacher.
    pub const IDEAL: Belief = Belief {
        w_s: 1.0,
        w_a: 1.0,
        w_p: 0.0,
        b: 0.0,
        noise: 0.0,
        scale: 1.0,
    };

    /// The reward this belief gives without noise.
    pub fn reward(&self, skill: &Skill, x: State, u: Action) -> f64 {
        let s = skill.state_cost(x);
        let progress = s - skill.state_cost(x + u);
        self.scale
            * (-self.w_s * s - self.w_a * skill.action_cost(u) + self.w_p * progress + self.b)
    }
}

mod builtin;
mod demonstrator;
mod limits;
mod population;

pub use population::{Lessons, Population, Range};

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
    /// This teacher's factor on every lesson rate (`Population::learning`).
    pub learning: f64,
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
        // The habits last, so that a population without them draws every teacher as before.
        t.belief.scale = population.scale.draw(&mut rng);
        t.initial = t.belief;
        t.learning = population.learning.draw(&mut rng);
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
            learning: 1.0,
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
            scale: mix(b.scale, i.scale),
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
        // Each teacher learns at its own share of the population's rates.
        let rate = |r: f64| (r * self.learning).clamp(0.0, 1.0);
        let toward = |v: f64, ideal: f64, r: f64| v + r * (ideal - v);
        if phase.spec.teach == crate::study::protocol::TeachMode::Actions {
            let d = self.population.demonstrator;
            let r = rate(d.lesson);
            // What guidance cannot remove stays: a share of the novice's gain and aim.
            let (gain, angle) = (
                1.0 + d.persistent * (self.demo_initial.gain - 1.0),
                d.persistent * self.demo_initial.angle,
            );
            let now = &mut self.demo_belief;
            now.gain = toward(now.gain, gain, r);
            // Written so that with nothing persistent it is the plain shrink, `angle · (1 − r)`.
            now.angle = angle + (now.angle - angle) * (1.0 - r);
            now.noise *= 1.0 - r;
            return;
        }
        let b = &mut self.belief;
        let l = self.population.lessons;
        let l = Lessons {
            consistency: rate(l.consistency),
            direction: rate(l.direction),
            state: rate(l.state),
            action: rate(l.action),
            everything: rate(l.everything),
            scale: rate(l.scale),
        };
        b.scale = toward(b.scale, 1.0, l.scale);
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
