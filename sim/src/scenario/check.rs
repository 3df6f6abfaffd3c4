//! Validation primitives: numeric limits, the checker that turns a failed check
//! into a [`ScenarioError`] with key path and line, and the key-to-line lookup.

use std::fmt;
use std::ops::Range;
use std::path::Path;

use toml::de::DeValue;

use super::error::{ScenarioError, ScenarioErrorKind};

/// One end of an allowed interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum End {
    /// Unbounded on this side.
    Open,
    /// The end value is allowed.
    Inclusive(f64),
    /// The end value itself is not allowed.
    Exclusive(f64),
}

/// An allowed interval of a number (in file units), with its unit for messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    lower: End,
    upper: End,
    unit: &'static str,
}

impl Limits {
    /// `lo <= x <= hi`.
    pub(crate) fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(End::Inclusive(lo), End::Inclusive(hi), unit)
    }
    /// `lo < x <= hi`.
    pub(crate) fn above_to(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(End::Exclusive(lo), End::Inclusive(hi), unit)
    }
    /// `lo <= x < hi`.
    pub(crate) fn from_below(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(End::Inclusive(lo), End::Exclusive(hi), unit)
    }
    /// `x >= lo`.
    #[allow(dead_code, reason = "shared primitive of the section validators")]
    pub(crate) fn at_least(lo: f64, unit: &'static str) -> Self {
        Self::new(End::Inclusive(lo), End::Open, unit)
    }
    /// `x > lo`.
    pub(crate) fn greater_than(lo: f64, unit: &'static str) -> Self {
        Self::new(End::Exclusive(lo), End::Open, unit)
    }
    /// `-bound <= x <= bound`.
    pub(crate) fn magnitude(bound: f64, unit: &'static str) -> Self {
        Self::closed(-bound, bound, unit)
    }
    /// Any finite number.
    pub(crate) fn finite(unit: &'static str) -> Self {
        Self::new(End::Open, End::Open, unit)
    }

    fn new(lower: End, upper: End, unit: &'static str) -> Self {
        Self { lower, upper, unit }
    }

    /// True when `x` lies in the interval (false for NaN).
    pub(crate) fn contains(&self, x: f64) -> bool {
        let lower_ok = match self.lower {
            End::Open => x.is_finite(),
            End::Inclusive(lo) => x >= lo,
            End::Exclusive(lo) => x > lo,
        };
        let upper_ok = match self.upper {
            End::Open => x.is_finite(),
            End::Inclusive(hi) => x <= hi,
            End::Exclusive(hi) => x < hi,
        };
        lower_ok && upper_ok
    }
}

impl fmt::Display for Limits {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.lower {
            End::Open => {}
            End::Inclusive(lo) => write!(f, "{} <= ", Number(lo))?,
            End::Exclusive(lo) => write!(f, "{} < ", Number(lo))?,
        }
        f.write_str("x")?;
        match self.upper {
            End::Open => {}
            End::Inclusive(hi) => write!(f, " <= {}", Number(hi))?,
            End::Exclusive(hi) => write!(f, " < {}", Number(hi))?,
        }
        if matches!((self.lower, self.upper), (End::Open, End::Open)) {
            f.write_str(" finite")?;
        }
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number as messages show it: plain (`0.05`, `86000`), in exponent form
/// from 1e7 up and below 1e-4 (`1e308`, `1e-6`), so a value is never a
/// screenful of digits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        if x.is_finite() && x != 0.0 && !(1e-4..1e7).contains(&magnitude) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// Turns failed checks into [`ScenarioError`]s naming the file, the key, the
/// line and the allowed range.
pub(crate) struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
    root: Option<&'a DeValue<'a>>,
}

impl<'a> Checker<'a> {
    /// A checker for `file` whose text is `text`, parsed into `root` (when
    /// available) to find the line of a key.
    pub(crate) fn new(file: &'a Path, text: &'a str, root: Option<&'a DeValue<'a>>) -> Self {
        Self { file, text, root }
    }

    /// The scenario file path.
    pub(crate) fn file(&self) -> &'a Path {
        self.file
    }

    /// The scenario text.
    pub(crate) fn text(&self) -> &'a str {
        self.text
    }

    /// An error about `key`, located at the key's value (or the deepest
    /// enclosing table present in the file).
    pub(crate) fn error(&self, key: &str, kind: ScenarioErrorKind) -> ScenarioError {
        let span = self.root.and_then(|root| span_of_key(root, key));
        self.error_at(key, span, kind)
    }

    /// An error about `key` at byte span `span` of the text.
    pub(crate) fn error_at(
        &self,
        key: &str,
        span: Option<Range<usize>>,
        kind: ScenarioErrorKind,
    ) -> ScenarioError {
        let position = span.and_then(|s| line_and_column(self.text, s.start));
        ScenarioError {
            file: self.file.to_path_buf(),
            key: key.to_owned(),
            line: position.map(|p| p.0),
            column: position.map(|p| p.1),
            kind,
        }
    }

    /// The value of a required key, or a `Missing` error stating `allowed`.
    pub(crate) fn required<T>(
        &self,
        key: &str,
        value: Option<T>,
        allowed: impl fmt::Display,
    ) -> Result<T, ScenarioError> {
        value.ok_or_else(|| {
            self.error(
                key,
                ScenarioErrorKind::Missing {
                    allowed: allowed.to_string(),
                },
            )
        })
    }

    /// An `Inconsistent` error about `key`: values each valid that do not fit
    /// together (`reason`), and what would be accepted (`allowed`).
    pub(crate) fn inconsistent(
        &self,
        key: &str,
        reason: impl Into<String>,
        allowed: impl Into<String>,
    ) -> ScenarioError {
        self.error(
            key,
            ScenarioErrorKind::Inconsistent {
                reason: reason.into(),
                allowed: allowed.into(),
            },
        )
    }

    /// The array of a required key holding at least one element: a `Missing`
    /// error stating `allowed` when absent, an `Inconsistent` one when empty.
    pub(crate) fn required_non_empty<T>(
        &self,
        key: &str,
        value: Option<Vec<T>>,
        allowed: &str,
    ) -> Result<Vec<T>, ScenarioError> {
        let items = self.required(key, value, allowed)?;
        if items.is_empty() {
            return Err(self.inconsistent(key, "the array is empty", allowed));
        }
        Ok(items)
    }

    /// `x` if finite and inside `limits`, else a `NotFinite`/`OutOfRange` error.
    pub(crate) fn number(&self, key: &str, x: f64, limits: Limits) -> Result<f64, ScenarioError> {
        if !x.is_finite() {
            let kind = ScenarioErrorKind::NotFinite {
                value: Number(x).to_string(),
                allowed: limits.to_string(),
            };
            return Err(self.error(key, kind));
        }
        if !limits.contains(x) {
            return Err(self.out_of_range(key, x, limits));
        }
        Ok(x)
    }

    /// A required number: present, finite and inside `limits`.
    pub(crate) fn required_number(
        &self,
        key: &str,
        x: Option<f64>,
        limits: Limits,
    ) -> Result<f64, ScenarioError> {
        let x = self.required(key, x, limits)?;
        self.number(key, x, limits)
    }

    /// An optional number with a default, checked against `limits`.
    pub(crate) fn number_or(
        &self,
        key: &str,
        x: Option<f64>,
        default: f64,
        limits: Limits,
    ) -> Result<f64, ScenarioError> {
        self.number(key, x.unwrap_or(default), limits)
    }

    /// Each element of `xs` checked against `limits`, keys `key[i]`.
    pub(crate) fn vector3(
        &self,
        key: &str,
        xs: Option<[f64; 3]>,
        limits: Limits,
    ) -> Result<[f64; 3], ScenarioError> {
        let xs = xs.unwrap_or([0.0; 3]);
        for (i, x) in xs.iter().enumerate() {
            self.number(&format!("{key}[{i}]"), *x, limits)?;
        }
        Ok(xs)
    }

    /// An integer inside `lo..=hi` (a required one when `default` is `None`).
    pub(crate) fn integer(
        &self,
        key: &str,
        x: Option<i64>,
        default: Option<i64>,
        (lo, hi): (i64, i64),
    ) -> Result<i64, ScenarioError> {
        let allowed = format!("integer {lo} <= n <= {hi}");
        let x = self.required(key, x.or(default), &allowed)?;
        if x < lo || x > hi {
            let kind = ScenarioErrorKind::OutOfRange {
                value: x.to_string(),
                allowed,
            };
            return Err(self.error(key, kind));
        }
        Ok(x)
    }

    /// An `OutOfRange` error for `x` against `limits`.
    pub(crate) fn out_of_range(
        &self,
        key: &str,
        x: f64,
        limits: impl fmt::Display,
    ) -> ScenarioError {
        let kind = ScenarioErrorKind::OutOfRange {
            value: Number(x).to_string(),
            allowed: limits.to_string(),
        };
        self.error(key, kind)
    }

    /// Exactly one of two mutually exclusive keys: `Ok(Ok(a))` or `Ok(Err(b))`.
    pub(crate) fn exactly_one<A, B>(
        &self,
        (key_a, a): (&str, Option<A>),
        (key_b, b): (&str, Option<B>),
    ) -> Result<Result<A, B>, ScenarioError> {
        match (a, b) {
            (Some(a), None) => Ok(Ok(a)),
            (None, Some(b)) => Ok(Err(b)),
            (Some(_), Some(_)) => Err(self.error(
                key_b,
                ScenarioErrorKind::BothGiven {
                    other: key_a.to_owned(),
                },
            )),
            (None, None) => Err(self.error(
                key_a,
                ScenarioErrorKind::NeitherGiven {
                    other: key_b.to_owned(),
                },
            )),
        }
    }
}

/// 1-based (line, column in characters) of byte offset `offset` in `text`.
pub(crate) fn line_and_column(text: &str, offset: usize) -> Option<(u32, u32)> {
    let before = text.get(..offset)?;
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    Some((u32::try_from(line).ok()?, u32::try_from(column).ok()?))
}

/// The full dotted path of the key whose name sits at byte span `span` of
/// `text` (a key of a `key = value` line, or a table header), e.g.
/// `rotor.radius_m` or `environment.gusts[1].speed_mps`; `None` when the
/// span is not inside the text.
pub(crate) fn dotted_key_at(text: &str, span: Range<usize>) -> Option<String> {
    let before = text.get(..span.start)?;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let name = clean_key(text.get(span.clone())?);
    let head = text.get(line_start..span.end)?.trim_start();
    if head.starts_with('[') {
        return Some(table_path(text, line_start, &clean_key(head)));
    }
    let within_line = match text.get(line_start..span.start) {
        Some(segment) if segment.contains('=') => {
            let mut path = inline_tables_open(segment);
            path.push(name);
            path.join(".")
        }
        _ => clean_key(head),
    };
    let table = before[..line_start]
        .lines()
        .rev()
        .find_map(header_name)
        .map(|(header, header_line)| {
            let start = before[..line_start].rfind(header_line).unwrap_or(0);
            table_path(text, start, header)
        });
    Some(match table {
        Some(table) if !table.is_empty() => format!("{table}.{within_line}"),
        _ => within_line,
    })
}

/// The keys of the inline tables still open at the end of `segment` (the
/// part of a line before a key), outermost first: `a = { b = { c` gives
/// `[a, b]`.
fn inline_tables_open(segment: &str) -> Vec<String> {
    let mut open = Vec::new();
    let mut last_key = String::new();
    let mut current = String::new();
    for c in segment.chars() {
        match c {
            '=' => last_key = clean_key(&std::mem::take(&mut current)),
            '{' => {
                open.push(last_key.clone());
                current.clear();
            }
            '}' => {
                open.pop();
                current.clear();
            }
            ',' => current.clear(),
            _ => current.push(c),
        }
    }
    open
}

/// A key as written, without quotes and spaces around dots.
fn clean_key(raw: &str) -> String {
    raw.trim_start_matches('[')
        .split('.')
        .map(|part| part.trim().trim_matches(['"', '\'', ']', '[']).trim())
        .collect::<Vec<_>>()
        .join(".")
}

/// The table name of a header line (`[a.b]` or `[[a.b]]`) and the line itself.
fn header_name(line: &str) -> Option<(&str, &str)> {
    let trimmed = line.split('#').next()?.trim();
    let inner = trimmed.strip_prefix('[')?.strip_suffix(']')?;
    Some((
        inner.trim_start_matches('[').trim_end_matches(']').trim(),
        line,
    ))
}

/// The dotted path of table `name` whose header starts at byte `start`; an
/// array of tables gets the index of this entry (`a.b[2]`).
fn table_path(text: &str, start: usize, name: &str) -> String {
    let name = clean_key(name);
    let is_array = text[start..].trim_start().starts_with("[[");
    if !is_array {
        return name;
    }
    let earlier = text[..start]
        .lines()
        .filter(|l| {
            l.trim_start().starts_with("[[")
                && header_name(l).is_some_and(|(n, _)| clean_key(n) == name)
        })
        .count();
    format!("{name}[{earlier}]")
}

/// One step of a dotted key path.
enum Step<'k> {
    Key(&'k str),
    Index(usize),
}

/// Splits `a.b[1].c` into steps; `None` if the path is malformed.
fn steps_of(key: &str) -> Option<Vec<Step<'_>>> {
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !name.is_empty() {
            steps.push(Step::Key(name));
        }
        while let Some(inner) = rest.strip_prefix('[') {
            let close = inner.find(']')?;
            steps.push(Step::Index(inner[..close].parse().ok()?));
            rest = &inner[close + 1..];
        }
    }
    Some(steps)
}

/// Byte span of the value at `key` in the parsed document, or of the deepest
/// part of the path that exists (e.g. the table of a missing key).
pub(crate) fn span_of_key(root: &DeValue<'_>, key: &str) -> Option<Range<usize>> {
    let mut current = root;
    let mut span = None;
    for step in steps_of(key)? {
        let next = match step {
            Step::Key(name) => current.get(name),
            Step::Index(i) => current.get(i),
        };
        match next {
            Some(value) => {
                span = Some(value.span());
                current = value.get_ref();
            }
            None => break,
        }
    }
    span
}

/// Byte span of the value at `key` when the document sets that very key.
pub(crate) fn span_of_exact_key(root: &DeValue<'_>, key: &str) -> Option<Range<usize>> {
    let mut current = root;
    let mut span = None;
    for step in steps_of(key)? {
        let next = match step {
            Step::Key(name) => current.get(name),
            Step::Index(i) => current.get(i),
        }?;
        span = Some(next.span());
        current = next.get_ref();
    }
    span
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_include_and_exclude_their_ends_as_stated() {
        let half_open = Limits::from_below(0.0, 360.0, "deg");
        assert!(half_open.contains(0.0) && !half_open.contains(360.0));
        let left_open = Limits::above_to(0.0, 50.0, "m");
        assert!(!left_open.contains(0.0) && left_open.contains(50.0));
        assert!(!Limits::finite("").contains(f64::NAN));
        assert!(!Limits::at_least(0.0, "").contains(f64::INFINITY));
        assert_eq!(half_open.to_string(), "0 <= x < 360 deg");
        assert_eq!(left_open.to_string(), "0 < x <= 50 m");
        assert_eq!(Limits::finite("deg/s").to_string(), "x finite deg/s");
        assert_eq!(
            Limits::closed(1e-6, 1e7, "kg").to_string(),
            "1e-6 <= x <= 1e7 kg"
        );
        assert_eq!(Number(1e308).to_string(), "1e308");
        assert_eq!(Number(-3.14e7).to_string(), "-3.14e7");
        assert_eq!(Number(86000.0).to_string(), "86000");
        assert_eq!(Number(0.0).to_string(), "0");
    }

    #[test]
    fn line_and_column_count_lines_and_characters() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_and_column(text, 0), Some((1, 1)));
        let offset = text.find('=').unwrap();
        assert_eq!(line_and_column(text, offset), Some((1, 3)));
        let offset = text.rfind('=').unwrap();
        assert_eq!(line_and_column(text, offset), Some((2, 4)));
        assert_eq!(line_and_column(text, 1000), None);
    }

    #[test]
    fn key_lookup_walks_tables_and_arrays() {
        let text = "[env]\ngusts = [{ s = 1 }, { s = 22 }]\n";
        let table = toml::de::DeTable::parse(text).unwrap();
        let root = DeValue::Table(table.into_inner());
        let span = span_of_key(&root, "env.gusts[1].s").unwrap();
        assert_eq!(&text[span], "22");
        // A missing key falls back to its deepest existing parent.
        let span = span_of_key(&root, "env.gusts[1].t").unwrap();
        assert_eq!(&text[span], "{ s = 22 }");
        assert!(span_of_key(&root, "nowhere").is_none());
        assert!(span_of_key(&root, "env.gusts[x]").is_none());
    }
}
