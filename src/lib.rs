//! rewardlab: runs the study of "Training People to Reward Robots" — participants reward a
//! robot arm's state–action pairs, the robot learns with LSPI, machine teaching guides them.

// The library names itself as its users do, so that a test helper kept under `tests/` (the
// careful participant of `tests/common/drive.rs`) serves its unit tests too.
extern crate self as rewardlab;

pub mod analysis;
pub mod eval;
pub mod folder;
pub mod math;
pub mod parallel;
pub mod robot;
pub mod safe_file;
pub mod simulate;
pub mod study;
pub mod text;
pub mod tui;
