//! The study: protocols as data, the participant's session as a state machine, its record, and
//! where records are stored. Knows nothing of screens or hardware.

pub(crate) mod allocation;
pub(crate) mod audit;
pub(crate) mod chain;
mod check;
mod drive;
mod engine;
pub(crate) mod enrolment;
pub(crate) mod id;
pub(crate) mod live;
pub(crate) mod open;
pub(crate) mod outcome;
mod phase_id;
pub(crate) mod protocol;
pub(crate) mod record;
pub(crate) mod store;
mod time;

// What the study offers its users (the binary, the tests); its modules stay private, so that
// this list is the whole of it.
pub use allocation::{
    ALLOCATION_LOG, Allocation, Claim, Disagreement, EntryError, LineProblem, Log as AllocationLog,
    LogEntry as AllocationEntry, LogError, MAX_REASON_CHARS, ReasonError,
    Rebuilt as AllocationRebuilt, Repaired as AllocationRepaired, ReplacementRequest, block_group,
    check_reason, disagreements,
};
pub use audit::{
    Action as AuditAction, AuditLogError, AuditMarks, AuditProblem, Entry as AuditEntry,
    MAX_AUDIT_BYTES, MarkedRecord, Origin, Outcome as AuditOutcome,
    check_chain as check_audit_chain, host_name, parse as parse_audit, utc,
};
pub use chain::{ChainBegun, ChainError, LogError as LogLineError, sha256_hex};
pub use check::{RecordError, check};
pub use drive::{Teacher, run_session};
pub use engine::{
    AnswerProblem, Draft, Edit, Effect, Halt, Input, LivePlace, MAX_DIGITS, ResumeError, RunBy,
    Session, Slide, Stage, Turn,
};
pub use enrolment::{Enrolment, EnrolmentError, issue as issue_ids, list_text as enrolment_list};
pub use live::{Live, LiveError, MAX_LIVE_BYTES, Screen as LiveScreen, live_id, live_name};
pub use open::OpenError;
pub use outcome::{ResultMismatch, rated_pairs, sources, verify_results};
pub use phase_id::PhaseId;
pub use protocol::{
    AssignmentSpec, At, CODE_ALPHABET, CompletionSpec, DEFAULT_PROTOCOL, EvaluationSpec, Group,
    ItemKind, ItemSpec, LearnFrom, LoadError as ProtocolLoadError, MAX_TEXT_ANSWER, PairSource,
    PairSpec, Phase, PhaseKind, PhaseSpec, Place, Protocol, ProtocolError, ProtocolFile, ShowIdeal,
    SliderSpec, StepKind, StepSpec, TeachMode,
};
pub use record::{
    Advice, AnswerRevision, AnswerValue, ArrowMove, Assignment, Consent, FORMAT as RECORD_FORMAT,
    ItemAnswer, Learner, MAX_HISTORY, Mark, MarkKind, PairRecord, PhaseRecord, PhaseResult, Record,
    Revision, RobotChange, RobotRun, Sitting, SliderMove, Status, StepRecord, text_sha256,
};
pub use store::{
    AuditCheck, AuditError, Lock, LogRead, MAX_ID_LEN, PILOT_MARK, PROBE_BYTES, RecordFile,
    RepairReport, Store, StoreError, TAKE_OVER_WAIT, folded_ids, read_file, validate_id,
};
