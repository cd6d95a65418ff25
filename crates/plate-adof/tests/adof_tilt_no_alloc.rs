//! The (Θ_X, Θ_Y) plate controller's tick allocates nothing: a counting
//! global allocator counts the allocations made inside
//! `TiltController::update` over a whole goal-set run, planning ticks
//! included.
//!
//! `cargo test --workspace --release --test adof_tilt_no_alloc`

use plate_adof::{TiltController, TiltMode, TiltParams};
use plate_core::control::{Goal, Sensor, SensorParams};
use plate_core::{Model, ModelParams, ObjectState};
use plate_test_support::{CountingAllocator, allocations, set_counting};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn tilt_update_allocates_nothing_over_a_goal_set_run() {
    let mp = ModelParams::paper_disk();
    let mut model = Model::new(mp.clone()).unwrap();
    let tp = TiltParams::for_model(&mp);
    let (mount, dt, g) = (tp.mount, tp.dt, mp.gravity);
    let mut ctrl = TiltController::new(tp).unwrap();
    ctrl.set_goal(Goal::from_mm_deg(70.0, 20.0, 120.0)).unwrap();
    let mut sensor = Sensor::new(SensorParams::default()).unwrap();
    let mut o = ObjectState::at_rest(0.03, -0.02, 0.0);
    let mut modes = 0;
    let mut last = ctrl.mode();
    for tick in 0..8_000u64 {
        let obs = sensor.sample(tick, &o);
        set_counting(true);
        let sp = ctrl.update(obs.as_ref(), tick);
        set_counting(false);
        if ctrl.mode() != last {
            modes += 1;
            last = ctrl.mode();
        }
        let kin = mount.kinematics(&sp, g).unwrap();
        model.step_kinematics(&mut o, &kin, dt).unwrap();
    }
    // The run went through centring, rotation, x and y (each a planning tick).
    assert!(
        modes >= 4 && ctrl.mode() == TiltMode::Done,
        "{modes} mode changes, now {:?}",
        ctrl.mode()
    );
    assert_eq!(
        allocations(),
        0,
        "TiltController::update allocated; the tick must stay allocation-free"
    );
}
