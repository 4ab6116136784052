//! The rotation runs of section 3 of the paper: fixed-step ABM10 integrations of
//! `equ:equhamil` (the Hamiltonian `equ:Htotal`) along an orbit input, with
//!
//! * [`RotationRun`]: the driver — span [t0, t1] in days from J2000, step, output decimation,
//!   progress callback, checks of the inputs and of divergence;
//! * [`RotationRun::damped_initial_conditions`]: the paper's procedure for initial conditions
//!   without free librations (damped forward pass, undamped reverse pass, see
//!   [`crate::rotation::equilibrium`]);
//! * [`free_librations`]: the free periods T_u, T_v, T_w (`tab:freqlib`) by frequency analysis
//!   (NAFF) of a run: the forced terms are integer combinations of the orbital frequencies, the
//!   free ones are not; and [`free_term_amplitudes`], the amplitudes of the free terms of a run
//!   at given free frequencies.
//!
//! **Step.** The ABM10 PECE scheme is stable for h ω < 0.144 (`abm` module notes), ω the
//! fastest free frequency of the linearised system; the fastest here is Epimetheus' ω_u
//! (period ≈ 0.74 d from the model's own `equ:omegu`), i.e. h < 0.017 d; at h = 1/48 d
//! (h ω_u ≈ 0.18) the run indeed blows up within a week (tests/rotation_runs.rs). The default
//! step is [`DEFAULT_STEP_DAYS`] = 1/96 d (15 min, 4 steps per hourly sample), h ω_u ≈ 0.09.
//! Measured by step halving on Epimetheus (e = 0.01, I = 6e-3, with free librations, 20 days):
//! |y(1/96) − y(1/192)| = 9.5e-9 and |y(1/192) − y(1/384)| = 2.6e-12 (ratio ≈ 3600, order ≥ 10),
//! so the error of the default step is ≈ 1e-8 rad per 20 days, mostly a phase drift of p; it
//! grows about linearly, to ≈ 2e-5 rad over 100 years (1e-3 of a 1° libration). The right-hand
//! side uses a hand-written gradient ([`hamiltonian_gradient_by_hand`], equal to the automatic
//! differentiation of the model to 3e-16): 100 years of one body take ≈ 5 s of CPU.

use crate::naff::{analyse, CombinationSpace, Fundamental, NaffOptions, Signal};
use crate::params::{Body, Parameters};
use crate::rotation::abm::{AbmConfig, AbmError, AbmIntegrator, OdeSystem};
use crate::rotation::equilibrium::{DampedRotation, Damping};
use crate::rotation::hamiltonian::{RotationEquations, RotationError, RotationModel};
use crate::rotation::orbit_input::OrbitInput;
use num_complex::Complex64;
use std::f64::consts::PI;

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
        let settings = self.settings;
        let integrator = self.integrator.clone();
        drive(
            &integrator,
            &mut FastRotationEquations(&mut self.equations),
            &settings,
            initial_state,
            true,
            "forward",
            progress,
        )
    }

    /// Undamped pass from the end of the span back to its start.
    pub fn reverse(
        &mut self,
        final_state: [f64; 6],
        progress: impl FnMut(Progress),
    ) -> Result<RunOutput, RunError> {
        let settings = self.settings;
        let integrator = self.integrator.clone();
        drive(
            &integrator,
            &mut FastRotationEquations(&mut self.equations),
            &settings,
            final_state,
            false,
            "reverse",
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

/// The orbital frequencies the forced terms are combinations of (rad/day).
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitalFrequencies {
    /// Named frequencies with the largest |k| searched for each, e.g. ("lambda", n, 3),
    /// ("Omega", Ω̇, 1), ("varpi", ϖ̇, 1). Keep the node and pericentre multiples small: their
    /// rates nearly cancel, so wide bounds fill the frequency axis with combinations.
    pub fundamentals: Vec<(String, f64, i32)>,
    /// Frequency tolerance of the match (rad/day).
    pub tolerance_rad_per_day: f64,
}

impl OrbitalFrequencies {
    /// Whether `frequency` (sign ignored) is within the tolerance of a combination of the
    /// orbital frequencies and of the free frequencies `known_free` (each used at most once: the
    /// node and pericentre rates nearly cancel, so wide bounds would make the combinations dense).
    pub fn is_combination(&self, frequency: f64, known_free: &[f64]) -> bool {
        let mut fundamentals: Vec<Fundamental> = self
            .fundamentals
            .iter()
            .map(|(name, w, _)| Fundamental {
                name: name.clone(),
                frequency: *w,
                phase_rad: 0.0,
            })
            .collect();
        let mut bounds: Vec<(i32, i32)> = self.fundamentals.iter().map(|(_, _, k)| (-*k, *k)).collect();
        for (k, w) in known_free.iter().enumerate() {
            fundamentals.push(Fundamental {
                name: format!("free{k}"),
                frequency: *w,
                phase_rad: 0.0,
            });
            bounds.push((-1, 1));
        }
        let space = CombinationSpace::new(fundamentals, bounds);
        space
            .identify(frequency.abs(), None, self.tolerance_rad_per_day)
            .is_some()
    }

    /// Whether `frequency` (sign ignored) is a combination of the orbital frequencies alone.
    pub fn is_forced(&self, frequency: f64) -> bool {
        self.is_combination(frequency, &[])
    }
}

/// The signals of the three free modes: ψ for u (longitude), R for v (obliquity), ξ_q for w (wobble).
fn mode_signals(states: &[[f64; 6]], tidal_libration_rad: &[f64]) -> [(&'static str, Vec<f64>); 3] {
    [
        ("psi", tidal_libration_rad.to_vec()),
        ("R", states.iter().map(|y| y[3]).collect()),
        ("xi_q", states.iter().map(|y| y[4]).collect()),
    ]
}

/// A free term found by the frequency analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeTerm {
    /// Frequency (rad/day, positive).
    pub frequency_rad_per_day: f64,
    /// Period (days).
    pub period_days: f64,
    /// Amplitude in the unit of the mode's signal (rad for ψ, nC-units for R and ξ_q).
    pub amplitude: f64,
}

/// The free terms of the three modes, in the order (u, v, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeLibrations {
    /// T_u, T_v, T_w terms.
    pub modes: [FreeTerm; 3],
}

/// NAFF of ψ, R and ξ_q of a run (uniform sampling, chronological). In ψ, the strongest term
/// that is not a combination of the orbital frequencies is the free term u; in R (then ξ_q), the
/// strongest term that is not a combination of the orbital frequencies and of the free
/// frequencies already found is v (then w): the coupling puts lines of ω_u into R and ξ_q.
pub fn free_librations(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    orbital: &OrbitalFrequencies,
    max_terms: usize,
) -> Result<FreeLibrations, RunError> {
    strongest_free_lines(
        times_days,
        states,
        tidal_libration_rad,
        orbital,
        max_terms,
        |_, _, _| true,
    )
}

/// Free terms by contrast with a run without free librations: NAFF of ψ, R and ξ_q of a run
/// started away from the equilibrium (`excited`), keeping in each signal the strongest line
/// (i) that the reference run (same orbit and span, free librations damped) does not show —
/// its amplitude there is below `contrast` times its amplitude in the excited run — and (ii) that
/// is not a combination of the orbital frequencies with the free frequencies already found.
/// Forced lines are the same in both runs whatever their frequency, so (i) needs no catalogue of
/// forced combinations; (ii) discards the modulations of a free line found earlier (for Janus,
/// ω_v + ϖ̇ − Ω̇ lies 0.025 rad/d from ω_w in ξ_q); (iii) lines within `sideband_half_width` of a
/// free frequency already found are that mode's own sidebands (a slow modulation of the orbit,
/// such as the swaps, spreads a free line over a band: for Epimetheus, whose ω_u changes between
/// swaps, lines 0.005 rad/d from ω_u carry a third of its amplitude).
#[allow(clippy::too_many_arguments)]
pub fn free_librations_by_contrast(
    excited: &RunOutput,
    excited_psi: &[f64],
    reference: &RunOutput,
    reference_psi: &[f64],
    orbital: &OrbitalFrequencies,
    contrast: f64,
    sideband_half_width_rad_per_day: f64,
    max_terms: usize,
) -> Result<FreeLibrations, RunError> {
    let count = excited.times_days.len().min(reference.times_days.len());
    let reference_signals = mode_signals(&reference.states[..count], &reference_psi[..count]);
    let reference_times = &reference.times_days[..count];
    strongest_free_lines(
        &excited.times_days,
        &excited.states,
        excited_psi,
        orbital,
        max_terms,
        |mode, term, found| {
            let w = term.frequency.abs();
            found
                .iter()
                .all(|f| (w - f).abs() > sideband_half_width_rad_per_day)
                && amplitude_at_frequency(reference_times, &reference_signals[mode].1, w)
                    < contrast * term.modulus()
        },
    )
}

/// In each mode signal (ψ, R, ξ_q in turn), the strongest NAFF line that is not the constant,
/// not a combination of the orbital frequencies with the free frequencies found so far, and that
/// `accept(mode, line, found)` keeps.
fn strongest_free_lines(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    orbital: &OrbitalFrequencies,
    max_terms: usize,
    accept: impl Fn(usize, &crate::naff::Term, &[f64]) -> bool,
) -> Result<FreeLibrations, RunError> {
    let signals = mode_signals(states, tidal_libration_rad);
    let mut modes = [FreeTerm {
        frequency_rad_per_day: 0.0,
        period_days: 0.0,
        amplitude: 0.0,
    }; 3];
    let mut found: Vec<f64> = Vec::with_capacity(3);
    for (mode, (slot, (name, values))) in modes.iter_mut().zip(signals).enumerate() {
        let signal =
            Signal::real_at(times_days, values).map_err(|source| RunError::Naff { signal: name, source })?;
        let options = NaffOptions {
            max_terms,
            epoch: times_days[0],
            ..NaffOptions::default()
        };
        let spectrum =
            analyse(&signal, &options).map_err(|source| RunError::Naff { signal: name, source })?;
        let free = spectrum
            .by_amplitude()
            .into_iter()
            .filter(|term| {
                term.frequency.abs() > spectrum.resolution && !orbital.is_combination(term.frequency, &found)
            })
            .find(|term| accept(mode, term, &found))
            .ok_or(RunError::NoFreeTerm { signal: name })?;
        let w = free.frequency.abs();
        found.push(w);
        *slot = FreeTerm {
            frequency_rad_per_day: w,
            period_days: 2.0 * PI / w,
            amplitude: free.modulus(),
        };
    }
    Ok(FreeLibrations { modes })
}

/// Amplitude of the sinusoid of frequency ω in a real, uniformly sampled signal, by projection
/// on e^{iωt} with a Hanning window (the weighted mean removed first). Leakage from a term at
/// distance Δω falls as (resolution/Δω)³, negligible for the well separated free terms here.
pub fn amplitude_at_frequency(times_days: &[f64], values: &[f64], frequency_rad_per_day: f64) -> f64 {
    let count = values.len();
    if count < 2 {
        return 0.0;
    }
    let t0 = times_days[0];
    let span = times_days[count - 1] - t0;
    let weights: Vec<f64> = times_days
        .iter()
        .map(|t| 1.0 - (2.0 * PI * (t - t0) / span).cos())
        .collect();
    let total: f64 = weights.iter().sum();
    let mean = weights.iter().zip(values).map(|(w, v)| w * v).sum::<f64>() / total;
    let sum: Complex64 = times_days
        .iter()
        .zip(values)
        .zip(&weights)
        .map(|((t, v), w)| Complex64::from_polar(w * (v - mean), -frequency_rad_per_day * (t - t0)))
        .sum();
    2.0 * sum.norm() / total
}

/// Amplitudes of the free terms (u, v, w) of a run at the given free frequencies, measured in
/// the same signals as [`free_librations`] (ψ, R, ξ_q).
pub fn free_term_amplitudes(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    frequencies_rad_per_day: [f64; 3],
) -> [f64; 3] {
    let signals = mode_signals(states, tidal_libration_rad);
    let mut out = [0.0; 3];
    for ((slot, (_, values)), w) in out.iter_mut().zip(signals).zip(frequencies_rad_per_day) {
        *slot = amplitude_at_frequency(times_days, &values, w);
    }
    out
}

// ---------------------------------------------------------------------------------------
// The right-hand side used by the runs: Hamilton's equations with a hand-written gradient
// ---------------------------------------------------------------------------------------

type Matrix3x3 = [[f64; 3]; 3];

fn times(m: &Matrix3x3, v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// The gradient ∂H/∂(p, P, r, R, ξ_q, η_q) of `equ:Htotal` (divided by nC) written out by hand.
///
/// Same Hamiltonian as [`RotationModel::hamiltonian`]: the body-frame direction of Saturn is
/// b = W(P, ξ_q, η_q) R3(−p) V(P, r, R) ŝ (the factorisation of
/// [`crate::rotation::andoyer::inertial_to_body_matrix`]); V = k (a1 b_x² + a2 b_y²) with
/// k = −(3/(2n)) G M♄ f/d³, a1 = γ1 + γ2, a2 = γ1 − γ2, so ∂V/∂q = 2k (a1 b_x ∂b_x/∂q + a2 b_y ∂b_y/∂q),
/// and ∂b/∂q follows from the partial derivatives of the three factors. It gives the same values
/// as the automatic differentiation of the model (checked to ~1e-13 in the tests) about five
/// times faster, which the 100-year runs need.
pub fn hamiltonian_gradient_by_hand(
    model: &RotationModel,
    y: &[f64; 6],
    saturn: &crate::rotation::orbit_input::SaturnGeometry,
) -> [f64; 6] {
    let n = model.normalising_mean_motion_rad_per_day;
    let g1 = model.inertia.gamma1();
    let g2 = model.inertia.gamma2();
    let (p, big_p, r, big_r, xi, eta) = (y[0], y[1], y[2], y[3], y[4], y[5]);
    // Kinetic part, equ:kinrj.
    let cx = (g1 + g2) / (1.0 - g1 - g2);
    let ce = (g1 - g2) / (1.0 - g1 + g2);
    let r2 = xi * xi + eta * eta;
    let mix = xi * xi * cx + eta * eta * ce;
    let mut grad = [
        0.0,
        big_p * n + mix * n / 2.0,
        0.0,
        0.0,
        (-2.0 * xi * mix + (4.0 * big_p - r2) * 2.0 * xi * cx) * n / 8.0,
        (-2.0 * eta * mix + (4.0 * big_p - r2) * 2.0 * eta * ce) * n / 8.0,
    ];
    let Some(field) = model.saturn else {
        return grad;
    };
    // W = R3(q) R1(−J) R3(−q) and its partials in P, ξ, η.
    let i = 0.5 / big_p;
    let di_dp = -2.0 * i * i;
    let s = (1.0 / big_p - r2 * i * i).sqrt();
    let ds_dp = (-1.0 / (big_p * big_p) - 2.0 * r2 * i * di_dp) / (2.0 * s);
    let ds_dxi = -xi * i * i / s;
    let ds_deta = -eta * i * i / s;
    let w = [
        [1.0 - xi * xi * i, xi * eta * i, -xi * s],
        [xi * eta * i, 1.0 - eta * eta * i, eta * s],
        [xi * s, -eta * s, 1.0 - r2 * i],
    ];
    let dw_dp = [
        [-xi * xi * di_dp, xi * eta * di_dp, -xi * ds_dp],
        [xi * eta * di_dp, -eta * eta * di_dp, eta * ds_dp],
        [xi * ds_dp, -eta * ds_dp, -r2 * di_dp],
    ];
    let dw_dxi = [
        [-2.0 * xi * i, eta * i, -s - xi * ds_dxi],
        [eta * i, 0.0, eta * ds_dxi],
        [s + xi * ds_dxi, -eta * ds_dxi, -2.0 * xi * i],
    ];
    let dw_deta = [
        [0.0, xi * i, -xi * ds_deta],
        [xi * i, -2.0 * eta * i, s + eta * ds_deta],
        [xi * ds_deta, -s - eta * ds_deta, -2.0 * eta * i],
    ];
    // V = R3(−r) R1(−K) R3(r) with c = 1 − cos K = R/P, and its partials in c and r.
    let c = big_r / big_p;
    let sk = (c * (2.0 - c)).sqrt();
    let dsk_dc = (1.0 - c) / sk;
    let (sr, cr) = r.sin_cos();
    let v = [
        [1.0 - c * sr * sr, -c * sr * cr, sk * sr],
        [-c * sr * cr, 1.0 - c * cr * cr, sk * cr],
        [-sk * sr, -sk * cr, 1.0 - c],
    ];
    let dv_dc = [
        [-sr * sr, -sr * cr, dsk_dc * sr],
        [-sr * cr, -cr * cr, dsk_dc * cr],
        [-dsk_dc * sr, -dsk_dc * cr, -1.0],
    ];
    let cos_2r = cr * cr - sr * sr;
    let dv_dr = [
        [-2.0 * c * sr * cr, -c * cos_2r, sk * cr],
        [-c * cos_2r, 2.0 * c * cr * sr, -sk * sr],
        [-sk * cr, sk * sr, 0.0],
    ];
    let (sp, cp) = p.sin_cos();
    let spin = [[cp, sp, 0.0], [-sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let dspin_dp = [[-sp, cp, 0.0], [-cp, -sp, 0.0], [0.0, 0.0, 0.0]];
    let direction = saturn.direction_inertial;
    let u = times(&v, &direction);
    let spun = times(&spin, &u);
    let b = times(&w, &spun);
    let k = -1.5 * field.tidal_strength_per_day2(saturn.distance_km) / n;
    let (a1, a2) = (g1 + g2, g1 - g2);
    let dv_of = |db: [f64; 3]| 2.0 * k * (a1 * b[0] * db[0] + a2 * b[1] * db[1]);
    let through_node = |dv: &Matrix3x3| times(&w, &times(&spin, &times(dv, &direction)));
    let db_dc = through_node(&dv_dc);
    let db_dp_spin = times(&w, &times(&dspin_dp, &u));
    let db_dr = through_node(&dv_dr);
    let dw_spun = times(&dw_dp, &spun);
    let db_dbig_p = [
        dw_spun[0] - db_dc[0] * big_r / (big_p * big_p),
        dw_spun[1] - db_dc[1] * big_r / (big_p * big_p),
        dw_spun[2] - db_dc[2] * big_r / (big_p * big_p),
    ];
    grad[0] += dv_of(db_dp_spin);
    grad[1] += dv_of(db_dbig_p);
    grad[2] += dv_of(db_dr);
    grad[3] += dv_of([db_dc[0] / big_p, db_dc[1] / big_p, db_dc[2] / big_p]);
    grad[4] += dv_of(times(&dw_dxi, &spun));
    grad[5] += dv_of(times(&dw_deta, &spun));
    grad
}

/// dy/dt of `equ:equhamil` at (t, y) along the orbit of `equations`, with the hand-written
/// gradient ([`hamiltonian_gradient_by_hand`]); checks the state like
/// [`RotationEquations::derivative`] and counts the evaluation.
pub fn rotation_derivative<O: OrbitInput>(
    equations: &mut RotationEquations<O>,
    t_days: f64,
    y: &[f64],
    dydt: &mut [f64],
) -> Result<(), RotationError> {
    let state: [f64; 6] = y.try_into().map_err(|_| RotationError::WrongLength {
        slice: "y",
        got: y.len(),
    })?;
    if dydt.len() != 6 {
        return Err(RotationError::WrongLength {
            slice: "dydt",
            got: dydt.len(),
        });
    }
    crate::rotation::andoyer::ModifiedAndoyer::from_array(&state)?;
    let saturn = equations.orbit.saturn_geometry(t_days)?;
    let grad = hamiltonian_gradient_by_hand(&equations.model, &state, &saturn);
    dydt.copy_from_slice(&crate::rotation::hamiltonian::canonical_flow(&grad));
    equations.evaluations += 1;
    Ok(())
}

/// [`RotationEquations`] with the hand-written gradient, as a system for the integrator.
#[derive(Debug)]
pub struct FastRotationEquations<'a, O: OrbitInput>(pub &'a mut RotationEquations<O>);

impl<O: OrbitInput> OdeSystem for FastRotationEquations<'_, O> {
    type Error = RotationError;
    fn dimension(&self) -> usize {
        6
    }
    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), RotationError> {
        rotation_derivative(self.0, time, state, derivative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::orbit_input::SaturnGeometry;

    #[test]
    fn hand_gradient_equals_automatic_differentiation() {
        let params = Parameters::paper_default().unwrap();
        let mut x = 0.412_345_f64;
        let mut next = move || {
            x = (x * 7919.0 + 0.377).fract();
            x
        };
        let mut worst = 0.0_f64;
        for body in Body::BOTH {
            let model = RotationModel::from_parameters(&params, body, 9.05).unwrap();
            for k in 0..40 {
                let big_p = 0.9 + 0.2 * next();
                let y = [
                    6.0 * next() - 3.0,
                    big_p,
                    6.0 * next() - 3.0,
                    big_p * (1e-6 + 0.5 * next()),
                    0.6 * next() - 0.3,
                    0.6 * next() - 0.3,
                ];
                let (a, b) = (0.7 * k as f64 + 0.2, 0.3 * k as f64 - 0.1);
                let saturn = SaturnGeometry {
                    direction_inertial: [a.cos() * b.cos(), a.sin() * b.cos(), b.sin()],
                    distance_km: 151_000.0 + 300.0 * k as f64,
                };
                let (_, ad) = model.hamiltonian_and_gradient(&y, &saturn);
                let hand = hamiltonian_gradient_by_hand(&model, &y, &saturn);
                let scale = ad.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
                for i in 0..6 {
                    let relative = (hand[i] - ad[i]).abs() / scale;
                    worst = worst.max(relative);
                    assert!(
                        relative < 1e-12,
                        "{body:?} state {k} component {i}: hand {} vs AD {}",
                        hand[i],
                        ad[i]
                    );
                }
            }
        }
        println!("hand gradient vs AD: worst difference {worst:.2e} of the largest component");
    }
}
