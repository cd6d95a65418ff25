//! `--live` end to end: a Foxglove WebSocket client (tests/common/live_client.rs,
//! written from the protocol) subscribes to a run and gets the log's own
//! messages; the log is unchanged by the stream; a stalled client and a
//! client that comes and goes change nothing in the run; bad addresses are
//! usage errors.
//!
//! `cargo test --release -p plate-ctl --test live`

mod common;
use common::live_client::{Frame, LiveClient, live_addr};
use common::*;

use std::collections::BTreeMap;
use std::process::Child;
use std::time::{Duration, Instant};

use base64::Engine;
use foxglove::Decode;
use foxglove::messages::FrameTransforms;
use plate_log::{CHANNELS, Encoding, SetpointMsg, read_log, read_raw};

// One test at a time (`serial()`): the real-time test's plate-ctl runs under
// SCHED_FIFO where it may, and on two cores it can starve another test's
// client past the server's end-of-run drain (which then counts the rest as
// dropped).

/// Waits for the child, at most `limit` (then kills it and fails: the run hung).
fn wait(mut child: Child, limit: Duration) -> (i32, String) {
    let t0 = Instant::now();
    loop {
        if let Some(st) = child.try_wait().unwrap() {
            let mut out = String::new();
            use std::io::Read;
            child
                .stdout
                .take()
                .unwrap()
                .read_to_string(&mut out)
                .unwrap();
            return (st.code().unwrap_or(-1), out);
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            panic!("the run did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `client ADDR: N sent, D dropped` lines of the run summary, in order.
fn client_lines(stdout: &str) -> Vec<(String, u64, u64)> {
    stdout
        .lines()
        .filter_map(|l| l.trim().strip_prefix("client "))
        .map(|l| {
            let (addr, rest) = l.split_once(": ").unwrap();
            let n: Vec<u64> = rest
                .split(|c: char| !c.is_ascii_digit())
                .filter(|s| !s.is_empty())
                .map(|s| s.parse().unwrap())
                .collect();
            (addr.to_string(), n[0], n[1])
        })
        .collect()
}

fn by_time(path: &std::path::Path, topic: &str) -> BTreeMap<u64, Vec<u8>> {
    read_raw(path, topic).unwrap().into_iter().collect()
}

/// The wall-clock fields: they differ between any two runs, `--fast` or
/// not, with `--live` or without (they time the loop itself).
const CLOCK_FIELDS: [(&str, &[&str]); 2] = [
    ("/timing", &["compute_ns", "plan_ns", "wake_late_ns"]),
    (
        "/summary",
        &[
            "wall_time_s",
            "jitter_p50_ns",
            "jitter_p99_ns",
            "jitter_p999_ns",
            "jitter_max_ns",
            "compute_p50_ns",
            "compute_p99_ns",
            "compute_p999_ns",
            "compute_max_ns",
            "plan_p50_ns",
            "plan_p99_ns",
            "plan_p999_ns",
            "plan_max_ns",
        ],
    ),
];

/// Every channel of two logs holds the same messages at the same times, byte
/// for byte, but the wall-clock fields; those are compared with them removed.
fn logs_equal_but_the_clock(a: &std::path::Path, b: &std::path::Path) {
    for spec in CHANNELS {
        let (ma, mb) = (
            read_raw(a, spec.topic).unwrap(),
            read_raw(b, spec.topic).unwrap(),
        );
        assert_eq!(ma.len(), mb.len(), "{}: message counts", spec.topic);
        let clock = CLOCK_FIELDS
            .iter()
            .find(|(t, _)| *t == spec.topic)
            .map(|(_, f)| *f);
        for (i, ((ta, da), (tb, db))) in ma.iter().zip(&mb).enumerate() {
            assert_eq!(ta, tb, "{}[{i}]: log times", spec.topic);
            match clock {
                None => assert!(da == db, "{}[{i}]: bytes differ", spec.topic),
                Some(fields) => {
                    let strip = |d: &[u8]| {
                        let mut v: serde_json::Value = serde_json::from_slice(d).unwrap();
                        for f in fields {
                            v.as_object_mut().unwrap().remove(*f).unwrap();
                        }
                        v
                    };
                    assert_eq!(strip(da), strip(db), "{}[{i}]", spec.topic);
                }
            }
        }
    }
    let (la, lb) = (read_log(a).unwrap(), read_log(b).unwrap());
    let (mut ma, mut mb) = (
        la.metadata[plate_log::RUN_METADATA].clone(),
        lb.metadata[plate_log::RUN_METADATA].clone(),
    );
    for m in [&mut ma, &mut mb] {
        m.remove("started_utc_unix_s").unwrap();
    }
    assert_eq!(ma, mb, "metadata");
}

/// A `--fast` run waits for the client's subscription, then streams: every
/// `/plate/setpoint` and `/tf` message the client gets is the log's message
/// of the same tick, byte for byte, thinned to every 10th tick (100 Hz), and
/// the events and the summary all arrive: the whole stream, up to the last
/// tick, before the server closes the connection. The log equals a run
/// without `--live` in everything but the loop's wall-clock timings.
#[test]
fn fast_run_streams_the_logs_own_messages_and_leaves_the_log_unchanged() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let (plain, live) = (dir.path().join("plain.mcap"), dir.path().join("live.mcap"));
    let cfg = paper_config();
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--log",
        s(&plain),
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", texts(&o));

    let mut child = spawn(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--log",
        s(&live),
        "--live",
        "127.0.0.1:0",
        "--live-wait-s",
        "60",
    ]);
    let (addr, stderr) = live_addr(child.stderr.take().unwrap());
    let mut c = LiveClient::connect(addr, None);

    // What is advertised is the log's channel table with the log's schemas.
    assert_eq!(c.server_info["name"], "plate-ctl");
    assert!(
        c.server_info["capabilities"]
            .as_array()
            .unwrap()
            .iter()
            .any(|x| x == "time")
    );
    assert_eq!(c.channels.len(), CHANNELS.len());
    for spec in CHANNELS {
        let ch = c.channel(spec.topic).clone();
        let want = spec.schema().unwrap();
        assert_eq!(ch["encoding"], spec.message_encoding(), "{}", spec.topic);
        assert_eq!(ch["schemaName"], want.name, "{}", spec.topic);
        assert_eq!(ch["schemaEncoding"], want.encoding, "{}", spec.topic);
        let schema = ch["schema"].as_str().unwrap();
        let data = match spec.encoding {
            Encoding::Json => schema.as_bytes().to_vec(),
            Encoding::FoxgloveProtobuf => base64::engine::general_purpose::STANDARD
                .decode(schema)
                .unwrap(),
        };
        assert!(
            data == want.data,
            "{}: advertised schema differs",
            spec.topic
        );
    }

    c.subscribe(&["/tf", "/plate/setpoint", "/log", "/summary"]);
    let mut frames = Vec::new();
    while let Some(f) = c.next() {
        frames.push(f);
    }
    let (code, stdout) = wait(child, Duration::from_secs(120));
    let stderr = stderr.join().unwrap();
    assert_eq!(code, 0, "{stdout}\n{stderr}");

    // The summary counts what this client got.
    let clients = client_lines(&stdout);
    assert_eq!(clients.len(), 1, "{stdout}");
    let (_, sent, dropped) = clients[0].clone();
    assert_eq!(sent as usize, frames.len(), "sent vs received");
    // The queue (4096) holds more than this whole stream (about 1500
    // messages), so nothing may be dropped even if the client lagged.
    assert_eq!(dropped, 0, "{stdout}");

    let sp_log = by_time(&live, "/plate/setpoint");
    let tf_log = by_time(&live, "/tf");
    let measured = read_log(&live).unwrap();
    let measured = measured.channel("/plate/measured").unwrap();
    let mx = measured.f64("x_m").unwrap();
    let mut sp_ticks = Vec::new();
    let mut tf_ticks = Vec::new();
    let mut last_time = None;
    let mut logs = Vec::new();
    let mut summary = None;
    for f in &frames {
        match f {
            Frame::Time(t) => last_time = Some(*t),
            Frame::Data {
                topic,
                log_time,
                payload,
            } => match topic.as_str() {
                "/plate/setpoint" => {
                    assert!(sp_log[log_time] == *payload, "setpoint at {log_time} ns");
                    assert_eq!(last_time, Some(*log_time), "time before tick");
                    let m: SetpointMsg = serde_json::from_slice(payload).unwrap();
                    assert_eq!(m.tick * 1_000_000, *log_time);
                    sp_ticks.push(m.tick);
                }
                "/tf" => {
                    assert!(tf_log[log_time] == *payload, "/tf at {log_time} ns");
                    // The server's time of a tick comes before its messages.
                    assert_eq!(last_time, Some(*log_time));
                    let tf = FrameTransforms::decode(&payload[..]).unwrap();
                    let plate = tf
                        .transforms
                        .iter()
                        .find(|t| t.child_frame_id == "plate")
                        .unwrap();
                    let tick = (*log_time / 1_000_000) as usize;
                    // world -> plate carries the measured X of that tick exactly.
                    let x = plate.translation.as_ref().unwrap().x;
                    assert_eq!(x.to_bits(), mx[tick].to_bits(), "tick {tick}");
                    tf_ticks.push(tick as u64);
                }
                "/log" => logs.push(payload.clone()),
                "/summary" => summary = Some(payload.clone()),
                t => panic!("not subscribed to {t}"),
            },
            Frame::Json(v) => panic!("unexpected op {v}"),
        }
    }
    // Subscribed before the first tick: every 10th tick, in order, to the
    // last one logged.
    let last = *sp_log.keys().last().unwrap() / 1_000_000;
    let want: Vec<u64> = (0..=last).step_by(10).collect();
    for (name, got) in [("set-point", &sp_ticks), ("/tf", &tf_ticks)] {
        assert!(
            got[..] == want[..],
            "streamed {name} ticks: {} of {}, not every 10th tick from 0 to {last}",
            got.len(),
            want.len()
        );
    }
    // Every streamed tick's time, and no other.
    let times: Vec<u64> = frames
        .iter()
        .filter_map(|f| match f {
            Frame::Time(t) => Some(*t / 1_000_000),
            _ => None,
        })
        .collect();
    assert_eq!(times, want, "time messages");
    // Events are never thinned: the whole /log channel, in order, and the
    // summary.
    let log_lines: Vec<Vec<u8>> = read_raw(&live, "/log")
        .unwrap()
        .into_iter()
        .map(|m| m.1)
        .collect();
    assert!(
        logs == log_lines,
        "/log: {} streamed vs {} logged",
        logs.len(),
        log_lines.len()
    );
    assert!(
        summary == Some(read_raw(&live, "/summary").unwrap()[0].1.clone()),
        "the summary"
    );

    logs_equal_but_the_clock(&plain, &live);
}

/// A real-time run with a client that subscribes to everything at the full
/// 1 kHz and never reads, and another that connects, reads a little and
/// leaves, three times over: the run ends on time, the stalled client's
/// messages are dropped and counted, and every result channel equals a
/// `--fast` run without `--live`, bit for bit. (The deadline misses with
/// and without such a client are measured by `bench-rt --live`, not
/// asserted: they depend on the load of this shared machine.)
#[test]
fn a_stalled_and_a_reconnecting_client_change_nothing_in_the_run() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let (fast, rt) = (dir.path().join("fast.mcap"), dir.path().join("rt.mcap"));
    let cfg = paper_config();
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--log",
        s(&fast),
        "--duration-s",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(1), "{:?}", texts(&o)); // 3 s is too short for the goal

    let mut child = spawn(&[
        "run",
        "--config",
        s(&cfg),
        "--quiet",
        "--log",
        s(&rt),
        "--duration-s",
        "3",
        "--live",
        "127.0.0.1:0",
        "--live-rate-hz",
        "1000",
        "--live-queue",
        "64",
        "--live-wait-s",
        "60",
    ]);
    let (addr, stderr) = live_addr(child.stderr.take().unwrap());
    // A 4 KiB receive buffer: with the server's 256 KiB send buffer the
    // stalled client's connection is full within a fraction of a second.
    let mut stalled = LiveClient::connect(addr, Some(4096));
    stalled.subscribe_all();
    let t0 = Instant::now();
    let hopper = std::thread::spawn(move || {
        let mut got = 0;
        for _ in 0..3 {
            let mut c = LiveClient::connect(addr, None);
            let ids = c.subscribe(&["/plate/setpoint"]);
            let mut n = 0;
            while n < 20 {
                match c.next() {
                    Some(Frame::Data { .. }) => n += 1,
                    Some(_) => {}
                    None => break,
                }
            }
            got += n;
            c.unsubscribe(&ids);
            c.close();
            std::thread::sleep(Duration::from_millis(300));
        }
        got
    });
    // 3 s of run + 2 s of drain at the end; the rest is margin for this shared VM.
    let (code, stdout) = wait(child, Duration::from_secs(30));
    let wall = t0.elapsed();
    let got = hopper.join().unwrap();
    let stderr = stderr.join().unwrap();
    drop(stalled);
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    assert_eq!(
        got, 60,
        "the reconnecting client read 20 set-points each time"
    );
    eprintln!("real-time run with a stalled client: {wall:?} wall\n{stdout}");

    let clients = client_lines(&stdout);
    assert_eq!(clients.len(), 4, "{stdout}");
    // The stalled client connected first; it cannot have taken 3 s of the
    // full stream (~25 000 messages) through 260 KiB of buffers.
    let (_, sent, dropped) = clients[0].clone();
    assert!(
        dropped > 1000,
        "stalled client: {sent} sent, {dropped} dropped"
    );

    let (a, b) = (read_log(&fast).unwrap(), read_log(&rt).unwrap());
    assert!(b.complete, "{:?}", b.stopped_early);
    for topic in [
        "/plate/setpoint",
        "/plate/measured",
        "/object/observation",
        "/object/true",
        "/controller/status",
        "/tf",
        "/scene",
    ] {
        let (x, y) = (
            read_raw(&fast, topic).unwrap(),
            read_raw(&rt, topic).unwrap(),
        );
        assert_eq!(x.len(), y.len(), "{topic}: message counts");
        assert!(
            x == y,
            "{topic}: the real-time run with clients differs from --fast"
        );
    }
    assert_eq!(a.channel("/plate/setpoint").unwrap().len(), 3000);
}

/// A `--live` value that is not HOST:PORT, or an address that cannot be
/// listened on, is a usage error (exit 2) that says what is wrong and what
/// would be right, before any log file is created.
#[test]
fn bad_live_addresses_exit_2_with_a_clear_message() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("never.mcap");
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let taken = taken.local_addr().unwrap().to_string();
    let cfg = paper_config();
    for (args, why) in [
        (vec!["--live", "nonsense"], "no port"),
        (
            vec!["--live", "127.0.0.1:99999"],
            "not a number in 0..=65535",
        ),
        (vec!["--live", ":8765"], "no host"),
        // not an address of this machine: the bind fails, nothing is sent
        (
            vec!["--live", "192.0.2.1:8765"],
            "Cannot assign requested address",
        ),
        (vec!["--live", &taken], "in use"),
        (
            vec!["--live", "127.0.0.1:0", "--live-rate-hz", "0"],
            "--live-rate-hz 0",
        ),
        (
            vec!["--live", "127.0.0.1:0", "--live-queue", "1"],
            "--live-queue 1",
        ),
        (
            vec!["--live", "127.0.0.1:0", "--live-wait-s", "-1"],
            "--live-wait-s -1",
        ),
    ] {
        let mut a = vec![
            "run",
            "--config",
            s(&cfg),
            "--fast",
            "--quiet",
            "--log",
            s(&log),
        ];
        a.extend(&args);
        let o = run(&a);
        let (stdout, stderr) = texts(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stdout}\n{stderr}");
        assert!(stderr.contains(why), "{args:?}: {stderr}");
        assert!(
            stderr.contains("allowed") || stderr.contains("HOST:PORT"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!log.exists(), "{args:?}: a log file was left behind");
    }
}

/// `--live` without `--log`: only the stream runs. A client subscribed to
/// the status and the summary gets the status at 100 Hz for the whole 1 s
/// run (ticks 0, 10, ..., 990) and the summary, and no file is written.
#[test]
fn live_without_log_streams_only() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let cfg = paper_config();
    let mut child = piped(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--duration-s",
        "1",
        "--live",
        "127.0.0.1:0",
        "--live-wait-s",
        "60",
    ])
    .current_dir(dir.path())
    .spawn()
    .unwrap();
    let (addr, stderr) = live_addr(child.stderr.take().unwrap());
    let mut c = LiveClient::connect(addr, None);
    c.subscribe(&["/controller/status", "/summary"]);
    let (mut ticks, mut summaries) = (Vec::new(), Vec::new());
    while let Some(f) = c.next() {
        if let Frame::Data { topic, payload, .. } = f {
            let v: serde_json::Value = serde_json::from_slice(&payload).unwrap();
            match topic.as_str() {
                "/controller/status" => {
                    // the goal of configs/paper.toml, (70, 20) mm
                    assert_eq!(v["goal_x_m"], 0.070);
                    assert_eq!(v["goal_y_m"], 0.020);
                    ticks.push(v["tick"].as_u64().unwrap());
                }
                _ => summaries.push(v),
            }
        }
    }
    let (code, stdout) = wait(child, Duration::from_secs(60));
    let stderr = stderr.join().unwrap();
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    assert!(stdout.contains("log: none"), "{stdout}");
    assert_eq!(ticks, (0..1000).step_by(10).collect::<Vec<u64>>());
    assert_eq!(summaries.len(), 1);
    assert_eq!(summaries[0]["tick"], 999);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "a file was written"
    );
}
