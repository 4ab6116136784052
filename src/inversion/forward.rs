//! The forward models the inversion inverts: (B − A)/C (and the nuisance inputs) → the amplitude
//! of the physical libration γ at the orbital period.
//!
//! - **Full model** ([`full_model_gamma`]): the run of one sample of the full-model uncertainty
//!   study ([`crate::paper::monte_carlo`]): `equ:Htotal` integrated by ABM10 along the
//!   spline of the ephemeris, with the damped initial conditions of section 3, then |γ| as the
//!   mean over the two plateaus of `tab:forlongi` of the main short-period line. Only γ is
//!   measured (no ψ, no excited run for T_u), and the ABM step is a multiple of the default
//!   1/96 d ([`StepMultiple`]): the step is chosen by a measured convergence of γ (the test
//!   `the_inversion_step_converges_gamma_to_1e_4` prints the table of step against γ).
//! - **Linear theory** ([`linear_gamma_deg`]): `equ:libfor` with `equ:omegu`,
//!   γ = 2e/(1 − 1/(3 (B − A)/C)), and its closed-form inverse [`linear_b_minus_a_over_c`].
//!
//! The moments follow (B − A)/C and (C − A)/C exactly as the uncertainty study builds them
//! ([`moments_at`]): Janus A = C (1 − k), B = A + C (B − A)/C; Epimetheus B and C of `tab:param`
//! kept, A = B − C (B − A)/C. The nuisance input of Janus is (C − A)/C from semi-axes drawn in
//! their `tab:observ` bars through `equ:cma` ([`draw_nuisance`]); Epimetheus has none (the paper
//! declines `equ:cma` for it and the study keeps its B and C).

use crate::analytic::error_propagation::c_minus_a_over_c_ellipsoid;
use crate::paper::full_model_run::FullModelRunError;
use crate::paper::monte_carlo::{draw, set_moment_ratios, StudyContext, MAX_LIBRATION_DEG};
use crate::paper::rotation::{span_libration, SPANS_BETWEEN_SWAPS_YEARS};
use crate::params::{Body, Parameters};
use crate::rotation::equilibrium::{naive_start, Damping, EquilibriumTarget};
use crate::rotation::hamiltonian::RotationModel;
use crate::rotation::orbit_input::OrbitInput;
use crate::rotation::outputs::{output_series, PolarMotionScale};
use crate::rotation::runs::{RotationRun, RunSettings, DEFAULT_STEP_DAYS};
use crate::units::{DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use rand_chacha::rand_core::RngCore;
use serde::{Deserialize, Serialize};

/// The kept output interval of the runs, in default steps (12 × 15 min = 3 h, as section 3).
pub const OUTPUT_EVERY_DEFAULT_STEPS: u64 = 12;

/// The ABM step as a multiple m of [`DEFAULT_STEP_DAYS`]; m divides
/// [`OUTPUT_EVERY_DEFAULT_STEPS`] so that the 3-hour outputs stay on the same times.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct StepMultiple(pub u64);

impl StepMultiple {
    /// The multiples that keep the 3-hour outputs: 15, 30, 45, 60, 90 and 180 min.
    pub const CANDIDATES: [StepMultiple; 6] = [
        StepMultiple(1),
        StepMultiple(2),
        StepMultiple(3),
        StepMultiple(4),
        StepMultiple(6),
        StepMultiple(12),
    ];

    /// The step in days.
    pub fn step_days(self) -> f64 {
        DEFAULT_STEP_DAYS * self.0 as f64
    }

    /// Steps between kept outputs.
    pub fn output_every_steps(self) -> u64 {
        OUTPUT_EVERY_DEFAULT_STEPS / self.0
    }
}

/// The step of the inversion's forward runs of `body`: the longest of
/// [`StepMultiple::CANDIDATES`] at which |γ| stays within 1e-4 (relative) of its value at the
/// default step at two values of (B − A)/C of the body, as measured by
/// `tests/inversion_step.rs`, which runs every candidate step, prints the table of the
/// differences and failures and checks this choice. A step too long for a body fails in the
/// damped pass (the Andoyer R leaves [0, 2], or P turns negative) rather than drifting: Janus
/// holds at 30 min, Epimetheus keeps the default 15 min.
pub fn inversion_step(body: Body) -> StepMultiple {
    match body {
        Body::Janus => StepMultiple(2),
        Body::Epimetheus => StepMultiple(1),
    }
}

/// Relative convergence of |γ| required of the step.
pub const STEP_CONVERGENCE_RELATIVE: f64 = 1e-4;

/// What one forward run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum ForwardOutcome {
    /// A libration about synchronism: |γ| (deg), the mean of the two plateaus, and each.
    Librating {
        abs_gamma_deg: f64,
        plateaus_deg: [f64; 2],
    },
    /// The run failed (diverged, non-finite, |γ| > 90°, invalid moments): the reason.
    Failed { reason: String },
}

impl ForwardOutcome {
    /// |γ| (deg) of a librating run.
    pub fn abs_gamma_deg(&self) -> Option<f64> {
        match self {
            ForwardOutcome::Librating { abs_gamma_deg, .. } => Some(*abs_gamma_deg),
            ForwardOutcome::Failed { .. } => None,
        }
    }
}

/// The parameter set with (B − A)/C = `x` and (C − A)/C = `k` (Janus; ignored for Epimetheus,
/// whose (C − A)/C follows x), J2 and C22 from the moments, validated like
/// `data/parameters.toml`. The hypothesis replaces the shape model's (B − A)/C of `tab:observ`
/// in the varied set (same bars): the inversion asks what the libration says, so the check that
/// the moments agree with the shape within 3σ must not refuse a node of the broad prior.
pub fn moments_at(params: &Parameters, body: Body, x: f64, k: f64) -> Result<Parameters, String> {
    let mut varied = params.clone();
    match body {
        Body::Janus => varied.observations.janus.b_minus_a_over_c.value = x,
        Body::Epimetheus => varied.observations.epimetheus.b_minus_a_over_c.value = x,
    }
    set_moment_ratios(varied.satellite_mut(body), body, x, k);
    varied
        .validate(&format!("inversion run of {}", body.name()))
        .map_err(|e| format!("parameters invalid: {e}"))?;
    Ok(varied)
}

/// (C − A)/C of `body` at its `tab:param` moments.
pub fn nominal_c_minus_a_over_c(params: &Parameters, body: Body) -> f64 {
    params.satellite(body).c_minus_a_over_c()
}

/// One draw of the nuisance input (C − A)/C: for Janus, semi-axes drawn in their `tab:observ`
/// bars like the study (split normal, redrawn until a ≥ b ≥ c) through `equ:cma`, shifted to the
/// `tab:param` value; for Epimetheus the `tab:param` value (nothing is drawn).
pub fn draw_nuisance(params: &Parameters, body: Body, rng: &mut impl RngCore) -> f64 {
    let base = nominal_c_minus_a_over_c(params, body);
    if body == Body::Epimetheus {
        return base;
    }
    let obs = params.observed(body);
    let sampling = crate::paper::monte_carlo::Sampling::SplitNormal;
    for _ in 0..1000 {
        let abc = [
            draw(&obs.a_km, sampling, rng),
            draw(&obs.b_km, sampling, rng),
            draw(&obs.c_km, sampling, rng),
        ];
        if abc[0] >= abc[1] && abc[1] >= abc[2] {
            let central = c_minus_a_over_c_ellipsoid(obs.a_km.value, obs.b_km.value, obs.c_km.value);
            let drawn = c_minus_a_over_c_ellipsoid(abc[0], abc[1], abc[2]);
            if let (Ok(c0), Ok(c1)) = (central, drawn) {
                return base + (c1 - c0);
            }
        }
    }
    base
}

/// Days from J2000 of a decimal year.
fn year_to_days(year: f64) -> f64 {
    (year - 2000.0) * DAYS_PER_JULIAN_YEAR
}

/// The full-model |γ| at (B − A)/C = `x`, (C − A)/C = `k`, with the study's plan of `ctx`
/// (damping, final span) and the ABM step `step`. Never panics: a failure is the outcome.
pub fn full_model_gamma<O: OrbitInput + Clone>(
    ctx: &StudyContext<O>,
    x: f64,
    k: f64,
    step: StepMultiple,
) -> ForwardOutcome {
    match moments_at(&ctx.params, ctx.body, x, k) {
        Err(reason) => ForwardOutcome::Failed { reason },
        Ok(varied) => match run_gamma(ctx, &varied, step) {
            Ok(outcome) => outcome,
            Err(e) => ForwardOutcome::Failed {
                reason: crate::error_chain::cause_line(&e),
            },
        },
    }
}

fn run_gamma<O: OrbitInput + Clone>(
    ctx: &StudyContext<O>,
    varied: &Parameters,
    step: StepMultiple,
) -> Result<ForwardOutcome, FullModelRunError> {
    let o = &ctx.orbit_inputs;
    let per_day = |w: f64| w / DAYS_PER_JULIAN_YEAR;
    let n = per_day(o.mean_motion_rad_per_year);
    let start = year_to_days(ctx.plan.final_span_years.0);
    let end = year_to_days(ctx.plan.final_span_years.1);
    let model = RotationModel::from_parameters(varied, ctx.body, n)?;
    let target =
        EquilibriumTarget::cassini_state_1(&model, n, per_day(o.node_rate_rad_per_year), o.inclination_rad)?;
    let naive = naive_start(&ctx.orbit, start, &target)?;
    let damping = Damping::new(ctx.plan.damping_rate_per_day, target)?;
    let settings = |end_days: f64| RunSettings {
        step_days: step.step_days(),
        output_every_steps: step.output_every_steps(),
        ..RunSettings::new(start, end_days)
    };
    let mut damping_run =
        RotationRun::new(model, ctx.orbit.clone(), settings(start + ctx.plan.damping_days))?;
    let initial = damping_run.damped_initial_conditions(naive, damping, |_| {})?;
    let mut run = RotationRun::new(model, ctx.orbit.clone(), settings(end))?;
    let final_pass = run.forward(initial, |_| {})?;
    let polar = PolarMotionScale::from_satellite(varied.satellite(ctx.body))?;
    let outputs = output_series(&final_pass.times_days, &final_pass.states, &ctx.orbit, &polar)?;
    let mut plateaus_deg = [0.0; 2];
    for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
        match span_libration(ctx.body, &outputs, span) {
            Ok(l) => plateaus_deg[s] = l.amplitude_deg,
            Err(e) => {
                return Ok(ForwardOutcome::Failed {
                    reason: crate::error_chain::cause_line(&e),
                })
            }
        }
    }
    let abs_gamma_deg = 0.5 * (plateaus_deg[0] + plateaus_deg[1]);
    if !(abs_gamma_deg.is_finite() && abs_gamma_deg <= MAX_LIBRATION_DEG) {
        return Ok(ForwardOutcome::Failed {
            reason: format!(
                "left synchronous rotation: |γ| = {abs_gamma_deg:.1}° on the plateaus (above {MAX_LIBRATION_DEG}°)"
            ),
        });
    }
    Ok(ForwardOutcome::Librating {
        abs_gamma_deg,
        plateaus_deg,
    })
}

/// Signed γ (deg) of `equ:libfor` with ω_u of `equ:omegu`: 2e/(1 − 1/(3x)), for 0 < x ≠ 1/3.
pub fn linear_gamma_deg(eccentricity: f64, x: f64) -> f64 {
    2.0 * eccentricity / (1.0 - 1.0 / (3.0 * x)) * DEG_PER_RAD
}

/// The closed-form inverse of [`linear_gamma_deg`]: x = 1/(3 (1 − 2e/γ)); `None` where γ has no
/// preimage below the resonance (γ ≥ 0, the in-phase side, or γ beyond −∞..0).
pub fn linear_b_minus_a_over_c(eccentricity: f64, gamma_deg: f64) -> Option<f64> {
    let g = gamma_deg / DEG_PER_RAD;
    (g < 0.0).then(|| 1.0 / (3.0 * (1.0 - 2.0 * eccentricity / g)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_form_inverse_inverts_equ_libfor() {
        for x in [0.05, 0.1, 0.2, 0.29, 0.33] {
            let g = linear_gamma_deg(0.0098, x);
            assert!(g < 0.0);
            let back = linear_b_minus_a_over_c(0.0098, g).unwrap();
            assert!((back - x).abs() < 1e-14 * x.max(1.0), "{x} {back}");
        }
        assert_eq!(linear_b_minus_a_over_c(0.0098, 0.5), None);
    }

    #[test]
    fn step_multiples_keep_the_three_hour_outputs() {
        for m in StepMultiple::CANDIDATES {
            assert_eq!(m.output_every_steps() * m.0, OUTPUT_EVERY_DEFAULT_STEPS);
        }
        for body in Body::BOTH {
            assert!(StepMultiple::CANDIDATES.contains(&inversion_step(body)));
        }
    }

    #[test]
    fn moments_follow_the_study_construction() {
        let p = Parameters::paper_default().unwrap();
        let e = moments_at(&p, Body::Epimetheus, 0.29, 0.0).unwrap();
        let s = e.satellite(Body::Epimetheus);
        assert!(((s.b_over_mr2 - s.a_over_mr2) / s.c_over_mr2 - 0.29).abs() < 1e-14);
        let k = nominal_c_minus_a_over_c(&p, Body::Janus);
        let j = moments_at(&p, Body::Janus, 0.1, k).unwrap();
        let s = j.satellite(Body::Janus);
        assert!(((s.b_over_mr2 - s.a_over_mr2) / s.c_over_mr2 - 0.1).abs() < 1e-14);
        assert!((s.c_minus_a_over_c() - k).abs() < 1e-14);
    }
}
