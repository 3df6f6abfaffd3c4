//! The flight software's end of the shared-memory link.

use super::ShmConfig;
use super::liveness::PeerTracker;
use super::node::{Role, create_node};
use super::ports::{Receiver, Sender, Waker, open_port_error};
use super::services::ShmService;
use super::services::{iceoryx_service_name, open_event, open_pubsub};
use super::wait::Waiter;
use crate::messages::{
    ActuatorCommand, FswTelemetry, HANDSHAKE_FLAG_END_OF_RUN, Handshake, SensorFrame,
};
use crate::service::ServiceKind;
use crate::transport::{FswLink, PeerStatus, TransportError, WaitPolicy};
use iceoryx2::node::Node;
use std::time::{Duration, Instant};

/// Longest single block while waiting for the plant handshake: a safety net in
/// case the plant's wake-up after serving the history is missed.
pub const HANDSHAKE_RECHECK: Duration = Duration::from_millis(5);

/// The FSW's end of a shared-memory link (one iceoryx2 node, seven services).
///
/// A second FSW may open the same run while the first is alive or dead (a
/// restarted FSW rejoining a running plant). Dropping it removes its node.
pub struct ShmFswLink {
    handshake_in: Receiver<Handshake>,
    frames_in: Receiver<SensorFrame>,
    handshake_out: Sender<Handshake>,
    commands_out: Sender<ActuatorCommand>,
    telemetry_out: Sender<FswTelemetry>,
    waiter: Waiter,
    wake_plant: Waker,
    peer: PeerTracker,
    newest_plant_handshake: Option<Handshake>,
    end_of_run: bool,
    // Last: the ports above are released before the node.
    _node: Node<ShmService>,
}

impl ShmFswLink {
    /// Creates the FSW node (iceoryx2 first removes the stale resources of dead
    /// nodes) and opens, or creates, every service of the run. The wake-up
    /// notifier is created last: its creation tells a waiting plant that an FSW
    /// joined, and by then the FSW's subscribers are registered.
    pub fn open(config: &ShmConfig) -> Result<Self, TransportError> {
        let run_id = config.run_id.as_str();
        let node = create_node(run_id, Role::Fsw, &config.node_name)?;
        let handshake_in = Receiver::new(open_pubsub(&node, run_id, ServiceKind::PlantHandshake)?)?;
        let frames_in = Receiver::new(open_pubsub(&node, run_id, ServiceKind::Sensor)?)?;
        let handshake_out = Sender::new(open_pubsub(&node, run_id, ServiceKind::FswHandshake)?)?;
        let commands_out = Sender::new(open_pubsub(&node, run_id, ServiceKind::Actuator)?)?;
        let telemetry_out = Sender::new(open_pubsub(&node, run_id, ServiceKind::Telemetry)?)?;
        let wake_fsw = open_event(&node, run_id, ServiceKind::WakeFsw)?;
        let wake_fsw_name = iceoryx_service_name(run_id, ServiceKind::WakeFsw)?.to_string();
        let listener = wake_fsw
            .listener_builder()
            .create()
            .map_err(|e| open_port_error(&wake_fsw_name, "listener", e))?;
        let waiter = Waiter::new(
            config.wait,
            listener,
            config.terminate.clone(),
            wake_fsw_name,
        );
        let wake_plant = Waker::new(&open_event(&node, run_id, ServiceKind::WakePlant)?)?;
        Ok(Self {
            handshake_in,
            frames_in,
            handshake_out,
            commands_out,
            telemetry_out,
            waiter,
            wake_plant,
            peer: PeerTracker::new(run_id, Role::Plant),
            newest_plant_handshake: None,
            end_of_run: false,
            _node: node,
        })
    }

    /// The wait policy of this link.
    pub fn wait_policy(&self) -> WaitPolicy {
        self.waiter.policy()
    }

    fn note_plant_handshake(&mut self, hs: Handshake) {
        self.end_of_run |= hs.flags & HANDSHAKE_FLAG_END_OF_RUN != 0;
        self.newest_plant_handshake = Some(hs);
        self.peer.note_seen();
    }
}

impl FswLink for ShmFswLink {
    fn receive_handshake(
        &mut self,
        timeout: Duration,
    ) -> Result<Option<Handshake>, TransportError> {
        let start = Instant::now();
        let handshake_in = &self.handshake_in;
        let first = loop {
            let remaining = timeout.saturating_sub(start.elapsed());
            let slice = remaining.min(HANDSHAKE_RECHECK);
            let got = self.waiter.wait_for(slice, || handshake_in.try_receive())?;
            if got.is_some() || slice >= remaining {
                break got;
            }
        };
        let newest = self.handshake_in.drain_newest()?.or(first);
        if let Some(hs) = newest {
            self.note_plant_handshake(hs);
        }
        Ok(newest)
    }

    fn send_handshake(&mut self, handshake: &Handshake) -> Result<(), TransportError> {
        self.handshake_out.send(handshake)?;
        self.wake_plant.wake()
    }

    fn receive_frame(&mut self, timeout: Duration) -> Result<Option<SensorFrame>, TransportError> {
        let frames_in = &self.frames_in;
        self.waiter.wait_for(timeout, || frames_in.try_receive())
    }

    fn send_telemetry(&mut self, telemetry: &FswTelemetry) -> Result<(), TransportError> {
        self.telemetry_out.send(telemetry)
    }

    fn send_command(&mut self, command: &ActuatorCommand) -> Result<(), TransportError> {
        self.commands_out.send(command)?;
        self.wake_plant.wake()
    }

    fn end_of_run(&mut self) -> Result<bool, TransportError> {
        if let Some(hs) = self.handshake_in.drain_newest()? {
            self.note_plant_handshake(hs);
        }
        Ok(self.end_of_run)
    }

    fn peer_status(&mut self) -> Result<PeerStatus, TransportError> {
        self.peer.status(self.frames_in.service())
    }

    fn transport_name(&self) -> &'static str {
        "shm"
    }
}
