//! # plate-ctl
//!
//! The hyper plate's embedded control binary: the 1 kHz real-time loop
//! ([`runner`]), its plants ([`plant`]: the built-in plate-core model, or an
//! external plant over UDP with the `plate-wire` protocol), the TOML config
//! ([`config`]), and the MCAP log written off the tick's thread
//! ([`logthread`], schema in the `plate-log` crate).
//!
//! The binary's commands are in [`app`]; `plate-ctl --help` lists them.

pub mod app;
pub mod config;
pub mod control;
pub mod fit;
pub mod live;
pub mod logthread;
pub mod plant;
pub mod rt;
pub mod runner;
pub mod safety;
pub mod stats;
