//! A seeded UDP fault proxy for the link tests: it sits between the
//! controller and a plant on 127.0.0.1 and, per direction, drops,
//! duplicates, reorders (within a window), delays with jitter, flips bits,
//! and cuts the link for a set time.
//!
//! Dev-only. It listens and sends on loopback only, stops by itself after
//! its lifetime (or when dropped), and every random choice comes from a
//! seeded generator, so a run's choices are reproducible for the same
//! sequence of datagrams.
//!
//! It also checks the wire: every controller → plant datagram it receives
//! (before any fault) is decoded, and a `SetPoint` beyond the limits or a
//! datagram that fails to decode is counted in [`WireCheck`].

use std::net::{SocketAddr, UdpSocket};
use std::os::fd::AsRawFd;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use plate_ctl::rt::{now_ns, wait_readable_any};
use plate_wire::Command;

/// The faults of one direction.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DirFaults {
    /// Probability that a datagram is dropped.
    pub drop: f64,
    /// Probability that a datagram is sent twice.
    pub duplicate: f64,
    /// Probability that a datagram is held back until `reorder_window`
    /// later datagrams of the same direction have passed (or 5 ms).
    pub reorder: f64,
    /// How many later datagrams overtake a held one.
    pub reorder_window: u64,
    /// Fixed delay \[µs\].
    pub delay_us: u64,
    /// Uniform jitter added to the delay, 0..jitter \[µs\].
    pub jitter_us: u64,
    /// Probability that a datagram has 1 to 3 random bits flipped.
    pub bit_flip: f64,
}

/// The proxy's configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Faults {
    /// Controller → plant.
    pub up: DirFaults,
    /// Plant → controller.
    pub down: DirFaults,
    /// Cut both directions from this long after the first `SetPoint`
    /// passed, for the second duration.
    pub outage: Option<(Duration, Duration)>,
    /// The seed of every random choice.
    pub seed: u64,
    /// The proxy stops by itself after this long.
    pub lifetime: Duration,
}

impl Default for Faults {
    fn default() -> Self {
        Self {
            up: DirFaults::default(),
            down: DirFaults::default(),
            outage: None,
            seed: 1,
            lifetime: Duration::from_secs(120),
        }
    }
}

/// What one direction did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DirStats {
    /// Datagrams received.
    pub received: u64,
    /// Dropped at random.
    pub dropped: u64,
    /// Dropped by the outage.
    pub outage_dropped: u64,
    /// Extra copies sent.
    pub duplicated: u64,
    /// Held back for reordering.
    pub reordered: u64,
    /// Sent with flipped bits.
    pub corrupted: u64,
    /// Datagrams sent (copies included).
    pub sent: u64,
}

/// The wire check of the controller's datagrams (before any fault).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WireCheck {
    /// Commands decoded.
    pub commands: u64,
    /// `SetPoint`s decoded.
    pub set_points: u64,
    /// Datagrams that did not decode (a NaN would land here).
    pub undecodable: u64,
    /// `SetPoint`s with a component beyond the limits.
    pub beyond_limits: u64,
    /// The largest |component| / limit seen over all `SetPoint`s.
    pub max_ratio: f64,
}

/// Counters of a proxy.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ChaosStats {
    /// Controller → plant.
    pub up: DirStats,
    /// Plant → controller.
    pub down: DirStats,
    /// The wire check.
    pub wire: WireCheck,
    /// Wall time \[ns\] (proxy clock) at which the outage began and ended, if it did.
    pub outage_ns: Option<(u64, u64)>,
}

/// Decodes a controller datagram for the wire check.
pub type Decoder = Box<dyn Fn(&[u8]) -> Option<Command> + Send>;

/// A running proxy. Dropping it stops it.
pub struct ChaosProxy {
    /// The port the controller talks to (127.0.0.1).
    pub port: u16,
    stats: Arc<Mutex<ChaosStats>>,
    captured: Arc<Mutex<Vec<Vec<u8>>>>,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

/// splitmix64: small, seeded, good enough for fault choices.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && ((self.next() >> 11) as f64 / (1u64 << 53) as f64) < p
    }

    fn below(&mut self, n: u64) -> u64 {
        if n == 0 { 0 } else { self.next() % n }
    }
}

struct Pending {
    due_ns: u64,
    /// Also released once this many datagrams of the direction have been received.
    after_received: Option<u64>,
    bytes: Vec<u8>,
}

struct Dir {
    faults: DirFaults,
    rng: Rng,
    pending: Vec<Pending>,
    stats: DirStats,
}

impl Dir {
    fn new(faults: DirFaults, seed: u64) -> Self {
        Self {
            faults,
            rng: Rng(seed),
            pending: Vec::new(),
            stats: DirStats::default(),
        }
    }

    fn accept(&mut self, bytes: &[u8], now: u64, cut: bool) {
        self.stats.received += 1;
        if cut {
            self.stats.outage_dropped += 1;
            return;
        }
        let f = self.faults;
        if self.rng.chance(f.drop) {
            self.stats.dropped += 1;
            return;
        }
        let copies = if self.rng.chance(f.duplicate) {
            self.stats.duplicated += 1;
            2
        } else {
            1
        };
        for _ in 0..copies {
            let mut b = bytes.to_vec();
            if self.rng.chance(f.bit_flip) && !b.is_empty() {
                self.stats.corrupted += 1;
                for _ in 0..1 + self.rng.below(3) {
                    let bit = self.rng.below(b.len() as u64 * 8);
                    b[(bit / 8) as usize] ^= 1 << (bit % 8);
                }
            }
            let delay = f.delay_us + self.rng.below(f.jitter_us);
            let mut p = Pending {
                due_ns: now + delay * 1000,
                after_received: None,
                bytes: b,
            };
            if self.rng.chance(f.reorder) {
                self.stats.reordered += 1;
                p.due_ns = now + 5_000_000;
                p.after_received = Some(self.stats.received + f.reorder_window.max(1));
            }
            self.pending.push(p);
        }
    }

    /// Sends what is due; returns the time of the next due datagram.
    fn flush(&mut self, sock: &UdpSocket, to: Option<SocketAddr>, now: u64) -> Option<u64> {
        let received = self.stats.received;
        let mut i = 0;
        while i < self.pending.len() {
            let p = &self.pending[i];
            if p.due_ns <= now || p.after_received.is_some_and(|n| received >= n) {
                let p = self.pending.remove(i);
                let sent = match to {
                    Some(a) => sock.send_to(&p.bytes, a),
                    None => sock.send(&p.bytes),
                };
                if sent.is_ok() {
                    self.stats.sent += 1;
                }
            } else {
                i += 1;
            }
        }
        self.pending.iter().map(|p| p.due_ns).min()
    }
}

impl ChaosProxy {
    /// Starts a proxy in front of the plant at 127.0.0.1:`plant_port`.
    /// `limits` are the six set-point bounds (X, Ẋ, Ẍ, Θ, Θ̇, Θ̈) the wire
    /// check enforces; `decode` decodes a controller datagram.
    pub fn start(plant_port: u16, faults: Faults, limits: [f64; 6], decode: Decoder) -> Self {
        let front = UdpSocket::bind("127.0.0.1:0").unwrap();
        let port = front.local_addr().unwrap().port();
        let back = UdpSocket::bind("127.0.0.1:0").unwrap();
        back.connect(("127.0.0.1", plant_port)).unwrap();
        front.set_nonblocking(true).unwrap();
        back.set_nonblocking(true).unwrap();
        let stats = Arc::new(Mutex::new(ChaosStats::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let captured = Arc::new(Mutex::new(Vec::new()));
        let (st, sp, cap) = (stats.clone(), stop.clone(), captured.clone());
        let handle = std::thread::spawn(move || {
            // Forward like a network would, not like a busy process: above
            // the plant thread, below the controller's loop.
            let _ = plate_ctl::rt::setup_realtime(75, None);
            let start = now_ns();
            let end = start + faults.lifetime.as_nanos() as u64;
            let mut up = Dir::new(faults.up, faults.seed ^ 0x5555);
            let mut down = Dir::new(faults.down, faults.seed ^ 0xaaaa);
            let mut wire = WireCheck::default();
            let mut controller: Option<SocketAddr> = None;
            let mut first_set_point: Option<u64> = None;
            let mut outage_ns = None;
            let mut buf = [0u8; 2048];
            while !sp.load(Ordering::Relaxed) {
                let now = now_ns();
                if now >= end {
                    break;
                }
                let cut = match (faults.outage, first_set_point) {
                    (Some((at, len)), Some(t0)) => {
                        let (a, b) = (t0 + at.as_nanos() as u64, t0 + (at + len).as_nanos() as u64);
                        if now >= a && now < b {
                            outage_ns = Some((a, b));
                            true
                        } else {
                            false
                        }
                    }
                    _ => false,
                };
                while let Ok((n, from)) = front.recv_from(&mut buf) {
                    controller = Some(from);
                    let bytes = &buf[..n];
                    {
                        let mut c = cap.lock().unwrap();
                        if c.len() < 256 {
                            c.push(bytes.to_vec());
                        }
                    }
                    match decode(bytes) {
                        Some(cmd) => {
                            wire.commands += 1;
                            if let Command::SetPoint { plate: p, .. } = cmd {
                                wire.set_points += 1;
                                first_set_point.get_or_insert(now);
                                let v = [
                                    p.x_m,
                                    p.x_dot_m_s,
                                    p.x_ddot_m_s2,
                                    p.theta_rad,
                                    p.theta_dot_rad_s,
                                    p.theta_ddot_rad_s2,
                                ];
                                let mut beyond = false;
                                for (x, l) in v.iter().zip(limits) {
                                    let r = x.abs() / l;
                                    beyond |= r.is_nan() || r > 1.0;
                                    if r > wire.max_ratio {
                                        wire.max_ratio = r;
                                    }
                                }
                                wire.beyond_limits += beyond as u64;
                            }
                        }
                        None => wire.undecodable += 1,
                    }
                    up.accept(bytes, now, cut);
                }
                while let Ok(n) = back.recv(&mut buf) {
                    down.accept(&buf[..n], now, cut);
                }
                let now = now_ns();
                let a = up.flush(&back, None, now);
                let b = match controller {
                    Some(c) => down.flush(&front, Some(c), now),
                    None => None,
                };
                {
                    let mut s = st.lock().unwrap();
                    s.up = up.stats;
                    s.down = down.stats;
                    s.wire = wire;
                    s.outage_ns = outage_ns;
                }
                // Sleep until a datagram arrives on either socket or one is
                // due; at most 200 µs so both sockets are watched.
                let next = [a, b].into_iter().flatten().min();
                let wait = next.map_or(200_000, |t| t.saturating_sub(now_ns()).min(200_000));
                if wait > 0 {
                    wait_readable_any(&[front.as_raw_fd(), back.as_raw_fd()], wait);
                }
            }
        });
        Self {
            port,
            stats,
            captured,
            stop,
            handle: Some(handle),
        }
    }

    /// The counters so far.
    pub fn stats(&self) -> ChaosStats {
        *self.stats.lock().unwrap()
    }

    /// The first 256 controller datagrams, as received (for replay attacks).
    pub fn captured(&self) -> Vec<Vec<u8>> {
        self.captured.lock().unwrap().clone()
    }

    /// Stops the proxy and returns its final counters.
    pub fn finish(mut self) -> ChaosStats {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            h.join().unwrap();
        }
        self.stats()
    }
}

impl Drop for ChaosProxy {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
