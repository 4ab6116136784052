//! `naff`: frequency analysis of a signal stored in a CSV file (NAFF, `equ:naff`).
//!
//! Prints the quasi-periodic terms as a table, or as JSON with `--json`:
//! `[{frequency, amplitude, phase_deg, re, im}]`, frequency in rad per time unit.
//! Bad input is reported with the file, line and column, and exit code 2; bad options
//! with the option's name (`--window` in 1..=20, `--terms` in 1..=1000, `--epoch` finite
//! and within 100 span lengths of the sampled span's centre; negative values are accepted
//! as `--epoch -1`). Values and time are normalised by powers of two before the analysis,
//! so signals of any magnitude representable in double precision are analysed alike.

use clap::{Parser, ValueEnum};
use janus_epimetheus::naff::input::{read_csv_signal, SignalColumns};
use janus_epimetheus::naff::{NaffError, NaffOptions, SignalKind, StopReason, MAX_TERMS, MAX_WINDOW_ORDER};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Clone, Copy, ValueEnum)]
enum TimeUnit {
    Day,
    Year,
}

/// Frequency analysis (NAFF) of a uniformly sampled signal in a CSV file.
#[derive(Debug, Parser)]
#[command(
    name = "naff",
    version,
    after_help = "Example:\n  naff orbit.csv --time t --re x --im y --time-unit day --terms 10 --epoch -365.25 --json"
)]
struct Args {
    /// CSV file with a header row.
    file: PathBuf,
    /// Column holding the time.
    #[arg(long)]
    time: String,
    /// Unit of the time column; frequencies are reported in rad per this unit.
    #[arg(long, value_enum, default_value = "day")]
    time_unit: TimeUnit,
    /// Column holding the (real part of the) signal.
    #[arg(long = "re")]
    real: String,
    /// Column holding the imaginary part (complex signal).
    #[arg(long = "im")]
    imaginary: Option<String>,
    /// Largest number of terms (1 to 1000).
    #[arg(long, default_value_t = 20, value_parser = parse_terms, allow_negative_numbers = true)]
    terms: usize,
    /// Order of the Hanning window (1 to 20).
    #[arg(long, default_value_t = 1, value_parser = parse_window, allow_negative_numbers = true)]
    window: u32,
    /// Epoch (in the time column's unit) of the printed phases; finite, within 100 span
    /// lengths of the centre of the sampled span [default: 0]
    #[arg(long, value_parser = parse_epoch, allow_hyphen_values = true)]
    epoch: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

fn parse_terms(s: &str) -> Result<usize, String> {
    let n: usize = s.parse().map_err(|e| format!("not a whole number ({e})"))?;
    if !(1..=MAX_TERMS).contains(&n) {
        return Err(format!("must be between 1 and {MAX_TERMS}"));
    }
    Ok(n)
}

fn parse_window(s: &str) -> Result<u32, String> {
    let p: u32 = s.parse().map_err(|e| format!("not a whole number ({e})"))?;
    if !(1..=MAX_WINDOW_ORDER).contains(&p) {
        return Err(format!(
            "must be between 1 and {MAX_WINDOW_ORDER} (higher orders weight only a small middle part of the span and lose accuracy)"
        ));
    }
    Ok(p)
}

fn parse_epoch(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("not a number ({e})"))?;
    if !x.is_finite() {
        return Err("must be a finite number".into());
    }
    Ok(x)
}

/// The command-line flag of an analysis option.
fn flag_of(option: &str) -> &str {
    match option {
        "max_terms" => "--terms",
        "window_order" => "--window",
        "epoch" => "--epoch",
        other => other,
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

#[derive(serde::Serialize)]
struct JsonTerm {
    frequency: f64,
    amplitude: f64,
    phase_deg: f64,
    re: f64,
    im: f64,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let columns = SignalColumns {
        time: args.time.clone(),
        real: args.real.clone(),
        imaginary: args.imaginary.clone(),
    };
    let signal = match read_csv_signal(&args.file, &columns, 1.0) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("naff: {e}");
            return ExitCode::from(2);
        }
    };
    let options = NaffOptions {
        max_terms: args.terms,
        window_order: args.window,
        epoch: args.epoch.unwrap_or(0.0),
        ..Default::default()
    };
    let spectrum = match signal.analyse(&options) {
        Ok(s) => s,
        Err(NaffError::BadOption { name, reason }) => {
            let hint = if name == "epoch" && args.epoch.is_none() {
                " (the default epoch; give one with --epoch)"
            } else {
                ""
            };
            eprintln!("naff: invalid value for {}: {reason}{hint}", flag_of(name));
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("naff: {}: {e}", args.file.display());
            return ExitCode::from(2);
        }
    };
    let unit = match args.time_unit {
        TimeUnit::Day => "d",
        TimeUnit::Year => "y",
    };
    if args.json {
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
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).expect("terms serialise")
        );
    } else {
        let kind = match spectrum.kind {
            SignalKind::Real => "real signal: terms |A| cos(ω(t − epoch) + φ)",
            SignalKind::Complex => "complex signal: terms A e^{i(ω(t − epoch) + φ)}",
        };
        println!("# {} — {kind}", args.file.display());
        println!("# resolution 2π/span = {:.6e} rad/{unit}", spectrum.resolution);
        println!(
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
            println!(
                "{:>4} {:>22} {:>16.9e} {:>12.6} {:>18}",
                i + 1,
                fixed_or_exponent(t.frequency, 12),
                t.modulus(),
                t.phase_rad().to_degrees(),
                fixed_or_exponent(period, 9)
            );
        }
        let why = match &spectrum.stop {
            StopReason::MaxTerms => "maximum number of terms reached".to_string(),
            StopReason::AmplitudeFloor { modulus, .. } => format!("next term below the amplitude floor ({modulus:.3e})"),
            StopReason::CloseFrequencies { candidate, existing, separation_resolutions } => format!(
                "next frequency {candidate:.9} is within {separation_resolutions:.2} resolution units of {existing:.9}: not resolved on this span"
            ),
            StopReason::Exhausted => "nothing measurable left".to_string(),
        };
        println!(
            "# stopped: {why}; relative residual {:.3e}",
            spectrum.relative_residual
        );
    }
    ExitCode::SUCCESS
}
