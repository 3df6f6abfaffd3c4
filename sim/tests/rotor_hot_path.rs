//! The rotor's hot loop (fast arctangent, padded SIMD lanes, lane-wise partial sums, batched
//! table lookups) against a plain reference written here from the blade-element equations of
//! `sim::rotor` (its module docs and `flap.rs`): `f64::atan2`, one element at a time, one
//! `coefficients` call per element, sums in node order. Rigid and flapping blades, several
//! flight conditions, the built-in NACA 0012 table (interpolated in alpha and ln Re). The
//! loads must agree to 1e-10 relative, far inside the 1e-7 the speed work may cost.

use nalgebra::Vector3;
use sim::aero::{SectionModel, wrap_angle_rad};
use sim::rotor::{
    BladeGeometry, FlapHub, FlapHubParams, HubType, Inflow, InflowState, RotorDofs, RotorLoads,
    RotorMesh, RotorModel, RotorOperatingPoint,
};
use std::f64::consts::TAU;
use std::sync::Arc;

const ELEMENTS: usize = 21;
const AZIMUTHS: usize = 12;
const HINGE_OFFSET_M: f64 = 0.08;

fn geometry() -> BladeGeometry {
    BladeGeometry {
        blades: 3,
        radius_m: 1.0,
        root_cutout_m: 0.05,
        chord_root_m: 0.15,
        taper_ratio: 0.8,
        twist_rad_per_m: -0.1,
    }
}

fn section() -> Arc<dyn SectionModel> {
    sim::aero::builtin("naca0012").expect("built-in airfoil")
}

fn hub() -> FlapHub {
    FlapHub::new(
        FlapHubParams {
            hub_type: HubType::Articulated,
            hinge_offset_m: HINGE_OFFSET_M,
            spring_nm_per_rad: 50.0,
            damper_nms_per_rad: 1.0,
            precone_rad: 0.0,
            flap_stops_rad: [-0.35, 0.52],
            pitch_flap_coupling_rad: 0.0,
        },
        &geometry(),
        0.4,
    )
    .expect("hub")
}

fn rotor(flapping: bool) -> RotorModel {
    let mesh = RotorMesh {
        elements: ELEMENTS,
        azimuths: AZIMUTHS,
    };
    RotorModel::with_single_airfoil(geometry(), mesh, Inflow::None, false, section())
        .expect("rotor")
        .with_hub(flapping.then(hub))
        .expect("hub")
}

/// Flight conditions: axial descent, edgewise flow with body rates, reversed flow on the
/// retreating side, and a slowly turning rotor in a steep descent (deep stall).
fn conditions() -> Vec<RotorOperatingPoint> {
    let op = |v: [f64; 3], w: [f64; 3], omega: f64, collective: f64| RotorOperatingPoint {
        velocity_air_rotor_mps: Vector3::from(v),
        body_rates_rotor_radps: Vector3::from(w),
        rotor_speed_radps: omega,
        collective_rad: collective,
        density_kgpm3: 1.1,
        viscosity_pas: 1.79e-5,
    };
    vec![
        op([0.0, 0.0, -10.0], [0.0, 0.0, 0.0], 110.0, -0.02),
        op([4.0, -1.5, -9.0], [0.3, -0.2, 0.1], 120.0, -0.05),
        op([25.0, 3.0, -6.0], [0.0, 0.1, 0.0], 60.0, 0.04),
        op([1.0, 0.5, -30.0], [0.0, 0.0, 0.0], 8.0, 0.1),
    ]
}

/// Flap states: coned with cyclic tilt and rates.
fn flap_states() -> RotorDofs {
    RotorDofs {
        flap_rad: Vector3::new(0.06, -0.02, 0.015),
        flap_rate_radps: Vector3::new(0.3, -0.5, 0.4),
        induced_velocity_mps: Vector3::zeros(),
    }
}

/// Hub force and shaft torque of the rotor from the reference loop: `[F_x, F_y, F_z, Q]`.
fn reference(op: &RotorOperatingPoint, dofs: Option<&RotorDofs>) -> [f64; 4] {
    let g = geometry();
    let table = section();
    let n = ELEMENTS;
    let h = (g.radius_m - g.root_cutout_m) / (n - 1) as f64;
    let v = &op.velocity_air_rotor_mps;
    let w = &op.body_rates_rotor_radps;
    let omega = op.rotor_speed_radps;
    let mut out = [0.0; 4];
    for k in 0..AZIMUTHS {
        let psi = TAU * k as f64 / AZIMUTHS as f64;
        let (s, c) = psi.sin_cos();
        let (beta, beta_rate) = dofs.map_or((0.0, 0.0), |d| {
            let (b, r) = (&d.flap_rad, &d.flap_rate_radps);
            (
                b.x + b.y * c + b.z * s,
                r.x + (r.y + omega * b.z) * c + (r.z - omega * b.y) * s,
            )
        });
        let (mut f_n_sum, mut f_t_sum, mut f_n_outboard, mut torque) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let r = if i == n - 1 {
                g.radius_m
            } else {
                g.root_cutout_m + h * i as f64
            };
            let weight = if i == 0 || i == n - 1 { 0.5 * h } else { h };
            let outboard = dofs.is_some() && r > HINGE_OFFSET_M;
            let ut = v.x * s - v.y * c + r * (omega + w.z);
            let mut up = -v.z + r * (w.x * s - w.y * c);
            if outboard {
                // The coned blade sees the radial flow; flapping up reduces the upflow.
                up += -beta * (v.x * c + v.y * s) - (r - HINGE_OFFSET_M) * beta_rate;
            }
            let theta = op.collective_rad + g.twist_offset_rad(r);
            let speed = ut.hypot(up);
            let alpha = wrap_angle_rad(theta + up.atan2(ut));
            let reynolds = speed * g.chord_m(r) * op.density_kgpm3 / op.viscosity_pas;
            let coeffs = table.coefficients(alpha, reynolds);
            let q = 0.5 * op.density_kgpm3 * g.chord_m(r) * speed;
            let f_n = q * (coeffs.cl * ut + coeffs.cd * up);
            let f_t = q * (coeffs.cl * up - coeffs.cd * ut);
            f_n_sum += weight * f_n;
            f_t_sum += weight * f_t;
            torque += weight * r * f_t;
            if outboard {
                f_n_outboard += weight * f_n;
            }
        }
        out[0] += s * f_t_sum + beta * c * f_n_outboard;
        out[1] += -c * f_t_sum + beta * s * f_n_outboard;
        out[2] += f_n_sum;
        out[3] += torque;
    }
    out.map(|x| x * f64::from(g.blades) / AZIMUTHS as f64)
}

fn assert_close(loads: &RotorLoads, expected: [f64; 4], case: &str) {
    let got = [
        loads.force_rotor_n.x,
        loads.force_rotor_n.y,
        loads.force_rotor_n.z,
        loads.torque_nm,
    ];
    // Relative to the size of the loads (an in-plane force or the torque may be near zero).
    let scale = expected.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(
        scale > 1.0,
        "{case}: loads too small to compare: {expected:?}"
    );
    for (name, g, e) in ["F_x", "F_y", "F_z", "Q"]
        .iter()
        .zip(got)
        .zip(expected)
        .map(|((n, g), e)| (n, g, e))
    {
        assert!(
            (g - e).abs() <= 1e-10 * scale,
            "{case} {name}: hot loop {g}, reference {e} (scale {scale})"
        );
    }
}

#[test]
fn rigid_blades_match_the_reference_loop() {
    let model = rotor(false);
    for (k, op) in conditions().iter().enumerate() {
        let loads = model
            .loads_general_path(op, &mut InflowState::default())
            .unwrap();
        assert_close(&loads, reference(op, None), &format!("rigid case {k}"));
    }
}

#[test]
fn axisymmetric_fast_path_matches_the_reference_loop() {
    let model = rotor(false);
    let op = conditions()[0];
    assert!(op.is_axisymmetric());
    let loads = model.loads(&op, &mut InflowState::default()).unwrap();
    assert_close(&loads, reference(&op, None), "axial");
}

#[test]
fn flapping_blades_match_the_reference_loop() {
    let model = rotor(true);
    let dofs = flap_states();
    for (k, op) in conditions().iter().enumerate() {
        let loads = model
            .dynamic_loads(op, &dofs, &mut InflowState::default(), 1.0)
            .unwrap()
            .loads;
        assert_close(
            &loads,
            reference(op, Some(&dofs)),
            &format!("flapping case {k}"),
        );
    }
}
