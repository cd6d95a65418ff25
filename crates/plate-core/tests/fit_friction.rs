//! μ fitted back from synthetic logs: the model driven by a plate motion,
//! observed through the project's sensor model (1 kHz, 1 ms latency,
//! σ = 0.2 mm and 0.3°, seeded), then `fit::fit_friction` from a μ it is
//! not told. And data that cannot tell μ are refused, saying why.
//!
//! Run: `cargo test --release -p plate-core --test fit_friction -- --nocapture`.

use plate_core::control::profile::BangProfile;
use plate_core::control::{Sensor, SensorParams};
use plate_core::fit::{FitData, FitError, FitOptions, Frame, StaticFriction, fit_friction};
use plate_core::{Model, ModelParams, ObjectState, PlateState, PlateTrajectory, Sinusoid};

const DT: f64 = 1e-3;

/// The log of `plate` (the state at the end of each step) played on
/// `params` from `start`, seen by the default sensor with `seed`.
fn synthetic(params: &ModelParams, plate: Vec<PlateState>, start: [f64; 3], seed: u64) -> FitData {
    let mut model = Model::new(params.clone()).unwrap();
    let mut sensor = Sensor::new(SensorParams {
        seed,
        ..SensorParams::default()
    })
    .unwrap();
    let mut state = ObjectState::at_rest(start[0], start[1], start[2]);
    let mut frames = Vec::new();
    for (k, p) in plate.iter().enumerate() {
        if let Some(o) = sensor.sample(k as u64, &state) {
            frames.push(Frame {
                tick: o.capture_tick,
                x: o.x,
                y: o.y,
                theta: o.theta,
            });
        }
        model.step(&mut state, p, DT).unwrap();
    }
    FitData {
        dt: DT,
        plate,
        frames,
    }
}

fn disk(mu: f64) -> ModelParams {
    let mut p = ModelParams::paper_disk();
    p.object.mu = mu;
    p
}

/// The paper's rotation experiment (X = 8 sin 10πt mm, Θ = −12 sin 10πt
/// deg) for 2 s from (50, 0) mm.
fn rotation_log(mu: f64, seed: u64) -> FitData {
    let s = Sinusoid::new(0.008, (-12f64).to_radians(), 5.0, 0.0, 0.0).unwrap();
    let plate = (1..=2000).map(|k| s.state_at(k as f64 * DT)).collect();
    synthetic(&disk(mu), plate, [0.05, 0.0, 0.0], seed)
}

/// The plate states at the end of steps 1..=`ticks` of `x` along X, Θ
/// level.
fn x_motion(x: &BangProfile, ticks: usize) -> Vec<PlateState> {
    (1..=ticks)
        .map(|k| {
            let s = x.eval(k as f64 * DT);
            PlateState {
                x: s.p,
                x_dot: s.v,
                x_ddot: s.a,
                ..PlateState::default()
            }
        })
        .collect()
}

/// Three x-slide cycles of the kind of eq. (13): a gentle push of 8 mm
/// (2 m/s², below μg for every μ here: the object rides along) stopped
/// hard (30 m/s², far above μg: it slides on), and a gentle return, with
/// 150 ms rests between them, from (30, 0) mm. The object creeps +x by a
/// μ-dependent amount each cycle.
fn x_slide_log(mu: f64, seed: u64) -> FitData {
    let mut x = BangProfile::empty();
    x.push_move(0.008, 2.0, 30.0);
    x.push_move(-0.008, 2.0, 2.0);
    let cycle = x_motion(&x, (x.duration() / DT).ceil() as usize);
    let mut plate = vec![PlateState::default(); 100];
    for _ in 0..3 {
        plate.extend_from_slice(&cycle);
        plate.extend(vec![PlateState::default(); 150]);
    }
    synthetic(&disk(mu), plate, [0.03, 0.0, 0.0], seed)
}

fn options() -> FitOptions {
    FitOptions {
        threads: 2,
        ..FitOptions::default()
    }
}

#[test]
fn mu_is_recovered_within_2_percent_from_the_rotation_experiment_and_an_x_slide() {
    for (name, log) in [
        ("rotation", rotation_log as fn(f64, u64) -> FitData),
        ("x-slide", x_slide_log),
    ] {
        for (i, mu) in [0.4, 0.6, 0.8].into_iter().enumerate() {
            let data = log(mu, 11 + i as u64);
            let t0 = std::time::Instant::now();
            let fit = fit_friction(&ModelParams::paper_disk(), &data, &options()).unwrap();
            let err = (fit.mu - mu) / mu;
            println!(
                "{name} mu = {mu}: fit {:.4} [{:.4}, {:.4}], error {:+.3} %, sigma {:.3} mm {:.3} deg, {} windows, {} replays, {:.2} s\n{fit}",
                fit.mu,
                fit.mu_interval.low,
                fit.mu_interval.high,
                100.0 * err,
                fit.sigma_position * 1e3,
                fit.sigma_angle.to_degrees(),
                fit.windows,
                fit.replays,
                t0.elapsed().as_secs_f64()
            );
            // The requirement: within 2 % of the true μ.
            assert!(err.abs() < 0.02, "{name} mu {mu}: fit {}", fit.mu);
            // The interval is a real one around the estimate, and (95 %)
            // holds the truth; widened by 2x as six cases at 95 % each
            // would miss once in four runs by chance.
            let (lo, hi) = (fit.mu_interval.low, fit.mu_interval.high);
            assert!(lo < fit.mu && fit.mu < hi, "{lo} {} {hi}", fit.mu);
            let half = 0.5 * (hi - lo);
            assert!((fit.mu - mu).abs() < 2.0 * half.max(1e-9) + 1e-9 || err.abs() < 0.005);
            // The noise estimated from the residuals is the sensor's
            // (0.2 mm, 0.3 deg) within 10 % (thousands of frames).
            assert!((fit.sigma_position / 0.2e-3 - 1.0).abs() < 0.1);
            assert!((fit.sigma_angle / 0.3f64.to_radians() - 1.0).abs() < 0.1);
        }
    }
}

/// A slow tilt to 37° and a quick return, from (50, 20) mm: the object
/// sticks until tan Θ > μ_s, then slides downhill with μ, while Θ stays
/// above atan μ. Its break-away angle tells μ_s apart from μ.
fn tilt_log(params: &ModelParams, seed: u64) -> FitData {
    let mut th = BangProfile::empty();
    th.push_move(0.65, 1.0, 1.0);
    th.push_move(-0.65, 20.0, 20.0);
    let ticks = (th.duration() / DT).ceil() as usize + 300;
    let plate = (1..=ticks)
        .map(|k| {
            let s = th.eval(k as f64 * DT);
            PlateState {
                theta: s.p,
                theta_dot: s.v,
                theta_ddot: s.a,
                ..PlateState::default()
            }
        })
        .collect();
    synthetic(params, plate, [0.05, 0.02, 0.0], seed)
}

#[test]
fn static_friction_is_told_apart_when_the_break_away_shows_it() {
    let mut truth = disk(0.5);
    truth.object = truth.object.with_mu_static(0.7).unwrap();
    let data = tilt_log(&truth, 5);
    let fit = fit_friction(&ModelParams::paper_disk(), &data, &options()).unwrap();
    println!("tilt, mu = 0.5, mu_static = 0.7:\n{fit}");
    // μ from the slide, μ_s from the break-away angle: both within 2 %.
    assert!((fit.mu / 0.5 - 1.0).abs() < 0.02, "{}", fit.mu);
    match fit.mu_static {
        StaticFriction::Fitted {
            mu_static,
            interval,
            ..
        } => {
            assert!((mu_static / 0.7 - 1.0).abs() < 0.02, "{mu_static}");
            assert!(interval.low < mu_static && mu_static < interval.high);
        }
        other => panic!("mu_static not told apart: {other:?}"),
    }
    // The same tilt with μ_s = μ: the fit says it cannot tell them apart,
    // and bounds μ_s close above μ (the break-away angle pins it).
    let data = tilt_log(&disk(0.5), 5);
    let fit = fit_friction(&ModelParams::paper_disk(), &data, &options()).unwrap();
    println!("tilt, mu = mu_static = 0.5:\n{fit}");
    assert!((fit.mu / 0.5 - 1.0).abs() < 0.02, "{}", fit.mu);
    match fit.mu_static {
        StaticFriction::NotSeparable {
            upper_bound: Some(u),
            ..
        } => assert!(u > fit.mu && u < 0.55, "{u}"),
        other => panic!("expected a bound on mu_static: {other:?}"),
    }
}

#[test]
fn data_that_cannot_tell_mu_are_refused_saying_why() {
    // A gentle x move (1 m/s², under μg for every μ ≥ 0.11): no slide.
    let mut x = BangProfile::empty();
    x.push_move(0.005, 1.0, 1.0);
    x.push_move(-0.005, 1.0, 1.0);
    let data = synthetic(&disk(0.6), x_motion(&x, 400), [0.05, 0.0, 0.0], 3);
    let o = FitOptions {
        mu_min: 0.2,
        ..options()
    };
    let e = fit_friction(&ModelParams::paper_disk(), &data, &o).unwrap_err();
    println!("{e}");
    assert!(matches!(e, FitError::NoSliding { mu_min } if mu_min == 0.2));
    assert!(e.to_string().contains("never slides"), "{e}");

    // The same with the whole default range: μ down to 0.02 slides, but
    // every μ ≥ 0.11 sticks alike, so the interval has no upper end.
    let e = fit_friction(&ModelParams::paper_disk(), &data, &options()).unwrap_err();
    println!("{e}");
    assert!(
        matches!(
            e,
            FitError::Unbounded {
                side: plate_core::fit::Side::Upper,
                ..
            }
        ),
        "{e:?}"
    );

    // Too few frames.
    let mut few = rotation_log(0.6, 1);
    few.frames.truncate(5);
    let e = fit_friction(&ModelParams::paper_disk(), &few, &options()).unwrap_err();
    assert_eq!(
        e,
        FitError::TooFewFrames {
            frames: 5,
            needed: 20
        }
    );
    // Inconsistent arrays: a frame after the last step, frames out of order, NaN.
    let mut bad = rotation_log(0.6, 1);
    bad.frames[30].tick = 5000;
    assert!(matches!(
        fit_friction(&ModelParams::paper_disk(), &bad, &options()),
        Err(FitError::InvalidData { index: 30, .. })
    ));
    let mut bad = rotation_log(0.6, 1);
    bad.frames.swap(10, 11);
    assert!(matches!(
        fit_friction(&ModelParams::paper_disk(), &bad, &options()),
        Err(FitError::InvalidData { index: 11, .. })
    ));
    let mut bad = rotation_log(0.6, 1);
    bad.plate[7].theta_ddot = f64::NAN;
    let e = fit_friction(&ModelParams::paper_disk(), &bad, &options()).unwrap_err();
    assert!(matches!(e, FitError::InvalidData { index: 7, .. }), "{e}");
    assert!(e.to_string().contains("finite"), "{e}");
    // Bad options.
    let o = FitOptions {
        mu_min: 0.0,
        ..options()
    };
    assert!(matches!(
        fit_friction(&ModelParams::paper_disk(), &rotation_log(0.6, 1), &o),
        Err(FitError::Param(_))
    ));
}

#[test]
fn the_fit_does_not_depend_on_the_thread_count() {
    let data = x_slide_log(0.6, 2);
    let one = fit_friction(
        &ModelParams::paper_disk(),
        &data,
        &FitOptions {
            threads: 1,
            ..options()
        },
    )
    .unwrap();
    let three = fit_friction(
        &ModelParams::paper_disk(),
        &data,
        &FitOptions {
            threads: 3,
            ..options()
        },
    )
    .unwrap();
    // Bit for bit: the same replays in the same order, only spread over
    // other threads (the batch size is fixed).
    assert_eq!(one, three);
}
