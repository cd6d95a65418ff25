//! math (being written).
