//! Where encoded messages go: the MCAP log ([`crate::McapSink`]) and, with
//! the `live` feature, the Foxglove WebSocket stream (`crate::live`).
//!
//! [`crate::Recorder`] encodes each message once and hands the same bytes to
//! every sink, so the log and the stream carry one encoding of one channel
//! table ([`crate::CHANNELS`]).

use crate::channels::ChannelSpec;
use crate::error::LogError;

/// A destination of encoded channel messages.
pub trait Sink {
    /// Takes one message of `spec` (encoded per its schema) at `tick`.
    fn put(&mut self, spec: &'static ChannelSpec, tick: u64, data: &[u8]) -> Result<(), LogError>;
}
