//! One way to share work among the processor's cores: the items cut into one contiguous chunk
//! per core, each chunk handled in order on a scoped thread of its own, the results handed back
//! in the items' order (so a seeded computation gives the same answer on any machine).

use std::sync::atomic::{AtomicBool, Ordering};

/// How many threads share the work: one per core.
pub fn workers() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `f(index, item)` for every item, the results in the items' order.
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    let chunk = items.len().div_ceil(workers()).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .enumerate()
            .map(|(c, part)| {
                let f = &f;
                scope.spawn(move || {
                    part.iter()
                        .enumerate()
                        .map(|(k, item)| f(c * chunk + k, item))
                        .collect::<Vec<R>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a worker thread panicked"))
            .collect()
    })
}

/// `f(index, item)` for every item until one fails; then every thread stops at its next item
/// and the first error comes back.
pub fn try_for_each<T: Sync, E: Send>(
    items: &[T],
    f: impl Fn(usize, &T) -> Result<(), E> + Sync,
) -> Result<(), E> {
    let failed = AtomicBool::new(false);
    let results = map(items, |i, item| {
        if failed.load(Ordering::Relaxed) {
            return Ok(());
        }
        let r = f(i, item);
        if r.is_err() {
            failed.store(true, Ordering::Relaxed);
        }
        r
    });
    results.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_order_with_their_indices() {
        let items: Vec<u64> = (0..1000).collect();
        let out = map(&items, |i, &x| (i as u64, x * x));
        assert!(
            out.iter()
                .enumerate()
                .all(|(i, &(j, sq))| i as u64 == j && sq == j * j)
        );
    }

    #[test]
    fn the_first_error_stops_the_work() {
        let items: Vec<u32> = (0..100).collect();
        let e = try_for_each(&items, |_, &x| if x == 42 { Err(x) } else { Ok(()) });
        assert_eq!(e, Err(42));
        assert_eq!(try_for_each(&items, |_, _| Ok::<(), u32>(())), Ok(()));
    }
}
