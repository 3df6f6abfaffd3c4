//! The blade-element hot loop shared by the rigid and the flapping rotor: the loads of a chunk
//! of radial nodes at one azimuth station, velocities first, then one batched airfoil lookup,
//! then the forces.
//!
//! One function serves both rotors; `FLAP` (a compile-time switch) adds the flap terms, so the
//! rigid rotor's loop carries none of them. An element with `U = 0` gets `alpha = theta` and
//! zero dynamic pressure, so it adds nothing.

use super::{LOOKUP_CHUNK, RotorModel, SectionRun};
use crate::aero::SectionCoefficients;
use crate::rotor::bet::AirConstants;
use crate::rotor::fast_math::{atan2_finite, fast_atan2, wrap_once};
use crate::rotor::tip_loss::prandtl_loss_factor;

/// The flow along the blade at one azimuth station: `U_t = ut_hub + ut_per_m r`,
/// `U_p = up_hub + up_per_m r` (induced velocity included) plus, outboard of a flap hinge,
/// the coning and flapping terms.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct StationFlow {
    /// `U_t` at r = 0, m/s.
    pub ut_hub_mps: f64,
    /// dU_t/dr, rad/s.
    pub ut_per_m_radps: f64,
    /// `U_p` at r = 0 with the induced velocity, m/s.
    pub up_hub_mps: f64,
    /// dU_p/dr with the induced velocity's radial gradient, rad/s.
    pub up_per_m_radps: f64,
    /// `beta (v . e_r)`, added outboard of the hinge, m/s.
    pub up_coning_mps: f64,
    /// `beta'`, rad/s.
    pub flap_rate_radps: f64,
    /// Pitch change outboard of the hinge from delta-3, rad.
    pub pitch_change_rad: f64,
}

/// SIMD width the velocity loop is padded to (4 f64 lanes of AVX2).
const LANES: usize = 4;

/// The per-node data of the hot loop, structure of arrays, each padded with `LANES - 1` copies
/// of the tip node so that a chunk's velocity loop can always run over a whole number of lanes
/// (no scalar remainder). A padded lane of a chunk is a real node of the same station (the next
/// chunk's, or a copy of the tip), so its Reynolds number is one the station has anyway.
#[derive(Clone, Debug, Default)]
pub(super) struct HotNodes {
    r_m: Vec<f64>,
    chord_m: Vec<f64>,
    /// Twist offset wrapped to (-pi, pi], rad.
    twist_wrapped_rad: Vec<f64>,
    /// Trapezoid weight, m.
    weight_m: Vec<f64>,
    /// 1 for the nodes outboard of the flap hinge (they flap), 0 inboard or for rigid blades.
    flapping: Vec<f64>,
    /// `r - e` outboard of the hinge, 0 inboard or for rigid blades, m.
    flap_arm_m: Vec<f64>,
}

impl HotNodes {
    /// Padded node data from the nodes' radius, chord, twist offset and weight;
    /// `hinge_offset_m` is the flap hinge's radius for flapping blades.
    pub(super) fn new(
        r_m: &[f64],
        chord_m: &[f64],
        twist_rad: &[f64],
        weight_m: &[f64],
        hinge_offset_m: Option<f64>,
    ) -> Self {
        let pad = |v: Vec<f64>| {
            let last = v.last().copied().unwrap_or(0.0);
            let mut v = v;
            v.extend(std::iter::repeat_n(last, LANES - 1));
            v
        };
        let flapping = r_m
            .iter()
            .map(|&r| hinge_offset_m.map_or(0.0, |e| f64::from(r > e)))
            .collect();
        let flap_arm_m = r_m
            .iter()
            .map(|&r| hinge_offset_m.map_or(0.0, |e| (r - e).max(0.0)))
            .collect();
        Self {
            r_m: pad(r_m.to_vec()),
            chord_m: pad(chord_m.to_vec()),
            twist_wrapped_rad: pad(twist_rad
                .iter()
                .map(|&t| crate::aero::wrap_angle_rad(t))
                .collect()),
            weight_m: pad(weight_m.to_vec()),
            flapping: pad(flapping),
            flap_arm_m: pad(flap_arm_m),
        }
    }
}

/// Sums of one station, trapezoid-weighted:
/// `[sum fn, sum ft, sum r fn (inboard of the hinge only when flapping), sum r ft,
/// sum fn outboard, sum (r - e) fn]` (the last two only when flapping).
pub(super) type ChunkSums = [f64; 6];

/// Per-element buffers of one chunk, reused over the chunks and stations of an evaluation
/// (stack memory, initialised once per evaluation).
pub(super) struct ChunkScratch {
    ut: [f64; LOOKUP_CHUNK],
    up: [f64; LOOKUP_CHUNK],
    speed: [f64; LOOKUP_CHUNK],
    alpha: [f64; LOOKUP_CHUNK],
    reynolds: [f64; LOOKUP_CHUNK],
    loss: [f64; LOOKUP_CHUNK],
    coeffs: [SectionCoefficients; LOOKUP_CHUNK],
}

impl ChunkScratch {
    /// Zeroed buffers.
    #[inline(always)]
    pub(super) fn new() -> Self {
        Self {
            ut: [0.0; LOOKUP_CHUNK],
            up: [0.0; LOOKUP_CHUNK],
            speed: [0.0; LOOKUP_CHUNK],
            alpha: [0.0; LOOKUP_CHUNK],
            reynolds: [0.0; LOOKUP_CHUNK],
            loss: [1.0; LOOKUP_CHUNK],
            coeffs: [SectionCoefficients { cl: 0.0, cd: 0.0 }; LOOKUP_CHUNK],
        }
    }
}

impl RotorModel {
    /// Adds the loads of every node at one station to `acc` and their Reynolds numbers to
    /// `re_extremes` = [min over elements with flow, max]. `theta0_rad` is the collective wrapped
    /// to (-pi, pi].
    #[inline(always)]
    pub(super) fn accumulate_station<const FLAP: bool>(
        &self,
        theta0_rad: f64,
        flow: &StationFlow,
        air: &AirConstants,
        scratch: &mut ChunkScratch,
        re_extremes: &mut [f64; 2],
    ) -> ChunkSums {
        let mut acc = [0.0; 6];
        for run in &self.section_runs {
            let mut start = run.start;
            while start < run.end {
                let end = run.end.min(start + LOOKUP_CHUNK);
                self.accumulate_chunk::<FLAP>(
                    theta0_rad,
                    flow,
                    air,
                    run,
                    start..end,
                    scratch,
                    &mut acc,
                    re_extremes,
                );
                start = end;
            }
        }
        acc
    }

    /// Loads of nodes `range` (one section run) at one station, added to `acc`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn accumulate_chunk<const FLAP: bool>(
        &self,
        theta0_rad: f64,
        flow: &StationFlow,
        air: &AirConstants,
        run: &SectionRun,
        range: std::ops::Range<usize>,
        scratch: &mut ChunkScratch,
        acc: &mut ChunkSums,
        re_extremes: &mut [f64; 2],
    ) {
        let n = range.len();
        // Whole lanes (n <= LOOKUP_CHUNK, a multiple of LANES).
        let lanes = n.div_ceil(LANES) * LANES;
        let padded = range.start..range.start + lanes;
        let padded_weights = padded.clone();
        let ChunkScratch {
            ut,
            up,
            speed,
            alpha,
            reynolds,
            loss,
            coeffs,
        } = scratch;
        let nodes = &self.nodes;
        let r_m = &nodes.r_m[padded.clone()];
        let chord_m = &nodes.chord_m[padded.clone()];
        let twist_rad = &nodes.twist_wrapped_rad[padded.clone()];
        let flapping = &nodes.flapping[padded.clone()];
        let arm_m = &nodes.flap_arm_m[padded];
        let (ut, up, speed, alpha, reynolds) = (
            &mut ut[..lanes],
            &mut up[..lanes],
            &mut speed[..lanes],
            &mut alpha[..lanes],
            &mut reynolds[..lanes],
        );
        // Plain arrays in, plain arrays out, no branches: this loop vectorises.
        for j in 0..lanes {
            ut[j] = flow.ut_hub_mps + flow.ut_per_m_radps * r_m[j];
            let theta = if FLAP {
                up[j] = flow.up_hub_mps
                    + flow.up_per_m_radps * r_m[j]
                    + flapping[j] * flow.up_coning_mps
                    - arm_m[j] * flow.flap_rate_radps;
                wrap_once(theta0_rad + twist_rad[j] + flapping[j] * flow.pitch_change_rad)
            } else {
                up[j] = flow.up_hub_mps + flow.up_per_m_radps * r_m[j];
                wrap_once(theta0_rad + twist_rad[j])
            };
            speed[j] = (ut[j] * ut[j] + up[j] * up[j]).sqrt();
            alpha[j] = wrap_once(theta + atan2_finite(up[j], ut[j]));
            reynolds[j] = speed[j] * chord_m[j] * air.density_over_viscosity_spm2;
        }
        widen_reynolds_lanes(re_extremes, reynolds);
        if self.tip_loss {
            let g = &self.geometry;
            for j in 0..n {
                loss[j] = prandtl_loss_factor(
                    g.blades,
                    g.radius_m,
                    g.root_cutout_m,
                    r_m[j],
                    fast_atan2(up[j], ut[j]),
                );
            }
        }
        run.section
            .coefficients_batch(&alpha[..n], &reynolds[..n], &mut coeffs[..n]);
        let weight_m = &nodes.weight_m[padded_weights];
        // Lane-wise partial sums over whole lanes; the lanes past `n` get weight 0 (their
        // coefficients are finite leftovers of earlier lookups), so they add exactly 0.
        let mut part = [[0.0; LANES]; 6];
        for block in 0..lanes / LANES {
            let o = block * LANES;
            let lane = |v: &[f64]| -> [f64; LANES] { std::array::from_fn(|l| v[o + l]) };
            let (ut, up, speed, loss) = (lane(ut), lane(up), lane(speed), lane(loss));
            let (r, chord, weight) = (lane(r_m), lane(chord_m), lane(weight_m));
            let (flapping, arm) = (lane(flapping), lane(arm_m));
            let c: [SectionCoefficients; LANES] = std::array::from_fn(|l| coeffs[o + l]);
            for l in 0..LANES {
                let w = if o + l < n { weight[l] } else { 0.0 };
                // `loss` is 1 without tip loss, which leaves q's bits unchanged.
                let q = air.half_density_kgpm3 * chord[l] * speed[l] * w * loss[l];
                let f_n = q * (c[l].cl * ut[l] + c[l].cd * up[l]);
                let f_t = q * (c[l].cl * up[l] - c[l].cd * ut[l]);
                part[0][l] += f_n;
                part[1][l] += f_t;
                part[3][l] += r[l] * f_t;
                if FLAP {
                    part[2][l] += (1.0 - flapping[l]) * r[l] * f_n;
                    part[4][l] += flapping[l] * f_n;
                    part[5][l] += arm[l] * f_n;
                } else {
                    part[2][l] += r[l] * f_n;
                }
            }
        }
        for (a, p) in acc.iter_mut().zip(&part) {
            *a += (p[0] + p[1]) + (p[2] + p[3]);
        }
    }
}

/// `extremes` = [min over the elements with flow (Re > 0), max] widened by `reynolds`, lane by
/// lane (a multiple of [`LANES`] values; min and max are exact, so the order does not matter).
#[inline(always)]
fn widen_reynolds_lanes(extremes: &mut [f64; 2], reynolds: &[f64]) {
    let mut lo = [extremes[0]; LANES];
    let mut hi = [extremes[1]; LANES];
    for block in reynolds.chunks_exact(LANES) {
        for l in 0..LANES {
            let re = block[l];
            let for_min = if re > 0.0 { re } else { f64::INFINITY };
            lo[l] = if for_min < lo[l] { for_min } else { lo[l] };
            // A NaN Re leaves the maximum as it is (as f64::max does).
            hi[l] = if re > hi[l] { re } else { hi[l] };
        }
    }
    extremes[0] = lo.into_iter().fold(extremes[0], f64::min);
    extremes[1] = hi.into_iter().fold(extremes[1], f64::max);
}
