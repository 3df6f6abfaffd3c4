//! Airfoil section coefficients: the [`SectionModel`] trait and its
//! implementations (polar tables, the AERODAS closed-form model).
//!
//! Angles of attack cover the full circle: any `alpha_rad` is accepted and
//! wrapped to (-pi, pi], so reverse flow (|alpha| > 90 deg) is a normal input.
//!
//! Implementations: [`LinearSection`] (test double), [`PolarTable`] (CSV or
//! generated tables, Re-dependent), [`Aerodas`] (Spera's closed-form model),
//! [`AerodasReverseFlow`] (AERODAS with the reverse-flow lift of the
//! generated tables), and named built-ins through [`builtin`].

mod aerodas;
mod builtin;
mod error;
mod grid;
mod reverse_flow;
mod table;

pub use aerodas::{Aerodas, AerodasDerived, AerodasParams};
pub use builtin::{
    BuiltinInfo, NACA0012_PARAMS, TABULATION_STEP_DEG, builtin, builtin_info, builtin_metadata,
    builtin_names, builtin_table, tabulate,
};
pub use error::AeroError;
pub use reverse_flow::{
    AerodasReverseFlow, REVERSE_DROP_DEG, REVERSE_DROP_FRACTION, REVERSE_JOIN_MAX_DEG,
    REVERSE_JOIN_MIN_DEG, REVERSE_ROUNDING, REVERSE_SLOPE_FACTOR, REVERSE_SLOPE_MAX_PER_DEG,
    REVERSE_SLOPE_MIN_PER_DEG, REVERSE_STALL_DEG, ReverseFlowLift, reverse_theta_deg,
};
pub use table::{PolarNodes, PolarTable};

/// Lift and drag coefficients of a 2-D section (dimensionless).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionCoefficients {
    /// Lift coefficient, perpendicular to the relative wind.
    pub cl: f64,
    /// Drag coefficient, along the relative wind (positive).
    pub cd: f64,
}

/// A 2-D airfoil section: (cl, cd) as a function of angle of attack and Reynolds number.
pub trait SectionModel: Send + Sync + std::fmt::Debug {
    /// Coefficients at `alpha_rad` (any value; wrapped to (-pi, pi]) and chord
    /// Reynolds number `reynolds` (> 0). Never NaN for finite inputs.
    fn coefficients(&self, alpha_rad: f64, reynolds: f64) -> SectionCoefficients;

    /// Coefficients for many `(alpha_rad[j], reynolds[j])` pairs into `out[j]`
    /// (all three slices of one length). Same values as [`Self::coefficients`];
    /// implementations override it to save a dynamic call per element.
    fn coefficients_batch(
        &self,
        alpha_rad: &[f64],
        reynolds: &[f64],
        out: &mut [SectionCoefficients],
    ) {
        for ((o, &a), &re) in out.iter_mut().zip(alpha_rad).zip(reynolds) {
            *o = self.coefficients(a, re);
        }
    }

    /// Reynolds numbers the model's data cover, `(lowest, highest)`; outside
    /// it the model clamps Re (uses the nearest polar), and the plant records
    /// a `re_clamped` event. `None` (the default): valid at every Re.
    fn reynolds_range(&self) -> Option<(f64, f64)> {
        None
    }
}

/// Wraps an angle in radians to (-pi, pi].
#[inline]
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if angle_rad > -PI && angle_rad <= PI {
        return angle_rad;
    }
    let wrapped = (angle_rad + PI).rem_euclid(TAU) - PI;
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

/// Linear lift slope with constant drag, `cl = cl_alpha * alpha` (alpha wrapped),
/// `cd = cd0`: thin-airfoil theory without stall. A test double for rotor code
/// whose integrals must be computable by hand; not a model of a real airfoil.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSection {
    /// Lift-curve slope, per radian (2 pi for thin-airfoil theory).
    pub cl_alpha_per_rad: f64,
    /// Constant drag coefficient.
    pub cd0: f64,
}

impl SectionModel for LinearSection {
    fn coefficients(&self, alpha_rad: f64, _reynolds: f64) -> SectionCoefficients {
        SectionCoefficients {
            cl: self.cl_alpha_per_rad * wrap_angle_rad(alpha_rad),
            cd: self.cd0,
        }
    }
}
