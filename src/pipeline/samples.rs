//! The samples of the full-model uncertainty study ([`crate::paper::monte_carlo`])
//! computed in parallel over the cores (rayon) with a progress bar: shared by the pipeline's
//! `uncertainty-mc` stage and the sharded `report sweep` ([`crate::report::sweep`]).

use crate::paper::monte_carlo::{SampleOutcome, SampleRecord};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// A progress bar for a sweep of `total` samples (hidden when `visible` is false).
pub fn sweep_bar(label: &str, total: u64, visible: bool) -> ProgressBar {
    if !visible {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} samples, {msg}, ETA {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    bar.set_style(style);
    bar.set_prefix(label.to_string());
    bar.set_message("0 failures");
    bar
}

/// Computes `indices` in parallel with `sample`, calling `done(record)` for each as it finishes
/// and keeping the bar's position and failure count; returns the records in index order.
pub fn compute_samples<E: Send>(
    indices: &[u64],
    sample: &(dyn Fn(u64) -> SampleRecord + Sync),
    bar: &ProgressBar,
    done: &(dyn Fn(&SampleRecord) -> Result<(), E> + Sync),
) -> Result<Vec<SampleRecord>, E> {
    let failures = AtomicU64::new(0);
    let mut records = indices
        .par_iter()
        .map(|&k| {
            let r = sample(k);
            if matches!(r.outcome, SampleOutcome::Failed { .. }) {
                let f = failures.fetch_add(1, Ordering::Relaxed) + 1;
                bar.set_message(format!("{f} failures"));
            }
            done(&r)?;
            bar.inc(1);
            Ok(r)
        })
        .collect::<Result<Vec<SampleRecord>, E>>()?;
    records.sort_by_key(|r| r.index);
    Ok(records)
}
