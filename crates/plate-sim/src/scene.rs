//! The rapier scene: a kinematic plate that follows X(t), Θ(t) exactly and
//! the object as one dynamic body made of many small contact balls.
//!
//! World frame: z up, gravity −z. The plate body's frame *is* Σm: its pose
//! is a translation X along world x followed by the roll Θ about x, and its
//! top face is the plane z_m = 0, so the roll axis lies in the contact plane
//! (the bar axis, docs/CONVENTIONS.md). The plate's collider is a cuboid spanning the
//! plate rectangle, 5 mm thick, under that plane.
//!
//! The object's body frame has its origin at the centre of mass, placed *on*
//! the contact plane (the paper's thin object: friction forces produce no
//! tipping moment about the centre of mass). Its colliders are balls of
//! radius r_b whose lowest points lie on that plane, one per equal-area cell
//! of the object's footprint ([`crate::layout`]). The colliders have density 0;
//! the body's mass and inertia are set explicitly to those of a thin lamina
//! of the object's shape (I_xx = ∫y² dm, I_yy = ∫x² dm, I_zz = I_xx + I_yy).
//! With the object held against the plate by many soft contacts, the
//! solver's normal impulses take the linear pressure field of the paper's
//! eq. (3) (each ball carries the load of its cell), so the friction moment
//! of eq. (6) can arise from the contact solver itself.

use rapier3d_f64::prelude::*;

use crate::error::SimError;
use crate::layout::ContactLayout;

/// The plate's kinematic state (SI): X along the bar and its rates, the roll
/// Θ about the bar and its rates.
pub use plate_core::PlateState;

/// How rapier is configured for the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParams {
    /// Largest rapier step \[s\] (default: 0.125 ms). A step of length h is
    /// cut into ⌈h / max_dt⌉ equal substeps. The rotation rate converges only
    /// at ≤ 0.125 ms (see the README's validation section).
    pub max_dt: f64,
    /// rapier's `num_solver_iterations` (default 4).
    pub solver_iterations: usize,
    /// rapier's contact clustering (default false: clustering merges the
    /// balls' manifolds into ≤ 4 points and halves the rotation rate).
    pub contact_clustering: bool,
    /// rapier's contact recycling (default false: recycled contacts more than
    /// double the rotation rate).
    pub contact_recycling: bool,
    /// Coulomb friction per contact point (default true); false selects
    /// rapier's `Simplified` model (one friction point per manifold plus a
    /// twist constraint).
    pub coulomb_friction: bool,
    /// rapier's `friction_in_bias_pass` (default false, rapier's default).
    pub friction_in_bias_pass: bool,
    /// Natural frequency of rapier's contact softness \[Hz\], used for
    /// contacts with the (kinematic) plate (default 60, rapier's default for
    /// contacts with a fixed or kinematic body).
    pub contact_frequency_hz: f64,
    /// Damping ratio of rapier's contact softness (default 10, rapier's).
    pub contact_damping_ratio: f64,
}

impl Default for SolverParams {
    fn default() -> Self {
        Self {
            max_dt: 1.25e-4,
            solver_iterations: 4,
            contact_clustering: false,
            contact_recycling: false,
            coulomb_friction: true,
            friction_in_bias_pass: false,
            contact_frequency_hz: 60.0,
            contact_damping_ratio: 10.0,
        }
    }
}

/// The plate rectangle in Σm \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateRect {
    /// Smallest x \[m\].
    pub x_min: f64,
    /// Largest x \[m\].
    pub x_max: f64,
    /// Smallest y \[m\].
    pub y_min: f64,
    /// Largest y \[m\].
    pub y_max: f64,
}

/// Everything the scene is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneParams {
    /// Object mass \[kg\], > 0.
    pub mass: f64,
    /// Coulomb friction coefficient between object and plate, in (0, 2].
    pub mu: f64,
    /// Second moments of the object's footprint about its centre of mass,
    /// per unit mass, in its body frame: (∫x² dm, ∫y² dm, ∫xy dm) / m \[m²\].
    pub second_moments: [f64; 3],
    /// Height of the centre of mass above the contact plane \[m\], in
    /// \[0, 1\] (0: the paper's thin object). The body's origin stays on the
    /// contact plane under the centre of mass, the balls at its bottom face.
    pub com_height: f64,
    /// Where the contact balls are.
    pub layout: ContactLayout,
    /// The plate rectangle.
    pub plate: PlateRect,
    /// Gravity \[m/s²\], > 0.
    pub gravity: f64,
    /// rapier settings.
    pub solver: SolverParams,
}

/// The object's state as the scene measures it, in Σm (docs/CONVENTIONS.md):
/// pose of the centre of mass and heading, velocities relative to the plate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measured {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// Heading θ \[rad\], counter-clockwise from +z_m, unwrapped (continuous
    /// across ±π since the last reset).
    pub theta: f64,
    /// Height of the centre of mass above the contact plane \[m\].
    pub z: f64,
    /// Tilt of the object's normal from the plate's normal \[rad\].
    pub tilt: f64,
    /// ẋ relative to the plate \[m/s\].
    pub vx: f64,
    /// ẏ relative to the plate \[m/s\].
    pub vy: f64,
    /// ω relative to the plate \[rad/s\].
    pub omega: f64,
}

/// Height of the centre of mass above the plate beyond which the object
/// counts as lifted off \[m\]: half a ball radius of the default layout is far
/// above the solver's resting penetration (µm) and far below a real hop.
pub const LIFT_OFF_HEIGHT: f64 = 2.5e-4;
/// Tilt beyond which the object counts as tipping (lifted on one side) \[rad\].
pub const LIFT_OFF_TILT: f64 = 0.01;

/// The rapier world of one plate and one object.
pub struct Scene {
    params: SceneParams,
    world: PhysicsWorld,
    plate_body: RigidBodyHandle,
    plate_collider: ColliderHandle,
    object_body: RigidBodyHandle,
    balls: Vec<ColliderHandle>,
    plate: PlateState,
    theta_unwrapped: f64,
    steps: u64,
    fell: bool,
}

impl core::fmt::Debug for Scene {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Scene")
            .field("params", &self.params)
            .field("plate", &self.plate)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

/// A reset's object pose, relative velocity and plate state are finite and sane.
fn check_state(object: [f64; 3], velocity: [f64; 3], plate: &PlateState) -> Result<(), SimError> {
    for (name, v) in [
        ("velocity.vx", velocity[0]),
        ("velocity.vy", velocity[1]),
        ("velocity.omega", velocity[2]),
    ] {
        check(name, v, v.abs() < 1e3, "finite, |value| < 1000")?;
    }
    check_plate(plate)?;
    for (name, v) in [
        ("object.x", object[0]),
        ("object.y", object[1]),
        ("object.theta", object[2]),
    ] {
        check(name, v, v.abs() < 1e3, "finite, |value| < 1000")?;
    }
    Ok(())
}

fn plate_pose(x: f64, theta: f64) -> Pose {
    Pose::from_parts(Vector::new(x, 0.0, 0.0), Rotation::from_rotation_x(theta))
}

/// Velocity of the plate's material point at world position `p`.
fn plate_point_velocity(plate: &PlateState, p: Vector) -> Vector {
    let omega = Vector::new(plate.theta_dot, 0.0, 0.0);
    Vector::new(plate.x_dot, 0.0, 0.0) + omega.cross(p - Vector::new(plate.x, 0.0, 0.0))
}

fn check(name: &'static str, value: f64, ok: bool, allowed: &'static str) -> Result<(), SimError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}

fn check_plate(p: &PlateState) -> Result<(), SimError> {
    for (name, v) in [
        ("plate.x", p.x),
        ("plate.x_dot", p.x_dot),
        ("plate.x_ddot", p.x_ddot),
        ("plate.theta", p.theta),
        ("plate.theta_dot", p.theta_dot),
        ("plate.theta_ddot", p.theta_ddot),
    ] {
        check(name, v, true, "a finite number")?;
    }
    check(
        "plate.theta",
        p.theta,
        p.theta.abs() < core::f64::consts::FRAC_PI_2,
        "|Θ| < π/2",
    )
}

impl SceneParams {
    /// Checks every field.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field and its range.
    pub fn validate(&self) -> Result<(), SimError> {
        check("mass", self.mass, self.mass > 0.0, "> 0 kg")?;
        check(
            "mu",
            self.mu,
            self.mu > 0.0 && self.mu <= 2.0,
            "0 < mu <= 2",
        )?;
        check("gravity", self.gravity, self.gravity > 0.0, "> 0 m/s^2")?;
        check(
            "com_height",
            self.com_height,
            (0.0..=1.0).contains(&self.com_height),
            "0 <= com_height <= 1 m",
        )?;
        let [sxx, syy, sxy] = self.second_moments;
        check("second_moments.xx", sxx, sxx > 0.0, "> 0 m^2")?;
        check("second_moments.yy", syy, syy > 0.0, "> 0 m^2")?;
        check(
            "second_moments.xy",
            sxy,
            sxy * sxy <= sxx * syy,
            "xy^2 <= xx*yy (a positive semi-definite second-moment matrix)",
        )?;
        let s = &self.solver;
        check(
            "solver.max_dt",
            s.max_dt,
            s.max_dt > 0.0 && s.max_dt <= 1e-3,
            "0 < max_dt <= 1 ms",
        )?;
        check(
            "solver.solver_iterations",
            s.solver_iterations as f64,
            (1..=64).contains(&s.solver_iterations),
            "1..=64",
        )?;
        check(
            "solver.contact_frequency_hz",
            s.contact_frequency_hz,
            s.contact_frequency_hz > 0.0 && s.contact_frequency_hz <= 1e5,
            "0 < frequency <= 100 kHz",
        )?;
        check(
            "solver.contact_damping_ratio",
            s.contact_damping_ratio,
            s.contact_damping_ratio > 0.0 && s.contact_damping_ratio <= 1e3,
            "0 < damping ratio <= 1000",
        )?;
        let p = &self.plate;
        for (name, v) in [
            ("plate.x_min", p.x_min),
            ("plate.x_max", p.x_max),
            ("plate.y_min", p.y_min),
            ("plate.y_max", p.y_max),
        ] {
            check(name, v, v.abs() < 10.0, "finite, |value| < 10 m")?;
        }
        check("plate.x_max", p.x_max, p.x_max > p.x_min, "x_max > x_min")?;
        check("plate.y_max", p.y_max, p.y_max > p.y_min, "y_max > y_min")?;
        self.layout.validate()
    }
}

impl Scene {
    /// Builds the scene with the object at `object` = (x, y, θ) in Σm, at
    /// rest relative to the plate, and the plate at `plate` (its full state:
    /// the object starts with the plate's velocity at its position).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad parameter or a non-finite
    /// pose or plate state.
    pub fn new(
        params: SceneParams,
        object: [f64; 3],
        plate: PlateState,
    ) -> Result<Scene, SimError> {
        params.validate()?;
        check_state(object, [0.0; 3], &plate)?;
        let mut scene = Scene::build(params, plate);
        scene.place(object, [0.0; 3], plate);
        Ok(scene)
    }

    /// A fresh world for validated `params`, the plate at `plate` and the
    /// object not yet placed.
    fn build(params: SceneParams, plate: PlateState) -> Scene {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -params.gravity);
        let ip = &mut world.integration_parameters;
        ip.dt = params.solver.max_dt;
        ip.num_solver_iterations = params.solver.solver_iterations;
        ip.contact_clustering = params.solver.contact_clustering;
        ip.contact_recycling = params.solver.contact_recycling;
        ip.friction_in_bias_pass = params.solver.friction_in_bias_pass;
        let soft = SpringCoefficients::new(
            params.solver.contact_frequency_hz,
            params.solver.contact_damping_ratio,
        );
        ip.contact_softness = soft;
        ip.static_contact_softness = soft;
        ip.friction_model = if params.solver.coulomb_friction {
            FrictionModel::Coulomb
        } else {
            FrictionModel::Simplified
        };

        let r = &params.plate;
        let thickness = 0.005;
        let plate_body = world.bodies.insert(
            RigidBodyBuilder::kinematic_position_based().pose(plate_pose(plate.x, plate.theta)),
        );
        let plate_collider = ColliderBuilder::cuboid(
            0.5 * (r.x_max - r.x_min),
            0.5 * (r.y_max - r.y_min),
            0.5 * thickness,
        )
        .translation(Vector::new(
            0.5 * (r.x_max + r.x_min),
            0.5 * (r.y_max + r.y_min),
            -0.5 * thickness,
        ))
        .friction(params.mu)
        .restitution(0.0);
        let plate_collider =
            world
                .colliders
                .insert_with_parent(plate_collider, plate_body, &mut world.bodies);

        let m = params.mass;
        let [sxx, syy, sxy] = params.second_moments;
        // Thin lamina: I_xx = ∫y², I_yy = ∫x², I_zz = their sum, I_xy = −∫xy.
        let inertia = Matrix::from_cols(
            Vector::new(m * syy, -m * sxy, 0.0),
            Vector::new(-m * sxy, m * sxx, 0.0),
            Vector::new(0.0, 0.0, m * (sxx + syy)),
        );
        let com = Vector::new(0.0, 0.0, params.com_height);
        let mprops = MassProperties::with_inertia_matrix(com, m, inertia);
        let object_body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(mprops)
                .can_sleep(false),
        );
        let rb = params.layout.ball_radius;
        let mut balls = Vec::with_capacity(params.layout.points.len());
        for p in &params.layout.points {
            let c = ColliderBuilder::ball(rb)
                .translation(Vector::new(p[0], p[1], rb))
                .density(0.0)
                .friction(params.mu)
                .restitution(0.0);
            balls.push(
                world
                    .colliders
                    .insert_with_parent(c, object_body, &mut world.bodies),
            );
        }
        Scene {
            params,
            world,
            plate_body,
            plate_collider,
            object_body,
            balls,
            plate,
            theta_unwrapped: 0.0,
            steps: 0,
            fell: false,
        }
    }

    /// The parameters the scene was built from.
    pub fn params(&self) -> &SceneParams {
        &self.params
    }

    /// Puts the object at `object` = (x, y, θ) in Σm at rest relative to the
    /// plate, and the plate at `plate`; the step count restarts at 0. The
    /// world is built afresh (no contact or warm-start state carries over),
    /// so a run after a reset is the same bits as one on a new scene.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite pose or plate state.
    pub fn reset(&mut self, object: [f64; 3], plate: PlateState) -> Result<(), SimError> {
        self.reset_moving(object, [0.0; 3], plate)
    }

    /// As [`Scene::reset`], with the object moving at `velocity` = (ẋ, ẏ, ω)
    /// relative to the plate (Σm, \[m/s, m/s, rad/s\]).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite pose, velocity or
    /// plate state.
    pub fn reset_moving(
        &mut self,
        object: [f64; 3],
        velocity: [f64; 3],
        plate: PlateState,
    ) -> Result<(), SimError> {
        check_state(object, velocity, &plate)?;
        *self = Scene::build(self.params.clone(), plate);
        self.place(object, velocity, plate);
        Ok(())
    }

    /// Places the object (checked by [`check_state`]) on the plate.
    fn place(&mut self, object: [f64; 3], velocity: [f64; 3], plate: PlateState) {
        let pp = plate_pose(plate.x, plate.theta);
        self.world.bodies[self.plate_body].set_position(pp, true);
        let pos = Pose::from_parts(
            pp.transform_point(Vector::new(object[0], object[1], 0.0)),
            pp.rotation * Rotation::from_rotation_z(object[2]),
        );
        let body = &mut self.world.bodies[self.object_body];
        body.set_position(pos, true);
        let v_rel = pp.rotation * Vector::new(velocity[0], velocity[1], 0.0);
        // rapier's linear velocity is the centre of mass's: for a raised
        // centre of mass, the plate's velocity there (a relative spin about
        // the body's z axis moves it no faster than the origin below it).
        let h = self.params.com_height;
        let at = if h > 0.0 {
            pos.transform_point(Vector::new(0.0, 0.0, h))
        } else {
            pos.translation
        };
        body.set_linvel(plate_point_velocity(&plate, at) + v_rel, true);
        let w_rel = pp.rotation * Vector::new(0.0, 0.0, velocity[2]);
        body.set_angvel(Vector::new(plate.theta_dot, 0.0, 0.0) + w_rel, true);
        self.plate = plate;
        self.theta_unwrapped = object[2];
        self.steps = 0;
        self.fell = false;
    }

    /// The plate's state now.
    pub fn plate(&self) -> PlateState {
        self.plate
    }

    /// Number of [`Scene::step`]/[`Scene::step_exact`] calls since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// One step of length `h` towards the plate state `end` (the plate's
    /// state at t + h, as in plate-core's `Model::step`). The step is cut
    /// into ⌈h / max_dt⌉ rapier steps; between the current plate state and
    /// `end`, X and Θ follow the cubic Hermite curve through both positions
    /// and velocities.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite `end`, |Θ| ≥ π/2 or
    /// h outside (0, 1 s].
    pub fn step(&mut self, end: &PlateState, h: f64) -> Result<Measured, SimError> {
        check("h", h, h > 0.0 && h <= 1.0, "0 < h <= 1 s")?;
        check_plate(end)?;
        let start = self.plate;
        let n = self.substeps(h);
        let dt = h / n as f64;
        for k in 1..=n {
            let s = k as f64 / n as f64;
            let x = hermite(start.x, start.x_dot, end.x, end.x_dot, h, s);
            let th = hermite(start.theta, start.theta_dot, end.theta, end.theta_dot, h, s);
            self.substep(x, th, dt);
        }
        self.plate = *end;
        self.steps += 1;
        Ok(self.measure())
    }

    /// One step of length `h` from time `t` along an exact plate trajectory:
    /// every rapier substep ends at the trajectory's pose at its end time.
    ///
    /// # Errors
    /// As [`Scene::step`], for the trajectory's state at t + h.
    pub fn step_exact(
        &mut self,
        traj: &dyn plate_core::PlateTrajectory,
        t: f64,
        h: f64,
    ) -> Result<Measured, SimError> {
        check("h", h, h > 0.0 && h <= 1.0, "0 < h <= 1 s")?;
        check("t", t, true, "a finite time")?;
        let end = traj.state_at(t + h);
        check_plate(&end)?;
        let n = self.substeps(h);
        let dt = h / n as f64;
        for k in 1..=n {
            let p = traj.state_at(t + h * k as f64 / n as f64);
            check_plate(&p)?;
            self.substep(p.x, p.theta, dt);
        }
        self.plate = end;
        self.steps += 1;
        Ok(self.measure())
    }

    fn substeps(&self, h: f64) -> usize {
        ((h / self.params.solver.max_dt) * (1.0 - 1e-9))
            .ceil()
            .max(1.0) as usize
    }

    fn substep(&mut self, x: f64, theta: f64, dt: f64) {
        self.world.integration_parameters.dt = dt;
        self.world.bodies[self.plate_body].set_next_kinematic_position(plate_pose(x, theta));
        self.world.step();
    }

    /// The object's state now, in Σm.
    pub fn measure(&mut self) -> Measured {
        let pp = plate_pose(self.plate.x, self.plate.theta);
        let body = &self.world.bodies[self.object_body];
        let pos = *body.position();
        let p = pp.inverse_transform_point(pos.translation);
        let rot = pp.rotation.inverse() * pos.rotation;
        let ex = rot * Vector::X;
        let ez = rot * Vector::Z;
        let heading = ex.y.atan2(ex.x);
        let prev = self.theta_unwrapped;
        let d = heading - prev;
        let wrapped = d - (d / core::f64::consts::TAU).round() * core::f64::consts::TAU;
        self.theta_unwrapped = prev + wrapped;
        // The velocity of the origin (on the contact plane): rapier's linear
        // velocity is that of the centre of mass, h above it.
        let h = self.params.com_height;
        let v_origin = if h > 0.0 {
            let com = pos.transform_point(Vector::new(0.0, 0.0, h));
            body.linvel() - body.angvel().cross(com - pos.translation)
        } else {
            body.linvel()
        };
        let v =
            pp.rotation.inverse() * (v_origin - plate_point_velocity(&self.plate, pos.translation));
        let w =
            pp.rotation.inverse() * (body.angvel() - Vector::new(self.plate.theta_dot, 0.0, 0.0));
        Measured {
            x: p.x,
            y: p.y,
            theta: self.theta_unwrapped,
            z: p.z,
            tilt: ez.z.clamp(-1.0, 1.0).acos(),
            vx: v.x,
            vy: v.y,
            omega: w.z,
        }
    }

    /// The normal force each contact ball carries now \[N\] (its normal
    /// impulse over the last rapier substep divided by that substep), in the
    /// order of [`ContactLayout::points`].
    pub fn ball_normal_forces(&self) -> Vec<f64> {
        let dt = self.world.integration_parameters.dt;
        self.balls
            .iter()
            .map(|&b| {
                self.world
                    .narrow_phase
                    .contact_pair(self.plate_collider, b)
                    .map_or(0.0, |p| p.total_impulse_magnitude() / dt)
            })
            .collect()
    }

    /// Whether the object counts as lifted off or tipping now (height of the
    /// centre of mass above [`LIFT_OFF_HEIGHT`] or tilt above [`LIFT_OFF_TILT`]).
    pub fn lifted(m: &Measured) -> bool {
        m.z > LIFT_OFF_HEIGHT || m.tilt > LIFT_OFF_TILT
    }

    /// Whether the object's centre of mass has left the plate rectangle (or
    /// dropped 5 mm below it). Latches until the next reset.
    pub fn fell(&mut self, m: &Measured) -> bool {
        let r = &self.params.plate;
        if m.x < r.x_min || m.x > r.x_max || m.y < r.y_min || m.y > r.y_max || m.z < -0.005 {
            self.fell = true;
        }
        self.fell
    }
}

/// Cubic Hermite interpolation at fraction s ∈ [0, 1] of an interval of
/// length h between (q0, v0) and (q1, v1).
fn hermite(q0: f64, v0: f64, q1: f64, v1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * q0
        + (s3 - 2.0 * s2 + s) * h * v0
        + (-2.0 * s3 + 3.0 * s2) * q1
        + (s3 - s2) * h * v1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_hits_end_points_and_is_exact_for_cubics() {
        let q = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t;
        let v = |t: f64| 2.0 - 6.0 * t + 1.5 * t * t;
        let (t0, h) = (0.3, 0.2);
        for s in [0.0, 0.25, 0.5, 1.0] {
            let got = hermite(q(t0), v(t0), q(t0 + h), v(t0 + h), h, s);
            assert!((got - q(t0 + s * h)).abs() < 1e-12);
        }
    }
}
