//! Reference recovery flight software.
//!
//! It sees the world only through `fsw_interface` messages and a
//! [`fsw_interface::FswLink`], so the same code runs as the `fsw` process (shared
//! memory) or in a thread of the plant (in-process transport).
//!
//! Modules: [`baro`] (US76 pressure altitude), [`estimator`] (height and
//! vertical speed), [`sequencer`] (the [`Mode`] state machine), [`control`]
//! (actuator demands), [`rotor_speed`] (the rotor speed without a
//! tachometer), [`flight`] (one cycle: frame in, telemetry and command
//! out), [`params`] (the handshake's FSW parameters), [`app`] (the loop over a
//! link: handshake, frames, end of run, plant loss, stop).
//!
//! Conventions: SI units (m, s, Pa, rad), times in ns as in the messages,
//! vertical speed positive up.

pub mod app;
pub mod baro;
pub mod control;
pub mod estimator;
pub mod flare;
pub mod flight;
pub mod monitor;
pub mod params;
pub mod rotor_map;
pub mod rotor_speed;
pub mod sequencer;

pub use app::{
    FswError, FswExit, FswOptions, FswRunReport, PlantLoss, run_flight_software,
    run_flight_software_with_report,
};
pub use params::{FswParameters, ParameterError};
pub use sequencer::Mode;

/// Name of this flight software in its handshake answer.
pub const FSW_NAME: &str = "rotorsim-reference-fsw";
/// Version of this flight software in its handshake answer.
pub const FSW_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Interface version this flight software speaks.
pub fn interface_version() -> u32 {
    fsw_interface::INTERFACE_VERSION
}
