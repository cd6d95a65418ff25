//! Writer → reader round trip, truncated logs, and the Foxglove channels.
//!
//! `cargo test --workspace --release -p plate-log --test roundtrip`

use std::collections::BTreeMap;
use std::path::Path;

use foxglove::Decode;
use foxglove::messages::{FrameTransforms, SceneUpdate};
use plate_log::*;

fn scene() -> SceneSpec {
    let outline = (0..64)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 64.0;
            [0.034 * a.cos(), 0.034 * a.sin()]
        })
        .collect();
    SceneSpec {
        plate: [0.0, 0.1, -0.05, 0.05],
        outline,
        goal: ObjectPose {
            x: 0.07,
            y: 0.02,
            theta: 120f64.to_radians(),
        },
        height: 0.0,
    }
}

/// Writes `ticks` ticks of synthetic data; returns the set-points written.
fn write_log(path: &Path, ticks: u64, finish: bool) -> Vec<SetpointMsg> {
    let mut meta = BTreeMap::new();
    meta.insert("config_toml".to_string(), "x = 1".to_string());
    let mut w = LogWriter::create(path, WriterOptions::default(), scene(), &meta).unwrap();
    let mut sps = Vec::new();
    for tick in 0..ticks {
        let t = tick as f64 * 1e-3;
        // Values with long mantissas, to check exact float round trips.
        let sp = SetpointMsg {
            tick,
            plate: PlateSample {
                x_m: 0.008 * (10.0 * std::f64::consts::PI * t).sin(),
                x_dot_m_s: 1.0 / 3.0 + t,
                x_ddot_m_s2: -t.exp(),
                theta_rad: 0.1 * t.cos(),
                theta_dot_rad_s: 1e-300 * t,
                theta_ddot_rad_s2: f64::MIN_POSITIVE,
            },
            clamped: tick % 2,
        };
        w.write(&sp).unwrap();
        w.write(&TimingMsg {
            tick,
            slot: tick + 3,
            wake_late_ns: tick * 7,
            compute_ns: u64::MAX - tick,
            ..Default::default()
        })
        .unwrap();
        w.write_frame(
            tick,
            (sp.plate.x_m, sp.plate.theta_rad),
            Some(ObjectPose {
                x: 0.05,
                y: 0.0,
                theta: t,
            }),
            None,
        )
        .unwrap();
        sps.push(sp);
    }
    w.write_event(&EventMsg {
        tick: ticks,
        level: "info".into(),
        kind: "end".into(),
        message: "done \"quoted\" ünïcode".into(),
    })
    .unwrap();
    if finish {
        w.finish().unwrap();
    } else {
        // Simulate a killed process: drop without finishing. Dropping an
        // unfinished mcap::Writer finishes it, so leak it instead; what is
        // on disk is what was flushed at chunk boundaries.
        std::mem::forget(w);
    }
    sps
}

#[test]
fn columns_round_trip_bit_exact() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.mcap");
    let sps = write_log(&p, 2500, true);
    let log = read_log(&p).unwrap();
    assert!(log.complete);
    assert!(log.stopped_early.is_none());
    let ch = log.channel("/plate/setpoint").unwrap();
    assert_eq!(ch.len(), 2500);
    assert_eq!(ch.schema_name, "hyperplate.PlateSetpoint");
    for (i, sp) in sps.iter().enumerate() {
        // Exact: JSON floats are written shortest-round-trip.
        assert_eq!(ch.f64("x_m").unwrap()[i].to_bits(), sp.plate.x_m.to_bits());
        assert_eq!(
            ch.f64("x_dot_m_s").unwrap()[i].to_bits(),
            sp.plate.x_dot_m_s.to_bits()
        );
        assert_eq!(
            ch.f64("x_ddot_m_s2").unwrap()[i].to_bits(),
            sp.plate.x_ddot_m_s2.to_bits()
        );
        assert_eq!(
            ch.f64("theta_dot_rad_s").unwrap()[i].to_bits(),
            sp.plate.theta_dot_rad_s.to_bits()
        );
        assert_eq!(ch.f64("theta_ddot_rad_s2").unwrap()[i], f64::MIN_POSITIVE);
        assert_eq!(ch.u64("tick").unwrap()[i], i as u64);
        assert_eq!(ch.time_s[i], i as f64 / 1000.0);
    }
    let timing = log.channel("/timing").unwrap();
    assert_eq!(timing.u64("compute_ns").unwrap()[5], u64::MAX - 5);
    let ev = log.channel("/events").unwrap();
    assert_eq!(ev.text("message").unwrap()[0], "done \"quoted\" ünïcode");
    assert_eq!(log.metadata[RUN_METADATA]["config_toml"], "x = 1");
    // Every registered channel is reported, even without messages.
    assert_eq!(log.channels.len(), CHANNELS.len());
    assert!(log.channel("/summary").unwrap().is_empty());
    // Typed read gives the same structs back.
    let typed: Vec<SetpointMsg> = read_messages(&p).unwrap();
    assert_eq!(typed, sps);
}

#[test]
fn foxglove_channels_decode() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("f.mcap");
    write_log(&p, 2100, true);
    let tf = read_raw(&p, "/tf").unwrap();
    // Every 10th tick, plus one at the scene's re-emission times (which are on the grid).
    assert_eq!(tf.len(), 210);
    let m = FrameTransforms::decode(&tf[3].1[..]).unwrap();
    assert_eq!(m.transforms.len(), 2);
    assert_eq!(m.transforms[0].parent_frame_id, "world");
    assert_eq!(m.transforms[0].child_frame_id, "plate");
    assert_eq!(m.transforms[1].child_frame_id, "object");
    // Rotation of the object by θ = t about z: quaternion (0, 0, sin θ/2, cos θ/2).
    let q = m.transforms[1].rotation.unwrap();
    assert!((q.z - (0.015f64).sin()).abs() < 1e-15);
    let scene = read_raw(&p, "/scene").unwrap();
    assert_eq!(
        scene.iter().map(|s| s.0).collect::<Vec<_>>(),
        vec![0, 1_000_000_000, 2_000_000_000]
    );
    let s = SceneUpdate::decode(&scene[0].1[..]).unwrap();
    let ids: Vec<_> = s.entities.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["plate", "object", "goal"]);
    assert_eq!(s.entities[1].triangles[0].points.len(), 3 * 64);
    let logs = read_raw(&p, "/log").unwrap();
    assert_eq!(logs.len(), 1);
    let l = foxglove::messages::Log::decode(&logs[0].1[..]).unwrap();
    assert_eq!(l.level, foxglove::messages::log::Level::Info as i32);
    assert_eq!(l.message, "end: done \"quoted\" ünïcode");
}

/// A process killed mid-run leaves the chunks closed so far: at most 1 s
/// (`chunk_ticks` = 1000) of ticks may be missing, and what is there reads.
#[test]
fn unfinished_log_reads_up_to_last_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("k.mcap");
    write_log(&p, 3500, false);
    let log = read_log(&p).unwrap();
    assert!(!log.complete);
    let n = log.channel("/plate/setpoint").unwrap().len();
    assert!((2500..=3500).contains(&n), "read {n} of 3500 ticks");
    // Also cut the file at arbitrary byte offsets: never an error, a prefix.
    let bytes = std::fs::read(&p).unwrap();
    let mut last = 0;
    for frac in [0.3, 0.5, 0.7, 0.9] {
        let cut = dir.path().join("cut.mcap");
        std::fs::write(&cut, &bytes[..(bytes.len() as f64 * frac) as usize]).unwrap();
        let log = read_log(&cut).unwrap();
        let m = log.channel("/plate/setpoint").map_or(0, |c| c.len());
        assert!(m >= last, "a longer prefix must not read fewer messages");
        last = m;
        let ticks = log
            .channel("/plate/setpoint")
            .map(|c| c.u64("tick").unwrap().to_vec())
            .unwrap_or_default();
        assert!(
            ticks.iter().enumerate().all(|(i, &t)| t == i as u64),
            "a prefix, in order"
        );
    }
}

#[test]
fn not_mcap_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.mcap");
    std::fs::write(&p, b"hello, not an mcap file at all").unwrap();
    let e = read_log(&p).unwrap_err();
    assert!(e.to_string().contains("not an MCAP log"), "{e}");
    let e = read_log(&dir.path().join("missing.mcap")).unwrap_err();
    assert!(e.to_string().contains("cannot read log file"), "{e}");
}

#[test]
fn bad_options_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let e = LogWriter::create(
        &dir.path().join("o.mcap"),
        WriterOptions {
            chunk_ticks: 0,
            ..Default::default()
        },
        scene(),
        &BTreeMap::new(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("chunk_ticks = 0"), "{e}");
}
