//! The discussion stage (section 4 of the paper): `tab:observ` (inputs echoed), `tab:uncert`,
//! `tab:compobserv` and `fig:errepime` from the regenerated orbit of section 2 and, when
//! available, the numerical rotation results of section 3 (see [`crate::paper::discussion`]).
//! Without an orbital summary the orbit-dependent values are owed with the error.

use super::orbital_summary;
use super::rotation::rotation_summary;
use crate::paper::artifact::{Artifact, Section};
use crate::paper::discussion::{discussion_artifacts, observations_artifact, DISCUSSION_ORBIT_LABELS};
use crate::paper::validations::{owed_artifacts, OrbitInputs};
use crate::report::{Context, SectionError};

/// Section function of section 4.
pub fn discussion_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    let summary = match orbital_summary(ctx) {
        Ok(summary) => summary,
        Err(e) => {
            let mut artifacts = vec![observations_artifact(&ctx.params)];
            artifacts.extend(owed_artifacts(
                &DISCUSSION_ORBIT_LABELS,
                Section::Discussion,
                &format!("needs the orbital summary of section 2: {e}"),
            ));
            return Ok(artifacts);
        }
    };
    let orbits = OrbitInputs::from_orbital_summary(&summary)?;
    let rotation = rotation_summary(ctx).map_err(|e| e.to_string());
    let numerical = rotation.as_ref().map_err(String::as_str);
    Ok(discussion_artifacts(&ctx.params, &orbits, numerical)?)
}
