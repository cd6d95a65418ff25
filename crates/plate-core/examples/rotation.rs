//! The paper's rotation experiment on the model (Sec. VI-B, Fig. 17):
//! X = 8 sin 10πt mm, Θ = −12 sin 10πt deg, the 48 g, r = 34 mm disk with
//! μ = 0.6, from rest at (50, 0) mm. Prints the turning rate and the drift,
//! their convergence in step and patch resolution, and the rate's
//! sensitivity to μ.
//!
//! Run: `cargo run --release -p plate-core --example rotation`.

use plate_core::simulate::rollout;
use plate_core::{ContactStatus, Model, ModelParams, ObjectState, PatchResolution, Sinusoid};

struct Outcome {
    rate_deg_s: f64,
    end_mm: (f64, f64),
    slip_fraction: f64,
}

fn run(params: ModelParams, h: f64) -> Result<Outcome, plate_core::PlateError> {
    let traj = Sinusoid::new(0.008, (-12.0f64).to_radians(), 5.0, 0.0, 0.0)?;
    let mut model = Model::new(params)?;
    let steps = (2.0 / h).round() as usize;
    let r = rollout(
        &mut model,
        &traj,
        ObjectState::at_rest(0.05, 0.0, 0.0),
        h,
        steps,
    )?;
    // Eight whole 5 Hz cycles after the start-up transient.
    let i0 = (0.4 / h).round() as usize;
    let last = r.object[steps];
    Ok(Outcome {
        rate_deg_s: (last.theta - r.object[i0].theta).to_degrees() / 1.6,
        end_mm: (last.x * 1e3, last.y * 1e3),
        slip_fraction: r
            .status
            .iter()
            .filter(|s| **s == ContactStatus::Slip)
            .count() as f64
            / steps as f64,
    })
}

fn main() -> Result<(), plate_core::PlateError> {
    let base = run(ModelParams::paper_disk(), 1e-3)?;
    println!("rotation experiment, 2 s from (50, 0) mm:");
    println!(
        "  rate {:+.2} deg/s ({}), paper: about 27 deg/s counter-clockwise",
        base.rate_deg_s,
        if base.rate_deg_s > 0.0 {
            "counter-clockwise"
        } else {
            "clockwise"
        }
    );
    println!(
        "  drift: ends at ({:.2}, {:.2}) mm; slipping {:.0} % of the steps",
        base.end_mm.0,
        base.end_mm.1,
        100.0 * base.slip_fraction
    );
    println!("convergence:");
    let half = run(ModelParams::paper_disk(), 5e-4)?;
    let mut fine = ModelParams::paper_disk();
    fine.resolution = PatchResolution {
        cells_across: 2 * PatchResolution::default().cells_across,
    };
    let fine = run(fine, 1e-3)?;
    for (label, o) in [("h = 0.5 ms", &half), ("2x patch resolution", &fine)] {
        println!(
            "  {label:<20} {:+.2} deg/s ({:+.2} %)",
            o.rate_deg_s,
            100.0 * (o.rate_deg_s - base.rate_deg_s) / base.rate_deg_s
        );
    }
    println!("sensitivity to mu:");
    for mu in [0.5, 0.55, 0.6, 0.65, 0.7] {
        let mut p = ModelParams::paper_disk();
        p.object.mu = mu;
        println!("  mu = {mu:.2}: {:+.2} deg/s", run(p, 1e-3)?.rate_deg_s);
    }
    Ok(())
}
