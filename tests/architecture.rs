//! The shape of the crate, as the architecture asks it: no import cycle between the files of
//! `src/` (a file's `crate::`, `super::` and `self::` paths outside comments and tests, each
//! resolved to the file of the longest module prefix; a `mod.rs` naming its own children is the
//! module tree, not an import), and no file over 700 lines of code before its tests.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type ModulePath = Vec<String>;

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

/// The code of a file before its tests, without comment lines.
fn code_lines(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| !l.trim_start().starts_with("#[cfg(test)]"))
        .filter(|l| {
            let t = l.trim_start();
            !t.is_empty() && !t.starts_with("//")
        })
        .collect()
}

/// The paths `crate::a::b`, `super::c`, `self::d` of a line, as (head, segments).
fn paths_in(line: &str) -> Vec<(&str, Vec<&str>)> {
    let mut out = vec![];
    for head in ["crate::", "super::", "self::"] {
        let mut rest = line;
        while let Some(at) = rest.find(head) {
            let before = rest[..at].chars().next_back();
            let after = &rest[at + head.len()..];
            rest = after;
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let segments: Vec<&str> = after
                .split("::")
                .map(|s| {
                    s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .next()
                        .unwrap_or("")
                })
                .take_while(|s| !s.is_empty())
                .collect();
            out.push((head.trim_end_matches(':'), segments));
        }
    }
    out
}

#[test]
fn no_import_cycle_between_files_and_no_file_over_700_lines_of_code() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    source_files(&src, &mut files);
    let modules: BTreeMap<ModulePath, (PathBuf, bool)> = files
        .iter()
        .map(|f| {
            let (m, root) = module_of(&src, f);
            (m, (f.clone(), root))
        })
        .collect();
    let resolve = |path: &[String]| -> Option<ModulePath> {
        (0..=path.len())
            .rev()
            .map(|k| path[..k].to_vec())
            .find(|prefix| modules.contains_key(prefix))
    };
    let mut edges: BTreeMap<ModulePath, BTreeSet<ModulePath>> = BTreeMap::new();
    let mut too_long = vec![];
    for (module, (file, is_root)) in &modules {
        let text = std::fs::read_to_string(file).unwrap();
        let code = code_lines(&text);
        if code.len() > 700 {
            too_long.push(format!("{} ({} lines)", file.display(), code.len()));
        }
        let parent: ModulePath = module[..module.len().saturating_sub(1)].to_vec();
        for line in code {
            for (head, segments) in paths_in(line) {
                let mut target: ModulePath = match head {
                    "crate" => vec![],
                    "super" => parent.clone(),
                    _ => module.clone(),
                };
                target.extend(segments.iter().map(|s| s.to_string()));
                let Some(found) = resolve(&target) else { continue };
                let is_own_child = *is_root && found.starts_with(module);
                if found != *module && !is_own_child {
                    edges.entry(module.clone()).or_default().insert(found);
                }
            }
        }
    }
    assert!(too_long.is_empty(), "files over 700 lines of code: {too_long:?}");
    // A cycle exists when some module reaches itself.
    let mut cycles = vec![];
    for start in modules.keys() {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<ModulePath> = edges.get(start).into_iter().flatten().cloned().collect();
        while let Some(m) = stack.pop() {
            if m == *start {
                cycles.push(start.join("::"));
                break;
            }
            if seen.insert(m.clone()) {
                stack.extend(edges.get(&m).into_iter().flatten().cloned());
            }
        }
    }
    assert!(cycles.is_empty(), "modules on an import cycle: {cycles:?}");
    assert!(modules.len() > 50, "only {} files read", modules.len());
}

/// No typed constant bounds a cause: every `.because(x, …)` of the library's code takes a
/// bound computed in the run (a measured ratio, a spread between two computed readings), never
/// an upper-case constant or a numeric literal. The test modules' fixtures are left out.
#[test]
fn no_constant_bounds_a_cause() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    source_files(&src, &mut files);
    let mut offenders = vec![];
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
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
