//! The paper's tables in their printed shape, for the templates: the rows and columns as
//! printed (term tables keep their N and the integer columns of their combination), each
//! numeric cell holding the regenerated value rounded like the printed one, the printed value,
//! the cell's status and a tooltip (key, deviation, tolerance, reason). Typed view data only:
//! the layout lives in `templates/`: `paper_table.html.tera` (one Tera macro per table, cell,
//! counts) styled by `paper_table.css`, shared by the report's page and by the notebooks
//! ([`render_table_html`], through `notebook_table.html.tera`).

use super::item_links::ItemTargets;
use super::output::file_stem;
use crate::comparison::{ComparisonRow, Status};
use crate::key::{BarPart, Column, Label, ResultKey};
use crate::paper::artifact::{Artifact, TableRows};
use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue, TableShape};
use crate::units::Unit;
use serde::Serialize;
use std::collections::HashMap;

/// The shared table macros (`{% import "paper_table.html" as paper %}`).
pub const TABLE_TEMPLATE: &str = include_str!("../../templates/paper_table.html.tera");
/// The style of the shared tables (`{% include "paper_table.css" %}`).
pub const TABLE_CSS: &str = include_str!("../../templates/paper_table.css");
/// One table on its own with its style, as a notebook shows it.
pub const NOTEBOOK_TABLE_TEMPLATE: &str = include_str!("../../templates/notebook_table.html.tera");

/// A template of this module that Tera refused or failed to render: the file, and Tera's error
/// as the source; the message shows Tera's causes too (the cause says which variable or line
/// failed).
#[derive(Debug, thiserror::Error)]
#[error("template {template}: {}", crate::error_chain::cause_line(source))]
pub struct TableTemplateError {
    pub template: &'static str,
    #[source]
    pub source: tera::Error,
}

/// Adds the shared table partials (`paper_table.html`, `paper_table.css`) and the filters they use
/// (`eqrefs`, `eqrefs_text`: equation labels as references, and the labels of the items of
/// `targets`, those the page shows, as links to them) to a Tera engine; a template that imports
/// or includes them must be added after.
pub fn add_table_partials(tera: &mut tera::Tera, targets: ItemTargets) -> Result<(), TableTemplateError> {
    tera.register_filter("eqrefs", super::equations::html_filter(targets));
    tera.register_filter("eqrefs_text", super::equations::text_filter);
    tera.add_raw_templates([
        ("paper_table.html", TABLE_TEMPLATE),
        ("paper_table.css", TABLE_CSS),
    ])
    .map_err(|source| TableTemplateError {
        template: "templates/paper_table.html.tera",
        source,
    })
}

/// One table as a self-contained HTML fragment (its style included): the report's own markup,
/// for a notebook's output cell.
pub fn render_table_html(view: &PaperTableView) -> Result<String, TableTemplateError> {
    const FILE: &str = "templates/notebook_table.html.tera";
    let fail = |source: tera::Error| TableTemplateError {
        template: FILE,
        source,
    };
    let mut tera = tera::Tera::default();
    // A table shown on its own has no other item to link to.
    add_table_partials(&mut tera, ItemTargets::new())?;
    tera.add_raw_template("notebook_table.html", NOTEBOOK_TABLE_TEMPLATE)
        .map_err(fail)?;
    let mut context = tera::Context::new();
    context.insert("t", view);
    tera.render("notebook_table.html", &context).map_err(fail)
}

/// The view of one label as the report builds it: the published values whose key falls under
/// `label` (a table, or the numbers of one passage of the text, `text:<topic>`), the title and
/// the catalog's caption, each cell's comparison and the artifact's notes. `None` when nothing
/// published has this label. The CSV link is left out (`csv_file` empty): outside the report
/// folder there is no file to point to.
pub fn view_of_label(
    label: &Label,
    published: &PublishedSet,
    rows: &[ComparisonRow],
    artifact: Option<&Artifact>,
) -> Option<PaperTableView> {
    let under_label = |v: &&PublishedValue| v.key.label == *label;
    let table = published
        .tables()
        .iter()
        .find(|t| t.values.iter().any(|v| under_label(&v)))?;
    let values: Vec<&PublishedValue> = published
        .tables()
        .iter()
        .flat_map(|t| t.values.iter())
        .filter(under_label)
        .collect();
    let rows_by_key: HashMap<&ResultKey, &ComparisonRow> = rows.iter().map(|r| (&r.key, r)).collect();
    let title = view_title(label, table);
    let caption = crate::paper::catalog::entry_of(label.as_str())
        .map(|e| e.caption)
        .unwrap_or("Beyond the paper.");
    let mut view = paper_table_view(label, &title, caption, table, &values, &rows_by_key, artifact);
    view.csv_file = String::new();
    Some(view)
}

/// The title shown for the published values of `label`: the table's, or the passage's topic.
pub fn view_title(label: &Label, table: &PublishedTable) -> String {
    match label.topic() {
        Some(topic) => format!("Numbers of the text: {topic}"),
        None => display_name(&table.title),
    }
}

pub use crate::paper::published::printed_decimals;

/// The published number as the paper prints it (`×10^k` appended when the cell has one).
pub fn printed_text(published: &PublishedValue) -> String {
    match published.exponent {
        Some(k) => format!("{}×10^{k}", published.printed),
        None => published.printed.clone(),
    }
}

/// A regenerated number (already in the published unit) rounded like the printed one: same
/// power of ten and, on the mantissa, one decimal more than printed (so that a rounding
/// difference of the last printed digit stays visible).
pub fn format_like_printed(value: f64, published: &PublishedValue) -> String {
    let decimals = published.printed_decimals() + 1;
    match published.exponent {
        Some(k) => format!("{:.decimals$}×10^{k}", value / 10f64.powi(k)),
        None => format!("{value:.decimals$}"),
    }
}

/// A mode of a combination column: its symbol and subscript (`ϖ`, `J`).
#[derive(Debug, Clone, Serialize)]
pub struct ModeColumn {
    pub symbol: String,
    pub subscript: String,
}

/// The Greek symbol and subscript of a proper mode named as in the published files.
pub fn mode_column(name: &str) -> ModeColumn {
    let (base, subscript) = name.split_once('_').unwrap_or((name, ""));
    let symbol = match base {
        "lambda" => "λ",
        "phi" => "φ",
        "varpi" => "ϖ",
        "Omega" => "Ω",
        "omega" => "ω",
        other => other,
    };
    ModeColumn {
        symbol: symbol.into(),
        subscript: subscript.into(),
    }
}

/// One value column as printed: its name and the unit of its cells (when they share one).
#[derive(Debug, Clone, Serialize)]
pub struct ValueColumn {
    pub name: String,
    pub unit: String,
}

/// One printed cell.
#[derive(Debug, Clone, Serialize)]
pub struct CellView {
    /// Regenerated value rounded like the printed one ("—" when not regenerated).
    pub regenerated: String,
    /// The printed value (with its unit when the column has none).
    pub published: String,
    /// reproduced | deviates | missing | quoted.
    pub status: String,
    /// The paper's own numbers contradict this printed cell (counted in the scoreboard).
    pub flagged: bool,
    /// Key, deviation, tolerance and reason, one per line.
    pub tooltip: String,
}

/// One printed row.
#[derive(Debug, Clone, Serialize)]
pub struct PaperRowView {
    /// The body of a table grouped by body (`Janus:T_u` → group `Janus`), shown as a heading
    /// row when it changes.
    pub group: Option<String>,
    /// The row name (non-term tables).
    pub name: String,
    /// The printed N (term tables).
    pub n: String,
    /// The integer combination, "-" for 0 as printed (term tables).
    pub combination: Vec<String>,
    /// One cell per value column; `None` where the paper prints nothing.
    pub cells: Vec<Option<CellView>>,
}

/// Counts of one table.
pub use crate::comparison::Scoreboard as TableCounts;

/// A printed table (or the numbers of one passage of the text), in its printed shape.
#[derive(Debug, Clone, Serialize)]
pub struct PaperTableView {
    pub label: Label,
    /// "Table 12" as the paper numbers it, "Table B1" beyond the paper, empty for a passage of
    /// the text (set by the report's layout).
    pub number: String,
    pub anchor: String,
    pub title: String,
    /// What was regenerated, from what (the catalog's words).
    pub caption: String,
    pub is_term_table: bool,
    pub series: String,
    pub modes: Vec<ModeColumn>,
    pub columns: Vec<ValueColumn>,
    pub rows: Vec<PaperRowView>,
    pub counts: TableCounts,
    /// The reason, when no cell is regenerated and all share one.
    pub all_missing_reason: Option<String>,
    pub notes: Vec<String>,
    pub csv_file: String,
    /// More than seven columns in all: the PDF sets it in smaller type.
    pub wide: bool,
    /// Our computation in full (the artifact's own rows, with what the printed shape has no room
    /// for: extra columns, bars, sensitivities), shown under the printed table; none for a term
    /// table (whose own rows repeat it).
    pub own: Option<OwnRows>,
}

/// An artifact's own rows as the report shows them (under a printed table, or as a figure's
/// numbers), with their CSV file and their LaTeX columns.
#[derive(Debug, Clone, Serialize)]
pub struct OwnRows {
    pub header: Vec<String>,
    /// The rows, the first cell of each a name as a reader expects it ([`display_name`]).
    pub rows: Vec<Vec<String>>,
    pub csv_file: String,
    /// The LaTeX column specification: `l r r …` when the rows fit the text block, else
    /// wrapping columns whose widths follow their cells (the `latex_columns` function).
    pub latex_columns: String,
}

impl OwnRows {
    /// The own rows of the artifact `label`.
    pub fn of(label: &str, table: &TableRows) -> Self {
        let rows: Vec<Vec<String>> = table
            .rows
            .iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(i, c)| if i == 0 { display_name(c) } else { c.clone() })
                    .collect()
            })
            .collect();
        OwnRows {
            latex_columns: latex_columns(&table.header, &rows),
            header: table.header.clone(),
            rows,
            csv_file: Self::csv_file_of(label),
        }
    }

    /// The CSV file of the artifact `label`'s own rows.
    pub fn csv_file_of(label: &str) -> String {
        format!("tables/{}.rows.csv", file_stem(label))
    }
}

/// Characters of `\scriptsize` type that one line of the PDF's text block holds.
const SCRIPTSIZE_CHARACTERS_PER_LINE: usize = 130;

/// The LaTeX columns of a table of strings: left then right-aligned when its widest row fits
/// the line; otherwise wrapping columns sharing 85 % of the line (the rest is the gaps between
/// columns): each at least as wide as its longest word, the rest shared in proportion to its
/// longest cell. When even the longest words do not fit, the plain columns are kept and the
/// PDF scales the table to the line.
fn latex_columns(header: &[String], rows: &[Vec<String>]) -> String {
    let columns = header.len().max(rows.iter().map(Vec::len).max().unwrap_or(0));
    let cells_of = |c: usize| {
        std::iter::once(header)
            .chain(rows.iter().map(Vec::as_slice))
            .filter_map(move |r| r.get(c))
    };
    let longest =
        |c: usize, measure: &dyn Fn(&String) -> usize| cells_of(c).map(measure).max().unwrap_or(1).max(1);
    let widths: Vec<usize> = (0..columns)
        .map(|c| longest(c, &|cell| cell.chars().count()))
        .collect();
    let words: Vec<usize> = (0..columns)
        .map(|c| {
            longest(c, &|cell| {
                cell.split_whitespace()
                    .map(|w| w.chars().count())
                    .max()
                    .unwrap_or(0)
            }) + 1
        })
        .collect();
    let total: usize = widths.iter().map(|w| w + 2).sum();
    let plain = || {
        (0..columns)
            .map(|c| if c == 0 { "l" } else { "r" })
            .collect::<String>()
    };
    let available = 0.85 * SCRIPTSIZE_CHARACTERS_PER_LINE as f64;
    let least: f64 = words.iter().map(|w| *w as f64).sum();
    if total <= SCRIPTSIZE_CHARACTERS_PER_LINE || least > available {
        return plain();
    }
    let slack: Vec<f64> = widths
        .iter()
        .zip(&words)
        .map(|(w, m)| w.saturating_sub(*m) as f64)
        .collect();
    let slack_sum: f64 = slack.iter().sum::<f64>().max(1.0);
    words
        .iter()
        .zip(&slack)
        .map(|(m, extra)| {
            let chars = *m as f64 + (available - least) * extra / slack_sum;
            let share = chars / SCRIPTSIZE_CHARACTERS_PER_LINE as f64;
            format!(">{{\\raggedright\\arraybackslash}}p{{{share:.3}\\linewidth}}")
        })
        .collect()
}

/// Whether rows named `Body:variable` are printed under one heading per variable (the bodies
/// alternate while each variable stays together, as in tab:err) rather than per body.
fn groups_by_variable(row_names: &[String]) -> bool {
    let pairs: Vec<(&str, &str)> = row_names.iter().filter_map(|n| n.split_once(':')).collect();
    let changes = |same: fn(&(&str, &str), &(&str, &str)) -> bool| {
        pairs.windows(2).filter(|w| !same(&w[0], &w[1])).count()
    };
    changes(|a, b| a.1 == b.1) < changes(|a, b| a.0 == b.0)
}

/// The heading of a group of rows that share an output variable, named as the paper's group
/// rows name them (tab:err); another name is shown as it is written.
fn variable_heading(variable: &str) -> String {
    match variable {
        "psi" => "Tidal longitudinal librations ψ".into(),
        "eta" => "Latitudinal librations η".into(),
        "epsilon" => "Obliquity ε".into(),
        other => display_name(other),
    }
}

/// The symbol of an ASCII name of the published files (`varpi` → ϖ), or the word itself.
fn symbol_of_word(word: &str) -> &str {
    match word {
        "lambda" => "λ",
        "phi" => "φ",
        "varpi" => "ϖ",
        "Omega" => "Ω",
        "Omegadot" => "Ω̇",
        "omega" => "ω",
        "psi" => "ψ",
        "eta" => "η",
        "epsilon" => "ε",
        "gamma" => "γ",
        "alpha" => "α",
        "zeta" => "ζ",
        "over" => "/",
        "minus" => "−",
        "pi" => "π",
        other => other,
    }
}

/// A row, column or title name of the published files as a reader expects it: ASCII Greek
/// names as symbols (`varpi_J` → ϖ_J, `alpha_over_Omegadot` → α/Ω̇, `B_minus_A_over_C` →
/// (B − A)/C); a one-letter symbol keeps its subscript (`T_u`), other underscores are spaces.
pub fn display_name(name: &str) -> String {
    if name == "B_minus_A_over_C" {
        return "(B − A)/C".into();
    }
    let mut out = String::new();
    let mut identifier = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            identifier.push(c);
        } else {
            out.push_str(&display_identifier(&identifier));
            identifier.clear();
            out.push(c);
        }
    }
    out.push_str(&display_identifier(&identifier));
    out
}

/// One identifier of [`display_name`]: its underscore-separated words as symbols.
fn display_identifier(identifier: &str) -> String {
    let parts: Vec<&str> = identifier.split('_').filter(|p| !p.is_empty()).collect();
    let mut out = String::new();
    let mut previous_symbol = false;
    for (j, part) in parts.iter().enumerate() {
        // `over` and `minus` are operators only inside a compound name (`alpha_over_Omegadot`).
        let symbol = match *part {
            "over" | "minus" if parts.len() == 1 => part,
            word => symbol_of_word(word),
        };
        let is_symbol = symbol != *part || part.chars().count() == 1;
        if j > 0 {
            let joined = matches!(symbol, "/" | "−") || out.ends_with('/') || out.ends_with('−');
            if !joined {
                let subscript = previous_symbol && part.chars().count() <= 3 && j == parts.len() - 1;
                out.push(if subscript { '_' } else { ' ' });
            }
        }
        out.push_str(symbol);
        previous_symbol = is_symbol;
    }
    out
}

fn display_column(name: &str) -> String {
    match name.split_once('_') {
        Some((head, span)) if span.contains('-') => format!("{head} [{}]", span.replace('-', ":")),
        _ => display_name(name),
    }
}

fn tooltip(row: &ComparisonRow, printed: &str) -> String {
    let mut lines = vec![row.key.to_string(), format!("printed {printed} {}", row.unit)];
    if let Some(v) = row.value {
        lines.push(format!("regenerated {v:.10e} {}", row.unit));
    }
    if let (Some(a), Some(r)) = (row.abs_dev, row.rel_dev) {
        lines.push(format!("deviation {a:+.3e} ({:+.3} %)", 100.0 * r));
    }
    lines.push(format!(
        "tolerance {} [{} · {}]",
        row.tolerance, row.rule, row.class
    ));
    lines.push(format!("status {}", row.status.as_str()));
    let reason = reason_text(row);
    if !reason.is_empty() {
        lines.push(reason);
    }
    lines.join("\n")
}

/// The printed marks of a value around its digits: ≈ or < before, its error bar after.
pub fn printed_with_marks(value: &PublishedValue) -> String {
    let mut text = printed_text(value);
    if value.approx {
        text = format!("≈{text}");
    }
    if value.bound.is_some() {
        text = format!("<{text}");
    }
    match (value.sigma, value.plus, value.minus) {
        (Some(sigma), _, _) => format!("{text} ±{sigma}"),
        (None, Some(plus), Some(minus)) => format!("{text} +{plus}/−{minus}"),
        _ => text,
    }
}

/// The rows of the printed error bars of `value` (sigma, plus, minus), where judged.
pub fn bar_rows<'a>(
    value: &PublishedValue,
    rows_by_key: &HashMap<&ResultKey, &'a ComparisonRow>,
) -> Vec<&'a ComparisonRow> {
    value
        .error_bars()
        .iter()
        .filter_map(|bar| rows_by_key.get(&bar.key).copied())
        .collect()
}

/// The rows of `values` and of their printed error bars.
pub fn rows_with_bars<'a>(
    values: &[&PublishedValue],
    rows_by_key: &HashMap<&ResultKey, &'a ComparisonRow>,
) -> Vec<&'a ComparisonRow> {
    values
        .iter()
        .flat_map(|v| {
            rows_by_key
                .get(&v.key)
                .copied()
                .into_iter()
                .chain(bar_rows(v, rows_by_key))
        })
        .collect()
}

/// Our error bar beside our value, in the form the paper prints it, each part rounded like its
/// printed bar and marked † when it lies outside its tolerance.
fn regenerated_bar_text(value: &PublishedValue, rows_by_key: &HashMap<&ResultKey, &ComparisonRow>) -> String {
    let part = |bar: &PublishedValue| {
        rows_by_key.get(&bar.key).and_then(|row| {
            let v = row.value.filter(|v| v.is_finite())?;
            let mark = if row.status == Status::Deviates { "†" } else { "" };
            Some(format!("{}{mark}", format_like_printed(v, bar)))
        })
    };
    let bars = value.error_bars();
    let of = |bar: BarPart| bars.iter().find(|b| b.key.bar == Some(bar)).and_then(part);
    match (
        value.sigma.is_some(),
        of(BarPart::Sigma),
        of(BarPart::Plus),
        of(BarPart::Minus),
    ) {
        (true, Some(sigma), _, _) => format!(" ±{sigma}"),
        (false, _, Some(plus), Some(minus)) => format!(" +{plus}/−{minus}"),
        _ => String::new(),
    }
}

fn cell_view(
    value: &PublishedValue,
    rows_by_key: &HashMap<&ResultKey, &ComparisonRow>,
    column_has_unit: bool,
) -> CellView {
    let row = rows_by_key.get(&value.key).copied();
    let printed = printed_with_marks(value);
    let published = if column_has_unit || matches!(value.unit, Unit::Unprinted | Unit::One) {
        printed.clone()
    } else {
        format!("{printed} {}", value.unit)
    };
    let Some(row) = row else {
        return CellView {
            regenerated: "—".into(),
            published,
            status: "missing".into(),
            flagged: false,
            tooltip: value.key.to_string(),
        };
    };
    let regenerated = match (row.status, row.value) {
        (Status::Quoted, _) => "quoted".into(),
        (_, Some(v)) if v.is_finite() => {
            let digits = format!(
                "{}{}",
                format_like_printed(v, value),
                regenerated_bar_text(value, rows_by_key)
            );
            // A column whose cells mix units (years and days, degrees and arcminutes) gives each
            // of our values its unit, as each printed one has.
            if column_has_unit || matches!(value.unit, Unit::Unprinted | Unit::One) {
                digits
            } else {
                format!("{digits} {}", value.unit)
            }
        }
        (_, Some(v)) => v.to_string(),
        (_, None) => "—".into(),
    };
    CellView {
        regenerated,
        published,
        status: row.status.as_str().into(),
        flagged: row.print_inconsistency.is_some(),
        tooltip: tooltip(row, &printed),
    }
}

/// The printed shape of `values` (one table, or one passage of the text) with each cell's
/// comparison.
pub fn paper_table_view(
    label: &Label,
    title: &str,
    caption: &str,
    table: &PublishedTable,
    values: &[&PublishedValue],
    rows_by_key: &HashMap<&ResultKey, &ComparisonRow>,
    artifact: Option<&Artifact>,
) -> PaperTableView {
    if label.is_text() {
        return text_passage_view(label, title, caption, values, rows_by_key, artifact);
    }
    let shape = PrintedLayout::of(table, values);
    let rows = shape
        .row_names
        .iter()
        .map(|name| shape.row_view(name, values, rows_by_key))
        .collect();
    let modes = mode_columns(table);
    let wide = modes.len() + shape.value_columns.len() + usize::from(shape.is_term) > 7;
    PaperTableView {
        number: String::new(),
        label: label.clone(),
        anchor: file_stem(label.as_str()),
        title: title.into(),
        caption: caption.into(),
        is_term_table: shape.is_term,
        series: table
            .series
            .map(|s| format!("{s:?}").to_lowercase())
            .unwrap_or_default(),
        modes,
        columns: shape.value_columns,
        rows,
        counts: TableCounts::of(rows_with_bars(values, rows_by_key)),
        all_missing_reason: common_missing_reason(values, rows_by_key),
        notes: artifact.map(|a| a.notes.clone()).unwrap_or_default(),
        csv_file: format!("tables/{}.csv", file_stem(label.as_str())),
        wide,
        own: None,
    }
}

/// The layout of a printed table: its value columns and row names in the order the values
/// first name them, and how its rows are headed.
struct PrintedLayout {
    columns: Vec<Column>,
    /// One per entry of `columns`, as printed in the head.
    value_columns: Vec<ValueColumn>,
    row_names: Vec<String>,
    /// A table of terms (rows are integer combinations of modes).
    is_term: bool,
    /// Rows alternate bodies and are grouped by variable ([`groups_by_variable`]).
    by_variable: bool,
}

impl PrintedLayout {
    /// The layout of `table` from its printed `values`, in their printed shape ([`TableShape`]).
    fn of(table: &PublishedTable, values: &[&PublishedValue]) -> Self {
        let shape = TableShape::of(values.iter().copied());
        let columns: Vec<Column> = shape.columns.iter().map(|&c| c.clone()).collect();
        let row_names: Vec<String> = shape.rows.iter().map(|r| r.to_string()).collect();
        let value_columns = columns
            .iter()
            .map(|c| ValueColumn {
                name: display_column(c.as_str()),
                // The unit the column's cells share, printed in its head (none for `unprinted`).
                unit: shape.shared_unit(c).map_or_else(String::new, |u| u.to_string()),
            })
            .collect();
        PrintedLayout {
            columns,
            value_columns,
            by_variable: groups_by_variable(&row_names),
            row_names,
            is_term: table.is_term_table(),
        }
    }

    /// The printed row `name`: its heading, its N and combination (term tables) and one cell
    /// per value column.
    fn row_view(
        &self,
        name: &str,
        values: &[&PublishedValue],
        rows_by_key: &HashMap<&ResultKey, &ComparisonRow>,
    ) -> PaperRowView {
        let of_row: Vec<&&PublishedValue> = values.iter().filter(|v| v.row == name).collect();
        let cells = self
            .columns
            .iter()
            .zip(&self.value_columns)
            .map(|(c, vc)| {
                of_row
                    .iter()
                    .find(|v| &v.column == c)
                    .map(|v| cell_view(v, rows_by_key, !vc.unit.is_empty()))
            })
            .collect();
        let (group, short) = self.group_and_name(name);
        PaperRowView {
            group,
            name: display_name(&short),
            n: of_row
                .iter()
                .find_map(|v| v.n)
                .map(|n| n.to_string())
                .unwrap_or_default(),
            combination: if self.is_term {
                printed_combination(name)
            } else {
                vec![]
            },
            cells,
        }
    }

    /// The group heading of the row `name` (a body, or a variable when rows are grouped by
    /// variable) and the name left for the row itself; term tables have no groups.
    fn group_and_name(&self, name: &str) -> (Option<String>, String) {
        match name.split_once(':') {
            Some((body, variable)) if !self.is_term && self.by_variable => {
                (Some(variable_heading(variable)), body.to_string())
            }
            Some((g, r)) if !self.is_term => (Some(g.to_string()), r.to_string()),
            _ => (None, name.to_string()),
        }
    }
}

/// The integers of a term row named `k1,k2,…`, with "-" for 0 as the paper prints it.
fn printed_combination(name: &str) -> Vec<String> {
    name.split(',')
        .map(|k| {
            if k.trim() == "0" {
                "-".to_string()
            } else {
                k.trim().to_string()
            }
        })
        .collect()
}

/// The mode columns of a term table (none for another table).
fn mode_columns(table: &PublishedTable) -> Vec<ModeColumn> {
    if table.is_term_table() {
        table
            .combination
            .iter()
            .flatten()
            .map(|m| mode_column(m))
            .collect()
    } else {
        vec![]
    }
}

/// The reason shared by every cell when none is regenerated.
fn common_missing_reason(
    values: &[&PublishedValue],
    rows_by_key: &HashMap<&ResultKey, &ComparisonRow>,
) -> Option<String> {
    let mut reasons = values.iter().map(|v| {
        rows_by_key
            .get(&v.key)
            .filter(|r| r.status == Status::Missing)
            .map(|r| reason_text(r))
    });
    let first = reasons.next()??;
    reasons
        .all(|r| r.as_deref() == Some(first.as_str()))
        .then_some(first)
}

/// The numbers of one passage of the text: one line per number (what it is, ours, the print).
fn text_passage_view(
    label: &Label,
    title: &str,
    caption: &str,
    values: &[&PublishedValue],
    rows_by_key: &HashMap<&ResultKey, &ComparisonRow>,
    artifact: Option<&Artifact>,
) -> PaperTableView {
    let rows = values
        .iter()
        .map(|v| PaperRowView {
            group: None,
            name: format!(
                "{} {}",
                display_name(&v.row.replace(':', " ")),
                display_name(v.column.as_str())
            ),
            n: String::new(),
            combination: vec![],
            cells: vec![Some(cell_view(v, rows_by_key, false))],
        })
        .collect();
    PaperTableView {
        number: String::new(),
        label: label.clone(),
        anchor: file_stem(label.as_str()),
        title: title.into(),
        caption: caption.into(),
        is_term_table: false,
        series: String::new(),
        modes: vec![],
        columns: vec![ValueColumn {
            name: "value".into(),
            unit: String::new(),
        }],
        rows,
        counts: TableCounts::of(rows_with_bars(values, rows_by_key)),
        all_missing_reason: common_missing_reason(values, rows_by_key),
        notes: artifact.map(|a| a.notes.clone()).unwrap_or_default(),
        csv_file: format!("tables/{}.csv", file_stem(label.as_str())),
        wide: false,
        own: None,
    }
}

/// The text of a row's reason and print inconsistency, for display.
pub fn reason_text(row: &ComparisonRow) -> String {
    let reason = row.reason.as_ref().map(|r| r.text().to_string());
    match (reason, &row.print_inconsistency) {
        (Some(r), Some(p)) if !r.contains(p.text.as_str()) => format!("{r} ({p})"),
        (Some(r), _) => r,
        (None, Some(p)) => p.text.clone(),
        (None, None) => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_rows_wrap_when_wider_than_the_line() {
        let narrow = latex_columns(&["a".into(), "b".into()], &[vec!["x".into(), "1.0".into()]]);
        assert_eq!(narrow, "lr");
        let long = "a long cell ".repeat(12);
        let wide = latex_columns(&["a".into(), "b".into()], &[vec![long.clone(), long]]);
        assert_eq!(wide.matches("p{0.425\\linewidth}").count(), 2, "{wide}");
        // A column is never narrower than its longest word.
        let word = "Epimetheus".to_string();
        let skewed = latex_columns(&["a".into(), "b".into()], &[vec![word, "x ".repeat(150)]]);
        let first: f64 = skewed
            .split("p{")
            .nth(1)
            .unwrap()
            .split('\\')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            first * SCRIPTSIZE_CHARACTERS_PER_LINE as f64 >= 11.0 - 1e-9,
            "{skewed}"
        );
    }

    #[test]
    fn ascii_names_read_as_symbols() {
        assert_eq!(display_name("varpi_J"), "ϖ_J");
        assert_eq!(display_name("Omega_E"), "Ω_E");
        assert_eq!(display_name("alpha_over_Omegadot_crit"), "α/Ω̇ crit");
        assert_eq!(display_name("alpha_over_Omegadot"), "α/Ω̇");
        assert_eq!(display_name("B_minus_A_over_C"), "(B − A)/C");
        assert_eq!(display_name("T_u"), "T_u");
        assert_eq!(display_name("value_at_J2000"), "value at J2000");
        assert_eq!(
            display_name("z = e exp(i varpi) for Janus"),
            "z = e exp(i ϖ) for Janus"
        );
        assert_eq!(display_name("Cassini State 4"), "Cassini State 4");
        assert_eq!(
            display_name("removal of lambda - pi over the run"),
            "removal of λ - π over the run"
        );
    }

    #[test]
    fn modes_and_columns_read_as_printed() {
        let m = mode_column("varpi_J");
        assert_eq!((m.symbol.as_str(), m.subscript.as_str()), ("ϖ", "J"));
        assert_eq!(mode_column("lambda").symbol, "λ");
        assert_eq!(
            display_column("amplitude_1998.5-2001.7"),
            "amplitude [1998.5:2001.7]"
        );
        assert_eq!(display_column("Analytical 1"), "Analytical 1");
        assert_eq!(printed_decimals("13.182"), 3);
    }

    #[test]
    fn rows_that_alternate_bodies_are_grouped_by_variable() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        // tab:err: the bodies alternate, each variable stays together.
        assert!(groups_by_variable(&names(&[
            "Janus:psi",
            "Epimetheus:psi",
            "Janus:eta",
            "Epimetheus:eta"
        ])));
        // tab:freqlib-like: each body stays together.
        assert!(!groups_by_variable(&names(&[
            "Janus:T_u",
            "Janus:T_v",
            "Epimetheus:T_u",
            "Epimetheus:T_v"
        ])));
        assert!(!groups_by_variable(&names(&["Janus:psi"])));
        assert_eq!(variable_heading("eta"), "Latitudinal librations η");
    }
}
