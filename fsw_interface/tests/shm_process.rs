//! Shared-memory link across two processes: this test executable re-invokes
//! itself (`--exact child_entry`) as the FSW. Round trip, SIGKILL of the FSW seen
//! as `Gone` within a timeout, a restarted FSW rejoining, no file of the run left.

mod shm_common;

use fsw_interface::messages::HANDSHAKE_FLAG_END_OF_RUN;
use fsw_interface::shm::cleanup::files_mentioning;
use fsw_interface::{FswLink, Handshake, PeerStatus, PlantLink, SensorFrame, WaitPolicy};
use shm_common::*;
use std::time::{Duration, Instant};

const CHILD_TEST: &str = "child_entry";

/// The cross-process tests run one at a time: with several nodes in this process
/// and children being SIGKILLed in parallel, a live node of this process was
/// seen removed by another process's dead-node cleanup (iceoryx2 0.10); the
/// plant and the FSW binaries each hold one node, as these tests do one at a time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

/// Not a test of its own: the body of the child processes (does nothing unless
/// the environment switch is set).
#[test]
fn child_entry() {
    let Some((role, run)) = child_role() else {
        return;
    };
    match role.as_str() {
        "echo" => echo_until_end(&run, WaitPolicy::default()),
        "hang" => {
            let mut link = fsw(&run, WaitPolicy::Block);
            handshake_as_fsw(&mut link);
            // Alive but silent until killed.
            std::thread::sleep(Duration::from_secs(60));
        }
        other => panic!("unknown child role {other}"),
    }
}

fn frame(sequence: u64) -> SensorFrame {
    SensorFrame {
        sequence,
        ..SensorFrame::default()
    }
}

/// Sends the plant handshake and waits (serving the history) for the FSW answer.
fn connect(plant: &mut impl PlantLink, run: &str) -> Handshake {
    let hs = plant_handshake(run, 10_000_000);
    plant.send_handshake(&hs).unwrap();
    let answer = plant
        .receive_handshake(Duration::from_secs(20))
        .unwrap()
        .expect("the FSW child answers within 20 s");
    hs.check_compatible(&answer).unwrap();
    hs
}

/// Sends frame `k` until its echo arrives (a rejoining FSW may miss the first ones).
fn echo_of(plant: &mut impl PlantLink, k: u64, within: Duration) -> bool {
    let deadline = Instant::now() + within;
    while Instant::now() < deadline {
        plant.send_frame(&frame(k)).unwrap();
        while let Some(c) = plant.receive_command(Duration::from_millis(20)).unwrap() {
            if c.echoed_sequence == k {
                return true;
            }
        }
    }
    false
}

#[test]
fn round_trip_across_processes() {
    let _serial = serial();
    let run = unique_run_id("xp");
    let mut plant = plant(&run, WaitPolicy::default());
    let mut child = spawn_child(CHILD_TEST, "echo", &run);
    let hs = connect(&mut plant, &run);
    assert_eq!(plant.peer_status().unwrap(), PeerStatus::Alive);
    for k in 0..2000 {
        plant.send_frame(&frame(k)).unwrap();
        let c = plant
            .receive_command(Duration::from_secs(2))
            .unwrap()
            .expect("echo within 2 s");
        assert_eq!(c.echoed_sequence, k);
    }
    let end = Handshake {
        flags: HANDSHAKE_FLAG_END_OF_RUN,
        ..hs
    };
    plant.send_handshake(&end).unwrap();
    let status = reap(&mut child, Duration::from_secs(10)).expect("child exits after end of run");
    assert!(status.success(), "{status}");
    assert_eq!(plant.peer_status().unwrap(), PeerStatus::Gone);
    drop(plant);
    assert_eq!(files_mentioning(&run), Vec::<std::path::PathBuf>::new());
}

#[test]
fn killed_fsw_is_gone_a_new_one_rejoins_and_nothing_is_left() {
    let _serial = serial();
    let run = unique_run_id("kill");
    let mut plant = plant(&run, WaitPolicy::default());
    let mut child = spawn_child(CHILD_TEST, "hang", &run);
    connect(&mut plant, &run);
    assert_eq!(plant.peer_status().unwrap(), PeerStatus::Alive);
    assert_eq!(
        plant.receive_command(Duration::from_millis(20)).unwrap(),
        None
    );

    child.kill().unwrap();
    child.wait().unwrap();
    let timeout = Duration::from_secs(2);
    let start = Instant::now();
    let mut status = plant.peer_status().unwrap();
    while status != PeerStatus::Gone && start.elapsed() < timeout {
        assert_eq!(
            plant.receive_command(Duration::from_millis(20)).unwrap(),
            None
        );
        status = plant.peer_status().unwrap();
    }
    assert_eq!(
        status,
        PeerStatus::Gone,
        "within {timeout:?} of the SIGKILL"
    );

    // A restarted FSW rejoins the running plant (the dead one's ports are cleaned).
    let mut second = spawn_child(CHILD_TEST, "echo", &run);
    assert!(
        echo_of(&mut plant, 42, Duration::from_secs(20)),
        "rejoined FSW echoes"
    );
    assert_eq!(plant.peer_status().unwrap(), PeerStatus::Alive);
    second.kill().unwrap();
    second.wait().unwrap();
    drop(plant);

    // The next open (any run) removes the dead nodes' stale resources.
    let next = unique_run_id("next");
    drop(
        fsw_interface::shm::ShmFswLink::open(&fsw_interface::shm::ShmConfig::new(
            &next,
            WaitPolicy::Spin,
        ))
        .unwrap(),
    );
    assert_eq!(files_mentioning(&run), Vec::<std::path::PathBuf>::new());
    assert_eq!(files_mentioning(&next), Vec::<std::path::PathBuf>::new());
}

/// An FSW sees the plant leave; after the killed FSW child and the next open,
/// nothing of the run is left.
#[test]
fn fsw_sees_the_plant_leave_and_a_killed_child_leaves_nothing() {
    let _serial = serial();
    let run = unique_run_id("pk");
    let mut plant = plant(&run, WaitPolicy::Block);
    let mut child = spawn_child(CHILD_TEST, "hang", &run);
    connect(&mut plant, &run);
    let mut observer = fsw(&run, WaitPolicy::Block);
    // The observer FSW sees the plant alive; drop the plant and it is gone.
    assert_eq!(observer.peer_status().unwrap(), PeerStatus::Alive);
    drop(plant);
    assert_eq!(observer.peer_status().unwrap(), PeerStatus::Gone);
    child.kill().unwrap();
    child.wait().unwrap();
    drop(observer);
    drop(fsw(&unique_run_id("pkn"), WaitPolicy::Spin));
    assert_eq!(files_mentioning(&run), Vec::<std::path::PathBuf>::new());
}
