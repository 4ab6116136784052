//! The layout of the report's items, before any is built: which labels the report shows and in
//! what order, the published values of each, the section each is shown in, and which notes are
//! still to be shown. It computes nothing of the paper (no equation); it only arranges the
//! published values (`data/published/`) and the run's artifacts.

use crate::key::Label;
use crate::paper::artifact::{Artifact, Section};
use crate::paper::catalog;
use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue};
use crate::report::{display_label, owed_by, PAPER_FIGURES};
use std::collections::{BTreeMap, HashSet};

/// The section a label is shown in: the catalog's (the layout of the rebuilt paper), else the
/// artifact's, else supplemental.
pub(super) fn section_of(label: &Label, artifacts: &[Artifact]) -> Section {
    catalog::entry_of(label.as_str())
        .map(|e| e.section)
        .or_else(|| artifacts.iter().find(|a| a.label == *label).map(|a| a.section))
        .or_else(|| owed_by(label.as_str()).map(|o| o.section))
        .unwrap_or(Section::Supplemental)
}

/// Published values grouped by label (a text passage is its own label), each with its table,
/// in file order.
pub(super) type ValuesByLabel<'a> = BTreeMap<Label, (&'a PublishedTable, Vec<&'a PublishedValue>)>;

/// The published values of `published`, by label.
pub(super) fn values_by_label(published: &PublishedSet) -> ValuesByLabel<'_> {
    let mut values_of: ValuesByLabel<'_> = BTreeMap::new();
    for table in published.tables() {
        for v in &table.values {
            values_of
                .entry(display_label(&v.key).clone())
                .or_insert((table, vec![]))
                .1
                .push(v);
        }
    }
    values_of
}

/// Every label the report shows: the published ones, the paper's figures and the artifacts
/// with a figure or a table, in the catalog's order.
pub(super) fn labels_in_order(values_of: &ValuesByLabel<'_>, artifacts: &[Artifact]) -> Vec<Label> {
    let mut labels: Vec<Label> = values_of.keys().cloned().collect();
    for (label, _) in PAPER_FIGURES {
        if !labels.iter().any(|l| l == label) {
            labels.push(Label::new(label));
        }
    }
    for a in artifacts {
        if !labels.contains(&a.label) && (a.figure.is_some() || a.table.is_some()) {
            labels.push(a.label.clone());
        }
    }
    labels.sort_by_key(|l| (catalog::rank(l.as_str()), l.clone()));
    labels
}

/// The notes shown so far while the items are built. A note shared by several artifacts of a
/// section (the ephemeris used) is shown once, at its first artifact; a finding about what the
/// print means is an erratum, and the note at its table points to it.
#[derive(Default)]
pub(super) struct ShownNotes {
    shown: HashSet<(Section, String)>,
    /// (label, finding), numbered F1, F2, … in this order.
    pub(super) findings: Vec<(String, String)>,
}

impl ShownNotes {
    /// The notes of `label` not yet shown in `section`, findings replaced by a pointer to the
    /// errata.
    pub(super) fn fresh(&mut self, section: Section, label: &Label, notes: Vec<String>) -> Vec<String> {
        notes
            .into_iter()
            .filter(|n| self.shown.insert((section, n.clone())))
            .map(|n| match n.strip_prefix("Finding: ") {
                Some(finding) => {
                    self.findings.push((label.to_string(), finding.to_string()));
                    format!(
                        "A finding on this table is listed with the errata (F{}).",
                        self.findings.len()
                    )
                }
                None => n,
            })
            .collect()
    }
}

/// The place of `section` in [`Section::ALL`] (the last place for one not listed).
pub(super) fn section_index(section: Section) -> usize {
    Section::ALL
        .iter()
        .position(|x| *x == section)
        .unwrap_or(Section::ALL.len() - 1)
}
