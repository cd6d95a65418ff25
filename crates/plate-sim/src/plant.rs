//! rapier as a plant behind the `plate-wire` protocol.
//!
//! [`Plant`] is the protocol logic without I/O: bytes in, at most one reply
//! out, every datagram counted. [`serve`] is the loop that puts it on a UDP
//! socket; the `plant` binary calls it.
//!
//! Semantics (see the `plate-wire` crate docs for the byte layout):
//! - `SetPoint`: the scene steps once by [`CONTROL_PERIOD`] (1 ms, cut into
//!   rapier substeps) towards the commanded plate state and replies with
//!   the plate state it reached and the object pose. A `SetPoint` whose
//!   `seq` is not above the last accepted one is *stale* (a duplicate or a
//!   reordered datagram): it is answered with the current state, without a
//!   step. A `tick` that is not the previous one + 1 is counted as a gap
//!   (still one step: the plant steps per datagram, not per tick).
//! - `Reset`: object and plate are put at the given poses at rest; the
//!   plant's tick and the `seq` watermark restart (any `seq` is accepted).
//! - `Ping`: replies with the current state.
//! - anything `Command::decode` rejects is counted by reason and gets no
//!   reply; a well-formed command the scene refuses (|Θ| ≥ 90°) is counted
//!   as rejected and gets no reply either. Nothing a peer sends can crash
//!   the plant.
//!
//! In front of that, plate-wire's [`Gate`] ([`PlantOptions`]): protocol
//! version 2 with a pre-shared key when one is given (tag and freshness
//! checked, a replay counted and unanswered), one controller session at a
//! time (a `Reset` or `Ping` makes its sender the owner; commands from any
//! other address are counted as `foreign` and unanswered, until the owner
//! has been silent for `takeover`), and the plant's own copy of the
//! actuator limits (a set-point beyond them is counted and unanswered). A
//! datagram of the other protocol version is answered with a version notice
//! (at most every 100 ms), so the controller can name the mismatch.
//!
//! The watchdog: once the owner's commands stop for longer than
//! `watchdog` (default 50 ms), [`Plant::watch`] steps the scene itself,
//! braking each axis to rest within the plant's limits, and every reply from
//! then on until the next `Reset` carries the `watchdog` flag.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use plate_core::PlateState;
use plate_wire::{
    Command, Datagram, Gate, Link, MAX_DATAGRAM_LEN, ObjectPose, PlateSample, Rejection, Reply,
    WireError,
};

use crate::error::SimError;
use crate::scene::{Measured, Scene};

/// The plant's step per `SetPoint` \[s\] (the controller's 1 kHz tick).
pub const CONTROL_PERIOD: f64 = 1e-3;

/// What the plant has seen. Every received datagram lands in exactly one of
/// `set_points`, `resets`, `pings`, `stale`, `rejected`, `auth_failed`,
/// `replayed`, `foreign`, `beyond_limits` or one `malformed_*`
/// ([`Counters::accounted`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Datagrams received.
    pub received: u64,
    /// `SetPoint`s that stepped the scene.
    pub set_points: u64,
    /// `Reset`s applied.
    pub resets: u64,
    /// `Ping`s answered.
    pub pings: u64,
    /// `SetPoint`s with a `seq` at or below the last accepted one.
    pub stale: u64,
    /// `SetPoint`s whose tick was not the previous tick + 1.
    pub tick_gaps: u64,
    /// Well-formed commands the scene refused (e.g. |Θ| ≥ 90°).
    pub rejected: u64,
    /// Malformed: wrong length.
    pub malformed_length: u64,
    /// Malformed: bad magic.
    pub malformed_magic: u64,
    /// Malformed: unsupported version.
    pub malformed_version: u64,
    /// Malformed: unknown kind (or a reply sent to the plant).
    pub malformed_kind: u64,
    /// Malformed: a NaN or infinite value.
    pub malformed_non_finite: u64,
    /// Malformed: non-zero padding or unknown flags.
    pub malformed_padding: u64,
    /// Version 2: failed authentication (wrong key, altered, forged).
    pub auth_failed: u64,
    /// Version 2: a `seq` accepted before (replayed or duplicated).
    pub replayed: u64,
    /// From an address that does not own the plant.
    pub foreign: u64,
    /// Set-points (or reset poses) beyond the plant's limits.
    pub beyond_limits: u64,
    /// Version notices sent (for datagrams of the other version).
    pub notices: u64,
    /// Times the watchdog took over (the owner's commands stopped).
    pub watchdog_stops: u64,
    /// Scene steps the watchdog made to bring the plate to rest.
    pub watchdog_steps: u64,
    /// Replies sent.
    pub replies: u64,
    /// Steps after which the object had fallen off the plate.
    pub fell_steps: u64,
}

impl Counters {
    /// The sum of the counters every datagram lands in exactly one of
    /// (equal to `received`).
    pub fn accounted(&self) -> u64 {
        self.set_points
            + self.resets
            + self.pings
            + self.stale
            + self.rejected
            + self.auth_failed
            + self.replayed
            + self.foreign
            + self.beyond_limits
            + self.malformed()
    }

    /// Sum of all `malformed_*` counters.
    pub fn malformed(&self) -> u64 {
        self.malformed_length
            + self.malformed_magic
            + self.malformed_version
            + self.malformed_kind
            + self.malformed_non_finite
            + self.malformed_padding
    }

    fn count_malformed(&mut self, e: &WireError) {
        match e {
            WireError::WrongLength { .. } => self.malformed_length += 1,
            WireError::BadMagic { .. } => self.malformed_magic += 1,
            WireError::UnsupportedVersion { .. } | WireError::VersionMismatch { .. } => {
                self.malformed_version += 1
            }
            WireError::BadTag => self.auth_failed += 1,
            WireError::Replay { .. } => self.replayed += 1,
            WireError::UnknownKind { .. } => self.malformed_kind += 1,
            WireError::NonFinite { .. } => self.malformed_non_finite += 1,
            WireError::UnknownFlags { .. } | WireError::NonZeroPadding { .. } => {
                self.malformed_padding += 1
            }
        }
    }
}

impl core::fmt::Display for Counters {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "received {} | set_points {} resets {} pings {} stale {} tick_gaps {} rejected {} | \
             malformed {} (length {}, magic {}, version {}, kind {}, non_finite {}, padding {}) | \
             auth_failed {} replayed {} foreign {} beyond_limits {} notices {} | \
             watchdog_stops {} watchdog_steps {} | replies {} fell_steps {}",
            self.received,
            self.set_points,
            self.resets,
            self.pings,
            self.stale,
            self.tick_gaps,
            self.rejected,
            self.malformed(),
            self.malformed_length,
            self.malformed_magic,
            self.malformed_version,
            self.malformed_kind,
            self.malformed_non_finite,
            self.malformed_padding,
            self.auth_failed,
            self.replayed,
            self.foreign,
            self.beyond_limits,
            self.notices,
            self.watchdog_stops,
            self.watchdog_steps,
            self.replies,
            self.fell_steps,
        )
    }
}

/// The plant's own safety settings.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantOptions {
    /// Protocol version 1 (no key) or 2 (pre-shared key).
    pub link: Link,
    /// The plant's own copy of the actuator limits: |X| \[m\], |Ẋ| \[m/s\],
    /// |Ẍ| \[m/s²\], |Θ| \[rad\], |Θ̇| \[rad/s\], |Θ̈| \[rad/s²\]. Set-points
    /// beyond them are rejected; the watchdog brakes within them.
    pub limits: [f64; 6],
    /// The owner's commands may stop this long before the watchdog takes over.
    pub watchdog: Duration,
    /// The owner must have been silent this long before another address
    /// may take the plant over with a `Reset` or `Ping`.
    pub takeover: Duration,
}

/// The paper's actuator limits (as in `configs/paper.toml`): X 15 mm,
/// 0.5 m/s, 20 m/s²; Θ 40°, 10 rad/s, 400 rad/s².
pub const PAPER_LIMITS: [f64; 6] = [
    0.015,
    0.5,
    20.0,
    40.0 * core::f64::consts::PI / 180.0,
    10.0,
    400.0,
];

impl Default for PlantOptions {
    fn default() -> Self {
        Self {
            link: Link::Plain,
            limits: PAPER_LIMITS,
            watchdog: Duration::from_millis(50),
            takeover: Duration::from_secs(1),
        }
    }
}

/// The protocol state machine around a [`Scene`].
#[derive(Debug)]
pub struct Plant {
    scene: Scene,
    gate: Gate,
    limits: [f64; 6],
    watchdog_ns: u64,
    counters: Counters,
    last_seq: Option<u64>,
    last_tick: Option<u64>,
    measured: Measured,
    fell: bool,
    lifted: bool,
    /// The watchdog has taken over since the last reset.
    watchdog: bool,
    /// The watchdog's brake is done (the plate is at rest).
    braked: bool,
    last_notice_ns: Option<u64>,
}

impl Plant {
    /// Wraps a scene (its current state is the plant's initial state),
    /// with [`PlantOptions::default`].
    pub fn new(scene: Scene) -> Plant {
        Plant::with_options(scene, PlantOptions::default())
    }

    /// Wraps a scene with these options.
    pub fn with_options(mut scene: Scene, o: PlantOptions) -> Plant {
        let measured = scene.measure();
        Plant {
            scene,
            gate: Gate::new(o.link)
                .with_limits(o.limits)
                .with_takeover_after(o.takeover.as_nanos() as u64),
            limits: o.limits,
            watchdog_ns: o.watchdog.as_nanos() as u64,
            counters: Counters::default(),
            last_seq: None,
            last_tick: None,
            measured,
            fell: false,
            lifted: false,
            watchdog: false,
            braked: false,
            last_notice_ns: None,
        }
    }

    /// The controller that owns the plant, if any.
    pub fn owner(&self) -> Option<SocketAddr> {
        self.gate.owner()
    }

    /// Whether the watchdog has taken over since the last reset.
    pub fn watchdog_active(&self) -> bool {
        self.watchdog
    }

    /// The watchdog: call it often (every millisecond or so) with the same
    /// clock as [`Plant::handle_datagram`]. Once the owner has sent nothing
    /// for longer than the watchdog timeout, each call makes one 1 ms step
    /// that brakes the plate towards rest within the plant's limits, until
    /// it is at rest. Returns whether it stepped.
    pub fn watch(&mut self, now_ns: u64) -> bool {
        let Some(idle) = self.gate.idle_ns(now_ns) else {
            return false;
        };
        if idle <= self.watchdog_ns || self.braked {
            return false;
        }
        if !self.watchdog {
            self.watchdog = true;
            self.counters.watchdog_stops += 1;
        }
        let p = self.scene.plate();
        let l = self.limits;
        let (x, x_dot, x_ddot) = brake(p.x, p.x_dot, l[0], l[2], CONTROL_PERIOD);
        let (theta, theta_dot, theta_ddot) =
            brake(p.theta, p.theta_dot, l[3], l[5], CONTROL_PERIOD);
        let end = PlateState {
            x,
            x_dot,
            x_ddot,
            theta,
            theta_dot,
            theta_ddot,
        };
        match self.scene.step(&end, CONTROL_PERIOD) {
            Ok(m) => {
                self.measured = m;
                self.fell = self.scene.fell(&self.measured);
                self.lifted = Scene::lifted(&self.measured);
                self.counters.watchdog_steps += 1;
            }
            // A scene that refuses the brake cannot be moved: stop trying.
            Err(_) => self.braked = true,
        }
        if x_dot == 0.0 && theta_dot == 0.0 {
            self.braked = true;
        }
        true
    }

    /// The counters so far.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// The scene, e.g. to inspect it in tests.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Handles one datagram from `from`, received at `now_ns` (any
    /// monotonic clock, the same as for [`Plant::watch`]): returns the
    /// datagram to send back (the encoded reply, or a version notice), or
    /// `None` for a datagram that gets none (counted by reason).
    pub fn handle_datagram(
        &mut self,
        bytes: &[u8],
        from: SocketAddr,
        now_ns: u64,
    ) -> Option<Datagram> {
        self.counters.received += 1;
        let cmd = match self.gate.admit(bytes, from, now_ns) {
            Ok(c) => c,
            Err(r) => {
                let c = &mut self.counters;
                match r {
                    Rejection::Malformed(e) => c.count_malformed(&e),
                    Rejection::Version(e) => {
                        c.count_malformed(&e);
                        // A notice for the other known version only, not
                        // for garbage that happens to start with the magic.
                        if matches!(e, WireError::VersionMismatch { .. })
                            && self
                                .last_notice_ns
                                .is_none_or(|t| now_ns.saturating_sub(t) >= 100_000_000)
                        {
                            self.last_notice_ns = Some(now_ns);
                            c.notices += 1;
                            let seq = bytes
                                .get(8..16)
                                .and_then(|b| b.try_into().ok())
                                .map_or(0, u64::from_le_bytes);
                            return Some(self.gate.link().version_notice(seq));
                        }
                    }
                    Rejection::Auth => c.auth_failed += 1,
                    Rejection::Replay(_) => c.replayed += 1,
                    Rejection::Foreign { .. } => c.foreign += 1,
                    Rejection::BeyondLimits { .. } => c.beyond_limits += 1,
                }
                return None;
            }
        };
        // A command from the owner: the watchdog re-arms (its flag stays
        // until the next reset).
        self.braked = false;
        match self.handle(&cmd) {
            Ok(reply) => match self.gate.link().encode_reply(&reply) {
                Ok(b) => {
                    self.counters.replies += 1;
                    Some(b)
                }
                // Only a non-finite state could fail to encode; the scene
                // never produces one from finite inputs, but never crash.
                Err(_) => {
                    self.counters.rejected += 1;
                    None
                }
            },
            Err(_) => {
                self.counters.rejected += 1;
                None
            }
        }
    }

    /// Applies one decoded command and returns the reply.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] if the scene refuses the command's
    /// values (|Θ| ≥ 90°, absurd poses); the plant's state is unchanged then.
    pub fn handle(&mut self, cmd: &Command) -> Result<Reply, SimError> {
        match *cmd {
            Command::SetPoint { seq, tick, plate } => {
                if self.last_seq.is_some_and(|last| seq <= last) {
                    self.counters.stale += 1;
                    return Ok(self.reply(seq));
                }
                let end = PlateState::from(plate);
                self.measured = self.scene.step(&end, CONTROL_PERIOD)?;
                if self
                    .last_tick
                    .is_some_and(|last| tick != last.wrapping_add(1))
                {
                    self.counters.tick_gaps += 1;
                }
                self.last_tick = Some(tick);
                self.last_seq = Some(seq);
                self.counters.set_points += 1;
                self.fell = self.scene.fell(&self.measured);
                self.lifted = Scene::lifted(&self.measured);
                if self.fell {
                    self.counters.fell_steps += 1;
                }
                Ok(self.reply(seq))
            }
            Command::Reset {
                seq,
                object,
                plate_x_m,
                plate_theta_rad,
            } => {
                let plate = PlateState {
                    x: plate_x_m,
                    theta: plate_theta_rad,
                    ..PlateState::default()
                };
                self.scene
                    .reset([object.x_m, object.y_m, object.theta_rad], plate)?;
                self.measured = self.scene.measure();
                self.last_seq = Some(seq);
                self.last_tick = None;
                // A pose off the plate is accepted (the reply says so).
                self.fell = self.scene.fell(&self.measured);
                self.lifted = false;
                self.watchdog = false;
                self.counters.resets += 1;
                Ok(self.reply(seq))
            }
            Command::Ping { seq } => {
                self.counters.pings += 1;
                Ok(self.reply(seq))
            }
        }
    }

    fn reply(&self, seq: u64) -> Reply {
        let m = &self.measured;
        let valid = !self.fell;
        Reply {
            seq,
            tick: self.scene.steps(),
            plate: PlateSample::from(self.scene.plate()),
            object: if valid {
                ObjectPose {
                    x_m: m.x,
                    y_m: m.y,
                    theta_rad: m.theta,
                }
            } else {
                ObjectPose::default()
            },
            object_pose_valid: valid,
            fell: self.fell,
            lift_off: self.lifted,
            watchdog: self.watchdog,
        }
    }
}

/// One axis of the watchdog's brake: from (p, v), the velocity goes to 0
/// at up to `accel`; the position stays within ±`stroke`.
fn brake(p: f64, v: f64, stroke: f64, accel: f64, dt: f64) -> (f64, f64, f64) {
    let a = (-v / dt).clamp(-accel, accel);
    let v1 = if (v + a * dt).abs() < 1e-12 {
        0.0
    } else {
        v + a * dt
    };
    let p1 = (p + 0.5 * (v + v1) * dt).clamp(-stroke, stroke);
    (p1, v1, (v1 - v) / dt)
}

/// Serves `plant` on `socket` until `stop` is set or, with `idle_exit`,
/// until no datagram arrived for that long. Replies go to each datagram's
/// sender; between datagrams the plant's watchdog runs every millisecond.
/// Returns the final counters.
///
/// # Errors
/// [`SimError::Io`] if the socket fails (other than timeouts and the
/// "connection refused" a UDP peer's absence reports).
pub fn serve(
    socket: &UdpSocket,
    plant: &mut Plant,
    stop: &AtomicBool,
    idle_exit: Option<Duration>,
) -> Result<Counters, SimError> {
    // Poll the stop flag and run the watchdog every millisecond.
    let poll = Duration::from_millis(1);
    let t0 = Instant::now();
    let now = || t0.elapsed().as_nanos() as u64;
    let io = |source: std::io::Error| SimError::Io {
        path: socket
            .local_addr()
            .map(|a| a.to_string())
            .unwrap_or_else(|_| "udp socket".into()),
        source,
    };
    socket.set_read_timeout(Some(poll)).map_err(io)?;
    // One byte more than any valid datagram, so over-long ones are seen as such.
    let mut buf = [0u8; MAX_DATAGRAM_LEN + 1];
    let mut last_datagram = now();
    let mut last_watch = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let t = now();
        if t.saturating_sub(last_watch) >= 1_000_000 {
            last_watch = t;
            plant.watch(t);
        }
        match socket.recv_from(&mut buf) {
            Ok((n, from)) => {
                last_datagram = now();
                if let Some(reply) = plant.handle_datagram(&buf[..n], from, now()) {
                    match socket.send_to(reply.as_bytes(), from) {
                        Ok(_) => {}
                        Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {}
                        Err(e) => return Err(io(e)),
                    }
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                let idle = Duration::from_nanos(now().saturating_sub(last_datagram));
                if idle_exit.is_some_and(|limit| idle >= limit) {
                    break;
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {}
            Err(e) => return Err(io(e)),
        }
    }
    Ok(*plant.counters())
}
