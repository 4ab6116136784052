//! Writing the report directory: the [`ReportTransaction`] (in `transaction.rs`, re-exported
//! here) stages the whole report beside it and swaps it in with one rename at commit; a run
//! that fails or is killed before leaves the previous report untouched.
//! Also the serialisations that must be byte-identical from one run to the next:
//! `results.json` and the CSV tables (no timestamp, fixed order, shortest round-trip floats).

use crate::comparison::{Comparison, ComparisonRow};
use crate::paper::artifact::TableRows;
use std::path::{Path, PathBuf};

/// Errors of writing or reading report files; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    #[error("cannot read {path}: {source}")]
    Read { path: PathBuf, source: std::io::Error },
    #[error("{path}: not a results file: {source}")]
    ResultsFormat {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("cannot serialise results.json: {0}")]
    Serialise(#[from] serde_json::Error),
    #[error(transparent)]
    Transaction(#[from] TransactionError),
}

pub use super::transaction::{ReportTransaction, TransactionError};

/// File name stem of a label: `tab:freqlib` → `tab_freqlib` (as in `data/published/`).
pub fn file_stem(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

pub use crate::comparison::golden::ResultsFile;

/// The text of `results.json` (pretty-printed, rows in key order, newline-terminated).
pub fn results_json(
    ephemeris: &str,
    code_version: &str,
    comparison: &Comparison,
) -> Result<String, OutputError> {
    let file = ResultsFile {
        ephemeris: ephemeris.to_string(),
        code_version: code_version.to_string(),
        results: comparison.rows.clone(),
        beyond_paper: comparison.beyond_paper.clone(),
        scoreboard: Some(crate::comparison::Scoreboard::of(&comparison.rows)),
    };
    let mut text = serde_json::to_string_pretty(&file)?;
    text.push('\n');
    Ok(text)
}

/// Writes the golden snapshot of `comparison` (its `results.json`, code version `golden
/// snapshot`) to `path`, atomically.
pub fn write_golden_snapshot(
    path: &Path,
    ephemeris: &str,
    comparison: &Comparison,
) -> Result<(), OutputError> {
    let text = results_json(ephemeris, "golden snapshot", comparison)?;
    crate::atomic_file::write_atomically(path, text).map_err(|source| OutputError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a `results.json` back (an error names the file and what is wrong).
pub fn read_results_file(path: &Path) -> Result<ResultsFile, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|source| OutputError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| OutputError::ResultsFormat {
        path: path.to_path_buf(),
        source,
    })
}

/// One CSV field, quoted when it holds a comma, quote or line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn csv_line(fields: &[String]) -> String {
    let mut line = fields.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(",");
    line.push('\n');
    line
}

/// Shortest round-trip text of a float (`""` for none), so CSV values read back exactly.
fn csv_number(value: Option<f64>) -> String {
    value.map(|v| format!("{v:?}")).unwrap_or_default()
}

/// One row of a comparison CSV: the published cell's row and column and the comparison.
#[derive(Debug, Clone)]
pub struct CsvComparisonRow<'a> {
    pub row: &'a str,
    pub column: &'a str,
    pub printed: &'a str,
    pub comparison: &'a ComparisonRow,
}

/// A table's comparison as CSV: one line per published cell, regenerated beside published.
pub fn comparison_csv(rows: &[CsvComparisonRow<'_>]) -> String {
    let header = [
        "key",
        "row",
        "column",
        "unit",
        "published_printed",
        "published",
        "regenerated",
        "abs_dev",
        "rel_dev",
        "tolerance",
        "class",
        "status",
        "reason",
    ];
    let mut out = csv_line(&header.map(String::from));
    for r in rows {
        let c = r.comparison;
        out.push_str(&csv_line(&[
            c.key.to_string(),
            r.row.to_string(),
            r.column.to_string(),
            c.unit.to_string(),
            r.printed.to_string(),
            csv_number(Some(c.published)),
            csv_number(c.value),
            csv_number(c.abs_dev),
            csv_number(c.rel_dev),
            c.tolerance.clone(),
            c.class.to_string(),
            c.status.as_str().to_string(),
            c.reason
                .as_ref()
                .map(|r| r.text().to_string())
                .unwrap_or_default(),
        ]));
    }
    out
}

/// A regenerated table (an artifact's own rows) as CSV.
pub fn rows_csv(table: &TableRows) -> String {
    let mut out = csv_line(&table.header);
    for row in &table.rows {
        out.push_str(&csv_line(row));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::comparison::{Reason, Status};
    use crate::paper::published::ToleranceClass;
    use crate::units::Unit;

    fn row(key: &str, status: Status) -> ComparisonRow {
        ComparisonRow {
            key: key.parse().unwrap(),
            value: Some(0.1 + 0.2),
            unit: Unit::Day,
            published: 0.3,
            abs_dev: Some(0.1 + 0.2 - 0.3),
            rel_dev: None,
            rule: "test".into(),
            tolerance: "rel 0.01".into(),
            class: ToleranceClass::Must,
            status,
            reason: Some(Reason::Unexplained {
                text: "a, \"quoted\" reason".into(),
            }),
            print_inconsistency: None,
            explanation: None,
            provenance: Default::default(),
            known_unexplained: None,
            signed_abs_dev: None,
            input_rounding_rel: None,
            analysis_window_rel: None,
        }
    }

    #[test]
    fn results_json_round_trips_floats_exactly() {
        let rows = vec![
            row("tab:x/a/b", Status::Reproduced),
            row("tab:x/a/c", Status::Deviates),
        ];
        let comparison = Comparison {
            rows: rows.clone(),
            beyond_paper: vec![],
        };
        let text = results_json("builtin", "0.1.0", &comparison).unwrap();
        let dir = std::env::temp_dir().join(format!("je-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.json");
        std::fs::write(&path, &text).unwrap();
        let file = read_results_file(&path).unwrap();
        assert_eq!(file.results, rows);
        assert_eq!(file.ephemeris, "builtin");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn csv_quotes_fields_that_need_it() {
        let table = TableRows {
            header: vec!["a".into(), "b".into()],
            rows: vec![vec!["1,5".into(), "say \"x\"".into()]],
        };
        assert_eq!(rows_csv(&table), "a,b\n\"1,5\",\"say \"\"x\"\"\"\n");
        assert_eq!(csv_number(Some(0.1 + 0.2)), "0.30000000000000004");
    }
}
