//! Annular blade-element momentum theory per element, solved in the windmill-brake state as
//! wind-turbine codes do: Ning (2014), "A simple solution method for the blade element momentum
//! equations with guaranteed convergence", one residual in the inflow angle phi with a
//! bracketed (Brent) root solve.
//!
//! Mapping onto our signs: the air comes up through the descending disc, so the wind-turbine
//! "wind speed" is our upflow without induction `V = U_p0` and the rotor speed term is our
//! `U_t0`; with `U_p = (1 - a) V`, `U_t = (1 + a') U_t0` the wind-turbine inflow angle is our
//! `phi = atan2(U_p, U_t)`, and the wind-turbine normal/tangential coefficients
//! `cn = cl cos phi + cd sin phi`, `ct = cl sin phi - cd cos phi` are exactly our thrust
//! (`fn`, along z_r) and rotor-driving (`ft`, along e_t) directions. Only the angle of attack
//! differs in sign convention (ours: `alpha = theta + phi`).
//!
//! Residual (general-sign form of Ning's, as in CCBlade): `R(phi) = sin phi / (V (1 - a))
//! - cos phi / (U_t0 (1 + a'))`, with `k = sigma' cn / (4 F sin^2 phi)` (sign flipped for
//! phi < 0), `a = k / (1 + k)` for `k <= 2/3` (momentum region; covers the propeller-brake
//! branch for phi < 0), Buhl's empirical correction above (a > 0.4),
//! `k' = sigma' ct / (4 F sin phi cos phi)`, `a' = k' / (1 - k')`. Prandtl's F enters the
//! momentum equations only; the loads are `0.5 rho c W^2 (cn, ct)` with
//! `W^2 = U_p^2 + U_t^2`. The Reynolds number uses the speed without induction (as CCBlade).
//!
//! Cases outside the windmill formulation, handled without NaN:
//! - `V <= 0` (hover or climb at this element): annular momentum in the normal working state,
//!   `N_b fn(w) = 4 pi r rho F w |V_c + w|` solved for the axial induced velocity w with
//!   `V_c = -V >= 0` and no swirl (a' = 0), by a bracketed Brent solve;
//! - `U_t0 = 0` with `V > 0` (rotor stopped, no in-plane flow): phi = +-90 deg, axial momentum
//!   only (a from k at phi = 90 deg), a' = 0;
//! - `U_t0 = V = 0`, or `r = 0` (no annulus), or `F = 0` (tip node with tip loss): no induction
//!   (and zero loads for F = 0, where Prandtl's circulation vanishes).
//!
//! In forward flight the same solve is applied per element and azimuth with the local
//! `U_p0`, `U_t0`; the skewed wake is ignored.
//!
//! Warm start ([`BemWarmStart`], carried between evaluations by the caller): in the windmill
//! state each element starts from its last converged phi and the residual's slope there, and
//! takes safeguarded secant steps (a step leaving the sign-change bracket, once one is known,
//! or the first quadrant, is replaced by a bisection). It accepts a point once the next step
//! would be below the cold solve's tolerance, so both agree to about 1e-12 rad. A guess
//! outside the quadrant the cold solve searches first, or no convergence within
//! [`WARM_MAX_EVALUATIONS`], falls back to the cold bracket scan, so the warm solve succeeds
//! wherever the cold one does. Where the residual has several roots in that quadrant, the
//! warm solve follows the root it started near, while the cold one takes the first its scan
//! brackets: on the baseline descent with BEM, tip loss and a rigid hub (320 element solves
//! per stage), 184 solves found another root, close by (phi 0.5415 against 0.5315 rad on a
//! residual nearly flat there); thrust differed by more than 0.1 % in 23 of 6153 telemetry
//! rows (at most 1.1 %, t = 4.15 s), and the touchdown state by 2e-13 relative.

use super::super::RotorError;
use super::super::bet::{AirConstants, ElementSolution, element_loads};
use super::super::fast_math::{fast_atan2, wrap_pi};
use super::super::roots::{Bracket, brent};
use super::super::tip_loss::{prandtl_loss_factor, prandtl_loss_factor_sin};
use crate::aero::SectionModel;
use std::f64::consts::{FRAC_PI_2, PI};

/// Geometry and loss settings of one BEM element.
#[derive(Clone, Copy, Debug)]
pub struct BemElement<'a> {
    /// Airfoil at this element.
    pub section: &'a dyn SectionModel,
    /// Radius, m.
    pub r_m: f64,
    /// Azimuth, rad (for error reports only).
    pub psi_rad: f64,
    /// Chord, m.
    pub chord_m: f64,
    /// Pitch theta (collective + twist), rad.
    pub theta_rad: f64,
    /// Number of blades.
    pub blades: u32,
    /// Tip radius, m.
    pub radius_m: f64,
    /// Root cut-out, m.
    pub root_cutout_m: f64,
    /// Whether Prandtl tip/root losses enter the momentum equations.
    pub tip_loss: bool,
}

/// Residual evaluations allowed per element.
const MAX_EVALUATIONS: u32 = 200;
/// Offset of the quadrant ends from 0 and pi, rad (as CCBlade).
const PHI_EPSILON_RAD: f64 = 1e-6;
/// Subintervals per quadrant when searching the first bracket.
const BRACKET_SUBDIVISIONS: usize = 8;

/// Residual evaluations a warm-started solve may spend before falling back to the cold scan.
pub const WARM_MAX_EVALUATIONS: u32 = 10;
/// Tolerance on phi of both solves, rad: the cold solve's Brent bracket narrows to it (plus
/// 4 ulp), and the warm solve stops when its next step would be shorter.
const PHI_TOLERANCE_RAD: f64 = 1e-12;
/// Step of the probe that estimates the residual's slope when none is remembered, rad.
const SLOPE_PROBE_RAD: f64 = 1e-6;

/// Warm-start memory of one element: its last converged phi, the inductions there and the
/// residual's slope there. The next solve starts from the phi those inductions give with the
/// new velocities, `atan2((1 - a) U_p0, (1 + a') U_t0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BemElementWarmStart {
    /// Last converged inflow angle, rad (NaN: none yet).
    pub phi_rad: f64,
    /// Axial induction factor a at `phi_rad`.
    pub axial_induction: f64,
    /// Tangential induction factor a' at `phi_rad`.
    pub tangential_induction: f64,
    /// Secant estimate of d(residual)/d(phi) at `phi_rad`, s/(m rad) (0: unknown).
    pub slope_spmprad: f64,
}

impl Default for BemElementWarmStart {
    fn default() -> Self {
        Self {
            phi_rad: f64::NAN,
            axial_induction: 0.0,
            tangential_induction: 0.0,
            slope_spmprad: 0.0,
        }
    }
}

impl BemElementWarmStart {
    fn converged(state: &ElementSolution, slope_spmprad: f64) -> Self {
        Self {
            phi_rad: state.phi_rad,
            axial_induction: state.axial_induction,
            tangential_induction: state.tangential_induction,
            slope_spmprad,
        }
    }

    /// The starting phi for velocities `vy = U_t0`, `vx = U_p0` (NaN: none).
    fn guess_rad(&self, vy: f64, vx: f64) -> f64 {
        let predicted = fast_atan2(
            (1.0 - self.axial_induction) * vx,
            (1.0 + self.tangential_induction) * vy,
        );
        if self.phi_rad.is_nan() || predicted.is_nan() {
            self.phi_rad
        } else {
            predicted
        }
    }
}

/// Warm-start memory of a BEM rotor: one entry per element solve of an evaluation, in the
/// order the rotor solves them (azimuth-major). Owned by the caller, like the uniform
/// inflow's state; an empty one gives the cold solve.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BemWarmStart {
    elements: Vec<BemElementWarmStart>,
}

impl BemWarmStart {
    /// The memory of element solve `index` (created empty if new).
    pub fn element(&mut self, index: usize) -> &mut BemElementWarmStart {
        if index >= self.elements.len() {
            self.elements
                .resize(index + 1, BemElementWarmStart::default());
        }
        &mut self.elements[index]
    }
}

/// Solves one element cold; returns the element solution and the number of residual
/// evaluations.
pub fn solve_bem_element(
    el: &BemElement<'_>,
    air: &AirConstants,
    ut0_mps: f64,
    up0_mps: f64,
) -> Result<(ElementSolution, u32), RotorError> {
    solve_bem_element_warm(
        el,
        air,
        ut0_mps,
        up0_mps,
        &mut BemElementWarmStart::default(),
    )
}

/// Solves one element, in the windmill state from `warm` (see the module notes), and stores
/// the converged phi there; returns the element solution and the number of residual
/// evaluations.
pub fn solve_bem_element_warm(
    el: &BemElement<'_>,
    air: &AirConstants,
    ut0_mps: f64,
    up0_mps: f64,
    warm: &mut BemElementWarmStart,
) -> Result<(ElementSolution, u32), RotorError> {
    if loss_vanishes(el) {
        let mut s = element_loads(el.section, air, el.chord_m, el.theta_rad, ut0_mps, up0_mps);
        s.fn_npm = 0.0;
        s.ft_npm = 0.0;
        s.loss_factor = 0.0;
        return Ok((s, 0));
    }
    if el.r_m <= 0.0 || (ut0_mps == 0.0 && up0_mps == 0.0) {
        return Ok((
            element_loads(el.section, air, el.chord_m, el.theta_rad, ut0_mps, up0_mps),
            0,
        ));
    }
    if up0_mps <= 0.0 {
        return solve_propeller_side(el, air, ut0_mps, up0_mps);
    }
    if ut0_mps == 0.0 {
        return Ok((stopped_rotor(el, air, up0_mps), 1));
    }
    solve_windmill_side(el, air, ut0_mps, up0_mps, warm, PHI_TOLERANCE_RAD)
}

/// `element_loss(el, pi/2) == 0`: Prandtl's factor vanishes at every phi (the tip node, or the
/// root node with a root factor). Without the transcendental functions away from those nodes:
/// F(pi/2) = 0 needs `exp(-f)` to round to 1 (f < 1.2e-16), which only happens within 1e-12 of
/// the tip or of the root cut-out (relative).
fn loss_vanishes(el: &BemElement<'_>) -> bool {
    let near_tip = el.r_m >= el.radius_m * (1.0 - 1e-12);
    let near_root = el.root_cutout_m > 0.0 && el.r_m <= el.root_cutout_m * (1.0 + 1e-12);
    el.tip_loss && (near_tip || near_root) && element_loss(el, FRAC_PI_2) == 0.0
}

fn element_loss(el: &BemElement<'_>, phi_rad: f64) -> f64 {
    if el.tip_loss {
        prandtl_loss_factor(el.blades, el.radius_m, el.root_cutout_m, el.r_m, phi_rad)
    } else {
        1.0
    }
}

fn local_solidity(el: &BemElement<'_>) -> f64 {
    f64::from(el.blades) * el.chord_m / (2.0 * PI * el.r_m)
}

/// Axial induction from k (after the sign flip), momentum region or Buhl's correction.
fn axial_induction(k: f64, loss: f64) -> f64 {
    if k <= 2.0 / 3.0 {
        k / (1.0 + k)
    } else {
        let g1 = 2.0 * loss * k - (10.0 / 9.0 - loss);
        let g2 = (2.0 * loss * k - loss * (4.0 / 3.0 - loss)).max(0.0);
        let g3 = 2.0 * loss * k - (25.0 / 9.0 - 2.0 * loss);
        if g3.abs() < 1e-6 {
            1.0 - 1.0 / (2.0 * g2.sqrt())
        } else {
            (g1 - g2.sqrt()) / g3
        }
    }
}

/// One windmill-state solve: the element, the air, the velocities without induction
/// (`vy = U_t0`, `vx = U_p0`) and the Reynolds number they give (which does not depend on phi).
struct Windmill<'a, 'b> {
    el: &'a BemElement<'b>,
    air: &'a AirConstants,
    vy: f64,
    vx: f64,
    reynolds: f64,
}

impl<'a, 'b> Windmill<'a, 'b> {
    fn new(el: &'a BemElement<'b>, air: &'a AirConstants, vy: f64, vx: f64) -> Self {
        let w0 = (vx * vx + vy * vy).sqrt();
        Self {
            el,
            air,
            vy,
            vx,
            reynolds: w0 * el.chord_m * air.density_over_viscosity_spm2,
        }
    }
}

/// Ning's residual at phi and the element state it implies.
fn windmill_residual(w: &Windmill<'_, '_>, phi: f64) -> (f64, ElementSolution) {
    let Windmill {
        el,
        air,
        vy,
        vx,
        reynolds,
    } = *w;
    let (sphi, cphi) = phi.sin_cos();
    let alpha = wrap_pi(el.theta_rad + phi);
    let c = el.section.coefficients(alpha, reynolds);
    let cn = c.cl * cphi + c.cd * sphi;
    let ct = c.cl * sphi - c.cd * cphi;
    let loss = if el.tip_loss {
        prandtl_loss_factor_sin(el.blades, el.radius_m, el.root_cutout_m, el.r_m, sphi)
    } else {
        1.0
    };
    let sigma = local_solidity(el);
    let mut k = cn * sigma / (4.0 * loss * sphi * sphi);
    let kp = ct * sigma / (4.0 * loss * sphi * cphi);
    if phi < 0.0 {
        k = -k;
    }
    let mut state = ElementSolution {
        phi_rad: phi,
        alpha_rad: alpha,
        reynolds,
        cl: c.cl,
        cd: c.cd,
        loss_factor: loss,
        ..Default::default()
    };
    if (k + 1.0).abs() < 1e-6 || (kp - 1.0).abs() < 1e-6 || !k.is_finite() || !kp.is_finite() {
        return (1.0, state);
    }
    let a = axial_induction(k, loss);
    let ap = kp / (1.0 - kp);
    let up = vx * (1.0 - a);
    let ut = vy * (1.0 + ap);
    let residual = sphi / up - cphi / ut;
    let w2 = up * up + ut * ut;
    let q = air.half_density_kgpm3 * el.chord_m * w2;
    state.up_mps = up;
    state.ut_mps = ut;
    state.axial_induction = a;
    state.tangential_induction = ap;
    state.induced_velocity_mps = a * vx;
    state.fn_npm = q * cn;
    state.ft_npm = q * ct;
    (if residual.is_finite() { residual } else { 1.0 }, state)
}

/// The quadrants of phi in the order the cold solve searches them.
fn quadrant_order(vy: f64) -> [(f64, f64); 4] {
    let q1 = (PHI_EPSILON_RAD, FRAC_PI_2);
    let q2 = (-FRAC_PI_2, -PHI_EPSILON_RAD);
    let q3 = (FRAC_PI_2, PI - PHI_EPSILON_RAD);
    let q4 = (-PI + PHI_EPSILON_RAD, -FRAC_PI_2);
    if vy > 0.0 {
        [q1, q2, q3, q4]
    } else {
        [q3, q4, q1, q2]
    }
}

fn solve_windmill_side(
    el: &BemElement<'_>,
    air: &AirConstants,
    vy: f64,
    vx: f64,
    warm: &mut BemElementWarmStart,
    tol_phi_rad: f64,
) -> Result<(ElementSolution, u32), RotorError> {
    let order = quadrant_order(vy);
    let wm = Windmill::new(el, air, vy, vx);
    let (first_lo, first_hi) = order[0];
    let mut evaluations = 0u32;
    let guess = warm.guess_rad(vy, vx);
    if first_lo < guess && guess < first_hi {
        let solve = warm_secant(
            &wm,
            first_lo,
            first_hi,
            guess,
            warm.slope_spmprad,
            tol_phi_rad,
        );
        evaluations = solve.evaluations;
        if let Some((state, slope)) = solve.converged {
            *warm = BemElementWarmStart::converged(&state, slope);
            return Ok((state, evaluations));
        }
    }
    let mut f = |phi: f64| {
        evaluations += 1;
        windmill_residual(&wm, phi).0
    };
    for (lo, hi) in order {
        let backward = lo == -FRAC_PI_2 || hi == -FRAC_PI_2;
        if let Some((a, b, fa, fb)) = first_bracket(&mut f, lo, hi, backward) {
            if let Some(root) = brent(
                &mut f,
                Bracket { a, b, fa, fb },
                tol_phi_rad,
                0.0,
                MAX_EVALUATIONS,
            ) {
                let (_, state) = windmill_residual(&wm, root.x);
                *warm = BemElementWarmStart::converged(&state, 0.0);
                return Ok((state, evaluations + 1));
            }
        }
    }
    *warm = BemElementWarmStart::default();
    Err(RotorError::BemNotConverged {
        r_m: el.r_m,
        psi_rad: el.psi_rad,
        upflow_mps: vx,
        tangential_mps: vy,
    })
}

/// Outcome of a warm-started solve: the state and slope where it converged, if it did, and
/// the residual evaluations it spent.
struct WarmSolve {
    converged: Option<(ElementSolution, f64)>,
    evaluations: u32,
}

/// Safeguarded secant iteration in `(lo, hi)` from `guess` (inside), with the residual's
/// slope `slope` there if known (not 0).
fn warm_secant(
    wm: &Windmill<'_, '_>,
    lo: f64,
    hi: f64,
    guess: f64,
    mut slope: f64,
    tol_phi_rad: f64,
) -> WarmSolve {
    let mut x0 = guess;
    let (mut f0, mut state0) = windmill_residual(wm, x0);
    let mut evaluations = 1;
    // Ends of a sign change seen so far: (x, f) with f < 0 and with f > 0.
    let (mut negative, mut positive) = if f0 < 0.0 {
        (Some(x0), None)
    } else {
        (None, Some(x0))
    };
    loop {
        if f0 == 0.0 {
            return WarmSolve {
                converged: Some((state0, slope)),
                evaluations,
            };
        }
        let accept = 4.0 * f64::EPSILON * x0.abs() + tol_phi_rad;
        let mut x1 = if slope.is_finite() && slope != 0.0 {
            let step = -f0 / slope;
            if step.abs() <= accept {
                return WarmSolve {
                    converged: Some((state0, slope)),
                    evaluations,
                };
            }
            x0 + step
        } else if x0 + SLOPE_PROBE_RAD < hi {
            x0 + SLOPE_PROBE_RAD
        } else {
            x0 - SLOPE_PROBE_RAD
        };
        if let (Some(a), Some(b)) = (negative, positive) {
            if (a - b).abs() <= accept {
                return WarmSolve {
                    converged: Some((state0, slope)),
                    evaluations,
                };
            }
            if !(x1 > a.min(b) && x1 < a.max(b)) {
                x1 = 0.5 * (a + b);
            }
        } else if x1 <= lo {
            x1 = 0.5 * (x0 + lo);
        } else if x1 >= hi {
            x1 = 0.5 * (x0 + hi);
        }
        if evaluations >= WARM_MAX_EVALUATIONS || x1 == x0 {
            return WarmSolve {
                converged: None,
                evaluations,
            };
        }
        let (f1, state1) = windmill_residual(wm, x1);
        evaluations += 1;
        // Keep only the sign-change ends that still bracket: the newest point of each sign.
        if f1 < 0.0 {
            negative = Some(x1);
        } else {
            positive = Some(x1);
        }
        slope = (f1 - f0) / (x1 - x0);
        (x0, f0, state0) = (x1, f1, state1);
    }
}

/// First sign change scanning `[lo, hi]` in equal steps (from `hi` down when `backward`).
fn first_bracket<F: FnMut(f64) -> f64>(
    f: &mut F,
    lo: f64,
    hi: f64,
    backward: bool,
) -> Option<(f64, f64, f64, f64)> {
    let at = |i: usize| {
        let t = i as f64 / BRACKET_SUBDIVISIONS as f64;
        if backward {
            hi + (lo - hi) * t
        } else {
            lo + (hi - lo) * t
        }
    };
    let mut x_prev = at(0);
    let mut f_prev = f(x_prev);
    for i in 1..=BRACKET_SUBDIVISIONS {
        let x = at(i);
        let fx = f(x);
        if f_prev * fx <= 0.0 {
            return Some((x_prev, x, f_prev, fx));
        }
        x_prev = x;
        f_prev = fx;
    }
    None
}

/// Rotor stopped, no in-plane flow: phi = +-90 deg, axial momentum only.
fn stopped_rotor(el: &BemElement<'_>, air: &AirConstants, vx: f64) -> ElementSolution {
    let phi = FRAC_PI_2;
    let alpha = wrap_pi(el.theta_rad + phi);
    let reynolds = vx * el.chord_m * air.density_over_viscosity_spm2;
    let c = el.section.coefficients(alpha, reynolds);
    let loss = element_loss(el, phi);
    let k = c.cd * local_solidity(el) / (4.0 * loss);
    let a = if (k + 1.0).abs() < 1e-6 {
        0.0
    } else {
        axial_induction(k, loss)
    };
    let up = vx * (1.0 - a);
    let q = air.half_density_kgpm3 * el.chord_m * up * up;
    ElementSolution {
        ut_mps: 0.0,
        up_mps: up,
        phi_rad: phi,
        alpha_rad: alpha,
        reynolds,
        cl: c.cl,
        cd: c.cd,
        induced_velocity_mps: a * vx,
        axial_induction: a,
        tangential_induction: 0.0,
        loss_factor: loss,
        fn_npm: q * c.cd,
        ft_npm: q * c.cl,
    }
}

/// Hover/climb at the element: annular momentum in the normal working state for w.
fn solve_propeller_side(
    el: &BemElement<'_>,
    air: &AirConstants,
    ut0: f64,
    up0: f64,
) -> Result<(ElementSolution, u32), RotorError> {
    let climb = -up0;
    let blades = f64::from(el.blades);
    let momentum_per_w2 = 4.0 * PI * el.r_m * 2.0 * air.half_density_kgpm3;
    let state_at = |w: f64| {
        let mut s = element_loads(el.section, air, el.chord_m, el.theta_rad, ut0, up0 - w);
        s.loss_factor = element_loss(el, s.phi_rad);
        s.induced_velocity_mps = w;
        s.axial_induction = if up0 != 0.0 { -w / up0 } else { 0.0 };
        s
    };
    let mut evaluations = 0u32;
    let mut g = |w: f64| {
        evaluations += 1;
        let s = state_at(w);
        blades * s.fn_npm - momentum_per_w2 * s.loss_factor * w * (climb + w).abs()
    };
    let g0 = g(0.0);
    if g0 == 0.0 {
        return Ok((state_at(0.0), evaluations));
    }
    let direction = g0.signum();
    let mut step = 1e-3 * ut0.hypot(up0).max(1e-3);
    let mut prev = (0.0, g0);
    for _ in 0..80 {
        let w = direction * step;
        let gw = g(w);
        if gw * prev.1 <= 0.0 {
            let tol = 1e-12 * (1.0 + w.abs());
            if let Some(root) = brent(
                &mut g,
                Bracket {
                    a: prev.0,
                    b: w,
                    fa: prev.1,
                    fb: gw,
                },
                tol,
                0.0,
                MAX_EVALUATIONS,
            ) {
                return Ok((state_at(root.x), evaluations + 1));
            }
            break;
        }
        prev = (w, gw);
        step *= 2.0;
    }
    Err(RotorError::BemNotConverged {
        r_m: el.r_m,
        psi_rad: el.psi_rad,
        upflow_mps: up0,
        tangential_mps: ut0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::SectionModel;
    use crate::rotor::{
        BladeGeometry, Inflow, InflowState, RotorMesh, RotorModel, RotorOperatingPoint,
    };
    use nalgebra::Vector3;
    use std::sync::Arc;

    /// The `rotor_bem` bench's rotor: 2 blades, R = 1 m, hub 0.1 m, chord 0.1 m, twist
    /// 15 deg/m, NACA 0012, 17 stations, tip and hub loss.
    const STATIONS: usize = 17;
    const TWIST_RAD_PER_M: f64 = 0.261_799_387_799_149_4; // 15 deg

    fn section() -> Arc<dyn SectionModel> {
        crate::aero::builtin("naca0012").expect("built-in airfoil")
    }

    fn air() -> AirConstants {
        AirConstants {
            half_density_kgpm3: 0.5 * 1.225,
            density_over_viscosity_spm2: 1.225 / 1.81e-5,
        }
    }

    fn element(section: &dyn SectionModel, i: usize, collective_rad: f64) -> BemElement<'_> {
        let r_m = 0.1 + 0.9 * i as f64 / (STATIONS - 1) as f64;
        BemElement {
            section,
            r_m,
            psi_rad: 0.0,
            chord_m: 0.1,
            theta_rad: collective_rad + TWIST_RAD_PER_M * (r_m - 0.1),
            blades: 2,
            radius_m: 1.0,
            root_cutout_m: 0.1,
            tip_loss: true,
        }
    }

    /// A descent sweep: axial speed 6 to 10 m/s and collective -22 to -18 deg together in
    /// `steps` calls, at 300 rpm.
    fn sweep(steps: usize) -> impl Iterator<Item = (f64, f64)> {
        (0..steps).map(move |k| {
            let t = k as f64 / (steps - 1) as f64;
            let speed = 6.0 + 4.0 * t;
            let collective = (-22.0 + 4.0 * t).to_radians();
            (speed, collective)
        })
    }

    const OMEGA_RADPS: f64 = 300.0 * PI / 30.0;

    #[test]
    fn the_warm_started_solve_matches_a_tight_cold_solve() {
        let section = section();
        let air = air();
        let mut warm = vec![BemElementWarmStart::default(); STATIONS];
        let mut checked = 0;
        for (speed, collective) in sweep(400) {
            for (i, memory) in warm.iter_mut().enumerate() {
                let el = element(&*section, i, collective);
                let ut0 = OMEGA_RADPS * el.r_m;
                let (w, _) = solve_bem_element_warm(&el, &air, ut0, speed, memory).unwrap();
                if loss_vanishes(&el) {
                    continue;
                }
                let mut empty = BemElementWarmStart::default();
                let (c, _) = solve_windmill_side(&el, &air, ut0, speed, &mut empty, 0.0).unwrap();
                assert!(
                    (w.phi_rad - c.phi_rad).abs() < 2e-12,
                    "r {} V {speed}: phi {} vs {}",
                    el.r_m,
                    w.phi_rad,
                    c.phi_rad
                );
                let scale = c.fn_npm.abs().max(c.ft_npm.abs());
                assert!((w.fn_npm - c.fn_npm).abs() <= 1e-9 * scale, "{w:?} {c:?}");
                assert!((w.ft_npm - c.ft_npm).abs() <= 1e-9 * scale, "{w:?} {c:?}");
                checked += 1;
            }
        }
        assert_eq!(checked, 400 * (STATIONS - 2));
    }

    /// Mean residual evaluations per element (warm, cold) over a sweep of `steps` calls.
    fn mean_evaluations(steps: usize) -> (f64, f64) {
        let section = section();
        let air = air();
        let mut warm = vec![BemElementWarmStart::default(); STATIONS];
        let (mut warm_evaluations, mut cold_evaluations, mut solves) = (0u32, 0u32, 0u32);
        for (step, (speed, collective)) in sweep(steps).enumerate() {
            for (i, memory) in warm.iter_mut().enumerate() {
                let el = element(&*section, i, collective);
                if loss_vanishes(&el) {
                    continue;
                }
                let ut0 = OMEGA_RADPS * el.r_m;
                let (_, n) = solve_bem_element_warm(&el, &air, ut0, speed, memory).unwrap();
                let (_, n_cold) = solve_bem_element(&el, &air, ut0, speed).unwrap();
                if step > 0 {
                    warm_evaluations += n;
                    cold_evaluations += n_cold;
                    solves += 1;
                }
            }
        }
        (
            f64::from(warm_evaluations) / f64::from(solves),
            f64::from(cold_evaluations) / f64::from(solves),
        )
    }

    #[test]
    fn the_warm_started_solve_needs_few_residual_evaluations() {
        // 0.01 m/s and 0.01 deg a call, then 0.001 m/s and 0.001 deg (a closed loop at
        // 1 kHz moves less than that between two RK4 stages).
        let (coarse, cold) = mean_evaluations(400);
        let (fine, _) = mean_evaluations(4000);
        assert!(coarse <= 3.5, "warm {coarse} (cold {cold}) per element");
        assert!(fine <= 3.1, "warm {fine} (cold {cold}) per element");
        assert!(cold >= 10.0, "cold {cold} per element");
    }

    #[test]
    fn a_rotor_carrying_its_state_gives_the_loads_of_fresh_states() {
        let geometry = BladeGeometry {
            blades: 2,
            radius_m: 1.0,
            root_cutout_m: 0.1,
            chord_root_m: 0.1,
            taper_ratio: 1.0,
            twist_rad_per_m: TWIST_RAD_PER_M,
        };
        let mesh = RotorMesh {
            elements: STATIONS,
            azimuths: 1,
        };
        let model =
            RotorModel::with_single_airfoil(geometry, mesh, Inflow::Bem, true, section()).unwrap();
        let mut state = InflowState::default();
        for (speed, collective) in sweep(400) {
            let op = RotorOperatingPoint {
                velocity_air_rotor_mps: Vector3::new(0.0, 0.0, -speed),
                body_rates_rotor_radps: Vector3::zeros(),
                rotor_speed_radps: OMEGA_RADPS,
                collective_rad: collective,
                density_kgpm3: 1.225,
                viscosity_pas: 1.81e-5,
            };
            let warm = model.loads(&op, &mut state).unwrap();
            let cold = model.loads(&op, &mut InflowState::default()).unwrap();
            for (w, c) in [
                (warm.thrust_n, cold.thrust_n),
                (warm.torque_nm, cold.torque_nm),
            ] {
                assert!(
                    (w - c).abs() <= 1e-9 * c.abs().max(1e-3),
                    "{warm:?} {cold:?}"
                );
            }
        }
    }
}
