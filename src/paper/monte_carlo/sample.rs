//! One sample of the Monte Carlo study (module [`super`]): its inputs drawn
//! ([`super::sampling`]), the damped-initial-condition procedure of section 3 and the final run
//! of the full model (`equ:Htotal`, ABM10; [`full_model_run`]), then what the sample measures:
//! |γ| and |ψ| on the two plateaus of `tab:forlongi`, the mean obliquity over the final run and
//! T_u from an excited run. A sample that fails is a record with its typed error, never dropped.

use super::sampling::{draw_inputs, sample_rng, sample_seed, SampleInputs, Sampling};
use crate::naff::{analyse, NaffOptions, Signal};
use crate::paper::full_model_run::{
    full_model_run, FullModelPlan, FullModelRun, ERREPIME_DAMPING_DAYS, ERREPIME_DAMPING_RATE_PER_DAY,
};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::paper::rotation::{
    excited_start, orbital_frequencies, span_libration, RotationSectionError, SPANS_BETWEEN_SWAPS_YEARS,
};
use crate::paper::validations::{BodyOrbitInputs, ValidationError};
use crate::params::{Body, Parameters};
use crate::rotation::free_modes::{amplitude_at_frequency, OrbitalFrequencies};
use crate::rotation::orbit_input::OrbitInput;
use crate::rotation::outputs::{output_series, OutputSample, PolarMotionScale};
use crate::rotation::runs::{RotationRun, RunSettings};
use crate::units::{ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use serde::{Deserialize, Serialize};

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

/// The error of a lower layer (the validation, the integrator, the frequency analysis) that
/// made a sample fail, kept as its text so that the sample's record serialises into a sweep
/// file and the stage cache: the source of a [`SampleError`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[serde(transparent)]
#[error("{0}")]
pub struct RecordedCause(pub String);

impl RecordedCause {
    /// The text of `error`.
    pub fn of(error: &impl std::fmt::Display) -> Self {
        RecordedCause(error.to_string())
    }
}

/// Why one sample failed: the failed outcome of its record ([`SampleOutcome::Failed`]). The
/// failures the study itself detects carry what it measured; one from a lower layer carries
/// that layer's error as its source.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SampleError {
    /// The varied parameter set does not pass [`Parameters::validate`].
    #[error("parameters invalid: {cause}")]
    InvalidParameters {
        #[source]
        cause: RecordedCause,
    },
    /// The damped-initial-condition procedure or the final run.
    #[error("{cause}")]
    FullModelRun {
        #[source]
        cause: RecordedCause,
    },
    /// The libration of a plateau.
    #[error("{cause}")]
    Plateau {
        #[source]
        cause: RecordedCause,
    },
    /// |γ| beyond [`MAX_LIBRATION_DEG`].
    #[error(
        "left synchronous rotation: |γ| = {abs_gamma_deg:.1}° on the plateaus (above {MAX_LIBRATION_DEG}°)"
    )]
    LeftSynchronism { abs_gamma_deg: f64 },
    /// |γ| not a finite number (kept apart from [`SampleError::LeftSynchronism`]: a record holds
    /// finite numbers only, which JSON can write).
    #[error("left synchronous rotation: |γ| on the plateaus is not finite")]
    NonFiniteLibration,
    /// The frequency analysis of ψ on a plateau.
    #[error("NAFF of ψ: {cause}")]
    PlateauNaff {
        #[source]
        cause: RecordedCause,
    },
    /// No line above 100 rad/y in ψ on a plateau.
    #[error("no short-period line of ψ on {span_years:?}")]
    NoShortPeriodLine { span_years: (f64, f64) },
    /// The excited run could not be set up.
    #[error("{cause}")]
    ExcitedSetup {
        #[source]
        cause: RecordedCause,
    },
    /// The excited run failed.
    #[error("excited run: {cause}")]
    ExcitedRun {
        #[source]
        cause: RecordedCause,
    },
    /// The outputs (scale of the polar motion, output series) of the excited run.
    #[error("{cause}")]
    ExcitedOutputs {
        #[source]
        cause: RecordedCause,
    },
    /// The frequency analysis of ψ in the excited run.
    #[error("NAFF of excited ψ: {cause}")]
    ExcitedNaff {
        #[source]
        cause: RecordedCause,
    },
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
    Failed { error: SampleError },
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

impl SampleRecord {
    /// What the sample measured, when it succeeded.
    pub fn outputs(&self) -> Option<&SampleOutputs> {
        match &self.outcome {
            SampleOutcome::Done(o) => Some(o),
            SampleOutcome::Failed { .. } => None,
        }
    }

    /// Why the sample failed, when it did.
    pub fn error(&self) -> Option<&SampleError> {
        match &self.outcome {
            SampleOutcome::Done(_) => None,
            SampleOutcome::Failed { error } => Some(error),
        }
    }
}

/// Days from J2000 of a decimal year.
fn year_to_days(year: f64) -> f64 {
    (year - 2000.0) * DAYS_PER_JULIAN_YEAR
}

/// Sample `index` of the study: draw, validate, run, measure. Never panics on a bad sample: the
/// failure is the record's outcome.
pub fn run_sample<O: OrbitInput + Clone>(ctx: &StudyContext<O>, index: u64) -> SampleRecord {
    let mut rng = sample_rng(ctx.master_seed, ctx.body, index);
    let (inputs, result) = match draw_inputs(&ctx.params, ctx.body, ctx.sampling, &mut rng) {
        Err((inputs, error)) => (
            inputs,
            Err(SampleError::InvalidParameters {
                cause: RecordedCause::of(&error),
            }),
        ),
        Ok((inputs, varied)) => (inputs, measure_sample(ctx, &varied)),
    };
    SampleRecord {
        body: ctx.body,
        index,
        master_seed: ctx.master_seed,
        seed: crate::cache::to_hex(&sample_seed(ctx.master_seed, ctx.body, index)),
        sampling: ctx.sampling,
        inputs,
        outcome: match result {
            Ok(out) => SampleOutcome::Done(out),
            Err(error) => SampleOutcome::Failed { error },
        },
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
    .map_err(|e| SampleError::FullModelRun {
        cause: RecordedCause::of(&e),
    })?;
    let body = ctx.body;
    let mut gamma = [0.0; 2];
    let mut psi = [0.0; 2];
    for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
        let l = span_libration(body, &run.outputs, span).map_err(|e| SampleError::Plateau {
            cause: RecordedCause::of(&e),
        })?;
        gamma[s] = l.amplitude_deg;
        psi[s] = main_line_amplitude(&run.outputs, span, |x| x.tidal_libration_rad * DEG_PER_RAD)?;
    }
    let abs_gamma_deg = 0.5 * (gamma[0] + gamma[1]);
    if !abs_gamma_deg.is_finite() {
        return Err(SampleError::NonFiniteLibration);
    }
    if abs_gamma_deg > MAX_LIBRATION_DEG {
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
    let naff_error = |e| SampleError::PlateauNaff {
        cause: RecordedCause::of(&e),
    };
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
    let signal = Signal::real_at(&t, v).map_err(naff_error)?;
    let spectrum = analyse(
        &signal,
        &NaffOptions {
            max_terms: 3,
            epoch: 0.0,
            ..NaffOptions::default()
        },
    )
    .map_err(naff_error)?;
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
    let outputs_error = |e| SampleError::ExcitedOutputs {
        cause: RecordedCause::of(&e),
    };
    let naff_error = |e| SampleError::ExcitedNaff {
        cause: RecordedCause::of(&e),
    };
    let start = run.final_pass.times_days[0];
    let settings = RunSettings {
        output_every_steps: ctx.plan.output_every_steps,
        ..RunSettings::new(start, start + ctx.plan.excited_days)
    };
    let mut excited_run =
        RotationRun::new(run.model, ctx.orbit.clone(), settings).map_err(|e| SampleError::ExcitedSetup {
            cause: RecordedCause::of(&e),
        })?;
    let excited = excited_run
        .forward(excited_start(run.naive_state), |_| {})
        .map_err(|e| SampleError::ExcitedRun {
            cause: RecordedCause::of(&e),
        })?;
    let polar = PolarMotionScale::from_satellite(varied.satellite(ctx.body)).map_err(outputs_error)?;
    let excited_out =
        output_series(&excited.times_days, &excited.states, &ctx.orbit, &polar).map_err(outputs_error)?;
    let psi: Vec<f64> = excited_out.iter().map(|s| s.tidal_libration_rad).collect();
    let count = psi.len().min(run.outputs.len());
    let reference: Vec<f64> = run.outputs[..count]
        .iter()
        .map(|s| s.tidal_libration_rad)
        .collect();
    let reference_times = &run.final_pass.times_days[..count];
    let signal = Signal::real_at(&excited.times_days, psi).map_err(naff_error)?;
    let spectrum = analyse(
        &signal,
        &NaffOptions {
            max_terms: 12,
            epoch: start,
            ..NaffOptions::default()
        },
    )
    .map_err(naff_error)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::naff::NaffError;
    use crate::params::Uncertain;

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
        let error = SampleError::PlateauNaff {
            cause: RecordedCause::of(&naff),
        };
        assert_eq!(error.to_string(), format!("NAFF of ψ: {naff}"));
        let source = std::error::Error::source(&error).expect("the NAFF error is the source");
        assert_eq!(source.to_string(), naff.to_string());
    }

    #[test]
    fn a_failed_record_reads_back_with_its_typed_error() {
        let params = Parameters::paper_default().unwrap();
        let (inputs, _) = draw_inputs(
            &params,
            Body::Epimetheus,
            Sampling::SplitNormal,
            &mut sample_rng(2, Body::Epimetheus, 0),
        )
        .unwrap();
        for error in [
            SampleError::NoShortPeriodLine {
                span_years: (1998.6, 2001.9),
            },
            SampleError::NoFreeLine,
            SampleError::ExcitedRun {
                cause: RecordedCause("step 12: state not finite".into()),
            },
        ] {
            let record = SampleRecord {
                body: Body::Epimetheus,
                index: 0,
                master_seed: 2,
                seed: crate::cache::to_hex(&sample_seed(2, Body::Epimetheus, 0)),
                sampling: Sampling::SplitNormal,
                inputs,
                outcome: SampleOutcome::Failed { error: error.clone() },
            };
            let line = serde_json::to_string(&record).unwrap();
            let back: SampleRecord = serde_json::from_str(&line).unwrap();
            assert_eq!(back, record, "{line}");
            assert_eq!(back.error(), Some(&error));
            assert!(back.outputs().is_none());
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
            .find(|&k| {
                draw_inputs(
                    &params,
                    Body::Janus,
                    Sampling::Uniform,
                    &mut sample_rng(5, Body::Janus, k),
                )
                .is_err()
            })
            .expect("some draw gives B > C");
        let record = run_sample(&ctx, failing);
        match record.error() {
            Some(error @ SampleError::InvalidParameters { .. }) => {
                assert!(error.to_string().starts_with("parameters invalid: "), "{error}")
            }
            other => panic!("expected invalid parameters, got {other:?}"),
        }
        assert!(record.inputs.b_minus_a_over_c > record.inputs.c_minus_a_over_c);
    }
}
