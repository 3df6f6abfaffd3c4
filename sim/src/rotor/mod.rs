//! Rotor geometry, mass and inertia, blade-element loads and inflow models.
//!
//! Pure functions over plain data, SI units, angles in radians.
//!
//! # Frames and signs
//! - Rotor (hub) frame: `x_r` = body x (forward), `y_r = -y_body`, `z_r = -z_body` = shaft, up.
//!   Blades turn counter-clockwise seen from above (positive about `z_r`) at `Omega > 0`.
//! - Azimuth `psi = 0`: blade pointing aft, radial unit vector `e_r = (-cos psi, -sin psi, 0)`,
//!   motion direction `e_t = z_r x e_r = (sin psi, -cos psi, 0)`; `psi = 90 deg` is the
//!   advancing side (blade toward `+y_body`). Stations `psi_k = 2 pi k / N_psi`.
//! - Element velocity relative to the air `V_el = v_hub_air + omega x (r e_r) + Omega r e_t`;
//!   `U_t = V_el . e_t`, `U_p = -V_el . z_r - v_i` (positive = air coming up through the disc,
//!   i.e. descent; the induced velocity `v_i > 0` is downward and reduces the upflow);
//!   `U_r` is ignored (independence principle). `phi = atan2(U_p, U_t)`, `alpha = theta + phi`
//!   looked up over the full circle, `theta(r) = collective + twist (r - root_cutout)`.
//! - Per unit span per blade `fn = (L U_t + D U_p)/U` along `z_r` (thrust),
//!   `ft = (L U_p - D U_t)/U` along `e_t`; moment about the hub `(r e_r) x (ft e_t + fn z_r)`;
//!   torque `Q = M_z = sum r ft` is positive when it accelerates the rotor (`dOmega/dt = Q/Izz`);
//!   autorotation is `Q = 0`. Power `Q Omega` is positive when the air drives the rotor.
//! - Span integration: trapezoidal rule on `elements` equally spaced radial NODES from the root
//!   cut-out to the tip inclusive; sum over the azimuth stations times `N_b / N_psi` (thesis Eq. 11).
//!   When the in-plane velocity and in-plane body rates are exactly zero, one azimuth is evaluated
//!   and multiplied (in-plane force and hub moments are then exactly zero).

pub mod bet;
mod error;
pub mod fast_math;
pub mod flap;
pub mod geometry;
pub mod hub;
pub mod inflow;
pub mod kinematics;
pub mod mass;
mod model;
pub mod roots;
pub mod tip_loss;

pub use error::RotorError;
pub use flap::RotorDofs;
pub use geometry::BladeGeometry;
pub use hub::{FlapHub, FlapHubParams, HubType};
pub use inflow::{Inflow, InflowState, StageInflow};
pub use mass::{BladeMass, HubMass, RotorMassProperties, rotor_mass_properties};
pub use model::{
    AirfoilSpan, DynamicLoads, ElementSample, MIN_DYNAMIC_AZIMUTHS, RotorLoads, RotorMesh,
    RotorModel, RotorOperatingPoint, SteadyRotor,
};
