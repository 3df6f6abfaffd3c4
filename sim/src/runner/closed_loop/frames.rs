//! Per-frame timing: the rows of `timing.csv`, round trips, late and lost frames.

use crate::runner::recorder::Recorder;
use crate::telemetry::{TelemetryError, TimingRow};
use fsw_interface::ActuatorCommand;
use fsw_interface::timing::LatencyRecorder;
use std::collections::VecDeque;

/// Unanswered frames kept waiting for a command; older ones count as lost.
const MAX_OUTSTANDING: usize = 256;

/// Frames published and their answers.
#[derive(Debug)]
pub(super) struct FrameTracker {
    outstanding: VecDeque<TimingRow>,
    pub(super) last_published: Option<u64>,
    pub(super) frames: u64,
    pub(super) answered: u64,
    pub(super) lost: u64,
    pub(super) late: u64,
    pub(super) rtt: LatencyRecorder,
    pub(super) compute: LatencyRecorder,
}

impl FrameTracker {
    pub(super) fn new() -> Self {
        Self {
            outstanding: VecDeque::new(),
            last_published: None,
            frames: 0,
            answered: 0,
            lost: 0,
            late: 0,
            rtt: LatencyRecorder::with_capacity(4096),
            compute: LatencyRecorder::with_capacity(4096),
        }
    }

    /// Sequence number of the next frame.
    pub(super) fn next_sequence(&self) -> u64 {
        self.frames
    }

    /// True when the newest frame, still unanswered, was published less than
    /// `window_ns` before `now_wall_ns`.
    pub(super) fn awaiting_answer(&self, now_wall_ns: u64, window_ns: u64) -> bool {
        self.outstanding
            .back()
            .is_some_and(|r| now_wall_ns.saturating_sub(r.publish_wall_ns) < window_ns)
    }

    /// Notes frame `seq` published at wall `publish_wall_ns`.
    pub(super) fn published(
        &mut self,
        seq: u64,
        sim_time_s: f64,
        publish_wall_ns: u64,
        rec: &mut dyn Recorder,
    ) -> Result<(), TelemetryError> {
        self.frames += 1;
        self.last_published = Some(seq);
        self.outstanding.push_back(TimingRow {
            seq,
            sim_time_s,
            publish_wall_ns,
            ..TimingRow::default()
        });
        while self.outstanding.len() > MAX_OUTSTANDING {
            self.write_lost_front(rec)?;
        }
        Ok(())
    }

    /// Notes the command answering its frame, received at `receive_wall_ns`.
    /// Unanswered older frames count as lost (commands arrive in order).
    pub(super) fn answered(
        &mut self,
        command: &ActuatorCommand,
        receive_wall_ns: u64,
        rec: &mut dyn Recorder,
    ) -> Result<(), TelemetryError> {
        let seq = command.echoed_sequence;
        while self.outstanding.front().is_some_and(|r| r.seq < seq) {
            self.write_lost_front(rec)?;
        }
        let Some(mut row) = self.outstanding.front().copied().filter(|r| r.seq == seq) else {
            return Ok(());
        };
        self.outstanding.pop_front();
        row.receive_wall_ns = Some(receive_wall_ns);
        row.late = self.last_published.is_some_and(|last| seq < last);
        let stamps = (command.fsw_receive_wall_ns, command.fsw_publish_wall_ns);
        if stamps.0 > 0 && stamps.1 >= stamps.0 {
            let compute_ns = stamps.1 - stamps.0;
            row.fsw_compute_us = Some(compute_ns as f64 / 1000.0);
            self.compute.record_ns(compute_ns);
        }
        self.rtt
            .record_ns(receive_wall_ns.saturating_sub(row.publish_wall_ns));
        self.answered += 1;
        self.late += u64::from(row.late);
        rec.timing(&row)
    }

    fn write_lost_front(&mut self, rec: &mut dyn Recorder) -> Result<(), TelemetryError> {
        if let Some(row) = self.outstanding.pop_front() {
            self.lost += 1;
            rec.timing(&row)?;
        }
        Ok(())
    }

    /// Records the frames never answered as lost.
    pub(super) fn finish(&mut self, rec: &mut dyn Recorder) -> Result<(), TelemetryError> {
        while !self.outstanding.is_empty() {
            self.write_lost_front(rec)?;
        }
        Ok(())
    }
}
