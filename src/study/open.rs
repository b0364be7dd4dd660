//! Opening a participant, the study's rules in one place for the screen and headless runs
//! alike: the ID checked, the record locked, a finished session never reopened, an unfinished
//! one resumed only with the protocol and group it began with, and a new one assigned its group
//! (given, or balanced under the folder lock) and saved before it is handed over.

use super::engine::{Effect, ResumeError, RunBy, Session};
use super::enrolment::Enrolment;
use super::protocol::{Group, Protocol};
use super::record::{Assignment, Record, Status};
use super::store::{self, Lock, Store, StoreError};
use crate::text::printable;

/// Who to open, and with what.
#[derive(Debug, Clone, Copy)]
pub struct OpenRequest<'a> {
    /// The participant's ID, as typed.
    pub id: &'a str,
    /// The protocol for a new session.
    pub protocol: &'a Protocol,
    /// Whether the protocol was asked for (a resumed session must then run it).
    pub protocol_given: bool,
    /// The group asked for, if any.
    pub group: Option<Group>,
    /// The robot's name, for the sitting.
    pub robot: &'a str,
    /// Now, ms since the Unix epoch.
    pub now_ms: u64,
    /// The IDs the study issued, when it only accepts those (`run --enrolled`).
    pub enrolled: Option<&'a Enrolment>,
    /// Take the record over from another process of this program that holds it
    /// ([`Store::take_over`]) instead of refusing.
    pub take_over: bool,
    /// Who runs the sitting.
    pub by: &'a RunBy,
    /// A pilot sitting: a new record is a pilot's; a study record is not resumed as one.
    pub pilot: bool,
}

/// An open session: on disk, locked, and the effects of getting to where it resumes.
#[derive(Debug)]
pub struct Opened {
    /// The session.
    pub session: Session,
    /// What must happen next (a phase whose learner had not run yet runs now).
    pub effects: Vec<Effect>,
    /// The lock on its record, held as long as the session is open.
    pub lock: Lock,
}

/// Why a participant could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// The folder, the lock or the record refused.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The study accepts only the IDs it issued, and this is not one.
    #[error(
        "{0} is not one of this study's participant IDs: type the ID exactly as you were given it, or ask the experimenter"
    )]
    NotEnrolled(String),
    /// The session is complete.
    #[error(
        "participant {0} has already finished; a finished session is never reopened or overwritten (use another ID for a new session)"
    )]
    Finished(String),
    /// The participant declined consent.
    #[error(
        "participant {0} declined to take part; that record keeps nothing else and is never reopened (a new sitting needs another ID)"
    )]
    Declined(String),
    /// The participant withdrew.
    #[error(
        "participant {id} withdrew ({reason}); a withdrawn session is never reopened (a new sitting needs another ID)"
    )]
    Withdrawn {
        /// The participant.
        id: String,
        /// Why, as recorded (escaped for printing).
        reason: String,
    },
    /// A study record asked for as a pilot.
    #[error(
        "participant {0} is in the study, not a pilot; resume without --pilot (a pilot needs an ID of its own)"
    )]
    NotPilot(String),
    /// It began with another protocol.
    #[error(
        "participant {id} started with {}; resume without --protocol (the record holds the protocol it runs), or use another ID",
        other_protocol(.protocol, .asked)
    )]
    OtherProtocol {
        /// The participant.
        id: String,
        /// The protocol it began with (escaped for printing).
        protocol: String,
        /// The protocol given (escaped for printing).
        asked: String,
    },
    /// It is in the other group.
    #[error("participant {id} is in the {was} group, not {asked}; resume without --group")]
    OtherGroup {
        /// The participant.
        id: String,
        /// Its group.
        was: &'static str,
        /// The group asked for.
        asked: &'static str,
    },
    /// The record cannot be resumed.
    #[error("participant {id}: {cause}")]
    Resume {
        /// The participant.
        id: String,
        /// Why.
        cause: ResumeError,
    },
}

/// What the rules decide for a participant whose record (if any) has been read.
#[derive(Debug)]
pub enum Plan {
    /// Resume the record: the session, and the effects of getting to where it resumes.
    Resume(Box<Session>, Vec<Effect>),
    /// Start a new session with this protocol, in the group given or, if none, the one the
    /// folder's allocation log gives.
    Start {
        /// The protocol asked for.
        protocol: Box<Protocol>,
        /// The group given, if any.
        group: Option<Group>,
    },
}

/// The ID the record has: checked, and for an enrolled study the spelling it was issued with
/// (an issued ID is the participant's however it is typed).
pub fn participant<'a>(req: &OpenRequest<'a>) -> Result<&'a str, OpenError> {
    store::validate_id(req.id)?;
    match req.enrolled {
        Some(list) => list
            .issued(req.id)
            .ok_or_else(|| OpenError::NotEnrolled(req.id.to_string())),
        None => Ok(req.id),
    }
}

/// The study's rules, without the folder: a finished session is never reopened, an unfinished
/// one resumes only with the protocol and group asked for, and one not started yet starts.
pub fn decide(req: &OpenRequest, id: &str, existing: Option<Record>) -> Result<Plan, OpenError> {
    if let Some(record) = &existing {
        check_resumable(req, record)?;
    }
    let invalid = |cause| OpenError::Resume {
        id: id.to_string(),
        cause,
    };
    match existing {
        // A record keeps its group, answered or not: its position is the allocation log's.
        Some(record) => {
            let (s, effects) = Session::resume(record, req.robot, req.now_ms).map_err(invalid)?;
            Ok(Plan::Resume(Box::new(s), effects))
        }
        None => Ok(Plan::Start {
            protocol: Box::new(req.protocol.clone()),
            group: req.group,
        }),
    }
}

/// Creates or resumes a participant's session by the rules ([`decide`]), with the record
/// locked. The session is on disk before it is returned: its first save (or, resumed, its new
/// sitting's) is part of opening it.
pub fn open(store: &Store, req: OpenRequest) -> Result<Opened, OpenError> {
    let id = participant(&req)?;
    let lock = if req.take_over {
        store.take_over(id)?
    } else {
        store.lock(id)?
    };
    let existing = store.load(id)?;
    if let Some(record) = &existing {
        store.check_opened(record)?;
    }
    let (session, effects) = match decide(&req, id, existing)? {
        Plan::Resume(mut s, effects) => {
            s.mark_sitting(req.by);
            store.save(&lock, s.record())?;
            (*s, effects)
        }
        Plan::Start { protocol, group } => {
            let (group, assignment) = allocation(store, &req, &protocol, id, group)?;
            let mut s = Session::new(*protocol, id, group, assignment, req.robot, req.now_ms);
            s.mark_sitting(req.by);
            if req.pilot {
                s.mark_pilot();
            }
            // A per-participant completion code comes from the system's randomness, so that
            // nobody can work out another participant's code from their own.
            s.draw_completion_code(&mut rand::TryRngCore::unwrap_err(rand::rngs::OsRng));
            store.save(&lock, s.record())?;
            (s, vec![])
        }
    };
    Ok(Opened {
        session,
        effects,
        lock,
    })
}

/// A new participant's group: the one given; a pilot's drawn at random outside the sequence;
/// not yet, for a protocol that allocates on consent; or the allocation log's.
fn allocation(
    store: &Store,
    req: &OpenRequest,
    protocol: &Protocol,
    id: &str,
    group: Option<Group>,
) -> Result<(Group, Assignment), OpenError> {
    if let Some(g) = group {
        return Ok((g, Assignment::Given));
    }
    if req.pilot {
        let mut rng = rand::TryRngCore::unwrap_err(rand::rngs::OsRng);
        let g = Group::ALL[rand::Rng::random_range(&mut rng, 0..Group::ALL.len())];
        return Ok((g, Assignment::Random));
    }
    if protocol.allocates_on_consent() {
        // A placeholder group until consent: nothing the participant sees depends on it.
        return Ok((Group::Control, Assignment::Pending));
    }
    Ok(store.allocate(protocol, id, req.by.account.clone(), req.now_ms)?)
}

/// Which protocol a record ran, said against the one asked for: two files may share a name and
/// differ in their contents (an edited copy, another version's built-in protocol).
pub fn other_protocol(theirs: &str, asked: &str) -> String {
    if theirs == asked {
        format!(
            "another version of protocol `{theirs}` than the one given (the same name, other contents)"
        )
    } else {
        format!("protocol `{theirs}`, not `{asked}`")
    }
}

/// A recorded session may go on: not finished, and run with the protocol and group asked for.
fn check_resumable(req: &OpenRequest, record: &Record) -> Result<(), OpenError> {
    let id = record.participant.clone();
    if let Some(m) = record.withdrawn() {
        return Err(OpenError::Withdrawn {
            id,
            reason: printable(&m.reason).into_owned(),
        });
    }
    match record.status {
        Status::Complete => return Err(OpenError::Finished(id)),
        Status::Declined => return Err(OpenError::Declined(id)),
        Status::InProgress => {}
    }
    if req.protocol_given && record.protocol != req.protocol.file {
        return Err(OpenError::OtherProtocol {
            id,
            protocol: printable(&record.protocol.name).into_owned(),
            asked: printable(&req.protocol.file.name).into_owned(),
        });
    }
    if req.pilot && !record.pilot {
        return Err(OpenError::NotPilot(id));
    }
    if let (Some(asked), Some(was)) = (req.group, record.group)
        && asked != was
    {
        return Err(OpenError::OtherGroup {
            id,
            was: was.name(),
            asked: asked.name(),
        });
    }
    Ok(())
}

mod refusal;

#[cfg(test)]
mod tests;
