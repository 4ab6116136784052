//! The self-starting phase of the ABM integrator: the first `order − 1` steps (9 for ABM10),
//! which have no derivative history, each taken by a Gragg–Bulirsch–Stoer step of the system
//! dy/dt = f(t, y) — the modified midpoint rule with 2, 4, …, 2L substeps extrapolated to zero
//! substep by Aitken–Neville in h² (order 2L, 16 by default), the step split into 2, 4, …
//! sub-intervals until the extrapolation error estimate is below the relative tolerance
//! (1e-14 by default). Shown by `tests/abm.rs`: `start_phase_is_accurate_to_round_off`.

use super::{evaluate_checked, AbmError, OdeSystem, StarterConfig};

/// Work arrays of the Gragg–Bulirsch–Stoer start.
#[derive(Debug, Clone)]
pub(super) struct ExtrapolationWorkspace {
    pub(super) levels: usize,
    /// [`StarterConfig::absolute_scale_floor`].
    pub(super) absolute_scale_floor: f64,
    /// State at the start of the current sub-interval, then its extrapolated end value.
    pub(super) substep_state: Vec<f64>,
    /// Kahan compensation of `substep_state`.
    pub(super) substep_compensation: Vec<f64>,
    /// Derivative at the start of the current sub-interval.
    pub(super) substep_derivative: Vec<f64>,
    /// Midpoint-rule increments from `substep_state` (two interleaved sequences).
    pub(super) midpoint_previous: Vec<f64>,
    pub(super) midpoint_current: Vec<f64>,
    /// Full state `substep_state + midpoint_current` handed to the right-hand side.
    pub(super) midpoint_state: Vec<f64>,
    pub(super) midpoint_derivative: Vec<f64>,
    /// Rows of the Aitken–Neville tableau of increments (`levels × dimension`).
    pub(super) tableau_previous_row: Vec<f64>,
    pub(super) tableau_current_row: Vec<f64>,
}

impl ExtrapolationWorkspace {
    pub(super) fn new(dimension: usize, levels: usize, absolute_scale_floor: f64) -> Self {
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

/// The node a starting step leaves from: index `step − 1` at `start_time`, with its state, the
/// Kahan compensation of the state and its derivative; the step reaches node `step` at `next_time`.
pub(super) struct StartingNode<'a> {
    pub(super) step: u64,
    pub(super) start_time: f64,
    pub(super) next_time: f64,
    pub(super) step_size: f64,
    pub(super) state: &'a [f64],
    pub(super) compensation: &'a [f64],
    pub(super) derivative: &'a [f64],
}

impl ExtrapolationWorkspace {
    /// One step of the starting phase (extrapolated midpoint, subdivided until accurate): leaves
    /// the state reached in `substep_state` and its compensation in `substep_compensation`, and
    /// returns the largest extrapolation error estimate accepted and the sub-intervals used.
    pub(super) fn starting_step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        settings: StarterConfig,
        from: StartingNode<'_>,
        evaluation_count: &mut u64,
    ) -> Result<(f64, u32), AbmError<S::Error>> {
        let next = from.step;
        let mut substeps: u32 = 1;
        loop {
            let sub_interval = from.step_size / f64::from(substeps);
            self.substep_state.copy_from_slice(from.state);
            self.substep_compensation.copy_from_slice(from.compensation);
            self.substep_derivative.copy_from_slice(from.derivative);
            let mut worst: f64 = 0.0;
            for substep in 0..substeps {
                let substep_time = from.start_time + f64::from(substep) * sub_interval;
                if substep > 0 {
                    evaluate_checked(
                        system,
                        next,
                        substep_time,
                        &self.substep_state,
                        &mut self.substep_derivative,
                        evaluation_count,
                    )?;
                }
                let estimate = self.extrapolated_midpoint_step(
                    system,
                    next,
                    substep_time,
                    sub_interval,
                    settings.relative_tolerance,
                    evaluation_count,
                )?;
                worst = worst.max(estimate);
            }
            if worst <= settings.relative_tolerance {
                return Ok((worst, substeps));
            }
            if substeps.saturating_mul(2) > settings.max_substeps {
                return Err(AbmError::StarterDidNotConverge {
                    step: next,
                    time: from.next_time,
                    estimate: worst,
                    substeps,
                    tolerance: settings.relative_tolerance,
                });
            }
            substeps *= 2;
        }
    }
}
