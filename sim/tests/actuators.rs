//! The plant's actuators: the collective servo (lag, rate limit, hard stops),
//! the deploy release latch (delay in whole steps, irreversible), and the
//! `[actuators]` scenario section.

#[path = "closed_loop_common.rs"]
mod common;

use common::*;
use sim::actuators::{CollectiveServo, ServoParams};
use sim::scenario::parse_scenario;
use std::path::Path;

const DT_S: f64 = 0.001;

fn servo(time_constant_s: f64, rate_limit_deg_s: f64, stops_deg: f64) -> CollectiveServo {
    let params = ServoParams {
        min_rad: (-stops_deg).to_radians(),
        max_rad: stops_deg.to_radians(),
        rate_limit_radps: rate_limit_deg_s.to_radians(),
        time_constant_s,
    };
    CollectiveServo::new(params, DT_S, 0.0).expect("valid servo")
}

#[test]
fn servo_step_response_covers_63_percent_in_one_time_constant() {
    let mut s = servo(0.05, f64::INFINITY, 20.0);
    let step_rad = 10f64.to_radians();
    s.command(step_rad).unwrap();
    let positions: Vec<f64> = (0..200).map(|_| s.step()).collect();
    // After n steps of dt the discrete lag has covered 1 - exp(-n dt / tau).
    let at_tau = positions[49] / step_rad;
    assert!((at_tau - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{at_tau}");
    assert!(positions[48] / step_rad < 0.63 && at_tau > 0.632);
    let at_3tau = positions[149] / step_rad;
    assert!((at_3tau - (1.0 - (-3.0f64).exp())).abs() < 1e-12);
    assert!(positions.windows(2).all(|w| w[1] > w[0] && w[1] < step_rad));
}

#[test]
fn servo_rate_limit_gives_a_straight_ramp_of_the_limit_slope() {
    let mut s = servo(0.0, 60.0, 20.0);
    let target_rad = 10f64.to_radians();
    s.command(target_rad).unwrap();
    let positions: Vec<f64> = (0..200).map(|_| s.step()).collect();
    let per_step_rad = 60f64.to_radians() * DT_S;
    // 10 deg at 60 deg/s: 166 full steps of 0.06 deg, then the remainder.
    for (k, p) in positions.iter().take(166).enumerate() {
        assert!(
            (p - per_step_rad * (k + 1) as f64).abs() < 1e-12,
            "step {k}"
        );
    }
    assert_eq!(positions[166], target_rad);
    assert!(positions[166..].iter().all(|&p| p == target_rad));
    // And back down at the same slope.
    s.command(0.0).unwrap();
    let first_down = s.step();
    assert!((target_rad - first_down - per_step_rad).abs() < 1e-12);
}

#[test]
fn servo_hard_stops_hold_the_position_whatever_the_command() {
    let mut s = servo(0.0, f64::INFINITY, 5.0);
    s.command(10f64.to_radians()).unwrap();
    assert_eq!(s.step(), 5f64.to_radians());
    assert!(s.at_stop());
    assert_eq!(
        s.command_rad(),
        10f64.to_radians(),
        "the command is not clamped"
    );
    s.command((-12f64).to_radians()).unwrap();
    assert_eq!(s.step(), (-5f64).to_radians());
    s.command(1f64.to_radians()).unwrap();
    assert_eq!(s.step(), 1f64.to_radians());
    assert!(!s.at_stop());
}

/// The shared test scenario, short, with `extra` appended.
fn scenario_text(t_end_s: f64, extra: &str) -> String {
    edit(SCENARIO, "t_end_s = 60.0", &format!("t_end_s = {t_end_s}")) + extra
}

/// An FSW that requests deployment only in the frames whose sim time lies in
/// `from_ns..until_ns` (a later deploy = 0 must change nothing) and holds
/// `collective_deg` after `collective_from_ns`.
fn deploy_pulse(
    from_ns: u64,
    until_ns: u64,
    collective_from_ns: u64,
    collective_deg: f64,
) -> Behaviour {
    Box::new(move |frame, hs| {
        let t = frame.sim_time_ns;
        let deploy = (from_ns..until_ns).contains(&t);
        let collective_rad = if t >= collective_from_ns {
            collective_deg.to_radians()
        } else {
            hs.collective_hold_rad
        };
        Reply::Commands(vec![command(frame, collective_rad, deploy, 1)])
    })
}

#[test]
fn the_latch_releases_a_whole_number_of_steps_after_the_command_takes_effect() {
    // 37.5 ms on a 1 ms step rounds up to 38 steps.
    let text = scenario_text(0.6, "\n[actuators.deploy]\nlatch_delay_s = 0.0375\n");
    let (result, dir) =
        TestRun::new(&text, "latch").run(deploy_pulse(200_000_000, 1_000_000_000, u64::MAX, 0.0));
    let summary = result.expect("run");
    // Frame at 0.2 s + actuator latency 2 ms: the latch fires at 0.202 s.
    assert_eq!(summary.deploy_commanded_time_s, Some(0.202));
    assert_eq!(summary.deploy_time_s, Some(0.24));
    let events = events(&dir);
    let find = |name: &str| {
        let hits: Vec<_> = events.iter().filter(|e| e.1 == name).collect();
        assert_eq!(hits.len(), 1, "one {name} event: {events:?}");
        hits[0].0
    };
    assert_eq!(find("deploy_commanded"), 0.202);
    assert_eq!(find("deploy"), 0.24);
    let (header, rows) = telemetry(&dir);
    let (t, fraction) = (column(&header, "t_s"), column(&header, "deploy_fraction"));
    let first_open = rows.iter().find(|r| r[fraction] > 0.0).expect("opens")[t];
    assert_eq!(
        first_open, 0.241,
        "loads ramp in over the unfold time after the release"
    );
}

#[test]
fn deployment_is_irreversible_a_later_deploy_0_changes_nothing() {
    // One single frame requests deployment; every later one says 0, even
    // during the latch delay.
    let text = scenario_text(1.5, "");
    let (result, dir) = TestRun::new(&text, "irreversible").run(deploy_pulse(
        300_000_000,
        300_000_001,
        u64::MAX,
        0.0,
    ));
    let summary = result.expect("run");
    assert_eq!(summary.deploy_commanded_time_s, Some(0.302));
    assert_eq!(summary.deploy_time_s, Some(0.352));
    let (header, rows) = telemetry(&dir);
    let (t, fraction, cmd) = (
        column(&header, "t_s"),
        column(&header, "deploy_fraction"),
        column(&header, "cmd_deploy"),
    );
    let last = rows.last().unwrap();
    assert_eq!(last[cmd], 0.0, "the FSW no longer asks for deployment");
    assert_eq!(last[fraction], 1.0, "the rotor is fully out all the same");
    // Never folds back: the fraction never decreases.
    assert!(rows.windows(2).all(|w| w[1][fraction] >= w[0][fraction]));
    assert!(
        rows.iter()
            .filter(|r| r[t] > 0.352 + 0.5)
            .all(|r| r[fraction] == 1.0)
    );
    assert_eq!(events(&dir).iter().filter(|e| e.1 == "deploy").count(), 1);
}

#[test]
fn the_physics_uses_the_servo_position_and_telemetry_logs_both() {
    // Default servo (tau 0.05 s, 60 deg/s): a step of the command from -10 to
    // +5 deg at 0.3 s (in force from 0.302 s) is a ramp of 0.06 deg per step.
    let text = scenario_text(0.8, "");
    let (result, dir) =
        TestRun::new(&text, "servo").run(deploy_pulse(u64::MAX, u64::MAX, 300_000_000, 5.0));
    result.expect("run");
    let (header, rows) = telemetry(&dir);
    let (t, position, cmd) = (
        column(&header, "t_s"),
        column(&header, "collective_deg"),
        column(&header, "cmd_collective_deg"),
    );
    let at = |t_s: f64| {
        rows.iter()
            .find(|r| (r[t] - t_s).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no row at {t_s}"))
    };
    assert!((at(0.301)[position] + 10.0).abs() < 1e-9);
    assert!(
        (at(0.301)[cmd] - 5.0).abs() < 1e-9,
        "the command is logged as received"
    );
    // Row at 0.302 + m ms: m + 1 servo steps of 0.06 deg (rate limited).
    for m in [0u32, 10, 100] {
        let expected = -10.0 + 0.06 * f64::from(m + 1);
        let got = at(0.302 + f64::from(m) * 0.001)[position];
        assert!(
            (got - expected).abs() < 1e-9,
            "m = {m}: {got} vs {expected}"
        );
    }
    let end = rows.last().unwrap();
    // The ramp ends 3 deg short (where the lag alone is slower), then the lag closes in.
    assert!((end[position] - 5.0).abs() < 0.02, "{}", end[position]);
    assert!(rows.iter().all(|r| r[position] <= 5.0 + 1e-12));
}

#[test]
fn the_open_loop_keeps_its_fixed_collective() {
    let text = scenario_text(
        1.5,
        "\n[actuators.collective]\ntime_constant_s = 1.0\nrate_limit_deg_s = 1.0\n",
    );
    let (summary, dir) = open_loop(&text, "open-fixed");
    assert_eq!(summary.deploy_commanded_time_s, None);
    assert_eq!(
        summary.deploy_time_s,
        Some(1.0),
        "the [deployment] trigger is the release"
    );
    assert_eq!(summary.time_in_mode_s, None);
    let (header, rows) = telemetry(&dir);
    let position = column(&header, "collective_deg");
    assert!(rows.iter().all(|r| (r[position] + 10.0).abs() < 1e-12));
}

fn parse(extra: &str) -> Result<sim::scenario::Scenario, sim::scenario::ScenarioError> {
    parse_scenario(&scenario_text(1.0, extra), Path::new("act.toml"))
}

#[test]
fn actuator_defaults_and_values_are_converted() {
    let sc = parse("").unwrap();
    let a = sc.actuators;
    assert_eq!(a.deploy.latch_delay_s, 0.05);
    assert_eq!(a.collective.time_constant_s, 0.05);
    assert!((a.collective.rate_limit_radps - 60f64.to_radians()).abs() < 1e-15);
    assert_eq!(
        (a.collective.min_rad, a.collective.max_rad),
        (sc.fsw.collective_min_rad, sc.fsw.collective_max_rad)
    );
    let sc = parse(
        "\n[actuators.deploy]\nlatch_delay_s = 0.0\n[actuators.collective]\nmin_deg = -12.0\n\
         max_deg = 8.0\nrate_limit_deg_s = inf\ntime_constant_s = 0.0\n",
    )
    .unwrap();
    let c = sc.actuators.collective;
    assert_eq!(sc.actuators.deploy.latch_delay_s, 0.0);
    assert_eq!(c.rate_limit_radps, f64::INFINITY);
    assert!((c.min_rad - (-12f64).to_radians()).abs() < 1e-15);
    assert!((c.max_rad - 8f64.to_radians()).abs() < 1e-15);
}

#[test]
fn bad_actuator_values_name_the_file_the_key_and_the_allowed_range() {
    let cases = [
        (
            "[actuators.deploy]\nlatch_delay_s = -0.1",
            "actuators.deploy.latch_delay_s",
            "0 <= x <= 10 s",
        ),
        (
            "[actuators.deploy]\nlatch_delay_s = nan",
            "actuators.deploy.latch_delay_s",
            "0 <= x <= 10 s",
        ),
        (
            "[actuators.collective]\ntime_constant_s = 11.0",
            "actuators.collective.time_constant_s",
            "0 <= x <= 10 s",
        ),
        (
            "[actuators.collective]\nrate_limit_deg_s = 0.0",
            "actuators.collective.rate_limit_deg_s",
            "0 < x deg/s",
        ),
        (
            "[actuators.collective]\nrate_limit_deg_s = -inf",
            "actuators.collective.rate_limit_deg_s",
            "0 < x",
        ),
        (
            "[actuators.collective]\nmin_deg = -50.0",
            "actuators.collective.min_deg",
            "-45 <= x <= 45 deg",
        ),
        (
            "[actuators.collective]\nmin_deg = 3.0\nmax_deg = 3.0",
            "actuators.collective.max_deg",
            "3 < x <= 45",
        ),
        (
            "[actuators.collective]\nmin_deg = -5.0\nmax_deg = 5.0",
            "rotor.collective_deg",
            "actuators.collective.min_deg = -5",
        ),
        (
            "[actuators.collective]\nlag_s = 0.1",
            "actuators.collective.lag_s",
            "unknown field",
        ),
        (
            "[actuators.servo]\ntime_constant_s = 0.1",
            "actuators.servo",
            "unknown field",
        ),
    ];
    for (extra, key, needle) in cases {
        let err = parse(&format!("\n{extra}\n")).expect_err(extra);
        let message = err.to_string();
        assert_eq!(err.key, key, "{message}");
        assert!(message.contains("act.toml"), "{message}");
        assert!(message.contains(needle), "{extra}: {message}");
    }
}
