//! Who sat a record and what was done to it afterwards: each sitting (program, robot, account,
//! host, whether a simulated teacher or a key script sat it, robot switches after a fault) and
//! the experimenter's marks (withdrawn, excluded), which never touch the answers.

use serde::{Deserialize, Serialize};

/// One sitting: the first, or a resumption after a quit, crash or dropped connection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sitting {
    /// When it started, ms since the Unix epoch.
    pub started_ms: u64,
    /// The program that ran it.
    pub program: String,
    /// `sim`, or the arm's port.
    pub robot: String,
    /// What the robot said of itself (firmware, calibration), when it is real.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot_settings: Option<serde_json::Value>,
    /// Whether a simulated teacher sat it (`rewardlab simulate`), not a person.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub simulated: bool,
    /// The account that started it (`USER`), where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub account: Option<String>,
    /// The machine it ran on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub host: Option<String>,
    /// Whether a key script played it (`run --keys`), not a person at the keyboard.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scripted: bool,
    /// Switches of robot during the sitting (after a fault, to the simulation).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub robot_changes: Vec<RobotChange>,
}

/// The experimenter's choice after a robot fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotChange {
    /// When, ms since the Unix epoch.
    pub at_ms: u64,
    /// The robot before.
    pub from: String,
    /// The robot after.
    pub to: String,
    /// Why (the fault).
    pub reason: String,
}

/// What an experimenter did to a record after the fact: the answers stay as they are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mark {
    /// Withdrawn or excluded.
    pub kind: MarkKind,
    /// When, ms since the Unix epoch.
    pub at_ms: u64,
    /// Why, in the experimenter's words.
    pub reason: String,
    /// The account that marked it, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by: Option<String>,
    /// The machine it was marked on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub host: Option<String>,
}

/// What a mark says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MarkKind {
    /// The participant withdrew: never reopened, left out of the analysis.
    Withdrawn,
    /// The experimenter excluded the record from the analysis.
    Excluded,
}
