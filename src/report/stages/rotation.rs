//! The rotation stage (section 3 of the paper).

use crate::paper::rotation::RotationSummary;
use crate::report::{Context, SectionError};

/// The numerical rotation results later stages compare with (from the cache of the rotation
/// stage, or computed by it).
pub fn rotation_summary(_ctx: &Context) -> Result<RotationSummary, SectionError> {
    Err("the rotation stage is not wired yet (issue 4)".into())
}
