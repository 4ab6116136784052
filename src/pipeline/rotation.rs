//! The rotation stage (section 3 of the paper): the runs of both bodies on the hourly
//! ephemeris (in parallel, one thread per body, a progress bar each), then their analyses
//! ([`crate::paper::rotation`]); its [`RotationSummary`] is what later stages read through
//! [`super::Pipeline::rotation_summary`]. Needs the orbital summary of section 2.

use super::{Pipeline, SectionResult, StageError};
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::paper::rotation::{
    rotation_artifacts, run_body, BodyRotationRuns, RotationSetup, RotationSummary,
};
use crate::params::Body;

/// Artifacts and summary of section 3 with the run settings `setup`.
pub(super) fn compute(
    pipeline: &Pipeline,
    setup: &RotationSetup,
) -> Result<SectionResult<RotationSummary>, StageError> {
    let summary = pipeline.orbital_summary()?;
    let eph = pipeline.hourly_ephemeris()?;
    let model = SaturnSystemModel::from_parameters(pipeline.params())?;
    let run_one = |body: Body| -> Result<BodyRotationRuns, StageError> {
        let bar = pipeline
            .progress()
            .bar(&format!("rotation {}", body.name()), 1000);
        let mut progress = |pass: &'static str, fraction: f64| {
            bar.set_message(pass);
            bar.set_position((fraction * 1000.0).round() as u64);
        };
        let runs = run_body(pipeline.params(), eph, summary, body, setup, &mut progress)?;
        bar.finish_and_clear();
        Ok(runs)
    };
    let (janus, epimetheus) = std::thread::scope(|scope| {
        let janus = scope.spawn(|| run_one(Body::Janus));
        let epimetheus = run_one(Body::Epimetheus);
        (
            janus.join().unwrap_or(Err(StageError::Panicked {
                what: "Janus rotation",
            })),
            epimetheus,
        )
    });
    let runs = [janus?, epimetheus?];
    let (artifacts, rotation) = rotation_artifacts(&runs, eph, &model, summary)?;
    Ok((artifacts, rotation))
}
