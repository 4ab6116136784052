//! Section 3 of the paper on the built-in ephemeris: the whole section is
//! computed once per test binary and each test reads its artifacts.

use janus_epimetheus::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use janus_epimetheus::ephemeris::nbody::SaturnSystemModel;
use janus_epimetheus::ephemeris::{EphemerisConfig, SampledEphemeris};
use janus_epimetheus::paper::artifact::Artifact;
use janus_epimetheus::paper::orbital_motion::{orbital_motion_artifacts, OrbitalSummary, TermBudget};
use janus_epimetheus::paper::rotation::{
    rotation_artifacts, run_body, BodyRotationRuns, RotationSectionError, RotationSetup, RotationSummary,
};
use janus_epimetheus::params::{Body, Parameters};
use std::sync::OnceLock;

mod common;

/// The published value of `key` in the unit our artifacts use (comparison only).
fn published(key: &str) -> f64 {
    let p = common::published_set()
        .get(&common::key_of(key))
        .unwrap_or_else(|| panic!("{key} not published"));
    let unit = common::regenerated(&section().artifacts, key).unit;
    janus_epimetheus::units::convert(p.value, p.unit, unit).unwrap()
}

struct Section {
    eph: SampledEphemeris,
    summary: OrbitalSummary,
    runs: [BodyRotationRuns; 2],
    artifacts: Vec<Artifact>,
    rotation: RotationSummary,
}

fn section() -> &'static Section {
    static SECTION: OnceLock<Section> = OnceLock::new();
    SECTION.get_or_init(|| {
        let params = Parameters::paper_default().unwrap();
        let init = committed_initial_elements().unwrap();
        let (eph, _, model) = builtin_ephemeris(&params, &init, &EphemerisConfig::default()).unwrap();
        let (_, summary) = orbital_motion_artifacts(&eph, &model, 3, &TermBudget::default()).unwrap();
        let setup = RotationSetup::default();
        let timer = std::time::Instant::now();
        let runs = [Body::Janus, Body::Epimetheus]
            .map(|b| run_body(&params, &eph, &summary, b, &setup, &mut |_, _| {}).unwrap());
        println!("runs of both bodies: {:.1} s", timer.elapsed().as_secs_f64());
        let (artifacts, rotation) = rotation_artifacts(
            &runs,
            &eph,
            &SaturnSystemModel::from_parameters(&params).unwrap(),
            &summary,
        )
        .unwrap();
        Section {
            eph,
            summary,
            runs,
            artifacts,
            rotation,
        }
    })
}

fn value(key: &str) -> f64 {
    common::regenerated(&section().artifacts, key).value
}

fn within(key: &str, relative: f64) {
    let v = value(key);
    let target = published(key);
    println!(
        "{key}: {v:.6} (target {target}, {:+.2} %)",
        100.0 * (v / target - 1.0)
    );
    assert!(
        (v / target - 1.0).abs() <= relative,
        "{key} = {v}, target {target} within {relative}"
    );
}

#[test]
fn the_damping_leaves_less_than_one_percent_of_the_free_librations() {
    for run in &section().runs {
        for m in 0..3 {
            let ratio = run.free_amplitudes_final[m] / run.free_amplitudes_naive[m];
            println!("{:?} mode {m}: final/naive free amplitude {ratio:.2e}", run.body);
            assert!(ratio <= 0.01, "{:?} mode {m}: {ratio}", run.body);
        }
    }
}

#[test]
fn free_periods_are_within_one_percent_of_tab_freqlib() {
    // T_u within 1 % of tab:freqlib.
    within("tab:freqlib/T_u/Janus", 0.01);
    within("tab:freqlib/T_u/Epimetheus", 0.01);
    // The summary carries the same numbers.
    assert_eq!(
        section().rotation.bodies[0].free_periods_days[0],
        value("tab:freqlib/T_u/Janus")
    );
}

/// The input-rounding allowance of the numerical free periods is measured by rerunning the
/// free-period measurement with each printed input moved by half a unit of its last digit: the
/// measurement at the printed inputs is the section's own, J2 leaves T_u alone (it follows
/// B − A = 4 C22) while C22 and C/MR² move it in opposite senses, T_w of Epimetheus, whose C − B
/// = J2 − 2 C22 is small, is the most sensitive and mostly to J2, and each tab:freqlib cell carries
/// the sum of the larger changes.
#[test]
fn free_periods_carry_their_measured_input_rounding_allowance() {
    use janus_epimetheus::paper::rotation::free_period_rounding::free_periods_at;
    let s = section();
    let params = Parameters::paper_default().unwrap();
    let epimetheus = &s.runs[1];
    let central = free_periods_at(
        &params,
        &s.eph,
        &s.summary,
        Body::Epimetheus,
        &RotationSetup::default(),
    )
    .unwrap();
    assert_eq!(central, epimetheus.free_period_rounding.central_days);
    assert_eq!(central, epimetheus.free.modes.map(|m| m.period_days));
    for run in &s.runs {
        let rounding = &run.free_period_rounding;
        assert_eq!(rounding.moves.len(), 6);
        let up = |input: usize| {
            rounding
                .moves
                .iter()
                .find(|x| x.input == input && x.halves > 0.0)
                .unwrap()
        };
        // J2 (input 0) does not enter T_u; C22 (1) shortens it, C/MR² (2) lengthens it.
        assert!(up(0).numerical_rel[0].abs() < 1e-7, "{:?}", up(0));
        assert!(
            up(1).numerical_rel[0] < -1e-5 && up(2).numerical_rel[0] > 1e-5,
            "{rounding:?}"
        );
        let allowance = rounding.numerical_rel();
        for (m, mode) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
            let expected: f64 = (0..3)
                .map(|input| {
                    rounding
                        .moves
                        .iter()
                        .filter(|x| x.input == input)
                        .map(|x| x.numerical_rel[m].abs())
                        .fold(0.0, f64::max)
                })
                .sum();
            assert_eq!(allowance[m], expected);
            assert!(
                allowance[m] > 1e-4 && allowance[m] < 1e-2,
                "{mode}: {}",
                allowance[m]
            );
            let key = format!("tab:freqlib/{mode}/{}", run.body.name());
            assert_eq!(
                common::regenerated(&s.artifacts, &key).input_rounding_rel,
                Some(allowance[m])
            );
            assert_eq!(
                s.rotation.bodies[if run.body == Body::Janus { 0 } else { 1 }]
                    .free_periods_input_rounding_rel[m],
                allowance[m]
            );
        }
        println!(
            "{}: allowance {allowance:?}, linear {:?}",
            run.body.name(),
            rounding.linear_rel()
        );
    }
    // Epimetheus: T_w moves most, and J2 gives most of it; the linear model agrees within 30 %.
    let rounding = &epimetheus.free_period_rounding;
    let allowance = rounding.numerical_rel();
    assert!(
        allowance[2] > allowance[0] && allowance[2] > allowance[1],
        "{allowance:?}"
    );
    let j2_share = rounding
        .moves
        .iter()
        .filter(|x| x.input == 0)
        .map(|x| x.numerical_rel[2].abs())
        .fold(0.0, f64::max);
    assert!(j2_share > 0.5 * allowance[2], "{j2_share} of {}", allowance[2]);
    assert!((allowance[2] / rounding.linear_rel()[2] - 1.0).abs() < 0.3);
}

/// The analysis-window allowance of the free periods: on the first and the last 80 % of the same
/// runs the free lines are found again within one Fourier resolution 2π/T of the shorter window
/// (the same line, not a neighbour), the allowance is the larger relative change of the two, and
/// every tab:freqlib cell carries it.
#[test]
fn free_periods_carry_their_measured_analysis_window_allowance() {
    use janus_epimetheus::paper::rotation::free_period_window::WINDOW_SHARE;
    let s = section();
    let setup = RotationSetup::default();
    let resolution_rad_per_day = 2.0 * std::f64::consts::PI / (WINDOW_SHARE * setup.free_run_days);
    for (b, run) in s.runs.iter().enumerate() {
        let window = &run.free_period_window;
        for (m, mode) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
            let whole = run.free.modes[m].period_days;
            let frequency = |t: f64| 2.0 * std::f64::consts::PI / t;
            for shifted in [window.early_days[m], window.late_days[m]] {
                let shift = (frequency(shifted) - frequency(whole)).abs();
                println!(
                    "{} {mode}: {shifted:.6} d against {whole:.6} d, {:.3} of a resolution",
                    run.body.name(),
                    shift / resolution_rad_per_day
                );
                assert!(
                    shift < resolution_rad_per_day,
                    "{:?} {mode}: {window:?}",
                    run.body
                );
            }
            let change = |t: f64| (t / whole - 1.0).abs();
            let expected = change(window.early_days[m]).max(change(window.late_days[m]));
            assert_eq!(window.allowance_rel[m], expected);
            let key = format!("tab:freqlib/{mode}/{}", run.body.name());
            assert_eq!(
                common::regenerated(&s.artifacts, &key).analysis_window_rel,
                Some(expected)
            );
            assert_eq!(s.rotation.bodies[b].free_periods_window_rel[m], expected);
        }
    }
}

#[test]
fn mean_motions_between_swaps() {
    // Each within 0.03 rad/y.
    for key in [
        "tab:meanmotion/Janus/1998.5-2001.7",
        "tab:meanmotion/Janus/2002.5-2005.7",
        "tab:meanmotion/Epimetheus/1998.5-2001.7",
        "tab:meanmotion/Epimetheus/2002.5-2005.7",
    ] {
        let (v, target) = (value(key), published(key));
        println!("{key}: {v:.5}");
        assert!((v - target).abs() <= 0.03, "{key} = {v}");
    }
    // Momentum exchange at the swap: the two mean motions move in opposite directions, and the
    // mass-weighted change nearly cancels (m_J Δn_J ≈ −m_E Δn_E).
    let p = Parameters::paper_default().unwrap();
    let dj = value("tab:meanmotion/Janus/2002.5-2005.7") - value("tab:meanmotion/Janus/1998.5-2001.7");
    let de =
        value("tab:meanmotion/Epimetheus/2002.5-2005.7") - value("tab:meanmotion/Epimetheus/1998.5-2001.7");
    let (mj, me) = (
        p.satellite(Body::Janus).gm_km3_s2,
        p.satellite(Body::Epimetheus).gm_km3_s2,
    );
    println!(
        "Δn_J = {dj:.4}, Δn_E = {de:.4}, m_J Δn_J / (m_E Δn_E) = {:.4}",
        mj * dj / (me * de)
    );
    assert!(dj * de < 0.0 && ((mj * dj) / (me * de) + 1.0).abs() < 0.05);
}

#[test]
fn tidal_and_latitudinal_librations() {
    within("tab:longijan/1,0,-1/amplitude", 0.05);
    within("tab:longiepi/1,-1,-1/amplitude", 0.10);
    within("tab:longiepi/1,1,-1/amplitude", 0.10);
    within("tab:latijan/1,0,-1/amplitude", 0.10);
    within("tab:latiepi/1,1,-1/amplitude", 0.15);
    // The swap beats of equ:battements2: the λ ± iφ − ϖ pairs have nearly equal moduli.
    for i in 1..=3 {
        let plus = value(&format!("tab:longiepi/1,{i},-1/amplitude")).abs();
        let minus = value(&format!("tab:longiepi/1,-{i},-1/amplitude")).abs();
        assert!((plus / minus - 1.0).abs() < 0.1, "pair {i}: {plus} vs {minus}");
    }
}

#[test]
fn obliquity_physical_librations_and_polar_motion() {
    within("tab:obli2/0,0,0/Janus", 0.10);
    within("tab:obli2/0,0,0/Epimetheus", 0.05);
    within("tab:forlongi/Janus/amplitude_1998.5-2001.7", 0.10);
    within("tab:forlongi/Epimetheus/amplitude_1998.5-2001.7", 0.15);
    within("tab:wobijan/1,0,-1/amplitude", 0.20);
    // Physics: the mean spin removed for γ is the mean motion of the span (synchronous
    // rotation), to the precision of the two fits.
    for body in ["Janus", "Epimetheus"] {
        for span in ["1998.5-2001.7", "2002.5-2005.7"] {
            let spin = value(&format!("text:forlongi/{body}:{span}/mean_spin_rad_per_year"));
            let n = value(&format!("tab:meanmotion/{body}/{span}"));
            assert!((spin - n).abs() < 2e-3, "{body} {span}: spin {spin} vs n {n}");
        }
    }
    // The γ line is the mean anomaly: n − ϖ̇ of the span, within the resolution of 3.2 years.
    let varpi = section().summary.frequency_rad_per_year("varpi_J").unwrap();
    let f = value("tab:forlongi/Janus/frequency_1998.5-2001.7");
    let n = value("tab:meanmotion/Janus/1998.5-2001.7");
    assert!(
        (f - (n - varpi)).abs() < std::f64::consts::PI / 3.2,
        "{f} vs {}",
        n - varpi
    );
}

/// The probe of `tab:err`: the angular momentum tilted by δK at the start leaves the forced
/// solution as it is and adds a free libration of the obliquity, at the free period T_v and of
/// amplitude δK for Janus (the free motion keeps its angular distance from the equilibrium in
/// the linear regime); the error and the excursion of ε grow with it.
#[test]
fn the_free_libration_probe_adds_a_free_line_of_the_tilt_to_the_obliquity() {
    use janus_epimetheus::naff::{analyse, NaffOptions, Signal};
    for run in &section().runs {
        let tilt = run.free_libration_probe.tilt_rad;
        let times: Vec<f64> = run.outputs.iter().map(|o| o.time_days).collect();
        let difference: Vec<f64> = run
            .outputs
            .iter()
            .zip(&run.free_libration_probe.obliquity_rad)
            .map(|(o, probe)| (probe - o.obliquity_rad) / tilt)
            .collect();
        let largest = difference.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let mean = difference.iter().sum::<f64>() / difference.len() as f64;
        // Four years hold 670 free periods: the line is resolved from its neighbours.
        let four_years = (4.0 * 365.25 * 8.0) as usize;
        let spectrum = analyse(
            &Signal::real_at(&times[..four_years], difference[..four_years].to_vec()).unwrap(),
            &NaffOptions {
                max_terms: 3,
                ..NaffOptions::default()
            },
        )
        .unwrap();
        let strongest = spectrum.by_amplitude()[0];
        let period_days = 2.0 * std::f64::consts::PI / strongest.frequency.abs();
        let name = run.body.name();
        let free_period = value(&format!("tab:freqlib/T_v/{name}"));
        println!(
            "{name}: largest |Δε|/δK {largest:.4}, mean {mean:.2e}, strongest line {period_days:.5} d ({:.3} δK) against T_v {free_period:.5} d",
            strongest.modulus()
        );
        assert!(
            mean.abs() < 0.02,
            "{name}: the probe moves the mean obliquity by {mean} δK"
        );
        assert!(
            (period_days / free_period - 1.0).abs() < 5e-3,
            "{name}: strongest line of Δε at {period_days} d, T_v {free_period} d"
        );
        if run.body == Body::Janus {
            assert!((largest - 1.0).abs() < 0.1, "Janus: largest |Δε| {largest} δK");
        }
        for column in ["excursion", "error"] {
            let ours = value(&format!("tab:err/{name}:epsilon/{column}"));
            let with_probe = value(&format!(
                "tab:err/{name}:epsilon/{column}_with_free_libration_probe"
            ));
            assert!(with_probe > ours, "{name} {column}: {with_probe} ≤ {ours}");
        }
    }
}

#[test]
fn bad_settings_are_named_errors() {
    let s = section();
    let params = Parameters::paper_default().unwrap();
    let outside = RotationSetup {
        final_span_days: Some((s.eph.time_days(0) - 10.0, 0.0)),
        ..RotationSetup::default()
    };
    let err = run_body(&params, &s.eph, &s.summary, Body::Janus, &outside, &mut |_, _| {}).unwrap_err();
    assert!(
        matches!(
            err,
            RotationSectionError::Setup {
                setting: "final_span_days",
                ..
            }
        ) && err.to_string().contains("inside the ephemeris span"),
        "{err}"
    );
    let uneven = RotationSetup {
        step_days: 0.007,
        final_span_days: Some((0.0, 100.0)),
        free_run_days: 50.0,
        damping_span_days: 10.0,
        ..RotationSetup::default()
    };
    let err = run_body(&params, &s.eph, &s.summary, Body::Janus, &uneven, &mut |_, _| {}).unwrap_err();
    assert!(err.to_string().contains("does not divide"), "{err}");
    let mut bad = params.clone();
    bad.janus.a_over_mr2 = bad.janus.c_over_mr2 * 1.1;
    let err = run_body(
        &bad,
        &s.eph,
        &s.summary,
        Body::Janus,
        &RotationSetup::default(),
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(err.to_string().contains("Janus"), "{err}");
}
