//! The stage "Uncertainties from the full model" (`uncertainty-mc`, beyond the paper, beside
//! `tab:uncert` of section 4): the full-model sweep of [`crate::paper::monte_carlo`] for
//! both bodies with the pipeline's N ([`super::Pipeline::mc_samples`], `report --mc-samples N`),
//! in parallel with a progress bar, cached on disk as one entry (the samples); then its
//! artifacts. Needs the orbital summary of section 2 and the hourly ephemeris. The paper's
//! `tab:uncert` cells and the observed γ of `tab:compobserv` are shown beside the results only.

use super::analytic_sections::orbits_or_owed;
use super::samples::{compute_samples, sweep_bar};
use super::{Pipeline, StageError};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::monte_carlo::{
    run_sample, uncertainty_mc_artifacts, SampleRecord, Sampling, ShownBeside, StudyPlan,
};
use crate::params::Body;
use serde::Serialize;

/// Master seed of the report's sweep (any fixed number: the samples are reproducible from it).
pub const REPORT_MASTER_SEED: u64 = 20_090_407;

/// Samples per body of the report's default sweep (see the note of `text:uncertainty_mc` for
/// what this N bounds, and the README for the cost).
pub const DEFAULT_MC_SAMPLES: u64 = 128;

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

/// What the sweep's cache entry depends on besides the ephemeris and the parameters.
#[derive(Debug, Serialize)]
pub(super) struct SweepInputs {
    version: &'static str,
    samples: u64,
    master_seed: u64,
    sampling: Sampling,
    plan: StudyPlan,
}

impl SweepInputs {
    pub(super) fn of(pipeline: &Pipeline) -> Self {
        SweepInputs {
            version: "uncertainty_mc/v2",
            samples: pipeline.mc_samples(),
            master_seed: REPORT_MASTER_SEED,
            sampling: Sampling::SplitNormal,
            plan: StudyPlan::default(),
        }
    }
}

/// The sweeps of both bodies with the pipeline's N samples each.
pub(super) fn compute_samples_of_both(pipeline: &Pipeline) -> Result<[Vec<SampleRecord>; 2], StageError> {
    let samples = pipeline.mc_samples();
    let mut out: [Vec<SampleRecord>; 2] = [vec![], vec![]];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let study = pipeline.study_context(
            body,
            REPORT_MASTER_SEED,
            Sampling::SplitNormal,
            StudyPlan::default(),
        )?;
        let bar = sweep_bar(
            &format!("uncertainty MC {}", body.name()),
            samples,
            pipeline.progress().is_visible(),
        );
        let indices: Vec<u64> = (0..samples).collect();
        out[b] = compute_samples(&indices, &|k| run_sample(&study, k), &bar, &|_| {
            Ok::<(), StageError>(())
        })?;
        bar.finish_and_clear();
    }
    Ok(out)
}

/// The observation the study is held against: the observed γ of each body (an input of
/// `data/parameters.toml`). The paper's analytic intervals are not read here: the report shows
/// `tab:uncert`, with its printed values, beside this section.
fn shown_beside(pipeline: &Pipeline) -> ShownBeside {
    let mut shown = ShownBeside::default();
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let gamma = pipeline.params().observed(body).libration_gamma_deg;
        shown.observed_gamma_deg[b] = Some((gamma.value, gamma.minus, gamma.plus));
    }
    shown
}

/// The artifacts of the stage, from the samples (or owed without section 2).
pub(super) fn artifacts(pipeline: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    let orbits = match orbits_or_owed(pipeline, &UNCERTAINTY_MC_LABELS, Section::Discussion)? {
        Ok(orbits) => orbits,
        Err(owed) => return Ok(owed),
    };
    let records = pipeline.uncertainty_samples()?;
    Ok(uncertainty_mc_artifacts(
        pipeline.params(),
        &orbits,
        records,
        &StudyPlan::default(),
        &shown_beside(pipeline),
    )?)
}
