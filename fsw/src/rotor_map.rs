//! The FSW's own table of its rotor's steady autorotation: the collective
//! pitch at which the rotor settles at each rotor speed while its thrust
//! carries the vehicle's weight (the reference vehicle: 3 blades, R = 1 m,
//! chord 0.17 m, NACA 0012, untwisted, 23.95 kg), at sea-level density.
//!
//! The numbers were made once, offline, with the plant's steady rotor model
//! (`sim rotor-loads`, uniform inflow): for each collective the descent speed
//! `V` and rotor speed `w` at which the rotor torque is zero and its thrust
//! equals the weight less the body drag. They are the FSW's knowledge of its
//! rotor, as a table in a real flight computer; nothing is read from the
//! plant at run time (docs/fsw.md gives the whole table with `V`).
//!
//! Scaling: at a fixed collective the steady state has a fixed thrust
//! coefficient and inflow ratio, so `w` and `V` both scale as
//! `sqrt(W / rho)`. A rotor speed `w` at density `rho` is the sea-level
//! speed `w sqrt(rho / rho_0)` of the table ([`sea_level_speed_radps`]).
//!
//! Branches: above about -3.2 deg the rotor speed falls as the collective
//! rises both at a fixed descent speed (the fast response) and at a fixed
//! thrust (the settled one); below it the fast response has the other sign
//! (the governor then sees a non-minimum-phase plant and limit-cycles), and
//! from about 0 deg there is no steady autorotation (the blades stall and
//! the rotor stops). The table spans the usable branch only.

use std::f64::consts::PI;

/// Nominal all-up mass of the vehicle the table is for, kg (payload 20 kg,
/// three 0.4 kg blades, 2.75 kg hub).
pub const NOMINAL_MASS_KG: f64 = 23.95;

/// Flare thrust per degree of collective per (rad/s)^2 of rotor speed at sea
/// level, N: `T ~ k w^2 theta` for 4..12 deg at 5..10 m/s of descent (from
/// the steady rotor model: 814 N at 8 deg, 1430 rpm, 10 m/s; 432 N at 8.4 deg,
/// 1007 rpm, 6.6 m/s; within 10 % over that range).
pub const FLARE_THRUST_N_PER_DEG_RADPS2: f64 = 0.0045;

/// The collective that gives `thrust_n` at `rotor_speed_radps` and density
/// `density_kgpm3` in the flare ([`FLARE_THRUST_N_PER_DEG_RADPS2`]), rad.
pub fn flare_collective_for_thrust_rad(
    thrust_n: f64,
    rotor_speed_radps: f64,
    density_kgpm3: f64,
) -> f64 {
    let k = FLARE_THRUST_N_PER_DEG_RADPS2 * density_kgpm3 / SEA_LEVEL_DENSITY_KGPM3;
    (thrust_n / (k * rotor_speed_radps * rotor_speed_radps)).to_radians()
}

/// The flare thrust model's thrust at `collective_rad` and `rotor_speed_radps`
/// at density `density_kgpm3` (the inverse of
/// [`flare_collective_for_thrust_rad`]), N.
pub fn flare_thrust_n(collective_rad: f64, rotor_speed_radps: f64, density_kgpm3: f64) -> f64 {
    let k = FLARE_THRUST_N_PER_DEG_RADPS2 * density_kgpm3 / SEA_LEVEL_DENSITY_KGPM3;
    k * rotor_speed_radps * rotor_speed_radps * collective_rad.to_degrees()
}

/// Sea-level standard density of the table, kg/m^3 (US76).
pub const SEA_LEVEL_DENSITY_KGPM3: f64 = 1.225;

/// `(collective deg, rotor speed rpm)` at sea level, thrust = weight, zero
/// torque; collective rising, speed falling.
const STEADY_AUTOROTATION_DEG_RPM: [(f64, f64); 9] = [
    (-5.0, 1699.0),
    (-4.0, 1593.0),
    (-3.5, 1530.0),
    (-3.0, 1461.0),
    (-2.5, 1389.0),
    (-2.0, 1310.0),
    (-1.5, 1230.0),
    (-1.0, 1149.0),
    (-0.5, 1071.0),
];

fn rpm_to_radps(rpm: f64) -> f64 {
    rpm * PI / 30.0
}

/// The sea-level rotor speed equivalent to `speed_radps` at `density_kgpm3`
/// (same collective, same weight), rad/s.
pub fn sea_level_speed_radps(speed_radps: f64, density_kgpm3: f64) -> f64 {
    speed_radps * (density_kgpm3 / SEA_LEVEL_DENSITY_KGPM3).sqrt()
}

/// The density factor `sqrt(rho_0 / rho)` by which steady rotor speeds and
/// descent speeds at `density_kgpm3` exceed those at sea level.
pub fn density_speed_factor(density_kgpm3: f64) -> f64 {
    (SEA_LEVEL_DENSITY_KGPM3 / density_kgpm3).sqrt()
}

/// Index `i` of the table segment `[i, i + 1]` holding `x` on the axis `key`
/// (clamped to the end segments: linear extrapolation outside).
fn segment(x: f64, key: impl Fn(usize) -> f64, rising: bool) -> usize {
    let n = STEADY_AUTOROTATION_DEG_RPM.len();
    (0..n - 2)
        .find(|&i| {
            if rising {
                x < key(i + 1)
            } else {
                x > key(i + 1)
            }
        })
        .unwrap_or(n - 2)
}

/// The steady-autorotation collective for a sea-level rotor speed, rad
/// (linear in the table, extrapolated linearly past its ends).
pub fn collective_for_sea_level_speed_rad(speed_radps: f64) -> f64 {
    let t = &STEADY_AUTOROTATION_DEG_RPM;
    let rpm = speed_radps * 30.0 / PI;
    let i = segment(rpm, |i| t[i].1, false);
    let (c0, w0) = t[i];
    let (c1, w1) = t[i + 1];
    (c0 + (rpm - w0) * (c1 - c0) / (w1 - w0)).to_radians()
}

/// Slope `dw/dtheta` of the sea-level steady map at collective
/// `collective_rad`, rad/s per rad (negative on the whole table).
pub fn speed_slope_radps_per_rad(collective_rad: f64) -> f64 {
    let t = &STEADY_AUTOROTATION_DEG_RPM;
    let deg = collective_rad.to_degrees();
    let i = segment(deg, |i| t[i].0, true);
    let (c0, w0) = t[i];
    let (c1, w1) = t[i + 1];
    rpm_to_radps(w1 - w0) / (c1 - c0).to_radians()
}

/// Sea-level steady rotor speed at collective `collective_rad`, rad/s.
pub fn sea_level_speed_for_collective_radps(collective_rad: f64) -> f64 {
    let t = &STEADY_AUTOROTATION_DEG_RPM;
    let deg = collective_rad.to_degrees();
    let i = segment(deg, |i| t[i].0, true);
    let (c0, w0) = t[i];
    let (c1, w1) = t[i + 1];
    rpm_to_radps(w0 + (deg - c0) * (w1 - w0) / (c1 - c0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_monotonic_and_inverts_itself() {
        let t = &STEADY_AUTOROTATION_DEG_RPM;
        assert!(t.windows(2).all(|p| p[1].0 > p[0].0 && p[1].1 < p[0].1));
        for &(deg, rpm) in t {
            let c = collective_for_sea_level_speed_rad(rpm_to_radps(rpm));
            assert!((c.to_degrees() - deg).abs() < 1e-9, "{deg} {rpm}");
            let w = sea_level_speed_for_collective_radps(deg.to_radians());
            assert!((w - rpm_to_radps(rpm)).abs() < 1e-9);
        }
        // Between nodes: linear.
        let mid = collective_for_sea_level_speed_rad(rpm_to_radps(1189.5)).to_degrees();
        assert!((mid + 1.25).abs() < 1e-9, "{mid}");
    }

    #[test]
    fn slope_is_negative_and_steepest_near_the_stall_side() {
        let s_low = speed_slope_radps_per_rad((-4.5f64).to_radians());
        let s_high = speed_slope_radps_per_rad((-0.7f64).to_radians());
        assert!(s_low < 0.0 && s_high < 0.0);
        assert!(s_high < s_low, "{s_high} {s_low}");
        // 1149 -> 1071 rpm over 0.5 deg.
        let expect = rpm_to_radps(-78.0) / 0.5f64.to_radians();
        assert!((s_high - expect).abs() < 1e-9);
    }

    #[test]
    fn density_scaling_is_the_square_root_law() {
        let w = 100.0;
        let rho = SEA_LEVEL_DENSITY_KGPM3 / 4.0;
        assert!((sea_level_speed_radps(w, rho) - 50.0).abs() < 1e-12);
        assert!((density_speed_factor(rho) - 2.0).abs() < 1e-12);
    }
}
