//! Set-ups shared by the integration tests (each test binary includes this module with
//! `mod common;` and uses part of it): the crate's folders, the published set read once per
//! binary, a published or regenerated value in a chosen unit, and the report's options of a
//! test run (built-in ephemeris, no PDF, four uncertainty samples).
#![allow(dead_code)] // each test binary uses a different part

use janus_epimetheus::key::ResultKey;
use janus_epimetheus::paper::artifact::{Artifact, RegeneratedValue};
use janus_epimetheus::paper::published::{load_published_dir, PublishedSet};
use janus_epimetheus::pipeline::EphemerisChoice;
use janus_epimetheus::report::RunOptions;
use janus_epimetheus::units::convert;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The crate's root folder.
pub fn crate_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where the paper's LaTeX source sits, beside the crate (`../shared/paper/`).
pub fn paper_source_path() -> PathBuf {
    crate_root().join("../shared/paper/000_bb4f2f26f9eacd3a.txt")
}

/// The published values of `data/published`, read once per test binary (comparison only).
pub fn published_set() -> &'static PublishedSet {
    static SET: OnceLock<PublishedSet> = OnceLock::new();
    SET.get_or_init(|| load_published_dir(crate_root().join("data/published")).unwrap())
}

/// The result key written as `text` in a test.
pub fn key_of(text: &str) -> ResultKey {
    text.parse().unwrap_or_else(|e| panic!("{e}"))
}

/// The published value of `key` in `unit`.
pub fn published_in(key: &str, unit: &str) -> f64 {
    let p = published_set()
        .get(&key_of(key))
        .unwrap_or_else(|| panic!("{key} not published"));
    convert(p.value, p.unit, unit.parse().unwrap()).unwrap()
}

/// The regenerated value of `key` among the values of `arts`.
pub fn regenerated<'a>(arts: &'a [Artifact], key: &str) -> &'a RegeneratedValue {
    let typed = key_of(key);
    arts.iter()
        .flat_map(|a| a.values.iter())
        .find(|v| v.key == typed)
        .unwrap_or_else(|| panic!("{key} not regenerated"))
}

/// The regenerated value of `key` among the values of `arts`, in `unit`.
pub fn regenerated_in(arts: &[Artifact], key: &str, unit: &str) -> f64 {
    let v = regenerated(arts, key);
    convert(v.value, v.unit, unit.parse().unwrap()).unwrap()
}

/// The report's options of a test run into `out`: the built-in ephemeris, the committed
/// published set and policy, no PDF, no progress bar, four samples of the uncertainty study,
/// the stage cache in `cache` (none when `None`).
pub fn test_run_options(out: &Path, cache: Option<&Path>) -> RunOptions {
    RunOptions {
        out_dir: out.to_path_buf(),
        published_dir: crate_root().join("data/published"),
        policy_file: crate_root().join("data/tolerances.toml"),
        params_file: None,
        cache_dir: cache.map(Path::to_path_buf),
        fresh: false,
        only: None,
        ephemeris: EphemerisChoice::Builtin,
        progress: false,
        build_pdf: false,
        mc_samples: 4,
    }
}
