//! Scalar math used by the whole crate.
//!
//! Every transcendental function goes through `libm`, in `std` and `no_std`
//! builds alike: the results are then bit-identical between the two builds
//! and across platforms, which the determinism contract needs (the platform
//! `libm` behind `f64::sin` differs between C libraries).

/// Square root. IEEE 754 requires it correctly rounded, so the hardware
/// instruction (with `std`) and `libm`'s (without) give the same bits; the
/// hardware one inlines and lets the friction loops vectorise.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// Sine of `x` \[rad\].
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine of `x` \[rad\].
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Sine and cosine of `x` \[rad\], in that order.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Tangent of `x` \[rad\].
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// Arc tangent \[rad\].
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// Four-quadrant arc tangent of `y / x` \[rad\].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// Absolute value.
#[inline]
pub fn abs(x: f64) -> f64 {
    libm::fabs(x)
}

/// Euclidean norm of (x, y) without undue overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::sqrt(x * x + y * y)
}

/// Rounds half away from zero.
#[inline]
pub fn round(x: f64) -> f64 {
    libm::round(x)
}

/// Floor.
#[inline]
pub fn floor(x: f64) -> f64 {
    libm::floor(x)
}

/// Whether `x > 0` (false for NaN): the guard for values that must be
/// strictly positive.
#[inline]
pub fn is_positive(x: f64) -> bool {
    x > 0.0
}

/// Wraps an angle into (−π, π]; a non-finite angle is returned as it is.
///
/// The one angle wrap of the workspace (physics, controllers, the control
/// binary's reports). It reduces with `fmod`, which is exact, and then
/// shifts by 2π once, so the result is the correctly rounded value of the
/// wrapped angle for any input (a floor- or round-based reduction rounds
/// `a − 2πk` for large |k|).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::PI;
    if !a.is_finite() {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut r = libm::fmod(a, two_pi);
    if r > PI {
        r -= two_pi;
    } else if r <= -PI {
        r += two_pi;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        for k in -5..=5 {
            let a = 0.3 + 2.0 * PI * k as f64;
            assert!((wrap_angle(a) - 0.3).abs() < 1e-12);
        }
        assert!((wrap_angle(PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
    }

    #[test]
    fn wrap_angle_range_and_exact_values() {
        for k in -20..=20 {
            let a = k as f64 * 0.7;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            // same direction: difference is a multiple of 2π (1e-12: float round-off of fmod)
            let d = (a - w) / (2.0 * PI);
            assert!(abs(d - round(d)) < 1e-12);
        }
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        // Inside (−π, π) the angle comes back bit for bit.
        for a in [0.0, -0.0, 1e-300, 3.0, -3.0, PI.next_down()] {
            assert_eq!(wrap_angle(a).to_bits(), a.to_bits(), "{a}");
        }
        assert!(wrap_angle(f64::NAN).is_nan());
        assert_eq!(wrap_angle(f64::INFINITY), f64::INFINITY);
    }
}
