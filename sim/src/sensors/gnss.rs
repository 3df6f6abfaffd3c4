//! GNSS receiver: NED position and velocity at a low rate, reporting the truth
//! of `latency_s` ago (linearly interpolated in a short history of the truth
//! at each call), with white noise and quantisation; no fix above the ceiling
//! altitude or the speed limit, nor before `latency_s` of history exists.

use super::params::GnssParams;
use super::random::{NoiseStream, StreamId};
use super::sampling::{NS_PER_S, SampleClock, quantize};
use super::truth::{Truth, finite3};
use std::collections::VecDeque;

/// One GNSS fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssFix {
    /// Position, local NED, m.
    pub position_ned_m: [f64; 3],
    /// Velocity, NED, m/s.
    pub velocity_ned_mps: [f64; 3],
}

/// One remembered truth: sim time, position, velocity.
#[derive(Clone, Copy, Debug)]
struct Past {
    t_ns: u64,
    fix: GnssFix,
}

/// GNSS receiver.
#[derive(Clone, Debug)]
pub struct Gnss {
    params: GnssParams,
    clock: SampleClock,
    stream: NoiseStream,
    latency_ns: u64,
    ground_altitude_m: f64,
    history: VecDeque<Past>,
    held: Option<GnssFix>,
}

impl Gnss {
    /// A receiver with `params` at `rate_hz` (resolved, Hz), seeded by `seed`;
    /// `ground_altitude_m` turns heights into the geometric altitude the
    /// ceiling applies to.
    pub fn new(params: &GnssParams, rate_hz: f64, seed: u64, ground_altitude_m: f64) -> Self {
        Self {
            params: *params,
            clock: SampleClock::from_rate_hz(rate_hz),
            stream: NoiseStream::new(seed, StreamId::Gnss),
            latency_ns: (params.latency_s * NS_PER_S).round() as u64,
            ground_altitude_m,
            history: VecDeque::new(),
            held: None,
        }
    }

    /// The newest fix at sim time `t_ns` (`None`: absent, no fix yet, or
    /// outside the envelope at the delayed time).
    pub fn update(&mut self, t_ns: u64, truth: &Truth) -> Option<GnssFix> {
        if !self.params.present {
            return None;
        }
        self.remember(t_ns, truth);
        if self.clock.is_due(t_ns) {
            let noise = self.draw_noise();
            self.held = t_ns
                .checked_sub(self.latency_ns)
                .and_then(|target_ns| self.truth_at(target_ns))
                .filter(|fix| self.in_envelope(fix))
                .map(|fix| self.measure(&fix, noise));
        }
        self.held
    }

    fn remember(&mut self, t_ns: u64, truth: &Truth) {
        let Some(fix) = finite3(truth.position_ned_m)
            .zip(finite3(truth.velocity_ned_mps))
            .map(|(p, v)| GnssFix {
                position_ned_m: p,
                velocity_ned_mps: v,
            })
        else {
            return;
        };
        self.history.push_back(Past { t_ns, fix });
        // Keep the newest entry at or before the oldest time still needed.
        let oldest_needed_ns = t_ns.saturating_sub(self.latency_ns);
        while self.history.len() > 1 && self.history[1].t_ns <= oldest_needed_ns {
            self.history.pop_front();
        }
    }

    /// The remembered truth at `target_ns`, interpolated linearly.
    fn truth_at(&self, target_ns: u64) -> Option<GnssFix> {
        let after = self.history.iter().position(|p| p.t_ns >= target_ns)?;
        let b = self.history[after];
        if b.t_ns == target_ns || after == 0 {
            return (b.t_ns == target_ns).then_some(b.fix);
        }
        let a = self.history[after - 1];
        let w = (target_ns - a.t_ns) as f64 / (b.t_ns - a.t_ns) as f64;
        let lerp = |x: [f64; 3], y: [f64; 3]| std::array::from_fn(|i| x[i] + w * (y[i] - x[i]));
        Some(GnssFix {
            position_ned_m: lerp(a.fix.position_ned_m, b.fix.position_ned_m),
            velocity_ned_mps: lerp(a.fix.velocity_ned_mps, b.fix.velocity_ned_mps),
        })
    }

    fn in_envelope(&self, fix: &GnssFix) -> bool {
        let altitude_m = self.ground_altitude_m - fix.position_ned_m[2];
        let v = fix.velocity_ned_mps;
        let speed_mps = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        altitude_m <= self.params.ceiling_altitude_m && speed_mps <= self.params.max_speed_mps
    }

    /// Position (n, e, d) then velocity noise, always drawn (stream alignment).
    fn draw_noise(&mut self) -> [f64; 6] {
        let (h, v) = (self.params.horizontal_sigma_m, self.params.vertical_sigma_m);
        let [n, e] = [self.stream.gaussian(h), self.stream.gaussian(h)];
        let d = self.stream.gaussian(v);
        let [vn, ve, vd] = self.stream.gaussian3(self.params.velocity_sigma_mps);
        [n, e, d, vn, ve, vd]
    }

    fn measure(&self, fix: &GnssFix, noise: [f64; 6]) -> GnssFix {
        let (qp, qv) = (
            self.params.position_resolution_m,
            self.params.velocity_resolution_mps,
        );
        GnssFix {
            position_ned_m: std::array::from_fn(|i| quantize(fix.position_ned_m[i] + noise[i], qp)),
            velocity_ned_mps: std::array::from_fn(|i| {
                quantize(fix.velocity_ned_mps[i] + noise[3 + i], qv)
            }),
        }
    }
}
