//! The `rewardlab eval` input: one dataset as JSON, parsed with the path of any bad field, then
//! checked against the workspace and the admissible box.

use std::fmt;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};

use crate::math::{
    ACTION_LIMIT, Action, Pair, Skill, SkillParams, State, WORKSPACE_HALF, rollout::random_starts,
};

/// Start states drawn when the input gives none.
pub const DEFAULT_STARTS: usize = 100;
/// Most start states an input may give (a protocol's limit too).
pub const MAX_STARTS: usize = crate::study::protocol::MAX_STARTS;
/// Largest magnitude of a given reward: a thousand times anything a skill of the workspace
/// gives, and far from where the learner's sums would overflow.
pub const MAX_REWARD: f64 = 1e6;

/// A skill as written: a preset name or the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkillInput(pub SkillParams);

impl<'de> Deserialize<'de> for SkillInput {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SkillVisitor;
        impl<'de> Visitor<'de> for SkillVisitor {
            type Value = SkillInput;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"S1\", \"S2\" or a skill object with \"kind\": \"point\" or \"line\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<SkillInput, E> {
                SkillParams::preset(v).map(SkillInput).map_err(E::custom)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<SkillInput, A::Error> {
                SkillParams::deserialize(de::value::MapAccessDeserializer::new(map)).map(SkillInput)
            }
        }
        deserializer.deserialize_any(SkillVisitor)
    }
}

/// One pair as written; a missing reward means "the ideal reward".
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PairInput {
    state: [f64; 2],
    action: [f64; 2],
    #[serde(default)]
    reward: Option<f64>,
}

/// One dataset as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInput {
    skill: SkillInput,
    pairs: Vec<PairInput>,
    #[serde(default)]
    starts: Option<Vec<[f64; 2]>>,
    #[serde(default)]
    seed: Option<u64>,
}

/// A dataset ready for the core.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// The skill to learn.
    pub skill: Skill,
    /// The rated pairs, rewards filled in.
    pub pairs: Vec<Pair>,
    /// Start states of the evaluation rollouts.
    pub starts: Vec<State>,
    /// The seed the starts were drawn from, when they were drawn.
    pub seed: Option<u64>,
}

/// What was wrong with an input, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", field.as_ref().map(|f| format!("field `{f}`: ")).unwrap_or_default())]
pub struct InputError {
    /// The path of the bad field, e.g. `pairs[2].state`, when one is to blame.
    pub field: Option<String>,
    /// What is wrong and what is expected.
    pub message: String,
    /// Where a syntax or type error was found: (line within the dataset's text, 1-based; column).
    pub position: Option<(usize, usize)>,
}

fn at(field: impl Into<String>, message: impl Into<String>) -> InputError {
    InputError {
        field: Some(field.into()),
        message: message.into(),
        position: None,
    }
}

/// serde_json's own message without its " at line L column C" tail, which `position` carries.
fn json_error(field: Option<String>, e: &serde_json::Error) -> InputError {
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(cut) if e.line() > 0 => text[..cut].to_string(),
        _ => text,
    };
    InputError {
        field,
        message,
        position: (e.line() > 0).then(|| (e.line(), e.column())),
    }
}

/// Parses and checks one dataset.
pub fn parse(text: &str) -> Result<Dataset, InputError> {
    if !text.trim_start().starts_with('{') {
        return Err(InputError {
            field: None,
            message: "expected a JSON object such as {\"skill\": \"S1\", \"pairs\": [...]}".into(),
            position: None,
        });
    }
    let mut json = serde_json::Deserializer::from_str(text);
    let raw: RawInput = serde_path_to_error::deserialize(&mut json).map_err(|e| {
        let path = e.path().to_string();
        let field = (path != ".").then_some(path);
        json_error(field, e.inner())
    })?;
    json.end().map_err(|e| json_error(None, &e))?;
    validate(raw)
}

fn validate(raw: RawInput) -> Result<Dataset, InputError> {
    let skill = raw
        .skill
        .0
        .validate()
        .map_err(|e| at("skill", e.to_string()))?;
    if raw.pairs.is_empty() {
        return Err(at("pairs", "at least one pair is needed"));
    }
    let pairs = raw
        .pairs
        .iter()
        .enumerate()
        .map(|(n, p)| {
            let state = point(
                &format!("pairs[{n}].state"),
                p.state,
                WORKSPACE_HALF,
                "state",
            )?;
            let action = point(
                &format!("pairs[{n}].action"),
                p.action,
                ACTION_LIMIT,
                "action",
            )?;
            let reward = match p.reward {
                Some(r) if !r.is_finite() || r.abs() > MAX_REWARD => {
                    return Err(at(
                        format!("pairs[{n}].reward"),
                        format!("must be a number within ±{MAX_REWARD}"),
                    ));
                }
                Some(r) => r,
                None => skill.reward(state, action),
            };
            Ok(Pair {
                state,
                action,
                reward,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (starts, seed) = match raw.starts {
        Some(starts) => {
            if starts.is_empty() || starts.len() > MAX_STARTS {
                return Err(at(
                    "starts",
                    format!("give 1 to {MAX_STARTS} start states, or leave `starts` out"),
                ));
            }
            let starts = starts
                .iter()
                .enumerate()
                .map(|(m, s)| point(&format!("starts[{m}]"), *s, WORKSPACE_HALF, "start state"))
                .collect::<Result<Vec<_>, _>>()?;
            (starts, None)
        }
        None => {
            let seed = raw.seed.unwrap_or(0);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (random_starts(&mut rng, DEFAULT_STARTS), Some(seed))
        }
    };
    Ok(Dataset {
        skill,
        pairs,
        starts,
        seed,
    })
}

/// A finite 2-vector inside `±limit` per coordinate.
fn point(field: &str, v: [f64; 2], limit: f64, what: &str) -> Result<State, InputError> {
    if v.iter().any(|c| !c.is_finite()) {
        return Err(at(field, "coordinates must be finite numbers"));
    }
    if v.iter().any(|c| c.abs() > limit) {
        let place = if what == "action" {
            "outside the admissible box"
        } else {
            "outside the workspace"
        };
        return Err(at(
            field,
            format!(
                "{what} ({}, {}) is {place}: each coordinate must be within ±{limit} mm",
                v[0], v[1]
            ),
        ));
    }
    Ok(Action::from(v))
}
