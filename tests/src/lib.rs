//! Helpers for the end-to-end tests in `tests/tests/`: they run the built `sim`
//! binary on scenario files and read its outputs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod run_files;
pub use run_files::{column, read_events, read_telemetry};

/// Root folder of the workspace (the parent of this package).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests package sits inside the workspace")
        .to_path_buf()
}

/// A shipped scenario file by name (`baseline` -> `scenarios/baseline.toml`).
pub fn scenario(name: &str) -> PathBuf {
    workspace_root()
        .join("scenarios")
        .join(format!("{name}.toml"))
}

/// A fresh, empty output folder unique to `tag` under the target folder.
pub fn fresh_dir(tag: &str) -> PathBuf {
    let dir = workspace_root()
        .join("target")
        .join("e2e")
        .join(format!("{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create test output folder");
    dir
}

/// `text` without its `[rotor.hub]` table (up to the next table): the
/// quasi-static rigid rotor of the same scenario.
pub fn without_hub_table(text: &str) -> String {
    let Some(start) = text.find("[rotor.hub]") else {
        return text.to_string();
    };
    let rest = &text[start + 1..];
    let end = rest.find("\n[").map_or(text.len(), |i| start + 1 + i + 1);
    format!("{}{}", &text[..start], &text[end..])
}

/// Path of a workspace binary built beside the running test executable
/// (`target/<profile>/NAME`, whichever profile the tests were built with;
/// `cargo test --release --workspace` builds it first).
pub fn binary(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("test executable lies in target/<profile>/deps");
    let path = profile_dir.join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} not built: run the tests with `cargo test --release --workspace`",
        path.display()
    );
    path
}

/// Runs the `sim` binary with `args` from the workspace root.
pub fn run_sim(args: &[&str]) -> Output {
    Command::new(binary("sim"))
        .args(args)
        .current_dir(workspace_root())
        .env("IOX2_LOG_LEVEL", "Error")
        .output()
        .expect("start the sim binary")
}

/// Parses `dir/summary.json`.
pub fn read_summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json exists");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// Runs the `sim` binary with `args` and asserts that it exited with code 0.
pub fn run_sim_ok(args: &[&str]) -> Output {
    let output = run_sim(args);
    assert!(
        output.status.success(),
        "sim {args:?} failed ({:?}): {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// Runs `sim run SCENARIO --quiet --out OUT EXTRA...` (closed loop with the
/// scenario's own FSW unless EXTRA says otherwise) and asserts success.
pub fn run_closed_loop_ok(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        scenario.to_str().expect("UTF-8 scenario path"),
        "--quiet",
        "--out",
        out.to_str().expect("UTF-8 output path"),
    ];
    args.extend_from_slice(extra);
    run_sim_ok(&args)
}

/// Runs `sim run SCENARIO --quiet --out OUT --fsw none EXTRA...` and asserts success.
pub fn run_scenario(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut open_loop = vec!["--fsw", "none"];
    open_loop.extend_from_slice(extra);
    run_closed_loop_ok(scenario, out, &open_loop)
}

/// Text of a shipped scenario (`baseline` -> contents of `scenarios/baseline.toml`).
pub fn scenario_text(name: &str) -> String {
    std::fs::read_to_string(scenario(name)).expect("shipped scenario is readable")
}

/// Line range (start inclusive, end exclusive) of the body of table `[section]`
/// (or `[[section]]`, first occurrence) in `lines`; `""` is the top level.
fn section_body(lines: &[&str], section: &str) -> (usize, usize) {
    let is_header = |l: &str| is_table_header(l);
    let start = if section.is_empty() {
        0
    } else {
        let single = format!("[{section}]");
        let double = format!("[[{section}]]");
        lines
            .iter()
            .position(|l| l.trim() == single || l.trim() == double)
            .unwrap_or_else(|| panic!("scenario has no table [{section}]"))
            + 1
    };
    let end = lines[start..]
        .iter()
        .position(|l| is_header(l))
        .map_or(lines.len(), |i| start + i);
    (start, end)
}

/// True when `line` is a table header `[a.b]` or `[[a.b]]` (not a line of a
/// multi-line array such as `[0.0, 0.80],`).
fn is_table_header(line: &str) -> bool {
    let line = line.split('#').next().unwrap_or("").trim();
    let inner = line
        .strip_prefix('[')
        .and_then(|l| l.strip_suffix(']'))
        .map(|l| l.trim_start_matches('[').trim_end_matches(']').trim());
    inner.is_some_and(|name| {
        name.starts_with(|c: char| c.is_ascii_alphabetic())
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
    })
}

/// True when `line` assigns `key` (`key = ...`).
fn assigns(line: &str, key: &str) -> bool {
    line.trim_start()
        .strip_prefix(key)
        .is_some_and(|rest| rest.trim_start().starts_with('='))
}

/// Scenario `text` with `key` of table `section` (`""`: top level) set to the
/// TOML literal `value` (the whole line is replaced, or the key is added at the
/// start of the table) or removed when `value` is `None`.
pub fn set_scenario_key(text: &str, section: &str, key: &str, value: Option<&str>) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let (start, end) = section_body(&lines, section);
    let found = (start..end).find(|&i| assigns(lines[i], key));
    let new_line = value.map(|v| format!("{key} = {v}"));
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    match (found, new_line) {
        (Some(i), Some(line)) => out[i] = line,
        (Some(i), None) => {
            out.remove(i);
        }
        (None, Some(line)) => out.insert(start, line),
        (None, None) => panic!("scenario has no key {key} in [{section}] to remove"),
    }
    out.join("\n") + "\n"
}

/// The number assigned to `key` in table `section` of scenario `text`.
pub fn scenario_number(text: &str, section: &str, key: &str) -> f64 {
    let lines: Vec<&str> = text.lines().collect();
    let (start, end) = section_body(&lines, section);
    let line = lines[start..end]
        .iter()
        .find(|l| assigns(l, key))
        .unwrap_or_else(|| panic!("scenario has no key {key} in [{section}]"));
    let value = line.split_once('=').expect("assignment").1;
    let value = value.split('#').next().expect("value").trim();
    value
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {value} is not a number"))
}

/// Writes scenario `text` to `dir/file_name` and returns the path.
pub fn write_scenario(dir: &Path, file_name: &str, text: &str) -> PathBuf {
    let path = dir.join(file_name);
    std::fs::write(&path, text).expect("write scenario variant");
    path
}

/// The values of telemetry column `name`.
pub fn column_values(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let i = column(header, name);
    rows.iter().map(|r| r[i]).collect()
}

/// Parses the standard output of a command as JSON.
pub fn stdout_json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&output.stdout)
        )
    })
}
