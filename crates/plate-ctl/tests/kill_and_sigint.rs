//! A run killed with SIGKILL leaves a log readable up to its last complete
//! chunk, losing at most about one second; SIGINT ends a run cleanly with a
//! complete log and exit code 130.
//!
//! `cargo test --workspace --release -p plate-ctl --test kill_and_sigint`

mod common;
use common::*;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use plate_log::{SummaryMsg, read_log, read_messages};

#[test]
fn sigkill_loses_at_most_about_one_second() {
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("killed.mcap");
    let mut child = Command::new(BIN)
        .args([
            "run",
            "--config",
            s(&paper_config()),
            "--log",
            s(&log_path),
            "--quiet",
            "--duration-s",
            "30",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    std::thread::sleep(Duration::from_millis(3300));
    child.kill().unwrap(); // SIGKILL
    let elapsed = t0.elapsed().as_secs_f64();
    child.wait().unwrap();

    let log = read_log(&log_path).unwrap();
    assert!(!log.complete, "a killed run has no footer");
    assert!(read_messages::<SummaryMsg>(&log_path).unwrap().is_empty());
    let ticks = log.channel("/plate/setpoint").unwrap().len() as f64;
    // The loop ran for at most `elapsed` s (less its start-up); the writer
    // closes a chunk every 1000 ticks, so at most ~1000 ticks plus the few
    // still queued are lost. 0.3 s covers the start-up before tick 0 (process
    // start, config, model, log file) on this machine.
    let lost = elapsed * 1000.0 - ticks;
    assert!(lost <= 1000.0 + 300.0, "lost {lost} ticks of {elapsed} s");
    assert!(ticks >= 1000.0, "only {ticks} ticks readable");
    // What is there is every tick from 0, in order, on every per-tick channel.
    for topic in [
        "/plate/setpoint",
        "/object/true",
        "/timing",
        "/controller/status",
    ] {
        let t = log.channel(topic).unwrap().u64("tick").unwrap();
        assert!(t.iter().enumerate().all(|(i, &k)| k == i as u64), "{topic}");
    }
    let out = run(&["inspect", s(&log_path)]);
    let (o, _) = texts(&out);
    assert_eq!(out.status.code(), Some(0), "{o}");
    assert!(o.contains("INCOMPLETE") && o.contains("no summary"), "{o}");
    // Leave a copy for the Python check (tests/python/test_ctl_log.py) if asked.
    if let Ok(p) = std::env::var("HYPERPLATE_KILLED_LOG") {
        std::fs::copy(&log_path, p).unwrap();
    }
}

#[test]
fn sigint_ends_cleanly_with_a_complete_log() {
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("int.mcap");
    let child = spawn(&[
        "run",
        "--config",
        s(&paper_config()),
        "--log",
        s(&log_path),
        "--quiet",
        "--duration-s",
        "30",
    ]);
    std::thread::sleep(Duration::from_millis(1500));
    let pid = child.id().to_string();
    let st = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(st.success());
    let out = child.wait_with_output().unwrap();
    let (stdout, stderr) = texts(&out);
    assert_eq!(out.status.code(), Some(130), "{stdout}\n{stderr}");
    assert!(stderr.contains("SIGINT"), "{stderr}");
    let log = read_log(&log_path).unwrap();
    assert!(log.complete, "SIGINT must leave a complete log");
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(sum.end_reason, "sigint");
    assert!(stdout.starts_with(&plate_ctl::app::format_summary(&sum)));
    // Every executed tick is logged.
    assert_eq!(
        log.channel("/plate/setpoint").unwrap().len() as u64,
        sum.tick + 1
    );
}
