//! Channel names, schemas and the per-tick message types.
//!
//! Every numeric channel is a flat JSON object (MCAP message encoding `json`,
//! schema encoding `jsonschema`) whose keys carry their unit (`x_m`,
//! `theta_rad`, `compute_ns`). The tables [`CHANNELS`] and the message
//! structs below are the single source of truth: the JSON Schema written
//! into the log, the reader's columns and the `CHANNELS.md` table in the
//! crate docs are all generated from them (a test keeps them in sync).

use serde::{Deserialize, Serialize};

/// The value type of one field of a numeric channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldType {
    /// An IEEE-754 double (JSON number; written with the shortest
    /// representation that round-trips exactly).
    F64,
    /// An unsigned 64-bit integer (tick counts, nanoseconds, codes, 0/1 flags).
    U64,
    /// A UTF-8 string (mode and fault names, event text).
    Text,
}

impl FieldType {
    /// The JSON Schema `type` of this field.
    pub fn json_type(self) -> &'static str {
        match self {
            FieldType::F64 => "number",
            FieldType::U64 => "integer",
            FieldType::Text => "string",
        }
    }
}

/// One field of a numeric channel: its JSON key, type, unit and meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldSpec {
    /// The JSON key (also the reader's column name).
    pub name: &'static str,
    /// Its value type.
    pub ty: FieldType,
    /// Its unit (SI, or `-` for counts, codes and flags).
    pub unit: &'static str,
    /// What it means.
    pub doc: &'static str,
}

/// How a channel's messages are encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// A flat JSON object described by [`ChannelSpec::fields`].
    Json,
    /// A Foxglove well-known protobuf message (schema from the `foxglove` crate).
    FoxgloveProtobuf,
}

/// One channel of the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelSpec {
    /// The MCAP topic.
    pub topic: &'static str,
    /// The MCAP schema name.
    pub schema_name: &'static str,
    /// How messages are encoded.
    pub encoding: Encoding,
    /// When messages are written.
    pub rate: &'static str,
    /// What the channel holds.
    pub doc: &'static str,
    /// The fields (empty for the Foxglove protobuf channels).
    pub fields: &'static [FieldSpec],
    /// Written on a fixed tick grid (every tick, or `/tf`'s grid) rather
    /// than when something happens: the live stream may thin these out
    /// ([`ChannelSpec::periodic`] channels only), the log never does.
    pub periodic: bool,
}

/// A channel's schema as both sinks register it: name, schema encoding
/// (`jsonschema` or `protobuf`) and the schema document (a JSON Schema, or a
/// serialised protobuf `FileDescriptorSet`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelSchema {
    /// The schema name (e.g. `hyperplate.PlateSetpoint`, `foxglove.FrameTransforms`).
    pub name: String,
    /// The schema encoding: `jsonschema` or `protobuf`.
    pub encoding: String,
    /// The schema document.
    pub data: Vec<u8>,
}

impl ChannelSpec {
    /// The message encoding of the channel: `json` or `protobuf`.
    pub fn message_encoding(&self) -> &'static str {
        match self.encoding {
            Encoding::Json => "json",
            Encoding::FoxgloveProtobuf => "protobuf",
        }
    }

    /// The schema both the MCAP log and the live stream register for this
    /// channel: the generated JSON Schema of a JSON channel, or the
    /// `foxglove` crate's descriptor of a well-known protobuf message.
    pub fn schema(&self) -> Result<ChannelSchema, crate::LogError> {
        use foxglove::Encode;
        use foxglove::messages::{FrameTransforms, Log, SceneUpdate};
        match self.encoding {
            Encoding::Json => Ok(ChannelSchema {
                name: self.schema_name.into(),
                encoding: "jsonschema".into(),
                data: self.json_schema().into_bytes(),
            }),
            Encoding::FoxgloveProtobuf => {
                let s = match self.schema_name {
                    "foxglove.FrameTransforms" => FrameTransforms::get_schema(),
                    "foxglove.SceneUpdate" => SceneUpdate::get_schema(),
                    "foxglove.Log" => Log::get_schema(),
                    _ => None,
                }
                .ok_or(crate::LogError::MissingSchema(self.schema_name))?;
                Ok(ChannelSchema {
                    name: s.name,
                    encoding: s.encoding,
                    data: s.data.into_owned(),
                })
            }
        }
    }

    /// The JSON Schema document (draft 2020-12) of a JSON channel.
    pub fn json_schema(&self) -> String {
        let mut props = serde_json::Map::new();
        for f in self.fields {
            let mut p = serde_json::Map::new();
            p.insert("type".into(), f.ty.json_type().into());
            if f.ty == FieldType::U64 {
                p.insert("minimum".into(), 0.into());
            }
            p.insert(
                "description".into(),
                format!("{} [{}]", f.doc, f.unit).into(),
            );
            props.insert(f.name.into(), p.into());
        }
        let required: Vec<serde_json::Value> = self.fields.iter().map(|f| f.name.into()).collect();
        let schema = serde_json::json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": self.schema_name,
            "description": self.doc,
            "type": "object",
            "properties": props,
            "required": required,
            "additionalProperties": false,
        });
        schema.to_string()
    }
}

macro_rules! field {
    ($name:literal, $ty:ident, $unit:literal, $doc:literal) => {
        FieldSpec {
            name: $name,
            ty: FieldType::$ty,
            unit: $unit,
            doc: $doc,
        }
    };
}

/// The Rust type of a field of [`FieldType`] `$ty`.
macro_rules! field_type {
    (F64) => {
        f64
    };
    (U64) => {
        u64
    };
    (Text) => {
        String
    };
}

/// One declaration of a flat JSON channel message: the serde struct (its
/// fields in the listed order, each documented by its meaning and unit) and
/// its `[FieldSpec]` table `$fields` (the same names, types, units and
/// meanings, in the same order), so the two cannot drift apart.
macro_rules! json_message {
    (
        $(#[$meta:meta])*
        pub struct $name:ident => $fields:ident {
            $($field:ident : $ty:ident, $unit:literal, $doc:literal;)*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $(
                #[doc = concat!($doc, " \\[", $unit, "\\]")]
                pub $field: field_type!($ty),
            )*
        }

        const $fields: [FieldSpec; [$(stringify!($field)),*].len()] = [
            $(FieldSpec {
                name: stringify!($field),
                ty: FieldType::$ty,
                unit: $unit,
                doc: $doc,
            }),*
        ];
    };
}

const PLATE_STATE_FIELDS: [FieldSpec; 7] = [
    field!(
        "tick",
        U64,
        "-",
        "controller tick index (simulated time = tick × 1 ms)"
    ),
    field!("x_m", F64, "m", "plate translation X along the bar"),
    field!("x_dot_m_s", F64, "m/s", "Ẋ"),
    field!("x_ddot_m_s2", F64, "m/s²", "Ẍ"),
    field!(
        "theta_rad",
        F64,
        "rad",
        "plate roll Θ about x_m (0 = level)"
    ),
    field!("theta_dot_rad_s", F64, "rad/s", "Θ̇"),
    field!("theta_ddot_rad_s2", F64, "rad/s²", "Θ̈"),
];

/// The six plate-state fields of `/plate/setpoint` and `/plate/measured`
/// (X, Ẋ, Ẍ, Θ, Θ̇, Θ̈, named as in [`PlateSample`]), in that order: the
/// table's plate-state fields after `tick`.
pub const PLATE_FIELDS: [&str; 6] = {
    let mut names = [""; 6];
    let mut i = 0;
    while i < 6 {
        names[i] = PLATE_STATE_FIELDS[i + 1].name;
        i += 1;
    }
    names
};

const fn concat_fields<const A: usize, const B: usize, const N: usize>(
    a: [FieldSpec; A],
    b: [FieldSpec; B],
) -> [FieldSpec; N] {
    assert!(A + B == N);
    let mut out = [a[0]; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < B {
        out[A + j] = b[j];
        j += 1;
    }
    out
}

const SETPOINT_FIELDS: [FieldSpec; 8] = concat_fields(
    PLATE_STATE_FIELDS,
    [field!(
        "clamped",
        U64,
        "-",
        "how many of the six components the loop's limiter had to clamp to the actuator limits this tick (0 unless the controller misbehaves)"
    )],
);

const MEASURED_FIELDS: [FieldSpec; 8] = concat_fields(
    PLATE_STATE_FIELDS,
    [field!(
        "stale",
        U64,
        "-",
        "1 when the plant gave no fresh reply this tick and the previous measurement is held"
    )],
);

/// `/plate/setpoint`: the plate set-point sent to the plant each tick.
pub const SETPOINT: ChannelSpec = ChannelSpec {
    topic: "/plate/setpoint",
    schema_name: "hyperplate.PlateSetpoint",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz)",
    doc: "Plate set-point commanded this tick, after the loop's limiter; always within the actuator limits.",
    fields: &SETPOINT_FIELDS,
    periodic: true,
};

/// `/plate/measured`: the plate state reported by the plant.
pub const MEASURED: ChannelSpec = ChannelSpec {
    topic: "/plate/measured",
    schema_name: "hyperplate.PlateMeasured",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz)",
    doc: "Measured plate state (encoders) the controller used this tick.",
    fields: &MEASURED_FIELDS,
    periodic: true,
};

/// `/object/observation`: what vision reported.
pub const OBSERVATION: ChannelSpec = ChannelSpec {
    topic: "/object/observation",
    schema_name: "hyperplate.ObjectObservation",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz)",
    doc: "The object pose as the controller saw it (sensor model: rate, latency, noise, dropouts).",
    fields: &OBSERVATION_FIELDS,
    periodic: true,
};

/// `/object/true`: the true object state, when the plant knows it.
pub const TRUTH: ChannelSpec = ChannelSpec {
    topic: "/object/true",
    schema_name: "hyperplate.ObjectTruth",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz), only when the plant knows the true pose",
    doc: "True object state from the plant (simulation only; never seen by the controller).",
    fields: &TRUTH_FIELDS,
    periodic: true,
};

/// `/controller/status`: mode, fault and goal error.
pub const STATUS: ChannelSpec = ChannelSpec {
    topic: "/controller/status",
    schema_name: "hyperplate.ControllerStatus",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz)",
    doc: "Controller mode, fault state, goal, remaining goal error and μ estimate.",
    fields: &STATUS_FIELDS,
    periodic: true,
};

/// `/events`: discrete events (start, overrun, faults, end).
pub const EVENTS: ChannelSpec = ChannelSpec {
    topic: "/events",
    schema_name: "hyperplate.Event",
    encoding: Encoding::Json,
    rate: "when something happens",
    doc: "Run events: start, deadline overruns, plant timeouts, faults, SIGINT, goal reached, end.",
    fields: &EVENT_FIELDS,
    periodic: false,
};

/// `/timing`: real-time loop timing of each tick.
pub const TIMING: ChannelSpec = ChannelSpec {
    topic: "/timing",
    schema_name: "hyperplate.Timing",
    encoding: Encoding::Json,
    rate: "every tick (1 kHz)",
    doc: "Wake-up lateness, compute time, misses and skipped deadlines of each tick (wall clock; the only channel that differs between a real-time and a --fast run).",
    fields: &TIMING_FIELDS,
    periodic: true,
};

/// `/summary`: one message at the end of the run.
pub const SUMMARY: ChannelSpec = ChannelSpec {
    topic: "/summary",
    schema_name: "hyperplate.RunSummary",
    encoding: Encoding::Json,
    rate: "once, at the end of the run (absent in a killed run)",
    doc: "The run's outcome and loop statistics, as printed by `plate-ctl run`.",
    fields: &SUMMARY_FIELDS,
    periodic: false,
};

/// `/tf`: Foxglove frame transforms of the plate and the object.
pub const TF: ChannelSpec = ChannelSpec {
    topic: "/tf",
    schema_name: "foxglove.FrameTransforms",
    encoding: Encoding::FoxgloveProtobuf,
    rate: "every 10 ticks (100 Hz)",
    doc: "world → plate (translation X along x, rotation Θ about x), plate → object (true pose if known, else observed; translation (x, y, 0), rotation θ about z), plate → object_observed. Metres, unit quaternions.",
    fields: &[],
    periodic: true,
};

/// `/scene`: Foxglove scene with the plate and object shapes.
pub const SCENE: ChannelSpec = ChannelSpec {
    topic: "/scene",
    schema_name: "foxglove.SceneUpdate",
    encoding: Encoding::FoxgloveProtobuf,
    rate: "at the start, then every 1 s",
    doc: "Entities `plate` (a box in frame plate spanning the plate's x/y extent, 3 mm thick, top face at z = 0), `object` (outline and filled polygon in frame object; an object with its centre of mass h above the plate is drawn as a prism of height 2h, the uniform prism with that centre of mass: top face, side walls, outlines at both faces) and `goal` (outline at the goal pose in frame plate). Metres.",
    fields: &[],
    periodic: false,
};

/// `/log`: the events again, as Foxglove log lines.
pub const LOG: ChannelSpec = ChannelSpec {
    topic: "/log",
    schema_name: "foxglove.Log",
    encoding: Encoding::FoxgloveProtobuf,
    rate: "when something happens (with `/events`)",
    doc: "The `/events` messages as `foxglove.Log` (level INFO/WARNING/ERROR, name `plate-ctl`, message `kind: text`), for Foxglove's Log panel.",
    fields: &[],
    periodic: false,
};

/// Every channel, in the order they are registered in the log.
pub const CHANNELS: [&ChannelSpec; 11] = [
    &SETPOINT,
    &MEASURED,
    &OBSERVATION,
    &TRUTH,
    &STATUS,
    &EVENTS,
    &TIMING,
    &SUMMARY,
    &TF,
    &SCENE,
    &LOG,
];

/// Looks a channel up by topic.
pub fn channel(topic: &str) -> Option<&'static ChannelSpec> {
    CHANNELS.iter().copied().find(|c| c.topic == topic)
}

/// A message of one of the JSON channels.
pub trait LogMessage: Serialize {
    /// The channel it belongs to.
    const CHANNEL: &'static ChannelSpec;
    /// The tick it belongs to (sets its MCAP log time: tick × 1 ms).
    fn tick(&self) -> u64;
}

macro_rules! log_message {
    ($ty:ident, $spec:ident) => {
        impl LogMessage for $ty {
            const CHANNEL: &'static ChannelSpec = &$spec;
            fn tick(&self) -> u64 {
                self.tick
            }
        }
    };
}

/// A plate state sample as logged (shared by set-point and measurement):
/// the wire protocol's own sample type, serialised with its field names
/// (`x_m`, …, `theta_ddot_rad_s2`), so a logged and a sent plate state are
/// one type.
pub use plate_wire::PlateSample;

/// A `/plate/setpoint` message.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SetpointMsg {
    /// Tick index.
    pub tick: u64,
    /// The set-point.
    #[serde(flatten)]
    pub plate: PlateSample,
    /// Components clamped by the limiter this tick.
    pub clamped: u64,
}
log_message!(SetpointMsg, SETPOINT);

/// A `/plate/measured` message.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MeasuredMsg {
    /// Tick index.
    pub tick: u64,
    /// The measured plate state.
    #[serde(flatten)]
    pub plate: PlateSample,
    /// 1 when held from an earlier tick (no fresh plant reply).
    pub stale: u64,
}
log_message!(MeasuredMsg, MEASURED);

json_message! {
    /// An `/object/observation` message.
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct ObservationMsg => OBSERVATION_FIELDS {
        tick: U64, "-", "controller tick index";
        valid: U64, "-", "1 when a vision sample arrived this tick, 0 on a dropout or between frames (then x, y, θ repeat the last sample)";
        capture_tick: U64, "-", "tick at which the sample was taken (latency = tick − capture_tick)";
        x_m: F64, "m", "observed object x in Σm";
        y_m: F64, "m", "observed object y in Σm";
        theta_rad: F64, "rad", "observed object heading θ, counter-clockwise from x_m";
    }
}
log_message!(ObservationMsg, OBSERVATION);

json_message! {
    /// An `/object/true` message.
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct TruthMsg => TRUTH_FIELDS {
        tick: U64, "-", "controller tick index";
        x_m: F64, "m", "true object centre of mass x in Σm";
        y_m: F64, "m", "true object centre of mass y in Σm";
        theta_rad: F64, "rad", "true heading θ (CCW from x_m, unwrapped)";
        vx_m_s: F64, "m/s", "ẋ relative to the plate";
        vy_m_s: F64, "m/s", "ẏ relative to the plate";
        omega_rad_s: F64, "rad/s", "ω relative to the plate";
        contact: U64, "-", "contact status code: 0 stick, 1 slip, 2 lift-off, 3 fell, 4 unknown";
        normal_force_n: F64, "N", "total normal force of the patch";
    }
}
log_message!(TruthMsg, TRUTH);

json_message! {
    /// A `/controller/status` message.
    #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct StatusMsg => STATUS_FIELDS {
        tick: U64, "-", "controller tick index";
        mode: U64, "-", "controller mode code (see mode_name)";
        mode_name: Text, "-", "controller mode, e.g. rotate / translate_x / translate_y / hold / fault";
        fault: U64, "-", "0 = no fault, otherwise the fault code (see fault_name)";
        fault_name: Text, "-", "why the controller is in its fault state (empty when none)";
        goal_x_m: F64, "m", "goal x in Σm (the config's goal; plotted against the object's x)";
        goal_y_m: F64, "m", "goal y in Σm";
        goal_theta_rad: F64, "rad", "goal θ";
        err_x_m: F64, "m", "goal x − observed x";
        err_y_m: F64, "m", "goal y − observed y";
        err_theta_rad: F64, "rad", "goal θ − observed θ, wrapped to (−π, π]";
        reached: U64, "-", "1 once the goal is reached within tolerance";
        mu_estimate: F64, "-", "the controller's own estimate of the friction coefficient μ";
    }
}
log_message!(StatusMsg, STATUS);

json_message! {
    /// An `/events` message.
    #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct EventMsg => EVENT_FIELDS {
        tick: U64, "-", "tick at which the event happened";
        level: Text, "-", "info, warn or error";
        kind: Text, "-", "machine-readable kind, e.g. start, overrun, plant_timeout, fault, sigint, goal_reached, end";
        message: Text, "-", "human-readable text";
    }
}
log_message!(EventMsg, EVENTS);

json_message! {
    /// A `/timing` message.
    #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct TimingMsg => TIMING_FIELDS {
        tick: U64, "-", "controller tick index";
        slot: U64, "-", "index of the 1 ms deadline this tick ran in (slot − tick = deadlines skipped so far)";
        wake_late_ns: U64, "ns", "how late the tick started after its absolute deadline (0 in --fast)";
        compute_ns: U64, "ns", "time from the tick's clock sample to the set-point being handed to the plant (and the plant's reply)";
        plan_ns: U64, "ns", "time of the planning the controller left for after the set-point (same period, after compute_ns)";
        missed: U64, "-", "1 when the tick started more than 0.5 ms late";
        skipped_slots: U64, "-", "deadlines skipped just before this tick after an overrun (no catch-up burst)";
        dropped_total: U64, "-", "log records dropped so far because the log queue was full";
        plant_missed_total: U64, "-", "ticks so far without a fresh plant reply (lost, late or rejected; 0 for the built-in plant)";
        plant_rejected_total: U64, "-", "plant datagrams rejected so far: malformed, failed authentication, replayed, from an older command";
    }
}
log_message!(TimingMsg, TIMING);

json_message! {
    /// The `/summary` message.
    #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct SummaryMsg => SUMMARY_FIELDS {
        tick: U64, "-", "last executed tick";
        reached: U64, "-", "1 when the final pose (true if the plant knows it, else observed) is within the goal tolerance";
        end_reason: Text, "-", "goal_reached, duration, sigint, plant_timeout, fault or fell";
        sim_time_s: F64, "s", "simulated time run (ticks × 1 ms)";
        wall_time_s: F64, "s", "wall-clock time of the loop";
        reached_time_s: F64, "s", "simulated time at which the goal was first reached (−1 if never)";
        settled_time_s: F64, "s", "simulated time from which the pose stayed within the goal tolerance to the end of the run (−1 if it ended outside)";
        final_err_x_m: F64, "m", "final goal x − object x (true pose if known, else observed)";
        final_err_y_m: F64, "m", "final goal y − object y";
        final_err_theta_rad: F64, "rad", "final goal θ − object θ, wrapped";
        misses: U64, "-", "ticks that started more than 0.5 ms late";
        overruns: U64, "-", "ticks after which one or more deadlines had to be skipped";
        skipped_slots: U64, "-", "deadlines skipped in total";
        jitter_p50_ns: U64, "ns", "wake-up lateness, median";
        jitter_p99_ns: U64, "ns", "wake-up lateness, 99th percentile";
        jitter_p999_ns: U64, "ns", "wake-up lateness, 99.9th percentile";
        jitter_max_ns: U64, "ns", "wake-up lateness, maximum";
        compute_p50_ns: U64, "ns", "tick compute time, median";
        compute_p99_ns: U64, "ns", "tick compute time, 99th percentile";
        compute_p999_ns: U64, "ns", "tick compute time, 99.9th percentile";
        compute_max_ns: U64, "ns", "tick compute time, maximum";
        plan_p50_ns: U64, "ns", "planning time after the set-point, median";
        plan_p99_ns: U64, "ns", "planning time after the set-point, 99th percentile";
        plan_p999_ns: U64, "ns", "planning time after the set-point, 99.9th percentile";
        plan_max_ns: U64, "ns", "planning time after the set-point, maximum";
        dropped: U64, "-", "log records dropped (queue full), all kinds";
        plant_missed_replies: U64, "-", "ticks without a fresh plant reply";
        clamped_ticks: U64, "-", "ticks in which the limiter clamped the set-point";
        lift_off_ticks: U64, "-", "ticks in which the plant reported the object lifting off the plate (part of its contact lost)";
    }
}
log_message!(SummaryMsg, SUMMARY);

/// The markdown table of every channel and field (the content of `CHANNELS.md`).
pub fn channels_markdown() -> String {
    let mut s = String::new();
    s.push_str("| topic | schema | encoding | rate | content |\n|---|---|---|---|---|\n");
    for c in CHANNELS {
        let enc = match c.encoding {
            Encoding::Json => "json / jsonschema",
            Encoding::FoxgloveProtobuf => "protobuf (Foxglove well-known)",
        };
        s.push_str(&format!(
            "| `{}` | `{}` | {} | {} | {} |\n",
            c.topic, c.schema_name, enc, c.rate, c.doc
        ));
    }
    for c in CHANNELS.iter().filter(|c| c.encoding == Encoding::Json) {
        s.push_str(&format!(
            "\n### `{}` (`{}`)\n\n| field | type | unit | meaning |\n|---|---|---|---|\n",
            c.topic, c.schema_name
        ));
        for f in c.fields {
            let ty = match f.ty {
                FieldType::F64 => "f64",
                FieldType::U64 => "u64",
                FieldType::Text => "string",
            };
            s.push_str(&format!(
                "| `{}` | {} | {} | {} |\n",
                f.name, ty, f.unit, f.doc
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys<T: Serialize>(v: &T) -> Vec<String> {
        match serde_json::to_value(v).unwrap() {
            serde_json::Value::Object(m) => m.keys().cloned().collect(),
            _ => panic!("not an object"),
        }
    }

    fn spec_keys(c: &ChannelSpec) -> Vec<String> {
        let mut k: Vec<String> = c.fields.iter().map(|f| f.name.to_string()).collect();
        k.sort();
        k
    }

    fn sorted(mut v: Vec<String>) -> Vec<String> {
        v.sort();
        v
    }

    /// The structs and the spec tables must name exactly the same fields,
    /// or the reader would miss columns and the docs would lie.
    #[test]
    fn structs_match_specs() {
        assert_eq!(sorted(keys(&SetpointMsg::default())), spec_keys(&SETPOINT));
        assert_eq!(sorted(keys(&MeasuredMsg::default())), spec_keys(&MEASURED));
        assert_eq!(
            sorted(keys(&ObservationMsg::default())),
            spec_keys(&OBSERVATION)
        );
        assert_eq!(sorted(keys(&TruthMsg::default())), spec_keys(&TRUTH));
        assert_eq!(sorted(keys(&StatusMsg::default())), spec_keys(&STATUS));
        assert_eq!(sorted(keys(&EventMsg::default())), spec_keys(&EVENTS));
        assert_eq!(sorted(keys(&TimingMsg::default())), spec_keys(&TIMING));
        assert_eq!(sorted(keys(&SummaryMsg::default())), spec_keys(&SUMMARY));
    }

    /// The crate docs include `CHANNELS.md`; it must be what the tables say.
    /// Regenerate with `PLATE_LOG_BLESS=1 cargo test -p plate-log`.
    #[test]
    fn channels_md_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/CHANNELS.md");
        let want = format!(
            "{}{}",
            include_str!("../CHANNELS.head.md"),
            channels_markdown()
        );
        if std::env::var_os("PLATE_LOG_BLESS").is_some() {
            std::fs::write(path, &want).unwrap();
        }
        let have = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            have == want,
            "CHANNELS.md is out of date with the channel tables; rerun with PLATE_LOG_BLESS=1"
        );
    }

    #[test]
    fn schemas_are_valid_json() {
        for c in CHANNELS.iter().filter(|c| c.encoding == Encoding::Json) {
            let v: serde_json::Value = serde_json::from_str(&c.json_schema()).unwrap();
            assert_eq!(v["title"], c.schema_name);
            assert_eq!(v["properties"].as_object().unwrap().len(), c.fields.len());
        }
    }
}
