//! Writing the report directory: every file is first written into a staging directory beside
//! the report, then moved into place by renames only when the whole report has been rendered.
//! A run that fails before [`ReportTransaction::commit`] leaves the previous report untouched.
//! Also the serialisations that must be byte-identical from one run to the next:
//! `results.json` and the CSV tables (no timestamp, fixed order, shortest round-trip floats).

use crate::comparison::{Comparison, ComparisonRow};
use crate::paper::artifact::TableRows;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Errors of writing or reading report files; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    #[error("cannot read {path}: {source}")]
    Read { path: PathBuf, source: std::io::Error },
    #[error("{path}: not a results file: {message}")]
    ResultsFormat { path: PathBuf, message: String },
    #[error("cannot serialise results.json: {0}")]
    Serialise(#[from] serde_json::Error),
}

/// Files of the report directory managed by the report (anything else there is left alone).
fn is_managed(relative: &Path) -> bool {
    let s = relative.to_string_lossy();
    matches!(s.as_ref(), "index.html" | "paper.tex" | "paper.pdf" | "results.json")
        || ((s.starts_with("figures/") || s.starts_with("tables/")) && !s.ends_with(".gitkeep"))
}

/// A report being written: files go to a staging directory until [`commit`](Self::commit).
#[derive(Debug)]
pub struct ReportTransaction {
    final_dir: PathBuf,
    staging_dir: PathBuf,
    staged: BTreeSet<PathBuf>,
    committed: bool,
}

impl ReportTransaction {
    /// Starts a report in `out_dir` (created if needed); the staging directory is a hidden
    /// sibling inside it, on the same file system so that renames are atomic.
    pub fn begin(out_dir: &Path) -> Result<Self, OutputError> {
        std::fs::create_dir_all(out_dir).map_err(|source| OutputError::Write { path: out_dir.to_path_buf(), source })?;
        static TRANSACTIONS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let number = TRANSACTIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let staging_dir = out_dir.join(format!(".staging-{}-{number}", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging_dir);
        std::fs::create_dir_all(&staging_dir).map_err(|source| OutputError::Write { path: staging_dir.clone(), source })?;
        Ok(ReportTransaction { final_dir: out_dir.to_path_buf(), staging_dir, staged: BTreeSet::new(), committed: false })
    }

    /// The report directory.
    pub fn final_dir(&self) -> &Path {
        &self.final_dir
    }

    /// The staging path of `relative` (parent directories created), for writers that need a
    /// path (the PNG encoder). The file becomes part of the report at commit.
    pub fn staged_path(&mut self, relative: impl AsRef<Path>) -> Result<PathBuf, OutputError> {
        let relative = relative.as_ref().to_path_buf();
        let path = self.staging_dir.join(&relative);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|source| OutputError::Write { path: parent.to_path_buf(), source })?;
        }
        self.staged.insert(relative);
        Ok(path)
    }

    /// Stages `bytes` as the file `relative` of the report.
    pub fn write(&mut self, relative: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<(), OutputError> {
        let path = self.staged_path(relative)?;
        std::fs::write(&path, bytes).map_err(|source| OutputError::Write { path, source })
    }

    /// Moves every staged file into the report directory (one rename each), removes managed
    /// files of the previous report that this one no longer has, and returns the relative paths
    /// written, sorted.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        for relative in &self.staged {
            let from = self.staging_dir.join(relative);
            let to = self.final_dir.join(relative);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(|source| OutputError::Write { path: parent.to_path_buf(), source })?;
            }
            std::fs::rename(&from, &to).map_err(|source| OutputError::Write { path: to.clone(), source })?;
        }
        for stale in self.stale_files() {
            let _ = std::fs::remove_file(self.final_dir.join(stale));
        }
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.staging_dir);
        Ok(self.staged.iter().cloned().collect())
    }

    /// Managed files present in the report directory but not staged by this run.
    fn stale_files(&self) -> Vec<PathBuf> {
        let mut found = vec![];
        for sub in ["", "figures", "tables"] {
            let Ok(entries) = std::fs::read_dir(self.final_dir.join(sub)) else { continue };
            for entry in entries.flatten() {
                if entry.path().is_file() {
                    let relative = Path::new(sub).join(entry.file_name());
                    if is_managed(&relative) && !self.staged.contains(&relative) {
                        found.push(relative);
                    }
                }
            }
        }
        found
    }
}

impl Drop for ReportTransaction {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging_dir);
        }
    }
}

/// File name stem of a label: `tab:freqlib` → `tab_freqlib` (as in `data/published/`).
pub fn file_stem(label: &str) -> String {
    label.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' { c } else { '_' }).collect()
}

pub use crate::comparison::golden::ResultsFile;

/// The text of `results.json` (pretty-printed, rows in key order, newline-terminated).
pub fn results_json(ephemeris: &str, code_version: &str, comparison: &Comparison) -> Result<String, OutputError> {
    let file = ResultsFile {
        ephemeris: ephemeris.to_string(),
        code_version: code_version.to_string(),
        results: comparison.rows.clone(),
        beyond_paper: comparison.beyond_paper.clone(),
    };
    let mut text = serde_json::to_string_pretty(&file)?;
    text.push('\n');
    Ok(text)
}

/// Reads a `results.json` back (an error names the file and what is wrong).
pub fn read_results_file(path: &Path) -> Result<ResultsFile, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|source| OutputError::Read { path: path.to_path_buf(), source })?;
    serde_json::from_str(&text).map_err(|e| OutputError::ResultsFormat { path: path.to_path_buf(), message: e.to_string() })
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
    let header = ["key", "row", "column", "unit", "published_printed", "published", "regenerated", "abs_dev", "rel_dev", "tolerance", "class", "status", "reason"];
    let mut out = csv_line(&header.map(String::from));
    for r in rows {
        let c = r.comparison;
        out.push_str(&csv_line(&[
            c.key.to_string(),
            r.row.to_string(),
            r.column.to_string(),
            c.unit.clone(),
            r.printed.to_string(),
            csv_number(Some(c.published)),
            csv_number(c.value),
            csv_number(c.abs_dev),
            csv_number(c.rel_dev),
            c.tolerance.clone(),
            c.class.to_string(),
            c.status.as_str().to_string(),
            c.reason.as_ref().map(|r| r.text().to_string()).unwrap_or_default(),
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

    fn row(key: &str, status: Status) -> ComparisonRow {
        ComparisonRow {
            key: key.parse().unwrap(),
            value: Some(0.1 + 0.2),
            unit: "d".into(),
            published: 0.3,
            abs_dev: Some(0.1 + 0.2 - 0.3),
            rel_dev: None,
            rule: "test".into(),
            tolerance: "rel 0.01".into(),
            class: ToleranceClass::Must,
            status,
            reason: Some(Reason::Unexplained { text: "a, \"quoted\" reason".into() }),
            print_inconsistency: None,
            explanation: None,
        }
    }

    #[test]
    fn results_json_round_trips_floats_exactly() {
        let rows = vec![row("tab:x/a/b", Status::Reproduced), row("tab:x/a/c", Status::Deviates)];
        let comparison = Comparison { rows: rows.clone(), beyond_paper: vec![] };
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
        let table = TableRows { header: vec!["a".into(), "b".into()], rows: vec![vec!["1,5".into(), "say \"x\"".into()]] };
        assert_eq!(rows_csv(&table), "a,b\n\"1,5\",\"say \"\"x\"\"\"\n");
        assert_eq!(csv_number(Some(0.1 + 0.2)), "0.30000000000000004");
    }

    #[test]
    fn failed_transaction_leaves_the_previous_report_and_commit_replaces_it() {
        let dir = std::env::temp_dir().join(format!("je-transaction-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut first = ReportTransaction::begin(&dir).unwrap();
        first.write("results.json", "old").unwrap();
        first.write("tables/tab_a.csv", "a").unwrap();
        first.commit().unwrap();
        {
            let mut failing = ReportTransaction::begin(&dir).unwrap();
            failing.write("results.json", "half-written").unwrap();
            // dropped without commit: a failing run
        }
        assert_eq!(std::fs::read_to_string(dir.join("results.json")).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2, "staging directory left behind");
        let mut second = ReportTransaction::begin(&dir).unwrap();
        second.write("results.json", "new").unwrap();
        second.write("tables/tab_b.csv", "b").unwrap();
        std::fs::write(dir.join("notes.txt"), "user file").unwrap();
        second.commit().unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("results.json")).unwrap(), "new");
        assert!(!dir.join("tables/tab_a.csv").exists(), "stale table kept");
        assert!(dir.join("tables/tab_b.csv").exists() && dir.join("notes.txt").exists());
        let _ = std::fs::remove_dir_all(dir);
    }
}
