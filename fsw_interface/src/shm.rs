//! Shared-memory transport over iceoryx2 (publish-subscribe plus event services),
//! for plant and FSW in separate processes.
//!
//! Every service of a run is opened through one builder ([`ShmConfig`]) so both
//! sides ask for identical options. IMPLEMENTATION PENDING (integration branch).

use crate::transport::{TransportError, WaitPolicy};
use std::time::Duration;

/// Options of a shared-memory link; both sides must use the same run id.
#[derive(Debug, Clone)]
pub struct ShmConfig {
    /// Run id (part of every service name).
    pub run_id: String,
    /// How receivers wait.
    pub wait: WaitPolicy,
    /// Node name suffix for diagnostics (e.g. `"plant"`, `"fsw"`).
    pub node_name: String,
}

/// The plant's end of a shared-memory link.
pub struct ShmPlantLink {
    _private: (),
}

/// The FSW's end of a shared-memory link.
pub struct ShmFswLink {
    _private: (),
}

impl ShmPlantLink {
    /// Creates the plant node and opens (or creates) every service of the run.
    pub fn open(config: &ShmConfig) -> Result<Self, TransportError> {
        Err(TransportError::Open {
            service: config.run_id.clone(),
            message: "shm transport not implemented yet".to_string(),
        })
    }
}

impl ShmFswLink {
    /// Creates the FSW node and opens (or creates) every service of the run.
    pub fn open(config: &ShmConfig) -> Result<Self, TransportError> {
        Err(TransportError::Open {
            service: config.run_id.clone(),
            message: "shm transport not implemented yet".to_string(),
        })
    }
}

/// Unused until implemented; keeps the default timeout in one place.
pub const DEFAULT_OPEN_TIMEOUT: Duration = Duration::from_secs(5);
