//! Where a run's outputs go: [`FilesRecorder`] (the run folder),
//! [`SummaryRecorder`] (nothing but the summary in the report) or
//! [`MemoryRecorder`] (rows and events kept in vectors, [`Recorded`]).
//!
//! The files of a run folder are replaced as a set: before the first row the
//! file recorder removes every output file of an earlier run from the folder
//! ([`OUTPUT_FILES`]), then writes this run's files in place, flushed in small
//! batches, so a killed run leaves its own partial files, readable to their
//! last complete row, and never beside an older run's. Every run that starts
//! ends with [`Recorder::finish`], which writes `summary.json` (also when the
//! run failed: outcome `error` and the message); a run folder without
//! `summary.json` is the partial output of a killed run.

use crate::events::{EVENTS_HEADER, Event, EventRecord};
use crate::plant::summary::Summary;
use crate::telemetry::{
    CsvSink, TIMING_COLUMNS, TelemetryError, TelemetryRow, TimingRow, telemetry_header, write_json,
};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

/// `telemetry.csv`: one row per logged step.
pub const TELEMETRY_FILE: &str = "telemetry.csv";
/// `events.csv`: `t_s,event,detail`.
pub const EVENTS_FILE: &str = "events.csv";
/// `timing.csv`: one row per FSW frame (closed loop).
pub const TIMING_FILE: &str = "timing.csv";
/// `summary.json`: the figures of the run.
pub const SUMMARY_FILE: &str = "summary.json";
/// Every file a run writes into its folder.
pub const OUTPUT_FILES: [&str; 4] = [TELEMETRY_FILE, EVENTS_FILE, TIMING_FILE, SUMMARY_FILE];

/// Receives a run's outputs as they happen.
pub trait Recorder {
    /// One telemetry row.
    fn telemetry(&mut self, row: &TelemetryRow) -> Result<(), TelemetryError>;
    /// One event.
    fn event(&mut self, record: EventRecord) -> Result<(), TelemetryError>;
    /// One `timing.csv` row (closed loop).
    fn timing(&mut self, row: &TimingRow) -> Result<(), TelemetryError>;
    /// Makes what was recorded so far durable (called at the end of a run,
    /// before [`Recorder::finish`]).
    fn flush(&mut self) -> Result<(), TelemetryError> {
        Ok(())
    }
    /// The run is over (whatever its outcome): record its summary.
    fn finish(&mut self, summary: &Summary) -> Result<(), TelemetryError>;
}

impl dyn Recorder + '_ {
    /// Records `event` at sim time `t_s` with `detail`.
    pub fn record(&mut self, t_s: f64, event: Event, detail: &str) -> Result<(), TelemetryError> {
        self.event(EventRecord {
            t_s,
            event,
            detail: detail.to_string(),
        })
    }
}

/// Rows queued for the writer thread before the plant waits for it: about
/// 4 s of 1 kHz telemetry (some 1.7 MB, allocated when the run starts).
pub const WRITER_QUEUE_ROWS: usize = 4096;

/// The run folder: `telemetry.csv`, `events.csv`, `timing.csv` (closed loop
/// only) and `summary.json`.
///
/// The calling (plant) thread only copies each row's numbers into a bounded
/// queue ([`WRITER_QUEUE_ROWS`]); a writer thread formats and writes them, so
/// a `write(2)` that blocks for milliseconds never delays a step. When the
/// queue is full the plant waits for the writer (no row is ever dropped);
/// [`FilesRecorder::queue_full_waits`] counts those waits. A write error ends
/// the writer and comes back from the next call (or from
/// [`Recorder::flush`]), as the same [`TelemetryError`] a direct write gives.
#[derive(Debug)]
pub struct FilesRecorder {
    dir: PathBuf,
    state: WriterState,
    queue_full_waits: u64,
}

/// One output of the run, as plain values, on its way to the writer thread.
// Unboxed on purpose: a box would be one allocation per row on the plant
// thread; the queue's slots are allocated once.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
enum Queued {
    Telemetry(TelemetryRow),
    Event(EventRecord),
    Timing(TimingRow),
}

/// Where the files are: behind the writer thread, or (after
/// [`Recorder::flush`] joined it) back on the calling thread.
#[derive(Debug)]
enum WriterState {
    Running {
        queue: SyncSender<Queued>,
        writer: JoinHandle<Result<Sinks, TelemetryError>>,
    },
    Joined(Box<Sinks>),
    Failed,
}

/// The open files of a run folder.
#[derive(Debug)]
struct Sinks {
    telemetry: CsvSink,
    events: CsvSink,
    timing: Option<CsvSink>,
}

impl Sinks {
    fn write(&mut self, item: &Queued) -> Result<(), TelemetryError> {
        match item {
            Queued::Telemetry(row) => self.telemetry.write_row(row),
            Queued::Event(record) => {
                // Events are rare: each one reaches the file at once.
                self.events.write_line(&record.csv_line())?;
                self.events.flush()
            }
            Queued::Timing(row) => match self.timing.as_mut() {
                Some(sink) => sink.write_line(&row.line()),
                None => Ok(()),
            },
        }
    }

    fn flush(&mut self) -> Result<(), TelemetryError> {
        self.telemetry.flush()?;
        self.events.flush()?;
        if let Some(timing) = self.timing.as_mut() {
            timing.flush()?;
        }
        Ok(())
    }

    /// Writes what comes through `queue` until it closes (the last rows
    /// flushed), or until the first error.
    fn drain(mut self, queue: Receiver<Queued>) -> Result<Self, TelemetryError> {
        // Started by the plant thread, the writer inherits its CPU and
        // `SCHED_FIFO`: under the normal scheduler it runs only while the
        // plant waits, and never delays a plant wake-up. Where the policy
        // cannot be changed it simply stays as it was.
        if fsw_interface::cpu::current_thread_is_fifo() {
            let _ = fsw_interface::cpu::set_normal_scheduling();
        }
        for item in queue {
            self.write(&item)?;
        }
        self.flush()?;
        Ok(self)
    }
}

impl FilesRecorder {
    /// Creates `dir` if needed, removes an earlier run's outputs from it,
    /// opens this run's files (`timing.csv` when `closed_loop`) and starts
    /// their writer thread.
    pub fn create(dir: &Path, closed_loop: bool) -> Result<Self, TelemetryError> {
        std::fs::create_dir_all(dir).map_err(|source| TelemetryError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        for name in OUTPUT_FILES {
            let path = dir.join(name);
            match std::fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(TelemetryError::Io { path, source: e });
                }
                _ => {}
            }
        }
        let telemetry = CsvSink::create(&dir.join(TELEMETRY_FILE), &telemetry_header())?;
        let events = CsvSink::create(&dir.join(EVENTS_FILE), EVENTS_HEADER)?;
        let timing = closed_loop
            .then(|| CsvSink::create(&dir.join(TIMING_FILE), &TIMING_COLUMNS.join(",")))
            .transpose()?;
        let sinks = Sinks {
            telemetry,
            events,
            timing,
        };
        let (queue, rows) = sync_channel(WRITER_QUEUE_ROWS);
        let writer = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || sinks.drain(rows))
            .map_err(|source| TelemetryError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            state: WriterState::Running { queue, writer },
            queue_full_waits: 0,
        })
    }

    /// The run folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// How many times the plant found the writer's queue full and waited.
    pub fn queue_full_waits(&self) -> u64 {
        self.queue_full_waits
    }

    fn put(&mut self, item: Queued) -> Result<(), TelemetryError> {
        match &mut self.state {
            WriterState::Running { queue, .. } => {
                let sent = match queue.try_send(item) {
                    Ok(()) => true,
                    Err(TrySendError::Full(item)) => {
                        self.queue_full_waits += 1;
                        queue.send(item).is_ok()
                    }
                    Err(TrySendError::Disconnected(_)) => false,
                };
                if sent {
                    Ok(())
                } else {
                    // The writer stopped early: it failed, and its error is
                    // the answer.
                    self.join().map(|_| ())
                }
            }
            WriterState::Joined(sinks) => sinks.write(&item),
            WriterState::Failed => self.join().map(|_| ()),
        }
    }

    /// Closes the queue, waits for the writer and takes the files back.
    fn join(&mut self) -> Result<&mut Sinks, TelemetryError> {
        if let WriterState::Running { .. } = self.state {
            let WriterState::Running { queue, writer } =
                std::mem::replace(&mut self.state, WriterState::Failed)
            else {
                unreachable!("matched just above")
            };
            drop(queue);
            let sinks = writer.join().map_err(|_| TelemetryError::Io {
                path: self.dir.clone(),
                source: std::io::Error::other("the recorder's writer thread panicked"),
            })??;
            self.state = WriterState::Joined(Box::new(sinks));
        }
        match &mut self.state {
            WriterState::Joined(sinks) => Ok(sinks),
            _ => Err(TelemetryError::Io {
                path: self.dir.clone(),
                source: std::io::Error::other("an earlier write to this run folder failed"),
            }),
        }
    }
}

impl Recorder for FilesRecorder {
    fn telemetry(&mut self, row: &TelemetryRow) -> Result<(), TelemetryError> {
        self.put(Queued::Telemetry(*row))
    }

    fn event(&mut self, record: EventRecord) -> Result<(), TelemetryError> {
        self.put(Queued::Event(record))
    }

    fn timing(&mut self, row: &TimingRow) -> Result<(), TelemetryError> {
        self.put(Queued::Timing(*row))
    }

    fn flush(&mut self) -> Result<(), TelemetryError> {
        self.join()?.flush()
    }

    fn finish(&mut self, summary: &Summary) -> Result<(), TelemetryError> {
        if !matches!(self.state, WriterState::Failed) {
            self.flush()?;
        }
        write_summary(&self.dir, summary)
    }
}

impl Drop for FilesRecorder {
    fn drop(&mut self) {
        // A run that ends without `finish` still leaves every queued row
        // in its files.
        let _ = self.join();
    }
}

/// Writes `summary.json` into `dir` (through a temporary file renamed into
/// place, so a reader never sees half a summary).
pub fn write_summary(dir: &Path, summary: &Summary) -> Result<(), TelemetryError> {
    let tmp = dir.join(format!(".{SUMMARY_FILE}.tmp"));
    write_json(&tmp, summary)?;
    let path = dir.join(SUMMARY_FILE);
    std::fs::rename(&tmp, &path).map_err(|source| TelemetryError::Io { path, source })
}

/// Keeps nothing: the summary comes back in the run's report only.
#[derive(Debug, Default, Clone, Copy)]
pub struct SummaryRecorder;

impl Recorder for SummaryRecorder {
    fn telemetry(&mut self, _row: &TelemetryRow) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn event(&mut self, _record: EventRecord) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn timing(&mut self, _row: &TimingRow) -> Result<(), TelemetryError> {
        Ok(())
    }
    fn finish(&mut self, _summary: &Summary) -> Result<(), TelemetryError> {
        Ok(())
    }
}

/// Everything a run recorded, in memory.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Recorded {
    /// Telemetry rows, in order.
    pub telemetry: Vec<TelemetryRow>,
    /// Events, in order.
    pub events: Vec<EventRecord>,
    /// `timing.csv` rows, in order (closed loop).
    pub timing: Vec<TimingRow>,
    /// True when the run had a `timing.csv` (closed loop).
    pub closed_loop: bool,
}

impl Recorded {
    /// The text of `telemetry.csv`, byte for byte what [`FilesRecorder`] writes.
    pub fn telemetry_csv(&self) -> String {
        let mut text = telemetry_header();
        text.push('\n');
        for row in &self.telemetry {
            row.write_csv(&mut text);
            text.push('\n');
        }
        text
    }

    /// The text of `events.csv`.
    pub fn events_csv(&self) -> String {
        let mut text = format!("{EVENTS_HEADER}\n");
        for event in &self.events {
            text.push_str(&event.csv_line());
            text.push('\n');
        }
        text
    }

    /// The text of `timing.csv` (closed loop).
    pub fn timing_csv(&self) -> String {
        let mut text = TIMING_COLUMNS.join(",");
        text.push('\n');
        for row in &self.timing {
            text.push_str(&row.line());
            text.push('\n');
        }
        text
    }

    /// Writes the run folder `dir` as [`FilesRecorder`] would have, with `summary`.
    pub fn write_files(&self, dir: &Path, summary: &Summary) -> Result<(), TelemetryError> {
        let mut files = FilesRecorder::create(dir, self.closed_loop)?;
        for row in &self.telemetry {
            files.telemetry(row)?;
        }
        for event in &self.events {
            files.event(event.clone())?;
        }
        for row in &self.timing {
            files.timing(row)?;
        }
        files.finish(summary)
    }
}

/// Keeps the rows and events in vectors ([`Recorded`]).
#[derive(Debug, Default)]
pub struct MemoryRecorder {
    /// What was recorded so far.
    pub recorded: Recorded,
}

impl MemoryRecorder {
    /// An empty recorder (`closed_loop`: the run has a `timing.csv`).
    pub fn new(closed_loop: bool) -> Self {
        Self {
            recorded: Recorded {
                closed_loop,
                ..Recorded::default()
            },
        }
    }
}

impl Recorder for MemoryRecorder {
    fn telemetry(&mut self, row: &TelemetryRow) -> Result<(), TelemetryError> {
        self.recorded.telemetry.push(*row);
        Ok(())
    }
    fn event(&mut self, record: EventRecord) -> Result<(), TelemetryError> {
        self.recorded.events.push(record);
        Ok(())
    }
    fn timing(&mut self, row: &TimingRow) -> Result<(), TelemetryError> {
        self.recorded.timing.push(*row);
        Ok(())
    }
    fn finish(&mut self, _summary: &Summary) -> Result<(), TelemetryError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows whose numbers cover many digit counts, signs and exponents.
    fn rows(n: usize) -> (Vec<TelemetryRow>, Vec<TimingRow>, Vec<EventRecord>) {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let telemetry = (0..n)
            .map(|k| {
                let mut row = TelemetryRow {
                    t_s: k as f64 * 1e-3,
                    ..TelemetryRow::default()
                };
                row.alt_m = f64::from_bits(next() >> 2) * 1e-300;
                row.vd_mps = -((next() % 100_000) as f64) / 7.0;
                row.rotor_rpm = (next() % 3000) as f64 + 0.1;
                row.fsw.faults_active = next();
                row
            })
            .collect();
        let timing = (0..n as u64)
            .map(|seq| TimingRow {
                seq,
                sim_time_s: seq as f64 * 0.01,
                publish_wall_ns: 1_000_000 * seq,
                receive_wall_ns: (seq % 5 != 0).then_some(1_000_000 * seq + next() % 90_000),
                fsw_compute_us: (seq % 5 != 0).then_some((next() % 1000) as f64 / 3.0),
                late: seq % 7 == 0,
            })
            .collect();
        let events = (0..n / 1000)
            .map(|k| EventRecord {
                t_s: k as f64 * 0.5,
                event: Event::Interrupted,
                detail: format!("detail {k}, with a comma"),
            })
            .collect();
        (telemetry, timing, events)
    }

    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sim-recorder-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn the_writer_thread_writes_the_bytes_the_calling_thread_formats() {
        // More rows than the queue holds: the plant side also meets a full
        // queue and waits; every row still arrives, in order.
        let n = 3 * WRITER_QUEUE_ROWS + 17;
        let (telemetry, timing, events) = rows(n);
        let dir = folder("bytes");
        let mut files = FilesRecorder::create(&dir, true).unwrap();
        let mut memory = MemoryRecorder::new(true);
        for (k, (row, frame)) in telemetry.iter().zip(&timing).enumerate() {
            for rec in [&mut files as &mut dyn Recorder, &mut memory] {
                rec.telemetry(row).unwrap();
                rec.timing(frame).unwrap();
                if k % 1000 == 999 {
                    rec.event(events[k / 1000].clone()).unwrap();
                }
            }
        }
        files.flush().unwrap();
        let recorded = &memory.recorded;
        assert_eq!(recorded.telemetry.len(), n);
        let read = |name| std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(
            read(TELEMETRY_FILE) == recorded.telemetry_csv(),
            "telemetry differs"
        );
        assert!(read(TIMING_FILE) == recorded.timing_csv(), "timing differs");
        assert!(read(EVENTS_FILE) == recorded.events_csv(), "events differ");
        assert_eq!(read(EVENTS_FILE).lines().count(), 1 + n / 1000);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_recorder_dropped_without_finish_leaves_every_row_written() {
        let (telemetry, _, _) = rows(500);
        let dir = folder("dropped");
        let mut files = FilesRecorder::create(&dir, false).unwrap();
        for row in &telemetry {
            files.telemetry(row).unwrap();
        }
        drop(files);
        let text = std::fs::read_to_string(dir.join(TELEMETRY_FILE)).unwrap();
        assert_eq!(text.lines().count(), 1 + telemetry.len());
        assert!(!dir.join(TIMING_FILE).exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
