//! The FSW main loop over any [`FswLink`]: handshake, then one command per frame.
//! STUB: the integration branch implements it.

use fsw_interface::FswLink;
use std::time::Duration;

/// Options of one FSW run (not physics parameters: those come in the plant's handshake).
#[derive(Debug, Clone)]
pub struct FswOptions {
    /// Run id this FSW expects in the plant's handshake.
    pub run_id: String,
    /// How long to wait for the plant's handshake before giving up.
    pub handshake_timeout: Duration,
}

/// How the FSW run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FswExit {
    /// The plant announced the end of the run.
    EndOfRun,
    /// The plant went silent or died.
    PlantLost,
    /// SIGINT or SIGTERM.
    Terminated,
}

impl FswExit {
    /// Process exit code: 0 end of run, 3 plant lost, 130 terminated.
    pub fn exit_code(self) -> u8 {
        match self {
            FswExit::EndOfRun => 0,
            FswExit::PlantLost => 3,
            FswExit::Terminated => 130,
        }
    }
}

/// Failures that stop the FSW.
#[derive(Debug, thiserror::Error)]
pub enum FswError {
    /// The transport failed.
    #[error(transparent)]
    Transport(#[from] fsw_interface::TransportError),
    /// The plant's handshake does not match ours.
    #[error(transparent)]
    Handshake(#[from] fsw_interface::HandshakeError),
    /// No plant handshake within the time-out.
    #[error("no plant handshake within {0:?}")]
    NoPlant(Duration),
}

/// Runs the flight software on `link` until the end of the run.
pub fn run_flight_software<L: FswLink>(
    link: &mut L,
    options: &FswOptions,
) -> Result<FswExit, FswError> {
    let _ = link.receive_handshake(Duration::ZERO)?;
    Err(FswError::NoPlant(options.handshake_timeout))
}
