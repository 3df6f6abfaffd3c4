//! The built-in sections are their closed-form models tabulated on a fine
//! alpha grid: the table must reproduce the model between the nodes.
//! `naca0012_aerodas` is AERODAS with the reverse-flow lift model.

use sim::aero::{
    Aerodas, AerodasReverseFlow, NACA0012_PARAMS, SectionModel, TABULATION_STEP_DEG, builtin,
    builtin_names,
};

#[test]
fn tabulated_naca0012_matches_closed_form_between_nodes() {
    let table = builtin("naca0012_aerodas").expect("built-in exists");
    let model = AerodasReverseFlow::new(Aerodas::new(NACA0012_PARAMS).unwrap()).unwrap();
    let mut worst_cl: f64 = 0.0;
    let mut worst_cd: f64 = 0.0;
    let mut worst_at = 0.0;
    // Off-node samples (0.0137 deg spacing), over the whole circle.
    for k in 0..26_000 {
        let alpha_deg = -179.99 + k as f64 * 0.0137;
        if alpha_deg > 180.0 {
            break;
        }
        let a = table.coefficients(alpha_deg.to_radians(), 1e6);
        let b = model.coefficients(alpha_deg.to_radians(), 1e6);
        if (a.cl - b.cl).abs() > worst_cl {
            worst_at = alpha_deg;
        }
        worst_cl = worst_cl.max((a.cl - b.cl).abs());
        worst_cd = worst_cd.max((a.cd - b.cd).abs());
    }
    // Where CL = max(CL1, CL2) switches branch (about 23 deg) the closed form
    // has a corner (its reflection near 156 deg lies inside the reverse-flow
    // model, which has a continuous slope): the slope jumps by about 0.3 per
    // deg, and linear
    // interpolation on a grid of step h cuts such a corner by at most
    // jump * h / 4. Elsewhere the error is second order, far smaller.
    let corner_bound = 0.31 * TABULATION_STEP_DEG / 4.0;
    assert!(
        worst_cl < corner_bound,
        "cl error {worst_cl} at {worst_at} deg"
    );
    assert!(worst_cd < corner_bound, "cd error {worst_cd}");
}

#[test]
fn unknown_builtin_is_none_and_names_are_listed() {
    assert!(builtin("naca9999").is_none());
    assert!(builtin_names().contains(&"naca0012"));
}
