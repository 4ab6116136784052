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
use janus_epimetheus::naff::listing::{spectrum_json, spectrum_table};
use janus_epimetheus::naff::{NaffError, NaffOptions, MAX_TERMS, MAX_WINDOW_ORDER};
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

/// The unit symbol frequencies are given per (rad per day or per year).
fn unit_symbol(unit: TimeUnit) -> &'static str {
    match unit {
        TimeUnit::Day => "d",
        TimeUnit::Year => "y",
    }
}

/// The message of a failed analysis: an invalid option named by its flag, else the file's error.
fn analysis_error(args: &Args, error: NaffError) -> String {
    match error {
        NaffError::BadOption { name, reason } => {
            let hint = if name == "epoch" && args.epoch.is_none() {
                " (the default epoch; give one with --epoch)"
            } else {
                ""
            };
            format!("invalid value for {}: {reason}{hint}", flag_of(name))
        }
        e => format!("{}: {e}", args.file.display()),
    }
}

/// Reads the signal, analyses it and prints the listing.
fn run(args: &Args) -> Result<(), String> {
    let columns = SignalColumns {
        time: args.time.clone(),
        real: args.real.clone(),
        imaginary: args.imaginary.clone(),
    };
    let signal = read_csv_signal(&args.file, &columns, 1.0).map_err(|e| e.to_string())?;
    let options = NaffOptions {
        max_terms: args.terms,
        window_order: args.window,
        epoch: args.epoch.unwrap_or(0.0),
        ..Default::default()
    };
    let spectrum = signal.analyse(&options).map_err(|e| analysis_error(args, e))?;
    if args.json {
        println!("{}", spectrum_json(&spectrum));
    } else {
        print!(
            "{}",
            spectrum_table(&spectrum, &args.file, unit_symbol(args.time_unit))
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("naff: {message}");
            ExitCode::from(2)
        }
    }
}
