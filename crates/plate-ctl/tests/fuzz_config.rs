//! Fuzz campaigns (proptest) for the TOML config loader (`Config::parse`
//! then `Config::to_run`, what `plate-ctl run` does): arbitrary text, and
//! the shipped paper config with one value replaced by a random token, a
//! line dropped or duplicated, or random bytes spliced in. Properties: no
//! panic; an error names the file or a key; whatever loads is in range
//! (finite SI values).
//!
//! Short campaign (every `cargo test`, 256 cases per property):
//! `cargo test --release -p plate-ctl --test fuzz_config`
//!
//! Long campaign (documented, not in CI; 10⁶ cases per property):
//! `PROPTEST_CASES=1000000 cargo test --release -p plate-ctl --test fuzz_config`

mod common;
use common::paper_text;

use plate_ctl::config::{Config, ConfigError};
use proptest::prelude::*;

fn load(text: &str) -> Result<(), TestCaseError> {
    match Config::parse(text, "fuzz.toml").and_then(|c| c.to_run()) {
        Ok(r) => {
            let (x, t) = (r.limits.x, r.limits.theta);
            let limits = [x.stroke, x.speed, x.accel, t.stroke, t.speed, t.accel];
            for v in limits.iter().chain(&r.start).chain(&r.goal) {
                prop_assert!(v.is_finite());
            }
            prop_assert!(r.reply_wait > 0.0 && r.reply_wait < 1e-3);
            prop_assert!(r.plant_timeout > 0.0 && r.duration > 0.0);
        }
        Err(ConfigError::Parse { path, message }) => {
            prop_assert_eq!(path, "fuzz.toml");
            prop_assert!(!message.is_empty());
        }
        Err(ConfigError::Value { key, allowed, .. }) => {
            prop_assert!(!key.is_empty() && !allowed.is_empty());
        }
        Err(ConfigError::Read { .. }) => prop_assert!(false, "parse never reads"),
    }
    Ok(())
}

/// Tokens that a mistyped config might hold.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e400".to_string()),
        Just("\"disk\"".to_string()),
        Just("\"\"".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("[[1.0, 2.0], [3.0]]".to_string()),
        Just("{ a = 1 }".to_string()),
        "[ -~]{0,12}",
    ]
}

#[derive(Debug, Clone)]
enum Edit {
    Value(usize, String),
    Drop(usize),
    Dup(usize),
    Splice(usize, Vec<u8>),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    proptest::collection::vec(
        prop_oneof![
            4 => (any::<usize>(), token()).prop_map(|(i, t)| Edit::Value(i, t)),
            1 => any::<usize>().prop_map(Edit::Drop),
            1 => any::<usize>().prop_map(Edit::Dup),
            1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..6))
                .prop_map(|(i, b)| Edit::Splice(i, b)),
        ],
        1..4,
    )
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for e in edits {
        let n = lines.len().max(1);
        match e {
            Edit::Value(i, t) => {
                let l = &mut lines[i % n];
                if let Some(eq) = l.find('=') {
                    *l = format!("{} = {t}", &l[..eq].trim_end());
                }
            }
            Edit::Drop(i) => {
                lines.remove(i % n);
            }
            Edit::Dup(i) => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Edit::Splice(i, b) => {
                let l = &mut lines[i % n];
                let at = (i / n) % (l.len() + 1);
                let at = (0..=at).rev().find(|&k| l.is_char_boundary(k)).unwrap_or(0);
                l.insert_str(at, &String::from_utf8_lossy(b));
            }
        }
    }
    lines.join("\n")
}

proptest! {
    #[test]
    fn arbitrary_text(text in "\\PC{0,300}") {
        load(&text)?;
    }

    #[test]
    fn mutated_paper_config(e in edits()) {
        load(&apply(&paper_text(), &e))?;
    }
}

#[test]
fn the_paper_config_loads() {
    Config::parse(&paper_text(), "paper.toml")
        .unwrap()
        .to_run()
        .unwrap();
}
