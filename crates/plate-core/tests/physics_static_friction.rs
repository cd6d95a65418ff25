//! Static and kinetic friction (μ_s ≥ μ_k): an object at rest starts to
//! slide only when the static limit is exceeded (eqs. (1) and (2) with μ_s),
//! a sliding object is braked by the kinetic one, and a block on a tilting
//! plate goes through a stick-slip cycle that matches its closed form.
//!
//! The object is the paper's disk (48 g, r = 34 mm) with μ_k = 0.4 and
//! μ_s = 0.6, on a plate large enough that no edge is reached.
//!
//! Run: `cargo test --release -p plate-core --test physics_static_friction`.

use plate_core::plate::Constant;
use plate_core::simulate::rollout;
use plate_core::{
    ContactStatus, Model, ModelParams, ObjectParams, ObjectState, PlateGeometry, PlateState,
    PlateTrajectory, STANDARD_GRAVITY, Shape, Sinusoid,
};

const G: f64 = STANDARD_GRAVITY;
const MU_K: f64 = 0.4;
const MU_S: f64 = 0.6;

fn model(mu_k: f64, mu_s: f64) -> Model {
    let object = ObjectParams::new(Shape::disk(0.034).unwrap(), 0.048, mu_k)
        .unwrap()
        .with_mu_static(mu_s)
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

/// Largest excursion from the start and the number of slip steps under
/// X = A sin ωt at 5 Hz with A ω² = `peak`.
fn x_shake(mut model: Model, peak: f64) -> (f64, usize) {
    let w = 2.0 * std::f64::consts::PI * 5.0;
    let traj = Sinusoid::new(peak / (w * w), 0.0, 5.0, 0.0, 0.0).unwrap();
    let r = rollout(
        &mut model,
        &traj,
        ObjectState::at_rest(0.0, 0.0, 0.0),
        1e-3,
        2000,
    )
    .unwrap();
    let drift = r
        .object
        .iter()
        .map(|s| s.x.abs().max(s.y.abs()))
        .fold(0.0, f64::max);
    let slips = r
        .status
        .iter()
        .filter(|s| **s == ContactStatus::Slip)
        .count();
    (drift, slips)
}

#[test]
fn eq1_threshold_is_mu_static_g() {
    // 2 % below μ_s g the object sticks exactly, although the peak is far
    // above μ_k g (where an object with μ_s = μ_k slides).
    let (drift, slips) = x_shake(model(MU_K, MU_S), 0.98 * MU_S * G);
    assert_eq!((drift, slips), (0.0, 0), "sticking is exact");
    let (drift, _) = x_shake(model(MU_K, MU_K), 0.98 * MU_S * G);
    assert!(drift > 1e-3, "kinetic-only object: drift {drift}");
    // 2 % above μ_s g it breaks away.
    let (drift, slips) = x_shake(model(MU_K, MU_S), 1.02 * MU_S * G);
    assert!(slips > 20 && drift > 1e-6, "{slips} slips, drift {drift}");
}

fn tilt(theta: f64, seconds: f64, h: f64) -> Vec<ObjectState> {
    let mut m = model(MU_K, MU_S);
    let plate = Constant(PlateState {
        theta,
        ..Default::default()
    });
    let steps = (seconds / h).round() as usize;
    rollout(
        &mut m,
        &plate,
        ObjectState::at_rest(0.0, 0.0, 0.3),
        h,
        steps,
    )
    .unwrap()
    .object
}

#[test]
fn eq2_threshold_is_atan_mu_static_and_sliding_uses_mu_kinetic() {
    // 0.02 rad below atan μ_s (and 8° above atan μ_k): bit-identical pose.
    let states = tilt(MU_S.atan() - 0.02, 10.0, 1e-3);
    assert!(states.iter().all(|s| *s == states[0]), "no creep at all");
    // 0.02 rad above: slides down at g (sin Θ − μ_k cos Θ). Backward Euler is
    // exact in velocity for a constant acceleration and within h/t = 0.2 %
    // in position; 1 % tolerance. (0.5 s: 24 cm down the slope.)
    let theta = MU_S.atan() + 0.02;
    let a = G * (theta.sin() - MU_K * theta.cos());
    let t = 0.5;
    let last = *tilt(theta, t, 1e-3).last().unwrap();
    assert!(((last.vy + a * t) / (a * t)).abs() < 0.01, "vy {}", last.vy);
    assert!(((last.y + 0.5 * a * t * t) / (0.5 * a * t * t)).abs() < 0.01);
}

#[test]
fn sliding_decelerates_at_mu_kinetic_g_and_then_holds() {
    // Level plate, pushed at 0.2 m/s: v = v0 − μ_k g t until t* = v0/(μ_k g)
    // (51 ms), after s = v0²/(2 μ_k g) (5.1 mm); then at rest for good.
    // h = 0.1 ms: backward Euler stops within one step of t* and overshoots
    // s by at most v0 h / 2 = 10 µm (0.2 %); tolerance 1 %.
    let h = 1e-4;
    let v0 = 0.2;
    let mut m = model(MU_K, MU_S);
    let mut s = ObjectState {
        vx: v0,
        ..ObjectState::at_rest(0.0, 0.0, 0.0)
    };
    let plate = PlateState::default();
    let a = MU_K * G;
    let t_stop = v0 / a;
    let mut stopped_at = None;
    for k in 1..=2000 {
        let r = m.step(&mut s, &plate, h).unwrap();
        let t = k as f64 * h;
        if t <= 0.5 * t_stop {
            let expected = v0 - a * t;
            assert!(
                (s.vx - expected).abs() < 1e-9,
                "t {t}: vx {} vs {expected}",
                s.vx
            );
        }
        if stopped_at.is_none() && s.vx == 0.0 {
            stopped_at = Some(t);
        }
        if stopped_at.is_some() {
            assert_eq!(r.status, ContactStatus::Stick);
        }
    }
    let t1 = stopped_at.expect("comes to rest");
    assert!((t1 - t_stop).abs() <= h, "stopped at {t1} vs {t_stop}");
    let dist = v0 * v0 / (2.0 * a);
    assert!(((s.x - dist) / dist).abs() < 0.01, "x {} vs {dist}", s.x);
}

/// Θ piecewise constant (the plate held still at each angle).
struct Tilts(Vec<(f64, f64)>);

impl PlateTrajectory for Tilts {
    fn state_at(&self, t: f64) -> PlateState {
        let theta = self.0.iter().rev().find(|(t0, _)| t >= *t0).unwrap().1;
        PlateState {
            theta,
            ..Default::default()
        }
    }
}

#[test]
fn stick_slip_cycle_on_a_tilting_plate_matches_its_closed_form() {
    // Between the two friction angles (atan μ_k = 21.8°, atan μ_s = 31.0°)
    // a block at rest holds and a sliding one keeps sliding:
    //   A [0, 0.3) s   Θa = 26°: at rest, holds (static);
    //   B [0.3, 0.35)  Θb = 36°: breaks away, a_b = g (sin Θb − μ_k cos Θb);
    //   C [0.35, 0.45) Θa:       still slides, a_a = g (sin Θa − μ_k cos Θa) > 0;
    //   D [0.45, 1.0)  Θc = 15°: brakes at a_c < 0, stops at v_C / |a_c|;
    //   E [1.0, 1.5)   Θa:       at rest again, holds.
    // Backward Euler is exact in velocity for piecewise-constant acceleration
    // up to where it places each switch (within a step h = 0.1 ms): errors
    // ≤ |a| h ≈ 0.3 mm/s in velocity (< 0.3 %) and ≤ v h in position, so 1 %.
    let h = 1e-4;
    let (ta, tb, tc) = (26f64.to_radians(), 36f64.to_radians(), 15f64.to_radians());
    let plate = Tilts(vec![
        (0.0, ta),
        (0.3, tb),
        (0.35, ta),
        (0.45, tc),
        (1.0, ta),
    ]);
    let mut m = model(MU_K, MU_S);
    let r = rollout(
        &mut m,
        &plate,
        ObjectState::at_rest(0.0, 0.3, 0.0),
        h,
        15_000,
    )
    .unwrap();
    let acc = |th: f64| G * (th.sin() - MU_K * th.cos());
    let (ab, aa, ac) = (acc(tb), acc(ta), acc(tc));
    assert!(aa > 0.0 && ac < 0.0);
    let v_b = ab * 0.05;
    let y_b = 0.5 * ab * 0.05 * 0.05;
    let v_c = v_b + aa * 0.1;
    let y_c = y_b + v_b * 0.1 + 0.5 * aa * 0.1 * 0.1;
    let t_stop = 0.45 + v_c / -ac;
    let y_stop = y_c + v_c * v_c / (2.0 * -ac);
    let at = |t: f64| r.object[(t / h).round() as usize];
    // A: exactly at rest.
    assert!(r.object[..3000].iter().all(|s| s.y == 0.3 && s.vy == 0.0));
    // B and C: the kinetic closed form (the object slides towards −y).
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            ((got - want) / want).abs() < 0.01,
            "{what}: {got} vs {want}"
        );
    };
    close(-at(0.35).vy, v_b, "speed after B");
    close(0.3 - at(0.35).y, y_b, "slide in B");
    close(-at(0.45).vy, v_c, "speed after C");
    close(0.3 - at(0.45).y, y_c, "slide to the end of C");
    // D: comes to rest at t_stop, y_stop.
    let k_stop = r
        .object
        .iter()
        .skip(4500)
        .position(|s| s.vy == 0.0)
        .unwrap()
        + 4500;
    let t1 = k_stop as f64 * h;
    assert!(
        (t1 - t_stop).abs() <= 2.0 * h,
        "stopped at {t1} vs {t_stop}"
    );
    close(0.3 - r.object[k_stop].y, y_stop, "slide to the stop");
    // D and E: held from then on, even back at Θa.
    let rest = r.object[k_stop];
    assert!(r.object[k_stop..].iter().all(|s| *s == rest));
    println!(
        "break-away at 0.30 s, stop at {t1:.4} s (closed form {t_stop:.4}), slid {:.3} mm \
         (closed form {:.3})",
        (0.3 - rest.y) * 1e3,
        y_stop * 1e3
    );
}

#[test]
fn friction_alone_never_adds_energy_with_static_friction() {
    // A level plate at rest: sliding and turning, coming to rest, staying.
    let mut m = model(MU_K, MU_S);
    let mp = *m.mass_properties();
    let ke = |s: &ObjectState| {
        0.5 * mp.mass * (s.vx * s.vx + s.vy * s.vy) + 0.5 * mp.i_z * s.omega * s.omega
    };
    let mut s = ObjectState {
        vx: 0.2,
        vy: -0.1,
        omega: 10.0,
        ..ObjectState::at_rest(0.0, 0.0, 0.0)
    };
    let mut e = ke(&s);
    for _ in 0..2000 {
        m.step(&mut s, &PlateState::default(), 1e-3).unwrap();
        let e2 = ke(&s);
        assert!(e2 <= e, "energy rose: {e} -> {e2}");
        e = e2;
    }
    assert_eq!(e, 0.0);
}

#[test]
fn equal_coefficients_are_the_paper_model_bit_for_bit() {
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let run = |object: ObjectParams| {
        let mut m = Model::new(ModelParams::with_object(object)).unwrap();
        rollout(
            &mut m,
            &traj,
            ObjectState::at_rest(0.05, 0.0, 0.0),
            1e-3,
            1000,
        )
        .unwrap()
        .object
    };
    let o = ObjectParams::new(Shape::disk(0.034).unwrap(), 0.048, 0.6).unwrap();
    assert_eq!(run(o.clone()), run(o.with_mu_static(0.6).unwrap()));
}
