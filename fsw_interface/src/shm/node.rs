//! The iceoryx2 node of one side of a run: its name encodes role and run id so
//! the peer can find it among the nodes of the run's services.

use super::services::ShmService;
use crate::service::{SERVICE_PREFIX, validate_run_id};
use crate::transport::TransportError;
use iceoryx2::node::{Node, NodeBuilder, NodeState, NodeView};
use iceoryx2::prelude::{CallbackProgression, Config, NodeName, SignalHandlingMode};

/// Which side of the link a node belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The plant (`sim`).
    Plant,
    /// The flight software.
    Fsw,
}

impl Role {
    /// Role component of the node name.
    pub fn label(self) -> &'static str {
        match self {
            Role::Plant => "plant",
            Role::Fsw => "fsw",
        }
    }

    /// The other side.
    pub fn peer(self) -> Role {
        match self {
            Role::Plant => Role::Fsw,
            Role::Fsw => Role::Plant,
        }
    }
}

/// Base node name of `role` in run `run_id`: `rotorsim/<run_id>/<role>`.
pub fn node_base_name(run_id: &str, role: Role) -> String {
    format!("{SERVICE_PREFIX}/{run_id}/{}", role.label())
}

/// Full node name: the base name, then `/<suffix>` when a diagnostic suffix is given.
pub fn node_full_name(run_id: &str, role: Role, suffix: &str) -> String {
    let base = node_base_name(run_id, role);
    if suffix.is_empty() {
        base
    } else {
        format!("{base}/{suffix}")
    }
}

/// True when `name` is a node name of `role` in run `run_id` (with or without suffix).
pub fn is_node_of(name: &str, run_id: &str, role: Role) -> bool {
    let base = node_base_name(run_id, role);
    name.strip_prefix(base.as_str())
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('/'))
}

/// The iceoryx2 configuration of every node: the global one with dead-node cleanup
/// on node creation and destruction forced on.
pub fn node_config() -> Config {
    let mut config = Config::global_config().clone();
    config.global.node.cleanup_dead_nodes_on_creation = true;
    config.global.node.cleanup_dead_nodes_on_destruction = true;
    config.global.service.cleanup_dead_nodes_on_open = true;
    config
}

/// Creates the node of `role` for run `run_id`. iceoryx2 removes the stale
/// resources of every dead node first. Signal handling is left to the binaries.
pub fn create_node(
    run_id: &str,
    role: Role,
    suffix: &str,
) -> Result<Node<ShmService>, TransportError> {
    validate_run_id(run_id)?;
    let full = node_full_name(run_id, role, suffix);
    let name = NodeName::new(&full).map_err(|e| TransportError::Open {
        service: full.clone(),
        message: format!("invalid node name: {e:?}"),
    })?;
    NodeBuilder::new()
        .name(&name)
        .config(&node_config())
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ShmService>()
        .map_err(|e| TransportError::Open {
            service: full,
            message: format!("cannot create node: {e:?}"),
        })
}

/// What a scan of a service's nodes found for one role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RoleScan {
    /// A live node of the role is registered.
    pub alive: bool,
    /// A dead node of the role is still registered (not cleaned yet).
    pub dead: bool,
}

/// Scans `nodes` (a service's node list) for nodes of `role` in run `run_id`.
pub fn scan_role<F>(nodes: F, run_id: &str, role: Role) -> Result<RoleScan, String>
where
    F: FnOnce(&mut dyn FnMut(NodeState<ShmService>) -> CallbackProgression) -> Result<(), String>,
{
    let mut scan = RoleScan::default();
    let mut visit = |state: NodeState<ShmService>| {
        let (details, alive) = match &state {
            NodeState::Alive(view) => (view.details().clone(), true),
            NodeState::Dead(view) => (view.details().clone(), false),
            NodeState::Inaccessible(_) | NodeState::Undefined(_) => (None, false),
        };
        if let Some(details) = details
            && is_node_of(details.name().as_str(), run_id, role)
        {
            scan.alive |= alive;
            scan.dead |= !alive;
        }
        CallbackProgression::Continue
    };
    nodes(&mut visit)?;
    Ok(scan)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_names_encode_role_and_run() {
        assert_eq!(node_base_name("r1", Role::Fsw), "rotorsim/r1/fsw");
        assert!(is_node_of("rotorsim/r1/fsw", "r1", Role::Fsw));
        assert!(is_node_of("rotorsim/r1/fsw/echo", "r1", Role::Fsw));
        assert!(!is_node_of("rotorsim/r1/fswx", "r1", Role::Fsw));
        assert!(!is_node_of("rotorsim/r1/plant", "r1", Role::Fsw));
        assert!(!is_node_of("rotorsim/r12/fsw", "r1", Role::Fsw));
        assert_eq!(Role::Plant.peer(), Role::Fsw);
    }
}
