//! The plant behind plate-wire: every datagram is answered or counted,
//! malformed ones never crash it, sequence/tick bookkeeping, one session
//! at a time, its own limits, its watchdog, protocol version 2, and one UDP
//! round trip on loopback.
//!
//! `cargo test --workspace --release --test plant_protocol`

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use plate_core::{ModelParams, PlateState};
use plate_sim::plant::{PAPER_LIMITS, PlantOptions};
use plate_sim::validation::{Representation, scene_params};
use plate_sim::{Plant, Scene};
use plate_wire::{COMMAND_LEN, Command, Datagram, Key, Link, ObjectPose, PlateSample, Reply};
use proptest::prelude::*;

/// The controller in these tests.
const PEER: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 40000);
/// Someone else.
const OTHER: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 40001);

fn scene() -> Scene {
    // Few balls: these tests check the protocol, not the physics.
    let rep = Representation {
        balls: 20,
        ..Representation::default()
    };
    let p = scene_params(&ModelParams::paper_disk().object, &rep).unwrap();
    Scene::new(p, [0.05, 0.0, 0.0], PlateState::default()).unwrap()
}

/// A plant owned by [`PEER`] (its `Ping` with seq 0 claimed it).
fn plant() -> Plant {
    let mut p = Plant::new(scene());
    reply(handle(&mut p, &Command::Ping { seq: 0 }.encode().unwrap()));
    p
}

fn handle(p: &mut Plant, bytes: &[u8]) -> Option<Datagram> {
    p.handle_datagram(bytes, PEER, 0)
}

fn set_point(seq: u64, tick: u64, x_m: f64) -> [u8; COMMAND_LEN] {
    Command::SetPoint {
        seq,
        tick,
        plate: PlateSample {
            x_m,
            ..Default::default()
        },
    }
    .encode()
    .unwrap()
}

fn reply(d: Option<Datagram>) -> Reply {
    Reply::decode(d.expect("a reply").as_bytes()).unwrap()
}

#[test]
fn set_points_step_and_echo_seq() {
    let mut p = plant();
    for k in 1..=5u64 {
        let r = reply(handle(&mut p, &set_point(k, k, 0.0)));
        assert_eq!(r.seq, k);
        assert_eq!(r.tick, k, "one 1 ms step per SetPoint");
        assert!(r.object_pose_valid && !r.fell);
        // At rest on a resting plate: the disk stays where it was put
        // (within 10 µm: rapier's contacts settle by ~µm).
        assert!((r.object.x_m - 0.05).abs() < 1e-5 && r.object.y_m.abs() < 1e-5);
    }
    assert_eq!(p.counters().set_points, 5);
    assert_eq!(
        p.counters().replies,
        6,
        "5 set-points and the claiming ping"
    );
}

#[test]
fn the_plate_follows_the_set_point_exactly() {
    let mut p = plant();
    let r = reply(handle(&mut p, &set_point(1, 1, 0.001)));
    assert_eq!(r.plate.x_m, 0.001);
}

#[test]
fn stale_and_duplicate_set_points_do_not_step() {
    let mut p = plant();
    reply(handle(&mut p, &set_point(10, 1, 0.0)));
    let r = reply(handle(&mut p, &set_point(10, 2, 0.0)));
    assert_eq!((r.seq, r.tick), (10, 1), "answered, not stepped");
    let r = reply(handle(&mut p, &set_point(3, 3, 0.0)));
    assert_eq!((r.seq, r.tick), (3, 1));
    assert_eq!(p.counters().stale, 2);
    // A tick jump is counted but still steps once.
    let r = reply(handle(&mut p, &set_point(11, 9, 0.0)));
    assert_eq!(r.tick, 2);
    assert_eq!(p.counters().tick_gaps, 1);
}

#[test]
fn reset_places_the_object_and_restarts_the_tick() {
    let mut p = plant();
    reply(handle(&mut p, &set_point(5, 1, 0.0)));
    let reset = Command::Reset {
        seq: 0,
        object: ObjectPose {
            x_m: 0.03,
            y_m: -0.02,
            theta_rad: 1.0,
        },
        plate_x_m: 0.002,
        plate_theta_rad: 0.1,
    };
    let r = reply(handle(&mut p, &reset.encode().unwrap()));
    assert_eq!((r.seq, r.tick), (0, 0));
    assert!((r.object.x_m - 0.03).abs() < 1e-12 && (r.object.theta_rad - 1.0).abs() < 1e-12);
    assert_eq!(r.plate.theta_rad, 0.1);
    // After a reset any larger seq is accepted again.
    let r = reply(handle(&mut p, &set_point(1, 1, 0.002)));
    assert_eq!(r.tick, 1);
    let r = reply(handle(&mut p, &Command::Ping { seq: 77 }.encode().unwrap()));
    assert_eq!((r.seq, r.tick), (77, 1));
    assert_eq!(p.counters().resets, 1);
    assert_eq!(p.counters().pings, 2);
    // A reset off the plate is applied and reported as fallen, pose invalid.
    let off = Command::Reset {
        seq: 100,
        object: ObjectPose {
            x_m: 0.2,
            y_m: 0.0,
            theta_rad: 0.0,
        },
        plate_x_m: 0.0,
        plate_theta_rad: 0.0,
    };
    let r = reply(handle(&mut p, &off.encode().unwrap()));
    assert!(r.fell && !r.object_pose_valid);
}

#[test]
fn malformed_datagrams_are_counted_by_reason_and_unanswered() {
    let mut p = plant();
    let good = set_point(1, 1, 0.0);
    let mut bad_magic = good;
    bad_magic[0] = 0;
    let mut bad_version = good;
    bad_version[4] = 9;
    let mut bad_kind = good;
    bad_kind[6] = 0x55;
    let mut nan = good;
    nan[24..32].copy_from_slice(&f64::NAN.to_le_bytes());
    let mut pad = Command::Ping { seq: 1 }.encode().unwrap();
    pad[71] = 1;
    for d in [
        &good[..10],
        &[][..],
        &bad_magic[..],
        &bad_version[..],
        &bad_kind[..],
        &nan[..],
        &pad[..],
    ] {
        assert!(handle(&mut p, d).is_none());
    }
    // Well-formed but beyond the plant's own limits: a 100° roll.
    let mut steep = Command::SetPoint {
        seq: 1,
        tick: 1,
        plate: PlateSample::default(),
    };
    if let Command::SetPoint { plate, .. } = &mut steep {
        plate.theta_rad = 100f64.to_radians();
    }
    assert!(handle(&mut p, &steep.encode().unwrap()).is_none());
    let c = *p.counters();
    assert_eq!(c.received, 9);
    assert_eq!(
        (
            c.malformed_length,
            c.malformed_magic,
            c.malformed_version,
            c.malformed_kind,
            c.malformed_non_finite,
            c.malformed_padding,
            c.beyond_limits
        ),
        (2, 1, 1, 1, 1, 1, 1)
    );
    assert_eq!(c.replies, 1, "the claiming ping only");
    assert_eq!(p.scene().steps(), 0, "nothing malformed moved the scene");
    // And the plant still works.
    assert_eq!(reply(handle(&mut p, &good)).tick, 1);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    // Arbitrary bytes (with a valid header half of the time, so that the
    // body checks are reached) never panic the plant, and each datagram
    // lands in exactly one counter.
    #[test]
    fn random_datagrams_never_crash(
        datagrams in proptest::collection::vec(
            (any::<bool>(), proptest::collection::vec(any::<u8>(), 0..120)), 1..8)
    ) {
        let mut p = plant();
        for (header, mut d) in datagrams {
            if header && d.len() >= 8 {
                d[0..4].copy_from_slice(b"HPLT");
                d[4..6].copy_from_slice(&1u16.to_le_bytes());
            }
            let _ = handle(&mut p, &d);
        }
        let c = *p.counters();
        prop_assert_eq!(c.received, c.accounted());
    }
}

#[test]
fn udp_round_trip_on_loopback() {
    let server = UdpSocket::bind("127.0.0.1:0").unwrap();
    let addr = server.local_addr().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let handle = {
        let stop = Arc::clone(&stop);
        std::thread::spawn(move || {
            let mut p = Plant::new(scene());
            plate_sim::plant::serve(&server, &mut p, &stop, None).unwrap()
        })
    };
    let client = UdpSocket::bind("127.0.0.1:0").unwrap();
    client
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    client.send_to(b"garbage", addr).unwrap();
    let mut buf = [0u8; 256];
    client
        .send_to(&Command::Ping { seq: 0 }.encode().unwrap(), addr)
        .unwrap();
    client.recv_from(&mut buf).unwrap();
    for k in 1..=20u64 {
        client.send_to(&set_point(k, k, 0.0), addr).unwrap();
        let (n, _) = client.recv_from(&mut buf).unwrap();
        let r = Reply::decode(&buf[..n]).unwrap();
        assert_eq!((r.seq, r.tick), (k, k));
    }
    stop.store(true, Ordering::Relaxed);
    let c = handle.join().unwrap();
    assert_eq!(c.received, 22);
    assert_eq!(c.malformed_length, 1);
    assert_eq!(c.replies, 21);
}

#[test]
fn one_session_at_a_time() {
    let mut p = Plant::new(scene());
    // Nobody owns the plant: a set-point is foreign; a ping claims it.
    assert!(handle(&mut p, &set_point(1, 1, 0.0)).is_none());
    assert_eq!(p.counters().foreign, 1);
    reply(handle(&mut p, &Command::Ping { seq: 2 }.encode().unwrap()));
    assert_eq!(p.owner(), Some(PEER));
    // Another address, while the owner is active: refused, counted.
    for b in [
        set_point(3, 1, 0.0),
        Command::Ping { seq: 4 }.encode().unwrap(),
    ] {
        assert!(p.handle_datagram(&b, OTHER, 1_000_000).is_none());
    }
    assert_eq!(p.counters().foreign, 3);
    assert_eq!(p.scene().steps(), 0);
    // After a second of the owner's silence, a Reset from elsewhere takes over.
    let reset = Command::Reset {
        seq: 5,
        object: ObjectPose {
            x_m: 0.05,
            y_m: 0.0,
            theta_rad: 0.0,
        },
        plate_x_m: 0.0,
        plate_theta_rad: 0.0,
    };
    reply(p.handle_datagram(&reset.encode().unwrap(), OTHER, 1_100_000_000));
    assert_eq!(p.owner(), Some(OTHER));
    assert_eq!(p.counters().accounted(), p.counters().received);
}

#[test]
fn set_points_beyond_the_plants_limits_are_refused() {
    let mut p = plant();
    let lim = PAPER_LIMITS;
    for (i, over) in [lim[0], lim[1], lim[2], lim[3], lim[4], lim[5]]
        .iter()
        .enumerate()
    {
        let mut v = [0.0; 6];
        v[i] = -over * 1.001;
        let c = Command::SetPoint {
            seq: 10 + i as u64,
            tick: 1,
            plate: PlateSample {
                x_m: v[0],
                x_dot_m_s: v[1],
                x_ddot_m_s2: v[2],
                theta_rad: v[3],
                theta_dot_rad_s: v[4],
                theta_ddot_rad_s2: v[5],
            },
        };
        assert!(handle(&mut p, &c.encode().unwrap()).is_none(), "field {i}");
    }
    assert_eq!(p.counters().beyond_limits, 6);
    assert_eq!(p.scene().steps(), 0);
    // At the limit is fine.
    let r = reply(handle(&mut p, &set_point(20, 1, lim[0])));
    assert_eq!(r.tick, 1);
}

#[test]
fn the_watchdog_brings_the_plate_to_rest_and_says_so() {
    let mut p = plant();
    // The plate moving at 0.3 m/s and 5 rad/s when the commands stop.
    let moving = Command::SetPoint {
        seq: 1,
        tick: 1,
        plate: PlateSample {
            x_m: 0.001,
            x_dot_m_s: 0.3,
            theta_rad: 0.01,
            theta_dot_rad_s: 5.0,
            ..Default::default()
        },
    };
    let r = reply(handle(&mut p, &moving.encode().unwrap()));
    assert!(!r.watchdog);
    // Within the 50 ms watchdog, nothing happens.
    assert!(!p.watch(50_000_000));
    let mut t = 50_000_001;
    let mut steps = 0;
    let mut last = p.scene().plate();
    while p.watch(t) {
        let now = p.scene().plate();
        let l = PAPER_LIMITS;
        assert!(now.x.abs() <= l[0] && now.theta.abs() <= l[3]);
        assert!(now.x_ddot.abs() <= l[2] + 1e-9 && now.theta_ddot.abs() <= l[5] + 1e-9);
        assert!(now.x_dot.abs() <= last.x_dot.abs() && now.theta_dot.abs() <= last.theta_dot.abs());
        last = now;
        t += 1_000_000;
        steps += 1;
        assert!(steps < 1000, "never at rest");
    }
    let rest = p.scene().plate();
    assert_eq!((rest.x_dot, rest.theta_dot), (0.0, 0.0));
    // 0.3 m/s at 20 m/s² and 5 rad/s at 400 rad/s²: 15 ms.
    assert!((13..=17).contains(&steps), "{steps} steps");
    assert_eq!(p.counters().watchdog_stops, 1);
    // The next reply says so, until the next reset.
    let r = reply(handle(&mut p, &Command::Ping { seq: 2 }.encode().unwrap()));
    assert!(r.watchdog);
    let reset = Command::Reset {
        seq: 3,
        object: ObjectPose {
            x_m: 0.05,
            y_m: 0.0,
            theta_rad: 0.0,
        },
        plate_x_m: 0.0,
        plate_theta_rad: 0.0,
    };
    assert!(!reply(handle(&mut p, &reset.encode().unwrap())).watchdog);
}

#[test]
fn version_2_rejects_and_counts_wrong_keys_replays_and_version_1() {
    let key = Key::from_hex(&"ab".repeat(32)).unwrap();
    let link = Link::Keyed(key);
    let mut p = Plant::with_options(
        scene(),
        PlantOptions {
            link: link.clone(),
            ..PlantOptions::default()
        },
    );
    let enc = |c: &Command| link.encode_command(c).unwrap();
    let dec = |d: Option<Datagram>| link.decode_reply(d.expect("a reply").as_bytes()).unwrap();
    let ping = enc(&Command::Ping { seq: 100 });
    assert_eq!(dec(p.handle_datagram(ping.as_bytes(), PEER, 0)).seq, 100);
    let sp = enc(&Command::SetPoint {
        seq: 101,
        tick: 1,
        plate: PlateSample::default(),
    });
    assert_eq!(dec(p.handle_datagram(sp.as_bytes(), PEER, 1)).tick, 1);
    // The same datagram again (a replay, or a network duplicate).
    assert!(p.handle_datagram(sp.as_bytes(), PEER, 2).is_none());
    // The wrong key.
    let wrong = Link::Keyed(Key::from_hex(&"cd".repeat(32)).unwrap());
    let w = wrong.encode_command(&Command::Ping { seq: 102 }).unwrap();
    assert!(p.handle_datagram(w.as_bytes(), PEER, 3).is_none());
    // Version 1: answered with a version notice (rate-limited), no step.
    let v1 = set_point(103, 2, 0.0);
    let n = p.handle_datagram(&v1, PEER, 4).expect("a version notice");
    assert!(matches!(
        Link::Plain.decode_reply(n.as_bytes()),
        Err(plate_wire::WireError::VersionMismatch {
            found: 2,
            expected: 1
        })
    ));
    assert!(p.handle_datagram(&v1, PEER, 5).is_none(), "rate-limited");
    let c = *p.counters();
    assert_eq!(
        (
            c.replayed,
            c.auth_failed,
            c.malformed_version,
            c.notices,
            c.set_points
        ),
        (1, 1, 2, 1, 1)
    );
    assert_eq!(c.accounted(), c.received);
    assert_eq!(p.scene().steps(), 1);
}
