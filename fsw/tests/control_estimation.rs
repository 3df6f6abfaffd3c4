//! Rotor-speed governor, flare law, estimator on a noisy synthetic descent,
//! and the flare trigger time through the whole flight computer; no processes.

use fsw::FswParameters;
use fsw::baro::{BaroAltimeter, G0_MPS2, Us76};
use fsw::control::{Controller, GovernorConfig, RotorSpeedGovernor};
use fsw::estimator::{Estimate, Estimator, EstimatorInput};
use fsw::flare::{self, FLARE_DECELERATION_MPS2, PREFLARE_LEAD_S};
use fsw::flight::FlightComputer;
use fsw::params::example_plant_handshake;
use fsw::rotor_map;
use fsw::sequencer::Mode;
use fsw_interface::SensorFrame;
use fsw_interface::messages::{
    DEPLOY_SWITCH_DEPLOYED, VALID_ALTIMETER, VALID_BARO, VALID_DEPLOY_SWITCH, VALID_IMU,
    VALID_ROTOR_SPEED,
};

const PERIOD_NS: u64 = 10_000_000;
const DT_S: f64 = 0.01;

/// Deterministic Gaussian noise (xorshift64 + Box-Muller), no dependency.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn gaussian(&mut self, sigma: f64) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

const RPM: f64 = std::f64::consts::PI / 30.0;
/// Governed set point at sea level, rad/s (the baseline's 1100 rpm).
const SETPOINT_RADPS: f64 = 1100.0 * RPM;

fn config() -> GovernorConfig {
    GovernorConfig {
        setpoint_radps: SETPOINT_RADPS,
        kp_rad_per_radps: 0.006f64.to_radians() / RPM,
        ki_rad_per_rad: 0.002f64.to_radians() / RPM,
        min_rad: (-3f64).to_radians(),
        max_rad: (-0.3f64).to_radians(),
    }
}

fn governor() -> RotorSpeedGovernor {
    RotorSpeedGovernor::new(config())
}

#[test]
fn feed_forward_is_the_steady_map_collective_of_the_set_point() {
    let g = governor();
    let ff = g.feed_forward_rad();
    assert!((ff - rotor_map::collective_for_sea_level_speed_rad(SETPOINT_RADPS)).abs() < 1e-15);
    // 1100 rpm lies between the map's 1149 rpm (-1 deg) and 1071 rpm (-0.5 deg).
    let expect_deg = -1.0 + 0.5 * (1149.0 - 1100.0) / (1149.0 - 1071.0);
    assert!(
        (ff.to_degrees() - expect_deg).abs() < 1e-9,
        "{}",
        ff.to_degrees()
    );
}

#[test]
fn governor_raises_collective_on_overspeed_and_lowers_it_on_underspeed() {
    let ff = governor().feed_forward_rad();
    let mut g = governor();
    let over = g.update(SETPOINT_RADPS + 5.0, DT_S, None);
    let mut g = governor();
    let under = g.update(SETPOINT_RADPS - 5.0, DT_S, None);
    assert!(over > ff && under < ff, "{over} {under} {ff}");
}

#[test]
fn set_point_and_gains_follow_the_square_root_density_law() {
    let rho = rotor_map::SEA_LEVEL_DENSITY_KGPM3 / 1.21;
    let factor = 1.1; // sqrt(rho_0 / rho)
    let mut g = governor();
    let at_set = g.update(SETPOINT_RADPS * factor, DT_S, Some(rho));
    assert!((g.setpoint_radps() - SETPOINT_RADPS * factor).abs() < 1e-9);
    assert!(
        (at_set - g.feed_forward_rad()).abs() < 1e-15,
        "no error, no action"
    );
    // The same error in rad/s moves the collective 1/1.1 as much (the map's
    // slope dw/dtheta is 1.1 times steeper there).
    let mut sea = governor();
    let d_sea = sea.update(SETPOINT_RADPS + 2.0, DT_S, None) - sea.feed_forward_rad();
    let mut high = governor();
    let d_high =
        high.update(SETPOINT_RADPS * factor + 2.0, DT_S, Some(rho)) - high.feed_forward_rad();
    assert!((d_high * factor - d_sea).abs() < 1e-12, "{d_high} {d_sea}");
}

#[test]
fn governor_integrator_is_bounded_while_saturated_and_recovers() {
    let c = config();
    let mut g = governor();
    let ff = g.feed_forward_rad();
    // 60 s far below the set point: the output sits at its minimum.
    for _ in 0..6_000 {
        let u = g.update(50.0, DT_S, None);
        assert_eq!(u, c.min_rad);
    }
    let wound = g.integrator_rad();
    assert!(wound >= c.min_rad - ff - 1e-12, "bounded: {wound}");
    // Back at the set point: out of saturation at once (no wound-up integrator
    // to unwind).
    let u = g.update(SETPOINT_RADPS, DT_S, None);
    assert!(u > c.min_rad, "recovers at once: {u}");
    // Overspeed drives it back towards the feed-forward within seconds.
    let mut u = u;
    for _ in 0..500 {
        u = g.update(SETPOINT_RADPS + 2.0, DT_S, None);
    }
    assert!(u > ff, "recovered: {u}, integrator {}", g.integrator_rad());
}

#[test]
fn governor_output_never_leaves_its_range() {
    let c = config();
    let mut g = governor();
    let mut noise = Noise(7);
    for _ in 0..10_000 {
        let u = g.update(SETPOINT_RADPS + noise.gaussian(50.0), DT_S, Some(1.1));
        assert!((c.min_rad..=c.max_rad).contains(&u), "{u}");
    }
}

/// Rotor speed model of the steady map: `w' = (w_eq(u) - w) / tau` with
/// `w_eq(u) = w_map(u) sqrt(rho_0 / rho)` and `tau = I / (-dQ/dw)`, about
/// 0.7 s for this rotor (I = 0.4 kg m^2, dQ/dw ~ -0.57 N m s at 12 m/s);
/// the command acts one frame late through a 50 ms servo lag.
fn closed_loop_collective(
    seconds: f64,
    density: impl Fn(f64) -> f64,
    mass_factor: f64,
) -> Vec<f64> {
    let mut g = governor();
    let (tau_s, servo_s) = (0.7, 0.05);
    let mut w = 0.9 * SETPOINT_RADPS;
    let (mut servo, mut pending) = ((-3f64).to_radians(), (-3f64).to_radians());
    let mut out = Vec::new();
    let steps = (seconds / DT_S) as usize;
    for k in 0..steps {
        let t = k as f64 * DT_S;
        let rho = density(t);
        let u = g.update((w / (10.0 * RPM)).round() * 10.0 * RPM, DT_S, Some(rho));
        let w_eq = rotor_map::sea_level_speed_for_collective_radps(servo)
            * rotor_map::density_speed_factor(rho)
            * mass_factor.sqrt();
        servo += (pending - servo) * DT_S / servo_s;
        pending = u;
        w += (w_eq - w) * DT_S / tau_s;
        out.push(u);
    }
    out
}

#[test]
fn on_the_map_model_the_governor_settles_without_a_limit_cycle() {
    let c = config();
    // Descent from 1500 m to the ground in 130 s: US76 density 1.058 -> 1.225.
    let density = |t: f64| 1.058 + (1.225 - 1.058) * (t / 130.0).min(1.0);
    for mass_factor in [0.9, 1.0, 1.1] {
        let u = closed_loop_collective(130.0, density, mass_factor);
        let settled = &u[2_000..];
        let (lo, hi) = settled
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(
            lo > c.min_rad && hi < c.max_rad,
            "no stop touched: {lo} {hi}"
        );
        // The collective holds still (tach quantisation only) at the map's
        // collective for the weight: heavier needs more pitch.
        assert!(
            (hi - lo).to_degrees() < 0.3,
            "{mass_factor}: {} deg",
            (hi - lo).to_degrees()
        );
        let expect =
            rotor_map::collective_for_sea_level_speed_rad(SETPOINT_RADPS / mass_factor.sqrt());
        let last = *settled.last().unwrap();
        assert!(
            (last - expect).to_degrees().abs() < 0.1,
            "{mass_factor}: {last} vs {expect}"
        );
    }
}

fn params(flare: bool) -> FswParameters {
    let mut hs = example_plant_handshake();
    hs.flare_enabled = u32::from(flare);
    FswParameters::from_handshake(&hs).unwrap()
}

/// An estimate at `height_m` descending at `descent_mps`, sea-level density.
fn estimate_at(height_m: f64, descent_mps: f64) -> Estimate {
    Estimate {
        sim_time_ns: 0,
        height_above_ground_m: height_m,
        vertical_speed_up_mps: -descent_mps,
        dynamic_pressure_pa: 0.0,
        density_kgpm3: Some(rotor_map::SEA_LEVEL_DENSITY_KGPM3),
        baro_height_m: Some(height_m),
        measured_height_m: Some(height_m),
        altimeter_weight: 0.0,
        accel_bias_mps2: 0.0,
        initialized: true,
    }
}

#[test]
fn flare_asks_for_the_deceleration_that_reaches_the_touchdown_speed_at_the_aim_height() {
    let p = params(true);
    let w = 1.5 * p.rotor_speed_setpoint_radps;
    let (h, v) = (4.0, 10.0);
    let mut c = Controller::new(&p, &p.tuning());
    let u = c.command(0, Mode::Flare, Some(w), &estimate_at(h, v));
    // (v^2 - v_td^2) / (2 (h - h_aim)) through T = m_0 (g + a) and T = k w^2 theta.
    let a = (v * v - flare::FLARE_TOUCHDOWN_SPEED_MPS.powi(2))
        / (2.0 * (h - flare::FLARE_AIM_HEIGHT_M));
    let thrust_n = rotor_map::NOMINAL_MASS_KG * (G0_MPS2 + a);
    let expect = rotor_map::flare_collective_for_thrust_rad(thrust_n, w, 1.225);
    assert!(
        (u.collective_cmd_rad - expect).abs() < 1e-12,
        "{u:?} {expect}"
    );
    // The command's expected acceleration is the thrust model's at it.
    assert!(
        (u.expected_accel_up_mps2.unwrap() - a).abs() < 1e-9,
        "{u:?}"
    );
    // Faster at the same height asks for more collective.
    let fast = c.command(PERIOD_NS, Mode::Flare, Some(w), &estimate_at(h, v + 1.0));
    assert!(fast.collective_cmd_rad > u.collective_cmd_rad);
    // Climbing near the aim height: half the weight, no less.
    let slow = c.command(2 * PERIOD_NS, Mode::Flare, Some(w), &estimate_at(0.5, -3.0));
    let half_weight = rotor_map::flare_collective_for_thrust_rad(
        0.5 * rotor_map::NOMINAL_MASS_KG * G0_MPS2,
        w,
        1.225,
    );
    assert!((slow.collective_cmd_rad - half_weight).abs() < 1e-12);
}

#[test]
fn flare_collective_backs_off_towards_the_underspeed_limit() {
    let p = params(true);
    let mut c = Controller::new(&p, &p.tuning());
    let e = estimate_at(2.0, 12.0);
    let at_min = c.command(PERIOD_NS, Mode::Flare, Some(p.rotor_speed_min_radps), &e);
    assert!((at_min.collective_cmd_rad - p.collective_hold_rad).abs() < 1e-12);
    let below = c.command(2 * PERIOD_NS, Mode::Flare, Some(0.0), &e);
    assert_eq!(below.collective_cmd_rad, p.collective_min_rad, "saturates");
    let no_tach = c.command(3 * PERIOD_NS, Mode::Flare, None, &e);
    assert_eq!(no_tach.collective_cmd_rad, p.flare_collective_rad);
    let landed = c.command(4 * PERIOD_NS, Mode::Touchdown, Some(0.0), &e);
    assert_eq!(landed.collective_cmd_rad, 0.0, "flat pitch");
}

#[test]
fn the_preflare_spin_up_starts_its_lead_time_before_the_braking_height() {
    let p = params(true);
    let mut c = Controller::new(&p, &p.tuning());
    let w = p.rotor_speed_setpoint_radps;
    let v = 11.0;
    let h_b = flare::braking_height_m(v, FLARE_DECELERATION_MPS2);
    let early = h_b + v * (PREFLARE_LEAD_S + 0.1);
    let late = h_b + v * (PREFLARE_LEAD_S - 0.1);
    let governed = c.command(0, Mode::Autorotation, Some(w), &estimate_at(early, v));
    let spin_up = c.command(
        PERIOD_NS,
        Mode::Autorotation,
        Some(w),
        &estimate_at(late, v),
    );
    assert_eq!(
        spin_up.collective_cmd_rad, p.collective_hold_rad,
        "the hold collective"
    );
    assert!(
        governed.collective_cmd_rad != p.collective_hold_rad,
        "governed before: {governed:?}"
    );
}

/// RMS and max errors of the estimator over a noisy constant descent.
fn noisy_descent_errors(seed: u64) -> (f64, f64, f64, f64) {
    let atmosphere = Us76::new();
    let altimeter = BaroAltimeter::new(atmosphere.pressure_pa(0.0).unwrap()).unwrap();
    let mut est = Estimator::new(altimeter, 1.5, DT_S).unwrap();
    let mut noise = Noise(seed);
    let (v_mps, h0_m, bias_mps2) = (12.5, 1_000.0, 0.15);
    let (mut sum_h2, mut max_h, mut sum_v2, mut max_v, mut n) = (0.0, 0.0f64, 0.0, 0.0f64, 0.0);
    for k in 0..7_000u64 {
        let t_s = k as f64 * DT_S;
        let h_m = h0_m - v_mps * t_s;
        // Baro: 0.5 m white noise in height (~6 Pa); IMU: 0.05 m/s^2 noise and a bias.
        let p_pa = atmosphere.pressure_pa(h_m + noise.gaussian(0.5)).unwrap();
        let f_z = -G0_MPS2 + bias_mps2 + noise.gaussian(0.05);
        let range = (h_m < 40.0).then(|| h_m + noise.gaussian(0.05));
        let e = est.update(&EstimatorInput {
            sim_time_ns: k * PERIOD_NS,
            baro_pressure_pa: Some(p_pa),
            imu_specific_force_z_mps2: Some(f_z),
            altimeter_range_m: range,
            gnss_velocity_ne_mps: None,
            gnss_height_m: None,
            model_accel_up_mps2: None,
        });
        // Start at rest (v = 0) with truth at 12.5 m/s: judge after the
        // start transient (20 s, ~13 time constants).
        if t_s >= 20.0 {
            let (dh, dv) = (
                e.height_above_ground_m - h_m,
                e.vertical_speed_up_mps + v_mps,
            );
            sum_h2 += dh * dh;
            sum_v2 += dv * dv;
            max_h = max_h.max(dh.abs());
            max_v = max_v.max(dv.abs());
            n += 1.0;
        }
    }
    ((sum_h2 / n).sqrt(), max_h, (sum_v2 / n).sqrt(), max_v)
}

#[test]
fn estimator_error_stays_inside_its_bounds_on_a_noisy_constant_descent() {
    for seed in [1, 2, 3] {
        let (rms_h, max_h, rms_v, max_v) = noisy_descent_errors(seed);
        eprintln!(
            "seed {seed}: height rms {rms_h:.3} max {max_h:.3} m, speed rms {rms_v:.3} max {max_v:.3} m/s"
        );
        // Stated bounds: height RMS 0.3 m, max 1.0 m; speed RMS 0.3 m/s, max 1.0 m/s.
        assert!(
            rms_h < 0.3 && max_h < 1.0,
            "seed {seed}: height {rms_h} / {max_h} m"
        );
        assert!(
            rms_v < 0.3 && max_v < 1.0,
            "seed {seed}: speed {rms_v} / {max_v} m/s"
        );
    }
}

/// A frame of a constant descent at `v_mps` through height `h_m`, rotor deployed at `w`.
fn descent_frame(k: u64, h_m: f64, w_radps: f64) -> SensorFrame {
    let atmosphere = Us76::new();
    SensorFrame {
        sequence: k,
        sim_time_ns: k * PERIOD_NS,
        imu_specific_force_body_mps2: [0.0, 0.0, -G0_MPS2],
        baro_pressure_pa: atmosphere.pressure_pa(h_m).unwrap(),
        rotor_speed_radps: w_radps,
        altimeter_range_m: h_m,
        valid_mask: VALID_BARO
            | VALID_IMU
            | VALID_ROTOR_SPEED
            | VALID_DEPLOY_SWITCH
            | if h_m < 40.0 { VALID_ALTIMETER } else { 0 },
        deploy_switch_state: DEPLOY_SWITCH_DEPLOYED,
        ..SensorFrame::default()
    }
}

/// The frame at which the flight computer enters FLARE on a 12 m/s descent from 300 m.
fn flare_frame(flare: bool) -> Option<(u64, f64)> {
    let p = params(flare);
    let mut fc = FlightComputer::new(&p, DT_S).unwrap();
    let v_mps = 12.0;
    let mut h_m = 300.0;
    // The estimator starts at rest: start the descent at 12 m/s from
    // 600 m so it has converged long before the flare.
    for k in 0..6_000u64 {
        h_m = 600.0 - v_mps * k as f64 * DT_S;
        if h_m < 0.0 {
            break;
        }
        let out = fc.cycle(&descent_frame(k, h_m, p.rotor_speed_setpoint_radps));
        if out.command.fsw_mode == Mode::Flare.code() {
            assert_eq!(
                out.telemetry.mode_reason,
                fsw_interface::modes::REASON_TIME_TO_IMPACT
            );
            return Some((k, h_m));
        }
    }
    let _ = h_m;
    None
}

/// Flare height of a 12 m/s descent with the rotor at the set point, m.
fn expected_flare_height_m(p: &FswParameters) -> f64 {
    let a = fsw::control::flare_profile(p).deceleration_mps2(Some(p.rotor_speed_setpoint_radps));
    flare::braking_height_m(12.0, a) + 12.0 * p.flare_time_to_impact_s
}

#[test]
fn flare_starts_at_the_time_to_impact_threshold_on_a_synthetic_descent() {
    let p = params(true);
    // Expected: the flare-aware time to impact (h - h_b) / 12 m/s first below
    // the threshold, h_b the braking height at the deceleration the rotor's
    // energy allows (here at the governed speed, below the pre-flare one).
    let (k, h_m) = flare_frame(true).expect("flares");
    let h_expect_m = expected_flare_height_m(&p);
    let expected_k = ((600.0 - h_expect_m) / 12.0 / DT_S) as u64;
    assert!(
        k.abs_diff(expected_k) <= 3,
        "flare at frame {k} (h {h_m:.2} m), expected ~{expected_k}"
    );
    assert_eq!(flare_frame(false), None, "flare disabled");
}

#[test]
fn without_a_barometer_the_backup_timer_deploys_and_the_altimeter_still_flares() {
    let mut hs = example_plant_handshake();
    hs.flare_enabled = 1;
    hs.backup_deploy_time_s = 3.0;
    let p = FswParameters::from_handshake(&hs).unwrap();
    let mut fc = FlightComputer::new(&p, DT_S).unwrap();
    let mut modes = Vec::new();
    for k in 0..6_000u64 {
        let h_m = 600.0 - 12.0 * k as f64 * DT_S;
        if h_m < 0.0 {
            break;
        }
        let mut f = descent_frame(k, h_m, p.rotor_speed_setpoint_radps);
        f.valid_mask &= !VALID_BARO;
        f.deploy_switch_state = fsw_interface::messages::DEPLOY_SWITCH_STOWED;
        let out = fc.cycle(&f);
        if let Some(t) = out.transition {
            modes.push((t.to, t.reason_code, k));
        }
    }
    use fsw_interface::modes::{REASON_BACKUP_TIMER, REASON_TIME_TO_IMPACT};
    assert_eq!(
        modes[0],
        (Mode::Deploy, REASON_BACKUP_TIMER, 300),
        "{modes:?}"
    );
    let flare = modes.iter().find(|m| m.0 == Mode::Flare).expect("flares");
    assert_eq!(flare.1, REASON_TIME_TO_IMPACT);
    // The altimeter (valid below 40 m) initialises the height 3.3 s before the
    // ground; the speed, integrated from rest with a perfect IMU, starts off
    // by the whole 12 m/s and converges in ~2 s: the flare comes later than
    // with a baro but well above the ground.
    let h_flare_m = 600.0 - 12.0 * flare.2 as f64 * DT_S;
    let with_baro_m = expected_flare_height_m(&p);
    assert!(
        (0.5 * with_baro_m..=with_baro_m + 0.5).contains(&h_flare_m),
        "flare at {h_flare_m} m: {modes:?}"
    );
}
