//! The controller: from the sequencer mode and the sensors to the actuator demands.
//!
//! - ARMED, DEPLOY, SPIN_UP: `collective_hold_rad` (the rotor's fastest
//!   spin-up pitch).
//! - AUTOROTATION: [`RotorSpeedGovernor`], a PI on the rotor speed error
//!   around the steady map's collective, with a density-scheduled set point
//!   and scheduled gains ([`crate::rotor_map`], docs/fsw.md), inside the
//!   governor range `[governor_min_rad, governor_max_rad]` of the tuning.
//!   [`PREFLARE_LEAD_S`] before the flare: the hold collective again, open
//!   loop, to spin the rotor up for it ([`crate::flare`]); stopped for good
//!   (governed again) when the roll-pitch rate exceeds
//!   [`PREFLARE_MAX_BODY_RATE_RADPS`].
//! - SAFE (no tachometer): the governor's last feed-forward plus
//!   integrator, the collective of steady autorotation for this vehicle; the
//!   pre-flare spin-up as in AUTOROTATION; the flare then flies on the
//!   rotor speed estimated from the map ([`crate::rotor_speed`]).
//! - FLARE: the required deceleration of [`crate::flare`] through the thrust
//!   model, capped by an underspeed guard when the rotor slows towards
//!   `rotor_speed_min_radps`: at most `flare - k (w_g - w)` for
//!   `w < w_g = w_min + 0.25 (w_set - w_min)`, with `k` such that the cap is
//!   `hold` at `w = w_min` (the rotor stops giving up energy at its limit).
//! - TOUCHDOWN: the tuning's flat pitch.
//!
//! Every command lies inside `[collective_min_rad, collective_max_rad]`
//! (saturation of a computed demand; every parameter was checked to lie inside).

use crate::baro::G0_MPS2;
use crate::estimator::Estimate;
use crate::flare::{
    self, FLARE_DECELERATION_MPS2, FLARE_MAX_HEIGHT_M, FLARE_MIN_THRUST_FRACTION, FlareProfile,
    PREFLARE_LEAD_S, PREFLARE_MAX_BODY_RATE_RADPS, PREFLARE_MAX_TILT_CHANGE_RAD,
    PREFLARE_SPEED_FACTOR,
};
use crate::params::{FswParameters, Tuning};
use crate::rotor_map;
use crate::sequencer::Mode;
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE};

/// Time constant of the flare's trim on the measured acceleration, s (four
/// servo time constants).
pub const FLARE_TRIM_TIME_CONSTANT_S: f64 = 0.2;
/// The flare's trim stays within this of the thrust model's collective, rad (6 deg).
pub const FLARE_TRIM_LIMIT_RAD: f64 = 6.0 * std::f64::consts::PI / 180.0;

/// Fraction of the way from the underspeed limit to the set point where the
/// flare's underspeed guard starts lowering the collective.
pub const FLARE_GUARD_FRACTION: f64 = 0.25;

/// The actuator demands of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Collective pitch command, rad.
    pub collective_cmd_rad: f64,
    /// `DEPLOY_REQUEST_NONE` or `DEPLOY_REQUEST_DEPLOY`.
    pub deploy_request: u8,
    /// Rotor speed set point, rad/s.
    pub rotor_speed_setpoint_radps: f64,
    /// Integral term of the rotor speed governor as collective pitch, rad.
    pub integrator_rad: f64,
    /// The vertical acceleration (up) this command should give, m/s^2: 0 in
    /// AUTOROTATION and SAFE (steady descent), the thrust model's at the
    /// commanded collective in the flare, None where the FSW has no model
    /// (free fall, spin-up, on the ground). The estimator's input when the
    /// IMU is out.
    pub expected_accel_up_mps2: Option<f64>,
}

/// Gains and limits of the [`RotorSpeedGovernor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GovernorConfig {
    /// Set point at sea-level density, rad/s (scheduled as `sqrt(rho_0 / rho)`).
    pub setpoint_radps: f64,
    /// Proportional gain at sea level at the feed-forward collective, rad per rad/s.
    pub kp_rad_per_radps: f64,
    /// Integral gain at sea level at the feed-forward collective, rad per (rad/s * s).
    pub ki_rad_per_rad: f64,
    /// Lowest command, rad.
    pub min_rad: f64,
    /// Highest command, rad.
    pub max_rad: f64,
}

/// Largest factor by which the gain schedule scales the reference gains
/// (either way): the map's slope ratio stays bounded off its table.
pub const GAIN_SCHEDULE_LIMIT: f64 = 4.0;

/// PI rotor-speed governor on the FSW's steady-autorotation map
/// ([`crate::rotor_map`]):
///
/// - set point `w_set = w_0 sqrt(rho_0 / rho)`: the same point of the map at
///   every height (the steady rotor speed at a fixed collective scales so);
/// - feed-forward `u_ff`: the map's collective for `w_0` (in the governor range);
/// - gains scheduled on density and operating point:
///   `k = k_ref (dw/dtheta)(u_ff) / ((dw/dtheta)(u) sqrt(rho_0 / rho))`,
///   so the loop gain `k dw/dtheta` stays that of the reference point;
/// - anti-windup: the integrator is frozen while the output is saturated and
///   the error pushes further into the saturation, and it never leaves
///   `[min - u_ff, max - u_ff]`.
#[derive(Debug, Clone)]
pub struct RotorSpeedGovernor {
    config: GovernorConfig,
    feed_forward_rad: f64,
    integrator_rad: f64,
    last_output_rad: f64,
    setpoint_radps: f64,
}

impl RotorSpeedGovernor {
    /// A governor with a zero integrator.
    pub fn new(config: GovernorConfig) -> Self {
        let feed_forward_rad = rotor_map::collective_for_sea_level_speed_rad(config.setpoint_radps)
            .clamp(config.min_rad, config.max_rad);
        Self {
            config,
            feed_forward_rad,
            integrator_rad: 0.0,
            last_output_rad: feed_forward_rad,
            setpoint_radps: config.setpoint_radps,
        }
    }

    /// Integral term, rad.
    pub fn integrator_rad(&self) -> f64 {
        self.integrator_rad
    }

    /// Feed-forward collective from the steady map, rad.
    pub fn feed_forward_rad(&self) -> f64 {
        self.feed_forward_rad
    }

    /// The set point of the last update (density-scheduled), rad/s.
    pub fn setpoint_radps(&self) -> f64 {
        self.setpoint_radps
    }

    /// The collective held without a rotor speed reading: feed-forward plus integrator, rad.
    pub fn hold_rad(&self) -> f64 {
        (self.feed_forward_rad + self.integrator_rad)
            .clamp(self.config.min_rad, self.config.max_rad)
    }

    /// Gain-schedule factor at density `density_kgpm3` (None: sea level) and
    /// the current operating collective.
    fn schedule(&self, speed_factor: f64) -> f64 {
        let reference = rotor_map::speed_slope_radps_per_rad(self.feed_forward_rad);
        let here = rotor_map::speed_slope_radps_per_rad(self.last_output_rad);
        let ratio = (reference / here).clamp(1.0 / GAIN_SCHEDULE_LIMIT, GAIN_SCHEDULE_LIMIT);
        ratio / speed_factor
    }

    /// One update on the measured rotor speed (rad/s) after `dt_s` at
    /// `density_kgpm3` (None: sea-level density assumed); the collective, rad.
    pub fn update(&mut self, rotor_speed_radps: f64, dt_s: f64, density_kgpm3: Option<f64>) -> f64 {
        let c = self.config;
        let speed_factor = density_kgpm3
            .filter(|rho| rho.is_finite() && *rho > 0.0)
            .map_or(1.0, rotor_map::density_speed_factor);
        self.setpoint_radps = c.setpoint_radps * speed_factor;
        let gain = self.schedule(speed_factor);
        let kp = c.kp_rad_per_radps * gain;
        let ki = c.ki_rad_per_rad * gain;
        let ff = self.feed_forward_rad;
        let error_radps = rotor_speed_radps - self.setpoint_radps;
        let unsaturated = ff + kp * error_radps + self.integrator_rad;
        let pushing_high = unsaturated >= c.max_rad && error_radps > 0.0;
        let pushing_low = unsaturated <= c.min_rad && error_radps < 0.0;
        if !(pushing_high || pushing_low) && dt_s > 0.0 {
            self.integrator_rad = (self.integrator_rad + ki * error_radps * dt_s)
                .clamp(c.min_rad - ff, c.max_rad - ff);
        }
        let output = (ff + kp * error_radps + self.integrator_rad).clamp(c.min_rad, c.max_rad);
        self.last_output_rad = output;
        output
    }
}

/// The flare profile of validated `params`: reference speed the pre-flare set point.
pub fn flare_profile(params: &FswParameters) -> FlareProfile {
    FlareProfile {
        reference_speed_radps: params.rotor_speed_setpoint_radps * PREFLARE_SPEED_FACTOR,
        min_speed_radps: params.rotor_speed_min_radps,
    }
}

/// The mode-scheduled controller.
#[derive(Debug, Clone)]
pub struct Controller {
    hold_rad: f64,
    /// Collective of the pre-flare spin-up, rad (the hold collective: the
    /// rotor's fastest spin-up).
    preflare_rad: f64,
    governor_min_rad: f64,
    /// Body rates (p, q, r) of the last frame, rad/s (zero without an IMU).
    body_rates_radps: [f64; 3],
    /// Roll and pitch change since the pre-flare spin-up began, from the
    /// gyro (small-angle Euler rates), rad.
    preflare_tilt_rad: [f64; 2],
    /// IMU specific force along body z of the last frame, m/s^2 (None without an IMU).
    specific_force_z_mps2: Option<f64>,
    /// The flare's collective trim from the measured acceleration, rad.
    flare_trim_rad: f64,
    /// The pre-flare spin-up was stopped (the vehicle started to tilt): governed to the flare.
    preflare_aborted: bool,
    flare_rad: f64,
    touchdown_rad: f64,
    min_rad: f64,
    max_rad: f64,
    speed_min_radps: f64,
    flare_guard_radps: f64,
    governor: RotorSpeedGovernor,
    last_time_ns: Option<u64>,
}

impl Controller {
    /// A controller for validated `params` and `tuning`.
    pub fn new(params: &FswParameters, tuning: &Tuning) -> Self {
        let w_min = params.rotor_speed_min_radps;
        let w_set = params.rotor_speed_setpoint_radps;
        Self {
            hold_rad: params.collective_hold_rad,
            preflare_rad: params.collective_hold_rad,
            governor_min_rad: tuning.governor_min_rad,
            body_rates_radps: [0.0; 3],
            preflare_tilt_rad: [0.0; 2],
            specific_force_z_mps2: None,
            flare_trim_rad: 0.0,
            preflare_aborted: false,
            flare_rad: params.flare_collective_rad,
            touchdown_rad: tuning.touchdown_collective_rad,
            min_rad: params.collective_min_rad,
            max_rad: params.collective_max_rad,
            speed_min_radps: w_min,
            flare_guard_radps: w_min + FLARE_GUARD_FRACTION * (w_set - w_min),
            governor: RotorSpeedGovernor::new(GovernorConfig {
                setpoint_radps: w_set,
                kp_rad_per_radps: tuning.rpm_kp_rad_per_radps,
                ki_rad_per_rad: tuning.rpm_ki_rad_per_rad,
                min_rad: tuning.governor_min_rad,
                max_rad: tuning.governor_max_rad,
            }),
            last_time_ns: None,
        }
    }

    /// Notes the frame's body rates (p, q, r), rad/s, when the IMU is valid:
    /// the pre-flare spin-up stops for good when the roll-pitch rate exceeds
    /// [`PREFLARE_MAX_BODY_RATE_RADPS`] or the tilt it integrates to since
    /// the spin-up began exceeds [`PREFLARE_MAX_TILT_CHANGE_RAD`].
    pub fn note_body_rates(&mut self, rates_radps: Option<[f64; 3]>) {
        self.body_rates_radps = rates_radps
            .filter(|r| r.iter().all(|x| x.is_finite()))
            .unwrap_or([0.0; 3]);
    }

    /// Notes the frame's IMU specific force along body z (FRD), m/s^2, when
    /// valid: the flare trims its thrust model on the measured acceleration.
    pub fn note_specific_force_z(&mut self, f_z_mps2: Option<f64>) {
        self.specific_force_z_mps2 = f_z_mps2.filter(|f| f.is_finite());
    }

    /// The flare's collective trim from the measured acceleration, rad.
    pub fn flare_trim_rad(&self) -> f64 {
        self.flare_trim_rad
    }

    /// Roll and pitch change since the pre-flare spin-up began, rad.
    pub fn preflare_tilt_rad(&self) -> [f64; 2] {
        self.preflare_tilt_rad
    }

    /// True once the pre-flare spin-up was stopped by a tilting vehicle.
    pub fn preflare_aborted(&self) -> bool {
        self.preflare_aborted
    }

    /// The demands for one frame at `sim_time_ns` in `mode`; `rotor_speed_radps`
    /// when the tachometer is valid; `estimate` the estimator's output.
    pub fn command(
        &mut self,
        sim_time_ns: u64,
        mode: Mode,
        rotor_speed_radps: Option<f64>,
        estimate: &Estimate,
    ) -> ControlOutput {
        let density_kgpm3 = estimate.density_kgpm3;
        let preflare = estimate.initialized
            && estimate.height_above_ground_m < FLARE_MAX_HEIGHT_M
            && flare::time_to_flare_s(
                estimate.height_above_ground_m,
                -estimate.vertical_speed_up_mps,
                FLARE_DECELERATION_MPS2,
            )
            .is_some_and(|t_s| t_s < PREFLARE_LEAD_S);
        let dt_s = self
            .last_time_ns
            .map_or(0.0, |t| sim_time_ns.saturating_sub(t) as f64 * 1e-9);
        self.last_time_ns = Some(sim_time_ns);
        if preflare && matches!(mode, Mode::Autorotation | Mode::Safe) && !self.preflare_aborted {
            let [p, q, r] = self.body_rates_radps;
            let [roll, pitch] = self.preflare_tilt_rad;
            // Small-angle Euler rates: the body's yaw turns a tilt between axes.
            self.preflare_tilt_rad = [roll + (p + r * pitch) * dt_s, pitch + (q - r * roll) * dt_s];
            let tilt_rad = self.preflare_tilt_rad[0].hypot(self.preflare_tilt_rad[1]);
            if p.hypot(q) > PREFLARE_MAX_BODY_RATE_RADPS || tilt_rad > PREFLARE_MAX_TILT_CHANGE_RAD
            {
                self.preflare_aborted = true;
            }
        }
        let preflare = preflare && !self.preflare_aborted;
        let collective_cmd_rad = match (mode, rotor_speed_radps) {
            (Mode::Armed | Mode::Deploy | Mode::SpinUp, _) => self.hold_rad,
            (Mode::Safe, _) if preflare => self.preflare_rad,
            (Mode::Safe, _) => self.governor.hold_rad(),
            (Mode::Autorotation, _) if preflare => self.preflare_rad,
            // A stopped spin-up holds the steady map's collective: governing
            // the faster rotor back to its set point would brake the descent
            // with the flare's energy.
            (Mode::Autorotation, _) if self.preflare_aborted => self.governor.hold_rad(),
            (Mode::Autorotation, Some(w)) => self.governor.update(w, dt_s, density_kgpm3),
            (Mode::Autorotation, None) => self.governor.hold_rad(),
            (Mode::Flare, w) => self.flare_command_rad(w, estimate, dt_s),
            (Mode::Touchdown, _) => self.touchdown_rad,
        };
        let collective_cmd_rad = collective_cmd_rad.clamp(self.min_rad, self.max_rad);
        let expected_accel_up_mps2 = match (mode, rotor_speed_radps) {
            (Mode::Autorotation | Mode::Safe, _) => Some(0.0),
            (Mode::Flare, Some(w)) if w > 0.0 => {
                let rho = density_kgpm3.unwrap_or(rotor_map::SEA_LEVEL_DENSITY_KGPM3);
                let thrust_n = rotor_map::flare_thrust_n(collective_cmd_rad, w, rho);
                Some(thrust_n / rotor_map::NOMINAL_MASS_KG - G0_MPS2)
            }
            _ => None,
        };
        ControlOutput {
            collective_cmd_rad,
            deploy_request: if mode.requests_deploy() {
                DEPLOY_REQUEST_DEPLOY
            } else {
                DEPLOY_REQUEST_NONE
            },
            rotor_speed_setpoint_radps: self.governor.setpoint_radps(),
            integrator_rad: self.governor.integrator_rad(),
            expected_accel_up_mps2,
        }
    }

    /// The flare's collective: profile tracking ([`crate::flare`]) capped by
    /// the underspeed guard, rad.
    fn flare_command_rad(
        &mut self,
        rotor_speed_radps: Option<f64>,
        estimate: &Estimate,
        dt_s: f64,
    ) -> f64 {
        let descent_mps = -estimate.vertical_speed_up_mps;
        let required_mps2 =
            flare::required_deceleration_mps2(estimate.height_above_ground_m, descent_mps);
        let tracking = match rotor_speed_radps.filter(|w| *w > 0.0) {
            Some(w) => {
                let accel_mps2 = required_mps2.max(-FLARE_MIN_THRUST_FRACTION * G0_MPS2);
                let thrust_n = rotor_map::NOMINAL_MASS_KG * (G0_MPS2 + accel_mps2);
                let rho = estimate
                    .density_kgpm3
                    .unwrap_or(rotor_map::SEA_LEVEL_DENSITY_KGPM3);
                // Trim on the measured thrust acceleration (-f_z - g): the
                // model's error (camber, the descent's inflow at low pitch)
                // is integrated out over FLARE_TRIM_TIME_CONSTANT_S.
                if let Some(f_z) = self.specific_force_z_mps2 {
                    let measured_mps2 = -f_z - G0_MPS2;
                    let per_rad =
                        rotor_map::flare_thrust_n(1.0, w, rho) / rotor_map::NOMINAL_MASS_KG;
                    self.flare_trim_rad = (self.flare_trim_rad
                        + (accel_mps2 - measured_mps2) / per_rad * dt_s
                            / FLARE_TRIM_TIME_CONSTANT_S)
                        .clamp(-FLARE_TRIM_LIMIT_RAD, FLARE_TRIM_LIMIT_RAD);
                }
                rotor_map::flare_collective_for_thrust_rad(thrust_n, w, rho) + self.flare_trim_rad
            }
            None => self.flare_rad,
        };
        let tracking = tracking.clamp(self.governor_min_rad, self.max_rad);
        tracking.min(self.underspeed_cap_rad(rotor_speed_radps))
    }

    /// The underspeed guard's highest flare collective, rad: the flare
    /// collective down to the hold collective as the rotor slows from the
    /// guard speed to its limit, lower still below it.
    fn underspeed_cap_rad(&self, rotor_speed_radps: Option<f64>) -> f64 {
        let Some(w) = rotor_speed_radps else {
            return self.max_rad;
        };
        let span_radps = self.flare_guard_radps - self.speed_min_radps;
        if w >= self.flare_guard_radps || span_radps <= 0.0 {
            return self.max_rad;
        }
        let gain = (self.flare_rad - self.hold_rad).max(0.0) / span_radps;
        self.flare_rad - gain * (self.flare_guard_radps - w)
    }
}
