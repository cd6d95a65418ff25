//! The 1 kHz tick allocates nothing: a counting global allocator counts the
//! allocations made inside `Controller::update` (and `Sensor::sample`) over
//! a whole goal-set run, planning ticks included, after a 50-tick warm-up.
//!
//! `cargo test --workspace --release --test control_no_alloc`

use plate_core::control::{Controller, ControllerParams, Goal, Sensor, SensorParams, SetPoint};
use plate_core::{Model, ModelParams, ObjectState};
use plate_test_support::{CountingAllocator, allocations, set_counting};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn update_allocates_nothing_over_a_goal_set_run() {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let cp = ControllerParams::for_model(&mp);
    let dt = cp.dt;
    let mut ctrl = Controller::new(cp).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
    let mut sensor = Sensor::new(SensorParams {
        dropout_probability: 0.05,
        ..SensorParams::default()
    })
    .unwrap();
    let mut o = ObjectState::at_rest(0.03, -0.02, 0.0);
    let mut measured = SetPoint::default();
    let mut cycles_seen = 0;
    for tick in 0..10_000u64 {
        set_counting(tick >= 50);
        let obs = sensor.sample(tick, &o);
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        set_counting(false);
        model.step(&mut o, &sp, dt).unwrap();
        measured = sp;
        cycles_seen = ctrl.progress().cycles;
    }
    let n = allocations();
    assert_eq!(
        n, 0,
        "the controller tick must not allocate (real-time loop); {n} allocations over 9950 ticks"
    );
    // the run exercised planning: several rotation, x and y cycles were designed
    assert!(cycles_seen >= 5, "only {cycles_seen} cycles");
}

#[test]
fn predictive_update_allocates_nothing_over_a_goal_set_run() {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let mut ctrl = plate_core::control::PredictiveController::for_model(&mp).unwrap();
    let dt = ctrl.params().dt;
    ctrl.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
    let mut sensor = Sensor::new(SensorParams::default()).unwrap();
    let mut o = ObjectState::at_rest(0.03, -0.02, 0.0);
    let mut measured = SetPoint::default();
    let before = allocations();
    for tick in 0..5_000u64 {
        set_counting(tick >= 50);
        let obs = sensor.sample(tick, &o);
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        set_counting(false);
        model.step(&mut o, &sp, dt).unwrap();
        measured = sp;
    }
    assert!(ctrl.progress().cycles >= 3, "planned and ran segments");
    // planning, the observer and the μ fit run inside update on their own
    // copies of the model, made at construction
    let n = allocations() - before;
    assert_eq!(
        n, 0,
        "{n} allocations inside the predictive update over 4950 ticks"
    );
}
