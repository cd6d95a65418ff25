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

/// What one window's fit says of μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MuFitResult {
    /// The best-fitting μ.
    pub mu: f64,
    /// It lies between the outer copies.
    pub confirmed: bool,
    /// Its standard deviation relative to μ, from the curvature of the fit.
    pub relative_sigma: f64,
}

/// Least summed squared separation of the outer copies, in camera variances.
const MIN_INFO: f64 = 100.0;

#[derive(Debug, Clone)]
pub(crate) struct MuFit {
    models: [Model; 3],
    states: [ObjectState; 3],
    history: [[[f64; 3]; 3]; HISTORY],
    mus: [f64; 3],
    ssr: [f64; 3],
    info: [f64; 2],
    frames: u32,
    start_tick: u64,
    active: bool,
    spread: f64,
    min_spread: f64,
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
            info: [0.0; 2],
            frames: 0,
            start_tick: 0,
            active: false,
            spread,
            min_spread: spread,
            radius,
        }
    }

    /// Starts a fit window at `tick` from `start` with the estimate `mu`.
    /// `spread` is the copies' relative offset (at least the one given at
    /// construction): while μ is uncertain the copies span the band, so that
    /// the fit sees the μ it is looking for, not only a slope near μ̂.
    pub fn start(&mut self, start: ObjectState, mu: f64, spread: f64, tick: u64) {
        self.spread = spread.max(self.min_spread);
        let e = self.spread;
        self.mus = [mu * (1.0 - e), mu, mu * (1.0 + e)];
        for i in 0..3 {
            // μ stays inside the model's range: the estimate is clamped by the caller
            let _ = self.models[i].set_mu(self.mus[i]);
            self.models[i].reset();
            self.states[i] = start;
        }
        self.ssr = [0.0; 3];
        self.info = [0.0; 2];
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
        // how far each outer copy is from the middle one: a side where the
        // two coincide (no slip either way) can bound μ but not place it
        for (k, j) in [(0, 0), (1, 2)] {
            let (a, b) = (slot[1], slot[j]);
            let (dx, dy, dt) = (b[0] - a[0], b[1] - a[1], r * (b[2] - a[2]));
            self.info[k] += dx * dx + dy * dy + dt * dt;
        }
        self.frames += 1;
    }

    /// Ends the window: the best-fitting μ, if the window could tell it
    /// (the copies' summed squared separation above MIN_INFO σ²), and whether it
    /// lies between the outer copies with each of them told apart from the
    /// middle one (a confirmed estimate; otherwise the fit only says which
    /// way μ lies).
    pub fn finish(&mut self, sigma: f64) -> Option<MuFitResult> {
        let fit = self.peek(sigma);
        self.active = false;
        fit
    }

    /// The fit so far, the window staying open (see [`MuFit::finish`]).
    pub fn peek(&self, sigma: f64) -> Option<MuFitResult> {
        if !self.active || self.frames < 10 {
            return None;
        }
        // the copies must have drifted apart by more than the camera can
        // blur, summed over the frames (with many frames a small separation
        // still tells)
        let need = MIN_INFO * sigma * sigma;
        if self.info[0] + self.info[1] < need {
            return None;
        }
        let both_sides = self.info[0] >= 0.25 * need && self.info[1] >= 0.25 * need;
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
        // one standard deviation: where the sum of squares, in units of the
        // camera's variance, rises by one above its minimum
        let relative_sigma = if a > 0.0 {
            self.spread * sigma / libm::sqrt(a)
        } else {
            f64::INFINITY
        };
        Some(MuFitResult {
            mu: self.mus[1] * (1.0 + self.spread * x),
            confirmed: libm::fabs(x) <= 1.0 && both_sides,
            relative_sigma,
        })
    }
}
