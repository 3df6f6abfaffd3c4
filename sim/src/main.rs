//! The `sim` command: runs scenarios and the physics tools of the plant.
//!
//! Exit codes: 0 success, 1 run-time failure, 2 bad input (scenario file or
//! command-line value).

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    fsw_interface::shm::init_logging();
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::from(cli::exit_code_for(&err))
        }
    }
}
