//! The energy-based flare: when to start it and which descent rate to track.
//!
//! The rotor stores `E = I w^2 / 2`; a flare spends it on thrust above the
//! weight. Over the flare the vehicle follows the constant-deceleration
//! profile `v_ref(h) = sqrt(v_td^2 + 2 a h)` from its descent rate down to the
//! touchdown target `v_td` at the ground. The design deceleration scales with
//! the rotor energy the flare may spend, from the rotor speed `w` down to the
//! underspeed limit `w_min`:
//!
//! `a(w) = a_ref (w^2 - w_min^2) / (w_ref^2 - w_min^2)`, within
//! `[a_ref / 4, 1.5 a_ref]`, with `w_ref` the pre-flare set point at sea level
//! (a slow rotor flares earlier and softer; without a tachometer `a_ref`).
//!
//! Braking height `h_b(v) = (v^2 - v_td^2) / (2 a)`: the flare-aware time to
//! impact is the time left before the vehicle reaches it,
//! `t = (h - h_b(v)) / v`, and the flare starts when `t` falls below
//! `flare_time_to_impact_s` (the time from the decision to the thrust rise:
//! one frame, the servo and the rotor's thrust response).
//!
//! In the flare the commanded deceleration is the one that brings the
//! present descent rate `v` down to the touchdown target at the aim height
//! from the present height `h`: `a_c = (v^2 - v_td^2) / (2 (h - h_aim))`
//! ([`required_deceleration_mps2`], guidance to go: a flare that falls behind
//! asks for more, one ahead for less, and the trigger's lead time is spent
//! braking gently instead of waiting for a fixed profile), the thrust
//! `T = m (g + a_c)` with the nominal mass, and the collective the one that
//! gives `T` at the measured rotor speed (`T ~ k w^2 theta`,
//! [`crate::rotor_map`]); inside `[governor_min, actuator max]`, then capped
//! by the underspeed guard of [`crate::control`]. Without a rotor speed: the
//! flare collective.
//!
//! Before the flare the rotor is spun up: [`PREFLARE_LEAD_S`] before the
//! braking height of the design deceleration (flare-aware time to impact,
//! about 35 m on the baseline), the collective goes back to the hold
//! collective (the scenario's `collective_deg`, the rotor's fastest spin-up:
//! -4.5 deg on the baseline, where the steady map gives 1650 rpm at sea level,
//! [`PREFLARE_SPEED_FACTOR`] times the set point), open loop, because on that
//! branch the rotor speed's fast response to collective has the other sign
//! and a governor would fight it. In those 3 s the baseline rotor goes from
//! 1100 to about 1400 rpm, 1.6 times the energy. The spin-up is short on
//! purpose: at -4.5 deg the tip-path plane flaps into the relative wind and,
//! through the flap spring, a tilt of the vehicle doubles in about a second
//! (docs/fsw.md). The flare never starts above [`FLARE_MAX_HEIGHT_M`].

/// Design deceleration of the flare without a rotor speed, and the scale of
/// [`FLARE_DECELERATION_RANGE`], m/s^2.
pub const FLARE_DECELERATION_MPS2: f64 = 12.0;
/// Collective at which the blades near stall, for the thrust capacity, deg.
pub const FLARE_MAX_COLLECTIVE_DEG: f64 = 12.0;
/// Fraction of the thrust-limited deceleration the flare plans for (the
/// rest is margin for the rotor slowing during the flare and for tracking).
pub const FLARE_CAPACITY_FRACTION: f64 = 0.5;
/// Descent rate the flare profile reaches at the ground, m/s.
pub const FLARE_TOUCHDOWN_SPEED_MPS: f64 = 1.0;
/// The flare aims to reach its touchdown speed this high above the estimated
/// ground, m: margin for the altimeter's slant range (a 15 deg tilt reads
/// 3.5 % long) and the estimate's lag.
pub const FLARE_AIM_HEIGHT_M: f64 = 0.3;
/// The height to go in the required deceleration is at least this, m (the
/// demand stays finite at the aim height; the collective saturates there).
pub const FLARE_MIN_GO_HEIGHT_M: f64 = 0.1;
/// The commanded thrust may fall to this fraction below the weight
/// (`a_c >= -0.5 g`) when the vehicle is already slower than its target: a
/// rotor whose thrust the model underestimates then eases off and keeps its
/// energy.
pub const FLARE_MIN_THRUST_FRACTION: f64 = 0.5;
/// The flare never starts above this estimated height, m.
pub const FLARE_MAX_HEIGHT_M: f64 = 80.0;
/// The pre-flare spin-up starts this long before the braking height of the
/// design deceleration (flare-aware time to impact), s.
pub const PREFLARE_LEAD_S: f64 = 4.0;
/// The pre-flare spin-up stops for good when the vehicle's roll-pitch rate
/// exceeds this, rad/s (12 deg/s: a tilt diverging; the governed
/// rotor flaps back and damps it).
pub const PREFLARE_MAX_BODY_RATE_RADPS: f64 = 12.0 * std::f64::consts::PI / 180.0;
/// The pre-flare spin-up stops for good when the roll-pitch tilt the gyro
/// integrates since it began exceeds this, rad (5 deg: the slow divergence
/// that stays under the rate limit; the governed rotor flaps back).
pub const PREFLARE_MAX_TILT_CHANGE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Rotor speed the pre-flare spin-up aims at, as a factor on the set point:
/// the reference speed `w_ref` of the flare's design deceleration.
pub const PREFLARE_SPEED_FACTOR: f64 = 1.5;
/// Bounds of the design deceleration over [`FLARE_DECELERATION_MPS2`]: the
/// flare's energy is least at about 2 g (the induced power grows as
/// `T^1.5` while the flare's duration falls as `1 / a`), so a fast rotor
/// plans up to 1.4 x 12 m/s^2.
pub const FLARE_DECELERATION_RANGE: (f64, f64) = (0.5, 1.0);

use crate::baro::G0_MPS2;
use crate::rotor_map;

/// The flare's profile for one rotor (speeds in rad/s at sea-level density).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlareProfile {
    /// Reference rotor speed of [`FLARE_DECELERATION_MPS2`] (pre-flare set point), rad/s.
    pub reference_speed_radps: f64,
    /// Underspeed limit, rad/s.
    pub min_speed_radps: f64,
}

impl FlareProfile {
    /// Design deceleration for the rotor speed `w` (None: unknown), m/s^2:
    /// [`FLARE_CAPACITY_FRACTION`] of what the stall-limited thrust at `w`
    /// allows, `k w^2 theta_max / m_0 - g`, within [`FLARE_DECELERATION_RANGE`]
    /// times [`FLARE_DECELERATION_MPS2`] (the value without a rotor speed).
    pub fn deceleration_mps2(&self, rotor_speed_radps: Option<f64>) -> f64 {
        let Some(w) = rotor_speed_radps.filter(|w| w.is_finite()) else {
            return FLARE_DECELERATION_MPS2;
        };
        let thrust_n = rotor_map::FLARE_THRUST_N_PER_DEG_RADPS2 * w * w * FLARE_MAX_COLLECTIVE_DEG;
        let capacity_mps2 = thrust_n / rotor_map::NOMINAL_MASS_KG - G0_MPS2;
        let (lo, hi) = FLARE_DECELERATION_RANGE;
        (FLARE_CAPACITY_FRACTION * capacity_mps2)
            .clamp(lo * FLARE_DECELERATION_MPS2, hi * FLARE_DECELERATION_MPS2)
    }
}

/// Height needed to brake from `descent_mps` to the touchdown target at `decel_mps2`, m.
pub fn braking_height_m(descent_mps: f64, decel_mps2: f64) -> f64 {
    let v_td = FLARE_TOUCHDOWN_SPEED_MPS;
    ((descent_mps * descent_mps - v_td * v_td) / (2.0 * decel_mps2)).max(0.0)
}

/// The profile's descent rate at height `height_m`, m/s.
pub fn reference_descent_mps(height_m: f64, decel_mps2: f64) -> f64 {
    let v_td = FLARE_TOUCHDOWN_SPEED_MPS;
    (v_td * v_td + 2.0 * decel_mps2 * height_m.max(0.0)).sqrt()
}

/// The deceleration that brings `descent_mps` down to the touchdown target
/// at [`FLARE_AIM_HEIGHT_M`] from `height_m`, m/s^2 (negative when the
/// vehicle already descends slower than the target).
pub fn required_deceleration_mps2(height_m: f64, descent_mps: f64) -> f64 {
    let v_td = FLARE_TOUCHDOWN_SPEED_MPS;
    let to_go_m = (height_m - FLARE_AIM_HEIGHT_M).max(FLARE_MIN_GO_HEIGHT_M);
    (descent_mps * descent_mps.abs() - v_td * v_td) / (2.0 * to_go_m)
}

/// Flare-aware time to impact: the time before the vehicle at `height_m`
/// descending at `descent_mps` reaches its braking height, s; `None` when it
/// does not descend faster than the touchdown target.
pub fn time_to_flare_s(height_m: f64, descent_mps: f64, decel_mps2: f64) -> Option<f64> {
    (descent_mps > FLARE_TOUCHDOWN_SPEED_MPS)
        .then(|| (height_m - braking_height_m(descent_mps, decel_mps2)) / descent_mps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_profile_brakes_at_constant_deceleration_to_the_target() {
        let a = 10.0;
        let v0 = 11.0;
        let h_b = braking_height_m(v0, a);
        assert!((h_b - (121.0 - 1.0) / 20.0).abs() < 1e-12);
        // v_ref(h_b) = v0 and v_ref(0) = v_td.
        assert!((reference_descent_mps(h_b, a) - v0).abs() < 1e-12);
        assert!((reference_descent_mps(0.0, a) - FLARE_TOUCHDOWN_SPEED_MPS).abs() < 1e-12);
        // Along the profile v dv/dh = a: central difference.
        let (h, dh) = (3.0, 1e-4);
        let v = reference_descent_mps(h, a);
        let dv = reference_descent_mps(h + dh, a) - reference_descent_mps(h - dh, a);
        assert!((v * dv / (2.0 * dh) - a).abs() < 1e-6);
        // One second before the braking height at 11 m/s.
        let t = time_to_flare_s(h_b + 11.0, 11.0, a).unwrap();
        assert!((t - 1.0).abs() < 1e-12);
        assert_eq!(time_to_flare_s(5.0, 0.5, a), None);
        // On the profile (shifted up by the aim height) the required
        // deceleration is the profile's.
        let h = 4.0;
        let v = reference_descent_mps(h, a);
        let need = required_deceleration_mps2(h + FLARE_AIM_HEIGHT_M, v);
        assert!((need - a).abs() < 1e-9, "{need}");
        // Faster asks for more, slower for less, climbing for a negative one.
        assert!(required_deceleration_mps2(h, v + 1.0) > need);
        assert!(required_deceleration_mps2(h, v - 1.0) < need);
        assert!(required_deceleration_mps2(h, -1.0) < 0.0);
        // Finite at and below the aim height.
        assert!(required_deceleration_mps2(0.0, 5.0).is_finite());
    }

    #[test]
    fn deceleration_follows_the_stall_limited_thrust() {
        let p = FlareProfile {
            reference_speed_radps: 150.0,
            min_speed_radps: 60.0,
        };
        assert_eq!(p.deceleration_mps2(None), FLARE_DECELERATION_MPS2);
        // 110 rad/s: k w^2 theta_max = 0.0045 * 12100 * 12 = 653 N on 23.95 kg.
        let w: f64 = 110.0;
        let thrust = rotor_map::FLARE_THRUST_N_PER_DEG_RADPS2 * w * w * FLARE_MAX_COLLECTIVE_DEG;
        let expect = FLARE_CAPACITY_FRACTION * (thrust / rotor_map::NOMINAL_MASS_KG - G0_MPS2);
        assert!((p.deceleration_mps2(Some(w)) - expect).abs() < 1e-12);
        assert!(expect > 0.5 * FLARE_DECELERATION_MPS2 && expect < FLARE_DECELERATION_MPS2);
        // A slower rotor plans a softer flare, down to the floor; a fast one up to the cap.
        assert!(p.deceleration_mps2(Some(100.0)) < p.deceleration_mps2(Some(110.0)));
        let (lo, hi) = FLARE_DECELERATION_RANGE;
        assert_eq!(p.deceleration_mps2(Some(0.0)), lo * FLARE_DECELERATION_MPS2);
        assert_eq!(
            p.deceleration_mps2(Some(500.0)),
            hi * FLARE_DECELERATION_MPS2
        );
    }
}
