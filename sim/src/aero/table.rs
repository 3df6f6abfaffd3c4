//! Tabulated airfoil polars: [`PolarTable`].
//!
//! CSV format: a header naming the columns `alpha_deg`, `cl`, `cd` and
//! optionally `re` (chord Reynolds number), any order, extra columns ignored,
//! `#` starts a comment line. With `re`, the rows of one Reynolds number form
//! one contiguous polar. Every polar must run from exactly -180 to 180 deg
//! with strictly increasing angles (non-uniform spacing allowed).
//!
//! Lookup: alpha is linear-interpolated on the polar's own nodes, found in
//! O(1) on average through a uniform bucket index built at load time; Re is
//! interpolated linearly in ln(Re) between the two bracketing polars and
//! clamped to the first/last polar outside the table ([`PolarTable::re_range`]
//! tells the caller when that happens).
//!
//! When every polar has the same alpha nodes (the generated database does),
//! a packed grid serves the lookup instead (module `grid`): O(1) bucket
//! location on both axes, a fast ln (within a few ulp of `f64::ln`) and one alpha weight for both polars.
//! Values at the nodes are reproduced exactly either way.

use std::f64::consts::PI;
use std::path::Path;

use super::grid::{GridPolar, SharedGrid};
use super::{AeroError, SectionCoefficients, SectionModel, wrap_angle_rad};

/// Tolerance on the -180/180 deg end nodes, deg.
const END_TOLERANCE_DEG: f64 = 1e-6;

/// One linear piece of a polar, between two nodes.
#[derive(Clone, Copy, Debug)]
struct Segment {
    alpha_lo_rad: f64,
    alpha_hi_rad: f64,
    inv_width_per_rad: f64,
    cl_lo: f64,
    cl_hi: f64,
    cd_lo: f64,
    cd_hi: f64,
}

impl Segment {
    /// Linear interpolation, written so that both end nodes come out exactly.
    #[inline]
    fn eval(&self, alpha_rad: f64) -> (f64, f64) {
        let t = (alpha_rad - self.alpha_lo_rad) * self.inv_width_per_rad;
        let s = 1.0 - t;
        (
            self.cl_lo * s + self.cl_hi * t,
            self.cd_lo * s + self.cd_hi * t,
        )
    }
}

/// One alpha polar at one Reynolds number, with its bucket index.
#[derive(Clone, Debug)]
struct Polar {
    re: Option<f64>,
    segments: Vec<Segment>,
    /// For each uniform bucket over (-pi, pi], the segment holding its start.
    bucket_first_segment: Vec<u32>,
    inv_bucket_width_per_rad: f64,
    /// When the nodes are equally spaced: 1 / spacing and the (cl, cd) of every
    /// node, so a lookup is one multiply, one index and two adjacent loads.
    uniform: Option<UniformNodes>,
}

/// Equally spaced nodes over [-pi, pi], packed for lookup.
#[derive(Clone, Debug)]
struct UniformNodes {
    inv_step_per_rad: f64,
    cl_cd: Vec<[f64; 2]>,
}

impl UniformNodes {
    #[inline(always)]
    fn eval(&self, alpha_rad: f64) -> (f64, f64) {
        let x = (alpha_rad + PI) * self.inv_step_per_rad;
        // `as usize` saturates (NaN -> 0); the last node pair serves x at pi.
        let i = (x as usize).min(self.cl_cd.len() - 2);
        let w = (x - i as f64).clamp(0.0, 1.0);
        let [cl0, cd0] = self.cl_cd[i];
        let [cl1, cd1] = self.cl_cd[i + 1];
        (cl0 + w * (cl1 - cl0), cd0 + w * (cd1 - cd0))
    }
}

impl Polar {
    /// Builds segments and the bucket index from validated nodes
    /// (first = -pi, last = pi, strictly increasing).
    fn new(re: Option<f64>, nodes: &[(f64, f64, f64)]) -> Self {
        let segments: Vec<Segment> = nodes
            .windows(2)
            .map(|w| Segment {
                alpha_lo_rad: w[0].0,
                alpha_hi_rad: w[1].0,
                inv_width_per_rad: 1.0 / (w[1].0 - w[0].0),
                cl_lo: w[0].1,
                cl_hi: w[1].1,
                cd_lo: w[0].2,
                cd_hi: w[1].2,
            })
            .collect();
        let bucket_count = (2 * segments.len()).max(16);
        let bucket_width_rad = 2.0 * PI / bucket_count as f64;
        let mut bucket_first_segment = Vec::with_capacity(bucket_count);
        let mut seg = 0usize;
        for k in 0..bucket_count {
            let start_rad = -PI + k as f64 * bucket_width_rad;
            while seg + 1 < segments.len() && segments[seg].alpha_hi_rad <= start_rad {
                seg += 1;
            }
            bucket_first_segment.push(seg as u32);
        }
        let mean_width_rad = 2.0 * PI / segments.len() as f64;
        let uniform = segments
            .iter()
            .all(|s| ((s.alpha_hi_rad - s.alpha_lo_rad) / mean_width_rad - 1.0).abs() < 1e-9);
        Self {
            re,
            segments,
            bucket_first_segment,
            inv_bucket_width_per_rad: 1.0 / bucket_width_rad,
            uniform: uniform.then(|| UniformNodes {
                inv_step_per_rad: 1.0 / mean_width_rad,
                cl_cd: nodes.iter().map(|n| [n.1, n.2]).collect(),
            }),
        }
    }

    /// (cl, cd) at `alpha_rad` in [-pi, pi].
    #[inline(always)]
    fn eval(&self, alpha_rad: f64) -> (f64, f64) {
        let last_segment = self.segments.len() - 1;
        if let Some(uniform) = &self.uniform {
            return uniform.eval(alpha_rad);
        }
        let last_bucket = self.bucket_first_segment.len() - 1;
        // `as usize` saturates (NaN -> 0), so no index can go out of range.
        let bucket = (((alpha_rad + PI) * self.inv_bucket_width_per_rad) as usize).min(last_bucket);
        let mut i = self.bucket_first_segment[bucket] as usize;
        if i > 0 && alpha_rad < self.segments[i].alpha_lo_rad {
            i -= 1; // rounding at a bucket edge
        }
        while i < last_segment && alpha_rad >= self.segments[i].alpha_hi_rad {
            i += 1;
        }
        self.segments[i].eval(alpha_rad)
    }
}

/// Airfoil polars tabulated over -180..180 deg at one or more Reynolds numbers.
#[derive(Clone, Debug)]
pub struct PolarTable {
    /// Sorted by increasing Re.
    polars: Vec<Polar>,
    /// ln(Re) of each polar (empty when the table has no Re dependence).
    ln_re: Vec<f64>,
    /// 1 / (ln Re[j+1] - ln Re[j]).
    inv_ln_re_step: Vec<f64>,
    /// The fast bilinear path when all polars share one alpha grid.
    grid: Option<SharedGrid>,
}

/// Nodes of one in-memory polar: `(alpha_rad, cl, cd)`, increasing alpha.
pub type PolarNodes = Vec<(f64, f64, f64)>;

/// Rows grouped into polars by Reynolds number (`None`: no `re` column).
type RowGroups = Vec<(Option<f64>, Vec<Row>)>;

/// One parsed data row before grouping.
struct Row {
    line: u64,
    alpha_rad: f64,
    alpha_deg: f64,
    cl: f64,
    cd: f64,
}

fn polar_label(re: Option<f64>) -> String {
    match re {
        Some(re) => format!("the polar at Re {re}"),
        None => "the single polar".to_string(),
    }
}

/// Validates one polar's rows (sorted, unique, full circle); its nodes with
/// the end angles set to exactly -pi and pi.
fn polar_nodes(origin: &str, re: Option<f64>, rows: &[Row]) -> Result<PolarNodes, AeroError> {
    if rows.len() < 2 {
        return Err(AeroError::TooFewRows {
            origin: origin.to_string(),
            polar: polar_label(re),
            rows: rows.len(),
        });
    }
    for w in rows.windows(2) {
        if w[1].alpha_deg == w[0].alpha_deg {
            return Err(AeroError::DuplicateAlpha {
                origin: origin.to_string(),
                line: w[1].line,
                polar: polar_label(re),
                alpha_deg: w[1].alpha_deg,
            });
        }
        if w[1].alpha_deg < w[0].alpha_deg {
            return Err(AeroError::UnsortedAlpha {
                origin: origin.to_string(),
                line: w[1].line,
                polar: polar_label(re),
                alpha_deg: w[1].alpha_deg,
                previous_deg: w[0].alpha_deg,
            });
        }
    }
    let first_deg = rows[0].alpha_deg;
    let last_deg = rows[rows.len() - 1].alpha_deg;
    if (first_deg + 180.0).abs() > END_TOLERANCE_DEG || (last_deg - 180.0).abs() > END_TOLERANCE_DEG
    {
        return Err(AeroError::IncompleteCoverage {
            origin: origin.to_string(),
            polar: polar_label(re),
            min_deg: first_deg,
            max_deg: last_deg,
        });
    }
    let mut nodes: Vec<(f64, f64, f64)> = rows.iter().map(|r| (r.alpha_rad, r.cl, r.cd)).collect();
    let n = nodes.len();
    nodes[0].0 = -PI;
    nodes[n - 1].0 = PI;
    Ok(nodes)
}

/// Checks a coefficient row for finiteness, cd >= 0.
fn check_row_values(origin: &str, row: &Row) -> Result<(), AeroError> {
    for (column, value) in [("alpha_deg", row.alpha_deg), ("cl", row.cl), ("cd", row.cd)] {
        if !value.is_finite() {
            return Err(AeroError::NonFinite {
                origin: origin.to_string(),
                line: row.line,
                column,
                text: value.to_string(),
            });
        }
    }
    if row.cd < 0.0 {
        return Err(AeroError::NegativeDrag {
            origin: origin.to_string(),
            line: row.line,
            cd: row.cd,
        });
    }
    Ok(())
}

fn check_reynolds(origin: &str, line: u64, re: f64) -> Result<(), AeroError> {
    if !re.is_finite() {
        return Err(AeroError::NonFinite {
            origin: origin.to_string(),
            line,
            column: "re",
            text: re.to_string(),
        });
    }
    if re <= 0.0 {
        return Err(AeroError::NonPositiveReynolds {
            origin: origin.to_string(),
            line,
            re,
        });
    }
    Ok(())
}

/// Splits rows into contiguous Re groups; a Re seen before is an error.
fn group_by_reynolds(origin: &str, rows: Vec<(Option<f64>, Row)>) -> Result<RowGroups, AeroError> {
    let mut groups: RowGroups = Vec::new();
    for (re, row) in rows {
        match groups.last_mut() {
            Some((current, members)) if *current == re => members.push(row),
            _ => {
                if groups.iter().any(|(seen, _)| *seen == re) {
                    return Err(AeroError::DuplicateReynolds {
                        origin: origin.to_string(),
                        line: row.line,
                        re: re.unwrap_or(f64::NAN),
                    });
                }
                groups.push((re, vec![row]));
            }
        }
    }
    Ok(groups)
}

fn parse_field(
    origin: &str,
    line: u64,
    column: &'static str,
    text: &str,
) -> Result<f64, AeroError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(AeroError::NonFinite {
            origin: origin.to_string(),
            line,
            column,
            text: text.to_string(),
        }),
    }
}

fn column_index(
    origin: &str,
    headers: &csv::StringRecord,
    column: &'static str,
) -> Result<usize, AeroError> {
    headers
        .iter()
        .position(|h| h == column)
        .ok_or_else(|| AeroError::MissingColumn {
            origin: origin.to_string(),
            column,
        })
}

fn csv_error(origin: &str, err: &csv::Error) -> AeroError {
    AeroError::Csv {
        origin: origin.to_string(),
        line: err.position().map_or(0, |p| p.line()),
        message: err.to_string(),
    }
}

impl PolarTable {
    /// Loads a table from a CSV file (see the module doc for the format).
    pub fn from_csv_path(path: &Path) -> Result<Self, AeroError> {
        let text = std::fs::read_to_string(path).map_err(|source| AeroError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parses a table from CSV text; `origin` (a path or label) prefixes errors.
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Self, AeroError> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let headers = reader.headers().map_err(|e| csv_error(origin, &e))?.clone();
        let i_alpha = column_index(origin, &headers, "alpha_deg")?;
        let i_cl = column_index(origin, &headers, "cl")?;
        let i_cd = column_index(origin, &headers, "cd")?;
        let i_re = headers.iter().position(|h| h == "re");
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| csv_error(origin, &e))?;
            let line = record.position().map_or(0, |p| p.line());
            let field = |i: usize| record.get(i).unwrap_or("");
            let alpha_deg = parse_field(origin, line, "alpha_deg", field(i_alpha))?;
            let row = Row {
                line,
                alpha_rad: alpha_deg.to_radians(),
                alpha_deg,
                cl: parse_field(origin, line, "cl", field(i_cl))?,
                cd: parse_field(origin, line, "cd", field(i_cd))?,
            };
            check_row_values(origin, &row)?;
            let re = match i_re {
                Some(i) => {
                    let re = parse_field(origin, line, "re", field(i))?;
                    check_reynolds(origin, line, re)?;
                    Some(re)
                }
                None => None,
            };
            rows.push((re, row));
        }
        Self::from_rows(origin, rows)
    }

    /// Builds a table from in-memory polars: `(reynolds, [(alpha_rad, cl, cd)])`,
    /// each polar from -pi to pi with strictly increasing alpha. Error line
    /// numbers are 1-based row indices within the polar.
    pub fn from_polars(polars: Vec<(f64, PolarNodes)>) -> Result<Self, AeroError> {
        let origin = "in-memory polars";
        let mut rows = Vec::new();
        let mut seen_re: Vec<f64> = Vec::with_capacity(polars.len());
        for (re, nodes) in polars {
            check_reynolds(origin, 0, re)?;
            if seen_re.contains(&re) {
                return Err(AeroError::DuplicateReynolds {
                    origin: origin.to_string(),
                    line: 0,
                    re,
                });
            }
            seen_re.push(re);
            for (k, (alpha_rad, cl, cd)) in nodes.into_iter().enumerate() {
                let row = Row {
                    line: k as u64 + 1,
                    alpha_rad,
                    alpha_deg: alpha_rad.to_degrees(),
                    cl,
                    cd,
                };
                check_row_values(origin, &row)?;
                rows.push((Some(re), row));
            }
        }
        Self::from_rows(origin, rows)
    }

    fn from_rows(origin: &str, rows: Vec<(Option<f64>, Row)>) -> Result<Self, AeroError> {
        let groups = group_by_reynolds(origin, rows)?;
        if groups.is_empty() {
            return Err(AeroError::Empty {
                origin: origin.to_string(),
            });
        }
        let mut nodes = groups
            .iter()
            .map(|(re, rows)| polar_nodes(origin, *re, rows).map(|n| (*re, n)))
            .collect::<Result<Vec<_>, _>>()?;
        nodes.sort_by(|a, b| a.0.unwrap_or(0.0).total_cmp(&b.0.unwrap_or(0.0)));
        let polars: Vec<Polar> = nodes.iter().map(|(re, n)| Polar::new(*re, n)).collect();
        let ln_re: Vec<f64> = polars.iter().filter_map(|p| p.re.map(f64::ln)).collect();
        let inv_ln_re_step = ln_re.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let packed: Vec<GridPolar<'_>> = nodes
            .iter()
            .map(|(re, n)| (re.unwrap_or(1.0), n.as_slice()))
            .collect();
        Ok(Self {
            polars,
            ln_re,
            inv_ln_re_step,
            grid: SharedGrid::new(&packed),
        })
    }

    /// Reynolds numbers covered, `(lowest, highest)`; `None` for a table without
    /// an `re` column (Re-independent). Outside this range lookups use the
    /// nearest polar (clamped): the caller should warn.
    pub fn re_range(&self) -> Option<(f64, f64)> {
        let first = self.polars.first()?.re?;
        let last = self.polars.last()?.re?;
        Some((first, last))
    }

    /// True if `reynolds` lies inside [`Self::re_range`] (or the table is
    /// Re-independent), i.e. the lookup is not clamped.
    pub fn is_re_in_range(&self, reynolds: f64) -> bool {
        self.re_range()
            .is_none_or(|(lo, hi)| reynolds >= lo && reynolds <= hi)
    }

    /// Reynolds numbers of the polars, increasing (empty if Re-independent).
    pub fn reynolds_numbers(&self) -> Vec<f64> {
        self.polars.iter().filter_map(|p| p.re).collect()
    }

    /// (cl, cd) at `alpha_rad` (wrapped) and `reynolds`, as a tuple.
    #[inline(always)]
    fn lookup(&self, alpha_rad: f64, reynolds: f64) -> (f64, f64) {
        match &self.grid {
            Some(grid) if alpha_rad > -PI && alpha_rad <= PI => grid.eval(alpha_rad, reynolds),
            _ => self.lookup_cold(alpha_rad, reynolds),
        }
    }

    /// [`Self::lookup`] off the fast path (an angle to wrap, or polars on
    /// different alpha grids): out of line, so that the fast path needs no
    /// stack frame.
    #[cold]
    #[inline(never)]
    fn lookup_cold(&self, alpha_rad: f64, reynolds: f64) -> (f64, f64) {
        let a = wrap_angle_rad(alpha_rad);
        match &self.grid {
            Some(grid) => grid.eval(a, reynolds),
            None => self.lookup_polars(a, reynolds),
        }
    }

    /// (cl, cd) at `a` in (-pi, pi] from the per-polar segments (the general
    /// path, for polars on different alpha grids).
    fn lookup_polars(&self, a: f64, reynolds: f64) -> (f64, f64) {
        let n = self.polars.len();
        // NaN or non-positive Re falls to the lowest polar too (never NaN out).
        if n == 1 || reynolds.is_nan() || reynolds <= self.polars[0].re.unwrap_or(f64::INFINITY) {
            return self.polars[0].eval(a);
        }
        let ln_re = reynolds.ln();
        if ln_re >= self.ln_re[n - 1] {
            return self.polars[n - 1].eval(a);
        }
        let mut j = 0;
        while ln_re >= self.ln_re[j + 1] {
            j += 1;
        }
        let w = (ln_re - self.ln_re[j]) * self.inv_ln_re_step[j];
        let (cl0, cd0) = self.polars[j].eval(a);
        let (cl1, cd1) = self.polars[j + 1].eval(a);
        (cl0 + w * (cl1 - cl0), cd0 + w * (cd1 - cd0))
    }
}

impl SectionModel for PolarTable {
    /// [`PolarTable::re_range`] for a table of two or more polars; `None`
    /// for a single polar, which is Re-independent by construction (it is
    /// used at every Re, e.g. a closed form sampled by [`super::tabulate`]).
    fn reynolds_range(&self) -> Option<(f64, f64)> {
        if self.polars.len() < 2 {
            return None;
        }
        self.re_range()
    }

    #[inline]
    fn coefficients(&self, alpha_rad: f64, reynolds: f64) -> SectionCoefficients {
        let (cl, cd) = self.lookup(alpha_rad, reynolds);
        SectionCoefficients { cl, cd }
    }

    fn coefficients_batch(
        &self,
        alpha_rad: &[f64],
        reynolds: &[f64],
        out: &mut [SectionCoefficients],
    ) {
        if let Some(grid) = &self.grid {
            for ((o, &a), &re) in out.iter_mut().zip(alpha_rad).zip(reynolds) {
                let (cl, cd) = if a > -PI && a <= PI {
                    grid.eval(a, re)
                } else {
                    self.lookup_cold(a, re)
                };
                *o = SectionCoefficients { cl, cd };
            }
        } else {
            for ((o, &a), &re) in out.iter_mut().zip(alpha_rad).zip(reynolds) {
                let (cl, cd) = self.lookup(a, re);
                *o = SectionCoefficients { cl, cd };
            }
        }
    }
}
