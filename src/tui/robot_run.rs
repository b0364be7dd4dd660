//! The robot's turn in the loop: a run started in its own thread (so the screen stays live and
//! the stop key works) or at once (headless), followed as it goes, and its report handed to the
//! engine, a fault opening the experimenter's choice.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::app::{Context, now_ms};
use super::update::{AppEffect, Model, Overlay};
use crate::robot::{Outcome, Report, Robot};
use crate::study::Input;
use crate::study::record::RobotOutcome;
use crate::teach::State;

/// A robot run in its own thread.
pub struct RobotJob {
    pub(super) handle: std::thread::JoinHandle<(Box<dyn Robot>, Report)>,
    pub(super) reached: Arc<AtomicUsize>,
    pub(super) abort: Arc<AtomicBool>,
}

/// Starts the robot on the waypoints: in a thread (the effects come later, from `poll_robot`),
/// or at once, returning the effects of its report.
pub(super) fn start_robot(
    ctx: &mut Context,
    model: &mut Model,
    waypoints: Vec<State>,
) -> Option<Vec<AppEffect>> {
    let mut robot = ctx.robot.take()?;
    let abort = Arc::new(AtomicBool::new(false));
    let reached = Arc::new(AtomicUsize::new(0));
    if !ctx.background_robot {
        let stop = Arc::clone(&ctx.stop);
        let report = robot.follow(&waypoints, &mut |_| !stop.load(Ordering::Relaxed));
        ctx.robot = Some(robot);
        return Some(robot_done(model, report));
    }
    let (a, r, stop) = (
        Arc::clone(&abort),
        Arc::clone(&reached),
        Arc::clone(&ctx.stop),
    );
    let handle = std::thread::spawn(move || {
        let report = robot.follow(&waypoints, &mut |k| {
            r.store(k, Ordering::Relaxed);
            !a.load(Ordering::Relaxed) && !stop.load(Ordering::Relaxed)
        });
        (robot, report)
    });
    ctx.job = Some(RobotJob {
        handle,
        reached,
        abort,
    });
    None
}

/// Follows a background run: the drawn path keeps up with a live robot, and a finished run's
/// report goes to the engine. `None` when nothing changed.
pub(super) fn poll_robot(ctx: &mut Context, model: &mut Model) -> Option<Vec<AppEffect>> {
    let job = ctx.job.as_ref()?;
    let reached = job.reached.load(Ordering::Relaxed);
    let mut changed = false;
    if let Some(a) = model.animation.as_mut().filter(|_| model.live_robot) {
        let shown = reached.max(1).min(a.waypoints.len());
        changed = shown != a.shown;
        a.shown = shown;
    }
    if !job.handle.is_finished() {
        return changed.then(Vec::new);
    }
    let job = ctx.job.take()?;
    let (robot, report) = job.handle.join().ok()?;
    ctx.robot = Some(robot);
    Some(robot_done(model, report))
}

/// Hands a robot's report to the engine; a fault opens the experimenter's choice.
fn robot_done(model: &mut Model, report: Report) -> Vec<AppEffect> {
    if let Some(a) = model.animation.as_mut().filter(|_| model.live_robot) {
        a.shown = report.reached.max(1).min(a.waypoints.len());
    }
    if let Outcome::Fault(why) = &report.outcome {
        model.overlay = Some(Overlay::RobotFault(why.clone()));
    }
    let done = Input::RobotDone {
        reached: report.reached,
        outcome: match &report.outcome {
            Outcome::Completed => RobotOutcome::Completed,
            Outcome::Stopped => RobotOutcome::Stopped,
            Outcome::Fault(why) => RobotOutcome::Fault(why.clone()),
        },
    };
    model.input(done, now_ms())
}
