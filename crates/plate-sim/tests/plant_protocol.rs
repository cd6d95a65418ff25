//! The plant behind plate-wire: every datagram is answered or counted,
//! malformed ones never crash it, sequence/tick bookkeeping, and one UDP
//! round trip on loopback.
//!
//! `cargo test --workspace --release --test plant_protocol`

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use plate_core::{ModelParams, PlateState};
use plate_sim::validation::{Representation, scene_params};
use plate_sim::{Plant, Scene};
use plate_wire::{COMMAND_LEN, Command, ObjectPose, PlateSample, REPLY_LEN, Reply};
use proptest::prelude::*;

fn plant() -> Plant {
    // Few balls: these tests check the protocol, not the physics.
    let rep = Representation {
        balls: 20,
        ..Representation::default()
    };
    let p = scene_params(&ModelParams::paper_disk().object, &rep).unwrap();
    Plant::new(Scene::new(p, [0.05, 0.0, 0.0], PlateState::default()).unwrap())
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

fn reply(bytes: Option<[u8; REPLY_LEN]>) -> Reply {
    Reply::decode(&bytes.expect("a reply")).unwrap()
}

#[test]
fn set_points_step_and_echo_seq() {
    let mut p = plant();
    for k in 1..=5u64 {
        let r = reply(p.handle_datagram(&set_point(k, k, 0.0)));
        assert_eq!(r.seq, k);
        assert_eq!(r.tick, k, "one 1 ms step per SetPoint");
        assert!(r.object_pose_valid && !r.fell);
        // At rest on a resting plate: the disk stays where it was put
        // (within 10 µm: rapier's contacts settle by ~µm).
        assert!((r.object.x_m - 0.05).abs() < 1e-5 && r.object.y_m.abs() < 1e-5);
    }
    assert_eq!(p.counters().set_points, 5);
    assert_eq!(p.counters().replies, 5);
}

#[test]
fn the_plate_follows_the_set_point_exactly() {
    let mut p = plant();
    let r = reply(p.handle_datagram(&set_point(1, 1, 0.001)));
    assert_eq!(r.plate.x_m, 0.001);
}

#[test]
fn stale_and_duplicate_set_points_do_not_step() {
    let mut p = plant();
    reply(p.handle_datagram(&set_point(10, 1, 0.0)));
    let r = reply(p.handle_datagram(&set_point(10, 2, 0.0)));
    assert_eq!((r.seq, r.tick), (10, 1), "answered, not stepped");
    let r = reply(p.handle_datagram(&set_point(3, 3, 0.0)));
    assert_eq!((r.seq, r.tick), (3, 1));
    assert_eq!(p.counters().stale, 2);
    // A tick jump is counted but still steps once.
    let r = reply(p.handle_datagram(&set_point(11, 9, 0.0)));
    assert_eq!(r.tick, 2);
    assert_eq!(p.counters().tick_gaps, 1);
}

#[test]
fn reset_places_the_object_and_restarts_the_tick() {
    let mut p = plant();
    reply(p.handle_datagram(&set_point(5, 1, 0.0)));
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
    let r = reply(p.handle_datagram(&reset.encode().unwrap()));
    assert_eq!((r.seq, r.tick), (0, 0));
    assert!((r.object.x_m - 0.03).abs() < 1e-12 && (r.object.theta_rad - 1.0).abs() < 1e-12);
    assert_eq!(r.plate.theta_rad, 0.1);
    // After a reset any larger seq is accepted again.
    let r = reply(p.handle_datagram(&set_point(1, 1, 0.002)));
    assert_eq!(r.tick, 1);
    let r = reply(p.handle_datagram(&Command::Ping { seq: 77 }.encode().unwrap()));
    assert_eq!((r.seq, r.tick), (77, 1));
    assert_eq!(p.counters().resets, 1);
    assert_eq!(p.counters().pings, 1);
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
    let r = reply(p.handle_datagram(&off.encode().unwrap()));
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
        assert!(p.handle_datagram(d).is_none());
    }
    // Well-formed but refused by the scene: a 100° roll.
    let mut steep = Command::SetPoint {
        seq: 1,
        tick: 1,
        plate: PlateSample::default(),
    };
    if let Command::SetPoint { plate, .. } = &mut steep {
        plate.theta_rad = 100f64.to_radians();
    }
    assert!(p.handle_datagram(&steep.encode().unwrap()).is_none());
    let c = *p.counters();
    assert_eq!(c.received, 8);
    assert_eq!(
        (
            c.malformed_length,
            c.malformed_magic,
            c.malformed_version,
            c.malformed_kind,
            c.malformed_non_finite,
            c.malformed_padding,
            c.rejected
        ),
        (2, 1, 1, 1, 1, 1, 1)
    );
    assert_eq!(c.replies, 0);
    assert_eq!(p.scene().steps(), 0, "nothing malformed moved the scene");
    // And the plant still works.
    assert_eq!(reply(p.handle_datagram(&good)).tick, 1);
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
            let _ = p.handle_datagram(&d);
        }
        let c = *p.counters();
        prop_assert_eq!(
            c.received,
            c.set_points + c.resets + c.pings + c.stale + c.rejected + c.malformed()
        );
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
            let mut p = plant();
            plate_sim::plant::serve(&server, &mut p, &stop, None).unwrap()
        })
    };
    let client = UdpSocket::bind("127.0.0.1:0").unwrap();
    client
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    client.send_to(b"garbage", addr).unwrap();
    let mut buf = [0u8; 256];
    for k in 1..=20u64 {
        client.send_to(&set_point(k, k, 0.0), addr).unwrap();
        let (n, _) = client.recv_from(&mut buf).unwrap();
        let r = Reply::decode(&buf[..n]).unwrap();
        assert_eq!((r.seq, r.tick), (k, k));
    }
    stop.store(true, Ordering::Relaxed);
    let c = handle.join().unwrap();
    assert_eq!(c.received, 21);
    assert_eq!(c.malformed_length, 1);
    assert_eq!(c.replies, 20);
}
