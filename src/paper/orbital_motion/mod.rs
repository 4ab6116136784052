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
use crate::key::{Column, Label};
use crate::naff::combination::{Fundamental, SeriesConvention};
use crate::naff::series::QuasiPeriodicSeries;
use crate::naff::{analyse, NaffOptions, Signal, Spectrum};
use crate::numerics::binning::{max_per_bin, min_max_band};
use crate::numerics::fit::{fit_line, LineFit};
use crate::numerics::roots::{bisect_by, bracket_of, Halving, FULL_PRECISION_HALVINGS};
use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, TableRows,
};
use crate::paper::orbital_representation::PAPER_SINE_SIGN;
use crate::paper::term_tables::name_terms;
use crate::params::Body;
use crate::units::{Unit, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use num_complex::Complex64;
use std::convert::Infallible;
use std::f64::consts::PI;

mod distances;
mod swaps;
mod tables;

pub use distances::*;
pub use swaps::*;
pub use tables::*;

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

/// e^{iλ} of a mean longitude series.
fn exp_lambda(s: &ElementSeries) -> Vec<Complex64> {
    s.mean_longitude_rad
        .iter()
        .map(|&l| Complex64::from_polar(1.0, l))
        .collect()
}

/// A secular mode `name`: the strongest term of `spec` slower than 100 rad/y.
fn secular_mode(name: &'static str, spec: &Spectrum) -> Result<Fundamental, OrbitalAnalysisError> {
    let term = strongest_where(spec, |w| w.abs() < 100.0).ok_or(OrbitalAnalysisError::ModeNotFound(name))?;
    Ok(fundamental(name, term))
}

/// The proper modes from λ and φ and the spectra of z and ζ of [Janus, Epimetheus]: the
/// pericentre and node modes of each body, and ω when ζ_J has it.
fn proper_modes(
    lambda: Fundamental,
    phi: Fundamental,
    z: &[Spectrum; 2],
    zeta: &[Spectrum; 2],
) -> Result<ProperModes, OrbitalAnalysisError> {
    let mut modes = vec![
        lambda,
        phi,
        secular_mode("varpi_J", &z[0])?,
        secular_mode("varpi_E", &z[1])?,
        secular_mode("Omega_J", &zeta[0])?,
        secular_mode("Omega_E", &zeta[1])?,
    ];
    // ω: the long-period term of ζ_J (slower than the resolution of φ's harmonics).
    let omega = strongest_where(&zeta[0], |w| w.abs() < SLOW_MODE_MAX_FREQUENCY_RAD_PER_YEAR)
        .map(|t| fundamental("omega", t));
    modes.extend(omega);
    Ok(modes)
}

/// The spectra of the mean longitudes after removal of the proper mode λ (and of π for
/// Epimetheus), wrapped to ±π, [Janus, Epimetheus].
fn mean_longitude_residual_spectra(
    series: &[ElementSeries; 2],
    lambda: &Fundamental,
    terms: usize,
) -> Result<[Spectrum; 2], OrbitalAnalysisError> {
    let residual = |s: &ElementSeries, offset: f64| -> Vec<f64> {
        (0..s.len())
            .map(|i| {
                s.mean_longitude_rad[i] - (lambda.frequency * s.time_years(i) + lambda.phase_rad + offset)
            })
            .map(|x| x - (2.0 * PI) * (x / (2.0 * PI)).round())
            .collect()
    };
    let [j, e] = series;
    Ok([
        naff_real("lambda_J - lambda", j, residual(j, 0.0), terms)?,
        naff_real("lambda_E - lambda + pi", e, residual(e, -PI), terms)?,
    ])
}

/// Frequency analysis of both bodies and their proper modes.
pub fn analyse_orbits(
    series: &[ElementSeries; 2],
    terms: &TermBudget,
) -> Result<(OrbitalSpectra, ProperModes), OrbitalAnalysisError> {
    let [j, e] = series;
    let lam_j = naff_complex("exp(i lambda_J)", j, exp_lambda(j), 1)?;
    let lambda = fundamental("lambda", lam_j.terms[0]);
    let a_j = naff_real("a_J", j, j.semi_major_axis_km.clone(), terms.semi_major_axis)?;
    let a_e = naff_real("a_E", e, e.semi_major_axis_km.clone(), terms.semi_major_axis)?;
    // φ: the strongest slow periodic term of a_J; its phase is that of a positive cos φ term.
    let phi_term =
        strongest_where(&a_j, |w| w > 0.0 && w < 5.0).ok_or(OrbitalAnalysisError::ModeNotFound("phi"))?;
    let phi = fundamental("phi", phi_term);
    let (z_budget, zeta_budget) = (terms.eccentricity_vector, terms.inclination_vector);
    let z = [
        naff_complex("z_J", j, j.eccentricity_vector.clone(), z_budget)?,
        naff_complex("z_E", e, e.eccentricity_vector.clone(), z_budget)?,
    ];
    let zeta = [
        naff_complex("zeta_J", j, j.inclination_vector.clone(), zeta_budget)?,
        naff_complex("zeta_E", e, e.inclination_vector.clone(), zeta_budget)?,
    ];
    let modes = proper_modes(lambda.clone(), phi, &z, &zeta)?;
    let mean_longitude_residual = mean_longitude_residual_spectra(series, &lambda, terms.mean_longitude)?;
    let lam_e = naff_complex("exp(i lambda_E)", e, exp_lambda(e), 1)?;
    Ok((
        OrbitalSpectra {
            mean_longitude_exp: [lam_j, lam_e],
            semi_major_axis: [a_j, a_e],
            mean_longitude_residual,
            eccentricity_vector: z,
            inclination_vector: zeta,
        },
        modes,
    ))
}

fn mode<'a>(modes: &'a ProperModes, name: &str) -> Option<&'a Fundamental> {
    modes.iter().find(|m| m.name == name)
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

/// How the paper prints a term of a (cosine, km).
const SEMI_MAJOR_AXIS_FORM: TermForm = TermForm {
    convention: SeriesConvention::Cosine,
    amplitude_sign: 1.0,
    amplitude_unit: Unit::Km,
};

/// How the paper prints a term of λ after removal of the proper mode (sine, rad).
const MEAN_LONGITUDE_FORM: TermForm = TermForm {
    convention: SeriesConvention::Sine,
    amplitude_sign: PAPER_SINE_SIGN,
    amplitude_unit: Unit::Rad,
};

/// How the paper prints a term of z or ζ (complex exponential, no unit).
const VECTOR_FORM: TermForm = TermForm {
    convention: SeriesConvention::Exponential,
    amplitude_sign: 1.0,
    amplitude_unit: Unit::One,
};

/// The coefficient range −w … w.
fn within(w: i32) -> (i32, i32) {
    (-w, w)
}

/// The printed term tables of a and λ (`tab:smajan`, `tab:smaepim`, `tab:lambjan`, `tab:lambepim`).
fn longitude_term_tables(spectra: &OrbitalSpectra) -> [TermTableSpec<'_>; 4] {
    [
        TermTableSpec {
            label: "tab:smajan",
            title: "Semi-major axis of Janus",
            spectrum: &spectra.semi_major_axis[0],
            names: &["lambda", "phi", "varpi_J"],
            ranges: vec![within(1), within(30), within(1)],
            form: SEMI_MAJOR_AXIS_FORM,
        },
        TermTableSpec {
            label: "tab:smaepim",
            title: "Semi-major axis of Epimetheus",
            spectrum: &spectra.semi_major_axis[1],
            names: &["lambda", "phi", "varpi_E"],
            ranges: vec![within(1), within(30), within(1)],
            form: SEMI_MAJOR_AXIS_FORM,
        },
        TermTableSpec {
            label: "tab:lambjan",
            title: "Mean longitude of Janus after removal of λ",
            spectrum: &spectra.mean_longitude_residual[0],
            names: &["phi", "omega"],
            ranges: vec![within(30), within(3)],
            form: MEAN_LONGITUDE_FORM,
        },
        TermTableSpec {
            label: "tab:lambepim",
            title: "Mean longitude of Epimetheus after removal of λ − π",
            spectrum: &spectra.mean_longitude_residual[1],
            names: &["phi"],
            ranges: vec![within(30)],
            form: MEAN_LONGITUDE_FORM,
        },
    ]
}

/// The printed term tables of z and ζ (`tab:zjan`, `tab:zepim`, `tab:zetajan`, `tab:zetaepim`).
fn vector_term_tables(spectra: &OrbitalSpectra) -> [TermTableSpec<'_>; 4] {
    [
        TermTableSpec {
            label: "tab:zjan",
            title: "z of Janus",
            spectrum: &spectra.eccentricity_vector[0],
            names: &["lambda", "phi", "varpi_J"],
            ranges: vec![within(1), within(6), within(1)],
            form: VECTOR_FORM,
        },
        TermTableSpec {
            label: "tab:zepim",
            title: "z of Epimetheus",
            spectrum: &spectra.eccentricity_vector[1],
            names: &["lambda", "phi", "varpi_E"],
            ranges: vec![within(1), within(6), within(1)],
            form: VECTOR_FORM,
        },
        TermTableSpec {
            label: "tab:zetajan",
            title: "ζ of Janus",
            spectrum: &spectra.inclination_vector[0],
            names: &["Omega_J", "omega"],
            ranges: vec![within(1), within(2)],
            form: VECTOR_FORM,
        },
        TermTableSpec {
            label: "tab:zetaepim",
            title: "ζ of Epimetheus",
            spectrum: &spectra.inclination_vector[1],
            names: &["phi", "Omega_E", "omega"],
            ranges: vec![within(3), within(1), within(2)],
            form: VECTOR_FORM,
        },
    ]
}

/// The eight printed term tables of section 2, the constant terms of a explained.
fn section_term_tables(
    spectra: &OrbitalSpectra,
    modes: &ProperModes,
    model: &SaturnSystemModel,
) -> Vec<Artifact> {
    let specs = longitude_term_tables(spectra)
        .into_iter()
        .chain(vector_term_tables(spectra));
    let constant_of = [("tab:smajan", Body::Janus), ("tab:smaepim", Body::Epimetheus)];
    let lambda = mode(modes, "lambda").map(|m| m.frequency);
    specs
        .map(|spec| {
            let mut art = term_table(
                spec.label,
                spec.title,
                spec.spectrum,
                modes,
                spec.names,
                spec.ranges,
                spec.form,
            );
            if let Some((_, body)) = constant_of.into_iter().find(|(l, _)| *l == spec.label) {
                explain_constant_term(&mut art, model, body, lambda);
            }
            art
        })
        .collect()
}

/// `fig:distance`: the regenerated representation, cut to the paper's lengths and whole, and
/// with shorter λ series, against the ephemeris.
fn distance_artifact(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    stride: usize,
    spectra: &OrbitalSpectra,
    modes: &ProperModes,
    swaps: &[f64],
) -> Result<Artifact, OrbitalAnalysisError> {
    let representation =
        regenerated_representation(spectra, modes, "NAFF of the ephemeris's osculating elements")?;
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
    Ok(distance_figure_artifact(
        &paper_length,
        &full,
        &by_terms,
        swaps,
        least_separation_km(eph),
        0.5,
    ))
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
    out.extend(section_term_tables(&spectra, &modes, model));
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
    out.push(distance_artifact(eph, model, stride, &spectra, &modes, &swaps)?);
    Ok((out, orbital_summary(&series, &spectra, &modes)))
}

/// One printed term table of section 2: its label and title, the analysed signal, the proper
/// modes of its combinations with the range of each integer coefficient, how the paper prints
/// a term.
struct TermTableSpec<'a> {
    label: &'static str,
    title: &'static str,
    spectrum: &'a Spectrum,
    names: &'static [&'static str],
    ranges: Vec<(i32, i32)>,
    form: TermForm,
}

/// Number of time bins of the long figure series: with at most two points per bin (see
/// [`crate::numerics::binning::min_max_envelope`], one bin for [`min_max_band`]) a series stays under
/// 4,000 points.
pub const FIGURE_BINS: usize = 1800;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::binning::min_max_envelope;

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
            .any(|m| m.key_prefix == "text:swap/transition/".into()));
        // The fitted slope of a pure line is its rate.
        let slope = art
            .values
            .iter()
            .find(|v| v.key.column == "lambda_slope_removed_rad_per_year")
            .unwrap()
            .value;
        assert!((slope - 3304.0).abs() < 1e-9);
    }

    #[test]
    fn swap_transition_of_a_smooth_step_follows_the_tanh_law_at_each_level() {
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
        let got = swap_transition_years(&s, t0, 1.0, 0.1).unwrap();
        assert!((got - expected).abs() < 2.0 * step, "{got} vs {expected}");
        // 2 % → 98 %: 2 τ atanh(0.96), the same law at another level.
        let expected_2_98 = 2.0 * tau * 0.96f64.atanh();
        let got_2_98 = swap_transition_years(&s, t0, 1.0, 0.02).unwrap();
        assert!(
            (got_2_98 - expected_2_98).abs() < 2.0 * step,
            "{got_2_98} vs {expected_2_98}"
        );
        // Plateaus outside the series: no duration.
        assert!(swap_transition_years(&s, 2.0, 1.0, 0.1).is_none());
    }
}
