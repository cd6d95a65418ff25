//! friction (being written).
