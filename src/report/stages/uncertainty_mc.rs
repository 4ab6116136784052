//! The stage "Uncertainties from the full model" (beyond the paper, beside `tab:uncert` of
//! section 4): the full-model sweep of [`crate::paper::uncertainty_study`] for both bodies with
//! the context's N ([`crate::report::Context::mc_samples`], `report --mc-samples N`), in
//! parallel with a progress bar, cached on disk like the rotation runs; then its artifacts. The
//! paper's `tab:uncert` cells and the observed γ of `tab:compobserv` are read from the
//! published tables for display beside the results only.

use super::{context_ephemeris_identity, hourly_ephemeris, orbital_summary};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::uncertainty_study::{
    run_sample, uncertainty_mc_artifacts, SampleRecord, Sampling, ShownBeside, StudyContext, StudyPlan,
};
use crate::paper::validations::{owed_artifacts, OrbitInputs};
use crate::params::Body;
use crate::report::sweep::{compute_samples, sweep_bar};
use crate::report::{Context, SectionError};
use crate::rotation::spline_orbit::SplineOrbit;

/// Master seed of the report's sweep (any fixed number: the samples are reproducible from it).
pub const REPORT_MASTER_SEED: u64 = 20_090_407;

/// The labels of the stage, for the owed artifacts when section 2 is missing.
pub const UNCERTAINTY_MC_LABELS: [(&str, &str); 2] = [
    (
        "text:uncertainty_mc",
        "Uncertainties from the full model (beyond the paper)",
    ),
    (
        "fig:uncertainty_mc",
        "Uncertainties from the full model: |γ| of Epimetheus",
    ),
];

/// The sweeps of both bodies with N samples each, from the cache or computed.
pub fn report_sweep(ctx: &Context, samples: u64) -> Result<[Vec<SampleRecord>; 2], SectionError> {
    let plan = StudyPlan::default();
    let key = crate::cache::Cache::key(
        "uncertainty-mc",
        &(
            "uncertainty_mc/v1",
            context_ephemeris_identity(ctx)?.as_str(),
            samples,
            REPORT_MASTER_SEED,
            Sampling::SplitNormal,
            &plan,
        ),
        &ctx.params,
    )?;
    let (records, _) = ctx
        .cache
        .get_or_compute(&key, || -> Result<[Vec<SampleRecord>; 2], SectionError> {
            let summary = orbital_summary(ctx)?;
            let eph = hourly_ephemeris(ctx)?;
            let mut out: [Vec<SampleRecord>; 2] = [vec![], vec![]];
            for (b, body) in Body::BOTH.into_iter().enumerate() {
                let spline = SplineOrbit::from_ephemeris(&eph, body)?;
                let study = StudyContext::new(
                    &ctx.params,
                    body,
                    &spline,
                    &summary,
                    REPORT_MASTER_SEED,
                    Sampling::SplitNormal,
                    plan,
                )?;
                let bar = if ctx.progress.is_visible() {
                    sweep_bar(&format!("uncertainty MC {}", body.name()), samples, true)
                } else {
                    indicatif::ProgressBar::hidden()
                };
                let indices: Vec<u64> = (0..samples).collect();
                out[b] = compute_samples(&indices, &|k| run_sample(&study, k), &bar, &|_| Ok(()))?;
                bar.finish_and_clear();
            }
            Ok(out)
        })
        .map_err(|e| -> SectionError { e.to_string().into() })?;
    Ok(records)
}

/// The observation the study is held against: the observed γ of each body (an input of
/// `data/parameters.toml`). The paper's analytic intervals are not read here: the report shows
/// `tab:uncert`, with its printed values, beside this section.
fn shown_beside(ctx: &Context) -> ShownBeside {
    let mut shown = ShownBeside::default();
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let gamma = ctx.params.observed(body).libration_gamma_deg;
        shown.observed_gamma[b] = Some((gamma.value, gamma.minus, gamma.plus));
    }
    shown
}

/// Section function of the stage.
pub fn uncertainty_mc_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    let summary = match orbital_summary(ctx) {
        Ok(summary) => summary,
        Err(e) => {
            return Ok(owed_artifacts(
                &UNCERTAINTY_MC_LABELS,
                Section::Discussion,
                &format!("needs the orbital summary of section 2: {e}"),
            ))
        }
    };
    let orbits = OrbitInputs::from_orbital_summary(&summary)?;
    let records = report_sweep(ctx, ctx.mc_samples)?;
    Ok(uncertainty_mc_artifacts(
        &ctx.params,
        &orbits,
        &records,
        &StudyPlan::default(),
        &shown_beside(ctx),
    )?)
}

/// Samples per body of the report's default sweep (see the note of `text:uncertainty_mc` for
/// what this N bounds, and the README for the cost).
pub const DEFAULT_MC_SAMPLES: u64 = 128;
