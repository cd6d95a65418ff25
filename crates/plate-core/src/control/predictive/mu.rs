//! The online μ estimate: over each segment, five copies of the model run
//! from the segment's start with μ̂ (1 + j ε), j = −2..2, under the
//! commanded plate motion. Each camera frame adds its squared distance from
//! each copy's pose at the frame's capture tick. A parabola through the
//! sums of the best-fitting copy and its two neighbours gives the μ that
//! explains the frames best; it is trusted only when those copies drifted
//! apart by more than the camera noise (the segment slid enough to tell).
//! The outer pair reaches twice as far as the inner: a μ beyond the inner
//! copies is still bracketed, where a parabola read past its points falls
//! short (the misfit is far from a parabola there), and the estimate then
//! needed a second segment to get there.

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

/// Copies of the model, centred on μ̂.
const COPIES: usize = 5;
/// The copy at μ̂.
const MID: usize = COPIES / 2;

#[derive(Debug, Clone)]
pub(crate) struct MuFit {
    models: [Model; COPIES],
    states: [ObjectState; COPIES],
    /// A copy that left the plate (or failed a step) stops counting.
    alive: [bool; COPIES],
    history: [[[f64; 3]; COPIES]; HISTORY],
    mus: [f64; COPIES],
    ssr: [f64; COPIES],
    /// Summed squared separation of neighbouring copies `k` and `k + 1`.
    info: [f64; COPIES - 1],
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
            models: core::array::from_fn(|_| model.clone()),
            states: [ObjectState::default(); COPIES],
            alive: [false; COPIES],
            history: [[[0.0; 3]; COPIES]; HISTORY],
            mus: [0.0; COPIES],
            ssr: [0.0; COPIES],
            info: [0.0; COPIES - 1],
            frames: 0,
            start_tick: 0,
            active: false,
            spread,
            min_spread: spread,
            radius,
        }
    }

    /// Starts a fit window at `tick` from `start` with the estimate `mu`.
    /// `spread` is the inner copies' relative offset ε (at least the one
    /// given at construction, at most 0.45 so that every copy's μ stays
    /// positive): while μ is uncertain the copies span the band, so that the
    /// fit sees the μ it is looking for, not only a slope near μ̂.
    pub fn start(&mut self, start: ObjectState, mu: f64, spread: f64, tick: u64) {
        self.spread = spread.max(self.min_spread).min(0.45);
        let e = self.spread;
        for j in 0..COPIES {
            self.mus[j] = mu * (1.0 + e * (j as f64 - MID as f64));
            // μ stays inside the model's range: the estimate is clamped by the caller
            let _ = self.models[j].set_mu(self.mus[j]);
            self.models[j].reset();
            self.states[j] = start;
        }
        self.alive = [true; COPIES];
        self.ssr = [0.0; COPIES];
        self.info = [0.0; COPIES - 1];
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
        for j in 0..COPIES {
            if self.alive[j]
                && (self.models[j].step(&mut self.states[j], sp, dt).is_err()
                    || self.models[j].has_fallen())
            {
                self.alive[j] = false;
            }
        }
        // the copies next to μ̂ are the fit's core: without them this
        // window cannot tell μ
        if !(self.alive[MID - 1] && self.alive[MID] && self.alive[MID + 1]) {
            self.active = false;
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
        for (j, p) in slot.iter().enumerate() {
            let (dx, dy) = (obs.x - p[0], obs.y - p[1]);
            let dt = r * wrap_angle(obs.theta - p[2]);
            self.ssr[j] += dx * dx + dy * dy + dt * dt;
        }
        // how far neighbouring copies are apart: a side where two coincide
        // (no slip either way) can bound μ but not place it
        for k in 0..COPIES - 1 {
            let (a, b) = (slot[k], slot[k + 1]);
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
        // the three copies the parabola goes through: the best-fitting one
        // (ties to the middle) and its neighbours, kept inside the row and
        // among the copies still on the plate
        let mut c = MID;
        for j in 1..COPIES - 1 {
            let usable = self.alive[j - 1] && self.alive[j + 1];
            if usable && self.ssr[j] < self.ssr[c] {
                c = j;
            }
        }
        // the copies must have drifted apart by more than the camera can
        // blur, summed over the frames (with many frames a small separation
        // still tells)
        let need = MIN_INFO * sigma * sigma;
        let (lo, hi) = (self.info[c - 1], self.info[c]);
        if lo + hi < need {
            return None;
        }
        let both_sides = lo >= 0.25 * need && hi >= 0.25 * need;
        let (s0, s1, s2) = (self.ssr[c - 1], self.ssr[c], self.ssr[c + 1]);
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
        let offset = c as f64 - MID as f64 + x;
        Some(MuFitResult {
            mu: self.mus[MID] * (1.0 + self.spread * offset),
            confirmed: libm::fabs(x) <= 1.0 && both_sides,
            relative_sigma,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::predictive::segments::{SegmentCtx, paper_setup, slide_y};

    /// The fit of one y-slide of the paper's disk (from y −30 mm, a weak
    /// one sized at μ̂ 0.6 for 10 mm) on a plant at `mu`, from μ̂ 0.6 with
    /// the inner copies 17.5 % off (half the default starting band), exact
    /// frames every tick. None when the slide cannot tell μ.
    fn fit_on(mu: f64) -> Option<MuFitResult> {
        let (mp, p, t) = paper_setup();
        let ctx = SegmentCtx::of(&p, &t);
        let c = slide_y(&ctx, 1.0, 0.2, -0.03, 0.01, 0.6, 0.5, None);
        let model = Model::new(mp.clone()).unwrap();
        let mut plant_params = mp;
        plant_params.object.mu = mu;
        let mut plant = Model::new(plant_params).unwrap();
        let mut fit = MuFit::new(&model, t.mu_fit_spread, p.object_radius);
        let mut s = ObjectState::at_rest(0.05, -0.03, 0.0);
        fit.start(s, 0.6, 0.175, 0);
        for k in 0..c.motion_ticks + 200 {
            let sp = c.sample(k + 1, 1e-3);
            fit.step(&sp, 1e-3, k);
            let frame = Observation {
                x: s.x,
                y: s.y,
                theta: s.theta,
                capture_tick: k,
            };
            fit.add(&frame, k);
            plant.step(&mut s, &sp, 1e-3).unwrap();
        }
        fit.finish(t.sigma_position)
    }

    /// A plant μ beyond the inner copy (0.42–0.48 against 0.495) is
    /// bracketed by the outer one and placed in the same slide: confirmed,
    /// within 7 %. Three copies at ±17.5 % said 0.39, unconfirmed, for
    /// every μ up to 0.5, so a second segment had to find it. The 7 % is
    /// the parabola's own bias: the misfit rises more steeply towards low μ
    /// (a slide runs further the less it is held back), so its vertex sits
    /// above μ, by 5 % at 0.6 itself (measured 0.630).
    #[test]
    fn a_mu_beyond_the_inner_copies_is_placed_in_one_segment() {
        for mu in [0.42, 0.45, 0.48, 0.5, 0.55, 0.6] {
            let f = fit_on(mu).unwrap_or_else(|| panic!("plant mu {mu}: no fit"));
            assert!(f.confirmed, "plant mu {mu}: {f:?}");
            assert!((f.mu / mu - 1.0).abs() <= 0.07, "plant mu {mu}: {f:?}");
        }
    }
}
