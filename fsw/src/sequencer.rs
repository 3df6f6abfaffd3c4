//! The recovery sequencer: an explicit [`Mode`] state machine, one step per
//! sensor frame, every transition returned with its reason.
//!
//! Issue-4 behaviour: [`Mode::Armed`] until the estimated barometric height above
//! ground falls below `deploy_altitude_m` (with a valid barometer), or, with an
//! invalid barometer and a backup timer, until the sim time reaches
//! `backup_deploy_time_s`; or until the plant's deploy switch reports the rotor
//! deployed (e.g. an FSW rejoining a running plant). Then [`Mode::Deploy`]:
//! the deploy request is latched (never withdrawn). Later modes (spin-up, glide,
//! flare, landed) get new codes and transitions out of `Deploy`.

use crate::estimator::Estimate;
use crate::params::FswParameters;

/// Sequencer mode. The numeric codes are stable (logged by the plant as
/// `ActuatorCommand::fsw_mode` / `FswTelemetry::fsw_mode`); new modes get new codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Rotor stowed, waiting for the deploy condition.
    Armed,
    /// Deploy requested (latched); holding the collective.
    Deploy,
}

impl Mode {
    /// Every mode, in code order.
    pub const ALL: [Mode; 2] = [Mode::Armed, Mode::Deploy];

    /// Stable numeric code: ARMED 1, DEPLOY 2 (0 is never used: it means "no FSW").
    pub fn code(self) -> u32 {
        match self {
            Mode::Armed => 1,
            Mode::Deploy => 2,
        }
    }

    /// Stable upper-case name (`"ARMED"`, `"DEPLOY"`).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Armed => "ARMED",
            Mode::Deploy => "DEPLOY",
        }
    }

    /// The mode of a code, `None` for an unknown code.
    pub fn from_code(code: u32) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.code() == code)
    }

    /// True when the rotor deploy is requested in this mode.
    pub fn requests_deploy(self) -> bool {
        match self {
            Mode::Armed => false,
            Mode::Deploy => true,
        }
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
    /// Why, in words with values and units.
    pub reason: String,
}

/// Deploy thresholds of the sequencer (from [`FswParameters`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequencerConfig {
    /// Deploy below this estimated height above ground, m.
    pub deploy_altitude_m: f64,
    /// Backup deploy time with an invalid barometer, ns since the start.
    pub backup_deploy_time_ns: Option<u64>,
}

impl SequencerConfig {
    /// The thresholds of validated parameters.
    pub fn from_parameters(params: &FswParameters) -> Self {
        Self {
            deploy_altitude_m: params.deploy_altitude_m,
            backup_deploy_time_ns: params.backup_deploy_time_ns(),
        }
    }
}

/// The sequencer state machine.
#[derive(Debug, Clone)]
pub struct Sequencer {
    config: SequencerConfig,
    mode: Mode,
}

impl Sequencer {
    /// A sequencer in [`Mode::Armed`].
    pub fn new(config: SequencerConfig) -> Self {
        Self {
            config,
            mode: Mode::Armed,
        }
    }

    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// True once the deploy was requested (latched: stays true).
    pub fn deploy_requested(&self) -> bool {
        self.mode.requests_deploy()
    }

    /// Advances on one frame; returns the transition if the mode changed.
    pub fn step(&mut self, input: &SequencerInput) -> Option<Transition> {
        let (to, reason) = match self.mode {
            Mode::Armed => self.armed_exit(input)?,
            Mode::Deploy => return None,
        };
        let transition = Transition {
            sim_time_ns: input.estimate.sim_time_ns,
            from: self.mode,
            to,
            reason,
        };
        self.mode = to;
        Some(transition)
    }

    /// The exit out of ARMED this frame, if any, with its reason.
    fn armed_exit(&self, input: &SequencerInput) -> Option<(Mode, String)> {
        let estimate = &input.estimate;
        let t_s = estimate.sim_time_ns as f64 * 1e-9;
        if input.deploy_switch_deployed {
            return Some((
                Mode::Deploy,
                format!("deploy switch reports the rotor deployed at t = {t_s:.3} s"),
            ));
        }
        if estimate.baro_valid() {
            let height_m = estimate.height_above_ground_m;
            let limit_m = self.config.deploy_altitude_m;
            return (height_m < limit_m).then(|| {
                (
                    Mode::Deploy,
                    format!(
                        "baro height {height_m:.1} m below deploy altitude {limit_m:.1} m at t = {t_s:.3} s"
                    ),
                )
            });
        }
        let backup_ns = self.config.backup_deploy_time_ns?;
        (estimate.sim_time_ns >= backup_ns).then(|| {
            (
                Mode::Deploy,
                format!(
                    "baro invalid, backup timer {:.3} s reached at t = {t_s:.3} s",
                    backup_ns as f64 * 1e-9
                ),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: u64 = 1_000_000_000;

    fn input(t_ns: u64, height_m: Option<f64>) -> SequencerInput {
        SequencerInput {
            estimate: Estimate {
                sim_time_ns: t_ns,
                height_above_ground_m: height_m.unwrap_or(1_000.0),
                vertical_speed_up_mps: -30.0,
                vertical_dynamic_pressure_pa: 500.0,
                measured_height_m: height_m,
                initialized: true,
            },
            deploy_switch_deployed: false,
        }
    }

    fn sequencer(backup_s: Option<u64>) -> Sequencer {
        Sequencer::new(SequencerConfig {
            deploy_altitude_m: 500.0,
            backup_deploy_time_ns: backup_s.map(|s| s * S),
        })
    }

    #[test]
    fn codes_and_names_are_stable_and_unique() {
        assert_eq!(Mode::Armed.code(), 1);
        assert_eq!(Mode::Deploy.code(), 2);
        assert_eq!(Mode::Armed.name(), "ARMED");
        assert_eq!(Mode::Deploy.to_string(), "DEPLOY");
        for m in Mode::ALL {
            assert_eq!(Mode::from_code(m.code()), Some(m));
        }
        assert_eq!(Mode::from_code(0), None);
    }

    #[test]
    fn armed_above_the_deploy_altitude() {
        let mut seq = sequencer(None);
        assert_eq!(seq.step(&input(0, Some(500.0))), None, "not below: at");
        assert_eq!(seq.mode(), Mode::Armed);
        assert!(!seq.deploy_requested());
    }

    #[test]
    fn deploys_below_the_deploy_altitude_with_a_reason() {
        let mut seq = sequencer(None);
        let t = seq.step(&input(3 * S, Some(499.9))).unwrap();
        assert_eq!(
            (t.from, t.to, t.sim_time_ns),
            (Mode::Armed, Mode::Deploy, 3 * S)
        );
        assert!(t.reason.contains("below deploy altitude"), "{}", t.reason);
        assert!(seq.deploy_requested());
    }

    #[test]
    fn deploy_is_latched_and_happens_once() {
        let mut seq = sequencer(Some(1));
        assert!(seq.step(&input(S, Some(100.0))).is_some());
        for (k, h) in [Some(2_000.0), None, Some(50.0)].into_iter().enumerate() {
            assert_eq!(seq.step(&input((k as u64 + 2) * S, h)), None);
            assert_eq!(seq.mode(), Mode::Deploy);
            assert!(seq.deploy_requested());
        }
    }

    #[test]
    fn invalid_baro_never_deploys_on_altitude_even_if_the_coasted_estimate_is_low() {
        let mut seq = sequencer(None);
        let mut frame = input(5 * S, None);
        frame.estimate.height_above_ground_m = 10.0;
        assert_eq!(seq.step(&frame), None);
        frame.estimate.initialized = false;
        assert_eq!(seq.step(&frame), None);
        assert_eq!(seq.mode(), Mode::Armed);
    }

    #[test]
    fn backup_timer_deploys_with_an_invalid_baro_at_its_time() {
        let mut seq = sequencer(Some(30));
        assert_eq!(seq.step(&input(30 * S - 1, None)), None);
        let t = seq.step(&input(30 * S, None)).unwrap();
        assert_eq!(t.to, Mode::Deploy);
        assert!(t.reason.contains("backup timer"), "{}", t.reason);
    }

    #[test]
    fn backup_timer_is_ignored_while_the_baro_is_valid() {
        let mut seq = sequencer(Some(30));
        assert_eq!(seq.step(&input(40 * S, Some(900.0))), None);
        assert_eq!(seq.mode(), Mode::Armed);
    }

    #[test]
    fn deploy_switch_moves_to_deploy() {
        let mut seq = sequencer(None);
        let mut frame = input(S, Some(2_000.0));
        frame.deploy_switch_deployed = true;
        let t = seq.step(&frame).unwrap();
        assert_eq!(t.to, Mode::Deploy);
        assert!(t.reason.contains("deploy switch"), "{}", t.reason);
    }
}
