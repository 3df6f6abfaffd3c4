//! Reverse-flow lift near +-180 deg after Sheldahl & Klimas (1981), and the
//! AERODAS closed form carrying it.
//!
//! Source: R. E. Sheldahl and P. C. Klimas, "Aerodynamic Characteristics of
//! Seven Symmetrical Airfoil Sections Through 180-Degree Angle of Attack",
//! SAND80-2114 (1981): measured 360-degree polars of NACA 0009..0021. Near
//! 180 deg they show a linear lift range with slopes near 0.07..0.09 per deg,
//! a stall 8..10 deg from 180 (NACA 0015 at Re 1.6e5: cl -0.85 at 170 deg), a
//! drop of about a quarter over the next 10 deg (-0.635 at 160), then the
//! flat-plate-like post-stall hump (-0.98 at 140).
//!
//! The model is the one `tools/polars/generate.py` applies to every generated
//! table (`ReverseFlow` there, constants `REVERSE_*`; a test ties both). With
//! theta the angle from 180 ([`reverse_theta_deg`]):
//! - slope = 0.8 S1 (S1 the forward slope), held to 0.07..0.09 per deg;
//! - zero lift at theta = -A0 (thin-airfoil theory: in reversed flow the
//!   camber is reversed relative to the flow);
//! - linear to three quarters of the way to the stall at |theta| = 9 deg, then
//!   rounded to zero slope at the stall;
//! - a cosine drop of a quarter of the peak over the next 9 deg;
//! - a cosine blend from there to the AERODAS post-stall branch CL2
//!   ([`Aerodas::cl2_branch_deg`]), complete at the join: at least 30 deg from
//!   180, 2 deg beyond the last angle where AERODAS' reflected CL1 branch is
//!   active, and lengthened by whole degrees until no step of the blend
//!   exceeds 0.09 per deg (at most 45 deg).
//!
//! Drag is unchanged (AERODAS), so cd(90) stays the AERODAS flat-plate value.

use super::{AeroError, Aerodas, SectionCoefficients, SectionModel, wrap_angle_rad};

/// Lowest reverse-flow lift slope, per deg (Sheldahl & Klimas: 0.07..0.09).
pub const REVERSE_SLOPE_MIN_PER_DEG: f64 = 0.07;
/// Highest reverse-flow lift slope, per deg; also the steepest step the
/// blend to AERODAS may take.
pub const REVERSE_SLOPE_MAX_PER_DEG: f64 = 0.09;
/// Reverse-flow slope over the forward slope S1 (dimensionless).
pub const REVERSE_SLOPE_FACTOR: f64 = 0.8;
/// Reverse-flow stall, deg from 180 (chord-relative; Sheldahl & Klimas: 8..10).
pub const REVERSE_STALL_DEG: f64 = 9.0;
/// Fraction of the way to the stall over which the line rounds to zero slope.
pub const REVERSE_ROUNDING: f64 = 0.25;
/// Width of the post-stall drop beyond the reverse stall, deg.
pub const REVERSE_DROP_DEG: f64 = 9.0;
/// Fraction of the peak lift lost over the drop (dimensionless).
pub const REVERSE_DROP_FRACTION: f64 = 0.25;
/// Nearest the blend to AERODAS may end, deg from 180.
pub const REVERSE_JOIN_MIN_DEG: f64 = 30.0;
/// Farthest the blend to AERODAS may end, deg from 180.
pub const REVERSE_JOIN_MAX_DEG: f64 = 45.0;

/// Margin between the last angle where AERODAS' CL1 branch is active and the
/// join, deg.
const JOIN_MARGIN_DEG: f64 = 2.0;
/// Farthest from 180 the CL1 branch is looked for, deg.
const CL1_SEARCH_DEG: f64 = 60.0;
/// Sampling step of the join searches, deg (finer than the built-in grid).
const SEARCH_STEP_DEG: f64 = 0.05;
/// Least distance between the reverse stall and the reverse zero-lift angle,
/// deg: |A0| must stay below `REVERSE_STALL_DEG - MIN_STALL_REACH_DEG`.
const MIN_STALL_REACH_DEG: f64 = 3.0;

/// Angle from 180 of `alpha_deg` (in (-180, 180]): `alpha - 180` for
/// alpha > 0 (negative just below +180), `alpha + 180` otherwise (positive
/// just above -180); 0 at +-180.
pub fn reverse_theta_deg(alpha_deg: f64) -> f64 {
    if alpha_deg > 0.0 {
        alpha_deg - 180.0
    } else {
        alpha_deg + 180.0
    }
}

/// The reverse-flow lift curve of one polar (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReverseFlowLift {
    /// Lift slope of the linear range, per deg.
    pub slope_per_deg: f64,
    /// theta of zero lift, deg (-A0).
    pub zero_lift_theta_deg: f64,
    /// |theta| of the reverse stall, deg.
    pub stall_deg: f64,
    /// |theta| where AERODAS takes over, deg, per side: `[theta < 0, theta > 0]`.
    pub join_deg: [f64; 2],
}

impl ReverseFlowLift {
    /// The join on the side of `theta_deg`, deg.
    pub fn join_at_deg(&self, theta_deg: f64) -> f64 {
        self.join_deg[usize::from(theta_deg >= 0.0)]
    }

    /// Whether the model (not AERODAS) gives the lift at `theta_deg`.
    pub fn covers(&self, theta_deg: f64) -> bool {
        theta_deg.abs() < self.join_at_deg(theta_deg)
    }

    /// Lift coefficient at `theta_deg` (|theta| below the join on its side),
    /// given the AERODAS post-stall branch `cl2` at the same angle.
    pub fn lift(&self, theta_deg: f64, cl2: f64) -> f64 {
        let side = if theta_deg < 0.0 { -1.0 } else { 1.0 };
        let zero = self.zero_lift_theta_deg;
        let slope = self.slope_per_deg;
        // Distances from zero lift: of the stall and of theta, toward this side.
        let reach = self.stall_deg - side * zero;
        let u = side * (theta_deg - zero);
        if u <= 0.0 {
            // Between 180 and the zero-lift angle: the linear range continues.
            return slope * (theta_deg - zero);
        }
        let u1 = (1.0 - REVERSE_ROUNDING) * reach;
        let peak = slope * (u1 + 0.5 * (reach - u1));
        let magnitude = theta_deg.abs();
        let dip_at = self.stall_deg + REVERSE_DROP_DEG;
        let dip = (1.0 - REVERSE_DROP_FRACTION) * peak;
        let value = if u <= u1 {
            slope * u
        } else if u <= reach {
            let x = u - u1;
            slope * (u1 + x - x * x / (2.0 * (reach - u1)))
        } else if magnitude <= dip_at {
            let t = (magnitude - self.stall_deg) / REVERSE_DROP_DEG;
            peak - (peak - dip) * 0.5 * (1.0 - (std::f64::consts::PI * t).cos())
        } else {
            let t = (magnitude - dip_at) / (self.join_at_deg(theta_deg) - dip_at);
            let w = 0.5 * (1.0 - (std::f64::consts::PI * t).cos());
            (1.0 - w) * dip + w * side * cl2
        };
        side * value
    }
}

/// AERODAS with its lift within the join of +-180 deg replaced by
/// [`ReverseFlowLift`] (drag and everything farther from 180 unchanged).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AerodasReverseFlow {
    aerodas: Aerodas,
    reverse: ReverseFlowLift,
}

impl AerodasReverseFlow {
    /// Fits the reverse-flow model to `aerodas` as the generator does: slope
    /// from the AR-corrected S1, joins from where the reflected CL1 branch
    /// ends and from the blend's steepness. Fails if |A0| comes within 3 deg
    /// of the reverse stall, or if the CL1 branch reaches so far that the join
    /// would pass 45 deg from 180.
    pub fn new(aerodas: Aerodas) -> Result<Self, AeroError> {
        let a0_deg = aerodas.derived().a0_deg;
        if REVERSE_STALL_DEG - a0_deg.abs() < MIN_STALL_REACH_DEG {
            return Err(AeroError::InvalidParameter {
                name: "a0_deg",
                value: a0_deg,
                requirement: "|A0| <= 6 deg for the reverse-flow model (its stall is 9 deg from 180)",
            });
        }
        let slope_per_deg = (REVERSE_SLOPE_FACTOR * aerodas.derived().s1_per_deg)
            .clamp(REVERSE_SLOPE_MIN_PER_DEG, REVERSE_SLOPE_MAX_PER_DEG);
        let mut reverse = ReverseFlowLift {
            slope_per_deg,
            zero_lift_theta_deg: -a0_deg,
            stall_deg: REVERSE_STALL_DEG,
            join_deg: [REVERSE_JOIN_MIN_DEG; 2],
        };
        for (i, side) in [-1.0, 1.0].into_iter().enumerate() {
            let cl1_reach = samples(CL1_SEARCH_DEG)
                .filter(|&m| {
                    let alpha = alpha_of_theta_deg(side * m);
                    aerodas.coefficients_deg(alpha).cl != aerodas.cl2_branch_deg(alpha)
                })
                .fold(0.0, f64::max);
            reverse.join_deg[i] = REVERSE_JOIN_MIN_DEG.max(cl1_reach + JOIN_MARGIN_DEG);
            while steepest_step(&aerodas, &reverse, side) > REVERSE_SLOPE_MAX_PER_DEG
                && reverse.join_deg[i] < REVERSE_JOIN_MAX_DEG
            {
                reverse.join_deg[i] += 1.0;
            }
            if reverse.join_deg[i] > REVERSE_JOIN_MAX_DEG {
                return Err(AeroError::InvalidParameter {
                    name: "acl1_deg",
                    value: reverse.join_deg[i],
                    requirement: "the reflected pre-stall lift must end within 43 deg of 180 \
                                  (the reverse-flow join is at most 45 deg from 180)",
                });
            }
        }
        Ok(Self { aerodas, reverse })
    }

    /// The underlying AERODAS model.
    pub fn aerodas(&self) -> &Aerodas {
        &self.aerodas
    }

    /// The fitted reverse-flow lift curve.
    pub fn reverse(&self) -> &ReverseFlowLift {
        &self.reverse
    }

    /// Coefficients at any `alpha_deg` (wrapped to the circle).
    pub fn coefficients_deg(&self, alpha_deg: f64) -> SectionCoefficients {
        let alpha_deg = wrap_angle_rad(alpha_deg.to_radians()).to_degrees();
        lift_with_reverse(&self.aerodas, &self.reverse, alpha_deg)
    }
}

impl SectionModel for AerodasReverseFlow {
    fn coefficients(&self, alpha_rad: f64, _reynolds: f64) -> SectionCoefficients {
        self.coefficients_deg(alpha_rad.to_degrees())
    }
}

/// AERODAS coefficients at `alpha_deg` (in (-180, 180]) with `reverse`'s lift
/// where it covers the angle.
fn lift_with_reverse(
    aerodas: &Aerodas,
    reverse: &ReverseFlowLift,
    alpha_deg: f64,
) -> SectionCoefficients {
    let mut c = aerodas.coefficients_deg(alpha_deg);
    let theta_deg = reverse_theta_deg(alpha_deg);
    if reverse.covers(theta_deg) {
        c.cl = reverse.lift(theta_deg, aerodas.cl2_branch_deg(alpha_deg));
    }
    c
}

/// alpha in (-180, 180] of the angle `theta_deg` from 180.
fn alpha_of_theta_deg(theta_deg: f64) -> f64 {
    if theta_deg < 0.0 {
        180.0 + theta_deg
    } else {
        theta_deg - 180.0
    }
}

/// |theta| from one search step up to `limit_deg`, every [`SEARCH_STEP_DEG`].
fn samples(limit_deg: f64) -> impl Iterator<Item = f64> {
    let n = (limit_deg / SEARCH_STEP_DEG).round() as usize;
    (1..=n).map(|k| k as f64 * SEARCH_STEP_DEG)
}

/// Steepest lift slope, per deg, between samples on one side of 180 out to a
/// degree beyond that side's join (so the hand-over to AERODAS is included).
fn steepest_step(aerodas: &Aerodas, reverse: &ReverseFlowLift, side: f64) -> f64 {
    let join_deg = reverse.join_at_deg(side);
    let cl = |m: f64| lift_with_reverse(aerodas, reverse, alpha_of_theta_deg(side * m)).cl;
    let mut previous = cl(0.0);
    let mut steepest: f64 = 0.0;
    for m in samples(join_deg + 1.0) {
        let value = cl(m);
        steepest = steepest.max((value - previous).abs() / SEARCH_STEP_DEG);
        previous = value;
    }
    steepest
}
