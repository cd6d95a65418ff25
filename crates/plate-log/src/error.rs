//! The crate's error type.

/// Everything that can go wrong writing or reading a log.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The log file could not be created.
    #[error("cannot create log file {path}: {source}")]
    Create {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The log file could not be opened or read.
    #[error("cannot read log file {path}: {source}")]
    Open {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not an MCAP file.
    #[error("{path} is not an MCAP log: {reason}")]
    NotMcap {
        /// The path.
        path: String,
        /// What the MCAP reader said.
        reason: String,
    },
    /// An I/O error while writing.
    #[error("log I/O error: {0}")]
    Io(std::io::Error),
    /// The MCAP library failed.
    #[error("MCAP error: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message could not be encoded as JSON.
    #[error("cannot encode a log message as JSON: {0}")]
    Encode(serde_json::Error),
    /// A message could not be encoded as protobuf.
    #[error("cannot encode a Foxglove message: {0}")]
    Protobuf(String),
    /// The foxglove crate has no schema for a type (should not happen).
    #[error("no Foxglove schema for {0}")]
    MissingSchema(&'static str),
    /// A message was written to a channel that is not registered.
    #[error("channel {0} is not registered in the log")]
    UnknownChannel(&'static str),
    /// A writer option is out of range.
    #[error("writer option {name} = {value} is out of range; allowed: {allowed}")]
    BadOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: u64,
        /// What is allowed.
        allowed: String,
    },
    /// The scene cannot be drawn.
    #[error("bad scene: {0}")]
    BadScene(String),
    /// A message in the log does not match its channel's schema.
    #[error("message {index} on {topic} does not match its schema: {reason}")]
    BadMessage {
        /// The topic.
        topic: String,
        /// Index of the message within its channel.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// The log lacks what a friction fit needs.
    #[error("the log cannot be fitted: {0}")]
    NotFittable(String),
    /// The live stream's address cannot be listened on.
    #[error(
        "cannot serve the live stream on {addr}: {source}; give a local address and a free port with --live HOST:PORT (e.g. 127.0.0.1:8765, or port 0 for any free one)"
    )]
    LiveBind {
        /// The address asked for.
        addr: std::net::SocketAddr,
        /// Why it failed.
        source: std::io::Error,
    },
    /// The log's records are inconsistent.
    #[error("corrupt log: {0}")]
    Corrupt(String),
}
