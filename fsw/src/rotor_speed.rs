//! The rotor speed without a tachometer, from the FSW's own rotor map.
//!
//! While the tachometer reads, the estimate is its reading. Without it:
//!
//! - before the flare the rotor settles, with the time constant
//!   [`ROTOR_SPEED_LAG_S`], on the steady-autorotation speed of the
//!   collective in force ([`crate::rotor_map`], density-scaled as
//!   `sqrt(rho_0 / rho)`): at the held collective that is the governed speed,
//!   and it follows the pre-flare spin-up (the baseline rotor goes from 1100
//!   to about 1400 rpm in 3 s towards the map's 1650 rpm at -4.5 deg: a lag
//!   of about 3 s);
//! - in the flare the rotor gives its energy up: the estimate is the lower of
//!   the last one and the speed the measured thrust implies at the collective
//!   in force, `w = sqrt(T / (k theta))` with `T = -m_0 f_z` (IMU specific
//!   force, nominal mass) and the flare's thrust model
//!   ([`crate::rotor_map::FLARE_THRUST_N_PER_DEG_RADPS2`]), used from
//!   [`THRUST_ESTIMATE_MIN_COLLECTIVE_DEG`] on, where the model holds (below,
//!   the descent's inflow adds thrust the model does not have and the implied
//!   speed reads high).

use crate::rotor_map;

/// Time constant of the rotor speed's approach to the map's steady speed, s.
pub const ROTOR_SPEED_LAG_S: f64 = 3.0;
/// The thrust-implied speed is used from this collective on, deg.
pub const THRUST_ESTIMATE_MIN_COLLECTIVE_DEG: f64 = 5.0;

/// What the estimate is made from on one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSpeedInput {
    /// Sim time of the frame, ns.
    pub sim_time_ns: u64,
    /// The tachometer's reading, rad/s, when valid.
    pub measured_radps: Option<f64>,
    /// The collective in force (blade pitch feedback, else the last command), rad.
    pub collective_rad: f64,
    /// Air density, kg/m^3 (None: sea level).
    pub density_kgpm3: Option<f64>,
    /// IMU specific force along body z (FRD), m/s^2, when valid.
    pub specific_force_z_mps2: Option<f64>,
    /// The vehicle is in the flare.
    pub in_flare: bool,
}

/// The rotor speed estimate of one run (start it at the deployment).
#[derive(Debug, Clone, Default)]
pub struct RotorSpeedEstimator {
    speed_radps: Option<f64>,
    last_time_ns: Option<u64>,
    estimated: bool,
}

impl RotorSpeedEstimator {
    /// An estimator with no speed yet (the rotor stowed, 0 rad/s).
    pub fn new() -> Self {
        Self::default()
    }

    /// True when the last update had no tachometer reading (the speed is the model's).
    pub fn estimated(&self) -> bool {
        self.estimated
    }

    /// Updates on one frame after deployment; the rotor speed, rad/s.
    pub fn update(&mut self, input: &RotorSpeedInput) -> f64 {
        let dt_s = self
            .last_time_ns
            .map_or(0.0, |t| input.sim_time_ns.saturating_sub(t) as f64 * 1e-9);
        self.last_time_ns = Some(input.sim_time_ns);
        if let Some(w) = input.measured_radps.filter(|w| w.is_finite()) {
            self.estimated = false;
            self.speed_radps = Some(w);
            return w;
        }
        self.estimated = true;
        let rho = input
            .density_kgpm3
            .filter(|rho| rho.is_finite() && *rho > 0.0)
            .unwrap_or(rotor_map::SEA_LEVEL_DENSITY_KGPM3);
        let w = self.speed_radps.unwrap_or(0.0);
        let next = if input.in_flare {
            let theta_deg = input.collective_rad.to_degrees();
            let implied = input
                .specific_force_z_mps2
                .filter(|f| f.is_finite() && *f < 0.0)
                .filter(|_| theta_deg >= THRUST_ESTIMATE_MIN_COLLECTIVE_DEG)
                .map(|f_z| {
                    let thrust_n = -rotor_map::NOMINAL_MASS_KG * f_z;
                    let k = rotor_map::FLARE_THRUST_N_PER_DEG_RADPS2 * rho
                        / rotor_map::SEA_LEVEL_DENSITY_KGPM3;
                    (thrust_n / (k * theta_deg)).sqrt()
                });
            implied.map_or(w, |wi| w.min(wi))
        } else {
            let steady = rotor_map::sea_level_speed_for_collective_radps(input.collective_rad)
                * rotor_map::density_speed_factor(rho);
            w + (steady - w) * (1.0 - (-dt_s / ROTOR_SPEED_LAG_S).exp())
        };
        self.speed_radps = Some(next);
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAME_NS: u64 = 10_000_000;

    fn input(k: u64, collective_deg: f64) -> RotorSpeedInput {
        RotorSpeedInput {
            sim_time_ns: k * FRAME_NS,
            measured_radps: None,
            collective_rad: collective_deg.to_radians(),
            density_kgpm3: Some(rotor_map::SEA_LEVEL_DENSITY_KGPM3),
            specific_force_z_mps2: None,
            in_flare: false,
        }
    }

    #[test]
    fn without_a_reading_the_speed_relaxes_to_the_map_with_its_lag() {
        let mut e = RotorSpeedEstimator::new();
        let mut i = input(0, -0.7);
        i.measured_radps = Some(115.0);
        assert_eq!(e.update(&i), 115.0);
        assert!(!e.estimated());
        // Held at -4.5 deg for one lag: 1 - 1/e of the way to the map's speed.
        let steady = rotor_map::sea_level_speed_for_collective_radps((-4.5f64).to_radians());
        let mut w = 0.0;
        for k in 1..=300 {
            w = e.update(&input(k, -4.5));
        }
        assert!(e.estimated());
        let expect = steady + (115.0 - steady) * (-1.0f64).exp();
        assert!((w - expect).abs() < 1e-6, "{w} {expect}");
        // At a lower density the same collective settles faster: sqrt(rho_0 / rho).
        let mut thin = input(301, -4.5);
        thin.density_kgpm3 = Some(rotor_map::SEA_LEVEL_DENSITY_KGPM3 / 4.0);
        for k in 301..30_000 {
            thin.sim_time_ns = k * FRAME_NS;
            w = e.update(&thin);
        }
        assert!((w - 2.0 * steady).abs() < 1e-6, "{w}");
    }

    #[test]
    fn in_the_flare_the_measured_thrust_sets_the_speed_and_it_only_falls() {
        let mut e = RotorSpeedEstimator::new();
        let mut i = input(0, -0.7);
        i.measured_radps = Some(150.0);
        e.update(&i);
        // 8 deg and 500 N of thrust: w = sqrt(500 / (0.0045 * 8)) = 117.9 rad/s.
        let mut f = input(1, 8.0);
        f.in_flare = true;
        f.specific_force_z_mps2 = Some(-500.0 / rotor_map::NOMINAL_MASS_KG);
        let w = e.update(&f);
        let expect = (500.0f64 / (rotor_map::FLARE_THRUST_N_PER_DEG_RADPS2 * 8.0)).sqrt();
        assert!((w - expect).abs() < 1e-9, "{w} {expect}");
        // More thrust does not raise it; a low collective keeps it.
        f.sim_time_ns += FRAME_NS;
        f.specific_force_z_mps2 = Some(-900.0 / rotor_map::NOMINAL_MASS_KG);
        assert_eq!(e.update(&f), w);
        f.collective_rad = 2.0f64.to_radians();
        f.specific_force_z_mps2 = Some(-100.0 / rotor_map::NOMINAL_MASS_KG);
        assert_eq!(e.update(&f), w);
    }
}
