//! The binary driving an external plant over UDP (plate-wire protocol):
//! an in-test plant that wraps the plate-core model reaches the goal like
//! the built-in one, bit for bit; a plant that stops answering puts the
//! loop into its safe fault state within the configured timeout, and the run
//! ends with a clear message, exit code 3 and a complete log.
//!
//! `cargo test --workspace --release -p plate-ctl --test run_udp`

mod common;
use common::*;

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use plate_core::{Model, ModelParams, ObjectState, PlateState};
use plate_log::{SummaryMsg, read_log, read_messages};
use plate_wire::{Command, ObjectPose, PlateSample, Reply};

// One test at a time (`serial()`): the real-time case needs its plant thread
// to answer within `reply_wait_us`, which a CPU-bound neighbour test on this
// 2-core machine could prevent.

/// A lockstep plant on 127.0.0.1: the plate-core model with ideal
/// actuators (what the built-in plant does), answering at most
/// `answer_setpoints` SetPoint commands.
fn spawn_plant(answer_setpoints: u64) -> (u16, Arc<AtomicBool>, std::thread::JoinHandle<()>) {
    spawn_plant_opts(answer_setpoints, u64::MAX, u64::MAX, 0..0)
}

/// As [`spawn_plant`], and reporting the object fallen from step `fell_at`
/// on, its own watchdog as having taken over from step `watchdog_at` on,
/// and the object lifting off at the steps in `lift_off`.
fn spawn_plant_opts(
    answer_setpoints: u64,
    fell_at: u64,
    watchdog_at: u64,
    lift_off: std::ops::Range<u64>,
) -> (u16, Arc<AtomicBool>, std::thread::JoinHandle<()>) {
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = sock.local_addr().unwrap().port();
    sock.set_read_timeout(Some(Duration::from_millis(50)))
        .unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let st = stop.clone();
    let h = std::thread::spawn(move || {
        // Answer like a real-time plant would: under SCHED_FIFO (below the
        // loop's 80) when allowed, so that a busy machine does not delay
        // the replies past the loop's wait (falls back silently otherwise).
        let _ = plate_ctl::rt::setup_realtime(70, None);
        let mut model = Model::new(ModelParams::paper_disk()).unwrap();
        let mut obj = ObjectState::default();
        let mut plate = PlateState::default();
        let (mut tick, mut answered) = (0u64, 0u64);
        let mut buf = [0u8; 256];
        while !st.load(Ordering::Relaxed) {
            let Ok((n, from)) = sock.recv_from(&mut buf) else {
                continue;
            };
            let Ok(cmd) = Command::decode(&buf[..n]) else {
                continue;
            };
            match cmd {
                Command::Reset { object, .. } => {
                    model.reset();
                    obj = ObjectState::at_rest(object.x_m, object.y_m, object.theta_rad);
                    plate = PlateState::default();
                    tick = 0;
                }
                Command::SetPoint { plate: p, .. } => {
                    if answered >= answer_setpoints {
                        continue; // gone silent
                    }
                    answered += 1;
                    plate = PlateState::from(p);
                    model.step(&mut obj, &plate, 1e-3).unwrap();
                    tick += 1;
                }
                Command::Ping { .. } => {}
            }
            let reply = Reply {
                seq: cmd.seq(),
                tick,
                plate: PlateSample::from(plate),
                object: ObjectPose {
                    x_m: obj.x,
                    y_m: obj.y,
                    theta_rad: obj.theta,
                },
                object_pose_valid: true,
                fell: tick >= fell_at,
                lift_off: lift_off.contains(&tick),
                watchdog: tick >= watchdog_at,
            };
            sock.send_to(&reply.encode().unwrap(), from).unwrap();
        }
    });
    (port, stop, h)
}

/// `plate-ctl run` of the paper config, `--fast --quiet`, against the
/// in-test plant `plant` (stopped and joined once the run ends), logging
/// to `log`: the output, its stdout and its stderr.
fn run_against(
    plant: (u16, Arc<AtomicBool>, std::thread::JoinHandle<()>),
    log: &std::path::Path,
) -> (std::process::Output, String, String) {
    let (port, stop, h) = plant;
    let url = format!("udp://127.0.0.1:{port}");
    let o = run(&[
        "run",
        "--config",
        s(&paper_config()),
        "--log",
        s(log),
        "--fast",
        "--quiet",
        "--plant",
        &url,
    ]);
    let (out, err) = texts(&o);
    stop.store(true, Ordering::Relaxed);
    h.join().unwrap();
    (o, out, err)
}

#[test]
fn udp_plant_reaches_the_goal_like_the_builtin_one() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let (udp_log, builtin_log) = (dir.path().join("udp.mcap"), dir.path().join("builtin.mcap"));
    let (o, out, err) = run_against(spawn_plant(u64::MAX), &udp_log);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(out.contains("goal REACHED"), "{out}");
    let o = run(&[
        "run",
        "--config",
        s(&paper_config()),
        "--log",
        s(&builtin_log),
        "--fast",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0));
    // Same model on both sides of the socket, and the wire carries f64 bit
    // for bit: the set-points and poses agree exactly.
    let (a, b) = (read_log(&udp_log).unwrap(), read_log(&builtin_log).unwrap());
    for (topic, field) in [
        ("/plate/setpoint", "x_ddot_m_s2"),
        ("/plate/setpoint", "theta_rad"),
        ("/object/true", "x_m"),
        ("/object/true", "theta_rad"),
    ] {
        let (p, q) = (
            a.channel(topic).unwrap().f64(field).unwrap(),
            b.channel(topic).unwrap().f64(field).unwrap(),
        );
        assert_eq!(p.len(), q.len(), "{topic}");
        assert!(
            p.iter().zip(q).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{topic}.{field} differs"
        );
    }
    assert!(a.metadata["hyperplate.run"]["plant"].starts_with("udp://127.0.0.1:"));
}

fn silent_case(fast: bool) {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    // Answers 1500 set-points (1.5 s), then goes silent.
    let (port, stop, h) = spawn_plant(1500);
    let log_path = dir.path().join("silent.mcap");
    // Real time: the longest reply wait the config allows (900 µs).
    let cfg = if fast {
        paper_config()
    } else {
        config_with(
            dir.path(),
            "wait.toml",
            "reply_wait_us = 600.0",
            "reply_wait_us = 900.0",
        )
    };
    let plant = format!("udp://127.0.0.1:{port}");
    let mut args = vec![
        "run",
        "--config",
        s(&cfg),
        "--log",
        s(&log_path),
        "--quiet",
        "--plant",
        &plant,
    ];
    if fast {
        args.push("--fast");
    }
    let o = run(&args);
    let (out, err) = texts(&o);
    stop.store(true, Ordering::Relaxed);
    h.join().unwrap();
    assert_eq!(o.status.code(), Some(3), "{out}\n{err}");
    assert!(
        err.contains("stopped answering") && err.contains("safe fault state"),
        "{err}"
    );

    let log = read_log(&log_path).unwrap();
    assert!(
        log.complete,
        "the log must be complete after a plant timeout"
    );
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(sum.end_reason, "plant_timeout");
    let st = log.channel("/controller/status").unwrap();
    let names = st.text("fault_name").unwrap();
    let first_fault = names
        .iter()
        .position(|n| n == "plant_timeout")
        .expect("no fault state");
    let meas = log.channel("/plate/measured").unwrap();
    let stale = meas.u64("stale").unwrap();
    // The measurement at tick k comes from the reply to command k-1; tick
    // 1500's command is the first unanswered one. (In real time a reply can
    // also come late now and then before that: that tick holds the previous
    // measurement, and the silence counter restarts at the next reply.)
    let last_fresh = stale.iter().rposition(|&s| s == 0).unwrap();
    if fast {
        assert_eq!(last_fresh, 1500);
        assert!(stale[..1501].iter().all(|&s| s == 0));
    } else {
        assert!(last_fresh <= 1500);
    }
    // The loop is in its fault state within plant_timeout_ms = 20 ms of the
    // last reply: 20 ticks of 1 ms in real time; in --fast each tick waits
    // the whole fast_plant_timeout_ms = 1 s, so the very next tick.
    let budget = if fast { 1 } else { 20 };
    assert!(
        first_fault > last_fresh && first_fault <= last_fresh + budget,
        "fault at tick {first_fault}, last reply used at tick {last_fresh}"
    );
    // And from then on the set-point goes back to level and rest, within the limits.
    let sp = log.channel("/plate/setpoint").unwrap();
    let n = sp.len() - 1;
    for f in plate_log::channels::PLATE_FIELDS {
        assert_eq!(sp.f64(f).unwrap()[n], 0.0, "{f} not at rest at the end");
    }
    let ev = log
        .channel("/events")
        .unwrap()
        .text("kind")
        .unwrap()
        .to_vec();
    assert!(
        ev.iter().any(|k| k == "plant_silent") && ev.iter().any(|k| k == "plant_timeout"),
        "{ev:?}"
    );
}

#[test]
fn silent_plant_faults_within_the_timeout_fast() {
    silent_case(true);
}

#[test]
fn silent_plant_faults_within_the_timeout_realtime() {
    silent_case(false);
}

#[test]
fn no_plant_at_all_is_a_clear_error() {
    let _serial = serial();
    // Nothing listens on this port (bound, then dropped).
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let plant = format!("udp://127.0.0.1:{port}");
    let o = run(&[
        "run",
        "--config",
        s(&paper_config()),
        "--fast",
        "--quiet",
        "--plant",
        &plant,
    ]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("did not answer Reset within 2500 ms"), "{err}");
}

#[test]
fn a_fallen_object_ends_the_run() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("fell.mcap");
    let (o, out, err) = run_against(spawn_plant_opts(u64::MAX, 700, u64::MAX, 0..0), &log_path);
    assert_eq!(o.status.code(), Some(5), "{out}\n{err}");
    assert!(err.contains("left the plate"), "{err}");
    let log = read_log(&log_path).unwrap();
    assert!(log.complete);
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(sum.end_reason, "fell");
    // The reply to command 699 (plant step 700) is the first with the flag:
    // tick 700 sees it and ends the run before commanding anything.
    assert_eq!(log.channel("/plate/setpoint").unwrap().len(), 700);
    let ev = log.channel("/events").unwrap();
    let i = ev
        .text("kind")
        .unwrap()
        .iter()
        .position(|k| k == "fell")
        .expect("no fell event");
    assert_eq!(ev.u64("tick").unwrap()[i], 700);
}

/// A lift-off the plant reports is counted tick by tick (the summary, its
/// printed line) and logged as an event at its first tick; it does not end
/// the run, which still reaches the goal (the report does not move the
/// in-test plant's object).
#[test]
fn a_lift_off_the_plant_reports_is_counted_and_logged() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("lift.mcap");
    let (o, out, err) = run_against(
        spawn_plant_opts(u64::MAX, u64::MAX, u64::MAX, 500..520),
        &log_path,
    );
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(out.contains("; lift-off ticks: 20\n"), "{out}");
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(sum.lift_off_ticks, 20);
    let log = read_log(&log_path).unwrap();
    let ev = log.channel("/events").unwrap();
    let kinds = ev.text("kind").unwrap();
    let i = kinds
        .iter()
        .position(|k| k == "lift_off")
        .expect("no lift_off event");
    assert_eq!(kinds.iter().filter(|k| *k == "lift_off").count(), 1);
    // the reply to command 499 is plant step 500, the first flagged
    assert_eq!(ev.u64("tick").unwrap()[i], 500);
}

#[test]
fn a_plant_whose_watchdog_took_over_is_not_followed() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("watchdog.mcap");
    let (o, out, err) = run_against(spawn_plant_opts(u64::MAX, u64::MAX, 600, 0..0), &log_path);
    // Its flagged replies are not used: the loop faults as on a silent
    // plant and brings the set-point to rest.
    assert_eq!(o.status.code(), Some(3), "{out}\n{err}");
    let log = read_log(&log_path).unwrap();
    assert!(log.complete);
    let sum: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    assert_eq!(sum.end_reason, "plant_timeout");
    let stale = log
        .channel("/plate/measured")
        .unwrap()
        .u64("stale")
        .unwrap();
    // The reply to command 599 (plant step 600) is the first flagged one.
    assert_eq!(stale.iter().position(|&s| s == 1), Some(600));
}
