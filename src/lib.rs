//! rewardlab: runs the study of "Training People to Reward Robots" — participants reward a
//! robot arm's state–action pairs, the robot learns with LSPI, machine teaching guides them.

pub mod analysis;
pub mod bench;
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
