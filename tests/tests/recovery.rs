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
fn deployment_comes_early_rather_than_above_the_dynamic_pressure_limit() {
    // The baseline's default limit (800 Pa) is above the ~460-490 Pa met at the
    // deploy height: it deploys there, below the limit.
    let s = read_summary(&run_baseline_with("recovery-q-default", |t| t));
    let limit = tests::scenario_number(
        &scenario_text("baseline"),
        "fsw",
        "deploy_max_dynamic_pressure_pa",
    );
    let q = number(&s, "deploy_dynamic_pressure_pa");
    assert!(q < limit, "deployed at {q} Pa, limit {limit} Pa");
    // A limit below what the free fall reaches at the deploy height: q grows
    // in the fall, so the FSW deploys early, above the deploy height, once its
    // estimate reaches fsw::sequencer::DEPLOY_Q_MARGIN (0.65) of the limit, and
    // the plant's q at the rotor's release (the truth, with the latch delay)
    // stays below the limit; the vehicle lands.
    let out = run_baseline_with("recovery-q-low", |t| {
        set_scenario_key(&t, "fsw", "deploy_max_dynamic_pressure_pa", Some("400.0"))
    });
    let low = read_summary(&out);
    assert_eq!(low["outcome"], "landed");
    let q_low = number(&low, "deploy_dynamic_pressure_pa");
    assert!(
        (0.5 * 400.0..400.0).contains(&q_low),
        "deployed at {q_low} Pa, limit 400 Pa"
    );
    assert!(
        number(&low, "deploy_time_s") < number(&s, "deploy_time_s"),
        "not deployed early"
    );
    // Released above the deploy height the FSW was given.
    let deploy_height =
        tests::scenario_number(&scenario_text("baseline"), "fsw", "deploy_altitude_m");
    let released_m = number(&low, "deploy_altitude_m");
    assert!(released_m > deploy_height, "released at {released_m} m");
    let touchdown = number(&low, "touchdown_vertical_speed_mps");
    assert!(touchdown < 5.0, "touchdown {touchdown} m/s");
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

/// Sea-level density of the FSW's steady map, kg/m^3.
const RHO_0: f64 = 1.225;

#[test]
fn the_governor_holds_its_density_scheduled_set_point_without_a_limit_cycle() {
    let out = run_baseline_with("recovery-governor", |t| t);
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"], "landed", "{summary}");
    let text = scenario_text("baseline");
    let set_rpm = tests::scenario_number(&text, "fsw", "rotor_rpm_setpoint");
    let gov_min = tests::scenario_number(&text, "fsw.params", "governor_min_collective_deg");
    let gov_max = tests::scenario_number(&text, "fsw.params", "governor_max_collective_deg");
    let (header, rows) = tests::read_telemetry(&out);
    let col = |name| tests::column(&header, name);
    let (t, h, mode, rpm, rho, cmd, vd) = (
        col("t_s"),
        col("fsw_alt_est_m"),
        col("fsw_mode"),
        col("rotor_rpm"),
        col("rho_kgm3"),
        col("cmd_collective_deg"),
        col("vd_mps"),
    );
    // Governed autorotation: from 15 s after release down to 100 m (above the
    // FSW's pre-flare spin-up).
    let governed: Vec<&Vec<f64>> = rows
        .iter()
        .filter(|r| {
            r[mode] == f64::from(fsw_interface::modes::MODE_AUTOROTATION)
                && r[t] > 15.0
                && r[h] > 100.0
        })
        .collect();
    assert!(governed.len() > 8_000, "{} rows", governed.len());
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for r in &governed {
        // The steady rotor speed at a fixed collective scales as sqrt(rho_0 / rho).
        let expect = set_rpm * (RHO_0 / r[rho]).sqrt();
        assert!(
            (r[rpm] - expect).abs() < 15.0,
            "t {} s: {} rpm vs scheduled {expect} rpm",
            r[t],
            r[rpm]
        );
        lo = lo.min(r[cmd]);
        hi = hi.max(r[cmd]);
    }
    // No limit cycle: the collective never reaches either governor stop and
    // stays within a few tenths of a degree (tachometer quantisation).
    assert!(
        lo > gov_min && hi < gov_max && hi - lo < 0.5,
        "collective {lo}..{hi} deg, stops {gov_min}..{gov_max}"
    );
    // Its mean is the FSW map's collective for the set point, and the descent
    // at the bottom is the map's 10.5 m/s (sea level, -0.7 deg).
    let last = governed.last().unwrap();
    assert!(
        (9.9..11.2).contains(&last[vd]),
        "descent {} m/s at {} m",
        last[vd],
        last[h]
    );
    let v_td = number(&summary, "touchdown_vertical_speed_mps");
    assert!(v_td <= 3.0, "touchdown {v_td} m/s");
}

#[test]
fn in_a_crosswind_the_flapping_hub_keeps_the_vehicle_upright_and_it_lands_softly() {
    let out = run_baseline_with("recovery-crosswind", |t| {
        set_scenario_key(&t, "environment", "wind_ned_mps", Some("[0.0, 5.0, 0.0]"))
    });
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"], "landed", "{summary}");
    let (header, rows) = tests::read_telemetry(&out);
    let col = |name| tests::column(&header, name);
    let (t, roll, pitch) = (col("t_s"), col("roll_deg"), col("pitch_deg"));
    // After the deployment transient the shaft stays within 10 deg of vertical
    // (a rigid hub tumbles in this wind within seconds).
    let worst = rows
        .iter()
        .filter(|r| r[t] > 20.0)
        .map(|r| {
            let (a, b) = (r[roll].to_radians(), r[pitch].to_radians());
            (a.cos() * b.cos()).acos().to_degrees()
        })
        .fold(0.0f64, f64::max);
    assert!(worst < 10.0, "tilt up to {worst} deg");
    let v_td = number(&summary, "touchdown_vertical_speed_mps");
    assert!(v_td <= 3.0, "touchdown {v_td} m/s");
}
