//! The studies behind the table: spin friction at other slide/spin ratios,
//! rapier's representation (ball count, step, defaults) and the threshold's
//! dependence on the step.

use plate_core::Shape;

use crate::error::SimError;
use crate::layout::ContactLayout;
use crate::scene::SolverParams;
use crate::traj::ConstantAcceleration;

use super::*;

/// [`spin_friction`] at other ratios of sliding to spinning: rapier
/// matches the exact Coulomb integral for pure spin and for fast sliding,
/// and brakes the spin too weakly in between (where the slip direction at
/// a contact is neither along nor across its lever arm).
///
/// # Errors
/// Either simulator's error.
pub fn spin_study(rep: &Representation) -> Result<Vec<Row>, SimError> {
    let w = 0.75;
    [0.0, 0.01, 0.025, 0.1, 0.3]
        .iter()
        .map(|&v| {
            let mut case = Case::paper_disk([0.05, 0.0, 0.0]);
            case.velocity = [v, 0.0, w];
            let traj = ConstantAcceleration {
                x_ddot: 0.0,
                theta: 0.0,
            };
            let d = 0.001;
            let (core, rapier) = both(rep, |sim| Ok((sim.run(&case, &traj, d)?.omega[1] - w) / d))?;
            let ob = &case.object;
            let Shape::Disk { radius } = ob.shape else {
                unreachable!("the paper's object is a disk")
            };
            let layout = ContactLayout::for_shape(&ob.shape, rep.balls, rep.ball_radius)?;
            let (model, _) =
                projected_friction_model(&layout, ob.mass, ob.mass_properties().i_z, ob.mu, v, w);
            Ok(Row {
                scenario: format!("spin friction: disk sliding {v} m/s and spinning {w} rad/s"),
                quantity: "ω̇ over 1 ms [rad/s²]",
                paper: Some(exact_spin_deceleration(radius, ob.mass, ob.mu, v, w)),
                core,
                rapier,
                tolerance: Tolerance::Info,
                note: format!(
                    "representation study; K⁻¹-projected friction model: {model:.1} rad/s²"
                ),
                known_gap: None,
            })
        })
        .collect()
}

/// The representation study: the rotation rate of [`rotation_disk`] in
/// rapier for each of `reps`, against plate-core's.
///
/// # Errors
/// Either simulator's error.
pub fn representation_study(reps: &[Representation]) -> Result<Vec<Row>, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let core = run_core(&case, &traj, d)?.rate(t0, d).to_degrees();
    reps.iter()
        .map(|rep| {
            let rapier = run_rapier(&case, rep, &traj, d)?.rate(t0, d).to_degrees();
            Ok(Row {
                scenario: format!("rotation, paper disk: {}", rep.label()),
                quantity: "rotation rate [deg/s], CCW > 0",
                paper: Some(27.0),
                core,
                rapier,
                tolerance: Tolerance::Info,
                note: "representation study".into(),
                known_gap: None,
            })
        })
        .collect()
}

/// The representations of the study: ball count and step size, and the
/// rapier defaults that distort this scene (contact clustering halves the
/// rotation rate, contact recycling more than doubles it).
pub fn study_representations() -> Vec<Representation> {
    let base = Representation::default();
    let with_dt = |dt: f64| Representation {
        solver: SolverParams {
            max_dt: dt,
            ..base.solver
        },
        ..base
    };
    vec![
        Representation { balls: 50, ..base },
        Representation { balls: 300, ..base },
        with_dt(5e-4),
        with_dt(2.5e-4),
        with_dt(6.25e-5),
        Representation {
            solver: SolverParams {
                contact_clustering: true,
                ..base.solver
            },
            ..base
        },
        Representation {
            solver: SolverParams {
                contact_frequency_hz: 30.0,
                ..base.solver
            },
            ..base
        },
        Representation {
            solver: SolverParams {
                solver_iterations: 16,
                ..base.solver
            },
            ..base
        },
    ]
}

/// The x-slide threshold of [`x_threshold`] at other rapier step sizes:
/// rapier's stick creep grows with the step and lowers the apparent
/// threshold (the row's figure is rapier's; plate-core's is the same as in
/// the main row).
///
/// # Errors
/// Either simulator's error.
pub fn threshold_study(dts: &[f64]) -> Result<Vec<Row>, SimError> {
    dts.iter()
        .map(|&dt| {
            let mut rep = Representation::default();
            rep.solver.max_dt = dt;
            let mut row = x_threshold(&rep)?;
            row.scenario = format!("x-slide threshold, eq. (1): {}", rep.label());
            row.tolerance = Tolerance::Info;
            row.note = "representation study".into();
            Ok(row)
        })
        .collect()
}
