//! The plant: the fixed-step loop that ties the physics together.
//!
//! - [`model`]: the immutable physical model; [`build`] makes it from a scenario;
//! - [`forces`]: the derivative function (atmosphere, wind, drag, rotor, 6-DOF);
//! - [`stepper`]: the mutable plant state stepped by RK4, deployment and touchdown;
//! - [`run`]: the open-loop run writing telemetry, events and the summary;
//! - [`fsw_loop`]: the closed loop with flight software over a `PlantLink`.

pub mod build;
pub mod forces;
pub mod fsw_loop;
pub mod model;
pub mod run;
pub mod stepper;
pub mod summary;
pub mod touchdown;

pub use build::build_model;
pub use fsw_loop::{LoopConfig, LoopHooks, LoopMode, NoHooks, run_closed_loop};
pub use model::{PlantError, PlantModel};
pub use stepper::Plant;
