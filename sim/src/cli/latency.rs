//! `sim latency`: ping-pong round trips over the real plant/FSW transport with
//! the real message sizes; prints `p50_us`, `p90_us`, `p99_us`, `p999_us`,
//! `max_us`, `frames` one per line, or one JSON object with `--json`.
//!
//! Over shm the echo peer is this executable again (`sim latency --echo
//! --run-id X`, hidden flags), started and reaped by the benchmark.

use anyhow::Context;
use fsw_interface::WaitPolicy;
use fsw_interface::cpu::CpuPair;
use fsw_interface::latency::{ECHO_TIMEOUT, Transport, run_echo, run_ping_pong};
use fsw_interface::shm::{ShmConfig, ShmFswLink};
use fsw_interface::timing::Percentiles;

use crate::cli::UsageError;
use crate::cli::int_arg::u64_in;
use crate::cli::wait_arg::WaitArgs;

/// Most round trips one benchmark measures.
const MAX_FRAMES: u64 = 100_000_000;

/// Transport of the benchmark.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportArg {
    /// iceoryx2 shared memory, echo in a second process.
    Shm,
    /// crossbeam channels, echo in a thread.
    Inproc,
}

/// Arguments of `sim latency`.
#[derive(clap::Args, Debug)]
pub struct LatencyArgs {
    /// Measured round trips (after a short warm-up; 1 ..= 100000000).
    #[arg(long, default_value_t = 10_000, allow_negative_numbers = true,
          value_parser = u64_in(1, MAX_FRAMES))]
    pub frames: u64,
    /// Transport.
    #[arg(long, value_enum, default_value_t = TransportArg::Shm)]
    pub transport: TransportArg,
    /// Wait policy of both sides.
    #[command(flatten)]
    pub wait: WaitArgs,
    /// CPUs of the plant side and of the echo, `PLANT,ECHO` (default: the
    /// first two CPUs this process may run on, when there are two; `any`: no
    /// pinning, the scheduler places both).
    #[arg(long, value_name = "PLANT,ECHO|any")]
    pub cpus: Option<String>,
    /// Print one JSON object instead of one line per figure.
    #[arg(long)]
    pub json: bool,
    /// Internal: run as the echo peer of run `--run-id`.
    #[arg(long, hide = true)]
    pub echo: bool,
    /// Internal: run id of the echo peer.
    #[arg(long, hide = true)]
    pub run_id: Option<String>,
}

/// Runs the benchmark (or the echo peer) and prints the figures.
pub fn run(args: &LatencyArgs) -> anyhow::Result<()> {
    let wait = args.wait.policy()?;
    if args.echo {
        return run_echo_peer(args, wait);
    }
    let transport = match args.transport {
        TransportArg::Inproc => Transport::Inproc,
        TransportArg::Shm => shm_transport(args)?,
    };
    let cpus = match args.cpus.as_deref() {
        None => CpuPair::first_two_allowed(),
        Some("any") => None,
        Some(text) => Some(CpuPair::parse("--cpus", text).map_err(UsageError)?),
    };
    let stats = run_ping_pong(transport, wait, args.frames, cpus).context("latency benchmark")?;
    print_stats(&stats, args.json)
}

/// The shm transport with this executable as the echo peer of a fresh run id.
fn shm_transport(args: &LatencyArgs) -> anyhow::Result<Transport> {
    let run_id = format!("lat-{}-{}", std::process::id(), unique_suffix());
    let exe = std::env::current_exe().context("locating the sim executable")?;
    let mut echo = std::process::Command::new(exe);
    echo.args(["latency", "--echo", "--run-id", &run_id])
        .args(args.wait.peer_args()?);
    Ok(Transport::Shm {
        run_id,
        echo: Box::new(echo),
    })
}

/// Low bits of the monotonic clock: two benchmarks of one pid never share a run id.
fn unique_suffix() -> u64 {
    fsw_interface::transport::monotonic_now_ns() % 1_000_000_000
}

fn run_echo_peer(args: &LatencyArgs, wait: WaitPolicy) -> anyhow::Result<()> {
    let run_id = args
        .run_id
        .as_deref()
        .ok_or_else(|| UsageError("--echo needs --run-id".to_string()))?;
    let mut config = ShmConfig::new(run_id, wait);
    config.node_name = "echo".to_string();
    let mut link = ShmFswLink::open(&config).context("opening the echo link")?;
    run_echo(&mut link, ECHO_TIMEOUT).context("echo peer")?;
    Ok(())
}

fn print_stats(stats: &Percentiles, json: bool) -> anyhow::Result<()> {
    if json {
        let value = serde_json::json!({
            "p50_us": stats.p50,
            "p90_us": stats.p90,
            "p99_us": stats.p99,
            "p999_us": stats.p999,
            "max_us": stats.max,
            "frames": stats.count,
        });
        println!("{value}");
    } else {
        println!("p50_us {}", stats.p50);
        println!("p90_us {}", stats.p90);
        println!("p99_us {}", stats.p99);
        println!("p999_us {}", stats.p999);
        println!("max_us {}", stats.max);
        println!("frames {}", stats.count);
    }
    Ok(())
}
