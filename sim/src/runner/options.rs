//! [`RunOptions`]: everything about a run that is not in its scenario.

use super::Progress;
use super::clock::{Clock, SystemClock};
use super::closed_loop::LoopMode;
use super::fsw_process::FswOutput;
use crate::plant::summary::FswSourceName;
use fsw_interface::WaitPolicy;
use fsw_interface::cpu::CpuPair;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Where the flight software comes from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum FswSource {
    /// No flight software: open loop on the scenario's `[deployment]` schedule.
    None,
    /// The reference FSW's code in a thread of this process, over crossbeam channels.
    Inproc,
    /// The bundled `fsw` binary beside this executable, as a child process
    /// over shared memory (with the run's wait policy).
    #[default]
    Bundled,
    /// Another FSW program as a child process over shared memory: a command
    /// line split like a POSIX shell line, `{run_id}` replaced by the run id
    /// (also given in the environment variable `ROTORSIM_RUN_ID`).
    Command(String),
    /// An FSW started by someone else with the run id; the plant waits
    /// `fsw.handshake_timeout_s` for its handshake.
    External,
}

impl FswSource {
    /// The summary's name of this source.
    pub fn name(&self) -> FswSourceName {
        match self {
            FswSource::None => FswSourceName::None,
            FswSource::Inproc => FswSourceName::Inproc,
            FswSource::Bundled => FswSourceName::Child,
            FswSource::Command(_) => FswSourceName::Command,
            FswSource::External => FswSourceName::External,
        }
    }

    /// True with flight software in the loop.
    pub fn is_closed_loop(&self) -> bool {
        *self != FswSource::None
    }
}

/// Where a run's outputs go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Recording {
    /// The run folder: `telemetry.csv`, `events.csv`, `timing.csv` (closed
    /// loop), `summary.json` ([`super::recorder::FilesRecorder`]).
    Files(PathBuf),
    /// Nothing written: the summary in the report only.
    SummaryOnly,
    /// Rows and events kept in memory ([`super::RunReport::recorded`]).
    Memory,
}

/// CPU placement and scheduling of a closed-loop run (`sim run --cpus`,
/// `--rt-sched`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Placement {
    /// Pin the plant thread and the FSW (child process or thread) to these
    /// CPUs; an external FSW is not pinned. None: the scheduler places them.
    pub cpus: Option<CpuPair>,
    /// Ask for `SCHED_FIFO` for the plant thread and the FSW, and lock the
    /// plant's memory (`mlockall`); what is not permitted is reported through
    /// [`RunObserver::notice`] and the run goes on.
    pub realtime_scheduling: bool,
}

/// Hears about a run while it goes (from the thread running it).
pub trait RunObserver: Send + Sync {
    /// About once per wall-clock second.
    fn progress(&self, progress: &Progress) {
        let _ = progress;
    }
    /// The plant waits for an external FSW of run `run_id` for `timeout_s`.
    fn waiting_for_external_fsw(&self, run_id: &str, timeout_s: f64) {
        let _ = (run_id, timeout_s);
    }
    /// The in-process FSW thread ended with an error (the run goes on to its end).
    fn fsw_thread_error(&self, message: &str) {
        let _ = message;
    }
    /// A one-line notice (e.g. real-time scheduling not permitted); the run goes on.
    fn notice(&self, message: &str) {
        let _ = message;
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unobserved;

impl RunObserver for Unobserved {}

/// Everything about a run that is not in its scenario. [`RunOptions::default`]
/// is `sim run`'s default: the bundled FSW child, lockstep, the default wait
/// policy, a fresh run id, outputs in memory.
#[derive(Clone)]
pub struct RunOptions {
    /// Where the flight software comes from.
    pub fsw: FswSource,
    /// Lockstep or real time (closed loop only).
    pub loop_mode: LoopMode,
    /// How the plant (and the bundled FSW) wait for the peer.
    pub wait: WaitPolicy,
    /// Run id naming the shared-memory services (None: a fresh unique one).
    pub run_id: Option<String>,
    /// Where the outputs go.
    pub recording: Recording,
    /// The FSW child's own output.
    pub fsw_output: FswOutput,
    /// Set it to stop the run cleanly (outputs closed, FSW told, outcome
    /// `interrupted`); None: never stopped.
    pub stop: Option<Arc<AtomicBool>>,
    /// The clock that decides the time-outs.
    pub clock: Arc<dyn Clock>,
    /// Hears progress and notices.
    pub observer: Arc<dyn RunObserver>,
    /// CPU placement and scheduling of the plant and the FSW (closed loop only).
    pub placement: Placement,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            fsw: FswSource::default(),
            loop_mode: LoopMode::Lockstep,
            wait: WaitPolicy::default(),
            run_id: None,
            recording: Recording::Memory,
            fsw_output: FswOutput::default(),
            stop: None,
            clock: Arc::new(SystemClock),
            observer: Arc::new(Unobserved),
            placement: Placement::default(),
        }
    }
}

impl std::fmt::Debug for RunOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("fsw", &self.fsw)
            .field("loop_mode", &self.loop_mode)
            .field("wait", &self.wait)
            .field("run_id", &self.run_id)
            .field("recording", &self.recording)
            .field("fsw_output", &self.fsw_output)
            .field("clock", &self.clock)
            .field("placement", &self.placement)
            .finish_non_exhaustive()
    }
}
