//! Invariants of the model: friction never adds energy, determinism, the
//! overhang/lift-off/fall events, and bad input.
//!
//! Run: `cargo test --release -p plate-core --test physics_invariants`.

use plate_core::plate::Constant;
use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectParams, ObjectState, PatchResolution, PlateError,
    PlateGeometry, PlateState, Shape, Sinusoid,
};
use proptest::prelude::*;

fn kinetic(model: &Model, s: &ObjectState) -> f64 {
    let mp = model.mass_properties();
    0.5 * mp.mass * (s.vx * s.vx + s.vy * s.vy) + 0.5 * mp.i_z * s.omega * s.omega
}

#[test]
fn friction_alone_never_adds_relative_kinetic_energy() {
    // A level plate at rest: friction is the only force. The implicit step
    // is a proximal map of a norm, so |V⁺|_M ≤ |V_free|_M every step.
    for (shape, v) in [
        (Shape::disk(0.034).unwrap(), [0.3, -0.1, 8.0]),
        (Shape::rectangle(0.06, 0.02).unwrap(), [-0.05, 0.2, -15.0]),
        (
            Shape::polygon(&[[0.0, 0.0], [0.04, 0.0], [0.01, 0.03]]).unwrap(),
            [0.0, 0.0, 20.0],
        ),
    ] {
        let mut p = ModelParams::with_object(ObjectParams::new(shape, 0.05, 0.4).unwrap());
        p.plate = PlateGeometry {
            x_min: -1.0,
            x_max: 1.0,
            y_min: -1.0,
            y_max: 1.0,
        };
        let mut model = Model::new(p).unwrap();
        let mut s = ObjectState {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
            vx: v[0],
            vy: v[1],
            omega: v[2],
        };
        let mut e = kinetic(&model, &s);
        let plate = PlateState::default();
        for _ in 0..3000 {
            model.step(&mut s, &plate, 1e-3).unwrap();
            let e2 = kinetic(&model, &s);
            assert!(e2 <= e, "energy rose: {e} -> {e2}");
            e = e2;
        }
        assert_eq!(e, 0.0, "comes to rest exactly");
    }
}

#[test]
fn same_inputs_give_the_same_bits() {
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let run = || {
        let mut m = Model::new(ModelParams::paper_disk()).unwrap();
        rollout(
            &mut m,
            &traj,
            ObjectState::at_rest(0.05, 0.0, 0.0),
            1e-3,
            1500,
        )
        .unwrap()
    };
    let (a, b) = (run(), run());
    for (s, t) in a.object.iter().zip(&b.object) {
        for (u, v) in [
            (s.x, t.x),
            (s.y, t.y),
            (s.theta, t.theta),
            (s.vx, t.vx),
            (s.vy, t.vy),
            (s.omega, t.omega),
        ] {
            assert_eq!(u.to_bits(), v.to_bits());
        }
    }
    assert_eq!(a.status, b.status);
}

fn one_step(x: f64) -> ContactStatus {
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let mut s = ObjectState::at_rest(x, 0.0, 0.0);
    model
        .step(&mut s, &PlateState::default(), 1e-3)
        .unwrap()
        .status
}

#[test]
fn overhang_lift_off_and_fall_are_reported() {
    // The paper's x-goal (70 mm) already overhangs the far edge by 4 mm:
    // the linear pressure over the supported part stays positive.
    assert_eq!(one_step(0.07), ContactStatus::Stick);
    // Centre of mass 5 mm from the edge: the linear field that balances the
    // moments goes negative at the edge (the model's tipping criterion).
    assert_eq!(one_step(0.095), ContactStatus::LiftOff);
    // Centre of mass off the plate: fell, and stays fallen.
    assert_eq!(one_step(0.1001), ContactStatus::Fell);
    // A hard downward plate acceleration lifts the object off: a roll
    // acceleration making g + yΘ̈ negative at the edge of the disk.
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let mut s = ObjectState::at_rest(0.05, 0.0, 0.0);
    let plate = PlateState {
        theta_ddot: 400.0,
        ..Default::default()
    };
    let r = model.step(&mut s, &plate, 1e-3).unwrap();
    assert_eq!(r.status, ContactStatus::LiftOff);
    assert!(r.min_pressure < 0.0);
}

#[test]
fn normal_force_has_gravity_euler_and_coriolis_terms() {
    // docs/PHYSICS.md: a_n = g cos Θ + Θ̈ y + 2 Θ̇ ẏ at the centre of mass; the
    // fully supported disk carries N = m a_n (to rounding).
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let g = plate_core::STANDARD_GRAVITY;
    for (theta, td, tdd, y, vy) in [
        (0.0, 0.0, 0.0, 0.0, 0.0),
        (0.3, 0.0, 0.0, 0.01, 0.0),
        (0.1, 2.0, -80.0, 0.012, 0.05),
        (-0.2, -3.0, 50.0, -0.01, -0.1),
    ] {
        model.reset();
        let mut s = ObjectState {
            x: 0.05,
            y,
            vy,
            ..Default::default()
        };
        let plate = PlateState {
            theta,
            theta_dot: td,
            theta_ddot: tdd,
            ..Default::default()
        };
        let r = model.step(&mut s, &plate, 1e-3).unwrap();
        let expected = 0.048 * (g * theta.cos() + tdd * y + 2.0 * td * vy);
        assert!(
            (r.normal_force - expected).abs() < 1e-12,
            "{} vs {expected}",
            r.normal_force
        );
    }
}

#[test]
fn fall_freezes_the_state() {
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let tilt = Constant(PlateState {
        theta: 0.8,
        ..Default::default()
    });
    let r = rollout(
        &mut model,
        &tilt,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        1e-3,
        3000,
    )
    .unwrap();
    let first_fall = r
        .status
        .iter()
        .position(|s| *s == ContactStatus::Fell)
        .expect("falls");
    let frozen = r.object[first_fall];
    assert!(
        r.status[first_fall..]
            .iter()
            .all(|s| *s == ContactStatus::Fell)
    );
    assert!(
        r.object[first_fall..]
            .iter()
            .all(|s| s.x == frozen.x && s.y == frozen.y)
    );
    assert!(frozen.y < -0.05 + 1e-3);
}

#[test]
fn bad_parameters_and_inputs_are_errors() {
    let mut p = ModelParams::paper_disk();
    p.object.mass = -1.0;
    assert!(matches!(Model::new(p), Err(PlateError::OutOfRange { .. })));
    let mut p = ModelParams::paper_disk();
    p.object.mu = f64::NAN;
    assert!(matches!(Model::new(p), Err(PlateError::NonFinite { .. })));
    let mut p = ModelParams::paper_disk();
    p.resolution = PatchResolution { cells_across: 0 };
    assert!(Model::new(p).is_err());
    let mut p = ModelParams::paper_disk();
    p.plate.x_max = -1.0;
    assert!(Model::new(p).is_err());
    let mut p = ModelParams::paper_disk();
    p.gravity = 0.0;
    assert!(Model::new(p).is_err());

    let mut m = Model::new(ModelParams::paper_disk()).unwrap();
    let mut s = ObjectState::at_rest(0.05, 0.0, 0.0);
    let ok = PlateState::default();
    assert!(m.step(&mut s, &ok, 0.0).is_err());
    assert!(m.step(&mut s, &ok, f64::NAN).is_err());
    assert!(m.step(&mut s, &ok, 0.5).is_err());
    let bad = PlateState {
        x_ddot: f64::INFINITY,
        ..Default::default()
    };
    let e = m.step(&mut s, &bad, 1e-3).unwrap_err();
    assert!(e.to_string().contains("plate X acceleration"), "{e}");
    let mut nan_state = ObjectState { vx: f64::NAN, ..s };
    assert!(m.step(&mut nan_state, &ok, 1e-3).is_err());
    assert_eq!(
        s,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        "a failed step leaves the state alone"
    );
}

#[test]
fn a_fast_turn_about_a_cell_converges() {
    // A disk tipping on a steep, fast-rolling plate and spinning at 54 rad/s
    // about a point 15 mm from its centre: on the third step the exact
    // minimiser turns about one cell's point, a kink of the friction
    // objective where plain Newton circled for its whole iteration cap
    // without meeting its tolerance (found by the proptest below). The kink
    // test of the solver settles it in a few iterations.
    let mut m = Model::new(ModelParams::paper_disk()).unwrap();
    let mut s = ObjectState {
        x: 0.014588135971609958,
        y: 0.04986220851859897,
        theta: -9.108406712202763,
        vx: -0.4190240556581858,
        vy: -0.8189773669219294,
        omega: -54.075525847714786,
    };
    let plate = PlateState {
        x: 0.0,
        x_dot: 0.0,
        x_ddot: -157.43226761718344,
        theta: 0.6634280604341156,
        theta_dot: 19.334255693854274,
        theta_ddot: 1550.586171415197,
    };
    for k in 0..5 {
        let r = m.step(&mut s, &plate, 1e-3).unwrap();
        // A smooth minimiser takes 4-5 iterations here; 12 leaves room for
        // the kink test's period (every 4th Newton iteration).
        assert!(r.converged && r.iterations <= 12, "step {k}: {r:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn any_finite_input_gives_a_finite_state(
        x in 0.0f64..0.1, y in -0.05f64..0.05, th in -10.0f64..10.0,
        vx in -2.0f64..2.0, vy in -2.0f64..2.0, w in -100.0f64..100.0,
        xdd in -200.0f64..200.0, tilt in -1.5f64..1.5, td in -50.0f64..50.0, tdd in -2000.0f64..2000.0,
    ) {
        let mut m = Model::new(ModelParams::paper_disk()).unwrap();
        let mut s = ObjectState { x, y, theta: th, vx, vy, omega: w };
        let plate = PlateState { x: 0.0, x_dot: 0.0, x_ddot: xdd, theta: tilt, theta_dot: td, theta_ddot: tdd };
        for _ in 0..5 {
            let r = m.step(&mut s, &plate, 1e-3).unwrap();
            prop_assert!(r.converged);
            prop_assert!(s.x.is_finite() && s.y.is_finite() && s.theta.is_finite());
            prop_assert!(s.vx.is_finite() && s.vy.is_finite() && s.omega.is_finite());
        }
    }
}
