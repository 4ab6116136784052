//! NAFF of a complex signal: the model is a sum of complex exponentials a e^{iωτ} about
//! the centre of the span, fitted by one symmetric system solved for the real and the imaginary
//! parts; the search runs on both signs of ω. The [`Sample`] of `Complex64` for the iteration
//! of `iteration.rs`.

use super::iteration::Sample;
use super::*;

impl Sample for Complex64 {
    type Amplitudes = Vec<Complex64>;
    type Amplitude = Complex64;
    /// <f, e^{iωτ}>.
    type Sums = Complex64;
    type Projection = fourier::ComplexProjection;

    fn solve(window: &HanningWindow, freqs: &[f64], rhs: &[Complex64]) -> Result<Vec<Complex64>, NaffError> {
        let k = freqs.len();
        let g = DMatrix::from_fn(k, k, |i, j| window.transform(freqs[i] - freqs[j]));
        let re = solve_symmetric(g.clone(), DVector::from_fn(k, |i, _| rhs[i].re))?;
        let im = solve_symmetric(g, DVector::from_fn(k, |i, _| rhs[i].im))?;
        Ok((0..k).map(|i| Complex64::new(re[i], im[i])).collect())
    }

    fn amplitude(amplitudes: &Vec<Complex64>, i: usize) -> Complex64 {
        amplitudes[i]
    }

    fn subtract_model(window: &HanningWindow, out: &mut [Complex64], freqs: &[f64], amps: &Vec<Complex64>) {
        fourier::add_complex_terms(window, out, freqs, amps, -1.0);
    }

    fn refine(
        window: &HanningWindow,
        data: &[Complex64],
        added: Option<(f64, Complex64)>,
        seed: f64,
        half_width: f64,
        tolerance: f64,
    ) -> NewtonResult<fourier::ComplexProjection> {
        let resolution = window.grid().frequency_resolution();
        newton_maximise(
            seed - half_width,
            seed + half_width,
            seed,
            resolution,
            tolerance,
            |w| {
                let mut p = fourier::complex_projection(window, data, w);
                if let Some((frequency, a)) = added {
                    p = p.plus_term(window, w, frequency, a);
                }
                (p.slope(), p.curvature(), p)
            },
        )
    }

    /// The removed terms in closed form: <a_j e^{iω_j τ}, e^{iωτ}> = a_j W(ω − ω_j).
    fn signal_sums(
        window: &HanningWindow,
        signal: &[Complex64],
        freqs: &[f64],
        amps: &Vec<Complex64>,
        skip: Option<usize>,
        found: &NewtonResult<fourier::ComplexProjection>,
    ) -> Complex64 {
        let omega = found.frequency;
        let delta = omega - found.evaluated_at;
        if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
            return fourier::complex_projection(window, signal, omega).value;
        }
        let removed: Complex64 = (0..freqs.len())
            .filter(|&j| Some(j) != skip)
            .map(|j| amps[j] * window.transform(omega - freqs[j]))
            .sum();
        found.evaluation.value_shifted_by(delta) + removed
    }

    fn weighted_power(window: &HanningWindow, data: &[Complex64]) -> f64 {
        window
            .weights()
            .iter()
            .zip(data)
            .map(|(w, d)| w * d.norm_sqr())
            .sum()
    }

    fn strongest(seeder: &mut SpectrumSeeder, window: &HanningWindow, data: &[Complex64]) -> (f64, f64) {
        seeder.strongest_complex(window, data)
    }

    /// Every peak is refined (a constant is the term at ω ≈ 0).
    fn constant_sums(_: &HanningWindow, _: &[Complex64], _: f64, _: f64) -> Option<Complex64> {
        None
    }

    fn is_refined(_: f64) -> bool {
        true
    }

    fn modulus(amplitude: Complex64) -> f64 {
        amplitude.norm()
    }

    fn complex_amplitude(amplitude: Complex64) -> Complex64 {
        amplitude
    }
}
