//! [`StageError`]: why a stage of the pipeline failed, with the error of the module that failed
//! kept as its source (rotation, NAFF through the sections, ephemeris readers, cache, …), so that
//! the whole cause chain reaches the command line ([`cause_chain`], from [`crate::error_chain`]). Computes nothing of the
//! paper.

use crate::analytic::AnalyticError;
use crate::cache::{CacheError, CachedComputeError};
use crate::ephemeris::builtin::BuiltinError;
use crate::ephemeris::nbody::NbodyError;
use crate::ephemeris::spline::SplineError;
pub use crate::error_chain::{cause_chain, cause_line};
use crate::paper::monte_carlo::StudyError;
use crate::paper::orbital_motion::OrbitalAnalysisError;
use crate::paper::rotation::RotationSectionError;
use crate::paper::validations::ValidationError;
use crate::params::ParamsError;
use crate::pipeline::ephemeris::EphemerisSourceError;
use std::sync::Arc;

/// Errors of the pipeline's stages; each variant keeps the error it wraps as its source.
#[derive(Debug, thiserror::Error)]
pub enum StageError {
    /// A stage (named) failed; the pipeline memoises the failure and hands this to every stage
    /// that asks for the result.
    #[error("stage `{stage}` failed")]
    Stage {
        stage: &'static str,
        #[source]
        source: Arc<StageError>,
    },
    /// A stage outside the ones this run may compute (`report --only`) has no cache entry.
    #[error("stage `{stage}` not run in this run and not in the cache")]
    NotRun { stage: &'static str },
    /// The parameter file.
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// Reading or building the ephemeris (HORIZONS, SPK, built-in, its span), memoised by the
    /// pipeline for every stage that asks.
    #[error("ephemeris `{choice}`")]
    EphemerisSource {
        choice: String,
        #[source]
        source: Arc<EphemerisSourceError>,
    },
    /// The Saturn-system model of the N-body forces.
    #[error("Saturn-system model of the parameters")]
    Model(#[from] NbodyError),
    /// The built-in N-body ephemeris.
    #[error("built-in ephemeris")]
    Builtin(#[from] BuiltinError),
    /// The spline through the ephemeris.
    #[error("spline of the ephemeris")]
    Spline(#[from] SplineError),
    /// Section 2: the element analysis (NAFF of the elements).
    #[error("orbital-motion analysis")]
    OrbitalMotion(#[from] OrbitalAnalysisError),
    /// Section 3: the rotation runs and their analyses.
    #[error("rotation section")]
    Rotation(#[from] RotationSectionError),
    /// Sections 3.5 and 4 and the Laplace-plane appendix.
    #[error("analytical validations")]
    Validation(#[from] ValidationError),
    /// The closed formulas (the Cassini-states figure).
    #[error("analytical theory")]
    Analytic(#[from] AnalyticError),
    /// The full-model uncertainty study could not be set up for a body.
    #[error("uncertainty study of {body}")]
    Study {
        body: &'static str,
        #[source]
        source: StudyError,
    },
    /// The observation file of the inversion (`data/observations.toml`).
    #[error("observations of the inversion")]
    Observations(#[source] Box<crate::inversion::observations::ObservationsError>),
    /// A worker thread of a stage panicked.
    #[error("the {what} thread panicked")]
    Panicked { what: &'static str },
    /// The on-disk cache.
    #[error(transparent)]
    Cache(#[from] CacheError),
}

impl From<CachedComputeError<StageError>> for StageError {
    fn from(error: CachedComputeError<StageError>) -> Self {
        match error {
            CachedComputeError::Cache(e) => StageError::Cache(e),
            CachedComputeError::Compute(e) => e,
        }
    }
}

impl StageError {
    /// Whether this error says the stage `stage` was not run (`report --only`) and not cached.
    pub fn is_not_run(&self, stage: &str) -> bool {
        match self {
            StageError::NotRun { stage: s } => *s == stage,
            StageError::Stage { stage: s, source } => *s == stage && source.is_not_run(stage),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_names_every_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let horizons = crate::ephemeris_io::horizons::HorizonsError::Io {
            file: "/x/janus.txt".into(),
            source: io,
        };
        let inner = StageError::EphemerisSource {
            choice: "horizons:/x".into(),
            source: Arc::new(EphemerisSourceError::Horizons(horizons)),
        };
        let outer = StageError::Stage {
            stage: "orbital-motion",
            source: Arc::new(inner),
        };
        // The io error's text is part of the HORIZONS line: not repeated.
        assert_eq!(
            cause_chain(&outer),
            "stage `orbital-motion` failed\n  caused by: ephemeris `horizons:/x`\n  caused by: /x/janus.txt: cannot read HORIZONS file: no such file"
        );
        assert!(!outer.is_not_run("orbital-motion"));
        let not_run = StageError::Stage {
            stage: "rotation",
            source: Arc::new(StageError::NotRun { stage: "rotation" }),
        };
        assert!(not_run.is_not_run("rotation"));
    }

    #[test]
    fn a_study_error_reaches_the_command_line_with_its_cause() {
        let naff = crate::naff::NaffError::BadOption {
            name: "max_terms",
            reason: "must be positive".into(),
        };
        let section = RotationSectionError::Naff {
            body: "Janus",
            signal: "λ",
            source: naff,
        };
        let error = StageError::Study {
            body: "Janus",
            source: StudyError::OrbitalFrequencies(section),
        };
        let chain = cause_chain(&error);
        assert!(chain.starts_with("uncertainty study of Janus\n  caused by: orbital frequencies\n  caused by: Janus: frequency analysis of λ"), "{chain}");
        assert!(chain.contains("must be positive"), "{chain}");
    }
}
