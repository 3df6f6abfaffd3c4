//! The reverse-flow lift model (Sheldahl & Klimas 1981) in Rust: the same
//! model as the table generator (its constants, and every generated table's
//! reverse-flow nodes reproduced from the parameters in its metadata), the
//! closed form `AerodasReverseFlow` against hand values, and what it leaves
//! unchanged (drag everywhere, lift away from 180).

use sim::aero::{
    AeroError, Aerodas, AerodasParams, AerodasReverseFlow, NACA0012_PARAMS, REVERSE_DROP_DEG,
    REVERSE_DROP_FRACTION, REVERSE_JOIN_MAX_DEG, REVERSE_JOIN_MIN_DEG, REVERSE_ROUNDING,
    REVERSE_SLOPE_FACTOR, REVERSE_SLOPE_MAX_PER_DEG, REVERSE_SLOPE_MIN_PER_DEG, REVERSE_STALL_DEG,
    ReverseFlowLift, SectionModel, builtin_metadata, builtin_names, reverse_theta_deg,
};

/// The generated tables (every built-in but the closed form).
fn generated() -> Vec<&'static str> {
    builtin_names()
        .iter()
        .copied()
        .filter(|n| *n != "naca0012_aerodas")
        .collect()
}

/// `key=value` pairs of one metadata value, e.g. `slope_per_deg=0.07 ...`.
fn fields(text: &str) -> Vec<(String, String)> {
    text.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn field(fields: &[(String, String)], key: &str) -> String {
    fields
        .iter()
        .find(|(k, _)| k == key)
        .unwrap_or_else(|| panic!("field {key}"))
        .1
        .clone()
}

fn number(fields: &[(String, String)], key: &str) -> f64 {
    field(fields, key).parse().unwrap()
}

/// The value of `NAME = ...` in tools/polars/generate.py (up to a comment).
fn generator_constant(source: &str, name: &str) -> String {
    source
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("{name} in generate.py"))
        .split('#')
        .next()
        .unwrap()
        .trim()
        .to_string()
}

#[test]
fn generator_and_rust_model_share_every_constant() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tools/polars/generate.py");
    let source = std::fs::read_to_string(path).expect("generate.py");
    let scalar = |name: &str| generator_constant(&source, name).parse::<f64>().unwrap();
    assert_eq!(scalar("REVERSE_SLOPE_FACTOR"), REVERSE_SLOPE_FACTOR);
    assert_eq!(scalar("REVERSE_STALL_DEG"), REVERSE_STALL_DEG);
    assert_eq!(scalar("REVERSE_ROUNDING"), REVERSE_ROUNDING);
    assert_eq!(scalar("REVERSE_DROP_DEG"), REVERSE_DROP_DEG);
    assert_eq!(scalar("REVERSE_DROP_FRACTION"), REVERSE_DROP_FRACTION);
    assert_eq!(scalar("REVERSE_JOIN_MIN_DEG"), REVERSE_JOIN_MIN_DEG);
    assert_eq!(scalar("REVERSE_JOIN_MAX_DEG"), REVERSE_JOIN_MAX_DEG);
    assert_eq!(
        generator_constant(&source, "REVERSE_SLOPE_PER_DEG"),
        format!("({REVERSE_SLOPE_MIN_PER_DEG}, {REVERSE_SLOPE_MAX_PER_DEG})")
    );
}

/// The committed CSV rows of `name` at Reynolds number `re`: (alpha_deg, cl).
fn table_lift(name: &str, re: f64) -> Vec<(f64, f64)> {
    let path = format!("{}/data/polars/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("re,"))
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .filter(|v| v[0] == re)
        .map(|v| (v[1], v[2]))
        .collect()
}

/// Every generated table, at every Re, within the join of 180: the Rust
/// `ReverseFlowLift` with the parameters of the table's `reverse re=...`
/// metadata line, blended into the Rust AERODAS CL2 branch (A0 of the
/// `aerodas re=... pos` line, t/c of the table, post-stall AR 15 as the
/// generator), gives the committed cl to the 10 digits of the file.
#[test]
fn rust_model_reproduces_the_reverse_flow_nodes_of_every_generated_table() {
    let mut checked = 0;
    for name in generated() {
        let meta = builtin_metadata(name).unwrap();
        let tc: f64 = meta
            .iter()
            .find(|(k, _)| k == "thickness_ratio")
            .unwrap()
            .1
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let reverse_lines: Vec<&(String, String)> = meta
            .iter()
            .filter(|(k, _)| k.starts_with("reverse re="))
            .collect();
        assert_eq!(reverse_lines.len(), 13, "{name}: one reverse line per Re");
        for (key, value) in reverse_lines {
            let re_text = key.trim_start_matches("reverse re=");
            let re: f64 = re_text.parse().unwrap();
            let f = fields(value);
            let joins = field(&f, "join_deg");
            let joins: Vec<f64> = joins
                .trim_matches(|c| c == '[' || c == ']')
                .split(',')
                .map(|x| x.parse().unwrap())
                .collect();
            let reverse = ReverseFlowLift {
                slope_per_deg: number(&f, "slope_per_deg"),
                zero_lift_theta_deg: number(&f, "zero_lift_theta_deg"),
                stall_deg: number(&f, "stall_deg"),
                join_deg: [joins[0], joins[1]],
            };
            let pos_key = format!("aerodas re={re_text} pos");
            let pos = fields(&meta.iter().find(|(k, _)| *k == pos_key).unwrap().1);
            let aerodas = Aerodas::new(AerodasParams {
                a0_deg: number(&pos, "a0_deg"),
                thickness_ratio: tc,
                aspect_ratio: 15.0,
                ..NACA0012_PARAMS
            })
            .unwrap();
            for (alpha_deg, cl) in table_lift(name, re) {
                let theta = reverse_theta_deg(alpha_deg);
                if !reverse.covers(theta) {
                    continue;
                }
                let model = reverse.lift(theta, aerodas.cl2_branch_deg(alpha_deg));
                assert!(
                    (model - cl).abs() <= 1e-8 * (1.0 + cl.abs()),
                    "{name} Re {re} alpha {alpha_deg}: table {cl}, Rust model {model}"
                );
                checked += 1;
            }
        }
    }
    // 7 tables x 13 Re x (at least 30 deg on each side of 180).
    assert!(checked > 7 * 13 * 100, "{checked} nodes");
}

fn closed_form() -> AerodasReverseFlow {
    AerodasReverseFlow::new(Aerodas::new(NACA0012_PARAMS).unwrap()).unwrap()
}

/// Hand values of the NACA 0012 closed form (A0 = 0): S1 after eq. 5b is
/// 0.105 / (1 + 18.2 x 0.105 x 15^-0.9), so the reverse slope is 0.8 S1
/// (inside 0.07..0.09); the line holds to 6.75 deg from 180, the stall at 9
/// deg has cl = slope (6.75 + 1.125), and 9 deg beyond it three quarters of
/// that. Lift is antisymmetric and zero at 180.
#[test]
fn closed_form_reverse_flow_follows_the_model_in_hand_values() {
    let m = closed_form();
    let s1 = 0.105 / (1.0 + 18.2 * 0.105 * 15.0_f64.powf(-0.9));
    let slope = 0.8 * s1;
    assert!((0.07..=0.09).contains(&slope), "{slope}");
    assert!((m.reverse().slope_per_deg - slope).abs() < 1e-15);
    assert_eq!(m.reverse().zero_lift_theta_deg, 0.0);
    let cl = |a: f64| m.coefficients_deg(a).cl;
    assert_eq!(cl(180.0), 0.0);
    for d in [0.5, 3.0, 6.75] {
        assert!((cl(180.0 - d) + slope * d).abs() < 1e-12, "{d}");
        assert!((cl(-180.0 + d) - slope * d).abs() < 1e-12, "{d}");
    }
    let peak = slope * (6.75 + 1.125);
    assert!((cl(171.0) + peak).abs() < 1e-12);
    assert!((cl(-171.0) - peak).abs() < 1e-12);
    assert!((cl(162.0) + 0.75 * peak).abs() < 1e-12);
    // The stall is the extreme of the reverse range (20 deg from 180; beyond
    // it the post-stall hump rises again, towards -0.98 at 140 deg in
    // Sheldahl & Klimas' NACA 0015).
    for k in 1..200 {
        let a = 160.0 + 0.1 * k as f64;
        assert!(cl(a) >= cl(171.0) - 1e-12, "{a}");
        assert!((cl(-a) + cl(a)).abs() < 1e-12, "{a}");
    }
}

/// Away from 180 (|theta| >= the join) the closed form is AERODAS bit for bit,
/// and its drag is AERODAS' everywhere (so cd(90) is the flat-plate CD2max);
/// the join lies beyond the reflected CL1 branch, and the lift is continuous
/// across it.
#[test]
fn closed_form_keeps_aerodas_drag_everywhere_and_lift_away_from_180() {
    let m = closed_form();
    let aerodas = Aerodas::new(NACA0012_PARAMS).unwrap();
    let [join_neg, join_pos] = m.reverse().join_deg;
    assert!((REVERSE_JOIN_MIN_DEG..=REVERSE_JOIN_MAX_DEG).contains(&join_neg));
    assert_eq!(join_neg, join_pos, "symmetric section");
    for k in 0..=36_000 {
        let a = -180.0 + 0.01 * k as f64;
        let (c, r) = (aerodas.coefficients_deg(a), m.coefficients_deg(a));
        assert_eq!(c.cd, r.cd, "{a}");
        let theta = reverse_theta_deg(a);
        if theta.abs() >= join_pos {
            assert_eq!(c.cl, r.cl, "{a}");
        }
        if theta.abs() >= join_pos - 2.0 && theta.abs() <= 60.0 {
            assert_eq!(c.cl, aerodas.cl2_branch_deg(a), "CL1 branch at {a}");
        }
    }
    let plate = aerodas.derived().cd2max;
    assert!((m.coefficients_deg(90.0).cd - plate).abs() < 1e-12);
    for side in [1.0, -1.0] {
        let at_join = side * (180.0 - join_pos);
        let gap =
            (m.coefficients_deg(at_join + 1e-6).cl - m.coefficients_deg(at_join - 1e-6).cl).abs();
        assert!(gap < 1e-6, "step {gap} at the join");
    }
    let r = m.coefficients((171.0_f64).to_radians() + 4.0 * std::f64::consts::PI, 1e3);
    let d = m.coefficients_deg(171.0);
    assert!((r.cl - d.cl).abs() < 1e-12 && (r.cd - d.cd).abs() < 1e-12);
}

#[test]
fn zero_lift_angle_too_close_to_the_reverse_stall_is_rejected() {
    let cambered = Aerodas::new(AerodasParams {
        a0_deg: -7.0,
        ..NACA0012_PARAMS
    })
    .unwrap();
    match AerodasReverseFlow::new(cambered) {
        Err(AeroError::InvalidParameter { name, value, .. }) => {
            assert_eq!(name, "a0_deg");
            assert_eq!(value, -7.0);
        }
        other => panic!("{other:?}"),
    }
    let moderate = Aerodas::new(AerodasParams {
        a0_deg: -3.0,
        ..NACA0012_PARAMS
    })
    .unwrap();
    let m = AerodasReverseFlow::new(moderate).unwrap();
    // Thin-airfoil zero lift in reversed flow at alpha = 180 - A0 = 183 deg,
    // i.e. -177 deg; at 180 deg cl = slope A0 (the camber, reversed relative
    // to the flow, lifts the other way).
    assert_eq!(m.reverse().zero_lift_theta_deg, 3.0);
    assert!(m.coefficients_deg(-177.0).cl.abs() < 1e-12);
    let slope = m.reverse().slope_per_deg;
    assert!((m.coefficients_deg(180.0).cl + 3.0 * slope).abs() < 1e-12);
}
