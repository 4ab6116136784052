//! The NAFF iteration (`equ:naff` … `equ:poids`): find the strongest frequency of the
//! remainder, refine it to full precision, project the signal on the span of all
//! frequencies found so far (a Gram–Schmidt projection, done here as the equivalent
//! windowed least squares with the exact Gram matrix of the window), subtract, repeat.
//!
//! Stopping: a maximum term count, an amplitude floor, or a new frequency falling within
//! the resolution limit of an earlier one (the paper's criterion). After the iteration, an
//! optional refinement (in the spirit of the iterative method the paper cites, Champenois
//! 1998) re-locates each frequency on the signal from which all *other* terms have been
//! removed, which removes the bias that unresolved neighbours put on each frequency.
//!
//! Real signals are analysed with real sinusoids (cos ωτ, sin ωτ), so a term's mirror
//! image at −ω never biases its frequency; complex signals with complex exponentials.

use super::fourier::{self, SpectrumSeeder};
use super::window::{CentredGrid, HanningWindow};
use super::NaffError;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Samples of a signal on a uniform time grid.
#[derive(Debug, Clone)]
pub struct Signal {
    start: f64,
    step: f64,
    values: SignalValues,
}

#[derive(Debug, Clone)]
enum SignalValues {
    Real(Vec<f64>),
    Complex(Vec<Complex64>),
}

/// Whether a signal (and so its spectrum) is real or complex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SignalKind {
    Real,
    Complex,
}

/// Fewest samples NAFF accepts.
pub const MIN_SAMPLES: usize = 16;

fn check_grid(start: f64, step: f64, n: usize) -> Result<(), NaffError> {
    if n < MIN_SAMPLES {
        return Err(NaffError::TooFewSamples {
            found: n,
            needed: MIN_SAMPLES,
        });
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(NaffError::BadStep { step });
    }
    if !start.is_finite() {
        return Err(NaffError::NonFinite {
            index: 0,
            what: "time",
        });
    }
    Ok(())
}

/// Checks that `times` is strictly increasing and uniform; returns (start, step).
pub fn uniform_grid_of(times: &[f64]) -> Result<(f64, f64), NaffError> {
    if times.len() < MIN_SAMPLES {
        return Err(NaffError::TooFewSamples {
            found: times.len(),
            needed: MIN_SAMPLES,
        });
    }
    if let Some(i) = times.iter().position(|t| !t.is_finite()) {
        return Err(NaffError::NonFinite {
            index: i,
            what: "time",
        });
    }
    let n = times.len();
    let step = (times[n - 1] - times[0]) / (n as f64 - 1.0);
    for i in 1..n {
        let dt = times[i] - times[i - 1];
        if dt <= 0.0 {
            return Err(NaffError::NotIncreasing {
                index: i,
                previous: times[i - 1],
                time: times[i],
            });
        }
        if (dt - step).abs() > 1e-6 * step {
            return Err(NaffError::NotUniform {
                index: i,
                step: dt,
                expected: step,
            });
        }
    }
    Ok((times[0], step))
}

impl Signal {
    /// A real signal sampled at `start + j·step`.
    pub fn real(start: f64, step: f64, values: Vec<f64>) -> Result<Self, NaffError> {
        check_grid(start, step, values.len())?;
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(NaffError::NonFinite {
                index: i,
                what: "value",
            });
        }
        Ok(Signal {
            start,
            step,
            values: SignalValues::Real(values),
        })
    }
    /// A complex signal sampled at `start + j·step`.
    pub fn complex(start: f64, step: f64, values: Vec<Complex64>) -> Result<Self, NaffError> {
        check_grid(start, step, values.len())?;
        if let Some(i) = values
            .iter()
            .position(|v| !(v.re.is_finite() && v.im.is_finite()))
        {
            return Err(NaffError::NonFinite {
                index: i,
                what: "value",
            });
        }
        Ok(Signal {
            start,
            step,
            values: SignalValues::Complex(values),
        })
    }
    /// A real signal at explicit times, which must be uniform and increasing.
    pub fn real_at(times: &[f64], values: Vec<f64>) -> Result<Self, NaffError> {
        if times.len() != values.len() {
            return Err(NaffError::LengthMismatch {
                times: times.len(),
                values: values.len(),
            });
        }
        let (start, step) = uniform_grid_of(times)?;
        Self::real(start, step, values)
    }
    /// A complex signal at explicit times, which must be uniform and increasing.
    pub fn complex_at(times: &[f64], values: Vec<Complex64>) -> Result<Self, NaffError> {
        if times.len() != values.len() {
            return Err(NaffError::LengthMismatch {
                times: times.len(),
                values: values.len(),
            });
        }
        let (start, step) = uniform_grid_of(times)?;
        Self::complex(start, step, values)
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        match &self.values {
            SignalValues::Real(v) => v.len(),
            SignalValues::Complex(v) => v.len(),
        }
    }
    /// Always false: a signal has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Real or complex.
    pub fn kind(&self) -> SignalKind {
        match &self.values {
            SignalValues::Real(_) => SignalKind::Real,
            SignalValues::Complex(_) => SignalKind::Complex,
        }
    }
    /// Time of the first sample.
    pub fn start(&self) -> f64 {
        self.start
    }
    /// Sampling step.
    pub fn step(&self) -> f64 {
        self.step
    }
    /// Time of the middle of the span.
    pub fn centre(&self) -> f64 {
        self.start + 0.5 * (self.len() as f64 - 1.0) * self.step
    }
}

/// Settings of the analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct NaffOptions {
    /// Largest number of terms (a real term counts once, for its ±ω pair).
    pub max_terms: usize,
    /// Order p of the Hanning window χ (`equ:prodscal`).
    pub window_order: u32,
    /// Terms of smaller modulus stop the analysis (in the signal's unit; 0 disables).
    pub amplitude_floor: f64,
    /// A new frequency closer than this many resolution units 2π/(2T) to an earlier one
    /// stops the analysis (the paper's resolution criterion).
    pub min_separation_resolutions: f64,
    /// Sweeps of the final frequency refinement (0 disables it).
    pub refinement_sweeps: usize,
    /// Epoch at which phases and complex amplitudes are given (same time unit as the signal).
    pub epoch: f64,
}

impl Default for NaffOptions {
    fn default() -> Self {
        NaffOptions {
            max_terms: 30,
            window_order: 1,
            amplitude_floor: 0.0,
            min_separation_resolutions: 1.0,
            refinement_sweeps: 4,
            epoch: 0.0,
        }
    }
}

/// One quasi-periodic term.
///
/// For a complex signal it contributes `amplitude · e^{iω(t − epoch)}`; for a real signal
/// `Re(amplitude · e^{iω(t − epoch)}) = |amplitude| cos(ω(t − epoch) + arg amplitude)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Term {
    /// Frequency ω, rad per time unit of the signal.
    pub frequency: f64,
    /// Complex amplitude at the epoch.
    pub amplitude: Complex64,
}

impl Term {
    /// |amplitude|.
    pub fn modulus(&self) -> f64 {
        self.amplitude.norm()
    }
    /// Phase at the epoch, rad.
    pub fn phase_rad(&self) -> f64 {
        self.amplitude.arg()
    }
    /// Period 2π/ω in the signal's time unit (infinite for ω = 0).
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.frequency
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum StopReason {
    /// The requested number of terms was reached.
    MaxTerms,
    /// The next term was weaker than the amplitude floor (it is not kept).
    AmplitudeFloor { frequency: f64, modulus: f64 },
    /// The next frequency fell within the resolution limit of a kept one (it is not kept):
    /// the two cannot be separated on this span.
    CloseFrequencies {
        candidate: f64,
        existing: f64,
        separation_resolutions: f64,
    },
    /// Nothing measurable is left in the remainder.
    Exhausted,
}

/// The result of a frequency analysis.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Spectrum {
    pub kind: SignalKind,
    /// Terms in the order they were found (roughly decreasing amplitude).
    pub terms: Vec<Term>,
    pub stop: StopReason,
    pub epoch: f64,
    /// Resolution 2π/(2T) of the span, rad per time unit.
    pub resolution: f64,
    /// First and last sample times.
    pub span: (f64, f64),
    /// Root-mean-square (window-weighted) of the remainder, over that of the signal.
    pub relative_residual: f64,
}

impl Spectrum {
    /// Value of the quasi-periodic representation at time t.
    pub fn evaluate(&self, t: f64) -> Complex64 {
        let mut z = Complex64::new(0.0, 0.0);
        for term in &self.terms {
            z += term.amplitude * Complex64::from_polar(1.0, term.frequency * (t - self.epoch));
        }
        match self.kind {
            SignalKind::Real => Complex64::new(z.re, 0.0),
            SignalKind::Complex => z,
        }
    }
    /// Terms sorted by decreasing modulus (ties broken by frequency, for determinism).
    pub fn by_amplitude(&self) -> Vec<Term> {
        let mut t = self.terms.clone();
        t.sort_by(|a, b| {
            b.modulus()
                .total_cmp(&a.modulus())
                .then(a.frequency.total_cmp(&b.frequency))
        });
        t
    }
}

/// What one extraction gives: the terms (ω, amplitude at the centre of the span), why the
/// iteration stopped, and the relative residual left.
type Extraction = (Vec<(f64, Complex64)>, StopReason, f64);

/// Runs NAFF on a signal.
pub fn analyse(signal: &Signal, options: &NaffOptions) -> Result<Spectrum, NaffError> {
    if options.window_order == 0 {
        return Err(NaffError::BadOption {
            name: "window_order",
            reason: "must be at least 1".into(),
        });
    }
    if options.max_terms == 0 {
        return Err(NaffError::BadOption {
            name: "max_terms",
            reason: "must be at least 1".into(),
        });
    }
    if !(options.min_separation_resolutions >= 0.0) {
        return Err(NaffError::BadOption {
            name: "min_separation_resolutions",
            reason: "must be ≥ 0".into(),
        });
    }
    let grid = CentredGrid {
        n: signal.len(),
        dt: signal.step,
    };
    let window = HanningWindow::new(grid, options.window_order);
    let centre = signal.centre();
    let span = (signal.start, signal.start + grid.span());
    let (terms, stop, relative_residual) = match &signal.values {
        SignalValues::Real(v) => real::run(&window, v, options)?,
        SignalValues::Complex(v) => complex::run(&window, v, options)?,
    };
    // Move phases from the centre of the span to the requested epoch.
    let shift = options.epoch - centre;
    let terms = terms
        .into_iter()
        .map(|(w, a)| Term {
            frequency: w,
            amplitude: a * Complex64::from_polar(1.0, w * shift),
        })
        .collect();
    Ok(Spectrum {
        kind: signal.kind(),
        terms,
        stop,
        epoch: options.epoch,
        resolution: grid.frequency_resolution(),
        span,
        relative_residual,
    })
}

/// Solves the symmetric positive system G x = b (Cholesky, LU as fallback).
fn solve_symmetric(g: DMatrix<f64>, b: DVector<f64>) -> Result<DVector<f64>, NaffError> {
    if let Some(ch) = g.clone().cholesky() {
        return Ok(ch.solve(&b));
    }
    g.lu().solve(&b).ok_or(NaffError::SingularProjection)
}

/// Outcome of [`newton_maximise`]: the frequency found and the last evaluation made, at
/// `evaluated_at` (within one Newton step of `frequency` when the iteration converged).
struct NewtonResult<P> {
    frequency: f64,
    evaluated_at: f64,
    evaluation: P,
}

/// Maximises a function of ω given its slope and curvature, with a safeguarded Newton
/// iteration inside [lo, hi]. `eval` returns (slope, curvature, the evaluation it made).
/// `scale` is the frequency resolution: the iteration stops once a Newton step is below
/// `tolerance` of it (quadratic convergence then leaves an error of order its square), or
/// the bracket has shrunk to 1e-12 of it.
fn newton_maximise<P>(
    mut lo: f64,
    mut hi: f64,
    start: f64,
    scale: f64,
    tolerance: f64,
    mut eval: impl FnMut(f64) -> (f64, f64, P),
) -> NewtonResult<P> {
    let mut w = start.clamp(lo, hi);
    let mut evaluations = 1;
    let (mut slope, mut curvature, mut evaluation) = eval(w);
    loop {
        if slope > 0.0 {
            lo = w;
        } else {
            hi = w;
        }
        let newton = if curvature < 0.0 {
            w - slope / curvature
        } else {
            f64::NAN
        };
        if newton.is_finite() && (newton - w).abs() <= tolerance * scale {
            return NewtonResult {
                frequency: newton.clamp(lo.min(w), hi.max(w)),
                evaluated_at: w,
                evaluation,
            };
        }
        let next = if newton.is_finite() && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 1e-12 * scale || evaluations >= MAX_NEWTON_EVALUATIONS {
            return NewtonResult {
                frequency: next,
                evaluated_at: w,
                evaluation,
            };
        }
        w = next;
        evaluations += 1;
        (slope, curvature, evaluation) = eval(w);
    }
}

/// Most evaluations one Newton search makes.
const MAX_NEWTON_EVALUATIONS: usize = 60;

/// A projection evaluated within this many resolution units of the frequency finally
/// chosen is carried to it by a Taylor expansion instead of a new pass over the data (the
/// expansion error is then below 1e-17 relative).
const TAYLOR_REACH: f64 = 1e-6;

/// A remainder whose weighted power is below this fraction of the signal's (an rms of
/// 1e-13 relative) is round-off: the analysis stops as exhausted.
const ROUND_OFF_POWER: f64 = 1e-26;

/// Newton tolerance (in resolution units) of the final frequency determination.
const FINE_TOLERANCE: f64 = 1e-9;
/// Newton tolerance during the search, when a refinement follows and fixes the rest.
const SEARCH_TOLERANCE: f64 = 1e-6;
/// A refinement sweep that moves no frequency by more than this (resolution units) ends it:
/// each sweep shrinks the remaining error by the small coupling between terms.
const SWEEP_CONVERGED: f64 = 1e-8;

mod real {
    use super::*;

    /// State of a real analysis: frequencies (ω ≥ 0, ω = 0 for a constant) and the
    /// coefficients of cos ωτ and sin ωτ about the centre of the span.
    struct Model {
        freqs: Vec<f64>,
        cos_coef: Vec<f64>,
        sin_coef: Vec<f64>,
        /// <f, cos ω τ> and <f, sin ω τ> of the signal, cached per frequency.
        rhs: Vec<(f64, f64)>,
    }

    fn solve(window: &HanningWindow, m: &mut Model) -> Result<(), NaffError> {
        let k = m.freqs.len();
        let wt = |x: f64| window.transform(x);
        // Even block: cosines (a constant is the cosine at ω = 0).
        let g_even = DMatrix::from_fn(k, k, |i, j| {
            0.5 * (wt(m.freqs[i] - m.freqs[j]) + wt(m.freqs[i] + m.freqs[j]))
        });
        let b_even = DVector::from_fn(k, |i, _| m.rhs[i].0);
        let c = solve_symmetric(g_even, b_even)?;
        // Odd block: sines, for ω > 0 only.
        let odd: Vec<usize> = (0..k).filter(|&i| m.freqs[i] > 0.0).collect();
        let ko = odd.len();
        let g_odd = DMatrix::from_fn(ko, ko, |a, b| {
            let (i, j) = (odd[a], odd[b]);
            0.5 * (wt(m.freqs[i] - m.freqs[j]) - wt(m.freqs[i] + m.freqs[j]))
        });
        let b_odd = DVector::from_fn(ko, |a, _| m.rhs[odd[a]].1);
        let s = if ko > 0 {
            solve_symmetric(g_odd, b_odd)?
        } else {
            DVector::zeros(0)
        };
        m.cos_coef = c.iter().copied().collect();
        m.sin_coef = vec![0.0; k];
        for (a, &i) in odd.iter().enumerate() {
            m.sin_coef[i] = s[a];
        }
        Ok(())
    }

    fn residual(window: &HanningWindow, signal: &[f64], m: &Model, out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(signal);
        fourier::add_real_terms(window, out, &m.freqs, &m.cos_coef, &m.sin_coef, -1.0);
    }

    /// Locates the frequency of the strongest sinusoid of `data` plus `added` (a term
    /// (ω, cos coefficient, sin coefficient) whose projection is added in closed form), near `seed`.
    fn refine(
        window: &HanningWindow,
        data: &[f64],
        added: Option<(f64, f64, f64)>,
        seed: f64,
        half_width: f64,
        tolerance: f64,
    ) -> NewtonResult<fourier::RealProjection> {
        let resolution = window.grid().frequency_resolution();
        let lo = (seed - half_width).max(1e-3 * resolution);
        let hi = seed + half_width;
        newton_maximise(lo, hi, seed, resolution, tolerance, |w| {
            let mut sums = fourier::real_sums_with_derivatives(window, data, w);
            if let Some((frequency, c, s)) = added {
                sums = sums.plus(&fourier::CosSinSums::of_term(window, w, frequency, c, s));
            }
            let p = fourier::RealProjection::from_sums(window, w, sums);
            (p.d1, p.d2, p)
        })
    }

    /// Σ over the model's terms (all but `skip`) of their windowed sums against cos ωτ and
    /// sin ωτ, in closed form: <cos ω_j τ, cos ωτ> = ½[W(ω−ω_j) + W(ω+ω_j)],
    /// <sin ω_j τ, sin ωτ> = ½[W(ω−ω_j) − W(ω+ω_j)], and the cross sums vanish because the
    /// grid and the window are symmetric about the centre.
    fn model_sums(window: &HanningWindow, m: &Model, skip: Option<usize>, omega: f64) -> (f64, f64) {
        let (mut c, mut s) = (0.0, 0.0);
        for j in (0..m.freqs.len()).filter(|&j| Some(j) != skip) {
            let (minus, plus) = (
                window.transform(omega - m.freqs[j]),
                window.transform(omega + m.freqs[j]),
            );
            c += m.cos_coef[j] * 0.5 * (minus + plus);
            s += m.sin_coef[j] * 0.5 * (minus - plus);
        }
        (c, s)
    }

    /// <signal, cos ωτ> and <signal, sin ωτ> at the frequency `found` located on
    /// data = signal − (model terms other than `skip`): the search's last projection of the
    /// data, carried to the frequency by Taylor expansion, plus the removed terms in closed
    /// form. Falls back to a pass over the signal if the last projection is too far away.
    fn signal_sums(
        window: &HanningWindow,
        signal: &[f64],
        m: &Model,
        skip: Option<usize>,
        found: &NewtonResult<fourier::RealProjection>,
    ) -> (f64, f64) {
        let omega = found.frequency;
        let delta = omega - found.evaluated_at;
        if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
            return fourier::real_cos_sin_sums(window, signal, omega);
        }
        let (dc, ds) = found.evaluation.sums_shifted_by(delta);
        let (mc, ms) = model_sums(window, m, skip, omega);
        (dc + mc, ds + ms)
    }

    fn weighted_power(window: &HanningWindow, data: &[f64]) -> f64 {
        window.weights().iter().zip(data).map(|(w, d)| w * d * d).sum()
    }

    /// Re-locates each frequency on the signal with every other term removed, then
    /// re-projects; repeats until no frequency moves (at most `sweeps` times).
    fn refine_all(
        window: &HanningWindow,
        signal: &[f64],
        m: &mut Model,
        r: &mut Vec<f64>,
        sweeps: usize,
    ) -> Result<(), NaffError> {
        let resolution = window.grid().frequency_resolution();
        residual(window, signal, m, r);
        for _ in 0..sweeps {
            let mut largest_change: f64 = 0.0;
            let mut new_freqs = m.freqs.clone();
            let mut new_rhs = m.rhs.clone();
            for i in 0..m.freqs.len() {
                if m.freqs[i] == 0.0 {
                    continue;
                }
                // The remainder with term i put back (in closed form).
                let term = (m.freqs[i], m.cos_coef[i], m.sin_coef[i]);
                let found = refine(
                    window,
                    r,
                    Some(term),
                    m.freqs[i],
                    0.5 * resolution,
                    FINE_TOLERANCE,
                );
                largest_change = largest_change.max((found.frequency - m.freqs[i]).abs() / resolution);
                new_freqs[i] = found.frequency;
                new_rhs[i] = signal_sums(window, signal, m, Some(i), &found);
            }
            m.freqs = new_freqs;
            m.rhs = new_rhs;
            solve(window, m)?;
            residual(window, signal, m, r);
            if largest_change < SWEEP_CONVERGED {
                break;
            }
        }
        Ok(())
    }

    pub(super) fn run(
        window: &HanningWindow,
        signal: &[f64],
        options: &NaffOptions,
    ) -> Result<Extraction, NaffError> {
        let grid = window.grid();
        let resolution = grid.frequency_resolution();
        let mut seeder = SpectrumSeeder::new(grid.n);
        let mut m = Model {
            freqs: vec![],
            cos_coef: vec![],
            sin_coef: vec![],
            rhs: vec![],
        };
        let mut r = signal.to_vec();
        let signal_power = weighted_power(window, signal);
        let search_tolerance = if options.refinement_sweeps > 0 {
            SEARCH_TOLERANCE
        } else {
            FINE_TOLERANCE
        };
        let stop;
        let mut retried = false;
        loop {
            if m.freqs.len() >= options.max_terms {
                stop = StopReason::MaxTerms;
                break;
            }
            if weighted_power(window, &r) <= ROUND_OFF_POWER * signal_power {
                stop = StopReason::Exhausted;
                break;
            }
            let (seed, bin) = seeder.strongest_real(window, &r);
            // A peak in the first bin is the constant part of the signal.
            let (w, rhs) = if seed < 0.5 * bin {
                (0.0, fourier::real_cos_sin_sums(window, signal, 0.0))
            } else {
                let found = refine(window, &r, None, seed, 2.0 * bin, search_tolerance);
                (found.frequency, signal_sums(window, signal, &m, None, &found))
            };
            if let Some(&near) = m
                .freqs
                .iter()
                .min_by(|a, b| (*a - w).abs().total_cmp(&(*b - w).abs()))
            {
                let sep = (near - w).abs() / resolution;
                if sep < options.min_separation_resolutions {
                    // Perhaps only the leftover of a term located with the coarse search
                    // tolerance: refine everything once and search again before giving up.
                    if !retried && options.refinement_sweeps > 0 {
                        retried = true;
                        refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
                        continue;
                    }
                    stop = StopReason::CloseFrequencies {
                        candidate: w,
                        existing: near,
                        separation_resolutions: sep,
                    };
                    break;
                }
            }
            retried = false;
            m.freqs.push(w);
            m.rhs.push(rhs);
            solve(window, &mut m)?;
            let last = m.freqs.len() - 1;
            let modulus = m.cos_coef[last].hypot(m.sin_coef[last]);
            if modulus < options.amplitude_floor {
                m.freqs.pop();
                m.rhs.pop();
                solve(window, &mut m)?;
                stop = StopReason::AmplitudeFloor {
                    frequency: w,
                    modulus,
                };
                break;
            }
            residual(window, signal, &m, &mut r);
        }
        if m.freqs.is_empty() {
            return Ok((vec![], stop, 1.0));
        }
        refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
        let rel = (weighted_power(window, &r) / signal_power).sqrt();
        // cos/sin coefficients about the centre → complex amplitude A with term = Re(A e^{iωτ}).
        let terms = (0..m.freqs.len())
            .map(|i| (m.freqs[i], Complex64::new(m.cos_coef[i], -m.sin_coef[i])))
            .collect();
        Ok((terms, stop, rel))
    }
}

mod complex {
    use super::*;

    struct Model {
        freqs: Vec<f64>,
        amps: Vec<Complex64>,
        rhs: Vec<Complex64>,
    }

    fn solve(window: &HanningWindow, m: &mut Model) -> Result<(), NaffError> {
        let k = m.freqs.len();
        let g = DMatrix::from_fn(k, k, |i, j| window.transform(m.freqs[i] - m.freqs[j]));
        let re = solve_symmetric(g.clone(), DVector::from_fn(k, |i, _| m.rhs[i].re))?;
        let im = solve_symmetric(g, DVector::from_fn(k, |i, _| m.rhs[i].im))?;
        m.amps = (0..k).map(|i| Complex64::new(re[i], im[i])).collect();
        Ok(())
    }

    fn residual(window: &HanningWindow, signal: &[Complex64], m: &Model, out: &mut Vec<Complex64>) {
        out.clear();
        out.extend_from_slice(signal);
        fourier::add_complex_terms(window, out, &m.freqs, &m.amps, -1.0);
    }

    /// Locates the frequency of the strongest exponential of `data` plus `added` (a term
    /// (ω, amplitude) whose projection is added in closed form), near `seed`.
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

    /// <signal, e^{iωτ}> at the frequency `found` located on data = signal − (model terms
    /// other than `skip`): the last projection of the data carried to the frequency by Taylor
    /// expansion, plus the removed terms in closed form, <a_j e^{iω_j τ}, e^{iωτ}> = a_j W(ω − ω_j).
    /// Falls back to a pass over the signal if the last projection is too far away.
    fn signal_sum(
        window: &HanningWindow,
        signal: &[Complex64],
        m: &Model,
        skip: Option<usize>,
        found: &NewtonResult<fourier::ComplexProjection>,
    ) -> Complex64 {
        let omega = found.frequency;
        let delta = omega - found.evaluated_at;
        if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
            return fourier::complex_projection(window, signal, omega).value;
        }
        let removed: Complex64 = (0..m.freqs.len())
            .filter(|&j| Some(j) != skip)
            .map(|j| m.amps[j] * window.transform(omega - m.freqs[j]))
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

    /// Re-locates each frequency on the signal with every other term removed, then
    /// re-projects; repeats until no frequency moves (at most `sweeps` times).
    fn refine_all(
        window: &HanningWindow,
        signal: &[Complex64],
        m: &mut Model,
        r: &mut Vec<Complex64>,
        sweeps: usize,
    ) -> Result<(), NaffError> {
        let resolution = window.grid().frequency_resolution();
        residual(window, signal, m, r);
        for _ in 0..sweeps {
            let mut largest_change: f64 = 0.0;
            let mut new_freqs = m.freqs.clone();
            let mut new_rhs = m.rhs.clone();
            for i in 0..m.freqs.len() {
                // The remainder with term i put back (in closed form).
                let found = refine(
                    window,
                    r,
                    Some((m.freqs[i], m.amps[i])),
                    m.freqs[i],
                    0.5 * resolution,
                    FINE_TOLERANCE,
                );
                largest_change = largest_change.max((found.frequency - m.freqs[i]).abs() / resolution);
                new_freqs[i] = found.frequency;
                new_rhs[i] = signal_sum(window, signal, m, Some(i), &found);
            }
            m.freqs = new_freqs;
            m.rhs = new_rhs;
            solve(window, m)?;
            residual(window, signal, m, r);
            if largest_change < SWEEP_CONVERGED {
                break;
            }
        }
        Ok(())
    }

    pub(super) fn run(
        window: &HanningWindow,
        signal: &[Complex64],
        options: &NaffOptions,
    ) -> Result<Extraction, NaffError> {
        let grid = window.grid();
        let resolution = grid.frequency_resolution();
        let mut seeder = SpectrumSeeder::new(grid.n);
        let mut m = Model {
            freqs: vec![],
            amps: vec![],
            rhs: vec![],
        };
        let mut r = signal.to_vec();
        let signal_power = weighted_power(window, signal);
        let search_tolerance = if options.refinement_sweeps > 0 {
            SEARCH_TOLERANCE
        } else {
            FINE_TOLERANCE
        };
        let stop;
        let mut retried = false;
        loop {
            if m.freqs.len() >= options.max_terms {
                stop = StopReason::MaxTerms;
                break;
            }
            if weighted_power(window, &r) <= ROUND_OFF_POWER * signal_power {
                stop = StopReason::Exhausted;
                break;
            }
            let (seed, bin) = seeder.strongest_complex(window, &r);
            let found = refine(window, &r, None, seed, 2.0 * bin, search_tolerance);
            let w = found.frequency;
            let rhs = signal_sum(window, signal, &m, None, &found);
            if let Some(&near) = m
                .freqs
                .iter()
                .min_by(|a, b| (*a - w).abs().total_cmp(&(*b - w).abs()))
            {
                let sep = (near - w).abs() / resolution;
                if sep < options.min_separation_resolutions {
                    // Perhaps only the leftover of a term located with the coarse search
                    // tolerance: refine everything once and search again before giving up.
                    if !retried && options.refinement_sweeps > 0 {
                        retried = true;
                        refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
                        continue;
                    }
                    stop = StopReason::CloseFrequencies {
                        candidate: w,
                        existing: near,
                        separation_resolutions: sep,
                    };
                    break;
                }
            }
            retried = false;
            m.freqs.push(w);
            m.rhs.push(rhs);
            solve(window, &mut m)?;
            let modulus = m.amps[m.freqs.len() - 1].norm();
            if modulus < options.amplitude_floor {
                m.freqs.pop();
                m.rhs.pop();
                solve(window, &mut m)?;
                stop = StopReason::AmplitudeFloor {
                    frequency: w,
                    modulus,
                };
                break;
            }
            residual(window, signal, &m, &mut r);
        }
        if m.freqs.is_empty() {
            return Ok((vec![], stop, 1.0));
        }
        refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
        let rel = (weighted_power(window, &r) / signal_power).sqrt();
        Ok((
            m.freqs.iter().copied().zip(m.amps.iter().copied()).collect(),
            stop,
            rel,
        ))
    }
}
