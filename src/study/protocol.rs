//! Protocols as data: the phases of a study, their skill, how their pairs are made (drawn at
//! random, built by a curriculum rule, given, or repeated), who is guided, and the built-in
//! default. Loading validates everything once, naming the field that is wrong.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::teach::{
    ACTION_LIMIT, Action, Skill, SkillParams, State, WORKSPACE_HALF, rollout::random_starts,
};

/// The default protocol's file, compiled in.
pub const DEFAULT_PROTOCOL: &str = include_str!("protocols/rewards.json");
/// Built-in protocols by name.
pub const BUILT_IN: [(&str, &str); 3] = [
    ("rewards", DEFAULT_PROTOCOL),
    ("actions", ACTIONS_PROTOCOL),
    ("rewards-targeted", TARGETED_PROTOCOL),
];
/// The reward protocol with targeted feedback for the guided group after each training phase.
pub const TARGETED_PROTOCOL: &str = include_str!("protocols/rewards-targeted.json");
/// The supervised-LfD protocol: the participant demonstrates actions.
pub const ACTIONS_PROTOCOL: &str = include_str!("protocols/actions.json");

/// Default ridge regularisation of the action learner, mm².
pub const DEFAULT_RIDGE_LAMBDA: f64 = 1e-3;

/// How a phase is taught.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeachMode {
    /// The participant rewards the action shown (the paper's mode; LSPI learns).
    #[default]
    Rewards,
    /// The participant demonstrates the action for the state shown (ridge regression learns).
    Actions,
}

/// The two groups of the between-subjects design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// Guided: sees the ideal reward in training phases.
    Target,
    /// Not guided: same pairs, no ideal reward.
    Control,
}

impl Group {
    /// Both groups, in the order block randomisation lists them.
    pub const ALL: [Group; 2] = [Group::Target, Group::Control];

    /// The group's name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Group::Target => "target",
            Group::Control => "control",
        }
    }
}

/// Whether a phase measures the participant or trains them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    /// A test phase (no guidance in the default protocol).
    Test,
    /// A training phase.
    Training,
}

/// Which rated pairs the learner learns from at the end of a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearnFrom {
    /// The phase's own pairs.
    Phase,
    /// Every training pair rated so far, this phase's included.
    Training,
}

/// How a phase's pairs are made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum PairSource {
    /// Uniform draws: `r_i ~ U[−state, state]`, `δr_i ~ U[−action, action]`.
    Random {
        /// Seed of the draws (ChaCha8).
        seed: u64,
        /// Half-width of the state box.
        state: f64,
        /// Half-width of the action box.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// States at one distance from the target at evenly spaced angles, each with a move of the
    /// same size aimed at the target (P3).
    Equidistant {
        /// Distance from the target, mm.
        radius: f64,
        /// Size of the move, mm.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// One state, moves of one size in evenly spaced directions (P4).
    Directions {
        /// The state.
        state: [f64; 2],
        /// Size of the move, mm.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// States receding from the target to `extreme`, each with the same move: the one that
    /// covers `1/count` of the way from `extreme` to the target (P5).
    Receding {
        /// The farthest state.
        extreme: [f64; 2],
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// One state, moves toward the target growing in `count` equal steps until the last one
    /// reaches it (P6; its first move equals the last P5 move from the same state).
    Growing {
        /// The state.
        state: [f64; 2],
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// The pairs written out.
    Fixed {
        /// The pairs.
        pairs: Vec<PairSpec>,
    },
    /// The same pairs as an earlier phase.
    Repeat {
        /// The earlier phase's id.
        phase: String,
    },
}

fn eight() -> usize {
    8
}

/// A pair written in a protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// The state, mm.
    pub state: [f64; 2],
    /// The action, mm.
    pub action: [f64; 2],
}

/// One phase as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Short id such as `P3`.
    pub id: String,
    /// Title shown to the participant.
    pub title: String,
    /// Test or training.
    pub kind: PhaseKind,
    /// The name of its skill in the protocol's `skills`.
    pub skill: String,
    /// How its pairs are made.
    pub pairs: PairSource,
    /// The groups that see the ideal reward.
    #[serde(default)]
    pub guidance: Vec<Group>,
    /// Plain-words instructions shown before the phase.
    pub instructions: String,
    /// Where the robot starts when it executes what it learnt.
    pub robot_start: [f64; 2],
    /// What the learner learns from (default: a test its own pairs, training all training pairs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn_from: Option<LearnFrom>,
    /// Rewards (default) or action demonstrations.
    #[serde(default, skip_serializing_if = "is_rewards")]
    pub teach: TeachMode,
    /// The groups shown, after this phase, the one reading of their rewards that matters most
    /// (targeted feedback; reward phases only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub targeted_feedback: Vec<Group>,
}

fn is_rewards(m: &TeachMode) -> bool {
    *m == TeachMode::Rewards
}

fn default_lambda() -> f64 {
    DEFAULT_RIDGE_LAMBDA
}

/// The reward slider's scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SliderSpec {
    /// Lowest reward.
    pub min: f64,
    /// Highest reward.
    pub max: f64,
    /// Step of the arrow keys.
    pub fine: f64,
    /// Step of PageUp/PageDown and Shift+arrows.
    pub coarse: f64,
}

impl Default for SliderSpec {
    fn default() -> Self {
        SliderSpec {
            min: -100.0,
            max: 0.0,
            fine: 1.0,
            coarse: 10.0,
        }
    }
}

/// How the learnt policies are measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSpec {
    /// Number of start states, drawn uniformly in the workspace.
    pub starts: usize,
    /// Their seed (ChaCha8).
    pub seed: u64,
}

/// How participants are assigned to groups when no group is given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssignmentSpec {
    /// Size of each randomised block (even: half target, half control).
    pub block_size: usize,
    /// Seed of the block permutations.
    pub seed: u64,
}

/// A protocol file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProtocolFile {
    /// Its name, recorded in every session.
    pub name: String,
    /// What it is for.
    #[serde(default)]
    pub description: String,
    /// Its skills by name.
    pub skills: BTreeMap<String, SkillParams>,
    /// The reward slider.
    #[serde(default)]
    pub slider: SliderSpec,
    /// How learnt policies are measured.
    pub evaluation: EvaluationSpec,
    /// Group assignment.
    pub assignment: AssignmentSpec,
    /// The phases, in order.
    pub phases: Vec<PhaseSpec>,
    /// Ridge regularisation λ of the action learner, mm² (action phases only).
    #[serde(default = "default_lambda")]
    pub ridge_lambda: f64,
}

/// A phase ready to run: its pairs built.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// As written.
    pub spec: PhaseSpec,
    /// Its skill.
    pub skill: Skill,
    /// Its pairs, in the order shown.
    pub pairs: Vec<(State, Action)>,
    /// What the learner learns from.
    pub learn_from: LearnFrom,
}

impl Phase {
    /// Whether a participant of `group` sees the ideal reward.
    pub fn guided(&self, group: Group) -> bool {
        self.spec.guidance.contains(&group)
    }
}

/// A validated protocol.
#[derive(Debug, Clone, PartialEq)]
pub struct Protocol {
    /// The file it was built from (recorded whole in every session).
    pub file: ProtocolFile,
    /// Its phases, built.
    pub phases: Vec<Phase>,
    /// The start states every learnt policy is measured from.
    pub starts: Vec<State>,
}

/// What is wrong with a protocol, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", if field.is_empty() { String::new() } else { format!("field `{field}`: ") })]
pub struct ProtocolError {
    /// The path of the bad field.
    pub field: String,
    /// What is wrong and what to do.
    pub message: String,
}

fn bad(field: impl Into<String>, message: impl Into<String>) -> ProtocolError {
    ProtocolError {
        field: field.into(),
        message: message.into(),
    }
}

impl Protocol {
    /// The default protocol.
    pub fn default_protocol() -> Protocol {
        Protocol::parse(DEFAULT_PROTOCOL).expect("the built-in protocol is valid")
    }

    /// Parses and validates a protocol file's text.
    pub fn parse(text: &str) -> Result<Protocol, ProtocolError> {
        let mut json = serde_json::Deserializer::from_str(text);
        let file: ProtocolFile = serde_path_to_error::deserialize(&mut json).map_err(|e| {
            let field = e.path().to_string();
            bad(
                if field == "." { String::new() } else { field },
                e.into_inner().to_string(),
            )
        })?;
        json.end().map_err(|e| bad("", e.to_string()))?;
        Protocol::build(file)
    }

    /// Validates a protocol and builds its pairs.
    pub fn build(file: ProtocolFile) -> Result<Protocol, ProtocolError> {
        let mut skills = BTreeMap::new();
        for (name, params) in &file.skills {
            let skill = params
                .validate()
                .map_err(|e| bad(format!("skills.{name}"), e.to_string()))?;
            skills.insert(name.clone(), skill);
        }
        check_slider(&file.slider)?;
        if file.evaluation.starts == 0 {
            return Err(bad("evaluation.starts", "must be at least 1"));
        }
        if !(file.ridge_lambda >= 0.0 && file.ridge_lambda.is_finite()) {
            return Err(bad("ridge_lambda", "must be a finite number ≥ 0"));
        }
        let a = file.assignment;
        if a.block_size == 0 || !a.block_size.is_multiple_of(Group::ALL.len()) {
            return Err(bad(
                "assignment.block_size",
                "must be a positive even number",
            ));
        }
        if file.phases.is_empty() {
            return Err(bad("phases", "a protocol needs at least one phase"));
        }
        let mut phases: Vec<Phase> = Vec::with_capacity(file.phases.len());
        for (i, spec) in file.phases.iter().enumerate() {
            let at = |f: &str| format!("phases[{i}].{f}");
            if phases.iter().any(|p| p.spec.id == spec.id) {
                return Err(bad(
                    at("id"),
                    format!("`{}` is used by an earlier phase", spec.id),
                ));
            }
            let skill = *skills.get(&spec.skill).ok_or_else(|| {
                let known: Vec<&str> = skills.keys().map(String::as_str).collect();
                let msg = format!(
                    "unknown skill `{}` (defined: {})",
                    spec.skill,
                    known.join(", ")
                );
                bad(at("skill"), msg)
            })?;
            let pairs =
                build_pairs(&spec.pairs, &skill, &phases).map_err(|m| bad(at("pairs"), m))?;
            for (n, (x, u)) in pairs.iter().enumerate() {
                check_pair(*x, *u).map_err(|m| bad(at("pairs"), format!("pair {}: {m}", n + 1)))?;
            }
            let start = State::from(spec.robot_start);
            if !crate::teach::in_workspace(start) || spec.robot_start.iter().any(|v| !v.is_finite())
            {
                return Err(bad(
                    at("robot_start"),
                    "must lie inside the workspace (±70 mm)",
                ));
            }
            let learn_from = spec.learn_from.unwrap_or(match spec.kind {
                PhaseKind::Test => LearnFrom::Phase,
                PhaseKind::Training => LearnFrom::Training,
            });
            if learn_from == LearnFrom::Training && spec.kind == PhaseKind::Test {
                return Err(bad(
                    at("learn_from"),
                    "a test phase learns from its own pairs",
                ));
            }
            phases.push(Phase {
                spec: spec.clone(),
                skill,
                pairs,
                learn_from,
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(file.evaluation.seed);
        let starts = random_starts(&mut rng, file.evaluation.starts);
        Ok(Protocol {
            file,
            phases,
            starts,
        })
    }

    /// Loads a built-in protocol by name, or else a protocol file.
    pub fn load(name_or_path: &str) -> Result<Protocol, String> {
        if let Some((_, text)) = BUILT_IN.iter().find(|(n, _)| *n == name_or_path) {
            return Protocol::parse(text).map_err(|e| format!("built-in protocol: {e}"));
        }
        let text = std::fs::read_to_string(name_or_path).map_err(|e| {
            let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
            format!(
                "cannot read protocol file {name_or_path}: {e} (built-in protocols: {})",
                names.join(", ")
            )
        })?;
        Protocol::parse(&text).map_err(|e| format!("protocol file {name_or_path}: {e}"))
    }
}

fn check_slider(s: &SliderSpec) -> Result<(), ProtocolError> {
    let all = [s.min, s.max, s.fine, s.coarse];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(bad("slider", "every value must be a finite number"));
    }
    if s.min >= s.max {
        return Err(bad("slider", "`min` must be below `max`"));
    }
    if s.fine <= 0.0 || s.coarse <= 0.0 {
        return Err(bad("slider", "`fine` and `coarse` must be positive"));
    }
    Ok(())
}

/// A pair must be drawable: state and arrowhead in the workspace, action admissible.
fn check_pair(x: State, u: Action) -> Result<(), String> {
    let finite = x.iter().chain(u.iter()).all(|v| v.is_finite());
    if !finite {
        return Err("coordinates must be finite".into());
    }
    let eps = 1e-9; // curriculum rules land exactly on the limits, up to rounding
    if x.iter()
        .chain((x + u).iter())
        .any(|v| v.abs() > WORKSPACE_HALF + eps)
    {
        return Err(format!(
            "state ({:.2}, {:.2}) or its arrowhead ({:.2}, {:.2}) leaves the workspace (±70 mm)",
            x.x,
            x.y,
            x.x + u.x,
            x.y + u.y
        ));
    }
    if u.iter().any(|v| v.abs() > ACTION_LIMIT + eps) {
        return Err(format!(
            "action ({:.2}, {:.2}) is outside the admissible box (±50 mm)",
            u.x, u.y
        ));
    }
    Ok(())
}

fn build_pairs(
    source: &PairSource,
    skill: &Skill,
    earlier: &[Phase],
) -> Result<Vec<(State, Action)>, String> {
    let toward = |x: State, size: f64| -> Action {
        let d = skill.nearest_target(x) - x;
        if d.norm() == 0.0 {
            d
        } else {
            d / d.norm() * size
        }
    };
    let ring = |count: usize| (0..count).map(move |k| TAU * k as f64 / count as f64);
    let pairs = match source {
        PairSource::Random {
            seed,
            state,
            action,
            count,
        } => {
            if !(*state > 0.0 && *action > 0.0) {
                return Err("`state` and `action` half-widths must be positive".into());
            }
            let mut rng = ChaCha8Rng::seed_from_u64(*seed);
            let mut draw = |h: f64| State::new(rng.random_range(-h..=h), rng.random_range(-h..=h));
            (0..*count).map(|_| (draw(*state), draw(*action))).collect()
        }
        PairSource::Equidistant {
            radius,
            action,
            count,
        } => {
            let c = skill.centre();
            ring(*count)
                .map(|a| {
                    let x = c + State::new(a.cos(), a.sin()) * *radius;
                    (x, toward(x, *action))
                })
                .collect()
        }
        PairSource::Directions {
            state,
            action,
            count,
        } => ring(*count)
            .map(|a| (State::from(*state), Action::new(a.cos(), a.sin()) * *action))
            .collect(),
        PairSource::Receding { extreme, count } => {
            let far = State::from(*extreme);
            let t = skill.nearest_target(far);
            let step = (t - far) / *count as f64;
            (1..=*count)
                .map(|k| (t + (far - t) * (k as f64 / *count as f64), step))
                .collect()
        }
        PairSource::Growing { state, count } => {
            let x = State::from(*state);
            let to_target = skill.nearest_target(x) - x;
            (1..=*count)
                .map(|k| (x, to_target * (k as f64 / *count as f64)))
                .collect()
        }
        PairSource::Fixed { pairs } => pairs
            .iter()
            .map(|p| (State::from(p.state), Action::from(p.action)))
            .collect(),
        PairSource::Repeat { phase } => earlier
            .iter()
            .find(|p| &p.spec.id == phase)
            .map(|p| p.pairs.clone())
            .ok_or_else(|| format!("`repeat` names `{phase}`, which is not an earlier phase"))?,
    };
    if pairs.is_empty() {
        return Err("a phase needs at least one pair".into());
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests;
