//! The commands: `run`, `inspect` and `bench-rt`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use plate_core::control::{
    ActuatorLimits, AnyController, Controller, ControllerParams, Goal, GoalController,
    PredictiveController, PredictiveTuning, Sensor, SensorParams, Tolerance,
};
use plate_core::{ModelParams, ObjectParams, PatchResolution, Shape};
use plate_log::live::ClientStats;
use plate_log::{McapSink, ObjectPose, Recorder, SceneSpec, SummaryMsg, WriterOptions};

use crate::config::{Config, ConfigError, ControllerKind, RunConfig, ShapeSpec};
use crate::control::ControlLaw;
use crate::live::LiveSpec;
use crate::plant::{BuiltinPlant, Plant, PlantError, UdpPlant};
use crate::rt;
use crate::runner::{EndReason, LoopOptions, LoopResult, Stall, run_loop};

/// Exit codes of `plate-ctl` (documented in `--help`).
pub mod exit {
    /// The run reached its goal (`run`), or the command succeeded.
    pub const OK: i32 = 0;
    /// The run ended without reaching the goal (duration ran out).
    pub const NOT_REACHED: i32 = 1;
    /// Bad command line or config file.
    pub const USAGE: i32 = 2;
    /// The plant failed or stopped answering.
    pub const PLANT: i32 = 3;
    /// The log could not be written or read.
    pub const LOG: i32 = 4;
    /// The controller faulted, or the object fell off the plate.
    pub const FAULT: i32 = 5;
    /// SIGINT ended the run (the log is complete).
    pub const SIGINT: i32 = 130;
}

/// An error that ends a command, with its exit code.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// Bad config.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Bad command-line value.
    #[error("{0}")]
    Usage(String),
    /// Model parameters rejected by plate-core.
    #[error("config rejected by the model: {0}")]
    Model(#[from] plate_core::PlateError),
    /// Controller or sensor parameters rejected by plate-core.
    #[error("config rejected by the controller: {0}")]
    Control(#[from] plate_core::control::ControlError),
    /// Plant failure.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// Log failure.
    #[error(transparent)]
    Log(#[from] plate_log::LogError),
    /// Thread failure.
    #[error("internal error: {0}")]
    Internal(String),
}

impl AppError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            AppError::Config(_)
            | AppError::Usage(_)
            | AppError::Model(_)
            | AppError::Control(_) => exit::USAGE,
            AppError::Plant(PlantError::BadSpec(_) | PlantError::Insecure { .. }) => exit::USAGE,
            AppError::Plant(_) => exit::PLANT,
            // a live address that cannot be listened on is a command-line error
            AppError::Log(plate_log::LogError::LiveBind { .. }) => exit::USAGE,
            AppError::Log(_) => exit::LOG,
            AppError::Internal(_) => exit::FAULT,
        }
    }
}

/// Options of `run` beyond the config file.
#[derive(Debug, Clone, PartialEq)]
pub struct RunArgs {
    /// The config file.
    pub config: PathBuf,
    /// The log file (none: no log).
    pub log: Option<PathBuf>,
    /// As fast as possible.
    pub fast: bool,
    /// `builtin` or `udp://HOST:PORT`.
    pub plant: String,
    /// Overrides `timing.duration_s`.
    pub duration_s: Option<f64>,
    /// Print the progress line.
    pub progress: bool,
    /// SCHED_FIFO priority (real time only).
    pub rt_priority: i32,
    /// Pin the loop thread to this CPU.
    pub cpu: Option<usize>,
    /// Sleep until this long before each deadline, then spin \[µs\].
    pub spin_us: u64,
    /// Keep running for the whole duration even once the goal is held (bench).
    pub no_stop_at_goal: bool,
    /// Injected stall (tests).
    pub stall: Option<(f64, f64)>,
    /// The live stream (`--live`), if any.
    pub live: Option<LiveSpec>,
}

/// What a finished run reports.
#[derive(Debug)]
pub struct RunOutcome {
    /// The loop's result.
    pub result: LoopResult,
    /// Log messages written.
    pub messages: u64,
    /// The real-time setup line.
    pub rt: String,
    /// The plant description.
    pub plant: String,
    /// The spin before each deadline \[µs\].
    pub spin_us: u64,
    /// The live stream's address and what each client got, with `--live`.
    pub live: Option<(std::net::SocketAddr, Vec<ClientStats>)>,
}

impl RunOutcome {
    /// The process exit code of this outcome.
    pub fn exit_code(&self) -> i32 {
        match self.result.end {
            EndReason::GoalReached | EndReason::Duration if self.result.summary.reached == 1 => {
                exit::OK
            }
            EndReason::GoalReached | EndReason::Duration => exit::NOT_REACHED,
            EndReason::Sigint => exit::SIGINT,
            EndReason::PlantTimeout => exit::PLANT,
            EndReason::Fault | EndReason::Fell => exit::FAULT,
        }
    }
}

fn shape(s: &ShapeSpec) -> Result<Shape, plate_core::PlateError> {
    match s {
        ShapeSpec::Disk(r) => Shape::disk(*r),
        ShapeSpec::Rectangle(l, w) => Shape::rectangle(*l, *w),
        ShapeSpec::Polygon(v) => Shape::polygon(v),
    }
}

/// Everything a run is built from, in plate-core's types.
pub struct Setup {
    /// The SI config.
    pub run: RunConfig,
    /// The model parameters.
    pub model: ModelParams,
    /// Actuator limits.
    pub limits: ActuatorLimits,
    /// Sensor parameters.
    pub sensor: SensorParams,
    /// The config text.
    pub text: String,
}

/// Loads, checks and converts a config file.
pub fn setup(path: &Path) -> Result<Setup, AppError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.display().to_string(),
        source,
    })?;
    setup_text(text, &path.display().to_string())
}

/// Checks and converts a config's text (`origin` names it in messages).
pub fn setup_text(text: String, origin: &str) -> Result<Setup, AppError> {
    let run = Config::parse(&text, origin)?.to_run()?;
    let mut object = ObjectParams::new(shape(&run.shape)?, run.mass, run.mu)?;
    if let Some(mu_static) = run.mu_static {
        object = object.with_mu_static(mu_static)?;
    }
    let object = object.with_com_height(run.com_height)?;
    let model = ModelParams {
        object,
        plate: run.plate,
        gravity: run.gravity,
        resolution: run
            .cells_across
            .map(|c| PatchResolution { cells_across: c })
            .unwrap_or_default(),
        ..ModelParams::paper_disk()
    };
    model.validate()?;
    let limits = run.limits;
    limits.validate()?;
    let sensor = SensorParams {
        rate_hz: run.sensor_rate_hz,
        latency: run.sensor_latency,
        sigma_position: run.noise_xy,
        sigma_angle: run.noise_theta,
        dropout_probability: run.dropout,
        seed: run.seed,
        dt: crate::plant::DT,
    };
    sensor.validate()?;
    Ok(Setup {
        run,
        model,
        limits,
        sensor,
        text,
    })
}

/// The link to an external plant: version 2 with the key of
/// `link.key_file` (relative to the config's directory), else version 1.
pub fn link(s: &Setup, config: &Path) -> Result<plate_wire::Link, AppError> {
    let Some(k) = &s.run.key_file else {
        return Ok(plate_wire::Link::Plain);
    };
    let path = config.parent().unwrap_or(Path::new(".")).join(k);
    let key = crate::plant::read_key_file(&path).map_err(|e| ConfigError::Value {
        key: "link.key_file".into(),
        value: format!("{k:?}"),
        allowed: format!("a readable file holding the key in hex ({e})"),
    })?;
    Ok(plate_wire::Link::Keyed(key))
}

/// Builds the controller for a setup and gives it the goal.
pub fn controller(s: &Setup) -> Result<Box<dyn ControlLaw>, AppError> {
    let mut p = ControllerParams::for_model(&s.model);
    p.limits = s.limits;
    p.tolerance = Tolerance {
        position: s.run.ctl_tol_position,
        angle: s.run.ctl_tol_angle,
    };
    let mut c = match s.run.controller {
        ControllerKind::Paper => AnyController::Paper(Controller::new(p)?),
        ControllerKind::Predictive {
            steps_per_tick,
            mu_band_initial,
        } => {
            // the predictive segments use more of the stroke: the fault law
            // brakes at 0.9 of the limits
            p.tuning.fault_decel_fraction = 0.9;
            let t = PredictiveTuning {
                steps_per_tick,
                ..PredictiveTuning::default()
            }
            .with_mu_band_initial(mu_band_initial);
            AnyController::Predictive(PredictiveController::new(&s.model, p, t)?)
        }
    };
    let [x, y, theta] = s.run.goal;
    c.set_goal(Goal { x, y, theta })
        .map_err(|e| ConfigError::Value {
            key: "goal".into(),
            value: format!(
                "(x_mm = {}, y_mm = {}, theta_deg = {})",
                x * 1e3,
                y * 1e3,
                theta.to_degrees()
            ),
            allowed: format!("a goal the controller accepts: {e}"),
        })?;
    Ok(Box::new(c))
}

/// `plate-ctl run`.
pub fn run(args: &RunArgs, stop: Arc<AtomicBool>) -> Result<RunOutcome, AppError> {
    let s = setup(&args.config)?;
    let duration = match args.duration_s {
        Some(d) if !(d.is_finite() && d > 0.0 && d <= 86_400.0) => {
            return Err(AppError::Usage(format!(
                "--duration-s {d} is not allowed; allowed: greater than 0 and at most 86400 s"
            )));
        }
        Some(d) => d,
        None => s.run.duration,
    };
    let stall = match args.stall {
        None => None,
        Some((at_s, ms)) => {
            if !(at_s.is_finite() && at_s >= 0.0 && ms.is_finite() && ms > 0.0 && ms <= 10_000.0) {
                return Err(AppError::Usage(format!(
                    "--inject-stall-at-s {at_s} --inject-stall-ms {ms}: need a time >= 0 s and a stall in (0, 10000] ms"
                )));
            }
            Some(Stall {
                tick: (at_s * 1000.0).round() as u64,
                ns: (ms * 1e6) as u64,
            })
        }
    };
    let mut plant: Box<dyn Plant> = match args.plant.as_str() {
        "builtin" => Box::new(BuiltinPlant::new(s.model.clone())?),
        p if p.starts_with("udp://") => Box::new(UdpPlant::connect(p, link(&s, &args.config)?)?),
        p => return Err(PlantError::BadSpec(p.into()).into()),
    };
    let mut ctl = controller(&s)?;
    let mut sensor = Sensor::new(s.sensor)?;
    let opts = LoopOptions {
        fast: args.fast,
        max_ticks: (duration * 1000.0).round() as u64,
        hold_ticks: if args.no_stop_at_goal {
            u64::MAX
        } else {
            ((s.run.hold * 1000.0).round() as u64).max(1)
        },
        plant_timeout_ns: if args.fast {
            (s.run.fast_plant_timeout * 1e9) as u64
        } else {
            (s.run.plant_timeout * 1e9) as u64
        },
        reply_wait: Duration::from_secs_f64(s.run.reply_wait),
        spin_ns: args.spin_us * 1000,
        stall,
        limits: s.limits,
        goal: s.run.goal,
        tol_position: s.run.tol_position,
        tol_angle: s.run.tol_angle,
    };

    let scene = SceneSpec {
        plate: {
            let p = s.run.plate;
            [p.x_min, p.x_max, p.y_min, p.y_max]
        },
        outline: s.model.object.shape.outline(),
        goal: ObjectPose {
            x: s.run.goal[0],
            y: s.run.goal[1],
            theta: s.run.goal[2],
        },
        height: SceneSpec::height_for_com(s.run.com_height),
    };
    let recorder = Recorder::new(WriterOptions::default(), scene)?;
    // Started before the log is created (a bad address leaves no file behind)
    // and before the loop thread turns real-time (the server's thread keeps
    // the normal scheduling policy).
    let live = match &args.live {
        None => None,
        Some(spec) => Some(crate::live::start(
            spec,
            &format!("plate-ctl-{}-{}", std::process::id(), started_utc_unix_s()),
        )?),
    };
    let live_addr = live.as_ref().map(|l| l.local_addr());
    let log = match &args.log {
        None => None,
        Some(path) => {
            if let Some(dir) = path.parent()
                && !dir.as_os_str().is_empty()
            {
                std::fs::create_dir_all(dir).map_err(|source| plate_log::LogError::Create {
                    path: dir.display().to_string(),
                    source,
                })?;
            }
            let mut meta = BTreeMap::new();
            meta.insert("config_toml".into(), s.text.clone());
            meta.insert("config_path".into(), args.config.display().to_string());
            meta.insert("plant".into(), plant.describe());
            meta.insert("fast".into(), args.fast.to_string());
            meta.insert("version".into(), env!("CARGO_PKG_VERSION").into());
            meta.insert(
                "started_utc_unix_s".into(),
                started_utc_unix_s().to_string(),
            );
            Some(McapSink::create(path, *recorder.options(), &meta)?)
        }
    };

    let (tx, rx) = std::sync::mpsc::sync_channel(s.run.log_queue);
    let writer = crate::logthread::spawn(rx, s.run.goal, recorder, log, live, args.progress)
        .map_err(|e| AppError::Internal(format!("cannot start the log writer thread: {e}")))?;

    let rt_line = if args.fast {
        "fast mode: no real-time scheduling, no sleeping".to_string()
    } else {
        let st = rt::setup_realtime(args.rt_priority, args.cpu);
        st.describe()
    };
    eprintln!(
        "plate-ctl: plant {}; {}; {}",
        plant.describe(),
        if args.fast {
            "as fast as possible"
        } else {
            "real time 1 kHz"
        },
        rt_line
    );
    let result = run_loop(
        plant.as_mut(),
        ctl.as_mut(),
        &mut sensor,
        s.run.start,
        &opts,
        &tx,
        &stop,
    );
    if !args.fast {
        rt::leave_realtime();
    }
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            drop(tx);
            let _ = writer.join();
            return Err(e.into());
        }
    };
    let _ = tx.send(crate::runner::LogRecord::End(result.summary.clone()));
    drop(tx);
    let report = writer
        .join()
        .map_err(|_| AppError::Internal("the log writer thread panicked".into()))?;
    if let Some(e) = report.error {
        return Err(e.into());
    }
    Ok(RunOutcome {
        result,
        messages: report.messages,
        rt: rt_line,
        plant: plant.describe(),
        spin_us: args.spin_us,
        live: live_addr.map(|a| (a, report.live)),
    })
}

/// The run's start time \[s since the Unix epoch\] (the log's metadata,
/// the live stream's session id).
fn started_utc_unix_s() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0)
}

fn us(ns: u64) -> String {
    format!("{:.1} µs", ns as f64 * 1e-3)
}

/// The summary as printed at the end of `run` and by `inspect`.
pub fn format_summary(s: &SummaryMsg) -> String {
    let ticks = s.tick + 1;
    let reached = if s.reached == 1 {
        "goal REACHED".to_string()
    } else {
        "goal NOT reached".to_string()
    };
    let first = match (s.reached_time_s >= 0.0, s.settled_time_s >= 0.0) {
        (true, true) => format!(
            " (first within tolerance at t = {:.3} s, inside it from t = {:.3} s on)",
            s.reached_time_s, s.settled_time_s
        ),
        (true, false) => format!(" (first within tolerance at t = {:.3} s)", s.reached_time_s),
        _ => String::new(),
    };
    format!(
        "result: {reached}{first}; run ended: {}\n\
         time: {:.3} s simulated, {:.3} s wall, {ticks} ticks\n\
         final error: x {:+.2} mm, y {:+.2} mm, theta {:+.2} deg; lift-off ticks: {}\n\
         deadline misses (> 0.5 ms late): {} ({:.3} %), overruns: {}, skipped deadlines: {}\n\
         wake-up jitter: p50 {}, p99 {}, p99.9 {}, max {}\n\
         tick compute: p50 {}, p99 {}, p99.9 {}, max {}\n\
         planning after the set-point: p50 {}, p99 {}, p99.9 {}, max {}\n\
         log queue drops: {}; plant missed replies: {}; limiter clamps: {}",
        s.end_reason,
        s.sim_time_s,
        s.wall_time_s,
        s.final_err_x_m * 1e3,
        s.final_err_y_m * 1e3,
        s.final_err_theta_rad.to_degrees(),
        s.lift_off_ticks,
        s.misses,
        100.0 * s.misses as f64 / ticks.max(1) as f64,
        s.overruns,
        s.skipped_slots,
        us(s.jitter_p50_ns),
        us(s.jitter_p99_ns),
        us(s.jitter_p999_ns),
        us(s.jitter_max_ns),
        us(s.compute_p50_ns),
        us(s.compute_p99_ns),
        us(s.compute_p999_ns),
        us(s.compute_max_ns),
        us(s.plan_p50_ns),
        us(s.plan_p99_ns),
        us(s.plan_p999_ns),
        us(s.plan_max_ns),
        s.dropped,
        s.plant_missed_replies,
        s.clamped_ticks,
    )
}

/// `plate-ctl inspect`: a summary of a log.
pub fn inspect(path: &Path) -> Result<String, AppError> {
    let log = plate_log::read_log(path)?;
    let mut out = String::new();
    out.push_str(&format!(
        "{}: {} messages, {}\n",
        path.display(),
        log.messages,
        if log.complete {
            "complete".to_string()
        } else {
            format!(
                "INCOMPLETE (the run did not finish; read up to the last complete chunk: {})",
                log.stopped_early.as_deref().unwrap_or("no footer")
            )
        }
    ));
    if let Some(meta) = log.metadata.get(plate_log::RUN_METADATA) {
        for k in ["config_path", "plant", "fast", "version"] {
            if let Some(v) = meta.get(k) {
                out.push_str(&format!("  {k}: {v}\n"));
            }
        }
    }
    out.push_str("channels:\n");
    for (topic, ch) in &log.channels {
        let span = match (ch.time_s.first(), ch.time_s.last()) {
            (Some(a), Some(b)) => format!("t {a:.3} .. {b:.3} s"),
            _ => "-".into(),
        };
        out.push_str(&format!(
            "  {topic:<22} {:<30} {:>8} msgs  {span}\n",
            ch.schema_name,
            ch.len()
        ));
    }
    if let Some(ev) = log.channel("/events") {
        let kinds = ev.text("kind").unwrap_or_default();
        let msgs = ev.text("message").unwrap_or_default();
        let levels = ev.text("level").unwrap_or_default();
        let notable: Vec<usize> = (0..kinds.len()).filter(|&i| levels[i] != "info").collect();
        if !notable.is_empty() {
            out.push_str(&format!("warnings and errors ({}):\n", notable.len()));
            for &i in notable.iter().take(20) {
                out.push_str(&format!(
                    "  t {:.3} s [{}] {}: {}\n",
                    ev.time_s[i], levels[i], kinds[i], msgs[i]
                ));
            }
        }
    }
    match plate_log::read_messages::<SummaryMsg>(path)?.last() {
        Some(s) => {
            out.push_str("summary:\n");
            for line in format_summary(s).lines() {
                out.push_str(&format!("  {line}\n"));
            }
        }
        None => {
            if let Some(t) = log.channel("/object/true")
                && let (Some(x), Some(y)) = (t.f64("x_m"), t.f64("y_m"))
                && let Some(i) = x.len().checked_sub(1)
            {
                out.push_str(&format!(
                    "no summary (killed run?); last true pose at t {:.3} s: x {:.2} mm, y {:.2} mm\n",
                    t.time_s[i],
                    x[i] * 1e3,
                    y[i] * 1e3
                ));
            } else {
                out.push_str("no summary (killed run?)\n");
            }
        }
    }
    Ok(out)
}

/// The `bench-rt` report.
pub fn bench_report(out: &RunOutcome) -> String {
    let s = &out.result.summary;
    let ticks = s.tick + 1;
    let j = &out.result.jitter;
    let o = &out.result.sleep_overshoot;
    format!(
        "bench-rt: {ticks} ticks in {:.3} s wall ({}; spin {} µs); quantiles at 1 µs resolution (upper bin edge)\n\
         tick compute:   p50 {}  p99 {}  p99.9 {}  max {}  (mean {})\n\
         planning after the set-point: p50 {}  p99 {}  p99.9 {}  max {}\n\
         wake-up jitter: p50 {}  p99 {}  p99.9 {}  max {}  (mean {})\n\
         misses (> 0.5 ms late): {} = {:.3} % of ticks; overruns: {}; skipped deadlines: {}\n\
         log queue drops: {}{}\n\
         for reference, the clock_nanosleep return before the spin (no spin): p50 {}  p99 {}  p99.9 {}  max {}",
        s.wall_time_s,
        out.rt,
        out.spin_us,
        us(s.compute_p50_ns),
        us(s.compute_p99_ns),
        us(s.compute_p999_ns),
        us(s.compute_max_ns),
        us(out.result.compute.mean() as u64),
        us(s.plan_p50_ns),
        us(s.plan_p99_ns),
        us(s.plan_p999_ns),
        us(s.plan_max_ns),
        us(s.jitter_p50_ns),
        us(s.jitter_p99_ns),
        us(s.jitter_p999_ns),
        us(s.jitter_max_ns),
        us(j.mean() as u64),
        s.misses,
        100.0 * s.misses as f64 / ticks.max(1) as f64,
        s.overruns,
        s.skipped_slots,
        s.dropped,
        match &out.live {
            Some((addr, clients)) => format!("\n{}", crate::live::format_clients(*addr, clients)),
            None => String::new(),
        },
        us(o.quantile(0.5)),
        us(o.quantile(0.99)),
        us(o.quantile(0.999)),
        us(o.max()),
    )
}
