//! Every sequencer transition, with its guard, time-out and reason code; no processes.

use fsw::estimator::Estimate;
use fsw::flare::{FLARE_DECELERATION_MPS2, FLARE_TOUCHDOWN_SPEED_MPS, FlareProfile};
use fsw::sequencer::{
    DEGRADED_FLARE_LEAD_S, DEPLOY_Q_MARGIN, DEPLOY_Q_WAIT_S, DEPLOY_TIMEOUT_S, Mode, Sequencer,
    SequencerConfig, SequencerInput, TACH_LOSS_TIMEOUT_S, TOUCHDOWN_SPECIFIC_FORCE_MPS2,
    Transition,
};
use fsw_interface::modes::*;

const S: u64 = 1_000_000_000;
const MS: u64 = 1_000_000;

fn config() -> SequencerConfig {
    SequencerConfig {
        deploy_altitude_m: 500.0,
        deploy_max_dynamic_pressure_pa: 600.0,
        backup_deploy_time_ns: Some(30 * S),
        deploy_timeout_s: DEPLOY_TIMEOUT_S,
        spun_up_speed_radps: 150.0,
        spin_up_timeout_s: 10.0,
        flare_enabled: true,
        flare_time_to_impact_s: 0.5,
        flare_profile: FlareProfile {
            reference_speed_radps: 160.0,
            min_speed_radps: 60.0,
        },
        touchdown_height_m: 0.5,
        rotor_fitted: true,
    }
}

/// A frame with a valid baro at `height_m`, descending at `descent_mps`.
fn input(t_ns: u64, height_m: f64, descent_mps: f64) -> SequencerInput {
    SequencerInput {
        estimate: Estimate {
            sim_time_ns: t_ns,
            height_above_ground_m: height_m,
            vertical_speed_up_mps: -descent_mps,
            dynamic_pressure_pa: 0.5 * 1.2 * descent_mps * descent_mps,
            density_kgpm3: Some(1.2),
            baro_height_m: Some(height_m),
            measured_height_m: Some(height_m),
            altimeter_weight: 1.0,
            accel_bias_mps2: 0.0,
            initialized: true,
        },
        deploy_switch_deployed: false,
        rotor_speed_radps: Some(0.0),
        specific_force_mps2: Some(9.8),
        rotor_speed_estimate_radps: None,
    }
}

fn no_baro(mut i: SequencerInput) -> SequencerInput {
    i.estimate.baro_height_m = None;
    i
}

fn expect(t: Option<Transition>, from: Mode, to: Mode, reason: u32) -> Transition {
    let t = t.unwrap_or_else(|| panic!("expected {from} -> {to}"));
    assert_eq!((t.from, t.to, t.reason_code), (from, to, reason), "{t:?}");
    assert!(!t.reason.is_empty());
    t
}

/// A sequencer driven to `mode` through the nominal path: DEPLOY at 1 s,
/// SPIN_UP at 1.01 s, AUTOROTATION at 1.02 s.
fn sequencer_in(mode: Mode) -> Sequencer {
    let mut seq = Sequencer::new(config());
    if mode == Mode::Armed {
        return seq;
    }
    seq.step(&input(S, 400.0, 20.0));
    if mode == Mode::Deploy {
        return seq;
    }
    let mut i = input(S + 10 * MS, 390.0, 20.0);
    i.deploy_switch_deployed = true;
    seq.step(&i);
    if mode == Mode::SpinUp {
        return seq;
    }
    let mut i = input(S + 20 * MS, 380.0, 20.0);
    i.rotor_speed_radps = Some(160.0);
    seq.step(&i);
    assert_eq!(seq.mode(), mode);
    seq
}

#[test]
fn starts_armed_with_the_start_reason() {
    let seq = Sequencer::new(config());
    assert_eq!((seq.mode(), seq.reason_code()), (Mode::Armed, REASON_START));
    assert!(!seq.deploy_requested());
}

#[test]
fn mode_codes_are_the_shared_ones() {
    for m in Mode::ALL {
        assert_eq!(mode_name(m.code()), Some(m.name()));
        assert_eq!(Mode::from_code(m.code()), Some(m));
    }
    assert_eq!(Mode::from_code(MODE_COAST), None);
}

#[test]
fn armed_waits_above_the_deploy_altitude() {
    let mut seq = Sequencer::new(config());
    assert_eq!(seq.step(&input(S, 500.0, 20.0)), None, "at, not below");
    assert_eq!(seq.mode(), Mode::Armed);
}

#[test]
fn armed_to_deploy_below_the_altitude_and_the_dynamic_pressure_limit() {
    let mut seq = Sequencer::new(config());
    // 40 m/s: q = 960 Pa above the 600 Pa limit: no deploy yet.
    assert_eq!(seq.step(&input(S, 450.0, 40.0)), None);
    let t = seq.step(&input(2 * S, 440.0, 30.0));
    let t = expect(t, Mode::Armed, Mode::Deploy, REASON_DEPLOY_ALTITUDE);
    assert_eq!(t.sim_time_ns, 2 * S);
    assert_eq!(seq.reason_code(), REASON_DEPLOY_ALTITUDE);
    assert!(seq.deploy_requested());
}

#[test]
fn a_dynamic_pressure_that_stays_above_the_limit_delays_the_deploy_by_the_bounded_wait() {
    // In a fall q only grows: the FSW waits DEPLOY_Q_WAIT_S below the deploy
    // altitude, then deploys anyway rather than fall ballistic to the ground.
    assert_eq!(DEPLOY_Q_WAIT_S, 1.0);
    let mut seq = Sequencer::new(config());
    // Above the deploy altitude a high q starts no wait.
    assert_eq!(seq.step(&input(S / 2, 600.0, 40.0)), None);
    // Below it, q = 960 Pa (limit 600): the wait starts at 1 s.
    assert_eq!(seq.step(&input(S, 450.0, 40.0)), None);
    assert_eq!(seq.step(&input(S + 990 * MS, 410.0, 41.0)), None);
    let t = seq.step(&input(2 * S, 409.0, 41.0));
    let t = expect(t, Mode::Armed, Mode::Deploy, REASON_DEPLOY_ALTITUDE);
    assert_eq!(t.sim_time_ns, 2 * S);
    assert!(t.reason.contains("deployed anyway"), "{}", t.reason);
}

#[test]
fn a_growing_dynamic_pressure_deploys_early_above_the_deploy_altitude() {
    // Limit 600 Pa, so the early deploy comes at DEPLOY_Q_MARGIN x 600 = 390 Pa
    // while the fall still accelerates (drag below the weight).
    assert_eq!(DEPLOY_Q_MARGIN, 0.65);
    let accelerating = |mut i: SequencerInput| {
        i.specific_force_mps2 = Some(5.0);
        i
    };
    let mut seq = Sequencer::new(config());
    // q = 0.6 x 25^2 = 375 Pa: below the margin, no deploy above 500 m.
    assert_eq!(seq.step(&accelerating(input(S, 600.0, 25.0))), None);
    // q = 406 Pa: above the margin, deployed at once although 90 m above.
    let t = seq.step(&accelerating(input(2 * S, 590.0, 26.0)));
    let t = expect(t, Mode::Armed, Mode::Deploy, REASON_DEPLOY_ALTITUDE);
    assert!(t.reason.contains("deployed early"), "{}", t.reason);
    // At its terminal speed (drag = weight) q no longer grows: no early deploy.
    let mut seq = Sequencer::new(config());
    assert_eq!(seq.step(&input(S, 590.0, 29.0)), None);
    // Without an IMU the fall is taken as accelerating.
    let mut i = input(S, 590.0, 29.0);
    i.specific_force_mps2 = None;
    expect(
        seq.step(&i),
        Mode::Armed,
        Mode::Deploy,
        REASON_DEPLOY_ALTITUDE,
    );
}

#[test]
fn invalid_baro_waits_for_the_backup_timer_even_with_a_low_coasted_height() {
    let mut seq = Sequencer::new(config());
    assert_eq!(seq.step(&no_baro(input(29 * S, 10.0, 20.0))), None);
    let t = seq.step(&no_baro(input(30 * S, 10.0, 20.0)));
    expect(t, Mode::Armed, Mode::Deploy, REASON_BACKUP_TIMER);
}

#[test]
fn no_backup_timer_no_deploy_without_a_baro() {
    let mut cfg = config();
    cfg.backup_deploy_time_ns = None;
    let mut seq = Sequencer::new(cfg);
    assert_eq!(seq.step(&no_baro(input(100 * S, 10.0, 20.0))), None);
    assert_eq!(seq.mode(), Mode::Armed);
}

#[test]
fn the_deploy_switch_moves_armed_to_deploy() {
    let mut seq = Sequencer::new(config());
    let mut i = input(S, 2_000.0, 20.0);
    i.deploy_switch_deployed = true;
    expect(
        seq.step(&i),
        Mode::Armed,
        Mode::Deploy,
        REASON_DEPLOY_SWITCH,
    );
}

#[test]
fn deploy_to_spin_up_on_the_switch() {
    let mut seq = sequencer_in(Mode::Deploy);
    assert_eq!(seq.step(&input(2 * S, 300.0, 20.0)), None);
    let mut i = input(2 * S + 10 * MS, 300.0, 20.0);
    i.deploy_switch_deployed = true;
    expect(
        seq.step(&i),
        Mode::Deploy,
        Mode::SpinUp,
        REASON_DEPLOY_SWITCH,
    );
}

#[test]
fn deploy_to_spin_up_on_the_time_out_without_a_switch() {
    let mut seq = sequencer_in(Mode::Deploy);
    let entered = S;
    let timeout_ns = (DEPLOY_TIMEOUT_S * 1e9) as u64;
    assert_eq!(
        seq.step(&input(entered + timeout_ns - MS, 300.0, 20.0)),
        None
    );
    let t = seq.step(&input(entered + timeout_ns, 300.0, 20.0));
    expect(t, Mode::Deploy, Mode::SpinUp, REASON_TIMEOUT);
}

#[test]
fn spin_up_to_autorotation_at_the_spin_up_speed() {
    let mut seq = sequencer_in(Mode::SpinUp);
    let mut i = input(2 * S, 300.0, 20.0);
    i.rotor_speed_radps = Some(149.9);
    assert_eq!(seq.step(&i), None);
    i.rotor_speed_radps = Some(150.0);
    expect(
        seq.step(&i),
        Mode::SpinUp,
        Mode::Autorotation,
        REASON_ROTOR_SPUN_UP,
    );
}

#[test]
fn spin_up_to_autorotation_on_its_time_out() {
    let mut seq = sequencer_in(Mode::SpinUp);
    let entered = S + 10 * MS;
    let mut i = input(entered + 10 * S - MS, 300.0, 20.0);
    i.rotor_speed_radps = Some(50.0);
    assert_eq!(seq.step(&i), None);
    i.estimate.sim_time_ns = entered + 10 * S;
    expect(
        seq.step(&i),
        Mode::SpinUp,
        Mode::Autorotation,
        REASON_TIMEOUT,
    );
}

#[test]
fn autorotation_to_flare_below_the_flare_aware_time_to_impact() {
    // The design deceleration the rotor's speed allows brakes 12 m/s to the
    // touchdown target over h_b = (12^2 - v_td^2) / (2 a).
    let a = config().flare_profile.deceleration_mps2(Some(160.0));
    let h_b = (144.0 - FLARE_TOUCHDOWN_SPEED_MPS.powi(2)) / (2.0 * a);
    let mut seq = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, h_b + 12.0 * 0.52, 12.0);
    i.rotor_speed_radps = Some(160.0);
    assert_eq!(seq.step(&i), None, "0.52 s before the braking height");
    i.estimate.height_above_ground_m = h_b + 12.0 * 0.48;
    let t = seq.step(&i);
    expect(t, Mode::Autorotation, Mode::Flare, REASON_TIME_TO_IMPACT);
}

#[test]
fn a_slower_rotor_has_less_thrust_and_flares_higher() {
    let profile = config().flare_profile;
    let (a_fast, a_slow) = (
        profile.deceleration_mps2(Some(160.0)),
        profile.deceleration_mps2(Some(100.0)),
    );
    assert!(a_slow < a_fast, "{a_slow} {a_fast}");
    let h_b = (144.0 - FLARE_TOUCHDOWN_SPEED_MPS.powi(2)) / (2.0 * a_slow);
    let mut fast = sequencer_in(Mode::Autorotation);
    let mut slow = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, h_b + 12.0 * 0.45, 12.0);
    i.rotor_speed_radps = Some(160.0);
    assert_eq!(fast.step(&i), None, "the full-speed rotor waits");
    i.rotor_speed_radps = Some(100.0);
    let t = slow.step(&i);
    expect(t, Mode::Autorotation, Mode::Flare, REASON_TIME_TO_IMPACT);
}

#[test]
fn safe_flares_blind_at_the_design_deceleration() {
    let mut seq = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, 300.0, 12.0);
    i.rotor_speed_radps = None;
    seq.step(&i);
    i.estimate.sim_time_ns = 3 * S + (TACH_LOSS_TIMEOUT_S * 1e9) as u64 + MS;
    seq.step(&i);
    assert_eq!(seq.mode(), Mode::Safe);
    let h_b = (144.0 - FLARE_TOUCHDOWN_SPEED_MPS.powi(2)) / (2.0 * FLARE_DECELERATION_MPS2);
    i.estimate.height_above_ground_m = h_b + 12.0 * 0.45;
    let t = seq.step(&i);
    expect(t, Mode::Safe, Mode::Flare, REASON_TIME_TO_IMPACT);
}

#[test]
fn without_the_altimeter_or_the_imu_the_flare_starts_its_degraded_lead_earlier() {
    // Tach reads 0 rad/s here: the design deceleration at the floor of its range.
    let decel = config().flare_profile.deceleration_mps2(Some(0.0));
    let h_b = (144.0 - FLARE_TOUCHDOWN_SPEED_MPS.powi(2)) / (2.0 * decel);
    let lead = config().flare_time_to_impact_s;
    let at = |extra_s: f64, edit: &dyn Fn(&mut SequencerInput)| {
        let mut seq = sequencer_in(Mode::Autorotation);
        let mut i = input(3 * S, h_b + 12.0 * (lead + extra_s), 12.0);
        edit(&mut i);
        seq.step(&i).map(|t| t.to)
    };
    let nominal = |_: &mut SequencerInput| {};
    let no_altimeter = |i: &mut SequencerInput| i.estimate.altimeter_weight = 0.0;
    let no_imu = |i: &mut SequencerInput| i.specific_force_mps2 = None;
    assert_eq!(at(0.05, &nominal), None);
    assert_eq!(at(-0.05, &nominal), Some(Mode::Flare));
    for degraded in [&no_altimeter as &dyn Fn(&mut SequencerInput), &no_imu] {
        assert_eq!(at(DEGRADED_FLARE_LEAD_S + 0.05, degraded), None);
        assert_eq!(
            at(DEGRADED_FLARE_LEAD_S - 0.05, degraded),
            Some(Mode::Flare)
        );
    }
}

#[test]
fn no_flare_above_its_height_limit_whatever_the_speed() {
    let mut seq = sequencer_in(Mode::SpinUp);
    let mut i = input(2 * S, fsw::flare::FLARE_MAX_HEIGHT_M + 1.0, 40.0);
    i.rotor_speed_radps = Some(10.0);
    assert_eq!(seq.step(&i), None);
}

#[test]
fn flare_disabled_goes_from_autorotation_straight_to_touchdown() {
    let mut cfg = config();
    cfg.flare_enabled = false;
    let mut seq = Sequencer::new(cfg);
    let mut i = input(S, 400.0, 12.0);
    i.deploy_switch_deployed = true;
    seq.step(&i);
    seq.step(&i);
    i.rotor_speed_radps = Some(160.0);
    seq.step(&i);
    assert_eq!(seq.mode(), Mode::Autorotation);
    i.estimate.height_above_ground_m = 1.0;
    assert_eq!(seq.step(&i), None, "no flare");
    i.estimate.height_above_ground_m = 0.2;
    i.estimate.vertical_speed_up_mps = -0.3;
    let t = seq.step(&i);
    expect(
        t,
        Mode::Autorotation,
        Mode::Touchdown,
        REASON_TOUCHDOWN_DETECTED,
    );
}

#[test]
fn flare_to_touchdown_on_height_and_speed_or_on_a_specific_force_spike() {
    let mut seq = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, 3.0, 12.0);
    i.rotor_speed_radps = Some(160.0);
    seq.step(&i);
    assert_eq!(seq.mode(), Mode::Flare);
    // The flare's own thrust (4 g) near the ground is not a touchdown.
    i.estimate.height_above_ground_m = 1.0;
    i.specific_force_mps2 = Some(4.0 * 9.8);
    assert_eq!(seq.step(&i), None);
    i.specific_force_mps2 = Some(TOUCHDOWN_SPECIFIC_FORCE_MPS2 + 1.0);
    let t = seq.step(&i);
    expect(t, Mode::Flare, Mode::Touchdown, REASON_TOUCHDOWN_DETECTED);
    assert_eq!(seq.step(&i), None, "TOUCHDOWN is final");
}

#[test]
fn tach_loss_in_autorotation_goes_safe_after_its_time_out_then_touchdown() {
    let mut seq = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, 300.0, 12.0);
    i.rotor_speed_radps = None;
    assert_eq!(seq.step(&i), None);
    i.estimate.sim_time_ns = 3 * S + (TACH_LOSS_TIMEOUT_S * 1e9) as u64 - MS;
    assert_eq!(seq.step(&i), None);
    i.estimate.sim_time_ns = 3 * S + (TACH_LOSS_TIMEOUT_S * 1e9) as u64;
    expect(
        seq.step(&i),
        Mode::Autorotation,
        Mode::Safe,
        REASON_SENSOR_INVALID,
    );
    assert!(seq.deploy_requested());
    i.estimate.height_above_ground_m = 0.1;
    i.estimate.vertical_speed_up_mps = 0.0;
    expect(
        seq.step(&i),
        Mode::Safe,
        Mode::Touchdown,
        REASON_TOUCHDOWN_DETECTED,
    );
}

#[test]
fn a_tach_dropout_shorter_than_the_time_out_is_flown_through() {
    let mut seq = sequencer_in(Mode::Autorotation);
    let mut i = input(3 * S, 300.0, 12.0);
    i.rotor_speed_radps = None;
    seq.step(&i);
    i.rotor_speed_radps = Some(160.0);
    i.estimate.sim_time_ns += 400 * MS;
    seq.step(&i);
    i.rotor_speed_radps = None;
    i.estimate.sim_time_ns += 400 * MS;
    assert_eq!(seq.step(&i), None);
    assert_eq!(seq.mode(), Mode::Autorotation);
}

#[test]
fn spin_up_can_flare_when_low() {
    let mut seq = sequencer_in(Mode::SpinUp);
    let t = seq.step(&input(2 * S, 4.0, 12.0));
    expect(t, Mode::SpinUp, Mode::Flare, REASON_TIME_TO_IMPACT);
}

#[test]
fn never_deploys_twice_and_never_withdraws_the_request() {
    let mut seq = Sequencer::new(config());
    let mut deploys = 0;
    let mut t_ns = 0;
    // Up and down through the deploy altitude, baro dropping out, switch chattering.
    for k in 0..5_000u64 {
        t_ns += 10 * MS;
        let height_m = 500.0 + 200.0 * ((k as f64) * 0.01).sin();
        let mut i = input(t_ns, height_m, 10.0);
        if k % 7 == 0 {
            i = no_baro(i);
        }
        i.deploy_switch_deployed = k % 13 == 0;
        i.rotor_speed_radps = Some(if k % 2 == 0 { 160.0 } else { 0.0 });
        let was_requested = seq.deploy_requested();
        if let Some(tr) = seq.step(&i) {
            assert_ne!(tr.to, Mode::Armed, "never back to ARMED: {tr:?}");
            if tr.to == Mode::Deploy {
                deploys += 1;
            }
        }
        if was_requested {
            assert!(seq.deploy_requested(), "latched at frame {k}");
        }
    }
    assert_eq!(deploys, 1);
}

#[test]
fn a_tach_invalid_while_stowed_counts_only_from_spin_up() {
    // The real tachometer is invalid until the rotor is out and one counting
    // window has passed: that must not send SPIN_UP straight to SAFE.
    let mut seq = Sequencer::new(config());
    let stowed = |t_ns, h| {
        let mut i = input(t_ns, h, 20.0);
        i.rotor_speed_radps = None;
        i
    };
    assert_eq!(seq.step(&stowed(0, 600.0)), None);
    expect(
        seq.step(&stowed(S, 400.0)),
        Mode::Armed,
        Mode::Deploy,
        REASON_DEPLOY_ALTITUDE,
    );
    let mut i = stowed(S + 10 * MS, 390.0);
    i.deploy_switch_deployed = true;
    expect(
        seq.step(&i),
        Mode::Deploy,
        Mode::SpinUp,
        REASON_DEPLOY_SWITCH,
    );
    let entered_ns = S + 10 * MS;
    i.estimate.sim_time_ns = entered_ns + (TACH_LOSS_TIMEOUT_S * 1e9) as u64 - MS;
    assert_eq!(seq.step(&i), None, "still within the time-out from SPIN_UP");
    i.estimate.sim_time_ns = entered_ns + (TACH_LOSS_TIMEOUT_S * 1e9) as u64;
    expect(
        seq.step(&i),
        Mode::SpinUp,
        Mode::Safe,
        REASON_SENSOR_INVALID,
    );
}
