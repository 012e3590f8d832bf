//! Keeping rayon's idle workers awake for the length of a run.
//!
//! A time step is a dozen short parallel regions (sort, equation of state, wall
//! extrapolation, the interaction pass, the integrator's updates, the watchdogs) separated by
//! short serial stretches (the counting sort's scatter, the time-step choice, gauges). Rayon
//! puts a worker to sleep a few microseconds after it runs out of work, and waking it costs
//! a futex call and, on a virtual machine, an inter-processor interrupt through the host:
//! measured on the 2-vCPU machine of the benchmarks, a region that follows 100 µs of serial
//! work starts on the second thread 45–75 µs late (median), against under 2 µs when the
//! worker was kept busy. Over a dozen regions per step that is most of the gap between the
//! measured and the ideal 2-thread step at 5k–20k particles.
//!
//! [`with_busy_workers`] runs a closure while the pool's other workers poll for work with
//! [`rayon::yield_now`] instead of sleeping, so they pick up each region's tasks at once. They
//! spin at 100 % of their core in the serial stretches, which is the price (the same trade
//! as OpenMP's active wait policy); `run.busy_workers = false` in a scene turns it off on a
//! machine shared with other jobs.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How long a polling task stays without finding work before it hands its thread back to
/// rayon and re-queues itself. A worker that is itself waiting for a task's result can pick
/// the polling task up from inside that wait; handing back lets it see its result within
/// this time instead of polling until the end of the run (a deadlock).
const IDLE_HAND_BACK: Duration = Duration::from_micros(10);

/// Sets the flag when dropped, so the polling tasks stop even if the closure panics (the
/// scope would otherwise wait for them forever).
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// One polling task: runs the pool's pending tasks as they appear until `stop`, and re-queues
/// itself whenever it hands its thread back (see [`IDLE_HAND_BACK`]).
fn poll_for_work<'s>(scope: &rayon::Scope<'s>, stop: &'s AtomicBool, work_thread: Option<usize>) {
    // On the thread that runs the work, this task can only have been picked up by a wait
    // inside the work: hand the thread back at once.
    let nested_in_work = rayon::current_thread_index() == work_thread;
    let mut idle_since = Instant::now();
    while !stop.load(Ordering::Acquire) {
        if nested_in_work || idle_since.elapsed() > IDLE_HAND_BACK {
            scope.spawn(move |scope| poll_for_work(scope, stop, work_thread));
            return;
        }
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => idle_since = Instant::now(),
            _ => std::hint::spin_loop(),
        }
    }
}

/// Runs `work` on the current rayon pool while its other workers poll for tasks instead of
/// sleeping (see the module documentation). On a one-thread pool, or with `enabled` false,
/// it just runs `work`.
pub fn with_busy_workers<R: Send>(enabled: bool, work: impl FnOnce() -> R + Send) -> R {
    let helpers = rayon::current_num_threads().saturating_sub(1);
    if !enabled || helpers == 0 {
        return work();
    }
    let stop = AtomicBool::new(false);
    let stop = &stop;
    let mut result = None;
    rayon::scope(|scope| {
        let work_thread = rayon::current_thread_index();
        for _ in 0..helpers {
            scope.spawn(move |scope| poll_for_work(scope, stop, work_thread));
        }
        let _stop = StopOnDrop(stop);
        result = Some(work());
    });
    result.expect("the scope ran the work")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    /// Runs `f` on its own thread and fails if it has not finished within 20 s (a deadlock
    /// must fail the test, not hang the suite).
    fn within_seconds<R: Send + 'static>(f: impl FnOnce() -> R + Send + 'static) -> R {
        let (sender, receiver) = std::sync::mpsc::channel();
        std::thread::spawn(move || sender.send(f()).ok());
        receiver
            .recv_timeout(std::time::Duration::from_secs(20))
            .expect("finished without deadlock")
    }

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
    }

    fn spin(time: Duration) -> u64 {
        let start = Instant::now();
        while start.elapsed() < time {
            std::hint::spin_loop();
        }
        1
    }

    /// Many short regions with serial stretches between them, nested joins (a worker waiting
    /// inside a task can pick up a polling task) and a broadcast (a task for every worker,
    /// which must run on the polling ones too).
    fn regions_joins_and_broadcast() -> (u64, usize) {
        let mut sum = 0u64;
        // A join first: the calling worker waits for the other half at once.
        let (a, b) = rayon::join(|| spin(Duration::from_micros(50)), || 7u64);
        sum += a + b;
        for round in 0..20u64 {
            sum += (0..10_000u32)
                .into_par_iter()
                .with_min_len(100)
                .map(|i| u64::from(i) * round)
                .sum::<u64>();
            let (a, b) = rayon::join(
                || rayon::join(|| round, || 2 * round),
                || (0..1000u64).into_par_iter().sum::<u64>(),
            );
            sum += a.0 + a.1 + b;
            // A serial stretch longer than the hand-back time.
            spin(Duration::from_micros(30));
        }
        let workers = std::sync::Mutex::new(std::collections::HashSet::new());
        rayon::broadcast(|_| {
            workers
                .lock()
                .unwrap()
                .insert(rayon::current_thread_index());
        });
        (sum, workers.into_inner().unwrap().len())
    }

    #[test]
    fn work_with_nested_regions_finishes_with_the_same_result_on_any_pool() {
        let (expected, _) = pool(1).install(regions_joins_and_broadcast);
        for threads in [1, 2, 3, 4] {
            // Each call queues its polling tasks afresh: a worker that waits inside the work
            // before the others took them (a join right at the start) picks one up itself.
            let results = within_seconds(move || {
                let pool = pool(threads);
                (0..100)
                    .map(|_| pool.install(|| with_busy_workers(true, regions_joins_and_broadcast)))
                    .collect::<Vec<_>>()
            });
            for (sum, workers) in results {
                assert_eq!(sum, expected, "{threads} threads");
                assert_eq!(workers, threads, "every worker ran its broadcast task");
            }
        }
    }

    #[test]
    fn a_panic_in_the_work_stops_the_polling_workers_and_propagates() {
        within_seconds(|| {
            let pool = pool(2);
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                pool.install(|| with_busy_workers(true, || panic!("inside")))
            }));
            assert!(outcome.is_err());
            // The pool is usable afterwards: no worker is stuck polling.
            assert_eq!(pool.install(|| (0..10).into_par_iter().sum::<i32>()), 45);
        });
    }
}
