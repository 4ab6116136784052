//! Section 3 of the paper, its tables: the frequency analyses of the output variables of the
//! final runs (ψ `equ:psicross`, η `equ:etacross`, ε, Q1 + iQ2 `equ:Q1`/`equ:Q2`) and their
//! term tables `tab:longijan`, `tab:latijan`, `tab:longiepi`, `tab:latiepi`, `tab:obli2` (with
//! the slope removed, `text:obliquity`), `tab:wobijan`, `tab:wobiepi`; the largest amplitudes and
//! residuals `tab:err` (in the child module `errors`); the free periods `tab:freqlib`.

use super::*;
use crate::paper::term_tables::{term_table_rows_and_values, TermTableStyle};
use crate::units::Unit;

mod errors;
pub(super) use errors::error_table;

// ---------------------------------------------------------------------------------------
// Frequency analyses of the output variables
// ---------------------------------------------------------------------------------------

/// Times of the outputs in Julian years from J2000.
pub(super) fn times_years(outputs: &[OutputSample]) -> Vec<f64> {
    outputs
        .iter()
        .map(|s| s.time_days / DAYS_PER_JULIAN_YEAR)
        .collect()
}

pub(super) fn naff_of(
    body: Body,
    signal: &'static str,
    values: Signal,
    max_terms: usize,
) -> Result<Spectrum, RotationSectionError> {
    analyse(
        &values,
        &NaffOptions {
            max_terms,
            epoch: 0.0,
            ..NaffOptions::default()
        },
    )
    .map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal,
        source,
    })
}

pub(super) fn real_signal(
    body: Body,
    signal: &'static str,
    times_years: &[f64],
    values: Vec<f64>,
) -> Result<Signal, RotationSectionError> {
    Signal::real_at(times_years, values).map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal,
        source,
    })
}

/// The spectra of the output variables of one body's final run.
#[derive(Debug, Clone)]
pub struct OutputSpectra {
    /// ψ in degrees.
    pub tidal_libration_deg: Spectrum,
    /// η in arcseconds.
    pub latitudinal_libration_arcsec: Spectrum,
    /// ε in arcseconds, after removal of the fitted slope.
    pub obliquity_arcsec: Spectrum,
    /// The slope removed from ε (arcsec/y), fitted by least squares over the run.
    pub obliquity_slope_arcsec_per_year: f64,
    /// Q1 + i Q2 in metres.
    pub polar_motion_m: Spectrum,
    /// ψ − (its quasi-periodic series), deg, at every sample (`tab:err`, `fig:tidlongi`).
    pub tidal_residual_deg: Vec<f64>,
}

/// Terms kept per signal: more than the paper prints, so that its rows are all reached.
pub const TERMS_PER_SIGNAL: usize = 20;

/// NAFF of ψ, η, ε (slope removed) and Q1 + iQ2 of a final run.
pub fn output_spectra(body: Body, outputs: &[OutputSample]) -> Result<OutputSpectra, RotationSectionError> {
    let t = times_years(outputs);
    let psi: Vec<f64> = outputs
        .iter()
        .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
        .collect();
    let eta: Vec<f64> = outputs
        .iter()
        .map(|s| s.latitudinal_libration_rad * ARCSEC_PER_RAD)
        .collect();
    let epsilon: Vec<f64> = outputs.iter().map(|s| s.obliquity_rad * ARCSEC_PER_RAD).collect();
    let line = fit_line(&t, &epsilon).map_err(|source| RotationSectionError::Output {
        body: body.name(),
        source,
    })?;
    let slope = line.slope_rad_per_day; // the "days" of fit_line are the years of `t` here
    let epsilon_flat: Vec<f64> = t.iter().zip(&epsilon).map(|(ti, e)| e - slope * ti).collect();
    let q: Vec<Complex64> = outputs
        .iter()
        .map(|s| Complex64::new(s.polar_motion_q1_m, s.polar_motion_q2_m))
        .collect();
    let q_signal = Signal::complex_at(&t, q).map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal: "Q1 + iQ2",
        source,
    })?;
    let tidal_libration_deg = naff_of(
        body,
        "psi",
        real_signal(body, "psi", &t, psi.clone())?,
        TERMS_PER_SIGNAL,
    )?;
    let tidal_residual_deg = residuals(&t, &psi, &tidal_libration_deg, 0.0);
    Ok(OutputSpectra {
        tidal_libration_deg,
        tidal_residual_deg,
        latitudinal_libration_arcsec: naff_of(
            body,
            "eta",
            real_signal(body, "eta", &t, eta)?,
            TERMS_PER_SIGNAL,
        )?,
        obliquity_arcsec: naff_of(
            body,
            "epsilon",
            real_signal(body, "epsilon", &t, epsilon_flat)?,
            TERMS_PER_SIGNAL,
        )?,
        obliquity_slope_arcsec_per_year: slope,
        polar_motion_m: naff_of(body, "Q1 + iQ2", q_signal, TERMS_PER_SIGNAL)?,
    })
}

// ---------------------------------------------------------------------------------------
// Artifacts
// ---------------------------------------------------------------------------------------

pub(super) fn fundamentals_named(
    summary: &OrbitalSummary,
    names: &[&'static str],
    rename: &[(&str, &str)],
) -> Result<Vec<Fundamental>, RotationSectionError> {
    names
        .iter()
        .map(|&name| {
            let mut f = summary
                .mode(name)
                .cloned()
                .ok_or(OrbitalAnalysisError::ModeNotFound(name))?;
            if let Some((_, to)) = rename.iter().find(|(from, _)| *from == name) {
                f.name = (*to).to_string();
            }
            Ok(f)
        })
        .collect()
}

/// A term table artifact: amplitude, phase and period keys per identified combination (first,
/// i.e. strongest, term of each combination), every term in the display table.
pub(super) fn term_table_artifact(
    label: &str,
    title: &str,
    section: Section,
    names: &[&str],
    terms: &[NamedTerm],
    amplitude_unit: Unit,
) -> Artifact {
    let mut art = Artifact::new(label, title, section);
    let label = art.label.clone();
    let (table, values) = term_table_rows_and_values(
        &label,
        TermTableStyle::Outputs,
        names,
        terms.iter().map(|t| (t, t.combination_key())),
        amplitude_unit,
    );
    for value in values {
        art.push(value);
    }
    art.table = Some(table);
    art
}

/// The names of the combination columns of the tables of one body.
pub(super) struct BodyNames {
    pub(super) varpi: &'static str,
    pub(super) node: &'static str,
}

pub(super) fn body_names(body: Body) -> BodyNames {
    match body {
        Body::Janus => BodyNames {
            varpi: "varpi_J",
            node: "Omega_J",
        },
        Body::Epimetheus => BodyNames {
            varpi: "varpi_E",
            node: "Omega_E",
        },
    }
}

/// Bounds of the combinations searched: λ ≥ 0 for real signals (a cosine is even), φ up to
/// ±8 (the swap harmonics), the pericentre and the node up to ±1.
pub(super) fn bounds(real: bool, extra: usize) -> Vec<(i32, i32)> {
    let mut b = vec![if real { (0, 2) } else { (-2, 2) }, (-8, 8)];
    b.extend(std::iter::repeat_n((-1, 1), extra));
    b
}

/// Tolerance of the naming, in resolution units.
pub(super) const NAMING_TOLERANCE_RESOLUTIONS: f64 = 0.25;

/// The terms of `spectrum` named by combinations of the proper modes `names` (λ ≥ 0 when
/// `real`), in the series `convention`.
fn named_output_terms(
    spectrum: &Spectrum,
    summary: &OrbitalSummary,
    names: &[&'static str],
    real: bool,
    convention: SeriesConvention,
) -> Result<Vec<NamedTerm>, RotationSectionError> {
    Ok(name_terms(
        spectrum,
        &fundamentals_named(summary, names, &[])?,
        bounds(real, names.len() - 2),
        convention,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    ))
}

/// The combination columns of `tab:wobijan` (λ, φ, Ω_J) and `tab:wobiepi` (λ, φ, ϖ_E, Ω_E).
fn wobble_names(body: Body) -> Vec<&'static str> {
    let n = body_names(body);
    match body {
        Body::Janus => vec!["lambda", "phi", n.node],
        Body::Epimetheus => vec!["lambda", "phi", n.varpi, n.node],
    }
}

/// Marks each amplitude of a ψ table with the eccentricity at J2000 that forces it.
fn remark_eccentricity_forcing(art: &mut Artifact, body: Body, summary: &OrbitalSummary) {
    let name = body.name();
    let e_at_j2000 = summary.eccentricity_at_j2000[crate::ephemeris::nbody::body_index(body)];
    for v in art
        .values
        .iter_mut()
        .filter(|v| v.key.column == Column::Amplitude && v.key.bar.is_none() && v.explanation.is_none())
    {
        v.explanation = Some(crate::paper::artifact::Explanation::remark(format!("ψ is forced by the eccentricity (equ:libtid: amplitude ∝ e): our e at J2000 is {e_at_j2000:.5e} (compare text:drift/{name}:e/value_at_J2000).")));
    }
}

/// The notes of the ψ, η and polar-motion tables: how they are analysed and named, and (ψ and
/// η only, the first two) how the paper's phases read against ours.
fn note_output_term_tables(arts: &mut [Artifact]) {
    for a in arts.iter_mut() {
        a.note(format!(
            "NAFF of the final 100-year run sampled every 3 h ({TERMS_PER_SIGNAL} terms); each term named by the combination of the regenerated proper modes within {NAMING_TOLERANCE_RESOLUTIONS} resolution units of its frequency; the amplitude signed so that the phase lies within 90° of the combination's phase at J2000."
        ));
    }
    for a in arts.iter_mut().take(2) {
        a.note("Phases: where a printed phase differs from ours by 180° while the printed sign equals ours, the paper has written a negative amplitude without adding half a turn to its phase (it does so in some rows and not in others); the polar-motion tables, printed as moduli with their phases, show no such ambiguity.");
    }
}

/// `tab:longijan`/`tab:longiepi`, `tab:latijan`/`tab:latiepi`, `tab:wobijan`/`tab:wobiepi`.
pub(super) fn body_term_tables(
    body: Body,
    spectra: &OutputSpectra,
    summary: &OrbitalSummary,
) -> Result<Vec<Artifact>, RotationSectionError> {
    let n = body_names(body);
    let (longi, lati, wobble) = match body {
        Body::Janus => ("tab:longijan", "tab:latijan", "tab:wobijan"),
        Body::Epimetheus => ("tab:longiepi", "tab:latiepi", "tab:wobiepi"),
    };
    let name = body.name();
    let longi_names = ["lambda", "phi", n.varpi];
    let lati_names = ["lambda", "phi", n.node];
    let wobble_names = wobble_names(body);
    let sine = SeriesConvention::Sine;
    let psi_terms = named_output_terms(&spectra.tidal_libration_deg, summary, &longi_names, true, sine)?;
    let eta_terms = named_output_terms(
        &spectra.latitudinal_libration_arcsec,
        summary,
        &lati_names,
        true,
        sine,
    )?;
    let q_terms: Vec<NamedTerm> = named_output_terms(
        &spectra.polar_motion_m,
        summary,
        &wobble_names,
        false,
        SeriesConvention::Exponential,
    )?
    .iter()
    .map(as_modulus_and_phase)
    .collect();
    let title = |what: &str| format!("{what} of {name}");
    let mut longi_table = term_table_artifact(
        longi,
        &title("Tidal longitudinal librations ψ"),
        Section::Rotation,
        &longi_names,
        &psi_terms,
        Unit::Deg,
    );
    remark_eccentricity_forcing(&mut longi_table, body, summary);
    let mut arts = vec![
        longi_table,
        term_table_artifact(
            lati,
            &title("Latitudinal librations η"),
            Section::Rotation,
            &lati_names,
            &eta_terms,
            Unit::Arcsec,
        ),
        term_table_artifact(
            wobble,
            &format!("Motion of the north pole of {name}'s rotation axis (Q1 + iQ2)"),
            Section::Supplemental,
            &wobble_names,
            &q_terms,
            Unit::M,
        ),
    ];
    note_output_term_tables(&mut arts);
    Ok(arts)
}

/// `tab:obli2`: the ε series of both bodies (columns Janus and Epimetheus), after the slope removal.
pub(super) fn obliquity_table(
    spectra: &[OutputSpectra; 2],
    summary: &OrbitalSummary,
) -> Result<Artifact, RotationSectionError> {
    let mut art = Artifact::new("tab:obli2", "Orbital obliquity ε (arcsec)", Section::Rotation);
    let mut rows = vec![];
    let mut periods = std::collections::BTreeMap::new();
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let n = body_names(body);
        let fundamentals = fundamentals_named(summary, &["lambda", "phi", n.varpi], &[(n.varpi, "varpi")])?;
        let terms = name_terms(
            &spectra[b].obliquity_arcsec,
            &fundamentals,
            bounds(true, 1),
            SeriesConvention::Cosine,
            1.0,
            NAMING_TOLERANCE_RESOLUTIONS,
        );
        let mut seen = std::collections::BTreeSet::new();
        for t in &terms {
            let combo = t.combination_key();
            rows.push(vec![
                body.name().into(),
                combo.clone().unwrap_or_else(|| "unidentified".into()),
                format!("{:.6}", t.frequency_rad_per_year),
                format!("{:.4}", t.amplitude),
                format!("{:.5}", t.period_days),
            ]);
            let Some(combo) = combo else { continue };
            if seen.insert(combo.clone()) {
                let key = art.label.key(&combo, body.name());
                art.push(RegeneratedValue::new(key, t.amplitude, Unit::Arcsec));
                if t.period_days.is_finite() {
                    periods.entry(combo).or_insert(t.period_days);
                }
            }
        }
    }
    for (combo, period) in periods {
        let key = art.label.key(&combo, Column::Period);
        art.push(RegeneratedValue::new(key, period, Unit::Day));
    }
    art.table = Some(TableRows {
        header: vec![
            "body".into(),
            "combination (lambda, phi, varpi)".into(),
            "frequency (rad/y)".into(),
            "amplitude (arcsec)".into(),
            "period (d)".into(),
        ],
        rows,
    });
    art.note(format!(
        "A straight line fitted by least squares to ε over the run is removed before the analysis, as the caption of tab:obli2 asks; the slopes removed are {:.4e} arcsec/y (Janus) and {:.4e} arcsec/y (Epimetheus). The constant term is ε at J2000 of the line.",
        spectra[0].obliquity_slope_arcsec_per_year, spectra[1].obliquity_slope_arcsec_per_year
    ));
    Ok(art)
}

/// `text:obliquity`: the slope removed (the paper prints one number; the key gets Janus's).
pub(super) fn obliquity_slope_artifact(spectra: &[OutputSpectra; 2]) -> Artifact {
    let mut art = Artifact::new(
        "text:obliquity",
        "Slope removed from the obliquity",
        Section::Rotation,
    );
    art.push(RegeneratedValue::new(
        "text:obliquity/slope_removed/arcsec_per_year",
        spectra[0].obliquity_slope_arcsec_per_year,
        Unit::ArcsecPerYear,
    ));
    art.table = Some(TableRows {
        header: vec!["body".into(), "slope of ε (arcsec/y)".into()],
        rows: Body::BOTH
            .iter()
            .zip(spectra)
            .map(|(b, s)| {
                vec![
                    b.name().into(),
                    format!("{:.4e}", s.obliquity_slope_arcsec_per_year),
                ]
            })
            .collect(),
    });
    art.note("The paper prints a single slope without saying for which body; the key carries Janus's, the table both.");
    art
}

/// Largest |x| and largest |x − QP(x)| of a real signal and its spectrum.
/// x − slope·t − QP(x) of a real signal at its sample times (years).
pub(super) fn residuals(
    times_years: &[f64],
    values: &[f64],
    spectrum: &Spectrum,
    slope_per_year: f64,
) -> Vec<f64> {
    times_years
        .iter()
        .zip(values)
        .map(|(t, v)| v - slope_per_year * t - spectrum.evaluate(*t).re)
        .collect()
}

pub(super) fn largest_magnitude(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Rows the paper prints of the series of ψ, η and ε, per body [Janus, Epimetheus]:
/// tab:longijan / tab:longiepi, tab:latijan / tab:latiepi, and the Janus and Epimetheus
/// columns of tab:obli2 (the rows with an amplitude; Janus has "--" in two).
pub(super) const PRINTED_OUTPUT_ROWS: [[(&str, usize); 3]; 2] = [
    [("tab:longijan", 7), ("tab:latijan", 5), ("tab:obli2", 4)],
    [("tab:longiepi", 11), ("tab:latiepi", 7), ("tab:obli2", 6)],
];

/// ψ, η or ε minus its series cut to the `count` largest terms (and minus `slope_per_year` t).
pub(super) fn residuals_at_printed_length(
    times_years: &[f64],
    values: &[f64],
    spectrum: &Spectrum,
    slope_per_year: f64,
    count: usize,
) -> Vec<f64> {
    let cut = Spectrum {
        terms: spectrum.by_amplitude().into_iter().take(count).collect(),
        ..spectrum.clone()
    };
    residuals(times_years, values, &cut, slope_per_year)
}

/// The note of `tab:freqlib` on the window allowance of one body's free periods.
fn analysis_window_note(run: &BodyRotationRuns) -> String {
    let window = &run.free_period_window;
    let days = |t: [f64; 3]| t.map(|v| format!("{v:.5}")).join(", ");
    let percent = |x: [f64; 3]| x.map(|v| format!("{:.3} %", 100.0 * v)).join(", ");
    format!(
        "{}: analysis-window allowance (measured): the same free lines found on the first and on the last {:.0} % of the excited and final runs give T_u, T_v, T_w = {} d and {} d; the larger change against the whole run, {}, is the allowance beside their tolerance (the paper does not say over which years its periods were measured).",
        run.body.name(),
        100.0 * crate::paper::rotation::free_period_window::WINDOW_SHARE,
        days(window.early_days),
        days(window.late_days),
        percent(window.allowance_rel),
    )
}

/// The note of `tab:freqlib` on the input-rounding allowance of one body's free periods.
fn input_rounding_note(run: &BodyRotationRuns) -> String {
    let rounding = &run.free_period_rounding;
    let percent = |x: [f64; 3]| x.map(|v| format!("{:.3} %", 100.0 * v)).join(", ");
    let inputs = crate::paper::rotation::free_period_rounding::MOVED_INPUTS;
    let ratios = rounding
        .response_ratios()
        .iter()
        .zip(["T_u", "T_v", "T_w"])
        .map(|(by_input, period)| {
            let each: Vec<String> = by_input
                .iter()
                .map(|(input, ratio)| format!("{ratio:.2} ({})", inputs[*input]))
                .collect();
            format!("{period} {}", each.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ");
    format!(
        "{}: input-rounding allowance (measured): the free periods measured again by the same runs and analysis with each of J2, C22 and C/MR² of tab:param moved down and up by half a unit of its last printed digit (A and B following) move T_u, T_v, T_w by {} (the sum over the three inputs of the larger change of each), the allowance beside their tolerance. The averaged linearised model (HS 2004 column of tab:companafrek) moved alike: {} (over the 8 corners of the box of the three inputs: {}). The numerical change over the linear one, each input moved up: {} (J2 leaves T_u unchanged in both).",
        run.body.name(),
        percent(rounding.numerical_rel()),
        percent(rounding.linear_rel()),
        percent(rounding.linear_corner_rel),
        ratios
    )
}

/// `tab:freqlib`, with the damping check in the notes.
pub(super) fn free_period_table(runs: &[BodyRotationRuns; 2]) -> Artifact {
    let mut art = Artifact::new("tab:freqlib", "Periods of the free librations", Section::Rotation);
    let mut rows = vec![];
    for (m, mode) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
        let mut row = vec![mode.to_string()];
        for run in runs {
            let period = run.free.modes[m].period_days;
            let key = art.label.key(mode, run.body.name());
            art.push(
                RegeneratedValue::new(key, period, Unit::Day)
                    .with_input_rounding(run.free_period_rounding.numerical_rel()[m])
                    .with_analysis_window(run.free_period_window.allowance_rel[m]),
            );
            row.push(format!("{period:.5}"));
        }
        rows.push(row);
    }
    art.table = Some(TableRows {
        header: vec!["period".into(), "Janus (d)".into(), "Epimetheus (d)".into()],
        rows,
    });
    art.note(format!("NAFF of ψ (u), R (v) and ξ_q (w) of a 10-year undamped run started away from the equilibrium (naive start with the spin angle turned by 0.02 rad, R raised by 10 %, ξ_q = 3e-4): in each signal, the strongest line that the final run (free librations damped) shows with less than {FREE_LINE_CONTRAST} of its amplitude, that is not a combination of the orbital frequencies with the free frequencies already found, and that lies farther than 8φ from them (their swap sidebands)."));
    for run in runs {
        art.note(input_rounding_note(run));
    }
    for run in runs {
        art.note(analysis_window_note(run));
    }
    for run in runs {
        let ratio = |m: usize| run.free_amplitudes_final[m] / run.free_amplitudes_naive[m];
        let ratio_excited = |m: usize| run.free_amplitudes_final[m] / run.free_amplitudes_excited[m];
        art.note(format!(
            "{}: amplitudes of the free terms (u in ψ, v in R, w in ξ_q) over the first 10 years of the final run, relative to the undamped run from the naive start: {:.2e}, {:.2e}, {:.2e} (relative to the excited run: {:.2e}, {:.2e}, {:.2e}).",
            run.body.name(), ratio(0), ratio(1), ratio(2), ratio_excited(0), ratio_excited(1), ratio_excited(2)
        ));
    }
    art
}
