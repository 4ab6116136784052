//! Windowed Fourier sums of NAFF: φ(ω) = <f, e^{iωt}> of `equ:philas` with the scalar product
//! of `equ:prodscal`, the derivatives needed to locate its maximum to full precision, and
//! the evaluation of found terms on the grid (to subtract them from the signal).
//!
//! Every sum walks the grid in steps of [`LANES`] contiguous samples. The values e^{iωτ} of
//! a step are advanced to the next step by one complex rotation per lane, and the whole
//! recurrence is re-anchored on an exact sine and cosine every [`STEPS_PER_ANCHOR`] steps,
//! so round-off never accumulates over more than that many rotations. The last
//! `n mod LANES` samples, which do not fill a step, use exact sines and cosines.
//!
//! Lanes are independent element-wise operations on small arrays, which the compiler turns
//! into vector instructions. On x86-64 processors with AVX2 the kernels run compiled for that
//! instruction set (chosen at run time); the two that dominate an analysis (the projection
//! with derivatives and the evaluation of a term) are written with explicit AVX2 vectors.
//! Every variant performs the same operations in the same order (no fused multiply-add), so
//! the results do not depend on the choice; a unit test checks they agree bit for bit.

use super::window::{CentredGrid, HanningWindow};
use num_complex::Complex64;

/// Contiguous samples handled together in one step of every sum.
pub const LANES: usize = 8;
/// Rotation steps between two exact re-anchorings of the recurrence.
pub const STEPS_PER_ANCHOR: usize = 64;
/// Samples between two re-anchorings.
const BLOCK_SAMPLES: usize = LANES * STEPS_PER_ANCHOR;

/// One value per lane.
type Lanes = [f64; LANES];

/// Defines `fn $name(args) -> ret` that runs the `#[inline(always)]` kernel `$kernel`,
/// compiled for AVX2 when the processor has it, otherwise as compiled for the baseline target.
macro_rules! dispatched {
    (fn $name:ident($($arg:ident: $ty:ty),*) -> $ret:ty = $kernel:path) => {
        fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                unsafe fn with_avx2($($arg: $ty),*) -> $ret {
                    $kernel($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor supports AVX2 (checked just above).
                    return unsafe { with_avx2($($arg),*) };
                }
            }
            $kernel($($arg),*)
        }
    };
}

/// The LANES values of `values` from j0 (j0 + LANES ≤ len, which the sweeps guarantee).
#[inline(always)]
fn lanes_of(values: &[f64], j0: usize) -> &[f64] {
    &values[j0..j0 + LANES]
}

/// First sample of the tail that does not fill a step of LANES samples.
#[inline(always)]
fn tail_start(grid: CentredGrid) -> usize {
    grid.n - grid.n % LANES
}

/// Offsets τ_{j0+l} from the centre of the grid, for the lanes of the step starting at j0
/// (τ_{j0} plus l·dt, which vectorises, unlike a conversion of each sample index).
#[inline(always)]
fn taus_of(grid: CentredGrid, j0: usize) -> Lanes {
    let first = grid.tau(j0);
    let mut out = [0.0; LANES];
    for (l, t) in out.iter_mut().enumerate() {
        *t = first + l as f64 * grid.dt;
    }
    out
}

/// cos and sin of ω·dt·l for the lanes l = 0 .. LANES, and of one step ω·dt·LANES:
/// (lane cos, lane sin, step cos, step sin).
#[inline(always)]
fn lane_phases(omega: f64, dt: f64) -> (Lanes, Lanes, f64, f64) {
    let (step_sin, step_cos) = (omega * dt * LANES as f64).sin_cos();
    let mut lane_cos = [0.0; LANES];
    let mut lane_sin = [0.0; LANES];
    for l in 0..LANES {
        let (s, c) = (omega * dt * l as f64).sin_cos();
        lane_sin[l] = s;
        lane_cos[l] = c;
    }
    (lane_cos, lane_sin, step_cos, step_sin)
}

/// Runs `$body` for every full step of the grid, with `$j0` = 0, LANES, 2·LANES, … bound to
/// the first sample of the step and `$cs`, `$sn` to the lanes of cos ωτ and sin ωτ of the
/// samples j0 .. j0 + LANES; the samples from [`tail_start`] on are left to the caller. A macro rather than a function taking a closure, so that the body is
/// always compiled inside the caller (and with its instruction set).
macro_rules! sweep {
    ($grid:expr, $omega:expr, |$j0:ident, $cs:ident, $sn:ident| $body:block) => {{
        let grid: CentredGrid = $grid;
        let omega: f64 = $omega;
        let (lane_cos, lane_sin, step_cos, step_sin) = lane_phases(omega, grid.dt);
        let full = tail_start(grid);
        let mut base = 0;
        while base < full {
            let (s0, c0) = (omega * grid.tau(base)).sin_cos();
            let mut $cs: Lanes = [0.0; LANES];
            let mut $sn: Lanes = [0.0; LANES];
            for l in 0..LANES {
                $cs[l] = c0 * lane_cos[l] - s0 * lane_sin[l];
                $sn[l] = s0 * lane_cos[l] + c0 * lane_sin[l];
            }
            let steps = ((full - base) / LANES).min(STEPS_PER_ANCHOR);
            for i in 0..steps {
                let $j0 = base + i * LANES;
                $body
                for l in 0..LANES {
                    let next = $cs[l] * step_cos - $sn[l] * step_sin;
                    $sn[l] = $sn[l] * step_cos + $cs[l] * step_sin;
                    $cs[l] = next;
                }
            }
            base += BLOCK_SAMPLES;
        }
    }};
}

/// Adds (a, b, τa, τb, τ(τa), τ(τb)) to lane `l` of the six moment accumulators.
#[inline(always)]
fn add_moments(acc: &mut [Lanes; 6], l: usize, tau: f64, a: f64, b: f64) {
    let (ta, tb) = (tau * a, tau * b);
    acc[0][l] += a;
    acc[1][l] += b;
    acc[2][l] += ta;
    acc[3][l] += tb;
    acc[4][l] += tau * ta;
    acc[5][l] += tau * tb;
}

/// Sums `N` per-lane accumulators into `N` totals.
#[inline(always)]
fn totals<const N: usize>(acc: &[Lanes; N]) -> [f64; N] {
    let mut t = [0.0; N];
    for k in 0..N {
        t[k] = acc[k].iter().sum();
    }
    t
}

/// φ(ω) = Σ w_j d_j e^{−iωτ_j} and its first two derivatives in ω, for complex data.
#[derive(Debug, Clone, Copy)]
pub struct ComplexProjection {
    pub value: Complex64,
    pub d1: Complex64,
    pub d2: Complex64,
}

impl ComplexProjection {
    /// g(ω) = ½ d|φ|²/dω, which vanishes at the maximum of |φ|.
    pub fn slope(&self) -> f64 {
        (self.value.conj() * self.d1).re
    }
    /// dg/dω.
    pub fn curvature(&self) -> f64 {
        self.d1.norm_sqr() + (self.value.conj() * self.d2).re
    }
}

/// Computes φ, φ', φ'' at ω for complex data on the window's grid.
pub fn complex_projection(window: &HanningWindow, data: &[Complex64], omega: f64) -> ComplexProjection {
    debug_assert_eq!(data.len(), window.grid().n);
    let t = complex_moments_dispatched(window, data, omega);
    let (s0, s1, s2) = (
        Complex64::new(t[0], t[1]),
        Complex64::new(t[2], t[3]),
        Complex64::new(t[4], t[5]),
    );
    let minus_i = Complex64::new(0.0, -1.0);
    ComplexProjection {
        value: s0,
        d1: minus_i * s1,
        d2: -s2,
    }
}

dispatched!(fn complex_moments_dispatched(window: &HanningWindow, data: &[Complex64], omega: f64) -> [f64; 6] = complex_moments);

/// Σ w d e^{−iωτ} · (1, τ, τ²), as (re, im) pairs.
#[inline(always)]
fn complex_moments(window: &HanningWindow, data: &[Complex64], omega: f64) -> [f64; 6] {
    let grid = window.grid();
    let w = window.weights();
    let mut acc = [[0.0; LANES]; 6];
    sweep!(grid, omega, |j0, cs, sn| {
        let wl = lanes_of(w, j0);
        let tau = taus_of(grid, j0);
        let dl = &data[j0..j0 + LANES];
        for l in 0..LANES {
            let (dr, di) = (dl[l].re * wl[l], dl[l].im * wl[l]);
            // d · (cos − i sin)
            let re = dr * cs[l] + di * sn[l];
            let im = di * cs[l] - dr * sn[l];
            add_moments(&mut acc, l, tau[l], re, im);
        }
    });
    let mut t = totals(&acc);
    for j in tail_start(grid)..grid.n {
        let tau = grid.tau(j);
        let z = data[j] * w[j] * Complex64::from_polar(1.0, -omega * tau);
        let moments = [
            z.re,
            z.im,
            tau * z.re,
            tau * z.im,
            tau * tau * z.re,
            tau * tau * z.im,
        ];
        for (total, m) in t.iter_mut().zip(moments) {
            *total += m;
        }
    }
    t
}

/// C(ω) = Σ w d cos ωτ and S(ω) = Σ w d sin ωτ with their first two derivatives in ω, as
/// [value, d/dω, d²/dω²]. Sums are linear in the data, so the sums of a sum of signals add.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CosSinSums {
    pub cos: [f64; 3],
    pub sin: [f64; 3],
}

impl CosSinSums {
    /// The sums of the single term `c cos ω_t τ + s sin ω_t τ`, in closed form:
    /// C = c·½[W(ω−ω_t) + W(ω+ω_t)], S = s·½[W(ω−ω_t) − W(ω+ω_t)] (the cross sums vanish on
    /// the symmetric grid), and likewise for the derivatives.
    pub fn of_term(window: &HanningWindow, omega: f64, term_frequency: f64, c: f64, s: f64) -> Self {
        let (m0, m1, m2) = window.transform_with_derivatives(omega - term_frequency);
        let (p0, p1, p2) = window.transform_with_derivatives(omega + term_frequency);
        CosSinSums {
            cos: [0.5 * c * (m0 + p0), 0.5 * c * (m1 + p1), 0.5 * c * (m2 + p2)],
            sin: [0.5 * s * (m0 - p0), 0.5 * s * (m1 - p1), 0.5 * s * (m2 - p2)],
        }
    }
    /// Sums of the sum of the two signals.
    pub fn plus(&self, other: &CosSinSums) -> CosSinSums {
        let add = |a: [f64; 3], b: [f64; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        CosSinSums {
            cos: add(self.cos, other.cos),
            sin: add(self.sin, other.sin),
        }
    }
}

/// C, S and their derivatives at ω for real data, in one pass.
pub fn real_sums_with_derivatives(window: &HanningWindow, data: &[f64], omega: f64) -> CosSinSums {
    debug_assert_eq!(data.len(), window.grid().n);
    let [c0, s0, c1, s1, c2, s2] = real_moments_dispatched(window, data, omega);
    // C' = −Σ w d τ sin, C'' = −Σ w d τ² cos; S' = Σ w d τ cos, S'' = −Σ w d τ² sin.
    CosSinSums {
        cos: [c0, -s1, -c2],
        sin: [s0, c1, -s2],
    }
}

/// Projection of real data on the pair (cos ωτ, sin ωτ), with derivatives, for the
/// least-squares energy E(ω) = C²/G_cc + S²/G_ss of a single real sinusoid.
#[derive(Debug, Clone, Copy)]
pub struct RealProjection {
    /// E(ω) and its first two derivatives.
    pub energy: f64,
    pub d1: f64,
    pub d2: f64,
    /// The sums C, S and their derivatives the energy was formed from.
    pub sums: CosSinSums,
}

impl RealProjection {
    /// The energy of the sums `sums` at ω. The norms G_cc = ½(1 + W(2ω)) and
    /// G_ss = ½(1 − W(2ω)) of cos ωτ and sin ωτ and their derivatives are in closed form.
    pub fn from_sums(window: &HanningWindow, omega: f64, sums: CosSinSums) -> Self {
        let [c, cp, cpp] = sums.cos;
        let [s, sp, spp] = sums.sin;
        // d/dω W(2ω) = 2 W'(2ω), d²/dω² W(2ω) = 4 W''(2ω).
        let (w0, w1, w2) = window.transform_with_derivatives(2.0 * omega);
        let (wv, wp, wpp) = (w0, 2.0 * w1, 4.0 * w2);
        let (gc, gcp, gcpp) = (0.5 * (1.0 + wv), 0.5 * wp, 0.5 * wpp);
        let (gs, gsp, gspp) = (0.5 * (1.0 - wv), -0.5 * wp, -0.5 * wpp);
        // E = u/v terms: (x²/g)' = 2xx'/g − x²g'/g²; (x²/g)'' = 2x'²/g + 2xx''/g − 4xx'g'/g² − x²g''/g² + 2x²g'²/g³.
        let part = |x: f64, xp: f64, xpp: f64, g: f64, gp: f64, gpp: f64| -> (f64, f64, f64) {
            let e = x * x / g;
            let e1 = 2.0 * x * xp / g - x * x * gp / (g * g);
            let e2 =
                2.0 * xp * xp / g + 2.0 * x * xpp / g - 4.0 * x * xp * gp / (g * g) - x * x * gpp / (g * g)
                    + 2.0 * x * x * gp * gp / (g * g * g);
            (e, e1, e2)
        };
        let (ec, ec1, ec2) = part(c, cp, cpp, gc, gcp, gcpp);
        let (es, es1, es2) = part(s, sp, spp, gs, gsp, gspp);
        RealProjection {
            energy: ec + es,
            d1: ec1 + es1,
            d2: ec2 + es2,
            sums,
        }
    }

    /// (C, S) at ω + δ, by their second-order Taylor expansion about the ω of the
    /// projection; the error is of order (δ·T)³ relative, negligible for |δ| ≪ 1/T.
    pub fn sums_shifted_by(&self, delta: f64) -> (f64, f64) {
        let taylor = |x: [f64; 3]| x[0] + delta * (x[1] + 0.5 * delta * x[2]);
        (taylor(self.sums.cos), taylor(self.sums.sin))
    }
}

impl ComplexProjection {
    /// φ at ω + δ, by its second-order Taylor expansion (see [`RealProjection::sums_shifted_by`]).
    pub fn value_shifted_by(&self, delta: f64) -> Complex64 {
        self.value + (self.d1 + self.d2 * (0.5 * delta)) * delta
    }
    /// The projection of the data plus the term `a e^{iω_t τ}`, whose own projection is
    /// a·W(ω − ω_t) (closed form, with its derivatives).
    pub fn plus_term(&self, window: &HanningWindow, omega: f64, term_frequency: f64, a: Complex64) -> Self {
        let (w0, w1, w2) = window.transform_with_derivatives(omega - term_frequency);
        ComplexProjection {
            value: self.value + a * w0,
            d1: self.d1 + a * w1,
            d2: self.d2 + a * w2,
        }
    }
}

/// Computes E(ω) and its derivatives for real data (ω > 0).
pub fn real_projection(window: &HanningWindow, data: &[f64], omega: f64) -> RealProjection {
    RealProjection::from_sums(window, omega, real_sums_with_derivatives(window, data, omega))
}

/// [`real_moments`], with explicit AVX2 vectors when the processor has them (the kernel
/// that dominates the analysis; the compiler's own vectorisation of it is poor).
fn real_moments_dispatched(window: &HanningWindow, data: &[f64], omega: f64) -> [f64; 6] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor supports AVX2 (checked just above).
        return unsafe { avx2::real_moments(window, data, omega) };
    }
    real_moments(window, data, omega)
}

/// Sums of the samples from [`tail_start`] on, with exact sines and cosines, added to the
/// totals of the full steps (as [c0, s0, c1, s1, c2, s2]).
fn real_moments_tail(window: &HanningWindow, data: &[f64], omega: f64, mut t: [f64; 6]) -> [f64; 6] {
    let grid = window.grid();
    let w = window.weights();
    for j in tail_start(grid)..grid.n {
        let tau = grid.tau(j);
        let (sn, cs) = (omega * tau).sin_cos();
        let wd = w[j] * data[j];
        let (wdc, wds) = (wd * cs, wd * sn);
        let moments = [wdc, wds, tau * wdc, tau * wds, tau * tau * wdc, tau * tau * wds];
        for (total, m) in t.iter_mut().zip(moments) {
            *total += m;
        }
    }
    t
}

/// Hand-vectorised kernels (see the file's header).
#[cfg(target_arch = "x86_64")]
mod avx2;

/// Σ w d (cos, sin) ωτ · (1, τ, τ²), as [c0, s0, c1, s1, c2, s2].
#[inline(always)]
fn real_moments(window: &HanningWindow, data: &[f64], omega: f64) -> [f64; 6] {
    let grid = window.grid();
    let w = window.weights();
    let mut acc = [[0.0; LANES]; 6];
    sweep!(grid, omega, |j0, cs, sn| {
        let wl = lanes_of(w, j0);
        let dl = lanes_of(data, j0);
        let tau = taus_of(grid, j0);
        for l in 0..LANES {
            let wd = wl[l] * dl[l];
            add_moments(&mut acc, l, tau[l], wd * cs[l], wd * sn[l]);
        }
    });
    real_moments_tail(window, data, omega, totals(&acc))
}

/// Windowed sums of real data against cos ωτ and sin ωτ (no derivatives).
pub fn real_cos_sin_sums(window: &HanningWindow, data: &[f64], omega: f64) -> (f64, f64) {
    let [c, s] = real_sums_dispatched(window, data, omega);
    (c, s)
}

dispatched!(fn real_sums_dispatched(window: &HanningWindow, data: &[f64], omega: f64) -> [f64; 2] = real_sums);

/// Σ w d (cos ωτ, sin ωτ).
#[inline(always)]
fn real_sums(window: &HanningWindow, data: &[f64], omega: f64) -> [f64; 2] {
    let grid = window.grid();
    let w = window.weights();
    let mut acc = [[0.0; LANES]; 2];
    sweep!(grid, omega, |j0, cs, sn| {
        let wl = lanes_of(w, j0);
        let dl = lanes_of(data, j0);
        for l in 0..LANES {
            let wd = wl[l] * dl[l];
            acc[0][l] += wd * cs[l];
            acc[1][l] += wd * sn[l];
        }
    });
    let [mut c, mut s] = totals(&acc);
    for j in tail_start(grid)..grid.n {
        let (sn, cs) = (omega * grid.tau(j)).sin_cos();
        c += w[j] * data[j] * cs;
        s += w[j] * data[j] * sn;
    }
    [c, s]
}

/// Adds `scale · Σ_k (c_k cos ω_k τ_j + s_k sin ω_k τ_j)` to `out[j]` for every sample.
pub fn add_real_terms(
    window: &HanningWindow,
    out: &mut [f64],
    freqs: &[f64],
    cos_coef: &[f64],
    sin_coef: &[f64],
    scale: f64,
) {
    debug_assert_eq!(out.len(), window.grid().n);
    for ((&omega, &c), &s) in freqs.iter().zip(cos_coef).zip(sin_coef) {
        add_real_term_dispatched(window.grid(), out, omega, scale * c, scale * s);
    }
}

/// [`add_real_term`], with explicit AVX2 vectors when the processor has them.
fn add_real_term_dispatched(grid: CentredGrid, out: &mut [f64], omega: f64, c: f64, s: f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor supports AVX2 (checked just above).
        return unsafe { avx2::add_real_term(grid, out, omega, c, s) };
    }
    add_real_term(grid, out, omega, c, s)
}

/// The samples from [`tail_start`] on of [`add_real_term`], with exact sines and cosines.
fn add_real_term_tail(grid: CentredGrid, out: &mut [f64], omega: f64, c: f64, s: f64) {
    for (j, o) in out.iter_mut().enumerate().skip(tail_start(grid)) {
        let (sn, cs) = (omega * grid.tau(j)).sin_cos();
        *o += c * cs + s * sn;
    }
}

/// out += c cos ωτ + s sin ωτ.
#[inline(always)]
fn add_real_term(grid: CentredGrid, out: &mut [f64], omega: f64, c: f64, s: f64) {
    sweep!(grid, omega, |j0, cs, sn| {
        let o = &mut out[j0..j0 + LANES];
        for l in 0..LANES {
            o[l] += c * cs[l] + s * sn[l];
        }
    });
    add_real_term_tail(grid, out, omega, c, s);
}

/// Adds `scale · Σ_k a_k e^{iω_k τ_j}` to `out[j]` for every sample.
pub fn add_complex_terms(
    window: &HanningWindow,
    out: &mut [Complex64],
    freqs: &[f64],
    amps: &[Complex64],
    scale: f64,
) {
    debug_assert_eq!(out.len(), window.grid().n);
    for (&omega, &a) in freqs.iter().zip(amps) {
        add_complex_term_dispatched(window.grid(), out, omega, a * scale);
    }
}

dispatched!(fn add_complex_term_dispatched(grid: CentredGrid, out: &mut [Complex64], omega: f64, a: Complex64) -> () = add_complex_term);

/// out += a e^{iωτ}.
#[inline(always)]
fn add_complex_term(grid: CentredGrid, out: &mut [Complex64], omega: f64, a: Complex64) {
    sweep!(grid, omega, |j0, cs, sn| {
        let o = &mut out[j0..j0 + LANES];
        for l in 0..LANES {
            o[l].re += a.re * cs[l] - a.im * sn[l];
            o[l].im += a.re * sn[l] + a.im * cs[l];
        }
    });
    for (j, o) in out.iter_mut().enumerate().skip(tail_start(grid)) {
        *o += a * Complex64::from_polar(1.0, omega * grid.tau(j));
    }
}

/// Smallest even length 2^a·3^b (a ≥ 1) not below `n`: a length the FFT handles quickly and
/// that pads little (a bin is then at most the frequency resolution 2π/(2T)).
pub fn fast_fft_length(n: usize) -> usize {
    let target = n.max(2);
    let mut best = target.next_power_of_two();
    let mut power_of_three = 1usize;
    while power_of_three * 2 <= best {
        let mut length = power_of_three * 2;
        while length < target {
            length *= 2;
        }
        best = best.min(length);
        power_of_three *= 3;
    }
    best
}

/// Seeds the frequency search: the FFT of the windowed data, zero-padded to the smallest
/// length 2^a·3^b (a ≥ 1) not below the sample count, and the frequency (rad per time unit) of its
/// largest bin, refined by a parabola through the neighbouring bins. With `non_negative`, only
/// frequencies ≥ 0 are considered (real signals). Returns (frequency, bin width).
pub struct SpectrumSeeder {
    size: usize,
    fft: std::sync::Arc<dyn rustfft::Fft<f64>>,
    real_fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    buffer: Vec<Complex64>,
    real_buffer: Vec<f64>,
    half_spectrum: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl SpectrumSeeder {
    /// A seeder for `n` samples (zero-padded to the next length 2^a·3^b, a fast FFT size).
    pub fn new(n: usize) -> Self {
        let size = fast_fft_length(n);
        let mut planner = rustfft::FftPlanner::new();
        let fft = planner.plan_fft_forward(size);
        let mut real_planner = realfft::RealFftPlanner::<f64>::new();
        let real_fft = real_planner.plan_fft_forward(size);
        let scratch_len = fft.get_inplace_scratch_len().max(real_fft.get_scratch_len());
        SpectrumSeeder {
            size,
            half_spectrum: real_fft.make_output_vec(),
            real_buffer: real_fft.make_input_vec(),
            fft,
            real_fft,
            buffer: vec![],
            scratch: vec![Complex64::new(0.0, 0.0); scratch_len],
        }
    }

    fn bin_width(&self, window: &HanningWindow) -> f64 {
        2.0 * std::f64::consts::PI / (self.size as f64 * window.grid().dt)
    }

    /// Picks the largest bin of `spectrum` (indices 0..len) and refines it by a parabola
    /// through the neighbouring moduli; `index_to_bin` maps an index to a signed bin number.
    fn peak(spectrum: &[Complex64], wrap: bool, index_to_bin: impl Fn(usize) -> f64) -> f64 {
        let mut best = 0;
        let mut best_power = -1.0;
        for (k, b) in spectrum.iter().enumerate() {
            let p = b.norm_sqr();
            if p > best_power {
                best_power = p;
                best = k;
            }
        }
        let len = spectrum.len() as isize;
        let modulus = |k: isize| -> f64 {
            if wrap {
                spectrum[k.rem_euclid(len) as usize].norm()
            } else if k < 0 {
                // Real spectra are even: bin −1 mirrors bin 1.
                spectrum[(-k).min(len - 1) as usize].norm()
            } else {
                spectrum[k.min(len - 1) as usize].norm()
            }
        };
        let (pm, p0, pp) = (
            modulus(best as isize - 1),
            modulus(best as isize),
            modulus(best as isize + 1),
        );
        let denom = pm - 2.0 * p0 + pp;
        let shift = if denom < 0.0 {
            (0.5 * (pm - pp) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        index_to_bin(best) + shift
    }

    /// Frequency (rad per time unit) of the largest peak of the windowed spectrum of real
    /// data (ω ≥ 0 only), and the bin width.
    pub fn strongest_real(&mut self, window: &HanningWindow, data: &[f64]) -> (f64, f64) {
        let w = window.weights();
        for (j, b) in self.real_buffer.iter_mut().enumerate() {
            *b = if j < data.len() { data[j] * w[j] } else { 0.0 };
        }
        self.real_fft
            .process_with_scratch(&mut self.real_buffer, &mut self.half_spectrum, &mut self.scratch)
            .expect("buffer sizes come from the plan");
        let bin = self.bin_width(window);
        (Self::peak(&self.half_spectrum, false, |k| k as f64) * bin, bin)
    }

    /// Frequency (rad per time unit, either sign) of the largest peak of the windowed
    /// spectrum of complex data, and the bin width.
    pub fn strongest_complex(&mut self, window: &HanningWindow, data: &[Complex64]) -> (f64, f64) {
        let w = window.weights();
        self.buffer.resize(self.size, Complex64::new(0.0, 0.0));
        for (j, b) in self.buffer.iter_mut().enumerate() {
            *b = if j < data.len() {
                data[j] * w[j]
            } else {
                Complex64::new(0.0, 0.0)
            };
        }
        self.fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        let size = self.size;
        let bin = self.bin_width(window);
        let k = Self::peak(&self.buffer, true, |k| {
            if k > size / 2 {
                k as f64 - size as f64
            } else {
                k as f64
            }
        });
        (k * bin, bin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::naff::window::{CentredGrid, HanningWindow};

    #[test]
    fn fast_fft_length_is_the_smallest_even_smooth_length() {
        let smooth = |mut m: usize| {
            for p in [2, 3] {
                while m.is_multiple_of(p) {
                    m /= p;
                }
            }
            m == 1
        };
        for n in [2usize, 3, 17, 1000, 292_200, 438_300] {
            let len = fast_fft_length(n);
            assert!(len >= n && len.is_multiple_of(2) && smooth(len), "n = {n}: {len}");
            assert!(
                (n..len).all(|m| !(m % 2 == 0 && smooth(m))),
                "n = {n}: a smaller length exists below {len}"
            );
        }
    }

    /// The hand-vectorised kernels give exactly the portable kernels' results.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_kernel_is_identical_to_the_portable_one() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            println!("skipped: no AVX2 on this processor");
            return;
        }
        let grid = CentredGrid { n: 5003, dt: 0.013 };
        let window = HanningWindow::new(grid, 1);
        let data: Vec<f64> = (0..grid.n).map(|j| (0.37 * j as f64).sin() + 0.5).collect();
        for &omega in &[0.3, 17.0, 211.7] {
            // SAFETY: AVX2 is present (checked above).
            let vectorised = unsafe { avx2::real_moments(&window, &data, omega) };
            assert_eq!(vectorised, real_moments(&window, &data, omega), "omega = {omega}");
            let (mut portable, mut vectorised) = (data.clone(), data.clone());
            add_real_term(grid, &mut portable, omega, 1.3, -0.4);
            // SAFETY: AVX2 is present (checked above).
            unsafe { avx2::add_real_term(grid, &mut vectorised, omega, 1.3, -0.4) };
            assert_eq!(vectorised, portable, "omega = {omega}");
        }
    }

    /// The lane kernels with their rotation recurrence agree with sums of exact sines and
    /// cosines to round-off, on a grid whose length is not a multiple of the lane block.
    #[test]
    fn lane_kernels_match_direct_sums() {
        let grid = CentredGrid { n: 5003, dt: 0.013 };
        let window = HanningWindow::new(grid, 2);
        let data: Vec<f64> = (0..grid.n).map(|j| (0.37 * j as f64).sin() + 0.5).collect();
        let zdata: Vec<Complex64> = data
            .iter()
            .enumerate()
            .map(|(j, &d)| Complex64::new(d, (0.11 * j as f64).cos()))
            .collect();
        let w = window.weights();
        for &omega in &[0.3, 17.0, 211.7] {
            let direct = |f: &dyn Fn(usize) -> f64| (0..grid.n).map(f).sum::<f64>();
            let arg = |j: usize| omega * grid.tau(j);
            let (c, s) = real_cos_sin_sums(&window, &data, omega);
            assert!((c - direct(&|j| w[j] * data[j] * arg(j).cos())).abs() < 1e-13);
            assert!((s - direct(&|j| w[j] * data[j] * arg(j).sin())).abs() < 1e-13);
            let p = complex_projection(&window, &zdata, omega);
            let tau2 = |j: usize| grid.tau(j) * grid.tau(j);
            let phi = |m: &dyn Fn(usize) -> f64| -> Complex64 {
                (0..grid.n)
                    .map(|j| zdata[j] * w[j] * m(j) * Complex64::from_polar(1.0, -arg(j)))
                    .sum()
            };
            assert!((p.value - phi(&|_| 1.0)).norm() < 1e-13);
            assert!((p.d2 + phi(&tau2)).norm() < 1e-13 * grid.half_span().powi(2));
            let mut out = vec![0.0; grid.n];
            add_real_terms(
                &window,
                &mut out,
                &[omega, 2.0 * omega],
                &[1.5, -0.2],
                &[0.7, 0.1],
                -1.0,
            );
            let mut zout = vec![Complex64::new(0.0, 0.0); grid.n];
            let a = Complex64::new(0.3, -1.1);
            add_complex_terms(&window, &mut zout, &[omega], &[a], 2.0);
            // Phases ωτ are themselves rounded, to about ε·|ωτ|: the comparison allows that.
            let phase_round_off = 4.0 * f64::EPSILON * 2.0 * omega * grid.half_span();
            for j in 0..grid.n {
                let (x, x2) = (arg(j), 2.0 * omega * grid.tau(j));
                let expected = -(1.5 * x.cos() + 0.7 * x.sin() - 0.2 * x2.cos() + 0.1 * x2.sin());
                assert!(
                    (out[j] - expected).abs() < 1e-14 + 2.5 * phase_round_off,
                    "sample {j}: {} vs {expected}",
                    out[j]
                );
                let expected = 2.0 * a * Complex64::from_polar(1.0, x);
                assert!(
                    (zout[j] - expected).norm() < 1e-14 + 2.5 * phase_round_off,
                    "sample {j}: {} vs {expected}",
                    zout[j]
                );
            }
        }
    }
}
