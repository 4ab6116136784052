//! The rotation runs of section 3 of the paper: fixed-step ABM10 integrations of
//! `equ:equhamil` (the Hamiltonian `equ:Htotal`) along an orbit input, with
//!
//! * [`RotationRun`]: the driver — span [t0, t1] in days from J2000, step, output decimation,
//!   progress callback, checks of the inputs and of divergence;
//! * [`RotationRun::damped_initial_conditions`]: the paper's procedure for initial conditions
//!   without free librations (damped forward pass, undamped reverse pass, see
//!   [`crate::rotation::equilibrium`]).
//!
//! The free periods of a run (`tab:freqlib`) are extracted in [`crate::rotation::free_modes`].
//!
//! **Step.** The ABM10 PECE scheme is stable for h ω < 0.144 (`abm` module notes), ω the
//! fastest free frequency of the linearised system; the fastest here is Epimetheus' ω_u
//! (period ≈ 0.74 d from the model's own `equ:omegu`), i.e. h < 0.017 d; at h = 1/48 d
//! (h ω_u ≈ 0.18) the run indeed blows up (tests/rotation_runs.rs). The default
//! step is [`DEFAULT_STEP_DAYS`] = 1/96 d (15 min, 4 steps per hourly sample), h ω_u ≈ 0.09.
//! The scheme is of order 10, so halving the step divides the error by about 2^10, and the
//! difference between the default step and half of it is the default step's error: mostly a
//! phase drift of p, growing about linearly in time.
//! `tests/rotation_runs.rs` (`step_halving_shows_tenth_order_and_measures_the_default_step_error`)
//! measures both on Epimetheus with free librations over 20 days, prints them and bounds them.
//! The right-hand
//! side uses the hand-written gradient ([`FastRotationEquations`], equal to the automatic
//! differentiation of the model to rounding, see [`crate::rotation::hamiltonian`]).

use crate::params::{Body, Parameters};
use crate::rotation::abm::{AbmConfig, AbmError, AbmIntegrator, OdeSystem};
use crate::rotation::equilibrium::{DampedRotation, Damping};
use crate::rotation::hamiltonian::{FastRotationEquations, RotationEquations, RotationError, RotationModel};
use crate::rotation::orbit_input::OrbitInput;

/// The default integration step: 1/96 day (15 minutes).
pub const DEFAULT_STEP_DAYS: f64 = 1.0 / 96.0;

/// Errors of a rotation run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The model could not be built (e.g. moments violating A ≤ B ≤ C).
    #[error("rotation run: model: {0}")]
    Model(#[from] RotationError),
    /// A run setting is invalid.
    #[error("rotation run: setting `{setting}` = {value} is invalid: {reason}")]
    InvalidSetting {
        setting: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// A time of the run lies outside the orbit input.
    #[error("rotation run: time {time_days} d ({which}) lies outside the orbit span [{orbit_start_days}, {orbit_end_days}] d")]
    OutsideOrbitSpan {
        which: &'static str,
        time_days: f64,
        orbit_start_days: f64,
        orbit_end_days: f64,
    },
    /// The step does not divide the span into a whole number of steps.
    #[error("rotation run: step {step_days} d does not divide the span {span_days} d ({steps} steps)")]
    StepDoesNotDivideSpan {
        step_days: f64,
        span_days: f64,
        steps: f64,
    },
    /// The output interval does not divide the number of steps.
    #[error(
        "rotation run: output every {output_every_steps} steps does not divide the {steps} steps of the run"
    )]
    OutputDoesNotDivide { output_every_steps: u64, steps: u64 },
    /// The integrator failed (NaN, right-hand side error, ...).
    #[error("rotation run: integration: {0}")]
    Integration(#[from] AbmError<RotationError>),
    /// The run diverged: |P − 1| exceeded the bound.
    #[error("rotation run diverged at t = {time_days} d: P = {p_momentum}, |P − 1| > {bound}")]
    Diverged {
        time_days: f64,
        p_momentum: f64,
        bound: f64,
    },
    /// The damping set-up failed.
    #[error("rotation run: {0}")]
    Equilibrium(#[from] crate::rotation::equilibrium::EquilibriumError),
    /// The frequency analysis failed.
    #[error("rotation run: frequency analysis of `{signal}`: {source}")]
    Naff {
        signal: &'static str,
        source: crate::naff::NaffError,
    },
    /// No free term was found in a signal.
    #[error("rotation run: no term of `{signal}` is free of the orbital frequencies")]
    NoFreeTerm { signal: &'static str },
}

/// Settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Start of the span (days from J2000).
    pub start_days: f64,
    /// End of the span (days from J2000), after the start.
    pub end_days: f64,
    /// Step (days), positive; it must divide the span.
    pub step_days: f64,
    /// A sample is kept every this many steps (e.g. 4 steps of 15 min: hourly).
    pub output_every_steps: u64,
    /// Divergence bound on |P − 1|.
    pub max_spin_deviation: f64,
}

impl RunSettings {
    /// Settings with the default step, hourly output and |P − 1| ≤ 0.5.
    pub fn new(start_days: f64, end_days: f64) -> Self {
        Self {
            start_days,
            end_days,
            step_days: DEFAULT_STEP_DAYS,
            output_every_steps: 4,
            max_spin_deviation: 0.5,
        }
    }

    /// Number of steps of the span; checks the step divides it.
    pub fn steps(&self) -> Result<u64, RunError> {
        for (setting, value) in [
            ("start_days", self.start_days),
            ("end_days", self.end_days),
            ("step_days", self.step_days),
        ] {
            if !value.is_finite() {
                return Err(RunError::InvalidSetting {
                    setting,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if self.end_days <= self.start_days {
            return Err(RunError::InvalidSetting {
                setting: "end_days",
                value: self.end_days,
                reason: "must exceed start_days",
            });
        }
        if self.step_days <= 0.0 {
            return Err(RunError::InvalidSetting {
                setting: "step_days",
                value: self.step_days,
                reason: "must be positive",
            });
        }
        if self.max_spin_deviation.is_nan() || self.max_spin_deviation <= 0.0 {
            return Err(RunError::InvalidSetting {
                setting: "max_spin_deviation",
                value: self.max_spin_deviation,
                reason: "must be positive",
            });
        }
        let span = self.end_days - self.start_days;
        let steps = span / self.step_days;
        let whole = steps.round();
        if whole < 1.0 || (steps - whole).abs() > 1e-9 * whole.max(1.0) {
            return Err(RunError::StepDoesNotDivideSpan {
                step_days: self.step_days,
                span_days: span,
                steps,
            });
        }
        let whole = whole as u64;
        if self.output_every_steps == 0 || !whole.is_multiple_of(self.output_every_steps) {
            return Err(RunError::OutputDoesNotDivide {
                output_every_steps: self.output_every_steps,
                steps: whole,
            });
        }
        Ok(whole)
    }
}

/// Progress of a pass, given to the callback about every 1 % of the pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Which pass ("forward", "damped", "reverse").
    pub pass: &'static str,
    /// Current time (days).
    pub time_days: f64,
    /// Fraction of the pass done, in [0, 1].
    pub fraction: f64,
}

/// The sampled result of a pass.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Sample times (days), in the order of integration.
    pub times_days: Vec<f64>,
    /// States (p, P, r, R, ξ_q, η_q) at those times.
    pub states: Vec<[f64; 6]>,
    /// Right-hand-side evaluations of the pass.
    pub evaluations: u64,
    /// Wall-clock time of the pass (s).
    pub elapsed_seconds: f64,
}

impl RunOutput {
    /// The last state.
    pub fn final_state(&self) -> [f64; 6] {
        *self
            .states
            .last()
            .expect("a pass has at least its initial sample")
    }

    /// The samples in increasing time (a reverse pass is stored backwards).
    pub fn chronological(mut self) -> Self {
        if self.times_days.len() > 1 && self.times_days[0] > self.times_days[self.times_days.len() - 1] {
            self.times_days.reverse();
            self.states.reverse();
        }
        self
    }
}

/// The integrator settings of the runs: the paper's ABM10 (order-10 corrector), with a starting
/// phase accurate to 1e-12 relative per component instead of 1e-14. R = P(1 − cos K) is only
/// ~1e-5 to 1e-6 at the Cassini state, and its extrapolation error estimate, relative to R
/// itself, cannot always reach 1e-14 (observed: 1.1e-13 with 64 sub-intervals); 1e-12 of R over
/// the nine starting steps is far below the 1e-8 per 20 days of the Adams steps.
///
/// The wobble variables ξ_q, η_q start at zero in the naive start, so their own increments
/// (~1e-11) are their only scale and the round-off of the node times at |t| ~ 18,000 d decides
/// their estimate (differences of 5e-20 measured, i.e. 1e-7 relative); their errors are
/// measured against a floor of 1e-6 instead (an absolute 1e-18 on variables of order 1).
pub fn run_integrator_config() -> AbmConfig {
    let mut config = AbmConfig::default();
    config.starter.relative_tolerance = 1e-12;
    config.starter.absolute_scale_floor = 1e-6;
    config.starter.max_substeps = 256;
    config
}

/// The driver of the rotation runs of one body along an orbit input.
#[derive(Debug, Clone)]
pub struct RotationRun<O: OrbitInput> {
    /// The equations (model + orbit).
    pub equations: RotationEquations<O>,
    /// Span, step, output and divergence settings.
    pub settings: RunSettings,
    integrator: AbmIntegrator,
}

impl<O: OrbitInput> RotationRun<O> {
    /// A run of `model` along `orbit`; checks the settings and that the span lies in the orbit's.
    pub fn new(model: RotationModel, orbit: O, settings: RunSettings) -> Result<Self, RunError> {
        settings.steps()?;
        let (orbit_start_days, orbit_end_days) = orbit.span_days();
        for (which, time_days) in [("start", settings.start_days), ("end", settings.end_days)] {
            if !(time_days >= orbit_start_days && time_days <= orbit_end_days) {
                return Err(RunError::OutsideOrbitSpan {
                    which,
                    time_days,
                    orbit_start_days,
                    orbit_end_days,
                });
            }
        }
        let integrator = AbmIntegrator::new(run_integrator_config())
            .map_err(|e| RunError::Integration(AbmError::Config(e)))?;
        Ok(Self {
            equations: RotationEquations::new(model, orbit),
            settings,
            integrator,
        })
    }

    /// A run of one satellite of the paper (`tab:param`); fails if its moments violate A ≤ B ≤ C.
    pub fn from_parameters(
        params: &Parameters,
        body: Body,
        normalising_mean_motion_rad_per_day: f64,
        orbit: O,
        settings: RunSettings,
    ) -> Result<Self, RunError> {
        let model = RotationModel::from_parameters(params, body, normalising_mean_motion_rad_per_day)?;
        Self::new(model, orbit, settings)
    }

    /// Undamped pass from the start of the span to its end.
    pub fn forward(
        &mut self,
        initial_state: [f64; 6],
        progress: impl FnMut(Progress),
    ) -> Result<RunOutput, RunError> {
        self.undamped(initial_state, true, "forward", progress)
    }

    /// Undamped pass from the end of the span back to its start.
    pub fn reverse(
        &mut self,
        final_state: [f64; 6],
        progress: impl FnMut(Progress),
    ) -> Result<RunOutput, RunError> {
        self.undamped(final_state, false, "reverse", progress)
    }

    /// Undamped pass over the span from `state`, forward (from the start) or backward (from the end).
    fn undamped(
        &mut self,
        state: [f64; 6],
        forward: bool,
        pass: &'static str,
        progress: impl FnMut(Progress),
    ) -> Result<RunOutput, RunError> {
        drive(
            &self.integrator,
            &mut FastRotationEquations(&mut self.equations),
            &self.settings,
            state,
            forward,
            pass,
            progress,
        )
    }

    /// Damped pass (−α(x − x*) added) from the start of the span to its end.
    pub fn forward_damped(
        &mut self,
        initial_state: [f64; 6],
        damping: Damping,
        progress: impl FnMut(Progress),
    ) -> Result<RunOutput, RunError> {
        let settings = self.settings;
        let integrator = self.integrator.clone();
        let mut system = DampedRotation {
            equations: &mut self.equations,
            damping,
        };
        drive(
            &integrator,
            &mut system,
            &settings,
            initial_state,
            true,
            "damped",
            progress,
        )
    }

    /// The paper's initial conditions: a damped pass over the span from `naive_state`, then an
    /// undamped pass back to the start; returns the state reached at the start.
    pub fn damped_initial_conditions(
        &mut self,
        naive_state: [f64; 6],
        damping: Damping,
        mut progress: impl FnMut(Progress),
    ) -> Result<[f64; 6], RunError> {
        let damped = self.forward_damped(naive_state, damping, &mut progress)?;
        let back = self.reverse(damped.final_state(), &mut progress)?;
        Ok(back.final_state())
    }
}

/// Integrates `system` over the span of `settings` (forward or backward), sampling every
/// `output_every_steps` steps and checking |P − 1| at every sample.
fn drive<S: OdeSystem<Error = RotationError>>(
    integrator: &AbmIntegrator,
    system: &mut S,
    settings: &RunSettings,
    initial_state: [f64; 6],
    forward: bool,
    pass: &'static str,
    mut progress: impl FnMut(Progress),
) -> Result<RunOutput, RunError> {
    let steps = settings.steps()?;
    let timer = std::time::Instant::now();
    let (t_from, step) = if forward {
        (settings.start_days, settings.step_days)
    } else {
        (settings.end_days, -settings.step_days)
    };
    let every = settings.output_every_steps;
    let samples = (steps / every) as usize + 1;
    let mut times_days = Vec::with_capacity(samples);
    let mut states = Vec::with_capacity(samples);
    let check = |t: f64, y: &[f64]| -> Result<(), RunError> {
        if !(y[1] - 1.0).is_finite() || (y[1] - 1.0).abs() > settings.max_spin_deviation {
            return Err(RunError::Diverged {
                time_days: t,
                p_momentum: y[1],
                bound: settings.max_spin_deviation,
            });
        }
        Ok(())
    };
    check(t_from, &initial_state)?;
    let mut integration = integrator.begin(system, t_from, &initial_state, step)?;
    times_days.push(t_from);
    states.push(initial_state);
    let report_every = (samples / 100).max(1);
    for k in 1..samples {
        integration.advance(system, every, every, |_, _, _| {})?;
        let y = integration.state();
        let t = integration.time();
        check(t, y)?;
        times_days.push(t);
        states.push([y[0], y[1], y[2], y[3], y[4], y[5]]);
        if k % report_every == 0 || k + 1 == samples {
            progress(Progress {
                pass,
                time_days: t,
                fraction: k as f64 / (samples - 1) as f64,
            });
        }
    }
    Ok(RunOutput {
        times_days,
        states,
        evaluations: integration.diagnostics().derivative_evaluations,
        elapsed_seconds: timer.elapsed().as_secs_f64(),
    })
}
