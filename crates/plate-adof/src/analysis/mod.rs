//! The computed Table I: for each of the 15 pairs of active plate DOFs,
//! which object motions it can produce.
//!
//! # Method
//!
//! For a pair (q₁, q₂) the sweep drives the model with every motion of a
//! fixed, finite family ([`SweepConfig`]): each DOF alone, and both together,
//! each DOF with a [`Harmonic2`](crate::motion::Harmonic2) waveform (sinusoid or with a second harmonic
//! of either sign, which makes the motion asymmetric), at a few frequencies
//! and amplitudes, with the second DOF at several phases relative to the
//! first. Every run starts from rest at the same pose near the plate centre
//! and lasts whole periods; its outcome ([`RunOutcome`]) is the object's net
//! displacement over those periods and its largest excursion on each object
//! DOF (x, y, θ). A run in which the object lifts off, tips or falls
//! (outside the paper's Assumption 4) counts only up to the last whole period
//! before it; if that is none, the run is discarded.
//!
//! From the outcomes, per pair ([`PairEvidence`]):
//!
//! - **f_X, f_Y, n_Z generated, with reversibility**: some run moves the
//!   object on that DOF at a mean velocity of at least
//!   [`Thresholds::velocity`] (θ: that velocity at the object's rim) in the
//!   positive AND some run in the negative direction;
//! - **towards and away from the Θ_Z axis**: some run moves the centre of
//!   mass towards the pivot's vertical, and some away from it, at the
//!   threshold velocity. The paper's point about Θ_Z (its centrifugal force
//!   "has no reversibility") is about exactly this direction; testing x and y
//!   alone would miss it, because a push away from the axis combined with
//!   the reversible tangential (Euler) push of Θ̈_Z gives both signs of x and
//!   y at a generic point;
//! - **decoupled object DOF**: for each sign, some run moves that DOF by at
//!   least [`Thresholds::min_travel`] (θ at the rim) while the largest
//!   excursion of each other DOF stays within [`Thresholds::coupling`] times
//!   that travel;
//! - **three DOFs** (Table I's column): f_X, f_Y and n_Z all generated, and
//!   the object movable both towards and away from the Θ_Z axis;
//! - **two decoupled DOFs** (its last column, which the paper grants only to
//!   patterns that also have three DOFs: (X, Y) drives x and y decoupled but
//!   cannot turn the object, and is × there): three DOFs and at least two
//!   decoupled object DOFs.
//!
//! The same decisions on the single-DOF runs alone give the one-ADOF table
//! of the paper's Fig. 5 ([`DofEvidence`], [`TableI::singles`]).
//!
//! # Findings (the paper's disk, [`SweepConfig::standard`])
//!
//! Agreement with Table I on (a), (b), (c), (e), (g), (h), (i). On (d) and
//! (f) the model finds no n_Z and no force across the slope, to round-off:
//! with one tilt DOF (plus a translation along its slope direction, or
//! along the normal) every non-contact force lies in the plane of the slope
//! direction and the normal and varies along the slope direction only, so
//! the problem is mirror-symmetric about the line through the centre of mass
//! along the slope, and so is the disk: it can neither turn nor drift
//! across. The paper's u_XYn for one tilt needs sliding ACROSS the pressure
//! gradient its Θ̈ makes (eq. (6) is sliding along x under a y-gradient);
//! a single tilt slides the object along it. An object without that mirror
//! symmetry (a rectangle at 30°) does turn, see the `table1` example.
//!
//! The pair's pattern of Fig. 6 is its class under the 90° turn of the plate
//! that maps x to y ([`Pattern::of`]); [`TableI::patterns`] checks that the
//! computed evidence of the members of each pattern agrees under that turn.

mod evidence;
mod paper;
mod sweep;
mod table;

pub use evidence::{DofEvidence, PairEvidence};
pub use paper::{PaperRow, Pattern, all_pairs};
pub use sweep::{MotionSpec, RunEnd, RunOutcome, SweepConfig, Thresholds, run_motion};
pub use table::{PatternSummary, TableI};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Dof;

    #[test]
    fn fifteen_pairs_fall_into_nine_patterns_as_in_table_i() {
        let mut count = [0usize; 9];
        for p in all_pairs() {
            let pat = Pattern::of(p[0], p[1]).unwrap();
            assert_eq!(pat, Pattern::of(p[1], p[0]).unwrap());
            // The 90° turn keeps the pattern.
            assert_eq!(pat, Pattern::of(p[0].swapped(), p[1].swapped()).unwrap());
            count[Pattern::ALL.iter().position(|&q| q == pat).unwrap()] += 1;
        }
        assert_eq!(count, [1, 2, 2, 2, 2, 2, 1, 1, 2]);
        assert!(Pattern::of(Dof::X, Dof::X).is_err());
    }

    #[test]
    fn bad_sweeps_are_rejected() {
        let mut c = SweepConfig::standard();
        c.frequencies_hz = alloc::vec![3.0]; // 333.3 steps per period
        assert!(c.validate().is_err());
        let mut c = SweepConfig::standard();
        c.phases.clear();
        assert!(c.validate().is_err());
        let mut c = SweepConfig::standard();
        c.thresholds.coupling = 0.0;
        assert!(c.validate().is_err());
        assert!(SweepConfig::standard().validate().is_ok());
    }
}
