//! The HTML page as a browser sees it: when `/usr/bin/chromium` exists, the report is rendered
//! into a temporary folder, opened headless, and its DOM is checked (every table and figure of
//! the paper present by label, every inline SVG with a non-zero size, no script errors), and a
//! screenshot is taken. Without Chromium the browser part says it skipped; the static checks
//! of the page run either way.

use janus_epimetheus::paper::published::load_published_dir;
use janus_epimetheus::report::{display_label, run, EphemerisChoice, Registry, RunOptions, PAPER_FIGURES};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

const CHROMIUM: &str = "/usr/bin/chromium";

fn render_report(out: &Path) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let options = RunOptions {
        out_dir: out.to_path_buf(),
        published_dir: root.join("data/published"),
        policy_file: root.join("data/tolerances.toml"),
        params_file: None,
        cache_dir: None,
        fresh: false,
        only: None,
        ephemeris: EphemerisChoice::Builtin,
        progress: false,
        build_pdf: false,
    };
    run(&options, &Registry::paper()).unwrap();
}

fn paper_labels() -> BTreeSet<String> {
    let published = load_published_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published")).unwrap();
    let mut labels: BTreeSet<String> = published.iter().map(|p| display_label(&p.key).to_string()).collect();
    labels.extend(PAPER_FIGURES.iter().map(|(l, _)| l.to_string()));
    labels
}

/// `width` and `height` attributes of every `<svg` tag of a document.
fn svg_sizes(document: &str) -> Vec<(f64, f64)> {
    let attribute = |tag: &str, name: &str| -> f64 {
        let needle = format!(" {name}=\"");
        tag.find(&needle)
            .and_then(|i| tag[i + needle.len()..].split('"').next())
            .and_then(|v| v.trim_end_matches("px").parse().ok())
            .unwrap_or(0.0)
    };
    document
        .match_indices("<svg")
        .map(|(i, _)| {
            let tag = &document[i..i + document[i..].find('>').unwrap_or(0)];
            (attribute(tag, "width"), attribute(tag, "height"))
        })
        .collect()
}

fn check_document(document: &str, what: &str) {
    for label in paper_labels() {
        assert!(document.contains(&format!("data-label=\"{label}\"")), "{what}: {label} absent");
    }
    let sizes = svg_sizes(document);
    assert!(!sizes.is_empty(), "{what}: no inline SVG");
    for (w, h) in sizes {
        assert!(w > 0.0 && h > 0.0, "{what}: an SVG has size {w}×{h}");
    }
    // Self-contained: nothing is fetched (no external script, style sheet or image).
    for fetch in ["src=\"http", "<link", "url(http", "@import"] {
        assert!(!document.contains(fetch), "{what}: the page fetches a resource (`{fetch}`)");
    }
}

#[test]
fn page_shows_every_table_and_figure_with_sized_svgs() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("report");
    render_report(&out);
    let index = out.join("index.html");
    check_document(&std::fs::read_to_string(&index).unwrap(), "index.html");

    if !Path::new(CHROMIUM).exists() {
        println!("skipped the headless-browser part: {CHROMIUM} is not installed");
        return;
    }
    let url = format!("file://{}", index.display());
    let common = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--enable-logging=stderr", "--v=0"];
    let profile = temp.path().join("chromium-profile");
    let dom = Command::new(CHROMIUM)
        .args(common)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .unwrap();
    assert!(dom.status.success(), "chromium --dump-dom failed: {}", String::from_utf8_lossy(&dom.stderr));
    let document = String::from_utf8_lossy(&dom.stdout);
    check_document(&document, "chromium DOM");
    let console = String::from_utf8_lossy(&dom.stderr);
    assert!(!console.contains("Uncaught") && !console.contains("CONSOLE("), "console errors:\n{console}");

    let screenshot = temp.path().join("index.png");
    let shot = Command::new(CHROMIUM)
        .args(common)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", screenshot.display()))
        .arg("--window-size=1280,2400")
        .arg(&url)
        .output()
        .unwrap();
    assert!(shot.status.success(), "chromium --screenshot failed: {}", String::from_utf8_lossy(&shot.stderr));
    let png = std::fs::read(&screenshot).unwrap();
    assert!(png.len() > 10_000 && &png[1..4] == b"PNG", "screenshot of {} bytes", png.len());
    println!("screenshot: {} ({} bytes)", screenshot.display(), png.len());
}
