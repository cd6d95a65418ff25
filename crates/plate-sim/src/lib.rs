//! The rapier scene (to be written).
