//! Fitting the friction coefficients to a log: the model replayed under the
//! logged plate motion, compared with the observed poses.
//!
//! # The method
//!
//! - **Replay.** The log is cut into windows at the middle of every long
//!   enough rest of the plate (level, no velocity, no acceleration, for at
//!   least [`FitOptions::min_quiet_steps`] steps, with motion before and
//!   after): there the object has stopped, so each window's replay starts at
//!   rest relative to the plate from its anchor, the mean observed pose
//!   before the plate moves in it (else its first observed pose). The model
//!   is stepped with the logged plate state of every step, and each frame is
//!   compared with the replayed pose at its capture tick.
//! - **Likelihood.** The frames' noise is taken as independent Gaussian, σ_p
//!   on x and y and σ_θ on θ, both unknown. Each window's constant offset
//!   (the anchor's own error) is removed, and both noise levels are set to
//!   their maximum-likelihood values, which leaves the profile
//!   `−2 log L(μ) = 2n log(S_p / 2n) + n log(S_θ / n)` (S: residual sums of
//!   squares over n frames).
//! - **Estimate.** μ minimises it over \[mu_min, mu_max\] ([`FitOptions`]):
//!   a log-spaced grid, then batches of replays narrowing the
//!   best local minima (the replays of a batch run in parallel, one model
//!   each, so the result does not depend on the thread count).
//! - **Confidence.** The likelihood-ratio interval: the μ at which −2 log L
//!   has risen by the χ²₁ quantile of the confidence level (3.84 for 95 %).
//!   It assumes the model is right and the frame noise independent; model
//!   errors that persist over many frames make it too narrow.
//! - **Static friction.** With μ fixed at its estimate, μ_s ≥ μ is searched
//!   the same way. Only if μ_s > μ raises the likelihood by more than the
//!   threshold (the data show the break-away from rest) is μ_s reported,
//!   with μ refitted under it; otherwise the data cannot tell μ_s from μ,
//!   and the fit says so, with the largest μ_s the data still allow.
//! - **Refusal.** A log whose replay never slides, even at `mu_min`; one
//!   whose likelihood changes by less than the threshold over the whole
//!   range; and one whose interval runs out of the range on a side are
//!   refused ([`FitError`]), saying why.

mod batch;
mod data;
mod error;
mod replay;
mod search;

use alloc::vec::Vec;
use core::fmt;

pub use data::{FitData, Frame};
pub use error::{FitError, Side};

use crate::error::{PlateError, in_range};
use crate::model::ModelParams;
use replay::{Sums, replay, residuals, with_friction};
use search::{Minimum, grid, interval, minimize};

/// χ²₁ quantile of 95 %: the likelihood-ratio threshold of a 95 % interval.
pub const CHI2_1_95: f64 = 3.841_458_820_694_124;

/// Fewest frames a fit accepts.
pub const MIN_FRAMES: usize = 20;

/// How the fit searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Smallest μ searched (default 0.02; range (0, mu_max)).
    pub mu_min: f64,
    /// Largest μ and μ_s searched (default 2.0; range (mu_min, 5]).
    pub mu_max: f64,
    /// The likelihood-ratio threshold of the interval (default
    /// [`CHI2_1_95`], a 95 % interval; range (0, 100]).
    pub threshold: f64,
    /// Shortest plate rest at which the log is cut into a new window
    /// \[steps\] (default 60: 60 ms at 1 kHz, half of it for the object to
    /// stop).
    pub min_quiet_steps: usize,
    /// Whether to look for a static coefficient above the kinetic one
    /// (default true).
    pub fit_static: bool,
    /// Threads for the replays of a batch (default 1; 0 is taken as 1).
    pub threads: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            mu_min: 0.02,
            mu_max: 2.0,
            threshold: CHI2_1_95,
            min_quiet_steps: 60,
            fit_static: true,
            threads: 1,
        }
    }
}

impl FitOptions {
    /// Checks the ranges (see the field docs).
    pub fn validate(&self) -> Result<(), PlateError> {
        in_range(
            "fit mu_max [-]",
            self.mu_max,
            1e-3,
            5.0,
            "mu_max in [0.001, 5]",
        )?;
        in_range(
            "fit mu_min [-]",
            self.mu_min,
            1e-4,
            self.mu_max * 0.5,
            "mu_min > 0 and at most half of mu_max",
        )?;
        in_range(
            "fit threshold [-]",
            self.threshold,
            1e-3,
            100.0,
            "a likelihood-ratio threshold in [0.001, 100] (3.84: 95 %)",
        )?;
        Ok(())
    }
}

/// A two-sided interval \[low, high\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

/// What the data say about static friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StaticFriction {
    /// μ_s > μ explains the frames better by more than the threshold.
    Fitted {
        /// The estimate.
        mu_static: f64,
        /// Its likelihood-ratio interval (with μ at its estimate).
        interval: Interval,
        /// How much −2 log L fell against μ_s = μ.
        improvement: f64,
    },
    /// The data cannot tell μ_s from μ.
    NotSeparable {
        /// How much −2 log L fell at the best μ_s against μ_s = μ
        /// (below the threshold).
        improvement: f64,
        /// The largest μ_s the data still allow (None: every μ_s up to
        /// `mu_max`, the data show no break-away from rest).
        upper_bound: Option<f64>,
    },
    /// Not searched ([`FitOptions::fit_static`] false).
    NotSearched,
}

/// The fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionFit {
    /// Kinetic friction coefficient μ (μ_s = μ unless
    /// [`StaticFriction::Fitted`]).
    pub mu: f64,
    /// Its likelihood-ratio interval.
    pub mu_interval: Interval,
    /// The static coefficient.
    pub mu_static: StaticFriction,
    /// The interval's confidence level (from the threshold; 0.95 by default).
    pub confidence: f64,
    /// Position noise estimated from the residuals \[m\] (σ_p, per axis;
    /// degrees of freedom corrected for the windows' offsets).
    pub sigma_position: f64,
    /// Heading noise estimated from the residuals \[rad\].
    pub sigma_angle: f64,
    /// Residual of every frame in the fitted replay: observed − replayed
    /// (x \[m\], y \[m\], θ \[rad\], each window's offset removed), in the
    /// frames' order.
    pub residuals: Vec<[f64; 3]>,
    /// Frames compared.
    pub frames: usize,
    /// Replay windows.
    pub windows: usize,
    /// Steps in which the fitted replay slides.
    pub slip_steps: usize,
    /// Steps in the log.
    pub steps: usize,
    /// Replays run.
    pub replays: usize,
}

impl FrictionFit {
    /// Root mean square position residual (x and y) \[m\].
    pub fn rms_position(&self) -> f64 {
        let s: f64 = self
            .residuals
            .iter()
            .map(|r| r[0] * r[0] + r[1] * r[1])
            .sum();
        libm::sqrt(s / (2.0 * self.residuals.len().max(1) as f64))
    }

    /// Root mean square heading residual \[rad\].
    pub fn rms_angle(&self) -> f64 {
        let s: f64 = self.residuals.iter().map(|r| r[2] * r[2]).sum();
        libm::sqrt(s / self.residuals.len().max(1) as f64)
    }
}

/// Decimals that show an interval of width `w` with two significant
/// digits (at least 4, at most 8).
fn decimals(w: f64) -> usize {
    if !(w > 0.0 && w.is_finite()) {
        return 4;
    }
    let d = 1.0 - libm::floor(libm::log10(w));
    (d.clamp(4.0, 8.0)) as usize
}

impl fmt::Display for FrictionFit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pct = 100.0 * self.confidence;
        let d = decimals(self.mu_interval.high - self.mu_interval.low);
        writeln!(
            f,
            "mu = {:.d$}  ({pct:.0} % interval {:.d$} .. {:.d$}, likelihood ratio)",
            self.mu, self.mu_interval.low, self.mu_interval.high
        )?;
        match self.mu_static {
            StaticFriction::Fitted {
                mu_static,
                interval,
                improvement,
            } => {
                let d = decimals(interval.high - interval.low);
                writeln!(
                    f,
                    "mu_static = {mu_static:.d$}  ({pct:.0} % interval {:.d$} .. {:.d$}; -2 log L falls by {improvement:.1} against mu_static = mu)",
                    interval.low, interval.high
                )?
            }
            StaticFriction::NotSeparable {
                improvement,
                upper_bound,
            } => {
                write!(
                    f,
                    "mu_static: the data cannot tell it from mu (mu_static > mu lowers -2 log L by only {improvement:.2}); "
                )?;
                match upper_bound {
                    Some(u) => writeln!(f, "mu_static <= {u:.4} ({pct:.0} %)")?,
                    None => writeln!(
                        f,
                        "no break-away from rest bounds it (any mu_static >= mu fits)"
                    )?,
                }
            }
            StaticFriction::NotSearched => writeln!(f, "mu_static: not searched")?,
        }
        writeln!(
            f,
            "residual of the fitted replay: rms {:.4} mm (x, y), {:.4} deg (theta); noise estimate sigma {:.4} mm, {:.4} deg",
            self.rms_position() * 1e3,
            self.rms_angle().to_degrees(),
            self.sigma_position * 1e3,
            self.sigma_angle.to_degrees()
        )?;
        write!(
            f,
            "data: {} frames, {} steps in {} replay window(s), {} sliding steps in the fitted replay; {} replays",
            self.frames, self.steps, self.windows, self.slip_steps, self.replays
        )
    }
}

/// The confidence level of a χ²₁ threshold `c`: P(χ²₁ ≤ c) = erf(√(c/2)).
fn confidence_of(threshold: f64) -> f64 {
    libm::erf(libm::sqrt(0.5 * threshold))
}

/// Points per narrowing round (fixed, so the result does not depend on
/// the thread count).
const BATCH: usize = 6;
/// Points of the first grid (log-spaced μ).
const GRID: usize = 25;
/// Points of the μ_s grid.
const STATIC_GRID: usize = 13;
/// Most re-anchoring passes after the first search.
const REANCHOR_PASSES: usize = 16;
/// Half-width in log μ of the search after each re-anchoring (±5 %).
const LOCAL: f64 = 0.05;
/// The passes stop once μ moves by less than this in log μ (0.01 %).
const SETTLED: f64 = 1e-4;
/// How far below the first estimate (in log μ) the profile of μ_s looks
/// for μ (a break-away the first fit ignored biases it upwards).
const PROFILE_BELOW: f64 = 0.5;
/// Narrowing stops when the bracket is this narrow in log μ (relative 1e-5).
const TOL: f64 = 1e-5;

struct Fitter<'a> {
    params: &'a ModelParams,
    data: &'a FitData,
    windows: Vec<data::Window>,
    threads: usize,
    replays: usize,
}

impl Fitter<'_> {
    /// −2 log L and the replays' sums at each (μ, μ_s) pair.
    fn batch(&mut self, pairs: &[(f64, Option<f64>)]) -> Result<Vec<Sums>, FitError> {
        self.replays += pairs.len();
        let (params, data, windows) = (self.params, self.data, &self.windows);
        let out = batch::map(pairs.len(), self.threads, |i| {
            let (mu, mu_s) = pairs[i];
            // a grid end may round a hair past μ_s: μ_s is at least μ
            let mu_s = mu_s.map(|s| s.max(mu));
            with_friction(params, mu, mu_s)
                .and_then(|p| replay(&p, data, windows, false).map(|r| r.0))
        });
        out.into_iter().map(|r| r.map_err(FitError::from)).collect()
    }

    /// −2 log L over a log coefficient x, replayed with the (μ, μ_s) pair
    /// `at(x)`: [`over_mu`] or [`over_mu_static`].
    fn objective<'s>(
        &'s mut self,
        at: impl Fn(f64) -> (f64, Option<f64>) + 's,
    ) -> impl FnMut(&[f64]) -> Result<Vec<f64>, FitError> + 's {
        move |xs: &[f64]| {
            let pairs: Vec<(f64, Option<f64>)> = xs.iter().map(|&x| at(x)).collect();
            Ok(self
                .batch(&pairs)?
                .iter()
                .map(Sums::neg2_log_likelihood)
                .collect())
        }
    }

    /// The minimum over x ∈ [lo, hi] of the [`Fitter::objective`] with the
    /// pairs `at(x)`, from a grid of `points`; also the grid's values.
    fn minimum(
        &mut self,
        lo: f64,
        hi: f64,
        points: usize,
        threshold: f64,
        at: impl Fn(f64) -> (f64, Option<f64>),
    ) -> Result<(Minimum, Vec<f64>), FitError> {
        let xs = grid(lo, hi, points);
        let mut f = self.objective(at);
        let vs = f(&xs)?;
        let m = minimize(&mut f, &xs, &vs, BATCH, TOL, threshold)?;
        Ok((m, vs))
    }

    /// One Gauss-Newton step on every window's anchor in the replay with
    /// (μ, μ_s) ([`anchor_step`]).
    fn reanchor(&mut self, mu: f64, mu_static: Option<f64>) -> Result<(), FitError> {
        let p = with_friction(self.params, mu, mu_static)?;
        anchor_step(&p, self.data, &mut self.windows, self.threads)?;
        self.replays += 4;
        Ok(())
    }

    /// The profile of −2 log L over the anchors, at each log μ with
    /// `mu_static`: the anchors are refitted (two Gauss-Newton steps from
    /// the current ones) before the likelihood is taken, so an interval from
    /// it accounts for the anchors' own uncertainty.
    fn profiled(
        &mut self,
        mu_static: Option<f64>,
    ) -> impl FnMut(&[f64]) -> Result<Vec<f64>, FitError> + '_ {
        move |xs: &[f64]| {
            let mut out = Vec::with_capacity(xs.len());
            for &x in xs {
                let mu = libm::exp(x);
                let p = with_friction(self.params, mu, mu_static.map(|s| s.max(mu)))?;
                let mut w = self.windows.clone();
                for _ in 0..2 {
                    anchor_step(&p, self.data, &mut w, self.threads)?;
                }
                let (sums, _) = replay(&p, self.data, &w, false)?;
                self.replays += 9;
                out.push(sums.neg2_log_likelihood());
            }
            Ok(out)
        }
    }
}

/// One Gauss-Newton step on every window's anchor (x, y, θ) in the replay
/// with `params`: the anchors' effect on the frames by finite differences
/// (one replay per coordinate moves all windows at once, as they are
/// independent; four replays in all), each window solved on its own,
/// weighted by the noise levels of the base replay.
fn anchor_step(
    params: &ModelParams,
    data: &FitData,
    windows: &mut [data::Window],
    threads: usize,
) -> Result<(), FitError> {
    const DP: f64 = 1e-5;
    const DT: f64 = 1e-4;
    let shifts = [[0.0; 3], [DP, 0.0, 0.0], [0.0, DP, 0.0], [0.0, 0.0, DT]];
    let runs = {
        let w: &[data::Window] = windows;
        batch::map(4, threads, |i| residuals(params, data, w, shifts[i]))
    };
    let mut r = Vec::with_capacity(4);
    for run in runs {
        r.push(run?.0);
    }
    let (sp, st) = {
        let mut s = Sums {
            frames: r[0].len(),
            ..Sums::default()
        };
        for v in &r[0] {
            s.position += v[0] * v[0] + v[1] * v[1];
            s.angle += v[2] * v[2];
        }
        s.variances()
    };
    let weight = [1.0 / sp, 1.0 / sp, 1.0 / st];
    let step = [DP, DP, DT];
    for w in windows.iter_mut() {
        // normal equations (JᵀWJ) Δ = −JᵀW r, J = ∂r/∂anchor
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for i in w.frames.clone() {
            let base = r[0][i];
            let mut j = [[0.0; 3]; 3]; // j[c][p]: component c, anchor coordinate p
            for (pcol, d) in step.iter().enumerate() {
                for c in 0..3 {
                    let dv = if c == 2 {
                        crate::math::wrap_angle(r[pcol + 1][i][c] - base[c])
                    } else {
                        r[pcol + 1][i][c] - base[c]
                    };
                    j[c][pcol] = dv / d;
                }
            }
            for c in 0..3 {
                for p in 0..3 {
                    b[p] -= j[c][p] * weight[c] * base[c];
                    for q in 0..3 {
                        a[p][q] += j[c][p] * weight[c] * j[c][q];
                    }
                }
            }
        }
        if let Some(d) = solve3(a, b) {
            for (anchor, dv) in w.anchor.iter_mut().zip(d) {
                *anchor += dv;
            }
        }
    }
    Ok(())
}

/// Solves the 3×3 system `a x = b` ([`crate::pressure::solve3`]); None
/// also when the diagonal's product is zero or the solution is not finite.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let x = crate::pressure::solve3(a, b, 1e-12)?;
    let scale = a[0][0].abs() * a[1][1].abs() * a[2][2].abs();
    (scale > 0.0 && x.iter().all(|v| v.is_finite())).then_some(x)
}

/// Fits μ (and, where the data can tell, μ_s) of `params`' object to
/// `data`; every other parameter of `params` (shape, mass, centre-of-mass
/// height, plate, gravity, resolution) is taken as known. See the module
/// docs for the method.
pub fn fit_friction(
    params: &ModelParams,
    data: &FitData,
    options: &FitOptions,
) -> Result<FrictionFit, FitError> {
    options.validate()?;
    params.validate()?;
    data.validate()?;
    if data.frames.len() < MIN_FRAMES {
        return Err(FitError::TooFewFrames {
            frames: data.frames.len(),
            needed: MIN_FRAMES,
        });
    }
    let mut fitter = Fitter {
        params,
        data,
        windows: data.windows(options.min_quiet_steps),
        threads: options.threads.max(1),
        replays: 0,
    };
    let c = options.threshold;
    let (lo, hi) = (libm::log(options.mu_min), libm::log(options.mu_max));

    // The most slippery replay: if it never slides, no μ of the range does.
    let loosest = fitter.batch(&[(options.mu_min, None)])?[0];
    if loosest.slip_steps == 0 {
        return Err(FitError::NoSliding {
            mu_min: options.mu_min,
        });
    }
    let (mut m, grid_values) = fitter.minimum(lo, hi, GRID, c, over_mu(None))?;
    let spread = grid_values.iter().copied().fold(f64::MIN, f64::max)
        - grid_values.iter().copied().fold(f64::MAX, f64::min);
    if spread < c {
        return Err(FitError::Flat {
            mu_min: options.mu_min,
            mu_max: options.mu_max,
            spread,
            threshold: c,
        });
    }
    // The anchors are single noisy frames (or means of a few), and a replay
    // from a wrong pose is more than shifted: a Gauss-Newton step on the
    // anchors, then μ refitted near its estimate, until μ settles.
    for _ in 0..REANCHOR_PASSES {
        fitter.reanchor(libm::exp(m.x), None)?;
        let (a, b) = ((m.x - LOCAL).max(lo), (m.x + LOCAL).min(hi));
        let before = m.x;
        m = fitter.minimum(a, b, 5, c, over_mu(None))?.0;
        if (m.x - before).abs() < SETTLED {
            break;
        }
    }
    let ci = {
        let mut f = fitter.profiled(None);
        let m = Minimum {
            value: f(&[m.x])?[0],
            ..m
        };
        interval(&mut f, &m, c, lo, hi)?
    };
    let mut mu = libm::exp(m.x);
    let mut mu_ci = bounded(mu, ci, options)?;
    let mut mu_static_fit = None;

    let mut statics = StaticFriction::NotSearched;
    if options.fit_static {
        let base = m.value;
        let (ms, ci_s) = static_search(&mut fitter, mu, m.x, hi, STATIC_GRID, c)?;
        let improvement = base - ms.value;
        if improvement >= c {
            // μ_s shows: the profile likelihood of μ_s (μ refitted at each
            // μ_s, at most μ_s), minimised over μ_s
            let x0 = m.x;
            let mut best_mu = alloc::collections::BTreeMap::new();
            let mut profile = |xs_batch: &[f64]| -> Result<Vec<f64>, FitError> {
                let mut out = Vec::with_capacity(xs_batch.len());
                for &xs in xs_batch {
                    let mu_s = libm::exp(xs);
                    let (a, b) = ((x0 - PROFILE_BELOW).max(lo), xs);
                    let (inner, _) = fitter.minimum(a, b, 9, c, over_mu(Some(mu_s)))?;
                    best_mu.insert(xs.to_bits(), inner.x);
                    out.push(inner.value);
                }
                Ok(out)
            };
            let grid_s = grid(m.x, hi, STATIC_GRID);
            let vs = profile(&grid_s)?;
            let outer = minimize(&mut profile, &grid_s, &vs, BATCH, 5e-4, c)?;
            let (mut xs, mut value) = (outer.x, outer.value);
            let mut xm = best_mu.get(&xs.to_bits()).copied().unwrap_or(m.x);
            // the anchors were fitted with μ_s = μ: refit them at (μ, μ_s),
            // then μ and μ_s near their values, until they settle
            for _ in 0..REANCHOR_PASSES {
                let mu_s = libm::exp(xs);
                fitter.reanchor(libm::exp(xm), Some(mu_s))?;
                let (a, b) = ((xm - LOCAL).max(lo), (xm + LOCAL).min(xs));
                let m2 = fitter.minimum(a, b, 5, c, over_mu(Some(mu_s)))?.0;
                let (a, b) = ((xs - LOCAL).max(m2.x), (xs + LOCAL).min(hi));
                let s2 = fitter
                    .minimum(a, b, 5, c, over_mu_static(libm::exp(m2.x)))?
                    .0;
                let moved = (m2.x - xm).abs().max((s2.x - xs).abs());
                (xm, xs, value) = (m2.x, s2.x, s2.value);
                if moved < SETTLED {
                    break;
                }
            }
            let mu_s = libm::exp(xs);
            mu = libm::exp(xm);
            let ci2 = {
                let mut f = fitter.profiled(Some(mu_s));
                let m2 = Minimum {
                    x: xm,
                    value: f(&[xm])?[0],
                    half_width_guess: 0.1 * LOCAL,
                };
                interval(&mut f, &m2, c, lo, xs)?
            };
            mu_ci = bounded(mu, ci2, options)?;
            let (_, ci_s2) = static_search(&mut fitter, mu, xm, hi, STATIC_GRID, c)?;
            let base2 = fitter.batch(&[(mu, None)])?[0].neg2_log_likelihood();
            statics = StaticFriction::Fitted {
                mu_static: mu_s,
                interval: Interval {
                    low: ci_s2[0].map_or(mu, libm::exp),
                    high: ci_s2[1].map_or(options.mu_max, libm::exp),
                },
                improvement: base2 - value,
            };
            mu_static_fit = Some(mu_s);
        } else {
            statics = StaticFriction::NotSeparable {
                improvement: improvement.max(0.0),
                upper_bound: ci_s[1].map(libm::exp),
            };
        }
    }

    let p = with_friction(params, mu, mu_static_fit)?;
    let (sums, residuals) = replay(&p, data, &fitter.windows, true)?;
    fitter.replays += 1;
    let n = sums.frames as f64;
    let w = fitter.windows.len() as f64;
    Ok(FrictionFit {
        mu,
        mu_interval: mu_ci,
        mu_static: statics,
        confidence: confidence_of(c),
        sigma_position: libm::sqrt(sums.position / (2.0 * n - 2.0 * w).max(1.0)),
        sigma_angle: libm::sqrt(sums.angle / (n - w).max(1.0)),
        residuals,
        frames: sums.frames,
        windows: fitter.windows.len(),
        slip_steps: sums.slip_steps,
        steps: data.plate.len(),
        replays: fitter.replays,
    })
}

/// The pairs of a search over x = log μ with `mu_static`.
fn over_mu(mu_static: Option<f64>) -> impl Fn(f64) -> (f64, Option<f64>) + Copy {
    move |x| (libm::exp(x), mu_static)
}

/// The pairs of a search over x = log μ_s with `mu` fixed.
fn over_mu_static(mu: f64) -> impl Fn(f64) -> (f64, Option<f64>) + Copy {
    move |x| (mu, Some(libm::exp(x)))
}

/// The μ_s minimum with μ fixed over log μ_s ∈ [lo, hi], and its interval.
fn static_search(
    fitter: &mut Fitter,
    mu: f64,
    lo: f64,
    hi: f64,
    points: usize,
    c: f64,
) -> Result<(Minimum, [Option<f64>; 2]), FitError> {
    let (m, _) = fitter.minimum(lo, hi, points, c, over_mu_static(mu))?;
    let mut f = fitter.objective(over_mu_static(mu));
    let ci = interval(&mut f, &m, c, lo, hi)?;
    Ok((m, ci))
}

/// The μ interval, or the refusal when one end runs out of the range.
fn bounded(mu: f64, ci: [Option<f64>; 2], o: &FitOptions) -> Result<Interval, FitError> {
    match ci {
        [Some(a), Some(b)] => Ok(Interval {
            low: libm::exp(a),
            high: libm::exp(b),
        }),
        [None, _] => Err(FitError::Unbounded {
            mu,
            side: Side::Lower,
            bound: o.mu_min,
        }),
        [_, None] => Err(FitError::Unbounded {
            mu,
            side: Side::Upper,
            bound: o.mu_max,
        }),
    }
}
