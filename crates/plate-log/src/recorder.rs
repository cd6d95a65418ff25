//! The encoder in front of the sinks: it turns the run's records into
//! channel messages (JSON, or Foxglove protobuf for `/tf`, `/scene`, `/log`),
//! decides when the transforms and the scene are due, and hands each
//! encoded message to a [`Sink`].

use foxglove::Encode;
use foxglove::messages::{Log, log};

use crate::channels::{self, LogMessage};
use crate::error::LogError;
use crate::scene::{self, ObjectPose, SceneSpec};
use crate::sink::Sink;
use crate::writer::{NS_PER_TICK, WriterOptions};

pub(crate) fn tick_ns(tick: u64) -> u64 {
    tick.saturating_mul(NS_PER_TICK)
}

/// Encodes a run's messages once for all sinks. Not real-time safe
/// (allocates): use it from a logging thread, never from the control tick.
#[derive(Debug)]
pub struct Recorder {
    opts: WriterOptions,
    scene: SceneSpec,
    last_scene_tick: Option<u64>,
    buf: Vec<u8>,
}

impl Recorder {
    /// A recorder drawing `scene`, with the transform and scene cadence of
    /// `opts` (checked here, as is the scene).
    pub fn new(opts: WriterOptions, scene: SceneSpec) -> Result<Self, LogError> {
        opts.validate()?;
        scene.validate()?;
        Ok(Self {
            opts,
            scene,
            last_scene_tick: None,
            buf: Vec::with_capacity(1024),
        })
    }

    /// The options.
    pub fn options(&self) -> &WriterOptions {
        &self.opts
    }

    /// Encodes one message of a JSON channel and hands it to `sink`.
    pub fn write<M: LogMessage>(&mut self, msg: &M, sink: &mut dyn Sink) -> Result<(), LogError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(LogError::Encode)?;
        sink.put(M::CHANNEL, msg.tick(), &self.buf)
    }

    fn protobuf(&mut self, msg: &impl Encode) -> Result<(), LogError> {
        self.buf.clear();
        msg.encode(&mut self.buf)
            .map_err(|e| LogError::Protobuf(e.to_string()))
    }

    /// An event to `/events` and, as a `foxglove.Log` line, to `/log`.
    /// `level` is `info`, `warn` or `error` (anything else logs as unknown).
    pub fn write_event(
        &mut self,
        ev: &crate::EventMsg,
        sink: &mut dyn Sink,
    ) -> Result<(), LogError> {
        self.write(ev, sink)?;
        let level = match ev.level.as_str() {
            "info" => log::Level::Info,
            "warn" => log::Level::Warning,
            "error" => log::Level::Error,
            _ => log::Level::Unknown,
        };
        let msg = Log {
            timestamp: Some(scene::stamp(tick_ns(ev.tick))),
            level: level as i32,
            message: format!("{}: {}", ev.kind, ev.message),
            name: "plate-ctl".into(),
            file: String::new(),
            line: 0,
        };
        self.protobuf(&msg)?;
        sink.put(&channels::LOG, ev.tick, &self.buf)
    }

    /// The transforms (`/tf`) if `tick` is on the transform grid, and the
    /// scene (`/scene`) at the first call and every `scene_every_ticks`.
    /// `plate` is (X \[m\], Θ \[rad\]); `object` the pose to draw the object at
    /// (true if known, else observed); `observed` the last vision sample.
    pub fn write_frame(
        &mut self,
        tick: u64,
        plate: (f64, f64),
        object: Option<ObjectPose>,
        observed: Option<ObjectPose>,
        sink: &mut dyn Sink,
    ) -> Result<(), LogError> {
        let scene_due = match self.last_scene_tick {
            None => true,
            Some(t) => tick >= t.saturating_add(self.opts.scene_every_ticks),
        };
        if scene_due {
            self.write_scene(tick, sink)?;
        }
        if tick.is_multiple_of(self.opts.tf_every_ticks) || scene_due {
            let msg = scene::transforms(tick_ns(tick), plate, object, observed);
            self.protobuf(&msg)?;
            sink.put(&channels::TF, tick, &self.buf)?;
        }
        Ok(())
    }

    /// The scene now.
    pub fn write_scene(&mut self, tick: u64, sink: &mut dyn Sink) -> Result<(), LogError> {
        let msg = scene::scene_update(tick_ns(tick), &self.scene);
        self.protobuf(&msg)?;
        self.last_scene_tick = Some(tick);
        sink.put(&channels::SCENE, tick, &self.buf)
    }
}
