//! Sensor consistency checks and fallbacks, run on every frame before the
//! estimator: a reading that fails a check is taken out of the frame (its
//! valid bit cleared), so the estimator and the sequencer use their
//! fallbacks, and the fault is reported once, with a `REASON_SENSOR_*` code of
//! `fsw_interface::modes`, in `FswTelemetry::mode_reason` (the plant logs it as
//! an `fsw_mode` event beside the mode).
//!
//! | check | detection | fallback |
//! |---|---|---|
//! | non-finite value | any NaN or infinity in a reading flagged valid | the reading is dropped for that frame (every sensor) |
//! | barometer stuck | the pressure has stayed within [`BARO_STUCK_BAND_PA`] for [`BARO_STUCK_S`] while the GNSS or the IMU-propagated estimate descends faster than [`BARO_STUCK_MIN_DESCENT_MPS`] (a descent moves it by ~12 Pa/s per m/s; a frozen reading with the sensor's noise stays inside) | barometer dropped for the rest of the flight: GNSS height (altimeter near the ground), IMU between fixes; density from US76 at the estimated height |
//! | barometer inconsistent | the barometric height differs from the GNSS height by more than [`BARO_GNSS_GATE_M`] for [`BARO_GNSS_PERSIST_S`] (garbage, bias, scale), and the barometer is the one further from the IMU-propagated estimate | as stuck |
//! | GNSS inconsistent | the same disagreement with GNSS the one further from the estimate | GNSS dropped for the rest of the flight |
//! | tachometer implausible | a rotor speed below zero or above [`TACH_MAX_FACTOR`] x the overspeed limit | the reading is dropped; dropped for [`crate::sequencer::TACH_LOSS_TIMEOUT_S`] the sequencer goes SAFE (collective of steady autorotation from the map, blind flare) |
//! | tachometer dead | no valid reading after deployment | as implausible (the sequencer's tach-loss path) |
//! | tachometer stuck | the reading has not changed since the collective command moved [`TACH_STUCK_COLLECTIVE_DEG`] from where it was at the reading's last change, for [`TACH_STUCK_S`] after that move (the map: about 150 rpm per deg, 15 times the 10 rpm quantum) | tachometer dropped for the rest of the flight: SAFE on the rotor speed estimated from the map ([`crate::rotor_speed`]) |
//! | altimeter not yet tracking | before its first use, the range must follow the estimated height's change within [`ALTIMETER_TRACK_GATE_M`] for [`ALTIMETER_ACQUIRE_S`], within [`ALTIMETER_ACQUIRE_GATE_M`] of it (a frozen, garbage or noisy range never does) | the reading is dropped until then |
//! | altimeter inconsistent | (not when it was the first height source: nothing to check it against) once in use, [`ALTIMETER_MISS_LIMIT`] readings in a row further than [`ALTIMETER_GATE_M`] from the predicted height | altimeter dropped for the rest of the flight: barometer (or GNSS) and IMU height to the ground |

use fsw_interface::SensorFrame;
use fsw_interface::messages::{
    VALID_ALTIMETER, VALID_BARO, VALID_GNSS, VALID_IMU, VALID_PITCH_FEEDBACK, VALID_ROTOR_SPEED,
};
use fsw_interface::modes::{
    REASON_SENSOR_ALTIMETER_INCONSISTENT, REASON_SENSOR_BARO_INCONSISTENT,
    REASON_SENSOR_BARO_STUCK, REASON_SENSOR_GNSS_INCONSISTENT, REASON_SENSOR_NON_FINITE,
    REASON_SENSOR_TACH_IMPLAUSIBLE, REASON_SENSOR_TACH_STUCK,
};

/// A pressure that stays within this band of itself (about 1 m of height; the
/// sensor's noise is 1.2 Pa) counts as unchanged, Pa.
pub const BARO_STUCK_BAND_PA: f64 = 12.0;
/// An unchanged pressure for this long while descending is a stuck barometer, s.
pub const BARO_STUCK_S: f64 = 1.0;
/// The stuck check needs a descent faster than this, m/s.
pub const BARO_STUCK_MIN_DESCENT_MPS: f64 = 2.0;
/// A barometric height further than this from the GNSS height is inconsistent, m
/// (GNSS vertical sigma 3.5 m; the barometric error over 1500 m a few metres).
pub const BARO_GNSS_GATE_M: f64 = 50.0;
/// ... when it stays so this long, s.
pub const BARO_GNSS_PERSIST_S: f64 = 1.0;
/// A rotor speed above this factor on the overspeed limit is implausible.
pub const TACH_MAX_FACTOR: f64 = 3.0;
/// A tachometer reading unchanged although the collective moved this far
/// from where it was at the reading's last change is suspect, deg.
pub const TACH_STUCK_COLLECTIVE_DEG: f64 = 1.0;
/// ... and stuck when it stays unchanged this long after the move, s.
pub const TACH_STUCK_S: f64 = 1.0;
/// Before its first use the altimeter's range must follow the estimated
/// height's change within this, m (noise 0.025 m; a 15 deg tilt changes the
/// slant range by 3.5 % of the height change).
pub const ALTIMETER_TRACK_GATE_M: f64 = 0.5;
/// ... for this long, s.
pub const ALTIMETER_ACQUIRE_S: f64 = 0.2;
/// ... within this of the estimated height, m (a barometer bias of a few
/// hundred Pa is a few tens of metres: the altimeter then corrects it).
pub const ALTIMETER_ACQUIRE_GATE_M: f64 = 30.0;
/// Below this estimated height (the altimeter's range is 40 m slant) an
/// altimeter that reads but is not in use after [`ALTIMETER_ACQUIRE_TIMEOUT_S`]
/// is reported, m.
pub const ALTIMETER_EXPECTED_BELOW_M: f64 = 30.0;
/// See [`ALTIMETER_EXPECTED_BELOW_M`], s.
pub const ALTIMETER_ACQUIRE_TIMEOUT_S: f64 = 1.0;
/// Once in use, a range further than this from the predicted height is
/// dropped, m.
pub const ALTIMETER_GATE_M: f64 = 2.0;
/// ... and this many dropped in a row reject the altimeter for the flight.
pub const ALTIMETER_MISS_LIMIT: u32 = 20;

/// What the monitor knows of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonitorConfig {
    /// Rotor overspeed limit, rad/s.
    pub rotor_speed_max_radps: f64,
}

/// Sensor checks with their latched verdicts.
#[derive(Debug, Clone)]
pub struct SensorMonitor {
    config: MonitorConfig,
    baro_rejected: bool,
    gnss_rejected: bool,
    last_pressure: Option<(f64, u64)>,
    baro_gnss_disagree_since_ns: Option<u64>,
    altimeter: AltimeterCheck,
    /// First frame below [`ALTIMETER_EXPECTED_BELOW_M`] with the altimeter reading but not in use.
    altimeter_expected_since_ns: Option<u64>,
    tach: TachStuckCheck,
    reported: Vec<u32>,
}

/// State of the tachometer's stuck check.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct TachStuckCheck {
    /// The last reading, and the collective command when it last changed, rad.
    last: Option<(f64, f64)>,
    /// When the command first moved [`TACH_STUCK_COLLECTIVE_DEG`] from there, ns.
    moved_at_ns: Option<u64>,
    /// The last collective command, rad.
    collective_rad: Option<f64>,
    rejected: bool,
}

/// State of the altimeter check.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
enum AltimeterCheck {
    /// No candidate track yet.
    #[default]
    Searching,
    /// Following since (time ns, range m, estimated height m) of its first reading.
    Tracking(u64, f64, f64),
    /// In use; the count of readings dropped in a row.
    InUse(u32),
    /// Rejected for the flight.
    Rejected,
    /// The only height source from the start (no estimate to check it against).
    Sole,
}

/// The checked frame and the faults found on it for the first time.
#[derive(Debug, Clone, PartialEq)]
pub struct Screened {
    /// The frame with every rejected reading's valid bit cleared.
    pub frame: SensorFrame,
    /// `REASON_SENSOR_*` codes first detected on this frame, with their text.
    pub new_faults: Vec<(u32, String)>,
}

impl SensorMonitor {
    /// A monitor with no fault detected yet.
    pub fn new(config: MonitorConfig) -> Self {
        Self {
            config,
            baro_rejected: false,
            gnss_rejected: false,
            last_pressure: None,
            baro_gnss_disagree_since_ns: None,
            altimeter: AltimeterCheck::Searching,
            altimeter_expected_since_ns: None,
            tach: TachStuckCheck::default(),
            reported: Vec::new(),
        }
    }

    /// True once the barometer has been rejected for the rest of the flight.
    pub fn baro_rejected(&self) -> bool {
        self.baro_rejected
    }

    /// Checks `frame`; `estimate` is the estimator's (height, descent rate)
    /// after the previous frame (None before its first height) and
    /// `baro_height_m` the barometric height of a pressure (None when out of range).
    pub fn screen(
        &mut self,
        frame: &SensorFrame,
        estimate: Option<(f64, f64)>,
        baro_height_m: impl Fn(f64) -> Option<f64>,
    ) -> Screened {
        let mut out = *frame;
        let mut new_faults = Vec::new();
        self.drop_non_finite(&mut out, &mut new_faults);
        self.check_tach(&mut out, &mut new_faults);
        self.check_tach_stuck(&mut out, &mut new_faults);
        if self.gnss_rejected {
            out.valid_mask &= !VALID_GNSS;
        }
        self.check_baro(&mut out, estimate, baro_height_m, &mut new_faults);
        self.check_altimeter(&mut out, estimate, &mut new_faults);
        Screened {
            frame: out,
            new_faults,
        }
    }

    fn report(&mut self, code: u32, text: String, faults: &mut Vec<(u32, String)>) {
        if !self.reported.contains(&code) {
            self.reported.push(code);
            faults.push((code, text));
        }
    }

    fn drop_non_finite(&mut self, f: &mut SensorFrame, faults: &mut Vec<(u32, String)>) {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let checks: [(u32, &str, bool); 6] = [
            (
                VALID_IMU,
                "IMU",
                finite(&f.imu_specific_force_body_mps2) && finite(&f.imu_rate_body_radps),
            ),
            (VALID_BARO, "barometer", f.baro_pressure_pa.is_finite()),
            (
                VALID_ROTOR_SPEED,
                "tachometer",
                f.rotor_speed_radps.is_finite(),
            ),
            (
                VALID_GNSS,
                "GNSS",
                finite(&f.gnss_position_ned_m) && finite(&f.gnss_velocity_ned_mps),
            ),
            (
                VALID_ALTIMETER,
                "altimeter",
                f.altimeter_range_m.is_finite(),
            ),
            (
                VALID_PITCH_FEEDBACK,
                "pitch feedback",
                f.collective_pitch_feedback_rad.is_finite(),
            ),
        ];
        for (bit, name, ok) in checks {
            if f.is_valid(bit) && !ok {
                f.valid_mask &= !bit;
                let text = format!("{name} reading not finite: dropped from the frame");
                self.report(REASON_SENSOR_NON_FINITE, text, faults);
            }
        }
    }

    fn check_tach(&mut self, f: &mut SensorFrame, faults: &mut Vec<(u32, String)>) {
        let w = f.rotor_speed_radps;
        let limit = TACH_MAX_FACTOR * self.config.rotor_speed_max_radps;
        if f.is_valid(VALID_ROTOR_SPEED) && !(0.0..=limit).contains(&w) {
            f.valid_mask &= !VALID_ROTOR_SPEED;
            let text = format!(
                "rotor speed {:.0} rpm outside 0..{:.0} rpm: dropped (SAFE if it lasts)",
                w * 30.0 / std::f64::consts::PI,
                limit * 30.0 / std::f64::consts::PI
            );
            self.report(REASON_SENSOR_TACH_IMPLAUSIBLE, text, faults);
        }
    }

    fn check_baro(
        &mut self,
        f: &mut SensorFrame,
        estimate: Option<(f64, f64)>,
        baro_height_m: impl Fn(f64) -> Option<f64>,
        faults: &mut Vec<(u32, String)>,
    ) {
        let estimated_descent_mps = estimate.map_or(0.0, |e| e.1);
        let now_ns = f.sim_time_ns;
        if self.baro_rejected {
            f.valid_mask &= !VALID_BARO;
            return;
        }
        if !f.is_valid(VALID_BARO) {
            return;
        }
        let p = f.baro_pressure_pa;
        let gnss_descent = f
            .is_valid(VALID_GNSS)
            .then_some(f.gnss_velocity_ned_mps[2])
            .filter(|v| v.is_finite());
        let descent_mps = gnss_descent.unwrap_or(estimated_descent_mps);
        // The pressure of the last time it moved by more than the band, and when.
        let (reference, unchanged_since_ns) = match self.last_pressure {
            Some((reference, since)) if (p - reference).abs() <= BARO_STUCK_BAND_PA => {
                (reference, since)
            }
            _ => (p, now_ns),
        };
        self.last_pressure = Some((reference, unchanged_since_ns));
        let unchanged_s = now_ns.saturating_sub(unchanged_since_ns) as f64 * 1e-9;
        if unchanged_s >= BARO_STUCK_S && descent_mps > BARO_STUCK_MIN_DESCENT_MPS {
            self.reject_baro(f);
            let text = format!(
                "barometer stuck at {p:.1} Pa for {unchanged_s:.1} s while descending {descent_mps:.1} m/s: GNSS and IMU height from now on"
            );
            self.report(REASON_SENSOR_BARO_STUCK, text, faults);
            return;
        }
        let gnss_height_m = f
            .is_valid(VALID_GNSS)
            .then(|| -f.gnss_position_ned_m[2])
            .filter(|h| h.is_finite());
        let baro_m = baro_height_m(p);
        let disagree = match (baro_m, gnss_height_m) {
            (Some(hb), Some(hg)) => (hb - hg).abs() > BARO_GNSS_GATE_M,
            (None, Some(_)) => true,
            _ => false,
        };
        if !disagree {
            self.baro_gnss_disagree_since_ns = None;
            return;
        }
        // Which one is off: the one further from the IMU-propagated estimate
        // (no verdict before the estimator has a height).
        let Some((he, _)) = estimate else {
            self.baro_gnss_disagree_since_ns = None;
            return;
        };
        let gnss_off = match (baro_m, gnss_height_m) {
            (Some(hb), Some(hg)) => (hg - he).abs() > (hb - he).abs(),
            _ => false,
        };
        let since = *self.baro_gnss_disagree_since_ns.get_or_insert(now_ns);
        let persist_s = now_ns.saturating_sub(since) as f64 * 1e-9;
        if gnss_off {
            f.valid_mask &= !VALID_GNSS;
            if persist_s >= BARO_GNSS_PERSIST_S {
                self.gnss_rejected = true;
                self.baro_gnss_disagree_since_ns = None;
                let text = format!(
                    "GNSS height off the barometric height by more than {BARO_GNSS_GATE_M:.0} m for {persist_s:.1} s and further from the IMU estimate: GNSS dropped"
                );
                self.report(REASON_SENSOR_GNSS_INCONSISTENT, text, faults);
            }
            return;
        }
        // While it disagrees, the reading is not used.
        f.valid_mask &= !VALID_BARO;
        if persist_s >= BARO_GNSS_PERSIST_S {
            self.reject_baro(f);
            let text = format!(
                "barometric height off the GNSS height by more than {BARO_GNSS_GATE_M:.0} m for {persist_s:.1} s: GNSS and IMU height from now on"
            );
            self.report(REASON_SENSOR_BARO_INCONSISTENT, text, faults);
        }
    }

    /// Notes the collective command of the frame just screened, rad (for the
    /// tachometer's stuck check).
    pub fn note_collective_command(&mut self, collective_rad: f64) {
        self.tach.collective_rad = Some(collective_rad).filter(|c| c.is_finite());
    }

    fn check_tach_stuck(&mut self, f: &mut SensorFrame, faults: &mut Vec<(u32, String)>) {
        if self.tach.rejected {
            f.valid_mask &= !VALID_ROTOR_SPEED;
            return;
        }
        if !f.is_valid(VALID_ROTOR_SPEED) {
            return;
        }
        let Some(cmd) = self.tach.collective_rad else {
            return;
        };
        let w = f.rotor_speed_radps;
        let now_ns = f.sim_time_ns;
        match self.tach.last {
            Some((last, at_cmd)) if last == w => {
                let moved = (cmd - at_cmd).abs() >= TACH_STUCK_COLLECTIVE_DEG.to_radians();
                if moved && self.tach.moved_at_ns.is_none() {
                    self.tach.moved_at_ns = Some(now_ns);
                }
                let since_s = self
                    .tach
                    .moved_at_ns
                    .map_or(0.0, |t| now_ns.saturating_sub(t) as f64 * 1e-9);
                if since_s >= TACH_STUCK_S {
                    self.tach.rejected = true;
                    f.valid_mask &= !VALID_ROTOR_SPEED;
                    let text = format!(
                        "tachometer frozen at {:.0} rpm for {since_s:.1} s after the collective moved {:.1} deg: rotor speed from the map from now on (SAFE)",
                        w * 30.0 / std::f64::consts::PI,
                        (cmd - at_cmd).abs().to_degrees()
                    );
                    self.report(REASON_SENSOR_TACH_STUCK, text, faults);
                }
            }
            _ => {
                self.tach.last = Some((w, cmd));
                self.tach.moved_at_ns = None;
            }
        }
    }

    /// True once the altimeter is in use (it followed the estimate).
    pub fn altimeter_in_use(&self) -> bool {
        matches!(
            self.altimeter,
            AltimeterCheck::InUse(_) | AltimeterCheck::Sole
        )
    }

    fn check_altimeter(
        &mut self,
        f: &mut SensorFrame,
        estimate: Option<(f64, f64)>,
        faults: &mut Vec<(u32, String)>,
    ) {
        if !f.is_valid(VALID_ALTIMETER) {
            if let AltimeterCheck::Tracking(..) = self.altimeter {
                self.altimeter = AltimeterCheck::Searching;
            }
            return;
        }
        let r = f.altimeter_range_m;
        let now_ns = f.sim_time_ns;
        let Some((he, _)) = estimate else {
            // No height yet (no barometer, no GNSS): the altimeter is the only
            // height there is, and the checks start from its first reading.
            if self.altimeter == AltimeterCheck::Searching {
                self.altimeter = AltimeterCheck::Sole;
            }
            return;
        };
        match self.altimeter {
            AltimeterCheck::Rejected => f.valid_mask &= !VALID_ALTIMETER,
            AltimeterCheck::Sole => {}
            AltimeterCheck::Searching | AltimeterCheck::Tracking(..)
                if he < ALTIMETER_EXPECTED_BELOW_M =>
            {
                let since = *self.altimeter_expected_since_ns.get_or_insert(now_ns);
                if now_ns.saturating_sub(since) as f64 * 1e-9 >= ALTIMETER_ACQUIRE_TIMEOUT_S {
                    let text = format!(
                        "altimeter range does not follow the estimated height ({he:.1} m) for {ALTIMETER_ACQUIRE_TIMEOUT_S:.1} s below {ALTIMETER_EXPECTED_BELOW_M:.0} m: not used, barometer (or GNSS) and IMU height to the ground"
                    );
                    self.report(REASON_SENSOR_ALTIMETER_INCONSISTENT, text, faults);
                }
                self.track_altimeter(f, now_ns, r, he);
            }
            AltimeterCheck::Searching | AltimeterCheck::Tracking(..) => {
                self.track_altimeter(f, now_ns, r, he)
            }
            AltimeterCheck::InUse(misses) => {
                if (r - he).abs() <= ALTIMETER_GATE_M {
                    self.altimeter = AltimeterCheck::InUse(0);
                    return;
                }
                f.valid_mask &= !VALID_ALTIMETER;
                let misses = misses + 1;
                self.altimeter = AltimeterCheck::InUse(misses);
                if misses >= ALTIMETER_MISS_LIMIT {
                    self.altimeter = AltimeterCheck::Rejected;
                    let text = format!(
                        "altimeter range {r:.2} m off the estimated height {he:.2} m by more than {ALTIMETER_GATE_M:.1} m for {misses} readings: barometer (or GNSS) and IMU height from now on"
                    );
                    self.report(REASON_SENSOR_ALTIMETER_INCONSISTENT, text, faults);
                }
            }
        }
    }

    /// The altimeter before its first use: it must follow the estimate's
    /// change for [`ALTIMETER_ACQUIRE_S`]; until then its reading is dropped.
    fn track_altimeter(&mut self, f: &mut SensorFrame, now_ns: u64, r: f64, he: f64) {
        let near = (r - he).abs() <= ALTIMETER_ACQUIRE_GATE_M;
        match self.altimeter {
            AltimeterCheck::Tracking(since_ns, r0, he0)
                if near && (r - r0 - (he - he0)).abs() <= ALTIMETER_TRACK_GATE_M =>
            {
                let tracked_s = now_ns.saturating_sub(since_ns) as f64 * 1e-9;
                if tracked_s >= ALTIMETER_ACQUIRE_S {
                    self.altimeter = AltimeterCheck::InUse(0);
                    return;
                }
            }
            _ if near => self.altimeter = AltimeterCheck::Tracking(now_ns, r, he),
            _ => self.altimeter = AltimeterCheck::Searching,
        }
        f.valid_mask &= !VALID_ALTIMETER;
    }

    fn reject_baro(&mut self, f: &mut SensorFrame) {
        self.baro_rejected = true;
        f.valid_mask &= !VALID_BARO;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fsw_interface::messages::VALID_ALL;

    const MS: u64 = 1_000_000;

    fn monitor() -> SensorMonitor {
        SensorMonitor::new(MonitorConfig {
            rotor_speed_max_radps: 250.0,
        })
    }

    /// A frame at `t_ns` descending at 10 m/s through `h` m (GNSS agrees), pressure `p`.
    fn frame(t_ns: u64, h: f64, p: f64) -> SensorFrame {
        SensorFrame {
            sim_time_ns: t_ns,
            baro_pressure_pa: p,
            gnss_position_ned_m: [0.0, 0.0, -h],
            gnss_velocity_ned_mps: [0.0, 0.0, 10.0],
            rotor_speed_radps: 120.0,
            valid_mask: VALID_ALL,
            ..SensorFrame::default()
        }
    }

    /// Barometric height of the toy atmosphere p = 101325 - 12 h.
    fn toy_height(p: f64) -> Option<f64> {
        Some((101_325.0 - p) / 12.0)
    }

    #[test]
    fn a_stuck_barometer_is_rejected_after_its_time_and_reported_once() {
        let mut m = monitor();
        let mut reported = Vec::new();
        for k in 0..200u64 {
            let h = 500.0 - 0.1 * k as f64;
            let out = m.screen(
                &frame(k * 10 * MS, h, 95_000.0),
                Some((h, 10.0)),
                toy_height,
            );
            reported.extend(out.new_faults.iter().map(|f| (k, f.0)));
            if k >= 100 {
                assert!(!out.frame.is_valid(VALID_BARO), "frame {k}");
            }
        }
        // The GNSS height (500 m) and the stuck pressure's height (527 m) agree
        // within the gate: only the stuck check can see it, at 1 s.
        assert_eq!(reported, vec![(100, REASON_SENSOR_BARO_STUCK)]);
        assert!(m.baro_rejected());
    }

    #[test]
    fn a_moving_barometer_that_agrees_with_gnss_stays_in() {
        let mut m = monitor();
        for k in 0..500u64 {
            let h = 500.0 - 0.1 * k as f64;
            let p = 101_325.0 - 12.0 * h;
            let out = m.screen(&frame(k * 10 * MS, h, p), Some((h, 10.0)), toy_height);
            assert!(out.frame.is_valid(VALID_BARO) && out.new_faults.is_empty());
        }
        // Hovering (no descent) a constant pressure is no fault.
        for k in 500..800u64 {
            let mut f = frame(k * 10 * MS, 450.0, 101_325.0 - 12.0 * 450.0);
            f.gnss_velocity_ned_mps[2] = 0.0;
            let out = m.screen(&f, Some((450.0, 0.0)), toy_height);
            assert!(out.frame.is_valid(VALID_BARO) && out.new_faults.is_empty());
        }
    }

    #[test]
    fn a_barometer_far_from_gnss_is_dropped_at_once_and_rejected_after_its_persistence() {
        let mut m = monitor();
        let mut first = None;
        for k in 0..150u64 {
            let h = 500.0 - 0.1 * k as f64;
            // Garbage: 200 m off, and changing.
            let p = 101_325.0 - 12.0 * (h + 200.0) + k as f64;
            let out = m.screen(&frame(k * 10 * MS, h, p), Some((h, 10.0)), toy_height);
            assert!(!out.frame.is_valid(VALID_BARO));
            if first.is_none() && !out.new_faults.is_empty() {
                first = Some((k, out.new_faults[0].0));
            }
        }
        assert_eq!(first, Some((100, REASON_SENSOR_BARO_INCONSISTENT)));
    }

    #[test]
    fn a_gnss_far_from_barometer_and_estimate_is_the_one_dropped() {
        let mut m = monitor();
        let mut first = None;
        for k in 0..150u64 {
            let h = 500.0 - 0.1 * k as f64;
            let mut f = frame(k * 10 * MS, h, 101_325.0 - 12.0 * h);
            f.gnss_position_ned_m[2] = -(h + 300.0);
            let out = m.screen(&f, Some((h, 10.0)), toy_height);
            assert!(out.frame.is_valid(VALID_BARO) && !out.frame.is_valid(VALID_GNSS));
            if first.is_none() && !out.new_faults.is_empty() {
                first = Some((k, out.new_faults[0].0));
            }
        }
        assert_eq!(first, Some((100, REASON_SENSOR_GNSS_INCONSISTENT)));
        assert!(!m.baro_rejected());
    }

    #[test]
    fn non_finite_and_implausible_readings_are_dropped() {
        let mut m = monitor();
        let mut f = frame(0, 500.0, 101_325.0 - 6_000.0);
        f.imu_specific_force_body_mps2[2] = f64::NAN;
        f.rotor_speed_radps = 1e6;
        let out = m.screen(&f, Some((500.0, 10.0)), toy_height);
        assert!(!out.frame.is_valid(VALID_IMU));
        assert!(!out.frame.is_valid(VALID_ROTOR_SPEED));
        assert!(out.frame.is_valid(VALID_BARO));
        let codes: Vec<u32> = out.new_faults.iter().map(|f| f.0).collect();
        assert_eq!(
            codes,
            vec![REASON_SENSOR_NON_FINITE, REASON_SENSOR_TACH_IMPLAUSIBLE]
        );
        // Reported once; still dropped.
        let out = m.screen(&f, Some((500.0, 10.0)), toy_height);
        assert!(out.new_faults.is_empty() && !out.frame.is_valid(VALID_IMU));
    }

    /// A frame at `t_ns` descending at 12 m/s through `h` m, with the altimeter reading `range`.
    fn low_frame(t_ns: u64, h: f64, range: f64) -> SensorFrame {
        let mut f = frame(t_ns, h, 101_325.0 - 12.0 * h);
        f.gnss_velocity_ned_mps[2] = 12.0;
        f.altimeter_range_m = range;
        f
    }

    #[test]
    fn the_altimeter_is_used_once_it_follows_the_estimate_and_dropped_when_it_stops() {
        let mut m = monitor();
        let mut used_from = None;
        let mut reported = Vec::new();
        for k in 0..200u64 {
            let h = 38.0 - 0.12 * k as f64;
            // 5 m off the estimate (a barometer bias) but following it.
            // Once used, the estimator moves its height to it (5 m up).
            let he = if used_from.is_some() { h + 5.0 } else { h };
            let out = m.screen(
                &low_frame(k * 10 * MS, h, h + 5.0),
                Some((he, 12.0)),
                toy_height,
            );
            if used_from.is_none() && out.frame.is_valid(VALID_ALTIMETER) {
                used_from = Some(k);
            }
            reported.extend(out.new_faults.iter().map(|f| f.0));
            if k == 100 {
                break;
            }
        }
        assert_eq!(used_from, Some(20), "after ALTIMETER_ACQUIRE_S of tracking");
        assert!(m.altimeter_in_use() && reported.is_empty());
        // Then it freezes: 20 readings off the estimate reject it, reported once.
        let mut first = None;
        for k in 101..200u64 {
            let h = 38.0 - 0.12 * k as f64;
            let out = m.screen(
                &low_frame(k * 10 * MS, h, 20.0),
                Some((h + 5.0, 12.0)),
                toy_height,
            );
            let dropped = !out.frame.is_valid(VALID_ALTIMETER);
            if first.is_none() && !out.new_faults.is_empty() {
                first = Some((k, out.new_faults[0].0));
            }
            if k > 110 {
                assert!(dropped, "frame {k}");
            }
        }
        assert_eq!(first, Some((120, REASON_SENSOR_ALTIMETER_INCONSISTENT)));
    }

    #[test]
    fn garbage_or_a_frozen_altimeter_is_never_used_and_is_reported_low_down() {
        let mut noise = 0x2545_f491_4f6c_dd1d_u64;
        for frozen in [false, true] {
            let mut m = monitor();
            let mut reported = None;
            for k in 0..400u64 {
                let h = 45.0 - 0.12 * k as f64;
                noise ^= noise << 13;
                noise ^= noise >> 7;
                noise ^= noise << 17;
                let garbage = 40.0 * (noise >> 11) as f64 / (1u64 << 53) as f64;
                let range = if frozen { 33.0 } else { garbage };
                let out = m.screen(
                    &low_frame(k * 10 * MS, h, range),
                    Some((h, 12.0)),
                    toy_height,
                );
                assert!(
                    !out.frame.is_valid(VALID_ALTIMETER),
                    "frozen {frozen} frame {k}"
                );
                if reported.is_none() && !out.new_faults.is_empty() {
                    reported = Some((h, out.new_faults[0].0));
                }
            }
            // Reported ALTIMETER_ACQUIRE_TIMEOUT_S (12 m at 12 m/s) below 30 m.
            let (h, code) = reported.expect("reported");
            assert_eq!(code, REASON_SENSOR_ALTIMETER_INCONSISTENT);
            assert!((17.5..18.5).contains(&h), "frozen {frozen}: at {h} m");
        }
    }

    #[test]
    fn a_tachometer_frozen_while_the_collective_moves_is_dropped() {
        // Hovering at 500 m (a still barometer is no fault then).
        let frame = |t_ns, h, p| {
            let mut f = frame(t_ns, h, p);
            f.gnss_velocity_ned_mps[2] = 0.0;
            f
        };
        let mut m = monitor();
        // Governed: the collective still, the reading unchanged for 5 s: no fault.
        let mut t = 0;
        for _ in 0..500 {
            m.note_collective_command((-0.7f64).to_radians());
            let out = m.screen(&frame(t, 500.0, 95_000.0), Some((500.0, 0.0)), |_| {
                Some(500.0)
            });
            assert!(out.frame.is_valid(VALID_ROTOR_SPEED) && out.new_faults.is_empty());
            t += 10 * MS;
        }
        // The collective moves 3.8 deg (a pre-flare spin-up) and the reading
        // stays: dropped 1 s (TACH_STUCK_S) after the move, and from then on.
        let moved_ns = t;
        let mut found = None;
        for _ in 0..200 {
            m.note_collective_command((-4.5f64).to_radians());
            let out = m.screen(&frame(t, 500.0, 95_000.0), Some((500.0, 0.0)), |_| {
                Some(500.0)
            });
            if found.is_none() && !out.new_faults.is_empty() {
                found = Some((t - moved_ns, out.new_faults[0].0));
            }
            if found.is_some() {
                assert!(!out.frame.is_valid(VALID_ROTOR_SPEED));
            }
            t += 10 * MS;
        }
        assert_eq!(found, Some((1_000 * MS, REASON_SENSOR_TACH_STUCK)));
        // A reading that answers the move is no fault.
        let mut m = monitor();
        for k in 0..300u64 {
            m.note_collective_command(if k < 100 { -0.012 } else { -0.078 });
            let mut f = frame(k * 10 * MS, 500.0, 95_000.0);
            f.rotor_speed_radps = 115.0 + if k >= 110 { (k / 10) as f64 } else { 0.0 };
            let out = m.screen(&f, Some((500.0, 0.0)), |_| Some(500.0));
            assert!(
                out.new_faults.is_empty() && out.frame.is_valid(VALID_ROTOR_SPEED),
                "{k}"
            );
        }
    }
}
