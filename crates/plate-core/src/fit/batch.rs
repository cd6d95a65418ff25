//! Replays of one log at many parameter values, spread over threads.
//!
//! Every replay is independent and builds its own model, and the results
//! are collected in input order, so they do not depend on the thread count.
//! Without the `std` feature (no threads) the batch runs in order on the
//! caller's thread.

use alloc::vec::Vec;

/// `job(i)` for every `i` in `0..n`, on up to `threads` threads, in index order.
pub(crate) fn map<T, F>(n: usize, threads: usize, job: F) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync,
{
    #[cfg(feature = "std")]
    {
        let threads = threads.clamp(1, n.max(1));
        if threads > 1 {
            let chunk = n.div_ceil(threads);
            let job = &job;
            return std::thread::scope(|s| {
                let handles: Vec<_> = (0..n)
                    .step_by(chunk)
                    .map(|start| {
                        s.spawn(move || {
                            (start..(start + chunk).min(n)).map(job).collect::<Vec<T>>()
                        })
                    })
                    .collect();
                let mut out = Vec::with_capacity(n);
                for h in handles {
                    match h.join() {
                        Ok(part) => out.extend(part),
                        // a panic in a replay is a bug: hand it on unchanged
                        Err(p) => std::panic::resume_unwind(p),
                    }
                }
                out
            });
        }
    }
    #[cfg(not(feature = "std"))]
    let _ = threads;
    (0..n).map(job).collect()
}
