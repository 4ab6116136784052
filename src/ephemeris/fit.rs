//! Fitting the built-in ephemeris to an orbital representation (issue 3 §1): the initial
//! osculating elements at J2000 of Janus and Epimetheus are adjusted by Levenberg–Marquardt
//! least squares so that the integrated osculating elements (a, λ, z, ζ of section 2 of the
//! paper) follow the given quasi-periodic representation, away from the orbital swaps
//! (±`swap_exclusion_years` around each, where truncated series suffer from Gibbs
//! oscillations). The span is widened step by step (continuation), each stage starting from
//! the previous solution, because the horseshoe period depends strongly on the initial
//! semi-major axes and a century-long comparison is far from linear in them.
//!
//! Residuals are in km: a, a₀·Δλ, a₀·Δz, 2a₀·Δζ (position-like scales).

use super::nbody::{body_state, SaturnSystemModel};
use super::representation::{BodyRepresentation, OrbitalRepresentation};
use super::{integrate_ephemeris, EphemerisConfig, EphemerisError, STATE_COMPONENTS};
use crate::elements::{cartesian_to_elements, OsculatingElements};
use crate::params::Body;
use crate::units::{wrap_pi, DAYS_PER_JULIAN_YEAR};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Number of fitted parameters: (a, λ, k, h, q, p) of both bodies.
pub const FIT_PARAMETERS: usize = 12;

/// Settings of the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitOptions {
    /// Half-spans (years around J2000) of the successive stages.
    pub stage_half_spans_years: Vec<f64>,
    /// Spacing of the compared epochs (days).
    pub sample_step_days: f64,
    /// Epochs closer than this to a swap of the representation are not compared (years).
    pub swap_exclusion_years: f64,
    /// Integration steps per sample interval (integration step = sample step / this; the
    /// default 30 min step moves positions by about 11 m in 50 y, far below the residuals).
    pub steps_per_sample: u32,
    /// Levenberg–Marquardt iterations per stage at most.
    pub max_iterations_per_stage: usize,
    /// A stage ends when the rms improves by less than this fraction.
    pub relative_improvement_stop: f64,
    /// The last stage also goes on (up to `max_iterations_per_stage`) until an iteration moves
    /// every parameter by less than this many of its 1σ, so that the committed state sits on
    /// the minimum to well within its stated uncertainty (the rms criterion alone stops up to
    /// several σ away along weakly constrained directions such as λ of Epimetheus).
    #[serde(default = "default_final_step_sigma_stop")]
    pub final_step_sigma_stop: f64,
}

fn default_final_step_sigma_stop() -> f64 {
    0.1
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            stage_half_spans_years: vec![1.5, 4.0, 10.0, 25.0, 50.0],
            sample_step_days: 2.5,
            swap_exclusion_years: 0.5,
            steps_per_sample: 120,
            max_iterations_per_stage: 12,
            relative_improvement_stop: 1e-3,
            final_step_sigma_stop: default_final_step_sigma_stop(),
        }
    }
}

/// Errors of the fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("ephemeris: {0}")]
    Ephemeris(#[from] EphemerisError),
    #[error("elements: {0}")]
    Elements(String),
    #[error("no epoch left to compare in the stage of half-span {half_span_years} y (all near swaps?)")]
    NoSamples { half_span_years: f64 },
    #[error("the normal equations are singular at stage {stage}, iteration {iteration}")]
    Singular { stage: usize, iteration: usize },
    #[error("invalid fit option `{name}`: {reason}")]
    BadOption { name: &'static str, reason: String },
}

/// Initial osculating elements of both bodies at J2000 (the fitted quantities).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialElements {
    pub janus: [f64; 6],
    pub epimetheus: [f64; 6],
}

impl InitialElements {
    fn to_vector(self) -> [f64; FIT_PARAMETERS] {
        let mut x = [0.0; FIT_PARAMETERS];
        x[..6].copy_from_slice(&self.janus);
        x[6..].copy_from_slice(&self.epimetheus);
        x
    }
    fn from_vector(x: &[f64]) -> Self {
        let mut janus = [0.0; 6];
        let mut epimetheus = [0.0; 6];
        janus.copy_from_slice(&x[..6]);
        epimetheus.copy_from_slice(&x[6..12]);
        InitialElements { janus, epimetheus }
    }
    fn elements(e: &[f64; 6]) -> OsculatingElements {
        OsculatingElements { semi_major_axis_km: e[0], mean_longitude_rad: wrap_pi(e[1]), k: e[2], h: e[3], q: e[4], p: e[5] }
    }
    /// Saturn-centred cartesian state (12 components) for the model's μ of each body.
    pub fn state(&self, model: &SaturnSystemModel) -> Result<[f64; STATE_COMPONENTS], FitError> {
        model
            .state_from_elements(&Self::elements(&self.janus), &Self::elements(&self.epimetheus))
            .map_err(|e| FitError::Elements(e.to_string()))
    }
    /// The representation read off at J2000 (the starting guess of the fit).
    pub fn read_off(rep: &OrbitalRepresentation) -> Self {
        let at = |b: &BodyRepresentation| {
            let z = b.eccentricity_vector.evaluate(0.0);
            let zeta = b.inclination_vector.evaluate(0.0);
            [b.semi_major_axis_km.evaluate_real(0.0), wrap_pi(b.mean_longitude_rad.evaluate_real(0.0)), z.re, z.im, zeta.re, zeta.im]
        };
        InitialElements { janus: at(&rep.janus), epimetheus: at(&rep.epimetheus) }
    }
}

/// One compared epoch: the representation's elements of both bodies.
#[derive(Debug, Clone, Copy)]
struct Target {
    /// Index in the sampled grid.
    index: usize,
    /// [a, λ, k, h, q, p] of Janus then Epimetheus.
    elements: [[f64; 6]; 2],
}

/// Summary of one stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageSummary {
    pub half_span_years: f64,
    pub compared_epochs: usize,
    pub iterations: usize,
    pub rms_start_km: f64,
    pub rms_end_km: f64,
}

/// Result of the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitResult {
    pub initial_guess: InitialElements,
    pub fitted: InitialElements,
    /// 1σ of each fitted parameter from the final normal matrix, scaled by the rms.
    pub sigma: [f64; FIT_PARAMETERS],
    pub stages: Vec<StageSummary>,
    /// rms of each residual family at the end (km): a, a₀Δλ, a₀Δz, 2a₀Δζ.
    pub final_rms_by_family_km: [f64; 4],
    pub elapsed_s: f64,
}

/// Swap epochs of a representation: sign changes of a_J − a_E, keeping only the slow
/// terms (no λ in the combination: frequencies below 100 rad/y).
pub fn representation_swaps_years(rep: &OrbitalRepresentation, half_span_years: f64) -> Vec<f64> {
    let slow = |b: &BodyRepresentation, t: f64| -> f64 {
        b.semi_major_axis_km
            .terms
            .iter()
            .filter(|term| term.frequency.abs() < 100.0)
            .map(|term| term.amplitude * (term.frequency * t + term.phase_rad).cos())
            .sum()
    };
    let diff = |t: f64| slow(&rep.janus, t) - slow(&rep.epimetheus, t);
    let step = 1.0 / 365.25;
    let mut swaps = vec![];
    let mut t = -half_span_years;
    let mut prev = diff(t);
    while t < half_span_years {
        let next_t = t + step;
        let next = diff(next_t);
        if prev.signum() != next.signum() {
            let (mut lo, mut hi) = (t, next_t);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if diff(mid).signum() == prev.signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            swaps.push(0.5 * (lo + hi));
        }
        prev = next;
        t = next_t;
    }
    swaps
}

fn rep_elements(b: &BodyRepresentation, t_years: f64) -> [f64; 6] {
    let z = b.eccentricity_vector.evaluate(t_years);
    let zeta = b.inclination_vector.evaluate(t_years);
    [b.semi_major_axis_km.evaluate_real(t_years), b.mean_longitude_rad.evaluate_real(t_years), z.re, z.im, zeta.re, zeta.im]
}

struct Stage {
    config: EphemerisConfig,
    targets: Vec<Target>,
}

fn build_stage(rep: &OrbitalRepresentation, half_span_years: f64, options: &FitOptions) -> Result<Stage, FitError> {
    let n_half = (half_span_years * DAYS_PER_JULIAN_YEAR / options.sample_step_days).round() as i64;
    let start_days = -(n_half as f64) * options.sample_step_days;
    let config = EphemerisConfig {
        start_days,
        end_days: -start_days,
        output_step_days: options.sample_step_days,
        steps_per_output: options.steps_per_sample,
    };
    let swaps = representation_swaps_years(rep, half_span_years + 1.0);
    let mut targets = vec![];
    for i in 0..=(2 * n_half) as usize {
        let t_days = start_days + i as f64 * options.sample_step_days;
        let t_years = t_days / DAYS_PER_JULIAN_YEAR;
        if swaps.iter().any(|s| (s - t_years).abs() < options.swap_exclusion_years) {
            continue;
        }
        targets.push(Target { index: i, elements: [rep_elements(&rep.janus, t_years), rep_elements(&rep.epimetheus, t_years)] });
    }
    if targets.is_empty() {
        return Err(FitError::NoSamples { half_span_years });
    }
    Ok(Stage { config, targets })
}

/// Residuals (km) of the integration from `x` against the stage's targets.
fn residuals(model: &SaturnSystemModel, x: &[f64], stage: &Stage, scale_km: f64) -> Result<Vec<f64>, FitError> {
    let state = InitialElements::from_vector(x).state(model)?;
    let (ephemeris, _) = integrate_ephemeris(model, &state, 0.0, &stage.config)?;
    let mut out = Vec::with_capacity(stage.targets.len() * 12);
    for target in &stage.targets {
        for (bi, body) in Body::BOTH.into_iter().enumerate() {
            let s = ephemeris.state(target.index).expect("target indices are on the grid");
            let el = cartesian_to_elements(&body_state(s, body), model.two_body_mu_km3_s2(body))
                .map_err(|e| FitError::Elements(e.to_string()))?;
            let t = &target.elements[bi];
            out.push(el.semi_major_axis_km - t[0]);
            out.push(scale_km * wrap_pi(el.mean_longitude_rad - t[1]));
            out.push(scale_km * (el.k - t[2]));
            out.push(scale_km * (el.h - t[3]));
            out.push(2.0 * scale_km * (el.q - t[4]));
            out.push(2.0 * scale_km * (el.p - t[5]));
        }
    }
    Ok(out)
}

fn rms(r: &[f64]) -> f64 {
    (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt()
}

/// 1σ of each parameter from a normal matrix JᵀJ and the residuals at the same point: the
/// diagonal of (JᵀJ)⁻¹ scaled by the residual variance (NaN if JᵀJ is singular).
fn parameter_sigma(normal: &DMatrix<f64>, residuals: &[f64]) -> [f64; FIT_PARAMETERS] {
    let dof = (residuals.len() as f64 - FIT_PARAMETERS as f64).max(1.0);
    let variance = residuals.iter().map(|v| v * v).sum::<f64>() / dof;
    let mut sigma = [f64::NAN; FIT_PARAMETERS];
    if let Some(inv) = normal.clone().try_inverse() {
        for (j, s) in sigma.iter_mut().enumerate() {
            *s = (inv[(j, j)] * variance).sqrt();
        }
    }
    sigma
}

/// Continues a fit: runs its last stage again from its fitted state (until the rms stops
/// improving and the steps fall below `options.final_step_sigma_stop` σ) and returns the
/// fit with that stage appended; the starting guess and the earlier stages are kept, so a
/// rerun from the starting guess can still be compared with it.
pub fn refine_fit(
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    fit: &FitResult,
    options: &FitOptions,
    progress: impl FnMut(usize, usize, f64),
) -> Result<FitResult, FitError> {
    let last = fit.stages.last().ok_or(FitError::BadOption { name: "stages", reason: "the fit to refine has no stage".into() })?;
    let stage_options = FitOptions { stage_half_spans_years: vec![last.half_span_years], ..options.clone() };
    let refined = fit_to_representation(model, rep, fit.fitted, &stage_options, progress)?;
    let mut stages = fit.stages.clone();
    stages.extend(refined.stages);
    Ok(FitResult { initial_guess: fit.initial_guess, stages, elapsed_s: fit.elapsed_s + refined.elapsed_s, ..refined })
}

/// Finite-difference steps of the parameters (a in km, the rest dimensionless).
///
/// The integration is not a perfectly smooth function of its initial state at the mm level
/// (the number of implicit sweeps per step changes with the state), so the steps must move the
/// residuals far above that. Measured on the committed state over ±50 y: Jacobian columns of λ,
/// q of Janus and p of Epimetheus taken with steps 1e-9, 1e-8, 1e-7 differ from those with 1e-6
/// by 10–42 %, 1.2–5.3 % and 0.15–0.45 %, falling as 1/step (noise, not curvature). With 1e-8
/// the fit stalled on a noisy cost valley and two runs of nearly the same model ended up to
/// 3.8σ apart in ζ.
/// The committed fit was made with 1e-8, and stays so until the refit that 1e-6 calls for
/// (issue 3: at the true minimum of this cost e of Janus moves 5.7 % off the paper); a rerun
/// with 1e-6 does not land on the committed state.
const FD_STEPS: [f64; 6] = [1e-4, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8];

/// Fits the initial elements; `progress(stage, iteration, rms_km)` is called after each
/// iteration.
pub fn fit_to_representation(
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    start: InitialElements,
    options: &FitOptions,
    mut progress: impl FnMut(usize, usize, f64),
) -> Result<FitResult, FitError> {
    if options.stage_half_spans_years.is_empty() {
        return Err(FitError::BadOption { name: "stage_half_spans_years", reason: "needs at least one stage".into() });
    }
    let clock = std::time::Instant::now();
    let scale_km = 0.5 * (start.janus[0] + start.epimetheus[0]);
    let mut x = start.to_vector().to_vec();
    let mut stages = vec![];
    let mut last_normal = DMatrix::<f64>::identity(FIT_PARAMETERS, FIT_PARAMETERS);
    let mut last_rms = f64::NAN;
    let mut last_r = vec![];
    for (si, &half) in options.stage_half_spans_years.iter().enumerate() {
        let stage = build_stage(rep, half, options)?;
        let mut r = residuals(model, &x, &stage, scale_km)?;
        let rms_start = rms(&r);
        let mut current = rms_start;
        let mut mu = 1e-3;
        let mut iterations = 0;
        for it in 0..options.max_iterations_per_stage {
            iterations = it + 1;
            // Jacobian by forward differences (the steps keep the truncation error far
            // below the residuals, and each column costs one century integration).
            let m = r.len();
            let mut jac = DMatrix::<f64>::zeros(m, FIT_PARAMETERS);
            for j in 0..FIT_PARAMETERS {
                let h = FD_STEPS[j % 6];
                let mut xp = x.clone();
                xp[j] += h;
                let rp = residuals(model, &xp, &stage, scale_km)?;
                for i in 0..m {
                    jac[(i, j)] = (rp[i] - r[i]) / h;
                }
            }
            let jt = jac.transpose();
            let normal = &jt * &jac;
            let gradient = &jt * DVector::from_vec(r.clone());
            // Levenberg–Marquardt with Marquardt's diagonal scaling.
            let mut accepted = false;
            let mut step_in_sigma = f64::INFINITY;
            let sigma_now = parameter_sigma(&normal, &r);
            for _ in 0..10 {
                let mut a = normal.clone();
                for d in 0..FIT_PARAMETERS {
                    a[(d, d)] *= 1.0 + mu;
                }
                let step = a.lu().solve(&(-&gradient)).ok_or(FitError::Singular { stage: si, iteration: it })?;
                let trial: Vec<f64> = x.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
                match residuals(model, &trial, &stage, scale_km) {
                    Ok(rt) if rms(&rt) < current => {
                        step_in_sigma = step.iter().zip(&sigma_now).map(|(d, sg)| (d / sg).abs()).fold(0.0, f64::max);
                        x = trial;
                        r = rt;
                        mu = (mu / 3.0).max(1e-9);
                        accepted = true;
                        break;
                    }
                    _ => mu *= 10.0,
                }
            }
            last_normal = normal;
            let new = rms(&r);
            progress(si, it, new);
            let improvement = (current - new) / current;
            current = new;
            let last_stage = si + 1 == options.stage_half_spans_years.len();
            let settled = !last_stage || step_in_sigma < options.final_step_sigma_stop;
            if !accepted || (improvement < options.relative_improvement_stop && settled) {
                break;
            }
        }
        stages.push(StageSummary { half_span_years: half, compared_epochs: stage.targets.len(), iterations, rms_start_km: rms_start, rms_end_km: current });
        last_rms = current;
        last_r = r;
    }
    // Parameter uncertainties from the last normal matrix, scaled by the residual variance.
    debug_assert!((rms(&last_r) - last_rms).abs() <= 1e-9 * last_rms.max(1.0));
    let sigma = parameter_sigma(&last_normal, &last_r);
    let mut family = [0.0f64; 4];
    let mut counts = [0usize; 4];
    for (i, v) in last_r.iter().enumerate() {
        let f = match i % 6 {
            0 => 0,
            1 => 1,
            2 | 3 => 2,
            _ => 3,
        };
        family[f] += v * v;
        counts[f] += 1;
    }
    for f in 0..4 {
        family[f] = (family[f] / counts[f].max(1) as f64).sqrt();
    }
    Ok(FitResult {
        initial_guess: start,
        fitted: InitialElements::from_vector(&x),
        sigma,
        stages,
        final_rms_by_family_km: family,
        elapsed_s: clock.elapsed().as_secs_f64(),
    })
}
