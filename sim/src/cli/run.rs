//! `sim run`: one scenario end to end, open loop or with the flight software in
//! the loop (a child process over shared memory by default). A thin front end
//! of [`sim::runner::run`]: every flag is checked before anything is created.

use super::UsageError;
use super::int_arg::u64_in;
use super::wait_arg::WaitArgs;
use anyhow::Context;
use fsw_interface::cpu::CpuPair;
use sim::plant::summary::{Outcome, Summary};
use sim::runner::{
    FswOutput, FswSource, LoopMode, MAX_REALTIME_FACTOR, Placement, Progress, Recording,
    RunObserver, RunOptions,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Where the flight software comes from.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FswMode {
    /// The bundled `fsw` binary beside `sim`, started as a child process
    /// (with `--transport inproc`: the same FSW code in a thread).
    Child,
    /// An FSW started by hand with the printed run id; `sim` waits for its handshake.
    External,
    /// No flight software: open loop, the scenario's `[deployment]` schedule.
    None,
}

/// How plant and FSW exchange messages.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// iceoryx2 zero-copy shared memory between processes.
    Shm,
    /// crossbeam channels to an FSW thread inside `sim` (fast tests).
    Inproc,
}

/// Arguments of `sim run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Output folder (default: `out/<scenario name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Flight software: `child` (default) starts the `fsw` binary beside `sim`;
    /// `external` waits for one started by hand; `none` runs open loop.
    #[arg(long, value_enum, default_value = "child")]
    pub fsw: FswMode,
    /// Start this FSW program instead of the bundled one ("PROGRAM ARGS", split
    /// like a shell line; `{run_id}` is replaced by the run id, which is also in
    /// the environment variable ROTORSIM_RUN_ID).
    #[arg(long = "fsw-cmd", value_name = "\"PROGRAM ARGS\"")]
    pub fsw_cmd: Option<String>,
    /// Transport between plant and FSW.
    #[arg(long, value_enum, default_value = "shm")]
    pub transport: Transport,
    /// Real time instead of lockstep: pace the plant at FACTOR x wall time
    /// (default 1.0, allowed (0, 1000]), never wait for the FSW.
    #[arg(long, value_name = "FACTOR", num_args = 0..=1, default_missing_value = "1.0",
          allow_negative_numbers = true)]
    pub realtime: Option<f64>,
    /// Pin the plant thread and the FSW (child process or thread) to these CPUs
    /// (two numbers from the CPUs this process may run on, e.g. `0,1`).
    #[arg(long, value_name = "PLANT,FSW")]
    pub cpus: Option<String>,
    /// With --realtime: ask for SCHED_FIFO for the plant and the FSW and lock
    /// the plant's memory (mlockall); a one-line note says what is not permitted.
    #[arg(long = "rt-sched")]
    pub rt_sched: bool,
    /// Run id naming the shared-memory services (default: a fresh unique id).
    #[arg(long = "run-id")]
    pub run_id: Option<String>,
    /// How the plant waits for the FSW.
    #[command(flatten)]
    pub wait: WaitArgs,
    /// Fixed step, s (overrides `simulation.dt_s`).
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// End time, s (overrides `simulation.t_end_s`).
    #[arg(long = "t-end", allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Random seed (overrides `seed`; 0 ..= 2^64 - 1).
    #[arg(long, allow_negative_numbers = true, value_parser = u64_in(0, u64::MAX))]
    pub seed: Option<u64>,
    /// No progress lines on stderr, and the FSW child's output discarded.
    #[arg(long)]
    pub quiet: bool,
    /// Also draw `plot.png` (see `sim plot`) beside the outputs.
    #[arg(long)]
    pub plot: bool,
    /// `--set KEY=VALUE` scenario overrides.
    #[command(flatten)]
    pub set: super::check::SetArgs,
}

/// Runs the scenario, writes the outputs and prints where they are.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let mut options = run_options(args)?;
    let scenario = args.set.load(&args.scenario)?;
    let scenario = scenario.with_overrides(sim::scenario::Overrides {
        dt_s: args.dt,
        t_end_s: args.t_end,
        seed: args.seed,
    })?;
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    options.recording = Recording::Files(out_dir.clone());
    options.stop = Some(install_stop_flag()?);
    let report = sim::runner::run(&scenario, &options).map_err(|e| {
        if e.is_bad_input() {
            anyhow::Error::new(UsageError(e.to_string()))
        } else {
            anyhow::Error::new(e)
        }
    })?;
    let summary = &report.summary;
    eprintln!("{}", final_line(summary, &out_dir));
    if let Some(warning) = deadline_warning(summary) {
        eprintln!("{warning}");
    }
    super::plot::after_run(args.plot, &out_dir, &scenario, args.quiet)?;
    match summary.outcome {
        Outcome::Landed | Outcome::TimeLimit => Ok(()),
        Outcome::Interrupted => Err(Interrupted.into()),
        Outcome::FswLost => anyhow::bail!(
            "the flight software was lost at t = {:.3} s (see events.csv)",
            summary.sim_time_s
        ),
        Outcome::Error => anyhow::bail!(
            "the run stopped: {}",
            summary.error.as_deref().unwrap_or("unknown error")
        ),
    }
}

/// The run's options from the flags, every flag checked (nothing created yet).
fn run_options(args: &RunArgs) -> anyhow::Result<RunOptions> {
    check_flag_combination(args)?;
    let fsw = match (args.fsw, args.transport, &args.fsw_cmd) {
        (FswMode::None, _, _) => FswSource::None,
        (_, Transport::Inproc, _) => FswSource::Inproc,
        (FswMode::External, _, _) => FswSource::External,
        (FswMode::Child, _, Some(cmd)) => FswSource::Command(cmd.clone()),
        (FswMode::Child, _, None) => FswSource::Bundled,
    };
    if let Some(id) = &args.run_id {
        fsw_interface::validate_run_id(id)
            .map_err(|e| UsageError(format!("--run-id {id:?}: {e}")))?;
    }
    if let Some(cmd) = &args.fsw_cmd {
        sim::runner::FswCommand::parse(cmd, "check").map_err(|e| UsageError(e.to_string()))?;
    }
    Ok(RunOptions {
        fsw,
        loop_mode: loop_mode(args)?,
        wait: args.wait.policy()?,
        run_id: args.run_id.clone(),
        fsw_output: if args.quiet {
            FswOutput::Discard
        } else {
            FswOutput::Inherit
        },
        observer: Arc::new(CliObserver { quiet: args.quiet }),
        placement: Placement {
            cpus: args
                .cpus
                .as_deref()
                .map(|text| CpuPair::parse("--cpus", text))
                .transpose()
                .map_err(UsageError)?,
            realtime_scheduling: args.rt_sched,
        },
        ..RunOptions::default()
    })
}

/// The run was ended by SIGINT or SIGTERM (exit code 130, as shells report it).
#[derive(Debug, thiserror::Error)]
#[error("interrupted by SIGINT or SIGTERM; outputs written up to that point")]
pub struct Interrupted;

/// `baseline: landed at t = 59.03 s, ...; outputs in out/baseline`: the
/// outcome spelled as in `summary.json`.
fn final_line(summary: &Summary, out_dir: &Path) -> String {
    format!(
        "{}: {} at t = {:.2} s, {} steps in {:.2} s wall ({:.0}x real time); outputs in {}",
        summary.scenario,
        summary.outcome,
        summary.sim_time_s,
        summary.steps,
        summary.wall_time_s,
        summary.real_time_factor,
        out_dir.display()
    )
}

/// A warning when a real-time run missed deadlines (the counts).
fn deadline_warning(summary: &Summary) -> Option<String> {
    let timing = summary.timing.as_ref()?;
    (timing.deadline_misses > 0).then(|| {
        let share = 100.0 * timing.deadline_misses as f64 / summary.steps.max(1) as f64;
        format!(
            "warning: real time not kept: {} of {} steps missed their deadline ({share:.2} %), \
             {} late commands, {} lost frames (summary.json timing)",
            timing.deadline_misses, summary.steps, timing.late_commands, timing.lost_frames
        )
    })
}

fn check_flag_combination(args: &RunArgs) -> Result<(), UsageError> {
    let fsw_cmd = args.fsw_cmd.is_some();
    if fsw_cmd && args.fsw != FswMode::Child {
        return Err(UsageError(format!(
            "--fsw-cmd starts the FSW itself: it cannot be combined with --fsw {}",
            fsw_mode_name(args.fsw)
        )));
    }
    if args.transport == Transport::Inproc && (fsw_cmd || args.fsw == FswMode::External) {
        return Err(UsageError(
            "--transport inproc runs the bundled FSW in a thread: it cannot be combined with \
             --fsw-cmd or --fsw external"
                .to_string(),
        ));
    }
    if args.fsw == FswMode::None
        && (args.realtime.is_some() || args.run_id.is_some() || args.cpus.is_some())
    {
        return Err(UsageError(
            "--realtime, --run-id and --cpus need a flight software; not with --fsw none"
                .to_string(),
        ));
    }
    if args.rt_sched && args.realtime.is_none() {
        return Err(UsageError(
            "--rt-sched sets real-time scheduling for a --realtime run; give --realtime too"
                .to_string(),
        ));
    }
    Ok(())
}

fn fsw_mode_name(mode: FswMode) -> &'static str {
    match mode {
        FswMode::Child => "child",
        FswMode::External => "external",
        FswMode::None => "none",
    }
}

fn loop_mode(args: &RunArgs) -> Result<LoopMode, UsageError> {
    match args.realtime {
        None => Ok(LoopMode::Lockstep),
        Some(factor) if factor.is_finite() && factor > 0.0 && factor <= MAX_REALTIME_FACTOR => {
            Ok(LoopMode::RealTime { factor })
        }
        Some(factor) => Err(UsageError(format!(
            "--realtime {factor}: the real-time factor must be in (0, {MAX_REALTIME_FACTOR}]"
        ))),
    }
}

/// SIGINT and SIGTERM set the returned flag instead of killing the process, so
/// the run ends cleanly (outputs flushed, FSW told, shared memory released).
fn install_stop_flag() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("installing the SIGINT/SIGTERM handler")?;
    }
    Ok(stop)
}

/// Progress lines and notices on stderr.
struct CliObserver {
    quiet: bool,
}

impl RunObserver for CliObserver {
    fn progress(&self, p: &Progress) {
        if !self.quiet {
            eprintln!(
                "t = {:8.2} s  alt = {:9.1} m  vd = {:7.2} m/s  rotor = {:7.1} rpm",
                p.t_s, p.alt_m, p.vd_mps, p.rotor_rpm
            );
        }
    }

    fn waiting_for_external_fsw(&self, run_id: &str, timeout_s: f64) {
        eprintln!(
            "waiting for an external FSW (handshake time-out {timeout_s} s): start it with\n  \
             fsw --run-id {run_id}"
        );
    }

    fn fsw_thread_error(&self, message: &str) {
        eprintln!("fsw thread: {message}");
    }

    fn notice(&self, message: &str) {
        eprintln!("{message}");
    }
}
