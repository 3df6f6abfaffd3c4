//! The reference FSW's sensor checks and fallbacks on the baseline, with real
//! processes: each fault is injected 5 s into AUTOROTATION (as in the
//! fault_matrix campaign) and judged by its effect: the `fsw_mode` event
//! that reports it, what the FSW estimated and commanded, and the touchdown.

use std::path::PathBuf;
use tests::{fresh_dir, read_summary, run_closed_loop_ok, scenario_text};

/// The baseline with one `[[faults]]` entry (`body`: its target, kind and
/// parameters) from 5 s into AUTOROTATION; returns the output folder.
fn run_with_fault(tag: &str, body: &str) -> PathBuf {
    let out = fresh_dir(tag);
    let path = out.join("scenario.toml");
    let text = format!(
        "{}\n[[faults]]\n{body}\nafter = \"fsw_mode:AUTOROTATION\"\ndelay_s = 5.0\n",
        scenario_text("baseline")
    );
    std::fs::write(&path, text).unwrap();
    run_closed_loop_ok(&path, &out, &[]);
    out
}

/// The touchdown speed, after checking the run landed, m/s.
fn touchdown_mps(out: &std::path::Path) -> f64 {
    let s = read_summary(out);
    assert_eq!(s["outcome"], "landed", "{s}");
    s["touchdown_vertical_speed_mps"]
        .as_f64()
        .expect("touchdown")
}

/// The `fsw_mode` events' details.
fn fsw_events(out: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(out.join("events.csv"))
        .unwrap()
        .lines()
        .filter(|l| l.contains(",fsw_mode,"))
        .map(str::to_string)
        .collect()
}

/// Largest |estimated - true| height below `below_m` of true height, m.
fn height_error_below_m(out: &std::path::Path, below_m: f64) -> f64 {
    let (header, rows) = tests::read_telemetry(out);
    let (h, est) = (
        tests::column(&header, "height_agl_m"),
        tests::column(&header, "fsw_alt_est_m"),
    );
    rows.iter()
        .filter(|r| r[h] < below_m && r[h] > 1.0)
        .map(|r| (r[est] - r[h]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_biased_barometer_is_re_referenced_to_the_altimeter_and_the_flare_stays_soft() {
    // +100 Pa reads 8 m low. Before, the blend read the 8 m as a climb and
    // the flare came late on a 3.7 m/s low descent estimate: 9.8 m/s.
    let out = run_with_fault(
        "faults-baro-bias",
        "target = \"sensors.baro\"\nkind = \"bias\"\nvalue = 100.0",
    );
    let events = fsw_events(&out);
    assert!(
        events
            .iter()
            .any(|e| e.contains("barometer off the altimeter")),
        "{events:?}"
    );
    let err = height_error_below_m(&out, 25.0);
    assert!(err < 1.0, "height error below 25 m up to {err} m");
    let v = touchdown_mps(&out);
    assert!(v <= 3.0, "touchdown {v} m/s");
}

#[test]
fn a_garbage_altimeter_is_never_used_and_reported() {
    let out = run_with_fault(
        "faults-altimeter-garbage",
        "target = \"sensors.altimeter\"\nkind = \"garbage\"",
    );
    let events = fsw_events(&out);
    assert!(
        events
            .iter()
            .any(|e| e.contains("altimeter does not follow the estimated height")),
        "{events:?}"
    );
    // Flown on the barometer to the ground: its lag, not the garbage.
    let err = height_error_below_m(&out, 30.0);
    assert!(err < 2.0, "height error below 30 m up to {err} m");
    let v = touchdown_mps(&out);
    assert!(v <= 4.5, "touchdown {v} m/s");
}

#[test]
fn without_a_tachometer_the_flare_flies_on_the_rotor_speed_from_the_map() {
    let out = run_with_fault(
        "faults-tach-off",
        "target = \"sensors.tach\"\nkind = \"off\"",
    );
    let events = fsw_events(&out);
    assert!(events.iter().any(|e| e.contains("SAFE")), "{events:?}");
    // Not the blind flare's constant collective: the guidance on the
    // estimated rotor speed moves the command through the flare.
    let (header, rows) = tests::read_telemetry(&out);
    let (mode, cmd) = (
        tests::column(&header, "fsw_mode"),
        tests::column(&header, "cmd_collective_deg"),
    );
    let flare: Vec<f64> = rows
        .iter()
        .filter(|r| r[mode] == f64::from(fsw_interface::modes::MODE_FLARE))
        .map(|r| r[cmd])
        .collect();
    let (lo, hi) = flare
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &c| (a.min(c), b.max(c)));
    assert!(flare.len() > 20 && hi - lo > 3.0, "flare {lo}..{hi} deg");
    let v = touchdown_mps(&out);
    assert!(v <= 3.5, "touchdown {v} m/s (the blind flare gave 7.9)");
}

#[test]
fn a_frozen_tachometer_is_found_when_the_collective_moves_and_the_rotor_speed_estimated() {
    let out = run_with_fault(
        "faults-tach-stuck",
        "target = \"sensors.tach\"\nkind = \"stuck\"",
    );
    let events = fsw_events(&out);
    let found = events
        .iter()
        .position(|e| e.contains("tachometer frozen"))
        .unwrap_or_else(|| panic!("{events:?}"));
    assert!(
        events[found..].iter().any(|e| e.contains("SAFE")),
        "{events:?}"
    );
    let v = touchdown_mps(&out);
    assert!(v <= 4.0, "touchdown {v} m/s");
}

#[test]
fn without_the_imu_the_estimator_predicts_with_the_commanded_thrust() {
    let out = run_with_fault(
        "faults-imu-nan",
        "target = \"sensors.imu.accel\"\nkind = \"nan\"",
    );
    let events = fsw_events(&out);
    assert!(
        events.iter().any(|e| e.contains("non-finite")),
        "{events:?}"
    );
    let err = height_error_below_m(&out, 30.0);
    assert!(err < 1.5, "height error below 30 m up to {err} m");
    let v = touchdown_mps(&out);
    assert!(v <= 4.5, "touchdown {v} m/s (7.3 before)");
}
