//! Reading a signal for the `naff` command from a CSV file: a header row naming the
//! columns, then one sample per line (a UTF-8 byte-order mark, CRLF line ends, blank lines
//! and `#` comment lines are accepted). Errors name the file, the line and the column.
//!
//! The reader checks every number (finite, also after the time scale is applied) and the
//! time grid: strictly increasing, with every step within 1e-6 of the median step; the
//! first irregular step is reported at the line of the sample after it.
//!
//! [`CsvSignal::analyse`] runs NAFF (`equ:naff`) on the samples after a dynamic-range
//! normalisation: values are multiplied by a power of two 2^{-m} that brings max |value|
//! near 1, and time by 2^{-k} that brings the step near 1. Both are exact in binary
//! floating point, so a signal of amplitude 1e±200 or a time axis scaled by 1e±200 is
//! analysed as well as one of order 1 (the windowed powers Σ w f² and the curvature
//! Σ w τ² f of the frequency search would otherwise overflow or underflow); frequencies are
//! scaled back by 2^{-k}, amplitudes by 2^m. A result that is not representable after the
//! scaling back is an error, never an infinity or a NaN.

use super::{
    analyse, validate_options, NaffError, NaffOptions, Signal, SignalKind, Spectrum, StopReason, Term,
    EPOCH_REACH_SPANS,
};
use num_complex::Complex64;
use std::path::{Path, PathBuf};

/// Errors reading a signal file.
#[derive(Debug, thiserror::Error)]
pub enum SignalFileError {
    #[error("cannot read {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: the file is empty (a header line is required)")]
    Empty { path: PathBuf },
    #[error("{path}: no column named `{column}` in the header (columns: {available})")]
    MissingColumn {
        path: PathBuf,
        column: String,
        available: String,
    },
    #[error("{path}:{line}: expected {expected} fields, found {found}")]
    FieldCount {
        path: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{path}:{line}: column `{column}`: `{cell}` is not a number")]
    NotNumeric {
        path: PathBuf,
        line: usize,
        column: String,
        cell: String,
    },
    #[error("{path}:{line}: column `{column}`: value is not finite ({cell})")]
    NotFinite {
        path: PathBuf,
        line: usize,
        column: String,
        cell: String,
    },
    #[error("{path}:{line}: column `{column}`: time {} does not increase from the previous sample's {}", readable(*.time), readable(*.previous))]
    NotIncreasing {
        path: PathBuf,
        line: usize,
        column: String,
        previous: f64,
        time: f64,
    },
    #[error("{path}:{line}: column `{column}`: irregular time step {} (expected {}, the median step); a missing or extra row?", readable(*.found), readable(*.expected))]
    IrregularStep {
        path: PathBuf,
        line: usize,
        column: String,
        expected: f64,
        found: f64,
    },
    #[error("{path}:{line}: {source}")]
    Signal {
        path: PathBuf,
        line: usize,
        source: NaffError,
    },
    #[error("{path}: {source}")]
    Whole { path: PathBuf, source: NaffError },
}

/// A number in plain decimal notation when that is short (1e-4 ≤ |x| < 1e15), in
/// exponent notation otherwise; both round-trip.
pub fn readable(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Which columns make the signal.
#[derive(Debug, Clone)]
pub struct SignalColumns {
    pub time: String,
    pub real: String,
    pub imaginary: Option<String>,
}

/// Sampled values of a signal read from a file.
#[derive(Debug, Clone)]
pub enum SampleValues {
    Real(Vec<f64>),
    Complex(Vec<Complex64>),
}

/// A signal read from a CSV file: finite samples on a checked uniform time grid.
#[derive(Debug, Clone)]
pub struct CsvSignal {
    path: PathBuf,
    times: Vec<f64>,
    values: SampleValues,
    lines: Vec<usize>,
    start: f64,
    step: f64,
}

/// Largest relative deviation of a time step from the median step.
const STEP_TOLERANCE: f64 = 1e-6;

/// Reads a CSV signal; `time_scale` multiplies the time column (e.g. 1/365.25 for days → years).
pub fn read_csv_signal(
    path: &Path,
    columns: &SignalColumns,
    time_scale: f64,
) -> Result<CsvSignal, SignalFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| SignalFileError::Io {
        path: path.into(),
        source,
    })?;
    parse_csv_signal(&text, path, columns, time_scale)
}

/// Parses CSV text (see [`read_csv_signal`]); `path` is only used in messages.
pub fn parse_csv_signal(
    text: &str,
    path: &Path,
    columns: &SignalColumns,
    time_scale: f64,
) -> Result<CsvSignal, SignalFileError> {
    check_time_scale(path, time_scale)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header_line) = lines
        .next()
        .ok_or_else(|| SignalFileError::Empty { path: path.into() })?;
    let header = CsvHeader::parse(header_line, columns, path)?;
    let mut times = vec![];
    let mut re = vec![];
    let mut im = vec![];
    let mut line_numbers = vec![];
    for (idx, line) in lines {
        let line_no = idx + 1;
        let sample = header.sample(line, line_no, time_scale, path)?;
        times.push(sample.time);
        re.push(sample.real);
        im.extend(sample.imaginary);
        line_numbers.push(line_no);
    }
    let (start, step) = check_time_grid(&times, &line_numbers, path, header.names[header.time])?;
    let values = if header.imaginary.is_some() {
        SampleValues::Complex(re.iter().zip(&im).map(|(&a, &b)| Complex64::new(a, b)).collect())
    } else {
        SampleValues::Real(re)
    };
    Ok(CsvSignal {
        path: path.into(),
        times,
        values,
        lines: line_numbers,
        start,
        step,
    })
}

/// Refuses a time scale that is not finite and positive.
fn check_time_scale(path: &Path, time_scale: f64) -> Result<(), SignalFileError> {
    if time_scale.is_finite() && time_scale > 0.0 {
        return Ok(());
    }
    let reason = format!("{time_scale} is not finite and positive");
    Err(SignalFileError::Whole {
        path: path.into(),
        source: NaffError::BadOption {
            name: "time_scale",
            reason,
        },
    })
}

/// The header row: the column names and where the signal's columns are among them.
struct CsvHeader<'a> {
    names: Vec<&'a str>,
    time: usize,
    real: usize,
    imaginary: Option<usize>,
}

/// One row's sample: the time (scaled) and the value's parts.
struct CsvSample {
    time: f64,
    real: f64,
    imaginary: Option<f64>,
}

impl<'a> CsvHeader<'a> {
    /// The names of `line` and the positions of `columns`, each required.
    fn parse(line: &'a str, columns: &SignalColumns, path: &Path) -> Result<Self, SignalFileError> {
        let names: Vec<&str> = line.split(',').map(|s| s.trim()).collect();
        let find = |c: &str| {
            names
                .iter()
                .position(|n| *n == c)
                .ok_or_else(|| SignalFileError::MissingColumn {
                    path: path.into(),
                    column: c.into(),
                    available: names.join(", "),
                })
        };
        let time = find(&columns.time)?;
        let real = find(&columns.real)?;
        let imaginary = columns.imaginary.as_deref().map(find).transpose()?;
        Ok(CsvHeader {
            names,
            time,
            real,
            imaginary,
        })
    }

    /// The sample of data line `line` (number `line_no`): as many fields as the header, finite
    /// numbers, a time still finite once multiplied by `time_scale`.
    fn sample(
        &self,
        line: &str,
        line_no: usize,
        time_scale: f64,
        path: &Path,
    ) -> Result<CsvSample, SignalFileError> {
        let names = &self.names;
        let cells: Vec<&str> = line.split(',').map(|s| s.trim()).collect();
        if cells.len() != names.len() {
            return Err(SignalFileError::FieldCount {
                path: path.into(),
                line: line_no,
                expected: names.len(),
                found: cells.len(),
            });
        }
        let not_finite = |i: usize, cell: String| SignalFileError::NotFinite {
            path: path.into(),
            line: line_no,
            column: names[i].into(),
            cell,
        };
        let number = |i: usize| -> Result<f64, SignalFileError> {
            let cell = cells[i];
            let v: f64 = cell.parse().map_err(|_| SignalFileError::NotNumeric {
                path: path.into(),
                line: line_no,
                column: names[i].into(),
                cell: cell.into(),
            })?;
            if !v.is_finite() {
                return Err(not_finite(i, cell.into()));
            }
            Ok(v)
        };
        let time = number(self.time)? * time_scale;
        if !time.is_finite() {
            return Err(not_finite(
                self.time,
                format!("{} × time scale {time_scale}", cells[self.time]),
            ));
        }
        Ok(CsvSample {
            time,
            real: number(self.real)?,
            imaginary: self.imaginary.map(number).transpose()?,
        })
    }
}

/// Checks that the times are strictly increasing with a uniform step, and returns the first
/// time and the mean step. The expected step is the median step, so that one missing or
/// extra row is reported at its own line rather than shifting the mean for every sample.
fn check_time_grid(
    times: &[f64],
    lines: &[usize],
    path: &Path,
    column: &str,
) -> Result<(f64, f64), SignalFileError> {
    let n = times.len();
    if n < super::analysis::MIN_SAMPLES {
        let source = NaffError::TooFewSamples {
            found: n,
            needed: super::analysis::MIN_SAMPLES,
        };
        return Err(SignalFileError::Whole {
            path: path.into(),
            source,
        });
    }
    // Differences are taken on times scaled to |t| < 2, where they cannot overflow.
    let e = binary_exponent(times.iter().fold(0.0f64, |m, t| m.max(t.abs())));
    let scaled: Vec<f64> = times.iter().map(|&t| times_power_of_two(t, -e)).collect();
    let steps: Vec<f64> = scaled.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    let middle = sorted.len() / 2;
    let median = *sorted.select_nth_unstable_by(middle, |a, b| a.total_cmp(b)).1;
    for (i, &dt) in steps.iter().enumerate() {
        let line = lines[i + 1];
        if dt <= 0.0 {
            return Err(SignalFileError::NotIncreasing {
                path: path.into(),
                line,
                column: column.into(),
                previous: times[i],
                time: times[i + 1],
            });
        }
        if (dt - median).abs() > STEP_TOLERANCE * median {
            let (expected, found) = (times_power_of_two(median, e), times_power_of_two(dt, e));
            return Err(SignalFileError::IrregularStep {
                path: path.into(),
                line,
                column: column.into(),
                expected,
                found,
            });
        }
    }
    let step = times_power_of_two((scaled[n - 1] - scaled[0]) / (n as f64 - 1.0), e);
    Ok((times[0], step))
}

/// The exponent e of the power of two with 2^e ≤ |x| < 2^{e+1} (0 for 0).
fn binary_exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.abs().to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        // Subnormal: 2^-1074 times the mantissa.
        let mantissa = bits & ((1u64 << 52) - 1);
        return 63 - mantissa.leading_zeros() as i32 - 1074;
    }
    biased - 1023
}

/// x · 2^e, exact whenever the result is a normal number (the scaling is applied in steps
/// that all move towards the result, so no intermediate underflows).
fn times_power_of_two(x: f64, e: i32) -> f64 {
    let (mut x, mut e) = (x, e);
    while e > 1000 {
        x *= 2f64.powi(1000);
        e -= 1000;
    }
    while e < -1000 {
        x *= 2f64.powi(-1000);
        e += 1000;
    }
    x * 2f64.powi(e)
}

impl CsvSignal {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }
    /// Always false: a signal has at least [`super::analysis::MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
    /// The sample times (time column × time scale).
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    /// The sampled values.
    pub fn values(&self) -> &SampleValues {
        &self.values
    }
    /// File line of each sample.
    pub fn lines(&self) -> &[usize] {
        &self.lines
    }
    /// First time and (mean) step.
    pub fn grid(&self) -> (f64, f64) {
        (self.start, self.step)
    }
    /// Real or complex.
    pub fn kind(&self) -> SignalKind {
        match self.values {
            SampleValues::Real(_) => SignalKind::Real,
            SampleValues::Complex(_) => SignalKind::Complex,
        }
    }

    /// The samples as a [`Signal`] in the file's units (no normalisation).
    pub fn signal(&self) -> Result<Signal, SignalFileError> {
        self.scaled_signal(0, 0).map_err(|e| self.at_line(e))
    }

    fn at_line(&self, e: NaffError) -> SignalFileError {
        match e {
            NaffError::NotIncreasing { index, .. }
            | NaffError::NotUniform { index, .. }
            | NaffError::NonFinite { index, .. }
                if index < self.lines.len() =>
            {
                SignalFileError::Signal {
                    path: self.path.clone(),
                    line: self.lines[index],
                    source: e,
                }
            }
            other => SignalFileError::Whole {
                path: self.path.clone(),
                source: other,
            },
        }
    }

    /// The signal with time multiplied by 2^{-k} and values by 2^{-m}.
    fn scaled_signal(&self, k: i32, m: i32) -> Result<Signal, NaffError> {
        let (start, step) = (
            times_power_of_two(self.start, -k),
            times_power_of_two(self.step, -k),
        );
        match &self.values {
            SampleValues::Real(v) => Signal::real(
                start,
                step,
                v.iter().map(|&x| times_power_of_two(x, -m)).collect(),
            ),
            SampleValues::Complex(v) => Signal::complex(
                start,
                step,
                v.iter()
                    .map(|z| Complex64::new(times_power_of_two(z.re, -m), times_power_of_two(z.im, -m)))
                    .collect(),
            ),
        }
    }

    /// NAFF of the samples with the dynamic-range normalisation of the module header.
    ///
    /// The options are checked by [`validate_options`]; besides, the epoch must lie within
    /// [`EPOCH_REACH_SPANS`] span lengths of the centre of the span (`BadOption` "epoch").
    /// The spectrum is in the file's units (time column × time scale).
    pub fn analyse(&self, options: &NaffOptions) -> Result<Spectrum, NaffError> {
        validate_options(options)?;
        let k = binary_exponent(self.step);
        let max_value = match &self.values {
            SampleValues::Real(v) => v.iter().fold(0.0f64, |a, x| a.max(x.abs())),
            SampleValues::Complex(v) => v.iter().fold(0.0f64, |a, z| a.max(z.re.abs()).max(z.im.abs())),
        };
        let m = binary_exponent(max_value);
        let signal = self.scaled_signal(k, m)?;
        // Epoch check in the scaled time, where span and centre are of order n.
        let epoch = times_power_of_two(options.epoch, -k);
        let span = (self.len() as f64 - 1.0) * signal.step();
        let centre = signal.centre();
        if !(epoch.is_finite() && (epoch - centre).abs() <= EPOCH_REACH_SPANS * span) {
            let reason = format!(
                "{} is more than {EPOCH_REACH_SPANS} span lengths ({}) from the centre of the sampled span ({})",
                readable(options.epoch),
                readable(times_power_of_two(span, k)),
                readable(times_power_of_two(centre, k))
            );
            return Err(NaffError::BadOption {
                name: "epoch",
                reason,
            });
        }
        let scaled_options = NaffOptions {
            epoch,
            amplitude_floor: times_power_of_two(options.amplitude_floor, -m),
            ..options.clone()
        };
        let s = analyse(&signal, &scaled_options)?;
        // Back to the file's units: ω = ω'·2^{-k}, amplitude = A'·2^m.
        let frequency = |w: f64| times_power_of_two(w, -k);
        let amplitude = |a: f64| times_power_of_two(a, m);
        let terms: Vec<Term> = s
            .terms
            .iter()
            .map(|t| Term {
                frequency: frequency(t.frequency),
                amplitude: Complex64::new(amplitude(t.amplitude.re), amplitude(t.amplitude.im)),
            })
            .collect();
        let stop = match s.stop {
            StopReason::AmplitudeFloor {
                frequency: w,
                modulus,
            } => StopReason::AmplitudeFloor {
                frequency: frequency(w),
                modulus: amplitude(modulus),
            },
            StopReason::CloseFrequencies {
                candidate,
                existing,
                separation_resolutions,
            } => StopReason::CloseFrequencies {
                candidate: frequency(candidate),
                existing: frequency(existing),
                separation_resolutions,
            },
            other => other,
        };
        let spectrum = Spectrum {
            kind: s.kind,
            terms,
            stop,
            epoch: options.epoch,
            resolution: frequency(s.resolution),
            span: (times_power_of_two(s.span.0, k), times_power_of_two(s.span.1, k)),
            relative_residual: s.relative_residual,
        };
        check_representable(&spectrum)?;
        Ok(spectrum)
    }
}

/// Refuses a spectrum with a non-finite number (an overflow when scaling back).
fn check_representable(s: &Spectrum) -> Result<(), NaffError> {
    let bad = |what: &'static str, value: f64| {
        Err(NaffError::Unrepresentable {
            what,
            reason: format!("it evaluates to {value}"),
        })
    };
    for t in &s.terms {
        if !t.frequency.is_finite() {
            return bad("frequency of a term", t.frequency);
        }
        // The modulus too: |A| = hypot(re, im) may overflow when re and im do not.
        if !(t.amplitude.re.is_finite() && t.amplitude.im.is_finite() && t.modulus().is_finite()) {
            return bad("amplitude of a term", t.amplitude.norm());
        }
    }
    if !(s.resolution.is_finite() && s.resolution > 0.0) {
        return bad("frequency resolution", s.resolution);
    }
    if !(s.span.0.is_finite() && s.span.1.is_finite()) {
        return bad("end of the time span", s.span.1);
    }
    if !s.relative_residual.is_finite() {
        return bad("relative residual", s.relative_residual);
    }
    match s.stop {
        StopReason::AmplitudeFloor { frequency, modulus }
            if !(frequency.is_finite() && modulus.is_finite()) =>
        {
            bad("stopping term", modulus)
        }
        StopReason::CloseFrequencies {
            candidate,
            existing,
            separation_resolutions,
        } if !(candidate.is_finite() && existing.is_finite() && separation_resolutions.is_finite()) => {
            bad("stopping frequency", candidate)
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_exponent_and_exact_power_of_two_scaling() {
        for &(x, e) in &[
            (1.0, 0),
            (1.5, 0),
            (0.75, -1),
            (1e200, 664),
            (1e-200, -665),
            (f64::MAX, 1023),
            (f64::MIN_POSITIVE, -1022),
            (5e-324, -1074),
            (-8.0, 3),
        ] {
            assert_eq!(binary_exponent(x), e, "{x}");
            let scaled = times_power_of_two(x, -e).abs();
            assert!((1.0..2.0).contains(&scaled), "{x} → {scaled}");
        }
        assert_eq!(
            times_power_of_two(3e-320, 1100),
            3e-320 * 2f64.powi(1000) * 2f64.powi(100)
        );
        assert_eq!(
            times_power_of_two(times_power_of_two(1.234e200, -700), 700),
            1.234e200
        );
    }
}
