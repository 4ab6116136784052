//! The comparison of regenerated values with the published ones: the only code that reads
//! `data/published/` next to computed numbers.
//!
//! - [`policy`]: the tolerance policy `data/tolerances.toml` (every printed number judged, by
//!   kind of quantity, each rule with its reason);
//! - [`phase_reach`]: the phase reach of the proper modes, measured in the run, that the phase
//!   tolerances add;
//! - [`consistency`]: print checks of the term tables against the paper's own `tab:propmod`;
//! - [`judge`](mod@judge): the one judgement, status and typed reason per published value;
//! - [`golden`]: the snapshot of every regenerated value that CI diffs.
//!
//! [`compare`] judges every published value against the sections' artifacts; a regenerated
//! value with no published counterpart must be declared beyond the paper by its artifact.

pub mod consistency;
pub mod golden;
pub mod judge;
pub mod known;
pub mod phase_reach;
pub mod policy;
pub mod provenance;
pub mod scoreboard;

pub use judge::{judge, Cell, ComparisonRow, Reason, Regenerated, Status};
pub use known::{KnownDeviation, KnownDeviations};
pub use provenance::Provenance;
pub use scoreboard::Scoreboard;

use crate::key::{KeyError, ResultKey};
use crate::paper::artifact::{Artifact, MissingValue, RegeneratedValue};
use crate::paper::published::{PublishedSet, PublishedValue};
use crate::units::Unit;
use consistency::{PrintCheck, PrintedModes};
use phase_reach::MeasuredPhaseReach;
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
    Key { artifact: String, source: KeyError },
    #[error(transparent)]
    Policy(#[from] PolicyError),
    #[error(transparent)]
    Known(#[from] known::KnownError),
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
fn flag_if_consistent(checks: &mut BTreeMap<ResultKey, PrintCheck>, key: ResultKey, check: PrintCheck) {
    if matches!(checks.get(&key), Some(PrintCheck::Consistent) | None) {
        checks.insert(key, check);
    }
}

/// What every published value is judged with: its tolerance and its print check.
#[derive(Debug, Clone)]
pub struct Reference<'a> {
    pub published: &'a PublishedSet,
    pub policy: Policy,
    tolerances: BTreeMap<ResultKey, Tolerance>,
    checks: BTreeMap<ResultKey, PrintCheck>,
    /// The deviations without a cause that are listed, with what was tried.
    pub known: KnownDeviations,
    /// Whether the ephemeris of the run is the built-in one, fitted to the paper's orbital
    /// representation (its tables' cells are then calibrated, not independent).
    pub fitted_ephemeris: bool,
}

impl<'a> Reference<'a> {
    /// With the policy at `policy_path`.
    pub fn new(published: &'a PublishedSet, policy_path: &Path) -> Result<Self, CompareError> {
        let policy = Policy::load(policy_path)?;
        let known = KnownDeviations::load(&known::default_known_path(policy_path))?;
        Ok(Self::with_policy(published, policy)?.with_known(known))
    }

    /// With the deviations listed in `known`.
    pub fn with_known(mut self, known: KnownDeviations) -> Self {
        self.known = known;
        self
    }

    /// For a run on the built-in, fitted ephemeris (`true`, the default) or on an external one.
    pub fn with_fitted_ephemeris(mut self, fitted: bool) -> Self {
        self.fitted_ephemeris = fitted;
        self
    }

    /// With the policy beside the published directory ([`default_policy_path`]).
    pub fn beside(published: &'a PublishedSet) -> Result<Self, CompareError> {
        Self::new(published, &default_policy_path(published.dir()))
    }

    pub fn with_policy(published: &'a PublishedSet, policy: Policy) -> Result<Self, CompareError> {
        let tolerances = policy.resolve_all(published)?;
        let modes = PrintedModes::from_published(published);
        let mut checks = BTreeMap::new();
        for table in published.tables() {
            for value in &table.values {
                checks.insert(value.key.clone(), consistency::check(&modes, table, value));
            }
        }
        for (_, bar) in published.bars() {
            checks.insert(bar.key.clone(), PrintCheck::Consistent);
        }
        for declared in &policy.phase_modulated {
            let flagged = consistency::sideband_sign_checks(published, declared).map_err(|source| {
                CompareError::PhaseModulated {
                    path: policy.path.clone(),
                    rule: format!(
                        "phase_modulated {}",
                        declared
                            .tables
                            .iter()
                            .map(|l| l.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    source,
                }
            })?;
            for (key, check) in flagged {
                flag_if_consistent(&mut checks, key, check);
            }
            for (key, check) in consistency::even_sideband_sign_checks(published, declared) {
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
            known: KnownDeviations::default(),
            fitted_ephemeris: true,
        })
    }

    /// This reference with the phase reach of the proper modes measured in the run added to
    /// the tolerances of the phases whose rule asks for it ([`phase_reach`]).
    pub fn with_phase_reach(&self, reach: &MeasuredPhaseReach) -> Reference<'a> {
        let mut out = self.clone();
        for (key, tolerance) in out.tolerances.iter_mut() {
            if tolerance.phase_reach.is_some() {
                *tolerance =
                    tolerance.with_phase_reach(|mode| reach.for_cell(mode, key, self.fitted_ephemeris));
                if let (Some(share), Some(note)) = (
                    tolerance.phase_reach.as_mut(),
                    reach.note_for(key, self.fitted_ephemeris),
                ) {
                    share.note = Some(note);
                }
            }
        }
        out
    }

    /// The judging context of one published value.
    pub fn cell(&self, value: &'a PublishedValue) -> Cell<'_> {
        Cell {
            published: value,
            tolerance: &self.tolerances[&value.key],
            print_check: &self.checks[&value.key],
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

/// The reason of the narrowest declaration matching `key`, if any.
fn longest_prefix<'a>(declared: impl Iterator<Item = &'a MissingValue>, key: &ResultKey) -> Option<&'a str> {
    declared
        .filter(|m| m.key_prefix.matches(key))
        .max_by_key(|m| m.key_prefix.depth())
        .map(|m| m.reason.as_str())
}

/// Judges every published value of `reference` against the artifacts.
pub fn compare_with(reference: &Reference<'_>, artifacts: &[Artifact]) -> Result<Comparison, CompareError> {
    let mut regenerated: BTreeMap<&ResultKey, (&RegeneratedValue, &str)> = BTreeMap::new();
    let mut beyond_paper = vec![];
    let mut undeclared = vec![];
    for a in artifacts {
        for v in &a.values {
            if let Some((_, first)) = regenerated.insert(&v.key, (v, a.label.as_str())) {
                return Err(CompareError::Duplicate {
                    key: v.key.to_string(),
                    first: first.into(),
                    second: a.label.to_string(),
                });
            }
            if reference.published.get(&v.key).is_none() {
                let key = v.key.clone();
                // A further line of a printed term table (the frequency analysis finds more lines
                // than the paper prints) goes beyond the paper by nature; anything else must be
                // declared by its artifact.
                let further_line = reference
                    .published
                    .table_of_label(&key.label)
                    .is_some_and(|t| t.is_term_table() && t.values.iter().any(|p| p.column == key.column));
                if !further_line && !a.beyond_paper.iter().any(|prefix| prefix.matches(&v.key)) {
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
    // By label, row, column and bar (the order of `results.json` since its first version).
    beyond_paper.sort_by(|a, b| a.key.parts().cmp(&b.key.parts()));
    let reach = MeasuredPhaseReach::measure(reference.published, |key| {
        let (v, _) = regenerated.get(key)?;
        crate::units::convert(v.value, v.unit, reference.published.get(key)?.unit)
    });
    let reference = &reference.with_phase_reach(&reach);
    let mut rows = vec![];
    for p in reference.published.iter() {
        let cell = reference.cell(p);
        let quoted = longest_prefix(artifacts.iter().flat_map(|a| a.quoted.iter()), &p.key);
        let outcome = match (regenerated.get(&p.key), quoted) {
            (Some((v, _)), _) => {
                let value =
                    crate::units::convert(v.value, v.unit, p.unit).ok_or_else(|| CompareError::Unit {
                        key: p.key.to_string(),
                        from: v.unit,
                        to: p.unit,
                    })?;
                let mut row = judge(
                    &cell,
                    Regenerated::Value {
                        value,
                        explanation: v.explanation.as_ref(),
                        input_rounding_rel: v.input_rounding_rel,
                        analysis_window_rel: v.analysis_window_rel,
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
    complete(reference, &mut rows);
    Ok(Comparison { rows, beyond_paper })
}

/// Judges every published value against the artifacts, with the policy beside the published
/// directory (the form the notebooks use).
pub fn compare(published: &PublishedSet, artifacts: &[Artifact]) -> Result<Vec<ComparisonRow>, CompareError> {
    Ok(compare_with(&Reference::beside(published)?, artifacts)?.rows)
}

/// Re-judges rows read back from a `results.json` against the published data and the policy:
/// status, provenance and reason are recomputed from each row's value alone, and a published
/// value whose row is absent is judged as not regenerated, so neither an edited status nor a
/// deleted row can hide a failure. The phase reach of the proper modes is measured again from
/// the rows' values. The file's own explanations, reasons and input-rounding
/// allowances excuse nothing: what the sections measured is taken from `trusted` (the committed
/// golden snapshot) when it is given, and from nowhere otherwise.
pub fn rejudge(
    reference: &Reference<'_>,
    rows: &[ComparisonRow],
    trusted: Option<&golden::ResultsFile>,
) -> Vec<ComparisonRow> {
    let by_key: BTreeMap<&ResultKey, &ComparisonRow> = rows.iter().map(|r| (&r.key, r)).collect();
    let trusted_rows: BTreeMap<&ResultKey, &ComparisonRow> = trusted
        .map(|file| file.results.iter().map(|r| (&r.key, r)).collect())
        .unwrap_or_default();
    // The phase reach is measured again from the file's own values.
    let reach = MeasuredPhaseReach::measure(reference.published, |key| by_key.get(key)?.value);
    let reference = &reference.with_phase_reach(&reach);
    let mut judged: Vec<ComparisonRow> = reference
        .published
        .iter()
        .map(|p| {
            let cell = reference.cell(p);
            let Some(row) = by_key.get(&p.key) else {
                return judge(&cell, Regenerated::NotRegenerated { reason: None });
            };
            let trusted_row = trusted_rows.get(&p.key);
            let explanation = trusted_row.and_then(|r| r.explanation.as_ref());
            let input_rounding_rel = trusted_row.and_then(|r| r.input_rounding_rel);
            let analysis_window_rel = trusted_row.and_then(|r| r.analysis_window_rel);
            let mut judged = match (row.value, &row.reason) {
                (Some(value), _) => judge(
                    &cell,
                    Regenerated::Value {
                        value,
                        explanation,
                        input_rounding_rel,
                        analysis_window_rel,
                    },
                ),
                (None, Some(Reason::QuotedFrom { source })) => judge(&cell, Regenerated::Quoted { source }),
                (None, Some(Reason::NotRegenerated { text })) => {
                    judge(&cell, Regenerated::NotRegenerated { reason: Some(text) })
                }
                (None, _) => judge(&cell, Regenerated::NotRegenerated { reason: None }),
            };
            judged.explanation = explanation.cloned();
            judged
        })
        .collect();
    complete(reference, &mut judged);
    judged
}

/// Whether a `[[printed_input]]` declaration of the policy names the cell.
fn is_declared_input(policy: &Policy, key: &ResultKey) -> bool {
    policy.printed_inputs.iter().any(|d| d.matches(key))
}

/// The provenance a cell has before repeats are looked for.
fn declared_provenance(reference: &Reference<'_>, key: &ResultKey) -> Provenance {
    if is_declared_input(&reference.policy, key) {
        Provenance::Input
    } else if reference.fitted_ephemeris
        && crate::paper::orbital_representation::FITTED_TABLES.contains(&key.label.as_str())
    {
        Provenance::Calibrated
    } else {
        Provenance::Independent
    }
}

/// A deviation carried from another cell through a measured sensitivity
/// ([`crate::paper::artifact::Propagation`]): ours divided by (q/q_printed)^s, with q the
/// quantity at `from_key`, judged with the cell's tolerance; the reason when that is within it.
fn propagated_reason(
    reference: &Reference<'_>,
    rows: &[ComparisonRow],
    row: &ComparisonRow,
) -> Option<Reason> {
    let explanation = row.explanation.as_ref()?;
    let propagation = explanation.propagated.as_ref()?;
    let value = row.value?;
    let from = rows.iter().find(|r| r.key == propagation.from_key)?;
    let ratio = from.value? / from.published;
    if !(ratio.is_finite() && ratio > 0.0) {
        return None;
    }
    let carried = ratio.powf(propagation.log_sensitivity);
    let corrected = value / carried;
    let p = reference.published.get(&row.key)?;
    let tolerance = &reference.tolerances[&p.key];
    tolerance
        .accepts_distance(p.value, corrected - p.value)
        .then(|| Reason::Propagated {
            text: format!(
                "{} Our {} is {:+.3} % from its print; at the measured d ln|x|/d ln q = {:.3} that carries {:+.3} % into this value, which leaves {:+.3} % ({} {}), within tolerance.",
                explanation.text,
                propagation.from_key,
                100.0 * (ratio - 1.0),
                propagation.log_sensitivity,
                100.0 * (carried - 1.0),
                100.0 * (corrected - p.value) / p.value.abs(),
                crate::units::format_number(corrected),
                p.unit
            ),
        })
}

/// Completes judged rows: the provenance of each (inputs, calibrated cells, repeats), the
/// deviations carried from other cells, and the known deviations.
fn complete(reference: &Reference<'_>, rows: &mut [ComparisonRow]) {
    for row in rows.iter_mut() {
        row.provenance = declared_provenance(reference, &row.key);
    }
    scoreboard::mark_repeats(rows, |key| crate::paper::catalog::rank(key.label.as_str()));
    scoreboard::flag_printed_twice(rows, reference.published);
    let carried: Vec<(usize, Reason)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.status == Status::Deviates && r.is_unexplained())
        .filter_map(|(i, r)| propagated_reason(reference, rows, r).map(|reason| (i, reason)))
        .collect();
    for (i, reason) in carried {
        rows[i].reason = Some(reason);
    }
    for row in rows.iter_mut() {
        row.known_unexplained = None;
        if !row.is_unexplained() {
            continue;
        }
        let (Some(listed), Some(value)) = (reference.known.by_key.get(&row.key), row.value) else {
            continue;
        };
        if listed.still_at(value) {
            row.known_unexplained = Some(listed.tried.clone());
        } else if let Some(Reason::Unexplained { text }) = &mut row.reason {
            text.push_str(&format!(
                "; listed in the known deviations at {}, but now {}: it moved",
                listed.value, value
            ));
        }
    }
}

/// Listings of the known deviations that no longer match a deviation without a cause: a key
/// not published, or a cell now reproduced or caused (the listing is to be removed). A cell that
/// this run did not regenerate, for a reason its section gives, is not judged stale.
pub fn stale_known(reference: &Reference<'_>, rows: &[ComparisonRow]) -> Vec<String> {
    reference
        .known
        .by_key
        .values()
        .filter_map(|listed| {
            let row = rows.iter().find(|r| r.key == listed.key);
            match row {
                None => Some(format!(
                    "{}: listed in {} but not published",
                    listed.key,
                    reference.known.path.display()
                )),
                // A cell not regenerated in this run (a stage left out) says nothing of its listing.
                Some(r) if r.status == Status::Missing && r.reason.as_ref().is_some_and(Reason::is_cause) => {
                    None
                }
                Some(r) if !r.is_unexplained() => Some(format!(
                    "{}: listed in {} as a deviation without a cause, but it is now {}{}",
                    listed.key,
                    reference.known.path.display(),
                    r.status.as_str(),
                    r.reason
                        .as_ref()
                        .map(|x| format!(" ({})", x.text()))
                        .unwrap_or_default()
                )),
                Some(_) => None,
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use consistency::{InconsistencyKind, PrintInconsistency};

    /// Every print inconsistency the checks find in the published data is written as a note that
    /// reads back as the same kind: a `results.json` read again keeps the typed check.
    #[test]
    fn every_print_inconsistency_reads_back_as_its_kind() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
        let published = crate::paper::published::load_published_dir(dir).unwrap();
        let reference = Reference::beside(&published).unwrap();
        let mut kinds = std::collections::BTreeSet::new();
        // The printed-twice note is made from two cells' prints once their rows are repeats.
        let (first, second) = (published.iter().next().unwrap(), published.iter().nth(1).unwrap());
        let printed_twice = PrintInconsistency::printed_twice(&[(&second.printed, second.unit, &second.key)]);
        let notes = published
            .iter()
            .filter_map(|value| {
                reference
                    .cell(value)
                    .print_check
                    .inconsistency()
                    .map(|n| (value, n))
            })
            .chain(std::iter::once((first, printed_twice)));
        for (value, found) in notes {
            let json = serde_json::to_string(&found).unwrap();
            assert_eq!(
                json,
                serde_json::to_string(&found.text).unwrap(),
                "written as its note"
            );
            let back: PrintInconsistency = serde_json::from_str(&json).unwrap();
            assert_eq!(back, found, "{}", value.key);
            kinds.insert(format!("{:?}", found.kind));
        }
        // Every kind is in the round trip.
        for kind in [
            InconsistencyKind::HalfTurnTwice,
            InconsistencyKind::Contradicts,
            InconsistencyKind::SidebandSigns,
            InconsistencyKind::PrintedTwice,
        ] {
            assert!(
                kinds.contains(&format!("{kind:?}")),
                "no {kind:?} in the published data"
            );
        }
        assert!("print inconsistency: something else"
            .parse::<PrintInconsistency>()
            .is_err());
    }
}
