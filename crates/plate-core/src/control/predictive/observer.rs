//! The pose estimate between and during segments: the controller's own model
//! stepped with the commanded plate motion, pulled towards each camera
//! frame by a fixed gain. Frames arrive late (latency); each is compared
//! with the estimate at its capture tick, kept in a short history.

use crate::control::Observation;
use crate::control::SetPoint;
use crate::control::util::wrap_angle;
use crate::{Model, ObjectState};

/// Ticks of history (the longest latency the observer can use).
pub(crate) const HISTORY: usize = 128;

#[derive(Debug, Clone)]
pub(crate) struct Observer {
    pub model: Model,
    pub state: ObjectState,
    history: [[f64; 3]; HISTORY],
    /// Oldest tick whose history entry is valid.
    valid_from: u64,
    pub initialised: bool,
    gain_position: f64,
    gain_angle: f64,
}

impl Observer {
    pub fn new(model: Model, gain_position: f64, gain_angle: f64) -> Observer {
        Observer {
            model,
            state: ObjectState::default(),
            history: [[0.0; 3]; HISTORY],
            valid_from: 0,
            initialised: false,
            gain_position,
            gain_angle,
        }
    }

    /// Starts from a pose at rest (e.g. an averaged set of frames).
    pub fn reset_to(&mut self, pose: [f64; 3], tick: u64) {
        self.state = ObjectState::at_rest(pose[0], pose[1], pose[2]);
        self.model.reset();
        self.valid_from = tick;
        self.initialised = true;
    }

    /// Records the estimate for the start of `tick`.
    pub fn record(&mut self, tick: u64) {
        let s = &self.state;
        self.history[(tick % HISTORY as u64) as usize] = [s.x, s.y, s.theta];
    }

    /// The estimate at the start of `tick`, if still in the history.
    pub fn at(&self, tick: u64, now: u64) -> Option<[f64; 3]> {
        if tick < self.valid_from || tick > now || now - tick >= HISTORY as u64 {
            return None;
        }
        Some(self.history[(tick % HISTORY as u64) as usize])
    }

    /// Pulls the estimate towards a frame captured at `obs.capture_tick`;
    /// the same shift moves the history, so a later frame is not counted twice.
    pub fn correct(&mut self, obs: &Observation, now: u64) {
        let Some(p) = self.at(obs.capture_tick, now) else {
            return;
        };
        let d = [
            self.gain_position * (obs.x - p[0]),
            self.gain_position * (obs.y - p[1]),
            self.gain_angle * wrap_angle(obs.theta - p[2]),
        ];
        self.state.x += d[0];
        self.state.y += d[1];
        self.state.theta += d[2];
        for h in self.history.iter_mut() {
            h[0] += d[0];
            h[1] += d[1];
            h[2] += d[2];
        }
    }

    /// Steps the estimate over one tick with the plate at `sp` at its end.
    pub fn predict(&mut self, sp: &SetPoint, dt: f64) {
        let before = self.state;
        match self.model.step(&mut self.state, sp, dt) {
            Ok(_) if !self.model.has_fallen() => {}
            _ => {
                // the estimate left the plate or the model refused: keep the
                // pose, drop the velocity; frames pull it back
                self.state = ObjectState::at_rest(before.x, before.y, before.theta);
                self.model.reset();
            }
        }
    }
}
