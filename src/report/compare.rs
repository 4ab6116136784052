//! Comparison of regenerated values with the published ones (`data/published/`): the only
//! place where published numbers are read next to computed ones. Each published value gets
//! a status: `reproduced` (inside its tolerance), `deviates` (outside, with the written
//! reason), `missing` (not regenerated, with the reason), `reported` (regenerated and
//! shown beside the printed number, but the paper's number carries no tolerance to judge
//! against, e.g. a value printed with ≈ or an unreviewed table cell), or `quoted` (a number
//! the paper quotes from another work, an observation or a literature fit, that nothing here
//! computes; the reason names the source).

use crate::paper::artifact::{Artifact, MissingValue, RegeneratedValue};
use crate::paper::published::{PublishedSet, PublishedValue, ToleranceClass};
use serde::Serialize;
use std::collections::BTreeMap;

/// Verdict of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Reproduced,
    Deviates,
    Missing,
    Reported,
    Quoted,
}

impl Status {
    /// Every status, in the order of the scoreboards.
    pub const ALL: [Status; 5] = [Status::Reproduced, Status::Deviates, Status::Reported, Status::Missing, Status::Quoted];
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::Deviates => "deviates",
            Status::Missing => "missing",
            Status::Reported => "reported",
            Status::Quoted => "quoted",
        }
    }
}

/// One row of `results.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRow {
    pub key: String,
    /// Regenerated value, converted to the published value's unit.
    pub value: Option<f64>,
    pub unit: String,
    pub published: f64,
    pub abs_dev: Option<f64>,
    pub rel_dev: Option<f64>,
    /// Human-readable tolerance ("rel 0.03", "abs 2", "none").
    pub tolerance: String,
    /// Tolerance class: must, should, info.
    pub class: String,
    pub status: Status,
    pub reason: Option<String>,
}

impl ComparisonRow {
    /// The row of a published value with no regenerated counterpart (`missing` or `quoted`).
    pub fn not_regenerated(published: &PublishedValue, tolerance: String, status: Status, reason: impl Into<String>) -> Self {
        ComparisonRow {
            key: published.key.clone(),
            value: None,
            unit: published.unit.clone(),
            published: published.value,
            abs_dev: None,
            rel_dev: None,
            tolerance,
            class: published.tolerance_class().to_string(),
            status,
            reason: Some(reason.into()),
        }
    }
}

/// Errors of the comparison.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    #[error("value `{key}`: cannot convert unit `{from}` to the published unit `{to}`")]
    Unit { key: String, from: String, to: String },
    #[error("value `{key}` is regenerated twice (artifacts `{first}` and `{second}`)")]
    Duplicate { key: String, first: String, second: String },
}

pub use crate::units::convert;

fn describe_tolerance(p: &PublishedValue) -> String {
    match &p.tolerance {
        None => "none".into(),
        Some(t) => {
            let mut parts = vec![];
            if let Some(r) = t.rel {
                parts.push(format!("rel {r}"));
            }
            if let Some(a) = t.abs {
                parts.push(format!("abs {a} {}", p.unit));
            }
            if parts.is_empty() {
                "none".into()
            } else {
                parts.join(" or ")
            }
        }
    }
}

/// The reason of the declaration with the longest key prefix matching `key`, if any.
fn longest_prefix_reason<'a>(declared: impl Iterator<Item = &'a MissingValue>, key: &str) -> Option<String> {
    declared.filter(|m| key.starts_with(&m.key_prefix)).max_by_key(|m| m.key_prefix.len()).map(|m| m.reason.clone())
}

/// Compares every published value with the regenerated one of the same key.
///
/// Published values without a regenerated counterpart are `missing`, with the reason
/// of the longest matching `MissingValue` prefix declared by an artifact (or a generic
/// one). Regenerated values without a published counterpart are not rows (they are shown
/// in their artifact's table only).
pub fn compare(published: &PublishedSet, artifacts: &[Artifact]) -> Result<Vec<ComparisonRow>, CompareError> {
    let mut regenerated: BTreeMap<&str, (&RegeneratedValue, &str)> = BTreeMap::new();
    for a in artifacts {
        for v in &a.values {
            if let Some((_, first)) = regenerated.insert(v.key.as_str(), (v, a.label.as_str())) {
                return Err(CompareError::Duplicate { key: v.key.clone(), first: first.into(), second: a.label.clone() });
            }
        }
    }
    let quoted_source = |key: &str| longest_prefix_reason(artifacts.iter().flat_map(|a| a.quoted.iter()), key);
    let missing_reason = |key: &str| {
        longest_prefix_reason(artifacts.iter().flat_map(|a| a.missing.iter()), key).unwrap_or_else(|| "not regenerated by any section yet".into())
    };
    let mut rows = vec![];
    for p in published.iter() {
        let class = p.tolerance_class();
        let tolerance = describe_tolerance(p);
        let row = match regenerated.get(p.key.as_str()) {
            None => {
                let (status, reason) = match quoted_source(&p.key) {
                    Some(source) => (Status::Quoted, source),
                    None => (Status::Missing, missing_reason(&p.key)),
                };
                ComparisonRow::not_regenerated(p, tolerance, status, reason)
            }
            Some((v, _)) => {
                let value = convert(v.value, &v.unit, &p.unit)
                    .ok_or_else(|| CompareError::Unit { key: p.key.clone(), from: v.unit.clone(), to: p.unit.clone() })?;
                let abs_dev = value - p.value;
                let rel_dev = if p.value != 0.0 { Some(abs_dev / p.value.abs()) } else { None };
                let judged = p.tolerance.as_ref().filter(|t| t.rel.is_some() || t.abs.is_some());
                let (status, reason) = match judged {
                    // A section's written note on a value the paper prints without a tolerance
                    // (e.g. why it differs) is kept with it.
                    None => (Status::Reported, v.deviation_reason.clone()),
                    Some(t) if t.accepts(p.value, value) => (Status::Reproduced, None),
                    Some(_) => (
                        Status::Deviates,
                        Some(v.deviation_reason.clone().unwrap_or_else(|| UNEXPLAINED_DEVIATION.into())),
                    ),
                };
                ComparisonRow {
                    key: p.key.clone(),
                    value: Some(value),
                    unit: p.unit.clone(),
                    published: p.value,
                    abs_dev: Some(abs_dev),
                    rel_dev,
                    tolerance,
                    class: class.to_string(),
                    status,
                    reason,
                }
            }
        };
        rows.push(row);
    }
    Ok(rows)
}

/// Rows whose tolerance class is `must` and that are outside their tolerance.
pub const UNEXPLAINED_DEVIATION: &str = "outside tolerance; no explanation written yet";

/// Whether a row carries a reason written by its section (not the placeholder).
pub fn has_written_reason(row: &ComparisonRow) -> bool {
    row.reason.as_deref().is_some_and(|r| r != UNEXPLAINED_DEVIATION && !r.trim().is_empty())
}

/// Rows of class `must` that deviate.
pub fn failing_must(rows: &[ComparisonRow]) -> Vec<&ComparisonRow> {
    rows.iter().filter(|r| r.class == ToleranceClass::Must.to_string() && r.status == Status::Deviates).collect()
}

/// Counts by status.
pub fn status_counts(rows: &[ComparisonRow]) -> BTreeMap<Status, usize> {
    let mut m = BTreeMap::new();
    for r in rows {
        *m.entry(r.status).or_insert(0) += 1;
    }
    m
}

