//! The rotation stage (section 3 of the paper): the runs of both bodies on the hourly
//! ephemeris (in parallel, one thread per body, a progress bar each), then their analyses
//! ([`crate::paper::rotation`]); cached on disk with the [`RotationSummary`] later stages read.

use super::{hourly_ephemeris, orbital_summary};
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::paper::artifact::Artifact;
use crate::paper::rotation::{
    rotation_artifacts, run_body, BodyRotationRuns, RotationSetup, RotationSummary,
};
use crate::params::Body;
use crate::report::{Context, SectionError};

/// Artifacts and summary of section 3, from the cache or computed.
pub fn section_three(ctx: &Context) -> Result<(Vec<Artifact>, RotationSummary), SectionError> {
    let setup = RotationSetup::default();
    let source = ctx.ephemeris.to_string();
    let key = crate::cache::Cache::key(
        "rotation",
        &(super::context_ephemeris_identity(ctx)?.as_str(), &setup),
        &ctx.params,
    )?;
    let (value, _) = ctx
        .cache
        .get_or_compute(&key, || compute_section_three(ctx, &setup, &source))
        .map_err(|e| -> SectionError { e.to_string().into() })?;
    Ok(value)
}

fn compute_section_three(
    ctx: &Context,
    setup: &RotationSetup,
    source: &str,
) -> Result<(Vec<Artifact>, RotationSummary), SectionError> {
    let summary = orbital_summary(ctx)?;
    let eph = hourly_ephemeris(ctx)?;
    let model = SaturnSystemModel::from_parameters(&ctx.params)?;
    let run_one = |body: Body| -> Result<BodyRotationRuns, SectionError> {
        let bar = ctx.progress.bar(&format!("rotation {}", body.name()), 1000);
        let mut progress = |pass: &'static str, fraction: f64| {
            bar.set_message(pass);
            bar.set_position((fraction * 1000.0).round() as u64);
        };
        let runs = run_body(&ctx.params, &eph, &summary, body, setup, &mut progress)?;
        bar.finish_and_clear();
        Ok(runs)
    };
    let (janus, epimetheus) = std::thread::scope(|scope| {
        let janus = scope.spawn(|| run_one(Body::Janus));
        let epimetheus = run_one(Body::Epimetheus);
        (
            janus
                .join()
                .unwrap_or_else(|_| Err("the Janus rotation thread panicked".into())),
            epimetheus,
        )
    });
    let runs = [janus?, epimetheus?];
    let (mut artifacts, rotation) = rotation_artifacts(&runs, &eph, &model, &summary)?;
    for a in artifacts.iter_mut() {
        a.note(format!("Ephemeris: {source}."));
    }
    Ok((artifacts, rotation))
}

/// Section function of section 3.
pub fn rotation_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    Ok(section_three(ctx)?.0)
}

/// The numerical rotation results later stages compare with (from the cache of the rotation
/// stage, or computed by it).
pub fn rotation_summary(ctx: &Context) -> Result<RotationSummary, SectionError> {
    Ok(section_three(ctx)?.1)
}
