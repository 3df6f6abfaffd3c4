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
    /// Rotor speed set point, rad/s (echoed, not used yet).
    pub rotor_speed_setpoint_radps: f64,
    /// Rotor underspeed limit, rad/s (echoed, not used yet).
    pub rotor_speed_min_radps: f64,
    /// Rotor overspeed limit, rad/s (echoed, not used yet).
    pub rotor_speed_max_radps: f64,
    /// Flare time to impact, s (echoed, not used yet).
    pub flare_time_to_impact_s: f64,
    /// Flare collective pitch, rad (echoed, not used yet).
    pub flare_collective_rad: f64,
    /// Spare parameter slots (echoed, not used yet).
    pub spare_params: [f64; 8],
    /// Flare enabled: 1, disabled: 0 (echoed, not used yet).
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
        Ok(params)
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
        self.validate_not_nan()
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
        let echoed = [
            (
                "rotor_speed_setpoint_radps",
                self.rotor_speed_setpoint_radps,
            ),
            ("rotor_speed_min_radps", self.rotor_speed_min_radps),
            ("rotor_speed_max_radps", self.rotor_speed_max_radps),
            ("flare_time_to_impact_s", self.flare_time_to_impact_s),
            ("flare_collective_rad", self.flare_collective_rad),
        ];
        for (field, value) in echoed {
            if value.is_nan() {
                return Err(error(field, value, "must not be NaN"));
            }
        }
        if self.spare_params.iter().any(|v| v.is_nan()) {
            return Err(error("spare_params", f64::NAN, "must not be NaN"));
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

#[cfg(test)]
mod tests {
    use super::*;
    use fsw_interface::messages::ROLE_PLANT;

    /// A plant handshake with sensible parameters.
    pub(crate) fn plant_handshake() -> Handshake {
        let mut hs = Handshake::new(ROLE_PLANT, "p1", 1_000_000, 10_000_000, 0).unwrap();
        hs.peer_timeout_ns = 500_000_000;
        hs.ground_pressure_pa = 101_325.0;
        hs.deploy_altitude_m = 500.0;
        hs.deploy_max_dynamic_pressure_pa = f64::INFINITY;
        hs.collective_hold_rad = 0.05;
        hs.collective_min_rad = -0.1;
        hs.collective_max_rad = 0.2;
        hs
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
        hs.collective_hold_rad = 0.3;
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
    fn backup_time_converts_to_ns() {
        let mut hs = plant_handshake();
        hs.backup_deploy_time_s = 12.5;
        let params = FswParameters::from_handshake(&hs).unwrap();
        assert_eq!(params.backup_deploy_time_ns(), Some(12_500_000_000));
    }
}
