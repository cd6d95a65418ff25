//! The MCAP log schema (to be written).
