//! Hand-vectorised AVX2 kernels of the windowed Fourier sums of [`super`]: the same
//! operations, in the same order, as the portable ones, so that both give identical results
//! (the test `avx2_kernel_is_identical_to_the_portable_one` checks it bit for bit). Compiled on
//! x86_64 only and called only when the processor reports AVX2.

use super::*;
use std::arch::x86_64::*;

/// Two 4-wide vectors make the LANES = 8 lanes.
const HALVES: usize = LANES / 4;

/// Loads the first LANES values of `values` (which must hold that many).
#[target_feature(enable = "avx2")]
fn load(values: &[f64]) -> [__m256d; HALVES] {
    let lanes = &values[..LANES];
    // SAFETY: each load reads 4 values inside `lanes`, which holds LANES = 8.
    unsafe {
        [
            _mm256_loadu_pd(lanes.as_ptr()),
            _mm256_loadu_pd(lanes[4..].as_ptr()),
        ]
    }
}

/// Stores into the first LANES values of `values` (which must hold that many).
#[target_feature(enable = "avx2")]
fn store(values: &mut [f64], vectors: [__m256d; HALVES]) {
    let (low, high) = values[..LANES].split_at_mut(4);
    // SAFETY: each store writes 4 values inside a half of LANES = 8 values.
    unsafe {
        _mm256_storeu_pd(low.as_mut_ptr(), vectors[0]);
        _mm256_storeu_pd(high.as_mut_ptr(), vectors[1]);
    }
}

/// The lane phases of [`super::lane_phases`] as vectors: (lane cos, lane sin, step cos,
/// step sin).
#[target_feature(enable = "avx2")]
fn lane_phase_vectors(omega: f64, dt: f64) -> ([__m256d; HALVES], [__m256d; HALVES], __m256d, __m256d) {
    let (lane_cos, lane_sin, step_cos, step_sin) = lane_phases(omega, dt);
    (
        load(&lane_cos),
        load(&lane_sin),
        _mm256_set1_pd(step_cos),
        _mm256_set1_pd(step_sin),
    )
}

/// cos and sin of ω(τ + l·dt) for the lanes, from cos, sin ωτ (the anchor of a block).
#[target_feature(enable = "avx2")]
fn anchored(
    omega_tau: f64,
    lc: &[__m256d; HALVES],
    ls: &[__m256d; HALVES],
) -> ([__m256d; HALVES], [__m256d; HALVES]) {
    let (s0, c0) = omega_tau.sin_cos();
    let (vc0, vs0) = (_mm256_set1_pd(c0), _mm256_set1_pd(s0));
    let mut cs = [_mm256_setzero_pd(); HALVES];
    let mut sn = [_mm256_setzero_pd(); HALVES];
    for h in 0..HALVES {
        cs[h] = _mm256_sub_pd(_mm256_mul_pd(vc0, lc[h]), _mm256_mul_pd(vs0, ls[h]));
        sn[h] = _mm256_add_pd(_mm256_mul_pd(vs0, lc[h]), _mm256_mul_pd(vc0, ls[h]));
    }
    (cs, sn)
}

/// (cos, sin) of the lanes advanced by one step of the lane phases: the angle-addition
/// formulas with (vsc, vss) the cos and sin of the phase step.
#[target_feature(enable = "avx2")]
fn rotated(cs: __m256d, sn: __m256d, vsc: __m256d, vss: __m256d) -> (__m256d, __m256d) {
    (
        _mm256_sub_pd(_mm256_mul_pd(cs, vsc), _mm256_mul_pd(sn, vss)),
        _mm256_add_pd(_mm256_mul_pd(sn, vsc), _mm256_mul_pd(cs, vss)),
    )
}

/// [`super::add_real_term`] with AVX2 vectors.
#[target_feature(enable = "avx2")]
pub(super) fn add_real_term(grid: CentredGrid, out: &mut [f64], omega: f64, c: f64, s: f64) {
    let full = tail_start(grid);
    let (lc, ls, vsc, vss) = lane_phase_vectors(omega, grid.dt);
    let (vc, vs) = (_mm256_set1_pd(c), _mm256_set1_pd(s));
    let mut base = 0;
    while base < full {
        let (mut cs, mut sn) = anchored(omega * grid.tau(base), &lc, &ls);
        let steps = ((full - base) / LANES).min(STEPS_PER_ANCHOR);
        for i in 0..steps {
            let j0 = base + i * LANES;
            let mut o = load(&out[j0..]);
            for h in 0..HALVES {
                o[h] = _mm256_add_pd(
                    o[h],
                    _mm256_add_pd(_mm256_mul_pd(vc, cs[h]), _mm256_mul_pd(vs, sn[h])),
                );
                (cs[h], sn[h]) = rotated(cs[h], sn[h], vsc, vss);
            }
            store(&mut out[j0..], o);
        }
        base += BLOCK_SAMPLES;
    }
    add_real_term_tail(grid, out, omega, c, s);
}

/// [`super::real_moments`] with AVX2 vectors.
#[target_feature(enable = "avx2")]
pub(super) fn real_moments(window: &HanningWindow, data: &[f64], omega: f64) -> [f64; 6] {
    let grid = window.grid();
    let w = window.weights();
    let full = tail_start(grid);
    let (lc, ls, vsc, vss) = lane_phase_vectors(omega, grid.dt);
    let lane_offset: Lanes = std::array::from_fn(|l| l as f64 * grid.dt);
    let offsets = load(&lane_offset);
    let mut acc = [[_mm256_setzero_pd(); HALVES]; 6];
    let mut base = 0;
    while base < full {
        let (mut cs, mut sn) = anchored(omega * grid.tau(base), &lc, &ls);
        let steps = ((full - base) / LANES).min(STEPS_PER_ANCHOR);
        for i in 0..steps {
            let j0 = base + i * LANES;
            let (wv, dv) = (load(&w[j0..]), load(&data[j0..]));
            let first = _mm256_set1_pd(grid.tau(j0));
            for h in 0..HALVES {
                let tau = _mm256_add_pd(first, offsets[h]);
                let wd = _mm256_mul_pd(wv[h], dv[h]);
                let (wdc, wds) = (_mm256_mul_pd(wd, cs[h]), _mm256_mul_pd(wd, sn[h]));
                let (twdc, twds) = (_mm256_mul_pd(tau, wdc), _mm256_mul_pd(tau, wds));
                acc[0][h] = _mm256_add_pd(acc[0][h], wdc);
                acc[1][h] = _mm256_add_pd(acc[1][h], wds);
                acc[2][h] = _mm256_add_pd(acc[2][h], twdc);
                acc[3][h] = _mm256_add_pd(acc[3][h], twds);
                acc[4][h] = _mm256_add_pd(acc[4][h], _mm256_mul_pd(tau, twdc));
                acc[5][h] = _mm256_add_pd(acc[5][h], _mm256_mul_pd(tau, twds));
                (cs[h], sn[h]) = rotated(cs[h], sn[h], vsc, vss);
            }
        }
        base += BLOCK_SAMPLES;
    }
    let mut lanes = [[0.0; LANES]; 6];
    for (lane, vectors) in lanes.iter_mut().zip(acc) {
        store(lane, vectors);
    }
    real_moments_tail(window, data, omega, totals(&lanes))
}
