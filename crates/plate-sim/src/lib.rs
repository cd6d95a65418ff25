//! # plate-sim
//!
//! An independent rapier3d (f64) scene of the hyper plate and its object,
//! used to validate plate-core's friction model, and a plant behind the
//! `plate-wire` socket protocol.
//!
//! - [`scene`]: the rapier world (kinematic plate, object as a ball compound);
//! - [`layout`]: where the object's contact balls go, and the lamina's
//!   second moments;
//! - [`traj`]: the analytic plate trajectories of the scenarios;
//! - [`validation`]: the scenarios run in both simulators, and the table;
//! - [`plant`]: the protocol state machine and the UDP serve loop;
//! - [`error`]: the crate's one error enum.
pub mod error;
pub mod layout;
pub mod plant;
pub mod scene;
pub mod traj;
pub mod validation;

pub use error::SimError;
pub use layout::ContactLayout;
pub use plant::{Counters, Plant};
pub use scene::{Measured, PlateRect, Scene, SceneParams, SolverParams};
