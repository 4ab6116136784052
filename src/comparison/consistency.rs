//! Print consistency of the paper's term tables, from the paper's own numbers: a row named by
//! an integer combination k of the proper modes has the frequency Σ kᵢ ωᵢ and the phase at
//! J2000 Σ kᵢ φᵢ of `tab:propmod` (`equ:naff`; "the phases are consistent with the
//! frequencies, because they are contained in the proper modes"). A printed period or phase
//! that contradicts its printed combination is a print inconsistency of the paper; a negative
//! amplitude printed together with a phase that already holds the half turn ("a minus sign
//! means a phase shift of 180°", applied twice) is one too. This module only reads published
//! numbers: it is part of the comparison, never of a computation.

use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue, SeriesKind};
use crate::units::{convert, DAYS_PER_JULIAN_YEAR};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The paper's span, 1950–2050 (years), which sets the resolution of its frequency analyses.
pub const PAPER_SPAN_YEARS: f64 = 100.0;

/// A printed frequency is consistent with its combination when it lies within a quarter of the
/// resolution 2π/T of the paper's 100-year analyses (the same criterion that names a line by
/// its frequency, `paper::term_tables`).
pub const FREQUENCY_MATCH_RESOLUTIONS: f64 = 0.25;

/// A printed phase is consistent with its combination within this angle (deg): the
/// combination's phase is exact to the printed 0.001° of `tab:propmod`, and a line's phase at
/// J2000, the centre of the span, does not inherit the error of its frequency.
pub const PHASE_MATCH_DEG: f64 = 2.0;

/// What the paper's own numbers say about one printed cell.
#[derive(Debug, Clone, PartialEq)]
pub enum PrintCheck {
    /// Consistent with its combination (or nothing to check).
    Consistent,
    /// A negative amplitude printed with a phase that already holds the half turn: the cell is
    /// judged modulo 180°.
    HalfTurnTwice { implied_deg: f64 },
    /// The printed period or phase is not the one its combination implies; `implied` is in the
    /// cell's unit.
    Contradicts { implied: f64, text: String },
}

impl PrintCheck {
    pub fn is_inconsistent(&self) -> bool {
        !matches!(self, PrintCheck::Consistent)
    }
}

/// Frequencies (rad/y) and phases at J2000 (deg) of the proper modes as printed in `tab:propmod`.
#[derive(Debug, Clone, Default)]
pub struct PrintedModes {
    frequency: BTreeMap<String, f64>,
    phase_deg: BTreeMap<String, f64>,
}

impl PrintedModes {
    pub fn from_published(published: &PublishedSet) -> Self {
        let mut modes = PrintedModes::default();
        if let Some(table) = published.table("tab:propmod") {
            for v in &table.values {
                match v.column.as_str() {
                    "frequency" => {
                        modes.frequency.insert(v.row.clone(), v.value);
                    }
                    "phase" => {
                        modes.phase_deg.insert(v.row.clone(), v.value);
                    }
                    _ => {}
                }
            }
        }
        modes
    }

    fn combine(map: &BTreeMap<String, f64>, names: &[String], k: &[i64]) -> Option<f64> {
        names
            .iter()
            .zip(k)
            .filter(|(_, &ki)| ki != 0)
            .map(|(name, &ki)| map.get(name).map(|x| ki as f64 * x))
            .sum()
    }

    /// Σ kᵢ ωᵢ (rad/y) of a row, when every mode of it is printed.
    pub fn implied_frequency(&self, table: &PublishedTable, value: &PublishedValue) -> Option<f64> {
        Self::combine(
            &self.frequency,
            table.combination.as_ref()?,
            &value.combination_multipliers()?,
        )
    }

    /// Σ kᵢ φᵢ (deg) of a row, when every mode of it is printed.
    pub fn implied_phase_deg(&self, table: &PublishedTable, value: &PublishedValue) -> Option<f64> {
        Self::combine(
            &self.phase_deg,
            table.combination.as_ref()?,
            &value.combination_multipliers()?,
        )
    }
}

/// An angle in degrees wrapped to (−180, 180].
pub fn wrap_deg(angle: f64) -> f64 {
    let a = (angle + 180.0).rem_euclid(360.0) - 180.0;
    if a == -180.0 {
        180.0
    } else {
        a
    }
}

/// An angle in degrees wrapped to (−90, 90] (modulo a half turn).
pub fn wrap_half_turn_deg(angle: f64) -> f64 {
    let a = (angle + 90.0).rem_euclid(180.0) - 90.0;
    if a == -90.0 {
        90.0
    } else {
        a
    }
}

/// The print check of one published cell of a term table (`Consistent` elsewhere).
pub fn check(modes: &PrintedModes, table: &PublishedTable, value: &PublishedValue) -> PrintCheck {
    if table.label == "tab:propmod" || !table.is_term_table() {
        return PrintCheck::Consistent;
    }
    match value.column.as_str() {
        "period" => check_period(modes, table, value),
        "phase" => check_phase(modes, table, value),
        _ => PrintCheck::Consistent,
    }
}

fn check_period(modes: &PrintedModes, table: &PublishedTable, value: &PublishedValue) -> PrintCheck {
    let Some(frequency) = modes.implied_frequency(table, value).filter(|f| *f != 0.0) else {
        return PrintCheck::Consistent;
    };
    let Some(printed_days) = convert(value.value, &value.unit, "d") else {
        return PrintCheck::Consistent;
    };
    let printed_frequency = 2.0 * PI / printed_days * DAYS_PER_JULIAN_YEAR;
    let resolution = 2.0 * PI / PAPER_SPAN_YEARS;
    // The printed digits bound the frequency too: half a unit of the last digit of the period.
    let half_unit_days = convert(super::policy::printed_half_unit(value), &value.unit, "d").unwrap_or(0.0);
    let printed_precision = printed_frequency.abs() * half_unit_days / printed_days.abs();
    if (printed_frequency - frequency).abs() <= FREQUENCY_MATCH_RESOLUTIONS * resolution + printed_precision {
        return PrintCheck::Consistent;
    }
    let implied_days = 2.0 * PI / frequency * DAYS_PER_JULIAN_YEAR;
    let implied = convert(implied_days, "d", &value.unit).unwrap_or(implied_days);
    PrintCheck::Contradicts {
        implied,
        text: format!(
            "print inconsistency: the printed period {} {} is not that of the row's combination ({}), {} {} from the frequencies of tab:propmod",
            value.printed,
            value.unit,
            value.row,
            crate::units::format_number(implied),
            value.unit
        ),
    }
}

fn row_amplitude<'a>(table: &'a PublishedTable, value: &PublishedValue) -> Option<&'a PublishedValue> {
    table
        .values
        .iter()
        .find(|v| v.row == value.row && v.column == "amplitude")
}

fn check_phase(modes: &PrintedModes, table: &PublishedTable, value: &PublishedValue) -> PrintCheck {
    let Some(implied) = modes.implied_phase_deg(table, value) else {
        return PrintCheck::Consistent;
    };
    let signed_series = matches!(table.series, Some(SeriesKind::Sine | SeriesKind::Cosine));
    let negative = row_amplitude(table, value).is_some_and(|a| a.value < 0.0);
    if wrap_deg(value.value - implied).abs() <= PHASE_MATCH_DEG {
        return PrintCheck::Consistent;
    }
    // A complex variable built from real ones (Q1 + iQ2 of equ:Q1, equ:Q2) may carry a quarter
    // turn of its own definition: its lines are consistent modulo 90°.
    let quarter = |x: f64| (x + 45.0).rem_euclid(90.0) - 45.0;
    if table.series == Some(SeriesKind::Complex) && quarter(value.value - implied).abs() <= PHASE_MATCH_DEG {
        return PrintCheck::Consistent;
    }
    if wrap_deg(value.value - implied - 180.0).abs() <= PHASE_MATCH_DEG {
        // A positive modulus may carry the half turn in its phase; a negative amplitude may not.
        return if signed_series && negative {
            PrintCheck::HalfTurnTwice { implied_deg: implied }
        } else {
            PrintCheck::Consistent
        };
    }
    PrintCheck::Contradicts {
        implied: wrap_deg(implied),
        text: format!(
            "print inconsistency: the printed phase {}° is {:.1}° (modulo 180°) from the phase {:.3}° of the row's combination ({}) at J2000 from tab:propmod",
            value.printed,
            wrap_half_turn_deg(value.value - implied),
            wrap_deg(implied),
            value.row
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_their_ranges() {
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert!((wrap_deg(-406.39) - (-46.39)).abs() < 1e-9);
        assert!((wrap_half_turn_deg(179.5) - (-0.5)).abs() < 1e-12);
        assert_eq!(wrap_half_turn_deg(-90.0), 90.0);
    }
}
