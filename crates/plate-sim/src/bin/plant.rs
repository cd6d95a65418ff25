//! `cargo run -p plate-sim --release --bin plant -- [--port 47800] [--bind 127.0.0.1] ...`
//!
//! The rapier scene as a plant behind the `plate-wire` protocol on UDP:
//! every `SetPoint` steps it by 1 ms (in rapier substeps of `--max-dt-us`),
//! `Reset` re-places the object, `Ping` answers; malformed datagrams are
//! rejected and counted. Ctrl-C (or `--idle-exit-s` of silence) stops it and
//! prints the counters.
//!
//! Security: `--key-file PATH` (hex, 16 to 64 bytes; the key is read from
//! the file only, never from the command line, and never printed) switches
//! to protocol version 2, every datagram authenticated. Bound to an address
//! that is not loopback, the plant refuses to start without a key unless
//! `--insecure` is given, and then warns at every start. One controller
//! session at a time; its own copy of the actuator limits (`--x-stroke-mm`
//! ...); a watchdog (`--watchdog-ms`, default 50) that brakes the plate to
//! rest when the commands stop.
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
use plate_sim::plant::PlantOptions;
use plate_sim::validation::{Representation, scene_params};
use plate_sim::{Plant, Scene, SimError};
use plate_wire::{Key, Link};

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
    /// Address to bind (loopback by default). Any other address needs
    /// `--key-file` (or `--insecure`).
    #[arg(long, default_value = "127.0.0.1")]
    bind: IpAddr,
    /// File holding the pre-shared key in hex (16 to 64 bytes): protocol
    /// version 2, every datagram authenticated. Without it, version 1.
    #[arg(long)]
    key_file: Option<std::path::PathBuf>,
    /// Allow a non-loopback `--bind` without a key (warns at every start:
    /// anyone who can reach the port can move the plate).
    #[arg(long)]
    insecure: bool,
    /// The owner's commands may stop this long before the plant brakes the
    /// plate to rest by itself (ms).
    #[arg(long, default_value_t = 50.0)]
    watchdog_ms: f64,
    /// The plant's own limit |X| (mm); set-points beyond any limit are rejected.
    #[arg(long, default_value_t = 15.0)]
    x_stroke_mm: f64,
    /// Limit |Ẋ| (m/s).
    #[arg(long, default_value_t = 0.5)]
    x_speed_m_s: f64,
    /// Limit |Ẍ| (m/s²).
    #[arg(long, default_value_t = 20.0)]
    x_accel_m_s2: f64,
    /// Limit |Θ| (deg).
    #[arg(long, default_value_t = 40.0)]
    theta_stroke_deg: f64,
    /// Limit |Θ̇| (rad/s).
    #[arg(long, default_value_t = 10.0)]
    theta_speed_rad_s: f64,
    /// Limit |Θ̈| (rad/s²).
    #[arg(long, default_value_t = 400.0)]
    theta_accel_rad_s2: f64,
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
    let link = match &a.key_file {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|source| SimError::Io {
                path: path.display().to_string(),
                source,
            })?;
            let key = Key::from_hex(&text).map_err(|e| SimError::Usage {
                message: format!("--key-file {}: {e}", path.display()),
            })?;
            Link::Keyed(key)
        }
        None => Link::Plain,
    };
    if link == Link::Plain && !a.bind.is_loopback() {
        if !a.insecure {
            return Err(SimError::Usage {
                message: format!(
                    "--bind {} is not a loopback address: give --key-file (protocol version 2, authenticated), or --insecure to serve without authentication",
                    a.bind
                ),
            });
        }
        eprintln!(
            "plant: WARNING: --insecure: serving on {} without authentication; anyone who can reach this port can move the plate",
            a.bind
        );
    }
    let limits = [
        ("--x-stroke-mm", a.x_stroke_mm, 1e-3),
        ("--x-speed-m-s", a.x_speed_m_s, 1.0),
        ("--x-accel-m-s2", a.x_accel_m_s2, 1.0),
        ("--theta-stroke-deg", a.theta_stroke_deg, 1f64.to_radians()),
        ("--theta-speed-rad-s", a.theta_speed_rad_s, 1.0),
        ("--theta-accel-rad-s2", a.theta_accel_rad_s2, 1.0),
    ];
    let mut lim = [0.0; 6];
    for (l, (name, v, unit)) in lim.iter_mut().zip(limits) {
        if !(v.is_finite() && v > 0.0) {
            return Err(SimError::InvalidParameter {
                name,
                value: v,
                allowed: "a finite limit greater than 0",
            });
        }
        *l = v * unit;
    }
    if lim[3] >= 89f64.to_radians() {
        return Err(SimError::InvalidParameter {
            name: "--theta-stroke-deg",
            value: a.theta_stroke_deg,
            allowed: "greater than 0 and below 89 deg",
        });
    }
    if !(a.watchdog_ms.is_finite() && a.watchdog_ms >= 1.0 && a.watchdog_ms <= 10_000.0) {
        return Err(SimError::InvalidParameter {
            name: "--watchdog-ms",
            value: a.watchdog_ms,
            allowed: "between 1 and 10000 ms",
        });
    }
    let version = link.version();
    let mut plant = Plant::with_options(
        scene,
        PlantOptions {
            link,
            limits: lim,
            watchdog: Duration::from_secs_f64(a.watchdog_ms * 1e-3),
            ..PlantOptions::default()
        },
    );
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
        "plant: rapier ({}) on udp://{} (plate-wire v{version}, {}; watchdog {} ms)",
        rep.label(),
        socket.local_addr().map_err(io)?,
        if version == plate_wire::VERSION {
            "unauthenticated"
        } else {
            "HMAC-SHA256 pre-shared key"
        },
        a.watchdog_ms
    );
    let idle = (a.idle_exit_s > 0.0).then(|| Duration::from_secs_f64(a.idle_exit_s));
    let counters = plate_sim::plant::serve(&socket, &mut plant, &stop, idle)?;
    println!("plant counters: {counters}");
    Ok(())
}
