//! Where a judged number comes from, so that the scoreboard counts as reproduced only what was
//! computed independently of the print:
//!
//! - `input`: a printed value the project takes as an input and prints back (the observed shape
//!   parameters of `tab:observ`, the perturber inputs of `tab:lapla`, literal zeros, a ratio of
//!   inputs), declared by `[[printed_input]]` entries of the tolerance policy, each with its reason;
//! - `calibrated`: a cell of a table the built-in ephemeris is fitted to
//!   ([`crate::paper::orbital_representation::FITTED_TABLES`]); with a HORIZONS table or an SPK
//!   kernel the ephemeris is not fitted and these cells are independent again;
//! - `repeat`: the same regenerated number as an earlier cell of the paper (in the paper's order),
//!   found by comparing the regenerated values themselves;
//! - `independent`: everything else. The headline is the share reproduced among these.

use super::judge::{ComparisonRow, Status};
use super::key::ResultKey;
use serde::{Deserialize, Serialize};

/// The provenance of one judged cell.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Provenance {
    /// Computed here from the inputs, independently of this printed cell.
    #[default]
    Independent,
    /// A printed input of the project, printed back.
    Input,
    /// A cell of a table the built-in ephemeris is fitted to: agreement by construction.
    Calibrated,
    /// The same regenerated number as the cell `of`, printed again under another label.
    Repeat { of: ResultKey },
}

impl Provenance {
    pub fn as_str(&self) -> &'static str {
        match self {
            Provenance::Independent => "independent",
            Provenance::Input => "input",
            Provenance::Calibrated => "calibrated",
            Provenance::Repeat { .. } => "repeat",
        }
    }
}

/// Two regenerated numbers are one when they agree to this relative precision: far below any
/// difference two separate computations of the paper's quantities leave (their last bits), far
/// above the rounding of a unit conversion.
pub const SAME_NUMBER_REL: f64 = 1e-12;

/// Whether two values, `a` in `unit_a` and `b` in `unit_b`, are the same number.
fn same_number(a: f64, unit_a: crate::units::Unit, b: f64, unit_b: crate::units::Unit) -> bool {
    let Some(b_in_a) = crate::units::convert(b, unit_b, unit_a) else {
        return false;
    };
    a == b_in_a || (a - b_in_a).abs() <= SAME_NUMBER_REL * a.abs().max(b_in_a.abs())
}

/// Marks every regenerated row that repeats the value of an earlier row as a repeat of it.
/// `order` gives the rank of a row in the paper (earlier rows are the originals); rows already
/// marked as inputs are neither originals nor repeats.
pub fn mark_repeats(rows: &mut [ComparisonRow], order: impl Fn(&ResultKey) -> usize) {
    let mut ranked: Vec<usize> = (0..rows.len()).collect();
    ranked.sort_by_key(|&i| (order(&rows[i].key), rows[i].key.clone()));
    let mut originals: Vec<usize> = vec![];
    for i in ranked {
        let Some(value) = rows[i].value else { continue };
        if rows[i].provenance == Provenance::Input {
            continue;
        }
        let first = originals.iter().copied().find(|&j| {
            let o = &rows[j];
            o.value
                .is_some_and(|ov| same_number(ov, o.unit, value, rows[i].unit))
        });
        match first {
            Some(j) => {
                rows[i].provenance = Provenance::Repeat {
                    of: rows[j].key.clone(),
                }
            }
            None => originals.push(i),
        }
    }
}

/// Counts by status and provenance of a set of rows (the whole paper, a section or a table).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Scoreboard {
    pub judged: usize,
    pub reproduced: usize,
    pub deviates: usize,
    pub missing: usize,
    pub quoted: usize,
    pub print_inconsistencies: usize,
    /// Judged cells computed independently of the print, and how many of them are reproduced:
    /// the headline.
    pub independent_judged: usize,
    pub independent_reproduced: usize,
    /// Judged cells of the tables the built-in ephemeris is fitted to, and how many agree.
    pub calibrated_judged: usize,
    pub calibrated_reproduced: usize,
    /// Inputs printed back, and repeats of a number judged elsewhere.
    pub inputs: usize,
    pub repeats: usize,
    /// Deviations (or missing values) without a cause; those listed as known.
    pub unexplained: usize,
    pub known_unexplained: usize,
    /// The headline: reproduced among the independent judged cells, in percent.
    pub headline_percent: Option<f64>,
}

impl Scoreboard {
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a ComparisonRow>) -> Self {
        let mut c = Scoreboard::default();
        for r in rows {
            match r.status {
                Status::Reproduced => c.reproduced += 1,
                Status::Deviates => c.deviates += 1,
                Status::Missing => c.missing += 1,
                Status::Quoted => c.quoted += 1,
            }
            let judged = matches!(r.status, Status::Reproduced | Status::Deviates);
            let reproduced = r.status == Status::Reproduced;
            if judged {
                c.judged += 1;
                match r.provenance {
                    Provenance::Independent => {
                        c.independent_judged += 1;
                        c.independent_reproduced += usize::from(reproduced);
                    }
                    Provenance::Calibrated => {
                        c.calibrated_judged += 1;
                        c.calibrated_reproduced += usize::from(reproduced);
                    }
                    Provenance::Input => c.inputs += 1,
                    Provenance::Repeat { .. } => c.repeats += 1,
                }
            }
            if r.status != Status::Quoted && r.is_unexplained() {
                c.unexplained += 1;
                c.known_unexplained += usize::from(r.known_unexplained.is_some());
            }
            if r.print_inconsistency.is_some() {
                c.print_inconsistencies += 1;
            }
        }
        c.with_headline()
    }

    fn with_headline(mut self) -> Self {
        self.headline_percent = (self.independent_judged > 0)
            .then(|| 100.0 * self.independent_reproduced as f64 / self.independent_judged as f64);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Unit;

    #[test]
    fn the_same_number_in_another_unit_is_one_number() {
        assert!(same_number(1.0, Unit::Deg, 60.0, Unit::Arcmin));
        assert!(!same_number(1.0, Unit::Deg, 60.0 * (1.0 + 1e-9), Unit::Arcmin));
        assert!(
            !same_number(1.0, Unit::Deg, 1.0, Unit::Km),
            "no conversion, no repeat"
        );
    }
}
