//! The built-in airfoil database through its public API: table nodes come
//! out exactly, the lookup is bilinear in alpha and ln Re (checked against a
//! brute-force reference using `f64::ln`), Re is clamped, nothing is NaN.

use std::f64::consts::PI;

use sim::aero::{
    PolarNodes, PolarTable, SectionCoefficients, SectionModel, builtin, builtin_info,
    builtin_names, builtin_table,
};

const DATABASE: [&str; 7] = [
    "naca0010", "naca0012", "naca0015", "naca0018", "naca2412", "naca4412", "ag54",
];

/// The committed CSV rows of `name`: (re, alpha_deg, cl, cd).
fn rows(name: &str) -> Vec<(f64, f64, f64, f64)> {
    let path = format!("{}/data/polars/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("table file");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("re,"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[1], v[2], v[3])
        })
        .collect()
}

/// Polars of `rows` by Re: (re, [(alpha_rad, cl, cd)]).
fn polars(rows: &[(f64, f64, f64, f64)]) -> Vec<(f64, PolarNodes)> {
    let mut out: Vec<(f64, PolarNodes)> = Vec::new();
    for &(re, a, cl, cd) in rows {
        if out.last().is_none_or(|p| p.0 != re) {
            out.push((re, Vec::new()));
        }
        out.last_mut().unwrap().1.push((a.to_radians(), cl, cd));
    }
    out
}

/// Reference bilinear interpolation (linear search, exact `ln`).
fn reference(p: &[(f64, PolarNodes)], alpha_rad: f64, re: f64) -> (f64, f64) {
    let at = |nodes: &[(f64, f64, f64)]| {
        let i = nodes
            .windows(2)
            .position(|w| alpha_rad <= w[1].0)
            .unwrap_or(nodes.len() - 2);
        let (a0, a1) = (nodes[i].0, nodes[i + 1].0);
        let t = (alpha_rad - a0) / (a1 - a0);
        (
            nodes[i].1 + t * (nodes[i + 1].1 - nodes[i].1),
            nodes[i].2 + t * (nodes[i + 1].2 - nodes[i].2),
        )
    };
    let re = re.clamp(p[0].0, p[p.len() - 1].0);
    let j = p
        .windows(2)
        .position(|w| re <= w[1].0)
        .unwrap_or(p.len() - 2);
    let w = (re.ln() - p[j].0.ln()) / (p[j + 1].0.ln() - p[j].0.ln());
    let (lo, hi) = (at(&p[j].1), at(&p[j + 1].1));
    (lo.0 + w * (hi.0 - lo.0), lo.1 + w * (hi.1 - lo.1))
}

#[test]
fn every_database_airfoil_is_listed_resolves_and_covers_1e3_to_1e7() {
    for name in DATABASE {
        assert!(builtin_names().contains(&name), "{name}");
        let s = builtin(name).expect(name);
        assert_eq!(s.reynolds_range(), Some((1e3, 1e7)), "{name}");
    }
    assert!(builtin_names().contains(&"naca0012_aerodas"));
    assert_eq!(builtin("naca0012_aerodas").unwrap().reynolds_range(), None);
    assert!(builtin("naca9999").is_none());
}

#[test]
fn listed_thickness_matches_the_naca_designation() {
    let infos = builtin_info();
    assert_eq!(infos.len(), builtin_names().len());
    for info in &infos {
        let t = info.thickness_ratio.expect("thickness known");
        if let Some(digits) = info.name.strip_prefix("naca") {
            let designated = digits[2..4].parse::<f64>().unwrap() / 100.0;
            assert!((t - designated).abs() < 0.002, "{}: {t}", info.name);
        } else {
            // AG54: a thin low-Re section (about 7.5 % by its coordinates).
            assert!((0.05..0.10).contains(&t), "{}: {t}", info.name);
        }
        assert!(!info.source.is_empty());
    }
}

#[test]
fn table_nodes_come_out_exactly() {
    for name in DATABASE {
        let t = builtin_table(name).unwrap();
        for (k, &(re, a, cl, cd)) in rows(name).iter().enumerate() {
            if k % 7 != 0 || a == -180.0 {
                continue; // -180 is served by +180's segment start; tested below
            }
            let c = t.coefficients(a.to_radians(), re);
            assert_eq!((c.cl, c.cd), (cl, cd), "{name} Re {re} alpha {a}");
        }
    }
}

#[test]
fn lookup_is_bilinear_in_alpha_and_ln_re_everywhere() {
    for name in ["naca4412", "ag54"] {
        let p = polars(&rows(name));
        let t = builtin_table(name).unwrap();
        let mut x: f64 = 0.25;
        for _ in 0..20_000 {
            x = (x * 9301.0 + 49297.0) % 233280.0;
            let u = x / 233280.0;
            let alpha = -PI + 2.0 * PI * u;
            let re = 10f64.powf(2.5 + 5.0 * ((u * 7919.0).fract()));
            let (cl, cd) = reference(&p, alpha, re);
            let c = t.coefficients(alpha, re);
            assert!(
                (c.cl - cl).abs() < 1e-12 && (c.cd - cd).abs() < 1e-12,
                "{name} alpha {alpha} Re {re}: {c:?} vs ({cl}, {cd})"
            );
        }
    }
}

#[test]
fn geometric_mean_of_two_table_reynolds_gives_the_mean_polar() {
    let p = polars(&rows("naca2412"));
    let t = builtin_table("naca2412").unwrap();
    for j in 0..p.len() - 1 {
        let re_mid = (p[j].0 * p[j + 1].0).sqrt();
        for i in (0..p[j].1.len()).step_by(11) {
            let a = p[j].1[i].0;
            let c = t.coefficients(a, re_mid);
            let mean = 0.5 * (p[j].1[i].1 + p[j + 1].1[i].1);
            assert!((c.cl - mean).abs() < 1e-12, "Re {re_mid} alpha {a}");
        }
    }
}

#[test]
fn reynolds_outside_the_table_is_clamped_and_never_nan() {
    let t = builtin("naca4412").unwrap();
    for alpha_deg in [-170.0_f64, -20.0, -5.0, 0.0, 7.3, 45.0, 135.0, 180.0] {
        let a = alpha_deg.to_radians();
        let low = t.coefficients(a, 1e3);
        let high = t.coefficients(a, 1e7);
        for re in [1e-3, 0.0, -5.0, f64::NAN, f64::NEG_INFINITY, 999.0] {
            assert_eq!(t.coefficients(a, re), low, "Re {re}");
        }
        for re in [1.0000001e7, 1e12, f64::INFINITY, f64::MAX] {
            assert_eq!(t.coefficients(a, re), high, "Re {re}");
        }
    }
}

#[test]
fn no_nan_or_negative_drag_over_any_finite_angle_and_reynolds() {
    for name in builtin_names() {
        let t = builtin(name).unwrap();
        for k in 0..4000 {
            let a = -50.0 + 100.0 * k as f64 / 4000.0; // several turns, rad
            for re in [1e-300, 1.0, 3e3, 7.7e5, 1e7, 1e300] {
                let c = t.coefficients(a, re);
                assert!(c.cl.is_finite() && c.cd.is_finite() && c.cd > 0.0, "{name}");
            }
        }
    }
}

#[test]
fn angles_one_turn_apart_give_the_same_coefficients() {
    let t = builtin("ag54").unwrap();
    for k in 0..500 {
        let a = -PI + 2.0 * PI * (k as f64 + 0.37) / 500.0;
        let c0 = t.coefficients(a, 2e5);
        let c1 = t.coefficients(a + 2.0 * PI, 2e5);
        assert!((c0.cl - c1.cl).abs() < 1e-12 && (c0.cd - c1.cd).abs() < 1e-12);
    }
}

#[test]
fn symmetric_sections_are_antisymmetric_in_lift_between_nodes_too() {
    for name in ["naca0010", "naca0012"] {
        let t = builtin(name).unwrap();
        for k in 1..900 {
            let a = PI * (k as f64 * 0.001_1);
            for re in [2e3, 1.3e5, 6e6] {
                let (p, m) = (t.coefficients(a, re), t.coefficients(-a, re));
                assert!((p.cl + m.cl).abs() < 1e-12, "{name} {a}");
                assert!((p.cd - m.cd).abs() < 1e-12, "{name} {a}");
            }
        }
    }
}

#[test]
fn cambered_sections_lift_more_at_negative_alpha_than_the_symmetric_one() {
    let symmetric = builtin("naca0012").unwrap();
    for name in ["naca2412", "naca4412", "ag54"] {
        let cambered = builtin(name).unwrap();
        for re in [1e5, 1e6, 5e6] {
            let a = (-5.0f64).to_radians();
            let (c, s) = (cambered.coefficients(a, re), symmetric.coefficients(a, re));
            assert!(c.cl > s.cl, "{name} at Re {re}: {} vs {}", c.cl, s.cl);
        }
    }
}

#[test]
fn batch_lookup_equals_single_lookups() {
    let t = builtin("naca2412").unwrap();
    let alphas: Vec<f64> = (0..100).map(|k| -7.0 + 0.14 * k as f64).collect();
    let res: Vec<f64> = (0..100)
        .map(|k| 10f64.powf(2.0 + 0.07 * k as f64))
        .collect();
    let mut out = vec![SectionCoefficients { cl: 0.0, cd: 0.0 }; 100];
    t.coefficients_batch(&alphas, &res, &mut out);
    for k in 0..100 {
        assert_eq!(out[k], t.coefficients(alphas[k], res[k]));
    }
}

#[test]
fn tables_on_different_alpha_grids_use_the_general_path_with_the_same_rule() {
    // Two polars whose nodes differ: no shared grid; still bilinear in ln Re.
    let coarse: Vec<(f64, f64, f64)> = (0..=36)
        .map(|k| {
            let a = -PI + 2.0 * PI * k as f64 / 36.0;
            (a, a.sin(), 1.0 + a.cos())
        })
        .collect();
    let fine: Vec<(f64, f64, f64)> = (0..=72)
        .map(|k| {
            let a = -PI + 2.0 * PI * k as f64 / 72.0;
            (a, 2.0 * a.sin(), 2.0 + a.cos())
        })
        .collect();
    let p = vec![(1e4, coarse), (1e6, fine)];
    let t = PolarTable::from_polars(p.clone()).unwrap();
    for k in 0..1000 {
        let a = -PI + 2.0 * PI * (k as f64 + 0.5) / 1000.0;
        let re = 10f64.powf(3.0 + 4.0 * k as f64 / 1000.0);
        let (cl, cd) = reference(&p, a, re);
        let c = t.coefficients(a, re);
        assert!((c.cl - cl).abs() < 1e-12 && (c.cd - cd).abs() < 1e-12);
    }
}

/// Thin-airfoil lift slope 2 pi per radian, in per degree (0.1097): no real
/// section exceeds it, in forward or in reverse flow.
const THIN_AIRFOIL_SLOPE_PER_DEG: f64 = 2.0 * PI * PI / 180.0;

/// Sampling step of the bounds test, deg: finer than every table's grid (0.5
/// deg near 180 for the generated tables, 0.1 deg for the closed form), so
/// each segment of every table contains whole sample intervals and a step
/// cannot hide between samples.
const SAMPLE_STEP_DEG: f64 = 0.05;

/// The post-stall and reverse-flow bounds of every built-in section, the
/// closed form `naca0012_aerodas` included, at every Re its table holds
/// (tools/polars/README.md), sampled every [`SAMPLE_STEP_DEG`]: within 20 deg
/// of +-180 no lift slope above the thin-airfoil 2 pi / rad, a mean slope from
/// 180 to the stall of 0.05 to 0.10 per deg (Sheldahl & Klimas, SAND80-2114,
/// 1981: 0.07-0.09 on symmetric NACA sections), and a reverse-flow stall 8 to
/// 10 deg from 180 on each side after which |cl| falls by at least a tenth;
/// between 30 and 160 deg of |alpha| no step above 0.1 per deg; cd at 90 deg
/// the AERODAS flat-plate value CD2max = G1(t/c) G2(AR 15) (eq. 10, AR 15 as
/// the generator and the closed form), the highest drag. A section without Re
/// dependence gives the same values at the ends of the database's range.
#[test]
fn every_builtin_section_meets_the_reverse_flow_and_post_stall_bounds() {
    let infos = builtin_info();
    assert_eq!(builtin_names().len(), DATABASE.len() + 1);
    let steps = (360.0 / SAMPLE_STEP_DEG).round() as usize;
    let alphas: Vec<f64> = (0..=steps)
        .map(|k| -180.0 + k as f64 * SAMPLE_STEP_DEG)
        .collect();
    for &name in builtin_names() {
        let tc = infos
            .iter()
            .find(|i| i.name == name)
            .unwrap()
            .thickness_ratio
            .unwrap();
        let plate = sim::aero::Aerodas::new(sim::aero::AerodasParams {
            thickness_ratio: tc,
            aspect_ratio: 15.0,
            ..sim::aero::NACA0012_PARAMS
        })
        .unwrap()
        .coefficients_deg(90.0)
        .cd;
        let table = builtin_table(name).unwrap();
        let res = table.reynolds_numbers();
        if table.reynolds_range().is_none() {
            assert_eq!(res.len(), 1, "{name}");
            for a in [1.0_f64, 100.0, 171.0, -160.0] {
                let a = a.to_radians();
                assert_eq!(table.coefficients(a, 1e3), table.coefficients(a, 1e7));
            }
        } else {
            assert_eq!(res.len(), 13, "{name}");
        }
        for re in res {
            let nodes: Vec<(f64, f64, f64)> = alphas
                .iter()
                .map(|&a| {
                    let c = table.coefficients(a.to_radians(), re);
                    (a, c.cl, c.cd)
                })
                .collect();
            let at = |a: f64| {
                let k = ((a + 180.0) / SAMPLE_STEP_DEG).round() as usize;
                nodes[k]
            };
            for w in nodes.windows(2) {
                let (a0, a1) = (w[0].0, w[1].0);
                let slope = (w[1].1 - w[0].1).abs() / (a1 - a0);
                let what = format!("{name} Re {re} {a0}..{a1} deg: |dcl/da| {slope}");
                if a0.abs() >= 160.0 && a1.abs() >= 160.0 {
                    assert!(slope <= THIN_AIRFOIL_SLOPE_PER_DEG, "{what}");
                } else if a0.abs().min(a1.abs()) >= 30.0 && a0.abs().max(a1.abs()) <= 160.0 {
                    assert!(slope <= 0.1, "{what}");
                }
            }
            // Stall on the alpha > 0 side: the least cl; on alpha < 0: the largest.
            for side in [1.0, -1.0] {
                let peak = nodes
                    .iter()
                    .filter(|n| side * n.0 >= 160.0)
                    .max_by(|p, q| (-side * p.1).total_cmp(&(-side * q.1)))
                    .unwrap();
                let from_180 = 180.0 - peak.0.abs();
                assert!(
                    (8.0..=10.0).contains(&from_180),
                    "{name} Re {re}: reverse stall {from_180} deg from 180 (side {side})"
                );
                let beyond = at(side * 160.0).1;
                assert!(
                    beyond.abs() <= 0.9 * peak.1.abs(),
                    "{name} Re {re}: no drop after the reverse stall ({} at {}, {beyond} at 160)",
                    peak.1,
                    peak.0
                );
                let mean_slope = (at(side * 180.0).1 - peak.1).abs() / from_180;
                assert!(
                    (0.05..=0.10).contains(&mean_slope),
                    "{name} Re {re}: mean reverse slope {mean_slope} (side {side})"
                );
            }
            // At +90 deg exactly; the highest drag anywhere; at -90 within the
            // shift of the drag peak on a cambered section (AERODAS maps -90 deg
            // to A0 + 90 - |A0|: sin(90 (1 - 2|A0| / (90 - ACD1))) >= 0.97 for
            // |A0| <= 5 deg, ACD1 <= 20 deg).
            let cd = at(90.0).2;
            assert!(
                (cd - plate).abs() <= 1e-9 * plate,
                "{name} Re {re}: cd(90) {cd} vs AERODAS flat plate {plate}"
            );
            let highest = nodes.iter().map(|n| n.2).fold(0.0, f64::max);
            assert!(
                highest <= plate * (1.0 + 1e-9),
                "{name} Re {re}: cd {highest}"
            );
            assert!(at(-90.0).2 >= 0.97 * plate, "{name} Re {re}: cd(-90)");
        }
    }
}
