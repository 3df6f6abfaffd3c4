//! Shared vocabulary of FSW modes and mode-change reasons.
//!
//! The FSW reports its mode in [`crate::ActuatorCommand::fsw_mode`] and
//! [`crate::FswTelemetry::fsw_mode`], and why it entered that mode in
//! [`crate::FswTelemetry::mode_reason`] (or, while the mode lasts, a sensor
//! fault it detected: `REASON_SENSOR_*`). The plant logs every change of
//! either with the names below. An FSW may use codes not listed here (from
//! [`FIRST_CUSTOM_CODE`] on); they are logged as numbers.

/// Mode code: no mode reported yet (before the first command).
pub const MODE_NONE: u32 = 0;
/// Mode: armed, rotor stowed, waiting for the deployment conditions.
pub const MODE_ARMED: u32 = 1;
/// Mode: deployment commanded (release latch fired, rotor unfolding).
pub const MODE_DEPLOY: u32 = 2;
/// Mode: rotor deployed and spinning up towards its speed set point.
pub const MODE_SPIN_UP: u32 = 3;
/// Mode: steady autorotation, rotor speed controlled by collective.
pub const MODE_AUTOROTATION: u32 = 4;
/// Mode: flare, rotor energy traded for thrust before touchdown.
pub const MODE_FLARE: u32 = 5;
/// Mode: on the ground.
pub const MODE_TOUCHDOWN: u32 = 6;
/// Mode: safe state after a failure the sequencer cannot fly through.
pub const MODE_SAFE: u32 = 7;
/// Mode: ascent or coast before arming (e.g. above the arming altitude).
pub const MODE_COAST: u32 = 8;

/// Reason code: none given.
pub const REASON_NONE: u32 = 0;
/// Reason: start of the run (the initial mode).
pub const REASON_START: u32 = 1;
/// Reason: estimated height fell below the deploy altitude (and q below its limit).
pub const REASON_DEPLOY_ALTITUDE: u32 = 2;
/// Reason: the backup timer expired (barometer invalid).
pub const REASON_BACKUP_TIMER: u32 = 3;
/// Reason: the deploy switch reads deployed.
pub const REASON_DEPLOY_SWITCH: u32 = 4;
/// Reason: the rotor reached its spin-up speed.
pub const REASON_ROTOR_SPUN_UP: u32 = 5;
/// Reason: the estimated time to impact fell below the flare threshold.
pub const REASON_TIME_TO_IMPACT: u32 = 6;
/// Reason: touchdown detected (height, speed or specific force).
pub const REASON_TOUCHDOWN_DETECTED: u32 = 7;
/// Reason: a sensor the mode needs became invalid.
pub const REASON_SENSOR_INVALID: u32 = 8;
/// Reason: a mode time-out expired.
pub const REASON_TIMEOUT: u32 = 9;
/// Reason: the rotor speed left its limits.
pub const REASON_ROTOR_SPEED_LIMIT: u32 = 10;
/// Reason: the estimated height rose above the arming altitude / below it (coast to armed).
pub const REASON_ARMING_ALTITUDE: u32 = 11;

/// Reason (reported while a mode lasts, not a mode change): a sensor reading
/// was not finite; it is dropped from the frame.
pub const REASON_SENSOR_NON_FINITE: u32 = 12;
/// Reason (while a mode lasts): the barometer is stuck; the FSW flies on GNSS
/// and IMU height from now on.
pub const REASON_SENSOR_BARO_STUCK: u32 = 13;
/// Reason (while a mode lasts): the barometric height disagrees with GNSS; the
/// FSW flies on GNSS and IMU height from now on.
pub const REASON_SENSOR_BARO_INCONSISTENT: u32 = 14;
/// Reason (while a mode lasts): an implausible rotor speed reading; it is dropped.
pub const REASON_SENSOR_TACH_IMPLAUSIBLE: u32 = 15;

/// Reason (while a mode lasts): the GNSS height disagrees with the barometer
/// and the IMU-propagated estimate; GNSS is dropped from now on.
pub const REASON_SENSOR_GNSS_INCONSISTENT: u32 = 16;

/// Reason (while a mode lasts): the altimeter's range does not follow the
/// estimated height; the altimeter is dropped from now on.
pub const REASON_SENSOR_ALTIMETER_INCONSISTENT: u32 = 17;

/// Reason (while a mode lasts): the tachometer's reading stays frozen while
/// the collective moves the rotor; the tachometer is dropped from now on.
pub const REASON_SENSOR_TACH_STUCK: u32 = 18;

/// Reason (while a mode lasts): at its acquisition the altimeter found the
/// barometric height off by more than a few metres; the barometer is
/// re-referenced to it.
pub const REASON_SENSOR_BARO_OFFSET: u32 = 19;

/// First code an FSW may use for its own modes or reasons.
pub const FIRST_CUSTOM_CODE: u32 = 1000;

/// Every mode code defined here with its name, in code order: the one
/// spelling of each mode name (`mode_name`, `mode_code` and the plant's fault
/// triggers `fsw_mode:<NAME>` all read it).
pub const MODE_NAMES: [(u32, &str); 9] = [
    (MODE_NONE, "NONE"),
    (MODE_ARMED, "ARMED"),
    (MODE_DEPLOY, "DEPLOY"),
    (MODE_SPIN_UP, "SPIN_UP"),
    (MODE_AUTOROTATION, "AUTOROTATION"),
    (MODE_FLARE, "FLARE"),
    (MODE_TOUCHDOWN, "TOUCHDOWN"),
    (MODE_SAFE, "SAFE"),
    (MODE_COAST, "COAST"),
];

/// Name of a mode code (`None` for codes not defined here).
pub fn mode_name(code: u32) -> Option<&'static str> {
    MODE_NAMES
        .iter()
        .find(|(c, _)| *c == code)
        .map(|&(_, name)| name)
}

/// Code of a mode name defined here (`None` for any other name).
pub fn mode_code(name: &str) -> Option<u32> {
    MODE_NAMES
        .iter()
        .find(|(_, n)| *n == name)
        .map(|&(code, _)| code)
}

/// Text of a reason code (`None` for codes not defined here).
pub fn reason_text(code: u32) -> Option<&'static str> {
    Some(match code {
        REASON_NONE => "no reason given",
        REASON_START => "start of the run",
        REASON_DEPLOY_ALTITUDE => "estimated height below the deploy altitude",
        REASON_BACKUP_TIMER => "backup timer expired (barometer invalid)",
        REASON_DEPLOY_SWITCH => "deploy switch reads deployed",
        REASON_ROTOR_SPUN_UP => "rotor reached its spin-up speed",
        REASON_TIME_TO_IMPACT => "estimated time to impact below the flare threshold",
        REASON_TOUCHDOWN_DETECTED => "touchdown detected",
        REASON_SENSOR_INVALID => "a sensor the mode needs is invalid",
        REASON_TIMEOUT => "mode time-out",
        REASON_ROTOR_SPEED_LIMIT => "rotor speed outside its limits",
        REASON_ARMING_ALTITUDE => "estimated height crossed the arming altitude",
        REASON_SENSOR_NON_FINITE => "sensor fault: a non-finite reading, dropped",
        REASON_SENSOR_BARO_STUCK => "sensor fault: barometer stuck, GNSS and IMU height used",
        REASON_SENSOR_BARO_INCONSISTENT => {
            "sensor fault: barometer disagrees with GNSS, GNSS and IMU height used"
        }
        REASON_SENSOR_TACH_IMPLAUSIBLE => "sensor fault: implausible rotor speed, dropped",
        REASON_SENSOR_GNSS_INCONSISTENT => {
            "sensor fault: GNSS disagrees with barometer and IMU, GNSS dropped"
        }
        REASON_SENSOR_ALTIMETER_INCONSISTENT => {
            "sensor fault: altimeter does not follow the estimated height, dropped"
        }
        REASON_SENSOR_TACH_STUCK => "sensor fault: tachometer frozen, rotor speed estimated",
        REASON_SENSOR_BARO_OFFSET => {
            "sensor fault: barometer off the altimeter, re-referenced to it"
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_defined_code_has_a_distinct_name() {
        let names: Vec<&str> = (0..FIRST_CUSTOM_CODE).filter_map(mode_name).collect();
        assert_eq!(names.len(), 9);
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
        assert_eq!(mode_name(MODE_FLARE), Some("FLARE"));
        for (code, name) in MODE_NAMES {
            assert_eq!(mode_code(name), Some(code));
            assert_eq!(mode_name(code), Some(name));
        }
        assert_eq!(mode_code("HOVER"), None);
        assert_eq!(mode_name(FIRST_CUSTOM_CODE), None);
        assert_eq!(reason_text(FIRST_CUSTOM_CODE + 3), None);
        assert!((0..=REASON_SENSOR_BARO_OFFSET).all(|c| reason_text(c).is_some()));
    }
}
