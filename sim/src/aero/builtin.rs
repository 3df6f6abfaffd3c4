//! Built-in airfoil sections, by name.
//!
//! The database: NeuralFoil polars extended post-stall with AERODAS and, near
//! 180 deg, a reverse-flow lift model after Sheldahl & Klimas (1981), one table
//! per airfoil over Re 1e3 .. 1e7 and alpha -180 .. 180 deg, generated offline
//! by `tools/polars/` into `sim/data/polars/<name>.csv` and compiled into the
//! binary (`include_str!`), so no data file is needed at run time. Each call of
//! [`builtin`] parses its table afresh (a few milliseconds; done once per rotor
//! build, never in the loop), which keeps the crate free of global state.
//!
//! Also `naca0012_aerodas`: the closed-form AERODAS model with
//! [`NACA0012_PARAMS`] and, near 180 deg, the same reverse-flow lift model as
//! the tables ([`AerodasReverseFlow`]), tabulated every
//! [`TABULATION_STEP_DEG`], for comparison with the NeuralFoil-based `naca0012`.

use std::sync::Arc;

use super::{Aerodas, AerodasParams, AerodasReverseFlow, PolarTable, SectionModel};

/// One generated table compiled into the binary: name and CSV text.
struct DatabaseEntry {
    name: &'static str,
    csv: &'static str,
}

/// The generated tables (see the module doc).
const DATABASE: &[DatabaseEntry] = &[
    DatabaseEntry {
        name: "naca0010",
        csv: include_str!("../../data/polars/naca0010.csv"),
    },
    DatabaseEntry {
        name: "naca0012",
        csv: include_str!("../../data/polars/naca0012.csv"),
    },
    DatabaseEntry {
        name: "naca0015",
        csv: include_str!("../../data/polars/naca0015.csv"),
    },
    DatabaseEntry {
        name: "naca0018",
        csv: include_str!("../../data/polars/naca0018.csv"),
    },
    DatabaseEntry {
        name: "naca2412",
        csv: include_str!("../../data/polars/naca2412.csv"),
    },
    DatabaseEntry {
        name: "naca4412",
        csv: include_str!("../../data/polars/naca4412.csv"),
    },
    DatabaseEntry {
        name: "ag54",
        csv: include_str!("../../data/polars/ag54.csv"),
    },
];

/// Name of the closed-form AERODAS NACA 0012 built-in.
const AERODAS_NACA0012: &str = "naca0012_aerodas";

/// Names accepted by [`builtin`]: the database, then the closed form.
const NAMES: &[&str] = &[
    "naca0010",
    "naca0012",
    "naca0015",
    "naca0018",
    "naca2412",
    "naca4412",
    "ag54",
    AERODAS_NACA0012,
];

/// What `sim polar --list` shows about one built-in section.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltinInfo {
    /// Name as accepted by [`builtin`] and `rotor.airfoil`.
    pub name: &'static str,
    /// Maximum thickness over chord t/c (from the table's metadata; for a NACA
    /// 4-digit name its last two digits when the metadata lacks it).
    pub thickness_ratio: Option<f64>,
    /// Where the data come from.
    pub source: String,
    /// Reynolds numbers covered, `(lowest, highest)`; `None` if Re-independent
    /// ([`SectionModel::reynolds_range`]).
    pub re_range: Option<(f64, f64)>,
}

/// AERODAS parameters of the NACA 0012.
///
/// Source of the 2-D pre-stall values: Abbott & von Doenhoff, "Theory of
/// Wing Sections" (Dover 1959), Appendix IV, NACA 0012 smooth, Re = 3e6:
/// zero-lift angle 0 deg (symmetric section), lift slope about 0.105 per deg
/// (6.0 per rad), cl_max about 1.45 near 16 deg, minimum drag about 0.0060.
/// Values are read from the published curves and rounded; they are typical
/// of Re ~ 1e6..3e6, not exact for any one test.
/// Pre-stall drag peak ACD1' = 18 deg, CD1max' = 0.15 and M = 2: estimates
/// (the report's default M; drag levels just past stall of Sheldahl & Klimas
/// 1981, SAND80-2114, NACA 0012 at Re ~ 1e6, are of this order), since
/// Abbott & von Doenhoff give no drag beyond stall.
/// t/c = 0.12 by definition of the section.
///
/// Aspect ratio AR = 15: a rotating blade is closer to 2-D than a wing
/// (rotational augmentation delays stall; blade-element theory carries the
/// induced inflow separately), but AERODAS needs a finite AR for its
/// post-stall maxima, and with AR = infinity CD at 90 deg would be 2.08, the
/// infinite flat-plate value, which rotor and turbine blades do not reach.
/// AR = 15 is a typical geometric blade aspect ratio R/c of recovery rotors
/// and turbine blades and is the case Spera validated his AR-adjusted blade
/// polars on (NREL Phase VI, AR 15.28). It gives CD(90 deg) = 1.75.
/// Note for rotor code: the pre-stall AR corrections (eq. 5) reduce the
/// lift slope by ~14 %; do not also apply a tip-loss factor expecting pure
/// 2-D section data.
pub const NACA0012_PARAMS: AerodasParams = AerodasParams {
    a0_deg: 0.0,
    acl1_deg: 16.0,
    s1_per_deg: 0.105,
    cl1max: 1.45,
    acd1_deg: 18.0,
    cd0: 0.0060,
    cd1max: 0.15,
    cd1_exponent_m: 2.0,
    thickness_ratio: 0.12,
    aspect_ratio: 15.0,
};

/// Names of the built-in sections, for help texts and error messages.
pub fn builtin_names() -> &'static [&'static str] {
    NAMES
}

/// Spacing of the angle-of-attack grid on which closed-form built-ins are
/// tabulated, deg. Linear interpolation on it departs from the closed form by
/// at most h^2/8 |f''|, below 1e-4 in cl and cd for these sections (tested).
pub const TABULATION_STEP_DEG: f64 = 0.1;

/// Reynolds number the single tabulated polar is labelled with (AERODAS
/// ignores Re).
const TABULATION_RE: f64 = 1.0e6;

/// The built-in section `name` (see [`builtin_names`]), or `None`.
///
/// Closed-form models are served as a polar table sampled every
/// [`TABULATION_STEP_DEG`]: a table lookup costs a few nanoseconds where the
/// AERODAS formulas (powers and exponentials) cost tens, and the rotor calls
/// it for every blade element of every RK4 stage.
pub fn builtin(name: &str) -> Option<Arc<dyn SectionModel>> {
    builtin_table(name).map(|t| Arc::new(t) as Arc<dyn SectionModel>)
}

/// The built-in section `name` as its polar table, or `None` for an unknown
/// name. The committed tables and the constant parameters are valid (tested),
/// so no known name yields `None`.
pub fn builtin_table(name: &str) -> Option<PolarTable> {
    if name == AERODAS_NACA0012 {
        let model = AerodasReverseFlow::new(Aerodas::new(NACA0012_PARAMS).ok()?).ok()?;
        return tabulate(&model);
    }
    let entry = DATABASE.iter().find(|e| e.name == name)?;
    PolarTable::from_csv_str(entry.csv, &format!("built-in {name}")).ok()
}

/// The `# key: value` metadata lines of built-in table `name`, in file
/// order (empty for the closed-form built-in); `None` for an unknown name.
pub fn builtin_metadata(name: &str) -> Option<Vec<(String, String)>> {
    if name == AERODAS_NACA0012 {
        return Some(Vec::new());
    }
    DATABASE
        .iter()
        .find(|e| e.name == name)
        .map(|e| parse_metadata(e.csv))
}

/// `# key: value` lines at the top of a table (up to the header).
fn parse_metadata(csv: &str) -> Vec<(String, String)> {
    csv.lines()
        .map_while(|line| line.strip_prefix('#'))
        .filter_map(|line| {
            let (key, value) = line.split_once(':')?;
            Some((key.trim().to_string(), value.trim().to_string()))
        })
        .collect()
}

/// The first number at the start of `text` (e.g. `0.12 (t/c)` -> 0.12).
fn leading_number(text: &str) -> Option<f64> {
    let end = text
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+')))
        .unwrap_or(text.len());
    text[..end].parse().ok().filter(|t: &f64| t.is_finite())
}

/// t/c of a NACA 4-digit name (`naca2412` -> 0.12).
fn naca4_thickness(name: &str) -> Option<f64> {
    let digits = name.strip_prefix("naca")?;
    if digits.len() != 4 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits[2..].parse::<f64>().ok().map(|t| t / 100.0)
}

fn info_of(name: &'static str, metadata: &[(String, String)]) -> BuiltinInfo {
    let find = |pred: &dyn Fn(&str) -> bool| {
        metadata
            .iter()
            .find(|(k, _)| pred(&k.to_ascii_lowercase()))
            .map(|(_, v)| v.clone())
    };
    let thickness_ratio = find(&|k| k.contains("thickness"))
        .and_then(|v| leading_number(&v))
        .or_else(|| naca4_thickness(name))
        .or_else(|| (name == AERODAS_NACA0012).then_some(NACA0012_PARAMS.thickness_ratio));
    let source = if name == AERODAS_NACA0012 {
        "AERODAS closed form (Spera 2008), NACA 0012 parameters of Abbott & von Doenhoff, \
         reverse flow after Sheldahl & Klimas; tabulated every 0.1 deg"
            .to_string()
    } else {
        let coordinates = find(&|k| k.contains("coordinates") || k == "source");
        match coordinates {
            Some(c) => format!("NeuralFoil + AERODAS (tools/polars); {c}"),
            None => "NeuralFoil + AERODAS (tools/polars)".to_string(),
        }
    };
    BuiltinInfo {
        name,
        thickness_ratio,
        source,
        re_range: builtin_table(name).and_then(|t| t.reynolds_range()),
    }
}

/// Thickness, source and Re range of every built-in, in [`builtin_names`]
/// order (parses every table: for `sim polar --list`, not for hot paths).
pub fn builtin_info() -> Vec<BuiltinInfo> {
    NAMES
        .iter()
        .map(|name| info_of(name, &builtin_metadata(name).unwrap_or_default()))
        .collect()
}

/// The closed-form `model` sampled on the built-in alpha grid, -180..=180 deg.
pub fn tabulate(model: &dyn SectionModel) -> Option<PolarTable> {
    let steps = (360.0 / TABULATION_STEP_DEG).round() as usize;
    let nodes = (0..=steps)
        .map(|k| {
            let alpha_deg = -180.0 + k as f64 * TABULATION_STEP_DEG;
            let alpha_rad = alpha_deg.to_radians();
            // At exactly -180 deg use the +180 deg values: one physical angle.
            let sample_rad = if k == 0 {
                std::f64::consts::PI
            } else {
                alpha_rad
            };
            let c = model.coefficients(sample_rad, TABULATION_RE);
            (alpha_rad, c.cl, c.cd)
        })
        .collect();
    PolarTable::from_polars(vec![(TABULATION_RE, nodes)]).ok()
}
