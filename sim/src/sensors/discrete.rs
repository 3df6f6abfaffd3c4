//! Sensors that read the actuator state: collective pitch feedback and the
//! deploy switch (exact, every frame).

use super::truth::Truth;
use fsw_interface::messages::{DEPLOY_SWITCH_DEPLOYED, DEPLOY_SWITCH_STOWED};

/// Collective pitch feedback: the actuator position, rad.
#[derive(Clone, Copy, Debug, Default)]
pub struct PitchFeedback;

impl PitchFeedback {
    /// Collective pitch, rad (`None` if not finite).
    pub fn sample(&mut self, truth: &Truth) -> Option<f64> {
        Some(truth.collective_rad).filter(|c| c.is_finite())
    }
}

/// Deploy switch: closed once the rotor is released.
#[derive(Clone, Copy, Debug, Default)]
pub struct DeploySwitch;

impl DeploySwitch {
    /// [`DEPLOY_SWITCH_DEPLOYED`] or [`DEPLOY_SWITCH_STOWED`].
    pub fn sample(&mut self, truth: &Truth) -> Option<u32> {
        Some(if truth.deployed {
            DEPLOY_SWITCH_DEPLOYED
        } else {
            DEPLOY_SWITCH_STOWED
        })
    }
}
