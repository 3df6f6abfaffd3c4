//! `[[faults]]` end to end with real processes: the FSW process faults on a
//! child FSW over shared memory, byte-identical faulted runs (shm twice and
//! inproc), `--set` on fault keys, and the exit-2 cases.

use std::path::Path;
use tests::{
    column_values, fresh_dir, read_events, read_summary, read_telemetry, run_sim, scenario,
    write_scenario,
};

/// `sim run SCENARIO --quiet --out OUT EXTRA...`.
fn sim_run(scenario: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        scenario.to_str().expect("UTF-8 path"),
        "--quiet",
        "--out",
        out.to_str().expect("UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    run_sim(&args)
}

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn assert_ok(output: &std::process::Output, what: &str) {
    assert!(
        output.status.success(),
        "{what} failed ({:?}): {}",
        output.status.code(),
        stderr(output)
    );
}

#[test]
fn a_hung_fsw_process_sends_nothing_for_its_duration_then_answers_again() {
    let out = fresh_dir("faults-hang");
    let output = sim_run(
        &scenario("faults/fsw_hang_1s_hold"),
        &out,
        &["--t-end", "40"],
    );
    assert_ok(&output, "fsw hang");
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"], "time_limit", "{summary}");
    let ev = read_events(&out);
    assert!(ev.iter().any(|e| e.1 == "fault_start" && e.0 == 30.0));
    assert!(ev.iter().any(|e| e.1 == "fault_end" && e.0 == 31.0));
    assert!(
        !ev.iter().any(|e| e.1 == "fsw_lost"),
        "not waited for: {ev:?}"
    );
    // The command in force answered a frame before the hang throughout it,
    // and fresh frames again after it.
    let (header, rows) = read_telemetry(&out);
    let t = column_values(&header, &rows, "t_s");
    let seq = column_values(&header, &rows, "cmd_seq");
    let at = |time: f64| seq[t.iter().position(|&x| x >= time - 1e-9).unwrap()];
    assert!(at(30.9) < 3000.0, "{}", at(30.9));
    assert!(at(35.0) >= 3490.0, "{}", at(35.0));
    let timing = &summary["timing"];
    assert!(timing["lost_frames"].as_u64().unwrap() >= 99, "{timing}");
    assert_eq!(summary["faults"][0]["end_s"], 31.0);
}

#[test]
fn a_restarted_fsw_process_handshakes_again_and_flies_on() {
    let out = fresh_dir("faults-restart");
    let output = sim_run(&scenario("faults/fsw_restart"), &out, &["--t-end", "40"]);
    assert_ok(&output, "fsw restart");
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"], "time_limit", "{summary}");
    let ev = read_events(&out);
    let kill = ev.iter().find(|e| e.1 == "fsw_kill").expect("fsw_kill");
    assert_eq!(kill.0, 30.0);
    let rejoin = ev
        .iter()
        .find(|e| e.1 == "handshake" && e.2.starts_with("restarted:"))
        .expect("the new FSW handshakes");
    assert_eq!(rejoin.0, 30.0);
    assert_eq!(summary["fsw"]["handshake"]["count"], 2);
    let modes: Vec<_> = ev
        .iter()
        .filter(|e| e.1 == "fsw_mode" && e.0 >= 30.0)
        .collect();
    assert!(
        modes.iter().any(|e| e.2.contains("AUTOROTATION")),
        "the new FSW finds its way back: {modes:?}"
    );
}

#[test]
fn a_faulted_run_is_byte_identical_on_shm_twice_and_inproc() {
    let dir = fresh_dir("faults-identical");
    let text = tests::scenario_text("faults/link_dropout_1s")
        + "\n[[faults]]\ntarget = \"sensors.baro\"\nkind = \"noise\"\nsigma = 20.0\nat_s = 10.0\n\
           \n[[faults]]\ntarget = \"link.command\"\nkind = \"corrupt\"\nprobability = 0.3\nat_s = 20.0\nduration_s = 2.0\n";
    let path = write_scenario(&dir, "faulted.toml", &text);
    let mut texts = Vec::new();
    for (tag, extra) in [
        ("shm-a", vec![]),
        ("shm-b", vec![]),
        ("inproc", vec!["--transport", "inproc"]),
    ] {
        let out = dir.join(tag);
        let mut args = vec!["--t-end", "45"];
        args.extend(extra);
        assert_ok(&sim_run(&path, &out, &args), tag);
        texts.push(std::fs::read(out.join("telemetry.csv")).expect("telemetry"));
        let summary = read_summary(&out);
        assert!(summary["timing"]["rejected_commands"].as_u64().unwrap() > 30);
    }
    assert!(texts[0] == texts[1], "two shm runs differ");
    assert!(texts[0] == texts[2], "shm and inproc runs differ");
    let seeded = dir.join("seed-7");
    assert_ok(
        &sim_run(&path, &seeded, &["--t-end", "45", "--seed", "7"]),
        "seed 7",
    );
    assert!(std::fs::read(seeded.join("telemetry.csv")).unwrap() != texts[0]);
}

#[test]
fn fault_keys_take_set_overrides_like_any_key() {
    let out = fresh_dir("faults-set");
    let output = sim_run(
        &scenario("faults/link_dropout_1s"),
        &out,
        &[
            "--t-end",
            "25",
            "--set",
            "faults[0].at_s=20.0",
            "--set",
            "faults[0].duration_s=0.5",
        ],
    );
    assert_ok(&output, "--set faults[0]");
    let ev = read_events(&out);
    assert!(
        ev.iter().any(|e| e.1 == "fault_start" && e.0 == 20.0),
        "{ev:?}"
    );
    assert!(
        ev.iter().any(|e| e.1 == "fault_end" && e.0 == 20.5),
        "{ev:?}"
    );
    let bad = sim_run(
        &scenario("faults/link_dropout_1s"),
        &fresh_dir("faults-set-bad"),
        &["--set", "faults[0].probability=1.5"],
    );
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
    assert!(
        stderr(&bad).contains("faults[0].probability"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn runs_a_fault_cannot_act_in_exit_2_before_starting() {
    let out = fresh_dir("faults-refused");
    let hang = scenario("faults/fsw_hang_1s_hold");
    for extra in [
        vec!["--transport", "inproc"],
        vec!["--fsw", "none"],
        vec!["--fsw", "external"],
    ] {
        let output = sim_run(&hang, &out.join("x"), &extra);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{extra:?}: {}",
            stderr(&output)
        );
        let err = stderr(&output);
        assert!(
            err.contains("faults[0]") || err.contains("[[faults]]"),
            "{extra:?}: {err}"
        );
        assert!(
            !out.join("x").join("telemetry.csv").exists(),
            "nothing started"
        );
    }
    let sensors = scenario("faults/baro_stuck_at_deploy");
    let output = sim_run(&sensors, &out.join("y"), &["--fsw", "none"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("closed loop"),
        "{}",
        stderr(&output)
    );
    let text = tests::scenario_text("baseline")
        + "\n[[faults]]\ntarget = \"sensors.baro\"\nkind = \"jammed\"\nat_s = 1.0\n";
    let path = write_scenario(&out, "bad.toml", &text);
    let output = sim_run(&path, &out.join("z"), &[]);
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    assert!(
        err.contains("faults[0].kind") && err.contains("stuck"),
        "{err}"
    );
}
