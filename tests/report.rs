//! The report pipeline end to end: determinism of `results.json` and `tables/`, the stage cache
//! (warm runs read it, corrupt entries are recomputed), atomic output (a failing run leaves the
//! previous report intact), `--check` (exit code and diff line), and errors naming the file.

use janus_epimetheus::comparison::{compare, rejudge, Comparison, ComparisonRow, Reason, Reference, Status};
use janus_epimetheus::paper::artifact::{
    Artifact, Explanation, Figure, Panel, RegeneratedValue, Section, Series,
};
use janus_epimetheus::paper::published::{PublishedSet, ToleranceClass};
use janus_epimetheus::pipeline::{EphemerisChoice, Pipeline, Registry, StageError, StageId, StageOutcome};
use janus_epimetheus::report::output::{read_results_file, results_json};
use janus_epimetheus::report::{check, display_label, owed_by, run, PAPER_FIGURES};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{crate_root, key_of, test_run_options as options};

fn published() -> PublishedSet {
    common::published_set().clone()
}

/// Every file under `dir/sub`, name → bytes.
fn files_under(dir: &Path, sub: &str) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
        let entry = entry.unwrap();
        out.insert(
            entry.file_name().to_string_lossy().into_owned(),
            std::fs::read(entry.path()).unwrap(),
        );
    }
    out
}

#[test]
fn two_computations_give_byte_identical_results_and_tables_and_cover_every_published_value() {
    let temp = tempfile::tempdir().unwrap();
    let (out1, out2) = (temp.path().join("a"), temp.path().join("b"));
    let (cache1, cache2) = (temp.path().join("cache-a"), temp.path().join("cache-b"));
    let first = run(&options(&out1, Some(&cache1)), &appendix_only()).unwrap();
    let second = run(&options(&out2, Some(&cache2)), &appendix_only()).unwrap();
    // Each run starts from an empty cache of its own and computes the appendix stage: two
    // computations, which must not differ in any byte.
    let stage = |o: &janus_epimetheus::report::RunOutcome| {
        o.timings
            .iter()
            .find(|t| t.name == "appendix-cassini-states")
            .and_then(|t| t.outcome.clone())
    };
    assert_eq!(stage(&first), Some(StageOutcome::Computed));
    assert_eq!(stage(&second), Some(StageOutcome::Computed));
    assert_eq!(
        std::fs::read(out1.join("results.json")).unwrap(),
        std::fs::read(out2.join("results.json")).unwrap()
    );
    let tables = files_under(&out1, "tables");
    assert_eq!(tables, files_under(&out2, "tables"));
    assert_eq!(files_under(&out1, "figures"), files_under(&out2, "figures"));

    // Every published value is a row; the values of the sections without a stage in this
    // registry are missing, and say which section computes them.
    let published = published();
    let rows = read_results_file(&out1.join("results.json")).unwrap().results;
    assert_eq!(rows.len(), published.len());
    for row in rows
        .iter()
        .filter(|r| owed_by(r.key.label.as_str()).is_some_and(|o| o.section != Section::Appendix))
    {
        let owed = owed_by(row.key.label.as_str()).unwrap();
        assert_eq!(row.status, Status::Missing, "{}", row.key);
        let Some(Reason::NotRegenerated { text }) = &row.reason else {
            panic!("{}: {:?}", row.key, row.reason)
        };
        assert!(text.contains(owed.section.slug()), "{}: {text}", row.key);
        assert_eq!(row.published, published.get(&row.key).unwrap().value);
    }
    // One comparison CSV per published label, with one line per published cell.
    let mut per_label: BTreeMap<String, usize> = BTreeMap::new();
    for p in published.iter().filter(|p| p.bar.is_none()) {
        *per_label
            .entry(display_label(&p.key).as_str().replace(':', "_"))
            .or_default() += 1;
    }
    for (stem, count) in per_label {
        let csv = tables
            .get(&format!("{stem}.csv"))
            .unwrap_or_else(|| panic!("no tables/{stem}.csv"));
        assert_eq!(String::from_utf8_lossy(csv).lines().count(), count + 1, "{stem}");
    }
    // The figure the appendix regenerates is there as SVG and PNG; the other paper figures are owed.
    let figures = files_under(&out1, "figures");
    assert!(figures.contains_key("fig_cs.svg") && figures.contains_key("fig_cs.png"));
    assert_eq!(&figures["fig_cs.png"][1..4], b"PNG");
    let html = std::fs::read_to_string(out1.join("index.html")).unwrap();
    for (label, _) in PAPER_FIGURES {
        assert!(
            html.contains(&format!("data-label=\"{label}\"")),
            "{label} absent from index.html"
        );
    }
    let tex = std::fs::read_to_string(out1.join("paper.tex")).unwrap();
    assert!(tex.contains("\\keptfigure{figures/fig_cs.png}"));
    assert!(tex.contains("has no stage in this run"));
    assert_links_resolve(&tex);
}

/// The arguments of every `command` + `open` … `close` in `tex` (`\\hyperlink{` … `}`).
fn arguments<'a>(tex: &'a str, open: &str, close: char) -> Vec<&'a str> {
    tex.match_indices(open)
        .filter_map(|(at, _)| {
            let rest = &tex[at + open.len()..];
            rest.find(close).map(|end| &rest[..end])
        })
        .collect()
}

/// The PDF's links lead somewhere: every `\\hyperlink` to a `\\hypertarget` of the document,
/// every equation reference (`\\hyperref[…]`) to a `\\label`ed equation, and there are some.
fn assert_links_resolve(tex: &str) {
    assert!(tex.contains("]{hyperref}"), "paper.tex does not load hyperref");
    // Headings carry `\\hypertarget{name}{}`; a figure passes its name to `\\keptfigure{file}{name}`.
    let figure_targets = arguments(tex, "\\keptfigure{", '\n')
        .into_iter()
        .filter_map(|line| line.split_once("}{").and_then(|(_, rest)| rest.split('}').next()));
    let targets: std::collections::HashSet<&str> = arguments(tex, "\\hypertarget{", '}')
        .into_iter()
        .chain(figure_targets)
        .collect();
    let labels: std::collections::HashSet<&str> = arguments(tex, "\\label{", '}').into_iter().collect();
    let links = arguments(tex, "\\hyperlink{", '}');
    let references = arguments(tex, "\\hyperref[", ']');
    assert!(
        !links.is_empty() && !references.is_empty(),
        "no table or equation link in paper.tex"
    );
    for link in links {
        assert!(
            targets.contains(link),
            "\\hyperlink{{{link}}} has no \\hypertarget"
        );
    }
    for reference in references {
        assert!(
            labels.contains(reference),
            "\\hyperref[{reference}] has no \\label"
        );
    }
}

#[test]
fn corrupt_cache_entry_is_recomputed_and_the_report_is_unchanged() {
    let temp = tempfile::tempdir().unwrap();
    let (out, cache) = (temp.path().join("out"), temp.path().join("cache"));
    let registry = appendix_only();
    run(&options(&out, Some(&cache)), &registry).unwrap();
    let reference = std::fs::read(out.join("tables/fig_cs.rows.csv")).unwrap();
    let entries: Vec<PathBuf> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(entries.len(), 1);
    let bytes = std::fs::read(&entries[0]).unwrap();
    std::fs::write(&entries[0], &bytes[..bytes.len() / 2]).unwrap();
    let again = run(&options(&out, Some(&cache)), &registry).unwrap();
    let outcome = again
        .timings
        .iter()
        .find(|t| t.name == "appendix-cassini-states")
        .and_then(|t| t.outcome.clone());
    assert_eq!(outcome, Some(StageOutcome::RecomputedCorrupt));
    assert_eq!(
        std::fs::read(out.join("tables/fig_cs.rows.csv")).unwrap(),
        reference
    );
    assert_eq!(
        std::fs::read(&entries[0]).unwrap(),
        bytes,
        "the rewritten entry is the original one"
    );
}

/// Only the (fast, orbit-free) appendix stage, for tests of the pipeline's mechanics.
fn appendix_only() -> Registry {
    Registry::empty().with_stage(StageId::CassiniStates)
}

fn stage_with_bad_figure(_: &Pipeline) -> Result<Vec<Artifact>, StageError> {
    let mut artifact = Artifact::new("fig:broken", "a figure with a NaN", Section::Appendix);
    artifact.figure = Some(Figure {
        panels: vec![Panel {
            title: "broken".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series::line("nan", vec![0.0, 1.0], vec![0.0, f64::NAN])],
            frame: Default::default(),
        }],
        columns: 1,
    });
    Ok(vec![artifact])
}

#[test]
fn a_run_failing_while_rendering_leaves_the_previous_report_intact() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("out");
    run(&options(&out, None), &appendix_only()).unwrap();
    let before = (
        files_under(&out, "tables"),
        std::fs::read(out.join("results.json")).unwrap(),
        std::fs::read(out.join("index.html")).unwrap(),
    );
    let failing = appendix_only().with("broken", Section::Appendix, stage_with_bad_figure);
    let err = run(&options(&out, None), &failing).unwrap_err();
    assert!(err.to_string().contains("fig:broken"), "{err}");
    let after = (
        files_under(&out, "tables"),
        std::fs::read(out.join("results.json")).unwrap(),
        std::fs::read(out.join("index.html")).unwrap(),
    );
    assert!(before == after, "the failing run changed the previous report");
    let leftovers: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "staging left behind: {leftovers:?}");
}

/// The rows of a comparison where only `key` is regenerated, at `value` (with `explanation`),
/// then stored as "reproduced" with no reason: a check must re-judge the value, not trust the
/// stored verdict.
fn rows_with_one_value(
    published: &PublishedSet,
    key: &str,
    value: f64,
    explanation: Option<Explanation>,
) -> Vec<ComparisonRow> {
    let unit = published.get(&key_of(key)).unwrap().unit;
    let mut art = Artifact::new("tab:test", "one value", Section::Appendix);
    let mut v = RegeneratedValue::new(key, value, unit);
    v.explanation = explanation;
    art.push(v);
    let mut rows = compare(published, &[art]).unwrap();
    let row = rows.iter_mut().find(|r| r.key.to_string() == key).unwrap();
    row.status = Status::Reproduced;
    row.reason = None;
    rows
}

/// A published value of class `must` with a relative tolerance above its printed precision,
/// and that tolerance.
fn a_must_value(published: &PublishedSet) -> (String, f64, f64) {
    let reference = Reference::beside(published).unwrap();
    let p = published
        .iter()
        .find(|p| {
            let t = reference.cell(p).tolerance;
            t.class == ToleranceClass::Must
                && t.abs.is_none()
                && t.error_bar.is_none()
                && t.rel
                    .is_some_and(|r| r * p.value.abs() > 10.0 * t.printed_half_unit)
                && p.value != 0.0
        })
        .unwrap();
    (
        p.key.to_string(),
        p.value,
        reference.cell(p).tolerance.rel.unwrap(),
    )
}

/// The rows re-judged with their own explanations trusted, as a section's causes are when they
/// come from the committed snapshot.
fn judged(published: &PublishedSet, rows: &[ComparisonRow]) -> Vec<ComparisonRow> {
    let trusted = janus_epimetheus::report::output::ResultsFile {
        ephemeris: "builtin".into(),
        code_version: String::new(),
        results: rows.to_vec(),
        beyond_paper: vec![],
        scoreboard: None,
    };
    rejudge(&Reference::beside(published).unwrap(), rows, Some(&trusted))
}

#[test]
fn check_fails_exactly_when_a_must_value_leaves_its_tolerance_uncovered() {
    let published = published();
    let (key, value, rel) = a_must_value(&published);
    let outside = judged(
        &published,
        &rows_with_one_value(&published, &key, value * (1.0 + 1.5 * rel), None),
    );
    let verdict = check(&outside, &[], None, None);
    assert_eq!(verdict.exit_code(), 1);
    let failure = verdict
        .failures
        .iter()
        .find(|f| f.key == key)
        .expect("the deviating value fails");
    assert!((failure.deviation.unwrap() - 1.5 * rel * value).abs() <= 1e-12 * value.abs());
    assert!(janus_epimetheus::report::CheckReport::table(&verdict.failures)
        .lines()
        .any(|l| l.starts_with(&key)));
    // The same deviation with a written cause that covers it is listed, not failed...
    let covering = Explanation {
        text: "an input differs by 2 %".into(),
        covers_rel: 2.0 * rel,
        other_reading_ratio: None,
        free_libration: None,
        propagated: None,
    };
    let explained = judged(
        &published,
        &rows_with_one_value(&published, &key, value * (1.0 + 1.5 * rel), Some(covering)),
    );
    let verdict = check(&explained, &[], None, None);
    assert!(
        verdict
            .explained
            .iter()
            .any(|f| f.key == key && f.reason == "an input differs by 2 %"),
        "{:?}",
        verdict.explained
    );
    assert!(!verdict.failures.iter().any(|f| f.key == key));
    // ...but a cause that accounts for less than the deviation explains nothing.
    let short = Explanation {
        text: "an input differs by 0.1 %".into(),
        covers_rel: 0.5 * rel,
        other_reading_ratio: None,
        free_libration: None,
        propagated: None,
    };
    let uncovered = judged(
        &published,
        &rows_with_one_value(&published, &key, value * (1.0 + 1.5 * rel), Some(short)),
    );
    let verdict = check(&uncovered, &[], None, None);
    let failure = verdict
        .failures
        .iter()
        .find(|f| f.key == key)
        .expect("an uncovered deviation fails");
    assert!(
        failure.reason.contains("accounts for up to"),
        "{}",
        failure.reason
    );
    let inside = judged(
        &published,
        &rows_with_one_value(&published, &key, value * (1.0 + 0.5 * rel), None),
    );
    assert_eq!(
        inside.iter().find(|r| r.key.to_string() == key).unwrap().status,
        Status::Reproduced
    );
}

/// A printed pair of slopes that breaks the exchange law of the two satellites (the I drifts of
/// text:drift) covers a deviating slope only where ours is within tolerance of the value the law
/// gives from the printed partner; the e pair keeps its law and excuses nothing.
#[test]
fn a_law_broken_by_the_printed_pair_covers_only_values_near_what_the_law_gives() {
    use janus_epimetheus::comparison::consistency::exchange_implied_slope;
    let published = published();
    let value = |k: &str| published.get(&key_of(k)).unwrap().value;
    let implied_epimetheus_i_slope = exchange_implied_slope(
        value("text:introduction/Janus_over_Epimetheus/mass_ratio"),
        [
            value("text:drift/Janus:I/value_at_J2000"),
            value("text:drift/Epimetheus:I/value_at_J2000"),
        ],
        [
            value("text:drift/Janus:I/slope_per_year"),
            value("text:drift/Epimetheus:I/slope_per_year"),
        ],
        1,
    );
    let key = "text:drift/Epimetheus:I/slope_per_year";
    let reference = Reference::beside(&published).unwrap();
    let rel = reference
        .cell(published.get(&key_of(key)).unwrap())
        .tolerance
        .rel
        .unwrap();
    let reason_at = |regenerated: f64| {
        let rows = judged(
            &published,
            &rows_with_one_value(&published, key, regenerated, None),
        );
        let row = rows.into_iter().find(|r| r.key.to_string() == key).unwrap();
        (row.status, row.reason)
    };
    // The printed slope lies below the law's value, so a value half a tolerance above the law's
    // deviates from the print, with the law as its cause.
    assert!(implied_epimetheus_i_slope * (1.0 + 0.5 * rel) > value(key) * (1.0 + rel));
    let (status, reason) = reason_at(implied_epimetheus_i_slope * (1.0 + 0.5 * rel));
    assert_eq!(status, Status::Deviates);
    assert!(
        matches!(reason, Some(Reason::PublishedBreaksLaw { .. })),
        "{reason:?}"
    );
    // Farther from the law's value than the tolerance: no cause.
    let (status, reason) = reason_at(implied_epimetheus_i_slope * (1.0 + 2.0 * rel));
    assert_eq!(status, Status::Deviates);
    assert!(matches!(reason, Some(Reason::Unexplained { .. })), "{reason:?}");
    // The printed e slopes keep their law within their errors: nothing is excused there.
    let e_key = "text:drift/Epimetheus:e/slope_per_year";
    let rows = judged(
        &published,
        &rows_with_one_value(&published, e_key, value(e_key) * (1.0 + 2.0 * rel), None),
    );
    let row = rows.iter().find(|r| r.key.to_string() == e_key).unwrap();
    assert!(
        matches!(row.reason, Some(Reason::Unexplained { .. })),
        "{:?}",
        row.reason
    );
}

#[test]
fn a_free_libration_implied_by_the_printed_excursion_covers_only_errors_it_raises_to_the_print() {
    use janus_epimetheus::paper::artifact::FreeLibrationResponse;
    use janus_epimetheus::units::Unit;
    let published = published();
    let key = "tab:err/Janus:epsilon/error";
    let printed = published.get(&key_of(key)).unwrap().value;
    let printed_excursion = published
        .get(&key_of("tab:err/Janus:epsilon/amplitude"))
        .unwrap()
        .value
        - published.get(&key_of("tab:obli2/0,0,0/Janus")).unwrap().value;
    let reason_at = |regenerated: f64, our_excursion: f64, error_per_amplitude: f64| {
        let explanation = Explanation {
            text: "a probe run".into(),
            covers_rel: 0.0,
            other_reading_ratio: None,
            free_libration: Some(FreeLibrationResponse {
                unit: Unit::Arcsec,
                probe_amplitude: 0.1,
                excursion: our_excursion,
                excursion_per_amplitude: 1.0,
                value_per_amplitude: error_per_amplitude,
            }),
            propagated: None,
        };
        let rows = judged(
            &published,
            &rows_with_one_value(&published, key, regenerated, Some(explanation)),
        );
        let row = rows.into_iter().find(|r| r.key.to_string() == key).unwrap();
        assert_eq!(row.status, Status::Deviates, "{regenerated}");
        row.reason.unwrap()
    };
    // Our excursion 0.06 below the printed one: the print implies a free amplitude A of
    // printed − 0.06, which brings an error of printed − A (ours) up to the printed error.
    let amplitude = printed_excursion - 0.06;
    assert!(amplitude > 0.0);
    let ours = 0.2 * printed;
    let reason = reason_at(ours, 0.06, (printed - ours) / amplitude);
    assert!(
        matches!(reason, Reason::FreeLibrationInPrint { .. }),
        "{reason:?}"
    );
    // An error that barely answers the free libration stays far from the print: no cause.
    let reason = reason_at(ours, 0.06, 0.1 * (printed - ours) / amplitude);
    assert!(matches!(reason, Reason::Unexplained { .. }), "{reason:?}");
    // One that answers it four times over overshoots the print: no cause either.
    let reason = reason_at(ours, 0.06, 4.0 * (printed - ours) / amplitude);
    assert!(matches!(reason, Reason::Unexplained { .. }), "{reason:?}");
    // Our excursion already as large as the printed one: the print implies no free libration.
    let reason = reason_at(ours, printed_excursion + 0.01, (printed - ours) / amplitude);
    assert!(matches!(reason, Reason::Unexplained { .. }), "{reason:?}");
}

#[test]
fn a_deleted_null_or_non_finite_must_value_fails_the_check() {
    let published = published();
    let (key, value, _) = a_must_value(&published);
    let base = rows_with_one_value(&published, &key, value, None);
    let fails_on_key = |rows: Vec<ComparisonRow>| {
        check(&judged(&published, &rows), &[], None, None)
            .failures
            .iter()
            .any(|f| f.key == key)
    };
    assert!(!fails_on_key(base.clone()), "the value itself passes");
    let deleted: Vec<ComparisonRow> = base
        .iter()
        .filter(|r| r.key.to_string() != key)
        .cloned()
        .collect();
    assert!(fails_on_key(deleted), "a deleted row passed");
    let mut null = base.clone();
    null.iter_mut().find(|r| r.key.to_string() == key).unwrap().value = None;
    assert!(fails_on_key(null), "a null value passed");
    let mut nan = base.clone();
    nan.iter_mut().find(|r| r.key.to_string() == key).unwrap().value = Some(f64::NAN);
    assert!(fails_on_key(nan), "a NaN passed");
    // An empty file fails on every must value.
    let empty = check(&judged(&published, &[]), &[], None, None);
    let reference = Reference::beside(&published).unwrap();
    let judged_values = published
        .iter()
        .filter(|p| reference.cell(p).tolerance.class != ToleranceClass::Info)
        .count();
    assert_eq!(empty.failures.len(), judged_values);
}

#[test]
fn the_golden_snapshot_names_a_moved_value() {
    use janus_epimetheus::comparison::golden::{diff, ResultsFile};
    let file = read_results_file(&crate_root().join("tests/golden/results.json")).unwrap();
    assert!(diff(&file, &file).is_empty());
    let mut moved = file.clone();
    let row = moved
        .results
        .iter_mut()
        .find(|r| r.value.is_some_and(|v| v != 0.0))
        .unwrap();
    let key = row.key.to_string();
    row.value = row.value.map(|v| v * (1.0 + 1e-6));
    let changes = diff(&file, &moved);
    assert_eq!(
        changes.iter().map(|c| c.key.to_string()).collect::<Vec<_>>(),
        vec![key.as_str()]
    );
    // Below the snapshot tolerance nothing moves.
    let mut nudged: ResultsFile = file.clone();
    let row = nudged
        .results
        .iter_mut()
        .find(|r| r.value.is_some_and(|v| v != 0.0))
        .unwrap();
    row.value = row.value.map(|v| v * (1.0 + 1e-12));
    assert!(diff(&file, &nudged).is_empty());
    // A value beyond the paper moves too.
    let mut beyond = file.clone();
    beyond.beyond_paper[0].value += 1.0;
    assert_eq!(diff(&file, &beyond).len(), 1);
}

fn report_binary() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_report"));
    command.current_dir(crate_root()).env("CI", "true");
    command
}

/// The first line of a run restricted to one section lists the stages that run computes (here
/// none: no stage regenerates the supplemental tables by itself), and no other.
#[test]
fn the_first_line_of_a_restricted_run_lists_only_its_stages() {
    let temp = tempfile::tempdir().unwrap();
    let output = report_binary()
        .args(["--no-pdf", "--only", "supplemental", "--out"])
        .arg(temp.path().join("out"))
        .arg("--cache")
        .arg(temp.path().join("cache"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    let first = stderr.lines().next().unwrap_or_default();
    let registry = Registry::paper();
    let plan = registry.plan(Some(Section::Supplemental));
    assert!(first.contains(&format!("ephemeris: {plan};")), "{first}");
    for id in StageId::ALL {
        assert!(!first.contains(id.summary()), "`{}` in {first}", id.summary());
    }
}

#[test]
fn binary_check_on_a_results_file_exits_1_with_the_diff_line() {
    let published = published();
    let (key, value, rel) = a_must_value(&published);
    let temp = tempfile::tempdir().unwrap();
    let file = temp.path().join("results.json");
    let write = |v: f64| {
        let comparison = Comparison {
            rows: rows_with_one_value(&published, &key, v, None),
            beyond_paper: vec![],
        };
        std::fs::write(&file, results_json("builtin", "test", &comparison).unwrap()).unwrap()
    };
    write(value * (1.0 + 2.0 * rel));
    let output = report_binary()
        .args(["--check", "--no-golden", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    let line = stdout
        .lines()
        .find(|l| l.starts_with(&key))
        .unwrap_or_else(|| panic!("no diff line for {key}:\n{stdout}"));
    assert!(
        line.contains(&format!("{:.8e}", value)),
        "published value absent from `{line}`"
    );
    write(value * (1.0 + 0.5 * rel));
    let output = report_binary()
        .args(["--check", "--no-golden", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    // Every other published value is missing from this file: the check fails on those, never on `key`.
    assert!(!stdout.lines().any(|l| l.starts_with(&key)), "{stdout}");
    // Against the golden snapshot, a copy of it with one value perturbed fails and names the key.
    let golden = read_results_file(&crate_root().join("tests/golden/results.json")).unwrap();
    let mut moved = golden.clone();
    let row = moved
        .results
        .iter_mut()
        .find(|r| r.value.is_some_and(|v| v != 0.0))
        .unwrap();
    row.value = row.value.map(|v| v * (1.0 + 1e-6));
    let moved_key = row.key.to_string();
    std::fs::write(&file, serde_json::to_string_pretty(&moved).unwrap()).unwrap();
    let output = report_binary()
        .args(["--check", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("differ from the golden snapshot") && stdout.contains(&moved_key),
        "{stdout}"
    );
    std::fs::write(&file, serde_json::to_string_pretty(&golden).unwrap()).unwrap();
    let output = report_binary()
        .args(["--check", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
}

#[test]
fn binary_full_run_with_check_succeeds_and_writes_the_report() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("out");
    let output = report_binary()
        .args([
            "--check",
            "--no-golden",
            "--no-cache",
            "--no-pdf",
            "--timings",
            "--only",
            "appendix",
            "--ephemeris",
            "horizons:/nonexistent/vectors.txt",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        stdout.contains("check passed") && stdout.contains("appendix-cassini-states"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(out.join("results.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["ephemeris"], "horizons:/nonexistent/vectors.txt");
    assert!(json["code_version"]
        .as_str()
        .unwrap()
        .starts_with(env!("CARGO_PKG_VERSION")));
    for field in [
        "key",
        "value",
        "unit",
        "published",
        "abs_dev",
        "rel_dev",
        "tolerance",
        "status",
        "reason",
    ] {
        assert!(
            json["results"][0].get(field).is_some(),
            "results rows lack `{field}`"
        );
    }
    for file in [
        "index.html",
        "paper.tex",
        "figures/fig_cs.svg",
        "figures/fig_cs.png",
        "tables/tab_freqlib.csv",
    ] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
}

/// The exit status and standard error of `report ARGS`.
fn status_and_stderr(args: &[&str]) -> (Option<i32>, String) {
    let output = report_binary().args(args).output().unwrap();
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn sweep_refuses_an_unknown_body_naming_the_valid_ones() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("sweep");
    let out = out.to_str().unwrap();
    let (code, stderr) = status_and_stderr(&["sweep", "--body", "Jupiter", "--samples", "4", "--out", out]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("invalid value 'Jupiter' for '--body <BODY>': unknown body `Jupiter`; expected Janus or Epimetheus"),
        "{stderr}"
    );
    assert!(!stderr.contains("Some("), "{stderr}");
    assert!(!Path::new(out).exists(), "a refused sweep wrote {out}");
}

#[test]
fn invert_refuses_an_unknown_body_naming_the_valid_ones() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("invert");
    let out = out.to_str().unwrap();
    let (code, stderr) = status_and_stderr(&["invert", "--body", "Jupiter", "--out", out]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("invalid value 'Jupiter' for '--body <BODY>': unknown body `Jupiter`; expected Janus or Epimetheus"),
        "{stderr}"
    );
    assert!(!stderr.contains("Some("), "{stderr}");
    assert!(!Path::new(out).exists(), "a refused inversion wrote {out}");
}

#[test]
fn sweep_refuses_zero_samples() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("sweep");
    let out = out.to_str().unwrap();
    let (code, stderr) = status_and_stderr(&["sweep", "--body", "Janus", "--samples", "0", "--out", out]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("invalid value '0' for '--samples <SAMPLES>'"),
        "{stderr}"
    );
    assert!(!Path::new(out).exists(), "a refused sweep wrote {out}");
}

#[test]
fn bad_params_file_exits_2_naming_the_file() {
    let temp = tempfile::tempdir().unwrap();
    let params = temp.path().join("broken-parameters.toml");
    let text = janus_epimetheus::params::DEFAULT_PARAMETERS_TOML
        .replace("c_over_mr2 = 0.470", "c_over_mr2 = -0.470");
    assert_ne!(text, janus_epimetheus::params::DEFAULT_PARAMETERS_TOML);
    std::fs::write(&params, text).unwrap();
    let out = temp.path().join("out");
    let output = report_binary()
        .args(["--no-cache", "--no-pdf", "--params"])
        .arg(&params)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("broken-parameters.toml") && stderr.contains("c_over_mr2"),
        "{stderr}"
    );
    assert!(!out.join("results.json").exists(), "a failed run wrote a report");
    let missing = temp.path().join("no-such-file.toml");
    let output = report_binary()
        .args(["--no-cache", "--no-pdf", "--params"])
        .arg(&missing)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("no-such-file.toml"));
}

/// The standard error of `report ARGS --out OUT`, which must exit with status 2.
fn stderr_of_a_failed_run(args: &[&str], out: &Path) -> String {
    let output = report_binary().args(args).arg("--out").arg(out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    stderr
}

#[test]
fn a_missing_horizons_folder_fails_the_stage_with_its_cause_chain_printed() {
    let temp = tempfile::tempdir().unwrap();
    let folder = temp.path().join("no-such-horizons-folder");
    let janus = folder.join("janus.txt");
    // In the library: the stage error keeps the HORIZONS error (naming the file) as a source.
    let mut opts = options(&temp.path().join("lib-out"), None);
    opts.ephemeris = EphemerisChoice::Horizons(folder.clone());
    let error = run(&opts, &Registry::paper()).unwrap_err();
    let mut sources = vec![];
    let mut cause = std::error::Error::source(&error);
    while let Some(e) = cause {
        sources.push(e.to_string());
        cause = e.source();
    }
    assert!(
        error.to_string().contains("stage `orbital-motion` failed"),
        "{error}"
    );
    assert!(
        sources.iter().any(|s| s.contains(&janus.display().to_string())),
        "{error}: {sources:?}"
    );
    // On the command line: `error: …` then one `caused by:` line per cause, the file named.
    let out = temp.path().join("out");
    let ephemeris = format!("horizons:{}", folder.display());
    let stderr = stderr_of_a_failed_run(&["--no-cache", "--no-pdf", "--ephemeris", &ephemeris], &out);
    let error_line = stderr
        .lines()
        .position(|l| l.starts_with("error: stage `orbital-motion` failed"));
    let file_line = stderr
        .lines()
        .position(|l| l.starts_with("  caused by: ") && l.contains(&janus.display().to_string()));
    assert!(
        matches!((error_line, file_line), (Some(e), Some(f)) if e < f),
        "{stderr}"
    );
    assert!(!out.join("results.json").exists(), "a failed run wrote a report");
}

#[test]
fn only_another_section_skips_uncached_stages_and_says_so() {
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("out");
    let mut opts = options(&out, Some(&temp.path().join("cache")));
    opts.only = Some(Section::Rotation);
    let outcome = run(&opts, &appendix_only()).unwrap();
    let stage = outcome
        .timings
        .iter()
        .find(|t| t.name == "appendix-cassini-states")
        .unwrap();
    assert_eq!(stage.outcome, Some(StageOutcome::Skipped));
    assert!(!out.join("figures/fig_cs.svg").exists());
    let lapla = outcome.rows.iter().find(|r| r.key.label == "tab:lapla").unwrap();
    assert!(
        lapla.reason.as_ref().unwrap().text().contains("--only rotation"),
        "{:?}",
        lapla.reason
    );
    // Once the appendix ran, `--only rotation` takes it from the cache.
    opts.only = None;
    run(&opts, &appendix_only()).unwrap();
    opts.only = Some(Section::Rotation);
    let outcome = run(&opts, &appendix_only()).unwrap();
    let stage = outcome
        .timings
        .iter()
        .find(|t| t.name == "appendix-cassini-states")
        .unwrap();
    assert_eq!(stage.outcome, Some(StageOutcome::FromCache));
    assert!(out.join("figures/fig_cs.svg").exists());
}

#[test]
fn paper_tex_compiles_when_latex_is_installed() {
    let has = |p: &str| {
        std::env::var_os("PATH").is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(p).is_file()))
    };
    if !has("pdflatex") && !has("latexmk") {
        println!("skipped: neither pdflatex nor latexmk is installed");
        return;
    }
    let temp = tempfile::tempdir().unwrap();
    let out = temp.path().join("out");
    let mut opts = options(&out, None);
    opts.build_pdf = true;
    let outcome = run(&opts, &appendix_only()).unwrap();
    assert!(
        matches!(
            outcome.pdf,
            janus_epimetheus::report::render::PdfOutcome::Built(_)
        ),
        "{:?}",
        outcome.pdf
    );
    let pdf = std::fs::read(out.join("paper.pdf")).unwrap();
    assert!(pdf.starts_with(b"%PDF"));
}

#[test]
fn a_quoted_value_is_counted_apart_from_the_missing_ones() {
    let published = published();
    let key = "tab:compobserv/Janus:gamma/ttb2009";
    let mut art = Artifact::new("tab:compobserv", "test", Section::Discussion);
    art.owe("tab:compobserv/", "owed for the test");
    art.quote(key, "an observation (test)");
    let rows = compare(&published, &[art]).unwrap();
    let row = rows.iter().find(|r| r.key.to_string() == key).unwrap();
    assert_eq!(
        (row.status, row.reason.as_ref().map(|r| r.text())),
        (Status::Quoted, Some("an observation (test)"))
    );
    assert!(row.value.is_none());
    let other = rows
        .iter()
        .find(|r| r.key.label == "tab:compobserv" && r.key.to_string() != key)
        .unwrap();
    assert_eq!(other.status, Status::Missing);
    // A quoted value is never a failure of --check.
    assert!(!check(&rows, &[], None, None)
        .failures
        .iter()
        .any(|f| f.key == key));
}

/// A results file's own explanation excuses nothing: a `must` value moved by 50 % with a written
/// cause that claims to cover 100 % fails when the file is re-judged alone (as with
/// `--no-golden`) and when the causes come from the committed golden snapshot.
#[test]
fn a_results_file_cannot_excuse_its_own_deviation() {
    let published = published();
    let golden = read_results_file(&crate_root().join("tests/golden/results.json")).unwrap();
    let target = golden
        .results
        .iter()
        .find(|r| {
            r.class == ToleranceClass::Must
                && r.status == Status::Reproduced
                && r.explanation.is_none()
                && r.value.is_some()
        })
        .expect("a reproduced must value without a cause");
    let mut rows = golden.results.clone();
    let moved = rows.iter_mut().find(|r| r.key == target.key).unwrap();
    moved.value = Some(1.5 * target.value.unwrap());
    moved.explanation = Some(Explanation {
        text: "a cause written into the file".into(),
        covers_rel: 1.0,
        other_reading_ratio: None,
        free_libration: None,
        propagated: None,
    });
    moved.reason = None;
    let reference = Reference::beside(&published).unwrap();
    let key = target.key.to_string();
    for trusted in [None, Some(&golden)] {
        let judged = rejudge(&reference, &rows, trusted);
        let row = judged.iter().find(|r| r.key.to_string() == key).unwrap();
        assert!(
            row.fails_check(),
            "{key} with trusted = {}: {:?}",
            trusted.is_some(),
            row.reason
        );
        let verdict = check(&judged, &[], None, None);
        assert!(verdict.failures.iter().any(|f| f.key == key));
    }
}

/// Every judged cell carries its provenance: the observed shape parameters are inputs, the
/// cells of the fitted orbital tables are calibrated only on the built-in ephemeris, and the
/// free periods printed again in tab:companafrek are repeats of tab:freqlib.
#[test]
fn provenance_separates_inputs_calibrated_cells_and_repeats() {
    use janus_epimetheus::comparison::Provenance;
    let published = published();
    let golden = read_results_file(&crate_root().join("tests/golden/results.json")).unwrap();
    for fitted in [true, false] {
        let reference = Reference::beside(&published)
            .unwrap()
            .with_fitted_ephemeris(fitted);
        let judged = rejudge(&reference, &golden.results, Some(&golden));
        let of = |key: &str| {
            &judged
                .iter()
                .find(|r| r.key.to_string() == key)
                .unwrap()
                .provenance
        };
        assert_eq!(of("tab:observ/Janus/a"), &Provenance::Input);
        assert_eq!(
            of("text:introduction/Janus_over_Epimetheus/mass_ratio"),
            &Provenance::Input
        );
        let calibrated = of("tab:zepim/0,0,1/amplitude");
        if fitted {
            assert_eq!(calibrated, &Provenance::Calibrated);
        } else {
            assert_eq!(calibrated, &Provenance::Independent);
        }
        assert_eq!(
            of("tab:companafrek/Janus:T_u/Numerical"),
            &Provenance::Repeat {
                of: "tab:freqlib/T_u/Janus".parse().unwrap()
            }
        );
        assert_eq!(of("tab:freqlib/T_u/Janus"), &Provenance::Independent);
        let counts = janus_epimetheus::comparison::Scoreboard::of(&judged);
        assert_eq!(
            counts.judged,
            counts.independent_judged + counts.calibrated_judged + counts.inputs + counts.repeats
        );
    }
}

/// A number our computation gives once (an original and its repeats) that the paper prints with
/// different values is flagged on the cells whose print differs, naming the other print; cells
/// whose prints agree within their rounding are not flagged, and no declaration lists the pairs.
#[test]
fn cells_printed_twice_with_different_values_are_found_from_the_repeats() {
    use janus_epimetheus::comparison::consistency::InconsistencyKind;
    use janus_epimetheus::comparison::Provenance;
    let published = published();
    let golden = read_results_file(&crate_root().join("tests/golden/results.json")).unwrap();
    let judged = rejudge(
        &Reference::beside(&published).unwrap(),
        &golden.results,
        Some(&golden),
    );
    let row = |key: &str| judged.iter().find(|r| r.key.to_string() == key).unwrap();
    let printed_twice = |key: &str| {
        row(key)
            .print_inconsistency
            .as_ref()
            .is_some_and(|p| p.kind == InconsistencyKind::PrintedTwice)
    };
    // γ of Epimetheus: −9.2 in tab:uncert, −9.9 among tab:compobserv's mean values; one number here.
    let mean = "tab:compobserv/Epimetheus:gamma/Mean values";
    assert_eq!(
        row(mean).provenance,
        Provenance::Repeat {
            of: "tab:uncert/gamma/Epimetheus".parse().unwrap()
        }
    );
    assert!(printed_twice(mean) && printed_twice("tab:uncert/gamma/Epimetheus"));
    assert!(row(mean)
        .print_inconsistency
        .as_ref()
        .unwrap()
        .text
        .contains("-9.2"));
    // The upper bars of γ and ψ of Epimetheus (4.3 and 4.4): one number here.
    assert!(
        printed_twice("tab:uncert/gamma/Epimetheus/plus") && printed_twice("tab:uncert/psi/Epimetheus/plus")
    );
    // Repeats printed alike are not flagged: T_u of Janus, in tab:freqlib and tab:companafrek.
    assert!(!printed_twice("tab:freqlib/T_u/Janus") && !printed_twice("tab:companafrek/Janus:T_u/Numerical"));
    // Every flag sits on a cell of a repeat group whose prints differ beyond their rounding.
    for r in judged.iter().filter(|r| printed_twice(&r.key.to_string())) {
        let group = |x: &ComparisonRow| match &x.provenance {
            Provenance::Repeat { of } => of.clone(),
            _ => x.key.clone(),
        };
        let others: Vec<&ComparisonRow> = judged
            .iter()
            .filter(|o| o.key != r.key && group(o) == group(r))
            .collect();
        assert!(
            others
                .iter()
                .any(|o| o.published != r.published || o.unit != r.unit),
            "{} flagged without a differing print in its group",
            r.key
        );
    }
}

/// A deviation without a cause passes the check only while the known deviations list it at its
/// present value; a listed value that moved fails, and so does a listing of a cell that no
/// longer deviates.
#[test]
fn known_deviations_are_strict_expected_failures() {
    use janus_epimetheus::comparison::{stale_known, KnownDeviations};
    let published = published();
    let (key, value, rel) = a_must_value(&published);
    let deviating = value * (1.0 + 3.0 * rel);
    let listing = |listed: f64| {
        KnownDeviations::parse(
            &format!("[[deviation]]\nkey = \"{key}\"\nvalue = {listed:e}\ntried = \"nothing that covers it was found\"\n"),
            Path::new("known.toml"),
        )
        .unwrap()
    };
    let rows = rows_with_one_value(&published, &key, deviating, None);
    let judge_with = |known: KnownDeviations, rows: &[ComparisonRow]| {
        let reference = Reference::beside(&published).unwrap().with_known(known);
        let judged = rejudge(&reference, rows, None);
        let stale = stale_known(&reference, &judged);
        check(&judged, &stale, None, None)
    };
    let unlisted = judge_with(KnownDeviations::default(), &rows);
    assert!(unlisted.failures.iter().any(|f| f.key == key));
    let listed = judge_with(listing(deviating), &rows);
    assert!(!listed.failures.iter().any(|f| f.key == key));
    assert!(listed.known_unexplained.iter().any(|f| f.key == key));
    assert!(listed.stale_known.is_empty());
    let moved = judge_with(listing(deviating * (1.0 + 1e-6)), &rows);
    assert!(
        moved.failures.iter().any(|f| f.key == key),
        "a listed value that moved passes"
    );
    let back_in_tolerance = rows_with_one_value(&published, &key, value, None);
    let stale = judge_with(listing(deviating), &back_in_tolerance);
    assert_eq!(stale.stale_known.len(), 1, "a stale listing passes");
    assert_eq!(stale.exit_code(), 1);
}

/// The amplitude floor is a fraction of the table's leading amplitude in the cell's own unit:
/// tab:longijan prints its amplitudes in degrees and arcminutes in one column, and its leading
/// line (1.03°) sets the floor of both kinds of cell.
#[test]
fn the_amplitude_floor_converts_the_leading_line_to_the_cell_unit() {
    use janus_epimetheus::units::{convert, Unit};
    let published = published();
    let reference = Reference::beside(&published).unwrap();
    let table = published.table("tab:longijan").unwrap();
    let amplitudes: Vec<_> = table.values.iter().filter(|v| v.column == "amplitude").collect();
    let leading_deg = amplitudes
        .iter()
        .filter_map(|v| convert(v.value, v.unit, Unit::Deg))
        .map(f64::abs)
        .fold(0.0, f64::max);
    assert!((leading_deg - 1.03).abs() < 1e-12, "{leading_deg}");
    let units: std::collections::BTreeSet<String> = amplitudes.iter().map(|v| v.unit.to_string()).collect();
    assert!(units.len() > 1, "the column mixes units: {units:?}");
    for v in amplitudes {
        let floor = reference.cell(v).tolerance.abs.unwrap();
        let expected = 0.01 * convert(leading_deg, Unit::Deg, v.unit).unwrap();
        assert!(
            (floor - expected).abs() <= 1e-12 * expected,
            "{}: {floor} vs {expected}",
            v.key
        );
    }
}

/// A term's phase tolerance adds Σ |k_i| reach_i, each mode's reach measured in the run as the
/// distance of our `tab:propmod` phase from its print, never read from a file: the same line is
/// reproduced or deviates as our mode phases move, and its tolerance gives the measured figures.
/// A `tab:propmod` cell is within its own reach only while it is calibrated (built-in, fitted
/// ephemeris); with an external ephemeris it is judged without it.
#[test]
fn the_phase_tolerances_add_the_reach_measured_in_the_run() {
    use janus_epimetheus::comparison::compare_with;
    use janus_epimetheus::units::Unit;
    let published = published();
    let printed = |key: &str| published.get(&key.parse().unwrap()).unwrap().value;
    // λ − 2φ − ϖ_J of Janus, judged by `term-phases` (1° plus the reach).
    let line = "tab:longijan/1,-2,-1/phase";
    let varpi = "tab:propmod/varpi_J/phase";
    let run = |offsets: [f64; 3], line_offset: f64, fitted: bool| -> Vec<ComparisonRow> {
        let mut art = Artifact::new("tab:test", "phases", Section::Appendix);
        for (mode, offset) in ["lambda", "phi", "varpi_J"].into_iter().zip(offsets) {
            let key = format!("tab:propmod/{mode}/phase");
            art.push(RegeneratedValue::new(
                key.clone(),
                printed(&key) + offset,
                Unit::Deg,
            ));
        }
        art.push(RegeneratedValue::new(
            line,
            printed(line) + line_offset,
            Unit::Deg,
        ));
        let reference = Reference::beside(&published)
            .unwrap()
            .with_fitted_ephemeris(fitted);
        compare_with(&reference, &[art]).unwrap().rows
    };
    let row =
        |rows: &[ComparisonRow], key: &str| rows.iter().find(|r| r.key.to_string() == key).unwrap().clone();
    // Reach λ 0.05°, φ 0.02°, ϖ_J 1.5°: 1 + 0.05 + 2 × 0.02 + 1.5 = 2.59°.
    let offsets = [0.05, -0.02, 1.5];
    let inside = run(offsets, -2.58, true);
    let judged = row(&inside, line);
    assert_eq!(judged.status, Status::Reproduced, "{}", judged.tolerance);
    assert!(
        judged.tolerance.contains("abs 2.59 deg") && judged.tolerance.contains("measured in this run"),
        "{}",
        judged.tolerance
    );
    assert_eq!(row(&run(offsets, -2.60, true), line).status, Status::Deviates);
    // A smaller measured reach of ϖ_J narrows the tolerance by the same amount.
    assert_eq!(
        row(&run([0.05, -0.02, 0.5], -2.58, true), line).status,
        Status::Deviates
    );
    assert_eq!(
        row(&run([0.05, -0.02, 0.5], -1.58, true), line).status,
        Status::Reproduced
    );
    // The calibrated mode cell is within its own residual; an independent one is not.
    assert_eq!(row(&inside, varpi).status, Status::Reproduced);
    assert!(
        row(&inside, varpi).tolerance.contains("own residual"),
        "{}",
        row(&inside, varpi).tolerance
    );
    let external = run(offsets, -2.58, false);
    let independent = row(&external, varpi);
    assert_eq!(independent.status, Status::Deviates);
    assert!(
        independent
            .tolerance
            .contains("not judged against its own residual"),
        "{}",
        independent.tolerance
    );
    assert_eq!(row(&external, line).status, Status::Reproduced);
    // The slow mode ω is not regenerated: no reach, said in the tolerance of its missing cell.
    let omega = row(&inside, "tab:propmod/omega/phase");
    assert_eq!(omega.status, Status::Missing);
    assert!(
        omega.tolerance.contains("no reach for omega"),
        "{}",
        omega.tolerance
    );
    // Re-judging the rows measures the reach again from their values.
    let rejudged = rejudge(&Reference::beside(&published).unwrap(), &inside, None);
    assert_eq!(row(&rejudged, line).tolerance, judged.tolerance);
    assert_eq!(row(&rejudged, line).status, Status::Reproduced);
}
