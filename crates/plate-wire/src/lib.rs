//! # plate-wire
//!
//! The hyper plate's plant socket protocol: fixed-size, little-endian
//! datagrams (meant for UDP on loopback) between a controller and a plant
//! (the rapier scene in `plate-sim`, or hardware later). This crate is a pure
//! codec: no I/O, no allocation, no clock; `#![no_std]` outside its tests.
//!
//! Version 2 appends a 16-byte HMAC-SHA256 tag to every datagram under a
//! pre-shared key; see [`Link`], [`ReplayWindow`] and the plant-side
//! [`Gate`] (ownership, freshness, limits).
//!
//! Two directions, one datagram size each (version 1; version 2 adds the tag):
//! - controller → plant: a [`Command`], always [`COMMAND_LEN`] = 72 bytes;
//! - plant → controller: a [`Reply`], always [`REPLY_LEN`] = 104 bytes.
//!
//! The plant answers every valid command with exactly one [`Reply`] that
//! echoes the command's `seq`. A datagram that fails [`Command::decode`] gets
//! no reply (the plant counts it).
//!
//! All quantities are SI (m, m/s, m/s², rad, rad/s, rad/s²), in the plate
//! frame Σm of the project's docs/CONVENTIONS.md: x along the bar, Θ the roll about it,
//! object pose (x, y, θ) = centre of mass and heading on the plate, θ
//! counter-clockwise seen from +z.
//!
//! ## Layout
//!
//! Every integer and every `f64` (IEEE 754 binary64) is little-endian.
//! Offsets are in bytes.
//!
//! Header, common to all datagrams:
//!
//! | offset | size | type | field |
//! |---|---|---|---|
//! | 0 | 4 | `[u8; 4]` | magic, [`MAGIC`] = `b"HPLT"` |
//! | 4 | 2 | `u16` | protocol version: [`VERSION`] = 1 (no key) or [`VERSION_AUTH`] = 2 (pre-shared key, see [`Link`]) |
//! | 6 | 2 | `u16` | kind, see below |
//! | 8 | 8 | `u64` | `seq`: sequence number (commands: chosen by the controller; replies: echo of the command's) |
//!
//! Kinds: 1 = `SetPoint`, 2 = `Reset`, 3 = `Ping` (commands, 72 bytes),
//! 0x8001 = `Reply` (plant → controller, 104 bytes).
//!
//! `SetPoint` (kind 1): the plate's state at the end of the next 1 ms step.
//!
//! | offset | size | type | field |
//! |---|---|---|---|
//! | 16 | 8 | `u64` | `tick`: the controller's tick index (1 kHz) |
//! | 24 | 8 | `f64` | X \[m\] |
//! | 32 | 8 | `f64` | Ẋ \[m/s\] |
//! | 40 | 8 | `f64` | Ẍ \[m/s²\] |
//! | 48 | 8 | `f64` | Θ \[rad\] |
//! | 56 | 8 | `f64` | Θ̇ \[rad/s\] |
//! | 64 | 8 | `f64` | Θ̈ \[rad/s²\] |
//!
//! `Reset` (kind 2): put the object at a pose, the plate at (X, Θ) at rest.
//!
//! | offset | size | type | field |
//! |---|---|---|---|
//! | 16 | 8 | `f64` | object x \[m\] |
//! | 24 | 8 | `f64` | object y \[m\] |
//! | 32 | 8 | `f64` | object θ \[rad\] |
//! | 40 | 8 | `f64` | plate X \[m\] |
//! | 48 | 8 | `f64` | plate Θ \[rad\] |
//! | 56 | 16 | zeros | padding, must be zero |
//!
//! `Ping` (kind 3): bytes 16..72 are padding and must be zero.
//!
//! `Reply` (kind 0x8001):
//!
//! | offset | size | type | field |
//! |---|---|---|---|
//! | 16 | 8 | `u64` | `tick`: the plant's step count since its last reset |
//! | 24 | 48 | 6 × `f64` | measured plate X, Ẋ, Ẍ, Θ, Θ̇, Θ̈ (as in `SetPoint`) |
//! | 72 | 24 | 3 × `f64` | object x \[m\], y \[m\], θ \[rad\] (zeros when not valid) |
//! | 96 | 4 | `u32` | flags: bit 0 `object_pose_valid`, bit 1 `fell`, bit 2 `lift_off`, bit 3 `watchdog`; other bits zero |
//! | 100 | 4 | zeros | padding, must be zero |
//!
//! ## Validation
//!
//! `decode` checks, in this order: at least the 8 header bytes, the magic,
//! the version (known, and the one this end speaks: [`WireError::VersionMismatch`]
//! otherwise), the exact length, version 2's tag (see [`Link`]), the kind (and that it belongs to the decoder's direction), every `f64` is
//! finite, flags carry no unknown bit, padding is zero. The first failure is
//! returned as a [`WireError`] that names it. `encode` refuses non-finite
//! values, so a valid message always round-trips bit for bit.
//!
//! ```
//! use plate_wire::{Command, PlateSample, COMMAND_LEN};
//! let cmd = Command::SetPoint { seq: 7, tick: 7, plate: PlateSample { x_m: 0.01, ..Default::default() } };
//! let bytes: [u8; COMMAND_LEN] = cmd.encode().unwrap();
//! assert_eq!(Command::decode(&bytes).unwrap(), cmd);
//! assert!(Command::decode(&bytes[..10]).is_err());
//! ```
#![cfg_attr(not(test), no_std)]

use thiserror::Error;

/// The 4 magic bytes that open every datagram.
pub const MAGIC: [u8; 4] = *b"HPLT";
/// Protocol version 1: no authentication, for loopback only.
pub const VERSION: u16 = 1;
/// Protocol version 2: every datagram ends with a [`TAG_LEN`]-byte
/// HMAC-SHA256 tag over everything before it, under a pre-shared [`Key`]
/// (see [`Link`]).
pub const VERSION_AUTH: u16 = 2;
/// Length of a version 2 authentication tag \[bytes\] (HMAC-SHA256, truncated).
pub const TAG_LEN: usize = 16;
/// Length of every controller → plant datagram \[bytes\].
pub const COMMAND_LEN: usize = 72;
/// Length of every plant → controller datagram \[bytes\].
pub const REPLY_LEN: usize = 104;
/// Length of a version 2 controller → plant datagram \[bytes\].
pub const COMMAND_LEN_AUTH: usize = COMMAND_LEN + TAG_LEN;
/// Length of a version 2 plant → controller datagram \[bytes\].
pub const REPLY_LEN_AUTH: usize = REPLY_LEN + TAG_LEN;
/// A receive buffer of this size holds any valid datagram of either
/// direction and version (one byte more lets an over-long one be detected
/// as such).
pub const MAX_DATAGRAM_LEN: usize = REPLY_LEN_AUTH;

mod auth;
pub use auth::{Datagram, Gate, GateCounters, Key, KeyError, Link, Rejection, ReplayWindow};

/// Wire value of the `kind` field of a `SetPoint` command.
pub const KIND_SET_POINT: u16 = 1;
/// Wire value of the `kind` field of a `Reset` command.
pub const KIND_RESET: u16 = 2;
/// Wire value of the `kind` field of a `Ping` command.
pub const KIND_PING: u16 = 3;
/// Wire value of the `kind` field of a `Reply`.
pub const KIND_REPLY: u16 = 0x8001;
/// Wire value of the `kind` field of a version notice: the 16-byte header
/// alone, in the plant's version, that a plant sends back (rate-limited)
/// for a datagram of the other version, so that the controller can name
/// the mismatch ([`Link::version_notice`]).
pub const KIND_VERSION_NOTICE: u16 = 0x8002;

const FLAG_POSE_VALID: u32 = 1 << 0;
const FLAG_FELL: u32 = 1 << 1;
const FLAG_LIFT_OFF: u32 = 1 << 2;
const FLAG_WATCHDOG: u32 = 1 << 3;
const KNOWN_FLAGS: u32 = FLAG_POSE_VALID | FLAG_FELL | FLAG_LIFT_OFF | FLAG_WATCHDOG;

/// What is wrong with a datagram (decode) or a message (encode).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum WireError {
    /// The datagram does not have the one length its direction allows.
    #[error("datagram is {actual} bytes long, expected exactly {expected} bytes")]
    WrongLength {
        /// The length this direction requires ([`COMMAND_LEN`] or [`REPLY_LEN`]).
        expected: usize,
        /// The length received.
        actual: usize,
    },
    /// The first 4 bytes are not [`MAGIC`].
    #[error("bad magic {found:02x?}, expected {MAGIC:02x?} (\"HPLT\")")]
    BadMagic {
        /// The 4 bytes found.
        found: [u8; 4],
    },
    /// The version field is neither [`VERSION`] nor [`VERSION_AUTH`].
    #[error(
        "unsupported protocol version {found}, this build speaks version {VERSION} (no key) and {VERSION_AUTH} (pre-shared key)"
    )]
    UnsupportedVersion {
        /// The version found.
        found: u16,
    },
    /// The peer speaks the other version than this end: one has a key and
    /// the other has none.
    #[error(
        "protocol version mismatch: the peer sent version {found} ({}), this end speaks version {expected} ({}); give both ends the same key file, or neither",
        version_name(*found),
        version_name(*expected)
    )]
    VersionMismatch {
        /// The version found.
        found: u16,
        /// The version this end is configured for.
        expected: u16,
    },
    /// A version 2 datagram whose tag does not match.
    #[error("authentication tag does not match: wrong key, or the datagram was altered or forged")]
    BadTag,
    /// A version 2 command whose `seq` was already accepted or is older
    /// than the receive window.
    #[error(
        "seq {seq} is not fresh (highest accepted {highest}, window {window}): a replayed or duplicated datagram"
    )]
    Replay {
        /// The `seq` found.
        seq: u64,
        /// The highest `seq` accepted so far.
        highest: u64,
        /// The window size.
        window: u64,
    },
    /// The kind field is not one of this direction's kinds.
    #[error("unknown message kind {found:#06x} for {direction}, allowed: {allowed}")]
    UnknownKind {
        /// The kind found.
        found: u16,
        /// "a command" or "a reply".
        direction: &'static str,
        /// The kinds allowed in this direction, for the message.
        allowed: &'static str,
    },
    /// A floating-point field is NaN or infinite.
    #[error("field `{field}` is {value}, every f64 field must be finite")]
    NonFinite {
        /// The field's name.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// The flags word has bits outside bits 0..=3.
    #[error(
        "unknown flag bits {bits:#010x} set, only bits 0 (object_pose_valid), 1 (fell), 2 (lift_off), 3 (watchdog) are defined"
    )]
    UnknownFlags {
        /// The unknown bits.
        bits: u32,
    },
    /// A padding byte is not zero.
    #[error("padding byte at offset {offset} is {value:#04x}, padding must be zero")]
    NonZeroPadding {
        /// Byte offset in the datagram.
        offset: usize,
        /// The byte found.
        value: u8,
    },
}

fn version_name(v: u16) -> &'static str {
    match v {
        VERSION => "unauthenticated",
        VERSION_AUTH => "authenticated with a pre-shared key",
        _ => "unknown",
    }
}

/// The plate's kinematic state on the wire: X along the bar, Θ the roll.
/// SI units, as the field names say. The same type is logged by plate-log
/// (feature `serde`). It converts to and from [`plate_core::PlateState`]
/// with `From`, field for field, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlateSample {
    /// X \[m\].
    pub x_m: f64,
    /// Ẋ \[m/s\].
    pub x_dot_m_s: f64,
    /// Ẍ \[m/s²\].
    pub x_ddot_m_s2: f64,
    /// Θ \[rad\].
    pub theta_rad: f64,
    /// Θ̇ \[rad/s\].
    pub theta_dot_rad_s: f64,
    /// Θ̈ \[rad/s²\].
    pub theta_ddot_rad_s2: f64,
}

impl From<plate_core::PlateState> for PlateSample {
    fn from(p: plate_core::PlateState) -> Self {
        PlateSample {
            x_m: p.x,
            x_dot_m_s: p.x_dot,
            x_ddot_m_s2: p.x_ddot,
            theta_rad: p.theta,
            theta_dot_rad_s: p.theta_dot,
            theta_ddot_rad_s2: p.theta_ddot,
        }
    }
}

impl From<PlateSample> for plate_core::PlateState {
    fn from(p: PlateSample) -> Self {
        plate_core::PlateState {
            x: p.x_m,
            x_dot: p.x_dot_m_s,
            x_ddot: p.x_ddot_m_s2,
            theta: p.theta_rad,
            theta_dot: p.theta_dot_rad_s,
            theta_ddot: p.theta_ddot_rad_s2,
        }
    }
}

impl PlateSample {
    const FIELDS: [&'static str; 6] = [
        "plate.x_m",
        "plate.x_dot_m_s",
        "plate.x_ddot_m_s2",
        "plate.theta_rad",
        "plate.theta_dot_rad_s",
        "plate.theta_ddot_rad_s2",
    ];

    fn to_array(self) -> [f64; 6] {
        [
            self.x_m,
            self.x_dot_m_s,
            self.x_ddot_m_s2,
            self.theta_rad,
            self.theta_dot_rad_s,
            self.theta_ddot_rad_s2,
        ]
    }

    fn from_array(a: [f64; 6]) -> Self {
        Self {
            x_m: a[0],
            x_dot_m_s: a[1],
            x_ddot_m_s2: a[2],
            theta_rad: a[3],
            theta_dot_rad_s: a[4],
            theta_ddot_rad_s2: a[5],
        }
    }
}

/// An object pose in the plate frame Σm: centre of mass and heading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectPose {
    /// x \[m\].
    pub x_m: f64,
    /// y \[m\].
    pub y_m: f64,
    /// θ \[rad\], counter-clockwise seen from +z.
    pub theta_rad: f64,
}

/// A controller → plant message ([`COMMAND_LEN`] bytes on the wire).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Move the plate: its state at the end of the next 1 ms step; the
    /// plant steps once and replies with what it measured.
    SetPoint {
        /// Sequence number, echoed in the reply.
        seq: u64,
        /// The controller's tick index (1 kHz).
        tick: u64,
        /// The plate's target state.
        plate: PlateSample,
    },
    /// Restart the plant: object at `object` at rest on the plate, plate at
    /// (`plate_x_m`, `plate_theta_rad`) at rest; the plant's tick restarts at 0.
    Reset {
        /// Sequence number, echoed in the reply.
        seq: u64,
        /// The object's pose after the reset.
        object: ObjectPose,
        /// Plate X after the reset \[m\].
        plate_x_m: f64,
        /// Plate Θ after the reset \[rad\].
        plate_theta_rad: f64,
    },
    /// Ask for a reply without moving anything.
    Ping {
        /// Sequence number, echoed in the reply.
        seq: u64,
    },
}

/// A plant → controller message ([`REPLY_LEN`] bytes on the wire).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reply {
    /// The `seq` of the command this answers.
    pub seq: u64,
    /// The plant's step count since its last reset.
    pub tick: u64,
    /// The plate's measured state.
    pub plate: PlateSample,
    /// The object's measured pose (all zeros when `object_pose_valid` is false).
    pub object: ObjectPose,
    /// The object's pose was measured (e.g. not occluded, not fallen off).
    pub object_pose_valid: bool,
    /// The object's centre of mass has left the plate.
    pub fell: bool,
    /// The object lost (part of) its contact with the plate this step.
    pub lift_off: bool,
    /// The plant's own watchdog took over since the last `Reset`: the
    /// commands stopped for longer than its timeout, and it brought the
    /// plate to rest within its own limits (set until the next `Reset`).
    pub watchdog: bool,
}

impl Command {
    /// The command's sequence number.
    pub fn seq(&self) -> u64 {
        match *self {
            Command::SetPoint { seq, .. } | Command::Reset { seq, .. } | Command::Ping { seq } => {
                seq
            }
        }
    }

    /// Encodes the command as one [`COMMAND_LEN`]-byte datagram.
    ///
    /// # Errors
    /// [`WireError::NonFinite`] if any `f64` field is NaN or infinite.
    pub fn encode(&self) -> Result<[u8; COMMAND_LEN], WireError> {
        self.encode_as(VERSION)
    }

    pub(crate) fn encode_as(&self, version: u16) -> Result<[u8; COMMAND_LEN], WireError> {
        let mut w = Writer::<COMMAND_LEN>::new(version);
        match *self {
            Command::SetPoint { seq, tick, plate } => {
                w.header(KIND_SET_POINT, seq);
                w.u64(tick);
                for (v, name) in plate.to_array().into_iter().zip(PlateSample::FIELDS) {
                    w.f64(v, name)?;
                }
            }
            Command::Reset {
                seq,
                object,
                plate_x_m,
                plate_theta_rad,
            } => {
                w.header(KIND_RESET, seq);
                w.f64(object.x_m, "object.x_m")?;
                w.f64(object.y_m, "object.y_m")?;
                w.f64(object.theta_rad, "object.theta_rad")?;
                w.f64(plate_x_m, "plate_x_m")?;
                w.f64(plate_theta_rad, "plate_theta_rad")?;
            }
            Command::Ping { seq } => w.header(KIND_PING, seq),
        }
        Ok(w.buf)
    }

    /// Decodes and validates one controller → plant datagram.
    ///
    /// # Errors
    /// The first thing found wrong, in the order of the crate docs'
    /// "Validation" section: header length, magic, version 1 (a version 2
    /// datagram needs [`Link::decode_command`]), length, kind (a reply's kind is
    /// rejected here too), non-finite values, non-zero padding.
    pub fn decode(bytes: &[u8]) -> Result<Command, WireError> {
        Link::Plain.decode_command(bytes)
    }

    /// Decodes the first [`COMMAND_LEN`] bytes, whose header was checked.
    pub(crate) fn decode_body(bytes: &[u8]) -> Result<Command, WireError> {
        let mut r = Reader::new(bytes, COMMAND_LEN)?;
        let kind = r.header()?;
        let seq = r.u64();
        let cmd = match kind {
            KIND_SET_POINT => {
                let tick = r.u64();
                let mut a = [0.0; 6];
                for (v, name) in a.iter_mut().zip(PlateSample::FIELDS) {
                    *v = r.f64(name)?;
                }
                Command::SetPoint {
                    seq,
                    tick,
                    plate: PlateSample::from_array(a),
                }
            }
            KIND_RESET => Command::Reset {
                seq,
                object: ObjectPose {
                    x_m: r.f64("object.x_m")?,
                    y_m: r.f64("object.y_m")?,
                    theta_rad: r.f64("object.theta_rad")?,
                },
                plate_x_m: r.f64("plate_x_m")?,
                plate_theta_rad: r.f64("plate_theta_rad")?,
            },
            KIND_PING => Command::Ping { seq },
            found => {
                return Err(WireError::UnknownKind {
                    found,
                    direction: "a command",
                    allowed: "1 (SetPoint), 2 (Reset), 3 (Ping)",
                });
            }
        };
        r.padding()?;
        Ok(cmd)
    }
}

impl Reply {
    /// Encodes the reply as one [`REPLY_LEN`]-byte datagram.
    ///
    /// # Errors
    /// [`WireError::NonFinite`] if any `f64` field is NaN or infinite.
    pub fn encode(&self) -> Result<[u8; REPLY_LEN], WireError> {
        self.encode_as(VERSION)
    }

    pub(crate) fn encode_as(&self, version: u16) -> Result<[u8; REPLY_LEN], WireError> {
        let mut w = Writer::<REPLY_LEN>::new(version);
        w.header(KIND_REPLY, self.seq);
        w.u64(self.tick);
        for (v, name) in self.plate.to_array().into_iter().zip(PlateSample::FIELDS) {
            w.f64(v, name)?;
        }
        w.f64(self.object.x_m, "object.x_m")?;
        w.f64(self.object.y_m, "object.y_m")?;
        w.f64(self.object.theta_rad, "object.theta_rad")?;
        let mut flags = 0;
        if self.object_pose_valid {
            flags |= FLAG_POSE_VALID;
        }
        if self.fell {
            flags |= FLAG_FELL;
        }
        if self.lift_off {
            flags |= FLAG_LIFT_OFF;
        }
        if self.watchdog {
            flags |= FLAG_WATCHDOG;
        }
        w.u32(flags);
        Ok(w.buf)
    }

    /// Decodes and validates one plant → controller datagram.
    ///
    /// # Errors
    /// The first thing found wrong: length, magic, version, kind (only
    /// [`KIND_REPLY`] is allowed), non-finite values, unknown flag bits,
    /// non-zero padding.
    pub fn decode(bytes: &[u8]) -> Result<Reply, WireError> {
        Link::Plain.decode_reply(bytes)
    }

    /// Decodes the first [`REPLY_LEN`] bytes, whose header was checked.
    pub(crate) fn decode_body(bytes: &[u8]) -> Result<Reply, WireError> {
        let mut r = Reader::new(bytes, REPLY_LEN)?;
        let kind = r.header()?;
        if kind != KIND_REPLY {
            return Err(WireError::UnknownKind {
                found: kind,
                direction: "a reply",
                allowed: "0x8001 (Reply)",
            });
        }
        let seq = r.u64();
        let tick = r.u64();
        let mut a = [0.0; 6];
        for (v, name) in a.iter_mut().zip(PlateSample::FIELDS) {
            *v = r.f64(name)?;
        }
        let object = ObjectPose {
            x_m: r.f64("object.x_m")?,
            y_m: r.f64("object.y_m")?,
            theta_rad: r.f64("object.theta_rad")?,
        };
        let flags = r.u32();
        if flags & !KNOWN_FLAGS != 0 {
            return Err(WireError::UnknownFlags {
                bits: flags & !KNOWN_FLAGS,
            });
        }
        r.padding()?;
        Ok(Reply {
            seq,
            tick,
            plate: PlateSample::from_array(a),
            object,
            object_pose_valid: flags & FLAG_POSE_VALID != 0,
            fell: flags & FLAG_FELL != 0,
            lift_off: flags & FLAG_LIFT_OFF != 0,
            watchdog: flags & FLAG_WATCHDOG != 0,
        })
    }
}

/// Sequential little-endian writer into a zeroed fixed-size buffer.
struct Writer<const N: usize> {
    buf: [u8; N],
    at: usize,
    version: u16,
}

impl<const N: usize> Writer<N> {
    fn new(version: u16) -> Self {
        Self {
            buf: [0; N],
            at: 0,
            version,
        }
    }

    fn put(&mut self, b: &[u8]) {
        self.buf[self.at..self.at + b.len()].copy_from_slice(b);
        self.at += b.len();
    }

    fn header(&mut self, kind: u16, seq: u64) {
        self.put(&MAGIC);
        self.put(&self.version.to_le_bytes());
        self.put(&kind.to_le_bytes());
        self.u64(seq);
    }

    fn u32(&mut self, v: u32) {
        self.put(&v.to_le_bytes());
    }

    fn u64(&mut self, v: u64) {
        self.put(&v.to_le_bytes());
    }

    fn f64(&mut self, v: f64, field: &'static str) -> Result<(), WireError> {
        if !v.is_finite() {
            return Err(WireError::NonFinite { field, value: v });
        }
        self.put(&v.to_le_bytes());
        Ok(())
    }
}

/// Sequential little-endian reader over a slice whose length was checked.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8], expected: usize) -> Result<Self, WireError> {
        if bytes.len() != expected {
            return Err(WireError::WrongLength {
                expected,
                actual: bytes.len(),
            });
        }
        Ok(Self { bytes, at: 0 })
    }

    fn take<const K: usize>(&mut self) -> [u8; K] {
        let mut out = [0; K];
        out.copy_from_slice(&self.bytes[self.at..self.at + K]);
        self.at += K;
        out
    }

    /// Skips magic and version (checked by the [`Link`]); returns the kind.
    fn header(&mut self) -> Result<u16, WireError> {
        let _: [u8; 6] = self.take();
        Ok(u16::from_le_bytes(self.take()))
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }

    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }

    fn f64(&mut self, field: &'static str) -> Result<f64, WireError> {
        let v = f64::from_le_bytes(self.take());
        if v.is_finite() {
            Ok(v)
        } else {
            Err(WireError::NonFinite { field, value: v })
        }
    }

    /// Everything after the last field must be zero.
    fn padding(&self) -> Result<(), WireError> {
        match self.bytes[self.at..].iter().position(|&b| b != 0) {
            None => Ok(()),
            Some(i) => Err(WireError::NonZeroPadding {
                offset: self.at + i,
                value: self.bytes[self.at + i],
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn plate() -> PlateSample {
        PlateSample {
            x_m: 0.008,
            x_dot_m_s: -0.25,
            x_ddot_m_s2: 7.9,
            theta_rad: -0.2094,
            theta_dot_rad_s: 6.58,
            theta_ddot_rad_s2: -206.7,
        }
    }

    #[test]
    fn plate_state_conversions_are_field_for_field_and_exact() {
        let w = plate();
        let p = plate_core::PlateState::from(w);
        assert_eq!(
            [p.x, p.x_dot, p.x_ddot, p.theta, p.theta_dot, p.theta_ddot].map(f64::to_bits),
            w.to_array().map(f64::to_bits)
        );
        assert_eq!(PlateSample::from(p), w);
    }

    fn reply() -> Reply {
        Reply {
            seq: u64::MAX,
            tick: 4321,
            plate: plate(),
            object: ObjectPose {
                x_m: 0.05,
                y_m: -0.001,
                theta_rad: 2.0,
            },
            object_pose_valid: true,
            fell: false,
            lift_off: true,
            watchdog: false,
        }
    }

    fn commands() -> [Command; 3] {
        [
            Command::SetPoint {
                seq: 1,
                tick: 2,
                plate: plate(),
            },
            Command::Reset {
                seq: 3,
                object: ObjectPose {
                    x_m: 0.05,
                    y_m: 0.0,
                    theta_rad: -1.5,
                },
                plate_x_m: 0.001,
                plate_theta_rad: -0.0,
            },
            Command::Ping { seq: 0 },
        ]
    }

    #[test]
    fn layout_is_pinned() {
        // The documented offsets, checked on one encoded datagram so that the
        // crate docs and the code cannot drift apart.
        let b = Command::SetPoint {
            seq: 0x0102_0304_0506_0708,
            tick: 9,
            plate: PlateSample {
                theta_ddot_rad_s2: 1.5,
                ..Default::default()
            },
        }
        .encode()
        .unwrap();
        assert_eq!(&b[0..4], b"HPLT");
        assert_eq!(&b[4..6], &[1, 0]);
        assert_eq!(&b[6..8], &[1, 0]);
        assert_eq!(&b[8..16], &[8, 7, 6, 5, 4, 3, 2, 1]);
        assert_eq!(&b[16..24], &9u64.to_le_bytes());
        assert_eq!(&b[64..72], &1.5f64.to_le_bytes());
        let r = reply().encode().unwrap();
        assert_eq!(&r[6..8], &[0x01, 0x80]);
        assert_eq!(&r[72..80], &0.05f64.to_le_bytes());
        assert_eq!(&r[96..100], &[0b101, 0, 0, 0]);
        assert_eq!(&r[100..104], &[0; 4]);
    }

    #[test]
    fn commands_round_trip_bit_for_bit() {
        for c in commands() {
            let b = c.encode().unwrap();
            let d = Command::decode(&b).unwrap();
            assert_eq!(d, c);
            assert_eq!(d.encode().unwrap(), b);
        }
        // -0.0 keeps its sign bit.
        let Command::Reset {
            plate_theta_rad, ..
        } = Command::decode(&commands()[1].encode().unwrap()).unwrap()
        else {
            panic!("not a reset")
        };
        assert!(plate_theta_rad.is_sign_negative());
    }

    #[test]
    fn reply_round_trips_with_every_flag_combination() {
        for bits in 0..16u8 {
            let r = Reply {
                object_pose_valid: bits & 1 != 0,
                fell: bits & 2 != 0,
                lift_off: bits & 4 != 0,
                watchdog: bits & 8 != 0,
                ..reply()
            };
            let b = r.encode().unwrap();
            assert_eq!(Reply::decode(&b).unwrap(), r);
        }
    }

    #[test]
    fn wrong_length_is_rejected() {
        let b = commands()[0].encode().unwrap();
        for len in [0, 1, 15, COMMAND_LEN - 1] {
            assert_eq!(
                Command::decode(&b[..len]),
                Err(WireError::WrongLength {
                    expected: COMMAND_LEN,
                    actual: len
                })
            );
        }
        let mut long = [0u8; COMMAND_LEN + 1];
        long[..COMMAND_LEN].copy_from_slice(&b);
        assert!(matches!(
            Command::decode(&long),
            Err(WireError::WrongLength { actual: 73, .. })
        ));
        // A reply is not a command (and vice versa), by length first.
        let r = reply().encode().unwrap();
        assert!(matches!(
            Command::decode(&r),
            Err(WireError::WrongLength { .. })
        ));
        assert!(matches!(
            Reply::decode(&b),
            Err(WireError::WrongLength { .. })
        ));
    }

    #[test]
    fn bad_magic_version_kind_are_rejected() {
        let good = commands()[0].encode().unwrap();
        let mut b = good;
        b[0] = b'X';
        assert_eq!(
            Command::decode(&b),
            Err(WireError::BadMagic { found: *b"XPLT" })
        );
        let mut b = good;
        b[4..6].copy_from_slice(&3u16.to_le_bytes());
        assert_eq!(
            Command::decode(&b),
            Err(WireError::UnsupportedVersion { found: 3 })
        );
        let mut b = good;
        b[4..6].copy_from_slice(&2u16.to_le_bytes());
        assert_eq!(
            Command::decode(&b),
            Err(WireError::VersionMismatch {
                found: 2,
                expected: 1
            })
        );
        for kind in [0u16, 4, KIND_REPLY, 0xffff] {
            let mut b = good;
            b[6..8].copy_from_slice(&kind.to_le_bytes());
            assert!(matches!(
                Command::decode(&b),
                Err(WireError::UnknownKind { found, .. }) if found == kind
            ));
        }
        let mut r = reply().encode().unwrap();
        r[6..8].copy_from_slice(&KIND_SET_POINT.to_le_bytes());
        assert!(matches!(
            Reply::decode(&r),
            Err(WireError::UnknownKind { found: 1, .. })
        ));
    }

    #[test]
    fn non_finite_values_are_rejected_both_ways() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            // Decode: poke the bad value into each f64 slot of a SetPoint.
            let good = commands()[0].encode().unwrap();
            for (i, name) in PlateSample::FIELDS.iter().enumerate() {
                let mut b = good;
                let at = 24 + 8 * i;
                b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
                match Command::decode(&b) {
                    Err(WireError::NonFinite { field, .. }) => assert_eq!(field, *name),
                    other => panic!("expected NonFinite for {name}, got {other:?}"),
                }
            }
            let mut r = reply().encode().unwrap();
            r[88..96].copy_from_slice(&bad.to_le_bytes());
            assert!(matches!(
                Reply::decode(&r),
                Err(WireError::NonFinite {
                    field: "object.theta_rad",
                    ..
                })
            ));
            // Encode refuses to produce them.
            let c = Command::Reset {
                seq: 0,
                object: ObjectPose::default(),
                plate_x_m: bad,
                plate_theta_rad: 0.0,
            };
            assert!(matches!(
                c.encode(),
                Err(WireError::NonFinite {
                    field: "plate_x_m",
                    ..
                })
            ));
            let mut rp = reply();
            rp.plate.theta_dot_rad_s = bad;
            assert!(matches!(
                rp.encode(),
                Err(WireError::NonFinite {
                    field: "plate.theta_dot_rad_s",
                    ..
                })
            ));
        }
    }

    #[test]
    fn unknown_flags_and_padding_are_rejected() {
        let mut r = reply().encode().unwrap();
        r[96] |= 0b1_0000;
        assert_eq!(
            Reply::decode(&r),
            Err(WireError::UnknownFlags { bits: 0b1_0000 })
        );
        let mut r = reply().encode().unwrap();
        r[103] = 1;
        assert_eq!(
            Reply::decode(&r),
            Err(WireError::NonZeroPadding {
                offset: 103,
                value: 1
            })
        );
        let mut p = Command::Ping { seq: 5 }.encode().unwrap();
        p[40] = 0xaa;
        assert_eq!(
            Command::decode(&p),
            Err(WireError::NonZeroPadding {
                offset: 40,
                value: 0xaa
            })
        );
        let mut z = commands()[1].encode().unwrap();
        z[56] = 1;
        assert!(matches!(
            Command::decode(&z),
            Err(WireError::NonZeroPadding { offset: 56, .. })
        ));
    }

    #[test]
    fn errors_say_what_is_allowed() {
        let e = Command::decode(&[0u8; 3]).unwrap_err().to_string();
        assert!(e.contains("3 bytes") && e.contains("72"), "{e}");
        let mut b = commands()[2].encode().unwrap();
        b[6] = 9;
        let e = Command::decode(&b).unwrap_err().to_string();
        assert!(e.contains("SetPoint") && e.contains("0x0009"), "{e}");
    }

    proptest! {
        // Random bytes of any length never panic either decoder; whatever
        // decodes re-encodes to the same bytes (so the decoder accepts
        // nothing it cannot represent).
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..160)) {
            if let Ok(c) = Command::decode(&bytes) {
                prop_assert_eq!(&c.encode().unwrap()[..], &bytes[..]);
            }
            if let Ok(r) = Reply::decode(&bytes) {
                prop_assert_eq!(&r.encode().unwrap()[..], &bytes[..]);
            }
        }

        // Random datagrams with a valid header and length exercise the field
        // checks rather than stopping at the magic.
        #[test]
        fn random_bodies_with_valid_headers_never_panic(
            kind in prop_oneof![Just(1u16), Just(2), Just(3), Just(0x8001), any::<u16>()],
            body in proptest::collection::vec(any::<u8>(), REPLY_LEN),
        ) {
            for len in [COMMAND_LEN, REPLY_LEN] {
                let mut b = body[..len].to_vec();
                b[0..4].copy_from_slice(&MAGIC);
                b[4..6].copy_from_slice(&VERSION.to_le_bytes());
                b[6..8].copy_from_slice(&kind.to_le_bytes());
                if let Ok(c) = Command::decode(&b) {
                    prop_assert_eq!(&c.encode().unwrap()[..], &b[..]);
                }
                if let Ok(r) = Reply::decode(&b) {
                    prop_assert_eq!(&r.encode().unwrap()[..], &b[..]);
                }
            }
        }

        #[test]
        fn finite_set_points_round_trip(
            seq in any::<u64>(), tick in any::<u64>(),
            v in proptest::array::uniform6(-1e6f64..1e6),
        ) {
            let c = Command::SetPoint { seq, tick, plate: PlateSample::from_array(v) };
            prop_assert_eq!(Command::decode(&c.encode().unwrap()).unwrap(), c);
        }
    }
}
