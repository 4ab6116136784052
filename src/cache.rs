//! On-disk cache of pipeline stages (ephemerides, rotation runs, frequency analyses, whole
//! section outputs). This computes nothing of the paper: it stores what a stage computed so a
//! second report run with unchanged inputs can skip the work.
//!
//! - The key of an entry is the SHA-256 of the stage name, the stage's inputs, the physical
//!   parameters and the crate version, all serialised to JSON: change any of them and the old
//!   entry is simply never looked up again.
//! - An entry file carries a header with its key, the payload length and the SHA-256 of the
//!   payload. A read checks all three; an entry that is truncated, edited or otherwise corrupt is
//!   reported as [`Lookup::Corrupt`] and recomputed, never trusted.
//! - Entries are written atomically (temporary file in the same directory, then rename), so a
//!   run killed mid-write leaves either the old entry or none.
//! - A cache that cannot be read or written (the directory is a file, an entry path is a
//!   directory, no permission, disk full) never fails a run: the lookup misses, the store is
//!   skipped, and one warning line for the whole cache goes to stderr.
//! - In fresh mode (`--fresh`) entries that existed before are ignored, but an entry this cache
//!   stored itself (in this run) is served, so a stage another stage depends on computes once.
//! - The default directory is found at run time from the current directory (see
//!   [`Cache::default_directory`]); no path of the build machine is compiled in.

use serde::de::DeserializeOwned;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::collections::HashSet;
use std::ffi::OsString;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// First line of every cache entry file (bump the version when the format changes).
const ENTRY_MAGIC: &str = "janus-epimetheus cache entry v1";

/// First line of a binary entry: the payload is raw little-endian f64 values instead of JSON
/// (for large numeric arrays such as the hourly ephemeris, 876,601 × 12 values, which JSON
/// would make ten times larger and far slower to read). Same header, checks and atomic write.
const BINARY_ENTRY_MAGIC: &str = "janus-epimetheus binary f64le cache entry v1";

/// Errors of the cache. Corrupt entries are not errors (they are recomputed), nor is a cache
/// that cannot be read or written (it degrades to computing, see [`Cache::store`]); what is
/// left is a value that cannot be serialised, a bug of the stage.
#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    /// A stage's inputs or outputs could not be serialised to JSON.
    #[error("cache: cannot serialise {what} of stage `{stage}`: {source}")]
    Serialise {
        stage: String,
        what: &'static str,
        source: serde_json::Error,
    },
}

/// An entry file that failed its checks (it is recomputed, never trusted).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: {problem}", path.display())]
pub struct CorruptEntry {
    /// The entry file.
    pub path: PathBuf,
    /// The check it failed.
    #[source]
    pub problem: EntryProblem,
}

/// The check a cache entry failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EntryProblem {
    /// The header ends before the named line.
    #[error("truncated header (no {0} line)")]
    TruncatedHeader(&'static str),
    /// The named header line is not UTF-8.
    #[error("{0} line is not UTF-8")]
    NotUtf8(&'static str),
    /// The first line is not the magic line of this kind of entry.
    #[error("not a cache entry of this format")]
    OtherFormat,
    /// A header line does not start with its field name.
    #[error("missing `{0}` header")]
    MissingHeader(&'static str),
    /// The entry records another key's digest.
    #[error("entry belongs to another key")]
    OtherKey,
    /// The length header is not a whole number.
    #[error("bad length header")]
    BadLength,
    /// The payload is not as long as the header says.
    #[error("payload is {actual} bytes, header says {header} (truncated or extended)")]
    LengthMismatch { actual: usize, header: usize },
    /// The payload's SHA-256 is not the recorded one.
    #[error("payload checksum mismatch")]
    ChecksumMismatch,
    /// The payload of a binary entry is not a whole number of f64.
    #[error("payload of {0} bytes is not a whole number of f64")]
    NotWholeF64s(usize),
    /// The JSON payload does not decode into the stage's type.
    #[error("payload does not decode: {0}")]
    Payload(#[source] PayloadError),
}

/// The JSON error of a payload that does not decode, shared so that a lookup can be cloned and
/// compared (two are equal when their messages are).
#[derive(Debug, Clone)]
pub struct PayloadError(pub std::sync::Arc<serde_json::Error>);

impl std::fmt::Display for PayloadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for PayloadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(self.0.as_ref())
    }
}

impl PartialEq for PayloadError {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

impl Eq for PayloadError {}

/// Error of [`Cache::get_or_compute`]: the cache failed, or the computation did.
#[derive(Debug, thiserror::Error)]
pub enum CachedComputeError<E> {
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error("{0}")]
    Compute(E),
}

/// Identity of a cache entry: the stage it belongs to and the hash of everything it depends on.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CacheKey {
    /// Stage name (also the prefix of the entry's file name).
    pub stage: String,
    /// Hex SHA-256 of stage name, inputs, parameters and crate version.
    pub digest_hex: String,
}

/// Result of looking an entry up.
#[derive(Debug, Clone, PartialEq)]
pub enum Lookup<T> {
    /// A valid entry.
    Hit(T),
    /// No entry under this key (or the cache is disabled, or `--fresh` was given).
    Miss,
    /// An entry exists but failed its checks; the error says which.
    Corrupt(CorruptEntry),
}

/// How [`Cache::get_or_compute`] obtained its value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    /// Read from a valid entry.
    Hit,
    /// Computed: no entry existed.
    Computed,
    /// Computed because the existing entry was corrupt (the error says why).
    RecomputedCorrupt(CorruptEntry),
}

/// The stage cache: a directory of entry files, or disabled. Clones share their run state
/// (entries stored in this run, the degradation warning).
#[derive(Debug, Clone)]
pub struct Cache {
    directory: Option<PathBuf>,
    ignore_existing_entries: bool,
    run: Arc<RunState>,
}

/// What a cache remembers of the current run.
#[derive(Debug, Default)]
struct RunState {
    /// Entry files written by this cache (served even in fresh mode).
    stored: Mutex<HashSet<PathBuf>>,
    /// Read or write failures so far (the warning is printed on the first only).
    failures: AtomicUsize,
}

/// Lower-case hex of bytes (the one hex encoding of the crate: digests, seeds).
pub fn to_hex(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(out, "{b:02x}");
    }
    out
}

/// Hex SHA-256 of bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    to_hex(&Sha256::digest(bytes))
}

/// The project root above `start`: the nearest ancestor (or `start` itself) holding a
/// `Cargo.toml` whose package is this crate.
pub fn project_root_from(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .find(|dir| {
            std::fs::read_to_string(dir.join("Cargo.toml"))
                .ok()
                .and_then(|text| text.parse::<toml::Table>().ok())
                .and_then(|manifest| {
                    manifest
                        .get("package")?
                        .get("name")?
                        .as_str()
                        .map(|n| n == env!("CARGO_PKG_NAME"))
                })
                .unwrap_or(false)
        })
        .map(Path::to_path_buf)
}

/// [`Cache::default_directory`] from explicit inputs: `.cache/` in the project root above
/// `current_dir`, else `$XDG_CACHE_HOME/janus-epimetheus` (an absolute `xdg_cache_home`), else
/// `$HOME/.cache/janus-epimetheus`, else `.cache/` in `current_dir`.
pub fn default_directory_from(
    current_dir: &Path,
    xdg_cache_home: Option<OsString>,
    home: Option<OsString>,
) -> PathBuf {
    if let Some(root) = project_root_from(current_dir) {
        return root.join(".cache");
    }
    let absolute = |v: Option<OsString>| v.map(PathBuf::from).filter(|p| p.is_absolute());
    if let Some(xdg) = absolute(xdg_cache_home) {
        return xdg.join(env!("CARGO_PKG_NAME"));
    }
    if let Some(home) = absolute(home) {
        return home.join(".cache").join(env!("CARGO_PKG_NAME"));
    }
    current_dir.join(".cache")
}

impl Cache {
    /// The default location, found at run time: `.cache/` in the project root (the nearest
    /// ancestor of the current directory holding this crate's `Cargo.toml`), else the user's
    /// cache directory (`$XDG_CACHE_HOME/janus-epimetheus` or `~/.cache/janus-epimetheus`).
    pub fn default_directory() -> PathBuf {
        let current_dir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
        default_directory_from(
            &current_dir,
            std::env::var_os("XDG_CACHE_HOME"),
            std::env::var_os("HOME"),
        )
    }

    /// A cache in `directory`. With `ignore_existing_entries` (the report's `--fresh`) every
    /// entry present before misses, so everything is recomputed and the entries rewritten;
    /// entries this cache (or a clone) stored since are served.
    pub fn in_directory(directory: impl Into<PathBuf>, ignore_existing_entries: bool) -> Self {
        Cache {
            directory: Some(directory.into()),
            ignore_existing_entries,
            run: Arc::default(),
        }
    }

    /// A cache that stores nothing and always misses.
    pub fn disabled() -> Self {
        Cache {
            directory: None,
            ignore_existing_entries: true,
            run: Arc::default(),
        }
    }

    /// Number of reads and writes that failed so far (each made the cache skip, not fail; only
    /// the first printed a warning).
    pub fn failures(&self) -> usize {
        self.run.failures.load(Ordering::Relaxed)
    }

    /// Records a failed read or write and prints the one warning of this cache on the first.
    fn degrade(&self, action: &str, path: &Path, error: &std::io::Error) {
        if self.run.failures.fetch_add(1, Ordering::Relaxed) == 0 {
            let dir = self.directory.as_deref().unwrap_or(Path::new("")).display();
            eprintln!(
                "warning: cache {dir} unusable (cannot {action} {}: {error}); continuing without it",
                path.display()
            );
        }
    }

    /// Whether a lookup of `path` may read the file: always, except in fresh mode for entries
    /// not stored in this run.
    fn may_read(&self, path: &Path) -> bool {
        !self.ignore_existing_entries || self.run.stored.lock().map(|s| s.contains(path)).unwrap_or(false)
    }

    /// Reads an entry file: `None` when it does not exist or cannot be read (the latter warns).
    fn read_entry(&self, path: &Path) -> Option<Vec<u8>> {
        match std::fs::read(path) {
            Ok(b) => Some(b),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => {
                self.degrade("read", path, &e);
                None
            }
        }
    }

    /// Writes an entry file atomically and remembers it; a failure warns (once) and is skipped.
    fn write_entry(&self, path: PathBuf, bytes: &[u8]) {
        match crate::atomic_file::write_atomically(&path, bytes) {
            Ok(()) => {
                if let Ok(mut stored) = self.run.stored.lock() {
                    stored.insert(path);
                }
            }
            Err(e) => self.degrade("write", &path, &e),
        }
    }

    /// The entry directory, if the cache is enabled.
    pub fn directory(&self) -> Option<&Path> {
        self.directory.as_deref()
    }

    /// Builds the key of a stage from its inputs and the parameters (any serialisable values).
    pub fn key<I: Serialize + ?Sized, P: Serialize + ?Sized>(
        stage: &str,
        inputs: &I,
        parameters: &P,
    ) -> Result<CacheKey, CacheError> {
        let serialise = |what, value: Result<Vec<u8>, serde_json::Error>| {
            value.map_err(|source| CacheError::Serialise {
                stage: stage.to_string(),
                what,
                source,
            })
        };
        let inputs = serialise("inputs", serde_json::to_vec(inputs))?;
        let parameters = serialise("parameters", serde_json::to_vec(parameters))?;
        let mut hasher = Sha256::new();
        // Length-prefix each part so that no two different tuples hash the same byte stream.
        // The source fingerprint (build.rs) stands for the code version: any change of code or
        // data gives new keys, while every binary built from the same sources shares entries.
        for part in [
            stage.as_bytes(),
            &inputs,
            &parameters,
            env!("JE_SOURCE_FINGERPRINT").as_bytes(),
        ] {
            hasher.update((part.len() as u64).to_le_bytes());
            hasher.update(part);
        }
        Ok(CacheKey {
            stage: stage.to_string(),
            digest_hex: to_hex(&hasher.finalize()),
        })
    }

    /// File holding the entry of `key` (stage names are reduced to a safe file-name prefix).
    pub fn entry_path(&self, key: &CacheKey) -> Option<PathBuf> {
        let safe_stage: String = key
            .stage
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        self.directory
            .as_ref()
            .map(|d| d.join(format!("{safe_stage}-{}.entry", &key.digest_hex[..32])))
    }

    /// Looks an entry up and checks it (header, key, length, checksum, JSON shape).
    /// An entry that cannot be read at all (not a file, no permission) is a [`Lookup::Miss`]
    /// and warns once; in fresh mode only entries stored in this run are read.
    pub fn load<T: DeserializeOwned>(&self, key: &CacheKey) -> Lookup<T> {
        let Some(path) = self.entry_path(key) else {
            return Lookup::Miss;
        };
        if !self.may_read(&path) {
            return Lookup::Miss;
        }
        let Some(bytes) = self.read_entry(&path) else {
            return Lookup::Miss;
        };
        let corrupt = |problem| Lookup::Corrupt(CorruptEntry { path, problem });
        match decode_entry(&bytes, key) {
            Ok(payload) => match serde_json::from_slice(payload) {
                Ok(value) => Lookup::Hit(value),
                Err(e) => corrupt(EntryProblem::Payload(PayloadError(std::sync::Arc::new(e)))),
            },
            Err(problem) => corrupt(problem),
        }
    }

    /// Stores `value` under `key` (no-op when the cache is disabled). A cache that cannot be
    /// written is not an error: the entry is skipped and the first failure warns on stderr.
    pub fn store<T: Serialize + ?Sized>(&self, key: &CacheKey, value: &T) -> Result<(), CacheError> {
        let Some(path) = self.entry_path(key) else {
            return Ok(());
        };
        let payload = serde_json::to_vec(value).map_err(|source| CacheError::Serialise {
            stage: key.stage.clone(),
            what: "output",
            source,
        })?;
        let header = format!(
            "{ENTRY_MAGIC}\nkey {}\nlength {}\nsha256 {}\n",
            key.digest_hex,
            payload.len(),
            sha256_hex(&payload)
        );
        let mut bytes = header.into_bytes();
        bytes.extend_from_slice(&payload);
        self.write_entry(path, &bytes);
        Ok(())
    }

    /// Looks a binary entry up (see [`Cache::store_f64s`]) and checks it like a JSON entry
    /// (header, key, length, checksum), plus a payload length that is a whole number of f64.
    pub fn load_f64s(&self, key: &CacheKey) -> Lookup<Vec<f64>> {
        let Some(path) = self.binary_entry_path(key) else {
            return Lookup::Miss;
        };
        if !self.may_read(&path) {
            return Lookup::Miss;
        }
        let Some(bytes) = self.read_entry(&path) else {
            return Lookup::Miss;
        };
        let corrupt = |problem| Lookup::Corrupt(CorruptEntry { path, problem });
        match decode_entry_of_kind(&bytes, key, BINARY_ENTRY_MAGIC) {
            Ok(payload) if payload.len() % 8 == 0 => Lookup::Hit(
                payload
                    .chunks_exact(8)
                    .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                    .collect(),
            ),
            Ok(payload) => corrupt(EntryProblem::NotWholeF64s(payload.len())),
            Err(problem) => corrupt(problem),
        }
    }

    /// Stores `values` under `key` as a binary entry (raw little-endian f64 after the usual
    /// header), atomically; no-op when the cache is disabled, skipped with one warning when it
    /// cannot be written.
    pub fn store_f64s(&self, key: &CacheKey, values: &[f64]) -> Result<(), CacheError> {
        let Some(path) = self.binary_entry_path(key) else {
            return Ok(());
        };
        let mut payload = Vec::with_capacity(8 * values.len());
        for v in values {
            payload.extend_from_slice(&v.to_le_bytes());
        }
        let header = format!(
            "{BINARY_ENTRY_MAGIC}\nkey {}\nlength {}\nsha256 {}\n",
            key.digest_hex,
            payload.len(),
            sha256_hex(&payload)
        );
        let mut bytes = header.into_bytes();
        bytes.extend_from_slice(&payload);
        self.write_entry(path, &bytes);
        Ok(())
    }

    /// File holding the binary entry of `key` (same name as a JSON entry, `.f64` extension).
    pub fn binary_entry_path(&self, key: &CacheKey) -> Option<PathBuf> {
        self.entry_path(key).map(|p| p.with_extension("f64"))
    }

    /// The binary counterpart of [`Cache::get_or_compute`]: cached f64 values of `key`, or
    /// `compute`d, stored and returned (a corrupt entry is recomputed and overwritten).
    pub fn get_or_compute_f64s<E, F>(
        &self,
        key: &CacheKey,
        compute: F,
    ) -> Result<(Vec<f64>, CacheOutcome), CachedComputeError<E>>
    where
        F: FnOnce() -> Result<Vec<f64>, E>,
    {
        let outcome = match self.load_f64s(key) {
            Lookup::Hit(values) => return Ok((values, CacheOutcome::Hit)),
            Lookup::Miss => CacheOutcome::Computed,
            Lookup::Corrupt(reason) => CacheOutcome::RecomputedCorrupt(reason),
        };
        let values = compute().map_err(CachedComputeError::Compute)?;
        self.store_f64s(key, &values)?;
        Ok((values, outcome))
    }

    /// Returns the cached value of `key`, or computes it with `compute`, stores it and returns it.
    pub fn get_or_compute<T, E, F>(
        &self,
        key: &CacheKey,
        compute: F,
    ) -> Result<(T, CacheOutcome), CachedComputeError<E>>
    where
        T: Serialize + DeserializeOwned,
        F: FnOnce() -> Result<T, E>,
    {
        let outcome = match self.load::<T>(key) {
            Lookup::Hit(value) => return Ok((value, CacheOutcome::Hit)),
            Lookup::Miss => CacheOutcome::Computed,
            Lookup::Corrupt(reason) => CacheOutcome::RecomputedCorrupt(reason),
        };
        let value = compute().map_err(CachedComputeError::Compute)?;
        self.store(key, &value)?;
        Ok((value, outcome))
    }
}

/// Checks an entry's header against `key` and its payload against the recorded length and
/// checksum; returns the payload or the check it failed.
fn decode_entry<'a>(bytes: &'a [u8], key: &CacheKey) -> Result<&'a [u8], EntryProblem> {
    decode_entry_of_kind(bytes, key, ENTRY_MAGIC)
}

/// [`decode_entry`] for an entry whose first line must be `magic`.
fn decode_entry_of_kind<'a>(bytes: &'a [u8], key: &CacheKey, magic: &str) -> Result<&'a [u8], EntryProblem> {
    let mut rest = bytes;
    let mut header_line = |name: &'static str| -> Result<String, EntryProblem> {
        let end = rest
            .iter()
            .position(|&b| b == b'\n')
            .ok_or(EntryProblem::TruncatedHeader(name))?;
        let line = std::str::from_utf8(&rest[..end])
            .map_err(|_| EntryProblem::NotUtf8(name))?
            .to_string();
        rest = &rest[end + 1..];
        Ok(line)
    };
    if header_line("magic")? != magic {
        return Err(EntryProblem::OtherFormat);
    }
    let field = |line: String, name: &'static str| -> Result<String, EntryProblem> {
        line.strip_prefix(&format!("{name} "))
            .map(str::to_string)
            .ok_or(EntryProblem::MissingHeader(name))
    };
    let stored_key = field(header_line("key")?, "key")?;
    if stored_key != key.digest_hex {
        return Err(EntryProblem::OtherKey);
    }
    let length: usize = field(header_line("length")?, "length")?
        .parse()
        .map_err(|_| EntryProblem::BadLength)?;
    let checksum = field(header_line("sha256")?, "sha256")?;
    if rest.len() != length {
        return Err(EntryProblem::LengthMismatch {
            actual: rest.len(),
            header: length,
        });
    }
    if sha256_hex(rest) != checksum {
        return Err(EntryProblem::ChecksumMismatch);
    }
    Ok(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_cache(name: &str) -> (Cache, PathBuf) {
        let dir = std::env::temp_dir().join(format!("je-cache-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        (Cache::in_directory(&dir, false), dir)
    }

    #[test]
    fn key_depends_on_every_part() {
        let base = Cache::key("stage", &[1.0, 2.0], &"params").unwrap();
        assert_eq!(base, Cache::key("stage", &[1.0, 2.0], &"params").unwrap());
        assert_ne!(base, Cache::key("stage2", &[1.0, 2.0], &"params").unwrap());
        assert_ne!(base, Cache::key("stage", &[1.0, 2.5], &"params").unwrap());
        assert_ne!(base, Cache::key("stage", &[1.0, 2.0], &"params2").unwrap());
        assert_eq!(base.digest_hex.len(), 64);
    }

    #[test]
    fn stores_and_reads_back_exactly() {
        let (cache, dir) = temp_cache("roundtrip");
        let key = Cache::key("roundtrip", &0u8, &()).unwrap();
        let value = vec![0.1_f64, -3.0e-300, 1.0 / 3.0];
        assert_eq!(cache.load::<Vec<f64>>(&key), Lookup::Miss);
        cache.store(&key, &value).unwrap();
        assert_eq!(cache.load::<Vec<f64>>(&key), Lookup::Hit(value));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn truncated_and_edited_entries_are_detected_and_recomputed() {
        let (cache, dir) = temp_cache("corrupt");
        let key = Cache::key("corrupt", &1u8, &()).unwrap();
        cache.store(&key, &vec![1.0_f64, 2.0, 3.0]).unwrap();
        let path = cache.entry_path(&key).unwrap();
        let full = std::fs::read(&path).unwrap();

        std::fs::write(&path, &full[..full.len() - 3]).unwrap();
        assert!(
            matches!(cache.load::<Vec<f64>>(&key), Lookup::Corrupt(r) if r.to_string().contains("truncated"))
        );

        // Same length, one digit changed: only the checksum can tell.
        let mut edited = full.clone();
        let last_digit = edited.iter().rposition(|b| *b == b'3').unwrap();
        edited[last_digit] = b'4';
        std::fs::write(&path, &edited).unwrap();
        assert!(
            matches!(cache.load::<Vec<f64>>(&key), Lookup::Corrupt(r) if r.to_string().contains("checksum"))
        );

        let mut calls = 0;
        let (value, outcome) = cache
            .get_or_compute(&key, || {
                calls += 1;
                Ok::<_, std::convert::Infallible>(vec![1.0_f64, 2.0, 3.0])
            })
            .unwrap();
        assert_eq!((value, calls), (vec![1.0, 2.0, 3.0], 1));
        assert!(matches!(outcome, CacheOutcome::RecomputedCorrupt(_)));
        // The rewritten entry is valid again and is used without computing.
        let (_, outcome) = cache
            .get_or_compute(&key, || Err::<Vec<f64>, _>("must not run"))
            .unwrap();
        assert_eq!(outcome, CacheOutcome::Hit);
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn binary_entries_round_trip_bit_for_bit_and_corruption_is_recomputed() {
        let (cache, dir) = temp_cache("binary");
        let key = Cache::key("binary", &3u8, &()).unwrap();
        let values = vec![0.1_f64, -0.0, 1.0 / 3.0, f64::MIN_POSITIVE, -1.5e300, 152_043.049];
        assert_eq!(cache.load_f64s(&key), Lookup::Miss);
        cache.store_f64s(&key, &values).unwrap();
        let Lookup::Hit(back) = cache.load_f64s(&key) else {
            panic!("stored entry not found")
        };
        assert!(
            back.iter().zip(&values).all(|(a, b)| a.to_bits() == b.to_bits()) && back.len() == values.len()
        );
        // A JSON lookup of the same key does not read the binary file (different kind).
        assert_eq!(cache.load::<Vec<f64>>(&key), Lookup::Miss);
        let path = cache.binary_entry_path(&key).unwrap();
        let full = std::fs::read(&path).unwrap();
        // Truncated by one byte: length check (and not a whole number of f64).
        std::fs::write(&path, &full[..full.len() - 1]).unwrap();
        assert!(matches!(cache.load_f64s(&key), Lookup::Corrupt(r) if r.to_string().contains("truncated")));
        // One bit flipped in the payload: only the checksum can tell.
        let mut flipped = full.clone();
        let last = flipped.len() - 3;
        flipped[last] ^= 0x10;
        std::fs::write(&path, &flipped).unwrap();
        assert!(matches!(cache.load_f64s(&key), Lookup::Corrupt(r) if r.to_string().contains("checksum")));
        // A JSON entry's magic in a binary file is rejected.
        let mut wrong_kind = full.clone();
        let _ = wrong_kind.splice(0..BINARY_ENTRY_MAGIC.len(), ENTRY_MAGIC.bytes());
        std::fs::write(&path, &wrong_kind).unwrap();
        assert!(
            matches!(cache.load_f64s(&key), Lookup::Corrupt(r) if r.to_string().contains("not a cache entry"))
        );
        let (again, outcome) = cache
            .get_or_compute_f64s(&key, || Ok::<_, std::convert::Infallible>(values.clone()))
            .unwrap();
        assert!(matches!(outcome, CacheOutcome::RecomputedCorrupt(_)));
        assert_eq!(again.len(), values.len());
        let (_, outcome) = cache
            .get_or_compute_f64s(&key, || Err::<Vec<f64>, _>("must not run"))
            .unwrap();
        assert_eq!(outcome, CacheOutcome::Hit);
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn fresh_cache_ignores_valid_entries() {
        let (cache, dir) = temp_cache("fresh");
        let key = Cache::key("fresh", &2u8, &()).unwrap();
        cache.store(&key, &7u32).unwrap();
        let fresh = Cache::in_directory(&dir, true);
        assert_eq!(fresh.load::<u32>(&key), Lookup::Miss);
        assert_eq!(cache.load::<u32>(&key), Lookup::Hit(7));
        let _ = std::fs::remove_dir_all(dir);
    }
}
