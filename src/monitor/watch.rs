//! The sessions folders as the monitor sees them: every record summarised once, then only the
//! files that change re-read (a record, a live report, the allocation log, the audit log, a
//! lock file), as the follower names them (`follow`). Only reads; takes no lock
//! (`docs/monitor.md`).

use std::collections::HashMap;

use super::follow::Change;
use super::roster::{self, Notice, Roster, Row, Seen};
use crate::analysis::{NotAFolder, Site, Summary};
use crate::folder::Folder;
use crate::study::{
    ALLOCATION_LOG, Allocation, AllocationLog, AuditMarks, Live, Store, StoreError,
    audit::AUDIT_LOG, live_id, validate_id,
};

/// The file `(major, minor, inode)` of a lock, as the kernel's lock table names it.
type LockKey = (u32, u32, u64);

/// What the monitor knows of one folder.
#[derive(Debug)]
struct SiteState {
    name: String,
    store: Store,
    /// Lower-case ID to the record's summary, or why it cannot be read.
    records: HashMap<String, Result<Summary, StoreError>>,
    lives: HashMap<String, Live>,
    locks: HashMap<String, LockKey>,
    log: Option<AllocationLog>,
    /// The log's positions by lower-case ID, made when the log is read (the rows are worked
    /// out every second).
    allocated: HashMap<String, Allocation>,
    /// Why the allocation log cannot be read, when it cannot.
    log_error: Option<String>,
    /// The audit log's latest notices.
    notices: Vec<Notice>,
    /// Where the audit log's chain fails, and the marks it holds (held against the records).
    audit: (Option<String>, AuditMarks),
}

/// Every folder watched.
#[derive(Debug)]
pub struct Watched {
    sites: Vec<SiteState>,
    /// Idle after this long without a key, ms.
    pub idle_ms: u64,
    /// The last roster worked out.
    cache: Option<Cached>,
    /// Whether a file changed since.
    dirty: bool,
}

/// What a changed file name is to the monitor.
enum Kind<'a> {
    Record(&'a str),
    Live(&'a str),
    Lock(&'a str),
    Log,
    Audit,
}

/// Notices kept of each audit log, and shown: the latest.
const NOTICES: usize = 5;
/// Entries read from the audit log's end to find them (sessions started and resumed are
/// most of a log, and are not notices).
const AUDIT_TAIL: usize = 200;

/// Whether a file of a sessions folder changes what the monitor shows.
pub fn matters(name: &str) -> bool {
    kind(name).is_some()
}

fn kind(name: &str) -> Option<Kind<'_>> {
    if name == ALLOCATION_LOG {
        return Some(Kind::Log);
    }
    if name == AUDIT_LOG {
        return Some(Kind::Audit);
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
    /// Reads every folder once: its records (in parallel), live reports, lock files and logs.
    pub fn open(sites: &[Site], idle_ms: u64) -> Result<Watched, NotAFolder> {
        let sites = sites
            .iter()
            .map(SiteState::read)
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Watched {
            sites,
            idle_ms,
            cache: None,
            dirty: true,
        })
    }

    /// Applies a change the follower named.
    pub fn apply(&mut self, change: &Change) {
        self.dirty = true;
        match change {
            Change::File { site, name } => self.changed(*site, name),
            Change::Everything { site } => {
                if let Some(s) = self.sites.get_mut(*site) {
                    let again = SiteState::read(&Site {
                        name: s.name.clone(),
                        dir: s.store.dir().to_path_buf(),
                    });
                    if let Ok(again) = again {
                        *s = again;
                    }
                }
            }
        }
    }

    /// File `name` of site `i` changed (or appeared, or went): read it again.
    fn changed(&mut self, i: usize, name: &str) {
        self.dirty = true;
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

    /// The view now, with the lock table read once. Only the rows of sessions that have not
    /// said they ended move with the clock, and are worked out again every time; the rest only
    /// after a change in the folder or a lock changing hands.
    pub fn roster(&mut self, now_ms: u64) -> &Roster {
        let table = crate::lock_holder::table();
        let kept = self
            .cache
            .take()
            .filter(|_| !self.dirty)
            .and_then(|mut c| self.refresh(&mut c, &table, now_ms).then_some(c));
        let fresh = kept.unwrap_or_else(|| self.build(&table, now_ms));
        self.dirty = false;
        &self.cache.insert(fresh).roster
    }

    /// The roster last worked out, if any.
    pub fn last(&self) -> Option<&Roster> {
        self.cache.as_ref().map(|c| &c.roster)
    }

    /// The row of participant `id` (lower case) of site `site`.
    fn row(&self, site: usize, id: &str, table: &LockTable, now_ms: u64) -> Row {
        let s = &self.sites[site];
        let seen = Seen {
            summary: s.records.get(id).and_then(|r| r.as_ref().ok()),
            live: s.lives.get(id),
            holder: s.locks.get(id).and_then(|k| table.get(k)).copied(),
            allocation: s.allocated.get(id),
        };
        roster::row(&s.name, &seen, now_ms, self.idle_ms)
    }

    /// The holder of every participant's lock file (a study leaves one per participant who
    /// ever sat), as the lock table says now.
    fn holders(&self, table: &LockTable) -> Vec<Option<u32>> {
        self.sites
            .iter()
            .flat_map(|s| s.locks.values().map(|k| table.get(k).copied()))
            .collect()
    }

    /// Works out again the rows that move with the clock; false when a lock changed hands (the
    /// rows it touches say who holds it) or a row changed place in the order (the whole is
    /// then built again).
    fn refresh(&self, c: &mut Cached, table: &LockTable, now_ms: u64) -> bool {
        if self.holders(table) != c.holders {
            return false;
        }
        for (i, site, id) in &c.moving {
            let new = self.row(*site, id, table, now_ms);
            let old = &mut c.roster.rows[*i];
            if (new.active, new.flags.is_empty()) != (old.active, old.flags.is_empty()) {
                return false;
            }
            *old = new;
        }
        c.roster.now_ms = now_ms;
        true
    }

    fn build(&self, table: &LockTable, now_ms: u64) -> Cached {
        let mut rows = Vec::new();
        let mut keys = Vec::new();
        let mut unreadable = Vec::new();
        let mut disagreements = Vec::new();
        let mut balance = Vec::new();
        for (i, s) in self.sites.iter().enumerate() {
            let mut ids: Vec<&String> = s
                .records
                .keys()
                .chain(s.lives.keys())
                .chain(s.allocated.keys())
                .collect();
            ids.sort();
            ids.dedup();
            for id in ids {
                if let Some(Err(why)) = s.records.get(id) {
                    unreadable.push(crate::text::printable(&why.to_string()).into_owned());
                }
                rows.push(self.row(i, id, table, now_ms));
                keys.push((i, id.clone()));
            }
            disagreements.extend(s.audit.0.iter().cloned());
            for summary in s.records.values().filter_map(|r| r.as_ref().ok()) {
                disagreements.extend(s.audit.1.disagreements(&summary.marked(), s.store.dir()));
            }
            if let Some(log) = &s.log {
                balance.extend(roster::balance(log));
                let claims = s
                    .records
                    .values()
                    .filter_map(|r| r.as_ref().ok()?.claim.as_ref());
                disagreements.extend(
                    crate::study::disagreements(log, claims)
                        .iter()
                        .map(|d| d.message(s.store.dir())),
                );
            }
            unreadable.extend(
                s.log_error
                    .iter()
                    .map(|e| crate::text::printable(e).into_owned()),
            );
        }
        // Sorted with their keys, so that the moving rows' places are known.
        let mut order: Vec<usize> = (0..rows.len()).collect();
        order.sort_by(|&a, &b| roster::order(&rows[a], &rows[b]));
        let mut moving = Vec::new();
        let mut sorted = Vec::with_capacity(rows.len());
        let mut rows: Vec<Option<Row>> = rows.into_iter().map(Some).collect();
        for (at, i) in order.into_iter().enumerate() {
            let (site, id) = &keys[i];
            let s = &self.sites[*site];
            // Only a session that has not said it ended moves with the clock (its times, idle).
            if s.lives.get(id).is_some_and(|l| l.ended_ms.is_none()) {
                moving.push((at, *site, id.clone()));
            }
            sorted.extend(rows[i].take());
        }
        let mut audit: Vec<Notice> = self.sites.iter().flat_map(|s| s.notices.clone()).collect();
        audit.sort_by(|a, b| a.entry.time.cmp(&b.entry.time));
        audit.drain(..audit.len().saturating_sub(NOTICES));
        Cached {
            roster: Roster {
                now_ms,
                sites: self.sites.iter().map(|s| s.name.clone()).collect(),
                rows: sorted,
                balance,
                unreadable,
                disagreements,
                audit,
            },
            moving,
            holders: self.holders(table),
        }
    }
}

/// The kernel's lock table, as `crate::lock_holder::table` reads it.
type LockTable = HashMap<LockKey, u32>;

/// The last roster, where in it the rows are that move with the clock, and the locks' holders
/// it was built with.
#[derive(Debug)]
struct Cached {
    roster: Roster,
    /// Row index, site, lower-case ID.
    moving: Vec<(usize, usize, String)>,
    /// Every lock file's holder when it was built ([`Watched::holders`]).
    holders: Vec<Option<u32>>,
}

impl SiteState {
    /// Reads a folder whole: its records (in parallel), live reports, lock files and logs.
    fn read(site: &Site) -> Result<SiteState, NotAFolder> {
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
            notices: Vec::new(),
            audit: Default::default(),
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
        Ok(state)
    }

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
            Some(Kind::Audit) => {
                // An unreadable log shows no notices; `status` and the SSH page's checks name it.
                let (entries, _) = self.store.audit_tail(AUDIT_TAIL).unwrap_or_default();
                let mut notices: Vec<Notice> = entries
                    .into_iter()
                    .filter(Notice::notable)
                    .map(|entry| Notice {
                        site: self.name.clone(),
                        entry,
                    })
                    .collect();
                notices.drain(..notices.len().saturating_sub(NOTICES));
                self.notices = notices;
                self.audit = self.store.audit_marks();
            }
            None => {}
        }
    }
}

fn summary(
    read: Result<crate::study::Record, StoreError>,
    site: &str,
) -> Result<Summary, StoreError> {
    read.map(|r| Summary::of(&r, site))
}
