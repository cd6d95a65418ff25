//! The paper's two sliding thresholds, eq. (1) `|Ẍ| > μg` and eq. (2)
//! `|Θ| > atan μ`, on the paper's disk (48 g, r = 34 mm, μ = 0.6).
//!
//! Run: `cargo test --release -p plate-core --test physics_thresholds`.

use plate_core::plate::Constant;
use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectState, PlateGeometry, PlateState, STANDARD_GRAVITY,
    Sinusoid,
};

const H: f64 = 1e-3;

fn x_shake(factor: f64) -> (f64, usize) {
    // X = A sin ωt at 5 Hz with A ω² = factor · μ g.
    let mu_g = 0.6 * STANDARD_GRAVITY;
    let w = 2.0 * std::f64::consts::PI * 5.0;
    let traj = Sinusoid::new(factor * mu_g / (w * w), 0.0, 5.0, 0.0, 0.0).unwrap();
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let r = rollout(
        &mut model,
        &traj,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        H,
        2000,
    )
    .unwrap();
    let drift = r
        .object
        .iter()
        .map(|s| (s.x - 0.05).abs().max(s.y.abs()))
        .fold(0.0, f64::max);
    let slips = r
        .status
        .iter()
        .filter(|s| **s == ContactStatus::Slip)
        .count();
    (drift, slips)
}

#[test]
fn eq1_object_sticks_two_percent_below_mu_g() {
    // Below the threshold friction can always hold: the implicit step sticks
    // exactly, so the drift is zero, far below the 1 µm acceptance bound.
    let (drift, slips) = x_shake(0.98);
    assert_eq!(slips, 0);
    assert!(drift < 1e-6, "drift {drift} m");
    assert_eq!(drift, 0.0, "sticking is exact, not small");
}

#[test]
fn eq1_object_slides_two_percent_above_mu_g() {
    // 2 % above, |Ẍ| exceeds μg near each peak: the object slips there
    // (a few steps per half cycle) and moves relative to the plate.
    let (drift, slips) = x_shake(1.02);
    assert!(slips > 20, "only {slips} slip steps");
    assert!(drift > 1e-6, "drift {drift} m");
}

fn tilt(theta: f64, seconds: f64) -> Vec<ObjectState> {
    let mut params = ModelParams::paper_disk();
    // A plate large enough that the disk never reaches an edge.
    params.plate = PlateGeometry {
        x_min: -1.0,
        x_max: 1.0,
        y_min: -1.0,
        y_max: 1.0,
    };
    let mut model = Model::new(params).unwrap();
    let plate = Constant(PlateState {
        theta,
        ..Default::default()
    });
    let steps = (seconds / H).round() as usize;
    rollout(
        &mut model,
        &plate,
        ObjectState::at_rest(0.05, 0.0, 0.3),
        H,
        steps,
    )
    .unwrap()
    .object
}

#[test]
fn eq2_no_creep_two_hundredths_below_atan_mu() {
    let states = tilt(0.6f64.atan() - 0.02, 10.0);
    let first = states[0];
    for s in &states {
        // Bit-identical pose: zero creep, not "small".
        assert_eq!((s.x, s.y, s.theta), (first.x, first.y, first.theta));
    }
}

#[test]
fn eq2_slides_down_with_g_sin_minus_mu_cos() {
    let theta = 0.6f64.atan() + 0.02;
    let a = STANDARD_GRAVITY * (theta.sin() - 0.6 * theta.cos());
    let t = 2.0;
    let states = tilt(theta, t);
    let last = states.last().unwrap();
    // Θ > 0 raises the +y edge: gravity in Σm is (0, −g sin Θ, −g cos Θ),
    // so the object slides towards −y.
    let vy_expected = -a * t;
    assert!(
        ((last.vy - vy_expected) / vy_expected).abs() < 0.01,
        "vy {} vs {}",
        last.vy,
        vy_expected
    );
    // Semi-implicit Euler from rest: y_n = −a h² n(n+1)/2, within h/t = 0.05 %
    // of ½at²; acceptance: 1 %.
    let dy = last.y;
    let dy_expected = -0.5 * a * t * t;
    assert!(
        ((dy - dy_expected) / dy_expected).abs() < 0.01,
        "dy {dy} vs {dy_expected}"
    );
    assert!(
        last.x == 0.05 && last.theta == 0.3,
        "pure sliding down the slope"
    );
}
