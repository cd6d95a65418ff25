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
