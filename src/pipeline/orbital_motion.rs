//! The orbital-motion stage (section 2 of the paper): the element analysis of the hourly
//! ephemeris sampled every 3 hours ([`crate::paper::orbital_motion::orbital_motion_artifacts`]),
//! and the held-out interpolation check; its [`OrbitalSummary`] is what later stages read
//! through [`super::Pipeline::orbital_summary`]. Needs no other stage.

use super::ephemeris::{EphemerisChoice, EPHEMERIS_STEP_DAYS};
use super::{Pipeline, SectionResult, StageError};
use crate::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::ephemeris::EphemerisConfig;
use crate::paper::orbital_motion::{
    interpolation_artifact, orbital_motion_artifacts, OrbitalSummary, TermBudget,
};

/// Sampling of the element analysis: 3 hours (the orbital periods are 16.7 h; the NAFF cost
/// grows with the number of samples).
pub const ANALYSIS_STEP_DAYS: f64 = 3.0 / 24.0;

/// Artifacts and summary of section 2, computed on the pipeline's hourly ephemeris.
pub(super) fn compute(pipeline: &Pipeline) -> Result<SectionResult<OrbitalSummary>, StageError> {
    let params = pipeline.params();
    let model = SaturnSystemModel::from_parameters(params)?;
    let bar = pipeline.progress().bar("orbital motion", 3);
    let hourly = pipeline.hourly_ephemeris()?;
    bar.inc(1);
    let stride = (ANALYSIS_STEP_DAYS / hourly.grid().step_days()).round().max(1.0) as usize;
    let (mut artifacts, summary) = orbital_motion_artifacts(hourly, &model, stride, &TermBudget::default())?;
    bar.inc(1);
    if *pipeline.ephemeris() == EphemerisChoice::Builtin {
        // The held-out spline check needs samples finer than the 1 h grid: one year each side
        // of J2000 every 30 min.
        let init = committed_initial_elements()?;
        let fine = EphemerisConfig {
            start_days: -365.25,
            end_days: 365.25,
            output_step_days: EPHEMERIS_STEP_DAYS / 2.0,
            steps_per_output: 2,
        };
        let (fine, _, _) = builtin_ephemeris(params, &init, &fine)?;
        artifacts.push(interpolation_artifact(&fine)?);
    }
    bar.inc(1);
    bar.finish_and_clear();
    Ok((artifacts, summary))
}
