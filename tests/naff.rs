//! Accuracy of the frequency analysis on synthetic signals built here.

use janus_epimetheus::naff::{analyse, CombinationSpace, Fundamental, NaffOptions, Signal, StopReason};
use num_complex::Complex64;
use std::f64::consts::PI;

const THREE_HOURS_IN_YEARS: f64 = 3.0 / 24.0 / 365.25;

/// Times of a 100-year grid at 3 h, centred on J2000 (years).
fn century_grid() -> Vec<f64> {
    let n = (100.0 / THREE_HOURS_IN_YEARS).round() as usize + 1;
    (0..n).map(|j| -50.0 + j as f64 * THREE_HOURS_IN_YEARS).collect()
}

#[test]
fn isolated_complex_exponential_is_recovered_to_round_off() {
    let times = century_grid();
    let (omega, amp) = (3304.0143278_f64 * 0.37 + 1.234, Complex64::from_polar(2.5, 0.7));
    let values = times
        .iter()
        .map(|&t| amp * Complex64::from_polar(1.0, omega * t))
        .collect();
    let signal = Signal::complex_at(&times, values).unwrap();
    let spec = analyse(
        &signal,
        &NaffOptions {
            max_terms: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let term = spec.terms[0];
    let freq_err = (term.frequency - omega).abs() / omega;
    let amp_err = (term.amplitude - amp).norm() / amp.norm();
    println!("isolated exponential: frequency rel. error {freq_err:.2e}, amplitude rel. error {amp_err:.2e}");
    assert!(freq_err <= 1e-12, "frequency relative error {freq_err:e}");
    assert!(amp_err <= 1e-10, "amplitude relative error {amp_err:e}");
}

/// Proper modes shaped like the paper's tab:propmod (frequency rad/y, phase deg at J2000),
/// used only to build a realistic synthetic signal.
fn modes() -> [(f64, f64); 3] {
    [
        (3304.0143278, -114.564),
        (0.7847244, 177.674),
        (13.0908741, 129.064),
    ]
}

/// Terms shaped like tab:smajan: (k_λ, k_φ, k_ϖ, amplitude km), cosine series.
fn janus_semi_major_axis_terms() -> Vec<(i32, i32, i32, f64)> {
    vec![
        (0, 0, 0, 152043.049),
        (0, 1, 0, 13.182),
        (1, 0, -1, 7.397),
        (0, 3, 0, -4.538),
        (0, 5, 0, 2.403),
        (1, -1, -1, 2.098),
        (1, 1, -1, 2.097),
        (0, 7, 0, -1.547),
        (0, 9, 0, 1.087),
        (0, 11, 0, -0.802),
        (0, 13, 0, 0.611),
        (0, 15, 0, -0.476),
        (0, 17, 0, 0.377),
        (1, 2, -1, 0.365),
        (1, -2, -1, 0.359),
        (0, 19, 0, -0.302),
        (0, 21, 0, 0.245),
        (1, -3, -1, 0.203),
        (0, 23, 0, -0.201),
        (1, 3, -1, 0.200),
        (0, 25, 0, 0.165),
    ]
}

#[test]
fn semi_major_axis_like_signal_is_fully_recovered_and_named() {
    let times = century_grid();
    let modes = modes();
    let terms = janus_semi_major_axis_terms();
    let freq = |k: &(i32, i32, i32, f64)| {
        k.0 as f64 * modes[0].0 + k.1 as f64 * modes[1].0 + k.2 as f64 * modes[2].0
    };
    let phase = |k: &(i32, i32, i32, f64)| {
        (k.0 as f64 * modes[0].1 + k.1 as f64 * modes[1].1 + k.2 as f64 * modes[2].1) * PI / 180.0
    };
    let values: Vec<f64> = times
        .iter()
        .map(|&t| terms.iter().map(|k| k.3 * (freq(k) * t + phase(k)).cos()).sum())
        .collect();
    let signal = Signal::real_at(&times, values).unwrap();
    let started = std::time::Instant::now();
    let spec = analyse(
        &signal,
        &NaffOptions {
            max_terms: terms.len(),
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "21-term analysis of {} samples: {:.2} s",
        times.len(),
        started.elapsed().as_secs_f64()
    );
    assert_eq!(spec.terms.len(), terms.len(), "stop: {:?}", spec.stop);

    let space = CombinationSpace::new(
        ["lambda", "phi", "varpi_J"]
            .iter()
            .zip(modes.iter())
            .map(|(n, m)| Fundamental {
                name: n.to_string(),
                frequency: m.0,
                phase_rad: m.1 * PI / 180.0,
            })
            .collect(),
        vec![(-1, 1), (-30, 30), (-1, 1)],
    );
    let mut worst_freq: f64 = 0.0;
    let mut worst_amp: f64 = 0.0;
    for k in &terms {
        let expected_freq = freq(k);
        let found = spec
            .terms
            .iter()
            .min_by(|a, b| {
                (a.frequency - expected_freq)
                    .abs()
                    .total_cmp(&(b.frequency - expected_freq).abs())
            })
            .unwrap();
        let id = space
            .identify(found.frequency, Some(found.phase_rad()), 0.1 * spec.resolution)
            .unwrap_or_else(|| panic!("term {k:?} at {} not identified", found.frequency));
        assert_eq!(
            id.coefficients,
            vec![k.0, k.1, k.2],
            "term {k:?} named {:?}",
            id.coefficients
        );
        let amp_err = (found.modulus() - k.3.abs()).abs() / k.3.abs();
        worst_amp = worst_amp.max(amp_err);
        assert!(
            amp_err <= 1e-6,
            "term {k:?}: amplitude {} (rel. error {amp_err:e})",
            found.modulus()
        );
        if expected_freq != 0.0 {
            let freq_err = (found.frequency - expected_freq).abs() / expected_freq;
            if k.3.abs() >= 1.0 {
                worst_freq = worst_freq.max(freq_err);
                assert!(freq_err <= 1e-9, "term {k:?}: frequency rel. error {freq_err:e}");
            }
        } else {
            assert_eq!(found.frequency, 0.0);
        }
    }
    println!("worst frequency rel. error (|A| ≥ 1 km) {worst_freq:.2e}, worst amplitude rel. error {worst_amp:.2e}");
}

#[test]
fn unresolved_pair_stops_the_analysis() {
    let times = century_grid();
    let resolution = 2.0 * PI / 100.0;
    let (w1, w2) = (40.0, 40.0 + 0.3 * resolution);
    let values: Vec<f64> = times
        .iter()
        .map(|&t| (w1 * t).cos() + 0.8 * (w2 * t + 1.0).cos())
        .collect();
    let signal = Signal::real_at(&times, values).unwrap();
    let spec = analyse(
        &signal,
        &NaffOptions {
            max_terms: 5,
            ..Default::default()
        },
    )
    .unwrap();
    match spec.stop {
        StopReason::CloseFrequencies {
            separation_resolutions,
            ..
        } => assert!(separation_resolutions < 1.0),
        other => panic!(
            "expected a close-frequency stop, got {other:?} with {} terms",
            spec.terms.len()
        ),
    }
    assert_eq!(spec.terms.len(), 1, "only the blended term is kept");
}

#[test]
fn amplitude_floor_stops_before_weak_terms() {
    let times: Vec<f64> = (0..20000).map(|j| j as f64 * 0.01).collect();
    let values: Vec<f64> = times
        .iter()
        .map(|&t| 3.0 * (5.0 * t).cos() + 1e-3 * (17.0 * t).sin())
        .collect();
    let signal = Signal::real_at(&times, values).unwrap();
    let spec = analyse(
        &signal,
        &NaffOptions {
            amplitude_floor: 0.01,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(spec.terms.len(), 1);
    assert!(matches!(spec.stop, StopReason::AmplitudeFloor { modulus, .. } if (modulus - 1e-3).abs() < 1e-6));
}

#[test]
fn complex_multi_term_signal_with_negative_frequencies() {
    // ζ-like signal: a retrograde main term, a weak long-period term, two side lines.
    let times = century_grid();
    let terms = [
        (-13.04, 1.4e-3, 0.5),
        (0.0461, 8e-6, -2.1),
        (-13.04 - 0.785, 2.9e-5, 1.0),
        (-13.04 + 0.785, 2.8e-5, -0.3),
    ];
    let values = times
        .iter()
        .map(|&t| {
            terms
                .iter()
                .map(|&(w, a, p)| Complex64::from_polar(a, w * t + p))
                .sum()
        })
        .collect();
    let signal = Signal::complex_at(&times, values).unwrap();
    let spec = analyse(
        &signal,
        &NaffOptions {
            max_terms: 4,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(spec.terms.len(), 4);
    for &(w, a, p) in &terms {
        let t = spec
            .terms
            .iter()
            .min_by(|x, y| (x.frequency - w).abs().total_cmp(&(y.frequency - w).abs()))
            .unwrap();
        assert!(
            (t.frequency - w).abs() <= 1e-9 * w.abs().max(1.0),
            "{w}: {}",
            t.frequency
        );
        assert!(
            (t.amplitude - Complex64::from_polar(a, p)).norm() <= 1e-7 * a,
            "{w}: {}",
            t.amplitude
        );
    }
}

#[test]
fn quasi_periodic_representation_reproduces_the_signal() {
    let times: Vec<f64> = (0..4001).map(|j| -20.0 + j as f64 * 0.01).collect();
    let f = |t: f64| 1.5 + 2.0 * (3.3 * t + 0.2).cos() - 0.7 * (7.1 * t).sin();
    let signal = Signal::real_at(&times, times.iter().map(|&t| f(t)).collect()).unwrap();
    let spec = analyse(
        &signal,
        &NaffOptions {
            max_terms: 3,
            epoch: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    for &t in &[-19.0, -3.3, 0.0, 5.55, 19.9] {
        assert!((spec.evaluate(t).re - f(t)).abs() < 1e-10, "t = {t}");
    }
}

#[test]
fn bad_signals_are_rejected_with_the_sample_index() {
    use janus_epimetheus::naff::NaffError;
    let few: Vec<f64> = (0..10).map(|j| j as f64).collect();
    assert!(matches!(
        Signal::real_at(&few, few.clone()),
        Err(NaffError::TooFewSamples { found: 10, .. })
    ));
    let mut t: Vec<f64> = (0..100).map(|j| j as f64).collect();
    let v = vec![0.0; 100];
    let mut nan = v.clone();
    nan[42] = f64::NAN;
    assert!(matches!(
        Signal::real_at(&t, nan),
        Err(NaffError::NonFinite { index: 42, .. })
    ));
    t[50] = 49.5;
    assert!(matches!(
        Signal::real_at(&t, v.clone()),
        Err(NaffError::NotUniform { index: 50, .. })
    ));
    t[50] = 48.0;
    assert!(matches!(
        Signal::real_at(&t, v),
        Err(NaffError::NotIncreasing { index: 50, .. })
    ));
}
