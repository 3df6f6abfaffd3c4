//! Sensor parameters in SI units, with defaults modelled on common
//! small-vehicle hardware (each default names its part). The scenario's
//! `[sensors.*]` sections override them key by key (file units: degrees for
//! angles; see [`crate::scenario`]).

/// Standard gravity, m/s^2 (for datasheet figures given in g).
const G0_MPS2: f64 = 9.80665;

/// Every sensor's parameters (the scenario's `[sensors]` table; `Default`:
/// every sensor present with its hardware defaults).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorsSpec {
    /// `[sensors] ideal`: true when every imperfection was switched off
    /// ([`SensorsSpec::idealized`]); presence and envelopes still apply.
    pub ideal: bool,
    /// `[sensors.imu]`.
    pub imu: ImuParams,
    /// `[sensors.baro]`.
    pub baro: BaroParams,
    /// `[sensors.tach]`.
    pub tach: TachParams,
    /// `[sensors.gnss]`.
    pub gnss: GnssParams,
    /// `[sensors.altimeter]`.
    pub altimeter: AltimeterParams,
}

impl SensorsSpec {
    /// Every sensor present with the default envelopes and no imperfection.
    pub fn ideal() -> Self {
        Self::default().idealized()
    }

    /// This spec with every noise, bias, bias walk, lag, latency, saturation
    /// and quantisation off and every rate = the frame rate (`rate_hz: None`);
    /// the tachometer reports the true speed. `present` flags and validity
    /// envelopes (GNSS ceiling and speed, altimeter range, baro pressure range)
    /// are kept.
    pub fn idealized(self) -> Self {
        Self {
            ideal: true,
            imu: ImuParams {
                present: self.imu.present,
                ..ImuParams::ideal()
            },
            baro: BaroParams {
                present: self.baro.present,
                min_pressure_pa: self.baro.min_pressure_pa,
                max_pressure_pa: self.baro.max_pressure_pa,
                ..BaroParams::ideal()
            },
            tach: TachParams {
                present: self.tach.present,
                rate_hz: None,
                pulses_per_rev: None,
            },
            gnss: GnssParams {
                present: self.gnss.present,
                ceiling_altitude_m: self.gnss.ceiling_altitude_m,
                max_speed_mps: self.gnss.max_speed_mps,
                ..GnssParams::ideal()
            },
            altimeter: AltimeterParams {
                present: self.altimeter.present,
                max_range_m: self.altimeter.max_range_m,
                ..AltimeterParams::ideal()
            },
        }
    }
}

/// IMU at the CG (body FRD axes). Defaults: an MPU-6000-class MEMS IMU
/// (accelerometer 400 ug/sqrt(Hz), gyro 0.005 deg/s/sqrt(Hz), +-16 g and
/// +-2000 deg/s full scale at 2048 LSB/g and 16.4 LSB/(deg/s)), output at 100 Hz
/// behind its low-pass filter; turn-on biases are the residuals after the usual
/// ground calibration (the datasheet's uncalibrated tolerance is +-50 mg and
/// +-20 deg/s); bias random walk off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuParams {
    /// `present`: the sensor exists (false: its valid bit is always clear).
    pub present: bool,
    /// `rate_hz`: output rate, Hz (`None`: every frame). Default 100.
    pub rate_hz: Option<f64>,
    /// `accel_noise_density_mps2_per_sqrt_hz`: white noise density; the
    /// per-sample sigma is density * sqrt(rate_hz). Default 3.92e-3 (400 ug/sqrt(Hz)).
    pub accel_noise_density_mps2_per_sqrt_hz: f64,
    /// `accel_bias_sigma_mps2`: sigma of the turn-on bias, drawn once per run
    /// per axis, m/s^2. Default 0.05 (~5 mg).
    pub accel_bias_sigma_mps2: f64,
    /// `accel_bias_walk_mps2_per_sqrt_s`: bias random walk, m/s^2 per sqrt(s)
    /// (0: none). Default 0.
    pub accel_bias_walk_mps2_per_sqrt_s: f64,
    /// `accel_range_mps2`: full scale, m/s^2 (readings saturate there; 0: no
    /// limit). Default 156.9 (16 g).
    pub accel_range_mps2: f64,
    /// `accel_resolution_mps2`: LSB, m/s^2 (0: none). Default 4.79e-3 (16 g / 32768).
    pub accel_resolution_mps2: f64,
    /// `gyro_noise_density_deg_s_per_sqrt_hz` converted: rad/s/sqrt(Hz).
    /// Default 0.005 deg/s/sqrt(Hz).
    pub gyro_noise_density_radps_per_sqrt_hz: f64,
    /// `gyro_bias_sigma_deg_s` converted: turn-on bias sigma, rad/s. Default 0.1 deg/s.
    pub gyro_bias_sigma_radps: f64,
    /// `gyro_bias_walk_deg_s_per_sqrt_s` converted: rad/s per sqrt(s). Default 0.
    pub gyro_bias_walk_radps_per_sqrt_s: f64,
    /// `gyro_range_deg_s` converted: full scale, rad/s (0: no limit). Default 2000 deg/s.
    pub gyro_range_radps: f64,
    /// `gyro_resolution_deg_s` converted: LSB, rad/s (0: none). Default 1/16.4 deg/s.
    pub gyro_resolution_radps: f64,
}

impl Default for ImuParams {
    fn default() -> Self {
        Self {
            present: true,
            rate_hz: Some(100.0),
            accel_noise_density_mps2_per_sqrt_hz: 400e-6 * G0_MPS2,
            accel_bias_sigma_mps2: 0.05,
            accel_bias_walk_mps2_per_sqrt_s: 0.0,
            accel_range_mps2: 16.0 * G0_MPS2,
            accel_resolution_mps2: 16.0 * G0_MPS2 / 32768.0,
            gyro_noise_density_radps_per_sqrt_hz: 0.005_f64.to_radians(),
            gyro_bias_sigma_radps: 0.1_f64.to_radians(),
            gyro_bias_walk_radps_per_sqrt_s: 0.0,
            gyro_range_radps: 2000.0_f64.to_radians(),
            gyro_resolution_radps: (1.0_f64 / 16.4).to_radians(),
        }
    }
}

impl ImuParams {
    /// Present, every frame, no noise, bias, saturation or quantisation.
    pub fn ideal() -> Self {
        Self {
            present: true,
            rate_hz: None,
            accel_noise_density_mps2_per_sqrt_hz: 0.0,
            accel_bias_sigma_mps2: 0.0,
            accel_bias_walk_mps2_per_sqrt_s: 0.0,
            accel_range_mps2: 0.0,
            accel_resolution_mps2: 0.0,
            gyro_noise_density_radps_per_sqrt_hz: 0.0,
            gyro_bias_sigma_radps: 0.0,
            gyro_bias_walk_radps_per_sqrt_s: 0.0,
            gyro_range_radps: 0.0,
            gyro_resolution_radps: 0.0,
        }
    }
}

/// Barometer: static pressure at the vehicle. Defaults: an MS5611 at OSR 4096
/// (RMS noise 0.012 mbar = 1.2 Pa, output in 0.01 mbar = 1 Pa steps, range
/// 10 ..= 1200 mbar, about 50 Hz with the temperature conversions
/// interleaved) behind a small static port (lag 0.05 s); no turn-on bias by
/// default because the FSW's ground reference (QFE in the handshake) is taken
/// with the same sensor (the datasheet's absolute accuracy is +-1.5 mbar).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaroParams {
    /// `present`: the sensor exists.
    pub present: bool,
    /// `rate_hz`: output rate, Hz (`None`: every frame). Default 50.
    pub rate_hz: Option<f64>,
    /// `noise_sigma_pa`: white noise per sample, Pa. Default 1.2.
    pub noise_sigma_pa: f64,
    /// `bias_sigma_pa`: sigma of the turn-on bias drawn once per run, Pa. Default 0.
    pub bias_sigma_pa: f64,
    /// `time_constant_s`: first-order lag of the pressure, s (0: none). Default 0.05.
    pub time_constant_s: f64,
    /// `resolution_pa`: quantisation step, Pa (0: none). Default 1.
    pub resolution_pa: f64,
    /// `min_pressure_pa`: lowest valid (lagged true) pressure, Pa. Default 1000.
    pub min_pressure_pa: f64,
    /// `max_pressure_pa`: highest valid pressure, Pa. Default 120000.
    pub max_pressure_pa: f64,
}

impl Default for BaroParams {
    fn default() -> Self {
        Self {
            present: true,
            rate_hz: Some(50.0),
            noise_sigma_pa: 1.2,
            bias_sigma_pa: 0.0,
            time_constant_s: 0.05,
            resolution_pa: 1.0,
            min_pressure_pa: 1_000.0,
            max_pressure_pa: 120_000.0,
        }
    }
}

impl BaroParams {
    /// Present, every frame, no noise, bias, lag or quantisation, any pressure valid.
    pub fn ideal() -> Self {
        Self {
            present: true,
            rate_hz: None,
            noise_sigma_pa: 0.0,
            bias_sigma_pa: 0.0,
            time_constant_s: 0.0,
            resolution_pa: 0.0,
            min_pressure_pa: 0.0,
            max_pressure_pa: f64::INFINITY,
        }
    }
}

/// Rotor tachometer: a pulse counter. Defaults: a Hall-effect gear-tooth
/// sensor on a 60-tooth hub ring counted over 0.1 s windows (10 Hz), i.e. a
/// speed quantum of 2 pi / (60 * 0.1 s) = 1.047 rad/s = 10 rpm. Its only
/// errors are the counting (quantisation and the window average); valid only
/// once the rotor is deployed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TachParams {
    /// `present`: the sensor exists.
    pub present: bool,
    /// `rate_hz`: output rate = 1 / counting window, Hz (`None`: every frame). Default 10.
    pub rate_hz: Option<f64>,
    /// `pulses_per_rev`: pulses per revolution (`None`: the true speed, no
    /// counting; the `ideal` switch). Default 60.
    pub pulses_per_rev: Option<u32>,
}

impl Default for TachParams {
    fn default() -> Self {
        Self {
            present: true,
            rate_hz: Some(10.0),
            pulses_per_rev: Some(60),
        }
    }
}

/// GNSS receiver: NED position and velocity. Defaults: a u-blox M8 (NEO-M8N)
/// at 5 Hz: horizontal CEP 2.5 m (per-axis sigma 2.1 m), vertical sigma 3.5 m,
/// velocity 0.05 m/s, 0.1 s latency, outputs in 1 cm / 1 mm/s steps, no fix
/// above its 50 000 m operational altitude or 500 m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssParams {
    /// `present`: the sensor exists.
    pub present: bool,
    /// `rate_hz`: output rate, Hz (`None`: every frame). Default 5.
    pub rate_hz: Option<f64>,
    /// `latency_s`: each sample reports the truth of this long ago, s. Default 0.1.
    pub latency_s: f64,
    /// `horizontal_sigma_m`: white noise per sample on north and east, m. Default 2.1.
    pub horizontal_sigma_m: f64,
    /// `vertical_sigma_m`: white noise per sample on down, m. Default 3.5.
    pub vertical_sigma_m: f64,
    /// `velocity_sigma_mps`: white noise per sample and axis, m/s. Default 0.05.
    pub velocity_sigma_mps: f64,
    /// `position_resolution_m`: quantisation, m (0: none). Default 0.01.
    pub position_resolution_m: f64,
    /// `velocity_resolution_mps`: quantisation, m/s (0: none). Default 0.001.
    pub velocity_resolution_mps: f64,
    /// `ceiling_altitude_m`: no fix above this geometric altitude (above the
    /// datum, not the ground), m. Default 50000.
    pub ceiling_altitude_m: f64,
    /// `max_speed_mps`: no fix above this speed, m/s. Default 500.
    pub max_speed_mps: f64,
}

impl Default for GnssParams {
    fn default() -> Self {
        Self {
            present: true,
            rate_hz: Some(5.0),
            latency_s: 0.1,
            horizontal_sigma_m: 2.1,
            vertical_sigma_m: 3.5,
            velocity_sigma_mps: 0.05,
            position_resolution_m: 0.01,
            velocity_resolution_mps: 0.001,
            ceiling_altitude_m: 50_000.0,
            max_speed_mps: 500.0,
        }
    }
}

impl GnssParams {
    /// Present, every frame, no latency, noise or quantisation, no envelope.
    pub fn ideal() -> Self {
        Self {
            present: true,
            rate_hz: None,
            latency_s: 0.0,
            horizontal_sigma_m: 0.0,
            vertical_sigma_m: 0.0,
            velocity_sigma_mps: 0.0,
            position_resolution_m: 0.0,
            velocity_resolution_mps: 0.0,
            ceiling_altitude_m: f64::INFINITY,
            max_speed_mps: f64::INFINITY,
        }
    }
}

/// Laser altimeter looking along body +z: slant range to flat ground =
/// height / cos(tilt), tilt the angle between body +z and NED down. Defaults:
/// a Garmin LIDAR-Lite v3 (40 m range, +-2.5 cm, 1 cm resolution) read at 100 Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AltimeterParams {
    /// `present`: the sensor exists.
    pub present: bool,
    /// `rate_hz`: output rate, Hz (`None`: every frame). Default 100.
    pub rate_hz: Option<f64>,
    /// `noise_sigma_m`: white noise per sample, m. Default 0.025.
    pub noise_sigma_m: f64,
    /// `resolution_m`: quantisation, m (0: none). Default 0.01.
    pub resolution_m: f64,
    /// `max_range_m`: valid only at slant ranges up to this, m. Default 40.
    pub max_range_m: f64,
}

impl Default for AltimeterParams {
    fn default() -> Self {
        Self {
            present: true,
            rate_hz: Some(100.0),
            noise_sigma_m: 0.025,
            resolution_m: 0.01,
            max_range_m: 40.0,
        }
    }
}

impl AltimeterParams {
    /// Present, every frame, no noise or quantisation, 40 m range.
    pub fn ideal() -> Self {
        Self {
            present: true,
            rate_hz: None,
            noise_sigma_m: 0.0,
            resolution_m: 0.0,
            max_range_m: 40.0,
        }
    }
}
