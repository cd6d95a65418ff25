//! One-dimensional Coulomb slide predictor: the primitives size a cycle with it.
//!
//! Along one plate axis, a thin object with Coulomb friction μ moves relative
//! to the plate with `u̇ = f_t − μ f_n sgn(u)` (f_t the in-plane specific
//! force, f_n the normal one, both from DESIGN.md). The step is the exact
//! implicit (backward-Euler) Coulomb step of the plant, on one axis: the
//! free velocity `u + h f_t` is shrunk by `h μ f_n` towards 0 and sticks at 0
//! when the shrink covers it (`u⁺ = sgn(u_f) max(0, |u_f| − h μ f_n)`). It
//! uses the plate state at the END of the step, as [`crate::Model::step`] does,
//! so on rigid 1-D motions its prediction matches the plant.

use super::util::{abs, cos, sign, sin};

/// Relative position and velocity of the object along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Slide {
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

    /// A y-axis step at X fixed: f_t = −g sin Θ + Θ̇² y, f_n = g cos Θ + Θ̈ y +
    /// 2 Θ̇ ẏ (DESIGN.md, the centre of mass's values). Returns the smallest
    /// normal specific force over the object's extent `y ± radius` (negative:
    /// lift-off or tipping).
    #[inline]
    pub fn step_y(
        &mut self,
        theta: f64,
        theta_dot: f64,
        theta_ddot: f64,
        g: f64,
        mu: f64,
        radius: f64,
        h: f64,
    ) -> f64 {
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
                s.step_y(theta, 0.0, 0.0, g, mu, 0.0, h);
            }
            assert_eq!(s.vel != 0.0, moves, "theta = {theta}");
            if moves {
                assert_eq!(sign(s.vel), -sign(theta));
            }
        }
    }
}
