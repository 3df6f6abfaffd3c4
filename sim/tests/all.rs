//! Every integration test of the `sim` crate in one test binary: the files of
//! this folder are its modules, so the release-profile dependencies are linked
//! once rather than once per file (`autotests = false` and one `[[test]]` in
//! Cargo.toml). A new test file gets a `#[path]` line here; the `test_layout`
//! test fails for a file that is in no test binary. Run one file's tests with
//! `cargo test --release -p sim --test all FILE_STEM::`.

// The shared helpers (closed_loop_common.rs, scenario_common.rs, plot_common/)
// are a module of each test file that uses them, as when each file was a binary.
#![allow(clippy::duplicate_mod)]

#[path = "actuators.rs"]
mod actuators;
#[path = "aero_aerodas.rs"]
mod aero_aerodas;
#[path = "aero_builtin.rs"]
mod aero_builtin;
#[path = "aero_database.rs"]
mod aero_database;
#[path = "aero_reverse_flow.rs"]
mod aero_reverse_flow;
#[path = "aero_table.rs"]
mod aero_table;
#[path = "atmosphere.rs"]
mod atmosphere;
#[path = "campaign_dispersion.rs"]
mod campaign_dispersion;
#[path = "campaign_spec.rs"]
mod campaign_spec;
#[path = "closed_loop.rs"]
mod closed_loop;
#[path = "closed_loop_faults.rs"]
mod closed_loop_faults;
#[path = "dynamics_drag.rs"]
mod dynamics_drag;
#[path = "dynamics_energy.rs"]
mod dynamics_energy;
#[path = "dynamics_mass.rs"]
mod dynamics_mass;
#[path = "dynamics_rotation.rs"]
mod dynamics_rotation;
#[path = "environment.rs"]
mod environment;
#[path = "environment_scenario.rs"]
mod environment_scenario;
#[path = "faults_matrix.rs"]
mod faults_matrix;
#[path = "faults_scenarios.rs"]
mod faults_scenarios;
#[path = "faults_schema.rs"]
mod faults_schema;
#[path = "gravity_scenario.rs"]
mod gravity_scenario;
#[path = "inflow_warm_start.rs"]
mod inflow_warm_start;
#[path = "integrate.rs"]
mod integrate;
#[path = "overrides.rs"]
mod overrides;
#[path = "overrides_cli.rs"]
mod overrides_cli;
#[path = "pitt_peters.rs"]
mod pitt_peters;
#[path = "plot_figure.rs"]
mod plot_figure;
#[path = "plot_report.rs"]
mod plot_report;
#[path = "plot_report_browser.rs"]
mod plot_report_browser;
#[path = "polar_database.rs"]
mod polar_database;
#[path = "rotor_bet.rs"]
mod rotor_bet;
#[path = "rotor_flap.rs"]
mod rotor_flap;
#[path = "rotor_flap_scenario.rs"]
mod rotor_flap_scenario;
#[path = "rotor_geometry_mass.rs"]
mod rotor_geometry_mass;
#[path = "rotor_hot_path.rs"]
mod rotor_hot_path;
#[path = "rotor_inflow.rs"]
mod rotor_inflow;
#[path = "runner.rs"]
mod runner;
#[path = "scenario_bounds.rs"]
mod scenario_bounds;
#[path = "scenario_errors.rs"]
mod scenario_errors;
#[path = "scenario_files.rs"]
mod scenario_files;
#[path = "scenario_inputs.rs"]
mod scenario_inputs;
#[path = "scenario_sections.rs"]
mod scenario_sections;
#[path = "sensors_models.rs"]
mod sensors_models;
#[path = "sensors_scenario.rs"]
mod sensors_scenario;
#[path = "summary.rs"]
mod summary;
#[path = "turbulence_levels.rs"]
mod turbulence_levels;
#[path = "turbulence_runs.rs"]
mod turbulence_runs;
#[path = "turbulence_spectra.rs"]
mod turbulence_spectra;
