//! Contract between the plant (`sim`) and the recovery flight software (`fsw`).
//!
//! This crate depends on neither side. It holds the `#[repr(C)]` iceoryx2
//! message types ([`messages`]), the handshake check ([`handshake`]), the
//! per-run service names ([`service`]), the link traits ([`transport`]) with
//! their shared-memory ([`shm`]) and in-process ([`inproc`]) implementations,
//! latency statistics ([`timing`]) and CPU placement ([`cpu`]). The C layout of every message is in
//! `include/fsw_interface.h` (see [`C_HEADER`]); a test keeps the two identical.

pub mod cpu;
pub mod handshake;
pub mod inproc;
pub mod latency;
pub mod messages;
pub mod modes;
pub mod service;
pub mod shm;
pub mod spin;
pub mod timing;
pub mod transport;

pub use handshake::{HandshakeError, TableError};
pub use messages::{ActuatorCommand, FswTelemetry, Handshake, SensorFrame};
pub use service::{RunIdError, ServiceKind, service_name, validate_run_id};
pub use transport::{FswLink, PeerStatus, PlantLink, TransportError, WaitPolicy};

/// Version of the plant/FSW interface; both sides check it in the handshake.
/// Bump it (and the `::vN` suffix of every iceoryx2 type name) on any layout change.
pub const INTERFACE_VERSION: u32 = 4;

/// Text of the C header `include/fsw_interface.h` with the same message layouts.
pub const C_HEADER: &str = include_str!("../include/fsw_interface.h");
