//! Section 3 of the paper, its tables: the frequency analyses of the output variables of the
//! final runs (ψ `equ:psicross`, η `equ:etacross`, ε, Q1 + iQ2 `equ:Q1`/`equ:Q2`) and their
//! term tables `tab:longijan`, `tab:latijan`, `tab:longiepi`, `tab:latiepi`, `tab:obli2` (with
//! the slope removed, `text:obliquity`), `tab:wobijan`, `tab:wobiepi`; the largest amplitudes and
//! residuals `tab:err`; the free periods `tab:freqlib`.

use super::*;
use crate::paper::artifact::FreeLibrationResponse;
use crate::units::Unit;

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
    let mut seen = std::collections::BTreeSet::new();
    let mut rows = vec![];
    for t in terms {
        let combo = t.combination_key();
        rows.push(vec![
            t.rank.to_string(),
            combo.clone().unwrap_or_else(|| "unidentified".into()),
            format!("{:.6}", t.frequency_rad_per_year),
            format!("{:.6}", t.amplitude),
            format!("{:.3}", t.phase_deg),
            if t.period_days.is_finite() {
                format!("{:.5}", t.period_days)
            } else {
                "∞".into()
            },
        ]);
        let Some(combo) = combo else { continue };
        if !seen.insert(combo.clone()) {
            continue;
        }
        art.push(RegeneratedValue::new(
            label.key(&combo, Column::Amplitude),
            t.amplitude,
            amplitude_unit,
        ));
        if t.period_days.is_finite() {
            art.push(RegeneratedValue::new(
                label.key(&combo, Column::Phase),
                t.phase_deg,
                Unit::Deg,
            ));
            art.push(RegeneratedValue::new(
                label.key(&combo, Column::Period),
                t.period_days,
                Unit::Day,
            ));
        }
    }
    art.table = Some(TableRows {
        header: vec![
            "N".into(),
            format!("combination ({})", names.join(", ")),
            "frequency (rad/y)".into(),
            format!("amplitude ({amplitude_unit})"),
            "phase at J2000 (deg)".into(),
            "period (d)".into(),
        ],
        rows,
    });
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
    let psi_terms = name_terms(
        &spectra.tidal_libration_deg,
        &fundamentals_named(summary, &longi_names, &[])?,
        bounds(true, 1),
        SeriesConvention::Sine,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    );
    let lati_names = ["lambda", "phi", n.node];
    let eta_terms = name_terms(
        &spectra.latitudinal_libration_arcsec,
        &fundamentals_named(summary, &lati_names, &[])?,
        bounds(true, 1),
        SeriesConvention::Sine,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    );
    let wobble_names: Vec<&str> = match body {
        Body::Janus => vec!["lambda", "phi", n.node],
        Body::Epimetheus => vec!["lambda", "phi", n.varpi, n.node],
    };
    let q_terms: Vec<NamedTerm> = name_terms(
        &spectra.polar_motion_m,
        &fundamentals_named(summary, &wobble_names, &[])?,
        bounds(false, wobble_names.len() - 2),
        SeriesConvention::Exponential,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    )
    .iter()
    .map(as_modulus_and_phase)
    .collect();
    let mut longi_table = term_table_artifact(
        longi,
        &format!("Tidal longitudinal librations ψ of {name}"),
        Section::Rotation,
        &longi_names,
        &psi_terms,
        Unit::Deg,
    );
    let e_at_j2000 = summary.eccentricity_at_j2000[crate::ephemeris::nbody::body_index(body)];
    for v in longi_table
        .values
        .iter_mut()
        .filter(|v| v.key.column == Column::Amplitude && v.key.bar.is_none() && v.explanation.is_none())
    {
        v.explanation = Some(crate::paper::artifact::Explanation::remark(format!("ψ is forced by the eccentricity (equ:libtid: amplitude ∝ e): our e at J2000 is {e_at_j2000:.5e} (compare text:drift/{name}:e/value_at_J2000).")));
    }
    let mut arts = vec![
        longi_table,
        term_table_artifact(
            lati,
            &format!("Latitudinal librations η of {name}"),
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
    for a in arts.iter_mut() {
        a.note(format!(
            "NAFF of the final 100-year run sampled every 3 h ({TERMS_PER_SIGNAL} terms); each term named by the combination of the regenerated proper modes within {NAMING_TOLERANCE_RESOLUTIONS} resolution units of its frequency; the amplitude signed so that the phase lies within 90° of the combination's phase at J2000."
        ));
    }
    for a in arts.iter_mut().take(2) {
        a.note("Phases: where a printed phase differs from ours by 180° while the printed sign equals ours, the paper has written a negative amplitude without adding half a turn to its phase (it does so in some rows and not in others); the polar-motion tables, printed as moduli with their phases, show no such ambiguity.");
    }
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

/// One output variable of `tab:err`: its samples, its spectrum, the slope removed before the
/// analysis, and the printed table (label, rows) its representation is cut to.
struct ErrorSignal<'a> {
    variable: &'static str,
    unit: Unit,
    values: &'a [f64],
    spectrum: &'a Spectrum,
    slope_per_year: f64,
    printed: (&'static str, usize),
    /// The paper's representation holds terms it found but did not print (tab:obli2's caption:
    /// the node terms of ε), so its error is read against every term analysed.
    more_found_than_printed: bool,
    /// The signal in the free-libration probe run and the probe's amplitude, where measured.
    probe: Option<(Vec<f64>, f64)>,
}

/// Largest value of `values` minus their mean after the removal of `slope_per_year` t.
fn excursion_above_mean(times_years: &[f64], values: &[f64], slope_per_year: f64) -> f64 {
    let mean = times_years
        .iter()
        .zip(values)
        .map(|(t, v)| v - slope_per_year * t)
        .sum::<f64>()
        / values.len() as f64;
    values.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)) - mean
}

/// How the largest error of a representation and the excursion of its signal (`values`, with
/// `slope_per_year` removed for the mean) answer the free libration of the probe run (`probe`,
/// started `probe_amplitude` off the equilibrium), from our error and the probe's, read alike.
fn free_libration_response(
    t: &[f64],
    values: &[f64],
    slope_per_year: f64,
    unit: Unit,
    (probe, probe_amplitude): (&[f64], f64),
    (error, probe_error): (f64, f64),
) -> FreeLibrationResponse {
    let excursion = excursion_above_mean(t, values, slope_per_year);
    let probe_excursion = excursion_above_mean(t, probe, slope_per_year);
    FreeLibrationResponse {
        unit,
        probe_amplitude,
        excursion,
        excursion_per_amplitude: (probe_excursion - excursion) / probe_amplitude,
        value_per_amplitude: (probe_error - error) / probe_amplitude,
    }
}

/// `tab:err`: maximum amplitude and maximum error of the quasi-periodic representations cut to
/// the rows the paper prints (the paper compares its errors with those tables' terms), with
/// the error of every term analysed beside it.
pub(super) fn error_table(runs: &[BodyRotationRuns; 2], spectra: &[OutputSpectra; 2]) -> Artifact {
    let mut art = Artifact::new(
        "tab:err",
        "Maximum amplitudes and errors of the quasi-periodic representations",
        Section::Rotation,
    );
    let label = art.label.clone();
    let mut rows = vec![];
    for (run, spec) in runs.iter().zip(spectra) {
        let t = times_years(&run.outputs);
        let name = run.body.name();
        let psi: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
            .collect();
        let eta: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.latitudinal_libration_rad * ARCSEC_PER_RAD)
            .collect();
        let epsilon: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.obliquity_rad * ARCSEC_PER_RAD)
            .collect();
        let probe_arcsec: Vec<f64> = run
            .free_libration_probe
            .obliquity_rad
            .iter()
            .map(|e| e * ARCSEC_PER_RAD)
            .collect();
        let probe_tilt_arcsec = run.free_libration_probe.tilt_rad * ARCSEC_PER_RAD;
        let rows_printed = PRINTED_OUTPUT_ROWS[run.body as usize];
        let signals = [
            ErrorSignal {
                variable: "psi",
                unit: Unit::Deg,
                values: &psi,
                spectrum: &spec.tidal_libration_deg,
                slope_per_year: 0.0,
                printed: rows_printed[0],
                more_found_than_printed: false,
                probe: None,
            },
            ErrorSignal {
                variable: "eta",
                unit: Unit::Arcsec,
                values: &eta,
                spectrum: &spec.latitudinal_libration_arcsec,
                slope_per_year: 0.0,
                printed: rows_printed[1],
                more_found_than_printed: false,
                probe: None,
            },
            ErrorSignal {
                variable: "epsilon",
                unit: Unit::Arcsec,
                values: &epsilon,
                spectrum: &spec.obliquity_arcsec,
                slope_per_year: spec.obliquity_slope_arcsec_per_year,
                printed: rows_printed[2],
                more_found_than_printed: true,
                probe: Some((probe_arcsec, probe_tilt_arcsec)),
            },
        ];
        for signal in signals {
            let ErrorSignal {
                variable,
                unit,
                values,
                spectrum,
                slope_per_year: slope,
                printed: (table, count),
                more_found_than_printed,
                probe,
            } = signal;
            let every_term_of = |v: &[f64]| largest_magnitude(&residuals(&t, v, spectrum, slope));
            let printed_length_of =
                |v: &[f64]| largest_magnitude(&residuals_at_printed_length(&t, v, spectrum, slope, count));
            let amplitude = largest_magnitude(values);
            let error_every_term = every_term_of(values);
            let error_printed_length = printed_length_of(values);
            let key = |column: &str| label.qualified_key(name, variable, column);
            art.push(RegeneratedValue::new(key("amplitude"), amplitude, unit));
            let lengths = format!(
                "{error_printed_length:.3} {unit} with the {count} terms {table} prints, {error_every_term:.3} {unit} with the {TERMS_PER_SIGNAL} terms analysed here"
            );
            let (error, other_reading, other_key, why) = if more_found_than_printed {
                (
                    error_every_term,
                    error_printed_length,
                    "error_at_printed_length",
                    format!("{table}'s caption says the analysis found node terms it does not print, so the error is read against every term"),
                )
            } else {
                (
                    error_printed_length,
                    error_every_term,
                    "error_every_term",
                    format!("the paper compares its errors with the terms {table} prints, so the error is read against those"),
                )
            };
            let mut error_value =
                RegeneratedValue::new(key("error"), error, unit).because_between(
                    other_reading,
                    format!(
                        "The error depends on the length of the representation: {lengths}; {why}. A reading between the two is this error."
                    ),
                );
            let response = probe.map(|(probe, probe_amplitude)| {
                let probe_error = if more_found_than_printed {
                    every_term_of(&probe)
                } else {
                    printed_length_of(&probe)
                };
                free_libration_response(
                    &t,
                    values,
                    slope,
                    unit,
                    (&probe, probe_amplitude),
                    (error, probe_error),
                )
            });
            if let Some(r) = response {
                error_value = error_value.with_free_libration_response(
                    r,
                    format!(
                        "A free libration of amplitude A, which the damped start of our run leaves out, adds to the error: measured by a probe run started {a:.2} {unit} off the equilibrium, the largest excursion of ε above its mean grows from {exc:.4} {unit} by {de:.3}·A and the error by {dv:.3}·A.",
                        a = r.probe_amplitude,
                        exc = r.excursion,
                        de = r.excursion_per_amplitude,
                        dv = r.value_per_amplitude,
                    ),
                );
                for (column, value) in [
                    ("excursion", r.excursion),
                    (
                        "excursion_with_free_libration_probe",
                        r.excursion + r.excursion_per_amplitude * r.probe_amplitude,
                    ),
                    (
                        "error_with_free_libration_probe",
                        error + r.value_per_amplitude * r.probe_amplitude,
                    ),
                ] {
                    art.push(RegeneratedValue::new(key(column), value, unit));
                    art.beyond_paper(key(column));
                }
            }
            art.push(error_value);
            art.push(RegeneratedValue::new(key(other_key), other_reading, unit));
            art.beyond_paper(key(other_key));
            rows.push(vec![
                format!("{name} {variable}"),
                format!("{amplitude:.4} {unit}"),
                format!("{error_printed_length:.4} {unit} ({count} terms)"),
                format!("{error_every_term:.4} {unit}"),
            ]);
        }
    }
    art.table = Some(TableRows {
        header: vec![
            "variable".into(),
            "largest |x|".into(),
            "largest |x − QP(x)|, series cut to the printed rows".into(),
            format!("same, all {TERMS_PER_SIGNAL} terms"),
        ],
        rows,
    });
    art.note(format!("Measured on every 3-hour sample of the final runs. Our full table gives both errors: against each series cut to as many of its largest terms as the paper's table prints (tab:longijan … tab:obli2, whose amplitudes the paper compares the errors with), and against all {TERMS_PER_SIGNAL} terms analysed. The compared error of ψ and η is the first; that of ε the second, since tab:obli2's caption says the analysis found node terms it does not print. The paper read its values off plots. Beyond the paper, for ε: the final run restarted with its angular momentum tilted by {FREE_LIBRATION_PROBE_TILT_ARCSEC}″ (a free libration of that amplitude on the forced solution) gives how the error and the excursion of ε above its mean answer a free libration (the columns *_with_free_libration_probe); the comparison uses it with the excursion the paper prints (data/tolerances.toml, free_libration)."));
    art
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
