//! Determinism as a contract: the same input sequence gives bit-identical
//! set-points, and a whole closed-loop run (plant + seeded sensor +
//! controller) is bit-identical when repeated.
//!
//! `cargo test --workspace --release --test control_determinism`

use plate_core::control::{
    Controller, ControllerParams, Goal, Observation, RunOptions, Sensor, SensorParams, SetPoint,
    run_closed_loop,
};
use plate_core::{Model, ModelParams, ObjectState};

fn bits(s: &SetPoint) -> [u64; 6] {
    [
        s.x.to_bits(),
        s.x_dot.to_bits(),
        s.x_ddot.to_bits(),
        s.theta.to_bits(),
        s.theta_dot.to_bits(),
        s.theta_ddot.to_bits(),
    ]
}

fn closed_loop() -> Vec<([u64; 6], [u64; 3])> {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut ctrl = Controller::new(ControllerParams::for_model(&mp)).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(65.0, 10.0, -60.0)).unwrap();
    let mut sensor = Sensor::new(SensorParams {
        dropout_probability: 0.1,
        seed: 99,
        ..SensorParams::default()
    })
    .unwrap();
    let res = run_closed_loop(
        &mut model,
        &mut ctrl,
        &mut sensor,
        ObjectState::at_rest(0.035, -0.01, 0.5),
        &RunOptions {
            max_ticks: 6000,
            ..RunOptions::default()
        },
    )
    .unwrap();
    res.records
        .iter()
        .map(|r| {
            (
                bits(&r.setpoint),
                [
                    r.object.x.to_bits(),
                    r.object.y.to_bits(),
                    r.object.theta.to_bits(),
                ],
            )
        })
        .collect()
}

#[test]
fn closed_loop_runs_are_bit_identical() {
    let a = closed_loop();
    let b = closed_loop();
    assert_eq!(a.len(), 6000);
    assert!(a == b, "two identical runs differ");
    // and the run actually moved the plate
    assert!(a.iter().any(|(s, _)| s[0] != 0));
}

#[test]
fn same_inputs_give_bit_identical_setpoints() {
    // record the inputs of one run, replay them into a fresh controller
    let mp = ModelParams::paper_disk();
    let cp = ControllerParams::for_model(&mp);
    let mut model = Model::new(mp).unwrap();
    let mut sensor = Sensor::new(SensorParams::default()).unwrap();
    let mut c1 = Controller::new(cp).unwrap();
    c1.set_goal(Goal::from_mm_deg(60.0, -15.0, 45.0)).unwrap();
    let mut c2 = c1.clone();
    let mut o = ObjectState::at_rest(0.04, 0.01, 0.0);
    let mut measured = SetPoint::default();
    let mut inputs: Vec<(Option<Observation>, SetPoint, u64)> = Vec::new();
    let mut out1 = Vec::new();
    for tick in 0..5000 {
        let obs = sensor.sample(tick, &o);
        let sp = c1.update(obs.as_ref(), &measured, tick);
        inputs.push((obs, measured, tick));
        out1.push(bits(&sp));
        model.step(&mut o, &sp, cp.dt).unwrap();
        measured = sp;
    }
    let out2: Vec<_> = inputs
        .iter()
        .map(|(obs, m, t)| bits(&c2.update(obs.as_ref(), m, *t)))
        .collect();
    assert_eq!(out1, out2);
}
