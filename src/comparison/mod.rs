//! The comparison of regenerated values with the published ones: the only code that reads
//! `data/published/` next to computed numbers.
//!
//! - [`key`]: the typed result key `<label>/<row>/<column>`;
//! - [`policy`]: the tolerance policy `data/tolerances.toml` (every printed number judged, by
//!   kind of quantity, each rule with its reason);
//! - [`consistency`]: print checks of the term tables against the paper's own `tab:propmod`;
//! - [`judge`](mod@judge): the one judgement, status and typed reason per published value;
//! - [`golden`]: the snapshot of every regenerated value that CI diffs.
//!
//! [`compare`] judges every published value against the sections' artifacts; a regenerated
//! value with no published counterpart must be declared beyond the paper by its artifact.

pub mod consistency;
pub mod golden;
pub mod judge;
pub mod key;
pub mod policy;

pub use judge::{judge, Cell, ComparisonRow, Reason, Regenerated, Status};
pub use key::ResultKey;

use crate::paper::artifact::{Artifact, MissingValue, RegeneratedValue};
use crate::paper::published::{PublishedSet, PublishedValue};
use crate::units::Unit;
use consistency::{PrintCheck, PrintedModes};
use policy::{Policy, PolicyError, Tolerance};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Errors of the comparison.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("value `{key}`: cannot convert unit `{from}` to the published unit `{to}`")]
    Unit { key: String, from: Unit, to: Unit },
    #[error("value `{key}` is regenerated twice (artifacts `{first}` and `{second}`)")]
    Duplicate {
        key: String,
        first: String,
        second: String,
    },
    #[error("regenerated values that are not published and not declared beyond the paper (artifact: key): {}", .0.join(", "))]
    Undeclared(Vec<String>),
    #[error("artifact `{artifact}`: {source}")]
    Key { artifact: String, source: key::KeyError },
    #[error(transparent)]
    Policy(#[from] PolicyError),
    /// A `phase_modulated` declaration of the policy cannot be checked.
    #[error("tolerance policy {path}: rule `{rule}`")]
    PhaseModulated {
        path: PathBuf,
        rule: String,
        #[source]
        source: consistency::SidebandError,
    },
}

/// The default place of the policy: `tolerances.toml` beside the published directory.
pub fn default_policy_path(published_dir: &Path) -> PathBuf {
    published_dir
        .parent()
        .unwrap_or(Path::new("."))
        .join("tolerances.toml")
}

/// Gives `key` the check `check` unless an earlier check already flagged it.
fn flag_if_consistent(checks: &mut BTreeMap<String, PrintCheck>, key: String, check: PrintCheck) {
    if matches!(checks.get(&key), Some(PrintCheck::Consistent) | None) {
        checks.insert(key, check);
    }
}

/// What every published value is judged with: its tolerance and its print check.
#[derive(Debug, Clone)]
pub struct Reference<'a> {
    pub published: &'a PublishedSet,
    pub policy: Policy,
    tolerances: BTreeMap<String, Tolerance>,
    checks: BTreeMap<String, PrintCheck>,
    /// Labels of the term tables without a phase column.
    phaseless_tables: Vec<String>,
}

impl<'a> Reference<'a> {
    /// With the policy at `policy_path`.
    pub fn new(published: &'a PublishedSet, policy_path: &Path) -> Result<Self, CompareError> {
        let policy = Policy::load(policy_path)?;
        Self::with_policy(published, policy)
    }

    /// With the policy beside the published directory ([`default_policy_path`]).
    pub fn beside(published: &'a PublishedSet) -> Result<Self, CompareError> {
        Self::new(published, &default_policy_path(published.dir()))
    }

    pub fn with_policy(published: &'a PublishedSet, policy: Policy) -> Result<Self, CompareError> {
        let tolerances = policy.resolve_all(published)?;
        let modes = PrintedModes::from_published(published);
        let mut checks = BTreeMap::new();
        let mut phaseless_tables = vec![];
        for table in published.tables() {
            if table.is_term_table() && !table.values.iter().any(|v| v.column == "phase") {
                phaseless_tables.push(table.label.clone());
            }
            for value in &table.values {
                checks.insert(value.key.clone(), consistency::check(&modes, table, value));
            }
        }
        for pair in &policy.same_quantities {
            let [a, b] = &pair.keys;
            let (Some(pa), Some(pb)) = (published.get(a), published.get(b)) else {
                continue;
            };
            if (pa.value - pb.value).abs() > policy::printed_half_unit(pa) + policy::printed_half_unit(pb) {
                for (this, other) in [(pa, pb), (pb, pa)] {
                    let text = format!(
                        "print inconsistency: the paper prints the same quantity as {} {} in {} ({})",
                        other.printed, other.unit, other.key, pair.reason
                    );
                    checks.insert(
                        this.key.clone(),
                        PrintCheck::Contradicts {
                            implied: other.value,
                            text,
                        },
                    );
                }
            }
        }
        for declared in &policy.phase_modulated {
            let flagged = consistency::sideband_sign_checks(published, declared).map_err(|source| {
                CompareError::PhaseModulated {
                    path: policy.path.clone(),
                    rule: format!("phase_modulated {}", declared.tables.join(", ")),
                    source,
                }
            })?;
            for (key, check) in flagged {
                flag_if_consistent(&mut checks, key, check);
            }
        }
        for declared in &policy.secular_exchanges {
            let flagged = consistency::secular_exchange_checks(published, declared).map_err(|message| {
                PolicyError::Rule {
                    path: policy.path.clone(),
                    rule: format!("secular_exchange {}", declared.quantity),
                    message,
                }
            })?;
            for (key, check) in flagged {
                flag_if_consistent(&mut checks, key, check);
            }
        }
        for declared in &policy.free_librations {
            let (key, check) =
                consistency::printed_excursion_check(published, declared).map_err(|message| {
                    PolicyError::Rule {
                        path: policy.path.clone(),
                        rule: format!("free_libration {}", declared.error),
                        message,
                    }
                })?;
            flag_if_consistent(&mut checks, key, check);
        }
        Ok(Reference {
            published,
            policy,
            tolerances,
            checks,
            phaseless_tables,
        })
    }

    /// The judging context of one published value.
    pub fn cell(&self, value: &'a PublishedValue) -> Cell<'_> {
        let label = value.key.split('/').next().unwrap_or_default();
        Cell {
            published: value,
            tolerance: &self.tolerances[&value.key],
            print_check: &self.checks[&value.key],
            sign_is_phase: self.phaseless_tables.iter().any(|l| l == label),
        }
    }
}

/// A regenerated value that goes beyond the paper (no published counterpart), kept in the
/// golden snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BeyondPaperValue {
    pub key: ResultKey,
    pub value: f64,
    pub unit: Unit,
}

/// The outcome of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// One row per published value, in key order.
    pub rows: Vec<ComparisonRow>,
    /// Regenerated values without a published counterpart, declared so by their artifacts.
    pub beyond_paper: Vec<BeyondPaperValue>,
}

/// The reason of the declaration with the longest key prefix matching `key`, if any.
fn longest_prefix<'a>(declared: impl Iterator<Item = &'a MissingValue>, key: &str) -> Option<&'a str> {
    declared
        .filter(|m| key.starts_with(&m.key_prefix))
        .max_by_key(|m| m.key_prefix.len())
        .map(|m| m.reason.as_str())
}

/// Judges every published value of `reference` against the artifacts.
pub fn compare_with(reference: &Reference<'_>, artifacts: &[Artifact]) -> Result<Comparison, CompareError> {
    let mut regenerated: BTreeMap<&str, (&RegeneratedValue, &str)> = BTreeMap::new();
    let mut beyond_paper = vec![];
    let mut undeclared = vec![];
    for a in artifacts {
        for v in &a.values {
            if let Some((_, first)) = regenerated.insert(v.key.as_str(), (v, a.label.as_str())) {
                return Err(CompareError::Duplicate {
                    key: v.key.clone(),
                    first: first.into(),
                    second: a.label.clone(),
                });
            }
            if reference.published.get(&v.key).is_none() {
                let key: ResultKey = v.key.parse().map_err(|source| CompareError::Key {
                    artifact: a.label.clone(),
                    source,
                })?;
                // A further line of a printed term table (the frequency analysis finds more lines
                // than the paper prints) goes beyond the paper by nature; anything else must be
                // declared by its artifact.
                let further_line = reference
                    .published
                    .table(&key.label)
                    .is_some_and(|t| t.is_term_table() && t.values.iter().any(|p| p.column == key.column));
                if !further_line
                    && !a
                        .beyond_paper
                        .iter()
                        .any(|prefix| v.key.starts_with(prefix.as_str()))
                {
                    undeclared.push(format!("{}: {}", a.label, v.key));
                    continue;
                }
                beyond_paper.push(BeyondPaperValue {
                    key,
                    value: v.value,
                    unit: v.unit,
                });
            }
        }
    }
    if !undeclared.is_empty() {
        return Err(CompareError::Undeclared(undeclared));
    }
    beyond_paper.sort_by(|a, b| a.key.cmp(&b.key));
    let mut rows = vec![];
    for p in reference.published.iter() {
        let cell = reference.cell(p);
        let quoted = longest_prefix(artifacts.iter().flat_map(|a| a.quoted.iter()), &p.key);
        let outcome = match (regenerated.get(p.key.as_str()), quoted) {
            (Some((v, _)), _) => {
                let value =
                    crate::units::convert(v.value, v.unit, p.unit).ok_or_else(|| CompareError::Unit {
                        key: p.key.clone(),
                        from: v.unit,
                        to: p.unit,
                    })?;
                let mut row = judge(
                    &cell,
                    Regenerated::Value {
                        value,
                        explanation: v.explanation.as_ref(),
                    },
                );
                row.explanation = v.explanation.clone();
                row
            }
            (None, Some(source)) => judge(&cell, Regenerated::Quoted { source }),
            (None, None) => {
                let reason = longest_prefix(artifacts.iter().flat_map(|a| a.missing.iter()), &p.key);
                judge(&cell, Regenerated::NotRegenerated { reason })
            }
        };
        rows.push(outcome);
    }
    Ok(Comparison { rows, beyond_paper })
}

/// Judges every published value against the artifacts, with the policy beside the published
/// directory (the form the notebooks use).
pub fn compare(published: &PublishedSet, artifacts: &[Artifact]) -> Result<Vec<ComparisonRow>, CompareError> {
    Ok(compare_with(&Reference::beside(published)?, artifacts)?.rows)
}

/// Re-judges rows read back from a `results.json` against the published data and the policy:
/// status and reason are recomputed from each row's value and its section's explanation, and a
/// published value whose row is absent is judged as not regenerated, so neither an edited
/// status nor a deleted row can hide a failure.
pub fn rejudge(reference: &Reference<'_>, rows: &[ComparisonRow]) -> Vec<ComparisonRow> {
    let by_key: BTreeMap<String, &ComparisonRow> = rows.iter().map(|r| (r.key.to_string(), r)).collect();
    reference
        .published
        .iter()
        .map(|p| {
            let cell = reference.cell(p);
            let Some(row) = by_key.get(&p.key) else {
                return judge(&cell, Regenerated::NotRegenerated { reason: None });
            };
            let mut judged = match (row.value, &row.reason) {
                (Some(value), _) => judge(
                    &cell,
                    Regenerated::Value {
                        value,
                        explanation: row.explanation.as_ref(),
                    },
                ),
                (None, Some(Reason::QuotedFrom { source })) => judge(&cell, Regenerated::Quoted { source }),
                (None, Some(Reason::NotRegenerated { text })) => {
                    judge(&cell, Regenerated::NotRegenerated { reason: Some(text) })
                }
                (None, _) => judge(&cell, Regenerated::NotRegenerated { reason: None }),
            };
            judged.explanation = row.explanation.clone();
            judged
        })
        .collect()
}

/// Counts by status.
pub fn status_counts(rows: &[ComparisonRow]) -> BTreeMap<Status, usize> {
    let mut m = BTreeMap::new();
    for r in rows {
        *m.entry(r.status).or_insert(0) += 1;
    }
    m
}
