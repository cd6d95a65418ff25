//! # plate-core
//!
//! The physics and the control of the "dexterous hyper plate" (Higashimori,
//! Utsumi, Kaneko): a plate at the tip of a bar that moves a thin flat object
//! to any pose on itself with two motions, push/pull along the bar (X) and
//! roll about it (Θ).
//!
//! Pure math, no I/O. SI units everywhere (m, kg, s, rad). Frames: Σm is fixed
//! to the plate, origin on the bar axis at the plate's edge, x along the bar,
//! z normal to the plate; object pose (x, y, θ) is its centre of mass and
//! heading in Σm, θ counter-clockwise seen from +z.
//!
//! Layout, one idea per module:
//! - [`shape`]: disk, rectangle, convex polygon and their exact mass properties;
//! - [`patch`]: the contact patch as cells, at a chosen resolution;
//! - [`plate`]: the plate's state, its size and trajectories X(t), Θ(t);
//! - [`kinematics`]: the general rigid motion of the plate frame (the
//!   non-inertial terms: gravity, origin acceleration, Ω, Ω̇);
//! - [`pressure`]: the normal specific force and the pressure over the patch,
//!   with overhang, lift-off and fall detection;
//! - [`friction`]: the Coulomb friction wrench of the patch and the exact
//!   implicit stick-slip step (one small convex problem per step);
//! - [`model`]: the plant: state, parameters and the step;
//! - [`simulate`]: open-loop rollouts of a plate trajectory;
//! - [`fit`]: the friction coefficients fitted to a log of plate motion and
//!   observed poses;
//! - [`control`]: motion primitives, goal-set planner, sensor model and the
//!   1 kHz controller;
//! - [`error`]: the crate's one error enum.
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod control;
pub mod error;
pub mod fit;
pub mod friction;
pub mod kinematics;
pub mod math;
pub mod model;
pub mod patch;
pub mod plate;
pub mod pressure;
pub mod shape;
pub mod simulate;

pub use error::{PlateError, Result};
pub use kinematics::PlateKinematics;
pub use model::{ContactStatus, Model, ModelParams, ObjectState, StepReport};
pub use patch::{ContactPatch, PatchResolution};
pub use plate::{PlateGeometry, PlateState, PlateTrajectory, SampledTrajectory, Sinusoid};
pub use shape::{MassProperties, ObjectParams, Shape};

/// Standard gravity \[m/s²\], the default of [`ModelParams::gravity`].
pub const STANDARD_GRAVITY: f64 = 9.80665;
