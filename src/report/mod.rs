//! The report: runs a [`crate::pipeline::Pipeline`]'s stages, compares what they regenerate
//! with the published numbers and renders the result (`report/index.html`, `report/paper.tex`,
//! figures, CSV tables, `results.json`). It renders; every number comes from a section function
//! of `crate::paper`, run by the pipeline.
//!
//! - the comparison itself (regenerated value vs published value, status per key) is [`crate::comparison`];
//! - [`plots`]: figures as SVG and PNG;
//! - [`render`]: the Tera templates of the HTML page and the LaTeX article;
//! - [`equations`]: the model's equations as MathML and LaTeX, and the references to them in the prose;
//! - [`output`]: `results.json`, CSV, and [`transaction`]: the atomic, locked swap of the report directory;
//! - [`sweep`]: the sharded full-model uncertainty sweep (`report sweep`) on a pipeline;
//! - this module: [`run`] (a registry of stages on a pipeline, then compare and render), and
//!   [`check`] behind `report --check`.

pub mod equations;
pub mod errata;
pub mod invert_sweep;
pub mod item_links;
pub mod latex;
pub mod output;
pub mod paper_tables;
pub mod plots;
pub mod render;
pub mod sweep;
pub mod transaction;

use crate::cache::{Cache, CacheError};
use crate::comparison::golden::{self, ResultsFile};
use crate::comparison::{
    compare_with, status_counts, CompareError, Comparison, ComparisonRow, Reference, Status,
};
use crate::key::{Label, LabelKind, ResultKey};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::published::{load_published_dir, PublishedError};
use crate::params::{Parameters, ParamsError};
use crate::pipeline::{EphemerisChoice, Pipeline, Progress, Registry, StageError, StageOutcome};
use crate::units::Unit;
use serde::Serialize;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The paper section that regenerates a published table or text passage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Owed {
    pub section: Section,
}

/// The section of a published label (`tab:...`) or text passage (`text:<topic>`), from the
/// paper's catalog; `None` for a label the catalog does not know.
pub fn owed_by(label: &str) -> Option<Owed> {
    crate::paper::catalog::entry_of(label).map(|e| Owed { section: e.section })
}

pub use crate::paper::catalog::{PAPER_FIGURES, PAPER_TABLES};

/// Sort rank of a label for display: paper tables in paper order, then text passages, then
/// anything else (alphabetically, by the caller's stable sort).
pub fn display_rank(label: &Label) -> usize {
    PAPER_TABLES
        .iter()
        .position(|l| label == l)
        .unwrap_or(match label.kind() {
            LabelKind::Text => 1000,
            LabelKind::Table | LabelKind::Figure => 2000,
        })
}

/// Display label of a published value's group: the table label, or `text:<topic>` for text values.
pub fn display_label(key: &ResultKey) -> &Label {
    &key.label
}

/// The reason shown for a value whose section did not run.
pub fn owed_reason(label: &str) -> String {
    match owed_by(label) {
        Some(o) => format!(
            "not regenerated in this run: computed by section `{}`",
            o.section.slug()
        ),
        None => "not regenerated: no section computes this label".into(),
    }
}

/// How the report is run (the command-line options of `report`).
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory (`--out`, default `report`).
    pub out_dir: PathBuf,
    /// Published tables (`--published`, default `data/published`).
    pub published_dir: PathBuf,
    /// The tolerance policy (`--tolerances`, default `data/tolerances.toml`).
    pub policy_file: PathBuf,
    /// Parameter file (`--params`); `None` uses the built-in `data/parameters.toml`.
    pub params_file: Option<PathBuf>,
    /// Cache directory (`--cache`); `None` disables the cache.
    pub cache_dir: Option<PathBuf>,
    /// Recompute every stage (`--fresh`).
    pub fresh: bool,
    /// Run only the stages of this section (`--only`); the others are read from the cache when an
    /// entry exists, and reported missing otherwise.
    pub only: Option<Section>,
    /// The orbit source (`--ephemeris`).
    pub ephemeris: EphemerisChoice,
    /// Draw progress bars when on a terminal.
    pub progress: bool,
    /// Try to compile `paper.tex` to `paper.pdf` when `pdflatex` is installed.
    pub build_pdf: bool,
    /// Samples per body of the full-model uncertainty study (`--mc-samples`, default
    /// [`crate::pipeline::uncertainty_mc::DEFAULT_MC_SAMPLES`]).
    pub mc_samples: u64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            out_dir: PathBuf::from("report"),
            published_dir: PathBuf::from("data/published"),
            policy_file: PathBuf::from("data/tolerances.toml"),
            params_file: None,
            cache_dir: Some(Cache::default_directory()),
            fresh: false,
            only: None,
            ephemeris: EphemerisChoice::Builtin,
            progress: true,
            build_pdf: true,
            mc_samples: crate::pipeline::uncertainty_mc::DEFAULT_MC_SAMPLES,
        }
    }
}

/// Errors of a report run; each names the file, stage or template concerned.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error("published tables: {0}")]
    Published(#[from] PublishedError),
    #[error(transparent)]
    Stage(#[from] StageError),
    #[error("comparison: {0}")]
    Compare(#[from] CompareError),
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error(transparent)]
    Render(#[from] render::RenderError),
    #[error(transparent)]
    Output(#[from] output::OutputError),
    #[error(transparent)]
    Transaction(#[from] output::TransactionError),
}

/// Wall time of one step of the run.
#[derive(Debug, Clone, Serialize)]
pub struct StageTiming {
    pub name: String,
    pub seconds: f64,
    pub outcome: Option<StageOutcome>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub rows: Vec<ComparisonRow>,
    /// Listings of the known deviations that match no deviation without a cause any more.
    pub stale_known: Vec<String>,
    /// The rows and the values beyond the paper, as written to `results.json`.
    pub comparison: Comparison,
    pub artifacts: Vec<Artifact>,
    pub timings: Vec<StageTiming>,
    /// Files of the report directory written by this run (relative paths).
    pub written: Vec<PathBuf>,
    /// What happened with `paper.pdf`.
    pub pdf: render::PdfOutcome,
}

/// The code version recorded in `results.json`: crate version and, when the crate was built
/// from a git checkout, its `git describe` (with `+dirty` for uncommitted changes), both fixed
/// at build time by `build.rs` (a run never calls git).
pub fn code_version() -> String {
    let version = env!("CARGO_PKG_VERSION");
    match env!("JE_GIT_DESCRIBE") {
        "" => version.to_string(),
        describe if describe == version => version.to_string(),
        describe => format!("{version} ({describe})"),
    }
}

/// Runs the report: loads the inputs and the published tables, runs (or reads from the cache)
/// every stage of `registry`, compares, renders and writes the report directory atomically.
/// On any error nothing of the previous report is changed.
pub fn run(options: &RunOptions, registry: &Registry) -> Result<RunOutcome, ReportError> {
    let mut timings = vec![];
    let mut clock = Instant::now();
    let lap = |name: &str, timings: &mut Vec<StageTiming>, clock: &mut Instant| {
        let elapsed: Duration = clock.elapsed();
        timings.push(StageTiming {
            name: name.to_string(),
            seconds: elapsed.as_secs_f64(),
            outcome: None,
        });
        *clock = Instant::now();
    };
    let params = match &options.params_file {
        Some(path) => Parameters::from_toml_file(path)?,
        None => Parameters::paper_default()?,
    };
    let published = load_published_dir(&options.published_dir)?;
    // Lock the report directory before any work, so a second run into it is refused at once.
    let mut transaction = output::ReportTransaction::begin(&options.out_dir)?;
    let pipeline = pipeline_of(options, registry, params);
    lap("load inputs", &mut timings, &mut clock);

    let overall = pipeline
        .progress()
        .bar("report stages", registry.stages().len() as u64);
    let stage_runs = registry.run(&pipeline, options.only, &|name| {
        overall.set_message(name.to_string());
        overall.inc(1);
    })?;
    overall.finish_and_clear();
    // The stages' own times replace the lap of the loop.
    clock = Instant::now();
    let (mut artifacts, skipped) = collect_stage_runs(registry, &stage_runs, &mut timings);
    let mut labels: Vec<&Label> = published.iter().map(|p| display_label(&p.key)).collect();
    labels.dedup();
    artifacts.splice(0..0, missing_declarations(options, registry, &labels, &skipped));
    let reference = Reference::new(&published, &options.policy_file)?.with_fitted_ephemeris(matches!(
        pipeline.ephemeris(),
        crate::pipeline::EphemerisChoice::Builtin
    ));
    let comparison = compare_with(&reference, &artifacts)?;
    let stale_known = crate::comparison::stale_known(&reference, &comparison.rows);
    lap("compare", &mut timings, &mut clock);
    let artifacts: Vec<Artifact> = artifacts.into_iter().filter(|a| !a.is_declarations()).collect();

    let meta = render::RunMetadata::now(pipeline.ephemeris(), &code_version());
    let pdf = render::render_report(
        &mut transaction,
        &published,
        &artifacts,
        &comparison,
        &meta,
        options.build_pdf,
    )?;
    lap("render", &mut timings, &mut clock);
    let written = transaction.commit()?;
    lap("write", &mut timings, &mut clock);
    let rows = comparison.rows.clone();
    Ok(RunOutcome {
        rows,
        stale_known,
        comparison,
        artifacts,
        timings,
        written,
        pdf,
    })
}

/// The pipeline of a run: its parameters, ephemeris, stage cache and progress display, computing
/// only the stages `--only` selects (and what they need).
fn pipeline_of(options: &RunOptions, registry: &Registry, params: Parameters) -> Pipeline {
    let cache = match &options.cache_dir {
        Some(dir) => Cache::in_directory(dir, options.fresh),
        None => Cache::disabled(),
    };
    let progress = if options.progress {
        Progress::for_terminal()
    } else {
        Progress::hidden()
    };
    Pipeline::new(params, options.ephemeris.clone(), cache)
        .with_progress(progress)
        .with_mc_samples(options.mc_samples)
        .computing_only(registry.computable(options.only))
}

/// The artifacts of the stage runs in the registry's order, each stage's time added to
/// `timings`, and the names of the stages skipped (not run and not in the cache).
fn collect_stage_runs(
    registry: &Registry,
    stage_runs: &[crate::pipeline::StageRun],
    timings: &mut Vec<StageTiming>,
) -> (Vec<Artifact>, Vec<&'static str>) {
    let mut artifacts = vec![];
    let mut skipped = vec![];
    for stage in registry.stages() {
        let Some(done) = stage_runs.iter().find(|r| r.name == stage.name) else {
            continue;
        };
        if done.outcome == StageOutcome::Skipped {
            skipped.push(stage.name);
        }
        artifacts.extend(done.artifacts.iter().cloned());
        timings.push(StageTiming {
            name: done.name.to_string(),
            seconds: done.seconds,
            outcome: Some(done.outcome.clone()),
        });
    }
    (artifacts, skipped)
}

/// The declarations of what this run could not compute, said so: first, with `--only`, the
/// labels of the `skipped` stages; then the labels whose section has no stage in the registry.
fn missing_declarations(
    options: &RunOptions,
    registry: &Registry,
    labels: &[&Label],
    skipped: &[&'static str],
) -> Vec<Artifact> {
    let mut declarations = vec![];
    if let Some(only) = options.only {
        let mut note = Artifact::declarations("stages not run", only);
        for stage in registry.stages().iter().filter(|s| skipped.contains(&s.name)) {
            for label in labels
                .iter()
                .filter(|l| owed_by(l.as_str()).is_some_and(|o| o.section == stage.section))
            {
                note.owe(
                    label.all_keys(),
                    format!(
                        "stage `{}` not run (--only {}) and not in the cache",
                        stage.name,
                        only.slug()
                    ),
                );
            }
        }
        declarations.push(note);
    }
    let mut absent = Artifact::declarations("sections without a stage", Section::Supplemental);
    for label in labels {
        if let Some(owner) =
            owed_by(label.as_str()).filter(|o| !registry.stages().iter().any(|s| s.section == o.section))
        {
            absent.owe(
                label.all_keys(),
                format!("section `{}` has no stage in this run", owner.section.slug()),
            );
        }
    }
    declarations.push(absent);
    declarations
}

/// One line of the `--check` table: a value outside its tolerance, or missing.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckFailure {
    pub key: String,
    pub published: f64,
    pub regenerated: Option<f64>,
    pub deviation: Option<f64>,
    pub unit: Unit,
    pub tolerance: String,
    /// Why it fails, or the cause that explains it.
    pub reason: String,
}

/// Outcome of `report --check`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CheckReport {
    /// `must` values outside their tolerance with no cause that covers the deviation, or
    /// missing without a reason: the check fails.
    pub failures: Vec<CheckFailure>,
    /// Values outside their tolerance whose cause accounts for the deviation (a finding, shown
    /// in the report): they do not fail the check.
    pub explained: Vec<CheckFailure>,
    /// Regenerated values that moved against the golden snapshot: the check fails.
    pub golden_changes: Vec<golden::Change>,
    /// Deviations without a cause listed in the known deviations at their present value: shown,
    /// not failing.
    pub known_unexplained: Vec<CheckFailure>,
    /// Listings of the known deviations that match no deviation without a cause any more: the
    /// check fails until they are removed.
    pub stale_known: Vec<String>,
}

impl CheckReport {
    /// Process exit code: 1 when a `must` value fails or the snapshot moved, 0 otherwise.
    pub fn exit_code(&self) -> i32 {
        i32::from(
            !self.failures.is_empty() || !self.golden_changes.is_empty() || !self.stale_known.is_empty(),
        )
    }

    /// The table (key, published, regenerated, deviation, tolerance) of `rows`, each followed
    /// by its reason.
    pub fn table(rows: &[CheckFailure]) -> String {
        let mut out = format!(
            "{:<56} {:>16} {:>16} {:>14} {}\n",
            "key", "published", "regenerated", "deviation", "tolerance"
        );
        let number = |v: Option<f64>| v.map(|x| format!("{x:.8e}")).unwrap_or_else(|| "-".into());
        for f in rows {
            out.push_str(&format!(
                "{:<56} {:>16} {:>16} {:>14} {} [{}]\n    {}\n",
                f.key,
                number(Some(f.published)),
                number(f.regenerated),
                number(f.deviation),
                f.tolerance,
                f.unit,
                f.reason
            ));
        }
        out
    }
}

/// The `--check` verdict: rows are judged by [`ComparisonRow::fails_check`]; with a golden
/// snapshot, every regenerated value of `results` must also equal its snapshot value; every
/// listing of the known deviations must still match a deviation without a cause.
pub fn check(
    rows: &[ComparisonRow],
    stale_known: &[String],
    results: Option<&ResultsFile>,
    golden_file: Option<&ResultsFile>,
) -> CheckReport {
    let as_failure = |r: &ComparisonRow| CheckFailure {
        key: r.key.to_string(),
        published: r.published,
        regenerated: r.value,
        deviation: r.abs_dev,
        unit: r.unit,
        tolerance: r.tolerance.clone(),
        reason: r
            .reason
            .as_ref()
            .map(|x| x.text().to_string())
            .unwrap_or_default(),
    };
    let mut report = CheckReport::default();
    for r in rows {
        let caused = r.reason.as_ref().is_some_and(|x| x.is_cause());
        if r.fails_check() {
            report.failures.push(as_failure(r));
        } else if r.known_unexplained.is_some() {
            report.known_unexplained.push(CheckFailure {
                reason: format!(
                    "known, unexplained: {}",
                    r.known_unexplained.as_deref().unwrap_or_default()
                ),
                ..as_failure(r)
            });
        } else if r.status == Status::Deviates && caused {
            report.explained.push(as_failure(r));
        }
    }
    report.stale_known = stale_known.to_vec();
    if let (Some(results), Some(golden_file)) = (results, golden_file) {
        report.golden_changes = golden::diff(golden_file, results);
    }
    report
}

/// Terminal summary: counts by status and the largest relative deviations among judged values.
pub fn summary(rows: &[ComparisonRow], worst: usize) -> String {
    let counts = status_counts(rows);
    let mut out = String::from("status counts:");
    for status in Status::ALL {
        out.push_str(&format!(
            " {} {}",
            status.as_str(),
            counts.get(&status).copied().unwrap_or(0)
        ));
    }
    out.push('\n');
    let mut judged: Vec<&ComparisonRow> = rows
        .iter()
        .filter(|r| r.rel_dev.is_some() && r.status == Status::Deviates)
        .collect();
    judged.sort_by(|a, b| {
        b.rel_dev
            .unwrap_or(0.0)
            .abs()
            .total_cmp(&a.rel_dev.unwrap_or(0.0).abs())
    });
    if judged.is_empty() {
        out.push_str("no value outside its tolerance\n");
    } else {
        out.push_str("largest relative deviations outside tolerance:\n");
        for r in judged.into_iter().take(worst) {
            out.push_str(&format!(
                "  {:<52} rel {:+.3e}  ({}, {})\n",
                r.key,
                r.rel_dev.unwrap_or(0.0),
                r.status.as_str(),
                r.class
            ));
        }
    }
    out
}

/// The default cache directory, for the binary: `.cache/` in the project root above the current
/// directory, else the user's cache directory (see [`Cache::default_directory`]).
pub fn default_cache_dir() -> PathBuf {
    Cache::default_directory()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_published_label_is_owed_by_a_section() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
        let published = load_published_dir(dir).unwrap();
        for p in published.iter() {
            let label = display_label(&p.key);
            assert!(owed_by(label.as_str()).is_some(), "{label} has no owning section");
            if label.is_table() {
                assert!(
                    display_rank(label) < PAPER_TABLES.len(),
                    "{label} missing from PAPER_TABLES"
                );
            }
        }
        for (label, _) in PAPER_FIGURES {
            assert!(owed_by(label).is_some(), "{label}");
        }
    }
}
