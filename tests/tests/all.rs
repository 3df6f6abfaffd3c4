//! Every integration test of the end-to-end tests in one test binary: the files of
//! this folder are its modules, so the release-profile dependencies are linked
//! once rather than once per file (`autotests = false` and one `[[test]]` in
//! Cargo.toml). A new test file gets a `#[path]` line here; the `test_layout`
//! test fails for a file that is in no test binary. Run one file's tests with
//! `cargo test --release -p tests --test all FILE_STEM::`.

#[path = "airfoils_cli.rs"]
mod airfoils_cli;
#[path = "atmos_cli.rs"]
mod atmos_cli;
#[path = "baseline.rs"]
mod baseline;
#[path = "campaign_cli.rs"]
mod campaign_cli;
#[path = "campaign_slurm.rs"]
mod campaign_slurm;
#[path = "cli_errors.rs"]
mod cli_errors;
#[path = "faults_cli.rs"]
mod faults_cli;
#[path = "fsw_loop.rs"]
mod fsw_loop;
#[path = "gust_runs.rs"]
mod gust_runs;
#[path = "physics_runs.rs"]
mod physics_runs;
#[path = "plot_cli.rs"]
mod plot_cli;
#[path = "recovery.rs"]
mod recovery;
#[path = "recovery_faults.rs"]
mod recovery_faults;
#[path = "report_cli.rs"]
mod report_cli;
#[path = "rotor_flap_gust.rs"]
mod rotor_flap_gust;
#[path = "rotor_loads_cli.rs"]
mod rotor_loads_cli;
#[path = "run_outputs.rs"]
mod run_outputs;
#[path = "runner_lib.rs"]
mod runner_lib;
#[path = "scenario_examples.rs"]
mod scenario_examples;
#[path = "sdk_examples.rs"]
mod sdk_examples;
#[path = "test_layout.rs"]
mod test_layout;
#[path = "thesis_figures.rs"]
mod thesis_figures;
