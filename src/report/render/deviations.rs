//! The list of deviating values and their causes (the report's "Deviations and their causes"):
//! each cause is a pointer to its erratum, to the first deviation with the same cause, or the
//! cause's text without the long sentences the document already prints (in an earlier cause or
//! in the notes of a numbered table or figure).

use crate::comparison::{ComparisonRow, Reason, Status};
use crate::paper::artifact::Artifact;
use crate::paper::catalog;
use crate::report::errata::{without_repeated_sentences, ErratumView, FirstPrints};
use crate::report::output::file_stem;
use crate::report::paper_tables::reason_text;
use crate::units::format_number;
use serde::Serialize;
use std::collections::HashMap;

/// A deviating value and why.
#[derive(Debug, Clone, Serialize)]
pub struct DeviationView {
    pub key: String,
    pub anchor: String,
    pub class: String,
    pub published: String,
    pub regenerated: String,
    pub rel_dev: String,
    pub kind: String,
    pub reason: String,
}

/// The deviating values, in order, each with its cause: a pointer to its erratum, to the first
/// deviation with the same cause, or the cause's text without sentences already given.
pub(super) fn deviation_views(
    rows: &[ComparisonRow],
    errata: &[ErratumView],
    artifacts: &[Artifact],
) -> Vec<DeviationView> {
    let erratum_of: HashMap<&str, &str> = errata
        .iter()
        .filter(|e| !e.key.is_empty())
        .map(|e| (e.key.as_str(), e.number.as_str()))
        .collect();
    let mut first_with_reason: HashMap<String, usize> = HashMap::new();
    let mut first_with_sentence = notes_printed(artifacts);
    rows.iter()
        .filter(|r| r.status == Status::Deviates)
        .enumerate()
        .map(|(i, r)| {
            let text = reason_text(r);
            let shared = first_with_reason.get(&text).copied();
            if shared.is_none() {
                first_with_reason.insert(text.clone(), i + 1);
            }
            let text =
                without_repeated_sentences(&text, &format!("cause {}", i + 1), &mut first_with_sentence);
            DeviationView {
                key: r.key.to_string(),
                anchor: file_stem(r.key.label.as_str()),
                class: r.class.to_string(),
                published: format_number(r.published),
                regenerated: r.value.map(format_number).unwrap_or_else(|| "—".into()),
                rel_dev: r
                    .rel_dev
                    .map(|d| format!("{:+.3} %", 100.0 * d))
                    .unwrap_or_else(|| "—".into()),
                kind: deviation_kind(r).into(),
                reason: match (erratum_of.get(r.key.to_string().as_str()), shared) {
                    (Some(e), _) => format!("A print inconsistency of the paper: see erratum {e}."),
                    (None, Some(n)) if !text.is_empty() => format!("Same as cause {n}."),
                    _ => text,
                },
            }
        })
        .collect()
}

/// The long sentences of the notes under the paper's numbered tables and figures, each as printed
/// in "the notes of Table N" (the causes point there rather than repeat them).
fn notes_printed(artifacts: &[Artifact]) -> FirstPrints {
    let mut first = FirstPrints::default();
    for artifact in artifacts {
        if let Some(number) = catalog::paper_number(artifact.label.as_str()) {
            for note in &artifact.notes {
                first.record(note, &format!("the notes of {number}"));
            }
        }
    }
    first
}

/// The kind of cause a deviating row carries, in words.
fn deviation_kind(row: &ComparisonRow) -> &'static str {
    match &row.reason {
        _ if row.known_unexplained.is_some() => "known, unexplained",
        Some(Reason::Written { .. }) => "written cause",
        Some(Reason::Propagated { .. }) => "carried from another cell",
        Some(Reason::PrintInconsistency { .. }) => "print inconsistency",
        Some(Reason::PublishedBreaksLaw { .. }) => "printed pair breaks a law",
        Some(Reason::FreeLibrationInPrint { .. }) => "free libration in the print",
        _ => "unexplained",
    }
}
