//! The rapier scene's contract: bit-identical reruns, input validation with
//! typed errors, an unwrapped heading, fall detection.
//!
//! `cargo test --workspace --release --test scene_basics`

use plate_core::{ModelParams, PlateState, PlateTrajectory};
use plate_sim::validation::{Case, Representation, paper_rotation, scene_params};
use plate_sim::{Scene, SimError};

fn params() -> plate_sim::SceneParams {
    scene_params(
        &ModelParams::paper_disk().object,
        &Representation::default(),
    )
    .unwrap()
}

#[test]
fn reruns_are_bit_identical() {
    // Determinism is a contract (STYLE/DESIGN): rapier runs single-threaded
    // here, so the same inputs give the same bits.
    let run = || {
        let traj = paper_rotation();
        let mut s = Case::paper_disk([0.05, 0.0, 0.0])
            .scene(&Representation::default(), traj.state_at(0.0))
            .unwrap();
        let mut out = Vec::new();
        for k in 0..60 {
            let m = s.step_exact(&traj, k as f64 * 1e-3, 1e-3).unwrap();
            out.extend([m.x, m.y, m.theta, m.vx, m.vy, m.omega].map(f64::to_bits));
        }
        out
    };
    assert_eq!(run(), run());
}

#[test]
fn a_run_after_a_reset_is_the_same_bits_as_on_a_new_scene() {
    // The UDP plant serves run after run on one scene: what a run did must
    // not leak into the next (contacts, warm starts), or reruns of the
    // same task differ.
    let traj = paper_rotation();
    let start = [0.05, 0.0, 0.0];
    let run = |s: &mut Scene| {
        let mut out = Vec::new();
        for k in 0..60 {
            let m = s.step_exact(&traj, k as f64 * 1e-3, 1e-3).unwrap();
            out.extend([m.x, m.y, m.theta, m.vx, m.vy, m.omega].map(f64::to_bits));
        }
        out
    };
    let new_scene = || {
        Case::paper_disk(start)
            .scene(&Representation::default(), traj.state_at(0.0))
            .unwrap()
    };
    let mut used = new_scene();
    for k in 0..300 {
        used.step_exact(&traj, k as f64 * 1e-3, 1e-3).unwrap();
    }
    used.reset(start, traj.state_at(0.0)).unwrap();
    assert_eq!(run(&mut used), run(&mut new_scene()));
}

#[test]
fn bad_inputs_are_rejected_with_what_is_allowed() {
    let mut p = params();
    p.mu = 0.0;
    let e = Scene::new(p, [0.05, 0.0, 0.0], PlateState::default()).unwrap_err();
    assert!(
        matches!(e, SimError::InvalidParameter { name: "mu", .. }),
        "{e}"
    );
    assert!(e.to_string().contains("0 < mu <= 2"), "{e}");

    let mut p = params();
    p.mass = f64::NAN;
    assert!(Scene::new(p, [0.05, 0.0, 0.0], PlateState::default()).is_err());

    let mut p = params();
    p.solver.max_dt = 2e-3;
    assert!(Scene::new(p, [0.05, 0.0, 0.0], PlateState::default()).is_err());

    let mut s = Scene::new(params(), [0.05, 0.0, 0.0], PlateState::default()).unwrap();
    let steep = PlateState {
        theta: 1.6,
        ..PlateState::default()
    };
    assert!(s.step(&steep, 1e-3).is_err(), "|Θ| ≥ π/2 is refused");
    let nan = PlateState {
        x_dot: f64::NAN,
        ..PlateState::default()
    };
    assert!(s.step(&nan, 1e-3).is_err());
    assert!(
        s.step(&PlateState::default(), 0.0).is_err(),
        "h must be > 0"
    );
    assert!(
        s.reset([f64::INFINITY, 0.0, 0.0], PlateState::default())
            .is_err()
    );
    // A refused step leaves the scene as it was.
    assert_eq!(s.steps(), 0);
}

#[test]
fn heading_is_unwrapped_across_pi() {
    // A fast-spinning disk on a level plate with little friction turns
    // through ±π; the measured θ must stay continuous (no 2π jumps).
    let mut p = params();
    p.mu = 0.01;
    let mut s = Scene::new(p, [0.05, 0.0, 3.0], PlateState::default()).unwrap();
    s.reset_moving([0.05, 0.0, 3.0], [0.0, 0.0, 20.0], PlateState::default())
        .unwrap();
    let mut last = 3.0;
    for _ in 0..20 {
        let m = s.step(&PlateState::default(), 1e-3).unwrap();
        assert!((m.theta - last).abs() < 0.1, "jump {} -> {}", last, m.theta);
        last = m.theta;
    }
    assert!(last > std::f64::consts::PI + 0.2, "turned past π: {last}");
}

#[test]
fn sliding_off_a_steep_plate_is_reported_as_a_fall() {
    // 60° is far beyond atan 0.6 = 31°: the disk slides down −y and its
    // centre leaves the plate (y < −50 mm) within 0.2 s.
    let tilt = PlateState {
        theta: 60f64.to_radians(),
        ..PlateState::default()
    };
    let mut s = Scene::new(params(), [0.05, -0.03, 0.0], tilt).unwrap();
    let mut fell = false;
    for _ in 0..200 {
        let m = s.step(&tilt, 1e-3).unwrap();
        if s.fell(&m) {
            fell = true;
            break;
        }
    }
    assert!(fell);
}
