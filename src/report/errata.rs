//! The errata of the rebuilt paper (the paper's own inconsistencies that the comparison found,
//! and the sections' findings about what a printed column means), and the list of causes
//! printed without repeating a long sentence.

use super::paper_tables::{printed_text, reason_text};
use crate::comparison::{ComparisonRow, Reason};
use crate::paper::catalog;
use crate::paper::published::PublishedSet;
use crate::units::format_number;
use serde::Serialize;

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

/// Shortest sentence, in characters, that the document prints only once.
const LONG_SENTENCE_CHARS: usize = 100;

/// The long sentences already printed, each with where it was printed ("cause 3", "the notes of
/// Table 9"), so that a later text points there instead of printing it again.
#[derive(Debug, Default)]
pub(super) struct FirstPrints {
    places: Vec<(String, String)>,
}

impl FirstPrints {
    /// Records the long sentences of `text` as printed at `place`, unless printed before.
    pub(super) fn record(&mut self, text: &str, place: &str) {
        for sentence in text.split_inclusive(". ") {
            let core = sentence_core(sentence).0;
            if core.chars().count() >= LONG_SENTENCE_CHARS && self.earlier_print(core).is_none() {
                self.places.push((core.to_string(), place.to_string()));
            }
        }
    }

    /// Where a long sentence ending like `core` was printed, and the byte offset in `core` where
    /// the shared ending starts (at a word boundary, with at least [`LONG_SENTENCE_CHARS`]
    /// characters in common).
    fn earlier_print(&self, core: &str) -> Option<(usize, &str)> {
        self.places
            .iter()
            .filter_map(|(earlier, place)| shared_ending_start(core, earlier).map(|at| (at, place.as_str())))
            .min_by_key(|(at, _)| *at)
    }
}

/// A sentence without its surrounding space and its closing brackets (returned apart, so that a
/// sentence that closes a parenthesis matches the same sentence printed without it).
fn sentence_core(sentence: &str) -> (&str, &str) {
    let trimmed = sentence.trim();
    let core = trimmed.trim_end_matches(')');
    (core, &trimmed[core.len()..])
}

/// Byte offset in `core` where the ending it shares with `earlier` starts, moved forward to a
/// word boundary; `None` when less than [`LONG_SENTENCE_CHARS`] characters are shared.
fn shared_ending_start(core: &str, earlier: &str) -> Option<usize> {
    let shared_bytes: usize = core
        .chars()
        .rev()
        .zip(earlier.chars().rev())
        .take_while(|(a, b)| a == b)
        .map(|(a, _)| a.len_utf8())
        .sum();
    let mut at = core.len() - shared_bytes;
    let whole = at == 0 || (shared_bytes == earlier.len() && core[..at].ends_with(' '));
    if !whole {
        at += core[at..].find(' ')? + 1;
    }
    // The shared ending must start a sentence or a clause, so that the pointer replaces a
    // whole quotation, never the tail of a sentence that differs in a number.
    let starts_clause = at == 0
        || [": ", "(", "; "]
            .iter()
            .any(|opening| core[..at].ends_with(opening));
    (starts_clause && core[at..].chars().count() >= LONG_SENTENCE_CHARS).then_some(at)
}

/// `text` with each long sentence already printed elsewhere replaced by a pointer to where it
/// was printed (a run of sentences printed at one place gets one pointer); the other long
/// sentences are recorded as printed at `place`.
pub(super) fn without_repeated_sentences(text: &str, place: &str, first: &mut FirstPrints) -> String {
    let mut out = String::new();
    let mut last_pointer: Option<String> = None;
    for sentence in text.split_inclusive(". ") {
        let (core, closing) = sentence_core(sentence);
        let earlier = (core.chars().count() >= LONG_SENTENCE_CHARS)
            .then(|| first.earlier_print(core))
            .flatten()
            .filter(|(_, where_)| *where_ != place)
            .map(|(at, where_)| (at, where_.to_string()));
        match earlier {
            Some((at, where_)) => {
                out.push_str(&core[..at]);
                if last_pointer.as_deref() != Some(where_.as_str()) || at > 0 {
                    if out.is_empty() || out.ends_with(". ") {
                        out.push_str(&format!("(As in {where_}.)"));
                    } else {
                        out.push_str(&format!("as in {where_}."));
                    }
                } else {
                    out = out.trim_end().to_string();
                }
                out.push_str(closing);
                out.push(' ');
                last_pointer = Some(where_);
            }
            None => {
                first.record(sentence, place);
                out.push_str(sentence);
                last_pointer = None;
            }
        }
    }
    without_unmatched_closing_brackets(out.trim_end())
}

/// `text` without the closing brackets whose opening a pointer replaced.
fn without_unmatched_closing_brackets(text: &str) -> String {
    let mut depth = 0usize;
    text.chars()
        .filter(|&c| match c {
            '(' => {
                depth += 1;
                true
            }
            ')' if depth == 0 => false,
            ')' => {
                depth -= 1;
                true
            }
            _ => true,
        })
        .collect()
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

    const LONG: &str = "A sentence that is long enough to count as one the reader should not have to read twice in the list of causes.";

    #[test]
    fn a_long_sentence_is_printed_once() {
        let mut first = FirstPrints::default();
        assert_eq!(
            without_repeated_sentences(&format!("{LONG} Short one."), "cause 1", &mut first),
            format!("{LONG} Short one.")
        );
        assert_eq!(
            without_repeated_sentences(&format!("{LONG} Other short."), "cause 2", &mut first),
            "(As in cause 1.) Other short."
        );
    }

    #[test]
    fn a_quoted_sentence_behind_another_opening_points_at_the_note_that_prints_it() {
        let mut first = FirstPrints::default();
        first.record(&format!("Column X: {LONG} {LONG2}"), "the notes of Table 9");
        let cause =
            format!("outside tolerance (2.3 % off); no cause found (the section remarks: {LONG} {LONG2})");
        assert_eq!(
            without_repeated_sentences(&cause, "cause 6", &mut first),
            "outside tolerance (2.3 % off); no cause found (the section remarks: as in the notes of Table 9.)"
        );
    }

    #[test]
    fn a_sentence_that_differs_in_a_number_is_printed_whole() {
        let mut first = FirstPrints::default();
        let earlier = format!("Our closed form gives +0.09 km from the constant: {LONG}");
        first.record(&earlier, "cause 1");
        let later = format!("Our closed form gives +0.05 km from the constant: {LONG}");
        assert_eq!(without_repeated_sentences(&later, "cause 2", &mut first), later);
    }

    #[test]
    fn a_quotation_replaced_whole_leaves_no_closing_bracket() {
        let mut first = FirstPrints::default();
        let cause = format!("no cause found (the section remarks: {LONG} {LONG2})");
        without_repeated_sentences(&cause, "cause 1", &mut first);
        assert_eq!(
            without_repeated_sentences(&cause, "cause 2", &mut first),
            "(As in cause 1.)"
        );
    }

    #[test]
    fn short_shared_endings_are_kept() {
        let mut first = FirstPrints::default();
        first.record(LONG, "cause 1");
        let other = "A different opening that still ends the same way, in the list of causes.";
        assert_eq!(without_repeated_sentences(other, "cause 2", &mut first), other);
    }

    const LONG2: &str = "Another sentence of the same remark, long enough again to be printed only once on the page of the report.";
}
