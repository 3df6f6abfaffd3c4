//! Helpers shared by the shm tests: unique run ids, links, and child processes
//! that re-invoke the test executable with an environment switch.

#![allow(dead_code)]

use fsw_interface::messages::{ROLE_FSW, ROLE_PLANT};
use fsw_interface::shm::{ShmConfig, ShmFswLink, ShmPlantLink};
use fsw_interface::{ActuatorCommand, FswLink, Handshake, WaitPolicy};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// Environment variable naming the child role to play.
pub const CHILD_ROLE_ENV: &str = "ROTORSIM_SHM_TEST_CHILD";
/// Environment variable carrying the run id to the child.
pub const CHILD_RUN_ENV: &str = "ROTORSIM_SHM_TEST_RUN";

static COUNTER: AtomicU32 = AtomicU32::new(0);

/// A run id unique to this process and call.
pub fn unique_run_id(tag: &str) -> String {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    format!("{tag}{}x{n}", std::process::id())
}

/// Quiet iceoryx2 (its warnings would clutter the output).
pub fn quiet() {
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
}

/// Plant link of `run_id`.
pub fn plant(run_id: &str, wait: WaitPolicy) -> ShmPlantLink {
    quiet();
    ShmPlantLink::open(&ShmConfig::new(run_id, wait)).expect("plant link opens")
}

/// FSW link of `run_id`.
pub fn fsw(run_id: &str, wait: WaitPolicy) -> ShmFswLink {
    quiet();
    ShmFswLink::open(&ShmConfig::new(run_id, wait)).expect("FSW link opens")
}

/// The plant handshake of `run_id` with an FSW period of `period_ns`.
pub fn plant_handshake(run_id: &str, period_ns: u64) -> Handshake {
    Handshake::new(ROLE_PLANT, run_id, 1_000_000, period_ns, 0).unwrap()
}

/// The FSW answer to `plant`.
pub fn fsw_answer(plant: &Handshake) -> Handshake {
    Handshake {
        role: ROLE_FSW,
        ..*plant
    }
}

/// Starts this test executable as a child playing `role` (the test `test_name`
/// dispatches on [`CHILD_ROLE_ENV`]).
pub fn spawn_child(test_name: &str, role: &str, run_id: &str) -> Child {
    Command::new(std::env::current_exe().unwrap())
        .args(["--exact", test_name, "--nocapture", "--test-threads=1"])
        .env(CHILD_ROLE_ENV, role)
        .env(CHILD_RUN_ENV, run_id)
        .env("IOX2_LOG_LEVEL", "Error")
        .stdout(Stdio::null())
        .spawn()
        .expect("child starts")
}

/// The role this process plays as a child, if it is one.
pub fn child_role() -> Option<(String, String)> {
    let role = std::env::var(CHILD_ROLE_ENV).ok()?;
    let run = std::env::var(CHILD_RUN_ENV).ok()?;
    Some((role, run))
}

/// Child body: answers the plant handshake, then echoes every frame as a
/// command until the end of the run (or 20 s of silence).
pub fn echo_until_end(run_id: &str, wait: WaitPolicy) {
    let mut link = fsw(run_id, wait);
    handshake_as_fsw(&mut link);
    let deadline = Instant::now() + Duration::from_secs(20);
    while Instant::now() < deadline && !link.end_of_run().unwrap() {
        if let Some(frame) = link.receive_frame(Duration::from_millis(50)).unwrap() {
            let command = ActuatorCommand {
                echoed_sequence: frame.sequence,
                ..ActuatorCommand::default()
            };
            link.send_command(&command).unwrap();
        }
    }
}

/// Waits for the plant handshake (10 s) and answers it.
pub fn handshake_as_fsw(link: &mut ShmFswLink) {
    let hs = link
        .receive_handshake(Duration::from_secs(10))
        .unwrap()
        .expect("plant handshake within 10 s");
    link.send_handshake(&fsw_answer(&hs)).unwrap();
}

/// Waits until `child` exits, killing it after `timeout`.
pub fn reap(child: &mut Child, timeout: Duration) -> Option<std::process::ExitStatus> {
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}
