//! Fitting the built-in ephemeris to an orbital representation: the initial
//! osculating elements at J2000 of Janus and Epimetheus are adjusted so that the integrated
//! osculating elements (a, λ, z, ζ of section 2 of the paper) follow the given quasi-periodic
//! representation, away from the orbital swaps (±`swap_exclusion_years` around each, where
//! truncated series suffer from Gibbs oscillations). The span is widened step by step
//! (continuation), each stage starting from the previous solution, because the horseshoe
//! period depends strongly on the initial semi-major axes and a century-long comparison is far
//! from linear in them.
//!
//! The fit is element-wise least squares (see `fit_to_representation`): the initial z of both
//! bodies is fitted to the z series, ζ to the ζ series, and a, λ to the a and λ series, the
//! three sets of normal equations being solved together by a damped Newton iteration.
//!
//! Residuals are in km: a, a₀·Δλ, a₀·Δz, 2a₀·Δζ (position-like scales).

use super::nbody::{body_state, NbodyError, SaturnSystemModel};
use super::representation::{BodyRepresentation, OrbitalRepresentation};
use super::{integrate_ephemeris, EphemerisConfig, EphemerisError, STATE_COMPONENTS};
use crate::elements::{cartesian_to_elements, ElementsError, OsculatingElements};
use crate::numerics::roots::sign_change_midpoint;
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
    /// Iterations per stage at most.
    pub max_iterations_per_stage: usize,
    /// A stage before the last ends when an iteration moves every parameter by less than this
    /// many of its 1σ (the next stage starts from there anyway).
    pub stage_step_sigma_stop: f64,
    /// The last stage ends when an iteration moves every parameter by less than this many of
    /// its 1σ, so that the committed state sits on the solution to well within its stated
    /// uncertainty. It must stay above the noise floor of the iteration: the integration is not
    /// a smooth function of the initial state at the level of its own error (see
    /// `EphemerisConfig`; the number of implicit sweeps per step changes with the state), so on
    /// a long stage the steps stop shrinking at some fraction of 1σ (the progress lines of
    /// `ephemeris --fit` print each step in units of σ: the floor of a run is read there).
    pub final_step_sigma_stop: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            stage_half_spans_years: vec![1.5, 4.0, 10.0, 25.0, 50.0],
            sample_step_days: 2.5,
            swap_exclusion_years: 0.5,
            steps_per_sample: 120,
            max_iterations_per_stage: 12,
            stage_step_sigma_stop: 1.0,
            final_step_sigma_stop: 0.3,
        }
    }
}

/// Errors of the fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("ephemeris: {0}")]
    Ephemeris(#[from] EphemerisError),
    /// The Cartesian state of the initial elements.
    #[error("elements: {0}")]
    State(#[source] NbodyError),
    /// The osculating elements of an integrated state.
    #[error("elements: {0}")]
    Elements(#[source] ElementsError),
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
        OsculatingElements {
            semi_major_axis_km: e[0],
            mean_longitude_rad: wrap_pi(e[1]),
            k: e[2],
            h: e[3],
            q: e[4],
            p: e[5],
        }
    }
    /// Saturn-centred cartesian state (12 components) for the model's μ of each body.
    pub fn state(&self, model: &SaturnSystemModel) -> Result<[f64; STATE_COMPONENTS], FitError> {
        model
            .state_from_elements(&Self::elements(&self.janus), &Self::elements(&self.epimetheus))
            .map_err(FitError::State)
    }
    /// The representation read off at J2000 (the starting guess of the fit).
    pub fn read_off(rep: &OrbitalRepresentation) -> Self {
        let at = |b: &BodyRepresentation| {
            let z = b.eccentricity_vector.evaluate(0.0);
            let zeta = b.inclination_vector.evaluate(0.0);
            [
                b.semi_major_axis_km.evaluate_real(0.0),
                wrap_pi(b.mean_longitude_rad.evaluate_real(0.0)),
                z.re,
                z.im,
                zeta.re,
                zeta.im,
            ]
        };
        InitialElements {
            janus: at(&rep.janus),
            epimetheus: at(&rep.epimetheus),
        }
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

/// What `fit_to_representation` reports after each iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationProgress {
    /// Index of the stage in `FitOptions::stage_half_spans_years`.
    pub stage: usize,
    pub iteration: usize,
    /// rms of all residuals after the iteration (km).
    pub rms_km: f64,
    /// Largest |step| of the iteration in units of its parameter's 1σ (infinite when no
    /// step was accepted).
    pub largest_step_sigma: f64,
}

impl std::fmt::Display for IterationProgress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "stage {} iteration {}: rms {:.4} km, largest step {:.3}σ",
            self.stage, self.iteration, self.rms_km, self.largest_step_sigma
        )
    }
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
    /// Formal 1σ of each fitted parameter: from its own block's normal matrix at the last
    /// iteration, scaled by the variance of that block's residuals, the other blocks held fixed
    /// (white-noise statistics: the residuals are mostly the truncation error of the published
    /// series, so the true uncertainty is larger).
    pub sigma: [f64; FIT_PARAMETERS],
    pub stages: Vec<StageSummary>,
    /// rms of each residual family at the end (km): a, a₀Δλ, a₀Δz, 2a₀Δζ.
    pub final_rms_by_family_km: [f64; 4],
    pub elapsed_s: f64,
    /// Whether the model fitted had the perturber rings (`[ephemeris_model] perturber_rings`);
    /// fits written before the switch existed had not.
    #[serde(default)]
    pub perturber_rings: bool,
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
            swaps.push(sign_change_midpoint(t, next_t, prev, 40, diff));
        }
        prev = next;
        t = next_t;
    }
    swaps
}

fn rep_elements(b: &BodyRepresentation, t_years: f64) -> [f64; 6] {
    let z = b.eccentricity_vector.evaluate(t_years);
    let zeta = b.inclination_vector.evaluate(t_years);
    [
        b.semi_major_axis_km.evaluate_real(t_years),
        b.mean_longitude_rad.evaluate_real(t_years),
        z.re,
        z.im,
        zeta.re,
        zeta.im,
    ]
}

struct Stage {
    config: EphemerisConfig,
    targets: Vec<Target>,
}

fn build_stage(
    rep: &OrbitalRepresentation,
    half_span_years: f64,
    options: &FitOptions,
) -> Result<Stage, FitError> {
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
        if swaps
            .iter()
            .any(|s| (s - t_years).abs() < options.swap_exclusion_years)
        {
            continue;
        }
        targets.push(Target {
            index: i,
            elements: [
                rep_elements(&rep.janus, t_years),
                rep_elements(&rep.epimetheus, t_years),
            ],
        });
    }
    if targets.is_empty() {
        return Err(FitError::NoSamples { half_span_years });
    }
    Ok(Stage { config, targets })
}

/// Residuals (km) of the integration from `x` against the stage's targets.
fn residuals(
    model: &SaturnSystemModel,
    x: &[f64],
    stage: &Stage,
    scale_km: f64,
) -> Result<Vec<f64>, FitError> {
    let state = InitialElements::from_vector(x).state(model)?;
    let (ephemeris, _) = integrate_ephemeris(model, &state, 0.0, &stage.config)?;
    let mut out = Vec::with_capacity(stage.targets.len() * 12);
    for target in &stage.targets {
        for (bi, body) in Body::BOTH.into_iter().enumerate() {
            let s = ephemeris
                .state(target.index)
                .expect("target indices are on the grid");
            let el = cartesian_to_elements(&body_state(s, body), model.two_body_mu_km3_s2(body))
                .map_err(FitError::Elements)?;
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

/// Continues a fit: runs its last stage again from its fitted state (until the steps fall
/// below `options.final_step_sigma_stop` σ) and returns the fit with that stage appended; the
/// starting guess and the earlier stages are kept, so a rerun from the starting guess can
/// still be compared with it.
pub fn refine_fit(
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    fit: &FitResult,
    options: &FitOptions,
    progress: impl FnMut(&IterationProgress),
) -> Result<FitResult, FitError> {
    let last = fit.stages.last().ok_or(FitError::BadOption {
        name: "stages",
        reason: "the fit to refine has no stage".into(),
    })?;
    let stage_options = FitOptions {
        stage_half_spans_years: vec![last.half_span_years],
        ..options.clone()
    };
    let refined = fit_to_representation(model, rep, fit.fitted, &stage_options, progress)?;
    let mut stages = fit.stages.clone();
    stages.extend(refined.stages);
    Ok(FitResult {
        initial_guess: fit.initial_guess,
        stages,
        elapsed_s: fit.elapsed_s + refined.elapsed_s,
        ..refined
    })
}

/// Finite-difference steps of the parameters (a in km, the rest dimensionless).
///
/// The integration is not a perfectly smooth function of its initial state at the mm level
/// (the number of implicit sweeps per step changes with the state), so the steps must move the
/// residuals far above that. A forward difference then carries that noise divided by the step:
/// a column error that falls as 1/step as the step grows is noise, one that grows with it is
/// curvature, and the steps sit where the first has become small and the second has not yet
/// grown. A noisy Jacobian makes the damped Newton iteration wander on a rough cost valley and
/// two fits of nearly the same model stop at different points.
const FD_STEPS: [f64; 6] = [1e-4, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6];

/// The three blocks of the element-wise fit: which residual families (0 a, 1 λ, 2 z, 3 ζ)
/// fix which parameters (indices into the 12-vector (a, λ, k, h, q, p) of Janus then
/// Epimetheus).
const ELEMENT_BLOCKS: [ElementBlock; 3] = [
    ElementBlock {
        families: &[2],
        parameters: [2, 3, 8, 9],
    },
    ElementBlock {
        families: &[3],
        parameters: [4, 5, 10, 11],
    },
    ElementBlock {
        families: &[0, 1],
        parameters: [0, 1, 6, 7],
    },
];

/// One block of the element-wise fit.
struct ElementBlock {
    families: &'static [usize],
    parameters: [usize; 4],
}

/// Residual family of residual row `i` (rows are [a, λ, k, h, q, p] per body per epoch):
/// 0 a, 1 λ, 2 z, 3 ζ.
fn residual_family(i: usize) -> usize {
    match i % 6 {
        0 => 0,
        1 => 1,
        2 | 3 => 2,
        _ => 3,
    }
}

impl ElementBlock {
    fn rows(&self, residual_count: usize) -> Vec<usize> {
        (0..residual_count)
            .filter(|&i| self.families.contains(&residual_family(i)))
            .collect()
    }
}

/// Jacobian of the residuals (m × 12) by forward differences at `FD_STEPS` (the steps keep the
/// truncation error far below the residuals; each column costs one integration). The columns
/// are computed in parallel on the available cores; each is independent, so the result does
/// not depend on the number of threads.
fn jacobian(
    model: &SaturnSystemModel,
    x: &[f64],
    r: &[f64],
    stage: &Stage,
    scale_km: f64,
) -> Result<DMatrix<f64>, FitError> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(FIT_PARAMETERS);
    let column = |j: usize| -> Result<Vec<f64>, FitError> {
        let h = FD_STEPS[j % 6];
        let mut xp = x.to_vec();
        xp[j] += h;
        let rp = residuals(model, &xp, stage, scale_km)?;
        Ok(rp.iter().zip(r).map(|(p, q)| (p - q) / h).collect())
    };
    let mut jac = DMatrix::<f64>::zeros(r.len(), FIT_PARAMETERS);
    let columns: Vec<(usize, Result<Vec<f64>, FitError>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                let column = &column;
                scope.spawn(move || {
                    (w..FIT_PARAMETERS)
                        .step_by(threads)
                        .map(|j| (j, column(j)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|worker| worker.join().expect("a Jacobian worker panicked"))
            .collect()
    });
    for (j, c) in columns {
        for (i, v) in c?.into_iter().enumerate() {
            jac[(i, j)] = v;
        }
    }
    Ok(jac)
}

/// The element-wise normal equations at one state: for each block g, its rows' Jacobian
/// columns A_g (own parameters) and the full Jacobian J, so that the equations
/// A_gᵀ r_g(x) = 0 of all blocks, linearised, read M d = −b with M_g = A_gᵀ J_g and
/// b_g = A_gᵀ r_g.
struct ElementWiseSystem {
    /// Rows of each block.
    rows: [Vec<usize>; 3],
    /// Jacobian (all rows, all 12 parameters) at the state.
    jacobian: DMatrix<f64>,
    /// (A_gᵀA_g)⁻¹ of each block.
    inverse_normal: [DMatrix<f64>; 3],
    /// 1σ of each parameter: block diagonal of (A_gᵀA_g)⁻¹ scaled by the block's residual
    /// variance.
    sigma: [f64; FIT_PARAMETERS],
}

impl ElementWiseSystem {
    /// The system at residuals `r`; `None` if a block's own normal matrix is singular (its
    /// residuals do not depend on its parameters).
    fn new(jacobian: DMatrix<f64>, r: &[f64]) -> Option<Self> {
        let rows = ELEMENT_BLOCKS.map(|b| b.rows(r.len()));
        let mut sigma = [f64::NAN; FIT_PARAMETERS];
        let mut inverse_normal = Vec::with_capacity(3);
        for (g, block) in ELEMENT_BLOCKS.iter().enumerate() {
            let a = Self::own_columns(&jacobian, &rows[g], block);
            let inverse = (a.transpose() * &a).try_inverse()?;
            let dof = (rows[g].len() as f64 - 4.0).max(1.0);
            let variance = rows[g].iter().map(|&i| r[i] * r[i]).sum::<f64>() / dof;
            for (k, &j) in block.parameters.iter().enumerate() {
                sigma[j] = (inverse[(k, k)] * variance).sqrt();
            }
            inverse_normal.push(inverse);
        }
        let inverse_normal = inverse_normal.try_into().expect("one inverse per block");
        Some(ElementWiseSystem {
            rows,
            jacobian,
            inverse_normal,
            sigma,
        })
    }

    fn own_columns(jacobian: &DMatrix<f64>, rows: &[usize], block: &ElementBlock) -> DMatrix<f64> {
        DMatrix::from_fn(rows.len(), 4, |i, k| jacobian[(rows[i], block.parameters[k])])
    }

    /// b_g = A_gᵀ r_g of every block, as a 12-vector in parameter order.
    fn projected_residuals(&self, r: &[f64]) -> DVector<f64> {
        let mut b = DVector::<f64>::zeros(FIT_PARAMETERS);
        for (g, block) in ELEMENT_BLOCKS.iter().enumerate() {
            for &j in &block.parameters {
                b[j] = self.rows[g].iter().map(|&i| self.jacobian[(i, j)] * r[i]).sum();
            }
        }
        b
    }

    /// Merit of residuals `r`: the squared length, in units of each parameter's 1σ, of the
    /// step each block alone would still take, −(A_gᵀA_g)⁻¹A_gᵀ r_g (with this system's
    /// Jacobian). Zero at the fixed point.
    fn merit(&self, r: &[f64]) -> f64 {
        let b = self.projected_residuals(r);
        let mut total = 0.0;
        for (g, block) in ELEMENT_BLOCKS.iter().enumerate() {
            let bg = DVector::from_fn(4, |k, _| b[block.parameters[k]]);
            let step = &self.inverse_normal[g] * bg;
            total += block
                .parameters
                .iter()
                .enumerate()
                .map(|(k, &j)| (step[k] / self.sigma[j]).powi(2))
                .sum::<f64>();
        }
        total
    }

    /// M = [A_gᵀ J_g] stacked in parameter order.
    fn coupled_matrix(&self) -> DMatrix<f64> {
        let mut m = DMatrix::<f64>::zeros(FIT_PARAMETERS, FIT_PARAMETERS);
        for (g, block) in ELEMENT_BLOCKS.iter().enumerate() {
            for &j in &block.parameters {
                for l in 0..FIT_PARAMETERS {
                    m[(j, l)] = self.rows[g]
                        .iter()
                        .map(|&i| self.jacobian[(i, j)] * self.jacobian[(i, l)])
                        .sum();
                }
            }
        }
        m
    }
}

/// Outcome of one iteration of the element-wise fit.
struct Iteration {
    accepted: bool,
    /// Largest |step| in units of the parameter's 1σ (infinite when no step was accepted).
    step_in_sigma: f64,
    sigma: [f64; FIT_PARAMETERS],
}

/// One damped Newton iteration on the element-wise equations: (M + μ diag M) d = −b, the
/// trial accepted when it lowers the merit (`ElementWiseSystem::merit`). Updates `x`, `r`
/// and the damping `mu` in place; a block whose own normal matrix is singular is the error
/// `FitError::Singular` at (`stage_index`, `iteration_index`).
fn element_wise_iteration(
    model: &SaturnSystemModel,
    x: &mut Vec<f64>,
    r: &mut Vec<f64>,
    mu: &mut f64,
    stage: &Stage,
    scale_km: f64,
    (stage_index, iteration_index): (usize, usize),
) -> Result<Iteration, FitError> {
    let system =
        ElementWiseSystem::new(jacobian(model, x, r, stage, scale_km)?, r).ok_or(FitError::Singular {
            stage: stage_index,
            iteration: iteration_index,
        })?;
    let m = system.coupled_matrix();
    let b = system.projected_residuals(r);
    let current = system.merit(r);
    for _ in 0..10 {
        let mut a = m.clone();
        for d in 0..FIT_PARAMETERS {
            a[(d, d)] *= 1.0 + *mu;
        }
        let Some(step) = a.lu().solve(&(-&b)) else {
            *mu *= 10.0;
            continue;
        };
        let trial: Vec<f64> = x.iter().zip(step.iter()).map(|(p, d)| p + d).collect();
        match residuals(model, &trial, stage, scale_km) {
            Ok(rt) if system.merit(&rt) < current => {
                let step_in_sigma = step
                    .iter()
                    .zip(&system.sigma)
                    .map(|(d, sg)| (d / sg).abs())
                    .fold(0.0, f64::max);
                *x = trial;
                *r = rt;
                *mu = (*mu / 3.0).max(1e-9);
                return Ok(Iteration {
                    accepted: true,
                    step_in_sigma,
                    sigma: system.sigma,
                });
            }
            _ => *mu *= 10.0,
        }
    }
    Ok(Iteration {
        accepted: false,
        step_in_sigma: f64::INFINITY,
        sigma: system.sigma,
    })
}

/// rms of each residual family (km): a, a₀Δλ, a₀Δz, 2a₀Δζ.
fn family_rms(r: &[f64]) -> [f64; 4] {
    let mut family = [0.0f64; 4];
    let mut counts = [0usize; 4];
    for (i, v) in r.iter().enumerate() {
        family[residual_family(i)] += v * v;
        counts[residual_family(i)] += 1;
    }
    for f in 0..4 {
        family[f] = (family[f] / counts[f].max(1) as f64).sqrt();
    }
    family
}

/// Fits the initial elements, element by element: the initial z of both bodies to the z
/// series, the initial ζ to the ζ series, and the initial a and λ to the a and λ series. The
/// solution is where each block's residuals are orthogonal to its own Jacobian columns,
/// A_gᵀ r_g = 0; the three sets of equations are coupled (the mean motion, hence λ, depends on
/// e and I; the apse and node rates on a) and are solved together by a damped Newton
/// iteration (`element_wise_iteration`). A plain Gauss–Seidel sweep over the blocks converges
/// to the same point but slowly, its steps shrinking by a factor not far below one per sweep.
///
/// Why not one least-squares cost over all residuals: the λ residuals are dominated by the
/// truncation of the published λ series near the swaps, and through the weak dependence of the
/// mean motion on e and I they pull those elements: one joint Gauss–Newton step from the
/// committed state lowers the λ rms by a small fraction while moving e and I by percents,
/// whereas the element-wise equations hold there (their step is zero to the iteration's
/// tolerance).
///
/// `progress` is called after each iteration.
pub fn fit_to_representation(
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    start: InitialElements,
    options: &FitOptions,
    mut progress: impl FnMut(&IterationProgress),
) -> Result<FitResult, FitError> {
    if options.stage_half_spans_years.is_empty() {
        return Err(FitError::BadOption {
            name: "stage_half_spans_years",
            reason: "needs at least one stage".into(),
        });
    }
    let clock = std::time::Instant::now();
    let scale_km = 0.5 * (start.janus[0] + start.epimetheus[0]);
    let mut x = start.to_vector().to_vec();
    let mut stages = vec![];
    let mut sigma = [f64::NAN; FIT_PARAMETERS];
    let mut r = vec![];
    for (si, &half) in options.stage_half_spans_years.iter().enumerate() {
        let stage = build_stage(rep, half, options)?;
        r = residuals(model, &x, &stage, scale_km)?;
        let rms_start = rms(&r);
        let mut current = rms_start;
        let mut mu = 1e-3;
        let mut iterations = 0;
        let step_stop = if si + 1 == options.stage_half_spans_years.len() {
            options.final_step_sigma_stop
        } else {
            options.stage_step_sigma_stop
        };
        for it in 0..options.max_iterations_per_stage {
            iterations = it + 1;
            let iteration =
                element_wise_iteration(model, &mut x, &mut r, &mut mu, &stage, scale_km, (si, it))?;
            sigma = iteration.sigma;
            current = rms(&r);
            progress(&IterationProgress {
                stage: si,
                iteration: it,
                rms_km: current,
                largest_step_sigma: iteration.step_in_sigma,
            });
            if !iteration.accepted || iteration.step_in_sigma < step_stop {
                break;
            }
        }
        stages.push(StageSummary {
            half_span_years: half,
            compared_epochs: stage.targets.len(),
            iterations,
            rms_start_km: rms_start,
            rms_end_km: current,
        });
    }
    Ok(FitResult {
        initial_guess: start,
        fitted: InitialElements::from_vector(&x),
        sigma,
        stages,
        final_rms_by_family_km: family_rms(&r),
        elapsed_s: clock.elapsed().as_secs_f64(),
        perturber_rings: model.rings.is_some(),
    })
}
