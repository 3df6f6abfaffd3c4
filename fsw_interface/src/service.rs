//! Service names and run-id validation.
//!
//! Every iceoryx2 service of a run is named `rotorsim/<run_id>/<kind>`, so
//! parallel runs never open each other's services.

/// Prefix of every service name.
pub const SERVICE_PREFIX: &str = "rotorsim";
/// Maximum length of a run id, bytes (fits [`crate::messages::Handshake::run_id`]).
pub const RUN_ID_MAX_LEN: usize = crate::messages::RUN_ID_CAPACITY;

/// The services one run opens: five publish-subscribe services and two event
/// services (the wake-ups of the spin-then-block wait).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ServiceKind {
    /// Plant to FSW: [`crate::messages::SensorFrame`].
    Sensor,
    /// FSW to plant: [`crate::messages::ActuatorCommand`].
    Actuator,
    /// FSW to plant: [`crate::messages::FswTelemetry`].
    Telemetry,
    /// Plant to FSW: the plant's [`crate::messages::Handshake`] (kept in history, so
    /// an FSW that connects late or rejoins still gets it; also carries end of run).
    PlantHandshake,
    /// FSW to plant: the FSW's [`crate::messages::Handshake`] answer.
    FswHandshake,
    /// Event service the plant notifies after each publish; the FSW waits on it.
    WakeFsw,
    /// Event service the FSW notifies after each publish; the plant waits on it.
    WakePlant,
}

impl ServiceKind {
    /// All kinds, in a fixed order.
    pub const ALL: [ServiceKind; 7] = [
        ServiceKind::Sensor,
        ServiceKind::Actuator,
        ServiceKind::Telemetry,
        ServiceKind::PlantHandshake,
        ServiceKind::FswHandshake,
        ServiceKind::WakeFsw,
        ServiceKind::WakePlant,
    ];

    /// Last path component of the service name.
    pub fn suffix(self) -> &'static str {
        match self {
            ServiceKind::Sensor => "sensor",
            ServiceKind::Actuator => "actuator",
            ServiceKind::Telemetry => "telemetry",
            ServiceKind::PlantHandshake => "handshake_plant",
            ServiceKind::FswHandshake => "handshake_fsw",
            ServiceKind::WakeFsw => "wake_fsw",
            ServiceKind::WakePlant => "wake_plant",
        }
    }
}

/// A run id that is not 1..=32 characters of ASCII letters, digits, '-' or '_'.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RunIdError {
    /// The run id is empty.
    #[error("run id is empty")]
    Empty,
    /// The run id is longer than [`RUN_ID_MAX_LEN`] bytes.
    #[error("run id is {len_bytes} bytes long, at most {RUN_ID_MAX_LEN} allowed")]
    TooLong {
        /// Length of the rejected id, bytes.
        len_bytes: usize,
    },
    /// The run id holds a character other than ASCII letters, digits, '-' or '_'.
    #[error(
        "run id holds {character:?} at byte {index}; only ASCII letters, digits, '-' and '_' are allowed"
    )]
    InvalidCharacter {
        /// The offending character.
        character: char,
        /// Its byte offset in the id.
        index: usize,
    },
}

/// Checks that `run_id` is 1..=[`RUN_ID_MAX_LEN`] bytes of ASCII letters, digits, '-' or '_'.
pub fn validate_run_id(run_id: &str) -> Result<(), RunIdError> {
    if run_id.is_empty() {
        return Err(RunIdError::Empty);
    }
    if let Some((index, character)) = run_id
        .char_indices()
        .find(|&(_, c)| !(c.is_ascii_alphanumeric() || c == '-' || c == '_'))
    {
        return Err(RunIdError::InvalidCharacter { character, index });
    }
    if run_id.len() > RUN_ID_MAX_LEN {
        return Err(RunIdError::TooLong {
            len_bytes: run_id.len(),
        });
    }
    Ok(())
}

/// Name of the `kind` service of run `run_id`: `rotorsim/<run_id>/<kind>`.
///
/// Fails when the run id is not valid (see [`validate_run_id`]).
pub fn service_name(run_id: &str, kind: ServiceKind) -> Result<String, RunIdError> {
    validate_run_id(run_id)?;
    Ok(format!("{SERVICE_PREFIX}/{run_id}/{}", kind.suffix()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_run_id_and_kind() {
        assert_eq!(
            service_name("run-01_a", ServiceKind::Sensor).unwrap(),
            "rotorsim/run-01_a/sensor"
        );
        let names: Vec<String> = ServiceKind::ALL
            .iter()
            .map(|&k| service_name("x", k).unwrap())
            .collect();
        for (i, a) in names.iter().enumerate() {
            for b in &names[i + 1..] {
                assert_ne!(a, b, "two kinds share a service name");
            }
        }
    }

    #[test]
    fn different_runs_never_share_a_name() {
        for kind in ServiceKind::ALL {
            assert_ne!(
                service_name("a", kind).unwrap(),
                service_name("b", kind).unwrap()
            );
        }
    }

    #[test]
    fn run_id_length_limits() {
        assert_eq!(validate_run_id(""), Err(RunIdError::Empty));
        let max = "a".repeat(RUN_ID_MAX_LEN);
        assert_eq!(validate_run_id(&max), Ok(()));
        let long = "a".repeat(RUN_ID_MAX_LEN + 1);
        assert_eq!(
            validate_run_id(&long),
            Err(RunIdError::TooLong {
                len_bytes: RUN_ID_MAX_LEN + 1
            })
        );
    }

    #[test]
    fn run_id_rejects_separators_and_non_ascii() {
        for (id, bad, index) in [
            ("a/b", '/', 1),
            ("a b", ' ', 1),
            ("..", '.', 0),
            ("é", 'é', 0),
            ("run\0", '\0', 3),
        ] {
            assert_eq!(
                service_name(id, ServiceKind::Sensor),
                Err(RunIdError::InvalidCharacter {
                    character: bad,
                    index
                }),
                "{id:?}"
            );
        }
    }
}
