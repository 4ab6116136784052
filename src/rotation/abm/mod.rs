//! Fixed-step Adams–Bashforth–Moulton predictor–corrector of order 10, the integrator
//! the paper uses for the 100-year rotation runs (section "Numerical integrations":
//! Hamilton's equations `equ:equhamil` in the modified Andoyer variables `equ:modified`).
//!
//! Files: [`coefficients`] (the exact rational Adams weights), `starter` (the
//! Gragg–Bulirsch–Stoer start), `stepping` (the integrator and the PECE steps); this file holds
//! the public interface (systems, settings, errors) and re-exports the rest. The global order
//! (10, or 11 with the higher corrector) is shown by `tests/abm.rs`
//! (`tenth_order_convergence_on_kepler_orbit_forward_and_backward`,
//! `eleventh_order_convergence_with_the_higher_corrector`).
//!
//! # Method
//!
//! On the uniform grid `t_n = t_0 + n h` (`h` may be negative: backward in time) the
//! integrator keeps the derivatives `f_n, f_{n-1}, …, f_{n-9}` in a ring buffer and takes
//! each step in PECE mode:
//!
//! * **P**: the 10-step Adams–Bashforth formula (order 10) predicts `y*_{n+1}`;
//! * **E**: `f*_{n+1} = f(t_{n+1}, y*_{n+1})`;
//! * **C**: an Adams–Moulton formula corrects, `y_{n+1} = y_n + h (β*_0 f*_{n+1} + Σ β*_i f_{n+1-i})`;
//! * **E**: `f_{n+1} = f(t_{n+1}, y_{n+1})` replaces the oldest derivative of the history.
//!
//! **Which corrector.** The default corrector is the Adams–Moulton formula of order 10
//! (nodes `t_{n+1}, t_n, …, t_{n-8}`), so the whole scheme has global order 10, the order
//! the paper names; predictor and corrector then share the same order, so their
//! difference is a (Milne) estimate of the local error, reported in
//! [`AbmIntegration::max_local_error_estimates`]. Pairing the 10-step predictor with the
//! order-11 corrector (all ten stored derivatives plus `f*_{n+1}`) gives a PECE scheme of
//! order 11 at the same cost; it is available as [`CorrectorOrder::OneAbovePredictor`]
//! (tested to converge at order 11). It was 2 to 25 times more accurate at the steps
//! tested, but its stability interval on the imaginary axis is shorter
//! (`h ω < 0.125` instead of `0.144`).
//!
//! **Measured behaviour** (see `tests/abm.rs`). Stability: on `y'' = −ω² y` the default
//! scheme is stable for `h ω < 0.144` (found both from the roots of its characteristic
//! polynomial and by integration), so the step must resolve the fastest *free* frequency
//! of the system with about 44 steps per period. Pre-asymptotic range: the local error is
//! `γ*_10 h^11 y^(11)` plus an `h^12` term that contains `β*_0 γ_10 h ∂f/∂y y^(11)`;
//! since `|γ*_10| ≈ 0.0068` is small and `β*_0 γ_10 ≈ 0.080`, that second term matters
//! once `h ‖∂f/∂y‖` exceeds a few hundredths. On a Kepler orbit (e = 0.1), halving the step
//! divides the error by 750–800 rather than 1024 everywhere above round-off; on a weakly
//! coupled forced problem the ratio is 840–1150.
//!
//! **Coefficients.** They are not typed in: [`adams_bashforth_weights`] and
//! [`adams_moulton_weights`] derive them exactly, in `i128` rational arithmetic, from the
//! backward-difference coefficients `γ_j` (Adams–Bashforth) and `γ*_j` (Adams–Moulton).
//! Those are the Taylor coefficients of `−t/((1−t) ln(1−t))` and `−t/ln(1−t)`;
//! multiplying each generating function by `−ln(1−t)/t = Σ_m t^m/(m+1)` gives the
//! triangular recurrences `Σ_{i≤j} γ_i/(j+1−i) = 1` and `Σ_{i≤j} γ*_i/(j+1−i) = δ_{j0}`.
//! The backward differences are then expanded into ordinates with binomial coefficients.
//! The `f64` weights are the correctly rounded quotients of the exact rationals.
//!
//! **Start.** The first `order − 1` steps have no derivative history. Each of them is
//! taken with a Gragg–Bulirsch–Stoer step: the modified midpoint rule with `2, 4, …, 2L`
//! substeps, extrapolated to zero substep length by Aitken–Neville in `h²` (order `2L`,
//! 16 by default). The step is split into 2, 4, … sub-intervals until the extrapolation
//! error estimate is below a relative tolerance (`1e-14` by default), so the start is
//! accurate to round-off and does not limit the global order.
//!
//! **Round-off and long runs.** The state increments are added with compensated (Kahan)
//! summation; node times are computed as `t_0 + n h`, never accumulated. No allocation
//! happens after [`AbmIntegrator::begin`]: all work arrays, the ring buffer of derivatives
//! and the extrapolation tableau are allocated once. An integration can be continued with
//! [`AbmIntegration::advance`]; the state and the derivative history travel together.

pub mod coefficients;
mod starter;
mod stepping;

pub use coefficients::{
    adams_bashforth_difference_coefficients, adams_bashforth_weights, adams_moulton_difference_coefficients,
    adams_moulton_weights, CoefficientError, Rational,
};
pub use stepping::{integrate, AbmDiagnostics, AbmIntegration, AbmIntegrator};

// ---------------------------------------------------------------------------------------
// Systems and observers
// ---------------------------------------------------------------------------------------

/// A first-order system `dy/dt = f(t, y)` whose dimension is known at run time.
///
/// The evaluation may fail (for example when a spline ephemeris is asked for a time
/// outside its span); the integrator then stops with [`AbmError::RightHandSide`], naming
/// the step and time.
pub trait OdeSystem {
    /// Error returned by a failed evaluation of the right-hand side.
    type Error: std::error::Error + 'static;

    /// Number of components of the state.
    fn dimension(&self) -> usize;

    /// Writes `f(time, state)` into `derivative` (both slices have [`Self::dimension`] entries).
    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Self::Error>;
}

/// Adapts a closure `FnMut(t, y, dydt) -> Result<(), E>` to an [`OdeSystem`].
#[derive(Debug, Clone)]
pub struct FnSystem<F> {
    dimension: usize,
    function: F,
}

impl<F> FnSystem<F> {
    /// A system of `dimension` components whose right-hand side is `function`.
    pub fn new(dimension: usize, function: F) -> Self {
        FnSystem { dimension, function }
    }
}

impl<F, E> OdeSystem for FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    E: std::error::Error + 'static,
{
    type Error = E;

    fn dimension(&self) -> usize {
        self.dimension
    }

    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), E> {
        (self.function)(time, state, derivative)
    }
}

// ---------------------------------------------------------------------------------------
// Configuration and errors
// ---------------------------------------------------------------------------------------

/// Order of the Adams–Moulton corrector relative to the Adams–Bashforth predictor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorrectorOrder {
    /// Corrector of the predictor's order (default): PECE order = predictor order, and the
    /// predictor–corrector difference is a Milne estimate of the local error.
    SameAsPredictor,
    /// Corrector one order higher, using every stored derivative: PECE order = predictor
    /// order + 1.
    OneAbovePredictor,
}

/// Settings of the self-starting Gragg–Bulirsch–Stoer phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StarterConfig {
    /// Number `L` of modified-midpoint solutions (with 2, 4, …, 2L substeps) combined by
    /// extrapolation; the extrapolated value has order `2L`. At least 2.
    pub extrapolation_levels: usize,
    /// Accepted relative size of the extrapolation error estimate, per component.
    pub relative_tolerance: f64,
    /// Smallest scale a component's error is measured against (default 0: purely relative).
    /// A component that starts at zero (e.g. a wobble variable at the equilibrium) has only
    /// its own tiny increment as scale, and the round-off of the node times (|t| ulp) then
    /// dominates its estimate; a floor makes the test absolute below it.
    pub absolute_scale_floor: f64,
    /// Largest number of sub-intervals a start step may be split into (powers of two are tried).
    pub max_substeps: u32,
}

impl Default for StarterConfig {
    fn default() -> Self {
        StarterConfig {
            extrapolation_levels: 8,
            relative_tolerance: 1e-14,
            absolute_scale_floor: 0.0,
            max_substeps: 64,
        }
    }
}

/// Settings of an [`AbmIntegrator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbmConfig {
    /// Number of stored derivatives = order of the Adams–Bashforth predictor (10 in the paper).
    pub predictor_order: usize,
    /// Order of the corrector relative to the predictor.
    pub corrector: CorrectorOrder,
    /// Settings of the starting phase.
    pub starter: StarterConfig,
}

impl Default for AbmConfig {
    /// The paper's integrator: 10-step predictor, order-10 corrector, default start.
    fn default() -> Self {
        AbmConfig {
            predictor_order: 10,
            corrector: CorrectorOrder::SameAsPredictor,
            starter: StarterConfig::default(),
        }
    }
}

/// An invalid [`AbmConfig`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AbmConfigError {
    /// `predictor_order` was zero.
    #[error("AbmConfig.predictor_order must be at least 1")]
    ZeroPredictorOrder,
    /// `starter.extrapolation_levels` was below 2.
    #[error("StarterConfig.extrapolation_levels must be at least 2 (got {levels})")]
    TooFewExtrapolationLevels {
        /// The rejected value.
        levels: usize,
    },
    /// `starter.relative_tolerance` was not a finite positive number.
    #[error("StarterConfig.relative_tolerance must be finite and positive (got {tolerance})")]
    InvalidStarterTolerance {
        /// The rejected value.
        tolerance: f64,
    },
    /// `starter.max_substeps` was zero.
    #[error("StarterConfig.max_substeps must be at least 1")]
    ZeroMaxSubsteps,
    /// The coefficients could not be derived.
    #[error(transparent)]
    Coefficients(#[from] CoefficientError),
}

/// Failure of an integration. `E` is the error type of the system's right-hand side.
///
/// `step` is the index `n` of the node being computed when the failure happened (the
/// state at nodes `< n` was completed); `time` is the time of the failing evaluation,
/// which inside the starting phase may lie between `t_{n−1}` and `t_n`. After an error
/// the [`AbmIntegration`] still holds the last completed node.
#[derive(Debug, thiserror::Error)]
pub enum AbmError<E: std::error::Error + 'static> {
    /// The integrator settings are invalid.
    #[error("invalid integrator configuration: {0}")]
    Config(#[from] AbmConfigError),
    /// The system has no component.
    #[error("the system has dimension 0")]
    EmptySystem,
    /// A state slice does not match the system's dimension.
    #[error("{parameter} has {found} components but the system has dimension {expected}")]
    DimensionMismatch {
        /// Which argument ("initial_state" or "system").
        parameter: &'static str,
        /// Dimension of the system.
        expected: usize,
        /// Length received.
        found: usize,
    },
    /// The step size is zero or not finite.
    #[error("step_size = {step_size} must be finite and nonzero")]
    InvalidStepSize {
        /// The rejected step.
        step_size: f64,
    },
    /// The step size is too small to change the time in floating point.
    #[error("step_size = {step_size} does not change initial_time = {initial_time} in f64")]
    StepBelowTimeResolution {
        /// The rejected step.
        step_size: f64,
        /// The initial time.
        initial_time: f64,
    },
    /// The initial time is not finite.
    #[error("initial_time = {initial_time} is not finite")]
    NonFiniteInitialTime {
        /// The rejected time.
        initial_time: f64,
    },
    /// A component of the initial state is not finite.
    #[error("initial_state[{component}] = {value} is not finite")]
    NonFiniteInitialState {
        /// Index of the component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The output interval is zero.
    #[error("output_every must be at least 1 step")]
    ZeroOutputInterval,
    /// The right-hand side returned an error.
    #[error("right-hand side failed at step {step} (t = {time}): {source}")]
    RightHandSide {
        /// Node being computed.
        step: u64,
        /// Time of the failing evaluation.
        time: f64,
        /// The system's error.
        #[source]
        source: E,
    },
    /// The right-hand side returned a NaN or an infinity.
    #[error("derivative component {component} is not finite ({value}) at step {step} (t = {time})")]
    NonFiniteDerivative {
        /// Node being computed.
        step: u64,
        /// Time of the evaluation.
        time: f64,
        /// Index of the first non-finite component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The predicted or corrected state contains a NaN or an infinity.
    #[error("state component {component} became non-finite ({value}) at step {step} (t = {time})")]
    NonFiniteState {
        /// Node being computed.
        step: u64,
        /// Time of that node.
        time: f64,
        /// Index of the first non-finite component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The starting phase could not reach its tolerance.
    #[error(
        "starting step {step} (t = {time}) reached a relative error estimate of {estimate:e} \
         with {substeps} substeps, above StarterConfig.relative_tolerance = {tolerance:e}"
    )]
    StarterDidNotConverge {
        /// Node being computed.
        step: u64,
        /// Time of that node.
        time: f64,
        /// Best relative error estimate reached.
        estimate: f64,
        /// Sub-intervals used in the last attempt.
        substeps: u32,
        /// The tolerance asked for.
        tolerance: f64,
    },
}

/// Ring-buffer slot preceding `slot` (one step older), without an integer division.
fn previous_slot(slot: usize, slots: usize) -> usize {
    if slot == 0 {
        slots - 1
    } else {
        slot - 1
    }
}

fn first_non_finite(values: &[f64]) -> Option<usize> {
    values.iter().position(|value| !value.is_finite())
}

/// Fails with [`AbmError::NonFiniteState`] at the first non-finite component of `state`, the
/// state of node `step` at `time`.
fn require_finite_state<E: std::error::Error + 'static>(
    state: &[f64],
    step: u64,
    time: f64,
) -> Result<(), AbmError<E>> {
    match first_non_finite(state) {
        Some(component) => Err(AbmError::NonFiniteState {
            step,
            time,
            component,
            value: state[component],
        }),
        None => Ok(()),
    }
}

/// Evaluates the right-hand side, counting the call and checking the result is finite.
fn evaluate_checked<S: OdeSystem>(
    system: &mut S,
    step: u64,
    time: f64,
    state: &[f64],
    derivative: &mut [f64],
    evaluation_count: &mut u64,
) -> Result<(), AbmError<S::Error>> {
    *evaluation_count += 1;
    system
        .derivative(time, state, derivative)
        .map_err(|source| AbmError::RightHandSide { step, time, source })?;
    if let Some(component) = first_non_finite(derivative) {
        return Err(AbmError::NonFiniteDerivative {
            step,
            time,
            component,
            value: derivative[component],
        });
    }
    Ok(())
}
