//! What a teacher population is fitted to: published results as data (the paper's are built
//! in), in the format `rewardlab calibrate --targets FILE` reads (docs/simulation.md, "Calibrating the
//! teachers").

use serde::{Deserialize, Serialize};

use crate::analysis::table::Test;
use crate::simulate::FieldError;

/// The paper's results (`paper.json`).
pub const PAPER: &str = include_str!("paper.json");

/// Largest number of targets of either kind a file may hold.
pub const MAX_TARGETS: usize = 100;

/// A set of published results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Targets {
    /// What they are called in reports.
    pub name: String,
    /// Where they come from.
    #[serde(default)]
    pub description: String,
    /// Participants per group of the study that reported them.
    pub per_group: usize,
    /// Its significance level.
    pub alpha: f64,
    /// Pre/post changes and whether their tests were significant.
    pub changes: Vec<ChangeTarget>,
    /// Fig. 7's crossovers: the horizon from which the reward-taught policies' ARMSE is below the
    /// action-taught ones'.
    #[serde(default)]
    pub crossovers: Vec<CrossoverTarget>,
}

/// One line of a results table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChangeTarget {
    /// `target` or `control`.
    pub group: String,
    /// The comparison's name (`h1`, `h2`).
    pub comparison: String,
    /// `ade`, `armse`, `atr` or `regret`.
    pub metric: String,
    /// The test, by scipy's name.
    pub test: TestName,
    /// `(after − before) / |before| · 100` of the medians, where reported.
    #[serde(default)]
    pub change_pct: Option<f64>,
    /// Whether the test was significant at `alpha`.
    pub significant: bool,
    /// The reported p, for the report only.
    #[serde(default)]
    pub p: Option<f64>,
}

/// A pre/post test, as written in target files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TestName {
    /// Wilcoxon signed-rank per participant.
    #[serde(rename = "wilcoxon")]
    Wilcoxon,
    /// Wilcoxon signed-rank pooled over the pairs (ADE).
    #[serde(rename = "wilcoxon_pooled_demos")]
    WilcoxonPooledDemos,
}

impl TestName {
    /// The analysis table's test.
    pub fn test(self) -> Test {
        match self {
            TestName::Wilcoxon => Test::Wilcoxon,
            TestName::WilcoxonPooledDemos => Test::WilcoxonPooledDemos,
        }
    }
}

/// A horizon where Fig. 7's curves cross.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossoverTarget {
    /// The skill.
    pub skill: String,
    /// The first horizon (1-based) at which the reward-taught curve is the lower one.
    pub t: usize,
}

impl ChangeTarget {
    /// How the target is named in reports: `target · h1 · armse (wilcoxon)`.
    pub fn label(&self) -> String {
        format!(
            "{} · {} · {} ({})",
            self.group,
            self.comparison,
            self.metric,
            self.test.test().name()
        )
    }
}

impl Targets {
    /// The paper's.
    pub fn paper() -> Targets {
        Targets::parse(PAPER).expect("the built-in targets are valid")
    }

    /// The paper's table without Fig. 7's crossovers (`--targets paper-table`): what the
    /// built-in `paper` teachers were fitted to (docs/simulation.md).
    pub fn paper_table() -> Targets {
        Targets {
            name: "paper-table".into(),
            crossovers: Vec::new(),
            ..Targets::paper()
        }
    }

    /// Parses and checks a targets file's text; the error names the field.
    pub fn parse(text: &str) -> Result<Targets, FieldError> {
        let mut json = serde_json::Deserializer::from_str(text);
        let t: Targets = serde_path_to_error::deserialize(&mut json)
            .map_err(|e| FieldError::new(e.path().to_string(), e.inner().to_string()))?;
        json.end().map_err(|e| FieldError::new("", e.to_string()))?;
        t.validate()?;
        Ok(t)
    }

    fn validate(&self) -> Result<(), FieldError> {
        // The study a calibration simulates is the built-in one: its comparisons and skills.
        let comparisons =
            crate::analysis::cohort::comparisons(&crate::study::Protocol::default_protocol().file);
        if !(1..=1000).contains(&self.per_group) {
            return Err(FieldError::new("per_group", "must be 1 to 1000"));
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return Err(FieldError::new("alpha", "must be between 0 and 1"));
        }
        if self.changes.is_empty() && self.crossovers.is_empty() {
            return Err(FieldError::new(
                "changes",
                "there is nothing to fit: `changes` and `crossovers` are empty",
            ));
        }
        if self.changes.len() > MAX_TARGETS || self.crossovers.len() > MAX_TARGETS {
            return Err(FieldError::new(
                "changes",
                format!("at most {MAX_TARGETS} changes and {MAX_TARGETS} crossovers"),
            ));
        }
        for (i, c) in self.changes.iter().enumerate() {
            let at = |what: &str| format!("changes[{i}].{what}");
            if !["target", "control"].contains(&c.group.as_str()) {
                return Err(FieldError::new(at("group"), "`target` or `control`"));
            }
            if !["ade", "armse", "atr", "regret"].contains(&c.metric.as_str()) {
                return Err(FieldError::new(
                    at("metric"),
                    "`ade`, `armse`, `atr` or `regret`",
                ));
            }
            if c.change_pct
                .is_some_and(|v| !(v.is_finite() && v.abs() <= 1e6))
            {
                return Err(FieldError::new(at("change_pct"), "a number within ±10⁶"));
            }
            if c.p.is_some_and(|p| !(0.0..=1.0).contains(&p)) {
                return Err(FieldError::new(at("p"), "a probability, from 0 to 1"));
            }
            if !comparisons.iter().any(|k| k.name == c.comparison) {
                return Err(FieldError::new(
                    at("comparison"),
                    format!(
                        "{} is not a comparison of the study (its comparisons: {})",
                        crate::text::quoted(&c.comparison),
                        comparisons
                            .iter()
                            .map(|k| k.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        for (i, c) in self.crossovers.iter().enumerate() {
            if !comparisons.iter().any(|k| k.skill == c.skill) {
                return Err(FieldError::new(
                    format!("crossovers[{i}].skill"),
                    format!(
                        "{} is not a tested skill of the study (its skills: {})",
                        crate::text::quoted(&c.skill),
                        comparisons
                            .iter()
                            .map(|k| k.skill.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            if !(1..=crate::analysis::horizon::MAX_HORIZON).contains(&c.t) {
                return Err(FieldError::new(
                    format!("crossovers[{i}].t"),
                    format!(
                        "a horizon from 1 to {}",
                        crate::analysis::horizon::MAX_HORIZON
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_targets_are_its_table() {
        let t = Targets::paper();
        assert_eq!((t.per_group, t.alpha), (10, 0.05));
        assert_eq!(t.changes.len(), 12);
        let armse = &t.changes[2];
        assert_eq!(armse.label(), "target · h1 · armse (wilcoxon)");
        assert_eq!((armse.change_pct, armse.significant), (Some(-89.0), true));
        assert_eq!(
            t.crossovers[0],
            CrossoverTarget {
                skill: "S1".into(),
                t: 280
            }
        );
    }

    #[test]
    fn a_bad_file_is_refused_naming_the_field() {
        let mut v: serde_json::Value = serde_json::from_str(PAPER).unwrap();
        v["changes"][3]["metric"] = "speed".into();
        let e = Targets::parse(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("changes[3].metric"), "{e}");
        v["changes"][3]["metric"] = "ade".into();
        v["changes"][0]["test"] = "ttest".into();
        let e = Targets::parse(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("changes[0].test"), "{e}");
        v["changes"][0]["test"] = "wilcoxon".into();
        v["crossovers"][1]["t"] = 9999.into();
        assert!(
            Targets::parse(&v.to_string())
                .unwrap_err()
                .to_string()
                .contains("crossovers[1].t")
        );
        v["crossovers"][1]["t"] = 69.into();
        v["crossovers"][1]["skill"] = "S9".into();
        let e = Targets::parse(&v.to_string()).unwrap_err().to_string();
        assert!(
            e.contains("crossovers[1].skill") && e.contains("S1, S2"),
            "{e}"
        );
        v["crossovers"][1]["skill"] = "S2".into();
        v["changes"][2]["p"] = (-5).into();
        let e = Targets::parse(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("changes[2].p"), "{e}");
        v["changes"][2]["p"] = 0.01.into();
        v["changes"][2]["comparison"] = "h7".into();
        let e = Targets::parse(&v.to_string()).unwrap_err().to_string();
        assert!(
            e.contains("changes[2].comparison") && e.contains("h1, h2"),
            "{e}"
        );
        v["changes"][2]["comparison"] = "h1".into();
        assert!(Targets::parse(&v.to_string()).is_ok());
    }
}
