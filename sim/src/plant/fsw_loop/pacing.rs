//! Real-time pacing on the monotonic clock: sleep until shortly before a
//! step's slot, then spin.
//!
//! A sleep on this kind of machine overshoots by up to a few hundred
//! microseconds now and then; with 1 ms slots that is a deadline miss. Measured
//! over the 59 s baseline at 1 kHz / 100 Hz: a 200 us spin gave 93 to 158
//! misses (0.16 to 0.27 %), a 1 ms spin 3 (0.005 %). So the plant busy-waits
//! through the last [`SPIN_BEFORE_SLOT`] of every wait: at 1 kHz one core is
//! busy; slower slots (a real-time factor below 1) still sleep most of the time.

use std::time::{Duration, Instant};

/// Spin (instead of sleeping) for the last part of a wait.
pub(super) const SPIN_BEFORE_SLOT: Duration = Duration::from_millis(1);

/// Slots of one plant step each, `dt / factor` of wall time long.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pacer {
    start: Instant,
    slot_s: f64,
}

impl Pacer {
    /// Slots of `dt_s / factor` from now on.
    pub(super) fn start(dt_s: f64, factor: f64) -> Self {
        Self {
            start: Instant::now(),
            slot_s: dt_s / factor,
        }
    }

    /// Wall-clock start of the slot of step `k`.
    pub(super) fn slot_start(&self, k: u64) -> Instant {
        self.start + Duration::from_secs_f64(k as f64 * self.slot_s)
    }

    /// Waits until the slot of step `k` begins.
    pub(super) fn wait_for_slot(&self, k: u64) {
        let target = self.slot_start(k);
        loop {
            let now = Instant::now();
            if now >= target {
                return;
            }
            let remaining = target - now;
            if remaining > SPIN_BEFORE_SLOT {
                std::thread::sleep(remaining - SPIN_BEFORE_SLOT);
            } else {
                std::hint::spin_loop();
            }
        }
    }

    /// True when step `k`, finishing now, overran its slot.
    pub(super) fn missed_deadline(&self, k: u64) -> bool {
        Instant::now() > self.slot_start(k + 1)
    }
}
