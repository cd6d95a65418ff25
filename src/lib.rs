//! hyperplate: the umbrella crate. It re-exports [`plate_core`] so that the
//! cross-crate tests in `tests/` and benchmarks in `benches/` have one home.
//! Library users depend on the member crates directly.

pub use plate_core;
