//! The binary driving the rapier plant of plate-sim over loopback UDP (the
//! plate-wire protocol): the paper's goal-set task is reached on an
//! independent physics engine, not only on the model the controller was
//! designed with.
//!
//! The plant is plate-sim's `Plant` served in-process on 127.0.0.1 (what
//! `cargo run -p plate-sim --release --bin plant` runs). rapier steps about
//! 2 ms of wall time per 1 ms at its accurate settings, slower than real
//! time, so the run uses `--fast` (lockstep: each tick waits for the reply)
//! and the faster representation (50 balls, 250 µs substeps, about 4x
//! faster; the README's validation section gives its accuracy).
//!
//! `cargo test --workspace --release -p plate-ctl --test run_rapier`

mod common;
use common::*;

use common::rapier_plant::RapierPlant;
use plate_log::{SummaryMsg, read_log, read_messages};

#[test]
fn rapier_plant_reaches_the_goal() {
    let plant = RapierPlant::start();

    let dir = tempfile::tempdir().unwrap();
    // Acceptance for the goal set on rapier: ±3 mm and ±5 deg (the
    // controller's own tolerance stays 1 mm, 2 deg).
    let cfg = config_with(
        dir.path(),
        "rapier.toml",
        "tolerance_mm = 2.0",
        "tolerance_mm = 3.0",
    );
    let text = std::fs::read_to_string(&cfg).unwrap().replacen(
        "tolerance_deg = 3.0",
        "tolerance_deg = 5.0",
        1,
    );
    std::fs::write(&cfg, text).unwrap();
    let log_path = dir.path().join("rapier.mcap");
    let plant_arg = plant.url();
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--log",
        s(&log_path),
        "--fast",
        "--quiet",
        "--plant",
        &plant_arg,
        "--duration-s",
        "30",
    ]);
    let (out, err) = texts(&o);
    let counters = plant.finish();
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(out.contains("goal REACHED"), "{out}");

    let log = read_log(&log_path).unwrap();
    assert!(log.complete);
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(
        sum.plant_missed_replies, 0,
        "lockstep: every command answered"
    );
    // The final pose is rapier's, reported over the wire.
    let t = log.channel("/object/true").unwrap();
    let n = t.len() - 1;
    let (x, y, th) = (
        t.f64("x_m").unwrap()[n],
        t.f64("y_m").unwrap()[n],
        t.f64("theta_rad").unwrap()[n],
    );
    assert!(
        (x - 0.07).abs() <= 3e-3 && (y - 0.02).abs() <= 3e-3,
        "({x}, {y})"
    );
    assert!(
        plate_core::math::wrap_angle(120f64.to_radians() - th).abs() <= 5f64.to_radians(),
        "θ {th}"
    );
    assert!(counters.malformed() == 0, "{counters:?}");
    eprintln!("rapier goal set: {out}");
}

/// A run started right after another against the same plant process is
/// served: the plant takes a new controller once the last has been silent
/// for its takeover (1 s), and the loop keeps sending its Reset for 2.5 s.
/// (With 1 s of Resets, every second run failed: "did not answer Reset".)
#[test]
fn back_to_back_runs_share_one_plant() {
    let plant = RapierPlant::start();
    let plant_arg = plant.url();
    let cfg = paper_config();
    for i in 0..2 {
        let t0 = std::time::Instant::now();
        let o = run(&[
            "run",
            "--config",
            s(&cfg),
            "--fast",
            "--quiet",
            "--plant",
            &plant_arg,
            "--duration-s",
            "0.05",
        ]);
        let (out, err) = texts(&o);
        assert!(
            !err.contains("did not answer Reset"),
            "run {i}: {out}\n{err}"
        );
        assert!(out.contains("50 ticks"), "run {i}: {out}\n{err}");
        eprintln!("run {i}: {:.2} s wall", t0.elapsed().as_secs_f64());
    }
    assert_eq!(plant.finish().resets, 2);
}
