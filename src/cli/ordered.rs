//! Jobs `0..n` run in parallel on a thread pool, their results handed on in index
//! order on the calling thread.
//!
//! Each worker takes the next index as soon as it is free (no barrier between
//! groups of jobs). A worker waits before starting job `i` while
//! `i ≥ consumed + window`, with `consumed` the number of results handed on so far,
//! so at most `window` results are ever waiting, whatever `n`. No worker can wait
//! for itself: the next result to hand on, index `consumed`, is below the bound, so
//! its job runs. The first error in index order (of a job or of the consumer) is
//! returned; the workers then finish the jobs they are running and start no more,
//! and nothing after the error is handed on. A job that panics stops the workers
//! likewise, and the panic is raised again on the calling thread (without this, the
//! workers waiting for its result would wait for ever).

use std::collections::BTreeMap;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Condvar, Mutex};

use rayon::ThreadPool;

/// Runs `job(i)` for `i` in `0..n` on every thread of `pool` and hands each result
/// to `consume(i, result)` in increasing `i`, at most `window` (≥ 1) results ahead of
/// the consumer (see the module documentation).
pub fn for_each_in_order<T: Send, E: Send>(
    pool: &ThreadPool,
    n: usize,
    window: usize,
    job: impl Fn(usize) -> Result<T, E> + Sync,
    mut consume: impl FnMut(usize, T) -> Result<(), E>,
) -> Result<(), E> {
    let window = window.max(1);
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // The number of results handed on, and its change signalled to waiting workers.
    let consumed = (Mutex::new(0usize), Condvar::new());
    let (sender, receiver) = mpsc::channel::<(usize, Result<T, E>)>();
    pool.in_place_scope(|scope| {
        for _ in 0..pool.current_num_threads() {
            let sender = sender.clone();
            let (next, stop, consumed, job) = (&next, &stop, &consumed, &job);
            scope.spawn(move |_| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n || stop.load(Ordering::Relaxed) {
                    break;
                }
                {
                    let (count, changed) = consumed;
                    let mut count = count.lock().unwrap_or_else(|e| e.into_inner());
                    while i >= *count + window && !stop.load(Ordering::Relaxed) {
                        count = changed.wait(count).unwrap_or_else(|e| e.into_inner());
                    }
                }
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                let result = match catch_unwind(AssertUnwindSafe(|| job(i))) {
                    Ok(result) => result,
                    Err(panic) => {
                        // The consumer will never see index i: stop every worker
                        // (none may wait for it), then let the scope re-raise the
                        // panic on the calling thread.
                        halt(consumed, stop, None);
                        resume_unwind(panic);
                    }
                };
                if sender.send((i, result)).is_err() {
                    break;
                }
            });
        }
        drop(sender);
        // On the calling thread (in_place_scope does not run it on a worker), until
        // every worker has dropped its sender.
        let mut pending = BTreeMap::new();
        let mut wanted = 0;
        let mut outcome = Ok(());
        for (i, r) in receiver {
            pending.insert(i, r);
            while let Some(r) = pending.remove(&wanted) {
                if outcome.is_ok() {
                    outcome = r.and_then(|t| consume(wanted, t));
                }
                wanted += 1;
                if outcome.is_err() {
                    halt(&consumed, &stop, Some(wanted));
                } else {
                    let (count, changed) = &consumed;
                    *count.lock().unwrap_or_else(|e| e.into_inner()) = wanted;
                    changed.notify_all();
                }
            }
        }
        outcome
    })
}

/// Tells every worker to stop (and sets the count of results handed on to
/// `consumed`, if given): under the count's lock, so that a worker about to wait
/// sees `stop` or is waiting when the change is signalled.
fn halt(consumed: &(Mutex<usize>, Condvar), stop: &AtomicBool, count: Option<usize>) {
    let (lock, changed) = consumed;
    let mut guard = lock.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(count) = count {
        *guard = count;
    }
    stop.store(true, Ordering::Relaxed);
    drop(guard);
    changed.notify_all();
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn pool(threads: usize) -> ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    }

    /// A job of uneven length (up to 2 ms), so that results arrive out of order.
    fn uneven(i: usize) -> usize {
        std::thread::sleep(Duration::from_micros(((i * 7919) % 13) as u64 * 150));
        i * i
    }

    #[test]
    fn results_are_handed_on_in_order_within_the_window() {
        for threads in [1, 2, 4] {
            let started = AtomicUsize::new(0);
            let handed = AtomicUsize::new(0);
            let most_ahead = AtomicUsize::new(0);
            let mut seen = Vec::new();
            let window = 3;
            for_each_in_order(
                &pool(threads),
                60,
                window,
                |i| {
                    let ahead =
                        started.fetch_add(1, Ordering::SeqCst) + 1 - handed.load(Ordering::SeqCst);
                    most_ahead.fetch_max(ahead, Ordering::SeqCst);
                    Ok::<_, ()>(uneven(i))
                },
                |i, r| {
                    handed.fetch_add(1, Ordering::SeqCst);
                    seen.push((i, r));
                    Ok(())
                },
            )
            .unwrap();
            let expected: Vec<(usize, usize)> = (0..60).map(|i| (i, i * i)).collect();
            assert_eq!(seen, expected, "{threads} threads");
            // Started and not yet handed on: the window, plus the one a worker may
            // have started just before the consumer counted the last result.
            let ahead = most_ahead.load(Ordering::SeqCst);
            assert!(ahead <= window + 1, "{threads} threads: {ahead} ahead");
        }
    }

    #[test]
    fn the_first_error_in_order_is_returned_and_nothing_after_it_is_handed_on() {
        for threads in [1, 2, 4] {
            let mut seen = Vec::new();
            let ran = AtomicUsize::new(0);
            let outcome = for_each_in_order(
                &pool(threads),
                1000,
                4,
                |i| {
                    ran.fetch_add(1, Ordering::SeqCst);
                    uneven(i);
                    if i == 17 || i == 23 {
                        Err(format!("job {i} failed"))
                    } else {
                        Ok(i)
                    }
                },
                |i, r| {
                    seen.push(r);
                    assert_eq!(i, r);
                    Ok(())
                },
            );
            assert_eq!(
                outcome,
                Err("job 17 failed".to_string()),
                "{threads} threads"
            );
            assert_eq!(seen, (0..17).collect::<Vec<_>>());
            // The workers stopped: no more than the window past the error ran.
            let ran = ran.load(Ordering::SeqCst);
            assert!(ran <= 17 + 4 + threads, "{threads} threads: {ran} jobs ran");
        }
    }

    #[test]
    fn an_error_of_the_consumer_stops_the_jobs() {
        let ran = AtomicUsize::new(0);
        let outcome = for_each_in_order(
            &pool(2),
            1000,
            2,
            |i| {
                ran.fetch_add(1, Ordering::SeqCst);
                Ok(uneven(i))
            },
            |i, _| if i == 5 { Err(i) } else { Ok(()) },
        );
        assert_eq!(outcome, Err(5));
        assert!(ran.load(Ordering::SeqCst) <= 5 + 2 + 2);
    }

    #[test]
    fn a_panicking_job_stops_the_workers_and_is_raised_again() {
        // Before, the workers waiting for the panicked job's result waited for ever:
        // run in a thread, so that a hang fails the test instead of stalling it.
        let (done, finished) = mpsc::channel();
        std::thread::spawn(move || {
            let outcome = catch_unwind(|| {
                for_each_in_order(
                    &pool(2),
                    50,
                    2,
                    |i| {
                        assert!(i != 3, "job 3 panics");
                        Ok::<_, ()>(uneven(i))
                    },
                    |_, _| Ok(()),
                )
            });
            let _ = done.send(outcome.is_err());
        });
        let raised = finished
            .recv_timeout(Duration::from_secs(20))
            .expect("the sweep hung after a panicking job");
        assert!(raised, "the panic was not raised on the calling thread");
    }
}
