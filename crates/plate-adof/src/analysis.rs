//! The computed Table I: for each of the 15 pairs of active plate DOFs,
//! which object motions it can produce.
//!
//! # Method
//!
//! For a pair (q₁, q₂) the sweep drives the model with every motion of a
//! fixed, finite family ([`SweepConfig`]): each DOF alone, and both together,
//! each DOF with a [`Harmonic2`] waveform (sinusoid or with a second harmonic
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

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::PI;

use super::motion::{Dof, DofMotion, Harmonic2, PlateMount, PlateTrajectory6};
use plate_core::error::{PlateError, Result, finite, positive};
use plate_core::math;
use plate_core::model::{ContactStatus, Model, ModelParams, ObjectState};

/// The nine patterns of two ADOFs of the paper's Fig. 6 (a)–(i).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Pattern {
    /// (a) two horizontal translations: (X, Y).
    A,
    /// (b) a horizontal and the vertical translation: (X, Z), (Y, Z).
    B,
    /// (c) a horizontal translation and the rotation about the same axis:
    /// (X, Θ_X), (Y, Θ_Y) (the pizza / hyper plate arrangement).
    C,
    /// (d) a horizontal translation and the rotation about the other
    /// horizontal axis: (X, Θ_Y), (Y, Θ_X).
    D,
    /// (e) a horizontal translation and the rotation about the vertical:
    /// (X, Θ_Z), (Y, Θ_Z).
    E,
    /// (f) the vertical translation and a horizontal rotation: (Z, Θ_X),
    /// (Z, Θ_Y).
    F,
    /// (g) the vertical translation and rotation: (Z, Θ_Z).
    G,
    /// (h) the two horizontal rotations: (Θ_X, Θ_Y).
    H,
    /// (i) a horizontal rotation and the rotation about the vertical:
    /// (Θ_X, Θ_Z), (Θ_Y, Θ_Z).
    I,
}

/// The paper's Table I row of a pattern: whether it can produce f_X, f_Y
/// and n_Z ("Three DOFs") and two decoupled object DOFs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperRow {
    /// "Three DOFs" column.
    pub three_dofs: bool,
    /// "Two decoupled DOFs" column.
    pub two_decoupled: bool,
}

impl Pattern {
    /// All nine, (a) to (i).
    pub const ALL: [Pattern; 9] = [
        Pattern::A,
        Pattern::B,
        Pattern::C,
        Pattern::D,
        Pattern::E,
        Pattern::F,
        Pattern::G,
        Pattern::H,
        Pattern::I,
    ];

    /// The pattern of the pair (a, b) (either order); errors when a == b.
    pub fn of(a: Dof, b: Dof) -> Result<Pattern> {
        use Dof::*;
        if a == b {
            return Err(PlateError::OutOfRange {
                name: "ADOF pair (the same DOF twice), DOF index",
                value: a.index() as f64,
                expected: "two different DOFs",
            });
        }
        let (a, b) = if a.index() < b.index() {
            (a, b)
        } else {
            (b, a)
        };
        Ok(match (a, b) {
            (X, Y) => Pattern::A,
            (X | Y, Z) => Pattern::B,
            (X, ThetaX) | (Y, ThetaY) => Pattern::C,
            (X, ThetaY) | (Y, ThetaX) => Pattern::D,
            (X | Y, ThetaZ) => Pattern::E,
            (Z, ThetaX | ThetaY) => Pattern::F,
            (Z, ThetaZ) => Pattern::G,
            (ThetaX, ThetaY) => Pattern::H,
            (ThetaX | ThetaY, ThetaZ) => Pattern::I,
            // Sorted distinct pairs are all matched above; kept total.
            _ => {
                return Err(PlateError::OutOfRange {
                    name: "ADOF pair, DOF index",
                    value: a.index() as f64,
                    expected: "two different DOFs",
                });
            }
        })
    }

    /// "(a)" … "(i)".
    pub fn label(self) -> &'static str {
        match self {
            Pattern::A => "(a)",
            Pattern::B => "(b)",
            Pattern::C => "(c)",
            Pattern::D => "(d)",
            Pattern::E => "(e)",
            Pattern::F => "(f)",
            Pattern::G => "(g)",
            Pattern::H => "(h)",
            Pattern::I => "(i)",
        }
    }

    /// The paper's Table I: (c)–(f), (h), (i) have three DOFs; (c) and (h)
    /// two decoupled DOFs.
    pub fn paper(self) -> PaperRow {
        let three_dofs = matches!(
            self,
            Pattern::C | Pattern::D | Pattern::E | Pattern::F | Pattern::H | Pattern::I
        );
        let two_decoupled = matches!(self, Pattern::C | Pattern::H);
        PaperRow {
            three_dofs,
            two_decoupled,
        }
    }
}

/// The 15 unordered pairs of distinct DOFs, in Table I's order.
pub fn all_pairs() -> [[Dof; 2]; 15] {
    use Dof::*;
    [
        [X, Y],
        [X, Z],
        [Y, Z],
        [X, ThetaX],
        [Y, ThetaY],
        [X, ThetaY],
        [Y, ThetaX],
        [X, ThetaZ],
        [Y, ThetaZ],
        [Z, ThetaX],
        [Z, ThetaY],
        [Z, ThetaZ],
        [ThetaX, ThetaY],
        [ThetaX, ThetaZ],
        [ThetaY, ThetaZ],
    ]
}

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
    fn signature(&self, swap: bool) -> ([bool; 3], [bool; 3], bool, bool) {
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

/// All motions of the sweep for one DOF alone.
fn single_motions(cfg: &SweepConfig, dof: Dof, mu: f64, g: f64) -> Vec<MotionSpec> {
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
fn joint_motions(cfg: &SweepConfig, pair: [Dof; 2], mu: f64, g: f64) -> Vec<MotionSpec> {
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

fn run_all(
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

/// Decides a pair's evidence from its runs.
fn evidence(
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
struct Caps {
    discarded: usize,
    velocity_min: [f64; 3],
    velocity_max: [f64; 3],
    extreme_motions: [[String; 2]; 3],
    generates: [bool; 3],
    radial_velocity: [f64; 2],
    radial_reversible: bool,
    coupling: [[f64; 2]; 3],
    coupling_motions: [[String; 2]; 3],
    decoupled: [bool; 3],
}

fn caps(runs: &[(&MotionSpec, &RunOutcome)], rim: f64, th: &Thresholds) -> Caps {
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

#[cfg(test)]
mod tests {
    use super::*;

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
