//! IMU: body specific force and rates with turn-on bias, bias random walk,
//! white noise (per-sample sigma = density * sqrt(rate)), saturation and
//! quantisation, sampled at its own rate.

use super::params::ImuParams;
use super::random::{NoiseStream, StreamId};
use super::sampling::{SampleClock, quantize, saturate, seconds_between};
use super::truth::{Truth, finite3};

/// One IMU sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading {
    /// Specific force in body axes, m/s^2.
    pub specific_force_body_mps2: [f64; 3],
    /// Body rates, rad/s.
    pub rate_body_radps: [f64; 3],
}

/// One IMU channel triple (accelerometer or gyro): its bias state and errors.
#[derive(Clone, Copy, Debug)]
struct Triad {
    bias: [f64; 3],
    sigma: f64,
    walk_per_sqrt_s: f64,
    range: f64,
    resolution: f64,
}

impl Triad {
    fn walk(&mut self, dt_s: f64, stream: &mut NoiseStream) {
        let steps = stream.gaussian3(self.walk_per_sqrt_s * dt_s.sqrt());
        for (b, db) in self.bias.iter_mut().zip(steps) {
            *b += db;
        }
    }

    fn measure(&self, truth: [f64; 3], noise: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| {
            let raw = truth[i] + self.bias[i] + noise[i];
            quantize(saturate(raw, self.range), self.resolution)
        })
    }
}

/// IMU at the CG.
#[derive(Clone, Debug)]
pub struct Imu {
    present: bool,
    clock: SampleClock,
    stream: NoiseStream,
    accel: Triad,
    gyro: Triad,
    last_sample_ns: Option<u64>,
    held: Option<ImuReading>,
}

impl Imu {
    /// An IMU with `params`, sampling at `rate_hz` (the resolved rate, Hz),
    /// its turn-on biases drawn from the stream of `seed`.
    pub fn new(params: &ImuParams, rate_hz: f64, seed: u64) -> Self {
        let mut stream = NoiseStream::new(seed, StreamId::Imu);
        let sqrt_rate = rate_hz.sqrt();
        let accel = Triad {
            bias: stream.gaussian3(params.accel_bias_sigma_mps2),
            sigma: params.accel_noise_density_mps2_per_sqrt_hz * sqrt_rate,
            walk_per_sqrt_s: params.accel_bias_walk_mps2_per_sqrt_s,
            range: params.accel_range_mps2,
            resolution: params.accel_resolution_mps2,
        };
        let gyro = Triad {
            bias: stream.gaussian3(params.gyro_bias_sigma_radps),
            sigma: params.gyro_noise_density_radps_per_sqrt_hz * sqrt_rate,
            walk_per_sqrt_s: params.gyro_bias_walk_radps_per_sqrt_s,
            range: params.gyro_range_radps,
            resolution: params.gyro_resolution_radps,
        };
        Self {
            present: params.present,
            clock: SampleClock::from_rate_hz(rate_hz),
            stream,
            accel,
            gyro,
            last_sample_ns: None,
            held: None,
        }
    }

    /// Per-sample white-noise sigmas (accelerometer m/s^2, gyro rad/s).
    pub fn noise_sigmas(&self) -> (f64, f64) {
        (self.accel.sigma, self.gyro.sigma)
    }

    /// Current biases (accelerometer m/s^2, gyro rad/s): turn-on plus walk.
    pub fn biases(&self) -> ([f64; 3], [f64; 3]) {
        (self.accel.bias, self.gyro.bias)
    }

    /// The newest sample at sim time `t_ns` (`None`: absent, none yet, or the
    /// truth was not finite at the sample).
    pub fn update(&mut self, t_ns: u64, truth: &Truth) -> Option<ImuReading> {
        if !self.present {
            return None;
        }
        if self.clock.is_due(t_ns) {
            self.held = self.sample(t_ns, truth);
        }
        self.held
    }

    fn sample(&mut self, t_ns: u64, truth: &Truth) -> Option<ImuReading> {
        let dt_s = self
            .last_sample_ns
            .map_or(0.0, |t0| seconds_between(t0, t_ns));
        self.last_sample_ns = Some(t_ns);
        self.accel.walk(dt_s, &mut self.stream);
        self.gyro.walk(dt_s, &mut self.stream);
        let accel_noise = self.stream.gaussian3(self.accel.sigma);
        let gyro_noise = self.stream.gaussian3(self.gyro.sigma);
        let force = finite3(truth.specific_force_body_mps2)?;
        let rates = finite3(truth.body_rates_radps)?;
        Some(ImuReading {
            specific_force_body_mps2: self.accel.measure(force, accel_noise),
            rate_body_radps: self.gyro.measure(rates, gyro_noise),
        })
    }
}
