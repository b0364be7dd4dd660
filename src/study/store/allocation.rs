//! Balanced group assignment: the block randomisation a new participant's group is drawn from,
//! and who counts towards a protocol's next position (records holding an answer, and sessions
//! open right now). See `docs/records.md`, "Balanced group assignment".

use std::fs::TryLockError;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::{Store, validate_id};
use crate::study::protocol::{Group, Protocol};
use crate::study::record::{Assignment, Record};

impl Store {
    /// Picks the group of a new participant by block randomisation: the `n`th participant of
    /// this protocol gets entry `n mod B` of block `n / B`, a seeded permutation of B/2 targets
    /// and B/2 controls. Counted: the other records of this protocol that hold an answer or are
    /// open right now (a record left with no answer does not use up a position). Call it
    /// holding [`Store::lock_folder`] until the new record's first save.
    pub fn balanced_group(&self, protocol: &Protocol, except: &str) -> (Group, Assignment) {
        // Locks first, records second: a record read after its lock was seen free is final
        // (its process has gone), so no answer saved in between is missed.
        let open = self.open_participants();
        let records = self.records().into_iter().filter_map(|(_, r)| r.ok());
        let position = position(records, &open, &protocol.file.name, except);
        let spec = protocol.file.assignment;
        (
            block_group(position, spec.block_size, spec.seed),
            Assignment::Balanced {
                position,
                block_size: spec.block_size,
                seed: spec.seed,
            },
        )
    }

    /// The (lower-case) IDs whose lock another process holds right now.
    fn open_participants(&self) -> std::collections::HashSet<String> {
        self.names()
            .into_iter()
            .filter_map(|name| {
                let id = name.strip_prefix('.')?.strip_suffix(".lock")?.to_string();
                validate_id(&id).ok()?;
                let file = self.folder.open_regular(&name).ok()?;
                let held = matches!(file.try_lock_shared(), Err(TryLockError::WouldBlock));
                held.then_some(id)
            })
            .collect()
    }
}

/// The rule of the balance, without the folder: the position the next participant of
/// `protocol` takes is the number of the other participants of that protocol who hold one,
/// those whose record holds an answer or who are open right now (`open`, lower-case IDs).
pub fn position(
    records: impl IntoIterator<Item = Record>,
    open: &std::collections::HashSet<String>,
    protocol: &str,
    except: &str,
) -> usize {
    let except = except.to_ascii_lowercase();
    records
        .into_iter()
        .filter(|r| {
            let id = r.participant.to_ascii_lowercase();
            r.protocol.name == protocol && id != except && (answered(r) || open.contains(&id))
        })
        .count()
}

/// Whether a record holds at least one answer.
pub fn answered(r: &Record) -> bool {
    r.answers().0 > 0
}

/// Entry `position mod block_size` of block `position / block_size`.
pub fn block_group(position: usize, block_size: usize, seed: u64) -> Group {
    let block = (position / block_size) as u64;
    let mut order: Vec<Group> = Group::ALL
        .iter()
        .flat_map(|&g| std::iter::repeat_n(g, block_size / Group::ALL.len()))
        .collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed.wrapping_add(block)));
    order[position % block_size]
}
