//! `rewardlab monitor DIR...` (the live view on a terminal) and `rewardlab status DIR...` (the
//! same once, as text or JSON): what the experimenter sees of a running study. Both only read
//! the folders; the monitor follows their changes with the system's file watcher (inotify), or
//! by polling once a second where that is not available or `--poll` asks for it.

use super::Status;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use ratatui::crossterm::event::Event;
use rewardlab::analysis::{Site, flow, flow_text};
use rewardlab::monitor::{
    Changes, Follower, View, Watched, act_for, ascii, clamp_scroll, matters, render, text, update,
};
use rewardlab::printable;
use rewardlab::tui::{Events, TerminalEvents};

#[derive(Debug, Args)]
pub(crate) struct WatchArgs {
    /// The sessions folders, a site each (default: sessions).
    pub(crate) dirs: Vec<PathBuf>,
    /// A site with a name of its own: NAME=DIR (may be repeated).
    #[arg(long = "site", value_name = "NAME=DIR", value_parser = super::analyze::parse_site)]
    pub(crate) sites: Vec<Site>,
    /// Flag a running participant idle after this many minutes without a key.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1440))]
    pub(crate) idle: u64,
    /// `status`: print JSON (the rows, the balance and the flow) instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// ASCII only (no Unicode symbols); chosen by itself on a VT100 or the Linux console.
    #[arg(long)]
    pub(crate) ascii: bool,
    /// `monitor`: look at the folders once a second instead of using the system's file watcher
    /// (a network file system, where the watcher does not see other machines' changes).
    #[arg(long)]
    pub(crate) poll: bool,
}

impl WatchArgs {
    fn sites(&self) -> anyhow::Result<Vec<Site>> {
        super::analyze::sites(&self.dirs, &[], &self.sites)
    }
}

/// The flows of the protocols in the folders, "analysed" meaning finished and neither withdrawn
/// nor excluded (`analyze` says which of those its table counts).
fn flows(w: &Watched, unreadable: usize) -> Vec<rewardlab::analysis::Flow> {
    let mut protocols: Vec<&str> = w.summaries().map(|s| s.protocol.as_str()).collect();
    protocols.sort_unstable();
    protocols.dedup();
    protocols
        .into_iter()
        .map(|p| {
            let analysed = w
                .summaries()
                .filter(|s| s.protocol == p && !s.pilot)
                .filter(|s| s.status == rewardlab::study::Status::Complete)
                .filter(|s| s.withdrawn.is_none() && s.excluded.is_none())
                .filter_map(|s| s.group);
            let mut f = flow(p, w.summaries(), analysed, false, unreadable);
            f.add_unrecorded(w.unrecorded());
            f
        })
        .collect()
}

/// `rewardlab status`.
pub(crate) fn status(args: &WatchArgs) -> anyhow::Result<Status> {
    let mut w = Watched::open(&args.sites()?, args.idle * 60_000)?;
    let roster = w.roster(rewardlab::tui::now_ms()).clone();
    let flows = flows(&w, roster.unreadable.len());
    if args.json {
        let json = serde_json::json!({ "roster": roster, "flows": flows });
        outln!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        let plain = |s: String| if args.ascii { ascii(&s) } else { s };
        out!("{}", printable(&plain(text(&roster))));
        for f in &flows {
            out!("\n{}", printable(&plain(flow_text(f))));
        }
        for why in roster.unreadable.iter().chain(&roster.disagreements) {
            note!("rewardlab status: {}", printable(why));
        }
    }
    Ok(Status::Done)
}

/// `rewardlab monitor`.
pub(crate) fn monitor(args: &WatchArgs) -> anyhow::Result<Status> {
    let sites = args.sites()?;
    // Followed before the first read, so that no change in between is missed.
    let dirs: Vec<PathBuf> = sites.iter().map(|s| s.dir.clone()).collect();
    let follower = Follower::start(&dirs, matters, args.poll)
        .context("cannot follow the sessions folders' changes")?;
    let mut w = Watched::open(&sites, args.idle * 60_000)?;
    let stop = super::terminal::stop_on_signals()?;
    // The monitor's wait never hands a hung-up terminal to crossterm (`TerminalEvents`), so
    // nothing spins after a hang-up, and a slower watchdog costs nothing but its 50 wakeups a
    // second, which were a third of the monitor's idle work.
    super::terminal::watchdog(Arc::clone(&stop), false, Duration::from_millis(250));
    super::terminal::quiet_panic_hook();
    let mut terminal = super::terminal::open_terminal()
        .context("cannot open the terminal: the monitor needs one of at least 80×24 (over SSH, `ssh -t`); `rewardlab status` prints the same once")?;
    let ascii_only =
        args.ascii || rewardlab::tui::ascii_only(std::env::var("TERM").ok().as_deref());
    let result = watch_loop(&mut terminal, &mut w, &follower, &stop, ascii_only);
    super::terminal::restore();
    result.map(|()| Status::Done)
}

/// The longest the loop waits for a key before it looks at the folders' changes and the stop
/// flag (a signal is seen within this), and the most it spends reading changed files before it
/// draws: a burst of changes (a whole simulated cohort written into the folder) is read across
/// frames, and a frame is drawn at least every second whatever arrives.
const WAIT: Duration = Duration::from_millis(100);
const READ_BUDGET: Duration = Duration::from_millis(250);
const TICK: Duration = Duration::from_secs(1);

fn watch_loop<B: ratatui::backend::Backend>(
    terminal: &mut ratatui::Terminal<B>,
    w: &mut Watched,
    follower: &Follower,
    stop: &AtomicBool,
    ascii_only: bool,
) -> anyhow::Result<()>
where
    B::Error: Send + Sync + 'static,
{
    let mut keys = TerminalEvents::default();
    let mut view = View::default();
    let mut pending = Changes::default();
    let mut redraw = true;
    let mut drawn = Instant::now();
    let height = |t: &ratatui::Terminal<B>| t.size().map_or(24, |s| s.height);
    while !stop.load(Ordering::Relaxed) {
        // Changes are read within a budget, coalesced by file: the rest wait for the next turn.
        follower.gather(&mut pending, READ_BUDGET);
        let changed = !pending.is_empty();
        let until = Instant::now() + READ_BUDGET;
        while Instant::now() < until
            && let Some(c) = pending.pop()
        {
            w.apply(&c);
        }
        if changed || redraw || drawn.elapsed() >= TICK {
            let height = height(terminal);
            let r = w.roster(rewardlab::tui::now_ms());
            clamp_scroll(&mut view, r, height);
            terminal.draw(|f| render(f, r, &view, ascii_only))?;
            redraw = false;
            drawn = Instant::now();
        }
        // Changes still waiting: look again at once, keys first.
        let wait = if pending.is_empty() {
            WAIT.min(TICK.saturating_sub(drawn.elapsed()))
        } else {
            Duration::ZERO
        };
        let Some(event) = keys.next(wait)? else {
            continue;
        };
        let Event::Key(key) = event else {
            // A resize: drawn again at once.
            redraw = true;
            continue;
        };
        let (Some(act), Some(r)) = (act_for(&key), w.last()) else {
            continue;
        };
        if !update(&mut view, act, r, height(terminal)) {
            return Ok(());
        }
        redraw = true;
    }
    Ok(())
}
