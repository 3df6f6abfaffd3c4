//! The recovery flight software closed loop with real processes (plant `sim`,
//! reference `fsw` over shared memory), with the default imperfect sensors and
//! actuators: flare, rotor-speed limits, deployment guard, barometer failure,
//! estimator accuracy.

use std::path::{Path, PathBuf};
use tests::{fresh_dir, read_summary, run_sim, scenario_text, set_scenario_key};

/// Runs the baseline with `edit` applied to its text; returns the output folder.
fn run_baseline_with(tag: &str, edit: impl FnOnce(String) -> String) -> PathBuf {
    let out = fresh_dir(tag);
    let path = out.join("scenario.toml");
    std::fs::write(&path, edit(scenario_text("baseline"))).unwrap();
    let output = run(&path, &out);
    assert!(
        output.status.success(),
        "{tag}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    out
}

fn run(scenario: &Path, out: &Path) -> std::process::Output {
    run_sim(&[
        "run",
        scenario.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ])
}

fn number(summary: &serde_json::Value, key: &str) -> f64 {
    summary[key]
        .as_f64()
        .unwrap_or_else(|| panic!("summary.json has no number {key}: {summary}"))
}

#[test]
fn the_flare_at_least_halves_the_touchdown_speed_and_rpm_stays_in_its_limits() {
    let with = read_summary(&run_baseline_with("recovery-flare", |t| t));
    let without = read_summary(&run_baseline_with("recovery-noflare", |t| {
        set_scenario_key(&t, "fsw", "flare", Some("false"))
    }));
    for s in [&with, &without] {
        assert_eq!(s["outcome"], "landed", "{s}");
    }
    let v_flare = number(&with, "touchdown_vertical_speed_mps");
    let v_plain = number(&without, "touchdown_vertical_speed_mps");
    assert!(
        v_flare <= 0.5 * v_plain,
        "flare {v_flare} m/s vs no flare {v_plain} m/s"
    );
    let text = scenario_text("baseline");
    let rpm_min = tests::scenario_number(&text, "fsw", "rotor_rpm_min");
    let rpm_max = tests::scenario_number(&text, "fsw", "rotor_rpm_max");
    for s in [&with, &without] {
        let lo = number(s, "rotor_rpm_min_after_spin_up");
        let hi = number(s, "rotor_rpm_max");
        assert!(
            lo >= rpm_min && hi <= rpm_max,
            "rpm {lo}..{hi} outside {rpm_min}..{rpm_max}"
        );
    }
    let modes = with["time_in_mode_s"].as_object().expect("time_in_mode_s");
    assert!(
        modes.get("FLARE").and_then(|v| v.as_f64()).unwrap_or(0.0) > 0.0,
        "{modes:?}"
    );
    assert!(
        without["time_in_mode_s"]
            .get("FLARE")
            .and_then(|v| v.as_f64())
            .unwrap_or(0.0)
            == 0.0
    );
}

#[test]
fn deployment_never_happens_above_the_dynamic_pressure_limit() {
    // The baseline's default limit (800 Pa) is above the ~460-490 Pa met at the
    // deploy height: it deploys, below the limit.
    let s = read_summary(&run_baseline_with("recovery-q-default", |t| t));
    let limit = tests::scenario_number(
        &scenario_text("baseline"),
        "fsw",
        "deploy_max_dynamic_pressure_pa",
    );
    let q = number(&s, "deploy_dynamic_pressure_pa");
    assert!(q < limit, "deployed at {q} Pa, limit {limit} Pa");
    // A limit below what the free fall reaches at the deploy height (and ever
    // after): the FSW must never deploy, whatever the height says.
    let out = run_baseline_with("recovery-q-low", |t| {
        set_scenario_key(&t, "fsw", "deploy_max_dynamic_pressure_pa", Some("450.0"))
    });
    let s = read_summary(&out);
    assert_eq!(s["outcome"], "landed");
    assert!(
        s["deploy_time_s"].is_null(),
        "deployed above the limit: {s}"
    );
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert!(!events.contains(",deploy"), "{events}");
}

#[test]
fn without_a_barometer_the_backup_timer_deploys_and_the_vehicle_lands() {
    let out = run_baseline_with("recovery-nobaro", |t| {
        let t = t + "\n[sensors.baro]\npresent = false\n";
        set_scenario_key(&t, "fsw", "backup_deploy_time_s", Some("4.0"))
    });
    let s = read_summary(&out);
    assert_eq!(s["outcome"], "landed", "{s}");
    let deploy_t = number(&s, "deploy_time_s");
    assert!((4.0..4.5).contains(&deploy_t), "deployed at {deploy_t} s");
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert!(events.contains("backup timer"), "{events}");
}

#[test]
fn estimator_errors_stay_inside_their_stated_bounds() {
    let s = read_summary(&run_baseline_with("recovery-estimator", |t| t));
    let e = &s["estimator"];
    let h_max = e["altitude_error_max_m"].as_f64().expect("height error");
    let h_rms = e["altitude_error_rms_m"].as_f64().expect("height rms");
    let v_max = e["vertical_speed_error_max_mps"]
        .as_f64()
        .expect("vz error");
    let v_rms = e["vertical_speed_error_rms_mps"].as_f64().expect("vz rms");
    // Stated bounds (README): height above ground within 5 m (RMS 2 m) and
    // vertical speed within 2 m/s (RMS 0.5 m/s) over the whole baseline descent,
    // with the default (noisy, lagged) sensors. Measured: 2.1 / 0.8 m and
    // 0.66 / 0.12 m/s; the height error is mostly the barometer's 50 ms lag
    // times the descent rate.
    assert!(
        h_max <= 5.0 && h_rms <= 2.0,
        "height error max {h_max} rms {h_rms}"
    );
    assert!(
        v_max <= 2.0 && v_rms <= 0.5,
        "vz error max {v_max} rms {v_rms}"
    );
}
