//! Overrides by dotted key (`--set KEY=VALUE`, campaign dispersions and sweeps):
//! values written into the parsed TOML document before the single validation
//! pass, so an overridden value gets the same checks and the same error
//! messages as one written in the file.
//!
//! A key is a dotted path with array indices, `rotor.collective_deg`,
//! `environment.gusts[0].speed_mps`, `initial.attitude_deg[1]`. Missing tables
//! on the way are created (an unknown name is then rejected by the validation
//! pass, naming it); an index may be one past the end of an array to append an
//! entry. A value is TOML value syntax: `20.5`, `3`, `true`, `"naca4412"`,
//! `[1.0, 0.0, 0.0]`, `{ aerodas = { ... } }`.
//!
//! [`resolved_toml`] prints the document after the overrides as a
//! self-contained scenario file: `name` written out, relative polar files made
//! absolute, so a run of that file anywhere reproduces the same telemetry.

use std::borrow::Cow;
use std::fmt;
use std::ops::Range;
use std::path::Path;
use std::str::FromStr;

use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeArray, DeTable, DeValue};

use super::check::Checker;
use super::error::{ScenarioError, ScenarioErrorKind};

/// The span given to every overridden value: past the end of any file, so an
/// error about it carries no (misleading) line number of the scenario file.
const NO_SPAN: Range<usize> = usize::MAX..usize::MAX;

/// One override: a dotted key and a value in TOML value syntax.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Override {
    /// Dotted key path with array indices, e.g. `environment.gusts[0].speed_mps`.
    pub key: String,
    /// The value in TOML value syntax, e.g. `20.5`, `"bem"`, `[1.0, 0.0, 0.0]`.
    pub value: String,
}

impl Override {
    /// An override of `key` by `value` (TOML value syntax).
    pub fn new(key: impl Into<String>, value: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
        }
    }

    /// An override of `key` by a typed TOML value (written in TOML syntax).
    pub fn from_value(key: impl Into<String>, value: &toml::Value) -> Self {
        Self::new(key, value_to_toml(value))
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key, self.value)
    }
}

/// `KEY=VALUE` without an `=`, or with an empty key.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "expected KEY=VALUE (a dotted key such as rotor.collective_deg and a TOML value), got {0:?}"
)]
pub struct OverrideSyntaxError(pub String);

impl FromStr for Override {
    type Err = OverrideSyntaxError;

    /// Parses `KEY=VALUE` (split at the first `=`; spaces around either trimmed).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (key, value) = s
            .split_once('=')
            .ok_or_else(|| OverrideSyntaxError(s.to_owned()))?;
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() || value.is_empty() {
            return Err(OverrideSyntaxError(s.to_owned()));
        }
        Ok(Self::new(key, value))
    }
}

/// A TOML value written in TOML value syntax (floats keep a decimal point and
/// every digit needed to read back the same number).
pub fn value_to_toml(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => float_to_toml(*x),
        toml::Value::Array(items) => {
            let items: Vec<String> = items.iter().map(value_to_toml).collect();
            format!("[{}]", items.join(", "))
        }
        toml::Value::Table(table) => {
            let items: Vec<String> = table
                .iter()
                .map(|(k, v)| format!("{} = {}", toml_key(k), value_to_toml(v)))
                .collect();
            format!("{{ {} }}", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// A float in TOML syntax: shortest round-trip digits, `.0` on whole numbers,
/// `inf` / `-inf` / `nan`.
pub fn float_to_toml(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        let plain = format!("{x}");
        if plain.contains('.') {
            plain
        } else if x.abs() < 1e16 {
            format!("{plain}.0")
        } else {
            format!("{x:e}")
        }
    }
}

fn toml_key(k: &str) -> String {
    let bare = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        k.to_owned()
    } else {
        toml::Value::String(k.to_owned()).to_string()
    }
}

/// One step of a dotted key path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeyStep {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Splits `a.b[1].c` into steps; `None` when the path is malformed (empty
/// part, a character other than ASCII letters, digits, `_` and `-` in a name,
/// an index that is not a whole number).
pub fn parse_key_path(key: &str) -> Option<Vec<KeyStep>> {
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        let name_ok = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !name_ok {
            return None;
        }
        steps.push(KeyStep::Key(name.to_owned()));
        while let Some(inner) = rest.strip_prefix('[') {
            let close = inner.find(']')?;
            let digits = &inner[..close];
            if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
                return None;
            }
            steps.push(KeyStep::Index(digits.parse().ok()?));
            rest = &inner[close + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(steps)
}

/// Reads `text` as a scenario file (`path` names it in errors and is the base
/// of relative polar files), applies `overrides` in order and validates the
/// result in one pass.
pub fn parse_scenario_with(
    text: &str,
    path: &Path,
    overrides: &[Override],
) -> Result<super::Scenario, ScenarioError> {
    super::parse_document_with(text, path, overrides)
}

/// Reads and validates the scenario file at `path` with `overrides` applied.
pub fn load_scenario_with(
    path: &Path,
    overrides: &[Override],
) -> Result<super::Scenario, ScenarioError> {
    let text = super::read_input_file(path)?;
    parse_scenario_with(&text, path, overrides)
}

/// The scenario file at `path` with `overrides` applied, validated, and
/// printed as a self-contained TOML scenario: `name` written out (default the
/// file stem), relative `polar_file` paths made absolute. Keys are in
/// alphabetical order and comments are dropped.
pub fn resolved_toml(path: &Path, overrides: &[Override]) -> Result<String, ScenarioError> {
    let text = super::read_input_file(path)?;
    resolved_toml_of(&text, path, overrides)
}

/// [`resolved_toml`] of scenario `text` (named `path`).
pub fn resolved_toml_of(
    text: &str,
    path: &Path,
    overrides: &[Override],
) -> Result<String, ScenarioError> {
    let scenario = parse_scenario_with(text, path, overrides)?;
    let ck = Checker::new(path, text, None);
    let mut document = DeTable::parse(text).map_err(|err| super::syntax_error(&ck, &err))?;
    apply(&ck, document.get_mut(), overrides)?;
    let deserializer = toml::de::Deserializer::from(document);
    let mut table = toml::Table::deserialize(deserializer).map_err(|err| {
        ck.error(
            "",
            ScenarioErrorKind::Syntax {
                reason: err.message().to_owned(),
            },
        )
    })?;
    table.insert(
        "name".to_owned(),
        toml::Value::String(scenario.name.clone()),
    );
    absolutize_polar_files(&mut table, path);
    Ok(toml::to_string(&table).unwrap_or_default())
}

fn absolutize_polar_files(table: &mut toml::Table, scenario_path: &Path) {
    let base = scenario_path.parent().unwrap_or(Path::new(""));
    let Some(rotor) = table.get_mut("rotor").and_then(toml::Value::as_table_mut) else {
        return;
    };
    let fix = |entry: &mut toml::Table| {
        if let Some(toml::Value::String(file)) = entry.get_mut("polar_file") {
            let joined = base.join(&*file);
            let absolute = std::path::absolute(&joined).unwrap_or(joined);
            *file = absolute.display().to_string();
        }
    };
    fix(rotor);
    if let Some(toml::Value::Array(sections)) = rotor.get_mut("sections") {
        sections
            .iter_mut()
            .filter_map(toml::Value::as_table_mut)
            .for_each(fix);
    }
}

/// Applies `overrides` in order to the parsed `document`; errors name the key.
pub(crate) fn apply<'a>(
    ck: &Checker<'_>,
    document: &mut DeTable<'a>,
    overrides: &'a [Override],
) -> Result<(), ScenarioError> {
    for ov in overrides {
        let bad_key = |reason: String| ck.error_at(&ov.key, None, schema(reason));
        let steps = parse_key_path(&ov.key).ok_or_else(|| {
            bad_key(
                "not a dotted key (allowed: names of letters, digits, `_` and `-` joined by `.`, \
                 array indices as `[N]`, e.g. environment.gusts[0].speed_mps)"
                    .to_owned(),
            )
        })?;
        let value = DeValue::parse(&ov.value).map_err(|err| {
            bad_key(format!(
                "value `{}` is not a TOML value: {} (allowed: TOML value syntax: 1.5, 3, true, \
                 \"text\" with quotes, [1.0, 2.0], {{ key = value }})",
                ov.value,
                err.message().trim()
            ))
        })?;
        let value = respan(value.into_inner());
        set_path(document, &steps, value).map_err(bad_key)?;
    }
    Ok(())
}

fn schema(reason: String) -> ScenarioErrorKind {
    ScenarioErrorKind::Schema { reason }
}

/// `value` with every span (its own and its elements') replaced by [`NO_SPAN`].
fn respan(value: DeValue<'_>) -> DeValue<'_> {
    match value {
        DeValue::Array(items) => {
            let mut out = DeArray::new();
            for item in items.iter() {
                out.push(Spanned::new(NO_SPAN, respan(item.get_ref().clone())));
            }
            DeValue::Array(out)
        }
        DeValue::Table(table) => {
            let mut out = DeTable::new();
            for (k, v) in table.iter() {
                out.insert(
                    Spanned::new(NO_SPAN, k.get_ref().clone()),
                    Spanned::new(NO_SPAN, respan(v.get_ref().clone())),
                );
            }
            DeValue::Table(out)
        }
        other => other,
    }
}

/// Writes `value` at `steps` below `table`, creating missing tables and
/// appending one array entry when an index is one past the end.
fn set_path<'a>(
    table: &mut DeTable<'a>,
    steps: &[KeyStep],
    value: DeValue<'a>,
) -> Result<(), String> {
    let mut slot = Slot::Table(table);
    let mut walked = String::new();
    for (i, step) in steps.iter().enumerate() {
        let last = i + 1 == steps.len();
        let next_is_index = matches!(steps.get(i + 1), Some(KeyStep::Index(_)));
        let new_container = || {
            if next_is_index {
                DeValue::Array(DeArray::new())
            } else {
                DeValue::Table(DeTable::new())
            }
        };
        match (slot, step) {
            (Slot::Table(t), KeyStep::Key(name)) => {
                let key = Spanned::new(NO_SPAN, Cow::Owned(name.clone()));
                if last {
                    t.insert(key, Spanned::new(NO_SPAN, value));
                    return Ok(());
                }
                if t.get(name.as_str()).is_none() {
                    t.insert(key, Spanned::new(NO_SPAN, new_container()));
                }
                let child = t.get_mut(name.as_str()).map(Spanned::get_mut);
                slot = Slot::of(child, &walked, name)?;
                push_key(&mut walked, name);
            }
            (Slot::Array(a), KeyStep::Index(index)) => {
                let len = a.len();
                if *index > len {
                    return Err(format!(
                        "index {index} is past the end of `{walked}`, which has {len} entries \
                         (allowed: 0 ..= {len}; {len} appends an entry)"
                    ));
                }
                if last {
                    if *index == len {
                        a.push(Spanned::new(NO_SPAN, value));
                    } else {
                        if let Some(slot) = a.get_mut(*index) {
                            *slot = Spanned::new(NO_SPAN, value);
                        }
                    }
                    return Ok(());
                }
                if *index == len {
                    a.push(Spanned::new(NO_SPAN, new_container()));
                }
                walked.push_str(&format!("[{index}]"));
                let child = a.get_mut(*index).map(Spanned::get_mut);
                slot = Slot::of(child, &walked, "")?;
            }
            (Slot::Table(_), KeyStep::Index(index)) => {
                return Err(format!(
                    "`{walked}` is a table, not an array: index [{index}] does not apply"
                ));
            }
            (Slot::Array(_), KeyStep::Key(name)) => {
                return Err(format!(
                    "`{walked}` is an array: give an index before `.{name}`"
                ));
            }
        }
    }
    Ok(())
}

fn push_key(walked: &mut String, name: &str) {
    if !walked.is_empty() {
        walked.push('.');
    }
    walked.push_str(name);
}

/// Where the walk of a key path stands: in a table or in an array.
enum Slot<'s, 'a> {
    Table(&'s mut DeTable<'a>),
    Array(&'s mut DeArray<'a>),
}

impl<'s, 'a> Slot<'s, 'a> {
    fn of(value: Option<&'s mut DeValue<'a>>, walked: &str, name: &str) -> Result<Self, String> {
        let mut here = walked.to_owned();
        if !name.is_empty() {
            push_key(&mut here, name);
        }
        match value {
            Some(DeValue::Table(t)) => Ok(Slot::Table(t)),
            Some(DeValue::Array(a)) => Ok(Slot::Array(a)),
            Some(other) => Err(format!(
                "`{here}` is a {}, not a table or an array: no key below it",
                other.type_str()
            )),
            None => Err(format!("`{here}` could not be created")),
        }
    }
}

/// The value at dotted `key` in the scenario file `text` after `overrides`, if
/// the key is written there (not a default).
pub fn value_at(
    text: &str,
    path: &Path,
    overrides: &[Override],
    key: &str,
) -> Result<Option<toml::Value>, ScenarioError> {
    let ck = Checker::new(path, text, None);
    let mut document = DeTable::parse(text).map_err(|err| super::syntax_error(&ck, &err))?;
    apply(&ck, document.get_mut(), overrides)?;
    let deserializer = toml::de::Deserializer::from(document);
    let table = toml::Table::deserialize(deserializer).map_err(|err| {
        ck.error(
            "",
            ScenarioErrorKind::Syntax {
                reason: err.message().to_owned(),
            },
        )
    })?;
    let Some(steps) = parse_key_path(key) else {
        return Ok(None);
    };
    let mut current = toml::Value::Table(table);
    for step in steps {
        let next = match (&current, step) {
            (toml::Value::Table(t), KeyStep::Key(k)) => t.get(&k).cloned(),
            (toml::Value::Array(a), KeyStep::Index(i)) => a.get(i).cloned(),
            _ => None,
        };
        match next {
            Some(v) => current = v,
            None => return Ok(None),
        }
    }
    Ok(Some(current))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_split_into_names_and_indices() {
        let steps = parse_key_path("environment.gusts[1].speed_mps").unwrap();
        assert_eq!(
            steps,
            vec![
                KeyStep::Key("environment".into()),
                KeyStep::Key("gusts".into()),
                KeyStep::Index(1),
                KeyStep::Key("speed_mps".into()),
            ]
        );
        for bad in ["", "a..b", "a[", "a[x]", "a[1]b", ".a", "a b", "a[-1]"] {
            assert!(parse_key_path(bad).is_none(), "{bad:?} accepted");
        }
    }

    #[test]
    fn overrides_parse_from_key_equals_value() {
        let ov: Override = "rotor.airfoil = \"naca4412\"".parse().unwrap();
        assert_eq!(ov, Override::new("rotor.airfoil", "\"naca4412\""));
        let ov: Override = "a=b=c".parse().unwrap();
        assert_eq!(ov.value, "b=c");
        assert!("novalue".parse::<Override>().is_err());
        assert!("=1".parse::<Override>().is_err());
        assert!("k=".parse::<Override>().is_err());
    }

    #[test]
    fn floats_round_trip_through_toml_text() {
        for x in [0.1, 20.0, -3.5e-7, 1e300, 123456.789, f64::INFINITY] {
            let text = float_to_toml(x);
            let back: toml::Value = toml::from_str(&format!("v = {text}")).unwrap();
            assert_eq!(back["v"].as_float(), Some(x), "{text}");
        }
        assert_eq!(float_to_toml(20.0), "20.0");
    }
}
