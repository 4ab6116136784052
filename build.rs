//! Build script: a fingerprint of the crate's sources and data (SHA-256 over the sorted paths
//! and contents of `src/`, `data/`, `Cargo.toml` and `Cargo.lock`), exported as `JE_SOURCE_FINGERPRINT`.
//! The stage cache keys include it, so an entry computed by any binary of the same sources
//! (the report, a test, a notebook) is reused, and any change of code or data invalidates it.
//!
//! Also the code version recorded in `results.json`, fixed at build time so that a run never
//! calls git: `git describe --always --dirty=+dirty --abbrev=12` of the crate's checkout,
//! exported as `JE_GIT_DESCRIBE` (the crate version when git or the checkout is absent). The
//! script reruns when HEAD, the branch it points to, the packed refs or the index change (and,
//! as before, on any change under `src/` or `data/`).

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// Output of `git -C root ARGS`, trimmed, when git runs and succeeds with a non-empty answer.
fn git(root: &Path, args: &[&str]) -> Option<String> {
    let output = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    let text = String::from_utf8(output.stdout).ok()?.trim().to_string();
    (!text.is_empty()).then_some(text)
}

/// `git describe` of the checkout at `root` (or the crate version), with the rerun triggers
/// of the git files it depends on (resolved by git, so a linked worktree works too).
fn code_describe(root: &Path) -> String {
    let Some(describe) = git(root, &["describe", "--always", "--dirty=+dirty", "--abbrev=12"]) else {
        return std::env::var("CARGO_PKG_VERSION").unwrap_or_default();
    };
    let mut watched = vec!["HEAD".to_string(), "index".to_string(), "packed-refs".to_string()];
    watched.extend(git(root, &["symbolic-ref", "-q", "HEAD"]));
    for file in watched {
        if let Some(path) = git(
            root,
            &["rev-parse", "--path-format=absolute", "--git-path", &file],
        ) {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    describe
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("Cargo.toml"), root.join("Cargo.lock")];
    for dir in ["src", "data"] {
        collect(&root.join(dir), &mut files);
        println!("cargo:rerun-if-changed={dir}");
    }
    println!("cargo:rerun-if-changed=Cargo.toml");
    println!("cargo:rerun-if-changed=Cargo.lock");
    files.sort();
    let mut hasher = Sha256::new();
    for file in files {
        let relative = file
            .strip_prefix(&root)
            .unwrap_or(&file)
            .to_string_lossy()
            .into_owned();
        let bytes = std::fs::read(&file).unwrap_or_default();
        hasher.update((relative.len() as u64).to_le_bytes());
        hasher.update(relative.as_bytes());
        hasher.update((bytes.len() as u64).to_le_bytes());
        hasher.update(&bytes);
    }
    let digest: String = hasher.finalize().iter().map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=JE_SOURCE_FINGERPRINT={digest}");
    println!("cargo:rustc-env=JE_GIT_DESCRIBE={}", code_describe(&root));
}
