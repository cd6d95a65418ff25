//! Fuzz campaigns (proptest) for the two decoders, on both protocol
//! versions: arbitrary bytes, and valid datagrams mutated (bit flips, byte
//! overwrites, truncation, extension). Properties: no panic; whatever
//! decodes re-encodes to the very same bytes (the decoders accept nothing
//! they cannot represent); a mutated version 2 datagram never decodes.
//!
//! Short campaign (every `cargo test`, 256 cases per property):
//! `cargo test --release -p plate-wire --test fuzz_decode`
//!
//! Long campaign (documented, not in CI; 10⁶ cases per property):
//! `PROPTEST_CASES=1000000 cargo test --release -p plate-wire --test fuzz_decode`

use plate_wire::{Command, Key, Link, ObjectPose, PlateSample, Reply};
use proptest::prelude::*;

fn key() -> Key {
    Key::from_hex("0f1e2d3c4b5a69788796a5b4c3d2e1f000112233445566778899aabbccddeeff").unwrap()
}

fn links() -> [Link; 2] {
    [Link::Plain, Link::Keyed(key())]
}

fn f() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3f64..1e3,
        Just(0.0),
        Just(-0.0),
        any::<f64>().prop_filter("finite", |v| v.is_finite())
    ]
}

fn command() -> impl Strategy<Value = Command> {
    prop_oneof![
        (any::<u64>(), any::<u64>(), proptest::array::uniform6(f())).prop_map(|(seq, tick, v)| {
            Command::SetPoint {
                seq,
                tick,
                plate: PlateSample {
                    x_m: v[0],
                    x_dot_m_s: v[1],
                    x_ddot_m_s2: v[2],
                    theta_rad: v[3],
                    theta_dot_rad_s: v[4],
                    theta_ddot_rad_s2: v[5],
                },
            }
        }),
        (any::<u64>(), proptest::array::uniform5(f())).prop_map(|(seq, v)| Command::Reset {
            seq,
            object: ObjectPose {
                x_m: v[0],
                y_m: v[1],
                theta_rad: v[2],
            },
            plate_x_m: v[3],
            plate_theta_rad: v[4],
        }),
        any::<u64>().prop_map(|seq| Command::Ping { seq }),
    ]
}

fn reply() -> impl Strategy<Value = Reply> {
    (
        any::<u64>(),
        any::<u64>(),
        proptest::array::uniform6(f()),
        proptest::array::uniform3(f()),
        any::<[bool; 4]>(),
    )
        .prop_map(|(seq, tick, p, o, b)| Reply {
            seq,
            tick,
            plate: PlateSample {
                x_m: p[0],
                x_dot_m_s: p[1],
                x_ddot_m_s2: p[2],
                theta_rad: p[3],
                theta_dot_rad_s: p[4],
                theta_ddot_rad_s2: p[5],
            },
            object: ObjectPose {
                x_m: o[0],
                y_m: o[1],
                theta_rad: o[2],
            },
            object_pose_valid: b[0],
            fell: b[1],
            lift_off: b[2],
            watchdog: b[3],
        })
}

/// A mutation of a datagram.
#[derive(Debug, Clone)]
enum Mutation {
    Flip(usize),
    Set(usize, u8),
    Truncate(usize),
    Extend(Vec<u8>),
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(
        prop_oneof![
            4 => any::<usize>().prop_map(Mutation::Flip),
            2 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
            1 => any::<usize>().prop_map(Mutation::Truncate),
            1 => proptest::collection::vec(any::<u8>(), 1..8).prop_map(Mutation::Extend),
        ],
        1..4,
    )
}

fn mutate(mut b: Vec<u8>, ms: &[Mutation]) -> Vec<u8> {
    for m in ms {
        match m {
            Mutation::Flip(i) if !b.is_empty() => {
                let bit = i % (b.len() * 8);
                b[bit / 8] ^= 1 << (bit % 8);
            }
            Mutation::Set(i, v) if !b.is_empty() => {
                let n = b.len();
                b[i % n] = *v;
            }
            Mutation::Truncate(i) => b.truncate(i % (b.len() + 1)),
            Mutation::Extend(x) => b.extend_from_slice(x),
            _ => {}
        }
    }
    b
}

/// Decodes on every link; what decodes must re-encode bit for bit.
fn decode_everywhere(bytes: &[u8]) -> Result<(), TestCaseError> {
    for l in links() {
        if let Ok(c) = l.decode_command(bytes) {
            let d = l.encode_command(&c).unwrap();
            prop_assert_eq!(d.as_bytes(), bytes);
        }
        if let Ok(r) = l.decode_reply(bytes) {
            let d = l.encode_reply(&r).unwrap();
            prop_assert_eq!(d.as_bytes(), bytes);
        }
    }
    if let Ok(c) = Command::decode(bytes) {
        prop_assert_eq!(&c.encode().unwrap()[..], bytes);
    }
    if let Ok(r) = Reply::decode(bytes) {
        prop_assert_eq!(&r.encode().unwrap()[..], bytes);
    }
    Ok(())
}

proptest! {
    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        decode_everywhere(&bytes)?;
    }

    #[test]
    fn arbitrary_bytes_with_a_valid_header(
        version in prop_oneof![Just(1u16), Just(2), any::<u16>()],
        kind in prop_oneof![Just(1u16), Just(2), Just(3), Just(0x8001), Just(0x8002), any::<u16>()],
        len in prop_oneof![Just(72usize), Just(88), Just(104), Just(120), 8usize..130],
        body in proptest::collection::vec(any::<u8>(), 130),
    ) {
        let mut b = body[..len].to_vec();
        b[0..4].copy_from_slice(b"HPLT");
        b[4..6].copy_from_slice(&version.to_le_bytes());
        b[6..8].copy_from_slice(&kind.to_le_bytes());
        decode_everywhere(&b)?;
    }

    #[test]
    fn mutated_commands(c in command(), ms in mutations(), keyed in any::<bool>()) {
        let l = if keyed { Link::Keyed(key()) } else { Link::Plain };
        let good = l.encode_command(&c).unwrap().as_bytes().to_vec();
        prop_assert_eq!(l.decode_command(&good).unwrap(), c);
        let bad = mutate(good.clone(), &ms);
        decode_everywhere(&bad)?;
        if keyed && bad != good {
            prop_assert!(l.decode_command(&bad).is_err(), "a mutated v2 command decoded");
        }
    }

    #[test]
    fn mutated_replies(r in reply(), ms in mutations(), keyed in any::<bool>()) {
        let l = if keyed { Link::Keyed(key()) } else { Link::Plain };
        let good = l.encode_reply(&r).unwrap().as_bytes().to_vec();
        prop_assert_eq!(l.decode_reply(&good).unwrap(), r);
        let bad = mutate(good.clone(), &ms);
        decode_everywhere(&bad)?;
        if keyed && bad != good {
            prop_assert!(l.decode_reply(&bad).is_err(), "a mutated v2 reply decoded");
        }
    }
}
