//! Removal of the stale iceoryx2 resources left by dead (e.g. SIGKILLed)
//! processes, and a finder of the files a run leaves behind (for tests).
//!
//! iceoryx2 0.10 on Linux keeps shared memory in `/dev/shm` (files `iox2_*`) and
//! its static files under `/tmp/iceoryx2/` (`services/`, `nodes/<node id>/`).
//! Service file names are hashes; a run's id appears in the *contents* of its
//! service and node files.

use super::node::node_config;
use super::services::ShmService;
use crate::transport::TransportError;
use iceoryx2::node::{Node, NodeState};
use iceoryx2::prelude::CallbackProgression;
use std::path::{Path, PathBuf};

/// Directory of iceoryx2's shared-memory files on Linux.
pub const SHM_DIR: &str = "/dev/shm";
/// Largest file whose contents [`files_mentioning`] reads, bytes.
const MAX_SCANNED_FILE_BYTES: u64 = 1 << 20;

/// Dead nodes found by [`remove_dead_nodes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CleanupReport {
    /// Dead nodes whose resources were removed.
    pub removed: u64,
    /// Dead nodes that could not be removed (permissions, or being removed by another process).
    pub failed: u64,
}

/// Removes the stale resources of every dead iceoryx2 node on the machine (what
/// opening a link does first).
pub fn remove_dead_nodes() -> Result<CleanupReport, TransportError> {
    let mut dead = Vec::new();
    Node::<ShmService>::list(&node_config(), |state| {
        if let NodeState::Dead(view) = state {
            dead.push(view);
        }
        CallbackProgression::Continue
    })
    .map_err(|e| TransportError::Open {
        service: "iceoryx2 node list".to_string(),
        message: format!("{e:?}"),
    })?;
    let mut report = CleanupReport::default();
    for view in dead {
        match view.try_remove_stale_resources() {
            Ok(()) => report.removed += 1,
            Err(_) => report.failed += 1,
        }
    }
    Ok(report)
}

/// iceoryx2's root folder (`/tmp/iceoryx2/` by default).
pub fn iceoryx_root_dir() -> PathBuf {
    PathBuf::from(node_config().global.root_path().to_string())
}

/// Every file under [`SHM_DIR`] and [`iceoryx_root_dir`] whose name or contents
/// (files up to 1 MiB) contain `needle` (e.g. a run id).
pub fn files_mentioning(needle: &str) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for dir in [PathBuf::from(SHM_DIR), iceoryx_root_dir()] {
        scan_dir(&dir, needle.as_bytes(), &mut found);
    }
    found
}

/// Every `iox2` file name under [`SHM_DIR`] and every file under [`iceoryx_root_dir`].
pub fn iceoryx_files() -> Vec<PathBuf> {
    let mut found = Vec::new();
    scan_dir(Path::new(SHM_DIR), b"", &mut found);
    found.retain(|p| p.to_string_lossy().contains("iox2"));
    scan_dir(&iceoryx_root_dir(), b"", &mut found);
    found
}

fn scan_dir(dir: &Path, needle: &[u8], found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if kind.is_dir() {
            scan_dir(&path, needle, found);
        } else if mentions(&path, needle) {
            found.push(path);
        }
    }
}

fn mentions(path: &Path, needle: &[u8]) -> bool {
    if needle.is_empty() || contains(path.to_string_lossy().as_bytes(), needle) {
        return true;
    }
    let small = std::fs::metadata(path).is_ok_and(|m| m.len() <= MAX_SCANNED_FILE_BYTES);
    small && std::fs::read(path).is_ok_and(|bytes| contains(&bytes, needle))
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}
