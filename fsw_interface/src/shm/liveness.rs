//! Liveness of the peer: a node of the peer's role among the nodes of a run's
//! service. Costs a scan of node files (~150 us): callers use it on time-outs only.

use super::node::{Role, scan_role};
use super::services::ShmService;
use crate::transport::{PeerStatus, TransportError};
use iceoryx2::prelude::PortFactory;

/// Remembers whether the peer was ever seen, to tell `NotConnected` from `Gone`.
#[derive(Debug, Clone)]
pub struct PeerTracker {
    run_id: String,
    peer: Role,
    seen: bool,
}

impl PeerTracker {
    /// A tracker of the `peer` role of run `run_id`, not seen yet.
    pub fn new(run_id: &str, peer: Role) -> Self {
        Self {
            run_id: run_id.to_string(),
            peer,
            seen: false,
        }
    }

    /// Records that a message of the peer arrived (so the peer was connected).
    pub fn note_seen(&mut self) {
        self.seen = true;
    }

    /// Alive when a live node of the peer's role is registered on `service`;
    /// otherwise Gone if it was seen before, NotConnected if never.
    pub fn status(
        &mut self,
        service: &impl PortFactory<Service = ShmService>,
    ) -> Result<PeerStatus, TransportError> {
        let scan = scan_role(
            |visit| service.nodes(visit).map_err(|e| format!("{e:?}")),
            &self.run_id,
            self.peer,
        )
        .map_err(|message| TransportError::Receive {
            service: service.name().to_string(),
            message: format!("cannot list the nodes: {message}"),
        })?;
        if scan.alive {
            self.seen = true;
            return Ok(PeerStatus::Alive);
        }
        // A dead node still registered proves the peer was there once.
        self.seen |= scan.dead;
        Ok(if self.seen {
            PeerStatus::Gone
        } else {
            PeerStatus::NotConnected
        })
    }
}
