//! The evidence: what the runs of a pair (or of one DOF) show, decided
//! against the thresholds.

use alloc::string::String;

use crate::motion::Dof;
use plate_core::error::Result;
use plate_core::math;

use super::*;

/// The computed evidence for one pair of ADOFs. Object DOFs are indexed
/// x = 0, y = 1, θ = 2.
#[derive(Debug, Clone, PartialEq)]
pub struct PairEvidence {
    /// The two active DOFs.
    pub pair: [Dof; 2],
    /// Its pattern of Fig. 6.
    pub pattern: Pattern,
    /// Motions tried (each DOF alone, and both).
    pub runs: usize,
    /// Runs discarded: lift-off, tipping or a fall within the first period.
    pub discarded: usize,
    /// Smallest mean velocity per object DOF (x, y \[m/s\], θ \[rad/s\]).
    pub velocity_min: [f64; 3],
    /// Largest mean velocity per object DOF.
    pub velocity_max: [f64; 3],
    /// The motions behind `velocity_min` and `velocity_max`.
    pub extreme_motions: [[String; 2]; 3],
    /// f_X, f_Y, n_Z generated with reversibility.
    pub generates: [bool; 3],
    /// Smallest and largest mean rate of change of the distance from the
    /// pivot's vertical (the Θ_Z axis) \[m/s\].
    pub radial_velocity: [f64; 2],
    /// Whether the object can be moved both towards and away from that axis.
    pub radial_reversible: bool,
    /// Per object DOF and sign (negative, positive): the smallest coupling
    /// ratio of a run that moved it at least the minimum travel that way
    /// (+∞ if none did).
    pub coupling: [[f64; 2]; 3],
    /// The motions behind `coupling`.
    pub coupling_motions: [[String; 2]; 3],
    /// Object DOFs that can be driven decoupled, both ways.
    pub decoupled: [bool; 3],
    /// f_X, f_Y and n_Z and every in-plane direction (Table I, "Three DOFs").
    pub three_dofs: bool,
    /// Three DOFs and at least two decoupled (Table I, last column).
    pub two_decoupled: bool,
}

impl PairEvidence {
    /// The decision signature with x and y swapped (for comparing the two
    /// members of a pattern).
    pub(super) fn signature(&self, swap: bool) -> ([bool; 3], [bool; 3], bool, bool) {
        let s = |a: [bool; 3]| if swap { [a[1], a[0], a[2]] } else { a };
        (
            s(self.generates),
            s(self.decoupled),
            self.three_dofs,
            self.two_decoupled,
        )
    }
}

/// The computed evidence for one ADOF alone (the paper's Fig. 5), from the
/// single-DOF runs of the sweep. Object DOFs x = 0, y = 1, θ = 2.
#[derive(Debug, Clone, PartialEq)]
pub struct DofEvidence {
    /// The active DOF.
    pub dof: Dof,
    /// Motions tried.
    pub runs: usize,
    /// Runs discarded (lift-off, tipping or a fall within the first period).
    pub discarded: usize,
    /// Smallest mean velocity per object DOF (x, y \[m/s\], θ \[rad/s\]).
    pub velocity_min: [f64; 3],
    /// Largest mean velocity per object DOF.
    pub velocity_max: [f64; 3],
    /// f_X, f_Y, n_Z generated with reversibility.
    pub generates: [bool; 3],
    /// Smallest and largest rate of change of the distance from the Θ_Z
    /// axis \[m/s\].
    pub radial_velocity: [f64; 2],
    /// Object DOFs driven decoupled, both ways.
    pub decoupled: [bool; 3],
}

impl DofEvidence {
    /// The paper's force vector for this ADOF alone (Fig. 5): u_X, u_Y, u_Z,
    /// u_Y(u_XYn), u_X(u_XYn), u*_XYn.
    pub fn paper_vector(&self) -> &'static str {
        match self.dof {
            Dof::X => "u_X",
            Dof::Y => "u_Y",
            Dof::Z => "u_Z",
            Dof::ThetaX => "u_Y (u_XYn)",
            Dof::ThetaY => "u_X (u_XYn)",
            Dof::ThetaZ => "u*_XYn",
        }
    }
}

/// Decides a pair's evidence from its runs.
pub(super) fn evidence(
    pair: [Dof; 2],
    runs: &[(&MotionSpec, &RunOutcome)],
    rim: f64,
    th: &Thresholds,
) -> Result<PairEvidence> {
    let c = caps(runs, rim, th);
    let three_dofs = c.generates.iter().all(|&g| g) && c.radial_reversible;
    let two_decoupled = three_dofs && c.decoupled.iter().filter(|&&d| d).count() >= 2;
    Ok(PairEvidence {
        pair,
        pattern: Pattern::of(pair[0], pair[1])?,
        runs: runs.len(),
        discarded: c.discarded,
        velocity_min: c.velocity_min,
        velocity_max: c.velocity_max,
        extreme_motions: c.extreme_motions,
        generates: c.generates,
        radial_velocity: c.radial_velocity,
        radial_reversible: c.radial_reversible,
        coupling: c.coupling,
        coupling_motions: c.coupling_motions,
        decoupled: c.decoupled,
        three_dofs,
        two_decoupled,
    })
}

/// What a set of runs shows, before any pair-level decision.
pub(super) struct Caps {
    pub(super) discarded: usize,
    pub(super) velocity_min: [f64; 3],
    pub(super) velocity_max: [f64; 3],
    pub(super) extreme_motions: [[String; 2]; 3],
    pub(super) generates: [bool; 3],
    pub(super) radial_velocity: [f64; 2],
    pub(super) radial_reversible: bool,
    pub(super) coupling: [[f64; 2]; 3],
    pub(super) coupling_motions: [[String; 2]; 3],
    pub(super) decoupled: [bool; 3],
}

pub(super) fn caps(runs: &[(&MotionSpec, &RunOutcome)], rim: f64, th: &Thresholds) -> Caps {
    let scale = [1.0, 1.0, rim];
    let mut vmin = [f64::INFINITY; 3];
    let mut vmax = [f64::NEG_INFINITY; 3];
    let mut ext: [[String; 2]; 3] = Default::default();
    let mut coupling = [[f64::INFINITY; 2]; 3];
    let mut cmot: [[String; 2]; 3] = Default::default();
    let (mut rmin, mut rmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut discarded = 0;
    for (spec, out) in runs {
        if !out.is_valid() {
            discarded += 1;
            continue;
        }
        let v = out.mean_velocity();
        for i in 0..3 {
            if v[i] < vmin[i] {
                vmin[i] = v[i];
                ext[i][0] = spec.describe();
            }
            if v[i] > vmax[i] {
                vmax[i] = v[i];
                ext[i][1] = spec.describe();
            }
            let travel = out.displacement[i] * scale[i];
            if math::abs(travel) >= th.min_travel {
                let worst = (0..3)
                    .filter(|&j| j != i)
                    .map(|j| out.excursion[j] * scale[j])
                    .fold(0.0f64, f64::max);
                let ratio = worst / math::abs(travel);
                let side = usize::from(travel > 0.0);
                if ratio < coupling[i][side] {
                    coupling[i][side] = ratio;
                    cmot[i][side] = spec.describe();
                }
            }
        }
        let vr = out.radial / out.duration;
        if vr < rmin {
            rmin = vr;
        }
        if vr > rmax {
            rmax = vr;
        }
    }
    if vmin[0] > vmax[0] {
        // No valid run at all: report zeros rather than infinities.
        vmin = [0.0; 3];
        vmax = [0.0; 3];
    }
    let vth = [th.velocity, th.velocity, th.velocity / rim];
    let generates: [bool; 3] = core::array::from_fn(|i| vmax[i] >= vth[i] && vmin[i] <= -vth[i]);
    let decoupled: [bool; 3] =
        core::array::from_fn(|i| coupling[i][0] <= th.coupling && coupling[i][1] <= th.coupling);
    if rmin > rmax {
        (rmin, rmax) = (0.0, 0.0);
    }
    let radial_reversible = rmax >= th.velocity && rmin <= -th.velocity;
    Caps {
        discarded,
        velocity_min: vmin,
        velocity_max: vmax,
        extreme_motions: ext,
        generates,
        radial_velocity: [rmin, rmax],
        radial_reversible,
        coupling,
        coupling_motions: cmot,
        decoupled,
    }
}
