//! The UDP plant link under faults: plate-ctl in real time drives the
//! built-in model served over UDP (tests/common/model_plant.rs) through a
//! seeded fault proxy (tests/common/chaos.rs) on 127.0.0.1.
//!
//! | fault | expected |
//! |---|---|
//! | 2 % and 5 % loss each way | the goal set is reached (the paper's scheme); missed replies counted in `/timing` |
//! | duplicates, reordering, jitter | no stale reply is ever used (from the log) |
//! | a 200 ms outage | a fault within `plant_timeout_ms`; the plate back to level and rest; the outage in `/events` |
//!
//! In every case the proxy checks the controller's datagrams before any
//! fault: each one decodes (so no NaN) and no set-point is beyond the
//! limits; and the log is complete and readable.
//!
//! `cargo test --release -p plate-ctl --test chaos`

mod common;
use common::chaos::{ChaosProxy, ChaosStats, DirFaults, Faults};
use common::model_plant::ModelPlant;
use common::*;

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::Duration;

use plate_log::{LogData, SummaryMsg, read_log, read_messages};
use plate_wire::Command;

// One test at a time (`serial()`): each is a real-time run whose plant and
// proxy threads must keep up on a 2-core machine.

struct Outcome {
    out: Output,
    log: LogData,
    log_path: PathBuf,
    summary: SummaryMsg,
    chaos: ChaosStats,
}

/// The production plant timeout, which the outage test measures.
const PLANT_TIMEOUT_MS: f64 = 20.0;
/// The plant timeout of the loss and reordering runs. They test what the
/// link does with each datagram, and 200 ms of silence is beyond any run
/// of lost datagrams they draw (5 % loss: 200 in a row has probability
/// 10⁻²⁶⁰). A shared 2-core VM that stalls the loop or the plant thread
/// for 20 ms (measured: wake-ups up to 17 ms late with the host taking
/// 13 % of the CPU) would otherwise end them in a timeout the fault did
/// not cause.
const LINK_TEST_TIMEOUT_MS: f64 = 200.0;

/// A real-time paper run through a proxy with `faults` and the given plant
/// timeout; the config's reply wait is the longest allowed (900 µs) so
/// that a loaded machine does not add misses of its own.
fn chaos_run(dir: &Path, faults: Faults, plant_timeout_ms: f64) -> Outcome {
    let plant = ModelPlant::start(Duration::from_secs(90));
    let proxy = ChaosProxy::start(
        plant.port,
        faults,
        paper_limits(),
        Box::new(|b| Command::decode(b).ok()),
    );
    // The paper's scheme: its cycles end at rest and are measured there, so
    // a lost command or reply costs it accuracy, not the goal. (The
    // predictive controller's estimate follows the commanded motion, which
    // a lost command breaks; under 2 % loss it does not settle in 20 s.)
    let cfg = config_with(
        dir,
        "chaos.toml",
        "reply_wait_us = 600.0",
        "reply_wait_us = 900.0",
    );
    let text = std::fs::read_to_string(&cfg).unwrap();
    let timeout = format!("plant_timeout_ms = {PLANT_TIMEOUT_MS:.1}");
    assert!(text.contains(&timeout), "paper.toml has no `{timeout}`");
    let text = as_paper_scheme(&text).replacen(
        &timeout,
        &format!("plant_timeout_ms = {plant_timeout_ms:.1}"),
        1,
    );
    std::fs::write(&cfg, text).unwrap();
    let log_path = dir.join("chaos.mcap");
    let url = format!("udp://127.0.0.1:{}", proxy.port);
    let out = run(&[
        "run",
        "--config",
        s(&cfg),
        "--log",
        s(&log_path),
        "--quiet",
        "--plant",
        &url,
    ]);
    let chaos = proxy.finish();
    plant.finish();
    let log = read_log(&log_path).unwrap();
    assert!(log.complete, "log not complete");
    let summary: SummaryMsg = read_messages(&log_path).unwrap().remove(0);
    let o = Outcome {
        out,
        log,
        log_path,
        summary,
        chaos,
    };
    check_wire(&o);
    let (c, m) = (&o.chaos, &o.summary);
    eprintln!(
        "chaos: end {} after {} ticks | up {:?} | down {:?} | missed replies {} | wire max |sp|/limit {:.3}",
        m.end_reason,
        m.tick + 1,
        c.up,
        c.down,
        m.plant_missed_replies,
        c.wire.max_ratio
    );
    o
}

/// No set-point beyond the limits and nothing undecodable (a NaN would
/// not decode) reached the wire.
fn check_wire(o: &Outcome) {
    let w = o.chaos.wire;
    assert!(w.set_points > 100, "{w:?}");
    assert_eq!(w.undecodable, 0, "{w:?}");
    assert_eq!(w.beyond_limits, 0, "{w:?}");
    assert!(w.max_ratio <= 1.0, "{w:?}");
}

fn events(log: &LogData) -> Vec<String> {
    log.channel("/events")
        .unwrap()
        .text("kind")
        .unwrap()
        .to_vec()
}

/// The `/timing` counters agree with the summary and the proxy.
fn check_missed_counted(o: &Outcome) {
    let t = o.log.channel("/timing").unwrap();
    let missed = t.u64("plant_missed_total").unwrap();
    let last = *missed.last().unwrap();
    assert_eq!(last, o.summary.plant_missed_replies);
    assert!(missed.windows(2).all(|w| w[0] <= w[1]));
    // Every datagram lost either way costs that tick its reply.
    let lost = o.chaos.up.dropped + o.chaos.down.dropped;
    assert!(last >= lost * 9 / 10, "missed {last} < lost {lost}");
    // Each tick logs whether its measurement was fresh: the counts agree.
    let stale = o
        .log
        .channel("/plate/measured")
        .unwrap()
        .u64("stale")
        .unwrap();
    let held = stale.iter().filter(|&&s| s == 1).count() as u64;
    assert!(
        held <= last && held + 1 >= last,
        "held {held}, missed {last}"
    );
}

/// Every reply the controller used answered the command of the tick
/// before: with ideal actuators the measured plate at tick t is exactly
/// the set-point of tick t − 1, and a stale reply (to an older command)
/// would carry an older set-point.
fn check_no_stale_reply_used(log: &LogData) -> usize {
    let sp = log.channel("/plate/setpoint").unwrap();
    let m = log.channel("/plate/measured").unwrap();
    let stale = m.u64("stale").unwrap();
    let mut used = 0;
    for f in plate_log::channels::PLATE_FIELDS {
        let (a, b) = (sp.f64(f).unwrap(), m.f64(f).unwrap());
        used = 0;
        for t in 1..b.len() {
            if stale[t] == 0 {
                used += 1;
                assert_eq!(
                    b[t].to_bits(),
                    a[t - 1].to_bits(),
                    "tick {t}: measured {f} is not the reply to command {}",
                    t - 1
                );
            }
        }
    }
    used
}

fn loss_case(p: f64, seed: u64) {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let lossy = DirFaults {
        drop: p,
        ..Default::default()
    };
    let o = chaos_run(
        dir.path(),
        Faults {
            up: lossy,
            down: lossy,
            seed,
            ..Default::default()
        },
        LINK_TEST_TIMEOUT_MS,
    );
    let (out, err) = texts(&o.out);
    assert_eq!(o.out.status.code(), Some(0), "{out}\n{err}\n{:?}", o.chaos);
    assert!(out.contains("goal REACHED"), "{out}");
    assert_eq!(o.summary.end_reason, "goal_reached");
    assert!(
        o.chaos.up.dropped > 0 && o.chaos.down.dropped > 0,
        "{:?}",
        o.chaos
    );
    check_missed_counted(&o);
    check_no_stale_reply_used(&o.log);
    assert!(o.log_path.exists());
}

#[test]
fn two_percent_loss_each_way_reaches_the_goal() {
    loss_case(0.02, 2);
}

#[test]
fn five_percent_loss_each_way_reaches_the_goal() {
    loss_case(0.05, 5);
}

#[test]
fn duplicates_and_reordering_never_use_a_stale_reply() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let messy = DirFaults {
        duplicate: 0.05,
        reorder: 0.03,
        reorder_window: 2,
        jitter_us: 150,
        ..Default::default()
    };
    let o = chaos_run(
        dir.path(),
        Faults {
            up: messy,
            down: messy,
            seed: 7,
            ..Default::default()
        },
        LINK_TEST_TIMEOUT_MS,
    );
    let (out, err) = texts(&o.out);
    assert!(
        matches!(o.out.status.code(), Some(0) | Some(1)),
        "{out}\n{err}"
    );
    let c = o.chaos;
    assert!(c.up.duplicated > 0 && c.down.duplicated > 0, "{c:?}");
    assert!(c.up.reordered > 0 && c.down.reordered > 0, "{c:?}");
    let used = check_no_stale_reply_used(&o.log);
    assert!(used > 1000, "only {used} fresh replies");
    // Duplicated and overtaken replies arrived and were refused.
    let rej = o
        .log
        .channel("/timing")
        .unwrap()
        .u64("plant_rejected_total")
        .unwrap();
    assert!(*rej.last().unwrap() > 0, "no reply rejected: {c:?}");
    check_missed_counted(&o);
}

#[test]
fn a_200_ms_outage_faults_in_time_and_brings_the_plate_to_rest() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let o = chaos_run(
        dir.path(),
        Faults {
            outage: Some((Duration::from_millis(1000), Duration::from_millis(200))),
            seed: 200,
            ..Default::default()
        },
        PLANT_TIMEOUT_MS,
    );
    let (out, err) = texts(&o.out);
    assert_eq!(o.out.status.code(), Some(3), "{out}\n{err}");
    assert!(err.contains("stopped answering"), "{err}");
    assert_eq!(o.summary.end_reason, "plant_timeout");
    assert!(o.chaos.up.outage_dropped + o.chaos.down.outage_dropped > 0);
    // The fault state within plant_timeout_ms = 20 ms (20 ticks) of the
    // last reply used.
    let stale = o
        .log
        .channel("/plate/measured")
        .unwrap()
        .u64("stale")
        .unwrap();
    let names = o
        .log
        .channel("/controller/status")
        .unwrap()
        .text("fault_name")
        .unwrap()
        .to_vec();
    let first_fault = names.iter().position(|n| n == "plant_timeout").unwrap();
    let last_fresh = stale[..first_fault].iter().rposition(|&s| s == 0).unwrap();
    assert!(
        first_fault > last_fresh && first_fault <= last_fresh + 21,
        "fault at tick {first_fault}, last fresh reply at tick {last_fresh}"
    );
    // Back to level and rest: the last set-point is exactly zero, and the
    // proxy saw none beyond the limits (check_wire).
    let sp = o.log.channel("/plate/setpoint").unwrap();
    let n = sp.len() - 1;
    for f in plate_log::channels::PLATE_FIELDS {
        assert_eq!(sp.f64(f).unwrap()[n], 0.0, "{f} not at rest at the end");
    }
    // The outage is in /events: the silence, the timeout and, once the
    // link is back while the plate is still being brought to rest, the
    // plant answering again.
    let ev = events(&o.log);
    for k in ["plant_silent", "plant_timeout"] {
        assert!(ev.iter().any(|e| e == k), "no {k}: {ev:?}");
    }
    // When the link comes back, the fault stays latched: the replies are
    // used again as measurements, the controller stays in its fault state
    // to the end, and the set-point keeps going to rest.
    let evc = o.log.channel("/events").unwrap();
    let ticks = evc.u64("tick").unwrap();
    let timeout_tick = ticks[ev.iter().position(|e| e == "plant_timeout").unwrap()];
    assert!(
        ev.iter().any(|e| e == "plant_back"),
        "the link did not come back before the plate was at rest: {ev:?}"
    );
    let back_tick = ticks[ev.iter().rposition(|e| e == "plant_back").unwrap()];
    assert!(back_tick > timeout_tick);
    assert!(
        names[first_fault..].iter().all(|n| n == "plant_timeout"),
        "the fault was released"
    );
    assert!(stale[back_tick as usize + 1..].contains(&0));
    check_no_stale_reply_used(&o.log);
}
