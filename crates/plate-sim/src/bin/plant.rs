//! `cargo run -p plate-sim --release --bin plant -- [--port 47800] [--bind 127.0.0.1] ...`
//!
//! The rapier scene as a plant behind the `plate-wire` protocol on UDP:
//! every `SetPoint` steps it by 1 ms (in rapier substeps of `--max-dt-us`),
//! `Reset` re-places the object, `Ping` answers; malformed datagrams are
//! rejected and counted. Ctrl-C (or `--idle-exit-s` of silence) stops it and
//! prints the counters.
//!
//! Speed (criterion bench `scene_step`, 2-core machine under load): one
//! 1 ms step takes about 4 ms of wall time at the default 150 balls and
//! 125 µs substeps, 1.4 ms at `--balls 50`. The plant therefore runs slower
//! than real time; it steps once per `SetPoint`, so a controller that
//! waits for each reply (lock-step) sees exactly the simulated plant. Larger
//! substeps are faster but wrong: at 250 µs rapier's stick creep lowers the
//! apparent eq. (1) threshold by 17 % (README validation section).

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use clap::{Parser, ValueEnum};
use plate_core::{ObjectParams, PlateState, Shape};
use plate_sim::validation::{Representation, scene_params};
use plate_sim::{Plant, Scene, SimError};

/// The object's outline.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum ShapeArg {
    /// A disk of `--radius-mm`.
    Disk,
    /// A `--length-mm` × `--width-mm` rectangle, length along body x.
    Rectangle,
}

/// rapier behind the plate-wire protocol on UDP.
#[derive(Parser, Debug)]
#[command(version, about, allow_negative_numbers = true)]
struct Args {
    /// Address to bind (loopback by default: the protocol has no
    /// authentication).
    #[arg(long, default_value = "127.0.0.1")]
    bind: IpAddr,
    /// UDP port.
    #[arg(long, default_value_t = 47800)]
    port: u16,
    /// Object outline.
    #[arg(long, value_enum, default_value_t = ShapeArg::Disk)]
    shape: ShapeArg,
    /// Disk radius (mm).
    #[arg(long, default_value_t = 34.0)]
    radius_mm: f64,
    /// Rectangle length (mm).
    #[arg(long, default_value_t = 60.0)]
    length_mm: f64,
    /// Rectangle width (mm).
    #[arg(long, default_value_t = 30.0)]
    width_mm: f64,
    /// Object mass (g).
    #[arg(long, default_value_t = 48.0)]
    mass_g: f64,
    /// Friction coefficient.
    #[arg(long, default_value_t = 0.6)]
    mu: f64,
    /// Initial object x in Σm (mm) (a Reset overrides it).
    #[arg(long, default_value_t = 50.0)]
    x_mm: f64,
    /// Initial object y (mm).
    #[arg(long, default_value_t = 0.0)]
    y_mm: f64,
    /// Initial object heading (deg).
    #[arg(long, default_value_t = 0.0)]
    theta_deg: f64,
    /// Number of contact balls.
    #[arg(long, default_value_t = plate_sim::layout::DEFAULT_BALLS)]
    balls: usize,
    /// Largest rapier substep (µs).
    #[arg(long, default_value_t = 125.0)]
    max_dt_us: f64,
    /// Exit after this many seconds without a datagram (0: never).
    #[arg(long, default_value_t = 0.0)]
    idle_exit_s: f64,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("plant: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(a: Args) -> Result<(), SimError> {
    let shape = match a.shape {
        ShapeArg::Disk => Shape::disk(a.radius_mm * 1e-3)?,
        ShapeArg::Rectangle => Shape::rectangle(a.length_mm * 1e-3, a.width_mm * 1e-3)?,
    };
    let object = ObjectParams::new(shape, a.mass_g * 1e-3, a.mu)?;
    let mut rep = Representation {
        balls: a.balls,
        ..Representation::default()
    };
    rep.solver.max_dt = a.max_dt_us * 1e-6;
    if !(a.idle_exit_s.is_finite() && a.idle_exit_s >= 0.0) {
        return Err(SimError::InvalidParameter {
            name: "--idle-exit-s",
            value: a.idle_exit_s,
            allowed: "a finite number of seconds >= 0",
        });
    }
    let scene = Scene::new(
        scene_params(&object, &rep)?,
        [a.x_mm * 1e-3, a.y_mm * 1e-3, a.theta_deg.to_radians()],
        PlateState::default(),
    )?;
    let mut plant = Plant::new(scene);
    let addr = SocketAddr::new(a.bind, a.port);
    let io = |source| SimError::Io {
        path: format!("udp://{addr}"),
        source,
    };
    let socket = UdpSocket::bind(addr).map_err(io)?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        // If the handler cannot be installed, Ctrl-C still ends the process,
        // only without the counters.
        if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed)) {
            eprintln!(
                "plant: Ctrl-C handler not installed ({e}); counters print only on --idle-exit-s"
            );
        }
    }
    eprintln!(
        "plant: rapier ({}) on udp://{} (plate-wire v{})",
        rep.label(),
        socket.local_addr().map_err(io)?,
        plate_wire::VERSION
    );
    let idle = (a.idle_exit_s > 0.0).then(|| Duration::from_secs_f64(a.idle_exit_s));
    let counters = plate_sim::plant::serve(&socket, &mut plant, &stop, idle)?;
    println!("plant counters: {counters}");
    Ok(())
}
