//! The equations typeset in the report (`templates/equations.toml`, shown by
//! `janus_epimetheus::report::equations`):
//!
//! - each label is one the paper's LaTeX source defines, and each number is the one the paper's
//!   equation counter gives it (recounted here from the source: every `equation` one number, every
//!   row of an `eqnarray` one unless `\nonumber`, a label in an unnumbered row naming the next
//!   number, numbers restarting as A1, B1, … in each section after `\appendix`). Checked when the source sits at `../shared/paper/`, and required in CI
//!   (`JANUS_CI` set);
//! - each explanation is in our words: it shares no run of 7 words with the paper's text;
//! - each equation renders in both outputs: its MathML is well-formed, and a LaTeX document made of
//!   all of them, set as `paper.tex` sets them, compiles with pdflatex (when installed; required
//!   in CI).

use janus_epimetheus::report::equations::{check_well_formed, equations, to_mathml, Equation};
use std::collections::BTreeMap;
use std::process::Command;

mod common;

/// The paper's source, or `None` (outside CI) when it is not beside the crate.
fn paper_source() -> Option<String> {
    let path = common::paper_source_path();
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(text),
        Err(e) if std::env::var_os("JANUS_CI").is_some() => {
            panic!("{}: {e} (the paper's source is required in CI)", path.display())
        }
        Err(_) => {
            println!("skipped: {} not found", path.display());
            None
        }
    }
}

/// The source without its comments (a `%` not escaped, to the end of the line).
fn without_comments(source: &str) -> String {
    source
        .lines()
        .map(|line| {
            let mut previous = ' ';
            for (i, c) in line.char_indices() {
                if c == '%' && previous != '\\' {
                    return &line[..i];
                }
                previous = c;
            }
            line
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The number the paper's counter gives to each label of an equation: `equation` environments
/// count one, each row of an `eqnarray` one unless it says `\nonumber`, `displaymath` and the
/// starred forms none; after `\appendix` each `\section` restarts the count with the next letter.
fn equation_numbers(source: &str) -> BTreeMap<String, String> {
    let text = without_comments(source);
    let mut numbers = BTreeMap::new();
    let (mut counter, mut appendix, mut letter) = (0usize, false, None::<char>);
    let mut rest = text.as_str();
    let label_in = |chunk: &str| {
        chunk
            .split("\\label{")
            .nth(1)
            .and_then(|r| r.split('}').next())
            .map(str::to_string)
    };
    loop {
        let next = [
            "\\appendix",
            "\\section{",
            "\\begin{equation}",
            "\\begin{eqnarray}",
        ]
        .iter()
        .filter_map(|k| rest.find(k).map(|i| (i, *k)))
        .min();
        let Some((at, keyword)) = next else { break };
        rest = &rest[at + keyword.len()..];
        let number = |counter: &mut usize, letter: Option<char>| {
            *counter += 1;
            format!("{}{}", letter.map(String::from).unwrap_or_default(), counter)
        };
        match keyword {
            "\\appendix" => appendix = true,
            "\\section{" => {
                if appendix {
                    letter = Some(letter.map_or('A', |l| (l as u8 + 1) as char));
                    counter = 0;
                }
            }
            "\\begin{equation}" => {
                let end = rest.find("\\end{equation}").expect("equation closed");
                let n = number(&mut counter, letter);
                if let Some(label) = label_in(&rest[..end]) {
                    numbers.insert(label, n);
                }
                rest = &rest[end..];
            }
            _ => {
                let end = rest.find("\\end{eqnarray}").expect("eqnarray closed");
                // A label in a row without a number names the next number shown.
                let mut pending = vec![];
                for row in rest[..end].split("\\\\") {
                    pending.extend(label_in(row));
                    if row.contains("\\nonumber") || row.trim().is_empty() {
                        continue;
                    }
                    let n = number(&mut counter, letter);
                    for label in pending.drain(..) {
                        numbers.insert(label, n.clone());
                    }
                }
                rest = &rest[end..];
            }
        }
    }
    numbers
}

#[test]
fn the_counter_numbers_environments_rows_and_appendices() {
    let source = r"\begin{equation} a \label{equ:a} \end{equation}
% \begin{equation} commented out \end{equation}
\begin{eqnarray} \label{equ:b} b & = & 1 \nonumber \\ c & = & 2 \label{equ:c} \\ d & = & 3 \end{eqnarray}
\begin{displaymath} e \end{displaymath}
\begin{equation} f \label{equ:f} \end{equation}
\appendix \section{One} \begin{equation} g \label{equ:g} \end{equation}
\section{Two} \begin{equation} h \end{equation} \begin{equation} i \label{equ:i} \end{equation}";
    let numbers = equation_numbers(source);
    let expected: BTreeMap<String, String> = [
        ("equ:a", "1"),
        ("equ:b", "2"),
        ("equ:c", "2"),
        ("equ:f", "4"),
        ("equ:g", "A1"),
        ("equ:i", "B2"),
    ]
    .into_iter()
    .map(|(l, n)| (l.to_string(), n.to_string()))
    .collect();
    assert_eq!(numbers, expected);
}

#[test]
fn each_label_and_number_is_the_papers() {
    let Some(source) = paper_source() else { return };
    let numbers = equation_numbers(&source);
    assert!(numbers.len() > 50, "{} numbered labels found", numbers.len());
    let mut problems = vec![];
    for Equation { label, number, .. } in equations().unwrap() {
        match numbers.get(label) {
            None => problems.push(format!("{label}: not a numbered label of the paper")),
            Some(n) if n != number => {
                problems.push(format!("{label}: the paper numbers it ({n}), not ({number})"))
            }
            Some(_) => {}
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

/// The words of a text, lower case, letters and digits only.
fn words(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect()
}

const SHARED_RUN: usize = 7;

#[test]
fn the_explanations_do_not_repeat_the_papers_sentences() {
    let Some(source) = paper_source() else { return };
    let paper = format!(" {} ", words(&source).join(" "));
    // The check finds a sentence of the paper (the words of its NAFF paragraph).
    let quoted = words("The frequency analysis algorithm we used is based on Laskar's original idea");
    assert!(quoted
        .windows(SHARED_RUN)
        .all(|run| paper.contains(&format!(" {} ", run.join(" ")))));
    let mut problems = vec![];
    for e in equations().unwrap() {
        let own = words(&e.explanation);
        for run in own.windows(SHARED_RUN) {
            let phrase = format!(" {} ", run.join(" "));
            if paper.contains(&phrase) {
                problems.push(format!("{}: `{}` is the paper's", e.label, phrase.trim()));
            }
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn every_equation_converts_to_well_formed_mathml() {
    for e in equations().unwrap() {
        let mathml = to_mathml(&e.latex).unwrap_or_else(|err| panic!("{}: {err}", e.label));
        check_well_formed(&mathml).unwrap_or_else(|err| panic!("{}: {err}", e.label));
        assert!(
            mathml.starts_with("<math display=\"block\">") && !mathml.contains("merror"),
            "{}: {mathml}",
            e.label
        );
    }
}

#[test]
fn every_equation_compiles_with_pdflatex() {
    let installed = std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("pdflatex").is_file()));
    if !installed {
        assert!(
            std::env::var_os("JANUS_CI").is_none(),
            "pdflatex is required in CI"
        );
        println!("skipped: pdflatex is not installed");
        return;
    }
    // The preamble and the display of templates/paper.tex.tera.
    let mut tex = String::from(
        "\\documentclass[10pt,a4paper]{article}\n\\usepackage[utf8]{inputenc}\n\\usepackage[T1]{fontenc}\n\
         \\usepackage{lmodern}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}\n\\begin{document}\n",
    );
    for e in equations().unwrap() {
        tex.push_str(&format!(
            "\\begin{{equation}}\n{}\n\\tag{{{}}}\n\\end{{equation}}\n",
            e.latex, e.number
        ));
    }
    tex.push_str("\\end{document}\n");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("equations.tex"), &tex).unwrap();
    let run = Command::new("pdflatex")
        .args(["-interaction=nonstopmode", "-halt-on-error", "equations.tex"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "pdflatex failed:\n{log}");
    let overfull: Vec<&str> = log.lines().filter(|l| l.starts_with("Overfull \\hbox")).collect();
    assert!(
        overfull.is_empty(),
        "equations wider than the text: {overfull:#?}"
    );
    assert!(std::fs::read(dir.path().join("equations.pdf"))
        .unwrap()
        .starts_with(b"%PDF"));
}
