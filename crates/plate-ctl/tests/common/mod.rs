//! Helpers shared by the end-to-end tests: the binary, the paper config, temp dirs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Mutex, MutexGuard};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_plate-ctl");

/// The shipped paper config.
pub fn paper_config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper.toml")
}

/// The paper config's text.
pub fn paper_text() -> String {
    std::fs::read_to_string(paper_config()).unwrap()
}

/// A config text switched to the paper's scheme: `kind = "paper"`, and the
/// predictive controller's planning budget (which the scheme refuses) dropped.
pub fn as_paper_scheme(text: &str) -> String {
    assert!(
        text.contains("kind = \"predictive\""),
        "no predictive kind to switch"
    );
    text.lines()
        .filter(|l| !l.starts_with("steps_per_tick"))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .replacen("kind = \"predictive\"", "kind = \"paper\"", 1)
}

/// Writes a config (the paper's with `from` replaced by `to`) into `dir`.
pub fn config_with(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = paper_text();
    assert!(text.contains(from), "paper.toml has no `{from}`");
    let p = dir.join(name);
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    p
}

/// Runs the binary with `args` and waits.
pub fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// The binary with `args`, stdout and stderr piped, ready to spawn.
pub fn piped(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    c
}

/// Starts the binary with `args`, stdout and stderr piped.
pub fn spawn(args: &[&str]) -> Child {
    piped(args).spawn().unwrap()
}

/// Holds the test binary's one lock: the tests that take it run one at a
/// time (each test file says why it needs to).
pub fn serial() -> MutexGuard<'static, ()> {
    static SERIAL: Mutex<()> = Mutex::new(());
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// stdout and stderr as text.
pub fn texts(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A path as &str.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

pub mod chaos;
pub mod live_client;
pub mod model_plant;
pub mod rapier_plant;

/// The paper config's actuator limits: X stroke, speed, accel, Θ stroke,
/// speed, accel (SI).
pub fn paper_limits() -> [f64; 6] {
    let r = plate_ctl::config::Config::parse(&paper_text(), "paper.toml")
        .unwrap()
        .to_run()
        .unwrap();
    let (x, t) = (r.limits.x, r.limits.theta);
    [x.stroke, x.speed, x.accel, t.stroke, t.speed, t.accel]
}
