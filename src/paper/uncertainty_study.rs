//! Beyond the paper: the full-model uncertainty study that section 4.1 ("Uncertainties") calls
//! the rigorous way and declines as too costly. Instead of carrying the `tab:observ` error bars
//! through the closed formulas (`equ:libfor`, `equ:libtid`, `equ:cma` into `tab:uncert`), each
//! sample of the observed parameters is a run of the full rotation model (`equ:Htotal`, ABM10)
//! along the spline of the real ephemeris of section 2, analysed like section 3.
//!
//! **Sampling** ([`Sampling`]). (B − A)/C is drawn within its `tab:observ` bar. The default is a
//! split normal whose two halves have the printed half-widths as standard deviations (the bars
//! of Tiscareno et al. 2009 are 1σ), truncated at 3σ, the bound [`crate::params`] accepts
//! ([`crate::params::OBSERVATION_AGREEMENT_SIGMAS`]); the alternative is uniform within the bar.
//! The split normal is the default because it reads the bars as what they are (1σ, with tails):
//! a uniform draw would claim the value cannot lie outside 1σ. For a monotone response the
//! images of the bar's ends (the paper's interval of `tab:uncert`, through the linear formula)
//! are quantiles of the output: with σ− ≠ σ+ the lower end holds σ−/(σ− + σ+) × 31.5 % of the
//! mass below it (18.5 % for Epimetheus' −0.027/+0.019), the upper end 13.1 % above it; the
//! 16/84 % quantiles of the study are therefore a little wider than the images of the bar ends.
//!
//! **Moments.** C/MR² of `tab:param` is kept for both bodies. Janus: (C − A)/C follows the
//! semi-axes a, b, c (each drawn like (B − A)/C, independently, redrawn until a ≥ b ≥ c) through
//! `equ:cma`, shifted to the model's (C − A)/C: k = k_model + (k_cma(a, b, c) − k_cma(a₀, b₀,
//! c₀)) — the reading that reproduces the paper's bars of `tab:uncert` (its note); then
//! A = C (1 − k), B = A + C (B − A)/C. Epimetheus: the paper declines `equ:cma` (the body is not
//! an ellipsoid), so (C − A)/C is not drawn; as in `fig:errepime`, B and C of `tab:param` are
//! kept and A = B − C (B − A)/C, so (C − A)/C = (C − B)/C + (B − A)/C follows the sample.
//! J2 = (C − (A + B)/2)/MR² and C22 = (B − A)/(4 MR²) are derived from the moments, and the
//! varied parameter set must pass [`Parameters::validate`], like `data/parameters.toml`.
//!
//! **One sample** ([`run_sample`]): the damped-initial-condition procedure of section 3 (damped
//! pass, undamped reverse pass; [`full_model_run`] of [`crate::paper::full_model_run`], shared with `fig:errepime`), then an
//! undamped final run over [`StudyPlan::final_span_years`] (1997.5–2006.5: three swaps, the two
//! plateaus of `tab:forlongi` inside), then: |γ| = the mean over the two plateaus of the
//! amplitude of the main short-period line (n − ϖ̇) of γ, exactly as `tab:forlongi`; |ψ| = the
//! same for the tidal libration ψ; the mean obliquity = the time mean of ε over the final run;
//! T_u = the period of the strongest line of ψ in an excited run that the damped final run does
//! not show and that is not a combination of the orbital frequencies (section 3's contrast).
//! A longer final run (`report sweep --final-end-year 2015.5`) checks that the statistics do
//! not depend on the run's length.
//!
//! **Failures** are records, never dropped: a parameter set that fails validation, a run that
//! diverges (|P − 1| > 0.5: the spin left synchronism), a non-finite state, γ beyond 90° (no
//! longer a libration), a damping that did not remove the free libration, no free line found.
//!
//! **Determinism.** Sample k of body b draws from a ChaCha20 stream seeded by SHA-256 of
//! (master seed, body, k) ([`sample_seed`]): its result does not depend on how a sweep is split.
//!
//! **Statistics** ([`quantity_statistics`]): median, 16/84 % and 2.5/97.5 % quantiles of the
//! successful samples (linear interpolation between order statistics), each with the
//! distribution-free 95 % confidence interval of the order statistics (binomial ranks).

use crate::analytic::uncertainty::c_minus_a_over_c_ellipsoid;
use crate::naff::{analyse, NaffError, NaffOptions, Signal};
use crate::paper::full_model_run::{
    full_model_run, FullModelPlan, FullModelRun, FullModelRunError, ERREPIME_DAMPING_DAYS,
    ERREPIME_DAMPING_RATE_PER_DAY,
};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::paper::rotation::{
    excited_start, orbital_frequencies, span_libration, RotationSectionError, SPANS_BETWEEN_SWAPS_YEARS,
};
use crate::paper::validations::{BodyOrbitInputs, ValidationError};
use crate::params::{Body, Parameters, Uncertain, OBSERVATION_AGREEMENT_SIGMAS};
use crate::rotation::free_modes::{amplitude_at_frequency, OrbitalFrequencies};
use crate::rotation::orbit_input::OrbitInput;
use crate::rotation::outputs::{output_series, OutputError, OutputSample, PolarMotionScale};
use crate::rotation::runs::{RotationRun, RunError, RunSettings};
use crate::units::{Unit, ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

// ---------------------------------------------------------------------------------------
// Sampling
// ---------------------------------------------------------------------------------------

/// How a `tab:observ` value is drawn within its bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Split normal, σ− = minus and σ+ = plus, truncated at ±3σ (the default; see the module).
    SplitNormal,
    /// Uniform on [value − minus, value + plus].
    Uniform,
}

/// A sampling name that is neither `split-normal` nor `uniform`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown sampling `{0}`; expected split-normal or uniform")]
pub struct UnknownSampling(pub String);

impl std::str::FromStr for Sampling {
    type Err = UnknownSampling;
    fn from_str(s: &str) -> Result<Self, UnknownSampling> {
        match s {
            "split-normal" => Ok(Sampling::SplitNormal),
            "uniform" => Ok(Sampling::Uniform),
            _ => Err(UnknownSampling(s.to_string())),
        }
    }
}

/// Why the study of a body cannot be set up ([`StudyContext::new`]).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The orbit inputs (n, Ω̇, ϖ̇, I, e) from the orbital summary of section 2.
    #[error("orbit inputs of section 2")]
    OrbitInputs(#[source] ValidationError),
    /// The orbital frequencies forced lines are combinations of.
    #[error("orbital frequencies")]
    OrbitalFrequencies(#[source] RotationSectionError),
}

/// Why one sample failed. Its text is the `reason` of the sample's record
/// ([`SampleOutcome::Failed`]); the error it wraps, if any, is its source.
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    /// The varied parameter set does not pass [`Parameters::validate`].
    #[error("parameters invalid: {0}")]
    InvalidParameters(#[source] crate::params::ParamsError),
    /// The damped-initial-condition procedure or the final run.
    #[error("{0}")]
    FullModelRun(#[source] FullModelRunError),
    /// The libration of a plateau.
    #[error("{0}")]
    Plateau(#[source] RotationSectionError),
    /// |γ| beyond [`MAX_LIBRATION_DEG`] (or not finite).
    #[error(
        "left synchronous rotation: |γ| = {abs_gamma_deg:.1}° on the plateaus (above {MAX_LIBRATION_DEG}°)"
    )]
    LeftSynchronism { abs_gamma_deg: f64 },
    /// The frequency analysis of ψ on a plateau.
    #[error("NAFF of ψ: {0}")]
    PlateauNaff(#[source] NaffError),
    /// No line above 100 rad/y in ψ on a plateau.
    #[error("no short-period line of ψ on {span_years:?}")]
    NoShortPeriodLine { span_years: (f64, f64) },
    /// The excited run could not be set up.
    #[error("{0}")]
    ExcitedSetup(#[source] RunError),
    /// The excited run failed.
    #[error("excited run: {0}")]
    ExcitedRun(#[source] RunError),
    /// The outputs (scale of the polar motion, output series) of the excited run.
    #[error("{0}")]
    ExcitedOutputs(#[source] OutputError),
    /// The frequency analysis of ψ in the excited run.
    #[error("NAFF of excited ψ: {0}")]
    ExcitedNaff(#[source] NaffError),
    /// Every line of the excited ψ is a combination of the orbital frequencies.
    #[error("no line of the excited ψ is free of the orbital frequencies")]
    NoFreeLine,
    /// The strongest free-looking line of the excited run is still in the final run.
    #[error("the damping did not settle: the line at {frequency_rad_per_day:.5} rad/d keeps {kept_fraction:.2} of its excited amplitude in the final run")]
    NotSettled {
        frequency_rad_per_day: f64,
        kept_fraction: f64,
    },
}

impl std::fmt::Display for Sampling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Sampling::SplitNormal => "split-normal",
            Sampling::Uniform => "uniform",
        })
    }
}

/// The 32-byte seed of sample `index` of `body`: SHA-256 of a tag, the master seed, the body's
/// name and the index (little-endian).
pub fn sample_seed(master_seed: u64, body: Body, index: u64) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(b"janus-epimetheus/uncertainty_mc/v1");
    h.update(master_seed.to_le_bytes());
    h.update(body.name().as_bytes());
    h.update(index.to_le_bytes());
    h.finalize().into()
}

/// The random stream of one sample.
pub fn sample_rng(master_seed: u64, body: Body, index: u64) -> ChaCha20Rng {
    ChaCha20Rng::from_seed(sample_seed(master_seed, body, index))
}

/// A uniform number in (0, 1] (53 random bits).
fn unit_open_closed(rng: &mut impl RngCore) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

/// |z| of a standard normal z conditioned on |z| ≤ `bound` (Box–Muller, rejection).
fn half_normal_within(rng: &mut impl RngCore, bound: f64) -> f64 {
    loop {
        let (u1, u2) = (unit_open_closed(rng), unit_open_closed(rng));
        let z = ((-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()).abs();
        if z <= bound {
            return z;
        }
    }
}

/// One draw of `u` by `sampling`.
pub fn draw(u: &Uncertain, sampling: Sampling, rng: &mut impl RngCore) -> f64 {
    match sampling {
        Sampling::Uniform => u.lower() + (u.plus + u.minus) * (1.0 - unit_open_closed(rng)),
        Sampling::SplitNormal => {
            // The two halves share the peak density, so the lower one holds σ−/(σ− + σ+).
            let lower_side = (1.0 - unit_open_closed(rng)) * (u.plus + u.minus) < u.minus;
            let z = half_normal_within(rng, OBSERVATION_AGREEMENT_SIGMAS);
            if lower_side {
                u.value - u.minus * z
            } else {
                u.value + u.plus * z
            }
        }
    }
}

/// The drawn inputs of one sample and the moments derived from them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleInputs {
    pub b_minus_a_over_c: f64,
    pub c_minus_a_over_c: f64,
    /// The semi-axes drawn for `equ:cma` (Janus only).
    pub semi_axes_km: Option<[f64; 3]>,
    pub a_over_mr2: f64,
    pub b_over_mr2: f64,
    pub c_over_mr2: f64,
    pub j2: f64,
    pub c22: f64,
}

/// Sets the moments of `sat` to the ratios (B − A)/C = `x` and, for Janus, (C − A)/C = `k`,
/// with J2 and C22 from the moments: Janus keeps its C, Epimetheus its B and C (its (C − A)/C
/// follows x). Shared by the Monte Carlo draws and the inversion's forward runs.
pub fn set_moment_ratios(sat: &mut crate::params::Satellite, body: Body, x: f64, k: f64) {
    match body {
        Body::Janus => {
            sat.a_over_mr2 = sat.c_over_mr2 * (1.0 - k);
            sat.b_over_mr2 = sat.a_over_mr2 + x * sat.c_over_mr2;
        }
        Body::Epimetheus => sat.a_over_mr2 = sat.b_over_mr2 - x * sat.c_over_mr2,
    }
    sat.j2 = sat.j2_from_moments();
    sat.c22 = sat.c22_from_moments();
}

/// Draws the inputs of one sample (see the module notes) and returns them with the varied
/// parameter set, validated like `data/parameters.toml` (a set that fails is returned with its
/// inputs and [`SampleError::InvalidParameters`]).
pub fn draw_inputs(
    params: &Parameters,
    body: Body,
    sampling: Sampling,
    rng: &mut impl RngCore,
) -> Result<(SampleInputs, Parameters), (SampleInputs, Box<SampleError>)> {
    let observed = params.observed(body).clone();
    let x = draw(&observed.b_minus_a_over_c, sampling, rng);
    let mut varied = params.clone();
    let base = params.satellite(body).clone();
    let (k, axes) = match body {
        Body::Janus => {
            let mut axes = None;
            for _ in 0..1000 {
                let abc = [
                    draw(&observed.a_km, sampling, rng),
                    draw(&observed.b_km, sampling, rng),
                    draw(&observed.c_km, sampling, rng),
                ];
                if abc[0] >= abc[1] && abc[1] >= abc[2] {
                    axes = Some(abc);
                    break;
                }
            }
            let abc = axes.unwrap_or([observed.a_km.value, observed.b_km.value, observed.c_km.value]);
            let central =
                c_minus_a_over_c_ellipsoid(observed.a_km.value, observed.b_km.value, observed.c_km.value);
            let drawn = c_minus_a_over_c_ellipsoid(abc[0], abc[1], abc[2]);
            let k = match (central, drawn) {
                (Ok(c0), Ok(c1)) => base.c_minus_a_over_c() + (c1 - c0),
                _ => f64::NAN,
            };
            (k, Some(abc))
        }
        Body::Epimetheus => ((base.c_over_mr2 - base.b_over_mr2) / base.c_over_mr2 + x, None),
    };
    let sat = varied.satellite_mut(body);
    set_moment_ratios(sat, body, x, k);
    let inputs = SampleInputs {
        b_minus_a_over_c: x,
        c_minus_a_over_c: k,
        semi_axes_km: axes,
        a_over_mr2: sat.a_over_mr2,
        b_over_mr2: sat.b_over_mr2,
        c_over_mr2: sat.c_over_mr2,
        j2: sat.j2,
        c22: sat.c22,
    };
    match varied.validate(&format!("uncertainty sample of {}", body.name())) {
        Ok(()) => Ok((inputs, varied)),
        Err(e) => Err((inputs, Box::new(SampleError::InvalidParameters(e)))),
    }
}

// ---------------------------------------------------------------------------------------
// One sample
// ---------------------------------------------------------------------------------------

/// The settings of the study's runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyPlan {
    /// Decimal years of the final run (J2000 = 2000.0): contains three swaps (≈ 1998.1, 2002.1,
    /// 2006.1) and the plateaus of `tab:forlongi`.
    pub final_span_years: (f64, f64),
    /// Damped pass: the same as the beyond-paper runs of `fig:errepime` (12 e-foldings).
    pub damping_days: f64,
    pub damping_rate_per_day: f64,
    /// Length of the excited run that finds T_u (days).
    pub excited_days: f64,
    /// Steps between kept samples (12 × 15 min = 3 h, as section 3).
    pub output_every_steps: u64,
}

impl Default for StudyPlan {
    fn default() -> Self {
        StudyPlan {
            final_span_years: (1997.5, 2006.5),
            damping_days: ERREPIME_DAMPING_DAYS,
            damping_rate_per_day: ERREPIME_DAMPING_RATE_PER_DAY,
            excited_days: 365.25,
            output_every_steps: 12,
        }
    }
}

/// Everything the sweep of one body shares between its samples.
#[derive(Debug, Clone)]
pub struct StudyContext<O: OrbitInput> {
    pub params: Parameters,
    pub body: Body,
    /// The orbit the runs follow (the spline of the ephemeris).
    pub orbit: O,
    /// n, Ω̇, ϖ̇, I, e of section 2.
    pub orbit_inputs: BodyOrbitInputs,
    /// The orbital frequencies forced lines are combinations of (for T_u).
    pub orbital: OrbitalFrequencies,
    pub master_seed: u64,
    pub sampling: Sampling,
    pub plan: StudyPlan,
}

impl<O: OrbitInput> StudyContext<O> {
    /// The context of `body` from the orbital summary of section 2.
    pub fn new(
        params: &Parameters,
        body: Body,
        orbit: O,
        summary: &OrbitalSummary,
        master_seed: u64,
        sampling: Sampling,
        plan: StudyPlan,
    ) -> Result<Self, StudyError> {
        let orbits = crate::paper::validations::OrbitInputs::from_orbital_summary(summary)
            .map_err(StudyError::OrbitInputs)?;
        let orbital =
            orbital_frequencies(summary, body, plan.excited_days).map_err(StudyError::OrbitalFrequencies)?;
        Ok(StudyContext {
            params: params.clone(),
            body,
            orbit,
            orbit_inputs: *orbits.body(body),
            orbital,
            master_seed,
            sampling,
            plan,
        })
    }
}

/// What one successful sample measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleOutputs {
    /// |γ| (deg): mean over the two plateaus of the main line's amplitude.
    pub abs_gamma_deg: f64,
    /// The two plateaus' amplitudes of γ (deg).
    pub gamma_plateaus_deg: [f64; 2],
    /// |ψ| (deg), the same measure on ψ.
    pub abs_psi_deg: f64,
    /// Time mean of the obliquity over the final run (arcsec).
    pub mean_obliquity_arcsec: f64,
    /// Free longitudinal period T_u (days).
    pub free_period_u_days: f64,
}

/// A sample's result or why it failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum SampleOutcome {
    Done(SampleOutputs),
    Failed { reason: String },
}

/// One sample, as stored on a line of a sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRecord {
    pub body: Body,
    pub index: u64,
    pub master_seed: u64,
    /// Hex of [`sample_seed`].
    pub seed: String,
    pub sampling: Sampling,
    pub inputs: SampleInputs,
    pub outcome: SampleOutcome,
}

/// Days from J2000 of a decimal year.
fn year_to_days(year: f64) -> f64 {
    (year - 2000.0) * DAYS_PER_JULIAN_YEAR
}

/// Sample `index` of the study: draw, validate, run, measure. Never panics on a bad sample: the
/// failure is the record's outcome.
pub fn run_sample<O: OrbitInput + Clone>(ctx: &StudyContext<O>, index: u64) -> SampleRecord {
    let mut rng = sample_rng(ctx.master_seed, ctx.body, index);
    let (inputs, outcome) = match draw_inputs(&ctx.params, ctx.body, ctx.sampling, &mut rng) {
        Err((inputs, error)) => (
            inputs,
            SampleOutcome::Failed {
                reason: error.to_string(),
            },
        ),
        Ok((inputs, varied)) => (
            inputs,
            match measure_sample(ctx, &varied) {
                Ok(out) => SampleOutcome::Done(out),
                Err(error) => SampleOutcome::Failed {
                    reason: error.to_string(),
                },
            },
        ),
    };
    SampleRecord {
        body: ctx.body,
        index,
        master_seed: ctx.master_seed,
        seed: crate::cache::to_hex(&sample_seed(ctx.master_seed, ctx.body, index)),
        sampling: ctx.sampling,
        inputs,
        outcome,
    }
}

/// Two plateaus' amplitudes of γ farther apart than this fraction of their mean mark an
/// unsteady libration (reported in a note).
pub const UNSTEADY_PLATEAU_FRACTION: f64 = 0.1;

/// Largest |γ| (deg) still counted as a libration about synchronism.
pub const MAX_LIBRATION_DEG: f64 = 90.0;

/// A free line is removed by the damping when the final run shows less than this fraction of
/// its amplitude in the excited run (section 3's `FREE_LINE_CONTRAST`).
pub const DAMPED_FREE_LINE_FRACTION: f64 = crate::paper::rotation::FREE_LINE_CONTRAST;

fn measure_sample<O: OrbitInput + Clone>(
    ctx: &StudyContext<O>,
    varied: &Parameters,
) -> Result<SampleOutputs, SampleError> {
    let o = &ctx.orbit_inputs;
    let per_day = |w: f64| w / DAYS_PER_JULIAN_YEAR;
    let (start, end) = (
        year_to_days(ctx.plan.final_span_years.0),
        year_to_days(ctx.plan.final_span_years.1),
    );
    let plan = FullModelPlan {
        start_days: start,
        damping_days: ctx.plan.damping_days,
        damping_rate_per_day: ctx.plan.damping_rate_per_day,
        final_days: end - start,
        output_every_steps: ctx.plan.output_every_steps,
    };
    let run = full_model_run(
        varied,
        ctx.body,
        per_day(o.mean_motion_rad_per_year),
        per_day(o.node_rate_rad_per_year),
        o.inclination_rad,
        ctx.orbit.clone(),
        &plan,
    )
    .map_err(SampleError::FullModelRun)?;
    let body = ctx.body;
    let mut gamma = [0.0; 2];
    let mut psi = [0.0; 2];
    for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
        let l = span_libration(body, &run.outputs, span).map_err(SampleError::Plateau)?;
        gamma[s] = l.amplitude_deg;
        psi[s] = main_line_amplitude(&run.outputs, span, |x| x.tidal_libration_rad * DEG_PER_RAD)?;
    }
    let abs_gamma_deg = 0.5 * (gamma[0] + gamma[1]);
    if !(abs_gamma_deg.is_finite() && abs_gamma_deg <= MAX_LIBRATION_DEG) {
        return Err(SampleError::LeftSynchronism { abs_gamma_deg });
    }
    let mean_obliquity_arcsec = run.outputs.iter().map(|x| x.obliquity_rad).sum::<f64>()
        / run.outputs.len().max(1) as f64
        * ARCSEC_PER_RAD;
    let free_period_u_days = free_period_u(ctx, varied, &run)?;
    Ok(SampleOutputs {
        abs_gamma_deg,
        gamma_plateaus_deg: gamma,
        abs_psi_deg: 0.5 * (psi[0] + psi[1]),
        mean_obliquity_arcsec,
        free_period_u_days,
    })
}

/// Amplitude of the strongest short-period line (above 100 rad/y: the orbital frequency and its
/// neighbours) of `value(sample)` on a plateau, by NAFF (the measure of `tab:forlongi`).
fn main_line_amplitude(
    outputs: &[OutputSample],
    span_years: (f64, f64),
    value: impl Fn(&OutputSample) -> f64,
) -> Result<f64, SampleError> {
    let (start, end) = (year_to_days(span_years.0), year_to_days(span_years.1));
    let inside: Vec<&OutputSample> = outputs
        .iter()
        .filter(|s| s.time_days >= start && s.time_days <= end)
        .collect();
    let t: Vec<f64> = inside
        .iter()
        .map(|s| s.time_days / DAYS_PER_JULIAN_YEAR)
        .collect();
    let v: Vec<f64> = inside.iter().map(|s| value(s)).collect();
    let signal = Signal::real_at(&t, v).map_err(SampleError::PlateauNaff)?;
    let spectrum = analyse(
        &signal,
        &NaffOptions {
            max_terms: 3,
            epoch: 0.0,
            ..NaffOptions::default()
        },
    )
    .map_err(SampleError::PlateauNaff)?;
    spectrum
        .by_amplitude()
        .into_iter()
        .find(|term| term.frequency > 100.0)
        .map(|term| term.modulus())
        .ok_or(SampleError::NoShortPeriodLine { span_years })
}

/// T_u (days): the strongest line of ψ in a run from an excited start (section 3's
/// `excited_start` of the naive start) over `excited_days` that the damped final run shows with
/// less than [`DAMPED_FREE_LINE_FRACTION`] of its amplitude and that is not a combination of the
/// orbital frequencies. If the strongest free-looking line of the excited run is still in the
/// final run, the damping did not settle: a failure.
fn free_period_u<O: OrbitInput + Clone>(
    ctx: &StudyContext<O>,
    varied: &Parameters,
    run: &FullModelRun,
) -> Result<f64, SampleError> {
    let start = run.final_pass.times_days[0];
    let settings = RunSettings {
        output_every_steps: ctx.plan.output_every_steps,
        ..RunSettings::new(start, start + ctx.plan.excited_days)
    };
    let mut excited_run =
        RotationRun::new(run.model, ctx.orbit.clone(), settings).map_err(SampleError::ExcitedSetup)?;
    let excited = excited_run
        .forward(excited_start(run.naive_state), |_| {})
        .map_err(SampleError::ExcitedRun)?;
    let polar =
        PolarMotionScale::from_satellite(varied.satellite(ctx.body)).map_err(SampleError::ExcitedOutputs)?;
    let excited_out = output_series(&excited.times_days, &excited.states, &ctx.orbit, &polar)
        .map_err(SampleError::ExcitedOutputs)?;
    let psi: Vec<f64> = excited_out.iter().map(|s| s.tidal_libration_rad).collect();
    let count = psi.len().min(run.outputs.len());
    let reference: Vec<f64> = run.outputs[..count]
        .iter()
        .map(|s| s.tidal_libration_rad)
        .collect();
    let reference_times = &run.final_pass.times_days[..count];
    let signal = Signal::real_at(&excited.times_days, psi).map_err(SampleError::ExcitedNaff)?;
    let spectrum = analyse(
        &signal,
        &NaffOptions {
            max_terms: 12,
            epoch: start,
            ..NaffOptions::default()
        },
    )
    .map_err(SampleError::ExcitedNaff)?;
    let candidates: Vec<_> = spectrum
        .by_amplitude()
        .into_iter()
        .filter(|t| t.frequency.abs() > spectrum.resolution && !ctx.orbital.is_forced(t.frequency))
        .collect();
    let first = candidates.first().ok_or(SampleError::NoFreeLine)?;
    let w = first.frequency.abs();
    let left = amplitude_at_frequency(reference_times, &reference, w);
    if left >= DAMPED_FREE_LINE_FRACTION * first.modulus() {
        return Err(SampleError::NotSettled {
            frequency_rad_per_day: w,
            kept_fraction: left / first.modulus(),
        });
    }
    Ok(2.0 * std::f64::consts::PI / w)
}

// ---------------------------------------------------------------------------------------
// Statistics
// ---------------------------------------------------------------------------------------

/// The quantities of a sample, with their key names and units.
pub const QUANTITIES: [(&str, Unit); 4] = [
    ("abs_gamma", Unit::Deg),
    ("abs_psi", Unit::Deg),
    ("mean_obliquity", Unit::Arcsec),
    ("T_u", Unit::Day),
];

/// The value of quantity `name` (of [`QUANTITIES`]) in an outcome.
pub fn quantity_of(out: &SampleOutputs, name: &str) -> Option<f64> {
    match name {
        "abs_gamma" => Some(out.abs_gamma_deg),
        "abs_psi" => Some(out.abs_psi_deg),
        "mean_obliquity" => Some(out.mean_obliquity_arcsec),
        "T_u" => Some(out.free_period_u_days),
        _ => None,
    }
}

/// The quantiles reported, with their key names.
pub const QUANTILES: [(&str, f64); 5] = [
    ("q2.5", 0.025),
    ("q16", 0.16),
    ("median", 0.5),
    ("q84", 0.84),
    ("q97.5", 0.975),
];

/// Confidence of the order-statistic interval of each quantile.
pub const QUANTILE_CONFIDENCE: f64 = 0.95;

/// A sample quantile with the distribution-free confidence interval of the true quantile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuantileEstimate {
    pub probability: f64,
    pub value: f64,
    /// Order statistics X_(r) ≤ ξ_p ≤ X_(s) with probability ≥ [`QUANTILE_CONFIDENCE`];
    /// `None` when N is too small for a bound on that side.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
}

/// The quantiles of [`QUANTILES`] of `values` with their confidence intervals.
pub fn quantiles_with_errors(values: &[f64]) -> Vec<QuantileEstimate> {
    use crate::numerics::order_statistics::{order_statistic_ranks, quantile_of_sorted};
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    QUANTILES
        .iter()
        .map(|&(_, p)| {
            let (r, s) = order_statistic_ranks(sorted.len(), p, QUANTILE_CONFIDENCE);
            QuantileEstimate {
                probability: p,
                value: quantile_of_sorted(&sorted, p),
                lower: r.map(|r| sorted[r - 1]),
                upper: s.map(|s| sorted[s - 1]),
            }
        })
        .collect()
}

/// The statistics of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuantityStatistics {
    pub quantity: String,
    pub unit: Unit,
    pub quantiles: Vec<QuantileEstimate>,
}

/// A failed sample, as the statistics list it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedSample {
    pub index: u64,
    pub b_minus_a_over_c: f64,
    pub reason: String,
}

/// The statistics of a body's sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyStatistics {
    pub body: Body,
    pub samples: usize,
    pub succeeded: usize,
    pub failures: Vec<FailedSample>,
    pub quantities: Vec<QuantityStatistics>,
}

/// The statistics of the records of one body (in any order: they are sorted by index first).
pub fn quantity_statistics(body: Body, records: &[SampleRecord]) -> StudyStatistics {
    let mut sorted: Vec<&SampleRecord> = records.iter().filter(|r| r.body == body).collect();
    sorted.sort_by_key(|r| r.index);
    let done: Vec<&SampleOutputs> = sorted
        .iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(o) => Some(o),
            SampleOutcome::Failed { .. } => None,
        })
        .collect();
    let failures = sorted
        .iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Failed { reason } => Some(FailedSample {
                index: r.index,
                b_minus_a_over_c: r.inputs.b_minus_a_over_c,
                reason: reason.clone(),
            }),
            SampleOutcome::Done(_) => None,
        })
        .collect();
    let quantities = QUANTITIES
        .iter()
        .map(|&(name, unit)| {
            let values: Vec<f64> = done.iter().filter_map(|o| quantity_of(o, name)).collect();
            QuantityStatistics {
                quantity: name.to_string(),
                unit,
                quantiles: quantiles_with_errors(&values),
            }
        })
        .collect();
    StudyStatistics {
        body,
        samples: sorted.len(),
        succeeded: done.len(),
        failures,
        quantities,
    }
}

/// The (B − A)/C interval over which the full model's |γ| lies within [lo, hi] (deg), by linear
/// interpolation of the successful samples sorted by (B − A)/C (|γ| grows with (B − A)/C below
/// the resonance); `None` when no crossing is bracketed by the samples. Returns the two ends,
/// each `None` when the band extends beyond the sampled range on that side.
pub fn consistent_interval(
    records: &[SampleRecord],
    abs_gamma_band_deg: (f64, f64),
) -> (Option<f64>, Option<f64>) {
    let mut points: Vec<(f64, f64)> = records
        .iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(o) => Some((r.inputs.b_minus_a_over_c, o.abs_gamma_deg)),
            SampleOutcome::Failed { .. } => None,
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let crossing = |level: f64| -> Option<f64> {
        points.windows(2).find_map(|w| {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            ((y0 - level) * (y1 - level) <= 0.0 && y1 != y0)
                .then(|| x0 + (level - y0) * (x1 - x0) / (y1 - y0))
        })
    };
    (crossing(abs_gamma_band_deg.0), crossing(abs_gamma_band_deg.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_sample_keeps_its_reason_text_and_its_cause() {
        let settled = SampleError::NotSettled {
            frequency_rad_per_day: 8.5,
            kept_fraction: 0.25,
        };
        assert_eq!(
            settled.to_string(),
            "the damping did not settle: the line at 8.50000 rad/d keeps 0.25 of its excited amplitude in the final run"
        );
        assert_eq!(
            SampleError::LeftSynchronism { abs_gamma_deg: 95.04 }.to_string(),
            "left synchronous rotation: |γ| = 95.0° on the plateaus (above 90°)"
        );
        let naff = NaffError::BadOption {
            name: "max_terms",
            reason: "must be positive".into(),
        };
        let error = SampleError::PlateauNaff(naff.clone());
        assert_eq!(error.to_string(), format!("NAFF of ψ: {naff}"));
        let source = std::error::Error::source(&error).expect("the NAFF error is the source");
        assert_eq!(source.to_string(), naff.to_string());
        assert_eq!(
            "gaussian".parse::<Sampling>().unwrap_err().to_string(),
            "unknown sampling `gaussian`; expected split-normal or uniform"
        );
    }

    #[test]
    fn quantiles_of_a_known_normal_distribution() {
        // 20,000 standard normal draws: the quantiles must be within their stated errors of
        // Φ⁻¹(p), and the intervals must contain the true quantiles.
        let mut rng = ChaCha20Rng::from_seed([7; 32]);
        let values: Vec<f64> = (0..20_000)
            .map(|_| {
                let z = half_normal_within(&mut rng, f64::INFINITY);
                if rng.next_u32() & 1 == 0 {
                    z
                } else {
                    -z
                }
            })
            .collect();
        let truth = [-1.959_964, -0.994_458, 0.0, 0.994_458, 1.959_964];
        for (q, t) in quantiles_with_errors(&values).iter().zip(truth) {
            let (lo, hi) = (q.lower.unwrap(), q.upper.unwrap());
            assert!(
                lo <= t && t <= hi,
                "p = {}: {t} outside [{lo}, {hi}]",
                q.probability
            );
            assert!(
                (q.value - t).abs() < 0.05,
                "p = {}: {} vs {t}",
                q.probability,
                q.value
            );
            assert!(hi - lo < 0.1, "interval too wide at N = 20000");
        }
    }

    #[test]
    fn split_normal_puts_the_right_mass_on_each_side_and_truncates() {
        let u = Uncertain {
            value: 0.296,
            plus: 0.019,
            minus: 0.027,
        };
        let mut rng = ChaCha20Rng::from_seed([3; 32]);
        let draws: Vec<f64> = (0..40_000)
            .map(|_| draw(&u, Sampling::SplitNormal, &mut rng))
            .collect();
        let below = draws.iter().filter(|&&x| x < u.value).count() as f64 / draws.len() as f64;
        assert!((below - 0.027 / 0.046).abs() < 0.01, "lower mass {below}");
        assert!(draws
            .iter()
            .all(|&x| x >= u.value - 3.0 * u.minus && x <= u.value + 3.0 * u.plus));
        // Below the lower 1σ end: the lower side's share times P(1 < |z| ≤ 3)/P(|z| ≤ 3) = 0.3155.
        let tail = draws.iter().filter(|&&x| x < u.lower()).count() as f64 / draws.len() as f64;
        assert!(
            (tail - 0.027 / 0.046 * 0.315_45).abs() < 0.006,
            "lower tail {tail}"
        );
        let tail = draws.iter().filter(|&&x| x > u.upper()).count() as f64 / draws.len() as f64;
        assert!(
            (tail - 0.019 / 0.046 * 0.315_45).abs() < 0.006,
            "upper tail {tail}"
        );
        let mut rng = ChaCha20Rng::from_seed([4; 32]);
        assert!((0..1000)
            .map(|_| draw(&u, Sampling::Uniform, &mut rng))
            .all(|x| x >= u.lower() && x <= u.upper()));
    }

    #[test]
    fn a_sample_draws_the_same_inputs_whatever_the_order() {
        let params = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            let forward: Vec<SampleInputs> = (0..40)
                .map(|k| {
                    draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(11, body, k))
                        .unwrap()
                        .0
                })
                .collect();
            for k in (0..40).rev().step_by(3) {
                let again = draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(11, body, k))
                    .unwrap()
                    .0;
                assert_eq!(again, forward[k as usize]);
            }
            assert_ne!(forward[0], forward[1]);
        }
    }

    #[test]
    fn drawn_moments_are_consistent() {
        let params = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            for k in 0..50 {
                let (i, varied) =
                    draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(1, body, k)).unwrap();
                let s = varied.satellite(body);
                assert!((s.b_minus_a_over_c() - i.b_minus_a_over_c).abs() < 1e-14);
                assert!((s.c_minus_a_over_c() - i.c_minus_a_over_c).abs() < 1e-14);
                assert_eq!(s.c_over_mr2, params.satellite(body).c_over_mr2);
                assert!((s.c22 - (s.b_over_mr2 - s.a_over_mr2) / 4.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn an_invalid_sample_is_a_recorded_failure() {
        // (B − A)/C of Janus drawn up to 0.35 > (C − A)/C ≈ 0.23 gives B > C: the validation of
        // the varied parameters refuses it, and the record keeps the reason and the inputs.
        let mut params = Parameters::paper_default().unwrap();
        params.observations.janus.b_minus_a_over_c = Uncertain {
            value: 0.2,
            plus: 0.15,
            minus: 0.1,
        };
        params.validate("test").unwrap();
        let orbit = crate::rotation::orbit_input::KeplerianPrecessingOrbit {
            semi_major_axis_km: 151_450.0,
            eccentricity: 0.007,
            inclination_rad: 0.003,
            mean_motion_rad_per_day: 9.05,
            mean_longitude_at_epoch_rad: 0.0,
            node_at_epoch_rad: 0.0,
            node_rate_rad_per_day: -0.006,
            pericentre_at_epoch_rad: 0.0,
            pericentre_rate_rad_per_day: 0.006,
            epoch_days: 0.0,
            span_days: (-4000.0, 4000.0),
        };
        let ctx = StudyContext {
            params: params.clone(),
            body: Body::Janus,
            orbit,
            orbit_inputs: BodyOrbitInputs {
                mean_motion_rad_per_year: 9.05 * DAYS_PER_JULIAN_YEAR,
                node_rate_rad_per_year: -2.0,
                pericentre_rate_rad_per_year: 2.0,
                inclination_rad: 0.003,
                eccentricity: 0.007,
                semi_major_axis_km: 151_450.0,
            },
            orbital: OrbitalFrequencies {
                fundamentals: vec![],
                tolerance_rad_per_day: 1e-3,
            },
            master_seed: 5,
            sampling: Sampling::Uniform,
            plan: StudyPlan::default(),
        };
        let failing = (0..200)
            .map(|k| {
                (
                    k,
                    draw_inputs(
                        &params,
                        Body::Janus,
                        Sampling::Uniform,
                        &mut sample_rng(5, Body::Janus, k),
                    ),
                )
            })
            .find(|(_, r)| r.is_err())
            .map(|(k, _)| k)
            .expect("some draw gives B > C");
        let record = run_sample(&ctx, failing);
        match &record.outcome {
            SampleOutcome::Failed { reason } => assert!(reason.contains("parameters invalid"), "{reason}"),
            other => panic!("expected a failure, got {other:?}"),
        }
        assert!(record.inputs.b_minus_a_over_c > record.inputs.c_minus_a_over_c);
        let stats = quantity_statistics(Body::Janus, std::slice::from_ref(&record));
        assert_eq!((stats.samples, stats.succeeded, stats.failures.len()), (1, 0, 1));
        assert_eq!(stats.failures[0].index, failing);
    }
}

// ---------------------------------------------------------------------------------------
// Report artifacts: text:uncertainty_mc and fig:uncertainty_mc
// ---------------------------------------------------------------------------------------

/// A value of the published tables shown beside the study (display only: read by the stage
/// from `data/published/`, never an input of a computation): the paper's `tab:uncert` cell or
/// an observation, as (value, minus, plus) in its unit.
pub type ShownInterval = (f64, f64, f64);

/// The observation the study is held against, per body [Janus, Epimetheus].
#[derive(Debug, Clone, Default)]
pub struct ShownBeside {
    /// The observed γ (deg) of `data/parameters.toml` (Tiscareno et al. 2009, quoted in
    /// `tab:compobserv`): (value, minus, plus).
    pub observed_gamma: [Option<ShownInterval>; 2],
}

fn fmt_quantile(q: &QuantileEstimate, decimals: usize) -> String {
    let side = |b: Option<f64>| b.map_or("unbounded".to_string(), |v| format!("{v:.decimals$}"));
    format!("{:.decimals$} [{}, {}]", q.value, side(q.lower), side(q.upper))
}

/// The artifacts of the section "Uncertainties from the full model": `text:uncertainty_mc` (the
/// statistics per body and quantity, keyed, with their order-statistic intervals; the failure
/// count; a table beside our analytic `tab:uncert` and the paper's) and `fig:uncertainty_mc`
/// (the |γ| distribution of Epimetheus, and |γ| against (B − A)/C for every sample over the
/// analytic curve of `fig:errepime`).
pub fn uncertainty_mc_artifacts(
    params: &Parameters,
    orbits: &crate::paper::validations::OrbitInputs,
    records: &[Vec<SampleRecord>; 2],
    plan: &StudyPlan,
    shown: &ShownBeside,
) -> Result<Vec<crate::paper::artifact::Artifact>, crate::paper::validations::ValidationError> {
    use crate::analytic::librations::{free_longitudinal_frequency, physical_libration_amplitude};
    use crate::paper::artifact::{
        Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, SeriesStyle, TableRows,
    };
    let analytic = crate::paper::discussion::uncertainty_study(params, orbits)?;
    let mut art = Artifact::new(
        "text:uncertainty_mc",
        "Uncertainties from the full model (beyond the paper)",
        Section::Discussion,
    );
    art.beyond_paper("text:uncertainty_mc/");
    let mut rows = vec![];
    let mut stats_of = vec![];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let name = body.name();
        let stats = quantity_statistics(body, &records[b]);
        art.push(RegeneratedValue::new(
            format!("text:uncertainty_mc/{name}:samples/count"),
            stats.samples as f64,
            Unit::One,
        ));
        art.push(RegeneratedValue::new(
            format!("text:uncertainty_mc/{name}:failures/count"),
            stats.failures.len() as f64,
            Unit::One,
        ));
        for q in &stats.quantities {
            for ((stat, _), e) in QUANTILES.iter().zip(&q.quantiles) {
                let key = |suffix: &str| format!("text:uncertainty_mc/{name}:{}/{stat}{suffix}", q.quantity);
                art.push(RegeneratedValue::new(key(""), e.value, q.unit));
                if let Some(v) = e.lower {
                    art.push(RegeneratedValue::new(key("_ci95_low"), v, q.unit));
                }
                if let Some(v) = e.upper {
                    art.push(RegeneratedValue::new(key("_ci95_high"), v, q.unit));
                }
            }
            let a = &analytic[b];
            let ours = match q.quantity.as_str() {
                "abs_gamma" => Some(format!(
                    "{:.3} [{:.3}, {:.3}]",
                    a.gamma_rad.value.abs() * DEG_PER_RAD,
                    a.gamma_rad.upper.abs().min(a.gamma_rad.lower.abs()) * DEG_PER_RAD,
                    a.gamma_rad.upper.abs().max(a.gamma_rad.lower.abs()) * DEG_PER_RAD
                )),
                "abs_psi" => Some(format!(
                    "{:.3} [{:.3}, {:.3}]",
                    a.psi_rad.value.abs() * DEG_PER_RAD,
                    a.psi_rad.upper.abs().min(a.psi_rad.lower.abs()) * DEG_PER_RAD,
                    a.psi_rad.upper.abs().max(a.psi_rad.lower.abs()) * DEG_PER_RAD
                )),
                "mean_obliquity" => a.mean_obliquity_rad.map(|i| {
                    format!(
                        "{:.3} [{:.3}, {:.3}]",
                        i.value * ARCSEC_PER_RAD,
                        i.lower * ARCSEC_PER_RAD,
                        i.upper * ARCSEC_PER_RAD
                    )
                }),
                _ => None,
            };
            let d = if q.unit == Unit::Day { 5 } else { 3 };
            rows.push(vec![
                format!("{name} {} ({})", q.quantity, q.unit),
                fmt_quantile(&q.quantiles[2], d),
                format!(
                    "{} – {}",
                    fmt_quantile(&q.quantiles[1], d),
                    fmt_quantile(&q.quantiles[3], d)
                ),
                format!(
                    "{} – {}",
                    fmt_quantile(&q.quantiles[0], d),
                    fmt_quantile(&q.quantiles[4], d)
                ),
                ours.unwrap_or_else(|| "-".into()),
            ]);
        }
        stats_of.push(stats);
    }
    art.table = Some(TableRows {
        header: [
            "quantity",
            "median [95 % interval]",
            "16 % – 84 % quantiles [95 % intervals]",
            "2.5 % – 97.5 % quantiles [95 % intervals]",
            "ours, closed formulas (tab:uncert): centre [bar ends]",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    let n_samples = stats_of[1].samples;
    art.note(format!(
        "Beyond the paper, which judged this too costly: every sample is a run of the full model (equ:Htotal, ABM10, step \
         1/96 d) along the spline of the ephemeris of section 2, with (B − A)/C drawn in its tab:observ bar (split normal, \
         the printed half-widths as 1σ each side, truncated at 3σ), and for Janus (C − A)/C from semi-axes drawn in their \
         bars through equ:cma (shifted to the tab:param value, as tab:uncert reads it); for Epimetheus (C − A)/C is not \
         drawn (equ:cma does not hold for it): B and C of tab:param are kept and A follows (B − A)/C. J2 and C22 follow \
         the moments, and every varied parameter set passes the validation of data/parameters.toml. Each run: damped \
         pass of {} d at {}/d and undamped pass back (as fig:errepime), then a final run {:.1}–{:.1} (three swaps). \
         |γ| and |ψ| are the mean over the two plateaus of tab:forlongi of the main short-period line (NAFF), the mean \
         obliquity the time mean of ε over the final run, T_u the period of the free line of ψ in an excited run of {} d \
         that the damped run does not show. Doubling the final run (to 2015.5; `report sweep --final-end-year`, 24 \
         samples of Epimetheus) leaves |γ|, |ψ| and T_u bit-identical (they are measured on the fixed plateaus and \
         excited run) and moves the quantiles of the mean obliquity by at most 0.004 arcsec.",
        plan.damping_days,
        plan.damping_rate_per_day,
        plan.final_span_years.0,
        plan.final_span_years.1,
        plan.excited_days
    ));
    art.note(format!(
        "N = {n_samples} samples per body. In our full table each quantile is the interpolated order statistic; in brackets, the \
         distribution-free 95 % interval of the true quantile (order statistics X_(r), X_(s) with binomial ranks): it \
         states the sampling error of N honestly, and \"unbounded\" says that N is too small to bound that side (the \
         2.5/97.5 % quantiles need N ≥ 146 for two-sided bounds). More samples: report --mc-samples N, or a sharded \
         `report sweep` (README)."
    ));
    for (b, stats) in stats_of.iter().enumerate() {
        let name = Body::BOTH[b].name();
        if stats.failures.is_empty() {
            art.note(format!("{name}: no failed sample out of {}.", stats.samples));
        } else {
            let list: Vec<String> = stats
                .failures
                .iter()
                .take(8)
                .map(|f| {
                    format!(
                        "#{} at (B − A)/C = {:.4}: {}",
                        f.index, f.b_minus_a_over_c, f.reason
                    )
                })
                .collect();
            art.note(format!(
                "{name}: {} failed sample(s) out of {}, kept out of the quantiles (which are therefore conditional on a \
                 synchronous libration): {}.",
                stats.failures.len(),
                stats.samples,
                list.join("; ")
            ));
        }
    }
    // Samples whose two plateaus disagree: a libration that is not a steady forced response.
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let unsteady: Vec<(u64, f64, [f64; 2])> = records[b]
            .iter()
            .filter_map(|r| match &r.outcome {
                SampleOutcome::Done(o)
                    if (o.gamma_plateaus_deg[0] - o.gamma_plateaus_deg[1]).abs()
                        > UNSTEADY_PLATEAU_FRACTION * o.abs_gamma_deg =>
                {
                    Some((r.index, r.inputs.b_minus_a_over_c, o.gamma_plateaus_deg))
                }
                _ => None,
            })
            .collect();
        if !unsteady.is_empty() {
            let list: Vec<String> = unsteady
                .iter()
                .take(8)
                .map(|(k, x, g)| format!("#{k} at (B − A)/C = {x:.4}: {:.2}° and {:.2}°", g[0], g[1]))
                .collect();
            art.note(format!(
                "{}: {} successful sample(s) whose |γ| differs by more than {:.0} % between the two plateaus (kept in the \
                 quantiles): {}. For Janus these sit near (B − A)/C = 1/12, where ω_u = n/2 (T_u twice the orbital \
                 period): a 2:1 secondary resonance of the model that the closed formulas do not have.",
                body.name(),
                unsteady.len(),
                100.0 * UNSTEADY_PLATEAU_FRACTION,
                list.join("; ")
            ));
        }
    }
    // The observed γ of Epimetheus against the full model.
    if let Some((v, minus, plus)) = shown.observed_gamma[1] {
        let band = (v.abs() - plus, v.abs() + minus);
        let (lo, hi) = consistent_interval(&records[1], band);
        let at = |x: Option<f64>, side: &str| {
            x.map_or(format!("beyond the sampled range ({side})"), |x| {
                format!("{x:.4}")
            })
        };
        let bar = params.observed(Body::Epimetheus).b_minus_a_over_c;
        art.note(format!(
            "The observed γ of Epimetheus (tab:compobserv, Tiscareno et al. 2009: {v} ± {minus}°, shown, not an input) \
             against the full model: |γ| lies in [{:.1}°, {:.1}°] for (B − A)/C between {} and {}, by interpolation of \
             the samples sorted by (B − A)/C; the tab:observ bar is [{:.3}, {:.3}] about {:.3}. The rest of the bar gives \
             a larger |γ| than observed.",
            band.0,
            band.1,
            at(lo, "low end"),
            at(hi, "high end"),
            bar.lower(),
            bar.upper(),
            bar.value
        ));
    }
    // The figure.
    let epi = &records[1];
    let done: Vec<(f64, f64)> = epi
        .iter()
        .filter_map(|r| match &r.outcome {
            SampleOutcome::Done(o) => Some((r.inputs.b_minus_a_over_c, o.abs_gamma_deg)),
            SampleOutcome::Failed { .. } => None,
        })
        .collect();
    let failed_x: Vec<f64> = epi
        .iter()
        .filter(|r| matches!(r.outcome, SampleOutcome::Failed { .. }))
        .map(|r| r.inputs.b_minus_a_over_c)
        .collect();
    let gammas: Vec<f64> = done.iter().map(|p| p.1).collect();
    let (gmin, gmax) = gammas
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| {
            (a.min(g), b.max(g))
        });
    let bins = 16usize;
    let width = if gmax > gmin {
        (gmax - gmin) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for g in &gammas {
        counts[(((g - gmin) / width) as usize).min(bins - 1)] += 1;
    }
    let bin_centres: Vec<f64> = (0..bins).map(|k| gmin + (k as f64 + 0.5) * width).collect();
    let peak = counts.iter().copied().max().unwrap_or(1) as f64;
    let stats_e = &stats_of[1];
    let gq = &stats_e.quantities[0].quantiles;
    let mut hist_series = vec![Series {
        name: format!("|γ| of Epimetheus, {} full-model samples", gammas.len()),
        x: bin_centres,
        y: counts.iter().map(|&c| c as f64).collect(),
        style: SeriesStyle::Bars { width },
    }];
    // Each quantile a vertical line labelled with its level and value at its top.
    for (label, q) in [("16 %", &gq[1]), ("median", &gq[2]), ("84 %", &gq[3])] {
        hist_series.push(Series {
            name: format!("{label}: {:.2}°", q.value),
            x: vec![q.value],
            y: vec![peak],
            style: SeriesStyle::VerticalLine,
        });
    }
    let orbit = orbits.body(Body::Epimetheus);
    let (n, e) = (orbit.mean_motion_rad_per_year, orbit.eccentricity);
    let (xlo, xhi) = done
        .iter()
        .map(|p| p.0)
        .chain(failed_x.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (xlo, xhi) = if xlo.is_finite() {
        (xlo, xhi.min(1.0 / 3.0 - 2e-3))
    } else {
        (0.25, 0.33)
    };
    let curve_x: Vec<f64> = (0..200).map(|k| xlo + (xhi - xlo) * k as f64 / 199.0).collect();
    // The curve diverges at 1/3: drawn up to twice the largest sample, so the samples stay readable.
    let cap = 2.0 * gammas.iter().copied().fold(10.0, f64::max);
    let (mut kept_x, mut curve_y) = (
        Vec::with_capacity(curve_x.len()),
        Vec::with_capacity(curve_x.len()),
    );
    for &x in &curve_x {
        let y = physical_libration_amplitude(e, n, free_longitudinal_frequency(n, x)?)?.abs() * DEG_PER_RAD;
        if y <= cap {
            kept_x.push(x);
            curve_y.push(y);
        }
    }
    let curve_x = kept_x;
    let mut scatter_series = vec![
        Series::line(
            "|γ|, closed formula of the forced libration (the sensitivity figure's curve)",
            curve_x,
            curve_y,
        ),
        Series::points(
            "|γ| full-model samples",
            done.iter().map(|p| p.0).collect(),
            gammas.clone(),
        ),
    ];
    if !failed_x.is_empty() {
        scatter_series.push(Series::points(
            "failed samples (at |γ| = 0)",
            failed_x.clone(),
            vec![0.0; failed_x.len()],
        ));
    }
    if let Some((v, minus, plus)) = shown.observed_gamma[1] {
        for (label, level) in [
            ("observed |γ| − 1σ", v.abs() - plus),
            ("observed |γ| + 1σ", v.abs() + minus),
        ] {
            scatter_series.push(Series::line(
                format!("{label} (Tiscareno et al. 2009)"),
                vec![xlo, xhi],
                vec![level, level],
            ));
        }
    }
    let mut fig = Artifact::new(
        "fig:uncertainty_mc",
        "Uncertainties from the full model: |γ| of Epimetheus",
        Section::Discussion,
    );
    fig.figure = Some(Figure {
        panels: vec![
            Panel {
                title: "Distribution of |γ| of Epimetheus (full model)".into(),
                x_label: "|γ| (deg)".into(),
                y_label: "samples per bin".into(),
                series: hist_series,
                frame: PanelFrame::Axes,
            },
            Panel {
                title: "|γ| of Epimetheus against (B − A)/C".into(),
                x_label: "(B − A)/C".into(),
                y_label: "|γ| (deg)".into(),
                series: scatter_series,
                frame: PanelFrame::Axes,
            },
        ],
        columns: 2,
    });
    fig.note("Each point is one sample of text:uncertainty_mc; the curve is equ:libfor with equ:omegu (fig:errepime). The full model saturates below the linear formula near the upper end of the bar (the pendulum detunes from the forcing).");
    Ok(vec![art, fig])
}
