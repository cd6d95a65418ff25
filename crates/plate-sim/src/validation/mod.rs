//! The validation scenarios: each runs plate-core and the rapier scene from
//! the same inputs (object, start pose, plate trajectory) and returns a
//! [`Row`] of the comparison table: plate-core's figure, rapier's figure,
//! the paper's closed form where one exists, and the tolerance.
//!
//! - [`case`]: the case, the two runners and [`both`];
//! - [`scenarios`]: the rows of the table;
//! - [`studies`]: the studies behind it;
//! - [`goal`]: the goal set in closed loop;
//! - [`report`]: the row type and its markdown and CSV.

pub mod case;
pub mod goal;
pub mod report;
pub mod scenarios;
pub mod studies;

pub use case::*;
pub use goal::*;
pub use report::*;
pub use scenarios::*;
pub use studies::*;
