//! The effects `update` asks for, carried out at the edge: allocating a group, saving the
//! record, starting and stopping the robot, opening a session; each result goes back to
//! `update` as a message.

use super::{Context, opening};
use crate::robot::SimRobot;
use crate::tui::now_ms;
use crate::tui::update::{AppEffect, Message, Model, SaveFailure, update};

/// Applies a message and carries out its effects; returns whether to quit.
pub(super) fn apply(ctx: &mut Context, model: &mut Model, message: Message) -> bool {
    apply_at(ctx, model, message, now_ms())
}

/// [`apply`] at a given time: the time keys read together were typed.
pub(super) fn apply_at(ctx: &mut Context, model: &mut Model, message: Message, at_ms: u64) -> bool {
    let effects = update(model, message, at_ms);
    perform(ctx, model, effects)
}

/// Carries out effects, each result going back to `update` as a message (and the effects of
/// that carried out in turn). Returns whether to quit.
pub(super) fn perform(ctx: &mut Context, model: &mut Model, effects: Vec<AppEffect>) -> bool {
    let mut queue = std::collections::VecDeque::from(effects);
    while let Some(effect) = queue.pop_front() {
        let message = match effect {
            AppEffect::Quit => return true,
            AppEffect::Allocate => match allocate(ctx, model) {
                // (Only a session's consent asks for a group.)
                None => continue,
                Some(Ok((group, assignment))) => Message::Allocated(group, assignment),
                Some(Err(e)) => {
                    // Without a group nothing may go on: the session stops as after a save.
                    queue.clear();
                    Message::SaveFailed(SaveFailure::Allocation(e))
                }
            },
            AppEffect::Save => match save(ctx, model) {
                Saving::NoSession => continue,
                // After a failed save nothing more is saved, and nothing after it happens.
                Saving::AfterFailure => {
                    queue.clear();
                    continue;
                }
                Saving::Done(Ok(())) => Message::Saved,
                Saving::Done(Err(e)) => {
                    // Nothing after a failed save may happen: no robot run, no next phase.
                    queue.clear();
                    Message::SaveFailed(SaveFailure::Save(e))
                }
            },
            AppEffect::RunRobot(waypoints) => ctx.arm.start(waypoints),
            AppEffect::StopRobot => {
                ctx.arm.abort();
                continue;
            }
            AppEffect::Repaint => {
                ctx.repaint = true;
                continue;
            }
            AppEffect::UseSimulation(why) => {
                ctx.arm.replace(Box::new(SimRobot));
                Message::RobotReplaced {
                    name: ctx.arm.name(),
                    why,
                }
            }
            AppEffect::Open(id) => opening::opened(ctx, id, false),
            AppEffect::TakeOver(id) => opening::opened(ctx, id, true),
        };
        queue.extend(update(model, message, now_ms()));
    }
    false
}

/// The open participant's group from the allocation log, under the folder lock.
fn allocate(
    ctx: &Context,
    model: &Model,
) -> Option<Result<(crate::study::Group, crate::study::Assignment), crate::study::StoreError>> {
    let session = model.session()?;
    Some(ctx.store.allocate(
        session.protocol(),
        &session.record().participant,
        ctx.by.account.clone(),
        now_ms(),
    ))
}

/// Whether a save was made.
enum Saving {
    /// Not tried: no session is open.
    NoSession,
    /// Not tried: an earlier save failed (the record on disk is the one before).
    AfterFailure,
    /// Tried, with this result.
    Done(Result<(), crate::study::StoreError>),
}

/// Saves the open session's record. After a failed save nothing more is saved.
fn save(ctx: &Context, model: &Model) -> Saving {
    if model.save_failure().is_some() {
        return Saving::AfterFailure;
    }
    match (model.session(), ctx.lock.as_ref()) {
        (Some(session), Some(lock)) => Saving::Done(ctx.store.save(lock, session.record())),
        _ => Saving::NoSession,
    }
}
