//! `report`: regenerates the paper into `report/` (HTML page, LaTeX article, figures, CSV
//! tables, `results.json`) and compares every regenerated number with the published one.
//!
//! Exit status: 0 on success; 1 with `--check` when a value of tolerance class `must` lies
//! outside its tolerance (a diff table is printed); 2 on any error (the message names the file
//! and the cause). The work is done by `janus_epimetheus::report::run`.

use clap::Parser;
use janus_epimetheus::paper::artifact::Section;
use janus_epimetheus::paper::published::load_published_dir;
use janus_epimetheus::report::output::read_results_file;
use janus_epimetheus::report::render::PdfOutcome;
use janus_epimetheus::report::{check_rows, rejudge_rows, run, summary, EphemerisChoice, Registry, RunOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn parse_section(text: &str) -> Result<Section, String> {
    Section::from_slug(text).ok_or_else(|| {
        let names: Vec<&str> = Section::ALL.iter().map(|s| s.slug()).collect();
        format!("unknown section `{text}`; expected one of {}", names.join(", "))
    })
}

/// Regenerates the paper "Theory of the rotation of Janus and Epimetheus" and diffs it against
/// the published numbers.
#[derive(Debug, Parser)]
#[command(name = "report", version)]
struct Options {
    /// Run only the stages of this section (others are read from the cache when present).
    #[arg(long, value_name = "SECTION", value_parser = parse_section)]
    only: Option<Section>,
    /// Orbit source: builtin, horizons:PATH or spk:PATH.
    #[arg(long, value_name = "SOURCE", default_value = "builtin")]
    ephemeris: EphemerisChoice,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "report")]
    out: PathBuf,
    /// Exit 1 when a value of class `must` is outside its tolerance, printing the differences.
    #[arg(long)]
    check: bool,
    /// With --check: judge this results.json instead of running the report.
    #[arg(long, value_name = "FILE", requires = "check")]
    results: Option<PathBuf>,
    /// Recompute every stage, ignoring the cache.
    #[arg(long)]
    fresh: bool,
    /// Print the time of each stage.
    #[arg(long)]
    timings: bool,
    /// Directory of the published tables.
    #[arg(long, value_name = "DIR", default_value = "data/published")]
    published: PathBuf,
    /// Parameter file (default: the built-in data/parameters.toml).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Cache directory (default: .cache/ in the project root above the current directory, else
    /// $XDG_CACHE_HOME/janus-epimetheus or ~/.cache/janus-epimetheus).
    #[arg(long, value_name = "DIR")]
    cache: Option<PathBuf>,
    /// Do not read or write the stage cache.
    #[arg(long, conflicts_with = "cache")]
    no_cache: bool,
    /// Do not try to build paper.pdf.
    #[arg(long)]
    no_pdf: bool,
}

fn check_existing_results(options: &Options, results: &Path) -> Result<ExitCode, String> {
    let (_, rows) = read_results_file(results).map_err(|e| e.to_string())?;
    let published = load_published_dir(&options.published).map_err(|e| format!("published tables: {e}"))?;
    let rows = rejudge_rows(&rows, &published);
    let verdict = check_rows(&rows);
    print!("{}", summary(&rows, 5));
    print_verdict(&verdict);
    Ok(ExitCode::from(verdict.exit_code() as u8))
}

/// Prints the explained deviations, then the failures or the pass line.
fn print_verdict(verdict: &janus_epimetheus::report::CheckReport) {
    if !verdict.explained.is_empty() {
        println!("{} value(s) of class `must` deviate with a written explanation (shown in the report; not failing):", verdict.explained.len());
        print!("{}", verdict.explained_table());
    }
    if verdict.exit_code() != 0 {
        println!("check failed: {} value(s) of class `must` outside their tolerance without an explanation", verdict.failures.len());
        print!("{}", verdict.diff_table());
    } else {
        println!("check passed: no value of class `must` outside its tolerance without an explanation");
    }
}

fn main_with_result(options: Options) -> Result<ExitCode, String> {
    if let Some(results) = &options.results {
        return check_existing_results(&options, results);
    }
    let run_options = RunOptions {
        out_dir: options.out.clone(),
        published_dir: options.published.clone(),
        params_file: options.params.clone(),
        cache_dir: if options.no_cache {
            None
        } else {
            Some(options.cache.clone().unwrap_or_else(janus_epimetheus::report::default_cache_dir))
        },
        fresh: options.fresh,
        only: options.only,
        ephemeris: options.ephemeris.clone(),
        progress: true,
        build_pdf: !options.no_pdf,
    };
    let outcome = run(&run_options, &Registry::paper()).map_err(|e| e.to_string())?;
    println!("report written to {} ({} files)", options.out.display(), outcome.written.len());
    match &outcome.pdf {
        PdfOutcome::Built(program) => println!("paper.pdf built with {program}"),
        PdfOutcome::NoLatex => println!("paper.pdf not built: neither latexmk nor pdflatex is installed"),
        PdfOutcome::Disabled => {}
        PdfOutcome::Failed { program, log_tail } => eprintln!("warning: {program} failed on paper.tex:\n{log_tail}"),
    }
    print!("{}", summary(&outcome.rows, 5));
    if options.timings {
        println!("timings:");
        for t in &outcome.timings {
            let how = t.outcome.as_ref().map(|o| format!(" ({o:?})")).unwrap_or_default();
            println!("  {:<32} {:>9.3} s{how}", t.name, t.seconds);
        }
        println!("  {:<32} {:>9.3} s", "total", outcome.timings.iter().map(|t| t.seconds).sum::<f64>());
    }
    if options.check {
        let verdict = check_rows(&outcome.rows);
        print_verdict(&verdict);
        return Ok(ExitCode::from(verdict.exit_code() as u8));
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    let options = Options::parse();
    match main_with_result(options) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
