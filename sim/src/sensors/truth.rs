//! The true quantities the sensors measure at one instant, as plain values.

use crate::plant::forces::ForceReport;
use crate::vehicle::VehicleState;

/// The truth at one instant (NED relative to the ground point below the
/// start, body FRD, SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Position, NED, m (down = minus the height above ground).
    pub position_ned_m: [f64; 3],
    /// Inertial velocity, NED, m/s.
    pub velocity_ned_mps: [f64; 3],
    /// Specific force (non-gravitational acceleration) in body axes, m/s^2.
    pub specific_force_body_mps2: [f64; 3],
    /// Body rates [p, q, r], rad/s.
    pub body_rates_radps: [f64; 3],
    /// Cosine of the angle between body +z (the altimeter's boresight) and
    /// NED down (1: level).
    pub body_z_down_cos: f64,
    /// Static pressure at the vehicle, Pa (`None`: no atmosphere sample).
    pub static_pressure_pa: Option<f64>,
    /// Rotor speed, rad/s.
    pub rotor_speed_radps: f64,
    /// Collective pitch actuator position, rad.
    pub collective_rad: f64,
    /// True once the rotor is released.
    pub deployed: bool,
}

impl Truth {
    /// The truth of the plant at `state` with its loads `report`.
    pub fn from_plant(
        state: &VehicleState,
        report: &ForceReport,
        collective_rad: f64,
        deployed: bool,
    ) -> Self {
        let f = report.specific_force_body_mps2;
        let w = state.body_rates_radps;
        let rotation = state.attitude_body_to_ned.to_rotation_matrix();
        Self {
            position_ned_m: state.position_ned_m.into(),
            velocity_ned_mps: state.velocity_ned_mps.into(),
            specific_force_body_mps2: [f.x, f.y, f.z],
            body_rates_radps: [w.x, w.y, w.z],
            body_z_down_cos: rotation.matrix()[(2, 2)],
            static_pressure_pa: report.air.map(|a| a.pressure_pa),
            rotor_speed_radps: state.rotor_speed_radps,
            collective_rad,
            deployed,
        }
    }

    /// A truth at rest: level at `height_m` above ground, 1 g specific force
    /// up, pressure `pressure_pa`, rotor stowed (for tests and tools).
    pub fn at_rest(height_m: f64, pressure_pa: f64) -> Self {
        Self {
            position_ned_m: [0.0, 0.0, -height_m],
            velocity_ned_mps: [0.0; 3],
            specific_force_body_mps2: [0.0, 0.0, -9.80665],
            body_rates_radps: [0.0; 3],
            body_z_down_cos: 1.0,
            static_pressure_pa: Some(pressure_pa),
            rotor_speed_radps: 0.0,
            collective_rad: 0.0,
            deployed: false,
        }
    }

    /// Height above ground, m.
    pub fn height_m(&self) -> f64 {
        -self.position_ned_m[2]
    }
}

/// `v` when every element is finite.
pub(crate) fn finite3(v: [f64; 3]) -> Option<[f64; 3]> {
    v.iter().all(|x| x.is_finite()).then_some(v)
}
