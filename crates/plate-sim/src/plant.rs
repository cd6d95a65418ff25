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

use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use plate_core::PlateState;
use plate_wire::{Command, MAX_DATAGRAM_LEN, ObjectPose, PlateSample, REPLY_LEN, Reply, WireError};

use crate::error::SimError;
use crate::scene::{Measured, Scene};

/// The plant's step per `SetPoint` \[s\] (the controller's 1 kHz tick).
pub const CONTROL_PERIOD: f64 = 1e-3;

/// What the plant has seen. Every received datagram lands in exactly one of
/// `set_points`, `resets`, `pings`, `stale`, `rejected` or one `malformed_*`.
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
    /// Replies sent.
    pub replies: u64,
    /// Steps after which the object had fallen off the plate.
    pub fell_steps: u64,
}

impl Counters {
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
             replies {} fell_steps {}",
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
            self.replies,
            self.fell_steps,
        )
    }
}

/// The protocol state machine around a [`Scene`].
#[derive(Debug)]
pub struct Plant {
    scene: Scene,
    counters: Counters,
    last_seq: Option<u64>,
    last_tick: Option<u64>,
    measured: Measured,
    fell: bool,
    lifted: bool,
}

impl Plant {
    /// Wraps a scene (its current state is the plant's initial state).
    pub fn new(mut scene: Scene) -> Plant {
        let measured = scene.measure();
        Plant {
            scene,
            counters: Counters::default(),
            last_seq: None,
            last_tick: None,
            measured,
            fell: false,
            lifted: false,
        }
    }

    /// The counters so far.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// The scene, e.g. to inspect it in tests.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Handles one received datagram: returns the encoded reply, or `None`
    /// for a datagram that gets none (malformed or rejected; counted).
    pub fn handle_datagram(&mut self, bytes: &[u8]) -> Option<[u8; REPLY_LEN]> {
        self.counters.received += 1;
        let cmd = match Command::decode(bytes) {
            Ok(c) => c,
            Err(e) => {
                self.counters.count_malformed(&e);
                return None;
            }
        };
        match self.handle(&cmd) {
            Ok(reply) => match reply.encode() {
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
        }
    }
}

/// Serves `plant` on `socket` until `stop` is set or, with `idle_exit`,
/// until no datagram arrived for that long. Replies go to each datagram's
/// sender. Returns the final counters.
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
    // Poll the stop flag every 100 ms at most.
    let poll = Duration::from_millis(100);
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
    let mut idle = Duration::ZERO;
    while !stop.load(Ordering::Relaxed) {
        match socket.recv_from(&mut buf) {
            Ok((n, from)) => {
                idle = Duration::ZERO;
                if let Some(reply) = plant.handle_datagram(&buf[..n]) {
                    match socket.send_to(&reply, from) {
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
                idle += poll;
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
