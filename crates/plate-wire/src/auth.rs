//! Protocol version 2 (a pre-shared key), the choice of version ([`Link`]),
//! replay protection ([`ReplayWindow`]) and the plant's door ([`Gate`]).
//!
//! A version 2 datagram is the version 1 datagram with `version = 2` in its
//! header, followed by a [`TAG_LEN`]-byte tag: HMAC-SHA256 under the key,
//! over every byte before the tag (header and body), truncated to its first
//! 16 bytes. A command is thus [`COMMAND_LEN_AUTH`](crate::COMMAND_LEN_AUTH) = 88 bytes, a reply
//! [`REPLY_LEN_AUTH`](crate::REPLY_LEN_AUTH) = 120 bytes. The tag is checked (in constant time)
//! before any field is read.
//!
//! Freshness: the plant accepts each command `seq` once ([`ReplayWindow`]);
//! the controller accepts only the reply that echoes the `seq` of the
//! command it is waiting for, once. A controller therefore starts its `seq`
//! above anything it used before (plate-ctl: the wall clock in ns).

use core::fmt;
use core::net::SocketAddr;

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

use crate::{
    COMMAND_LEN, Command, MAGIC, MAX_DATAGRAM_LEN, REPLY_LEN, Reply, TAG_LEN, VERSION,
    VERSION_AUTH, WireError,
};

type HmacSha256 = Hmac<Sha256>;

/// Why a key is refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum KeyError {
    /// Not hex digits (after trimming white space).
    #[error("the key must be written as hex digits (0-9, a-f), found a {found:?} at position {at}")]
    NotHex {
        /// The offending character.
        found: char,
        /// Its position.
        at: usize,
    },
    /// Too short, too long, or an odd number of hex digits.
    #[error(
        "the key has {digits} hex digits; allowed: an even number from {min} to {max} (16 to 64 bytes; 64 digits = 32 bytes recommended)"
    )]
    BadLength {
        /// Hex digits found.
        digits: usize,
        /// Fewest allowed.
        min: usize,
        /// Most allowed.
        max: usize,
    },
}

/// A pre-shared key, 16 to 64 bytes. Its `Debug` never shows it.
#[derive(Clone, PartialEq, Eq)]
pub struct Key {
    bytes: [u8; 64],
    len: usize,
}

impl fmt::Debug for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Key({} bytes, redacted)", self.len)
    }
}

impl Key {
    /// Fewest key bytes.
    pub const MIN_BYTES: usize = 16;
    /// Most key bytes.
    pub const MAX_BYTES: usize = 64;

    /// A key from hex text, as stored in a key file (surrounding white
    /// space, such as a final newline, is ignored).
    ///
    /// # Errors
    /// [`KeyError`] naming what is wrong; it never contains the key.
    pub fn from_hex(text: &str) -> Result<Key, KeyError> {
        let t = text.trim();
        let digits = t.chars().count();
        let (min, max) = (2 * Self::MIN_BYTES, 2 * Self::MAX_BYTES);
        if let Some((at, found)) = t.chars().enumerate().find(|(_, c)| !c.is_ascii_hexdigit()) {
            return Err(KeyError::NotHex { found, at });
        }
        if !(min..=max).contains(&digits) || !digits.is_multiple_of(2) {
            return Err(KeyError::BadLength { digits, min, max });
        }
        let mut bytes = [0u8; 64];
        let raw = t.as_bytes();
        for (i, b) in bytes.iter_mut().take(digits / 2).enumerate() {
            let hex = |c: u8| (c as char).to_digit(16).unwrap_or(0) as u8;
            *b = hex(raw[2 * i]) << 4 | hex(raw[2 * i + 1]);
        }
        Ok(Key {
            bytes,
            len: digits / 2,
        })
    }

    fn mac(&self) -> HmacSha256 {
        // HMAC takes a key of any length.
        match HmacSha256::new_from_slice(&self.bytes[..self.len]) {
            Ok(m) => m,
            Err(_) => unreachable!("HMAC accepts keys of every length"),
        }
    }

    fn tag(&self, data: &[u8]) -> [u8; TAG_LEN] {
        let mut m = self.mac();
        m.update(data);
        let full = m.finalize().into_bytes();
        let mut t = [0u8; TAG_LEN];
        t.copy_from_slice(&full[..TAG_LEN]);
        t
    }

    fn verify(&self, data: &[u8], tag: &[u8]) -> bool {
        let mut m = self.mac();
        m.update(data);
        m.verify_truncated_left(tag).is_ok()
    }
}

/// One encoded datagram of either direction and version.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Datagram {
    buf: [u8; MAX_DATAGRAM_LEN],
    len: usize,
}

impl fmt::Debug for Datagram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Datagram({:02x?})", self.as_bytes())
    }
}

impl Datagram {
    /// The bytes to send.
    pub fn as_bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}

/// How a link is secured: which protocol version both ends speak.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Link {
    /// Version 1: no key, no tag. Loopback only.
    Plain,
    /// Version 2: every datagram tagged under this key.
    Keyed(Key),
}

impl Link {
    /// The protocol version of this link.
    pub fn version(&self) -> u16 {
        match self {
            Link::Plain => VERSION,
            Link::Keyed(_) => VERSION_AUTH,
        }
    }

    fn seal<const N: usize>(&self, body: [u8; N]) -> Datagram {
        let mut d = Datagram {
            buf: [0; MAX_DATAGRAM_LEN],
            len: N,
        };
        d.buf[..N].copy_from_slice(&body);
        if let Link::Keyed(k) = self {
            let t = k.tag(&body);
            d.buf[N..N + TAG_LEN].copy_from_slice(&t);
            d.len = N + TAG_LEN;
        }
        d
    }

    /// A version notice: the header alone (magic, this link's version,
    /// [`KIND_VERSION_NOTICE`](crate::KIND_VERSION_NOTICE), `seq`). A plant
    /// sends it back for a datagram of the other version; it carries nothing
    /// but the version, so it needs no tag, and the controller's decoder
    /// reports it as [`WireError::VersionMismatch`].
    pub fn version_notice(&self, seq: u64) -> Datagram {
        let mut d = Datagram {
            buf: [0; MAX_DATAGRAM_LEN],
            len: 16,
        };
        d.buf[..4].copy_from_slice(&MAGIC);
        d.buf[4..6].copy_from_slice(&self.version().to_le_bytes());
        d.buf[6..8].copy_from_slice(&crate::KIND_VERSION_NOTICE.to_le_bytes());
        d.buf[8..16].copy_from_slice(&seq.to_le_bytes());
        d
    }

    /// Encodes a command for this link.
    ///
    /// # Errors
    /// [`WireError::NonFinite`] if any `f64` field is NaN or infinite.
    pub fn encode_command(&self, cmd: &Command) -> Result<Datagram, WireError> {
        Ok(self.seal(cmd.encode_as(self.version())?))
    }

    /// Encodes a reply for this link.
    ///
    /// # Errors
    /// [`WireError::NonFinite`] if any `f64` field is NaN or infinite.
    pub fn encode_reply(&self, reply: &Reply) -> Result<Datagram, WireError> {
        Ok(self.seal(reply.encode_as(self.version())?))
    }

    /// Checks, in this order: at least a header's 8 bytes, the magic, the
    /// version (a known one, and this link's), the exact length, the tag;
    /// returns the body (without the tag).
    fn open<'a>(&self, bytes: &'a [u8], body_len: usize) -> Result<&'a [u8], WireError> {
        let expected = match self {
            Link::Plain => body_len,
            Link::Keyed(_) => body_len + TAG_LEN,
        };
        if bytes.len() < 8 {
            return Err(WireError::WrongLength {
                expected,
                actual: bytes.len(),
            });
        }
        let mut magic = [0u8; 4];
        magic.copy_from_slice(&bytes[..4]);
        if magic != MAGIC {
            return Err(WireError::BadMagic { found: magic });
        }
        let found = u16::from_le_bytes([bytes[4], bytes[5]]);
        if found != VERSION && found != VERSION_AUTH {
            return Err(WireError::UnsupportedVersion { found });
        }
        if found != self.version() {
            return Err(WireError::VersionMismatch {
                found,
                expected: self.version(),
            });
        }
        if bytes.len() != expected {
            return Err(WireError::WrongLength {
                expected,
                actual: bytes.len(),
            });
        }
        if let Link::Keyed(k) = self
            && !k.verify(&bytes[..body_len], &bytes[body_len..])
        {
            return Err(WireError::BadTag);
        }
        Ok(&bytes[..body_len])
    }

    /// Decodes and validates one controller → plant datagram: header,
    /// version, length and tag (see [`Link`]), then the fields as
    /// [`Command::decode`] does.
    ///
    /// # Errors
    /// The first thing found wrong.
    pub fn decode_command(&self, bytes: &[u8]) -> Result<Command, WireError> {
        Command::decode_body(self.open(bytes, COMMAND_LEN)?)
    }

    /// Decodes and validates one plant → controller datagram.
    ///
    /// # Errors
    /// The first thing found wrong.
    pub fn decode_reply(&self, bytes: &[u8]) -> Result<Reply, WireError> {
        Reply::decode_body(self.open(bytes, REPLY_LEN)?)
    }
}

/// Which command `seq` numbers were accepted: the highest, and a bitmap of
/// the [`ReplayWindow::SIZE`] below it (as IPsec does), so a datagram
/// overtaken by a later one is still accepted once, and nothing twice.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplayWindow {
    highest: Option<u64>,
    /// Bit i: `highest − i` was accepted.
    seen: u64,
}

impl ReplayWindow {
    /// How many `seq` numbers below the highest are remembered.
    pub const SIZE: u64 = 64;

    /// The highest `seq` accepted so far.
    pub fn highest(&self) -> Option<u64> {
        self.highest
    }

    /// Whether `seq` is fresh.
    ///
    /// # Errors
    /// [`WireError::Replay`] if it was accepted before or is older than
    /// the window.
    pub fn check(&self, seq: u64) -> Result<(), WireError> {
        let Some(h) = self.highest else {
            return Ok(());
        };
        let err = Err(WireError::Replay {
            seq,
            highest: h,
            window: Self::SIZE,
        });
        if seq > h {
            Ok(())
        } else if h - seq >= Self::SIZE || self.seen & (1 << (h - seq)) != 0 {
            err
        } else {
            Ok(())
        }
    }

    /// Checks `seq` and, if fresh, records it.
    ///
    /// # Errors
    /// As [`ReplayWindow::check`]; nothing is recorded then.
    pub fn accept(&mut self, seq: u64) -> Result<(), WireError> {
        self.check(seq)?;
        match self.highest {
            Some(h) if seq <= h => self.seen |= 1 << (h - seq),
            Some(h) => {
                let shift = seq - h;
                self.seen = if shift >= Self::SIZE {
                    0
                } else {
                    self.seen << shift
                } | 1;
                self.highest = Some(seq);
            }
            None => {
                self.seen = 1;
                self.highest = Some(seq);
            }
        }
        Ok(())
    }
}

/// Why the [`Gate`] turned a datagram away.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rejection {
    /// It did not decode (length, magic, kind, values, padding).
    Malformed(WireError),
    /// The peer speaks the other protocol version (or an unknown one).
    Version(WireError),
    /// Version 2: the tag does not match (wrong key, altered, forged).
    Auth,
    /// Version 2: a `seq` that is not fresh.
    Replay(WireError),
    /// From an address that does not own the plant.
    Foreign {
        /// The sender.
        from: SocketAddr,
    },
    /// A set-point (or reset pose) beyond the plant's own limits.
    BeyondLimits {
        /// The first field beyond its limit.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The limit (|value| must not exceed it).
        limit: f64,
    },
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rejection::Malformed(e) | Rejection::Version(e) | Rejection::Replay(e) => {
                write!(f, "{e}")
            }
            Rejection::Auth => write!(f, "{}", WireError::BadTag),
            Rejection::Foreign { from } => write!(
                f,
                "command from {from}, which does not own this plant (another controller's session is active)"
            ),
            Rejection::BeyondLimits {
                field,
                value,
                limit,
            } => write!(
                f,
                "`{field}` = {value} is beyond the plant's limit ±{limit}"
            ),
        }
    }
}

/// What a [`Gate`] has seen. Every datagram lands in exactly one counter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GateCounters {
    /// Commands let through.
    pub admitted: u64,
    /// Malformed datagrams.
    pub malformed: u64,
    /// Wrong protocol version.
    pub version_mismatch: u64,
    /// Failed authentication.
    pub auth_failed: u64,
    /// Replayed or duplicated (version 2).
    pub replayed: u64,
    /// From an address that does not own the plant.
    pub foreign: u64,
    /// Beyond the plant's limits.
    pub beyond_limits: u64,
}

impl GateCounters {
    /// Everything rejected.
    pub fn rejected(&self) -> u64 {
        self.malformed
            + self.version_mismatch
            + self.auth_failed
            + self.replayed
            + self.foreign
            + self.beyond_limits
    }
}

/// The plant's door: what a plant (simulated or a hardware bridge) checks
/// before acting on a datagram, with no I/O and no clock of its own.
///
/// In order: the datagram decodes on the [`Link`] (version, length, tag,
/// fields); version 2: its `seq` is fresh ([`ReplayWindow`]); it comes from
/// the owner. Ownership: a `Reset` or `Ping` that passed the checks above
/// makes its sender the owner when there is none, when it already is, or
/// when the owner has sent nothing for `takeover_ns`; any other command
/// from any other address is rejected. Last, with limits, a `SetPoint`
/// (and a `Reset`'s plate pose) must be within them: the plant does not
/// trust the controller's limiter alone.
#[derive(Debug, Clone)]
pub struct Gate {
    link: Link,
    window: ReplayWindow,
    owner: Option<SocketAddr>,
    last_ns: u64,
    takeover_ns: u64,
    limits: Option<[f64; 6]>,
    counters: GateCounters,
}

const LIMIT_FIELDS: [&str; 6] = [
    "plate.x_m",
    "plate.x_dot_m_s",
    "plate.x_ddot_m_s2",
    "plate.theta_rad",
    "plate.theta_dot_rad_s",
    "plate.theta_ddot_rad_s2",
];

impl Gate {
    /// A gate for `link`; another address may take over after 1 s of
    /// silence from the owner; no limits.
    pub fn new(link: Link) -> Gate {
        Gate {
            link,
            window: ReplayWindow::default(),
            owner: None,
            last_ns: 0,
            takeover_ns: 1_000_000_000,
            limits: None,
            counters: GateCounters::default(),
        }
    }

    /// Rejects set-points with |X|, |Ẋ|, |Ẍ|, |Θ|, |Θ̇|, |Θ̈| beyond these
    /// (SI: m, m/s, m/s², rad, rad/s, rad/s²).
    pub fn with_limits(mut self, limits: [f64; 6]) -> Gate {
        self.limits = Some(limits);
        self
    }

    /// How long the owner must be silent before another address may take
    /// the plant over with a `Reset` or `Ping` \[ns\].
    pub fn with_takeover_after(mut self, ns: u64) -> Gate {
        self.takeover_ns = ns;
        self
    }

    /// The link (to encode replies with).
    pub fn link(&self) -> &Link {
        &self.link
    }

    /// The current owner.
    pub fn owner(&self) -> Option<SocketAddr> {
        self.owner
    }

    /// How long since the owner's last admitted command \[ns\], if there is an owner.
    pub fn idle_ns(&self, now_ns: u64) -> Option<u64> {
        self.owner.map(|_| now_ns.saturating_sub(self.last_ns))
    }

    /// The counters so far.
    pub fn counters(&self) -> &GateCounters {
        &self.counters
    }

    /// Checks one datagram from `from`, received at `now_ns` (any
    /// monotonic clock); returns the command to act on.
    ///
    /// # Errors
    /// Why it was rejected (and counted).
    pub fn admit(
        &mut self,
        bytes: &[u8],
        from: SocketAddr,
        now_ns: u64,
    ) -> Result<Command, Rejection> {
        let r = self.check(bytes, from, now_ns);
        let c = &mut self.counters;
        match &r {
            Ok(_) => c.admitted += 1,
            Err(Rejection::Malformed(_)) => c.malformed += 1,
            Err(Rejection::Version(_)) => c.version_mismatch += 1,
            Err(Rejection::Auth) => c.auth_failed += 1,
            Err(Rejection::Replay(_)) => c.replayed += 1,
            Err(Rejection::Foreign { .. }) => c.foreign += 1,
            Err(Rejection::BeyondLimits { .. }) => c.beyond_limits += 1,
        }
        r
    }

    fn check(&mut self, bytes: &[u8], from: SocketAddr, now_ns: u64) -> Result<Command, Rejection> {
        let cmd = self.link.decode_command(bytes).map_err(|e| match e {
            WireError::BadTag => Rejection::Auth,
            WireError::VersionMismatch { .. } | WireError::UnsupportedVersion { .. } => {
                Rejection::Version(e)
            }
            e => Rejection::Malformed(e),
        })?;
        if matches!(self.link, Link::Keyed(_)) {
            self.window.check(cmd.seq()).map_err(Rejection::Replay)?;
        }
        let owns = self.owner == Some(from);
        let claims = matches!(cmd, Command::Reset { .. } | Command::Ping { .. });
        let vacant = match self.owner {
            None => true,
            Some(_) => now_ns.saturating_sub(self.last_ns) >= self.takeover_ns,
        };
        if !(owns || (claims && vacant)) {
            return Err(Rejection::Foreign { from });
        }
        if let Some(lim) = self.limits {
            let values = match cmd {
                Command::SetPoint { plate: p, .. } => [
                    p.x_m,
                    p.x_dot_m_s,
                    p.x_ddot_m_s2,
                    p.theta_rad,
                    p.theta_dot_rad_s,
                    p.theta_ddot_rad_s2,
                ],
                Command::Reset {
                    plate_x_m,
                    plate_theta_rad,
                    ..
                } => [plate_x_m, 0.0, 0.0, plate_theta_rad, 0.0, 0.0],
                Command::Ping { .. } => [0.0; 6],
            };
            for ((&v, &l), field) in values.iter().zip(&lim).zip(LIMIT_FIELDS) {
                if v.abs() > l {
                    return Err(Rejection::BeyondLimits {
                        field,
                        value: v,
                        limit: l,
                    });
                }
            }
        }
        if matches!(self.link, Link::Keyed(_)) {
            // Checked above; recording cannot fail now.
            let _ = self.window.accept(cmd.seq());
        }
        self.owner = Some(from);
        self.last_ns = now_ns;
        Ok(cmd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{COMMAND_LEN_AUTH, ObjectPose, PlateSample, REPLY_LEN_AUTH};

    const HEX: &str = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";

    fn key() -> Key {
        Key::from_hex(HEX).unwrap()
    }

    fn set_point(seq: u64) -> Command {
        Command::SetPoint {
            seq,
            tick: seq,
            plate: PlateSample {
                x_m: 0.001,
                ..Default::default()
            },
        }
    }

    fn addr(port: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], port))
    }

    #[test]
    fn key_parsing_and_redaction() {
        assert_eq!(Key::from_hex(&format!("  {HEX}\n")).unwrap(), key());
        assert!(matches!(
            Key::from_hex("abc"),
            Err(KeyError::BadLength { digits: 3, .. })
        ));
        assert!(matches!(
            Key::from_hex(&"0".repeat(129)),
            Err(KeyError::BadLength { .. })
        ));
        let e = Key::from_hex(&format!("{}zz", &HEX[..30])).unwrap_err();
        assert_eq!(e, KeyError::NotHex { found: 'z', at: 30 });
        let shown = format!("{:?}", key());
        assert!(
            !shown.contains("0011") && shown.contains("redacted"),
            "{shown}"
        );
    }

    #[test]
    fn v2_round_trips_and_pins_the_tag() {
        let l = Link::Keyed(key());
        let c = set_point(9);
        let d = l.encode_command(&c).unwrap();
        let b = d.as_bytes();
        assert_eq!(b.len(), COMMAND_LEN_AUTH);
        assert_eq!(&b[4..6], &[2, 0]);
        assert_eq!(l.decode_command(b).unwrap(), c);
        // The tag is HMAC-SHA256 over the 72 bytes before it, first 16 bytes.
        let mut m = HmacSha256::new_from_slice(&key().bytes[..32]).unwrap();
        m.update(&b[..COMMAND_LEN]);
        assert_eq!(&m.finalize().into_bytes()[..16], &b[COMMAND_LEN..]);
        let r = Reply {
            seq: 9,
            tick: 1,
            plate: PlateSample::default(),
            object: ObjectPose::default(),
            object_pose_valid: true,
            fell: false,
            lift_off: false,
            watchdog: false,
        };
        let d = l.encode_reply(&r).unwrap();
        assert_eq!(d.as_bytes().len(), REPLY_LEN_AUTH);
        assert_eq!(l.decode_reply(d.as_bytes()).unwrap(), r);
    }

    #[test]
    fn every_bit_flip_and_a_wrong_key_fail_the_tag() {
        let l = Link::Keyed(key());
        let good = *l
            .encode_command(&set_point(3))
            .unwrap()
            .as_bytes()
            .first_chunk::<88>()
            .unwrap();
        for bit in 0..good.len() * 8 {
            let mut b = good;
            b[bit / 8] ^= 1 << (bit % 8);
            assert!(
                l.decode_command(&b).is_err(),
                "bit {bit} flipped was accepted"
            );
            if !(4 * 8..6 * 8).contains(&bit) && bit >= 8 * 4 {
                // Past magic and version, every flip is the tag's to catch.
                assert_eq!(l.decode_command(&b), Err(WireError::BadTag), "bit {bit}");
            }
        }
        let other = Link::Keyed(Key::from_hex(&HEX.replace('0', "1")).unwrap());
        assert_eq!(other.decode_command(&good), Err(WireError::BadTag));
    }

    #[test]
    fn version_mismatch_is_named_on_both_ends() {
        let v2 = Link::Keyed(key());
        let b1 = Link::Plain.encode_command(&set_point(1)).unwrap();
        let b2 = v2.encode_command(&set_point(1)).unwrap();
        let e = v2.decode_command(b1.as_bytes()).unwrap_err();
        assert_eq!(
            e,
            WireError::VersionMismatch {
                found: 1,
                expected: 2
            }
        );
        let msg = e.to_string();
        assert!(
            msg.contains("version 1 (unauthenticated)") && msg.contains("key file"),
            "{msg}"
        );
        let e = Link::Plain.decode_command(b2.as_bytes()).unwrap_err();
        assert_eq!(
            e,
            WireError::VersionMismatch {
                found: 2,
                expected: 1
            }
        );
        assert!(e.to_string().contains("pre-shared key"), "{e}");
    }

    #[test]
    fn a_version_notice_names_the_mismatch() {
        let v2 = Link::Keyed(key());
        assert_eq!(
            Link::Plain.decode_reply(v2.version_notice(5).as_bytes()),
            Err(WireError::VersionMismatch {
                found: 2,
                expected: 1
            })
        );
        assert_eq!(
            v2.decode_reply(Link::Plain.version_notice(5).as_bytes()),
            Err(WireError::VersionMismatch {
                found: 1,
                expected: 2
            })
        );
    }

    #[test]
    fn replay_window_accepts_each_seq_once() {
        let mut w = ReplayWindow::default();
        for s in [10, 12, 11, 13, 100] {
            w.accept(s).unwrap();
        }
        for s in [10, 11, 12, 13, 100, 36, 0] {
            assert!(matches!(w.accept(s), Err(WireError::Replay { .. })), "{s}");
        }
        w.accept(99).unwrap();
        w.accept(37).unwrap();
        w.accept(u64::MAX).unwrap();
        assert!(w.accept(u64::MAX).is_err());
    }

    #[test]
    fn gate_owns_counts_and_limits() {
        let l = Link::Keyed(key());
        let mut g = Gate::new(l.clone())
            .with_limits([0.015, 0.5, 20.0, 0.7, 10.0, 400.0])
            .with_takeover_after(50_000_000);
        let enc = |c: &Command| l.encode_command(c).unwrap();
        let (a, b) = (addr(1000), addr(2000));
        // No owner yet: a SetPoint is foreign; a Ping claims the plant.
        assert!(matches!(
            g.admit(enc(&set_point(1)).as_bytes(), a, 0),
            Err(Rejection::Foreign { .. })
        ));
        g.admit(enc(&Command::Ping { seq: 2 }).as_bytes(), a, 0)
            .unwrap();
        assert_eq!(g.owner(), Some(a));
        g.admit(enc(&set_point(3)).as_bytes(), a, 1).unwrap();
        // Replay of an admitted datagram, from anyone.
        let d = enc(&set_point(4));
        g.admit(d.as_bytes(), a, 2).unwrap();
        assert!(matches!(
            g.admit(d.as_bytes(), a, 3),
            Err(Rejection::Replay(_))
        ));
        assert!(matches!(
            g.admit(d.as_bytes(), b, 3),
            Err(Rejection::Replay(_))
        ));
        // Another address while the owner is active.
        assert!(matches!(
            g.admit(enc(&Command::Ping { seq: 5 }).as_bytes(), b, 4),
            Err(Rejection::Foreign { .. })
        ));
        // Beyond the plant's limits.
        let far = Command::SetPoint {
            seq: 6,
            tick: 6,
            plate: PlateSample {
                theta_rad: 0.8,
                ..Default::default()
            },
        };
        assert!(matches!(
            g.admit(enc(&far).as_bytes(), a, 5),
            Err(Rejection::BeyondLimits {
                field: "plate.theta_rad",
                ..
            })
        ));
        // Wrong key, and v1 on a v2 gate.
        let wrong = Link::Keyed(Key::from_hex(&HEX.replace('1', "2")).unwrap());
        assert_eq!(
            g.admit(
                wrong.encode_command(&set_point(7)).unwrap().as_bytes(),
                a,
                6
            ),
            Err(Rejection::Auth)
        );
        assert!(matches!(
            g.admit(
                Link::Plain
                    .encode_command(&set_point(8))
                    .unwrap()
                    .as_bytes(),
                a,
                6
            ),
            Err(Rejection::Version(_))
        ));
        // After the owner's silence, another address may take over.
        g.admit(
            enc(&Command::Reset {
                seq: 9,
                object: ObjectPose::default(),
                plate_x_m: 0.0,
                plate_theta_rad: 0.0,
            })
            .as_bytes(),
            b,
            2 + 50_000_000,
        )
        .unwrap();
        assert_eq!(g.owner(), Some(b));
        let c = g.counters();
        assert_eq!(
            (
                c.admitted,
                c.foreign,
                c.replayed,
                c.beyond_limits,
                c.auth_failed,
                c.version_mismatch
            ),
            (4, 2, 2, 1, 1, 1)
        );
        assert_eq!(c.rejected(), 7);
    }
}
