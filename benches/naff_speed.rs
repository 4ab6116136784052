//! Benchmark: NAFF on 292,200 real samples (100 years at 3 h), 20 terms, and on 438,300
//! samples (100 years at 2 h, the rotation section's signals).
//!
//! The machine is shared, so times are the CPU time of the benchmark's thread (from
//! `/proc/thread-self/schedstat`; wall time where that file is absent), best of a few runs,
//! and each is also given as a ratio to a reference pass measured in the same run: one sum
//! Σ d_j cos(ω t_j) over the same samples with the standard library's cosine. The reference
//! is defined here, independent of the library, so the ratio stays comparable when the
//! library's own kernels change.

use janus_epimetheus::naff::{analyse, fourier, window, NaffOptions, Signal};
use std::time::Instant;

/// A semi-major-axis-like signal: a constant, odd harmonics of a slow libration, and
/// short-period lines near the orbital frequency.
fn semi_major_axis_like(times: &[f64]) -> Vec<f64> {
    let (lam, phi, varpi) = (3304.0143, 0.7847, 13.0909);
    times
        .iter()
        .map(|&t| {
            let mut a = 152043.0;
            for h in 0..12 {
                let k = (2 * h + 1) as f64;
                a += 13.0 / k * (k * phi * t + 0.3 * k).cos();
            }
            for s in -3..=3 {
                a += 7.0 / (1.0 + (s * s) as f64)
                    * ((lam + s as f64 * phi - varpi) * t + 0.1 * s as f64).cos();
            }
            a
        })
        .collect()
}

/// CPU time consumed so far by the calling thread, seconds (Linux only).
fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanoseconds: f64 = text.split_whitespace().next()?.parse().ok()?;
    (nanoseconds > 0.0).then_some(nanoseconds * 1e-9)
}

/// Run time of `f` (thread CPU time, or wall time), seconds. The CPU clock advances in
/// scheduler ticks (a few ms), so `f` should run for much longer than that.
fn time_of(f: impl FnOnce()) -> f64 {
    let (cpu, wall) = (thread_cpu_seconds(), Instant::now());
    f();
    match (cpu, thread_cpu_seconds()) {
        (Some(a), Some(b)) => b - a,
        _ => wall.elapsed().as_secs_f64(),
    }
}

/// Passes of the short kernels timed together, so their total spans many clock ticks.
const PASSES_PER_TIMING: usize = 60;

fn run(label: &str, step_years: f64, max_terms: usize, reps: usize) {
    let n = (100.0 / step_years).round() as usize;
    let times: Vec<f64> = (0..n).map(|j| -50.0 + j as f64 * step_years).collect();
    let values = semi_major_axis_like(&times);
    let signal = Signal::real_at(&times, values.clone()).unwrap();
    let options = NaffOptions {
        max_terms,
        ..Default::default()
    };

    let win = window::HanningWindow::new(window::CentredGrid { n, dt: step_years }, 1);
    let mut sink = 0.0;
    let (mut reference, mut projection, mut analysis) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut terms = 0;
    // Interleaved, best of `reps`: the three see the same load.
    for _ in 0..reps {
        let r = time_of(|| {
            for k in 0..PASSES_PER_TIMING {
                let omega = 123.4 + k as f64;
                sink += times
                    .iter()
                    .zip(&values)
                    .map(|(t, d)| d * (omega * t).cos())
                    .sum::<f64>();
            }
        });
        reference = reference.min(r / PASSES_PER_TIMING as f64);
        let p = time_of(|| {
            for k in 0..PASSES_PER_TIMING {
                sink += fourier::real_projection(&win, &values, 100.0 + k as f64).energy;
            }
        });
        projection = projection.min(p / PASSES_PER_TIMING as f64);
        analysis = analysis.min(time_of(|| {
            terms = analyse(&signal, &options).unwrap().terms.len()
        }));
    }
    std::hint::black_box(sink);
    println!(
        "naff {label}: {terms} terms from {n} real samples: best of {reps} = {analysis:.3} s \
         = {:.1} reference passes ({:.2} ms each); one projection pass = {:.2} ms; analysis = {:.0} projection passes",
        analysis / reference,
        reference * 1e3,
        projection * 1e3,
        analysis / projection
    );
}

fn main() {
    run("100 y at 3 h (target <= 0.5 s)", 3.0 / 24.0 / 365.25, 20, 4);
    run("100 y at 2 h", 2.0 / 24.0 / 365.25, 20, 3);
}
