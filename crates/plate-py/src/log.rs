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
fn log_error(py: Python<'_>, e: &LogError) -> PyErr {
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
