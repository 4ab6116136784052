//! The one judgement of a regenerated value against its published counterpart: a status
//! (`reproduced`, `deviates`, `missing`, `quoted`) and, for anything but a reproduced value,
//! a typed reason. Status and reason follow from the value, the published cell, its tolerance
//! (`comparison::policy`) and the print checks (`comparison::consistency`) alone, so a
//! `results.json` read back is judged exactly as a fresh run.

use super::consistency::{wrap_deg, wrap_half_turn_deg, PrintCheck, PrintInconsistency};
use super::policy::Tolerance;
use super::provenance::Provenance;
use crate::key::{Column, ResultKey};
use crate::paper::artifact::Explanation;
use crate::paper::published::{PublishedValue, ToleranceClass};
use crate::units::Unit;
use serde::{Deserialize, Serialize};

/// Verdict of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Reproduced,
    Deviates,
    Missing,
    /// A number the paper quotes from another work, which nothing here computes.
    Quoted,
}

impl Status {
    /// Every status, in the order of the scoreboards.
    pub const ALL: [Status; 4] = [
        Status::Reproduced,
        Status::Deviates,
        Status::Missing,
        Status::Quoted,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::Deviates => "deviates",
            Status::Missing => "missing",
            Status::Quoted => "quoted",
        }
    }
}

/// Why a value is not simply reproduced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reason {
    /// The section wrote the cause, which accounts for deviations up to `covers_rel`.
    Written { text: String, covers_rel: f64 },
    /// The printed cell contradicts the paper's own numbers, and our value is what they imply.
    PrintInconsistency { text: String },
    /// The printed cell and its printed partner break a law of the two-satellite problem that
    /// our model keeps; ours is within tolerance of the value the law gives from the partner.
    PublishedBreaksLaw { text: String },
    /// The printed error of a representation holds a free libration that the paper's printed
    /// excursion of the signal implies and that our damped run does not hold; with that free
    /// libration added (at the response our section measured), ours is within tolerance.
    FreeLibrationInPrint { text: String },
    /// The deviation is that of another printed cell carried through a sensitivity measured in
    /// the run: what is left once it is removed lies within tolerance.
    Propagated { text: String },
    /// Outside tolerance, and no written cause accounts for the deviation.
    Unexplained { text: String },
    /// Not regenerated; the section that owns the cell says why.
    NotRegenerated { text: String },
    /// Quoted by the paper from another work, named here.
    QuotedFrom { source: String },
}

impl Reason {
    pub fn text(&self) -> &str {
        match self {
            Reason::Written { text, .. }
            | Reason::PrintInconsistency { text }
            | Reason::PublishedBreaksLaw { text }
            | Reason::FreeLibrationInPrint { text }
            | Reason::Propagated { text }
            | Reason::Unexplained { text }
            | Reason::NotRegenerated { text } => text,
            Reason::QuotedFrom { source } => source,
        }
    }

    /// Whether the reason is a cause (anything but `Unexplained`).
    pub fn is_cause(&self) -> bool {
        !matches!(self, Reason::Unexplained { .. })
    }
}

/// One row of the comparison and of `results.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparisonRow {
    pub key: ResultKey,
    /// Regenerated value, converted to the published value's unit.
    pub value: Option<f64>,
    pub unit: Unit,
    pub published: f64,
    /// value − published (for phases: wrapped, and modulo 180° where the paper prints the half
    /// turn twice).
    pub abs_dev: Option<f64>,
    pub rel_dev: Option<f64>,
    /// The policy rule that judged the cell.
    pub rule: String,
    /// Human-readable tolerance.
    pub tolerance: String,
    pub class: ToleranceClass,
    pub status: Status,
    pub reason: Option<Reason>,
    /// A print inconsistency of the paper found in this cell (also when it is reproduced).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub print_inconsistency: Option<PrintInconsistency>,
    /// The cause the section wrote for a deviation of this value, whether or not it applies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explanation: Option<Explanation>,
    /// Where the regenerated number comes from (the scoreboard's headline counts only the
    /// independent ones).
    #[serde(default)]
    pub provenance: Provenance,
    /// For a deviation without a cause that `data/known-deviations.toml` lists at this value:
    /// what was tried.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub known_unexplained: Option<String>,
    /// For an amplitude judged on its modulus (a print whose sign the paper's own numbers
    /// contradict): the signed deviation value − published, beside the relaxed `abs_dev`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signed_abs_dev: Option<f64>,
    /// The relative change the rounding of the printed inputs makes to this value, measured by
    /// its section and added to the tolerance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input_rounding_rel: Option<f64>,
    /// The relative change that moving the window of the analysed run makes to this value,
    /// measured by its section and added to the tolerance beside the input rounding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis_window_rel: Option<f64>,
}

impl ComparisonRow {
    /// Whether the row deviates (or is missing) without a cause.
    pub fn is_unexplained(&self) -> bool {
        matches!(self.status, Status::Deviates | Status::Missing)
            && !self.reason.as_ref().is_some_and(Reason::is_cause)
    }

    /// Whether `report --check` fails on this row: a judged value (`must` or `should`) that
    /// deviates without a cause, or that is missing without its section saying why, unless the
    /// known deviations list it at its present value.
    pub fn fails_check(&self) -> bool {
        self.class != ToleranceClass::Info && self.is_unexplained() && self.known_unexplained.is_none()
    }
}

/// What the comparison knows of one published cell.
#[derive(Debug, Clone, Copy)]
pub struct Cell<'a> {
    pub published: &'a PublishedValue,
    pub tolerance: &'a Tolerance,
    pub print_check: &'a PrintCheck,
}

/// What was regenerated for a cell.
#[derive(Debug, Clone, Copy)]
pub enum Regenerated<'a> {
    /// The value in the published unit, with the section's explanation if it wrote one.
    Value {
        value: f64,
        explanation: Option<&'a Explanation>,
        /// The relative change the rounding of the printed inputs makes, measured by the section.
        input_rounding_rel: Option<f64>,
        /// The relative change that moving the analysed window makes, measured by the section.
        analysis_window_rel: Option<f64>,
    },
    /// Not regenerated: the section's declared reason (or none).
    NotRegenerated { reason: Option<&'a str> },
    /// Quoted from another work.
    Quoted { source: &'a str },
}

pub use super::consistency::MODULO_HALF_TURN_NOTE;

fn row_skeleton(cell: &Cell<'_>) -> ComparisonRow {
    let p = cell.published;
    ComparisonRow {
        key: p.key.clone(),
        value: None,
        unit: p.unit,
        published: p.value,
        abs_dev: None,
        rel_dev: None,
        rule: cell.tolerance.rule.clone(),
        tolerance: cell.tolerance.describe(p.unit),
        class: cell.tolerance.class,
        status: Status::Missing,
        reason: None,
        print_inconsistency: cell.print_check.inconsistency(),
        explanation: None,
        provenance: Provenance::Independent,
        known_unexplained: None,
        signed_abs_dev: None,
        input_rounding_rel: None,
        analysis_window_rel: None,
    }
}

fn percent(x: f64) -> String {
    format!("{:.3} %", 100.0 * x)
}

/// The value the exchange law gives for the cell from its printed partner, and the law's note,
/// when the cell has one and ours is within the cell's tolerance of it.
fn law_implied_accepts(cell: &Cell<'_>, value: f64) -> Option<(f64, String)> {
    match cell.print_check {
        PrintCheck::BreaksExchangeLaw { implied, text }
            if cell.tolerance.accepts_distance(*implied, value - implied) =>
        {
            Some((*implied, text.clone()))
        }
        _ => None,
    }
}

/// The cause of a deviating error cell whose printed excursion implies a free libration: the
/// free amplitude A that brings our excursion to the printed one (through the response our
/// section measured), and ours with A added, when that is within the cell's tolerance.
fn free_libration_accepts(cell: &Cell<'_>, value: f64, explanation: Option<&Explanation>) -> Option<String> {
    let PrintCheck::PrintedExcursion { excursion, text } = cell.print_check else {
        return None;
    };
    let response = explanation?.free_libration?;
    let unit = cell.published.unit;
    let in_published_unit = |x: f64| crate::units::convert(x, response.unit, unit);
    let amplitude =
        response.amplitude_for_excursion(crate::units::convert(*excursion, unit, response.unit)?)?;
    let with_free = value + in_published_unit(response.value_per_amplitude * amplitude)?;
    cell.tolerance
        .accepts_distance(cell.published.value, with_free - cell.published.value)
        .then(|| {
            format!(
                "{text}. Our excursion is {:.4} {ru}; a free libration of {:.4} {ru} would raise it to the printed one (at the measured {:.3} per unit of free amplitude) and our error, at {:.3} per unit, to {:.4} {unit}, within tolerance of the printed {} {unit}: the printed error holds a free libration that our damped run leaves out.",
                response.excursion,
                amplitude,
                response.excursion_per_amplitude,
                response.value_per_amplitude,
                with_free,
                cell.published.printed,
                ru = response.unit,
            )
        })
}

/// The regenerated value with its explanation, the value and its measured allowances recorded on
/// the row; `None` for a cell without one (quoted, or not regenerated), whose row is then complete.
fn regenerated_value<'a>(
    row: &mut ComparisonRow,
    regenerated: Regenerated<'a>,
) -> Option<(f64, Option<&'a Explanation>)> {
    match regenerated {
        Regenerated::Quoted { source } => {
            row.status = Status::Quoted;
            row.reason = Some(Reason::QuotedFrom {
                source: source.to_string(),
            });
            None
        }
        Regenerated::NotRegenerated { reason } => {
            row.status = Status::Missing;
            row.reason = Some(match reason {
                Some(text) => Reason::NotRegenerated {
                    text: text.to_string(),
                },
                None => Reason::Unexplained {
                    text: "not regenerated, and no section says why".into(),
                },
            });
            None
        }
        Regenerated::Value {
            value,
            explanation,
            input_rounding_rel,
            analysis_window_rel,
        } => {
            row.input_rounding_rel = input_rounding_rel;
            row.analysis_window_rel = analysis_window_rel;
            if let Some(a) = input_rounding_rel {
                row.tolerance = format!("{} + input rounding {} (measured)", row.tolerance, percent(a));
            }
            if let Some(a) = analysis_window_rel {
                row.tolerance = format!("{} + analysis window {} (measured)", row.tolerance, percent(a));
            }
            row.value = Some(value);
            Some((value, explanation))
        }
    }
}

/// The signed distance of `value` to the print that the tolerance judges: phases wrapped (modulo
/// a half turn where the print holds the half turn twice), the modulus of an amplitude whose sign
/// the paper's own modulation series contradicts.
fn judged_distance(cell: &Cell<'_>, value: f64) -> f64 {
    let p = cell.published;
    let half_turn = matches!(cell.print_check, PrintCheck::HalfTurnTwice { .. });
    let sideband = matches!(cell.print_check, PrintCheck::SidebandSigns { .. });
    match &p.column {
        Column::Phase if half_turn => wrap_half_turn_deg(value - p.value),
        Column::Phase => wrap_deg(value - p.value),
        // The paper's sign contradicts its own modulation series: the modulus is judged.
        Column::Amplitude if sideband => value.abs() - p.value.abs(),
        Column::Amplitude | Column::Period | Column::Frequency | Column::Named(_) => value - p.value,
    }
}

/// The distance beyond the measured allowances of the row (input rounding and analysis window),
/// which move the value by up to a·|p| together.
fn beyond_measured_allowances(row: &ComparisonRow, published: f64, distance: f64) -> f64 {
    let allowance_rel = row.input_rounding_rel.unwrap_or(0.0) + row.analysis_window_rel.unwrap_or(0.0);
    distance.signum() * (distance.abs() - allowance_rel * published.abs()).max(0.0)
}

/// The print inconsistency that accepts a deviating value: the paper's own numbers imply another
/// value for the cell, and ours is within tolerance of that one.
fn contradicted_print_accepts(cell: &Cell<'_>, value: f64) -> Option<Reason> {
    let PrintCheck::Contradicts { implied, text } = cell.print_check else {
        return None;
    };
    let to_implied = if matches!(cell.published.column, Column::Phase) {
        wrap_half_turn_deg(value - implied)
    } else {
        value - implied
    };
    cell.tolerance
        .accepts_distance(*implied, to_implied)
        .then(|| Reason::PrintInconsistency {
            text: format!("{text}; ours agrees with the latter"),
        })
}

/// Why a value deviates: a written cause that covers it, a free libration the print holds, a
/// printed pair that breaks the exchange law, or unexplained (with what the section remarked).
fn deviation_reason(cell: &Cell<'_>, value: f64, relative: f64, explanation: Option<&Explanation>) -> Reason {
    let p = cell.published;
    let law = law_implied_accepts(cell, value);
    let free_libration = free_libration_accepts(cell, value, explanation);
    match (explanation, law, free_libration) {
        (Some(e), _, _) if e.covers(value, p.value, relative, cell.tolerance.printed_half_unit) => {
            Reason::Written {
                text: e.text.clone(),
                covers_rel: e.covers_rel,
            }
        }
        (_, None, Some(text)) => Reason::FreeLibrationInPrint { text },
        (_, Some((implied, text)), _) => Reason::PublishedBreaksLaw {
            text: format!(
                "{text}. Ours is {} from that value, within tolerance: the deviation is the printed pair's departure from the law",
                percent((value - implied) / implied.abs())
            ),
        },
        (Some(e), None, None) => Reason::Unexplained {
            text: match e.other_reading_ratio {
                Some(ratio) => format!(
                    "outside tolerance by {}; the written cause covers a printed value between ours and the other reading, {}, only ({})",
                    percent(relative),
                    value * ratio,
                    e.text
                ),
                None if e.covers_rel == 0.0 => format!(
                    "outside tolerance ({} off); no cause found (the section remarks: {})",
                    percent(relative),
                    e.text
                ),
                None => format!(
                    "outside tolerance by {}; the written cause accounts for up to {} only ({})",
                    percent(relative),
                    percent(e.covers_rel),
                    e.text
                ),
            },
        },
        (None, None, None) => Reason::Unexplained {
            text: format!("outside tolerance ({} off); no cause written", percent(relative)),
        },
    }
}

/// The one judgement (see the module header).
pub fn judge(cell: &Cell<'_>, regenerated: Regenerated<'_>) -> ComparisonRow {
    let p = cell.published;
    let mut row = row_skeleton(cell);
    let Some((value, explanation)) = regenerated_value(&mut row, regenerated) else {
        return row;
    };
    if !value.is_finite() {
        row.status = Status::Deviates;
        row.reason = Some(Reason::Unexplained {
            text: format!("the regenerated value is not a finite number ({value})"),
        });
        return row;
    }
    let distance = judged_distance(cell, value);
    row.abs_dev = Some(distance);
    let sideband_modulus =
        matches!(cell.print_check, PrintCheck::SidebandSigns { .. }) && matches!(p.column, Column::Amplitude);
    if sideband_modulus {
        row.signed_abs_dev = Some(value - p.value);
    }
    row.rel_dev = (p.value != 0.0).then(|| distance / p.value.abs());
    if cell
        .tolerance
        .accepts_distance(p.value, beyond_measured_allowances(&row, p.value, distance))
    {
        row.status = Status::Reproduced;
        return row;
    }
    if let Some(reason) = contradicted_print_accepts(cell, value) {
        // The paper's own numbers say what the cell should hold: judged against that, flagged.
        row.status = Status::Reproduced;
        row.reason = Some(reason);
        return row;
    }
    row.status = Status::Deviates;
    let relative = row.rel_dev.map_or(f64::INFINITY, f64::abs);
    row.reason = Some(deviation_reason(cell, value, relative, explanation));
    row
}
