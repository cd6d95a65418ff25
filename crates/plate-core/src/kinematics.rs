//! The plate frame's rigid motion, in the general form the physics needs.
//!
//! Σm moves with origin acceleration `a_o`, angular velocity `Ω` and angular
//! acceleration `Ω̇` (all expressed in Σm), and sees gravity `g` (in Σm). For
//! a material point of the object at `r = (x, y, 0)` moving at `v = (vx, vy, 0)`
//! relative to the plate, Newton's law in the plate frame gives the specific
//! force of everything but the contact:
//!
//! `b(r, v) = g − a_o − Ω̇ × r − Ω × (Ω × r) − 2 Ω × v`.
//!
//! Its normal part sets the pressure (the contact must supply `a_n = −b_z`,
//! docs/PHYSICS.md, a generalisation of the paper's eq. (3)) and its in-plane part
//! drives the sliding. The (X, Θ) plate is the case `a_o = (Ẍ, 0, 0)`,
//! `Ω = (Θ̇, 0, 0)`, `Ω̇ = (Θ̈, 0, 0)`, `g = (0, −g sin Θ, −g cos Θ)`; any
//! six-DOF plate motion maps onto the same struct.

use nalgebra::Vector3;

use crate::math;
use crate::plate::PlateState;

/// The plate frame's motion at one instant, in Σm (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateKinematics {
    /// Gravity expressed in Σm \[m/s²\].
    pub gravity: Vector3<f64>,
    /// Acceleration of Σm's origin, in Σm \[m/s²\].
    pub origin_acceleration: Vector3<f64>,
    /// Angular velocity Ω of Σm, in Σm \[rad/s\].
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration Ω̇ of Σm, in Σm \[rad/s²\].
    pub angular_acceleration: Vector3<f64>,
}

impl PlateKinematics {
    /// The (X, Θ) plate: translation along the roll axis x_m, roll Θ about it.
    pub fn from_plate_state(plate: &PlateState, g: f64) -> Self {
        let (s, c) = math::sin_cos(plate.theta);
        Self {
            gravity: Vector3::new(0.0, -g * s, -g * c),
            origin_acceleration: Vector3::new(plate.x_ddot, 0.0, 0.0),
            angular_velocity: Vector3::new(plate.theta_dot, 0.0, 0.0),
            angular_acceleration: Vector3::new(plate.theta_ddot, 0.0, 0.0),
        }
    }

    /// `b(r, v)`: the non-contact specific force on a material point at
    /// `r = (x, y, 0)` with velocity `v = (vx, vy, 0)` relative to the plate.
    #[inline]
    pub fn specific_force(&self, r: [f64; 2], v: [f64; 2]) -> Vector3<f64> {
        self.specific_force_at_height(r, 0.0, v)
    }

    /// `b(r, v)` for a point at height `z` \[m\] above the plate,
    /// `r = (x, y, z)`, moving at `v = (vx, vy, 0)` relative to the plate (the
    /// centre of mass of an object with thickness: its Euler and centripetal
    /// terms see r_z = z).
    #[inline]
    pub fn specific_force_at_height(&self, r: [f64; 2], z: f64, v: [f64; 2]) -> Vector3<f64> {
        let r3 = Vector3::new(r[0], r[1], z);
        let v3 = Vector3::new(v[0], v[1], 0.0);
        let w = self.angular_velocity;
        self.gravity
            - self.origin_acceleration
            - self.angular_acceleration.cross(&r3)
            - w.cross(&w.cross(&r3))
            - 2.0 * w.cross(&v3)
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.gravity.iter().all(|v| v.is_finite())
            && self.origin_acceleration.iter().all(|v| v.is_finite())
            && self.angular_velocity.iter().all(|v| v.is_finite())
            && self.angular_acceleration.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn x_theta_plate_reproduces_design_terms() {
        // docs/PHYSICS.md: a_n = g cosΘ + Θ̈ y + 2 Θ̇ ẏ; in-plane (−Ẍ, −g sinΘ + Θ̇² y).
        let p = PlateState {
            x: 0.0,
            x_dot: 0.1,
            x_ddot: 3.0,
            theta: 0.3,
            theta_dot: 2.0,
            theta_ddot: -50.0,
        };
        let g = 9.81;
        let k = PlateKinematics::from_plate_state(&p, g);
        let (r, v) = ([0.05, 0.02], [0.1, -0.2]);
        let b = k.specific_force(r, v);
        let an = g * math::cos(0.3) + p.theta_ddot * r[1] + 2.0 * p.theta_dot * v[1];
        assert!((-b.z - an).abs() < 1e-12);
        assert!((b.x + 3.0).abs() < 1e-12);
        let by = -g * math::sin(0.3) + p.theta_dot * p.theta_dot * r[1];
        assert!((b.y - by).abs() < 1e-12);
    }
}
