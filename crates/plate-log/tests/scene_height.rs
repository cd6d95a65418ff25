//! `/scene` draws an object with thickness: a prism of height 2h for a
//! centre of mass h above the plate (the uniform prism with that centre of
//! mass), decoded back from a written log; a thin object stays a flat
//! outline; a bad height is refused.
//!
//! `cargo test --release -p plate-log --test scene_height`

use std::collections::BTreeMap;
use std::path::Path;

use foxglove::Decode;
use foxglove::messages::SceneUpdate;
use plate_log::*;

/// A 40 × 20 mm rectangle drawn `height` high.
fn spec(height: f64) -> SceneSpec {
    SceneSpec {
        plate: [0.0, 0.1, -0.05, 0.05],
        outline: vec![[0.02, 0.01], [-0.02, 0.01], [-0.02, -0.01], [0.02, -0.01]],
        goal: ObjectPose {
            x: 0.07,
            y: 0.0,
            theta: 0.0,
        },
        height,
    }
}

/// The first `/scene` message of a log drawn with `s`.
fn first_scene(path: &Path, s: SceneSpec) -> SceneUpdate {
    let mut w = LogWriter::create(path, WriterOptions::default(), s, &BTreeMap::new()).unwrap();
    w.write_scene(0).unwrap();
    w.finish().unwrap();
    let raw = read_raw(path, "/scene").unwrap();
    SceneUpdate::decode(&raw[0].1[..]).unwrap()
}

#[test]
fn an_object_with_thickness_is_a_prism_of_twice_its_com_height() {
    let dir = tempfile::tempdir().unwrap();
    let com_height = 0.005;
    let h = SceneSpec::height_for_com(com_height);
    assert_eq!(h, 0.01);
    let scene = first_scene(&dir.path().join("thick.mcap"), spec(h));
    let object = scene.entities.iter().find(|e| e.id == "object").unwrap();
    let tri = &object.triangles[0].points;
    // per edge: a top-face fan triangle and two side-wall triangles (4 edges)
    assert_eq!(tri.len(), 4 * 9);
    // every vertex on the plate (z = 0) or on the top face (z = 2h), exactly
    assert!(tri.iter().all(|p| p.z == 0.0 || p.z == h), "{tri:?}");
    let top = tri.iter().filter(|p| p.z == h).count();
    let bottom = tri.iter().filter(|p| p.z == 0.0).count();
    assert_eq!((top, bottom), (4 * 3 + 4 * 3, 4 * 3));
    // the side walls stand on the outline: every corner is drawn at both heights
    for c in &spec(h).outline {
        for z in [0.0, h] {
            assert!(
                tri.iter().any(|p| p.x == c[0] && p.y == c[1] && p.z == z),
                "corner {c:?} at z = {z}"
            );
        }
    }
    // outlines at both faces (just above them) and the heading line on top
    let zs: Vec<f64> = object.lines.iter().map(|l| l.points[0].z).collect();
    assert_eq!(zs.len(), 3);
    assert!((zs[0] - (h + 0.0005)).abs() < 1e-15 && (zs[1] - 0.0005).abs() < 1e-15);
    assert!(zs[2] > h, "heading line at {}", zs[2]);
}

#[test]
fn a_thin_object_stays_a_flat_outline_and_bad_heights_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = first_scene(&dir.path().join("thin.mcap"), spec(0.0));
    let object = scene.entities.iter().find(|e| e.id == "object").unwrap();
    let tri = &object.triangles[0].points;
    assert_eq!(tri.len(), 4 * 3);
    // all on the one face just above the plate (0.5 mm, as before thickness)
    assert!(tri.iter().all(|p| p.z == 0.0005));
    assert_eq!(object.lines.len(), 2);
    for bad in [-0.001, f64::NAN, 11.0] {
        let Err(e) = LogWriter::create(
            &dir.path().join("bad.mcap"),
            WriterOptions::default(),
            spec(bad),
            &BTreeMap::new(),
        ) else {
            panic!("height {bad} was accepted");
        };
        assert!(e.to_string().contains("height"), "{e}");
    }
}
