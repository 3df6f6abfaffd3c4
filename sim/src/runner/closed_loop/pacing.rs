//! Real-time pacing on the monotonic clock: sleep to an absolute time shortly
//! before a step's slot (`clock_nanosleep` with `TIMER_ABSTIME` on
//! `CLOCK_MONOTONIC`, the clock of [`Instant`]), then spin.
//!
//! A sleep on this kind of machine overshoots by up to a few hundred
//! microseconds now and then; with 1 ms slots that is a deadline miss. Measured
//! over the 59 s baseline at 1 kHz / 100 Hz: a 200 us spin gave 93 to 158
//! misses (0.16 to 0.27 %), a 1 ms spin 3 (0.005 %). So the plant busy-waits
//! through the last [`SPIN_BEFORE_SLOT`] of every wait: at 1 kHz one core is
//! busy; slower slots (a real-time factor below 1) still sleep most of the time.
//! The sleep ends at an absolute time, so the time spent between reading the
//! clock and entering the sleep (or a signal that interrupts it) does not push
//! the wake-up later.
//!
//! Under `SCHED_FIFO` (`sim run --rt-sched`) a wake-up preempts every normal
//! task at once and has no timer slack, so the spin shrinks to
//! [`SPIN_BEFORE_SLOT_FIFO`]. It must: a real-time thread that never sleeps is
//! throttled by the kernel for 50 ms of every second (`sched_rt_runtime_us`
//! 950000 of 1000000), 5 % of the slots.

use rustix::thread::{ClockId, Timespec, clock_nanosleep_absolute};
use std::time::{Duration, Instant};

/// Spin (instead of sleeping) for the last part of a wait.
pub(super) const SPIN_BEFORE_SLOT: Duration = Duration::from_millis(1);
/// [`SPIN_BEFORE_SLOT`] for a plant thread under `SCHED_FIFO`.
pub(super) const SPIN_BEFORE_SLOT_FIFO: Duration = Duration::from_micros(150);

/// Slots of one plant step each, `dt / factor` of wall time long.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pacer {
    start: Instant,
    slot_s: f64,
    spin: Duration,
}

impl Pacer {
    /// Slots of `dt_s / factor` from now on, spinning through the last
    /// [`SPIN_BEFORE_SLOT`] of each wait ([`SPIN_BEFORE_SLOT_FIFO`] when the
    /// calling thread runs under `SCHED_FIFO`).
    pub(super) fn start(dt_s: f64, factor: f64) -> Self {
        let spin = if fsw_interface::cpu::current_thread_is_fifo() {
            SPIN_BEFORE_SLOT_FIFO
        } else {
            SPIN_BEFORE_SLOT
        };
        Self {
            start: Instant::now(),
            slot_s: dt_s / factor,
            spin,
        }
    }

    /// Wall-clock start of the slot of step `k`.
    pub(super) fn slot_start(&self, k: u64) -> Instant {
        self.start + Duration::from_secs_f64(k as f64 * self.slot_s)
    }

    /// Time left before the slot of step `k` begins (None: it has begun).
    pub(super) fn until_slot(&self, k: u64) -> Option<Duration> {
        let remaining = self.slot_start(k).saturating_duration_since(Instant::now());
        (!remaining.is_zero()).then_some(remaining)
    }

    /// One pause of a wait with `remaining` left: a sleep to the absolute time
    /// the spin margin before its end, or a spin-loop hint in that last part.
    pub(super) fn pause(&self, remaining: Duration) {
        if remaining > self.spin {
            sleep_until(absolute_monotonic(remaining - self.spin));
        } else {
            std::hint::spin_loop();
        }
    }

    /// True when step `k`, finishing now, overran its slot.
    pub(super) fn missed_deadline(&self, k: u64) -> bool {
        Instant::now() > self.slot_start(k + 1)
    }
}

/// `CLOCK_MONOTONIC` now plus `after`.
fn absolute_monotonic(after: Duration) -> Timespec {
    let now = rustix::time::clock_gettime(ClockId::Monotonic);
    let nanos = now.tv_nsec as u64 + u64::from(after.subsec_nanos());
    Timespec {
        tv_sec: now.tv_sec + after.as_secs() as i64 + (nanos / 1_000_000_000) as i64,
        tv_nsec: (nanos % 1_000_000_000) as _,
    }
}

/// Sleeps until `deadline` on `CLOCK_MONOTONIC` (an interrupted sleep is
/// resumed to the same deadline; any other failure ends it: the caller's wait
/// loop then spins to the slot).
fn sleep_until(deadline: Timespec) {
    while let Err(rustix::io::Errno::INTR) = clock_nanosleep_absolute(ClockId::Monotonic, &deadline)
    {
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pause_never_sleeps_past_the_spin_margin() {
        let pacer = Pacer::start(1e-3, 1.0);
        assert_eq!(pacer.spin, SPIN_BEFORE_SLOT);
        let t0 = Instant::now();
        pacer.pause(Duration::from_millis(3));
        let slept = t0.elapsed();
        assert!(slept >= Duration::from_millis(2), "{slept:?}");
        let t1 = Instant::now();
        pacer.pause(Duration::from_micros(500));
        assert!(t1.elapsed() < Duration::from_millis(500));
    }

    #[test]
    fn absolute_deadlines_carry_nanoseconds_into_seconds() {
        let d = absolute_monotonic(Duration::new(1, 999_999_999));
        assert!((0..1_000_000_000).contains(&d.tv_nsec));
    }
}
