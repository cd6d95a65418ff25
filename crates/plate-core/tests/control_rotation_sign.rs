//! The rotation primitive (eq. 15) turns the way the paper says, on the
//! model: X and Θ in anti-phase turn the object counter-clockwise (θ grows,
//! our CCW-positive convention), in phase clockwise (paper, after eq. 12).
//!
//! `cargo test --workspace --release --test control_rotation_sign`

use plate_core::control::ControllerParams;
use plate_core::control::primitives::rotation;
use plate_core::{Model, ModelParams, ObjectState};

fn turn(angle: f64) -> (f64, f64, ObjectState) {
    let mp = ModelParams::paper_disk();
    let cp = ControllerParams::for_model(&mp);
    let cyc = rotation(&cp, angle, 0.0)
        .unwrap()
        .expect("a feasible rotation cycle");
    let sps = cyc.setpoints(cp.dt);
    // correlation of X and Θ over the cycle: < 0 anti-phase, > 0 in phase
    let corr: f64 = sps.iter().map(|s| s.x * s.theta).sum();
    let mut model = Model::new(mp).unwrap();
    let mut o = ObjectState::at_rest(0.05, 0.0, 0.0);
    for s in &sps {
        model.step(&mut o, s, cp.dt).unwrap();
    }
    (corr, o.theta, o)
}

#[test]
fn anti_phase_turns_counter_clockwise() {
    let (corr, theta, o) = turn(0.3);
    println!(
        "anti-phase cycle: turned {:.2}°, ended at {o:?}",
        theta.to_degrees()
    );
    assert!(corr < 0.0, "X and Θ should be in anti-phase");
    // at least 3° per cycle: the model turns ~10-20° per default cycle
    assert!(theta > 3f64.to_radians(), "turned {theta} rad");
}

#[test]
fn in_phase_turns_clockwise() {
    let (corr, theta, _) = turn(-0.3);
    assert!(corr > 0.0, "X and Θ should be in phase");
    assert!(theta < -3f64.to_radians(), "turned {theta} rad");
}
