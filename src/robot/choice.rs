//! Which robot a session drives, as the command line names it: `sim`, or `uarm:PORT`.

use std::fmt;
use std::str::FromStr;

/// A robot named on the command line (`--robot`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum RobotChoice {
    /// The simulated robot (`sim`).
    #[default]
    Sim,
    /// A uArm Swift Pro on this serial port (`uarm:/dev/ttyACM0`).
    Uarm(String),
}

impl FromStr for RobotChoice {
    type Err = String;

    fn from_str(spec: &str) -> Result<RobotChoice, String> {
        if spec == super::sim::NAME {
            return Ok(RobotChoice::Sim);
        }
        match spec.strip_prefix("uarm:").filter(|p| !p.is_empty()) {
            Some(port) => Ok(RobotChoice::Uarm(port.to_string())),
            None => Err(format!(
                "unknown robot {}: use `sim` or `uarm:PORT` (e.g. uarm:/dev/ttyACM0; `rewardlab robot list` shows the ports)",
                crate::text::quoted(spec)
            )),
        }
    }
}

impl fmt::Display for RobotChoice {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            RobotChoice::Sim => f.write_str(super::sim::NAME),
            RobotChoice::Uarm(port) => write!(f, "uarm:{port}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_read_back_as_written() {
        for (spec, want) in [
            ("sim", RobotChoice::Sim),
            (
                "uarm:/dev/ttyACM0",
                RobotChoice::Uarm("/dev/ttyACM0".into()),
            ),
        ] {
            let got: RobotChoice = spec.parse().unwrap();
            assert_eq!(got, want);
            assert_eq!(got.to_string(), spec);
        }
        for bad in ["", "uarm:", "SIM", "uarm", "robot:/dev/x"] {
            let e = bad.parse::<RobotChoice>().unwrap_err();
            assert!(e.contains("uarm:PORT"), "{bad}: {e}");
        }
    }
}
