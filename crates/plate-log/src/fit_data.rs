//! A log as the data of a friction fit (`plate_core::fit`): the plate
//! motion of every tick and the vision frames the controller received.

use plate_core::PlateState;
use plate_core::fit::{FitData, Frame};

use crate::channels::PLATE_FIELDS;
use crate::error::LogError;
use crate::reader::{ChannelData, LogData};
use crate::writer::NS_PER_TICK;

fn channel<'a>(log: &'a LogData, topic: &str) -> Result<&'a ChannelData, LogError> {
    match log.channel(topic) {
        Some(c) if !c.is_empty() => Ok(c),
        _ => Err(LogError::NotFittable(format!(
            "it has no messages on {topic} (a log written by `plate-ctl run` has them)"
        ))),
    }
}

fn f64s<'a>(c: &'a ChannelData, field: &str) -> Result<&'a [f64], LogError> {
    c.f64(field)
        .ok_or_else(|| LogError::NotFittable(format!("{} has no float field {field}", c.topic)))
}

fn u64s<'a>(c: &'a ChannelData, field: &str) -> Result<&'a [u64], LogError> {
    c.u64(field)
        .ok_or_else(|| LogError::NotFittable(format!("{} has no integer field {field}", c.topic)))
}

fn plate_states(c: &ChannelData) -> Result<Vec<PlateState>, LogError> {
    let [x, xd, xdd, t, td, tdd] = PLATE_FIELDS.map(|f| f64s(c, f));
    let (x, xd, xdd, t, td, tdd) = (x?, xd?, xdd?, t?, td?, tdd?);
    Ok((0..c.len())
        .map(|i| PlateState {
            x: x[i],
            x_dot: xd[i],
            x_ddot: xdd[i],
            theta: t[i],
            theta_dot: td[i],
            theta_ddot: tdd[i],
        })
        .collect())
}

/// The fit data of a `plate-ctl` log. The plate's state at the end of tick
/// k is the measurement of tick k + 1 (the encoders), or the set-point of
/// tick k where that measurement is stale or missing (the last tick); the
/// frames are the fresh vision samples (`valid`) at their capture ticks.
/// Refuses a log whose ticks are not consecutive (records dropped by a
/// full queue leave gaps the replay cannot cross).
pub fn fit_data(log: &LogData) -> Result<FitData, LogError> {
    let sp = channel(log, "/plate/setpoint")?;
    let meas = channel(log, "/plate/measured")?;
    let obs = channel(log, "/object/observation")?;
    for c in [sp, meas] {
        let ticks = u64s(c, "tick")?;
        if let Some(i) = ticks.iter().enumerate().position(|(i, &t)| t != i as u64) {
            return Err(LogError::NotFittable(format!(
                "{} is not one record per tick from tick 0: record {i} is tick {} (records were dropped; rerun with --fast, which never drops)",
                c.topic, ticks[i]
            )));
        }
    }
    let setpoint = plate_states(sp)?;
    let measured = plate_states(meas)?;
    let stale = u64s(meas, "stale")?;
    let plate = (0..setpoint.len())
        .map(|k| match measured.get(k + 1) {
            Some(m) if stale[k + 1] == 0 => *m,
            _ => setpoint[k],
        })
        .collect();
    let (valid, capture) = (u64s(obs, "valid")?, u64s(obs, "capture_tick")?);
    let (x, y, theta) = (
        f64s(obs, "x_m")?,
        f64s(obs, "y_m")?,
        f64s(obs, "theta_rad")?,
    );
    let frames = (0..obs.len())
        .filter(|&i| valid[i] == 1)
        .map(|i| Frame {
            tick: capture[i],
            x: x[i],
            y: y[i],
            theta: theta[i],
        })
        .collect();
    Ok(FitData {
        dt: NS_PER_TICK as f64 * 1e-9,
        plate,
        frames,
    })
}
