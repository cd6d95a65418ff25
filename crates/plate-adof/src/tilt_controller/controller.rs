//! [`TiltController`]: the 1 kHz controller of the (Θ_X, Θ_Y) plate.

use crate::motion::{Dof, PlateState6};
use plate_core::control::Goal;
use plate_core::control::sensor::Observation;
use plate_core::error::{Result, finite, in_range};
use plate_core::math;

use super::*;

/// What the controller is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TiltMode {
    /// No goal.
    Idle,
    /// Bringing the object to the pivot before a rotation.
    Centre,
    /// Turning it with wobbles.
    Rotate,
    /// Sliding it along x (Θ_Y pulses).
    TranslateX,
    /// Sliding it along y (Θ_X pulses).
    TranslateY,
    /// Inside the aimed tolerance; watching.
    Done,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Cycle {
    Pulse(Pulse),
    Wobble(Wobble),
}

impl Cycle {
    fn duration(&self) -> f64 {
        match self {
            Cycle::Pulse(p) => p.duration(),
            Cycle::Wobble(w) => w.duration(),
        }
    }
}

/// What was planned, to learn from its outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    kind: usize, // 0 x, 1 y, 2 rotation
    start: [f64; 3],
    predicted: f64,
}

/// Progress counters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TiltProgress {
    /// Pulses along x and y, and wobbles, started.
    pub cycles: [u32; 3],
    /// Learned gains: measured / predicted travel of x and y pulses and
    /// turn of wobbles.
    pub gains: [f64; 3],
}

/// The (Θ_X, Θ_Y) plate controller. See the [module docs](super).
#[derive(Debug, Clone)]
pub struct TiltController {
    params: TiltParams,
    goal: Option<Goal>,
    mode: TiltMode,
    cycle: Option<(Cycle, u64)>,
    plan: Option<Plan>,
    latest: Option<Observation>,
    mean: FrameMean,
    done: [bool; 3],
    ready_tick: u64,
    last_end: u64,
    progress: TiltProgress,
}

/// Mean of the vision frames captured since a given tick (θ unwrapped about
/// the first frame), to plan from a less noisy pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FrameMean {
    since: u64,
    n: u32,
    sum: [f64; 3],
    theta0: f64,
}

impl FrameMean {
    fn restart(&mut self, since: u64) {
        *self = FrameMean {
            since,
            ..FrameMean::default()
        };
    }

    fn add(&mut self, o: &Observation) {
        if o.capture_tick < self.since {
            return;
        }
        if self.n == 0 {
            self.theta0 = o.theta;
        }
        self.n += 1;
        self.sum[0] += o.x;
        self.sum[1] += o.y;
        self.sum[2] += math::wrap_angle(o.theta - self.theta0);
    }

    fn get(&self, latest: &Observation) -> Observation {
        if self.n == 0 {
            return *latest;
        }
        let n = self.n as f64;
        Observation {
            x: self.sum[0] / n,
            y: self.sum[1] / n,
            theta: math::wrap_angle(self.theta0 + self.sum[2] / n),
            capture_tick: latest.capture_tick,
        }
    }
}

impl TiltController {
    /// A controller with validated parameters and no goal.
    pub fn new(params: TiltParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            goal: None,
            mode: TiltMode::Idle,
            cycle: None,
            plan: None,
            latest: None,
            mean: FrameMean::default(),
            done: [false; 3],
            ready_tick: 0,
            last_end: 0,
            progress: TiltProgress {
                cycles: [0; 3],
                gains: [1.0, 1.0, 1.0],
            },
        })
    }

    /// Sets the goal; its centre must lie on the plate at least the object's
    /// radius / 2 inside the edges, θ finite.
    pub fn set_goal(&mut self, goal: Goal) -> Result<()> {
        finite("goal x [m]", goal.x)?;
        finite("goal y [m]", goal.y)?;
        finite("goal theta [rad]", goal.theta)?;
        let p = &self.params.plate;
        let m = 0.5 * self.params.radius;
        in_range(
            "goal x [m]",
            goal.x,
            p.x_min + m,
            p.x_max - m,
            "a goal on the plate, half the object radius inside its edges",
        )?;
        in_range(
            "goal y [m]",
            goal.y,
            p.y_min + m,
            p.y_max - m,
            "a goal on the plate, half the object radius inside its edges",
        )?;
        self.goal = Some(goal);
        self.mode = TiltMode::Done;
        Ok(())
    }

    /// The goal.
    pub fn goal(&self) -> Option<Goal> {
        self.goal
    }

    /// The parameters.
    pub fn params(&self) -> &TiltParams {
        &self.params
    }

    /// The current mode.
    pub fn mode(&self) -> TiltMode {
        self.mode
    }

    /// Counters and learned gains.
    pub fn progress(&self) -> TiltProgress {
        self.progress
    }

    /// One tick: the plate set-point for the end of tick `tick`, given the
    /// vision frame delivered this tick (if any).
    pub fn update(&mut self, obs: Option<&Observation>, tick: u64) -> PlateState6 {
        if let Some(o) = obs
            && o.x.is_finite()
            && o.y.is_finite()
            && o.theta.is_finite()
        {
            self.latest = Some(*o);
            self.mean.add(o);
        }
        let dt = self.params.dt;
        if let Some((cycle, start)) = self.cycle {
            let t = (tick + 1).saturating_sub(start) as f64 * dt;
            if t < cycle.duration() {
                return self.setpoint(&cycle, t);
            }
            self.cycle = None;
            let extra = match cycle {
                Cycle::Pulse(_) => self.params.settle_time,
                Cycle::Wobble(_) => 2.0 * self.params.settle_time,
            };
            self.ready_tick = tick + self.params.ticks(extra);
            self.last_end = tick;
            // Average the frames of the second half of the pause.
            self.mean.restart(tick + self.params.ticks(0.5 * extra));
        }
        if tick >= self.ready_tick
            && let (Some(goal), Some(o)) = (self.goal, self.latest)
            && o.capture_tick >= self.last_end
        {
            let o = self.mean.get(&o);
            self.learn(&o);
            self.plan_next(goal, &o, tick);
            if let Some((cycle, start)) = self.cycle {
                let t = (tick + 1).saturating_sub(start) as f64 * dt;
                return self.setpoint(&cycle, t);
            }
        }
        PlateState6::default()
    }

    fn setpoint(&self, cycle: &Cycle, t: f64) -> PlateState6 {
        let mut s = PlateState6::default();
        let lim = self.params.max_tilt;
        let clamp = |q: f64| q.clamp(-lim, lim);
        match cycle {
            Cycle::Pulse(p) => {
                let (q, qd, qdd) = p.eval(t);
                s.set(p.axis.dof(), clamp(q), qd, qdd);
            }
            Cycle::Wobble(w) => {
                let [a, b] = w.eval(t);
                s.set(Dof::ThetaX, clamp(a.0), a.1, a.2);
                s.set(Dof::ThetaY, clamp(b.0), b.1, b.2);
            }
        }
        s
    }

    /// Updates the gain of the cycle just finished from its measured outcome.
    fn learn(&mut self, o: &Observation) {
        let Some(plan) = self.plan.take() else {
            return;
        };
        let now = [o.x, o.y, o.theta];
        let moved = if plan.kind == 2 {
            math::wrap_angle(now[2] - plan.start[2])
        } else {
            now[plan.kind] - plan.start[plan.kind]
        };
        if math::abs(plan.predicted) < 1e-9 {
            return;
        }
        let ratio = moved / plan.predicted;
        // Only well-measured cycles teach (travel well above the noise).
        let big = if plan.kind == 2 {
            math::abs(moved) > 2f64.to_radians()
        } else {
            math::abs(moved) > 1.5e-3
        };
        if big && ratio.is_finite() {
            let g = &mut self.progress.gains[plan.kind];
            let r = ratio.clamp(0.25, 4.0);
            // Geometric mean of the old gain and the corrected one.
            *g = math::sqrt(*g * (*g * r));
        }
    }

    fn plan_next(&mut self, goal: Goal, o: &Observation, tick: u64) {
        let p = self.params;
        let e = [
            goal.x - o.x,
            goal.y - o.y,
            math::wrap_angle(goal.theta - o.theta),
        ];
        // A step is finished once inside `aim` of its tolerance and taken up
        // again only beyond `reenter` of it.
        let tol = [
            p.tolerance_position,
            p.tolerance_position,
            p.tolerance_angle,
        ];
        for i in 0..3 {
            let f = if self.done[i] { p.reenter } else { p.aim };
            self.done[i] = math::abs(e[i]) <= f * tol[i];
        }
        let c = p.mount.pivot;
        let d = [o.x - c[0], o.y - c[1]];
        let start = [o.x, o.y, o.theta];
        if !self.done[2] {
            // Turning moves the object: x and y are aimed afresh after.
            self.done[0] = false;
            self.done[1] = false;
            if math::hypot(d[0], d[1]) > p.centre_tolerance {
                // Centre the axis further off first.
                let axis = if math::abs(d[0]) >= math::abs(d[1]) {
                    0
                } else {
                    1
                };
                self.mode = TiltMode::Centre;
                self.start_pulse(axis, -d[axis], o, tick);
            } else {
                self.mode = TiltMode::Rotate;
                let k = self.progress.gains[2];
                let target = math::abs(e[2]) / k;
                let (bmin, bmax) = (p.wobble_min_amplitude, p.wobble_amplitude);
                // Fewest held periods that can make the turn, then the
                // amplitude that makes it (the turn grows with B).
                let mut n = 1;
                while n < p.max_wobble_periods.max(1) && predicted_turn(bmax, n) < target {
                    n += 1;
                }
                let b = if predicted_turn(bmin, n) >= target {
                    bmin
                } else if predicted_turn(bmax, n) <= target {
                    bmax
                } else {
                    let (mut lo, mut hi) = (bmin, bmax);
                    for _ in 0..40 {
                        let mid = 0.5 * (lo + hi);
                        if predicted_turn(mid, n) < target {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    0.5 * (lo + hi)
                };
                let w = Wobble {
                    direction: if e[2] > 0.0 { 1.0 } else { -1.0 },
                    amplitude: b,
                    frequency: p.wobble_frequency,
                    periods: n,
                };
                self.cycle = Some((Cycle::Wobble(w), tick));
                self.plan = Some(Plan {
                    kind: 2,
                    start,
                    predicted: w.direction * predicted_turn(b, n) * k,
                });
                self.progress.cycles[2] += 1;
            }
        } else if !self.done[0] {
            self.mode = TiltMode::TranslateX;
            self.start_pulse(0, e[0], o, tick);
        } else if !self.done[1] {
            self.mode = TiltMode::TranslateY;
            self.start_pulse(1, e[1], o, tick);
        } else {
            self.mode = TiltMode::Done;
            self.ready_tick = tick + p.ticks(p.settle_time);
            self.mean.restart(tick);
        }
    }

    /// Plans and starts a pulse moving the object by `want` \[m\] along
    /// axis 0 (x) or 1 (y).
    fn start_pulse(&mut self, axis: usize, want: f64, o: &Observation, tick: u64) {
        let p = self.params;
        let ax = if axis == 0 {
            SlideAxis::X
        } else {
            SlideAxis::Y
        };
        let gain = self.progress.gains[axis];
        let target = (math::abs(want) / gain).min(p.max_step);
        let s0 = if axis == 0 {
            o.x - p.mount.pivot[0]
        } else {
            o.y - p.mount.pivot[1]
        };
        let dir = if want > 0.0 { 1.0 } else { -1.0 };
        let pulse = size_pulse(&p, ax, dir, s0, target);
        let predicted = dir * predict_pulse(&p, &pulse, s0).travel;
        self.cycle = Some((Cycle::Pulse(pulse), tick));
        self.plan = Some(Plan {
            kind: axis,
            start: [o.x, o.y, o.theta],
            predicted: predicted * gain,
        });
        self.progress.cycles[axis] += 1;
    }
}
