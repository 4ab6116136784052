//! Fixed-step propagation of ẍ = f(t, x) with the Gauss–Radau scheme of [`super::radau`]
//! (order 15): the implicit node equations are solved by Gauss–Seidel sweeps started from the
//! previous step's polynomial, either to round-off convergence or to a relative tolerance
//! ([`Propagator::with_sweep_tolerance`]); the state is updated with compensated (Kahan)
//! sums. `tests/ephemeris.rs` shows the energy drift and the half-step convergence.

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

use super::radau::{GaussRadau15, RADAU_NODES};
use super::{AccelerationModel, NbodyError};
use crate::numerics::sums::kahan_add;

/// Maximum number of fixed-point iterations per step.
const MAX_ITERATIONS: usize = 30;

/// Work counters of a propagation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PropagationStats {
    /// Steps taken.
    pub steps: u64,
    /// Force evaluations.
    pub force_evaluations: u64,
    /// Fixed-point iterations (summed over steps).
    pub iterations: u64,
}

/// Fixed-step propagation of ẍ = f(t, x) with [`GaussRadau15`].
#[derive(Debug, Clone)]
pub struct Propagator<'a, M, const D: usize> {
    model: &'a M,
    scheme: &'a GaussRadau15,
    step_s: f64,
    start_time_s: f64,
    steps_done: u64,
    position: [f64; D],
    velocity: [f64; D],
    position_compensation: [f64; D],
    velocity_compensation: [f64; D],
    /// Acceleration at the current state (node 0 of the next step).
    start_acceleration: [f64; D],
    /// Node accelerations of the previous step (for the predictor).
    previous_nodes: [[f64; D]; RADAU_NODES],
    has_history: bool,
    stats: PropagationStats,
    /// Relative change of the node accelerations below which a step stops sweeping
    /// (`None`: sweep until round-off convergence).
    sweep_tolerance: Option<f64>,
}

impl<'a, M: AccelerationModel<D>, const D: usize> Propagator<'a, M, D> {
    /// Starts at `start_time_s` from (position, velocity) with a fixed step `step_s`
    /// (negative to integrate backwards).
    pub fn new(
        model: &'a M,
        scheme: &'a GaussRadau15,
        start_time_s: f64,
        position: [f64; D],
        velocity: [f64; D],
        step_s: f64,
    ) -> Result<Self, NbodyError> {
        if !(step_s.is_finite() && step_s != 0.0) {
            return Err(NbodyError::InvalidParameter {
                parameter: "step_s",
                value: step_s,
                reason: "must be finite and non-zero",
            });
        }
        let a0 = model.acceleration(start_time_s, &position);
        Ok(Propagator {
            model,
            scheme,
            step_s,
            start_time_s,
            steps_done: 0,
            position,
            velocity,
            position_compensation: [0.0; D],
            velocity_compensation: [0.0; D],
            start_acceleration: a0,
            previous_nodes: [a0; RADAU_NODES],
            has_history: false,
            stats: PropagationStats {
                force_evaluations: 1,
                ..Default::default()
            },
            sweep_tolerance: None,
        })
    }

    /// Stops the Gauss–Seidel sweeps of a step as soon as one changes the node accelerations
    /// by at most `relative_change` (relative to the largest acceleration), instead of sweeping
    /// until the change reaches round-off. Each further sweep shrinks the remaining error by
    /// about (n h)², so the error left is far below `relative_change`; whether it matters is a
    /// question of measurement (see [`crate::ephemeris::SweepPolicy`]).
    pub fn with_sweep_tolerance(mut self, relative_change: f64) -> Self {
        self.sweep_tolerance = Some(relative_change);
        self
    }

    /// Current time (s).
    pub fn time_s(&self) -> f64 {
        self.start_time_s + self.steps_done as f64 * self.step_s
    }
    /// Current position.
    pub fn position(&self) -> &[f64; D] {
        &self.position
    }
    /// Current velocity.
    pub fn velocity(&self) -> &[f64; D] {
        &self.velocity
    }
    /// Work counters so far.
    pub fn stats(&self) -> PropagationStats {
        self.stats
    }

    /// Advances by one step.
    ///
    /// The products τⱼ·h and h² are formed exactly (as f64 pairs, with fused multiply-add):
    /// a rounded τⱼ·h would put every stage position a fixed fraction of an ulp along the
    /// velocity, and a rounded h² would scale every acceleration increment by a fixed factor,
    /// both at every step with the same sign: fixed rounding errors of that kind add up to a
    /// secular energy drift instead of averaging out.
    pub fn step(&mut self) -> Result<(), NbodyError> {
        let h = self.step_s;
        let h2 = h * h;
        let h2_low = h.mul_add(h, -h2);
        let t0 = self.time_s();
        let sc = self.scheme;
        let a0 = self.start_acceleration;
        let mut acc = [a0; RADAU_NODES];
        if self.has_history {
            let prev = &self.previous_nodes;
            for j in 1..RADAU_NODES {
                let mut guess = [0.0; D];
                for (l, pl) in prev.iter().enumerate() {
                    let w = sc.predictor_matrix[j][l];
                    for c in 0..D {
                        guess[c] += w * pl[c];
                    }
                }
                acc[j] = guess;
            }
        }
        // The compensated velocity (stored value minus its pending correction), and the
        // velocity part τⱼh·v of each node position (as high and low products), which the
        // sweeps do not change.
        let mut v = [0.0; D];
        for c in 0..D {
            v[c] = self.velocity[c] - self.velocity_compensation[c];
        }
        let mut drift_high = [[0.0; D]; RADAU_NODES];
        let mut drift_low = [[0.0; D]; RADAU_NODES];
        for j in 1..RADAU_NODES {
            let tau = sc.nodes[j];
            let tau_h = tau * h;
            let tau_h_low = tau.mul_add(h, -tau_h) + sc.nodes_low[j] * h;
            for c in 0..D {
                drift_high[j][c] = tau_h * v[c];
                drift_low[j][c] = tau_h_low * v[c];
            }
        }
        let mut previous_change = f64::INFINITY;
        let mut converged = false;
        let mut last_relative = f64::INFINITY;
        for iteration in 0..MAX_ITERATIONS {
            let mut change = 0.0f64;
            let mut scale = 0.0f64;
            // Gauss–Seidel sweep: each node uses the freshest accelerations of the others.
            for j in 1..RADAU_NODES {
                let row = &sc.node_position_matrix[j];
                let mut x = [0.0; D];
                for c in 0..D {
                    let mut sum = 0.0;
                    for l in 0..RADAU_NODES {
                        sum += row[l] * acc[l][c];
                    }
                    x[c] =
                        self.position[c] + (drift_high[j][c] + (drift_low[j][c] + (h2 * sum + h2_low * sum)));
                }
                let a_new = self.model.acceleration(t0 + sc.nodes[j] * h, &x);
                for c in 0..D {
                    change = change.max((a_new[c] - acc[j][c]).abs());
                    scale = scale.max(a_new[c].abs());
                }
                acc[j] = a_new;
            }
            self.stats.force_evaluations += (RADAU_NODES - 1) as u64;
            self.stats.iterations += 1;
            last_relative = change / scale;
            if !last_relative.is_finite() {
                return Err(NbodyError::NonFiniteState { time_s: t0 });
            }
            // Converged at round-off level, or no longer improving (round-off floor reached).
            if last_relative <= 1e-15 || (iteration >= 2 && change >= previous_change) {
                converged = true;
                break;
            }
            // The requested tolerance is reached.
            if self
                .sweep_tolerance
                .is_some_and(|tolerance| last_relative <= tolerance)
            {
                converged = true;
                break;
            }
            previous_change = change;
        }
        if !converged && last_relative > 1e-13 {
            return Err(NbodyError::NoConvergence {
                time_s: t0,
                relative_change: last_relative,
            });
        }
        for c in 0..D {
            let (mut dx_acc, mut dx_low) = (0.0, 0.0);
            let (mut dv_acc, mut dv_low) = (0.0, 0.0);
            for l in 0..RADAU_NODES {
                dx_acc += sc.position_weights[l] * acc[l][c];
                dx_low += sc.position_weights_low[l] * acc[l][c];
                dv_acc += sc.velocity_weights[l] * acc[l][c];
                dv_low += sc.velocity_weights_low[l] * acc[l][c];
            }
            let dx_acc = dx_acc + dx_low;
            let dv_acc = dv_acc + dv_low;
            let dx = h * v[c] + (h2 * dx_acc + h2_low * dx_acc);
            let dv = h * dv_acc;
            kahan_add(&mut self.position[c], &mut self.position_compensation[c], dx);
            kahan_add(&mut self.velocity[c], &mut self.velocity_compensation[c], dv);
        }
        self.steps_done += 1;
        self.stats.steps += 1;
        let t1 = self.time_s();
        let a_end = self.model.acceleration(t1, &self.position);
        self.stats.force_evaluations += 1;
        if a_end.iter().chain(self.position.iter()).any(|v| !v.is_finite()) {
            return Err(NbodyError::NonFiniteState { time_s: t1 });
        }
        self.previous_nodes = acc;
        self.start_acceleration = a_end;
        self.has_history = true;
        Ok(())
    }
}
