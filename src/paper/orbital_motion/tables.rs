//! Section 2.1 of the paper, its tables: the proper modes (`tab:propmod`) and the term tables
//! of the elements (`tab:smajan`, `tab:smaepim`, and the supplemental `tab:lambjan`, `tab:zjan`,
//! `tab:zetajan`, `tab:lambepim`, `tab:zepim`, `tab:zetaepim`), each term named by its
//! combination of the proper modes, with the constant term of a explained by the circular orbit
//! of the force model.

use super::*;
use crate::paper::term_tables::{term_table_rows_and_values, TermTableStyle};
use crate::units::Unit;

/// How a term table prints its amplitudes: the series form, the sign the paper gives the
/// amplitude in that form, and the unit.
#[derive(Debug, Clone, Copy)]
pub(super) struct TermForm {
    pub(super) convention: SeriesConvention,
    pub(super) amplitude_sign: f64,
    pub(super) amplitude_unit: Unit,
}

/// The proper modes of a term table's combination columns, split into those the analysis
/// found and those it did not.
struct PresentModes<'a> {
    /// Per column of the table: the mode, if found.
    found: Vec<Option<Fundamental>>,
    /// The names of the columns whose mode was not found.
    absent: Vec<&'a str>,
    /// The found modes, in column order.
    fundamentals: Vec<Fundamental>,
    /// The coefficient bounds of the found modes, in column order.
    bounds: Vec<(i32, i32)>,
}

impl<'a> PresentModes<'a> {
    fn of(modes: &ProperModes, names: &[&'a str], bounds: &[(i32, i32)]) -> Self {
        let found: Vec<Option<Fundamental>> = names.iter().map(|n| mode(modes, n).cloned()).collect();
        let absent = names
            .iter()
            .zip(&found)
            .filter(|(_, f)| f.is_none())
            .map(|(n, _)| *n)
            .collect();
        let present_bounds = bounds
            .iter()
            .zip(&found)
            .filter(|(_, f)| f.is_some())
            .map(|(b, _)| *b)
            .collect();
        PresentModes {
            fundamentals: found.iter().flatten().cloned().collect(),
            found,
            absent,
            bounds: present_bounds,
        }
    }

    /// Writes a combination of the found modes in column order, 0 for an absent mode.
    fn full_combination(&self, present: &[i32]) -> String {
        let mut it = present.iter();
        self.found
            .iter()
            .map(|f| {
                if f.is_some() {
                    it.next().copied().unwrap_or(0)
                } else {
                    0
                }
            })
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// The section of a term table: the two printed in section 2, the others supplemental.
fn term_table_section(label: &str) -> Section {
    if label == "tab:smajan" || label == "tab:smaepim" {
        Section::OrbitalMotion
    } else {
        Section::Supplemental
    }
}

/// A term table: terms of `spec` named by combinations of `names` within `bounds`.
///
/// A mode of `names` that the analysis did not find (the slow mode ω, absent from the built-in
/// ephemeris) is left out of the naming: the terms are named with the other modes and their keys
/// carry a 0 in its place, and the rows the table prints with that mode are declared owed with
/// `absent_mode_reason`.
pub(super) fn term_table(
    label: &str,
    title: &str,
    spec: &Spectrum,
    modes: &ProperModes,
    names: &[&str],
    bounds: Vec<(i32, i32)>,
    form: TermForm,
) -> Artifact {
    let mut art = Artifact::new(label, title, term_table_section(label));
    let label = art.label.clone();
    let present = PresentModes::of(modes, names, &bounds);
    if present.fundamentals.is_empty() {
        art.owe(
            label.all_keys(),
            "no proper mode of this table was found in the regenerated analysis",
        );
        return art;
    }
    for name in &present.absent {
        art.owe(
            label.all_keys(),
            format!("{} {}", absent_mode_reason(name), slow_lines_of(spec)),
        );
    }
    let terms = name_terms(
        spec,
        &present.fundamentals,
        present.bounds.clone(),
        form.convention,
        form.amplitude_sign,
        0.25,
    );
    let (table, values) = term_table_rows_and_values(
        &label,
        TermTableStyle::Elements,
        names,
        terms
            .iter()
            .map(|t| (t, t.combination.as_deref().map(|c| present.full_combination(c)))),
        form.amplitude_unit,
    );
    art.values.extend(values);
    art.table = Some(table);
    if let Some(first) = present.absent.first() {
        art.note(format!(
            "Not found by the analysis, left out of the naming (0 in its place): {}. {}",
            present.absent.join(", "),
            absent_mode_reason(first)
        ));
    }
    art
}

/// Highest frequency (rad/y) of a term counted as the slow mode ω: slower than the beat of φ's
/// harmonics and than every precession, and of the order of the resolution 2π/(100 y).
pub const SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR: f64 = 0.5;

/// What the analysis of one element finds between the resolution of its span and
/// [`SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR`], where the lines k ω of the slow mode would lie.
pub fn slow_lines_of(spec: &Spectrum) -> String {
    let slow: Vec<String> = spec
        .by_amplitude()
        .iter()
        .filter(|t| {
            t.frequency.abs() >= spec.resolution && t.frequency.abs() < SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR
        })
        .map(|t| format!("{:.3e} at {:+.4} rad/y", t.modulus(), t.frequency))
        .collect();
    if slow.is_empty() {
        format!(
            "The frequency analysis of this element keeps no line between the resolution of its span ({:.4} rad/y) and {SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR} rad/y, where its lines k ω would be.",
            spec.resolution
        )
    } else {
        format!(
            "The frequency analysis of this element keeps, between the resolution of its span ({:.4} rad/y) and {SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR} rad/y, only: {}; none is taken for a line of ω.",
            spec.resolution,
            slow.join(", ")
        )
    }
}

/// Why a proper mode is absent from the regenerated analysis.
pub fn absent_mode_reason(name: &str) -> String {
    if name == "omega" {
        "the slow mode ω is not in this ephemeris: no term of ζ_J slower than 0.5 rad/y among the terms the analysis kept. \
         The paper finds ω with the same amplitude in ζ_J and ζ_E and a period longer than its 100-y span, so it is a slow \
         displacement of both orbit planes together with respect to the reference plane, not a mode of the pair. \
         The built-in model integrates Janus and Epimetheus about Saturn's equator, with the Sun and the outer satellites \
         only as rings in that equator, their inclinations left out (or not at all, with `perturber_rings = false`), so that \
         plane is their Laplace plane and does not move: the forced term is zero by construction. \
         HORIZONS or SPK input (`--ephemeris`), whose orbits feel the Sun and Titan in a frame tied to an adopted pole, can show it."
            .into()
    } else {
        format!("the proper mode {name} was not found in the regenerated analysis")
    }
}

/// Osculating semi-major axis (km; μ = G(M♄ + m)) of the circular orbit in Saturn's equator
/// whose angular rate is `mean_motion_rad_per_year` under the central field of `model`: the
/// radius r where n² r balances the model's own equatorial gravity (J2, J4, J6, and the
/// perturber rings when the model has them), and
/// a = 1/(2/r − (n r)²/μ). `None` if no radius within 3 % of Kepler's balances it (the
/// oblateness moves it by ≈ 0.4 %; the perturber rings are tabulated only over 144,000–159,000 km).
pub fn circular_orbit_osculating_a_km(
    model: &SaturnSystemModel,
    body: Body,
    mean_motion_rad_per_year: f64,
) -> Option<f64> {
    let n = mean_motion_rad_per_year / (DAYS_PER_JULIAN_YEAR * 86_400.0);
    let mu = model.two_body_mu_km3_s2(body);
    // The relative acceleration of the satellite is Saturn's field scaled by (M♄ + m)/M♄ (see
    // `SaturnSystemModel::accelerations`); in the equator it is radial.
    let field_scale = mu / model.saturn.gm_km3_s2;
    let excess = |r: f64| n * n * r + field_scale * model.central_field_km_s2(&[r, 0.0, 0.0])[0];
    let kepler = (mu / (n * n)).cbrt();
    let bracket = bracket_of(0.97 * kepler, 1.03 * kepler, excess);
    if !(n > 0.0 && bracket.f_lo < 0.0 && bracket.f_hi > 0.0) {
        return None;
    }
    // The radius grows while the excess is not positive (an exact zero counts below).
    let place = |r: f64| -> Result<Halving, Infallible> {
        Ok(if excess(r) > 0.0 {
            Halving::Upper
        } else {
            Halving::Lower
        })
    };
    let Ok(end) = bisect_by(bracket.lo, bracket.hi, FULL_PRECISION_HALVINGS, place);
    let (lo, hi) = match end {
        Ok(root) => (root, root),
        Err(bracket) => bracket,
    };
    let r = 0.5 * (lo + hi);
    let v = n * r;
    Some(1.0 / (2.0 / r - v * v / mu))
}

/// Writes beside the constant term of a term table of a the closed-form value of
/// [`circular_orbit_osculating_a_km`] at the regenerated λ frequency.
pub(super) fn explain_constant_term(
    art: &mut Artifact,
    model: &SaturnSystemModel,
    body: Body,
    lambda_rad_per_year: Option<f64>,
) {
    let Some(closed_form) = lambda_rad_per_year.and_then(|n| circular_orbit_osculating_a_km(model, body, n))
    else {
        return;
    };
    let key = art.label.key("0,0,0", Column::Amplitude);
    let Some(constant) = art.values.iter_mut().find(|v| v.key == key) else {
        return;
    };
    let reason = format!(
        "The constant term is the mean osculating a (μ = G(M♄ + m)). Under our J2, J4, J6 the circular orbit of our λ frequency has a = {closed_form:.2} km \
         (closed form), {:+.2} km from our constant: the force model fixes a once the frequency is matched, so a printed constant below that value \
         with the same frequency comes from another force model or element convention. Not found among those tried: with the states fixed, \
         leaving m out of μ moves a by 5e-4 km and converting with the GM of Saturn and all its major satellites (tab:lapla) by −38 km; \
         reading the frequency per tropical year of 365.2422 d moves the matched a by −2 km.",
        constant.value - closed_form
    );
    // No convention tried reaches the printed constant: a remark, not a cause (the cell is a
    // known deviation without a cause, data/known-deviations.toml).
    constant.explanation = Some(crate::paper::artifact::Explanation::remark(reason));
    art.note(format!("Closed-form osculating a of the circular orbit at our λ frequency: {closed_form:.2} km (see the reason beside the constant term)."));
}

/// `tab:propmod`: the proper modes with their frequency, phase at J2000 and period.
pub fn proper_modes_artifact(modes: &ProperModes) -> Artifact {
    let mut art = Artifact::new(
        "tab:propmod",
        "Proper modes of the orbital motions",
        Section::OrbitalMotion,
    );
    let mut rows = vec![];
    for m in modes {
        let period_days = 2.0 * PI / m.frequency * DAYS_PER_JULIAN_YEAR;
        let key = |column: Column| art.label.key(&m.name, column);
        let values = [
            RegeneratedValue::new(key(Column::Frequency), m.frequency, Unit::RadPerYear),
            RegeneratedValue::new(key(Column::Phase), m.phase_rad * DEG_PER_RAD, Unit::Deg),
            RegeneratedValue::new(key(Column::Period), period_days, Unit::Day),
        ];
        art.values.extend(values);
        rows.push(vec![
            m.name.clone(),
            format!("{:.7}", m.frequency),
            format!("{:.3}", m.phase_rad * DEG_PER_RAD),
            format!("{period_days:.5}"),
        ]);
    }
    if mode(modes, "omega").is_none() {
        art.owe("tab:propmod/omega/", absent_mode_reason("omega"));
    }
    for row in ["lambda_J", "lambda_E", "varpi_J", "varpi_E", "Omega_J", "Omega_E"] {
        let key = art.label.key(row, "JSP2008");
        art.quote(
            key,
            "a literature value (Jacobson et al. 2008, fitted on 2003–2005) that the paper quotes for comparison, not one it computes",
        );
    }
    art.table = Some(TableRows {
        header: vec![
            "mode".into(),
            "frequency (rad/y)".into(),
            "phase at J2000 (deg)".into(),
            "period (d)".into(),
        ],
        rows,
    });
    art
}
