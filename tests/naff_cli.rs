//! The `naff` command and its CSV reader on bad or extreme input: numbers
//! far from order 1 are analysed after normalisation, options out of range are refused
//! naming the option, file errors name file, line and column, and bad input exits with 2.
//!
//! The binary is `CARGO_BIN_EXE_naff`, or the path in `NAFF_CLI_BINARY` when set (to run
//! the same checks against another build).

use janus_epimetheus::naff::input::{parse_csv_signal, SignalColumns, SignalFileError};
use janus_epimetheus::naff::NaffOptions;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The line of the test signals (rad per time unit, before any time scaling).
const OMEGA: f64 = 0.7;
const PHASE: f64 = 0.3;
const SAMPLES: usize = 400;
const STEP: f64 = 0.1;

/// CSV text `t,x,y` of A e^{i(ω t + φ)} sampled at j·STEP·time_scale, with t in units where
/// the frequency is ω / time_scale.
fn line_csv(amplitude: f64, time_scale: f64) -> String {
    let mut s = String::from("t,x,y\n");
    for j in 0..SAMPLES {
        let t = j as f64 * STEP;
        let (sin, cos) = (OMEGA * t + PHASE).sin_cos();
        s += &format!(
            "{:e},{:e},{:e}\n",
            t * time_scale,
            amplitude * cos,
            amplitude * sin
        );
    }
    s
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn binary() -> PathBuf {
    std::env::var_os("NAFF_CLI_BINARY")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_naff")))
}

fn naff(args: &[&str]) -> Run {
    let out = Command::new(binary())
        .args(args)
        .output()
        .expect("the naff binary runs");
    Run {
        code: out.status.code().expect("naff exits normally"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// (frequency, amplitude, phase_deg) of the JSON output; panics unless every field is a number.
fn json_terms(run: &Run) -> Vec<(f64, f64, f64)> {
    assert_eq!(run.code, 0, "stderr: {}", run.stderr);
    let rows: Vec<serde_json::Value> = serde_json::from_str(&run.stdout).expect("JSON output");
    rows.iter()
        .map(|r| {
            let f = |k: &str| {
                r[k].as_f64()
                    .unwrap_or_else(|| panic!("field {k} is not a number in {r}"))
            };
            (f("frequency"), f("amplitude"), f("phase_deg"))
        })
        .collect()
}

fn assert_refused(run: &Run, needles: &[&str]) {
    assert_eq!(
        run.code, 2,
        "expected exit 2; stdout: {} stderr: {}",
        run.stdout, run.stderr
    );
    for n in needles {
        assert!(run.stderr.contains(n), "stderr lacks `{n}`: {}", run.stderr);
    }
}

/// Relative tolerance of the recovered frequency and amplitude of an isolated line; the
/// normalised analysis reaches round-off (≈1e-15), as for an order-1 signal.
const TOLERANCE: f64 = 1e-10;

fn assert_line(terms: &[(f64, f64, f64)], frequency: f64, amplitude: f64) {
    assert!(!terms.is_empty(), "no term found");
    let (w, a, phase) = terms[0];
    assert!(
        (w - frequency).abs() <= TOLERANCE * frequency,
        "frequency {w:e}, expected {frequency:e}"
    );
    assert!(
        (a - amplitude).abs() <= TOLERANCE * amplitude,
        "amplitude {a:e}, expected {amplitude:e}"
    );
    assert!((phase - PHASE.to_degrees()).abs() <= 1e-6, "phase {phase} deg");
}

#[test]
fn huge_and_tiny_amplitudes_are_analysed_like_order_one() {
    let dir = tempfile::tempdir().unwrap();
    for amplitude in [1.0, 1e160, 1e200, 1e300, 1e-200, 1e-300] {
        let file = write(dir.path(), "s.csv", &line_csv(amplitude, 1.0));
        for columns in [&["--re", "x"][..], &["--re", "x", "--im", "y"][..]] {
            let mut args = vec![file.as_str(), "--time", "t", "--terms", "2", "--json"];
            args.extend_from_slice(columns);
            let terms = json_terms(&naff(&args));
            assert_line(&terms, OMEGA, amplitude);
        }
    }
}

#[test]
fn huge_and_tiny_time_axes_are_analysed_with_frequencies_scaled_back() {
    let dir = tempfile::tempdir().unwrap();
    for scale in [1e200, 1e-200, 1e300] {
        let file = write(dir.path(), "s.csv", &line_csv(1.0, scale));
        let terms = json_terms(&naff(&[
            &file, "--time", "t", "--re", "x", "--im", "y", "--terms", "2", "--json",
        ]));
        assert_line(&terms, OMEGA / scale, 1.0);
        // The table shows the scaled frequency's digits, not 0.000000000000.
        let table = naff(&[&file, "--time", "t", "--re", "x", "--im", "y", "--terms", "2"]);
        assert_eq!(table.code, 0);
        assert!(
            table.stdout.contains(&format!("{:.12e}", OMEGA / scale)),
            "{}",
            table.stdout
        );
        assert!(!table.stdout.contains("NaN"), "{}", table.stdout);
    }
}

#[test]
fn unrepresentable_results_are_refused_not_infinite() {
    // ±f64::MAX alternating: the first term's cos and sin coefficients are finite (≈ MAX and
    // ≈ 9e302), but its modulus hypot(re, im) exceeds MAX. It used to be printed as `null`.
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("t,x\n");
    for j in 0..64 {
        text += &format!("{j},{:e}\n", if j % 2 == 0 { f64::MAX } else { -f64::MAX });
    }
    let file = write(dir.path(), "max.csv", &text);
    let run = naff(&[&file, "--time", "t", "--re", "x", "--json"]);
    assert_refused(&run, &["max.csv: the amplitude of a term is not representable"]);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
}

#[test]
fn non_finite_epochs_are_refused_naming_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.csv", &line_csv(1.0, 1.0));
    for epoch in ["nan", "inf", "-inf", "NaN"] {
        assert_refused(
            &naff(&[&file, "--time", "t", "--re", "x", "--epoch", epoch]),
            &["--epoch", "finite"],
        );
    }
    // Further than 100 span lengths (the span is 39.9) from the centre.
    for epoch in ["1e6", "-4100", "1e300"] {
        assert_refused(
            &naff(&[&file, "--time", "t", "--re", "x", "--epoch", epoch]),
            &["--epoch", "100 span lengths"],
        );
    }
    // Times far from 0 (a Julian-date axis): the default epoch 0 is refused with a hint.
    let jd: String = std::iter::once("t,x\n".to_string())
        .chain((0..SAMPLES).map(|j| {
            format!(
                "{},{:e}\n",
                2451545.0 + j as f64 * 0.125,
                (OMEGA * j as f64 * 0.125).cos()
            )
        }))
        .collect();
    let far = write(dir.path(), "jd.csv", &jd);
    assert_refused(
        &naff(&[&far, "--time", "t", "--re", "x"]),
        &["--epoch", "the default epoch; give one with --epoch"],
    );
    let terms = json_terms(&naff(&[
        &file, "--time", "t", "--re", "x", "--terms", "1", "--json", "--epoch", "3000",
    ]));
    assert!((terms[0].0 - OMEGA).abs() < 1e-12);
}

#[test]
fn window_orders_beyond_the_bound_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.csv", &line_csv(1.0, 1.0));
    for window in ["0", "21", "1000", "5000", "4294967295", "-1", "two"] {
        assert_refused(
            &naff(&[&file, "--time", "t", "--re", "x", "--window", window]),
            &["--window"],
        );
    }
    assert_refused(
        &naff(&[&file, "--time", "t", "--re", "x", "--window", "1000"]),
        &["between 1 and 20"],
    );
    for window in ["1", "2", "20"] {
        let terms = json_terms(&naff(&[
            &file, "--time", "t", "--re", "x", "--im", "y", "--terms", "1", "--json", "--window", window,
        ]));
        assert_line(&terms, OMEGA, 1.0);
    }
}

#[test]
fn term_counts_beyond_the_bound_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.csv", &line_csv(1.0, 1.0));
    for terms in ["0", "1001", "-3", "99999999999999999999"] {
        assert_refused(
            &naff(&[&file, "--time", "t", "--re", "x", "--terms", terms]),
            &["--terms"],
        );
    }
    assert_eq!(
        naff(&[&file, "--time", "t", "--re", "x", "--terms", "1000"]).code,
        0
    );
}

#[test]
fn negative_option_values_are_accepted_with_or_without_equals() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "s.csv", &line_csv(1.0, 1.0));
    let spaced = json_terms(&naff(&[
        &file, "--time", "t", "--re", "x", "--terms", "1", "--json", "--epoch", "-1",
    ]));
    let joined = json_terms(&naff(&[
        &file,
        "--time",
        "t",
        "--re",
        "x",
        "--terms",
        "1",
        "--json",
        "--epoch=-1",
    ]));
    assert_eq!(spaced, joined);
    // Phase at t = −1 is φ − ω.
    assert!(
        (spaced[0].2 - (PHASE - OMEGA).to_degrees()).abs() < 1e-6,
        "{spaced:?}"
    );
}

#[test]
fn a_missing_row_is_reported_at_the_gap() {
    let dir = tempfile::tempdir().unwrap();
    let text = line_csv(1.0, 1.0);
    let mut lines: Vec<&str> = text.lines().collect();
    // File line 202 holds sample 200; delete it: the sample after the gap is now at line 202.
    lines.remove(201);
    let text = lines.join("\n") + "\n";
    let file = write(dir.path(), "gap.csv", &text);
    let run = naff(&[&file, "--time", "t", "--re", "x"]);
    assert_refused(
        &run,
        &["gap.csv:202: column `t`: irregular time step", "expected 0.1"],
    );

    let columns = SignalColumns {
        time: "t".into(),
        real: "x".into(),
        imaginary: None,
    };
    match parse_csv_signal(&text, Path::new("gap.csv"), &columns, 1.0) {
        Err(SignalFileError::IrregularStep {
            line,
            column,
            expected,
            found,
            ..
        }) => {
            assert_eq!((line, column.as_str()), (202, "t"));
            assert!(
                (expected - STEP).abs() < 1e-12 && (found - 2.0 * STEP).abs() < 1e-12,
                "{expected} {found}"
            );
        }
        other => panic!("expected an irregular step at line 202, got {other:?}"),
    }
    // A repeated time is reported where it repeats.
    let mut lines: Vec<&str> = text.lines().collect();
    let copy = lines[50];
    lines.insert(51, copy);
    let text = lines.join("\n");
    match parse_csv_signal(&text, Path::new("dup.csv"), &columns, 1.0) {
        Err(SignalFileError::NotIncreasing { line: 52, .. }) => {}
        other => panic!("expected a non-increasing time at line 52, got {other:?}"),
    }
}

#[test]
fn a_byte_order_mark_and_crlf_line_ends_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let plain = line_csv(1.0, 1.0);
    let marked = format!("\u{feff}{}", plain.replace('\n', "\r\n"));
    let a = write(dir.path(), "plain.csv", &plain);
    let b = write(dir.path(), "bom.csv", &marked);
    let args = |f: &str| {
        naff(&[
            f, "--time", "t", "--re", "x", "--im", "y", "--terms", "2", "--json",
        ])
        .stdout
    };
    assert_eq!(args(&a), args(&b));
    assert_line(
        &json_terms(&naff(&[
            &b, "--time", "t", "--re", "x", "--im", "y", "--terms", "2", "--json",
        ])),
        OMEGA,
        1.0,
    );
}

#[test]
fn file_errors_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let text = line_csv(1.0, 1.0).replacen("\n1e-1,", "\n1e-1x,", 1);
    let file = write(dir.path(), "cell.csv", &text);
    assert_refused(
        &naff(&[&file, "--time", "t", "--re", "x"]),
        &["cell.csv:3: column `t`: `1e-1x` is not a number"],
    );
    let text = line_csv(1.0, 1.0).replacen("\n2e-1,", "\n2e-1,inf,", 1);
    let file = write(dir.path(), "fields.csv", &text);
    assert_refused(
        &naff(&[&file, "--time", "t", "--re", "x"]),
        &["fields.csv:4: expected 3 fields, found 4"],
    );
    let mut lines: Vec<String> = line_csv(1.0, 1.0).lines().map(String::from).collect();
    lines[3] = "2e-1,1e999,0".into();
    let file = write(dir.path(), "inf.csv", &lines.join("\n"));
    assert_refused(
        &naff(&[&file, "--time", "t", "--re", "x"]),
        &["inf.csv:4: column `x`: value is not finite (1e999)"],
    );
}

#[test]
fn a_time_scale_that_overflows_is_refused_at_its_line() {
    let columns = SignalColumns {
        time: "t".into(),
        real: "x".into(),
        imaginary: None,
    };
    let text = line_csv(1.0, 1e300);
    match parse_csv_signal(&text, Path::new("s.csv"), &columns, 1e10) {
        Err(SignalFileError::NotFinite { line, column, .. }) => assert_eq!((line, column.as_str()), (3, "t")),
        other => panic!("expected a non-finite scaled time, got {other:?}"),
    }
    assert!(matches!(
        parse_csv_signal(&text, Path::new("s.csv"), &columns, f64::NAN),
        Err(SignalFileError::Whole { .. })
    ));
    // Scaled within range, the analysis sees frequencies in the scaled unit.
    let signal = parse_csv_signal(&line_csv(1.0, 1.0), Path::new("s.csv"), &columns, 1e-250).unwrap();
    let spectrum = signal
        .analyse(&NaffOptions {
            max_terms: 1,
            ..Default::default()
        })
        .unwrap();
    assert!((spectrum.terms[0].frequency - OMEGA * 1e250).abs() <= TOLERANCE * OMEGA * 1e250);
}

#[test]
fn help_shows_an_example() {
    let run = naff(&["--help"]);
    assert_eq!(run.code, 0);
    let example = run
        .stdout
        .split("Example:")
        .nth(1)
        .unwrap_or_else(|| panic!("no example in {}", run.stdout));
    assert!(
        example.trim_start().starts_with("naff ") && example.contains("--epoch -"),
        "{example}"
    );
}
