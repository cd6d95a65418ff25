//! Small numeric helpers of the controller: the crate's own [`crate::math`]
//! functions (all transcendental functions from `libm`, so `std` and
//! `no_std` builds give bit-identical results), plus `sign`.

pub(crate) use crate::math::{abs, atan, cos, sin, sqrt, wrap_angle};

/// +1 for x > 0, −1 for x < 0, 0 for 0.
#[inline]
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
