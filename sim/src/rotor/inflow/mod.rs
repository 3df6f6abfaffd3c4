//! Inflow models: none (the thesis's BET), uniform momentum theory, blade-element momentum.

pub mod bem;
pub mod momentum;
pub mod pitt_peters;
pub mod uniform;

/// Which induced-velocity model the rotor uses.
///
/// Tip loss (`RotorModel`'s `tip_loss` flag): with `None` and `Uniform` the Prandtl factor F
/// (from each element's own phi) multiplies the element loads; with `Bem` it enters the annular
/// momentum equations, as BEM codes do. `Uniform` uses the full disc area pi R^2 in momentum
/// theory (not the annulus), as Leishman does; with a root cut-out e its v_i is therefore lower
/// than BEM's annulus-mean value by about (1 - e^2/R^2) in the lightly loaded limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Inflow {
    /// No induced velocity (v_i = 0): the thesis's blade-element theory.
    #[default]
    None,
    /// One induced velocity over the whole disc from momentum theory (see [`momentum`]),
    /// iterated with the BET thrust (see [`uniform`]).
    Uniform,
    /// Annular blade-element momentum per element and azimuth (see [`bem`]).
    Bem,
    /// Three-state Pitt-Peters dynamic inflow, integrated in time (see [`pitt_peters`]).
    PittPeters,
}

/// Warm-start memory of the uniform-inflow and BEM solves, owned by the caller and passed to
/// every load evaluation (one per rotor). Other inflow models leave it untouched.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct InflowState {
    /// Last converged uniform induced velocity, m/s (downward through the disc positive).
    pub induced_velocity_mps: f64,
    /// Last secant estimate of d(residual)/d(v_i), dimensionless (0 = unknown: a cold start
    /// takes the fixed-point step).
    pub residual_slope: f64,
    /// Each BEM element's last converged inflow angle (see [`bem::BemWarmStart`]).
    pub bem: bem::BemWarmStart,
}

/// Warm starts of the uniform-inflow solve for the stages of a fixed-step integrator. Each
/// stage starts from the solution of the stage before it (as a plain [`InflowState`] would),
/// shifted by the change between those two stages in the previous step: the stages of a step
/// sit at fixed offsets along the step, and over one step that pattern changes by a
/// second-order amount, while a change of the inputs from one step to the next (a turbulence
/// sample) is already in the previous stage's solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageInflow<const STAGES: usize> {
    /// Per stage: its induced velocity minus the previous stage's, the last time both solved,
    /// m/s (NaN before that).
    offset_mps: [f64; STAGES],
    /// The induced velocity of the stage solved last, m/s (NaN before any).
    last_mps: f64,
}

impl<const STAGES: usize> Default for StageInflow<STAGES> {
    fn default() -> Self {
        Self {
            offset_mps: [f64::NAN; STAGES],
            last_mps: f64::NAN,
        }
    }
}

impl<const STAGES: usize> StageInflow<STAGES> {
    /// Turns `state`, the state the stage before ended with, into the warm start of stage
    /// `stage` (0-based): its induced velocity shifted by the stage's last offset (none for
    /// the first stage, or before the stage has an offset).
    pub fn shift_for_stage(&self, stage: usize, state: &mut InflowState) {
        let offset = self.offset_mps[stage];
        if stage > 0 && offset.is_finite() {
            state.induced_velocity_mps += offset;
        }
    }

    /// Records the state stage `stage` ended with.
    pub fn record(&mut self, stage: usize, state: &InflowState) {
        let vi = state.induced_velocity_mps;
        if stage > 0 {
            self.offset_mps[stage] = vi - self.last_mps;
        }
        self.last_mps = vi;
    }
}
