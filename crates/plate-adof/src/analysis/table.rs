//! The computed Table I: the pairs' evidence, the patterns' summaries, and
//! the markdown rendering.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::motion::{Dof, PlateMount};
use plate_core::error::Result;
use plate_core::model::{Model, ModelParams};

use super::evidence::{caps, evidence};
use super::sweep::{joint_motions, run_all, single_motions};
use super::*;

/// What the members of one pattern show together.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternSummary {
    /// The pattern.
    pub pattern: Pattern,
    /// Its pairs.
    pub pairs: Vec<[Dof; 2]>,
    /// Whether every member gave the same decisions (x and y swapped as
    /// the 90° turn requires).
    pub consistent: bool,
    /// Computed "Three DOFs" (all members).
    pub three_dofs: bool,
    /// Computed "Two decoupled DOFs" (all members).
    pub two_decoupled: bool,
    /// The paper's row.
    pub paper: PaperRow,
}

impl PatternSummary {
    /// Whether the computation agrees with the paper on both columns.
    pub fn agrees(&self) -> bool {
        self.three_dofs == self.paper.three_dofs && self.two_decoupled == self.paper.two_decoupled
    }
}

/// The computed Table I.
#[derive(Debug, Clone, PartialEq)]
pub struct TableI {
    /// One row per pair, in [`all_pairs`] order (or the order asked).
    pub rows: Vec<PairEvidence>,
    /// One row per DOF that occurs in the pairs, from its single-DOF runs
    /// (in order of first use).
    pub singles: Vec<DofEvidence>,
    /// The sweep used.
    pub config: SweepConfig,
    /// Total runs simulated (single-DOF runs are shared between pairs).
    pub simulated_runs: usize,
}

impl TableI {
    /// Runs the sweep for all 15 pairs.
    pub fn compute(params: &ModelParams, mount: &PlateMount, cfg: &SweepConfig) -> Result<TableI> {
        Self::compute_pairs(params, mount, cfg, &all_pairs())
    }

    /// Runs the sweep for the given pairs (distinct DOFs in each).
    pub fn compute_pairs(
        params: &ModelParams,
        mount: &PlateMount,
        cfg: &SweepConfig,
        pairs: &[[Dof; 2]],
    ) -> Result<TableI> {
        cfg.validate()?;
        PlateMount::new(mount.pivot)?;
        let mut model = Model::new(params.clone())?;
        let (mu, g) = (params.object.mu, params.gravity);
        let rim = params.object.shape.bounding_radius();
        let mut singles: Vec<(Dof, Vec<MotionSpec>, Vec<RunOutcome>)> = Vec::new();
        let mut simulated = 0;
        let mut rows = Vec::new();
        for &pair in pairs {
            Pattern::of(pair[0], pair[1])?;
            for dof in pair {
                if !singles.iter().any(|(d, _, _)| *d == dof) {
                    let specs = single_motions(cfg, dof, mu, g);
                    let outs = run_all(&mut model, mount, cfg, &specs)?;
                    simulated += specs.len();
                    singles.push((dof, specs, outs));
                }
            }
            let joint = joint_motions(cfg, pair, mu, g);
            let outs = run_all(&mut model, mount, cfg, &joint)?;
            simulated += joint.len();
            let mut all: Vec<(&MotionSpec, &RunOutcome)> = Vec::new();
            for (d, specs, o) in &singles {
                if pair.contains(d) {
                    all.extend(specs.iter().zip(o.iter()));
                }
            }
            all.extend(joint.iter().zip(outs.iter()));
            rows.push(evidence(pair, &all, rim, &cfg.thresholds)?);
        }
        let singles = singles
            .iter()
            .map(|(dof, specs, outs)| {
                let all: Vec<(&MotionSpec, &RunOutcome)> = specs.iter().zip(outs.iter()).collect();
                let c = caps(&all, rim, &cfg.thresholds);
                DofEvidence {
                    dof: *dof,
                    runs: specs.len(),
                    discarded: c.discarded,
                    velocity_min: c.velocity_min,
                    velocity_max: c.velocity_max,
                    generates: c.generates,
                    radial_velocity: c.radial_velocity,
                    decoupled: c.decoupled,
                }
            })
            .collect();
        Ok(TableI {
            rows,
            singles,
            config: cfg.clone(),
            simulated_runs: simulated,
        })
    }

    /// The row of `pair` (either order), if computed.
    pub fn row(&self, a: Dof, b: Dof) -> Option<&PairEvidence> {
        self.rows
            .iter()
            .find(|r| (r.pair[0] == a && r.pair[1] == b) || (r.pair[0] == b && r.pair[1] == a))
    }

    /// Per pattern present in the table: its members' joint decisions and
    /// the paper's row.
    pub fn patterns(&self) -> Vec<PatternSummary> {
        let mut out = Vec::new();
        for p in Pattern::ALL {
            let members: Vec<&PairEvidence> = self.rows.iter().filter(|r| r.pattern == p).collect();
            if members.is_empty() {
                continue;
            }
            // Each member's decisions, x and y swapped, must equal those of
            // its image under the 90° turn (itself for (X, Y), (Z, Θ_Z),
            // (Θ_X, Θ_Y)), when that image was computed.
            let consistent =
                members.iter().all(
                    |m| match self.row(m.pair[0].swapped(), m.pair[1].swapped()) {
                        Some(image) => image.signature(false) == m.signature(true),
                        None => true,
                    },
                );
            out.push(PatternSummary {
                pattern: p,
                pairs: members.iter().map(|m| m.pair).collect(),
                consistent,
                three_dofs: members.iter().all(|m| m.three_dofs),
                two_decoupled: members.iter().all(|m| m.two_decoupled),
                paper: p.paper(),
            });
        }
        out
    }

    /// The table as markdown: one row per pair with the evidence, then one
    /// row per pattern against the paper.
    pub fn to_markdown(&self) -> String {
        let yes = |b: bool| if b { "○" } else { "×" };
        let mut s = String::new();
        if !self.singles.is_empty() {
            s.push_str("| one ADOF | runs (discarded) | v_x [mm/s] | v_y [mm/s] | ω [deg/s] | f_X | f_Y | n_Z | ρ̇ from Θ_Z axis [mm/s] | decoupled x / y / θ | paper (Fig. 5) |\n");
            s.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
            for d in &self.singles {
                let range = |i: usize, k: f64| {
                    format!(
                        "{:+.1} … {:+.1}",
                        d.velocity_min[i] * k,
                        d.velocity_max[i] * k
                    )
                };
                s.push_str(&format!(
                    "| {} | {} ({}) | {} | {} | {} | {} | {} | {} | {:+.1} … {:+.1} | {} / {} / {} | {} |\n",
                    d.dof.name(),
                    d.runs,
                    d.discarded,
                    range(0, 1e3),
                    range(1, 1e3),
                    range(2, 180.0 / PI),
                    yes(d.generates[0]),
                    yes(d.generates[1]),
                    yes(d.generates[2]),
                    d.radial_velocity[0] * 1e3,
                    d.radial_velocity[1] * 1e3,
                    yes(d.decoupled[0]),
                    yes(d.decoupled[1]),
                    yes(d.decoupled[2]),
                    d.paper_vector(),
                ));
            }
            s.push('\n');
        }
        s.push_str("| Fig. 6 | ADOFs | runs (discarded) | v_x [mm/s] | v_y [mm/s] | ω [deg/s] | f_X | f_Y | n_Z | to/from Θ_Z axis, ρ̇ [mm/s] | decoupled x / y / θ (best coupling −,+) | Three DOFs | Two decoupled |\n");
        s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for r in &self.rows {
            let range = |i: usize, k: f64| {
                format!(
                    "{:+.1} … {:+.1}",
                    r.velocity_min[i] * k,
                    r.velocity_max[i] * k
                )
            };
            let coup = |i: usize| {
                let f = |c: f64| {
                    if c.is_finite() {
                        format!("{c:.3}")
                    } else {
                        String::from("–")
                    }
                };
                format!(
                    "{} ({}, {})",
                    yes(r.decoupled[i]),
                    f(r.coupling[i][0]),
                    f(r.coupling[i][1])
                )
            };
            let radial = format!(
                "{} ({:+.1} … {:+.1})",
                yes(r.radial_reversible),
                r.radial_velocity[0] * 1e3,
                r.radial_velocity[1] * 1e3
            );
            s.push_str(&format!(
                "| {} | {}, {} | {} ({}) | {} | {} | {} | {} | {} | {} | {} | {} / {} / {} | {} | {} |\n",
                r.pattern.label(),
                r.pair[0].name(),
                r.pair[1].name(),
                r.runs,
                r.discarded,
                range(0, 1e3),
                range(1, 1e3),
                range(2, 180.0 / PI),
                yes(r.generates[0]),
                yes(r.generates[1]),
                yes(r.generates[2]),
                radial,
                coup(0),
                coup(1),
                coup(2),
                yes(r.three_dofs),
                yes(r.two_decoupled),
            ));
        }
        s.push_str("\n| Fig. 6 | pairs | members agree | Three DOFs: model / paper | Two decoupled: model / paper | agrees with Table I |\n");
        s.push_str("|---|---|---|---|---|---|\n");
        for p in self.patterns() {
            let names: Vec<String> = p
                .pairs
                .iter()
                .map(|q| format!("({}, {})", q[0].name(), q[1].name()))
                .collect();
            s.push_str(&format!(
                "| {} | {} | {} | {} / {} | {} / {} | {} |\n",
                p.pattern.label(),
                names.join(" "),
                if p.consistent { "yes" } else { "NO" },
                yes(p.three_dofs),
                yes(p.paper.three_dofs),
                yes(p.two_decoupled),
                yes(p.paper.two_decoupled),
                if p.agrees() { "yes" } else { "**no**" },
            ));
        }
        s
    }
}
