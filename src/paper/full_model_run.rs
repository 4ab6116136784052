//! One run of the full rotation model with the paper's damped initial conditions (section 3:
//! a damped pass from a naive start at Cassini state 1, `equ:csavant`, then an undamped pass
//! back; `equ:Htotal` integrated by ABM10), then an undamped final run and its output variables.
//! Shared by the beyond-paper points of `fig:errepime` ([`crate::paper::discussion`]) and the
//! full-model uncertainty study ([`crate::paper::monte_carlo`]), which is why it lives
//! apart from both.

use crate::params::{Body, Parameters};
use crate::rotation::equilibrium::{naive_start, Damping, EquilibriumError, EquilibriumTarget};
use crate::rotation::hamiltonian::{RotationError, RotationModel};
use crate::rotation::orbit_input::OrbitInput;
use crate::rotation::outputs::{output_series, OutputError, OutputSample, PolarMotionScale};
use crate::rotation::runs::{RotationRun, RunError, RunOutput, RunSettings};
use serde::{Deserialize, Serialize};

/// Span (days) of the damped pass (then undamped back) that removes the free librations before
/// each beyond-paper run of `fig:errepime` and each sample of the uncertainty study (damping
/// rate [`ERREPIME_DAMPING_RATE_PER_DAY`]: 12 e-foldings).
pub const ERREPIME_DAMPING_DAYS: f64 = 400.0;
/// Damping rate (1/day) of that pass.
pub const ERREPIME_DAMPING_RATE_PER_DAY: f64 = 0.03;

/// The passes of one full-model run: damped pass of `damping_days` at `damping_rate_per_day`
/// from a naive start at Cassini state 1 at `start_days`, undamped pass back to the start, then
/// an undamped final run over [`start_days`, `start_days + final_days`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullModelPlan {
    pub start_days: f64,
    pub damping_days: f64,
    pub damping_rate_per_day: f64,
    pub final_days: f64,
    /// Steps (of the default 1/96 d) between kept samples.
    pub output_every_steps: u64,
}

/// What one full-model run gives.
#[derive(Debug, Clone)]
pub struct FullModelRun {
    pub model: RotationModel,
    pub target: EquilibriumTarget,
    /// The naive start (before damping), at the start of the span.
    pub naive_state: [f64; 6],
    /// The final undamped pass.
    pub final_pass: RunOutput,
    /// The output variables of the final pass.
    pub outputs: Vec<OutputSample>,
}

/// Why a full-model run failed: the error of the step that failed, shown as that error (the
/// study records the text of a failed sample as it was).
#[derive(Debug, thiserror::Error)]
pub enum FullModelRunError {
    #[error(transparent)]
    Model(#[from] RotationError),
    #[error(transparent)]
    Equilibrium(#[from] EquilibriumError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Outputs(#[from] OutputError),
}

/// Runs the full rotation model of `body` with the moments of `varied` along `orbit` by
/// `plan` (the paper's damped initial conditions, then the final run). `n`, the node rate and
/// I (rad/day, rad) fix the normalisation and the Cassini-state target.
#[allow(clippy::too_many_arguments)]
pub fn full_model_run<O: OrbitInput + Clone>(
    varied: &Parameters,
    body: Body,
    mean_motion_rad_per_day: f64,
    node_rate_rad_per_day: f64,
    inclination_rad: f64,
    orbit: O,
    plan: &FullModelPlan,
) -> Result<FullModelRun, FullModelRunError> {
    let model = RotationModel::from_parameters(varied, body, mean_motion_rad_per_day)?;
    let target = EquilibriumTarget::cassini_state_1(
        &model,
        mean_motion_rad_per_day,
        node_rate_rad_per_day,
        inclination_rad,
    )?;
    let naive = naive_start(&orbit, plan.start_days, &target)?;
    let damping = Damping::new(plan.damping_rate_per_day, target)?;
    let settings = |end_days: f64| RunSettings {
        output_every_steps: plan.output_every_steps,
        ..RunSettings::new(plan.start_days, end_days)
    };
    let mut damping_run = RotationRun::new(
        model,
        orbit.clone(),
        settings(plan.start_days + plan.damping_days),
    )?;
    let start = damping_run.damped_initial_conditions(naive, damping, |_| {})?;
    let mut run = RotationRun::new(model, orbit.clone(), settings(plan.start_days + plan.final_days))?;
    let final_pass = run.forward(start, |_| {})?;
    let polar = PolarMotionScale::from_satellite(varied.satellite(body))?;
    let outputs = output_series(&final_pass.times_days, &final_pass.states, &orbit, &polar)?;
    Ok(FullModelRun {
        model,
        target,
        naive_state: naive,
        final_pass,
        outputs,
    })
}
