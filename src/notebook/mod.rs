//! Display helpers for the notebooks: tables of regenerated values shown beside
//! the published ones, as aligned plain text and as HTML for the evcxr kernel.
//!
//! [`paper_table`] shows one printed table of the paper as the report's page does: its printed
//! shape, each cell coloured by its status, the regenerated value above the printed one and the
//! key, deviation, tolerance and reason on hover. Its HTML is the report's own: the view
//! ([`crate::report::paper_tables::PaperTableView`]) rendered by the report's table macro
//! (`templates/paper_table.html.tera`, [`crate::report::paper_tables::render_table_html`]); its
//! plain-text form (for a front end without HTML) is [`side_by_side`] followed by the reason of
//! every cell not reproduced.
//!
//! Nothing here computes anything of the paper. The helpers only arrange what the report's
//! comparison (`crate::comparison::compare`) already produced, and the rows of an
//! [`Artifact`]'s own table, so that a notebook shows the same numbers as the report. The
//! published digits are shown exactly as printed in the paper (`PublishedValue::printed`), and
//! each regenerated number is rounded to the same number of decimals, so that the two can be read
//! digit by digit.
//!
//! evcxr shows the value of a cell's last expression through its `evcxr_display` method, which
//! writes each representation between `EVCXR_BEGIN_CONTENT <mime type>` and
//! `EVCXR_END_CONTENT` on standard output; [`DisplayTable::evcxr_display`] writes a
//! `text/plain` and a `text/html` one.

mod session;

pub use session::{
    input_source, scientific_or_dash, NotebookChoices, NotebookError, NotebookSession, SectionRun,
};

use crate::comparison::{ComparisonRow, Status};
use crate::key::{Label, ResultKey};
use crate::paper::artifact::{Artifact, Figure};
use crate::paper::published::{PublishedSet, TableShape};
use crate::report::paper_tables::{render_table_html, view_of_label, PaperTableView, TABLE_CSS};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Errors of the display helpers.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DisplayError {
    /// A row does not have one cell per header column.
    #[error("table `{title}`: row {row} has {cells} cells, the header has {columns} columns")]
    RowWidth {
        title: String,
        row: usize,
        cells: usize,
        columns: usize,
    },
    /// No published table carries this label.
    #[error("no published table has the label `{label}` (is `data/published/` loaded?)")]
    UnknownLabel { label: String },
}

/// A small table of already formatted cells, with an optional title.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisplayTable {
    /// Shown above the table.
    pub title: String,
    /// Column names.
    pub header: Vec<String>,
    /// Cells, one vector per row, as many cells as `header` has names.
    pub rows: Vec<Vec<String>>,
    /// The comparison status of each row, when the rows are comparison rows (the HTML colours
    /// them as the report does: class `status-<status>` of `templates/paper_table.css`); empty
    /// otherwise.
    pub row_statuses: Vec<Status>,
}

impl DisplayTable {
    /// An empty table with these column names.
    pub fn new(title: impl Into<String>, header: Vec<String>) -> Self {
        DisplayTable {
            title: title.into(),
            header,
            rows: Vec::new(),
            row_statuses: Vec::new(),
        }
    }

    /// Appends a row; it must have one cell per column.
    pub fn push_row(&mut self, row: Vec<String>) -> Result<(), DisplayError> {
        if row.len() != self.header.len() {
            return Err(DisplayError::RowWidth {
                title: self.title.clone(),
                row: self.rows.len(),
                cells: row.len(),
                columns: self.header.len(),
            });
        }
        self.rows.push(row);
        Ok(())
    }

    /// Width in characters of each column (the longest of its name and cells).
    fn column_widths(&self) -> Vec<usize> {
        self.header
            .iter()
            .enumerate()
            .map(|(c, name)| {
                self.rows
                    .iter()
                    .filter_map(|r| r.get(c))
                    .map(|s| s.chars().count())
                    .chain([name.chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect()
    }

    /// Aligned plain text: title, header, a rule, then the rows; cells that read as numbers are
    /// right-aligned, other cells left-aligned. Every line of the table has the same width.
    pub fn to_text(&self) -> String {
        let widths = self.column_widths();
        let mut out = String::new();
        if !self.title.is_empty() {
            out.push_str(&self.title);
            out.push('\n');
        }
        let line = |cells: &[String]| -> String {
            let padded: Vec<String> = cells
                .iter()
                .zip(&widths)
                .map(|(cell, &w)| {
                    if looks_numeric(cell) {
                        format!("{cell:>w$}")
                    } else {
                        format!("{cell:<w$}")
                    }
                })
                .collect();
            padded.join("  ")
        };
        out.push_str(&line(&self.header));
        out.push('\n');
        out.push_str(
            &widths
                .iter()
                .map(|w| "-".repeat(*w))
                .collect::<Vec<_>>()
                .join("  "),
        );
        out.push('\n');
        for row in &self.rows {
            out.push_str(&line(row));
            out.push('\n');
        }
        out
    }

    /// An HTML table (title as caption), every cell escaped; numeric cells right-aligned; rows
    /// with a status coloured by it (the report's style sheet is then included).
    pub fn to_html(&self) -> String {
        let mut out = String::new();
        if !self.row_statuses.is_empty() {
            let _ = write!(out, "<style>{TABLE_CSS}</style>");
        }
        out.push_str("<table style=\"border-collapse:collapse;font-size:90%\">");
        if !self.title.is_empty() {
            let _ = write!(
                out,
                "<caption style=\"text-align:left;font-weight:bold\">{}</caption>",
                escape_html(&self.title)
            );
        }
        out.push_str("<thead><tr>");
        for name in &self.header {
            let _ = write!(
                out,
                "<th style=\"padding:2px 8px;border-bottom:1px solid #888\">{}</th>",
                escape_html(name)
            );
        }
        out.push_str("</tr></thead><tbody>");
        for (index, row) in self.rows.iter().enumerate() {
            match self.row_statuses.get(index) {
                Some(status) => {
                    let _ = write!(out, "<tr class=\"status-{}\">", status.as_str());
                }
                None => out.push_str("<tr>"),
            }
            for cell in row {
                let align = if looks_numeric(cell) { "right" } else { "left" };
                let _ = write!(
                    out,
                    "<td style=\"padding:2px 8px;text-align:{align}\">{}</td>",
                    escape_html(cell)
                );
            }
            out.push_str("</tr>");
        }
        out.push_str("</tbody></table>");
        out
    }

    /// The evcxr display protocol: plain text and HTML representations on standard output.
    pub fn evcxr_display(&self) {
        println!(
            "EVCXR_BEGIN_CONTENT text/plain\n{}EVCXR_END_CONTENT",
            self.to_text()
        );
        println!(
            "EVCXR_BEGIN_CONTENT text/html\n{}\nEVCXR_END_CONTENT",
            self.to_html()
        );
    }
}

impl std::fmt::Display for DisplayTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_text())
    }
}

/// An SVG picture, shown inline by evcxr.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgImage {
    /// The SVG document, at the report's size (`width` and `height` in pixels, and a `viewBox`).
    pub svg: String,
    /// The widest the notebook shows it, in CSS pixels ([`notebook_width_px`]).
    pub max_width_px: u32,
}

/// The widest a figure `natural_width_px` wide (the report's size) is shown in a notebook: a
/// figure of one panel column is drawn 560 px wide, with 10 px text, and is shown at up to
/// [`NOTEBOOK_MIN_FIGURE_WIDTH_PX`] so that its text reads at a notebook's font size; a wider
/// one at its own size. In a narrower column both shrink to the column's width (never wider).
pub fn notebook_width_px(natural_width_px: u32) -> u32 {
    natural_width_px.max(NOTEBOOK_MIN_FIGURE_WIDTH_PX)
}

/// The width up to which a one-column figure is enlarged in a notebook (about 1.3 × the report's
/// 560 px panel: the panel's 10 px text then reads as 13 px).
pub const NOTEBOOK_MIN_FIGURE_WIDTH_PX: u32 = 720;

impl SvgImage {
    /// The picture scaled to the width of the output column (at most [`Self::max_width_px`]),
    /// keeping its proportions: the SVG inline in an HTML block, its own `width` and `height`
    /// replaced by the block's width (the `viewBox` keeps the drawing's coordinates).
    pub fn to_html(&self) -> String {
        let responsive = match self.svg.find('>') {
            Some(end) if self.svg.starts_with("<svg") => {
                let open_tag = &self.svg[..end];
                let kept: Vec<&str> = split_attributes(open_tag)
                    .into_iter()
                    .filter(|a| !a.starts_with("width=") && !a.starts_with("height="))
                    .collect();
                format!(
                    "{} width=\"100%\" style=\"height:auto;display:block\"{}",
                    kept.join(" "),
                    &self.svg[end..]
                )
            }
            _ => self.svg.clone(),
        };
        format!(
            "<div style=\"max-width:{}px;width:100%\">{responsive}</div>",
            self.max_width_px
        )
    }

    /// The evcxr display protocol: the scaled HTML block, and the SVG document at its own size
    /// for a front end that shows pictures but not HTML.
    pub fn evcxr_display(&self) {
        println!(
            "EVCXR_BEGIN_CONTENT text/html\n{}\nEVCXR_END_CONTENT",
            self.to_html()
        );
        println!(
            "EVCXR_BEGIN_CONTENT image/svg+xml\n{}\nEVCXR_END_CONTENT",
            self.svg
        );
    }
}

/// The parts of an opening tag separated by spaces outside quotes (`<svg`, `width="1"`, ...).
fn split_attributes(tag: &str) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut start, mut quoted) = (0, false);
    for (i, c) in tag.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ' ' if !quoted => {
                if i > start {
                    parts.push(&tag[start..i]);
                }
                start = i + 1;
            }
            _ => {}
        }
    }
    if start < tag.len() {
        parts.push(&tag[start..]);
    }
    parts
}

/// Figure data drawn by the report's own renderer (`report::plots::render_svg`, with the font
/// shipped in `assets/`), so that a notebook's figure looks like the report's; shown at the
/// width of [`notebook_width_px`].
pub fn figure_svg(label: &str, figure: &Figure) -> Result<SvgImage, crate::report::plots::PlotError> {
    let (width, _) = crate::report::plots::svg_size_px(figure);
    Ok(SvgImage {
        svg: crate::report::plots::render_svg(label, figure)?,
        max_width_px: notebook_width_px(width),
    })
}

/// Escapes the five characters HTML gives a meaning to.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Whether a cell reads as a number (digits with sign, point, exponent, `×10^k`, `±`, `%`).
fn looks_numeric(cell: &str) -> bool {
    let t = cell.trim();
    !t.is_empty()
        && t.chars().any(|c| c.is_ascii_digit())
        && t.chars().all(|c| c.is_ascii_digit() || "+-−.eE×^ ±%".contains(c))
}

pub use crate::report::paper_tables::{
    format_like_printed, printed_decimals, printed_text, printed_with_marks,
};

/// A number with `significant` significant digits, in scientific notation when very small
/// or very large.
pub fn format_significant(value: f64, significant: usize) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    if value == 0.0 {
        return "0".into();
    }
    let magnitude = value.abs().log10().floor() as i32;
    if !(-3..7).contains(&magnitude) {
        return format!("{:.*e}", significant.saturating_sub(1), value);
    }
    let decimals = (significant as i32 - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
}

/// The comparison rows whose key belongs to one of `labels` (`<label>/...`), in their order.
pub fn rows_of_labels<S: AsRef<str>>(rows: &[ComparisonRow], labels: &[S]) -> Vec<ComparisonRow> {
    rows.iter()
        .filter(|r| labels.iter().any(|l| r.key.label == l.as_ref()))
        .cloned()
        .collect()
}

/// Counts by status of `rows`, one `status: count` line each, in the order reproduced,
/// deviates, reported, missing, quoted (statuses without rows are left out).
pub fn status_counts_text(rows: &[ComparisonRow]) -> String {
    let counts = crate::comparison::status_counts(rows);
    let mut out = format!("{} published values compared\n", rows.len());
    for status in Status::ALL {
        if let Some(count) = counts.get(&status) {
            let _ = writeln!(out, "  {:<10} {count}", status.as_str());
        }
    }
    let board = crate::comparison::Scoreboard::of(rows);
    let _ = writeln!(
        out,
        "  independent {} judged, {} reproduced{}; calibrated {} ({} agree); inputs {}; repeats {}; without a cause {} ({} known)",
        board.independent_judged,
        board.independent_reproduced,
        board
            .headline_percent
            .map_or(String::new(), |p| format!(" ({p:.1} %)")),
        board.calibrated_judged,
        board.calibrated_reproduced,
        board.inputs,
        board.repeats,
        board.unexplained,
        board.known_unexplained
    );
    out
}

/// The comparison rows as a table: key, regenerated, printed, unit, relative deviation,
/// tolerance, status and the written reason (of a deviation or of a missing value).
pub fn comparison_table(
    title: impl Into<String>,
    rows: &[ComparisonRow],
    published: &PublishedSet,
) -> DisplayTable {
    let header = [
        "key",
        "regenerated",
        "paper",
        "unit",
        "rel. dev.",
        "tolerance",
        "status",
        "reason",
    ];
    let mut table = DisplayTable::new(title, header.iter().map(|h| h.to_string()).collect());
    for r in rows {
        let printed = published.get(&r.key);
        let regenerated = match (r.value, printed) {
            (Some(v), Some(p)) => format_like_printed(v, p),
            (Some(v), None) => format_significant(v, 7),
            (None, _) => "—".into(),
        };
        let paper = printed.map_or_else(|| format_significant(r.published, 7), printed_with_marks);
        let rel = r.rel_dev.map_or_else(|| "—".into(), |d| format!("{d:+.2e}"));
        table.rows.push(vec![
            r.key.to_string(),
            regenerated,
            paper,
            r.unit.to_string(),
            rel,
            r.tolerance.clone(),
            r.status.as_str().into(),
            crate::report::render::reason_text(r),
        ]);
        table.row_statuses.push(r.status);
    }
    table
}

/// One published table laid out as in the paper, each regenerated cell beside the printed one.
///
/// One line per printed row (in the paper's order); for each printed column three cells: the
/// regenerated value (rounded like the printed one, see [`format_like_printed`]), the printed
/// value, and the comparison's status of that cell. Term tables start with the printed `N` and
/// the integer combination (named in the header).
pub fn side_by_side(
    label: &str,
    rows: &[ComparisonRow],
    published: &PublishedSet,
) -> Result<DisplayTable, DisplayError> {
    let table = published
        .table(label)
        .ok_or_else(|| DisplayError::UnknownLabel { label: label.into() })?;
    let by_key: BTreeMap<&ResultKey, &ComparisonRow> = rows.iter().map(|r| (&r.key, r)).collect();
    let shape = TableShape::of(&table.values);
    let mut header = Vec::new();
    if table.is_term_table() {
        header.push("N".to_string());
    }
    header.push(match &table.combination {
        Some(names) => format!("combination ({})", names.join(", ")),
        None => "row".to_string(),
    });
    for c in &shape.columns {
        let unit = shape.first_unit(c).map_or("", |u| u.as_str());
        header.push(format!("{c} ({unit})"));
        header.push(format!("{c}, paper"));
        header.push(format!("{c}, status"));
    }
    let mut out = DisplayTable::new(format!("{label}: {}", table.title), header);
    for row in &shape.rows {
        let mut cells = Vec::new();
        if table.is_term_table() {
            let n = shape.row_values(row).next().and_then(|v| v.n);
            cells.push(n.map_or_else(String::new, |n| n.to_string()));
        }
        cells.push(row.to_string());
        for c in &shape.columns {
            match shape.cell(row, c) {
                None => cells.extend(["".to_string(), "".to_string(), "".to_string()]),
                Some(p) => {
                    let comparison = by_key.get(&p.key);
                    let regenerated = comparison
                        .and_then(|r| r.value)
                        .map_or_else(|| "—".into(), |v| format_like_printed(v, p));
                    let status = comparison.map_or("not compared", |r| r.status.as_str());
                    cells.extend([regenerated, printed_with_marks(p), status.to_string()]);
                }
            }
        }
        out.push_row(cells)?;
    }
    Ok(out)
}

/// One printed table of the paper as the report shows it, for a notebook cell: evcxr shows its
/// HTML (the report's markup and style) and keeps its plain text for front ends without HTML.
#[derive(Debug, Clone)]
pub struct PaperTable {
    /// The report's view of the table (what the HTML shows).
    pub view: PaperTableView,
    /// The plain-text form: the cells side by side ([`side_by_side`]), then the reason of every
    /// cell that is not reproduced.
    pub text: String,
}

impl PaperTable {
    /// The table as the report's page shows it, with its style, as one HTML fragment.
    pub fn to_html(&self) -> Result<String, crate::report::paper_tables::TableTemplateError> {
        render_table_html(&self.view)
    }

    /// The evcxr display protocol: plain text, then the HTML. A template error (a fault of the
    /// crate, not of the notebook) goes to standard error, where the notebook runner sees it.
    pub fn evcxr_display(&self) {
        println!("EVCXR_BEGIN_CONTENT text/plain\n{}EVCXR_END_CONTENT", self.text);
        match self.to_html() {
            Ok(html) => println!("EVCXR_BEGIN_CONTENT text/html\n{html}\nEVCXR_END_CONTENT"),
            Err(e) => eprintln!("{e}"),
        }
    }
}

impl std::fmt::Display for PaperTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// The published table (or passage of the text, `text:<topic>`) `label` in its printed shape,
/// with the comparison `rows` of its cells: the report's view of it ([`view_of_label`]) and its
/// plain-text form.
pub fn paper_table(
    label: &str,
    rows: &[ComparisonRow],
    published: &PublishedSet,
) -> Result<PaperTable, DisplayError> {
    let mut view = Label::parse(label)
        .ok()
        .and_then(|typed| view_of_label(&typed, published, rows, None))
        .ok_or_else(|| DisplayError::UnknownLabel { label: label.into() })?;
    // The paper's number ("Table 5"), as the report's heading gives it.
    view.number = crate::paper::catalog::paper_number(label).unwrap_or_default();
    let of_label = rows_of_labels(rows, &[label]);
    let mut text = match side_by_side(label, rows, published) {
        Ok(table) => table.to_text(),
        // The numbers of a passage of the text are not one published table: one line per number.
        Err(DisplayError::UnknownLabel { .. }) => {
            comparison_table(format!("{label}: {}", view.title), &of_label, published).to_text()
        }
        Err(e) => return Err(e),
    };
    let _ = writeln!(text, "{}", status_counts_text(&of_label).trim_end());
    for r in of_label.iter().filter(|r| r.status != Status::Reproduced) {
        let reason = crate::report::render::reason_text(r);
        let _ = writeln!(
            text,
            "  {} ({}){}{reason}",
            r.key,
            r.status.as_str(),
            if reason.is_empty() { "" } else { ": " }
        );
    }
    Ok(PaperTable { view, text })
}

/// The rows of an artifact's own table (for CSV export and display), when it has one.
pub fn artifact_table(artifact: &Artifact) -> Option<DisplayTable> {
    let rows = artifact.table.as_ref()?;
    Some(DisplayTable {
        title: format!("{}: {}", artifact.label, artifact.title),
        header: rows.header.clone(),
        rows: rows.rows.clone(),
        row_statuses: Vec::new(),
    })
}

/// The labels of `published` that the report places in `section` (each once, in the order of
/// the published set).
pub fn section_labels(published: &PublishedSet, section: crate::paper::artifact::Section) -> Vec<String> {
    let mut labels: Vec<String> = published
        .iter()
        .map(|p| crate::report::display_label(&p.key).to_string())
        .collect();
    labels.dedup();
    labels.retain(|l| crate::report::owed_by(l).is_some_and(|o| o.section == section));
    labels
}

/// The report's comparison of `artifacts` over the published values of `labels`, exactly as the
/// report does it: every label is first declared owed by `section` (the artifacts' own values
/// and reasons take precedence), then the rows of those labels are kept.
pub fn compared_rows<S: AsRef<str>>(
    published: &PublishedSet,
    artifacts: &[Artifact],
    labels: &[S],
    section: crate::paper::artifact::Section,
) -> Result<Vec<ComparisonRow>, crate::comparison::CompareError> {
    let mut owed = Artifact::declarations("values owed by open issues", section);
    for label in labels {
        let label = Label::parse(label.as_ref()).map_err(|source| crate::comparison::CompareError::Key {
            artifact: owed.title.clone(),
            source,
        })?;
        owed.owe(label.all_keys(), crate::report::owed_reason(label.as_str()));
    }
    let mut compared = Vec::with_capacity(artifacts.len() + 1);
    compared.push(owed);
    compared.extend_from_slice(artifacts);
    Ok(rows_of_labels(
        &crate::comparison::compare(published, &compared)?,
        labels,
    ))
}

/// The notes of the artifacts of `label` (how each was computed, what was found), one `• ` line
/// each.
pub fn notes_text(artifacts: &[Artifact], label: &str) -> String {
    artifacts
        .iter()
        .filter(|a| a.label == label)
        .flat_map(|a| a.notes.iter())
        .map(|n| format!("• {n}\n"))
        .collect()
}

/// Prints [`notes_text`].
pub fn notes_of(artifacts: &[Artifact], label: &str) {
    print!("{}", notes_text(artifacts, label));
}

/// Prints the own table of the artifact of `label` ([`artifact_table`]: the rows the paper does
/// not print, such as inputs, other conventions, error bars), when it has one.
pub fn own_table(artifacts: &[Artifact], label: &str) {
    if let Some(table) = artifacts
        .iter()
        .find(|a| a.label == label)
        .and_then(artifact_table)
    {
        println!("{table}");
    }
}

/// One column of a notebook's plain-text table: its header and its cells, already formatted.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub header: String,
    pub cells: Vec<String>,
}

/// A column of numbers in scientific notation with `digits` decimals.
pub fn sci(header: &str, values: &[f64], digits: usize) -> Column {
    column(header, values.iter().map(|v| format!("{v:.digits$e}")))
}

/// A column of numbers in fixed notation with `digits` decimals.
pub fn fixed(header: &str, values: &[f64], digits: usize) -> Column {
    column(header, values.iter().map(|v| format!("{v:.digits$}")))
}

/// A column of optional numbers in scientific notation (`-` when absent).
pub fn sci_opt(header: &str, values: &[Option<f64>], digits: usize) -> Column {
    column(
        header,
        values
            .iter()
            .map(|v| v.map_or("-".to_owned(), |v| format!("{v:.digits$e}"))),
    )
}

/// A column of text (or of anything printable).
pub fn text<T: std::fmt::Display>(header: &str, values: &[T]) -> Column {
    column(header, values.iter().map(|v| v.to_string()))
}

fn column(header: &str, cells: impl Iterator<Item = String>) -> Column {
    Column {
        header: header.to_owned(),
        cells: cells.collect(),
    }
}

/// The columns as an aligned plain-text table: the headers, a rule, then one line per row, each
/// cell right-aligned to its column's widest entry and the columns two spaces apart.
pub fn columns_text(columns: &[Column]) -> String {
    let rows = columns.iter().map(|c| c.cells.len()).max().unwrap_or(0);
    let widths: Vec<usize> = columns
        .iter()
        .map(|c| {
            c.cells
                .iter()
                .chain([&c.header])
                .map(|cell| cell.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cell: &dyn Fn(&Column) -> &str| -> String {
        let cells: Vec<String> = columns
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{:>w$}", cell(c)))
            .collect();
        cells.join("  ")
    };
    let mut out = line(&|c| c.header.as_str());
    out.push('\n');
    out.push_str(
        &widths
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("  "),
    );
    out.push('\n');
    for r in 0..rows {
        out.push_str(&line(&|c| c.cells.get(r).map_or("", String::as_str)));
        out.push('\n');
    }
    out
}

/// Prints [`columns_text`] (a notebook's own scans; the paper's tables go through
/// [`paper_table`]).
pub fn show(columns: Vec<Column>) {
    print!("{}", columns_text(&columns));
}

/// Keys (`<label>/<row>/<column>`) of the comparison rows that fall under `label`, with their
/// (row, column) split; used to check that a table shows every compared cell.
pub fn compared_cells<'a>(label: &str, rows: &'a [ComparisonRow]) -> Vec<(&'a str, &'a str)> {
    rows.iter()
        .filter(|r| r.key.label == label)
        .map(|r| (r.key.row.as_str(), r.key.column.as_str()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_right_aligned_under_their_headers() {
        let text = columns_text(&[
            sci("x", &[1.5, 250.0], 1),
            fixed("fixed value", &[0.5], 3),
            sci_opt("opt", &[None, Some(2.0)], 0),
            super::text("n", &[7, 12]),
        ]);
        assert_eq!(
            text,
            [
                "    x  fixed value  opt   n\n",
                "-----  -----------  ---  --\n",
                "1.5e0        0.500    -   7\n",
                "2.5e2               2e0  12\n",
            ]
            .concat()
        );
    }

    #[test]
    fn notes_are_listed_for_their_label_only() {
        let mut a = Artifact::new("tab:a", "A", Section::Appendix);
        a.notes.push("first".into());
        a.notes.push("second".into());
        let mut b = Artifact::new("tab:b", "B", Section::Appendix);
        b.notes.push("other".into());
        assert_eq!(notes_text(&[a, b], "tab:a"), "• first\n• second\n");
    }
    use crate::comparison::compare;
    use crate::paper::artifact::{RegeneratedValue, Section};
    use crate::paper::published::parse_published_table;
    use crate::units::Unit;
    use std::path::Path;

    /// A synthetic published term table of two rows and two columns, one with an exponent.
    /// The set and the folder holding it (the comparison reads the policy beside the published
    /// folder, so the folder must outlive the comparisons).
    fn synthetic_set() -> (tempfile::TempDir, PublishedSet) {
        let text = r#"
label = "tab:synthetic"
title = "A synthetic series"
series = "cosine"
combination = ["lambda", "phi"]

[[value]]
key = "tab:synthetic/0,1/amplitude"
row = "0,1"
column = "amplitude"
value = 13.25
unit = "km"
printed = "13.25"
n = 2

[[value]]
key = "tab:synthetic/0,1/period"
row = "0,1"
column = "period"
value = 2900.5
unit = "d"
printed = "2900.5"
n = 2

[[value]]
key = "tab:synthetic/1,0/amplitude"
row = "1,0"
column = "amplitude"
value = 4.5e-3
unit = "km"
printed = "4.5"
exponent = -3
n = 3
"#;
        let table = parse_published_table(text, Path::new("synthetic.toml")).expect("valid synthetic table");
        let dir = tempfile::tempdir().unwrap();
        let published = dir.path().join("published");
        std::fs::create_dir_all(&published).unwrap();
        std::fs::write(published.join("synthetic.toml"), text).unwrap();
        let policy = r#"
[[rule]]
id = "amplitudes"
columns = ["amplitude"]
class = "must"
rel = 0.01
reason = "a synthetic amplitude tolerance of one percent"
[[rule]]
id = "periods"
columns = ["period"]
class = "should"
rel = 1e-3
reason = "a synthetic period tolerance of 1e-3"
"#;
        std::fs::write(dir.path().join("tolerances.toml"), policy).unwrap();
        let set = crate::paper::published::load_published_dir(&published).expect("loads");
        assert_eq!(
            set.table("tab:synthetic").map(|t| t.values.len()),
            Some(table.values.len())
        );
        (dir, set)
    }

    fn synthetic_rows(set: &PublishedSet) -> Vec<ComparisonRow> {
        let mut art = Artifact::new("tab:synthetic", "A synthetic series", Section::OrbitalMotion);
        // Two cells inside their tolerance, one outside with a cause that covers it, none missing.
        art.push(RegeneratedValue::new(
            "tab:synthetic/0,1/amplitude",
            13.2,
            Unit::Km,
        ));
        art.push(RegeneratedValue::new(
            "tab:synthetic/0,1/period",
            2901.0,
            Unit::Day,
        ));
        art.push(
            RegeneratedValue::new("tab:synthetic/1,0/amplitude", 5.0, Unit::M)
                .because(0.2, "synthetic deviation"),
        );
        compare(set, &[art]).expect("comparable")
    }

    #[test]
    fn side_by_side_puts_each_regenerated_cell_beside_its_printed_value() {
        let (_dir, set) = synthetic_set();
        let rows = synthetic_rows(&set);
        let table = side_by_side("tab:synthetic", &rows, &set).unwrap();
        // N, combination, then (regenerated, paper, status) per printed column.
        assert_eq!(table.header.len(), 2 + 3 * 2);
        assert_eq!(table.header[1], "combination (lambda, phi)");
        assert_eq!(table.rows.len(), 2, "one line per printed row");
        // Row 0,1: amplitude 13.2 vs 13.25 (rel 3.8e-3 < 1e-2), period 2901 vs 2900.5 (1.7e-4 < 1e-3).
        assert_eq!(
            table.rows[0][..5],
            ["2", "0,1", "13.200", "13.25", "reproduced"].map(String::from)
        );
        assert_eq!(
            table.rows[0][5..],
            ["2901.00", "2900.5", "reproduced"].map(String::from)
        );
        // Row 1,0: 5 m = 5.0e-3 km, printed 4.5×10^-3 (rel 0.11): deviates; no period printed.
        assert_eq!(
            table.rows[1][2..5],
            ["5.00×10^-3", "4.5×10^-3", "deviates"].map(String::from)
        );
        assert_eq!(table.rows[1][5..], ["", "", ""].map(String::from));
        // Every compared cell of the label appears in the table.
        assert_eq!(compared_cells("tab:synthetic", &rows).len(), 3);
        assert!(matches!(
            side_by_side("tab:absent", &rows, &set),
            Err(DisplayError::UnknownLabel { .. })
        ));
    }

    #[test]
    fn paper_table_shows_the_reports_cells_with_status_reason_and_printed_value() {
        let (_dir, set) = synthetic_set();
        let rows = synthetic_rows(&set);
        let table = paper_table("tab:synthetic", &rows, &set).unwrap();
        let html = table.to_html().unwrap();
        // The report's markup and style: one coloured cell per printed value, in printed rows.
        assert!(html.contains("<style>") && html.contains(".status-deviates {"));
        assert!(html.contains("<table class=\"paper\">"));
        assert_eq!(html.matches("<td class=\"cell status-reproduced").count(), 2);
        assert_eq!(html.matches("<td class=\"cell status-deviates").count(), 1);
        assert_eq!(html.matches("<tbody>").count(), 1);
        assert_eq!(
            html.split("<tbody>").nth(1).unwrap().matches("<tr>").count(),
            2,
            "two printed rows"
        );
        // The regenerated value above the printed one, with its mark (†: outside tolerance); the
        // reason in the cell's tip, shown on hover, tap or keyboard focus.
        assert!(html.contains(
            "<span class=\"regen\">5.00×10^-3<span class=\"mark\" title=\"outside its tolerance\">†</span></span><span class=\"printed\">4.5×10^-3</span>"
        ));
        let deviating = html.split("status-deviates\"").nth(1).unwrap();
        assert!(deviating.starts_with(" tabindex=\"0\""), "the cell takes focus");
        // (Tera's HTML escaping writes `/` as `&#x2F;`, which the browser reads back.)
        let title = deviating
            .split("<span class=\"tip\" role=\"tooltip\">")
            .nth(1)
            .unwrap()
            .split("</span>")
            .next()
            .unwrap()
            .replace("&#x2F;", "/");
        assert!(
            title.contains("tab:synthetic/1,0/amplitude") && title.contains("synthetic deviation"),
            "{title}"
        );
        // No CSV link outside the report's folder.
        assert!(!html.contains(".csv"));
        // Plain text: the cells side by side, then the reason of the cell not reproduced.
        assert!(table
            .text
            .starts_with(&side_by_side("tab:synthetic", &rows, &set).unwrap().to_text()));
        assert!(table
            .text
            .contains("tab:synthetic/1,0/amplitude (deviates): synthetic deviation"));
        assert!(matches!(
            paper_table("tab:absent", &rows, &set),
            Err(DisplayError::UnknownLabel { .. })
        ));
    }

    #[test]
    fn comparison_table_and_counts_agree_with_the_statuses() {
        let (_dir, set) = synthetic_set();
        let rows = synthetic_rows(&set);
        let table = comparison_table("synthetic", &rows, &set);
        assert_eq!(table.rows.len(), rows.len());
        let statuses: Vec<&str> = table.rows.iter().map(|r| r[6].as_str()).collect();
        assert_eq!(statuses.iter().filter(|s| **s == "reproduced").count(), 2);
        assert_eq!(statuses.iter().filter(|s| **s == "deviates").count(), 1);
        let deviating = table.rows.iter().find(|r| r[6] == "deviates").unwrap();
        assert_eq!(deviating[7], "synthetic deviation");
        // Each row coloured by its status in HTML.
        let html = table.to_html();
        assert_eq!(html.matches("<tr class=\"status-reproduced\">").count(), 2);
        assert_eq!(html.matches("<tr class=\"status-deviates\">").count(), 1);
        let counts = status_counts_text(&rows);
        assert!(counts.starts_with("3 published values compared"));
        assert!(
            counts.contains("reproduced 2") && counts.contains("deviates   1"),
            "{counts}"
        );
        assert!(!counts.contains("missing"));
        assert_eq!(rows_of_labels(&rows, &["tab:synthetic"]).len(), 3);
        assert!(
            rows_of_labels(&rows, &["tab:synth"]).is_empty(),
            "a label prefix is not a label"
        );
    }

    #[test]
    fn text_rendering_aligns_columns_and_html_escapes() {
        let mut t = DisplayTable::new("T <1>", vec!["name".into(), "value".into()]);
        t.push_row(vec!["a&b".into(), "1.5".into()]).unwrap();
        t.push_row(vec!["longer name".into(), "-12.25e3".into()]).unwrap();
        let err = t.push_row(vec!["only one".into()]).unwrap_err();
        assert_eq!(
            err,
            DisplayError::RowWidth {
                title: "T <1>".into(),
                row: 2,
                cells: 1,
                columns: 2
            }
        );
        let text = t.to_text();
        let lines: Vec<&str> = text.lines().skip(1).collect();
        let width = lines[0].chars().count();
        assert!(lines.iter().all(|l| l.chars().count() == width), "{text}");
        // Numbers right-aligned: both values end in the last column.
        assert!(
            lines[2].ends_with(" 1.5") && lines[3].ends_with("-12.25e3"),
            "{text}"
        );
        let html = t.to_html();
        assert!(html.contains("T &lt;1&gt;") && html.contains("a&amp;b") && !html.contains("a&b"));
        assert_eq!(html.matches("<tr>").count(), 3);
    }

    #[test]
    fn figures_are_drawn_by_the_report_renderer() {
        use crate::paper::artifact::{Panel, Series};
        let line = Series::line("a line", vec![0.0, 1.0, 2.0], vec![1.0, 3.0, 2.0]);
        let marker = Series::points("marker", vec![1.5], vec![2.5]);
        let panel = Panel {
            title: "synthetic panel".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![line, marker],
            frame: Default::default(),
        };
        let figure = Figure {
            panels: vec![panel.clone(), panel],
            columns: 2,
        };
        let image = figure_svg("fig:synthetic", &figure).expect("drawable");
        let (w, h) = crate::report::plots::svg_size_px(&figure);
        assert!(
            image.svg.starts_with("<svg")
                && image.svg.contains(&format!("width=\"{w}\""))
                && image.svg.contains(&format!("height=\"{h}\""))
        );
        assert_eq!(
            image.svg.matches("synthetic panel").count(),
            2,
            "one caption per panel"
        );
        // In a notebook: two panel columns (1120 px) at most at their own width, scaled down to
        // a narrower column with their proportions (viewBox kept, fixed size dropped).
        assert_eq!(image.max_width_px, w);
        let html = image.to_html();
        assert!(html.starts_with(&format!("<div style=\"max-width:{w}px;width:100%\"><svg")));
        let open_tag =
            &html[html.find("<svg").unwrap()..][..html[html.find("<svg").unwrap()..].find('>').unwrap()];
        assert!(
            open_tag.contains(&format!("viewBox=\"0 0 {w} {h}\""))
                && open_tag.contains("width=\"100%\"")
                && !open_tag.contains(&format!("width=\"{w}\""))
                && !open_tag.contains("height=\""),
            "{open_tag}"
        );
        // One panel column (560 px) is enlarged to read at a notebook's font size.
        assert_eq!(notebook_width_px(560), NOTEBOOK_MIN_FIGURE_WIDTH_PX);
        const { assert!(NOTEBOOK_MIN_FIGURE_WIDTH_PX > crate::report::plots::PANEL_WIDTH_PX) };
        let empty = Figure {
            panels: vec![],
            columns: 1,
        };
        assert!(
            figure_svg("fig:empty", &empty).is_err(),
            "a figure without panels is refused, not drawn blank"
        );
    }

    #[test]
    fn number_formats_keep_the_printed_precision() {
        assert_eq!(printed_decimals("13.182"), 3);
        assert_eq!(printed_decimals("-47"), 0);
        assert_eq!(printed_decimals("1.5e-3"), 1);
        assert_eq!(format_significant(3304.01449932, 7), "3304.014");
        assert_eq!(format_significant(1.234567e-5, 3), "1.23e-5");
        assert_eq!(format_significant(0.0, 3), "0");
        assert!(
            looks_numeric("-1.5×10^-3")
                && looks_numeric("+2.00e-4")
                && !looks_numeric("0,1,0")
                && !looks_numeric("—")
        );
    }
}
