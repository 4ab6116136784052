//! The rebuilt paper as its readers see it. The report is rendered into a temporary folder; the
//! HTML page is checked (every table and figure of the paper present by label, every image it
//! shows a file of the report, at most 3 MB, nothing fetched, every equation of
//! `templates/equations.toml` typeset in its section and every label of the prose a reference to
//! a typeset equation, in the page and in `paper.tex`, every link of the page to an element of it
//! and every label of a shown table or figure in its prose a link), then, when `/usr/bin/chromium`
//! exists, opened headless (DOM checked, no script errors, a screenshot); and, when `pdflatex`
//! exists, `paper.tex` is compiled and its log must hold no error and no overfull box wider
//! than 5 pt. Without Chromium or LaTeX those parts say they skipped.

use janus_epimetheus::pipeline::Registry;
use janus_epimetheus::report::equations::{anchor_of, equations};
use janus_epimetheus::report::{display_label, run, PAPER_FIGURES};
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

mod common;

const CHROMIUM: &str = "/usr/bin/chromium";

fn render_report(out: &Path) {
    run(&common::test_run_options(out, None), &Registry::paper()).unwrap();
}

fn paper_labels() -> BTreeSet<String> {
    let published = common::published_set();
    let mut labels: BTreeSet<String> = published
        .iter()
        .map(|p| display_label(&p.key).to_string())
        .collect();
    labels.extend(PAPER_FIGURES.iter().map(|(l, _)| l.to_string()));
    labels
}

/// The `src` of every `<img` tag of a document.
fn image_sources(document: &str) -> Vec<String> {
    document
        .match_indices("<img")
        .filter_map(|(i, _)| {
            let tag = &document[i..i + document[i..].find('>').unwrap_or(0)];
            // Tera's HTML escaping writes `/` as `&#x2F;`, which the browser reads back.
            tag.split("src=\"")
                .nth(1)
                .and_then(|rest| rest.split('"').next())
                .map(|src| src.replace("&#x2F;", "/"))
        })
        .collect()
}

/// The largest page the report may write (figures are files beside it, not inlined).
const MAX_INDEX_BYTES: usize = 3 * 1024 * 1024;

fn check_document(document: &str, what: &str, out: &Path) {
    for label in paper_labels() {
        assert!(
            document.contains(&format!("data-label=\"{label}\"")),
            "{what}: {label} absent"
        );
    }
    let images = image_sources(document);
    assert!(images.len() >= 6, "{what}: {} images", images.len());
    for src in images {
        let file = out.join(&src);
        assert!(
            std::fs::metadata(&file).is_ok_and(|m| m.len() > 1000),
            "{what}: image {src} is not a file of the report"
        );
    }
    // Self-contained: nothing is fetched (no external script, style sheet or image).
    for fetch in ["src=\"http", "<link", "url(http", "@import"] {
        assert!(
            !document.contains(fetch),
            "{what}: the page fetches a resource (`{fetch}`)"
        );
    }
}

/// Phrases by which a note points at something printed beside it: a note that uses one must sit
/// in a block that prints our full table (or the figure's numbers).
const POINTERS: [&str; 9] = [
    "our full table",
    "last column",
    "last row",
    "in brackets",
    "rows below",
    "the row ",
    "see the table",
    "both errors are shown",
    "the figure's numbers",
];

/// The blocks of the page (one per table or figure) and what each prints: its notes, and
/// whether it shows a table of our own rows.
fn blocks(document: &str) -> Vec<(String, Vec<String>, bool)> {
    document
        .split("<section class=\"paper-")
        .skip(1)
        .map(|block| {
            let block = &block[..block.find("</section>").unwrap_or(block.len())];
            let label = block
                .split("data-label=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .unwrap_or("")
                .to_string();
            let notes = block
                .split("<p class=\"note\">")
                .skip(1)
                .map(|n| n[..n.find("</p>").unwrap_or(n.len())].to_string())
                .collect();
            let own = block.contains("class=\"own-table\"") || block.contains("The figure's numbers");
            (label, notes, own)
        })
        .collect()
}

/// Every reference a note makes resolves on the page: a label it names (`tab:…`, `fig:…`) is a
/// table or figure of the page, and a pointer phrase sits beside the table it points at.
fn unresolved_note_references(document: &str) -> Vec<String> {
    let labels: BTreeSet<String> = blocks(document).into_iter().map(|(l, _, _)| l).collect();
    let mut problems = vec![];
    for (label, notes, own) in blocks(document) {
        for note in notes {
            let lower = note.to_lowercase();
            for pointer in POINTERS {
                if lower.contains(pointer) && !own {
                    problems.push(format!(
                        "{label}: note says `{pointer}` but no table of ours is printed beside it"
                    ));
                }
            }
            for prefix in ["tab:", "fig:"] {
                for (i, _) in note.match_indices(prefix) {
                    let name: String = note[i..]
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == ':' || *c == '_')
                        .collect();
                    let name = name.trim_end_matches(':').to_string();
                    if !labels.contains(&name) {
                        problems.push(format!(
                            "{label}: note names `{name}`, which the page does not show"
                        ));
                    }
                }
            }
        }
    }
    problems
}

#[test]
fn the_note_reference_checker_finds_dangling_pointers() {
    let page = "<section class=\"paper-table\" data-label=\"tab:a\"><p class=\"note\">see the last column; compare tab:b.</p></section>\
                <section class=\"paper-table\" data-label=\"tab:c\"><div class=\"own-table\"></div><p class=\"note\">the last column of our full table; tab:a.</p></section>";
    let problems = unresolved_note_references(page);
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(problems[0].contains("tab:a") && problems[0].contains("last column"));
    assert!(problems[1].contains("`tab:b`"));
}

/// What is wrong with the equations of the page: an equation of `templates/equations.toml` not
/// shown in its section, a reference to an equation the page does not show, or a label `equ:…`
/// printed raw (not the label under a typeset equation, nor the one after the link of a reference).
fn equation_problems(document: &str) -> Vec<String> {
    let mut problems = vec![];
    let section_of = |at: usize| {
        document[..at]
            .rfind("<h2 id=\"section-")
            .map(|s| document[s + 16..].split('"').next().unwrap_or("").to_string())
    };
    for e in equations().unwrap() {
        let id = format!("id=\"{}\"", anchor_of(&e.label));
        match document.find(&id) {
            None => problems.push(format!("{}: not on the page", e.label)),
            Some(at) if section_of(at).as_deref() != Some(e.section.as_str()) => problems.push(format!(
                "{}: shown in {:?}, not in {}",
                e.label,
                section_of(at),
                e.section
            )),
            Some(_) => {}
        }
    }
    for (i, _) in document.match_indices("href=\"#eq-") {
        let name = document[i + 10..].split('"').next().unwrap_or("");
        if !document.contains(&format!("id=\"eq-{name}\"")) {
            problems.push(format!("a reference to equ:{name}, which the page does not show"));
        }
    }
    for (i, _) in document.match_indices("equ:") {
        let before = &document[..i];
        let inside_tag = before.rfind('<') > before.rfind('>');
        let attribute = before
            .rsplit("=\"")
            .nth(1)
            .and_then(|b| b.rsplit(' ').next())
            .unwrap_or("");
        let allowed = before.ends_with("<span class=\"label\">")
            || (inside_tag && (attribute == "alt" || attribute == "data-label"));
        if !allowed {
            let name: String = document[i..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == ':')
                .collect();
            problems.push(format!(
                "`{name}` printed raw: …{}",
                &before[before.len().saturating_sub(60)..]
            ));
        }
    }
    problems
}

/// The page's links lead somewhere, and the prose names no shown item without linking it: every
/// `href="#x"` has an element `id="x"`, and every label `tab:…`, `fig:…`, `text:…` of an item
/// with a heading on the page (its id is the label's file stem, `tab_err`) printed in the text
/// lies inside an `<a>`, unless it is what the page's structure prints beside the item itself:
/// the label of a heading (`<h3>`) or of a line of the contents (`<li>`), an erratum's key
/// (`<code>`), a ledger block's title (`<summary>`).
fn item_link_problems(document: &str) -> Vec<String> {
    let ids: BTreeSet<&str> = document
        .match_indices(" id=\"")
        .filter_map(|(i, _)| document[i + 5..].split('"').next())
        .collect();
    let mut problems = vec![];
    for (i, _) in document.match_indices("href=\"#") {
        let target = document[i + 7..].split('"').next().unwrap_or("");
        if !ids.contains(target) {
            problems.push(format!(
                "a link to #{target}, which no element of the page has as id"
            ));
        }
    }
    let stem = |label: &str| -> String {
        label
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    // The open elements (name, attributes) at each point of the text.
    let mut open: Vec<(&str, &str)> = vec![];
    let mut rest = document;
    while let Some(lt) = rest.find('<') {
        let text = &rest[..lt];
        let tag_end = rest[lt..].find('>').map_or(rest.len(), |e| lt + e);
        let tag = &rest[lt + 1..tag_end];
        rest = &rest[(tag_end + 1).min(rest.len())..];
        for prefix in ["tab:", "fig:", "text:"] {
            for (at, _) in text.match_indices(prefix) {
                if text[..at].ends_with(|c: char| c.is_alphanumeric() || c == ':') {
                    continue;
                }
                let label: String = text[at..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == ':' || *c == '_')
                    .collect();
                let label = label.trim_end_matches(['_', ':']);
                if !ids.contains(stem(label).as_str()) || open.iter().any(|(name, _)| *name == "a") {
                    continue;
                }
                let top = open.last().copied().unwrap_or_default();
                let parent = open.len().checked_sub(2).map_or("", |p| open[p].0);
                let structural = matches!(top.0, "code" | "summary")
                    || (top == ("span", " class=\"label\"") && matches!(parent, "h3" | "li"));
                if !structural {
                    problems.push(format!(
                        "`{label}` is not linked: …{}",
                        &text[at.saturating_sub(60)..at]
                    ));
                }
            }
        }
        if let Some(name) = tag.strip_prefix('/') {
            if let Some(p) = open.iter().rposition(|(n, _)| *n == name.trim()) {
                open.truncate(p);
            }
        } else if !tag.ends_with('/') && !tag.starts_with('!') {
            let name_end = tag.find(|c: char| c.is_whitespace()).unwrap_or(tag.len());
            let name = &tag[..name_end];
            if !matches!(name, "br" | "img" | "col" | "meta" | "input" | "link" | "hr") {
                open.push((name, &tag[name_end..]));
            }
        }
    }
    problems
}

#[test]
fn the_link_checker_finds_dead_and_missing_links() {
    let page = "<section id=\"tab_a\"><h3>Table 1. A <span class=\"label\">tab:a</span></h3>\
                <p class=\"note\">see <a href=\"#tab_a\">Table 1 <span class=\"label\">tab:a</span></a>, \
                tab:a again, tab:nosuch and <a href=\"#tab_b\">b</a>.</p><code>tab:a/x</code></section>";
    let problems = item_link_problems(page);
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(problems[0].contains("#tab_b"), "{problems:?}");
    assert!(problems[1].starts_with("`tab:a` is not linked"), "{problems:?}");
}

#[test]
fn the_equation_checker_finds_missing_and_raw_labels() {
    let page = "<h2 id=\"section-rotation\">x</h2><div class=\"equation\" id=\"eq-Htotal\" data-label=\"equ:Htotal\">\
                <span class=\"label\">equ:Htotal</span></div><p>see equ:kinrj and <a href=\"#eq-nosuch\">Eq. (1)</a></p>";
    let problems = equation_problems(page);
    assert!(
        problems.iter().any(|p| p.contains("`equ:kinrj` printed raw")),
        "{problems:?}"
    );
    assert!(problems.iter().any(|p| p.contains("equ:nosuch")), "{problems:?}");
    assert!(
        problems
            .iter()
            .any(|p| p.starts_with("equ:naff: not on the page")),
        "{problems:?}"
    );
    assert!(
        !problems.iter().any(|p| p.starts_with("equ:Htotal")),
        "{problems:?}"
    );
}

/// The same for `paper.tex`: each equation set once with its number, and no label outside the
/// `\eqlabel` that sets it and the `\label` and `\hyperref` of its link.
fn latex_equation_problems(tex: &str) -> Vec<String> {
    let mut problems = vec![];
    for e in equations().unwrap() {
        let display = format!(
            "{}\n\\tag{{{}}}\\label{{{}}}\n\\end{{equation}}",
            e.latex, e.number, e.label
        );
        if tex.matches(&display).count() != 1 {
            problems.push(format!("{}: not set once as equation ({})", e.label, e.number));
        }
    }
    for (i, _) in tex.match_indices("equ:") {
        // The label is printed by \eqlabel, or names the link target (\label, \hyperref).
        if !["\\eqlabel{", "\\label{", "\\hyperref["]
            .iter()
            .any(|before| tex[..i].ends_with(before))
        {
            problems.push(format!("raw label at …{}", &tex[i.saturating_sub(50)..i + 12]));
        }
    }
    problems
}

/// Overfull boxes wider than `limit_pt` and errors of a LaTeX log.
fn latex_log_problems(log: &str, limit_pt: f64) -> Vec<String> {
    log.lines()
        .filter(|l| {
            l.starts_with('!')
                || l.strip_prefix("Overfull \\hbox (")
                    .and_then(|r| r.split("pt").next())
                    .and_then(|w| w.parse::<f64>().ok())
                    .is_some_and(|w| w > limit_pt)
        })
        .map(str::to_string)
        .collect()
}

#[test]
fn the_latex_log_parser_finds_errors_and_wide_boxes() {
    let log = "Overfull \\hbox (2.5pt too wide) in paragraph\nOverfull \\hbox (47.4pt too wide) in alignment\n! Undefined control sequence.\nOverfull \\vbox (9pt too high)";
    assert_eq!(latex_log_problems(log, 5.0).len(), 2);
}

fn check_latex(out: &Path, temp: &Path) {
    let has = |p: &str| {
        std::env::var_os("PATH").is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(p).is_file()))
    };
    if !has("pdflatex") {
        println!("skipped the LaTeX part: pdflatex is not installed");
        return;
    }
    let dir = temp.join("latex");
    std::fs::create_dir_all(dir.join("figures")).unwrap();
    std::fs::copy(out.join("paper.tex"), dir.join("paper.tex")).unwrap();
    for entry in std::fs::read_dir(out.join("figures")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.join("figures").join(entry.file_name())).unwrap();
    }
    for _ in 0..2 {
        let run = Command::new("pdflatex")
            .args(["-interaction=nonstopmode", "paper.tex"])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "pdflatex failed:\n{}",
            String::from_utf8_lossy(&run.stdout)
        );
    }
    let log = std::fs::read_to_string(dir.join("paper.log")).unwrap();
    let problems = latex_log_problems(&log, 5.0);
    assert!(problems.is_empty(), "paper.tex: {problems:#?}");
    assert!(std::fs::read(dir.join("paper.pdf")).unwrap().starts_with(b"%PDF"));
    if !has("pdftotext") {
        println!("skipped the page check: pdftotext is not installed");
        return;
    }
    let text = Command::new("pdftotext")
        .args(["-layout", "paper.pdf", "-"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    let sparse = sparse_pages(&text);
    assert!(sparse.is_empty(), "nearly empty pages of paper.pdf: {sparse:?}");
    let repeated = repeated_long_sentences(&text);
    assert!(
        repeated.is_empty(),
        "sentences paper.pdf prints more than once: {repeated:#?}"
    );
}

/// Shortest sentence, in characters, that the rebuilt paper should print only once.
const LONG_SENTENCE_CHARS: usize = 100;

/// The sentences of [`LONG_SENTENCE_CHARS`] or more that `pdftotext` output holds more than once
/// (lines joined, words split at a line end rejoined, sentences cut at a full stop followed by a
/// capital or an opening bracket).
fn repeated_long_sentences(text: &str) -> Vec<String> {
    let joined = text
        .replace("-\n", "")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let mut sentences: Vec<&str> = vec![];
    let mut start = 0;
    for (i, _) in joined.match_indices(". ") {
        let next = joined[i + 2..].chars().next();
        if next.is_some_and(|c| c.is_uppercase() || c == '(') {
            sentences.push(joined[start..=i].trim());
            start = i + 2;
        }
    }
    sentences.push(joined[start..].trim());
    let mut seen = BTreeSet::new();
    let mut repeated = BTreeSet::new();
    for s in sentences
        .into_iter()
        .filter(|s| s.chars().count() >= LONG_SENTENCE_CHARS)
    {
        if !seen.insert(s) {
            repeated.insert(s.to_string());
        }
    }
    repeated.into_iter().collect()
}

#[test]
fn the_sentence_check_finds_a_long_sentence_printed_twice() {
    let long = "This sentence is long enough to count: the reader of the rebuilt paper should meet it only once in the whole document.";
    let text = format!("{long} Short.\n\u{c}Other page. {long}\nEnd of the page.");
    assert_eq!(repeated_long_sentences(&text), vec![long.to_string()]);
    assert!(repeated_long_sentences(&format!("{long} Short.")).is_empty());
}

/// Fewest lines of text a page holds, the last page excepted: a page with less is nearly empty
/// (a figure page holds its caption, notes or numbers too).
const MIN_LINES_PER_PAGE: usize = 8;

/// The pages (1-based) of `pdftotext` output (pages split by form feeds) that hold fewer than
/// [`MIN_LINES_PER_PAGE`] lines of text, the last page excepted.
fn sparse_pages(text: &str) -> Vec<usize> {
    let pages: Vec<&str> = text.trim_end_matches('\u{c}').split('\u{c}').collect();
    pages[..pages.len().saturating_sub(1)]
        .iter()
        .enumerate()
        .filter(|(_, p)| p.lines().filter(|l| !l.trim().is_empty()).count() < MIN_LINES_PER_PAGE)
        .map(|(i, _)| i + 1)
        .collect()
}

#[test]
fn the_page_check_finds_a_nearly_empty_page() {
    let full = "line\n".repeat(30);
    let text = format!("{full}\u{c}two\nlines\n\u{c}{full}\u{c}last\n\u{c}");
    assert_eq!(sparse_pages(&text), vec![2]);
}

#[test]
fn page_and_pdf_show_every_table_and_figure() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    render_report(&out);
    let index = out.join("index.html");
    let page = std::fs::read_to_string(&index).unwrap();
    assert!(
        page.len() <= MAX_INDEX_BYTES,
        "index.html is {} bytes",
        page.len()
    );
    check_document(&page, "index.html", &out);
    let dangling = unresolved_note_references(&page);
    assert!(
        dangling.is_empty(),
        "notes point at nothing:\n{}",
        dangling.join("\n")
    );
    let links = item_link_problems(&page);
    assert!(links.is_empty(), "index.html:\n{}", links.join("\n"));
    let equations_shown = equation_problems(&page);
    assert!(
        equations_shown.is_empty(),
        "index.html:\n{}",
        equations_shown.join("\n")
    );
    let tex = std::fs::read_to_string(out.join("paper.tex")).unwrap();
    let equations_set = latex_equation_problems(&tex);
    assert!(
        equations_set.is_empty(),
        "paper.tex:\n{}",
        equations_set.join("\n")
    );
    check_latex(&out, temp.path());

    if !Path::new(CHROMIUM).exists() {
        println!("skipped the headless-browser part: {CHROMIUM} is not installed");
        return;
    }
    let url = format!("file://{}", index.display());
    let common = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--enable-logging=stderr",
        "--v=0",
    ];
    let profile = temp.path().join("chromium-profile");
    let dom = Command::new(CHROMIUM)
        .args(common)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .unwrap();
    assert!(
        dom.status.success(),
        "chromium --dump-dom failed: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    let document = String::from_utf8_lossy(&dom.stdout);
    check_document(&document, "chromium DOM", &out);
    let console = String::from_utf8_lossy(&dom.stderr);
    assert!(
        !console.contains("Uncaught") && !console.contains("CONSOLE("),
        "console errors:\n{console}"
    );

    let screenshot = |file: &str, window: &str| {
        let path = temp.path().join(file);
        let shot = Command::new(CHROMIUM)
            .args(common)
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(format!("--screenshot={}", path.display()))
            .arg(format!("--window-size={window}"))
            .arg(&url)
            .output()
            .unwrap();
        assert!(
            shot.status.success(),
            "chromium --screenshot at {window} failed: {}",
            String::from_utf8_lossy(&shot.stderr)
        );
        let png = std::fs::read(&path).unwrap();
        assert!(
            png.len() > 10_000 && &png[1..4] == b"PNG",
            "screenshot at {window} of {} bytes",
            png.len()
        );
        println!("screenshot: {} ({} bytes)", path.display(), png.len());
    };
    screenshot("index.png", "1280,2400");
    // And at a phone's width: the page must lay out there too (tables scroll inside their frame).
    screenshot("index-phone.png", "390,1600");
}
