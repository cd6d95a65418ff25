//! The online μ estimate: over each segment, three copies of the model run
//! from the segment's start with μ̂ (1 − ε), μ̂ and μ̂ (1 + ε) under the
//! commanded plate motion. Each camera frame adds its squared distance from
//! each copy's pose at the frame's capture tick. A parabola through the
//! three sums gives the μ that explains the frames best; it is trusted only
//! when the copies drifted apart by more than the camera noise (the segment
//! slid enough to tell).

use super::observer::HISTORY;
use crate::control::util::wrap_angle;
use crate::control::{Observation, SetPoint};
use crate::{Model, ObjectState};

#[derive(Debug, Clone)]
pub(crate) struct MuFit {
    models: [Model; 3],
    states: [ObjectState; 3],
    history: [[[f64; 3]; 3]; HISTORY],
    mus: [f64; 3],
    ssr: [f64; 3],
    info: f64,
    frames: u32,
    start_tick: u64,
    active: bool,
    spread: f64,
    radius: f64,
}

impl MuFit {
    pub fn new(model: &Model, spread: f64, radius: f64) -> MuFit {
        MuFit {
            models: [model.clone(), model.clone(), model.clone()],
            states: [ObjectState::default(); 3],
            history: [[[0.0; 3]; 3]; HISTORY],
            mus: [0.0; 3],
            ssr: [0.0; 3],
            info: 0.0,
            frames: 0,
            start_tick: 0,
            active: false,
            spread,
            radius,
        }
    }

    /// Starts a fit window at `tick` from `start` with the estimate `mu`.
    pub fn start(&mut self, start: ObjectState, mu: f64, tick: u64) {
        let e = self.spread;
        self.mus = [mu * (1.0 - e), mu, mu * (1.0 + e)];
        for i in 0..3 {
            // μ stays inside the model's range: the estimate is clamped by the caller
            let _ = self.models[i].set_mu(self.mus[i]);
            self.models[i].reset();
            self.states[i] = start;
        }
        self.ssr = [0.0; 3];
        self.info = 0.0;
        self.frames = 0;
        self.start_tick = tick;
        self.active = true;
    }

    /// Records the copies' poses at the start of `tick`, then steps them.
    pub fn step(&mut self, sp: &SetPoint, dt: f64, tick: u64) {
        if !self.active {
            return;
        }
        let slot = &mut self.history[(tick % HISTORY as u64) as usize];
        for (h, s) in slot.iter_mut().zip(&self.states) {
            *h = [s.x, s.y, s.theta];
        }
        for i in 0..3 {
            if self.models[i].step(&mut self.states[i], sp, dt).is_err()
                || self.models[i].has_fallen()
            {
                // a copy left the plate: this window cannot tell μ
                self.active = false;
            }
        }
    }

    /// Adds one frame.
    pub fn add(&mut self, obs: &Observation, now: u64) {
        let c = obs.capture_tick;
        if !self.active || c < self.start_tick || c > now || now - c >= HISTORY as u64 {
            return;
        }
        let slot = &self.history[(c % HISTORY as u64) as usize];
        let r = self.radius;
        for (i, p) in slot.iter().enumerate() {
            let (dx, dy) = (obs.x - p[0], obs.y - p[1]);
            let dt = r * wrap_angle(obs.theta - p[2]);
            self.ssr[i] += dx * dx + dy * dy + dt * dt;
        }
        let (lo, hi) = (slot[0], slot[2]);
        let (dx, dy, dt) = (hi[0] - lo[0], hi[1] - lo[1], r * (hi[2] - lo[2]));
        self.info += dx * dx + dy * dy + dt * dt;
        self.frames += 1;
    }

    /// Ends the window: the best-fitting μ, if the window could tell it
    /// (the copies' mean squared separation above `(3 σ)²`), and whether it
    /// lies between the outer copies (a confirmed estimate; outside, the
    /// fit only says which way μ lies, by at least its step).
    pub fn finish(&mut self, sigma: f64) -> Option<(f64, bool)> {
        let was = self.active;
        self.active = false;
        if !was || self.frames < 10 {
            return None;
        }
        let n = self.frames as f64;
        if self.info / n < 9.0 * sigma * sigma {
            return None;
        }
        let [s0, s1, s2] = self.ssr;
        let a = 0.5 * (s0 + s2) - s1;
        let b = 0.5 * (s2 - s0);
        let x = if a > 0.0 {
            (-b / (2.0 * a)).clamp(-2.0, 2.0)
        } else if s0 < s2 {
            -2.0
        } else {
            2.0
        };
        Some((self.mus[1] * (1.0 + self.spread * x), libm::fabs(x) <= 1.0))
    }
}
