//! Six-DOF plate motions and the computed Table I: which two
//! active DOFs (ADOFs) of a plate can manipulate a flat object on it.
//!
//! - [`motion`]: the plate's six DOFs (X, Y, Z, Θ_X, Θ_Y, Θ_Z), their
//!   conventions (translations along the fixed axes, intrinsic rotations
//!   about a pivot fixed in the plate) and the exact map onto
//!   [`crate::PlateKinematics`], which the model steps with
//!   [`crate::Model::step_kinematics`];
//! - [`analysis`]: the sweep over the 15 pairs of ADOFs and the decisions
//!   (f_X, f_Y, n_Z with reversibility; decoupled object DOFs; the pattern of
//!   Fig. 6) that make the computed Table I;
//! - [`tilt_controller`]: a closed-loop controller of its own for the
//!   (Θ_X, Θ_Y) plate, the other decoupled pattern (Fig. 6(h)).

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
    Pulse, SlideAxis, TiltController, TiltMode, TiltParams, TiltProgress, TiltRecord,
    TiltRunResult, Wobble, run_tilt_closed_loop,
};
