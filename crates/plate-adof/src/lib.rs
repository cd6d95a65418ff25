//! # plate-adof
//!
//! Six-DOF plate motions and the computed Table I: which two
//! active DOFs (ADOFs) of a plate can manipulate a flat object on it.
//! A study on top of plate-core's physics (it steps [`plate_core::Model`]
//! with general plate-frame kinematics); nothing in plate-core depends on it.
//!
//! - [`motion`]: the plate's six DOFs (X, Y, Z, Θ_X, Θ_Y, Θ_Z), their
//!   conventions (translations along the fixed axes, intrinsic rotations
//!   about a pivot fixed in the plate) and the exact map onto
//!   [`plate_core::PlateKinematics`], which the model steps with
//!   [`plate_core::Model::step_kinematics`];
//! - [`analysis`]: the sweep over the 15 pairs of ADOFs and the decisions
//!   (f_X, f_Y, n_Z with reversibility; decoupled object DOFs; the pattern of
//!   Fig. 6) that make the computed Table I;
//! - [`tilt_controller`]: a closed-loop controller of its own for the
//!   (Θ_X, Θ_Y) plate, the other decoupled pattern (Fig. 6(h)).
//!
//! `cargo run --release -p plate-adof --example table1` prints the table.

extern crate alloc;

pub mod analysis;
pub mod motion;
pub mod tilt_controller;

pub use analysis::{
    DofEvidence, MotionSpec, PairEvidence, PaperRow, Pattern, PatternSummary, RunEnd, RunOutcome,
    SweepConfig, TableI, Thresholds, all_pairs, run_motion,
};
pub use motion::{
    Dof, DofMotion, FromXTheta, Harmonic2, PlateMount, PlateState6, PlateTrajectory6,
};
pub use tilt_controller::{
    Pulse, PulsePrediction, SlideAxis, TiltController, TiltMode, TiltParams, TiltProgress,
    TiltRecord, TiltRunResult, Wobble, run_tilt_closed_loop,
};
