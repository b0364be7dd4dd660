//! `rewardlab robot list|check`, and the calibration flags shared with `run`.

use super::Status;
use std::io;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::{Args, Subcommand};
use rewardlab::robot::Calibration;

#[derive(Debug, Subcommand)]
pub(crate) enum RobotCommand {
    /// List serial ports, marking the Swift Pro's (USB 2341:0042).
    List,
    /// Connect, report device, firmware and power, check reach, trace the workspace's border.
    Check {
        /// The arm's serial port, e.g. /dev/ttyACM0.
        #[arg(long)]
        port: String,
        #[command(flatten)]
        calibration: CalibrationArgs,
    },
}

/// Where the workspace sits in the arm's frame.
#[derive(Debug, Args, Default, Clone)]
pub(crate) struct CalibrationArgs {
    /// A JSON calibration file: {"centre": [200, 0], "z": 100, "up": [1, 0], "right": [0, -1], "speed": 200}.
    #[arg(long, value_name = "FILE")]
    pub(crate) uarm_calibration: Option<PathBuf>,
    /// Robot X,Y of the workspace centre, mm (default 200,0).
    #[arg(long, value_name = "X,Y", value_parser = centre)]
    pub(crate) uarm_centre: Option<[f64; 2]>,
    /// Working height Z, mm (default 100).
    #[arg(long, value_name = "MM")]
    pub(crate) uarm_z: Option<f64>,
    /// Feed rate F of the moves (default 200).
    #[arg(long, value_name = "F")]
    pub(crate) uarm_speed: Option<f64>,
}

/// `--uarm-centre X,Y`: two finite numbers, mm.
fn centre(s: &str) -> Result<[f64; 2], String> {
    match super::numbers(s).as_deref() {
        Some(&[x, y]) => Ok([x, y]),
        _ => Err("give two numbers, X,Y in mm (e.g. 200,0)".into()),
    }
}

impl CalibrationArgs {
    pub(crate) fn build(&self) -> anyhow::Result<Calibration> {
        let mut c = match &self.uarm_calibration {
            Some(path) => {
                let text =
                    rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES).with_context(|| {
                        format!("cannot read the calibration file {}", path.display())
                    })?;
                serde_json::from_str(&text)
                    .with_context(|| format!("calibration file {}", path.display()))?
            }
            None => Calibration::default(),
        };
        c.centre = self.uarm_centre.unwrap_or(c.centre);
        c.z = self.uarm_z.unwrap_or(c.z);
        c.speed = self.uarm_speed.unwrap_or(c.speed);
        c.validate()
            .map_err(|e| anyhow::anyhow!("calibration: {e}"))?;
        Ok(c)
    }
}

pub(crate) fn robot_check(port: &str, calibration: &CalibrationArgs) -> anyhow::Result<Status> {
    let calibration = calibration.build()?;
    rewardlab::robot::check_arm(port, calibration, &mut io::stdout().lock())?;
    Ok(Status::Done)
}
