//! Frequency analysis of quasi-periodic signals: Laskar's NAFF, as the paper uses it
//! (`equ:naff`, `equ:philas`, `equ:prodscal`, `equ:poids`).
//!
//! A signal sampled on a uniform grid over [t0, t1] is written as Σ a_k e^{iω_k t}
//! (complex signals) or Σ |a_k| cos(ω_k t + θ_k) (real signals). Frequencies are refined
//! to full double precision (the FFT only seeds the search), amplitudes are the windowed
//! least-squares projection on all terms found (Gram–Schmidt equivalent), and the
//! iteration stops at a term count, an amplitude floor, or when a new frequency is not
//! resolved from an earlier one. [`combination`] names terms by integer combinations of
//! fundamental frequencies and folds them into the paper's printed conventions.
//!
//! [`validate_options`] bounds the settings to the range where the analysis is meaningful
//! and numerically sound (see [`MAX_WINDOW_ORDER`], [`MAX_TERMS`], [`EPOCH_REACH_SPANS`]);
//! [`input::CsvSignal::analyse`] adds the dynamic-range normalisation of values and time.

pub mod analysis;
pub mod combination;
pub mod fourier;
pub mod input;
pub mod series;
pub mod window;

pub use analysis::{analyse, NaffOptions, Signal, SignalKind, Spectrum, StopReason, Term};
pub use combination::{
    fold_to_convention, CombinationSpace, Fundamental, Identification, SeriesConvention, SignedTerm,
};

/// Errors of the frequency analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NaffError {
    #[error("signal has {found} samples; NAFF needs at least {needed}")]
    TooFewSamples { found: usize, needed: usize },
    #[error("sampling step must be positive and finite, got {step}")]
    BadStep { step: f64 },
    #[error("non-finite {what} at sample {index}")]
    NonFinite { index: usize, what: &'static str },
    #[error("time is not increasing at sample {index}: {time} after {previous}")]
    NotIncreasing { index: usize, previous: f64, time: f64 },
    #[error("time grid is not uniform at sample {index}: step {step}, expected {expected}")]
    NotUniform { index: usize, step: f64, expected: f64 },
    #[error("{times} times but {values} values")]
    LengthMismatch { times: usize, values: usize },
    #[error("invalid option `{name}`: {reason}")]
    BadOption { name: &'static str, reason: String },
    #[error("the projection on the terms found is singular (frequencies too close)")]
    SingularProjection,
    #[error("the {what} is not representable in double precision: {reason}")]
    Unrepresentable { what: &'static str, reason: String },
}

/// Largest order p of the Hanning window χ_p (`equ:poids`).
///
/// χ_p ∝ (1 + cos(πτ/T))^p = 2^p cos^{2p}(πτ/2T) ≈ 2^p exp(−p (πτ/2T)²): its rms width is
/// 2T/(π√(2p)), a tenth of the half-span T at p = 20, so higher orders only discard data,
/// and the main lobe of its transform spans 2(p+1) resolution units, so neighbouring lines
/// overlap ever more. Round-off grows with p as well: the closed-form transform sums 2p+1
/// Dirichlet kernels with coefficients up to 2^{-p} C(2p, p) ~ 2^p, which cancel, so two close
/// lines lose frequency digits beyond p = 20 and a weak line can be lost altogether; from
/// p ≈ 515 C(2p, p) overflows and every amplitude is NaN. The bound keeps the analysis at
/// round-off accuracy.
pub const MAX_WINDOW_ORDER: u32 = 20;

/// Largest number of terms one analysis may look for. Each term costs passes over the
/// data and the projection's Gram matrix grows as its square; the paper's longest tables
/// have a few tens of terms. The bound only refuses requests that cannot be meant.
pub const MAX_TERMS: usize = 1000;

/// The epoch of the phases may lie at most this many span lengths from the centre of the
/// sampled span: a frequency error δω moves the phase at the epoch by δω·|epoch − centre|,
/// so a phase carried 100 spans away already multiplies a frequency error of 1e-6
/// resolution units into 6e-4 rad.
pub const EPOCH_REACH_SPANS: f64 = 100.0;

/// Checks the settings of an analysis: window order in 1..=[`MAX_WINDOW_ORDER`], term
/// count in 1..=[`MAX_TERMS`], a finite epoch, a finite non-negative amplitude floor and
/// separation. (Where the epoch may lie depends on the signal: see
/// [`input::CsvSignal::analyse`].) Errors name the option's field.
pub fn validate_options(options: &NaffOptions) -> Result<(), NaffError> {
    let bad = |name: &'static str, reason: String| Err(NaffError::BadOption { name, reason });
    if !(1..=MAX_WINDOW_ORDER).contains(&options.window_order) {
        return bad(
            "window_order",
            format!("{} is not in 1..={MAX_WINDOW_ORDER}", options.window_order),
        );
    }
    if !(1..=MAX_TERMS).contains(&options.max_terms) {
        return bad(
            "max_terms",
            format!("{} is not in 1..={MAX_TERMS}", options.max_terms),
        );
    }
    if !options.epoch.is_finite() {
        return bad("epoch", format!("{} is not finite", options.epoch));
    }
    if !(options.amplitude_floor.is_finite() && options.amplitude_floor >= 0.0) {
        return bad(
            "amplitude_floor",
            format!("{} is not finite and ≥ 0", options.amplitude_floor),
        );
    }
    if !(options.min_separation_resolutions.is_finite() && options.min_separation_resolutions >= 0.0) {
        return bad(
            "min_separation_resolutions",
            format!("{} is not finite and ≥ 0", options.min_separation_resolutions),
        );
    }
    Ok(())
}
