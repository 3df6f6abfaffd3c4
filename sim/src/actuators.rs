//! Actuators: validation of FSW commands and the latency queue.
//!
//! A command from the flight software never reaches the physics unchecked
//! ([`validate_command`]): a collective that is not finite or outside the
//! actuator range, a deploy request other than 0/1, or an echoed sequence that
//! was never published is rejected with a [`RejectReason`] (the loop logs a
//! `command_rejected` event and counts it) and the last valid command holds.
//! Valid commands wait in a [`PendingCommands`] queue until the step at which
//! the actuator latency has passed (integer step counts, so sim time stays exact).

use fsw_interface::ActuatorCommand;
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE};
use std::collections::VecDeque;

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

/// Steps between a command's reference step and the step it takes effect: the
/// first step at or after `latency_ns` (ceil(latency / dt), integer ns).
pub fn latency_steps(latency_ns: u64, dt_ns: u64) -> u64 {
    if dt_ns == 0 {
        return 0;
    }
    latency_ns.div_ceil(dt_ns)
}

/// Valid commands waiting for their effective step.
#[derive(Clone, Debug, Default)]
pub struct PendingCommands {
    queue: VecDeque<(u64, ValidCommand)>,
}

impl PendingCommands {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }

    /// Queues `command` to take effect at step `effective_step` (steps must
    /// not decrease from one push to the next).
    pub fn push(&mut self, effective_step: u64, command: ValidCommand) {
        self.queue.push_back((effective_step, command));
    }

    /// Removes every command due at or before `step` and returns the newest of
    /// them, with `deploy` set when any of them requested deployment (the
    /// request is latched, so it is never lost behind a newer command).
    pub fn take_due(&mut self, step: u64) -> Option<ValidCommand> {
        let mut newest: Option<ValidCommand> = None;
        while let Some(&(due, command)) = self.queue.front() {
            if due > step {
                break;
            }
            let deploy = command.deploy || newest.is_some_and(|n| n.deploy);
            newest = Some(ValidCommand { deploy, ..command });
            self.queue.pop_front();
        }
        newest
    }

    /// Commands waiting.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// True when nothing waits.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIMITS: ActuatorLimits = ActuatorLimits {
        collective_min_rad: -0.3,
        collective_max_rad: 0.3,
    };

    fn cmd(seq: u64, collective_rad: f64, deploy_request: u8) -> ActuatorCommand {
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

    #[test]
    fn latency_rounds_up_to_whole_steps() {
        assert_eq!(latency_steps(0, 1_000_000), 0);
        assert_eq!(latency_steps(2_000_000, 1_000_000), 2);
        assert_eq!(latency_steps(2_500_000, 1_000_000), 3);
    }

    #[test]
    fn queue_releases_the_newest_due_command() {
        let mut q = PendingCommands::new();
        let a = validate_command(&cmd(0, 0.1, 0), &LIMITS, Some(1)).unwrap();
        let b = validate_command(&cmd(1, 0.2, 0), &LIMITS, Some(1)).unwrap();
        q.push(2, a);
        q.push(4, b);
        assert_eq!(q.take_due(1), None);
        assert_eq!(q.take_due(2), Some(a));
        assert_eq!(q.take_due(3), None);
        assert_eq!(q.take_due(10), Some(b));
        assert!(q.is_empty());
        q.push(5, a);
        q.push(5, b);
        assert_eq!(q.take_due(5), Some(b));
        let deploy = validate_command(&cmd(1, 0.1, 1), &LIMITS, Some(1)).unwrap();
        q.push(6, deploy);
        q.push(6, b);
        let due = q.take_due(6).unwrap();
        assert!(
            due.deploy,
            "a deploy request is latched behind a newer command"
        );
        assert_eq!(due.collective_rad, b.collective_rad);
    }
}
