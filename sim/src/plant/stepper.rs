//! The mutable plant: state, step counter, actuators (collective, deployment)
//! and touchdown.
//!
//! Time is the integer step count; sim time = step * dt (no accumulated
//! floating-point clock). The collective is actuator state handed to the
//! derivative through its inputs.
//!
//! Open loop: the collective is the scenario's fixed value and the
//! `[deployment]` trigger releases the rotor. Closed loop
//! ([`Plant::into_commanded`]): the collective is the position of a
//! [`CollectiveServo`], stepped once at the start of every step from the
//! command in force ([`Plant::command_collective_rad`]), and the rotor is
//! released by a [`DeployLatch`] a fixed number of steps after
//! [`Plant::command_deploy`] (irreversibly).

use super::forces::{ForceReport, StageInputs, derivative};
use super::model::{DeployTrigger, PlantError, PlantModel};
use super::touchdown::{Touchdown, find_ground_crossing};
use crate::actuators::{CollectiveServo, DeployLatch};
use crate::dynamics::rk4_vehicle_step;
use crate::environment::Turbulence;
use crate::rotor::{InflowState, StageInflow};
use crate::vehicle::{StateVector, VehicleState};

/// What happened during one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepEvent {
    /// The rotor was released at the start of this step (release time, s).
    pub deployed_s: Option<f64>,
    /// The vehicle reached the ground within this step.
    pub touchdown: Option<Touchdown>,
}

/// Rotor load evaluations of a plant's steps and their inflow iterations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InflowCounts {
    /// Rotor load evaluations (one per RK4 stage with the rotor deployed).
    pub evaluations: u64,
    /// Their inflow iterations summed ([`crate::rotor::RotorLoads::inflow_iterations`]).
    pub inflow_iterations: u64,
}

/// The plant's evolving state.
#[derive(Debug)]
pub struct Plant {
    model: PlantModel,
    state: VehicleState,
    step: u64,
    release_s: Option<f64>,
    collective_rad: f64,
    commanded: Option<CommandedActuators>,
    /// Warm start of the inflow solve outside the steps (loads for the sensors and rows).
    inflow: InflowState,
    /// Warm starts of the inflow solve, one per RK4 stage.
    stage_inflow: StageInflow<4>,
    /// Rotor load evaluations of the steps so far and their inflow iterations.
    inflow_counts: InflowCounts,
    turbulence: Option<Turbulence>,
    last_report: ForceReport,
    /// Largest fraction of the rotor loads the unfold reaches (1: full).
    unfold_limit: f64,
}

/// The actuators for one step, from [`Plant::actuator_step`]: what
/// [`Plant::step_with`] applies (faults may change it in between).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorStep {
    /// Collective pitch acting over the step, rad (the servo position in
    /// closed loop, the scenario's fixed value in open loop).
    pub collective_rad: f64,
    /// The rotor is released at the start of this step (only the first
    /// release counts; a vehicle without a rotor ignores it).
    pub release_now: bool,
    /// Largest fraction of the rotor loads the unfold reaches, 0 ..= 1 (1:
    /// full; less: a partly unfolded rotor, the `partial` latch fault).
    pub unfold_limit: f64,
}

/// The closed loop's actuators.
#[derive(Clone, Copy, Debug)]
struct CommandedActuators {
    servo: CollectiveServo,
    latch: DeployLatch,
}

/// Unfold time used when a commanded deployment meets a scenario without a
/// `[deployment]` table, s (the scenario default of `deployment.unfold_time_s`).
pub const DEFAULT_UNFOLD_TIME_S: f64 = 0.5;

impl Plant {
    /// A plant at t = 0 in the model's initial state.
    pub fn new(model: PlantModel) -> Result<Self, PlantError> {
        let state = model.initial_state;
        let collective_rad = model.collective_rad;
        let mut turbulence = model.wind.turbulence().cloned();
        if let Some(turbulence) = turbulence.as_mut() {
            let height_m = state.altitude_m();
            turbulence.set_conditions(height_m, &model.wind.mean_ned_mps(height_m));
        }
        let mut plant = Self {
            model,
            state,
            step: 0,
            release_s: None,
            collective_rad,
            commanded: None,
            inflow: InflowState::default(),
            stage_inflow: StageInflow::default(),
            inflow_counts: InflowCounts::default(),
            turbulence,
            last_report: ForceReport::default(),
            unfold_limit: 1.0,
        };
        plant.refresh_report()?;
        Ok(plant)
    }

    /// The physical model.
    pub fn model(&self) -> &PlantModel {
        &self.model
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// Current sim time, s.
    pub fn time_s(&self) -> f64 {
        self.model.time_at_step_s(self.step)
    }

    /// Current state.
    pub fn state(&self) -> VehicleState {
        self.state
    }

    /// This plant under command: the collective follows `servo` (which should
    /// start at [`Plant::collective_rad`]) and the rotor is released by `latch`
    /// instead of the scenario's trigger; a deployment plan (the scenario's
    /// unfold time, or [`DEFAULT_UNFOLD_TIME_S`]) is added when the rotor has
    /// none. Any release already done by the trigger at step 0 is undone;
    /// after step 0 only the actuators are replaced.
    pub fn into_commanded(
        mut self,
        servo: CollectiveServo,
        latch: DeployLatch,
    ) -> Result<Self, PlantError> {
        self.commanded = Some(CommandedActuators { servo, latch });
        self.collective_rad = servo.position_rad();
        if self.step == 0 {
            self.release_s = None;
            if self.model.deployment.is_none() && self.model.rotor.is_some() {
                self.model.deployment = Some(super::model::DeploymentPlan {
                    trigger: DeployTrigger::Time(f64::INFINITY),
                    unfold_time_s: DEFAULT_UNFOLD_TIME_S,
                });
            }
            self.refresh_report()?;
        }
        Ok(self)
    }

    /// True when the actuators follow commands ([`Plant::into_commanded`]).
    pub fn is_commanded(&self) -> bool {
        self.commanded.is_some()
    }

    /// Fires the deploy latch at the current step (closed loop); returns the
    /// current time, s, when it fired now (None: fired before, already
    /// released, no rotor to release, or open loop). The release follows the latch delay; nothing
    /// undoes it.
    pub fn command_deploy(&mut self) -> Option<f64> {
        // A vehicle without a rotor has nothing to release: the request is ignored.
        if self.release_s.is_some() || self.model.rotor.is_none() {
            return None;
        }
        let step = self.step;
        let fired = self.commanded.as_mut()?.latch.fire(step);
        fired.then(|| self.time_s())
    }

    /// Time the deploy latch fired, s (closed loop, once fired).
    pub fn deploy_commanded_time_s(&self) -> Option<f64> {
        let fired = self.commanded.as_ref()?.latch.fired_step()?;
        Some(self.model.time_at_step_s(fired))
    }

    /// Sets the collective command in force from the next step on, rad (closed
    /// loop: the servo moves toward it; open loop: ignored, the collective is
    /// fixed). The caller validates it (see [`crate::actuators::validate_command`]);
    /// a non-finite value is refused and the previous command holds.
    pub fn command_collective_rad(
        &mut self,
        command_rad: f64,
    ) -> Result<(), crate::actuators::ServoError> {
        match self.commanded.as_mut() {
            Some(actuators) => actuators.servo.command(command_rad),
            None => Ok(()),
        }
    }

    /// The collective command in force, rad (closed loop only).
    pub fn collective_command_rad(&self) -> Option<f64> {
        self.commanded.as_ref().map(|a| a.servo.command_rad())
    }

    /// The collective servo (closed loop only).
    pub fn servo(&self) -> Option<&CollectiveServo> {
        self.commanded.as_ref().map(|a| &a.servo)
    }

    /// Current collective pitch (actuator position), rad.
    pub fn collective_rad(&self) -> f64 {
        self.collective_rad
    }

    /// Loads at the current state and actuator positions, evaluated on a copy
    /// of the inflow warm-start memory, so the trajectory is unchanged (used by
    /// the sensors).
    pub fn loads_now(&self) -> Result<ForceReport, PlantError> {
        let mut inflow = self.inflow.clone();
        let (_, report) = derivative(&self.model, self.stage_inputs(), &self.state, &mut inflow)?;
        Ok(report)
    }

    /// Rotor load evaluations of every RK4 stage of the steps so far and the inflow
    /// iterations they took (residual evaluations of the uniform-inflow solve).
    pub fn inflow_counts(&self) -> InflowCounts {
        self.inflow_counts
    }

    /// Rotor release time, s, once released.
    pub fn release_time_s(&self) -> Option<f64> {
        self.release_s
    }

    /// Loads at the state the last step started from (its first RK4 stage), or
    /// at the current state after [`Plant::new`] and [`Plant::refresh_report`].
    pub fn report(&self) -> &ForceReport {
        &self.last_report
    }

    /// Advances one fixed step: [`Plant::actuator_step`] then
    /// [`Plant::step_with`] its result unchanged.
    pub fn step(&mut self) -> Result<StepEvent, PlantError> {
        let actuators = self.actuator_step();
        self.step_with(actuators)
    }

    /// Steps the actuators for the coming step: in closed loop the servo
    /// moves (its new position acts over the whole step) and the latch may
    /// release the rotor; in open loop the collective is fixed and the
    /// `[deployment]` trigger may release it. Nothing is committed until
    /// [`Plant::step_with`], so a caller can change the result first (the
    /// actuator fault seam).
    pub fn actuator_step(&mut self) -> ActuatorStep {
        self.actuator_step_with(CollectiveServo::step)
    }

    /// [`Plant::actuator_step`] with the servo moved by `servo_step` (which
    /// returns the blade pitch acting over the step, rad): the seam of the
    /// servo faults (stuck, slow, hardover, offset).
    pub fn actuator_step_with(
        &mut self,
        servo_step: impl FnOnce(&mut CollectiveServo) -> f64,
    ) -> ActuatorStep {
        if let Some(actuators) = self.commanded.as_mut() {
            self.collective_rad = servo_step(&mut actuators.servo);
        }
        ActuatorStep {
            collective_rad: self.collective_rad,
            release_now: self.release_s.is_none() && self.deployment_due(),
            unfold_limit: self.unfold_limit,
        }
    }

    /// Advances one fixed step with `actuators` acting (the collective over
    /// the whole step; a release at the step's start when `release_now` and
    /// the rotor is still stowed); then RK4. The loads evaluated at the step's
    /// start state (its first RK4 stage) become [`Plant::report`], so logging
    /// the start state costs no extra evaluation.
    pub fn step_with(&mut self, actuators: ActuatorStep) -> Result<StepEvent, PlantError> {
        self.collective_rad = actuators.collective_rad;
        self.unfold_limit = actuators.unfold_limit.clamp(0.0, 1.0);
        let t0 = self.time_s();
        let deployed_now =
            (actuators.release_now && self.release_s.is_none() && self.model.rotor.is_some())
                .then_some(t0);
        if deployed_now.is_some() {
            self.release_s = deployed_now;
        }
        let dt = self.model.dt_s;
        let release_s = self.release_s;
        let collective_rad = self.collective_rad;
        let unfold_limit = self.unfold_limit;
        let turbulence_ned_mps = self.turbulence_ned_mps();
        let model = &self.model;
        let inflow = &mut self.inflow;
        let stage_inflow = &mut self.stage_inflow;
        let counts = &mut self.inflow_counts;
        let mut stage_index = 0;
        let mut first_report = None;
        let s0 = self.state;
        let s1 = rk4_vehicle_step(t0, &s0, dt, |t_s, stage: &VehicleState| {
            stage_inflow.shift_for_stage(stage_index, inflow);
            let (dx, report) = derivative(
                model,
                StageInputs {
                    t_s,
                    release_s,
                    collective_rad,
                    unfold_limit,
                    turbulence_ned_mps,
                },
                stage,
                inflow,
            )?;
            stage_inflow.record(stage_index, inflow);
            stage_index += 1;
            if let Some(rotor) = &report.rotor {
                counts.evaluations += 1;
                counts.inflow_iterations += u64::from(rotor.inflow_iterations);
            }
            first_report.get_or_insert(report);
            Ok::<_, PlantError>(dx)
        })?;
        self.state = s1;
        self.step += 1;
        self.advance_turbulence(t0, &s0, &s1);
        if let Some(report) = first_report {
            self.last_report = report;
        }
        Ok(StepEvent {
            deployed_s: deployed_now,
            touchdown: find_ground_crossing(&s0, &s1, t0, dt, 0.0),
        })
    }

    /// Loads at sim time `t_s` in `state` with the actuators as they are now
    /// (release time and collective), on a copy of the inflow warm-start
    /// memory: the trajectory is unchanged. Used for the touchdown row.
    pub fn loads_at(&self, t_s: f64, state: &VehicleState) -> Result<ForceReport, PlantError> {
        let mut inflow = self.inflow.clone();
        let inputs = StageInputs {
            t_s,
            ..self.stage_inputs()
        };
        let (_, report) = derivative(&self.model, inputs, state, &mut inflow)?;
        Ok(report)
    }

    /// Loads at the current state, evaluated afresh (one extra derivative call;
    /// used for the first and the last telemetry rows).
    pub fn refresh_report(&mut self) -> Result<(), PlantError> {
        let (_, report) = self.evaluate_now()?;
        self.last_report = report;
        Ok(())
    }

    /// True when the trigger (open loop) or the latch (closed loop) releases
    /// the rotor at the current step. A time trigger releases at the step
    /// nearest to its time (the release time reported is that step's time).
    fn deployment_due(&self) -> bool {
        if let Some(actuators) = &self.commanded {
            return actuators.latch.is_released_by(self.step);
        }
        let Some(plan) = self.model.deployment else {
            return false;
        };
        match plan.trigger {
            DeployTrigger::Time(at_s) => self.time_s() + 0.5 * self.model.dt_s >= at_s,
            DeployTrigger::Altitude(alt_m) => self.state.altitude_m() <= alt_m,
        }
    }

    fn stage_inputs(&self) -> StageInputs {
        StageInputs {
            t_s: self.time_s(),
            release_s: self.release_s,
            collective_rad: self.collective_rad,
            unfold_limit: self.unfold_limit,
            turbulence_ned_mps: self.turbulence_ned_mps(),
        }
    }

    /// The turbulence velocity of the current step, NED, m/s (zero without turbulence).
    fn turbulence_ned_mps(&self) -> nalgebra::Vector3<f64> {
        self.turbulence
            .as_ref()
            .map_or_else(nalgebra::Vector3::zeros, Turbulence::velocity_ned_mps)
    }

    /// Moves the frozen turbulence field by the distance flown through the air
    /// over the step from `s0` (at `t0_s`) to `s1`, then takes the levels and
    /// axes at `s1`.
    fn advance_turbulence(&mut self, t0_s: f64, s0: &VehicleState, s1: &VehicleState) {
        let Some(turbulence) = self.turbulence.as_mut() else {
            return;
        };
        let wind = &self.model.wind;
        let airspeed_mps = s0
            .air_velocity_ned_mps(&wind.wind_ned_mps(t0_s, s0.altitude_m()))
            .norm();
        turbulence.advance(self.model.dt_s, airspeed_mps);
        let height_m = s1.altitude_m();
        turbulence.set_conditions(height_m, &wind.mean_ned_mps(height_m));
    }

    fn evaluate_now(&mut self) -> Result<(StateVector, ForceReport), PlantError> {
        let inputs = self.stage_inputs();
        derivative(&self.model, inputs, &self.state, &mut self.inflow)
    }
}
