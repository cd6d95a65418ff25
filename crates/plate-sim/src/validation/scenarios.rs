//! The scenarios of the table: thresholds of eqs. (1) and (2), creep and
//! slide distances, rotation rates, the moment of eq. (6), spin friction and
//! the pressure field of eq. (3).

use core::f64::consts::PI;

use plate_core::{ObjectParams, PlateTrajectory, Shape, Sinusoid};

use crate::error::SimError;
use crate::layout::ContactLayout;
use crate::traj::{AsymmetricPush, ConstantAcceleration, TiltPulse};

use super::*;

fn bisect(
    mut lo: f64,
    mut hi: f64,
    iterations: usize,
    mut slides: impl FnMut(f64) -> Result<bool, SimError>,
) -> Result<f64, SimError> {
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if slides(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Settling time excluded from threshold measurements \[s\]: rapier's soft
/// contacts load up over the first few ms after the object is placed.
const SETTLE: f64 = 0.01;

/// Eq. (1): the smallest constant plate acceleration |Ẍ| that makes the
/// disk slide, by bisection over runs of 60 ms (slide = more than 20 µm of
/// relative travel between 10 ms and 60 ms; at 0.3 % above the threshold a
/// sliding object travels ≥ 20 µm in 50 ms, while rapier's elastic creep
/// while sticking stays below ~1 µm).
///
/// # Errors
/// Either simulator's error.
pub fn x_threshold(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let mu_g = case.object.mu * plate_core::STANDARD_GRAVITY;
    let (duration, travel) = (0.06, 2e-5);
    let (core, rapier) = both(rep, |sim| {
        bisect(0.7 * mu_g, 1.3 * mu_g, 12, |a| {
            let push = ConstantAcceleration {
                x_ddot: a,
                theta: 0.0,
            };
            let tr = sim.run(&case, &push, duration)?;
            Ok(tr.dx(SETTLE, duration).abs() > travel)
        })
    })?;
    Ok(Row {
        scenario: "x-slide threshold, eq. (1)".into(),
        quantity: "|Ẍ| at slip onset [m/s²]",
        paper: Some(mu_g),
        core,
        rapier,
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on constant Ẍ, 60 ms runs; 5 %: two solvers of one Coulomb law must agree on a slip threshold to a few per cent".into(),
        known_gap: None,
    })
}

/// Eq. (2): the smallest constant tilt |Θ| at which the disk slides down,
/// by bisection over runs of 110 ms (slide = more than 50 µm between 10 ms
/// and 110 ms; 0.2° above atan μ a sliding disk travels ~0.2 mm).
///
/// # Errors
/// Either simulator's error.
pub fn tilt_threshold(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let (duration, travel) = (0.11, 5e-5);
    let (lo, hi) = (25f64.to_radians(), 37f64.to_radians());
    let (core, rapier) = both(rep, |sim| {
        bisect(lo, hi, 11, |th| {
            let tilt = ConstantAcceleration {
                x_ddot: 0.0,
                theta: th,
            };
            let tr = sim.run(&case, &tilt, duration)?;
            Ok(tr.dy(SETTLE, duration).abs() > travel)
        })
    })?;
    Ok(Row {
        scenario: "tilt threshold, eq. (2)".into(),
        quantity: "|Θ| at slip onset [deg]",
        paper: Some(case.object.mu.atan().to_degrees()),
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on a held tilt, 110 ms runs; 5 %: two solvers of one Coulomb law must agree on a slip threshold to a few per cent".into(),
        known_gap: None,
    })
}

/// The asymmetric push of [`AsymmetricPush`] used by [`x_creep`].
pub const CREEP_PUSH: AsymmetricPush = AsymmetricPush {
    a1: 0.005,
    a2: 0.0008,
    frequency: 5.0,
};

/// x-creep: the disk's net travel along x under [`CREEP_PUSH`] (positive
/// Ẍ peaks 8.1 m/s² > μg, negative ones at most 4.1 m/s² < μg) over 0.6 s (3 periods).
///
/// # Errors
/// Either simulator's error.
pub fn x_creep(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let d = 0.6;
    let (core, rapier) = both(rep, |sim| Ok(sim.run(&case, &CREEP_PUSH, d)?.dx(0.0, d)))?;
    Ok(Row {
        scenario: "x-creep, asymmetric X (A1 5 mm, A2 0.8 mm, 5 Hz), 0.6 s".into(),
        quantity: "Δx [mm]",
        paper: None,
        core: core * 1e3,
        rapier: rapier * 1e3,
        tolerance: Tolerance::Relative(0.2),
        note: "20 %: a slide distance integrates the slip onset and end, so threshold differences of a few per cent grow here".into(),
        known_gap: None,
    })
}

/// The tilt pulse used by [`y_slide`]: Θ = −40° sin²(πt/0.3 s).
pub const SLIDE_PULSE: TiltPulse = TiltPulse {
    peak: -40.0 * PI / 180.0,
    duration: 0.3,
};

/// y-sliding by tilt: the disk's travel along y under [`SLIDE_PULSE`]
/// (|Θ| > atan μ for about 0.1 s), from y = −20 mm, over 0.4 s.
///
/// # Errors
/// Either simulator's error.
pub fn y_slide(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, -0.02, 0.0]);
    let d = 0.4;
    let (core, rapier) = both(rep, |sim| Ok(sim.run(&case, &SLIDE_PULSE, d)?.dy(0.0, d)))?;
    Ok(Row {
        scenario: "y-slide, tilt pulse −40° sin²(πt/0.3 s), 0.4 s".into(),
        quantity: "Δy [mm]",
        paper: None,
        core: core * 1e3,
        rapier: rapier * 1e3,
        tolerance: Tolerance::Relative(0.2),
        note: "20 %: a slide distance integrates the slip onset and end, so threshold differences of a few per cent grow here".into(),
        known_gap: None,
    })
}

/// The paper's rotation experiment: X = 8 sin 10πt mm, Θ = −12 sin 10πt deg.
pub fn paper_rotation() -> Sinusoid {
    Sinusoid {
        x_amplitude: 0.008,
        theta_amplitude: -12f64.to_radians(),
        frequency: 5.0,
        x_phase: 0.0,
        theta_phase: 0.0,
    }
}

/// Duration of the rotation runs \[s\], and the start of the window over
/// which the rate is fitted (the first 0.2 s are the start-up transient).
pub const ROTATION_RUN: (f64, f64) = (1.0, 0.2);

fn rotation_row(
    scenario: &str,
    case: &Case,
    rep: &Representation,
    paper: Option<f64>,
    tolerance: Tolerance,
    note: &str,
    known_gap: Option<&'static str>,
) -> Result<Row, SimError> {
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let (core, rapier) = both(rep, |sim| Ok(sim.run(case, &traj, d)?.rate(t0, d)))?;
    Ok(Row {
        scenario: scenario.into(),
        quantity: "rotation rate [deg/s], CCW > 0",
        paper,
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance,
        note: note.into(),
        known_gap,
    })
}

/// The paper's rotation experiment with the paper's disk from (50, 0) mm:
/// rate fitted over 0.2–1.0 s. The paper reports about 27 deg/s CCW.
///
/// # Errors
/// Either simulator's error.
pub fn rotation_disk(rep: &Representation) -> Result<Row, SimError> {
    rotation_row(
        "rotation, paper disk, X = 8 sin 10πt mm, Θ = −12 sin 10πt deg",
        &Case::paper_disk([0.05, 0.0, 0.0]),
        rep,
        Some(27.0),
        Tolerance::SameSignRelative(0.3),
        "30 % and the same direction: the rotation rate is a small difference of friction moments, the most solver-sensitive figure",
        None,
    )
}

/// The rotation experiment with a 60 × 30 mm rectangle (48 g, μ 0.6),
/// long side along x_m at the start.
///
/// # Errors
/// Either simulator's error.
pub fn rotation_rectangle(rep: &Representation) -> Result<Row, SimError> {
    let object = ObjectParams::new(Shape::rectangle(0.06, 0.03)?, 0.048, 0.6)?;
    rotation_row(
        "rotation, rectangle 60 × 30 mm, same plate motion",
        &Case {
            object,
            start: [0.05, 0.0, 0.0],
            velocity: [0.0; 3],
        },
        rep,
        None,
        Tolerance::SameSignRelative(0.3),
        "30 % and the same direction: the rotation rate is a small difference of friction moments, the most solver-sensitive figure",
        Some(
            "rapier's too-weak spin braking (spin-friction row) plus its 2 % low μ: rapier turns ~40 % faster",
        ),
    )
}

/// Thickness: the paper's rotation experiment with the disk's centre of
/// mass raised by h = 2, 5, 10 mm (a genuinely thick body in rapier: balls
/// at its bottom face, the centre of mass h above them). Compared: the
/// ratio rate(h) / rate(0) in each simulator, within 5 percentage points
/// (each simulator's own rate(0) divides out their known difference at
/// h = 0).
///
/// # Errors
/// Either simulator's error.
pub fn rotation_thickness(rep: &Representation) -> Result<Vec<Row>, SimError> {
    let traj = paper_rotation();
    let (d, t0) = ROTATION_RUN;
    let rates = |h: f64| -> Result<(f64, f64), SimError> {
        let mut case = Case::paper_disk([0.05, 0.0, 0.0]);
        case.object = case.object.with_com_height(h)?;
        Ok((
            run_core(&case, &traj, d)?.rate(t0, d),
            run_rapier(&case, rep, &traj, d)?.rate(t0, d),
        ))
    };
    let (core0, rapier0) = rates(0.0)?;
    let mut rows = Vec::new();
    for h_mm in [2.0, 5.0, 10.0] {
        let (core, rapier) = rates(h_mm * 1e-3)?;
        rows.push(Row {
            scenario: format!("rotation, paper disk with its centre of mass {h_mm} mm up"),
            quantity: "rate(h) / rate(0) [-]",
            paper: None,
            core: core / core0,
            rapier: rapier / rapier0,
            tolerance: Tolerance::Absolute(0.05),
            note: "5 percentage points of rate(0): the thickness effect, each simulator's own \
                   rate(0) divided out"
                .into(),
            known_gap: None,
        });
    }
    Ok(rows)
}

/// Thickness: the tilt at which a block 40 × 40 mm with its centre of mass
/// 30 mm up (b/h = 2/3 < μ = 0.8) tips over, before it could slide: plate-core's
/// lift-off against rapier's tilt (by bisection over 0.3 s runs on a held
/// tilt; closed form atan(b/h) = 33.69°). rapier's balls sit at cell
/// centres, so its support is narrower than the footprint by half a ball
/// spacing: 600 balls (1.6 mm apart) keep that under 5 %.
///
/// # Errors
/// Either simulator's error.
pub fn tipping_threshold(rep: &Representation) -> Result<Row, SimError> {
    let (b, h) = (0.02, 0.03);
    let object =
        ObjectParams::new(Shape::rectangle(2.0 * b, 2.0 * b)?, 0.1, 0.8)?.with_com_height(h)?;
    let case = Case {
        object,
        start: [0.05, 0.0, 0.0],
        velocity: [0.0; 3],
    };
    let fine = Representation { balls: 600, ..*rep };
    let duration = 0.3;
    let (lo, hi) = (25f64.to_radians(), 38f64.to_radians());
    let hold = |th: f64| ConstantAcceleration {
        x_ddot: 0.0,
        theta: th,
    };
    let core = bisect(lo, hi, 10, |th| {
        Ok(run_core(&case, &hold(th), duration)?.lifted > 0)
    })?;
    let rapier = bisect(lo, hi, 10, |th| {
        Ok(run_rapier(&case, &fine, &hold(th), duration)?.lifted > 0)
    })?;
    Ok(Row {
        scenario: "tipping threshold, block 40 × 40 mm, h = 30 mm, μ = 0.8".into(),
        quantity: "|Θ| at tip-over [deg]",
        paper: Some((b / h).atan().to_degrees()),
        core: core.to_degrees(),
        rapier: rapier.to_degrees(),
        tolerance: Tolerance::Relative(0.05),
        note: "bisection on a held tilt, 0.3 s runs; 5 %".into(),
        known_gap: None,
    })
}

/// The paper's footnote: a thin stick (80 × 2 mm, 20 g) along x_m has
/// I_x ≈ 0 and hardly turns. Both figures must stay within 2 deg/s of each
/// other (the disk turns at ~30 deg/s).
///
/// # Errors
/// Either simulator's error.
pub fn rotation_stick(rep: &Representation) -> Result<Row, SimError> {
    let object = ObjectParams::new(Shape::rectangle(0.08, 0.002)?, 0.02, 0.6)?;
    rotation_row(
        "rotation, thin stick 80 × 2 mm along x_m (paper footnote 1)",
        &Case {
            object,
            start: [0.05, 0.0, 0.0],
            velocity: [0.0; 3],
        },
        rep,
        Some(0.0),
        Tolerance::Absolute(2.0),
        "absolute 2 deg/s: both near 0 (I_x ≈ 0), vs ~30 deg/s for the disk",
        None,
    )
}

/// Eq. (6) directly: the disk slides at ẋ = −0.3 m/s relative to the plate
/// (X held at 0) while the plate rolls with constant Θ̈ = 200 rad/s² from
/// rest; the friction moment n_ccw = sgn(ẋ) μ I_x Θ̈ turns it at
/// ω̇ = n / I_z = −μ (I_x / I_z) Θ̈ = −60 rad/s² (disk: I_x / I_z = ½).
/// ω̇ is fitted over 3–13 ms (after rapier's contacts load up, before the
/// turning itself, ωr ≈ 0.03 m/s against 0.3 m/s of sliding, matters).
///
/// # Errors
/// Either simulator's error.
pub fn moment_eq6(rep: &Representation) -> Result<Row, SimError> {
    let mut case = Case::paper_disk([0.06, 0.0, 0.0]);
    case.velocity = [-0.3, 0.0, 0.0];
    let alpha = 200.0;
    let traj = crate::traj::RollRamp { theta_ddot: alpha };
    let d = 0.013;
    let (core, rapier) = both(rep, |sim| {
        Ok(sim.run(&case, &traj, d)?.angular_acceleration(0.003, d))
    })?;
    let mp = case.object.mass_properties();
    let closed = -case.object.mu * mp.i_x(0.0) / mp.i_z * alpha;
    Ok(Row {
        scenario: "friction moment, eq. (6): ẋ = −0.3 m/s, Θ̈ = 200 rad/s²".into(),
        quantity: "ω̇ [rad/s²], CCW > 0",
        paper: Some(closed),
        core,
        rapier,
        tolerance: Tolerance::SameSignRelative(0.1),
        note: "10 %: the closed form holds exactly at the start of the slide".into(),
        known_gap: None,
    })
}

/// The exact Coulomb friction of a uniformly loaded disk (radius `r`,
/// mass `m`) sliding at `v` along x while spinning at `omega`: the
/// angular acceleration ω̇ = n / I_z it causes \[rad/s²\], by direct
/// integration of −μ p û(r) over the disk (the per-point Coulomb friction law of
/// docs/PHYSICS.md, the integrand of the paper's eqs. (4)–(8); 800 × 800 grid, converged to
/// < 0.1 %).
pub fn exact_spin_deceleration(r: f64, m: f64, mu: f64, v: f64, omega: f64) -> f64 {
    let n = 800;
    let h = 2.0 * r / n as f64;
    let p = m * plate_core::STANDARD_GRAVITY / (PI * r * r);
    let mut moment = 0.0;
    for i in 0..n {
        let x = -r + (i as f64 + 0.5) * h;
        for j in 0..n {
            let y = -r + (j as f64 + 0.5) * h;
            if x * x + y * y > r * r {
                continue;
            }
            let (ux, uy) = (v - omega * y, omega * x);
            let norm = ux.hypot(uy);
            if norm > 0.0 {
                // moment of the cell's force −μ p dA û about the centre
                moment += -mu * p * h * h * (x * uy - y * ux) / norm;
            }
        }
    }
    moment / (0.5 * m * r * r)
}

/// What rapier's per-contact friction converges to, as a model: each
/// contact i (load m g / N, lever arm r_i from the centre of mass, on the
/// contact plane) pushes with μ N_i along −K_i⁻¹ u_i / |K_i⁻¹ u_i|, where
/// u_i is its slip velocity and K_i = I/m + r⊥ r⊥ᵀ / I_z its tangential
/// effective-mass matrix (r⊥ = ẑ × r_i). That is the fixed point of
/// rapier's capped 2×2 friction solve; exact Coulomb pushes along −u_i
/// instead. Returns (ω̇ \[rad/s²\], ẍ \[m/s²\]) for the object sliding at
/// `v` along x and spinning at `omega` on the balls of `layout`.
pub fn projected_friction_model(
    layout: &ContactLayout,
    mass: f64,
    i_z: f64,
    mu: f64,
    v: f64,
    omega: f64,
) -> (f64, f64) {
    let n = layout.points.len() as f64;
    let f = mu * mass * plate_core::STANDARD_GRAVITY / n;
    let (mut moment, mut fx) = (0.0, 0.0);
    for &[x, y] in &layout.points {
        let (ux, uy) = (v - omega * y, omega * x);
        // K = I/m + r⊥ r⊥ᵀ / I_z with r⊥ = (−y, x); solve K d = u.
        let (k11, k12, k22) = (
            1.0 / mass + y * y / i_z,
            -x * y / i_z,
            1.0 / mass + x * x / i_z,
        );
        let det = k11 * k22 - k12 * k12;
        let (dx, dy) = ((k22 * ux - k12 * uy) / det, (k11 * uy - k12 * ux) / det);
        let norm = dx.hypot(dy);
        if norm > 0.0 {
            let (px, py) = (-f * dx / norm, -f * dy / norm);
            moment += x * py - y * px;
            fx += px;
        }
    }
    (moment / i_z, fx / mass)
}

/// The friction moment that resists spinning: the paper disk sliding at
/// 0.05 m/s along x and spinning at 0.75 rad/s (the state at the end of
/// each slide of the rotation experiment), plate at rest. ω̇ over the first
/// millisecond, against the exact Coulomb integral
/// ([`exact_spin_deceleration`], −45 rad/s²).
///
/// # Errors
/// Either simulator's error.
pub fn spin_friction(rep: &Representation) -> Result<Row, SimError> {
    let (v, w) = (0.05, 0.75);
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
    Ok(Row {
        scenario: "spin friction: disk sliding 0.05 m/s and spinning 0.75 rad/s".into(),
        quantity: "ω̇ over 1 ms [rad/s²]",
        paper: Some(exact_spin_deceleration(radius, ob.mass, ob.mu, v, w)),
        core,
        rapier,
        tolerance: Tolerance::SameSignRelative(0.1),
        note: "10 %: the exact Coulomb integral is the oracle (the closed form ignores the 1 ms of decay)".into(),
        known_gap: Some(
            "rapier's per-contact friction (capped 2×2 solve) brakes spinning 25–40 % too weakly at every step, iteration and ball count tried",
        ),
    })
}

/// The pressure field of eq. (3) in rapier: at t = 50 ms of the rotation
/// experiment (Θ̈ = +206.7 rad/s², Θ̇ = 0) the balls' normal forces,
/// regressed on their y in Σm, give ∂p/∂y; eq. (3) says m Θ̈ / A. The row
/// compares the ratio (fitted / eq. 3), averaged over the 8 substeps of
/// that millisecond; plate-core uses eq. (3) by construction (its figure
/// is 1).
///
/// # Errors
/// The scene's error.
pub fn pressure_slope(rep: &Representation) -> Result<Row, SimError> {
    let case = Case::paper_disk([0.05, 0.0, 0.0]);
    let traj = paper_rotation();
    let mut scene = case.scene(rep, traj.state_at(0.0))?;
    let t_probe = 0.05;
    let steps = (t_probe / STEP).round() as usize;
    for k in 0..steps - 1 {
        scene.step_exact(&traj, k as f64 * STEP, STEP)?;
    }
    // Step the last millisecond one substep at a time, fitting each.
    let n_sub = (STEP / rep.solver.max_dt).ceil() as usize;
    let h = STEP / n_sub as f64;
    let layout = scene.params().layout.points.clone();
    let area = case.object.shape.area();
    let mut sum = 0.0;
    for j in 0..n_sub {
        let t = (steps - 1) as f64 * STEP + j as f64 * h;
        let m = scene.step_exact(&traj, t, h)?;
        let f = scene.ball_normal_forces();
        let (s, c) = m.theta.sin_cos();
        let ys: Vec<f64> = layout.iter().map(|p| m.y + s * p[0] + c * p[1]).collect();
        let n = ys.len() as f64;
        let (ym, fm) = (ys.iter().sum::<f64>() / n, f.iter().sum::<f64>() / n);
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for (y, fi) in ys.iter().zip(&f) {
            sxy += (y - ym) * (fi - fm);
            sxx += (y - ym) * (y - ym);
        }
        // per-ball force slope × (balls per unit area) = ∂p/∂y
        let dp_dy = sxy / sxx * n / area;
        let expected = case.object.mass * traj.state_at(t + h).theta_ddot / area;
        sum += dp_dy / expected;
    }
    Ok(Row {
        scenario: "pressure gradient, eq. (3), rotation run at t = 50 ms".into(),
        quantity: "fitted ∂p/∂y ÷ m Θ̈ / A",
        paper: Some(1.0),
        core: 1.0,
        rapier: sum / n_sub as f64,
        tolerance: Tolerance::Relative(0.1),
        note: "10 %: the ball loads must carry eq. (3)'s slope for eq. (6) to arise".into(),
        known_gap: None,
    })
}
