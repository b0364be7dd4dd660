//! The sessions folders' changes as the monitor needs them: the names of the files that change
//! a row, each once however often it changed, from the system's file watcher (inotify, through
//! `notify`) or, where that is not available or not asked for, from a look at the folders'
//! listings once a second. Opening and reading a file is no change, so the monitor's own reads
//! can never feed it (`docs/monitor.md`).

use std::collections::{HashMap, HashSet, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::time::{Duration, Instant};

use notify::event::{AccessKind, AccessMode, ModifyKind};
use notify::{EventKind, RecursiveMode, Watcher as _};

use crate::folder::{Folder, Stamp};

/// What changed in site `site`'s folder.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Change {
    /// The file `name` changed, appeared or went.
    File {
        /// The site, by its place in the list.
        site: usize,
        /// The file's name in the folder.
        name: String,
    },
    /// Changes were lost (the watcher's queue overflowed): everything is read again.
    Everything {
        /// The site.
        site: usize,
    },
}

/// Changes waiting to be read, each once, in the order they first came.
#[derive(Debug, Default)]
pub struct Changes {
    order: VecDeque<Change>,
    waiting: HashSet<Change>,
}

impl Changes {
    /// Adds `c` unless it is waiting already.
    pub fn push(&mut self, c: Change) {
        if self.waiting.insert(c.clone()) {
            self.order.push_back(c);
        }
    }

    /// The oldest change waiting.
    pub fn pop(&mut self) -> Option<Change> {
        let c = self.order.pop_front()?;
        self.waiting.remove(&c);
        Some(c)
    }

    /// How many are waiting.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }
}

/// How the folders are followed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    /// The system's file watcher names each change as it happens.
    Watched,
    /// The folders' listings are looked at every period: each file's size, modification time
    /// and inode, read only when one of them moved.
    Polled(Duration),
}

/// The folders followed: their changes come through [`Follower::gather`].
pub struct Follower {
    rx: Receiver<Change>,
    /// Kept for as long as the folders are followed.
    _watchers: Vec<notify::INotifyWatcher>,
    how: How,
}

impl std::fmt::Debug for Follower {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Follower").field("how", &self.how).finish()
    }
}

/// Whether an event can change what a file says. Opening, reading and closing a file unwritten
/// cannot (inotify reports them, and every read the monitor makes is one); nor can a change of
/// permissions or times alone.
fn changes_content(kind: &EventKind) -> bool {
    match kind {
        EventKind::Access(AccessKind::Close(AccessMode::Write)) => true,
        EventKind::Access(_) => false,
        EventKind::Modify(ModifyKind::Metadata(_)) => false,
        _ => true,
    }
}

/// How often the folders are looked at where they are polled.
pub const POLL_PERIOD: Duration = Duration::from_secs(1);

impl Follower {
    /// Starts following the folders `dirs` (sites, in order), keeping only the names for which
    /// `matters` holds: with the system's file watcher, or by polling when `poll` is set or the
    /// watcher cannot be had (its limits reached). Start it before the folders are first read,
    /// so that no change between that read and the first event is missed.
    pub fn start(
        dirs: &[PathBuf],
        matters: fn(&str) -> bool,
        poll: bool,
    ) -> std::io::Result<Follower> {
        let (tx, rx) = mpsc::channel();
        if !poll && let Some(watchers) = watch(dirs, matters, &tx) {
            return Ok(Follower {
                rx,
                _watchers: watchers,
                how: How::Watched,
            });
        }
        let folders = dirs
            .iter()
            .map(|d| Folder::open(d).map_err(|e| std::io::Error::other(e.to_string())))
            .collect::<std::io::Result<Vec<_>>>()?;
        let seen: Vec<HashMap<String, Stamp>> =
            folders.iter().map(|f| stamps(f, matters)).collect();
        std::thread::Builder::new()
            .name("poll".into())
            .spawn(move || poll_loop(&folders, seen, matters, &tx))?;
        Ok(Follower {
            rx,
            _watchers: Vec::new(),
            how: How::Polled(POLL_PERIOD),
        })
    }

    /// How the folders are followed.
    pub fn how(&self) -> How {
        self.how
    }

    /// Moves every change that has come into `pending`, spending at most `budget` on it.
    pub fn gather(&self, pending: &mut Changes, budget: Duration) {
        let until = Instant::now() + budget;
        while Instant::now() < until {
            match self.rx.try_recv() {
                Ok(c) => pending.push(c),
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return,
            }
        }
    }
}

/// inotify on every folder, or `None` where it cannot be had for one of them.
fn watch(
    dirs: &[PathBuf],
    matters: fn(&str) -> bool,
    tx: &Sender<Change>,
) -> Option<Vec<notify::INotifyWatcher>> {
    let mut watchers = Vec::new();
    for (site, dir) in dirs.iter().enumerate() {
        let tx = tx.clone();
        let handler = move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            if event.need_rescan() {
                let _ = tx.send(Change::Everything { site });
                return;
            }
            if !changes_content(&event.kind) {
                return;
            }
            for name in event.paths.iter().filter_map(|p| file_name(p)) {
                if matters(name) {
                    let _ = tx.send(Change::File {
                        site,
                        name: name.to_string(),
                    });
                }
            }
        };
        let mut w = notify::INotifyWatcher::new(handler, notify::Config::default()).ok()?;
        w.watch(dir, RecursiveMode::NonRecursive).ok()?;
        watchers.push(w);
    }
    Some(watchers)
}

fn file_name(p: &Path) -> Option<&str> {
    p.file_name().and_then(|n| n.to_str())
}

/// The stamps of the names that matter in a folder.
fn stamps(f: &Folder, matters: fn(&str) -> bool) -> HashMap<String, Stamp> {
    f.names()
        .unwrap_or_default()
        .into_iter()
        .filter(|n| matters(n))
        .filter_map(|n| f.stamp(&n).map(|s| (n, s)))
        .collect()
}

/// Looks at the folders every [`POLL_PERIOD`] and sends the names whose stamp moved, appeared or
/// went; ends when the monitor no longer listens. notify's own poller is not used: it compares
/// modification times in whole seconds (a live report replaced twice in a second would be
/// missed) or else reads every file every time.
fn poll_loop(
    folders: &[Folder],
    mut seen: Vec<HashMap<String, Stamp>>,
    matters: fn(&str) -> bool,
    tx: &Sender<Change>,
) {
    loop {
        std::thread::sleep(POLL_PERIOD);
        for (site, f) in folders.iter().enumerate() {
            let now = stamps(f, matters);
            let moved = now.iter().filter(|(n, s)| seen[site].get(*n) != Some(s));
            let gone = seen[site].keys().filter(|n| !now.contains_key(*n));
            for name in moved.map(|(n, _)| n).chain(gone) {
                let change = Change::File {
                    site,
                    name: name.clone(),
                };
                if tx.send(change).is_err() {
                    return;
                }
            }
            seen[site] = now;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use notify::event::{CreateKind, DataChange, MetadataKind, RenameMode};

    #[test]
    fn reading_a_file_is_no_change_and_writing_one_is() {
        let open = EventKind::Access(AccessKind::Open(AccessMode::Any));
        let read_closed = EventKind::Access(AccessKind::Close(AccessMode::Read));
        let chmod = EventKind::Modify(ModifyKind::Metadata(MetadataKind::Permissions));
        assert!(![open, read_closed, chmod].iter().any(changes_content));
        let written = EventKind::Access(AccessKind::Close(AccessMode::Write));
        let data = EventKind::Modify(ModifyKind::Data(DataChange::Any));
        let renamed = EventKind::Modify(ModifyKind::Name(RenameMode::To));
        let created = EventKind::Create(CreateKind::File);
        let removed = EventKind::Remove(notify::event::RemoveKind::File);
        assert!(
            [written, data, renamed, created, removed]
                .iter()
                .all(changes_content)
        );
    }

    #[test]
    fn a_change_waits_once_however_often_it_came() {
        let mut p = Changes::default();
        let a = Change::File {
            site: 0,
            name: "a.json".into(),
        };
        let b = Change::Everything { site: 1 };
        for c in [&a, &b, &a, &a, &b] {
            p.push(c.clone());
        }
        assert_eq!(p.len(), 2);
        assert_eq!(
            (p.pop(), p.pop(), p.pop()),
            (Some(a.clone()), Some(b), None)
        );
        // Once read, the next change of the same file waits again.
        p.push(a.clone());
        assert_eq!(p.pop(), Some(a));
    }

    #[test]
    fn the_poller_names_a_file_replaced_within_the_same_second() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.live"), "1").unwrap();
        let f =
            Follower::start(&[dir.path().to_path_buf()], |n| n.ends_with(".live"), true).unwrap();
        assert_eq!(f.how(), How::Polled(POLL_PERIOD));
        // Replaced by a rename, as a live report is: a new inode, the same size, maybe the
        // same second.
        std::fs::write(dir.path().join("a.live.tmp"), "2").unwrap();
        std::fs::rename(dir.path().join("a.live.tmp"), dir.path().join("a.live")).unwrap();
        std::fs::write(dir.path().join("ignored.txt"), "x").unwrap();
        let mut p = Changes::default();
        let deadline = Instant::now() + Duration::from_secs(30);
        while p.is_empty() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(50));
            f.gather(&mut p, Duration::from_millis(20));
        }
        assert_eq!(
            p.pop(),
            Some(Change::File {
                site: 0,
                name: "a.live".into()
            })
        );
        assert!(p.is_empty());
    }
}
