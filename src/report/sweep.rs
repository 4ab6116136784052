//! The full-model uncertainty study ([`crate::paper::monte_carlo`]) at scale: a sweep of
//! one body split into shards (sample k belongs to shard k mod n), each shard one JSON-lines
//! file of [`SampleRecord`]s, so that a cluster scheduler (a Slurm job array, GNU parallel)
//! runs the shards and [`merge`] joins them.
//!
//! * Inside one process the samples run in parallel over the cores (rayon) with a progress bar
//!   (samples done, failures, ETA).
//! * A record is appended to its shard file as one `write` of one line as soon as it is done; a
//!   killed shard leaves at most a truncated last line. Rerunning the shard keeps the complete
//!   lines (the file is first rewritten atomically without the truncated tail), skips their
//!   samples and computes the rest; at the end the file is rewritten atomically in index order.
//! * Every shard writes (or checks) `<Body>-sweep.json`, the sweep's definition (N, master seed,
//!   sampling, plan): a shard of another sweep in the same folder is refused.
//! * [`merge`] checks that every index 0..N is present exactly once (naming the missing and the
//!   duplicated ones) and writes `<Body>-statistics.json` atomically.
//!
//! Each sample depends only on (master seed, body, index), so the merged statistics are bit for
//! bit those of a single-shard run of the same N.

use crate::paper::monte_carlo::{
    quantity_statistics, run_sample, SampleRecord, Sampling, StudyPlan, StudyStatistics,
};
use crate::params::Body;
use crate::pipeline::samples::{compute_samples, sweep_bar};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Errors of a sweep, each naming its file.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: {source}")]
    Io { file: PathBuf, source: std::io::Error },
    #[error("{file}:{line}: not a sample record: {source}")]
    BadLine {
        file: PathBuf,
        line: usize,
        source: serde_json::Error,
    },
    /// A sweep definition or a sample record that does not (de)serialise.
    #[error("{file}: {source}")]
    Json {
        file: PathBuf,
        source: serde_json::Error,
    },
    #[error("{file}: {message}")]
    Inconsistent { file: PathBuf, message: String },
    #[error("shard `{0}` is invalid: expected i/n with 0 ≤ i < n")]
    BadShard(String),
    #[error("{dir}: {message}")]
    Incomplete { dir: PathBuf, message: String },
    /// The inputs of the runs (parameters, ephemeris, orbital summary) could not be set up.
    #[error("sweep set-up")]
    Setup(#[source] Box<crate::pipeline::StageError>),
}

/// What defines a sweep of one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepDefinition {
    pub body: Body,
    pub samples: u64,
    pub master_seed: u64,
    pub sampling: Sampling,
    pub plan: StudyPlan,
}

/// Shard i of n.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::BadShard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The whole sweep in one shard.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// The sample indices of this shard among `samples`.
    pub fn indices(&self, samples: u64) -> Vec<u64> {
        (self.index..samples).step_by(self.count as usize).collect()
    }
}

pub(super) fn io(file: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        file: file.to_path_buf(),
        source,
    }
}

/// Writes `text` to `path` atomically ([`crate::atomic_file::write_atomically`]).
pub(super) fn write_atomically(path: &Path, text: &str) -> Result<(), SweepError> {
    crate::atomic_file::write_atomically(path, text).map_err(io(path))
}

/// The definition file of a body's sweep in `dir`.
pub fn definition_file(dir: &Path, body: Body) -> PathBuf {
    dir.join(format!("{}-sweep.json", body.name()))
}

/// The shard file of shard `shard` of a body's sweep.
pub fn shard_file(dir: &Path, body: Body, shard: Shard) -> PathBuf {
    dir.join(format!(
        "{}-shard-{}-of-{}.jsonl",
        body.name(),
        shard.index,
        shard.count
    ))
}

/// The statistics file written by [`merge`].
pub fn statistics_file(dir: &Path, body: Body) -> PathBuf {
    dir.join(format!("{}-statistics.json", body.name()))
}

/// The complete records of a JSON-lines shard file and whether its last line was truncated
/// (dropped): shared by the uncertainty sweep and the inversion's grid.
pub(super) fn read_json_lines<T: serde::de::DeserializeOwned>(
    file: &Path,
) -> Result<(Vec<T>, bool), SweepError> {
    let text = match std::fs::read_to_string(file) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((vec![], false)),
        Err(e) => return Err(io(file)(e)),
    };
    let mut records = vec![];
    let mut truncated = false;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    for (k, line) in lines.iter().enumerate() {
        let last = k + 1 == lines.len();
        match serde_json::from_str::<T>(line.trim_end()) {
            Ok(r) if line.ends_with('\n') => records.push(r),
            Ok(_) | Err(_) if last && !line.ends_with('\n') => truncated = true,
            Ok(_) => unreachable!("a line without a newline is the last"),
            Err(e) => {
                return Err(SweepError::BadLine {
                    file: file.to_path_buf(),
                    line: k + 1,
                    source: e,
                })
            }
        }
    }
    Ok((records, truncated))
}

/// The complete records of a shard file and whether its last line was truncated (dropped).
pub fn read_records(file: &Path) -> Result<(Vec<SampleRecord>, bool), SweepError> {
    read_json_lines(file)
}

/// Records as JSON lines, one a line.
pub(super) fn json_lines_text<T: Serialize>(records: &[T]) -> Result<String, SweepError> {
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r).map_err(|e| SweepError::Json {
            file: PathBuf::new(),
            source: e,
        })?);
        text.push('\n');
    }
    Ok(text)
}

/// Writes `definition` to `file`, or checks it against the one already there; `mismatch`
/// says, from the definition found, why the folder cannot be reused.
pub(super) fn write_or_check_json_definition<T>(
    file: PathBuf,
    definition: &T,
    mismatch: impl FnOnce(&T) -> String,
) -> Result<(), SweepError>
where
    T: Serialize + serde::de::DeserializeOwned + PartialEq,
{
    match std::fs::read_to_string(&file) {
        Ok(text) => {
            let found: T = serde_json::from_str(&text).map_err(|e| SweepError::Json {
                file: file.clone(),
                source: e,
            })?;
            if found != *definition {
                return Err(SweepError::Inconsistent {
                    message: mismatch(&found),
                    file,
                });
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => write_atomically(
            &file,
            &serde_json::to_string_pretty(definition).expect("a definition serialises"),
        ),
        Err(e) => Err(io(&file)(e)),
    }
}

/// Writes the definition, or checks it against the one already in `dir`.
pub fn write_or_check_definition(dir: &Path, definition: &SweepDefinition) -> Result<(), SweepError> {
    write_or_check_json_definition(definition_file(dir, definition.body), definition, |found| {
        format!("this folder holds another sweep ({found:?}); this run is {definition:?}: use another --out")
    })
}

/// Runs (or resumes) shard `shard` of the sweep `definition` into `dir` with `sample`.
/// Returns (records now on disk, samples computed by this call).
pub fn run_shard(
    dir: &Path,
    definition: &SweepDefinition,
    shard: Shard,
    sample: &(dyn Fn(u64) -> SampleRecord + Sync),
    show_progress: bool,
) -> Result<(Vec<SampleRecord>, usize), SweepError> {
    write_or_check_definition(dir, definition)?;
    let file = shard_file(dir, definition.body, shard);
    let (mut kept, truncated) = read_records(&file)?;
    let wanted = shard.indices(definition.samples);
    for r in &kept {
        if r.body != definition.body
            || r.master_seed != definition.master_seed
            || r.sampling != definition.sampling
            || !wanted.contains(&r.index)
        {
            return Err(SweepError::Inconsistent {
                file: file.clone(),
                message: format!("sample {} does not belong to this shard of this sweep", r.index),
            });
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    kept.retain(|r| seen.insert(r.index));
    if truncated || kept.len() != seen.len() {
        write_atomically(&file, &json_lines_text(&kept)?)?;
    }
    let todo: Vec<u64> = wanted.iter().copied().filter(|k| !seen.contains(k)).collect();
    let bar = sweep_bar(
        &format!("{} shard {}/{}", definition.body.name(), shard.index, shard.count),
        wanted.len() as u64,
        show_progress,
    );
    bar.set_position((wanted.len() - todo.len()) as u64);
    let appender = Mutex::new(
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&file)
            .map_err(io(&file))?,
    );
    let append = |r: &SampleRecord| -> Result<(), SweepError> {
        let mut line = serde_json::to_string(r).map_err(|e| SweepError::Json {
            file: file.clone(),
            source: e,
        })?;
        line.push('\n');
        let mut f = appender.lock().map_err(|_| SweepError::Inconsistent {
            file: file.clone(),
            message: "a sample thread panicked".into(),
        })?;
        f.write_all(line.as_bytes()).map_err(io(&file))
    };
    let computed = compute_samples(&todo, sample, &bar, &append)?;
    bar.finish_and_clear();
    let count = computed.len();
    let mut all = kept;
    all.extend(computed);
    all.sort_by_key(|r| r.index);
    write_atomically(&file, &json_lines_text(&all)?)?;
    Ok((all, count))
}

/// Joins the shard files of every sweep defined in `dir`: checks each index 0..N is present
/// exactly once and writes the statistics. Returns the statistics per body.
pub fn merge(dir: &Path) -> Result<Vec<(StudyStatistics, Vec<SampleRecord>)>, SweepError> {
    let mut out = vec![];
    for body in Body::BOTH {
        let def_file = definition_file(dir, body);
        let definition: SweepDefinition = match std::fs::read_to_string(&def_file) {
            Ok(text) => serde_json::from_str(&text).map_err(|e| SweepError::Json {
                file: def_file.clone(),
                source: e,
            })?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(e) => return Err(io(&def_file)(e)),
        };
        let prefix = format!("{}-shard-", body.name());
        let mut by_index: BTreeMap<u64, (SampleRecord, PathBuf)> = BTreeMap::new();
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(io(dir))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with(&prefix) && n.ends_with(".jsonl"))
            })
            .collect();
        entries.sort();
        for file in entries {
            let (records, truncated) = read_records(&file)?;
            if truncated {
                return Err(SweepError::Inconsistent {
                    file,
                    message: "ends with a truncated line: rerun its shard to resume it".into(),
                });
            }
            for r in records {
                if r.master_seed != definition.master_seed
                    || r.sampling != definition.sampling
                    || r.body != body
                {
                    return Err(SweepError::Inconsistent {
                        file,
                        message: format!("sample {} belongs to another sweep", r.index),
                    });
                }
                if let Some((_, first)) = by_index.get(&r.index) {
                    return Err(SweepError::Inconsistent {
                        file: file.clone(),
                        message: format!("sample {} is also in {}", r.index, first.display()),
                    });
                }
                by_index.insert(r.index, (r, file.clone()));
            }
        }
        let missing: Vec<u64> = (0..definition.samples)
            .filter(|k| !by_index.contains_key(k))
            .collect();
        if !missing.is_empty() {
            let shown: Vec<String> = missing.iter().take(20).map(u64::to_string).collect();
            return Err(SweepError::Incomplete {
                dir: dir.to_path_buf(),
                message: format!(
                    "{}: {} of {} samples missing: {}{}",
                    body.name(),
                    missing.len(),
                    definition.samples,
                    shown.join(", "),
                    if missing.len() > 20 { ", …" } else { "" }
                ),
            });
        }
        if let Some((&k, _)) = by_index.range(definition.samples..).next() {
            return Err(SweepError::Inconsistent {
                file: by_index[&k].1.clone(),
                message: format!("sample {k} is beyond the sweep's {} samples", definition.samples),
            });
        }
        let records: Vec<SampleRecord> = by_index.into_values().map(|(r, _)| r).collect();
        let stats = quantity_statistics(body, &records);
        write_atomically(
            &statistics_file(dir, body),
            &serde_json::to_string_pretty(&stats).expect("statistics serialise"),
        )?;
        out.push((stats, records));
    }
    if out.is_empty() {
        return Err(SweepError::Incomplete {
            dir: dir.to_path_buf(),
            message: "no <Body>-sweep.json: nothing to merge".into(),
        });
    }
    Ok(out)
}

/// [`run_shard`] of the real study on `pipeline` (its parameters, ephemeris and cache): the
/// orbital summary of section 2 and the hourly ephemeris from the pipeline (read from its cache,
/// computed when absent), the spline of the body's orbit.
pub fn run_shard_on_pipeline(
    dir: &Path,
    definition: &SweepDefinition,
    shard: Shard,
    pipeline: &crate::pipeline::Pipeline,
    show_progress: bool,
) -> Result<(Vec<SampleRecord>, usize), SweepError> {
    let study = pipeline
        .study_context(
            definition.body,
            definition.master_seed,
            definition.sampling,
            definition.plan,
        )
        .map_err(|e| SweepError::Setup(Box::new(e)))?;
    run_shard(dir, definition, shard, &|k| run_sample(&study, k), show_progress)
}
