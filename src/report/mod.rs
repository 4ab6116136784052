//! The report: runs the paper's sections, compares what they regenerate with the published
//! numbers and renders the result (`report/index.html`, `report/paper.tex`, figures, CSV tables,
//! `results.json`). It orchestrates and renders; every number comes from a section function of
//! `crate::paper`.
//!
//! - [`compare`]: regenerated value vs published value, status per key;
//! - [`plots`]: figures as SVG and PNG;
//! - [`render`]: the Tera templates of the HTML page and the LaTeX article;
//! - [`output`]: `results.json`, CSV, and [`transaction`]: the atomic, locked swap of the report directory;
//! - this module: the [`Context`] handed to sections, the [`Registry`] of stages, the
//!   [`run`] pipeline, and [`check`] behind `report --check`.

pub mod compare;
pub mod output;
pub mod paper_tables;
pub mod plots;
pub mod render;
pub mod stages;
pub mod sweep;
pub mod transaction;

use crate::cache::{Cache, CacheError, CacheKey, Lookup};
use crate::comparison::golden::{self, ResultsFile};
use crate::comparison::{
    compare_with, status_counts, CompareError, Comparison, ComparisonRow, Reference, Status,
};
use crate::paper::artifact::{Artifact, Section};
use crate::paper::published::{load_published_dir, PublishedError};
use crate::params::{Parameters, ParamsError};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::str::FromStr;
use std::time::{Duration, Instant};

/// Where the orbits of Janus and Epimetheus come from (`--ephemeris`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EphemerisChoice {
    /// The crate's own N-body integration (the default).
    Builtin,
    /// A JPL HORIZONS vector table (text file).
    Horizons(PathBuf),
    /// A JPL SPK kernel (binary `.bsp`).
    Spk(PathBuf),
}

/// A `--ephemeris` argument that is not `builtin`, `horizons:PATH` or `spk:PATH`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid ephemeris `{given}`: expected builtin, horizons:PATH or spk:PATH")]
pub struct EphemerisChoiceError {
    pub given: String,
}

impl FromStr for EphemerisChoice {
    type Err = EphemerisChoiceError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let error = || EphemerisChoiceError {
            given: text.to_string(),
        };
        if text == "builtin" {
            return Ok(EphemerisChoice::Builtin);
        }
        let (kind, path) = text.split_once(':').ok_or_else(error)?;
        if path.is_empty() {
            return Err(error());
        }
        match kind {
            "horizons" => Ok(EphemerisChoice::Horizons(PathBuf::from(path))),
            "spk" => Ok(EphemerisChoice::Spk(PathBuf::from(path))),
            _ => Err(error()),
        }
    }
}

impl fmt::Display for EphemerisChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EphemerisChoice::Builtin => f.write_str("builtin"),
            EphemerisChoice::Horizons(p) => write!(f, "horizons:{}", p.display()),
            EphemerisChoice::Spk(p) => write!(f, "spk:{}", p.display()),
        }
    }
}

/// Progress reporting handed to sections: indicatif bars on a terminal, nothing otherwise
/// (not a TTY, or `CI=true`).
#[derive(Debug, Clone)]
pub struct Progress {
    bars: Option<MultiProgress>,
}

impl Progress {
    /// Bars on stderr when it is a terminal and `CI` is not `true`.
    pub fn for_terminal() -> Self {
        let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
        if ci || !std::io::stderr().is_terminal() {
            Self::hidden()
        } else {
            Progress {
                bars: Some(MultiProgress::with_draw_target(ProgressDrawTarget::stderr())),
            }
        }
    }

    /// No bars.
    pub fn hidden() -> Self {
        Progress { bars: None }
    }

    /// Whether bars are drawn.
    pub fn is_visible(&self) -> bool {
        self.bars.is_some()
    }

    /// A bar of `total_steps` steps named `stage` (hidden when progress is hidden). Finish it
    /// with `finish_and_clear` or `finish_with_message`.
    pub fn bar(&self, stage: &str, total_steps: u64) -> ProgressBar {
        match &self.bars {
            None => ProgressBar::hidden(),
            Some(multi) => {
                let bar = multi.add(ProgressBar::new(total_steps));
                let style =
                    ProgressStyle::with_template("{prefix:>24} [{bar:30}] {pos}/{len} {elapsed} {msg}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar())
                        .progress_chars("=> ");
                bar.set_style(style);
                bar.set_prefix(stage.to_string());
                bar
            }
        }
    }
}

/// Everything a section function may use.
#[derive(Debug, Clone)]
pub struct Context {
    /// The paper's inputs (validated).
    pub params: Parameters,
    /// The stage cache (for long intermediate computations: ephemeris, rotation runs, NAFF).
    pub cache: Cache,
    /// The orbit source.
    pub ephemeris: EphemerisChoice,
    /// Progress bars.
    pub progress: Progress,
    /// Samples per body of the full-model uncertainty study (`--mc-samples`).
    pub mc_samples: u64,
}

/// Error type of section functions: any error, so sections can use `?` on their own error types.
pub type SectionError = Box<dyn std::error::Error + Send + Sync>;

/// A section function: regenerates the artifacts of one stage.
pub type SectionFn = fn(&Context) -> Result<Vec<Artifact>, SectionError>;

/// One stage of the report: a named section function.
#[derive(Debug, Clone, Copy)]
pub struct Stage {
    /// Unique name (used in timings and cache file names).
    pub name: &'static str,
    /// The paper section it regenerates (`--only` selects on it).
    pub section: Section,
    /// The function.
    pub run: SectionFn,
}

/// The ordered list of stages the report runs.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    stages: Vec<Stage>,
}

impl Registry {
    /// No stage: the report then shows every published value as missing.
    pub fn empty() -> Self {
        Registry { stages: vec![] }
    }

    /// Appends a stage (sections join one line at a time in [`Registry::paper`]).
    pub fn with(mut self, name: &'static str, section: Section, run: SectionFn) -> Self {
        self.stages.push(Stage { name, section, run });
        self
    }

    /// The stages of the paper that exist so far.
    pub fn paper() -> Self {
        Registry::empty()
            .with(
                "orbital-motion",
                Section::OrbitalMotion,
                stages::orbital_motion::orbital_motion_stage,
            )
            .with("rotation", Section::Rotation, stages::rotation::rotation_stage)
            .with(
                "validations",
                Section::Validations,
                stages::validations::validations_stage,
            )
            .with(
                "discussion",
                Section::Discussion,
                stages::discussion::discussion_stage,
            )
            .with(
                "uncertainty-mc",
                Section::Discussion,
                stages::uncertainty_mc::uncertainty_mc_stage,
            )
            .with(
                "appendix-cassini-states",
                Section::Appendix,
                stages::appendix::appendix_stage,
            )
            .with(
                "appendix-laplace-plane",
                Section::Appendix,
                stages::appendix::laplace_plane_stage,
            )
    }

    /// The stages, in run order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }
}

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
pub fn display_rank(label: &str) -> usize {
    PAPER_TABLES
        .iter()
        .position(|l| *l == label)
        .unwrap_or(if label.starts_with("text:") { 1000 } else { 2000 })
}

/// Display label of a published value's group: the table label, or `text:<topic>` for text values.
pub fn display_label(key: &str) -> &str {
    key.split('/').next().unwrap_or(key)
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
    /// [`stages::uncertainty_mc::DEFAULT_MC_SAMPLES`]).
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
            mc_samples: stages::uncertainty_mc::DEFAULT_MC_SAMPLES,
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
    #[error("stage `{stage}` failed: {source}")]
    Stage { stage: String, source: SectionError },
    #[error("comparison: {0}")]
    Compare(#[from] CompareError),
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error(transparent)]
    Render(#[from] render::RenderError),
    #[error(transparent)]
    Output(#[from] output::OutputError),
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

/// Identity of the running program for cache keys: SHA-256 of the executable, so that any
/// change of code invalidates the stage entries (the crate version alone would not).
fn executable_fingerprint() -> String {
    std::env::current_exe()
        .ok()
        .and_then(|p| std::fs::read(p).ok())
        .map(|bytes| crate::cache::sha256_hex(&bytes))
        .unwrap_or_else(|| "unknown-executable".into())
}

/// Inputs of a stage's cache key besides the parameters.
#[derive(Serialize)]
struct StageKeyInputs<'a> {
    ephemeris: &'a EphemerisChoice,
    /// The digests of the ephemeris' input files ([`stages::ephemeris_cache_identity`]), or why
    /// they cannot be read (then a stage that needs them fails naming the file).
    ephemeris_contents: &'a str,
    executable: &'a str,
    /// The study's N, for the stage of the full-model uncertainty study only.
    #[serde(skip_serializing_if = "Option::is_none")]
    mc_samples: Option<u64>,
}

fn run_stage(
    stage: &Stage,
    context: &Context,
    key: &CacheKey,
    options: &RunOptions,
) -> Result<(Vec<Artifact>, StageOutcome), ReportError> {
    let selected = options.only.is_none_or(|s| s == stage.section);
    let lookup = context.cache.load::<Vec<Artifact>>(key);
    match (lookup, selected) {
        (Lookup::Hit(artifacts), _) => Ok((artifacts, StageOutcome::FromCache)),
        (Lookup::Miss, false) | (Lookup::Corrupt(_), false) => Ok((vec![], StageOutcome::Skipped)),
        (lookup, true) => {
            let artifacts = (stage.run)(context).map_err(|source| ReportError::Stage {
                stage: stage.name.to_string(),
                source,
            })?;
            context.cache.store(key, &artifacts)?;
            let outcome = if matches!(lookup, Lookup::Corrupt(_)) {
                StageOutcome::RecomputedCorrupt
            } else {
                StageOutcome::Computed
            };
            Ok((artifacts, outcome))
        }
    }
}

/// Runs the report: loads the inputs and the published tables, runs (or reads from the cache)
/// every stage of `registry`, compares, renders and writes the report directory atomically.
/// On any error nothing of the previous report is changed.
pub fn run(options: &RunOptions, registry: &Registry) -> Result<RunOutcome, ReportError> {
    let mut timings = vec![];
    let mut clock = Instant::now();
    let mut lap = |name: &str, outcome: Option<StageOutcome>, timings: &mut Vec<StageTiming>| {
        let elapsed: Duration = clock.elapsed();
        timings.push(StageTiming {
            name: name.to_string(),
            seconds: elapsed.as_secs_f64(),
            outcome,
        });
        clock = Instant::now();
    };
    let params = match &options.params_file {
        Some(path) => Parameters::from_toml_file(path)?,
        None => Parameters::paper_default()?,
    };
    let published = load_published_dir(&options.published_dir)?;
    // Lock the report directory before any work, so a second run into it is refused at once.
    let mut transaction = output::ReportTransaction::begin(&options.out_dir)?;
    let cache = match &options.cache_dir {
        Some(dir) => Cache::in_directory(dir, options.fresh),
        None => Cache::disabled(),
    };
    let progress = if options.progress {
        Progress::for_terminal()
    } else {
        Progress::hidden()
    };
    let context = Context {
        params,
        cache,
        ephemeris: options.ephemeris.clone(),
        progress,
        mc_samples: options.mc_samples,
    };
    lap("load inputs", None, &mut timings);

    let fingerprint = executable_fingerprint();
    let ephemeris_contents =
        stages::ephemeris_cache_identity(&context.ephemeris).unwrap_or_else(|e| format!("unreadable: {e}"));
    let overall = context
        .progress
        .bar("report stages", registry.stages().len() as u64);
    let mut artifacts = vec![];
    let mut skipped = vec![];
    for stage in registry.stages() {
        overall.set_message(stage.name);
        let inputs = StageKeyInputs {
            ephemeris: &context.ephemeris,
            ephemeris_contents: &ephemeris_contents,
            executable: &fingerprint,
            mc_samples: (stage.name == "uncertainty-mc").then_some(context.mc_samples),
        };
        let key = Cache::key(stage.name, &inputs, &context.params)?;
        let (stage_artifacts, outcome) = run_stage(stage, &context, &key, options)?;
        if outcome == StageOutcome::Skipped {
            skipped.push(stage.name);
        }
        artifacts.extend(stage_artifacts);
        lap(stage.name, Some(outcome), &mut timings);
        overall.inc(1);
    }
    overall.finish_and_clear();
    let mut labels: Vec<&str> = published.iter().map(|p| display_label(&p.key)).collect();
    labels.dedup();
    // Labels whose section has no stage in this registry: missing, and said so.
    let mut absent = Artifact::new("skipped", "sections without a stage", Section::Supplemental);
    for label in &labels {
        if let Some(owner) =
            owed_by(label).filter(|o| !registry.stages().iter().any(|s| s.section == o.section))
        {
            absent.owe(
                format!("{label}/"),
                format!("section `{}` has no stage in this run", owner.section.slug()),
            );
        }
    }
    artifacts.insert(0, absent);
    if let Some(only) = options.only {
        let mut note = Artifact::new("skipped", "stages not run", only);
        for stage in registry.stages().iter().filter(|s| skipped.contains(&s.name)) {
            for label in labels
                .iter()
                .filter(|l| owed_by(l).is_some_and(|o| o.section == stage.section))
            {
                note.owe(
                    format!("{label}/"),
                    format!(
                        "stage `{}` not run (--only {}) and not in the cache",
                        stage.name,
                        only.slug()
                    ),
                );
            }
        }
        artifacts.insert(0, note);
    }
    let reference = Reference::new(&published, &options.policy_file)?;
    let comparison = compare_with(&reference, &artifacts)?;
    lap("compare", None, &mut timings);
    let artifacts: Vec<Artifact> = artifacts.into_iter().filter(|a| a.label != "skipped").collect();

    let meta = render::RunMetadata::now(&context.ephemeris, &code_version());
    let pdf = render::render_report(
        &mut transaction,
        &published,
        &artifacts,
        &comparison,
        &meta,
        options.build_pdf,
    )?;
    lap("render", None, &mut timings);
    let written = transaction.commit()?;
    lap("write", None, &mut timings);
    let rows = comparison.rows.clone();
    Ok(RunOutcome {
        rows,
        comparison,
        artifacts,
        timings,
        written,
        pdf,
    })
}

/// One line of the `--check` table: a value outside its tolerance, or missing.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckFailure {
    pub key: String,
    pub published: f64,
    pub regenerated: Option<f64>,
    pub deviation: Option<f64>,
    pub unit: String,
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
    /// `should` values outside their tolerance without a cause: shown, not failing.
    pub unexplained_should: Vec<CheckFailure>,
    /// Regenerated values that moved against the golden snapshot: the check fails.
    pub golden_changes: Vec<golden::Change>,
}

impl CheckReport {
    /// Process exit code: 1 when a `must` value fails or the snapshot moved, 0 otherwise.
    pub fn exit_code(&self) -> i32 {
        i32::from(!self.failures.is_empty() || !self.golden_changes.is_empty())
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
/// snapshot, every regenerated value of `results` must also equal its snapshot value.
pub fn check(
    rows: &[ComparisonRow],
    results: Option<&ResultsFile>,
    golden_file: Option<&ResultsFile>,
) -> CheckReport {
    let as_failure = |r: &ComparisonRow| CheckFailure {
        key: r.key.to_string(),
        published: r.published,
        regenerated: r.value,
        deviation: r.abs_dev,
        unit: r.unit.clone(),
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
        } else if r.status == Status::Deviates && caused {
            report.explained.push(as_failure(r));
        } else if r.status == Status::Deviates {
            report.unexplained_should.push(as_failure(r));
        }
    }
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
    fn ephemeris_choice_parses_and_prints_back() {
        for text in ["builtin", "horizons:data/j.txt", "spk:/tmp/sat.bsp"] {
            assert_eq!(text.parse::<EphemerisChoice>().unwrap().to_string(), text);
        }
        assert_eq!(
            "spk:x".parse::<EphemerisChoice>().unwrap(),
            EphemerisChoice::Spk("x".into())
        );
        for bad in ["", "horizons:", "jpl:x", "built-in"] {
            assert!(bad.parse::<EphemerisChoice>().is_err(), "{bad}");
        }
    }

    #[test]
    fn every_published_label_is_owed_by_a_section() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
        let published = load_published_dir(dir).unwrap();
        for p in published.iter() {
            let label = display_label(&p.key);
            assert!(owed_by(label).is_some(), "{label} has no owning section");
            if label.starts_with("tab:") {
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
