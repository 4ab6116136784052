//! The inversion's grid of forward runs, sharded like the uncertainty sweep
//! ([`crate::report::sweep`], whose [`Shard`] and atomic writes it shares): `report invert
//! --body B --shard i/n --out DIR` computes the units u ≡ i (mod n) of the body's grid
//! ([`crate::inversion::grid`]) into `DIR/B-invert-shard-i-of-n.jsonl`, one record a line, appended as each
//! run finishes (a killed shard resumes: a truncated last line is dropped and recomputed);
//! `--merge DIR` checks that every unit is present once and writes `DIR/B-inversion.json` (the
//! grid's records in unit order), from which the posteriors follow. Each unit is a function of
//! (seed, body, unit) only, so any split merges to the same bytes.

use super::sweep::{
    collect_shard_records, io, json_lines_text, read_json_definition, read_json_lines, shard_files,
    write_atomically, write_or_check_json_definition, RecordNames, Shard, SweepError,
};
use crate::inversion::grid::{GridDefinition, UnitRecord};
use crate::params::Body;
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The definition file of a body's grid in `dir`.
pub fn definition_file(dir: &Path, body: Body) -> PathBuf {
    dir.join(format!("{}-invert.json", body.name()))
}

/// The shard file of `shard`.
pub fn shard_file(dir: &Path, body: Body, shard: Shard) -> PathBuf {
    dir.join(format!(
        "{}-invert-shard-{}-of-{}.jsonl",
        body.name(),
        shard.index,
        shard.count
    ))
}

/// The merged grid written by [`merge`].
pub fn merged_file(dir: &Path, body: Body) -> PathBuf {
    dir.join(format!("{}-inversion.json", body.name()))
}

fn json(file: &Path) -> impl FnOnce(serde_json::Error) -> SweepError + '_ {
    move |source| SweepError::Json {
        file: file.to_path_buf(),
        source,
    }
}

/// The complete records of a shard file and whether its last line was truncated (dropped).
pub fn read_units(file: &Path) -> Result<(Vec<UnitRecord>, bool), SweepError> {
    read_json_lines(file)
}

fn write_or_check_definition(dir: &Path, definition: &GridDefinition) -> Result<(), SweepError> {
    write_or_check_json_definition(definition_file(dir, definition.body), definition, |_| {
        "this folder holds another inversion grid (seed, nodes, draws, step or plan differ): use another --out".into()
    })
}

/// Runs (or resumes) `shard` of the grid `definition` into `dir`, each unit by `unit`, in
/// parallel. Returns (records now in the shard file, units computed by this call).
pub fn run_shard(
    dir: &Path,
    definition: &GridDefinition,
    shard: Shard,
    unit: &(dyn Fn(u64) -> UnitRecord + Sync),
) -> Result<(Vec<UnitRecord>, usize), SweepError> {
    write_or_check_definition(dir, definition)?;
    let file = shard_file(dir, definition.body, shard);
    let (mut kept, truncated) = read_units(&file)?;
    let wanted = shard.indices(definition.units());
    for r in &kept {
        if r.body != definition.body || r.master_seed != definition.master_seed || !wanted.contains(&r.unit) {
            return Err(SweepError::Inconsistent {
                file: file.clone(),
                message: format!("unit {} does not belong to this shard of this grid", r.unit),
            });
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    kept.retain(|r| seen.insert(r.unit));
    if truncated || kept.len() != seen.len() {
        write_atomically(&file, &json_lines_text(&kept)?)?;
    }
    let todo: Vec<u64> = wanted.iter().copied().filter(|u| !seen.contains(u)).collect();
    let appender = Mutex::new(
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&file)
            .map_err(io(&file))?,
    );
    let computed = todo
        .par_iter()
        .map(|&u| {
            let r = unit(u);
            let mut line = serde_json::to_string(&r).map_err(json(&file))?;
            line.push('\n');
            let mut f = appender.lock().map_err(|_| SweepError::Inconsistent {
                file: file.clone(),
                message: "a unit thread panicked".into(),
            })?;
            f.write_all(line.as_bytes()).map_err(io(&file))?;
            Ok(r)
        })
        .collect::<Result<Vec<UnitRecord>, SweepError>>()?;
    let count = computed.len();
    let mut all = kept;
    all.extend(computed);
    all.sort_by_key(|r| r.unit);
    write_atomically(&file, &json_lines_text(&all)?)?;
    Ok((all, count))
}

/// Joins the shard files of every body's grid in `dir` (each unit exactly once) and writes
/// [`merged_file`]. Returns the definition and the records per body found.
pub fn merge(dir: &Path) -> Result<Vec<(GridDefinition, Vec<UnitRecord>)>, SweepError> {
    let mut out = vec![];
    for body in Body::BOTH {
        let Some(definition) = read_json_definition::<GridDefinition>(&definition_file(dir, body))? else {
            continue;
        };
        let by_unit = collect_shard_records(
            shard_files(dir, &format!("{}-invert-shard-", body.name()))?,
            |r: &UnitRecord| r.unit,
            |r| r.body == body && r.master_seed == definition.master_seed && r.unit < definition.units(),
            RecordNames {
                record: "unit",
                whole: "grid",
            },
        )?;
        let missing: Vec<String> = (0..definition.units())
            .filter(|u| !by_unit.contains_key(u))
            .map(|u| u.to_string())
            .collect();
        if !missing.is_empty() {
            return Err(SweepError::Incomplete {
                dir: dir.to_path_buf(),
                message: format!(
                    "{}: {} of {} units missing: {}",
                    body.name(),
                    missing.len(),
                    definition.units(),
                    missing.iter().take(20).cloned().collect::<Vec<_>>().join(", ")
                ),
            });
        }
        let records: Vec<UnitRecord> = by_unit.into_values().map(|(r, _)| r).collect();
        write_atomically(
            &merged_file(dir, body),
            &serde_json::to_string_pretty(&(&definition, &records)).expect("the grid serialises"),
        )?;
        out.push((definition, records));
    }
    if out.is_empty() {
        return Err(SweepError::Incomplete {
            dir: dir.to_path_buf(),
            message: "no <Body>-invert.json: nothing to merge".into(),
        });
    }
    Ok(out)
}
