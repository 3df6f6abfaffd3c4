//! The plant's end of the shared-memory link.

use super::ShmConfig;
use super::liveness::PeerTracker;
use super::node::{Role, create_node};
use super::ports::{Receiver, Sender, Waker, open_port_error};
use super::services::ShmService;
use super::services::{iceoryx_service_name, open_event, open_pubsub};
use super::wait::Waiter;
use crate::messages::{ActuatorCommand, FswTelemetry, Handshake, SensorFrame};
use crate::service::ServiceKind;
use crate::transport::{PeerStatus, PlantLink, TransportError, WaitPolicy};
use iceoryx2::node::Node;
use std::time::Duration;

/// The plant's end of a shared-memory link (one iceoryx2 node, seven services).
///
/// Dropping it removes its node and ports; the services disappear with the last node.
pub struct ShmPlantLink {
    history: HandshakeHistory,
    frames_out: Sender<SensorFrame>,
    handshake_in: Receiver<Handshake>,
    commands_in: Receiver<ActuatorCommand>,
    telemetry_in: Receiver<FswTelemetry>,
    wake_fsw: Waker,
    waiter: Waiter,
    peer: PeerTracker,
    // Last: the ports above are released before the node.
    _node: Node<ShmService>,
}

impl ShmPlantLink {
    /// Creates the plant node (iceoryx2 first removes the stale resources of dead
    /// nodes) and opens, or creates, every service of the run.
    pub fn open(config: &ShmConfig) -> Result<Self, TransportError> {
        let run_id = config.run_id.as_str();
        let node = create_node(run_id, Role::Plant, &config.node_name)?;
        let commands_in = Receiver::new(open_pubsub(&node, run_id, ServiceKind::Actuator)?)?;
        let telemetry_in = Receiver::new(open_pubsub(&node, run_id, ServiceKind::Telemetry)?)?;
        let handshake_in = Receiver::new(open_pubsub(&node, run_id, ServiceKind::FswHandshake)?)?;
        let handshake_out = Sender::new(open_pubsub(&node, run_id, ServiceKind::PlantHandshake)?)?;
        let frames_out = Sender::new(open_pubsub(&node, run_id, ServiceKind::Sensor)?)?;
        let wake_plant = open_event(&node, run_id, ServiceKind::WakePlant)?;
        let wake_plant_name = iceoryx_service_name(run_id, ServiceKind::WakePlant)?.to_string();
        let listener = wake_plant
            .listener_builder()
            .create()
            .map_err(|e| open_port_error(&wake_plant_name, "listener", e))?;
        let waiter = Waiter::new(
            config.wait,
            listener,
            config.terminate.clone(),
            wake_plant_name,
        );
        let wake_fsw = Waker::new(&open_event(&node, run_id, ServiceKind::WakeFsw)?)?;
        Ok(Self {
            history: HandshakeHistory {
                out: handshake_out,
                subscribers: 0,
            },
            frames_out,
            handshake_in,
            commands_in,
            telemetry_in,
            wake_fsw,
            waiter,
            peer: PeerTracker::new(run_id, Role::Fsw),
            _node: node,
        })
    }

    /// The wait policy of this link.
    pub fn wait_policy(&self) -> WaitPolicy {
        self.waiter.policy()
    }
}

/// The plant handshake publisher and the FSW subscribers it has served.
struct HandshakeHistory {
    out: Sender<Handshake>,
    subscribers: usize,
}

impl HandshakeHistory {
    /// Hands the plant handshake history to FSW subscribers that joined since the
    /// last call (iceoryx2 delivers history only from the publisher's side) and
    /// wakes the FSW when the number of subscribers changed.
    fn serve_late_subscribers(&mut self, wake_fsw: &Waker) -> Result<(), TransportError> {
        self.out.update_connections()?;
        let count = self.out.subscriber_count();
        if count != self.subscribers {
            self.subscribers = count;
            wake_fsw.wake()?;
        }
        Ok(())
    }
}

impl PlantLink for ShmPlantLink {
    fn send_handshake(&mut self, handshake: &Handshake) -> Result<(), TransportError> {
        self.history.out.send(handshake)?;
        self.wake_fsw.wake()
    }

    fn receive_handshake(
        &mut self,
        timeout: Duration,
    ) -> Result<Option<Handshake>, TransportError> {
        let Self {
            waiter,
            handshake_in,
            history,
            wake_fsw,
            ..
        } = self;
        let hs = waiter.wait_for(timeout, || {
            history.serve_late_subscribers(wake_fsw)?;
            handshake_in.try_receive()
        })?;
        if hs.is_some() {
            self.peer.note_seen();
        }
        Ok(hs)
    }

    fn send_frame(&mut self, frame: &SensorFrame) -> Result<(), TransportError> {
        self.history.serve_late_subscribers(&self.wake_fsw)?;
        self.frames_out.send(frame)?;
        self.wake_fsw.wake()
    }

    fn receive_command(
        &mut self,
        timeout: Duration,
    ) -> Result<Option<ActuatorCommand>, TransportError> {
        let commands_in = &self.commands_in;
        self.waiter.wait_for(timeout, || commands_in.try_receive())
    }

    fn receive_telemetry(&mut self) -> Result<Option<FswTelemetry>, TransportError> {
        self.telemetry_in.try_receive()
    }

    fn peer_status(&mut self) -> Result<PeerStatus, TransportError> {
        self.peer.status(self.commands_in.service())
    }

    fn transport_name(&self) -> &'static str {
        "shm"
    }
}
