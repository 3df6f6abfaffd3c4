//! Laser altimeter along body +z: slant range to flat ground = height /
//! cos(tilt), with white noise and quantisation; valid while the boresight
//! points below the horizon and the slant range is at most `max_range_m`.
//! A reading is never negative (a range finder reports 0 at contact).

use super::params::AltimeterParams;
use super::random::{NoiseStream, StreamId};
use super::sampling::{SampleClock, quantize};
use super::truth::Truth;

/// Laser altimeter.
#[derive(Clone, Debug)]
pub struct Altimeter {
    params: AltimeterParams,
    clock: SampleClock,
    stream: NoiseStream,
    held: Option<f64>,
}

impl Altimeter {
    /// An altimeter with `params` at `rate_hz` (resolved, Hz), seeded by `seed`.
    pub fn new(params: &AltimeterParams, rate_hz: f64, seed: u64) -> Self {
        Self {
            params: *params,
            clock: SampleClock::from_rate_hz(rate_hz),
            stream: NoiseStream::new(seed, StreamId::Altimeter),
            held: None,
        }
    }

    /// True slant range at `truth`, m (`None`: boresight at or above the
    /// horizon, or not finite).
    pub fn slant_range_m(truth: &Truth) -> Option<f64> {
        let cos = truth.body_z_down_cos;
        let range_m = truth.height_m().max(0.0) / cos;
        (cos > 0.0 && range_m.is_finite()).then_some(range_m)
    }

    /// The newest range sample at sim time `t_ns`, m (`None`: absent, none
    /// yet, or out of range).
    pub fn update(&mut self, t_ns: u64, truth: &Truth) -> Option<f64> {
        if !self.params.present {
            return None;
        }
        if self.clock.is_due(t_ns) {
            let noise_m = self.stream.gaussian(self.params.noise_sigma_m);
            self.held = Self::slant_range_m(truth)
                .filter(|r| *r <= self.params.max_range_m)
                .map(|r| quantize((r + noise_m).max(0.0), self.params.resolution_m));
        }
        self.held
    }
}
