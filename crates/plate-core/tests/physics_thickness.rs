//! Objects with thickness: the centre of mass at height h above the contact
//! plane. The contact's in-plane force F, applied h below the centre of mass,
//! moves the centre of pressure by h·F/N (load transfer); an edge may lift
//! (no-tension contact), and the object tips over, reported as lift-off,
//! when the centre of pressure leaves the footprint.
//!
//! Run: `cargo test --release -p plate-core --test physics_thickness -- --nocapture`.

use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectParams, ObjectState, PlateGeometry, PlateState,
    STANDARD_GRAVITY, Shape, Sinusoid,
};

const G: f64 = STANDARD_GRAVITY;

/// A block `length` (along body x) × `width`, 100 g, on a 2 m plate.
fn block(length: f64, width: f64, mu: f64, h: f64) -> Model {
    let object = ObjectParams::new(Shape::rectangle(length, width).unwrap(), 0.1, mu)
        .unwrap()
        .with_com_height(h)
        .unwrap();
    let mut p = ModelParams::with_object(object);
    p.plate = PlateGeometry {
        x_min: -1.0,
        x_max: 1.0,
        y_min: -1.0,
        y_max: 1.0,
    };
    Model::new(p).unwrap()
}

#[test]
fn steady_acceleration_transfers_load_by_the_closed_form() {
    // A 40 × 20 mm block, h = 10 mm, held by friction (μ = 0.8) on a level
    // plate accelerating at Ẍ = 3 m/s². The contact pushes it with F = m Ẍ
    // at the plane, so the centre of pressure moves back by e = h Ẍ / g and
    // the pressure is the linear field p(x) = (m/A)(g − 3 h Ẍ x / b²)
    // (b = 20 mm, the half-length; I_y = m b²/3). Exact up to rounding:
    // the patch reproduces the second moments exactly.
    let (h, a, b) = (0.01, 3.0, 0.02);
    let mut model = block(2.0 * b, 0.02, 0.8, h);
    let plate = PlateState {
        x_ddot: a,
        ..Default::default()
    };
    let mut s = ObjectState::at_rest(0.0, 0.0, 0.0);
    let r = model.step(&mut s, &plate, 1e-3).unwrap();
    assert_eq!(r.status, ContactStatus::Stick);
    let e = -h * a / G;
    assert!((r.centre_of_pressure[0] - e).abs() < 1e-15, "{r:?}");
    assert!(r.centre_of_pressure[1].abs() < 1e-15);
    assert!((r.normal_force - 0.1 * G).abs() < 1e-12);
    let x_far = model.patch().x.iter().fold(f64::MIN, |m, &x| m.max(x));
    let k = 0.1 / (2.0 * b * 0.02);
    let p_min = k * (G - 3.0 * h * a * x_far / (b * b));
    assert!(
        ((r.min_pressure - p_min) / p_min).abs() < 1e-9,
        "{} vs {p_min}",
        r.min_pressure
    );
    println!(
        "h {h} m, Xdd {a} m/s^2: centre of pressure {:.4} mm (closed form {:.4}), \
         front pressure {:.2} Pa (closed form {:.2})",
        r.centre_of_pressure[0] * 1e3,
        e * 1e3,
        r.min_pressure,
        p_min
    );
    // Past the middle third (e > b/3) the front edge lifts: no pressure there,
    // but the block stands (the base rocks on the rest) until e reaches b.
    let plate = PlateState {
        x_ddot: 9.0,
        ..Default::default()
    };
    let mut model = block(2.0 * b, 0.02, 1.5, h);
    let mut s = ObjectState::at_rest(0.0, 0.0, 0.0);
    let r = model.step(&mut s, &plate, 1e-3).unwrap();
    assert!(9.0 * h / G > b / 3.0 && 9.0 * h / G < b);
    assert_eq!(r.status, ContactStatus::Stick, "{r:?}");
    assert_eq!(r.min_pressure, 0.0);
}

/// Status of each step of a block at rest on a plate held at tilt `theta`.
fn on_tilt(mut model: Model, theta: f64, steps: usize) -> Vec<ContactStatus> {
    let plate = PlateState {
        theta,
        ..Default::default()
    };
    let mut s = ObjectState::at_rest(0.0, 0.0, 0.0);
    (0..steps)
        .map(|_| model.step(&mut s, &plate, 1e-3).unwrap().status)
        .collect()
}

#[test]
fn block_tips_before_it_slides_when_b_over_h_is_below_mu() {
    // Half-width b = 10 mm across the slope, h = 20 mm: b/h = 0.5 < μ = 0.8.
    // Sticking, the centre of pressure sits h tan Θ downhill, so it tips at
    // tan Θ = b/h (26.57°), before sliding at tan Θ = μ (38.66°). The
    // threshold is exact (the centre of pressure against the footprint), so
    // ±1e-4 rad decides it.
    let (b, h, mu): (f64, f64, f64) = (0.01, 0.02, 0.8);
    let tip = (b / h).atan();
    let below = on_tilt(block(0.04, 2.0 * b, mu, h), tip - 1e-4, 500);
    assert!(below.iter().all(|s| *s == ContactStatus::Stick), "stands");
    let above = on_tilt(block(0.04, 2.0 * b, mu, h), tip + 1e-4, 1);
    assert_eq!(above[0], ContactStatus::LiftOff, "tips over");
}

#[test]
fn block_slides_before_it_tips_when_b_over_h_exceeds_mu() {
    // b/h = 1 > μ = 0.4: it slides at tan Θ = μ (21.8°) and, sliding, the
    // friction μN (not the weight's slope component) sets the tipping
    // moment, so the centre of pressure stays at h μ = 0.4 b from the centre:
    // no tip even at 50°, beyond atan(b/h) = 45°.
    let (b, h, mu) = (0.01, 0.01, 0.4);
    let slide = f64::atan(mu);
    let below = on_tilt(block(0.04, 2.0 * b, mu, h), slide - 1e-3, 500);
    assert!(below.iter().all(|s| *s == ContactStatus::Stick));
    for theta in [slide + 1e-3, 50f64.to_radians()] {
        let st = on_tilt(block(0.04, 2.0 * b, mu, h), theta, 300);
        assert!(
            st.iter().all(|s| *s == ContactStatus::Slip),
            "theta {theta}: {:?}",
            st.iter().find(|s| **s != ContactStatus::Slip)
        );
    }
}

#[test]
fn rotation_experiment_with_thickness() {
    // The paper's disk and motion with its centre of mass raised.
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let mut rates = Vec::new();
    for h_mm in [0.0, 2.0, 5.0, 10.0] {
        let mut p = ModelParams::paper_disk();
        p.object = p.object.with_com_height(h_mm * 1e-3).unwrap();
        let mut model = Model::new(p).unwrap();
        let r = rollout(
            &mut model,
            &traj,
            ObjectState::at_rest(0.05, 0.0, 0.0),
            1e-3,
            2000,
        )
        .unwrap();
        let rate = (r.object[2000].theta - r.object[400].theta).to_degrees() / 1.6;
        let end = r.object[2000];
        let lift = r
            .status
            .iter()
            .filter(|s| **s == ContactStatus::LiftOff)
            .count();
        println!(
            "h = {h_mm:>4.1} mm: {rate:+.3} deg/s, ends at ({:.3}, {:+.3}) mm, drift {:.3} mm, \
             lift-off steps {lift}",
            end.x * 1e3,
            end.y * 1e3,
            (end.x - 0.05).hypot(end.y) * 1e3
        );
        rates.push((rate, r.object.clone()));
    }
    // It turns faster the higher the centre of mass. Eq. (6)'s moment is
    // μ sgn(ẋ) ∫ρy p dA: with thickness the lateral force the contact applies,
    // F_y ≈ m (g sin Θ − h Θ̈) while y sticks, adds −h F_y to ∫ρy p dA. Here
    // Θ = −ω⁻² Θ̈ (sinusoid, ω = 10π), so −h F_y ≈ m h (g/ω² + h) Θ̈: the
    // same sign as I_x Θ̈, as if I_x grew by m h (9.9 mm + h), +8 %, +26 %,
    // +69 % at h = 2, 5, 10 mm (the rate is not linear in I_x; measured
    // +6 %, +20 %, +52 %).
    for w in rates.windows(2) {
        assert!(w[1].0 > w[0].0, "rate must grow with h");
    }
    // h = 0 is the thin model bit for bit.
    let mut thin = Model::new(ModelParams::paper_disk()).unwrap();
    let r0 = rollout(
        &mut thin,
        &traj,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        1e-3,
        2000,
    )
    .unwrap();
    assert_eq!(rates[0].1, r0.object);
}

#[test]
fn friction_alone_never_adds_energy_with_thickness() {
    // Level plate at rest, h = 10 mm: the friction force tilts the pressure
    // every step, and the step is still a proximal map of a norm.
    let mut model = block(0.06, 0.02, 0.5, 0.01);
    let mp = *model.mass_properties();
    let ke = |s: &ObjectState| {
        0.5 * mp.mass * (s.vx * s.vx + s.vy * s.vy) + 0.5 * mp.i_z * s.omega * s.omega
    };
    let mut s = ObjectState {
        vx: -0.2,
        vy: 0.15,
        omega: 12.0,
        ..ObjectState::at_rest(0.0, 0.0, 0.4)
    };
    let mut e = ke(&s);
    for _ in 0..3000 {
        let r = model.step(&mut s, &PlateState::default(), 1e-3).unwrap();
        assert_ne!(
            r.status,
            ContactStatus::LiftOff,
            "h μ = 5 mm < 10 mm: stands"
        );
        let e2 = ke(&s);
        assert!(e2 <= e, "energy rose: {e} -> {e2}");
        e = e2;
    }
    assert_eq!(e, 0.0, "comes to rest exactly");
}
