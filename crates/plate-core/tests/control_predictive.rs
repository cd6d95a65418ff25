//! The predictive controller in closed loop on the model, next to the
//! paper's scheme: the paper's goal set, the single-axis experiments,
//! seeded random start/goal pairs at the nominal μ and with the plant's μ
//! drawn from [0.40, 0.80] while the controller starts from 0.6, the μ
//! estimate, determinism, the actuator limits and bad tuning.
//!
//! `cargo test --release -p plate-core --test control_predictive -- --nocapture`

use plate_core::control::sensor::Rng;
use plate_core::control::{
    ActuatorLimits, AnyController, Axes, ControlError, Controller, ControllerParams, EventKind,
    Goal, GoalController, Mode, PredictiveController, PredictiveTuning, RunOptions, RunResult,
    Sensor, SensorParams, run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

fn params(mp: &ModelParams, axes: Axes, pos: f64, ang_deg: f64) -> ControllerParams {
    let mut cp = ControllerParams::for_model(mp);
    cp.mu = 0.6;
    cp.axes = axes;
    cp.tolerance.position = pos;
    cp.tolerance.angle = ang_deg.to_radians();
    cp
}

fn predictive(mp: &ModelParams, cp: ControllerParams) -> AnyController {
    predictive_tuned(mp, cp, PredictiveTuning::default())
}

/// The predictive controller with `tuning`, braking its faults at 0.9 of
/// the limits (as `plate-ctl` runs it).
fn predictive_tuned(
    mp: &ModelParams,
    cp: ControllerParams,
    tuning: PredictiveTuning,
) -> AnyController {
    let mut cp = cp;
    cp.tuning.fault_decel_fraction = 0.9;
    AnyController::Predictive(PredictiveController::new(mp, cp, tuning).unwrap())
}

/// One closed-loop run of `ctrl` on the plant `mp` with its μ replaced.
fn run(
    mut ctrl: AnyController,
    mp: &ModelParams,
    plant_mu: f64,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    seed: u64,
    max_ticks: u64,
) -> (RunResult, AnyController) {
    let mut plant = mp.clone();
    plant.object.mu = plant_mu;
    let mut model = Model::new(plant).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(goal.0, goal.1, goal.2))
        .unwrap();
    let mut sensor = Sensor::new(SensorParams {
        seed,
        ..SensorParams::default()
    })
    .unwrap();
    let r = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        ObjectState::at_rest(start.0 * 1e-3, start.1 * 1e-3, start.2.to_radians()),
        &RunOptions {
            max_ticks,
            stop_after_done_ticks: Some(300),
            record: true,
        },
    )
    .unwrap();
    (r, ctrl)
}

fn assert_within_limits(r: &RunResult, l: &ActuatorLimits) {
    for rec in &r.records {
        assert!(
            l.contains(&rec.setpoint),
            "set-point beyond the limits at tick {}",
            rec.tick
        );
    }
}

/// The run settled with nothing lifted (the first lift-off shown), nothing
/// fallen, and every set-point inside the limits.
fn assert_settled_safely(r: &RunResult, l: &ActuatorLimits) {
    let lifted = r.events.iter().find(|e| e.kind == EventKind::LiftOff);
    assert!(lifted.is_none(), "lift-off: {lifted:?}");
    assert!(!r.has(EventKind::Fell));
    assert!(r.settled_tick.is_some(), "never settled");
    assert_within_limits(r, l);
}

#[test]
fn goal_set_single_axes_and_limits_next_to_the_paper_scheme() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let (pr, pc) = run(
        predictive(&mp, cp),
        &mp,
        0.6,
        (30.0, -20.0, 0.0),
        (70.0, 20.0, 120.0),
        1,
        12_000,
    );
    let (sr, _) = run(
        AnyController::Paper(Controller::new(cp).unwrap()),
        &mp,
        0.6,
        (30.0, -20.0, 0.0),
        (70.0, 20.0, 120.0),
        1,
        12_000,
    );
    let t = |r: &RunResult| r.settled_tick.map(|k| k as f64 * 1e-3);
    println!(
        "goal set (30, -20, 0) -> (70, 20, 120) +-2 mm +-3 deg: predictive {:?} s, paper scheme {:?} s; mu estimate {:.3}",
        t(&pr),
        t(&sr),
        pc.progress().mu_estimate
    );
    // a segment's plan depends on where the last one left the object, so
    // a camera seed may cost tens of ms (a dropped plan is made again): the
    // target holds for the median over camera seeds 1-5, each within 0.1 s
    // of it (measured 3.056, 2.970, 2.971, 2.970, 2.970 s; sixteen seeds
    // with `compare_controllers --task`: 2.970-3.056 s, median 2.970 s; the
    // paper's scheme 7.2 s)
    let mut times = vec![t(&pr).expect("the predictive controller never settled")];
    assert!(!pr.has(EventKind::Fell) && !pr.has(EventKind::LiftOff));
    assert_within_limits(&pr, &cp.limits);
    for seed in 2..=5 {
        let (r, _) = run(
            predictive(&mp, cp),
            &mp,
            0.6,
            (30.0, -20.0, 0.0),
            (70.0, 20.0, 120.0),
            seed,
            12_000,
        );
        assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
        assert_within_limits(&r, &cp.limits);
        times.push(t(&r).unwrap_or(f64::INFINITY));
    }
    println!("goal set over camera seeds 1-5: {times:?} s");
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    assert!(sorted[2] <= 3.0, "median {} s of {times:?}", sorted[2]);
    assert!(sorted[4] <= 3.1, "slowest {} s of {times:?}", sorted[4]);

    let cx = params(&mp, Axes::X_ONLY, 1e-3, 2.0);
    let (xr, _) = run(
        predictive(&mp, cx),
        &mp,
        0.6,
        (25.1, 0.0, 0.0),
        (70.0, 0.0, 0.0),
        2,
        5000,
    );
    let cy = params(&mp, Axes::Y_ONLY, 1e-3, 2.0);
    let (yr, _) = run(
        predictive(&mp, cy),
        &mp,
        0.6,
        (50.0, -30.1, 0.0),
        (50.0, 20.0, 0.0),
        3,
        8000,
    );
    println!(
        "x 25.1 -> 70 mm: {:?} s (paper 1.4 s); y -30.1 -> 20 mm: {:?} s (paper 1.0 s)",
        t(&xr),
        t(&yr)
    );
    // x: the sawtooth moves about 20 mm per 0.4 s; 1.2 s is the target
    assert!(t(&xr).expect("x never settled") <= 1.2);
    // y: one slide through the band's friction angles, guarded in flight;
    // measured 0.743 s; 0.9 s is the target
    assert!(t(&yr).expect("y never settled") <= 0.9);
    assert_within_limits(&xr, &cx.limits);
    assert_within_limits(&yr, &cy.limits);
}

#[test]
fn reruns_are_bit_identical() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let go = || {
        run(
            predictive(&mp, cp),
            &mp,
            0.55,
            (30.0, -20.0, 0.0),
            (70.0, 20.0, 120.0),
            9,
            3000,
        )
        .0
    };
    let (a, b) = (go(), go());
    assert_eq!(a.records.len(), b.records.len());
    for (p, q) in a.records.iter().zip(&b.records) {
        assert_eq!(p.setpoint.x.to_bits(), q.setpoint.x.to_bits());
        assert_eq!(p.setpoint.theta.to_bits(), q.setpoint.theta.to_bits());
        assert_eq!(p.object.x.to_bits(), q.object.x.to_bits());
    }
}

/// The real-time loop runs the planning an update leaves (`think`) once the
/// set-point is out; other callers leave it to the next update. Both must
/// give the same bits, a goal changed mid-run included (it runs what is left
/// first), and the run must have planned and moved (else both are trivially
/// equal).
#[test]
fn planning_after_the_setpoint_gives_the_bits_of_planning_in_the_next_update() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let go = |explicit: bool| {
        let mut ctrl = predictive(&mp, cp);
        ctrl.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
        let mut model = Model::new(mp.clone()).unwrap();
        let mut sensor = Sensor::new(SensorParams {
            seed: 5,
            ..SensorParams::default()
        })
        .unwrap();
        let mut object = ObjectState::at_rest(30e-3, -20e-3, 0.0);
        let mut measured = plate_core::PlateState::default();
        let mut out = Vec::new();
        for tick in 0..2500 {
            if tick == 1200 {
                ctrl.set_goal(Goal::from_mm_deg(50.0, 0.0, 60.0)).unwrap();
            }
            let obs = sensor.sample(tick, &object);
            let sp = ctrl.update(obs.as_ref(), &measured, tick);
            if explicit {
                ctrl.think();
            }
            model.step(&mut object, &sp, 1e-3).unwrap();
            measured = sp;
            out.push([sp.x.to_bits(), sp.theta.to_bits(), object.y.to_bits()]);
        }
        let AnyController::Predictive(p) = &ctrl else {
            unreachable!()
        };
        (out, p.planning_steps(), object)
    };
    let (a, steps_a, end) = go(true);
    let (b, steps_b, _) = go(false);
    assert_eq!(a, b);
    // the lazy run has one tick's planning still pending
    assert!(
        steps_a >= steps_b && steps_b > 10_000,
        "{steps_a} {steps_b}"
    );
    assert!((end.x - 30e-3).abs() > 10e-3, "the object moved: {end:?}");
}

/// A task: start and goal (x mm, y mm, θ deg) and the plant's μ.
type Task = ((f64, f64, f64), (f64, f64, f64), f64);

/// Seeded pairs over the reachable region (any heading), plant μ from `mu`.
fn pairs(n: usize, seed: u64, mu: Option<(f64, f64)>) -> Vec<Task> {
    let mp = ModelParams::paper_disk();
    let probe = Controller::new(ControllerParams::for_model(&mp)).unwrap();
    let (x0, x1, y0, y1) = probe.reachable_region();
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut pose = || loop {
                let p = (
                    (x0 + (x1 - x0) * rng.uniform()) * 1e3,
                    (y0 + (y1 - y0) * rng.uniform()) * 1e3,
                    -180.0 + 360.0 * rng.uniform(),
                );
                if probe.check_goal(&Goal::from_mm_deg(p.0, p.1, p.2)).is_ok() {
                    break p;
                }
            };
            let (s, g) = (pose(), pose());
            let m = mu
                .map(|(lo, hi)| lo + (hi - lo) * rng.uniform())
                .unwrap_or(0.6);
            (s, g, m)
        })
        .collect()
}

struct Tally {
    ok: usize,
    falls: usize,
    lift_offs: usize,
    times: Vec<f64>,
    mu_err: Vec<f64>,
    /// Per pair that slid 1 s in all: the worst |μ̂/μ − 1| from then on.
    mu_err_after_1s: Vec<f64>,
}

fn tally(kind: &str, tasks: &[Task], horizon_s: f64) -> Tally {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let mut t = Tally {
        ok: 0,
        falls: 0,
        lift_offs: 0,
        times: vec![],
        mu_err: vec![],
        mu_err_after_1s: vec![],
    };
    for (i, (s, g, mu)) in tasks.iter().enumerate() {
        let c = if kind == "paper" {
            AnyController::Paper(Controller::new(cp).unwrap())
        } else {
            predictive(&mp, cp)
        };
        let ticks = (horizon_s * 1000.0) as u64 + 500;
        let (r, c) = run(c, &mp, *mu, *s, *g, 100 + i as u64, ticks);
        assert_within_limits(&r, &cp.limits);
        t.falls += r.has(EventKind::Fell) as usize;
        t.lift_offs += r.has(EventKind::LiftOff) as usize;
        if r.has(EventKind::Fell) || r.has(EventKind::LiftOff) {
            let at = r
                .events
                .iter()
                .find(|e| matches!(e.kind, EventKind::Fell | EventKind::LiftOff));
            println!("{kind}: pair {i} {s:?} -> {g:?} plant mu {mu:.3}: {at:?}");
        }
        t.mu_err.push((c.progress().mu_estimate / mu - 1.0).abs());
        if let Some(from) = r.slid_for(1000) {
            let worst = r.records[from..]
                .iter()
                .map(|k| (k.mu_estimate / mu - 1.0).abs())
                .fold(0.0, f64::max);
            t.mu_err_after_1s.push(worst);
        }
        if let Some(k) = r.settled_tick
            && (k as f64) * 1e-3 <= horizon_s
        {
            t.ok += 1;
            t.times.push(k as f64 * 1e-3);
        }
    }
    t.times.sort_by(f64::total_cmp);
    t.mu_err.sort_by(f64::total_cmp);
    let q = |v: &[f64], p: f64| {
        if v.is_empty() {
            f64::NAN
        } else {
            v[((v.len() - 1) as f64 * p) as usize]
        }
    };
    println!(
        "{kind:>10}: {}/{} within {horizon_s} s, median {:.2} s, p90 {:.2} s, falls {}, lift-offs {}, |mu error| median {:.3}; after 1 s of sliding within 5 % in {} of {}",
        t.ok,
        tasks.len(),
        q(&t.times, 0.5),
        q(&t.times, 0.9),
        t.falls,
        t.lift_offs,
        q(&t.mu_err, 0.5),
        t.mu_err_after_1s.iter().filter(|&&e| e <= 0.05).count(),
        t.mu_err_after_1s.len()
    );
    t
}

#[test]
fn random_pairs_at_the_nominal_mu() {
    let tasks = pairs(30, 11, None);
    let p = tally("predictive", &tasks, 10.0);
    tally("paper", &tasks, 10.0);
    // measured 100 % over 1000 pairs (seed 7; 99.7 % over 300 of seed 11),
    // median 3.0 s; falls are never acceptable. 29 of 30: one unlucky pair
    assert_eq!(p.falls, 0);
    assert_eq!(p.lift_offs, 0);
    assert!(p.ok + 1 >= tasks.len(), "{} of {}", p.ok, tasks.len());
    let median = p.times[p.times.len() / 2];
    assert!(median < 4.0, "median {median} s (measured 3.0 to 3.3 s)");
}

#[test]
fn random_pairs_with_the_plant_mu_in_0_4_to_0_8_never_drop_the_object() {
    let tasks = pairs(30, 12, Some((0.4, 0.8)));
    let p = tally("predictive", &tasks, 15.0);
    let s = tally("paper", &tasks, 15.0);
    println!("falls: predictive {}, paper scheme {}", p.falls, s.falls);
    // the μ band around the estimate covers the plant's μ: no fall, no
    // lift-off; and the paper's scheme, with its fall check, drops nothing
    // either (it may refuse)
    assert_eq!(p.falls, 0);
    assert_eq!(p.lift_offs, 0);
    assert_eq!(s.falls, 0);
    // measured 99.5 % over 1000 pairs (seed 8): 29 of 30, one unlucky pair
    assert!(p.ok + 1 >= tasks.len(), "{} of {}", p.ok, tasks.len());
    // the estimate: within 5 % for most runs (measured median 0.4 %)
    assert!(p.mu_err[p.mu_err.len() / 2] < 0.05);
    // and within 5 % from the end of the object's first second of sliding
    // on (measured 97.0 % of 958 pairs over 1000 of seed 8; the misses are
    // x-sawtooth fits, whose response is not monotonic in μ, put right by
    // the next slide); here measured 27 of 29, asserted at least 85 %
    let close = p.mu_err_after_1s.iter().filter(|&&e| e <= 0.05).count();
    assert!(
        close as f64 >= 0.85 * p.mu_err_after_1s.len() as f64,
        "{close} of {}",
        p.mu_err_after_1s.len()
    );
    assert!(
        p.mu_err_after_1s.len() >= 25,
        "only {} slid 1 s",
        p.mu_err_after_1s.len()
    );
}

#[test]
fn bad_tuning_is_refused_with_its_name() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let bad = [
        PredictiveTuning {
            steps_per_tick: 0,
            ..PredictiveTuning::default()
        },
        PredictiveTuning {
            rot_x_amplitude: 0.05,
            ..PredictiveTuning::default()
        },
        PredictiveTuning {
            mu_band_initial: f64::NAN,
            ..PredictiveTuning::default()
        },
        PredictiveTuning {
            reenter_fraction: 0.1,
            ..PredictiveTuning::default()
        },
    ];
    for t in bad {
        match PredictiveController::new(&mp, cp, t) {
            Err(ControlError::ParamOutOfRange { name, .. }) => {
                assert!(name.starts_with("predictive."))
            }
            other => panic!("expected an out-of-range error, got {other:?}"),
        }
    }
    // a goal off the plate is refused as by the paper's scheme
    let mut c = PredictiveController::new(&mp, cp, PredictiveTuning::default()).unwrap();
    assert!(matches!(
        c.set_goal(Goal::from_mm_deg(150.0, 0.0, 0.0)),
        Err(ControlError::GoalUnreachable { .. })
    ));
}

#[test]
fn a_nominal_object_with_static_friction_is_planned_with_one_mu() {
    // the controller estimates one μ; a nominal μ_s below the controller's
    // μ must not make its planning model invalid
    let mut mp = ModelParams::paper_disk();
    mp.object.mu = 0.4;
    mp.object.mu_static = Some(0.5);
    let mut cp = ControllerParams::for_model(&mp);
    cp.mu = 0.6;
    cp.tuning.fault_decel_fraction = 0.9;
    let c = PredictiveController::new(&mp, cp, PredictiveTuning::default());
    assert!(c.is_ok(), "{:?}", c.err());
}

/// Runs the predictive controller on the paper's disk at the nominal μ
/// from `start` to `goal` once per camera seed; each run must settle within
/// `limit_s` with no fall and no lift-off, inside the limits.
fn settles_for_each_seed(
    what: &str,
    start: (f64, f64, f64),
    goal: (f64, f64, f64),
    seeds: &[u64],
    limit_s: f64,
) {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    for &seed in seeds {
        let (r, c) = run(predictive(&mp, cp), &mp, 0.6, start, goal, seed, 10_000);
        let t = r.settled_tick.map(|k| k as f64 * 1e-3);
        let f = r.final_object;
        println!(
            "{what}, camera seed {seed}: settled {t:?} s, final ({:.1}, {:.1}, {:.1}), mu {:.3}",
            f.x * 1e3,
            f.y * 1e3,
            f.theta.to_degrees(),
            c.progress().mu_estimate
        );
        assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
        let t = t.expect("never settled");
        assert!(t < limit_s, "settled at {t} s");
        assert_within_limits(&r, &cp.limits);
    }
}

/// A half turn asked for with the disk 5.9 mm to the −y side of the bar
/// axis: inside the spot's loose width, but there every burst long and
/// strong enough for the whole turn lifts it. The controller must still
/// turn it (a shorter burst that is safe, or the disk slid to within 1.5 mm
/// of the spot first) rather than probe along x until its time runs out,
/// which it did before either existed (about one seeded random pair in a
/// hundred is like this one). Three camera seeds; measured 3.3 to 6.0 s, so
/// 8 s says "reached", not "fast".
#[test]
fn a_turn_with_no_safe_burst_where_the_object_is_is_made_at_the_spot() {
    settles_for_each_seed(
        "turn from 5.9 mm off the axis",
        (40.239409936085295, -5.924431308176857, -155.75264857749352),
        (55.71945168129605, 14.679364782627928, 31.45619048739445),
        &[1661, 2, 4],
        8.0,
    );
}

/// A goal 31.9 mm off the bar axis, where the disk overhangs the plate's
/// edge by 16 mm and keeps 0.28 of its mean pressure at rest (tipping from
/// about 37 mm). A slide short enough to land there sits near the friction
/// angle, where 6 % less μ (the band's floor) slides it half as far again
/// and tips it, so slides alone crept up in ever smaller steps and did not
/// settle in 10 s; the controller creeps the last millimetres instead.
/// Three camera seeds (measured 5.3 to 5.5 s); 10 s is the random pairs'
/// horizon.
#[test]
fn a_goal_over_the_y_edge_is_reached_without_lifting_the_object() {
    settles_for_each_seed(
        "goal over the y edge",
        (26.09126063609752, -30.154719222502877, 6.744841950419726),
        (40.640150467931534, 31.920935599935078, -168.83776669186508),
        &[1399, 2, 3],
        10.0,
    );
}

/// The paper's y experiment (−30.1 → 20 mm) with the predictive controller
/// at `tuning`, plant μ `mu`, camera `seed`: the run, when it settled \[s\],
/// and how many tilts it made (the plate leaving level; a slide chained
/// onto the one before without a pause counts on its own).
fn y_experiment(
    mp: &ModelParams,
    cp: ControllerParams,
    tuning: PredictiveTuning,
    mu: f64,
    seed: u64,
    max_ticks: u64,
) -> (RunResult, Option<f64>, usize) {
    let ctrl = predictive_tuned(mp, cp, tuning);
    let (r, _) = run(
        ctrl,
        mp,
        mu,
        (50.0, -30.1, 0.0),
        (50.0, 20.0, 0.0),
        seed,
        max_ticks,
    );
    let t = r.settled_tick.map(|k| k as f64 * 1e-3);
    let level = |th: f64| th.abs() < 1e-9;
    let tilts = r
        .records
        .windows(2)
        .filter(|w| level(w[0].setpoint.theta) && !level(w[1].setpoint.theta))
        .count();
    (r, t, tilts)
}

/// With μ known to ±6 % (a calibrated prior), the paper's y experiment
/// (−30.1 → 20 mm, ±1 mm, the disk overhanging the −y edge by 14 mm at
/// the start): the slide sized for the goal lands 14 mm too far at the
/// band's low end and tips the disk there, so it must be cut. It is cut
/// only as far as the low end needs (the largest strength safe there, by
/// bisection), which carries the disk most of the way in one slide: at
/// most two y segments in all. A plain 0.75× cut took it 27 mm and needed
/// three (1.36 s). Three camera seeds; measured 0.60 s (one slide) for
/// each, the in-flight guard on (without it 0.62 s for two and 1.05 s in
/// two slides for the third).
#[test]
fn a_slide_cut_for_the_band_low_end_is_cut_no_further_than_it_needs() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::Y_ONLY, 1e-3, 2.0);
    let tuning = PredictiveTuning {
        mu_band_initial: 0.06,
        ..PredictiveTuning::default()
    };
    for seed in [3, 4, 5] {
        let (r, t, slides) = y_experiment(&mp, cp, tuning, 0.6, seed, 5000);
        println!(
            "y -30.1 -> 20 mm, mu known to 6 %, camera seed {seed}: {t:?} s in {slides} y segments"
        );
        assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
        assert!(slides <= 2, "{slides} y segments");
        // 1.25 s: the 1.05 s measured without the guard for two slides, and a
        // camera seed's spread
        assert!(t.expect("never settled") <= 1.25);
        assert_within_limits(&r, &cp.limits);
    }
}

/// The in-flight guard of a y-slide, with μ unknown to ±35 %: the paper's y
/// experiment (−30.1 → 20 mm, ±1 mm) is planned for the goal at μ̂, tilting
/// slowly through the band's friction angles, and the guard brakes the
/// slide from its own frames where the band's low end would carry the disk
/// too far. At the nominal μ that is one slide within 0.9 s (measured:
/// 0.743 and 0.755 s over two camera seeds; tilted fast, the guard braked
/// a 2 mm probe at the friction angle before the frames could rule the
/// band's low end out, and two slides took 1.08 s; planned safe open-loop
/// across the band, three slides and 1.50 s); at μ 0.42 and 0.78 (near the
/// band's ends) it reaches the goal without a fall or a lift-off, inside
/// the limits.
#[test]
fn a_y_slide_guarded_in_flight_reaches_the_goal_in_one_slide() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::Y_ONLY, 1e-3, 2.0);
    let guarded = PredictiveTuning::default();
    let open_loop = PredictiveTuning {
        y_guard_sigmas: 0.0,
        ..guarded
    };
    let mut times = [0.0_f64; 2];
    for (i, tuning) in [guarded, open_loop].into_iter().enumerate() {
        for (mu, seed) in [(0.6, 3), (0.6, 4), (0.42, 5), (0.78, 6)] {
            if i == 1 && mu != 0.6 {
                continue;
            }
            let (r, t, slides) = y_experiment(&mp, cp, tuning, mu, seed, 8000);
            println!(
                "guard {}: y -30.1 -> 20 mm at plant mu {mu}, camera seed {seed}: {t:?} s in {slides} y segments",
                i == 0
            );
            assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
            assert_within_limits(&r, &cp.limits);
            let t = t.expect("never settled");
            if mu == 0.6 {
                times[i] = times[i].max(t);
                if i == 0 {
                    assert_eq!(slides, 1, "y segments");
                }
            }
        }
    }
    // the acceptance target; the guard saves at least 0.5 s of the 0.75 s
    // measured
    assert!(times[0] <= 0.9, "guarded: {} s", times[0]);
    assert!(times[1] - times[0] >= 0.5, "{times:?}");
}

/// A turn on a plant that turns faster than the controller's μ says (plant
/// μ 0.5, the controller sure of 0.6 to ±6 %: 50 → 50 mm, 0 → 100°) is
/// faded out near its aim by the burst's replay, which plays the fade from
/// the estimate to rest and stops the burst once that passes the goal. The
/// check comes round every 30 ticks or so, 3–4° of this turn, and a fade
/// then waits for a phase of the tilt swing where it tilts no harder than
/// the burst (see `a_faded_burst_tilts_no_harder_than_it_was_planned`), up
/// to a quarter period more: the first burst ends within 4.5° past the
/// goal (measured 4.4°; 2.8° when a fade could start at any phase; played
/// to its planned end it went 5.7° past). The plate never leaves its
/// limits, and nothing lifts.
#[test]
fn a_burst_turning_faster_than_planned_is_faded_out_near_its_aim() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 1e-3, 2.0);
    let tuning = PredictiveTuning::default().with_mu_band_initial(0.06);
    let ctrl = predictive_tuned(&mp, cp, tuning);
    let (r, ctrl) = run(
        ctrl,
        &mp,
        0.5,
        (50.0, 0.0, 0.0),
        (50.0, 0.0, 100.0),
        1,
        6000,
    );
    assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
    assert_within_limits(&r, &cp.limits);
    let AnyController::Predictive(p) = &ctrl else {
        unreachable!()
    };
    assert!(p.faded_bursts() >= 1, "no burst faded");
    let first_end = r
        .records
        .windows(2)
        .find(|w| w[0].mode == Mode::Rotate && w[1].mode != Mode::Rotate)
        .expect("a turn");
    let past = first_end[1].object.theta.to_degrees() - 100.0;
    println!("first turn ends {past:+.2} deg past the goal");
    assert!(past <= 4.5, "{past} deg past the goal");
}

/// A y-slide that ends with the disk over the plate's −y edge (goal centre
/// 31.1 mm from the middle, 15 mm of its radius beyond the edge), on a
/// plant whose μ (0.736) is above the controller's start (0.6): the object
/// slides slower than planned, so the tilt-back comes with it elsewhere
/// than the plan's own check had it, and the tilt-back's roll steepens the
/// pressure field of the overhanging disk. The guard checks each brake for
/// the overhang under the steepest roll played while the object overhangs,
/// half a grid cell further out than it gets (checked only past the aim,
/// at the roll there, this task lifted the disk for 30 ms). Nothing lifts,
/// the goal is reached, and the plate keeps its limits.
#[test]
fn a_slide_braked_over_an_edge_keeps_its_support_at_a_higher_mu() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let (r, _) = run(
        predictive(&mp, cp),
        &mp,
        0.7364486950880103,
        (78.53526015659479, 23.360790137802194, 15.660214465141877),
        (42.38528627188017, -31.081608528583466, 105.22099344941654),
        1625,
        15_000,
    );
    assert_settled_safely(&r, &cp.limits);
}

/// A half turn from near the bar axis (x 43 → 22 mm, y 2 → −21 mm,
/// 179° → 0°), planning 96 steps a tick. The first burst, started 0.8 mm
/// off where it was planned, is faded out on a replay's warning; begun at
/// the wrong phase of the tilt swing, the fade's ramp added its slope to
/// the swing, tilted at 265 rad/s² where the burst's own peak was 190, and
/// lifted the disk's edge for 13 ms. A fade now waits for a phase where it
/// tilts no harder than the burst: nothing lifts, the goal is reached.
#[test]
fn a_faded_burst_tilts_no_harder_than_it_was_planned() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let tuning = PredictiveTuning {
        steps_per_tick: 96,
        ..PredictiveTuning::default()
    };
    let (r, ctrl) = run(
        predictive_tuned(&mp, cp, tuning),
        &mp,
        0.6,
        (43.43217804837221, 2.2545513068666923, 179.3405769016855),
        (21.87415997524171, -20.72744657838759, -0.1700842321849052),
        1258,
        10_000,
    );
    let AnyController::Predictive(p) = &ctrl else {
        unreachable!()
    };
    assert!(
        p.faded_bursts() >= 1,
        "no burst was faded: the case is not tested"
    );
    assert_settled_safely(&r, &cp.limits);
}

/// x 28 → 81 mm, y 11 → −8 mm, 150° → 136°: at the goal the disk hangs
/// 15 mm over the plate's far x edge. Moved there first, its y-slides found
/// no safe strength and its creeps stalled: not settled in 10 s. The y move
/// now goes first, with the object still on the plate; measured 1.61 s
/// (3 s allows for a camera seed's tens of ms and then some).
#[test]
fn a_goal_over_an_x_edge_gets_its_y_move_first() {
    let mp = ModelParams::paper_disk();
    let cp = params(&mp, Axes::ALL, 2e-3, 3.0);
    let (r, _) = run(
        predictive(&mp, cp),
        &mp,
        0.6,
        (28.303455170396635, 11.487824976405776, 149.96836315532062),
        (81.11636944303086, -8.207767190005974, 135.9911784970181),
        1161,
        10_000,
    );
    let t = r.settled_tick.map(|k| k as f64 * 1e-3);
    println!("goal 15 mm over the far edge: settled at {t:?} s");
    assert!(t.is_some_and(|t| t <= 3.0), "settled at {t:?} s");
    assert!(!r.has(EventKind::Fell) && !r.has(EventKind::LiftOff));
    assert_within_limits(&r, &cp.limits);
}
