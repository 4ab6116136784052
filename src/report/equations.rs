//! The equations of the model that the code integrates or evaluates, typeset at the head of the
//! section of the rebuilt paper that first uses them (`templates/equations.toml`: for each, the
//! paper's label and number, our LaTeX and our explanation). `paper.tex` shows them as display
//! math numbered as the paper numbers them (`\tag{19}`); `index.html` shows them as MathML,
//! converted here when the report is built (pulldown-latex), so the page needs neither a script
//! nor the network to show them.
//!
//! The prose of the report (summaries, captions, notes, causes) names an equation by its label,
//! `equ:Htotal`. The filters of this module print every such label as a reference to the
//! typeset equation, "Eq. (19) equ:Htotal": a link in the HTML page, `Eq.~(19)` with the label in
//! the PDF. `results.json` keeps the prose as the sections wrote it.

use super::item_links::{item_links_html, ItemTargets};
use crate::paper::artifact::Section;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::OnceLock;

const EQUATIONS_TEXT: &str = include_str!("../../templates/equations.toml");

/// One equation as `templates/equations.toml` gives it.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Equation {
    /// The paper's LaTeX label, `equ:…`.
    pub label: String,
    /// The paper's number for it: "19", or "A1" in the appendices.
    pub number: String,
    /// The slug of the section that shows it ([`Section::slug`]).
    pub section: String,
    /// The equation in our notation (LaTeX math, amsmath allowed).
    pub latex: String,
    /// What it says and what the code does with it, in our words.
    pub explanation: String,
}

/// What is wrong with `templates/equations.toml`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EquationError {
    /// The file does not parse.
    #[error("templates/equations.toml: {0}")]
    Parse(String),
    /// An entry is invalid: its label and why.
    #[error("templates/equations.toml, entry {label}: {reason}")]
    Invalid { label: String, reason: String },
}

/// One equation as the templates show it.
#[derive(Debug, Clone, Serialize)]
pub struct EquationView {
    pub label: String,
    pub number: String,
    /// The id of the equation on the page, `eq-Htotal`.
    pub anchor: String,
    pub latex: String,
    /// The MathML of `latex` (a `<math display="block">` element).
    pub mathml: String,
    pub explanation: String,
}

/// The equations and their MathML, read and checked once.
struct Catalog {
    equations: Vec<Equation>,
    mathml: Vec<String>,
}

fn catalog() -> Result<&'static Catalog, EquationError> {
    static CATALOG: OnceLock<Result<Catalog, EquationError>> = OnceLock::new();
    CATALOG
        .get_or_init(|| {
            #[derive(Deserialize)]
            #[serde(deny_unknown_fields)]
            struct File {
                equation: Vec<Equation>,
            }
            let file: File =
                toml::from_str(EQUATIONS_TEXT).map_err(|e| EquationError::Parse(e.to_string()))?;
            let mut mathml = vec![];
            for (i, e) in file.equation.iter().enumerate() {
                let invalid = |reason: String| EquationError::Invalid {
                    label: e.label.clone(),
                    reason,
                };
                let name = e.label.strip_prefix("equ:").unwrap_or("");
                if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric()) {
                    return Err(invalid(
                        "the label must be `equ:` followed by letters and digits".into(),
                    ));
                }
                if file.equation[..i].iter().any(|o| o.label == e.label) {
                    return Err(invalid("listed twice".into()));
                }
                if e.number.is_empty() || !e.number.chars().all(|c| c.is_ascii_alphanumeric()) {
                    return Err(invalid(format!(
                        "number `{}` is not a number of the paper",
                        e.number
                    )));
                }
                if !Section::ALL.iter().any(|s| s.slug() == e.section) {
                    return Err(invalid(format!(
                        "section `{}` is not a section of the report",
                        e.section
                    )));
                }
                if e.explanation.trim().is_empty() {
                    return Err(invalid("no explanation".into()));
                }
                mathml.push(to_mathml(&e.latex).map_err(|reason| invalid(format!("latex: {reason}")))?);
            }
            Ok(Catalog {
                equations: file.equation,
                mathml,
            })
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// Every equation of `templates/equations.toml`, in its order.
pub fn equations() -> Result<&'static [Equation], EquationError> {
    Ok(&catalog()?.equations)
}

/// The equations shown in the section of slug `slug`, in display order.
pub fn views_of_section(slug: &str) -> Result<Vec<EquationView>, EquationError> {
    let catalog = catalog()?;
    Ok(catalog
        .equations
        .iter()
        .zip(&catalog.mathml)
        .filter(|(e, _)| e.section == slug)
        .map(|(e, mathml)| EquationView {
            label: e.label.clone(),
            number: e.number.clone(),
            anchor: anchor_of(&e.label),
            latex: e.latex.clone(),
            mathml: mathml.clone(),
            explanation: e.explanation.clone(),
        })
        .collect())
}

/// The page id of an equation: `equ:Htotal` → `eq-Htotal`.
pub fn anchor_of(label: &str) -> String {
    format!("eq-{}", label.trim_start_matches("equ:"))
}

/// `&`, `<`, `>` and `"` as XML entities.
fn escape_xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The MathML (display block) of one LaTeX equation, its source kept as a TeX annotation. Fails
/// on LaTeX the converter does not read, and on output that is not well-formed XML or that marks
/// an error.
pub fn to_mathml(latex: &str) -> Result<String, String> {
    use pulldown_latex::config::{DisplayMode, RenderConfig};
    let storage = pulldown_latex::Storage::new();
    let events = pulldown_latex::Parser::new(latex, &storage)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let annotation = escape_xml(latex);
    let config = RenderConfig {
        display_mode: DisplayMode::Block,
        annotation: Some(&annotation),
        ..RenderConfig::default()
    };
    let mut mathml = String::new();
    pulldown_latex::push_mathml(
        &mut mathml,
        events.into_iter().map(Ok::<_, pulldown_latex::ParserError>),
        config,
    )
    .map_err(|e| e.to_string())?;
    // The converter writes the relations < and > as bare characters, which XML does not allow.
    let mathml = mathml
        .replace("><</mo>", ">&lt;</mo>")
        .replace(">></mo>", ">&gt;</mo>");
    check_well_formed(&mathml)?;
    if mathml.contains("<merror") {
        return Err(format!("the converter marked an error: {mathml}"));
    }
    Ok(mathml)
}

/// Checks that `xml` is one well-formed XML element: every tag closed in order, attributes
/// quoted, `&` only in the five predefined entities or a character reference, no bare `<`.
pub fn check_well_formed(xml: &str) -> Result<(), String> {
    let mut open: Vec<&str> = vec![];
    let mut rest = xml;
    let mut roots = 0;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix('<') {
            let end = after.find('>').ok_or("a tag is not closed by `>`")?;
            let tag = &after[..end];
            rest = &after[end + 1..];
            if let Some(name) = tag.strip_prefix('/') {
                match open.pop() {
                    Some(o) if o == name.trim() => {}
                    other => return Err(format!("`</{name}>` closes `{}`", other.unwrap_or("nothing"))),
                }
                continue;
            }
            let self_closing = tag.ends_with('/');
            let body = tag.trim_end_matches('/');
            let name = body.split_whitespace().next().unwrap_or("");
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':')
            {
                return Err(format!("bad tag name in `<{tag}>`"));
            }
            check_attributes(&body[name.len()..]).map_err(|e| format!("`<{tag}>`: {e}"))?;
            if open.is_empty() {
                roots += 1;
            }
            if !self_closing {
                open.push(name);
            }
        } else {
            let end = rest.find('<').unwrap_or(rest.len());
            if open.is_empty() && !rest[..end].trim().is_empty() {
                return Err("text outside the root element".into());
            }
            check_entities(&rest[..end])?;
            rest = &rest[end..];
        }
    }
    match (open.last(), roots) {
        (Some(o), _) => Err(format!("`<{o}>` is never closed")),
        (None, 1) => Ok(()),
        (None, n) => Err(format!("{n} root elements, expected 1")),
    }
}

/// The attributes of a tag: `name="value"` pairs separated by spaces.
fn check_attributes(mut text: &str) -> Result<(), String> {
    loop {
        text = text.trim_start();
        if text.is_empty() {
            return Ok(());
        }
        let eq = text.find('=').ok_or("an attribute without a value")?;
        let name = text[..eq].trim();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':')
        {
            return Err(format!("bad attribute name `{name}`"));
        }
        let value = text[eq + 1..].trim_start();
        let quote = value.chars().next().filter(|q| *q == '"' || *q == '\'');
        let quote = quote.ok_or(format!("attribute `{name}` is not quoted"))?;
        let close = value[1..]
            .find(quote)
            .ok_or(format!("attribute `{name}` is not closed"))?;
        let inner = &value[1..1 + close];
        if inner.contains('<') {
            return Err(format!("`<` inside attribute `{name}`"));
        }
        check_entities(inner)?;
        text = &value[close + 2..];
    }
}

/// Every `&` of `text` starts an entity the XML parser knows.
fn check_entities(text: &str) -> Result<(), String> {
    for (i, _) in text.match_indices('&') {
        let entity = text[i + 1..].split(';').next().unwrap_or("");
        let known = matches!(entity, "amp" | "lt" | "gt" | "quot" | "apos")
            || entity
                .strip_prefix("#x")
                .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
            || entity
                .strip_prefix('#')
                .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
        if !known || !text[i + 1..].contains(';') {
            return Err(format!("`&{entity}` is not an XML entity"));
        }
    }
    Ok(())
}

/// Rewrites every label `equ:name` of a typeset equation in `text` with `reference` (which gets
/// the label and the equation); other text, and labels of equations not typeset, are kept.
fn rewrite_references(text: &str, reference: impl Fn(&str, &Equation) -> String) -> String {
    let Ok(catalog) = catalog() else {
        return text.to_string();
    };
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("equ:") {
        let starts_word = !rest[..at]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric());
        let name_len = rest[at + 4..]
            .find(|c: char| !c.is_ascii_alphanumeric())
            .unwrap_or(rest.len() - at - 4);
        let label = &rest[at..at + 4 + name_len];
        out.push_str(&rest[..at]);
        match catalog.equations.iter().find(|e| e.label == label) {
            Some(e) if starts_word && name_len > 0 => out.push_str(&reference(label, e)),
            _ => out.push_str(label),
        }
        rest = &rest[at + label.len()..];
    }
    out.push_str(rest);
    out
}

/// Plain text with each equation label as "Eq. (19) equ:Htotal".
pub fn references_text(text: &str) -> String {
    rewrite_references(text, |label, e| format!("Eq. ({}) {label}", e.number))
}

/// HTML of plain text: escaped, the subscript of a one-letter symbol (`T_u`, `ξ_q`) set as one
/// (the rule of the LaTeX filter), each equation label a link to the typeset equation followed
/// by the label, and each label of a table, figure or passage of `targets` (the items the page
/// shows) a link to its heading ([`super::item_links::item_links_html`]). "Eq." and its number
/// are joined by a narrow no-break space, which justified text does not stretch.
pub fn references_html(text: &str, targets: &ItemTargets) -> String {
    let equations = rewrite_references(&subscripts_html(&tera::escape_html(text)), |label, e| {
        format!(
            "<a class=\"eqref\" href=\"#{}\">Eq.\u{202f}({})</a> <span class=\"label\">{label}</span>",
            anchor_of(label),
            e.number
        )
    });
    item_links_html(&equations, targets)
}

/// `T_u` → `T<sub>u</sub>` where the base is one letter standing alone and the subscript (at most
/// 4 letters or digits) ends the word; underscores inside words (`value_at_J2000`) are kept.
fn subscripts_html(escaped: &str) -> String {
    let chars: Vec<char> = escaped.chars().collect();
    let mut out = String::with_capacity(escaped.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let one_letter =
            i >= 1 && chars[i - 1].is_alphabetic() && !(i >= 2 && chars[i - 2].is_alphanumeric());
        if c == '_' && one_letter {
            let run = chars[i + 1..].iter().take_while(|d| d.is_alphanumeric()).count();
            let ends_word = chars
                .get(i + 1 + run)
                .is_none_or(|d| !d.is_alphanumeric() && *d != '_');
            if (1..=4).contains(&run) && ends_word {
                let sub: String = chars[i + 1..i + 1 + run].iter().collect();
                out.push_str(&format!("<sub>{sub}</sub>"));
                i += 1 + run;
                continue;
            }
        }
        out.push(c);
        i += 1;
    }
    out
}

/// LaTeX text (already escaped) with each equation label as `Eq.~(19)`, a link to the equation
/// (`\label`ed by its label in `templates/paper.tex.tera`), and the label set by the `\eqlabel`
/// macro of the template.
pub fn references_latex(escaped: &str) -> String {
    rewrite_references(escaped, |label, e| {
        format!("\\hyperref[{label}]{{Eq.~({})}} \\eqlabel{{{label}}}", e.number)
    })
}

/// The string of a filter's input (a number or null as text).
fn filter_input(value: &tera::Value) -> String {
    match value {
        tera::Value::String(s) => s.clone(),
        tera::Value::Null => String::new(),
        other => other.to_string(),
    }
}

/// Tera filter `eqrefs` of the HTML templates: [`references_html`] with the items of `targets`
/// (none for a table shown on its own, as in a notebook); its output is HTML, so the template
/// marks it `| safe`.
pub fn html_filter(
    targets: ItemTargets,
) -> impl Fn(&tera::Value, &HashMap<String, tera::Value>) -> tera::Result<tera::Value> + Sync + Send {
    move |value, _| {
        Ok(tera::Value::String(references_html(
            &filter_input(value),
            &targets,
        )))
    }
}

/// Tera filter `eqrefs_text` for attributes (an image's `alt`): [`references_text`], escaped by
/// the template as usual.
pub fn text_filter(value: &tera::Value, _: &HashMap<String, tera::Value>) -> tera::Result<tera::Value> {
    Ok(tera::Value::String(references_text(&filter_input(value))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_equation_of_the_file_converts() {
        let all = equations().unwrap();
        assert!(all.len() >= 40, "{} equations", all.len());
        let shown: usize = Section::ALL
            .iter()
            .map(|s| views_of_section(s.slug()).unwrap().len())
            .sum();
        assert_eq!(shown, all.len(), "every equation is shown in one section");
        let h = views_of_section("rotation").unwrap();
        let htotal = h.iter().find(|v| v.label == "equ:Htotal").unwrap();
        assert_eq!(
            (htotal.number.as_str(), htotal.anchor.as_str()),
            ("19", "eq-Htotal")
        );
        assert!(htotal.mathml.starts_with("<math") && htotal.mathml.contains("<mfrac>"));
    }

    #[test]
    fn mathml_keeps_the_source_escaped_and_rejects_unknown_commands() {
        let m = to_mathml(r"\begin{pmatrix} a & b \end{pmatrix} < 1").unwrap();
        assert!(
            m.contains("annotation") && m.contains("a &amp; b") && m.contains("&lt; 1"),
            "{m}"
        );
        assert!(to_mathml(r"\frac{1}{").is_err());
        assert!(to_mathml(r"\nosuchcommand x").is_err());
    }

    #[test]
    fn the_well_formedness_check_rejects_broken_xml() {
        assert!(
            check_well_formed("<math display=\"block\"><mi>x</mi><mspace width=\"1em\" /></math>").is_ok()
        );
        for broken in [
            "<math><mi>x</math>",
            "<math><mi>x</mi>",
            "<math display=block></math>",
            "<math><mo>&</mo></math>",
            "<math><mo>&nbsp;</mo></math>",
            "<math></math><math></math>",
            "text<math></math>",
            "<math attr=\"a<b\"></math>",
        ] {
            assert!(check_well_formed(broken).is_err(), "{broken} accepted");
        }
    }

    #[test]
    fn labels_become_references_in_each_output() {
        let text = "the Hamiltonian equ:Htotal (equ:kinrj, equ:nosuch); notequ:Htotal";
        assert_eq!(
            references_text(text),
            "the Hamiltonian Eq. (19) equ:Htotal (Eq. (10) equ:kinrj, equ:nosuch); notequ:Htotal"
        );
        let html = references_html("a < b, equ:Htotal", &ItemTargets::new());
        assert_eq!(
            html,
            "a &lt; b, <a class=\"eqref\" href=\"#eq-Htotal\">Eq.\u{202f}(19)</a> <span class=\"label\">equ:Htotal</span>"
        );
        assert_eq!(
            references_html(
                "T_u = 2π/ω_u, ξ_q; value_at_J2000, T_uvwxy, x_",
                &ItemTargets::new()
            ),
            "T<sub>u</sub> = 2π&#x2F;ω<sub>u</sub>, ξ<sub>q</sub>; value_at_J2000, T_uvwxy, x_"
        );
        assert_eq!(
            references_latex("see equ:izero."),
            "see \\hyperref[equ:izero]{Eq.~(A8)} \\eqlabel{equ:izero}."
        );
    }
}
