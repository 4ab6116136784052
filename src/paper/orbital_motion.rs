//! Section 2 of the paper, regenerated: the osculating elements of Janus and Epimetheus
//! (a, λ, z, ζ, section 2.1) from an ephemeris, their frequency analysis (NAFF, `equ:naff`),
//! the seven proper modes (`tab:propmod`), the term tables (`tab:smajan`, `tab:smaepim`,
//! and the supplemental `tab:lambjan`, `tab:zjan`, `tab:zetajan`, `tab:lambepim`, `tab:zepim`,
//! `tab:zetaepim`), the linear drifts of e and I, the orbital swaps (section 2.2) with
//! `fig:swap`, and `fig:distance`: how far the positions rebuilt from the regenerated
//! quasi-periodic series lie from the ephemeris (section 2.3).
//!
//! Every number here is computed from the ephemeris given as argument; the only paper
//! conventions used are its series forms (cosine, sine with the sign documented in
//! `orbital_representation::PAPER_SINE_SIGN`, complex) and its choice of phase for φ
//! (the cos φ term of a_J has a positive amplitude).

use crate::elements::{ElementsError, OsculatingElements};
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::ephemeris::representation::{BodyRepresentation, OrbitalRepresentation, SeriesLengths};
use crate::ephemeris::SampledEphemeris;
use crate::naff::combination::{Fundamental, SeriesConvention};
use crate::naff::series::QuasiPeriodicSeries;
use crate::naff::{analyse, NaffOptions, Signal, Spectrum};
use crate::numerics::binning::{max_per_bin, min_max_envelope};
use crate::numerics::fit::{fit_line, LineFit};
use crate::numerics::roots::{bisect_by, bracket_of, Halving, FULL_PRECISION_HALVINGS};
use crate::paper::artifact::{Artifact, Figure, Panel, RegeneratedValue, Section, Series, TableRows};
use crate::paper::orbital_representation::PAPER_SINE_SIGN;
use crate::paper::term_tables::name_terms;
use crate::params::Body;
use crate::units::{DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use num_complex::Complex64;
use std::convert::Infallible;
use std::f64::consts::PI;

/// Errors of the orbital analysis.
#[derive(Debug, thiserror::Error)]
pub enum OrbitalAnalysisError {
    #[error("ephemeris: {0}")]
    Ephemeris(#[from] crate::ephemeris::EphemerisError),
    #[error("frequency analysis of {signal}: {source}")]
    Naff {
        signal: String,
        source: crate::naff::NaffError,
    },
    #[error("proper mode {0} not found in its signal")]
    ModeNotFound(&'static str),
    /// The quasi-periodic series gave elements with no cartesian state (e.g. e ≥ 1).
    #[error("elements rebuilt from the series of {body} at t = {time_years} y: {source}")]
    RebuiltElements {
        body: &'static str,
        time_years: f64,
        source: ElementsError,
    },
    /// The ephemeris is too short for the requested quantity.
    #[error("ephemeris too short: {0}")]
    TooShort(&'static str),
}

/// Osculating elements of one body sampled on a uniform grid (time in years from J2000).
#[derive(Debug, Clone)]
pub struct ElementSeries {
    pub body: Body,
    pub start_years: f64,
    pub step_years: f64,
    pub semi_major_axis_km: Vec<f64>,
    /// Mean longitude, unwrapped (continuous), rad.
    pub mean_longitude_rad: Vec<f64>,
    pub eccentricity_vector: Vec<Complex64>,
    pub inclination_vector: Vec<Complex64>,
}

impl ElementSeries {
    pub fn time_years(&self, i: usize) -> f64 {
        self.start_years + i as f64 * self.step_years
    }
    pub fn len(&self) -> usize {
        self.semi_major_axis_km.len()
    }
    pub fn is_empty(&self) -> bool {
        self.semi_major_axis_km.is_empty()
    }
}

/// Samples the osculating elements (μ = G(M♄ + m)) every `stride` epochs of the ephemeris.
pub fn element_series(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    stride: usize,
) -> Result<ElementSeries, OrbitalAnalysisError> {
    let sub = eph.subsample(0, stride)?;
    let els: Vec<OsculatingElements> = sub.osculating_elements(body, model.two_body_mu_km3_s2(body))?;
    let mut lambda = Vec::with_capacity(els.len());
    // Unwrap λ: add a turn whenever consecutive samples jump by more than half a turn.
    let mut turns = 0.0;
    let mut prev = els[0].mean_longitude_rad;
    for e in &els {
        let d = e.mean_longitude_rad - prev;
        if d < -PI {
            turns += 2.0 * PI;
        } else if d > PI {
            turns -= 2.0 * PI;
        }
        lambda.push(e.mean_longitude_rad + turns);
        prev = e.mean_longitude_rad;
    }
    Ok(ElementSeries {
        body,
        start_years: sub.time_days(0) / DAYS_PER_JULIAN_YEAR,
        step_years: sub.grid().step_days() / DAYS_PER_JULIAN_YEAR,
        semi_major_axis_km: els.iter().map(|e| e.semi_major_axis_km).collect(),
        mean_longitude_rad: lambda,
        eccentricity_vector: els.iter().map(|e| e.z()).collect(),
        inclination_vector: els.iter().map(|e| e.zeta()).collect(),
    })
}

fn naff_real(
    name: &str,
    s: &ElementSeries,
    values: Vec<f64>,
    terms: usize,
) -> Result<Spectrum, OrbitalAnalysisError> {
    let signal =
        Signal::real(s.start_years, s.step_years, values).map_err(|source| OrbitalAnalysisError::Naff {
            signal: name.into(),
            source,
        })?;
    analyse(
        &signal,
        &NaffOptions {
            max_terms: terms,
            ..Default::default()
        },
    )
    .map_err(|source| OrbitalAnalysisError::Naff {
        signal: name.into(),
        source,
    })
}

fn naff_complex(
    name: &str,
    s: &ElementSeries,
    values: Vec<Complex64>,
    terms: usize,
) -> Result<Spectrum, OrbitalAnalysisError> {
    let signal = Signal::complex(s.start_years, s.step_years, values).map_err(|source| {
        OrbitalAnalysisError::Naff {
            signal: name.into(),
            source,
        }
    })?;
    analyse(
        &signal,
        &NaffOptions {
            max_terms: terms,
            ..Default::default()
        },
    )
    .map_err(|source| OrbitalAnalysisError::Naff {
        signal: name.into(),
        source,
    })
}

/// Spectra of the element signals of both bodies.
#[derive(Debug, Clone)]
pub struct OrbitalSpectra {
    /// e^{iλ} (only its main term is used, for the proper mode λ).
    pub mean_longitude_exp: [Spectrum; 2],
    pub semi_major_axis: [Spectrum; 2],
    /// λ − λ_proper(t) (− π for Epimetheus), real.
    pub mean_longitude_residual: [Spectrum; 2],
    pub eccentricity_vector: [Spectrum; 2],
    pub inclination_vector: [Spectrum; 2],
}

/// How many terms each element signal is analysed for (the paper's tables print 21 and 18
/// terms for a, 4–5 for λ, 7–9 for z and 2–4 for ζ; a few more are sought so that weak
/// printed terms are not cut).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermBudget {
    pub semi_major_axis: usize,
    pub mean_longitude: usize,
    pub eccentricity_vector: usize,
    pub inclination_vector: usize,
}

impl Default for TermBudget {
    fn default() -> Self {
        TermBudget {
            semi_major_axis: 24,
            mean_longitude: 9,
            eccentricity_vector: 12,
            inclination_vector: 12,
        }
    }
}

/// The seven proper modes, named as in `tab:propmod` (frequency rad/y, phase at J2000 rad).
pub type ProperModes = Vec<Fundamental>;

fn strongest_where(spec: &Spectrum, keep: impl Fn(f64) -> bool) -> Option<crate::naff::Term> {
    spec.by_amplitude().into_iter().find(|t| keep(t.frequency))
}

fn fundamental(name: &str, term: crate::naff::Term) -> Fundamental {
    Fundamental {
        name: name.into(),
        frequency: term.frequency,
        phase_rad: term.phase_rad(),
    }
}

/// Frequency analysis of both bodies and their proper modes.
pub fn analyse_orbits(
    series: &[ElementSeries; 2],
    terms: &TermBudget,
) -> Result<(OrbitalSpectra, ProperModes), OrbitalAnalysisError> {
    let [j, e] = series;
    let exp_lambda = |s: &ElementSeries| {
        s.mean_longitude_rad
            .iter()
            .map(|&l| Complex64::from_polar(1.0, l))
            .collect::<Vec<_>>()
    };
    let lam_j = naff_complex("exp(i lambda_J)", j, exp_lambda(j), 1)?;
    let lambda = fundamental("lambda", lam_j.terms[0]);
    let a_j = naff_real("a_J", j, j.semi_major_axis_km.clone(), terms.semi_major_axis)?;
    let a_e = naff_real("a_E", e, e.semi_major_axis_km.clone(), terms.semi_major_axis)?;
    // φ: the strongest slow periodic term of a_J; its phase is that of a positive cos φ term.
    let phi_term =
        strongest_where(&a_j, |w| w > 0.0 && w < 5.0).ok_or(OrbitalAnalysisError::ModeNotFound("phi"))?;
    let phi = fundamental("phi", phi_term);
    let z_j = naff_complex("z_J", j, j.eccentricity_vector.clone(), terms.eccentricity_vector)?;
    let z_e = naff_complex("z_E", e, e.eccentricity_vector.clone(), terms.eccentricity_vector)?;
    let zeta_j = naff_complex(
        "zeta_J",
        j,
        j.inclination_vector.clone(),
        terms.inclination_vector,
    )?;
    let zeta_e = naff_complex(
        "zeta_E",
        e,
        e.inclination_vector.clone(),
        terms.inclination_vector,
    )?;
    let slow = |w: f64| w.abs() < 100.0;
    let varpi_j = fundamental(
        "varpi_J",
        strongest_where(&z_j, slow).ok_or(OrbitalAnalysisError::ModeNotFound("varpi_J"))?,
    );
    let varpi_e = fundamental(
        "varpi_E",
        strongest_where(&z_e, slow).ok_or(OrbitalAnalysisError::ModeNotFound("varpi_E"))?,
    );
    let omega_j = fundamental(
        "Omega_J",
        strongest_where(&zeta_j, slow).ok_or(OrbitalAnalysisError::ModeNotFound("Omega_J"))?,
    );
    let omega_e = fundamental(
        "Omega_E",
        strongest_where(&zeta_e, slow).ok_or(OrbitalAnalysisError::ModeNotFound("Omega_E"))?,
    );
    // ω: the long-period term of ζ_J (slower than the resolution of φ's harmonics).
    let omega = strongest_where(&zeta_j, |w| w.abs() < SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR)
        .map(|t| fundamental("omega", t));
    let mut modes = vec![lambda.clone(), phi.clone(), varpi_j, varpi_e, omega_j, omega_e];
    if let Some(o) = omega {
        modes.push(o);
    }
    // Mean longitudes after removal of the proper mode λ (and of π for Epimetheus).
    let residual = |s: &ElementSeries, offset: f64| -> Vec<f64> {
        (0..s.len())
            .map(|i| {
                s.mean_longitude_rad[i] - (lambda.frequency * s.time_years(i) + lambda.phase_rad + offset)
            })
            .map(|x| x - (2.0 * PI) * (x / (2.0 * PI)).round())
            .collect()
    };
    let lr_j = naff_real("lambda_J - lambda", j, residual(j, 0.0), terms.mean_longitude)?;
    let lr_e = naff_real(
        "lambda_E - lambda + pi",
        e,
        residual(e, -PI),
        terms.mean_longitude,
    )?;
    let lam_e = naff_complex("exp(i lambda_E)", e, exp_lambda(e), 1)?;
    Ok((
        OrbitalSpectra {
            mean_longitude_exp: [lam_j, lam_e],
            semi_major_axis: [a_j, a_e],
            mean_longitude_residual: [lr_j, lr_e],
            eccentricity_vector: [z_j, z_e],
            inclination_vector: [zeta_j, zeta_e],
        },
        modes,
    ))
}

fn mode<'a>(modes: &'a ProperModes, name: &str) -> Option<&'a Fundamental> {
    modes.iter().find(|m| m.name == name)
}

/// How a term table prints its amplitudes: the series form, the sign the paper gives the
/// amplitude in that form, and the unit.
#[derive(Debug, Clone, Copy)]
struct TermForm {
    convention: SeriesConvention,
    amplitude_sign: f64,
    amplitude_unit: &'static str,
}

/// A term table: terms of `spec` named by combinations of `names` within `bounds`.
///
/// A mode of `names` that the analysis did not find (the slow mode ω, absent from the built-in
/// ephemeris) is left out of the naming: the terms are named with the other modes and their keys
/// carry a 0 in its place, and the rows the table prints with that mode are declared owed with
/// `absent_mode_reason`.
fn term_table(
    label: &str,
    title: &str,
    spec: &Spectrum,
    modes: &ProperModes,
    names: &[&str],
    bounds: Vec<(i32, i32)>,
    form: TermForm,
) -> Artifact {
    let TermForm {
        convention,
        amplitude_sign,
        amplitude_unit,
    } = form;
    let section = if label == "tab:smajan" || label == "tab:smaepim" {
        Section::OrbitalMotion
    } else {
        Section::Supplemental
    };
    let mut art = Artifact::new(label, title, section);
    let found: Vec<Option<Fundamental>> = names.iter().map(|n| mode(modes, n).cloned()).collect();
    let absent: Vec<&str> = names
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_none())
        .map(|(n, _)| *n)
        .collect();
    let fundamentals: Vec<Fundamental> = found.iter().flatten().cloned().collect();
    let present_bounds: Vec<(i32, i32)> = bounds
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_some())
        .map(|(b, _)| *b)
        .collect();
    if fundamentals.is_empty() {
        art.owe(
            format!("{label}/"),
            "no proper mode of this table was found in the regenerated analysis",
        );
        return art;
    }
    for name in &absent {
        art.owe(format!("{label}/"), absent_mode_reason(name));
    }
    // Writes a combination of the present modes in the order of `names`, 0 for an absent mode.
    let full_combination = |present: &[i32]| -> String {
        let mut it = present.iter();
        found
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
    };
    let mut rows = vec![];
    let mut seen = std::collections::BTreeSet::new();
    for t in name_terms(
        spec,
        &fundamentals,
        present_bounds,
        convention,
        amplitude_sign,
        0.25,
    ) {
        let Some(present) = t.combination.as_deref() else {
            rows.push(vec![
                t.rank.to_string(),
                "unidentified".into(),
                format!("{:.6}", t.frequency_rad_per_year),
                format!("{:.6e}", t.modulus),
                String::new(),
            ]);
            continue;
        };
        let combo = full_combination(present);
        rows.push(vec![
            t.rank.to_string(),
            combo.clone(),
            format!("{:.7}", t.frequency_rad_per_year),
            format!("{:.6}", t.amplitude),
            format!("{:.5}", t.period_days),
        ]);
        if !seen.insert(combo.clone()) {
            continue; // a second term on the same combination is shown in the table only
        }
        art.push(RegeneratedValue::new(
            format!("{label}/{combo}/amplitude"),
            t.amplitude,
            amplitude_unit,
        ));
        if t.period_days.is_finite() {
            art.push(RegeneratedValue::new(
                format!("{label}/{combo}/period"),
                t.period_days,
                "d",
            ));
        }
    }
    art.table = Some(TableRows {
        header: vec![
            "N".into(),
            format!("combination ({})", names.join(", ")),
            "frequency (rad/y)".into(),
            format!("amplitude ({amplitude_unit})"),
            "period (d)".into(),
        ],
        rows,
    });
    if !absent.is_empty() {
        art.note(format!(
            "Not found by the analysis, left out of the naming (0 in its place): {}. {}",
            absent.join(", "),
            absent_mode_reason(absent[0])
        ));
    }
    art
}

/// Highest frequency (rad/y) of a term counted as the slow mode ω: slower than the beat of φ's
/// harmonics and than every precession, and of the order of the resolution 2π/(100 y).
pub const SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR: f64 = 0.5;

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

/// The spread of a over the element conventions tried for the constant term (km): converting
/// with the GM of Saturn and all its major satellites (tab:lapla) moves it by −38 km.
const CONVENTIONS_TRIED_SPREAD_KM: f64 = 38.0;

/// Writes beside the constant term of a term table of a the closed-form value of
/// [`circular_orbit_osculating_a_km`] at the regenerated λ frequency.
fn explain_constant_term(
    art: &mut Artifact,
    model: &SaturnSystemModel,
    body: Body,
    lambda_rad_per_year: Option<f64>,
) {
    let Some(closed_form) = lambda_rad_per_year.and_then(|n| circular_orbit_osculating_a_km(model, body, n))
    else {
        return;
    };
    let key = format!("{}/0,0,0/amplitude", art.label);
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
    // The conventions tried span 38 km (the GM of Saturn with all its major satellites): the
    // cause accounts for a printed constant that far from ours, no further.
    let covers_rel =
        (CONVENTIONS_TRIED_SPREAD_KM + (constant.value - closed_form).abs()) / constant.value.abs();
    constant.explanation = Some(crate::paper::artifact::Explanation {
        text: reason,
        covers_rel,
    });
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
        art.push(RegeneratedValue::new(
            format!("tab:propmod/{}/frequency", m.name),
            m.frequency,
            "rad/y",
        ));
        art.push(RegeneratedValue::new(
            format!("tab:propmod/{}/phase", m.name),
            m.phase_rad * DEG_PER_RAD,
            "deg",
        ));
        art.push(RegeneratedValue::new(
            format!("tab:propmod/{}/period", m.name),
            period_days,
            "d",
        ));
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
        art.quote(
            format!("tab:propmod/{row}/JSP2008"),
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

/// The linear drift fits of e and of I (arcmin) of one body: (slope, σ, value at J2000, σ) each.
pub fn drift_fits(s: &ElementSeries) -> (LineFit, LineFit) {
    let t: Vec<f64> = (0..s.len()).map(|i| s.time_years(i)).collect();
    let e: Vec<f64> = s.eccentricity_vector.iter().map(|z| z.norm()).collect();
    let inc_arcmin: Vec<f64> = s
        .inclination_vector
        .iter()
        .map(|z| 2.0 * z.norm().min(1.0).asin() * DEG_PER_RAD * 60.0)
        .collect();
    (fit_line(&t, &e), fit_line(&t, &inc_arcmin))
}

/// Why e at J2000 of the built-in ephemeris can stand off the paper's (shown only when it does).
pub const ECCENTRICITY_FIT_REASON: &str = "e is not fitted directly: the built-in ephemeris starts from initial elements fitted element by \
     element (ephemeris::fit), the initial z of each body to the published z series, so e at J2000 of the drift fit carries the \
     truncation error of that series and the forced short-period terms of our force model (J2, J4, J6, the mutual attraction and the \
     perturber rings), which differ from those of the paper's HORIZONS orbits. Fitting a, λ, z and ζ with one cost instead lets the λ \
     residuals of the truncated series near the swaps pull e (measured, issue 3: +6.6 % for Janus). With a real HORIZONS table \
     (--ephemeris horizons:DIR) e is read, not fitted.";

/// Drifts of e and I (the linear fits of section 2.1), keys `text:drift/...`.
pub fn drift_artifact(series: &[ElementSeries; 2]) -> Artifact {
    let mut art = Artifact::new("text:drift", "Linear drifts of e and I", Section::OrbitalMotion);
    let mut rows = vec![];
    for s in series {
        let name = s.body.name();
        let (e_fit, i_fit) = drift_fits(s);
        let (es, ess, ev, evs) = (
            e_fit.slope,
            e_fit.slope_sigma,
            e_fit.intercept,
            e_fit.intercept_sigma,
        );
        let (is, iss, iv, ivs) = (
            i_fit.slope,
            i_fit.slope_sigma,
            i_fit.intercept,
            i_fit.intercept_sigma,
        );
        art.push(RegeneratedValue::new(
            format!("text:drift/{name}:e/slope_per_year"),
            es,
            "y^-1",
        ));
        art.push(
            RegeneratedValue::new(format!("text:drift/{name}:e/value_at_J2000"), ev, "1").because(
                crate::paper::validations::ECCENTRICITY_REACH,
                ECCENTRICITY_FIT_REASON,
            ),
        );
        art.push(RegeneratedValue::new(
            format!("text:drift/{name}:I/slope_per_year"),
            is,
            "arcmin/y",
        ));
        art.push(RegeneratedValue::new(
            format!("text:drift/{name}:I/value_at_J2000"),
            iv,
            "arcmin",
        ));
        rows.push(vec![
            name.into(),
            format!("({es:.5e} ± {ess:.3e}) t + {ev:.5e} ± {evs:.3e}"),
            format!("({is:.5e} ± {iss:.3e}) t + {iv:.5} ± {ivs:.3e} arcmin"),
        ]);
    }
    art.table = Some(TableRows {
        header: vec!["body".into(), "e (t in years from J2000)".into(), "I".into()],
        rows,
    });
    art.note("Least-squares straight lines through the osculating e and I sampled over the whole span; the 1σ come from the scatter about the line (the short-period and swap terms), as a formal error.");
    art
}

/// Running-mean window (days) of a_J − a_E when locating the swaps.
pub const SWAP_SMOOTHING_DAYS: f64 = 30.0;

/// Swap epochs (years from J2000): sign changes of the smoothed a_J − a_E.
pub fn swap_epochs_years(series: &[ElementSeries; 2], smoothing_days: f64) -> Vec<f64> {
    let [j, e] = series;
    let w = ((smoothing_days / DAYS_PER_JULIAN_YEAR) / j.step_years)
        .round()
        .max(1.0) as usize;
    let diff: Vec<f64> = (0..j.len())
        .map(|i| j.semi_major_axis_km[i] - e.semi_major_axis_km[i])
        .collect();
    // Running mean over w samples.
    let mut smooth = vec![0.0; diff.len().saturating_sub(w)];
    let mut acc: f64 = diff[..w].iter().sum();
    for i in 0..smooth.len() {
        smooth[i] = acc / w as f64;
        acc += diff[i + w] - diff[i];
    }
    let mut swaps = vec![];
    for i in 1..smooth.len() {
        if smooth[i - 1].signum() != smooth[i].signum() {
            let f = smooth[i - 1] / (smooth[i - 1] - smooth[i]);
            swaps.push(j.time_years(i - 1) + (f + 0.5 * w as f64) * j.step_years);
        }
    }
    swaps
}

/// Swaps: epochs, amplitudes and their ratio. The amplitude of the swap of each body is the
/// modulus of the φ term of its semi-major axis (`semi_major_axis[b]`, the fundamental of the
/// square wave the swaps draw in a); the table also gives half the jump between the 1-year
/// plateau means either side of each swap, which for a square wave is π/4 of it.
pub fn swap_artifact(
    series: &[ElementSeries; 2],
    swaps: &[f64],
    semi_major_axis: &[Spectrum; 2],
    phi: &Fundamental,
) -> Artifact {
    let mut art = Artifact::new("text:swap", "The orbital swaps", Section::OrbitalMotion);
    let mut rows = vec![];
    let mut amplitudes = [vec![], vec![]];
    for (b, s) in series.iter().enumerate() {
        let mean_around = |t0: f64, t1: f64| -> f64 {
            let vals: Vec<f64> = (0..s.len())
                .filter(|&i| s.time_years(i) >= t0 && s.time_years(i) <= t1)
                .map(|i| s.semi_major_axis_km[i])
                .collect();
            vals.iter().sum::<f64>() / vals.len().max(1) as f64
        };
        for &t in swaps {
            let before = mean_around(t - 1.5, t - 0.5);
            let after = mean_around(t + 0.5, t + 1.5);
            if t - 1.5 > s.time_years(0) && t + 1.5 < s.time_years(s.len() - 1) {
                amplitudes[b].push(0.5 * (after - before).abs());
            }
        }
    }
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (half_jump_j, half_jump_e) = (mean(&amplitudes[0]), mean(&amplitudes[1]));
    let phi_amplitude = |spec: &Spectrum| {
        spec.terms
            .iter()
            .filter(|t| (t.frequency - phi.frequency).abs() < 0.25 * spec.resolution)
            .map(|t| t.modulus())
            .reduce(f64::max)
    };
    match (
        phi_amplitude(&semi_major_axis[0]),
        phi_amplitude(&semi_major_axis[1]),
    ) {
        (Some(aj), Some(ae)) => {
            art.push(RegeneratedValue::new("text:swap/Janus/amplitude_km", aj, "km"));
            art.push(RegeneratedValue::new(
                "text:swap/Epimetheus/amplitude_km",
                ae,
                "km",
            ));
            art.push(RegeneratedValue::new(
                "text:swap/Epimetheus_over_Janus/amplitude_ratio",
                ae / aj,
                "1",
            ));
            rows.push(vec![
                "φ term of a (km), Janus / Epimetheus".into(),
                format!("{aj:.3} / {ae:.3}"),
            ]);
        }
        _ => {
            art.owe(
                "text:swap/Janus/amplitude_km",
                "no φ term in the semi-major axis spectrum",
            );
            art.owe(
                "text:swap/Epimetheus",
                "no φ term in the semi-major axis spectrum",
            );
        }
    }
    rows.push(vec![
        "half jump of the 1-year plateau means (km), Janus / Epimetheus".into(),
        format!("{half_jump_j:.3} / {half_jump_e:.3}"),
    ]);
    for t in swaps {
        rows.push(vec![
            "swap epoch (decimal year, smoothed a_J = a_E)".into(),
            format!("{:.3}", 2000.0 + t),
        ]);
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art.note(format!(
        "{} swaps found. The swap amplitude is the modulus of the φ term of a (the fundamental of the square wave of the swaps; the paper's values and their ratio match its tab:smajan and tab:smaepim φ terms). Half the jump of the plateau means, mean over the swaps: Janus {half_jump_j:.2} km, Epimetheus {half_jump_e:.2} km, about π/4 of the φ term as for a square wave.",
        swaps.len()
    ));
    art
}

/// The section-2 quantities that later sections of the paper take as inputs, all regenerated
/// from the ephemeris: the proper modes, e and I at J2000 from the drift fits (as the paper's
/// `tab:compamplibra` caption does for e), and the constant terms of a.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrbitalSummary {
    /// The proper modes (`tab:propmod` names: lambda, phi, varpi_J, varpi_E, Omega_J, Omega_E,
    /// and omega when found); frequencies in rad/y, phases at J2000 in rad.
    pub modes: ProperModes,
    /// Eccentricity at J2000 of the linear drift fit, [Janus, Epimetheus].
    pub eccentricity_at_j2000: [f64; 2],
    /// Inclination on Saturn's equator at J2000 of the linear drift fit (rad), [Janus, Epimetheus].
    pub inclination_at_j2000_rad: [f64; 2],
    /// Constant term of the semi-major axis series (km), [Janus, Epimetheus].
    pub mean_semi_major_axis_km: [f64; 2],
}

impl OrbitalSummary {
    /// A proper mode by name.
    pub fn mode(&self, name: &str) -> Option<&Fundamental> {
        mode(&self.modes, name)
    }

    /// The frequency (rad/y) of a proper mode, or an error naming it.
    pub fn frequency_rad_per_year(&self, name: &'static str) -> Result<f64, OrbitalAnalysisError> {
        self.mode(name)
            .map(|m| m.frequency)
            .ok_or(OrbitalAnalysisError::ModeNotFound(name))
    }

    /// Index 0 for Janus, 1 for Epimetheus, in the arrays of the summary.
    pub fn index(body: Body) -> usize {
        match body {
            Body::Janus => 0,
            Body::Epimetheus => 1,
        }
    }
}

/// The constant term of a spectrum (its zero-frequency term), if the analysis found one.
fn constant_term(spec: &Spectrum) -> Option<f64> {
    spec.terms
        .iter()
        .find(|t| t.frequency == 0.0)
        .map(|t| t.amplitude.re)
}

/// The summary of section 2 from the element series and their analysis.
pub fn orbital_summary(
    series: &[ElementSeries; 2],
    spectra: &OrbitalSpectra,
    modes: &ProperModes,
) -> OrbitalSummary {
    let mut summary = OrbitalSummary {
        modes: modes.clone(),
        eccentricity_at_j2000: [0.0; 2],
        inclination_at_j2000_rad: [0.0; 2],
        mean_semi_major_axis_km: [0.0; 2],
    };
    for (b, s) in series.iter().enumerate() {
        let (e_fit, i_fit) = drift_fits(s);
        let (e0, i0_arcmin) = (e_fit.intercept, i_fit.intercept);
        summary.eccentricity_at_j2000[b] = e0;
        summary.inclination_at_j2000_rad[b] = i0_arcmin / 60.0 / DEG_PER_RAD;
        summary.mean_semi_major_axis_km[b] = constant_term(&spectra.semi_major_axis[b])
            .unwrap_or_else(|| s.semi_major_axis_km.iter().sum::<f64>() / s.len().max(1) as f64);
    }
    summary
}

/// `text:horseshoe` (the period 2π/φ of the horseshoe libration, two swaps) and
/// `text:introduction` (the mass ratio of the pair, from the GM of `tab:param`).
pub fn horseshoe_artifact(modes: &ProperModes, model: &SaturnSystemModel) -> Artifact {
    let mut art = Artifact::new(
        "text:horseshoe",
        "Period of the horseshoe libration and mass ratio",
        Section::OrbitalMotion,
    );
    let [gm_janus, gm_epimetheus] = model.satellite_gm_km3_s2;
    let ratio = gm_janus / gm_epimetheus;
    art.push(RegeneratedValue::new(
        "text:introduction/Janus_over_Epimetheus/mass_ratio",
        ratio,
        "1",
    ));
    let mut rows = vec![vec![
        "m_Janus / m_Epimetheus (tab:param GM)".into(),
        format!("{ratio:.4}"),
    ]];
    if let Some(phi) = mode(modes, "phi") {
        let period_years = 2.0 * PI / phi.frequency;
        art.push(RegeneratedValue::new(
            "text:horseshoe/phi/period_years",
            period_years,
            "y",
        ));
        rows.push(vec![
            "2π/φ, period of the horseshoe libration (y)".into(),
            format!("{period_years:.4}"),
        ]);
    } else {
        art.owe("text:horseshoe/", "the proper mode φ was not found");
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art
}

/// All section-2 artifacts from an ephemeris (sampled every `stride` epochs for the analysis),
/// and the summary the later sections use.
pub fn orbital_motion_artifacts(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    stride: usize,
    terms: &TermBudget,
) -> Result<(Vec<Artifact>, OrbitalSummary), OrbitalAnalysisError> {
    let series = [
        element_series(eph, model, Body::Janus, stride)?,
        element_series(eph, model, Body::Epimetheus, stride)?,
    ];
    let (spectra, modes) = analyse_orbits(&series, terms)?;
    let mut out = vec![proper_modes_artifact(&modes)];
    let ae = |w: i32| (-w, w);
    let mut sma_j = term_table(
        "tab:smajan",
        "Semi-major axis of Janus",
        &spectra.semi_major_axis[0],
        &modes,
        &["lambda", "phi", "varpi_J"],
        vec![ae(1), ae(30), ae(1)],
        TermForm {
            convention: SeriesConvention::Cosine,
            amplitude_sign: 1.0,
            amplitude_unit: "km",
        },
    );
    let mut sma_e = term_table(
        "tab:smaepim",
        "Semi-major axis of Epimetheus",
        &spectra.semi_major_axis[1],
        &modes,
        &["lambda", "phi", "varpi_E"],
        vec![ae(1), ae(30), ae(1)],
        TermForm {
            convention: SeriesConvention::Cosine,
            amplitude_sign: 1.0,
            amplitude_unit: "km",
        },
    );
    for (art, body) in [(&mut sma_j, Body::Janus), (&mut sma_e, Body::Epimetheus)] {
        explain_constant_term(art, model, body, mode(&modes, "lambda").map(|m| m.frequency));
    }
    out.push(sma_j);
    out.push(sma_e);
    out.push(term_table(
        "tab:lambjan",
        "Mean longitude of Janus after removal of λ",
        &spectra.mean_longitude_residual[0],
        &modes,
        &["phi", "omega"],
        vec![ae(30), ae(3)],
        TermForm {
            convention: SeriesConvention::Sine,
            amplitude_sign: PAPER_SINE_SIGN,
            amplitude_unit: "rad",
        },
    ));
    out.push(term_table(
        "tab:lambepim",
        "Mean longitude of Epimetheus after removal of λ − π",
        &spectra.mean_longitude_residual[1],
        &modes,
        &["phi"],
        vec![ae(30)],
        TermForm {
            convention: SeriesConvention::Sine,
            amplitude_sign: PAPER_SINE_SIGN,
            amplitude_unit: "rad",
        },
    ));
    out.push(term_table(
        "tab:zjan",
        "z of Janus",
        &spectra.eccentricity_vector[0],
        &modes,
        &["lambda", "phi", "varpi_J"],
        vec![ae(1), ae(6), ae(1)],
        TermForm {
            convention: SeriesConvention::Exponential,
            amplitude_sign: 1.0,
            amplitude_unit: "1",
        },
    ));
    out.push(term_table(
        "tab:zepim",
        "z of Epimetheus",
        &spectra.eccentricity_vector[1],
        &modes,
        &["lambda", "phi", "varpi_E"],
        vec![ae(1), ae(6), ae(1)],
        TermForm {
            convention: SeriesConvention::Exponential,
            amplitude_sign: 1.0,
            amplitude_unit: "1",
        },
    ));
    out.push(term_table(
        "tab:zetajan",
        "ζ of Janus",
        &spectra.inclination_vector[0],
        &modes,
        &["Omega_J", "omega"],
        vec![ae(1), ae(2)],
        TermForm {
            convention: SeriesConvention::Exponential,
            amplitude_sign: 1.0,
            amplitude_unit: "1",
        },
    ));
    out.push(term_table(
        "tab:zetaepim",
        "ζ of Epimetheus",
        &spectra.inclination_vector[1],
        &modes,
        &["phi", "Omega_E", "omega"],
        vec![ae(3), ae(1), ae(2)],
        TermForm {
            convention: SeriesConvention::Exponential,
            amplitude_sign: 1.0,
            amplitude_unit: "1",
        },
    ));
    out.push(drift_artifact(&series));
    let swaps = swap_epochs_years(&series, SWAP_SMOOTHING_DAYS);
    out.push(swap_artifact(
        &series,
        &swaps,
        &spectra.semi_major_axis,
        mode(&modes, "phi").ok_or(OrbitalAnalysisError::ModeNotFound("phi"))?,
    ));
    out.push(horseshoe_artifact(&modes, model));
    out.push(swap_figure_artifact(&series, &swaps)?);
    let representation =
        regenerated_representation(&spectra, &modes, "NAFF of the ephemeris's osculating elements")?;
    let paper_cut = representation.truncated(
        &PAPER_SERIES_LENGTHS,
        "NAFF of the ephemeris's osculating elements, cut to the paper's table lengths",
    );
    let paper_length = representation_distances(eph, model, &paper_cut, stride)?;
    let full = representation_distances(eph, model, &representation, stride)?;
    let by_terms = distance_by_longitude_terms(
        eph,
        model,
        &representation,
        &PAPER_SERIES_LENGTHS,
        &LONGITUDE_TRUNCATION_STUDY,
        stride,
    )?;
    out.push(distance_figure_artifact(
        &paper_length,
        &full,
        &by_terms,
        &swaps,
        least_separation_km(eph),
        0.5,
    ));
    Ok((out, orbital_summary(&series, &spectra, &modes)))
}

/// Number of time bins of the long figure series: with at most two points per bin (see
/// [`min_max_envelope`]) a series stays under 4,000 points.
pub const FIGURE_BINS: usize = 1800;

/// Running mean of `values` over `window` samples, centred: entry i averages samples
/// i − window/2 … i − window/2 + window − 1 (shorter windows at the ends).
fn centred_running_mean(values: &[f64], window: usize) -> Vec<f64> {
    let n = values.len();
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + values[i];
    }
    (0..n)
        .map(|i| {
            let lo = i.saturating_sub(window / 2);
            let hi = (lo + window).min(n);
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Duration (years) of one swap of a semi-major-axis series: the time the running mean over
/// `smoothing_days` takes to go from 10 % to 90 % of its jump between the plateau levels (the
/// means over 0.5–1.5 y before and after the swap at `swap_years`). `None` when the plateaus
/// are not both inside the series.
pub fn swap_transition_years(s: &ElementSeries, swap_years: f64, smoothing_days: f64) -> Option<f64> {
    let index_of = |t: f64| ((t - s.start_years) / s.step_years).round();
    let (first, last) = (index_of(swap_years - 1.5), index_of(swap_years + 1.5));
    if first < 0.0 || last >= s.len() as f64 {
        return None;
    }
    let (first, last) = (first as usize, last as usize);
    let window = ((smoothing_days / DAYS_PER_JULIAN_YEAR) / s.step_years)
        .round()
        .max(1.0) as usize;
    let smooth = centred_running_mean(&s.semi_major_axis_km[first..=last], window);
    let time = |i: usize| s.time_years(first + i);
    let mean_between = |t0: f64, t1: f64| {
        let v: Vec<f64> = (0..smooth.len())
            .filter(|&i| time(i) >= t0 && time(i) <= t1)
            .map(|i| s.semi_major_axis_km[first + i])
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let before = mean_between(swap_years - 1.5, swap_years - 0.5);
    let after = mean_between(swap_years + 0.5, swap_years + 1.5);
    let jump = after - before;
    if jump == 0.0 {
        return None;
    }
    // Fraction of the jump made, and the first epochs past 10 % and past 90 % (interpolated).
    let fraction: Vec<f64> = smooth.iter().map(|v| (v - before) / jump).collect();
    let crossing = |level: f64| -> Option<f64> {
        (1..fraction.len())
            .find(|&i| fraction[i - 1] < level && fraction[i] >= level)
            .map(|i| {
                let f = (level - fraction[i - 1]) / (fraction[i] - fraction[i - 1]);
                time(i - 1) + f * s.step_years
            })
    };
    Some(crossing(0.9)? - crossing(0.1)?)
}

/// `fig:swap`: (a) the semi-major axis of Epimetheus over the whole span, (b) a zoom on the
/// first swap after J2000, (c) the semi-major axis of Janus, (d) the mean longitude of
/// Epimetheus minus its least-squares straight line. Values: the fitted slope of (d) (key
/// `text:swap/Epimetheus/lambda_slope_removed_rad_per_year`) and the swap duration of (b)
/// (`text:swap/transition/duration_months`, 10–90 % of the smoothed jump, mean over the swaps).
pub fn swap_figure_artifact(
    series: &[ElementSeries; 2],
    swaps_years: &[f64],
) -> Result<Artifact, OrbitalAnalysisError> {
    let [janus, epimetheus] = series;
    if epimetheus.len() < 3 {
        return Err(OrbitalAnalysisError::TooShort("fig:swap needs at least 3 epochs"));
    }
    let mut art = Artifact::new("fig:swap", "The orbital swap", Section::OrbitalMotion);
    let years = |s: &ElementSeries| {
        (0..s.len())
            .map(|i| 2000.0 + s.time_years(i))
            .collect::<Vec<f64>>()
    };
    let (t_e, t_j) = (years(epimetheus), years(janus));
    // The envelopes are drawn as points: as a line, the alternating minima and maxima would
    // zigzag and the stroke joins would spike out of the panel.
    let band = |name: &str, t: &[f64], y: &[f64]| {
        let (x, y) = min_max_envelope(t, y, FIGURE_BINS);
        Series {
            name: name.into(),
            x,
            y,
            points: true,
        }
    };
    let panel_a = Panel {
        title: "(a) semi-major axis of Epimetheus".into(),
        x_label: "year (TDB)".into(),
        y_label: "a (km)".into(),
        series: vec![band(
            "a_E (min/max per bin)",
            &t_e,
            &epimetheus.semi_major_axis_km,
        )],
    };
    // (b): ±0.6 y around the first swap after J2000 (or the one nearest J2000); without a
    // swap in the span, around its middle, so that the figure keeps its four panels.
    let zoom_swap = swaps_years.iter().copied().find(|&t| t > 0.0).or_else(|| {
        swaps_years
            .iter()
            .copied()
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
    });
    let (zoom_centre, zoom_title) = match zoom_swap {
        Some(t0) => (t0, format!("(b) zoom on the swap of {:.2}", 2000.0 + t0)),
        None => {
            art.owe("text:swap/transition/", "no swap inside the ephemeris span");
            let middle = 0.5 * (epimetheus.time_years(0) + epimetheus.time_years(epimetheus.len() - 1));
            (
                middle,
                "(b) no swap in the span: ±0.6 y around its middle".to_string(),
            )
        }
    };
    let idx: Vec<usize> = (0..epimetheus.len())
        .filter(|&i| (epimetheus.time_years(i) - zoom_centre).abs() <= 0.6)
        .collect();
    let zoom_t: Vec<f64> = idx.iter().map(|&i| t_e[i]).collect();
    let zoom_a: Vec<f64> = idx.iter().map(|&i| epimetheus.semi_major_axis_km[i]).collect();
    let panel_b = Panel {
        title: zoom_title,
        x_label: "year (TDB)".into(),
        y_label: "a (km)".into(),
        series: vec![band("a_E", &zoom_t, &zoom_a)],
    };
    let panel_c = Panel {
        title: "(c) semi-major axis of Janus".into(),
        x_label: "year (TDB)".into(),
        y_label: "a (km)".into(),
        series: vec![band("a_J (min/max per bin)", &t_j, &janus.semi_major_axis_km)],
    };
    // (d): λ_E minus its least-squares line over the whole span (our own slope).
    let t_rel: Vec<f64> = (0..epimetheus.len()).map(|i| epimetheus.time_years(i)).collect();
    let LineFit {
        slope,
        slope_sigma,
        intercept,
        ..
    } = fit_line(&t_rel, &epimetheus.mean_longitude_rad);
    let detrended: Vec<f64> = t_rel
        .iter()
        .zip(&epimetheus.mean_longitude_rad)
        .map(|(t, l)| l - (slope * t + intercept))
        .collect();
    let panel_d = Panel {
        title: format!("(d) mean longitude of Epimetheus minus {slope:.8} rad/y · t"),
        x_label: "year (TDB)".into(),
        y_label: "λ_E − fitted line (rad)".into(),
        series: vec![Series {
            points: false,
            ..band("λ_E detrended", &t_e, &detrended)
        }],
    };
    art.figure = Some(Figure {
        panels: vec![panel_a, panel_b, panel_c, panel_d],
        columns: 2,
    });
    art.push(RegeneratedValue::new(
        "text:swap/Epimetheus/lambda_slope_removed_rad_per_year",
        slope,
        "rad/y",
    ));
    let durations: Vec<f64> = swaps_years
        .iter()
        .filter_map(|&t| swap_transition_years(epimetheus, t, 10.0))
        .collect();
    let mut rows = vec![vec![
        "slope removed from λ_E (rad/y)".to_string(),
        format!("{slope:.8} ± {slope_sigma:.1e}"),
    ]];
    if !durations.is_empty() {
        let mean_months = durations.iter().sum::<f64>() / durations.len() as f64 * 12.0;
        art.push(RegeneratedValue::new(
            "text:swap/transition/duration_months",
            mean_months,
            "month",
        ));
        rows.push(vec![
            "swap duration of a_E, 10–90 % of the jump (months)".into(),
            format!("{mean_months:.2} (mean of {} swaps)", durations.len()),
        ]);
    }
    if durations.is_empty() && !swaps_years.is_empty() {
        art.owe(
            "text:swap/transition/",
            "no swap has both of its 1-year plateaus inside the ephemeris span",
        );
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art.note("All panels: the analysed samples reduced to the smallest and largest value of each of 1,800 time bins, so the plateau thickness (short-period terms) is drawn at its true width; (a)–(c) as points.");
    art.note("The slope removed in (d) is the least-squares line through the unwrapped mean longitude of Epimetheus over the whole span (1σ from the scatter about it). The swap duration is the time the 10-day running mean of a_E takes from 10 % to 90 % of its jump between the 1-year plateau means either side of each swap.");
    Ok(art)
}

/// The quasi-periodic representation regenerated by the analysis: a, z, ζ are the NAFF
/// spectra of each body; λ is the proper mode λ (minus π for Epimetheus) plus the spectrum of
/// the mean-longitude residual.
pub fn regenerated_representation(
    spectra: &OrbitalSpectra,
    modes: &ProperModes,
    origin: &str,
) -> Result<OrbitalRepresentation, OrbitalAnalysisError> {
    let lambda = mode(modes, "lambda").ok_or(OrbitalAnalysisError::ModeNotFound("lambda"))?;
    let body = |b: usize, body: Body, offset_rad: f64| {
        let mut mean_longitude_rad = QuasiPeriodicSeries::from_spectrum(&spectra.mean_longitude_residual[b]);
        // The linear part is rate·(t − epoch) + offset; the proper mode is given at J2000.
        mean_longitude_rad.linear_rate = lambda.frequency;
        mean_longitude_rad.linear_offset =
            lambda.phase_rad + offset_rad + lambda.frequency * mean_longitude_rad.epoch;
        BodyRepresentation {
            body,
            semi_major_axis_km: QuasiPeriodicSeries::from_spectrum(&spectra.semi_major_axis[b]),
            mean_longitude_rad,
            eccentricity_vector: QuasiPeriodicSeries::from_spectrum(&spectra.eccentricity_vector[b]),
            inclination_vector: QuasiPeriodicSeries::from_spectrum(&spectra.inclination_vector[b]),
        }
    };
    Ok(OrbitalRepresentation {
        janus: body(0, Body::Janus, 0.0),
        epimetheus: body(1, Body::Epimetheus, -PI),
        origin: origin.into(),
    })
}

/// Distances between the ephemeris positions and the positions rebuilt from a representation.
#[derive(Debug, Clone, PartialEq)]
pub struct RepresentationDistances {
    /// Epochs, Julian years from J2000.
    pub times_years: Vec<f64>,
    /// Distance (km) at each epoch, [Janus, Epimetheus].
    pub distance_km: [Vec<f64>; 2],
}

/// At every `stride`-th epoch of `eph`: the distance between each body's ephemeris position
/// and the position rebuilt from `rep` (elements with μ = G(M♄ + m) of the model).
pub fn representation_distances(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    stride: usize,
) -> Result<RepresentationDistances, OrbitalAnalysisError> {
    let sub = eph.subsample(0, stride)?;
    let times_years: Vec<f64> = (0..sub.len())
        .map(|i| sub.time_days(i) / DAYS_PER_JULIAN_YEAR)
        .collect();
    let mut distance_km = [Vec::with_capacity(sub.len()), Vec::with_capacity(sub.len())];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let series = rep.body(body);
        let mu = model.two_body_mu_km3_s2(body);
        for (i, &t) in times_years.iter().enumerate() {
            let rebuilt =
                series
                    .position_km(t, mu)
                    .map_err(|source| OrbitalAnalysisError::RebuiltElements {
                        body: body.name(),
                        time_years: t,
                        source,
                    })?;
            let truth = sub
                .body_state(i, body)
                .ok_or(OrbitalAnalysisError::TooShort(
                    "epoch index outside the ephemeris",
                ))?
                .position_km;
            let d = ((rebuilt[0] - truth[0]).powi(2)
                + (rebuilt[1] - truth[1]).powi(2)
                + (rebuilt[2] - truth[2]).powi(2))
            .sqrt();
            distance_km[b].push(d);
        }
    }
    Ok(RepresentationDistances {
        times_years,
        distance_km,
    })
}

/// Smallest Janus–Epimetheus distance over the epochs of `eph`: (epoch in years from J2000, km).
pub fn least_separation_km(eph: &SampledEphemeris) -> Option<(f64, f64)> {
    eph.states()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            (
                i,
                ((s[0] - s[6]).powi(2) + (s[1] - s[7]).powi(2) + (s[2] - s[8]).powi(2)).sqrt(),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, d)| (eph.time_days(i) / DAYS_PER_JULIAN_YEAR, d))
}

/// Lengths of the paper's printed series, per body [Janus, Epimetheus]: the number of rows of
/// tab:smajan / tab:smaepim (a, with its constant), tab:lambjan / tab:lambepim (λ after its
/// proper mode), tab:zjan / tab:zepim (z) and tab:zetajan / tab:zetaepim (ζ). These are the
/// truncation of the representation whose error the paper draws in fig:distance.
pub const PAPER_SERIES_LENGTHS: [SeriesLengths; 2] = [
    SeriesLengths {
        semi_major_axis: 21,
        mean_longitude: 4,
        eccentricity_vector: 7,
        inclination_vector: 2,
    },
    SeriesLengths {
        semi_major_axis: 18,
        mean_longitude: 5,
        eccentricity_vector: 9,
        inclination_vector: 4,
    },
];

/// Numbers of λ terms of the truncation study of fig:distance.
pub const LONGITUDE_TRUNCATION_STUDY: [usize; 5] = [2, 3, 5, 7, 9];

/// Largest distance of each body [Janus, Epimetheus] (km).
pub fn largest_distances_km(distances: &RepresentationDistances) -> [f64; 2] {
    [0, 1].map(|b| distances.distance_km[b].iter().copied().fold(0.0, f64::max))
}

/// The largest distances [Janus, Epimetheus] (km) when the λ series of both bodies keep
/// `count` terms (the other series as in `lengths`), for each count of `counts`: the Gibbs
/// (truncation) error at the swaps shrinks as terms are added.
pub fn distance_by_longitude_terms(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    rep: &OrbitalRepresentation,
    lengths: &[SeriesLengths; 2],
    counts: &[usize],
    stride: usize,
) -> Result<Vec<(usize, [f64; 2])>, OrbitalAnalysisError> {
    counts
        .iter()
        .map(|&count| {
            let cut = lengths.map(|l| SeriesLengths {
                mean_longitude: count,
                ..l
            });
            let d = representation_distances(eph, model, &rep.truncated(&cut, "λ truncation study"), stride)?;
            Ok((count, largest_distances_km(&d)))
        })
        .collect()
}

/// `fig:distance`: the distance between the ephemeris and the regenerated quasi-periodic
/// representation, Janus (left) and Epimetheus (right), drawn as the largest value of each of
/// [`FIGURE_BINS`] time bins, for the series cut to the paper's table lengths
/// (`paper_length`, whose largest distance is `text:distance/<body>/max_qp_error_km`) and for
/// every term the analysis kept (`full`). Also: the largest distance farther than
/// `swap_margin_years` from every swap, the study of the λ truncation
/// (`by_longitude_terms`), and the least Janus–Epimetheus distance of the ephemeris
/// (`text:distance/Janus-Epimetheus/least_distance_km`).
pub fn distance_figure_artifact(
    paper_length: &RepresentationDistances,
    full: &RepresentationDistances,
    by_longitude_terms: &[(usize, [f64; 2])],
    swaps_years: &[f64],
    least_separation: Option<(f64, f64)>,
    swap_margin_years: f64,
) -> Artifact {
    let mut art = Artifact::new(
        "fig:distance",
        "Distance between the ephemeris and the periodic representation",
        Section::OrbitalMotion,
    );
    let mut panels = vec![];
    let mut rows = vec![];
    let far_from_swaps = |d: &RepresentationDistances, b: usize| {
        d.times_years
            .iter()
            .zip(&d.distance_km[b])
            .filter(|(t, _)| swaps_years.iter().all(|s| (*t - s).abs() > swap_margin_years))
            .map(|(_, v)| *v)
            .fold(0.0, f64::max)
    };
    let (worst_paper, worst_full) = (largest_distances_km(paper_length), largest_distances_km(full));
    let drawn = [
        (paper_length, "series cut as the paper's tables"),
        (full, "every term kept"),
    ]
    .map(|(d, name)| {
        (
            d,
            name,
            d.times_years.iter().map(|t| 2000.0 + t).collect::<Vec<f64>>(),
        )
    });
    // The paper prints the largest distance of Epimetheus only; Janus' goes beyond it.
    art.beyond_paper("text:distance/Janus/");
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let series = drawn
            .iter()
            .map(|(d, name, years)| {
                let (x, y) = max_per_bin(years, &d.distance_km[b], FIGURE_BINS);
                Series {
                    name: (*name).into(),
                    x,
                    y,
                    points: true,
                }
            })
            .collect();
        panels.push(Panel {
            title: body.name().into(),
            x_label: "year (TDB)".into(),
            y_label: "distance (km)".into(),
            series,
        });
        art.push(RegeneratedValue::new(
            format!("text:distance/{}/max_qp_error_km", body.name()),
            worst_paper[b],
            "km",
        ));
        rows.push(vec![
            body.name().into(),
            format!("{:.0}", worst_paper[b]),
            format!("{:.0}", far_from_swaps(paper_length, b)),
            format!("{:.0}", worst_full[b]),
            format!("{:.0}", far_from_swaps(full, b)),
        ]);
    }
    for (count, worst) in by_longitude_terms {
        rows.push(vec![
            format!("λ series of {count} terms (others as the paper's)"),
            format!("{:.0} / {:.0}", worst[0], worst[1]),
            String::new(),
            String::new(),
            String::new(),
        ]);
    }
    art.figure = Some(Figure { panels, columns: 2 });
    if let Some((t, d)) = least_separation {
        art.push(RegeneratedValue::new(
            "text:distance/Janus-Epimetheus/least_distance_km",
            d,
            "km",
        ));
        art.note(format!(
            "Least Janus–Epimetheus distance of the ephemeris: {d:.0} km, at {:.3}.",
            2000.0 + t
        ));
    }
    art.table = Some(TableRows {
        header: vec![
            "body".into(),
            "largest distance, paper's lengths (km)".into(),
            format!("same, farther than {swap_margin_years} y from a swap (km)"),
            "largest distance, every term (km)".into(),
            format!("same, farther than {swap_margin_years} y from a swap (km)"),
        ],
        rows,
    });
    art.note("Positions rebuilt from the regenerated series of a, λ, z, ζ (elements with μ = G(M♄ + m)) against the ephemeris positions at the analysis epochs; the points are the largest distance of each of 1,800 time bins. The regenerated value is for our series cut to the number of terms the paper prints in its tables (tab:smajan … tab:zetaepim), the representation whose error the paper draws; the rows on the λ series show that the error at the swaps is the truncation (Gibbs) error of the mean longitude, whose coefficients fall off only as the square of the harmonic order of φ.");
    art
}

/// Largest position error (km, either body) of a natural cubic spline through every
/// `stride`-th epoch of `fine`, at the epochs it leaves out (section 2.3's held-out check),
/// away from the first and last 2 days where the natural end condition dominates.
pub fn held_out_spline_error_km(fine: &SampledEphemeris, stride: usize) -> Result<f64, OrbitalAnalysisError> {
    let coarse = fine.subsample(0, stride)?;
    let spline = coarse.to_spline()?;
    let (t0, t1) = (
        coarse.time_days(0) + 2.0,
        coarse.time_days(coarse.len() - 1) - 2.0,
    );
    let mut worst: f64 = 0.0;
    for i in 0..fine.len() {
        if i % stride == 0 {
            continue;
        }
        let t = fine.time_days(i);
        if t < t0 || t > t1 {
            continue;
        }
        let truth = fine.state(i).expect("index in range");
        let v = spline
            .evaluate(t)
            .map_err(crate::ephemeris::EphemerisError::from)?;
        for b in 0..2 {
            let d = ((v[6 * b] - truth[6 * b]).powi(2)
                + (v[6 * b + 1] - truth[6 * b + 1]).powi(2)
                + (v[6 * b + 2] - truth[6 * b + 2]).powi(2))
            .sqrt();
            worst = worst.max(d);
        }
    }
    Ok(worst)
}

/// `text:interpolation`: held-out spline errors at 3 h and 1 h steps, from an ephemeris
/// sampled every 30 min (`fine`, a short span suffices: the error depends on the local
/// orbit, not on the date).
pub fn interpolation_artifact(fine_30_min: &SampledEphemeris) -> Result<Artifact, OrbitalAnalysisError> {
    let mut art = Artifact::new(
        "text:interpolation",
        "Interpolation error of the cubic splines",
        Section::OrbitalMotion,
    );
    let e1 = held_out_spline_error_km(fine_30_min, 2)?;
    let e3 = held_out_spline_error_km(fine_30_min, 6)?;
    art.push(RegeneratedValue::new(
        "text:interpolation/3h/max_error_km",
        e3,
        "km",
    ));
    art.push(RegeneratedValue::new(
        "text:interpolation/1h/max_error_km",
        e1,
        "km",
    ));
    art.table = Some(TableRows {
        header: vec![
            "sampling step".into(),
            "largest held-out position error (km)".into(),
        ],
        rows: vec![
            vec!["3 h".into(), format!("{e3:.1}")],
            vec!["1 h".into(), format!("{e1:.2}")],
        ],
    });
    art.note(format!(
        "Natural cubic splines through the built-in ephemeris states sampled at 3 h and 1 h, compared with the integrated positions at the left-out 30-min epochs over {:.1} years around J2000 (the first and last 2 days excluded).",
        (fine_30_min.time_days(fine_30_min.len() - 1) - fine_30_min.time_days(0)) / DAYS_PER_JULIAN_YEAR
    ));
    Ok(art)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelopes_keep_the_extremes_and_the_point_budget() {
        // A fast oscillation riding on a slow one, with one narrow spike.
        let n: usize = 100_003;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let mut y: Vec<f64> = x
            .iter()
            .map(|t| (0.01 * t).sin() + 0.1 * (7.0 * t).sin())
            .collect();
        y[54_321] = 5.0;
        let (ex, ey) = min_max_envelope(&x, &y, 500);
        assert!(ex.len() <= 1000 && ex.len() >= 500);
        assert!(ex.windows(2).all(|w| w[0] < w[1]));
        let max = y.iter().copied().fold(f64::MIN, f64::max);
        let min = y.iter().copied().fold(f64::MAX, f64::min);
        assert_eq!(ey.iter().copied().fold(f64::MIN, f64::max), max);
        assert_eq!(ey.iter().copied().fold(f64::MAX, f64::min), min);
        // Each kept point is a sample of the original series.
        assert!(ex
            .iter()
            .zip(&ey)
            .all(|(t, v)| y[(t / 0.01).round() as usize] == *v));
        let (mx, my) = max_per_bin(&x, &y, 500);
        assert!(mx.len() <= 500);
        assert_eq!(my.iter().copied().fold(f64::MIN, f64::max), 5.0);
        assert!(mx.contains(&x[54_321]));
        // Within each bin the kept maximum is not below any sample of that bin.
        let run = n.div_ceil(500);
        for (k, v) in my.iter().enumerate() {
            let bin = &y[k * run..((k + 1) * run).min(n)];
            assert!(bin.iter().all(|s| s <= v));
        }
    }

    #[test]
    fn swap_figure_without_a_swap_keeps_four_drawable_panels_and_owes_the_duration() {
        // Two years of a quiet coorbital pair: no swap, yet every panel has data.
        let step = 1.0 / 365.25;
        let n = 730;
        let series = |body, a0: f64, lambda0: f64| ElementSeries {
            body,
            start_years: -1.0,
            step_years: step,
            semi_major_axis_km: (0..n).map(|i| a0 + (40.0 * i as f64).sin()).collect(),
            mean_longitude_rad: (0..n)
                .map(|i| lambda0 + 3304.0 * (-1.0 + i as f64 * step))
                .collect(),
            eccentricity_vector: vec![Complex64::new(0.0, 0.0); n],
            inclination_vector: vec![Complex64::new(0.0, 0.0); n],
        };
        let pair = [
            series(Body::Janus, 151_460.0, 0.0),
            series(Body::Epimetheus, 151_410.0, PI),
        ];
        let art = swap_figure_artifact(&pair, &[]).unwrap();
        let figure = art.figure.as_ref().unwrap();
        assert_eq!(figure.panels.len(), 4);
        assert!(figure
            .panels
            .iter()
            .all(|p| p.series.iter().any(|s| !s.x.is_empty() && s.x.len() == s.y.len())));
        assert!(art
            .missing
            .iter()
            .any(|m| m.key_prefix == "text:swap/transition/"));
        // The fitted slope of a pure line is its rate.
        let slope = art
            .values
            .iter()
            .find(|v| v.key.ends_with("lambda_slope_removed_rad_per_year"))
            .unwrap()
            .value;
        assert!((slope - 3304.0).abs() < 1e-9);
    }

    #[test]
    fn swap_transition_of_a_smooth_step_is_its_10_to_90_percent_time() {
        // a(t) = a0 + A tanh((t − t0)/τ): 10 % → 90 % of the jump takes 2 τ atanh(0.8).
        let tau = 0.1;
        let t0 = 0.3;
        let step = 1.0 / 365.25;
        let n = (6.0 / step) as usize;
        let a: Vec<f64> = (0..n)
            .map(|i| 151_400.0 + 40.0 * ((-3.0 + i as f64 * step - t0) / tau).tanh())
            .collect();
        let s = ElementSeries {
            body: Body::Epimetheus,
            start_years: -3.0,
            step_years: step,
            semi_major_axis_km: a,
            mean_longitude_rad: vec![0.0; n],
            eccentricity_vector: vec![Complex64::new(0.0, 0.0); n],
            inclination_vector: vec![Complex64::new(0.0, 0.0); n],
        };
        let expected = 2.0 * tau * 0.8f64.atanh();
        let got = swap_transition_years(&s, t0, 1.0).unwrap();
        assert!((got - expected).abs() < 2.0 * step, "{got} vs {expected}");
        // Plateaus outside the series: no duration.
        assert!(swap_transition_years(&s, 2.0, 1.0).is_none());
    }
}
