//! The writer thread: drains the loop's queue, encodes each record once
//! ([`Recorder`]) and hands it to the MCAP log and the live stream, and
//! prints the progress line and the notable events. Everything slow lives
//! here, never in the tick.

use std::io::Write;
use std::sync::mpsc::Receiver;
use std::thread::JoinHandle;

use plate_log::live::{ClientStats, LiveServer};
use plate_log::{
    ChannelSpec, EventMsg, LogError, McapSink, MeasuredMsg, ObjectPose, ObservationMsg,
    PlateSample, Recorder, SetpointMsg, Sink, StatusMsg, SummaryMsg, TimingMsg, TruthMsg,
};

use crate::plant::contact_code;
use crate::rt;
use crate::runner::{LogRecord, TickRecord};

/// What the writer thread reports when it ends.
#[derive(Debug, Default)]
pub struct WriterReport {
    /// Messages written to the log.
    pub messages: u64,
    /// The first log error, if writing failed (the thread keeps draining
    /// the queue so the loop never blocks, and the run reports it).
    pub error: Option<LogError>,
    /// The summary received at the end.
    pub summary: Option<SummaryMsg>,
    /// What each live client got (empty without `--live`).
    pub live: Vec<ClientStats>,
}

/// The log and the live stream, as one sink. A failing log stops being
/// written (the error is kept for the report) while the stream goes on.
struct Sinks {
    log: Option<McapSink>,
    log_error: Option<LogError>,
    live: Option<LiveServer>,
}

impl Sink for Sinks {
    fn put(&mut self, spec: &'static ChannelSpec, tick: u64, data: &[u8]) -> Result<(), LogError> {
        if self.log_error.is_none()
            && let Some(w) = self.log.as_mut()
            && let Err(e) = w.put(spec, tick, data)
        {
            eprintln!("plate-ctl: ERROR writing the log: {e}; the run continues without logging");
            self.log_error = Some(e);
        }
        if let Some(l) = self.live.as_mut()
            && let Err(e) = l.put(spec, tick, data)
        {
            eprintln!("plate-ctl: ERROR streaming live: {e}; the run continues without the stream");
            self.live = None;
        }
        Ok(())
    }
}

struct State {
    rec: Recorder,
    sinks: Sinks,
    report: WriterReport,
    goal: [f64; 3],
    last_obs: ObservationMsg,
    progress: bool,
    last_print_ns: u64,
    overruns_printed: u64,
}

impl State {
    /// Encodes and writes with `f`, unless there is nowhere left to write.
    fn try_log(&mut self, f: impl FnOnce(&mut Recorder, &mut Sinks) -> Result<(), LogError>) {
        let log_on = self.sinks.log.is_some() && self.sinks.log_error.is_none();
        if self.report.error.is_some() || !(log_on || self.sinks.live.is_some()) {
            return;
        }
        if let Err(e) = f(&mut self.rec, &mut self.sinks) {
            eprintln!("plate-ctl: ERROR encoding the log: {e}; the run continues without logging");
            self.report.error = Some(e);
        }
    }

    fn tick(&mut self, r: &TickRecord) {
        let tick = r.tick;
        if let Some(o) = r.obs {
            self.last_obs = ObservationMsg {
                tick,
                valid: 1,
                capture_tick: o.capture_tick,
                x_m: o.x,
                y_m: o.y,
                theta_rad: o.theta,
            };
        } else {
            self.last_obs.tick = tick;
            self.last_obs.valid = 0;
        }
        let obs = self.last_obs;
        let goal = self.goal;
        self.try_log(|w, k| {
            w.write(
                &SetpointMsg {
                    tick,
                    plate: PlateSample::from(r.setpoint),
                    clamped: r.clamped as u64,
                },
                k,
            )?;
            w.write(
                &MeasuredMsg {
                    tick,
                    plate: PlateSample::from(r.measured),
                    stale: r.stale as u64,
                },
                k,
            )?;
            w.write(&obs, k)?;
            if let Some(t) = r.truth {
                w.write(
                    &TruthMsg {
                        tick,
                        x_m: t.state.x,
                        y_m: t.state.y,
                        theta_rad: t.state.theta,
                        vx_m_s: t.state.vx,
                        vy_m_s: t.state.vy,
                        omega_rad_s: t.state.omega,
                        contact: contact_code(t.contact),
                        normal_force_n: t.normal_force,
                    },
                    k,
                )?;
            }
            w.write(
                &StatusMsg {
                    tick,
                    mode: r.status.mode,
                    mode_name: r.status.mode_name.to_string(),
                    fault: r.status.fault,
                    fault_name: r.status.fault_name.to_string(),
                    goal_x_m: goal[0],
                    goal_y_m: goal[1],
                    goal_theta_rad: goal[2],
                    err_x_m: r.err[0],
                    err_y_m: r.err[1],
                    err_theta_rad: r.err[2],
                    reached: r.reached as u64,
                    mu_estimate: r.status.mu_estimate,
                },
                k,
            )?;
            w.write(
                &TimingMsg {
                    tick,
                    slot: r.slot,
                    wake_late_ns: r.wake_late_ns,
                    compute_ns: r.compute_ns,
                    plan_ns: r.plan_ns,
                    missed: (r.wake_late_ns > crate::runner::MISS_NS) as u64,
                    skipped_slots: r.skipped,
                    dropped_total: r.dropped_total,
                    plant_missed_total: r.plant_missed_total,
                    plant_rejected_total: r.plant_rejected_total,
                },
                k,
            )?;
            let object = r.truth.map(|t| ObjectPose {
                x: t.state.x,
                y: t.state.y,
                theta: t.state.theta,
            });
            let observed = (obs.capture_tick > 0 || obs.valid == 1).then_some(ObjectPose {
                x: obs.x_m,
                y: obs.y_m,
                theta: obs.theta_rad,
            });
            w.write_frame(
                tick,
                (r.measured.x, r.measured.theta),
                object.or(observed),
                observed,
                k,
            )
        });
        if self.progress && tick.is_multiple_of(100) {
            let now = rt::now_ns();
            if now.saturating_sub(self.last_print_ns) >= 1_000_000_000 {
                self.last_print_ns = now;
                let pose = r.truth.map(|t| [t.state.x, t.state.y, t.state.theta]);
                let pose = pose.unwrap_or([obs.x_m, obs.y_m, obs.theta_rad]);
                eprintln!(
                    "t {:7.3} s | {:<12} | object ({:6.1} mm, {:6.1} mm, {:7.1}°) | error ({:5.1} mm, {:5.1} mm, {:6.1}°) | μ̂ {:5.3} | late {:4} µs | dropped {}",
                    tick as f64 / 1000.0,
                    r.status.mode_name,
                    pose[0] * 1e3,
                    pose[1] * 1e3,
                    pose[2].to_degrees(),
                    r.err[0] * 1e3,
                    r.err[1] * 1e3,
                    r.err[2].to_degrees(),
                    r.status.mu_estimate,
                    r.wake_late_ns / 1000,
                    r.dropped_total,
                );
            }
        }
    }
}

/// Starts the writer thread (named `plate-log-writer`). `goal` is the run's
/// goal (x, y \[m\], θ \[rad\] in Σm), logged with each status.
pub fn spawn(
    rx: Receiver<LogRecord>,
    goal: [f64; 3],
    rec: Recorder,
    log: Option<McapSink>,
    live: Option<LiveServer>,
    progress: bool,
) -> std::io::Result<JoinHandle<WriterReport>> {
    std::thread::Builder::new()
        .name("plate-log-writer".into())
        .spawn(move || {
            let mut st = State {
                rec,
                sinks: Sinks {
                    log,
                    log_error: None,
                    live,
                },
                report: WriterReport::default(),
                goal,
                last_obs: ObservationMsg::default(),
                progress,
                last_print_ns: 0,
                overruns_printed: 0,
            };
            while let Ok(rec) = rx.recv() {
                match rec {
                    LogRecord::Tick(r) => st.tick(&r),
                    LogRecord::Event(tick, ev) => {
                        let (level, kind) = ev.level_kind();
                        let message = ev.message();
                        let print = match kind {
                            "overrun" => {
                                st.overruns_printed += 1;
                                st.overruns_printed <= 5 || st.overruns_printed.is_multiple_of(100)
                            }
                            "start" | "goal_reached" => false,
                            _ => true,
                        };
                        if print {
                            eprintln!(
                                "plate-ctl: [{level}] t {:.3} s: {message}",
                                tick as f64 / 1000.0
                            );
                        }
                        st.try_log(|w, k| {
                            w.write_event(
                                &EventMsg {
                                    tick,
                                    level: level.into(),
                                    kind: kind.into(),
                                    message,
                                },
                                k,
                            )
                        });
                    }
                    LogRecord::End(s) => {
                        st.try_log(|w, k| {
                            w.write_event(
                                &EventMsg {
                                    tick: s.tick,
                                    level: "info".into(),
                                    kind: "end".into(),
                                    message: format!("run ended: {}", s.end_reason),
                                },
                                k,
                            )?;
                            w.write(&s, k)
                        });
                        st.report.summary = Some(s);
                        break;
                    }
                }
            }
            let _ = std::io::stderr().flush();
            if let Some(live) = st.sinks.live.take() {
                st.report.live = live.finish();
            }
            if st.report.error.is_none() {
                st.report.error = st.sinks.log_error.take();
            }
            if let Some(w) = st.sinks.log.take() {
                st.report.messages = w.messages();
                if st.report.error.is_none()
                    && let Err(e) = w.finish()
                {
                    st.report.error = Some(e);
                }
            }
            st.report
        })
}
