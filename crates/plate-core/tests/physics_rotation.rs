//! The paper's rotation experiment (Sec. VI-B, Fig. 17): X = 8 sin 10πt mm,
//! Θ = −12 sin 10πt deg (anti-phase), disk 48 g, r = 34 mm, μ = 0.6, from
//! (50, 0) mm. The paper measures about 27 deg/s counter-clockwise. And the
//! footnote: a thin stick parallel to x_m (I_x ≈ 0) is hard to rotate.
//!
//! Run: `cargo test --release -p plate-core --test physics_rotation -- --nocapture`.

use plate_core::simulate::rollout;
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, PatchResolution, Shape, Sinusoid};

fn paper_motion() -> Sinusoid {
    Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap()
}

/// Mean turning rate [deg/s] over t ∈ [0.4, 2.0] s (eight whole cycles
/// after the start-up transient).
fn rate(params: ModelParams, h: f64) -> f64 {
    let mut model = Model::new(params).unwrap();
    let steps = (2.0 / h).round() as usize;
    let r = rollout(
        &mut model,
        &paper_motion(),
        ObjectState::at_rest(0.05, 0.0, 0.0),
        h,
        steps,
    )
    .unwrap();
    let i0 = (0.4 / h).round() as usize;
    (r.object[steps].theta - r.object[i0].theta).to_degrees() / 1.6
}

#[test]
fn rotation_experiment_turns_counter_clockwise_at_a_converged_rate() {
    let base = rate(ModelParams::paper_disk(), 1e-3);
    let half_h = rate(ModelParams::paper_disk(), 5e-4);
    let mut fine = ModelParams::paper_disk();
    fine.resolution = PatchResolution {
        cells_across: 2 * PatchResolution::default().cells_across,
    };
    let double_res = rate(fine, 1e-3);
    println!(
        "rotation rate: {base:.2} deg/s (h/2: {half_h:.2}, 2x cells: {double_res:.2}); paper: 27 deg/s"
    );
    assert!(
        base > 0.0,
        "anti-phase X and Θ must turn the object counter-clockwise"
    );
    // The model's own convergence: each refinement changes the rate < 2 %.
    assert!(((half_h - base) / base).abs() < 0.02);
    assert!(((double_res - base) / base).abs() < 0.02);
    // Same order of magnitude as the experiment (we measure 25.7 deg/s;
    // the README discusses the difference).
    assert!(base > 27.0 / 3.0 && base < 27.0 * 3.0, "rate {base}");
}

#[test]
fn in_phase_motion_turns_clockwise() {
    // Paper, after eq. (12): Ẍ Θ̈ > 0 turns the object clockwise.
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let traj = Sinusoid::new(0.008, 12f64.to_radians(), 5.0, 0.0, 0.0).unwrap();
    let r = rollout(
        &mut model,
        &traj,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        1e-3,
        2000,
    )
    .unwrap();
    assert!(
        r.object[2000].theta < -0.2,
        "theta {}",
        r.object[2000].theta
    );
}

#[test]
fn footnote_thin_stick_turns_slowly_at_a_converged_non_zero_rate() {
    // A stick as long as the disk is wide, 2 mm wide, same mass, lying
    // along x_m: its I_x is 1/289 of the disk's, so eq. (6) leaves it a
    // small friction moment. The default patch puts cells across its
    // width (at least half the resolution scale), so that moment is
    // carried and the rate is the converged one, not zero.
    let stick = |cells_across: u32| {
        let shape = Shape::rectangle(0.068, 0.002).unwrap();
        let mut p = ModelParams::with_object(ObjectParams::new(shape, 0.048, 0.6).unwrap());
        p.resolution = PatchResolution { cells_across };
        rate(p, 1e-3)
    };
    let n = PatchResolution::default().cells_across;
    let disk = rate(ModelParams::paper_disk(), 1e-3);
    let (coarse, fine) = (stick(n), stick(4 * n));
    println!("rate: disk {disk:.3} deg/s, stick {coarse:.5} deg/s (4x finer patch: {fine:.5})");
    // Counter-clockwise like the disk, and not zero.
    assert!(coarse > 1e-3, "stick rate {coarse}");
    // Converged: within 1 % of a patch 4× finer.
    assert!(((coarse - fine) / fine).abs() < 0.01, "{coarse} vs {fine}");
    // And far slower than the disk (the footnote's point).
    assert!(coarse * 10.0 < disk, "stick {coarse} vs disk {disk}");
}
