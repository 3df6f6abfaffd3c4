//! Faults of the loop: a hung or dead FSW, invalid commands, the hold policy,
//! the fsw_kill fault, a stop request, and the real-time mode's figures.

#[path = "closed_loop_common.rs"]
mod common;

use common::*;
use sim::plant::summary::{LoopKind, Outcome};
use sim::runner::{FswControl, LoopMode};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

fn short(t_end_s: f64) -> String {
    edit(SCENARIO, "t_end_s = 60.0", &format!("t_end_s = {t_end_s}"))
}

#[test]
fn a_hung_fsw_is_lost_within_the_timeout_and_the_telemetry_stays_readable() {
    let text = edit(&short(5.0), "timeout_s = 2.0", "timeout_s = 0.3");
    let silent_since = Arc::new(Mutex::new(None::<Instant>));
    let mark = Arc::clone(&silent_since);
    let mut inner = deploy_below();
    let hangs_at_frame_50: Behaviour = Box::new(move |frame, hs| {
        if frame.sequence < 50 {
            return inner(frame, hs);
        }
        mark.lock().unwrap().get_or_insert_with(Instant::now);
        Reply::Silent
    });
    let (result, dir) = TestRun::new(&text, "hung").run(hangs_at_frame_50);
    let finished = Instant::now();
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::FswLost);
    assert!(summary.error.as_deref().unwrap_or("").contains("FSW lost"));
    let silent = silent_since.lock().unwrap().expect("went silent");
    let waited = finished - silent;
    assert!(waited >= Duration::from_millis(300), "{waited:?}");
    assert!(
        waited < Duration::from_millis(300 + 100 + 200),
        "{waited:?}"
    );
    let timing = summary.timing.expect("timing");
    assert_eq!(timing.fsw_lost_time_s, Some(0.5));
    assert_eq!(
        (timing.frames, timing.answered_frames, timing.lost_frames),
        (51, 50, 1)
    );
    let (header, rows) = telemetry(&dir);
    let t = column(&header, "t_s");
    assert_eq!(rows.last().unwrap()[t], 0.5);
    assert_eq!(rows.len(), 501);
    assert!(events(&dir).iter().any(|e| e.1 == "fsw_lost" && e.0 == 0.5));
}

#[test]
fn a_dead_fsw_is_seen_at_once_through_the_link() {
    let text = short(5.0);
    let exits_at_frame_20: Behaviour = {
        let mut inner = deploy_below();
        Box::new(move |frame, hs| {
            if frame.sequence >= 20 {
                Reply::Exit
            } else {
                inner(frame, hs)
            }
        })
    };
    let start = Instant::now();
    let (result, _) = TestRun::new(&text, "dead").run(exits_at_frame_20);
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::FswLost);
    // Far below the 2 s timeout: one wait slice (100 ms) at most.
    assert!(
        start.elapsed() < Duration::from_millis(1000),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(summary.timing.unwrap().fsw_lost_time_s, Some(0.2));
}

#[test]
fn invalid_commands_are_rejected_counted_and_never_reach_the_physics() {
    let text = edit(
        &short(1.0),
        "deploy_altitude_m = 55.0",
        "deploy_altitude_m = 60.0",
    );
    let (good, good_dir) = TestRun::new(&text, "valid-ref").run(deploy_below());
    let good = good.expect("run");
    assert_eq!(good.timing.as_ref().unwrap().rejected_commands, 0);
    let mut inner = deploy_below();
    let hostile: Behaviour = Box::new(move |frame, hs| {
        let Reply::Commands(mut commands) = inner(frame, hs) else {
            unreachable!()
        };
        let c = &mut commands[0];
        match frame.sequence {
            10 => c.collective_cmd_rad = f64::NAN,
            11 => c.collective_cmd_rad = f64::INFINITY,
            12 => c.collective_cmd_rad = 1.0,
            13 => c.collective_cmd_rad = -1.0,
            14 => c.deploy_request = 7,
            15 => {
                // A command for a frame not yet published, before the real answer.
                let mut future = *c;
                future.echoed_sequence += 5;
                future.collective_cmd_rad = 0.2;
                commands.insert(0, future);
            }
            _ => {}
        }
        Reply::Commands(commands)
    });
    let (bad, bad_dir) = TestRun::new(&text, "invalid").run(hostile);
    let bad = bad.expect("run");
    let timing = bad.timing.as_ref().unwrap();
    assert_eq!(timing.rejected_commands, 6);
    assert_eq!(timing.lost_frames, 0);
    let rejections: Vec<_> = events(&bad_dir)
        .into_iter()
        .filter(|e| e.1 == "command_rejected")
        .collect();
    assert_eq!(rejections.len(), 6);
    assert!(
        rejections[0].2.contains("not finite"),
        "{}",
        rejections[0].2
    );
    assert!(rejections[2].2.contains("outside the actuator range"));
    assert!(rejections[4].2.contains("deploy_request 7"));
    assert!(rejections[5].2.contains("never published"));
    let (_, good_rows) = telemetry(&good_dir);
    let (_, bad_rows) = telemetry(&bad_dir);
    assert_eq!(good_rows.len(), bad_rows.len());
    for (a, b) in good_rows.iter().zip(&bad_rows) {
        assert_eq!(
            a[..physics_columns()],
            b[..physics_columns()],
            "row at t = {}",
            a[0]
        );
        assert!(b.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn hold_policy_deploys_a_stowed_rotor_and_goes_on_without_the_fsw() {
    let text = edit(
        &short(3.0),
        "deploy_altitude_m = 55.0",
        "deploy_altitude_m = 10.0",
    );
    let text = edit(
        &text,
        "timeout_s = 2.0",
        "timeout_s = 0.2\non_lost = \"hold\"",
    );
    let exits_at_frame_30: Behaviour = {
        let mut inner = deploy_below();
        Box::new(move |frame, hs| {
            if frame.sequence >= 30 {
                Reply::Exit
            } else {
                inner(frame, hs)
            }
        })
    };
    let (result, dir) = TestRun::new(&text, "hold").run(exits_at_frame_30);
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::TimeLimit);
    // The safe deploy fires the release latch; the rotor is free one default
    // latch delay (0.05 s) later.
    assert_eq!(summary.deploy_commanded_time_s, Some(0.3));
    assert_eq!(summary.deploy_time_s, Some(0.35));
    let timing = summary.timing.unwrap();
    assert_eq!(timing.fsw_lost_time_s, Some(0.3));
    assert_eq!(timing.frames, 300);
    let events = events(&dir);
    assert!(events.iter().any(|e| e.1 == "safe_deploy" && e.0 == 0.3));
    assert!(events.iter().any(|e| e.1 == "time_limit"));
}

/// The test FSW's control: `kill` raises a flag the FSW thread obeys.
struct FlagControl {
    killed: Arc<AtomicBool>,
    kills: u32,
}

impl FswControl for FlagControl {
    fn kill(&mut self) -> Result<(), String> {
        self.kills += 1;
        self.killed.store(true, Ordering::SeqCst);
        Ok(())
    }
}

#[test]
fn the_fsw_kill_fault_calls_the_hook_once_and_the_loss_follows() {
    let text = short(5.0) + "\n[[faults]]\ntarget = \"fsw\"\nkind = \"kill\"\nat_s = 0.25\n";
    let mut control = FlagControl {
        killed: Arc::new(AtomicBool::new(false)),
        kills: 0,
    };
    let killed = Arc::clone(&control.killed);
    let mut inner = deploy_below();
    let obeys_kill: Behaviour = Box::new(move |frame, hs| {
        if killed.load(Ordering::SeqCst) {
            Reply::Exit
        } else {
            inner(frame, hs)
        }
    });
    let mut run = TestRun::new(&text, "kill");
    run.fsw = Some(&mut control);
    let (result, dir) = run.run(obeys_kill);
    let summary = result.expect("run");
    assert_eq!(control.kills, 1);
    assert_eq!(summary.outcome, Outcome::FswLost);
    let events = events(&dir);
    assert!(events.iter().any(|e| e.1 == "fsw_kill" && e.0 == 0.25));
    // The kill lands on frame 25's step; the FSW leaves instead of answering it.
    let lost = events.iter().find(|e| e.1 == "fsw_lost").expect("fsw_lost");
    assert!((lost.0 - 0.25).abs() < 1e-12, "{lost:?}");
}

#[test]
fn a_stop_request_ends_the_run_as_interrupted() {
    let stop_flag = Arc::new(AtomicBool::new(false));
    let stop = Arc::clone(&stop_flag);
    let mut inner = deploy_below();
    let stops_at_frame_40: Behaviour = Box::new(move |frame, hs| {
        if frame.sequence == 40 {
            stop.store(true, Ordering::SeqCst);
        }
        inner(frame, hs)
    });
    let text = short(5.0);
    let mut run = TestRun::new(&text, "stop");
    run.stop = Some(stop_flag);
    let (result, dir) = run.run(stops_at_frame_40);
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::Interrupted);
    assert!(
        (summary.sim_time_s - 0.41).abs() < 1e-12,
        "{}",
        summary.sim_time_s
    );
    assert!(events(&dir).iter().any(|e| e.1 == "interrupted"));
}

#[test]
fn real_time_at_factor_ten_produces_timing_figures() {
    let text = edit(
        &short(1.0),
        "deploy_altitude_m = 55.0",
        "deploy_altitude_m = 59.0",
    );
    let mut run = TestRun::new(&text, "realtime");
    run.mode = LoopMode::RealTime { factor: 10.0 };
    let start = Instant::now();
    let (result, dir) = run.run(deploy_below());
    let wall = start.elapsed();
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::TimeLimit);
    // One sim second at 10x: about 0.1 s of wall time, never much faster.
    assert!(wall >= Duration::from_millis(99), "{wall:?}");
    let timing = summary.timing.expect("timing");
    assert_eq!(timing.mode, LoopKind::Realtime);
    assert_eq!(timing.realtime_factor, Some(10.0));
    assert_eq!(timing.frames, 100);
    // How many frames are answered in time depends on the machine's load.
    assert!(timing.answered_frames > 0, "{timing:?}");
    assert_eq!(timing.answered_frames + timing.lost_frames, timing.frames);
    assert!(timing.rtt_us.count == timing.answered_frames && timing.rtt_us.p50 > 0.0);
    assert!(timing.rtt_us.max >= timing.rtt_us.p99 && timing.rtt_us.p99 >= timing.rtt_us.p50);
    assert!(timing.deadline_misses <= summary.steps);
    let lines = std::fs::read_to_string(dir.join("timing.csv")).unwrap();
    assert_eq!(lines.lines().count() as u64, timing.frames + 1);
    assert!(summary.deploy_time_s.is_some());
}

/// Events of one name as (t_s, detail).
type TimedDetails = Vec<(f64, String)>;

/// The `fault_start` events (time, detail) of a lockstep run of `text` whose
/// test FSW answers the handshake as `edit` makes it, and its mode changes.
fn fault_starts_and_mode_changes(
    text: &str,
    tag: &str,
    edit: fn(&mut fsw_interface::Handshake),
) -> (TimedDetails, TimedDetails) {
    let mut run = TestRun::new(text, tag);
    run.edit_handshake = edit;
    let (result, dir) = run.run(deploy_below());
    result.expect("run");
    let of = |name: &str| {
        events(&dir)
            .into_iter()
            .filter(|e| e.1 == name)
            .map(|e| (e.0, e.2))
            .collect::<TimedDetails>()
    };
    (of("fault_start"), of("fsw_mode"))
}

/// `after = "fsw_mode:<MODE>"` follows the FSW's own mode names: the test FSW
/// reports code 2 once it deploys, and `faults[0]` waits for SPIN_UP,
/// `faults[1]` for DEPLOY. Code 2 named SPIN_UP starts faults[0] on the step
/// after the report and never faults[1]; named DEPLOY (its usual name) the
/// other way round; an FSW that names no modes starts neither.
#[test]
fn a_mode_trigger_fires_on_the_mode_the_fsw_names_so() {
    let mut text = short(3.0);
    for mode in ["SPIN_UP", "DEPLOY"] {
        text.push_str(&format!(
            "\n[[faults]]\ntarget = \"sensors.baro\"\nkind = \"off\"\nafter = \"fsw_mode:{mode}\"\n"
        ));
    }
    let dt_s = 0.001;
    for (tag, edit, started, entered) in [
        (
            "mode-renamed",
            (|hs| hs.set_mode_names(&[(1, "ARMED"), (2, "SPIN_UP")]).unwrap())
                as fn(&mut fsw_interface::Handshake),
            "faults[0]",
            "SPIN_UP",
        ),
        ("mode-usual", |_| {}, "faults[1]", "DEPLOY"),
    ] {
        let (starts, modes) = fault_starts_and_mode_changes(&text, tag, edit);
        let (entered_s, _) = modes
            .iter()
            .find(|(_, detail)| detail.contains(entered))
            .unwrap_or_else(|| panic!("{tag}: no {entered} in {modes:?}"));
        assert_eq!(starts.len(), 1, "{tag}: {starts:?}");
        let (start_s, detail) = &starts[0];
        assert!(detail.starts_with(started), "{tag}: {detail}");
        assert!(
            *start_s >= *entered_s && *start_s <= entered_s + dt_s + 1e-9,
            "{tag}: fault at {start_s} s, {entered} entered at {entered_s} s"
        );
    }
    let (unnamed, _) =
        fault_starts_and_mode_changes(&text, "mode-unnamed", |hs| hs.set_mode_names(&[]).unwrap());
    assert!(unnamed.is_empty(), "{unnamed:?}");
}
