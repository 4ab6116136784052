//! The errata of the rebuilt paper (the paper's own inconsistencies that the comparison found,
//! and the sections' findings about what a printed column means), and the list of causes
//! printed without repeating a long sentence.

use super::paper_tables::{printed_text, reason_text};
use crate::comparison::{ComparisonRow, Reason};
use crate::paper::catalog;
use crate::paper::published::PublishedSet;
use crate::units::format_number;
use serde::Serialize;
use std::collections::HashMap;

/// One erratum of the paper: a printed number that its own numbers contradict, or a finding
/// of a section about what the print means, with the evidence computed in the run.
#[derive(Debug, Clone, Serialize)]
pub struct ErratumView {
    /// "E1", "E2", … in the order of the paper.
    pub number: String,
    pub label: String,
    /// The cell (empty for a finding about a whole table).
    pub key: String,
    pub printed: String,
    pub ours: String,
    pub evidence: String,
}

/// Sentences of 100 characters or more shorter than their first print: a cause that repeats
/// a long sentence of an earlier cause says "(as in cause N)" in its place. `first` maps each
/// long sentence to the cause that printed it first.
pub(super) fn without_repeated_sentences(
    text: &str,
    cause: usize,
    first: &mut HashMap<String, usize>,
) -> String {
    let mut out = String::new();
    for sentence in text.split_inclusive(". ") {
        let key = sentence.trim().to_string();
        if key.chars().count() < 100 {
            out.push_str(sentence);
            continue;
        }
        match first.get(&key) {
            Some(&n) if n != cause => out.push_str(&format!("(As in cause {n}.) ")),
            _ => {
                first.insert(key, cause);
                out.push_str(sentence);
            }
        }
    }
    out.trim_end().to_string()
}

/// The errata: every cell whose print the paper's own numbers contradict (a print check of
/// `comparison::consistency`, a printed pair that breaks a law our model keeps, a free libration
/// the print holds), in the paper's order, then the sections' findings (`Finding:` notes).
pub(super) fn errata_of(
    rows: &[ComparisonRow],
    published: &PublishedSet,
    findings: &[(String, String)],
) -> Vec<ErratumView> {
    let mut flagged: Vec<&ComparisonRow> = rows
        .iter()
        .filter(|r| {
            r.print_inconsistency.is_some()
                || matches!(
                    r.reason,
                    Some(Reason::PrintInconsistency { .. })
                        | Some(Reason::PublishedBreaksLaw { .. })
                        | Some(Reason::FreeLibrationInPrint { .. })
                )
        })
        .collect();
    flagged.sort_by_key(|r| catalog::rank(r.key.label.as_str()));
    let mut errata: Vec<ErratumView> = flagged
        .iter()
        .enumerate()
        .map(|(i, r)| ErratumView {
            number: format!("E{}", i + 1),
            label: r.key.label.to_string(),
            key: r.key.to_string(),
            printed: published
                .get(&r.key)
                .map(printed_text)
                .unwrap_or_else(|| format_number(r.published)),
            ours: r.value.map(format_number).unwrap_or_else(|| "—".into()),
            evidence: reason_text(r),
        })
        .collect();
    errata.extend(findings.iter().enumerate().map(|(i, (label, text))| ErratumView {
        number: format!("F{}", i + 1),
        label: label.clone(),
        key: String::new(),
        printed: String::new(),
        ours: String::new(),
        evidence: text.clone(),
    }));
    errata
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_sentence_is_printed_once() {
        let long = "A sentence that is long enough to count as one the reader should not have to read twice in the list of causes.";
        let mut first = HashMap::new();
        assert_eq!(
            without_repeated_sentences(&format!("{long} Short one."), 1, &mut first),
            format!("{long} Short one.")
        );
        assert_eq!(
            without_repeated_sentences(&format!("{long} Other short."), 2, &mut first),
            "(As in cause 1.) Other short."
        );
    }
}
