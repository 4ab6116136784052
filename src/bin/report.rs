//! `report`: regenerates the paper into `report/` (HTML page, LaTeX article, figures, CSV
//! tables, `results.json`) and compares every regenerated number with the published one.
//!
//! Exit status: 0 on success; 1 with `--check` when a value of tolerance class `must` lies
//! outside its tolerance (a diff table is printed); 2 on any error (the message names the file
//! and the cause). The work is done by `janus_epimetheus::report::run`.

use clap::Parser;
use janus_epimetheus::comparison::golden::{self, ResultsFile};
use janus_epimetheus::comparison::{rejudge, Reference};
use janus_epimetheus::paper::artifact::Section;
use janus_epimetheus::paper::published::load_published_dir;
use janus_epimetheus::pipeline::{cause_chain, EphemerisChoice, Pipeline, Registry};
use janus_epimetheus::report::output::{read_results_file, results_json};
use janus_epimetheus::report::render::PdfOutcome;
use janus_epimetheus::report::{check, run, summary, CheckReport, RunOptions};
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
#[command(
    name = "report",
    version,
    after_help = "Examples:\n  report                                   rebuild the paper into report/ (index.html, paper.pdf, results.json)\n  report --check                           the same, and exit 1 on a must value out of tolerance or a moved value\n  report --diff tests/golden/results.json report/results.json\n  report --ephemeris horizons:data/jpl     with real HORIZONS tables (janus.txt, epimetheus.txt)"
)]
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
    /// Exit 1 when a value of class `must` is outside its tolerance without a cause that
    /// covers the deviation, or when a regenerated value moved against the golden snapshot.
    #[arg(long)]
    check: bool,
    /// With --check: judge this results.json instead of running the report (status, provenance
    /// and reasons are recomputed from its values; its own verdicts, reasons and explanations are
    /// ignored: the sections' causes come from the golden snapshot, none with --no-golden).
    #[arg(long, value_name = "FILE", requires = "check")]
    results: Option<PathBuf>,
    /// The golden snapshot that --check diffs every regenerated value against.
    #[arg(long, value_name = "FILE", default_value = "tests/golden/results.json")]
    golden: PathBuf,
    /// With --check: do not diff against the golden snapshot (e.g. a partial run).
    #[arg(long, conflicts_with = "update_golden")]
    no_golden: bool,
    /// Rewrite the golden snapshot from this run's results.json.
    #[arg(long, conflicts_with = "results")]
    update_golden: bool,
    /// Show what moved between two results.json files (a table per paper label), then exit.
    #[arg(long, num_args = 2, value_names = ["OLD", "NEW"])]
    diff: Option<Vec<PathBuf>>,
    /// The tolerance policy (default: tolerances.toml beside the published directory).
    #[arg(long, value_name = "FILE")]
    tolerances: Option<PathBuf>,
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
    /// Samples per body of the full-model uncertainty study (section "Uncertainties from the
    /// full model"); more samples tighten the intervals of its quantiles.
    #[arg(long, value_name = "N", default_value_t = janus_epimetheus::pipeline::uncertainty_mc::DEFAULT_MC_SAMPLES)]
    mc_samples: u64,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// The full-model uncertainty study, sharded: `report sweep --body Epimetheus --samples 400
    /// --shard 3/8 --out DIR` computes samples k ≡ 3 (mod 8) into DIR (resuming a killed shard);
    /// `report sweep --merge DIR` checks and joins the shards and writes the statistics.
    Sweep(SweepArgs),
    /// The inversion of the observed librations (beyond the paper), sharded: `report invert
    /// --body Epimetheus --shard 3/8 --out DIR` runs the units u ≡ 3 (mod 8) of the body's grid of
    /// forward runs into DIR (resuming a killed shard); `report invert --merge DIR` checks and
    /// joins the shards and prints the posteriors of every observation set and prior.
    Invert(InvertArgs),
}

#[derive(Debug, clap::Args)]
struct InvertArgs {
    /// Join the shards in DIR (every unit exactly once), write BODY-inversion.json, print the
    /// posteriors.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["body", "shard", "out"])]
    merge: Option<PathBuf>,
    /// Janus or Epimetheus.
    #[arg(long, required_unless_present = "merge")]
    body: Option<janus_epimetheus::params::Body>,
    /// This process's share, i/n: the units u with u mod n = i.
    #[arg(long, default_value = "0/1")]
    shard: String,
    /// Folder of the shard files.
    #[arg(long, required_unless_present = "merge")]
    out: Option<PathBuf>,
    /// Master seed (the nuisance draws; the nodes are fixed).
    #[arg(long, default_value_t = janus_epimetheus::inversion::grid::INVERSION_MASTER_SEED)]
    seed: u64,
    /// Nuisance draws per node (default: the report's, 3 for Janus, 1 for Epimetheus).
    #[arg(long)]
    draws: Option<u64>,
    /// Nodes per prior range (broad and shape-model; default: the report's, 17 and 9 or 13).
    #[arg(long, num_args = 2, value_names = ["BROAD", "SHAPE"])]
    nodes: Option<Vec<usize>>,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Observation file (default: the built-in data/observations.toml).
    #[arg(long, value_name = "FILE")]
    observations: Option<PathBuf>,
}

/// Sizes rayon's global pool (`--threads`); the default pool uses every core.
fn use_threads(threads: Option<usize>) -> Result<(), String> {
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string()),
        None => Ok(()),
    }
}

fn run_invert(options: &Options, args: &InvertArgs) -> Result<ExitCode, String> {
    use janus_epimetheus::inversion::grid;
    use janus_epimetheus::report::invert_sweep as sweep;
    use janus_epimetheus::report::sweep::{Shard, SweepError};
    use_threads(args.threads)?;
    let params = load_params(options)?;
    let cache = match &cache_dir(options) {
        Some(dir) => janus_epimetheus::cache::Cache::in_directory(dir, false),
        None => janus_epimetheus::cache::Cache::disabled(),
    };
    let pipeline = Pipeline::new(params.clone(), options.ephemeris.clone(), cache);
    if let Some(dir) = &args.merge {
        let observations = match &args.observations {
            Some(path) => janus_epimetheus::inversion::observations::Observations::from_toml_file(path),
            None => janus_epimetheus::inversion::observations::Observations::paper_default(),
        }
        .map_err(|e| e.to_string())?;
        let merged = sweep::merge(dir).map_err(|e| e.to_string())?;
        let summary = pipeline.orbital_summary().map_err(|e| cause_chain(&e))?;
        let orbits = janus_epimetheus::paper::validations::OrbitInputs::from_orbital_summary(summary)
            .map_err(|e| cause_chain(&e))?;
        for (def, records) in &merged {
            println!(
                "{}: {} units merged into {}",
                def.body.name(),
                records.len(),
                sweep::merged_file(dir, def.body).display()
            );
            let lines = janus_epimetheus::paper::inversion::posterior_lines(
                &params,
                &orbits,
                &observations,
                def,
                records,
            );
            for line in lines {
                println!("  {line}");
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    let body = args.body.ok_or("--body NAME is required")?;
    let shard: Shard = args.shard.parse().map_err(|e: SweepError| e.to_string())?;
    let out = args.out.clone().ok_or("--out DIR is required")?;
    let mut definition = grid::GridDefinition::default_for(&params, body, args.seed);
    if let Some(m) = args.draws {
        definition.nuisance_draws = m.max(1);
    }
    if let Some(n) = &args.nodes {
        definition = definition.with_node_counts(&params, n[0], n[1]);
    }
    let ctx = pipeline
        .study_context(
            body,
            args.seed,
            janus_epimetheus::paper::monte_carlo::Sampling::SplitNormal,
            definition.plan,
        )
        .map_err(|e| cause_chain(&e))?;
    let (records, computed) = sweep::run_shard(&out, &definition, shard, &|u| {
        grid::run_unit(&ctx, &definition, u)
    })
    .map_err(|e| cause_chain(&e))?;
    println!(
        "{} shard {}/{}: {} units on disk ({} computed now) in {}",
        body.name(),
        shard.index,
        shard.count,
        records.len(),
        computed,
        sweep::shard_file(&out, body, shard).display()
    );
    Ok(ExitCode::SUCCESS)
}

fn load_params(options: &Options) -> Result<janus_epimetheus::params::Parameters, String> {
    match &options.params {
        Some(path) => janus_epimetheus::params::Parameters::from_toml_file(path),
        None => janus_epimetheus::params::Parameters::paper_default(),
    }
    .map_err(|e| cause_chain(&e))
}

#[derive(Debug, clap::Args)]
struct SweepArgs {
    /// Join the shards in DIR (every index exactly once) and write BODY-statistics.json.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["body", "samples", "shard", "out"])]
    merge: Option<PathBuf>,
    /// Janus or Epimetheus.
    #[arg(long, required_unless_present = "merge")]
    body: Option<janus_epimetheus::params::Body>,
    /// Samples N of the whole sweep (all shards), at least 1.
    #[arg(long, required_unless_present = "merge", value_parser = clap::value_parser!(u64).range(1..))]
    samples: Option<u64>,
    /// This process's share, i/n: the samples k with k mod n = i.
    #[arg(long, default_value = "0/1")]
    shard: String,
    /// Folder of the shard files.
    #[arg(long, required_unless_present = "merge")]
    out: Option<PathBuf>,
    /// Master seed (sample k draws from SHA-256(seed, body, k)).
    #[arg(long, default_value_t = janus_epimetheus::pipeline::uncertainty_mc::REPORT_MASTER_SEED)]
    seed: u64,
    /// split-normal (default: the bars as 1σ) or uniform (within the bars).
    #[arg(long, default_value = "split-normal")]
    sampling: String,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// End of the final run (decimal year; default 2006.5 from 1997.5): a longer run checks that
    /// the statistics do not depend on its length.
    #[arg(long, value_name = "YEAR")]
    final_end_year: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn run_sweep(options: &Options, args: &SweepArgs) -> Result<ExitCode, String> {
    use janus_epimetheus::report::sweep;
    use_threads(args.threads)?;
    if let Some(dir) = &args.merge {
        for (stats, _) in sweep::merge(dir).map_err(|e| e.to_string())? {
            println!(
                "{}: {} samples, {} failed; statistics in {}",
                stats.body.name(),
                stats.samples,
                stats.failures.len(),
                sweep::statistics_file(dir, stats.body).display()
            );
            for q in &stats.quantities {
                let v: Vec<String> = q.quantiles.iter().map(|e| format!("{:.6}", e.value)).collect();
                println!(
                    "  {:<16} ({}) 2.5/16/50/84/97.5 %: {}",
                    q.quantity,
                    q.unit,
                    v.join(" ")
                );
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    let body = args.body.ok_or("--body NAME is required")?;
    let shard: sweep::Shard = args.shard.parse().map_err(|e: sweep::SweepError| e.to_string())?;
    let sampling = args
        .sampling
        .parse()
        .map_err(|e: janus_epimetheus::paper::monte_carlo::UnknownSampling| e.to_string())?;
    let out = args.out.clone().ok_or("--out DIR is required")?;
    let cache_dir = cache_dir(options);
    let definition = sweep::SweepDefinition {
        body,
        samples: args.samples.ok_or("--samples N is required")?,
        master_seed: args.seed,
        sampling,
        plan: {
            let mut plan = janus_epimetheus::paper::monte_carlo::StudyPlan::default();
            if let Some(end) = args.final_end_year {
                plan.final_span_years.1 = end;
            }
            plan
        },
    };
    let params = match &options.params {
        Some(path) => janus_epimetheus::params::Parameters::from_toml_file(path),
        None => janus_epimetheus::params::Parameters::paper_default(),
    }
    .map_err(|e| cause_chain(&e))?;
    let cache = match &cache_dir {
        Some(dir) => janus_epimetheus::cache::Cache::in_directory(dir, false),
        None => janus_epimetheus::cache::Cache::disabled(),
    };
    let pipeline = Pipeline::new(params, options.ephemeris.clone(), cache);
    let (records, computed) = sweep::run_shard_on_pipeline(&out, &definition, shard, &pipeline, !args.quiet)
        .map_err(|e| cause_chain(&e))?;
    println!(
        "{} shard {}/{}: {} samples on disk ({} computed now) in {}",
        body.name(),
        shard.index,
        shard.count,
        records.len(),
        computed,
        sweep::shard_file(&out, body, shard).display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The stage cache folder: none with `--no-cache`, else `--cache DIR` or the default one.
fn cache_dir(options: &Options) -> Option<PathBuf> {
    (!options.no_cache).then(|| {
        options
            .cache
            .clone()
            .unwrap_or_else(janus_epimetheus::report::default_cache_dir)
    })
}

fn policy_path(options: &Options) -> PathBuf {
    options
        .tolerances
        .clone()
        .unwrap_or_else(|| janus_epimetheus::comparison::default_policy_path(&options.published))
}

fn read_golden(options: &Options) -> Result<Option<ResultsFile>, String> {
    if options.no_golden {
        return Ok(None);
    }
    read_results_file(&options.golden)
        .map(Some)
        .map_err(|e| format!("golden snapshot: {e} (write one with --update-golden, or pass --no-golden)"))
}

fn check_existing_results(options: &Options, results: &Path) -> Result<ExitCode, String> {
    let file = read_results_file(results).map_err(|e| e.to_string())?;
    let published = load_published_dir(&options.published).map_err(|e| format!("published tables: {e}"))?;
    let reference = Reference::new(&published, &policy_path(options))
        .map_err(|e| e.to_string())?
        .with_fitted_ephemeris(file.ephemeris == "builtin");
    let golden = read_golden(options)?;
    // The file's own explanations excuse nothing: the sections' causes come from the committed
    // snapshot, or from nowhere with --no-golden.
    let rows = rejudge(&reference, &file.results, golden.as_ref());
    let stale = janus_epimetheus::comparison::stale_known(&reference, &rows);
    let rejudged = ResultsFile {
        results: rows.clone(),
        scoreboard: None,
        ..file
    };
    let verdict = check(&rows, &stale, Some(&rejudged), golden.as_ref());
    print!("{}", summary(&rows, 5));
    print_verdict(&verdict);
    Ok(ExitCode::from(verdict.exit_code() as u8))
}

/// Prints the explained deviations, then the failures or the pass line.
fn print_verdict(verdict: &CheckReport) {
    if !verdict.explained.is_empty() {
        println!(
            "{} value(s) deviate with a cause that covers the deviation (shown in the report; not failing):",
            verdict.explained.len()
        );
        print!("{}", CheckReport::table(&verdict.explained));
    }
    if !verdict.known_unexplained.is_empty() {
        println!(
            "{} value(s) deviate without a cause, listed in the known deviations at their present value (not failing):",
            verdict.known_unexplained.len()
        );
        print!("{}", CheckReport::table(&verdict.known_unexplained));
    }
    if !verdict.stale_known.is_empty() {
        println!(
            "check failed: {} listing(s) of the known deviations match no deviation without a cause (remove them):",
            verdict.stale_known.len()
        );
        for line in &verdict.stale_known {
            println!("  {line}");
        }
    }
    if !verdict.failures.is_empty() {
        println!(
            "check failed: {} value(s) outside their tolerance or missing without a cause, and not listed in the known deviations",
            verdict.failures.len()
        );
        print!("{}", CheckReport::table(&verdict.failures));
    }
    if !verdict.golden_changes.is_empty() {
        println!(
            "check failed: {} regenerated value(s) differ from the golden snapshot (rel > {:e}); review with --diff and rewrite it with --update-golden:",
            verdict.golden_changes.len(),
            golden::GOLDEN_REL
        );
        print!("{}", golden::diff_table(&verdict.golden_changes));
    }
    if verdict.exit_code() == 0 {
        println!("check passed: every judged value within its tolerance, caused, or listed as a known deviation at its value, and the golden snapshot unchanged");
    }
}

fn diff_files(old: &Path, new: &Path) -> Result<ExitCode, String> {
    let (a, b) = (
        read_results_file(old).map_err(|e| e.to_string())?,
        read_results_file(new).map_err(|e| e.to_string())?,
    );
    let changes = golden::diff(&a, &b);
    if changes.is_empty() {
        println!(
            "no regenerated value moved between {} and {}",
            old.display(),
            new.display()
        );
    } else {
        println!(
            "{} value(s) moved between {} and {}:",
            changes.len(),
            old.display(),
            new.display()
        );
        print!("{}", golden::diff_table(&changes));
    }
    Ok(ExitCode::SUCCESS)
}

fn main_with_result(options: Options) -> Result<ExitCode, String> {
    if let Some(Command::Sweep(args)) = &options.command {
        return run_sweep(&options, args);
    }
    if let Some(Command::Invert(args)) = &options.command {
        return run_invert(&options, args);
    }
    if let Some(files) = &options.diff {
        return diff_files(&files[0], &files[1]);
    }
    if let Some(results) = &options.results {
        return check_existing_results(&options, results);
    }
    let run_options = RunOptions {
        out_dir: options.out.clone(),
        published_dir: options.published.clone(),
        policy_file: policy_path(&options),
        params_file: options.params.clone(),
        cache_dir: cache_dir(&options),
        fresh: options.fresh,
        only: options.only,
        ephemeris: options.ephemeris.clone(),
        progress: true,
        build_pdf: !options.no_pdf,
        mc_samples: options.mc_samples,
    };
    let registry = Registry::paper();
    eprintln!(
        "report: regenerating the paper into {} with the {} ephemeris: {}{} ({}; a warm cache skips the runs).",
        options.out.display(),
        options.ephemeris,
        registry.plan(options.only),
        options.only.map_or(String::new(), |_| "; the other stages are read from the cache when present".to_string()),
        run_options.cache_dir.as_ref().map_or("no cache".to_string(), |d| format!("cache {}", d.display()))
    );
    let outcome = run(&run_options, &registry).map_err(|e| cause_chain(&e))?;
    println!(
        "report written to {} ({} files)",
        options.out.display(),
        outcome.written.len()
    );
    match &outcome.pdf {
        PdfOutcome::Built(program) => println!("paper.pdf built with {program}"),
        PdfOutcome::NoLatex => println!(
            "paper.pdf not built: neither latexmk nor pdflatex is installed (Debian: apt-get install texlive-latex-base texlive-latex-recommended)"
        ),
        PdfOutcome::Disabled => {}
        PdfOutcome::Failed { program, log_tail } => eprintln!("warning: {program} failed on paper.tex:\n{log_tail}"),
    }
    print!("{}", summary(&outcome.rows, 5));
    if options.timings {
        println!("timings:");
        for t in &outcome.timings {
            let how = t
                .outcome
                .as_ref()
                .map(|o| format!(" ({o:?})"))
                .unwrap_or_default();
            println!("  {:<32} {:>9.3} s{how}", t.name, t.seconds);
        }
        println!(
            "  {:<32} {:>9.3} s",
            "total",
            outcome.timings.iter().map(|t| t.seconds).sum::<f64>()
        );
    }
    let results = ResultsFile {
        ephemeris: options.ephemeris.to_string(),
        code_version: String::new(),
        results: outcome.comparison.rows.clone(),
        beyond_paper: outcome.comparison.beyond_paper.clone(),
        scoreboard: None,
    };
    if options.update_golden {
        let text = results_json(&results.ephemeris, "golden snapshot", &outcome.comparison)
            .map_err(|e| e.to_string())?;
        janus_epimetheus::atomic_file::write_atomically(&options.golden, text)
            .map_err(|e| format!("cannot write {}: {e}", options.golden.display()))?;
        println!("golden snapshot written to {}", options.golden.display());
    }
    if options.check {
        let verdict = check(
            &outcome.rows,
            &outcome.stale_known,
            Some(&results),
            read_golden(&options)?.as_ref(),
        );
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
