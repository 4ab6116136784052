//! Property tests of the input readers: mutated HORIZONS vector tables and mutated
//! parameter files must never panic, and whatever they accept must be finite and pass the
//! readers' own checks ([`check_states`], [`check_uniform_grid`], [`Parameters::validate`]).
//!
//! The HORIZONS seed is a small valid table made here from a Keplerian orbit about Saturn
//! sampled every hour (both layouts); the parameter seed is the shipped `data/parameters.toml`.
//! Mutations act on bytes, characters, lines, fields and numbers. Case counts are set so that
//! each property runs in well under 60 s in release (see `CASES_*`).

use std::path::Path;

use janus_epimetheus::ephemeris_io::horizons::{parse_horizons_vectors, HorizonsTable};
use janus_epimetheus::ephemeris_io::{check_states, check_uniform_grid, SATURN_GM_FOR_CHECKS_KM3_S2};
use janus_epimetheus::params::{Parameters, DEFAULT_PARAMETERS_TOML};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Cases of the HORIZONS property per layout (50,000 took 12–15 s each in release, one thread, on a shared 2-core machine).
const CASES_HORIZONS: u32 = 30_000;
/// Cases of the parameter-file property (100,000 took 20 s in release, one thread, on a shared 2-core machine).
const CASES_PARAMS: u32 = 50_000;

const J2000_JD: f64 = 2_451_545.0;

/// State (km, km/s) at `t_days` of an orbit of semi-major axis 151,460 km, e = 0.0068,
/// inclined 0.3 rad, about Saturn (GM of the readers' checks).
fn kepler_state(t_days: f64) -> ([f64; 3], [f64; 3]) {
    let (a, e, inc, node, peri) = (151_460.0_f64, 0.0068_f64, 0.3_f64, 0.7_f64, 2.1_f64);
    let n = (SATURN_GM_FOR_CHECKS_KM3_S2 / a.powi(3)).sqrt();
    let m = 0.4 + n * t_days * 86_400.0;
    let mut ea = m;
    for _ in 0..30 {
        ea -= (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
    }
    let b = a * (1.0 - e * e).sqrt();
    let edot = n / (1.0 - e * ea.cos());
    let p = [a * (ea.cos() - e), b * ea.sin()];
    let v = [-a * ea.sin() * edot, b * ea.cos() * edot];
    let rotate = |q: [f64; 2]| {
        let (so, co) = peri.sin_cos();
        let (sn, cn) = node.sin_cos();
        let (si, ci) = inc.sin_cos();
        let (x1, y1) = (co * q[0] - so * q[1], so * q[0] + co * q[1]);
        [cn * x1 - sn * ci * y1, sn * x1 + cn * ci * y1, si * y1]
    };
    (rotate(p), rotate(v))
}

/// A HORIZONS vector table of `epochs` hourly states from J2000, CSV or plain layout.
fn seed_table(csv: bool, epochs: usize) -> String {
    let mut out = String::new();
    out.push_str("*******************************************************************************\n");
    out.push_str("Target body name: Janus (610)                     {source: synthetic}\n");
    out.push_str("Center body name: Saturn (699)                    {source: synthetic}\n");
    out.push_str("Center-site name: BODY CENTER\n");
    out.push_str("Output units    : KM-S\n");
    out.push_str("Reference frame : ICRF\n");
    out.push_str("*******************************************************************************\n");
    if csv {
        out.push_str("JDTDB, Calendar Date (TDB), X, Y, Z, VX, VY, VZ,\n");
    } else {
        out.push_str("JDTDB\n   X     Y     Z\n   VX    VY    VZ\n");
    }
    out.push_str("$$SOE\n");
    for i in 0..epochs {
        let t = i as f64 / 24.0;
        let (r, v) = kepler_state(t);
        let jd = format!("{:.9}", J2000_JD + t);
        if csv {
            out.push_str(&format!(
                "{jd}, A.D. 2000-Jan-01 12:00:00.0000, {:.15E}, {:.15E}, {:.15E}, {:.15E}, {:.15E}, {:.15E},\n",
                r[0], r[1], r[2], v[0], v[1], v[2]
            ));
        } else {
            out.push_str(&format!("{jd} = A.D. 2000-Jan-01 12:00:00.0000 TDB \n"));
            out.push_str(&format!(" X ={:.15E} Y ={:.15E} Z ={:.15E}\n", r[0], r[1], r[2]));
            out.push_str(&format!(" VX={:.15E} VY={:.15E} VZ={:.15E}\n", v[0], v[1], v[2]));
        }
    }
    out.push_str("$$EOE\n");
    out
}

/// One edit of a text. Indices are reduced modulo the size of what they index.
#[derive(Debug, Clone)]
enum Mutation {
    SetByte {
        at: usize,
        byte: u8,
    },
    DeleteByte {
        at: usize,
    },
    InsertText {
        at: usize,
        text: &'static str,
    },
    DeleteLine {
        line: usize,
    },
    DuplicateLine {
        line: usize,
    },
    SwapLines {
        a: usize,
        b: usize,
    },
    SetNumber {
        nth: usize,
        value: f64,
    },
    ScaleNumber {
        nth: usize,
        factor: f64,
    },
    /// Duplicates the block that starts at the `nth` line beginning with `[` up to the next such
    /// line (a TOML table; in a HORIZONS table a no-op unless a line starts with `[`).
    DuplicateBlock {
        nth: usize,
    },
}

fn number_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(1e10),
        Just(f64::NAN),
        Just(f64::INFINITY),
        -1e6..1e6_f64,
        any::<f64>(),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::SetByte { at, byte }),
        any::<usize>().prop_map(|at| Mutation::DeleteByte { at }),
        (
            any::<usize>(),
            prop::sample::select(vec![
                ",",
                "=",
                " ",
                "\n",
                "$$EOE\n",
                "-",
                ".",
                "E+99",
                "[janus]\n"
            ])
        )
            .prop_map(|(at, text)| Mutation::InsertText { at, text }),
        any::<usize>().prop_map(|line| Mutation::DeleteLine { line }),
        any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        (any::<usize>(), number_value()).prop_map(|(nth, value)| Mutation::SetNumber { nth, value }),
        (
            any::<usize>(),
            prop::sample::select(vec![-1.0, 0.5, 0.99, 1.01, 1.06, 2.0, 10.0, 1e3])
        )
            .prop_map(|(nth, factor)| Mutation::ScaleNumber { nth, factor }),
        any::<usize>().prop_map(|nth| Mutation::DuplicateBlock { nth }),
    ]
}

/// Byte ranges of the number-like tokens of a text (runs of digits, `.`, `e`, `E`, `+`, `-`
/// holding at least one digit).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let is_part = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-');
    let mut spans = vec![];
    let mut i = 0;
    while i < bytes.len() {
        if is_part(bytes[i]) {
            let start = i;
            while i < bytes.len() && is_part(bytes[i]) {
                i += 1;
            }
            if bytes[start..i].iter().any(u8::is_ascii_digit) {
                spans.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    spans
}

/// A number as TOML and HORIZONS can read it (non-finite ones as TOML writes them).
fn format_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{v:E}")
    }
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut bytes = text.as_bytes().to_vec();
    let lossy = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    match *m {
        Mutation::SetByte { at, byte } if !bytes.is_empty() => {
            let n = bytes.len();
            bytes[at % n] = byte;
            lossy(bytes)
        }
        Mutation::DeleteByte { at } if !bytes.is_empty() => {
            let n = bytes.len();
            bytes.remove(at % n);
            lossy(bytes)
        }
        Mutation::InsertText { at, text: t } => {
            let at = at % (bytes.len() + 1);
            bytes.splice(at..at, t.bytes());
            lossy(bytes)
        }
        Mutation::DeleteLine { line } if !lines.is_empty() => {
            let k = line % lines.len();
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect()
        }
        Mutation::DuplicateLine { line } if !lines.is_empty() => {
            let k = line % lines.len();
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            out.concat()
        }
        Mutation::SwapLines { a, b } if !lines.is_empty() => {
            let mut out = lines.clone();
            let n = out.len();
            out.swap(a % n, b % n);
            out.concat()
        }
        Mutation::SetNumber { nth, value } => replace_number(text, nth, |_| format_number(value)),
        Mutation::ScaleNumber { nth, factor } => replace_number(text, nth, |old| match old.parse::<f64>() {
            Ok(v) => format_number(v * factor),
            Err(_) => old.to_string(),
        }),
        Mutation::DuplicateBlock { nth } => {
            let starts: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| l.starts_with('['))
                .map(|(i, _)| i)
                .collect();
            if starts.is_empty() {
                return text.to_string();
            }
            let s = starts[nth % starts.len()];
            let e = starts.iter().copied().find(|&i| i > s).unwrap_or(lines.len());
            let mut out: Vec<&str> = lines[..e].to_vec();
            out.extend_from_slice(&lines[s..e]);
            out.extend_from_slice(&lines[e..]);
            out.concat()
        }
        _ => text.to_string(),
    }
}

fn replace_number(text: &str, nth: usize, f: impl Fn(&str) -> String) -> String {
    let spans = number_spans(text);
    if spans.is_empty() {
        return text.to_string();
    }
    let (s, e) = spans[nth % spans.len()];
    format!("{}{}{}", &text[..s], f(&text[s..e]), &text[e..])
}

/// What an accepted HORIZONS table must satisfy.
fn check_accepted_table(table: &HorizonsTable) -> Result<(), TestCaseError> {
    let s = &table.states;
    prop_assert!(!s.is_empty());
    prop_assert_eq!(s.positions_km.len(), s.len());
    prop_assert_eq!(s.velocities_km_s.len(), s.len());
    prop_assert_eq!(table.record_lines.len(), s.len());
    prop_assert!(s.times_tdb_days_from_j2000.iter().all(|t| t.is_finite()));
    prop_assert!(s
        .positions_km
        .iter()
        .chain(&s.velocities_km_s)
        .flatten()
        .all(|c| c.is_finite()));
    prop_assert!(check_uniform_grid(&s.times_tdb_days_from_j2000).is_ok());
    prop_assert!(
        check_states(s, SATURN_GM_FOR_CHECKS_KM3_S2).is_ok(),
        "{:?}",
        check_states(s, SATURN_GM_FOR_CHECKS_KM3_S2)
    );
    Ok(())
}

/// True when every number of a JSON value is present (serde_json writes non-finite f64 as null).
fn all_numbers_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => false,
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_numbers_finite),
        serde_json::Value::Object(o) => o.values().all(all_numbers_finite),
        _ => true,
    }
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(CASES_HORIZONS))]

    #[test]
    fn mutated_csv_tables_never_panic_and_accepted_ones_are_valid(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let mut text = seed_table(true, 36);
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Ok(table) = parse_horizons_vectors(&text, Path::new("fuzz.csv")) {
            check_accepted_table(&table)?;
        }
    }

    #[test]
    fn mutated_plain_tables_never_panic_and_accepted_ones_are_valid(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let mut text = seed_table(false, 36);
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Ok(table) = parse_horizons_vectors(&text, Path::new("fuzz.txt")) {
            check_accepted_table(&table)?;
        }
    }
}

proptest! {
    #![proptest_config(config(CASES_PARAMS))]

    #[test]
    fn mutated_parameter_files_never_panic_and_accepted_ones_are_valid(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let mut text = DEFAULT_PARAMETERS_TOML.to_string();
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Ok(p) = Parameters::from_toml_str(&text, "fuzz.toml") {
            prop_assert!(p.validate("fuzz.toml").is_ok());
            let json = serde_json::to_value(&p).unwrap();
            prop_assert!(all_numbers_finite(&json), "non-finite value accepted: {}", json);
            prop_assert!(!p.laplace.perturber.is_empty());
        }
    }
}

#[test]
fn the_seeds_are_valid() {
    for csv in [true, false] {
        let table = parse_horizons_vectors(&seed_table(csv, 36), Path::new("seed")).unwrap();
        assert_eq!(table.states.len(), 36);
        assert!(check_states(&table.states, SATURN_GM_FOR_CHECKS_KM3_S2).is_ok());
    }
    assert!(Parameters::from_toml_str(DEFAULT_PARAMETERS_TOML, "seed").is_ok());
}
