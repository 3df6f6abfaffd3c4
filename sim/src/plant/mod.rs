//! The plant: the fixed-step loop that ties the physics together.
//!
//! - [`model`]: the immutable physical model; [`build`] makes it from a scenario;
//! - [`forces`]: the derivative function (atmosphere, wind, drag, rotor, 6-DOF);
//! - [`stepper`]: the mutable plant state stepped by RK4, deployment and touchdown;
//! - [`touchdown`]: the ground crossing inside a step;
//! - [`summary`]: `summary.json` and the statistics behind it.
//!
//! Runs (the loops, the FSW, the outputs) are [`crate::runner`]'s.

pub mod build;
pub mod forces;
pub mod model;
pub mod stepper;
pub mod summary;
pub mod touchdown;

pub use build::build_model;
pub use model::{PlantError, PlantModel};
pub use stepper::{ActuatorStep, InflowCounts, Plant, StepEvent};
