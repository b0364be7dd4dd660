//! `rewardlab monitor DIR...` (the live view on a terminal) and `rewardlab status DIR...` (the
//! same once, as text or JSON): what the experimenter sees of a running study. Both only read
//! the folders; the monitor follows their changes with the system's file watcher (inotify),
//! polling once a second where that is not available.

use super::Status;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use rewardlab::analysis::{Site, flow, flow_text};
use rewardlab::monitor::{Roster, Watched, ascii, body_rows, render, text};
use rewardlab::printable;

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
}

impl WatchArgs {
    fn open(&self) -> anyhow::Result<Watched> {
        let sites = super::analyze::sites(&self.dirs, &[], &self.sites)?;
        Ok(Watched::open(&sites, self.idle * 60_000)?)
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
    let w = args.open()?;
    let roster = w.roster(rewardlab::tui::now_ms());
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
        for why in &roster.unreadable {
            note!("rewardlab status: {}", printable(why));
        }
    }
    Ok(Status::Done)
}

/// Watches every site's folder; each changed file's name comes down `tx` with its site.
fn watch(
    w: &Watched,
    tx: mpsc::Sender<(usize, String)>,
) -> anyhow::Result<Vec<Box<dyn notify::Watcher>>> {
    use notify::{RecursiveMode, Watcher as _};
    let mut watchers: Vec<Box<dyn notify::Watcher>> = Vec::new();
    for i in 0..w.len() {
        let tx = tx.clone();
        let handler = move |event: notify::Result<notify::Event>| {
            if let Ok(event) = event {
                for path in event.paths {
                    if let Some(name) = path.file_name().and_then(|n| n.to_str()) {
                        let _ = tx.send((i, name.to_string()));
                    }
                }
            }
        };
        let dir = w.dir(i).to_path_buf();
        if let Ok(mut native) = notify::recommended_watcher(handler.clone())
            && native.watch(&dir, RecursiveMode::NonRecursive).is_ok()
        {
            watchers.push(Box::new(native));
            continue;
        }
        // No inotify (its limits reached, a network file system): poll once a second.
        let mut poller = notify::PollWatcher::new(
            handler,
            notify::Config::default().with_poll_interval(Duration::from_secs(1)),
        )?;
        poller
            .watch(&dir, RecursiveMode::NonRecursive)
            .with_context(|| format!("cannot watch {}", dir.display()))?;
        watchers.push(Box::new(poller));
    }
    Ok(watchers)
}

/// `rewardlab monitor`.
pub(crate) fn monitor(args: &WatchArgs) -> anyhow::Result<Status> {
    let mut w = args.open()?;
    let (tx, rx) = mpsc::channel();
    let _watchers = watch(&w, tx)?;
    let stop = super::terminal::stop_on_signals()?;
    super::terminal::watchdog(Arc::clone(&stop), false);
    super::terminal::quiet_panic_hook();
    let mut terminal = super::terminal::open_terminal()
        .context("cannot open the terminal: the monitor needs one of at least 80×24 (over SSH, `ssh -t`); `rewardlab status` prints the same once")?;
    let ascii_only =
        args.ascii || rewardlab::tui::ascii_only(std::env::var("TERM").ok().as_deref());
    let result = watch_loop(&mut terminal, &mut w, &rx, &stop, ascii_only);
    super::terminal::restore();
    result.map(|()| Status::Done)
}

fn watch_loop<B: ratatui::backend::Backend>(
    terminal: &mut ratatui::Terminal<B>,
    w: &mut Watched,
    rx: &mpsc::Receiver<(usize, String)>,
    stop: &AtomicBool,
    ascii_only: bool,
) -> anyhow::Result<()>
where
    B::Error: Send + Sync + 'static,
{
    let mut scroll = 0usize;
    let mut roster: Option<Roster> = None;
    let mut drawn = Instant::now();
    while !stop.load(Ordering::Relaxed) {
        // Every change waiting is read before the next frame; the times move once a second.
        let mut changed = false;
        while let Ok((i, name)) = rx.try_recv() {
            w.changed(i, &name);
            changed = true;
        }
        if changed || roster.is_none() || drawn.elapsed() >= Duration::from_secs(1) {
            let r = w.roster(rewardlab::tui::now_ms());
            let height = terminal.size().map_or(24, |s| s.height);
            scroll = scroll.min(r.rows.len().saturating_sub(body_rows(&r, height)));
            terminal.draw(|f| render(f, &r, scroll, ascii_only))?;
            roster = Some(r);
            drawn = Instant::now();
        }
        if !event::poll(Duration::from_millis(100))? {
            continue;
        }
        let Event::Key(key) = event::read()? else {
            // A resize: drawn again at once.
            roster = None;
            continue;
        };
        if key.kind == KeyEventKind::Release {
            continue;
        }
        let page = roster.as_ref().map_or(10, |r| {
            body_rows(r, terminal.size().map_or(24, |s| s.height)).max(1)
        });
        match key.code {
            KeyCode::Char('q') | KeyCode::Esc => return Ok(()),
            KeyCode::Char('c') if key.modifiers.contains(KeyModifiers::CONTROL) => return Ok(()),
            KeyCode::Down => scroll += 1,
            KeyCode::Up => scroll = scroll.saturating_sub(1),
            KeyCode::PageDown => scroll += page,
            KeyCode::PageUp => scroll = scroll.saturating_sub(page),
            KeyCode::Home => scroll = 0,
            _ => continue,
        }
        roster = None;
    }
    Ok(())
}
