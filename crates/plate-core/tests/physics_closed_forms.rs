//! The paper's closed forms for pure x-sliding under a roll acceleration Θ̈:
//! eq. (6) for the friction moment and eq. (8) for the friction force.
//!
//! The paper counts its moment n positive clockwise; our moment is
//! counter-clockwise positive, so eq. (6) reads `n_ccw = +sgn(ẋ) μ I_x(θ) Θ̈`
//! (docs/CONVENTIONS.md). Check from first principles: sliding towards −x with Θ̈ > 0,
//! friction pushes +x, harder on the +y side: the object turns clockwise
//! (n_ccw < 0), as the sign of the formula says.
//!
//! Run: `cargo test --release -p plate-core --test physics_closed_forms`.

use plate_core::{
    Model, ModelParams, ObjectParams, ObjectState, PatchResolution, PlateState, STANDARD_GRAVITY,
    Shape,
};

fn check(shape: Shape, cells_across: u32, heading_deg: f64, vx: f64, y: f64) {
    let mut params = ModelParams::with_object(ObjectParams::new(shape, 0.048, 0.6).unwrap());
    params.resolution = PatchResolution { cells_across };
    let mut model = Model::new(params).unwrap();
    let theta = heading_deg.to_radians();
    let state = ObjectState {
        x: 0.05,
        y,
        theta,
        vx,
        ..Default::default()
    };
    let dd = 120.0; // Θ̈ [rad/s²]; g + y Θ̈ stays positive over the patch
    let plate = PlateState {
        theta_ddot: dd,
        ..Default::default()
    };
    let w = model.sliding_friction(&state, &plate).unwrap();
    let mp = *model.mass_properties();
    let sgn = vx.signum();
    let n_expected = sgn * 0.6 * mp.i_x(theta) * dd;
    let f_expected = -sgn * 0.6 * 0.048 * (STANDARD_GRAVITY + y * dd);
    let n_err = (w[2] - n_expected).abs() / n_expected.abs();
    let f_err = (w[0] - f_expected).abs() / f_expected.abs();
    // Acceptance: 1 % of the closed forms. For pure sliding every cell slides along x,
    // so the patch sums are exactly μ Σ pᵢAᵢ ρᵢy = μ Θ̈ I_x (matched second
    // moments): only rounding separates them from the closed forms.
    assert!(
        n_err < 0.01,
        "eq. (6) at {heading_deg} deg, vx {vx}: {} vs {} ({n_err})",
        w[2],
        n_expected
    );
    assert!(
        f_err < 0.01,
        "eq. (8) at {heading_deg} deg: {} vs {}",
        w[0],
        f_expected
    );
    // Pure x-sliding: no y force.
    assert!(w[1].abs() < 1e-9 * f_expected.abs(), "f_y = {}", w[1]);
}

#[test]
fn disk_matches_eq6_and_eq8_at_the_default_resolution() {
    for vx in [0.1, -0.1] {
        for y in [0.0, 0.01] {
            check(
                Shape::disk(0.034).unwrap(),
                PatchResolution::default().cells_across,
                0.0,
                vx,
                y,
            );
        }
    }
}

#[test]
fn rectangle_matches_eq6_and_eq8_at_several_headings() {
    // A 60 mm × 20 mm plate-like object, at the default resolution and a
    // coarse one: the patch's second moments are matched to the exact ones,
    // so eq. (6) holds to rounding at any resolution.
    for cells in [PatchResolution::default().cells_across, 4] {
        for heading in [0.0, 30.0, 45.0, 90.0, 135.0] {
            for vx in [0.2, -0.2] {
                check(
                    Shape::rectangle(0.06, 0.02).unwrap(),
                    cells,
                    heading,
                    vx,
                    0.005,
                );
            }
        }
    }
}

#[test]
fn sign_from_first_principles() {
    // Sliding towards −x (ẋ < 0) with Θ̈ > 0: clockwise, n_ccw < 0.
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let state = ObjectState {
        x: 0.05,
        vx: -0.1,
        ..Default::default()
    };
    let plate = PlateState {
        theta_ddot: 100.0,
        ..Default::default()
    };
    let w = model.sliding_friction(&state, &plate).unwrap();
    assert!(w[0] > 0.0, "friction pushes +x");
    assert!(w[2] < 0.0, "turns clockwise");
}
