//! The sessions folders as the monitor sees them: every record summarised once, then only the
//! files that change re-read (a record, a live report, the allocation log, a lock file), as the
//! file watcher or the poller names them. Only reads; takes no lock (`docs/monitor.md`).

use std::collections::HashMap;
use std::path::Path;

use super::roster::{self, Roster, Seen};
use crate::analysis::{NotAFolder, Site, Summary};
use crate::folder::Folder;
use crate::study::{ALLOCATION_LOG, Allocation, AllocationLog, Live, Store, live_id, validate_id};

/// The file `(major, minor, inode)` of a lock, as the kernel's lock table names it.
type LockKey = (u32, u32, u64);

/// What the monitor knows of one folder.
#[derive(Debug)]
struct SiteState {
    name: String,
    store: Store,
    /// Lower-case ID to the record's summary, or why it cannot be read.
    records: HashMap<String, Result<Summary, String>>,
    lives: HashMap<String, Live>,
    locks: HashMap<String, LockKey>,
    log: Option<AllocationLog>,
    /// The log's positions by lower-case ID, made when the log is read (the rows are worked
    /// out every second).
    allocated: HashMap<String, Allocation>,
    /// Why the allocation log cannot be read, when it cannot.
    log_error: Option<String>,
}

/// Every folder watched.
#[derive(Debug)]
pub struct Watched {
    sites: Vec<SiteState>,
    /// Idle after this long without a key, ms.
    pub idle_ms: u64,
}

/// What a changed file name is to the monitor.
enum Kind<'a> {
    Record(&'a str),
    Live(&'a str),
    Lock(&'a str),
    Log,
}

fn kind(name: &str) -> Option<Kind<'_>> {
    if name == ALLOCATION_LOG {
        return Some(Kind::Log);
    }
    if let Some(id) = live_id(name) {
        return validate_id(id).is_ok().then_some(Kind::Live(id));
    }
    if let Some(id) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".lock")) {
        return validate_id(id).is_ok().then_some(Kind::Lock(id));
    }
    let id = name.strip_suffix(".json")?;
    validate_id(id).is_ok().then_some(Kind::Record(id))
}

impl Watched {
    /// Reads every folder once: its records (in parallel), live reports, lock files and log.
    pub fn open(sites: &[Site], idle_ms: u64) -> Result<Watched, NotAFolder> {
        let mut states = Vec::new();
        for site in sites {
            let folder = Folder::open(&site.dir).map_err(|cause| NotAFolder {
                path: site.dir.clone(),
                cause,
            })?;
            let mut state = SiteState {
                name: site.name.clone(),
                store: Store::from_folder(folder.clone()),
                records: HashMap::new(),
                lives: HashMap::new(),
                locks: HashMap::new(),
                log: None,
                allocated: HashMap::new(),
                log_error: None,
            };
            let files = state.store.record_files();
            let name = site.name.clone();
            let read = crate::parallel::map(&files, |_, f| {
                (f.id.to_ascii_lowercase(), summary(f.read(), &name))
            });
            state.records.extend(read);
            for n in folder.names().unwrap_or_default() {
                if !matches!(kind(&n), Some(Kind::Record(_)) | None) {
                    state.changed(&n);
                }
            }
            states.push(state);
        }
        Ok(Watched {
            sites: states,
            idle_ms,
        })
    }

    /// The folder of site `i`.
    pub fn dir(&self, i: usize) -> &Path {
        self.sites[i].store.dir()
    }

    /// How many sites.
    pub fn len(&self) -> usize {
        self.sites.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.sites.is_empty()
    }

    /// File `name` of site `i` changed (or appeared, or went): read it again.
    pub fn changed(&mut self, i: usize, name: &str) {
        if let Some(s) = self.sites.get_mut(i) {
            s.changed(name);
        }
    }

    /// Every readable record's summary, site by site.
    pub fn summaries(&self) -> impl Iterator<Item = &Summary> {
        self.sites
            .iter()
            .flat_map(|s| s.records.values().filter_map(|r| r.as_ref().ok()))
    }

    /// Positions of the sites' allocation logs whose participant has no record in that site,
    /// in the logs' order.
    pub fn unrecorded(&self) -> impl Iterator<Item = &Allocation> {
        self.sites.iter().flat_map(|s| {
            let has_record = |id: &str| s.records.contains_key(id);
            s.log.iter().flat_map(move |l| l.unrecorded(has_record))
        })
    }

    /// The view now, with the lock table read once.
    pub fn roster(&self, now_ms: u64) -> Roster {
        let table = crate::lock_holder::table();
        let mut rows = Vec::new();
        let mut unreadable = Vec::new();
        let mut balance = Vec::new();
        for s in &self.sites {
            let mut ids: Vec<&String> = s
                .records
                .keys()
                .chain(s.lives.keys())
                .chain(s.allocated.keys())
                .collect();
            ids.sort();
            ids.dedup();
            for id in ids {
                let record = s.records.get(id);
                if let Some(Err(why)) = record {
                    unreadable.push(crate::text::printable(why).into_owned());
                }
                let summary = record.and_then(|r| r.as_ref().ok());
                let seen = Seen {
                    summary,
                    live: s.lives.get(id),
                    holder: s.locks.get(id).and_then(|k| table.get(k)).copied(),
                    allocation: s.allocated.get(id),
                };
                rows.push(roster::row(&s.name, &seen, now_ms, self.idle_ms));
            }
            if let Some(log) = &s.log {
                balance.extend(roster::balance(log));
            }
            unreadable.extend(
                s.log_error
                    .iter()
                    .map(|e| crate::text::printable(e).into_owned()),
            );
        }
        roster::sort(&mut rows);
        Roster {
            now_ms,
            sites: self.sites.iter().map(|s| s.name.clone()).collect(),
            rows,
            balance,
            unreadable,
        }
    }
}

impl SiteState {
    fn changed(&mut self, name: &str) {
        match kind(name) {
            Some(Kind::Record(id)) => {
                let key = id.to_ascii_lowercase();
                if self.store.has_record(id) {
                    let read = self.store.load(id).and_then(|r| {
                        r.ok_or_else(|| crate::study::StoreError::NoRecord(id.to_string()))
                    });
                    self.records.insert(key, summary(read, &self.name));
                } else {
                    self.records.remove(&key);
                }
            }
            Some(Kind::Live(id)) => match self.store.read_live(id) {
                Some(live) => {
                    self.lives.insert(id.to_string(), live);
                }
                None => {
                    self.lives.remove(id);
                }
            },
            Some(Kind::Lock(id)) => match self.store.lock_key(id) {
                Some(k) => {
                    self.locks.insert(id.to_string(), k);
                }
                None => {
                    self.locks.remove(id);
                }
            },
            Some(Kind::Log) => {
                (self.log, self.log_error) = match self.store.allocation_log() {
                    Ok(log) => (log, None),
                    Err(e) => (None, Some(e.to_string())),
                };
                self.allocated = self
                    .log
                    .iter()
                    .flat_map(|l| l.allocations())
                    .map(|a| (a.participant.to_ascii_lowercase(), a.clone()))
                    .collect();
            }
            None => {}
        }
    }
}

fn summary(
    read: Result<crate::study::Record, crate::study::StoreError>,
    site: &str,
) -> Result<Summary, String> {
    read.map(|r| Summary::of(&r, site))
        .map_err(|e| e.to_string())
}
