//! Height above ground, vertical speed and dynamic pressure: a third-order
//! complementary filter (as ArduPilot's legacy `AP_InertialNav`) on the IMU
//! vertical acceleration, corrected by a height measurement.
//!
//! - Acceleration: the IMU specific force `f` (body FRD) is rotated to NED
//!   assuming a near-level vehicle (body z close to down: `f_down ~ f_z`; a
//!   tilt `t` makes the error `f (1 - cos t)`, 1.5 % at 10 deg, which the bias
//!   state absorbs when it is steady). Upward acceleration `a = -(f_z + g0)`.
//! - Measurement `z`: the barometric height (US76 inverted, [`BaroAltimeter`]),
//!   blended with the altimeter range near the ground: weight `w = 0` above
//!   [`ALTIMETER_BLEND_TOP_M`], 1 below [`ALTIMETER_BLEND_FULL_M`], linear in
//!   between; the altimeter alone when the barometer is invalid; ignored while
//!   the barometric height is above [`ALTIMETER_BARO_GATE_M`]; the GNSS height
//!   only when neither is valid (5 Hz and late: a fallback, not a blend).
//! - Altimeter acquisition: on the first altimeter reading used, the height
//!   state moves to it and the barometric height is offset by its
//!   disagreement with it from then on (velocity and bias untouched): a
//!   barometer error (a bias, the weather) is a wrong reference, not a
//!   motion, and the blend would otherwise read it as one (a 100 Pa bias,
//!   8 m, took 3.7 m/s off the estimated descent in the flare).
//! - Altimeter acquisition: on the first altimeter reading used, the height
//!   state moves to it and the barometric height is offset by its
//!   disagreement with it from then on (velocity and bias untouched): a
//!   barometer error (a bias, the weather) is a wrong reference, not a
//!   motion, and the blend would otherwise read it as one (a 100 Pa bias,
//!   8 m, took 3.7 m/s off the estimated descent in the flare).
//! - Filter, per frame of `dt` s, time constant `tau`: predict
//!   `h += v dt + (a + b) dt^2 / 2`, `v += (a + b) dt`; then correct with
//!   `r = z - h`: `b += r dt / tau^3`, `v += 3 r dt / tau^2`, `h += 3 r dt / tau`. Without a measurement the
//!   filter coasts on the IMU; without the IMU it predicts with the
//!   acceleration the controller expects from its command (0 in steady
//!   autorotation, the thrust model's in the flare; none before deployment)
//!   plus the bias state, with `tau` at most [`NO_IMU_TIME_CONSTANT_S`].
//! - Start: the vertical speed is integrated from the first frame (released at
//!   rest at t = 0: `v = 0`); the height starts at the first measurement.
//! - Dynamic pressure `rho V^2 / 2` with `V^2 = v^2 + v_h^2` (`v_h`: last valid
//!   GNSS horizontal speed, 0 without GNSS; wind unknown) and `rho` the US76
//!   density at the last valid pressure, or at the estimated height when the
//!   barometer never was valid.

use crate::baro::{BaroAltimeter, BaroError, G0_MPS2, Us76};

/// Above this altimeter range the altimeter has no weight in the height measurement, m.
pub const ALTIMETER_BLEND_TOP_M: f64 = 35.0;
/// Below this altimeter range the altimeter alone is the height measurement, m.
pub const ALTIMETER_BLEND_FULL_M: f64 = 15.0;
/// A valid barometric height above this makes an altimeter reading
/// implausible (a false near-ground echo): the altimeter is then ignored, m.
pub const ALTIMETER_BARO_GATE_M: f64 = 100.0;
/// A barometer further than this from the altimeter at its acquisition is
/// reported as a sensor fault (the offset is applied either way), m (the
/// barometer's 50 ms lag is 0.6 m at 12 m/s).
pub const BARO_OFFSET_REPORT_M: f64 = 3.0;
/// The filter's time constant while the IMU is out, s (at most; the
/// measurement then carries the vertical speed: the altimeter's 2.5 cm of
/// noise near the ground gives about 0.1 m/s of speed noise).
pub const NO_IMU_TIME_CONSTANT_S: f64 = 0.5;
/// Largest plausible frame-to-frame step of the sim time, s: a longer gap (or
/// a backwards step) restarts the filter.
pub const MAX_FRAME_GAP_S: f64 = 1.0;

/// The readings of one frame the estimator uses (`None`: invalid this frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EstimatorInput {
    /// Sim time of the frame, ns.
    pub sim_time_ns: u64,
    /// Static pressure, Pa.
    pub baro_pressure_pa: Option<f64>,
    /// IMU specific force along body z (FRD, down positive), m/s^2.
    pub imu_specific_force_z_mps2: Option<f64>,
    /// Altimeter range to the ground, m.
    pub altimeter_range_m: Option<f64>,
    /// GNSS horizontal speed (north, east), m/s.
    pub gnss_velocity_ne_mps: Option<[f64; 2]>,
    /// GNSS height above the landing site (`-position down`), m: the height
    /// measurement of last resort, used only without baro and altimeter.
    pub gnss_height_m: Option<f64>,
    /// The vertical acceleration (up) the controller expects from its last
    /// command, m/s^2: the prediction's input when the IMU is out.
    pub model_accel_up_mps2: Option<f64>,
}

/// The estimate after one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Sim time of the frame, ns.
    pub sim_time_ns: u64,
    /// Filtered height above the landing site, m (0 until initialized).
    pub height_above_ground_m: f64,
    /// Filtered vertical speed, positive up, m/s.
    pub vertical_speed_up_mps: f64,
    /// Dynamic pressure estimate `rho V^2 / 2`, Pa (0 until a density is known).
    pub dynamic_pressure_pa: f64,
    /// Air density, kg/m^3: US76 at the last valid pressure, or at the
    /// estimated height when the barometer never was valid (None before both).
    pub density_kgpm3: Option<f64>,
    /// The frame's barometric height above ground, m, when the reading was valid.
    pub baro_height_m: Option<f64>,
    /// The frame's blended height measurement, m, when there was one.
    pub measured_height_m: Option<f64>,
    /// Weight of the altimeter in [`Estimate::measured_height_m`] (0..=1).
    pub altimeter_weight: f64,
    /// Estimated vertical acceleration bias correction, m/s^2.
    pub accel_bias_mps2: f64,
    /// True once the height has had a measurement (the height means something).
    pub initialized: bool,
}

impl Estimate {
    /// True when this frame carried a valid barometric reading and the filter is
    /// initialized: the sequencer may trust the height for the deploy decision.
    pub fn baro_valid(&self) -> bool {
        self.initialized && self.baro_height_m.is_some()
    }

    /// Estimated time to impact `h / v_down`, s; `None` when not descending.
    pub fn time_to_impact_s(&self) -> Option<f64> {
        let descent_mps = -self.vertical_speed_up_mps;
        (self.initialized && descent_mps > 0.1)
            .then(|| self.height_above_ground_m.max(0.0) / descent_mps)
    }
}

/// A time constant that makes no filter.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("estimator time constant {tau_s} s must be finite and above 2 frame periods ({min_s} s)")]
pub struct TimeConstantError {
    /// The rejected time constant, s.
    pub tau_s: f64,
    /// Smallest accepted, s.
    pub min_s: f64,
}

/// Filter state between frames.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FilterState {
    sim_time_ns: u64,
    height_m: Option<f64>,
    speed_up_mps: f64,
    bias_mps2: f64,
}

/// The height / vertical speed estimator.
#[derive(Debug, Clone)]
pub struct Estimator {
    altimeter: BaroAltimeter,
    atmosphere: Us76,
    tau_s: f64,
    state: Option<FilterState>,
    last_baro_error: Option<BaroError>,
    /// US76 density at the last valid pressure, kg/m^3.
    baro_density_kgpm3: Option<f64>,
    /// Last valid GNSS horizontal speed, m/s.
    horizontal_speed_mps: f64,
    /// Added to the barometric height from the altimeter's acquisition on, m.
    baro_offset_m: f64,
    /// The altimeter has been acquired (its first reading used).
    altimeter_acquired: bool,
}

impl Estimator {
    /// An estimator over `altimeter` with time constant `tau_s` for frames of
    /// `period_s` (tau must exceed two periods: the correction gain `3 dt / tau`
    /// stays below 1.5).
    pub fn new(
        altimeter: BaroAltimeter,
        tau_s: f64,
        period_s: f64,
    ) -> Result<Self, TimeConstantError> {
        let min_s = 2.0 * period_s;
        if !(tau_s.is_finite() && tau_s > min_s) {
            return Err(TimeConstantError { tau_s, min_s });
        }
        Ok(Self {
            altimeter,
            atmosphere: Us76::new(),
            tau_s,
            state: None,
            last_baro_error: None,
            baro_density_kgpm3: None,
            horizontal_speed_mps: 0.0,
            baro_offset_m: 0.0,
            altimeter_acquired: false,
        })
    }

    /// Why the last reading flagged valid was rejected by the altimeter, if it was.
    pub fn last_baro_error(&self) -> Option<BaroError> {
        self.last_baro_error
    }

    /// Updates with one frame.
    pub fn update(&mut self, input: &EstimatorInput) -> Estimate {
        let raw_baro_height_m = input
            .baro_pressure_pa
            .and_then(|p_pa| self.measure_baro_height_m(p_pa));
        let baro_high = raw_baro_height_m.is_some_and(|h| h > ALTIMETER_BARO_GATE_M);
        let altimeter_m = input
            .altimeter_range_m
            .filter(|r| r.is_finite() && *r >= 0.0 && !baro_high);
        if let Some(a_m) = altimeter_m
            && !self.altimeter_acquired
        {
            self.acquire_altimeter(input.sim_time_ns, a_m, raw_baro_height_m);
        }
        let baro_height_m = raw_baro_height_m.map(|h| h + self.baro_offset_m);
        let (mut measured_height_m, altimeter_weight) = blend_height_m(baro_height_m, altimeter_m);
        if measured_height_m.is_none() {
            measured_height_m = input.gnss_height_m.filter(|h| h.is_finite());
        }
        if let Some([n, e]) = input.gnss_velocity_ne_mps
            && n.is_finite()
            && e.is_finite()
        {
            self.horizontal_speed_mps = n.hypot(e);
        }
        let imu_accel_up_mps2 = input
            .imu_specific_force_z_mps2
            .filter(|f| f.is_finite())
            .map(|f_z| -(f_z + G0_MPS2));
        // Without the IMU: the controller's expected acceleration, and a
        // shorter time constant so the measurement carries the speed.
        let tau_s = if imu_accel_up_mps2.is_some() {
            self.tau_s
        } else {
            self.tau_s.min(NO_IMU_TIME_CONSTANT_S)
        };
        let accel_up_mps2 =
            imu_accel_up_mps2.or(input.model_accel_up_mps2.filter(|a| a.is_finite()));
        let state = self.advance(input.sim_time_ns, measured_height_m, accel_up_mps2, tau_s);
        self.state = Some(state);
        Estimate {
            sim_time_ns: input.sim_time_ns,
            height_above_ground_m: state.height_m.unwrap_or(0.0),
            vertical_speed_up_mps: state.speed_up_mps,
            dynamic_pressure_pa: self.dynamic_pressure_pa(&state),
            density_kgpm3: self.density_kgpm3(&state),
            baro_height_m,
            measured_height_m,
            altimeter_weight,
            accel_bias_mps2: state.bias_mps2,
            initialized: state.height_m.is_some(),
        }
    }

    /// The altimeter's first use: the height state (predicted to
    /// `sim_time_ns`) moves to `altimeter_m` and the barometric height gets
    /// the offset that makes it agree.
    fn acquire_altimeter(&mut self, sim_time_ns: u64, altimeter_m: f64, baro_m: Option<f64>) {
        self.altimeter_acquired = true;
        if let Some(b_m) = baro_m {
            self.baro_offset_m = altimeter_m - b_m;
        }
        if let Some(state) = self.state.as_mut()
            && let Some(h_m) = state.height_m
        {
            let dt_s = sim_time_ns.saturating_sub(state.sim_time_ns) as f64 * 1e-9;
            let predicted_m = h_m + state.speed_up_mps * dt_s;
            state.height_m = Some(h_m + altimeter_m - predicted_m);
        }
    }

    /// True once the altimeter has been acquired.
    pub fn altimeter_acquired(&self) -> bool {
        self.altimeter_acquired
    }

    /// The offset added to the barometric height since the altimeter's acquisition, m.
    pub fn baro_offset_m(&self) -> f64 {
        self.baro_offset_m
    }

    /// Barometric height above ground, m; `None` (and the error kept) when the
    /// altimeter model rejects the pressure.
    fn measure_baro_height_m(&mut self, pressure_pa: f64) -> Option<f64> {
        let measured = self
            .altimeter
            .height_above_ground_m(pressure_pa)
            .and_then(|h_m| Ok((h_m, self.altimeter.density_at_pressure_kgpm3(pressure_pa)?)));
        match measured {
            Ok((height_m, density_kgpm3)) => {
                self.last_baro_error = None;
                self.baro_density_kgpm3 = Some(density_kgpm3);
                Some(height_m)
            }
            Err(e) => {
                self.last_baro_error = Some(e);
                None
            }
        }
    }

    /// The state at `sim_time_ns` from the previous one (or a fresh start).
    fn advance(
        &self,
        sim_time_ns: u64,
        measured_m: Option<f64>,
        accel_up_mps2: Option<f64>,
        tau_s: f64,
    ) -> FilterState {
        let fresh = FilterState {
            sim_time_ns,
            height_m: measured_m,
            speed_up_mps: 0.0,
            bias_mps2: 0.0,
        };
        let Some(previous) = self.state else {
            return fresh;
        };
        if sim_time_ns < previous.sim_time_ns {
            return fresh;
        }
        let dt_s = (sim_time_ns - previous.sim_time_ns) as f64 * 1e-9;
        if dt_s > MAX_FRAME_GAP_S {
            return fresh;
        }
        let mut next = previous;
        next.sim_time_ns = sim_time_ns;
        let a_mps2 = accel_up_mps2.unwrap_or(0.0) + next.bias_mps2;
        next.height_m = next
            .height_m
            .map(|h| h + next.speed_up_mps * dt_s + 0.5 * a_mps2 * dt_s * dt_s);
        next.speed_up_mps += a_mps2 * dt_s;
        match (next.height_m, measured_m) {
            (Some(h_m), Some(z_m)) => {
                let r_m = z_m - h_m;
                let tau = tau_s;
                next.bias_mps2 += r_m * dt_s / (tau * tau * tau);
                next.speed_up_mps += 3.0 * r_m * dt_s / (tau * tau);
                next.height_m = Some(h_m + 3.0 * r_m * dt_s / tau);
            }
            (None, Some(z_m)) => next.height_m = Some(z_m),
            _ => {}
        }
        next
    }

    /// Density, kg/m^3: at the last valid pressure, else US76 at the estimated height.
    fn density_kgpm3(&self, state: &FilterState) -> Option<f64> {
        self.baro_density_kgpm3.or_else(|| {
            let height_m = state.height_m?;
            let altitude_m = self.altimeter.ground_altitude_m() + height_m;
            let p_pa = self.atmosphere.pressure_pa(altitude_m).ok()?;
            self.atmosphere.density_at_pressure_kgpm3(p_pa).ok()
        })
    }

    /// `rho V^2 / 2`, Pa (0 without a density).
    fn dynamic_pressure_pa(&self, state: &FilterState) -> f64 {
        let density = self.density_kgpm3(state);
        let v2 = state.speed_up_mps.powi(2) + self.horizontal_speed_mps.powi(2);
        density.map_or(0.0, |rho| 0.5 * rho * v2)
    }
}

/// The height measurement of one frame and the altimeter's weight in it.
fn blend_height_m(baro_m: Option<f64>, altimeter_m: Option<f64>) -> (Option<f64>, f64) {
    match (baro_m, altimeter_m) {
        (Some(b), Some(a)) => {
            let span = ALTIMETER_BLEND_TOP_M - ALTIMETER_BLEND_FULL_M;
            let w = ((ALTIMETER_BLEND_TOP_M - a) / span).clamp(0.0, 1.0);
            (Some(w * a + (1.0 - w) * b), w)
        }
        (Some(b), None) => (Some(b), 0.0),
        (None, Some(a)) => (Some(a), 1.0),
        (None, None) => (None, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD_NS: u64 = 10_000_000;

    fn estimator() -> (Estimator, Us76) {
        let atmosphere = Us76::new();
        let ground_pa = atmosphere.pressure_pa(0.0).unwrap();
        let altimeter = BaroAltimeter::new(ground_pa).unwrap();
        (Estimator::new(altimeter, 1.5, 0.01).unwrap(), atmosphere)
    }

    fn frame(k: u64, p_pa: Option<f64>, f_z: Option<f64>) -> EstimatorInput {
        EstimatorInput {
            sim_time_ns: k * PERIOD_NS,
            baro_pressure_pa: p_pa,
            imu_specific_force_z_mps2: f_z,
            ..EstimatorInput::default()
        }
    }

    #[test]
    fn tracks_a_constant_descent() {
        let (mut est, atmosphere) = estimator();
        let mut last = None;
        for k in 0..3_000u64 {
            let h_m = 3_000.0 - 40.0 * (k as f64 * 0.01);
            let p_pa = atmosphere.pressure_pa(h_m).unwrap();
            last = Some(est.update(&frame(k, Some(p_pa), Some(-G0_MPS2))));
        }
        let e = last.unwrap();
        let truth_m = 3_000.0 - 40.0 * 29.99;
        assert!(e.baro_valid());
        assert!((e.height_above_ground_m - truth_m).abs() < 0.05, "{e:?}");
        assert!((e.vertical_speed_up_mps + 40.0).abs() < 0.05, "{e:?}");
        // rho at ~1800 m is about 1.03 kg/m^3: q = rho 40^2 / 2 ~ 820 Pa.
        assert!((780.0..860.0).contains(&e.dynamic_pressure_pa), "{e:?}");
        assert!(e.time_to_impact_s().unwrap() > 40.0);
    }

    #[test]
    fn starts_at_the_first_measurement_and_coasts_on_the_imu() {
        let (mut est, atmosphere) = estimator();
        let e0 = est.update(&frame(0, None, Some(0.0)));
        assert!(!e0.initialized && !e0.baro_valid());
        assert_eq!(e0.time_to_impact_s(), None);
        let p_pa = atmosphere.pressure_pa(800.0).unwrap();
        let e1 = est.update(&frame(1, Some(p_pa), Some(0.0)));
        assert!(e1.baro_valid());
        // Free fall during one frame before the measurement: v ~ -g dt.
        assert!(
            (e1.vertical_speed_up_mps + G0_MPS2 * 0.01).abs() < 0.01,
            "{e1:?}"
        );
        let e2 = est.update(&frame(2, None, Some(-G0_MPS2)));
        assert!(e2.initialized && !e2.baro_valid());
        assert!(e2.height_above_ground_m < e1.height_above_ground_m);
    }

    #[test]
    fn the_altimeter_takes_over_near_the_ground() {
        let (mut est, atmosphere) = estimator();
        let p_pa = atmosphere.pressure_pa(12.0).unwrap();
        let mut input = frame(0, Some(p_pa), Some(-G0_MPS2));
        input.altimeter_range_m = Some(10.0);
        let e = est.update(&input);
        assert_eq!(e.altimeter_weight, 1.0);
        assert!((e.measured_height_m.unwrap() - 10.0).abs() < 1e-9);
        // Its acquisition re-referenced the barometer: 12 m read as 10 m.
        assert!(
            (est.baro_offset_m() + 2.0).abs() < 0.01,
            "{}",
            est.baro_offset_m()
        );
        input.altimeter_range_m = Some(25.0);
        let e = est.update(&input);
        assert!((e.altimeter_weight - 0.5).abs() < 1e-12);
        assert!((e.measured_height_m.unwrap() - 17.5).abs() < 0.01, "{e:?}");
        input.baro_pressure_pa = None;
        input.gnss_height_m = Some(30.0);
        assert_eq!(est.update(&input).measured_height_m, Some(25.0));
        input.altimeter_range_m = None;
        let e = est.update(&input);
        assert_eq!((e.measured_height_m, e.baro_valid()), (Some(30.0), false));
        input.altimeter_range_m = Some(25.0);
        // A near-ground echo while the barometer reads 2 km is ignored.
        input.baro_pressure_pa = Some(atmosphere.pressure_pa(2_000.0).unwrap());
        input.altimeter_range_m = Some(0.0);
        let e = est.update(&input);
        assert_eq!(e.altimeter_weight, 0.0);
        assert!((e.measured_height_m.unwrap() - 1_998.0).abs() < 0.01);
    }

    #[test]
    fn a_barometer_bias_found_by_the_altimeter_moves_the_height_not_the_speed() {
        // A steady 12 m/s descent; the barometer reads 8 m low (a 100 Pa bias).
        let (mut est, atmosphere) = estimator();
        let mut last = None;
        for k in 0..1_000u64 {
            let h_m = 60.0 - 12.0 * (k as f64 * 0.01);
            let mut input = frame(
                k,
                Some(atmosphere.pressure_pa(h_m - 8.0).unwrap()),
                Some(-G0_MPS2),
            );
            input.altimeter_range_m = (h_m < 40.0).then_some(h_m);
            let e = est.update(&input);
            if k == 0 {
                // Start on the descent's speed.
                est.state.as_mut().unwrap().speed_up_mps = -12.0;
            }
            if h_m < 40.0 {
                // From the acquisition on: the height is the altimeter's and
                // the speed untouched by the 8 m step.
                assert!((e.height_above_ground_m - h_m).abs() < 0.2, "{h_m} {e:?}");
                assert!((e.vertical_speed_up_mps + 12.0).abs() < 0.2, "{h_m} {e:?}");
            }
            last = Some(e);
        }
        assert!(last.is_some());
        assert!(
            (est.baro_offset_m() - 8.0).abs() < 0.2,
            "{}",
            est.baro_offset_m()
        );
    }

    #[test]
    fn rejected_pressure_is_not_valid_and_keeps_its_error() {
        let (mut est, _) = estimator();
        let e = est.update(&frame(0, Some(f64::NAN), Some(f64::NAN)));
        assert!(!e.baro_valid());
        assert!(matches!(
            est.last_baro_error(),
            Some(BaroError::InvalidPressure { .. })
        ));
        assert!(e.height_above_ground_m.is_finite() && e.vertical_speed_up_mps.is_finite());
    }

    #[test]
    fn a_backwards_sim_time_restarts_the_filter() {
        let (mut est, atmosphere) = estimator();
        est.update(&frame(
            5,
            Some(atmosphere.pressure_pa(500.0).unwrap()),
            None,
        ));
        let e = est.update(&frame(
            5,
            Some(atmosphere.pressure_pa(490.0).unwrap()),
            None,
        ));
        assert!(e.vertical_speed_up_mps.is_finite());
        let back = est.update(&frame(
            0,
            Some(atmosphere.pressure_pa(1_000.0).unwrap()),
            None,
        ));
        assert!((back.height_above_ground_m - 1_000.0).abs() < 1e-6);
        assert_eq!(back.vertical_speed_up_mps, 0.0);
    }

    #[test]
    fn bad_time_constants_are_rejected() {
        let altimeter = BaroAltimeter::new(101_325.0).unwrap();
        for tau in [0.0, 0.015, f64::NAN, f64::INFINITY] {
            assert!(
                Estimator::new(altimeter.clone(), tau, 0.01).is_err(),
                "{tau}"
            );
        }
    }
}
