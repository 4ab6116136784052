//! How far the numerical free periods of `tab:freqlib` (printed again in the "Numerical" column
//! of `tab:companafrek`) move when the analysed window moves: the window allowance of T_u, T_v
//! and T_w.
//!
//! The paper measures its free periods by frequency analysis of a run of its own, without saying
//! over which years; ours is the free run of [`super::run_body`] (`free_run_days` from the start of
//! the final span). Two things make a period read off a finite run depend on the window: the
//! frequency analysis itself (the longest free period, T_w of Epimetheus, spans less than two
//! cycles of a 10-year run), and the orbit, whose mean motion changes at each swap of the
//! co-orbitals and carries the free frequencies with it. Both are measured here on the same
//! excited and reference runs, without any new integration: the free lines are found again, by
//! the same contrast (`free_librations_by_contrast`), on the run's first and on its last
//! [`WINDOW_SHARE`] of samples. The allowance of a period is the larger of its two relative changes
//! against the whole run. A shorter window determines a frequency less well than the whole one, so
//! the allowance bounds the determination of the whole run from above; it also spans the range of
//! starting epochs that a window of that length can have within the run.

use super::{free_lines, RotationSectionError, RotationSetup};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::params::Body;
use crate::rotation::runs::RunOutput;
use serde::{Deserialize, Serialize};

/// The share of the free run's samples in each shifted window (the first and the last ones).
pub const WINDOW_SHARE: f64 = 0.8;

/// The free periods over the two shifted windows, and the allowance they give.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FreePeriodWindow {
    /// T_u, T_v, T_w (days) over the first and over the last [`WINDOW_SHARE`] of the run.
    pub early_days: [f64; 3],
    pub late_days: [f64; 3],
    /// The larger of |T(window)/T(whole run) − 1| of the two windows, per period.
    pub allowance_rel: [f64; 3],
}

/// The samples `range` of a run (a window of it).
fn window_of(run: &RunOutput, range: std::ops::Range<usize>) -> RunOutput {
    RunOutput {
        times_days: run.times_days[range.clone()].to_vec(),
        states: run.states[range].to_vec(),
        evaluations: run.evaluations,
        elapsed_seconds: run.elapsed_seconds,
    }
}

/// The free periods (days) found on the samples `range` of the excited and reference runs.
fn periods_over(
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    excited: (&RunOutput, &[f64]),
    reference: (&RunOutput, &[f64]),
    range: std::ops::Range<usize>,
) -> Result<[f64; 3], RotationSectionError> {
    let excited_window = window_of(excited.0, range.clone());
    let reference_window = window_of(reference.0, range.clone());
    let span_days =
        excited_window.times_days[excited_window.times_days.len() - 1] - excited_window.times_days[0];
    let window_setup = RotationSetup {
        free_run_days: span_days,
        ..*setup
    };
    let free = free_lines(
        summary,
        body,
        &window_setup,
        (&excited_window, &excited.1[range.clone()]),
        (&reference_window, &reference.1[range]),
    )?;
    Ok(free.modes.map(|m| m.period_days))
}

/// The window allowance of the free periods `whole_run_days` measured on the whole excited run
/// (`excited`, with its tidal libration ψ) against the reference run without free librations
/// (`reference`, the same start time and step).
pub fn free_period_window(
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    excited: (&RunOutput, &[f64]),
    reference: (&RunOutput, &[f64]),
    whole_run_days: [f64; 3],
) -> Result<FreePeriodWindow, RotationSectionError> {
    let count = excited
        .0
        .times_days
        .len()
        .min(reference.0.times_days.len())
        .min(excited.1.len())
        .min(reference.1.len());
    let window = (WINDOW_SHARE * count as f64).round() as usize;
    let early_days = periods_over(summary, body, setup, excited, reference, 0..window)?;
    let late_days = periods_over(summary, body, setup, excited, reference, count - window..count)?;
    let allowance_rel = [0, 1, 2].map(|m| {
        let change = |t: [f64; 3]| (t[m] / whole_run_days[m] - 1.0).abs();
        change(early_days).max(change(late_days))
    });
    Ok(FreePeriodWindow {
        early_days,
        late_days,
        allowance_rel,
    })
}
