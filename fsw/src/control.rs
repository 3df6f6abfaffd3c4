//! The controller: from the sequencer mode to the actuator demands.
//!
//! Issue-4 behaviour: a fixed collective, `collective_hold_rad`, in every mode
//! (the rotor is stowed in ARMED, so the pitch only matters after deployment;
//! holding the same value avoids a step at deployment), and the deploy request
//! of the mode. The hold value was checked against the actuator range when the
//! parameters were adopted ([`crate::params::FswParameters`]), so no clamping
//! happens here. The rotor speed controller of the next issue replaces
//! [`Controller::collective_for_mode_rad`] in the modes after deployment.

use crate::params::FswParameters;
use crate::sequencer::Mode;
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE};

/// The actuator demands of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// Collective pitch command, rad.
    pub collective_cmd_rad: f64,
    /// `DEPLOY_REQUEST_NONE` or `DEPLOY_REQUEST_DEPLOY`.
    pub deploy_request: u8,
    /// Rotor speed set point, rad/s (published in the telemetry; 0 when no
    /// speed controller runs).
    pub rotor_speed_setpoint_radps: f64,
    /// Integral term of the rotor speed controller as collective pitch, rad
    /// (0 when no speed controller runs).
    pub integrator_rad: f64,
}

/// The fixed-collective controller.
#[derive(Debug, Clone)]
pub struct Controller {
    collective_hold_rad: f64,
}

impl Controller {
    /// A controller holding the validated `collective_hold_rad` of `params`.
    pub fn new(params: &FswParameters) -> Self {
        Self {
            collective_hold_rad: params.collective_hold_rad,
        }
    }

    /// Collective pitch commanded in `mode`, rad.
    pub fn collective_for_mode_rad(&self, mode: Mode) -> f64 {
        match mode {
            Mode::Armed | Mode::Deploy => self.collective_hold_rad,
        }
    }

    /// The demands for one frame in `mode`; `deploy_latched` is the sequencer's
    /// latched deploy request.
    pub fn command(&self, mode: Mode, deploy_latched: bool) -> ControlOutput {
        ControlOutput {
            collective_cmd_rad: self.collective_for_mode_rad(mode),
            deploy_request: if deploy_latched {
                DEPLOY_REQUEST_DEPLOY
            } else {
                DEPLOY_REQUEST_NONE
            },
            rotor_speed_setpoint_radps: 0.0,
            integrator_rad: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fsw_interface::Handshake;

    fn controller() -> Controller {
        let hs = Handshake {
            peer_timeout_ns: 1,
            ground_pressure_pa: 101_325.0,
            deploy_altitude_m: 500.0,
            deploy_max_dynamic_pressure_pa: f64::INFINITY,
            collective_hold_rad: 0.07,
            collective_min_rad: -0.1,
            collective_max_rad: 0.2,
            ..Handshake::default()
        };
        Controller::new(&FswParameters::from_handshake(&hs).unwrap())
    }

    #[test]
    fn holds_the_collective_and_follows_the_deploy_latch() {
        let c = controller();
        let armed = c.command(Mode::Armed, false);
        assert_eq!(armed.collective_cmd_rad, 0.07);
        assert_eq!(armed.deploy_request, DEPLOY_REQUEST_NONE);
        let deployed = c.command(Mode::Deploy, true);
        assert_eq!(deployed.collective_cmd_rad, 0.07);
        assert_eq!(deployed.deploy_request, DEPLOY_REQUEST_DEPLOY);
    }
}
