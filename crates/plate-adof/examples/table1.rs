//! Computes the paper's Table I from the model and prints it as markdown,
//! with the evidence behind each cell, two side studies that explain where
//! it differs from the paper, and the (Θ_X, Θ_Y) plate in closed loop
//! against the (X, Θ) plate.
//!
//! Run: `cargo run -p plate-adof --release --example table1`
//! (about 15 s on one core).

use std::process::ExitCode;
use std::time::Instant;

use plate_adof::{
    Dof, PlateMount, SweepConfig, TableI, TiltController, TiltParams, run_tilt_closed_loop,
};
use plate_core::control::{
    Controller, ControllerParams, Goal, RunOptions, Sensor, SensorParams, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectParams, ObjectState, Shape};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("table1: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let params = ModelParams::paper_disk();
    let mount = PlateMount::at_centre(&params.plate);
    let cfg = SweepConfig::standard();
    let t0 = Instant::now();
    // a spinner on a terminal (stderr) while the sweep runs; nothing elsewhere
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.set_message("sweeping the 15 pairs of active DOFs (about 2,500 runs)...");
    spinner.enable_steady_tick(std::time::Duration::from_millis(120));
    let table = TableI::compute(&params, &mount, &cfg);
    spinner.finish_and_clear();
    let table = table?;
    println!("# Table I computed from the model\n");
    println!(
        "Paper's disk (48 g, r = 34 mm, mu = 0.6), rotations about the plate centre, start at rest at ({:.0} mm, {:.0} mm, 0 deg). \
         Velocities are mean object velocities relative to the plate over whole periods; \
         ○ = both signs at >= {:.0} mm/s (θ: at the rim); decoupled = moved >= {:.0} mm with the other DOFs within {:.0} % of that; \
         coupling = the smallest such ratio found per sign.\n",
        cfg.start[0] * 1e3,
        cfg.start[1] * 1e3,
        cfg.thresholds.velocity * 1e3,
        cfg.thresholds.min_travel * 1e3,
        cfg.thresholds.coupling * 100.0
    );
    println!("{}", table.to_markdown());
    println!(
        "{} runs simulated in {:.1} s.\n",
        table.simulated_runs,
        t0.elapsed().as_secs_f64()
    );

    // (d) and (f): the disk's mirror symmetry. A rectangle at 30° has none
    // about the tilt direction and turns on a single tilt DOF; at 0° it does
    // not.
    println!("## Why (d) and (f) differ from the paper: the object's mirror symmetry\n");
    let rect = ModelParams::with_object(ObjectParams::new(
        Shape::rectangle(0.06, 0.03)?,
        0.048,
        0.6,
    )?);
    let pairs = [[Dof::X, Dof::ThetaY], [Dof::Z, Dof::ThetaX]];
    for deg in [0.0f64, 30.0] {
        let mut c = cfg.clone();
        c.start[2] = deg.to_radians();
        let t = TableI::compute_pairs(&rect, &PlateMount::at_centre(&rect.plate), &c, &pairs)?;
        println!("60 mm x 30 mm rectangle at {deg:.0} deg:\n");
        println!("{}\n", rows_only(&t.to_markdown()));
    }

    // Θ_Z at its own axis: the object spins in place there.
    println!("## Θ_Z with the object on its axis (the plate centre)\n");
    println!(
        "On the axis Θ_Z spins the object in place (θ decoupled), so (X, Θ_Z) and (Θ_X, Θ_Z) have two decoupled DOFs there; \
         \"towards the axis\" is void at the axis itself (hence × in that column). Off the axis (the table above) the spin drags the object round.\n"
    );
    let mut c = cfg.clone();
    c.start = [mount.pivot[0], mount.pivot[1], 0.0];
    let t = TableI::compute_pairs(
        &params,
        &mount,
        &c,
        &[
            [Dof::X, Dof::ThetaZ],
            [Dof::ThetaX, Dof::ThetaZ],
            [Dof::Z, Dof::ThetaZ],
        ],
    )?;
    println!("{}\n", rows_only(&t.to_markdown()));

    // Beyond the paper: the (Θ_X, Θ_Y) plate in closed loop.
    println!("## Beyond the paper: the (Θ_X, Θ_Y) plate in closed loop\n");
    let start = ObjectState::at_rest(0.03, -0.02, 0.0);
    let goal = Goal::from_mm_deg(70.0, 20.0, 120.0);
    let mut model = Model::new(params.clone())?;
    let mut tilt = TiltController::new(TiltParams::for_model(&params))?;
    tilt.set_goal(goal)?;
    let mut sensor = Sensor::new(SensorParams::default())?;
    let r = run_tilt_closed_loop(&mut model, &mut tilt, &mut sensor, start, 12_000, false)?;
    let mut model = Model::new(params.clone())?;
    let mut cp = ControllerParams::for_model(&params);
    cp.tolerance.position = 2e-3;
    cp.tolerance.angle = 3f64.to_radians();
    let mut xt = Controller::new(cp)?;
    xt.set_goal(goal)?;
    let mut sensor = Sensor::new(SensorParams::default())?;
    let opts = RunOptions {
        max_ticks: 12_000,
        record: false,
        ..RunOptions::default()
    };
    let x = run_closed_loop(&mut model, &mut xt, &mut sensor, start, &opts)?;
    let secs = |t: Option<u64>| match t {
        Some(k) => format!("{:.2} s", k as f64 * 1e-3),
        None => String::from("not within 12 s"),
    };
    let fin = |o: &ObjectState| {
        format!(
            "({:.1} mm, {:.1} mm, {:.1} deg)",
            o.x * 1e3,
            o.y * 1e3,
            o.theta.to_degrees()
        )
    };
    println!(
        "(30 mm, -20 mm, 0 deg) -> (70 mm, 20 mm, 120 deg), inside ±2 mm, ±3 deg to the end of a 12 s run, default vision (0.2 mm, 0.3 deg noise, 1 ms latency):\n"
    );
    println!("| plate | controller | settled at | final pose |");
    println!("|---|---|---|---|");
    println!(
        "| (Θ_X, Θ_Y) | plate_adof::TiltController (centre, wobble, Θ_Y then Θ_X pulses; {} x, {} y pulses, {} wobble(s)) | {} | {} |",
        r.progress.cycles[0],
        r.progress.cycles[1],
        r.progress.cycles[2],
        secs(r.settled_tick),
        fin(&r.final_object)
    );
    println!(
        "| (X, Θ) | control::Controller (Fig. 9: rotate, x, y) | {} | {} |",
        secs(x.settled_tick),
        fin(&x.final_object)
    );
    println!("\ntotal {:.1} s", t0.elapsed().as_secs_f64());
    Ok(())
}

/// The per-pair table of [`TableI::to_markdown`] (drops the single-ADOF
/// table and the pattern summary).
fn rows_only(md: &str) -> String {
    md.split("\n\n")
        .find(|t| t.starts_with("| Fig. 6 | ADOFs"))
        .unwrap_or(md)
        .to_string()
}
