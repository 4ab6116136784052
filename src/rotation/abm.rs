//! Fixed-step Adams–Bashforth–Moulton predictor–corrector of order 10, the integrator
//! the paper uses for the 100-year rotation runs (section "Numerical integrations":
//! Hamilton's equations `equ:equhamil` in the modified Andoyer variables `equ:modified`).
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

use std::fmt;

// ---------------------------------------------------------------------------------------
// Exact rational arithmetic
// ---------------------------------------------------------------------------------------

/// An exact fraction `numerator / denominator` in lowest terms with a positive denominator.
///
/// Only what the derivation of Adams coefficients needs; every operation is checked and
/// returns `None` on `i128` overflow or division by zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    numerator: i128,
    denominator: i128,
}

fn greatest_common_divisor(a: u128, b: u128) -> u128 {
    let (mut a, mut b) = (a, b);
    while b != 0 {
        let remainder = a % b;
        a = b;
        b = remainder;
    }
    a
}

impl Rational {
    /// The fraction 0/1.
    pub const ZERO: Rational = Rational {
        numerator: 0,
        denominator: 1,
    };
    /// The fraction 1/1.
    pub const ONE: Rational = Rational {
        numerator: 1,
        denominator: 1,
    };

    /// The reduced fraction `numerator / denominator`; `None` if the denominator is zero
    /// or the reduction overflows.
    pub fn new(numerator: i128, denominator: i128) -> Option<Self> {
        if denominator == 0 {
            return None;
        }
        let divisor = greatest_common_divisor(numerator.unsigned_abs(), denominator.unsigned_abs());
        let divisor = i128::try_from(divisor).ok()?;
        let (mut numerator, mut denominator) = (numerator / divisor, denominator / divisor);
        if denominator < 0 {
            numerator = numerator.checked_neg()?;
            denominator = denominator.checked_neg()?;
        }
        Some(Rational {
            numerator,
            denominator,
        })
    }

    /// The integer `value` as a fraction.
    pub fn integer(value: i128) -> Self {
        Rational {
            numerator: value,
            denominator: 1,
        }
    }

    /// Numerator of the reduced fraction (carries the sign).
    pub fn numerator(self) -> i128 {
        self.numerator
    }

    /// Denominator of the reduced fraction (always positive).
    pub fn denominator(self) -> i128 {
        self.denominator
    }

    /// `self + other`, or `None` on overflow.
    pub fn checked_add(self, other: Rational) -> Option<Rational> {
        let divisor = i128::try_from(greatest_common_divisor(
            self.denominator.unsigned_abs(),
            other.denominator.unsigned_abs(),
        ))
        .ok()?;
        let common = (self.denominator / divisor).checked_mul(other.denominator)?;
        let left = self.numerator.checked_mul(common / self.denominator)?;
        let right = other.numerator.checked_mul(common / other.denominator)?;
        Rational::new(left.checked_add(right)?, common)
    }

    /// `-self`, or `None` on overflow.
    pub fn checked_neg(self) -> Option<Rational> {
        Some(Rational {
            numerator: self.numerator.checked_neg()?,
            denominator: self.denominator,
        })
    }

    /// `self − other`, or `None` on overflow.
    pub fn checked_sub(self, other: Rational) -> Option<Rational> {
        self.checked_add(other.checked_neg()?)
    }

    /// `self × other`, or `None` on overflow (factors are cross-reduced first).
    pub fn checked_mul(self, other: Rational) -> Option<Rational> {
        let gcd_a = i128::try_from(greatest_common_divisor(
            self.numerator.unsigned_abs(),
            other.denominator.unsigned_abs(),
        ))
        .ok()?
        .max(1);
        let gcd_b = i128::try_from(greatest_common_divisor(
            other.numerator.unsigned_abs(),
            self.denominator.unsigned_abs(),
        ))
        .ok()?
        .max(1);
        let numerator = (self.numerator / gcd_a).checked_mul(other.numerator / gcd_b)?;
        let denominator = (self.denominator / gcd_b).checked_mul(other.denominator / gcd_a)?;
        Rational::new(numerator, denominator)
    }

    /// `self ÷ other`, or `None` if `other` is zero or on overflow.
    pub fn checked_div(self, other: Rational) -> Option<Rational> {
        let reciprocal = Rational::new(other.denominator, other.numerator)?;
        self.checked_mul(reciprocal)
    }

    /// The nearest `f64`. Exact integers up to 2^53 in both parts (the case of all Adams
    /// weights up to order 12) give the correctly rounded quotient.
    pub fn to_f64(self) -> f64 {
        self.numerator as f64 / self.denominator as f64
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.numerator, self.denominator)
    }
}

// ---------------------------------------------------------------------------------------
// Adams coefficients
// ---------------------------------------------------------------------------------------

/// Failure to derive Adams coefficients.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CoefficientError {
    /// Zero terms were requested for the formula named by `family`.
    #[error("{family} coefficients: at least one term is needed")]
    ZeroTerms {
        /// Which formula ("Adams–Bashforth" or "Adams–Moulton").
        family: &'static str,
    },
    /// The exact derivation overflowed `i128` (orders far beyond any practical use).
    #[error("{family} coefficients with {terms} terms overflow exact i128 rational arithmetic")]
    Overflow {
        /// Which formula ("Adams–Bashforth" or "Adams–Moulton").
        family: &'static str,
        /// Number of terms requested.
        terms: usize,
    },
}

const ADAMS_BASHFORTH: &str = "Adams–Bashforth";
const ADAMS_MOULTON: &str = "Adams–Moulton";

/// Solves the triangular recurrence `Σ_{i=0}^{j} c_i / (j + 1 − i) = rhs(j)` for `c_0 … c_{terms−1}`.
fn solve_log_series_recurrence(terms: usize, rhs: impl Fn(usize) -> Rational) -> Option<Vec<Rational>> {
    let mut coefficients: Vec<Rational> = Vec::with_capacity(terms);
    for j in 0..terms {
        let mut value = rhs(j);
        for (i, &earlier) in coefficients.iter().enumerate() {
            let divisor = i128::try_from(j + 1 - i).ok()?;
            value = value.checked_sub(earlier.checked_div(Rational::integer(divisor))?)?;
        }
        // The coefficient of c_j itself is 1/(j + 1 − j) = 1.
        coefficients.push(value);
    }
    Some(coefficients)
}

/// Backward-difference coefficients `γ_0 … γ_{terms−1}` of the Adams–Bashforth family
/// (`y_{n+1} = y_n + h Σ_j γ_j ∇^j f_n`): Taylor coefficients of `−t/((1−t) ln(1−t))`.
/// `γ_k` is also the local error constant of the `k`-step formula.
pub fn adams_bashforth_difference_coefficients(terms: usize) -> Result<Vec<Rational>, CoefficientError> {
    if terms == 0 {
        return Err(CoefficientError::ZeroTerms {
            family: ADAMS_BASHFORTH,
        });
    }
    solve_log_series_recurrence(terms, |_| Rational::ONE).ok_or(CoefficientError::Overflow {
        family: ADAMS_BASHFORTH,
        terms,
    })
}

/// Backward-difference coefficients `γ*_0 … γ*_{terms−1}` of the Adams–Moulton family
/// (`y_{n+1} = y_n + h Σ_j γ*_j ∇^j f_{n+1}`): Taylor coefficients of `−t/ln(1−t)`.
/// `γ*_k` is also the local error constant of the formula of order `k`.
pub fn adams_moulton_difference_coefficients(terms: usize) -> Result<Vec<Rational>, CoefficientError> {
    if terms == 0 {
        return Err(CoefficientError::ZeroTerms {
            family: ADAMS_MOULTON,
        });
    }
    solve_log_series_recurrence(terms, |j| if j == 0 { Rational::ONE } else { Rational::ZERO }).ok_or(
        CoefficientError::Overflow {
            family: ADAMS_MOULTON,
            terms,
        },
    )
}

/// Rewrites `Σ_j d_j ∇^j g_0` as `Σ_i w_i g_{−i}`: `w_i = (−1)^i Σ_{j≥i} d_j C(j, i)`.
fn backward_differences_to_ordinates(differences: &[Rational]) -> Option<Vec<Rational>> {
    let terms = differences.len();
    // Pascal's triangle, row j holds C(j, 0..=j).
    let mut binomial_rows: Vec<Vec<i128>> = Vec::with_capacity(terms);
    for j in 0..terms {
        let mut row = vec![1_i128; j + 1];
        for i in 1..j {
            row[i] = binomial_rows[j - 1][i - 1].checked_add(binomial_rows[j - 1][i])?;
        }
        binomial_rows.push(row);
    }
    let mut weights = Vec::with_capacity(terms);
    for i in 0..terms {
        let mut weight = Rational::ZERO;
        for (difference, row) in differences.iter().zip(&binomial_rows).skip(i) {
            weight = weight.checked_add(difference.checked_mul(Rational::integer(row[i]))?)?;
        }
        if i % 2 == 1 {
            weight = weight.checked_neg()?;
        }
        weights.push(weight);
    }
    Some(weights)
}

/// Exact weights of the `order`-step Adams–Bashforth formula (order `order`):
/// `y_{n+1} = y_n + h Σ_{i=0}^{order−1} w_i f_{n−i}`.
pub fn adams_bashforth_weights(order: usize) -> Result<Vec<Rational>, CoefficientError> {
    let differences = adams_bashforth_difference_coefficients(order)?;
    backward_differences_to_ordinates(&differences).ok_or(CoefficientError::Overflow {
        family: ADAMS_BASHFORTH,
        terms: order,
    })
}

/// Exact weights of the Adams–Moulton formula of order `order` (it uses `order` nodes):
/// `y_{n+1} = y_n + h Σ_{i=0}^{order−1} w_i f_{n+1−i}`.
pub fn adams_moulton_weights(order: usize) -> Result<Vec<Rational>, CoefficientError> {
    let differences = adams_moulton_difference_coefficients(order)?;
    backward_differences_to_ordinates(&differences).ok_or(CoefficientError::Overflow {
        family: ADAMS_MOULTON,
        terms: order,
    })
}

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

// ---------------------------------------------------------------------------------------
// Integrator
// ---------------------------------------------------------------------------------------

/// A configured Adams–Bashforth–Moulton integrator: settings plus `f64` weights.
/// Cheap to clone; an [`AbmIntegration`] carries its own copy.
#[derive(Debug, Clone)]
pub struct AbmIntegrator {
    config: AbmConfig,
    /// Weight of `f_{n−i}` in the predictor, `i = 0 … order−1`.
    predictor_weights: Vec<f64>,
    /// Weight of `f*_{n+1}` in the corrector.
    corrector_weight_of_prediction: f64,
    /// Weight of `f_{n+1−i}` in the corrector, `i = 1 …` (index 0 here is `f_n`).
    corrector_weights_of_history: Vec<f64>,
    /// Factor turning `|y_corrected − y_predicted|` into the local error estimate.
    local_error_factor: f64,
}

impl AbmIntegrator {
    /// Builds an integrator, deriving its weights exactly (see the module notes).
    pub fn new(config: AbmConfig) -> Result<Self, AbmConfigError> {
        let order = config.predictor_order;
        if order == 0 {
            return Err(AbmConfigError::ZeroPredictorOrder);
        }
        if config.starter.extrapolation_levels < 2 {
            return Err(AbmConfigError::TooFewExtrapolationLevels {
                levels: config.starter.extrapolation_levels,
            });
        }
        let tolerance = config.starter.relative_tolerance;
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(AbmConfigError::InvalidStarterTolerance { tolerance });
        }
        if config.starter.max_substeps == 0 {
            return Err(AbmConfigError::ZeroMaxSubsteps);
        }
        let floor = config.starter.absolute_scale_floor;
        if !(floor.is_finite() && floor >= 0.0) {
            return Err(AbmConfigError::InvalidStarterTolerance { tolerance: floor });
        }
        let predictor_weights: Vec<f64> = adams_bashforth_weights(order)?
            .into_iter()
            .map(Rational::to_f64)
            .collect();
        let corrector_order = match config.corrector {
            CorrectorOrder::SameAsPredictor => order,
            CorrectorOrder::OneAbovePredictor => order + 1,
        };
        let corrector_weights = adams_moulton_weights(corrector_order)?;
        let local_error_factor = match config.corrector {
            // Predictor error ≈ γ_k h^{k+1} y^{(k+1)}, corrector error ≈ γ*_k h^{k+1} y^{(k+1)};
            // their difference is (γ_k − γ*_k) = γ_{k−1} times the same quantity.
            CorrectorOrder::SameAsPredictor => {
                let gamma = adams_bashforth_difference_coefficients(order)?;
                let gamma_star = adams_moulton_difference_coefficients(order + 1)?;
                (gamma_star[order].to_f64() / gamma[order - 1].to_f64()).abs()
            }
            // The difference then estimates the predictor's error, a bound for the corrector's.
            CorrectorOrder::OneAbovePredictor => 1.0,
        };
        Ok(AbmIntegrator {
            config,
            predictor_weights,
            corrector_weight_of_prediction: corrector_weights[0].to_f64(),
            corrector_weights_of_history: corrector_weights[1..].iter().map(|w| w.to_f64()).collect(),
            local_error_factor,
        })
    }

    /// The paper's integrator: 10-step Adams–Bashforth predictor with the order-10
    /// Adams–Moulton corrector (PECE, global order 10), default start.
    pub fn tenth_order() -> Result<Self, AbmConfigError> {
        AbmIntegrator::new(AbmConfig::default())
    }

    /// The settings.
    pub fn config(&self) -> &AbmConfig {
        &self.config
    }

    /// Global order of convergence of the PECE scheme.
    pub fn order(&self) -> usize {
        match self.config.corrector {
            CorrectorOrder::SameAsPredictor => self.config.predictor_order,
            CorrectorOrder::OneAbovePredictor => self.config.predictor_order + 1,
        }
    }

    /// The predictor weights in `f64` (weight of `f_{n−i}` at index `i`).
    pub fn predictor_weights(&self) -> &[f64] {
        &self.predictor_weights
    }

    /// Validates the inputs, allocates every buffer of the run and evaluates `f(t_0, y_0)`.
    /// No step is taken; call [`AbmIntegration::advance`].
    pub fn begin<S: OdeSystem>(
        &self,
        system: &mut S,
        initial_time: f64,
        initial_state: &[f64],
        step_size: f64,
    ) -> Result<AbmIntegration, AbmError<S::Error>> {
        let dimension = system.dimension();
        if dimension == 0 {
            return Err(AbmError::EmptySystem);
        }
        if initial_state.len() != dimension {
            return Err(AbmError::DimensionMismatch {
                parameter: "initial_state",
                expected: dimension,
                found: initial_state.len(),
            });
        }
        if !initial_time.is_finite() {
            return Err(AbmError::NonFiniteInitialTime { initial_time });
        }
        if !(step_size.is_finite() && step_size != 0.0) {
            return Err(AbmError::InvalidStepSize { step_size });
        }
        if initial_time + step_size == initial_time {
            return Err(AbmError::StepBelowTimeResolution {
                step_size,
                initial_time,
            });
        }
        if let Some(component) = first_non_finite(initial_state) {
            return Err(AbmError::NonFiniteInitialState {
                component,
                value: initial_state[component],
            });
        }
        let order = self.config.predictor_order;
        let levels = self.config.starter.extrapolation_levels;
        let mut integration = AbmIntegration {
            integrator: self.clone(),
            initial_time,
            step_size,
            step_index: 0,
            dimension,
            state: initial_state.to_vec(),
            compensation: vec![0.0; dimension],
            history: vec![0.0; order * dimension],
            newest_slot: 0,
            stored_derivatives: 0,
            predicted: vec![0.0; dimension],
            predicted_derivative: vec![0.0; dimension],
            corrected: vec![0.0; dimension],
            corrected_compensation: vec![0.0; dimension],
            final_derivative: vec![0.0; dimension],
            accumulator: vec![0.0; dimension],
            starter: ExtrapolationWorkspace::new(dimension, levels, self.config.starter.absolute_scale_floor),
            max_local_error_estimates: vec![0.0; dimension],
            diagnostics: AbmDiagnostics::default(),
        };
        evaluate_checked(
            system,
            0,
            initial_time,
            initial_state,
            &mut integration.history[..dimension],
            &mut integration.diagnostics.derivative_evaluations,
        )?;
        integration.stored_derivatives = 1;
        Ok(integration)
    }

    /// Integrates `n_steps` steps of size `step_size` from `(initial_time, initial_state)`,
    /// calling `observer(step_index, time, state)` at node 0 and at every node whose index
    /// is a multiple of `output_every` (output decimation; `time = t_0 + n h`). Returns the integration at its last node (state, time, history),
    /// ready to be continued with [`AbmIntegration::advance`].
    #[allow(clippy::too_many_arguments)]
    pub fn integrate<S: OdeSystem, O: FnMut(u64, f64, &[f64])>(
        &self,
        system: &mut S,
        initial_time: f64,
        initial_state: &[f64],
        step_size: f64,
        n_steps: u64,
        output_every: u64,
        mut observer: O,
    ) -> Result<AbmIntegration, AbmError<S::Error>> {
        if output_every == 0 {
            return Err(AbmError::ZeroOutputInterval);
        }
        let mut integration = self.begin(system, initial_time, initial_state, step_size)?;
        observer(0, initial_time, integration.state());
        integration.advance(system, n_steps, output_every, &mut observer)?;
        Ok(integration)
    }
}

/// Integrates with the paper's integrator ([`AbmIntegrator::tenth_order`]); see
/// [`AbmIntegrator::integrate`] for the arguments.
pub fn integrate<S: OdeSystem, O: FnMut(u64, f64, &[f64])>(
    system: &mut S,
    initial_time: f64,
    initial_state: &[f64],
    step_size: f64,
    n_steps: u64,
    output_every: u64,
    observer: O,
) -> Result<AbmIntegration, AbmError<S::Error>> {
    AbmIntegrator::tenth_order()?.integrate(
        system,
        initial_time,
        initial_state,
        step_size,
        n_steps,
        output_every,
        observer,
    )
}

/// Counters and accuracy indicators of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AbmDiagnostics {
    /// Calls of the right-hand side so far.
    pub derivative_evaluations: u64,
    /// Steps taken by the starting phase.
    pub starter_steps: u64,
    /// Largest relative extrapolation error estimate accepted in the starting phase.
    pub starter_max_relative_error_estimate: f64,
    /// Largest number of sub-intervals a starting step needed.
    pub starter_max_substeps: u32,
}

/// Work arrays of the Gragg–Bulirsch–Stoer start.
#[derive(Debug, Clone)]
struct ExtrapolationWorkspace {
    levels: usize,
    /// [`StarterConfig::absolute_scale_floor`].
    absolute_scale_floor: f64,
    /// State at the start of the current sub-interval, then its extrapolated end value.
    substep_state: Vec<f64>,
    /// Kahan compensation of `substep_state`.
    substep_compensation: Vec<f64>,
    /// Derivative at the start of the current sub-interval.
    substep_derivative: Vec<f64>,
    /// Midpoint-rule increments from `substep_state` (two interleaved sequences).
    midpoint_previous: Vec<f64>,
    midpoint_current: Vec<f64>,
    /// Full state `substep_state + midpoint_current` handed to the right-hand side.
    midpoint_state: Vec<f64>,
    midpoint_derivative: Vec<f64>,
    /// Rows of the Aitken–Neville tableau of increments (`levels × dimension`).
    tableau_previous_row: Vec<f64>,
    tableau_current_row: Vec<f64>,
}

impl ExtrapolationWorkspace {
    fn new(dimension: usize, levels: usize, absolute_scale_floor: f64) -> Self {
        ExtrapolationWorkspace {
            levels,
            absolute_scale_floor,
            substep_state: vec![0.0; dimension],
            substep_compensation: vec![0.0; dimension],
            substep_derivative: vec![0.0; dimension],
            midpoint_previous: vec![0.0; dimension],
            midpoint_current: vec![0.0; dimension],
            midpoint_state: vec![0.0; dimension],
            midpoint_derivative: vec![0.0; dimension],
            tableau_previous_row: vec![0.0; levels * dimension],
            tableau_current_row: vec![0.0; levels * dimension],
        }
    }

    /// One extrapolated modified-midpoint step of size `interval` from
    /// `(start_time, substep_state)` with derivative `substep_derivative`.
    ///
    /// Levels are added one at a time and the extrapolation stops at the first level whose
    /// error estimate (largest relative difference between the last two entries of the
    /// tableau row) is at most `relative_tolerance`: going further would only amplify
    /// round-off, since the extrapolation weights grow with the number of levels.
    ///
    /// The midpoint sequences and the tableau hold increments from `substep_state`, not
    /// states, so their round-off is relative to the (small) increment; the extrapolated
    /// increment is then added to `substep_state` with compensated summation. Returns the
    /// last estimate (above the tolerance only if every level was used without success).
    fn extrapolated_midpoint_step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        step: u64,
        start_time: f64,
        interval: f64,
        relative_tolerance: f64,
        evaluation_count: &mut u64,
    ) -> Result<f64, AbmError<S::Error>> {
        let dimension = self.substep_state.len();
        let mut estimate = f64::INFINITY;
        let mut last_level = 0;
        for level in 0..self.levels {
            let midpoint_steps = 2 * (level + 1);
            let small_step = interval / midpoint_steps as f64;
            for j in 0..dimension {
                self.midpoint_previous[j] = 0.0;
                self.midpoint_current[j] = small_step * self.substep_derivative[j];
            }
            for m in 1..midpoint_steps {
                let time = start_time + m as f64 * small_step;
                for j in 0..dimension {
                    self.midpoint_state[j] = self.substep_state[j] + self.midpoint_current[j];
                }
                evaluate_checked(
                    system,
                    step,
                    time,
                    &self.midpoint_state,
                    &mut self.midpoint_derivative,
                    evaluation_count,
                )?;
                for j in 0..dimension {
                    let next = self.midpoint_previous[j] + 2.0 * small_step * self.midpoint_derivative[j];
                    self.midpoint_previous[j] = self.midpoint_current[j];
                    self.midpoint_current[j] = next;
                }
            }
            // Aitken–Neville in h²: column c of row `level` combines rows level and level − 1.
            self.tableau_current_row[..dimension].copy_from_slice(&self.midpoint_current);
            for column in 1..=level {
                let ratio = (level + 1) as f64 / (level + 1 - column) as f64;
                let inverse_denominator = 1.0 / (ratio * ratio - 1.0);
                for j in 0..dimension {
                    let newer = self.tableau_current_row[(column - 1) * dimension + j];
                    let older = self.tableau_previous_row[(column - 1) * dimension + j];
                    self.tableau_current_row[column * dimension + j] =
                        newer + (newer - older) * inverse_denominator;
                }
            }
            std::mem::swap(&mut self.tableau_previous_row, &mut self.tableau_current_row);
            // The row just built now sits in `tableau_previous_row`.
            last_level = level;
            if level >= 1 {
                estimate = self.relative_estimate(level, interval);
                if estimate <= relative_tolerance {
                    break;
                }
            }
        }
        for j in 0..dimension {
            let increment =
                self.tableau_previous_row[last_level * dimension + j] + self.substep_compensation[j];
            let updated = self.substep_state[j] + increment;
            self.substep_compensation[j] = increment - (updated - self.substep_state[j]);
            self.substep_state[j] = updated;
        }
        Ok(estimate)
    }

    /// Largest relative difference between the last two entries of tableau row `level`,
    /// each component scaled by the largest of |start|, |start + increment| and
    /// |interval × derivative|.
    fn relative_estimate(&self, level: usize, interval: f64) -> f64 {
        let dimension = self.substep_state.len();
        let row = &self.tableau_previous_row;
        let mut worst: f64 = 0.0;
        for j in 0..dimension {
            let best = row[level * dimension + j];
            let second = row[(level - 1) * dimension + j];
            let difference = (best - second).abs();
            let scale = self.substep_state[j]
                .abs()
                .max((self.substep_state[j] + best).abs())
                .max((interval * self.substep_derivative[j]).abs())
                .max(self.absolute_scale_floor);
            let relative = if difference == 0.0 {
                0.0
            } else {
                difference / scale
            };
            worst = worst.max(relative);
        }
        worst
    }
}

/// A running integration: integrator, current node, state, derivative history and
/// work arrays. Continue it with [`AbmIntegration::advance`].
#[derive(Debug, Clone)]
pub struct AbmIntegration {
    integrator: AbmIntegrator,
    initial_time: f64,
    step_size: f64,
    step_index: u64,
    dimension: usize,
    state: Vec<f64>,
    /// Low-order bits lost when the increments were added to `state` (Kahan summation).
    compensation: Vec<f64>,
    /// Ring buffer of derivatives, `order` slots of `dimension` values.
    history: Vec<f64>,
    /// Slot holding the derivative at the current node.
    newest_slot: usize,
    /// Number of valid slots (< order during the starting phase).
    stored_derivatives: usize,
    predicted: Vec<f64>,
    predicted_derivative: Vec<f64>,
    corrected: Vec<f64>,
    corrected_compensation: Vec<f64>,
    final_derivative: Vec<f64>,
    accumulator: Vec<f64>,
    starter: ExtrapolationWorkspace,
    max_local_error_estimates: Vec<f64>,
    diagnostics: AbmDiagnostics,
}

impl AbmIntegration {
    /// The integrator driving this run.
    pub fn integrator(&self) -> &AbmIntegrator {
        &self.integrator
    }

    /// Index `n` of the current node.
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// Time `t_0 + n h` of the current node.
    pub fn time(&self) -> f64 {
        self.node_time(self.step_index)
    }

    /// Time of node 0.
    pub fn initial_time(&self) -> f64 {
        self.initial_time
    }

    /// The step `h` (negative for backward integration).
    pub fn step_size(&self) -> f64 {
        self.step_size
    }

    /// Number of state components.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// State at the current node.
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Derivative `f(t_n, y_n)` at the current node.
    pub fn derivative(&self) -> &[f64] {
        let start = self.newest_slot * self.dimension;
        &self.history[start..start + self.dimension]
    }

    /// Counters and start-phase accuracy.
    pub fn diagnostics(&self) -> AbmDiagnostics {
        self.diagnostics
    }

    /// Per component, the largest estimated local error of an Adams step so far (absolute,
    /// in the component's unit). With [`CorrectorOrder::SameAsPredictor`] this is Milne's
    /// estimate `|γ*_k/γ_{k−1}| |y_corrected − y_predicted|`; with
    /// [`CorrectorOrder::OneAbovePredictor`] it is the predictor's error, a bound.
    pub fn max_local_error_estimates(&self) -> &[f64] {
        &self.max_local_error_estimates
    }

    /// Starts a new integration from the current node going the other way in time
    /// (step `−h`, fresh start; the history is not reused since it lies on the wrong side).
    pub fn reversed<S: OdeSystem>(&self, system: &mut S) -> Result<AbmIntegration, AbmError<S::Error>> {
        self.integrator
            .begin(system, self.time(), &self.state, -self.step_size)
    }

    fn node_time(&self, step_index: u64) -> f64 {
        self.initial_time + step_index as f64 * self.step_size
    }

    /// Takes `n_steps` more steps, calling `observer(step_index, time, state)` at every new
    /// node whose index is a multiple of `output_every`. Allocates nothing. On error the integration stays at
    /// the last completed node.
    pub fn advance<S: OdeSystem, O: FnMut(u64, f64, &[f64])>(
        &mut self,
        system: &mut S,
        n_steps: u64,
        output_every: u64,
        mut observer: O,
    ) -> Result<(), AbmError<S::Error>> {
        if output_every == 0 {
            return Err(AbmError::ZeroOutputInterval);
        }
        if system.dimension() != self.dimension {
            return Err(AbmError::DimensionMismatch {
                parameter: "system",
                expected: self.dimension,
                found: system.dimension(),
            });
        }
        let order = self.integrator.config.predictor_order;
        for _ in 0..n_steps {
            if self.stored_derivatives < order {
                self.starter_step(system)?;
            } else {
                self.adams_step(system)?;
            }
            if self.step_index.is_multiple_of(output_every) {
                observer(self.step_index, self.time(), &self.state);
            }
        }
        Ok(())
    }

    /// One PECE step from node `n` to node `n + 1`.
    fn adams_step<S: OdeSystem>(&mut self, system: &mut S) -> Result<(), AbmError<S::Error>> {
        let dimension = self.dimension;
        let order = self.integrator.config.predictor_order;
        let h = self.step_size;
        let next = self.step_index + 1;
        let next_time = self.node_time(next);

        // P: Adams–Bashforth. Slots are walked from the newest derivative backwards.
        self.accumulator.fill(0.0);
        let mut slot = self.newest_slot;
        for &weight in &self.integrator.predictor_weights {
            let row = &self.history[slot * dimension..(slot + 1) * dimension];
            for (sum, &value) in self.accumulator.iter_mut().zip(row) {
                *sum += weight * value;
            }
            slot = previous_slot(slot, order);
        }
        for j in 0..dimension {
            self.predicted[j] = self.state[j] + h * self.accumulator[j];
        }
        if let Some(component) = first_non_finite(&self.predicted) {
            return Err(AbmError::NonFiniteState {
                step: next,
                time: next_time,
                component,
                value: self.predicted[component],
            });
        }

        // E.
        evaluate_checked(
            system,
            next,
            next_time,
            &self.predicted,
            &mut self.predicted_derivative,
            &mut self.diagnostics.derivative_evaluations,
        )?;

        // C: Adams–Moulton, with compensated summation of the increment.
        let weight_of_prediction = self.integrator.corrector_weight_of_prediction;
        for (sum, &value) in self.accumulator.iter_mut().zip(&self.predicted_derivative) {
            *sum = weight_of_prediction * value;
        }
        let mut slot = self.newest_slot;
        for &weight in &self.integrator.corrector_weights_of_history {
            let row = &self.history[slot * dimension..(slot + 1) * dimension];
            for (sum, &value) in self.accumulator.iter_mut().zip(row) {
                *sum += weight * value;
            }
            slot = previous_slot(slot, order);
        }
        for j in 0..dimension {
            let increment = h * self.accumulator[j] + self.compensation[j];
            let updated = self.state[j] + increment;
            self.corrected_compensation[j] = increment - (updated - self.state[j]);
            self.corrected[j] = updated;
        }
        if let Some(component) = first_non_finite(&self.corrected) {
            return Err(AbmError::NonFiniteState {
                step: next,
                time: next_time,
                component,
                value: self.corrected[component],
            });
        }

        // E.
        evaluate_checked(
            system,
            next,
            next_time,
            &self.corrected,
            &mut self.final_derivative,
            &mut self.diagnostics.derivative_evaluations,
        )?;

        // Commit.
        let factor = self.integrator.local_error_factor;
        for j in 0..dimension {
            let estimate = factor * (self.corrected[j] - self.predicted[j]).abs();
            if estimate > self.max_local_error_estimates[j] {
                self.max_local_error_estimates[j] = estimate;
            }
        }
        std::mem::swap(&mut self.state, &mut self.corrected);
        std::mem::swap(&mut self.compensation, &mut self.corrected_compensation);
        // The oldest slot is the one after the newest.
        let oldest = if self.newest_slot + 1 == order {
            0
        } else {
            self.newest_slot + 1
        };
        self.history[oldest * dimension..(oldest + 1) * dimension].copy_from_slice(&self.final_derivative);
        self.newest_slot = oldest;
        self.step_index = next;
        Ok(())
    }

    /// One step of the starting phase (extrapolated midpoint, subdivided until accurate).
    fn starter_step<S: OdeSystem>(&mut self, system: &mut S) -> Result<(), AbmError<S::Error>> {
        let dimension = self.dimension;
        let order = self.integrator.config.predictor_order;
        let settings = self.integrator.config.starter;
        let next = self.step_index + 1;
        let start_time = self.time();
        let next_time = self.node_time(next);
        let mut substeps: u32 = 1;
        let estimate = loop {
            let sub_interval = self.step_size / f64::from(substeps);
            self.starter.substep_state.copy_from_slice(&self.state);
            self.starter
                .substep_compensation
                .copy_from_slice(&self.compensation);
            let newest = self.newest_slot * dimension;
            self.starter
                .substep_derivative
                .copy_from_slice(&self.history[newest..newest + dimension]);
            let mut worst: f64 = 0.0;
            for substep in 0..substeps {
                let substep_time = start_time + f64::from(substep) * sub_interval;
                if substep > 0 {
                    let ExtrapolationWorkspace {
                        substep_state,
                        substep_derivative,
                        ..
                    } = &mut self.starter;
                    evaluate_checked(
                        system,
                        next,
                        substep_time,
                        substep_state,
                        substep_derivative,
                        &mut self.diagnostics.derivative_evaluations,
                    )?;
                }
                let estimate = self.starter.extrapolated_midpoint_step(
                    system,
                    next,
                    substep_time,
                    sub_interval,
                    settings.relative_tolerance,
                    &mut self.diagnostics.derivative_evaluations,
                )?;
                worst = worst.max(estimate);
            }
            if worst <= settings.relative_tolerance {
                break worst;
            }
            if substeps.saturating_mul(2) > settings.max_substeps {
                return Err(AbmError::StarterDidNotConverge {
                    step: next,
                    time: next_time,
                    estimate: worst,
                    substeps,
                    tolerance: settings.relative_tolerance,
                });
            }
            substeps *= 2;
        };
        if let Some(component) = first_non_finite(&self.starter.substep_state) {
            return Err(AbmError::NonFiniteState {
                step: next,
                time: next_time,
                component,
                value: self.starter.substep_state[component],
            });
        }
        evaluate_checked(
            system,
            next,
            next_time,
            &self.starter.substep_state,
            &mut self.final_derivative,
            &mut self.diagnostics.derivative_evaluations,
        )?;

        // Commit: the new derivative goes to the next free slot of the ring buffer.
        self.state.copy_from_slice(&self.starter.substep_state);
        self.compensation
            .copy_from_slice(&self.starter.substep_compensation);
        let slot = (self.newest_slot + 1) % order;
        self.history[slot * dimension..(slot + 1) * dimension].copy_from_slice(&self.final_derivative);
        self.newest_slot = slot;
        self.stored_derivatives += 1;
        self.step_index = next;
        self.diagnostics.starter_steps += 1;
        self.diagnostics.starter_max_relative_error_estimate =
            self.diagnostics.starter_max_relative_error_estimate.max(estimate);
        self.diagnostics.starter_max_substeps = self.diagnostics.starter_max_substeps.max(substeps);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fraction(numerator: i128, denominator: i128) -> Rational {
        Rational::new(numerator, denominator).expect("valid test fraction")
    }

    fn integer_power(base: i128, exponent: usize) -> Rational {
        Rational::integer(base.pow(exponent as u32))
    }

    fn factorial(n: usize) -> Rational {
        Rational::integer((1..=n as i128).product())
    }

    /// `Σ_i w_i x_i^p` for nodes `x_i` (exact).
    fn weighted_power_sum(weights: &[Rational], nodes: impl Fn(usize) -> i128, power: usize) -> Rational {
        weights.iter().enumerate().fold(Rational::ZERO, |sum, (i, &w)| {
            sum.checked_add(w.checked_mul(integer_power(nodes(i), power)).unwrap())
                .unwrap()
        })
    }

    #[test]
    fn rational_arithmetic_is_exact_and_reduced() {
        assert_eq!(fraction(1, 2).checked_add(fraction(1, 3)), Some(fraction(5, 6)));
        assert_eq!(fraction(6, -8), fraction(-3, 4));
        assert_eq!(fraction(-3, 4).denominator(), 4);
        assert_eq!(fraction(2, 3).checked_mul(fraction(9, 4)), Some(fraction(3, 2)));
        assert_eq!(fraction(2, 3).checked_div(fraction(4, 9)), Some(fraction(3, 2)));
        assert_eq!(fraction(1, 3).checked_sub(fraction(1, 3)), Some(Rational::ZERO));
        assert_eq!(Rational::new(1, 0), None);
        assert_eq!(fraction(1, 2).checked_div(Rational::ZERO), None);
        assert_eq!(Rational::integer(i128::MAX).checked_add(Rational::ONE), None);
    }

    #[test]
    fn difference_coefficients_match_the_generating_function_series() {
        // Leading Taylor coefficients of −t/((1−t) ln(1−t)) and −t/ln(1−t).
        let gamma = adams_bashforth_difference_coefficients(7).unwrap();
        let expected_gamma = [
            fraction(1, 1),
            fraction(1, 2),
            fraction(5, 12),
            fraction(3, 8),
            fraction(251, 720),
            fraction(95, 288),
            fraction(19087, 60480),
        ];
        assert_eq!(gamma, expected_gamma);
        let gamma_star = adams_moulton_difference_coefficients(7).unwrap();
        let expected_gamma_star = [
            fraction(1, 1),
            fraction(-1, 2),
            fraction(-1, 12),
            fraction(-1, 24),
            fraction(-19, 720),
            fraction(-3, 160),
            fraction(-863, 60480),
        ];
        assert_eq!(gamma_star, expected_gamma_star);
    }

    #[test]
    fn bashforth_coefficients_are_partial_sums_of_moulton_coefficients() {
        // The two generating functions differ by the factor 1/(1−t): γ_j = Σ_{i≤j} γ*_i.
        let terms = 16;
        let gamma = adams_bashforth_difference_coefficients(terms).unwrap();
        let gamma_star = adams_moulton_difference_coefficients(terms).unwrap();
        let mut partial_sum = Rational::ZERO;
        for j in 0..terms {
            partial_sum = partial_sum.checked_add(gamma_star[j]).unwrap();
            assert_eq!(gamma[j], partial_sum, "j = {j}");
        }
    }

    #[test]
    fn low_order_weights_are_the_classical_formulas() {
        assert_eq!(adams_bashforth_weights(1).unwrap(), [Rational::ONE]);
        assert_eq!(
            adams_bashforth_weights(2).unwrap(),
            [fraction(3, 2), fraction(-1, 2)]
        );
        assert_eq!(
            adams_bashforth_weights(4).unwrap(),
            [
                fraction(55, 24),
                fraction(-59, 24),
                fraction(37, 24),
                fraction(-9, 24)
            ]
        );
        assert_eq!(adams_moulton_weights(1).unwrap(), [Rational::ONE]);
        assert_eq!(
            adams_moulton_weights(2).unwrap(),
            [fraction(1, 2), fraction(1, 2)]
        );
        assert_eq!(
            adams_moulton_weights(4).unwrap(),
            [
                fraction(9, 24),
                fraction(19, 24),
                fraction(-5, 24),
                fraction(1, 24)
            ]
        );
    }

    #[test]
    fn weights_integrate_polynomials_exactly_up_to_their_order() {
        // With f(s) = s^p on nodes s = −i (Bashforth) or s = 1 − i (Moulton), the formula
        // must give ∫_0^1 s^p ds = 1/(p+1) for p < order; at p = order the defect is
        // p! times the error constant (γ_p or γ*_p).
        for order in 1..=13 {
            let gamma = adams_bashforth_difference_coefficients(order + 1).unwrap();
            let gamma_star = adams_moulton_difference_coefficients(order + 1).unwrap();
            let bashforth = adams_bashforth_weights(order).unwrap();
            let moulton = adams_moulton_weights(order).unwrap();
            for power in 0..=order {
                let exact_integral = fraction(1, power as i128 + 1);
                let bashforth_defect = exact_integral
                    .checked_sub(weighted_power_sum(&bashforth, |i| -(i as i128), power))
                    .unwrap();
                let moulton_defect = exact_integral
                    .checked_sub(weighted_power_sum(&moulton, |i| 1 - i as i128, power))
                    .unwrap();
                if power < order {
                    assert_eq!(
                        bashforth_defect,
                        Rational::ZERO,
                        "AB order {order}, power {power}"
                    );
                    assert_eq!(moulton_defect, Rational::ZERO, "AM order {order}, power {power}");
                } else {
                    let scale = factorial(power);
                    assert_eq!(
                        bashforth_defect,
                        gamma[order].checked_mul(scale).unwrap(),
                        "AB order {order}"
                    );
                    assert_eq!(
                        moulton_defect,
                        gamma_star[order].checked_mul(scale).unwrap(),
                        "AM order {order}"
                    );
                }
            }
        }
    }

    #[test]
    fn tenth_order_weights_in_f64_sum_to_one_and_have_the_expected_denominators() {
        let integrator = AbmIntegrator::tenth_order().unwrap();
        let predictor_sum: f64 = integrator.predictor_weights.iter().sum();
        let corrector_sum: f64 = integrator.corrector_weight_of_prediction
            + integrator.corrector_weights_of_history.iter().sum::<f64>();
        assert!(
            (predictor_sum - 1.0).abs() < 64.0 * f64::EPSILON,
            "{predictor_sum}"
        );
        assert!(
            (corrector_sum - 1.0).abs() < 64.0 * f64::EPSILON,
            "{corrector_sum}"
        );
        // The reduced weights of both order-10 formulas share the common denominator 2·10!
        // (the integrals of degree-9 Lagrange polynomials over unit-spaced nodes).
        let common = 2 * (1..=10_i128).product::<i128>();
        for weight in adams_bashforth_weights(10)
            .unwrap()
            .into_iter()
            .chain(adams_moulton_weights(10).unwrap())
        {
            assert_eq!(common % weight.denominator(), 0, "{weight}");
            // The f64 weight is the correctly rounded quotient.
            assert_eq!(
                weight.to_f64(),
                weight.numerator() as f64 / weight.denominator() as f64
            );
        }
        assert_eq!(integrator.predictor_weights.len(), 10);
        assert_eq!(integrator.corrector_weights_of_history.len(), 9);
        assert_eq!(integrator.order(), 10);
    }

    #[test]
    fn milne_factor_is_the_ratio_of_error_constants() {
        // |γ*_10| / γ_9 with γ*_10 = −3250433/479001600 and γ_9 = Σ_{i≤9} γ*_i.
        let integrator = AbmIntegrator::tenth_order().unwrap();
        let gamma = adams_bashforth_difference_coefficients(10).unwrap();
        let gamma_star = adams_moulton_difference_coefficients(11).unwrap();
        assert_eq!(gamma_star[10], fraction(-3250433, 479001600));
        let expected = 3250433.0 / 479001600.0 / gamma[9].to_f64();
        assert!((integrator.local_error_factor - expected).abs() < 4.0 * f64::EPSILON * expected);
        assert!(integrator.local_error_factor < 0.05);
    }

    #[test]
    fn absurd_orders_report_overflow_instead_of_panicking() {
        assert!(matches!(
            adams_bashforth_weights(60),
            Err(CoefficientError::Overflow { terms: 60, .. })
        ));
        assert!(matches!(
            adams_moulton_weights(0),
            Err(CoefficientError::ZeroTerms { .. })
        ));
        let config = AbmConfig {
            predictor_order: 0,
            ..AbmConfig::default()
        };
        assert_eq!(
            AbmIntegrator::new(config).unwrap_err(),
            AbmConfigError::ZeroPredictorOrder
        );
    }
}
