//! Property-based fuzzing of the `naff` CSV reader and the normalised analysis behind it:
//! mutated CSV texts — random bytes, truncated lines, extra or missing
//! fields, NaN, infinities, huge, tiny and subnormal numbers, a byte-order mark, CRLF line
//! ends, deleted, repeated and swapped rows — are fed to `parse_csv_signal`, and the texts
//! that parse to the analysis with one to three terms. Neither may panic, and every value
//! of an `Ok` result must be finite.
//!
//! The case count is fixed (no time limits in the assertions); it is chosen so that the
//! target runs in well under a minute in release mode.

use janus_epimetheus::naff::input::{parse_csv_signal, SampleValues, SignalColumns};
use janus_epimetheus::naff::{NaffOptions, StopReason};
use proptest::prelude::*;
use std::path::Path;

/// Cases of the main property.
const CASES: u32 = 30000;
/// Cases of the random-text property (cheaper: few texts parse).
const RANDOM_CASES: u32 = 5000;

/// A well-formed signal file: header `t,x,y` and `n` rows of a two-line signal with the
/// given decimal exponents of amplitude and time step.
fn base_text(n: usize, amplitude_exp: i32, step_exp: i32, offset: f64) -> String {
    let amplitude = 10f64.powi(amplitude_exp);
    let step = 10f64.powi(step_exp);
    let mut s = String::from("t,x,y\n");
    for j in 0..n {
        let u = j as f64;
        let x = amplitude * ((0.7 * u).cos() + 0.2 * (2.1 * u + 0.5).cos());
        let y = amplitude * (0.7 * u).sin();
        s += &format!("{},{:e},{:e}\n", offset * step + u * step, x, y);
    }
    s
}

/// Replacement cells: numbers the reader must refuse or carry without overflow.
const ODD_CELLS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "1e309",
    "-1e309",
    "1e308",
    "-1.7976931348623157e308",
    "1e-320",
    "5e-324",
    "-0",
    "0",
    "1e200",
    "1e-200",
    "",
    " ",
    "x",
    "1,2",
    "\u{feff}1",
    "0x10",
    "1_0",
    "١",
    "+1",
    ".",
    "-",
    "e5",
    "1e",
    "\"1\"",
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Insert bytes at a fraction of the text's length.
    InsertBytes(f64, Vec<u8>),
    /// Truncate the text at a fraction of its length.
    Truncate(f64),
    /// Replace a cell (row fraction, column) with an odd cell.
    ReplaceCell(f64, usize, usize),
    /// Append an extra field to a row.
    ExtraField(f64),
    /// Drop the last field of a row.
    MissingField(f64),
    /// Delete a row.
    DeleteRow(f64),
    /// Repeat a row.
    RepeatRow(f64),
    /// Swap a row with the next.
    SwapRows(f64),
    /// Prefix a byte-order mark.
    Bom,
    /// CRLF line ends.
    Crlf,
    /// A comment or a blank line inserted.
    CommentLine(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let frac = 0.0..1.0f64;
    prop_oneof![
        (frac.clone(), proptest::collection::vec(any::<u8>(), 1..6))
            .prop_map(|(f, b)| Mutation::InsertBytes(f, b)),
        frac.clone().prop_map(Mutation::Truncate),
        (frac.clone(), 0..4usize, 0..ODD_CELLS.len()).prop_map(|(f, c, k)| Mutation::ReplaceCell(f, c, k)),
        frac.clone().prop_map(Mutation::ExtraField),
        frac.clone().prop_map(Mutation::MissingField),
        frac.clone().prop_map(Mutation::DeleteRow),
        frac.clone().prop_map(Mutation::RepeatRow),
        frac.clone().prop_map(Mutation::SwapRows),
        Just(Mutation::Bom),
        Just(Mutation::Crlf),
        frac.prop_map(Mutation::CommentLine),
    ]
}

fn at(fraction: f64, len: usize) -> usize {
    ((fraction * len as f64) as usize).min(len.saturating_sub(1))
}

fn apply(text: String, m: &Mutation) -> String {
    let mut rows: Vec<String> = text.split('\n').map(String::from).collect();
    let row = |f: f64, rows: &Vec<String>| at(f, rows.len());
    match m {
        Mutation::InsertBytes(f, bytes) => {
            let mut b = text.into_bytes();
            let i = at(*f, b.len() + 1);
            b.splice(i..i, bytes.iter().copied());
            return String::from_utf8_lossy(&b).into_owned();
        }
        Mutation::Truncate(f) => {
            let mut b = text.into_bytes();
            b.truncate(at(*f, b.len() + 1));
            return String::from_utf8_lossy(&b).into_owned();
        }
        Mutation::ReplaceCell(f, c, k) => {
            let i = row(*f, &rows);
            let mut cells: Vec<String> = rows[i].split(',').map(String::from).collect();
            if *c < cells.len() {
                cells[*c] = ODD_CELLS[*k].into();
            } else {
                cells.push(ODD_CELLS[*k].into());
            }
            rows[i] = cells.join(",");
        }
        Mutation::ExtraField(f) => {
            let i = row(*f, &rows);
            rows[i] += ",1";
        }
        Mutation::MissingField(f) => {
            let i = row(*f, &rows);
            if let Some(p) = rows[i].rfind(',') {
                rows[i].truncate(p);
            }
        }
        Mutation::DeleteRow(f) => {
            let i = row(*f, &rows);
            rows.remove(i);
        }
        Mutation::RepeatRow(f) => {
            let i = row(*f, &rows);
            let r = rows[i].clone();
            rows.insert(i, r);
        }
        Mutation::SwapRows(f) => {
            let i = row(*f, &rows);
            if i + 1 < rows.len() {
                rows.swap(i, i + 1);
            }
        }
        Mutation::Bom => return format!("\u{feff}{text}"),
        Mutation::Crlf => return text.replace('\n', "\r\n"),
        Mutation::CommentLine(f) => {
            let i = row(*f, &rows);
            rows.insert(
                i,
                if i % 2 == 0 {
                    "# comment".into()
                } else {
                    "   ".into()
                },
            );
        }
    }
    rows.join("\n")
}

/// Parses `text` and, when it parses, analyses it; panics on any non-finite value of an Ok result.
fn check(text: &str, complex: bool, terms: usize, window: u32) {
    let columns = SignalColumns {
        time: "t".into(),
        real: "x".into(),
        imaginary: complex.then(|| "y".into()),
    };
    let Ok(signal) = parse_csv_signal(text, Path::new("fuzz.csv"), &columns, 1.0) else {
        return;
    };
    assert!(signal.times().iter().all(|t| t.is_finite()));
    match signal.values() {
        SampleValues::Real(v) => assert!(v.iter().all(|x| x.is_finite())),
        SampleValues::Complex(v) => assert!(v.iter().all(|z| z.re.is_finite() && z.im.is_finite())),
    }
    let (start, step) = signal.grid();
    assert!(start.is_finite() && step.is_finite() && step > 0.0);
    assert_eq!(signal.lines().len(), signal.len());
    let options = NaffOptions {
        max_terms: terms,
        window_order: window,
        ..Default::default()
    };
    let Ok(s) = signal.analyse(&options) else { return };
    for t in &s.terms {
        assert!(
            t.frequency.is_finite()
                && t.amplitude.re.is_finite()
                && t.amplitude.im.is_finite()
                && t.modulus().is_finite(),
            "{t:?}"
        );
    }
    assert!(s.resolution.is_finite() && s.resolution > 0.0 && s.span.0.is_finite() && s.span.1.is_finite());
    assert!(s.relative_residual.is_finite(), "{}", s.relative_residual);
    match s.stop {
        StopReason::AmplitudeFloor { frequency, modulus } => {
            assert!(frequency.is_finite() && modulus.is_finite())
        }
        StopReason::CloseFrequencies {
            candidate,
            existing,
            separation_resolutions,
        } => {
            assert!(candidate.is_finite() && existing.is_finite() && separation_resolutions.is_finite())
        }
        _ => {}
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_csv_never_panics_and_ok_results_are_finite(
        n in 10usize..300,
        amplitude_exp in -310i32..309,
        step_exp in -300i32..300,
        offset in prop_oneof![Just(0.0), -1e3..1e3f64, Just(1e15)],
        mutations in proptest::collection::vec(mutation(), 0..4),
        complex in any::<bool>(),
        terms in 1usize..4,
        window in 1u32..4,
    ) {
        let mut text = base_text(n, amplitude_exp, step_exp, offset);
        for m in &mutations {
            text = apply(text, m);
        }
        check(&text, complex, terms, window);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: RANDOM_CASES, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn random_text_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400), complex in any::<bool>()) {
        let text = String::from_utf8_lossy(&bytes);
        check(&format!("t,x,y\n{text}"), complex, 2, 1);
        check(&text, complex, 2, 1);
    }
}
