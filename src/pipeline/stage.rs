//! The stages of the pipeline, what each needs, and the [`Registry`] a report runs: the order
//! of a run follows from the needs ([`Registry::run_order`]), and `report --only SECTION`
//! computes the stages of that section and what they need ([`Registry::computable`]), reading
//! the others from the cache. Computes nothing of the paper.

use super::{Pipeline, StageError};
use crate::cache::CacheOutcome;
use crate::paper::artifact::{Artifact, Section};
use serde::Serialize;
use std::collections::BTreeSet;
use std::sync::Arc;
use std::time::Instant;

/// The stages of the paper's pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum StageId {
    /// The inputs of the model: `tab:param` and the orbit source ([`crate::paper::inputs`]).
    Inputs,
    /// Section 2: orbits, NAFF of the elements ([`super::orbital_motion`]).
    OrbitalMotion,
    /// Section 3: the rotation runs and their analyses ([`super::rotation`]).
    Rotation,
    /// Section 3.5: the analytical validations.
    Validations,
    /// Section 4: the discussion.
    Discussion,
    /// Beyond the paper: the full-model uncertainty study ([`super::uncertainty_mc`]).
    UncertaintyMc,
    /// Beyond the paper: (B − A)/C from the observed librations ([`super::inversion`]).
    Inversion,
    /// Appendix: `fig:cs`.
    CassiniStates,
    /// Appendix: the mean Laplace plane.
    LaplacePlane,
}

impl StageId {
    /// Every stage, in the paper's order.
    pub const ALL: [StageId; 9] = [
        StageId::Inputs,
        StageId::OrbitalMotion,
        StageId::Rotation,
        StageId::Validations,
        StageId::Discussion,
        StageId::UncertaintyMc,
        StageId::Inversion,
        StageId::CassiniStates,
        StageId::LaplacePlane,
    ];

    /// Unique name (timings, cache file names, `StageError`).
    pub fn name(self) -> &'static str {
        match self {
            StageId::Inputs => "inputs",
            StageId::OrbitalMotion => "orbital-motion",
            StageId::Rotation => "rotation",
            StageId::Validations => "validations",
            StageId::Discussion => "discussion",
            StageId::UncertaintyMc => "uncertainty-mc",
            StageId::Inversion => "inversion",
            StageId::CassiniStates => "appendix-cassini-states",
            StageId::LaplacePlane => "appendix-laplace-plane",
        }
    }

    /// The stage of a name.
    pub fn from_name(name: &str) -> Option<StageId> {
        StageId::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The paper section it regenerates (`--only` selects on it).
    pub fn section(self) -> Section {
        match self {
            StageId::Inputs => Section::Inputs,
            StageId::OrbitalMotion => Section::OrbitalMotion,
            StageId::Rotation => Section::Rotation,
            StageId::Validations => Section::Validations,
            StageId::Discussion => Section::Discussion,
            StageId::UncertaintyMc | StageId::Inversion => Section::BeyondPaper,
            StageId::CassiniStates | StageId::LaplacePlane => Section::Appendix,
        }
    }

    /// Whether the stage reads the orbits (its cache entry is then keyed by the ephemeris'
    /// identity): every stage but the orbit-free `fig:cs`.
    pub fn reads_ephemeris(self) -> bool {
        !matches!(self, StageId::CassiniStates | StageId::Inputs)
    }

    /// The stages whose results this one reads (through the pipeline).
    pub fn needs(self) -> &'static [StageId] {
        match self {
            StageId::Inputs | StageId::OrbitalMotion | StageId::CassiniStates => &[],
            StageId::Rotation | StageId::UncertaintyMc | StageId::LaplacePlane => &[StageId::OrbitalMotion],
            StageId::Validations | StageId::Discussion => &[StageId::OrbitalMotion, StageId::Rotation],
            StageId::Inversion => &[StageId::OrbitalMotion, StageId::UncertaintyMc],
        }
    }

    /// What the stage computes, in a few words (the first line of a run lists them).
    pub fn summary(self) -> &'static str {
        match self {
            StageId::Inputs => "the inputs of the model (tab:param, the orbit source)",
            StageId::OrbitalMotion => "section 2 (orbits, NAFF of the elements)",
            StageId::Rotation => "section 3 (century rotation runs, ABM10)",
            StageId::Validations => "the analytical validations of section 3.5",
            StageId::Discussion => "the discussion of section 4",
            StageId::UncertaintyMc => "the full-model uncertainty sweep",
            StageId::Inversion => "the inversion of the observed librations",
            StageId::CassiniStates => "the Cassini states of appendix B",
            StageId::LaplacePlane => "the mean Laplace plane of appendix A",
        }
    }
}

/// A stage function outside the paper's stages (e.g. a test's).
pub type StageFn = fn(&Pipeline) -> Result<Vec<Artifact>, StageError>;

/// What a registry entry runs.
#[derive(Debug, Clone, Copy)]
enum StageKind {
    Paper(StageId),
    Function(StageFn),
}

/// One stage of a registry.
#[derive(Debug, Clone, Copy)]
pub struct Stage {
    /// Unique name.
    pub name: &'static str,
    /// The paper section it regenerates.
    pub section: Section,
    kind: StageKind,
}

impl Stage {
    /// What the stage computes ([`StageId::summary`]; a stage function's name).
    pub fn summary(&self) -> &'static str {
        match self.kind {
            StageKind::Paper(id) => id.summary(),
            StageKind::Function(_) => self.name,
        }
    }

    /// The stages this one needs (none for a stage function).
    pub fn needs(&self) -> &'static [StageId] {
        match self.kind {
            StageKind::Paper(id) => id.needs(),
            StageKind::Function(_) => &[],
        }
    }
}

/// The list of stages a report runs.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    stages: Vec<Stage>,
}

/// How a stage's artifacts were obtained.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StageOutcome {
    Computed,
    FromCache,
    /// The cache entry was corrupt and the stage was recomputed.
    RecomputedCorrupt,
    /// Not run (`--only` another section) and not in the cache.
    Skipped,
}

impl From<&CacheOutcome> for StageOutcome {
    fn from(outcome: &CacheOutcome) -> Self {
        match outcome {
            CacheOutcome::Hit => StageOutcome::FromCache,
            CacheOutcome::Computed => StageOutcome::Computed,
            CacheOutcome::RecomputedCorrupt(_) => StageOutcome::RecomputedCorrupt,
        }
    }
}

/// What running one stage gave.
#[derive(Debug, Clone)]
pub struct StageRun {
    pub name: &'static str,
    pub section: Section,
    pub artifacts: Vec<Artifact>,
    pub outcome: StageOutcome,
    /// Wall time of the stage in this run (its needs computed first are counted in theirs).
    pub seconds: f64,
}

impl Registry {
    /// No stage: the report then shows every published value as missing.
    pub fn empty() -> Self {
        Registry { stages: vec![] }
    }

    /// Appends one of the paper's stages.
    pub fn with_stage(mut self, id: StageId) -> Self {
        self.stages.push(Stage {
            name: id.name(),
            section: id.section(),
            kind: StageKind::Paper(id),
        });
        self
    }

    /// Appends a stage function.
    pub fn with(mut self, name: &'static str, section: Section, run: StageFn) -> Self {
        self.stages.push(Stage {
            name,
            section,
            kind: StageKind::Function(run),
        });
        self
    }

    /// Every stage of the paper.
    pub fn paper() -> Self {
        StageId::ALL
            .into_iter()
            .fold(Registry::empty(), Registry::with_stage)
    }

    /// The stages, as registered.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The stages in run order: each after the registered stages it needs, otherwise as
    /// registered (a need outside the registry is computed on demand by the pipeline).
    pub fn run_order(&self) -> Vec<&Stage> {
        let mut order: Vec<&Stage> = Vec::with_capacity(self.stages.len());
        let mut placed: BTreeSet<&str> = BTreeSet::new();
        while order.len() < self.stages.len() {
            let before = order.len();
            for stage in &self.stages {
                let ready = stage.needs().iter().all(|need| {
                    placed.contains(need.name()) || !self.stages.iter().any(|s| s.name == need.name())
                });
                if ready && !placed.contains(stage.name) {
                    placed.insert(stage.name);
                    order.push(stage);
                    break;
                }
            }
            if order.len() == before {
                // The needs of `StageId` have no cycle; a registry cannot add one.
                break;
            }
        }
        order
    }

    /// The stages a run restricted to `only` may compute: those of the section and, through
    /// their needs, the stages they read; `None` without a restriction.
    pub fn computable(&self, only: Option<Section>) -> Option<BTreeSet<&'static str>> {
        let only = only?;
        let mut set = BTreeSet::new();
        let mut pending: Vec<StageId> = vec![];
        for stage in self.stages.iter().filter(|s| s.section == only) {
            set.insert(stage.name);
            pending.extend(stage.needs());
        }
        while let Some(id) = pending.pop() {
            if set.insert(id.name()) {
                pending.extend(id.needs());
            }
        }
        Some(set)
    }

    /// What a run restricted to `only` (every stage when `None`) computes from an empty cache,
    /// in run order: the summaries of the stages of the section and of those they need, as
    /// "a, b and c".
    pub fn plan(&self, only: Option<Section>) -> String {
        let computable = self.computable(only);
        let summaries: Vec<&str> = self
            .run_order()
            .into_iter()
            .filter(|stage| computable.as_ref().is_none_or(|set| set.contains(stage.name)))
            .map(Stage::summary)
            .collect();
        match summaries.split_last() {
            None => "no stage".to_string(),
            Some((last, [])) => last.to_string(),
            Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        }
    }

    /// Runs the stages of `only` (every stage when `None`) on `pipeline` in
    /// [`Registry::run_order`]: their failure fails the run. Then the other stages, whose
    /// results come from the pipeline's memo (computed as a need of a stage that ran) or from the
    /// cache, else are [`StageOutcome::Skipped`] (a failure of such a stage is in the owed
    /// values of the stages that needed it). `on_stage` is called with each stage's name (progress).
    /// The runs are returned in registration order.
    pub fn run(
        &self,
        pipeline: &Pipeline,
        only: Option<Section>,
        on_stage: &dyn Fn(&str),
    ) -> Result<Vec<StageRun>, StageError> {
        let selected = |stage: &Stage| only.is_none_or(|s| s == stage.section);
        let order = self.run_order();
        let mut runs = vec![];
        for stage in order.iter().filter(|s| selected(s)) {
            on_stage(stage.name);
            runs.push(run_stage(stage, pipeline)?);
        }
        for stage in order.iter().filter(|s| !selected(s)) {
            on_stage(stage.name);
            let clock = Instant::now();
            runs.push(run_stage(stage, pipeline).unwrap_or_else(|_| StageRun {
                name: stage.name,
                section: stage.section,
                artifacts: vec![],
                outcome: StageOutcome::Skipped,
                seconds: clock.elapsed().as_secs_f64(),
            }));
        }
        runs.sort_by_key(|r| self.stages.iter().position(|s| s.name == r.name));
        Ok(runs)
    }
}

/// Runs one stage on `pipeline` (or reads it: from the pipeline's memo, or the cache).
fn run_stage(stage: &Stage, pipeline: &Pipeline) -> Result<StageRun, StageError> {
    let clock = Instant::now();
    let (artifacts, outcome) = match stage.kind {
        StageKind::Paper(id) => match pipeline.artifacts(id) {
            Ok(artifacts) => (
                artifacts.to_vec(),
                pipeline
                    .outcome(id)
                    .map_or(StageOutcome::Computed, StageOutcome::from),
            ),
            Err(e) if e.is_not_run(id.name()) => (vec![], StageOutcome::Skipped),
            Err(e) => return Err(e),
        },
        StageKind::Function(_) if !pipeline.may_compute(stage.name) => (vec![], StageOutcome::Skipped),
        StageKind::Function(run) => {
            let artifacts = run(pipeline).map_err(|source| StageError::Stage {
                stage: stage.name,
                source: Arc::new(source),
            })?;
            (artifacts, StageOutcome::Computed)
        }
    };
    Ok(StageRun {
        name: stage.name,
        section: stage.section,
        artifacts,
        outcome,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_lists_only_the_stages_a_restricted_run_computes() {
        let registry = Registry::paper();
        assert_eq!(
            registry.plan(Some(Section::Appendix)),
            "section 2 (orbits, NAFF of the elements), the Cassini states of appendix B and the mean Laplace plane of appendix A"
        );
        assert_eq!(
            registry.plan(Some(Section::Rotation)),
            "section 2 (orbits, NAFF of the elements) and section 3 (century rotation runs, ABM10)"
        );
        let everything = registry.plan(None);
        for id in StageId::ALL {
            assert!(everything.contains(id.summary()), "{everything}");
        }
        assert_eq!(registry.plan(Some(Section::Supplemental)), "no stage");
        assert_eq!(Registry::empty().plan(None), "no stage");
    }

    #[test]
    fn every_stage_runs_after_what_it_needs() {
        let registry = Registry::paper();
        let order: Vec<&str> = registry.run_order().iter().map(|s| s.name).collect();
        assert_eq!(order.len(), StageId::ALL.len());
        for (i, name) in order.iter().enumerate() {
            let id = StageId::from_name(name).unwrap();
            for need in id.needs() {
                let j = order.iter().position(|n| *n == need.name()).unwrap();
                assert!(j < i, "{name} runs before {}", need.name());
            }
        }
        // Registered out of order, the needs still come first.
        let reversed = StageId::ALL
            .into_iter()
            .rev()
            .fold(Registry::empty(), Registry::with_stage);
        let order: Vec<&str> = reversed.run_order().iter().map(|s| s.name).collect();
        let at = |n: &str| order.iter().position(|o| *o == n).unwrap();
        assert!(at("orbital-motion") < at("rotation") && at("rotation") < at("validations"));
    }

    #[test]
    fn only_a_section_computes_it_and_what_it_needs() {
        let set = Registry::paper().computable(Some(Section::Validations)).unwrap();
        assert_eq!(set, BTreeSet::from(["validations", "rotation", "orbital-motion"]),);
        let appendix = Registry::paper().computable(Some(Section::Appendix)).unwrap();
        assert_eq!(
            appendix,
            BTreeSet::from([
                "appendix-cassini-states",
                "appendix-laplace-plane",
                "orbital-motion"
            ])
        );
        assert!(Registry::paper().computable(None).is_none());
    }
}
