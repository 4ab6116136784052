//! The stage "The moments of inertia from the observed librations" (`inversion`, beyond the
//! paper): the grid of full-model forward runs of [`crate::inversion::grid`] for both bodies
//! (in parallel, cached on disk as one entry), then the posteriors and the artifacts of
//! [`crate::paper::inversion`]. Needs the orbital summary of section 2, the hourly ephemeris,
//! and the samples of the `uncertainty-mc` stage (the prior sweep it reweights as a check).

use super::analytic_sections::orbits_or_owed;
use super::samples::sweep_bar;
use super::{Pipeline, StageError};
use crate::inversion::grid::{run_unit, GridDefinition, UnitRecord, INVERSION_MASTER_SEED};
use crate::inversion::observations::Observations;
use crate::paper::artifact::{Artifact, Section};
use crate::paper::inversion::{inversion_artifacts, INVERSION_LABELS};
use crate::paper::monte_carlo::Sampling;
use crate::params::Body;
use rayon::prelude::*;

/// The grids of both bodies (definition and one record per unit, in unit order).
pub type InversionGrids = [(GridDefinition, Vec<UnitRecord>); 2];

/// The report's grid definitions (what the stage's cache entry depends on, with the ephemeris
/// and the parameters).
pub(super) fn definitions(pipeline: &Pipeline) -> [GridDefinition; 2] {
    Body::BOTH.map(|body| GridDefinition::default_for(pipeline.params(), body, INVERSION_MASTER_SEED))
}

/// Runs every unit of both grids.
pub(super) fn compute_grids(pipeline: &Pipeline) -> Result<InversionGrids, StageError> {
    let defs = definitions(pipeline);
    let mut out: Vec<(GridDefinition, Vec<UnitRecord>)> = vec![];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let ctx = pipeline.study_context(body, INVERSION_MASTER_SEED, Sampling::SplitNormal, defs[b].plan)?;
        let def = defs[b].clone();
        let bar = sweep_bar(
            &format!("inversion grid {}", body.name()),
            def.units(),
            pipeline.progress().is_visible(),
        );
        let records: Vec<UnitRecord> = (0..def.units())
            .into_par_iter()
            .map(|u| {
                let r = run_unit(&ctx, &def, u);
                bar.inc(1);
                r
            })
            .collect();
        bar.finish_and_clear();
        out.push((def, records));
    }
    let janus = out.remove(0);
    Ok([janus, out.remove(0)])
}

/// The artifacts of the stage (owed without section 2).
pub(super) fn artifacts(pipeline: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    let orbits = match orbits_or_owed(pipeline, &INVERSION_LABELS, Section::Discussion)? {
        Ok(orbits) => orbits,
        Err(owed) => return Ok(owed),
    };
    let observations = Observations::paper_default().map_err(|e| StageError::Observations(Box::new(e)))?;
    let grids = pipeline.inversion_grids()?;
    let sweeps = pipeline.uncertainty_samples()?;
    Ok(inversion_artifacts(
        pipeline.params(),
        &orbits,
        &observations,
        grids,
        sweeps,
    ))
}
