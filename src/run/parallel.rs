//! `--jobs N`: a column's cases shared among N threads, each with a state of its own (a worker
//! process), the results handed to the calling thread as they finish. Where a result lands in
//! the report is decided by its case, never by when it finished.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// The default `--jobs`: the machine's cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Runs `task` on every index of `0..count` on up to `jobs` threads. Thread `t` starts with the
/// state `init(t)` (`None`: that thread does not start); a task answering `None` (the run was
/// interrupted) ends its thread. Each result goes to `done` on the calling thread as it
/// arrives; an error from `done` stops the threads after their current task and is returned.
/// Returns the threads' states.
pub fn run_parallel<S, T: Send>(
    jobs: usize,
    count: usize,
    init: impl Fn(usize) -> Option<S> + Sync,
    task: impl Fn(&mut S, usize) -> Option<T> + Sync,
    mut done: impl FnMut(usize, T) -> Result<(), String>,
) -> Result<Vec<S>, String>
where
    S: Send,
{
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let threads = jobs.clamp(1, count.max(1));
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<(usize, T)>();
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let tx = tx.clone();
                let (init, task, next, stop) = (&init, &task, &next, &stop);
                scope.spawn(move || {
                    let mut state = init(t)?;
                    while !stop.load(Ordering::SeqCst) {
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i >= count {
                            break;
                        }
                        let Some(result) = task(&mut state, i) else {
                            break;
                        };
                        if tx.send((i, result)).is_err() {
                            break;
                        }
                    }
                    Some(state)
                })
            })
            .collect();
        drop(tx);
        let mut outcome = Ok(());
        for (i, result) in rx {
            if outcome.is_ok() {
                outcome = done(i, result);
                if outcome.is_err() {
                    stop.store(true, Ordering::SeqCst);
                }
            }
        }
        let states = handles
            .into_iter()
            .filter_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect();
        outcome.map(|()| states)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_index_runs_once_whatever_the_jobs() {
        for jobs in [1, 2, 5] {
            let mut seen = vec![0; 20];
            let states = run_parallel(
                jobs,
                20,
                Some,
                |_, i| Some(i * i),
                |i, sq| {
                    assert_eq!(sq, i * i);
                    seen[i] += 1;
                    Ok(())
                },
            )
            .expect("no error");
            assert_eq!(seen, vec![1; 20], "jobs {jobs}");
            assert_eq!(states.len(), jobs.min(20));
        }
    }

    #[test]
    fn an_error_of_done_stops_the_run_and_is_returned() {
        let mut handed = 0;
        let result = run_parallel(
            1,
            100,
            |_| Some(()),
            |_, i| Some(i),
            |i, _| {
                handed += 1;
                if i == 3 {
                    Err("disk full".to_string())
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!(result.err().as_deref(), Some("disk full"));
        assert!(handed < 100, "{handed} results handed after the error");
    }
}
