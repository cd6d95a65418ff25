//! # plate-log
//!
//! The MCAP log of the hyper plate's control binary (`plate-ctl`): the
//! channel names and schemas, a writer (chunked, zstd, one chunk closed per
//! second of ticks so a SIGKILL loses at most about one second), and a
//! reader that returns per-channel columns (`Vec<f64>` / `Vec<u64>` per
//! field, time in seconds) for `hyperplate.read_log` in Python.
//!
//! Foxglove: `/tf` (`foxglove.FrameTransforms`) and `/scene`
//! (`foxglove.SceneUpdate`) use Foxglove's well-known protobuf schemas from
//! the `foxglove` crate, so the 3D panel shows the plate and the object
//! moving; `/log` (`foxglove.Log`) repeats the events for the Log panel; the
//! numeric JSON channels plot directly in the Plot panel (e.g.
//! `/object/true.x_m`).
//!
//! ```no_run
//! let log = plate_log::read_log(std::path::Path::new("runs/paper.mcap"))?;
//! let truth = log.channel("/object/true").unwrap();
//! let (t, x) = (&truth.time_s, truth.f64("x_m").unwrap());
//! # let _ = (t, x);
//! # Ok::<(), plate_log::LogError>(())
//! ```
//!
#![doc = include_str!("../CHANNELS.md")]

pub mod channels;
pub mod error;
pub mod fit_data;
#[cfg(feature = "live")]
pub mod live;
pub mod reader;
pub mod recorder;
pub mod scene;
pub mod sink;
pub mod writer;

pub use channels::{
    CHANNELS, ChannelSchema, ChannelSpec, Encoding, EventMsg, FieldSpec, FieldType, LogMessage,
    MeasuredMsg, ObservationMsg, PlateSample, SetpointMsg, StatusMsg, SummaryMsg, TimingMsg,
    TruthMsg,
};
pub use error::LogError;
pub use fit_data::fit_data;
pub use reader::{ChannelData, Column, LogData, read_log, read_messages, read_raw};
pub use recorder::Recorder;
pub use scene::{ObjectPose, SceneSpec};
pub use sink::Sink;
pub use writer::{LogWriter, McapSink, NS_PER_TICK, TICKS_PER_SECOND, WriterOptions};

/// Name of the MCAP metadata record describing the run.
pub const RUN_METADATA: &str = "hyperplate.run";
