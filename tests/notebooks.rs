//! Structure of the committed notebooks (`notebooks/*.ipynb`).
//!
//! Each notebook must be valid JSON in nbformat 4 for the evcxr (`rust`) kernel, be committed
//! without outputs or execution counts (so diffs stay readable), and start its code with a
//! parameter cell that loads the library with `:dep janus_epimetheus = { path = ".." }` and binds
//! at least one parameter. Every equation, table or figure label its text cites must exist in the
//! paper's LaTeX source (checked when `../shared/paper/` is present). The checker is tested on
//! synthetic notebooks so that each rule is known to reject what it should.
//!
//! The `:dep` line also names the package, `package = "janus-epimetheus"`: the dependency key
//! `janus_epimetheus` (the library's name) differs from the package name, and cargo, which evcxr
//! drives, refuses a path dependency whose key is not the package's name ("no matching package
//! found ... perhaps you meant: janus-epimetheus").

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

mod common;

/// The line that loads the library in every notebook's parameter cell.
const LIBRARY_DEP_LINE: &str = r#":dep janus_epimetheus = { path = "..", package = "janus-epimetheus" }"#;
/// The same with the library's `polars` feature (the results notebook, `R-results.ipynb`, only).
const LIBRARY_POLARS_DEP_LINE: &str =
    r#":dep janus_epimetheus = { path = "..", package = "janus-epimetheus", features = ["polars"] }"#;

/// The notebooks, one per section of the paper and appendix, the supplemental tables and the results.
const EXPECTED_NOTEBOOKS: [&str; 10] = [
    "02-orbital-motion.ipynb",
    "03-rotation-model.ipynb",
    "03-rotation-results.ipynb",
    "03-analytical-validations.ipynb",
    "04-discussion.ipynb",
    "A-laplace-plane.ipynb",
    "B-cassini-states.ipynb",
    "C-obliquity-free-librations.ipynb",
    "S-supplemental-tables.ipynb",
    "R-results.ipynb",
];

/// What the checker extracts from a valid notebook.
#[derive(Debug, Default)]
struct NotebookSummary {
    code_cells: usize,
    markdown_cells: usize,
    /// `equ:`, `tab:` and `fig:` labels cited anywhere in the notebook's text.
    cited_labels: BTreeSet<String>,
}

fn notebooks_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("notebooks")
}

fn paper_source() -> Option<String> {
    std::fs::read_to_string(common::paper_source_path()).ok()
}

/// A cell's source, which nbformat allows as one string or a list of lines.
fn cell_source(cell: &Value) -> Result<String, String> {
    match cell.get("source") {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(Value::Array(parts)) => parts
            .iter()
            .map(|p| {
                p.as_str()
                    .map(str::to_owned)
                    .ok_or_else(|| "a source line is not a string".to_owned())
            })
            .collect(),
        _ => Err("cell without a source".to_owned()),
    }
}

/// Labels of the form `equ:name`, `tab:name`, `fig:name` cited in `text`.
fn cited_labels(text: &str) -> BTreeSet<String> {
    let mut labels = BTreeSet::new();
    for prefix in ["equ:", "tab:", "fig:"] {
        let mut rest = text;
        while let Some(at) = rest.find(prefix) {
            let tail = &rest[at + prefix.len()..];
            let name: String = tail
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let preceded_by_word = rest[..at]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_ascii_alphanumeric());
            if !name.is_empty() && !preceded_by_word {
                labels.insert(format!("{prefix}{name}"));
            }
            rest = &tail[name.len()..];
        }
    }
    labels
}

/// Checks one notebook's text; returns its summary or every problem found.
fn check_notebook(text: &str) -> Result<NotebookSummary, Vec<String>> {
    let notebook: Value = serde_json::from_str(text).map_err(|e| vec![format!("invalid JSON: {e}")])?;
    let mut problems = Vec::new();
    if notebook.get("nbformat").and_then(Value::as_u64) != Some(4) {
        problems.push(format!("nbformat is {:?}, expected 4", notebook.get("nbformat")));
    }
    if notebook.get("nbformat_minor").and_then(Value::as_u64).is_none() {
        problems.push("nbformat_minor missing".to_owned());
    }
    let kernel = notebook
        .pointer("/metadata/kernelspec/name")
        .and_then(Value::as_str);
    if kernel != Some("rust") {
        problems.push(format!(
            "kernelspec name is {kernel:?}, expected \"rust\" (evcxr)"
        ));
    }
    let Some(cells) = notebook.get("cells").and_then(Value::as_array) else {
        problems.push("no cells array".to_owned());
        return Err(problems);
    };
    let mut summary = NotebookSummary::default();
    let mut first_code_seen = false;
    for (index, cell) in cells.iter().enumerate() {
        let source = match cell_source(cell) {
            Ok(s) => s,
            Err(e) => {
                problems.push(format!("cell {index}: {e}"));
                continue;
            }
        };
        summary.cited_labels.extend(cited_labels(&source));
        if cell.pointer("/metadata/execution").is_some() {
            problems.push(format!(
                "cell {index}: carries execution metadata (an executed copy was committed)"
            ));
        }
        match cell.get("cell_type").and_then(Value::as_str) {
            Some("markdown") | Some("raw") => summary.markdown_cells += 1,
            Some("code") => {
                summary.code_cells += 1;
                match cell.get("outputs") {
                    Some(Value::Array(outputs)) if outputs.is_empty() => {}
                    Some(Value::Array(outputs)) => {
                        problems.push(format!("cell {index}: {} stored output(s)", outputs.len()))
                    }
                    _ => problems.push(format!("cell {index}: code cell without an outputs array")),
                }
                match cell.get("execution_count") {
                    Some(Value::Null) => {}
                    other => problems.push(format!(
                        "cell {index}: execution_count is {other:?}, expected null"
                    )),
                }
                if !first_code_seen {
                    first_code_seen = true;
                    if !source
                        .lines()
                        .any(|line| line.trim() == LIBRARY_DEP_LINE || line.trim() == LIBRARY_POLARS_DEP_LINE)
                    {
                        problems.push(format!("first code cell (cell {index}) does not load the library with `{LIBRARY_DEP_LINE}`"));
                    }
                    if !source.lines().any(|line| line.trim_start().starts_with("let ")) {
                        problems.push(format!(
                            "first code cell (cell {index}) binds no parameter (`let ...`)"
                        ));
                    }
                }
            }
            other => problems.push(format!("cell {index}: unknown cell_type {other:?}")),
        }
    }
    if !first_code_seen {
        problems.push("no code cell".to_owned());
    }
    if summary.markdown_cells == 0 {
        problems.push("no markdown cell explaining the steps".to_owned());
    }
    if problems.is_empty() {
        Ok(summary)
    } else {
        Err(problems)
    }
}

/// A minimal valid notebook built from (cell_type, source) pairs.
fn synthetic_notebook(cells: &[(&str, &str)]) -> Value {
    let cells: Vec<Value> = cells
        .iter()
        .map(|(kind, source)| {
            let mut cell = serde_json::json!({ "cell_type": kind, "metadata": {}, "source": source });
            if *kind == "code" {
                cell["outputs"] = serde_json::json!([]);
                cell["execution_count"] = Value::Null;
            }
            cell
        })
        .collect();
    serde_json::json!({
        "cells": cells,
        "metadata": { "kernelspec": { "display_name": "Rust", "language": "rust", "name": "rust" } },
        "nbformat": 4,
        "nbformat_minor": 5
    })
}

fn good_parameter_cell() -> String {
    format!("{LIBRARY_DEP_LINE}\nlet span_years: f64 = 10.0;")
}

#[test]
fn every_expected_notebook_is_committed() {
    let present: BTreeSet<String> = std::fs::read_dir(notebooks_dir())
        .expect("notebooks/ exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ipynb"))
        .collect();
    for name in EXPECTED_NOTEBOOKS {
        assert!(
            present.contains(name),
            "notebooks/{name} is missing (present: {present:?})"
        );
    }
}

#[test]
fn committed_notebooks_are_valid_stripped_and_start_with_parameters() {
    let paper = paper_source();
    let mut checked = 0;
    for entry in std::fs::read_dir(notebooks_dir()).expect("notebooks/ exists") {
        let path = entry.expect("readable entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("ipynb") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable notebook");
        let summary =
            check_notebook(&text).unwrap_or_else(|problems| panic!("{}: {problems:#?}", path.display()));
        assert!(
            summary.code_cells >= 2,
            "{}: only {} code cell(s)",
            path.display(),
            summary.code_cells
        );
        assert!(
            !summary.cited_labels.is_empty(),
            "{}: cites no equation, table or figure label",
            path.display()
        );
        if let Some(paper) = &paper {
            for label in &summary.cited_labels {
                assert!(
                    paper.contains(&format!("\\label{{{label}}}")),
                    "{}: cites `{label}`, which is not a label of the paper",
                    path.display()
                );
            }
        }
        checked += 1;
    }
    assert!(
        checked >= EXPECTED_NOTEBOOKS.len(),
        "checked only {checked} notebooks"
    );
}

#[test]
fn dep_line_names_this_crate_and_its_library() {
    // The package named by the :dep line must be this crate, and the key its library name, or cargo
    // (driven by evcxr) cannot resolve the path dependency.
    assert!(
        LIBRARY_DEP_LINE.contains(&format!("package = \"{}\"", env!("CARGO_PKG_NAME"))),
        "{LIBRARY_DEP_LINE}"
    );
    let library_name = env!("CARGO_PKG_NAME").replace('-', "_");
    assert!(
        LIBRARY_DEP_LINE.starts_with(&format!(":dep {library_name} = {{ path = \"..\"")),
        "{LIBRARY_DEP_LINE}"
    );
}

#[test]
fn checker_accepts_a_minimal_good_notebook() {
    let nb = synthetic_notebook(&[
        ("markdown", "# Title, see `equ:csavant`"),
        ("code", &good_parameter_cell()),
        ("code", "1 + 1"),
    ]);
    let summary = check_notebook(&nb.to_string()).expect("valid");
    assert_eq!((summary.code_cells, summary.markdown_cells), (2, 1));
    assert_eq!(
        summary.cited_labels.into_iter().collect::<Vec<_>>(),
        vec!["equ:csavant".to_owned()]
    );
}

#[test]
fn checker_rejects_stored_outputs_and_execution_counts() {
    let mut nb = synthetic_notebook(&[("markdown", "text"), ("code", &good_parameter_cell())]);
    nb["cells"][1]["outputs"] =
        serde_json::json!([{ "output_type": "stream", "name": "stdout", "text": "42" }]);
    let problems = check_notebook(&nb.to_string()).expect_err("outputs must be rejected");
    assert!(
        problems.iter().any(|p| p.contains("stored output")),
        "{problems:?}"
    );

    let mut nb = synthetic_notebook(&[("markdown", "text"), ("code", &good_parameter_cell())]);
    nb["cells"][1]["execution_count"] = serde_json::json!(3);
    let problems = check_notebook(&nb.to_string()).expect_err("execution counts must be rejected");
    assert!(
        problems.iter().any(|p| p.contains("execution_count")),
        "{problems:?}"
    );

    let mut nb = synthetic_notebook(&[("markdown", "text"), ("code", &good_parameter_cell())]);
    nb["cells"][1]["metadata"] = serde_json::json!({ "execution": { "iopub.status.idle": "2026-01-01" } });
    let problems = check_notebook(&nb.to_string()).expect_err("execution metadata must be rejected");
    assert!(
        problems.iter().any(|p| p.contains("execution metadata")),
        "{problems:?}"
    );
}

#[test]
fn checker_rejects_invalid_json_and_other_formats() {
    let problems = check_notebook("{ \"cells\": [").expect_err("truncated JSON");
    assert!(problems[0].starts_with("invalid JSON"), "{problems:?}");

    let mut nb = synthetic_notebook(&[("markdown", "text"), ("code", &good_parameter_cell())]);
    nb["nbformat"] = serde_json::json!(3);
    nb["metadata"]["kernelspec"]["name"] = serde_json::json!("python3");
    let problems = check_notebook(&nb.to_string()).expect_err("nbformat 3, python kernel");
    assert!(problems.iter().any(|p| p.contains("nbformat")), "{problems:?}");
    assert!(problems.iter().any(|p| p.contains("kernelspec")), "{problems:?}");
}

#[test]
fn checker_requires_a_parameter_cell_that_loads_the_library() {
    let nb = synthetic_notebook(&[
        ("markdown", "text"),
        ("code", "let x = 1;"),
        ("code", LIBRARY_DEP_LINE),
    ]);
    let problems = check_notebook(&nb.to_string()).expect_err("dep line not in the first code cell");
    assert!(
        problems.iter().any(|p| p.contains("does not load the library")),
        "{problems:?}"
    );

    let nb = synthetic_notebook(&[("markdown", "text"), ("code", LIBRARY_DEP_LINE)]);
    let problems = check_notebook(&nb.to_string()).expect_err("no parameter");
    assert!(
        problems.iter().any(|p| p.contains("binds no parameter")),
        "{problems:?}"
    );
}

#[test]
fn label_extraction_ignores_words_that_merely_contain_a_prefix() {
    let labels = cited_labels("see equ:tv, `tab:lapla` and fig:cs; not prefig:x nor subtab:y");
    assert_eq!(
        labels.into_iter().collect::<Vec<_>>(),
        vec!["equ:tv".to_owned(), "fig:cs".to_owned(), "tab:lapla".to_owned()]
    );
}

/// The set-up a notebook must take from the library (`notebook::NotebookSession::open`,
/// `notebook::SectionRun::of`) rather than write out again.
const PLUMBING_CALLS: [&str; 5] = [
    "Pipeline::new(",
    "Parameters::from_toml_file(",
    "Cache::in_directory(",
    "report::owed_by(",
    "fn source_of(",
];

#[test]
fn notebooks_take_their_set_up_from_the_library() {
    let mut found = Vec::new();
    let mut opened = 0;
    for name in EXPECTED_NOTEBOOKS {
        let text = std::fs::read_to_string(notebooks_dir().join(name)).expect("readable notebook");
        let notebook: Value = serde_json::from_str(&text).expect("valid JSON");
        let code: String = notebook["cells"]
            .as_array()
            .expect("cells")
            .iter()
            .filter(|c| c["cell_type"] == "code")
            .map(|c| cell_source(c).expect("cell source"))
            .collect::<Vec<_>>()
            .join("\n");
        found.extend(
            PLUMBING_CALLS
                .iter()
                .filter(|call| code.contains(*call))
                .map(|call| format!("{name}: {call}")),
        );
        opened += usize::from(code.contains("NotebookSession::open(&choices)"));
    }
    assert!(
        found.is_empty(),
        "notebooks that build their own set-up: {found:?}"
    );
    // Every notebook that runs a stage of the report opens through the session (B and R do not:
    // B draws fig:cs from its own inputs, R reads results.json).
    assert_eq!(opened, EXPECTED_NOTEBOOKS.len() - 2);
}
