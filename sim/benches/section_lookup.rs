//! Airfoil lookup speed: PolarTable (alpha, Re) lookups and AERODAS.

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sim::aero::{PolarTable, SectionModel, builtin};

/// Five polars (Re 1e4..1e8), 241 non-uniform nodes each (fine near 0).
fn table() -> PolarTable {
    let polars = (0..5)
        .map(|k| {
            let re = 10f64.powi(4 + k);
            let nodes = (0..=240)
                .map(|i| {
                    let u = -1.0 + 2.0 * i as f64 / 240.0;
                    let a = PI * u * u * u.signum().abs() * u.abs().sqrt().signum() * u.signum();
                    let a = if i == 0 {
                        -PI
                    } else if i == 240 {
                        PI
                    } else {
                        a
                    };
                    (
                        a,
                        (2.0 * a).sin() * (1.0 + 0.1 * k as f64),
                        0.01 + (1.0 - a.cos()),
                    )
                })
                .collect();
            (re, nodes)
        })
        .collect();
    PolarTable::from_polars(polars).expect("valid generated polars")
}

fn bench(c: &mut Criterion) {
    let t = table();
    let inputs: Vec<(f64, f64)> = (0..1024)
        .map(|i| {
            let x = (i as f64 * 0.618_033_988_75).fract();
            (
                -PI + 2.0 * PI * x,
                10f64.powf(4.0 + 4.0 * ((i * 7) % 1024) as f64 / 1024.0),
            )
        })
        .collect();
    c.bench_function("polar_table_lookup_x1024", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &(a, re) in &inputs {
                let co = t.coefficients(black_box(a), black_box(re));
                s += co.cl + co.cd;
            }
            s
        })
    });
    let mut out = vec![sim::aero::SectionCoefficients { cl: 0.0, cd: 0.0 }; inputs.len()];
    let (alphas, res): (Vec<f64>, Vec<f64>) = inputs.iter().copied().unzip();
    c.bench_function("polar_table_batch_x1024", |b| {
        b.iter(|| {
            t.coefficients_batch(black_box(&alphas), black_box(&res), &mut out);
            out.iter().map(|co| co.cl + co.cd).sum::<f64>()
        })
    });
    let database = builtin("naca4412").expect("builtin");
    c.bench_function("database_naca4412_x1024", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &(a, re) in &inputs {
                let co = database.coefficients(black_box(a), black_box(re));
                s += co.cl + co.cd;
            }
            s
        })
    });
    // The path the rotor uses: one batched call per chunk of elements.
    c.bench_function("database_naca4412_batch_x1024", |b| {
        b.iter(|| {
            database.coefficients_batch(black_box(&alphas), black_box(&res), &mut out);
            out.iter().map(|co| co.cl + co.cd).sum::<f64>()
        })
    });
    let aerodas = builtin("naca0012_aerodas").expect("builtin");
    c.bench_function("aerodas_naca0012_x1024", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &(a, re) in &inputs {
                let co = aerodas.coefficients(black_box(a), black_box(re));
                s += co.cl + co.cd;
            }
            s
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
