//! The plant: a thin object on the moving plate, stepped with exact
//! stick-slip friction.

use alloc::vec;
use alloc::vec::Vec;

use crate::error::{PlateError, Result, finite, in_range, positive};
use crate::friction::{FrictionCells, FrictionSolver, SolverParams};
use crate::kinematics::PlateKinematics;
use crate::math;
use crate::patch::{ContactPatch, PatchResolution};
use crate::plate::{PlateGeometry, PlateState};
use crate::pressure::{NormalField, friction_limits};
use crate::shape::{MassProperties, ObjectParams, Shape};

/// Everything the model needs, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelParams {
    /// The object.
    pub object: ObjectParams,
    /// The plate's extent.
    pub plate: PlateGeometry,
    /// Gravitational acceleration \[m/s²\] (default 9.80665, range (0, 100]).
    pub gravity: f64,
    /// Patch resolution (default [`PatchResolution::default`]).
    pub resolution: PatchResolution,
    /// Friction solver tolerances.
    pub solver: SolverParams,
}

impl ModelParams {
    /// The paper's setup (Sec. VI-A): a disk of 48 g, r = 34 mm, μ = 0.6 on
    /// the 100 mm × 100 mm plate, standard gravity.
    pub fn paper_disk() -> Self {
        Self {
            object: ObjectParams {
                shape: Shape::Disk { radius: 0.034 },
                mass: 0.048,
                mu: 0.6,
                mu_static: None,
            },
            plate: PlateGeometry::default(),
            gravity: crate::STANDARD_GRAVITY,
            resolution: PatchResolution::default(),
            solver: SolverParams::default(),
        }
    }

    /// The same plate, gravity and resolution with another object.
    pub fn with_object(object: ObjectParams) -> Self {
        Self {
            object,
            ..Self::paper_disk()
        }
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        self.object.validate()?;
        self.plate.validate()?;
        positive(
            "gravity [m/s^2]",
            self.gravity,
            100.0,
            "a gravity in (0, 100] m/s^2",
        )?;
        self.resolution.validate()?;
        positive(
            "solver velocity_tolerance [m/s]",
            self.solver.velocity_tolerance,
            1e-3,
            "a tolerance in (0, 1e-3] m/s",
        )?;
        in_range(
            "solver relative_tolerance",
            self.solver.relative_tolerance,
            0.0,
            1e-3,
            "a relative tolerance in [0, 1e-3]",
        )?;
        if self.solver.max_iterations == 0 || self.solver.max_iterations > 1000 {
            return Err(PlateError::OutOfRange {
                name: "solver max_iterations",
                value: self.solver.max_iterations as f64,
                expected: "an iteration cap in 1..=1000",
            });
        }
        Ok(())
    }
}

/// The object's state: pose in Σm and velocity relative to the plate.
///
/// θ is not wrapped: it counts whole turns, so a turning rate can be read
/// off directly.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ObjectState {
    /// Centre of mass x in Σm \[m\].
    pub x: f64,
    /// Centre of mass y in Σm \[m\].
    pub y: f64,
    /// Heading, counter-clockwise from x_m \[rad\].
    pub theta: f64,
    /// ẋ relative to the plate \[m/s\].
    pub vx: f64,
    /// ẏ relative to the plate \[m/s\].
    pub vy: f64,
    /// ω relative to the plate \[rad/s\].
    pub omega: f64,
}

impl ObjectState {
    /// An object at rest on the plate at (x, y, θ).
    pub fn at_rest(x: f64, y: f64, theta: f64) -> Self {
        Self {
            x,
            y,
            theta,
            ..Default::default()
        }
    }

    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<()> {
        finite("object x [m]", self.x)?;
        finite("object y [m]", self.y)?;
        finite("object theta [rad]", self.theta)?;
        finite("object vx [m/s]", self.vx)?;
        finite("object vy [m/s]", self.vy)?;
        finite("object omega [rad/s]", self.omega)?;
        Ok(())
    }
}

/// How the object met the plate during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactStatus {
    /// No relative motion: friction held (V⁺ = 0 exactly).
    Stick,
    /// Sliding and/or turning relative to the plate.
    Slip,
    /// Negative pressure somewhere (tipping over an edge or lifting off):
    /// outside the model's validity (paper Assumption 4); friction used the
    /// positive part of the pressure.
    LiftOff,
    /// The centre of mass is off the plate: the object fell. The state is
    /// frozen from then on.
    Fell,
}

/// What happened during one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Contact status.
    pub status: ContactStatus,
    /// Total normal force \[N\].
    pub normal_force: f64,
    /// Smallest pressure over the supported patch \[Pa\] (negative on lift-off).
    pub min_pressure: f64,
    /// Friction force on the object in Σm \[N\] (the impulse of the step / h).
    pub friction_force: [f64; 2],
    /// Friction moment about the centre of mass, counter-clockwise \[N m\].
    pub friction_moment: f64,
    /// Friction solver iterations.
    pub iterations: u32,
    /// Whether the friction solver met its tolerance.
    pub converged: bool,
}

/// The plant: an object on the plate, its contact patch, and the friction
/// solver with its scratch space (so a step allocates nothing).
#[derive(Debug, Clone)]
pub struct Model {
    params: ModelParams,
    mass: MassProperties,
    patch: ContactPatch,
    length: f64,
    solver: FrictionSolver,
    fallen: bool,
    rx: Vec<f64>,
    ry: Vec<f64>,
    sx: Vec<f64>,
    sy: Vec<f64>,
    limit: Vec<f64>,
    limit_static: Vec<f64>,
    on_plate: Vec<bool>,
}

/// Longest step accepted \[s\].
const MAX_STEP_S: f64 = 0.01;

impl Model {
    /// Validates the parameters and cuts the contact patch.
    pub fn new(params: ModelParams) -> Result<Self> {
        params.validate()?;
        let patch = ContactPatch::new(&params.object.shape, params.resolution)?;
        let n = patch.len();
        Ok(Self {
            mass: params.object.mass_properties(),
            length: params.object.shape.bounding_radius(),
            solver: FrictionSolver::new(params.solver),
            params,
            patch,
            fallen: false,
            rx: vec![0.0; n],
            ry: vec![0.0; n],
            sx: vec![0.0; n],
            sy: vec![0.0; n],
            limit: vec![0.0; n],
            limit_static: vec![0.0; n],
            on_plate: vec![true; n],
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// Exact mass properties of the object.
    pub fn mass_properties(&self) -> &MassProperties {
        &self.mass
    }

    /// The contact patch (body frame).
    pub fn patch(&self) -> &ContactPatch {
        &self.patch
    }

    /// Whether the object has fallen off the plate.
    pub fn has_fallen(&self) -> bool {
        self.fallen
    }

    /// Forgets the solver's warm starts and the fall flag (for a new run).
    pub fn reset(&mut self) {
        self.solver.reset();
        self.fallen = false;
    }

    /// One implicit step of length `h` \[s\], in (0, 0.01]. `plate` is the
    /// plate's state at the END of the step (backward Euler). Allocation-free.
    pub fn step(
        &mut self,
        state: &mut ObjectState,
        plate: &PlateState,
        h: f64,
    ) -> Result<StepReport> {
        plate.validate()?;
        let kin = PlateKinematics::from_plate_state(plate, self.params.gravity);
        self.step_kinematics(state, &kin, h)
    }

    /// One step under a general plate-frame motion (six-DOF plates).
    pub fn step_kinematics(
        &mut self,
        state: &mut ObjectState,
        kin: &PlateKinematics,
        h: f64,
    ) -> Result<StepReport> {
        positive("step h [s]", h, MAX_STEP_S, "a step in (0, 0.01] s")?;
        state.validate()?;
        if !kin.is_finite() {
            return Err(PlateError::NonFinite {
                name: "plate kinematics",
                value: f64::NAN,
            });
        }
        let geometry = self.params.plate;
        if self.fallen || !geometry.contains(state.x, state.y) {
            return Ok(self.fall(state));
        }
        let m = self.mass.mass;
        let iz = self.mass.i_z;
        let l = self.length;
        let (s, c) = math::sin_cos(state.theta);
        let n = self.patch.len();
        let inv_l = 1.0 / l;
        let cells = self.patch.x[..n].iter().zip(&self.patch.y[..n]);
        let out = self.rx[..n]
            .iter_mut()
            .zip(&mut self.ry[..n])
            .zip(&mut self.sx[..n])
            .zip(&mut self.sy[..n])
            .zip(&mut self.on_plate[..n]);
        let mut all_on = true;
        for ((&bx, &by), ((((rx, ry), sx), sy), on)) in cells.zip(out) {
            let x = c * bx - s * by;
            let y = s * bx + c * by;
            *rx = x;
            *ry = y;
            *sx = x * inv_l;
            *sy = y * inv_l;
            *on = geometry.contains(state.x + x, state.y + y);
            all_on &= *on;
        }
        // The non-contact specific force is affine in the offset ρ (with the
        // point's velocity V_t + ω ẑ×ρ): sample it at ρ = 0, L x̂, L ŷ.
        let b_at = |rho: [f64; 2]| {
            let r = [state.x + rho[0], state.y + rho[1]];
            let v = [
                state.vx - state.omega * rho[1],
                state.vy + state.omega * rho[0],
            ];
            kin.specific_force(r, v)
        };
        let b0 = b_at([0.0, 0.0]);
        let bx = b_at([l, 0.0]);
        let by = b_at([0.0, l]);
        let field = NormalField {
            alpha: -b0.z,
            beta_x: -(bx.z - b0.z) / l,
            beta_y: -(by.z - b0.z) / l,
        };
        let summary = friction_limits(
            field,
            m,
            self.mass.area,
            self.params.object.mu,
            &self.rx,
            &self.ry,
            &self.patch.area,
            if all_on { None } else { Some(&self.on_plate) },
            &mut self.limit,
        );
        // In-plane body force: F = m b_t(0); moment about the centre of mass
        // of the linear part B ρ: B_yx I_y − B_xy I_x + (B_yy − B_xx) I_xy.
        let (bxx, byx) = ((bx.x - b0.x) / l, (bx.y - b0.y) / l);
        let (bxy, byy) = ((by.x - b0.x) / l, (by.y - b0.y) / l);
        let th = state.theta;
        let moment =
            byx * self.mass.i_y(th) - bxy * self.mass.i_x(th) + (byy - bxx) * self.mass.i_xy(th);
        let z_free = [
            state.vx + h * b0.x,
            state.vy + h * b0.y,
            l * (state.omega + h * moment / iz),
        ];
        let mass = [m, m, iz / (l * l)];
        let cells = FrictionCells {
            x: &self.sx,
            y: &self.sy,
            limit: &self.limit,
        };
        let mu_static = self.params.object.static_friction();
        let at_rest = state.vx == 0.0 && state.vy == 0.0 && state.omega == 0.0;
        let r = if at_rest && mu_static > self.params.object.mu {
            // At rest with static friction above kinetic: the stick test uses
            // the static limits μ_s pᵢAᵢ, a break-away slides on the kinetic.
            friction_limits(
                field,
                m,
                self.mass.area,
                mu_static,
                &self.rx,
                &self.ry,
                &self.patch.area,
                if all_on { None } else { Some(&self.on_plate) },
                &mut self.limit_static,
            );
            let static_cells = FrictionCells {
                x: &self.sx,
                y: &self.sy,
                limit: &self.limit_static,
            };
            self.solver
                .solve_from_rest(&cells, &static_cells, mass, z_free, h)
        } else {
            self.solver.solve(&cells, mass, z_free, h)
        };
        let z = r.z;
        if !(z[0].is_finite() && z[1].is_finite() && z[2].is_finite()) {
            // Never hand a non-finite state on (only reachable with absurd,
            // overflowing inputs); the state is left as it was.
            return Err(PlateError::SolverDiverged {
                iterations: r.iterations,
                residual: f64::NAN,
            });
        }
        let report = StepReport {
            status: if summary.lift_off {
                ContactStatus::LiftOff
            } else if r.stuck {
                ContactStatus::Stick
            } else {
                ContactStatus::Slip
            },
            normal_force: summary.normal_force,
            min_pressure: summary.min_pressure,
            friction_force: [m * (z[0] - z_free[0]) / h, m * (z[1] - z_free[1]) / h],
            friction_moment: iz * (z[2] - z_free[2]) / (l * h),
            iterations: r.iterations,
            converged: r.converged,
        };
        state.vx = z[0];
        state.vy = z[1];
        state.omega = z[2] / l;
        state.x += h * state.vx;
        state.y += h * state.vy;
        state.theta += h * state.omega;
        if !geometry.contains(state.x, state.y) {
            return Ok(self.fall(state));
        }
        Ok(report)
    }

    fn fall(&mut self, state: &mut ObjectState) -> StepReport {
        self.fallen = true;
        state.vx = 0.0;
        state.vy = 0.0;
        state.omega = 0.0;
        StepReport {
            status: ContactStatus::Fell,
            normal_force: 0.0,
            min_pressure: 0.0,
            friction_force: [0.0; 2],
            friction_moment: 0.0,
            iterations: 0,
            converged: true,
        }
    }

    /// The friction wrench (f_x, f_y, n_ccw) of the patch for an object at
    /// `state` sliding with its velocity, under `plate`, WITHOUT stepping:
    /// the oracle for the paper's eqs. (6) and (8).
    pub fn sliding_friction(
        &mut self,
        state: &ObjectState,
        plate: &PlateState,
    ) -> Result<[f64; 3]> {
        let mut probe = *state;
        // A zero-length look: fill the cell limits via a step on a copy of the
        // model, then evaluate the wrench at the given velocity.
        let mut copy = self.clone();
        copy.step(&mut probe, plate, 1e-9)?;
        let cells = FrictionCells {
            x: &copy.sx,
            y: &copy.sy,
            limit: &copy.limit,
        };
        let l = self.length;
        let w = crate::friction::sliding_wrench(&cells, [state.vx, state.vy, l * state.omega]);
        Ok([w[0], w[1], w[2] * l])
    }
}
