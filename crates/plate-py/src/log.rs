//! `read_log`: plate-log's MCAP reader, its columns handed to numpy.

use std::path::PathBuf;

use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use plate_log::{Column, LogError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{guarded_log, raise};

/// The Python exception for a plate-log error: `LogNotFoundError` for a
/// missing file, `LogError` otherwise, with plate-log's message.
pub(crate) fn log_error(py: Python<'_>, e: &LogError) -> PyErr {
    let class = match e {
        LogError::Open { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            "LogNotFoundError"
        }
        _ => "LogError",
    };
    raise(py, class, e.to_string(), &[])
}

/// Reads a log into `{"channels": {topic: {...}}, "metadata": {...},
/// "complete": bool, "stopped_early": str | None, "messages": int}`; each
/// channel has `schema_name`, `message_encoding`, `time_s (n,) float64`,
/// `log_time_ns (n,) uint64` and `columns {field: array or list of str}`.
#[pyfunction]
pub fn read_log<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let data = py
        .detach(|| guarded_log(|| plate_log::read_log(&path)))
        .map_err(|e| match e {
            Ok(le) => log_error(py, &le),
            Err(p) => p.to_py(py),
        })?;
    let channels = PyDict::new(py);
    for (topic, ch) in data.channels {
        let c = PyDict::new(py);
        c.set_item("schema_name", ch.schema_name)?;
        c.set_item("message_encoding", ch.message_encoding)?;
        c.set_item("time_s", Array1::from(ch.time_s).into_pyarray(py))?;
        c.set_item("log_time_ns", Array1::from(ch.log_time_ns).into_pyarray(py))?;
        let cols = PyDict::new(py);
        for (name, col) in ch.columns {
            match col {
                Column::F64(v) => cols.set_item(name, Array1::from(v).into_pyarray(py))?,
                Column::U64(v) => cols.set_item(name, Array1::from(v).into_pyarray(py))?,
                Column::Text(v) => cols.set_item(name, PyList::new(py, v)?)?,
            }
        }
        c.set_item("columns", cols)?;
        channels.set_item(topic, c)?;
    }
    let meta = PyDict::new(py);
    for (name, map) in data.metadata {
        let m = PyDict::new(py);
        for (k, v) in map {
            m.set_item(k, v)?;
        }
        meta.set_item(name, m)?;
    }
    let d = PyDict::new(py);
    d.set_item("channels", channels)?;
    d.set_item("metadata", meta)?;
    d.set_item("complete", data.complete)?;
    d.set_item("stopped_early", data.stopped_early)?;
    d.set_item("messages", data.messages)?;
    Ok(d)
}

/// Decodes the `foxglove.FrameTransforms` messages of a topic (plate-log's
/// raw payloads, the `foxglove` crate's prost decoder) into one row per
/// transform: `message` (index of the message), `log_time_ns`, `stamp_ns`
/// (the transform's own timestamp), `parent`, `child` (lists of str),
/// `translation (m, 3)` \[m\] and `rotation (m, 4)` (x, y, z, w).
#[pyfunction]
pub fn read_transforms<'py>(
    py: Python<'py>,
    path: PathBuf,
    topic: &str,
) -> PyResult<Bound<'py, PyDict>> {
    use foxglove::Decode;
    use foxglove::messages::FrameTransforms;
    let raw = py
        .detach(|| guarded_log(|| plate_log::read_raw(&path, topic)))
        .map_err(|e| match e {
            Ok(le) => log_error(py, &le),
            Err(p) => p.to_py(py),
        })?;
    let mut message = Vec::new();
    let mut log_time = Vec::new();
    let mut stamp = Vec::new();
    let mut parent = Vec::new();
    let mut child = Vec::new();
    let mut tr: Vec<[f64; 3]> = Vec::new();
    let mut rot: Vec<[f64; 4]> = Vec::new();
    for (i, (t, bytes)) in raw.iter().enumerate() {
        let msg = FrameTransforms::decode(&bytes[..]).map_err(|e| {
            raise(
                py,
                "LogError",
                format!("message {i} on {topic} is not a foxglove.FrameTransforms: {e}"),
                &[],
            )
        })?;
        for f in msg.transforms {
            message.push(i as u64);
            log_time.push(*t);
            stamp.push(f.timestamp.map_or(0, |s| s.total_nanos()));
            parent.push(f.parent_frame_id);
            child.push(f.child_frame_id);
            let v = f.translation.unwrap_or_default();
            tr.push([v.x, v.y, v.z]);
            let q = f.rotation.unwrap_or_default();
            rot.push([q.x, q.y, q.z, q.w]);
        }
    }
    let to2 = |rows: &[[f64; 3]]| {
        let mut a = numpy::ndarray::Array2::<f64>::zeros((rows.len(), 3));
        for (mut r, v) in a.rows_mut().into_iter().zip(rows) {
            r[0] = v[0];
            r[1] = v[1];
            r[2] = v[2];
        }
        a
    };
    let mut q = numpy::ndarray::Array2::<f64>::zeros((rot.len(), 4));
    for (mut r, v) in q.rows_mut().into_iter().zip(&rot) {
        for (d, x) in r.iter_mut().zip(v) {
            *d = *x;
        }
    }
    let d = PyDict::new(py);
    d.set_item("message", Array1::from(message).into_pyarray(py))?;
    d.set_item("log_time_ns", Array1::from(log_time).into_pyarray(py))?;
    d.set_item("stamp_ns", Array1::from(stamp).into_pyarray(py))?;
    d.set_item("parent", PyList::new(py, parent)?)?;
    d.set_item("child", PyList::new(py, child)?)?;
    d.set_item("translation", to2(&tr).into_pyarray(py))?;
    d.set_item("rotation", q.into_pyarray(py))?;
    Ok(d)
}
