//! `cargo run -p plate-sim --release --bin peer -- --shape disk:0.034 --traj sinusoid:0.008,-0.20944,5 --duration 1`
//!
//! Runs one open-loop case in the rapier scene (the scene and stepping of
//! the `validate` scenarios) and prints its trace as one JSON object on
//! stdout, for the peer benchmark (`benches/peers.py`), which defines the
//! scenarios, runs every simulator on them and computes the figures:
//!
//! ```json
//! {"simulator": "rapier", "setting": "150 balls, dt 125.0 us",
//!  "wall_s": 1.93, "t": [...], "x": [...], "y": [...], "theta": [...],
//!  "lifted": 0, "fell": false}
//! ```
//!
//! Samples are every 1 ms from t = 0 (x, y \[m\] and the unwrapped heading
//! θ \[rad\] in Σm). `wall_s` is the wall time of building the scene and
//! stepping it (not of starting the process or printing).

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use plate_core::{ObjectParams, PlateTrajectory, Shape, Sinusoid};
use plate_sim::SimError;
use plate_sim::traj::{AsymmetricPush, ConstantAcceleration};
use plate_sim::validation::{self, Case, Representation};

/// Run one case in the rapier scene and print its trace as JSON.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The object's outline: `disk:R` or `rect:L,W` \[m\] (L along the body x axis).
    #[arg(long)]
    shape: String,
    /// Object mass \[kg\].
    #[arg(long, default_value_t = 0.048)]
    mass: f64,
    /// Friction coefficient.
    #[arg(long, default_value_t = 0.6)]
    mu: f64,
    /// Start pose `x,y,theta` in Σm \[m, m, rad\], at rest on the plate.
    #[arg(long, default_value = "0.05,0,0", allow_hyphen_values = true)]
    start: String,
    /// The plate motion: `sinusoid:A,B,F` (X = A sin 2πFt \[m\],
    /// Θ = B sin 2πFt \[rad\]), `asym:A1,A2,F` (X = A1 sin ωt + A2 cos 2ωt,
    /// ω = 2πF, Θ = 0) or `tilt:B` (Θ = B held, X = 0).
    #[arg(long, allow_hyphen_values = true)]
    traj: String,
    /// Simulated time \[s\].
    #[arg(long)]
    duration: f64,
    /// Largest rapier step \[µs\] (each 1 ms is cut into ⌈1000 / this⌉ substeps).
    #[arg(long, default_value_t = 125.0)]
    dt_us: f64,
    /// Number of contact balls.
    #[arg(long, default_value_t = plate_sim::layout::DEFAULT_BALLS)]
    balls: usize,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("peer: {e}");
            ExitCode::from(2)
        }
    }
}

/// Splits `kind:a,b,...` into its kind and numbers.
fn parse_spec(what: &'static str, spec: &str) -> Result<(String, Vec<f64>), SimError> {
    let (kind, rest) = spec.split_once(':').unwrap_or((spec, ""));
    let nums = rest
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| invalid(what))?;
    Ok((kind.to_string(), nums))
}

fn invalid(name: &'static str) -> SimError {
    SimError::InvalidParameter {
        name,
        value: f64::NAN,
        allowed: "see --help for the syntax",
    }
}

fn trajectory(spec: &str) -> Result<Box<dyn PlateTrajectory>, SimError> {
    match parse_spec("traj", spec)? {
        (k, v) if k == "sinusoid" && v.len() == 3 => Ok(Box::new(Sinusoid {
            x_amplitude: v[0],
            theta_amplitude: v[1],
            frequency: v[2],
            x_phase: 0.0,
            theta_phase: 0.0,
        })),
        (k, v) if k == "asym" && v.len() == 3 => Ok(Box::new(AsymmetricPush {
            a1: v[0],
            a2: v[1],
            frequency: v[2],
        })),
        (k, v) if k == "tilt" && v.len() == 1 => Ok(Box::new(ConstantAcceleration {
            x_ddot: 0.0,
            theta: v[0],
        })),
        _ => Err(invalid("traj")),
    }
}

fn run(args: Args) -> Result<String, SimError> {
    let shape = match parse_spec("shape", &args.shape)? {
        (k, v) if k == "disk" && v.len() == 1 => Shape::disk(v[0])?,
        (k, v) if k == "rect" && v.len() == 2 => Shape::rectangle(v[0], v[1])?,
        _ => return Err(invalid("shape")),
    };
    let start = parse_spec("start", &format!("pose:{}", args.start))?.1;
    let [x, y, th] = start[..] else {
        return Err(invalid("start"));
    };
    let traj = trajectory(&args.traj)?;
    let case = Case {
        object: ObjectParams::new(shape, args.mass, args.mu)?,
        start: [x, y, th],
        velocity: [0.0; 3],
    };
    let mut rep = Representation {
        balls: args.balls,
        ..Representation::default()
    };
    rep.solver.max_dt = args.dt_us * 1e-6;
    let clock = Instant::now();
    let tr = validation::run_rapier(&case, &rep, traj.as_ref(), args.duration)?;
    let wall = clock.elapsed().as_secs_f64();
    let list = |v: &[f64]| {
        let items: Vec<String> = v
            .iter()
            .map(|f| {
                if f.is_finite() {
                    format!("{f:e}")
                } else {
                    "null".into()
                }
            })
            .collect();
        format!("[{}]", items.join(","))
    };
    Ok(format!(
        "{{\"simulator\":\"rapier\",\"setting\":\"{}\",\"wall_s\":{wall:e},\"t\":{},\"x\":{},\"y\":{},\"theta\":{},\"lifted\":{},\"fell\":{}}}",
        rep.label(),
        list(&tr.t),
        list(&tr.x),
        list(&tr.y),
        list(&tr.theta),
        tr.lifted,
        tr.fell
    ))
}
