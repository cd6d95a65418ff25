//! Protocol version 2 on the plant link: a pre-shared key from the file
//! named by `link.key_file`, an HMAC-SHA256 tag on every datagram, fresh
//! sequence numbers. plate-ctl in real time drives the built-in model
//! served over UDP behind plate-wire's `Gate` (tests/common/model_plant.rs).
//!
//! - a session completes while a second socket sends replayed, forged,
//!   wrong-key and version 1 datagrams, and a second keyed controller tries
//!   to take over: each is rejected and counted;
//! - bit flips on the wire (fault proxy) are all rejected and counted, and
//!   none is used;
//! - a wrong key, and a version mismatch either way, are clear errors;
//! - the key appears nowhere: not in the log, not on stdout or stderr.
//!
//! `cargo test --release -p plate-ctl --test link_auth`

mod common;
use common::chaos::{ChaosProxy, DirFaults, Faults};
use common::model_plant::{ModelPlant, PlantStats};
use common::*;

use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::time::Duration;

use plate_log::{SummaryMsg, read_log, read_messages};
use plate_wire::{Command, Gate, Key, Link, PlateSample};

const KEY_HEX: &str = "3f9a0c5be1d24786a9f0c3e5b7d1e2f40a1b2c3d4e5f60718293a4b5c6d7e8f9";
const OTHER_HEX: &str = "00000000000000000000000000000000ffffffffffffffffffffffffffffffff";

fn key(hex: &str) -> Key {
    Key::from_hex(hex).unwrap()
}

/// The paper config with the longest reply wait and, if given, a
/// `[link]` section naming a key file (written next to it) holding `hex`.
fn keyed_config(dir: &Path, hex: Option<&str>) -> PathBuf {
    // The paper's scheme, as in the chaos tests: these are link tests, and its
    // lighter ticks leave the 2-core machine's other core to the plant.
    let mut text = as_paper_scheme(&paper_text()).replacen(
        "reply_wait_us = 600.0",
        "reply_wait_us = 900.0",
        1,
    );
    if let Some(h) = hex {
        std::fs::write(dir.join("plant.key"), format!("{h}\n")).unwrap();
        text.push_str("\n[link]\nkey_file = \"plant.key\"\n");
    }
    let p = dir.join("keyed.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn keyed_plant(hex: Option<&str>) -> ModelPlant {
    let link = match hex {
        Some(h) => Link::Keyed(key(h)),
        None => Link::Plain,
    };
    ModelPlant::start_with(
        Duration::from_secs(90),
        Gate::new(link).with_limits(paper_limits()),
    )
}

fn run_plate_ctl(cfg: &Path, log: &Path, port: u16) -> std::process::Child {
    spawn(&[
        "run",
        "--config",
        s(cfg),
        "--log",
        s(log),
        "--quiet",
        "--plant",
        &format!("udp://127.0.0.1:{port}"),
    ])
}

/// The key, in hex or raw, is nowhere in these bytes.
fn assert_no_key(what: &str, bytes: &[u8]) {
    let hex = KEY_HEX.as_bytes();
    assert!(
        !bytes
            .windows(hex.len())
            .any(|w| w.eq_ignore_ascii_case(hex)),
        "the key (hex) is in {what}"
    );
    let mut raw = [0u8; 32];
    for (i, b) in raw.iter_mut().enumerate() {
        *b = u8::from_str_radix(&KEY_HEX[2 * i..2 * i + 2], 16).unwrap();
    }
    assert!(
        !bytes.windows(32).any(|w| w == raw),
        "the key (raw) is in {what}"
    );
}

#[test]
fn a_keyed_session_completes_under_attack_and_every_attack_is_counted() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let cfg = keyed_config(dir.path(), Some(KEY_HEX));
    let plant = keyed_plant(Some(KEY_HEX));
    let link = Link::Keyed(key(KEY_HEX));
    let proxy = ChaosProxy::start(
        plant.port,
        Faults::default(),
        paper_limits(),
        Box::new(move |b| link.decode_command(b).ok()),
    );
    let log = dir.path().join("keyed.mcap");
    let child = run_plate_ctl(&cfg, &log, proxy.port);

    // The attacker: a second socket aimed straight at the plant.
    let evil = UdpSocket::bind("127.0.0.1:0").unwrap();
    evil.connect(("127.0.0.1", plant.port)).unwrap();
    let t0 = std::time::Instant::now();
    while proxy.captured().len() < 200 {
        assert!(t0.elapsed() < Duration::from_secs(20), "no traffic");
        std::thread::sleep(Duration::from_millis(10));
    }
    let captured = proxy.captured();
    let (mut replays, mut forged, mut wrong, mut v1) = (0u64, 0u64, 0u64, 0u64);
    for (i, d) in captured.iter().enumerate().take(100) {
        // 1. A replay of a datagram the plant has accepted.
        evil.send(d).unwrap();
        replays += 1;
        // 2. A forgery: the same datagram with a fresh seq, old tag.
        let mut f = d.clone();
        f[8..16].copy_from_slice(&(u64::MAX - i as u64).to_le_bytes());
        evil.send(&f).unwrap();
        forged += 1;
        // 3. A fresh command under the wrong key.
        let sp = Command::SetPoint {
            seq: u64::MAX - 1000 - i as u64,
            tick: 0,
            plate: PlateSample::default(),
        };
        let w = Link::Keyed(key(OTHER_HEX)).encode_command(&sp).unwrap();
        evil.send(w.as_bytes()).unwrap();
        wrong += 1;
        // 4. Version 1, no tag.
        evil.send(&sp.encode().unwrap()).unwrap();
        v1 += 1;
        std::thread::sleep(Duration::from_millis(2));
    }
    // 5. A second controller with the right key, while the first one owns
    // the plant: refused.
    let rival = UdpSocket::bind("127.0.0.1:0").unwrap();
    rival.connect(("127.0.0.1", plant.port)).unwrap();
    let ping = Link::Keyed(key(KEY_HEX))
        .encode_command(&Command::Ping { seq: u64::MAX })
        .unwrap();
    rival.send(ping.as_bytes()).unwrap();

    let out = child.wait_with_output().unwrap();
    proxy.finish();
    let st: PlantStats = plant.finish();
    let (stdout, stderr) = texts(&out);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{stderr}\n{st:?}");
    assert!(stdout.contains("goal REACHED"), "{stdout}");
    assert!(stderr.contains("plate-wire v2"), "{stderr}");
    let g = st.gate;
    assert_eq!(g.replayed, replays, "{g:?}");
    assert_eq!(g.auth_failed, forged + wrong, "{g:?}");
    assert_eq!(g.version_mismatch, v1, "{g:?}");
    assert_eq!(g.foreign, 1, "{g:?}");
    assert_eq!(g.malformed + g.beyond_limits, 0, "{g:?}");
    // Nothing the attacker sent moved the model: one step per set-point
    // the controller sent, and every reply the controller used fits.
    let l = read_log(&log).unwrap();
    assert!(l.complete);
    let sum: SummaryMsg = read_messages(&log).unwrap().remove(0);
    assert_eq!(sum.end_reason, "goal_reached");
    assert_eq!(
        st.stepped,
        l.channel("/plate/setpoint").unwrap().len() as u64
    );
    // The key is in no output and not in the log (only its path is).
    assert_no_key("stdout", &out.stdout);
    assert_no_key("stderr", &out.stderr);
    assert_no_key("the log", &std::fs::read(&log).unwrap());
    assert!(l.metadata["hyperplate.run"]["config_toml"].contains("key_file = \"plant.key\""));
}

#[test]
fn bit_flips_are_all_rejected_and_counted_and_none_is_used() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let cfg = keyed_config(dir.path(), Some(KEY_HEX));
    let plant = keyed_plant(Some(KEY_HEX));
    let link = Link::Keyed(key(KEY_HEX));
    let flips = DirFaults {
        bit_flip: 0.02,
        ..Default::default()
    };
    let proxy = ChaosProxy::start(
        plant.port,
        Faults {
            up: flips,
            down: flips,
            seed: 11,
            ..Default::default()
        },
        paper_limits(),
        Box::new(move |b| link.decode_command(b).ok()),
    );
    let log = dir.path().join("flips.mcap");
    let out = run_plate_ctl(&cfg, &log, proxy.port)
        .wait_with_output()
        .unwrap();
    let c = proxy.finish();
    let st = plant.finish();
    let (stdout, stderr) = texts(&out);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}\n{stderr}\n{c:?}\n{st:?}"
    );
    assert!(c.up.corrupted > 50 && c.down.corrupted > 50, "{c:?}");
    // Up: every corrupted command was turned away by the plant's gate.
    assert_eq!(st.gate.rejected(), c.up.corrupted, "{:?} vs {c:?}", st.gate);
    assert_eq!(c.wire.undecodable + c.wire.beyond_limits, 0, "{c:?}");
    // Down: every corrupted reply was rejected by the controller, and no
    // reply it used was anything but the answer to the tick's command.
    let l = read_log(&log).unwrap();
    assert!(l.complete);
    let t = l.channel("/timing").unwrap();
    let rejected = *t.u64("plant_rejected_total").unwrap().last().unwrap();
    assert!(rejected >= c.down.corrupted, "{rejected} < {c:?}");
    let sp = l.channel("/plate/setpoint").unwrap();
    let m = l.channel("/plate/measured").unwrap();
    let stale = m.u64("stale").unwrap();
    for f in ["x_m", "x_ddot_m_s2", "theta_rad", "theta_ddot_rad_s2"] {
        let (a, b) = (sp.f64(f).unwrap(), m.f64(f).unwrap());
        for k in 1..b.len() {
            if stale[k] == 0 {
                assert_eq!(b[k].to_bits(), a[k - 1].to_bits(), "tick {k} {f}");
            }
        }
    }
}

#[test]
fn a_wrong_key_is_a_clear_error() {
    let _serial = serial();
    let dir = tempfile::tempdir().unwrap();
    let cfg = keyed_config(dir.path(), Some(OTHER_HEX));
    let plant = keyed_plant(Some(KEY_HEX));
    let out = run_plate_ctl(&cfg, &dir.path().join("w.mcap"), plant.port)
        .wait_with_output()
        .unwrap();
    let st = plant.finish();
    let (_, err) = texts(&out);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("did not answer Reset") && err.contains("same key file"),
        "{err}"
    );
    // every Reset the loop sent (2.5 s of them, 100 ms apart) was refused
    assert_eq!(st.gate.auth_failed, 25, "{st:?}");
    assert_eq!(st.gate.admitted, 0);
}

#[test]
fn a_version_mismatch_is_named_on_both_ends() {
    let _serial = serial();
    for (ctl, plant_key) in [(None, Some(KEY_HEX)), (Some(KEY_HEX), None)] {
        let dir = tempfile::tempdir().unwrap();
        let cfg = keyed_config(dir.path(), ctl);
        let plant = keyed_plant(plant_key);
        let out = run_plate_ctl(&cfg, &dir.path().join("v.mcap"), plant.port)
            .wait_with_output()
            .unwrap();
        let st = plant.finish();
        let (_, err) = texts(&out);
        assert_eq!(out.status.code(), Some(3), "{err}");
        assert!(
            err.contains("protocol version mismatch") && err.contains("key file"),
            "{err}"
        );
        // The plant counted it and told the controller, once.
        assert!(st.gate.version_mismatch >= 1 && st.notices >= 1, "{st:?}");
        assert_eq!(st.gate.admitted, 0);
    }
}

#[test]
fn a_bad_key_file_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = keyed_config(dir.path(), Some("not hex at all"));
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--plant",
        "udp://127.0.0.1:9",
    ]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("link.key_file") && err.contains("hex"),
        "{err}"
    );
    std::fs::remove_file(dir.path().join("plant.key")).unwrap();
    let o = run(&[
        "run",
        "--config",
        s(&cfg),
        "--fast",
        "--quiet",
        "--plant",
        "udp://127.0.0.1:9",
    ]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot read key file"), "{err}");
    // A plant off loopback needs a key (refused before anything is sent).
    let plain = keyed_config(dir.path(), None);
    let o = run(&[
        "run",
        "--config",
        s(&plain),
        "--fast",
        "--quiet",
        "--plant",
        "udp://192.0.2.1:9",
    ]);
    let (_, err) = texts(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("not on loopback") && err.contains("link.key_file"),
        "{err}"
    );
}
