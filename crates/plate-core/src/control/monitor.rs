//! The input checks every controller runs at the top of its tick: finite,
//! plausible, well-timed measurements, or a latched fault.

use super::sensor::Observation;
use super::util::abs;
use super::{ControllerParams, FaultReason, SetPoint};
use crate::PlateState;

/// What the checks remember between ticks: the last tick and the last
/// accepted observation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct InputMonitor {
    /// The previous tick index.
    pub last_tick: Option<u64>,
    /// The last observation that passed the checks.
    pub last_obs: Option<Observation>,
    /// The tick at which it was delivered.
    pub last_obs_tick: u64,
}

impl InputMonitor {
    /// Checks one tick's inputs against the last set-point `last_sp`; returns
    /// the first fault found. Valid observations are remembered even when
    /// the plate check faults (the jump test of the next frame needs them).
    pub fn check(
        &mut self,
        obs: Option<&Observation>,
        plate: &PlateState,
        tick: u64,
        last_sp: &SetPoint,
        params: &ControllerParams,
    ) -> Option<FaultReason> {
        let mut fault = None;
        let mut raise = |f: FaultReason| {
            if fault.is_none() {
                fault = Some(f);
            }
        };
        if let Some(lt) = self.last_tick
            && tick <= lt
        {
            raise(FaultReason::BadTiming);
        }
        let finite = plate.x.is_finite()
            && plate.x_dot.is_finite()
            && plate.x_ddot.is_finite()
            && plate.theta.is_finite()
            && plate.theta_dot.is_finite()
            && plate.theta_ddot.is_finite();
        let t = params.tuning;
        if !finite {
            raise(FaultReason::NonFinitePlate);
        } else if abs(plate.x - last_sp.x) > t.tracking_tolerance_x
            || abs(plate.theta - last_sp.theta) > t.tracking_tolerance_theta
        {
            raise(FaultReason::PlateTracking);
        }
        if let Some(o) = obs {
            let p = params.plate;
            if !(o.x.is_finite() && o.y.is_finite() && o.theta.is_finite()) {
                raise(FaultReason::NonFiniteObservation);
            } else if o.capture_tick > tick {
                raise(FaultReason::BadTiming);
            } else if o.x < p.x_min || o.x > p.x_max || o.y < p.y_min || o.y > p.y_max {
                raise(FaultReason::ObjectOffPlate);
            } else {
                if let Some(prev) = self.last_obs {
                    let gap = o.capture_tick.saturating_sub(prev.capture_tick) as f64;
                    let allowed = t.jump_slack + t.max_object_speed * gap * params.dt;
                    let (dx, dy) = (o.x - prev.x, o.y - prev.y);
                    if o.capture_tick < prev.capture_tick {
                        raise(FaultReason::BadTiming);
                    } else if dx * dx + dy * dy > allowed * allowed {
                        raise(FaultReason::ObservationJump);
                    }
                }
                self.last_obs = Some(*o);
                self.last_obs_tick = tick;
            }
        }
        self.last_tick = Some(tick);
        fault
    }
}
