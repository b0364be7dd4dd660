//! The participant's real terminal around the loop: opened (raw mode, the alternate screen, a
//! bounded drawing area) before the participant, restored on every way out (return, error,
//! panic), and watched so that a hang-up or a signal always ends the program.

use std::io;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::Context as _;
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::{event, execute};
use rewardlab::tui::{self as app, Bounded, Context, Events, Exit, Model};

/// Runs on the real terminal, which is restored on every way out: return, error, or panic
/// (ratatui's panic hook). The terminal is opened before the participant, so that a run without
/// one creates no record.
pub(crate) fn interactive(
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
    participant: Option<&str>,
) -> anyhow::Result<Exit> {
    watchdog(Arc::clone(ctx.stop()), true, WATCH_PERIOD);
    quiet_panic_hook();
    let mut terminal = open_terminal().context(
        "cannot open the terminal: the study's screen needs one, UTF-8 and at least 80×24 (over SSH, connect with `ssh -t`, not `ssh -T`), or play a key script with --keys FILE --headless",
    )?;
    if let Some(id) = participant
        && let Err(e) = app::open_given(ctx, id, model)
    {
        restore();
        return Err(e.into());
    }
    // Mouse reporting is optional: a terminal without it still works with the keys. Bracketed
    // paste is asked for on the ID screen only (`TerminalEvents::want_pastes` says why).
    let _ = execute!(io::stdout(), event::EnableMouseCapture);
    let result = app::run(&mut terminal, events, ctx, model);
    let _ = execute!(
        io::stdout(),
        event::DisableMouseCapture,
        event::DisableBracketedPaste
    );
    restore();
    match result {
        // A draw or a read that fails because the terminal hung up is the participant's
        // connection ending, not an error of the program: every confirmed answer is saved.
        Err(_) if ratatui::crossterm::terminal::window_size().is_err() => Ok(Exit::TerminalGone),
        other => Ok(other?),
    }
}

/// The participant's terminal: raw mode, the alternate screen, and a drawing area bounded
/// whatever size the terminal claims (`tui::bounded`). `restore` undoes it.
pub(crate) fn open_terminal() -> io::Result<Terminal<Bounded<CrosstermBackend<io::Stdout>>>> {
    ratatui::crossterm::terminal::enable_raw_mode()?;
    let opened = execute!(
        io::stdout(),
        ratatui::crossterm::terminal::EnterAlternateScreen
    )
    .and_then(|()| Terminal::new(Bounded::new(CrosstermBackend::new(io::stdout()))));
    if opened.is_err() {
        restore();
    }
    opened
}

/// Restores the terminal if it can. ratatui's own `restore` reports a failure with `eprintln!`,
/// which panics when stderr is the terminal that went away (a dropped SSH connection), and a
/// panic there, inside the panic hook, aborts the program.
pub(crate) fn restore() {
    let _ = ratatui::try_restore();
}

/// Replaces ratatui's panic hook (which calls its panicking `restore`) with one that restores
/// the terminal and reports the panic without ever panicking itself.
pub(crate) fn quiet_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        // Only the main thread's panic ends the program. Another thread's (the robot's
        // driver) becomes a fault on the screen and in the record, and the screen stays.
        if std::thread::current().name() != Some("main") {
            return;
        }
        restore();
        use std::io::Write as _;
        let _ = writeln!(io::stderr(), "rewardlab: internal error: {info}");
    }));
}

/// Makes sure a signal or a hang-up ends the program. The loop notices a signal within half a
/// second and leaves cleanly; but when the terminal has gone away (a dropped SSH connection),
/// the loop waits on, and draws to, a terminal that is no more (crossterm's own reader, left to
/// itself, spun on its end of file: a full core spent). So this thread asks the terminal every
/// `period` whether it is still there
/// and ends the program the first time it is not: before a signal, and during the grace after
/// one (sshd sends SIGHUP just before it closes the terminal). After a signal with the terminal
/// still there, the loop gets [`SIGNAL_GRACE`] to leave by itself. Every confirmed reward is
/// already on disk, and a save cut short leaves the previous whole record (the store's rename
/// protocol).
pub(crate) fn watchdog(stop: Arc<AtomicBool>, saves: bool, period: std::time::Duration) {
    // Asked here, before the session opens, while the terminal is surely there.
    let mut answered = ratatui::crossterm::terminal::window_size().is_ok();
    std::thread::spawn(move || {
        // A hung-up terminal answers every query with an error (after answering before: a
        // terminal that never tells its size is not taken for a dropped one).
        let mut gone = move || {
            let ok = ratatui::crossterm::terminal::window_size().is_ok();
            let dropped = answered && !ok;
            answered |= ok;
            dropped
        };
        let mut terminal_gone = false;
        while !stop.load(std::sync::atomic::Ordering::Relaxed) {
            std::thread::sleep(period);
            if gone() {
                terminal_gone = true;
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            }
        }
        let grace_ends = std::time::Instant::now() + SIGNAL_GRACE;
        while !terminal_gone && std::time::Instant::now() < grace_ends {
            std::thread::sleep(period);
            terminal_gone = gone();
        }
        let _ = execute!(
            io::stdout(),
            event::DisableMouseCapture,
            event::DisableBracketedPaste
        );
        restore();
        let saved = if saves {
            "; every confirmed reward is saved"
        } else {
            ""
        };
        if terminal_gone {
            note!("rewardlab: the terminal went away{saved}");
        } else {
            note!("rewardlab: stopped by a signal{saved}");
        }
        std::process::exit(0);
    });
}

/// A flag that SIGTERM, SIGHUP and SIGINT set: the loop checks it and leaves cleanly, the
/// terminal restored.
pub(crate) fn stop_on_signals() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
        signal_hook::consts::SIGINT,
        // Ctrl+\ where the terminal is not raw, or `kill -QUIT`: the terminal is restored as
        // for the others, never left in raw mode on the alternate screen.
        signal_hook::consts::SIGQUIT,
    ] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("cannot watch for signals")?;
    }
    Ok(stop)
}

/// How often the participant's watchdog asks whether the terminal is still there: how soon a
/// terminal gone without a hang-up signal ends the session. crossterm is never left to spin on
/// a hung-up terminal's end of file any more (`TerminalEvents` waits in `poll(2)` itself and
/// asks crossterm for at most a millisecond), so this need not be short: at 20 ms it was 50
/// wakeups a second, 0.4 % of a core for each idle session.
pub(crate) const WATCH_PERIOD: std::time::Duration = std::time::Duration::from_millis(100);
/// How long the loop has to leave by itself after a signal.
const SIGNAL_GRACE: std::time::Duration = std::time::Duration::from_millis(1500);
