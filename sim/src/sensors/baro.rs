//! Barometer: static pressure through a first-order lag, plus turn-on bias,
//! white noise and quantisation, valid inside its pressure range.

use super::params::BaroParams;
use super::random::{NoiseStream, StreamId};
use super::sampling::{FirstOrderLag, SampleClock, quantize};
use super::truth::Truth;

/// Barometer.
#[derive(Clone, Debug)]
pub struct Barometer {
    params: BaroParams,
    clock: SampleClock,
    stream: NoiseStream,
    bias_pa: f64,
    lag: FirstOrderLag,
    lagged_pa: Option<f64>,
    held: Option<f64>,
}

impl Barometer {
    /// A barometer with `params` at `rate_hz` (resolved, Hz), seeded by `seed`.
    pub fn new(params: &BaroParams, rate_hz: f64, seed: u64) -> Self {
        let mut stream = NoiseStream::new(seed, StreamId::Baro);
        let bias_pa = stream.gaussian(params.bias_sigma_pa);
        Self {
            params: *params,
            clock: SampleClock::from_rate_hz(rate_hz),
            stream,
            bias_pa,
            lag: FirstOrderLag::new(params.time_constant_s),
            lagged_pa: None,
            held: None,
        }
    }

    /// Turn-on bias drawn for this run, Pa.
    pub fn bias_pa(&self) -> f64 {
        self.bias_pa
    }

    /// The newest pressure sample at sim time `t_ns`, Pa (the lag runs at
    /// every call; `None`: absent, none yet, no air, or outside the range).
    pub fn update(&mut self, t_ns: u64, truth: &Truth) -> Option<f64> {
        if !self.present() {
            return None;
        }
        if let Some(p_pa) = truth.static_pressure_pa.filter(|p| p.is_finite()) {
            self.lagged_pa = Some(self.lag.update(t_ns, p_pa));
        }
        if self.clock.is_due(t_ns) {
            let noise_pa = self.stream.gaussian(self.params.noise_sigma_pa);
            self.held = self
                .lagged_pa
                .filter(|p| self.in_range(*p))
                .map(|p_pa| quantize(p_pa + self.bias_pa + noise_pa, self.params.resolution_pa));
        }
        self.held
    }

    fn present(&self) -> bool {
        self.params.present
    }

    fn in_range(&self, p_pa: f64) -> bool {
        p_pa >= self.params.min_pressure_pa && p_pa <= self.params.max_pressure_pa
    }
}
