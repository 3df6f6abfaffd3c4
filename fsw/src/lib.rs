//! Reference recovery flight software.
//!
//! It sees the world only through `fsw_interface` messages and a
//! [`fsw_interface::FswLink`], so the same code runs as the `fsw` process (shared
//! memory) or in a thread of the plant (in-process transport).

pub mod app;

pub use app::{FswError, FswExit, FswOptions, run_flight_software};

/// Interface version this flight software speaks.
pub fn interface_version() -> u32 {
    fsw_interface::INTERFACE_VERSION
}
