//! NAFF of a real signal: the model is a sum of cos ωτ and sin ωτ terms about the centre
//! of the span (a constant is the cosine at ω = 0), fitted by the even and odd normal
//! equations; the search runs on ω ≥ 0. The [`Sample`] of `f64` for the iteration of
//! `iteration.rs`.

use super::iteration::Sample;
use super::*;

/// The coefficients of cos ωτ and sin ωτ about the centre of the span, per term.
#[derive(Debug, Clone, Default)]
pub(super) struct CosSinCoefficients {
    cos_coef: Vec<f64>,
    sin_coef: Vec<f64>,
}

/// Σ over the model's terms (all but `skip`) of their windowed sums against cos ωτ and
/// sin ωτ, in closed form: <cos ω_j τ, cos ωτ> = ½[W(ω−ω_j) + W(ω+ω_j)],
/// <sin ω_j τ, sin ωτ> = ½[W(ω−ω_j) − W(ω+ω_j)], and the cross sums vanish because the
/// grid and the window are symmetric about the centre.
fn model_sums(
    window: &HanningWindow,
    freqs: &[f64],
    m: &CosSinCoefficients,
    skip: Option<usize>,
    omega: f64,
) -> (f64, f64) {
    let (mut c, mut s) = (0.0, 0.0);
    for j in (0..freqs.len()).filter(|&j| Some(j) != skip) {
        let (minus, plus) = (
            window.transform(omega - freqs[j]),
            window.transform(omega + freqs[j]),
        );
        c += m.cos_coef[j] * 0.5 * (minus + plus);
        s += m.sin_coef[j] * 0.5 * (minus - plus);
    }
    (c, s)
}

impl Sample for f64 {
    type Amplitudes = CosSinCoefficients;
    /// (cos coefficient, sin coefficient).
    type Amplitude = (f64, f64);
    /// (<f, cos ωτ>, <f, sin ωτ>).
    type Sums = (f64, f64);
    type Projection = fourier::RealProjection;

    fn solve(
        window: &HanningWindow,
        freqs: &[f64],
        rhs: &[(f64, f64)],
    ) -> Result<CosSinCoefficients, NaffError> {
        let k = freqs.len();
        let wt = |x: f64| window.transform(x);
        // Even block: cosines (a constant is the cosine at ω = 0).
        let g_even = DMatrix::from_fn(k, k, |i, j| {
            0.5 * (wt(freqs[i] - freqs[j]) + wt(freqs[i] + freqs[j]))
        });
        let b_even = DVector::from_fn(k, |i, _| rhs[i].0);
        let c = solve_symmetric(g_even, b_even)?;
        // Odd block: sines, for ω > 0 only.
        let odd: Vec<usize> = (0..k).filter(|&i| freqs[i] > 0.0).collect();
        let ko = odd.len();
        let g_odd = DMatrix::from_fn(ko, ko, |a, b| {
            let (i, j) = (odd[a], odd[b]);
            0.5 * (wt(freqs[i] - freqs[j]) - wt(freqs[i] + freqs[j]))
        });
        let b_odd = DVector::from_fn(ko, |a, _| rhs[odd[a]].1);
        let s = if ko > 0 {
            solve_symmetric(g_odd, b_odd)?
        } else {
            DVector::zeros(0)
        };
        let mut sin_coef = vec![0.0; k];
        for (a, &i) in odd.iter().enumerate() {
            sin_coef[i] = s[a];
        }
        Ok(CosSinCoefficients {
            cos_coef: c.iter().copied().collect(),
            sin_coef,
        })
    }

    fn amplitude(amplitudes: &CosSinCoefficients, i: usize) -> (f64, f64) {
        (amplitudes.cos_coef[i], amplitudes.sin_coef[i])
    }

    fn subtract_model(window: &HanningWindow, out: &mut [f64], freqs: &[f64], m: &CosSinCoefficients) {
        fourier::add_real_terms(window, out, freqs, &m.cos_coef, &m.sin_coef, -1.0);
    }

    fn refine(
        window: &HanningWindow,
        data: &[f64],
        added: Option<(f64, (f64, f64))>,
        seed: f64,
        half_width: f64,
        tolerance: f64,
    ) -> NewtonResult<fourier::RealProjection> {
        let resolution = window.grid().frequency_resolution();
        let lo = (seed - half_width).max(1e-3 * resolution);
        let hi = seed + half_width;
        newton_maximise(lo, hi, seed, resolution, tolerance, |w| {
            let mut sums = fourier::real_sums_with_derivatives(window, data, w);
            if let Some((frequency, (c, s))) = added {
                sums = sums.plus(&fourier::CosSinSums::of_term(window, w, frequency, c, s));
            }
            let p = fourier::RealProjection::from_sums(window, w, sums);
            (p.d1, p.d2, p)
        })
    }

    fn signal_sums(
        window: &HanningWindow,
        signal: &[f64],
        freqs: &[f64],
        m: &CosSinCoefficients,
        skip: Option<usize>,
        found: &NewtonResult<fourier::RealProjection>,
    ) -> (f64, f64) {
        let omega = found.frequency;
        let delta = omega - found.evaluated_at;
        if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
            return fourier::real_cos_sin_sums(window, signal, omega);
        }
        let (dc, ds) = found.evaluation.sums_shifted_by(delta);
        let (mc, ms) = model_sums(window, freqs, m, skip, omega);
        (dc + mc, ds + ms)
    }

    fn weighted_power(window: &HanningWindow, data: &[f64]) -> f64 {
        window.weights().iter().zip(data).map(|(w, d)| w * d * d).sum()
    }

    fn strongest(seeder: &mut SpectrumSeeder, window: &HanningWindow, data: &[f64]) -> (f64, f64) {
        seeder.strongest_real(window, data)
    }

    /// A peak in the first bin is the constant part of the signal.
    fn constant_sums(window: &HanningWindow, signal: &[f64], seed: f64, bin: f64) -> Option<(f64, f64)> {
        (seed < 0.5 * bin).then(|| fourier::real_cos_sin_sums(window, signal, 0.0))
    }

    /// The constant (ω = 0) stays where it is.
    fn is_refined(frequency: f64) -> bool {
        frequency != 0.0
    }

    fn modulus((c, s): (f64, f64)) -> f64 {
        c.hypot(s)
    }

    /// cos/sin coefficients about the centre → complex amplitude A with term = Re(A e^{iωτ}).
    fn complex_amplitude((c, s): (f64, f64)) -> Complex64 {
        Complex64::new(c, -s)
    }
}
