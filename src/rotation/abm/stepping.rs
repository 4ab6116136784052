//! The ABM integrator and its fixed steps: [`AbmIntegrator`] (settings and `f64` weights) and
//! [`AbmIntegration`] (a running integration), which integrates a first-order system
//! dy/dt = f(t, y) ([`OdeSystem`]; in the paper Hamilton's equations `equ:equhamil`) on the
//! uniform grid t_0 + n h by the PECE scheme of the 10-step Adams–Bashforth predictor and the
//! order-10 Adams–Moulton corrector (global order 10; 11 with
//! [`CorrectorOrder::OneAbovePredictor`]), after the first `order − 1` steps of the starter.
//! Shown by `tests/abm.rs`: `tenth_order_convergence_on_kepler_orbit_forward_and_backward`,
//! `tenth_order_convergence_on_forced_linear_problem_forward_and_backward`,
//! `eleventh_order_convergence_with_the_higher_corrector`,
//! `continued_run_is_bit_identical_to_a_single_run`.

use super::coefficients::{
    adams_bashforth_difference_coefficients, adams_bashforth_weights, adams_moulton_difference_coefficients,
    adams_moulton_weights, Rational,
};
use super::starter::{ExtrapolationWorkspace, StartingNode};
use super::{
    evaluate_checked, first_non_finite, previous_slot, require_finite_state, AbmConfig, AbmConfigError,
    AbmError, CorrectorOrder, OdeSystem,
};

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

    /// One step of the starting phase (the Gragg–Bulirsch–Stoer step of `starter.rs`), then
    /// the derivative at the node reached, committed to the ring buffer.
    fn starter_step<S: OdeSystem>(&mut self, system: &mut S) -> Result<(), AbmError<S::Error>> {
        let dimension = self.dimension;
        let order = self.integrator.config.predictor_order;
        let next = self.step_index + 1;
        let start_time = self.time();
        let next_time = self.node_time(next);
        let newest = self.newest_slot * dimension;
        let (estimate, substeps) = self.starter.starting_step(
            system,
            self.integrator.config.starter,
            StartingNode {
                step: next,
                start_time,
                next_time,
                step_size: self.step_size,
                state: &self.state,
                compensation: &self.compensation,
                derivative: &self.history[newest..newest + dimension],
            },
            &mut self.diagnostics.derivative_evaluations,
        )?;
        evaluate_at_node(
            system,
            (next, next_time),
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

    /// One PECE step from node `n` to node `n + 1`.
    fn adams_step<S: OdeSystem>(&mut self, system: &mut S) -> Result<(), AbmError<S::Error>> {
        let next = self.step_index + 1;
        let next_time = self.node_time(next);
        // P.
        self.predict();
        // E.
        evaluate_at_node(
            system,
            (next, next_time),
            &self.predicted,
            &mut self.predicted_derivative,
            &mut self.diagnostics.derivative_evaluations,
        )?;
        // C.
        self.correct();
        // E.
        evaluate_at_node(
            system,
            (next, next_time),
            &self.corrected,
            &mut self.final_derivative,
            &mut self.diagnostics.derivative_evaluations,
        )?;
        self.commit_adams_step(next);
        Ok(())
    }

    /// P: the Adams–Bashforth prediction into `predicted`. Slots are walked from the newest
    /// derivative backwards.
    #[inline]
    fn predict(&mut self) {
        let h = self.step_size;
        self.accumulator.fill(0.0);
        add_weighted_history(
            &mut self.accumulator,
            &self.history,
            self.newest_slot,
            &self.integrator.predictor_weights,
            self.integrator.config.predictor_order,
        );
        for j in 0..self.dimension {
            self.predicted[j] = self.state[j] + h * self.accumulator[j];
        }
    }

    /// C: the Adams–Moulton correction into `corrected`, from the derivative at the prediction,
    /// with compensated summation of the increment (its lost bits in `corrected_compensation`).
    #[inline]
    fn correct(&mut self) {
        let h = self.step_size;
        let weight_of_prediction = self.integrator.corrector_weight_of_prediction;
        for (sum, &value) in self.accumulator.iter_mut().zip(&self.predicted_derivative) {
            *sum = weight_of_prediction * value;
        }
        add_weighted_history(
            &mut self.accumulator,
            &self.history,
            self.newest_slot,
            &self.integrator.corrector_weights_of_history,
            self.integrator.config.predictor_order,
        );
        for j in 0..self.dimension {
            let increment = h * self.accumulator[j] + self.compensation[j];
            let updated = self.state[j] + increment;
            self.corrected_compensation[j] = increment - (updated - self.state[j]);
            self.corrected[j] = updated;
        }
    }

    /// Commit: the local error estimates, the corrected state as the state of node `next`, and
    /// its derivative in the oldest slot of the ring buffer (the one after the newest).
    #[inline]
    fn commit_adams_step(&mut self, next: u64) {
        let (dimension, order) = (self.dimension, self.integrator.config.predictor_order);
        let factor = self.integrator.local_error_factor;
        for j in 0..dimension {
            let estimate = factor * (self.corrected[j] - self.predicted[j]).abs();
            if estimate > self.max_local_error_estimates[j] {
                self.max_local_error_estimates[j] = estimate;
            }
        }
        std::mem::swap(&mut self.state, &mut self.corrected);
        std::mem::swap(&mut self.compensation, &mut self.corrected_compensation);
        let oldest = if self.newest_slot + 1 == order {
            0
        } else {
            self.newest_slot + 1
        };
        self.history[oldest * dimension..(oldest + 1) * dimension].copy_from_slice(&self.final_derivative);
        self.newest_slot = oldest;
        self.step_index = next;
    }
}

/// The derivative at node `step` (time `time`) of `state` into `derivative`, both checked
/// finite (an error names the node and the component), the evaluation counted.
#[inline]
fn evaluate_at_node<S: OdeSystem>(
    system: &mut S,
    (step, time): (u64, f64),
    state: &[f64],
    derivative: &mut [f64],
    evaluation_count: &mut u64,
) -> Result<(), AbmError<S::Error>> {
    require_finite_state(state, step, time)?;
    evaluate_checked(system, step, time, state, derivative, evaluation_count)
}

/// Adds Σ_i `weights[i]` f_{n−i} to `accumulator`, the derivatives f_{n−i} read from the ring
/// buffer `history` (`order` slots) walking back from `newest_slot`.
fn add_weighted_history(
    accumulator: &mut [f64],
    history: &[f64],
    newest_slot: usize,
    weights: &[f64],
    order: usize,
) {
    let dimension = accumulator.len();
    let mut slot = newest_slot;
    for &weight in weights {
        let row = &history[slot * dimension..(slot + 1) * dimension];
        for (sum, &value) in accumulator.iter_mut().zip(row) {
            *sum += weight * value;
        }
        slot = previous_slot(slot, order);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert_eq!(gamma_star[10], Rational::new(-3250433, 479001600).unwrap());
        let expected = 3250433.0 / 479001600.0 / gamma[9].to_f64();
        assert!((integrator.local_error_factor - expected).abs() < 4.0 * f64::EPSILON * expected);
        assert!(integrator.local_error_factor < 0.05);
    }

    #[test]
    fn zero_predictor_order_is_a_config_error() {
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
