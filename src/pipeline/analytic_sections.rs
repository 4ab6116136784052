//! The stages computed by the analytical theory from the results of sections 2 and 3:
//! * `validations` (section 3.5, "Analytical validations"): `tab:lescassini`, `tab:companafrek`,
//!   `tab:compamplibra` ([`crate::paper::validations`]);
//! * `discussion` (section 4): `tab:observ` (inputs echoed), `tab:uncert`, `tab:compobserv`,
//!   `fig:errepime` ([`crate::paper::discussion`]);
//! * `appendix-cassini-states`: `fig:cs` (appendix "The Cassini states",
//!   [`crate::paper::cassini_states`]), a pure function of the numbers of its caption: it needs
//!   no stage, so the pipeline's tests run it alone, with no ephemeris;
//! * `appendix-laplace-plane`: `tab:lapla` and `text:laplace` (appendix "Approximation of the
//!   mean Laplace Plane", [`crate::paper::laplace_plane`]), from Janus' regenerated orbit.
//!
//! Without an orbital summary (e.g. an unreadable ephemeris) the orbit-dependent values are owed
//! with the error's cause chain on one line; without a rotation summary, the numerical columns are.

use super::{cause_line, Pipeline, StageError};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::cassini_states::figure_cassini_states_artifact;
use crate::paper::discussion::{discussion_artifacts, observations_artifact, DISCUSSION_ORBIT_LABELS};
use crate::paper::laplace_plane::{laplace_plane_artifacts, LAPLACE_PLANE_LABELS};
use crate::paper::validations::{
    owed_artifacts, validation_artifacts, NumericalRotation, OrbitInputs, ValidationError, VALIDATION_LABELS,
};
use crate::params::Parameters;

/// The orbit inputs of section 2, or the owed artifacts of `labels` saying why they are missing.
pub(super) fn orbits_or_owed(
    pipeline: &Pipeline,
    labels: &[(&str, &str)],
    section: Section,
) -> Result<Result<OrbitInputs, Vec<Artifact>>, StageError> {
    match pipeline.orbital_summary() {
        Ok(summary) => Ok(Ok(OrbitInputs::from_orbital_summary(summary)?)),
        Err(e) => Ok(Err(owed_artifacts(
            labels,
            section,
            &format!("needs the orbital summary of section 2: {}", cause_line(&e)),
        ))),
    }
}

/// The artifacts of `section` from the orbit of section 2 and the numerical rotation results
/// (their failure owed in the numerical columns); without an orbit, `owed` with the reason.
fn from_orbit_and_rotation(
    pipeline: &Pipeline,
    labels: &[(&str, &str)],
    section: Section,
    artifacts: fn(&Parameters, &OrbitInputs, NumericalRotation) -> Result<Vec<Artifact>, ValidationError>,
    owed: impl FnOnce(Vec<Artifact>) -> Vec<Artifact>,
) -> Result<Vec<Artifact>, StageError> {
    let orbits = match orbits_or_owed(pipeline, labels, section)? {
        Ok(orbits) => orbits,
        Err(missing) => return Ok(owed(missing)),
    };
    let numerical = pipeline.rotation_summary();
    Ok(artifacts(
        pipeline.params(),
        &orbits,
        numerical
            .as_ref()
            .copied()
            .map_err(|e| e as &(dyn std::error::Error + 'static)),
    )?)
}

/// Stage `validations`.
pub(super) fn validations(pipeline: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    from_orbit_and_rotation(
        pipeline,
        &VALIDATION_LABELS,
        Section::Validations,
        validation_artifacts,
        |owed| owed,
    )
}

/// Stage `discussion` (`tab:observ` echoes the inputs, so it is shown even without an orbit).
pub(super) fn discussion(pipeline: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    from_orbit_and_rotation(
        pipeline,
        &DISCUSSION_ORBIT_LABELS,
        Section::Discussion,
        discussion_artifacts,
        |owed| {
            std::iter::once(observations_artifact(pipeline.params()))
                .chain(owed)
                .collect()
        },
    )
}

/// Stage `appendix-cassini-states`: `fig:cs`.
pub(super) fn cassini_states() -> Result<Vec<Artifact>, StageError> {
    Ok(vec![figure_cassini_states_artifact()?])
}

/// Stage `appendix-laplace-plane`: `tab:lapla` and `text:laplace`.
pub(super) fn laplace_plane(pipeline: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    match orbits_or_owed(pipeline, &LAPLACE_PLANE_LABELS, Section::Appendix)? {
        Ok(orbits) => Ok(laplace_plane_artifacts(pipeline.params(), &orbits)?),
        Err(owed) => Ok(owed),
    }
}
