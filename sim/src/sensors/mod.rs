//! Sensor models: the plant's truth turned into one [`SensorFrame`] per FSW period.
//!
//! One model per sensor ([`Imu`], [`Barometer`], [`RotorTachometer`], [`Gnss`],
//! [`Altimeter`], [`PitchFeedback`], [`DeploySwitch`]), each with its own
//! module. Every sensor with imperfections has a rate, noise, bias or lag,
//! quantisation and a validity flag ([`params`] lists each default and the
//! hardware it is modelled on):
//!
//! - Each draws from its own seeded ChaCha8 stream ([`NoiseStream`]), keyed by
//!   the scenario seed and a fixed per-sensor constant ([`StreamId`]): adding
//!   a sensor never shifts another's noise; the same seed gives the same bits.
//! - Each updates at its own rate with sample-and-hold: the frame at sim time
//!   t carries the newest sample taken at or before t ([`SampleClock`];
//!   samples are taken at frame instants, so a sensor faster than the frame
//!   rate delivers one sample per frame and a slower one repeats its last).
//! - A valid bit is clear when the sensor is absent (`present = false`), has
//!   no sample yet, or its newest sample fell outside its envelope.
//!
//! Frames are NED / body FRD, SI units; sim time is the integer `step * dt_ns`.

mod altimeter;
mod baro;
mod discrete;
mod gnss;
mod imu;
pub mod params;
mod random;
mod sampling;
mod tach;
mod truth;

pub use altimeter::Altimeter;
pub use baro::Barometer;
pub use discrete::{DeploySwitch, PitchFeedback};
pub use gnss::{Gnss, GnssFix};
pub use imu::{Imu, ImuReading};
pub use params::{AltimeterParams, BaroParams, GnssParams, ImuParams, SensorsSpec, TachParams};
pub use random::{NoiseStream, StreamId};
pub use sampling::{FirstOrderLag, SampleClock, quantize, saturate};
pub use tach::RotorTachometer;
pub use truth::Truth;

use fsw_interface::SensorFrame;
use fsw_interface::messages::{
    VALID_ALTIMETER, VALID_BARO, VALID_DEPLOY_SWITCH, VALID_GNSS, VALID_IMU, VALID_PITCH_FEEDBACK,
    VALID_ROTOR_SPEED,
};

/// What the sensors need besides their parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuiteSetup {
    /// Scenario seed: every sensor's stream is keyed by it.
    pub seed: u64,
    /// Geometric altitude of the ground, m (the GNSS ceiling is above the datum).
    pub ground_altitude_m: f64,
    /// Frame period, ns (> 0): the rate of sensors whose `rate_hz` is `None`.
    pub frame_period_ns: u64,
}

/// Why a sensor suite cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SensorError {
    /// The frame period is zero.
    #[error("sensor frame period is 0 ns (allowed: > 0)")]
    ZeroFramePeriod,
    /// A parameter is NaN, infinite where not allowed, or out of its range.
    #[error("sensor parameter {name} = {value} (allowed: {allowed})")]
    BadParameter {
        /// Dotted parameter name, e.g. `imu.rate_hz`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
}

/// Every sensor of the vehicle.
#[derive(Clone, Debug)]
pub struct SensorSuite {
    /// IMU.
    pub imu: Imu,
    /// Barometer.
    pub baro: Barometer,
    /// Rotor speed sensor.
    pub rotor_speed: RotorTachometer,
    /// GNSS receiver.
    pub gnss: Gnss,
    /// Altimeter.
    pub altimeter: Altimeter,
    /// Collective pitch feedback.
    pub pitch: PitchFeedback,
    /// Deploy switch.
    pub deploy_switch: DeploySwitch,
}

impl SensorSuite {
    /// The sensors of `spec` for `setup` (parameters checked: rates finite and
    /// > 0, every sigma, lag and resolution finite and >= 0).
    pub fn new(spec: &SensorsSpec, setup: SuiteSetup) -> Result<Self, SensorError> {
        if setup.frame_period_ns == 0 {
            return Err(SensorError::ZeroFramePeriod);
        }
        check_spec(spec)?;
        let frame_rate_hz = 1e9 / setup.frame_period_ns as f64;
        let rate = |r: Option<f64>| r.unwrap_or(frame_rate_hz);
        let seed = setup.seed;
        Ok(Self {
            imu: Imu::new(&spec.imu, rate(spec.imu.rate_hz), seed),
            baro: Barometer::new(&spec.baro, rate(spec.baro.rate_hz), seed),
            rotor_speed: RotorTachometer::new(&spec.tach, rate(spec.tach.rate_hz), seed),
            gnss: Gnss::new(
                &spec.gnss,
                rate(spec.gnss.rate_hz),
                seed,
                setup.ground_altitude_m,
            ),
            altimeter: Altimeter::new(&spec.altimeter, rate(spec.altimeter.rate_hz), seed),
            pitch: PitchFeedback,
            deploy_switch: DeploySwitch,
        })
    }

    /// Ideal sensors ([`SensorsSpec::ideal`]) at one sample per frame of
    /// `frame_period_ns` (> 0), ground at altitude 0.
    pub fn ideal(frame_period_ns: u64) -> Result<Self, SensorError> {
        let setup = SuiteSetup {
            seed: 0,
            ground_altitude_m: 0.0,
            frame_period_ns,
        };
        Self::new(&SensorsSpec::ideal(), setup)
    }

    /// Frame `sequence` at sim time `sim_time_ns` from `truth`; an invalid
    /// reading has its `VALID_*` bit clear and its fields zero. The wall-clock
    /// publish stamp is left 0 (the link sets it when publishing).
    pub fn frame(&mut self, sequence: u64, sim_time_ns: u64, truth: &Truth) -> SensorFrame {
        let t = sim_time_ns;
        let mut frame = SensorFrame {
            sequence,
            sim_time_ns,
            ..SensorFrame::default()
        };
        if let Some(imu) = self.imu.update(t, truth) {
            frame.imu_specific_force_body_mps2 = imu.specific_force_body_mps2;
            frame.imu_rate_body_radps = imu.rate_body_radps;
            frame.valid_mask |= VALID_IMU;
        }
        if let Some(p) = self.baro.update(t, truth) {
            frame.baro_pressure_pa = p;
            frame.valid_mask |= VALID_BARO;
        }
        if let Some(w) = self.rotor_speed.update(t, truth) {
            frame.rotor_speed_radps = w;
            frame.valid_mask |= VALID_ROTOR_SPEED;
        }
        if let Some(fix) = self.gnss.update(t, truth) {
            frame.gnss_position_ned_m = fix.position_ned_m;
            frame.gnss_velocity_ned_mps = fix.velocity_ned_mps;
            frame.valid_mask |= VALID_GNSS;
        }
        if let Some(h) = self.altimeter.update(t, truth) {
            frame.altimeter_range_m = h;
            frame.valid_mask |= VALID_ALTIMETER;
        }
        if let Some(c) = self.pitch.sample(truth) {
            frame.collective_pitch_feedback_rad = c;
            frame.valid_mask |= VALID_PITCH_FEEDBACK;
        }
        if let Some(s) = self.deploy_switch.sample(truth) {
            frame.deploy_switch_state = s;
            frame.valid_mask |= VALID_DEPLOY_SWITCH;
        }
        frame
    }
}

/// Rejects parameters the models cannot use (NaN, negative sigmas, zero rates).
fn check_spec(spec: &SensorsSpec) -> Result<(), SensorError> {
    let rate = |name, r: Option<f64>| match r {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(bad(name, v, "finite, > 0 Hz")),
        _ => Ok(()),
    };
    rate("imu.rate_hz", spec.imu.rate_hz)?;
    rate("baro.rate_hz", spec.baro.rate_hz)?;
    rate("tach.rate_hz", spec.tach.rate_hz)?;
    rate("gnss.rate_hz", spec.gnss.rate_hz)?;
    rate("altimeter.rate_hz", spec.altimeter.rate_hz)?;
    let (i, b, g, a) = (&spec.imu, &spec.baro, &spec.gnss, &spec.altimeter);
    let non_negative = [
        (
            "imu.accel_noise_density",
            i.accel_noise_density_mps2_per_sqrt_hz,
        ),
        ("imu.accel_bias_sigma", i.accel_bias_sigma_mps2),
        ("imu.accel_bias_walk", i.accel_bias_walk_mps2_per_sqrt_s),
        ("imu.accel_range", i.accel_range_mps2),
        ("imu.accel_resolution", i.accel_resolution_mps2),
        (
            "imu.gyro_noise_density",
            i.gyro_noise_density_radps_per_sqrt_hz,
        ),
        ("imu.gyro_bias_sigma", i.gyro_bias_sigma_radps),
        ("imu.gyro_bias_walk", i.gyro_bias_walk_radps_per_sqrt_s),
        ("imu.gyro_range", i.gyro_range_radps),
        ("imu.gyro_resolution", i.gyro_resolution_radps),
        ("baro.noise_sigma_pa", b.noise_sigma_pa),
        ("baro.bias_sigma_pa", b.bias_sigma_pa),
        ("baro.time_constant_s", b.time_constant_s),
        ("baro.resolution_pa", b.resolution_pa),
        ("gnss.latency_s", g.latency_s),
        ("gnss.horizontal_sigma_m", g.horizontal_sigma_m),
        ("gnss.vertical_sigma_m", g.vertical_sigma_m),
        ("gnss.velocity_sigma_mps", g.velocity_sigma_mps),
        ("gnss.position_resolution_m", g.position_resolution_m),
        ("gnss.velocity_resolution_mps", g.velocity_resolution_mps),
        ("altimeter.noise_sigma_m", a.noise_sigma_m),
        ("altimeter.resolution_m", a.resolution_m),
    ];
    for (name, value) in non_negative {
        if !(value.is_finite() && value >= 0.0) {
            return Err(bad(name, value, "finite, >= 0"));
        }
    }
    let envelope = [
        ("baro.min_pressure_pa", b.min_pressure_pa),
        ("baro.max_pressure_pa", b.max_pressure_pa),
        ("gnss.ceiling_altitude_m", g.ceiling_altitude_m),
        ("gnss.max_speed_mps", g.max_speed_mps),
        ("altimeter.max_range_m", a.max_range_m),
    ];
    for (name, value) in envelope {
        if value.is_nan() || value < 0.0 {
            return Err(bad(name, value, ">= 0 (inf allowed)"));
        }
    }
    if spec.tach.pulses_per_rev == Some(0) {
        return Err(bad("tach.pulses_per_rev", 0.0, ">= 1"));
    }
    Ok(())
}

fn bad(name: &'static str, value: f64, allowed: &'static str) -> SensorError {
    SensorError::BadParameter {
        name,
        value,
        allowed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fsw_interface::messages::{DEPLOY_SWITCH_DEPLOYED, DEPLOY_SWITCH_STOWED, VALID_ALL};

    fn truth_at(height_m: f64) -> Truth {
        Truth {
            position_ned_m: [1.0, 2.0, -height_m],
            velocity_ned_mps: [0.5, 0.0, 30.0],
            specific_force_body_mps2: [0.0, 0.0, -9.0],
            body_rates_radps: [0.1, -0.2, 0.3],
            body_z_down_cos: 1.0,
            static_pressure_pa: Some(101_000.0),
            rotor_speed_radps: 80.0,
            collective_rad: -0.1,
            deployed: true,
        }
    }

    #[test]
    fn ideal_frame_carries_truth_and_validity() {
        let truth = truth_at(30.0);
        let mut suite = SensorSuite::ideal(10_000_000).unwrap();
        let frame = suite.frame(7, 70_000_000, &truth);
        assert_eq!((frame.sequence, frame.sim_time_ns), (7, 70_000_000));
        assert_eq!(frame.valid_mask, VALID_ALL);
        assert_eq!(frame.imu_specific_force_body_mps2, [0.0, 0.0, -9.0]);
        assert_eq!(frame.imu_rate_body_radps, [0.1, -0.2, 0.3]);
        assert_eq!(frame.baro_pressure_pa, 101_000.0);
        assert_eq!(frame.rotor_speed_radps, 80.0);
        assert_eq!(frame.gnss_position_ned_m, [1.0, 2.0, -30.0]);
        assert_eq!(frame.gnss_velocity_ned_mps, [0.5, 0.0, 30.0]);
        assert_eq!(frame.altimeter_range_m, 30.0);
        assert_eq!(frame.collective_pitch_feedback_rad, -0.1);
        assert_eq!(frame.deploy_switch_state, DEPLOY_SWITCH_DEPLOYED);
    }

    #[test]
    fn altimeter_invalid_above_its_range_baro_without_air_tach_when_stowed() {
        let mut truth = truth_at(AltimeterParams::default().max_range_m + 1.0);
        truth.static_pressure_pa = None;
        truth.deployed = false;
        let frame = SensorSuite::ideal(10_000_000).unwrap().frame(0, 0, &truth);
        assert!(!frame.is_valid(VALID_ALTIMETER));
        assert!(!frame.is_valid(VALID_BARO));
        assert!(!frame.is_valid(VALID_ROTOR_SPEED));
        assert!(frame.is_valid(VALID_GNSS | VALID_IMU));
        assert_eq!(frame.deploy_switch_state, DEPLOY_SWITCH_STOWED);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        let setup = SuiteSetup {
            seed: 0,
            ground_altitude_m: 0.0,
            frame_period_ns: 10_000_000,
        };
        let mut spec = SensorsSpec::default();
        spec.baro.noise_sigma_pa = f64::NAN;
        assert!(matches!(
            SensorSuite::new(&spec, setup),
            Err(SensorError::BadParameter {
                name: "baro.noise_sigma_pa",
                ..
            })
        ));
        let mut spec = SensorsSpec::default();
        spec.gnss.rate_hz = Some(0.0);
        assert!(SensorSuite::new(&spec, setup).is_err());
        let zero = SuiteSetup {
            frame_period_ns: 0,
            ..setup
        };
        assert_eq!(
            SensorSuite::new(&SensorsSpec::default(), zero).unwrap_err(),
            SensorError::ZeroFramePeriod
        );
    }
}
