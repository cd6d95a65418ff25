//! One-dimensional search of a −2 log-likelihood over a parameter's
//! logarithm, in batches: a grid, then the brackets of its best local minima
//! narrowed by batches of equally spaced points, then the likelihood-ratio
//! interval by batches of probes and bisection.

use alloc::vec;
use alloc::vec::Vec;

use super::error::FitError;

/// Evaluates the objective at a batch of points (log μ), in order.
pub(crate) type Objective<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, FitError> + 'a;

/// The minimum found, with the points around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Minimum {
    /// Where.
    pub x: f64,
    /// The objective there.
    pub value: f64,
    /// A half-width at which the objective has risen by `rise`, from the
    /// curvature of the last bracket (a starting guess for the interval).
    pub half_width_guess: f64,
}

/// Grid points over [lo, hi] (both ends included).
pub(crate) fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The minimum over [lo, hi] starting from the grid `xs` with values `vs`:
/// up to three local minima of the grid are refined until their bracket is
/// narrower than `tol`, with `batch` points per round; the lowest wins.
pub(crate) fn minimize(
    f: &mut Objective,
    xs: &[f64],
    vs: &[f64],
    batch: usize,
    tol: f64,
    rise: f64,
) -> Result<Minimum, FitError> {
    let n = xs.len();
    let mut locals: Vec<usize> = (0..n)
        .filter(|&i| (i == 0 || vs[i] <= vs[i - 1]) && (i + 1 == n || vs[i] <= vs[i + 1]))
        .collect();
    locals.sort_by(|&a, &b| vs[a].total_cmp(&vs[b]));
    locals.truncate(3);
    let mut best: Option<Minimum> = None;
    for i in locals {
        let (mut a, mut b) = (xs[i.saturating_sub(1)], xs[(i + 1).min(n - 1)]);
        let mut pts: Vec<(f64, f64)> = vec![(xs[i], vs[i])];
        if i > 0 {
            pts.push((a, vs[i - 1]));
        }
        if i + 1 < n {
            pts.push((b, vs[i + 1]));
        }
        while b - a > tol {
            let probe: Vec<f64> = (1..=batch)
                .map(|j| a + (b - a) * j as f64 / (batch + 1) as f64)
                .collect();
            let v = f(&probe)?;
            pts.retain(|p| p.0 >= a && p.0 <= b);
            pts.extend(probe.iter().copied().zip(v));
            pts.sort_by(|p, q| p.0.total_cmp(&q.0));
            let m = (0..pts.len())
                .min_by(|&p, &q| pts[p].1.total_cmp(&pts[q].1))
                .unwrap_or(0);
            a = pts[m.saturating_sub(1)].0;
            b = pts[(m + 1).min(pts.len() - 1)].0;
        }
        let m = (0..pts.len())
            .min_by(|&p, &q| pts[p].1.total_cmp(&pts[q].1))
            .unwrap_or(0);
        let (x, value) = pts[m];
        // curvature from the three points around the minimum
        let guess = if m > 0 && m + 1 < pts.len() {
            let (x0, v0) = pts[m - 1];
            let (x2, v2) = pts[m + 1];
            let d2 = 2.0 * ((v2 - value) / (x2 - x) - (value - v0) / (x - x0)) / (x2 - x0);
            if d2 > 0.0 && d2.is_finite() {
                libm::sqrt(2.0 * rise / d2)
            } else {
                10.0 * (x2 - x0)
            }
        } else {
            10.0 * tol
        };
        let cand = Minimum {
            x,
            value,
            half_width_guess: guess.max(tol),
        };
        if best.is_none_or(|b| cand.value < b.value) {
            best = Some(cand);
        }
    }
    Ok(best.unwrap_or(Minimum {
        x: xs[0],
        value: vs[0],
        half_width_guess: tol,
    }))
}

/// The likelihood-ratio interval: on each side of `m` the point where the
/// objective reaches `m.value + rise`, inside [lo, hi]; `None` on a side
/// where it does not within the range.
pub(crate) fn interval(
    f: &mut Objective,
    m: &Minimum,
    rise: f64,
    lo: f64,
    hi: f64,
) -> Result<[Option<f64>; 2], FitError> {
    let target = m.value + rise;
    let bound = [lo, hi];
    let dir = [-1.0, 1.0];
    let mut step = [m.half_width_guess; 2];
    // [inside, outside] brackets of the crossing, per side, once found
    let mut bracket: [Option<(f64, f64, f64, f64)>; 2] = [None; 2];
    let mut open = [true; 2];
    for _ in 0..12 {
        let mut probe = Vec::new();
        let mut owner = Vec::new();
        for s in 0..2 {
            if !open[s] {
                continue;
            }
            for j in 1..=4 {
                let x = m.x + dir[s] * step[s] * 0.5 * j as f64;
                let x = if s == 0 { x.max(lo) } else { x.min(hi) };
                probe.push(x);
                owner.push(s);
            }
        }
        if probe.is_empty() {
            break;
        }
        let v = f(&probe)?;
        for s in 0..2 {
            if !open[s] {
                continue;
            }
            let (mut px, mut pv) = (m.x, m.value);
            for ((&x, &val), _) in probe.iter().zip(&v).zip(&owner).filter(|(_, o)| **o == s) {
                if val >= target {
                    bracket[s] = Some((px, pv, x, val));
                    open[s] = false;
                    break;
                }
                (px, pv) = (x, val);
            }
            if open[s] {
                if (px - bound[s]).abs() <= 0.0 {
                    open[s] = false;
                } else {
                    step[s] *= 4.0;
                }
            }
        }
        if !open[0] && !open[1] {
            break;
        }
    }
    // bisect each found bracket (both sides in one batch per round)
    for _ in 0..4 {
        let mids: Vec<(usize, f64)> = (0..2)
            .filter_map(|s| bracket[s].map(|b| (s, 0.5 * (b.0 + b.2))))
            .collect();
        if mids.is_empty() {
            break;
        }
        let v = f(&mids.iter().map(|m| m.1).collect::<Vec<_>>())?;
        for ((s, x), val) in mids.into_iter().zip(v) {
            if let Some(b) = bracket[s].as_mut() {
                if val >= target {
                    (b.2, b.3) = (x, val);
                } else {
                    (b.0, b.1) = (x, val);
                }
            }
        }
    }
    let cross = |b: Option<(f64, f64, f64, f64)>| {
        b.map(|(x0, v0, x1, v1)| {
            if v1 > v0 {
                x0 + (x1 - x0) * (target - v0) / (v1 - v0)
            } else {
                x1
            }
        })
    };
    Ok([cross(bracket[0]), cross(bracket[1])])
}
