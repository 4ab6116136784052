//! Rendering of the report: the view of every published table (regenerated beside published,
//! deviation, tolerance, status), the scoreboard, the figures, and the two Tera templates
//! `templates/index.html.tera` (self-contained HTML page, inline SVG) and
//! `templates/paper.tex.tera` (LaTeX article, PNG figures; special characters escaped by the
//! `latex` filter). Also the optional PDF build when `latexmk` or `pdflatex` is installed.
//!
//! Which labels are shown, in what order and section, and which notes are still to be shown,
//! is arranged by the child module `render/layout.rs`; this file builds each item from it.
//!
//! Only `index.html` carries the run's date and host; the CSV tables and `results.json` are
//! functions of the inputs alone.

use super::errata::errata_of;
pub use super::errata::ErratumView;
use super::item_links::{ItemTarget, ItemTargets};
pub use super::latex::latex_escape;
use super::latex::{label_filter, latex_filter, target_filter};
use super::output::{
    comparison_csv, file_stem, results_json, rows_csv, CsvComparisonRow, OutputError, ReportTransaction,
};
pub use super::paper_tables::reason_text;
use super::paper_tables::{
    display_name, paper_table_view, printed_text, view_title, OwnRows, PaperTableView, TableCounts,
};
use super::plots::{self, PlotError};
use super::{owed_reason, PAPER_FIGURES};
use crate::comparison::{Comparison, ComparisonRow};
use crate::key::{Label, ResultKey};
use crate::paper::artifact::{Artifact, Section, TableRows};
use crate::paper::catalog;
use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue};
use crate::pipeline::EphemerisChoice;
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

mod deviations;
mod layout;
use deviations::deviation_views;
pub use deviations::DeviationView;
use layout::{labels_in_order, section_index, section_of, values_by_label, ShownNotes, ValuesByLabel};

const INDEX_TEMPLATE: &str = include_str!("../../templates/index.html.tera");
const PAPER_TEMPLATE: &str = include_str!("../../templates/paper.tex.tera");
const SECTIONS_TEXT: &str = include_str!("../../templates/sections.toml");

/// Errors of rendering; each names the template or figure.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// `templates/sections.toml` does not parse.
    #[error("template templates/sections.toml: {0}")]
    Sections(#[source] toml::de::Error),
    /// Tera refused or failed to render a template (the message shows Tera's causes too).
    #[error("template {template}: {}", crate::error_chain::cause_line(source))]
    Template {
        template: &'static str,
        #[source]
        source: tera::Error,
    },
    /// The shared table partials.
    #[error(transparent)]
    TablePartials(#[from] super::paper_tables::TableTemplateError),
    /// `templates/equations.toml` is invalid.
    #[error(transparent)]
    Equations(#[from] super::equations::EquationError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Transaction(#[from] super::output::TransactionError),
}

/// What became of `paper.pdf`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PdfOutcome {
    /// Built with the named program.
    Built(String),
    /// Neither `latexmk` nor `pdflatex` is installed.
    NoLatex,
    /// The PDF build was not asked for.
    Disabled,
    /// LaTeX failed; the end of its log says why.
    Failed { program: String, log_tail: String },
}

/// Run facts shown in `index.html` only (and the two recorded in `results.json`).
#[derive(Debug, Clone, Serialize)]
pub struct RunMetadata {
    pub ephemeris: String,
    pub code_version: String,
    pub generated_at_utc: String,
    pub host: String,
}

/// Civil date of a count of days since 1970-01-01 (proleptic Gregorian).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = (if mp < 10 { mp + 3 } else { mp - 9 }) as u32;
    (yoe + era * 400 + i64::from(month <= 2), month, day)
}

impl RunMetadata {
    /// Metadata of a run starting now.
    pub fn now(ephemeris: &EphemerisChoice, code_version: &str) -> Self {
        let seconds = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs() as i64)
            .unwrap_or(0);
        let (y, m, d) = civil_from_days(seconds.div_euclid(86_400));
        let s = seconds.rem_euclid(86_400);
        let host = std::fs::read_to_string("/etc/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .map(|h| h.trim().to_string())
            .filter(|h| !h.is_empty())
            .unwrap_or_else(|| "unknown host".into());
        RunMetadata {
            ephemeris: ephemeris.to_string(),
            code_version: code_version.to_string(),
            generated_at_utc: format!(
                "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
                s / 3600,
                (s / 60) % 60,
                s % 60
            ),
            host,
        }
    }
}

pub use crate::units::format_number;

fn format_option(value: Option<f64>) -> String {
    value.map(format_number).unwrap_or_else(|| "—".into())
}

/// One published cell and its comparison, as listed in the ledger (appendix of the report).
#[derive(Debug, Clone, Serialize)]
pub struct RowView {
    pub key: String,
    pub row: String,
    pub column: String,
    pub unit: String,
    pub published: String,
    pub regenerated: String,
    pub rel_dev: String,
    pub tolerance: String,
    pub class: String,
    pub status: String,
    pub reason: String,
}

/// The ledger of one label: every published cell, key by key.
#[derive(Debug, Clone, Serialize)]
pub struct LedgerView {
    pub label: String,
    pub anchor: String,
    pub rows: Vec<RowView>,
}

/// One figure of the paper, regenerated or not.
#[derive(Debug, Clone, Serialize)]
pub struct FigureView {
    pub label: Label,
    /// "Figure 4" as the paper numbers it, or "Figure B1" beyond the paper.
    pub number: String,
    pub anchor: String,
    pub title: String,
    pub caption: String,
    /// The image the HTML page shows: the SVG where it is light, the PNG for dense point clouds.
    pub image_file: Option<String>,
    pub svg_file: Option<String>,
    pub png_file: Option<String>,
    pub missing_reason: Option<String>,
    /// The artifact's own table beside the figure (values beyond the paper are marked so).
    pub regenerated: Option<OwnRows>,
    pub notes: Vec<String>,
}

/// A table or a figure, in the paper's order.
#[derive(Debug, Clone, Serialize)]
pub struct ItemView {
    /// `table` or `figure`.
    pub kind: &'static str,
    pub table: Option<PaperTableView>,
    pub figure: Option<FigureView>,
}

/// A section of the paper in the report.
#[derive(Debug, Clone, Serialize)]
pub struct SectionView {
    pub slug: String,
    pub title: String,
    /// What the section computes and how, in our words (`templates/sections.toml`).
    pub summary: String,
    /// The equations it first uses (`templates/equations.toml`).
    pub equations: Vec<super::equations::EquationView>,
    pub items: Vec<ItemView>,
}

/// Counts by status of one section or table.
#[derive(Debug, Clone, Serialize)]
pub struct ScoreLine {
    pub title: String,
    pub anchor: String,
    pub counts: TableCounts,
}

/// Everything the templates receive.
#[derive(Debug, Clone, Serialize)]
pub struct ReportView {
    pub meta: RunMetadata,
    pub totals: TableCounts,
    pub total_values: usize,
    /// The headline: reproduced / judged among the independent cells, in percent.
    pub reproduced_percent: String,
    pub by_section: Vec<ScoreLine>,
    pub by_table: Vec<ScoreLine>,
    pub deviations: Vec<DeviationView>,
    /// The paper's own inconsistencies and the sections' findings, one entry each.
    pub errata: Vec<ErratumView>,
    pub sections: Vec<SectionView>,
    pub ledger: Vec<LedgerView>,
    pub table_count: usize,
    pub figure_count: usize,
}

/// The summaries of the sections, by slug (`templates/sections.toml`).
fn section_summaries() -> Result<BTreeMap<String, String>, RenderError> {
    #[derive(serde::Deserialize)]
    struct Summary {
        summary: String,
    }
    let parsed: BTreeMap<String, Summary> = toml::from_str(SECTIONS_TEXT).map_err(RenderError::Sections)?;
    Ok(parsed.into_iter().map(|(k, v)| (k, v.summary)).collect())
}

/// The largest SVG the HTML page shows; a denser figure is shown as its PNG.
const LIGHT_SVG_BYTES: usize = 400_000;

/// Builds the whole view, and the CSV text of every table (file name → text). `svg_sizes`
/// gives the size of each rendered figure's SVG, by label.
pub fn build_view(
    published: &PublishedSet,
    artifacts: &[Artifact],
    rows: &[ComparisonRow],
    meta: &RunMetadata,
    svg_sizes: &HashMap<String, usize>,
) -> Result<(ReportView, BTreeMap<String, String>), RenderError> {
    let inputs = ViewInputs {
        published,
        artifacts,
        rows_by_key: rows.iter().map(|r| (&r.key, r)).collect(),
        svg_sizes,
    };
    let values_of = values_by_label(published);
    let items = gather_items(&inputs, &values_of, &labels_in_order(&values_of, artifacts))?;
    let totals = TableCounts::of(rows.iter());
    let errata = errata_of(rows, published, &items.notes.findings);
    let view = ReportView {
        meta: meta.clone(),
        total_values: rows.len(),
        reproduced_percent: totals.headline_percent.map_or("—".into(), |p| format!("{p:.1}")),
        totals,
        by_section: section_scores(rows, artifacts),
        by_table: items.by_table,
        deviations: deviation_views(rows, &errata, artifacts),
        errata,
        sections: items.sections,
        ledger: items.ledger,
        table_count: items.table_count,
        figure_count: items.figure_count,
    };
    Ok((view, items.csv_files))
}

/// What the items of the view are built from.
struct ViewInputs<'a> {
    published: &'a PublishedSet,
    artifacts: &'a [Artifact],
    rows_by_key: HashMap<&'a ResultKey, &'a ComparisonRow>,
    /// The size of each rendered figure's SVG, by label.
    svg_sizes: &'a HashMap<String, usize>,
}

impl ViewInputs<'_> {
    /// The artifact of `label`, if the run made one.
    fn artifact_of(&self, label: &Label) -> Option<&Artifact> {
        self.artifacts.iter().find(|a| a.label == *label)
    }

    /// The artifact's own rows of `label`, if it has a table.
    fn own_table_of(&self, label: &Label) -> Option<&TableRows> {
        self.artifact_of(label).and_then(|a| a.table.as_ref())
    }
}

/// The tables and figures of the view, gathered label by label, with what goes beside them.
struct GatheredItems {
    sections: Vec<SectionView>,
    by_table: Vec<ScoreLine>,
    ledger: Vec<LedgerView>,
    table_count: usize,
    /// The paper's figures shown (regenerated or owed).
    figure_count: usize,
    notes: ShownNotes,
    /// CSV text by file name.
    csv_files: BTreeMap<String, String>,
}

/// Places the table and the figure of each of `labels` in its section: a table for a
/// published label, a figure for a paper figure or an artifact with no published value.
fn gather_items(
    inputs: &ViewInputs<'_>,
    values_of: &ValuesByLabel<'_>,
    labels: &[Label],
) -> Result<GatheredItems, RenderError> {
    let mut items = GatheredItems {
        sections: empty_sections()?,
        by_table: vec![],
        ledger: vec![],
        table_count: 0,
        figure_count: 0,
        notes: ShownNotes::default(),
        csv_files: BTreeMap::new(),
    };
    for label in labels {
        let section = section_of(label, inputs.artifacts);
        let caption = catalog::entry_of(label.as_str())
            .map(|e| e.caption)
            .unwrap_or("Beyond the paper.");
        if let Some((table, values)) = values_of.get(label) {
            let view = table_item(inputs, label, caption, (table, values), section, &mut items);
            items.sections[section_index(section)].items.push(ItemView {
                kind: "table",
                table: Some(view),
                figure: None,
            });
            items.table_count += 1;
        }
        let paper_figure = label.is_figure() || PAPER_FIGURES.iter().any(|(l, _)| label == l);
        let is_figure =
            paper_figure || (!values_of.contains_key(label) && inputs.artifact_of(label).is_some());
        if is_figure {
            let view = figure_view(inputs, label, caption, paper_figure, section, &mut items);
            if paper_figure {
                items.figure_count += 1;
            }
            items.sections[section_index(section)].items.push(ItemView {
                kind: "figure",
                table: None,
                figure: Some(view),
            });
        }
    }
    number_items(&mut items.sections);
    Ok(items)
}

/// The sections of the paper, with their summaries and equations and no item yet.
fn empty_sections() -> Result<Vec<SectionView>, RenderError> {
    let summaries = section_summaries()?;
    Section::ALL
        .iter()
        .map(|s| {
            Ok(SectionView {
                slug: s.slug().into(),
                title: s.title().into(),
                summary: summaries.get(s.slug()).cloned().unwrap_or_default(),
                equations: super::equations::views_of_section(s.slug())?,
                items: vec![],
            })
        })
        .collect()
}

/// The printed table of `label` with its comparisons; its score line, its ledger and its CSV
/// files (the comparison, and the artifact's own rows) go to `items`.
fn table_item(
    inputs: &ViewInputs<'_>,
    label: &Label,
    caption: &str,
    (table, values): (&PublishedTable, &[&PublishedValue]),
    section: Section,
    items: &mut GatheredItems,
) -> PaperTableView {
    let artifact = inputs.artifact_of(label);
    let title = view_title(label, table);
    let mut view = paper_table_view(
        label,
        &title,
        caption,
        table,
        values,
        &inputs.rows_by_key,
        artifact,
    );
    if !view.is_term_table {
        view.own = inputs.own_table_of(label).map(|t| OwnRows::of(label.as_str(), t));
    }
    view.notes = items.notes.fresh(section, label, view.notes);
    let of_label: Vec<&ComparisonRow> = super::paper_tables::rows_with_bars(values, &inputs.rows_by_key);
    items
        .csv_files
        .insert(view.csv_file.clone(), table_csv(values, &inputs.rows_by_key));
    items.by_table.push(ScoreLine {
        title: label.to_string(),
        anchor: view.anchor.clone(),
        counts: TableCounts::of(of_label.iter().copied()),
    });
    items.ledger.push(LedgerView {
        label: label.to_string(),
        anchor: view.anchor.clone(),
        rows: of_label.iter().map(|c| ledger_row(c, inputs.published)).collect(),
    });
    if let Some(t) = inputs.own_table_of(label) {
        items
            .csv_files
            .insert(OwnRows::csv_file_of(label.as_str()), rows_csv(t));
    }
    view
}

/// The CSV text of the comparisons of `values` (the judged ones).
fn table_csv(values: &[&PublishedValue], rows_by_key: &HashMap<&ResultKey, &ComparisonRow>) -> String {
    let csv_input: Vec<CsvComparisonRow<'_>> = values
        .iter()
        .filter_map(|p| {
            rows_by_key.get(&p.key).map(|c| CsvComparisonRow {
                row: &p.row,
                column: p.column.as_str(),
                printed: &p.printed,
                comparison: c,
            })
        })
        .collect();
    comparison_csv(&csv_input)
}

/// One line of the ledger: the comparison `c` beside its printed value.
fn ledger_row(c: &ComparisonRow, published: &PublishedSet) -> RowView {
    RowView {
        key: c.key.to_string(),
        row: display_name(&c.key.row),
        column: display_name(c.key.column.as_str()),
        unit: c.unit.to_string(),
        published: published.get(&c.key).map(printed_text).unwrap_or_default(),
        regenerated: format_option(c.value),
        rel_dev: format_option(c.rel_dev),
        tolerance: c.tolerance.clone(),
        class: c.class.to_string(),
        status: c.status.as_str().into(),
        reason: reason_text(c),
    }
}

/// The figure of `label` (its files, or why it is owed when `paper_figure` and not drawn), with
/// the artifact's own rows beside it (their CSV file goes to `items`).
fn figure_view(
    inputs: &ViewInputs<'_>,
    label: &Label,
    caption: &str,
    paper_figure: bool,
    section: Section,
    items: &mut GatheredItems,
) -> FigureView {
    let artifact = inputs.artifact_of(label);
    let regenerated = inputs.own_table_of(label).map(|t| OwnRows::of(label.as_str(), t));
    if let (Some(view), Some(t)) = (&regenerated, inputs.own_table_of(label)) {
        items.csv_files.insert(view.csv_file.clone(), rows_csv(t));
    }
    let has_figure = artifact.is_some_and(|a| a.figure.is_some());
    let stem = file_stem(label.as_str());
    let (svg_file, png_file) = (format!("figures/{stem}.svg"), format!("figures/{stem}.png"));
    let light = inputs
        .svg_sizes
        .get(label.as_str())
        .is_some_and(|n| *n <= LIGHT_SVG_BYTES);
    let default_title = PAPER_FIGURES
        .iter()
        .find(|(l, _)| label == l)
        .map(|(_, t)| t.to_string());
    FigureView {
        number: String::new(),
        label: label.clone(),
        anchor: stem.clone(),
        title: artifact
            .map(|a| a.title.clone())
            .or(default_title)
            .unwrap_or_else(|| label.to_string()),
        caption: caption.into(),
        image_file: has_figure.then(|| if light { svg_file.clone() } else { png_file.clone() }),
        svg_file: has_figure.then_some(svg_file),
        png_file: has_figure.then_some(png_file),
        missing_reason: (!has_figure && paper_figure).then(|| owed_reason(label.as_str())),
        regenerated,
        notes: items.notes.fresh(
            section,
            label,
            artifact.map(|a| a.notes.clone()).unwrap_or_default(),
        ),
    }
}

/// The counts by status of each section's comparisons.
fn section_scores(rows: &[ComparisonRow], artifacts: &[Artifact]) -> Vec<ScoreLine> {
    Section::ALL
        .iter()
        .map(|s| ScoreLine {
            title: s.title().into(),
            anchor: format!("section-{}", s.slug()),
            counts: TableCounts::of(rows.iter().filter(|r| section_of(&r.key.label, artifacts) == *s)),
        })
        .collect()
}

/// Gives every table and figure its number: the paper's ("Table 12", "Figure 4"), or beyond
/// the paper its own series ("Table B1", "Figure B1") in the order shown. Passages of the text
/// carry no number.
fn number_items(sections: &mut [SectionView]) {
    let (mut beyond_tables, mut beyond_figures) = (0, 0);
    for item in sections.iter_mut().flat_map(|s| s.items.iter_mut()) {
        if let Some(t) = item.table.as_mut() {
            t.number = catalog::paper_number(t.label.as_str()).unwrap_or_else(|| {
                if t.label.is_text()
                    && catalog::entry_of(t.label.as_str()).is_some_and(|e| e.section != Section::BeyondPaper)
                {
                    String::new()
                } else {
                    beyond_tables += 1;
                    format!("Table B{beyond_tables}")
                }
            });
        }
        if let Some(f) = item.figure.as_mut() {
            f.number = catalog::paper_number(f.label.as_str()).unwrap_or_else(|| {
                // A passage of numbers beyond the paper, shown with its own rows, is a table.
                if f.label.is_text() {
                    beyond_tables += 1;
                    format!("Table B{beyond_tables}")
                } else {
                    beyond_figures += 1;
                    format!("Figure B{beyond_figures}")
                }
            });
        }
    }
}

/// The tables, figures and passages the document shows, by label: the id of each heading and
/// the number [`number_items`] gave it (the targets of the links of the prose).
fn item_targets(view: &ReportView) -> ItemTargets {
    let target = |anchor: &str, number: &str| ItemTarget {
        anchor: anchor.to_string(),
        number: number.to_string(),
    };
    view.sections
        .iter()
        .flat_map(|s| &s.items)
        .flat_map(|item| {
            let table = item
                .table
                .as_ref()
                .map(|t| (t.label.to_string(), target(&t.anchor, &t.number)));
            let figure = item
                .figure
                .as_ref()
                .map(|f| (f.label.to_string(), target(&f.anchor, &f.number)));
            table.into_iter().chain(figure)
        })
        .collect()
}

fn template_engine(view: &ReportView) -> Result<tera::Tera, RenderError> {
    let mut tera = tera::Tera::default();
    let targets = item_targets(view);
    super::paper_tables::add_table_partials(&mut tera, targets.clone())?;
    tera.add_raw_template("index.html", INDEX_TEMPLATE)
        .map_err(|source| RenderError::Template {
            template: "templates/index.html.tera",
            source,
        })?;
    tera.add_raw_template("paper.tex", PAPER_TEMPLATE)
        .map_err(|source| RenderError::Template {
            template: "templates/paper.tex.tera",
            source,
        })?;
    tera.register_filter("latex", latex_filter(targets));
    tera.register_filter("latex_label", label_filter);
    tera.register_filter("latex_target", target_filter);
    Ok(tera)
}

/// Renders a template of [`template_engine`] with the view.
fn render_template(
    tera: &tera::Tera,
    name: &'static str,
    file: &'static str,
    view: &ReportView,
) -> Result<String, RenderError> {
    let context = tera::Context::from_serialize(view).map_err(|source| RenderError::Template {
        template: file,
        source,
    })?;
    tera.render(name, &context)
        .map_err(|source| RenderError::Template {
            template: file,
            source,
        })
}

/// The HTML page of a view.
pub fn render_html(view: &ReportView) -> Result<String, RenderError> {
    render_template(
        &template_engine(view)?,
        "index.html",
        "templates/index.html.tera",
        view,
    )
}

/// The LaTeX article of a view.
pub fn render_latex(view: &ReportView) -> Result<String, RenderError> {
    render_template(
        &template_engine(view)?,
        "paper.tex",
        "templates/paper.tex.tera",
        view,
    )
}

/// First program of `names` found on `PATH`.
fn find_program(names: &[&str]) -> Option<(String, PathBuf)> {
    let path = std::env::var_os("PATH")?;
    for name in names {
        for dir in std::env::split_paths(&path) {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Some((name.to_string(), candidate));
            }
        }
    }
    None
}

/// Compiles `tex` (with the PNG figures at `figures`) in a scratch directory; returns the PDF.
fn build_pdf(tex: &str, figures: &[(String, PathBuf)]) -> Result<(Vec<u8>, String), PdfOutcome> {
    let Some((program, executable)) = find_program(&["latexmk", "pdflatex"]) else {
        return Err(PdfOutcome::NoLatex);
    };
    let failed = |log_tail: String| PdfOutcome::Failed {
        program: program.clone(),
        log_tail,
    };
    static BUILDS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let build = BUILDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let scratch = std::env::temp_dir().join(format!("janus-epimetheus-latex-{}-{build}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let prepare = || -> std::io::Result<()> {
        std::fs::create_dir_all(scratch.join("figures"))?;
        std::fs::write(scratch.join("paper.tex"), tex)?;
        for (relative, staged) in figures {
            std::fs::copy(staged, scratch.join(relative))?;
        }
        Ok(())
    };
    prepare().map_err(|e| failed(format!("cannot prepare {}: {e}", scratch.display())))?;
    let args: Vec<&str> = if program == "latexmk" {
        vec!["-pdf", "-interaction=nonstopmode", "-halt-on-error", "paper.tex"]
    } else {
        vec!["-interaction=nonstopmode", "-halt-on-error", "paper.tex"]
    };
    // pdflatex needs two passes for the table of contents and the references.
    let passes = if program == "latexmk" { 1 } else { 2 };
    for _ in 0..passes {
        let output = std::process::Command::new(&executable)
            .args(&args)
            .current_dir(&scratch)
            .stdin(std::process::Stdio::null())
            .output()
            .map_err(|e| failed(format!("cannot run {}: {e}", executable.display())))?;
        if !output.status.success() {
            let log = String::from_utf8_lossy(&output.stdout);
            let tail: Vec<&str> = log.lines().rev().take(25).collect();
            let _ = std::fs::remove_dir_all(&scratch);
            return Err(failed(tail.into_iter().rev().collect::<Vec<_>>().join("\n")));
        }
    }
    let pdf =
        std::fs::read(scratch.join("paper.pdf")).map_err(|e| failed(format!("no paper.pdf produced: {e}")));
    let _ = std::fs::remove_dir_all(&scratch);
    Ok((pdf?, program))
}

/// Renders every file of the report into `transaction`: figures (SVG, PNG), CSV tables,
/// `results.json`, `index.html`, `paper.tex`, and `paper.pdf` when LaTeX is available.
pub fn render_report(
    transaction: &mut ReportTransaction,
    published: &PublishedSet,
    artifacts: &[Artifact],
    comparison: &Comparison,
    meta: &RunMetadata,
    want_pdf: bool,
) -> Result<PdfOutcome, RenderError> {
    let mut png_files = vec![];
    let mut svg_sizes = HashMap::new();
    for artifact in artifacts {
        let Some(data) = artifact.figure.as_ref() else {
            continue;
        };
        let stem = file_stem(artifact.label.as_str());
        let svg = plots::render_svg(artifact.label.as_str(), data)?;
        transaction.write(format!("figures/{stem}.svg"), &svg)?;
        svg_sizes.insert(artifact.label.to_string(), svg.len());
        let png_file = format!("figures/{stem}.png");
        let staged = transaction.staged_path(&png_file)?;
        plots::render_png(artifact.label.as_str(), data, &staged)?;
        png_files.push((png_file, staged));
    }
    let (view, csv_files) = build_view(published, artifacts, &comparison.rows, meta, &svg_sizes)?;
    for (file, text) in &csv_files {
        transaction.write(file, text)?;
    }
    transaction.write(
        "results.json",
        results_json(&meta.ephemeris, &meta.code_version, comparison)?,
    )?;
    transaction.write("index.html", render_html(&view)?)?;
    let tex = render_latex(&view)?;
    transaction.write("paper.tex", &tex)?;
    if !want_pdf {
        return Ok(PdfOutcome::Disabled);
    }
    Ok(match build_pdf(&tex, &png_files) {
        Ok((pdf, program)) => {
            transaction.write("paper.pdf", pdf)?;
            PdfOutcome::Built(program)
        }
        Err(outcome) => outcome,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_seven_significant_digits() {
        assert_eq!(format_number(1.23456), "1.23456");
        assert_eq!(format_number(3301.2345678), "3301.235");
        assert_eq!(format_number(-0.5), "-0.5");
        assert_eq!(format_number(3.93785e-6), "3.937850e-6");
        assert_eq!(format_number(0.0), "0");
    }

    #[test]
    fn civil_dates_match_known_days() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(10_957), (2000, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(20_799), (2026, 12, 12));
    }
}
