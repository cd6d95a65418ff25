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
use crate::pressure::{NormalField, PressureSummary, friction_limits, no_tension_limits};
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
                com_height: 0.0,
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
    /// Centre of pressure: where the normal force acts, as an offset from
    /// the centre of mass in Σm \[m\] (for an object with thickness it moves
    /// against the in-plane force the contact applies, by h·F/N).
    pub centre_of_pressure: [f64; 2],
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
    /// A bound on every cell's distance from the centre of mass, with room
    /// for the rounding of the rotated offsets \[m\].
    reach: f64,
    solver: FrictionSolver,
    fallen: bool,
    rx: Vec<f64>,
    ry: Vec<f64>,
    sx: Vec<f64>,
    sy: Vec<f64>,
    limit: Vec<f64>,
    limit_static: Vec<f64>,
    on_plate: Vec<bool>,
    in_contact: Vec<bool>,
}

/// The normal field tilted by the moment of an in-plane contact force `f`
/// \[N\] applied `height` \[m\] below the centre of mass: the pressure's
/// moments about the centre of mass change by −h f (moment balance of a body
/// that does not tilt), carried by a linear term γ·ρ with
/// `[[I_y, I_xy], [I_xy, I_x]] γ = −h f` (`moments` = \[I_x, I_y, I_xy\] at the
/// heading).
fn tilted_field(field: NormalField, height: f64, f: [f64; 2], moments: [f64; 3]) -> NormalField {
    let [i_x, i_y, i_xy] = moments;
    let det = i_y * i_x - i_xy * i_xy;
    let (rx, ry) = (-height * f[0], -height * f[1]);
    NormalField {
        alpha: field.alpha,
        beta_x: field.beta_x + (i_x * rx - i_xy * ry) / det,
        beta_y: field.beta_y + (i_y * ry - i_xy * rx) / det,
    }
}

/// Centre of pressure of the full field `(m/A) a_n` (offset from the centre
/// of mass, Σm \[m\]): its moments ∫ρ a_n dm over the normal force m a_n(0).
fn centre_of_pressure(field: NormalField, mass: f64, moments: [f64; 3]) -> [f64; 2] {
    let [i_x, i_y, i_xy] = moments;
    if !math::is_positive(field.alpha) {
        return [0.0; 2];
    }
    let mx = field.beta_x * i_y + field.beta_y * i_xy;
    let my = field.beta_x * i_xy + field.beta_y * i_x;
    let n = mass * field.alpha;
    [mx / n, my / n]
}

/// Longest step accepted \[s\].
const MAX_STEP_S: f64 = 0.01;

impl Model {
    /// Validates the parameters and cuts the contact patch.
    pub fn new(params: ModelParams) -> Result<Self> {
        params.validate()?;
        let patch = ContactPatch::new(&params.object.shape, params.resolution)?;
        let n = patch.len();
        let reach = (0..n)
            .map(|i| math::hypot(patch.x[i], patch.y[i]))
            .fold(0.0, f64::max);
        Ok(Self {
            reach: reach * (1.0 + 1e-9),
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
            in_contact: vec![true; n],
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

    /// Sets the friction coefficient μ without re-cutting the patch
    /// (allocation-free; for a controller that re-plans with its estimate).
    /// μ must be finite and in \[0, 5\], as for [`ObjectParams`].
    pub fn set_mu(&mut self, mu: f64) -> Result<()> {
        in_range("friction coefficient mu [-]", mu, 0.0, 5.0, "mu in [0, 5]")?;
        self.params.object.mu = mu;
        Ok(())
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
        // Rotated offsets (m) and the solver's scaled ones, in groups of
        // four so that the pass vectorises.
        let rotate = |bx: f64, by: f64| (c * bx - s * by, s * bx + c * by);
        let (bxg, bxt) = self.patch.x[..n].as_chunks::<4>();
        let (byg, byt) = self.patch.y[..n].as_chunks::<4>();
        let (rxg, rxt) = self.rx[..n].as_chunks_mut::<4>();
        let (ryg, ryt) = self.ry[..n].as_chunks_mut::<4>();
        let (sxg, sxt) = self.sx[..n].as_chunks_mut::<4>();
        let (syg, syt) = self.sy[..n].as_chunks_mut::<4>();
        let groups = bxg.iter().zip(byg).zip(rxg).zip(ryg).zip(sxg).zip(syg);
        for (((((bx, by), rx), ry), sx), sy) in groups {
            for k in 0..4 {
                let (x, y) = rotate(bx[k], by[k]);
                (rx[k], ry[k]) = (x, y);
                (sx[k], sy[k]) = (x * inv_l, y * inv_l);
            }
        }
        let tail = bxt.iter().zip(byt).zip(rxt).zip(ryt).zip(sxt).zip(syt);
        for (((((&bx, &by), rx), ry), sx), sy) in tail {
            let (x, y) = rotate(bx, by);
            (*rx, *ry) = (x, y);
            (*sx, *sy) = (x * inv_l, y * inv_l);
        }
        // Every cell is within `reach` of the centre of mass, so with that
        // disk on the plate every cell is (the usual case, no per-cell test).
        let r = self.reach;
        let all_on = (geometry.contains(state.x - r, state.y - r)
            && geometry.contains(state.x + r, state.y + r))
            || {
                let mut all = true;
                let cells = self.rx[..n].iter().zip(&self.ry[..n]);
                for ((&x, &y), on) in cells.zip(&mut self.on_plate[..n]) {
                    *on = geometry.contains(state.x + x, state.y + y);
                    all &= *on;
                }
                all
            };
        // The non-contact specific force is affine in the offset ρ (with the
        // point's velocity V_t + ω ẑ×ρ): sample it at ρ = 0, L x̂, L ŷ.
        let com_height = self.params.object.com_height;
        let b_at = |rho: [f64; 2]| {
            let r = [state.x + rho[0], state.y + rho[1]];
            let v = [
                state.vx - state.omega * rho[1],
                state.vy + state.omega * rho[0],
            ];
            kin.specific_force_at_height(r, com_height, v)
        };
        let b0 = b_at([0.0, 0.0]);
        let bx = b_at([l, 0.0]);
        let by = b_at([0.0, l]);
        let thin_field = NormalField {
            alpha: -b0.z,
            beta_x: -(bx.z - b0.z) / l,
            beta_y: -(by.z - b0.z) / l,
        };
        let [i_x, i_y, i_xy] = self.mass.heading_moments_sin_cos(s, c);
        // With thickness the contact's in-plane force F, applied at the plane,
        // h below the centre of mass, tilts the pressure. First F of sticking,
        // −m b_t(0); after a slip, the friction force of the step.
        let thick = com_height > 0.0;
        let mut field = if thick {
            tilted_field(
                thin_field,
                com_height,
                [-m * b0.x, -m * b0.y],
                [i_x, i_y, i_xy],
            )
        } else {
            thin_field
        };
        let mu = self.params.object.mu;
        let mut summary = self.fill_limits(field, mu, all_on, false);
        let mut tipped = thick && !self.supports(state, field, [i_x, i_y, i_xy]);
        // In-plane body force: F = m b_t(0); moment about the centre of mass
        // of the linear part B ρ: B_yx I_y − B_xy I_x + (B_yy − B_xx) I_xy.
        let (bxx, byx) = ((bx.x - b0.x) / l, (bx.y - b0.y) / l);
        let (bxy, byy) = ((by.x - b0.x) / l, (by.y - b0.y) / l);
        let moment = byx * i_y - bxy * i_x + (byy - bxx) * i_xy;
        let z_free = [
            state.vx + h * b0.x,
            state.vy + h * b0.y,
            l * (state.omega + h * moment / iz),
        ];
        let mass = [m, m, iz / (l * l)];
        let mu_static = self.params.object.static_friction();
        let at_rest = state.vx == 0.0 && state.vy == 0.0 && state.omega == 0.0;
        let mut r = if at_rest && mu_static > mu {
            // At rest with static friction above kinetic: the stick test uses
            // the static limits μ_s pᵢAᵢ, a break-away slides on the kinetic.
            self.fill_limits(field, mu_static, all_on, true);
            let cells = FrictionCells {
                x: &self.sx,
                y: &self.sy,
                limit: &self.limit,
            };
            let static_cells = FrictionCells {
                x: &self.sx,
                y: &self.sy,
                limit: &self.limit_static,
            };
            self.solver
                .solve_from_rest(&cells, &static_cells, mass, z_free, h)
        } else {
            let cells = FrictionCells {
                x: &self.sx,
                y: &self.sy,
                limit: &self.limit,
            };
            self.solver.solve(&cells, mass, z_free, h)
        };
        if thick && !r.stuck {
            // Sliding: the tipping moment is that of the friction force
            // actually applied; one corrector pass with it.
            let z = r.z;
            let f = [m * (z[0] - z_free[0]) / h, m * (z[1] - z_free[1]) / h];
            if f[0].is_finite() && f[1].is_finite() {
                field = tilted_field(thin_field, com_height, f, [i_x, i_y, i_xy]);
                summary = self.fill_limits(field, mu, all_on, false);
                tipped = !self.supports(state, field, [i_x, i_y, i_xy]);
                let cells = FrictionCells {
                    x: &self.sx,
                    y: &self.sy,
                    limit: &self.limit,
                };
                let it = r.iterations;
                r = self.solver.solve(&cells, mass, z_free, h);
                r.iterations += it;
            }
        }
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
            status: if summary.lift_off || tipped {
                ContactStatus::LiftOff
            } else if r.stuck {
                ContactStatus::Stick
            } else {
                ContactStatus::Slip
            },
            normal_force: summary.normal_force,
            min_pressure: summary.min_pressure,
            centre_of_pressure: centre_of_pressure(field, m, [i_x, i_y, i_xy]),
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

    /// Fills the kinetic (or, with `static_limits`, the static) friction
    /// limits μ pᵢAᵢ for `field`: the linear field of the thin object, or for
    /// an object with thickness the no-tension field (an edge may lift).
    fn fill_limits(
        &mut self,
        field: NormalField,
        mu: f64,
        all_on: bool,
        static_limits: bool,
    ) -> PressureSummary {
        let on_plate = if all_on {
            None
        } else {
            Some(&self.on_plate[..])
        };
        let limit = if static_limits {
            &mut self.limit_static
        } else {
            &mut self.limit
        };
        if self.params.object.com_height > 0.0 {
            let s = no_tension_limits(
                field,
                self.mass.mass,
                self.mass.area,
                mu,
                &self.rx,
                &self.ry,
                &self.patch.area,
                on_plate,
                &mut self.in_contact,
                limit,
            );
            PressureSummary {
                normal_force: s.normal_force,
                min_pressure: s.min_pressure,
                supported_cells: s.contact_cells,
                lift_off: !math::is_positive(s.normal_force),
            }
        } else {
            friction_limits(
                field,
                self.mass.mass,
                self.mass.area,
                mu,
                &self.rx,
                &self.ry,
                &self.patch.area,
                on_plate,
                limit,
            )
        }
    }

    /// Whether the centre of pressure of `field` lies on the object's
    /// footprint and on the plate: the support polygon of a rigid base. Out
    /// of it no pressure can hold the object upright: it tips over.
    fn supports(&self, state: &ObjectState, field: NormalField, moments: [f64; 3]) -> bool {
        if !math::is_positive(field.alpha) {
            return false;
        }
        let [cx, cy] = centre_of_pressure(field, self.mass.mass, moments);
        let (s, c) = math::sin_cos(state.theta);
        let body = [c * cx + s * cy, -s * cx + c * cy];
        self.params.object.shape.contains(body)
            && self.params.plate.contains(state.x + cx, state.y + cy)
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
            centre_of_pressure: [0.0; 2],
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
