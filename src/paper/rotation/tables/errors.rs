//! `tab:err` of section 3: the largest amplitude of ψ, η and ε (slope removed, `text:obliquity`)
//! of each final run and the largest error of its quasi-periodic representation, read against
//! the series cut to the rows the paper prints and against every term analysed; for ε, beyond
//! the paper, how that error answers a free libration (the probe run).

use super::*;
use crate::key::ResultKey;
use crate::paper::artifact::FreeLibrationResponse;

/// One output variable of `tab:err`: its samples, its spectrum, the slope removed before the
/// analysis, and the printed table (label, rows) its representation is cut to.
struct ErrorSignal<'a> {
    variable: &'static str,
    unit: Unit,
    values: Vec<f64>,
    spectrum: &'a Spectrum,
    slope_per_year: f64,
    printed: (&'static str, usize),
    /// The paper's representation holds terms it found but did not print (tab:obli2's caption:
    /// the node terms of ε), so its error is read against every term analysed.
    more_found_than_printed: bool,
    /// The signal in the free-libration probe run and the probe's amplitude, where measured.
    probe: Option<(Vec<f64>, f64)>,
}

/// ψ (deg), η and ε (arcsec) of one body's final run, each with its spectrum and printed table.
fn error_signals<'a>(run: &BodyRotationRuns, spec: &'a OutputSpectra) -> [ErrorSignal<'a>; 3] {
    let of = |angle: fn(&OutputSample) -> f64, scale: f64| -> Vec<f64> {
        run.outputs.iter().map(|s| angle(s) * scale).collect()
    };
    let probe = &run.free_libration_probe;
    let probe_arcsec: Vec<f64> = probe.obliquity_rad.iter().map(|e| e * ARCSEC_PER_RAD).collect();
    let printed = PRINTED_OUTPUT_ROWS[run.body as usize];
    [
        ErrorSignal {
            variable: "psi",
            unit: Unit::Deg,
            values: of(|s| s.tidal_libration_rad, DEG_PER_RAD),
            spectrum: &spec.tidal_libration_deg,
            slope_per_year: 0.0,
            printed: printed[0],
            more_found_than_printed: false,
            probe: None,
        },
        ErrorSignal {
            variable: "eta",
            unit: Unit::Arcsec,
            values: of(|s| s.latitudinal_libration_rad, ARCSEC_PER_RAD),
            spectrum: &spec.latitudinal_libration_arcsec,
            slope_per_year: 0.0,
            printed: printed[1],
            more_found_than_printed: false,
            probe: None,
        },
        ErrorSignal {
            variable: "epsilon",
            unit: Unit::Arcsec,
            values: of(|s| s.obliquity_rad, ARCSEC_PER_RAD),
            spectrum: &spec.obliquity_arcsec,
            slope_per_year: spec.obliquity_slope_arcsec_per_year,
            printed: printed[2],
            more_found_than_printed: true,
            probe: Some((probe_arcsec, probe.tilt_rad * ARCSEC_PER_RAD)),
        },
    ]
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

/// The largest amplitude and errors of one signal's representation.
struct ErrorReading {
    /// Largest |x|.
    amplitude: f64,
    /// Largest |x − QP(x)| with every term analysed.
    every_term: f64,
    /// The same with the series cut to the rows the paper prints.
    printed_length: f64,
    /// The compared error: `every_term` or `printed_length`, as the signal's table is read.
    error: f64,
    /// The other of the two readings, and the column it is keyed under.
    other: f64,
    other_column: &'static str,
    /// Why the compared reading is the one it is.
    why: String,
    /// The answer of the error and the excursion to a free libration, where a probe ran.
    response: Option<FreeLibrationResponse>,
}

/// Measures the amplitude and both errors of `signal` at the times `t` (years).
fn read_errors(t: &[f64], signal: &ErrorSignal) -> ErrorReading {
    let (slope, spectrum, (table, count)) = (signal.slope_per_year, signal.spectrum, signal.printed);
    let every_term_of = |v: &[f64]| largest_magnitude(&residuals(t, v, spectrum, slope));
    let printed_length_of =
        |v: &[f64]| largest_magnitude(&residuals_at_printed_length(t, v, spectrum, slope, count));
    let compared_of = |v: &[f64]| {
        if signal.more_found_than_printed {
            every_term_of(v)
        } else {
            printed_length_of(v)
        }
    };
    let every_term = every_term_of(&signal.values);
    let printed_length = printed_length_of(&signal.values);
    let (error, other, other_column, why) = if signal.more_found_than_printed {
        (
            every_term,
            printed_length,
            "error_at_printed_length",
            format!("{table}'s caption says the analysis found node terms it does not print, so the error is read against every term"),
        )
    } else {
        (
            printed_length,
            every_term,
            "error_every_term",
            format!("the paper compares its errors with the terms {table} prints, so the error is read against those"),
        )
    };
    let response = signal.probe.as_ref().map(|(probe, probe_amplitude)| {
        let probe_error = compared_of(probe);
        free_libration_response(
            t,
            &signal.values,
            slope,
            signal.unit,
            (probe, *probe_amplitude),
            (error, probe_error),
        )
    });
    ErrorReading {
        amplitude: largest_magnitude(&signal.values),
        every_term,
        printed_length,
        error,
        other,
        other_column,
        why,
        response,
    }
}

/// The compared error of one signal, with the other reading as its cause and, where a probe
/// ran, the free-libration response.
fn error_value(key: ResultKey, signal: &ErrorSignal, reading: &ErrorReading) -> RegeneratedValue {
    let (unit, (table, count)) = (signal.unit, signal.printed);
    let lengths = format!(
        "{:.3} {unit} with the {count} terms {table} prints, {:.3} {unit} with the {TERMS_PER_SIGNAL} terms analysed here",
        reading.printed_length, reading.every_term
    );
    let value = RegeneratedValue::new(key, reading.error, unit).because_between(
        reading.other,
        format!(
            "The error depends on the length of the representation: {lengths}; {}. A reading between the two is this error.",
            reading.why
        ),
    );
    let Some(r) = reading.response else {
        return value;
    };
    value.with_free_libration_response(
        r,
        format!(
            "A free libration of amplitude A, which the damped start of our run leaves out, adds to the error: measured by a probe run started {a:.2} {unit} off the equilibrium, the largest excursion of ε above its mean grows from {exc:.4} {unit} by {de:.3}·A and the error by {dv:.3}·A.",
            a = r.probe_amplitude,
            exc = r.excursion,
            de = r.excursion_per_amplitude,
            dv = r.value_per_amplitude,
        ),
    )
}

/// Pushes the values of one signal of one body into `art`: its amplitude, the probe columns
/// (beyond the paper), the compared error and the other reading (beyond the paper).
fn push_error_values(art: &mut Artifact, body: Body, signal: &ErrorSignal, reading: &ErrorReading) {
    let label = art.label.clone();
    let key = |column: &str| label.qualified_key(body.name(), signal.variable, column);
    let unit = signal.unit;
    art.push(RegeneratedValue::new(key("amplitude"), reading.amplitude, unit));
    if let Some(r) = reading.response {
        for (column, value) in [
            ("excursion", r.excursion),
            (
                "excursion_with_free_libration_probe",
                r.excursion + r.excursion_per_amplitude * r.probe_amplitude,
            ),
            (
                "error_with_free_libration_probe",
                reading.error + r.value_per_amplitude * r.probe_amplitude,
            ),
        ] {
            art.push(RegeneratedValue::new(key(column), value, unit));
            art.beyond_paper(key(column));
        }
    }
    art.push(error_value(key("error"), signal, reading));
    art.push(RegeneratedValue::new(
        key(reading.other_column),
        reading.other,
        unit,
    ));
    art.beyond_paper(key(reading.other_column));
}

/// The display row of one signal of one body.
fn error_row(body: Body, signal: &ErrorSignal, reading: &ErrorReading) -> Vec<String> {
    let (unit, count) = (signal.unit, signal.printed.1);
    vec![
        format!("{} {}", body.name(), signal.variable),
        format!("{:.4} {unit}", reading.amplitude),
        format!("{:.4} {unit} ({count} terms)", reading.printed_length),
        format!("{:.4} {unit}", reading.every_term),
    ]
}

/// The note of `tab:err` on how its two errors are read and on the probe run.
fn error_table_note() -> String {
    format!("Measured on every 3-hour sample of the final runs. Our full table gives both errors: against each series cut to as many of its largest terms as the paper's table prints (tab:longijan … tab:obli2, whose amplitudes the paper compares the errors with), and against all {TERMS_PER_SIGNAL} terms analysed. The compared error of ψ and η is the first; that of ε the second, since tab:obli2's caption says the analysis found node terms it does not print. The paper read its values off plots. Beyond the paper, for ε: the final run restarted with its angular momentum tilted by {FREE_LIBRATION_PROBE_TILT_ARCSEC}″ (a free libration of that amplitude on the forced solution) gives how the error and the excursion of ε above its mean answer a free libration (the columns *_with_free_libration_probe); the comparison uses it with the excursion the paper prints (data/tolerances.toml, free_libration).")
}

/// `tab:err`: maximum amplitude and maximum error of the quasi-periodic representations cut to
/// the rows the paper prints (the paper compares its errors with those tables' terms), with
/// the error of every term analysed beside it.
pub(in crate::paper::rotation) fn error_table(
    runs: &[BodyRotationRuns; 2],
    spectra: &[OutputSpectra; 2],
) -> Artifact {
    let mut art = Artifact::new(
        "tab:err",
        "Maximum amplitudes and errors of the quasi-periodic representations",
        Section::Rotation,
    );
    let mut rows = vec![];
    for (run, spec) in runs.iter().zip(spectra) {
        let t = times_years(&run.outputs);
        for signal in error_signals(run, spec) {
            let reading = read_errors(&t, &signal);
            push_error_values(&mut art, run.body, &signal, &reading);
            rows.push(error_row(run.body, &signal, &reading));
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
    art.note(error_table_note());
    art
}
