//! The labels of the paper's tables, figures and passages of the text (`tab:err`, `fig:swap`,
//! `text:drift`) in the prose of the report (notes, reasons, causes, errata, section summaries),
//! as links to the heading that shows the item, in the reader's words: "Table 12 tab:err", the
//! number the report gives the item beside its label. One scanner for both outputs: the `eqrefs`
//! filter of the HTML page (`super::equations::references_html`) and the `latex` filter of
//! `paper.tex` (`super::latex`). A label the document does not show stays plain text, so no link
//! leads nowhere. It computes nothing of the paper.

use crate::key::LabelKind;
use std::collections::BTreeMap;

/// Where a shown item is and what the document calls it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ItemTarget {
    /// The id of its heading on the HTML page (`tab_err`).
    pub anchor: String,
    /// Its number ("Table 12", "Figure B1"); empty for a passage of the text, which has none.
    pub number: String,
}

/// The items a document shows, by label.
pub type ItemTargets = BTreeMap<String, ItemTarget>;

/// One label found in escaped text, as [`rewrite_item_labels`] hands it to its writer.
pub struct Found<'a> {
    /// The label (`text:uncertainty_mc`).
    pub label: &'a str,
    /// The label as the escaped text writes it (`text:uncertainty\_mc` in LaTeX).
    pub shown: &'a str,
    /// The item the label names.
    pub target: &'a ItemTarget,
    /// Whether the label starts a result key (`tab:observ/Janus:a`): the key is kept as written.
    pub in_key: bool,
}

/// Rewrites, in `escaped` (text already escaped for its output), each whole label of `targets`
/// with `write`; other text, and labels `targets` lacks, are kept. `underscore` is how the
/// output escapes `_` (`\_` in LaTeX), `key_separator` how it writes the `/` of a key
/// (`&#x2F;` in HTML). A label inside a word (`xtab:a`) or followed by more of a name
/// (`tab:observed` for `tab:observ`) is not one.
pub fn rewrite_item_labels(
    escaped: &str,
    underscore: &str,
    key_separator: &str,
    targets: &ItemTargets,
    write: impl Fn(&Found<'_>) -> String,
) -> String {
    let mut out = String::with_capacity(escaped.len());
    let mut rest = escaped;
    'scan: while !rest.is_empty() {
        let starts_word = !out
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '\\' || c == ':');
        for prefix in LabelKind::ALL
            .map(LabelKind::prefix)
            .into_iter()
            .filter(|_| starts_word)
        {
            let Some(tail) = rest.strip_prefix(prefix) else {
                continue;
            };
            // The label's name: letters, digits and (escaped) underscores between them.
            let (mut len, mut label) = (0, prefix.to_string());
            loop {
                let t = &tail[len..];
                if let Some(c) = t.chars().next().filter(char::is_ascii_alphanumeric) {
                    label.push(c);
                    len += 1;
                } else if t.starts_with(underscore)
                    && t[underscore.len()..].starts_with(|c: char| c.is_ascii_alphanumeric())
                {
                    label.push('_');
                    len += underscore.len();
                } else {
                    break;
                }
            }
            let end = prefix.len() + len;
            let name_goes_on = tail[len..].starts_with(|c: char| c.is_alphanumeric() || c == '_');
            match targets.get(&label) {
                Some(target) if len > 0 && !name_goes_on => {
                    out.push_str(&write(&Found {
                        label: &label,
                        shown: &rest[..end],
                        target,
                        in_key: rest[end..].starts_with(key_separator),
                    }));
                    rest = &rest[end..];
                    continue 'scan;
                }
                _ => {}
            }
        }
        let c = rest.chars().next().expect("rest is not empty");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// Escaped HTML with each label of `targets` a link to its heading: "Table 12" and the label
/// (set as the page sets labels), the number joined to its word by a no-break space; a label
/// that starts a key, or one of a passage without a number, is linked as written.
pub fn item_links_html(escaped: &str, targets: &ItemTargets) -> String {
    rewrite_item_labels(escaped, "_", "&#x2F;", targets, |found| {
        let label = format!("<span class=\"label\">{}</span>", found.shown);
        let shown = if found.in_key || found.target.number.is_empty() {
            label
        } else {
            format!("{} {label}", found.target.number.replace(' ', "\u{a0}"))
        };
        format!(
            "<a class=\"itemref\" href=\"#{}\">{shown}</a>",
            found.target.anchor
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn targets() -> ItemTargets {
        [
            ("tab:err", "tab_err", "Table 12"),
            ("text:uncertainty_mc", "text_uncertainty_mc", "Table B1"),
            ("text:drift", "text_drift", ""),
        ]
        .into_iter()
        .map(|(l, a, n)| {
            let target = ItemTarget {
                anchor: a.into(),
                number: n.into(),
            };
            (l.to_string(), target)
        })
        .collect()
    }

    #[test]
    fn shown_labels_become_links_with_their_number() {
        let html = item_links_html(
            "see tab:err, text:uncertainty_mc and tab:param; text:drift&#x2F;Janus:e.",
            &targets(),
        );
        assert_eq!(
            html,
            "see <a class=\"itemref\" href=\"#tab_err\">Table\u{a0}12 <span class=\"label\">tab:err</span></a>, \
             <a class=\"itemref\" href=\"#text_uncertainty_mc\">Table\u{a0}B1 <span class=\"label\">text:uncertainty_mc</span></a> \
             and tab:param; <a class=\"itemref\" href=\"#text_drift\"><span class=\"label\">text:drift</span></a>&#x2F;Janus:e."
        );
    }

    #[test]
    fn only_whole_labels_are_links() {
        let t = targets();
        for kept in [
            "tab:errata",
            "xtab:err",
            "a:tab:err",
            "tab:err_x",
            "tab:",
            "text:uncertainty_",
        ] {
            assert_eq!(item_links_html(kept, &t), kept);
        }
        // A key's label is linked as written, without its number.
        assert_eq!(
            rewrite_item_labels("tab:err/Janus", "_", "/", &t, |f| format!(
                "[{}|{}]",
                f.shown, f.in_key
            )),
            "[tab:err|true]/Janus"
        );
        assert_eq!(
            rewrite_item_labels("text:uncertainty\\_mc.", "\\_", "/", &t, |f| format!(
                "[{}={}]",
                f.label, f.shown
            )),
            "[text:uncertainty_mc=text:uncertainty\\_mc]."
        );
    }
}
