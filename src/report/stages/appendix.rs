//! The appendix stage: `fig:cs` (appendix "The Cassini states"), a pure function of the numbers
//! in its caption (see [`crate::paper::appendix`]), and `tab:lapla` with `text:laplace`
//! (appendix "Approximation of the mean Laplace Plane", see [`crate::paper::laplace_plane`]),
//! which take Janus' regenerated mean motion and semi-major axis from section 2.

use super::orbital_summary;
use crate::paper::appendix::figure_cassini_states_artifact;
use crate::paper::artifact::Artifact;
use crate::paper::laplace_plane::laplace_plane_artifacts;
use crate::paper::validations::OrbitInputs;
use crate::report::{Context, SectionError};

/// Section function of the appendices: `fig:cs`, `tab:lapla`, `text:laplace`.
pub fn appendix_stage(context: &Context) -> Result<Vec<Artifact>, SectionError> {
    let mut artifacts = vec![figure_cassini_states_artifact()?];
    let orbits = OrbitInputs::from_orbital_summary(&orbital_summary(context)?)?;
    artifacts.extend(laplace_plane_artifacts(&context.params, &orbits)?);
    Ok(artifacts)
}
