//! Opening a participant from the screen or the command line: the study's rules
//! (`study::open`) with the record locked for this process, and, for a record open
//! elsewhere, the offer to take it over.

use super::{Context, perform};
use crate::study::Session;
use crate::study::StoreError;
use crate::study::audit::{Action, Entry, Outcome};
use crate::study::open::{OpenError, OpenRequest, Opened};
use crate::tui::now_ms;
use crate::tui::update::{Message, Model, Opening, update};

/// Creates or resumes a participant's session by the study's rules (`study::open`),
/// holding its lock from then on; with `take_over`, taking the record over from the process of
/// this program that holds it.
pub fn open(
    ctx: &mut Context,
    id: &str,
    take_over: bool,
) -> Result<(Session, Vec<crate::study::Effect>), OpenError> {
    // One participant at a time per process: let go of any earlier one first.
    ctx.lock = None;
    let robot = ctx.arm.name();
    let request = OpenRequest {
        id,
        protocol: &ctx.protocol,
        protocol_given: ctx.protocol_given,
        group: ctx.group,
        robot: &robot,
        now_ms: now_ms(),
        enrolled: ctx.enrolled.as_ref(),
        take_over,
        by: &ctx.by,
        pilot: ctx.pilot,
    };
    let opened = crate::study::open::open(&ctx.store, request);
    log(ctx, id, take_over, &opened);
    let opened = opened?;
    ctx.lock = Some(opened.lock);
    Ok((opened.session, opened.effects))
}

/// Puts an opening and how it ended in the folder's audit log. A log that cannot be written
/// never stops a session; the failure is reported to the experimenter at exit.
fn log(ctx: &mut Context, id: &str, take_over: bool, opened: &Result<Opened, OpenError>) {
    let action = if take_over {
        Action::TakeOver
    } else {
        Action::Open
    };
    let now = now_ms();
    let entry = match opened {
        Ok(o) => {
            let outcome = match (take_over, o.session.record().sittings.len()) {
                (true, _) => Outcome::TakenOver,
                (false, 1) => Outcome::Started,
                (false, _) => Outcome::Resumed,
            };
            Entry::new(&ctx.origin, now, id, action, outcome)
        }
        Err(e) => Entry::refused(&ctx.origin, now, id, action, e),
    };
    if let Err(e) = ctx.store.log(&entry) {
        ctx.audit_error = Some(e.to_string());
    }
}

/// Opens the session of a participant given on the command line, before any drawing, so that
/// a refused ID is reported as an error of the command. A record open in another process is
/// offered for taking over, as the ID screen offers it.
pub fn open_given(ctx: &mut Context, id: &str, model: &mut Model) -> Result<(), OpenError> {
    let result = match opening(ctx, id, false) {
        Err(OpenError::Store(StoreError::Locked(held))) => {
            Err(OpenError::Store(StoreError::Locked(held)))
        }
        Err(other) => return Err(other),
        Ok(opening) => Ok(opening),
    };
    let opened = Message::Opened {
        id: id.to_string(),
        take_over: false,
        result,
    };
    let effects = update(model, opened, now_ms());
    // A quit asked for while opening ends the run before its first frame.
    ctx.quit_asked = perform(ctx, model, effects);
    Ok(())
}

/// Opens a participant typed on the ID screen (or taken over), as the message for `update`.
pub(super) fn opened(ctx: &mut Context, id: String, take_over: bool) -> Message {
    let result = opening(ctx, &id, take_over);
    Message::Opened {
        id,
        take_over,
        result,
    }
}

/// The session opened, with what it needs next and the robot's settings for its record.
fn opening(ctx: &mut Context, id: &str, take_over: bool) -> Result<Box<Opening>, OpenError> {
    let (session, effects) = open(ctx, id, take_over)?;
    Ok(Box::new(Opening {
        session,
        effects,
        robot_settings: ctx.arm.idle().and_then(|r| r.settings()),
    }))
}
