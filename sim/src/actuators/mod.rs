//! Actuators: what stands between an FSW command and the physics.
//!
//! - [`command`]: validation of every received command ([`validate_command`]):
//!   a rejected one is logged and counted, the last valid command holds;
//! - [`pending`]: the actuator latency, in whole plant steps
//!   ([`PendingCommands`], [`latency_steps`]);
//! - [`servo`]: the collective pitch servo ([`CollectiveServo`]): a discrete
//!   first-order lag toward the command, a rate limit and hard stops, stepped
//!   once per plant step; the physics and the pitch feedback use its position;
//! - [`latch`]: the deploy release latch ([`DeployLatch`]): the rotor is
//!   released a fixed number of steps after the deploy command takes effect,
//!   irreversibly; the unfold time of `[deployment]` follows the release.
//!
//! The open loop (`--fsw none`) uses none of these: its collective is the
//! scenario's fixed `rotor.collective_deg` and its `[deployment]` trigger is
//! the release itself.

pub mod command;
pub mod latch;
pub mod pending;
pub mod servo;

pub use command::{ActuatorLimits, RejectReason, ValidCommand, validate_command};
pub use latch::DeployLatch;
pub use pending::{PendingCommands, latency_steps};
pub use servo::{CollectiveServo, ServoError, ServoParams};
