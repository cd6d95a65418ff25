//! Bad configs and bad command lines: exit code 2, a message that names the
//! key, the value and what is allowed, and never a panic.
//!
//! `cargo test --workspace --release -p plate-ctl --test bad_config`

mod common;
use common::*;

#[test]
fn bad_configs_exit_2_with_the_right_message() {
    let dir = tempfile::tempdir().unwrap();
    // (replace this, with this, every one of these must be in the message)
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "mass_g = 48.0",
            "mass_g = 0.0",
            &["object.mass_g", "= 0", "greater than 0"],
        ),
        (
            "mass_g = 48.0",
            "mass_g = -5.0",
            &["object.mass_g", "-5", "greater than 0"],
        ),
        (
            "mu = 0.6 ",
            "mu = 7.0 ",
            &["object.mu", "7", "between 0.01 and 2"],
        ),
        (
            "shape = \"disk\"",
            "shape = \"triangle\"",
            &[
                "object.shape",
                "triangle",
                "\"disk\", \"rectangle\" or \"polygon\"",
            ],
        ),
        (
            "radius_mm = 34.0",
            "radius_mm = 34.0\nwidth_mm = 3.0",
            &["object.width_mm", "absent for shape = \"disk\""],
        ),
        (
            "radius_mm = 34.0",
            "raduis_mm = 34.0",
            &["unknown field `raduis_mm`", "radius_mm"],
        ),
        (
            "mu = 0.6 ",
            "mu = \"slippery\" ",
            &["mu", "invalid type", "string"],
        ),
        (
            "x_stroke_mm = 15.0",
            "x_stroke_mm = nan",
            &["limits.x_stroke_mm", "NaN", "greater than 0"],
        ),
        (
            "[goal]\nx_mm = 70.0",
            "[goal]\nx_mm = 140.0",
            &["goal.x_mm", "140", "strictly inside the plate"],
        ),
        (
            "rate_hz = 1000.0",
            "rate_hz = 5000.0",
            &["sensor.rate_hz", "5000", "between 1 and 1000 Hz"],
        ),
        (
            "log_queue = 8192",
            "log_queue = 3",
            &["timing.log_queue", "3", "between 16 and 1000000"],
        ),
        ("[timing]", "[timming]", &["unknown field `timming`"]),
        (
            "[timing]\nduration_s = 20.0",
            "[timing]",
            &["missing field `duration_s`"],
        ),
        (
            "kind = \"predictive\"",
            "kind = \"mpc\"",
            &["controller.kind", "\"mpc\"", "\"predictive\" or \"paper\""],
        ),
        (
            "steps_per_tick = 96",
            "steps_per_tick = 0",
            &["controller.steps_per_tick", "0", "between 1 and 1000"],
        ),
        (
            "kind = \"predictive\"",
            "kind = \"paper\"",
            &[
                "controller.steps_per_tick",
                "only with kind = \"predictive\"",
            ],
        ),
        (
            "steps_per_tick = 96",
            "steps_per_tick = 96\nmu_band_initial = 0.95",
            &["controller.mu_band_initial", "0.95", "below 0.9"],
        ),
        // The controller cannot make the object slide along x with |X''| <= 3 m/s^2 < mu g.
        (
            "x_accel_m_s2 = 20.0",
            "x_accel_m_s2 = 3.0",
            &["rejected by the controller"],
        ),
    ];
    for (i, (from, to, want)) in cases.iter().enumerate() {
        let cfg = config_with(dir.path(), &format!("bad{i}.toml"), from, to);
        let out = run(&["run", "--config", s(&cfg), "--fast", "--quiet"]);
        let (stdout, stderr) = texts(&out);
        assert_eq!(
            out.status.code(),
            Some(2),
            "case {i} ({to}): exit {:?}\n{stderr}",
            out.status
        );
        assert!(!stderr.contains("panicked"), "case {i}: panic\n{stderr}");
        for w in *want {
            assert!(
                stderr.contains(w),
                "case {i} ({to}): message lacks `{w}`:\n{stderr}"
            );
        }
        assert!(
            stdout.is_empty(),
            "case {i}: printed a summary for a bad config"
        );
    }
}

#[test]
fn missing_file_and_bad_arguments_exit_2() {
    let out = run(&["run", "--config", "/nonexistent/x.toml", "--fast"]);
    let (_, e) = texts(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("cannot read config file /nonexistent/x.toml"),
        "{e}"
    );

    let cfg = paper_config();
    let out = run(&["run", "--config", s(&cfg), "--fast", "--duration-s", "-1"]);
    let (_, e) = texts(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--duration-s -1") && e.contains("greater than 0"),
        "{e}"
    );

    let out = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--plant",
        "tcp://1.2.3.4:5",
    ]);
    let (_, e) = texts(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("expected `builtin` or `udp://HOST:PORT`"), "{e}");

    let out = run(&["run", "--fast"]);
    assert_eq!(out.status.code(), Some(2));

    let out = run(&["--help"]);
    let (o, _) = texts(&out);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        o.contains("run")
            && o.contains("inspect")
            && o.contains("bench-rt")
            && o.contains("Exit codes"),
        "{o}"
    );

    // A log that cannot be created: exit 4 before the loop starts.
    let out = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--log",
        "/proc/no/such/dir/run.mcap",
    ]);
    let (o, e) = texts(&out);
    assert_eq!(out.status.code(), Some(4), "{e}");
    assert!(e.contains("/proc/no/such/dir") && o.is_empty(), "{e}");

    let out = run(&["inspect", "/nonexistent/run.mcap"]);
    let (_, e) = texts(&out);
    assert_eq!(out.status.code(), Some(4), "{e}");
    assert!(e.contains("cannot read log file"), "{e}");
}
