//! `rewardlab run`: a participant's session on the terminal, or headless from a key script.

use super::Status;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rewardlab::printable;
use rewardlab::robot::SimRobot;
use rewardlab::robot::{Robot, RobotChoice};
use rewardlab::robot::{Timeouts, Uarm, open_port};
use rewardlab::study::{Group, Protocol, Status as RecordStatus, Store};
use rewardlab::tui::Theme;
use rewardlab::tui::{
    self as app, Context, Events, Exit, RunOptions, ScriptEvents, TerminalEvents,
};
use rewardlab::tui::{Model, Screen, Word};

use super::robot::CalibrationArgs;

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// The participant's ID (letters, digits, '-', '_'; at most 32). Asked on screen if absent.
    #[arg(long)]
    pub(crate) participant: Option<String>,
    /// The group; balanced automatically (block randomisation) if absent.
    #[arg(long, value_enum)]
    pub(crate) group: Option<Group>,
    /// A built-in protocol (`rewards`) or a protocol file.
    #[arg(long)]
    pub(crate) protocol: Option<String>,
    /// Where session records are kept.
    #[arg(long, default_value = "sessions")]
    pub(crate) sessions: PathBuf,
    /// The robot: `sim` (simulated) or `uarm:PORT` (a uArm Swift Pro, e.g. uarm:/dev/ttyACM0).
    #[arg(long, default_value = rewardlab::robot::SIM_NAME)]
    pub(crate) robot: RobotChoice,
    #[command(flatten)]
    pub(crate) calibration: CalibrationArgs,
    /// Play keys from this file instead of the keyboard (docs/running-a-study.md, "Scripted input").
    #[arg(long)]
    pub(crate) keys: Option<PathBuf>,
    /// Draw nothing: render into memory, finish animations at once, exit when the script ends.
    #[arg(long, requires = "keys")]
    pub(crate) headless: bool,
    /// A key script may end before the session does (its answers so far are saved): exit 0.
    /// Without it such a script is an error (exit 2) naming where the session stood.
    #[arg(long, requires = "keys")]
    pub(crate) allow_partial: bool,
    /// Draw the screen in ASCII only (no Braille, no box drawing); chosen by itself on a VT100
    /// or the Linux console (TERM=vt100, vt220, linux).
    #[arg(long, conflicts_with = "unicode")]
    pub(crate) ascii: bool,
    /// Draw the screen in Unicode even where TERM suggests ASCII (a Linux console with a full
    /// font).
    #[arg(long)]
    pub(crate) unicode: bool,
    /// Accept only the participant IDs in this file (one a line, as `rewardlab enroll` writes).
    #[arg(long, value_name = "FILE")]
    pub(crate) enrolled: Option<PathBuf>,
    /// A pilot sitting: its record takes no allocation position and `analyze` leaves it out
    /// (also set by `"pilot": true` in the protocol, or a file named PILOT in the sessions folder).
    #[arg(long)]
    pub(crate) pilot: bool,
}

pub(crate) fn run(args: RunArgs) -> anyhow::Result<Status> {
    let protocol = match &args.protocol {
        Some(p) => Protocol::load(p)?,
        None => Protocol::default_protocol(),
    };
    // The screens' words in the protocol's language, refused before anyone sees a screen if
    // its table is wrong.
    let words = rewardlab::tui::checked_words(&protocol.file.text)
        .with_context(|| format!("protocol {}", printable(&protocol.file.name)))?;
    let enrolled = enrolment(&args)?;
    // What the command line alone refuses is refused before the sessions folder is made: a bad
    // ID or terminal leaves nothing behind. (An ID refused by the study's rules, not on its
    // list, say, is refused once the folder is open, and its audit log says so.)
    if let Some(id) = &args.participant {
        rewardlab::study::validate_id(id)?;
    }
    let env = |k: &str| std::env::var(k).ok();
    if !args.headless
        && let Some(why) = rewardlab::tui::refusal(env("TERM").as_deref())
    {
        bail!("{why}");
    }
    let made_folder = !args.sessions.exists();
    let store = open_sessions(&args, made_folder)?;
    let pilot = args.pilot || protocol.file.pilot || store.pilot_folder();
    let robot = make_robot(&args.robot, &args.calibration).inspect_err(|_| {
        remove_if_empty(made_folder, &args.sessions);
    })?;
    let mut events = events(&args)?;
    let stop = super::terminal::stop_on_signals()?;
    let group = args.group;
    let origin = origin();
    let by = rewardlab::study::RunBy {
        account: origin.account.clone(),
        host: rewardlab::study::host_name(),
        scripted: args.keys.is_some(),
    };
    let options = RunOptions {
        protocol,
        protocol_given: args.protocol.is_some(),
        group,
        headless: args.headless,
        enrolled,
        origin,
        by,
        pilot,
    };
    let mut ctx = Context::new(store, options, robot, stop);
    let mut model = Model::new(
        Screen::IdEntry {
            text: String::new(),
            error: None,
        },
        args.headless,
    )
    .with_words(words);
    if args.keys.is_none() {
        model = model.guarding_keys();
    }
    ctx.set_theme(theme(&args));
    let exit = if args.headless {
        if let Some(id) = &args.participant
            && let Err(e) = app::open_given(&mut ctx, id, &mut model)
        {
            remove_if_empty(made_folder, &args.sessions);
            return Err(e.into());
        }
        let mut terminal = Terminal::new(TestBackend::new(80, 24))?;
        app::run(&mut terminal, events.as_mut(), &mut ctx, &mut model)?
    } else {
        super::terminal::interactive(
            events.as_mut(),
            &mut ctx,
            &mut model,
            args.participant.as_deref(),
        )
        .inspect_err(|_| remove_if_empty(made_folder, &args.sessions))?
    };
    if let Some(id) = &args.participant
        && model.session().is_none()
    {
        // Offered the take-over of a record open elsewhere, and it did not happen.
        bail!(
            "participant {id} is open in another rewardlab right now and was not taken over; close that one first, or answer y when asked to take it over"
        );
    }
    report(&ctx, &model, &exit, !args.headless);
    if let (Exit::ScriptEnded, false, Some(s)) = (&exit, args.allow_partial, model.session())
        && !s.stage().ended()
        && model.save_failure().is_none()
    {
        // Said as the monitor says where a session is.
        let place = rewardlab::tui::live_of(&model, 0).map_or_else(String::new, |l| l.place());
        bail!(
            "the key script ended before the session did: participant {} was at {}; what was answered is saved. Give the script the keys for the rest (a script for one group falls out of step on the other's screens: the target group's guided phases show feedback after each answer), or pass --allow-partial to end a session part-way on purpose",
            s.record().participant,
            place
        );
    }
    Ok(if model.save_failure().is_some() {
        Status::SaveFailed
    } else {
        Status::Done
    })
}

/// The list of enrolled IDs, if one is given.
fn enrolment(args: &RunArgs) -> anyhow::Result<Option<rewardlab::study::Enrolment>> {
    let Some(path) = args.enrolled.as_deref() else {
        return Ok(None);
    };
    let text = rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES)
        .with_context(|| format!("cannot read the list of IDs {}", path.display()))?;
    let list = rewardlab::study::Enrolment::parse(&text)
        .map_err(|e| anyhow::anyhow!("list of IDs {}: {e}", path.display()))?;
    Ok(Some(list))
}

/// The sessions folder, opened (made if need be), its allocation log checked (and, in a folder
/// from before it, built) before anyone starts: a log that fails its check stops the run here,
/// not at a participant's consent.
fn open_sessions(args: &RunArgs, made_folder: bool) -> anyhow::Result<Store> {
    let store = Store::open(&args.sessions)?;
    let log = store
        .ensure_allocation_log(rewardlab::tui::now_ms())
        .inspect_err(|_| remove_if_empty(made_folder, &args.sessions))?;
    // (On a participant's terminal nothing about the folder is said: the log's first line
    // says it was rebuilt.)
    if let Some(n) = log.rebuilt_from.filter(|_| args.headless) {
        note!(
            "rewardlab: built the allocation log {} from the {n} records of this folder (once: from now on it keeps every position, whatever happens to the records)",
            store.dir().join(rewardlab::study::ALLOCATION_LOG).display()
        );
    }
    Ok(store)
}

/// Where the keys come from: a key script, or the terminal.
fn events(args: &RunArgs) -> anyhow::Result<Box<dyn Events>> {
    let Some(path) = &args.keys else {
        return Ok(Box::new(TerminalEvents::default()));
    };
    let text = rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES)
        .with_context(|| format!("cannot read the keys file {}", path.display()))?;
    let events = rewardlab::tui::parse_keys(&text)
        .map_err(|e| anyhow::anyhow!("keys file {}: {e}", path.display()))?;
    Ok(Box::new(ScriptEvents::new(events)))
}

/// Colour and the character set, from the flags and what the terminal says of itself.
fn theme(args: &RunArgs) -> Theme {
    let env = |k: &str| std::env::var(k).ok();
    let color = if args.headless {
        // No terminal to ask: colour unless NO_COLOR (key scripts check both themes).
        env("NO_COLOR").is_none_or(|v| v.is_empty())
    } else {
        rewardlab::tui::colour(
            env("TERM").as_deref(),
            env("COLORTERM").as_deref(),
            env("NO_COLOR").as_deref(),
        )
    };
    let ascii = args.ascii
        || (!args.unicode && !args.headless && rewardlab::tui::ascii_only(env("TERM").as_deref()));
    Theme { color, ascii }
}

/// Removes the sessions folder this run made, if nothing is in it: a run refused before any
/// session (no terminal, a refused ID) leaves no empty folder behind. A folder with anything in
/// it (an audit log line, another run's record) stays.
fn remove_if_empty(made: bool, folder: &std::path::Path) {
    if made {
        let _ = std::fs::remove_dir(folder);
    }
}

/// Who runs this program, for the audit log: the account and remote address sshd set (sshd sets
/// `SSH_CONNECTION` after any variable the client sent, and takes only those `AcceptEnv` names;
/// the user ID comes from the kernel whatever `USER` says). Where `USER` is unset (cron, a
/// service, `env -i`), the account is the user ID's own name in the system's user database.
pub(crate) fn origin() -> rewardlab::study::Origin {
    let uid = rustix::process::getuid().as_raw();
    let account = std::env::var("USER")
        .ok()
        .filter(|u| !u.is_empty())
        .or_else(|| uzers::get_user_by_uid(uid).map(|u| u.name().to_string_lossy().into_owned()));
    rewardlab::study::Origin::new(
        account.as_deref(),
        std::env::var("SSH_CONNECTION").ok().as_deref(),
        uid,
        std::process::id(),
    )
}

/// The last lines: what failed, if a save did, and then what is on disk, read back from it. On
/// the participant's own terminal (`participant_facing`) the record's details (group, path,
/// counts) are not shown, since nothing may tell a participant their group: they are thanked and
/// told their answers are saved, as read back from the disk.
pub(crate) fn report(ctx: &Context, model: &Model, exit: &Exit, participant_facing: bool) {
    if let Some(e) = ctx.audit_error().filter(|_| !participant_facing) {
        note!("rewardlab: {}", printable(e));
    }
    let Some(session) = model.session() else {
        return;
    };
    let id = &session.record().participant;
    let path = ctx.store().path(id);
    if let Some(e) = model.save_failure() {
        note!(
            "rewardlab: saving failed: {}; the session stopped there and nothing after it was kept",
            printable(e)
        );
    }
    let on_disk = ctx.store().load(id).ok().flatten();
    let declined = on_disk
        .as_ref()
        .is_some_and(|r| r.status == RecordStatus::Declined);
    // The code a panel asks for is printed as the last screen showed it, to copy.
    let code = on_disk
        .as_ref()
        .filter(|r| r.status == RecordStatus::Complete)
        .and_then(|r| r.completion_code.as_deref());
    if participant_facing {
        // In the session's own words, as every screen before them was.
        let w = model.words();
        let saved = model.save_failure().is_none() && on_disk.is_some();
        if declined {
            note!("rewardlab: {}", printable(w.get(Word::ExitDeclined)));
        } else if saved {
            note!("rewardlab: {}", printable(w.get(Word::ExitSaved)));
            if let Some(code) = code {
                let line = w.fill(Word::ExitCode, &[("code", &printable(code))]);
                note!("rewardlab: {}", printable(&line));
            }
        } else {
            note!("rewardlab: {}", printable(w.get(Word::ExitNotSaved)));
        }
        return;
    }
    let why = match exit {
        Exit::Signal => " (stopped by a signal)",
        Exit::TerminalGone => " (the terminal went away)",
        _ => "",
    };
    match ctx.store().load(id) {
        Ok(Some(r)) if r.status == RecordStatus::Declined => note!(
            "rewardlab: participant {id} declined consent; the record keeps only that, in {}{why}",
            path.display()
        ),
        Ok(Some(r)) => {
            if let Some(code) = code {
                note!(
                    "rewardlab: participant {id}: completion code {}",
                    printable(code)
                );
            }
            let done = r.phases.iter().filter(|p| p.result.is_some()).count();
            let (answered, pairs) = r.answers();
            note!(
                "rewardlab: participant {id} ({}): {done} of {} parts done, {answered} of {pairs} answers saved in {}{why}",
                r.group.map_or("not allocated yet".into(), |g| format!(
                    "{} group",
                    g.name()
                )),
                r.phases.len(),
                path.display()
            );
        }
        Ok(None) => note!(
            "rewardlab: participant {id}: nothing is saved ({} does not exist){why}",
            path.display()
        ),
        Err(e) => note!(
            "rewardlab: participant {id}: the record on disk cannot be read back: {}{why}",
            printable(&e.to_string())
        ),
    }
}

/// The simulated robot, or the arm connected, powered and checked for reach before anyone
/// starts.
pub(crate) fn make_robot(
    choice: &RobotChoice,
    calibration: &CalibrationArgs,
) -> anyhow::Result<Box<dyn Robot>> {
    let RobotChoice::Uarm(port) = choice else {
        return Ok(Box::new(SimRobot));
    };
    let calibration = calibration.build()?;
    let link = open_port(port)?;
    let mut arm = Uarm::connect(link, port, calibration, Timeouts::default())?;
    arm.check_reach()?;
    Ok(Box::new(arm))
}
