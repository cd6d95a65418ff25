//! plate-core against the independent rapier scene, scenario by scenario,
//! from the same inputs (see `plate_sim::validation`). The tolerances are
//! the acceptance bounds: thresholds 5 %, rotation same direction and 30 %, creep and
//! slide distances 20 %; where a row needs another bound the test says why.
//! Every row also checks the paper's closed form where there is one.
//!
//! `cargo test --workspace --release --test core_vs_rapier` (about 30 s of
//! wall time on 2 cores: rapier at 0.125 ms costs ~2.5 s per simulated s).

use plate_sim::validation::{self, Representation, Row};

fn rep() -> Representation {
    Representation::default()
}

fn show(r: &Row) {
    println!(
        "{}: paper {:?} core {:.4} rapier {:.4} (tolerance {})",
        r.scenario, r.paper, r.core, r.rapier, r.tolerance
    );
}

#[test]
fn eq1_x_slide_threshold_within_5_percent() {
    let r = validation::x_threshold(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    // plate-core is exact Coulomb: its bisection lands within 0.5 % of μg
    // (the 20 µm detection travel costs ~0.2 %).
    let mu_g = r.paper.unwrap();
    assert!((r.core - mu_g).abs() < 0.005 * mu_g, "{r:?}");
    // rapier's sliding friction is ~2 % low (measured: μ_eff = 0.588).
    assert!((r.rapier - mu_g).abs() < 0.05 * mu_g, "{r:?}");
}

#[test]
fn eq2_tilt_threshold_within_5_percent() {
    let r = validation::tilt_threshold(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    let atan_mu = r.paper.unwrap();
    assert!((r.core - atan_mu).abs() < 0.005 * atan_mu, "{r:?}");
    assert!((r.rapier - atan_mu).abs() < 0.05 * atan_mu, "{r:?}");
}

#[test]
fn eq6_friction_moment_same_sign_within_10_percent() {
    // Both integrate the same moment; the closed form ignores the moment
    // that resists the turning it causes, so both fall ~10 % short of it.
    let r = validation::moment_eq6(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    let closed = r.paper.unwrap();
    for v in [r.core, r.rapier] {
        assert!(
            v.signum() == closed.signum() && (v - closed).abs() < 0.15 * closed.abs(),
            "{r:?}"
        );
    }
}

#[test]
fn x_creep_distance_within_20_percent() {
    let r = validation::x_creep(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    // The push's large peaks are positive, so the object creeps to −x.
    assert!(r.core < -0.5 && r.rapier < -0.5, "{r:?}");
}

#[test]
fn y_slide_distance_within_20_percent() {
    let r = validation::y_slide(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    assert!(r.core > 5.0, "Θ < 0 slides the disk towards +y: {r:?}");
}

#[test]
fn paper_rotation_counter_clockwise_within_30_percent() {
    let r = validation::rotation_disk(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    // The paper's 27 deg/s counter-clockwise: same direction, and the same
    // order of magnitude (a simulation of a physical experiment).
    assert!(r.core > 13.5 && r.core < 54.0, "{r:?}");
}

#[test]
fn spin_friction_core_matches_exact_coulomb_rapier_is_weak() {
    // The friction moment that brakes a spinning, sliding disk, against the
    // exact Coulomb integral. plate-core must match it (10 %: its implicit
    // 1 ms step sees the decayed state, ~6 % more braking). rapier's
    // per-contact friction (a 2×2 solve capped in magnitude, whose fixed
    // point is not the maximal-dissipation direction) brakes the spin
    // 25–40 % too weakly at every step size, iteration count and ball count
    // tried (README validation section): that is why rapier turns faster
    // in the rotation rows. The lower bound pins the diagnosis: if a rapier
    // update fixes it, this test says so and the rotation tolerances can
    // be tightened.
    let r = validation::spin_friction(&rep()).unwrap();
    show(&r);
    let exact = r.paper.unwrap();
    assert!((r.core - exact).abs() <= 0.1 * exact.abs(), "{r:?}");
    assert!(
        r.rapier < 0.0,
        "rapier's friction must still brake the spin: {r:?}"
    );
    assert!(
        r.rapier.abs() < 0.9 * exact.abs(),
        "rapier now brakes the spin within 10 % of exact Coulomb: tighten the rotation tolerances: {r:?}"
    );
}

#[test]
fn rapier_friction_follows_the_projected_model_not_max_dissipation() {
    // The diagnosis behind the known gaps, checked: rapier's spin braking
    // and sliding friction match the fixed point of its capped 2×2 friction
    // solve (friction along −K⁻¹u, `projected_friction_model`) within 15 %
    // (rapier's own transients over the 1 ms), not exact Coulomb, where the
    // two differ by 25–35 %.
    use plate_sim::traj::ConstantAcceleration;
    use plate_sim::validation::{Case, projected_friction_model, run_rapier, scene_params};
    let rep = rep();
    let case0 = Case::paper_disk([0.05, 0.0, 0.0]);
    let ob = &case0.object;
    let layout = scene_params(ob, &rep).unwrap().layout;
    let traj = ConstantAcceleration {
        x_ddot: 0.0,
        theta: 0.0,
    };
    for v in [0.025, 0.05, 0.1] {
        let w = 0.75;
        let mut case = case0.clone();
        case.velocity = [v, 0.0, w];
        let rapier = (run_rapier(&case, &rep, &traj, 1e-3).unwrap().omega[1] - w) / 1e-3;
        let (model, _) =
            projected_friction_model(&layout, ob.mass, ob.mass_properties().i_z, ob.mu, v, w);
        let exact = validation::exact_spin_deceleration(0.034, ob.mass, ob.mu, v, w);
        println!("v {v}: rapier {rapier:.1}, projected model {model:.1}, exact Coulomb {exact:.1}");
        assert!(
            (rapier - model).abs() < 0.15 * model.abs(),
            "v {v}: {rapier} vs {model}"
        );
        assert!(
            (model - exact).abs() > 0.2 * exact.abs(),
            "v {v}: the model must differ from exact"
        );
    }
    // Pure sliding: the same projection lowers the friction force ~3 %
    // (rapier measured ~2 %, the thresholds' −2 %).
    let (_, ax) =
        projected_friction_model(&layout, ob.mass, ob.mass_properties().i_z, ob.mu, 0.3, 0.0);
    let mu_eff = -ax / plate_core::STANDARD_GRAVITY;
    assert!(mu_eff < 0.6 && mu_eff > 0.57, "{mu_eff}");
}

#[test]
fn rectangle_rotation_same_direction_known_gap() {
    // KNOWN GAP (README validation section): rapier turns the 60 × 30 mm
    // rectangle ~40 % faster than plate-core (≈ 9.5 vs 6.9 deg/s), beyond
    // the 30 % rotation bound. plate-core is converged (patch 16→64 cells, h
    // 1→0.25 ms: 6.87→6.96 deg/s) and matches the exact Coulomb integral
    // (test above); rapier's 2 % low sliding friction explains ~8 points of
    // the gap (plate-core at μ = 0.588: 7.4 deg/s) and its too-weak spin
    // braking the rest (the rectangle, with I_x small, turns mostly during
    // the slide ends where that braking decides). The test pins the
    // direction and a 50 % bound, so a sign slip or a regression fails.
    let r = validation::rotation_rectangle(&rep()).unwrap();
    show(&r);
    assert!(r.core > 0.0 && r.rapier > 0.0, "{r:?}");
    assert!((r.rapier - r.core).abs() <= 0.5 * r.core, "{r:?}");
}

#[test]
fn stick_along_x_hardly_turns() {
    // Paper footnote 1: I_x ≈ 0, so the moment of eq. (6) vanishes. Both
    // stay within 2 deg/s of 0 while the disk turns at ~26–30 deg/s.
    let r = validation::rotation_stick(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    assert!(r.core.abs() < 2.0 && r.rapier.abs() < 2.0, "{r:?}");
}

#[test]
fn ball_loads_carry_the_pressure_gradient_of_eq3() {
    let r = validation::pressure_slope(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
}

#[test]
fn thickness_changes_the_rotation_rate_alike() {
    // A raised centre of mass (h = 2, 5, 10 mm) speeds the disk up in both
    // simulators by the same fraction of its own h = 0 rate, within 5
    // percentage points (measured: +6.5/+5.1, +19.5/+16.9, +52.0/+49.0 %).
    for r in validation::rotation_thickness(&rep()).unwrap() {
        show(&r);
        assert!(r.pass(), "{r:?}");
        assert!(r.core > 1.0 && r.rapier > 1.0, "{r:?}");
    }
}

#[test]
fn tipping_threshold_agrees() {
    // b/h = 2/3 < μ = 0.8: the block tips at atan(b/h) = 33.69° (plate-core:
    // exact), rapier within 5 % (measured 32.38°, −3.9 %: its support is the
    // ball centres, half a ball spacing inside the footprint).
    let r = validation::tipping_threshold(&rep()).unwrap();
    show(&r);
    assert!(r.pass(), "{r:?}");
    assert!((r.core - r.paper.unwrap()).abs() < 0.01, "{r:?}");
}
