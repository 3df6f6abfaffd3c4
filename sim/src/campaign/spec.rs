//! The campaign file (`*.campaign.toml`) as written, and its validation into
//! a [`CampaignSpec`]: every error names the file, the entry
//! (`dispersion[2].sigma`) and what is allowed, before any run starts.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::de::{DeTable, DeValue};

use crate::scenario::check::{Checker, Limits};
use crate::scenario::overrides::{self, Override, parse_key_path, value_to_toml};
use crate::scenario::read_input_file;
use crate::scenario::{ScenarioError, ScenarioErrorKind};

use super::criteria::{Comparison, Criterion, Expected};
use super::dispersion::{Dispersion, Distribution};

/// Most runs per sweep point.
pub const MAX_RUNS_PER_POINT: u64 = 1_000_000;
/// Most sweep points (the product of the sweeps' lengths).
pub const MAX_SWEEP_POINTS: u64 = 100_000;
/// The file name suffix of campaign files, dropped from the default name.
pub const CAMPAIGN_SUFFIX: &str = ".campaign";

/// Where each run's flight software comes from (as `sim run --fsw` /
/// `--transport`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FswChoice {
    /// The bundled `fsw` binary as a child process, over shared memory.
    Child,
    /// The bundled FSW code in a thread of the run, over crossbeam channels.
    Inproc,
    /// No flight software: open loop on the scenario's `[deployment]`.
    None,
}

impl FswChoice {
    /// The names accepted in `campaign.fsw`.
    pub const NAMES: &'static str = "\"child\", \"inproc\", \"none\"";

    /// The `sim run` options selecting this FSW source.
    pub fn run_args(self) -> &'static [&'static str] {
        match self {
            FswChoice::Child => &["--fsw", "child", "--transport", "shm"],
            FswChoice::Inproc => &["--fsw", "child", "--transport", "inproc"],
            FswChoice::None => &["--fsw", "none"],
        }
    }
}

/// Which runs keep their telemetry and events in `runs/NNNNN/` (every run
/// keeps its resolved scenario, `summary.json` and `record.json`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Retain {
    /// Every run.
    All,
    /// Runs that fail a criterion.
    Failed,
    /// No run.
    None,
}

impl Retain {
    /// The names accepted in `campaign.retain`.
    pub const NAMES: &'static str = "\"all\", \"failed\", \"none\"";
}

/// One swept key and the values it takes (TOML text). A `[[sweep]]` with
/// `key` is one; one with `keys` (paired sweep) is one per key, the second and
/// later `paired` with the one before them: they step together, value `j` of
/// each at the same point, instead of making a product.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// Dotted scenario key.
    pub key: String,
    /// The values, in TOML value syntax, in file order.
    pub values: Vec<String>,
    /// True when this key steps with the sweep before it (same `[[sweep]]`
    /// entry, `keys`), not as a product with it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub paired: bool,
}

/// A validated campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSpec {
    /// `campaign.name`: names the default output folder `out/<name>/`.
    pub name: String,
    /// `campaign.description`: free text.
    pub description: String,
    /// `campaign.scenario`, made absolute (relative to the campaign file).
    pub scenario_file: PathBuf,
    /// `campaign.runs`: runs per sweep point.
    pub runs_per_point: u64,
    /// `campaign.seed`: the master seed.
    pub master_seed: u64,
    /// `campaign.fsw`: the flight-software source of every run.
    pub fsw: FswChoice,
    /// `campaign.retain`: which runs keep telemetry and events.
    pub retain: Retain,
    /// `campaign.realtime`: each run paced at this factor x wall time (as
    /// `sim run --realtime FACTOR`); None: lockstep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub realtime: Option<f64>,
    /// `[scenario]`: overrides applied to every run, one per leaf.
    pub scenario_overrides: Vec<Override>,
    /// `[[dispersion]]` entries in file order.
    pub dispersions: Vec<Dispersion>,
    /// `[[sweep]]` entries in file order (the first varies slowest).
    pub sweeps: Vec<Sweep>,
    /// `[[criterion]]` entries in file order.
    pub criteria: Vec<Criterion>,
}

impl CampaignSpec {
    /// Number of sweep points (1 without sweeps).
    pub fn points(&self) -> u64 {
        self.sweeps
            .iter()
            .filter(|s| !s.paired)
            .map(|s| s.values.len() as u64)
            .product()
    }

    /// Total runs: points x runs per point.
    pub fn total_runs(&self) -> u64 {
        self.points() * self.runs_per_point
    }

    /// The sweep values (TOML text) of point `point`, one per sweep.
    pub fn point_values(&self, point: u64) -> Vec<&str> {
        let mut rest = point;
        let mut values = vec![""; self.sweeps.len()];
        let mut group_end = self.sweeps.len();
        for i in (0..self.sweeps.len()).rev() {
            if self.sweeps[i].paired {
                continue;
            }
            let n = self.sweeps[i].values.len() as u64;
            let j = (rest % n) as usize;
            for (value, sweep) in values[i..group_end]
                .iter_mut()
                .zip(&self.sweeps[i..group_end])
            {
                *value = &sweep.values[j];
            }
            rest /= n;
            group_end = i;
        }
        values
    }

    /// `key=value, ...` of point `point` (empty without sweeps).
    pub fn point_label(&self, point: u64) -> String {
        self.sweeps
            .iter()
            .zip(self.point_values(point))
            .map(|(s, v)| format!("{}={v}", s.key))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    campaign: Option<RawCampaign>,
    scenario: Option<toml::Table>,
    dispersion: Option<Vec<RawDispersion>>,
    sweep: Option<Vec<RawSweep>>,
    criterion: Option<Vec<RawCriterion>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    name: Option<String>,
    description: Option<String>,
    scenario: Option<String>,
    runs: Option<i64>,
    seed: Option<i64>,
    fsw: Option<String>,
    retain: Option<String>,
    realtime: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDispersion {
    key: Option<String>,
    dist: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    mean: Option<f64>,
    sigma: Option<f64>,
    median: Option<f64>,
    sigma_ln: Option<f64>,
    values: Option<Vec<toml::Value>>,
    weights: Option<Vec<f64>>,
    spread: Option<f64>,
    half_width: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    key: Option<String>,
    keys: Option<Vec<String>>,
    values: Option<Vec<toml::Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCriterion {
    metric: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    equals: Option<toml::Value>,
    min_rate: Option<f64>,
}

/// Reads and validates the campaign file at `path`, with `sets` (dotted keys
/// of the campaign document: `campaign.runs`, `dispersion[0].sigma`,
/// `scenario.simulation.t_end_s`) applied first.
pub fn load_campaign(path: &Path, sets: &[Override]) -> Result<CampaignSpec, ScenarioError> {
    let text = read_input_file(path)?;
    parse_campaign(&text, path, sets)
}

/// Validates campaign `text` (named `path`, the base of a relative
/// `campaign.scenario`).
pub fn parse_campaign(
    text: &str,
    path: &Path,
    sets: &[Override],
) -> Result<CampaignSpec, ScenarioError> {
    let no_lookup = Checker::new(path, text, None);
    let mut document = DeTable::parse(text).map_err(|err| {
        no_lookup.error_at(
            "",
            err.span(),
            ScenarioErrorKind::Syntax {
                reason: err.message().to_owned(),
            },
        )
    })?;
    overrides::apply(&no_lookup, document.get_mut(), sets)?;
    let root = DeValue::Table(document.get_ref().clone());
    let ck = Checker::new(path, text, Some(&root));
    let deserializer = toml::de::Deserializer::from(document);
    let raw: RawFile = serde_path_to_error::deserialize(deserializer).map_err(|err| {
        let key = err.path().to_string();
        let key = if key == "." { String::new() } else { key };
        ck.error_at(
            &key,
            err.inner().span(),
            ScenarioErrorKind::Schema {
                reason: err.inner().message().to_owned(),
            },
        )
    })?;
    build(raw, path, &ck)
}

fn build(raw: RawFile, path: &Path, ck: &Checker<'_>) -> Result<CampaignSpec, ScenarioError> {
    let campaign = ck.required("campaign", raw.campaign, "a [campaign] table")?;
    let name = match campaign.name {
        Some(name) => name,
        None => default_name(path),
    };
    let name_ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        && !name.starts_with('.');
    if !name_ok {
        return Err(ck.inconsistent(
            "campaign.name",
            format!("name {name:?} cannot name an output folder"),
            "ASCII letters, digits, `_`, `-`, `.`, not starting with `.`",
        ));
    }
    let scenario = ck.required(
        "campaign.scenario",
        campaign.scenario,
        "a scenario file path, relative to the campaign file",
    )?;
    let base = path.parent().unwrap_or(Path::new(""));
    let joined = base.join(&scenario);
    let scenario_file = joined.canonicalize().unwrap_or(joined);
    if !scenario_file.is_file() {
        return Err(ck.inconsistent(
            "campaign.scenario",
            format!("scenario file {} does not exist", scenario_file.display()),
            "an existing scenario file, relative to the campaign file's folder",
        ));
    }
    let runs = ck.integer(
        "campaign.runs",
        campaign.runs,
        None,
        (1, MAX_RUNS_PER_POINT as i64),
    )?;
    let seed = ck.integer("campaign.seed", campaign.seed, Some(0), (0, i64::MAX))?;
    let fsw = match campaign.fsw.as_deref().unwrap_or("child") {
        "child" => FswChoice::Child,
        "inproc" => FswChoice::Inproc,
        "none" => FswChoice::None,
        other => return Err(unknown_name(ck, "campaign.fsw", other, FswChoice::NAMES)),
    };
    let retain = match campaign.retain.as_deref().unwrap_or("failed") {
        "all" => Retain::All,
        "failed" => Retain::Failed,
        "none" => Retain::None,
        other => return Err(unknown_name(ck, "campaign.retain", other, Retain::NAMES)),
    };
    let realtime = campaign
        .realtime
        .map(|factor| {
            let limits = Limits::above_to(
                0.0,
                crate::runner::MAX_REALTIME_FACTOR,
                "(x wall time, as sim run --realtime)",
            );
            ck.number("campaign.realtime", factor, limits)
        })
        .transpose()?;
    if realtime.is_some() && fsw == FswChoice::None {
        return Err(ck.inconsistent(
            "campaign.realtime",
            "real time paces the plant against a flight software; fsw = \"none\" \
             runs open loop",
            "realtime with fsw = \"child\" or \"inproc\"",
        ));
    }
    let mut scenario_overrides = Vec::new();
    if let Some(table) = raw.scenario {
        flatten("", &toml::Value::Table(table), &mut scenario_overrides);
    }
    let dispersions = raw
        .dispersion
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, d)| build_dispersion(i, d, ck))
        .collect::<Result<Vec<_>, _>>()?;
    let sweeps = raw
        .sweep
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, s)| build_sweep(i, s, ck))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
    check_distinct_keys(&dispersions, &sweeps, ck)?;
    let points: u64 = sweeps
        .iter()
        .filter(|s| !s.paired)
        .map(|s| s.values.len() as u64)
        .product();
    if points > MAX_SWEEP_POINTS {
        return Err(ck.inconsistent(
            "sweep",
            format!("the sweeps make {points} points"),
            format!("at most {MAX_SWEEP_POINTS} points"),
        ));
    }
    let criteria = raw
        .criterion
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(i, c)| build_criterion(i, c, ck))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CampaignSpec {
        name,
        description: campaign.description.unwrap_or_default(),
        scenario_file,
        runs_per_point: runs as u64,
        master_seed: seed as u64,
        fsw,
        retain,
        realtime,
        scenario_overrides,
        dispersions,
        sweeps,
        criteria,
    })
}

/// The file stem without a `.campaign` suffix.
fn default_name(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.strip_suffix(CAMPAIGN_SUFFIX)
        .map(str::to_owned)
        .unwrap_or(stem)
}

fn unknown_name(ck: &Checker<'_>, key: &str, value: &str, allowed: &str) -> ScenarioError {
    ck.error(
        key,
        ScenarioErrorKind::UnknownName {
            value: value.to_owned(),
            allowed: allowed.to_owned(),
        },
    )
}

/// One override per leaf of the `[scenario]` table; arrays of tables address
/// their entries by position (`environment.gusts[0].speed_mps`), other arrays
/// are one value.
fn flatten(prefix: &str, value: &toml::Value, out: &mut Vec<Override>) {
    match value {
        toml::Value::Table(table) => {
            for (k, v) in table {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        toml::Value::Array(items) if !items.is_empty() && items.iter().all(|v| v.is_table()) => {
            for (i, v) in items.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), v, out);
            }
        }
        leaf => out.push(Override::from_value(prefix, leaf)),
    }
}

fn scenario_key(
    ck: &Checker<'_>,
    entry: &str,
    key: Option<String>,
) -> Result<String, ScenarioError> {
    let name = format!("{entry}.key");
    let key = ck.required(
        &name,
        key,
        "a dotted scenario key, e.g. vehicle.payload_mass_kg",
    )?;
    if parse_key_path(&key).is_none() {
        return Err(ck.inconsistent(
            &name,
            format!("{key:?} is not a dotted key"),
            "names joined by `.`, array indices as `[N]`, e.g. \
             environment.gusts[0].speed_mps",
        ));
    }
    if key == "seed" || key == "name" {
        return Err(ck.inconsistent(
            &name,
            format!("`{key}` is set by the campaign for every run"),
            "any scenario key but `seed` and `name`",
        ));
    }
    Ok(key)
}

/// The parameters each distribution takes.
fn dist_params(dist: &str) -> Option<&'static [&'static str]> {
    Some(match dist {
        "uniform" => &["min", "max"],
        "normal" => &["mean", "sigma", "min", "max"],
        "lognormal" => &["median", "sigma_ln"],
        "choice" => &["values", "weights"],
        "relative_normal" => &["sigma", "min", "max"],
        "relative_uniform" => &["spread"],
        "offset_uniform" => &["half_width"],
        _ => return None,
    })
}

fn build_dispersion(
    i: usize,
    raw: RawDispersion,
    ck: &Checker<'_>,
) -> Result<Dispersion, ScenarioError> {
    let entry = format!("dispersion[{i}]");
    let key = scenario_key(ck, &entry, raw.key.clone())?;
    let dist_key = format!("{entry}.dist");
    let allowed_dists = "\"uniform\", \"normal\", \"lognormal\", \"choice\", \"relative_normal\", \
                         \"relative_uniform\", \"offset_uniform\"";
    let dist = ck.required(&dist_key, raw.dist.clone(), allowed_dists)?;
    let params =
        dist_params(&dist).ok_or_else(|| unknown_name(ck, &dist_key, &dist, allowed_dists))?;
    let given = [
        ("min", raw.min.is_some()),
        ("max", raw.max.is_some()),
        ("mean", raw.mean.is_some()),
        ("sigma", raw.sigma.is_some()),
        ("median", raw.median.is_some()),
        ("sigma_ln", raw.sigma_ln.is_some()),
        ("values", raw.values.is_some()),
        ("weights", raw.weights.is_some()),
        ("spread", raw.spread.is_some()),
        ("half_width", raw.half_width.is_some()),
    ];
    for (param, present) in given {
        if present && !params.contains(&param) {
            return Err(ck.inconsistent(
                &format!("{entry}.{param}"),
                format!("`{param}` is not a parameter of dist = \"{dist}\""),
                params.join(", "),
            ));
        }
    }
    let p = |name: &str, x: Option<f64>, limits: Limits| -> Result<f64, ScenarioError> {
        ck.required_number(&format!("{entry}.{name}"), x, limits)
    };
    let opt = |name: &str, x: Option<f64>| -> Result<Option<f64>, ScenarioError> {
        x.map(|x| ck.number(&format!("{entry}.{name}"), x, Limits::finite("")))
            .transpose()
    };
    let ordered = |min: Option<f64>, max: Option<f64>| -> Result<(), ScenarioError> {
        if let (Some(lo), Some(hi)) = (min, max)
            && lo >= hi
        {
            return Err(ck.out_of_range(&format!("{entry}.max"), hi, format!("x > min = {lo}")));
        }
        Ok(())
    };
    let dist = match dist.as_str() {
        "uniform" => {
            let min = p("min", raw.min, Limits::finite(""))?;
            let max = p("max", raw.max, Limits::finite(""))?;
            ordered(Some(min), Some(max))?;
            Distribution::Uniform { min, max }
        }
        "normal" => {
            let mean = p("mean", raw.mean, Limits::finite(""))?;
            let sigma = p("sigma", raw.sigma, Limits::greater_than(0.0, ""))?;
            let (min, max) = (opt("min", raw.min)?, opt("max", raw.max)?);
            ordered(min, max)?;
            check_truncation_reachable(ck, &entry, (mean, sigma), (min, max))?;
            Distribution::Normal {
                mean,
                sigma,
                min,
                max,
            }
        }
        "lognormal" => Distribution::Lognormal {
            median: p("median", raw.median, Limits::greater_than(0.0, ""))?,
            sigma_ln: p("sigma_ln", raw.sigma_ln, Limits::greater_than(0.0, ""))?,
        },
        "relative_normal" => {
            let sigma = p(
                "sigma",
                raw.sigma,
                Limits::above_to(0.0, 10.0, "(fraction of the base value)"),
            )?;
            let (min, max) = (opt("min", raw.min)?, opt("max", raw.max)?);
            ordered(min, max)?;
            Distribution::RelativeNormal { sigma, min, max }
        }
        "relative_uniform" => Distribution::RelativeUniform {
            spread: p(
                "spread",
                raw.spread,
                Limits::above_to(0.0, 1.0, "(fraction of the base value)"),
            )?,
        },
        "offset_uniform" => Distribution::OffsetUniform {
            half_width: p(
                "half_width",
                raw.half_width,
                Limits::greater_than(0.0, "(in the key's units)"),
            )?,
        },
        _ => build_choice(&entry, raw.values, raw.weights, ck)?,
    };
    Ok(Dispersion { key, dist })
}

/// A truncated normal must keep a reachable interval: within 6 sigma of the
/// mean (else rejection sampling would practically never hit it).
fn check_truncation_reachable(
    ck: &Checker<'_>,
    entry: &str,
    (mean, sigma): (f64, f64),
    (min, max): (Option<f64>, Option<f64>),
) -> Result<(), ScenarioError> {
    let reach = 6.0 * sigma;
    if let Some(lo) = min
        && lo > mean + reach
    {
        return Err(ck.out_of_range(
            &format!("{entry}.min"),
            lo,
            format!("x <= mean + 6 sigma = {}", mean + reach),
        ));
    }
    if let Some(hi) = max
        && hi < mean - reach
    {
        return Err(ck.out_of_range(
            &format!("{entry}.max"),
            hi,
            format!("x >= mean - 6 sigma = {}", mean - reach),
        ));
    }
    Ok(())
}

fn build_choice(
    entry: &str,
    values: Option<Vec<toml::Value>>,
    weights: Option<Vec<f64>>,
    ck: &Checker<'_>,
) -> Result<Distribution, ScenarioError> {
    let values = ck.required_non_empty(
        &format!("{entry}.values"),
        values,
        "an array of one or more TOML values",
    )?;
    if let Some(w) = &weights {
        if w.len() != values.len() {
            return Err(ck.inconsistent(
                &format!("{entry}.weights"),
                format!("{} weights for {} values", w.len(), values.len()),
                "one weight per value",
            ));
        }
        for (j, x) in w.iter().enumerate() {
            ck.number(
                &format!("{entry}.weights[{j}]"),
                *x,
                Limits::at_least(0.0, ""),
            )?;
        }
        if w.iter().sum::<f64>() <= 0.0 {
            return Err(ck.inconsistent(
                &format!("{entry}.weights"),
                "the weights sum to 0",
                "weights >= 0 with a positive sum",
            ));
        }
    }
    Ok(Distribution::Choice {
        values: values.iter().map(value_to_toml).collect(),
        weights,
    })
}

fn build_sweep(i: usize, raw: RawSweep, ck: &Checker<'_>) -> Result<Vec<Sweep>, ScenarioError> {
    let entry = format!("sweep[{i}]");
    if let Some(keys) = raw.keys {
        if raw.key.is_some() {
            return Err(ck.error(
                &format!("{entry}.keys"),
                ScenarioErrorKind::BothGiven {
                    other: format!("{entry}.key"),
                },
            ));
        }
        return build_paired_sweep(&entry, keys, raw.values, ck);
    }
    let key = scenario_key(ck, &entry, raw.key)?;
    let values = ck.required_non_empty(
        &format!("{entry}.values"),
        raw.values,
        "an array of one or more TOML values",
    )?;
    Ok(vec![Sweep {
        key,
        values: values.iter().map(value_to_toml).collect(),
        paired: false,
    }])
}

/// A `[[sweep]]` with `keys = [k1, k2, ...]` and `values = [[v1, v2, ...],
/// ...]`: one row per point, one value per key.
fn build_paired_sweep(
    entry: &str,
    keys: Vec<String>,
    rows: Option<Vec<toml::Value>>,
    ck: &Checker<'_>,
) -> Result<Vec<Sweep>, ScenarioError> {
    if keys.len() < 2 {
        return Err(ck.inconsistent(
            &format!("{entry}.keys"),
            format!("{} key(s)", keys.len()),
            "two or more keys that step together (one key: `key`)",
        ));
    }
    let keys = keys
        .into_iter()
        .enumerate()
        .map(|(j, k)| scenario_key(ck, &format!("{entry}.keys[{j}]"), Some(k)))
        .collect::<Result<Vec<_>, _>>()?;
    let rows = ck.required_non_empty(
        &format!("{entry}.values"),
        rows,
        "an array of rows, each an array of one value per key",
    )?;
    let mut columns = vec![Vec::with_capacity(rows.len()); keys.len()];
    for (r, row) in rows.iter().enumerate() {
        let cells = row.as_array().filter(|c| c.len() == keys.len());
        let Some(cells) = cells else {
            return Err(ck.inconsistent(
                &format!("{entry}.values[{r}]"),
                format!(
                    "row {} is not an array of {} values",
                    value_to_toml(row),
                    keys.len()
                ),
                "one value per key of `keys`, in order",
            ));
        };
        for (column, cell) in columns.iter_mut().zip(cells) {
            column.push(value_to_toml(cell));
        }
    }
    Ok(keys
        .into_iter()
        .zip(columns)
        .enumerate()
        .map(|(j, (key, values))| Sweep {
            key,
            values,
            paired: j > 0,
        })
        .collect())
}

fn check_distinct_keys(
    dispersions: &[Dispersion],
    sweeps: &[Sweep],
    ck: &Checker<'_>,
) -> Result<(), ScenarioError> {
    let keys = dispersions
        .iter()
        .enumerate()
        .map(|(i, d)| (format!("dispersion[{i}].key"), &d.key))
        .chain(
            sweeps
                .iter()
                .enumerate()
                .map(|(i, s)| (format!("sweep[{i}].key"), &s.key)),
        )
        .collect::<Vec<_>>();
    for (j, (entry, key)) in keys.iter().enumerate() {
        if let Some((first, _)) = keys[..j].iter().find(|(_, k)| k == key) {
            return Err(ck.inconsistent(
                entry,
                format!("`{key}` is already varied by {first}"),
                "each scenario key in one dispersion or sweep",
            ));
        }
    }
    Ok(())
}

fn build_criterion(
    i: usize,
    raw: RawCriterion,
    ck: &Checker<'_>,
) -> Result<Criterion, ScenarioError> {
    let entry = format!("criterion[{i}]");
    let metric = ck.required(
        &format!("{entry}.metric"),
        raw.metric,
        "a summary.json key, dotted (touchdown_vertical_speed_mps, timing.rtt_us.p99, outcome)",
    )?;
    if parse_key_path(&metric).is_none() {
        return Err(ck.inconsistent(
            &format!("{entry}.metric"),
            format!("{metric:?} is not a dotted key"),
            "a summary.json key, dotted, e.g. timing.rtt_us.p99",
        ));
    }
    let min_rate = ck.required_number(
        &format!("{entry}.min_rate"),
        raw.min_rate,
        Limits::closed(
            0.0,
            1.0,
            "(required pass rate, judged on the Wilson 95 % lower bound)",
        ),
    )?;
    let num = |name: &str, x: Option<f64>| -> Result<Option<f64>, ScenarioError> {
        x.map(|x| ck.number(&format!("{entry}.{name}"), x, Limits::finite("")))
            .transpose()
    };
    let (min, max) = (num("min", raw.min)?, num("max", raw.max)?);
    let comparison = match (raw.equals, min, max) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return Err(ck.inconsistent(
                &format!("{entry}.equals"),
                "`equals` cannot be combined with `min` or `max`",
                "either equals, or min and/or max",
            ));
        }
        (Some(value), None, None) => Comparison::Equals(match value {
            toml::Value::String(s) => Expected::Text(s),
            toml::Value::Boolean(b) => Expected::Flag(b),
            toml::Value::Integer(n) => Expected::Number(n as f64),
            toml::Value::Float(x) if x.is_finite() => Expected::Number(x),
            other => {
                return Err(ck.inconsistent(
                    &format!("{entry}.equals"),
                    format!("{} cannot be compared", other.type_str()),
                    "a string, a boolean or a finite number",
                ));
            }
        }),
        (None, None, None) => {
            return Err(ck.error(
                &format!("{entry}.max"),
                ScenarioErrorKind::Missing {
                    allowed: "one of min, max (numbers) or equals".into(),
                },
            ));
        }
        (None, min, max) => {
            if let (Some(lo), Some(hi)) = (min, max)
                && lo > hi
            {
                return Err(ck.out_of_range(
                    &format!("{entry}.max"),
                    hi,
                    format!("x >= min = {lo}"),
                ));
            }
            Comparison::Range { min, max }
        }
    };
    Ok(Criterion {
        metric,
        comparison,
        min_rate,
    })
}
