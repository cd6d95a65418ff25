//! Six-DOF plate motion and its plate-frame kinematics.
//!
//! # Convention
//!
//! Σ_R is the fixed reference frame of the paper's Fig. 4: x_R, y_R
//! horizontal, z_R up. At rest (every DOF zero) the plate frame Σm coincides
//! with Σ_R. The plate's six DOFs ([`Dof`]) are
//!
//! - X, Y, Z: the translation of the plate, along the FIXED axes of Σ_R
//!   (Z vertical, as in the paper);
//! - Θ_X, Θ_Y, Θ_Z: rotations about the plate's OWN axes through a pivot
//!   point `c` fixed in the plate ([`PlateMount::pivot`], in Σm), composed
//!   intrinsically in the order X, then Y, then Z:
//!   `R = Rx(Θ_X) Ry(Θ_Y) Rz(Θ_Z)` (R maps Σm components to Σ_R).
//!
//! A point fixed at `r` in Σm is at `c + (X, Y, Z) + R (r − c)` in Σ_R. All
//! angles are right-handed: Θ_X > 0 lowers the +y edge (gravity pulls the
//! object towards −y, as for the (X, Θ) plate's Θ), Θ_Y > 0 lowers the +x
//! edge (towards +x), Θ_Z > 0 turns the plate counter-clockwise seen from
//! above (the object, left behind, turns clockwise relative to the plate).
//!
//! With the pivot on the x_m axis (`c = (c_x, 0, 0)`, e.g. the plate centre
//! of the default plate) the Θ_X axis is the bar axis of the (X, Θ) plate, and
//! the six-DOF kinematics of a motion with only X and Θ_X active is exactly
//! [`PlateKinematics::from_plate_state`] (pinned bit for bit by a test).
//!
//! # Kinematics in Σm
//!
//! With `u = Ryᵀ(Θ_Y) Θ̇_X e_x + Θ̇_Y e_y = (Θ̇_X cos Θ_Y, Θ̇_Y, Θ̇_X sin Θ_Y)`:
//!
//! - angular velocity `Ω = Rzᵀ(Θ_Z) u + Θ̇_Z e_z` (so that `Rᵀ Ṙ = [Ω]×`);
//! - angular acceleration `Ω̇ = Rzᵀ u̇ + (d Rzᵀ/dt) u + Θ̈_Z e_z`, with
//!   `u̇ = (Θ̈_X cos Θ_Y − Θ̇_X Θ̇_Y sin Θ_Y, Θ̈_Y, Θ̈_X sin Θ_Y + Θ̇_X Θ̇_Y cos Θ_Y)`
//!   (the body-frame derivative of Ω, which equals the inertial one in body
//!   components because `Ω × Ω = 0`);
//! - gravity `g_m = Rᵀ (0, 0, −g)`;
//! - origin acceleration `a_o = Rᵀ (Ẍ, Ÿ, Z̈) − Ω̇ × c − Ω × (Ω × c)`.

use core::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

use plate_core::error::{Result, finite, positive};
use plate_core::kinematics::PlateKinematics;
use plate_core::math;
use plate_core::plate::{PlateGeometry, PlateState};

/// One of the plate's six degrees of freedom (paper Fig. 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dof {
    /// Translation along x_R \[m\].
    X,
    /// Translation along y_R \[m\].
    Y,
    /// Vertical translation along z_R \[m\].
    Z,
    /// Rotation about the plate's x axis \[rad\].
    ThetaX,
    /// Rotation about the plate's y axis \[rad\].
    ThetaY,
    /// Rotation about the plate's z axis (normal to the plate) \[rad\].
    ThetaZ,
}

impl Dof {
    /// All six, in index order.
    pub const ALL: [Dof; 6] = [
        Dof::X,
        Dof::Y,
        Dof::Z,
        Dof::ThetaX,
        Dof::ThetaY,
        Dof::ThetaZ,
    ];

    /// Index into [`PlateState6`]'s arrays: X, Y, Z, Θ_X, Θ_Y, Θ_Z = 0..6.
    pub fn index(self) -> usize {
        match self {
            Dof::X => 0,
            Dof::Y => 1,
            Dof::Z => 2,
            Dof::ThetaX => 3,
            Dof::ThetaY => 4,
            Dof::ThetaZ => 5,
        }
    }

    /// The paper's name: "X", "Y", "Z", "Θ_X", "Θ_Y", "Θ_Z".
    pub fn name(self) -> &'static str {
        match self {
            Dof::X => "X",
            Dof::Y => "Y",
            Dof::Z => "Z",
            Dof::ThetaX => "Θ_X",
            Dof::ThetaY => "Θ_Y",
            Dof::ThetaZ => "Θ_Z",
        }
    }

    /// Whether this is a rotation (Θ_X, Θ_Y, Θ_Z).
    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::ThetaX | Dof::ThetaY | Dof::ThetaZ)
    }

    /// The image under the 90° turn of the plate about z that maps x to y
    /// (X → Y → −X, Θ_X → Θ_Y → −Θ_X, Z and Θ_Z fixed), signs dropped: the
    /// symmetry that groups the 15 pairs into the 9 patterns of Fig. 6.
    pub fn swapped(self) -> Dof {
        match self {
            Dof::X => Dof::Y,
            Dof::Y => Dof::X,
            Dof::ThetaX => Dof::ThetaY,
            Dof::ThetaY => Dof::ThetaX,
            other => other,
        }
    }
}

/// The plate's six-DOF state: positions, rates and accelerations in the
/// order of [`Dof::index`] (X, Y, Z \[m, m/s, m/s²\]; Θ_X, Θ_Y, Θ_Z \[rad,
/// rad/s, rad/s²\]); conventions in the [module docs](self).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlateState6 {
    /// Positions.
    pub q: [f64; 6],
    /// Rates.
    pub q_dot: [f64; 6],
    /// Accelerations.
    pub q_ddot: [f64; 6],
}

impl PlateState6 {
    /// The (X, Θ) plate's state as a six-DOF state (X → X, Θ → Θ_X).
    pub fn from_plate_state(p: &PlateState) -> Self {
        let mut s = Self::default();
        s.set(Dof::X, p.x, p.x_dot, p.x_ddot);
        s.set(Dof::ThetaX, p.theta, p.theta_dot, p.theta_ddot);
        s
    }

    /// Sets one DOF's position, rate and acceleration.
    pub fn set(&mut self, dof: Dof, q: f64, q_dot: f64, q_ddot: f64) {
        let i = dof.index();
        self.q[i] = q;
        self.q_dot[i] = q_dot;
        self.q_ddot[i] = q_ddot;
    }

    /// One DOF's (position, rate, acceleration).
    pub fn get(&self, dof: Dof) -> (f64, f64, f64) {
        let i = dof.index();
        (self.q[i], self.q_dot[i], self.q_ddot[i])
    }

    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<()> {
        for i in 0..6 {
            finite("six-DOF plate position [m or rad]", self.q[i])?;
            finite("six-DOF plate rate [m/s or rad/s]", self.q_dot[i])?;
            finite(
                "six-DOF plate acceleration [m/s^2 or rad/s^2]",
                self.q_ddot[i],
            )?;
        }
        Ok(())
    }
}

/// Where the plate's rotations act: the pivot `c`, a point fixed in the
/// plate, given in Σm \[m\]. See the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateMount {
    /// The pivot in Σm \[m\].
    pub pivot: [f64; 3],
}

/// Largest pivot coordinate accepted \[m\].
const MAX_PIVOT_M: f64 = 10.0;

impl PlateMount {
    /// A mount with the pivot at `pivot` (Σm, \[m\]); each coordinate finite
    /// and within ±10 m.
    pub fn new(pivot: [f64; 3]) -> Result<Self> {
        for v in pivot {
            plate_core::error::in_range(
                "pivot coordinate [m]",
                v,
                -MAX_PIVOT_M,
                MAX_PIVOT_M,
                "a finite coordinate within +-10 m",
            )?;
        }
        Ok(Self { pivot })
    }

    /// Rotations about the centre of the plate's surface (the default for
    /// the Table I analysis: it makes the setup symmetric under the 90° turn
    /// that maps x to y). For the default plate the centre (0.05, 0, 0) lies
    /// on the bar axis, so Θ_X is the (X, Θ) plate's Θ.
    pub fn at_centre(plate: &PlateGeometry) -> Self {
        Self {
            pivot: [
                0.5 * (plate.x_min + plate.x_max),
                0.5 * (plate.y_min + plate.y_max),
                0.0,
            ],
        }
    }

    /// Rotations about the origin of Σm (the point where the bar meets the
    /// plate).
    pub fn at_origin() -> Self {
        Self { pivot: [0.0; 3] }
    }

    /// The plate's orientation `R = Rx(Θ_X) Ry(Θ_Y) Rz(Θ_Z)`, mapping Σm
    /// components to Σ_R.
    pub fn orientation(&self, s: &PlateState6) -> Matrix3<f64> {
        let (sa, ca) = math::sin_cos(s.q[3]);
        let (sb, cb) = math::sin_cos(s.q[4]);
        let (sc, cc) = math::sin_cos(s.q[5]);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
        let ry = Matrix3::new(cb, 0.0, sb, 0.0, 1.0, 0.0, -sb, 0.0, cb);
        let rz = Matrix3::new(cc, -sc, 0.0, sc, cc, 0.0, 0.0, 0.0, 1.0);
        rx * ry * rz
    }

    /// The plate frame's motion in Σm for the six-DOF state `s` under
    /// gravity `g` \[m/s²\], in (0, 100]. Errors on a non-finite state or a
    /// bad `g`. With only X and Θ_X active and the pivot on the x_m axis,
    /// equals [`PlateKinematics::from_plate_state`] exactly.
    pub fn kinematics(&self, s: &PlateState6, g: f64) -> Result<PlateKinematics> {
        s.validate()?;
        positive("gravity [m/s^2]", g, 100.0, "a gravity in (0, 100] m/s^2")?;
        Ok(self.kinematics_unchecked(s, g))
    }

    /// [`Self::kinematics`] without the input checks (for inner loops whose
    /// inputs were validated once).
    pub(crate) fn kinematics_unchecked(&self, s: &PlateState6, g: f64) -> PlateKinematics {
        let (sa, ca) = math::sin_cos(s.q[3]);
        let (sb, cb) = math::sin_cos(s.q[4]);
        let (sc, cc) = math::sin_cos(s.q[5]);
        let (ad, bd, cd) = (s.q_dot[3], s.q_dot[4], s.q_dot[5]);
        let (add, bdd, cdd) = (s.q_ddot[3], s.q_ddot[4], s.q_ddot[5]);
        // Rᵀ v = Rzᵀ Ryᵀ Rxᵀ v, one factor at a time (each exact when its
        // angle is zero, which the reduction to the (X, Θ) plate relies on).
        let rxt = |v: [f64; 3]| [v[0], ca * v[1] + sa * v[2], -sa * v[1] + ca * v[2]];
        let ryt = |v: [f64; 3]| [cb * v[0] - sb * v[2], v[1], sb * v[0] + cb * v[2]];
        let rzt = |v: [f64; 3]| [cc * v[0] + sc * v[1], -sc * v[0] + cc * v[1], v[2]];
        // Gravity: Rxᵀ (0, 0, −g) written as the (X, Θ) plate writes it.
        let g1 = [0.0, -g * sa, -g * ca];
        let gm = rzt(ryt(g1));
        // Angular velocity and acceleration.
        let u = [ad * cb, bd, ad * sb];
        let u_dot = [add * cb - ad * bd * sb, bdd, add * sb + ad * bd * cb];
        let w = rzt(u);
        let omega = Vector3::new(w[0], w[1], w[2] + cd);
        let rzu_dot = rzt(u_dot);
        let omega_dot = Vector3::new(
            rzu_dot[0] + cd * (-sc * u[0] + cc * u[1]),
            rzu_dot[1] + cd * (-cc * u[0] - sc * u[1]),
            rzu_dot[2] + cdd,
        );
        // Origin acceleration: the pivot's, minus the rigid-body terms from
        // the pivot to the origin.
        let p = rzt(ryt(rxt([s.q_ddot[0], s.q_ddot[1], s.q_ddot[2]])));
        let c = Vector3::new(self.pivot[0], self.pivot[1], self.pivot[2]);
        let a_o =
            Vector3::new(p[0], p[1], p[2]) - omega_dot.cross(&c) - omega.cross(&omega.cross(&c));
        PlateKinematics {
            gravity: Vector3::new(gm[0], gm[1], gm[2]),
            origin_acceleration: a_o,
            angular_velocity: omega,
            angular_acceleration: omega_dot,
        }
    }
}

/// A six-DOF plate motion, the six-DOF analogue of
/// [`plate_core::PlateTrajectory`].
pub trait PlateTrajectory6 {
    /// The plate's state at time `t` \[s\].
    fn state_at(&self, t: f64) -> PlateState6;
}

/// One DOF's waveform, a fundamental plus a second harmonic:
///
/// `q(t) = offset + amplitude · [sin(φ(t)) + asymmetry · cos(2 φ(t))]`,
/// `φ(t) = 2π f t + phase`.
///
/// With `asymmetry = 0` a sinusoid (symmetric: no net drift). With
/// `asymmetry = κ ≠ 0` the extremes differ (`amplitude · (1 − κ)` against
/// `−amplitude · (1 + κ)` for small κ), and so do the acceleration peaks
/// (`sin φ + 4κ cos 2φ`): the classic vibratory-conveyor waveform that makes
/// an object creep one way (the sign of κ chooses which).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic2 {
    /// Amplitude of the fundamental \[m or rad\].
    pub amplitude: f64,
    /// Relative amplitude κ of the second harmonic, in \[−1, 1\].
    pub asymmetry: f64,
    /// Fundamental frequency f \[Hz\], in (0, 100].
    pub frequency: f64,
    /// Phase \[rad\].
    pub phase: f64,
    /// Constant offset \[m or rad\].
    pub offset: f64,
}

impl Harmonic2 {
    /// Validates: finite amplitude, phase and offset; κ in \[−1, 1\];
    /// f in (0, 100] Hz.
    pub fn new(
        amplitude: f64,
        asymmetry: f64,
        frequency: f64,
        phase: f64,
        offset: f64,
    ) -> Result<Self> {
        finite("waveform amplitude [m or rad]", amplitude)?;
        plate_core::error::in_range(
            "waveform asymmetry",
            asymmetry,
            -1.0,
            1.0,
            "a second-harmonic ratio in [-1, 1]",
        )?;
        positive(
            "waveform frequency [Hz]",
            frequency,
            100.0,
            "a frequency in (0, 100] Hz",
        )?;
        finite("waveform phase [rad]", phase)?;
        finite("waveform offset [m or rad]", offset)?;
        Ok(Self {
            amplitude,
            asymmetry,
            frequency,
            phase,
            offset,
        })
    }

    /// A waveform that stays at zero.
    pub fn zero() -> Self {
        Self {
            amplitude: 0.0,
            asymmetry: 0.0,
            frequency: 1.0,
            phase: 0.0,
            offset: 0.0,
        }
    }

    /// (q, q̇, q̈) at time `t` \[s\].
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let w = 2.0 * PI * self.frequency;
        let ph = w * t + self.phase;
        let (s1, c1) = math::sin_cos(ph);
        let (s2, c2) = math::sin_cos(2.0 * ph);
        let (a, k) = (self.amplitude, self.asymmetry);
        (
            self.offset + a * (s1 + k * c2),
            a * w * (c1 - 2.0 * k * s2),
            -a * w * w * (s1 + 4.0 * k * c2),
        )
    }

    /// Largest |q̈| over a period \[m/s² or rad/s²\] (bounded above by
    /// `amplitude ω² (1 + 4|κ|)`; this is that bound).
    pub fn peak_acceleration_bound(&self) -> f64 {
        let w = 2.0 * PI * self.frequency;
        math::abs(self.amplitude) * w * w * (1.0 + 4.0 * math::abs(self.asymmetry))
    }
}

/// A motion of some of the six DOFs, each with its own [`Harmonic2`]; the
/// others stay at zero.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMotion {
    waves: [Option<Harmonic2>; 6],
}

impl DofMotion {
    /// No DOF moves.
    pub fn rest() -> Self {
        Self { waves: [None; 6] }
    }

    /// Adds (or replaces) the waveform of one DOF.
    pub fn with(mut self, dof: Dof, wave: Harmonic2) -> Self {
        self.waves[dof.index()] = Some(wave);
        self
    }

    /// The waveform of `dof`, if it moves.
    pub fn wave(&self, dof: Dof) -> Option<&Harmonic2> {
        self.waves[dof.index()].as_ref()
    }
}

impl PlateTrajectory6 for DofMotion {
    fn state_at(&self, t: f64) -> PlateState6 {
        let mut s = PlateState6::default();
        for dof in Dof::ALL {
            if let Some(w) = &self.waves[dof.index()] {
                let (q, qd, qdd) = w.eval(t);
                s.set(dof, q, qd, qdd);
            }
        }
        s
    }
}

/// A (X, Θ) plate trajectory seen as a six-DOF one (X → X, Θ → Θ_X).
#[derive(Clone, Copy)]
pub struct FromXTheta<'a>(pub &'a dyn plate_core::plate::PlateTrajectory);

impl PlateTrajectory6 for FromXTheta<'_> {
    fn state_at(&self, t: f64) -> PlateState6 {
        PlateState6::from_plate_state(&self.0.state_at(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_derivatives_match_finite_differences() {
        // Central differences with dt = 1e-5 s are accurate to O(dt² ω³ a)
        // ≈ 1e-8 of the amplitude at 5 Hz; 1e-5 relative is a safe margin.
        let w = Harmonic2::new(0.01, 0.25, 5.0, 0.7, 0.002).unwrap();
        let dt = 1e-5;
        for &t in &[0.0, 0.013, 0.21, 0.5] {
            let (q, qd, qdd) = w.eval(t);
            let (qp, qdp, _) = w.eval(t + dt);
            let (qm, qdm, _) = w.eval(t - dt);
            let scale = 0.01 * 2.0 * PI * 5.0;
            assert!(((qp - qm) / (2.0 * dt) - qd).abs() < 1e-5 * scale);
            assert!(((qdp - qdm) / (2.0 * dt) - qdd).abs() < 1e-5 * scale * 31.4);
            assert!(qdd.abs() <= w.peak_acceleration_bound() + 1e-12);
            assert!(q.is_finite());
        }
    }

    #[test]
    fn bad_inputs_are_rejected() {
        assert!(Harmonic2::new(0.01, 1.5, 5.0, 0.0, 0.0).is_err());
        assert!(Harmonic2::new(0.01, 0.0, 0.0, 0.0, 0.0).is_err());
        assert!(Harmonic2::new(f64::NAN, 0.0, 1.0, 0.0, 0.0).is_err());
        assert!(PlateMount::new([0.0, f64::INFINITY, 0.0]).is_err());
        assert!(PlateMount::new([11.0, 0.0, 0.0]).is_err());
        let mut s = PlateState6::default();
        s.q_ddot[4] = f64::NAN;
        assert!(PlateMount::at_origin().kinematics(&s, 9.8).is_err());
        assert!(
            PlateMount::at_origin()
                .kinematics(&PlateState6::default(), 0.0)
                .is_err()
        );
    }
}
