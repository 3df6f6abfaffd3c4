//! Shared-memory transport over iceoryx2 (publish-subscribe plus event services),
//! for plant and FSW in separate processes.
//!
//! - Every service of a run is opened through one builder ([`services`]) so both
//!   sides ask for identical options (`open_or_create`): bounded subscriber queues
//!   of [`services::QUEUE_CAPACITY`] samples with safe overflow (the oldest is
//!   dropped, the sender never blocks), history 1 on the plant handshake, and room
//!   for a second FSW so a restarted one can rejoin a running plant.
//! - Waiting ([`wait`]) follows the [`WaitPolicy`]: spin on the subscriber, then
//!   block on the peer's wake-up event, re-checking after every wake-up.
//! - Liveness ([`liveness`]): each node is named `rotorsim/<run_id>/<role>`; the
//!   peer is looked up among the nodes of the run's services (slow: on time-outs).
//! - Cleanup ([`cleanup`]): creating a node removes the stale resources of dead
//!   nodes (iceoryx2's dead-node cleanup); dropping a link removes its node.
//!   iceoryx2's own signal handling is disabled: the binaries handle SIGINT and
//!   SIGTERM (e.g. with signal-hook) and may pass their flag in [`ShmConfig::terminate`].

pub mod cleanup;
pub mod fsw;
pub mod liveness;
pub mod node;
pub mod plant;
pub mod ports;
pub mod services;
pub mod wait;

pub use fsw::ShmFswLink;
pub use plant::ShmPlantLink;

use crate::transport::WaitPolicy;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Options of a shared-memory link; both sides must use the same run id.
#[derive(Debug, Clone)]
pub struct ShmConfig {
    /// Run id (part of every service name and of the node name).
    pub run_id: String,
    /// How receivers wait.
    pub wait: WaitPolicy,
    /// Node name suffix for diagnostics (e.g. `"echo"`); may be empty. The node is
    /// named `rotorsim/<run_id>/<role>[/<suffix>]`.
    pub node_name: String,
    /// Termination flag (set by the binary's SIGINT/SIGTERM handler): when it is
    /// set, a wait ends with [`crate::TransportError::Terminated`]. Checked while
    /// spinning and after every wake-up; a wait still ends within its timeout.
    pub terminate: Option<Arc<AtomicBool>>,
}

impl ShmConfig {
    /// A config for run `run_id` waiting per `wait`, no suffix, no termination flag.
    pub fn new(run_id: &str, wait: WaitPolicy) -> Self {
        Self {
            run_id: run_id.to_string(),
            wait,
            node_name: String::new(),
            terminate: None,
        }
    }
}

/// Default time a side waits for the peer's handshake.
pub const DEFAULT_OPEN_TIMEOUT: Duration = Duration::from_secs(5);

/// Sets iceoryx2's log level from the environment variable `IOX2_LOG_LEVEL`
/// (`Trace`, `Debug`, `Info`, `Warn`, `Error`, `Fatal`), or to `Error` when it is
/// unset, so the default "no config file" warning stays quiet. Call it once at
/// the start of a binary.
pub fn init_logging() {
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
}
