//! The shipped Foxglove layout (`configs/foxglove-layout.json`) names only
//! topics, fields and frames that the channels have, and it has the panels
//! the README promises: the 3D view of `/tf` and `/scene`, plots of X, Θ and
//! the object's x, y, θ against the goal, the controller mode and the log.
//!
//! `cargo test --release -p plate-log --test layout`

use plate_log::channels::channel;
use plate_log::scene::{FRAME_OBJECT, FRAME_OBJECT_OBSERVED, FRAME_PLATE, FRAME_WORLD};
use plate_log::{CHANNELS, Encoding};
use serde_json::Value;

fn layout() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../configs/foxglove-layout.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every message path (`/topic.field`) of a Plot or State Transitions panel.
fn message_paths(panel: &Value) -> Vec<String> {
    panel["paths"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|p| p["value"].as_str().unwrap().to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// Splits `/topic.field` at the first `.` after the topic.
fn split(path: &str) -> (&str, &str) {
    path.split_once('.')
        .unwrap_or_else(|| panic!("{path}: not /topic.field"))
}

fn check_path(path: &str) {
    let (topic, field) = split(path);
    let ch = channel(topic).unwrap_or_else(|| panic!("{path}: no channel {topic}"));
    assert_eq!(ch.encoding, Encoding::Json, "{path}: not a JSON channel");
    assert!(
        ch.fields.iter().any(|f| f.name == field),
        "{path}: {topic} has no field {field}; it has {:?}",
        ch.fields.iter().map(|f| f.name).collect::<Vec<_>>()
    );
}

/// Exact names: a path that is one letter off shows an empty plot in
/// Foxglove without any error, so every one is checked against the tables.
#[test]
fn every_topic_field_and_frame_exists() {
    let l = layout();
    let panels = l["configById"].as_object().unwrap();
    let frames = [
        FRAME_WORLD,
        FRAME_PLATE,
        FRAME_OBJECT,
        FRAME_OBJECT_OBSERVED,
    ];
    let mut checked = 0;
    for (id, panel) in panels {
        for p in message_paths(panel) {
            check_path(&p);
            checked += 1;
        }
        if let Some(t) = panel.get("topicToRender").and_then(Value::as_str) {
            let ch = channel(t).unwrap_or_else(|| panic!("{id}: no channel {t}"));
            assert_eq!(ch.schema_name, "foxglove.Log", "{id}: {t}");
            checked += 1;
        }
        if let Some(topics) = panel.get("topics").and_then(Value::as_object) {
            for t in topics.keys() {
                let ch = channel(t).unwrap_or_else(|| panic!("{id}: no channel {t}"));
                assert_eq!(ch.encoding, Encoding::FoxgloveProtobuf, "{id}: {t}");
                checked += 1;
            }
        }
        if let Some(f) = panel.get("followTf").and_then(Value::as_str) {
            assert!(frames.contains(&f), "{id}: no frame {f}");
        }
        if let Some(tf) = panel.get("transforms").and_then(Value::as_object) {
            for k in tf.keys() {
                let f = k.strip_prefix("frame:").unwrap();
                assert!(frames.contains(&f), "{id}: no frame {f}");
            }
        }
    }
    // 15 message paths, the log topic and the two 3D topics: a path the
    // walk above misses would go unchecked, so the count is pinned.
    assert_eq!(checked, 18, "the layout changed: update this count");
    // every panel in the tree has a config and vice versa
    fn leaves(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::String(s) => out.push(s.clone()),
            Value::Object(m) => {
                leaves(&m["first"], out);
                leaves(&m["second"], out);
            }
            _ => panic!("bad layout node {v}"),
        }
    }
    let mut ids = Vec::new();
    leaves(&l["layout"], &mut ids);
    ids.sort();
    let mut configured: Vec<String> = panels.keys().cloned().collect();
    configured.sort();
    assert_eq!(ids, configured);
}

#[test]
fn has_the_promised_panels() {
    let l = layout();
    let panels = l["configById"].as_object().unwrap();
    let of_kind = |kind: &str| -> Vec<&Value> {
        panels
            .iter()
            .filter(|(id, _)| id.split('!').next() == Some(kind))
            .map(|(_, v)| v)
            .collect()
    };
    let three_d = of_kind("3D");
    assert_eq!(three_d.len(), 1);
    let topics = three_d[0]["topics"].as_object().unwrap();
    assert!(topics.contains_key("/scene") && topics.contains_key("/tf"));
    let plotted: Vec<String> = of_kind("Plot")
        .into_iter()
        .flat_map(message_paths)
        .collect();
    for want in [
        "/plate/measured.x_m",
        "/plate/measured.theta_rad",
        "/object/true.x_m",
        "/object/true.y_m",
        "/object/true.theta_rad",
        "/controller/status.goal_x_m",
        "/controller/status.goal_y_m",
        "/controller/status.goal_theta_rad",
    ] {
        assert!(plotted.iter().any(|p| p == want), "no plot of {want}");
    }
    let modes: Vec<String> = of_kind("StateTransitions")
        .into_iter()
        .flat_map(message_paths)
        .collect();
    assert!(modes.iter().any(|p| p == "/controller/status.mode_name"));
    let logs = of_kind("RosOut");
    assert_eq!(logs.len(), 1);
    assert_eq!(logs[0]["topicToRender"], "/log");
    // the channels the layout relies on are all declared
    assert!(CHANNELS.iter().any(|c| c.topic == "/log"));
}
