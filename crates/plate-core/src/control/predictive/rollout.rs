//! One candidate segment played on the controller's own copy of the model,
//! a budgeted number of steps at a time.

use crate::control::primitives::Cycle;
use crate::control::{ActuatorLimits, SetPoint};
use crate::{ContactStatus, Model, ObjectState, PlateGeometry};

/// What every rollout is checked against.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Checks {
    /// Actuator limits (every commanded set-point inside them).
    pub limits: ActuatorLimits,
    /// Fault braking decelerations \[m/s², rad/s²\]: every set-point must be
    /// brakeable to rest inside the stroke.
    pub brake: [f64; 2],
    /// The region the centre must stay in.
    pub safe: PlateGeometry,
    /// The mean contact pressure at rest on the level plate \[Pa\].
    pub mean_pressure: f64,
}

/// What a rollout predicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Prediction {
    /// The object when the plate motion ends (it may still slide).
    pub at_motion_end: ObjectState,
    /// The object once it has stopped on the level plate (or the tail ran out).
    pub at_rest: ObjectState,
    /// Smallest contact pressure while the plate moves, relative to the mean
    /// pressure at rest (negative: lift-off).
    pub min_support: f64,
    /// The same once the plate is level and at rest, while the object
    /// slides to a stop and at rest: it needs only [`REST_SUPPORT`] of the
    /// moving margin (no plate motion to get wrong, only the pose).
    pub rest_support: f64,
    /// The centre stayed inside the safe region and the model never failed.
    pub inside: bool,
    /// Every set-point was inside the limits and brakeable.
    pub feasible: bool,
    /// The rollout was stopped at its first lift-off (a candidate only):
    /// its poses are where it stopped, not where the segment leaves the
    /// object.
    pub cut: bool,
}

/// The fraction of the required least support that the object needs once
/// the plate is level and at rest (an object resting over an edge has
/// less support than the moving margin, and is still safe).
pub(crate) const REST_SUPPORT: f64 = 0.25;

impl Prediction {
    /// Whether the run is safe: no loss of support beyond `min_support` while
    /// the plate moves (nor beyond [`REST_SUPPORT`] of it after), never
    /// outside the safe region.
    pub fn safe(&self, min_support: f64) -> bool {
        self.feasible
            && self.inside
            && self.min_support >= min_support
            && self.rest_support >= REST_SUPPORT * min_support
    }

    /// The least support over the whole run.
    pub fn least_support(&self) -> f64 {
        self.min_support.min(self.rest_support)
    }
}

/// A rollout in progress.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rollout {
    pub cycle: Cycle,
    k: u64,
    state: ObjectState,
    at_motion_end: ObjectState,
    min_support: f64,
    rest_support: f64,
    inside: bool,
    feasible: bool,
    tail_max: u64,
    /// Stop at the end of the motion (no tail): a prefix prediction.
    motion_only: bool,
    /// Stop at the first lift-off (see [`Prediction::cut`]).
    cut_on_lift: bool,
    cut: bool,
    /// Stop after this local tick (a look ahead, not the whole remainder).
    end: u64,
}

impl Rollout {
    pub fn new(cycle: Cycle, start: ObjectState, tail_max: u64, motion_only: bool) -> Rollout {
        Rollout::from_tick(cycle, start, 0, tail_max, motion_only)
    }

    /// A rollout of `cycle` from `start` after its first `k` samples.
    pub fn from_tick(
        cycle: Cycle,
        start: ObjectState,
        k: u64,
        tail_max: u64,
        motion_only: bool,
    ) -> Rollout {
        Rollout {
            cycle,
            k,
            state: start,
            at_motion_end: start,
            min_support: f64::INFINITY,
            rest_support: f64::INFINITY,
            inside: true,
            feasible: true,
            tail_max,
            motion_only,
            cut_on_lift: false,
            cut: false,
            end: u64::MAX,
        }
    }

    /// The same rollout, stopped `ticks` after where it starts.
    pub fn ahead(self, ticks: u64) -> Rollout {
        Rollout {
            end: self.k.saturating_add(ticks),
            ..self
        }
    }

    /// The same rollout, stopped at its first lift-off: a candidate that
    /// lifts is refused whatever else it does, so the rest of it is not
    /// worth its steps.
    pub fn cutting_on_lift(self) -> Rollout {
        Rollout {
            cut_on_lift: true,
            ..self
        }
    }

    /// Advances by at most `*budget` model steps (decremented by one per step
    /// and by one more per eight friction iterations); returns the
    /// prediction once the rollout is over.
    pub fn advance(
        &mut self,
        model: &mut Model,
        budget: &mut u32,
        dt: f64,
        checks: &Checks,
    ) -> Option<Prediction> {
        let motion = self.cycle.motion_ticks;
        while *budget > 0 {
            if self.k >= motion {
                if self.k == motion {
                    self.at_motion_end = self.state;
                }
                let s = &self.state;
                // one step at least: at rest it measures the object's own support
                let resting = s.vx == 0.0 && s.vy == 0.0 && s.omega == 0.0 && self.k > 0;
                if self.motion_only || resting || self.k >= motion + self.tail_max {
                    return Some(self.prediction());
                }
            }
            if !self.inside || !self.feasible || self.cut || self.k >= self.end {
                return Some(self.prediction());
            }
            *budget -= 1;
            self.k += 1;
            let sp: SetPoint = self.cycle.sample(self.k, dt);
            if !checks.limits.brakeable(&sp, checks.brake) {
                self.feasible = false;
                continue;
            }
            match model.step(&mut self.state, &sp, dt) {
                Ok(r) => {
                    // a step that needed many friction iterations costs more
                    // of the tick's budget (counted, never timed)
                    *budget = budget.saturating_sub(r.iterations / 8);
                    let support = if r.status == ContactStatus::LiftOff {
                        r.min_pressure.min(-1e-9) / checks.mean_pressure
                    } else {
                        r.min_pressure / checks.mean_pressure
                    };
                    let least = if self.k <= motion {
                        &mut self.min_support
                    } else {
                        &mut self.rest_support
                    };
                    if support < *least {
                        *least = support;
                    }
                    if self.cut_on_lift && support < 0.0 {
                        self.cut = true;
                    }
                    if r.status == ContactStatus::Fell
                        || !checks.safe.contains(self.state.x, self.state.y)
                    {
                        self.inside = false;
                    }
                }
                Err(_) => self.inside = false,
            }
        }
        None
    }
}

impl Rollout {
    fn prediction(&self) -> Prediction {
        Prediction {
            at_motion_end: if self.k >= self.cycle.motion_ticks {
                self.at_motion_end
            } else {
                self.state
            },
            at_rest: self.state,
            min_support: self.min_support,
            rest_support: self.rest_support,
            inside: self.inside,
            feasible: self.feasible,
            cut: self.cut,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PlateGeometry;
    use crate::control::predictive::segments::{SegmentCtx, paper_setup, rotation};

    /// A rollout cut at its first lift-off stops there, reports it, and
    /// agrees with the whole rollout up to it: the least support is the
    /// first negative one, the steps fewer (by the 0.6 s of burst left
    /// after it). The full-strength burst on
    /// the paper disk 5 mm to the fast side of the bar axis lifts.
    #[test]
    fn a_rollout_cut_at_lift_off_stops_at_the_first_one() {
        let (mp, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        let c = rotation(&ctx, 1.0, 1.0, 6, 0.6);
        let mut model = Model::new(mp).unwrap();
        let mass = model.mass_properties();
        let checks = Checks {
            limits: p.limits,
            brake: [p.limits.x.accel, p.limits.theta.accel],
            safe: PlateGeometry {
                x_min: p.plate.x_min,
                x_max: p.plate.x_max,
                y_min: p.plate.y_min,
                y_max: p.plate.y_max,
            },
            mean_pressure: mass.mass * p.gravity / mass.area,
        };
        let start = ObjectState::at_rest(0.05, 0.005, 0.0);
        let run = |model: &mut Model, r: Rollout| {
            let mut r = r;
            model.reset();
            let mut steps = 0u64;
            loop {
                let mut budget = 1000u32;
                let done = r.advance(model, &mut budget, p.dt, &checks);
                steps += u64::from(1000 - budget);
                if let Some(pred) = done {
                    return (pred, steps);
                }
            }
        };
        let (full, full_steps) = run(&mut model, Rollout::new(c, start, 300, false));
        let (cut, cut_steps) = run(
            &mut model,
            Rollout::new(c, start, 300, false).cutting_on_lift(),
        );
        assert!(
            full.min_support < 0.0,
            "the burst lifts: {}",
            full.min_support
        );
        assert!(!full.cut && cut.cut);
        assert!(cut.min_support < 0.0 && !cut.safe(0.1));
        assert!(cut.min_support >= full.min_support);
        // measured: lifts at step 819 of 1404
        assert!(
            cut_steps + 100 < full_steps,
            "{cut_steps} of {full_steps} steps"
        );
    }
}
