//! Simulated participants: a teacher gives the session the same inputs a person's keys would
//! (slider to a value, Enter), through the same engine, so that every simulated record is a real
//! record that `analyze` reads and a person could resume.

use crate::study::record::Assignment;
use crate::study::{Group, Protocol, Record};

pub use crate::study::{Teacher, run_session};

mod field_error;
pub use field_error::FieldError;

pub(crate) mod calibrate;
pub(crate) mod power;
pub(crate) mod teacher;

// What simulation offers outside it; its modules stay private, so that this list is the whole.
pub use calibrate::report::{ChangeRow, CrossoverRow, Report as CalibrationReport};
pub use calibrate::targets::{
    ChangeTarget, CrossoverTarget, PAPER as PAPER_TARGETS, Targets, TestName,
};
pub use calibrate::{
    CohortFigures, Fit, SearchEnd, Study, cohort_seeds, fit as fit_population,
    measure as measure_population,
};
pub use power::{
    PowerLine, json_lines as power_json_lines, plain as power_text, power, power_with_progress,
    svg as power_svg,
};
pub use teacher::{
    Belief, DemoBelief, Demonstrators, Lessons, MAX_OFFSET, MAX_WEIGHT, Population, Range,
    SimTeacher,
};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The ID of the `n`th simulated participant of a group: `<prefix>-t0001`.
pub fn sim_id(prefix: &str, group: Group, n: usize) -> String {
    format!("{prefix}-{}{n:04}", &group.name()[..1])
}

/// The IDs' prefix unless one is given: `sim-<protocol>` for seed 0, `sim-<protocol>-s<seed>`
/// for any other. The protocol is in it so that cohorts of both teaching modes share a folder;
/// the seed, so that two sites' simulations (drawn with their own seeds) analyse together,
/// while the same seed, which draws the same teachers, gives the same IDs.
pub fn default_prefix(protocol: &str, seed: u64) -> String {
    match seed {
        0 => format!("sim-{protocol}"),
        s => format!("sim-{protocol}-s{s}"),
    }
}

/// A simulated participant's seed, ID, group and teacher.
pub fn teachers(
    population: Population,
    per_group: usize,
    seed: u64,
    prefix: &str,
) -> Vec<(String, Group, SimTeacher)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..per_group * 2)
        .map(|i| {
            let group = Group::ALL[i % 2];
            (
                sim_id(prefix, group, i / 2 + 1),
                group,
                SimTeacher::novice(population, rng.random()),
            )
        })
        .collect()
}

/// Simulates a cohort of `per_group` participants per group, both cores at work; the records
/// come back in participant order and are the same for the same seed, bit for bit.
pub fn simulate_cohort(
    protocol: &Protocol,
    population: Population,
    per_group: usize,
    seed: u64,
) -> Vec<Record> {
    let made = std::sync::Mutex::new(Vec::new());
    let prefix = default_prefix(&protocol.file.name, seed);
    let collected = simulate_each(protocol, population, (per_group, seed), &prefix, &|i, r| {
        made.lock().expect("no thread panicked").push((i, r));
        Ok::<(), std::convert::Infallible>(())
    });
    let Ok(_) = collected;
    let mut made = made.into_inner().expect("no thread panicked");
    made.sort_by_key(|(i, _)| *i);
    made.into_iter().map(|(_, r)| r).collect()
}

/// Simulates the cohort of [`simulate_cohort`], handing each record (with its participant
/// number) to `each` on the worker that made it, as soon as it is made, and keeping none: memory
/// stays flat however large the cohort. Stops at the first error `each` returns; `Ok` holds how
/// many records were made.
pub fn simulate_each<E: Send>(
    protocol: &Protocol,
    population: Population,
    (per_group, seed): (usize, u64),
    prefix: &str,
    each: &(dyn Fn(usize, Record) -> Result<(), E> + Sync),
) -> Result<usize, E> {
    let people = teachers(population, per_group, seed, prefix);
    crate::parallel::try_for_each(&people, |i, (id, group, teacher)| {
        let mut teacher = teacher.clone();
        // Simulated clocks: a fixed base, one hour per participant.
        let start = SIMULATED_EPOCH_MS + (i as u64) * 3_600_000;
        let record = run_session(protocol, id, *group, Assignment::Given, &mut teacher, start);
        each(i, record)
    })?;
    Ok(people.len())
}

/// One cohort of `per_group` per group, serially and lazily (for callers that spread whole
/// cohorts over the cores and reduce each record as it comes: power analysis, calibration).
pub fn cohort_serially(
    protocol: &Protocol,
    population: Population,
    per_group: usize,
    seed: u64,
) -> impl Iterator<Item = Record> + '_ {
    teachers(
        population,
        per_group,
        seed,
        &default_prefix(&protocol.file.name, seed),
    )
    .into_iter()
    .map(move |(id, group, mut t)| {
        run_session(
            protocol,
            &id,
            group,
            Assignment::Given,
            &mut t,
            SIMULATED_EPOCH_MS,
        )
    })
}

/// The clock simulated sessions start from (2024-01-01T00:00:00Z), so that records are
/// reproducible and plainly not real times.
pub const SIMULATED_EPOCH_MS: u64 = 1_704_067_200_000;

/// Saves records (atomically each), the cores sharing the work, holding the folder's lock.
pub fn save_all(
    store: &crate::study::Store,
    lock: &crate::study::store::Lock,
    records: &[Record],
) -> Result<(), crate::study::store::StoreError> {
    crate::parallel::try_for_each(records, |_, r| store.save(lock, r))
}
