//! `plate-ctl fit-friction` on logs that `plate-ctl run` itself wrote: the
//! μ of the run's plant is recovered from its plate motion and its noisy
//! vision frames (the fit is not told it; it reads only the object, plate
//! and gravity from the stored config), and files or data that cannot give
//! μ exit 2 with a message saying why.
//!
//! Run: `cargo test --release -p plate-ctl --test fit_friction -- --nocapture`.

mod common;

use std::path::Path;

use common::rapier_plant::RapierPlant;
use common::{config_with, paper_config, run, s, texts};

/// A `--fast --quiet` run of `cfg` logged to `log`, with `extra` arguments;
/// it must end with the goal reached or not (exit 0 or 1).
fn logged_run(cfg: &Path, log: &Path, extra: &[&str]) {
    let mut args = vec![
        "run",
        "--config",
        s(cfg),
        "--log",
        s(log),
        "--fast",
        "--quiet",
    ];
    args.extend(extra);
    let o = run(&args);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{:?}", texts(&o));
}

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
        logged_run(&cfg, &log, &[]);
        let o = run(&["fit-friction", s(&log)]);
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
    let o = run(&["fit-friction", s(&junk)]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("not an MCAP log"), "{err}");
    // A missing file.
    let o = run(&["fit-friction", s(&dir.path().join("none.mcap"))]);
    assert_eq!(o.status.code(), Some(2));
    // A run whose goal is its start: the plate never moves, nothing slides.
    let cfg = config_with(
        dir.path(),
        "still.toml",
        "[goal]\nx_mm = 70.0\ny_mm = 20.0\ntheta_deg = 120.0",
        "[goal]\nx_mm = 30.0\ny_mm = -20.0\ntheta_deg = 0.0",
    );
    let log = dir.path().join("still.mcap");
    logged_run(&cfg, &log, &["--duration-s", "1"]);
    let o = run(&["fit-friction", s(&log)]);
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
    let plant = RapierPlant::start();
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("rapier.mcap");
    logged_run(
        &paper_config(),
        &log,
        &["--duration-s", "3", "--plant", &plant.url()],
    );
    plant.finish();
    let o = run(&["fit-friction", s(&log)]);
    let (out, err) = texts(&o);
    println!("{out}{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
    // rapier's contact (balls, its own friction and compliance) is not the
    // model's: the residuals exceed 1.5x the 0.2 mm / 0.3 deg sensor noise
    assert!(out.contains("warning: the residuals"), "{out}");
}
