//! The vision sensor model: the object's pose (x, y, θ) observed at a rate,
//! with latency, Gaussian noise and dropouts, from an explicit seed.
//!
//! Randomness is a xoshiro256++ generator seeded through SplitMix64 (both
//! public-domain algorithms by Blackman and Vigna, written here from their
//! definitions) and Box-Muller via `libm`, so runs are bit-identical on every
//! platform and in `no_std` builds.

use super::error::{ControlError, check_range};
use super::util::{cos, sqrt, wrap_angle};
use crate::ObjectState;
use core::f64::consts::PI;

/// One vision frame: the object's pose as seen, and when it was captured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// x of the centre of mass in Σm \[m\].
    pub x: f64,
    /// y of the centre of mass in Σm \[m\].
    pub y: f64,
    /// Heading in (−π, π] \[rad\], counter-clockwise positive.
    pub theta: f64,
    /// The tick at whose start (time `capture_tick · dt`) the frame was
    /// captured; it is delivered the latency later.
    pub capture_tick: u64,
}

/// Parameters of the vision model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorParams {
    /// Frame rate \[Hz\] (default 1000; range (0, 1/dt]). Frames are captured
    /// every round(1 / (rate · dt)) ticks.
    pub rate_hz: f64,
    /// Latency from capture to delivery \[s\] (default 0.001; range
    /// [0, 0.1], rounded to whole ticks).
    pub latency: f64,
    /// Standard deviation of the position noise \[m\] (default 0.2 mm; range [0, 0.01]).
    pub sigma_position: f64,
    /// Standard deviation of the heading noise \[rad\] (default 0.3°; range [0, 0.5]).
    pub sigma_angle: f64,
    /// Probability that a frame is lost (default 0; range [0, 1)).
    pub dropout_probability: f64,
    /// Seed of the noise and dropout generator.
    pub seed: u64,
    /// Tick length \[s\] (default 0.001; range (0, 0.01]).
    pub dt: f64,
}

impl Default for SensorParams {
    fn default() -> Self {
        SensorParams {
            rate_hz: 1000.0,
            latency: 0.001,
            sigma_position: 0.2e-3,
            sigma_angle: 0.3_f64.to_radians(),
            dropout_probability: 0.0,
            seed: 0x5eed_0f91_a7e0,
            dt: 1e-3,
        }
    }
}

impl SensorParams {
    /// A perfect sensor: every tick, no latency, no noise, no dropouts.
    pub fn ideal() -> Self {
        SensorParams {
            latency: 0.0,
            sigma_position: 0.0,
            sigma_angle: 0.0,
            ..SensorParams::default()
        }
    }

    /// Checks every parameter's range (see the field docs).
    pub fn validate(&self) -> Result<(), ControlError> {
        check_range("sensor.dt [s]", self.dt, 1e-6, 0.01)?;
        check_range(
            "sensor.rate_hz [Hz]",
            self.rate_hz,
            1e-3,
            1.0 / self.dt + 1e-9,
        )?;
        check_range("sensor.latency [s]", self.latency, 0.0, 0.1)?;
        check_range("sensor.sigma_position [m]", self.sigma_position, 0.0, 0.01)?;
        check_range("sensor.sigma_angle [rad]", self.sigma_angle, 0.0, 0.5)?;
        check_range(
            "sensor.dropout_probability [-]",
            self.dropout_probability,
            0.0,
            0.999_999,
        )?;
        Ok(())
    }
}

/// xoshiro256++ seeded by SplitMix64: small, fast, deterministic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    /// A generator from a seed (any value, 0 included).
    pub fn new(seed: u64) -> Rng {
        let mut z = seed;
        let mut next = || {
            z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            x ^ (x >> 31)
        };
        Rng {
            s: [next(), next(), next(), next()],
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller, one value per call).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        sqrt(-2.0 * libm::log(u1)) * cos(2.0 * PI * u2)
    }
}

const QUEUE: usize = 128;

/// The vision sensor. Call [`Sensor::sample`] once per tick with the true
/// object state at the end of that tick; it returns the frame delivered at
/// that tick, if any. Allocation-free (a fixed ring of in-flight frames).
#[derive(Debug, Clone)]
pub struct Sensor {
    params: SensorParams,
    interval: u64,
    latency_ticks: u64,
    rng: Rng,
    queue: [(u64, Observation); QUEUE],
    head: usize,
    len: usize,
}

impl Sensor {
    /// A sensor from validated parameters.
    pub fn new(params: SensorParams) -> Result<Sensor, ControlError> {
        params.validate()?;
        let interval = libm::round(1.0 / (params.rate_hz * params.dt));
        let interval = if interval < 1.0 { 1 } else { interval as u64 };
        let latency_ticks = libm::round(params.latency / params.dt) as u64;
        // frames in flight: latency / interval + 1 must fit the ring
        if latency_ticks / interval + 2 > QUEUE as u64 {
            return Err(ControlError::ParamOutOfRange {
                name: "sensor.latency / frame interval [-]",
                value: (latency_ticks / interval) as f64,
                min: 0.0,
                max: (QUEUE - 2) as f64,
            });
        }
        Ok(Sensor {
            params,
            interval,
            latency_ticks,
            rng: Rng::new(params.seed),
            queue: [(
                0,
                Observation {
                    x: 0.0,
                    y: 0.0,
                    theta: 0.0,
                    capture_tick: 0,
                },
            ); QUEUE],
            head: 0,
            len: 0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SensorParams {
        &self.params
    }

    /// Latency in whole ticks.
    pub fn latency_ticks(&self) -> u64 {
        self.latency_ticks
    }

    /// Captures a frame of `truth` (the true state at the start of `tick`) if
    /// one is due and not dropped, and returns the newest frame whose
    /// delivery tick has come (older undelivered ones are superseded).
    pub fn sample(&mut self, tick: u64, truth: &ObjectState) -> Option<Observation> {
        if tick.is_multiple_of(self.interval) {
            // draw the noise and the dropout in a fixed order so the stream
            // does not depend on which frames are kept
            let nx = self.rng.normal();
            let ny = self.rng.normal();
            let nt = self.rng.normal();
            let drop = self.rng.uniform() < self.params.dropout_probability;
            if !drop && self.len < QUEUE {
                let obs = Observation {
                    x: truth.x + self.params.sigma_position * nx,
                    y: truth.y + self.params.sigma_position * ny,
                    theta: wrap_angle(truth.theta + self.params.sigma_angle * nt),
                    capture_tick: tick,
                };
                let idx = (self.head + self.len) % QUEUE;
                self.queue[idx] = (tick + self.latency_ticks, obs);
                self.len += 1;
            }
        }
        let mut out = None;
        while self.len > 0 && self.queue[self.head].0 <= tick {
            out = Some(self.queue[self.head].1);
            self.head = (self.head + 1) % QUEUE;
            self.len -= 1;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(x: f64) -> ObjectState {
        ObjectState {
            x,
            y: -0.01,
            theta: 4.0,
            ..ObjectState::default()
        }
    }

    #[test]
    fn rng_is_deterministic_and_roughly_normal() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let n = 20_000;
        let (mut m, mut m2) = (0.0, 0.0);
        for _ in 0..n {
            let z = a.normal();
            m += z;
            m2 += z * z;
        }
        m /= n as f64;
        let var = m2 / n as f64 - m * m;
        // 5 standard errors: mean ±0.035, variance ±0.05
        assert!(m.abs() < 0.035, "mean {m}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
    }

    #[test]
    fn latency_rate_and_wrapping() {
        let p = SensorParams {
            rate_hz: 250.0,
            latency: 0.003,
            ..SensorParams::ideal()
        };
        let mut s = Sensor::new(p).unwrap();
        let mut got = [None; 20];
        for (k, g) in got.iter_mut().enumerate() {
            *g = s.sample(k as u64, &truth(k as f64 * 1e-3));
        }
        // frames every 4 ticks, delivered 3 ticks later, showing the capture-time state
        for (k, g) in got.iter().enumerate() {
            if k >= 3 && (k - 3) % 4 == 0 {
                let o = g.unwrap();
                assert_eq!(o.capture_tick, (k - 3) as u64);
                assert_eq!(o.x, (k - 3) as f64 * 1e-3);
                assert!(o.theta > -PI && o.theta <= PI);
            } else {
                assert!(g.is_none(), "tick {k}");
            }
        }
    }

    #[test]
    fn dropouts_and_noise_follow_the_seed() {
        let p = SensorParams {
            dropout_probability: 0.3,
            seed: 42,
            ..SensorParams::default()
        };
        let run = || {
            let mut s = Sensor::new(p).unwrap();
            let mut v = [None; 2000];
            for (k, o) in v.iter_mut().enumerate() {
                *o = s.sample(k as u64, &truth(0.05));
            }
            v
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        let delivered = a.iter().filter(|o| o.is_some()).count();
        // 2000 frames at 30 % loss: 1400 ± 4.5 σ (σ ≈ 20)
        assert!((1310..=1490).contains(&delivered), "{delivered}");
        let sd = {
            let xs = a.iter().flatten().map(|o| o.x - 0.05);
            let n = delivered as f64;
            sqrt(xs.map(|d| d * d).sum::<f64>() / n)
        };
        // σ estimate from 1400 samples: ±10 %
        assert!((sd - 0.2e-3).abs() < 0.2e-4, "{sd}");
    }

    #[test]
    fn invalid_parameters_are_refused() {
        let p = SensorParams {
            rate_hz: 5000.0,
            ..SensorParams::default()
        };
        assert!(Sensor::new(p).is_err());
        let p = SensorParams {
            sigma_position: f64::NAN,
            ..SensorParams::default()
        };
        assert!(Sensor::new(p).is_err());
    }
}
