//! The built-in populations besides the hand-tuned default: the one fitted to the paper.

use super::Population;

/// The population `rewardlab calibrate` fitted to the paper's table (`teacher/paper.json`,
/// docs/simulation.md, "Calibrating the teachers").
const PAPER_POPULATION: &str = include_str!("paper.json");

impl Population {
    /// The population fitted to the paper's table, the default of `simulate` and `power`.
    pub fn paper() -> Population {
        let p: Population =
            serde_json::from_str(PAPER_POPULATION).expect("the built-in population parses");
        p.validate().expect("the built-in population is valid");
        p
    }
}
