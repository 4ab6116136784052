//! The validations stage (section 3.5 of the paper, "Analytical validations"): `tab:lescassini`,
//! `tab:companafrek`, `tab:compamplibra` from the regenerated orbit of section 2 and, when the
//! rotation stage has produced them, the numerical rotation results of section 3 (see
//! [`crate::paper::validations`]). Without an orbital summary (e.g. an unreadable ephemeris) the
//! values are owed with the error.

use super::orbital_summary;
use super::rotation::rotation_summary;
use crate::paper::artifact::{Artifact, Section};
use crate::paper::validations::{owed_artifacts, validation_artifacts, OrbitInputs, VALIDATION_LABELS};
use crate::report::{Context, SectionError};

/// Section function of section 3.5.
pub fn validations_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    let summary = match orbital_summary(ctx) {
        Ok(summary) => summary,
        Err(e) => {
            return Ok(owed_artifacts(
                &VALIDATION_LABELS,
                Section::Validations,
                &format!("needs the orbital summary of section 2: {e}"),
            ))
        }
    };
    let orbits = OrbitInputs::from_orbital_summary(&summary)?;
    let rotation = rotation_summary(ctx).map_err(|e| e.to_string());
    let numerical = rotation.as_ref().map_err(String::as_str);
    Ok(validation_artifacts(&ctx.params, &orbits, numerical)?)
}
