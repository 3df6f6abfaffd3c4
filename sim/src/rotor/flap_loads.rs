//! Blade-element loads of a rotor with flapping blades or Pitt-Peters inflow, and the rates of
//! the rotor's own states (flapping in [`crate::rotor::flap`], inflow in
//! [`crate::rotor::inflow::pitt_peters`]).
//!
//! At each azimuth station the blade has the flap angle `beta` and rate `beta'` of the
//! multiblade states. For an element outboard of the hinge (`r > e`):
//! `U_p = U_p,hub - v_i(r, psi) - (r - e) beta' + beta (v . e_r)` (the flapping velocity and the
//! radial flow seen by the coned blade), the pitch falls by `tan(delta3)(beta - beta_p)`, and
//! the normal force acts along the flapped blade's normal `z_r - beta e_r`, which tilts the
//! thrust with the tip-path plane. The hub receives from each blade the moment of its hinge:
//! `-e_t (K (beta - beta_p) + C beta' - M_stop + e (F_z - S_b beta''))` (spring, damper, stops
//! and the hinge shear at the offset, `F_z` the blade's aerodynamic normal force), plus the
//! moments of the elements inboard of the hinge, which are part of the hub; the shaft torque is
//! that of the element tangential forces, as for rigid blades.

use super::RotorModel;
use super::element_chunk::{ChunkScratch, HotNodes, StationFlow};
use crate::rotor::fast_math::wrap_pi;
use crate::rotor::flap::{
    Harmonics, RotorDofs, blade_flap, flap_accelerations, rotating_flap_acceleration,
    stop_moment_nm,
};
use crate::rotor::hub::FlapHub;
use crate::rotor::inflow::pitt_peters::{InflowForcing, inflow_rates_mps2};
use crate::rotor::inflow::uniform::solve_uniform_loads;
use crate::rotor::kinematics::AzimuthKinematics;
use crate::rotor::{Inflow, InflowState, RotorError, RotorLoads, RotorOperatingPoint};
use nalgebra::{SVector, Vector3};
use std::f64::consts::TAU;

/// The flapping hub of a rotor (none: rigid blades); its per-node data are in [`HotNodes`].
#[derive(Clone, Debug, Default)]
pub struct RotorDynamics {
    hub: Option<FlapHub>,
}

/// Loads and state rates of one evaluation of a rotor with its own states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicLoads {
    /// Loads on the hub (after the aerodynamic fraction), rotor frame.
    pub loads: RotorLoads,
    /// Time derivative of every field of the rotor's states (flap angles: rad/s, flap rates:
    /// rad/s^2, inflow: m/s^2).
    pub rates: RotorDofs,
}

/// Steady state of a rotor's own states at a fixed operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyRotor {
    /// Loads at the steady state.
    pub loads: RotorLoads,
    /// The settled flapping and inflow states.
    pub dofs: RotorDofs,
    /// Rotor revolutions integrated to settle.
    pub revolutions: u32,
}

/// Sums over the azimuth stations of one evaluation (before the blade-count scaling).
#[derive(Clone, Copy, Debug)]
struct StationSums {
    stations: usize,
    general: bool,
    force_n: Vector3<f64>,
    /// Aerodynamic moment reaching the hub: inboard elements, hinge shear at the offset, torque.
    moment_aero_nm: Vector3<f64>,
    /// Spring, damper and stop moments reaching the hub (x, y).
    moment_structure_nm: Vector3<f64>,
    /// Aerodynamic flap moment about the hinge, per station, N m.
    flap_aero: Harmonics,
    /// Spring, damper and stop moment on the blade, per station, N m.
    flap_structure: Harmonics,
    /// Aerodynamic lift moment about the hub, per station, N m.
    lift_moment: Harmonics,
    reynolds_extremes: [f64; 2],
}

/// Revolutions after which the steady solve gives up.
const MAX_SETTLE_REVOLUTIONS: u32 = 2000;
/// RK4 steps per revolution of the steady solve.
const SETTLE_STEPS_PER_REVOLUTION: u32 = 64;
/// Largest change of a state over one revolution at which it counts as settled (rad, m/s).
const SETTLE_TOLERANCE: f64 = 1e-10;

impl RotorModel {
    /// This rotor with a flapping hub (`None`: rigid blades). Blade-element momentum inflow is
    /// not available with flapping blades, and flapping needs at least 4 azimuth stations.
    pub fn with_hub(mut self, hub: Option<FlapHub>) -> Result<Self, RotorError> {
        if hub.is_some() {
            if self.inflow == Inflow::Bem {
                return Err(RotorError::InvalidGeometry {
                    field: "inflow",
                    value: 0.0,
                    reason: "bem is not available with a flapping hub",
                });
            }
            if self.mesh.azimuths < MIN_DYNAMIC_AZIMUTHS {
                return Err(RotorError::InvalidMesh {
                    field: "azimuths",
                    value: self.mesh.azimuths,
                    reason: "at least 4 with a flapping hub",
                });
            }
        }
        let hinge_offset_m = hub.as_ref().map(|h| h.params.hinge_offset_m);
        self.nodes = HotNodes::new(
            &self.r_m,
            &self.chord_m,
            &self.twist_rad,
            &self.weight_m,
            hinge_offset_m,
        );
        self.dynamics = RotorDynamics { hub };
        Ok(self)
    }

    /// The flapping hub, if the blades flap.
    pub fn flap_hub(&self) -> Option<&FlapHub> {
        self.dynamics.hub.as_ref()
    }

    /// True when the rotor has states of its own to integrate (flapping or Pitt-Peters inflow);
    /// then use [`RotorModel::dynamic_loads`] in a time integration.
    pub fn has_dynamic_states(&self) -> bool {
        self.dynamics.hub.is_some() || self.inflow == Inflow::PittPeters
    }

    /// Initial rotor states: coning at the precone angle, no tilt, no inflow.
    pub fn initial_dofs(&self) -> RotorDofs {
        let mut dofs = RotorDofs::default();
        if let Some(hub) = &self.dynamics.hub {
            dofs.flap_rad.x = hub.params.precone_rad;
        }
        dofs
    }

    /// Loads and state rates at `op` with the rotor states `dofs`; the aerodynamic loads are
    /// multiplied by `aero_fraction` (the deployment ramp) before they act on the hub, the
    /// blades and the inflow. `inflow` warm-starts a uniform inflow solve.
    pub fn dynamic_loads(
        &self,
        op: &RotorOperatingPoint,
        dofs: &RotorDofs,
        inflow: &mut InflowState,
        aero_fraction: f64,
    ) -> Result<DynamicLoads, RotorError> {
        op.validate()?;
        let (sums, vi_mps, iterations) = match self.inflow {
            Inflow::PittPeters => {
                let sums = self.station_sums(op, dofs, &dofs.induced_velocity_mps)?;
                (sums, dofs.induced_velocity_mps.x, 0)
            }
            Inflow::None => (self.station_sums(op, dofs, &Vector3::zeros())?, 0.0, 0),
            Inflow::Uniform => self.solve_uniform_dynamic(op, dofs, inflow)?,
            Inflow::Bem => {
                return Err(RotorError::InvalidGeometry {
                    field: "inflow",
                    value: 0.0,
                    reason: "bem is not available with a flapping hub",
                });
            }
        };
        Ok(self.assemble(op, dofs, &sums, aero_fraction, vi_mps, iterations))
    }

    /// Integrates the rotor's own states at the fixed operating point `op` until they settle
    /// (64 RK4 steps per revolution, settled when no state changes by more than 1e-10 over a
    /// revolution; at most 2000 revolutions), from [`RotorModel::initial_dofs`].
    pub fn steady_dynamic_loads(
        &self,
        op: &RotorOperatingPoint,
        inflow: &mut InflowState,
    ) -> Result<SteadyRotor, RotorError> {
        op.validate()?;
        let omega = op.rotor_speed_radps.abs();
        if omega == 0.0 || !omega.is_finite() {
            return Err(RotorError::InvalidOperatingPoint {
                field: "rotor_speed_radps",
                value: op.rotor_speed_radps,
                reason: "non-zero for a rotor with flapping or dynamic inflow",
            });
        }
        let dt = TAU / (omega * f64::from(SETTLE_STEPS_PER_REVOLUTION));
        let mut x = to_vector(&self.initial_dofs());
        for revolution in 1..=MAX_SETTLE_REVOLUTIONS {
            let start = x;
            for _ in 0..SETTLE_STEPS_PER_REVOLUTION {
                x = crate::integrate::try_rk4_step(0.0, &x, dt, |_, s: &DofVector| {
                    let rates = self.dynamic_loads(op, &from_vector(s), inflow, 1.0)?.rates;
                    Ok::<_, RotorError>(to_vector(&rates))
                })?;
            }
            let change = (x - start).amax();
            if !change.is_finite() {
                break;
            }
            if change <= SETTLE_TOLERANCE {
                let dofs = from_vector(&x);
                let loads = self.dynamic_loads(op, &dofs, inflow, 1.0)?.loads;
                return Ok(SteadyRotor {
                    loads,
                    dofs,
                    revolutions: revolution,
                });
            }
        }
        Err(RotorError::NotSettled {
            revolutions: MAX_SETTLE_REVOLUTIONS,
            rotor_speed_radps: op.rotor_speed_radps,
        })
    }

    fn solve_uniform_dynamic(
        &self,
        op: &RotorOperatingPoint,
        dofs: &RotorDofs,
        state: &mut InflowState,
    ) -> Result<(StationSums, f64, u32), RotorError> {
        solve_uniform_loads(
            op,
            self.geometry.disc_area_m2(),
            state,
            |vi| {
                let sums = self
                    .station_sums(op, dofs, &Vector3::new(vi, 0.0, 0.0))
                    .ok()?;
                Some((sums, self.blade_scale(&sums) * sums.force_n.z))
            },
            true,
            |vi| self.station_sums(op, dofs, &Vector3::new(vi, 0.0, 0.0)),
        )
    }

    /// `N_b / N_psi` (all stations) or `N_b` (one station standing for all).
    fn blade_scale(&self, sums: &StationSums) -> f64 {
        f64::from(self.geometry.blades) / sums.stations as f64
    }

    /// Hub loads and state rates from the station sums.
    fn assemble(
        &self,
        op: &RotorOperatingPoint,
        dofs: &RotorDofs,
        sums: &StationSums,
        aero_fraction: f64,
        vi_mps: f64,
        iterations: u32,
    ) -> DynamicLoads {
        let scale = self.blade_scale(sums);
        let project = |h: &Harmonics| {
            let p = h.projections(sums.stations);
            if sums.general {
                p
            } else {
                Vector3::new(p.x, 0.0, 0.0)
            }
        };
        let mut force_n = sums.force_n * (scale * aero_fraction);
        let mut moment_nm =
            (sums.moment_aero_nm * aero_fraction + sums.moment_structure_nm) * scale;
        if !sums.general {
            force_n.x = 0.0;
            force_n.y = 0.0;
            moment_nm.x = 0.0;
            moment_nm.y = 0.0;
        }
        let mut rates = RotorDofs::default();
        let omega = op.rotor_speed_radps;
        if let Some(hub) = &self.dynamics.hub {
            let i_b = hub.blade.inertia_kgm2;
            let forcing =
                (project(&sums.flap_aero) * aero_fraction + project(&sums.flap_structure)) / i_b;
            let accel = flap_accelerations(hub, dofs, &forcing, omega, &op.body_rates_rotor_radps);
            let [a1c, a1s] = rotating_flap_acceleration(dofs, &accel, omega);
            let shear = hub.params.hinge_offset_m
                * hub.blade.first_moment_kgm
                * 0.5
                * f64::from(self.geometry.blades);
            moment_nm.x += shear * a1s;
            moment_nm.y -= shear * a1c;
            rates.flap_rad = dofs.flap_rate_radps;
            if !hub.cones() {
                rates.flap_rad.x = 0.0;
            }
            rates.flap_rate_radps = accel;
        }
        if self.inflow == Inflow::PittPeters {
            let lift = project(&sums.lift_moment)
                * (0.5 * f64::from(self.geometry.blades) * aero_fraction);
            let forcing = InflowForcing {
                thrust_n: force_n.z,
                lift_moment_nm: [lift.y, lift.z],
                velocity_air_rotor_mps: op.velocity_air_rotor_mps,
                density_kgpm3: op.density_kgpm3,
                radius_m: self.geometry.radius_m,
            };
            rates.induced_velocity_mps = inflow_rates_mps2(&dofs.induced_velocity_mps, &forcing);
        }
        DynamicLoads {
            loads: RotorLoads {
                force_rotor_n: force_n,
                moment_rotor_nm: moment_nm,
                thrust_n: force_n.z,
                torque_nm: moment_nm.z,
                power_w: moment_nm.z * omega,
                induced_velocity_mps: vi_mps,
                inflow_iterations: iterations,
                reynolds_min: sums.reynolds_extremes[0],
                reynolds_max: sums.reynolds_extremes[1],
            },
            rates,
        }
    }

    /// Sums over the azimuth stations with the flap state `dofs` and the induced-velocity
    /// field `induced_velocity_mps = [v_0, v_1c, v_1s]`. One station stands for all when the flow, the
    /// flapping and the inflow are axisymmetric.
    fn station_sums(
        &self,
        op: &RotorOperatingPoint,
        dofs: &RotorDofs,
        induced_velocity_mps: &Vector3<f64>,
    ) -> Result<StationSums, RotorError> {
        let hub = self.dynamics.hub.as_ref();
        let b = &dofs.flap_rad;
        let d = &dofs.flap_rate_radps;
        let general = !(op.is_axisymmetric()
            && b.y == 0.0
            && b.z == 0.0
            && d.y == 0.0
            && d.z == 0.0
            && induced_velocity_mps.y == 0.0
            && induced_velocity_mps.z == 0.0);
        let stations = if general { self.mesh.azimuths } else { 1 };
        let air = op.air();
        let omega = op.rotor_speed_radps;
        let spin = omega + op.body_rates_rotor_radps.z;
        let v = &op.velocity_air_rotor_mps;
        let e = hub.map_or(0.0, |h| h.params.hinge_offset_m);
        let mut sums = StationSums {
            stations,
            general,
            force_n: Vector3::zeros(),
            moment_aero_nm: Vector3::zeros(),
            moment_structure_nm: Vector3::zeros(),
            flap_aero: Harmonics::default(),
            flap_structure: Harmonics::default(),
            lift_moment: Harmonics::default(),
            reynolds_extremes: [f64::INFINITY, 0.0],
        };
        let theta0 = wrap_pi(op.collective_rad);
        let mut scratch = ChunkScratch::new();
        for k in 0..stations {
            let (c, s) = (self.cos_psi[k], self.sin_psi[k]);
            let (beta, beta_rate) = match hub {
                Some(_) => blade_flap(dofs, omega, c, s),
                None => (0.0, 0.0),
            };
            let kin = AzimuthKinematics::new(v, &op.body_rates_rotor_radps, omega, c, s);
            let inflow_per_m =
                (induced_velocity_mps.y * c + induced_velocity_mps.z * s) / self.geometry.radius_m;
            let flow = StationFlow {
                ut_hub_mps: kin.ut_hub_mps,
                ut_per_m_radps: kin.ut_per_m_radps,
                up_hub_mps: kin.up_hub_mps - induced_velocity_mps.x,
                up_per_m_radps: kin.up_per_m_radps - inflow_per_m,
                up_coning_mps: -beta * (v.x * c + v.y * s),
                flap_rate_radps: beta_rate,
                pitch_change_rad: hub
                    .map_or(0.0, |h| -h.pitch_per_flap * (beta - h.params.precone_rad)),
            };
            let acc = self.accumulate_station::<true>(
                theta0,
                &flow,
                &air,
                &mut scratch,
                &mut sums.reynolds_extremes,
            );
            let [f_n, f_t, r_f_n_rigid, r_f_t, f_n_flap, m_hinge] = acc;
            if !acc.iter().all(|x| x.is_finite()) {
                return Err(RotorError::NonFiniteLoads {
                    r_m: self.geometry.radius_m,
                    alpha_rad: f64::NAN,
                });
            }
            sums.force_n += Vector3::new(
                s * f_t + beta * c * f_n_flap,
                -c * f_t + beta * s * f_n_flap,
                f_n,
            );
            let hub_lift_moment = r_f_n_rigid + e * f_n_flap;
            sums.moment_aero_nm += Vector3::new(-s * hub_lift_moment, c * hub_lift_moment, r_f_t);
            sums.lift_moment.add(hub_lift_moment + m_hinge, c, s);
            if let Some(h) = hub {
                let p = &h.params;
                let on_blade = -p.spring_nm_per_rad * (beta - p.precone_rad)
                    - p.damper_nms_per_rad * beta_rate
                    + stop_moment_nm(h, beta, beta_rate, spin);
                sums.flap_aero.add(m_hinge, c, s);
                sums.flap_structure.add(on_blade, c, s);
                sums.moment_structure_nm += Vector3::new(s * on_blade, -c * on_blade, 0.0);
            }
        }
        Ok(sums)
    }
}

/// Fewest azimuth stations for flapping or Pitt-Peters inflow (the first-harmonic projections).
pub const MIN_DYNAMIC_AZIMUTHS: usize = 4;

/// The rotor states as one flat vector, for the steady-state integration.
type DofVector = SVector<f64, 9>;

fn to_vector(d: &RotorDofs) -> DofVector {
    let mut x = DofVector::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&d.flap_rad);
    x.fixed_rows_mut::<3>(3).copy_from(&d.flap_rate_radps);
    x.fixed_rows_mut::<3>(6).copy_from(&d.induced_velocity_mps);
    x
}

fn from_vector(x: &DofVector) -> RotorDofs {
    RotorDofs {
        flap_rad: x.fixed_rows::<3>(0).into_owned(),
        flap_rate_radps: x.fixed_rows::<3>(3).into_owned(),
        induced_velocity_mps: x.fixed_rows::<3>(6).into_owned(),
    }
}
