//! How the study's workspace sits in the arm's frame: where its centre is, at what height the
//! arm works, which way the screen's axes point, and how fast it moves. Recorded in the session.

use serde::{Deserialize, Serialize};

use super::gcode::Point;
use crate::math::{State, WORKSPACE_HALF};

/// The workspace mapped onto the arm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// Robot (X, Y) of the workspace centre, mm.
    pub centre: [f64; 2],
    /// Working height Z, mm.
    pub z: f64,
    /// The robot (X, Y) direction of screen-up (the workspace's +r2), a unit vector.
    pub up: [f64; 2],
    /// The robot (X, Y) direction of screen-right (the workspace's +r1), a unit vector.
    pub right: [f64; 2],
    /// Feed rate of the moves (`F`).
    pub speed: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration {
            centre: [200.0, 0.0],
            z: 100.0,
            up: [1.0, 0.0],
            right: [0.0, -1.0],
            speed: 200.0,
        }
    }
}

/// Farthest any workspace centre may lie from the arm's base axis, mm.
const MAX_REACH: f64 = 400.0;
/// Lowest working height, mm (the base stands on the table at about −100).
const MIN_Z: f64 = -150.0;
/// Highest working height, mm.
const MAX_Z: f64 = 250.0;

/// A number as a message shows it: never hundreds of digits.
fn short(v: f64) -> String {
    if v.is_finite() && v.abs() < 1e6 {
        format!("{v}")
    } else {
        format!("{v:.3e}")
    }
}

/// Why a calibration's values cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// A value is not a number.
    #[error("every calibration value must be a finite number")]
    NotFinite,
    /// The axes are not perpendicular unit vectors.
    #[error("`up` and `right` must be perpendicular unit vectors, e.g. [1, 0] and [0, -1]")]
    Axes,
    /// The centre or the height is out of the arm's reach.
    #[error(
        "`centre` must lie in front of the arm within {MAX_REACH} mm (X 0 to {MAX_REACH}, Y ±{MAX_REACH}) and `z` from {MIN_Z} to {MAX_Z} mm (got centre {}, {} and z {})",
        short(.centre[0]), short(.centre[1]), short(*.z)
    )]
    OutOfReach {
        /// The centre given.
        centre: [f64; 2],
        /// The height given.
        z: f64,
    },
    /// The feed rate is out of range.
    #[error("`speed` must be in (0, 250] (got {})", short(*.0))]
    Speed(f64),
}

impl Calibration {
    /// Checks the values: finite, unit and perpendicular axes, a positive speed.
    pub fn validate(&self) -> Result<(), CalibrationError> {
        let all = [
            self.centre[0],
            self.centre[1],
            self.z,
            self.up[0],
            self.up[1],
            self.right[0],
            self.right[1],
            self.speed,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NotFinite);
        }
        let norm = |a: [f64; 2]| (a[0] * a[0] + a[1] * a[1]).sqrt();
        let dot = self.up[0] * self.right[0] + self.up[1] * self.right[1];
        if (norm(self.up) - 1.0).abs() > 1e-6
            || (norm(self.right) - 1.0).abs() > 1e-6
            || dot.abs() > 1e-6
        {
            return Err(CalibrationError::Axes);
        }
        // The Swift Pro reaches no farther than about 360 mm from its base, never behind it
        // (docs/uarm.md): a centre or height outside this box is a typing error, not a setting.
        if !((0.0..=MAX_REACH).contains(&self.centre[0])
            && self.centre[1].abs() <= MAX_REACH
            && (MIN_Z..=MAX_Z).contains(&self.z))
        {
            return Err(CalibrationError::OutOfReach {
                centre: self.centre,
                z: self.z,
            });
        }
        if !(self.speed > 0.0 && self.speed <= 250.0) {
            return Err(CalibrationError::Speed(self.speed));
        }
        Ok(())
    }

    /// A workspace state in the arm's frame.
    pub fn to_robot(&self, x: State) -> Point {
        Point {
            x: self.centre[0] + self.right[0] * x.x + self.up[0] * x.y,
            y: self.centre[1] + self.right[1] * x.x + self.up[1] * x.y,
            z: self.z,
        }
    }

    /// The four corners of the workspace in the arm's frame, with their names as the
    /// participant's screen shows them.
    pub fn named_corners(&self) -> [(&'static str, Point); 4] {
        let h = WORKSPACE_HALF;
        [
            ("bottom left", -h, -h),
            ("bottom right", h, -h),
            ("top right", h, h),
            ("top left", -h, h),
        ]
        .map(|(name, a, b)| (name, self.to_robot(State::new(a, b))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_up_is_robot_forward_and_screen_right_is_robot_minus_y() {
        let c = Calibration::default();
        assert_eq!(
            c.to_robot(State::new(0.0, 0.0)),
            Point {
                x: 200.0,
                y: 0.0,
                z: 100.0
            }
        );
        assert_eq!(
            c.to_robot(State::new(0.0, 70.0)),
            Point {
                x: 270.0,
                y: 0.0,
                z: 100.0
            }
        );
        assert_eq!(
            c.to_robot(State::new(70.0, 0.0)),
            Point {
                x: 200.0,
                y: -70.0,
                z: 100.0
            }
        );
        assert!(c.validate().is_ok());
    }

    #[test]
    fn bad_axes_and_speeds_are_refused() {
        let c = Calibration {
            up: [1.0, 0.0],
            right: [1.0, 0.0],
            ..Calibration::default()
        };
        assert!(c.validate().is_err());
        let c = Calibration {
            speed: 0.0,
            ..Calibration::default()
        };
        assert!(c.validate().is_err());
    }

    #[test]
    fn a_centre_or_height_beyond_the_arms_reach_is_refused_briefly() {
        for (centre, z) in [
            ([1e308, 0.0], 100.0),
            ([-10.0, 0.0], 100.0),
            ([200.0, 0.0], 900.0),
        ] {
            let c = Calibration {
                centre,
                z,
                ..Calibration::default()
            };
            let e = c.validate().unwrap_err();
            assert!(matches!(e, CalibrationError::OutOfReach { .. }), "{e}");
            let e = e.to_string();
            assert!(e.contains("`centre`") && e.len() < 200, "{e}");
        }
        let c = Calibration {
            centre: [350.0, -120.0],
            z: -50.0,
            ..Calibration::default()
        };
        assert!(c.validate().is_ok());
    }
}
