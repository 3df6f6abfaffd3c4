//! Ping-pong round trips over shared memory, echo in a second thread:
//!
//! - `latency/shm_spin`: the project's link (`ShmPlantLink` / `ShmFswLink`,
//!   `WaitPolicy::Spin`), a [`SensorFrame`] out and an [`ActuatorCommand`] echoing
//!   its sequence back, the echo side being `fsw_interface::latency::run_echo`
//!   (what `sim latency --echo` runs);
//! - `latency/raw_iceoryx2`: the same two payloads over two plain iceoryx2
//!   publish-subscribe services (`ipc::Service`, default options), both sides
//!   polling `receive` with the link's own pause (`spin::spin_pause`: spin
//!   5 us, then `sched_yield`, so a peer on the same core gets to run), no
//!   wake-up events, no handshake, no checks.
//!
//! Both run one ping-pong loop ([`ping_pong`]), the plant side and the echo
//! pinned to two different CPUs when there are two (as `sim latency` does).
//! The gap between the two is what the link adds to iceoryx2. One iteration is
//! one round trip. Run with
//! `cargo bench -p fsw_interface --bench latency -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use fsw_interface::cpu::{CpuPair, pin_current_thread};
use fsw_interface::latency::{ECHO_TIMEOUT, run_echo};
use fsw_interface::messages::{HANDSHAKE_FLAG_END_OF_RUN, ROLE_PLANT};
use fsw_interface::shm::{ShmConfig, ShmFswLink, ShmPlantLink};
use fsw_interface::spin::spin_pause;
use fsw_interface::{ActuatorCommand, Handshake, PlantLink, SensorFrame, WaitPolicy};
use iceoryx2::prelude::{NodeBuilder, ServiceName, ipc};
use std::cell::{Cell, RefCell};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Pins the calling thread to the plant's CPU and returns the echo's, when
/// this process may run on two CPUs (as `sim latency` does by default).
fn pin_plant_side() -> Option<usize> {
    let cpus = CpuPair::first_two_allowed()?;
    pin_current_thread(cpus.plant).expect("pin the plant side");
    Some(cpus.fsw)
}

/// Pins the calling (echo) thread to `cpu`, if given.
fn pin_echo_side(cpu: Option<usize>) {
    if let Some(cpu) = cpu {
        pin_current_thread(cpu).expect("pin the echo side");
    }
}

/// Sequence number that tells the raw echo thread to stop.
const STOP: u64 = u64::MAX;
/// Sequence number of the raw connection probe (answered, not measured).
const PROBE: u64 = u64::MAX - 1;

/// `iters` round trips from `*sequence` on (which moves on by `iters`), timed:
/// `send` publishes the frame of a sequence number, `receive` polls for a
/// command (`None`: nothing yet) until the one echoing it arrives.
fn ping_pong(
    iters: u64,
    sequence: &mut u64,
    mut send: impl FnMut(SensorFrame),
    mut receive: impl FnMut() -> Option<ActuatorCommand>,
) -> Duration {
    let start = Instant::now();
    for _ in 0..iters {
        let seq = *sequence;
        send(SensorFrame {
            sequence: seq,
            ..SensorFrame::default()
        });
        let sent = Instant::now();
        loop {
            match receive() {
                Some(c) if c.echoed_sequence == seq => break,
                Some(_) => {}
                None if sent.elapsed() > ECHO_TIMEOUT => {
                    panic!("no echo of frame {seq} within {ECHO_TIMEOUT:?}")
                }
                None => {}
            }
        }
        black_box(seq);
        *sequence += 1;
    }
    start.elapsed()
}

fn shm_spin(c: &mut Criterion) {
    fsw_interface::shm::init_logging();
    let run_id = format!("bench{}", std::process::id());
    let config = ShmConfig::new(&run_id, WaitPolicy::Spin);
    let mut plant = ShmPlantLink::open(&config).expect("plant link");
    let echo_config = config.clone();
    let echo_cpu = pin_plant_side();
    let echo = std::thread::spawn(move || {
        pin_echo_side(echo_cpu);
        let mut fsw = ShmFswLink::open(&echo_config).expect("FSW link");
        run_echo(&mut fsw, ECHO_TIMEOUT).expect("echo")
    });
    let hs = Handshake::new(ROLE_PLANT, &run_id, 0, 1_000_000, 0).expect("handshake");
    plant.send_handshake(&hs).expect("send handshake");
    let answer = plant
        .receive_handshake(ECHO_TIMEOUT)
        .expect("receive handshake")
        .expect("the echo thread answers");
    hs.check_compatible(&answer).expect("compatible answer");
    let mut sequence = 0u64;
    c.bench_function("latency/shm_spin", |b| {
        b.iter_custom(|iters| {
            let plant = RefCell::new(&mut plant);
            ping_pong(
                iters,
                &mut sequence,
                |frame| plant.borrow_mut().send_frame(&frame).expect("send frame"),
                || {
                    plant
                        .borrow_mut()
                        .receive_command(ECHO_TIMEOUT)
                        .expect("receive command")
                },
            )
        })
    });
    let end = Handshake {
        flags: HANDSHAKE_FLAG_END_OF_RUN,
        ..hs
    };
    plant.send_handshake(&end).expect("end of run");
    echo.join().expect("echo thread");
}

/// Service name `rotorsim_bench_raw/<pid>/<what>`.
fn raw_name(what: &str) -> ServiceName {
    ServiceName::new(&format!("rotorsim_bench_raw/{}/{what}", std::process::id()))
        .expect("service name")
}

/// The raw echo: answers every frame with a command echoing its sequence until [`STOP`].
fn raw_echo() {
    let node = NodeBuilder::new().create::<ipc::Service>().expect("node");
    let frames = node
        .service_builder(&raw_name("frame"))
        .publish_subscribe::<SensorFrame>()
        .open_or_create()
        .expect("frame service");
    let commands = node
        .service_builder(&raw_name("command"))
        .publish_subscribe::<ActuatorCommand>()
        .open_or_create()
        .expect("command service");
    let subscriber = frames.subscriber_builder().create().expect("subscriber");
    let publisher = commands.publisher_builder().create().expect("publisher");
    let mut idle_since = Instant::now();
    loop {
        let Some(sample) = subscriber.receive().expect("receive frame") else {
            spin_pause(idle_since.elapsed());
            continue;
        };
        idle_since = Instant::now();
        let sequence = sample.payload().sequence;
        drop(sample);
        if sequence == STOP {
            return;
        }
        let command = ActuatorCommand {
            echoed_sequence: sequence,
            ..ActuatorCommand::default()
        };
        publisher.send_copy(command).expect("send command");
    }
}

fn raw_iceoryx2(c: &mut Criterion) {
    fsw_interface::shm::init_logging();
    let node = NodeBuilder::new().create::<ipc::Service>().expect("node");
    let frames = node
        .service_builder(&raw_name("frame"))
        .publish_subscribe::<SensorFrame>()
        .open_or_create()
        .expect("frame service");
    let commands = node
        .service_builder(&raw_name("command"))
        .publish_subscribe::<ActuatorCommand>()
        .open_or_create()
        .expect("command service");
    let publisher = frames.publisher_builder().create().expect("publisher");
    let subscriber = commands.subscriber_builder().create().expect("subscriber");
    let echo_cpu = pin_plant_side();
    let echo = std::thread::spawn(move || {
        pin_echo_side(echo_cpu);
        raw_echo()
    });
    // A frame sent before the echo's subscriber exists is lost: probe until answered.
    let connected_by = Instant::now() + ECHO_TIMEOUT;
    'probe: loop {
        assert!(Instant::now() < connected_by, "the raw echo never answered");
        let probe = SensorFrame {
            sequence: PROBE,
            ..SensorFrame::default()
        };
        publisher.send_copy(probe).expect("send probe");
        let sent = Instant::now();
        while sent.elapsed() < Duration::from_millis(10) {
            match subscriber.receive().expect("receive") {
                Some(s) if s.payload().echoed_sequence == PROBE => break 'probe,
                Some(_) => {}
                None => spin_pause(sent.elapsed()),
            }
        }
    }
    let mut sequence = 0u64;
    c.bench_function("latency/raw_iceoryx2", |b| {
        b.iter_custom(|iters| {
            let idle_since = Cell::new(Instant::now());
            ping_pong(
                iters,
                &mut sequence,
                |frame| {
                    publisher.send_copy(frame).expect("send frame");
                    idle_since.set(Instant::now());
                },
                || match subscriber.receive().expect("receive command") {
                    Some(s) => Some(*s.payload()),
                    None => {
                        spin_pause(idle_since.get().elapsed());
                        None
                    }
                },
            )
        })
    });
    let stop = SensorFrame {
        sequence: STOP,
        ..SensorFrame::default()
    };
    publisher.send_copy(stop).expect("send stop");
    echo.join().expect("raw echo thread");
}

criterion_group!(benches, shm_spin, raw_iceoryx2);
criterion_main!(benches);
