//! The reader: a log into per-channel columns (for numpy), or typed messages.
//!
//! Reads complete logs and logs cut short (a killed run): it keeps every
//! message of the complete chunks, and of a chunk cut short whatever
//! decodes whole (a zstd stream cut mid-way still yields its first frames'
//! records), and says why it stopped.

use std::collections::BTreeMap;
use std::path::Path;

use mcap::records::Record;
use serde::de::DeserializeOwned;

use crate::channels::{self, Encoding, FieldType, LogMessage};
use crate::error::LogError;

/// One column of a channel: one value per message.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// A float field.
    F64(Vec<f64>),
    /// An unsigned integer field.
    U64(Vec<u64>),
    /// A string field.
    Text(Vec<String>),
}

impl Column {
    fn new(ty: FieldType) -> Self {
        match ty {
            FieldType::F64 => Column::F64(Vec::new()),
            FieldType::U64 => Column::U64(Vec::new()),
            FieldType::Text => Column::Text(Vec::new()),
        }
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// True when the column holds no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values if this is a float column.
    pub fn as_f64(&self) -> Option<&[f64]> {
        match self {
            Column::F64(v) => Some(v),
            _ => None,
        }
    }

    /// The values if this is an integer column.
    pub fn as_u64(&self) -> Option<&[u64]> {
        match self {
            Column::U64(v) => Some(v),
            _ => None,
        }
    }

    /// The values if this is a string column.
    pub fn as_text(&self) -> Option<&[String]> {
        match self {
            Column::Text(v) => Some(v),
            _ => None,
        }
    }
}

/// All messages of one channel, as columns.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelData {
    /// The topic.
    pub topic: String,
    /// The schema name.
    pub schema_name: String,
    /// The message encoding (`json` or `protobuf`).
    pub message_encoding: String,
    /// Log time of each message \[s\] (tick × 1 ms).
    pub time_s: Vec<f64>,
    /// Log time of each message \[ns\].
    pub log_time_ns: Vec<u64>,
    /// One column per field of the channel's schema ([`crate::CHANNELS`]);
    /// empty for the protobuf channels, which only report their times.
    pub columns: BTreeMap<String, Column>,
}

impl ChannelData {
    /// Number of messages.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when the channel has no message.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// A float column by name.
    pub fn f64(&self, field: &str) -> Option<&[f64]> {
        self.columns.get(field).and_then(Column::as_f64)
    }

    /// An integer column by name.
    pub fn u64(&self, field: &str) -> Option<&[u64]> {
        self.columns.get(field).and_then(Column::as_u64)
    }

    /// A string column by name.
    pub fn text(&self, field: &str) -> Option<&[String]> {
        self.columns.get(field).and_then(Column::as_text)
    }
}

/// A whole log in columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogData {
    /// Channels by topic (every registered channel, even without messages).
    pub channels: BTreeMap<String, ChannelData>,
    /// MCAP metadata records by name (e.g. [`crate::RUN_METADATA`]).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// True when the file ended with its footer (the run finished cleanly).
    pub complete: bool,
    /// Why reading stopped early (a truncated file), if it did.
    pub stopped_early: Option<String>,
    /// Messages read.
    pub messages: u64,
}

impl LogData {
    /// A channel by topic.
    pub fn channel(&self, topic: &str) -> Option<&ChannelData> {
        self.channels.get(topic)
    }
}

struct ScanState {
    schemas: BTreeMap<u16, (String, String)>,
    channels: BTreeMap<u16, (String, String, String)>,
    complete: bool,
    stopped_early: Option<String>,
}

/// What [`scan`] reports, record by record.
trait Visitor {
    fn channel(&mut self, _topic: &str, _schema: &str, _encoding: &str) {}
    fn message(&mut self, topic: &str, log_time: u64, data: &[u8]) -> Result<(), LogError>;
    fn metadata(&mut self, _name: String, _map: BTreeMap<String, String>) {}
}

/// Walks every record of the file in order, reporting to `v`.
fn scan(path: &Path, v: &mut dyn Visitor) -> Result<ScanState, LogError> {
    let buf = std::fs::read(path).map_err(|source| LogError::Open {
        path: path.display().to_string(),
        source,
    })?;
    if !buf.starts_with(mcap::MAGIC) {
        return Err(LogError::NotMcap {
            path: path.display().to_string(),
            reason: "it does not start with the MCAP magic bytes".into(),
        });
    }
    let mut st = ScanState {
        schemas: BTreeMap::new(),
        channels: BTreeMap::new(),
        complete: false,
        stopped_early: None,
    };
    let reader = mcap::read::ChunkFlattener::new_with_options(
        &buf,
        mcap::read::Options::IgnoreEndMagic.into(),
    )
    .map_err(|e| LogError::NotMcap {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    for rec in reader {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                st.stopped_early = Some(e.to_string());
                break;
            }
        };
        match rec {
            Record::Schema { header, .. } => {
                st.schemas
                    .insert(header.id, (header.name.clone(), header.encoding.clone()));
            }
            Record::Channel(c) => {
                if st.channels.contains_key(&c.id) {
                    continue;
                }
                let schema = st
                    .schemas
                    .get(&c.schema_id)
                    .map(|s| s.0.clone())
                    .unwrap_or_default();
                v.channel(&c.topic, &schema, &c.message_encoding);
                st.channels
                    .insert(c.id, (c.topic.clone(), schema, c.message_encoding.clone()));
            }
            Record::Message { header, data } => {
                let Some((topic, _, _)) = st.channels.get(&header.channel_id) else {
                    return Err(LogError::Corrupt(format!(
                        "message on unknown channel id {}",
                        header.channel_id
                    )));
                };
                v.message(topic, header.log_time, &data)?;
            }
            Record::Metadata(m) => v.metadata(m.name, m.metadata),
            Record::Footer(_) => st.complete = true,
            _ => {}
        }
    }
    if st.stopped_early.is_some() {
        st.complete = false;
    }
    Ok(st)
}

/// Reads a log into per-channel columns.
///
/// A log cut short by a crash is read up to its last complete chunk, plus
/// any whole messages that decode from a chunk cut short (every one of them
/// intact: records are length-prefixed); [`LogData::complete`] is then false and [`LogData::stopped_early`] says
/// where reading stopped. A file that is not MCAP at all is an error.
pub fn read_log(path: &Path) -> Result<LogData, LogError> {
    struct V(LogData);
    impl Visitor for V {
        fn channel(&mut self, topic: &str, schema: &str, enc: &str) {
            let mut columns = BTreeMap::new();
            if let Some(spec) = channels::channel(topic)
                && spec.encoding == Encoding::Json
            {
                for f in spec.fields {
                    columns.insert(f.name.to_string(), Column::new(f.ty));
                }
            }
            self.0.channels.insert(
                topic.to_string(),
                ChannelData {
                    topic: topic.to_string(),
                    schema_name: schema.to_string(),
                    message_encoding: enc.to_string(),
                    time_s: Vec::new(),
                    log_time_ns: Vec::new(),
                    columns,
                },
            );
        }
        fn message(&mut self, topic: &str, t: u64, data: &[u8]) -> Result<(), LogError> {
            self.0.messages += 1;
            let Some(ch) = self.0.channels.get_mut(topic) else {
                return Ok(());
            };
            let index = ch.time_s.len();
            // Division is correctly rounded: tick k gives exactly the double nearest k/1000.
            ch.time_s.push(t as f64 / 1e9);
            ch.log_time_ns.push(t);
            if ch.columns.is_empty() {
                return Ok(());
            }
            let bad = |reason: String| LogError::BadMessage {
                topic: topic.to_string(),
                index,
                reason,
            };
            let obj: serde_json::Map<String, serde_json::Value> =
                serde_json::from_slice(data).map_err(|e| bad(e.to_string()))?;
            for (name, col) in ch.columns.iter_mut() {
                let v = obj
                    .get(name)
                    .ok_or_else(|| bad(format!("field `{name}` missing")))?;
                let wrong = || bad(format!("field `{name}` has the wrong type: {v}"));
                match col {
                    Column::F64(c) => c.push(v.as_f64().ok_or_else(wrong)?),
                    Column::U64(c) => c.push(v.as_u64().ok_or_else(wrong)?),
                    Column::Text(c) => c.push(v.as_str().ok_or_else(wrong)?.to_string()),
                }
            }
            Ok(())
        }
        fn metadata(&mut self, name: String, map: BTreeMap<String, String>) {
            self.0.metadata.insert(name, map);
        }
    }
    let mut v = V(LogData::default());
    let st = scan(path, &mut v)?;
    let mut out = v.0;
    out.complete = st.complete;
    out.stopped_early = st.stopped_early;
    Ok(out)
}

/// Reads every message of one JSON channel as its typed struct (e.g.
/// [`crate::SummaryMsg`]), in log order, tolerating a truncated file.
pub fn read_messages<M: LogMessage + DeserializeOwned>(path: &Path) -> Result<Vec<M>, LogError> {
    struct V<M>(Vec<M>);
    impl<M: LogMessage + DeserializeOwned> Visitor for V<M> {
        fn message(&mut self, topic: &str, _: u64, data: &[u8]) -> Result<(), LogError> {
            if topic == M::CHANNEL.topic {
                let index = self.0.len();
                self.0.push(
                    serde_json::from_slice(data).map_err(|e| LogError::BadMessage {
                        topic: topic.to_string(),
                        index,
                        reason: e.to_string(),
                    })?,
                );
            }
            Ok(())
        }
    }
    let mut v = V(Vec::new());
    scan(path, &mut v)?;
    Ok(v.0)
}

/// Reads the raw payloads of one channel (e.g. `/tf` for decoding with
/// `foxglove::Decode`), with their log times \[ns\].
pub fn read_raw(path: &Path, topic: &str) -> Result<Vec<(u64, Vec<u8>)>, LogError> {
    struct V<'a>(&'a str, Vec<(u64, Vec<u8>)>);
    impl Visitor for V<'_> {
        fn message(&mut self, topic: &str, t: u64, data: &[u8]) -> Result<(), LogError> {
            if topic == self.0 {
                self.1.push((t, data.to_vec()));
            }
            Ok(())
        }
    }
    let mut v = V(topic, Vec::new());
    scan(path, &mut v)?;
    Ok(v.1)
}
