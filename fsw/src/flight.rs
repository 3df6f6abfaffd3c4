//! One FSW cycle, independent of any transport: sensor frame in, telemetry and
//! command out (estimate -> sequence -> control).
//!
//! [`FswTelemetry::spare`] carries, in this FSW: `[0]` the frame's own
//! barometric height above ground, m (0 when invalid); `[1]` 1 when the frame's
//! barometer was valid and used, else 0; `[2]` 1 once the estimator is
//! initialized, else 0; `[3]` unused (0).

use crate::baro::{BaroAltimeter, BaroError};
use crate::control::Controller;
use crate::estimator::{Estimator, EstimatorGains, GainsError};
use crate::params::FswParameters;
use crate::sequencer::{Mode, Sequencer, SequencerConfig, SequencerInput, Transition};
use fsw_interface::messages::{DEPLOY_SWITCH_DEPLOYED, VALID_BARO, VALID_DEPLOY_SWITCH};
use fsw_interface::{ActuatorCommand, FswTelemetry, SensorFrame};

/// Index in [`FswTelemetry::spare`] of the frame's barometric height above ground, m.
pub const SPARE_MEASURED_HEIGHT_M: usize = 0;
/// Index in [`FswTelemetry::spare`] of the barometer-used flag (1 or 0).
pub const SPARE_BARO_VALID: usize = 1;
/// Index in [`FswTelemetry::spare`] of the estimator-initialized flag (1 or 0).
pub const SPARE_ESTIMATOR_INITIALIZED: usize = 2;

/// Why the flight computer cannot be built from the adopted parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightSetupError {
    /// `ground_pressure_pa` is outside the barometric model.
    #[error("handshake parameter ground_pressure_pa: {0}")]
    GroundPressure(#[from] BaroError),
    /// The estimator gains are unstable.
    #[error(transparent)]
    Gains(#[from] GainsError),
}

/// The outputs of one cycle. The command's wall-clock stamps are left at 0 for
/// the caller (the transport loop) to fill.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleOutput {
    /// Telemetry to publish first.
    pub telemetry: FswTelemetry,
    /// Command to publish second.
    pub command: ActuatorCommand,
    /// The mode change of this frame, if any.
    pub transition: Option<Transition>,
}

/// Estimator, sequencer and controller of one run.
#[derive(Debug, Clone)]
pub struct FlightComputer {
    estimator: Estimator,
    sequencer: Sequencer,
    controller: Controller,
}

impl FlightComputer {
    /// The flight computer for validated `params`, with the default estimator gains.
    pub fn new(params: &FswParameters) -> Result<Self, FlightSetupError> {
        let altimeter = BaroAltimeter::new(params.ground_pressure_pa)?;
        Ok(Self {
            estimator: Estimator::new(altimeter, EstimatorGains::default())?,
            sequencer: Sequencer::new(SequencerConfig::from_parameters(params)),
            controller: Controller::new(params),
        })
    }

    /// Current sequencer mode.
    pub fn mode(&self) -> Mode {
        self.sequencer.mode()
    }

    /// Runs one cycle on `frame`.
    pub fn cycle(&mut self, frame: &SensorFrame) -> CycleOutput {
        let baro_pa = frame.is_valid(VALID_BARO).then_some(frame.baro_pressure_pa);
        let estimate = self.estimator.update(frame.sim_time_ns, baro_pa);
        let input = SequencerInput {
            estimate,
            deploy_switch_deployed: frame.is_valid(VALID_DEPLOY_SWITCH)
                && frame.deploy_switch_state == DEPLOY_SWITCH_DEPLOYED,
        };
        let transition = self.sequencer.step(&input);
        let mode = self.sequencer.mode();
        let control = self
            .controller
            .command(mode, self.sequencer.deploy_requested());
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let mut spare = [0.0; 4];
        spare[SPARE_MEASURED_HEIGHT_M] = estimate.measured_height_m.unwrap_or(0.0);
        spare[SPARE_BARO_VALID] = flag(estimate.baro_valid());
        spare[SPARE_ESTIMATOR_INITIALIZED] = flag(estimate.initialized);
        let telemetry = FswTelemetry {
            echoed_sequence: frame.sequence,
            estimated_altitude_m: estimate.height_above_ground_m,
            estimated_vertical_speed_up_mps: estimate.vertical_speed_up_mps,
            estimated_dynamic_pressure_pa: estimate.vertical_dynamic_pressure_pa,
            rotor_speed_setpoint_radps: control.rotor_speed_setpoint_radps,
            controller_integrator_rad: control.integrator_rad,
            spare,
            fsw_mode: mode.code(),
            mode_reason: 0,
        };
        let command = ActuatorCommand {
            echoed_sequence: frame.sequence,
            fsw_receive_wall_ns: 0,
            fsw_publish_wall_ns: 0,
            collective_cmd_rad: control.collective_cmd_rad,
            fsw_mode: mode.code(),
            deploy_request: control.deploy_request,
            _pad0: [0; 3],
        };
        CycleOutput {
            telemetry,
            command,
            transition,
        }
    }
}
