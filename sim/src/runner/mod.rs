//! One run as a library call: [`run`] does everything `sim run` does (the
//! FSW source, lockstep or real time, wait policy, run id, stop flag) with no
//! command-line type and no printing; progress goes to a [`RunObserver`].
//!
//! - [`options`]: [`RunOptions`], [`FswSource`], [`Recording`];
//! - [`recorder`]: where the outputs go (files, summary only, memory);
//! - [`hooks`]: the seams where faults plug in ([`StepHooks`], [`FswControl`]);
//! - [`clock`]: the clock that decides the time-outs (mockable);
//! - `driver`: the one step body of the open and the closed loop;
//! - [`closed_loop`] and `open_loop`: the two loops over that driver;
//! - [`fsw_process`]: the FSW child process.
//!
//! Order of a run: every check against the scenario first (model, FSW period
//! against the step, actuators, sensors, run id, FSW command line), so bad
//! input fails before anything starts ([`RunError::is_bad_input`]); then the
//! link and the FSW; then the recorder; then the loop. Once the loop started
//! the run always ends with a summary ([`Recorder::finish`]), whatever the
//! outcome: a failure is the summary's outcome `error` with its message, and
//! the typed error in [`RunReport::failure`].

pub mod clock;
pub mod closed_loop;
mod driver;
pub mod error;
pub mod fsw_process;
pub mod hooks;
mod log_schedule;
mod open_loop;
pub mod options;
mod placement;
pub mod recorder;
mod stats;

pub use clock::{Clock, MockClock, SystemClock};
pub use closed_loop::{LoopMode, MAX_REALTIME_FACTOR, WAIT_SLICE};
pub use error::RunError;
pub use fsw_process::{FswCommand, FswOutput, FswProcess, new_run_id};
pub use hooks::{CommandFate, FswControl, NoHooks, StepHooks};
pub use options::{FswSource, Placement, Recording, RunObserver, RunOptions, Unobserved};
pub use recorder::{FilesRecorder, MemoryRecorder, Recorded, Recorder, SummaryRecorder};

use crate::plant::summary::Summary;
use crate::plant::{Plant, build_model};
use crate::scenario::Scenario;
use closed_loop::{LoopConfig, LoopIo, Prepared};
use fsw_interface::PlantLink;
use fsw_process::exit_status_code;
use hooks::NoFswControl;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Progress of a run, reported about once per wall-clock second.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Sim time, s.
    pub t_s: f64,
    /// Geometric altitude, m.
    pub alt_m: f64,
    /// Downward speed, m/s.
    pub vd_mps: f64,
    /// Rotor speed, rpm.
    pub rotor_rpm: f64,
}

/// What a run that started leaves.
#[derive(Debug)]
pub struct RunReport {
    /// The summary (also in `summary.json` with [`Recording::Files`]).
    pub summary: Summary,
    /// Why the run failed, when its outcome is `error` because of the loop
    /// (a handshake failure, a transport error...); None otherwise.
    pub failure: Option<RunError>,
    /// Rows and events, with [`Recording::Memory`].
    pub recorded: Option<Recorded>,
    /// The run folder, with [`Recording::Files`].
    pub out_dir: Option<PathBuf>,
    /// The run id (closed loop).
    pub run_id: Option<String>,
}

/// Descriptive fields of the run copied into the summary.
#[derive(Clone, Debug)]
pub(crate) struct RunInfo {
    scenario: String,
    scenario_file: String,
    seed: u64,
    inflow: String,
}

impl RunInfo {
    fn of(scenario: &Scenario) -> Self {
        Self {
            scenario: scenario.name.clone(),
            scenario_file: scenario.source_path.display().to_string(),
            seed: scenario.seed,
            inflow: scenario
                .rotor
                .as_ref()
                .map_or("none".to_string(), |r| r.inflow.name().to_string()),
        }
    }
}

/// Runs `scenario` as `options` say. `Err` only when the run could not
/// start (see [`RunError::is_bad_input`]; nothing was written then);
/// otherwise the report, whatever the outcome.
pub fn run(scenario: &Scenario, options: &RunOptions) -> Result<RunReport, RunError> {
    run_with_hooks(scenario, options, &mut NoHooks)
}

/// [`run`] with `hooks` at the loop's seams (after the scenario's own
/// `[[faults]]`).
pub fn run_with_hooks(
    scenario: &Scenario,
    options: &RunOptions,
    hooks: &mut dyn StepHooks,
) -> Result<RunReport, RunError> {
    let mut output = Output::Builtin(options.recording.clone());
    run_into(scenario, options, hooks, &mut output)
}

/// [`run_with_hooks`] recording into `recorder` (whatever
/// [`RunOptions::recording`] says).
pub fn run_with_recorder(
    scenario: &Scenario,
    options: &RunOptions,
    hooks: &mut dyn StepHooks,
    recorder: &mut dyn Recorder,
) -> Result<RunReport, RunError> {
    let mut output = Output::Custom(recorder);
    run_into(scenario, options, hooks, &mut output)
}

/// Runs `scenario` in closed loop against an FSW the caller runs itself
/// behind `link` (any [`PlantLink`], e.g. a test FSW in a thread over
/// [`fsw_interface::inproc::link_pair`]); `fsw` is how the loop acts on it
/// (the kill fault). [`RunOptions::fsw`] only names the source in the
/// summary; the loop mode, run id, recording, stop flag, clock and observer
/// apply as in [`run`].
pub fn run_over_link<L: PlantLink>(
    scenario: &Scenario,
    options: &RunOptions,
    link: &mut L,
    fsw: &mut dyn FswControl,
    hooks: &mut dyn StepHooks,
) -> Result<RunReport, RunError> {
    let info = RunInfo::of(scenario);
    let plant = Plant::new(build_model(scenario)?)?;
    let never = AtomicBool::new(false);
    let stop: &AtomicBool = options.stop.as_deref().unwrap_or(&never);
    check_faults(scenario, options, true)?;
    let mut hooks = HooksRef(hooks);
    let run_id = resolve_run_id(options)?;
    let config = loop_config(scenario, options, run_id.clone());
    let prepared = closed_loop::prepare(plant, &config)?;
    for notice in placement::place_plant(&options.placement) {
        options.observer.notice(&notice);
    }
    let mut output = Output::Builtin(options.recording.clone());
    let mut made = output.make(true)?;
    let io = LoopIo {
        rec: made.recorder(),
        hooks: &mut hooks,
        fsw,
        clock: options.clock.as_ref(),
        stop,
        observer: options.observer.as_ref(),
    };
    let (summary, failure) = closed_loop::run_closed_loop(prepared, link, &info, &config, io);
    finish(made, summary, failure, Some(run_id))
}

/// Checks `scenario` against `options` as [`run`] would before starting
/// anything: `Ok` when [`run`] will start.
pub fn check(scenario: &Scenario, options: &RunOptions) -> Result<(), RunError> {
    let plant = Plant::new(build_model(scenario)?)?;
    check_faults(scenario, options, false)?;
    if options.fsw.is_closed_loop() {
        let run_id = resolve_run_id(options)?;
        let config = loop_config(scenario, options, run_id);
        closed_loop::prepare(plant, &config)?;
        if let FswSource::Command(line) = &options.fsw {
            FswCommand::parse(line, &config.run_id)?;
        }
    }
    Ok(())
}

/// The recorder a run writes to.
enum Output<'a> {
    Builtin(Recording),
    Custom(&'a mut dyn Recorder),
}

/// A recorder made for one run, and what it leaves in the report.
enum Made<'a> {
    Files(Box<FilesRecorder>),
    Summary(SummaryRecorder),
    Memory(MemoryRecorder),
    Custom(&'a mut dyn Recorder),
}

impl Made<'_> {
    fn recorder(&mut self) -> &mut dyn Recorder {
        match self {
            Made::Files(r) => r.as_mut(),
            Made::Summary(r) => r,
            Made::Memory(r) => r,
            Made::Custom(r) => &mut **r,
        }
    }
}

impl<'a> Output<'a> {
    fn make(&mut self, closed_loop: bool) -> Result<Made<'_>, RunError> {
        Ok(match self {
            Output::Builtin(Recording::Files(dir)) => {
                Made::Files(Box::new(FilesRecorder::create(dir, closed_loop)?))
            }
            Output::Builtin(Recording::SummaryOnly) => Made::Summary(SummaryRecorder),
            Output::Builtin(Recording::Memory) => Made::Memory(MemoryRecorder::new(closed_loop)),
            Output::Custom(r) => Made::Custom(&mut **r),
        })
    }
}

/// Faults act in the closed loop only, and the `fsw` ones on an FSW process
/// of the plant's own (`--fsw child` or `--fsw-cmd`, over shared memory), or
/// one the caller controls (`caller_controls_fsw`, [`run_over_link`]).
fn check_faults(
    scenario: &Scenario,
    options: &RunOptions,
    caller_controls_fsw: bool,
) -> Result<(), RunError> {
    let faults = &scenario.faults;
    if faults.is_empty() {
        return Ok(());
    }
    if !options.fsw.is_closed_loop() {
        return Err(RunError::Options(format!(
            "{}: [[faults]] act in the closed loop; --fsw none runs the open-loop \
             [deployment] schedule (allowed: a scenario without [[faults]], or an FSW in the loop)",
            scenario.source_path.display()
        )));
    }
    let own_process =
        caller_controls_fsw || matches!(options.fsw, FswSource::Bundled | FswSource::Command(_));
    if let Some(i) = faults
        .entries
        .iter()
        .position(|e| matches!(e.action, crate::scenario::FaultAction::Fsw(_)))
        && !own_process
    {
        let kind = faults.entries[i].action.kind_name();
        return Err(RunError::Options(format!(
            "{}: faults[{i}] (target \"fsw\", kind \"{kind}\") acts on an FSW process the plant \
             started itself (allowed: --fsw child or --fsw-cmd, over shared memory; not --fsw none, \
             --fsw external or --transport inproc)",
            scenario.source_path.display()
        )));
    }
    Ok(())
}

fn resolve_run_id(options: &RunOptions) -> Result<String, RunError> {
    match &options.run_id {
        Some(id) => {
            fsw_interface::validate_run_id(id)
                .map_err(|e| RunError::Options(format!("--run-id {id:?}: {e}")))?;
            Ok(id.clone())
        }
        None => Ok(new_run_id()),
    }
}

fn loop_config(scenario: &Scenario, options: &RunOptions, run_id: String) -> LoopConfig {
    LoopConfig::from_scenario(scenario, run_id, options.loop_mode, options.fsw.name())
}

fn run_into(
    scenario: &Scenario,
    options: &RunOptions,
    extra_hooks: &mut dyn StepHooks,
    output: &mut Output<'_>,
) -> Result<RunReport, RunError> {
    let info = RunInfo::of(scenario);
    let plant = Plant::new(build_model(scenario)?)?;
    let never = AtomicBool::new(false);
    let stop: &AtomicBool = options.stop.as_deref().unwrap_or(&never);
    check_faults(scenario, options, false)?;
    let mut hooks = HooksRef(extra_hooks);
    if !options.fsw.is_closed_loop() {
        let mut made = output.make(false)?;
        let rec = made.recorder();
        let observer = options.observer.as_ref();
        let (summary, failure) =
            open_loop::run_open_loop(plant, &info, rec, &mut hooks, stop, observer);
        return finish(made, summary, failure, None);
    }
    let run_id = resolve_run_id(options)?;
    let config = loop_config(scenario, options, run_id.clone());
    let prepared = closed_loop::prepare(plant, &config)?;
    for notice in placement::place_plant(&options.placement) {
        options.observer.notice(&notice);
    }
    let fsw_command = match &options.fsw {
        FswSource::Command(line) => Some(FswCommand::parse(line, &run_id)?),
        FswSource::Bundled => Some(FswCommand::bundled(
            &run_id,
            &fsw_process::wait_args(options.wait),
        )?),
        _ => None,
    };
    let parts = LoopParts {
        prepared,
        info: &info,
        config: &config,
        options,
        stop,
        hooks: &mut hooks,
    };
    let (made, summary, failure) = match options.fsw {
        FswSource::Inproc => run_inproc(parts, output)?,
        _ => run_shm(parts, fsw_command, output)?,
    };
    finish(made, summary, failure, Some(run_id))
}

/// Records the summary and makes the report.
fn finish(
    mut made: Made<'_>,
    summary: Summary,
    failure: Option<RunError>,
    run_id: Option<String>,
) -> Result<RunReport, RunError> {
    made.recorder().finish(&summary)?;
    let (recorded, out_dir) = match made {
        Made::Memory(m) => (Some(m.recorded), None),
        Made::Files(f) => (None, Some(f.dir().to_path_buf())),
        _ => (None, None),
    };
    Ok(RunReport {
        summary,
        failure,
        recorded,
        out_dir,
        run_id,
    })
}

/// The parts of a closed-loop run, whatever its transport.
struct LoopParts<'a> {
    prepared: Prepared,
    info: &'a RunInfo,
    config: &'a LoopConfig,
    options: &'a RunOptions,
    stop: &'a AtomicBool,
    hooks: &'a mut dyn StepHooks,
}

/// Grace time for the FSW to exit on its own after the end of the run.
const FSW_EXIT_GRACE: Duration = Duration::from_secs(3);

type LoopResult<'o> = (Made<'o>, Summary, Option<RunError>);

fn run_inproc<'o>(
    parts: LoopParts<'_>,
    output: &'o mut Output<'_>,
) -> Result<LoopResult<'o>, RunError> {
    let options = parts.options;
    let (mut link, fsw_link) = fsw_interface::inproc::link_pair(options.wait);
    let fsw_stop = Arc::new(AtomicBool::new(false));
    let mut fsw_options = fsw::FswOptions::new(&parts.config.run_id);
    fsw_options.stop = Arc::clone(&fsw_stop);
    let placement = options.placement;
    let observer = Arc::clone(&options.observer);
    let thread = std::thread::Builder::new()
        .name("fsw".to_string())
        .spawn(move || {
            for notice in placement::place_fsw_thread(&placement) {
                observer.notice(&notice);
            }
            let mut fsw_link = fsw_link;
            fsw::run_flight_software(&mut fsw_link, &fsw_options)
        })
        .map_err(|e| RunError::FswStart(format!("starting the FSW thread: {e}")))?;
    let mut control = ThreadControl {
        stop: Arc::clone(&fsw_stop),
    };
    let mut made = match output.make(true) {
        Ok(made) => made,
        Err(err) => {
            fsw_stop.store(true, Ordering::Release);
            drop(link);
            let _ = thread.join();
            return Err(err);
        }
    };
    let io = LoopIo {
        rec: made.recorder(),
        hooks: parts.hooks,
        fsw: &mut control,
        clock: options.clock.as_ref(),
        stop: parts.stop,
        observer: options.observer.as_ref(),
    };
    let (mut summary, failure) =
        closed_loop::run_closed_loop(parts.prepared, &mut link, parts.info, parts.config, io);
    drop(link);
    fsw_stop.store(true, Ordering::Release);
    summary.fsw.exit_status = match thread.join() {
        Ok(Ok(exit)) => Some(i32::from(exit.exit_code())),
        Ok(Err(e)) => {
            options.observer.fsw_thread_error(&e.to_string());
            Some(1)
        }
        Err(_) => Some(101),
    };
    Ok((made, summary, failure))
}

fn run_shm<'o>(
    parts: LoopParts<'_>,
    command: Option<FswCommand>,
    output: &'o mut Output<'_>,
) -> Result<LoopResult<'o>, RunError> {
    let options = parts.options;
    let run_id = &parts.config.run_id;
    let shm_config = fsw_interface::shm::ShmConfig::new(run_id, options.wait);
    let mut link = fsw_interface::shm::ShmPlantLink::open(&shm_config)?;
    let mut child = command
        .map(|c| FswProcess::start(c, run_id, options.fsw_output))
        .transpose()?;
    if let Some(child) = child.as_mut() {
        for notice in child.place(options.placement) {
            options.observer.notice(&notice);
        }
    }
    if child.is_none() {
        let timeout_s = parts.config.fsw.handshake_timeout_s;
        options.observer.waiting_for_external_fsw(run_id, timeout_s);
    }
    let mut made = match output.make(true) {
        Ok(made) => made,
        Err(err) => {
            if let Some(child) = child.as_mut() {
                child.kill();
            }
            return Err(err);
        }
    };
    let mut no_control = NoFswControl;
    let mut child_control;
    let fsw: &mut dyn FswControl = match child.as_mut() {
        Some(process) => {
            child_control = ChildControl { process };
            &mut child_control
        }
        None => &mut no_control,
    };
    let io = LoopIo {
        rec: made.recorder(),
        hooks: parts.hooks,
        fsw,
        clock: options.clock.as_ref(),
        stop: parts.stop,
        observer: options.observer.as_ref(),
    };
    let (mut summary, failure) =
        closed_loop::run_closed_loop(parts.prepared, &mut link, parts.info, parts.config, io);
    if let Some(child) = child {
        summary.fsw.command = Some(child.command_line.clone());
        summary.fsw.pid = Some(child.pid());
        summary.fsw.exit_status = child.finish(FSW_EXIT_GRACE).map(exit_status_code);
    }
    drop(link);
    Ok((made, summary, failure))
}

/// The in-process FSW thread: killing it sets its stop flag.
struct ThreadControl {
    stop: Arc<AtomicBool>,
}

impl FswControl for ThreadControl {
    fn kill(&mut self) -> Result<(), String> {
        self.stop.store(true, Ordering::Release);
        Ok(())
    }
}

/// An FSW child process.
struct ChildControl<'a> {
    process: &'a mut FswProcess,
}

impl FswControl for ChildControl<'_> {
    fn kill(&mut self) -> Result<(), String> {
        self.process.kill();
        Ok(())
    }

    fn stop(&mut self) -> Result<(), String> {
        self.process.suspend().map_err(|e| e.to_string())?;
        // Only once it is stopped can no frame published afterwards reach it.
        crate::faults::wait_until_stopped(self.process.pid()).map_err(|e| e.to_string())
    }

    fn resume(&mut self) -> Result<(), String> {
        self.process.resume().map_err(|e| e.to_string())
    }

    fn restart(&mut self) -> Result<(), String> {
        self.process.restart().map_err(|e| e.to_string())
    }

    fn exit_status(&mut self) -> Option<String> {
        let status = self.process.try_exit_status()?;
        Some(format!("exit status {}", exit_status_code(status)))
    }
}

/// A borrowed hook set, so it can sit in a pair with the scenario's own.
struct HooksRef<'a>(&'a mut dyn StepHooks);

impl StepHooks for HooksRef<'_> {
    fn before_step(
        &mut self,
        k: u64,
        t_s: f64,
        fsw: &mut dyn FswControl,
        rec: &mut dyn Recorder,
    ) -> Result<(), crate::telemetry::TelemetryError> {
        self.0.before_step(k, t_s, fsw, rec)
    }
    fn sensor_frame(&mut self, t_s: f64, frame: &mut fsw_interface::SensorFrame) {
        self.0.sensor_frame(t_s, frame);
    }
    fn command_received(
        &mut self,
        t_s: f64,
        command: &mut fsw_interface::ActuatorCommand,
    ) -> CommandFate {
        self.0.command_received(t_s, command)
    }
    fn actuators(&mut self, k: u64, t_s: f64, actuators: &mut crate::plant::ActuatorStep) {
        self.0.actuators(k, t_s, actuators);
    }
}
