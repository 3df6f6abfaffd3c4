//! The `[rotor.hub]` section: how the blades are attached (rigid, articulated, teetering) and
//! the flapping hinge's parameters (see [`crate::rotor::hub`] and [`crate::rotor::flap`]).
//!
//! Keys: `type` ("rigid" | "articulated" | "teetering", default "rigid"; teetering needs
//! `rotor.blades = 2`), and with a flapping hub only: `flap_hinge_offset_m` (0 ..= 0.25
//! `rotor.radius_m`, default 0; teetering: 0 only), `flap_spring_nm_per_rad` (per blade, 0 ..=
//! 1e7, default 0), `flap_damper_nms_per_rad` (per blade, 0 ..= 1e6, default 0), `precone_deg`
//! (-15 ..= 15, default 0), `flap_stops_deg = [down, up]` (-45 <= down < precone < up <= 45,
//! default [-20, 30]), `pitch_flap_coupling_deg` (delta-3, -60 ..= 60, default 0). A flapping
//! hub needs `rotor.azimuths >= 4` and `rotor.inflow` other than "bem".

use serde::Deserialize;

use super::check::{Checker, Limits};
use super::error::ScenarioError;
use crate::rotor::{FlapHubParams, HubType, MIN_DYNAMIC_AZIMUTHS};

/// Default flap stops `[down, up]`, deg.
pub const DEFAULT_FLAP_STOPS_DEG: [f64; 2] = [-20.0, 30.0];
/// Largest flap spring accepted, N m/rad.
const MAX_SPRING_NM_PER_RAD: f64 = 1e7;
/// Largest flap damper accepted, N m s/rad.
const MAX_DAMPER_NMS_PER_RAD: f64 = 1e6;
/// Largest precone magnitude accepted, deg.
const MAX_PRECONE_DEG: f64 = 15.0;
/// Largest flap stop magnitude accepted, deg.
const MAX_STOP_DEG: f64 = 45.0;
/// Largest delta-3 magnitude accepted, deg.
const MAX_DELTA3_DEG: f64 = 60.0;

/// `[rotor.hub]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawHub {
    #[serde(rename = "type")]
    pub hub_type: Option<RawHubType>,
    pub flap_hinge_offset_m: Option<f64>,
    pub flap_spring_nm_per_rad: Option<f64>,
    pub flap_damper_nms_per_rad: Option<f64>,
    pub precone_deg: Option<f64>,
    #[serde(default, deserialize_with = "super::fixed_len::option_array")]
    pub flap_stops_deg: Option<[f64; 2]>,
    pub pitch_flap_coupling_deg: Option<f64>,
}

/// `rotor.hub.type` values.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawHubType {
    Rigid,
    Articulated,
    Teetering,
}

/// The validated `[rotor.hub]`: `None` for a rigid hub, else the flapping hub's parameters.
pub type HubSpec = Option<FlapHubParams>;

/// What the hub's checks need to know of the rest of `[rotor]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RotorContext {
    pub blades: i64,
    pub radius_m: f64,
    pub azimuths: i64,
    pub bem: bool,
    pub pitt_peters: bool,
}

/// Validates `[rotor.hub]` (absent: rigid).
pub(crate) fn build_hub(
    raw: Option<RawHub>,
    rotor: RotorContext,
    ck: &Checker<'_>,
) -> Result<HubSpec, ScenarioError> {
    let raw = raw.unwrap_or_default();
    let hub_type = match raw.hub_type.unwrap_or(RawHubType::Rigid) {
        RawHubType::Rigid => HubType::Rigid,
        RawHubType::Articulated => HubType::Articulated,
        RawHubType::Teetering => HubType::Teetering,
    };
    if rotor.pitt_peters && rotor.azimuths < MIN_DYNAMIC_AZIMUTHS as i64 {
        return Err(ck.inconsistent(
            "rotor.azimuths",
            format!(
                "{} azimuth stations with Pitt-Peters inflow",
                rotor.azimuths
            ),
            "rotor.azimuths >= 4 with rotor.inflow = \"pitt_peters\"",
        ));
    }
    if hub_type == HubType::Rigid {
        return reject_flap_keys(&raw, ck).map(|()| None);
    }
    if hub_type == HubType::Teetering && rotor.blades != 2 {
        return Err(ck.inconsistent(
            "rotor.hub.type",
            format!("a teetering hub with rotor.blades = {}", rotor.blades),
            "\"teetering\" with rotor.blades = 2 (\"articulated\" for more blades)",
        ));
    }
    if rotor.azimuths < MIN_DYNAMIC_AZIMUTHS as i64 {
        return Err(ck.inconsistent(
            "rotor.azimuths",
            format!("{} azimuth stations with a flapping hub", rotor.azimuths),
            "rotor.azimuths >= 4 with rotor.hub.type = \"articulated\" or \"teetering\"",
        ));
    }
    if rotor.bem {
        return Err(ck.inconsistent(
            "rotor.inflow",
            "blade-element momentum inflow with a flapping hub".to_owned(),
            "\"none\", \"uniform\" or \"pitt_peters\" with a flapping hub",
        ));
    }
    let max_offset_m = crate::rotor::hub::MAX_HINGE_OFFSET_FRACTION * rotor.radius_m;
    let offset_limits = match hub_type {
        HubType::Teetering => Limits::closed(0.0, 0.0, "m (teetering: on the shaft)"),
        _ => Limits::closed(0.0, max_offset_m, "m (0.25 rotor.radius_m)"),
    };
    let hinge_offset_m = ck.number_or(
        "rotor.hub.flap_hinge_offset_m",
        raw.flap_hinge_offset_m,
        0.0,
        offset_limits,
    )?;
    let spring_nm_per_rad = ck.number_or(
        "rotor.hub.flap_spring_nm_per_rad",
        raw.flap_spring_nm_per_rad,
        0.0,
        Limits::closed(0.0, MAX_SPRING_NM_PER_RAD, "N m/rad"),
    )?;
    let damper_nms_per_rad = ck.number_or(
        "rotor.hub.flap_damper_nms_per_rad",
        raw.flap_damper_nms_per_rad,
        0.0,
        Limits::closed(0.0, MAX_DAMPER_NMS_PER_RAD, "N m s/rad"),
    )?;
    let precone_deg = ck.number_or(
        "rotor.hub.precone_deg",
        raw.precone_deg,
        0.0,
        Limits::magnitude(MAX_PRECONE_DEG, "deg"),
    )?;
    let [down, up] = raw.flap_stops_deg.unwrap_or(DEFAULT_FLAP_STOPS_DEG);
    let down = ck.number(
        "rotor.hub.flap_stops_deg[0]",
        down,
        Limits::from_below(-MAX_STOP_DEG, precone_deg, "deg (< rotor.hub.precone_deg)"),
    )?;
    let up = ck.number(
        "rotor.hub.flap_stops_deg[1]",
        up,
        Limits::above_to(precone_deg, MAX_STOP_DEG, "deg (> rotor.hub.precone_deg)"),
    )?;
    let delta3_deg = ck.number_or(
        "rotor.hub.pitch_flap_coupling_deg",
        raw.pitch_flap_coupling_deg,
        0.0,
        Limits::magnitude(MAX_DELTA3_DEG, "deg"),
    )?;
    Ok(Some(FlapHubParams {
        hub_type,
        hinge_offset_m,
        spring_nm_per_rad,
        damper_nms_per_rad,
        precone_rad: precone_deg.to_radians(),
        flap_stops_rad: [down.to_radians(), up.to_radians()],
        pitch_flap_coupling_rad: delta3_deg.to_radians(),
    }))
}

/// A rigid hub takes no flapping keys: each one given is an error naming it.
fn reject_flap_keys(raw: &RawHub, ck: &Checker<'_>) -> Result<(), ScenarioError> {
    let given = [
        ("flap_hinge_offset_m", raw.flap_hinge_offset_m.is_some()),
        (
            "flap_spring_nm_per_rad",
            raw.flap_spring_nm_per_rad.is_some(),
        ),
        (
            "flap_damper_nms_per_rad",
            raw.flap_damper_nms_per_rad.is_some(),
        ),
        ("precone_deg", raw.precone_deg.is_some()),
        ("flap_stops_deg", raw.flap_stops_deg.is_some()),
        (
            "pitch_flap_coupling_deg",
            raw.pitch_flap_coupling_deg.is_some(),
        ),
    ];
    match given.iter().find(|(_, is_given)| *is_given) {
        None => Ok(()),
        Some((name, _)) => Err(ck.inconsistent(
            &format!("rotor.hub.{name}"),
            "a flapping parameter with a rigid hub",
            "only with rotor.hub.type = \"articulated\" or \"teetering\"",
        )),
    }
}
