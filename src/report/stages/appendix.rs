//! The appendix stage: `fig:cs` (appendix "The Cassini states"), a pure function of the numbers
//! in its caption (see [`crate::paper::appendix`]).

use crate::paper::appendix::figure_cassini_states_artifact;
use crate::paper::artifact::Artifact;
use crate::report::{Context, SectionError};

/// Section function of the appendices: the artifacts that exist so far (`fig:cs`).
pub fn appendix_stage(_context: &Context) -> Result<Vec<Artifact>, SectionError> {
    Ok(vec![figure_cassini_states_artifact()?])
}
