//! The built-in populations besides the hand-tuned default: the ones fitted to the paper.

use super::Population;

/// The population `rewardlab calibrate` fitted to the paper's table with the habits
/// (`teacher/paper.json`, docs/simulation.md, "Calibrating the teachers").
const PAPER_POPULATION: &str = include_str!("paper.json");

/// The first population fitted to the paper's table, before the habits existed
/// (`teacher/paper-v1.json`): every row matched, the ADE falling much further than the paper's.
const PAPER_V1_POPULATION: &str = include_str!("paper-v1.json");

impl Population {
    /// The population fitted to the paper's table, the default of `simulate` and `power`.
    pub fn paper() -> Population {
        Population::built_in(PAPER_POPULATION)
    }

    /// The first population fitted to the paper's table (`--teachers paper-v1`).
    pub fn paper_v1() -> Population {
        Population::built_in(PAPER_V1_POPULATION)
    }

    fn built_in(text: &str) -> Population {
        let p: Population = serde_json::from_str(text).expect("a built-in population parses");
        p.validate().expect("a built-in population is valid");
        p
    }
}
