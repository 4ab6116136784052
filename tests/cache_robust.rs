//! The stage cache when it cannot be used, in fresh mode, and where it lives: a cache that cannot be read or written degrades to computing with one warning line;
//! `--fresh` serves the entries stored in the same run but no earlier one; the default
//! directory is found from the current directory, and a run of the binary from another folder
//! neither uses the build tree's cache nor calls git.
//!
//! The one-warning check needs stderr of its own: this test binary re-run on the single test
//! [`child_process_uses_an_unwritable_cache`], which does nothing unless `JE_TEST_CHILD_CACHE`
//! names the scenario's directory.

use janus_epimetheus::cache::{default_directory_from, Cache, CacheKey, CacheOutcome, Lookup};
use std::path::{Path, PathBuf};
use std::process::Command;

const CHILD_ENV: &str = "JE_TEST_CHILD_CACHE";

fn key(n: u32) -> CacheKey {
    Cache::key("robust", &n, &"params").unwrap()
}

/// Makes every entry path of keys 0..3 (JSON and binary) a directory: nothing can be written.
fn block_entries(cache: &Cache) {
    for n in 0..3 {
        std::fs::create_dir_all(cache.entry_path(&key(n)).unwrap()).unwrap();
        std::fs::create_dir_all(cache.binary_entry_path(&key(n)).unwrap()).unwrap();
    }
}

/// Stores, loads and computes through `cache`, which can neither be read nor written.
fn exercise_unusable(cache: &Cache) {
    for n in 0..3 {
        cache
            .store(&key(n), &vec![1.0_f64, 2.0])
            .expect("store on an unwritable cache must not fail");
        cache
            .store_f64s(&key(n), &[1.0, 2.0])
            .expect("binary store on an unwritable cache must not fail");
        assert_eq!(cache.load::<Vec<f64>>(&key(n)), Lookup::Miss);
        assert_eq!(cache.load_f64s(&key(n)), Lookup::Miss);
        let mut calls = 0;
        let (value, outcome) = cache
            .get_or_compute(&key(n), || {
                calls += 1;
                Ok::<_, std::convert::Infallible>(n)
            })
            .unwrap();
        assert_eq!((value, calls, outcome), (n, 1, CacheOutcome::Computed));
    }
    assert!(
        cache.failures() >= 6,
        "failures not counted: {}",
        cache.failures()
    );
}

#[test]
fn child_process_uses_an_unwritable_cache() {
    let Some(dir) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let dir = PathBuf::from(dir);
    let entries_are_dirs = Cache::in_directory(dir.join("cache"), false);
    block_entries(&entries_are_dirs);
    exercise_unusable(&entries_are_dirs.clone());
    let cache_is_a_file = dir.join("a-file");
    std::fs::write(&cache_is_a_file, "not a directory").unwrap();
    exercise_unusable(&Cache::in_directory(&cache_is_a_file, false));
}

/// Runs the child scenario and returns its stderr's warning lines.
fn warnings_of_child(dir: &Path) -> Vec<String> {
    let output = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "child_process_uses_an_unwritable_cache",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        output.status.success(),
        "child failed:\n{}\n{stderr}",
        String::from_utf8_lossy(&output.stdout)
    );
    stderr
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .map(str::to_string)
        .collect()
}

#[test]
fn an_unwritable_cache_degrades_to_computing_with_one_warning_per_cache() {
    let temp = tempfile::tempdir().unwrap();
    let warnings = warnings_of_child(temp.path());
    // Two caches (entry paths that are directories; a cache path that is a file): one line each.
    assert_eq!(warnings.len(), 2, "{warnings:#?}");
    assert!(
        warnings[0].contains(&temp.path().join("cache").display().to_string()),
        "{}",
        warnings[0]
    );
    assert!(
        warnings[1].contains("a-file") && warnings[1].contains("continuing without it"),
        "{}",
        warnings[1]
    );
}

#[test]
fn an_entry_that_cannot_be_read_is_a_miss_not_an_error() {
    let temp = tempfile::tempdir().unwrap();
    let cache = Cache::in_directory(temp.path(), false);
    block_entries(&cache);
    assert_eq!(cache.load::<u32>(&key(0)), Lookup::Miss);
    assert_eq!(cache.load_f64s(&key(1)), Lookup::Miss);
    assert_eq!(cache.failures(), 2);
}

#[test]
fn a_fresh_cache_serves_what_it_stored_in_this_run_but_no_earlier_entry() {
    let temp = tempfile::tempdir().unwrap();
    let earlier = Cache::in_directory(temp.path(), false);
    earlier.store(&key(0), &10u32).unwrap();
    earlier.store_f64s(&key(0), &[10.0]).unwrap();

    let fresh = Cache::in_directory(temp.path(), true);
    assert_eq!(
        fresh.load::<u32>(&key(0)),
        Lookup::Miss,
        "an entry of an earlier run was served"
    );
    assert_eq!(fresh.load_f64s(&key(0)), Lookup::Miss);
    // A stage computed in this run (overwriting the old entry) is computed once: later
    // lookups, also through clones handed to other stages, read it.
    let mut calls = 0;
    for _ in 0..3 {
        let (value, _) = fresh
            .clone()
            .get_or_compute(&key(0), || {
                calls += 1;
                Ok::<_, std::convert::Infallible>(20u32)
            })
            .unwrap();
        assert_eq!(value, 20);
    }
    assert_eq!(calls, 1, "fresh mode recomputed a stage stored in the same run");
    fresh.store_f64s(&key(1), &[30.0]).unwrap();
    assert_eq!(fresh.load_f64s(&key(1)), Lookup::Hit(vec![30.0]));
    assert_eq!(
        earlier.load::<u32>(&key(0)),
        Lookup::Hit(20),
        "the fresh value replaced the old entry"
    );
}

#[test]
fn the_default_directory_is_found_from_the_current_directory() {
    let temp = tempfile::tempdir().unwrap();
    let project = temp.path().join("checkout");
    let deep = project.join("notebooks/sub");
    std::fs::create_dir_all(&deep).unwrap();
    std::fs::write(
        project.join("Cargo.toml"),
        "[package]\nname = \"janus-epimetheus\"\nversion = \"9.9.9\"\n",
    )
    .unwrap();
    // A nested crate of another name is passed over.
    std::fs::write(
        project.join("notebooks/Cargo.toml"),
        "[package]\nname = \"something-else\"\n",
    )
    .unwrap();
    let xdg = Some(temp.path().join("xdg").into_os_string());
    let home = Some(temp.path().join("home").into_os_string());
    assert_eq!(
        default_directory_from(&deep, xdg.clone(), home.clone()),
        project.join(".cache")
    );
    assert_eq!(
        default_directory_from(&project, None, None),
        project.join(".cache")
    );

    let elsewhere = temp.path().join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    assert_eq!(
        default_directory_from(&elsewhere, xdg.clone(), home.clone()),
        temp.path().join("xdg/janus-epimetheus")
    );
    // A relative XDG_CACHE_HOME is ignored, as the XDG specification says.
    assert_eq!(
        default_directory_from(&elsewhere, Some("rel".into()), home),
        temp.path().join("home/.cache/janus-epimetheus")
    );
    assert_ne!(
        default_directory_from(&elsewhere, xdg, None),
        Path::new(env!("CARGO_MANIFEST_DIR")).join(".cache"),
        "the build tree's cache is compiled in"
    );
}

#[test]
fn the_binary_run_from_another_folder_uses_the_user_cache_and_no_git() {
    let temp = tempfile::tempdir().unwrap();
    let (cwd, xdg, out) = (
        temp.path().join("cwd"),
        temp.path().join("xdg"),
        temp.path().join("out"),
    );
    std::fs::create_dir_all(&cwd).unwrap();
    let published = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
    let output = Command::new(env!("CARGO_BIN_EXE_report"))
        .args([
            "--no-pdf",
            "--only",
            "appendix",
            "--ephemeris",
            "horizons:/nonexistent/vectors.txt",
            "--published",
        ])
        .arg(&published)
        .arg("--out")
        .arg(&out)
        .current_dir(&cwd)
        .env("CI", "true")
        .env("XDG_CACHE_HOME", &xdg)
        .env("HOME", temp.path().join("home"))
        .env("PATH", "") // a run-time `git describe` would fail and change the code version
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}\n{stderr}",
        String::from_utf8_lossy(&output.stdout)
    );
    assert!(
        !stderr.contains("no section reads it"),
        "false ephemeris note printed: {stderr}"
    );
    let entries = std::fs::read_dir(xdg.join("janus-epimetheus"))
        .expect("no cache under XDG_CACHE_HOME")
        .count();
    assert!(entries > 0, "the user cache stayed empty");
    assert!(!cwd.join(".cache").exists());
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["code_version"], janus_epimetheus::report::code_version());
}
