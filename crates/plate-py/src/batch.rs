//! Deterministic parallel map over rollout indices.
//!
//! The indices `0..n` are cut into `threads` contiguous chunks of equal size
//! (the last may be shorter); each scoped thread runs its chunk in order.
//! Every job is independent and builds its own core state, so the results,
//! collected in index order, are bit-identical whatever the thread count.

use std::thread;

use crate::errors::{CoreFailure, guarded};

/// Runs `job(i)` for every `i` in `0..n` on `threads` (≥ 1) scoped threads
/// and returns the results in index order, or the failure with the lowest
/// index (each chunk stops at its first failure, so this is the same failure
/// that a sequential loop would hit first).
pub fn map_indexed<T, F>(n: usize, threads: usize, job: F) -> Result<Vec<T>, (usize, CoreFailure)>
where
    T: Send,
    F: Fn(usize) -> Result<T, CoreFailure> + Sync,
{
    let threads = threads.clamp(1, n.max(1));
    let chunk = n.div_ceil(threads).max(1);
    let run_chunk = |start: usize| -> Result<Vec<T>, (usize, CoreFailure)> {
        let end = (start + chunk).min(n);
        let mut out = Vec::with_capacity(end - start);
        for i in start..end {
            out.push(guarded(|| job(i)).map_err(|e| (i, e))?);
        }
        Ok(out)
    };
    let parts: Vec<Result<Vec<T>, (usize, CoreFailure)>> = if threads == 1 {
        vec![run_chunk(0)]
    } else {
        thread::scope(|s| {
            let handles: Vec<_> = (0..n)
                .step_by(chunk)
                .map(|start| s.spawn(move || run_chunk(start)))
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    // `run_chunk` catches panics of the jobs; a panic here
                    // would be in this file's own bookkeeping.
                    h.join().unwrap_or_else(|p| {
                        Err((
                            0,
                            CoreFailure::Panic(crate::errors::Panicked::from_payload(p)),
                        ))
                    })
                })
                .collect()
        })
    };
    let mut all = Vec::with_capacity(n);
    for part in parts {
        all.extend(part?);
    }
    Ok(all)
}

/// [`map_indexed`] in blocks of `block` indices with the GIL released inside
/// each block, checking for Python signals (Ctrl-C) between blocks, so a long
/// batch can be interrupted. The blocks and the split inside each are fixed
/// by `n`, `threads` and `block`, and every job is independent, so the
/// result is the same as one [`map_indexed`] call.
///
/// The outer `Err` is a Python exception from a signal handler
/// (`KeyboardInterrupt`); the inner one the first failing job.
pub fn map_indexed_interruptible<T, F>(
    py: pyo3::Python<'_>,
    n: usize,
    threads: usize,
    block: usize,
    job: F,
) -> pyo3::PyResult<Result<Vec<T>, (usize, CoreFailure)>>
where
    T: Send,
    F: Fn(usize) -> Result<T, CoreFailure> + Sync,
{
    let block = block.max(1);
    let mut all = Vec::with_capacity(n);
    let mut start = 0;
    while start < n {
        let len = block.min(n - start);
        let part = py.detach(|| map_indexed(len, threads, |i| job(start + i)));
        match part {
            Ok(v) => all.extend(v),
            Err((i, e)) => return Ok(Err((start + i, e))),
        }
        start += len;
        py.check_signals()?;
    }
    Ok(Ok(all))
}

/// Indices per interruptible block: about half a million steps per thread
/// (a fraction of a second to a second or two of work between signal checks).
pub fn block_for(threads: usize, steps_per_job: u64) -> usize {
    let per_thread = (500_000 / steps_per_job.max(1)).clamp(1, 1 << 16) as usize;
    per_thread.saturating_mul(threads.max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_and_first_failure_do_not_depend_on_threads() {
        let job = |i: usize| -> Result<u64, CoreFailure> {
            if i == 37 || i == 80 {
                Err(CoreFailure::Plate(
                    plate_core::PlateError::InvalidTrajectory { reason: "x" },
                ))
            } else {
                Ok((i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
            }
        };
        let ok = |i: usize| job(i % 37);
        let one = map_indexed(100, 1, ok).unwrap();
        for t in [2, 3, 7, 100, 1000] {
            assert_eq!(map_indexed(100, t, ok).unwrap(), one);
            assert_eq!(map_indexed(100, t, job).unwrap_err().0, 37);
        }
        assert!(map_indexed(0, 4, ok).unwrap().is_empty());
    }
}
