//! Height above ground and vertical speed from the barometer: an alpha-beta
//! filter on the barometric height (IMU not used yet).
//!
//! Per frame, with `dt` the sim-time step since the previous frame (s):
//! predict `h += v dt`; with a valid barometric height `z`, correct
//! `r = z - h`, `h += alpha r`, `v += beta r / dt`. Without a valid reading the
//! estimate coasts on the prediction. The filter starts at the first valid
//! reading (`h = z`, `v = 0`). A sim time that does not advance skips the
//! prediction and the speed correction; one that goes backwards (a new plant
//! run) restarts the filter. The default gains follow Benedict-Bordner
//! (`beta = alpha^2 / (2 - alpha)`), which tracks a constant descent rate
//! without lag in steady state.

use crate::baro::{BaroAltimeter, BaroError};

/// Gain `alpha` of [`EstimatorGains::default`] (position correction, dimensionless).
pub const DEFAULT_ALPHA: f64 = 0.25;

/// Gains of the alpha-beta filter, dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorGains {
    /// Position correction gain, in (0, 1].
    pub alpha: f64,
    /// Speed correction gain, in (0, 4 - 2 alpha) (stability of the filter).
    pub beta: f64,
}

impl Default for EstimatorGains {
    fn default() -> Self {
        Self {
            alpha: DEFAULT_ALPHA,
            beta: DEFAULT_ALPHA * DEFAULT_ALPHA / (2.0 - DEFAULT_ALPHA),
        }
    }
}

/// Gains that would make the filter unstable or meaningless.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "alpha-beta gains alpha {alpha}, beta {beta} are outside 0 < alpha <= 1, 0 < beta < 4 - 2 alpha"
)]
pub struct GainsError {
    /// The rejected alpha.
    pub alpha: f64,
    /// The rejected beta.
    pub beta: f64,
}

impl EstimatorGains {
    /// Checks the stability region of the filter.
    pub fn validate(self) -> Result<Self, GainsError> {
        let alpha_ok = self.alpha > 0.0 && self.alpha <= 1.0;
        let beta_ok = self.beta > 0.0 && self.beta < 4.0 - 2.0 * self.alpha;
        if alpha_ok && beta_ok {
            Ok(self)
        } else {
            Err(GainsError {
                alpha: self.alpha,
                beta: self.beta,
            })
        }
    }
}

/// The estimate after one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Sim time of the frame, ns.
    pub sim_time_ns: u64,
    /// Filtered height above the landing site, m (0 until the first valid reading).
    pub height_above_ground_m: f64,
    /// Filtered vertical speed, positive up, m/s.
    pub vertical_speed_up_mps: f64,
    /// Vertical dynamic pressure `rho v^2 / 2`, Pa, with the standard density at
    /// the last valid pressure and the vertical speed only (no airspeed sensor
    /// yet, so it is a lower bound of the true dynamic pressure); 0 until initialized.
    pub vertical_dynamic_pressure_pa: f64,
    /// The frame's own barometric height above ground, m, when the reading was valid.
    pub measured_height_m: Option<f64>,
    /// True once the filter has had a valid reading (the estimate means something).
    pub initialized: bool,
}

impl Estimate {
    /// True when this frame carried a valid barometric reading and the filter is
    /// initialized: the sequencer may trust the height.
    pub fn baro_valid(&self) -> bool {
        self.initialized && self.measured_height_m.is_some()
    }
}

/// Filter state between frames.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FilterState {
    sim_time_ns: u64,
    height_m: f64,
    speed_up_mps: f64,
}

/// The barometric height estimator.
#[derive(Debug, Clone)]
pub struct Estimator {
    altimeter: BaroAltimeter,
    gains: EstimatorGains,
    state: Option<FilterState>,
    last_baro_error: Option<BaroError>,
    /// Standard density at the last valid pressure, kg/m^3.
    density_kgpm3: f64,
}

impl Estimator {
    /// An estimator over `altimeter` with validated `gains`.
    pub fn new(altimeter: BaroAltimeter, gains: EstimatorGains) -> Result<Self, GainsError> {
        Ok(Self {
            altimeter,
            gains: gains.validate()?,
            state: None,
            last_baro_error: None,
            density_kgpm3: 0.0,
        })
    }

    /// Why the last reading flagged valid was rejected by the altimeter, if it was.
    pub fn last_baro_error(&self) -> Option<BaroError> {
        self.last_baro_error
    }

    /// Updates with one frame: sim time (ns) and the barometric pressure (Pa)
    /// when the sensor flags it valid.
    pub fn update(&mut self, sim_time_ns: u64, baro_pressure_pa: Option<f64>) -> Estimate {
        let measured_height_m = baro_pressure_pa.and_then(|p_pa| self.measure_height_m(p_pa));
        let state = match (self.state, measured_height_m) {
            (Some(previous), _) if sim_time_ns >= previous.sim_time_ns => {
                Some(self.advance(previous, sim_time_ns, measured_height_m))
            }
            (_, Some(height_m)) => Some(FilterState {
                sim_time_ns,
                height_m,
                speed_up_mps: 0.0,
            }),
            (_, None) => None,
        };
        self.state = state;
        let speed_up_mps = state.map_or(0.0, |s| s.speed_up_mps);
        Estimate {
            sim_time_ns,
            height_above_ground_m: state.map_or(0.0, |s| s.height_m),
            vertical_speed_up_mps: speed_up_mps,
            vertical_dynamic_pressure_pa: 0.5 * self.density_kgpm3 * speed_up_mps * speed_up_mps,
            measured_height_m,
            initialized: state.is_some(),
        }
    }

    /// Barometric height above ground, m; `None` (and the error kept) when the
    /// altimeter rejects the pressure.
    fn measure_height_m(&mut self, pressure_pa: f64) -> Option<f64> {
        let measured = self
            .altimeter
            .height_above_ground_m(pressure_pa)
            .and_then(|h_m| Ok((h_m, self.altimeter.density_at_pressure_kgpm3(pressure_pa)?)));
        match measured {
            Ok((height_m, density_kgpm3)) => {
                self.last_baro_error = None;
                self.density_kgpm3 = density_kgpm3;
                Some(height_m)
            }
            Err(e) => {
                self.last_baro_error = Some(e);
                None
            }
        }
    }

    /// One predict / correct step from `previous` to `sim_time_ns` (not earlier).
    fn advance(
        &self,
        previous: FilterState,
        sim_time_ns: u64,
        measured_height_m: Option<f64>,
    ) -> FilterState {
        let dt_s = (sim_time_ns - previous.sim_time_ns) as f64 * 1e-9;
        let mut height_m = previous.height_m + previous.speed_up_mps * dt_s;
        let mut speed_up_mps = previous.speed_up_mps;
        if let Some(z_m) = measured_height_m {
            let residual_m = z_m - height_m;
            height_m += self.gains.alpha * residual_m;
            if dt_s > 0.0 {
                speed_up_mps += self.gains.beta * residual_m / dt_s;
            }
        }
        FilterState {
            sim_time_ns,
            height_m,
            speed_up_mps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baro::Us76;

    const PERIOD_NS: u64 = 10_000_000;

    fn estimator() -> (Estimator, Us76) {
        let atmosphere = Us76::new();
        let ground_pa = atmosphere.pressure_pa(0.0).unwrap();
        let altimeter = BaroAltimeter::new(ground_pa).unwrap();
        (
            Estimator::new(altimeter, EstimatorGains::default()).unwrap(),
            atmosphere,
        )
    }

    #[test]
    fn tracks_a_constant_descent_without_lag() {
        let (mut est, atmosphere) = estimator();
        let mut last = None;
        for k in 0..1_000u64 {
            let h_m = 3_000.0 - 40.0 * (k as f64 * 0.01);
            let p_pa = atmosphere.pressure_pa(h_m).unwrap();
            last = Some(est.update(k * PERIOD_NS, Some(p_pa)));
        }
        let e = last.unwrap();
        let truth_m = 3_000.0 - 40.0 * 9.99;
        assert!(e.baro_valid());
        assert!((e.height_above_ground_m - truth_m).abs() < 1e-3, "{e:?}");
        assert!((e.vertical_speed_up_mps + 40.0).abs() < 1e-3, "{e:?}");
        // rho at ~2600 m is about 0.95 kg/m^3: q = rho 40^2 / 2 ~ 760 Pa.
        assert!(
            (700.0..820.0).contains(&e.vertical_dynamic_pressure_pa),
            "{e:?}"
        );
    }

    #[test]
    fn starts_at_first_valid_reading_and_coasts_without_one() {
        let (mut est, atmosphere) = estimator();
        let e0 = est.update(0, None);
        assert!(!e0.initialized && !e0.baro_valid());
        assert_eq!(e0.height_above_ground_m, 0.0);
        let p_pa = atmosphere.pressure_pa(800.0).unwrap();
        let e1 = est.update(PERIOD_NS, Some(p_pa));
        assert!(e1.baro_valid());
        assert!((e1.height_above_ground_m - 800.0).abs() < 1e-6);
        let e2 = est.update(2 * PERIOD_NS, None);
        assert!(e2.initialized && !e2.baro_valid());
        assert_eq!(e2.height_above_ground_m, e1.height_above_ground_m);
    }

    #[test]
    fn rejected_pressure_is_not_valid_and_keeps_its_error() {
        let (mut est, _) = estimator();
        let e = est.update(0, Some(f64::NAN));
        assert!(!e.baro_valid());
        assert!(matches!(
            est.last_baro_error(),
            Some(BaroError::InvalidPressure { .. })
        ));
        assert!(e.height_above_ground_m.is_finite() && e.vertical_speed_up_mps.is_finite());
    }

    #[test]
    fn repeated_sim_time_does_not_divide_by_zero() {
        let (mut est, atmosphere) = estimator();
        est.update(PERIOD_NS, Some(atmosphere.pressure_pa(500.0).unwrap()));
        let e = est.update(PERIOD_NS, Some(atmosphere.pressure_pa(490.0).unwrap()));
        assert!(e.vertical_speed_up_mps.is_finite());
        assert_eq!(e.vertical_speed_up_mps, 0.0);
        let back = est.update(0, Some(atmosphere.pressure_pa(1_000.0).unwrap()));
        assert!(
            (back.height_above_ground_m - 1_000.0).abs() < 1e-6,
            "restart"
        );
    }

    #[test]
    fn unstable_gains_are_rejected() {
        for (alpha, beta) in [
            (0.0, 0.1),
            (1.5, 0.1),
            (0.5, 0.0),
            (0.5, 3.0),
            (f64::NAN, 0.1),
        ] {
            assert!(EstimatorGains { alpha, beta }.validate().is_err());
        }
        assert!(EstimatorGains::default().validate().is_ok());
    }
}
