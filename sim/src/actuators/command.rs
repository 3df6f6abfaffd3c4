//! Validation of FSW commands.
//!
//! A command from the flight software never reaches the actuators unchecked
//! ([`validate_command`]): a collective that is not finite or outside the
//! accepted range (`[fsw] collective_min_deg ..= collective_max_deg`), a deploy
//! request other than 0/1, or an echoed sequence that was never published is
//! rejected with a [`RejectReason`] (the loop logs a `command_rejected` event
//! and counts it) and the last valid command holds.

use fsw_interface::ActuatorCommand;
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE};

/// Range of the collective actuator, rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorLimits {
    /// Lowest accepted collective, rad.
    pub collective_min_rad: f64,
    /// Highest accepted collective, rad.
    pub collective_max_rad: f64,
}

/// A command that passed validation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidCommand {
    /// Sequence number of the frame it answers.
    pub echoed_sequence: u64,
    /// Collective pitch, rad (finite, inside the actuator range).
    pub collective_rad: f64,
    /// True when the FSW requests deployment.
    pub deploy: bool,
    /// FSW mode number.
    pub fsw_mode: u32,
}

/// Why a command was rejected.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RejectReason {
    /// The collective is NaN or infinite.
    #[error("collective_cmd_rad {value} is not finite")]
    CollectiveNotFinite {
        /// The value received, rad.
        value: f64,
    },
    /// The collective lies outside the actuator range.
    #[error(
        "collective_cmd_rad {value_rad} rad is outside the actuator range {min_rad} ..= {max_rad} rad"
    )]
    CollectiveOutOfRange {
        /// The value received, rad.
        value_rad: f64,
        /// Lowest accepted, rad.
        min_rad: f64,
        /// Highest accepted, rad.
        max_rad: f64,
    },
    /// `deploy_request` is neither 0 nor 1.
    #[error("deploy_request {value} is neither 0 nor 1")]
    BadDeployRequest {
        /// The value received.
        value: u8,
    },
    /// The echoed sequence is not a frame the plant published.
    #[error("echoed_sequence {echoed} was never published (last published: {last_published:?})")]
    UnknownSequence {
        /// The sequence echoed.
        echoed: u64,
        /// The newest published sequence (None: none yet).
        last_published: Option<u64>,
    },
}

/// Checks `command` against `limits` and the newest published frame.
pub fn validate_command(
    command: &ActuatorCommand,
    limits: &ActuatorLimits,
    last_published: Option<u64>,
) -> Result<ValidCommand, RejectReason> {
    let echoed = command.echoed_sequence;
    if last_published.is_none_or(|last| echoed > last) {
        return Err(RejectReason::UnknownSequence {
            echoed,
            last_published,
        });
    }
    let value = command.collective_cmd_rad;
    if !value.is_finite() {
        return Err(RejectReason::CollectiveNotFinite { value });
    }
    if value < limits.collective_min_rad || value > limits.collective_max_rad {
        return Err(RejectReason::CollectiveOutOfRange {
            value_rad: value,
            min_rad: limits.collective_min_rad,
            max_rad: limits.collective_max_rad,
        });
    }
    let deploy = match command.deploy_request {
        DEPLOY_REQUEST_NONE => false,
        DEPLOY_REQUEST_DEPLOY => true,
        other => return Err(RejectReason::BadDeployRequest { value: other }),
    };
    Ok(ValidCommand {
        echoed_sequence: echoed,
        collective_rad: value,
        deploy,
        fsw_mode: command.fsw_mode,
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// Actuator range of the unit tests: +-0.3 rad.
    pub(crate) const LIMITS: ActuatorLimits = ActuatorLimits {
        collective_min_rad: -0.3,
        collective_max_rad: 0.3,
    };

    /// A command echoing `seq` (FSW mode 2).
    pub(crate) fn cmd(seq: u64, collective_rad: f64, deploy_request: u8) -> ActuatorCommand {
        ActuatorCommand {
            echoed_sequence: seq,
            collective_cmd_rad: collective_rad,
            deploy_request,
            fsw_mode: 2,
            ..ActuatorCommand::default()
        }
    }

    #[test]
    fn valid_command_passes() {
        let valid = validate_command(&cmd(3, -0.3, 1), &LIMITS, Some(3)).unwrap();
        assert_eq!(valid.collective_rad, -0.3);
        assert!(valid.deploy);
        assert_eq!((valid.echoed_sequence, valid.fsw_mode), (3, 2));
    }

    #[test]
    fn each_bad_field_is_rejected_with_its_reason() {
        let check = |c: ActuatorCommand, last| validate_command(&c, &LIMITS, last).unwrap_err();
        assert!(matches!(
            check(cmd(0, f64::NAN, 0), Some(0)),
            RejectReason::CollectiveNotFinite { .. }
        ));
        assert!(matches!(
            check(cmd(0, f64::INFINITY, 0), Some(0)),
            RejectReason::CollectiveNotFinite { .. }
        ));
        assert!(matches!(
            check(cmd(0, 0.31, 0), Some(0)),
            RejectReason::CollectiveOutOfRange { .. }
        ));
        assert!(matches!(
            check(cmd(0, -0.31, 0), Some(0)),
            RejectReason::CollectiveOutOfRange { .. }
        ));
        assert_eq!(
            check(cmd(0, 0.0, 2), Some(0)),
            RejectReason::BadDeployRequest { value: 2 }
        );
        assert!(matches!(
            check(cmd(5, 0.0, 0), Some(4)),
            RejectReason::UnknownSequence { echoed: 5, .. }
        ));
        assert!(matches!(
            check(cmd(0, 0.0, 0), None),
            RejectReason::UnknownSequence { .. }
        ));
        assert!(
            check(cmd(0, f64::NAN, 0), Some(0))
                .to_string()
                .contains("not finite")
        );
    }
}
