//! The validations stage (section 3.5 of the paper, "Analytical validations"): `tab:lescassini`,
//! `tab:companafrek`, `tab:compamplibra` from the regenerated orbit of section 2 and, when the
//! rotation stage has produced them, the numerical rotation results of section 3 (see
//! [`crate::paper::validations`]).

use super::orbital_summary;
use super::rotation::rotation_summary;
use crate::paper::artifact::Artifact;
use crate::paper::validations::{validation_artifacts, OrbitInputs};
use crate::report::{Context, SectionError};

/// Section function of section 3.5.
pub fn validations_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    let orbits = OrbitInputs::from_orbital_summary(&orbital_summary(ctx)?)?;
    let rotation = rotation_summary(ctx).map_err(|e| e.to_string());
    let numerical = rotation.as_ref().map_err(String::as_str);
    Ok(validation_artifacts(&ctx.params, &orbits, numerical)?)
}
