//! The closed loop: the plant stepping physics with flight software in the
//! loop over any [`PlantLink`] (shared memory or in-process).
//!
//! Per run: the plant sends its [`Handshake`] (rates and the scenario's `[fsw]`
//! parameters), waits `fsw.handshake_timeout_s` for the FSW's and checks it.
//! Every FSW period (at steps k = 0, n, 2n, ... with n = period / dt) it
//! publishes a [`fsw_interface::SensorFrame`] built from the truth by
//! [`crate::sensors`]; commands are validated by [`crate::actuators`] and act
//! from the first step at or after their reference time + the actuator latency.
//! A command in force drives the plant's actuators (`[actuators]`): the
//! collective servo moves toward its collective once per step (lag, rate
//! limit, hard stops), and its deploy request fires the release latch
//! (`deploy_commanded` event), which releases the rotor `latch_delay_s` later
//! (`deploy` event), irreversibly.
//!
//! - [`LoopMode::Lockstep`]: after publishing frame k the plant waits for the
//!   command echoing k (stale ones skipped; waits in slices of [`WAIT_SLICE`]
//!   checking the stop flag and the peer's liveness on each slice time-out).
//!   The latency counts from the frame's time. Everything in `telemetry.csv`
//!   is a function of sim state and message contents, so a run is
//!   bit-identical whatever the transport or machine load.
//! - [`LoopMode::RealTime`]: step k runs in its wall-clock slot (dt / factor
//!   long); the plant never waits, polls commands every step and applies the
//!   newest valid one, the latency counting from its arrival step.
//!
//! After `fsw.stale_frames` frames without a fresh valid command the plant
//! records `fsw_stale` (once per stretch; the vehicle flies on the last valid
//! command). The FSW is lost when it does not answer within `fsw.timeout_s`
//! (wall clock, read from the run's [`Clock`]) or its link reports
//! [`PeerStatus::Gone`]: an `fsw_lost` event, then the scenario's
//! `fsw.on_lost`: `abort` ends the run with [`Outcome::FswLost`]; `hold` keeps
//! the last valid command, deploys at once if the rotor is still stowed
//! (`safe_deploy` event), stops waiting, keeps publishing frames and polls
//! (without waiting) each frame for a new FSW handshake so a restarted FSW can
//! rejoin (`handshake` event with "rejoined"). At the end (any outcome, errors
//! included) the plant sends its handshake with the end-of-run flag.
//!
//! Outputs go to the run's [`Recorder`]: telemetry rows (with the command and
//! FSW columns), events and timing rows (one per frame: wall stamps, round
//! trip, FSW compute, late and lost flags). The summary adds the time in each
//! FSW mode (per step, from the mode the FSW last reported), the estimator
//! errors (per frame, the FSW telemetry against the truth at that frame) and
//! the rotor speed extremes after spin-up.

mod commands;
mod estimates;
mod frames;
mod handshake;
mod pacing;
mod stale;

use super::clock::Clock;
use super::driver::{StepDriver, StepEnd};
use super::error::RunError;
use super::hooks::{CommandFate, FswControl, StepHooks};
use super::recorder::Recorder;
use super::stats::RunStats;
use super::{RunInfo, RunObserver};
use crate::actuators::{ActuatorLimits, CollectiveServo, DeployLatch, ServoParams, latency_steps};
use crate::events::Event;
use crate::faults::{FaultInjector, FaultyLink, FswAction, InjectorSetup, TransitionKind};
use crate::plant::Plant;
use crate::plant::summary::{
    FswSourceName, FswSummary, LoopKind, ModeClock, ModeInForce, ModeNames, Outcome, Summary,
    TimingSummary, limits::LimitWatch,
};
use crate::plant::touchdown::Touchdown;
use crate::scenario::faults::FaultEvent;
use crate::scenario::{ActuatorsSpec, FaultsSpec, FswSpec, OnLost, Scenario};
use crate::sensors::{SensorSuite, Truth};
use commands::CommandState;
use estimates::EstimateCheck;
use frames::FrameTracker;
use fsw_interface::transport::monotonic_now_ns;
use fsw_interface::{Handshake, PeerStatus, PlantLink};
use handshake::{HandshakeWait, LoopRates};
use pacing::Pacer;

/// Real time: how long after publishing a frame the plant polls for its
/// answer instead of sleeping between steps, ns.
const ANSWER_POLL_WINDOW_NS: u64 = 2_000_000;
use stale::StaleWatch;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Longest single wait on the link before the loop checks for a stop request
/// and the peer's liveness.
pub const WAIT_SLICE: Duration = Duration::from_millis(100);

/// How the plant paces itself against the FSW.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopMode {
    /// Wait for the command answering each frame (deterministic).
    Lockstep,
    /// Run on the wall clock, `factor` times faster than real time (1.0: real
    /// time), never waiting for the FSW.
    RealTime {
        /// Sim seconds per wall second (finite, 0 < factor <= [`MAX_REALTIME_FACTOR`]).
        factor: f64,
    },
}

/// Largest real-time factor.
pub const MAX_REALTIME_FACTOR: f64 = 1000.0;

impl LoopMode {
    /// The summary's name of this mode.
    pub fn kind(self) -> LoopKind {
        match self {
            LoopMode::Lockstep => LoopKind::Lockstep,
            LoopMode::RealTime { .. } => LoopKind::Realtime,
        }
    }
}

/// Everything the closed loop needs from the scenario and the options.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LoopConfig {
    /// Lockstep or real time.
    pub mode: LoopMode,
    /// The scenario's `[fsw]` section.
    pub fsw: FswSpec,
    /// The scenario's `[actuators]` section.
    pub actuators: ActuatorsSpec,
    /// Run id sent in the handshake (a valid service run id).
    pub run_id: String,
    /// `summary.json` `fsw.mode`.
    pub source: FswSourceName,
    /// The scenario's `[sensors]` section.
    pub sensors: crate::sensors::SensorsSpec,
    /// The scenario seed (keys every sensor's noise stream).
    pub seed: u64,
    /// The scenario's `[[faults]]` timeline.
    pub faults: FaultsSpec,
}

impl LoopConfig {
    /// The configuration of `scenario` for a run `run_id` in `mode`.
    pub(crate) fn from_scenario(
        scenario: &Scenario,
        run_id: String,
        mode: LoopMode,
        source: FswSourceName,
    ) -> Self {
        Self {
            mode,
            fsw: scenario.fsw.clone(),
            actuators: scenario.actuators,
            run_id,
            source,
            sensors: scenario.sensors,
            seed: scenario.seed,
            faults: scenario.faults.clone(),
        }
    }
}

/// A closed loop checked against its plant, ready to run: nothing of it
/// can fail for bad input any more.
#[derive(Debug)]
pub(crate) struct Prepared {
    plant: Plant,
    rates: LoopRates,
    steps_per_period: u64,
    latency_steps: u64,
    sensors: SensorSuite,
    ours: Handshake,
    faults: FaultInjector,
}

/// Checks `config` against `plant` and builds what the loop needs: the
/// rates (the FSW period a whole multiple of the step), the servo and the
/// latch, the sensors and the handshake. Errors are [`RunError::Options`]
/// naming the key or option.
pub(crate) fn prepare(plant: Plant, config: &LoopConfig) -> Result<Prepared, RunError> {
    let dt_s = plant.model().dt_s;
    if let LoopMode::RealTime { factor } = config.mode
        && !(factor.is_finite() && factor > 0.0 && factor <= MAX_REALTIME_FACTOR)
    {
        return Err(RunError::Options(format!(
            "--realtime {factor}: the real-time factor must be in (0, {MAX_REALTIME_FACTOR}]"
        )));
    }
    let per_period = config.fsw.steps_per_period(dt_s).ok_or_else(|| {
        RunError::Options(format!(
            "fsw.period_s = {} s is not a whole multiple of the step dt = {dt_s} s \
             (simulation.dt_s or --dt); give a step that divides it, or another fsw.period_s",
            config.fsw.period_s.unwrap_or(f64::NAN)
        ))
    })?;
    let dt_ns = (dt_s * 1e9).round() as u64;
    let latency_ns = (config.fsw.actuator_latency_s * 1e9).round() as u64;
    let rates = LoopRates {
        dt_ns,
        period_ns: dt_ns * per_period,
        latency_ns,
        timeout_ns: (config.fsw.timeout_s * 1e9).round() as u64,
    };
    let spec = config.actuators.collective;
    let params = ServoParams {
        min_rad: spec.min_rad,
        max_rad: spec.max_rad,
        rate_limit_radps: spec.rate_limit_radps,
        time_constant_s: spec.time_constant_s,
    };
    let servo = CollectiveServo::new(params, dt_s, plant.collective_rad())
        .map_err(|err| RunError::Options(format!("[actuators.collective]: {err}")))?;
    let latch_ns = (config.actuators.deploy.latch_delay_s * 1e9).round() as u64;
    let latch = DeployLatch::new(latency_steps(latch_ns, dt_ns));
    let plant = plant.into_commanded(servo, latch)?;
    let setup = crate::sensors::SuiteSetup {
        seed: config.seed,
        ground_altitude_m: plant.model().ground_altitude_m,
        frame_period_ns: rates.period_ns,
    };
    let sensors = SensorSuite::new(&config.sensors, setup)
        .map_err(|e| RunError::Options(format!("[sensors]: {e}")))?;
    let ground_pressure_pa = crate::atmosphere::us76(plant.model().ground_altitude_m)
        .map_err(|source| crate::plant::PlantError::Atmosphere { t_s: 0.0, source })?
        .pressure_pa;
    let rotor_fitted = plant.model().rotor.is_some();
    let ours = handshake::plant_handshake(
        &config.run_id,
        &rates,
        &config.fsw,
        ground_pressure_pa,
        rotor_fitted,
    )?;
    if matches!(config.source, FswSourceName::Child | FswSourceName::Inproc) {
        handshake::check_for_reference_fsw(&ours)?;
    }
    let faults = FaultInjector::new(
        &config.faults,
        InjectorSetup {
            sensors: &config.sensors,
            seed: config.seed,
            dt_s,
            frame_period_ns: rates.period_ns,
            latch_delay_steps: latency_steps(latch_ns, dt_ns),
        },
    );
    Ok(Prepared {
        plant,
        rates,
        steps_per_period: per_period,
        latency_steps: latency_steps(latency_ns, dt_ns),
        sensors,
        ours,
        faults,
    })
}

/// What the closed loop acts through besides its link.
pub(crate) struct LoopIo<'a> {
    /// Where the outputs go.
    pub rec: &'a mut dyn Recorder,
    /// The fault seams.
    pub hooks: &'a mut dyn StepHooks,
    /// The FSW process or thread.
    pub fsw: &'a mut dyn FswControl,
    /// The clock of the time-outs.
    pub clock: &'a dyn Clock,
    /// Set to stop the run (SIGINT/SIGTERM or the caller).
    pub stop: &'a AtomicBool,
    /// Progress reports.
    pub observer: &'a dyn RunObserver,
}

/// Runs the prepared loop over `link` until touchdown, the time limit, the
/// loss of the FSW (policy abort), a stop request or an error. Returns the
/// summary (its outcome `error` with the message when the run failed) and
/// the error itself.
pub(crate) fn run_closed_loop<'a, L: PlantLink>(
    prepared: Prepared,
    link: &'a mut L,
    info: &RunInfo,
    config: &'a LoopConfig,
    io: LoopIo<'a>,
) -> (Summary, Option<RunError>) {
    let wall_start = Instant::now();
    let ours = prepared.ours;
    let link = FaultyLink::new(link, &config.faults, config.seed);
    let mut lp = Loop::new(prepared, link, config, io);
    let result = lp.run();
    let _ = lp.link.send_handshake(&handshake::end_of_run(&ours));
    let finished = lp.finish_frames();
    let (end, failure) = match result.and_then(|end| finished.map(|()| end)) {
        Ok(end) => (end, None),
        Err(err) => ((Outcome::Error, Some(err.to_string()), None), Some(err)),
    };
    let (outcome, error, touchdown) = end;
    let wall_time_s = wall_start.elapsed().as_secs_f64();
    let summary = lp.into_summary(info, outcome, error, touchdown, wall_time_s);
    (summary, failure)
}

/// Whether to go on after a frame.
enum Flow {
    Continue,
    Stop(Outcome, Option<String>),
}

/// How a lockstep wait for a command ended.
enum Answer {
    Answered,
    /// No answer will come (a link or FSW fault): go on without it.
    Withheld,
    Lost(String),
    Interrupted,
}

/// The running loop: plant, link, outputs and counters.
struct Loop<'a, L: PlantLink> {
    driver: StepDriver,
    link: FaultyLink<'a, L>,
    faults: FaultInjector,
    /// What the `after` triggers have seen: release latch fired, rotor
    /// released, the FSW mode last noted.
    fault_events: (bool, bool, Option<u32>),
    io: LoopIo<'a>,
    config: &'a LoopConfig,
    rates: LoopRates,
    steps_per_period: u64,
    ours: Handshake,
    frames: FrameTracker,
    sensors: SensorSuite,
    commands: CommandState,
    stale: StaleWatch,
    mode_clock: ModeClock,
    limits: LimitWatch,
    estimates: EstimateCheck,
    connected: bool,
    force_deploy: bool,
    handshake: Option<Handshake>,
    handshakes: u32,
    pacer: Option<Pacer>,
    deadline_misses: u64,
    last_contact: Instant,
    next_peer_check: Instant,
    fsw_lost_time_s: Option<f64>,
}

type End = (Outcome, Option<String>, Option<Touchdown>);

impl<'a, L: PlantLink> Loop<'a, L> {
    fn new(
        prepared: Prepared,
        link: FaultyLink<'a, L>,
        config: &'a LoopConfig,
        io: LoopIo<'a>,
    ) -> Self {
        let limits = ActuatorLimits {
            collective_min_rad: config.fsw.collective_min_rad,
            collective_max_rad: config.fsw.collective_max_rad,
        };
        let setpoint_rpm = config.fsw.rotor_speed_setpoint_radps / crate::units::RADPS_PER_RPM;
        let now = io.clock.now();
        Self {
            driver: StepDriver::new(
                prepared.plant,
                RunStats::with_spin_up_setpoint_rpm(setpoint_rpm),
            ),
            link,
            faults: prepared.faults,
            fault_events: (false, false, None),
            io,
            config,
            rates: prepared.rates,
            steps_per_period: prepared.steps_per_period,
            ours: prepared.ours,
            frames: FrameTracker::new(),
            sensors: prepared.sensors,
            commands: CommandState::new(limits, prepared.latency_steps),
            stale: StaleWatch::new(config.fsw.stale_frames),
            mode_clock: ModeClock::new(),
            limits: LimitWatch::new(&config.fsw),
            estimates: EstimateCheck::default(),
            connected: false,
            force_deploy: false,
            handshake: None,
            handshakes: 0,
            pacer: None,
            deadline_misses: 0,
            last_contact: now,
            next_peer_check: now,
            fsw_lost_time_s: None,
        }
    }

    fn plant(&self) -> &Plant {
        &self.driver.plant
    }

    fn stop_requested(&self) -> bool {
        self.io.stop.load(Ordering::Acquire)
    }

    fn record(&mut self, t_s: f64, event: Event, detail: &str) -> Result<(), RunError> {
        Ok(self.io.rec.record(t_s, event, detail)?)
    }

    fn run(&mut self) -> Result<End, RunError> {
        let mode = self.config.mode;
        let detail = format!(
            "closed loop, {}, run {}",
            mode.kind().as_str(),
            self.config.run_id
        );
        self.record(0.0, Event::Start, &detail)?;
        self.link.send_handshake(&self.ours)?;
        let timeout = Duration::from_secs_f64(self.config.fsw.handshake_timeout_s);
        let waited = handshake::await_fsw_handshake(
            &mut self.link,
            &self.ours,
            timeout,
            self.io.clock,
            self.io.stop,
            &mut *self.io.fsw,
        );
        match waited {
            Ok(HandshakeWait::Accepted(theirs)) => self.note_handshake(*theirs, 0.0, "")?,
            Ok(HandshakeWait::Interrupted) => {
                self.record(
                    0.0,
                    Event::Interrupted,
                    "stop requested while waiting for the FSW",
                )?;
                return self.stop(Outcome::Interrupted, None);
            }
            Err(err) => {
                self.record(0.0, Event::HandshakeFailed, &err.to_string())?;
                return Err(err);
            }
        }
        if let LoopMode::RealTime { factor } = mode {
            self.pacer = Some(Pacer::start(self.plant().model().dt_s, factor));
        }
        self.last_contact = self.io.clock.now();
        let mut next_progress = Instant::now() + Duration::from_secs(1);
        loop {
            let k = self.plant().step_count();
            self.wait_for_slot(k)?;
            if k >= self.plant().model().max_steps {
                let t_s = self.plant().time_s();
                self.record(t_s, Event::TimeLimit, "scenario end time reached")?;
                return self.stop(Outcome::TimeLimit, None);
            }
            let frame_step = k % self.steps_per_period == 0;
            if (frame_step || self.pacer.is_some()) && self.stop_requested() {
                let t_s = self.plant().time_s();
                self.record(t_s, Event::Interrupted, "stop requested (SIGINT/SIGTERM)")?;
                return self.stop(Outcome::Interrupted, None);
            }
            if let Some(flow) = self.fault_step(k)?
                && let Flow::Stop(outcome, error) = flow
            {
                return self.stop(outcome, error);
            }
            let t_s = self.plant().time_s();
            self.io
                .hooks
                .before_step(k, t_s, &mut *self.io.fsw, &mut *self.io.rec)?;
            if frame_step && let Flow::Stop(outcome, error) = self.frame_step(k)? {
                return self.stop(outcome, error);
            }
            if self.pacer.is_some() && self.connected {
                self.poll_commands(k)?;
            }
            if let Some(end) = self.physics_step(k)? {
                return Ok(end);
            }
            if let Some(pacer) = &self.pacer
                && pacer.missed_deadline(k)
            {
                self.deadline_misses += 1;
            }
            if Instant::now() >= next_progress {
                next_progress += Duration::from_secs(1);
                self.io.observer.progress(&self.driver.progress());
            }
        }
    }

    /// Applies due commands, steps the physics once and logs; `Some` ends the run.
    fn physics_step(&mut self, k: u64) -> Result<Option<End>, RunError> {
        self.apply_due(k)?;
        let mode = self.mode_in_force();
        let t0 = self.plant().time_s();
        let columns = self.columns();
        let command_deg = columns.cmd_collective_deg;
        let end = self.driver.step(
            &mut *self.io.rec,
            &mut *self.io.hooks,
            columns,
            Some(&mut self.faults),
        )?;
        if let ModeInForce::Reported(code) = mode {
            let dt_s = self.plant().time_s() - t0;
            let rpm = self.plant().state().rotor_speed_rpm();
            let spun_up = self.driver.stats.spun_up();
            self.limits
                .observe_step((t0, dt_s), code, command_deg, (rpm, spun_up));
        }
        match end {
            StepEnd::Continue => {
                self.mode_clock.tick(mode);
                Ok(None)
            }
            StepEnd::Landed(td) => {
                self.mode_clock.tick_partial(mode, td.time_s - t0);
                Ok(Some((Outcome::Landed, None, Some(*td))))
            }
            StepEnd::Failed(message) => Ok(Some((Outcome::Error, Some(message), None))),
        }
    }

    /// The mode the coming step runs in (the FSW's last report, or lost).
    fn mode_in_force(&self) -> ModeInForce {
        if self.connected {
            ModeInForce::Reported(self.commands.mode_in_force())
        } else {
            ModeInForce::Lost
        }
    }

    /// Puts the command due at step `k` in force: the servo's collective, and
    /// a deploy request fires the release latch (`deploy_commanded` event).
    fn apply_due(&mut self, k: u64) -> Result<(), RunError> {
        let mut deploy = std::mem::take(&mut self.force_deploy);
        if let Some(command) = self.commands.take_due(k) {
            if !self.faults.commands_ignored() {
                self.driver
                    .plant
                    .command_collective_rad(command.collective_rad)
                    .map_err(|err| RunError::Loop(err.to_string()))?;
            }
            deploy |= command.deploy;
        }
        if deploy && let Some(t_s) = self.driver.plant.command_deploy() {
            let latch_s = self.config.actuators.deploy.latch_delay_s;
            let detail = format!(
                "release latch fired; release after actuators.deploy.latch_delay_s = {latch_s} s"
            );
            self.record(t_s, Event::DeployCommanded, &detail)?;
        }
        Ok(())
    }

    /// Logs the row of the current state and ends the run with `outcome`.
    fn stop(&mut self, outcome: Outcome, error: Option<String>) -> Result<End, RunError> {
        let columns = self.columns();
        self.driver.log_current(&mut *self.io.rec, columns)?;
        Ok((outcome, error, None))
    }

    /// Publishes frame k and, in lockstep, waits for its answer.
    fn frame_step(&mut self, k: u64) -> Result<Flow, RunError> {
        if !self.connected {
            self.try_rejoin()?;
        }
        if let Err(err) = self.publish_frame(k)? {
            let t_s = self.plant().time_s();
            self.record(t_s, Event::Error, &err)?;
            return Ok(Flow::Stop(Outcome::Error, Some(err)));
        }
        if !self.connected {
            self.drain_link()?;
            return Ok(Flow::Continue);
        }
        let flow = match self.config.mode {
            LoopMode::Lockstep => match self.await_answer(k)? {
                Answer::Answered | Answer::Withheld => Flow::Continue,
                Answer::Lost(reason) => self.on_lost(&reason)?,
                Answer::Interrupted => {
                    let t_s = self.plant().time_s();
                    self.record(t_s, Event::Interrupted, "stop requested (SIGINT/SIGTERM)")?;
                    Flow::Stop(Outcome::Interrupted, None)
                }
            },
            LoopMode::RealTime { .. } => self.check_silence()?,
        };
        self.check_stale()?;
        Ok(flow)
    }

    /// `fsw_stale` once `fsw.stale_frames` frames have passed without a fresh
    /// valid command (while the FSW counts as connected).
    fn check_stale(&mut self) -> Result<(), RunError> {
        if !self.connected {
            return Ok(());
        }
        let fresh = self.commands.last_valid_sequence();
        if let Some(frames) = self.stale.frame_published(fresh) {
            let t_s = self.plant().time_s();
            let detail = format!(
                "no fresh valid command for {frames} frames (fsw.stale_frames = {}); \
                 the last valid command holds",
                self.config.fsw.stale_frames
            );
            self.record(t_s, Event::FswStale, &detail)?;
        }
        Ok(())
    }

    /// Builds frame k from the truth, passes it through
    /// [`StepHooks::sensor_frame`] and publishes it; `Ok(Err)` when the
    /// physics cannot evaluate the current state.
    fn publish_frame(&mut self, k: u64) -> Result<Result<(), String>, RunError> {
        let plant = &self.driver.plant;
        let report = match plant.loads_now() {
            Ok(report) => report,
            Err(err) => return Ok(Err(err.to_string())),
        };
        let state = plant.state();
        let t_s = plant.time_s();
        let deployed = plant.release_time_s().is_some();
        let truth = Truth::from_plant(&state, &report, plant.collective_rad(), deployed);
        let seq = self.frames.next_sequence();
        let mut frame = self.sensors.frame(seq, k * self.rates.dt_ns, &truth);
        self.faults.sensor_frame(&mut frame);
        self.io.hooks.sensor_frame(t_s, &mut frame);
        frame.plant_publish_wall_ns = monotonic_now_ns();
        self.link.send_frame(&frame)?;
        self.frames
            .published(seq, t_s, frame.plant_publish_wall_ns, &mut *self.io.rec)?;
        self.estimates.published(seq, t_s, &state);
        Ok(Ok(()))
    }

    /// The next command from the link, through [`StepHooks::command_received`]
    /// (a dropped one is skipped).
    fn receive_command(
        &mut self,
        timeout: Duration,
    ) -> Result<Option<fsw_interface::ActuatorCommand>, RunError> {
        let t_s = self.plant().time_s();
        loop {
            let Some(mut command) = self.link.receive_command(timeout)? else {
                return Ok(None);
            };
            if self.io.hooks.command_received(t_s, &mut command) == CommandFate::Keep {
                return Ok(Some(command));
            }
        }
    }

    /// Lockstep: waits for the command echoing the frame just published (or
    /// the older one a delaying link fault names; none when the frame or its
    /// answer will not come: [`FaultyLink::answer_expected`]).
    fn await_answer(&mut self, k: u64) -> Result<Answer, RunError> {
        let timeout = Duration::from_secs_f64(self.config.fsw.timeout_s);
        let deadline = self.io.clock.now() + timeout;
        loop {
            self.faults.sync_link(&mut self.link);
            let Some(seq) = self.link.answer_expected() else {
                return Ok(Answer::Withheld);
            };
            let left = deadline.saturating_duration_since(self.io.clock.now());
            let Some(command) = self.receive_command(WAIT_SLICE.min(left))? else {
                if self.stop_requested() {
                    return Ok(Answer::Interrupted);
                }
                if self.link.peer_status()? == PeerStatus::Gone {
                    return Ok(Answer::Lost("the FSW is gone (link peer dead)".to_string()));
                }
                if self.io.clock.now() >= deadline {
                    let reason = format!(
                        "no command for frame {seq} within fsw.timeout_s = {} s",
                        self.config.fsw.timeout_s
                    );
                    return Ok(Answer::Lost(reason));
                }
                continue;
            };
            // A delaying link fault may have moved the answer to an older frame.
            let seq = self.link.answer_expected().unwrap_or(seq);
            let receive_wall_ns = monotonic_now_ns();
            if command.echoed_sequence < seq {
                self.commands.stale += 1;
                continue;
            }
            let t_s = self.plant().time_s();
            self.commands
                .receive(&command, Some(seq), k, t_s, &mut *self.io.rec)?;
            if command.echoed_sequence == seq {
                self.frames
                    .answered(&command, receive_wall_ns, &mut *self.io.rec)?;
                self.take_telemetry(seq)?;
                self.last_contact = self.io.clock.now();
                return Ok(Answer::Answered);
            }
        }
    }

    /// Real time: waits for the slot of step `k`, reading commands as they
    /// arrive (so their receive stamps, and the round trips, are not rounded up
    /// to the next step; they still take effect from step `k` on, as if read then).
    fn wait_for_slot(&mut self, k: u64) -> Result<(), RunError> {
        let Some(pacer) = self.pacer else {
            return Ok(());
        };
        while let Some(remaining) = pacer.until_slot(k) {
            if self.connected {
                self.poll_commands(k)?;
            }
            // While an answer is due, poll instead of sleeping, so that its
            // receive stamp (the round trip) is not rounded up to the slot.
            let awaiting = self.connected
                && self
                    .frames
                    .awaiting_answer(monotonic_now_ns(), ANSWER_POLL_WINDOW_NS);
            if awaiting {
                std::hint::spin_loop();
            } else {
                pacer.pause(remaining);
            }
        }
        Ok(())
    }

    /// Real time: takes every command waiting, queueing each valid one to act
    /// `latency` after step `k` (the newest due one wins).
    fn poll_commands(&mut self, k: u64) -> Result<(), RunError> {
        let last = self.frames.last_published;
        while let Some(command) = self.receive_command(Duration::ZERO)? {
            let receive_wall_ns = monotonic_now_ns();
            self.last_contact = self.io.clock.now();
            if last.is_some_and(|l| command.echoed_sequence <= l) {
                self.frames
                    .answered(&command, receive_wall_ns, &mut *self.io.rec)?;
            }
            let t_s = self.plant().time_s();
            self.commands
                .receive(&command, last, k, t_s, &mut *self.io.rec)?;
        }
        if let Some(last) = last {
            self.take_telemetry(last)?;
        }
        Ok(())
    }

    /// Notes the FSW telemetry up to the one echoing `seq` (older ones are
    /// superseded; the FSW sends it before the command).
    fn take_telemetry(&mut self, seq: u64) -> Result<(), RunError> {
        while let Some(telemetry) = self.link.receive_telemetry()? {
            if telemetry.echoed_sequence > seq {
                break;
            }
            let t_s = self.plant().time_s();
            self.commands
                .note_telemetry(&telemetry, t_s, &mut *self.io.rec)?;
            self.estimates.telemetry(&telemetry);
            if telemetry.echoed_sequence == seq {
                break;
            }
        }
        Ok(())
    }

    /// Real time: the FSW is lost after `timeout_s` of silence, or at once when
    /// its link is gone (checked at most every [`WAIT_SLICE`] of silence).
    fn check_silence(&mut self) -> Result<Flow, RunError> {
        let now = self.io.clock.now();
        let silence = now.saturating_duration_since(self.last_contact);
        if silence.as_secs_f64() >= self.config.fsw.timeout_s {
            let reason = format!(
                "no command within fsw.timeout_s = {} s",
                self.config.fsw.timeout_s
            );
            return self.on_lost(&reason);
        }
        if silence >= WAIT_SLICE && now >= self.next_peer_check {
            self.next_peer_check = now + WAIT_SLICE;
            if self.link.peer_status()? == PeerStatus::Gone {
                return self.on_lost("the FSW is gone (link peer dead)");
            }
        }
        Ok(Flow::Continue)
    }

    /// The FSW is lost: event, then the scenario's policy.
    fn on_lost(&mut self, reason: &str) -> Result<Flow, RunError> {
        let t_s = self.plant().time_s();
        self.record(t_s, Event::FswLost, reason)?;
        self.faults.note_event(FaultEvent::FswLost);
        self.fsw_lost_time_s.get_or_insert(t_s);
        self.connected = false;
        match self.config.fsw.on_lost {
            OnLost::Abort => Ok(Flow::Stop(
                Outcome::FswLost,
                Some(format!("FSW lost: {reason}")),
            )),
            OnLost::Hold => {
                let plant = self.plant();
                let stowed = plant.release_time_s().is_none();
                if stowed && plant.deploy_commanded_time_s().is_none() {
                    self.force_deploy = true;
                    let detail =
                        "rotor still stowed: firing the release latch now (fsw.on_lost = hold)";
                    self.record(t_s, Event::SafeDeploy, detail)?;
                    self.faults.note_event(FaultEvent::SafeDeploy);
                }
                Ok(Flow::Continue)
            }
        }
    }

    /// While lost: a new compatible FSW handshake reconnects the loop.
    fn try_rejoin(&mut self) -> Result<(), RunError> {
        let Some(theirs) = self.link.receive_handshake(Duration::ZERO)? else {
            return Ok(());
        };
        let t_s = self.plant().time_s();
        match self.ours.check_compatible(&theirs) {
            Ok(()) => self.note_handshake(theirs, t_s, "rejoined: ")?,
            Err(err) => self.record(t_s, Event::HandshakeRejected, &err.to_string())?,
        }
        Ok(())
    }

    fn note_handshake(
        &mut self,
        theirs: Handshake,
        t_s: f64,
        prefix: &str,
    ) -> Result<(), RunError> {
        self.handshake = Some(theirs);
        self.handshakes += 1;
        self.commands
            .set_mode_names(ModeNames::new(theirs.mode_names()));
        self.connected = true;
        self.last_contact = self.io.clock.now();
        self.stale.reset(self.commands.last_valid_sequence());
        let detail = format!("{prefix}{}", handshake::describe(&theirs));
        self.record(t_s, Event::Handshake, &detail)
    }

    /// While lost: discards what a silent FSW may still send.
    fn drain_link(&mut self) -> Result<(), RunError> {
        while self.link.receive_command(Duration::ZERO)?.is_some() {}
        while self.link.receive_telemetry()?.is_some() {}
        Ok(())
    }

    /// Writes the frames never answered as lost.
    fn finish_frames(&mut self) -> Result<(), RunError> {
        Ok(self.frames.finish(&mut *self.io.rec)?)
    }

    fn into_summary(
        self,
        info: &RunInfo,
        outcome: Outcome,
        error: Option<String>,
        touchdown: Option<Touchdown>,
        wall_time_s: f64,
    ) -> Summary {
        let timing = TimingSummary {
            mode: self.config.mode.kind(),
            realtime_factor: match self.config.mode {
                LoopMode::RealTime { factor } => Some(factor),
                LoopMode::Lockstep => None,
            },
            transport: self.link.transport_name().to_string(),
            frames: self.frames.frames,
            answered_frames: self.frames.answered,
            rtt_us: self.frames.rtt.percentiles(),
            fsw_compute_us: self.frames.compute.percentiles(),
            deadline_misses: self.deadline_misses,
            late_commands: self.frames.late,
            lost_frames: self.frames.lost,
            rejected_commands: self.commands.rejected,
            stale_commands: self.commands.stale,
            stale_episodes: self.stale.episodes(),
            fsw_lost_time_s: self.fsw_lost_time_s,
        };
        let fsw = FswSummary {
            mode: self.config.source,
            handshake: self
                .handshake
                .map(|h| handshake::summarize(&h, self.handshakes)),
            ..FswSummary::default()
        };
        let dt_s = self.plant().model().dt_s;
        let mode_seconds = self.mode_clock.seconds(dt_s, self.commands.mode_names());
        // Only an FSW that says it sends estimates is judged on them.
        let estimator = self
            .handshake
            .filter(handshake::sends_estimates)
            .and_then(|_| self.estimates.errors().summary());
        let faults = self.faults.records();
        let limits = self.limits;
        let StepDriver { plant, stats, .. } = self.driver;
        let mut summary = stats.into_summary(info, &plant, outcome, error, touchdown, wall_time_s);
        summary.fsw = fsw;
        summary.timing = Some(timing);
        summary.time_in_mode_s = Some(mode_seconds);
        summary.estimator = estimator;
        summary.faults = faults;
        limits.fill(&mut summary);
        summary
    }

    /// The FSW and fault columns of the next telemetry row.
    fn columns(&self) -> crate::telemetry::FswColumns {
        let mut columns = self.commands.columns();
        columns.faults_active = self.faults.active_mask();
        columns
    }

    /// The fault timeline at the start of step `k`: the `after` triggers see
    /// what happened, then each start and end is recorded and acted on (the
    /// FSW process actions; a restart waits for the new FSW's handshake).
    fn fault_step(&mut self, k: u64) -> Result<Option<Flow>, RunError> {
        if self.faults.is_empty() {
            return Ok(None);
        }
        self.note_fault_events();
        let height_m = self.plant().state().altitude_m();
        let t_s = self.plant().time_s();
        for (transition, action) in self.faults.begin_step(k, height_m) {
            let event = match transition.kind {
                TransitionKind::Start => Event::FaultStart,
                TransitionKind::End => Event::FaultEnd,
            };
            let detail = self.faults.describe(transition.index);
            self.record(t_s, event, &detail)?;
            if let Some(action) = action
                && let Some(flow) = self.fsw_fault(action, &detail, t_s)?
            {
                return Ok(Some(flow));
            }
        }
        self.faults.sync_link(&mut self.link);
        Ok(None)
    }

    /// Notes the events `after = "<event>"` triggers wait for.
    fn note_fault_events(&mut self) {
        let plant = self.plant();
        let fired = plant.deploy_commanded_time_s().is_some();
        let released = plant.release_time_s().is_some();
        let mode = self.connected.then(|| self.commands.mode_in_force());
        if fired && !self.fault_events.0 {
            self.faults.note_event(FaultEvent::DeployCommanded);
        }
        if released && !self.fault_events.1 {
            self.faults.note_event(FaultEvent::Deploy);
        }
        if let Some(code) = mode
            && self.fault_events.2 != Some(code)
        {
            // A trigger names a mode: the FSW's code counts by the FSW's own name.
            let name = self.commands.mode_names().name(code);
            if let Some(shared) = fsw_interface::modes::mode_code(&name) {
                self.faults.note_event(FaultEvent::FswMode(shared));
            }
            self.fault_events.2 = Some(code);
        }
        self.fault_events.0 = fired;
        self.fault_events.1 = released;
    }

    /// Carries out an `fsw` fault's action on the FSW process.
    fn fsw_fault(
        &mut self,
        action: FswAction,
        detail: &str,
        t_s: f64,
    ) -> Result<Option<Flow>, RunError> {
        let fsw = &mut *self.io.fsw;
        let done = match action {
            FswAction::Kill => fsw.kill(),
            FswAction::Suspend => fsw.stop(),
            FswAction::Resume => fsw.resume(),
            FswAction::Restart => fsw.restart(),
        };
        if let Err(err) = done {
            let message = format!("{detail}: {err}");
            self.record(t_s, Event::Error, &message)?;
            return Ok(Some(Flow::Stop(Outcome::Error, Some(message))));
        }
        if matches!(action, FswAction::Kill | FswAction::Restart) {
            self.record(t_s, Event::FswKill, &format!("{detail}: SIGKILL sent"))?;
        }
        if action != FswAction::Restart {
            return Ok(None);
        }
        // The new FSW handshakes afresh; whatever the old one left is dropped.
        self.link.reset_commands();
        self.drain_link()?;
        self.connected = false;
        // The old FSW's node is gone: wait for the new one's handshake alone.
        let timeout = Duration::from_secs_f64(self.config.fsw.handshake_timeout_s);
        let deadline = self.io.clock.now() + timeout;
        loop {
            let slice = WAIT_SLICE.min(deadline.saturating_duration_since(self.io.clock.now()));
            if let Some(theirs) = self.link.receive_handshake(slice)? {
                if let Err(err) = self.ours.check_compatible(&theirs) {
                    let message = format!("{detail}: {err}");
                    self.record(t_s, Event::HandshakeFailed, &message)?;
                    return Ok(Some(Flow::Stop(Outcome::Error, Some(message))));
                }
                self.note_handshake(theirs, t_s, "restarted: ")?;
                return Ok(None);
            }
            if self.stop_requested() {
                self.record(
                    t_s,
                    Event::Interrupted,
                    "stop requested while waiting for the FSW",
                )?;
                return Ok(Some(Flow::Stop(Outcome::Interrupted, None)));
            }
            let failed = match self.io.fsw.exit_status() {
                Some(status) => Some(format!(
                    "the restarted FSW ended ({status}) before its handshake"
                )),
                None if self.io.clock.now() >= deadline => Some(format!(
                    "no handshake from the restarted FSW within fsw.handshake_timeout_s = {} s",
                    self.config.fsw.handshake_timeout_s
                )),
                None => None,
            };
            if let Some(reason) = failed {
                let message = format!("{detail}: {reason}");
                self.record(t_s, Event::HandshakeFailed, &message)?;
                return Ok(Some(Flow::Stop(Outcome::Error, Some(message))));
            }
        }
    }
}
