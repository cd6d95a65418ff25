//! Plants the loop can drive: the built-in plate-core model, and an external
//! plant over UDP speaking the `plate-wire` protocol (the rapier scene of
//! plate-sim, or a hardware bridge).
//!
//! Both are stepped in lockstep: one [`Plant::apply`] per executed tick, one
//! 1 ms step per set-point. A stall of the control thread therefore pauses
//! simulated time instead of changing it, which keeps results independent
//! of timing (bit-identical between `--fast` and real time).

use std::net::{SocketAddr, UdpSocket};
use std::os::fd::AsRawFd;
use std::time::Duration;

use plate_core::{ContactStatus, Model, ModelParams, ObjectState, PlateState};
use plate_wire::{Command, Key, Link, MAX_DATAGRAM_LEN, Reply, WireError};

use crate::rt::now_ns;

/// The loop's step \[s\]: one tick.
pub const DT: f64 = 1e-3;

/// The contact status code logged in `/object/true` (`contact`).
pub fn contact_code(c: Option<ContactStatus>) -> u64 {
    match c {
        Some(ContactStatus::Stick) => 0,
        Some(ContactStatus::Slip) => 1,
        Some(ContactStatus::LiftOff) => 2,
        Some(ContactStatus::Fell) => 3,
        None => 4,
    }
}

/// What the plant knows about the object (simulation: the truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectTruth {
    /// Pose and velocity relative to the plate (external plants: velocity by
    /// finite differences of the reported pose).
    pub state: ObjectState,
    /// Contact status, when the plant reports it.
    pub contact: Option<ContactStatus>,
    /// Total normal force \[N\] (0 when unknown).
    pub normal_force: f64,
    /// The object's centre of mass has left the plate.
    pub fell: bool,
}

/// One measurement of the plant at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// The plate state (encoders).
    pub plate: PlateState,
    /// The object, when the plant knows it.
    pub object: Option<ObjectTruth>,
}

/// Why a plant failed.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// The built-in model rejected its parameters or a step.
    #[error("built-in model: {0}")]
    Model(#[from] plate_core::PlateError),
    /// A socket operation failed.
    #[error("plant socket {addr}: {source}")]
    Socket {
        /// The plant's address.
        addr: String,
        /// The error.
        source: std::io::Error,
    },
    /// The plant did not answer a reset.
    #[error("plant at udp://{addr} did not answer Reset within {waited_ms} ms; {hint}")]
    NoAnswer {
        /// The plant's address.
        addr: String,
        /// How long we waited.
        waited_ms: u64,
        /// What was seen instead (the last rejected datagram), or a question.
        hint: String,
    },
    /// The plant answers in the other protocol version (one end has a key,
    /// the other none).
    #[error("plant at udp://{addr}: {source}")]
    Version {
        /// The plant's address.
        addr: String,
        /// The mismatch.
        source: WireError,
    },
    /// A remote plant without a key.
    #[error(
        "--plant udp://{addr} is not on loopback: the link must be authenticated; set link.key_file in the config to the plant's pre-shared key file"
    )]
    Insecure {
        /// The plant's address.
        addr: String,
    },
    /// A message could not be encoded (non-finite value).
    #[error("cannot encode a command: {0}")]
    Wire(plate_wire::WireError),
    /// A `--plant` argument that is not understood.
    #[error("--plant {0}: expected `builtin` or `udp://HOST:PORT` (e.g. udp://127.0.0.1:47800)")]
    BadSpec(String),
}

/// A plant in lockstep with the loop.
pub trait Plant {
    /// Puts the object at rest at `start` (x, y \[m\], θ \[rad\]) and the plate
    /// level at rest; returns the first measurement.
    fn reset(&mut self, start: [f64; 3]) -> Result<Measurement, PlantError>;
    /// Sends the set-point for the end of tick `tick` and returns the
    /// measurement at the end of the step, or `None` when the plant did not
    /// answer within `wait` (the loop then holds the last measurement).
    fn apply(
        &mut self,
        tick: u64,
        setpoint: &PlateState,
        wait: Duration,
    ) -> Result<Option<Measurement>, PlantError>;
    /// A one-line description for logs.
    fn describe(&self) -> String;
    /// Datagrams that were malformed or answered an older command (external plants).
    fn rejected(&self) -> u64 {
        0
    }
}

/// The plate-core model as the plant. The actuators are ideal: the plate
/// follows each set-point exactly, and the encoders read it back exactly.
#[derive(Debug, Clone)]
pub struct BuiltinPlant {
    model: Model,
    state: ObjectState,
}

impl BuiltinPlant {
    /// A plant from model parameters (validated by plate-core).
    pub fn new(params: ModelParams) -> Result<Self, PlantError> {
        Ok(Self {
            model: Model::new(params)?,
            state: ObjectState::default(),
        })
    }
}

impl Plant for BuiltinPlant {
    fn reset(&mut self, start: [f64; 3]) -> Result<Measurement, PlantError> {
        self.model.reset();
        self.state = ObjectState::at_rest(start[0], start[1], start[2]);
        Ok(Measurement {
            plate: PlateState::default(),
            object: Some(ObjectTruth {
                state: self.state,
                contact: Some(ContactStatus::Stick),
                normal_force: 0.0,
                fell: false,
            }),
        })
    }

    fn apply(
        &mut self,
        _tick: u64,
        setpoint: &PlateState,
        _wait: Duration,
    ) -> Result<Option<Measurement>, PlantError> {
        let report = self.model.step(&mut self.state, setpoint, DT)?;
        Ok(Some(Measurement {
            plate: *setpoint,
            object: Some(ObjectTruth {
                state: self.state,
                contact: Some(report.status),
                normal_force: report.normal_force,
                fell: report.status == ContactStatus::Fell,
            }),
        }))
    }

    fn describe(&self) -> String {
        "builtin (plate-core model, ideal actuators)".into()
    }
}

/// Resets sent, 100 ms apart, before a plant is called silent: 2.5 s, more
/// than a plate-sim plant's takeover (1 s). Such a plant serves one
/// controller at a time and takes the next one once the last has been
/// silent that long, so a run started right after another one is answered
/// after about a second.
const RESET_TRIES: u64 = 25;

/// An external plant over UDP (plate-wire protocol). Binds an ephemeral
/// port on the loopback interface unless the plant's address is elsewhere.
///
/// With a [`Link::Keyed`] link every datagram is authenticated (protocol
/// version 2) and the sequence numbers start at the wall clock in ns, so
/// they are fresh for a plant that served an earlier session.
#[derive(Debug)]
pub struct UdpPlant {
    sock: UdpSocket,
    addr: SocketAddr,
    link: Link,
    seq: u64,
    last_pose: Option<(u64, [f64; 3])>,
    rejected: u64,
    last_rejection: Option<WireError>,
    buf: [u8; MAX_DATAGRAM_LEN + 1],
}

/// Reads a pre-shared key file (hex). The error names the file, never the key.
pub fn read_key_file(path: &std::path::Path) -> Result<Key, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read key file {}: {e}", path.display()))?;
    Key::from_hex(&text).map_err(|e| format!("key file {}: {e}", path.display()))
}

impl UdpPlant {
    /// Connects to `udp://HOST:PORT`, speaking protocol version 1 for
    /// [`Link::Plain`] (loopback only) and version 2 for [`Link::Keyed`].
    pub fn connect(spec: &str, link: Link) -> Result<Self, PlantError> {
        let rest = spec
            .strip_prefix("udp://")
            .ok_or_else(|| PlantError::BadSpec(spec.into()))?;
        let addr: SocketAddr = rest.parse().map_err(|_| PlantError::BadSpec(spec.into()))?;
        if link == Link::Plain && !addr.ip().is_loopback() {
            return Err(PlantError::Insecure {
                addr: addr.to_string(),
            });
        }
        let seq = match link {
            Link::Plain => 0,
            Link::Keyed(_) => std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos() as u64)
                .unwrap_or(0),
        };
        let local = if addr.ip().is_loopback() {
            if addr.is_ipv4() {
                "127.0.0.1:0"
            } else {
                "[::1]:0"
            }
        } else if addr.is_ipv4() {
            "0.0.0.0:0"
        } else {
            "[::]:0"
        };
        let err = |source| PlantError::Socket {
            addr: addr.to_string(),
            source,
        };
        let sock = UdpSocket::bind(local).map_err(err)?;
        sock.connect(addr).map_err(err)?;
        sock.set_nonblocking(true).map_err(err)?;
        Ok(Self {
            sock,
            addr,
            link,
            seq,
            last_pose: None,
            rejected: 0,
            last_rejection: None,
            buf: [0; MAX_DATAGRAM_LEN + 1],
        })
    }

    fn send(&mut self, cmd: &Command) -> Result<(), PlantError> {
        let d = self.link.encode_command(cmd).map_err(PlantError::Wire)?;
        match self.sock.send(d.as_bytes()) {
            Ok(_) => Ok(()),
            // A plant that is not (yet) listening gives ECONNREFUSED on a
            // connected UDP socket: that is "no answer", not a failure.
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => Ok(()),
            Err(source) => Err(PlantError::Socket {
                addr: self.addr.to_string(),
                source,
            }),
        }
    }

    /// Waits up to `wait` for the reply to `seq`; older replies and
    /// malformed datagrams are counted and skipped.
    fn recv(&mut self, seq: u64, wait: Duration) -> Result<Option<Reply>, PlantError> {
        let end = now_ns() + wait.as_nanos() as u64;
        loop {
            // Drain what is there without blocking.
            match self.sock.recv(&mut self.buf) {
                Ok(n) => {
                    match self.link.decode_reply(&self.buf[..n]) {
                        Ok(r) if r.seq == seq => return Ok(Some(r)),
                        Ok(_) => self.rejected += 1,
                        Err(e) => {
                            self.rejected += 1;
                            self.last_rejection = Some(e);
                        }
                    }
                    continue;
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock
                            | std::io::ErrorKind::ConnectionRefused
                            | std::io::ErrorKind::Interrupted
                    ) => {}
                Err(source) => {
                    return Err(PlantError::Socket {
                        addr: self.addr.to_string(),
                        source,
                    });
                }
            }
            let now = now_ns();
            if now >= end {
                return Ok(None);
            }
            crate::rt::wait_readable(self.sock.as_raw_fd(), end - now);
        }
    }

    fn measurement(&mut self, tick: u64, r: &Reply) -> Measurement {
        let plate = PlateState::from(r.plate);
        let object = if r.object_pose_valid {
            let pose = [r.object.x_m, r.object.y_m, r.object.theta_rad];
            let (vx, vy, omega) = match self.last_pose {
                Some((t, q)) if tick > t => {
                    let h = (tick - t) as f64 * DT;
                    (
                        (pose[0] - q[0]) / h,
                        (pose[1] - q[1]) / h,
                        (pose[2] - q[2]) / h,
                    )
                }
                _ => (0.0, 0.0, 0.0),
            };
            self.last_pose = Some((tick, pose));
            Some(ObjectTruth {
                state: ObjectState {
                    x: pose[0],
                    y: pose[1],
                    theta: pose[2],
                    vx,
                    vy,
                    omega,
                },
                contact: if r.fell {
                    Some(ContactStatus::Fell)
                } else if r.lift_off {
                    Some(ContactStatus::LiftOff)
                } else {
                    None
                },
                normal_force: 0.0,
                fell: r.fell,
            })
        } else {
            None
        };
        Measurement { plate, object }
    }
}

impl Plant for UdpPlant {
    fn reset(&mut self, start: [f64; 3]) -> Result<Measurement, PlantError> {
        // Tries 100 ms apart: the plant may still be starting, or still
        // owned by the controller before us (see RESET_TRIES).
        for _ in 0..RESET_TRIES {
            self.seq += 1;
            let seq = self.seq;
            self.send(&Command::Reset {
                seq,
                object: plate_wire::ObjectPose {
                    x_m: start[0],
                    y_m: start[1],
                    theta_rad: start[2],
                },
                plate_x_m: 0.0,
                plate_theta_rad: 0.0,
            })?;
            if let Some(r) = self.recv(seq, Duration::from_millis(100))? {
                self.last_pose = None;
                return Ok(self.measurement(0, &r));
            }
            if let Some(
                e @ (WireError::VersionMismatch { .. } | WireError::UnsupportedVersion { .. }),
            ) = self.last_rejection
            {
                return Err(PlantError::Version {
                    addr: self.addr.to_string(),
                    source: e,
                });
            }
        }
        let hint = match self.last_rejection {
            Some(e) => format!("its last datagram was rejected: {e}"),
            None => format!(
                "is it running{}?",
                if self.link == Link::Plain {
                    ""
                } else {
                    ", with the same key file"
                }
            ),
        };
        Err(PlantError::NoAnswer {
            addr: self.addr.to_string(),
            waited_ms: RESET_TRIES * 100,
            hint,
        })
    }

    fn apply(
        &mut self,
        tick: u64,
        sp: &PlateState,
        wait: Duration,
    ) -> Result<Option<Measurement>, PlantError> {
        self.seq += 1;
        let seq = self.seq;
        self.send(&Command::SetPoint {
            seq,
            tick,
            plate: plate_wire::PlateSample::from(*sp),
        })?;
        // A plant whose own watchdog took over (the `watchdog` flag, set
        // until the next Reset) no longer follows the set-points: its replies
        // are not used, so the loop faults on the silence within
        // `plant_timeout_ms` like for a silent plant.
        Ok(self
            .recv(seq, wait)?
            .filter(|r| !r.watchdog)
            .map(|r| self.measurement(tick + 1, &r)))
    }

    fn describe(&self) -> String {
        match self.link {
            Link::Plain => format!("udp://{} (plate-wire v1, unauthenticated)", self.addr),
            Link::Keyed(_) => format!(
                "udp://{} (plate-wire v2, HMAC-SHA256 pre-shared key)",
                self.addr
            ),
        }
    }

    fn rejected(&self) -> u64 {
        self.rejected
    }
}
