//! The fast path of [`super::PolarTable`]: every polar on the SAME alpha
//! nodes, so one lookup locates the alpha segment once and interpolates the
//! two bracketing polars with one weight (bilinear in alpha and ln Re).
//!
//! Both axes are located in O(1) without a search, through buckets that hold
//! at most one node each: the segment is the bucket's first segment plus one
//! if the query lies at or past that node (a compare, no branch). Alpha
//! buckets are uniform, centred on multiples of a width no larger than the
//! smallest node spacing, and found by rounding (an add of a magic constant,
//! no float-to-int conversion); the index is built with that same rounding,
//! so it is exact for every query. Re buckets are keyed by the bits of Re
//! (exponent and top 6 mantissa bits, 64 per octave), so locating needs no
//! logarithm; each Re bucket also carries `1 / c` and `ln c` of its centre
//! `c`, and the weight in ln Re uses `ln Re = ln c + ln(1 + r)`,
//! `r = Re / c - 1`, |r| <= 1/129, summed to r^6 (truncation error < 3e-16:
//! within a few ulp of `f64::ln`). The knots' ln come from the same formula.
//!
//! Every node starts a segment on both axes (the last node of each axis a
//! weight-0 segment of its own, over a padded copy of the last node or
//! polar), so a node is always met with weight exactly 0 and both
//! interpolations are `a + t (b - a)` (one multiply-add each): node values
//! come out exactly. Values stay f64: the tests demand exact nodes and
//! agreement with an f64 reference to 1e-12, which f32 storage would break.

/// Largest bucket count built for the alpha axis (memory bound: 16 bytes each).
const MAX_BUCKETS: usize = 1 << 16;

/// 1.5 * 2^52: adding it to a float `u` in [0, 2^31) rounds `u` to the
/// nearest integer, which then sits in the low 32 bits of the sum's bits
/// (one add and one move, no saturating float-to-int conversion).
const ROUND_TO_INT_MAGIC: f64 = 6_755_399_441_055_744.0;

/// One bucket: the segment holding its smallest coordinate and the knot
/// (other than the first) inside it, if any.
#[derive(Clone, Copy, Debug)]
struct Bucket {
    /// The knot whose bucket this is (infinite if none): queries at or past
    /// it lie in segment `first + 1`.
    split: f64,
    /// Segment of the bucket's queries below `split`.
    first: u32,
}

/// Knots of the alpha axis with their O(1) uniform bucket index.
///
/// Buckets are centred on `origin + k w` (`k` = 0, 1, ...) and found by
/// rounding `(x - origin) / w` to the nearest integer. The index is built
/// by applying that same rounding to the knots, so it is exact for every
/// query whatever the rounding: the bucket number is monotonic in `x`, so
/// every knot of a lower bucket lies at or below `x` and every knot of a
/// higher one above it; only a knot in `x`'s own bucket needs the compare.
#[derive(Clone, Debug)]
struct Axis {
    origin: f64,
    inv_bucket_width: f64,
    buckets: Vec<Bucket>,
    /// Per segment: start coordinate and 1 / width; one segment per knot,
    /// the last one (from the last knot on) with 0.
    segments: Vec<[f64; 2]>,
}

impl Axis {
    /// Index over strictly increasing `knots` (at least 2); `None` if the
    /// knots are too unevenly spaced for [`MAX_BUCKETS`] buckets.
    fn new(knots: &[f64]) -> Option<Self> {
        let span = knots.last()? - knots.first()?;
        let min_spacing = knots
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let intervals = (span / min_spacing).round();
        if !(intervals.is_finite() && intervals >= 1.0) {
            return None;
        }
        // Rounding may put two close knots in one bucket: then halve the width.
        let mut intervals = intervals as usize;
        while intervals < MAX_BUCKETS {
            if let Some(axis) = Self::with_intervals(knots, intervals) {
                return Some(axis);
            }
            intervals *= 2;
        }
        None
    }

    /// The index with buckets `span / intervals` wide, or `None` if two
    /// interior knots fall in one bucket.
    fn with_intervals(knots: &[f64], intervals: usize) -> Option<Self> {
        let origin = knots[0];
        let span = knots[knots.len() - 1] - origin;
        let mut axis = Self {
            origin,
            inv_bucket_width: intervals as f64 / span,
            buckets: vec![
                Bucket {
                    split: f64::INFINITY,
                    first: 0,
                };
                intervals + 1
            ],
            segments: knots
                .windows(2)
                .map(|w| [w[0], 1.0 / (w[1] - w[0])])
                .chain([[knots[knots.len() - 1], 0.0]])
                .collect(),
        };
        // Knot k >= 1 starts segment k (the last knot a weight-0 segment of
        // its own, so that every knot has weight exactly 0).
        let interior = &knots[1..];
        let homes: Vec<usize> = interior.iter().map(|&x| axis.bucket_index(x)).collect();
        if homes.windows(2).any(|w| w[1] <= w[0]) {
            return None;
        }
        let mut below = 0usize; // knots after the first in lower buckets
        for (b, bucket) in axis.buckets.iter_mut().enumerate() {
            while below < homes.len() && homes[below] < b {
                below += 1;
            }
            bucket.first = u32::try_from(below).ok()?;
            if homes.get(below) == Some(&b) {
                bucket.split = interior[below];
            }
        }
        Some(axis)
    }

    /// Bucket number of `x`: `(x - origin) / w` rounded to nearest (in
    /// range for `x` inside the knots; any number for other inputs).
    #[inline(always)]
    fn bucket_index(&self, x: f64) -> usize {
        let u = (x - self.origin) * self.inv_bucket_width;
        (u + ROUND_TO_INT_MAGIC).to_bits() as u32 as usize
    }

    /// Bucket `index`, or the last bucket for an index past the end (NaN or
    /// a coordinate outside the knots: the result is then meaningless, but
    /// no index fails).
    #[inline(always)]
    fn bucket(&self, index: usize) -> Bucket {
        match self.buckets.get(index) {
            Some(bucket) => *bucket,
            None => self.buckets.last().copied().unwrap_or(Bucket {
                split: f64::INFINITY,
                first: 0,
            }),
        }
    }

    /// Segment index and weight in it (0 at its start, 1 at its end) of `x`
    /// inside the knot range.
    #[inline(always)]
    fn locate(&self, x: f64) -> (usize, f64) {
        let bucket = self.bucket(self.bucket_index(x));
        let i = bucket.first as usize + usize::from(x >= bucket.split);
        let [start, inv_width] = self.segments[i];
        (i, (x - start) * inv_width)
    }
}

/// From segment `seg` on, the segment of `knots` holding `start` (the last
/// one for `start` past the end) and the knot where the next one begins
/// (infinite for the last).
fn segment_from(knots: &[f64], mut seg: usize, start: f64) -> (usize, f64) {
    let last_segment = knots.len().saturating_sub(2);
    while seg < last_segment && knots[seg + 1] <= start {
        seg += 1;
    }
    let split = if seg < last_segment {
        knots[seg + 1]
    } else {
        f64::INFINITY
    };
    (seg, split)
}

/// Largest |cl| or |cd| the grid takes (beyond, the general path serves):
/// far above any coefficient, low enough that differences cannot overflow.
const MAX_GRID_VALUE: f64 = 1e300;

/// One polar for [`SharedGrid::new`]: its Re and its `(alpha_rad, cl, cd)` nodes.
pub(super) type GridPolar<'a> = (f64, &'a [(f64, f64, f64)]);

/// Mantissa bits of Re that, with its exponent, index the Re buckets: 64 per
/// octave, so two table Re values must differ by more than 1/64 octave
/// (about 1.1 %) for the fast path.
const RE_BUCKET_MANTISSA_BITS: u32 = 6;

/// Bucket key of a positive Re: its exponent and top mantissa bits, a
/// monotonic piecewise-linear log2 (no arithmetic, a shift of the bits).
#[inline(always)]
fn re_key(reynolds: f64) -> usize {
    (reynolds.to_bits() >> (52 - RE_BUCKET_MANTISSA_BITS)) as usize
}

/// One Re bucket: the segment of its smallest Re, the knot inside it (if
/// any) and the centre `c` of its Re interval.
#[derive(Clone, Copy, Debug)]
struct ReBucket {
    /// Re at which segment `first + 1` starts (infinite for the last).
    split: f64,
    /// 1 / c.
    inv_centre: f64,
    /// ln c.
    ln_centre: f64,
    /// Segment holding the bucket's smallest Re.
    first: u32,
}

impl ReBucket {
    /// ln `reynolds` for a Re inside this bucket (|Re / c - 1| <= 1/129).
    #[inline(always)]
    fn ln(&self, reynolds: f64) -> f64 {
        let r = reynolds.mul_add(self.inv_centre, -1.0);
        // ln(1 + r) = r (1 - r/2 + r^2/3 - r^3/4 + r^4/5 - r^5/6), Estrin's scheme.
        let r2 = r * r;
        let a = r.mul_add(-0.5, 1.0);
        let b = r.mul_add(-0.25, 1.0 / 3.0);
        let c = r.mul_add(-1.0 / 6.0, 0.2);
        let p = r2.mul_add(r2.mul_add(c, b), a);
        r.mul_add(p, self.ln_centre)
    }
}

/// Stand-in for a bucket of an empty axis (never built: an axis has a knot).
const OUT_OF_RANGE_BUCKET: ReBucket = ReBucket {
    split: f64::INFINITY,
    inv_centre: 0.0,
    ln_centre: 0.0,
    first: 0,
};

/// The Re axis: buckets keyed by the bits of Re (no log needed to locate),
/// and ln Re per segment for the weight.
#[derive(Clone, Debug)]
struct ReAxis {
    key_lo: usize,
    buckets: Vec<ReBucket>,
    /// Per segment: ln Re at its start and 1 / its width in ln Re; one
    /// segment per knot, the last one (from the highest knot up) with 0.
    ln_segments: Vec<[f64; 2]>,
}

impl ReAxis {
    /// Index over strictly increasing positive normal `knots`; `None` if two
    /// lie in one bucket.
    fn new(knots: &[f64]) -> Option<Self> {
        let keys: Vec<usize> = knots.iter().map(|&re| re_key(re)).collect();
        if keys.windows(2).any(|w| w[1] <= w[0]) || knots.iter().any(|re| !re.is_normal()) {
            return None;
        }
        let (key_lo, key_hi) = (*keys.first()?, *keys.last()?);
        let shift = 52 - RE_BUCKET_MANTISSA_BITS;
        // The highest knot starts a segment of its own, [Re_hi, inf) with
        // weight 0, so that every knot is a segment start (weight exactly 0).
        let mut starts = knots.to_vec();
        starts.push(f64::INFINITY);
        let mut seg = 0usize;
        let mut buckets = Vec::with_capacity(key_hi - key_lo + 1);
        for key in key_lo..=key_hi {
            let start = f64::from_bits((key as u64) << shift);
            let end = f64::from_bits(((key as u64) + 1) << shift);
            let split;
            (seg, split) = segment_from(&starts, seg, start);
            let centre = 0.5 * (start + end);
            buckets.push(ReBucket {
                split,
                inv_centre: 1.0 / centre,
                ln_centre: centre.ln(),
                first: u32::try_from(seg).ok()?,
            });
        }
        let mut axis = Self {
            key_lo,
            buckets,
            ln_segments: Vec::new(),
        };
        let ln_knots: Vec<f64> = knots.iter().map(|&re| axis.ln(re)).collect();
        axis.ln_segments = ln_knots
            .windows(2)
            .map(|w| [w[0], 1.0 / (w[1] - w[0])])
            .chain([[ln_knots[ln_knots.len() - 1], 0.0]])
            .collect();
        Some(axis)
    }

    /// The bucket of `reynolds` (inside the knot range, which the caller's
    /// clamp guarantees; outside it the last bucket, so no index can fail).
    #[inline(always)]
    fn bucket(&self, reynolds: f64) -> &ReBucket {
        let index = re_key(reynolds).wrapping_sub(self.key_lo);
        match self.buckets.get(index) {
            Some(bucket) => bucket,
            None => self.buckets.last().unwrap_or(&OUT_OF_RANGE_BUCKET),
        }
    }

    /// ln `reynolds` (inside the knot range), within a few ulp of `f64::ln`.
    fn ln(&self, reynolds: f64) -> f64 {
        self.bucket(reynolds).ln(reynolds)
    }

    /// Segment and weight of `reynolds` inside the knot range.
    #[inline(always)]
    fn locate(&self, reynolds: f64) -> (usize, f64) {
        let bucket = self.bucket(reynolds);
        let j = bucket.first as usize + usize::from(reynolds >= bucket.split);
        let [start, inv_width] = self.ln_segments[j];
        (j, (bucket.ln(reynolds) - start) * inv_width)
    }
}

/// Polars sharing one alpha grid, packed for bilinear lookup.
#[derive(Clone, Debug)]
pub(super) struct SharedGrid {
    alpha: Axis,
    re: ReAxis,
    reynolds_lo: f64,
    reynolds_hi: f64,
    /// `(cl, cd)` of node `i` of polar `j` at `j * (nodes + 1) + i`: each
    /// polar ends with a copy of its last node (the far end of the last
    /// alpha segment, which has weight 0) and, with two or more polars, a
    /// copy of the last polar follows (the same for the last Re segment).
    values: Vec<[f64; 2]>,
    /// Offset between adjacent polars (0 for a single polar). u32, as the
    /// index arithmetic: with fewer than 2^32 values the corner indexes
    /// cannot overflow, which leaves one bounds check for the four corners.
    re_stride: u32,
}

impl SharedGrid {
    /// Packs `polars` = `(Re, nodes)` sorted by increasing Re, all with the
    /// same alpha nodes from -pi to pi. `None` if the alpha nodes differ or an
    /// axis is too uneven for the bucket index (the caller falls back).
    pub(super) fn new(polars: &[GridPolar<'_>]) -> Option<Self> {
        let (_, first) = polars.first()?;
        let alpha_knots: Vec<f64> = first.iter().map(|n| n.0).collect();
        let same_grid = polars.iter().all(|(_, nodes)| {
            nodes.len() == alpha_knots.len()
                && nodes.iter().zip(&alpha_knots).all(|(n, a)| n.0 == *a)
        });
        if !same_grid || alpha_knots.len() < 2 {
            return None;
        }
        let re_knots: Vec<f64> = polars.iter().map(|(re, _)| *re).collect();
        let padded = polars
            .iter()
            .chain(polars.last().filter(|_| polars.len() > 1));
        let values: Vec<[f64; 2]> = padded
            .flat_map(|(_, nodes)| nodes.iter().chain(nodes.last()).map(|n| [n.1, n.2]))
            .collect();
        // Differences of values must not overflow (a + t (b - a) with t = 0).
        if values.iter().flatten().any(|v| v.abs() > MAX_GRID_VALUE) {
            return None;
        }
        u32::try_from(values.len()).ok()?;
        Some(Self {
            alpha: Axis::new(&alpha_knots)?,
            re: ReAxis::new(&re_knots)?,
            reynolds_lo: polars[0].0,
            reynolds_hi: polars[polars.len() - 1].0,
            values,
            re_stride: if polars.len() > 1 {
                u32::try_from(alpha_knots.len() + 1).ok()?
            } else {
                0
            },
        })
    }

    /// `(cl, cd)` at `alpha_rad` in [-pi, pi] and `reynolds` clamped to the
    /// table (NaN and non-positive Re give the lowest polar).
    #[inline(always)]
    pub(super) fn eval(&self, alpha_rad: f64, reynolds: f64) -> (f64, f64) {
        let (i, ta) = self.alpha.locate(alpha_rad);
        if self.re_stride == 0 {
            return self.eval_single_polar(i, ta);
        }
        // Two compares that compile to maxsd/minsd; NaN takes the lowest polar.
        let re = if reynolds > self.reynolds_lo {
            reynolds
        } else {
            self.reynolds_lo
        };
        let re = if re < self.reynolds_hi {
            re
        } else {
            self.reynolds_hi
        };
        let (j, tr) = self.re.locate(re);
        // j, i < 2^32 (bucket indexes are u32) and j * stride + i < values.len() < 2^32.
        let base = (j as u32)
            .wrapping_mul(self.re_stride)
            .wrapping_add(i as u32) as usize;
        let stride = self.re_stride as usize;
        // One bounds check for the four corners (no sum here can overflow).
        let quad = &self.values[base..base + stride + 2];
        let lo = lerp_pair(quad[0], quad[1], ta);
        let hi = lerp_pair(quad[stride], quad[stride + 1], ta);
        let [cl, cd] = lerp_pair(lo, hi, tr);
        (cl, cd)
    }

    /// `(cl, cd)` of a one-polar grid (no Re dependence) in segment `i` at
    /// weight `ta`.
    #[inline(always)]
    fn eval_single_polar(&self, i: usize, ta: f64) -> (f64, f64) {
        let pair = &self.values[i..i + 2];
        let [cl, cd] = lerp_pair(pair[0], pair[1], ta);
        (cl, cd)
    }
}

/// `a + t (b - a)` per component: one subtraction and one multiply-add,
/// exactly `a` at `t = 0`, which is the weight of every knot on both axes
/// (each knot starts a segment; the last one a weight-0 segment of its own).
#[inline(always)]
fn lerp_pair(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [t.mul_add(b[0] - a[0], a[0]), t.mul_add(b[1] - a[1], a[1])]
}

#[cfg(test)]
mod tests {
    use super::{Axis, ReAxis, SharedGrid};
    use std::f64::consts::PI;

    /// The built-in database's alpha grid (deg): 0.5 up to 25 and from 160,
    /// 1 to 50 and from 150, 2 in between; ends set to exactly -pi and pi.
    fn database_alpha_knots() -> Vec<f64> {
        let mut half_deg = vec![0.0];
        let mut a: f64 = 0.0;
        while a < 180.0 {
            a += if !(25.0..160.0).contains(&a) {
                0.5
            } else if !(50.0..150.0).contains(&a) {
                1.0
            } else {
                2.0
            };
            half_deg.push(a);
        }
        let mut knots: Vec<f64> = half_deg.iter().rev().map(|a| -a).collect();
        knots.extend(&half_deg[1..]);
        let mut knots: Vec<f64> = knots.iter().map(|a| a.to_radians()).collect();
        let n = knots.len();
        (knots[0], knots[n - 1]) = (-PI, PI);
        assert_eq!(n, 351, "the database grid has 351 nodes");
        knots
    }

    /// Strictly increasing, very unevenly spaced knots from -pi to pi.
    fn uneven_knots() -> Vec<f64> {
        let mut x: f64 = 0.3;
        let mut steps = Vec::new();
        for _ in 0..200 {
            x = (x * 9301.0 + 49297.0) % 233280.0;
            steps.push(1e-3 + (x / 233280.0).powi(4));
        }
        let total: f64 = steps.iter().sum();
        let mut knots = vec![-PI];
        for s in &steps[..steps.len() - 1] {
            knots.push(knots[knots.len() - 1] + 2.0 * PI * s / total);
        }
        knots.push(PI);
        knots
    }

    /// Knots placed where the bucket rounding is ambiguous: half-way between
    /// bucket centres, and one ulp either side of that.
    fn rounding_tie_knots() -> Vec<f64> {
        let w = 2.0 * PI / 64.0;
        let mut knots = vec![-PI];
        for k in (0..63).step_by(3) {
            let tie = |m: f64| -PI + (k as f64 + m) * w;
            knots.extend([tie(0.5), above(tie(1.5)), below(tie(2.5))]);
        }
        knots.retain(|&k| k < PI);
        knots.push(PI);
        knots.dedup();
        knots
    }

    fn above(x: f64) -> f64 {
        if x >= 0.0 {
            f64::from_bits(x.to_bits() + 1)
        } else {
            f64::from_bits(x.to_bits() - 1)
        }
    }

    fn below(x: f64) -> f64 {
        -above(-x)
    }

    /// Segment of `x` by linear search: the last knot at or below it.
    fn brute_force_segment(knots: &[f64], x: f64) -> usize {
        knots[1..].iter().filter(|&&k| k <= x).count()
    }

    #[test]
    fn alpha_buckets_find_the_segment_exactly_at_knots_beside_them_and_between() {
        for knots in [database_alpha_knots(), uneven_knots(), rounding_tie_knots()] {
            assert!(knots.windows(2).all(|w| w[0] < w[1]));
            let axis = Axis::new(&knots).expect("index");
            let last_segment = knots.len() - 1;
            for (k, &knot) in knots.iter().enumerate() {
                let mut probes = vec![knot];
                if k > 0 {
                    probes.push(below(knot));
                    probes.push(0.5 * (knots[k - 1] + knot));
                }
                if k < knots.len() - 1 {
                    probes.push(above(knot));
                }
                for x in probes {
                    let (i, t) = axis.locate(x);
                    assert_eq!(i, brute_force_segment(&knots, x), "x {x} near knot {k}");
                    assert!((-1e-12..=1.0 + 1e-12).contains(&t), "weight {t} at {x}");
                }
                // Every knot is the start of its segment, with weight exactly 0.
                assert_eq!(axis.locate(knot), (k.min(last_segment), 0.0));
            }
        }
    }

    #[test]
    fn alpha_lookups_outside_the_knots_or_nan_stay_in_range() {
        let axis = Axis::new(&database_alpha_knots()).expect("index");
        for x in [
            f64::NAN,
            -10.0,
            10.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1e300,
        ] {
            let (i, _) = axis.locate(x);
            assert!(i < axis.segments.len(), "{x}");
        }
    }

    #[test]
    fn alpha_knots_too_uneven_for_the_bucket_limit_are_refused() {
        assert!(Axis::new(&[-PI, -PI + 1e-9, PI]).is_none());
        assert!(Axis::new(&[-PI, 0.0, PI]).is_some());
    }

    #[test]
    fn bucket_logarithm_agrees_with_std_ln_to_a_few_ulp() {
        let axis = ReAxis::new(&[1e-3, 1e13]).expect("axis");
        let mut worst: f64 = 0.0;
        for k in 0..200_000 {
            let x = 10f64.powf(-3.0 + 16.0 * k as f64 / 200_000.0);
            worst = worst.max((axis.ln(x) - x.ln()).abs() / x.ln().abs().max(1.0));
        }
        assert!(worst < 1e-14, "worst relative error {worst}");
    }

    #[test]
    fn every_re_knot_starts_its_segment_with_weight_zero_even_the_highest() {
        let knots = [1e3, 2.15e3, 4.64e3, 1e4, 2.15e4, 1e5, 1e6, 1e7];
        let axis = ReAxis::new(&knots).expect("axis");
        for (j, &re) in knots.iter().enumerate() {
            assert_eq!(axis.locate(re), (j, 0.0), "Re {re}");
            if j + 1 < knots.len() {
                let (jm, tm) = axis.locate((re * knots[j + 1]).sqrt());
                assert_eq!(jm, j);
                assert!((tm - 0.5).abs() < 1e-12, "geometric mean weight {tm}");
                let (jb, tb) = axis.locate(f64::from_bits(knots[j + 1].to_bits() - 1));
                assert_eq!(jb, j);
                assert!((tb - 1.0).abs() < 1e-12, "weight {tb} just below a knot");
            }
        }
    }

    #[test]
    fn coefficients_too_large_to_subtract_safely_leave_the_grid() {
        let nodes = [(-PI, 0.0, 1.0), (0.0, 2e300, 1.0), (PI, 0.0, 1.0)];
        assert!(SharedGrid::new(&[(1e5, &nodes[..])]).is_none());
        let nodes = [(-PI, 0.0, 1.0), (0.0, 2.0, 1.0), (PI, 0.0, 1.0)];
        let grid = SharedGrid::new(&[(1e5, &nodes[..]), (1e6, &nodes[..])]).expect("grid");
        assert_eq!(grid.eval(0.0, 3e5), (2.0, 1.0));
        assert_eq!(grid.eval(PI, 1e6), (0.0, 1.0));
        assert_eq!(grid.eval(PI / 2.0, 1e9), (1.0, 1.0));
    }

    #[test]
    fn knots_closer_than_one_bucket_are_refused() {
        assert!(ReAxis::new(&[1e6, 1.001e6]).is_none());
        assert!(ReAxis::new(&[1e6, 1.05e6]).is_some());
    }
}
