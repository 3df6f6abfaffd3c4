//! The `[sensors]` scenario sections: defaults, overrides, `ideal`, errors.

#[path = "scenario_common.rs"]
mod common;

use common::{BASE, assert_error, parse};
use sim::sensors::{GnssParams, SensorsSpec};

fn with(extra: &str) -> String {
    format!("{BASE}\n{extra}")
}

#[test]
fn absent_table_gives_the_hardware_defaults() {
    let sc = parse(BASE).unwrap();
    assert_eq!(sc.sensors, SensorsSpec::default());
    assert_eq!(sc.sensors.gnss.rate_hz, Some(5.0));
}

#[test]
fn section_keys_override_defaults_and_convert_degrees() {
    let sc = parse(&with(
        "[sensors.baro]\npresent = false\n[sensors.gnss]\nlatency_s = 0.2\nceiling_altitude_m = 18000.0\n\
         [sensors.imu]\ngyro_bias_sigma_deg_s = 1.0\n[sensors.tach]\npulses_per_rev = 4\n",
    ))
    .unwrap();
    assert!(!sc.sensors.baro.present && sc.sensors.imu.present);
    assert_eq!(sc.sensors.gnss.latency_s, 0.2);
    assert_eq!(sc.sensors.gnss.ceiling_altitude_m, 18_000.0);
    assert_eq!(sc.sensors.gnss.rate_hz, GnssParams::default().rate_hz);
    assert!((sc.sensors.imu.gyro_bias_sigma_radps - 1f64.to_radians()).abs() < 1e-15);
    assert_eq!(sc.sensors.tach.pulses_per_rev, Some(4));
}

#[test]
fn ideal_switches_imperfections_off_but_keeps_presence_and_envelopes() {
    let sc = parse(&with(
        "[sensors]\nideal = true\n[sensors.baro]\npresent = false\n[sensors.altimeter]\nmax_range_m = 80.0\n",
    ))
    .unwrap();
    let s = sc.sensors;
    assert!(s.ideal && !s.baro.present);
    assert_eq!(s.altimeter.max_range_m, 80.0);
    assert_eq!(s.altimeter.noise_sigma_m, 0.0);
    assert_eq!(s.gnss.latency_s, 0.0);
    assert_eq!(s.imu.rate_hz, None);
    assert_eq!(s.tach.pulses_per_rev, None);
}

#[test]
fn bad_values_name_the_key_and_the_allowed_range() {
    assert_error(
        &with("[sensors.imu]\nrate_hz = 0.0\n"),
        "sensors.imu.rate_hz",
        &["0 < x <= 10000 Hz"],
    );
    assert_error(
        &with("[sensors.baro]\nnoise_sigma_pa = -1.0\n"),
        "sensors.baro.noise_sigma_pa",
        &["0 <= x", "Pa"],
    );
    assert_error(
        &with("[sensors.gnss]\nlatency_s = 11.0\n"),
        "sensors.gnss.latency_s",
        &["0 <= x <= 10 s"],
    );
    assert_error(
        &with("[sensors.tach]\npulses_per_rev = 0\n"),
        "sensors.tach.pulses_per_rev",
        &["1 <= n"],
    );
    assert_error(
        &with("[sensors.altimeter]\nmax_range_m = nan\n"),
        "sensors.altimeter.max_range_m",
        &["0 < x"],
    );
    assert_error(
        &with("[sensors.baro]\nmin_pressure_pa = 5000.0\nmax_pressure_pa = 4000.0\n"),
        "sensors.baro.max_pressure_pa",
        &["5000 < x"],
    );
}

#[test]
fn unknown_keys_are_rejected_with_the_section_keys() {
    assert_error(
        &with("[sensors.gnss]\nlatency = 0.1\n"),
        "sensors.gnss.latency",
        &["unknown field", "latency_s"],
    );
    assert_error(
        &with("[sensors.sonar]\npresent = true\n"),
        "sensors.sonar",
        &["unknown field", "altimeter"],
    );
}

#[test]
fn baseline_scenario_parses_with_its_sensor_sections() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/baseline.toml");
    let sc = sim::scenario::load_scenario(&path).expect("baseline parses");
    assert_eq!(
        sc.sensors,
        SensorsSpec::default(),
        "baseline documents the defaults"
    );
}
