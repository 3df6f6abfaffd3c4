//! The FSW child process of `sim run`: where its program comes from, starting it
//! with the run id, and ending it (wait with a time-out, then kill).

use super::UsageError;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

/// Environment variable carrying the run id to the FSW process.
pub const RUN_ID_ENV: &str = "ROTORSIM_RUN_ID";

/// Placeholder in `--fsw-cmd` replaced by the run id.
pub const RUN_ID_PLACEHOLDER: &str = "{run_id}";

/// A started FSW process.
pub struct FswProcess {
    child: Child,
    /// The command line, as started (program and arguments, shell-quoted).
    pub command_line: String,
}

impl FswProcess {
    /// Starts the bundled `fsw` binary that sits beside this executable.
    pub fn start_bundled(run_id: &str, wait_args: &[String]) -> anyhow::Result<Self> {
        let program = bundled_fsw_path()?;
        let mut args = vec!["--run-id".to_string(), run_id.to_string()];
        args.extend_from_slice(wait_args);
        Self::start(program.display().to_string(), args, run_id)
    }

    /// Starts `--fsw-cmd`'s program: the text is split like a POSIX shell line,
    /// `{run_id}` is replaced by the run id, which also goes in `ROTORSIM_RUN_ID`.
    pub fn start_command(command: &str, run_id: &str) -> anyhow::Result<Self> {
        let words = shlex::split(command).ok_or_else(|| {
            UsageError(format!(
                "--fsw-cmd {command:?}: unbalanced quotes; give \"PROGRAM ARGS\""
            ))
        })?;
        let mut words = words
            .into_iter()
            .map(|w| w.replace(RUN_ID_PLACEHOLDER, run_id));
        let program = words
            .next()
            .ok_or_else(|| UsageError("--fsw-cmd is empty; give \"PROGRAM ARGS\"".to_string()))?;
        Self::start(program, words.collect(), run_id)
    }

    fn start(program: String, args: Vec<String>, run_id: &str) -> anyhow::Result<Self> {
        let command_line = shlex::try_join(
            std::iter::once(program.as_str()).chain(args.iter().map(String::as_str)),
        )
        .unwrap_or_else(|_| format!("{program} {}", args.join(" ")));
        let child = Command::new(&program)
            .args(&args)
            .env(RUN_ID_ENV, run_id)
            .spawn()
            .map_err(|e| UsageError(format!("cannot start the FSW `{command_line}`: {e}")))?;
        Ok(Self {
            child,
            command_line,
        })
    }

    /// Process id of the child.
    pub fn pid(&self) -> u32 {
        self.child.id()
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

/// `fsw` beside the running executable (`target/<profile>/fsw`).
pub fn bundled_fsw_path() -> anyhow::Result<PathBuf> {
    let exe = std::env::current_exe()?;
    let path = exe.with_file_name(format!("fsw{}", std::env::consts::EXE_SUFFIX));
    if !path.exists() {
        return Err(UsageError(format!(
            "the flight software {} is not built: run `cargo build --release --workspace` \
             (or give --fsw-cmd, --fsw external or --fsw none)",
            path.display()
        ))
        .into());
    }
    Ok(path)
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

/// A fresh run id: `r<pid>-<ns since the epoch, base 36>`, at most 32 characters.
pub fn new_run_id() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let mut n = nanos;
    let mut digits = Vec::new();
    while n > 0 {
        digits.push(std::char::from_digit((n % 36) as u32, 36).unwrap_or('0'));
        n /= 36;
    }
    digits.reverse();
    let id: String = format!(
        "r{}-{}",
        std::process::id(),
        digits.iter().collect::<String>()
    );
    id.chars()
        .take(fsw_interface::service::RUN_ID_MAX_LEN)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let p = FswProcess::start_command("sh -c 'exit 7' {run_id}", "abc").unwrap();
        assert!(p.command_line.contains("abc"));
        let status = p.finish(Duration::from_secs(5)).unwrap();
        assert_eq!(exit_status_code(status), 7);
    }

    #[test]
    fn bad_fsw_cmd_is_a_usage_error() {
        for cmd in ["", "'unbalanced", "/nonexistent/program"] {
            let err = FswProcess::start_command(cmd, "abc").err().unwrap();
            assert!(err.is::<UsageError>(), "{cmd:?}: {err}");
        }
    }
}
