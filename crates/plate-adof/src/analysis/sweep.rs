//! The sweep: its configuration and thresholds, the motions it runs for a
//! DOF alone and for a pair, and one run's outcome.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::motion::{Dof, DofMotion, Harmonic2, PlateMount, PlateTrajectory6};
use plate_core::error::{PlateError, Result, finite, positive};
use plate_core::math;
use plate_core::model::{ContactStatus, Model, ObjectState};

/// The decision thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Smallest mean velocity that counts as "generated" \[m/s\] (θ: at the
    /// object's bounding radius). Default 1 mm/s, 1/16 to 1/50 of the
    /// paper's measured speeds (x 32 mm/s, y 51 mm/s, θ 27°/s = 16 mm/s at
    /// the 34 mm rim).
    pub velocity: f64,
    /// Smallest net travel of a decoupled motion \[m\] (θ at the rim).
    /// Default 3 mm (below the standard sweep's 4 mm stop).
    pub min_travel: f64,
    /// Largest excursion of the other object DOFs, as a fraction of the
    /// travel, for a motion to count as decoupled. Default 0.05.
    pub coupling: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            velocity: 1e-3,
            min_travel: 3e-3,
            coupling: 0.05,
        }
    }
}

/// The family of motions the sweep tries, the start pose and the run
/// length. Each DOF's amplitudes are chosen per kind of DOF so that they span
/// "barely sliding" to "clearly sliding" at each frequency:
///
/// - X, Y: fundamental peak acceleration `A ω²` in multiples of μg;
/// - Z: `A ω²` in multiples of g (beyond g the plate outruns the object);
/// - Θ_X, Θ_Y: tilt amplitudes (around atan μ the object slides down);
/// - Θ_Z: turn amplitudes.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepConfig {
    /// Fundamental frequencies \[Hz\]; each period must be a whole number of
    /// steps.
    pub frequencies_hz: Vec<f64>,
    /// Extra, slow frequencies \[Hz\] for single-DOF runs of the tilts Θ_X,
    /// Θ_Y only (quasi-static tilts as the paper's eq. (14); their Θ̈ stays
    /// small even when the tilt axis is far from the object).
    pub slow_tilt_hz: Vec<f64>,
    /// X, Y: `A ω²` / (μ g).
    pub translation_accel: Vec<f64>,
    /// Z: `A ω²` / g.
    pub vertical_accel: Vec<f64>,
    /// Θ_X, Θ_Y amplitudes \[rad\].
    pub tilt_amplitude: Vec<f64>,
    /// Θ_Z amplitudes \[rad\].
    pub turn_amplitude: Vec<f64>,
    /// The second-harmonic ratio κ > 0 used with both signs (and 0).
    pub asymmetry: f64,
    /// Phases of the second DOF relative to the first \[rad\].
    pub phases: Vec<f64>,
    /// Start pose (x, y \[m\], θ \[rad\]) in Σm, at rest.
    pub start: [f64; 3],
    /// Model step \[s\].
    pub step: f64,
    /// Longest run \[s\] (rounded down to whole periods, at least one).
    pub max_duration: f64,
    /// A run ends at the first period boundary where the object has
    /// travelled this far on some DOF \[m\] (θ at the rim).
    pub stop_travel: f64,
    /// Decision thresholds.
    pub thresholds: Thresholds,
}

impl SweepConfig {
    /// The sweep behind the printed table: 2 and 5 Hz (and 1 Hz for single
    /// tilts), two amplitudes per DOF, κ ∈ {−0.15, 0, 0.15}, four relative phases; from rest at
    /// (40, −8) mm, θ = 0 (12.8 mm from the plate centre, where the pivot is,
    /// so that the Θ_Z axis is not at the object; close enough that a 4 mm
    /// move keeps the disk on the plate); runs of at most 1.5 s, stopped at
    /// 4 mm of travel (2 484 runs in all, shared single-DOF runs counted
    /// once).
    pub fn standard() -> Self {
        Self {
            frequencies_hz: alloc::vec![2.0, 5.0],
            slow_tilt_hz: alloc::vec![1.0],
            translation_accel: alloc::vec![0.9, 1.8],
            vertical_accel: alloc::vec![0.35, 0.7],
            tilt_amplitude: alloc::vec![12f64.to_radians(), 34f64.to_radians()],
            turn_amplitude: alloc::vec![12f64.to_radians(), 30f64.to_radians()],
            asymmetry: 0.15,
            phases: alloc::vec![0.0, 0.5 * PI, PI, 1.5 * PI],
            start: [0.040, -0.008, 0.0],
            step: 1e-3,
            max_duration: 1.5,
            stop_travel: 4e-3,
            thresholds: Thresholds::default(),
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        positive("sweep step [s]", self.step, 0.01, "a step in (0, 0.01] s")?;
        if self.frequencies_hz.is_empty() {
            return Err(empty("sweep frequencies"));
        }
        for &f in self.frequencies_hz.iter().chain(self.slow_tilt_hz.iter()) {
            positive(
                "sweep frequency [Hz]",
                f,
                100.0,
                "a frequency in (0, 100] Hz",
            )?;
            let n = 1.0 / (f * self.step);
            if math::abs(n - math::round(n)) > 1e-9 || n < 8.0 {
                return Err(PlateError::OutOfRange {
                    name: "sweep frequency [Hz]",
                    value: f,
                    expected: "a frequency whose period is a whole number (>= 8) of steps",
                });
            }
        }
        for (name, v) in [
            ("sweep translation accelerations", &self.translation_accel),
            ("sweep vertical accelerations", &self.vertical_accel),
            ("sweep tilt amplitudes", &self.tilt_amplitude),
            ("sweep turn amplitudes", &self.turn_amplitude),
        ] {
            if v.is_empty() {
                return Err(empty(name));
            }
            for &a in v.iter() {
                positive(name, a, 100.0, "positive levels, at most 100")?;
            }
        }
        plate_core::error::in_range(
            "sweep asymmetry",
            self.asymmetry,
            0.0,
            1.0,
            "a second-harmonic ratio in [0, 1]",
        )?;
        if self.phases.is_empty() {
            return Err(empty("sweep phases"));
        }
        for &p in &self.phases {
            finite("sweep phase [rad]", p)?;
        }
        for v in self.start {
            finite("sweep start pose", v)?;
        }
        positive(
            "sweep max duration [s]",
            self.max_duration,
            100.0,
            "a duration in (0, 100] s",
        )?;
        positive(
            "sweep stop travel [m]",
            self.stop_travel,
            1.0,
            "a travel in (0, 1] m",
        )?;
        let t = &self.thresholds;
        positive(
            "threshold velocity [m/s]",
            t.velocity,
            1.0,
            "a velocity in (0, 1] m/s",
        )?;
        positive(
            "threshold min travel [m]",
            t.min_travel,
            1.0,
            "a travel in (0, 1] m",
        )?;
        positive(
            "threshold coupling",
            t.coupling,
            1.0,
            "a fraction in (0, 1]",
        )?;

        Ok(())
    }

    /// The amplitudes tried for `dof` at `frequency` \[Hz\] (friction μ,
    /// gravity g).
    pub fn amplitudes(&self, dof: Dof, frequency: f64, mu: f64, g: f64) -> Vec<f64> {
        let w2 = (2.0 * PI * frequency) * (2.0 * PI * frequency);
        match dof {
            Dof::X | Dof::Y => self
                .translation_accel
                .iter()
                .map(|k| k * mu * g / w2)
                .collect(),
            Dof::Z => self.vertical_accel.iter().map(|k| k * g / w2).collect(),
            Dof::ThetaX | Dof::ThetaY => self.tilt_amplitude.clone(),
            Dof::ThetaZ => self.turn_amplitude.clone(),
        }
    }
}

fn empty(name: &'static str) -> PlateError {
    PlateError::OutOfRange {
        name,
        value: 0.0,
        expected: "at least one value",
    }
}

/// One motion of the sweep and its description.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionSpec {
    /// The motion.
    pub motion: DofMotion,
    /// Its period \[s\].
    pub period: f64,
    /// The DOFs that move, each with (amplitude, κ, phase).
    pub parts: Vec<(Dof, Harmonic2)>,
}

impl MotionSpec {
    /// A short description, e.g. `X 10.7 mm κ+0.15 · Θ_X 12° φ180° @ 5 Hz`.
    pub fn describe(&self) -> String {
        let mut s = String::new();
        for (i, (dof, w)) in self.parts.iter().enumerate() {
            if i > 0 {
                s.push_str(" + ");
            }
            let amp = if dof.is_rotation() {
                format!("{:.0}°", w.amplitude.to_degrees())
            } else {
                format!("{:.1} mm", w.amplitude * 1e3)
            };
            s.push_str(&format!("{} {}", dof.name(), amp));
            if w.asymmetry != 0.0 {
                s.push_str(&format!(" κ{:+.2}", w.asymmetry));
            }
            if i > 0 {
                s.push_str(&format!(" φ{:.0}°", w.phase.to_degrees()));
            }
        }
        if let Some((_, w)) = self.parts.first() {
            s.push_str(&format!(" @ {} Hz", w.frequency));
        }
        s
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    /// All periods run.
    Completed,
    /// Stopped at a period boundary after travelling
    /// [`SweepConfig::stop_travel`].
    Travelled,
    /// The object lifted off or tipped (negative pressure); counted up to
    /// the last whole period before.
    LiftOff,
    /// The object fell off the plate; counted up to the last whole period
    /// before.
    Fell,
}

/// What one run did to the object, over whole periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    /// Time covered \[s\] (whole periods; 0 if not even one was valid).
    pub duration: f64,
    /// Net displacement (x, y \[m\], θ \[rad\]) over `duration`.
    pub displacement: [f64; 3],
    /// Change of the centre of mass's distance from the pivot's vertical
    /// (the Θ_Z axis) over `duration` \[m\], positive outwards.
    pub radial: f64,
    /// Largest |q(t) − q(0)| over `duration`, per object DOF.
    pub excursion: [f64; 3],
    /// How the run ended.
    pub end: RunEnd,
}

impl RunOutcome {
    /// Whether at least one whole period was valid.
    pub fn is_valid(&self) -> bool {
        self.duration > 0.0
    }

    /// Mean velocity over the valid periods (x, y \[m/s\], θ \[rad/s\]); zero
    /// if none.
    pub fn mean_velocity(&self) -> [f64; 3] {
        if self.duration > 0.0 {
            self.displacement.map(|d| d / self.duration)
        } else {
            [0.0; 3]
        }
    }
}

/// Runs `traj` on `model` from rest at `start` for whole periods of length
/// `period` (at most `max_duration`, at least one period), stopping at the
/// first period boundary where the travel on some DOF reaches `stop_travel`
/// (θ scaled by `rim`). The model is reset first.
#[allow(clippy::too_many_arguments)]
pub fn run_motion(
    model: &mut Model,
    mount: &PlateMount,
    traj: &dyn PlateTrajectory6,
    start: [f64; 3],
    h: f64,
    period: f64,
    max_duration: f64,
    stop_travel: f64,
) -> Result<RunOutcome> {
    positive("run step [s]", h, 0.01, "a step in (0, 0.01] s")?;
    positive("run period [s]", period, 100.0, "a period in (0, 100] s")?;
    positive(
        "run max duration [s]",
        max_duration,
        1000.0,
        "a duration in (0, 1000] s",
    )?;
    positive(
        "run stop travel [m]",
        stop_travel,
        10.0,
        "a travel in (0, 10] m",
    )?;
    PlateMount::new(mount.pivot)?;
    let per = math::round(period / h) as usize;
    if per == 0 {
        return Err(PlateError::OutOfRange {
            name: "run period [s]",
            value: period,
            expected: "a period of at least one step",
        });
    }
    let periods = ((max_duration / (per as f64 * h)) as usize).max(1);
    let g = model.params().gravity;
    let rim = model.params().object.shape.bounding_radius();
    model.reset();
    let init = ObjectState::at_rest(start[0], start[1], start[2]);
    init.validate()?;
    let mut s = init;
    let rho0 = math::hypot(init.x - mount.pivot[0], init.y - mount.pivot[1]);
    let mut exc = [0.0f64; 3];
    let mut out = RunOutcome {
        duration: 0.0,
        displacement: [0.0; 3],
        radial: 0.0,
        excursion: [0.0; 3],
        end: RunEnd::Completed,
    };
    for k in 1..=per * periods {
        let t = k as f64 * h;
        let state = traj.state_at(t);
        let kin = mount.kinematics(&state, g)?;
        let report = model.step_kinematics(&mut s, &kin, h)?;
        match report.status {
            ContactStatus::LiftOff => {
                out.end = RunEnd::LiftOff;
                return Ok(out);
            }
            ContactStatus::Fell => {
                out.end = RunEnd::Fell;
                return Ok(out);
            }
            ContactStatus::Stick | ContactStatus::Slip => {}
        }
        let d = [s.x - init.x, s.y - init.y, s.theta - init.theta];
        for i in 0..3 {
            exc[i] = exc[i].max(math::abs(d[i]));
        }
        if k % per == 0 {
            out.radial = math::hypot(s.x - mount.pivot[0], s.y - mount.pivot[1]) - rho0;
            out.duration = t;
            out.displacement = d;
            out.excursion = exc;
            let travel = math::abs(d[0])
                .max(math::abs(d[1]))
                .max(math::abs(d[2]) * rim);
            if travel >= stop_travel {
                out.end = RunEnd::Travelled;
                return Ok(out);
            }
        }
    }
    Ok(out)
}

/// All motions of the sweep for one DOF alone.
pub(super) fn single_motions(cfg: &SweepConfig, dof: Dof, mu: f64, g: f64) -> Vec<MotionSpec> {
    let mut out = Vec::new();
    let slow: &[f64] = if matches!(dof, Dof::ThetaX | Dof::ThetaY) {
        &cfg.slow_tilt_hz
    } else {
        &[]
    };
    for &f in cfg.frequencies_hz.iter().chain(slow.iter()) {
        for a in cfg.amplitudes(dof, f, mu, g) {
            for k in [-cfg.asymmetry, 0.0, cfg.asymmetry] {
                let w = Harmonic2 {
                    amplitude: a,
                    asymmetry: k,
                    frequency: f,
                    phase: 0.0,
                    offset: 0.0,
                };
                out.push(MotionSpec {
                    motion: DofMotion::rest().with(dof, w),
                    period: 1.0 / f,
                    parts: alloc::vec![(dof, w)],
                });
            }
        }
    }
    out
}

/// All motions of the sweep with both DOFs of `pair` moving.
pub(super) fn joint_motions(cfg: &SweepConfig, pair: [Dof; 2], mu: f64, g: f64) -> Vec<MotionSpec> {
    let k = cfg.asymmetry;
    let kappas = [(0.0, 0.0), (k, 0.0), (-k, 0.0), (0.0, k), (0.0, -k)];
    let mut out = Vec::new();
    for &f in &cfg.frequencies_hz {
        for a1 in cfg.amplitudes(pair[0], f, mu, g) {
            for a2 in cfg.amplitudes(pair[1], f, mu, g) {
                for &(k1, k2) in &kappas {
                    for &ph in &cfg.phases {
                        let w1 = Harmonic2 {
                            amplitude: a1,
                            asymmetry: k1,
                            frequency: f,
                            phase: 0.0,
                            offset: 0.0,
                        };
                        let w2 = Harmonic2 {
                            amplitude: a2,
                            asymmetry: k2,
                            frequency: f,
                            phase: ph,
                            offset: 0.0,
                        };
                        out.push(MotionSpec {
                            motion: DofMotion::rest().with(pair[0], w1).with(pair[1], w2),
                            period: 1.0 / f,
                            parts: alloc::vec![(pair[0], w1), (pair[1], w2)],
                        });
                    }
                }
            }
        }
    }
    out
}

pub(super) fn run_all(
    model: &mut Model,
    mount: &PlateMount,
    cfg: &SweepConfig,
    specs: &[MotionSpec],
) -> Result<Vec<RunOutcome>> {
    specs
        .iter()
        .map(|m| {
            run_motion(
                model,
                mount,
                &m.motion,
                cfg.start,
                cfg.step,
                m.period,
                cfg.max_duration,
                cfg.stop_travel,
            )
        })
        .collect()
}
