//! `ephemeris`: the built-in ephemeris of Janus and Epimetheus.
//!
//! * `--fit`: fit the initial elements at J2000 to the paper's published orbital
//!   representation and write `data/ephemeris-fit.toml` (minutes; the stages print their progress);
//! * `--refine`: continue the fit in `--fit-file` (or the committed one) with its last stage,
//!   until the steps fall below 0.3σ, and write it back (minutes);
//! * `--export FILE.csv [--step 1h] [--from 1950] [--to 2050]`: sampled states, columns
//!   t_tdb_days_from_j2000, body, x, y, z (km), vx, vy, vz (km/s), Saturn-centred in Saturn's
//!   equatorial frame (see `janus_epimetheus::ephemeris::export`);
//! * `--export-spk FILE.bsp [--spk-step 2h] [--from 1950] [--to 2050] [--spk-big-endian]`: the
//!   same states as an SPK kernel (type 13, Janus 610 and Epimetheus 611 relative to Saturn 699,
//!   J2000 frame) that SPICE, `spiceypy` or `anise` read; the interpolation error of the step is
//!   measured against the integration at the halfway epochs, printed and written in the comments
//!   (see `janus_epimetheus::ephemeris_io::spk_export::spk_export_from_half_steps`);
//! * `--initial-state`: the fitted initial state, GM values and J2/J4/J6 as JSON on stdout.
//!
//! Without `--fit`, the state comes from the fit file given by `--fit-file` if it exists,
//! otherwise from the committed fit built into the binary.

use clap::Parser;
use janus_epimetheus::ephemeris::builtin::{parse_fit, EMBEDDED_FIT_TOML};
use janus_epimetheus::ephemeris::export::{
    export_states_csv, parse_duration_days, parse_year_days, ExportSpan, InitialStateReport,
};
use janus_epimetheus::ephemeris::fit::{
    fit_to_representation, refine_fit, FitOptions, FitResult, InitialElements,
};
use janus_epimetheus::ephemeris::nbody::SaturnSystemModel;
use janus_epimetheus::ephemeris::representation::OrbitalRepresentation;
use janus_epimetheus::ephemeris_io::daf::{write_spk_type13, ByteOrder};
use janus_epimetheus::ephemeris_io::spk_export::{builtin_spk_export, spk_comments, SPK_DEFAULT_STEP};
use janus_epimetheus::paper::orbital_representation::published_orbital_representation;
use janus_epimetheus::paper::published::load_published_dir;
use janus_epimetheus::params::Parameters;
use janus_epimetheus::pipeline::Progress;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "ephemeris",
    version,
    about = "Built-in ephemeris of Janus and Epimetheus: fit, export, initial state"
)]
struct Args {
    /// Fit the initial state to the published representation and write the fit file.
    #[arg(long)]
    fit: bool,
    /// Continue the existing fit's last stage until its steps are below 0.3σ; rewrite the fit file.
    #[arg(long, conflicts_with = "fit")]
    refine: bool,
    /// Where the fit is written (--fit) or read (otherwise; the built-in fit if absent).
    #[arg(long, default_value = "data/ephemeris-fit.toml")]
    fit_file: PathBuf,
    /// Directory of the published tables.
    #[arg(long, default_value = "data/published")]
    published: PathBuf,
    /// Comma-separated half-spans (years) of the fit stages.
    #[arg(long)]
    stages: Option<String>,
    /// Write the sampled states to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    export: Option<PathBuf>,
    /// Output step of --export: a number and a unit s, min, h or d.
    #[arg(long, default_value = "1h")]
    step: String,
    /// First epoch of --export, decimal year (J2000 + (year − 2000) × 365.25 d, TDB).
    #[arg(long, default_value = "1950")]
    from: String,
    /// Last epoch of --export, decimal year.
    #[arg(long, default_value = "2050")]
    to: String,
    /// Write the states as an SPK kernel (type 13, little-endian unless --spk-big-endian).
    #[arg(long, value_name = "FILE.bsp")]
    export_spk: Option<PathBuf>,
    /// Step between the states of --export-spk; its interpolation error is measured and printed.
    #[arg(long, default_value = SPK_DEFAULT_STEP)]
    spk_step: String,
    /// Write --export-spk big-endian (`BIG-IEEE`, the order of the Cassini archive's kernels).
    #[arg(long)]
    spk_big_endian: bool,
    /// Print the fitted initial state, GM values and J2/J4/J6 as JSON.
    #[arg(long)]
    initial_state: bool,
}

/// The fit to use: the file given, if it exists, else the committed one.
fn load_fit(args: &Args) -> Result<FitResult, String> {
    match std::fs::read_to_string(&args.fit_file) {
        Ok(text) => parse_fit(&text, &args.fit_file.display().to_string()).map_err(|e| e.to_string()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            parse_fit(EMBEDDED_FIT_TOML, "data/ephemeris-fit.toml (built in)").map_err(|e| e.to_string())
        }
        Err(e) => Err(format!("--fit-file {}: {e}", args.fit_file.display())),
    }
}

/// A progress bar over the fit's iterations (the report's bars: on a terminal only, not under
/// `CI=true`), `stages × max_iterations_per_stage` long; a stage that converges early jumps to
/// the next stage's start. Each iteration's line (rms, largest step) is printed above the bar, or
/// on stderr as before when no bar is drawn.
fn fit_progress(
    what: &'static str,
    options: &FitOptions,
    stages: usize,
) -> (
    indicatif::ProgressBar,
    impl FnMut(&janus_epimetheus::ephemeris::fit::IterationProgress),
) {
    let per_stage = options.max_iterations_per_stage as u64;
    let bar = Progress::for_terminal().bar(what, per_stage * stages as u64);
    let handle = bar.clone();
    let report = move |p: &janus_epimetheus::ephemeris::fit::IterationProgress| {
        handle.set_position(p.stage as u64 * per_stage + p.iteration as u64 + 1);
        handle.set_message(format!("stage {} rms {:.3} km", p.stage, p.rms_km));
        if handle.is_hidden() {
            eprintln!("{what} {p}");
        } else {
            handle.println(format!("{what} {p}"));
        }
    };
    (bar, report)
}

/// Writes a fit file atomically (temporary file, then rename).
fn write_fit(result: &FitResult, path: &std::path::Path) -> Result<(), String> {
    let text = toml::to_string_pretty(result).map_err(|e| e.to_string())?;
    janus_epimetheus::atomic_file::write_atomically(path, text)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!(
        "fit written to {} ({:.0} s of fitting in all)",
        path.display(),
        result.elapsed_s
    );
    Ok(())
}

fn run(args: &Args) -> Result<(), String> {
    if !(args.fit || args.refine || args.export.is_some() || args.export_spk.is_some() || args.initial_state)
    {
        return Err(
            "nothing to do: give --fit, --refine, --export FILE.csv, --export-spk FILE.bsp or --initial-state (see --help)"
                .into(),
        );
    }
    let params = Parameters::paper_default().map_err(|e| e.to_string())?;
    let model = SaturnSystemModel::from_parameters(&params).map_err(|e| e.to_string())?;
    if args.fit {
        fit(args, &model)?;
    }
    if args.refine {
        refine(args, &model)?;
    }
    if args.export.is_none() && args.export_spk.is_none() && !args.initial_state {
        return Ok(());
    }
    let fit = load_fit(args)?;
    if args.initial_state {
        let report = InitialStateReport::new(&model, &fit.fitted, &fit.sigma).map_err(|e| e.to_string())?;
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?
        );
    }
    if let Some(path) = &args.export {
        export_csv(args, &model, &fit, path)?;
    }
    if let Some(path) = &args.export_spk {
        export_spk(args, &model, &fit, path)?;
    }
    Ok(())
}

/// The half-spans (years) of `--stages`, comma-separated.
fn stage_half_spans(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("--stages: `{x}` is not a number"))
        })
        .collect()
}

/// The published orbital representation (of `--published`) the fit is made to.
fn representation(args: &Args) -> Result<OrbitalRepresentation, String> {
    let published = load_published_dir(&args.published).map_err(|e| e.to_string())?;
    published_orbital_representation(&published).map_err(|e| e.to_string())
}

/// `--fit`: fits the initial elements to the published representation and writes the fit file.
fn fit(args: &Args, model: &SaturnSystemModel) -> Result<(), String> {
    let rep = representation(args)?;
    let mut options = FitOptions::default();
    if let Some(s) = &args.stages {
        options.stage_half_spans_years = stage_half_spans(s)?;
    }
    let start = InitialElements::read_off(&rep);
    eprintln!(
        "ephemeris --fit: {} stages (half-spans {:?} years), each printing its progress; the fit goes to {}",
        options.stage_half_spans_years.len(),
        options.stage_half_spans_years,
        args.fit_file.display()
    );
    let (bar, report) = fit_progress("fit", &options, options.stage_half_spans_years.len());
    let result = fit_to_representation(model, &rep, start, &options, report).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    write_fit(&result, &args.fit_file)
}

/// `--refine`: continues the fit's last stage and writes the fit file back.
fn refine(args: &Args, model: &SaturnSystemModel) -> Result<(), String> {
    let rep = representation(args)?;
    let fit = load_fit(args)?;
    let options = FitOptions::default();
    eprintln!(
        "ephemeris --refine: the last stage of {} again; the fit goes to {}",
        args.fit_file.display(),
        args.fit_file.display()
    );
    let (bar, report) = fit_progress("refinement", &options, 1);
    let result = refine_fit(model, &rep, &fit, &options, report).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    write_fit(&result, &args.fit_file)
}

/// `--export`: the sampled states as CSV.
fn export_csv(
    args: &Args,
    model: &SaturnSystemModel,
    fit: &FitResult,
    path: &std::path::Path,
) -> Result<(), String> {
    let span = ExportSpan {
        from_days: parse_year_days(&args.from, "--from").map_err(|e| e.to_string())?,
        to_days: parse_year_days(&args.to, "--to").map_err(|e| e.to_string())?,
        step_days: parse_duration_days(&args.step, "--step").map_err(|e| e.to_string())?,
    };
    let clock = std::time::Instant::now();
    let export = export_states_csv(model, &fit.fitted, &span, path).map_err(|e| e.to_string())?;
    eprintln!(
        "{} rows written to {} (integration step {:.0} s, {:.1} s)",
        export.lines,
        path.display(),
        export.step_s,
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `--export-spk`: integrates at half the SPK step, writes every second state as SPK type 13 and
/// measures the interpolation at the states in between.
fn export_spk(
    args: &Args,
    model: &SaturnSystemModel,
    fit: &FitResult,
    path: &std::path::Path,
) -> Result<(), String> {
    let step_days = parse_duration_days(&args.spk_step, "--spk-step").map_err(|e| e.to_string())?;
    let from_days = parse_year_days(&args.from, "--from").map_err(|e| e.to_string())?;
    let to_days = parse_year_days(&args.to, "--to").map_err(|e| e.to_string())?;
    let state = fit.fitted.state(model).map_err(|e| e.to_string())?;
    let clock = std::time::Instant::now();
    let export =
        builtin_spk_export(model, &state, from_days, to_days, step_days).map_err(|e| e.to_string())?;
    let order = if args.spk_big_endian {
        ByteOrder::BigIeee
    } else {
        ByteOrder::LittleIeee
    };
    let bytes = write_spk_type13(path, &export.segments, &spk_comments(model, fit, &export), order)
        .map_err(|e| e.to_string())?;
    eprintln!(
        "{} written ({} bytes, {}, 2 segments of {} states every {} h, {:.1} s); interpolation error at the {} halfway epochs: at most {:.3} m, {:.3e} m/s",
        path.display(),
        bytes,
        order.format_name(),
        export.segments[0].states.len(),
        step_days * 24.0,
        clock.elapsed().as_secs_f64(),
        export.checked_epochs,
        export.max_interpolation_error_km * 1e3,
        export.max_interpolation_error_km_s * 1e3
    );
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ephemeris: {e}");
            ExitCode::from(2)
        }
    }
}
