//! Bad input through the real `sim` binary: exit code 2, an error naming the
//! file (or option), the key and the allowed range, and no outputs written.

use std::path::Path;
use std::process::Output;
use tests::{fresh_dir, run_sim, scenario, scenario_text, set_scenario_key, write_scenario};

/// Asserts exit code 2 and that stderr contains every one of `needles`.
fn assert_usage_error(output: &Output, needles: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(
        output.status.code(),
        Some(2),
        "expected exit code 2, stderr: {stderr}"
    );
    for needle in needles {
        assert!(stderr.contains(needle), "stderr lacks `{needle}`: {stderr}");
    }
    stderr
}

/// Runs `sim run` on `path` into a fresh folder and returns the output and folder.
fn run_into_fresh(path: &Path, tag: &str, extra: &[&str]) -> (Output, std::path::PathBuf) {
    let out = fresh_dir(tag).join("out");
    let mut args = vec![
        "run",
        path.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    (run_sim(&args), out)
}

/// The 1-based line number in `FILE:LINE:COL: ...` of the error message.
fn reported_line(stderr: &str, file: &str) -> usize {
    let after = stderr
        .split_once(&format!("{file}:"))
        .unwrap_or_else(|| panic!("no `{file}:LINE` in {stderr}"))
        .1;
    let digits: String = after.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().expect("line number after the file name")
}

#[test]
fn bad_scenario_keys_exit_2_naming_file_key_line_and_range() {
    // (table, key, value, what the message must contain besides file and key)
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "vehicle",
            "foo_bar",
            "1",
            &["unknown field `foo_bar`", "payload_mass_kg"],
        ),
        ("rotor", "blades", "20", &["20", "2 <= n <= 12"]),
        ("simulation", "dt_s", "0.5", &["0.5", "0.09"]),
        ("rotor", "collective_deg", "60.0", &["60", "45"]),
        ("initial", "altitude_m", "90000.0", &["90000", "86000"]),
        ("rotor", "inflow", "\"vortex\"", &["vortex", "uniform"]),
        ("environment", "wind_ned_mps", "[0.0, 0.0, 1e9]", &["200"]),
        ("deployment", "unfold_time_s", "-1.0", &["-1", "60"]),
        (
            "vehicle",
            "inertia_kgm2",
            "[0.4667, 0.4667, 0.1, 99.0]",
            &["4 item(s)", "exactly 3"],
        ),
        (
            "rotor",
            "blade_mass_kg",
            "1e308",
            &["value 1e308", "10000 kg per blade"],
        ),
        ("vehicle", "hub_height_m", "86000", &["86000", "100 m"]),
        (
            "vehicle",
            "drag_area_m2",
            "3.14e7",
            &["value 3.14e7", "100 m^2"],
        ),
    ];
    let dir = fresh_dir("bad-keys");
    for (i, (table, key, value, needles)) in cases.iter().enumerate() {
        let text = set_scenario_key(&scenario_text("baseline"), table, key, Some(value));
        let file = format!("bad{i}.toml");
        let path = write_scenario(&dir, &file, &text);
        let (output, out) = run_into_fresh(&path, &format!("bad-keys-{i}"), &[]);
        let dotted = format!("{table}.{key}");
        let mut all = vec![file.as_str(), dotted.as_str()];
        all.extend_from_slice(needles);
        let stderr = assert_usage_error(&output, &all);
        // The reported line is the one that holds the offending key.
        let line = reported_line(&stderr, &file);
        let line_text = text.lines().nth(line - 1).unwrap_or("");
        assert!(
            line_text.contains(key),
            "line {line} `{line_text}` does not hold `{key}`: {stderr}"
        );
        assert!(
            !out.join("telemetry.csv").exists(),
            "no outputs on bad input"
        );
    }
}

#[test]
fn missing_required_key_exits_2_naming_it() {
    let dir = fresh_dir("missing-key");
    let text = set_scenario_key(&scenario_text("baseline"), "simulation", "t_end_s", None);
    let path = write_scenario(&dir, "no_t_end.toml", &text);
    let (output, _) = run_into_fresh(&path, "missing-key-run", &[]);
    assert_usage_error(
        &output,
        &["no_t_end.toml", "simulation.t_end_s", "required"],
    );
}

#[test]
fn toml_syntax_error_exits_2_naming_the_file() {
    let dir = fresh_dir("syntax");
    let text = scenario_text("baseline").replace("dt_s = 0.001", "dt_s = = 0.001");
    let path = write_scenario(&dir, "syntax.toml", &text);
    let (output, _) = run_into_fresh(&path, "syntax-run", &[]);
    assert_usage_error(&output, &["syntax.toml", "TOML syntax error"]);
}

#[test]
fn missing_scenario_file_exits_2_naming_it() {
    let dir = fresh_dir("missing-file");
    let path = dir.join("does_not_exist.toml");
    let (output, _) = run_into_fresh(&path, "missing-file-run", &[]);
    assert_usage_error(&output, &["does_not_exist.toml", "cannot read"]);
    let rotor = run_sim(&[
        "rotor-loads",
        path.to_str().unwrap(),
        "--v-axial",
        "10",
        "--rpm",
        "300",
    ]);
    assert_usage_error(&rotor, &["does_not_exist.toml", "cannot read"]);
}

#[test]
fn atmosphere_out_of_range_exits_2_before_printing_anything() {
    let output = run_sim(&["atmos", "--alt", "90000"]);
    assert_usage_error(&output, &["--alt", "90000", "86000"]);
    // Every altitude is checked before the first row is printed.
    let output = run_sim(&["atmos", "--alt", "0,1000,90000"]);
    assert_usage_error(&output, &["--alt", "90000"]);
    assert!(output.stdout.is_empty(), "no partial table on bad input");
    let output = run_sim(&["atmos", "--alt", "0:1000:0"]);
    assert_usage_error(&output, &["--alt", "zero"]);
}

#[test]
fn bad_time_step_on_the_command_line_exits_2_naming_option_and_range() {
    let base = scenario("baseline");
    for (dt, needles) in [
        ("0.5", &["--dt", "0.5", "1e-5", "0.09"][..]),
        ("0.000001", &["--dt", "1e-6", "1e-5"][..]),
    ] {
        let (output, out) = run_into_fresh(&base, &format!("bad-dt-{dt}"), &["--dt", dt]);
        let mut all = vec!["baseline.toml"];
        all.extend_from_slice(needles);
        assert_usage_error(&output, &all);
        assert!(!out.join("telemetry.csv").exists());
    }
    // `--t-end=-3`: clap takes `-3` after a space for a flag.
    let (output, _) = run_into_fresh(&base, "bad-t-end", &["--t-end=-3"]);
    assert_usage_error(&output, &["--t-end", "-3"]);
    // Shorter than one step.
    let (output, _) = run_into_fresh(&base, "short-t-end", &["--t-end", "0.0001"]);
    assert_usage_error(&output, &["--t-end", "0.0001", "at least one time step"]);
}

#[test]
fn rotor_loads_bad_input_exits_2() {
    let base = scenario("baseline");
    let base = base.to_str().unwrap();
    let point = ["--v-axial", "10", "--rpm", "300"];
    let cases: &[(&[&str], &[&str])] = &[
        (&["--elements", "1"], &["--elements", "1", "2..=1000"]),
        (&["--azimuths", "0"], &["--azimuths", "0"]),
        (&["--alt", "90000"], &["--alt", "90000"]),
        (&["--collective", "120"], &["--collective", "120"]),
        (&["--rpm", "1e6"], &["--rpm"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["rotor-loads", base];
        args.extend_from_slice(&point);
        args.extend_from_slice(extra);
        let output = run_sim(&args);
        assert_usage_error(&output, needles);
        assert!(output.stdout.is_empty(), "no JSON on bad input {extra:?}");
    }
    // A scenario without a rotor cannot give rotor loads.
    let ballistic = scenario("ballistic_30km");
    let mut args = vec!["rotor-loads", ballistic.to_str().unwrap()];
    args.extend_from_slice(&point);
    assert_usage_error(&run_sim(&args), &["ballistic_30km.toml", "rotor"]);
}

#[test]
fn time_step_and_end_time_may_change_together() {
    // A scenario ending after 0.005 s: --dt 0.01 is too long for it, but not
    // for the --t-end 1 given with it.
    let dir = fresh_dir("dt-and-t-end");
    let text = set_scenario_key(
        &scenario_text("baseline"),
        "simulation",
        "t_end_s",
        Some("0.005"),
    );
    let path = write_scenario(&dir, "short.toml", &text);
    let (output, out) =
        run_into_fresh(&path, "dt-and-t-end-run", &["--t-end", "1", "--dt", "0.01"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(out.join("telemetry.csv").exists());
}

#[test]
fn an_unsafe_run_name_exits_2_and_writes_nothing() {
    let dir = fresh_dir("bad-name");
    for (i, name) in ["../escaped_dir", "/tmp/abs", "..", ""].iter().enumerate() {
        let text = set_scenario_key(
            &scenario_text("baseline"),
            "",
            "name",
            Some(&format!("{name:?}")),
        );
        let path = write_scenario(&dir, &format!("name{i}.toml"), &text);
        // No --out: the default output folder would be out/<name>/.
        let output = run_sim(&["run", path.to_str().unwrap(), "--quiet", "--fsw", "none"]);
        assert_usage_error(&output, &["key `name`", "A-Z a-z 0-9 . _ -"]);
    }
    assert!(!tests::workspace_root().join("escaped_dir").exists());
}

#[test]
fn a_duplicate_key_exits_2_naming_the_key() {
    let text =
        scenario_text("baseline").replacen("radius_m = 1.0", "radius_m = 1.0\nradius_m = 2.0", 1);
    let path = write_scenario(&fresh_dir("dup-key"), "dup.toml", &text);
    let (output, _) = run_into_fresh(&path, "dup-key-run", &[]);
    assert_usage_error(&output, &["dup.toml", "`rotor.radius_m`", "duplicate key"]);
}

#[test]
fn a_device_as_polar_file_exits_2_saying_so() {
    let text = set_scenario_key(&scenario_text("baseline"), "rotor", "airfoil", None);
    let text = set_scenario_key(&text, "rotor", "polar_file", Some("\"/dev/zero\""));
    let path = write_scenario(&fresh_dir("dev-zero"), "devzero.toml", &text);
    let (output, _) = run_into_fresh(&path, "dev-zero-run", &[]);
    assert_usage_error(
        &output,
        &["`rotor.polar_file`", "/dev/zero", "device or special file"],
    );
}

#[test]
fn bad_cpu_placement_exits_2_naming_the_flag_and_the_allowed_cpus() {
    let baseline = scenario("baseline.toml");
    let (output, out) = run_into_fresh(&baseline, "cpus_out_of_range", &["--cpus", "0,99999"]);
    assert_usage_error(&output, &["--cpus 0,99999", "CPU 99999", "allowed CPUs: "]);
    assert!(!out.exists(), "no outputs for a bad flag");
    let (output, _) = run_into_fresh(&baseline, "cpus_one_number", &["--cpus", "0"]);
    assert_usage_error(&output, &["--cpus 0", "PLANT,FSW", "allowed CPUs: "]);
    let (output, _) = run_into_fresh(&baseline, "rt_sched_lockstep", &["--rt-sched"]);
    assert_usage_error(&output, &["--rt-sched", "--realtime"]);
}
