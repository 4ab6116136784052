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
//!   found by comparing the regenerated values themselves ([`super::scoreboard::mark_repeats`]);
//! - `independent`: everything else. The headline is the share reproduced among these.

use crate::key::ResultKey;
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
pub fn same_number(a: f64, unit_a: crate::units::Unit, b: f64, unit_b: crate::units::Unit) -> bool {
    let Some(b_in_a) = crate::units::convert(b, unit_b, unit_a) else {
        return false;
    };
    a == b_in_a || (a - b_in_a).abs() <= SAME_NUMBER_REL * a.abs().max(b_in_a.abs())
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
