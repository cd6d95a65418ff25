//! The `plant` binary's security options: a non-loopback bind without a
//! key is refused unless `--insecure` (which warns), a bad key file is a
//! clear error, and a keyed plant says which protocol it speaks. No
//! datagram leaves loopback: the non-loopback cases end before or at bind.
//!
//! `cargo test --release -p plate-sim --test plant_cli`

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_plant");

fn run(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_remote_bind_needs_a_key_or_insecure() {
    // 192.0.2.1 is TEST-NET-1: never bound here, so nothing is served.
    let (code, err) = run(&["--bind", "192.0.2.1", "--port", "0"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("not a loopback address") && err.contains("--key-file"),
        "{err}"
    );
    let (code, err) = run(&["--bind", "192.0.2.1", "--port", "0", "--insecure"]);
    assert!(err.contains("WARNING: --insecure"), "{err}");
    assert_eq!(code, Some(2), "the bind itself fails here: {err}");
}

#[test]
fn key_files_are_checked_and_never_printed() {
    let dir = std::env::temp_dir().join(format!("plant-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.key");
    std::fs::write(&bad, "secret-but-not-hex\n").unwrap();
    let (code, err) = run(&["--key-file", bad.to_str().unwrap(), "--port", "0"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("hex") && !err.contains("secret-but"), "{err}");
    let (code, err) = run(&["--key-file", dir.join("missing.key").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("missing.key"), "{err}");
    // A good key: the plant starts (v2), and exits on --idle-exit-s.
    let good = dir.join("good.key");
    let hex = "5a".repeat(32);
    std::fs::write(&good, &hex).unwrap();
    let (code, err) = run(&[
        "--key-file",
        good.to_str().unwrap(),
        "--port",
        "0",
        "--balls",
        "20",
        "--idle-exit-s",
        "0.3",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("plate-wire v2") && !err.contains(&hex),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_limits_and_watchdog_are_refused() {
    for args in [
        ["--watchdog-ms", "0"],
        ["--x-stroke-mm", "-1"],
        ["--theta-stroke-deg", "95"],
    ] {
        let (code, err) = run(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(args[0]), "{err}");
    }
}
