//! The sharded sweep of the full-model uncertainty study (src/report/sweep.rs): a sweep split
//! into shards merges to the same records and statistics, bit for bit, as one shard; a shard
//! killed midway (truncated last line) resumes to the same file; a missing sample is named.
//! The samples here draw their inputs like the study (per-sample ChaCha seeds, validation) and
//! replace the rotation run by a cheap deterministic function of them, so the file logic is
//! tested without hours of integration.

use janus_epimetheus::paper::monte_carlo::{
    draw_inputs, quantity_statistics, sample_rng, sample_seed, RecordedCause, SampleError, SampleOutcome,
    SampleOutputs, SampleRecord, Sampling, StudyPlan,
};
use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::report::sweep::{merge, read_records, run_shard, shard_file, Shard, SweepDefinition};
use std::sync::atomic::{AtomicUsize, Ordering};

fn definition(samples: u64) -> SweepDefinition {
    SweepDefinition {
        body: Body::Epimetheus,
        samples,
        master_seed: 99,
        sampling: Sampling::SplitNormal,
        plan: StudyPlan::default(),
    }
}

/// A stand-in for `run_sample`: the study's draw, then |γ| from the linear formula's shape
/// 2e·3x/(1 − 3x) (e = 0.01) and a failure above x = 0.325, so failures are exercised.
fn stub_sample(params: &Parameters, def: &SweepDefinition, index: u64) -> SampleRecord {
    let mut rng = sample_rng(def.master_seed, def.body, index);
    let (inputs, outcome) = match draw_inputs(params, def.body, def.sampling, &mut rng) {
        Err((inputs, error)) => (
            inputs,
            SampleOutcome::Failed {
                error: SampleError::InvalidParameters {
                    cause: RecordedCause::of(&error),
                },
            },
        ),
        Ok((inputs, _)) if inputs.b_minus_a_over_c > 0.325 => (
            inputs,
            SampleOutcome::Failed {
                error: SampleError::LeftSynchronism { abs_gamma_deg: 95.0 },
            },
        ),
        Ok((inputs, _)) => {
            let x = inputs.b_minus_a_over_c;
            let g = (2.0 * 0.01 * 3.0 * x / (1.0 - 3.0 * x)).to_degrees();
            (
                inputs,
                SampleOutcome::Done(SampleOutputs {
                    abs_gamma_deg: g,
                    gamma_plateaus_deg: [g, g],
                    abs_psi_deg: g + 1.1,
                    mean_obliquity_arcsec: 10.0 + x,
                    free_period_u_days: 0.7 / x.sqrt(),
                }),
            )
        }
    };
    SampleRecord {
        body: def.body,
        index,
        master_seed: def.master_seed,
        seed: janus_epimetheus::cache::to_hex(&sample_seed(def.master_seed, def.body, index)),
        sampling: def.sampling,
        inputs,
        outcome,
    }
}

#[test]
fn four_shards_merge_to_the_single_shard_result_bit_for_bit() {
    let params = Parameters::paper_default().unwrap();
    let def = definition(61);
    let single = tempfile::tempdir().unwrap();
    run_shard(
        single.path(),
        &def,
        Shard::ALL,
        &|k| stub_sample(&params, &def, k),
        false,
    )
    .unwrap();
    let sharded = tempfile::tempdir().unwrap();
    for i in [2, 0, 3, 1] {
        let shard: Shard = format!("{i}/4").parse().unwrap();
        run_shard(
            sharded.path(),
            &def,
            shard,
            &|k| stub_sample(&params, &def, k),
            false,
        )
        .unwrap();
    }
    let a = merge(single.path()).unwrap();
    let b = merge(sharded.path()).unwrap();
    assert_eq!(a, b);
    let text = |dir: &std::path::Path| std::fs::read(dir.join("Epimetheus-statistics.json")).unwrap();
    assert_eq!(text(single.path()), text(sharded.path()));
    let (stats, records) = &a[0];
    assert_eq!(records.len(), 61);
    assert!(records.iter().enumerate().all(|(k, r)| r.index == k as u64));
    // The failures are counted, not dropped, and not in the quantiles.
    assert!(!stats.failures.is_empty(), "the split normal reaches x > 0.325");
    assert_eq!(stats.succeeded + stats.failures.len(), 61);
    assert_eq!(*stats, quantity_statistics(Body::Epimetheus, records));
}

#[test]
fn a_killed_shard_resumes_to_the_same_file() {
    let params = Parameters::paper_default().unwrap();
    let def = definition(30);
    let shard: Shard = "1/2".parse().unwrap();
    let whole = tempfile::tempdir().unwrap();
    run_shard(
        whole.path(),
        &def,
        shard,
        &|k| stub_sample(&params, &def, k),
        false,
    )
    .unwrap();
    let reference = std::fs::read(shard_file(whole.path(), def.body, shard)).unwrap();
    // Kill: keep 6 complete lines and half of the 7th (as a process killed inside a write).
    let killed = tempfile::tempdir().unwrap();
    run_shard(
        killed.path(),
        &def,
        shard,
        &|k| stub_sample(&params, &def, k),
        false,
    )
    .unwrap();
    let file = shard_file(killed.path(), def.body, shard);
    let text = String::from_utf8(reference.clone()).unwrap();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut cut: String = lines[..6].concat();
    cut.push_str(&lines[6][..lines[6].len() / 2]);
    std::fs::write(&file, cut).unwrap();
    let (kept, truncated) = read_records(&file).unwrap();
    assert_eq!((kept.len(), truncated), (6, true));
    // A merge refuses the truncated shard; a rerun computes only the missing samples.
    assert!(merge(killed.path()).is_err());
    let computed = AtomicUsize::new(0);
    let (_, now) = run_shard(
        killed.path(),
        &def,
        shard,
        &|k| {
            computed.fetch_add(1, Ordering::Relaxed);
            stub_sample(&params, &def, k)
        },
        false,
    )
    .unwrap();
    assert_eq!(now, 15 - 6);
    assert_eq!(computed.load(Ordering::Relaxed), 9);
    assert_eq!(std::fs::read(&file).unwrap(), reference);
}

#[test]
fn a_merge_names_the_missing_samples_and_refuses_another_sweep() {
    let params = Parameters::paper_default().unwrap();
    let def = definition(12);
    let dir = tempfile::tempdir().unwrap();
    let half: Shard = "0/2".parse().unwrap();
    run_shard(dir.path(), &def, half, &|k| stub_sample(&params, &def, k), false).unwrap();
    let message = merge(dir.path()).unwrap_err().to_string();
    assert!(
        message.contains("6 of 12 samples missing: 1, 3, 5, 7, 9, 11"),
        "{message}"
    );
    // A shard of a sweep with another N into the same folder is refused.
    let other = definition(13);
    let err = run_shard(
        dir.path(),
        &other,
        half,
        &|k| stub_sample(&params, &other, k),
        false,
    )
    .unwrap_err();
    assert!(err.to_string().contains("another sweep"), "{err}");
    assert!("3/3".parse::<Shard>().is_err() && "1/0".parse::<Shard>().is_err());
}
