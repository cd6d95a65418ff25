//! `plate-ctl fit-friction` on logs that `plate-ctl run` itself wrote: the
//! μ of the run's plant is recovered from its plate motion and its noisy
//! vision frames (the fit is not told it; it reads only the object, plate
//! and gravity from the stored config), and files or data that cannot give
//! μ exit 2 with a message saying why.
//!
//! Run: `cargo test --release -p plate-ctl --test fit_friction -- --nocapture`.

mod common;

use common::{config_with, run, texts};

/// The number after `mu = ` on the report's first line.
fn fitted_mu(report: &str) -> f64 {
    let line = report.lines().find(|l| l.starts_with("mu = ")).unwrap();
    line[5..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn fit_friction_recovers_the_plant_mu_of_a_plate_ctl_log() {
    let dir = tempfile::tempdir().unwrap();
    for mu in ["0.45", "0.55"] {
        // The paper's task with a non-nominal μ (the paper's is 0.6).
        let cfg = config_with(
            dir.path(),
            &format!("mu{mu}.toml"),
            "mu = 0.6 ",
            &format!("mu = {mu} "),
        );
        let log = dir.path().join(format!("mu{mu}.mcap"));
        let o = run(&[
            "run",
            "--config",
            cfg.to_str().unwrap(),
            "--log",
            log.to_str().unwrap(),
            "--fast",
            "--quiet",
        ]);
        assert!(o.status.code().is_some_and(|c| c <= 1), "{:?}", texts(&o));
        let o = run(&["fit-friction", log.to_str().unwrap()]);
        let (out, err) = texts(&o);
        println!("{out}{err}");
        assert_eq!(o.status.code(), Some(0), "{err}");
        let fitted = fitted_mu(&out);
        let truth: f64 = mu.parse().unwrap();
        // Within 2 % (the requirement; the synthetic-log tests of plate-core
        // measure the error at 0.01-1 %).
        assert!(
            (fitted / truth - 1.0).abs() < 0.02,
            "mu {truth}: fitted {fitted}"
        );
        assert!(
            out.contains("interval") && out.contains("residual"),
            "{out}"
        );
    }
}

#[test]
fn fit_friction_refuses_bad_files_and_logs_without_slides() {
    let dir = tempfile::tempdir().unwrap();
    // Not a log at all.
    let junk = dir.path().join("junk.mcap");
    std::fs::write(&junk, "not an mcap file").unwrap();
    let o = run(&["fit-friction", junk.to_str().unwrap()]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("not an MCAP log"), "{err}");
    // A missing file.
    let o = run(&[
        "fit-friction",
        dir.path().join("none.mcap").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    // A run whose goal is its start: the plate never moves, nothing slides.
    let cfg = config_with(
        dir.path(),
        "still.toml",
        "[goal]\nx_mm = 70.0\ny_mm = 20.0\ntheta_deg = 120.0",
        "[goal]\nx_mm = 30.0\ny_mm = -20.0\ntheta_deg = 0.0",
    );
    let log = dir.path().join("still.mcap");
    let o = run(&[
        "run",
        "--config",
        cfg.to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--fast",
        "--quiet",
        "--duration-s",
        "1",
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{:?}", texts(&o));
    let o = run(&["fit-friction", log.to_str().unwrap()]);
    let (_, err) = texts(&o);
    println!("{err}");
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cannot tell mu") && err.contains("never slides"),
        "{err}"
    );
}

/// A log of another physics engine (plate-sim's rapier plant, in-process
/// over loopback, μ = 0.6): the fit still gives its best compromise, but
/// the residuals are far above the sensor noise and the report says the
/// model does not explain the data (the interval assumes it does).
#[test]
fn fit_friction_warns_when_the_model_does_not_explain_the_log() {
    use plate_core::{ObjectParams, PlateState, Shape};
    use plate_sim::validation::{Representation, scene_params};
    use plate_sim::{Plant, Scene};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};

    let object = ObjectParams::new(Shape::disk(0.034).unwrap(), 0.048, 0.6).unwrap();
    let mut rep = Representation {
        balls: 50,
        ..Representation::default()
    };
    rep.solver.max_dt = 250e-6;
    let scene = Scene::new(
        scene_params(&object, &rep).unwrap(),
        [0.03, -0.02, 0.0],
        PlateState::default(),
    )
    .unwrap();
    let mut plant = Plant::new(scene);
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = sock.local_addr().unwrap().port();
    let stop = Arc::new(AtomicBool::new(false));
    let st = stop.clone();
    let server =
        std::thread::spawn(move || plate_sim::plant::serve(&sock, &mut plant, &st, None).unwrap());
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("rapier.mcap");
    let o = run(&[
        "run",
        "--config",
        common::paper_config().to_str().unwrap(),
        "--log",
        log.to_str().unwrap(),
        "--fast",
        "--quiet",
        "--duration-s",
        "3",
        "--plant",
        &format!("udp://127.0.0.1:{port}"),
    ]);
    stop.store(true, Ordering::Relaxed);
    server.join().unwrap();
    assert!(o.status.code().is_some_and(|c| c <= 1), "{:?}", texts(&o));
    let o = run(&["fit-friction", log.to_str().unwrap()]);
    let (out, err) = texts(&o);
    println!("{out}{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
    // rapier's contact (balls, its own friction and compliance) is not the
    // model's: the residuals exceed 1.5x the 0.2 mm / 0.3 deg sensor noise
    assert!(out.contains("warning: the residuals"), "{out}");
}
