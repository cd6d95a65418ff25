//! pressure (being written).
