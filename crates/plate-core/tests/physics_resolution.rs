//! The default contact patch resolves elongated objects: under the paper's
//! rotation motion (X = 8 sin 10πt mm, Θ = −12 sin 10πt deg, μ = 0.6, from
//! (50, 0) mm, 2 s) the rotation rate and the drift at the default
//! resolution are within 1 % of a patch 4× finer (16× the cells), for
//! rectangles of aspect 1:1 to 40:1, widths down to 2 mm, at headings 0°,
//! 45° and 90°.
//!
//! Tolerance: 1 % of the refined value or 1 % of the paper's disk value
//! under the same motion (25.7 deg/s, 1.48 mm), whichever is larger. The
//! disk's rate and drift are the scale of what this motion does to an
//! object; a stick along x_m turns at 0.02–2 deg/s, and a relative error of
//! a number that small measures nothing a camera could see (1 % of the
//! disk's rate is 0.5° over the 2 s run, 1 % of its drift 15 µm).
//!
//! Run: `cargo test --release -p plate-core --test physics_resolution -- --nocapture`.

use plate_core::simulate::rollout;
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, PatchResolution, Shape, Sinusoid};

struct Outcome {
    /// Mean rate over t ∈ [0.4, 2] s [deg/s].
    rate: f64,
    /// Displacement of the centre of mass after 2 s [m].
    drift: [f64; 2],
    cells: usize,
}

fn run(params: ModelParams, heading: f64) -> Outcome {
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let mut model = Model::new(params).unwrap();
    let cells = model.patch().len();
    let r = rollout(
        &mut model,
        &traj,
        ObjectState::at_rest(0.05, 0.0, heading),
        1e-3,
        2000,
    )
    .unwrap();
    let (a, b) = (r.object[400], r.object[2000]);
    Outcome {
        rate: (b.theta - a.theta).to_degrees() / 1.6,
        drift: [b.x - 0.05, b.y],
        cells,
    }
}

fn rectangle(length: f64, width: f64, cells_across: u32) -> ModelParams {
    let shape = Shape::rectangle(length, width).unwrap();
    let mut p = ModelParams::with_object(ObjectParams::new(shape, 0.02, 0.6).unwrap());
    p.resolution = PatchResolution { cells_across };
    p
}

#[test]
fn default_patch_is_within_one_percent_of_a_four_times_finer_one() {
    let n = PatchResolution::default().cells_across;
    let disk = run(ModelParams::paper_disk(), 0.0);
    let disk_drift = disk.drift[0].hypot(disk.drift[1]);
    println!(
        "paper disk: {:+.3} deg/s, drift {:.3} mm",
        disk.rate,
        disk_drift * 1e3
    );
    // (length, width) [m]: aspect 1, 4, 10, 20, 40, widths 2 mm and up.
    let sizes = [
        (0.002, 0.002),
        (0.01, 0.01),
        (0.04, 0.04),
        (0.008, 0.002),
        (0.02, 0.005),
        (0.08, 0.02),
        (0.02, 0.002),
        (0.08, 0.008),
        (0.04, 0.002),
        (0.08, 0.004),
        (0.08, 0.002),
    ];
    let mut failures = Vec::new();
    for (l, w) in sizes {
        for heading_deg in [0.0f64, 45.0, 90.0] {
            let th = heading_deg.to_radians();
            let coarse = run(rectangle(l, w, n), th);
            let fine = run(rectangle(l, w, 4 * n), th);
            let rate_err = (coarse.rate - fine.rate).abs();
            let rate_tol = 0.01 * fine.rate.abs().max(disk.rate.abs());
            let drift_err =
                (coarse.drift[0] - fine.drift[0]).hypot(coarse.drift[1] - fine.drift[1]);
            let drift_tol = 0.01 * fine.drift[0].hypot(fine.drift[1]).max(disk_drift);
            println!(
                "{:>2.0} x {:<2.0} mm at {heading_deg:>2.0} deg: {:>4} cells {:+8.4} deg/s, \
                 {:>5} cells {:+8.4} deg/s (err {:.4}, tol {:.4}); drift ({:+.4}, {:+.4}) vs \
                 ({:+.4}, {:+.4}) mm (err {:.1} um, tol {:.1})",
                l * 1e3,
                w * 1e3,
                coarse.cells,
                coarse.rate,
                fine.cells,
                fine.rate,
                rate_err,
                rate_tol,
                coarse.drift[0] * 1e3,
                coarse.drift[1] * 1e3,
                fine.drift[0] * 1e3,
                fine.drift[1] * 1e3,
                drift_err * 1e6,
                drift_tol * 1e6,
            );
            if rate_err > rate_tol || drift_err > drift_tol {
                failures.push((l, w, heading_deg));
            }
        }
    }
    assert!(failures.is_empty(), "not converged: {failures:?}");
}

#[test]
fn default_patch_has_cells_across_a_thin_stick() {
    // The 80 × 2 mm stick: at least half the resolution scale across its
    // 2 mm, so its second moment across the stick is carried.
    let p = rectangle(0.08, 0.002, PatchResolution::default().cells_across);
    let model = Model::new(p).unwrap();
    let patch = model.patch();
    let mut ys: Vec<f64> = patch.y.clone();
    ys.sort_by(f64::total_cmp);
    ys.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    assert!(ys.len() >= 4, "rows across the stick: {}", ys.len());
    assert!(patch.len() <= 16 * 64, "cells: {}", patch.len());
}

#[test]
fn paper_disk_patch_is_unchanged() {
    // The disk's rings depend on the resolution scale alone: 4 rings of
    // 3, 9, 16 and 22 sectors at the default.
    let model = Model::new(ModelParams::paper_disk()).unwrap();
    assert_eq!(model.patch().len(), 50);
}
