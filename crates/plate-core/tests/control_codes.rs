//! The mode and fault codes are a log and Python format: `Mode::code()`,
//! `FaultReason::code()` and their names are the one table every consumer
//! (plate-ctl's `/controller/status`, plate-py, the Python enums) reads, so
//! this test pins them.

use plate_core::control::{FaultReason, Mode};

#[test]
fn mode_codes_and_names_are_the_logged_ones() {
    let modes = [
        (Mode::Idle, 0, "idle"),
        (Mode::Rotate, 1, "rotate"),
        (Mode::TranslateX, 2, "translate_x"),
        (Mode::TranslateY, 3, "translate_y"),
        (Mode::Hold, 4, "hold"),
        (Mode::Done, 5, "done"),
        (Mode::Fault(FaultReason::VisionLost), 6, "fault"),
    ];
    for (m, code, name) in modes {
        assert_eq!(m.code(), code, "{m:?}");
        assert_eq!(m.name(), name, "{m:?}");
        assert_eq!(Mode::NAMES[code as usize], name);
        if !matches!(m, Mode::Fault(_)) {
            assert_eq!((m.fault_code(), m.fault_name()), (0, ""), "{m:?}");
        }
    }
    assert_eq!(Mode::NAMES.len(), modes.len());
}

#[test]
fn fault_codes_and_names_are_the_logged_ones() {
    let names = [
        "non_finite_observation",
        "non_finite_plate",
        "plate_tracking",
        "object_off_plate",
        "observation_jump",
        "bad_timing",
        "vision_lost",
    ];
    assert_eq!(FaultReason::ALL.len(), names.len());
    for (i, (r, name)) in FaultReason::ALL.iter().zip(names).enumerate() {
        assert_eq!(r.code() as usize, i + 1, "{r:?}");
        assert_eq!(r.name(), name);
        assert_eq!(Mode::Fault(*r).fault_code(), r.code());
        assert_eq!(Mode::Fault(*r).fault_name(), name);
    }
}
