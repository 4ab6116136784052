//! polars DataFrames of the comparison (cargo feature `polars`), for notebooks that
//! question the results as a reviewer would.
//!
//! - [`results_frame`]: one row per published value of a `results.json`
//!   ([`crate::comparison::golden::ResultsFile`]): label, row, column, the part of a printed error
//!   bar, unit, the published and the regenerated value, the deviation (absolute and relative),
//!   the tolerance, its class, the status, the provenance, the reason, plus the body the cell belongs to and whether the paper's phase is judged
//!   modulo 180° (a negative amplitude printed with a phase that already holds the half turn);
//! - [`paper_table_frame`]: one printed table of the paper in its printed shape: one line per
//!   printed row (term tables: N and the integer combination, one column per proper mode), and
//!   for each printed column the regenerated value, the printed one and the status;
//! - [`deviations_by_table`]: per label, how many cells are judged and deviate, and the largest
//!   relative deviation, largest first;
//! - [`status_counts`]: how many values have each status;
//! - [`frame_table`]: a DataFrame shown as the notebooks show tables (HTML with the report's
//!   status colours when it has a `status` column, and aligned text).
//!
//! Under evcxr every cell is compiled into its own library, each holding its own copy of polars
//! and of the hash seed of polars' schemas (foldhash's global seed). A DataFrame caches its schema
//! (a hash map of the column names) the first time a column is looked up, with the seed of the
//! cell that looked it up: a frame kept from an earlier cell then answers "column not found" for
//! every name. The functions here therefore work on, and return, frames without a cached schema
//! ([`detached`]); a notebook that calls polars itself on a frame of an earlier cell calls
//! [`detached`] first.
//!
//! Nothing is computed here: the frames rearrange the comparison rows the report wrote. polars is
//! built with `default-features = false` and only `fmt` (see Cargo.toml); the crate re-exports it
//! ([`polars`]), so a notebook uses the same build.

pub use polars;

use crate::comparison::golden::ResultsFile;
use crate::comparison::{ComparisonRow, Status};
use crate::key::{Column as KeyColumn, Label, ResultKey};
use crate::notebook::DisplayTable;
use crate::paper::published::{PublishedSet, PublishedValue, TableShape};
use crate::params::Body;
use crate::units::Unit;
use polars::prelude::*;
use std::path::Path;

/// Errors of reading a results file into a frame.
#[derive(Debug, thiserror::Error)]
pub enum FramesError {
    #[error("{}: cannot read the results file: {source} (run `cargo run --release --bin report` first to write report/results.json)", path.display())]
    Read {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a results file: {source}", path.display())]
    Parse {
        path: std::path::PathBuf,
        source: serde_json::Error,
    },
    #[error("no published table has the label `{label}`")]
    UnknownLabel { label: String },
    #[error(transparent)]
    Polars(#[from] PolarsError),
}

/// Reads a `results.json` (the report's, or the golden snapshot `tests/golden/results.json`).
pub fn read_results(path: impl AsRef<Path>) -> Result<ResultsFile, FramesError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| FramesError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| FramesError::Parse {
        path: path.to_path_buf(),
        source,
    })
}

/// The body a result belongs to: named at the head of its row (`Janus:T_u`), else the body of its
/// table in the paper's catalog (`tab:longijan`, `tab:smaepim`); `None` for a value of the pair or
/// of neither.
pub fn body_of(key: &ResultKey) -> Option<Body> {
    key.row_qualifier()
        .and_then(|head| head.parse().ok())
        .or_else(|| crate::paper::catalog::entry_of(key.label.as_str()).and_then(|e| e.body))
}

/// Whether the paper's phase of this row is judged modulo 180° (its print check found a negative
/// amplitude printed with a phase that already holds the half turn).
pub fn judged_modulo_half_turn(row: &ComparisonRow) -> bool {
    row.key.column == KeyColumn::Phase
        && row
            .print_inconsistency
            .as_ref()
            .is_some_and(|p| p.is_modulo_half_turn())
}

/// The same columns under a new, empty schema cache, so that the first column lookup builds the
/// schema with the hash seed of the code that looks (see the module header: under evcxr a frame
/// kept from an earlier cell holds a schema hashed by another copy of polars).
pub fn detached(frame: &DataFrame) -> DataFrame {
    // The columns are reference-counted: this copies no data.
    DataFrame::new(frame.height(), frame.columns().to_vec())
        .expect("the columns of a DataFrame have its height and distinct names")
}

/// One row per published value of `results`, in its order. Columns: `label`, `row`, `column`,
/// `bar` (sigma, plus or minus for a printed error bar, else null), `unit`, `published`, `regenerated` (null when not regenerated), `deviation` (regenerated −
/// published, in `unit`; phases wrapped), `rel_deviation`, `abs_rel_deviation`, `tolerance`,
/// `class` (must, should, info), `status` (reproduced, deviates, missing, quoted), `provenance`
/// (independent, calibrated, input, repeat), `reason` (null
/// when none), `print_inconsistency`, `body` (Janus, Epimetheus or null), `phase_modulo_180`.
pub fn results_frame(results: &ResultsFile) -> PolarsResult<DataFrame> {
    let rows = &results.results;
    let text = |f: &dyn Fn(&ComparisonRow) -> String| rows.iter().map(f).collect::<Vec<String>>();
    let number = |f: &dyn Fn(&ComparisonRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<Option<f64>>>();
    let optional_text = |f: &dyn Fn(&ComparisonRow) -> Option<String>| rows.iter().map(f).collect::<Vec<_>>();
    DataFrame::new_infer_height(vec![
        Column::new("label".into(), text(&|r| r.key.label.to_string())),
        Column::new("row".into(), text(&|r| r.key.row.clone())),
        Column::new("column".into(), text(&|r| r.key.column.to_string())),
        Column::new(
            "bar".into(),
            optional_text(&|r| r.key.bar.map(|b| b.as_str().to_string())),
        ),
        Column::new("unit".into(), text(&|r| r.unit.to_string())),
        Column::new("published".into(), number(&|r| Some(r.published))),
        Column::new("regenerated".into(), number(&|r| r.value)),
        Column::new("deviation".into(), number(&|r| r.abs_dev)),
        Column::new("rel_deviation".into(), number(&|r| r.rel_dev)),
        Column::new("abs_rel_deviation".into(), number(&|r| r.rel_dev.map(f64::abs))),
        Column::new("tolerance".into(), text(&|r| r.tolerance.clone())),
        Column::new("class".into(), text(&|r| r.class.to_string())),
        Column::new("status".into(), text(&|r| r.status.as_str().to_string())),
        Column::new("provenance".into(), text(&|r| r.provenance.as_str().to_string())),
        Column::new(
            "reason".into(),
            optional_text(&|r| Some(crate::report::render::reason_text(r)).filter(|t| !t.is_empty())),
        ),
        Column::new(
            "print_inconsistency".into(),
            optional_text(&|r| r.print_inconsistency.as_ref().map(|p| p.text.clone())),
        ),
        Column::new(
            "body".into(),
            optional_text(&|r| body_of(&r.key).map(|b| b.name().to_string())),
        ),
        Column::new(
            "phase_modulo_180".into(),
            rows.iter().map(judged_modulo_half_turn).collect::<Vec<bool>>(),
        ),
    ])
}

/// Per label: `values` (published values), `judged` (reproduced or deviating), `deviates`, and
/// `max_abs_rel_deviation` over the judged cells; sorted by `deviates`, then by the largest
/// deviation, both descending. `frame` is a [`results_frame`].
pub fn deviations_by_table(frame: &DataFrame) -> PolarsResult<DataFrame> {
    let frame = &detached(frame);
    let status = frame.column("status")?.str()?;
    let deviates = status.equal("deviates");
    let judged = &deviates | &status.equal("reproduced");
    let count = |mask: &BooleanChunked| {
        mask.iter()
            .map(|m| u32::from(m == Some(true)))
            .collect::<Vec<u32>>()
    };
    let judged_deviation: Vec<Option<f64>> = frame
        .column("abs_rel_deviation")?
        .f64()?
        .iter()
        .zip(judged.iter())
        .map(|(d, j)| d.filter(|_| j == Some(true)))
        .collect();
    let work = DataFrame::new_infer_height(vec![
        frame.column("label")?.clone(),
        Column::new("values".into(), vec![1u32; frame.height()]),
        Column::new("judged".into(), count(&judged)),
        Column::new("deviates".into(), count(&deviates)),
        Column::new("max_abs_rel_deviation".into(), judged_deviation),
    ])?;
    // The eager aggregations are deprecated in favour of the lazy API, which this build leaves out
    // (its dozen further crates); for a few hundred rows they are what is needed.
    #[allow(deprecated)]
    let (sums, maxima) = (
        work.group_by_stable(["label"])?
            .select(["values", "judged", "deviates"])
            .sum()?,
        work.group_by_stable(["label"])?
            .select(["max_abs_rel_deviation"])
            .max()?,
    );
    let mut out = DataFrame::new_infer_height(vec![
        sums.column("label")?.clone(),
        sums.column("values_sum")?.clone().with_name("values".into()),
        sums.column("judged_sum")?.clone().with_name("judged".into()),
        sums.column("deviates_sum")?.clone().with_name("deviates".into()),
        maxima
            .column("max_abs_rel_deviation_max")?
            .clone()
            .with_name("max_abs_rel_deviation".into()),
    ])?;
    out.sort_in_place(
        ["deviates", "max_abs_rel_deviation"],
        SortMultipleOptions::default()
            .with_order_descending(true)
            .with_nulls_last(true),
    )?;
    Ok(detached(&out))
}

/// The rows of `frame` whose string column `name` equals `value`.
pub fn rows_where(frame: &DataFrame, name: &str, value: &str) -> PolarsResult<DataFrame> {
    let frame = detached(frame);
    let mask = frame.column(name)?.str()?.equal(value);
    Ok(detached(&frame.filter(&mask)?))
}

/// The rows of `frame` whose boolean column `name` is true.
pub fn rows_flagged(frame: &DataFrame, name: &str) -> PolarsResult<DataFrame> {
    let frame = detached(frame);
    let mask = frame.column(name)?.bool()?.clone();
    Ok(detached(&frame.filter(&mask)?))
}

/// Columns `status` (every status, in the order of the scoreboards) and `values` (how many rows
/// of `frame`, a [`results_frame`], have it).
pub fn status_counts(frame: &DataFrame) -> PolarsResult<DataFrame> {
    let frame = detached(frame);
    let status = frame.column("status")?.str()?;
    let counts: Vec<u32> = Status::ALL
        .iter()
        .map(|s| status.equal(s.as_str()).num_trues() as u32)
        .collect();
    DataFrame::new_infer_height(vec![
        Column::new(
            "status".into(),
            Status::ALL.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        ),
        Column::new("values".into(), counts),
    ])
}

/// One printed table in its printed shape. Lead columns: `N` and one integer column per proper
/// mode of the combination (term tables), or `row`; then for each printed column `c`: `c` (the
/// regenerated value in the printed unit, null when not regenerated), `c paper` (the printed
/// value) and `c status`. `rows` are the comparison rows (e.g. `results.results`).
pub fn paper_table_frame(
    label: &str,
    rows: &[ComparisonRow],
    published: &PublishedSet,
) -> Result<DataFrame, FramesError> {
    let unknown = || FramesError::UnknownLabel { label: label.into() };
    let typed = Label::parse(label).map_err(|_| unknown())?;
    let under_label = |v: &&PublishedValue| v.key.label == typed;
    let table = published
        .tables()
        .iter()
        .find(|t| t.values.iter().any(|v| under_label(&v)))
        .ok_or_else(unknown)?;
    let values: Vec<&PublishedValue> = published
        .tables()
        .iter()
        .flat_map(|t| t.values.iter())
        .filter(under_label)
        .collect();
    let shape = TableShape::of(values.iter().copied());
    let (row_names, columns) = (&shape.rows, &shape.columns);
    let by_key: std::collections::HashMap<&ResultKey, &ComparisonRow> =
        rows.iter().map(|r| (&r.key, r)).collect();
    let cell = |row: &str, column: &KeyColumn| shape.cell(row, column);
    let mut out: Vec<Column> = vec![];
    let modes = table.combination.clone().unwrap_or_default();
    if table.is_term_table() && !typed.is_text() {
        let n: Vec<Option<i64>> = row_names
            .iter()
            .map(|r| shape.row_values(r).next().and_then(|v| v.n))
            .collect();
        out.push(Column::new("N".into(), n));
        for (index, mode) in modes.iter().enumerate() {
            let multipliers: Vec<Option<i64>> = row_names
                .iter()
                .map(|r| r.split(',').nth(index).and_then(|k| k.trim().parse().ok()))
                .collect();
            out.push(Column::new(mode.as_str().into(), multipliers));
        }
    } else {
        out.push(Column::new(
            "row".into(),
            row_names.iter().map(|r| r.to_string()).collect::<Vec<_>>(),
        ));
    }
    for column in columns {
        let unit = shape.first_unit(column);
        let (mut regenerated, mut paper, mut status) = (vec![], vec![], vec![]);
        for row in row_names {
            let printed = cell(row, column);
            let compared = printed.and_then(|p| by_key.get(&p.key));
            regenerated.push(compared.and_then(|r| r.value));
            paper.push(printed.map(|p| p.value));
            status.push(printed.map(|_| {
                compared
                    .map_or(Status::Missing, |r| r.status)
                    .as_str()
                    .to_string()
            }));
        }
        let name = match unit {
            None | Some(Unit::Unprinted) => column.to_string(),
            Some(unit) => format!("{column} ({unit})"),
        };
        out.push(Column::new(name.as_str().into(), regenerated));
        out.push(Column::new(format!("{column} paper").as_str().into(), paper));
        out.push(Column::new(format!("{column} status").as_str().into(), status));
    }
    Ok(DataFrame::new_infer_height(out)?)
}

/// A frame as a notebook table (HTML and aligned text, every row, every column): cells as polars
/// prints them (nulls as `—`), rows coloured by their status when the frame has a `status`
/// column.
pub fn frame_table(title: impl Into<String>, frame: &DataFrame) -> PolarsResult<DisplayTable> {
    let frame = &detached(frame);
    let header: Vec<String> = frame.get_column_names().iter().map(|n| n.to_string()).collect();
    let mut table = DisplayTable::new(title, header);
    for index in 0..frame.height() {
        let mut cells = vec![];
        for column in frame.columns() {
            let value = column.get(index)?;
            cells.push(match value {
                AnyValue::Null => "—".to_string(),
                AnyValue::String(s) => s.to_string(),
                AnyValue::StringOwned(s) => s.to_string(),
                AnyValue::Float64(x) => crate::notebook::format_significant(x, 7),
                other => other.to_string(),
            });
        }
        table.rows.push(cells);
    }
    if let Ok(status) = frame.column("status").and_then(|c| c.str().cloned()) {
        table.row_statuses = status
            .iter()
            .map(|s| match s {
                Some("reproduced") => Status::Reproduced,
                Some("deviates") => Status::Deviates,
                Some("quoted") => Status::Quoted,
                _ => Status::Missing,
            })
            .collect();
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn golden() -> ResultsFile {
        read_results(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/results.json")).unwrap()
    }

    fn names(frame: &DataFrame) -> Vec<String> {
        frame.get_column_names().iter().map(|n| n.to_string()).collect()
    }

    fn strings(frame: &DataFrame, name: &str) -> Vec<Option<String>> {
        frame
            .column(name)
            .unwrap()
            .str()
            .unwrap()
            .iter()
            .map(|s| s.map(str::to_string))
            .collect()
    }

    #[test]
    fn results_frame_has_one_row_per_published_value_with_its_judgement() {
        let results = golden();
        let frame = results_frame(&results).unwrap();
        assert_eq!(
            names(&frame),
            [
                "label",
                "row",
                "column",
                "bar",
                "unit",
                "published",
                "regenerated",
                "deviation",
                "rel_deviation",
                "abs_rel_deviation",
                "tolerance",
                "class",
                "status",
                "provenance",
                "reason",
                "print_inconsistency",
                "body",
                "phase_modulo_180"
            ]
        );
        assert_eq!(frame.height(), results.results.len());
        let keys: Vec<String> = results.results.iter().map(|r| r.key.label.to_string()).collect();
        assert_eq!(
            strings(&frame, "label"),
            keys.into_iter().map(Some).collect::<Vec<_>>()
        );
        let deviating = rows_where(&frame, "status", "deviates").unwrap();
        let expected = results
            .results
            .iter()
            .filter(|r| r.status == Status::Deviates)
            .count();
        assert!(expected > 0);
        assert_eq!(deviating.height(), expected);
        let halves = rows_flagged(&frame, "phase_modulo_180").unwrap();
        assert!(halves.height() > 0);
        assert!(strings(&halves, "column")
            .iter()
            .all(|c| c.as_deref() == Some("phase")));
        assert_eq!(
            halves.height(),
            results
                .results
                .iter()
                .filter(|r| judged_modulo_half_turn(r))
                .count()
        );
    }

    #[test]
    fn the_cells_of_one_body_are_those_its_row_or_table_names() {
        let body = |key: &str| body_of(&key.parse().unwrap());
        assert_eq!(body("tab:longijan/1,0,0/amplitude"), Some(Body::Janus));
        assert_eq!(body("tab:smaepim/1,0,0/amplitude"), Some(Body::Epimetheus));
        assert_eq!(
            body("tab:companafrek/Epimetheus:T_u/Numerical"),
            Some(Body::Epimetheus)
        );
        assert_eq!(body("tab:propmod/phi/frequency"), None);
        // A table of both bodies keyed by column names no body.
        assert_eq!(body("tab:freqlib/T_u/Janus"), None);
        let results = golden();
        let frame = results_frame(&results).unwrap();
        let epimetheus = rows_where(&frame, "body", "Epimetheus").unwrap();
        let expected = results
            .results
            .iter()
            .filter(|r| body_of(&r.key) == Some(Body::Epimetheus))
            .count();
        assert!(expected > 0);
        assert_eq!(epimetheus.height(), expected);
        assert!(strings(&epimetheus, "label").contains(&Some("tab:smaepim".to_string())));
        assert!(!strings(&epimetheus, "label").contains(&Some("tab:smajan".to_string())));
    }

    #[test]
    fn deviations_by_table_and_status_counts_add_up_to_the_frame() {
        let results = golden();
        let frame = results_frame(&results).unwrap();
        let sum = |frame: &DataFrame, name: &str| -> usize {
            frame
                .column(name)
                .unwrap()
                .u32()
                .unwrap()
                .iter()
                .flatten()
                .map(|n| n as usize)
                .sum()
        };
        let by_table = deviations_by_table(&frame).unwrap();
        assert_eq!(
            names(&by_table),
            ["label", "values", "judged", "deviates", "max_abs_rel_deviation"]
        );
        assert_eq!(sum(&by_table, "values"), frame.height());
        let deviating = results
            .results
            .iter()
            .filter(|r| r.status == Status::Deviates)
            .count();
        assert_eq!(sum(&by_table, "deviates"), deviating);
        let deviates: Vec<u32> = by_table
            .column("deviates")
            .unwrap()
            .u32()
            .unwrap()
            .iter()
            .flatten()
            .collect();
        assert!(
            deviates.windows(2).all(|w| w[0] >= w[1]),
            "most deviating first: {deviates:?}"
        );

        let counts = status_counts(&frame).unwrap();
        assert_eq!(
            strings(&counts, "status"),
            Status::ALL.map(|s| Some(s.as_str().to_string()))
        );
        assert_eq!(sum(&counts, "values"), results.results.len());
        let reproduced = results
            .results
            .iter()
            .filter(|r| r.status == Status::Reproduced)
            .count();
        assert_eq!(
            sum(&rows_where(&counts, "status", "reproduced").unwrap(), "values"),
            reproduced
        );
    }

    #[test]
    fn frames_returned_hold_no_cached_schema() {
        let frame = results_frame(&golden()).unwrap();
        // A lookup caches the schema; the functions neither keep it on their input's copy nor
        // return it (under evcxr it would be hashed by another cell's copy of polars).
        frame.column("status").unwrap();
        assert!(frame.cached_schema().is_some());
        assert!(detached(&frame).cached_schema().is_none());
        assert_eq!(names(&detached(&frame)), names(&frame));
        assert!(rows_where(&frame, "status", "missing")
            .unwrap()
            .cached_schema()
            .is_none());
        assert!(deviations_by_table(&frame).unwrap().cached_schema().is_none());
    }

    #[test]
    fn a_paper_table_frame_has_the_printed_shape() {
        let results = golden();
        let published = crate::paper::published::load_published_dir(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published"),
        )
        .unwrap();
        let frame = paper_table_frame("tab:propmod", &results.results, &published).unwrap();
        let printed_rows: Vec<&str> = {
            let mut rows = vec![];
            for v in published.tables().iter().flat_map(|t| t.values.iter()) {
                if v.key.label == "tab:propmod" && !rows.contains(&v.row.as_str()) {
                    rows.push(v.row.as_str());
                }
            }
            rows
        };
        assert!(!printed_rows.is_empty());
        assert_eq!(frame.height(), printed_rows.len());
        assert_eq!(names(&frame)[0], "row");
        assert_eq!(
            strings(&frame, "row"),
            printed_rows
                .iter()
                .map(|r| Some(r.to_string()))
                .collect::<Vec<_>>()
        );
        // Per printed column: the regenerated value, the printed one and the status.
        assert_eq!((frame.width() - 1) % 3, 0);
        assert!(names(&frame).contains(&"frequency paper".to_string()));
        assert!(names(&frame).contains(&"frequency status".to_string()));
        let table = frame_table("tab:propmod", &frame).unwrap();
        assert_eq!(table.rows.len(), frame.height());
        assert_eq!(table.header, names(&frame));
        assert!(matches!(
            paper_table_frame("tab:nosuchtable", &results.results, &published),
            Err(FramesError::UnknownLabel { .. })
        ));
    }
}
