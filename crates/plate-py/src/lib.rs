//! The Python bindings (to be written).
