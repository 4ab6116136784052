//! The numbers the paper publishes, as data: typed records of the files in
//! `data/published/` and their loader.
//!
//! Each numeric table of the paper (`tab:propmod`, `tab:smajan`, ...,
//! `tab:wobiepi`) has one TOML file named after its LaTeX label with `:`
//! replaced by `_` (`tab_propmod.toml`); `text.toml` holds the numbers that
//! the paper gives only in its running text, captions and appendix. These
//! values are *references for comparison only*: no computing code may read
//! them (see `DESIGN.md`, "Conventions").
//!
//! # File schema
//!
//! ```toml
//! label = "tab:smajan"                         # LaTeX label of the table ("text" for text.toml)
//! title = "Semi-major axis of Janus"          # short description
//! series = "cosine"                            # term tables only: cosine | sine | complex
//! combination = ["lambda", "phi", "varpi_J"]   # term tables only: the integer columns, in order
//! [[value]]
//! key = "tab:smajan/0,1,0/amplitude"           # <label>/<row>/<column>
//! row = "0,1,0"                                 # term tables: integers in `combination` order
//! column = "amplitude"
//! value = 13.182                                # the printed number, in `unit`
//! unit = "km"
//! printed = "13.182"                            # the digits exactly as printed
//! n = 2                                         # term tables: the printed N of the row
//! # optional: sigma = 0.03 | plus = 4.3, minus = 10.8 ; approx = true ; bound = "upper" ;
//! # exponent = -7 (the cell's \times10^{k}, applied to `value`, not to `printed`)
//! ```
//!
//! How each value is judged is not part of these files: the tolerance policy
//! `data/tolerances.toml` (`crate::comparison::policy`) gives every value its tolerance,
//! by kind of quantity and table, with the reasons.
//!
//! In `text.toml` each value also has a `topic` (the passage of the paper) and
//! its key is `text:<topic>/<row>/<column>`; `context` holds a verbatim
//! excerpt of the LaTeX source containing the number.
//!
//! Rows and columns are ASCII names (`lambda`, `varpi_J`, `Omega_E`, `T_u`,
//! `Janus:gamma`, `Analytical 2`, ...). Neither may contain `/`, so that a key
//! splits unambiguously into label, row and column.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::key::{Column, Label, ResultKey};
use crate::units::Unit;
use serde::Deserialize;
use thiserror::Error;

/// How a regenerated value is judged against its published counterpart.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, Deserialize, Default,
)]
#[serde(rename_all = "lowercase")]
pub enum ToleranceClass {
    /// Leaving the tolerance is a failure (CI fails).
    Must,
    /// Leaving the tolerance is reported as a deviation but does not fail CI.
    Should,
    /// Shown for information only; no pass/fail judgement.
    #[default]
    Info,
}

impl fmt::Display for ToleranceClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            ToleranceClass::Must => "must",
            ToleranceClass::Should => "should",
            ToleranceClass::Info => "info",
        };
        f.write_str(name)
    }
}

/// The kind of trigonometric series a term table represents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SeriesKind {
    /// Real series `sum A cos(...)`.
    Cosine,
    /// Real series `sum A sin(...)`.
    Sine,
    /// Complex series `sum A exp(i ...)`.
    Complex,
}

/// Direction of a published inequality (a cell printed as `< x`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// The published number is an upper bound (`< x`).
    Upper,
    /// The published number is a lower bound (`> x`).
    Lower,
}

/// One published number: a cell of a table or a number of the running text.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PublishedValue {
    /// `<label>/<row>/<column>` (`text:<topic>/<row>/<column>` in `text.toml`).
    pub key: ResultKey,
    /// Passage of the running text (only in `text.toml`).
    pub topic: Option<String>,
    /// Row name, or integer combination in term tables.
    pub row: String,
    /// Column name.
    pub column: Column,
    /// The printed number in `unit` (with the cell's `\times10^{k}` applied).
    pub value: f64,
    /// Unit of `value` as printed (`km`, `deg`, `arcmin`, `rad/y`, `d`, `y`, `1`, `1e-3`, ...),
    /// parsed when the file loads: an unknown unit is a [`PublishedError::Parse`] naming the
    /// file and the line.
    pub unit: Unit,
    /// The digits exactly as printed (mantissa only when `exponent` is set).
    pub printed: String,
    /// Power of ten printed after the mantissa (`\times10^{k}`), if any.
    pub exponent: Option<i32>,
    /// Printed `N` of the row, in term tables.
    pub n: Option<i64>,
    /// Symmetric error bar (`± sigma`), in `unit`.
    pub sigma: Option<f64>,
    /// Upper error bar of an asymmetric pair, positive, in `unit`.
    pub plus: Option<f64>,
    /// Lower error bar of an asymmetric pair, positive, in `unit`.
    pub minus: Option<f64>,
    /// The paper marks the number as approximate (`\approx`, "about", "close to").
    #[serde(default)]
    pub approx: bool,
    /// The number is printed as a bound (`< x`, or "up to x" in the text).
    pub bound: Option<Bound>,
    /// Verbatim excerpt of the LaTeX source containing the number (text values).
    pub context: Option<String>,
    /// For a value derived from another's printed error bar: which part of the bar it is (set
    /// by the loader, never transcribed).
    #[serde(skip)]
    pub bar: Option<BarPart>,
}

pub use crate::key::BarPart;

impl PublishedValue {
    /// The printed error bars of this value, each as a published value of its own keyed
    /// `<key>/<part>`, in the value's unit, its digits those of the transcribed bar.
    pub fn error_bars(&self) -> Vec<PublishedValue> {
        [
            (BarPart::Sigma, self.sigma),
            (BarPart::Plus, self.plus),
            (BarPart::Minus, self.minus),
        ]
        .into_iter()
        .filter_map(|(part, bar)| {
            bar.map(|bar| PublishedValue {
                key: self.key.with_bar(part),
                value: bar,
                printed: format!("{bar}"),
                exponent: None,
                n: None,
                sigma: None,
                plus: None,
                minus: None,
                approx: false,
                bound: None,
                context: None,
                bar: Some(part),
                ..self.clone()
            })
        })
        .collect()
    }

    /// Number of decimals of the printed mantissa (`"13.182"` → 3, `"-47"` → 0).
    pub fn printed_decimals(&self) -> usize {
        printed_decimals(&self.printed)
    }

    /// The integer combination of a term-table row (`"1,-1,0"` → `[1, -1, 0]`),
    /// or `None` when the row is not a comma-separated list of integers.
    pub fn combination_multipliers(&self) -> Option<Vec<i64>> {
        self.row
            .split(',')
            .map(|part| part.trim().parse::<i64>().ok())
            .collect()
    }
}

/// Number of decimals written in a printed number (`"13.182"` → 3, `"-47"` → 0).
pub fn printed_decimals(printed: &str) -> usize {
    let mantissa = printed.split(['e', 'E']).next().unwrap_or("");
    mantissa.split_once('.').map_or(0, |(_, decimals)| {
        decimals.chars().take_while(|c| c.is_ascii_digit()).count()
    })
}

/// One file of `data/published/`: a table of the paper, or the text numbers.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PublishedTable {
    /// LaTeX label (`tab:smajan`), or `text`.
    pub label: String,
    /// Short description of the table.
    pub title: String,
    /// Kind of series (term tables only).
    pub series: Option<SeriesKind>,
    /// Names of the integer columns, in table order (term tables only).
    pub combination: Option<Vec<String>>,
    /// The transcribed numbers, in table order.
    #[serde(rename = "value", default)]
    pub values: Vec<PublishedValue>,
    /// File the table was read from (set by the loader).
    #[serde(skip)]
    pub source_file: PathBuf,
}

impl PublishedTable {
    /// Whether this table is a series of periodic terms keyed by integer combinations.
    pub fn is_term_table(&self) -> bool {
        self.combination.is_some()
    }
}

/// The printed shape of one label's values: its rows and its columns, each in the order the paper
/// prints them (the order of first appearance in the transcription). The report's tables, the
/// notebooks' side-by-side tables and the polars frames all lay a table out from it.
#[derive(Debug, Clone)]
pub struct TableShape<'a> {
    /// Row names, in printed order.
    pub rows: Vec<&'a str>,
    /// Columns, in printed order.
    pub columns: Vec<&'a Column>,
    values: Vec<&'a PublishedValue>,
}

impl<'a> TableShape<'a> {
    /// The shape of `values` (one label's printed values).
    pub fn of(values: impl IntoIterator<Item = &'a PublishedValue>) -> Self {
        let values: Vec<&PublishedValue> = values.into_iter().collect();
        let (mut rows, mut columns): (Vec<&str>, Vec<&Column>) = (vec![], vec![]);
        for v in &values {
            if !rows.contains(&v.row.as_str()) {
                rows.push(&v.row);
            }
            if !columns.contains(&&v.column) {
                columns.push(&v.column);
            }
        }
        TableShape {
            rows,
            columns,
            values,
        }
    }

    /// The printed value at `row` and `column`, if the paper prints one there.
    pub fn cell(&self, row: &str, column: &Column) -> Option<&'a PublishedValue> {
        self.values
            .iter()
            .copied()
            .find(|v| v.row == row && v.column == *column)
    }

    /// The printed values of `row`, in printed order.
    pub fn row_values<'s>(&'s self, row: &'s str) -> impl Iterator<Item = &'a PublishedValue> + 's {
        self.values.iter().copied().filter(move |v| v.row == row)
    }

    /// The unit of the first printed value of `column`.
    pub fn first_unit(&self, column: &Column) -> Option<Unit> {
        self.values.iter().find(|v| v.column == *column).map(|v| v.unit)
    }

    /// The unit every printed value of `column` shares, if they share one and it is printed.
    pub fn shared_unit(&self, column: &Column) -> Option<Unit> {
        let mut units = self.values.iter().filter(|v| v.column == *column).map(|v| v.unit);
        match units.next() {
            Some(first) if first != Unit::Unprinted && units.all(|u| u == first) => Some(first),
            _ => None,
        }
    }
}

/// Errors met while loading `data/published/`.
#[derive(Debug, Error)]
pub enum PublishedError {
    /// The directory or a file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// Path that failed.
        path: PathBuf,
        /// Underlying I/O error.
        source: std::io::Error,
    },
    /// A file is not valid TOML or does not follow the schema.
    #[error("{path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Parse {
        /// File that failed to parse.
        path: PathBuf,
        /// 1-based line of the error, when the TOML parser reports a position.
        line: Option<usize>,
        /// Message of the TOML parser.
        message: String,
    },
    /// The directory holds no `*.toml` file.
    #[error("no *.toml file in {dir}")]
    NoFiles {
        /// Directory searched.
        dir: PathBuf,
    },
    /// The label of a value (the file's, with the value's topic) is not a label.
    #[error("{path}: value `{key}`: `{label}` is not a table (`tab:…`), figure or text (`text:…`) label")]
    InvalidLabel {
        /// File holding the value.
        path: PathBuf,
        /// Key of the value.
        key: String,
        /// The label built from the file's label and the topic.
        label: String,
    },
    /// A value's key is not `<label>/<row>/<column>`.
    #[error("{path}: key `{key}` does not match its fields, expected `{expected}`")]
    KeyMismatch {
        /// File holding the value.
        path: PathBuf,
        /// Key as written.
        key: String,
        /// Key built from label, topic, row and column.
        expected: String,
    },
    /// A row, column or topic name is empty or contains `/`.
    #[error("{path}: value `{key}` has an invalid {field} name `{name}` (empty or containing '/')")]
    InvalidName {
        /// File holding the value.
        path: PathBuf,
        /// Key of the value.
        key: String,
        /// `row`, `column` or `topic`.
        field: &'static str,
        /// The offending name.
        name: String,
    },
    /// Two values share a key (within or across files).
    #[error("duplicate key `{key}` in {second} (first seen in {first})")]
    DuplicateKey {
        /// The repeated key.
        key: String,
        /// File of the first occurrence.
        first: PathBuf,
        /// File of the repeated occurrence.
        second: PathBuf,
    },
    /// Two files declare the same label.
    #[error("label `{label}` declared by both {first} and {second}")]
    DuplicateLabel {
        /// The repeated label.
        label: String,
        /// First file.
        first: PathBuf,
        /// Second file.
        second: PathBuf,
    },
    /// The `printed` string of a value is empty.
    #[error("{path}: value `{key}` has an empty `printed` string")]
    EmptyPrinted {
        /// File holding the value.
        path: PathBuf,
        /// Key of the value.
        key: String,
    },
    /// A numeric field is NaN or infinite, or an error bar / tolerance is negative.
    #[error("{path}: value `{key}` has an invalid `{field}` ({number})")]
    InvalidNumber {
        /// File holding the value.
        path: PathBuf,
        /// Key of the value.
        key: String,
        /// Name of the field.
        field: &'static str,
        /// The offending number.
        number: f64,
    },
    /// A term-table row is not an integer combination of the table's length.
    #[error("{path}: value `{key}`: row `{row}` is not {expected} comma-separated integers")]
    InvalidCombination {
        /// File holding the value.
        path: PathBuf,
        /// Key of the value.
        key: String,
        /// Row as written.
        row: String,
        /// Number of integer columns of the table.
        expected: usize,
    },
}

/// All published numbers: every table file of a directory, validated.
#[derive(Debug, Clone, Default)]
pub struct PublishedSet {
    /// Directory the set was loaded from (the tolerance policy sits beside it).
    dir: PathBuf,
    tables: Vec<PublishedTable>,
    /// key → (index in `tables`, index in that table's `values`).
    index: BTreeMap<ResultKey, (usize, usize)>,
    /// The printed error bars of the values, as values of their own (`<key>/sigma`, `…/plus`,
    /// `…/minus`), with the index of the table of the value they belong to.
    bars: Vec<(usize, PublishedValue)>,
    /// Every key, values and bars, → where it is.
    all: BTreeMap<ResultKey, Location>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Location {
    Value(usize, usize),
    Bar(usize),
}

impl PublishedSet {
    /// The value of a key, e.g. `tab:freqlib/T_u/Janus`.
    pub fn get(&self, key: &ResultKey) -> Option<&PublishedValue> {
        self.all.get(key).map(|&at| self.at(at))
    }

    fn at(&self, location: Location) -> &PublishedValue {
        match location {
            Location::Value(t, v) => &self.tables[t].values[v],
            Location::Bar(i) => &self.bars[i].1,
        }
    }

    /// The table a value or a bar belongs to.
    pub fn table_of(&self, key: &ResultKey) -> Option<&PublishedTable> {
        match self.all.get(key)? {
            Location::Value(t, _) => Some(&self.tables[*t]),
            Location::Bar(i) => Some(&self.tables[self.bars[*i].0]),
        }
    }

    /// The printed error bars, each with the table of its value.
    pub fn bars(&self) -> impl Iterator<Item = (&PublishedTable, &PublishedValue)> + '_ {
        self.bars.iter().map(|(t, v)| (&self.tables[*t], v))
    }

    /// The table of a label, e.g. `tab:propmod` (or `text`).
    pub fn table(&self, label: &str) -> Option<&PublishedTable> {
        self.tables.iter().find(|t| t.label == label)
    }

    /// The table that prints the values of `label` (`None` for a passage of the text, whose
    /// values are in `text`).
    pub fn table_of_label(&self, label: &Label) -> Option<&PublishedTable> {
        self.table(label.as_str())
    }

    /// Directory the set was loaded from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The tables, in the sorted order of their file names.
    pub fn tables(&self) -> &[PublishedTable] {
        &self.tables
    }

    /// Every value and every printed error bar, sorted by key (deterministic).
    pub fn iter(&self) -> impl Iterator<Item = &PublishedValue> + '_ {
        self.all.values().map(|&at| self.at(at))
    }

    /// Number of values in the set (error bars included).
    pub fn len(&self) -> usize {
        self.all.len()
    }

    /// Whether the set holds no value.
    pub fn is_empty(&self) -> bool {
        self.index.is_empty()
    }

    /// Adds a validated table, checking its keys against those already present.
    fn insert(&mut self, table: PublishedTable) -> Result<(), PublishedError> {
        if let Some(other) = self.table(&table.label) {
            return Err(PublishedError::DuplicateLabel {
                label: table.label.clone(),
                first: other.source_file.clone(),
                second: table.source_file.clone(),
            });
        }
        let table_index = self.tables.len();
        let mut new_entries = BTreeMap::new();
        for (value_index, value) in table.values.iter().enumerate() {
            let first = match self.index.get(&value.key) {
                Some(&(t, _)) => Some(self.tables[t].source_file.clone()),
                None if new_entries.contains_key(&value.key) => Some(table.source_file.clone()),
                None => None,
            };
            if let Some(first) = first {
                return Err(PublishedError::DuplicateKey {
                    key: value.key.to_string(),
                    first,
                    second: table.source_file.clone(),
                });
            }
            new_entries.insert(value.key.clone(), (table_index, value_index));
        }
        for (key, &(t, v)) in &new_entries {
            self.all.insert(key.clone(), Location::Value(t, v));
        }
        for value in &table.values {
            for bar in value.error_bars() {
                self.all.insert(bar.key.clone(), Location::Bar(self.bars.len()));
                self.bars.push((table_index, bar));
            }
        }
        self.index.extend(new_entries);
        self.tables.push(table);
        Ok(())
    }
}

/// Reads every `*.toml` file of `dir`, in sorted file-name order, and
/// validates it (see [`parse_published_table`]); keys must be unique across
/// all files.
pub fn load_published_dir(dir: impl AsRef<Path>) -> Result<PublishedSet, PublishedError> {
    let dir = dir.as_ref();
    let io_error = |source| PublishedError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io_error)? {
        let path = entry.map_err(io_error)?.path();
        if path.is_file() && path.extension().is_some_and(|ext| ext == "toml") {
            files.push(path);
        }
    }
    if files.is_empty() {
        return Err(PublishedError::NoFiles {
            dir: dir.to_path_buf(),
        });
    }
    files.sort();
    let mut set = PublishedSet {
        dir: dir.to_path_buf(),
        ..PublishedSet::default()
    };
    for path in files {
        let text = std::fs::read_to_string(&path).map_err(|source| PublishedError::Io {
            path: path.clone(),
            source,
        })?;
        let table = parse_published_table(&text, &path)?;
        set.insert(table)?;
    }
    Ok(set)
}

/// Parses and validates the text of one published-table file; `path` is
/// only used to name the file in errors and is stored in the table.
///
/// Checks: valid TOML following the schema (unknown fields are errors);
/// `key == label/row/column` (`label:topic/row/column` when a topic is set);
/// row, column and topic non-empty and free of `/`; `printed` non-empty;
/// `value`, error bars and tolerances finite (bars and tolerances
/// non-negative); in term tables, rows made of as many integers as
/// `combination` has names; keys unique within the file.
pub fn parse_published_table(text: &str, path: &Path) -> Result<PublishedTable, PublishedError> {
    let mut table: PublishedTable = toml::from_str(text).map_err(|err| PublishedError::Parse {
        path: path.to_path_buf(),
        line: err.span().map(|span| line_of_offset(text, span.start)),
        message: err.message().to_string(),
    })?;
    table.source_file = path.to_path_buf();
    let mut seen = BTreeMap::new();
    for value in &table.values {
        validate_value(&table, value)?;
        if seen.insert(&value.key, ()).is_some() {
            return Err(PublishedError::DuplicateKey {
                key: value.key.to_string(),
                first: table.source_file.clone(),
                second: table.source_file.clone(),
            });
        }
    }
    Ok(table)
}

/// 1-based line number of a byte offset in `text`.
fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Checks one value against the rules of [`parse_published_table`].
fn validate_value(table: &PublishedTable, value: &PublishedValue) -> Result<(), PublishedError> {
    let path = || table.source_file.clone();
    let key = || value.key.to_string();
    let names = [("row", Some(&value.row)), ("topic", value.topic.as_ref())];
    for (field, name) in names {
        if let Some(name) = name {
            if name.is_empty() || name.contains('/') {
                return Err(PublishedError::InvalidName {
                    path: path(),
                    key: key(),
                    field,
                    name: name.clone(),
                });
            }
        }
    }
    let label = match &value.topic {
        Some(topic) => format!("{}:{topic}", table.label),
        None => table.label.clone(),
    };
    let expected = Label::parse(&label)
        .map_err(|_| PublishedError::InvalidLabel {
            path: path(),
            key: key(),
            label,
        })?
        .key(&value.row, &value.column);
    if value.key != expected {
        return Err(PublishedError::KeyMismatch {
            path: path(),
            key: key(),
            expected: expected.to_string(),
        });
    }
    if value.printed.trim().is_empty() {
        return Err(PublishedError::EmptyPrinted {
            path: path(),
            key: key(),
        });
    }
    let invalid = |field, number| PublishedError::InvalidNumber {
        path: path(),
        key: key(),
        field,
        number,
    };
    if !value.value.is_finite() {
        return Err(invalid("value", value.value));
    }
    let non_negative = [
        ("sigma", value.sigma),
        ("plus", value.plus),
        ("minus", value.minus),
    ];
    for (field, number) in non_negative {
        if let Some(number) = number {
            if !number.is_finite() || number < 0.0 {
                return Err(invalid(field, number));
            }
        }
    }
    if let Some(combination) = &table.combination {
        let multipliers = value.combination_multipliers();
        if multipliers.map(|m| m.len()) != Some(combination.len()) {
            return Err(PublishedError::InvalidCombination {
                path: path(),
                key: key(),
                row: value.row.clone(),
                expected: combination.len(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
label = "tab:demo"
title = "Demo"
series = "sine"
combination = ["lambda", "phi"]
[[value]]
key = "tab:demo/1,-1/amplitude"
row = "1,-1"
column = "amplitude"
value = 2.5
unit = "km"
printed = "2.5"
n = 1
"#;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("published-test-{}-{}", name, std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn reads_a_valid_file_and_finds_its_value() {
        let dir = temp_dir("good");
        std::fs::write(dir.join("tab_demo.toml"), GOOD).unwrap();
        let set = load_published_dir(&dir).unwrap();
        let value = set.get(&"tab:demo/1,-1/amplitude".parse().unwrap()).unwrap();
        assert_eq!(value.value, 2.5);
        assert_eq!(value.combination_multipliers(), Some(vec![1, -1]));
        assert_eq!(set.tables()[0].series, Some(SeriesKind::Sine));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn malformed_file_error_names_file_and_line() {
        let dir = temp_dir("malformed");
        std::fs::write(dir.join("tab_a.toml"), GOOD).unwrap();
        // Line 5 lacks the closing quote.
        std::fs::write(
            dir.join("tab_b.toml"),
            "label = \"tab:b\"\ntitle = \"B\"\n[[value]]\nkey = \"tab:b/x/y\"\nrow = \"x\n",
        )
        .unwrap();
        let err = load_published_dir(&dir).unwrap_err();
        match &err {
            PublishedError::Parse { path, line, .. } => {
                assert!(path.ends_with("tab_b.toml"), "{err}");
                assert_eq!(*line, Some(5), "{err}");
            }
            other => panic!("unexpected error {other}"),
        }
        assert!(err.to_string().contains("tab_b.toml:5"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn unknown_unit_is_an_error_naming_file_line_and_unit() {
        let text = GOOD.replace("unit = \"km\"", "unit = \"parsec\"");
        let err = parse_published_table(&text, Path::new("tab_demo.toml")).unwrap_err();
        match &err {
            PublishedError::Parse { path, line, message } => {
                assert!(path.ends_with("tab_demo.toml"), "{err}");
                assert_eq!(*line, Some(11), "{err}");
                assert!(message.contains("unknown unit `parsec`"), "{err}");
            }
            other => panic!("unexpected error {other}"),
        }
        let table = parse_published_table(GOOD, Path::new("tab_demo.toml")).unwrap();
        assert_eq!(table.values[0].unit, Unit::Km);
    }

    #[test]
    fn unknown_field_is_rejected() {
        let text = GOOD.replace("n = 1", "nn = 1");
        let err = parse_published_table(&text, Path::new("x.toml")).unwrap_err();
        assert!(matches!(err, PublishedError::Parse { .. }), "{err}");
    }

    #[test]
    fn duplicate_key_across_files_is_an_error_naming_both_files() {
        let dir = temp_dir("duplicate");
        // `text` with topic `drift` and a table labelled `text:drift` build the same key.
        let with_topic = "label = \"text\"\ntitle = \"T\"\n[[value]]\nkey = \"text:drift/J/x\"\ntopic = \"drift\"\nrow = \"J\"\ncolumn = \"x\"\nvalue = 1.0\nunit = \"1\"\nprinted = \"1\"\n";
        let without_topic = "label = \"text:drift\"\ntitle = \"T\"\n[[value]]\nkey = \"text:drift/J/x\"\nrow = \"J\"\ncolumn = \"x\"\nvalue = 1.0\nunit = \"1\"\nprinted = \"1\"\n";
        std::fs::write(dir.join("a.toml"), with_topic).unwrap();
        std::fs::write(dir.join("b.toml"), without_topic).unwrap();
        let err = load_published_dir(&dir).unwrap_err();
        match &err {
            PublishedError::DuplicateKey { key, first, second } => {
                assert_eq!(key, "text:drift/J/x");
                assert!(first.ends_with("a.toml") && second.ends_with("b.toml"), "{err}");
            }
            other => panic!("unexpected error {other}"),
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn duplicate_key_within_a_file_and_duplicate_label_are_errors() {
        let dir = temp_dir("duplicate-within");
        let doubled = format!("{GOOD}{}", &GOOD[GOOD.find("[[value]]").unwrap()..]);
        std::fs::write(dir.join("tab_demo.toml"), doubled).unwrap();
        let err = load_published_dir(&dir).unwrap_err();
        match &err {
            PublishedError::DuplicateKey { key, second, .. } => {
                assert_eq!(key, "tab:demo/1,-1/amplitude");
                assert!(second.ends_with("tab_demo.toml"));
            }
            other => panic!("unexpected error {other}"),
        }
        let dir2 = temp_dir("duplicate-label");
        std::fs::write(dir2.join("tab_a.toml"), GOOD).unwrap();
        std::fs::write(dir2.join("tab_b.toml"), GOOD.replace("amplitude", "phase")).unwrap();
        let err = load_published_dir(&dir2).unwrap_err();
        assert!(matches!(err, PublishedError::DuplicateLabel { .. }), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
        std::fs::remove_dir_all(&dir2).unwrap();
    }

    #[test]
    fn key_must_match_label_row_column() {
        let text = GOOD.replace(
            "key = \"tab:demo/1,-1/amplitude\"",
            "key = \"tab:demo/1,-1/phase\"",
        );
        let err = parse_published_table(&text, Path::new("tab_demo.toml")).unwrap_err();
        match err {
            PublishedError::KeyMismatch { expected, .. } => {
                assert_eq!(expected, "tab:demo/1,-1/amplitude")
            }
            other => panic!("unexpected error {other}"),
        }
    }

    #[test]
    fn empty_printed_non_finite_value_and_bad_row_are_errors() {
        let empty = GOOD.replace("printed = \"2.5\"", "printed = \" \"");
        assert!(matches!(
            parse_published_table(&empty, Path::new("a.toml")),
            Err(PublishedError::EmptyPrinted { .. })
        ));
        let nan = GOOD.replace("value = 2.5", "value = nan");
        assert!(matches!(
            parse_published_table(&nan, Path::new("a.toml")),
            Err(PublishedError::InvalidNumber { field: "value", .. })
        ));
        let bad_row = GOOD.replace("1,-1", "1,-1,0");
        assert!(matches!(
            parse_published_table(&bad_row, Path::new("a.toml")),
            Err(PublishedError::InvalidCombination { expected: 2, .. })
        ));
        let slash = GOOD.replace("row = \"1,-1\"", "row = \"1/-1\"");
        assert!(matches!(
            parse_published_table(&slash, Path::new("a.toml")),
            Err(PublishedError::InvalidName { field: "row", .. })
        ));
        // A column is typed where the file is read: one holding a `/` fails there, naming the
        // file, the line and the column.
        let slash = GOOD.replace("column = \"amplitude\"", "column = \"a/b\"");
        let err = parse_published_table(&slash, Path::new("a.toml")).unwrap_err();
        match &err {
            PublishedError::Parse { line, message, .. } => {
                assert_eq!(*line, Some(9), "{err}");
                assert!(message.contains("column `a/b`"), "{err}");
            }
            other => panic!("unexpected error {other}"),
        }
    }

    #[test]
    fn text_values_key_includes_topic() {
        let text = r#"
label = "text"
title = "Text"
[[value]]
key = "text:drift/Janus:e/slope_per_year"
topic = "drift"
row = "Janus:e"
column = "slope_per_year"
value = 3.9e-6
unit = "y^-1"
printed = "3.9"
exponent = -6
"#;
        let table = parse_published_table(text, Path::new("text.toml")).unwrap();
        assert_eq!(table.values[0].exponent, Some(-6));
        let wrong = text.replace("topic = \"drift\"", "topic = \"drifts\"");
        assert!(matches!(
            parse_published_table(&wrong, Path::new("text.toml")),
            Err(PublishedError::KeyMismatch { .. })
        ));
    }

    #[test]
    fn missing_directory_is_an_io_error_naming_it() {
        let err = load_published_dir("/nonexistent/published-dir").unwrap_err();
        assert!(err.to_string().contains("/nonexistent/published-dir"), "{err}");
    }
}
