//! The tick path allocates nothing: the loop thread's allocations over a
//! whole run are the same for 1000 and 3000 ticks (set-up and the summary
//! only), with the built-in plant, the real controller, the sensor and the
//! log queue. A tick that allocated would, under memory pressure or a slow
//! allocator, stall the 1 kHz loop.
//!
//! `cargo test --workspace --release -p plate-ctl --test no_alloc`

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use plate_core::control::Sensor;
use plate_ctl::app::{controller, setup};
use plate_ctl::plant::BuiltinPlant;
use plate_ctl::runner::{LoopOptions, run_loop};
use plate_test_support::{CountingAllocator, allocations, reset_allocations, set_counting};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations_for(ticks: u64) -> u64 {
    let cfg = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper.toml");
    let s = setup(&cfg).unwrap();
    let mut plant = BuiltinPlant::new(s.model.clone()).unwrap();
    let mut ctl = controller(&s).unwrap();
    let mut sensor = Sensor::new(s.sensor).unwrap();
    let opts = LoopOptions {
        fast: true,
        max_ticks: ticks,
        hold_ticks: u64::MAX,
        plant_timeout_ns: 20_000_000,
        reply_wait: Duration::from_micros(600),
        spin_ns: 100_000,
        stall: None,
        limits: s.limits,
        goal: s.run.goal,
        tol_position: s.run.tol_position,
        tol_angle: s.run.tol_angle,
    };
    let (tx, rx) = std::sync::mpsc::sync_channel(1 << 16);
    let drain = std::thread::spawn(move || while rx.recv().is_ok() {});
    let stop = AtomicBool::new(false);
    reset_allocations();
    set_counting(true);
    let r = run_loop(
        &mut plant,
        ctl.as_mut(),
        &mut sensor,
        s.run.start,
        &opts,
        &tx,
        &stop,
    )
    .unwrap();
    set_counting(false);
    drop(tx);
    drain.join().unwrap();
    assert_eq!(r.summary.tick + 1, ticks);
    allocations()
}

#[test]
fn ticks_do_not_allocate() {
    let a = allocations_for(1000);
    let b = allocations_for(3000);
    assert_eq!(
        a,
        b,
        "the loop thread allocated {} times more for 2000 more ticks",
        b as i64 - a as i64
    );
    // Set-up: three histograms and the summary's strings; nothing per tick.
    // (At least the three histograms: the counter does see this thread.)
    assert!((3..20).contains(&a), "{a} allocations in set-up");
}
