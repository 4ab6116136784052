//! The appendix stages: `fig:cs` (appendix "The Cassini states"), a pure function of the numbers
//! in its caption (see [`crate::paper::cassini_states`]), and `tab:lapla` with `text:laplace`
//! (appendix "Approximation of the mean Laplace Plane", see [`crate::paper::laplace_plane`]).
//!
//! They are two stages because the Laplace plane takes Janus' regenerated mean motion and
//! semi-major axis from section 2, while `fig:cs` needs no orbit at all: the pipeline's own tests
//! run the orbit-free stage alone, with no ephemeris. Without an orbital summary (e.g. an
//! unreadable ephemeris) the Laplace-plane values are owed with the error.

use super::orbital_summary;
use crate::paper::artifact::{Artifact, Section};
use crate::paper::cassini_states::figure_cassini_states_artifact;
use crate::paper::laplace_plane::{laplace_plane_artifacts, LAPLACE_PLANE_LABELS};
use crate::paper::validations::{owed_artifacts, OrbitInputs};
use crate::report::{Context, SectionError};

/// Section function of the orbit-free appendix artifacts: `fig:cs`.
pub fn appendix_stage(_context: &Context) -> Result<Vec<Artifact>, SectionError> {
    Ok(vec![figure_cassini_states_artifact()?])
}

/// Section function of the Laplace-plane appendix: `tab:lapla` and `text:laplace`, from the
/// orbital summary of section 2 (cached by the orbital-motion stage).
pub fn laplace_plane_stage(context: &Context) -> Result<Vec<Artifact>, SectionError> {
    let summary = match orbital_summary(context) {
        Ok(summary) => summary,
        Err(e) => {
            return Ok(owed_artifacts(
                &LAPLACE_PLANE_LABELS,
                Section::Appendix,
                &format!("needs the orbital summary of section 2: {e}"),
            ))
        }
    };
    let orbits = OrbitInputs::from_orbital_summary(&summary)?;
    Ok(laplace_plane_artifacts(&context.params, &orbits)?)
}
