//! The FSW child process of a run: where its program comes from, starting it
//! with the run id, and ending it (wait with a time-out, then kill).

use super::error::RunError;
use super::options::Placement;
use fsw_interface::WaitPolicy;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Environment variable carrying the run id to the FSW process.
pub const RUN_ID_ENV: &str = "ROTORSIM_RUN_ID";

/// Placeholder in `--fsw-cmd` replaced by the run id.
pub const RUN_ID_PLACEHOLDER: &str = "{run_id}";

/// What to do with the FSW process's own output (stdout and stderr).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FswOutput {
    /// The FSW writes to this process's stdout and stderr.
    #[default]
    Inherit,
    /// The FSW's output is discarded (`--quiet`).
    Discard,
}

/// The program and arguments of an FSW process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FswCommand {
    /// Program (a path, or a name looked up in `PATH`).
    pub program: String,
    /// Arguments.
    pub args: Vec<String>,
}

impl FswCommand {
    /// The bundled `fsw` binary (see [`bundled_fsw_path`]) for run `run_id`
    /// with the wait options `wait_args`.
    pub fn bundled(run_id: &str, wait_args: &[String]) -> Result<Self, RunError> {
        let program = bundled_fsw_path()?;
        let mut args = vec!["--run-id".to_string(), run_id.to_string()];
        args.extend_from_slice(wait_args);
        Ok(Self {
            program: program.display().to_string(),
            args,
        })
    }

    /// `--fsw-cmd`'s program: the text is split like a POSIX shell line and
    /// `{run_id}` is replaced by `run_id`. An empty or unbalanced text is an
    /// [`RunError::Options`] error.
    pub fn parse(command: &str, run_id: &str) -> Result<Self, RunError> {
        let words = shlex::split(command).ok_or_else(|| {
            RunError::Options(format!(
                "--fsw-cmd {command:?}: unbalanced quotes; give \"PROGRAM ARGS\""
            ))
        })?;
        let mut words = words
            .into_iter()
            .map(|w| w.replace(RUN_ID_PLACEHOLDER, run_id));
        let program = words.next().ok_or_else(|| {
            RunError::Options("--fsw-cmd is empty; give \"PROGRAM ARGS\"".to_string())
        })?;
        Ok(Self {
            program,
            args: words.collect(),
        })
    }

    /// The command line, shell-quoted.
    pub fn line(&self) -> String {
        shlex::try_join(
            std::iter::once(self.program.as_str()).chain(self.args.iter().map(String::as_str)),
        )
        .unwrap_or_else(|_| format!("{} {}", self.program, self.args.join(" ")))
    }
}

/// A started FSW process.
pub struct FswProcess {
    child: Child,
    command: FswCommand,
    run_id: String,
    output: FswOutput,
    placement: Placement,
    /// The command line, as started (program and arguments, shell-quoted).
    pub command_line: String,
}

impl std::fmt::Debug for FswProcess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "FswProcess({}, pid {})",
            self.command_line,
            self.child.id()
        )
    }
}

impl FswProcess {
    /// Starts `command` for run `run_id` (also given in `ROTORSIM_RUN_ID`).
    pub fn start(command: FswCommand, run_id: &str, output: FswOutput) -> Result<Self, RunError> {
        let command_line = command.line();
        let mut cmd = Command::new(&command.program);
        cmd.args(&command.args).env(RUN_ID_ENV, run_id);
        if output == FswOutput::Discard {
            cmd.stdout(Stdio::null()).stderr(Stdio::null());
        }
        let child = cmd.spawn().map_err(|e| {
            RunError::FswStart(format!("cannot start the FSW `{command_line}`: {e}"))
        })?;
        Ok(Self {
            child,
            command,
            run_id: run_id.to_string(),
            output,
            placement: Placement::default(),
            command_line,
        })
    }

    /// Pins the process and sets its scheduling per `placement`, now and after
    /// every [`Self::restart`]; returns what was not permitted.
    pub fn place(&mut self, placement: Placement) -> Vec<String> {
        self.placement = placement;
        super::placement::place_fsw_process(&placement, self.pid())
    }

    /// Starts the same command again, after ending this process (SIGKILL if
    /// it still runs).
    pub fn restart(&mut self) -> Result<(), RunError> {
        self.kill();
        let _ = self.child.wait();
        let placement = self.placement;
        *self = Self::start(self.command.clone(), &self.run_id, self.output)?;
        // Its notices were given at the first start.
        let _ = self.place(placement);
        Ok(())
    }

    /// Process id of the child.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Suspends the child (SIGSTOP).
    pub fn suspend(&self) -> Result<(), RunError> {
        self.signal(rustix::process::Signal::STOP)
    }

    /// Resumes a suspended child (SIGCONT).
    pub fn resume(&self) -> Result<(), RunError> {
        self.signal(rustix::process::Signal::CONT)
    }

    fn signal(&self, signal: rustix::process::Signal) -> Result<(), RunError> {
        let pid = i32::try_from(self.child.id())
            .ok()
            .and_then(rustix::process::Pid::from_raw)
            .ok_or_else(|| RunError::Loop(format!("FSW pid {} out of range", self.child.id())))?;
        rustix::process::kill_process(pid, signal)
            .map_err(|e| RunError::Loop(format!("signal {signal:?} to the FSW: {e}")))
    }

    /// Kills the child at once (SIGKILL); a child that already ended is fine.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
    }

    /// The exit status if the child has ended (without waiting).
    pub fn try_exit_status(&mut self) -> Option<ExitStatus> {
        self.child.try_wait().ok().flatten()
    }

    /// Waits up to `grace` for the child to exit on its own, then kills it; returns
    /// its exit status (None if it could not be read).
    pub fn finish(mut self, grace: Duration) -> Option<ExitStatus> {
        let deadline = Instant::now() + grace;
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return Some(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5));
                }
                Ok(None) => {
                    let _ = self.child.kill();
                    return self.child.wait().ok();
                }
                Err(_) => return None,
            }
        }
    }
}

/// The `--wait` / `--spin-us` arguments that give a peer process (the
/// bundled `fsw`, or the `sim latency` echo) the wait policy `policy`.
pub fn wait_args(policy: WaitPolicy) -> Vec<String> {
    let (name, spin) = match policy {
        WaitPolicy::Spin => ("spin", None),
        WaitPolicy::Block => ("block", None),
        WaitPolicy::Hybrid { spin } => ("hybrid", Some(spin)),
    };
    let mut args = vec!["--wait".to_string(), name.to_string()];
    if let Some(spin) = spin {
        args.extend(["--spin-us".to_string(), spin.as_micros().to_string()]);
    }
    args
}

/// `fsw` beside the running executable (`target/<profile>/fsw`), or one folder
/// up (a test executable in `target/<profile>/deps/` finds its profile's `fsw`).
pub fn bundled_fsw_path() -> Result<PathBuf, RunError> {
    let exe = std::env::current_exe()
        .map_err(|e| RunError::FswStart(format!("locating this executable: {e}")))?;
    let name = format!("fsw{}", std::env::consts::EXE_SUFFIX);
    let beside = exe.with_file_name(&name);
    let up = exe
        .parent()
        .and_then(|dir| dir.parent())
        .map(|dir| dir.join(&name));
    [Some(beside.clone()), up]
        .into_iter()
        .flatten()
        .find(|path| path.is_file())
        .ok_or_else(|| {
            RunError::Options(format!(
                "the flight software {} is not built: run `cargo build --release --workspace` \
                 (or give --fsw-cmd, --fsw external or --fsw none)",
                beside.display()
            ))
        })
}

/// Exit status as a number for `summary.json`: the exit code, or 128 + signal
/// number when a signal ended the process (as shells report it).
pub fn exit_status_code(status: ExitStatus) -> i32 {
    use std::os::unix::process::ExitStatusExt;
    status
        .code()
        .or_else(|| status.signal().map(|s| 128 + s))
        .unwrap_or(-1)
}

/// A fresh run id: `r<pid>-<n>-<ns since the epoch>` (the numbers in base 36,
/// `n` counting the ids made by this process, so runs started at the same
/// instant from several threads never share one), at most
/// [`fsw_interface::service::RUN_ID_MAX_LEN`] characters.
pub fn new_run_id() -> String {
    static MADE: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let count = MADE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let id = format!(
        "r{}-{}-{}",
        base36(u128::from(std::process::id())),
        base36(u128::from(count)),
        base36(nanos)
    );
    id.chars()
        .take(fsw_interface::service::RUN_ID_MAX_LEN)
        .collect()
}

/// `n` in base 36 (`0` for 0).
fn base36(mut n: u128) -> String {
    let mut digits = Vec::new();
    loop {
        digits.push(std::char::from_digit((n % 36) as u32, 36).unwrap_or('0'));
        n /= 36;
        if n == 0 {
            break;
        }
    }
    digits.iter().rev().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_ids_made_at_once_from_many_threads_are_distinct() {
        let threads: Vec<_> = (0..8)
            .map(|_| std::thread::spawn(|| (0..200).map(|_| new_run_id()).collect::<Vec<_>>()))
            .collect();
        let mut ids = std::collections::BTreeSet::new();
        for thread in threads {
            for id in thread.join().unwrap() {
                assert!(fsw_interface::validate_run_id(&id).is_ok(), "{id}");
                assert!(ids.insert(id.clone()), "{id} twice");
            }
        }
        assert_eq!(base36(0), "0");
        assert_eq!(base36(36), "10");
    }

    #[test]
    fn run_ids_are_valid_and_distinct() {
        let a = new_run_id();
        std::thread::sleep(Duration::from_millis(1));
        let b = new_run_id();
        assert!(fsw_interface::validate_run_id(&a).is_ok(), "{a}");
        assert_ne!(a, b);
    }

    #[test]
    fn fsw_cmd_substitutes_the_run_id() {
        let cmd = FswCommand::parse("sh -c 'exit 7' {run_id}", "abc").unwrap();
        let p = FswProcess::start(cmd, "abc", FswOutput::Inherit).unwrap();
        assert!(p.command_line.contains("abc"));
        let status = p.finish(Duration::from_secs(5)).unwrap();
        assert_eq!(exit_status_code(status), 7);
    }

    #[test]
    fn a_suspended_child_resumes_and_ends() {
        let cmd = FswCommand::parse("sh -c 'sleep 0.2; exit 3'", "abc").unwrap();
        let mut p = FswProcess::start(cmd, "abc", FswOutput::Inherit).unwrap();
        p.suspend().unwrap();
        std::thread::sleep(Duration::from_millis(400));
        assert!(
            p.try_exit_status().is_none(),
            "a stopped child does not end"
        );
        p.resume().unwrap();
        let status = p.finish(Duration::from_secs(5)).unwrap();
        assert_eq!(exit_status_code(status), 3);
    }

    #[test]
    fn bad_fsw_cmd_is_bad_input() {
        for cmd in ["", "'unbalanced"] {
            let err = FswCommand::parse(cmd, "abc").unwrap_err();
            assert!(err.is_bad_input(), "{cmd:?}: {err}");
        }
        let missing = FswCommand::parse("/nonexistent/program", "abc").unwrap();
        let err = FswProcess::start(missing, "abc", FswOutput::Inherit).unwrap_err();
        assert!(err.is_bad_input(), "{err}");
    }
}
