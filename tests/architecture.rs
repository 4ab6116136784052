//! The shape of the crate, as `ARCHITECTURE.md` states it. Every file of `src/` is read whole
//! (code after a `#[cfg(test)]` module too); its `crate::`, `super::` and `self::` paths outside
//! comments, `use` groups expanded, are each resolved to the file of the longest module prefix
//! (a `mod.rs` naming its own children is the module tree, not an import). Then:
//!
//! - every import points down the layer chain [`LAYERS`] or stays in its layer, test modules
//!   included;
//! - a section module of `paper/` imports only the shared modules of `paper/` and the sections
//!   before it in the paper ([`PAPER_SECTIONS`]);
//! - the published numbers are imported only by the comparison, the fit's representation of the
//!   orbits and the display layers;
//! - no import cycle between files, and no file over 700 lines of code outside its tests;
//! - the binaries write no file themselves and declare no module;
//! - no typed constant bounds a cause;
//! - `ARCHITECTURE.md` and the crate documentation print the chain of [`LAYERS`].

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type ModulePath = Vec<String>;

/// The layers, top first: a module may import its own layer and the layers below it. The
/// binaries (`src/bin/`) sit above them all.
const LAYERS: &[&[&str]] = &[
    &["polars_frames"],
    &["notebook"],
    &["report"],
    &["pipeline", "comparison"],
    &["paper", "inversion"],
    &["rotation"],
    &["ephemeris_io"],
    &["ephemeris"],
    &["naff", "analytic", "elements", "frames"],
    &[
        "params",
        "units",
        "numerics",
        "cache",
        "error_chain",
        "atomic_file",
        "key",
    ],
];

/// The section modules of `paper/` in the paper's order; a section may import the sections
/// before it (what they computed: their summaries), never one after it.
const PAPER_SECTIONS: &[&str] = &[
    "inputs",
    "orbital_motion",
    "rotation",
    "validations",
    "discussion",
    "laplace_plane",
    "cassini_states",
    "monte_carlo",
    "inversion",
];

/// The modules of `paper/` that every section shares (no section imported by them).
const PAPER_SHARED: &[&str] = &[
    "artifact",
    "catalog",
    "published",
    "orbital_representation",
    "term_tables",
    "full_model_run",
];

/// The modules that may import the published numbers (`paper::published`): the comparison,
/// the fit's representation of the orbits (the published series the built-in ephemeris is
/// fitted to), and the layers that display a printed value beside ours.
const PUBLISHED_READERS: &[&str] = &[
    "comparison",
    "paper::published",
    "paper::orbital_representation",
    "report",
    "notebook",
    "polars_frames",
];

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn source_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "bin") {
                source_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file (`src/paper/rotation/mod.rs` → paper::rotation) and whether it is
/// a module root (`mod.rs`, `lib.rs`).
fn module_of(src: &Path, file: &Path) -> (ModulePath, bool) {
    let relative = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: ModulePath = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let is_root = matches!(parts.last().map(String::as_str), Some("mod" | "lib"));
    if is_root {
        parts.pop();
    }
    (parts, is_root)
}

/// The end (exclusive) of the brace-matched block opening at `open` (a `{`), string, raw
/// string and character literals and line comments skipped.
fn block_end(text: &str, open: usize) -> usize {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut k = open;
    while k < b.len() {
        match b[k] {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return k + 1;
                }
            }
            b'/' if b.get(k + 1) == Some(&b'/') => {
                k = text[k..].find('\n').map_or(b.len(), |n| k + n);
            }
            b'r' if matches!(b.get(k + 1), Some(b'"' | b'#')) && !b[k - 1].is_ascii_alphanumeric() => {
                let hashes = b[k + 1..].iter().take_while(|c| **c == b'#').count();
                if b.get(k + 1 + hashes) == Some(&b'"') {
                    let close = format!("\"{}", "#".repeat(hashes));
                    let from = k + 2 + hashes;
                    k = text[from..]
                        .find(&close)
                        .map_or(b.len(), |n| from + n + close.len() - 1);
                }
            }
            b'"' => {
                k += 1;
                while k < b.len() && b[k] != b'"' {
                    k += if b[k] == b'\\' { 2 } else { 1 };
                }
            }
            b'\'' => {
                // A character literal ('{', '\'') or a lifetime ('a).
                if b.get(k + 1) == Some(&b'\\') {
                    k = text[k + 3..].find('\'').map_or(b.len(), |n| k + 3 + n);
                } else if b.get(k + 2) == Some(&b'\'') {
                    k += 2;
                }
            }
            _ => {}
        }
        k += 1;
    }
    b.len()
}

/// `text` split into its code outside `#[cfg(test)]` items and the code of those items (each
/// attribute with the item after it: up to its `;`, or its brace-matched block). The code after
/// a test module is kept in the first part.
fn split_test_items(text: &str) -> (String, String) {
    let (mut code, mut tests) = (String::with_capacity(text.len()), String::new());
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        code.push_str(&rest[..at]);
        let after = &rest[at..];
        let end = match after.find(['{', ';']) {
            Some(open) if after.as_bytes()[open] == b'{' => block_end(after, open),
            Some(semicolon) => semicolon + 1,
            None => after.len(),
        };
        tests.push_str(&after[..end]);
        tests.push('\n');
        rest = &after[end..];
    }
    code.push_str(rest);
    (code, tests)
}

/// `text` without its `#[cfg(test)]` items.
fn without_test_items(text: &str) -> String {
    split_test_items(text).0
}

/// The code lines of `text`: blank lines and comment lines left out.
fn code_lines(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| {
            let t = l.trim_start();
            !t.is_empty() && !t.starts_with("//")
        })
        .collect()
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The paths of one use tree starting at `text` (after `head::`), `{a, b::{c, d}}` groups
/// expanded: each as its list of segments.
fn use_tree(text: &str) -> (Vec<Vec<String>>, usize) {
    let mut prefix: Vec<String> = vec![];
    let mut at = 0;
    let bytes: Vec<char> = text.chars().collect();
    let skip_space = |at: &mut usize| {
        while *at < bytes.len() && bytes[*at].is_whitespace() {
            *at += 1;
        }
    };
    loop {
        skip_space(&mut at);
        if at < bytes.len() && bytes[at] == '{' {
            at += 1;
            let mut paths = vec![];
            loop {
                skip_space(&mut at);
                if at >= bytes.len() || bytes[at] == '}' {
                    at += 1;
                    break;
                }
                let rest: String = bytes[at..].iter().collect();
                let (inner, used) = use_tree(&rest);
                paths.extend(inner.into_iter().map(|p| [prefix.clone(), p].concat()));
                at += used;
                skip_space(&mut at);
                if at < bytes.len() && bytes[at] == ',' {
                    at += 1;
                }
            }
            return (paths, at);
        }
        let start = at;
        while at < bytes.len() && is_ident(bytes[at]) {
            at += 1;
        }
        if at == start {
            return (vec![prefix], at);
        }
        prefix.push(bytes[start..at].iter().collect());
        if bytes[at..].starts_with(&[':', ':']) {
            at += 2;
        } else {
            return (vec![prefix], at);
        }
    }
}

/// The paths `crate::a::b`, `super::c`, `self::d` of `code`, as (head, segments), use groups
/// expanded.
fn paths_in(code: &str) -> Vec<(&'static str, Vec<String>)> {
    let mut out = vec![];
    for head in ["crate", "super", "self"] {
        let needle = format!("{head}::");
        let mut offset = 0;
        while let Some(found) = code[offset..].find(&needle) {
            let at = offset + found;
            offset = at + needle.len();
            if code[..at]
                .chars()
                .next_back()
                .is_some_and(|c| is_ident(c) || c == ':')
            {
                continue;
            }
            let (paths, _) = use_tree(&code[offset..]);
            out.extend(paths.into_iter().map(|p| (head, p)));
        }
    }
    out
}

/// The files of `src/` by module path, with whether each is a module root.
fn modules() -> BTreeMap<ModulePath, (PathBuf, bool)> {
    let src = src_dir();
    let mut files = vec![];
    source_files(&src, &mut files);
    files
        .iter()
        .map(|f| {
            let (m, root) = module_of(&src, f);
            (m, (f.clone(), root))
        })
        .collect()
}

/// The module files each module imports, from `code` of each file (`with_tests`: the whole
/// file; otherwise without its test items).
fn import_edges(
    modules: &BTreeMap<ModulePath, (PathBuf, bool)>,
    with_tests: bool,
) -> BTreeMap<ModulePath, BTreeSet<ModulePath>> {
    let resolve = |path: &[String]| -> Option<ModulePath> {
        (0..=path.len())
            .rev()
            .map(|k| path[..k].to_vec())
            .find(|prefix| modules.contains_key(prefix))
    };
    let mut edges: BTreeMap<ModulePath, BTreeSet<ModulePath>> = BTreeMap::new();
    for (module, (file, is_root)) in modules {
        let (code, tests) = split_test_items(&std::fs::read_to_string(file).unwrap());
        // Inside a file's test module, `super` is the file's own module.
        let mut parts = vec![(code, module[..module.len().saturating_sub(1)].to_vec())];
        if with_tests {
            parts.push((tests, module.clone()));
        }
        for (text, super_of_code) in parts {
            let code = code_lines(&text).join("\n");
            for (head, segments) in paths_in(&code) {
                let mut target: ModulePath = match head {
                    "crate" => vec![],
                    "super" => super_of_code.clone(),
                    _ => module.clone(),
                };
                let mut segments = segments.as_slice();
                while segments.first().is_some_and(|s| s == "super") {
                    target.pop();
                    segments = &segments[1..];
                }
                target.extend(segments.iter().filter(|s| *s != "self").cloned());
                let Some(found) = resolve(&target) else { continue };
                let is_own_child = *is_root && found.starts_with(module);
                if found != *module && !is_own_child && !found.is_empty() {
                    edges.entry(module.clone()).or_default().insert(found);
                }
            }
        }
    }
    edges
}

fn layer_of(module: &ModulePath) -> usize {
    let top = module.first().map(String::as_str).unwrap_or("");
    LAYERS
        .iter()
        .position(|layer| layer.contains(&top))
        .unwrap_or_else(|| panic!("module `{top}` is in no layer of LAYERS (tests/architecture.rs)"))
}

fn name(module: &ModulePath) -> String {
    module.join("::")
}

#[test]
fn every_import_points_down_the_layers() {
    let modules = modules();
    let mut against = vec![];
    for (from, targets) in import_edges(&modules, true) {
        if from.is_empty() {
            continue;
        }
        for to in targets {
            if layer_of(&to) < layer_of(&from) {
                against.push(format!("{} → {}", name(&from), name(&to)));
            }
        }
    }
    assert!(against.is_empty(), "imports up the layers: {against:?}");
    // Every module sits in a layer, and the check read the crate.
    assert!(modules
        .keys()
        .filter(|m| !m.is_empty())
        .all(|m| layer_of(m) < LAYERS.len()));
    assert!(modules.len() > 50, "only {} files read", modules.len());
}

#[test]
fn a_paper_section_imports_only_shared_modules_and_earlier_sections() {
    let modules = modules();
    let paper_child = |m: &ModulePath| -> Option<String> {
        (m.first().map(String::as_str) == Some("paper")).then(|| m.get(1).cloned().unwrap_or_default())
    };
    for child in modules.keys().filter_map(paper_child).filter(|c| !c.is_empty()) {
        assert!(
            PAPER_SECTIONS.contains(&child.as_str()) || PAPER_SHARED.contains(&child.as_str()),
            "paper::{child} is neither a section nor a shared module (tests/architecture.rs)"
        );
    }
    let rank = |c: &str| PAPER_SECTIONS.iter().position(|s| *s == c);
    let mut against = vec![];
    for (from, targets) in import_edges(&modules, true) {
        let Some(from_child) = paper_child(&from) else {
            continue;
        };
        for to in targets {
            let Some(to_child) = paper_child(&to) else {
                continue;
            };
            if to_child == from_child {
                continue;
            }
            let allowed = match (rank(&from_child), rank(&to_child)) {
                // A section reads the shared modules and the sections before it.
                (Some(f), Some(t)) => t < f,
                (Some(_), None) => true,
                // A shared module imports no section.
                (None, Some(_)) => false,
                (None, None) => true,
            };
            if !allowed {
                against.push(format!("{} → {}", name(&from), name(&to)));
            }
        }
    }
    assert!(
        against.is_empty(),
        "imports inside paper/ against the paper's order (move the shared item to a shared module, or compute it): {against:?}"
    );
}

#[test]
fn the_published_numbers_reach_only_the_comparison_the_fit_representation_and_the_display() {
    let modules = modules();
    let published: ModulePath = vec!["paper".into(), "published".into()];
    let allowed = |m: &ModulePath| {
        let path = name(m);
        PUBLISHED_READERS
            .iter()
            .any(|r| path == *r || path.starts_with(&format!("{r}::")))
    };
    let readers: Vec<String> = import_edges(&modules, false)
        .into_iter()
        .filter(|(from, targets)| targets.contains(&published) && !allowed(from))
        .map(|(from, _)| name(&from))
        .collect();
    assert!(
        readers.is_empty(),
        "modules reading the published numbers: {readers:?}"
    );
}

#[test]
fn no_import_cycle_between_files_and_no_file_over_700_lines_of_code() {
    let modules = modules();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut too_long = vec![];
    for (file, _) in modules.values() {
        let text = without_test_items(&std::fs::read_to_string(file).unwrap());
        let lines = code_lines(&text).len();
        if lines > 700 {
            let relative = file.strip_prefix(root).unwrap().display().to_string();
            too_long.push(format!("{relative} ({lines} lines)"));
        }
    }
    assert!(too_long.is_empty(), "files over 700 lines of code: {too_long:?}");
    let edges = import_edges(&modules, false);
    // A cycle exists when some module reaches itself.
    let mut cycles = vec![];
    for start in modules.keys() {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<ModulePath> = edges.get(start).into_iter().flatten().cloned().collect();
        while let Some(m) = stack.pop() {
            if m == *start {
                cycles.push(name(start));
                break;
            }
            if seen.insert(m.clone()) {
                stack.extend(edges.get(&m).into_iter().flatten().cloned());
            }
        }
    }
    assert!(cycles.is_empty(), "modules on an import cycle: {cycles:?}");
}

/// A binary parses its arguments and calls the library: it writes no file itself (the library
/// writes, atomically) and holds no module of its own.
#[test]
fn binaries_write_no_file_and_declare_no_module() {
    let bin = src_dir().join("bin");
    let mut offenders = vec![];
    let mut read = 0;
    for entry in std::fs::read_dir(&bin).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        read += 1;
        for line in code_lines(&text) {
            let t = line.trim_start();
            let writes = ["std::fs::write", "File::create", "std::fs::rename", "OpenOptions"]
                .iter()
                .any(|w| t.contains(w));
            if writes || t.starts_with("mod ") || t.starts_with("pub mod ") {
                offenders.push(format!("{}: {t}", path.display()));
            }
        }
    }
    assert!(read >= 3, "only {read} binaries read");
    assert!(
        offenders.is_empty(),
        "binaries doing the library's work: {offenders:?}"
    );
}

/// The chain of [`LAYERS`] as `ARCHITECTURE.md` and the crate documentation print it.
fn chain_text() -> String {
    let layers: Vec<String> = LAYERS
        .iter()
        .map(|layer| match layer {
            [one] => one.to_string(),
            many => format!("{{{}}}", many.join(", ")),
        })
        .collect();
    format!("bin → {}", layers.join(" → "))
}

#[test]
fn architecture_md_and_the_crate_docs_print_the_checked_chain() {
    let chain = chain_text();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let architecture = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    assert!(architecture.contains(&chain), "ARCHITECTURE.md lacks `{chain}`");
    let lib = std::fs::read_to_string(root.join("src/lib.rs")).unwrap();
    assert!(lib.contains(&chain), "src/lib.rs lacks `{chain}`");
    for section in PAPER_SECTIONS.iter().chain(PAPER_SHARED) {
        assert!(
            architecture.contains(&format!("`paper::{section}`")),
            "ARCHITECTURE.md does not place `paper::{section}`"
        );
    }
}

#[test]
fn the_reader_skips_test_items_keeps_the_code_after_them_and_expands_use_groups() {
    let text = "use crate::a::b;\n#[cfg(test)]\nmod tests {\n    use crate::z;\n    fn f() { let _ = ('}', \"}\", r#\"}\"#); }\n}\n\
                use super::{c::{d, e}, f};\n#[cfg(test)]\nuse crate::only_in_tests;\nfn g() { crate::h::i(); }\n";
    let (code, tests) = split_test_items(text);
    assert!(
        !code.contains("crate::z") && !code.contains("only_in_tests"),
        "{code}"
    );
    assert!(
        tests.contains("crate::z") && tests.contains("only_in_tests"),
        "{tests}"
    );
    let paths: BTreeSet<String> = paths_in(&code)
        .into_iter()
        .map(|(head, p)| format!("{head}::{}", p.join("::")))
        .collect();
    let expected: BTreeSet<String> = [
        "crate::a::b",
        "super::c::d",
        "super::c::e",
        "super::f",
        "crate::h::i",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    assert_eq!(paths, expected);
}

/// No typed constant bounds a cause: every `.because(x, …)` of the library's code takes a
/// bound computed in the run (a measured ratio, a spread between two computed readings), never
/// an upper-case constant or a numeric literal. The test modules' fixtures are left out.
#[test]
fn no_constant_bounds_a_cause() {
    let mut files = vec![];
    source_files(&src_dir(), &mut files);
    let mut offenders = vec![];
    for file in files {
        let text = without_test_items(&std::fs::read_to_string(&file).unwrap());
        let code = code_lines(&text).join("\n");
        let mut rest = code.as_str();
        while let Some(at) = rest.find(".because(") {
            rest = &rest[at + ".because(".len()..];
            let argument: String = rest
                .trim_start()
                .chars()
                .take_while(|c| *c != ',' && *c != ')')
                .collect();
            let argument = argument.trim();
            let last = argument.rsplit("::").next().unwrap_or(argument);
            let constant = argument.chars().next().is_some_and(|c| c.is_ascii_digit())
                || (!last.is_empty()
                    && last.chars().any(|c| c.is_ascii_uppercase())
                    && last
                        .chars()
                        .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_'));
            if constant {
                offenders.push(format!("{}: .because({argument}, …)", file.display()));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "causes bounded by typed constants: {offenders:?}"
    );
}
