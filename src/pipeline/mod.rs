//! The pipeline: the paper's sections run as stages on one [`Pipeline`] value, which owns the
//! parameters, the ephemeris source ([`ephemeris`]), the on-disk cache and every stage's result,
//! memoised in its own field (`OnceLock`, no global state). Stages reach each other through the
//! pipeline: the validations stage asks [`Pipeline::rotation_summary`], which runs (or reads from
//! the cache) the rotation stage once for the whole process. Every number comes from a section
//! function of `crate::paper`; this layer chooses inputs, caches and orders.
//!
//! - [`stage`]: the stages ([`StageId`]), what each needs ([`StageId::needs`]), the
//!   [`Registry`] a report runs and its order, derived from the needs;
//! - [`ephemeris`]: the ephemeris choice and its loaders (built-in, HORIZONS, SPK);
//! - [`error`]: [`StageError`], which keeps the failing module's error as its source;
//! - one file per section stage: [`orbital_motion`] (section 2), [`rotation`] (section 3),
//!   [`analytic_sections`] (3.5, 4, appendices), [`uncertainty_mc`] and [`inversion`] (beyond
//!   the paper);
//! - [`samples`], [`progress`]: parallel study samples, progress bars.
//!
//! One cache layer: each stage's result is one entry of [`crate::cache::Cache`], keyed by the
//! stage name, the ephemeris' identity (digests of its files), the stage's own settings, the
//! parameters and the source fingerprint of the crate; the built-in ephemeris is one more entry.

pub mod analytic_sections;
pub mod ephemeris;
pub mod error;
pub mod inversion;
pub mod orbital_motion;
pub mod progress;
pub mod rotation;
pub mod samples;
pub mod stage;
pub mod uncertainty_mc;

pub use ephemeris::{EphemerisChoice, EphemerisSourceError};
pub use error::{cause_chain, cause_line, StageError};
pub use progress::Progress;
pub use stage::{Registry, Stage, StageId, StageOutcome, StageRun};

use crate::cache::{Cache, CacheOutcome, Lookup};
use crate::ephemeris::SampledEphemeris;
use crate::paper::artifact::Artifact;
use crate::paper::monte_carlo::{SampleRecord, Sampling, StudyContext, StudyPlan};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::paper::rotation::RotationSummary;
use crate::params::{Body, Parameters};
use crate::rotation::spline_orbit::SplineOrbit;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::collections::BTreeSet;
use std::sync::{Arc, OnceLock};

/// A stage's result and how it was obtained.
#[derive(Debug)]
struct Memoised<T> {
    value: T,
    outcome: CacheOutcome,
}

/// A memoised stage: its result, or its failure (shared by every stage that asks).
type Memo<T> = Result<Memoised<T>, Arc<StageError>>;

/// The artifacts of a section and the quantities later sections take from it.
pub type SectionResult<S> = (Vec<Artifact>, S);

/// The paper's computation for one set of inputs. Build it with [`Pipeline::new`], then ask for
/// any stage's result; each is computed (or read from the cache) once.
#[derive(Debug)]
pub struct Pipeline {
    params: Parameters,
    cache: Cache,
    ephemeris: EphemerisChoice,
    progress: Progress,
    mc_samples: u64,
    /// The stages this pipeline may compute (`report --only`); the others are read from the
    /// cache or fail with [`StageError::NotRun`]. `None`: all of them.
    computable: Option<BTreeSet<&'static str>>,
    ephemeris_identity: OnceLock<Result<String, Arc<EphemerisSourceError>>>,
    hourly: OnceLock<Result<SampledEphemeris, Arc<EphemerisSourceError>>>,
    orbital_motion: OnceLock<Memo<SectionResult<OrbitalSummary>>>,
    rotation: OnceLock<Memo<SectionResult<RotationSummary>>>,
    uncertainty_samples: OnceLock<Memo<[Vec<SampleRecord>; 2]>>,
    uncertainty_mc: OnceLock<Memo<Vec<Artifact>>>,
    inversion_grids: OnceLock<Memo<inversion::InversionGrids>>,
    inversion: OnceLock<Memo<Vec<Artifact>>>,
    validations: OnceLock<Memo<Vec<Artifact>>>,
    discussion: OnceLock<Memo<Vec<Artifact>>>,
    cassini_states: OnceLock<Memo<Vec<Artifact>>>,
    inputs: OnceLock<Memo<Vec<Artifact>>>,
    laplace_plane: OnceLock<Memo<Vec<Artifact>>>,
}

impl Pipeline {
    /// A pipeline on `params` and the orbits of `ephemeris`, caching in `cache`; no progress bars
    /// and the default sample count of the uncertainty study
    /// ([`uncertainty_mc::DEFAULT_MC_SAMPLES`]).
    pub fn new(params: Parameters, ephemeris: EphemerisChoice, cache: Cache) -> Self {
        Pipeline {
            params,
            cache,
            ephemeris,
            progress: Progress::hidden(),
            mc_samples: uncertainty_mc::DEFAULT_MC_SAMPLES,
            computable: None,
            ephemeris_identity: OnceLock::new(),
            hourly: OnceLock::new(),
            orbital_motion: OnceLock::new(),
            rotation: OnceLock::new(),
            uncertainty_samples: OnceLock::new(),
            uncertainty_mc: OnceLock::new(),
            inversion_grids: OnceLock::new(),
            inversion: OnceLock::new(),
            validations: OnceLock::new(),
            discussion: OnceLock::new(),
            cassini_states: OnceLock::new(),
            inputs: OnceLock::new(),
            laplace_plane: OnceLock::new(),
        }
    }

    /// The paper's inputs (`data/parameters.toml`) on the built-in ephemeris, with the default
    /// cache directory ([`Cache::default_directory`]).
    pub fn paper_default() -> Result<Self, StageError> {
        Ok(Pipeline::new(
            Parameters::paper_default()?,
            EphemerisChoice::Builtin,
            Cache::in_directory(Cache::default_directory(), false),
        ))
    }

    /// With progress bars.
    pub fn with_progress(mut self, progress: Progress) -> Self {
        self.progress = progress;
        self
    }

    /// With `samples` samples per body in the full-model uncertainty study (`--mc-samples`).
    pub fn with_mc_samples(mut self, samples: u64) -> Self {
        self.mc_samples = samples;
        self
    }

    /// Computing only the stages named in `stages` (`None`: all); the others are read from the
    /// cache when an entry exists.
    pub fn computing_only(mut self, stages: Option<BTreeSet<&'static str>>) -> Self {
        self.computable = stages;
        self
    }

    /// The paper's inputs.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The orbit source.
    pub fn ephemeris(&self) -> &EphemerisChoice {
        &self.ephemeris
    }

    /// The on-disk cache.
    pub fn cache(&self) -> &Cache {
        &self.cache
    }

    /// The progress bars.
    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    /// Samples per body of the full-model uncertainty study.
    pub fn mc_samples(&self) -> u64 {
        self.mc_samples
    }

    /// Whether the stage `name` may be computed by this pipeline (see [`Pipeline::computing_only`]).
    pub fn may_compute(&self, name: &str) -> bool {
        self.computable.as_ref().is_none_or(|set| set.contains(name))
    }

    /// What the caches key the ephemeris by ([`ephemeris::ephemeris_cache_identity`]).
    pub fn ephemeris_identity(&self) -> Result<&str, StageError> {
        let memo = self
            .ephemeris_identity
            .get_or_init(|| ephemeris::ephemeris_cache_identity(&self.ephemeris).map_err(Arc::new));
        memo.as_deref().map_err(|source| self.ephemeris_error(source))
    }

    /// The hourly ephemeris of the pipeline's source ([`ephemeris::hourly_ephemeris`]), loaded
    /// once.
    pub fn hourly_ephemeris(&self) -> Result<&SampledEphemeris, StageError> {
        let memo = self.hourly.get_or_init(|| {
            ephemeris::hourly_ephemeris(&self.ephemeris, &self.cache, &self.params).map_err(Arc::new)
        });
        memo.as_ref().map_err(|source| self.ephemeris_error(source))
    }

    fn ephemeris_error(&self, source: &Arc<EphemerisSourceError>) -> StageError {
        StageError::EphemerisSource {
            choice: self.ephemeris.to_string(),
            source: Arc::clone(source),
        }
    }

    /// Section 2 (stage `orbital-motion`): its artifacts and the orbital summary.
    pub fn orbital_motion(&self) -> Result<&SectionResult<OrbitalSummary>, StageError> {
        self.memoised(StageId::OrbitalMotion, &self.orbital_motion, &(), || {
            orbital_motion::compute(self)
        })
    }

    /// The artifacts of section 2.
    pub fn orbital_motion_artifacts(&self) -> Result<&[Artifact], StageError> {
        Ok(&self.orbital_motion()?.0)
    }

    /// The section-2 quantities later sections take as inputs (regenerated, never published).
    pub fn orbital_summary(&self) -> Result<&OrbitalSummary, StageError> {
        Ok(&self.orbital_motion()?.1)
    }

    /// Section 3 (stage `rotation`): its artifacts and the numerical rotation results.
    pub fn rotation(&self) -> Result<&SectionResult<RotationSummary>, StageError> {
        let setup = crate::paper::rotation::RotationSetup::default();
        self.memoised(StageId::Rotation, &self.rotation, &setup, || {
            rotation::compute(self, &setup)
        })
    }

    /// The artifacts of section 3.
    pub fn rotation_artifacts(&self) -> Result<&[Artifact], StageError> {
        Ok(&self.rotation()?.0)
    }

    /// The numerical rotation results later stages compare with.
    pub fn rotation_summary(&self) -> Result<&RotationSummary, StageError> {
        Ok(&self.rotation()?.1)
    }

    /// The samples of the full-model uncertainty study for both bodies
    /// ([`Pipeline::mc_samples`] each).
    pub fn uncertainty_samples(&self) -> Result<&[Vec<SampleRecord>; 2], StageError> {
        let inputs = uncertainty_mc::SweepInputs::of(self);
        self.memoised(StageId::UncertaintyMc, &self.uncertainty_samples, &inputs, || {
            uncertainty_mc::compute_samples_of_both(self)
        })
    }

    /// The grids of forward runs of the inversion for both bodies (stage `inversion`).
    pub fn inversion_grids(&self) -> Result<&inversion::InversionGrids, StageError> {
        let inputs = ("inversion/v1", inversion::definitions(self));
        self.memoised(StageId::Inversion, &self.inversion_grids, &inputs, || {
            inversion::compute_grids(self)
        })
    }

    /// The context the full-model uncertainty study of `body` shares between its samples: the
    /// pipeline's parameters, the spline of its ephemeris and its orbital summary.
    pub fn study_context(
        &self,
        body: Body,
        master_seed: u64,
        sampling: Sampling,
        plan: StudyPlan,
    ) -> Result<StudyContext<SplineOrbit>, StageError> {
        let summary = self.orbital_summary()?;
        let spline = SplineOrbit::from_ephemeris(self.hourly_ephemeris()?, body)?;
        StudyContext::new(&self.params, body, spline, summary, master_seed, sampling, plan).map_err(
            |source| StageError::Study {
                body: body.name(),
                source,
            },
        )
    }

    /// The artifacts of a stage.
    pub fn artifacts(&self, stage: StageId) -> Result<&[Artifact], StageError> {
        Ok(match stage {
            StageId::Inputs => self.in_process(stage, &self.inputs, || {
                Ok(Memoised {
                    value: vec![crate::paper::inputs::parameters_artifact(
                        &self.params,
                        &self.ephemeris.to_string(),
                    )],
                    outcome: CacheOutcome::Computed,
                })
            })?,
            StageId::OrbitalMotion => &self.orbital_motion()?.0,
            StageId::Rotation => &self.rotation()?.0,
            StageId::Validations => self.memoised(stage, &self.validations, &(), || {
                analytic_sections::validations(self)
            })?,
            StageId::Discussion => self.memoised(stage, &self.discussion, &(), || {
                analytic_sections::discussion(self)
            })?,
            StageId::UncertaintyMc => self.in_process(stage, &self.uncertainty_mc, || {
                Ok(Memoised {
                    value: uncertainty_mc::artifacts(self)?,
                    outcome: CacheOutcome::Computed,
                })
            })?,
            StageId::Inversion => self.in_process(stage, &self.inversion, || {
                Ok(Memoised {
                    value: inversion::artifacts(self)?,
                    outcome: CacheOutcome::Computed,
                })
            })?,
            StageId::CassiniStates => self.memoised(stage, &self.cassini_states, &(), || {
                analytic_sections::cassini_states()
            })?,
            StageId::LaplacePlane => self.memoised(stage, &self.laplace_plane, &(), || {
                analytic_sections::laplace_plane(self)
            })?,
        })
    }

    /// How the result of `stage` was obtained, once it was asked for.
    pub fn outcome(&self, stage: StageId) -> Option<&CacheOutcome> {
        fn of<T>(cell: &OnceLock<Memo<T>>) -> Option<&CacheOutcome> {
            cell.get().and_then(|m| m.as_ref().ok()).map(|m| &m.outcome)
        }
        match stage {
            StageId::Inputs => of(&self.inputs),
            StageId::OrbitalMotion => of(&self.orbital_motion),
            StageId::Rotation => of(&self.rotation),
            StageId::Validations => of(&self.validations),
            StageId::Discussion => of(&self.discussion),
            StageId::UncertaintyMc => of(&self.uncertainty_samples),
            StageId::Inversion => of(&self.inversion_grids),
            StageId::CassiniStates => of(&self.cassini_states),
            StageId::LaplacePlane => of(&self.laplace_plane),
        }
    }

    /// The memoised value of `cell`, or the result of `obtain` stored in it.
    fn in_process<'a, T>(
        &'a self,
        stage: StageId,
        cell: &'a OnceLock<Memo<T>>,
        obtain: impl FnOnce() -> Result<Memoised<T>, StageError>,
    ) -> Result<&'a T, StageError> {
        let memo = match cell.get() {
            Some(memo) => memo,
            None => {
                let result = obtain().map_err(Arc::new);
                cell.get_or_init(|| result)
            }
        };
        match memo {
            Ok(m) => Ok(&m.value),
            Err(source) => Err(StageError::Stage {
                stage: stage.name(),
                source: Arc::clone(source),
            }),
        }
    }

    /// The result of `stage` through the process memo and the disk cache (its one entry, keyed
    /// by the stage name, the ephemeris identity when the stage reads the orbits, `inputs` and the
    /// parameters); computed by
    /// `compute` when absent and the stage may be computed.
    fn memoised<'a, T, I>(
        &'a self,
        stage: StageId,
        cell: &'a OnceLock<Memo<T>>,
        inputs: &I,
        compute: impl FnOnce() -> Result<T, StageError>,
    ) -> Result<&'a T, StageError>
    where
        T: Serialize + DeserializeOwned,
        I: Serialize,
    {
        self.in_process(stage, cell, || {
            let identity = match stage.reads_ephemeris() {
                true => match self.ephemeris_identity() {
                    Ok(identity) => Some(identity),
                    // Unreadable ephemeris files: nothing to key an entry by. The stage runs
                    // uncached (and fails, or owes its orbit-dependent values, naming the file).
                    Err(_) if self.may_compute(stage.name()) => {
                        return Ok(Memoised {
                            value: compute()?,
                            outcome: CacheOutcome::Computed,
                        })
                    }
                    Err(_) => return Err(StageError::NotRun { stage: stage.name() }),
                },
                false => None,
            };
            let key = Cache::key(stage.name(), &(identity, inputs), &self.params)?;
            if !self.may_compute(stage.name()) {
                return match self.cache.load::<T>(&key) {
                    Lookup::Hit(value) => Ok(Memoised {
                        value,
                        outcome: CacheOutcome::Hit,
                    }),
                    Lookup::Miss | Lookup::Corrupt(_) => Err(StageError::NotRun { stage: stage.name() }),
                };
            }
            let (value, outcome) = self.cache.get_or_compute(&key, compute)?;
            Ok(Memoised { value, outcome })
        })
    }
}
