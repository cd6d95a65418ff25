//! The writer thread: drains the loop's queue into the MCAP log and prints
//! the progress line and the notable events. Everything slow lives here.

use std::io::Write;
use std::sync::mpsc::Receiver;
use std::thread::JoinHandle;

use plate_log::{
    EventMsg, LogError, LogWriter, MeasuredMsg, ObjectPose, ObservationMsg, PlateSample,
    SetpointMsg, StatusMsg, SummaryMsg, TimingMsg, TruthMsg,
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
}

struct State {
    log: Option<LogWriter>,
    report: WriterReport,
    last_obs: ObservationMsg,
    progress: bool,
    last_print_ns: u64,
    overruns_printed: u64,
}

impl State {
    fn try_log(&mut self, f: impl FnOnce(&mut LogWriter) -> Result<(), LogError>) {
        if self.report.error.is_some() {
            return;
        }
        if let Some(w) = self.log.as_mut()
            && let Err(e) = f(w)
        {
            eprintln!("plate-ctl: ERROR writing the log: {e}; the run continues without logging");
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
        self.try_log(|w| {
            w.write(&SetpointMsg {
                tick,
                plate: PlateSample::from(r.setpoint),
                clamped: r.clamped as u64,
            })?;
            w.write(&MeasuredMsg {
                tick,
                plate: PlateSample::from(r.measured),
                stale: r.stale as u64,
            })?;
            w.write(&obs)?;
            if let Some(t) = r.truth {
                w.write(&TruthMsg {
                    tick,
                    x_m: t.state.x,
                    y_m: t.state.y,
                    theta_rad: t.state.theta,
                    vx_m_s: t.state.vx,
                    vy_m_s: t.state.vy,
                    omega_rad_s: t.state.omega,
                    contact: contact_code(t.contact),
                    normal_force_n: t.normal_force,
                })?;
            }
            w.write(&StatusMsg {
                tick,
                mode: r.status.mode,
                mode_name: r.status.mode_name.to_string(),
                fault: r.status.fault,
                fault_name: r.status.fault_name.to_string(),
                err_x_m: r.err[0],
                err_y_m: r.err[1],
                err_theta_rad: r.err[2],
                reached: r.reached as u64,
                mu_estimate: r.status.mu_estimate,
            })?;
            w.write(&TimingMsg {
                tick,
                slot: r.slot,
                wake_late_ns: r.wake_late_ns,
                compute_ns: r.compute_ns,
                missed: (r.wake_late_ns > crate::runner::MISS_NS) as u64,
                skipped_slots: r.skipped,
                dropped_total: r.dropped_total,
                plant_missed_total: r.plant_missed_total,
                plant_rejected_total: r.plant_rejected_total,
            })?;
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

/// Starts the writer thread (named `plate-log-writer`).
pub fn spawn(
    rx: Receiver<LogRecord>,
    log: Option<LogWriter>,
    progress: bool,
) -> std::io::Result<JoinHandle<WriterReport>> {
    std::thread::Builder::new()
        .name("plate-log-writer".into())
        .spawn(move || {
            let mut st = State {
                log,
                report: WriterReport::default(),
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
                        st.try_log(|w| {
                            w.write_event(&EventMsg {
                                tick,
                                level: level.into(),
                                kind: kind.into(),
                                message,
                            })
                        });
                    }
                    LogRecord::End(s) => {
                        st.try_log(|w| {
                            w.write_event(&EventMsg {
                                tick: s.tick,
                                level: "info".into(),
                                kind: "end".into(),
                                message: format!("run ended: {}", s.end_reason),
                            })?;
                            w.write(&s)
                        });
                        st.report.summary = Some(s);
                        break;
                    }
                }
            }
            let _ = std::io::stderr().flush();
            if let Some(w) = st.log.take() {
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
