//! Pitt-Peters dynamic inflow: its steady state against the uniform momentum model and the
//! Pitt-Peters skewed distribution, and its time constant after a collective step against the
//! model's own linearisation `tau = M_0 R / (2 V_0 (1 - v_qs'(T) dT/dv_0))`.

use nalgebra::Vector3;
use sim::aero::{SectionCoefficients, SectionModel};
use sim::rotor::inflow::momentum::induced_velocity_mps;
use sim::rotor::inflow::pitt_peters::{
    APPARENT_MASS_UNIFORM, InflowForcing, uniform_mass_flow_mps,
};
use sim::rotor::{
    BladeGeometry, DynamicLoads, FlapHub, FlapHubParams, HubType, Inflow, InflowState, RotorDofs,
    RotorMesh, RotorModel, RotorOperatingPoint,
};
use std::f64::consts::PI;
use std::sync::Arc;

#[derive(Debug)]
struct LinearLift;

impl SectionModel for LinearLift {
    fn coefficients(&self, alpha_rad: f64, _reynolds: f64) -> SectionCoefficients {
        SectionCoefficients {
            cl: PI * (2.0 * alpha_rad).sin(),
            cd: 0.01,
        }
    }
}

const RADIUS_M: f64 = 1.0;
const DENSITY: f64 = 1.225;
const ROTOR_SPEED_RADPS: f64 = 120.0;

fn geometry() -> BladeGeometry {
    BladeGeometry {
        blades: 3,
        radius_m: RADIUS_M,
        root_cutout_m: 0.1,
        chord_root_m: 0.12,
        taper_ratio: 1.0,
        twist_rad_per_m: 0.0,
    }
}

fn rotor(inflow: Inflow, hub: Option<FlapHub>) -> RotorModel {
    let mesh = RotorMesh {
        elements: 30,
        azimuths: 24,
    };
    RotorModel::with_single_airfoil(geometry(), mesh, inflow, false, Arc::new(LinearLift))
        .unwrap()
        .with_hub(hub)
        .unwrap()
}

fn op(climb_mps: f64, inplane_mps: f64, collective_deg: f64) -> RotorOperatingPoint {
    RotorOperatingPoint {
        velocity_air_rotor_mps: Vector3::new(inplane_mps, 0.0, climb_mps),
        body_rates_rotor_radps: Vector3::zeros(),
        rotor_speed_radps: ROTOR_SPEED_RADPS,
        collective_rad: collective_deg.to_radians(),
        density_kgpm3: DENSITY,
        viscosity_pas: 1.8e-5,
    }
}

#[test]
fn steady_uniform_state_equals_the_uniform_model_in_axial_flow() {
    let pitt_peters = rotor(Inflow::PittPeters, None);
    let uniform = rotor(Inflow::Uniform, None);
    // Climb, hover, the turbulent-wake state and the windmill-brake state (x = V_c / v_h from
    // about +0.5 to about -4).
    for (climb, collective) in [(3.0, 8.0), (0.0, 8.0), (-6.0, 4.0), (-30.0, -2.0)] {
        let op = op(climb, 0.0, collective);
        let steady = pitt_peters
            .steady_dynamic_loads(&op, &mut InflowState::default())
            .unwrap();
        let reference = uniform.loads(&op, &mut InflowState::default()).unwrap();
        let v0 = steady.dofs.induced_velocity_mps.x;
        assert!(
            (v0 - reference.induced_velocity_mps).abs()
                < 1e-7 * reference.induced_velocity_mps.abs().max(1.0),
            "climb {climb}: v0 {v0} m/s, uniform {} m/s",
            reference.induced_velocity_mps
        );
        assert!(
            (steady.loads.thrust_n - reference.thrust_n).abs() < 1e-6 * reference.thrust_n.abs(),
            "climb {climb}: thrust {} N vs {} N",
            steady.loads.thrust_n,
            reference.thrust_n
        );
        assert_eq!(steady.dofs.induced_velocity_mps.y, 0.0);
        assert_eq!(steady.dofs.induced_velocity_mps.z, 0.0);
    }
}

#[test]
fn forward_flight_gives_momentum_theory_and_the_skewed_gradient() {
    // Hinged blades without offset or spring pass no first-harmonic lift moment once settled,
    // so the uniform state is Glauert's and the longitudinal gradient v_1c = (15 pi / 32)
    // tan(chi / 2) v_0 (wake skew chi), v_1s = 0.
    let hub = FlapHub::new(
        FlapHubParams {
            hub_type: HubType::Articulated,
            hinge_offset_m: 0.0,
            spring_nm_per_rad: 0.0,
            damper_nms_per_rad: 0.0,
            precone_rad: 0.0,
            flap_stops_rad: [-0.5, 0.5],
            pitch_flap_coupling_rad: 0.0,
        },
        &geometry(),
        0.3,
    )
    .unwrap();
    let model = rotor(Inflow::PittPeters, Some(hub));
    for (climb, inplane) in [(0.0, 6.0), (-2.0, 15.0), (1.0, 30.0)] {
        let op = op(climb, inplane, 8.0);
        let steady = model
            .steady_dynamic_loads(&op, &mut InflowState::default())
            .unwrap();
        let v = steady.dofs.induced_velocity_mps;
        let thrust = steady.loads.thrust_n;
        let area = PI * RADIUS_M * RADIUS_M;
        let glauert = induced_velocity_mps(thrust, climb, inplane, DENSITY, area);
        assert!(
            (v.x - glauert).abs() < 1e-6 * glauert,
            "V {inplane}: v0 {} vs {glauert}",
            v.x
        );
        let flow = climb + v.x;
        let x = inplane / (inplane.hypot(flow) + flow.abs());
        let gradient = 15.0 * PI / 32.0 * x * v.x;
        assert!(
            (v.y - gradient).abs() < 1e-6 * gradient,
            "{} vs {gradient}",
            v.y
        );
        assert!(v.z.abs() < 1e-8, "{}", v.z);
    }
}

/// Loads and state rates of `model` at `op` with uniform induced velocity `v0`.
fn dynamic_at(model: &RotorModel, op: &RotorOperatingPoint, v0: f64) -> DynamicLoads {
    let dofs = RotorDofs {
        induced_velocity_mps: Vector3::new(v0, 0.0, 0.0),
        ..RotorDofs::default()
    };
    model
        .dynamic_loads(op, &dofs, &mut InflowState::default(), 1.0)
        .unwrap()
}

/// Time derivative of the uniform induced velocity, m/s^2.
fn uniform_rate(model: &RotorModel, op: &RotorOperatingPoint, v0: f64) -> f64 {
    dynamic_at(model, op, v0).rates.induced_velocity_mps.x
}

/// Thrust, N.
fn thrust_at(model: &RotorModel, op: &RotorOperatingPoint, v0: f64) -> f64 {
    dynamic_at(model, op, v0).loads.thrust_n
}

#[test]
fn inflow_lags_a_collective_step_with_the_models_time_constant() {
    let model = rotor(Inflow::PittPeters, None);
    for climb in [0.0, 2.0] {
        let before = op(climb, 0.0, 8.0);
        let after = op(climb, 0.0, 8.5);
        let start = model
            .steady_dynamic_loads(&before, &mut InflowState::default())
            .unwrap()
            .dofs
            .induced_velocity_mps
            .x;
        let end = model
            .steady_dynamic_loads(&after, &mut InflowState::default())
            .unwrap()
            .dofs
            .induced_velocity_mps
            .x;
        // Closed form at the new equilibrium.
        let area = PI * RADIUS_M * RADIUS_M;
        let thrust = thrust_at(&model, &after, end);
        let h = 1e-4;
        let dthrust_dv0 =
            (thrust_at(&model, &after, end + h) - thrust_at(&model, &after, end - h)) / (2.0 * h);
        let dt_n = 1e-3 * thrust;
        let dvqs_dthrust = (induced_velocity_mps(thrust + dt_n, climb, 0.0, DENSITY, area)
            - induced_velocity_mps(thrust - dt_n, climb, 0.0, DENSITY, area))
            / (2.0 * dt_n);
        let mass_flow = uniform_mass_flow_mps(&InflowForcing {
            thrust_n: thrust,
            lift_moment_nm: [0.0, 0.0],
            velocity_air_rotor_mps: after.velocity_air_rotor_mps,
            density_kgpm3: DENSITY,
            radius_m: RADIUS_M,
        });
        let tau = APPARENT_MASS_UNIFORM * RADIUS_M
            / (2.0 * mass_flow * (1.0 - dvqs_dthrust * dthrust_dv0));
        // The response: RK4 on v0 alone (axial flow keeps the harmonics at zero).
        let dt = tau / 2000.0;
        let mut v0 = start;
        let mut t = 0.0;
        let target = start + (1.0 - (-1f64).exp()) * (end - start);
        let mut previous = (0.0, start);
        let crossing = loop {
            let k1 = uniform_rate(&model, &after, v0);
            let k2 = uniform_rate(&model, &after, v0 + 0.5 * dt * k1);
            let k3 = uniform_rate(&model, &after, v0 + 0.5 * dt * k2);
            let k4 = uniform_rate(&model, &after, v0 + dt * k3);
            v0 += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += dt;
            if (v0 - target) * (end - start) >= 0.0 {
                let (t_prev, v_prev) = previous;
                break t_prev + (target - v_prev) / (v0 - v_prev) * (t - t_prev);
            }
            previous = (t, v0);
            assert!(t < 20.0 * tau, "no response");
        };
        assert!(
            (crossing / tau - 1.0).abs() < 0.02,
            "climb {climb}: 63 % time {crossing} s, closed form tau {tau} s"
        );
        // Far slower than the quasi-static uniform model (no lag) and of the order of the
        // apparent-mass time M_0 R / (2 v_0).
        assert!(tau > 0.2 * APPARENT_MASS_UNIFORM * RADIUS_M / (2.0 * end));
    }
}
