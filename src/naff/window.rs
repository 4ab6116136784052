//! Weight function χ of the frequency analysis (`equ:prodscal`, `equ:poids`).
//!
//! The scalar product of NAFF is a weighted mean over the time span. We use the
//! Hanning window of order p, χ_p(τ) ∝ (1 + cos(π τ / T))^p on τ ∈ [−T, T], sampled on a
//! uniform grid symmetric about the centre of the span and normalised so that the
//! discrete weights sum to one (the discrete form of `equ:poids`).
//!
//! Because (1 + cos x)^p = 2^{-p} Σ_{m=-p}^{p} C(2p, p+m) e^{imx}, the windowed sum of a
//! pure exponential over the grid, W(x) = Σ_j w_j e^{i x τ_j}, has a closed form in terms
//! of Dirichlet kernels. It is real (the grid and window are symmetric) and gives the
//! Gram matrix of the exponential basis exactly, at O(p) cost per entry. Its first two
//! derivatives follow from those of the Dirichlet kernel; near the kernel's peaks, where the
//! closed forms cancel badly, Taylor series in precomputed even moments take over.

/// A uniform time grid symmetric about its centre: τ_j = (j − (n−1)/2) · dt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentredGrid {
    /// Number of samples.
    pub n: usize,
    /// Step, in the signal's time unit.
    pub dt: f64,
}

impl CentredGrid {
    /// Offset of sample j from the centre of the span.
    #[inline]
    pub fn tau(&self, j: usize) -> f64 {
        (j as f64 - (self.n as f64 - 1.0) / 2.0) * self.dt
    }
    /// Half-length T of the span (the paper's interval is [−T, T]).
    pub fn half_span(&self) -> f64 {
        (self.n as f64 - 1.0) * self.dt / 2.0
    }
    /// Total length 2T of the span.
    pub fn span(&self) -> f64 {
        (self.n as f64 - 1.0) * self.dt
    }
    /// Frequency resolution 2π / (2T): the spacing of the natural Fourier grid.
    pub fn frequency_resolution(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.span()
    }
}

/// Hanning window of order p on a centred grid, with normalised weights.
#[derive(Debug, Clone)]
pub struct HanningWindow {
    grid: CentredGrid,
    order: u32,
    /// w_j, summing to one.
    weights: Vec<f64>,
    /// 2^{-p} C(2p, p+m) for m = −p..=p, divided by the raw sum of χ over the grid.
    harmonic_coefficients: Vec<f64>,
    /// Σ_j w_j (τ_j/T)^{2k}, k = 0..SERIES_TERMS: the series of W near zero.
    window_moments: [f64; SERIES_TERMS],
    /// Σ_j (s_j/h)^{2k} with s_j = j − (n−1)/2, h = (n−1)/2: the series of the Dirichlet
    /// kernel near its peaks (computed on first use; rarely needed).
    dirichlet_moments: std::sync::OnceLock<[f64; SERIES_TERMS]>,
}

/// Even moments kept in the Taylor series (terms up to y^{2·(SERIES_TERMS−1)}).
const SERIES_TERMS: usize = 11;
/// The series are used for |y| ≤ SERIES_REACH (y = x·T for W, n·δ for the Dirichlet
/// kernel): the first neglected term is then below 0.5^22/22! ≈ 2e-28.
const SERIES_REACH: f64 = 0.5;

/// Σ_k (−1)^k y^{2k}/(2k)! m_k and its first two derivatives in y.
fn even_series(moments: &[f64; SERIES_TERMS], y: f64) -> (f64, f64, f64) {
    let y2 = y * y;
    let (mut value, mut d1, mut d2) = (moments[0], 0.0, 0.0);
    // a = y^{2k}/(2k)!, b = y^{2k−1}/(2k−1)!, c = y^{2k−2}/(2k−2)!, for k ≥ 1.
    let (mut a, mut b, mut c) = (y2 / 2.0, y, 1.0);
    let mut sign = -1.0;
    for (k, m) in moments.iter().enumerate().skip(1) {
        value += sign * a * m;
        d1 += sign * b * m;
        d2 += sign * c * m;
        let (two_k, two_k_plus_1) = ((2 * k) as f64, (2 * k + 1) as f64);
        a *= y2 / (two_k_plus_1 * (two_k_plus_1 + 1.0));
        b *= y2 / (two_k * two_k_plus_1);
        c *= y2 / ((two_k - 1.0) * two_k);
        sign = -sign;
    }
    (value, d1, d2)
}

/// Σ_j weight(j) · ((j − (n−1)/2)·scale)^{2k} for k = 0..SERIES_TERMS.
fn even_moments(n: usize, scale: f64, weight: impl Fn(usize) -> f64) -> [f64; SERIES_TERMS] {
    let mut moments = [0.0; SERIES_TERMS];
    let centre = (n as f64 - 1.0) / 2.0;
    for j in 0..n {
        let x = (j as f64 - centre) * scale;
        let x2 = x * x;
        let mut power = weight(j);
        for m in moments.iter_mut() {
            *m += power;
            power *= x2;
        }
    }
    moments
}

fn binomial(n: u32, k: u32) -> f64 {
    let mut c = 1.0;
    for i in 0..k {
        c = c * (n - i) as f64 / (i + 1) as f64;
    }
    c
}

impl HanningWindow {
    /// Builds the window of order `order` (≥ 1) on `grid` (at least 2 samples).
    pub fn new(grid: CentredGrid, order: u32) -> Self {
        assert!(order >= 1, "window order must be ≥ 1");
        assert!(grid.n >= 2, "a window needs at least two samples");
        let half = grid.half_span();
        let p = order as i32;
        let raw: Vec<f64> = (0..grid.n)
            .map(|j| {
                let x = std::f64::consts::PI * grid.tau(j) / half;
                (1.0 + x.cos()).powi(p)
            })
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let scale = 2f64.powi(-p) / sum;
        let harmonic_coefficients = (-p..=p)
            .map(|m| scale * binomial(2 * order, (p + m) as u32))
            .collect();
        let window_moments = even_moments(grid.n, grid.dt / half, |j| weights[j]);
        HanningWindow {
            grid,
            order,
            weights,
            harmonic_coefficients,
            window_moments,
            dirichlet_moments: std::sync::OnceLock::new(),
        }
    }

    /// The grid the window lives on.
    pub fn grid(&self) -> CentredGrid {
        self.grid
    }
    /// Order p of the window.
    pub fn order(&self) -> u32 {
        self.order
    }
    /// Normalised weights w_j (Σ w_j = 1).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Dirichlet kernel D(x) = Σ_j e^{i x τ_j} = sin(n x dt/2) / sin(x dt/2) on the centred grid.
    fn dirichlet(&self, x: f64) -> f64 {
        let n = self.grid.n as f64;
        let half_phase = 0.5 * x * self.grid.dt;
        let s = half_phase.sin();
        if s.abs() < 1e-12 {
            // Near a multiple of π: expand to avoid 0/0. Let half_phase = kπ + δ.
            let k = (half_phase / std::f64::consts::PI).round();
            let delta = half_phase - k * std::f64::consts::PI;
            // sin(n(kπ+δ))/sin(kπ+δ) = (−1)^{k(n−1)} sin(nδ)/sin(δ), with the ratio → n.
            let sign = if ((k as i64) * (self.grid.n as i64 - 1)).rem_euclid(2) == 0 {
                1.0
            } else {
                -1.0
            };
            let ratio = if delta == 0.0 {
                n
            } else {
                (n * delta).sin() / delta.sin()
            };
            return sign * ratio;
        }
        (n * half_phase).sin() / s
    }

    /// D(x), dD/dx, d²D/dx² (see [`Self::dirichlet`]).
    fn dirichlet_with_derivatives(&self, x: f64) -> (f64, f64, f64) {
        let n = self.grid.n as f64;
        let half_dt = 0.5 * self.grid.dt;
        // D depends on x through u = x·dt/2 = kπ + δ, and D(kπ + δ) = (−1)^{k(n−1)} D(δ).
        let u = x * half_dt;
        let k = (u / std::f64::consts::PI).round();
        let delta = u - k * std::f64::consts::PI;
        let sign = if ((k as i64) * (self.grid.n as i64 - 1)).rem_euclid(2) == 0 {
            1.0
        } else {
            -1.0
        };
        let (f, f1, f2) = if (n * delta).abs() <= SERIES_REACH {
            // D = Σ_j cos(2δ s_j) = Σ_k (−1)^k y^{2k}/(2k)! ν_k with y = 2δh, h = (n−1)/2.
            let h = 0.5 * (n - 1.0);
            let moments = self
                .dirichlet_moments
                .get_or_init(|| even_moments(self.grid.n, 1.0 / h, |_| 1.0));
            let (g, g1, g2) = even_series(moments, 2.0 * h * delta);
            (g, 2.0 * h * g1, 4.0 * h * h * g2)
        } else {
            // f = sin nδ / sin δ; f' = (n cos nδ sin δ − sin nδ cos δ)/sin²δ; f'' = (1 − n²) f − 2 cot δ f'.
            let (sn, cn) = (n * delta).sin_cos();
            let (s, c) = delta.sin_cos();
            let f = sn / s;
            let f1 = (n * cn * s - sn * c) / (s * s);
            (f, f1, (1.0 - n * n) * f - 2.0 * c / s * f1)
        };
        (sign * f, sign * f1 * half_dt, sign * f2 * half_dt * half_dt)
    }

    /// W(x) and its first two derivatives dW/dx, d²W/dx².
    pub fn transform_with_derivatives(&self, x: f64) -> (f64, f64, f64) {
        let half = self.grid.half_span();
        if (x * half).abs() <= SERIES_REACH {
            let (g, g1, g2) = even_series(&self.window_moments, x * half);
            return (g, g1 * half, g2 * half * half);
        }
        let p = self.order as i32;
        let step = std::f64::consts::PI / half;
        (-p..=p)
            .zip(self.harmonic_coefficients.iter())
            .fold((0.0, 0.0, 0.0), |(a, b, c), (m, h)| {
                let (d, d1, d2) = self.dirichlet_with_derivatives(x + m as f64 * step);
                (a + h * d, b + h * d1, c + h * d2)
            })
    }

    /// W(x) = Σ_j w_j e^{i x τ_j}, real by symmetry; W(0) = 1.
    pub fn transform(&self, x: f64) -> f64 {
        let p = self.order as i32;
        let step = std::f64::consts::PI / self.grid.half_span();
        (-p..=p)
            .zip(self.harmonic_coefficients.iter())
            .map(|(m, c)| c * self.dirichlet(x + m as f64 * step))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_and_vanish_at_the_edges() {
        for order in 1..=3 {
            let w = HanningWindow::new(CentredGrid { n: 1001, dt: 0.1 }, order);
            let s: f64 = w.weights().iter().sum();
            assert!((s - 1.0).abs() < 1e-14);
            assert!(w.weights()[0].abs() < 1e-20 && w.weights()[1000].abs() < 1e-20);
        }
    }

    #[test]
    fn closed_form_transform_matches_the_direct_sum() {
        for &(n, order) in &[(1001usize, 1u32), (1000, 2), (257, 3)] {
            let w = HanningWindow::new(CentredGrid { n, dt: 0.37 }, order);
            for &x in &[
                0.0,
                1e-9,
                0.003,
                0.05,
                0.7,
                3.1,
                8.49,
                2.0 * std::f64::consts::PI / 0.37,
            ] {
                let direct: f64 = (0..n).map(|j| w.weights()[j] * (x * w.grid().tau(j)).cos()).sum();
                let closed = w.transform(x);
                assert!(
                    (direct - closed).abs() < 1e-12,
                    "n={n} p={order} x={x}: {direct} vs {closed}"
                );
            }
        }
    }

    /// W, W', W'' against the direct sums Σ w cos xτ, −Σ w τ sin xτ, −Σ w τ² cos xτ, across
    /// the series and closed-form regimes: near zero, near the zeros of the window's harmonics
    /// (xT ≈ π), at an alias of zero (x·dt = 2π) and at generic arguments.
    #[test]
    fn derivatives_of_the_transform_match_direct_sums() {
        for &(n, order) in &[(1001usize, 1u32), (1000, 2), (257, 3)] {
            let w = HanningWindow::new(CentredGrid { n, dt: 0.37 }, order);
            let half = w.grid().half_span();
            let alias = 2.0 * std::f64::consts::PI / 0.37;
            for &xt in &[
                0.0,
                1e-9,
                0.3,
                0.5,
                0.51,
                1.7,
                std::f64::consts::PI,
                std::f64::consts::PI + 1e-7,
                9.4,
                150.0,
            ] {
                for x in [xt / half, -xt / half, alias + xt / half] {
                    let direct = |f: &dyn Fn(f64) -> f64| {
                        (0..n).map(|j| w.weights()[j] * f(w.grid().tau(j))).sum::<f64>()
                    };
                    let expected = (
                        direct(&|t| (x * t).cos()),
                        -direct(&|t| t * (x * t).sin()),
                        -direct(&|t| t * t * (x * t).cos()),
                    );
                    let (v, d1, d2) = w.transform_with_derivatives(x);
                    // Errors relative to the natural scales 1, T, T² of W, W', W''.
                    assert!(
                        (v - expected.0).abs() < 1e-13,
                        "n={n} p={order} xT={xt}: W {v} vs {}",
                        expected.0
                    );
                    assert!(
                        (d1 - expected.1).abs() < 1e-13 * half,
                        "n={n} p={order} xT={xt}: W' {d1} vs {}",
                        expected.1
                    );
                    assert!(
                        (d2 - expected.2).abs() < 1e-13 * half * half,
                        "n={n} p={order} xT={xt}: W'' {d2} vs {}",
                        expected.2
                    );
                }
            }
        }
    }
}
