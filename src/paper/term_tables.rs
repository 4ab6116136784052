//! Quasi-periodic term tables as the paper prints them: each term of a frequency analysis
//! (`equ:naff`) named by its integer combination of the proper modes (`tab:propmod`), its
//! amplitude signed and its phase folded in the table's series convention (sine, cosine or
//! complex exponential), and its period in days.
//!
//! The name of a term is decided by its frequency alone (within a fraction of the spectral
//! resolution); the phase predicted by the combination only chooses the sign of the printed
//! amplitude (`fold_to_convention`), as in the paper's tables, where "a minus sign means a
//! phase shift of 180°".

use crate::key::{Column, Label};
use crate::naff::combination::{fold_to_convention, CombinationSpace, Fundamental, SeriesConvention};
use crate::naff::Spectrum;
use crate::paper::artifact::{RegeneratedValue, TableRows};
use crate::units::{Unit, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use std::f64::consts::PI;

/// A term of a spectrum, named and written in a table's convention.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedTerm {
    /// Rank by decreasing modulus (1 = strongest).
    pub rank: usize,
    /// Integer combination in the order of the fundamentals; `None` if no combination within
    /// the bounds matches the frequency.
    pub combination: Option<Vec<i32>>,
    /// Observed frequency (rad/y).
    pub frequency_rad_per_year: f64,
    /// Modulus of the term in the spectrum's unit (before `scale`).
    pub modulus: f64,
    /// Amplitude signed in the convention, times the table's scale (table unit).
    pub amplitude: f64,
    /// Phase at the spectrum's epoch in the convention (deg), folded with the sign.
    pub phase_deg: f64,
    /// Period 2π/ω (days; negative for negative frequencies, infinite for the constant).
    pub period_days: f64,
}

impl NamedTerm {
    /// The combination written as in the published keys, e.g. "1,-1,-1".
    pub fn combination_key(&self) -> Option<String> {
        self.combination
            .as_ref()
            .map(|k| k.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(","))
    }
}

/// How a term table prints and keys its terms: the orbital-element tables of section 2 (and
/// the supplemental ones) carry no phase column; the output tables of section 3 carry the phase
/// at J2000 beside each periodic term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TermTableStyle {
    /// N, combination, frequency, amplitude, period; an unidentified term shows its modulus.
    Elements,
    /// N, combination, frequency, amplitude, phase, period (∞ for the constant).
    Outputs,
}

impl TermTableStyle {
    /// The printed row of `term` (`combination` written in full, `None` if unidentified).
    fn row(self, term: &NamedTerm, combination: Option<&str>) -> Vec<String> {
        let t = term;
        match (self, combination) {
            (TermTableStyle::Elements, None) => vec![
                t.rank.to_string(),
                "unidentified".into(),
                format!("{:.6}", t.frequency_rad_per_year),
                format!("{:.6e}", t.modulus),
                String::new(),
            ],
            (TermTableStyle::Elements, Some(combo)) => vec![
                t.rank.to_string(),
                combo.to_string(),
                format!("{:.7}", t.frequency_rad_per_year),
                format!("{:.6}", t.amplitude),
                format!("{:.5}", t.period_days),
            ],
            (TermTableStyle::Outputs, combo) => vec![
                t.rank.to_string(),
                combo.unwrap_or("unidentified").to_string(),
                format!("{:.6}", t.frequency_rad_per_year),
                format!("{:.6}", t.amplitude),
                format!("{:.3}", t.phase_deg),
                if t.period_days.is_finite() {
                    format!("{:.5}", t.period_days)
                } else {
                    "∞".into()
                },
            ],
        }
    }

    /// The keyed values of the term named `combination`: its amplitude, and for a periodic term
    /// its period (and, in the output tables, its phase).
    fn values(
        self,
        label: &Label,
        combination: &str,
        t: &NamedTerm,
        amplitude_unit: Unit,
    ) -> Vec<RegeneratedValue> {
        let mut values = vec![RegeneratedValue::new(
            label.key(combination, Column::Amplitude),
            t.amplitude,
            amplitude_unit,
        )];
        if t.period_days.is_finite() {
            if self == TermTableStyle::Outputs {
                values.push(RegeneratedValue::new(
                    label.key(combination, Column::Phase),
                    t.phase_deg,
                    Unit::Deg,
                ));
            }
            values.push(RegeneratedValue::new(
                label.key(combination, Column::Period),
                t.period_days,
                Unit::Day,
            ));
        }
        values
    }

    /// The table's head, the combination column naming the modes `names`.
    fn header(self, names: &[&str], amplitude_unit: Unit) -> Vec<String> {
        let mut header = vec![
            "N".into(),
            format!("combination ({})", names.join(", ")),
            "frequency (rad/y)".into(),
            format!("amplitude ({amplitude_unit})"),
        ];
        if self == TermTableStyle::Outputs {
            header.push("phase at J2000 (deg)".into());
        }
        header.push("period (d)".into());
        header
    }
}

/// A term table's printed rows and keyed values: one row per term of `terms` (each with its
/// combination written as the keys write it, `None` if unidentified), and the values of the
/// first term of each combination (a second term on the same combination is shown only).
pub fn term_table_rows_and_values<'a>(
    label: &Label,
    style: TermTableStyle,
    names: &[&str],
    terms: impl IntoIterator<Item = (&'a NamedTerm, Option<String>)>,
    amplitude_unit: Unit,
) -> (TableRows, Vec<RegeneratedValue>) {
    let mut seen = std::collections::BTreeSet::new();
    let mut rows = vec![];
    let mut values = vec![];
    for (term, combination) in terms {
        rows.push(style.row(term, combination.as_deref()));
        if let Some(combo) = combination.filter(|c| seen.insert(c.clone())) {
            values.extend(style.values(label, &combo, term, amplitude_unit));
        }
    }
    let table = TableRows {
        header: style.header(names, amplitude_unit),
        rows,
    };
    (table, values)
}

/// The same term written as a positive modulus with its unfolded phase, as the paper's polar
/// motion tables (`tab:wobijan`, `tab:wobiepi`) print it: all their amplitudes are positive
/// and their phases spread over the whole circle.
pub fn as_modulus_and_phase(term: &NamedTerm) -> NamedTerm {
    let mut out = term.clone();
    if out.amplitude < 0.0 {
        out.amplitude = -out.amplitude;
        out.phase_deg = crate::units::wrap_pi((out.phase_deg + 180.0) / DEG_PER_RAD) * DEG_PER_RAD;
    }
    out
}

/// Names the terms of `spectrum` (frequencies in rad/y) by combinations of `fundamentals` within
/// `bounds`, matching within `tolerance_resolutions` × the spectrum's resolution. Amplitudes are
/// multiplied by `scale` (a unit conversion, or −1 for a table printed with the opposite sign).
/// The constant term (ω = 0) gets the all-zero combination and keeps the sign of its value.
pub fn name_terms(
    spectrum: &Spectrum,
    fundamentals: &[Fundamental],
    bounds: Vec<(i32, i32)>,
    convention: SeriesConvention,
    scale: f64,
    tolerance_resolutions: f64,
) -> Vec<NamedTerm> {
    let space = CombinationSpace::new(fundamentals.to_vec(), bounds);
    let tolerance = tolerance_resolutions * spectrum.resolution;
    spectrum
        .by_amplitude()
        .iter()
        .enumerate()
        .map(|(i, term)| {
            let rank = i + 1;
            if term.frequency == 0.0 {
                return NamedTerm {
                    rank,
                    combination: Some(vec![0; fundamentals.len()]),
                    frequency_rad_per_year: 0.0,
                    modulus: term.modulus(),
                    amplitude: scale * term.amplitude.re.signum() * term.modulus(),
                    phase_deg: 0.0,
                    period_days: f64::INFINITY,
                };
            }
            let identification = space.identify(term.frequency, Some(term.phase_rad()), tolerance);
            let reference = identification
                .as_ref()
                .map_or(term.phase_rad(), |id| id.predicted_phase_rad);
            let folded = fold_to_convention(term.modulus(), term.phase_rad(), convention, reference);
            NamedTerm {
                rank,
                combination: identification.map(|id| id.coefficients),
                frequency_rad_per_year: term.frequency,
                modulus: term.modulus(),
                amplitude: scale * folded.amplitude,
                phase_deg: folded.phase_rad * DEG_PER_RAD,
                period_days: 2.0 * PI / term.frequency * DAYS_PER_JULIAN_YEAR,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::naff::{analyse, NaffOptions, Signal};

    #[test]
    fn a_synthetic_sine_series_is_named_and_signed_back() {
        // ψ-like signal in years: 1.0 sin(λ − ϖ) − 0.3 sin(λ + φ − ϖ) + 0.2 (constant).
        let fundamentals = vec![
            Fundamental {
                name: "lambda".into(),
                frequency: 3304.0,
                phase_rad: 0.4,
            },
            Fundamental {
                name: "phi".into(),
                frequency: 0.78,
                phase_rad: -1.0,
            },
            Fundamental {
                name: "varpi".into(),
                frequency: 13.1,
                phase_rad: 2.0,
            },
        ];
        let angle = |k: [f64; 3], t: f64| -> f64 {
            (0..3)
                .map(|i| k[i] * (fundamentals[i].frequency * t + fundamentals[i].phase_rad))
                .sum()
        };
        let step = 1.0 / 2922.0;
        let values: Vec<f64> = (0..58_441)
            .map(|i| {
                let t = -10.0 + i as f64 * step;
                0.2 + (angle([1.0, 0.0, -1.0], t)).sin() - 0.3 * (angle([1.0, 1.0, -1.0], t)).sin()
            })
            .collect();
        let spectrum = analyse(
            &Signal::real(-10.0, step, values).unwrap(),
            &NaffOptions {
                max_terms: 3,
                ..Default::default()
            },
        )
        .unwrap();
        let named = name_terms(
            &spectrum,
            &fundamentals,
            vec![(0, 2), (-3, 3), (-1, 1)],
            SeriesConvention::Sine,
            1.0,
            0.25,
        );
        let find = |key: &str| {
            named
                .iter()
                .find(|t| t.combination_key().as_deref() == Some(key))
                .unwrap()
        };
        assert!((find("1,0,-1").amplitude - 1.0).abs() < 1e-8);
        assert!((find("1,1,-1").amplitude + 0.3).abs() < 1e-8);
        assert!((find("0,0,0").amplitude - 0.2).abs() < 1e-8);
        // The sine phase of the main term is the combination's phase λ0 − ϖ0.
        let expected = crate::units::wrap_pi(0.4 - 2.0) * DEG_PER_RAD;
        assert!((find("1,0,-1").phase_deg - expected).abs() < 1e-6);
        let unfolded = as_modulus_and_phase(find("1,1,-1"));
        assert!((unfolded.amplitude - 0.3).abs() < 1e-8);
        assert!(
            (crate::units::wrap_pi((unfolded.phase_deg - find("1,1,-1").phase_deg) / DEG_PER_RAD).abs() - PI)
                .abs()
                < 1e-9
        );
        let period = 2.0 * PI / (3304.0 - 13.1) * DAYS_PER_JULIAN_YEAR;
        assert!((find("1,0,-1").period_days / period - 1.0).abs() < 1e-9);
    }
}
