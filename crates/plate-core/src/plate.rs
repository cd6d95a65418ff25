//! plate (being written).
