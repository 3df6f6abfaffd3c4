//! Flapping blades on a free (6-DOF) vehicle through the real `sim` and `fsw` processes: the
//! shipped gust case stays upright through its 5 m/s gust and lands, and the baseline with a
//! crosswind and an articulated hub shows attitude motion.

use tests::{
    column_values, fresh_dir, read_summary, read_telemetry, run_closed_loop_ok, scenario,
    scenario_text, write_scenario,
};

/// Largest |roll| and |pitch|, deg, over the rows with `from_s <= t < to_s`.
fn max_attitude_deg(out: &std::path::Path, from_s: f64, to_s: f64) -> (f64, f64) {
    let (header, rows) = read_telemetry(out);
    let t = column_values(&header, &rows, "t_s");
    let roll = column_values(&header, &rows, "roll_deg");
    let pitch = column_values(&header, &rows, "pitch_deg");
    let pick = |v: &[f64]| {
        v.iter()
            .zip(&t)
            .filter(|(_, t)| (from_s..to_s).contains(*t))
            .map(|(x, _)| x.abs())
            .fold(0.0, f64::max)
    };
    (pick(&roll), pick(&pitch))
}

fn run_closed_loop(path: &std::path::Path, out: &std::path::Path) {
    run_closed_loop_ok(path, out, &[]);
    assert_eq!(read_summary(out)["outcome"], "landed");
}

#[test]
fn the_six_dof_gust_case_stays_upright_and_lands() {
    assert!(scenario_text("gust").contains("point_mass = false"));
    let out = fresh_dir("gust_flap");
    run_closed_loop(&scenario("gust"), &out);
    let (roll, pitch) = max_attitude_deg(&out, 0.0, 1e9);
    assert!(
        roll < 30.0 && pitch < 30.0,
        "roll {roll} deg, pitch {pitch} deg"
    );
    // The gust moves the vehicle (it is not held level): the attitude answers it.
    let (roll_gust, pitch_gust) = max_attitude_deg(&out, 20.0, 35.0);
    assert!(roll_gust.max(pitch_gust) > 1.0, "{roll_gust} {pitch_gust}");
    let (header, rows) = read_telemetry(&out);
    let beta1c = column_values(&header, &rows, "beta1c_deg");
    assert!(
        beta1c.iter().any(|b| b.abs() > 0.01),
        "the disc never tilted"
    );
}

/// The gust case's vehicle (the baseline rotor with an articulated hub, governed at the FSW's
/// default 1000 rpm) in a steady 4 m/s crosswind instead of the gust: the release into the
/// crosswind tilts it, flapping damps it out, and it lands upright.
#[test]
fn a_crosswind_descent_with_flapping_blades_shows_attitude_motion() {
    let gust = scenario_text("gust");
    let (start, end) = (
        gust.find("\n[[environment.gusts]]").unwrap(),
        gust.find("\n[fsw]").unwrap(),
    );
    let text = format!("{}{}", &gust[..start], &gust[end..]).replace(
        "wind_ned_mps = [0.0, 0.0, 0.0]",
        "wind_ned_mps = [0.0, 4.0, 0.0]",
    );
    let dir = fresh_dir("crosswind_flap");
    let path = write_scenario(&dir, "crosswind.toml", &text);
    let out = dir.join("out");
    run_closed_loop(&path, &out);
    let (roll, pitch) = max_attitude_deg(&out, 0.0, 1e9);
    assert!(roll.max(pitch) > 1.0, "no attitude motion: {roll} {pitch}");
    assert!(
        roll < 30.0 && pitch < 30.0,
        "roll {roll} deg, pitch {pitch} deg"
    );
    let (late_roll, late_pitch) = max_attitude_deg(&out, 30.0, 1e9);
    assert!(
        late_roll.max(late_pitch) < 1.0,
        "not damped: {late_roll} {late_pitch}"
    );
}
