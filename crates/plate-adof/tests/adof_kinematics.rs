//! The six-DOF plate kinematics: that it reduces exactly to the
//! (X, Θ) plate when only X and Θ_X move, and that for any motion of all six
//! DOFs it is the true non-inertial specific force, checked against the
//! world-frame motion of material points by finite differences.
//!
//! Run: `cargo test --workspace --release --test adof_kinematics`.

use nalgebra::{Matrix3, Rotation3, Vector3};
use plate_adof::{
    Dof, DofMotion, FromXTheta, Harmonic2, PlateMount, PlateState6, PlateTrajectory6,
};
use plate_core::{
    Model, ModelParams, ObjectState, PlateGeometry, PlateKinematics, PlateState, PlateTrajectory,
    Sinusoid,
};
use proptest::prelude::*;

fn same(a: &PlateKinematics, b: &PlateKinematics) -> bool {
    // IEEE equality: bit for bit except that a zero may carry another sign.
    a.gravity == b.gravity
        && a.origin_acceleration == b.origin_acceleration
        && a.angular_velocity == b.angular_velocity
        && a.angular_acceleration == b.angular_acceleration
}

proptest! {
    #[test]
    fn x_and_theta_x_reduce_exactly_to_the_x_theta_plate(
        x in -0.2f64..0.2, xd in -2.0f64..2.0, xdd in -100.0f64..100.0,
        th in -3.2f64..3.2, thd in -30.0f64..30.0, thdd in -3000.0f64..3000.0,
        cx in -0.2f64..0.2,
    ) {
        let p = PlateState { x, x_dot: xd, x_ddot: xdd, theta: th, theta_dot: thd, theta_ddot: thdd };
        let s6 = PlateState6::from_plate_state(&p);
        let g = plate_core::STANDARD_GRAVITY;
        let want = PlateKinematics::from_plate_state(&p, g);
        // Any pivot on the bar axis (the x_m axis): the origin, the plate
        // centre, or anywhere along it.
        for mount in [PlateMount::at_origin(), PlateMount::at_centre(&PlateGeometry::default()), PlateMount::new([cx, 0.0, 0.0]).unwrap()] {
            let got = mount.kinematics(&s6, g).unwrap();
            prop_assert!(same(&got, &want), "{got:?} vs {want:?}");
        }
    }
}

#[test]
fn six_dof_rollout_of_an_x_theta_motion_is_bit_identical_to_the_plate_model() {
    // The paper's rotation experiment, stepped once through Model::step and
    // once through the six-DOF map: every state bit must agree (to_bits), so
    // the (X, Θ) results of the project carry over unchanged.
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let six = FromXTheta(&traj);
    let mount = PlateMount::at_centre(&PlateGeometry::default());
    let params = ModelParams::paper_disk();
    let g = params.gravity;
    let mut a = Model::new(params.clone()).unwrap();
    let mut b = Model::new(params).unwrap();
    let mut sa = ObjectState::at_rest(0.05, 0.0, 0.0);
    let mut sb = sa;
    let h = 1e-3;
    for k in 1..=1000 {
        let t = k as f64 * h;
        let ra = a.step(&mut sa, &traj.state_at(t), h).unwrap();
        let kin = mount.kinematics(&six.state_at(t), g).unwrap();
        let rb = b.step_kinematics(&mut sb, &kin, h).unwrap();
        assert_eq!(ra.status, rb.status);
        for (u, v) in [
            (sa.x, sb.x),
            (sa.y, sb.y),
            (sa.theta, sb.theta),
            (sa.vx, sb.vx),
            (sa.vy, sb.vy),
            (sa.omega, sb.omega),
        ] {
            assert_eq!(u.to_bits(), v.to_bits(), "step {k}");
        }
    }
    assert!(
        sa.theta > 0.1,
        "the experiment turns the object (theta {})",
        sa.theta
    );
}

/// R(t) built independently from nalgebra axis-angle rotations.
fn rotation(s: &PlateState6) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), s.q[3]);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), s.q[4]);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), s.q[5]);
    (rx * ry * rz).into_inner()
}

/// World position at time t of the material point that is at `r0 + v (t − t0)`
/// in Σm (a point moving uniformly relative to the plate).
fn world(
    traj: &DofMotion,
    c: Vector3<f64>,
    r0: Vector3<f64>,
    v: Vector3<f64>,
    t0: f64,
    t: f64,
) -> Vector3<f64> {
    let s = traj.state_at(t);
    let p = Vector3::new(s.q[0], s.q[1], s.q[2]);
    c + p + rotation(&s) * (r0 + v * (t - t0) - c)
}

#[test]
fn specific_force_is_the_world_frame_acceleration_seen_from_the_plate() {
    // All six DOFs at once, with different frequencies and phases, large
    // angles. For a point moving uniformly in Σm, b(r, v) must equal
    // Rᵀ (g_R − ẅ) with ẅ its world acceleration; b is affine in r and v, so
    // agreeing at these points checks gravity, a_o, Ω, Ω̇ and Coriolis.
    let w = |a: f64, k: f64, f: f64, ph: f64, off: f64| Harmonic2::new(a, k, f, ph, off).unwrap();
    let traj = DofMotion::rest()
        .with(Dof::X, w(0.01, 0.2, 3.0, 0.1, 0.0))
        .with(Dof::Y, w(0.007, -0.3, 2.0, 1.0, 0.01))
        .with(Dof::Z, w(0.005, 0.1, 4.0, 2.0, 0.0))
        .with(Dof::ThetaX, w(0.5, 0.25, 1.5, 0.3, 0.2))
        .with(Dof::ThetaY, w(0.4, -0.2, 2.5, 2.2, -0.1))
        .with(Dof::ThetaZ, w(0.8, 0.3, 1.0, 0.9, 0.5));
    let g = 9.81;
    let g_r = Vector3::new(0.0, 0.0, -g);
    // Central differences: the error shrinks as dt² (measured: 1.7e-5,
    // 4.3e-6 m/s² at dt = 1e-4, 5e-5 s), so dt = 2e-5 s leaves ≈ 7e-7 m/s² of
    // truncation and ≈ 3e-8 of round-off (1e-16 · 0.1 m / dt²) on
    // accelerations of O(10) m/s²: 5e-6 m/s² is a tight check.
    let dt = 2e-5;
    for mount in [
        PlateMount::at_origin(),
        PlateMount::at_centre(&PlateGeometry::default()),
        PlateMount::new([0.03, -0.02, 0.01]).unwrap(),
    ] {
        let c = Vector3::from(mount.pivot);
        for &t in &[0.05, 0.37, 0.81] {
            let s = traj.state_at(t);
            let kin = mount.kinematics(&s, g).unwrap();
            let r_t = rotation(&s);
            for (r, v) in [
                ([0.0, 0.0], [0.0, 0.0]),
                ([0.07, 0.02], [0.0, 0.0]),
                ([0.03, -0.04], [0.3, -0.2]),
                ([0.09, 0.05], [-0.1, 0.4]),
            ] {
                let r0 = Vector3::new(r[0], r[1], 0.0);
                let v3 = Vector3::new(v[0], v[1], 0.0);
                let acc = (world(&traj, c, r0, v3, t, t + dt)
                    - 2.0 * world(&traj, c, r0, v3, t, t)
                    + world(&traj, c, r0, v3, t, t - dt))
                    / (dt * dt);
                let want = r_t.transpose() * (g_r - acc);
                let got = kin.specific_force(r, v);
                assert!(
                    (got - want).norm() < 5e-6,
                    "pivot {:?} t {t} r {r:?} v {v:?}: {got:?} vs {want:?}",
                    mount.pivot
                );
            }
            // And Ω itself: Rᵀ Ṙ = [Ω]× (Ṙ by central differences with
            // dt = 1e-5 s: truncation dt² |R⃛| / 6 ≈ 3e-8 rad/s for these
            // motions, round-off ≈ 1e-11; 1e-6 rad/s leaves a wide margin).
            let dr = 1e-5;
            let rd =
                (rotation(&traj.state_at(t + dr)) - rotation(&traj.state_at(t - dr))) / (2.0 * dr);
            let wx = r_t.transpose() * rd;
            let omega = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
            assert!(
                (omega - kin.angular_velocity).norm() < 1e-6,
                "{omega:?} vs {:?}",
                kin.angular_velocity
            );
            // Gravity is Rᵀ g_R.
            assert!((r_t.transpose() * g_r - kin.gravity).norm() < 1e-12);
        }
    }
}

#[test]
fn orientation_is_the_intrinsic_x_then_y_then_z_product() {
    let mut s = PlateState6::default();
    s.q[3] = 0.3;
    s.q[4] = -0.7;
    s.q[5] = 1.9;
    let a = PlateMount::at_origin().orientation(&s);
    assert!((a - rotation(&s)).norm() < 1e-15);
    // Θ_Y > 0 lowers the +x edge: gravity pulls towards +x in Σm.
    let mut t = PlateState6::default();
    t.q[4] = 0.2;
    let k = PlateMount::at_origin().kinematics(&t, 9.81).unwrap();
    assert!(k.gravity.x > 0.0 && k.gravity.y.abs() < 1e-15);
    // Θ_X > 0 lowers the +y edge: towards −y, as the (X, Θ) plate's Θ.
    let mut t = PlateState6::default();
    t.q[3] = 0.2;
    let k = PlateMount::at_origin().kinematics(&t, 9.81).unwrap();
    assert!(k.gravity.y < 0.0 && k.gravity.x.abs() < 1e-15);
}
