//! A finished run's output files read back for tests: `telemetry.csv` as a
//! header and rows of numbers, `events.csv` as (t_s, event, detail).
//!
//! One module for both test suites that read run outputs: the `tests` crate
//! (its library re-exports these) and the `sim` crate's closed-loop tests,
//! which include this file by path (it uses nothing but `std` and `csv`).

#![allow(dead_code)]

use std::path::Path;

/// Reads `dir/telemetry.csv` into its header and rows of numbers.
pub fn read_telemetry(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(dir.join("telemetry.csv")).expect("telemetry.csv");
    let header = reader
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            r.expect("row")
                .iter()
                .map(|v| v.parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Index of column `name` in a telemetry header.
pub fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("telemetry has no column {name}"))
}

/// `dir/events.csv` as (t_s, event, detail), in file order.
pub fn read_events(dir: &Path) -> Vec<(f64, String, String)> {
    let mut reader = csv::Reader::from_path(dir.join("events.csv")).expect("events.csv");
    reader
        .records()
        .map(|r| {
            let r = r.expect("event row");
            (
                r[0].parse().expect("t_s"),
                r[1].to_string(),
                r[2].to_string(),
            )
        })
        .collect()
}
