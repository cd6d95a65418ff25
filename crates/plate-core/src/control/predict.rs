//! One-dimensional Coulomb slide predictor: the primitives size a cycle with
//! it, and so does plate-adof's tilt controller ([`Slide`] is public for it).
//!
//! Along one plate axis, a thin object with Coulomb friction μ moves relative
//! to the plate with `u̇ = f_t − μ f_n sgn(u)` (f_t the in-plane specific
//! force, f_n the normal one, both from docs/PHYSICS.md). The step is the exact
//! implicit (backward-Euler) Coulomb step of the plant, on one axis: the
//! free velocity `u + h f_t` is shrunk by `h μ f_n` towards 0 and sticks at 0
//! when the shrink covers it (`u⁺ = sgn(u_f) max(0, |u_f| − h μ f_n)`). It
//! uses the plate state at the END of the step, as [`crate::Model::step`] does,
//! so on rigid 1-D motions its prediction matches the plant.

use super::profile::AxisSample;
use super::util::{abs, cos, sign, sin};

/// Relative position and velocity of the object along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slide {
    /// Position \[m\] (absolute on the y axis, relative displacement on x).
    pub pos: f64,
    /// Velocity relative to the plate \[m/s\].
    pub vel: f64,
}

impl Slide {
    /// One implicit Coulomb step of length `h` with in-plane specific force
    /// `f_t` and normal specific force `f_n` (clamped at 0: no friction when
    /// the object is unloaded).
    #[inline]
    pub fn step(&mut self, f_t: f64, f_n: f64, mu: f64, h: f64) {
        let u_free = self.vel + h * f_t;
        let shrink = h * mu * if f_n > 0.0 { f_n } else { 0.0 };
        let mag = abs(u_free) - shrink;
        self.vel = if mag > 0.0 { sign(u_free) * mag } else { 0.0 };
        self.pos += h * self.vel;
    }

    /// An x-axis step at Θ = 0: f_t = −Ẍ, f_n = g.
    #[inline]
    pub fn step_x(&mut self, x_ddot: f64, g: f64, mu: f64, h: f64) {
        self.step(-x_ddot, g, mu, h);
    }

    /// A y-axis step at X fixed, `plate` = (Θ, Θ̇, Θ̈) at the end of the
    /// step: f_t = −g sin Θ + Θ̇² y, f_n = g cos Θ + Θ̈ y +
    /// 2 Θ̇ ẏ (docs/PHYSICS.md, the centre of mass's values). Returns the smallest
    /// normal specific force over the object's extent `y ± radius` (negative:
    /// lift-off or tipping).
    #[inline]
    pub fn step_y(&mut self, plate: AxisSample, g: f64, mu: f64, radius: f64, h: f64) -> f64 {
        let (theta, theta_dot, theta_ddot) = (plate.p, plate.v, plate.a);
        let y = self.pos;
        let gc = g * cos(theta);
        let cor = 2.0 * theta_dot * self.vel;
        let f_n = gc + theta_ddot * y + cor;
        let f_t = -g * sin(theta) + theta_dot * theta_dot * y;
        let edge = abs(theta_ddot) * radius;
        self.step(f_t, f_n, mu, h);
        f_n - edge
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (1): on a level plate an object sticks for |Ẍ| ≤ μg and slides for
    /// |Ẍ| > μg with relative acceleration −Ẍ + μg (exact for the implicit step
    /// once sliding: 1e-12 is round-off).
    #[test]
    fn eq1_stick_below_mu_g_slide_above() {
        let (g, mu, h) = (9.80665, 0.6, 1e-3);
        let mut s = Slide::default();
        for _ in 0..100 {
            s.step_x(0.99 * mu * g, g, mu, h);
        }
        assert_eq!(s.vel, 0.0);
        let a = 10.0;
        let mut s = Slide::default();
        for _ in 0..100 {
            s.step_x(a, g, mu, h);
        }
        assert!(abs(s.vel - (-(a - mu * g) * 0.1)) < 1e-12);
    }

    /// Eq. (2): on a static tilt the object sticks for |Θ| < atan μ and slides
    /// downhill (towards −y for Θ > 0) for |Θ| > atan μ.
    #[test]
    fn eq2_slide_threshold_on_a_tilt() {
        let (g, mu, h) = (9.80665, 0.6, 1e-3);
        let th = libm::atan(mu);
        for (theta, moves) in [(th - 0.01, false), (th + 0.01, true), (-(th + 0.01), true)] {
            let mut s = Slide::default();
            for _ in 0..200 {
                let p = AxisSample {
                    p: theta,
                    v: 0.0,
                    a: 0.0,
                };
                s.step_y(p, g, mu, 0.0, h);
            }
            assert_eq!(s.vel != 0.0, moves, "theta = {theta}");
            if moves {
                assert_eq!(sign(s.vel), -sign(theta));
            }
        }
    }
}

/// Cells across the bounding disk in [`pressure_margin`].
const MARGIN_CELLS: usize = 16;

/// The smallest contact pressure over the supported part of the object,
/// relative to the mean (1: uniform, ≤ 0: lift-off or tipping), for an object
/// approximated by its bounding disk of `radius` at (x, y) on `plate`, under
/// the normal specific force `normal0 + theta_ddot · y_r` (docs/PHYSICS.md: g cos Θ
/// plus the Coriolis term in `normal0`, Θ̈ y_r from the roll acceleration).
///
/// Where the object overhangs an edge only the part over the plate carries
/// it: the pressure there is the linear field over the supported cells that
/// balances the total normal force and both tipping moments of the load, as
/// in the plant. An overhang steepens the field, so a Θ̈ that is safe for a
/// fully supported object can lift this one; the y and rotation primitives
/// cap their Θ̈ with this check. Allocation-free, ~1 µs.
pub(crate) fn pressure_margin(
    x: f64,
    y: f64,
    radius: f64,
    plate: &crate::PlateGeometry,
    normal0: f64,
    theta_ddot: f64,
) -> f64 {
    pressure_margin_n(x, y, radius, plate, normal0, theta_ddot, MARGIN_CELLS)
}

/// [`pressure_margin`] on an `n` × `n` grid (finer grids resolve the
/// overhang better: the margin moves in steps of one cell as cells cross
/// the edge).
pub(crate) fn pressure_margin_n(
    x: f64,
    y: f64,
    radius: f64,
    plate: &crate::PlateGeometry,
    normal0: f64,
    theta_ddot: f64,
    n: usize,
) -> f64 {
    let h = 2.0 * radius / n as f64;
    let r2 = radius * radius;
    let (mut load, mut lx, mut ly) = (0.0, 0.0, 0.0);
    let (mut a, mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let cell = |i: usize| -radius + (i as f64 + 0.5) * h;
    for i in 0..n {
        let dx = cell(i);
        for j in 0..n {
            let dy = cell(j);
            if dx * dx + dy * dy > r2 {
                continue;
            }
            let (xr, yr) = (x + dx, y + dy);
            let an = normal0 + theta_ddot * yr;
            load += an;
            lx += an * xr;
            ly += an * yr;
            if plate.contains(xr, yr) {
                a += 1.0;
                sx += xr;
                sy += yr;
                sxx += xr * xr;
                syy += yr * yr;
                sxy += xr * yr;
            }
        }
    }
    if a < 3.0 || load <= 0.0 {
        return -1.0;
    }
    let (cx, cy) = (sx / a, sy / a);
    let (cxx, cyy, cxy) = (sxx - a * cx * cx, syy - a * cy * cy, sxy - a * cx * cy);
    let det = cxx * cyy - cxy * cxy;
    let tiny = 1e-30 * (cxx * cyy + 1e-300);
    if det.is_nan() || det <= tiny {
        return -1.0;
    }
    let p0 = load / a;
    let (mx, my) = (lx - load * cx, ly - load * cy);
    let bx = (cyy * mx - cxy * my) / det;
    let by = (cxx * my - cxy * mx) / det;
    let mut pmin = f64::INFINITY;
    for i in 0..n {
        let dx = cell(i);
        for j in 0..n {
            let dy = cell(j);
            if dx * dx + dy * dy > r2 {
                continue;
            }
            let (xr, yr) = (x + dx, y + dy);
            if plate.contains(xr, yr) {
                let p = p0 + bx * (xr - cx) + by * (yr - cy);
                if p < pmin {
                    pmin = p;
                }
            }
        }
    }
    pmin / p0
}

#[cfg(test)]
mod margin_tests {
    use super::*;
    use crate::PlateGeometry;

    #[test]
    fn margin_matches_the_closed_form_when_fully_supported() {
        // fully supported disk: min pressure at the far edge, (g + Θ̈ (y − r)) /
        // (g + Θ̈ y); the 12-cell grid's outermost cell centres sit inside the
        // rim, so allow 15 % of the gradient term (16 cells)
        let p = PlateGeometry::default();
        let (g, r, y, b) = (9.8, 0.02, 0.0, 200.0);
        let m = pressure_margin(0.05, y, r, &p, g, b);
        let exact = (g - b * r) / g;
        assert!((m - exact).abs() < 0.15 * b * r / g, "{m} vs {exact}");
        assert!((pressure_margin(0.05, 0.0, r, &p, g, 0.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn overhang_lowers_the_margin() {
        let p = PlateGeometry::default();
        // the paper's disk at y = −25 mm overhangs the edge at −50 mm by 9 mm
        let inside = pressure_margin(0.05, -0.015, 0.034, &p, 8.5, -300.0);
        let over = pressure_margin(0.05, -0.025, 0.034, &p, 8.5, -300.0);
        assert!(inside > 0.0, "{inside}");
        assert!(over < inside, "{over} vs {inside}");
    }
}
