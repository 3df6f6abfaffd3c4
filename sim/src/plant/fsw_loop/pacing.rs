//! Real-time pacing on the monotonic clock: sleep until shortly before a
//! step's slot, then spin.

use std::time::{Duration, Instant};

/// Spin (instead of sleeping) for the last part of a wait.
const SPIN_BEFORE_SLOT: Duration = Duration::from_micros(200);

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
