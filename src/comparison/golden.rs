//! The golden snapshot: `results.json` of the committed state (`tests/golden/results.json`),
//! against which `report --check` diffs every regenerated value, published or beyond the
//! paper, and `report --diff` shows what moved between two runs.
//!
//! The run is deterministic (same inputs, same binary: byte-identical output), so the
//! snapshot tolerance only has to absorb what another machine's libm may change in the last
//! bits of a long integration: [`GOLDEN_REL`] relative, with [`GOLDEN_ABS_FLOOR`] for values
//! at zero.

use super::judge::{ComparisonRow, Status};
use super::BeyondPaperValue;
use crate::key::{Label, ResultKey};
use crate::units::Unit;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Relative tolerance of the snapshot comparison.
pub const GOLDEN_REL: f64 = 1e-9;
/// Absolute floor of the snapshot comparison (for values that are zero or cancel).
pub const GOLDEN_ABS_FLOOR: f64 = 1e-12;

/// `results.json`: the comparison rows and the values beyond the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultsFile {
    pub ephemeris: String,
    pub code_version: String,
    pub results: Vec<ComparisonRow>,
    #[serde(default)]
    pub beyond_paper: Vec<BeyondPaperValue>,
    /// The counts by status and provenance, with the headline (recomputed from the rows when a
    /// file is read back; never trusted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scoreboard: Option<super::Scoreboard>,
}

/// One regenerated number of a results file, as the snapshot sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotEntry {
    pub value: Option<f64>,
    pub unit: Unit,
    pub status: Option<Status>,
    /// The largest deviation the section's written cause accounts for, if it wrote one.
    pub covers_rel: Option<f64>,
    /// The input-rounding allowance the section measured, if any.
    pub input_rounding_rel: Option<f64>,
    /// The analysis-window allowance the section measured, if any.
    pub analysis_window_rel: Option<f64>,
}

impl ResultsFile {
    /// Every key with its entry (published rows and beyond-the-paper values).
    pub fn entries(&self) -> BTreeMap<ResultKey, SnapshotEntry> {
        let mut out = BTreeMap::new();
        for r in &self.results {
            out.insert(
                r.key.clone(),
                SnapshotEntry {
                    value: r.value,
                    unit: r.unit,
                    status: Some(r.status),
                    covers_rel: r.explanation.as_ref().map(|e| e.covers_rel),
                    input_rounding_rel: r.input_rounding_rel,
                    analysis_window_rel: r.analysis_window_rel,
                },
            );
        }
        for b in &self.beyond_paper {
            out.insert(
                b.key.clone(),
                SnapshotEntry {
                    value: Some(b.value),
                    unit: b.unit,
                    status: None,
                    covers_rel: None,
                    input_rounding_rel: None,
                    analysis_window_rel: None,
                },
            );
        }
        out
    }
}

/// One difference between two results files.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    pub key: ResultKey,
    pub old: Option<SnapshotEntry>,
    pub new: Option<SnapshotEntry>,
}

impl Change {
    pub fn label(&self) -> &Label {
        &self.key.label
    }

    /// new − old, when both are numbers.
    pub fn change(&self) -> Option<f64> {
        match (
            self.old.as_ref().and_then(|e| e.value),
            self.new.as_ref().and_then(|e| e.value),
        ) {
            (Some(a), Some(b)) => Some(b - a),
            _ => None,
        }
    }
}

fn same_number(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.to_bits() == b.to_bits()
                || (a - b).abs() <= GOLDEN_REL * a.abs().max(b.abs())
                || (a - b).abs() <= GOLDEN_ABS_FLOOR
        }
        _ => false,
    }
}

/// Every key whose value (beyond the snapshot tolerance), unit, status or explained range
/// differs between `old` and `new`, or that is in one file only; in key order.
pub fn diff(old: &ResultsFile, new: &ResultsFile) -> Vec<Change> {
    let (a, b) = (old.entries(), new.entries());
    let mut keys: Vec<&ResultKey> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter_map(|key| {
            let (o, n) = (a.get(key), b.get(key));
            let same = match (o, n) {
                (Some(o), Some(n)) => {
                    same_number(o.value, n.value)
                        && o.unit == n.unit
                        && o.status == n.status
                        && same_number(o.covers_rel, n.covers_rel)
                        && same_number(o.input_rounding_rel, n.input_rounding_rel)
                        && same_number(o.analysis_window_rel, n.analysis_window_rel)
                }
                _ => false,
            };
            (!same).then(|| Change {
                key: key.clone(),
                old: o.cloned(),
                new: n.cloned(),
            })
        })
        .collect()
}

/// The diff as a text table per paper label, for a person reviewing a change.
pub fn diff_table(changes: &[Change]) -> String {
    let number = |v: Option<f64>| v.map(|x| format!("{x:.10e}")).unwrap_or_else(|| "—".into());
    let status = |e: &Option<SnapshotEntry>| match e {
        None => "absent".to_string(),
        Some(e) => e
            .status
            .map_or("beyond paper".to_string(), |s| s.as_str().to_string()),
    };
    // The key column is as wide as the longest key of its label (at least 52), so that the
    // columns stay aligned.
    let key_width = |label: &Label| {
        changes
            .iter()
            .filter(|c| c.label() == label)
            .map(|c| c.key.to_string().chars().count())
            .fold(52, usize::max)
    };
    let mut out = String::new();
    let mut current: Option<&Label> = None;
    let mut width = 52;
    for c in changes {
        if current != Some(c.label()) {
            let label = c.label();
            current = Some(label);
            width = key_width(label);
            out.push_str(&format!(
                "\n{label}\n  {:<width$} {:>18} {:>18} {:>14}  status\n",
                "key", "old", "new", "change"
            ));
        }
        let (old_status, new_status) = (status(&c.old), status(&c.new));
        let status_text = if old_status == new_status {
            old_status
        } else {
            format!("{old_status} → {new_status}")
        };
        out.push_str(&format!(
            "  {:<width$} {:>18} {:>18} {:>14}  {status_text}\n",
            c.key,
            number(c.old.as_ref().and_then(|e| e.value)),
            number(c.new.as_ref().and_then(|e| e.value)),
            c.change()
                .map(|d| format!("{d:+.3e}"))
                .unwrap_or_else(|| "—".into()),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_within_the_snapshot_tolerance_are_the_same() {
        assert!(same_number(Some(1.0), Some(1.0 + 1e-12)));
        assert!(!same_number(Some(1.0), Some(1.0 + 1e-8)));
        assert!(same_number(Some(0.0), Some(1e-13)));
        assert!(!same_number(Some(0.0), None));
        assert!(same_number(Some(f64::NAN), Some(f64::NAN)));
    }
}
