//! Ping-pong latency benchmark over a real link with the real message sizes.
//!
//! The plant side sends a [`SensorFrame`] k, the echo side answers with an
//! [`ActuatorCommand`] echoing k, and the plant times the round trip (send to
//! receipt, monotonic clock). Over shared memory the echo side is another
//! process (the caller supplies its command line); in-process it is a thread.

use crate::cpu::{CpuPair, pin_current_thread, pin_process};
use crate::inproc;
use crate::messages::{ROLE_FSW, ROLE_PLANT};
use crate::shm::{ShmConfig, ShmPlantLink};
use crate::timing::{LatencyRecorder, Percentiles};
use crate::transport::{FswLink, PeerStatus, PlantLink, TransportError, WaitPolicy};
use crate::{ActuatorCommand, Handshake, HandshakeError, SensorFrame};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// Round trips run before the measured ones (page faults, caches, scheduler).
pub const WARMUP_FRAMES: u64 = 200;
/// Longest wait for one echo, or for the echo peer's handshake.
pub const ECHO_TIMEOUT: Duration = Duration::from_secs(5);
/// FSW period written in the benchmark handshake, ns (informative only).
const BENCH_PERIOD_NS: u64 = 1_000_000;

/// Failures of the benchmark.
#[derive(Debug, thiserror::Error)]
pub enum LatencyError {
    /// The link failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// The echo peer's handshake does not match.
    #[error(transparent)]
    Handshake(#[from] HandshakeError),
    /// The echo peer did not answer in time.
    #[error("no echo of frame {sequence} within {timeout_ms} ms (peer {peer:?})")]
    Timeout {
        /// Sequence number of the unanswered frame.
        sequence: u64,
        /// The timeout, ms.
        timeout_ms: u128,
        /// Liveness of the peer at the time-out.
        peer: PeerStatus,
    },
    /// The echo process could not be started or failed.
    #[error("echo process: {0}")]
    EchoProcess(String),
    /// A thread or process could not be pinned to its CPU.
    #[error("{0}")]
    Pinning(String),
    /// The number of frames is zero.
    #[error("at least one frame is needed")]
    NoFrames,
}

/// Which transport the benchmark runs over.
#[derive(Debug)]
pub enum Transport {
    /// In-process crossbeam channels, echo in a thread.
    Inproc,
    /// iceoryx2 shared memory; `echo` starts the echo process for `run_id`
    /// (e.g. `sim latency --echo --run-id <run_id>`).
    Shm {
        /// Run id of the benchmark's services.
        run_id: String,
        /// Command line of the echo process (boxed: a `Command` is large).
        echo: Box<Command>,
    },
}

/// Runs `frames` measured round trips (after [`WARMUP_FRAMES`]) waiting per
/// `wait` on the plant side, and returns their percentiles (us). With `cpus`
/// the calling thread is pinned to `cpus.plant` (it stays pinned) and the echo
/// thread or process to `cpus.fsw`.
pub fn run_ping_pong(
    transport: Transport,
    wait: WaitPolicy,
    frames: u64,
    cpus: Option<CpuPair>,
) -> Result<Percentiles, LatencyError> {
    if frames == 0 {
        return Err(LatencyError::NoFrames);
    }
    if let Some(cpus) = cpus {
        pin_current_thread(cpus.plant).map_err(|e| pin_error("plant", cpus.plant, e))?;
    }
    let echo_cpu = cpus.map(|c| c.fsw);
    match transport {
        Transport::Inproc => run_inproc(wait, frames, echo_cpu),
        Transport::Shm { run_id, echo } => run_shm(&run_id, *echo, wait, frames, echo_cpu),
    }
}

fn pin_error(who: &str, cpu: usize, e: std::io::Error) -> LatencyError {
    LatencyError::Pinning(format!("pinning the {who} to CPU {cpu}: {e}"))
}

fn run_inproc(
    wait: WaitPolicy,
    frames: u64,
    echo_cpu: Option<usize>,
) -> Result<Percentiles, LatencyError> {
    let (mut plant, mut fsw) = inproc::link_pair(wait);
    let echo = std::thread::spawn(move || {
        if let Some(cpu) = echo_cpu {
            pin_current_thread(cpu).map_err(|e| pin_error("echo thread", cpu, e))?;
        }
        run_echo(&mut fsw, ECHO_TIMEOUT)
    });
    let result = connect_and_measure(&mut plant, "inproc", frames);
    drop(plant);
    let echoed = echo
        .join()
        .map_err(|_| LatencyError::EchoProcess("echo thread panicked".to_string()))?;
    let stats = result?;
    echoed?;
    Ok(stats)
}

fn run_shm(
    run_id: &str,
    mut echo: Command,
    wait: WaitPolicy,
    frames: u64,
    echo_cpu: Option<usize>,
) -> Result<Percentiles, LatencyError> {
    let mut plant = ShmPlantLink::open(&ShmConfig::new(run_id, wait))?;
    let mut child = echo
        .spawn()
        .map_err(|e| LatencyError::EchoProcess(format!("cannot start: {e}")))?;
    if let Some(cpu) = echo_cpu
        && let Err(e) = pin_process(child.id(), cpu)
    {
        let _ = child.kill();
        let _ = child.wait();
        return Err(pin_error("echo process", cpu, e));
    }
    let result = connect_and_measure(&mut plant, run_id, frames);
    let exit = reap_echo(&mut child, ECHO_TIMEOUT);
    drop(plant);
    let stats = result?;
    exit?;
    Ok(stats)
}

/// Waits for the echo process to exit (it does after the end-of-run handshake),
/// killing it after `timeout`.
fn reap_echo(child: &mut Child, timeout: Duration) -> Result<(), LatencyError> {
    let deadline = Instant::now() + timeout;
    loop {
        match child.try_wait() {
            Ok(Some(status)) if status.success() => return Ok(()),
            Ok(Some(status)) => {
                return Err(LatencyError::EchoProcess(format!("exited with {status}")));
            }
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(5)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(LatencyError::EchoProcess(
                    "did not exit; killed".to_string(),
                ));
            }
            Err(e) => return Err(LatencyError::EchoProcess(e.to_string())),
        }
    }
}

/// Handshake, warm-up, measured round trips, end of run.
fn connect_and_measure(
    plant: &mut dyn PlantLink,
    run_id: &str,
    frames: u64,
) -> Result<Percentiles, LatencyError> {
    let hs = Handshake::new(ROLE_PLANT, run_id_or_bench(run_id), 0, BENCH_PERIOD_NS, 0)
        .map_err(TransportError::from)?;
    plant.send_handshake(&hs)?;
    let answer = plant
        .receive_handshake(ECHO_TIMEOUT)?
        .ok_or_else(|| timeout_error(plant, 0))?;
    hs.check_compatible(&answer)?;
    let result = measure_round_trips(plant, frames);
    let end = Handshake {
        flags: crate::messages::HANDSHAKE_FLAG_END_OF_RUN,
        ..hs
    };
    plant.send_handshake(&end)?;
    result
}

/// The run id written in the handshake (`inproc` has none of its own).
fn run_id_or_bench(run_id: &str) -> &str {
    if run_id.is_empty() { "bench" } else { run_id }
}

/// Sends [`WARMUP_FRAMES`] then `frames` frames, one at a time, and times each
/// round trip from send to the receipt of its echo, ns.
pub fn measure_round_trips(
    plant: &mut dyn PlantLink,
    frames: u64,
) -> Result<Percentiles, LatencyError> {
    let mut recorder = LatencyRecorder::with_capacity(frames as usize);
    for sequence in 0..WARMUP_FRAMES + frames {
        let rtt_ns = round_trip_ns(plant, sequence)?;
        if sequence >= WARMUP_FRAMES {
            recorder.record_ns(rtt_ns);
        }
    }
    Ok(recorder.percentiles())
}

/// One round trip of frame `sequence`, ns.
fn round_trip_ns(plant: &mut dyn PlantLink, sequence: u64) -> Result<u64, LatencyError> {
    let frame = SensorFrame {
        sequence,
        ..SensorFrame::default()
    };
    let start = Instant::now();
    plant.send_frame(&frame)?;
    loop {
        let remaining = ECHO_TIMEOUT.saturating_sub(start.elapsed());
        match plant.receive_command(remaining)? {
            Some(c) if c.echoed_sequence == sequence => {
                return Ok(start.elapsed().as_nanos() as u64);
            }
            Some(_) => {} // a stale echo: keep waiting for ours
            None => return Err(timeout_error(plant, sequence)),
        }
    }
}

fn timeout_error(plant: &mut dyn PlantLink, sequence: u64) -> LatencyError {
    let peer = plant.peer_status().unwrap_or(PeerStatus::Gone);
    LatencyError::Timeout {
        sequence,
        timeout_ms: ECHO_TIMEOUT.as_millis(),
        peer,
    }
}

/// The echo side: answers the plant handshake, then echoes every frame as a
/// command until the end-of-run handshake; fails after `idle_timeout` without
/// a frame or when the plant is gone. Returns the number of frames echoed.
pub fn run_echo(link: &mut dyn FswLink, idle_timeout: Duration) -> Result<u64, LatencyError> {
    let hs = link
        .receive_handshake(idle_timeout)?
        .ok_or(LatencyError::Timeout {
            sequence: 0,
            timeout_ms: idle_timeout.as_millis(),
            peer: PeerStatus::NotConnected,
        })?;
    let answer = Handshake {
        role: ROLE_FSW,
        ..hs
    };
    link.send_handshake(&answer)?;
    let mut echoed = 0;
    let mut last_frame = Instant::now();
    loop {
        let slice = Duration::from_millis(20);
        if let Some(frame) = link.receive_frame(slice)? {
            echo_frame(link, &frame)?;
            echoed += 1;
            last_frame = Instant::now();
            continue;
        }
        if link.end_of_run()? {
            return Ok(echoed);
        }
        if last_frame.elapsed() >= idle_timeout || link.peer_status()? == PeerStatus::Gone {
            return Err(LatencyError::Timeout {
                sequence: echoed,
                timeout_ms: idle_timeout.as_millis(),
                peer: link.peer_status()?,
            });
        }
    }
}

fn echo_frame(link: &mut dyn FswLink, frame: &SensorFrame) -> Result<(), LatencyError> {
    let command = ActuatorCommand {
        echoed_sequence: frame.sequence,
        ..ActuatorCommand::default()
    };
    link.send_command(&command)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inproc_ping_pong_counts_every_frame() {
        let p = run_ping_pong(Transport::Inproc, WaitPolicy::default(), 500, None).unwrap();
        assert_eq!(p.count, 500);
        assert!(p.p50 > 0.0 && p.p50 <= p.p99 && p.p99 <= p.max, "{p:?}");
    }

    #[test]
    fn zero_frames_is_an_error() {
        assert!(matches!(
            run_ping_pong(Transport::Inproc, WaitPolicy::Spin, 0, None),
            Err(LatencyError::NoFrames)
        ));
    }
}
