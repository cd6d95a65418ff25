//! The binary end to end on the built-in plant: it reaches the paper's goal,
//! its log reads back and matches what it printed, `--fast` and real time
//! give bit-identical results, and an injected stall is survived without a
//! catch-up burst.
//!
//! `cargo test --workspace --release -p plate-ctl --test run_builtin`

mod common;
use common::*;

use plate_core::control::ActuatorLimits;
use plate_log::{LogData, SummaryMsg, read_log, read_messages};

fn limits_ok(log: &LogData) {
    // The paper config's limits (configs/paper.toml [limits]) = plate-core's defaults.
    let l = ActuatorLimits::default();
    let sp = log.channel("/plate/setpoint").unwrap();
    let bounds = [
        ("x_m", l.x.stroke),
        ("x_dot_m_s", l.x.speed),
        ("x_ddot_m_s2", l.x.accel),
        ("theta_rad", l.theta.stroke),
        ("theta_dot_rad_s", l.theta.speed),
        ("theta_ddot_rad_s2", l.theta.accel),
    ];
    for (f, m) in bounds {
        let v = sp.f64(f).unwrap();
        let worst = v.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        // Exact: the limiter clamps to the limit itself, so `<=` must hold bit for bit.
        assert!(worst <= m, "{f}: |{worst}| exceeds the limit {m}");
    }
}

#[test]
fn fast_run_reaches_the_goal_and_the_log_matches_the_printout() {
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("sub/paper.mcap");
    let out = run(&[
        "run",
        "--config",
        s(&paper_config()),
        "--log",
        s(&log_path),
        "--fast",
        "--quiet",
    ]);
    let (stdout, stderr) = texts(&out);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(stdout.contains("goal REACHED"), "{stdout}");

    let log = read_log(&log_path).unwrap();
    assert!(log.complete, "{:?}", log.stopped_early);
    let sums: Vec<SummaryMsg> = read_messages(&log_path).unwrap();
    assert_eq!(sums.len(), 1);
    let sum = &sums[0];
    // What it printed is exactly the summary in the log.
    assert!(
        stdout.starts_with(&plate_ctl::app::format_summary(sum)),
        "{stdout}"
    );
    assert_eq!(sum.reached, 1);
    assert_eq!(sum.end_reason, "goal_reached");
    assert_eq!(sum.dropped, 0, "--fast never drops log records");

    // Every tick is in the log, and the final true pose is within the
    // config's tolerance (acceptance: ±2 mm, ±3 deg on the built-in plant).
    let ticks = sum.tick + 1;
    let truth = log.channel("/object/true").unwrap();
    assert_eq!(truth.len() as u64, ticks);
    for topic in [
        "/plate/setpoint",
        "/plate/measured",
        "/object/observation",
        "/controller/status",
        "/timing",
    ] {
        assert_eq!(log.channel(topic).unwrap().len() as u64, ticks, "{topic}");
    }
    let n = truth.len() - 1;
    let (x, y, th) = (
        truth.f64("x_m").unwrap()[n],
        truth.f64("y_m").unwrap()[n],
        truth.f64("theta_rad").unwrap()[n],
    );
    assert!(
        (x - 0.070).abs() <= 2e-3 && (y - 0.020).abs() <= 2e-3,
        "final ({x}, {y})"
    );
    let dth = plate_core::math::wrap_angle(120f64.to_radians() - th);
    assert!(dth.abs() <= 3f64.to_radians(), "final θ error {dth}");
    // The printed final error is the log's last true pose.
    assert_eq!(sum.final_err_x_m, 0.070 - x);
    assert_eq!(sum.final_err_y_m, 0.020 - y);
    // Time base: tick k at k ms.
    assert_eq!(truth.time_s[n], n as f64 / 1000.0);
    limits_ok(&log);
    let modes = log
        .channel("/controller/status")
        .unwrap()
        .text("mode_name")
        .unwrap()
        .to_vec();
    for m in ["rotate", "translate_x", "translate_y", "done"] {
        assert!(modes.iter().any(|s| s == m), "mode {m} never seen");
    }
    // Metadata: the config text is in the log.
    assert!(log.metadata["hyperplate.run"]["config_toml"].contains("radius_mm = 34.0"));
    // The Foxglove channels are there.
    assert!(log.channel("/tf").unwrap().len() as u64 >= ticks / 10);
    assert!(!log.channel("/scene").unwrap().is_empty());

    // `inspect` reads it back.
    let o = run(&["inspect", s(&log_path)]);
    let (io, _) = texts(&o);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        io.contains("complete") && io.contains("goal REACHED") && io.contains("/object/true"),
        "{io}"
    );
}

fn channels_equal(a: &LogData, b: &LogData, topic: &str) {
    let (ca, cb) = (a.channel(topic).unwrap(), b.channel(topic).unwrap());
    assert_eq!(ca.len(), cb.len(), "{topic}: lengths");
    for (name, col) in &ca.columns {
        let other = &cb.columns[name];
        match (col.as_f64(), other.as_f64()) {
            (Some(x), Some(y)) => {
                for (i, (p, q)) in x.iter().zip(y).enumerate() {
                    assert_eq!(p.to_bits(), q.to_bits(), "{topic}.{name}[{i}]: {p} vs {q}");
                }
            }
            _ => assert_eq!(col, other, "{topic}.{name}"),
        }
    }
}

/// A 2 s real-time run and a `--fast` run of the same config write the same
/// numbers bit for bit (all channels but /timing), even with a 40 ms stall
/// injected into the real-time run: the plant steps once per executed tick,
/// so a stall skips deadlines, not simulated time.
#[test]
fn realtime_with_a_stall_is_bit_identical_to_fast_and_does_not_burst() {
    let dir = tempfile::tempdir().unwrap();
    let (fast, rt) = (dir.path().join("fast.mcap"), dir.path().join("rt.mcap"));
    let cfg = paper_config();
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--log",
        s(&fast),
        "--fast",
        "--quiet",
        "--duration-s",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(1), "{:?}", texts(&o)); // 2 s is too short to reach the goal
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--log",
        s(&rt),
        "--quiet",
        "--duration-s",
        "2",
        "--inject-stall-at-s",
        "1.0",
        "--inject-stall-ms",
        "40",
    ]);
    let (stdout, stderr) = texts(&o);
    assert_eq!(o.status.code(), Some(1), "{stdout}\n{stderr}");
    let (a, b) = (read_log(&fast).unwrap(), read_log(&rt).unwrap());
    for topic in [
        "/plate/setpoint",
        "/plate/measured",
        "/object/observation",
        "/object/true",
        "/controller/status",
    ] {
        channels_equal(&a, &b, topic);
    }
    limits_ok(&b);

    let sum: SummaryMsg = read_messages(&rt).unwrap().remove(0);
    assert_eq!(
        sum.tick + 1,
        2000,
        "simulated time is not shortened by the stall"
    );
    assert!(sum.overruns >= 1 && sum.misses >= 1, "{sum:?}");
    // The stall is 40 ms inside tick 1000: the next tick wakes ~40 ms late
    // and skips ~39-40 deadlines. The upper bound leaves room for the
    // hypervisor stalls of 10-100 ms this shared VM has now and then.
    assert!(
        (38..=150).contains(&sum.skipped_slots),
        "skipped {}",
        sum.skipped_slots
    );
    let t = b.channel("/timing").unwrap();
    let (slot, skipped, late) = (
        t.u64("slot").unwrap(),
        t.u64("skipped_slots").unwrap(),
        t.u64("wake_late_ns").unwrap(),
    );
    // The tick after the stall carries the skip; slots then advance one per tick (no burst).
    assert!(skipped[1001] >= 38, "tick 1001 skipped {}", skipped[1001]);
    assert!(
        late[1001] >= 38_000_000,
        "tick 1001 woke {} ns late",
        late[1001]
    );
    for k in 1..slot.len() {
        assert_eq!(slot[k], slot[k - 1] + 1 + skipped[k], "tick {k}");
    }
    // No catch-up burst anywhere: every tick that woke a whole period or
    // more late skipped exactly the deadlines it missed, so none ran for a
    // deadline already past. (A burst would be ~40 ticks after the stall
    // each started late by the backlog with nothing skipped.) This holds
    // however often the VM itself wakes the loop late; counting late ticks
    // after the stall did not: it failed a clean-clone CI run on a day the
    // VM woke 12-16 % of ticks late.
    for k in 1..late.len() {
        assert_eq!(
            skipped[k],
            late[k] / 1_000_000,
            "tick {k} woke {} ns late and skipped {}",
            late[k],
            skipped[k]
        );
    }
    let ev = b.channel("/events").unwrap();
    assert!(ev.text("kind").unwrap().iter().any(|k| k == "overrun"));
    assert!(stderr.contains("skipped"), "{stderr}");
}

#[test]
fn both_controllers_reach_the_goal_and_log_their_mu_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    let mut reached = Vec::new();
    for (cfg, kind) in [("paper.toml", "predictive"), ("paper-scheme.toml", "paper")] {
        let log_path = dir.path().join(format!("{kind}.mcap"));
        let out = run(&[
            "run",
            "--config",
            s(&root.join(cfg)),
            "--log",
            s(&log_path),
            "--fast",
            "--quiet",
        ]);
        let (stdout, stderr) = texts(&out);
        assert_eq!(out.status.code(), Some(0), "{kind}: {stdout}\n{stderr}");
        let log = read_log(&log_path).unwrap();
        limits_ok(&log);
        let st = log.channel("/controller/status").unwrap();
        let mu = st.f64("mu_estimate").unwrap();
        // both start from the configured 0.6; on the nominal plant the
        // estimate stays within 5 % of it
        assert_eq!(mu[0], 0.6, "{kind}");
        let last = *mu.last().unwrap();
        assert!(
            (last / 0.6 - 1.0).abs() < 0.05,
            "{kind}: mu estimate {last}"
        );
        let sums: Vec<SummaryMsg> = read_messages(&log_path).unwrap();
        assert_eq!(sums[0].reached, 1, "{kind}");
        // a run that ends inside the tolerance settled there no sooner than
        // it first entered it, and no later than its last tick
        let (first, settled) = (sums[0].reached_time_s, sums[0].settled_time_s);
        assert!(
            first >= 0.0 && settled >= first && settled <= sums[0].sim_time_s,
            "{kind}: first {first}, settled {settled}"
        );
        reached.push((kind, sums[0].reached_time_s));
    }
    println!("goal reached at: {reached:?}");
    // the predictive controller is the faster of the two (measured 4.1 s vs 7.7 s)
    assert!(reached[0].1 < reached[1].1, "{reached:?}");
}
