//! The recovery sequencer: an explicit [`Mode`] state machine, one step per
//! sensor frame, every transition returned with its reason code
//! (`fsw_interface::modes::REASON_*`) and text.
//!
//! | from | to | guard (reason) |
//! |---|---|---|
//! | ARMED | DEPLOY | deploy switch reads deployed (DEPLOY_SWITCH); valid baro, height < `deploy_altitude_m` and q < `deploy_max_dynamic_pressure_pa`, or q still above it [`DEPLOY_Q_WAIT_S`] after the height was passed, or, above that height, q at [`DEPLOY_Q_MARGIN`] of its limit while the fall accelerates (DEPLOY_ALTITUDE); baro invalid and t >= `backup_deploy_time_s` (BACKUP_TIMER) |
//! | DEPLOY | SPIN_UP | deploy switch reads deployed (DEPLOY_SWITCH); [`DEPLOY_TIMEOUT_S`] in DEPLOY (TIMEOUT) |
//! | SPIN_UP | AUTOROTATION | rotor speed >= `spin_up_fraction` x set point (ROTOR_SPUN_UP); `spin_up_timeout_s` in SPIN_UP (TIMEOUT) |
//! | SPIN_UP, AUTOROTATION | FLARE | flare enabled, below [`crate::flare::FLARE_MAX_HEIGHT_M`], flare-aware time to impact ([`crate::flare`]) < `flare_time_to_impact_s`, plus [`DEGRADED_FLARE_LEAD_S`] without the altimeter or the IMU (TIME_TO_IMPACT) |
//! | SPIN_UP, AUTOROTATION | SAFE | rotor speed invalid for [`TACH_LOSS_TIMEOUT_S`] (SENSOR_INVALID) |
//! | SAFE | FLARE | as from AUTOROTATION, on the rotor speed estimated from the map ([`crate::rotor_speed`]) |
//! | SPIN_UP .. FLARE, SAFE | TOUCHDOWN | touchdown detected (TOUCHDOWN_DETECTED) |
//!
//! Touchdown: estimated height below [`TOUCHDOWN_HEIGHT_M`] and |vertical speed|
//! below [`TOUCHDOWN_SPEED_MPS`], or a specific-force magnitude above
//! [`TOUCHDOWN_SPECIFIC_FORCE_MPS2`] within [`TOUCHDOWN_SPIKE_HEIGHT_M`] of the
//! ground. The deploy request is latched from DEPLOY on: never withdrawn and
//! never made twice (no mode after DEPLOY leads back to ARMED).

use crate::estimator::Estimate;
use crate::flare::{self, FlareProfile};
use crate::params::{FswParameters, Tuning};
use fsw_interface::modes::{
    MODE_ARMED, MODE_AUTOROTATION, MODE_DEPLOY, MODE_FLARE, MODE_SAFE, MODE_SPIN_UP,
    MODE_TOUCHDOWN, REASON_BACKUP_TIMER, REASON_DEPLOY_ALTITUDE, REASON_DEPLOY_SWITCH,
    REASON_ROTOR_SPUN_UP, REASON_SENSOR_INVALID, REASON_START, REASON_TIME_TO_IMPACT,
    REASON_TIMEOUT, REASON_TOUCHDOWN_DETECTED,
};

/// DEPLOY lasts at most this long without the deploy switch, s.
pub const DEPLOY_TIMEOUT_S: f64 = 2.0;
/// Touchdown needs the estimated height below this (with the speed guard), m.
pub const TOUCHDOWN_HEIGHT_M: f64 = 0.5;
/// Rotor speed invalid this long in SPIN_UP or AUTOROTATION: SAFE, s.
pub const TACH_LOSS_TIMEOUT_S: f64 = 0.5;
/// Touchdown needs |vertical speed| below this (with the height guard), m/s.
pub const TOUCHDOWN_SPEED_MPS: f64 = 1.0;
/// A specific-force magnitude above this near the ground is a touchdown, m/s^2 (8 g:
/// above the flare's rotor thrust, about 4 g on the baseline).
pub const TOUCHDOWN_SPECIFIC_FORCE_MPS2: f64 = 8.0 * 9.806_65;
/// The specific-force spike counts only below this estimated height, m.
pub const TOUCHDOWN_SPIKE_HEIGHT_M: f64 = 1.5;

/// Sequencer mode; codes are those of `fsw_interface::modes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Rotor stowed, waiting for the deploy condition.
    Armed,
    /// Deploy requested (latched), waiting for the deploy switch.
    Deploy,
    /// Rotor out, spinning up at the hold collective.
    SpinUp,
    /// Rotor speed governed by collective.
    Autorotation,
    /// Collective raised to trade rotor energy for thrust.
    Flare,
    /// On the ground, flat pitch.
    Touchdown,
    /// Rotor speed unknown: hold collective, wait for touchdown.
    Safe,
}

impl Mode {
    /// Every mode, in code order.
    pub const ALL: [Mode; 7] = [
        Mode::Armed,
        Mode::Deploy,
        Mode::SpinUp,
        Mode::Autorotation,
        Mode::Flare,
        Mode::Touchdown,
        Mode::Safe,
    ];

    /// The `fsw_interface::modes::MODE_*` code.
    pub fn code(self) -> u32 {
        match self {
            Mode::Armed => MODE_ARMED,
            Mode::Deploy => MODE_DEPLOY,
            Mode::SpinUp => MODE_SPIN_UP,
            Mode::Autorotation => MODE_AUTOROTATION,
            Mode::Flare => MODE_FLARE,
            Mode::Touchdown => MODE_TOUCHDOWN,
            Mode::Safe => MODE_SAFE,
        }
    }

    /// Upper-case name, as `fsw_interface::modes::mode_name`.
    pub fn name(self) -> &'static str {
        fsw_interface::modes::mode_name(self.code()).unwrap_or("?")
    }

    /// The mode of a code, `None` for a code this FSW does not use.
    pub fn from_code(code: u32) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.code() == code)
    }

    /// True when the rotor deploy is requested in this mode (every mode after ARMED).
    pub fn requests_deploy(self) -> bool {
        self != Mode::Armed
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the sequencer sees of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequencerInput {
    /// The estimator's output for the frame.
    pub estimate: Estimate,
    /// The plant's deploy switch reports the rotor deployed (reading valid).
    pub deploy_switch_deployed: bool,
    /// Rotor speed, rad/s, when the tachometer is valid.
    pub rotor_speed_radps: Option<f64>,
    /// Magnitude of the IMU specific force, m/s^2, when the IMU is valid.
    pub specific_force_mps2: Option<f64>,
    /// The rotor speed estimate without a tachometer ([`crate::rotor_speed`]),
    /// rad/s: SAFE plans its flare on it.
    pub rotor_speed_estimate_radps: Option<f64>,
}

/// One mode change.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// Sim time of the frame that caused it, ns.
    pub sim_time_ns: u64,
    /// Mode before.
    pub from: Mode,
    /// Mode after.
    pub to: Mode,
    /// `fsw_interface::modes::REASON_*` code.
    pub reason_code: u32,
    /// Why, in words with values and units.
    pub reason: String,
}

/// Thresholds of the sequencer (from [`FswParameters`] and [`Tuning`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequencerConfig {
    /// Deploy below this estimated height above ground, m.
    pub deploy_altitude_m: f64,
    /// Deploy only below this estimated dynamic pressure, Pa (infinite: no limit).
    pub deploy_max_dynamic_pressure_pa: f64,
    /// Backup deploy time with an invalid barometer, ns since the start.
    pub backup_deploy_time_ns: Option<u64>,
    /// DEPLOY time-out without the deploy switch, s.
    pub deploy_timeout_s: f64,
    /// SPIN_UP ends at this rotor speed, rad/s.
    pub spun_up_speed_radps: f64,
    /// SPIN_UP time-out, s.
    pub spin_up_timeout_s: f64,
    /// Flare enabled.
    pub flare_enabled: bool,
    /// Flare below this flare-aware time to impact ([`crate::flare`]), s.
    pub flare_time_to_impact_s: f64,
    /// The flare's deceleration profile.
    pub flare_profile: FlareProfile,
    /// Touchdown below this estimated height, m.
    pub touchdown_height_m: f64,
    /// The vehicle has a rotor; without one ARMED never deploys and only
    /// detects the touchdown.
    pub rotor_fitted: bool,
}

impl SequencerConfig {
    /// The thresholds of validated parameters and tuning.
    pub fn new(params: &FswParameters, tuning: &Tuning) -> Self {
        Self {
            deploy_altitude_m: params.deploy_altitude_m,
            deploy_max_dynamic_pressure_pa: params.deploy_max_dynamic_pressure_pa,
            backup_deploy_time_ns: params.backup_deploy_time_ns(),
            deploy_timeout_s: DEPLOY_TIMEOUT_S,
            spun_up_speed_radps: tuning.spin_up_fraction * params.rotor_speed_setpoint_radps,
            spin_up_timeout_s: tuning.spin_up_timeout_s,
            flare_enabled: params.flare_enabled != 0,
            flare_time_to_impact_s: params.flare_time_to_impact_s,
            flare_profile: crate::control::flare_profile(params),
            touchdown_height_m: TOUCHDOWN_HEIGHT_M,
            rotor_fitted: params.rotor_fitted,
        }
    }
}

/// The sequencer state machine.
#[derive(Debug, Clone)]
pub struct Sequencer {
    config: SequencerConfig,
    mode: Mode,
    reason_code: u32,
    mode_entered_ns: Option<u64>,
    tach_lost_since_ns: Option<u64>,
    /// First frame below the deploy altitude with q at or above its limit.
    q_wait_since_ns: Option<u64>,
}

/// Longest wait below the deploy altitude for the dynamic pressure to fall
/// under its limit, s: in a fall q only grows, so waiting longer loses height
/// and never brings it down; after this the rotor is deployed anyway.
pub const DEPLOY_Q_WAIT_S: f64 = 1.0;

/// Above the deploy altitude the rotor is deployed early once the estimated
/// dynamic pressure reaches this fraction of its limit while the fall still
/// accelerates: the margin covers the estimate's error (the wind and the
/// turbulence the FSW cannot see: in a 40-run `baseline_mc` sample the
/// plant's q at the release reached 1.35 times the FSW's estimate) and the
/// growth of q over the deploy latency.
pub const DEPLOY_Q_MARGIN: f64 = 0.65;

/// A fall accelerates (q still grows) while the IMU's specific force, the
/// drag per unit mass, stays below this, m/s^2 (0.9 g).
pub const DEPLOY_ACCELERATING_SPECIFIC_FORCE_MPS2: f64 = 0.9 * 9.806_65;

/// Added to the flare's trigger lead when the height near the ground comes
/// without the altimeter or the speed without the IMU, s: the estimate is
/// then late and coarse, and a flare that starts earlier and gentler has
/// room to correct it (on the baseline, altimeter garbage lands at 3.7 m/s
/// with a 0.4 s lead and 5.0 m/s with 0.1 s; NaN accelerometer readings 3.9
/// and 4.8 m/s).
pub const DEGRADED_FLARE_LEAD_S: f64 = 0.3;

/// True when the altimeter has no weight in the frame's height within its
/// blend range ([`crate::estimator::ALTIMETER_BLEND_TOP_M`]), or there is no
/// IMU reading.
fn degraded_height(input: &SequencerInput) -> bool {
    let e = &input.estimate;
    let no_altimeter = e.altimeter_weight == 0.0
        && e.height_above_ground_m < crate::estimator::ALTIMETER_BLEND_TOP_M;
    no_altimeter || input.specific_force_mps2.is_none()
}

/// A wanted change: target, reason code, reason text.
type Exit = (Mode, u32, String);

impl Sequencer {
    /// A sequencer in [`Mode::Armed`] (reason START).
    pub fn new(config: SequencerConfig) -> Self {
        Self {
            config,
            mode: Mode::Armed,
            reason_code: REASON_START,
            mode_entered_ns: None,
            tach_lost_since_ns: None,
            q_wait_since_ns: None,
        }
    }

    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Reason code of the current mode (`REASON_*`).
    pub fn reason_code(&self) -> u32 {
        self.reason_code
    }

    /// True once the deploy was requested (latched: stays true).
    pub fn deploy_requested(&self) -> bool {
        self.mode.requests_deploy()
    }

    /// Advances on one frame; returns the transition if the mode changed.
    pub fn step(&mut self, input: &SequencerInput) -> Option<Transition> {
        let now_ns = input.estimate.sim_time_ns;
        let entered_ns = *self.mode_entered_ns.get_or_insert(now_ns);
        let in_mode_s = now_ns.saturating_sub(entered_ns) as f64 * 1e-9;
        self.track_tach(input);
        self.track_q_wait(input);
        let (to, reason_code, reason) = match self.mode {
            Mode::Armed => self.armed_exit(input),
            Mode::Deploy => self.deploy_exit(input, in_mode_s),
            Mode::SpinUp => self.spin_up_exit(input, in_mode_s),
            Mode::Autorotation => self.in_flight_exit(input),
            Mode::Flare => touchdown_exit(&self.config, input),
            Mode::Safe => self.safe_exit(input),
            Mode::Touchdown => None,
        }?;
        let transition = Transition {
            sim_time_ns: now_ns,
            from: self.mode,
            to,
            reason_code,
            reason,
        };
        self.mode = to;
        self.reason_code = reason_code;
        self.mode_entered_ns = Some(now_ns);
        Some(transition)
    }

    fn track_q_wait(&mut self, input: &SequencerInput) {
        let estimate = &input.estimate;
        let q_below_limit =
            estimate.dynamic_pressure_pa < self.config.deploy_max_dynamic_pressure_pa;
        let blocked = self.mode == Mode::Armed
            && estimate.baro_valid()
            && estimate.height_above_ground_m < self.config.deploy_altitude_m
            && !q_below_limit;
        self.q_wait_since_ns =
            blocked.then(|| self.q_wait_since_ns.unwrap_or(estimate.sim_time_ns));
    }

    fn track_tach(&mut self, input: &SequencerInput) {
        let now_ns = input.estimate.sim_time_ns;
        self.tach_lost_since_ns = match input.rotor_speed_radps {
            Some(_) => None,
            None => Some(self.tach_lost_since_ns.unwrap_or(now_ns)),
        };
    }

    /// Time the rotor speed has been invalid in the current mode, s (a tach that
    /// was invalid while the rotor was stowed counts from the mode's entry: it
    /// needs its first counting window after deployment).
    fn tach_lost_s(&self, now_ns: u64) -> f64 {
        let entered_ns = self.mode_entered_ns.unwrap_or(0);
        self.tach_lost_since_ns.map_or(0.0, |since| {
            now_ns.saturating_sub(since.max(entered_ns)) as f64 * 1e-9
        })
    }

    /// The exit out of ARMED this frame, if any.
    fn armed_exit(&self, input: &SequencerInput) -> Option<Exit> {
        if !self.config.rotor_fitted {
            return touchdown_exit(&self.config, input);
        }
        let estimate = &input.estimate;
        if input.deploy_switch_deployed {
            let text = "deploy switch reports the rotor deployed".to_string();
            return Some((Mode::Deploy, REASON_DEPLOY_SWITCH, text));
        }
        if estimate.baro_valid() {
            let height_m = estimate.height_above_ground_m;
            let q_pa = estimate.dynamic_pressure_pa;
            let limit_m = self.config.deploy_altitude_m;
            let q_limit_pa = self.config.deploy_max_dynamic_pressure_pa;
            if height_m >= limit_m {
                // Still above the deploy altitude: deploy early when q, still
                // growing in the fall (specific force below the weight's),
                // reaches DEPLOY_Q_MARGIN of its limit, since it would pass the
                // limit before the deploy altitude.
                let accelerating = input
                    .specific_force_mps2
                    .is_none_or(|f| f < DEPLOY_ACCELERATING_SPECIFIC_FORCE_MPS2);
                let early_pa = DEPLOY_Q_MARGIN * q_limit_pa;
                return (accelerating && q_pa >= early_pa).then(|| {
                    let text = format!(
                        "height {height_m:.1} m above deploy altitude {limit_m:.1} m, but q {q_pa:.0} Pa reached {early_pa:.0} Pa ({DEPLOY_Q_MARGIN} of the {q_limit_pa:.0} Pa limit) and still growing: deployed early"
                    );
                    (Mode::Deploy, REASON_DEPLOY_ALTITUDE, text)
                });
            }
            if q_pa < q_limit_pa {
                let text = format!(
                    "height {height_m:.1} m below deploy altitude {limit_m:.1} m, q {q_pa:.0} Pa below {q_limit_pa:.0} Pa"
                );
                return Some((Mode::Deploy, REASON_DEPLOY_ALTITUDE, text));
            }
            let waited_s = self.q_wait_since_ns.map_or(0.0, |since| {
                estimate.sim_time_ns.saturating_sub(since) as f64 * 1e-9
            });
            return (waited_s >= DEPLOY_Q_WAIT_S).then(|| {
                let text = format!(
                    "height {height_m:.1} m below deploy altitude {limit_m:.1} m, q {q_pa:.0} Pa still above {q_limit_pa:.0} Pa after {DEPLOY_Q_WAIT_S} s: deployed anyway"
                );
                (Mode::Deploy, REASON_DEPLOY_ALTITUDE, text)
            });
        }
        let backup_ns = self.config.backup_deploy_time_ns?;
        (estimate.sim_time_ns >= backup_ns).then(|| {
            let text = format!(
                "baro invalid, backup timer {:.3} s reached",
                backup_ns as f64 * 1e-9
            );
            (Mode::Deploy, REASON_BACKUP_TIMER, text)
        })
    }

    fn deploy_exit(&self, input: &SequencerInput, in_mode_s: f64) -> Option<Exit> {
        if input.deploy_switch_deployed {
            let text = "deploy switch reports the rotor deployed".to_string();
            return Some((Mode::SpinUp, REASON_DEPLOY_SWITCH, text));
        }
        (in_mode_s >= self.config.deploy_timeout_s).then(|| {
            let text = format!(
                "no deploy switch after {:.2} s in DEPLOY",
                self.config.deploy_timeout_s
            );
            (Mode::SpinUp, REASON_TIMEOUT, text)
        })
    }

    fn spin_up_exit(&self, input: &SequencerInput, in_mode_s: f64) -> Option<Exit> {
        if let Some(exit) = self.in_flight_exit(input) {
            return Some(exit);
        }
        if let Some(w) = input.rotor_speed_radps
            && w >= self.config.spun_up_speed_radps
        {
            let text = format!(
                "rotor {:.0} rpm reached {:.0} rpm",
                w * RPM_PER_RADPS,
                self.config.spun_up_speed_radps * RPM_PER_RADPS
            );
            return Some((Mode::Autorotation, REASON_ROTOR_SPUN_UP, text));
        }
        (in_mode_s >= self.config.spin_up_timeout_s).then(|| {
            let text = format!(
                "rotor not spun up after {:.1} s",
                self.config.spin_up_timeout_s
            );
            (Mode::Autorotation, REASON_TIMEOUT, text)
        })
    }

    /// Out of SAFE: touchdown, or the flare planned on the estimated rotor
    /// speed (the design deceleration without one).
    fn safe_exit(&self, input: &SequencerInput) -> Option<Exit> {
        touchdown_exit(&self.config, input)
            .or_else(|| self.flare_exit(input, input.rotor_speed_estimate_radps))
    }

    /// The flare, when its flare-aware time to impact at the rotor speed
    /// `rotor_speed_radps` has come.
    fn flare_exit(&self, input: &SequencerInput, rotor_speed_radps: Option<f64>) -> Option<Exit> {
        let estimate = &input.estimate;
        let decel_mps2 = self
            .config
            .flare_profile
            .deceleration_mps2(rotor_speed_radps);
        if self.config.flare_enabled
            && estimate.initialized
            && estimate.height_above_ground_m < flare::FLARE_MAX_HEIGHT_M
            && let Some(tti_s) = flare::time_to_flare_s(
                estimate.height_above_ground_m,
                -estimate.vertical_speed_up_mps,
                decel_mps2,
            )
            && let lead_s = self.config.flare_time_to_impact_s
                + if degraded_height(input) {
                    DEGRADED_FLARE_LEAD_S
                } else {
                    0.0
                }
            && tti_s < lead_s
        {
            let text = format!(
                "time to the flare's braking height {tti_s:.2} s (height {:.1} m, descent {:.1} m/s, deceleration {decel_mps2:.1} m/s^2) below {lead_s:.2} s",
                estimate.height_above_ground_m, -estimate.vertical_speed_up_mps,
            );
            return Some((Mode::Flare, REASON_TIME_TO_IMPACT, text));
        }
        None
    }

    /// Exits shared by SPIN_UP and AUTOROTATION: touchdown, flare, tach loss.
    fn in_flight_exit(&self, input: &SequencerInput) -> Option<Exit> {
        if let Some(exit) = touchdown_exit(&self.config, input) {
            return Some(exit);
        }
        if let Some(exit) = self.flare_exit(input, input.rotor_speed_radps) {
            return Some(exit);
        }
        let lost_s = self.tach_lost_s(input.estimate.sim_time_ns);
        (lost_s >= TACH_LOSS_TIMEOUT_S).then(|| {
            let text = format!("rotor speed invalid for {lost_s:.2} s");
            (Mode::Safe, REASON_SENSOR_INVALID, text)
        })
    }
}

/// Revolutions per minute in one rad/s.
const RPM_PER_RADPS: f64 = 60.0 / std::f64::consts::TAU;

/// Touchdown detected this frame, if it is.
fn touchdown_exit(config: &SequencerConfig, input: &SequencerInput) -> Option<Exit> {
    let e = &input.estimate;
    if !e.initialized {
        return None;
    }
    let h_m = e.height_above_ground_m;
    let v_mps = e.vertical_speed_up_mps;
    if h_m < config.touchdown_height_m && v_mps.abs() < TOUCHDOWN_SPEED_MPS {
        let text = format!("height {h_m:.2} m, vertical speed {v_mps:.2} m/s");
        return Some((Mode::Touchdown, REASON_TOUCHDOWN_DETECTED, text));
    }
    let spike = input.specific_force_mps2?;
    (h_m < TOUCHDOWN_SPIKE_HEIGHT_M && spike > TOUCHDOWN_SPECIFIC_FORCE_MPS2).then(|| {
        let text = format!("specific force {spike:.1} m/s^2 at height {h_m:.2} m");
        (Mode::Touchdown, REASON_TOUCHDOWN_DETECTED, text)
    })
}
