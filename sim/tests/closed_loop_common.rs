//! Shared helpers of the closed-loop tests (included with `#[path]`): a small
//! FSW running in a thread over the in-process link, and a run helper.

#![allow(dead_code)]

use fsw_interface::inproc::{InprocFswLink, link_pair};
use fsw_interface::messages::{DEPLOY_REQUEST_DEPLOY, DEPLOY_REQUEST_NONE, ROLE_FSW};
use fsw_interface::{
    ActuatorCommand, FswLink, FswTelemetry, Handshake, PeerStatus, SensorFrame, WaitPolicy,
};
use sim::plant::summary::Summary;
use sim::runner::hooks::NoFswControl;
use sim::runner::{
    FswControl, FswSource, LoopMode, NoHooks, Recording, RunError, RunOptions, run_over_link,
};
use sim::scenario::{Scenario, parse_scenario};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

#[path = "../../tests/src/run_files.rs"]
mod run_files;
pub use run_files::{column, read_events as events, read_telemetry as telemetry};

/// A short, coarse scenario: 60 m drop, rotor opened by the FSW at 55 m.
pub const SCENARIO: &str = r#"
name = "closed_loop_test"

[simulation]
dt_s = 0.001
t_end_s = 60.0
log_interval_s = 0.001

[initial]
altitude_m = 60.0

[vehicle]
payload_mass_kg = 20.0
inertia_kgm2 = [0.4667, 0.4667, 0.1]
drag_cd = 0.8
drag_area_m2 = 0.0314
hub_height_m = 0.3

[rotor]
blades = 3
radius_m = 1.0
root_cutout_m = 0.0
chord_root_m = 0.17
collective_deg = -10.0
airfoil = "naca0012"
elements = 8
azimuths = 8
blade_mass_kg = 0.4
hub_mass_kg = 2.75

[deployment]
time_s = 1.0
unfold_time_s = 0.5

[fsw]
period_s = 0.01
actuator_latency_s = 0.002
timeout_s = 2.0
handshake_timeout_s = 5.0
deploy_altitude_m = 55.0

# The test FSW deploys on the GNSS height and the tests compare with truth.
[sensors]
ideal = true
"#;

/// Number of physics columns: everything before the command and FSW columns.
pub fn physics_columns() -> usize {
    sim::telemetry::TELEMETRY_COLUMNS
        .iter()
        .position(|c| c.name == "cmd_collective_deg")
        .expect("command columns")
}

/// `SCENARIO` with `old` replaced by `new` (which must exist).
pub fn edit(text: &str, old: &str, new: &str) -> String {
    assert!(text.contains(old), "test bug: {old:?} not in the scenario");
    text.replacen(old, new, 1)
}

/// What the test FSW does with one frame.
pub enum Reply {
    /// Send these commands (telemetry echoing the frame goes first).
    Commands(Vec<ActuatorCommand>),
    /// Send nothing (a hung FSW).
    Silent,
    /// Leave: drop the link (a dead FSW).
    Exit,
}

/// A frame handler: frame, the plant's handshake -> reply.
pub type Behaviour = Box<dyn FnMut(&SensorFrame, &Handshake) -> Reply + Send>;

/// A command answering `frame`.
pub fn command(
    frame: &SensorFrame,
    collective_rad: f64,
    deploy: bool,
    mode: u32,
) -> ActuatorCommand {
    ActuatorCommand {
        echoed_sequence: frame.sequence,
        collective_cmd_rad: collective_rad,
        deploy_request: if deploy {
            DEPLOY_REQUEST_DEPLOY
        } else {
            DEPLOY_REQUEST_NONE
        },
        fsw_mode: mode,
        ..ActuatorCommand::default()
    }
}

/// The reference test FSW: deploy (latched) once the GNSS height is at or
/// below the handshake's deploy altitude, hold the handshake's collective.
pub fn deploy_below() -> Behaviour {
    let mut deployed = false;
    Box::new(move |frame, hs| {
        deployed |= -frame.gnss_position_ned_m[2] <= hs.deploy_altitude_m;
        let mode = if deployed { 2 } else { 1 };
        Reply::Commands(vec![command(frame, hs.collective_hold_rad, deployed, mode)])
    })
}

/// Runs the FSW loop on `link`: handshake (edited by `edit_handshake`), then
/// one reply per frame until the end of the run or the plant is gone.
pub fn fsw_thread(
    mut link: InprocFswLink,
    edit_handshake: fn(&mut Handshake),
    mut behaviour: Behaviour,
) {
    let Ok(Some(plant_hs)) = link.receive_handshake(Duration::from_secs(5)) else {
        return;
    };
    let mut answer = Handshake {
        role: ROLE_FSW,
        ..plant_hs
    };
    answer
        .set_mode_names(&[(1, "ARMED"), (2, "DEPLOY")])
        .expect("mode names");
    edit_handshake(&mut answer);
    if link.send_handshake(&answer).is_err() {
        return;
    }
    loop {
        if link.end_of_run().unwrap_or(true) {
            return;
        }
        match link.receive_frame(Duration::from_millis(50)) {
            Ok(Some(frame)) => {
                let receive_wall_ns = fsw_interface::transport::monotonic_now_ns();
                match behaviour(&frame, &plant_hs) {
                    Reply::Commands(commands) => {
                        let telemetry = FswTelemetry {
                            echoed_sequence: frame.sequence,
                            estimated_altitude_m: -frame.gnss_position_ned_m[2],
                            estimated_vertical_speed_up_mps: -frame.gnss_velocity_ned_mps[2],
                            fsw_mode: commands.first().map_or(0, |c| c.fsw_mode),
                            ..FswTelemetry::default()
                        };
                        let _ = link.send_telemetry(&telemetry);
                        for mut c in commands {
                            c.fsw_receive_wall_ns = receive_wall_ns;
                            c.fsw_publish_wall_ns = fsw_interface::transport::monotonic_now_ns();
                            let _ = link.send_command(&c);
                        }
                    }
                    Reply::Silent => {}
                    Reply::Exit => return,
                }
            }
            Ok(None) => {
                if link.peer_status().map_or(true, |s| s == PeerStatus::Gone) {
                    return;
                }
            }
            Err(_) => return,
        }
    }
}

/// A fresh output folder for `tag`.
pub fn out_dir(tag: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("closed_loop")
        .join(format!("{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create output folder");
    dir
}

/// Parses a scenario text.
pub fn scenario(text: &str) -> Scenario {
    parse_scenario(text, Path::new("closed_loop_test.toml")).expect("valid test scenario")
}

/// Options of a test run into `dir` (the FSW named `inproc`, run id `test-run`).
pub fn options(dir: &Path, mode: LoopMode) -> RunOptions {
    RunOptions {
        fsw: FswSource::Inproc,
        loop_mode: mode,
        run_id: Some("test-run".to_string()),
        recording: Recording::Files(dir.to_path_buf()),
        ..RunOptions::default()
    }
}

/// One closed-loop run of `text` against a test FSW thread.
pub struct TestRun<'a> {
    /// Scenario text.
    pub text: &'a str,
    /// Output folder tag.
    pub tag: &'a str,
    /// Loop mode.
    pub mode: LoopMode,
    /// Edits the FSW's handshake answer.
    pub edit_handshake: fn(&mut Handshake),
    /// How the loop acts on the FSW (the kill fault).
    pub fsw: Option<&'a mut dyn FswControl>,
    /// The run's stop flag.
    pub stop: Option<Arc<AtomicBool>>,
}

impl<'a> TestRun<'a> {
    /// A lockstep run of `text` into folder `tag`.
    pub fn new(text: &'a str, tag: &'a str) -> Self {
        Self {
            text,
            tag,
            mode: LoopMode::Lockstep,
            edit_handshake: |_| {},
            fsw: None,
            stop: None,
        }
    }

    /// Runs with `behaviour` as the FSW; returns the result (the failure of a
    /// run that failed) and the output folder.
    pub fn run(self, behaviour: Behaviour) -> (Result<Summary, RunError>, PathBuf) {
        let sc = scenario(self.text);
        let dir = out_dir(self.tag);
        let mut options = options(&dir, self.mode);
        options.stop = self.stop;
        let (mut plant_link, fsw_link) = link_pair(WaitPolicy::default());
        let edit = self.edit_handshake;
        let fsw = std::thread::spawn(move || fsw_thread(fsw_link, edit, behaviour));
        let mut no_control = NoFswControl;
        let control: &mut dyn FswControl = match self.fsw {
            Some(c) => c,
            None => &mut no_control,
        };
        let result = run_over_link(&sc, &options, &mut plant_link, control, &mut NoHooks);
        drop(plant_link);
        fsw.join().expect("FSW thread");
        let result = result.and_then(|report| match report.failure {
            Some(failure) => Err(failure),
            None => Ok(report.summary),
        });
        (result, dir)
    }
}

/// The open-loop run of `text` into folder `tag`.
pub fn open_loop(text: &str, tag: &str) -> (Summary, PathBuf) {
    let sc = scenario(text);
    let dir = out_dir(tag);
    let options = RunOptions {
        fsw: FswSource::None,
        recording: Recording::Files(dir.clone()),
        ..RunOptions::default()
    };
    let report = sim::runner::run(&sc, &options).expect("run");
    (report.summary, dir)
}
