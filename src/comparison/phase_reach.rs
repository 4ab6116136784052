//! The phase reach of the proper modes, measured in the run. For each mode of `tab:propmod`:
//! how far the phase at J2000 of our orbit's own line of that mode (the NAFF term that
//! section 2 names the mode) lies from the printed phase, |wrap(ours − printed)| in degrees. A
//! term that combines the modes with integer multipliers k_i has the phase Σ k_i θ_i, so it
//! carries the phase errors of its modes: its phase tolerance adds Σ |k_i| reach_i
//! ([`super::policy::Tolerance::with_phase_reach`], for the rules with `add_phase_reach`).
//!
//! With the built-in ephemeris, fitted to the paper's orbital representation, the `tab:propmod`
//! cells are calibrated: their residual is what the fit reaches, the orbit's phase error that
//! every combination inherits. Each is judged within its own reach, which tests only that the
//! mode is found. With HORIZONS or SPK input nothing is fitted and these cells are independent:
//! the same measurement is then the difference between our analysis of the orbit and the
//! paper's. Each `tab:propmod` cell is judged without it (a cell is never excused by its own
//! residual), and the combinations still inherit it, so that an orbital phase error counts once,
//! in the cell where it arises. A mode that the run does not regenerate (the slow mode ω, absent
//! from the built-in model) has no reach, and its own cells are missing with their section's
//! reason.

use super::consistency::wrap_deg;
use crate::key::{Column, ResultKey};
use crate::paper::published::PublishedSet;
use std::collections::BTreeMap;

/// The table of the proper modes, whose phase cells are the measurement.
pub const PROPER_MODES_LABEL: &str = "tab:propmod";

/// The measured reach of one proper mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeReach {
    /// |wrap(ours − printed)| of the mode's phase at J2000 (deg).
    pub deg: f64,
    /// The cell it is measured on (`tab:propmod/<mode>/phase`).
    pub key: ResultKey,
}

/// The phase reach of every proper mode whose phase the run regenerated, by mode name.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeasuredPhaseReach {
    pub by_mode: BTreeMap<String, ModeReach>,
}

impl MeasuredPhaseReach {
    /// Measures the reach from the regenerated phases of `tab:propmod`: `regenerated(key)` is
    /// our value of a published cell in its published unit, or `None` when the run has none.
    pub fn measure(published: &PublishedSet, regenerated: impl Fn(&ResultKey) -> Option<f64>) -> Self {
        let by_mode = published
            .table(PROPER_MODES_LABEL)
            .into_iter()
            .flat_map(|t| t.values.iter())
            .filter(|p| matches!(p.column, Column::Phase) && p.unit == crate::units::Unit::Deg)
            .filter_map(|p| {
                let ours = regenerated(&p.key).filter(|x| x.is_finite())?;
                Some((
                    p.row.clone(),
                    ModeReach {
                        deg: wrap_deg(ours - p.value).abs(),
                        key: p.key.clone(),
                    },
                ))
            })
            .collect();
        MeasuredPhaseReach { by_mode }
    }

    /// The reach of `mode` (deg) in the tolerance of the cell `key`, or why it has none: the
    /// mode is not regenerated in this run, or the cell is the mode's own measurement and is
    /// independent (`fitted_ephemeris` false).
    pub fn for_cell(&self, mode: &str, key: &ResultKey, fitted_ephemeris: bool) -> Result<f64, String> {
        match self.by_mode.get(mode) {
            None => Err(format!(
                "its phase ({PROPER_MODES_LABEL}/{mode}/phase) is not regenerated in this run"
            )),
            Some(r) if &r.key == key && !fitted_ephemeris => Err(
                "this cell is the measurement, independent with an external ephemeris, and is not judged against its own residual"
                    .into(),
            ),
            Some(r) => Ok(r.deg),
        }
    }

    /// For the cell a mode's reach is measured on, with the built-in (fitted) ephemeris: that
    /// the reach is the cell's own residual, so that the cell is within it by definition.
    pub fn note_for(&self, key: &ResultKey, fitted_ephemeris: bool) -> Option<String> {
        (fitted_ephemeris && self.by_mode.values().any(|r| &r.key == key)).then(|| {
            "this reach is the cell's own residual: a calibrated cell, within it by definition (what is judged is that the mode is found)".to_string()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn published() -> PublishedSet {
        crate::paper::published::load_published_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/data/published"))
            .unwrap()
    }

    #[test]
    fn the_reach_is_the_wrapped_residual_of_each_regenerated_mode() {
        let set = published();
        let key = |text: &str| text.parse::<ResultKey>().unwrap();
        let printed = |k: &ResultKey| set.get(k).unwrap().value;
        let lambda = key("tab:propmod/lambda/phase");
        let own = key("tab:propmod/varpi_J/phase");
        // Ours: λ 0.05° above its print, ϖ_J 359° above (−1° after wrapping), ω not regenerated.
        let reach = MeasuredPhaseReach::measure(&set, |k| {
            if k == &lambda {
                Some(printed(k) + 0.05)
            } else if k == &own {
                Some(printed(k) + 359.0)
            } else {
                None
            }
        });
        assert_eq!(reach.by_mode.len(), 2);
        assert!((reach.by_mode["lambda"].deg - 0.05).abs() < 1e-9);
        assert!((reach.by_mode["varpi_J"].deg - 1.0).abs() < 1e-9);
        assert!((reach.for_cell("varpi_J", &own, true).unwrap() - 1.0).abs() < 1e-9);
        assert!(reach.for_cell("varpi_J", &own, false).is_err());
        assert!(
            (reach
                .for_cell("varpi_J", &key("tab:longijan/1,0,-1/phase"), false)
                .unwrap()
                - 1.0)
                .abs()
                < 1e-9
        );
        assert!(reach
            .for_cell("omega", &key("tab:propmod/omega/phase"), true)
            .unwrap_err()
            .contains("not regenerated"));
    }
}
