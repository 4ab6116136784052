//! Checks the transcription of the paper's published numbers
//! (`data/published/*.toml`) against the paper's LaTeX source, when the
//! source is present at `../shared/paper/000_bb4f2f26f9eacd3a.txt` relative
//! to the crate root. Without it the check is skipped, except in CI
//! (the environment variable `JANUS_CI` set, as `.ci/run` does), where a
//! missing source fails the test.
//!
//! For every transcribed table the test parses the `tabular` environment of
//! the table carrying that `\label`, reads each row's key (the integer
//! combination of term tables, or the row name, prefixed by its group), and
//! requires a one-to-one match between the numeric cells of the value
//! columns and the TOML values: same printed digits, same value, same
//! exponent, error bars, approximation and bound markers, and the unit the
//! cell or its table states. Numbers of `text.toml` must occur, with their
//! error bars, inside a verbatim excerpt of the body text.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

use janus_epimetheus::paper::published::{
    load_published_dir, Bound, PublishedSet, PublishedValue, SeriesKind,
};

// Every label the transcription must cover (plus `text`): the paper's tables as the library's
// catalog lists them, which the transcription test holds to the order of the `\label{tab:…}`s
// of the LaTeX source.
use janus_epimetheus::paper::catalog::PAPER_TABLES as EXPECTED_LABELS;

/// Numeric cells deliberately left out of the transcription, as
/// (`key`, reason). Every other numeric cell of a transcribed table must be
/// transcribed. Currently empty: cells without a value (`-`, `--`,
/// `\infty`) are not numeric, and the text column `Origin` of `tab:propmod`
/// is not a value column.
const NOT_TRANSCRIBED: &[(&str, &str)] = &[];

mod common;
use common::paper_source_path as paper_path;

fn published_dir() -> PathBuf {
    common::crate_root().join("data/published")
}

// ---------------------------------------------------------------------------
// Cells

/// A numeric table cell, normalised.
#[derive(Debug, Clone, PartialEq)]
struct Cell {
    /// Mantissa digits as printed (commas kept).
    printed: String,
    /// `\times10^{k}` following the mantissa.
    exponent: Option<i32>,
    /// The number, exponent applied.
    value: f64,
    /// Unit word printed in the cell (`deg` for `^{\circ}`).
    unit: Option<String>,
    approx: bool,
    upper_bound: bool,
    sigma: Option<f64>,
    plus: Option<f64>,
    minus: Option<f64>,
}

/// Unit words that may follow a number inside a cell.
const CELL_UNITS: [&str; 7] = ["deg", "d", "y", "arcmin", "arcsec", "km", "km^3/s^2"];

/// Reads a decimal number (optional sign, digits, commas, point) at the start
/// of `s`; returns it and the rest of the string.
fn take_number(s: &str) -> Option<(&str, &str)> {
    let bytes = s.as_bytes();
    let mut end = 0;
    if end < bytes.len() && (bytes[end] == b'-' || bytes[end] == b'+') {
        end += 1;
    }
    let digits_start = end;
    while end < bytes.len() && (bytes[end].is_ascii_digit() || bytes[end] == b'.' || bytes[end] == b',') {
        end += 1;
    }
    let body = &s[digits_start..end];
    if !body.bytes().any(|b| b.is_ascii_digit()) {
        return None;
    }
    // A trailing comma belongs to the sentence, not to the number.
    let trimmed_end = digits_start + body.trim_end_matches([',', '.']).len();
    Some((&s[..trimmed_end], &s[trimmed_end..]))
}

/// Reads `\times10^{k}` or `\times10^k` at the start of `s`.
fn take_exponent(s: &str) -> Option<(i32, &str)> {
    let rest = s.trim_start().strip_prefix("\\times10^")?;
    let (inside, rest) = match rest.strip_prefix('{') {
        Some(braced) => {
            let close = braced.find('}')?;
            (&braced[..close], &braced[close + 1..])
        }
        None => {
            let len = rest
                .bytes()
                .take_while(|b| b.is_ascii_digit() || *b == b'-')
                .count();
            (&rest[..len], &rest[len..])
        }
    };
    Some((inside.trim().parse().ok()?, rest))
}

fn decimal(mantissa: &str, exponent: Option<i32>) -> f64 {
    let digits = mantissa.replace(',', "");
    let text = match exponent {
        Some(k) => format!("{digits}e{k}"),
        None => digits,
    };
    text.parse().unwrap_or_else(|_| panic!("not a number: {text}"))
}

/// Reads a number and an optional exponent; returns the number and the rest.
fn take_scaled(s: &str) -> Option<(f64, &str)> {
    let (mantissa, rest) = take_number(s.trim_start())?;
    match take_exponent(rest) {
        Some((k, rest)) => Some((decimal(mantissa, Some(k)), rest)),
        None => Some((decimal(mantissa, None), rest)),
    }
}

/// Normalises a LaTeX cell: `None` when it carries no number (`-`, `--`,
/// `\infty`, empty); an error when it holds text the test does not understand.
fn parse_cell(raw: &str) -> Result<Option<Cell>, String> {
    let trimmed = raw.trim();
    if trimmed.is_empty() || trimmed == "-" || trimmed == "--" || trimmed.contains("\\infty") {
        return Ok(None);
    }
    let approx = trimmed.contains("\\approx");
    let mut s = trimmed
        .replace("\\approx", " ")
        .replace("^{\\circ}", " deg ")
        // tab:param writes km^3 s^-2 as `km$^3$.s$^{-2}$`; the schema's unit is km^3/s^2.
        .replace("km$^3$.s$^{-2}$", " km^3/s^2 ")
        .replace('$', " ");
    s = s.trim().to_string();
    let upper_bound = s.starts_with('<');
    if upper_bound {
        s = s[1..].to_string();
    }
    let (mut plus, mut minus) = (None, None);
    if let Some(start) = s.find("^{+") {
        let after = &s[start + 3..];
        let (p, after) = take_number(after).ok_or_else(|| format!("bad upper bar in `{raw}`"))?;
        let after = after
            .strip_prefix("}_{-")
            .ok_or_else(|| format!("bad bars in `{raw}`"))?;
        let (m, after) = take_number(after).ok_or_else(|| format!("bad lower bar in `{raw}`"))?;
        let after = after
            .strip_prefix('}')
            .ok_or_else(|| format!("bad bars in `{raw}`"))?;
        plus = Some(decimal(p, None));
        minus = Some(decimal(m, None));
        s = format!("{} {}", &s[..start], after);
    }
    let mut sigma = None;
    if let Some(start) = s.find("\\pm") {
        let (bar, after) = take_scaled(&s[start + 3..]).ok_or_else(|| format!("bad ± bar in `{raw}`"))?;
        sigma = Some(bar);
        s = format!("{} {}", &s[..start], after);
    }
    let (mantissa, rest) = take_number(s.trim_start()).ok_or_else(|| format!("no number in `{raw}`"))?;
    let mantissa = mantissa.to_string();
    let (exponent, rest) = match take_exponent(rest) {
        Some((k, rest)) => (Some(k), rest.to_string()),
        None => (None, rest.to_string()),
    };
    let words: Vec<&str> = rest.split_whitespace().collect();
    let unit = match words.as_slice() {
        [] => None,
        [word] if CELL_UNITS.contains(word) => Some(word.to_string()),
        _ => return Err(format!("unexpected text {words:?} in cell `{raw}`")),
    };
    Ok(Some(Cell {
        value: decimal(&mantissa, exponent),
        printed: mantissa,
        exponent,
        unit,
        approx,
        upper_bound,
        sigma,
        plus,
        minus,
    }))
}

// ---------------------------------------------------------------------------
// LaTeX tables

/// A `table` environment of the paper, split into header and body rows.
struct LatexTable {
    /// The whole environment (caption included).
    source: String,
    /// Header rows (before the first single `\tableline`), multicolumns expanded.
    header: Vec<Vec<String>>,
    /// Body rows, multicolumns expanded.
    body: Vec<Vec<String>>,
}

/// Splits a row on `&`, expanding `\multicolumn{k}{..}{text}` into k copies of `text`.
fn split_cells(row: &str) -> Vec<String> {
    let mut cells = Vec::new();
    // An escaped ampersand (`Pioneer \& Voyager`) is text, not a column separator.
    let row = row.replace("\\&", "\u{1}");
    for cell in row.split('&') {
        let restored = cell.replace('\u{1}', "\\&");
        let cell = restored.trim();
        if let Some(rest) = cell.strip_prefix("\\multicolumn{") {
            let close = rest.find('}').expect("multicolumn count");
            let count: usize = rest[..close].parse().expect("multicolumn count");
            let rest = &rest[close + 1..];
            let rest = &rest[rest.find('}').expect("multicolumn spec") + 1..];
            let text = rest
                .trim()
                .strip_prefix('{')
                .and_then(|r| r.strip_suffix('}'))
                .expect("multicolumn text");
            cells.extend(std::iter::repeat_n(text.trim().to_string(), count));
        } else {
            cells.push(cell.to_string());
        }
    }
    cells
}

/// Finds every `table` environment with a `\label{...}`.
fn latex_tables(paper: &str) -> BTreeMap<String, LatexTable> {
    let mut tables = BTreeMap::new();
    let mut search_from = 0;
    while let Some(start) = paper[search_from..].find("\\begin{table}") {
        let start = search_from + start;
        let end = start + paper[start..].find("\\end{table}").expect("unterminated table");
        search_from = end;
        let source = &paper[start..end];
        let Some(label_at) = source.find("\\label{") else {
            continue;
        };
        let label_rest = &source[label_at + 7..];
        let label = label_rest[..label_rest.find('}').unwrap()].to_string();
        let tab_start = source.find("\\begin{tabular}").expect("tabular");
        let after_begin = &source[tab_start + "\\begin{tabular}".len()..];
        let spec_close = after_begin.find('}').unwrap();
        let content = &after_begin[spec_close + 1..after_begin.find("\\end{tabular}").unwrap()];
        let mut segments = content.split("\\tableline").filter(|seg| !seg.trim().is_empty());
        let rows_of = |seg: &str| -> Vec<Vec<String>> {
            seg.split("\\\\")
                .filter(|row| !row.trim().is_empty())
                .map(split_cells)
                .collect()
        };
        let header = segments.next().map(rows_of).unwrap_or_default();
        let body = segments.flat_map(rows_of).collect();
        tables.insert(
            label,
            LatexTable {
                source: source.to_string(),
                header,
                body,
            },
        );
    }
    tables
}

/// Removes LaTeX markup from a header or row-name cell: `$`, `\`, braces.
fn plain(text: &str) -> String {
    let stripped: String = text
        .chars()
        .filter(|c| !matches!(c, '$' | '\\' | '{' | '}'))
        .collect();
    stripped.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// ASCII name of a printed orbital argument (`ascnode` is printed for Ω).
fn argument_name(text: &str) -> String {
    plain(text).replace("ascnode", "Omega")
}

/// ASCII name of a printed row name, after the key rules of the schema.
fn row_name(raw: &str) -> Result<String, String> {
    let text = plain(raw);
    let mapped = match text.as_str() {
        "alpha (y^-1)" => "alpha",
        "alpha/dotascnode" => "alpha_over_Omegadot",
        "(alpha/dotascnode)_crit" => "alpha_over_Omegadot_crit",
        "gamma (^circ)" => "gamma",
        "psi (^circ)" => "psi",
        "Mean obliquity (arcsec)" => "Mean obliquity",
        // tab:param: Saturn's radii, J2 and GM, the moons' GM, radius and moments.
        "mathcalR_saturn (mean)" => "R_mean",
        "(equatorial)" => "R_equatorial",
        "J_2saturn" | "J_2" => "J2",
        "C_22" => "C22",
        "mathcalGM_saturn" | "mathcalGM_J" | "mathcalGM_E" => "GM",
        "mathcalR" => "R",
        "A/MmathcalR^2" => "A_over_MR2",
        "B/MmathcalR^2" => "B_over_MR2",
        "C/MmathcalR^2" => "C_over_MR2",
        other => {
            let name = other.replace("ascnode", "Omega");
            if name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ' ')
            {
                return Ok(name);
            }
            return Err(format!("unmapped row name `{raw}` (plain `{other}`)"));
        }
    };
    Ok(mapped.to_string())
}

// ---------------------------------------------------------------------------
// Layouts: how each table is read. Written from the paper, independently of
// the TOML files; the header text of each column is checked against it.

#[derive(Clone, Copy)]
enum Column {
    /// The printed `N` of a term table.
    N,
    /// An integer column of a term table (the argument's ASCII name).
    Integer(&'static str),
    /// The row-name column of named tables.
    RowName,
    /// A value column: its ASCII name and fragments its header must contain.
    Value(&'static str, &'static [&'static str]),
    /// A non-numeric column (its header fragment).
    Text(&'static str),
}

#[derive(Clone, Copy, PartialEq)]
enum Rows {
    /// Rows keyed by the integer combination.
    Terms,
    /// Rows keyed by their name.
    Named,
    /// Group rows `Body & & ...` prefix the following rows: `Body:row`.
    GroupedByBody,
    /// Group rows `& \multicolumn{..}{variable}`: keys `Body:variable`.
    GroupedByVariable,
}

struct Layout {
    label: &'static str,
    rows: Rows,
    columns: Vec<Column>,
    /// `series` expected from the caption, for term tables.
    series: Option<SeriesKind>,
}

fn term(
    label: &'static str,
    n_column: bool,
    integers: &[&'static str],
    values: &[&'static str],
    series: SeriesKind,
) -> Layout {
    let mut columns = Vec::new();
    if n_column {
        columns.push(Column::N);
    }
    columns.extend(integers.iter().map(|&name| Column::Integer(name)));
    // Term-table value headers start with the capitalised column name, except tab:obli2's body columns.
    for &name in values {
        let fragment: &'static [&'static str] = match name {
            "amplitude" => &["Amplitude"],
            "phase" => &["Phase"],
            "period" => &["Period"],
            "Janus" => &["Amplitude", "Janus"],
            "Epimetheus" => &["Amplitude", "Epimetheus"],
            other => panic!("no header fragment for {other}"),
        };
        columns.push(Column::Value(name, fragment));
    }
    Layout {
        label,
        rows: Rows::Terms,
        columns,
        series: Some(series),
    }
}

fn named(label: &'static str, rows: Rows, values: &[(&'static str, &'static [&'static str])]) -> Layout {
    let mut columns = vec![Column::RowName];
    columns.extend(
        values
            .iter()
            .map(|&(name, fragments)| Column::Value(name, fragments)),
    );
    Layout {
        label,
        rows,
        columns,
        series: None,
    }
}

fn layouts() -> Vec<Layout> {
    use SeriesKind::{Complex, Cosine, Sine};
    let amp_period = ["amplitude", "period"];
    let amp_phase_period = ["amplitude", "phase", "period"];
    let bodies: &[(&'static str, &'static [&'static str])] =
        &[("Janus", &["Janus"]), ("Epimetheus", &["Epimetheus"])];
    let mut propmod = named(
        "tab:propmod",
        Rows::Named,
        &[
            ("frequency", &["Frequency", "rad/y"]),
            ("phase", &["Phase at J2000"]),
            ("period", &["Period"]),
        ],
    );
    propmod.columns.push(Column::Text("Origin"));
    propmod.columns.push(Column::Value("JSP2008", &["JSP2008"]));
    vec![
        propmod,
        term(
            "tab:smajan",
            true,
            &["lambda", "phi", "varpi_J"],
            &amp_period,
            Cosine,
        ),
        term(
            "tab:smaepim",
            true,
            &["lambda", "phi", "varpi_E"],
            &amp_period,
            Cosine,
        ),
        named(
            "tab:meanmotion",
            Rows::Named,
            &[
                ("1998.5-2001.7", &["[1998.5:2001.7]"]),
                ("2002.5-2005.7", &["[2002.5:2005.7]"]),
            ],
        ),
        named("tab:freqlib", Rows::Named, bodies),
        term(
            "tab:longijan",
            true,
            &["lambda", "phi", "varpi_J"],
            &amp_phase_period,
            Sine,
        ),
        term(
            "tab:latijan",
            true,
            &["lambda", "phi", "Omega_J"],
            &amp_phase_period,
            Sine,
        ),
        term(
            "tab:longiepi",
            true,
            &["lambda", "phi", "varpi_E"],
            &amp_phase_period,
            Sine,
        ),
        term(
            "tab:latiepi",
            true,
            &["lambda", "phi", "Omega_E"],
            &amp_phase_period,
            Sine,
        ),
        term(
            "tab:obli2",
            false,
            &["lambda", "phi", "varpi"],
            &["Janus", "Epimetheus", "period"],
            Cosine,
        ),
        named(
            "tab:err",
            Rows::GroupedByVariable,
            &[("amplitude", &["Amplitude"]), ("error", &["Error"])],
        ),
        named(
            "tab:forlongi",
            Rows::Named,
            &[
                (
                    "frequency_1998.5-2001.7",
                    &["[1998.5:2001.7]", "Frequency", "rad/y"],
                ),
                ("amplitude_1998.5-2001.7", &["[1998.5:2001.7]", "Amplitude"]),
                (
                    "frequency_2002.5-2005.7",
                    &["[2002.5:2005.7]", "Frequency", "rad/y"],
                ),
                ("amplitude_2002.5-2005.7", &["[2002.5:2005.7]", "Amplitude"]),
            ],
        ),
        {
            let mut param = named("tab:param", Rows::GroupedByBody, &[("value", &["Values"])]);
            param.columns.push(Column::Text("References"));
            param
        },
        named("tab:lescassini", Rows::Named, bodies),
        named(
            "tab:companafrek",
            Rows::GroupedByBody,
            &[
                ("Numerical", &["Numerical"]),
                ("HS 2004", &["HS 2004"]),
                ("Analytical 1", &["Analytical 1"]),
                ("Analytical 2", &["Analytical 2"]),
            ],
        ),
        named(
            "tab:compamplibra",
            Rows::GroupedByBody,
            &[
                ("Numerical", &["Numerical"]),
                ("Analytical 1", &["Analytical 1"]),
                ("Analytical 2", &["Analytical 2"]),
            ],
        ),
        named(
            "tab:observ",
            Rows::Named,
            &[
                ("B_minus_A_over_C", &["(B-A)/C"]),
                ("a", &["a (km)"]),
                ("b", &["b (km)"]),
                ("c", &["c (km)"]),
            ],
        ),
        named("tab:uncert", Rows::Named, bodies),
        named(
            "tab:compobserv",
            Rows::GroupedByBody,
            &[
                ("ttb2009", &["ttb2009"]),
                ("Our simulations", &["Our simulations"]),
                ("Mean values", &["Mean values"]),
            ],
        ),
        named(
            "tab:lapla",
            Rows::Named,
            &[
                ("GM", &["GM", "km^3.s^-2"]),
                ("a", &["a km"]),
                ("omega", &["omega"]),
                ("sin_i", &["sin i_k"]),
            ],
        ),
        term("tab:lambjan", true, &["phi", "omega"], &amp_period, Sine),
        term(
            "tab:zjan",
            true,
            &["lambda", "phi", "varpi_J"],
            &amp_period,
            Complex,
        ),
        term("tab:zetajan", true, &["Omega_J", "omega"], &amp_period, Complex),
        term("tab:lambepim", true, &["phi"], &amp_period, Sine),
        term(
            "tab:zepim",
            true,
            &["lambda", "phi", "varpi_E"],
            &amp_period,
            Complex,
        ),
        term(
            "tab:zetaepim",
            true,
            &["phi", "Omega_E", "omega"],
            &amp_period,
            Complex,
        ),
        term(
            "tab:wobijan",
            true,
            &["lambda", "phi", "Omega_J"],
            &amp_phase_period,
            Complex,
        ),
        term(
            "tab:wobiepi",
            true,
            &["lambda", "phi", "varpi_E", "Omega_E"],
            &amp_phase_period,
            Complex,
        ),
    ]
}

/// Unit of a cell that prints none, as the table states it elsewhere
/// (column header, row name or caption); `None` when the paper states none.
fn stated_unit(label: &str, row: &str, column: &str) -> Option<&'static str> {
    let unit = match (label, column) {
        // Header "Amplitude (km)".
        ("tab:smajan" | "tab:smaepim", "amplitude") => "km",
        // Captions: "in arcseconds".
        ("tab:latijan" | "tab:latiepi", "amplitude") => "arcsec",
        ("tab:obli2", "Janus" | "Epimetheus") => "arcsec",
        // Header "Frequency (rad/y)"; the JSP2008 column lists frequencies of the same modes.
        ("tab:propmod", "frequency" | "JSP2008") => "rad/y",
        // Mean motions: the table prints no unit; they are the rad/y slopes of the mean longitudes.
        ("tab:meanmotion", _) => "rad/y",
        // Third header row "rad/y".
        ("tab:forlongi", "frequency_1998.5-2001.7" | "frequency_2002.5-2005.7") => "rad/y",
        // Row names "alpha (y^-1)"; the ratios are pure numbers.
        ("tab:lescassini", _) => match row {
            "alpha" => "y^-1",
            "alpha_over_Omegadot" | "alpha_over_Omegadot_crit" => "1",
            _ => return None,
        },
        // Caption: "periods (in days)".
        ("tab:companafrek", _) => "d",
        // Header "(B-A)/C" is a ratio; "a (km)" etc.
        ("tab:observ", "B_minus_A_over_C") => "1",
        ("tab:observ", _) => "km",
        // tab:param: J2, C22 and the moments are pure numbers (the radii and GM print their unit).
        ("tab:param", _) if !row.ends_with(":GM") && !row.contains(":R") => "1",
        // Row names "gamma (deg)", "Mean obliquity (arcsec)".
        ("tab:uncert", _) => match row {
            "gamma" | "psi" => "deg",
            "Mean obliquity" => "arcsec",
            _ => return None,
        },
        // The bare "0" offsets of the "Mean values" column, in the degrees of their rows.
        ("tab:compobserv", "Mean values") if row.ends_with("offset") => "deg",
        // Header units "km^3.s^-2" and "km"; sin i is a pure number; omega has no printed unit.
        ("tab:lapla", "GM") => "km^3/s^2",
        ("tab:lapla", "a") => "km",
        ("tab:lapla", "sin_i") => "1",
        ("tab:lapla", "omega") => "unprinted",
        // Header "Amplitude (rad)".
        ("tab:lambjan" | "tab:lambepim", "amplitude") => "rad",
        // Header "Amplitude (times10^3)": values are in units of 1e-3.
        ("tab:zjan" | "tab:zetajan" | "tab:zepim" | "tab:zetaepim", "amplitude") => "1e-3",
        // Captions: "in meters".
        ("tab:wobijan" | "tab:wobiepi", "amplitude") => "m",
        _ => return None,
    };
    Some(unit)
}

/// A numeric cell located in a table: its key parts and the printed `N`.
struct LocatedCell {
    row: String,
    column: String,
    n: Option<i64>,
    cell: Cell,
}

/// Reads the numeric value cells of a table, keyed as the schema prescribes.
fn read_table(layout: &Layout, table: &LatexTable) -> Result<Vec<LocatedCell>, String> {
    let width = layout.columns.len();
    // Header check: every value/text column's combined header holds its fragments.
    for (index, column) in layout.columns.iter().enumerate() {
        let header: String = table
            .header
            .iter()
            .filter_map(|row| row.get(index))
            .map(|c| plain(c))
            .collect::<Vec<_>>()
            .join(" ");
        match column {
            Column::N if header != "N" => return Err(format!("column {index}: header `{header}` is not N")),
            Column::Integer(name) if argument_name(&header) != *name => {
                return Err(format!(
                    "column {index}: header `{header}` is not the argument {name}"
                ))
            }
            Column::Value(name, fragments) => {
                for fragment in *fragments {
                    if !header.contains(fragment) {
                        return Err(format!(
                            "column {index} ({name}): header `{header}` lacks `{fragment}`"
                        ));
                    }
                }
            }
            Column::Text(fragment) if !header.contains(fragment) => {
                return Err(format!("column {index}: header `{header}` lacks `{fragment}`"))
            }
            _ => {}
        }
    }
    let mut located = Vec::new();
    let mut group: Option<String> = None;
    let mut previous_row_name = String::new();
    for cells in &table.body {
        if cells.len() != width {
            return Err(format!(
                "row {cells:?} has {} cells, layout has {width}",
                cells.len()
            ));
        }
        // Group rows.
        match layout.rows {
            Rows::GroupedByBody if cells[1..].iter().all(|c| c.is_empty()) => {
                group = Some(row_name(&cells[0])?);
                continue;
            }
            Rows::GroupedByVariable if cells[0].is_empty() => {
                let variable = match plain(&cells[1]).as_str() {
                    "Tidal longitudinal librations" => "psi",
                    "Latitudinal librations" => "eta",
                    "Obliquity epsilon" => "epsilon",
                    other => return Err(format!("unknown variable group `{other}`")),
                };
                group = Some(variable.to_string());
                continue;
            }
            _ => {}
        }
        let mut n = None;
        let mut integers = Vec::new();
        let mut name = String::new();
        let mut origin = String::new();
        for (column, cell) in layout.columns.iter().zip(cells) {
            match column {
                Column::N => {
                    n = Some(
                        plain(cell)
                            .parse::<i64>()
                            .map_err(|_| format!("bad N `{cell}`"))?,
                    )
                }
                Column::Integer(_) => {
                    let text = plain(cell);
                    let multiplier = if text == "-" {
                        0
                    } else {
                        text.parse::<i64>().map_err(|_| format!("bad integer `{cell}`"))?
                    };
                    integers.push(multiplier.to_string());
                }
                Column::RowName => name = row_name(cell)?,
                Column::Text(_) => origin = plain(cell),
                Column::Value(..) => {}
            }
        }
        let row = match layout.rows {
            Rows::Terms => integers.join(","),
            Rows::Named => {
                // tab:propmod continues the lambda row on a second line (empty name).
                if name.is_empty() {
                    name = previous_row_name.clone();
                }
                previous_row_name = name.clone();
                name
            }
            Rows::GroupedByBody => format!("{}:{}", group.as_deref().ok_or("row before any group")?, name),
            Rows::GroupedByVariable => {
                format!("{}:{}", name, group.as_deref().ok_or("row before any group")?)
            }
        };
        for (column, cell) in layout.columns.iter().zip(cells) {
            let Column::Value(column_name, _) = column else {
                continue;
            };
            let Some(parsed) =
                parse_cell(cell).map_err(|e| format!("row `{row}`, column {column_name}: {e}"))?
            else {
                continue;
            };
            // The two JSP2008 values of the lambda mode are keyed by their origin (lambda_J, lambda_E).
            let row = if layout.label == "tab:propmod" && *column_name == "JSP2008" && row == "lambda" {
                origin.clone()
            } else {
                row.clone()
            };
            located.push(LocatedCell {
                row,
                column: column_name.to_string(),
                n,
                cell: parsed,
            });
        }
    }
    Ok(located)
}

/// Compares one TOML value with its LaTeX cell; returns the differences.
fn compare(label: &str, value: &PublishedValue, located: &LocatedCell, n_column: bool) -> Vec<String> {
    let cell = &located.cell;
    let mut problems = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            problems.push(format!("{}: {what}", value.key));
        }
    };
    check(
        value.printed == cell.printed,
        format!(
            "printed `{}` but the cell prints `{}`",
            value.printed, cell.printed
        ),
    );
    check(
        value.value == cell.value,
        format!("value {} but the cell reads {}", value.value, cell.value),
    );
    check(
        value.exponent == cell.exponent,
        format!(
            "exponent {:?} but the cell has {:?}",
            value.exponent, cell.exponent
        ),
    );
    check(
        value.sigma == cell.sigma,
        format!("sigma {:?} but the cell has {:?}", value.sigma, cell.sigma),
    );
    check(
        value.plus == cell.plus,
        format!("plus {:?} but the cell has {:?}", value.plus, cell.plus),
    );
    check(
        value.minus == cell.minus,
        format!("minus {:?} but the cell has {:?}", value.minus, cell.minus),
    );
    check(
        value.approx == cell.approx,
        format!("approx {} but the cell has {}", value.approx, cell.approx),
    );
    check(
        (value.bound == Some(Bound::Upper)) == cell.upper_bound && value.bound != Some(Bound::Lower),
        format!(
            "bound {:?} but the cell upper bound is {}",
            value.bound, cell.upper_bound
        ),
    );
    let expected_unit = cell
        .unit
        .as_deref()
        .or_else(|| stated_unit(label, &located.row, &located.column));
    match expected_unit {
        Some(unit) => check(
            value.unit.as_str() == unit,
            format!("unit `{}` but the paper states `{unit}`", value.unit),
        ),
        None => check(
            false,
            "the paper states no unit for this cell; add it to stated_unit".to_string(),
        ),
    }
    if n_column {
        check(
            value.n == located.n,
            format!("n {:?} but the row prints N = {:?}", value.n, located.n),
        );
    } else {
        check(
            value.n.is_none(),
            "n given but the table prints no N column".to_string(),
        );
    }
    problems
}

fn series_from_caption(source: &str) -> Option<SeriesKind> {
    if source.contains("series are in cosine") {
        Some(SeriesKind::Cosine)
    } else if source.contains("series are in sine") {
        Some(SeriesKind::Sine)
    } else if source.contains("series are in complex exponentials") {
        Some(SeriesKind::Complex)
    } else {
        None
    }
}

/// Checks one table both ways; returns the problems found.
fn check_table(layout: &Layout, latex: &LatexTable, set: &PublishedSet) -> Vec<String> {
    let label = layout.label;
    let Some(toml_table) = set.table(label) else {
        return vec![format!("{label}: no TOML file")];
    };
    let mut problems = Vec::new();
    if layout.rows == Rows::Terms {
        let integers: Vec<String> = layout
            .columns
            .iter()
            .filter_map(|c| {
                if let Column::Integer(name) = c {
                    Some(name.to_string())
                } else {
                    None
                }
            })
            .collect();
        if toml_table.combination.as_ref() != Some(&integers) {
            problems.push(format!(
                "{label}: combination {:?}, table columns {integers:?}",
                toml_table.combination
            ));
        }
        let caption_series = series_from_caption(&latex.source);
        if caption_series != layout.series || toml_table.series != caption_series {
            problems.push(format!(
                "{label}: series {:?} in TOML, {:?} in the caption, {:?} in the layout",
                toml_table.series, caption_series, layout.series
            ));
        }
    } else if toml_table.combination.is_some() || toml_table.series.is_some() {
        problems.push(format!(
            "{label}: not a term table but TOML gives series/combination"
        ));
    }
    let located = match read_table(layout, latex) {
        Ok(located) => located,
        Err(e) => return vec![format!("{label}: cannot read the LaTeX table: {e}")],
    };
    let n_column = layout.columns.iter().any(|c| matches!(c, Column::N));
    let mut by_key = BTreeMap::new();
    for cell in &located {
        let key = format!("{label}/{}/{}", cell.row, cell.column);
        if by_key.insert(key.clone(), cell).is_some() {
            problems.push(format!("{key}: two cells of the paper map to this key"));
        }
    }
    // Forward: every transcribed value is the number of its cell.
    for value in &toml_table.values {
        match by_key.get(&value.key.to_string()) {
            Some(cell) => problems.extend(compare(label, value, cell, n_column)),
            None => problems.push(format!("{}: no such numeric cell in the paper", value.key)),
        }
    }
    // Reverse: every numeric cell is transcribed, or excused.
    let excused: BTreeSet<&str> = NOT_TRANSCRIBED.iter().map(|(key, _)| *key).collect();
    for key in by_key.keys() {
        let published = key.parse().ok().and_then(|key| set.get(&key));
        if published.is_none() && !excused.contains(key.as_str()) {
            problems.push(format!("{key}: numeric cell of the paper not transcribed"));
        }
    }
    problems
}

// ---------------------------------------------------------------------------
// Running text

fn collapse_whitespace(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Whether `needle` occurs in `haystack` as a whole number (not inside a longer one).
fn contains_number(haystack: &str, needle: &str) -> bool {
    haystack.match_indices(needle).any(|(at, _)| {
        let before = haystack[..at].chars().next_back();
        let after = haystack[at + needle.len()..].chars().next();
        let is_numeric = |c: Option<char>| c.is_some_and(|c| c.is_ascii_digit() || c == '.');
        // "13" inside "13,000" is the start of a longer number.
        let thousands_follow =
            after == Some(',') && haystack[at + needle.len() + 1..].starts_with(|c: char| c.is_ascii_digit());
        !(is_numeric(before) || is_numeric(after) || thousands_follow)
    })
}

/// All `\pm` bars of a LaTeX excerpt, exponents applied.
fn plus_minus_bars(context: &str) -> Vec<f64> {
    context
        .match_indices("\\pm")
        .filter_map(|(at, _)| take_scaled(&context[at + 3..]).map(|(bar, _)| bar))
        .collect()
}

fn check_text(set: &PublishedSet, body: &str) -> Vec<String> {
    let Some(table) = set.table("text") else {
        return vec!["text.toml is missing".to_string()];
    };
    let body = collapse_whitespace(body);
    let mut problems = Vec::new();
    for value in &table.values {
        let key = &value.key;
        let Some(context) = value.context.as_deref() else {
            problems.push(format!("{key}: text values need a `context` excerpt"));
            continue;
        };
        let context = collapse_whitespace(context);
        if !body.contains(&context) {
            problems.push(format!("{key}: context `{context}` does not occur in the paper"));
            continue;
        }
        let needle = match value.exponent {
            Some(k) => format!("{}\\times10^{{{k}}}", value.printed),
            None => value.printed.clone(),
        };
        if !contains_number(&context, &needle) {
            problems.push(format!("{key}: `{needle}` not found in its context `{context}`"));
        }
        if value.value != decimal(&value.printed, value.exponent) {
            problems.push(format!(
                "{key}: value {} is not the printed {needle}",
                value.value
            ));
        }
        match value.sigma {
            Some(sigma) if !plus_minus_bars(&context).contains(&sigma) => problems.push(format!(
                "{key}: sigma {sigma} not among the bars {:?} of its context",
                plus_minus_bars(&context)
            )),
            None if !plus_minus_bars(&context).is_empty() => {
                problems.push(format!("{key}: context has a ± bar but sigma is absent"))
            }
            _ => {}
        }
        let says_approx = ["\\approx", "about", "close to"]
            .iter()
            .any(|word| context.contains(word));
        if value.approx != says_approx {
            problems.push(format!(
                "{key}: approx = {} but the context says approximate: {says_approx}",
                value.approx
            ));
        }
        let says_bound =
            context.contains(&format!("<{needle}")) || context.contains(&format!("up to {needle}"));
        if (value.bound == Some(Bound::Upper)) != says_bound {
            problems.push(format!(
                "{key}: bound {:?} but the context gives an upper bound: {says_bound}",
                value.bound
            ));
        }
    }
    problems
}

// ---------------------------------------------------------------------------
// Tests

#[test]
fn every_expected_label_has_a_file() {
    let set = load_published_dir(published_dir()).expect("data/published loads");
    for label in EXPECTED_LABELS.iter().chain(std::iter::once(&"text")) {
        let table = set.table(label).unwrap_or_else(|| panic!("no file for {label}"));
        let expected_file = format!("{}.toml", label.replace(':', "_"));
        assert!(
            table.source_file.ends_with(&expected_file),
            "{label} read from {:?}",
            table.source_file
        );
        assert!(!table.values.is_empty(), "{label} has no values");
    }
    assert_eq!(
        set.tables().len(),
        EXPECTED_LABELS.len() + 1,
        "unexpected extra files in data/published"
    );
}

#[test]
fn transcription_matches_the_latex_source() {
    let path = paper_path();
    let paper = match std::fs::read_to_string(&path) {
        Ok(paper) => paper,
        Err(e) if std::env::var_os("JANUS_CI").is_some() => {
            panic!(
                "{}: {e} (the paper's LaTeX source is required in CI, JANUS_CI is set)",
                path.display()
            )
        }
        Err(_) => {
            println!("transcription test skipped: {} not found", path.display());
            return;
        }
    };
    let in_source_order: Vec<&str> = paper
        .match_indices("\\label{tab:")
        .filter_map(|(at, _)| {
            let label = &paper[at + "\\label{".len()..];
            label.find('}').map(|end| &label[..end])
        })
        .collect();
    assert_eq!(
        in_source_order,
        EXPECTED_LABELS.to_vec(),
        "the catalog's tables are the paper's, in its order"
    );
    let set = load_published_dir(published_dir()).expect("data/published loads");
    let tables = latex_tables(&paper);
    let mut problems = Vec::new();
    let mut checked_values = 0;
    for layout in layouts() {
        match tables.get(layout.label) {
            Some(latex) => {
                problems.extend(check_table(&layout, latex, &set));
                checked_values += set.table(layout.label).map_or(0, |t| t.values.len());
            }
            None => problems.push(format!("{}: no table with this label in the paper", layout.label)),
        }
    }
    let laid_out: BTreeSet<&str> = layouts().iter().map(|l| l.label).collect();
    assert_eq!(
        laid_out,
        EXPECTED_LABELS.iter().copied().collect(),
        "layouts must cover exactly the expected labels"
    );
    let body_start = paper.find("\\begin{document}").expect("document body");
    let body_end = paper.find("\\end{document}").unwrap_or(paper.len());
    problems.extend(check_text(&set, &paper[body_start..body_end]));
    checked_values += set.table("text").map_or(0, |t| t.values.len());
    assert!(
        problems.is_empty(),
        "{} transcription problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
    // The error bars are derived from their values' sigma, plus and minus, checked above.
    let values = set.iter().filter(|v| v.bar.is_none()).count();
    assert_eq!(checked_values, values, "every published value is checked");
    println!(
        "transcription: {checked_values} values checked against {}",
        path.display()
    );
}

// The test's own readers, on synthetic cells and tables.

#[test]
fn cell_parser_reads_the_paper_notations() {
    let cell = parse_cell("$3304.35631\\pm5.658\\times10^{-5}$")
        .unwrap()
        .unwrap();
    assert_eq!(
        (cell.printed.as_str(), cell.value, cell.sigma),
        ("3304.35631", 3304.35631, Some(5.658e-5))
    );
    let cell = parse_cell("$-9.9^{+4.9}_{-13.4}$ $^{\\circ}$").unwrap().unwrap();
    assert_eq!(
        (cell.value, cell.plus, cell.minus, cell.unit.as_deref()),
        (-9.9, Some(4.9), Some(13.4), Some("deg"))
    );
    let cell = parse_cell("$\\approx-0.34\\pm0.03^{\\circ}$").unwrap().unwrap();
    assert!(cell.approx && cell.sigma == Some(0.03) && cell.unit.as_deref() == Some("deg"));
    let cell = parse_cell("$1.32712442076\\times10^{11}$").unwrap().unwrap();
    assert_eq!(
        (cell.printed.as_str(), cell.exponent, cell.value),
        ("1.32712442076", Some(11), 1.32712442076e11)
    );
    let cell = parse_cell("$3.7931208\\times10^7$").unwrap().unwrap();
    assert_eq!(cell.exponent, Some(7));
    let cell = parse_cell("$<1^{\\circ}$").unwrap().unwrap();
    assert!(cell.upper_bound && cell.value == 1.0);
    let cell = parse_cell("$-17.52$ arcmin").unwrap().unwrap();
    assert_eq!((cell.value, cell.unit.as_deref()), (-17.52, Some("arcmin")));
    for empty in ["-", "--", "", "$\\infty$"] {
        assert_eq!(parse_cell(empty), Ok(None));
    }
    assert!(
        parse_cell("$\\lambda_J$").is_err(),
        "text is not silently taken for a number"
    );
    assert!(
        parse_cell("$1.0$ furlongs").is_err(),
        "unknown units are rejected"
    );
}

#[test]
fn table_reader_keys_rows_and_detects_a_wrong_digit() {
    let paper = r"\begin{table}\caption{Demo. The series are in sine.\label{tab:demo}}
\begin{tabular}{r|rrrr}
\tableline\tableline
 N & $\lambda$ & $\phi$ & Amplitude & Period \\
\tableline
 $1$ & $1$ & - & $2.50$ & $0.69735$ d \\
 $2$ & $1$ & $-1$ & $-1.5$ & $\infty$ \\
\tableline
\end{tabular}
\end{table}";
    let tables = latex_tables(paper);
    let layout = term(
        "tab:demo",
        true,
        &["lambda", "phi"],
        &["amplitude", "period"],
        SeriesKind::Sine,
    );
    let cells = read_table(&layout, &tables["tab:demo"]).unwrap();
    let keys: Vec<String> = cells.iter().map(|c| format!("{}/{}", c.row, c.column)).collect();
    assert_eq!(keys, ["1,0/amplitude", "1,0/period", "1,-1/amplitude"]);
    assert_eq!(cells[0].cell.printed, "2.50");
    assert_eq!(cells[2].n, Some(2));
    assert_eq!(
        series_from_caption(&tables["tab:demo"].source),
        Some(SeriesKind::Sine)
    );

    let value = |printed: &str, unit: &str| PublishedValue {
        key: "tab:demo/1,0/amplitude".parse().unwrap(),
        topic: None,
        row: "1,0".into(),
        column: "amplitude".into(),
        value: printed.parse().unwrap(),
        unit: unit.parse().unwrap(),
        printed: printed.into(),
        exponent: None,
        n: Some(1),
        sigma: None,
        plus: None,
        minus: None,
        approx: false,
        bound: None,
        context: None,
        bar: None,
    };
    // The demo label has no stated unit: a unitless cell is reported, as is a wrong digit.
    assert_eq!(
        compare("tab:demo", &value("2.50", "km"), &cells[0], true).len(),
        1
    );
    assert_eq!(
        compare("tab:smajan", &value("2.50", "km"), &cells[0], true),
        Vec::<String>::new()
    );
    assert_eq!(
        compare("tab:smajan", &value("2.05", "km"), &cells[0], true).len(),
        2
    );
    assert_eq!(
        compare("tab:smajan", &value("2.5", "km"), &cells[0], true).len(),
        1,
        "trailing zeros matter"
    );
}

#[test]
fn text_checker_finds_numbers_and_their_bars() {
    assert!(contains_number("of about $850$ km", "850"));
    assert!(!contains_number("up to 13,000 km", "13"));
    assert!(!contains_number("3304.356301", "3304.35"));
    assert_eq!(
        plus_minus_bars(r"(3.93785\times10^{-6}\pm1.708\times10^{-7})t"),
        vec![1.708e-7]
    );
}
