//! The `[[faults]]` section: a timeline of scripted faults on the sensors, the
//! actuators, the plant/FSW link and the FSW process (the vocabulary of PX4's
//! `failure` command and ArduPilot's `SIM_*` parameters).
//!
//! Each entry has a `target` (what fails), a `kind` (how), one start trigger
//! and an optional `duration_s` (absent: to the end of the run):
//!
//! - `at_s` (>= 0 s): at the first plant step at or after this sim time;
//! - `at_height_m` (0 ..= 86000 m): at the first step the height above ground
//!   is below it;
//! - `after = "<event>"` with `delay_s` (>= 0 s, default 0): that long after
//!   the first occurrence of the event ([`FaultEvent`]: `deploy_commanded`,
//!   `deploy`, `safe_deploy`, `fsw_lost`, or `fsw_mode:<MODE>` for the FSW
//!   entering the mode its handshake names `<MODE>`, e.g.
//!   `fsw_mode:AUTOROTATION`; the names are those of
//!   `fsw_interface::modes::MODE_NAMES`).
//!
//! The kind parameters (each allowed only by the kinds that use it, each kind's
//! required ones listed in [`supported_kinds`]): `value` (a bias in the
//! sensor's frame units, or the fraction of `partial`), `value_deg` (collective
//! `offset` and the `hardover` stop), `rate` (drift per second), `factor`,
//! `sigma`, `latency_s` (`delayed`, `late`; `delay_s` is the `after` offset),
//! `frames` (link `delay`), `probability` (link `drop`, `duplicate`,
//! `corrupt`, default 1), `period_s` and `duty` (`intermittent`).
//!
//! At most [`MAX_FAULTS`] entries (one bit each in `faults_active`). Every
//! error names `faults[i].key` and, for an unknown target or kind, lists the
//! supported ones. Every key is a plain TOML value, so a campaign can disperse
//! it by dotted path (`faults[0].at_s`).

use serde::Deserialize;

use super::build::MAX_ALTITUDE_M;
use super::check::{Checker, Limits};
use super::error::{ScenarioError, ScenarioErrorKind};

/// Most `[[faults]]` entries a scenario may have (bit i of `faults_active` is
/// entry i).
pub const MAX_FAULTS: usize = 64;

/// Largest extra latency of a `delayed` sensor or a `late` latch, s.
const MAX_LATENCY_S: f64 = 60.0;
/// Latest start, longest delay and duration, s (the longest run).
const MAX_TIME_S: f64 = super::build::MAX_T_END_S;
/// Largest sensor bias, drift per second or noise sigma, frame units.
const MAX_SENSOR_OFFSET: f64 = 1e6;
/// Largest scale factor magnitude of a `scale` sensor.
const MAX_SCALE_FACTOR: f64 = 1e3;
/// Largest slow-down factor of a `slow` sensor or servo.
const MAX_SLOW_FACTOR: f64 = 1e6;
/// Largest extra link latency, frames.
const MAX_LINK_DELAY_FRAMES: i64 = 10_000;

/// One `[[faults]]` entry as written: every key optional so the validation
/// pass can name what is missing or misplaced.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFault {
    pub target: Option<String>,
    pub kind: Option<String>,
    pub at_s: Option<f64>,
    pub at_height_m: Option<f64>,
    pub after: Option<String>,
    pub delay_s: Option<f64>,
    pub duration_s: Option<f64>,
    pub value: Option<f64>,
    pub value_deg: Option<f64>,
    pub rate: Option<f64>,
    pub factor: Option<f64>,
    pub sigma: Option<f64>,
    pub latency_s: Option<f64>,
    pub frames: Option<i64>,
    pub probability: Option<f64>,
    pub period_s: Option<f64>,
    pub duty: Option<f64>,
}

/// The validated `[[faults]]` timeline (in file order: entry i is bit i).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FaultsSpec {
    /// The entries, at most [`MAX_FAULTS`].
    pub entries: Vec<FaultSpec>,
}

impl FaultsSpec {
    /// True when no fault is scripted.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// True when some entry targets the FSW process (these need a child FSW).
    pub fn needs_fsw_process(&self) -> bool {
        self.entries
            .iter()
            .any(|e| matches!(e.action, FaultAction::Fsw(_)))
    }
}

/// One validated `[[faults]]` entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultSpec {
    /// `target` and `kind` with the kind's parameters.
    pub action: FaultAction,
    /// `at_s`, `at_height_m` or `after` + `delay_s`.
    pub start: FaultStart,
    /// `duration_s`: how long it lasts once started, s (> 0; `None`: to the
    /// end of the run; instantaneous kinds take none).
    pub duration_s: Option<f64>,
}

/// When an entry starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultStart {
    /// `at_s`: the first step at or after this sim time, s.
    AtTime(f64),
    /// `at_height_m`: the first step the height above ground is below this, m.
    AtHeight(f64),
    /// `after` + `delay_s`: this long after the event's first occurrence.
    After {
        /// The event.
        event: FaultEvent,
        /// `delay_s`: delay after the event, s (>= 0).
        delay_s: f64,
    },
}

/// Events a fault can start after (`after = "<name>"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultEvent {
    /// `deploy_commanded`: the deploy release latch fired.
    DeployCommanded,
    /// `deploy`: the rotor was released.
    Deploy,
    /// `safe_deploy`: the plant fired the latch itself (FSW lost, policy hold).
    SafeDeploy,
    /// `fsw_lost`: the FSW was declared lost.
    FswLost,
    /// `fsw_mode:<MODE>`: the FSW reported entering the mode it names `<MODE>`
    /// in its handshake, `<MODE>` one of `fsw_interface::modes::MODE_NAMES`
    /// (held as that table's code; an FSW's mode code counts by its name,
    /// so an FSW that names no mode triggers none).
    FswMode(u32),
}

/// Prefix of the `after` value naming an FSW mode.
const FSW_MODE_PREFIX: &str = "fsw_mode:";

impl FaultEvent {
    /// The plain event names (besides `fsw_mode:<MODE>`).
    const NAMED: [(FaultEvent, &'static str); 4] = [
        (FaultEvent::DeployCommanded, "deploy_commanded"),
        (FaultEvent::Deploy, "deploy"),
        (FaultEvent::SafeDeploy, "safe_deploy"),
        (FaultEvent::FswLost, "fsw_lost"),
    ];

    /// The value as written in `after`.
    pub fn name(self) -> String {
        match self {
            FaultEvent::FswMode(code) => format!(
                "{FSW_MODE_PREFIX}{}",
                fsw_interface::modes::mode_name(code).unwrap_or("?")
            ),
            named => Self::NAMED
                .iter()
                .find(|(e, _)| *e == named)
                .map_or_else(String::new, |(_, n)| (*n).to_owned()),
        }
    }

    /// Parses an `after` value.
    pub fn parse(text: &str) -> Option<Self> {
        if let Some(mode) = text.strip_prefix(FSW_MODE_PREFIX) {
            return fsw_interface::modes::mode_code(mode).map(FaultEvent::FswMode);
        }
        Self::NAMED
            .iter()
            .find(|(_, n)| *n == text)
            .map(|(e, _)| *e)
    }

    /// Every accepted `after` value, for messages.
    pub fn allowed() -> String {
        let mut names: Vec<String> = Self::NAMED.iter().map(|(_, n)| (*n).to_owned()).collect();
        let modes: Vec<&str> = fsw_interface::modes::MODE_NAMES
            .iter()
            .filter(|(code, _)| *code != fsw_interface::modes::MODE_NONE)
            .map(|&(_, name)| name)
            .collect();
        names.push(format!("{FSW_MODE_PREFIX}<{}>", modes.join("|")));
        names.join(", ")
    }
}

/// What fails and how, with the kind's parameters (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultAction {
    /// `sensors.*`: a sensor's reading in the frame the FSW receives.
    Sensor(SensorTarget, SensorFault),
    /// `actuators.collective`: the collective pitch servo.
    Collective(CollectiveFault),
    /// `actuators.deploy`: the deploy release latch.
    Deploy(DeployFault),
    /// `link.sensor` / `link.command`: the plant/FSW link.
    Link(LinkDirection, LinkFault),
    /// `fsw`: the FSW process.
    Fsw(FswFault),
}

/// The sensors a fault can target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorTarget {
    /// `sensors.imu.accel`: the IMU specific force (shares the IMU valid bit).
    ImuAccel,
    /// `sensors.imu.gyro`: the IMU body rates (shares the IMU valid bit).
    ImuGyro,
    /// `sensors.baro`: static pressure.
    Baro,
    /// `sensors.tach`: rotor speed.
    Tach,
    /// `sensors.gnss`: position (bias, drift, noise) and velocity.
    Gnss,
    /// `sensors.altimeter`: range to the ground.
    Altimeter,
}

/// How a sensor fails (values in the frame's SI units: m/s^2, rad/s, Pa, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorFault {
    /// `off`: no data, valid bit clear.
    Off,
    /// `stuck`: frozen at the value of the onset frame, valid bit still set.
    Stuck,
    /// `bias`: `value` added.
    Bias {
        /// `value`: the offset, frame units.
        value: f64,
    },
    /// `drift`: `rate` times the time since the onset added.
    Drift {
        /// `rate`: frame units per second.
        rate_per_s: f64,
    },
    /// `scale`: multiplied by `factor`.
    Scale {
        /// `factor`: finite.
        factor: f64,
    },
    /// `noise`: extra white noise of standard deviation `sigma`.
    Noise {
        /// `sigma`: frame units (>= 0).
        sigma: f64,
    },
    /// `garbage`: uniform random values over the sensor's range, valid bit set.
    Garbage,
    /// `nan`: non-finite values, valid bit set.
    Nan,
    /// `delayed`: the reading of `latency_s` earlier (whole frames).
    Delayed {
        /// `latency_s`: extra latency, s (> 0).
        latency_s: f64,
    },
    /// `slow`: the sensor's update rate divided by `factor`.
    Slow {
        /// `factor`: > 1.
        factor: f64,
    },
    /// `intermittent`: off for `duty` of every `period_s`, at a seeded phase.
    Intermittent {
        /// `period_s`: s (> 0).
        period_s: f64,
        /// `duty`: fraction of each period without data (0 < x <= 1).
        duty: f64,
    },
}

/// How the collective servo fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CollectiveFault {
    /// `stuck`: the servo is frozen where it is.
    Stuck,
    /// `slow`: rate limit divided by `factor`.
    Slow {
        /// `factor`: > 1.
        factor: f64,
    },
    /// `offset`: the blade pitch is the servo position plus `value_deg`.
    Offset {
        /// `value_deg` converted, rad.
        offset_rad: f64,
    },
    /// `hardover`: runs to `value_deg` at the rate limit, whatever the command.
    Hardover {
        /// `value_deg` converted: the stop it runs to, rad.
        stop_rad: f64,
    },
    /// `ignore`: commands do not reach the servo (it keeps the last one).
    Ignore,
}

/// How the deploy release latch fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeployFault {
    /// `fail`: the latch does not fire while the fault is active.
    Fail,
    /// `late`: a firing while active releases `latency_s` later.
    Late {
        /// `latency_s`: extra delay, s (> 0).
        latency_s: f64,
    },
    /// `spurious`: the latch fires at the start time without a command.
    Spurious,
    /// `partial`: the unfold stops at fraction `value` of the rotor loads.
    Partial {
        /// `value`: 0 <= x < 1.
        fraction: f64,
    },
}

/// Which way a link fault acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkDirection {
    /// `link.sensor`: plant-to-FSW sensor frames.
    Sensor,
    /// `link.command`: FSW-to-plant commands.
    Command,
}

/// How the link fails (each draw seeded per entry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkFault {
    /// `drop`: each message lost with `probability`.
    Drop {
        /// `probability`: 0 < p <= 1 (1: all).
        probability: f64,
    },
    /// `delay`: `frames` extra frames of latency.
    Delay {
        /// `frames`: >= 1.
        frames: u64,
    },
    /// `duplicate`: each message delivered twice with `probability`.
    Duplicate {
        /// `probability`: 0 < p <= 1.
        probability: f64,
    },
    /// `corrupt`: random payload bytes with `probability` (the receiver's
    /// validation rejects them; counted).
    Corrupt {
        /// `probability`: 0 < p <= 1.
        probability: f64,
    },
}

/// How the FSW process fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FswFault {
    /// `kill`: SIGKILL.
    Kill,
    /// `hang`: SIGSTOP for `duration_s`, then SIGCONT.
    Hang,
    /// `restart`: SIGKILL, then the plant starts the FSW again (same run id).
    Restart,
}

/// The target names, in the order of the support matrix.
pub const FAULT_TARGETS: [&str; 11] = [
    "sensors.imu.accel",
    "sensors.imu.gyro",
    "sensors.baro",
    "sensors.tach",
    "sensors.gnss",
    "sensors.altimeter",
    "actuators.collective",
    "actuators.deploy",
    "link.sensor",
    "link.command",
    "fsw",
];

/// The parameter keys of a kind: required ones, optional ones.
struct KindKeys {
    name: &'static str,
    required: &'static [&'static str],
    optional: &'static [&'static str],
    /// False for kinds that act once (no `duration_s`).
    lasting: bool,
}

const fn kind(
    name: &'static str,
    required: &'static [&'static str],
    optional: &'static [&'static str],
    lasting: bool,
) -> KindKeys {
    KindKeys {
        name,
        required,
        optional,
        lasting,
    }
}

const SENSOR_KINDS: &[KindKeys] = &[
    kind("off", &[], &[], true),
    kind("stuck", &[], &[], true),
    kind("bias", &["value"], &[], true),
    kind("drift", &["rate"], &[], true),
    kind("scale", &["factor"], &[], true),
    kind("noise", &["sigma"], &[], true),
    kind("garbage", &[], &[], true),
    kind("nan", &[], &[], true),
    kind("delayed", &["latency_s"], &[], true),
    kind("slow", &["factor"], &[], true),
    kind("intermittent", &["period_s", "duty"], &[], true),
];
const COLLECTIVE_KINDS: &[KindKeys] = &[
    kind("stuck", &[], &[], true),
    kind("slow", &["factor"], &[], true),
    kind("offset", &["value_deg"], &[], true),
    kind("hardover", &["value_deg"], &[], true),
    kind("ignore", &[], &[], true),
];
const DEPLOY_KINDS: &[KindKeys] = &[
    kind("fail", &[], &[], true),
    kind("late", &["latency_s"], &[], true),
    kind("spurious", &[], &[], false),
    kind("partial", &["value"], &[], false),
];
const SENSOR_LINK_KINDS: &[KindKeys] = &[
    kind("drop", &[], &["probability"], true),
    kind("delay", &["frames"], &[], true),
    kind("duplicate", &[], &["probability"], true),
];
const COMMAND_LINK_KINDS: &[KindKeys] = &[
    kind("drop", &[], &["probability"], true),
    kind("delay", &["frames"], &[], true),
    kind("duplicate", &[], &["probability"], true),
    kind("corrupt", &[], &["probability"], true),
];
const FSW_KINDS: &[KindKeys] = &[
    kind("kill", &[], &[], false),
    kind("hang", &["duration_s"], &[], true),
    kind("restart", &[], &[], false),
];

/// Every kind parameter key.
const PARAMETER_KEYS: [&str; 10] = [
    "value",
    "value_deg",
    "rate",
    "factor",
    "sigma",
    "latency_s",
    "frames",
    "probability",
    "period_s",
    "duty",
];

/// The kinds `target` supports (`None`: unknown target).
fn kinds_of(target: &str) -> Option<&'static [KindKeys]> {
    Some(match target {
        t if t.starts_with("sensors.") && FAULT_TARGETS[..6].contains(&t) => SENSOR_KINDS,
        "actuators.collective" => COLLECTIVE_KINDS,
        "actuators.deploy" => DEPLOY_KINDS,
        "link.sensor" => SENSOR_LINK_KINDS,
        "link.command" => COMMAND_LINK_KINDS,
        "fsw" => FSW_KINDS,
        _ => return None,
    })
}

/// The kinds `target` supports, comma separated (`None`: unknown target).
pub fn supported_kinds(target: &str) -> Option<String> {
    let kinds = kinds_of(target)?;
    let described: Vec<String> = kinds
        .iter()
        .map(|k| {
            if k.required.is_empty() {
                k.name.to_owned()
            } else {
                format!("{} ({})", k.name, k.required.join(", "))
            }
        })
        .collect();
    Some(described.join(", "))
}

/// Validates the `[[faults]]` array (absent: no faults).
pub(crate) fn build_faults(
    raw: Option<Vec<RawFault>>,
    ck: &Checker<'_>,
) -> Result<FaultsSpec, ScenarioError> {
    let raw = raw.unwrap_or_default();
    if raw.len() > MAX_FAULTS {
        let kind = ScenarioErrorKind::Inconsistent {
            reason: format!("{} [[faults]] entries given", raw.len()),
            allowed: format!("at most {MAX_FAULTS} entries"),
        };
        return Err(ck.error("faults", kind));
    }
    let entries = raw
        .iter()
        .enumerate()
        .map(|(i, r)| build_fault(r, &format!("faults[{i}]"), ck))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(FaultsSpec { entries })
}

fn build_fault(raw: &RawFault, prefix: &str, ck: &Checker<'_>) -> Result<FaultSpec, ScenarioError> {
    let key = |name: &str| format!("{prefix}.{name}");
    let targets = FAULT_TARGETS.join(", ");
    let target = ck.required(&key("target"), raw.target.as_deref(), &targets)?;
    let kinds = kinds_of(target).ok_or_else(|| {
        let kind = ScenarioErrorKind::UnknownName {
            value: target.to_owned(),
            allowed: targets.clone(),
        };
        ck.error(&key("target"), kind)
    })?;
    let allowed_kinds = supported_kinds(target).unwrap_or_default();
    let kind_name = ck.required(&key("kind"), raw.kind.as_deref(), &allowed_kinds)?;
    let keys = kinds.iter().find(|k| k.name == kind_name).ok_or_else(|| {
        let kind = ScenarioErrorKind::UnknownName {
            value: kind_name.to_owned(),
            allowed: format!("for target \"{target}\": {allowed_kinds}"),
        };
        ck.error(&key("kind"), kind)
    })?;
    check_parameter_keys(raw, keys, target, prefix, ck)?;
    let start = build_start(raw, prefix, ck)?;
    let duration_s = build_duration(raw, keys, target, prefix, ck)?;
    let action = build_action(raw, target, kind_name, prefix, ck)?;
    Ok(FaultSpec {
        action,
        start,
        duration_s,
    })
}

/// The value of parameter `name` of `raw`, as given (integers as f64).
fn parameter(raw: &RawFault, name: &str) -> Option<f64> {
    match name {
        "value" => raw.value,
        "value_deg" => raw.value_deg,
        "rate" => raw.rate,
        "factor" => raw.factor,
        "sigma" => raw.sigma,
        "latency_s" => raw.latency_s,
        "frames" => raw.frames.map(|f| f as f64),
        "probability" => raw.probability,
        "period_s" => raw.period_s,
        "duty" => raw.duty,
        "duration_s" => raw.duration_s,
        _ => None,
    }
}

/// Every parameter given is used by the kind, and every required one is given.
fn check_parameter_keys(
    raw: &RawFault,
    keys: &KindKeys,
    target: &str,
    prefix: &str,
    ck: &Checker<'_>,
) -> Result<(), ScenarioError> {
    let used: Vec<&str> = keys.required.iter().chain(keys.optional).copied().collect();
    let used_text = if used.is_empty() {
        "none".to_owned()
    } else {
        used.join(", ")
    };
    for name in PARAMETER_KEYS {
        if parameter(raw, name).is_some() && !used.contains(&name) {
            let kind = ScenarioErrorKind::Inconsistent {
                reason: format!(
                    "kind \"{}\" of target \"{target}\" does not use `{name}`",
                    keys.name
                ),
                allowed: format!("the parameters of this kind: {used_text}"),
            };
            return Err(ck.error(&format!("{prefix}.{name}"), kind));
        }
    }
    for name in keys.required {
        if parameter(raw, name).is_none() {
            let kind = ScenarioErrorKind::Missing {
                allowed: format!(
                    "kind \"{}\" of target \"{target}\" requires `{name}`",
                    keys.name
                ),
            };
            return Err(ck.error(&format!("{prefix}.{name}"), kind));
        }
    }
    Ok(())
}

fn build_start(
    raw: &RawFault,
    prefix: &str,
    ck: &Checker<'_>,
) -> Result<FaultStart, ScenarioError> {
    let key = |name: &str| format!("{prefix}.{name}");
    let given = [
        ("at_s", raw.at_s.is_some()),
        ("at_height_m", raw.at_height_m.is_some()),
        ("after", raw.after.is_some()),
    ];
    let present: Vec<&str> = given.iter().filter(|g| g.1).map(|g| g.0).collect();
    match present.as_slice() {
        [] => {
            let kind = ScenarioErrorKind::Missing {
                allowed: "exactly one start: at_s (s), at_height_m (m) or after (event name, with delay_s)"
                    .to_owned(),
            };
            return Err(ck.error(&key("at_s"), kind));
        }
        [_] => {}
        [first, second, ..] => {
            let kind = ScenarioErrorKind::BothGiven { other: key(first) };
            return Err(ck.error(&key(second), kind));
        }
    }
    if raw.delay_s.is_some() && raw.after.is_none() {
        let kind = ScenarioErrorKind::Inconsistent {
            reason: "delay_s is the delay after the `after` event, and no `after` is given"
                .to_owned(),
            allowed: "delay_s only together with after".to_owned(),
        };
        return Err(ck.error(&key("delay_s"), kind));
    }
    if let Some(t_s) = raw.at_s {
        let t_s = ck.number(&key("at_s"), t_s, Limits::closed(0.0, MAX_TIME_S, "s"))?;
        return Ok(FaultStart::AtTime(t_s));
    }
    if let Some(h_m) = raw.at_height_m {
        let limits = Limits::closed(0.0, MAX_ALTITUDE_M, "m above ground");
        let h_m = ck.number(&key("at_height_m"), h_m, limits)?;
        return Ok(FaultStart::AtHeight(h_m));
    }
    let name = raw.after.as_deref().unwrap_or_default();
    let event = FaultEvent::parse(name).ok_or_else(|| {
        let kind = ScenarioErrorKind::UnknownName {
            value: name.to_owned(),
            allowed: FaultEvent::allowed(),
        };
        ck.error(&key("after"), kind)
    })?;
    let delay_s = ck.number_or(
        &key("delay_s"),
        raw.delay_s,
        0.0,
        Limits::closed(0.0, MAX_TIME_S, "s"),
    )?;
    Ok(FaultStart::After { event, delay_s })
}

fn build_duration(
    raw: &RawFault,
    keys: &KindKeys,
    target: &str,
    prefix: &str,
    ck: &Checker<'_>,
) -> Result<Option<f64>, ScenarioError> {
    let key = format!("{prefix}.duration_s");
    let Some(duration_s) = raw.duration_s else {
        return Ok(None);
    };
    if !keys.lasting {
        let kind = ScenarioErrorKind::Inconsistent {
            reason: format!(
                "kind \"{}\" of target \"{target}\" acts once and has no duration",
                keys.name
            ),
            allowed: "no duration_s for this kind".to_owned(),
        };
        return Err(ck.error(&key, kind));
    }
    ck.number(&key, duration_s, Limits::above_to(0.0, MAX_TIME_S, "s"))
        .map(Some)
}

/// The probability of a link fault (default 1: every message).
fn probability(raw: &RawFault, prefix: &str, ck: &Checker<'_>) -> Result<f64, ScenarioError> {
    let limits = Limits::above_to(0.0, 1.0, "(probability per message)");
    ck.number_or(
        &format!("{prefix}.probability"),
        raw.probability,
        1.0,
        limits,
    )
}

/// A required parameter (presence already checked) inside `limits`.
fn param(
    raw: &RawFault,
    name: &str,
    prefix: &str,
    limits: Limits,
    ck: &Checker<'_>,
) -> Result<f64, ScenarioError> {
    let key = format!("{prefix}.{name}");
    ck.required_number(&key, parameter(raw, name), limits)
}

fn build_action(
    raw: &RawFault,
    target: &str,
    kind: &str,
    prefix: &str,
    ck: &Checker<'_>,
) -> Result<FaultAction, ScenarioError> {
    let p = |name: &str, limits: Limits| param(raw, name, prefix, limits, ck);
    let latency = || p("latency_s", Limits::above_to(0.0, MAX_LATENCY_S, "s"));
    let slow_factor = || {
        p(
            "factor",
            Limits::above_to(1.0, MAX_SLOW_FACTOR, "(rate divided by it)"),
        )
    };
    let collective_deg = || p("value_deg", Limits::magnitude(45.0, "deg"));
    Ok(match target {
        "actuators.collective" => FaultAction::Collective(match kind {
            "stuck" => CollectiveFault::Stuck,
            "slow" => CollectiveFault::Slow {
                factor: slow_factor()?,
            },
            "offset" => CollectiveFault::Offset {
                offset_rad: collective_deg()?.to_radians(),
            },
            "hardover" => CollectiveFault::Hardover {
                stop_rad: collective_deg()?.to_radians(),
            },
            _ => CollectiveFault::Ignore,
        }),
        "actuators.deploy" => FaultAction::Deploy(match kind {
            "fail" => DeployFault::Fail,
            "late" => DeployFault::Late {
                latency_s: latency()?,
            },
            "spurious" => DeployFault::Spurious,
            _ => DeployFault::Partial {
                fraction: p(
                    "value",
                    Limits::from_below(0.0, 1.0, "(fraction of the loads)"),
                )?,
            },
        }),
        "link.sensor" | "link.command" => {
            let direction = if target == "link.sensor" {
                LinkDirection::Sensor
            } else {
                LinkDirection::Command
            };
            let fault = match kind {
                "drop" => LinkFault::Drop {
                    probability: probability(raw, prefix, ck)?,
                },
                "delay" => {
                    let key = format!("{prefix}.frames");
                    let frames = ck.integer(&key, raw.frames, None, (1, MAX_LINK_DELAY_FRAMES))?;
                    LinkFault::Delay {
                        frames: frames.unsigned_abs(),
                    }
                }
                "duplicate" => LinkFault::Duplicate {
                    probability: probability(raw, prefix, ck)?,
                },
                _ => LinkFault::Corrupt {
                    probability: probability(raw, prefix, ck)?,
                },
            };
            FaultAction::Link(direction, fault)
        }
        "fsw" => FaultAction::Fsw(match kind {
            "kill" => FswFault::Kill,
            "hang" => FswFault::Hang,
            _ => FswFault::Restart,
        }),
        sensor => FaultAction::Sensor(sensor_target(sensor), sensor_fault(raw, kind, prefix, ck)?),
    })
}

fn sensor_target(target: &str) -> SensorTarget {
    match target {
        "sensors.imu.accel" => SensorTarget::ImuAccel,
        "sensors.imu.gyro" => SensorTarget::ImuGyro,
        "sensors.baro" => SensorTarget::Baro,
        "sensors.tach" => SensorTarget::Tach,
        "sensors.gnss" => SensorTarget::Gnss,
        _ => SensorTarget::Altimeter,
    }
}

fn sensor_fault(
    raw: &RawFault,
    kind: &str,
    prefix: &str,
    ck: &Checker<'_>,
) -> Result<SensorFault, ScenarioError> {
    let p = |name: &str, limits: Limits| param(raw, name, prefix, limits, ck);
    Ok(match kind {
        "off" => SensorFault::Off,
        "stuck" => SensorFault::Stuck,
        "bias" => SensorFault::Bias {
            value: p(
                "value",
                Limits::magnitude(MAX_SENSOR_OFFSET, "(frame units)"),
            )?,
        },
        "drift" => SensorFault::Drift {
            rate_per_s: p(
                "rate",
                Limits::magnitude(MAX_SENSOR_OFFSET, "(frame units per s)"),
            )?,
        },
        "scale" => SensorFault::Scale {
            factor: p("factor", Limits::magnitude(MAX_SCALE_FACTOR, ""))?,
        },
        "noise" => SensorFault::Noise {
            sigma: p(
                "sigma",
                Limits::closed(0.0, MAX_SENSOR_OFFSET, "(frame units)"),
            )?,
        },
        "garbage" => SensorFault::Garbage,
        "nan" => SensorFault::Nan,
        "delayed" => SensorFault::Delayed {
            latency_s: p("latency_s", Limits::above_to(0.0, MAX_LATENCY_S, "s"))?,
        },
        "slow" => SensorFault::Slow {
            factor: p(
                "factor",
                Limits::above_to(1.0, MAX_SLOW_FACTOR, "(rate divided by it)"),
            )?,
        },
        _ => SensorFault::Intermittent {
            period_s: p("period_s", Limits::above_to(0.0, MAX_TIME_S, "s"))?,
            duty: p(
                "duty",
                Limits::above_to(0.0, 1.0, "(fraction of each period off)"),
            )?,
        },
    })
}

impl FaultAction {
    /// The `target` as written.
    pub fn target_name(&self) -> &'static str {
        match self {
            FaultAction::Sensor(target, _) => match target {
                SensorTarget::ImuAccel => FAULT_TARGETS[0],
                SensorTarget::ImuGyro => FAULT_TARGETS[1],
                SensorTarget::Baro => FAULT_TARGETS[2],
                SensorTarget::Tach => FAULT_TARGETS[3],
                SensorTarget::Gnss => FAULT_TARGETS[4],
                SensorTarget::Altimeter => FAULT_TARGETS[5],
            },
            FaultAction::Collective(_) => FAULT_TARGETS[6],
            FaultAction::Deploy(_) => FAULT_TARGETS[7],
            FaultAction::Link(LinkDirection::Sensor, _) => FAULT_TARGETS[8],
            FaultAction::Link(LinkDirection::Command, _) => FAULT_TARGETS[9],
            FaultAction::Fsw(_) => FAULT_TARGETS[10],
        }
    }

    /// The `kind` as written.
    pub fn kind_name(&self) -> &'static str {
        match self {
            FaultAction::Sensor(_, fault) => match fault {
                SensorFault::Off => "off",
                SensorFault::Stuck => "stuck",
                SensorFault::Bias { .. } => "bias",
                SensorFault::Drift { .. } => "drift",
                SensorFault::Scale { .. } => "scale",
                SensorFault::Noise { .. } => "noise",
                SensorFault::Garbage => "garbage",
                SensorFault::Nan => "nan",
                SensorFault::Delayed { .. } => "delayed",
                SensorFault::Slow { .. } => "slow",
                SensorFault::Intermittent { .. } => "intermittent",
            },
            FaultAction::Collective(fault) => match fault {
                CollectiveFault::Stuck => "stuck",
                CollectiveFault::Slow { .. } => "slow",
                CollectiveFault::Offset { .. } => "offset",
                CollectiveFault::Hardover { .. } => "hardover",
                CollectiveFault::Ignore => "ignore",
            },
            FaultAction::Deploy(fault) => match fault {
                DeployFault::Fail => "fail",
                DeployFault::Late { .. } => "late",
                DeployFault::Spurious => "spurious",
                DeployFault::Partial { .. } => "partial",
            },
            FaultAction::Link(_, fault) => match fault {
                LinkFault::Drop { .. } => "drop",
                LinkFault::Delay { .. } => "delay",
                LinkFault::Duplicate { .. } => "duplicate",
                LinkFault::Corrupt { .. } => "corrupt",
            },
            FaultAction::Fsw(fault) => match fault {
                FswFault::Kill => "kill",
                FswFault::Hang => "hang",
                FswFault::Restart => "restart",
            },
        }
    }

    /// The kind's parameters as `key = value` text in file units (empty when none).
    pub fn parameters_text(&self) -> String {
        let kv = |k: &str, v: f64| format!("{k} = {v}");
        match *self {
            FaultAction::Sensor(_, fault) => match fault {
                SensorFault::Bias { value } => kv("value", value),
                SensorFault::Drift { rate_per_s } => kv("rate", rate_per_s),
                SensorFault::Scale { factor } | SensorFault::Slow { factor } => {
                    kv("factor", factor)
                }
                SensorFault::Noise { sigma } => kv("sigma", sigma),
                SensorFault::Delayed { latency_s } => kv("latency_s", latency_s),
                SensorFault::Intermittent { period_s, duty } => {
                    format!("{}, {}", kv("period_s", period_s), kv("duty", duty))
                }
                _ => String::new(),
            },
            FaultAction::Collective(fault) => match fault {
                CollectiveFault::Slow { factor } => kv("factor", factor),
                CollectiveFault::Offset { offset_rad } => kv("value_deg", offset_rad.to_degrees()),
                CollectiveFault::Hardover { stop_rad } => kv("value_deg", stop_rad.to_degrees()),
                _ => String::new(),
            },
            FaultAction::Deploy(fault) => match fault {
                DeployFault::Late { latency_s } => kv("latency_s", latency_s),
                DeployFault::Partial { fraction } => kv("value", fraction),
                _ => String::new(),
            },
            FaultAction::Link(_, fault) => match fault {
                LinkFault::Drop { probability }
                | LinkFault::Duplicate { probability }
                | LinkFault::Corrupt { probability } => kv("probability", probability),
                LinkFault::Delay { frames } => format!("frames = {frames}"),
            },
            FaultAction::Fsw(_) => String::new(),
        }
    }
}
