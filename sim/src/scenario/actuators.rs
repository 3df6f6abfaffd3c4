//! The `[actuators]` section: the deploy release latch and the collective
//! pitch servo of the closed loop (the open loop uses neither).
//!
//! `[actuators.deploy]`: `latch_delay_s` (0 ..= 10 s, default
//! [`DEFAULT_LATCH_DELAY_S`]): command-to-release delay of the release latch
//! (pyro cutter or servo pin puller); the unfold time `deployment.unfold_time_s`
//! follows the release.
//!
//! `[actuators.collective]`: `min_deg` / `max_deg` (hard stops, -45 ..= 45
//! deg, min < max, default `fsw.collective_min_deg` / `fsw.collective_max_deg`;
//! `rotor.collective_deg`, where the servo starts, must lie inside them),
//! `rate_limit_deg_s` (> 0 deg/s or `inf` = none, default
//! [`DEFAULT_RATE_LIMIT_DEG_S`]: hobby / industrial servo class),
//! `time_constant_s` (first-order lag, 0 ..= 10 s, 0 = none, default
//! [`DEFAULT_TIME_CONSTANT_S`]). An ideal servo: `time_constant_s = 0.0`,
//! `rate_limit_deg_s = inf`.

use serde::Deserialize;

use super::check::{Checker, Limits};
use super::error::{ScenarioError, ScenarioErrorKind};
use super::spec::{FswSpec, RotorSpec};

/// Default command-to-release delay of the deploy latch, s.
pub const DEFAULT_LATCH_DELAY_S: f64 = 0.05;
/// Default collective servo rate limit, deg/s.
pub const DEFAULT_RATE_LIMIT_DEG_S: f64 = 60.0;
/// Default collective servo time constant, s.
pub const DEFAULT_TIME_CONSTANT_S: f64 = 0.05;
/// Longest latch delay or servo time constant accepted, s.
const MAX_ACTUATOR_TIME_S: f64 = 10.0;

/// `[actuators]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawActuators {
    pub deploy: Option<RawDeployActuator>,
    pub collective: Option<RawCollectiveServo>,
}

/// `[actuators.deploy]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDeployActuator {
    pub latch_delay_s: Option<f64>,
}

/// `[actuators.collective]` as written (degrees).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCollectiveServo {
    pub min_deg: Option<f64>,
    pub max_deg: Option<f64>,
    pub rate_limit_deg_s: Option<f64>,
    pub time_constant_s: Option<f64>,
}

/// `[actuators]` table: the closed loop's actuators (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorsSpec {
    /// `[actuators.deploy]`: the release latch.
    pub deploy: DeployActuatorSpec,
    /// `[actuators.collective]`: the collective pitch servo.
    pub collective: CollectiveServoSpec,
}

/// `[actuators.deploy]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeployActuatorSpec {
    /// `latch_delay_s`: from the deploy command taking effect to the release, s
    /// (0 ..= 10, default 0.05; rounded up to whole plant steps).
    pub latch_delay_s: f64,
}

/// `[actuators.collective]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollectiveServoSpec {
    /// `min_deg` converted: lower hard stop, rad (default `fsw.collective_min_deg`).
    pub min_rad: f64,
    /// `max_deg` converted: upper hard stop, rad (default `fsw.collective_max_deg`).
    pub max_rad: f64,
    /// `rate_limit_deg_s` converted: largest slew rate, rad/s (> 0;
    /// `f64::INFINITY` = none; default 60 deg/s).
    pub rate_limit_radps: f64,
    /// `time_constant_s`: first-order lag time constant, s (0 ..= 10, 0 = none,
    /// default 0.05).
    pub time_constant_s: f64,
}

impl ActuatorsSpec {
    /// The defaults for `fsw`'s collective range.
    pub fn defaults_for(fsw: &FswSpec) -> Self {
        Self {
            deploy: DeployActuatorSpec {
                latch_delay_s: DEFAULT_LATCH_DELAY_S,
            },
            collective: CollectiveServoSpec {
                min_rad: fsw.collective_min_rad,
                max_rad: fsw.collective_max_rad,
                rate_limit_radps: DEFAULT_RATE_LIMIT_DEG_S.to_radians(),
                time_constant_s: DEFAULT_TIME_CONSTANT_S,
            },
        }
    }

    /// An ideal actuator set: no latch delay, no lag, no rate limit, the
    /// stops of `fsw`'s collective range.
    pub fn ideal_for(fsw: &FswSpec) -> Self {
        Self {
            deploy: DeployActuatorSpec { latch_delay_s: 0.0 },
            collective: CollectiveServoSpec {
                min_rad: fsw.collective_min_rad,
                max_rad: fsw.collective_max_rad,
                rate_limit_radps: f64::INFINITY,
                time_constant_s: 0.0,
            },
        }
    }
}

/// Validates `[actuators]` (absent: every default) against the `[fsw]` range
/// and the rotor's initial collective.
pub(crate) fn build_actuators(
    raw: Option<RawActuators>,
    fsw: &FswSpec,
    rotor: Option<&RotorSpec>,
    ck: &Checker<'_>,
) -> Result<ActuatorsSpec, ScenarioError> {
    let raw = raw.unwrap_or_default();
    let deploy = raw.deploy.unwrap_or_default();
    let latch_delay_s = ck.number_or(
        "actuators.deploy.latch_delay_s",
        deploy.latch_delay_s,
        DEFAULT_LATCH_DELAY_S,
        Limits::closed(0.0, MAX_ACTUATOR_TIME_S, "s"),
    )?;
    let collective = build_servo(raw.collective.unwrap_or_default(), fsw, ck)?;
    if let Some(rotor) = rotor {
        check_initial_inside_stops(rotor.collective_rad, &collective, ck)?;
    }
    Ok(ActuatorsSpec {
        deploy: DeployActuatorSpec { latch_delay_s },
        collective,
    })
}

fn build_servo(
    raw: RawCollectiveServo,
    fsw: &FswSpec,
    ck: &Checker<'_>,
) -> Result<CollectiveServoSpec, ScenarioError> {
    let min_deg = ck.number_or(
        "actuators.collective.min_deg",
        raw.min_deg,
        fsw.collective_min_rad.to_degrees(),
        Limits::magnitude(45.0, "deg"),
    )?;
    let max_deg = ck.number_or(
        "actuators.collective.max_deg",
        raw.max_deg,
        fsw.collective_max_rad.to_degrees(),
        Limits::above_to(min_deg, 45.0, "deg (> actuators.collective.min_deg)"),
    )?;
    let time_constant_s = ck.number_or(
        "actuators.collective.time_constant_s",
        raw.time_constant_s,
        DEFAULT_TIME_CONSTANT_S,
        Limits::closed(0.0, MAX_ACTUATOR_TIME_S, "s (0: no lag)"),
    )?;
    Ok(CollectiveServoSpec {
        min_rad: min_deg.to_radians(),
        max_rad: max_deg.to_radians(),
        rate_limit_radps: build_rate_limit_deg_s(raw.rate_limit_deg_s, ck)?.to_radians(),
        time_constant_s,
    })
}

fn build_rate_limit_deg_s(raw: Option<f64>, ck: &Checker<'_>) -> Result<f64, ScenarioError> {
    let key = "actuators.collective.rate_limit_deg_s";
    match raw {
        None => Ok(DEFAULT_RATE_LIMIT_DEG_S),
        Some(rate) if rate == f64::INFINITY => Ok(rate),
        Some(rate) => ck.number(
            key,
            rate,
            Limits::greater_than(0.0, "deg/s (or inf: no rate limit)"),
        ),
    }
}

/// The servo starts at `rotor.collective_deg`: it must lie inside the stops.
fn check_initial_inside_stops(
    initial_rad: f64,
    servo: &CollectiveServoSpec,
    ck: &Checker<'_>,
) -> Result<(), ScenarioError> {
    if initial_rad >= servo.min_rad && initial_rad <= servo.max_rad {
        return Ok(());
    }
    let kind = ScenarioErrorKind::Inconsistent {
        reason: format!(
            "rotor.collective_deg = {} deg, where the collective servo starts, is outside its stops",
            initial_rad.to_degrees()
        ),
        allowed: format!(
            "actuators.collective.min_deg = {} <= rotor.collective_deg <= actuators.collective.max_deg = {} deg",
            servo.min_rad.to_degrees(),
            servo.max_rad.to_degrees()
        ),
    };
    Err(ck.error("rotor.collective_deg", kind))
}
