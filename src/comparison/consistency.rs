//! Print consistency of the paper's term tables, from the paper's own numbers: a row named by
//! an integer combination k of the proper modes has the frequency Σ kᵢ ωᵢ and the phase at
//! J2000 Σ kᵢ φᵢ of `tab:propmod` (`equ:naff`; "the phases are consistent with the
//! frequencies, because they are contained in the proper modes"). A printed period or phase
//! that contradicts its printed combination is a print inconsistency of the paper; a negative
//! amplitude printed together with a phase that already holds the half turn ("a minus sign
//! means a phase shift of 180°", applied twice) is one too. So is a pair of sidebands c ± kφ
//! (k odd) of a phase-modulated carrier printed with one sign in a table without phases
//! ([`sideband_sign_checks`]). Apart from misprints, a pair of printed secular slopes can break
//! the law by which two satellites about an axisymmetric Saturn exchange e or I in the linear
//! secular regime ([`secular_exchange_checks`]): not a print inconsistency, but a cause for a deviation of
//! ours that keeps the law. This module only reads published numbers: it is part of the
//! comparison, never of a computation.

use super::policy::{FreeLibrationInPrint, PhaseModulated, SecularExchange};
use crate::key::{Column, ResultKey};
use crate::paper::published::{PublishedSet, PublishedTable, PublishedValue, SeriesKind};
use crate::units::{convert, Unit, DAYS_PER_JULIAN_YEAR};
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
    /// One of a pair of odd sidebands c ± kφ printed with the same sign where the paper's own
    /// modulation series makes them opposite: the amplitude is judged on its modulus.
    SidebandSigns { text: String },
    /// Not a misprint: the printed cell and its printed partner break, by more than their
    /// printed errors allow, the exchange law of two satellites about an axisymmetric Saturn
    /// that our ephemeris keeps ([`secular_exchange_checks`]). `implied` is the value the law gives from
    /// the printed partner, in the cell's unit.
    BreaksExchangeLaw { implied: f64, text: String },
    /// Not a misprint: the printed largest value and mean of the signal whose largest error
    /// this cell is, and their difference `excursion` (in the cell's unit), with which the
    /// judge weighs a free libration in the paper's run ([`printed_excursion_check`]).
    PrintedExcursion { excursion: f64, text: String },
}

impl PrintCheck {
    /// Whether the paper's own numbers contradict the print (a print inconsistency, counted in
    /// the scoreboard). A pair that breaks a law of the model class is not one.
    pub fn is_inconsistent(&self) -> bool {
        !matches!(
            self,
            PrintCheck::Consistent
                | PrintCheck::BreaksExchangeLaw { .. }
                | PrintCheck::PrintedExcursion { .. }
        )
    }
}

/// How the note of a phase judged modulo 180° ends (a negative amplitude printed with a phase
/// that already holds the half turn).
pub const MODULO_HALF_TURN_NOTE: &str = "judged modulo 180°";

/// The kinds of print inconsistency a comparison row carries (the flagged [`PrintCheck`]s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InconsistencyKind {
    /// [`PrintCheck::HalfTurnTwice`]: the phase is judged modulo 180°.
    HalfTurnTwice,
    /// [`PrintCheck::Contradicts`].
    Contradicts,
    /// [`PrintCheck::SidebandSigns`]: the amplitude is judged on its modulus.
    SidebandSigns,
    /// A number our computation gives once that the paper prints twice with different values
    /// ([`PrintInconsistency::printed_twice`]).
    PrintedTwice,
}

/// The opening of every note, after which each kind's own words follow.
const NOTE_OPENING: &str = "print inconsistency: ";

impl InconsistencyKind {
    /// The words that open the notes of each kind, after [`NOTE_OPENING`]: the notes are built
    /// in this module, and a note read back from a `results.json` is given its kind by them.
    const OPENINGS: [(InconsistencyKind, &'static str); 6] = [
        (
            InconsistencyKind::HalfTurnTwice,
            "negative amplitude printed with a phase that already holds the half turn",
        ),
        (InconsistencyKind::Contradicts, "the printed period "),
        (InconsistencyKind::Contradicts, "the printed phase "),
        (InconsistencyKind::Contradicts, "the even sideband "),
        (InconsistencyKind::SidebandSigns, "the sidebands "),
        (
            InconsistencyKind::PrintedTwice,
            "the paper prints the same quantity as ",
        ),
    ];

    /// The kind of a note built here, from its opening words.
    fn of_note(text: &str) -> Option<InconsistencyKind> {
        let words = text.strip_prefix(NOTE_OPENING)?;
        Self::OPENINGS
            .iter()
            .find(|(_, opening)| words.starts_with(opening))
            .map(|(kind, _)| *kind)
    }
}

/// A print inconsistency of the paper found in one cell, as its comparison row carries it: its
/// kind and the note that says it. `results.json` holds the note; reading it back gives the kind
/// again (an unknown note is an error).
#[derive(Debug, Clone, PartialEq)]
pub struct PrintInconsistency {
    pub kind: InconsistencyKind,
    pub text: String,
}

impl PrintInconsistency {
    /// The note of a cell whose number our computation gives once for several printed cells, when
    /// the `others` (each its print, unit and key) are printed otherwise, beyond the rounding of
    /// both prints.
    pub fn printed_twice(others: &[(&str, crate::units::Unit, &ResultKey)]) -> Self {
        let prints: Vec<String> = others
            .iter()
            .map(|(printed, unit, key)| format!("{printed} {unit} in {key}"))
            .collect();
        PrintInconsistency {
            kind: InconsistencyKind::PrintedTwice,
            text: format!(
                "{NOTE_OPENING}the paper prints the same quantity as {} (our computation gives these cells one number); each cell is judged against its own print",
                prints.join(" and as ")
            ),
        }
    }

    /// Whether the cell's phase is judged modulo 180°.
    pub fn is_modulo_half_turn(&self) -> bool {
        self.kind == InconsistencyKind::HalfTurnTwice
    }
}

impl std::fmt::Display for PrintInconsistency {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// A note that none of the kinds opens with.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("print inconsistency note `{0}` is not of a known kind")]
pub struct UnknownInconsistency(pub String);

impl std::str::FromStr for PrintInconsistency {
    type Err = UnknownInconsistency;
    fn from_str(text: &str) -> Result<Self, UnknownInconsistency> {
        let kind = InconsistencyKind::of_note(text).ok_or_else(|| UnknownInconsistency(text.to_string()))?;
        Ok(PrintInconsistency {
            kind,
            text: text.to_string(),
        })
    }
}

impl serde::Serialize for PrintInconsistency {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.text)
    }
}

impl<'de> serde::Deserialize<'de> for PrintInconsistency {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

impl PrintCheck {
    /// The print inconsistency this check flags in its cell, with its note (`None` for a
    /// consistent cell and for the checks that are not misprints).
    pub fn inconsistency(&self) -> Option<PrintInconsistency> {
        let (kind, text) = match self {
            PrintCheck::Consistent
            | PrintCheck::BreaksExchangeLaw { .. }
            | PrintCheck::PrintedExcursion { .. } => return None,
            PrintCheck::HalfTurnTwice { implied_deg } => (
                InconsistencyKind::HalfTurnTwice,
                format!(
                    "{NOTE_OPENING}negative amplitude printed with a phase that already holds the half turn (the combination's phase is {:.3}°); {MODULO_HALF_TURN_NOTE}",
                    wrap_deg(*implied_deg)
                ),
            ),
            PrintCheck::Contradicts { text, .. } => (InconsistencyKind::Contradicts, text.clone()),
            PrintCheck::SidebandSigns { text } => (InconsistencyKind::SidebandSigns, text.clone()),
        };
        Some(PrintInconsistency { kind, text })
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
                match &v.column {
                    Column::Frequency => {
                        modes.frequency.insert(v.row.clone(), v.value);
                    }
                    Column::Phase => {
                        modes.phase_deg.insert(v.row.clone(), v.value);
                    }
                    Column::Amplitude | Column::Period | Column::Named(_) => {}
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
    match &value.column {
        Column::Period => check_period(modes, table, value),
        Column::Phase => check_phase(modes, table, value),
        Column::Amplitude | Column::Frequency | Column::Named(_) => PrintCheck::Consistent,
    }
}

fn check_period(modes: &PrintedModes, table: &PublishedTable, value: &PublishedValue) -> PrintCheck {
    let Some(frequency) = modes.implied_frequency(table, value).filter(|f| *f != 0.0) else {
        return PrintCheck::Consistent;
    };
    let Some(printed_days) = convert(value.value, value.unit, Unit::Day) else {
        return PrintCheck::Consistent;
    };
    let printed_frequency = 2.0 * PI / printed_days * DAYS_PER_JULIAN_YEAR;
    let resolution = 2.0 * PI / PAPER_SPAN_YEARS;
    // The printed digits bound the frequency too: half a unit of the last digit of the period.
    let half_unit_days =
        convert(super::policy::printed_half_unit(value), value.unit, Unit::Day).unwrap_or(0.0);
    let printed_precision = printed_frequency.abs() * half_unit_days / printed_days.abs();
    if (printed_frequency - frequency).abs() <= FREQUENCY_MATCH_RESOLUTIONS * resolution + printed_precision {
        return PrintCheck::Consistent;
    }
    let implied_days = 2.0 * PI / frequency * DAYS_PER_JULIAN_YEAR;
    let implied = convert(implied_days, Unit::Day, value.unit).unwrap_or(implied_days);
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
        .find(|v| v.row == value.row && v.column == Column::Amplitude)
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

/// The multiplier of `phi` in a row, with whether every other multiplier is zero.
fn phi_multiplier(combination: &[String], k: &[i64]) -> Option<(i64, bool)> {
    let at = combination.iter().position(|name| name == "phi")?;
    let others_zero = k.iter().enumerate().all(|(i, ki)| i == at || *ki == 0);
    Some((*k.get(at)?, others_zero))
}

/// Why a printed series is not an odd modulation in φ (see [`sideband_sign_checks`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotOddModulation {
    #[error("it is not a term table")]
    NotTermTable,
    #[error("it is not a real sine or cosine series")]
    NotRealSeries,
    #[error("row `{0}` is not an integer combination")]
    NotCombination(String),
    #[error("it has no `phi` column")]
    NoPhi,
    #[error("row `{0}` is an even multiple of φ")]
    EvenMultiple(String),
    #[error("it prints no odd multiple of φ")]
    NoOddLine,
}

/// Why a `phase_modulated` declaration of the policy cannot be checked.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SidebandError {
    #[error("modulation table `{0}` is not published")]
    ModulationNotPublished(String),
    #[error("modulation table `{table}` cannot be used")]
    Modulation {
        table: String,
        #[source]
        why: NotOddModulation,
    },
    #[error("table `{0}` is not published")]
    TableNotPublished(String),
    #[error("table `{0}` is not a term table")]
    NotTermTable(String),
    #[error("table `{0}` prints phases: its signs are not phases")]
    PrintsPhases(String),
    #[error("table `{0}` has no `phi` column")]
    NoPhi(String),
}

/// Whether a printed series in φ makes the modulation of an angle an odd function of φ with
/// odd harmonics only, f(−φ) = −f(φ) and f(φ + π) = −f(φ): a sine series of the angle, or the
/// cosine series of a rate (its integral is a sine series), whose lines in φ alone are all odd
/// multiples of φ. Lines free of φ (a slower mode, `0,2` of tab:lambjan) multiply the carrier
/// separately and do not break the symmetry; lines of other carriers (λ − ϖ + kφ in a) are
/// not part of the modulation.
fn is_odd_modulation(table: &PublishedTable) -> Result<(), NotOddModulation> {
    let Some(combination) = table.combination.as_ref() else {
        return Err(NotOddModulation::NotTermTable);
    };
    if !matches!(table.series, Some(SeriesKind::Sine | SeriesKind::Cosine)) {
        return Err(NotOddModulation::NotRealSeries);
    }
    let mut odd_lines = 0;
    for value in table.values.iter().filter(|v| v.column == Column::Amplitude) {
        let k = value
            .combination_multipliers()
            .ok_or_else(|| NotOddModulation::NotCombination(value.row.clone()))?;
        let Some((phi, others_zero)) = phi_multiplier(combination, &k) else {
            return Err(NotOddModulation::NoPhi);
        };
        if phi == 0 || !others_zero {
            continue; // free of φ, or a line of another carrier
        }
        if phi % 2 == 0 {
            return Err(NotOddModulation::EvenMultiple(value.row.clone()));
        }
        odd_lines += 1;
    }
    if odd_lines == 0 {
        return Err(NotOddModulation::NoOddLine);
    }
    Ok(())
}

/// The amplitude cells of a term table with their integer combinations.
fn amplitude_rows(table: &PublishedTable) -> Vec<(&PublishedValue, Vec<i64>)> {
    table
        .values
        .iter()
        .filter(|v| v.column == Column::Amplitude)
        .filter_map(|v| v.combination_multipliers().map(|k| (v, k)))
        .collect()
}

/// The pairs of amplitudes c + kφ, c − kφ (k odd, c ≠ 0) of a table without phases that are
/// printed with the same sign, each pair once (k > 0 first).
fn same_sign_odd_sideband_pairs(
    table: &PublishedTable,
) -> Result<Vec<(&PublishedValue, &PublishedValue)>, SidebandError> {
    let label = &table.label;
    let combination = table
        .combination
        .as_ref()
        .ok_or_else(|| SidebandError::NotTermTable(label.clone()))?;
    if table.values.iter().any(|v| v.column == Column::Phase) {
        return Err(SidebandError::PrintsPhases(label.clone()));
    }
    let at = combination
        .iter()
        .position(|name| name == "phi")
        .ok_or_else(|| SidebandError::NoPhi(label.clone()))?;
    let amplitudes = amplitude_rows(table);
    let mut pairs = vec![];
    for (value, k) in &amplitudes {
        let phi = k[at];
        let carrier_free = k.iter().enumerate().all(|(i, ki)| i == at || *ki == 0);
        if carrier_free || phi <= 0 || phi % 2 == 0 {
            continue;
        }
        let mut mirror = k.clone();
        mirror[at] = -phi;
        if let Some((partner, _)) = amplitudes.iter().find(|(_, m)| *m == mirror) {
            if value.value.signum() == partner.value.signum() {
                pairs.push((*value, *partner));
            }
        }
    }
    Ok(pairs)
}

/// The sideband sign check. When the angle of a carrier c is modulated by f(φ), odd in φ with
/// odd harmonics only (`is_odd_modulation`), the line c + kφ of cos(c + f(φ)) (or of
/// exp i(c + f(φ))) has the real coefficient E_k + O_k, where E_k, the cosine coefficient of
/// cos f, is even in k and vanishes for odd k (cos f has period π), and O_k, the sine
/// coefficient of sin f, is odd in k and vanishes for even k. So the sidebands c + kφ and
/// c − kφ have opposite signs for odd k. In a table without phases, where the sign stands
/// for the phase relative to the combination's, a pair printed with one sign contradicts the
/// table's own modulation series: both of its amplitudes get [`PrintCheck::SidebandSigns`].
/// Rows of tables kept out of the declaration are not checked.
pub fn sideband_sign_checks(
    published: &PublishedSet,
    declared: &PhaseModulated,
) -> Result<Vec<(ResultKey, PrintCheck)>, SidebandError> {
    let modulation = published
        .table_of_label(&declared.modulation)
        .ok_or_else(|| SidebandError::ModulationNotPublished(declared.modulation.to_string()))?;
    is_odd_modulation(modulation).map_err(|why| SidebandError::Modulation {
        table: declared.modulation.to_string(),
        why,
    })?;
    let mut out = vec![];
    for label in &declared.tables {
        let table = published
            .table_of_label(label)
            .ok_or_else(|| SidebandError::TableNotPublished(label.to_string()))?;
        for (value, partner) in same_sign_odd_sideband_pairs(table)? {
            for (this, other) in [(value, partner), (partner, value)] {
                out.push((
                    this.key.clone(),
                    PrintCheck::SidebandSigns {
                        text: format!(
                            "print inconsistency: the sidebands {} and {} are printed with one sign ({} and {}), but with the odd modulation in φ of {} ({}) they have opposite signs; judged on the modulus",
                            this.row, other.row, this.printed, other.printed, declared.modulation, declared.reason
                        ),
                    },
                ));
            }
        }
    }
    Ok(out)
}

/// Samples of φ over one turn for the Fourier coefficients of a modulation: the mean over a
/// uniform grid is the trapezoidal rule, exact to rounding for the few harmonics printed.
const MODULATION_SAMPLES: usize = 4096;

/// The modulation f(φ) = Σ A_j sin(jφ) of an angle from its printed sine series in φ (the rows
/// in φ alone; rows of other modes are left out).
fn sine_modulation(table: &PublishedTable) -> Option<Vec<(i64, f64)>> {
    if table.series != Some(SeriesKind::Sine) {
        return None;
    }
    let combination = table.combination.as_ref()?;
    let harmonics: Vec<(i64, f64)> = table
        .values
        .iter()
        .filter(|v| v.column == Column::Amplitude)
        .filter_map(|v| {
            let k = v.combination_multipliers()?;
            let (phi, others_zero) = phi_multiplier(combination, &k)?;
            (phi != 0 && others_zero).then_some((phi, v.value))
        })
        .collect();
    (!harmonics.is_empty()).then_some(harmonics)
}

/// The real part of c_k / c_0, where c_k = (1/2π) ∫ exp(i(f(φ) − kφ)) dφ are the lines of
/// exp(i f(φ)) for the modulation f: a carrier c modulated by f has its line c + kφ equal to its
/// line c times this ratio.
pub fn sideband_ratio(modulation: &[(i64, f64)], k: i64) -> f64 {
    let line = |k: i64| {
        let (mut re, mut im) = (0.0, 0.0);
        for j in 0..MODULATION_SAMPLES {
            let phi = 2.0 * PI * j as f64 / MODULATION_SAMPLES as f64;
            let f: f64 = modulation.iter().map(|(m, a)| a * (*m as f64 * phi).sin()).sum();
            let arg = f - k as f64 * phi;
            re += arg.cos();
            im += arg.sin();
        }
        (re, im)
    };
    let ((re_k, im_k), (re_0, im_0)) = (line(k), line(0));
    (re_k * re_0 + im_k * im_0) / (re_0 * re_0 + im_0 * im_0)
}

/// The sign check of the even sidebands c + kφ (k even, k ≠ 0) of a table without phases,
/// computed from the paper's own numbers: with the carrier's angle modulated by the printed sine
/// series f(φ) of `declared.modulation`, the line c + kφ is the printed line c times
/// Re(c_k / c_0) ([`sideband_ratio`]). For even k this does not depend on the sign of f (c_−k =
/// c_k and f → −f maps c_k to c_−k), so it holds even where the printed signs of f and of the
/// semi-major axis disagree. A printed even sideband whose sign is not the predicted one gets
/// [`PrintCheck::Contradicts`] with the predicted line as the value the paper's numbers imply.
/// Declarations whose modulation is not a sine series in φ have no such check.
pub fn even_sideband_sign_checks(
    published: &PublishedSet,
    declared: &PhaseModulated,
) -> Vec<(ResultKey, PrintCheck)> {
    let Some(modulation) = published
        .table_of_label(&declared.modulation)
        .and_then(sine_modulation)
    else {
        return vec![];
    };
    let mut out = vec![];
    for table in declared
        .tables
        .iter()
        .filter_map(|label| published.table_of_label(label))
    {
        let Some(combination) = table.combination.as_ref() else {
            continue;
        };
        let Some(at) = combination.iter().position(|name| name == "phi") else {
            continue;
        };
        let amplitudes = amplitude_rows(table);
        for (value, k) in &amplitudes {
            let phi = k[at];
            let carrier_free = k.iter().enumerate().all(|(i, ki)| i == at || *ki == 0);
            if phi == 0 || phi % 2 != 0 || carrier_free {
                continue;
            }
            let mut carrier_row = k.clone();
            carrier_row[at] = 0;
            let Some((carrier, _)) = amplitudes.iter().find(|(_, m)| *m == carrier_row) else {
                continue;
            };
            let ratio = sideband_ratio(&modulation, phi);
            let predicted = carrier.value * ratio;
            if predicted.signum() == value.value.signum() {
                continue;
            }
            out.push((
                value.key.clone(),
                PrintCheck::Contradicts {
                    implied: predicted,
                    text: format!(
                        "print inconsistency: the even sideband {} is printed {}, but the carrier {} ({}) modulated by the printed series in φ of {} ({}) gives {} × {:.5} = {}",
                        value.row,
                        value.printed,
                        carrier.row,
                        carrier.printed,
                        declared.modulation,
                        declared.reason,
                        carrier.printed,
                        ratio,
                        crate::units::format_number(predicted)
                    ),
                },
            ));
        }
    }
    out
}

/// The law m_J X_J Ẋ_J + m_E X_E Ẋ_E = 0 applied to printed numbers: the slope of body `b`
/// that the printed slope of the other body implies, with the printed mass ratio
/// μ = m_J/m_E and values X (index 0 Janus, 1 Epimetheus).
pub fn exchange_implied_slope(mass_ratio: f64, values: [f64; 2], slopes: [f64; 2], b: usize) -> f64 {
    let weights = [mass_ratio * values[0], values[1]];
    -weights[1 - b] * slopes[1 - b] / weights[b]
}

/// Two satellites about an axisymmetric Saturn exchange e and I so that the pair's z angular
/// momentum is kept; at second order in e and I, and as long as the e and I exchanges do not
/// mix (the linear secular regime), m_J X_J Ẋ_J + m_E X_E Ẋ_E = 0 for X = e and for X = I
/// separately. When the printed slopes break this by more than `significance_sigma` of their
/// printed errors, each slope cell gets [`PrintCheck::BreaksExchangeLaw`] with the value the law
/// gives from its printed partner. Reads published numbers only.
pub fn secular_exchange_checks(
    published: &PublishedSet,
    declared: &SecularExchange,
) -> Result<Vec<(ResultKey, PrintCheck)>, String> {
    let get = |key: &ResultKey| {
        published
            .get(key)
            .ok_or_else(|| format!("`{key}` is not published"))
    };
    let mass_ratio = get(&declared.mass_ratio)?.value;
    let value_cells = [get(&declared.values[0])?, get(&declared.values[1])?];
    let slope_cells = [get(&declared.slopes[0])?, get(&declared.slopes[1])?];
    for pair in [value_cells, slope_cells] {
        if pair[0].unit != pair[1].unit {
            return Err(format!(
                "`{}` ({}) and `{}` ({}) must share a unit",
                pair[0].key, pair[0].unit, pair[1].key, pair[1].unit
            ));
        }
    }
    let values = [value_cells[0].value, value_cells[1].value];
    let slopes = [slope_cells[0].value, slope_cells[1].value];
    if values.iter().chain(&slopes).any(|v| *v == 0.0) || mass_ratio <= 0.0 {
        return Err("the exchange law needs a positive mass ratio and non-zero values and slopes".into());
    }
    let relative_sigma = |cell: &PublishedValue| {
        cell.sigma
            .map(|s| (s / cell.value).abs())
            .ok_or_else(|| format!("`{}` has no printed error bar", cell.key))
    };
    let residual_sigma = relative_sigma(slope_cells[0])?.hypot(relative_sigma(slope_cells[1])?);
    let mut out = vec![];
    for b in 0..2 {
        let implied = exchange_implied_slope(mass_ratio, values, slopes, b);
        let residual = slopes[b] / implied - 1.0;
        let significance = residual.abs() / residual_sigma;
        if significance <= declared.significance_sigma {
            continue;
        }
        let cell = slope_cells[b];
        let partner = slope_cells[1 - b];
        out.push((
            cell.key.clone(),
            PrintCheck::BreaksExchangeLaw {
                implied,
                text: format!(
                    "the printed slopes of {q} break the exchange m_J {q}_J d{q}_J/dt + m_E {q}_E d{q}_E/dt = 0 by {:+.2} % ({significance:.1} σ of their printed errors), with the paper's mass ratio {} and {q} at J2000: from the printed {} ({} {}) the law gives {} {}; {}",
                    100.0 * residual,
                    mass_ratio,
                    partner.key,
                    crate::units::format_number(partner.value),
                    partner.unit,
                    crate::units::format_number(implied),
                    cell.unit,
                    declared.reason,
                    q = declared.quantity,
                ),
            },
        ));
    }
    Ok(out)
}

/// The excursion the paper prints for the signal of a `tab:err` error cell: its printed largest
/// value minus its printed mean, as a [`PrintCheck::PrintedExcursion`] of the error cell. The
/// three cells must share a unit. Reads published numbers only.
pub fn printed_excursion_check(
    published: &PublishedSet,
    declared: &FreeLibrationInPrint,
) -> Result<(ResultKey, PrintCheck), String> {
    let get = |key: &ResultKey| {
        published
            .get(key)
            .ok_or_else(|| format!("`{key}` is not published"))
    };
    let (error, maximum, mean) = (
        get(&declared.error)?,
        get(&declared.maximum)?,
        get(&declared.mean)?,
    );
    for other in [maximum, mean] {
        if other.unit != error.unit {
            return Err(format!(
                "`{}` ({}) and `{}` ({}) must share a unit",
                other.key, other.unit, error.key, error.unit
            ));
        }
    }
    let excursion = maximum.value - mean.value;
    Ok((
        error.key.clone(),
        PrintCheck::PrintedExcursion {
            excursion,
            text: format!(
                "the paper prints the largest value {} {unit} ({}) and the mean {} {unit} ({}): an excursion of {} {unit}; {}",
                maximum.printed,
                maximum.key,
                mean.printed,
                mean.key,
                crate::units::format_number(excursion),
                declared.reason,
                unit = error.unit,
            ),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::key::Label;

    #[test]
    fn exchange_law_keeps_the_weighted_sum_zero() {
        let (mu, values, slopes) = (3.6, [9.9, 21.2], [-9.3e-4, 1.5e-3]);
        for b in 0..2 {
            let mut s = slopes;
            s[b] = exchange_implied_slope(mu, values, slopes, b);
            let sum = mu * values[0] * s[0] + values[1] * s[1];
            assert!(sum.abs() < 1e-15, "body {b}: {sum}");
        }
        // Epimetheus (the lighter) must move more: |dX_E/dt| = μ X_J/X_E |dX_J/dt|.
        let e = exchange_implied_slope(mu, values, slopes, 1);
        assert!((e - 3.6 * 9.9 * 9.3e-4 / 21.2).abs() < 1e-15);
    }

    #[test]
    fn angles_wrap_into_their_ranges() {
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert!((wrap_deg(-406.39) - (-46.39)).abs() < 1e-9);
        assert!((wrap_half_turn_deg(179.5) - (-0.5)).abs() < 1e-12);
        assert_eq!(wrap_half_turn_deg(-90.0), 90.0);
    }
    fn amplitude(label: &str, row: &str, value: f64) -> PublishedValue {
        PublishedValue {
            key: Label::new(label).key(row, Column::Amplitude),
            topic: None,
            row: row.into(),
            column: Column::Amplitude,
            value,
            unit: Unit::Km,
            printed: format!("{value}"),
            exponent: None,
            n: None,
            sigma: None,
            plus: None,
            minus: None,
            approx: false,
            bound: None,
            context: None,
            bar: None,
        }
    }

    fn term_table(
        label: &str,
        series: SeriesKind,
        combination: &[&str],
        rows: &[(&str, f64)],
    ) -> PublishedTable {
        PublishedTable {
            label: label.into(),
            title: label.into(),
            series: Some(series),
            combination: Some(combination.iter().map(|c| c.to_string()).collect()),
            values: rows.iter().map(|(r, v)| amplitude(label, r, *v)).collect(),
            source_file: Default::default(),
        }
    }

    /// The derivation behind the check: the Fourier lines in φ of exp i f(φ), for f odd with odd
    /// harmonics only, are real, and c₋ₖ = −cₖ for odd k, c₋ₖ = cₖ for even k.
    #[test]
    fn odd_modulation_gives_antisymmetric_odd_sidebands() {
        let f = |phi: f64| 0.55346 * phi.sin() - 0.06351 * (3.0 * phi).sin() + 0.02017 * (5.0 * phi).sin();
        let n = 4096;
        let line = |k: i64| {
            let (mut re, mut im) = (0.0, 0.0);
            for j in 0..n {
                let phi = 2.0 * PI * j as f64 / n as f64;
                let arg = f(phi) - k as f64 * phi;
                re += arg.cos() / n as f64;
                im += arg.sin() / n as f64;
            }
            (re, im)
        };
        for k in 1..=5 {
            let (plus, minus) = (line(k), line(-k));
            assert!(plus.1.abs() < 1e-12 && minus.1.abs() < 1e-12, "lines are real");
            let expected = if k % 2 == 1 { -plus.0 } else { plus.0 };
            assert!((minus.0 - expected).abs() < 1e-12, "k = {k}: {plus:?} {minus:?}");
        }
        // The first pair has the Bessel size J1(β) for the leading term alone (β = 0.55346).
        assert!((line(1).0 - 0.2616).abs() < 0.01, "{:?}", line(1));
    }

    /// The even sidebands of a modulated carrier do not depend on the sign of the modulation,
    /// and a Bessel limit holds for a single harmonic: c_k/c_0 = J_k(β)/J_0(β).
    #[test]
    fn even_sideband_ratios_are_even_in_the_modulation() {
        let f = [(1, 1.99423), (3, -0.22886), (5, 0.07271)];
        let minus_f: Vec<(i64, f64)> = f.iter().map(|(k, a)| (*k, -a)).collect();
        for k in [2, 4, -2] {
            assert!((sideband_ratio(&f, k) - sideband_ratio(&minus_f, k)).abs() < 1e-12);
        }
        // J2(0.5)/J0(0.5) = 0.030604/0.938470.
        let single = [(1, 0.5)];
        assert!((sideband_ratio(&single, 2) - 0.030604 / 0.938470).abs() < 1e-5);
        assert!((sideband_ratio(&single, 1) - 0.242268 / 0.938470).abs() < 1e-5);
    }

    #[test]
    fn odd_modulation_tables_are_recognised() {
        let lambda = term_table(
            "tab:lamb",
            SeriesKind::Sine,
            &["phi", "omega"],
            &[("1,0", 0.55), ("3,0", -0.06), ("0,2", 0.008)],
        );
        assert!(is_odd_modulation(&lambda).is_ok());
        let even = term_table(
            "tab:lamb",
            SeriesKind::Sine,
            &["phi", "omega"],
            &[("1,0", 0.5), ("2,0", 0.1)],
        );
        assert!(is_odd_modulation(&even)
            .unwrap_err()
            .to_string()
            .contains("even multiple"));
        let rate = term_table(
            "tab:sma",
            SeriesKind::Cosine,
            &["lambda", "phi", "varpi"],
            &[("0,1,0", 13.0), ("0,3,0", -4.5), ("1,2,-1", 0.36)],
        );
        assert!(
            is_odd_modulation(&rate).is_ok(),
            "lines of another carrier are not the modulation"
        );
        let complex = PublishedTable {
            series: Some(SeriesKind::Complex),
            ..rate
        };
        assert!(is_odd_modulation(&complex).is_err());
    }

    #[test]
    fn only_odd_pairs_printed_with_one_sign_are_flagged() {
        let table = term_table(
            "tab:sma",
            SeriesKind::Cosine,
            &["lambda", "phi", "varpi"],
            &[
                ("1,0,-1", 7.4),
                ("1,1,-1", 2.1),
                ("1,-1,-1", 2.1), // odd, one sign: flagged
                ("1,3,-1", 0.2),
                ("1,-3,-1", -0.2), // odd, opposite signs: consistent
                ("1,2,-1", 0.36),
                ("1,-2,-1", 0.36), // even: same signs expected
                ("0,1,0", 13.0),   // the modulation itself, no carrier
                ("1,5,-1", 0.05),  // no partner printed
            ],
        );
        let pairs = same_sign_odd_sideband_pairs(&table).unwrap();
        let rows: Vec<(&str, &str)> = pairs
            .iter()
            .map(|(a, b)| (a.row.as_str(), b.row.as_str()))
            .collect();
        assert_eq!(rows, vec![("1,1,-1", "1,-1,-1")]);
        let mut with_phases = table.clone();
        with_phases.values.push(PublishedValue {
            column: "phase".into(),
            ..amplitude("tab:sma", "1,0,-1", 10.0)
        });
        assert!(same_sign_odd_sideband_pairs(&with_phases).is_err());
    }
}
