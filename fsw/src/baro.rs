//! Barometric altitude: the US Standard Atmosphere 1976 pressure law and its
//! inverse, the FSW's own implementation (it shares no code with the plant).
//!
//! - geopotential height `H` (m') and geometric altitude `Z` (m):
//!   `H = r0 Z / (r0 + Z)`, `Z = r0 H / (r0 - H)`, `r0 = 6356.766 km`;
//! - seven layers with base geopotential heights 0, 11, 20, 32, 47, 51, 71 km'
//!   and molecular-scale temperature gradients -6.5, 0, +1.0, +2.8, 0, -2.8,
//!   -2.0 K/km', up to 84.852 km' (86 km geometric);
//! - `P = Pb (T_Mb / (T_Mb + Lb (H - Hb)))^(g0 M0 / (R* Lb))` in gradient layers,
//!   `P = Pb exp(-g0 M0 (H - Hb) / (R* T_Mb))` in isothermal ones, with the base
//!   pressures `Pb` marched up from `P0 = 101325 Pa` by the same formulas;
//! - the inverse solves each layer's formula for `H` (closed form, no iteration).
//!
//! Range: geometric altitude [`MIN_ALTITUDE_M`] (-5 km, terrain below sea level;
//! the first layer's formula, as in the US76 tables) to [`MAX_ALTITUDE_M`]
//! (86 km). A pressure outside the matching range is an error, never an
//! extrapolation. Units: Pa, m (geometric), m' (geopotential), K.

/// Lowest geometric altitude covered, m.
pub const MIN_ALTITUDE_M: f64 = -5_000.0;
/// Highest geometric altitude covered, m (top of the US76 lower atmosphere).
pub const MAX_ALTITUDE_M: f64 = 86_000.0;
/// Effective Earth radius `r0` of US76 for the geopotential conversion, m.
pub const EARTH_RADIUS_M: f64 = 6_356_766.0;
/// Standard gravity `g0`, m/s^2.
pub const G0_MPS2: f64 = 9.806_65;
/// Universal gas constant `R*` of US76, J/(kmol K).
pub const GAS_CONSTANT_JPKMOLK: f64 = 8_314.32;
/// Sea-level mean molecular weight of air `M0`, kg/kmol.
pub const MOLAR_MASS_KGPKMOL: f64 = 28.964_4;
/// Sea-level temperature `T0`, K.
pub const SEA_LEVEL_TEMPERATURE_K: f64 = 288.15;
/// Sea-level pressure `P0`, Pa.
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// Number of layers of the US76 lower atmosphere.
const LAYER_COUNT: usize = 7;
/// Base geopotential heights of the layers, m'.
const LAYER_BASES_M: [f64; LAYER_COUNT] = [
    0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0,
];
/// Molecular-scale temperature gradients of the layers, K/m'.
const LAYER_LAPSES_KPM: [f64; LAYER_COUNT] = [-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3];
/// The hydrostatic constant `g0 M0 / R*`, K/m'.
const HYDROSTATIC_KPM: f64 = G0_MPS2 * MOLAR_MASS_KGPKMOL / GAS_CONSTANT_JPKMOLK;

/// Why a pressure or altitude could not be converted.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum BaroError {
    /// The pressure is NaN, infinite, zero or negative.
    #[error("pressure {pressure_pa} Pa is not a finite positive number")]
    InvalidPressure {
        /// The rejected pressure, Pa.
        pressure_pa: f64,
    },
    /// The pressure lies outside the range of the model.
    #[error(
        "pressure {pressure_pa} Pa is outside the US76 range {min_pa}..={max_pa} Pa ({MIN_ALTITUDE_M}..={MAX_ALTITUDE_M} m)"
    )]
    PressureOutOfRange {
        /// The rejected pressure, Pa.
        pressure_pa: f64,
        /// Pressure at [`MAX_ALTITUDE_M`], Pa.
        min_pa: f64,
        /// Pressure at [`MIN_ALTITUDE_M`], Pa.
        max_pa: f64,
    },
    /// The altitude is NaN, infinite or outside the range of the model.
    #[error("geometric altitude {altitude_m} m is outside {MIN_ALTITUDE_M}..={MAX_ALTITUDE_M} m")]
    AltitudeOutOfRange {
        /// The rejected altitude, m.
        altitude_m: f64,
    },
}

/// One layer: base geopotential height (m'), gradient (K/m'), base temperature
/// (K) and base pressure (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layer {
    base_m: f64,
    lapse_kpm: f64,
    base_temperature_k: f64,
    base_pressure_pa: f64,
}

impl Layer {
    /// Pressure in Pa at geopotential height `h_m` (m') by this layer's formula.
    fn pressure_pa(&self, h_m: f64) -> f64 {
        let dh_m = h_m - self.base_m;
        if self.lapse_kpm == 0.0 {
            self.base_pressure_pa * (-HYDROSTATIC_KPM * dh_m / self.base_temperature_k).exp()
        } else {
            let temperature_k = self.base_temperature_k + self.lapse_kpm * dh_m;
            self.base_pressure_pa
                * (self.base_temperature_k / temperature_k).powf(HYDROSTATIC_KPM / self.lapse_kpm)
        }
    }

    /// Geopotential height in m' where this layer's formula gives `pressure_pa`.
    fn geopotential_m(&self, pressure_pa: f64) -> f64 {
        let ratio = pressure_pa / self.base_pressure_pa;
        if self.lapse_kpm == 0.0 {
            self.base_m - self.base_temperature_k * ratio.ln() / HYDROSTATIC_KPM
        } else {
            let temperature_k =
                self.base_temperature_k * ratio.powf(-self.lapse_kpm / HYDROSTATIC_KPM);
            self.base_m + (temperature_k - self.base_temperature_k) / self.lapse_kpm
        }
    }
}

/// Geopotential height in m' of a geometric altitude in m.
pub fn geopotential_from_geometric_m(geometric_m: f64) -> f64 {
    EARTH_RADIUS_M * geometric_m / (EARTH_RADIUS_M + geometric_m)
}

/// Geometric altitude in m of a geopotential height in m'.
pub fn geometric_from_geopotential_m(geopotential_m: f64) -> f64 {
    EARTH_RADIUS_M * geopotential_m / (EARTH_RADIUS_M - geopotential_m)
}

/// The US76 pressure law with its layer table (built once by [`Us76::new`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Us76 {
    layers: [Layer; LAYER_COUNT],
    /// Pressure at [`MAX_ALTITUDE_M`], Pa.
    min_pressure_pa: f64,
    /// Pressure at [`MIN_ALTITUDE_M`], Pa.
    max_pressure_pa: f64,
}

impl Default for Us76 {
    fn default() -> Self {
        Self::new()
    }
}

impl Us76 {
    /// Builds the layer table by marching the layer formulas up from sea level.
    pub fn new() -> Self {
        let mut layers = [Layer {
            base_m: 0.0,
            lapse_kpm: LAYER_LAPSES_KPM[0],
            base_temperature_k: SEA_LEVEL_TEMPERATURE_K,
            base_pressure_pa: SEA_LEVEL_PRESSURE_PA,
        }; LAYER_COUNT];
        for i in 1..LAYER_COUNT {
            let below = layers[i - 1];
            let base_m = LAYER_BASES_M[i];
            layers[i] = Layer {
                base_m,
                lapse_kpm: LAYER_LAPSES_KPM[i],
                base_temperature_k: below.base_temperature_k
                    + below.lapse_kpm * (base_m - below.base_m),
                base_pressure_pa: below.pressure_pa(base_m),
            };
        }
        let pressure_at = |z_m: f64| {
            let h_m = geopotential_from_geometric_m(z_m);
            layers[layer_index_for_height(h_m)].pressure_pa(h_m)
        };
        Self {
            min_pressure_pa: pressure_at(MAX_ALTITUDE_M),
            max_pressure_pa: pressure_at(MIN_ALTITUDE_M),
            layers,
        }
    }

    /// Static pressure in Pa at geometric altitude `altitude_m` (m).
    pub fn pressure_pa(&self, altitude_m: f64) -> Result<f64, BaroError> {
        if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&altitude_m) {
            return Err(BaroError::AltitudeOutOfRange { altitude_m });
        }
        let h_m = geopotential_from_geometric_m(altitude_m);
        Ok(self.layers[layer_index_for_height(h_m)].pressure_pa(h_m))
    }

    /// Geopotential pressure altitude in m' of a static pressure in Pa.
    pub fn geopotential_altitude_m(&self, pressure_pa: f64) -> Result<f64, BaroError> {
        self.check_pressure(pressure_pa)?;
        let index = self
            .layers
            .iter()
            .rposition(|layer| pressure_pa <= layer.base_pressure_pa)
            .unwrap_or(0);
        Ok(self.layers[index].geopotential_m(pressure_pa))
    }

    /// Geometric pressure altitude in m of a static pressure in Pa.
    pub fn geometric_altitude_m(&self, pressure_pa: f64) -> Result<f64, BaroError> {
        self.geopotential_altitude_m(pressure_pa)
            .map(geometric_from_geopotential_m)
    }

    /// Density in kg/m^3 of standard air at static pressure `pressure_pa` (Pa):
    /// `rho = p M0 / (R* T_M)` with the standard temperature at that pressure altitude.
    pub fn density_at_pressure_kgpm3(&self, pressure_pa: f64) -> Result<f64, BaroError> {
        let h_m = self.geopotential_altitude_m(pressure_pa)?;
        let layer = &self.layers[layer_index_for_height(h_m)];
        let temperature_k = layer.base_temperature_k + layer.lapse_kpm * (h_m - layer.base_m);
        Ok(pressure_pa * MOLAR_MASS_KGPKMOL / (GAS_CONSTANT_JPKMOLK * temperature_k))
    }

    /// Accepted pressure range in Pa: (at [`MAX_ALTITUDE_M`], at [`MIN_ALTITUDE_M`]).
    pub fn pressure_range_pa(&self) -> (f64, f64) {
        (self.min_pressure_pa, self.max_pressure_pa)
    }

    fn check_pressure(&self, pressure_pa: f64) -> Result<(), BaroError> {
        if !pressure_pa.is_finite() || pressure_pa <= 0.0 {
            return Err(BaroError::InvalidPressure { pressure_pa });
        }
        if !(self.min_pressure_pa..=self.max_pressure_pa).contains(&pressure_pa) {
            return Err(BaroError::PressureOutOfRange {
                pressure_pa,
                min_pa: self.min_pressure_pa,
                max_pa: self.max_pressure_pa,
            });
        }
        Ok(())
    }
}

/// Index of the layer holding geopotential height `h_m` (m'): the last whose
/// base is at or below it; heights below 0 use the first layer.
fn layer_index_for_height(h_m: f64) -> usize {
    LAYER_BASES_M
        .iter()
        .rposition(|&base_m| h_m >= base_m)
        .unwrap_or(0)
}

/// Height above the landing site from static pressure: `Z(p) - Z(p_ground)`,
/// geometric pressure altitudes of US76, m.
#[derive(Debug, Clone, PartialEq)]
pub struct BaroAltimeter {
    atmosphere: Us76,
    ground_altitude_m: f64,
}

impl BaroAltimeter {
    /// An altimeter referenced to the static pressure at the landing site (QFE), Pa.
    pub fn new(ground_pressure_pa: f64) -> Result<Self, BaroError> {
        let atmosphere = Us76::new();
        let ground_altitude_m = atmosphere.geometric_altitude_m(ground_pressure_pa)?;
        Ok(Self {
            atmosphere,
            ground_altitude_m,
        })
    }

    /// Geometric pressure altitude of the landing site, m.
    pub fn ground_altitude_m(&self) -> f64 {
        self.ground_altitude_m
    }

    /// Density in kg/m^3 of standard air at static pressure `pressure_pa` (Pa).
    pub fn density_at_pressure_kgpm3(&self, pressure_pa: f64) -> Result<f64, BaroError> {
        self.atmosphere.density_at_pressure_kgpm3(pressure_pa)
    }

    /// Height above the landing site in m of a static pressure in Pa.
    pub fn height_above_ground_m(&self, pressure_pa: f64) -> Result<f64, BaroError> {
        Ok(self.atmosphere.geometric_altitude_m(pressure_pa)? - self.ground_altitude_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// US76 Table I at geometric altitudes (m; pressure in Pa as printed, 5 digits).
    const GEOMETRIC_TABLE: [(f64, f64); 10] = [
        (-5_000.0, 1.7776e5),
        (0.0, 1.01325e5),
        (1_000.0, 8.9876e4),
        (5_000.0, 5.4048e4),
        (10_000.0, 2.6500e4),
        (20_000.0, 5.5293e3),
        (30_000.0, 1.1970e3),
        (50_000.0, 7.9779e1),
        (60_000.0, 2.1958e1),
        (75_000.0, 2.3881e0),
    ];

    /// US76 at geopotential heights (m'; pressure in Pa): 1 km' and the layer
    /// bases of Table 4.
    const GEOPOTENTIAL_TABLE: [(f64, f64); 8] = [
        (0.0, 101_325.0),
        (1_000.0, 89_874.6),
        (11_000.0, 22_632.06),
        (20_000.0, 5_474.889),
        (32_000.0, 868.0187),
        (47_000.0, 110.9063),
        (51_000.0, 66.938_87),
        (71_000.0, 3.956_420),
    ];

    fn relative_error(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn forward_law_matches_the_geometric_table() {
        let atmosphere = Us76::new();
        for (z_m, p_pa) in GEOMETRIC_TABLE {
            let got = atmosphere.pressure_pa(z_m).unwrap();
            // Half a unit of the fifth printed digit.
            assert!(
                relative_error(got, p_pa) < 6e-5,
                "{z_m} m: {got} Pa vs {p_pa}"
            );
        }
    }

    #[test]
    fn inverse_matches_the_geometric_table() {
        let atmosphere = Us76::new();
        for (z_m, p_pa) in GEOMETRIC_TABLE {
            let got_m = atmosphere.geometric_altitude_m(p_pa).unwrap();
            // 6e-5 relative pressure is at most 0.6 scale-height parts in 1e4: < 1 m
            // below 20 km, a few m above.
            let tolerance_m = 1.0 + 1e-4 * z_m.abs();
            assert!(
                (got_m - z_m).abs() < tolerance_m,
                "{p_pa} Pa: {got_m} m vs {z_m}"
            );
        }
    }

    #[test]
    fn inverse_matches_the_geopotential_table() {
        let atmosphere = Us76::new();
        for (h_m, p_pa) in GEOPOTENTIAL_TABLE {
            let got_m = atmosphere.geopotential_altitude_m(p_pa).unwrap();
            assert!((got_m - h_m).abs() < 0.05, "{p_pa} Pa: {got_m} m' vs {h_m}");
            let z_m = geometric_from_geopotential_m(h_m);
            let forward_pa = atmosphere.pressure_pa(z_m).unwrap();
            assert!(
                relative_error(forward_pa, p_pa) < 1e-6,
                "{h_m} m': {forward_pa}"
            );
        }
    }

    #[test]
    fn round_trip_with_the_forward_law_over_the_whole_range() {
        let atmosphere = Us76::new();
        let mut z_m = MIN_ALTITUDE_M;
        while z_m <= MAX_ALTITUDE_M {
            let p_pa = atmosphere.pressure_pa(z_m).unwrap();
            let back_m = atmosphere.geometric_altitude_m(p_pa).unwrap();
            assert!(
                (back_m - z_m).abs() < 1e-6,
                "{z_m} m -> {p_pa} Pa -> {back_m} m"
            );
            z_m += 250.0;
        }
    }

    #[test]
    fn geopotential_and_geometric_are_inverse() {
        for z_m in [-5_000.0, 0.0, 11_019.1, 86_000.0] {
            let back = geometric_from_geopotential_m(geopotential_from_geometric_m(z_m));
            assert!((back - z_m).abs() < 1e-8);
        }
        assert!((geometric_from_geopotential_m(84_852.0) - 86_000.0).abs() < 0.5);
    }

    #[test]
    fn bad_pressures_are_errors_not_extrapolations() {
        let atmosphere = Us76::new();
        for p_pa in [f64::NAN, f64::INFINITY, 0.0, -5.0] {
            assert!(matches!(
                atmosphere.geometric_altitude_m(p_pa),
                Err(BaroError::InvalidPressure { .. })
            ));
        }
        let (min_pa, max_pa) = atmosphere.pressure_range_pa();
        assert!(matches!(
            atmosphere.geometric_altitude_m(min_pa * 0.9),
            Err(BaroError::PressureOutOfRange { .. })
        ));
        assert!(matches!(
            atmosphere.geometric_altitude_m(max_pa * 1.1),
            Err(BaroError::PressureOutOfRange { .. })
        ));
        assert!(atmosphere.pressure_pa(f64::NAN).is_err());
        assert!(atmosphere.pressure_pa(90_000.0).is_err());
    }

    #[test]
    fn density_matches_the_us76_table() {
        // US76 Table I: 1.2250 kg/m^3 at 0 m, 0.088 910 kg/m^3 at 20 km geometric.
        let atmosphere = Us76::new();
        let rho0 = atmosphere.density_at_pressure_kgpm3(101_325.0).unwrap();
        assert!(relative_error(rho0, 1.2250) < 1e-4, "{rho0}");
        let p20 = atmosphere.pressure_pa(20_000.0).unwrap();
        let rho20 = atmosphere.density_at_pressure_kgpm3(p20).unwrap();
        assert!(relative_error(rho20, 0.088_910) < 1e-4, "{rho20}");
    }

    #[test]
    fn height_above_ground_subtracts_the_site_altitude() {
        let atmosphere = Us76::new();
        let ground_pa = atmosphere.pressure_pa(1_200.0).unwrap();
        let altimeter = BaroAltimeter::new(ground_pa).unwrap();
        assert!((altimeter.ground_altitude_m() - 1_200.0).abs() < 1e-6);
        let p_pa = atmosphere.pressure_pa(1_700.0).unwrap();
        let h_m = altimeter.height_above_ground_m(p_pa).unwrap();
        assert!((h_m - 500.0).abs() < 1e-6, "{h_m}");
        assert!(BaroAltimeter::new(f64::NAN).is_err());
    }
}
