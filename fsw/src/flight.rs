//! One FSW cycle, independent of any transport: sensor frame in, telemetry and
//! command out (sensor checks -> estimate -> sequence -> control).
//!
//! [`FswTelemetry::spare`] carries, in this FSW: `[0]` the frame's blended
//! height measurement (baro / altimeter), m (0 when none); `[1]` the estimated
//! time to impact, s (0 when not descending); `[2]` the estimator's vertical
//! acceleration bias correction, m/s^2; `[3]` the altimeter's weight in the
//! height measurement (0..=1). `mode_reason` is the reason code of the current
//! mode (kept while the mode lasts), or the `REASON_SENSOR_*` code of a sensor
//! fault the monitor ([`crate::monitor`]) found while this mode lasts.

use crate::baro::{BaroAltimeter, BaroError};
use crate::control::Controller;
use crate::estimator::{BARO_OFFSET_REPORT_M, Estimator, EstimatorInput, TimeConstantError};
use crate::monitor::{MonitorConfig, SensorMonitor};
use crate::params::{FswParameters, ParameterError};
use crate::rotor_speed::{RotorSpeedEstimator, RotorSpeedInput};
use crate::sequencer::{Mode, Sequencer, SequencerConfig, SequencerInput, Transition};
use fsw_interface::messages::{
    DEPLOY_SWITCH_DEPLOYED, VALID_ALTIMETER, VALID_BARO, VALID_DEPLOY_SWITCH, VALID_GNSS,
    VALID_IMU, VALID_PITCH_FEEDBACK, VALID_ROTOR_SPEED,
};
use fsw_interface::modes::REASON_SENSOR_BARO_OFFSET;
use fsw_interface::{ActuatorCommand, FswTelemetry, SensorFrame};

/// Index in [`FswTelemetry::spare`] of the frame's blended height measurement, m.
pub const SPARE_MEASURED_HEIGHT_M: usize = 0;
/// Index in [`FswTelemetry::spare`] of the estimated time to impact, s (0: not descending).
pub const SPARE_TIME_TO_IMPACT_S: usize = 1;
/// Index in [`FswTelemetry::spare`] of the vertical acceleration bias correction, m/s^2.
pub const SPARE_ACCEL_BIAS_MPS2: usize = 2;
/// Index in [`FswTelemetry::spare`] of the altimeter weight (0..=1).
pub const SPARE_ALTIMETER_WEIGHT: usize = 3;

/// Why the flight computer cannot be built from the adopted parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightSetupError {
    /// `ground_pressure_pa` is outside the barometric model.
    #[error("handshake parameter ground_pressure_pa: {0}")]
    GroundPressure(#[from] BaroError),
    /// The estimator time constant is unusable.
    #[error(transparent)]
    TimeConstant(#[from] TimeConstantError),
    /// A tuning slot is unusable.
    #[error(transparent)]
    Tuning(#[from] ParameterError),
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

/// Sensor monitor, estimator, sequencer and controller of one run.
#[derive(Debug, Clone)]
pub struct FlightComputer {
    monitor: SensorMonitor,
    baro: BaroAltimeter,
    estimator: Estimator,
    sequencer: Sequencer,
    controller: Controller,
    rotor_speed: RotorSpeedEstimator,
    /// The last collective command, rad.
    last_collective_cmd_rad: f64,
    /// The barometer's offset at the altimeter's acquisition was checked.
    baro_offset_checked: bool,
    /// The acceleration the last command should give (the estimator's input without IMU), m/s^2.
    expected_accel_up_mps2: Option<f64>,
    /// (height m, descent rate m/s) of the last initialized estimate (for the monitor).
    last_estimate: Option<(f64, f64)>,
    /// The last sensor fault detected and the mode it was detected in.
    sensor_fault: Option<(Mode, u32)>,
    /// Every sensor fault detected, in order: (sim time ns, code, text).
    sensor_faults: Vec<(u64, u32, String)>,
}

impl FlightComputer {
    /// The flight computer for validated `params` (frames every `period_s`).
    pub fn new(params: &FswParameters, period_s: f64) -> Result<Self, FlightSetupError> {
        let tuning = params.tuning();
        let altimeter = BaroAltimeter::new(params.ground_pressure_pa)?;
        Ok(Self {
            monitor: SensorMonitor::new(MonitorConfig {
                rotor_speed_max_radps: params.rotor_speed_max_radps,
            }),
            baro: altimeter.clone(),
            estimator: Estimator::new(altimeter, tuning.estimator_tau_s, period_s)?,
            sequencer: Sequencer::new(SequencerConfig::new(params, &tuning)),
            controller: Controller::new(params, &tuning),
            rotor_speed: RotorSpeedEstimator::new(),
            last_collective_cmd_rad: params.collective_hold_rad,
            expected_accel_up_mps2: None,
            baro_offset_checked: false,
            last_estimate: None,
            sensor_fault: None,
            sensor_faults: Vec::new(),
        })
    }

    /// Current sequencer mode.
    pub fn mode(&self) -> Mode {
        self.sequencer.mode()
    }

    /// Every sensor fault the monitor detected so far: (sim time ns,
    /// `REASON_SENSOR_*` code, text with the values and the fallback).
    pub fn sensor_faults(&self) -> &[(u64, u32, String)] {
        &self.sensor_faults
    }

    /// Runs one cycle on `frame`.
    pub fn cycle(&mut self, frame: &SensorFrame) -> CycleOutput {
        let baro = &self.baro;
        let screened = self.monitor.screen(frame, self.last_estimate, |p| {
            baro.height_above_ground_m(p).ok()
        });
        let frame = &screened.frame;
        let mode_before = self.sequencer.mode();
        for (code, text) in screened.new_faults {
            self.sensor_fault = Some((mode_before, code));
            self.sensor_faults.push((frame.sim_time_ns, code, text));
        }
        let valid = |bit| frame.is_valid(bit);
        let imu = valid(VALID_IMU).then_some(frame.imu_specific_force_body_mps2);
        let [vn, ve, _] = frame.gnss_velocity_ned_mps;
        let gnss_down_m = frame.gnss_position_ned_m[2];
        let estimate = self.estimator.update(&EstimatorInput {
            sim_time_ns: frame.sim_time_ns,
            baro_pressure_pa: valid(VALID_BARO).then_some(frame.baro_pressure_pa),
            imu_specific_force_z_mps2: imu.map(|f| f[2]),
            altimeter_range_m: valid(VALID_ALTIMETER).then_some(frame.altimeter_range_m),
            gnss_velocity_ne_mps: valid(VALID_GNSS).then_some([vn, ve]),
            gnss_height_m: valid(VALID_GNSS).then_some(-gnss_down_m),
            model_accel_up_mps2: self.expected_accel_up_mps2,
        });
        if self.estimator.altimeter_acquired() && !self.baro_offset_checked {
            self.baro_offset_checked = true;
            let offset_m = self.estimator.baro_offset_m();
            if offset_m.abs() > BARO_OFFSET_REPORT_M {
                let (size_m, side) = (offset_m.abs(), if offset_m > 0.0 { "low" } else { "high" });
                let text = format!(
                    "barometric height {size_m:.1} m {side} against the altimeter at its acquisition ({:.1} m): barometer re-referenced to it",
                    estimate.height_above_ground_m
                );
                self.sensor_fault = Some((mode_before, REASON_SENSOR_BARO_OFFSET));
                self.sensor_faults
                    .push((frame.sim_time_ns, REASON_SENSOR_BARO_OFFSET, text));
            }
        }
        let rotor_speed_radps = valid(VALID_ROTOR_SPEED)
            .then_some(frame.rotor_speed_radps)
            .filter(|w| w.is_finite());
        let deployed = !matches!(mode_before, Mode::Armed | Mode::Deploy);
        let rotor_speed_estimate_radps = deployed.then(|| {
            let collective_rad = valid(VALID_PITCH_FEEDBACK)
                .then_some(frame.collective_pitch_feedback_rad)
                .filter(|c| c.is_finite())
                .unwrap_or(self.last_collective_cmd_rad);
            self.rotor_speed.update(&RotorSpeedInput {
                sim_time_ns: frame.sim_time_ns,
                measured_radps: rotor_speed_radps,
                collective_rad,
                density_kgpm3: estimate.density_kgpm3,
                specific_force_z_mps2: imu.map(|f| f[2]),
                in_flare: mode_before == Mode::Flare,
            })
        });
        let input = SequencerInput {
            estimate,
            deploy_switch_deployed: valid(VALID_DEPLOY_SWITCH)
                && frame.deploy_switch_state == DEPLOY_SWITCH_DEPLOYED,
            rotor_speed_radps,
            specific_force_mps2: imu
                .map(|[x, y, z]| (x * x + y * y + z * z).sqrt())
                .filter(|f| f.is_finite()),
            rotor_speed_estimate_radps,
        };
        self.last_estimate = estimate.initialized.then_some((
            estimate.height_above_ground_m,
            -estimate.vertical_speed_up_mps,
        ));
        let transition = self.sequencer.step(&input);
        let mode = self.sequencer.mode();
        // A sensor fault is the reason shown while the mode it was found in lasts.
        let mode_reason = match self.sensor_fault {
            Some((fault_mode, code)) if fault_mode == mode => code,
            _ => self.sequencer.reason_code(),
        };
        let rates = frame.imu_rate_body_radps;
        self.controller
            .note_body_rates(valid(VALID_IMU).then_some(rates));
        self.controller.note_specific_force_z(imu.map(|f| f[2]));
        // SAFE and FLARE fly on the estimated rotor speed when the tachometer
        // is out; the governor only on a reading.
        let control_speed_radps = match mode {
            Mode::Safe | Mode::Flare => rotor_speed_radps.or(rotor_speed_estimate_radps),
            _ => rotor_speed_radps,
        };
        let control =
            self.controller
                .command(frame.sim_time_ns, mode, control_speed_radps, &estimate);
        self.last_collective_cmd_rad = control.collective_cmd_rad;
        self.monitor
            .note_collective_command(control.collective_cmd_rad);
        self.expected_accel_up_mps2 = control.expected_accel_up_mps2;
        let mut spare = [0.0; 4];
        spare[SPARE_MEASURED_HEIGHT_M] = estimate.measured_height_m.unwrap_or(0.0);
        spare[SPARE_TIME_TO_IMPACT_S] = estimate.time_to_impact_s().unwrap_or(0.0);
        spare[SPARE_ACCEL_BIAS_MPS2] = estimate.accel_bias_mps2;
        spare[SPARE_ALTIMETER_WEIGHT] = estimate.altimeter_weight;
        let telemetry = FswTelemetry {
            echoed_sequence: frame.sequence,
            estimated_altitude_m: estimate.height_above_ground_m,
            estimated_vertical_speed_up_mps: estimate.vertical_speed_up_mps,
            estimated_dynamic_pressure_pa: estimate.dynamic_pressure_pa,
            rotor_speed_setpoint_radps: control.rotor_speed_setpoint_radps,
            controller_integrator_rad: control.integrator_rad,
            spare,
            fsw_mode: mode.code(),
            mode_reason,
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
