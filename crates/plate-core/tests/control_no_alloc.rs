//! The 1 kHz tick allocates nothing: a counting global allocator counts the
//! allocations made inside `Controller::update` (and `Sensor::sample`) over
//! a whole goal-set run, planning ticks included, after a 50-tick warm-up.
//!
//! `cargo test --workspace --release --test control_no_alloc`

use plate_core::control::{Controller, ControllerParams, Goal, Sensor, SensorParams, SetPoint};
use plate_core::{Model, ModelParams, ObjectState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static COUNT: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
        COUNTING.store(tick >= 50, Ordering::SeqCst);
        let obs = sensor.sample(tick, &o);
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        COUNTING.store(false, Ordering::SeqCst);
        model.step(&mut o, &sp, dt).unwrap();
        measured = sp;
        cycles_seen = ctrl.progress().cycles;
    }
    let n = COUNT.load(Ordering::SeqCst);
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
    COUNT.store(0, Ordering::SeqCst);
    for tick in 0..5_000u64 {
        COUNTING.store(tick >= 50, Ordering::SeqCst);
        let obs = sensor.sample(tick, &o);
        let sp = ctrl.update(obs.as_ref(), &measured, tick);
        COUNTING.store(false, Ordering::SeqCst);
        model.step(&mut o, &sp, dt).unwrap();
        measured = sp;
    }
    assert!(ctrl.progress().cycles >= 3, "planned and ran segments");
    assert_eq!(COUNT.load(Ordering::SeqCst), 0, "allocations inside update");
}
