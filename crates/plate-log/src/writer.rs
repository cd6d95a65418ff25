//! The MCAP sink: chunked, zstd-compressed, one chunk per second of ticks;
//! and [`LogWriter`], a [`Recorder`] writing into it alone.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::MessageHeader;

use crate::channels::{self, ChannelSpec, LogMessage};
use crate::error::LogError;
use crate::recorder::{Recorder, tick_ns};
use crate::scene::{ObjectPose, SceneSpec};
use crate::sink::Sink;

/// Ticks per second of the control loop (the log's time base: tick × 1 ms).
pub const TICKS_PER_SECOND: u64 = 1000;
/// Nanoseconds per tick.
pub const NS_PER_TICK: u64 = 1_000_000;

/// Options of [`LogWriter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriterOptions {
    /// A chunk is closed (compressed, written and flushed to the OS) once its
    /// messages span this many ticks, so a SIGKILL loses at most this much
    /// log time plus what is still queued (default: 1000 = 1 s; range
    /// 1..=60000).
    pub chunk_ticks: u64,
    /// Transforms are written every this many ticks (default 10 = 100 Hz;
    /// range 1..=1000).
    pub tf_every_ticks: u64,
    /// The scene is rewritten every this many ticks (default 1000 = 1 s;
    /// range 1..=600000).
    pub scene_every_ticks: u64,
}

impl Default for WriterOptions {
    fn default() -> Self {
        Self {
            chunk_ticks: TICKS_PER_SECOND,
            tf_every_ticks: 10,
            scene_every_ticks: TICKS_PER_SECOND,
        }
    }
}

impl WriterOptions {
    pub(crate) fn validate(&self) -> Result<(), LogError> {
        let check = |name: &'static str, v: u64, max: u64| {
            if v == 0 || v > max {
                Err(LogError::BadOption {
                    name,
                    value: v,
                    allowed: format!("1..={max}"),
                })
            } else {
                Ok(())
            }
        };
        check("chunk_ticks", self.chunk_ticks, 60_000)?;
        check("tf_every_ticks", self.tf_every_ticks, 1000)?;
        check("scene_every_ticks", self.scene_every_ticks, 600_000)
    }
}

/// The MCAP log as a [`Sink`]: every channel of [`channels::CHANNELS`] is
/// registered up front, each message is written at its tick's log time
/// (tick × 1 ms). Not real-time safe (allocates, compresses, does I/O): use
/// it from a logging thread, never from the control tick.
pub struct McapSink {
    w: mcap::Writer<BufWriter<File>>,
    chunk_ticks: u64,
    ids: BTreeMap<&'static str, u16>,
    seq: BTreeMap<u16, u32>,
    chunk_start_tick: Option<u64>,
    messages: u64,
}

impl std::fmt::Debug for McapSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapSink")
            .field("chunk_ticks", &self.chunk_ticks)
            .field("messages", &self.messages)
            .finish_non_exhaustive()
    }
}

impl McapSink {
    /// Creates the file and registers every channel of [`channels::CHANNELS`]
    /// with the schema [`ChannelSpec::schema`] gives. `metadata` is written
    /// as the MCAP metadata record `hyperplate.run` (e.g. the config text,
    /// the plant, the mode). Only `opts.chunk_ticks` matters here.
    pub fn create(
        path: &Path,
        opts: WriterOptions,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Self, LogError> {
        opts.validate()?;
        let file = File::create(path).map_err(|source| LogError::Create {
            path: path.display().to_string(),
            source,
        })?;
        let mut w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            // Single-threaded zstd: worker threads would compete with the
            // control thread on a 2-core machine.
            .compression_threads(0)
            // Chunks are closed explicitly every `chunk_ticks`; this only
            // bounds a chunk if a burst of messages ever exceeds it.
            .chunk_size(Some(16 * 1024 * 1024))
            .profile("hyperplate")
            .create(BufWriter::new(file))?;
        let mut ids = BTreeMap::new();
        for spec in channels::CHANNELS {
            let s = spec.schema()?;
            let schema_id = w.add_schema(&s.name, &s.encoding, &s.data)?;
            let id = w.add_channel(
                schema_id,
                spec.topic,
                spec.message_encoding(),
                &BTreeMap::new(),
            )?;
            ids.insert(spec.topic, id);
        }
        w.write_metadata(&mcap::records::Metadata {
            name: crate::RUN_METADATA.to_string(),
            metadata: metadata.clone(),
        })?;
        Ok(Self {
            w,
            chunk_ticks: opts.chunk_ticks,
            ids,
            seq: BTreeMap::new(),
            chunk_start_tick: None,
            messages: 0,
        })
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Closes the chunk once it spans `chunk_ticks` (the SIGKILL bound).
    fn after_write(&mut self, tick: u64) -> Result<(), LogError> {
        match self.chunk_start_tick {
            None => self.chunk_start_tick = Some(tick),
            Some(start) if tick >= start.saturating_add(self.chunk_ticks) => {
                self.w.flush()?;
                self.chunk_start_tick = None;
            }
            Some(_) => {}
        }
        Ok(())
    }

    /// Closes the current chunk and flushes it to the OS now.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.w.flush()?;
        self.chunk_start_tick = None;
        Ok(())
    }

    /// Writes the summary section and the footer, and syncs the file.
    pub fn finish(mut self) -> Result<(), LogError> {
        self.w.finish()?;
        let bw = self.w.into_inner();
        let file = bw.into_inner().map_err(|e| LogError::Io(e.into_error()))?;
        file.sync_all().map_err(LogError::Io)?;
        Ok(())
    }
}

impl Sink for McapSink {
    fn put(&mut self, spec: &'static ChannelSpec, tick: u64, data: &[u8]) -> Result<(), LogError> {
        let id = *self
            .ids
            .get(spec.topic)
            .ok_or(LogError::UnknownChannel(spec.topic))?;
        let seq = self.seq.entry(id).or_insert(0);
        *seq = seq.wrapping_add(1);
        let t = tick_ns(tick);
        self.w.write_to_known_channel(
            &MessageHeader {
                channel_id: id,
                sequence: *seq,
                log_time: t,
                publish_time: t,
            },
            data,
        )?;
        self.messages += 1;
        self.after_write(tick)
    }
}

/// Writes a run's log: a [`Recorder`] feeding an [`McapSink`] alone (the
/// control binary puts a live stream beside it). Not real-time safe: use it
/// from a logging thread, never from the control tick.
#[derive(Debug)]
pub struct LogWriter {
    rec: Recorder,
    sink: McapSink,
}

impl LogWriter {
    /// Creates the file and registers every channel of [`channels::CHANNELS`].
    /// `metadata` is written as the MCAP metadata record `hyperplate.run`
    /// (e.g. the config text, the plant, the mode).
    pub fn create(
        path: &Path,
        opts: WriterOptions,
        scene: SceneSpec,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Self, LogError> {
        let rec = Recorder::new(opts, scene)?;
        let sink = McapSink::create(path, opts, metadata)?;
        Ok(Self { rec, sink })
    }

    /// The writer's options.
    pub fn options(&self) -> &WriterOptions {
        self.rec.options()
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.sink.messages()
    }

    /// Writes one message of a JSON channel at its tick.
    pub fn write<M: LogMessage>(&mut self, msg: &M) -> Result<(), LogError> {
        self.rec.write(msg, &mut self.sink)
    }

    /// Writes an event to `/events` and, as a `foxglove.Log` line, to `/log`.
    /// `level` is `info`, `warn` or `error` (anything else logs as unknown).
    pub fn write_event(&mut self, ev: &crate::EventMsg) -> Result<(), LogError> {
        self.rec.write_event(ev, &mut self.sink)
    }

    /// Writes the transforms (`/tf`) if `tick` is on the transform grid, and
    /// the scene (`/scene`) at the first call and every `scene_every_ticks`.
    /// `plate` is (X \[m\], Θ \[rad\]); `object` the pose to draw the object at
    /// (true if known, else observed); `observed` the last vision sample.
    pub fn write_frame(
        &mut self,
        tick: u64,
        plate: (f64, f64),
        object: Option<ObjectPose>,
        observed: Option<ObjectPose>,
    ) -> Result<(), LogError> {
        self.rec
            .write_frame(tick, plate, object, observed, &mut self.sink)
    }

    /// Writes the scene now.
    pub fn write_scene(&mut self, tick: u64) -> Result<(), LogError> {
        self.rec.write_scene(tick, &mut self.sink)
    }

    /// Closes the current chunk and flushes it to the OS now.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.sink.flush()
    }

    /// Writes the summary section and the footer, and syncs the file.
    pub fn finish(self) -> Result<(), LogError> {
        self.sink.finish()
    }
}
