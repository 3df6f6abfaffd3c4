//! Sampling helpers shared by the sensor models: the sample clock
//! (sample-and-hold at a sensor's own rate), quantisation and a first-order lag.

/// Nanoseconds per second.
pub(crate) const NS_PER_S: f64 = 1e9;

/// Seconds between two sim times given in ns (0 when `later <= earlier`).
pub(crate) fn seconds_between(earlier_ns: u64, later_ns: u64) -> f64 {
    later_ns.saturating_sub(earlier_ns) as f64 / NS_PER_S
}

/// When a sensor takes a new sample: sample i is due at sim time i * period,
/// and the frame at sim time t takes sample floor(t / period) if it has not
/// been taken yet (frames come at their own rate, so a sensor faster than the
/// frame rate delivers its newest sample and a slower one holds its last).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleClock {
    period_ns: u64,
    last_index: Option<u64>,
}

impl SampleClock {
    /// A clock ticking at `rate_hz` (finite, > 0; the period is rounded to
    /// whole ns, at least 1 ns).
    pub fn from_rate_hz(rate_hz: f64) -> Self {
        let period_ns = (NS_PER_S / rate_hz).round().max(1.0) as u64;
        Self {
            period_ns,
            last_index: None,
        }
    }

    /// Sample period, ns.
    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// True when a sample not yet taken is due at sim time `t_ns` (and marks it taken).
    pub fn is_due(&mut self, t_ns: u64) -> bool {
        let index = t_ns / self.period_ns;
        if self.last_index == Some(index) {
            return false;
        }
        self.last_index = Some(index);
        true
    }
}

/// `x` rounded to the nearest multiple of `step_size` (`step_size <= 0`: unchanged).
pub fn quantize(x: f64, step_size: f64) -> f64 {
    if step_size > 0.0 {
        (x / step_size).round() * step_size
    } else {
        x
    }
}

/// `x` limited to `-range ..= range` (a sensor's full-scale saturation; a
/// non-positive range means no limit).
pub fn saturate(x: f64, range: f64) -> f64 {
    if range > 0.0 {
        x.clamp(-range, range)
    } else {
        x
    }
}

/// First-order lag y' = (x - y) / tau, discretised exactly for an input held
/// (zero-order hold) from one update to the next: an input step fed at t0
/// shows as 1 - exp(-(t - t0) / tau) at every later update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstOrderLag {
    time_constant_s: f64,
    state: Option<LagState>,
}

/// The lag's memory: time, held input and output of the last update.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LagState {
    t_ns: u64,
    input: f64,
    output: f64,
}

impl FirstOrderLag {
    /// A lag of time constant `time_constant_s`, s (0: no lag). The first
    /// input initialises the output (no start-up transient).
    pub fn new(time_constant_s: f64) -> Self {
        Self {
            time_constant_s,
            state: None,
        }
    }

    /// Feeds input `x` at sim time `t_ns`; returns the lagged output at
    /// `t_ns` (the previous input acted since the previous update).
    pub fn update(&mut self, t_ns: u64, x: f64) -> f64 {
        let y = match self.state {
            Some(s) if self.time_constant_s > 0.0 => {
                let dt_s = seconds_between(s.t_ns, t_ns);
                s.input + (s.output - s.input) * (-dt_s / self.time_constant_s).exp()
            }
            _ => x,
        };
        self.state = Some(LagState {
            t_ns,
            input: x,
            output: y,
        });
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_takes_each_sample_once_and_skips_between() {
        let mut clock = SampleClock::from_rate_hz(5.0);
        assert_eq!(clock.period_ns(), 200_000_000);
        let due: Vec<u64> = (0..50u64)
            .map(|k| k * 10_000_000)
            .filter(|&t| clock.is_due(t))
            .collect();
        assert_eq!(due, vec![0, 200_000_000, 400_000_000]);
    }

    #[test]
    fn quantize_rounds_to_the_step() {
        assert_eq!(quantize(1.26, 0.5), 1.5);
        assert_eq!(quantize(-1.24, 0.5), -1.0);
        assert_eq!(quantize(1.26, 0.0), 1.26);
        assert_eq!(saturate(200.0, 150.0), 150.0);
        assert_eq!(saturate(-200.0, 0.0), -200.0);
    }

    #[test]
    fn lag_reaches_63_percent_after_one_time_constant() {
        let mut lag = FirstOrderLag::new(0.05);
        assert_eq!(lag.update(0, 0.0), 0.0);
        assert_eq!(
            lag.update(10_000_000, 1.0),
            0.0,
            "the step acts from here on"
        );
        let y = lag.update(60_000_000, 1.0);
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{y}");
        assert_eq!(FirstOrderLag::new(0.0).update(5, 3.0), 3.0);
    }
}
