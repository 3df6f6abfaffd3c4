//! Sensor models: statistics of noise and bias, seeded streams, rates and
//! sample-and-hold, GNSS latency and ceiling, altimeter range, tachometer
//! quantisation, barometer lag and `present = false`.

use fsw_interface::SensorFrame;
use fsw_interface::messages::{
    VALID_ALTIMETER, VALID_BARO, VALID_GNSS, VALID_IMU, VALID_ROTOR_SPEED,
};
use sim::sensors::{
    AltimeterParams, BaroParams, GnssParams, Imu, ImuParams, RotorTachometer, SensorSuite,
    SensorsSpec, SuiteSetup, TachParams, Truth,
};
use std::f64::consts::TAU;

/// Frame period of the tests, ns (100 Hz).
const FRAME_NS: u64 = 10_000_000;

fn setup(seed: u64) -> SuiteSetup {
    SuiteSetup {
        seed,
        ground_altitude_m: 0.0,
        frame_period_ns: FRAME_NS,
    }
}

fn suite(spec: &SensorsSpec, seed: u64) -> SensorSuite {
    SensorSuite::new(spec, setup(seed)).expect("valid spec")
}

/// Frames k = 0 .. n at the frame rate, the truth a function of sim time (s).
fn frames(suite: &mut SensorSuite, n: u64, truth_at: impl Fn(f64) -> Truth) -> Vec<SensorFrame> {
    (0..n)
        .map(|k| {
            let t_ns = k * FRAME_NS;
            suite.frame(k, t_ns, &truth_at(t_ns as f64 * 1e-9))
        })
        .collect()
}

fn mean_and_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

fn rest() -> Truth {
    Truth::at_rest(100.0, 100_000.0)
}

// ---- IMU statistics -------------------------------------------------------

/// An IMU without quantisation or saturation, its noise at `rate_hz`.
fn raw_imu(rate_hz: f64) -> ImuParams {
    ImuParams {
        rate_hz: Some(rate_hz),
        accel_range_mps2: 0.0,
        accel_resolution_mps2: 0.0,
        gyro_range_radps: 0.0,
        gyro_resolution_radps: 0.0,
        ..ImuParams::default()
    }
}

#[test]
fn imu_noise_sigma_is_density_times_sqrt_rate_and_the_mean_is_truth_plus_bias() {
    let params = raw_imu(100.0);
    let mut imu = Imu::new(&params, 100.0, 11);
    let truth = rest();
    let n = 20_000u64;
    let (mut fz, mut wx) = (Vec::new(), Vec::new());
    for k in 0..n {
        let r = imu.update(k * FRAME_NS, &truth).expect("valid");
        fz.push(r.specific_force_body_mps2[2]);
        wx.push(r.rate_body_radps[0]);
    }
    let (accel_bias, gyro_bias) = imu.biases();
    let accel_sigma = params.accel_noise_density_mps2_per_sqrt_hz * 10.0;
    let gyro_sigma = params.gyro_noise_density_radps_per_sqrt_hz * 10.0;
    assert_eq!(imu.noise_sigmas(), (accel_sigma, gyro_sigma));
    let (m, s) = mean_and_std(&fz);
    // Mean within 4 standard errors, sigma within 4 * sigma / sqrt(2 n).
    let se = 4.0 / (n as f64).sqrt();
    assert!(
        (m - (-9.80665 + accel_bias[2])).abs() < se * accel_sigma,
        "{m}"
    );
    assert!(
        (s / accel_sigma - 1.0).abs() < se / 2f64.sqrt(),
        "{s} vs {accel_sigma}"
    );
    let (m, s) = mean_and_std(&wx);
    assert!((m - gyro_bias[0]).abs() < se * gyro_sigma, "{m}");
    assert!(
        (s / gyro_sigma - 1.0).abs() < se / 2f64.sqrt(),
        "{s} vs {gyro_sigma}"
    );
    // The bias is really there: the mean is away from the truth by it.
    assert!(accel_bias[2].abs() > 0.0 && gyro_bias[0].abs() > 0.0);
}

#[test]
fn imu_turn_on_bias_is_drawn_once_per_run_with_its_sigma() {
    let params = raw_imu(100.0);
    let biases: Vec<f64> = (0..2000u64)
        .map(|seed| Imu::new(&params, 100.0, seed).biases().0[1])
        .collect();
    let (m, s) = mean_and_std(&biases);
    let sigma = params.accel_bias_sigma_mps2;
    assert!(m.abs() < 4.0 * sigma / (2000f64).sqrt(), "{m}");
    assert!((s / sigma - 1.0).abs() < 4.0 / (4000f64).sqrt(), "{s}");
}

#[test]
fn imu_bias_random_walk_grows_as_sqrt_time() {
    let params = ImuParams {
        accel_bias_sigma_mps2: 0.0,
        accel_bias_walk_mps2_per_sqrt_s: 0.01,
        ..raw_imu(100.0)
    };
    // Bias after 100 s over many seeds: sigma = 0.01 * sqrt(100) = 0.1.
    let finals: Vec<f64> = (0..300u64)
        .map(|seed| {
            let mut imu = Imu::new(&params, 100.0, seed);
            for k in 0..=10_000u64 {
                imu.update(k * FRAME_NS, &rest());
            }
            imu.biases().0[0]
        })
        .collect();
    let (_, s) = mean_and_std(&finals);
    assert!((s / 0.1 - 1.0).abs() < 4.0 / 600f64.sqrt(), "{s}");
}

#[test]
fn imu_saturates_at_full_scale_and_quantises_to_its_lsb() {
    let params = ImuParams {
        accel_noise_density_mps2_per_sqrt_hz: 0.0,
        accel_bias_sigma_mps2: 0.0,
        ..ImuParams::default()
    };
    let mut imu = Imu::new(&params, 100.0, 0);
    let mut truth = rest();
    truth.specific_force_body_mps2 = [500.0, 1.0, -3.0];
    let r = imu.update(0, &truth).unwrap();
    let lsb = params.accel_resolution_mps2;
    assert!((r.specific_force_body_mps2[0] - params.accel_range_mps2).abs() <= lsb / 2.0);
    for x in r.specific_force_body_mps2 {
        let steps = x / lsb;
        assert!(
            (steps - steps.round()).abs() < 1e-9,
            "{x} not a multiple of {lsb}"
        );
    }
    assert!((r.specific_force_body_mps2[1] - 1.0).abs() <= lsb / 2.0);
}

// ---- streams ----------------------------------------------------------------

#[test]
fn same_seed_same_bits_different_seed_different_noise() {
    let spec = SensorsSpec::default();
    let truth = |t: f64| Truth {
        velocity_ned_mps: [1.0, 0.0, 20.0],
        position_ned_m: [t, 0.0, -30.0 + 20.0 * t],
        deployed: true,
        rotor_speed_radps: 100.0,
        ..rest()
    };
    let a = frames(&mut suite(&spec, 5), 300, truth);
    let b = frames(&mut suite(&spec, 5), 300, truth);
    let c = frames(&mut suite(&spec, 6), 300, truth);
    assert_eq!(a, b);
    let differs = |f: fn(&SensorFrame) -> f64| a.iter().zip(&c).any(|(x, y)| f(x) != f(y));
    assert!(differs(|f| f.imu_specific_force_body_mps2[2]));
    assert!(differs(|f| f.baro_pressure_pa));
    assert!(differs(|f| f.gnss_position_ned_m[0]));
    assert!(differs(|f| f.altimeter_range_m));
}

#[test]
fn removing_a_sensor_does_not_shift_another_sensors_noise() {
    let all = SensorsSpec::default();
    let mut fewer = all;
    fewer.imu.present = false;
    fewer.gnss.present = false;
    let a = frames(&mut suite(&all, 9), 200, |_| rest());
    let b = frames(&mut suite(&fewer, 9), 200, |_| rest());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.baro_pressure_pa, y.baro_pressure_pa);
        assert_eq!(x.altimeter_range_m, y.altimeter_range_m);
    }
    assert!(
        b.iter()
            .all(|f| !f.is_valid(VALID_IMU) && !f.is_valid(VALID_GNSS))
    );
}

// ---- rates, sample-and-hold --------------------------------------------------

#[test]
fn each_sensor_updates_at_its_rate_and_holds_between() {
    let spec = SensorsSpec {
        gnss: GnssParams {
            rate_hz: Some(5.0),
            latency_s: 0.0,
            ..GnssParams::ideal()
        },
        baro: BaroParams {
            rate_hz: Some(25.0),
            ..BaroParams::ideal()
        },
        ..SensorsSpec::ideal()
    };
    // Truth changing every frame: position and pressure ramps.
    let truth = |t: f64| Truth {
        position_ned_m: [10.0 * t, 0.0, -1000.0],
        static_pressure_pa: Some(90_000.0 + 100.0 * t),
        ..rest()
    };
    let fs = frames(&mut suite(&spec, 0), 100, truth);
    let changes = |f: fn(&SensorFrame) -> f64| -> Vec<usize> {
        (1..fs.len())
            .filter(|&k| f(&fs[k]) != f(&fs[k - 1]))
            .collect()
    };
    assert_eq!(changes(|f| f.gnss_position_ned_m[0]), vec![20, 40, 60, 80]);
    assert_eq!(
        changes(|f| f.baro_pressure_pa),
        (1..25).map(|i| 4 * i).collect::<Vec<_>>()
    );
    // Held value = the truth at the sample instant.
    assert_eq!(fs[59].gnss_position_ned_m[0], 10.0 * 0.4);
    // Ideal IMU: a new sample every frame.
    assert!(
        fs.iter()
            .all(|f| f.is_valid(VALID_IMU | VALID_GNSS | VALID_BARO))
    );
}

// ---- GNSS --------------------------------------------------------------------

#[test]
fn gnss_reports_the_position_of_latency_ago_on_a_constant_velocity_truth() {
    let v = [3.0, -4.0, 12.0];
    let p0 = [100.0, 50.0, -2000.0];
    let truth = |t: f64| Truth {
        position_ned_m: std::array::from_fn(|i| p0[i] + v[i] * t),
        velocity_ned_mps: v,
        ..rest()
    };
    // 0.125 s is not a multiple of the frame period: interpolated history.
    for latency_s in [0.1, 0.125] {
        let spec = SensorsSpec {
            gnss: GnssParams {
                rate_hz: Some(5.0),
                latency_s,
                ..GnssParams::ideal()
            },
            ..SensorsSpec::ideal()
        };
        let fs = frames(&mut suite(&spec, 0), 300, truth);
        // No fix before the first sample that has latency_s of history.
        assert!(!fs[0].is_valid(VALID_GNSS));
        let first = fs.iter().position(|f| f.is_valid(VALID_GNSS)).unwrap();
        assert_eq!(
            first, 20,
            "first 5 Hz sample with history, latency {latency_s}"
        );
        for k in [20usize, 45, 100, 299] {
            let t_sample = (k / 20 * 20) as f64 * 0.01;
            let expected = truth(t_sample - latency_s).position_ned_m;
            for i in 0..3 {
                let got = fs[k].gnss_position_ned_m[i];
                assert!(
                    (got - expected[i]).abs() < 1e-9,
                    "k {k} axis {i}: {got} vs {expected:?}"
                );
            }
            assert_eq!(fs[k].gnss_velocity_ned_mps, v);
        }
    }
}

#[test]
fn gnss_has_no_fix_above_its_ceiling_altitude() {
    let spec = SensorsSpec {
        gnss: GnssParams {
            ceiling_altitude_m: 18_000.0,
            max_speed_mps: 500.0,
            ..GnssParams::ideal()
        },
        ..SensorsSpec::ideal()
    };
    let ground = SuiteSetup {
        ground_altitude_m: 1_000.0,
        ..setup(0)
    };
    let mut s = SensorSuite::new(&spec, ground).unwrap();
    // Height 17 001 m above ground at 1 000 m: 18 001 m geometric, no fix.
    let above = s.frame(0, 0, &Truth::at_rest(17_001.0, 8_000.0));
    assert!(!above.is_valid(VALID_GNSS));
    assert_eq!(above.gnss_position_ned_m, [0.0; 3]);
    let below = s.frame(1, FRAME_NS, &Truth::at_rest(16_999.0, 8_000.0));
    assert!(below.is_valid(VALID_GNSS));
    // Too fast: no fix either.
    let fast = Truth {
        velocity_ned_mps: [0.0, 0.0, 600.0],
        ..Truth::at_rest(100.0, 100_000.0)
    };
    assert!(!s.frame(2, 2 * FRAME_NS, &fast).is_valid(VALID_GNSS));
}

#[test]
fn gnss_noise_has_its_sigmas_per_axis() {
    let spec = SensorsSpec {
        gnss: GnssParams {
            rate_hz: None,
            position_resolution_m: 0.0,
            ..GnssParams::default()
        },
        ..SensorsSpec::ideal()
    };
    let fs = frames(&mut suite(&spec, 3), 10_000, |_| rest());
    let axis = |i: usize| -> Vec<f64> {
        fs.iter()
            .filter(|f| f.is_valid(VALID_GNSS))
            .map(|f| f.gnss_position_ned_m[i])
            .collect()
    };
    let d = GnssParams::default();
    for (i, sigma) in [(0, d.horizontal_sigma_m), (2, d.vertical_sigma_m)] {
        let xs = axis(i);
        let (m, s) = mean_and_std(&xs);
        let n = xs.len() as f64;
        let truth = rest().position_ned_m[i];
        assert!(
            (m - truth).abs() < 4.0 * sigma / n.sqrt(),
            "axis {i} mean {m}"
        );
        assert!(
            (s / sigma - 1.0).abs() < 4.0 / (2.0 * n).sqrt(),
            "axis {i} sigma {s}"
        );
    }
}

// ---- altimeter -----------------------------------------------------------------

#[test]
fn altimeter_is_valid_only_within_its_range_and_measures_slant_range() {
    let spec = SensorsSpec {
        altimeter: AltimeterParams {
            max_range_m: 40.0,
            ..AltimeterParams::ideal()
        },
        ..SensorsSpec::ideal()
    };
    let mut s = suite(&spec, 0);
    let f = s.frame(0, 0, &Truth::at_rest(39.0, 100_000.0));
    assert!(f.is_valid(VALID_ALTIMETER));
    assert_eq!(f.altimeter_range_m, 39.0);
    assert!(
        !s.frame(1, FRAME_NS, &Truth::at_rest(41.0, 100_000.0))
            .is_valid(VALID_ALTIMETER)
    );
    // Tilted 60 deg: slant range = 2 * height; 25 m height -> 50 m: out of range.
    let tilted = |h: f64| Truth {
        body_z_down_cos: 0.5,
        ..Truth::at_rest(h, 100_000.0)
    };
    let f = s.frame(2, 2 * FRAME_NS, &tilted(15.0));
    assert!((f.altimeter_range_m - 30.0).abs() < 1e-12);
    assert!(
        !s.frame(3, 3 * FRAME_NS, &tilted(25.0))
            .is_valid(VALID_ALTIMETER)
    );
    // Boresight above the horizon: never valid.
    let inverted = Truth {
        body_z_down_cos: -1.0,
        ..Truth::at_rest(1.0, 100_000.0)
    };
    assert!(
        !s.frame(4, 4 * FRAME_NS, &inverted)
            .is_valid(VALID_ALTIMETER)
    );
}

#[test]
fn altimeter_noise_sigma_and_resolution() {
    let spec = SensorsSpec {
        altimeter: AltimeterParams::default(),
        ..SensorsSpec::ideal()
    };
    let fs = frames(&mut suite(&spec, 4), 20_000, |_| {
        Truth::at_rest(20.0, 100_000.0)
    });
    let xs: Vec<f64> = fs.iter().map(|f| f.altimeter_range_m).collect();
    let (m, s) = mean_and_std(&xs);
    // sigma 0.025 m plus the 1 cm quantisation (variance q^2 / 12).
    let expected = (0.025f64.powi(2) + 0.01f64.powi(2) / 12.0).sqrt();
    assert!((m - 20.0).abs() < 4.0 * expected / 20_000f64.sqrt(), "{m}");
    assert!((s / expected - 1.0).abs() < 0.05, "{s} vs {expected}");
    assert!(
        xs.iter()
            .all(|x| ((x / 0.01) - (x / 0.01).round()).abs() < 1e-6)
    );
}

// ---- tachometer ------------------------------------------------------------------

#[test]
fn tach_counts_pulses_quantised_to_two_pi_over_n_window() {
    let params = TachParams {
        present: true,
        rate_hz: Some(10.0),
        pulses_per_rev: Some(60),
    };
    let quantum = TAU / (60.0 * 0.1);
    let true_speed = 104.3; // rad/s, not a multiple of the quantum
    let truth = Truth {
        rotor_speed_radps: true_speed,
        deployed: true,
        ..rest()
    };
    let mut readings = Vec::new();
    for seed in 0..20u64 {
        let mut tach = RotorTachometer::new(&params, 10.0, seed);
        assert_eq!(tach.quantum_radps(0.1), Some(quantum));
        let mut last = None;
        for k in 0..200u64 {
            let r = tach.update(k * FRAME_NS, &truth);
            if k < 10 {
                assert_eq!(r, None, "no full window before 0.1 s");
            } else if r != last {
                readings.push(r.unwrap());
            }
            last = r;
        }
    }
    for w in &readings {
        let steps = w / quantum;
        assert!(
            (steps - steps.round()).abs() < 1e-6,
            "{w} not a multiple of {quantum}"
        );
        assert!((w - true_speed).abs() < quantum + 1e-9, "{w}");
    }
    // Both neighbouring quanta occur, and the mean approaches the truth.
    let (m, _) = mean_and_std(&readings);
    assert!(readings.iter().any(|w| *w < true_speed) && readings.iter().any(|w| *w > true_speed));
    assert!((m - true_speed).abs() < 0.1 * quantum, "{m}");
}

#[test]
fn tach_is_valid_only_once_deployed() {
    let spec = SensorsSpec {
        tach: TachParams::default(),
        ..SensorsSpec::ideal()
    };
    let truth = |t: f64| Truth {
        rotor_speed_radps: 100.0,
        deployed: t >= 1.0,
        ..rest()
    };
    let fs = frames(&mut suite(&spec, 0), 200, truth);
    assert!(fs[..100].iter().all(|f| !f.is_valid(VALID_ROTOR_SPEED)));
    assert!(fs[100..].iter().all(|f| f.is_valid(VALID_ROTOR_SPEED)));
}

// ---- barometer ---------------------------------------------------------------------

#[test]
fn baro_step_response_has_its_time_constant() {
    let tau_s = 0.2;
    let spec = SensorsSpec {
        baro: BaroParams {
            time_constant_s: tau_s,
            ..BaroParams::ideal()
        },
        ..SensorsSpec::ideal()
    };
    let (p0, p1) = (100_000.0, 99_000.0);
    let truth = |t: f64| Truth {
        static_pressure_pa: Some(if t < 1.0 { p0 } else { p1 }),
        ..rest()
    };
    let fs = frames(&mut suite(&spec, 0), 300, truth);
    let fraction: Vec<f64> = fs
        .iter()
        .map(|f| (p0 - f.baro_pressure_pa) / (p0 - p1))
        .collect();
    assert!(fraction[..100].iter().all(|x| *x == 0.0));
    let crossing = fraction
        .iter()
        .position(|x| *x >= 1.0 - (-1.0f64).exp() - 1e-9)
        .unwrap();
    let t63_s = crossing as f64 * 0.01 - 1.0;
    assert!((t63_s - tau_s).abs() < 1e-9, "63 % after {t63_s} s");
    // Exponential at every frame: 1 - exp(-(t - 1 s) / tau).
    for (k, fraction) in fraction.iter().enumerate().skip(100) {
        let expected = 1.0 - (-((k - 100) as f64 * 0.01) / tau_s).exp();
        assert!((fraction - expected).abs() < 1e-9, "frame {k}");
    }
}

#[test]
fn baro_noise_sigma_and_quantisation() {
    let spec = SensorsSpec {
        baro: BaroParams {
            rate_hz: None,
            noise_sigma_pa: 5.0,
            ..BaroParams::default()
        },
        ..SensorsSpec::ideal()
    };
    let fs = frames(&mut suite(&spec, 8), 20_000, |_| rest());
    let xs: Vec<f64> = fs.iter().map(|f| f.baro_pressure_pa).collect();
    assert!(xs.iter().all(|x| x.fract() == 0.0), "1 Pa steps");
    let (m, s) = mean_and_std(&xs);
    let expected = (25.0f64 + 1.0 / 12.0).sqrt();
    assert!(
        (m - 100_000.0).abs() < 4.0 * expected / 20_000f64.sqrt(),
        "{m}"
    );
    assert!((s / expected - 1.0).abs() < 0.03, "{s}");
}

#[test]
fn baro_is_invalid_outside_its_pressure_range() {
    let spec = SensorsSpec {
        baro: BaroParams {
            min_pressure_pa: 1_000.0,
            ..BaroParams::ideal()
        },
        ..SensorsSpec::ideal()
    };
    let mut s = suite(&spec, 0);
    assert!(
        !s.frame(0, 0, &Truth::at_rest(35_000.0, 570.0))
            .is_valid(VALID_BARO)
    );
    assert!(
        s.frame(1, FRAME_NS, &Truth::at_rest(100.0, 99_000.0))
            .is_valid(VALID_BARO)
    );
}

// ---- presence ------------------------------------------------------------------------

#[test]
fn present_false_clears_each_valid_bit_and_zeroes_the_fields() {
    let mut spec = SensorsSpec::ideal();
    spec.imu.present = false;
    spec.baro.present = false;
    spec.tach.present = false;
    spec.gnss.present = false;
    spec.altimeter.present = false;
    let truth = Truth {
        deployed: true,
        rotor_speed_radps: 100.0,
        ..Truth::at_rest(10.0, 100_000.0)
    };
    let fs = frames(&mut suite(&spec, 0), 10, |_| truth);
    let bits = VALID_IMU | VALID_BARO | VALID_ROTOR_SPEED | VALID_GNSS | VALID_ALTIMETER;
    for f in &fs {
        assert_eq!(f.valid_mask & bits, 0);
        assert_eq!(f.baro_pressure_pa, 0.0);
        assert_eq!(f.imu_specific_force_body_mps2, [0.0; 3]);
        assert_eq!(f.rotor_speed_radps, 0.0);
    }
    // The same truth with every sensor present sets every bit.
    let fs = frames(&mut suite(&SensorsSpec::ideal(), 0), 10, |_| truth);
    assert!(fs.iter().all(|f| f.valid_mask & bits == bits));
}
