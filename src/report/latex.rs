//! The `latex` filter of `templates/paper.tex.tera`: plain text (notes, names, numbers) as LaTeX,
//! special characters escaped, the report's Unicode symbols as math, a one-letter symbol's
//! subscript typeset as one, and each equation label a reference to the typeset equation
//! (`super::equations`).

use super::item_links::{rewrite_item_labels, ItemTargets};
use std::collections::HashMap;

/// LaTeX text of a plain string: special characters escaped, the Unicode symbols of the
/// report turned into math, anything else outside Latin-1 replaced by `?`.
pub fn latex_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut chars = text.chars().peekable();
    // The two characters before `c`, to tell a one-letter symbol (`T` of `T_u`) from a word.
    let (mut previous, mut before_previous): (Option<char>, Option<char>) = (None, None);
    while let Some(c) = chars.next() {
        let one_letter_symbol =
            previous.is_some_and(char::is_alphabetic) && !before_previous.is_some_and(char::is_alphanumeric);
        before_previous = previous;
        previous = Some(c);
        // `T_u`, `ω_u`, `C_22`: the subscript of a one-letter symbol is typeset as one.
        if c == '_' && one_letter_symbol {
            if let Some(subscript) = symbol_subscript(&chars) {
                for _ in subscript.chars() {
                    chars.next();
                }
                previous = subscript.chars().last();
                let inner = latex_escape(&subscript);
                out.push_str(&format!("\\textsubscript{{{inner}}}"));
                continue;
            }
        }
        // A base letter followed by a combining dot above (U+0307) is a time derivative, one
        // followed by a combining circumflex (U+0302) a unit vector.
        if let Some(accent) = chars.peek().and_then(|d| match d {
            '\u{307}' => Some("dot"),
            '\u{302}' => Some("hat"),
            _ => None,
        }) {
            chars.next();
            let inner = latex_escape(&c.to_string());
            let inner = inner.trim_start_matches('$').trim_end_matches('$');
            out.push_str(&format!("$\\{accent}{{{inner}}}$"));
            continue;
        }
        // A power written `^-6` or `^11` (a printed ×10^k, a unit km^3) is a superscript.
        if c == '^'
            && chars
                .peek()
                .is_some_and(|d| d.is_ascii_digit() || *d == '-' || *d == '−')
        {
            let exponent = take_exponent(&mut chars);
            out.push_str(&format!("\\textsuperscript{{{exponent}}}"));
            continue;
        }
        match character_latex(c) {
            Some(replacement) => out.push_str(replacement),
            None if c.is_ascii() || ('\u{c0}'..='\u{ff}').contains(&c) => out.push(c),
            None => out.push('?'),
        }
    }
    out
}

/// The subscript that follows the `_` of a one-letter symbol (`u` of `T_u`, `22` of `C_22`):
/// up to four letters or digits that end the word; `None` when the word goes on (`T_uv_w`, a
/// key or a file name keeps its underscores).
fn symbol_subscript(after_underscore: &std::iter::Peekable<std::str::Chars<'_>>) -> Option<String> {
    let mut ahead = after_underscore.clone();
    let mut taken = String::new();
    while let Some(&d) = ahead.peek() {
        if d.is_alphanumeric() && taken.chars().count() < 4 {
            taken.push(d);
            ahead.next();
        } else {
            break;
        }
    }
    let ends_word = !ahead.peek().is_some_and(|d| d.is_alphanumeric() || *d == '_');
    (ends_word && !taken.is_empty()).then_some(taken)
}

/// The exponent after a `^` (digits, after an optional leading minus sign, `−` written `-`),
/// taken from `chars`.
fn take_exponent(chars: &mut std::iter::Peekable<std::str::Chars<'_>>) -> String {
    let mut exponent = String::new();
    while let Some(&d) = chars.peek() {
        if d.is_ascii_digit() || (exponent.is_empty() && (d == '-' || d == '−')) {
            exponent.push(if d == '−' { '-' } else { d });
            chars.next();
        } else {
            break;
        }
    }
    exponent
}

/// The LaTeX of one character that is not written as itself: a special character of LaTeX, a
/// Greek letter or another symbol of the report; `None` for the others.
fn character_latex(c: char) -> Option<&'static str> {
    latex_special(c)
        .or_else(|| greek_letter(c))
        .or_else(|| report_symbol(c))
}

/// LaTeX's special characters, escaped (`<`, `>` and `|` as math).
fn latex_special(c: char) -> Option<&'static str> {
    Some(match c {
        '\\' => "\\textbackslash{}",
        '{' => "\\{",
        '}' => "\\}",
        '$' => "\\$",
        '&' => "\\&",
        '#' => "\\#",
        '^' => "\\^{}",
        '_' => "\\_",
        '%' => "\\%",
        '~' => "\\~{}",
        '<' => "$<$",
        '>' => "$>$",
        '|' => "$|$",
        _ => return None,
    })
}

/// The Greek letters of the report, as math.
fn greek_letter(c: char) -> Option<&'static str> {
    Some(match c {
        'α' => "$\\alpha$",
        'β' => "$\\beta$",
        'γ' => "$\\gamma$",
        'ε' => "$\\epsilon$",
        'ζ' => "$\\zeta$",
        'η' => "$\\eta$",
        'λ' => "$\\lambda$",
        'φ' => "$\\phi$",
        'ϖ' => "$\\varpi$",
        'π' => "$\\pi$",
        'ψ' => "$\\psi$",
        'σ' => "$\\sigma$",
        'ω' => "$\\omega$",
        'Ω' => "$\\Omega$",
        'Γ' => "$\\Gamma$",
        'Δ' => "$\\Delta$",
        'Θ' => "$\\Theta$",
        'Λ' => "$\\Lambda$",
        'Σ' => "$\\Sigma$",
        'Φ' => "$\\Phi$",
        'Ψ' => "$\\Psi$",
        'δ' => "$\\delta$",
        'θ' => "$\\theta$",
        'κ' => "$\\kappa$",
        'μ' => "$\\mu$",
        'ν' => "$\\nu$",
        'ξ' => "$\\xi$",
        'ρ' => "$\\rho$",
        'τ' => "$\\tau$",
        'χ' => "$\\chi$",
        _ => return None,
    })
}

/// The other symbols of the report (operators, primes, dashes, super- and subscript digits),
/// in LaTeX.
fn report_symbol(c: char) -> Option<&'static str> {
    Some(match c {
        // Saturn's symbol (M♄, its mass) as a subscript S: base LaTeX has no planet glyphs.
        '♄' => "$_{\\mathrm{S}}$",
        '·' => "$\\cdot$",
        '√' => "$\\surd$",
        '→' => "$\\to$",
        '∝' => "$\\propto$",
        '∞' => "$\\infty$",
        '≠' => "$\\neq$",
        '′' => "$'$",
        '″' => "$''$",
        '⁴' => "$^4$",
        '−' => "$-$",
        '–' => "--",
        '—' => "---",
        '≈' => "$\\approx$",
        '†' => "$^{\\dagger}$",
        '×' => "$\\times$",
        '±' => "$\\pm$",
        '≤' => "$\\leq$",
        '≥' => "$\\geq$",
        '²' => "$^2$",
        '₁' => "$_1$",
        '₂' => "$_2$",
        '₃' => "$_3$",
        '₀' => "$_0$",
        '⊙' => "$\\odot$",
        '³' => "$^3$",
        '°' => "$^\\circ$",
        '…' => "\\ldots{}",
        '\u{307}' | '\u{302}' => "",
        _ => return None,
    })
}

/// The `latex` filter: [`latex_escape`], then each equation label as `Eq.~(19)` and the label,
/// linked to the equation, and each label of a table or figure in `targets` (the labels the
/// document shows, [`target_name`]) a link to its heading.
pub(super) fn latex_filter(
    targets: ItemTargets,
) -> impl Fn(&tera::Value, &HashMap<String, tera::Value>) -> tera::Result<tera::Value> + Sync + Send {
    move |value, _| {
        let text = match value {
            tera::Value::String(s) => s.clone(),
            tera::Value::Null => String::new(),
            other => other.to_string(),
        };
        Ok(tera::Value::String(item_links_latex(
            &super::equations::references_latex(&latex_escape(&text)),
            &targets,
        )))
    }
}

/// The name of the PDF destination of a table's or figure's heading (`\hypertarget`): its label
/// with `_` as `-`, so that the name needs no escaping.
pub fn target_name(label: &str) -> String {
    format!("item.{}", label.replace('_', "-"))
}

/// The `latex_label` filter: a label where it names the item it stands beside (a heading's or a
/// caption's own label), escaped and not linked.
pub(super) fn label_filter(
    value: &tera::Value,
    _: &HashMap<String, tera::Value>,
) -> tera::Result<tera::Value> {
    Ok(string_through(value, latex_escape))
}

/// The `latex_target` filter: [`target_name`] of a label.
pub(super) fn target_filter(
    value: &tera::Value,
    _: &HashMap<String, tera::Value>,
) -> tera::Result<tera::Value> {
    Ok(string_through(value, target_name))
}

/// A template string value passed through `f` (a value that is not a string as the empty one).
fn string_through(value: &tera::Value, f: impl Fn(&str) -> String) -> tera::Value {
    tera::Value::String(f(value.as_str().unwrap_or_default()))
}

/// Escaped LaTeX with each label `tab:…`, `fig:…`, `text:…` of `targets` set as a link to the
/// heading of that table or figure ([`super::item_links::rewrite_item_labels`]): its number, if
/// it has one, and the label in typewriter type as the headings set it ("Table~12 tab:err"); a
/// label that starts a key is linked as written. Other text is kept.
pub fn item_links_latex(escaped: &str, targets: &ItemTargets) -> String {
    rewrite_item_labels(escaped, "\\_", "/", targets, |found| {
        let shown = match (found.in_key, found.target.number.as_str()) {
            (true, _) => found.shown.to_string(),
            (false, "") => format!("\\texttt{{{}}}", found.shown),
            (false, number) => format!("{} \\texttt{{{}}}", number.replace(' ', "~"), found.shown),
        };
        format!("\\hyperlink{{{}}}{{{shown}}}", target_name(found.label))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_of_shown_items_become_links() {
        use super::super::item_links::ItemTarget;
        let targets: ItemTargets = [
            ("tab:observ", "Table 9"),
            ("fig:uncertainty_mc", "Figure B1"),
            ("text:drift", ""),
        ]
        .into_iter()
        .map(|(l, n)| {
            let target = ItemTarget {
                anchor: String::new(),
                number: n.into(),
            };
            (l.to_string(), target)
        })
        .collect();
        assert_eq!(
            item_links_latex(
                &latex_escape("see tab:observ, fig:uncertainty_mc, text:drift and tab:param."),
                &targets
            ),
            "see \\hyperlink{item.tab:observ}{Table~9 \\texttt{tab:observ}}, \\hyperlink{item.fig:uncertainty-mc}{Figure~B1 \\texttt{fig:uncertainty\\_mc}}, \\hyperlink{item.text:drift}{\\texttt{text:drift}} and tab:param."
        );
        // Only whole labels: a longer name, or a label inside a word, is kept as it is.
        assert_eq!(
            item_links_latex("tab:observed xtab:observ", &targets),
            "tab:observed xtab:observ"
        );
        // A key keeps its label as written.
        assert_eq!(
            item_links_latex("tab:observ/Janus:a", &targets),
            "\\hyperlink{item.tab:observ}{tab:observ}/Janus:a"
        );
    }

    #[test]
    fn latex_escape_handles_specials_and_symbols() {
        assert_eq!(
            latex_escape("ab_c & 50% #1 {x} $"),
            "ab\\_c \\& 50\\% \\#1 \\{x\\} \\$"
        );
        // One-letter symbols take their subscript; words keep the underscore (keys, file names).
        assert_eq!(
            latex_escape("T_u = 2π/ω_u, C_22, value_at_J2000, T_uv_w"),
            "T\\textsubscript{u} = 2$\\pi$/$\\omega$\\textsubscript{u}, C\\textsubscript{22}, value\\_at\\_J2000, T\\_uv\\_w"
        );
        assert_eq!(latex_escape("α/Ω̇ = −100"), "$\\alpha$/$\\dot{\\Omega}$ = $-$100");
        assert_eq!(latex_escape("−x̂, i₀, a⊙"), "$-$$\\hat{x}$, i$_0$, a$\\odot$");
        assert_eq!(
            latex_escape("x^2 ~ y\\z < 1"),
            "x\\textsuperscript{2} \\~{} y\\textbackslash{}z $<$ 1"
        );
        assert_eq!(
            latex_escape("1.3×10^-6 km^3 a^b"),
            "1.3$\\times$10\\textsuperscript{-6} km\\textsuperscript{3} a\\^{}b"
        );
        assert_eq!(latex_escape("Noyellés 日"), "Noyellés ?");
        assert_eq!(
            latex_escape("μ = G(M♄ + m), √(1 − θ/θ′)"),
            "$\\mu$ = G(M$_{\\mathrm{S}}$ + m), $\\surd$(1 $-$ $\\theta$/$\\theta$$'$)"
        );
    }
}
