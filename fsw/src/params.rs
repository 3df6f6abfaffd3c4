//! The FSW parameters the plant sends in its handshake (the scenario's `[fsw]`
//! section), checked before step 0 and echoed back in the FSW's answer.
//!
//! Values the FSW uses are checked strictly (a bad one is an error naming the
//! field, never clamped); the others are echoed as received but must not be NaN.

use fsw_interface::Handshake;

/// A handshake parameter the FSW cannot fly with.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("handshake parameter {field} = {value}: {requirement}")]
pub struct ParameterError {
    /// Field name, as spelled in [`Handshake`].
    pub field: &'static str,
    /// The rejected value (as f64; integers converted).
    pub value: f64,
    /// What the value must satisfy.
    pub requirement: String,
}

/// The parameters adopted from the plant's handshake (SI units as in [`Handshake`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FswParameters {
    /// Silence after which the plant is declared lost, ns (wall clock).
    pub peer_timeout_ns: u64,
    /// Static pressure at the landing site (QFE), Pa.
    pub ground_pressure_pa: f64,
    /// Deploy when the estimated height above ground falls below this, m.
    pub deploy_altitude_m: f64,
    /// Deploy only below this dynamic pressure, Pa (infinite: no limit; echoed, not used yet).
    pub deploy_max_dynamic_pressure_pa: f64,
    /// Backup deploy time with an invalid barometer, s since the start (<= 0: none).
    pub backup_deploy_time_s: f64,
    /// Collective pitch held after deployment, rad.
    pub collective_hold_rad: f64,
    /// Lowest collective pitch the actuator accepts, rad.
    pub collective_min_rad: f64,
    /// Highest collective pitch the actuator accepts, rad.
    pub collective_max_rad: f64,
    /// Rotor speed set point, rad/s .
    pub rotor_speed_setpoint_radps: f64,
    /// Rotor underspeed limit, rad/s .
    pub rotor_speed_min_radps: f64,
    /// Rotor overspeed limit, rad/s .
    pub rotor_speed_max_radps: f64,
    /// Flare time to impact, s .
    pub flare_time_to_impact_s: f64,
    /// Flare collective pitch, rad .
    pub flare_collective_rad: f64,
    /// Spare parameter slots as received (echoed); their meaning is
    /// [`Tuning`] (see [`Tuning::from_spare_params`]).
    pub spare_params: [f64; 8],
    /// Flare enabled: 1, disabled: 0 .
    pub flare_enabled: u32,
}

impl FswParameters {
    /// Reads and checks the parameters of the plant's handshake.
    pub fn from_handshake(hs: &Handshake) -> Result<Self, ParameterError> {
        let params = Self {
            peer_timeout_ns: hs.peer_timeout_ns,
            ground_pressure_pa: hs.ground_pressure_pa,
            deploy_altitude_m: hs.deploy_altitude_m,
            deploy_max_dynamic_pressure_pa: hs.deploy_max_dynamic_pressure_pa,
            backup_deploy_time_s: hs.backup_deploy_time_s,
            collective_hold_rad: hs.collective_hold_rad,
            collective_min_rad: hs.collective_min_rad,
            collective_max_rad: hs.collective_max_rad,
            rotor_speed_setpoint_radps: hs.rotor_speed_setpoint_radps,
            rotor_speed_min_radps: hs.rotor_speed_min_radps,
            rotor_speed_max_radps: hs.rotor_speed_max_radps,
            flare_time_to_impact_s: hs.flare_time_to_impact_s,
            flare_collective_rad: hs.flare_collective_rad,
            spare_params: hs.spare_params,
            flare_enabled: hs.flare_enabled,
        };
        params.validate()?;
        params.tuning()?;
        Ok(params)
    }

    /// The tuning carried in [`FswParameters::spare_params`] (0 in a slot: the default).
    pub fn tuning(&self) -> Result<Tuning, ParameterError> {
        Tuning::from_spare_params(&self.spare_params, self)
    }

    /// Writes the parameters into `hs` (the FSW's answer echoes what it adopted).
    pub fn write_to(&self, hs: &mut Handshake) {
        hs.peer_timeout_ns = self.peer_timeout_ns;
        hs.ground_pressure_pa = self.ground_pressure_pa;
        hs.deploy_altitude_m = self.deploy_altitude_m;
        hs.deploy_max_dynamic_pressure_pa = self.deploy_max_dynamic_pressure_pa;
        hs.backup_deploy_time_s = self.backup_deploy_time_s;
        hs.collective_hold_rad = self.collective_hold_rad;
        hs.collective_min_rad = self.collective_min_rad;
        hs.collective_max_rad = self.collective_max_rad;
        hs.rotor_speed_setpoint_radps = self.rotor_speed_setpoint_radps;
        hs.rotor_speed_min_radps = self.rotor_speed_min_radps;
        hs.rotor_speed_max_radps = self.rotor_speed_max_radps;
        hs.flare_time_to_impact_s = self.flare_time_to_impact_s;
        hs.flare_collective_rad = self.flare_collective_rad;
        hs.spare_params = self.spare_params;
        hs.flare_enabled = self.flare_enabled;
    }

    /// Backup deploy time in ns since the start, when the backup timer is enabled.
    pub fn backup_deploy_time_ns(&self) -> Option<u64> {
        // Validated finite; positive values up to ~584 years fit in u64 ns.
        (self.backup_deploy_time_s > 0.0).then(|| (self.backup_deploy_time_s * 1e9).round() as u64)
    }

    fn validate(&self) -> Result<(), ParameterError> {
        if self.peer_timeout_ns == 0 {
            return Err(error(
                "peer_timeout_ns",
                0.0,
                "must be > 0 (the FSW never waits without a time-out)",
            ));
        }
        positive_finite("ground_pressure_pa", self.ground_pressure_pa)?;
        positive_finite("deploy_altitude_m", self.deploy_altitude_m)?;
        if self.deploy_max_dynamic_pressure_pa.is_nan()
            || self.deploy_max_dynamic_pressure_pa <= 0.0
        {
            return Err(error(
                "deploy_max_dynamic_pressure_pa",
                self.deploy_max_dynamic_pressure_pa,
                "must be > 0 (infinite: no limit)",
            ));
        }
        finite("backup_deploy_time_s", self.backup_deploy_time_s)?;
        if self.backup_deploy_time_s > 1.0e9 {
            return Err(error(
                "backup_deploy_time_s",
                self.backup_deploy_time_s,
                "must be at most 1e9 s",
            ));
        }
        self.validate_collective()?;
        self.validate_not_nan()?;
        self.validate_rotor_speed()?;
        self.validate_flare()
    }

    fn validate_collective(&self) -> Result<(), ParameterError> {
        finite("collective_min_rad", self.collective_min_rad)?;
        finite("collective_max_rad", self.collective_max_rad)?;
        finite("collective_hold_rad", self.collective_hold_rad)?;
        if self.collective_min_rad > self.collective_max_rad {
            return Err(error(
                "collective_min_rad",
                self.collective_min_rad,
                &format!(
                    "must not exceed collective_max_rad = {}",
                    self.collective_max_rad
                ),
            ));
        }
        let range = self.collective_min_rad..=self.collective_max_rad;
        if !range.contains(&self.collective_hold_rad) {
            return Err(error(
                "collective_hold_rad",
                self.collective_hold_rad,
                &format!(
                    "must lie inside [collective_min_rad, collective_max_rad] = [{}, {}] rad",
                    self.collective_min_rad, self.collective_max_rad
                ),
            ));
        }
        Ok(())
    }

    fn validate_not_nan(&self) -> Result<(), ParameterError> {
        if self.spare_params.iter().any(|v| v.is_nan()) {
            return Err(error("spare_params", f64::NAN, "must not be NaN"));
        }
        Ok(())
    }

    fn validate_rotor_speed(&self) -> Result<(), ParameterError> {
        positive_finite("rotor_speed_min_radps", self.rotor_speed_min_radps)?;
        positive_finite("rotor_speed_max_radps", self.rotor_speed_max_radps)?;
        positive_finite(
            "rotor_speed_setpoint_radps",
            self.rotor_speed_setpoint_radps,
        )?;
        if self.rotor_speed_min_radps >= self.rotor_speed_max_radps {
            return Err(error(
                "rotor_speed_min_radps",
                self.rotor_speed_min_radps,
                &format!(
                    "must be below rotor_speed_max_radps = {}",
                    self.rotor_speed_max_radps
                ),
            ));
        }
        let range = self.rotor_speed_min_radps..=self.rotor_speed_max_radps;
        if !range.contains(&self.rotor_speed_setpoint_radps) {
            return Err(error(
                "rotor_speed_setpoint_radps",
                self.rotor_speed_setpoint_radps,
                "must lie inside [rotor_speed_min_radps, rotor_speed_max_radps]",
            ));
        }
        Ok(())
    }

    fn validate_flare(&self) -> Result<(), ParameterError> {
        positive_finite("flare_time_to_impact_s", self.flare_time_to_impact_s)?;
        finite("flare_collective_rad", self.flare_collective_rad)?;
        let range = self.collective_min_rad..=self.collective_max_rad;
        if !range.contains(&self.flare_collective_rad) {
            return Err(error(
                "flare_collective_rad",
                self.flare_collective_rad,
                "must lie inside [collective_min_rad, collective_max_rad]",
            ));
        }
        Ok(())
    }
}

/// Slot of `spare_params`: rotor-speed PI proportional gain, rad of collective per rad/s of error.
pub const SLOT_RPM_KP: usize = 0;
/// Slot of `spare_params`: rotor-speed PI integral gain, rad of collective per (rad/s * s).
pub const SLOT_RPM_KI: usize = 1;
/// Slot of `spare_params`: SPIN_UP ends at this fraction of the rpm set point (0 < x <= 1).
pub const SLOT_SPIN_UP_FRACTION: usize = 2;
/// Slot of `spare_params`: SPIN_UP time-out, s.
pub const SLOT_SPIN_UP_TIMEOUT_S: usize = 3;
/// Slot of `spare_params`: lowest collective of the rotor-speed governor, rad (0: collective_min_rad).
pub const SLOT_GOVERNOR_MIN_RAD: usize = 4;
/// Slot of `spare_params`: highest collective of the rotor-speed governor, rad (0: collective_max_rad).
pub const SLOT_GOVERNOR_MAX_RAD: usize = 5;
/// Slot of `spare_params`: collective after touchdown or in SAFE on the ground ("flat pitch"), rad.
pub const SLOT_TOUCHDOWN_COLLECTIVE_RAD: usize = 6;
/// Slot of `spare_params`: estimator time constant (third-order complementary filter), s.
pub const SLOT_ESTIMATOR_TAU_S: usize = 7;

/// Default of [`Tuning::rpm_kp_rad_per_radps`].
pub const DEFAULT_RPM_KP_RAD_PER_RADPS: f64 = 0.004;
/// Default of [`Tuning::rpm_ki_rad_per_rad`].
pub const DEFAULT_RPM_KI_RAD_PER_RAD: f64 = 0.002;
/// Default of [`Tuning::spin_up_fraction`].
pub const DEFAULT_SPIN_UP_FRACTION: f64 = 0.9;
/// Default of [`Tuning::spin_up_timeout_s`].
pub const DEFAULT_SPIN_UP_TIMEOUT_S: f64 = 15.0;
/// Default of [`Tuning::touchdown_collective_rad`] (flat pitch).
pub const DEFAULT_TOUCHDOWN_COLLECTIVE_RAD: f64 = 0.0;
/// Default of [`Tuning::estimator_tau_s`].
pub const DEFAULT_ESTIMATOR_TAU_S: f64 = 1.5;

/// FSW tuning values from `Handshake::spare_params` (slot `SLOT_*`; a slot
/// holding 0 takes the `DEFAULT_*` value, so a plant that sends no tuning gets
/// the defaults). Every value is checked: a bad one is an error naming
/// `spare_params[i]`, never clamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// Rotor-speed PI proportional gain, rad of collective per rad/s of rpm error (> 0).
    pub rpm_kp_rad_per_radps: f64,
    /// Rotor-speed PI integral gain, rad of collective per (rad/s * s) (>= 0).
    pub rpm_ki_rad_per_rad: f64,
    /// SPIN_UP ends when the rotor speed reaches this fraction of the set point (0 < x <= 1).
    pub spin_up_fraction: f64,
    /// SPIN_UP time-out, s (> 0): AUTOROTATION anyway after it.
    pub spin_up_timeout_s: f64,
    /// Lowest collective the governor commands, rad: keeps it on the branch of
    /// the rotor's rpm-collective curve where more collective means less rpm.
    pub governor_min_rad: f64,
    /// Highest collective the governor commands, rad (> `governor_min_rad`).
    pub governor_max_rad: f64,
    /// Collective after touchdown ("flat pitch"), rad (inside the actuator range).
    pub touchdown_collective_rad: f64,
    /// Estimator time constant, s (>= 5 FSW periods is sensible; > 0).
    pub estimator_tau_s: f64,
}

impl Tuning {
    /// Reads the slots of `spare` (0: default) and checks them against `params`.
    pub fn from_spare_params(
        spare: &[f64; 8],
        params: &FswParameters,
    ) -> Result<Self, ParameterError> {
        let slot = |i: usize, default: f64| if spare[i] == 0.0 { default } else { spare[i] };
        let tuning = Self {
            rpm_kp_rad_per_radps: slot(SLOT_RPM_KP, DEFAULT_RPM_KP_RAD_PER_RADPS),
            rpm_ki_rad_per_rad: slot(SLOT_RPM_KI, DEFAULT_RPM_KI_RAD_PER_RAD),
            spin_up_fraction: slot(SLOT_SPIN_UP_FRACTION, DEFAULT_SPIN_UP_FRACTION),
            spin_up_timeout_s: slot(SLOT_SPIN_UP_TIMEOUT_S, DEFAULT_SPIN_UP_TIMEOUT_S),
            governor_min_rad: slot(SLOT_GOVERNOR_MIN_RAD, params.collective_min_rad),
            governor_max_rad: slot(SLOT_GOVERNOR_MAX_RAD, params.collective_max_rad),
            touchdown_collective_rad: slot(
                SLOT_TOUCHDOWN_COLLECTIVE_RAD,
                DEFAULT_TOUCHDOWN_COLLECTIVE_RAD,
            ),
            estimator_tau_s: slot(SLOT_ESTIMATOR_TAU_S, DEFAULT_ESTIMATOR_TAU_S),
        };
        tuning.validate(params)?;
        Ok(tuning)
    }

    fn validate(&self, params: &FswParameters) -> Result<(), ParameterError> {
        let positive = [
            (
                "spare_params[0] (rpm_kp_rad_per_radps)",
                self.rpm_kp_rad_per_radps,
            ),
            (
                "spare_params[3] (spin_up_timeout_s)",
                self.spin_up_timeout_s,
            ),
            ("spare_params[7] (estimator_tau_s)", self.estimator_tau_s),
        ];
        for (field, value) in positive {
            positive_finite(field, value)?;
        }
        if !(self.rpm_ki_rad_per_rad.is_finite() && self.rpm_ki_rad_per_rad >= 0.0) {
            return Err(error(
                "spare_params[1] (rpm_ki_rad_per_rad)",
                self.rpm_ki_rad_per_rad,
                "must be a finite number >= 0",
            ));
        }
        if !(self.spin_up_fraction > 0.0 && self.spin_up_fraction <= 1.0) {
            return Err(error(
                "spare_params[2] (spin_up_fraction)",
                self.spin_up_fraction,
                "must lie in (0, 1]",
            ));
        }
        let range = params.collective_min_rad..=params.collective_max_rad;
        for (field, value) in [
            ("spare_params[4] (governor_min_rad)", self.governor_min_rad),
            ("spare_params[5] (governor_max_rad)", self.governor_max_rad),
        ] {
            if !range.contains(&value) {
                return Err(error(
                    field,
                    value,
                    "must lie inside [collective_min_rad, collective_max_rad]",
                ));
            }
        }
        if self.governor_min_rad >= self.governor_max_rad {
            return Err(error(
                "spare_params[4] (governor_min_rad)",
                self.governor_min_rad,
                "must be below governor_max_rad (spare_params[5])",
            ));
        }
        if !range.contains(&self.touchdown_collective_rad) {
            return Err(error(
                "spare_params[6] (touchdown_collective_rad)",
                self.touchdown_collective_rad,
                "must lie inside [collective_min_rad, collective_max_rad]",
            ));
        }
        Ok(())
    }
}

fn error(field: &'static str, value: f64, requirement: &str) -> ParameterError {
    ParameterError {
        field,
        value,
        requirement: requirement.to_string(),
    }
}

fn finite(field: &'static str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(error(field, value, "must be a finite number"))
    }
}

fn positive_finite(field: &'static str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(error(field, value, "must be a finite number > 0"))
    }
}

/// A plant handshake with parameters for a 1 m, ~1800 rpm rotor (run id "p1",
/// 1 ms step, 10 ms period, sea-level ground, deploy below 500 m): a starting
/// point for tests and examples, not the scenario's values.
pub fn example_plant_handshake() -> Handshake {
    let mut hs = Handshake {
        role: fsw_interface::messages::ROLE_PLANT,
        plant_dt_ns: 1_000_000,
        fsw_period_ns: 10_000_000,
        ..Handshake::default()
    };
    hs.interface_version = fsw_interface::INTERFACE_VERSION;
    hs.run_id[..2].copy_from_slice(b"p1");
    hs.peer_timeout_ns = 500_000_000;
    hs.ground_pressure_pa = 101_325.0;
    hs.deploy_altitude_m = 500.0;
    hs.deploy_max_dynamic_pressure_pa = f64::INFINITY;
    hs.collective_hold_rad = -0.17;
    hs.collective_min_rad = -0.35;
    hs.collective_max_rad = 0.35;
    hs.rotor_speed_setpoint_radps = 190.0;
    hs.rotor_speed_min_radps = 100.0;
    hs.rotor_speed_max_radps = 250.0;
    hs.flare_time_to_impact_s = 1.5;
    hs.flare_collective_rad = 0.15;
    hs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant_handshake() -> Handshake {
        example_plant_handshake()
    }

    #[test]
    fn good_parameters_round_trip_through_the_handshake() {
        let mut hs = plant_handshake();
        hs.spare_params[3] = 7.0;
        hs.flare_enabled = 1;
        let params = FswParameters::from_handshake(&hs).unwrap();
        let mut echo = Handshake::default();
        params.write_to(&mut echo);
        assert_eq!(FswParameters::from_handshake(&echo).unwrap(), params);
        assert_eq!(echo.spare_params[3], 7.0);
        assert_eq!(params.backup_deploy_time_ns(), None);
    }

    #[test]
    fn collective_hold_outside_the_range_is_an_error_not_a_clamp() {
        let mut hs = plant_handshake();
        hs.collective_hold_rad = 0.4;
        let err = FswParameters::from_handshake(&hs).unwrap_err();
        assert_eq!(err.field, "collective_hold_rad");
        assert!(err.to_string().contains("collective_max_rad"), "{err}");
    }

    #[test]
    fn each_bad_field_is_named() {
        type Mutation = fn(&mut Handshake);
        let cases: [(&str, Mutation); 8] = [
            ("peer_timeout_ns", |h| h.peer_timeout_ns = 0),
            ("ground_pressure_pa", |h| h.ground_pressure_pa = -1.0),
            ("deploy_altitude_m", |h| h.deploy_altitude_m = f64::NAN),
            ("deploy_max_dynamic_pressure_pa", |h| {
                h.deploy_max_dynamic_pressure_pa = f64::NAN
            }),
            ("backup_deploy_time_s", |h| {
                h.backup_deploy_time_s = f64::INFINITY
            }),
            ("collective_min_rad", |h| h.collective_min_rad = 0.5),
            ("rotor_speed_setpoint_radps", |h| {
                h.rotor_speed_setpoint_radps = f64::NAN
            }),
            ("spare_params", |h| h.spare_params[0] = f64::NAN),
        ];
        for (field, mutate) in cases {
            let mut hs = plant_handshake();
            mutate(&mut hs);
            let err = FswParameters::from_handshake(&hs).unwrap_err();
            assert_eq!(err.field, field, "{err}");
            assert!(err.to_string().contains(field));
        }
    }

    #[test]
    fn tuning_defaults_for_zero_slots_and_rejects_bad_values() {
        let hs = plant_handshake();
        let tuning = FswParameters::from_handshake(&hs)
            .unwrap()
            .tuning()
            .unwrap();
        assert_eq!(tuning.spin_up_fraction, DEFAULT_SPIN_UP_FRACTION);
        assert_eq!(tuning.estimator_tau_s, DEFAULT_ESTIMATOR_TAU_S);
        let mut hs = plant_handshake();
        hs.spare_params[SLOT_RPM_KP] = 0.01;
        let tuning = FswParameters::from_handshake(&hs)
            .unwrap()
            .tuning()
            .unwrap();
        assert_eq!(tuning.rpm_kp_rad_per_radps, 0.01);
        for (slot, value) in [
            (SLOT_RPM_KP, -1.0),
            (SLOT_RPM_KI, -0.1),
            (SLOT_SPIN_UP_FRACTION, 1.5),
            (SLOT_TOUCHDOWN_COLLECTIVE_RAD, 1.0),
            (SLOT_GOVERNOR_MIN_RAD, 0.4),
            (SLOT_GOVERNOR_MAX_RAD, -0.36),
            (SLOT_ESTIMATOR_TAU_S, f64::INFINITY),
        ] {
            let mut hs = plant_handshake();
            hs.spare_params[slot] = value;
            let err = FswParameters::from_handshake(&hs).unwrap_err();
            assert!(
                err.field.starts_with(&format!("spare_params[{slot}]")),
                "{err}"
            );
        }
    }

    #[test]
    fn rotor_speed_limits_and_flare_collective_are_checked() {
        let mut hs = plant_handshake();
        hs.rotor_speed_setpoint_radps = 300.0;
        let err = FswParameters::from_handshake(&hs).unwrap_err();
        assert_eq!(err.field, "rotor_speed_setpoint_radps");
        let mut hs = plant_handshake();
        hs.flare_collective_rad = 0.5;
        let err = FswParameters::from_handshake(&hs).unwrap_err();
        assert_eq!(err.field, "flare_collective_rad");
    }

    #[test]
    fn backup_time_converts_to_ns() {
        let mut hs = plant_handshake();
        hs.backup_deploy_time_s = 12.5;
        let params = FswParameters::from_handshake(&hs).unwrap();
        assert_eq!(params.backup_deploy_time_ns(), Some(12_500_000_000));
    }
}
