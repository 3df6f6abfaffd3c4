//! The rotor model: precomputed mesh, load integration (thesis Eqs. 9-12) and inflow coupling.

use super::bet::{AirConstants, ElementSolution, element_loads};
use super::fast_math::wrap_pi;
use super::inflow::bem::{BemElement, BemWarmStart, solve_bem_element_warm};
use super::inflow::uniform::solve_uniform_loads;
use super::inflow::{Inflow, InflowState};
use super::kinematics::AzimuthKinematics;
use super::tip_loss::prandtl_loss_factor;
use super::{BladeGeometry, RotorError};
use crate::aero::SectionModel;
use nalgebra::Vector3;
use std::f64::consts::TAU;
use std::sync::Arc;

#[path = "element_chunk.rs"]
mod element_chunk;
#[path = "flap_loads.rs"]
mod flap_loads;
pub use flap_loads::{DynamicLoads, MIN_DYNAMIC_AZIMUTHS, SteadyRotor};

/// Integration mesh of the rotor disc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RotorMesh {
    /// Number of radial NODES (>= 2), equally spaced from the root cut-out to the tip
    /// inclusive; the trapezoidal rule integrates over them (`elements - 1` intervals).
    pub elements: usize,
    /// Number of azimuth stations N_psi (>= 1), psi_k = 2 pi k / N_psi.
    pub azimuths: usize,
}

/// One airfoil over the radial range `[r_from_m, r_to_m]` (inclusive). Where ranges overlap the
/// first listed wins.
#[derive(Clone, Debug)]
pub struct AirfoilSpan {
    /// Inner radius, m.
    pub r_from_m: f64,
    /// Outer radius, m.
    pub r_to_m: f64,
    /// Section model used on this range.
    pub section: Arc<dyn SectionModel>,
}

/// Flight condition of the rotor for one load evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorOperatingPoint {
    /// Hub velocity relative to the air (wind already subtracted), rotor frame, m/s.
    pub velocity_air_rotor_mps: Vector3<f64>,
    /// Body angular rate expressed in the rotor frame, rad/s.
    pub body_rates_rotor_radps: Vector3<f64>,
    /// Rotor speed Omega relative to the body about z_r, rad/s (> 0 is the design sense; any finite value works).
    pub rotor_speed_radps: f64,
    /// Collective pitch = blade pitch at the root cut-out, rad.
    pub collective_rad: f64,
    /// Air density, kg/m^3 (> 0).
    pub density_kgpm3: f64,
    /// Air dynamic viscosity, Pa s (> 0).
    pub viscosity_pas: f64,
}

impl RotorOperatingPoint {
    /// Checks that every input is finite and density and viscosity are positive.
    pub fn validate(&self) -> Result<(), RotorError> {
        let bad = |field, value, reason| {
            Err(RotorError::InvalidOperatingPoint {
                field,
                value,
                reason,
            })
        };
        for (field, v) in [
            ("velocity_air_rotor_mps.x", self.velocity_air_rotor_mps.x),
            ("velocity_air_rotor_mps.y", self.velocity_air_rotor_mps.y),
            ("velocity_air_rotor_mps.z", self.velocity_air_rotor_mps.z),
            ("body_rates_rotor_radps.x", self.body_rates_rotor_radps.x),
            ("body_rates_rotor_radps.y", self.body_rates_rotor_radps.y),
            ("body_rates_rotor_radps.z", self.body_rates_rotor_radps.z),
            ("rotor_speed_radps", self.rotor_speed_radps),
            ("collective_rad", self.collective_rad),
        ] {
            if !v.is_finite() {
                return bad(field, v, "finite");
            }
        }
        if !(self.density_kgpm3.is_finite() && self.density_kgpm3 > 0.0) {
            return bad("density_kgpm3", self.density_kgpm3, "finite and > 0");
        }
        if !(self.viscosity_pas.is_finite() && self.viscosity_pas > 0.0) {
            return bad("viscosity_pas", self.viscosity_pas, "finite and > 0");
        }
        Ok(())
    }

    /// True when every azimuth sees the same flow: zero in-plane velocity and zero in-plane body rates.
    pub fn is_axisymmetric(&self) -> bool {
        let v = &self.velocity_air_rotor_mps;
        let w = &self.body_rates_rotor_radps;
        v.x == 0.0 && v.y == 0.0 && w.x == 0.0 && w.y == 0.0
    }

    fn air(&self) -> AirConstants {
        AirConstants {
            half_density_kgpm3: 0.5 * self.density_kgpm3,
            density_over_viscosity_spm2: self.density_kgpm3 / self.viscosity_pas,
        }
    }
}

/// Rotor loads about the hub, rotor frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorLoads {
    /// Aerodynamic force on the rotor, rotor frame, N (x, y: in-plane H and Y forces; z: thrust).
    pub force_rotor_n: Vector3<f64>,
    /// Aerodynamic moment about the hub, rotor frame, N m (x, y: hub roll/pitch moments; z: shaft torque).
    pub moment_rotor_nm: Vector3<f64>,
    /// Thrust = F_z, along the shaft (up), N.
    pub thrust_n: f64,
    /// Shaft torque Q = M_z, N m; positive accelerates the rotor (dOmega/dt = Q / Izz); 0 in autorotation.
    pub torque_nm: f64,
    /// Q Omega, W: positive when the air drives the rotor (power extracted from the air).
    pub power_w: f64,
    /// Induced velocity, m/s (downward through the disc positive): the uniform value, or for BEM the
    /// mean over the blade elements weighted by radius and span (annulus-area weighted); 0 for `Inflow::None`.
    pub induced_velocity_mps: f64,
    /// Inflow iterations: residual evaluations (BET integrations) for Uniform; the maximum number of
    /// residual evaluations over the elements for Bem; 0 for None.
    pub inflow_iterations: u32,
    /// Smallest chord Reynolds number of the elements with flow (U > 0) in this evaluation
    /// (`f64::INFINITY` if no element has flow). Compare with [`RotorModel::reynolds_table_range`]:
    /// below it the section tables are clamped (the plant records a `re_clamped` event).
    pub reynolds_min: f64,
    /// Largest chord Reynolds number of the elements in this evaluation (0 if none has flow).
    pub reynolds_max: f64,
}

/// State of one blade element at one azimuth (for plots and the `rotor-loads` command).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementSample {
    /// Radius, m.
    pub r_m: f64,
    /// Azimuth, rad.
    pub psi_rad: f64,
    /// Velocities, angles, coefficients, induction and loads of the element.
    pub element: ElementSolution,
}

/// A rotor ready to evaluate: geometry, mesh, inflow model and per-node precomputed data.
#[derive(Clone, Debug)]
pub struct RotorModel {
    geometry: BladeGeometry,
    mesh: RotorMesh,
    inflow: Inflow,
    tip_loss: bool,
    r_m: Vec<f64>,
    chord_m: Vec<f64>,
    twist_rad: Vec<f64>,
    /// The per-node data of the hot loop, padded (see [`element_chunk::HotNodes`]).
    nodes: element_chunk::HotNodes,
    weight_m: Vec<f64>,
    sections: Vec<Arc<dyn SectionModel>>,
    /// Maximal runs of consecutive nodes sharing one section model.
    section_runs: Vec<SectionRun>,
    psi_rad: Vec<f64>,
    cos_psi: Vec<f64>,
    sin_psi: Vec<f64>,
    /// Flapping hub and its per-node data (default: rigid blades).
    dynamics: flap_loads::RotorDynamics,
}

/// Nodes `start..end` use `section`.
#[derive(Clone, Debug)]
struct SectionRun {
    start: usize,
    end: usize,
    section: Arc<dyn SectionModel>,
}

/// Groups consecutive nodes with the same section model (pointer identity).
fn section_runs(sections: &[Arc<dyn SectionModel>]) -> Vec<SectionRun> {
    let mut runs: Vec<SectionRun> = Vec::new();
    for (i, section) in sections.iter().enumerate() {
        match runs.last_mut() {
            Some(run) if Arc::ptr_eq(&run.section, section) => run.end = i + 1,
            _ => runs.push(SectionRun {
                start: i,
                end: i + 1,
                section: Arc::clone(section),
            }),
        }
    }
    runs
}

/// Elements looked up together in the hot loop (stack buffers, no allocation).
pub(super) const LOOKUP_CHUNK: usize = 32;

#[derive(Clone, Copy, Debug)]
struct Sums {
    force_n: Vector3<f64>,
    moment_nm: Vector3<f64>,
    induced_area_weighted: f64,
    area_weight: f64,
    max_evaluations: u32,
    /// Extremes of the element Reynolds numbers with flow: [min, max].
    reynolds_extremes: [f64; 2],
}

impl Default for Sums {
    fn default() -> Self {
        Self {
            force_n: Vector3::zeros(),
            moment_nm: Vector3::zeros(),
            induced_area_weighted: 0.0,
            area_weight: 0.0,
            max_evaluations: 0,
            reynolds_extremes: [f64::INFINITY, 0.0],
        }
    }
}

/// `extremes` = [min, max] widened by `reynolds` if the element has flow (a select, no branch).
#[inline(always)]
fn widen_reynolds(extremes: &mut [f64; 2], reynolds: f64) {
    let for_min = if reynolds > 0.0 {
        reynolds
    } else {
        f64::INFINITY
    };
    extremes[0] = extremes[0].min(for_min);
    extremes[1] = extremes[1].max(reynolds);
}

impl RotorModel {
    /// Builds a rotor with airfoils given per radial range; every node must be covered.
    pub fn new(
        geometry: BladeGeometry,
        mesh: RotorMesh,
        inflow: Inflow,
        tip_loss: bool,
        airfoils: Vec<AirfoilSpan>,
    ) -> Result<Self, RotorError> {
        geometry.validate()?;
        validate_mesh(&mesh)?;
        for span in &airfoils {
            if !(span.r_from_m.is_finite()
                && span.r_to_m.is_finite()
                && span.r_from_m <= span.r_to_m)
            {
                return Err(RotorError::InvalidAirfoilSpan {
                    r_from_m: span.r_from_m,
                    r_to_m: span.r_to_m,
                    reason: "finite with r_from_m <= r_to_m",
                });
            }
        }
        let n = mesh.elements;
        let h_m = geometry.span_m() / (n - 1) as f64;
        let r_m: Vec<f64> = (0..n)
            .map(|i| {
                if i == n - 1 {
                    geometry.radius_m
                } else {
                    geometry.root_cutout_m + h_m * i as f64
                }
            })
            .collect();
        let weight_m = (0..n)
            .map(|i| if i == 0 || i == n - 1 { 0.5 * h_m } else { h_m })
            .collect();
        let sections = r_m
            .iter()
            .map(|&r| section_at(&airfoils, r))
            .collect::<Result<Vec<_>, _>>()?;
        let weight_m: Vec<f64> = weight_m;
        let psi_rad: Vec<f64> = (0..mesh.azimuths)
            .map(|k| TAU * k as f64 / mesh.azimuths as f64)
            .collect();
        let chord_m: Vec<f64> = r_m.iter().map(|&r| geometry.chord_m(r)).collect();
        let twist_rad: Vec<f64> = r_m.iter().map(|&r| geometry.twist_offset_rad(r)).collect();
        Ok(Self {
            nodes: element_chunk::HotNodes::new(&r_m, &chord_m, &twist_rad, &weight_m, None),
            chord_m,
            twist_rad,
            cos_psi: psi_rad.iter().map(|p| p.cos()).collect(),
            sin_psi: psi_rad.iter().map(|p| p.sin()).collect(),
            geometry,
            mesh,
            inflow,
            tip_loss,
            r_m,
            weight_m,
            section_runs: section_runs(&sections),
            sections,
            psi_rad,
            dynamics: flap_loads::RotorDynamics::default(),
        })
    }

    /// Builds a rotor with one airfoil over the whole span.
    pub fn with_single_airfoil(
        geometry: BladeGeometry,
        mesh: RotorMesh,
        inflow: Inflow,
        tip_loss: bool,
        section: Arc<dyn SectionModel>,
    ) -> Result<Self, RotorError> {
        let span = AirfoilSpan {
            r_from_m: geometry.root_cutout_m,
            r_to_m: geometry.radius_m,
            section,
        };
        Self::new(geometry, mesh, inflow, tip_loss, vec![span])
    }

    /// Reynolds numbers every section table covers: the intersection of the sections'
    /// [`SectionModel::reynolds_range`] (`None` if no section is Re-dependent). Conservative with
    /// several tables of different ranges: an element inside its own table but outside another's
    /// counts as clamped. Outside it (see [`RotorLoads::reynolds_min`]) lookups are clamped.
    pub fn reynolds_table_range(&self) -> Option<(f64, f64)> {
        self.section_runs
            .iter()
            .filter_map(|run| run.section.reynolds_range())
            .reduce(|(lo_a, hi_a), (lo_b, hi_b)| (lo_a.max(lo_b), hi_a.min(hi_b)))
    }

    /// The blade geometry.
    pub fn geometry(&self) -> &BladeGeometry {
        &self.geometry
    }

    /// The integration mesh.
    pub fn mesh(&self) -> RotorMesh {
        self.mesh
    }

    /// The inflow model.
    pub fn inflow(&self) -> Inflow {
        self.inflow
    }

    /// Whether Prandtl tip/root losses are applied.
    pub fn tip_loss(&self) -> bool {
        self.tip_loss
    }

    /// Radii of the radial nodes, m.
    pub fn node_radii_m(&self) -> &[f64] {
        &self.r_m
    }

    /// Trapezoid weights of the radial nodes, m (sum = span).
    pub fn node_weights_m(&self) -> &[f64] {
        &self.weight_m
    }

    /// Rotor loads at `op`; uses the single-azimuth fast path when the flow is axisymmetric.
    /// `state` warm-starts the uniform inflow solve and is updated on success.
    pub fn loads(
        &self,
        op: &RotorOperatingPoint,
        state: &mut InflowState,
    ) -> Result<RotorLoads, RotorError> {
        self.evaluate(op, state, !op.is_axisymmetric(), None)
    }

    /// As [`Self::loads`] but always integrating over every azimuth station (for tests and benches).
    pub fn loads_general_path(
        &self,
        op: &RotorOperatingPoint,
        state: &mut InflowState,
    ) -> Result<RotorLoads, RotorError> {
        self.evaluate(op, state, true, None)
    }

    /// Loads plus the state of every element (azimuth-major: all radii at psi_0, then psi_1, ...).
    pub fn loads_with_distribution(
        &self,
        op: &RotorOperatingPoint,
        state: &mut InflowState,
    ) -> Result<(RotorLoads, Vec<ElementSample>), RotorError> {
        let mut samples = Vec::with_capacity(self.mesh.elements * self.mesh.azimuths);
        let general = !op.is_axisymmetric();
        let loads = self.evaluate(op, state, general, Some(&mut samples))?;
        if !general {
            let first: Vec<ElementSample> = samples.clone();
            for &psi in &self.psi_rad[1..] {
                samples.extend(first.iter().map(|s| ElementSample { psi_rad: psi, ..*s }));
            }
        }
        Ok((loads, samples))
    }

    fn evaluate(
        &self,
        op: &RotorOperatingPoint,
        state: &mut InflowState,
        general: bool,
        samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<RotorLoads, RotorError> {
        if self.has_dynamic_states() {
            // Flapping or dynamic inflow: the loads of the settled states.
            return self.steady_dynamic_loads(op, state).map(|s| s.loads);
        }
        op.validate()?;
        let (sums, vi_mps, iterations) = match self.inflow {
            Inflow::None => (self.integrate_with_vi(op, general, 0.0, samples)?, 0.0, 0),
            // Pitt-Peters returned above; its quasi-static limit is the uniform model.
            Inflow::Uniform | Inflow::PittPeters => {
                self.solve_uniform_inflow(op, state, general, samples)?
            }
            Inflow::Bem => {
                let sums = self.integrate_bem(op, general, &mut state.bem, samples)?;
                let vi = if sums.area_weight > 0.0 {
                    sums.induced_area_weighted / sums.area_weight
                } else {
                    0.0
                };
                (sums, vi, sums.max_evaluations)
            }
        };
        Ok(RotorLoads {
            force_rotor_n: sums.force_n,
            moment_rotor_nm: sums.moment_nm,
            thrust_n: sums.force_n.z,
            torque_nm: sums.moment_nm.z,
            power_w: sums.moment_nm.z * op.rotor_speed_radps,
            induced_velocity_mps: vi_mps,
            inflow_iterations: iterations,
            reynolds_min: sums.reynolds_extremes[0],
            reynolds_max: sums.reynolds_extremes[1],
        })
    }

    fn solve_uniform_inflow(
        &self,
        op: &RotorOperatingPoint,
        state: &mut InflowState,
        general: bool,
        samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<(Sums, f64, u32), RotorError> {
        let reuse_last_trial = samples.is_none();
        solve_uniform_loads(
            op,
            self.geometry.disc_area_m2(),
            state,
            |vi| {
                let sums = self.integrate_with_vi(op, general, vi, None).ok()?;
                Some((sums, sums.force_n.z))
            },
            reuse_last_trial,
            |vi| self.integrate_with_vi(op, general, vi, samples),
        )
    }

    fn integrate_with_vi(
        &self,
        op: &RotorOperatingPoint,
        general: bool,
        vi_mps: f64,
        samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<Sums, RotorError> {
        let air = op.air();
        let theta0 = op.collective_rad;
        let g = &self.geometry;
        let bet = |i: usize, ut0: f64, up0: f64| {
            let mut s = element_loads(
                &*self.sections[i],
                &air,
                self.chord_m[i],
                theta0 + self.twist_rad[i],
                ut0,
                up0 - vi_mps,
            );
            s.induced_velocity_mps = vi_mps;
            s.axial_induction = if up0 != 0.0 { vi_mps / up0 } else { 0.0 };
            s
        };
        // Two loops rather than a branch inside one: the optimiser would otherwise evaluate the
        // (speculatable) sin of the loss factor even when tip loss is off.
        if !self.tip_loss && samples.is_none() {
            if let Some(sums) = self.integrate_lean(op, general, vi_mps) {
                return Ok(sums);
            }
            // A non-finite load: fall through to the instrumented loop, which names the element.
        }
        if self.tip_loss {
            let eval = |i: usize, ut0: f64, up0: f64| {
                let mut s = bet(i, ut0, up0);
                let f = prandtl_loss_factor(
                    g.blades,
                    g.radius_m,
                    g.root_cutout_m,
                    self.r_m[i],
                    s.phi_rad,
                );
                s.loss_factor = f;
                s.fn_npm *= f;
                s.ft_npm *= f;
                Ok((s, 0))
            };
            self.integrate(op, general, eval, samples)
        } else {
            self.integrate(
                op,
                general,
                |i, ut0, up0| Ok((bet(i, ut0, up0), 0)),
                samples,
            )
        }
    }

    /// The hot path: inflow None/Uniform, no tip loss, no samples. Same arithmetic as
    /// [`element_loads`] in a loop the optimiser can keep in registers. `None` if a load is not finite.
    fn integrate_lean(&self, op: &RotorOperatingPoint, general: bool, vi_mps: f64) -> Option<Sums> {
        let air = op.air();
        let stations = if general { self.mesh.azimuths } else { 1 };
        let mut sums = Sums::default();
        let theta0 = wrap_pi(op.collective_rad);
        let mut scratch = element_chunk::ChunkScratch::new();
        for k in 0..stations {
            let (cos_psi, sin_psi) = (self.cos_psi[k], self.sin_psi[k]);
            let kin = AzimuthKinematics::new(
                &op.velocity_air_rotor_mps,
                &op.body_rates_rotor_radps,
                op.rotor_speed_radps,
                cos_psi,
                sin_psi,
            );
            let flow = element_chunk::StationFlow {
                ut_hub_mps: kin.ut_hub_mps,
                ut_per_m_radps: kin.ut_per_m_radps,
                up_hub_mps: kin.up_hub_mps - vi_mps,
                up_per_m_radps: kin.up_per_m_radps,
                ..Default::default()
            };
            let acc = self.accumulate_station::<false>(
                theta0,
                &flow,
                &air,
                &mut scratch,
                &mut sums.reynolds_extremes,
            );
            let [s_fn, s_ft, s_rfn, s_rft, _, _] = acc;
            sums.force_n += Vector3::new(sin_psi * s_ft, -cos_psi * s_ft, s_fn);
            sums.moment_nm += Vector3::new(-sin_psi * s_rfn, cos_psi * s_rfn, s_rft);
        }
        sums.induced_area_weighted = vi_mps;
        sums.area_weight = 1.0;
        let sums = self.scale_sums(sums, general);
        (sums
            .force_n
            .iter()
            .chain(sums.moment_nm.iter())
            .all(|v| v.is_finite()))
        .then_some(sums)
    }

    fn scale_sums(&self, mut sums: Sums, general: bool) -> Sums {
        let blades = f64::from(self.geometry.blades);
        if general {
            let scale = blades / self.mesh.azimuths as f64;
            sums.force_n *= scale;
            sums.moment_nm *= scale;
        } else {
            sums.force_n = Vector3::new(0.0, 0.0, blades * sums.force_n.z);
            sums.moment_nm = Vector3::new(0.0, 0.0, blades * sums.moment_nm.z);
        }
        sums
    }

    fn integrate_bem(
        &self,
        op: &RotorOperatingPoint,
        general: bool,
        warm: &mut BemWarmStart,
        samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<Sums, RotorError> {
        let air = op.air();
        let g = &self.geometry;
        let mut solve = 0;
        let eval = |i: usize, psi_rad: f64, ut0: f64, up0: f64| {
            let el = BemElement {
                section: &*self.sections[i],
                r_m: self.r_m[i],
                psi_rad,
                chord_m: self.chord_m[i],
                theta_rad: op.collective_rad + self.twist_rad[i],
                blades: g.blades,
                radius_m: g.radius_m,
                root_cutout_m: g.root_cutout_m,
                tip_loss: self.tip_loss,
            };
            solve += 1;
            solve_bem_element_warm(&el, &air, ut0, up0, warm.element(solve - 1))
        };
        self.integrate_psi(op, general, eval, samples)
    }

    fn integrate<E>(
        &self,
        op: &RotorOperatingPoint,
        general: bool,
        mut eval: E,
        samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<Sums, RotorError>
    where
        E: FnMut(usize, f64, f64) -> Result<(ElementSolution, u32), RotorError>,
    {
        self.integrate_psi(op, general, |i, _psi, ut0, up0| eval(i, ut0, up0), samples)
    }

    /// Trapezoid over the radial nodes, sum over azimuth, times N_b / N_psi (thesis Eq. 11).
    fn integrate_psi<E>(
        &self,
        op: &RotorOperatingPoint,
        general: bool,
        mut eval: E,
        mut samples: Option<&mut Vec<ElementSample>>,
    ) -> Result<Sums, RotorError>
    where
        E: FnMut(usize, f64, f64, f64) -> Result<(ElementSolution, u32), RotorError>,
    {
        let stations = if general { self.mesh.azimuths } else { 1 };
        let mut sums = Sums::default();
        for k in 0..stations {
            let (cos_psi, sin_psi) = (self.cos_psi[k], self.sin_psi[k]);
            let kin = AzimuthKinematics::new(
                &op.velocity_air_rotor_mps,
                &op.body_rates_rotor_radps,
                op.rotor_speed_radps,
                cos_psi,
                sin_psi,
            );
            let (mut s_fn, mut s_ft, mut s_rfn, mut s_rft) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..self.r_m.len() {
                let r = self.r_m[i];
                let (sol, evaluations) = eval(i, self.psi_rad[k], kin.ut_mps(r), kin.up_mps(r))?;
                if !(sol.fn_npm.is_finite() && sol.ft_npm.is_finite()) {
                    return Err(RotorError::NonFiniteLoads {
                        r_m: r,
                        alpha_rad: sol.alpha_rad,
                    });
                }
                let w = self.weight_m[i];
                s_fn += w * sol.fn_npm;
                s_ft += w * sol.ft_npm;
                s_rfn += w * r * sol.fn_npm;
                s_rft += w * r * sol.ft_npm;
                if let Some(out) = samples.as_deref_mut() {
                    out.push(sample(r, self.psi_rad[k], &sol));
                }
                sums.induced_area_weighted += w * r * sol.induced_velocity_mps;
                sums.area_weight += w * r;
                sums.max_evaluations = sums.max_evaluations.max(evaluations);
                widen_reynolds(&mut sums.reynolds_extremes, sol.reynolds);
            }
            sums.force_n += Vector3::new(sin_psi * s_ft, -cos_psi * s_ft, s_fn);
            sums.moment_nm += Vector3::new(-sin_psi * s_rfn, cos_psi * s_rfn, s_rft);
        }
        Ok(self.scale_sums(sums, general))
    }
}

fn sample(r_m: f64, psi_rad: f64, s: &ElementSolution) -> ElementSample {
    ElementSample {
        r_m,
        psi_rad,
        element: *s,
    }
}

fn validate_mesh(mesh: &RotorMesh) -> Result<(), RotorError> {
    if mesh.elements < 2 {
        return Err(RotorError::InvalidMesh {
            field: "elements",
            value: mesh.elements,
            reason: "at least 2 radial nodes (root and tip)",
        });
    }
    if mesh.azimuths < 1 {
        return Err(RotorError::InvalidMesh {
            field: "azimuths",
            value: mesh.azimuths,
            reason: "at least 1",
        });
    }
    Ok(())
}

fn section_at(airfoils: &[AirfoilSpan], r_m: f64) -> Result<Arc<dyn SectionModel>, RotorError> {
    airfoils
        .iter()
        .find(|s| s.r_from_m <= r_m && r_m <= s.r_to_m)
        .map(|s| Arc::clone(&s.section))
        .ok_or(RotorError::AirfoilGap { r_m })
}
