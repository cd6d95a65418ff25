//! How the paper's rotation experiment depends on the patch resolution, for
//! the disk, a 60 × 30 mm rectangle and an 80 × 4 mm stick along x_m, and
//! what a step costs. `cells_across` is the resolution scale n (the patch
//! has n cells across its largest extent and at least n/2 across its
//! smallest width); the default is 8.
//!
//! Run: `cargo run --release -p plate-core --example resolution_study`.

use std::time::Instant;

use plate_core::simulate::rollout;
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, PatchResolution, Shape, Sinusoid};

fn main() -> Result<(), plate_core::PlateError> {
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0)?;
    let shapes = [
        ("disk r 34 mm", Shape::disk(0.034)?),
        ("rectangle 60 x 30 mm", Shape::rectangle(0.06, 0.03)?),
        ("stick 80 x 4 mm", Shape::rectangle(0.08, 0.004)?),
    ];
    for (name, shape) in shapes {
        println!("{name}:");
        for n in [4u32, 6, 8, 12, 16, 24, 48] {
            let mut p = ModelParams::with_object(ObjectParams::new(shape.clone(), 0.048, 0.6)?);
            p.resolution = PatchResolution { cells_across: n };
            let mut model = Model::new(p)?;
            let cells = model.patch().len();
            let start = Instant::now();
            let r = rollout(
                &mut model,
                &traj,
                ObjectState::at_rest(0.05, 0.0, 0.0),
                1e-3,
                2000,
            )?;
            let us = start.elapsed().as_secs_f64() / 2000.0 * 1e6;
            let rate = (r.object[2000].theta - r.object[400].theta).to_degrees() / 1.6;
            println!("  cells_across {n:>2} ({cells:>4} cells): {rate:+.4} deg/s, {us:.2} us/step");
        }
    }
    Ok(())
}
