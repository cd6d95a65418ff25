//! `plate-ctl`: the hyper plate's control binary. See `plate-ctl --help`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};
use plate_ctl::app::{self, RunArgs, exit};
use plate_ctl::live::LiveArgs;

const AFTER_HELP: &str = "\
Exit codes: 0 goal reached (run) or success; 1 run ended without reaching the goal;
2 bad command line or config; 3 the plant failed or stopped answering; 4 log error;
5 controller fault or the object fell; 130 ended by SIGINT (the log is complete).

Example:
  plate-ctl run --config configs/paper.toml --log runs/paper.mcap
  plate-ctl inspect runs/paper.mcap
  plate-ctl fit-friction runs/paper.mcap";

/// The hyper plate's control binary: runs the goal-set task at 1 kHz on a
/// plant (the built-in model or an external one over UDP) and writes an MCAP log.
#[derive(Debug, Parser)]
#[command(name = "plate-ctl", version, about, after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Debug, Subcommand)]
enum Cmd {
    /// Run the goal-set task from the config's start to its goal.
    Run {
        /// TOML config (units in key names; see configs/paper.toml).
        #[arg(long)]
        config: PathBuf,
        /// MCAP log to write (directories are created). Without it, no log.
        #[arg(long)]
        log: Option<PathBuf>,
        /// Run as fast as possible instead of at 1 kHz real time (same results, bit for bit).
        #[arg(long)]
        fast: bool,
        /// The plant: `builtin` (the plate-core model) or `udp://HOST:PORT` (plate-wire protocol).
        #[arg(long, default_value = "builtin")]
        plant: String,
        /// Longest run [s] of simulated time (overrides timing.duration_s).
        #[arg(long, allow_negative_numbers = true)]
        duration_s: Option<f64>,
        /// Do not print the progress line.
        #[arg(long)]
        quiet: bool,
        /// SCHED_FIFO priority of the loop thread (real time only; falls back with a warning).
        #[arg(long, default_value_t = 80, value_parser = clap::value_parser!(i32).range(1..=99))]
        rt_priority: i32,
        /// Pin the loop thread to this CPU.
        #[arg(long)]
        cpu: Option<usize>,
        /// Sleep until this long before each deadline, then spin [µs] (0..=900).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(0..=900))]
        spin_us: u64,
        /// Testing: stall the loop thread inside the tick at this time [s] ...
        #[arg(long, requires = "inject_stall_ms", hide = true)]
        inject_stall_at_s: Option<f64>,
        /// Testing: ... for this long [ms].
        #[arg(long, requires = "inject_stall_at_s", hide = true)]
        inject_stall_ms: Option<f64>,
        #[command(flatten)]
        live: LiveArgs,
    },
    /// Print a summary of a log written by `run` (complete or cut short).
    Inspect {
        /// The MCAP log.
        log: PathBuf,
    },
    /// Fit the friction coefficient μ (and μ_s where the data tell it) to a
    /// log written by `run`: the model of the log's config replayed under
    /// the logged plate motion against the observed poses. Exit 2 when the
    /// file cannot be read or the data cannot tell μ.
    FitFriction {
        /// The MCAP log.
        log: PathBuf,
        /// Threads for the replays.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=64))]
        threads: u64,
    },
    /// Benchmark the real-time loop: run the config's task at 1 kHz for a
    /// while (not stopping at the goal) and report tick compute time,
    /// wake-up jitter and deadline misses.
    BenchRt {
        /// How long [s].
        #[arg(long, default_value_t = 60.0)]
        seconds: f64,
        /// TOML config.
        #[arg(long, default_value = "configs/paper.toml")]
        config: PathBuf,
        /// MCAP log to write while benchmarking (the writer thread is part of the load).
        #[arg(long, default_value = "runs/bench-rt.mcap")]
        log: PathBuf,
        /// SCHED_FIFO priority of the loop thread.
        #[arg(long, default_value_t = 80, value_parser = clap::value_parser!(i32).range(1..=99))]
        rt_priority: i32,
        /// Pin the loop thread to this CPU.
        #[arg(long)]
        cpu: Option<usize>,
        /// Sleep until this long before each deadline, then spin [µs] (0..=900).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(0..=900))]
        spin_us: u64,
        #[command(flatten)]
        live: LiveArgs,
    },
}

fn install_sigint() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    if let Err(e) = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed)) {
        eprintln!(
            "plate-ctl: WARNING: cannot install the SIGINT handler ({e}); Ctrl-C will kill the run without finishing its log"
        );
    }
    stop
}

/// Reports a failed command and gives its exit code.
fn fail(e: &app::AppError) -> i32 {
    eprintln!("plate-ctl: error: {e}");
    e.exit_code()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.cmd {
        Cmd::Run {
            config,
            log,
            fast,
            plant,
            duration_s,
            quiet,
            rt_priority,
            cpu,
            spin_us,
            inject_stall_at_s,
            inject_stall_ms,
            live,
        } => {
            let live = match live.spec() {
                Ok(l) => l,
                Err(e) => return ExitCode::from(fail(&e) as u8),
            };
            let args = RunArgs {
                config,
                log: log.clone(),
                fast,
                plant,
                duration_s,
                progress: !quiet,
                rt_priority,
                cpu,
                spin_us,
                no_stop_at_goal: false,
                stall: inject_stall_at_s.zip(inject_stall_ms),
                live,
            };
            match app::run(&args, install_sigint()) {
                Ok(out) => {
                    println!("{}", app::format_summary(&out.result.summary));
                    match &log {
                        Some(p) => println!("log: {} ({} messages)", p.display(), out.messages),
                        None => println!("log: none (no --log given)"),
                    }
                    if let Some((addr, clients)) = &out.live {
                        println!("{}", plate_ctl::live::format_clients(*addr, clients));
                    }
                    if out.result.end == plate_ctl::runner::EndReason::PlantTimeout {
                        eprintln!(
                            "plate-ctl: ERROR: the plant {} stopped answering; the controller went to its safe fault state and the plate set-point was brought back to level and rest",
                            out.plant
                        );
                    }
                    out.exit_code()
                }
                Err(e) => fail(&e),
            }
        }
        Cmd::Inspect { log } => match app::inspect(&log) {
            Ok(s) => {
                print!("{s}");
                exit::OK
            }
            Err(e) => fail(&e),
        },
        Cmd::FitFriction { log, threads } => {
            match plate_ctl::fit::fit_log(&log, threads as usize) {
                Ok(s) => {
                    print!("{s}");
                    exit::OK
                }
                Err(e) => {
                    eprintln!("plate-ctl: error: {e}");
                    exit::USAGE
                }
            }
        }
        Cmd::BenchRt {
            seconds,
            config,
            log,
            rt_priority,
            cpu,
            spin_us,
            live,
        } => {
            let live = match live.spec() {
                Ok(l) => l,
                Err(e) => return ExitCode::from(fail(&e) as u8),
            };
            let args = RunArgs {
                config,
                log: Some(log),
                fast: false,
                plant: "builtin".into(),
                duration_s: Some(seconds),
                // the run's progress line, once a second, on a terminal only
                progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
                rt_priority,
                cpu,
                spin_us,
                no_stop_at_goal: true,
                stall: None,
                live,
            };
            eprintln!(
                "plate-ctl: bench-rt: {seconds} s of the 1 kHz loop (built-in plant, controller, log writer)..."
            );
            match app::run(&args, install_sigint()) {
                Ok(out) => {
                    println!("{}", app::bench_report(&out));
                    exit::OK
                }
                Err(e) => fail(&e),
            }
        }
    };
    ExitCode::from(code as u8)
}
