//! A closed-loop controller of its own for the other decoupled pattern of
//! Table I, the (Θ_X, Θ_Y) plate (Fig. 6(h)): a plate that can only tilt.
//!
//! # Primitives
//!
//! - **x-translation**: a rest-to-rest tilt pulse of Θ_Y (raised-cosine
//!   ramps, a hold) beyond atan μ: the object slides down the slope, towards
//!   +x for Θ_Y > 0. Tilting about y makes the pressure slope along x only,
//!   the direction of the slide, so the slide makes no moment and no y force
//!   (exactly, for a disk: Table I finds x decoupled to round-off);
//! - **y-translation**: the same with Θ_X (Θ_X > 0 slides towards −y);
//! - **rotation**: a two-axis wobble, the tilt vector turning round the
//!   pivot, `Θ_X = B e(t) sin ωt`, `Θ_Y = −σ B e(t) cos ωt` with a raised-
//!   cosine envelope e(t) (one period up, N periods held, one period down).
//!   Beyond atan μ the object slides in a small orbit; its sliding velocity
//!   lags the turning slope, so it crosses the pressure gradient of the
//!   wobble's Θ̈ (which points along the slope): that makes a friction moment
//!   of one sign per turn direction, σ = +1 counter-clockwise. Single tilts
//!   cannot do this (their slide is along their own pressure gradient,
//!   Table I (d), (f)); same-frequency tilts in phase are a single tilt about
//!   a diagonal.
//!
//! Each pulse is sized by a one-dimensional Coulomb slide predictor (the
//! plant's implicit step on one axis, with the normal specific force
//! `g cos Θ ∓ Θ̈ s − 2 Θ̇ v` and the centrifugal `Θ̇² s` of a tilt about an
//! axis at distance s) and a gain learned from the measured outcome of the
//! previous cycles; the ramps are as short as the pressure allows (the Θ̈ of
//! the ramp may use half of the normal specific force over the object's
//! extent). The wobble's rotation per period is learned the same way.
//!
//! # Scheme
//!
//! The wobble orbits the object around its position and, off the pivot,
//! adds centrifugal and Θ̈ pressure terms that grow with the distance; so the
//! scheme first brings the object to the pivot (plate centre), turns it
//! there, and then goes to the goal position, x then y. Translations never
//! disturb θ, so there is no re-entry into the rotation unless θ leaves the
//! tolerance. Each cycle is planned from the latest vision frame once the
//! object has settled after the previous one.
//!
//! # Contract
//!
//! [`TiltController::update`] is called once per tick (1 ms) with the latest
//! vision frame (or `None`) and the tick index; it returns the six-DOF plate
//! set-point for the END of the tick (only Θ_X and Θ_Y move). It allocates
//! nothing, reads no clock, draws no random numbers; the same inputs give
//! bit-identical outputs (tested: `tests/adof_tilt_no_alloc.rs`,
//! `tests/adof_tilt_control.rs`). The commanded tilt never exceeds
//! [`TiltParams::max_tilt`]. A planning tick sizes a pulse with two
//! 16-step bisections over the 1-D predictor (about 0.4 ms on this
//! machine's release build); the other ticks evaluate a profile. Invalid
//! (non-finite) frames are ignored. There is no fault mode: the plate only
//! ever tilts within its limit and returns to level between cycles.

mod controller;
mod params;
mod pulse;
mod runner;

pub use controller::*;
pub use params::*;
pub use pulse::*;
pub use runner::*;

#[cfg(test)]
mod tests {
    use super::*;
    use plate_core::control::Goal;
    use plate_core::model::ModelParams;

    #[test]
    fn profiles_start_and_end_at_rest_and_match_their_derivatives() {
        let pl = Pulse {
            axis: SlideAxis::X,
            tilt: 0.6,
            ramp: 0.2,
            hold: 0.1,
        };
        let w = Wobble {
            direction: 1.0,
            amplitude: 0.6,
            frequency: 2.0,
            periods: 2,
        };
        assert_eq!(pl.eval(0.0), (0.0, 0.0, 0.0));
        assert_eq!(pl.eval(pl.duration()), (0.0, 0.0, 0.0));
        assert_eq!(w.eval(w.duration())[1], (0.0, 0.0, 0.0));
        // Central differences (dt = 1e-6 s) agree to 1e-4 of the scale:
        // truncation ~ dt² q⃛ ≈ 1e-9, round-off ~ 1e-16 / 1e-6.
        let dt = 1e-6;
        for i in 1..50 {
            let t = i as f64 * 0.0213;
            let (a, b) = (pl.eval(t - dt), pl.eval(t + dt));
            let c = pl.eval(t);
            assert!(((b.0 - a.0) / (2.0 * dt) - c.1).abs() < 1e-4 * 10.0);
            assert!(((b.1 - a.1) / (2.0 * dt) - c.2).abs() < 1e-4 * 100.0);
            let (a, b, c) = (w.eval(t - dt), w.eval(t + dt), w.eval(t));
            for j in 0..2 {
                assert!(((b[j].0 - a[j].0) / (2.0 * dt) - c[j].1).abs() < 1e-4 * 10.0);
                assert!(((b[j].1 - a[j].1) / (2.0 * dt) - c[j].2).abs() < 1e-4 * 100.0);
            }
        }
    }

    #[test]
    fn sized_pulses_are_monotone_in_the_target_and_keep_pressure() {
        let p = TiltParams::for_model(&ModelParams::paper_disk());
        let mut last = 0.0;
        for target in [0.5e-3, 2e-3, 8e-3, 20e-3] {
            let pl = size_pulse(&p, SlideAxis::Y, 1.0, 0.01, target);
            let PulsePrediction {
                travel,
                min_normal: min_n,
                ..
            } = predict_pulse(&p, &pl, 0.01);
            assert!(
                (travel - target).abs() < 0.05 * target + 1e-5,
                "{target} -> {travel}"
            );
            assert!(travel > last);
            last = travel;
            assert!(min_n > 0.0, "pressure margin {min_n}");
            // Θ_X < 0 slides towards +y.
            assert!(pl.tilt < 0.0);
        }
    }

    #[test]
    fn bad_parameters_and_goals_are_rejected() {
        let mut p = TiltParams::for_model(&ModelParams::paper_disk());
        p.max_tilt = 0.3;
        assert!(TiltController::new(p).is_err());
        let mut c = TiltController::new(TiltParams::for_model(&ModelParams::paper_disk())).unwrap();
        assert!(
            c.set_goal(Goal {
                x: 0.2,
                y: 0.0,
                theta: 0.0
            })
            .is_err()
        );
        assert!(
            c.set_goal(Goal {
                x: 0.05,
                y: 0.0,
                theta: f64::NAN
            })
            .is_err()
        );
        assert!(c.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).is_ok());
    }
}
