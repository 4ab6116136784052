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
//! image at −ω never biases its frequency; complex signals with complex exponentials. The
//! iteration is written once (`iteration.rs`), generic over the sample type; `real.rs` and
//! `complex.rs` give each basis its normal equations and projections.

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

impl SignalValues {
    fn len(&self) -> usize {
        match self {
            SignalValues::Real(v) => v.len(),
            SignalValues::Complex(v) => v.len(),
        }
    }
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
        let non_finite = values.iter().position(|v| !v.is_finite());
        Self::checked(start, step, non_finite, SignalValues::Real(values))
    }
    /// A complex signal sampled at `start + j·step`.
    pub fn complex(start: f64, step: f64, values: Vec<Complex64>) -> Result<Self, NaffError> {
        let non_finite = values
            .iter()
            .position(|v| !(v.re.is_finite() && v.im.is_finite()));
        Self::checked(start, step, non_finite, SignalValues::Complex(values))
    }
    /// The signal of `values` at `start + j·step`, after checking the grid and that no value
    /// is non-finite (`non_finite` is the index of the first that is).
    fn checked(
        start: f64,
        step: f64,
        non_finite: Option<usize>,
        values: SignalValues,
    ) -> Result<Self, NaffError> {
        check_grid(start, step, values.len())?;
        if let Some(index) = non_finite {
            return Err(NaffError::NonFinite { index, what: "value" });
        }
        Ok(Signal { start, step, values })
    }
    /// A real signal at explicit times, which must be uniform and increasing.
    pub fn real_at(times: &[f64], values: Vec<f64>) -> Result<Self, NaffError> {
        Self::at(times, values, Self::real)
    }
    /// A complex signal at explicit times, which must be uniform and increasing.
    pub fn complex_at(times: &[f64], values: Vec<Complex64>) -> Result<Self, NaffError> {
        Self::at(times, values, Self::complex)
    }
    /// `make(start, step, values)` with the grid of `times`, which must be uniform and increasing.
    fn at<T>(
        times: &[f64],
        values: Vec<T>,
        make: fn(f64, f64, Vec<T>) -> Result<Self, NaffError>,
    ) -> Result<Self, NaffError> {
        if times.len() != values.len() {
            return Err(NaffError::LengthMismatch {
                times: times.len(),
                values: values.len(),
            });
        }
        let (start, step) = uniform_grid_of(times)?;
        make(start, step, values)
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.values.len()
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
        SignalValues::Real(v) => iteration::run(&window, v.as_slice(), options)?,
        SignalValues::Complex(v) => iteration::run(&window, v.as_slice(), options)?,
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

mod iteration;

mod real;

mod complex;
