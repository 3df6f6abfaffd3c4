//! AERODAS closed-form lift and drag model over the full circle.
//!
//! Source: D. A. Spera, "Models of Lift and Drag Coefficients of Stalled and
//! Unstalled Airfoils in Wind Turbines and Wind Tunnels", NASA/CR-2008-215434
//! (2008, errata 2012). Angles in this module are in DEGREES, as in the paper;
//! the [`SectionModel`] entry point takes radians and converts.
//!
//! Structure (equation numbers of the report):
//! - eq. 5a-5e: aspect-ratio corrections of the 2-D pre-stall parameters;
//! - eq. 6a-6d: pre-stall lift CL1; eq. 7a-7b: pre-stall drag CD1;
//! - eq. 8-10: post-stall maxima CL2max = F1 F2, CD2max = G1 G2 from t/c and AR;
//! - eq. 11a-11e: post-stall lift CL2; eq. 12a-12b: post-stall drag CD2
//!   (12b in its 2012-errata form, sine argument in degrees times 90);
//! - combination: CL = max(CL1, CL2), CD = max(CD1, CD2) for alpha >= A0.
//!
//! Negative side: the model is mirrored about A0 as the report does
//! (alpha' = 2 A0 - alpha; CL(alpha) = -CL(alpha'), CD(alpha) = CD(alpha');
//! eq. 6b is the same mirror written out for CL1).
//!
//! Reverse flow (decision, see [`Aerodas`]): the report's curves are fitted
//! on 0..90 deg (eq. 11c is CL2 reflected, with sign change, about 92 deg,
//! and the eq. 12b sine is symmetric about 90 deg). To close the circle
//! continuously, beyond the forward quadrant this module uses those two
//! symmetries on the combined curves: lift is reflected with sign change
//! about 92 deg, drag reflected about 90 deg, each reflection stretched
//! linearly so that alpha = A0 + 180 deg maps to A0 (for A0 = 0 the drag
//! reflection is exactly CD(alpha) = CD(180 - alpha)). The result is
//! continuous on the whole circle, CL(A0 + 180) = 0 and CD(A0 + 180) = CD0.
//! That reflection carries the pre-stall lift slope and stall into reverse
//! flow; [`super::AerodasReverseFlow`] replaces the lift there with the
//! measured reverse-flow behaviour (the built-in `naca0012_aerodas` uses it).

use super::{AeroError, SectionCoefficients, SectionModel, wrap_angle_rad};

/// Post-stall lift slope at 92 deg, per deg (eq. 11b/11c constant S2).
const S2_PER_DEG: f64 = -0.032;
/// Angle of zero post-stall lift, deg (eq. 11b/11c).
const ACL2_ZERO_DEG: f64 = 92.0;
/// Angular half-width of the post-stall lift hump, deg (eq. 11b/11c).
const CL2_HUMP_DEG: f64 = 51.0;
/// Numerator of RCL2 (eq. 11d): RCL2 = 1.632 - CL2max.
const RCL2_BASE: f64 = 1.632;
/// Angle of maximum post-stall drag, deg (eq. 12b).
const ACD2_DEG: f64 = 90.0;

/// Input parameters of AERODAS: the 2-D (infinite aspect ratio, primed in the
/// report) pre-stall parameters of the section plus thickness and aspect
/// ratio. Angles in degrees, slopes per degree, as in the report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AerodasParams {
    /// A0: angle of zero lift, deg (independent of AR).
    pub a0_deg: f64,
    /// ACL1': angle of maximum pre-stall lift (2-D), deg.
    pub acl1_deg: f64,
    /// S1': slope of the linear part of the lift curve (2-D), per deg.
    pub s1_per_deg: f64,
    /// CL1max': maximum pre-stall lift coefficient (2-D).
    pub cl1max: f64,
    /// ACD1': angle of maximum pre-stall drag (2-D), deg.
    pub acd1_deg: f64,
    /// CD0: minimum drag coefficient, at A0 (independent of AR).
    pub cd0: f64,
    /// CD1max': pre-stall drag coefficient at ACD1' (2-D).
    pub cd1max: f64,
    /// M: exponent of the pre-stall drag curve (eq. 7a; 2 is the usual value).
    pub cd1_exponent_m: f64,
    /// t/c: maximum thickness over chord (dimensionless, 0..1).
    pub thickness_ratio: f64,
    /// AR: aspect ratio of the blade; `f64::INFINITY` for pure 2-D data.
    pub aspect_ratio: f64,
}

/// Constants of AERODAS after the aspect-ratio corrections (finite-AR
/// values, unprimed in the report). Angles in deg, slopes per deg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AerodasDerived {
    /// A0, deg.
    pub a0_deg: f64,
    /// ACL1 (eq. 5a), deg.
    pub acl1_deg: f64,
    /// S1 (eq. 5b), per deg.
    pub s1_per_deg: f64,
    /// CL1max (eq. 5e).
    pub cl1max: f64,
    /// ACD1 (eq. 5c), deg.
    pub acd1_deg: f64,
    /// CD0.
    pub cd0: f64,
    /// CD1max (eq. 5d).
    pub cd1max: f64,
    /// M (eq. 7a).
    pub cd1_exponent_m: f64,
    /// RCL1 = S1 (ACL1 - A0) - CL1max (eq. 6c).
    pub rcl1: f64,
    /// N1 = 1 + CL1max / RCL1 (eq. 6d).
    pub n1: f64,
    /// CL2max = F1 F2 (eq. 8, 9).
    pub cl2max: f64,
    /// CD2max = G1 G2 (eq. 8, 10).
    pub cd2max: f64,
    /// RCL2 = 1.632 - CL2max (eq. 11d).
    pub rcl2: f64,
    /// N2 = 1 + CL2max / RCL2 (eq. 11e).
    pub n2: f64,
}

/// The AERODAS model of one section (Re-independent). Construct with
/// [`Aerodas::new`]; the Reynolds number argument of [`SectionModel`] is
/// ignored.
///
/// The reverse-flow closure (beyond the forward quadrant, see the module
/// doc) is this crate's choice, not an equation of the report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aerodas {
    params: AerodasParams,
    d: AerodasDerived,
}

fn require(
    ok: bool,
    name: &'static str,
    value: f64,
    requirement: &'static str,
) -> Result<(), AeroError> {
    if ok {
        Ok(())
    } else {
        Err(AeroError::InvalidParameter {
            name,
            value,
            requirement,
        })
    }
}

fn validate_inputs(p: &AerodasParams) -> Result<(), AeroError> {
    require(
        p.a0_deg.is_finite() && p.a0_deg.abs() <= 30.0,
        "a0_deg",
        p.a0_deg,
        "finite, |A0| <= 30 deg",
    )?;
    require(
        p.acl1_deg.is_finite() && p.acl1_deg > p.a0_deg,
        "acl1_deg",
        p.acl1_deg,
        "finite and > A0",
    )?;
    require(
        p.s1_per_deg.is_finite() && p.s1_per_deg > 0.0,
        "s1_per_deg",
        p.s1_per_deg,
        "finite and > 0",
    )?;
    require(
        p.cl1max.is_finite() && p.cl1max > 0.0,
        "cl1max",
        p.cl1max,
        "finite and > 0",
    )?;
    require(
        p.acd1_deg.is_finite() && p.acd1_deg > p.a0_deg,
        "acd1_deg",
        p.acd1_deg,
        "finite and > A0",
    )?;
    require(
        p.cd0.is_finite() && p.cd0 > 0.0,
        "cd0",
        p.cd0,
        "finite and > 0",
    )?;
    require(
        p.cd1max.is_finite() && p.cd1max > p.cd0,
        "cd1max",
        p.cd1max,
        "finite and > CD0",
    )?;
    require(
        p.cd1_exponent_m.is_finite() && p.cd1_exponent_m >= 1.0,
        "cd1_exponent_m",
        p.cd1_exponent_m,
        "finite and >= 1",
    )?;
    require(
        p.thickness_ratio.is_finite() && p.thickness_ratio > 0.0 && p.thickness_ratio < 1.0,
        "thickness_ratio",
        p.thickness_ratio,
        "in (0, 1)",
    )?;
    require(
        !p.aspect_ratio.is_nan() && p.aspect_ratio > 0.0,
        "aspect_ratio",
        p.aspect_ratio,
        "> 0 (infinity allowed for 2-D)",
    )
}

/// Applies eq. 5a-5e, 6c-6d, 8-11 to the inputs (no validation).
fn derive(p: &AerodasParams) -> AerodasDerived {
    let ar_pow = p.aspect_ratio.powf(-0.9); // AR^-0.9, 0 for AR = inf
    let acl1_deg = p.acl1_deg + 18.2 * p.cl1max * ar_pow; // eq. 5a
    let s1_per_deg = p.s1_per_deg / (1.0 + 18.2 * p.s1_per_deg * ar_pow); // eq. 5b
    let acd1_deg = p.acd1_deg + 18.2 * p.cl1max * ar_pow; // eq. 5c
    let cd1max = p.cd1max + 0.280 * p.cl1max * p.cl1max * ar_pow; // eq. 5d
    let cl1max = p.cl1max * (0.67 + 0.33 * (-(4.0 / p.aspect_ratio).powi(2)).exp()); // eq. 5e
    let rcl1 = s1_per_deg * (acl1_deg - p.a0_deg) - cl1max; // eq. 6c
    let n1 = 1.0 + cl1max / rcl1; // eq. 6d
    let tc = p.thickness_ratio;
    let f1 = 1.190 * (1.0 - tc * tc); // eq. 9
    let f2 = 0.65 + 0.35 * (-(9.0 / p.aspect_ratio).powf(2.3)).exp(); // eq. 9
    let g1 = 2.300 * (-(0.65 * tc).powf(0.90)).exp(); // eq. 10
    let g2 = 0.52 + 0.48 * (-(6.5 / p.aspect_ratio).powf(1.1)).exp(); // eq. 10
    let cl2max = f1 * f2; // eq. 8
    let cd2max = g1 * g2; // eq. 8
    let rcl2 = RCL2_BASE - cl2max; // eq. 11d
    let n2 = 1.0 + cl2max / rcl2; // eq. 11e
    AerodasDerived {
        a0_deg: p.a0_deg,
        acl1_deg,
        s1_per_deg,
        cl1max,
        acd1_deg,
        cd0: p.cd0,
        cd1max,
        cd1_exponent_m: p.cd1_exponent_m,
        rcl1,
        n1,
        cl2max,
        cd2max,
        rcl2,
        n2,
    }
}

fn validate_derived(d: &AerodasDerived) -> Result<(), AeroError> {
    require(
        d.rcl1 > 0.0,
        "rcl1",
        d.rcl1,
        "RCL1 = S1 (ACL1 - A0) - CL1max must be > 0 (eq. 6c): the linear lift line must pass above CL1max",
    )?;
    require(
        d.acl1_deg < 60.0,
        "acl1_deg",
        d.acl1_deg,
        "ACL1 after the AR correction must be < 60 deg",
    )?;
    require(
        d.acd1_deg < 80.0,
        "acd1_deg",
        d.acd1_deg,
        "ACD1 after the AR correction must be < 80 deg",
    )?;
    Ok(())
}

impl Aerodas {
    /// Validates the parameters, applies the aspect-ratio corrections and
    /// precomputes the model constants.
    pub fn new(params: AerodasParams) -> Result<Self, AeroError> {
        validate_inputs(&params)?;
        let d = derive(&params);
        validate_derived(&d)?;
        let model = Self { params, d };
        let cl1_at_92 = model.cl1(ACL2_ZERO_DEG);
        require(
            cl1_at_92 < 0.0,
            "cl1max",
            cl1_at_92,
            "the pre-stall lift CL1 (eq. 6a) must have fallen below 0 by 92 deg",
        )?;
        let cl2_at_acl1 = model.cl2(model.d.acl1_deg);
        require(
            cl2_at_acl1 <= model.d.cl1max,
            "cl1max",
            cl2_at_acl1,
            "CL2 at ACL1 (eq. 11b) must not exceed CL1max, else the lift curve jumps at ACL1",
        )?;
        Ok(model)
    }

    /// The input parameters.
    pub fn params(&self) -> &AerodasParams {
        &self.params
    }

    /// The aspect-ratio-corrected constants.
    pub fn derived(&self) -> &AerodasDerived {
        &self.d
    }

    /// Pre-stall lift CL1 for alpha >= A0 (eq. 6a), alpha in deg.
    pub fn cl1(&self, alpha_deg: f64) -> f64 {
        let d = &self.d;
        let x = alpha_deg - d.a0_deg;
        d.s1_per_deg * x - d.rcl1 * (x / (d.acl1_deg - d.a0_deg)).powf(d.n1)
    }

    /// Pre-stall drag CD1 (eq. 7a inside 2 A0 - ACD1 ..= ACD1, eq. 7b: 0
    /// outside), alpha in deg. |.|^M keeps non-integer M defined below A0.
    pub fn cd1(&self, alpha_deg: f64) -> f64 {
        let d = &self.d;
        if alpha_deg < 2.0 * d.a0_deg - d.acd1_deg || alpha_deg > d.acd1_deg {
            return 0.0;
        }
        let x = ((alpha_deg - d.a0_deg) / (d.acd1_deg - d.a0_deg)).abs();
        d.cd0 + (d.cd1max - d.cd0) * x.powf(d.cd1_exponent_m)
    }

    /// Post-stall lift CL2 for alpha >= A0 (eq. 11a: 0 below ACL1; eq. 11b
    /// up to 92 deg; eq. 11c above), alpha in deg.
    pub fn cl2(&self, alpha_deg: f64) -> f64 {
        let d = &self.d;
        if alpha_deg < d.acl1_deg {
            0.0
        } else if alpha_deg <= ACL2_ZERO_DEG {
            S2_PER_DEG * (alpha_deg - ACL2_ZERO_DEG)
                - d.rcl2 * ((ACL2_ZERO_DEG - alpha_deg) / CL2_HUMP_DEG).powf(d.n2)
        } else {
            S2_PER_DEG * (alpha_deg - ACL2_ZERO_DEG)
                + d.rcl2 * ((alpha_deg - ACL2_ZERO_DEG) / CL2_HUMP_DEG).powf(d.n2)
        }
    }

    /// Post-stall drag CD2 for alpha >= A0 (eq. 12a: 0 below ACD1; eq. 12b
    /// with the 2012 errata: CD1max + (CD2max - CD1max) sin(90 deg (alpha -
    /// ACD1) / (90 - ACD1))), alpha in deg.
    pub fn cd2(&self, alpha_deg: f64) -> f64 {
        let d = &self.d;
        if alpha_deg < d.acd1_deg {
            return 0.0;
        }
        let phase_deg = ACD2_DEG * (alpha_deg - d.acd1_deg) / (ACD2_DEG - d.acd1_deg);
        d.cd1max + (d.cd2max - d.cd1max) * phase_deg.to_radians().sin()
    }

    /// The post-stall lift branch alone, eq. 11b without the eq. 11a cut
    /// below ACL1, for A0 <= alpha <= 92 deg.
    fn cl2_uncut(&self, alpha_deg: f64) -> f64 {
        S2_PER_DEG * (alpha_deg - ACL2_ZERO_DEG)
            - self.d.rcl2 * ((ACL2_ZERO_DEG - alpha_deg) / CL2_HUMP_DEG).powf(self.d.n2)
    }

    /// The post-stall lift branch CL2 alone (eq. 11b with no eq. 11a cut and
    /// no CL1), at any `alpha_deg`, carried around the circle exactly as
    /// [`Self::coefficients_deg`] carries the combined curve (mirror about
    /// A0, reflection with sign change about 92 deg, stretched so that
    /// A0 + 180 maps to A0). The reverse-flow model blends into it.
    pub fn cl2_branch_deg(&self, alpha_deg: f64) -> f64 {
        let a0 = self.d.a0_deg;
        let beta_deg = wrap_angle_rad((alpha_deg - a0).to_radians()).to_degrees();
        let half_deg = a0 + beta_deg.abs();
        let sign = if beta_deg < 0.0 { -1.0 } else { 1.0 };
        if half_deg <= ACL2_ZERO_DEG {
            return sign * self.cl2_uncut(half_deg);
        }
        let stretch = (ACL2_ZERO_DEG - a0) / (a0 + 180.0 - ACL2_ZERO_DEG);
        -sign * self.cl2_uncut(ACL2_ZERO_DEG - (half_deg - ACL2_ZERO_DEG) * stretch)
    }

    /// Forward-quadrant lift, A0 <= alpha <= 92 deg: max(CL1, CL2).
    fn cl_forward(&self, alpha_deg: f64) -> f64 {
        self.cl1(alpha_deg).max(self.cl2(alpha_deg))
    }

    /// Forward-quadrant drag, A0 <= alpha <= 90 deg: max(CD1, CD2).
    fn cd_forward(&self, alpha_deg: f64) -> f64 {
        self.cd1(alpha_deg).max(self.cd2(alpha_deg))
    }

    /// Lift on the half circle A0 <= alpha <= A0 + 180 deg.
    fn cl_half(&self, alpha_deg: f64) -> f64 {
        if alpha_deg <= ACL2_ZERO_DEG {
            return self.cl_forward(alpha_deg);
        }
        let a0 = self.d.a0_deg;
        let stretch = (ACL2_ZERO_DEG - a0) / (a0 + 180.0 - ACL2_ZERO_DEG);
        -self.cl_forward(ACL2_ZERO_DEG - (alpha_deg - ACL2_ZERO_DEG) * stretch)
    }

    /// Drag on the half circle A0 <= alpha <= A0 + 180 deg.
    fn cd_half(&self, alpha_deg: f64) -> f64 {
        if alpha_deg <= ACD2_DEG {
            return self.cd_forward(alpha_deg);
        }
        let a0 = self.d.a0_deg;
        let stretch = (ACD2_DEG - a0) / (a0 + 180.0 - ACD2_DEG);
        self.cd_forward(ACD2_DEG - (alpha_deg - ACD2_DEG) * stretch)
    }

    /// Coefficients at any `alpha_deg` (wrapped to the circle).
    pub fn coefficients_deg(&self, alpha_deg: f64) -> SectionCoefficients {
        let a0 = self.d.a0_deg;
        // beta = alpha - A0 wrapped to (-180, 180]; the negative side mirrors.
        let beta_deg = wrap_angle_rad((alpha_deg - a0).to_radians()).to_degrees();
        let alpha_half_deg = a0 + beta_deg.abs();
        let sign = if beta_deg < 0.0 { -1.0 } else { 1.0 };
        SectionCoefficients {
            cl: sign * self.cl_half(alpha_half_deg),
            cd: self.cd_half(alpha_half_deg),
        }
    }
}

impl SectionModel for Aerodas {
    fn coefficients(&self, alpha_rad: f64, _reynolds: f64) -> SectionCoefficients {
        self.coefficients_deg(alpha_rad.to_degrees())
    }
}
