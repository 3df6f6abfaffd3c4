//! Blade-element momentum speed on a small wind-turbine-like case, the size of the
//! classic BEM code comparisons (CCBlade takes about 1.6 ms for one such evaluation).
//!
//! - `rotor_bem/ccblade_rotor_tip_hub_loss`: one axial `loads` evaluation of a 2-blade,
//!   R = 1 m rotor (hub radius 0.1 m, chord 0.1 m, twist 15 deg/m, root pitch -20 deg, the
//!   built-in NACA 0012 table) at 17 radial stations with Prandtl tip and hub loss, in an
//!   8 m/s axial flow at 300 rpm; one evaluation per iteration, the inflow state of the
//!   previous one passed in (each element's solve starts from its last phi).
//! - `rotor_bem/ccblade_rotor_tip_hub_loss_cold`: the same from an empty state every time
//!   (each element scans for its bracket, then Brent).

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use sim::rotor::{BladeGeometry, Inflow, InflowState, RotorMesh, RotorModel, RotorOperatingPoint};
use std::hint::black_box;

fn model() -> RotorModel {
    let geometry = BladeGeometry {
        blades: 2,
        radius_m: 1.0,
        root_cutout_m: 0.1,
        chord_root_m: 0.1,
        taper_ratio: 1.0,
        twist_rad_per_m: 15f64.to_radians(),
    };
    let mesh = RotorMesh {
        elements: 17,
        azimuths: 1,
    };
    let section = sim::aero::builtin("naca0012").expect("built-in airfoil");
    RotorModel::with_single_airfoil(geometry, mesh, Inflow::Bem, true, section).unwrap()
}

fn operating_point() -> RotorOperatingPoint {
    RotorOperatingPoint {
        velocity_air_rotor_mps: Vector3::new(0.0, 0.0, -8.0),
        body_rates_rotor_radps: Vector3::zeros(),
        rotor_speed_radps: 300.0 * std::f64::consts::PI / 30.0,
        collective_rad: (-20f64).to_radians(),
        density_kgpm3: 1.225,
        viscosity_pas: 1.81e-5,
    }
}

fn bench_bem(c: &mut Criterion) {
    let model = model();
    let op = operating_point();
    let mut group = c.benchmark_group("rotor_bem");
    let mut state = InflowState::default();
    model.loads(&op, &mut state).unwrap();
    group.bench_function("ccblade_rotor_tip_hub_loss", |b| {
        b.iter(|| model.loads(black_box(&op), &mut state).unwrap())
    });
    group.bench_function("ccblade_rotor_tip_hub_loss_cold", |b| {
        b.iter(|| {
            model
                .loads(black_box(&op), &mut InflowState::default())
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_bem);
criterion_main!(benches);
