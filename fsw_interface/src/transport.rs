//! The link between plant and FSW, seen from each side, independent of the transport.
//!
//! Two implementations behave the same: [`crate::shm`] (iceoryx2 zero-copy shared
//! memory between processes, the default) and [`crate::inproc`] (crossbeam channels
//! between threads of one process, for fast tests). Code written against
//! [`PlantLink`] / [`FswLink`] runs unchanged on both.
//!
//! Protocol, per run:
//! 1. the plant publishes its [`Handshake`] (role plant, FSW parameters) on the
//!    plant handshake service (kept in history, so a late or rejoining FSW gets it);
//! 2. the FSW answers with its own [`Handshake`] (role FSW); each side checks the
//!    other with [`Handshake::check_compatible`];
//! 3. every FSW period the plant sends a [`SensorFrame`] k; the FSW answers with
//!    [`FswTelemetry`] then [`ActuatorCommand`] echoing k (telemetry first, so when the
//!    plant holds command k the telemetry of k is already there);
//! 4. at the end the plant sends a handshake with
//!    [`crate::messages::HANDSHAKE_FLAG_END_OF_RUN`]; the FSW exits cleanly.
//!
//! Receiving never blocks longer than the `timeout` given; waiting follows the
//! link's [`WaitPolicy`] (spin, then block on the peer's wake-up event).

use crate::messages::{ActuatorCommand, FswTelemetry, Handshake, SensorFrame};
use std::time::Duration;

/// How a side waits for the peer's next message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitPolicy {
    /// Busy-poll until the message or the timeout (lowest latency; on a 2-core
    /// machine it can starve the peer).
    Spin,
    /// Block on the peer's wake-up event at once (no CPU while waiting; costs a
    /// kernel wake-up, tens of microseconds).
    Block,
    /// Busy-poll for `spin`, then block for the rest of the timeout.
    Hybrid {
        /// Busy-poll budget before blocking.
        spin: Duration,
    },
}

impl WaitPolicy {
    /// Default spin budget of [`WaitPolicy::Hybrid`], us. 200 us covers the
    /// plant's compute between two frames in lockstep (10 steps of ~6 us on the
    /// baseline), so neither side pays a kernel wake-up per frame: with 50 us
    /// the FSW blocked every frame, the round trip was 16-20 us and shm cost
    /// ~24 % more wall time than inproc; with 200 us, 2 us and parity.
    pub const DEFAULT_SPIN_US: u64 = 200;
    /// [`WaitPolicy::DEFAULT_SPIN_US`] as a duration.
    pub const DEFAULT_SPIN: Duration = Duration::from_micros(Self::DEFAULT_SPIN_US);

    /// The default: [`WaitPolicy::Hybrid`] with [`WaitPolicy::DEFAULT_SPIN`].
    pub const fn default_hybrid() -> Self {
        WaitPolicy::Hybrid {
            spin: Self::DEFAULT_SPIN,
        }
    }

    /// Busy-poll budget of this policy within a wait of `timeout`.
    pub fn spin_budget(self, timeout: Duration) -> Duration {
        match self {
            WaitPolicy::Spin => timeout,
            WaitPolicy::Block => Duration::ZERO,
            WaitPolicy::Hybrid { spin } => spin.min(timeout),
        }
    }
}

impl Default for WaitPolicy {
    fn default() -> Self {
        Self::default_hybrid()
    }
}

/// Whether the peer process (or thread) still exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeerStatus {
    /// The peer is known and alive.
    Alive,
    /// The peer has not connected yet (no handshake seen, no node of its role).
    NotConnected,
    /// The peer was connected and is gone (process died, thread ended, node dead).
    Gone,
}

/// Failures of a transport. Time-outs are not errors: receivers return `Ok(None)`.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The run id is not valid for service names.
    #[error(transparent)]
    RunId(#[from] crate::service::RunIdError),
    /// Creating or opening a node or service failed.
    #[error("cannot open service {service}: {message}")]
    Open {
        /// Service name.
        service: String,
        /// The transport's own message.
        message: String,
    },
    /// Sending failed (e.g. shared memory exhausted).
    #[error("cannot send on {service}: {message}")]
    Send {
        /// Service name.
        service: String,
        /// The transport's own message.
        message: String,
    },
    /// Receiving or waiting failed.
    #[error("cannot receive on {service}: {message}")]
    Receive {
        /// Service name.
        service: String,
        /// The transport's own message.
        message: String,
    },
    /// The process got SIGINT or SIGTERM while waiting.
    #[error("termination requested (SIGINT or SIGTERM)")]
    Terminated,
}

/// The plant's end of the link.
pub trait PlantLink {
    /// Publishes the plant's handshake (also used for the end-of-run flag).
    fn send_handshake(&mut self, handshake: &Handshake) -> Result<(), TransportError>;
    /// The FSW's handshake, waiting up to `timeout` (`Ok(None)` on time-out).
    fn receive_handshake(&mut self, timeout: Duration)
    -> Result<Option<Handshake>, TransportError>;
    /// Publishes one sensor frame and wakes the FSW.
    fn send_frame(&mut self, frame: &SensorFrame) -> Result<(), TransportError>;
    /// The oldest unread command, waiting up to `timeout` (`Duration::ZERO`: poll once).
    fn receive_command(
        &mut self,
        timeout: Duration,
    ) -> Result<Option<ActuatorCommand>, TransportError>;
    /// The oldest unread FSW telemetry, without waiting.
    fn receive_telemetry(&mut self) -> Result<Option<FswTelemetry>, TransportError>;
    /// Whether the FSW is still there. May be slow (~100 us on shm): call it on a
    /// time-out, not every step.
    fn peer_status(&mut self) -> Result<PeerStatus, TransportError>;
    /// Name of the transport, for `summary.json` (`"shm"` or `"inproc"`).
    fn transport_name(&self) -> &'static str;
}

/// The flight software's end of the link.
pub trait FswLink {
    /// The plant's handshake, waiting up to `timeout` (`Ok(None)` on time-out).
    /// Returns the newest one, so an FSW joining late sees the current plant.
    fn receive_handshake(&mut self, timeout: Duration)
    -> Result<Option<Handshake>, TransportError>;
    /// Publishes the FSW's handshake answer.
    fn send_handshake(&mut self, handshake: &Handshake) -> Result<(), TransportError>;
    /// The oldest unread sensor frame, waiting up to `timeout`.
    fn receive_frame(&mut self, timeout: Duration) -> Result<Option<SensorFrame>, TransportError>;
    /// Publishes FSW telemetry (no wake-up; the command that follows wakes the plant).
    fn send_telemetry(&mut self, telemetry: &FswTelemetry) -> Result<(), TransportError>;
    /// Publishes a command and wakes the plant.
    fn send_command(&mut self, command: &ActuatorCommand) -> Result<(), TransportError>;
    /// True once the plant has announced the end of the run (a handshake with
    /// [`crate::messages::HANDSHAKE_FLAG_END_OF_RUN`]); polls without waiting.
    fn end_of_run(&mut self) -> Result<bool, TransportError>;
    /// Whether the plant is still there (slow on shm: call it on a time-out).
    fn peer_status(&mut self) -> Result<PeerStatus, TransportError>;
    /// Name of the transport (`"shm"` or `"inproc"`).
    fn transport_name(&self) -> &'static str;
}

/// `CLOCK_MONOTONIC` now, ns. All processes of one boot share this clock, so
/// the wall stamps of plant and FSW messages are comparable on one machine.
pub fn monotonic_now_ns() -> u64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::Monotonic);
    // tv_sec and tv_nsec of CLOCK_MONOTONIC are never negative.
    t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
}
