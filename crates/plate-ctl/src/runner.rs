//! The 1 kHz loop: absolute deadlines, one clock sample per tick, no
//! catch-up after a stall, the safety pipeline, and everything slow handed
//! to the writer thread through a bounded queue that never blocks.
//!
//! # One tick
//!
//! 1. wait for the tick's absolute deadline (sleep to `spin` before it, then
//!    spin); the wake-up is the tick's one clock sample. If it is a whole
//!    period or more late (a stall), the deadlines that passed are skipped,
//!    counted and logged: the loop continues at the next future deadline,
//!    with no burst of catch-up ticks;
//! 2. the vision sensor samples the plant's object state;
//! 3. the controller computes the set-point (or, once the loop has faulted
//!    on a silent plant, the safe stop does);
//! 4. the limiter clamps the set-point into the actuator limits;
//! 5. the plant steps and answers (external plants: within `reply_wait`,
//!    else the last measurement is held and the silence counted);
//! 6. the controller runs the planning its update left (`think`: the
//!    predictive controller's model rollouts), after the set-point is out
//!    and inside the same period; it is timed apart from the tick's compute;
//! 7. the tick's record goes to the writer with `try_send`; a full queue
//!    drops it and counts the drop (in `--fast` there is no deadline, so the
//!    loop waits for room instead and the log is always complete).
//!
//! Results do not depend on timing: the plants step once per executed tick
//! (see [`crate::plant`]), so a `--fast` run computes exactly what a
//! real-time run does.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{SyncSender, TrySendError};
use std::time::Duration;

use plate_core::control::{ActuatorLimits, Observation, Sensor};
use plate_core::math::wrap_angle;
use plate_core::{ContactStatus, PlateState};
use plate_log::SummaryMsg;

use crate::control::{ControlLaw, Status};
use crate::plant::{DT, Measurement, ObjectTruth, Plant, PlantError};
use crate::rt;
use crate::safety::{at_rest, clamp_setpoint, safe_stop};
use crate::stats::Histogram;

/// The loop's period \[ns\].
pub const PERIOD_NS: u64 = 1_000_000;
/// A tick that starts later than this after its deadline is a miss \[ns\].
pub const MISS_NS: u64 = 500_000;
/// Fault code of the loop's own fault (silent plant).
pub const FAULT_PLANT_TIMEOUT: u64 = 100;

/// An injected stall, for tests: sleep this long inside the given tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stall {
    /// The tick in which to stall.
    pub tick: u64,
    /// How long \[ns\].
    pub ns: u64,
}

/// How the loop runs.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopOptions {
    /// Run as fast as possible (no sleeping, no real-time scheduling).
    pub fast: bool,
    /// Stop after this many ticks.
    pub max_ticks: u64,
    /// Stop once the controller has reported the goal reached this many ticks in a row.
    pub hold_ticks: u64,
    /// A plant silent this long puts the loop into its safe fault state \[ns\].
    pub plant_timeout_ns: u64,
    /// Real time: how long a tick waits for the plant's reply.
    pub reply_wait: Duration,
    /// Sleep until this long before the deadline, then spin \[ns\].
    pub spin_ns: u64,
    /// Injected stall (tests only).
    pub stall: Option<Stall>,
    /// The actuator limits the limiter enforces.
    pub limits: ActuatorLimits,
    /// Goal x, y \[m\], θ \[rad\].
    pub goal: [f64; 3],
    /// Position tolerance \[m\].
    pub tol_position: f64,
    /// Heading tolerance \[rad\].
    pub tol_angle: f64,
}

/// A loop event, formatted by the writer thread (so the tick never formats).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The loop started.
    Start,
    /// A tick started a whole period or more late; deadlines were skipped.
    Overrun {
        /// Lateness \[ns\].
        late_ns: u64,
        /// Deadlines skipped.
        skipped: u64,
    },
    /// The plant did not answer a command in time (first tick of a silence).
    PlantSilent,
    /// The plant answered again after a silence.
    PlantBack {
        /// How many ticks it was silent.
        silent_ticks: u64,
    },
    /// The plant was silent for the timeout: the loop commands the safe stop.
    PlantTimeout {
        /// How long it had been silent \[ns\].
        silent_ns: u64,
    },
    /// The controller latched a fault.
    ControllerFault {
        /// Its reason.
        name: &'static str,
    },
    /// The limiter clamped a set-point (a controller bug, should not happen).
    Clamped {
        /// Components clamped.
        components: u32,
    },
    /// The plant reports that the object fell off the plate.
    Fell,
    /// The plant reports the object lifting off the plate (part of its
    /// contact lost): logged at the first such tick, all of them counted.
    LiftOff,
    /// The goal was first reached (true pose if known, else observed).
    GoalReached,
    /// SIGINT arrived.
    Sigint,
}

impl Event {
    /// (level, kind) as logged.
    pub fn level_kind(&self) -> (&'static str, &'static str) {
        match self {
            Event::Start => ("info", "start"),
            Event::Overrun { .. } => ("warn", "overrun"),
            Event::PlantSilent => ("warn", "plant_silent"),
            Event::PlantBack { .. } => ("info", "plant_back"),
            Event::PlantTimeout { .. } => ("error", "plant_timeout"),
            Event::ControllerFault { .. } => ("error", "fault"),
            Event::Clamped { .. } => ("warn", "clamped"),
            Event::Fell => ("error", "fell"),
            Event::LiftOff => ("error", "lift_off"),
            Event::GoalReached => ("info", "goal_reached"),
            Event::Sigint => ("warn", "sigint"),
        }
    }

    /// Human-readable text.
    pub fn message(&self) -> String {
        match self {
            Event::Start => "loop started".into(),
            Event::Overrun { late_ns, skipped } => format!(
                "tick started {:.3} ms late; skipped {skipped} deadline(s), continuing at the next one",
                *late_ns as f64 * 1e-6
            ),
            Event::PlantSilent => {
                "plant did not answer in time; holding its last measurement".into()
            }
            Event::PlantBack { silent_ticks } => {
                format!("plant answers again after {silent_ticks} silent tick(s)")
            }
            Event::PlantTimeout { silent_ns } => format!(
                "plant silent for {:.1} ms: controller in safe fault state, commanding the plate back to level and rest",
                *silent_ns as f64 * 1e-6
            ),
            Event::ControllerFault { name } => format!("controller fault: {name}"),
            Event::Clamped { components } => {
                format!(
                    "limiter clamped {components} set-point component(s) to the actuator limits"
                )
            }
            Event::Fell => "the object's centre of mass left the plate".into(),
            Event::LiftOff => "the object lost (part of) its contact with the plate".into(),
            Event::GoalReached => "goal reached within tolerance".into(),
            Event::Sigint => "SIGINT: ending the run".into(),
        }
    }
}

/// Everything the writer needs about one tick (plain data, no heap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickRecord {
    /// Tick index.
    pub tick: u64,
    /// Deadline slot.
    pub slot: u64,
    /// Wake-up lateness \[ns\].
    pub wake_late_ns: u64,
    /// Compute time \[ns\]: the clock sample to the plant's reply.
    pub compute_ns: u64,
    /// The controller's planning after that \[ns\].
    pub plan_ns: u64,
    /// Deadlines skipped just before this tick.
    pub skipped: u64,
    /// Records dropped so far.
    pub dropped_total: u64,
    /// Ticks so far without a fresh plant reply.
    pub plant_missed_total: u64,
    /// Plant datagrams rejected so far ([`Plant::rejected`]).
    pub plant_rejected_total: u64,
    /// The set-point (after the limiter).
    pub setpoint: PlateState,
    /// Components clamped.
    pub clamped: u32,
    /// The measurement the controller used.
    pub measured: PlateState,
    /// The measurement was held (no fresh reply).
    pub stale: bool,
    /// A fresh observation this tick.
    pub obs: Option<Observation>,
    /// The plant's object state.
    pub truth: Option<ObjectTruth>,
    /// Controller status after the update.
    pub status: Status,
    /// Goal − observed (x, y, θ wrapped).
    pub err: [f64; 3],
    /// Goal reached (within tolerance) this tick.
    pub reached: bool,
}

/// What goes through the queue.
#[derive(Debug, Clone, PartialEq)]
pub enum LogRecord {
    /// One tick.
    Tick(TickRecord),
    /// An event at a tick.
    Event(u64, Event),
    /// The end of the run (sent with a blocking send after the loop).
    End(SummaryMsg),
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndReason {
    /// The goal was held for the hold time.
    GoalReached,
    /// The duration ran out.
    Duration,
    /// SIGINT.
    Sigint,
    /// The plant stopped answering.
    PlantTimeout,
    /// The controller faulted.
    Fault,
    /// The object fell off the plate.
    Fell,
}

impl EndReason {
    /// As logged in `/summary.end_reason`.
    pub fn as_str(&self) -> &'static str {
        match self {
            EndReason::GoalReached => "goal_reached",
            EndReason::Duration => "duration",
            EndReason::Sigint => "sigint",
            EndReason::PlantTimeout => "plant_timeout",
            EndReason::Fault => "fault",
            EndReason::Fell => "fell",
        }
    }
}

/// The loop's result.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopResult {
    /// Why it ended.
    pub end: EndReason,
    /// The summary (also sent to the writer).
    pub summary: SummaryMsg,
    /// The wake-up lateness histogram.
    pub jitter: Histogram,
    /// The compute-time histogram.
    pub compute: Histogram,
    /// The planning-time histogram (after the set-point).
    pub plan: Histogram,
    /// How late `clock_nanosleep` returned after its target (deadline −
    /// spin): the wake-up jitter the loop would have without the spin.
    pub sleep_overshoot: Histogram,
}

impl PartialEq for Histogram {
    fn eq(&self, o: &Self) -> bool {
        self.count() == o.count() && self.max() == o.max()
    }
}

fn error_to(goal: &[f64; 3], x: f64, y: f64, theta: f64) -> [f64; 3] {
    [goal[0] - x, goal[1] - y, wrap_angle(goal[2] - theta)]
}

struct Sender<'a> {
    tx: &'a SyncSender<LogRecord>,
    dropped: u64,
    /// `--fast`: no deadline to keep, so wait for room instead of dropping.
    blocking: bool,
}

impl Sender<'_> {
    fn send(&mut self, r: LogRecord) {
        if self.blocking {
            if self.tx.send(r).is_err() {
                self.dropped += 1;
            }
            return;
        }
        match self.tx.try_send(r) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => self.dropped += 1,
        }
    }
}

/// Runs the loop until the goal is held, the duration runs out, SIGINT
/// (`stop`), the plant goes silent, or the controller faults.
#[allow(clippy::too_many_arguments)]
pub fn run_loop(
    plant: &mut dyn Plant,
    ctl: &mut dyn ControlLaw,
    sensor: &mut Sensor,
    start: [f64; 3],
    opts: &LoopOptions,
    tx: &SyncSender<LogRecord>,
    stop: &AtomicBool,
) -> Result<LoopResult, PlantError> {
    let mut out = Sender {
        tx,
        dropped: 0,
        blocking: opts.fast,
    };
    let mut jitter = Histogram::new();
    let mut compute = Histogram::new();
    let mut plan = Histogram::new();
    let mut sleep_overshoot = Histogram::new();
    let mut meas: Measurement = plant.reset(start)?;
    let mut meas_stale = false;

    let (mut misses, mut overruns, mut skipped_total) = (0u64, 0u64, 0u64);
    let (mut missed_replies, mut clamped_ticks, mut lift_off_ticks) = (0u64, 0u64, 0u64);
    let mut silent_ticks = 0u64;
    let mut safe = false;
    let mut done_run = 0u64;
    let mut reached_tick: Option<u64> = None;
    // the first tick of the run's last stretch inside the tolerance
    let mut inside_since: Option<u64> = None;
    let mut fault_seen = false;
    let mut last_obs: Option<Observation> = None;
    let mut last_sp = PlateState::default();
    // the estimate the controller last reported (kept through a plant timeout)
    let mut last_mu = ctl.status().mu_estimate;
    let mut last_err = error_to(&opts.goal, start[0], start[1], start[2]);
    let mut final_pose = start;
    let (mut tick, mut slot) = (0u64, 0u64);
    let wall_start = rt::now_ns();
    let t0 = wall_start + PERIOD_NS;
    out.send(LogRecord::Event(0, Event::Start));

    let end = loop {
        let deadline = t0 + slot * PERIOD_NS;
        let wake = if opts.fast {
            rt::now_ns()
        } else {
            let (t, over) = rt::wait_until(deadline, opts.spin_ns);
            if let Some(o) = over {
                sleep_overshoot.record(o);
            }
            t
        };
        let late = if opts.fast { 0 } else { wake - deadline };
        let mut skipped = 0;
        if late >= PERIOD_NS {
            skipped = late / PERIOD_NS;
            slot += skipped;
            skipped_total += skipped;
            overruns += 1;
            out.send(LogRecord::Event(
                tick,
                Event::Overrun {
                    late_ns: late,
                    skipped,
                },
            ));
        }
        jitter.record(late);
        if late > MISS_NS {
            misses += 1;
        }
        if stop.load(Ordering::Relaxed) {
            out.send(LogRecord::Event(tick, Event::Sigint));
            break EndReason::Sigint;
        }
        if tick >= opts.max_ticks {
            break EndReason::Duration;
        }

        // Sense. A missed reply leaves no measurement of the last tick: the
        // controller is given the state it commanded (what the plant was told
        // to reach), so its tracking check waits for the next fresh reply
        // instead of comparing a stale one; a plant silent for longer than
        // the plant timeout faults the loop anyway.
        let used_plate = if meas_stale { last_sp } else { meas.plate };
        let used_stale = meas_stale;
        let truth = meas.object;
        let obs = truth.and_then(|t| sensor.sample(tick, &t.state));
        if obs.is_some() {
            last_obs = obs;
        }
        if let Some(t) = truth {
            final_pose = [t.state.x, t.state.y, t.state.theta];
            if t.contact == Some(ContactStatus::LiftOff) {
                if lift_off_ticks == 0 {
                    out.send(LogRecord::Event(tick, Event::LiftOff));
                }
                lift_off_ticks += 1;
            }
            if t.fell {
                // The centre of mass left the plate: nothing left to control.
                out.send(LogRecord::Event(tick, Event::Fell));
                break EndReason::Fell;
            }
        } else if let Some(o) = last_obs {
            final_pose = [o.x, o.y, o.theta];
        }

        // Control.
        let (mut sp, status) = if safe {
            (
                safe_stop(&last_sp, &opts.limits, DT),
                Status {
                    mode: FAULT_PLANT_TIMEOUT,
                    mode_name: "fault",
                    fault: FAULT_PLANT_TIMEOUT,
                    fault_name: "plant_timeout",
                    done: false,
                    mu_estimate: last_mu,
                },
            )
        } else {
            let sp = ctl.update(obs.as_ref(), &used_plate, tick);
            let st = ctl.status();
            last_mu = st.mu_estimate;
            (sp, st)
        };
        let clamped = clamp_setpoint(&mut sp, &opts.limits);
        if clamped > 0 {
            if clamped_ticks == 0 {
                out.send(LogRecord::Event(
                    tick,
                    Event::Clamped {
                        components: clamped,
                    },
                ));
            }
            clamped_ticks += 1;
        }
        if status.fault != 0 && !fault_seen && !safe {
            fault_seen = true;
            out.send(LogRecord::Event(
                tick,
                Event::ControllerFault {
                    name: status.fault_name,
                },
            ));
        }
        if let Some(o) = last_obs {
            last_err = error_to(&opts.goal, o.x, o.y, o.theta);
        }
        let e_true = error_to(&opts.goal, final_pose[0], final_pose[1], final_pose[2]);
        let reached = e_true[0].abs() <= opts.tol_position
            && e_true[1].abs() <= opts.tol_position
            && e_true[2].abs() <= opts.tol_angle;
        if reached && reached_tick.is_none() {
            reached_tick = Some(tick);
            out.send(LogRecord::Event(tick, Event::GoalReached));
        }
        inside_since = if reached {
            inside_since.or(Some(tick))
        } else {
            None
        };

        // Plant.
        // --fast waits for a lockstep plant up to the whole timeout; once the
        // loop has faulted on a silent plant, only the short real-time wait
        // (the safe stop must not take a timeout per tick).
        let wait = if opts.fast && !safe {
            Duration::from_nanos(opts.plant_timeout_ns)
        } else {
            opts.reply_wait
        };
        let reply = plant.apply(tick, &sp, wait)?;
        meas_stale = reply.is_none();
        match reply {
            Some(m) => {
                if silent_ticks > 0 {
                    out.send(LogRecord::Event(tick, Event::PlantBack { silent_ticks }));
                }
                silent_ticks = 0;
                meas = m;
            }
            None => {
                if silent_ticks == 0 {
                    out.send(LogRecord::Event(tick, Event::PlantSilent));
                }
                silent_ticks += 1;
                missed_replies += 1;
                let silent_ns = if opts.fast {
                    silent_ticks * opts.plant_timeout_ns
                } else {
                    silent_ticks * PERIOD_NS
                };
                if !safe && silent_ns >= opts.plant_timeout_ns {
                    safe = true;
                    out.send(LogRecord::Event(tick, Event::PlantTimeout { silent_ns }));
                }
            }
        }

        if let Some(s) = opts.stall
            && s.tick == tick
        {
            std::thread::sleep(Duration::from_nanos(s.ns));
        }
        let done_ns = rt::now_ns();
        let compute_ns = done_ns.saturating_sub(wake);
        compute.record(compute_ns);
        // the set-point is out: now the planning it left, before the next
        // deadline (same bits as running it inside the next update)
        if !safe {
            ctl.think();
        }
        let plan_ns = rt::now_ns().saturating_sub(done_ns);
        plan.record(plan_ns);

        out.send(LogRecord::Tick(TickRecord {
            tick,
            slot,
            wake_late_ns: late,
            compute_ns,
            plan_ns,
            skipped,
            dropped_total: out.dropped,
            plant_missed_total: missed_replies,
            plant_rejected_total: plant.rejected(),
            setpoint: sp,
            clamped,
            measured: used_plate,
            stale: used_stale,
            obs,
            truth,
            status,
            err: last_err,
            reached,
        }));

        last_sp = sp;
        tick += 1;
        slot += 1;

        done_run = if status.done { done_run + 1 } else { 0 };
        if done_run >= opts.hold_ticks.max(1) && status.done {
            break EndReason::GoalReached;
        }
        if safe && at_rest(&sp) {
            break EndReason::PlantTimeout;
        }
        if status.fault != 0 && at_rest(&sp) {
            break EndReason::Fault;
        }
    };

    let wall = rt::now_ns() - wall_start;
    let e = error_to(&opts.goal, final_pose[0], final_pose[1], final_pose[2]);
    let reached = e[0].abs() <= opts.tol_position
        && e[1].abs() <= opts.tol_position
        && e[2].abs() <= opts.tol_angle;
    let summary = SummaryMsg {
        tick: tick.saturating_sub(1),
        reached: reached as u64,
        end_reason: end.as_str().to_string(),
        sim_time_s: tick as f64 / 1000.0,
        wall_time_s: wall as f64 * 1e-9,
        reached_time_s: reached_tick.map_or(-1.0, |t| t as f64 / 1000.0),
        settled_time_s: inside_since
            .filter(|_| reached)
            .map_or(-1.0, |t| t as f64 / 1000.0),
        final_err_x_m: e[0],
        final_err_y_m: e[1],
        final_err_theta_rad: e[2],
        misses,
        overruns,
        skipped_slots: skipped_total,
        jitter_p50_ns: jitter.quantile(0.5),
        jitter_p99_ns: jitter.quantile(0.99),
        jitter_p999_ns: jitter.quantile(0.999),
        jitter_max_ns: jitter.max(),
        compute_p50_ns: compute.quantile(0.5),
        compute_p99_ns: compute.quantile(0.99),
        compute_p999_ns: compute.quantile(0.999),
        compute_max_ns: compute.max(),
        plan_p50_ns: plan.quantile(0.5),
        plan_p99_ns: plan.quantile(0.99),
        plan_p999_ns: plan.quantile(0.999),
        plan_max_ns: plan.max(),
        dropped: out.dropped,
        plant_missed_replies: missed_replies,
        clamped_ticks,
        lift_off_ticks,
    };
    Ok(LoopResult {
        end,
        summary,
        jitter,
        compute,
        plan,
        sleep_overshoot,
    })
}
