//! Applies a run's [`Placement`]: CPU pins and real-time scheduling of the
//! plant thread and of the FSW. Nothing here fails a run: what the system
//! does not permit comes back as one-line notices.

use super::options::Placement;
use fsw_interface::cpu::{
    pin_current_thread, pin_process, prepare_realtime_thread, set_fifo_scheduling,
};

/// Places the calling thread as the plant; returns the notices.
pub(super) fn place_plant(placement: &Placement) -> Vec<String> {
    place_current_thread(placement, placement.cpus.map(|c| c.plant), "plant")
}

/// Places the calling thread as the in-process FSW; returns the notices.
pub(super) fn place_fsw_thread(placement: &Placement) -> Vec<String> {
    place_current_thread(placement, placement.cpus.map(|c| c.fsw), "FSW thread")
}

fn place_current_thread(placement: &Placement, cpu: Option<usize>, who: &str) -> Vec<String> {
    let mut notices = Vec::new();
    if let Some(cpu) = cpu
        && let Err(e) = pin_current_thread(cpu)
    {
        notices.push(format!("note: {who}: cannot pin to CPU {cpu} ({e})"));
    }
    if placement.realtime_scheduling {
        notices.extend(prepare_realtime_thread(who));
    }
    notices
}

/// Places FSW process `pid` (pin, `SCHED_FIFO`; its memory stays unlocked);
/// returns the notices.
pub(super) fn place_fsw_process(placement: &Placement, pid: u32) -> Vec<String> {
    let mut notices = Vec::new();
    if let Some(cpus) = placement.cpus
        && let Err(e) = pin_process(pid, cpus.fsw)
    {
        notices.push(format!(
            "note: FSW process {pid}: cannot pin to CPU {} ({e})",
            cpus.fsw
        ));
    }
    if placement.realtime_scheduling
        && let Err(e) = set_fifo_scheduling(Some(pid))
    {
        notices.push(format!(
            "note: FSW process {pid}: SCHED_FIFO not permitted ({e}); running under the normal scheduler"
        ));
    }
    notices
}
