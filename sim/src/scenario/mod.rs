//! Scenario files: TOML text to a validated, typed [`Scenario`] in SI units.
//!
//! Conventions (see `docs/ARCHITECTURE.md`): SI units everywhere; keys ending in `_deg`
//! are degrees in the file and become radians in code (`_rad`); `initial_rpm`
//! becomes rad/s; NED inertial frame (x north, y east, z down); body frame x
//! forward, z down, rotor shaft along body -z.
//!
//! Every error names the file, the full dotted key (e.g.
//! `environment.gusts[1].speed_mps`), the line when known and the allowed
//! range or values ([`ScenarioError`]). Unknown keys, duplicate keys and
//! tables, and arrays of the wrong length are rejected everywhere. Every
//! number has a lower and an upper bound, chosen so that every accepted value
//! builds a plant model that steps (tested key by key at both bounds).
//! Nothing here panics on any input.
//!
//! # Keys (defaults only where stated)
//!
//! Top level: `name` (1 to 64 characters from `A-Z a-z 0-9 . _ -`, not
//! starting with a dot: it names the default output folder `out/<name>/`;
//! default the file stem, which must then be such a name), `description` (string,
//! default ""), `seed` (integer >= 0, default 0).
//!
//! `[simulation]` (required): `dt_s` (1e-5 ..= 0.09 s, default 0.001),
//! `t_end_s` (required, dt_s ..= 1e6 s), `log_interval_s` (>= dt_s, default
//! 0.01 s or dt_s if larger, at most 1e6 s; need not be a multiple of dt), `ground_altitude_m`
//! (geometric altitude of the ground, 0 ..= 86000 m, default 0).
//!
//! `[initial]` (required): `altitude_m` (required, above ground, 0 ..= 86000 m;
//! plus ground at most 86000 m), `velocity_ned_mps = [n, e, d]` (|each| <= 8000
//! m/s, default 0), `attitude_deg = [roll, pitch, yaw]` (roll, yaw -180 ..= 180,
//! pitch -90 ..= 90 deg, default 0), `body_rates_deg_s = [p, q, r]` (|each|
//! <= 3600 deg/s, default 0). Every `[a, b, c]` takes exactly 3 numbers.
//!
//! `[vehicle]` (required): `payload_mass_kg` (0.01 ..= 1e5 kg), `inertia_kgm2 =
//! [ixx, iyy, izz]` (1e-6 ..= 1e7 kg m^2 each, triangle inequality), exactly one of `drag_cd`
//! (0 ..= 10) or `drag_cd_mach = [[mach, cd], ...]` (>= 2 rows of 2, Mach strictly
//! ascending from 0 ..= 50, cd 0 ..= 10), `drag_area_m2` (0 ..= 100 m^2, required),
//! `hub_height_m` (payload CG to rotor hub along the shaft, 0 ..= 100 m, default
//! 0), `point_mass` (bool, default false; true freezes attitude).
//!
//! `[rotor]` (optional; required with `[deployment]`): `blades` (2 ..= 12),
//! `radius_m` (0.05 ..= 50 m), `root_cutout_m` (0 ..= 0.9 radius_m),
//! `chord_root_m` (0.001 ..= radius_m), `taper_ratio` (c_tip/c_root, 0.05 ..= 2,
//! default 1), `twist_deg_per_m` (-100 ..= 100, default 0), `collective_deg`
//! (-45 ..= 45, required), exactly one of `airfoil` (built-in name, see
//! [`builtin_airfoil_names`], or an inline model `{ aerodas = { a0_deg,
//! acl1_deg, s1_per_deg, cl1max, acd1_deg, cd0, cd1max, cd1_exponent_m,
//! thickness_ratio, aspect_ratio } }`, all required, degrees and per degree,
//! ranges of [`crate::aero::Aerodas::new`]; `aspect_ratio = inf` for 2-D),
//! `polar_file` (path, relative to the scenario's folder, must exist) or
//! `[[rotor.sections]]` entries (`r_from_m`, `r_to_m`, and one of `airfoil` /
//! `polar_file` each; together they cover `root_cutout_m ..= radius_m` end to
//! end, in any order, without gaps or overlaps, boundaries matching to 1e-9
//! of the radius; a node on a shared boundary takes the inner section),
//! `elements` (radial nodes, 2 ..= 1000, default 20),
//! `azimuths` (1 ..= 720, default 16), `inflow` ("none" | "uniform" | "bem" |
//! "pitt_peters", default "uniform"; "pitt_peters" needs `azimuths >= 4`),
//! `tip_loss` (bool, default false), exactly one of
//! `blade_mass_kg` (0.01 ..= 1e4 kg per blade) or `blade_linear_density_kgpm`
//! (0.01 ..= 1000 kg/m), `hub_mass_kg` (0 ..= 1e4 kg, default 0),
//! `hub_inertia_kgm2` (hub spin inertia, 0 ..= 1e6 kg m^2, default 0),
//! `[rotor.hub]` (blade attachment and flapping: `type`, `flap_hinge_offset_m`,
//! `flap_spring_nm_per_rad`, `flap_damper_nms_per_rad`, `precone_deg`,
//! `flap_stops_deg`, `pitch_flap_coupling_deg`; ranges in the `hub` module).
//!
//! `[deployment]` (optional; absent = rotor stays stowed): exactly one of
//! `time_s` (0 ..= 1e6 s) or `altitude_m` (above ground, 0 ..= 86000 m),
//! `unfold_time_s` (0 ..= 60 s, default 0.5; loads ramp in linearly),
//! `initial_rpm` (0 ..= 10000 rpm, default 0).
//!
//! `[environment]` (optional; see `docs/wind.md`): `wind_ned_mps = [n, e, d]`
//! (uniform steady wind, |each| <= 200 m/s, default 0), or its horizontal part
//! as `wind_speed_mps` (0 ..= 200 m/s) toward `wind_direction_deg` (0 <= x <
//! 360, clockwise from north; both or neither, `wind_ned_mps` then gives only
//! the down part); `[[environment.gusts]]`
//! entries (they add where they overlap) with `start_s` (0 ..= 1e6 s),
//! `duration_s` (0 < x <= 1e6 s), `speed_mps` (horizontal, |v| <= 200 m/s) with `direction_deg` (0
//! <= x < 360, direction the air moves toward, clockwise from north),
//! `vertical_speed_mps` (|v| <= 200 m/s, positive up, default 0; either speed
//! may be given alone), `profile` ("step" | "one_minus_cos" | "ramp", default
//! "step") and, for a ramp only, `ramp_s` (0 < x <= duration_s / 2);
//! `[environment.wind_profile]`: `law` ("power" | "log"), `speed_mps` (0 ..=
//! 200 m/s at `reference_height_m`, 0 < x <= 86000 m, default 10),
//! `direction_deg`, `exponent` (power, 0 < x <= 1, default 1/7) or
//! `roughness_m` (log, 0 < x < reference_height_m, required), `top_height_m`
//! (optional, held above it); added to `wind_ned_mps`;
//! `[environment.turbulence]`: `model` ("dryden" | "von_karman") and either
//! `intensity` ("light" | "moderate" | "severe", MIL-F-8785C levels over
//! height) with optional `wind_20ft_mps` (0 ..= 200 m/s, default 15 / 30 / 45
//! kt), or `sigma_mps = [u, v, w]` (0 ..= 50 m/s) with `scale_m = [u, v, w]`
//! (0 < x <= 1e5 m); seeded from `seed`. Gravity (see `docs/gravity.md`):
//! `gravity` ("us76" | "wgs84", default "us76"); with "wgs84" `latitude_deg`
//! (-90 ..= 90, required) and `earth_rotation` (default false).
//!
//! `[fsw]` (optional; used only with flight software in the loop, see
//! [`FswSpec`] for each key's range): `period_s` (a whole multiple of
//! `simulation.dt_s`; default the multiple nearest to 0.01 s), `actuator_latency_s` (0 ..= 10 s, default
//! 0.002), `timeout_s` (0 < x <= 3600 s, default 2; wall-clock silence before
//! `fsw_lost`), `handshake_timeout_s` (default 10 s), `stale_frames` (1 ..= 1000000 frames
//! without a fresh valid command before `fsw_stale`, default 10), `on_lost` ("abort" |
//! "hold", default "abort"), and the FSW parameters sent in the handshake:
//! `deploy_altitude_m` (height above ground; default `deployment.altitude_m`
//! when that trigger is used, else `initial.altitude_m`), `collective_deg`
//! (default `rotor.collective_deg`), `collective_min_deg` / `collective_max_deg`
//! (actuator range, -45 ..= 45, default -20 / 20; also the range the plant
//! validates commands against), `deploy_max_dynamic_pressure_pa` (> 0 or
//! `inf`, default inf), `backup_deploy_time_s` (>= 0, default 0 = none),
//! `rotor_rpm_setpoint` / `rotor_rpm_min` / `rotor_rpm_max` (default 1000 /
//! 600 / 1500 rpm), `flare` (bool, default false), `flare_time_to_impact_s`
//! (0 < x <= 60 s, default 2), `flare_collective_deg` (default 10, in the
//! actuator range).
//!
//! `[[faults]]` (optional, at most 64 entries): the fault timeline, see
//! [`faults`] for the targets, kinds, triggers and parameters.
//!
//! `[actuators]` (optional; closed loop only, see [`actuators`] for the keys,
//! ranges and defaults): `[actuators.deploy]` `latch_delay_s` (default 0.05 s),
//! `[actuators.collective]` `min_deg` / `max_deg` (hard stops, default the
//! `[fsw]` collective range), `rate_limit_deg_s` (default 60 deg/s, `inf` =
//! none), `time_constant_s` (default 0.05 s, 0 = none).
//!
//! `[output]` (optional): reserved; must be empty.
//!
//! `[sensors]` (optional; used with flight software in the loop): `ideal`
//! (bool, default false: every noise, bias, lag, latency, saturation and
//! quantisation off, every rate = the frame rate; `present` and the validity
//! envelopes still apply), and one optional section per sensor, each with
//! `present` (bool, default true), `rate_hz` (0 < x <= 10000 Hz) and its
//! parameters (every sigma, density, walk and resolution >= 0, 0 = off, up
//! to a part 10 to 1000 times worse than any real one of its class; defaults
//! and the part they are modelled on in [`crate::sensors::params`]):
//! `[sensors.imu]` (MPU-6000 class, 100 Hz): `accel_noise_density_mps2_per_sqrt_hz`,
//! `accel_bias_sigma_mps2`, `accel_bias_walk_mps2_per_sqrt_s`, `accel_range_mps2`
//! (> 0), `accel_resolution_mps2`, `gyro_noise_density_deg_s_per_sqrt_hz`,
//! `gyro_bias_sigma_deg_s`, `gyro_bias_walk_deg_s_per_sqrt_s`, `gyro_range_deg_s`
//! (> 0), `gyro_resolution_deg_s` (white noise as a density: per-sample sigma =
//! density * sqrt(rate_hz)); `[sensors.baro]` (MS5611, 50 Hz): `noise_sigma_pa`,
//! `bias_sigma_pa`, `time_constant_s` (0 ..= 10 s), `resolution_pa`,
//! `min_pressure_pa` / `max_pressure_pa` (valid range, max > min);
//! `[sensors.tach]` (60-tooth Hall pickup, 10 Hz): `pulses_per_rev` (1 ..=
//! 100000); `[sensors.gnss]` (u-blox M8, 5 Hz): `latency_s` (0 ..= 10 s),
//! `horizontal_sigma_m`, `vertical_sigma_m`, `velocity_sigma_mps`,
//! `position_resolution_m`, `velocity_resolution_mps`, `ceiling_altitude_m` (> 0,
//! geometric), `max_speed_mps` (> 0); `[sensors.altimeter]` (LIDAR-Lite v3,
//! 100 Hz): `noise_sigma_m`, `resolution_m`, `max_range_m` (> 0; slant range
//! height / cos(tilt)).

pub mod actuators;
mod airfoil;
mod build;
pub(crate) mod check;
mod environment;
mod error;
pub mod faults;
mod fixed_len;
mod fsw;
mod gravity;
mod hub;
pub mod overrides;
mod raw;
mod sensors;
mod spec;

use std::path::Path;

use toml::de::{DeTable, DeValue};

pub(crate) use error::read_input_file;
pub use error::{ScenarioError, ScenarioErrorKind};
pub use fsw::{
    DEFAULT_ACTUATOR_LATENCY_S, DEFAULT_FSW_PERIOD_S, DEFAULT_FSW_TIMEOUT_S,
    DEFAULT_HANDSHAKE_TIMEOUT_S, default_steps_per_period, steps_per_period,
};
pub use spec::{
    AirfoilSpec, BladeMassSpec, DeployTrigger, DeploymentSpec, DragSpec, EnvironmentSpec, FswSpec,
    GustProfileKind, GustSpec, InflowKind, InitialSpec, OnLost, RotorSpec, Scenario, SectionSpec,
    SimulationSpec, VehicleSpec,
};

pub use actuators::{ActuatorsSpec, CollectiveServoSpec, DeployActuatorSpec};
use check::Checker;
pub use faults::{FaultAction, FaultSpec, FaultStart, FaultsSpec};
pub use hub::{DEFAULT_FLAP_STOPS_DEG, HubSpec};
use raw::RawScenario;

/// Names accepted by `rotor.airfoil` (the built-ins of [`crate::aero::builtin`]).
pub fn builtin_airfoil_names() -> &'static [&'static str] {
    crate::aero::builtin_names()
}

/// Reads and validates the scenario file at `path`.
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = read_input_file(path)?;
    parse_scenario(&text, path)
}

/// Validates scenario `text`; `path` names the file in errors and is the base
/// for a relative `rotor.polar_file`.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    parse_document_with(text, path, &[])
}

/// [`parse_scenario`] with `--set` style overrides written into the parsed
/// document before the validation pass (see [`overrides`]).
fn parse_document_with(
    text: &str,
    path: &Path,
    overrides: &[overrides::Override],
) -> Result<Scenario, ScenarioError> {
    let no_lookup = Checker::new(path, text, None);
    let mut document = DeTable::parse(text).map_err(|err| syntax_error(&no_lookup, &err))?;
    overrides::apply(&no_lookup, document.get_mut(), overrides)?;
    let root = DeValue::Table(document.get_ref().clone());
    let ck = Checker::new(path, text, Some(&root));
    let deserializer = toml::de::Deserializer::from(document);
    let raw: RawScenario =
        serde_path_to_error::deserialize(deserializer).map_err(|err| schema_error(&ck, &err))?;
    build::build_scenario(raw, &ck)
}

/// `` `key` (line N) `` for each of `keys`, comma separated, the lines
/// looked up in the scenario file at `path` (a key the file does not set,
/// e.g. a default, is named without a line).
pub fn describe_keys(path: &Path, keys: &[&str]) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let document = DeTable::parse(&text).ok();
    let root = document.map(|d| DeValue::Table(d.get_ref().clone()));
    keys.iter()
        .map(|key| {
            let line = root
                .as_ref()
                .and_then(|root| check::span_of_exact_key(root, key))
                .and_then(|span| check::line_and_column(&text, span.start));
            match line {
                Some((line, _)) => format!("`{key}` (line {line})"),
                None => format!("`{key}`"),
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn syntax_error(ck: &Checker<'_>, err: &toml::de::Error) -> ScenarioError {
    let message = err.message().trim_end();
    let key = match err.span() {
        Some(span) if message.starts_with("duplicate key") => check::dotted_key_at(ck.text(), span),
        _ => None,
    };
    let reason = match &key {
        Some(_) => format!("{message} (allowed: each key and each table at most once)"),
        None => message.to_owned(),
    };
    let kind = ScenarioErrorKind::Syntax { reason };
    ck.error_at(key.as_deref().unwrap_or(""), err.span(), kind)
}

fn schema_error(
    ck: &Checker<'_>,
    err: &serde_path_to_error::Error<toml::de::Error>,
) -> ScenarioError {
    let key = err.path().to_string();
    let key = if key == "." { String::new() } else { key };
    let kind = ScenarioErrorKind::Schema {
        reason: err.inner().message().to_owned(),
    };
    ck.error_at(&key, err.inner().span(), kind)
}

/// Command-line overrides of a scenario (`--dt`, `--t-end`, `--seed`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Overrides {
    /// `--dt`: plant time step, s.
    pub dt_s: Option<f64>,
    /// `--t-end`: end time, s.
    pub t_end_s: Option<f64>,
    /// `--seed`: random seed.
    pub seed: Option<u64>,
}

impl Scenario {
    /// This scenario with `overrides` applied and checked like the file keys
    /// (errors name the option, e.g. `--dt`). `t_end_s` is applied first, so
    /// both may change together.
    pub fn with_overrides(mut self, overrides: Overrides) -> Result<Self, ScenarioError> {
        if let Some(t_end_s) = overrides.t_end_s {
            self.set_t_end_s(t_end_s)?;
        }
        if let Some(dt_s) = overrides.dt_s {
            self.set_dt_s(dt_s)?;
        }
        if let Some(seed) = overrides.seed {
            self.seed = seed;
        }
        Ok(self)
    }

    /// Sets the time step, s, checked against 1e-5 ..= 0.09 and against
    /// `t_end_s` (error key `--dt`). A step longer than `log_interval_s`
    /// makes the plant log every step. An explicit `fsw.period_s` is not
    /// re-checked here (the open loop ignores it): the closed loop refuses a
    /// period that is not a whole multiple of the new step
    /// ([`FswSpec::steps_per_period`] is `None`).
    pub fn set_dt_s(&mut self, dt_s: f64) -> Result<(), ScenarioError> {
        let ck = Checker::new(&self.source_path, "", None);
        let dt_s = ck.number("--dt", dt_s, build::dt_limits())?;
        let sim = &self.simulation;
        if dt_s > sim.t_end_s {
            let allowed = format!("x <= simulation.t_end_s = {} s", sim.t_end_s);
            return Err(ck.out_of_range("--dt", dt_s, allowed));
        }

        self.simulation.dt_s = dt_s;
        Ok(())
    }

    /// Sets the end time, s, checked against dt_s ..= 1e6 (error key `--t-end`).
    pub fn set_t_end_s(&mut self, t_end_s: f64) -> Result<(), ScenarioError> {
        let ck = Checker::new(&self.source_path, "", None);
        let limits = build::t_end_limits(self.simulation.dt_s);
        self.simulation.t_end_s = ck.number("--t-end", t_end_s, limits)?;
        Ok(())
    }
}
