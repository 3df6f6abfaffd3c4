//! Where the plant and the FSW run: CPU pinning (`sched_setaffinity`) and, for
//! real time, `SCHED_FIFO` and locked memory (`mlockall`).
//!
//! Pinning the two sides of a link to different CPUs keeps them from sharing
//! one: two spinning waiters on one CPU hand it to each other through
//! `sched_yield`, a context switch per message (measured: 2 context switches
//! per round trip and a p50 of 11 us in-process, against about 1 us on two
//! CPUs). Real-time scheduling and locked memory need privileges
//! (`CAP_SYS_NICE`, `CAP_IPC_LOCK` or a raised `RLIMIT_MEMLOCK`); without them
//! the run goes on with a one-line notice.

use rustix::thread::{CpuSet, Pid, sched_getaffinity, sched_setaffinity};

/// The CPUs of the plant and of the FSW.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CpuPair {
    /// CPU of the plant thread.
    pub plant: usize,
    /// CPU of the FSW (child process or thread).
    pub fsw: usize,
}

impl CpuPair {
    /// Parses `PLANT,FSW` (two CPU numbers this process may run on, as
    /// [`allowed_cpus`] lists them). The error names `flag` and the allowed CPUs.
    pub fn parse(flag: &str, text: &str) -> Result<Self, String> {
        let allowed = allowed_cpus();
        let range = describe_cpus(&allowed);
        let bad = |why: &str| format!("{flag} {text}: {why} (allowed CPUs: {range})");
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let [plant, fsw] = parts.as_slice() else {
            return Err(bad("expected two CPU numbers PLANT,FSW"));
        };
        let cpu = |s: &str| -> Result<usize, String> {
            let n: usize = s
                .parse()
                .map_err(|_| bad(&format!("`{s}` is not a CPU number")))?;
            if allowed.contains(&n) {
                Ok(n)
            } else {
                Err(bad(&format!("CPU {n} is not one this process may run on")))
            }
        };
        Ok(Self {
            plant: cpu(plant)?,
            fsw: cpu(fsw)?,
        })
    }

    /// The first two CPUs this process may run on, if it may run on two.
    pub fn first_two_allowed() -> Option<Self> {
        match allowed_cpus().as_slice() {
            [plant, fsw, ..] => Some(Self {
                plant: *plant,
                fsw: *fsw,
            }),
            _ => None,
        }
    }
}

impl std::fmt::Display for CpuPair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{}", self.plant, self.fsw)
    }
}

/// The CPUs this process may run on (its affinity mask), ascending; `[0]` if
/// the mask cannot be read.
pub fn allowed_cpus() -> Vec<usize> {
    match sched_getaffinity(None) {
        Ok(set) => (0..CpuSet::MAX_CPU).filter(|&c| set.is_set(c)).collect(),
        Err(_) => vec![0],
    }
}

/// `0-3,6`-style text of a CPU list.
fn describe_cpus(cpus: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < cpus.len() {
        let start = cpus[i];
        while i + 1 < cpus.len() && cpus[i + 1] == cpus[i] + 1 {
            i += 1;
        }
        parts.push(if cpus[i] == start {
            start.to_string()
        } else {
            format!("{start}-{}", cpus[i])
        });
        i += 1;
    }
    parts.join(",")
}

fn single(cpu: usize) -> CpuSet {
    let mut set = CpuSet::new();
    set.set(cpu);
    set
}

/// Pins the calling thread to `cpu`.
pub fn pin_current_thread(cpu: usize) -> std::io::Result<()> {
    sched_setaffinity(None, &single(cpu)).map_err(std::io::Error::from)
}

/// Pins process (or thread) `pid` to `cpu`.
pub fn pin_process(pid: u32, cpu: usize) -> std::io::Result<()> {
    let pid = i32::try_from(pid)
        .ok()
        .and_then(Pid::from_raw)
        .ok_or_else(|| std::io::Error::other(format!("invalid pid {pid}")))?;
    sched_setaffinity(Some(pid), &single(cpu)).map_err(std::io::Error::from)
}

/// Priority asked for with `SCHED_FIFO` (of 1 ..= 99): above every normal
/// task, below the kernel's own real-time threads (50 and up).
pub const FIFO_PRIORITY: i32 = 10;

/// Puts process (or thread) `pid` under `SCHED_FIFO` at [`FIFO_PRIORITY`]
/// (None: the calling thread).
pub fn set_fifo_scheduling(pid: Option<u32>) -> std::io::Result<()> {
    let pid = match pid {
        None => 0,
        Some(p) => libc::pid_t::try_from(p)
            .map_err(|_| std::io::Error::other(format!("invalid pid {p}")))?,
    };
    let param = libc::sched_param {
        sched_priority: FIFO_PRIORITY,
    };
    // SAFETY: `param` is a valid, initialised `sched_param` that outlives the
    // call, which only reads it; any pid value is safe (an unknown one fails
    // with ESRCH).
    #[allow(unsafe_code)]
    let rc = unsafe { libc::sched_setscheduler(pid, libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// True when the calling thread runs under `SCHED_FIFO`.
pub fn current_thread_is_fifo() -> bool {
    // SAFETY: takes and returns plain integers; pid 0 is the calling thread.
    #[allow(unsafe_code)]
    let policy = unsafe { libc::sched_getscheduler(0) };
    policy == libc::SCHED_FIFO
}

/// Locks the process's current and future pages in memory.
pub fn lock_memory() -> std::io::Result<()> {
    use rustix::mm::{MlockAllFlags, mlockall};
    mlockall(MlockAllFlags::CURRENT | MlockAllFlags::FUTURE).map_err(std::io::Error::from)
}

/// Puts the calling thread under `SCHED_FIFO` and locks the process's memory;
/// returns what was not permitted, one line each naming `who` (empty: all done).
pub fn prepare_realtime_thread(who: &str) -> Vec<String> {
    let mut notices = Vec::new();
    if let Err(e) = set_fifo_scheduling(None) {
        notices.push(format!(
            "note: {who}: SCHED_FIFO not permitted ({e}); running under the normal scheduler"
        ));
    }
    if let Err(e) = lock_memory() {
        notices.push(format!(
            "note: {who}: mlockall not permitted ({e}); memory may page"
        ));
    }
    notices
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_lists_are_written_as_ranges() {
        assert_eq!(describe_cpus(&[0, 1, 2, 3, 6, 8, 9]), "0-3,6,8-9");
        assert_eq!(describe_cpus(&[1]), "1");
    }

    #[test]
    fn bad_cpu_pairs_name_the_flag_and_the_allowed_cpus() {
        let allowed = describe_cpus(&allowed_cpus());
        for text in ["0", "0,1,2", "a,0", "-1,0", "100000,0"] {
            let err = CpuPair::parse("--cpus", text).unwrap_err();
            assert!(err.starts_with(&format!("--cpus {text}: ")), "{err}");
            assert!(
                err.ends_with(&format!("(allowed CPUs: {allowed})")),
                "{err}"
            );
        }
        let first = allowed_cpus()[0];
        let pair = CpuPair::parse("--cpus", &format!("{first},{first}")).unwrap();
        assert_eq!((pair.plant, pair.fsw), (first, first));
    }

    #[test]
    fn a_pinned_thread_runs_on_its_cpu() {
        let cpu = *allowed_cpus().last().unwrap();
        std::thread::spawn(move || {
            pin_current_thread(cpu).unwrap();
            assert_eq!(rustix::thread::sched_getcpu(), cpu);
            let set = sched_getaffinity(None).unwrap();
            assert_eq!(set.count(), 1);
            assert!(set.is_set(cpu));
        })
        .join()
        .unwrap();
    }
}
