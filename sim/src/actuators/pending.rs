//! The latency queue: valid commands wait until the step at which the
//! actuator latency has passed (integer step counts, so sim time stays exact).

use super::command::ValidCommand;
use std::collections::VecDeque;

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
    use crate::actuators::command::tests::{LIMITS, cmd};
    use crate::actuators::command::validate_command;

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
