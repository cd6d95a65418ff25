//! The data of a fit: the logged plate motion and the observed poses, and
//! how the log is cut into replay windows.

use alloc::vec::Vec;
use core::ops::Range;

use super::error::FitError;
use crate::error::positive;
use crate::math::wrap_angle;
use crate::plate::PlateState;

/// One observed object pose (a vision frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// The frame shows the object after this many steps (its capture
    /// tick): the state at time `tick · dt`.
    pub tick: u64,
    /// Observed x in Σm \[m\].
    pub x: f64,
    /// Observed y in Σm \[m\].
    pub y: f64,
    /// Observed heading \[rad\] (any branch: residuals are wrapped).
    pub theta: f64,
}

/// Plate motion and observed poses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitData {
    /// Step length \[s\], in (0, 0.01] (1 ms for a `plate-ctl` log).
    pub dt: f64,
    /// The plate's state at the END of each step: `plate[k]` drives the
    /// step from `k · dt` to `(k + 1) · dt` (what [`crate::Model::step`]
    /// takes). At least one step.
    pub plate: Vec<PlateState>,
    /// Observed poses in capture order (non-decreasing `tick`, each at most
    /// `plate.len()`).
    pub frames: Vec<Frame>,
}

/// A stretch of the log replayed from one anchor.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Window {
    /// The steps replayed: from state `steps.start` to state `steps.end`.
    pub steps: Range<usize>,
    /// The frames compared with it (indices into `FitData::frames`).
    pub frames: Range<usize>,
    /// The pose the replay starts from, at rest relative to the plate.
    pub anchor: [f64; 3],
}

/// A step with the plate level and at rest: nothing moves the object but
/// its own sliding, which friction stops.
fn quiet(p: &PlateState) -> bool {
    const EPS: f64 = 1e-12;
    p.x_dot.abs() <= EPS
        && p.x_ddot.abs() <= EPS
        && p.theta_dot.abs() <= EPS
        && p.theta_ddot.abs() <= EPS
        && p.theta.abs() <= 1e-9
}

impl FitData {
    /// Checks the arrays: a step length in range, finite plate states and
    /// poses, frames in capture order and inside the logged steps.
    pub fn validate(&self) -> Result<(), FitError> {
        positive("fit data dt [s]", self.dt, 0.01, "a step in (0, 0.01] s")?;
        if self.plate.is_empty() {
            return Err(FitError::InvalidData {
                reason: "no plate steps: the plate motion needs at least one step",
                index: 0,
            });
        }
        for (i, p) in self.plate.iter().enumerate() {
            if p.validate().is_err() {
                return Err(FitError::InvalidData {
                    reason: "a plate state has a NaN or infinite component; every component must be finite",
                    index: i,
                });
            }
        }
        let n = self.plate.len() as u64;
        let mut last = 0;
        for (i, f) in self.frames.iter().enumerate() {
            if !(f.x.is_finite() && f.y.is_finite() && f.theta.is_finite()) {
                return Err(FitError::InvalidData {
                    reason: "an observed pose is NaN or infinite; give finite poses only (drop lost frames)",
                    index: i,
                });
            }
            if f.tick > n {
                return Err(FitError::InvalidData {
                    reason: "a frame's tick is after the last plate step; ticks must be at most the number of plate steps",
                    index: i,
                });
            }
            if f.tick < last {
                return Err(FitError::InvalidData {
                    reason: "frames are not in capture order; ticks must be non-decreasing",
                    index: i,
                });
            }
            last = f.tick;
        }
        Ok(())
    }

    /// Steps at which the plate moves (not level and at rest).
    pub fn moving_steps(&self) -> usize {
        self.plate.iter().filter(|p| !quiet(p)).count()
    }

    /// Cuts the log into windows at the middle of every run of at least
    /// `min_quiet` quiet steps that has motion on both sides: there the
    /// object has had half the run to stop, so a replay can restart at rest
    /// from the observed pose. Windows without frames are left out.
    pub(crate) fn windows(&self, min_quiet: usize) -> Vec<Window> {
        let n = self.plate.len();
        let mut cuts = Vec::new();
        let mut k = 0;
        let mut seen_motion = false;
        while k < n {
            if quiet(&self.plate[k]) {
                let start = k;
                while k < n && quiet(&self.plate[k]) {
                    k += 1;
                }
                if seen_motion && k < n && k - start >= min_quiet {
                    cuts.push(start + (k - start) / 2);
                }
            } else {
                seen_motion = true;
                k += 1;
            }
        }
        cuts.push(n);
        let mut out = Vec::with_capacity(cuts.len());
        let (mut begin, mut f0) = (0usize, 0usize);
        for (w, &end) in cuts.iter().enumerate() {
            let last = w + 1 == cuts.len();
            let mut f1 = f0;
            while f1 < self.frames.len()
                && ((self.frames[f1].tick as usize) < end
                    || (last && self.frames[f1].tick as usize == end))
            {
                f1 += 1;
            }
            if f1 > f0 {
                out.push(Window {
                    steps: begin..end,
                    frames: f0..f1,
                    anchor: self.anchor(begin..end, f0..f1),
                });
            }
            begin = end;
            f0 = f1;
        }
        out
    }

    /// The pose a window starts from: the mean of its frames taken before
    /// the plate first moves in it (the object at rest), else its first
    /// frame. Headings are averaged as offsets from the first one.
    fn anchor(&self, steps: Range<usize>, frames: Range<usize>) -> [f64; 3] {
        let first_motion = steps
            .clone()
            .find(|&k| !quiet(&self.plate[k]))
            .unwrap_or(steps.end);
        let at_rest = &self.frames[frames.clone()];
        let first = at_rest[0];
        let (mut sx, mut sy, mut st, mut n) = (0.0, 0.0, 0.0, 0usize);
        for f in at_rest
            .iter()
            .take_while(|f| f.tick as usize <= first_motion)
        {
            sx += f.x;
            sy += f.y;
            st += wrap_angle(f.theta - first.theta);
            n += 1;
        }
        if n == 0 {
            return [first.x, first.y, first.theta];
        }
        let n = n as f64;
        [sx / n, sy / n, first.theta + st / n]
    }
}
