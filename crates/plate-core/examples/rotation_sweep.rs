//! Where the predictive controller's rotation burst comes from: a sweep of
//! windowed X and Θ sinusoids (frequency, X amplitude, Θ amplitude, Θ's
//! phase lag) turning the paper's disk from rest at x = 50 mm, inside the
//! default actuator limits. For each floor on the least contact pressure
//! (relative to its mean at rest) it prints the fastest bursts, with their
//! drift.
//!
//! Run: `cargo run --release -p plate-core --example rotation_sweep -- [Y_MM] [ccw|cw]`
//! (the disk's y offset from the bar axis, default 0; the turn's direction,
//! default ccw).

use plate_core::control::ActuatorLimits;
use plate_core::control::profile::BurstProfile;
use plate_core::{ContactStatus, Model, ModelParams, ObjectState, PlateState};

/// One burst and what it did.
struct Row {
    rate_deg_s: f64,
    frequency: f64,
    x_mm: f64,
    theta_deg: f64,
    phase: f64,
    support: f64,
    drift_mm: [f64; 2],
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let y0_mm: f64 = match args.get(1).map(|a| a.parse()) {
        None => 0.0,
        Some(Ok(v)) if (-15.0..=15.0).contains(&v) => v,
        Some(_) => {
            eprintln!(
                "error: Y_MM must be a number in [-15, 15] (the disk's offset from the bar axis)"
            );
            std::process::exit(2);
        }
    };
    let dir = match args.get(2).map(String::as_str) {
        None | Some("ccw") => 1.0,
        Some("cw") => -1.0,
        Some(other) => {
            eprintln!("error: direction must be ccw or cw, not {other:?}");
            std::process::exit(2);
        }
    };
    let mut model = Model::new(ModelParams::paper_disk()).unwrap();
    let mass = model.mass_properties();
    let mean_pressure = mass.mass * ModelParams::paper_disk().gravity / mass.area;
    let limits = ActuatorLimits::default();
    let dt = 1e-3;
    let flat_periods = 6.0;
    let mut rows = Vec::new();
    for f in [3.0, 4.0, 5.0, 6.0, 7.0] {
        for x_mm in [8.0, 10.0, 12.0, 13.0, 14.0, 15.0] {
            for theta_deg in [6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 24.0] {
                for phase in [-1.6, -1.2, -0.8, -0.4, 0.0, 0.4] {
                    let w = 2.0 * std::f64::consts::PI * f;
                    let (xa, ta) = (x_mm * 1e-3, f64::to_radians(theta_deg));
                    // the sinusoids' peaks inside 95 % of the limits
                    if w * xa > 0.95 * limits.x.speed
                        || w * w * xa > 0.95 * limits.x.accel
                        || xa > limits.x.stroke
                        || w * ta > 0.95 * limits.theta.speed
                        || w * w * ta > 0.95 * limits.theta.accel
                    {
                        continue;
                    }
                    let x = BurstProfile {
                        amplitude: xa,
                        frequency: f,
                        phase: 0.0,
                        ramp: 0.5 / f,
                        flat: flat_periods / f,
                    };
                    let th = BurstProfile {
                        amplitude: -dir * ta,
                        phase,
                        ..x
                    };
                    let n = (x.duration() / dt).round() as u64;
                    let mut s = ObjectState::at_rest(0.05, y0_mm * 1e-3, 0.0);
                    model.reset();
                    let mut support = f64::INFINITY;
                    let mut on_plate = true;
                    for k in 1..=n {
                        let t = k as f64 * dt;
                        let (a, b) = (x.eval(t), th.eval(t));
                        let plate = PlateState {
                            x: a.p,
                            x_dot: a.v,
                            x_ddot: a.a,
                            theta: b.p,
                            theta_dot: b.v,
                            theta_ddot: b.a,
                        };
                        match model.step(&mut s, &plate, dt) {
                            Ok(r) if r.status == ContactStatus::Fell => on_plate = false,
                            Ok(r) => {
                                let p = if r.status == ContactStatus::LiftOff {
                                    r.min_pressure.min(0.0)
                                } else {
                                    r.min_pressure
                                };
                                support = support.min(p / mean_pressure);
                            }
                            Err(_) => on_plate = false,
                        }
                    }
                    if on_plate {
                        rows.push(Row {
                            rate_deg_s: dir * s.theta.to_degrees() / x.duration(),
                            frequency: f,
                            x_mm,
                            theta_deg,
                            phase,
                            support,
                            drift_mm: [(s.x - 0.05) * 1e3, s.y * 1e3 - y0_mm],
                        });
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| b.rate_deg_s.total_cmp(&a.rate_deg_s));
    println!(
        "paper's disk at y = {y0_mm} mm, {} turn, {flat_periods} flat periods",
        if dir > 0.0 {
            "counter-clockwise"
        } else {
            "clockwise"
        }
    );
    for floor in [0.05, 0.1, 0.15, 0.2, 0.3] {
        println!("least support >= {floor}:");
        for r in rows.iter().filter(|r| r.support >= floor).take(3) {
            println!(
                "  {:6.1} deg/s  f {} Hz  X {} mm  Θ {} deg  phase {:+.1} rad  support {:.3}  drift ({:+.1}, {:+.1}) mm",
                r.rate_deg_s,
                r.frequency,
                r.x_mm,
                r.theta_deg,
                r.phase,
                r.support,
                r.drift_mm[0],
                r.drift_mm[1]
            );
        }
    }
}
