//! The controller: from the sequencer mode and the sensors to the actuator demands.
//!
//! - ARMED, DEPLOY, SPIN_UP, SAFE: `collective_hold_rad` (the open-loop
//!   autorotation pitch).
//! - AUTOROTATION: [`RotorSpeedGovernor`], a PI on the rotor speed error
//!   `e = w - w_set` (rad/s; overspeed raises the collective, which loads the
//!   rotor and slows it), `u = hold + kp e + I`, with anti-windup, inside the
//!   governor range `[governor_min_rad, governor_max_rad]` of the tuning. That
//!   range must keep the rotor on the branch of its steady rpm-collective
//!   curve where rpm falls as collective rises (for the baseline rotor about
//!   -8 ..= -2 deg: below the rpm peak near -8 deg the sign flips, and from
//!   about 0 deg the rotor stalls to a stop).
//! - FLARE: `flare_collective_rad`, lowered by an underspeed guard when the
//!   rotor slows towards `rotor_speed_min_radps`: `u = flare - k (w_g - w)` for
//!   `w < w_g = w_min + 0.25 (w_set - w_min)`, with `k` such that `u = hold` at
//!   `w = w_min` (the rotor stops giving up energy before its limit).
//! - TOUCHDOWN: the tuning's flat pitch.
//!
//! Every command lies inside `[collective_min_rad, collective_max_rad]`
//! (saturation of a computed demand; every parameter was checked to lie inside).

use crate::params::{FswParameters, Tuning};
use crate::sequencer::Mode;
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE};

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
}

/// Gains and limits of the [`RotorSpeedGovernor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GovernorConfig {
    /// Set point, rad/s.
    pub setpoint_radps: f64,
    /// Proportional gain, rad per rad/s.
    pub kp_rad_per_radps: f64,
    /// Integral gain, rad per (rad/s * s).
    pub ki_rad_per_rad: f64,
    /// Feed-forward (trim) collective, rad.
    pub trim_rad: f64,
    /// Lowest command, rad.
    pub min_rad: f64,
    /// Highest command, rad.
    pub max_rad: f64,
}

/// PI rotor-speed governor with anti-windup: the integrator is frozen while
/// the output is saturated and the error pushes further into the saturation,
/// and it never leaves `[min - trim, max - trim]`.
#[derive(Debug, Clone)]
pub struct RotorSpeedGovernor {
    config: GovernorConfig,
    integrator_rad: f64,
}

impl RotorSpeedGovernor {
    /// A governor with a zero integrator.
    pub fn new(config: GovernorConfig) -> Self {
        Self {
            config,
            integrator_rad: 0.0,
        }
    }

    /// Integral term, rad.
    pub fn integrator_rad(&self) -> f64 {
        self.integrator_rad
    }

    /// One update on the measured rotor speed (rad/s) after `dt_s`; the collective, rad.
    pub fn update(&mut self, rotor_speed_radps: f64, dt_s: f64) -> f64 {
        let c = self.config;
        let error_radps = rotor_speed_radps - c.setpoint_radps;
        let unsaturated = c.trim_rad + c.kp_rad_per_radps * error_radps + self.integrator_rad;
        let pushing_high = unsaturated >= c.max_rad && error_radps > 0.0;
        let pushing_low = unsaturated <= c.min_rad && error_radps < 0.0;
        if !(pushing_high || pushing_low) && dt_s > 0.0 {
            self.integrator_rad = (self.integrator_rad + c.ki_rad_per_rad * error_radps * dt_s)
                .clamp(c.min_rad - c.trim_rad, c.max_rad - c.trim_rad);
        }
        let output = c.trim_rad + c.kp_rad_per_radps * error_radps + self.integrator_rad;
        output.clamp(c.min_rad, c.max_rad)
    }
}

/// The mode-scheduled controller.
#[derive(Debug, Clone)]
pub struct Controller {
    hold_rad: f64,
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
                trim_rad: params.collective_hold_rad,
                min_rad: tuning.governor_min_rad,
                max_rad: tuning.governor_max_rad,
            }),
            last_time_ns: None,
        }
    }

    /// The demands for one frame at `sim_time_ns` in `mode`; `rotor_speed_radps`
    /// when the tachometer is valid.
    pub fn command(
        &mut self,
        sim_time_ns: u64,
        mode: Mode,
        rotor_speed_radps: Option<f64>,
    ) -> ControlOutput {
        let dt_s = self
            .last_time_ns
            .map_or(0.0, |t| sim_time_ns.saturating_sub(t) as f64 * 1e-9);
        self.last_time_ns = Some(sim_time_ns);
        let collective_cmd_rad = match (mode, rotor_speed_radps) {
            (Mode::Armed | Mode::Deploy | Mode::SpinUp | Mode::Safe, _) => self.hold_rad,
            (Mode::Autorotation, Some(w)) => self.governor.update(w, dt_s),
            (Mode::Autorotation, None) => self.hold_rad + self.governor.integrator_rad(),
            (Mode::Flare, w) => self.flare_collective_rad(w),
            (Mode::Touchdown, _) => self.touchdown_rad,
        };
        ControlOutput {
            collective_cmd_rad: collective_cmd_rad.clamp(self.min_rad, self.max_rad),
            deploy_request: if mode.requests_deploy() {
                DEPLOY_REQUEST_DEPLOY
            } else {
                DEPLOY_REQUEST_NONE
            },
            rotor_speed_setpoint_radps: self.governor.config.setpoint_radps,
            integrator_rad: self.governor.integrator_rad(),
        }
    }

    /// Flare collective with the underspeed guard, rad.
    fn flare_collective_rad(&self, rotor_speed_radps: Option<f64>) -> f64 {
        let Some(w) = rotor_speed_radps else {
            return self.flare_rad;
        };
        let span_radps = self.flare_guard_radps - self.speed_min_radps;
        if w >= self.flare_guard_radps || span_radps <= 0.0 {
            return self.flare_rad;
        }
        let gain = (self.flare_rad - self.hold_rad).max(0.0) / span_radps;
        self.flare_rad - gain * (self.flare_guard_radps - w)
    }
}
