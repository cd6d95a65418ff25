//! Real-time plumbing: the monotonic clock, absolute-deadline sleeps, and
//! SCHED_FIFO + mlockall with a warning when they are not available.
//!
//! This is the only module with `unsafe`: thin calls into libc, each with
//! its safety argument.
#![allow(unsafe_code)]

/// Monotonic time \[ns\] (CLOCK_MONOTONIC; the clock `clock_nanosleep` sleeps on).
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe {
        libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts);
    }
    (ts.tv_sec as u64) * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleeps until the absolute monotonic time `t_ns` (TIMER_ABSTIME: no drift,
/// restarted after signals).
fn sleep_abs(t_ns: u64) {
    let ts = libc::timespec {
        tv_sec: (t_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (t_ns % 1_000_000_000) as libc::c_long,
    };
    loop {
        // SAFETY: `ts` is a valid timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let r = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        if r != libc::EINTR {
            return;
        }
    }
}

/// Waits until `deadline_ns`: sleeps (absolute) until `spin_ns` before it,
/// then spins. Returns the clock sample taken when the deadline has passed
/// (the tick's one clock sample) and, if it slept, how late the sleep itself
/// returned after its target (what a plain `clock_nanosleep` loop would see
/// as its wake-up jitter; statistics only).
pub fn wait_until(deadline_ns: u64, spin_ns: u64) -> (u64, Option<u64>) {
    let now = now_ns();
    if now >= deadline_ns {
        return (now, None);
    }
    let mut overshoot = None;
    if deadline_ns - now > spin_ns {
        let target = deadline_ns - spin_ns;
        sleep_abs(target);
        overshoot = Some(now_ns().saturating_sub(target));
    }
    loop {
        let t = now_ns();
        if t >= deadline_ns {
            return (t, overshoot);
        }
        std::hint::spin_loop();
    }
}

/// Waits until `fd` is readable or `timeout_ns` has passed (ppoll: a
/// high-resolution timer, unlike SO_RCVTIMEO, which the kernel rounds up to
/// whole scheduler ticks of several ms). Returns whether it is readable.
pub fn wait_readable(fd: std::os::fd::RawFd, timeout_ns: u64) -> bool {
    wait_readable_any(&[fd], timeout_ns)
}

/// As [`wait_readable`], for up to 4 descriptors: returns whether any of
/// them is readable (a relay that watches both of its sockets).
pub fn wait_readable_any(fds: &[std::os::fd::RawFd], timeout_ns: u64) -> bool {
    let mut pfds = [libc::pollfd {
        fd: -1,
        events: libc::POLLIN,
        revents: 0,
    }; 4];
    let n = fds.len().min(pfds.len());
    for (p, &fd) in pfds.iter_mut().zip(&fds[..n]) {
        p.fd = fd;
    }
    let ts = libc::timespec {
        tv_sec: (timeout_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (timeout_ns % 1_000_000_000) as libc::c_long,
    };
    // SAFETY: `n` valid pollfds in a live array, a valid timespec, no
    // signal mask.
    let r = unsafe { libc::ppoll(pfds.as_mut_ptr(), n as libc::nfds_t, &ts, std::ptr::null()) };
    r > 0
        && pfds[..n]
            .iter()
            .any(|p| (p.revents & (libc::POLLIN | libc::POLLERR)) != 0)
}

/// What real-time setup achieved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RtStatus {
    /// SCHED_FIFO priority in effect, or why not.
    pub fifo: Result<i32, String>,
    /// Memory locked, or why not.
    pub mlock: Result<(), String>,
    /// CPU the thread was pinned to, if asked and it worked, or why not.
    pub cpu: Option<Result<usize, String>>,
}

impl RtStatus {
    /// One line per part, for the start of a run.
    pub fn describe(&self) -> String {
        let fifo = match &self.fifo {
            Ok(p) => format!("SCHED_FIFO priority {p}"),
            Err(e) => format!(
                "WARNING: no SCHED_FIFO ({e}); running at normal priority, expect more jitter"
            ),
        };
        let mlock = match &self.mlock {
            Ok(()) => "memory locked".to_string(),
            Err(e) => format!("WARNING: mlockall failed ({e}); page faults may stall ticks"),
        };
        let cpu = match &self.cpu {
            None => String::new(),
            Some(Ok(c)) => format!(", pinned to CPU {c}"),
            Some(Err(e)) => format!(", WARNING: could not pin CPU ({e})"),
        };
        format!("{fifo}; {mlock}{cpu}")
    }
}

fn errno_string() -> String {
    std::io::Error::last_os_error().to_string()
}

/// Puts the calling thread under SCHED_FIFO at `priority` (1..=99), locks
/// all memory, and optionally pins it to `cpu`. Each part that fails is
/// reported, never fatal.
pub fn setup_realtime(priority: i32, cpu: Option<usize>) -> RtStatus {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: pthread_self() is the calling thread; `param` is a valid sched_param.
    let r = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    let fifo = if r == 0 {
        Ok(priority)
    } else {
        Err(std::io::Error::from_raw_os_error(r).to_string())
    };
    // SAFETY: mlockall takes flags only.
    let r = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
    let mlock = if r == 0 { Ok(()) } else { Err(errno_string()) };
    let cpu = cpu.map(pin_cpu);
    RtStatus { fifo, mlock, cpu }
}

/// Pins the calling thread to one CPU.
pub fn pin_cpu(cpu: usize) -> Result<usize, String> {
    if cpu >= libc::CPU_SETSIZE as usize {
        return Err(format!("CPU {cpu} is out of range"));
    }
    // SAFETY: a zeroed cpu_set_t is a valid empty set; CPU_SET writes inside it
    // (cpu < CPU_SETSIZE checked above); sched_setaffinity(0) is the calling thread.
    let r = unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut set);
        libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
    };
    if r == 0 { Ok(cpu) } else { Err(errno_string()) }
}

/// Back to normal scheduling for the calling thread (after the loop).
pub fn leave_realtime() {
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: as in `setup_realtime`; SCHED_OTHER requires priority 0.
    unsafe {
        libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_OTHER, &param);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wait_until_never_returns_early() {
        let start = now_ns();
        for k in 1..=20u64 {
            let d = start + k * 1_000_000;
            let (t, _) = wait_until(d, 100_000);
            assert!(t >= d);
        }
        // A deadline in the past returns at once.
        let t = now_ns();
        assert!(wait_until(t - 1_000_000, 100_000).0 >= t);
    }
}
