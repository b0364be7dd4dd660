//! Protocols as data: the phases of a study, their skill, how their pairs are made (drawn at
//! random, built by a curriculum rule, given, or repeated), who is guided, and the built-in
//! default. Loading validates everything once, naming the field that is wrong.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::math::{Action, RewardLearner, Skill, SkillParams, State, rollout::random_starts};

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

/// Most evaluation start states a protocol may ask for (the paper uses 100).
pub const MAX_STARTS: usize = 10_000;
/// Most phases in a protocol (the paper has 9).
pub const MAX_PHASES: usize = 100;
/// Most pairs in a phase (the paper shows 8).
pub const MAX_PAIRS: usize = 1_000;
/// Largest block of the balanced assignment (the default is 4).
pub const MAX_BLOCK: usize = 1_000;
/// Largest magnitude of a slider end (the paper's scale is −100 … 0).
pub const MAX_SLIDER: f64 = 1e6;
/// Largest ridge λ, mm².
pub const MAX_RIDGE_LAMBDA: f64 = 1e6;

/// One phase as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Short id such as `P3`.
    pub id: super::PhaseId,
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
    /// When those groups see it: `after` an answer, as feedback (the default), or `before`,
    /// beside the slider while answering (a worked example).
    #[serde(default, skip_serializing_if = "ShowIdeal::is_after")]
    pub show_ideal: ShowIdeal,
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
    /// The reward phases' learner, whose policy the robot executes: `lspi` (the paper's plain
    /// iteration to its cap, and what a file without this field means) or `lspi-early`
    /// (docs/learner.md, "When LSPI does not settle").
    #[serde(default)]
    pub learner: RewardLearner,
    /// The steps around the phases: consent, questionnaires, messages, the debrief.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepSpec>,
    /// The completion code shown at the end, if the study gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub completion: Option<CompletionSpec>,
    /// The program's own words in the protocol's language, by key, replacing the English whole
    /// or in part (`rewardlab protocol strings` lists the keys; the terminal checks them).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub text: BTreeMap<String, String>,
    /// A JSON file beside the protocol holding its `text` table, read when the protocol is
    /// loaded (the table is then kept in `text`, so that a record holds the words shown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub text_file: Option<String>,
    /// Every sitting of this protocol is a pilot's (as `run --pilot`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pilot: bool,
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
    /// The order a participant goes through: the welcome, the phases and the steps.
    pub sequence: Vec<Place>,
}

impl Protocol {
    /// The default protocol.
    pub fn default_protocol() -> Protocol {
        Protocol::parse(DEFAULT_PROTOCOL).expect("the built-in protocol is valid")
    }

    /// Whether a new participant is allocated only once they consent: the protocol's order
    /// begins (after the welcome) with a consent step, so that who declines takes no position.
    pub fn allocates_on_consent(&self) -> bool {
        let first = self.sequence.iter().find(|p| **p != Place::Welcome);
        matches!(first, Some(Place::Step(j)) if self.file.steps[*j].kind == StepKind::Consent)
    }

    /// Parses and validates a protocol file's text.
    pub fn parse(text: &str) -> Result<Protocol, ProtocolError> {
        Protocol::build(parse_file(text)?)
    }
}

/// Reads a protocol file's text as written, before its validation.
fn parse_file(text: &str) -> Result<ProtocolFile, ProtocolError> {
    let mut json = serde_json::Deserializer::from_str(text);
    let file: ProtocolFile = serde_path_to_error::deserialize(&mut json).map_err(|e| {
        let field = e.path().to_string();
        bad(
            if field == "." { String::new() } else { field },
            e.into_inner().to_string(),
        )
    })?;
    json.end().map_err(|e| bad("", e.to_string()))?;
    Ok(file)
}

impl Protocol {
    /// Validates a protocol and builds its pairs.
    pub fn build(file: ProtocolFile) -> Result<Protocol, ProtocolError> {
        check_identifier("name", &file.name)?;
        let mut skills = BTreeMap::new();
        for (name, params) in &file.skills {
            check_identifier("skills", name)?;
            let skill = params
                .validate()
                .map_err(|e| bad(format!("skills.{name}"), e.to_string()))?;
            skills.insert(name.clone(), skill);
        }
        check_settings(&file)?;
        if file.phases.is_empty() {
            return Err(bad("phases", "a protocol needs at least one phase"));
        }
        if file.phases.len() > MAX_PHASES {
            return Err(bad("phases", format!("at most {MAX_PHASES} phases")));
        }
        let mut phases: Vec<Phase> = Vec::with_capacity(file.phases.len());
        for (i, spec) in file.phases.iter().enumerate() {
            let phase = build_phase(i, spec, &skills, &phases)?;
            phases.push(phase);
        }
        let ids: Vec<super::PhaseId> = file.phases.iter().map(|p| p.id.clone()).collect();
        check_steps(&file.steps, &ids)?;
        if let Some(name) = file.text_file.as_ref().filter(|_| file.text.is_empty()) {
            return Err(bad(
                "text_file",
                format!(
                    "{} was not read: a protocol with `text_file` is loaded from its file (`--protocol PATH`), whose folder holds it",
                    crate::text::quoted(name)
                ),
            ));
        }
        if let Some(c) = &file.completion {
            check_completion(c)?;
        }
        let sequence = sequence(&ids, &file.steps);
        let mut rng = ChaCha8Rng::seed_from_u64(file.evaluation.seed);
        let starts = random_starts(&mut rng, file.evaluation.starts);
        Ok(Protocol {
            file,
            phases,
            sequence,
            starts,
        })
    }
}

/// The protocol's settings outside its phases and steps: the slider, the evaluation, the
/// ridge's λ, the allocation's blocks.
fn check_settings(file: &ProtocolFile) -> Result<(), ProtocolError> {
    check_slider(&file.slider)?;
    if !(1..=MAX_STARTS).contains(&file.evaluation.starts) {
        return Err(bad(
            "evaluation.starts",
            format!("must be 1 to {MAX_STARTS}"),
        ));
    }
    if !(0.0..=MAX_RIDGE_LAMBDA).contains(&file.ridge_lambda) {
        return Err(bad(
            "ridge_lambda",
            format!("must be a number from 0 to {MAX_RIDGE_LAMBDA}"),
        ));
    }
    let a = file.assignment;
    if !(1..=MAX_BLOCK).contains(&a.block_size) || !a.block_size.is_multiple_of(Group::ALL.len()) {
        return Err(bad(
            "assignment.block_size",
            format!("must be an even number from 2 to {MAX_BLOCK}"),
        ));
    }
    Ok(())
}

/// Phase `i`, checked against the skills and the phases before it, with its pairs built.
fn build_phase(
    i: usize,
    spec: &PhaseSpec,
    skills: &BTreeMap<String, Skill>,
    phases: &[Phase],
) -> Result<Phase, ProtocolError> {
    let at = |f: &str| format!("phases[{i}].{f}");
    check_identifier(&at("id"), &spec.id)?;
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
        build_pairs(&spec.pairs, &skill, phases).map_err(|e| bad(at("pairs"), e.to_string()))?;
    for (n, (x, u)) in pairs.iter().enumerate() {
        check_pair(*x, *u).map_err(|e| bad(at("pairs"), format!("pair {}: {e}", n + 1)))?;
    }
    let start = State::from(spec.robot_start);
    if !crate::math::in_workspace(start) || spec.robot_start.iter().any(|v| !v.is_finite()) {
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
    Ok(Phase {
        spec: spec.clone(),
        skill,
        pairs,
        learn_from,
    })
}

mod errors;
mod kinds;
mod load;
mod pairs;
mod steps;

pub use errors::ProtocolError;
use errors::{bad, check_identifier, check_slider};
pub use kinds::{Group, LearnFrom, PhaseKind, ShowIdeal, TeachMode};

pub use load::LoadError;

pub use pairs::{PairSource, PairSpec};
use pairs::{build_pairs, check_pair};
pub use steps::{
    At, CODE_ALPHABET, CompletionSpec, ItemKind, ItemSpec, MAX_TEXT_ANSWER, Place, StepKind,
    StepSpec, check_completion, check_steps, sequence,
};

#[cfg(test)]
mod tests;
