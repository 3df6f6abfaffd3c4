//! Construction and compatibility check of the [`Handshake`].

use crate::INTERFACE_VERSION;
use crate::messages::{Handshake, ROLE_FSW, ROLE_PLANT, RUN_ID_CAPACITY};
use crate::service::{RunIdError, validate_run_id};

/// Why two handshakes do not agree; each variant names the mismatching field.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HandshakeError {
    /// `interface_version` differs.
    #[error("handshake field interface_version differs: ours {ours}, theirs {theirs}")]
    InterfaceVersion {
        /// Our value.
        ours: u32,
        /// The peer's value.
        theirs: u32,
    },
    /// `role`: the peer is not the other side (or a role is unknown).
    #[error(
        "handshake field role: ours {ours}, theirs {theirs}; expected one plant ({ROLE_PLANT}) and one FSW ({ROLE_FSW})"
    )]
    Role {
        /// Our value.
        ours: u32,
        /// The peer's value.
        theirs: u32,
    },
    /// `run_id` differs.
    #[error("handshake field run_id differs: ours {ours:?}, theirs {theirs:?}")]
    RunId {
        /// Our run id (lossy text of the bytes).
        ours: String,
        /// The peer's run id (lossy text of the bytes).
        theirs: String,
    },
    /// `plant_dt_ns` differs.
    #[error("handshake field plant_dt_ns differs: ours {ours} ns, theirs {theirs} ns")]
    PlantDt {
        /// Our value, ns.
        ours: u64,
        /// The peer's value, ns.
        theirs: u64,
    },
    /// `fsw_period_ns` differs.
    #[error("handshake field fsw_period_ns differs: ours {ours} ns, theirs {theirs} ns")]
    FswPeriod {
        /// Our value, ns.
        ours: u64,
        /// The peer's value, ns.
        theirs: u64,
    },
    /// `actuator_latency_ns` differs.
    #[error("handshake field actuator_latency_ns differs: ours {ours} ns, theirs {theirs} ns")]
    ActuatorLatency {
        /// Our value, ns.
        ours: u64,
        /// The peer's value, ns.
        theirs: u64,
    },
}

impl HandshakeError {
    /// Name of the mismatching field, as spelled in [`Handshake`].
    pub fn field(&self) -> &'static str {
        match self {
            HandshakeError::InterfaceVersion { .. } => "interface_version",
            HandshakeError::Role { .. } => "role",
            HandshakeError::RunId { .. } => "run_id",
            HandshakeError::PlantDt { .. } => "plant_dt_ns",
            HandshakeError::FswPeriod { .. } => "fsw_period_ns",
            HandshakeError::ActuatorLatency { .. } => "actuator_latency_ns",
        }
    }
}

impl Handshake {
    /// A handshake of this build's [`INTERFACE_VERSION`] for `role` ([`ROLE_PLANT`] or
    /// [`ROLE_FSW`]); fails when `run_id` is not a valid run id. The FSW parameter
    /// fields start at zero: the plant fills them from the scenario.
    pub fn new(
        role: u32,
        run_id: &str,
        plant_dt_ns: u64,
        fsw_period_ns: u64,
        actuator_latency_ns: u64,
    ) -> Result<Self, RunIdError> {
        validate_run_id(run_id)?;
        let mut run_id_bytes = [0u8; RUN_ID_CAPACITY];
        run_id_bytes[..run_id.len()].copy_from_slice(run_id.as_bytes());
        Ok(Self {
            interface_version: INTERFACE_VERSION,
            role,
            flags: 0,
            _pad0: 0,
            run_id: run_id_bytes,
            plant_dt_ns,
            fsw_period_ns,
            actuator_latency_ns,
            ..Self::default()
        })
    }

    /// The run id as text, up to the first NUL; fails when it is not a valid run id.
    pub fn run_id_str(&self) -> Result<&str, RunIdError> {
        let len = self
            .run_id
            .iter()
            .position(|&b| b == 0)
            .unwrap_or(RUN_ID_CAPACITY);
        let text =
            std::str::from_utf8(&self.run_id[..len]).map_err(|e| RunIdError::InvalidCharacter {
                character: char::REPLACEMENT_CHARACTER,
                index: e.valid_up_to(),
            })?;
        validate_run_id(text)?;
        Ok(text)
    }

    /// Checks that `other` (the peer's handshake) agrees with `self` on the interface
    /// version, the run id and the rates, and that the two roles are one plant and one FSW.
    /// The first mismatching field, in declaration order, is reported.
    pub fn check_compatible(&self, other: &Handshake) -> Result<(), HandshakeError> {
        if self.interface_version != other.interface_version {
            return Err(HandshakeError::InterfaceVersion {
                ours: self.interface_version,
                theirs: other.interface_version,
            });
        }
        let roles_complement = matches!(
            (self.role, other.role),
            (ROLE_PLANT, ROLE_FSW) | (ROLE_FSW, ROLE_PLANT)
        );
        if !roles_complement {
            return Err(HandshakeError::Role {
                ours: self.role,
                theirs: other.role,
            });
        }
        if self.run_id != other.run_id {
            return Err(HandshakeError::RunId {
                ours: lossy_run_id(&self.run_id),
                theirs: lossy_run_id(&other.run_id),
            });
        }
        check_u64(self.plant_dt_ns, other.plant_dt_ns, |ours, theirs| {
            HandshakeError::PlantDt { ours, theirs }
        })?;
        check_u64(self.fsw_period_ns, other.fsw_period_ns, |ours, theirs| {
            HandshakeError::FswPeriod { ours, theirs }
        })?;
        check_u64(
            self.actuator_latency_ns,
            other.actuator_latency_ns,
            |ours, theirs| HandshakeError::ActuatorLatency { ours, theirs },
        )
    }
}

fn check_u64(
    ours: u64,
    theirs: u64,
    error: impl FnOnce(u64, u64) -> HandshakeError,
) -> Result<(), HandshakeError> {
    if ours == theirs {
        Ok(())
    } else {
        Err(error(ours, theirs))
    }
}

fn lossy_run_id(bytes: &[u8; RUN_ID_CAPACITY]) -> String {
    let len = bytes
        .iter()
        .position(|&b| b == 0)
        .unwrap_or(RUN_ID_CAPACITY);
    String::from_utf8_lossy(&bytes[..len]).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Changes one field of a handshake.
    type Mutation = fn(&mut Handshake);

    fn pair() -> (Handshake, Handshake) {
        let plant = Handshake::new(ROLE_PLANT, "run-7", 1_000_000, 10_000_000, 2_000_000).unwrap();
        let fsw = Handshake::new(ROLE_FSW, "run-7", 1_000_000, 10_000_000, 2_000_000).unwrap();
        (plant, fsw)
    }

    #[test]
    fn matching_pair_is_compatible_both_ways() {
        let (plant, fsw) = pair();
        assert_eq!(plant.check_compatible(&fsw), Ok(()));
        assert_eq!(fsw.check_compatible(&plant), Ok(()));
        assert_eq!(plant.run_id_str(), Ok("run-7"));
    }

    #[test]
    fn each_mismatch_names_its_field() {
        let (plant, fsw) = pair();
        let cases: [(&str, Mutation); 6] = [
            ("interface_version", |h| h.interface_version += 1),
            ("role", |h| h.role = ROLE_PLANT),
            ("run_id", |h| h.run_id[0] = b'x'),
            ("plant_dt_ns", |h| h.plant_dt_ns += 1),
            ("fsw_period_ns", |h| h.fsw_period_ns *= 2),
            ("actuator_latency_ns", |h| h.actuator_latency_ns = 0),
        ];
        for (field, mutate) in cases {
            let mut bad = fsw;
            mutate(&mut bad);
            let err = plant.check_compatible(&bad).unwrap_err();
            assert_eq!(err.field(), field);
            assert!(err.to_string().contains(field), "{err}");
        }
    }

    #[test]
    fn unknown_role_is_rejected() {
        let (plant, mut fsw) = pair();
        fsw.role = 0;
        assert_eq!(plant.check_compatible(&fsw).unwrap_err().field(), "role");
    }

    #[test]
    fn invalid_run_id_is_rejected_at_construction_and_on_read() {
        assert!(Handshake::new(ROLE_FSW, "a/b", 1, 1, 0).is_err());
        let (mut plant, _) = pair();
        plant.run_id = [b'?'; RUN_ID_CAPACITY];
        assert!(plant.run_id_str().is_err());
        plant.run_id = [0; RUN_ID_CAPACITY];
        assert_eq!(plant.run_id_str(), Err(RunIdError::Empty));
    }
}
