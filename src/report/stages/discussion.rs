//! The discussion stage (section 4 of the paper): `tab:observ` (inputs echoed), `tab:uncert`,
//! `tab:compobserv` and `fig:errepime` from the regenerated orbit of section 2 and, when
//! available, the numerical rotation results of section 3 (see [`crate::paper::discussion`]).

use super::orbital_summary;
use super::rotation::rotation_summary;
use crate::paper::artifact::Artifact;
use crate::paper::discussion::discussion_artifacts;
use crate::paper::validations::OrbitInputs;
use crate::report::{Context, SectionError};

/// Section function of section 4.
pub fn discussion_stage(ctx: &Context) -> Result<Vec<Artifact>, SectionError> {
    let orbits = OrbitInputs::from_orbital_summary(&orbital_summary(ctx)?)?;
    let rotation = rotation_summary(ctx).map_err(|e| e.to_string());
    let numerical = rotation.as_ref().map_err(String::as_str);
    Ok(discussion_artifacts(&ctx.params, &orbits, numerical)?)
}
