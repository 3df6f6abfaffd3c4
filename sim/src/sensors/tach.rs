//! Rotor tachometer: a pulse counter. N pulses per revolution are counted over
//! each sample window T (the time since the previous sample); the speed is
//! |count| * 2 pi / (N * T), quantised to 2 pi / (N * T). The rotor angle is
//! integrated (trapezoid) from the true speed at every call; the pulse wheel's
//! phase is drawn once from the sensor's stream. Valid only once deployed, and
//! only after a first full window.

use super::params::TachParams;
use super::random::{NoiseStream, StreamId};
use super::sampling::{SampleClock, seconds_between};
use super::truth::Truth;
use std::f64::consts::TAU;

/// Rotor tachometer.
#[derive(Clone, Debug)]
pub struct RotorTachometer {
    present: bool,
    pulses_per_rev: Option<u32>,
    clock: SampleClock,
    angle_rev: f64,
    last: Option<(u64, f64)>,
    window_start: Option<(u64, i64)>,
    held: Option<f64>,
}

impl RotorTachometer {
    /// A tachometer with `params` at `rate_hz` (resolved, Hz), seeded by `seed`.
    pub fn new(params: &TachParams, rate_hz: f64, seed: u64) -> Self {
        let mut stream = NoiseStream::new(seed, StreamId::Tach);
        Self {
            present: params.present,
            pulses_per_rev: params.pulses_per_rev,
            clock: SampleClock::from_rate_hz(rate_hz),
            angle_rev: stream.uniform01(),
            last: None,
            window_start: None,
            held: None,
        }
    }

    /// Speed quantum of a window of `window_s`, rad/s (`None`: no counting).
    pub fn quantum_radps(&self, window_s: f64) -> Option<f64> {
        self.pulses_per_rev.map(|n| TAU / (f64::from(n) * window_s))
    }

    /// The newest speed sample at sim time `t_ns`, rad/s (`None`: absent,
    /// stowed, no full window yet, or a non-finite truth).
    pub fn update(&mut self, t_ns: u64, truth: &Truth) -> Option<f64> {
        if !self.present {
            return None;
        }
        let speed_radps = truth.rotor_speed_radps;
        if !speed_radps.is_finite() {
            self.last = None;
            self.window_start = None;
            self.held = None;
            return None;
        }
        self.advance_angle(t_ns, speed_radps);
        if self.clock.is_due(t_ns) {
            let sample = match self.pulses_per_rev {
                Some(n) => self.count_window(t_ns, n),
                None => Some(speed_radps.abs()),
            };
            self.held = sample.filter(|_| truth.deployed);
        }
        self.held
    }

    fn advance_angle(&mut self, t_ns: u64, speed_radps: f64) {
        if let Some((t0_ns, speed0_radps)) = self.last {
            let dt_s = seconds_between(t0_ns, t_ns);
            self.angle_rev += 0.5 * (speed0_radps + speed_radps) * dt_s / TAU;
        }
        self.last = Some((t_ns, speed_radps));
    }

    /// Pulses since the window start turned into a speed; starts the next window.
    fn count_window(&mut self, t_ns: u64, pulses_per_rev: u32) -> Option<f64> {
        let n = f64::from(pulses_per_rev);
        let count = (self.angle_rev * n).floor() as i64;
        let previous = self.window_start.replace((t_ns, count));
        let (t0_ns, count0) = previous?;
        let window_s = seconds_between(t0_ns, t_ns);
        (window_s > 0.0).then(|| (count - count0).unsigned_abs() as f64 * TAU / (n * window_s))
    }
}
