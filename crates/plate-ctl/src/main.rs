//! The control binary (to be written).
fn main() {}
