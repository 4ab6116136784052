//! The listing of a spectrum ([`Spectrum`], `equ:naff`) that the `naff` command prints: a table
//! of the terms (frequency, amplitude, phase, period) with the resolution and why the iteration
//! stopped, or JSON `[{frequency, amplitude, phase_deg, re, im}]`.

use super::{SignalKind, Spectrum, StopReason};
use std::fmt::Write;
use std::path::Path;

/// One term of the JSON listing.
#[derive(serde::Serialize)]
struct JsonTerm {
    frequency: f64,
    amplitude: f64,
    phase_deg: f64,
    re: f64,
    im: f64,
}

/// The terms as pretty-printed JSON: frequency, |amplitude|, phase in degrees, and the complex
/// amplitude's parts.
pub fn spectrum_json(spectrum: &Spectrum) -> String {
    let rows: Vec<JsonTerm> = spectrum
        .terms
        .iter()
        .map(|t| JsonTerm {
            frequency: t.frequency,
            amplitude: t.modulus(),
            phase_deg: t.phase_rad().to_degrees(),
            re: t.amplitude.re,
            im: t.amplitude.im,
        })
        .collect();
    serde_json::to_string_pretty(&rows).expect("terms serialise")
}

/// The table of the terms of the spectrum of `source`, frequencies in rad per `time_unit` (a
/// symbol such as `d`), with a header (the signal's kind, the resolution) and a closing line
/// (why the iteration stopped, the relative residual). Each line ends with a newline.
pub fn spectrum_table(spectrum: &Spectrum, source: &Path, time_unit: &str) -> String {
    let unit = time_unit;
    let kind = match spectrum.kind {
        SignalKind::Real => "real signal: terms |A| cos(ω(t − epoch) + φ)",
        SignalKind::Complex => "complex signal: terms A e^{i(ω(t − epoch) + φ)}",
    };
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(out, "# {} — {kind}", source.display());
    let _ = writeln!(
        out,
        "# resolution 2π/span = {:.6e} rad/{unit}",
        spectrum.resolution
    );
    let _ = writeln!(
        out,
        "{:>4} {:>22} {:>16} {:>12} {:>18}",
        "N",
        format!("frequency (rad/{unit})"),
        "amplitude",
        "phase (deg)",
        format!("period ({unit})")
    );
    for (i, t) in spectrum.terms.iter().enumerate() {
        let period = if t.frequency == 0.0 {
            f64::INFINITY
        } else {
            t.period()
        };
        let _ = writeln!(
            out,
            "{:>4} {:>22} {:>16.9e} {:>12.6} {:>18}",
            i + 1,
            fixed_or_exponent(t.frequency, 12),
            t.modulus(),
            t.phase_rad().to_degrees(),
            fixed_or_exponent(period, 9)
        );
    }
    let _ = writeln!(
        out,
        "# stopped: {}; relative residual {:.3e}",
        stop_reason_text(&spectrum.stop),
        spectrum.relative_residual
    );
    out
}

/// Why the iteration stopped, in words.
fn stop_reason_text(stop: &StopReason) -> String {
    match stop {
        StopReason::MaxTerms => "maximum number of terms reached".to_string(),
        StopReason::AmplitudeFloor { modulus, .. } => format!("next term below the amplitude floor ({modulus:.3e})"),
        StopReason::CloseFrequencies {
            candidate,
            existing,
            separation_resolutions,
        } => format!(
            "next frequency {candidate:.9} is within {separation_resolutions:.2} resolution units of {existing:.9}: not resolved on this span"
        ),
        StopReason::Exhausted => "nothing measurable left".to_string(),
    }
}

/// `x` with `decimals` decimals, or in exponent notation (as many significant digits) when
/// fixed notation would hide its digits (|x| < 1e-3) or be unreadably long (|x| ≥ 1e12).
fn fixed_or_exponent(x: f64, decimals: usize) -> String {
    if x != 0.0 && x.is_finite() && !(1e-3..1e12).contains(&x.abs()) {
        format!("{x:.decimals$e}")
    } else {
        format!("{x:.decimals$}")
    }
}
