//! The run as a library call: recorders, the injected clock deciding the
//! time-outs, `fsw_stale`, and the figures of the touchdown row, the
//! deployment time, a reversed rotor and the height above ground.

#[path = "closed_loop_common.rs"]
mod common;

use common::*;
use fsw_interface::WaitPolicy;
use fsw_interface::inproc::link_pair;
use fsw_interface::messages::ROLE_FSW;
use sim::plant::summary::{Outcome, Summary};
use sim::runner::hooks::NoFswControl;
use sim::runner::{
    FswSource, LoopMode, MockClock, NoHooks, Recording, RunError, RunOptions, run_over_link,
};
use std::sync::Arc;
use std::time::{Duration, Instant};

fn short(t_end_s: f64) -> String {
    edit(SCENARIO, "t_end_s = 60.0", &format!("t_end_s = {t_end_s}"))
}

fn open_options(recording: Recording) -> RunOptions {
    RunOptions {
        fsw: FswSource::None,
        recording,
        ..RunOptions::default()
    }
}

#[test]
fn the_files_and_the_memory_recorders_give_the_same_bytes() {
    let sc = scenario(&short(3.0));
    let dir = out_dir("recorder-files");
    let files = sim::runner::run(&sc, &open_options(Recording::Files(dir.clone()))).unwrap();
    let memory = sim::runner::run(&sc, &open_options(Recording::Memory)).unwrap();
    let recorded = memory.recorded.expect("rows in memory");
    assert!(recorded.telemetry.len() > 1000);
    let telemetry = std::fs::read_to_string(dir.join("telemetry.csv")).unwrap();
    assert!(telemetry == recorded.telemetry_csv(), "telemetry differs");
    let events = std::fs::read_to_string(dir.join("events.csv")).unwrap();
    assert!(events == recorded.events_csv(), "events differ");
    assert_eq!(files.out_dir.as_deref(), Some(dir.as_path()));
    // The recorded run written afterwards: the same files again.
    let again = out_dir("recorder-rewritten");
    recorded.write_files(&again, &memory.summary).unwrap();
    assert_eq!(
        std::fs::read(again.join("telemetry.csv")).unwrap(),
        telemetry.as_bytes()
    );
    let summary: Summary =
        serde_json::from_str(&std::fs::read_to_string(again.join("summary.json")).unwrap())
            .expect("summary.json reads back into Summary");
    assert_eq!(summary, memory.summary);
    assert_eq!(summary.outcome, Outcome::TimeLimit);
}

#[test]
fn a_closed_loop_run_through_the_writer_thread_gives_the_memory_recorders_bytes() {
    // Lockstep, in-process FSW: the same run twice, once formatted on the
    // plant thread (memory), once through the files' writer thread.
    let sc = scenario(&short(3.0));
    let dir = out_dir("recorder-closed-loop");
    let files = sim::runner::run(&sc, &options(&dir, LoopMode::Lockstep)).unwrap();
    let memory = sim::runner::run(
        &sc,
        &RunOptions {
            recording: Recording::Memory,
            ..options(&dir, LoopMode::Lockstep)
        },
    )
    .unwrap();
    let recorded = memory.recorded.expect("rows in memory");
    assert!(recorded.telemetry.len() > 1000 && recorded.timing.len() > 100);
    assert_eq!(files.summary.telemetry_rows, memory.summary.telemetry_rows);
    let read = |name| std::fs::read_to_string(dir.join(name)).unwrap();
    assert!(
        read("telemetry.csv") == recorded.telemetry_csv(),
        "telemetry differs"
    );
    assert!(read("events.csv") == recorded.events_csv(), "events differ");
    // timing.csv holds wall-clock stamps: the same frames, one line each.
    let timing = read("timing.csv");
    assert_eq!(timing.lines().count(), 1 + recorded.timing.len());
    for (line, row) in timing.lines().skip(1).zip(&recorded.timing) {
        assert!(line.starts_with(&format!("{},{},", row.seq, row.sim_time_s)));
    }
}

#[test]
fn the_summary_only_recorder_writes_nothing() {
    let sc = scenario(&short(0.5));
    let report = sim::runner::run(&sc, &open_options(Recording::SummaryOnly)).unwrap();
    assert!(report.recorded.is_none() && report.out_dir.is_none());
    assert_eq!(report.summary.outcome, Outcome::TimeLimit);
    assert_eq!(report.summary.telemetry_rows, 501);
}

#[test]
fn a_stop_flag_ends_an_open_loop_run_as_interrupted() {
    let sc = scenario(&short(10.0));
    let mut options = open_options(Recording::Memory);
    options.stop = Some(Arc::new(std::sync::atomic::AtomicBool::new(true)));
    let report = sim::runner::run(&sc, &options).unwrap();
    assert_eq!(report.summary.outcome, Outcome::Interrupted);
    assert_eq!(report.summary.steps, 0);
    let events = report.recorded.unwrap().events;
    assert!(
        events
            .iter()
            .any(|e| e.event == sim::events::Event::Interrupted)
    );
}

/// Runs `text` against an FSW thread that answers the handshake (when
/// `answer_handshake`) and then never sends a command, with `clock`.
fn silent_fsw_run(text: &str, answer_handshake: bool, clock: MockClock) -> sim::runner::RunReport {
    let sc = scenario(text);
    let (mut plant_link, mut fsw_link) = link_pair(WaitPolicy::default());
    let fsw = std::thread::spawn(move || {
        use fsw_interface::FswLink;
        let Ok(Some(hs)) = fsw_link.receive_handshake(Duration::from_secs(5)) else {
            return;
        };
        if answer_handshake {
            let _ = fsw_link.send_handshake(&fsw_interface::Handshake {
                role: ROLE_FSW,
                ..hs
            });
        }
        while !fsw_link.end_of_run().unwrap_or(true) {
            std::thread::sleep(Duration::from_millis(5));
        }
    });
    let options = RunOptions {
        clock: Arc::new(clock),
        ..options(&out_dir("mock-clock"), LoopMode::Lockstep)
    };
    let report = run_over_link(
        &sc,
        &options,
        &mut plant_link,
        &mut NoFswControl,
        &mut NoHooks,
    )
    .expect("the run starts");
    drop(plant_link);
    fsw.join().unwrap();
    report
}

#[test]
fn the_injected_clock_decides_the_handshake_time_out() {
    // An hour of handshake time-out passes in a few readings of a clock that
    // moves 20 minutes per reading; the real wait is a few slices at most.
    let text = edit(
        &short(5.0),
        "handshake_timeout_s = 5.0",
        "handshake_timeout_s = 3600.0",
    );
    let start = Instant::now();
    let report = silent_fsw_run(&text, false, MockClock::new(Duration::from_secs(1200)));
    assert!(
        start.elapsed() < Duration::from_secs(60),
        "{:?}",
        start.elapsed()
    );
    match report.failure {
        Some(RunError::NoHandshake { timeout_s }) => assert_eq!(timeout_s, 3600.0),
        other => panic!("expected a handshake time-out, got {other:?}"),
    }
    assert_eq!(report.summary.outcome, Outcome::Error);
    let error = report.summary.error.as_deref().unwrap();
    assert!(error.contains("fsw.handshake_timeout_s = 3600"), "{error}");
}

#[test]
fn the_injected_clock_decides_the_command_time_out() {
    let text = edit(&short(5.0), "timeout_s = 2.0", "timeout_s = 3600.0");
    let text = edit(
        &text,
        "handshake_timeout_s = 5.0",
        "handshake_timeout_s = 3600.0",
    );
    let start = Instant::now();
    let report = silent_fsw_run(&text, true, MockClock::new(Duration::from_secs(1200)));
    assert!(
        start.elapsed() < Duration::from_secs(60),
        "{:?}",
        start.elapsed()
    );
    assert!(report.failure.is_none(), "{:?}", report.failure);
    assert_eq!(report.summary.outcome, Outcome::FswLost);
    let error = report.summary.error.as_deref().unwrap();
    assert!(error.contains("fsw.timeout_s = 3600"), "{error}");
}

/// An FSW answering every frame, with a non-finite (rejected) collective
/// from frame 50 on.
fn rejects_from_frame_50() -> Behaviour {
    let mut inner = deploy_below();
    Box::new(move |frame, hs| {
        if frame.sequence < 50 {
            return inner(frame, hs);
        }
        Reply::Commands(vec![command(frame, f64::NAN, false, 1)])
    })
}

#[test]
fn fsw_stale_follows_stale_frames_without_a_fresh_valid_command() {
    let text = edit(
        &short(1.0),
        "timeout_s = 2.0",
        "timeout_s = 2.0\nstale_frames = 5",
    );
    let (result, dir) = TestRun::new(&text, "stale-lockstep").run(rejects_from_frame_50());
    let summary = result.expect("run");
    assert_eq!(summary.outcome, Outcome::TimeLimit);
    let stale: Vec<_> = events(&dir)
        .into_iter()
        .filter(|e| e.1 == "fsw_stale")
        .collect();
    // Frames 50..=54 carry no valid command: the fifth is published at 0.54 s.
    assert_eq!(stale.len(), 1, "{stale:?}");
    assert_eq!(stale[0].0, 0.54);
    assert!(stale[0].2.contains("5 frames"), "{}", stale[0].2);
    assert_eq!(summary.timing.unwrap().stale_episodes, 1);
}

#[test]
fn a_silent_fsw_in_real_time_is_stale_long_before_it_is_lost() {
    let text = edit(
        &short(0.6),
        "timeout_s = 2.0",
        "timeout_s = 30.0\nstale_frames = 10",
    );
    let text = edit(
        &text,
        "deploy_altitude_m = 55.0",
        "deploy_altitude_m = 59.0",
    );
    let mut inner = deploy_below();
    let silent_from_frame_20: Behaviour = Box::new(move |frame, hs| {
        if frame.sequence < 20 {
            inner(frame, hs)
        } else {
            Reply::Silent
        }
    });
    let mut run = TestRun::new(&text, "stale-realtime");
    run.mode = LoopMode::RealTime { factor: 1.0 };
    let (result, dir) = run.run(silent_from_frame_20);
    let summary = result.expect("run");
    assert_eq!(
        summary.outcome,
        Outcome::TimeLimit,
        "never lost within 30 s"
    );
    let events = events(&dir);
    // The last answer is frame 19's: ten frames later, 0.29 s (a loaded
    // machine may answer a few frames late, and may be stale earlier too).
    let stale = events.iter().rfind(|e| e.1 == "fsw_stale");
    let stale = stale.expect("fsw_stale");
    assert!(stale.0 >= 0.29 && stale.0 <= 0.40, "{events:?}");
    assert!(!events.iter().any(|e| e.1 == "fsw_lost"));
}

#[test]
fn every_column_of_the_touchdown_row_belongs_to_the_touchdown_instant() {
    // A coarse step makes the mix visible: at dt = 0.09 s a row of start-of-
    // step air data beside crossing velocities differs by tenths of m/s.
    let text = short(60.0)
        .replace("period_s = 0.01\n", "")
        .replace("dt_s = 0.001", "dt_s = 0.09")
        .replace("log_interval_s = 0.001", "log_interval_s = 0.09");
    let (summary, dir) = open_loop(&text, "touchdown-row");
    assert_eq!(summary.outcome, Outcome::Landed);
    let (header, rows) = telemetry(&dir);
    let c = |name: &str| column(&header, name);
    let td = rows.last().unwrap();
    let before = &rows[rows.len() - 2];
    assert_eq!(td[c("t_s")], summary.touchdown_time_s.unwrap());
    assert_eq!(
        td[c("vd_mps")],
        summary.touchdown_vertical_speed_mps.unwrap()
    );
    assert!(
        td[c("height_agl_m")].abs() < 1e-9,
        "{}",
        td[c("height_agl_m")]
    );
    // No wind: the airspeed is the ground speed of the row itself.
    let speed =
        (td[c("vn_mps")].powi(2) + td[c("ve_mps")].powi(2) + td[c("vd_mps")].powi(2)).sqrt();
    assert!(
        (td[c("airspeed_mps")] - speed).abs() <= 1e-12 * speed,
        "{td:?}"
    );
    // Air data of the crossing's altitude (US76).
    let air = sim::atmosphere::us76(td[c("alt_m")]).unwrap();
    assert!((td[c("rho_kgm3")] - air.density_kgpm3).abs() <= 1e-12 * air.density_kgpm3);
    let mach = speed / air.speed_of_sound_mps;
    assert!((td[c("mach")] - mach).abs() <= 1e-12 * mach);
    // The rotor speed lies between the last row's (the step's start) and
    // the summary's final value, which is the crossing's too.
    assert_eq!(td[c("rotor_rpm")], summary.final_rotor_rpm);
    let (lo, hi) = (
        before[c("rotor_rpm")].min(td[c("rotor_rpm")]),
        before[c("rotor_rpm")].max(td[c("rotor_rpm")]),
    );
    assert!(lo <= td[c("rotor_rpm")] && td[c("rotor_rpm")] <= hi);
}

#[test]
fn the_deployment_is_reported_at_the_step_it_happened() {
    let text = short(4.0)
        .replace("period_s = 0.01\n", "")
        .replace("dt_s = 0.001", "dt_s = 0.03")
        .replace("log_interval_s = 0.001", "log_interval_s = 0.03")
        .replace("time_s = 1.0", "time_s = 2.0");
    let (summary, dir) = open_loop(&text, "deploy-time");
    // The step nearest to 2.0 s on a 0.03 s grid starts at 67 * 0.03 = 2.01 s.
    let deploy_s = summary.deploy_time_s.expect("deployed");
    assert!((deploy_s - 2.01).abs() < 1e-9, "{deploy_s}");
    let (header, rows) = telemetry(&dir);
    let (t, fraction) = (column(&header, "t_s"), column(&header, "deploy_fraction"));
    // Loads ramp in from the release: fraction (t - release) / unfold, so
    // the first row with loads is the step after the release.
    let first_open = rows.iter().position(|r| r[fraction] > 0.0).expect("opens");
    let release_row = &rows[first_open - 1];
    assert!((release_row[t] - deploy_s).abs() < 1e-9, "{release_row:?}");
    let next = &rows[first_open];
    assert!((next[fraction] - (next[t] - deploy_s) / 0.5).abs() < 1e-9);
    let event = events(&dir).into_iter().find(|e| e.1 == "deploy").unwrap();
    assert!((event.0 - deploy_s).abs() < 1e-12);
}

#[test]
fn a_reversed_rotor_is_an_event_and_its_speed_counts_by_magnitude() {
    let text = short(20.0)
        .replace("altitude_m = 60.0", "altitude_m = 1500.0")
        .replace("collective_deg = -10.0", "collective_deg = 12.0")
        .replace(
            "unfold_time_s = 0.5",
            "unfold_time_s = 0.5\ninitial_rpm = 1200.0",
        )
        .replace("log_interval_s = 0.001", "log_interval_s = 0.01");
    let (summary, dir) = open_loop(&text, "reversed");
    let (header, rows) = telemetry(&dir);
    let rpm = column(&header, "rotor_rpm");
    let lowest = rows.iter().map(|r| r[rpm]).fold(f64::INFINITY, f64::min);
    assert!(
        lowest < -1200.0,
        "the rotor reverses and spins up backwards: {lowest}"
    );
    assert!(
        summary.rotor_rpm_max >= -lowest,
        "{} vs {lowest}",
        summary.rotor_rpm_max
    );
    let reversed: Vec<_> = events(&dir)
        .into_iter()
        .filter(|e| e.1 == "rotor_reversed")
        .collect();
    assert_eq!(reversed.len(), 1);
    let t = column(&header, "t_s");
    let first_negative = rows.iter().find(|r| r[rpm] < 0.0).unwrap()[t];
    assert!(reversed[0].0 <= first_negative && reversed[0].0 > first_negative - 0.011);
}

#[test]
fn height_above_ground_is_the_altitude_less_the_ground() {
    let text = edit(
        &short(1.0),
        "log_interval_s = 0.001",
        "log_interval_s = 0.01\nground_altitude_m = 1000.0",
    );
    let (_, dir) = open_loop(&text, "height-agl");
    let (header, rows) = telemetry(&dir);
    let (alt, agl) = (column(&header, "alt_m"), column(&header, "height_agl_m"));
    assert_eq!(rows[0][agl], 60.0);
    for row in &rows {
        assert!((row[alt] - 1000.0 - row[agl]).abs() < 1e-9, "{row:?}");
    }
}
