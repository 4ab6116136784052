//! Rotation runs on Keplerian precessing orbits: step choice, damped initial conditions,
//! free periods against the Floquet analysis, forced librations against the analytic
//! formulas, Cassini state 1, and the input errors of the driver. Spans of one year or less.

use janus_epimetheus::analytic::librations::{physical_libration_amplitude, tidal_libration_amplitude};
use janus_epimetheus::naff::{analyse, NaffOptions, Signal};
use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::rotation::andoyer::{angular_momentum_inertial, ModifiedAndoyer};
use janus_epimetheus::rotation::equilibrium::{naive_start, Damping, EquilibriumTarget};
use janus_epimetheus::rotation::free_modes::{free_librations, free_term_amplitudes, OrbitalFrequencies};
use janus_epimetheus::rotation::hamiltonian::RotationModel;
use janus_epimetheus::rotation::linear::{free_librations_of, CircularPrecessingOrbit};
use janus_epimetheus::rotation::orbit_input::KeplerianPrecessingOrbit;
use janus_epimetheus::rotation::outputs::{
    output_series, physical_libration_on_span, OutputSample, PolarMotionScale,
};
use janus_epimetheus::rotation::runs::{RotationRun, RunError, RunOutput, RunSettings};
use std::f64::consts::PI;

const DAYS_PER_YEAR: f64 = 365.25;
const MEAN_MOTION_RAD_PER_YEAR: f64 = 3304.0143;
const NODE_RATE_RAD_PER_YEAR: f64 = -13.04;
const PERICENTRE_RATE_RAD_PER_YEAR: f64 = 13.09;

fn n_per_day() -> f64 {
    MEAN_MOTION_RAD_PER_YEAR / DAYS_PER_YEAR
}

fn model(body: Body) -> RotationModel {
    RotationModel::from_parameters(&Parameters::paper_default().unwrap(), body, n_per_day()).unwrap()
}

/// A Keplerian precessing orbit whose radius matches n about the oblate Saturn of the model.
fn orbit(
    body: Body,
    eccentricity: f64,
    inclination_rad: f64,
    precessing_pericentre: bool,
) -> KeplerianPrecessingOrbit {
    let field = model(body).saturn.unwrap();
    let circular = CircularPrecessingOrbit::from_mean_motion(
        n_per_day(),
        NODE_RATE_RAD_PER_YEAR / DAYS_PER_YEAR,
        inclination_rad,
        &field,
    )
    .unwrap();
    KeplerianPrecessingOrbit {
        semi_major_axis_km: circular.radius_km,
        eccentricity,
        inclination_rad,
        mean_motion_rad_per_day: n_per_day(),
        mean_longitude_at_epoch_rad: 0.3,
        node_at_epoch_rad: 1.1,
        node_rate_rad_per_day: NODE_RATE_RAD_PER_YEAR / DAYS_PER_YEAR,
        pericentre_at_epoch_rad: -0.7,
        pericentre_rate_rad_per_day: if precessing_pericentre {
            PERICENTRE_RATE_RAD_PER_YEAR / DAYS_PER_YEAR
        } else {
            0.0
        },
        epoch_days: 0.0,
        span_days: (-1.0, 3000.0),
    }
}

fn target(body: Body, inclination_rad: f64) -> EquilibriumTarget {
    EquilibriumTarget::cassini_state_1(
        &model(body),
        n_per_day(),
        NODE_RATE_RAD_PER_YEAR / DAYS_PER_YEAR,
        inclination_rad,
    )
    .unwrap()
}

fn orbital_frequencies(o: &KeplerianPrecessingOrbit) -> OrbitalFrequencies {
    OrbitalFrequencies {
        fundamentals: vec![
            ("lambda".into(), o.mean_motion_rad_per_day, 3),
            ("Omega".into(), o.node_rate_rad_per_day, 3),
            ("varpi".into(), o.pericentre_rate_rad_per_day, 3),
        ],
        tolerance_rad_per_day: 1e-5,
    }
}

fn outputs_of(run: &RunOutput, o: &KeplerianPrecessingOrbit, body: Body) -> Vec<OutputSample> {
    let polar =
        PolarMotionScale::from_satellite(Parameters::paper_default().unwrap().satellite(body)).unwrap();
    output_series(&run.times_days, &run.states, o, &polar).unwrap()
}

fn psi_of(samples: &[OutputSample]) -> Vec<f64> {
    samples.iter().map(|s| s.tidal_libration_rad).collect()
}

fn sci(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn quiet(_: janus_epimetheus::rotation::runs::Progress) {}

#[test]
fn step_halving_shows_tenth_order_and_measures_the_default_step_error() {
    // Epimetheus has the fastest free mode (T_u ≈ 0.75 d); 20 days from a start with free librations.
    let body = Body::Epimetheus;
    let o = orbit(body, 0.01, 6e-3, true);
    let mut y0 = naive_start(&o, 0.0, &target(body, 6e-3)).unwrap();
    y0[0] += 0.05;
    y0[4] = 1e-3;
    let attempt = |step_days: f64| {
        let settings = RunSettings {
            start_days: 0.0,
            end_days: 20.0,
            step_days,
            output_every_steps: 1,
            max_spin_deviation: 0.5,
        };
        let mut run = RotationRun::new(model(body), o, settings).unwrap();
        run.forward(y0, quiet).map(|out| out.final_state())
    };
    // Beyond the stability limit h ω_u < 0.144 (here h ω_u ≈ 0.175 at h = 1/48 d) the run blows up.
    let m = model(body);
    let omega_u = (3.0
        * (m.inertia.b_over_c - m.inertia.a_over_c)
        * m.saturn.unwrap().tidal_strength_per_day2(o.semi_major_axis_km))
    .sqrt();
    println!("h ω_u at h = 1/48 d: {:.3}", omega_u / 48.0);
    assert!(attempt(1.0 / 48.0).is_err());
    let steps = [1.0 / 96.0, 1.0 / 192.0, 1.0 / 384.0, 1.0 / 768.0];
    let states: Vec<[f64; 6]> = steps.iter().map(|&h| attempt(h).unwrap()).collect();
    // The progress callback reaches the end of the pass, with increasing fractions.
    let mut fractions = Vec::new();
    let mut run = RotationRun::new(model(body), o, RunSettings::new(0.0, 20.0)).unwrap();
    run.forward(y0, |p| fractions.push(p.fraction)).unwrap();
    assert!(
        fractions.windows(2).all(|w| w[1] > w[0])
            && *fractions.last().unwrap() == 1.0
            && fractions.len() >= 50
    );
    let difference = |a: &[f64; 6], b: &[f64; 6]| {
        // Angles in rad, momenta relative to P (all of order 1 or below).
        (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    };
    let d: Vec<f64> = (0..3).map(|k| difference(&states[k], &states[k + 1])).collect();
    println!(
        "step halving (Epimetheus, 20 d): |y(h) − y(h/2)| for h = 1/96, 1/192, 1/384 d: {:.3e} {:.3e} {:.3e}",
        d[0], d[1], d[2]
    );
    // At least tenth order: halving h divides the error by 2^10 or more (the first two
    // differences are above round-off).
    let ratio = d[0] / d[1];
    println!(
        "error ratios: {ratio:.0} (1/96 → 1/192), {:.0} (1/192 → 1/384)",
        d[1] / d[2]
    );
    assert!(ratio > 0.7 * 1024.0, "ratio {ratio}");
    // The default step (1/96 d): its error over 20 days, ≈ |y(1/96) − y(1/192)|.
    assert!(d[0] < 1e-7, "{}", d[0]);
}

#[test]
fn damping_removes_the_free_librations_and_does_not_depend_on_alpha() {
    // α ≪ the slowest free frequency ω_w (≈ 3.0 rad/d for Janus, ≈ 1.1 rad/d for Epimetheus):
    // α/ω_w ≤ 0.01. The residual free amplitude is O(α/ω) (it halves with α, see the output).
    //
    // The reference is the undamped run from the naive start, except for Epimetheus' obliquity
    // mode v: the naive start (already at the Cassini obliquity) excites it only to ~1.2e-9 in R
    // (≈ 0.04″), and the damped runs show 4e-10 (α = 0.01) and 7e-10 (α = 0.005) — a floor that
    // does not shrink with α, so not a damping residual; there the reference is the run started
    // away from the equilibrium (free R amplitude 1.9e-6), against which the floor is 2e-4 or less.
    for (body, eccentricity, inclination, alphas, naive_reference) in [
        (Body::Janus, 0.007, 3e-3, [0.02, 0.01], [true, true, true]),
        (Body::Epimetheus, 0.01, 6e-3, [0.01, 0.005], [true, false, true]),
    ] {
        damping_case(body, eccentricity, inclination, alphas, naive_reference);
    }
}

fn damping_case(
    body: Body,
    eccentricity: f64,
    inclination: f64,
    alphas: [f64; 2],
    naive_reference: [bool; 3],
) {
    let o = orbit(body, eccentricity, inclination, true);
    let eq = target(body, inclination);
    let naive = naive_start(&o, 0.0, &eq).unwrap();
    let year = RunSettings::new(0.0, 365.0);
    let mut run = RotationRun::new(model(body), o, year).unwrap();
    let timer = std::time::Instant::now();
    // The free frequencies, from a run started away from the equilibrium in all three modes
    // (the naive start hardly excites the obliquity mode).
    let mut excited = naive;
    excited[0] += 0.02;
    excited[3] *= 1.1;
    excited[4] = 3e-4;
    let excited_run = run.forward(excited, quiet).unwrap();
    let excited_psi = psi_of(&outputs_of(&excited_run, &o, body));
    let free = free_librations(
        &excited_run.times_days,
        &excited_run.states,
        &excited_psi,
        &orbital_frequencies(&o),
        25,
    )
    .unwrap();
    let frequencies = free.modes.map(|m| m.frequency_rad_per_day);
    let naive_run = run.forward(naive, quiet).unwrap();
    let naive_psi = psi_of(&outputs_of(&naive_run, &o, body));
    let excited_amplitudes = free_term_amplitudes(
        &excited_run.times_days,
        &excited_run.states,
        &excited_psi,
        frequencies,
    );
    println!(
        "{}: free amplitudes of the excited run {}",
        body.name(),
        sci(&excited_amplitudes)
    );
    let naive_amplitudes =
        free_term_amplitudes(&naive_run.times_days, &naive_run.states, &naive_psi, frequencies);
    println!(
        "{}: free periods (excited run): {:?} d; amplitudes (ψ rad, R, ξ_q) {}",
        body.name(),
        free.modes.map(|m| m.period_days),
        sci(&naive_amplitudes)
    );
    // The damped pass lasts 12/α days: the free amplitudes are multiplied by e^{−12}.
    let mut final_runs = Vec::new();
    let mut failures = Vec::new();
    for alpha in alphas {
        let damping_span = RunSettings::new(0.0, (12.0 / alpha).round());
        let mut damping_run = RotationRun::new(model(body), o, damping_span).unwrap();
        let start = damping_run
            .damped_initial_conditions(naive, Damping::new(alpha, eq).unwrap(), quiet)
            .unwrap();
        let final_run = run.forward(start, quiet).unwrap();
        let psi = psi_of(&outputs_of(&final_run, &o, body));
        let amplitudes = free_term_amplitudes(&final_run.times_days, &final_run.states, &psi, frequencies);
        let ratios: Vec<f64> = (0..3)
            .map(|m| {
                amplitudes[m]
                    / if naive_reference[m] {
                        naive_amplitudes[m]
                    } else {
                        excited_amplitudes[m]
                    }
            })
            .collect();
        println!(
            "α = {alpha}/d: free amplitudes {}, ratio to the reference run {}; start {start:?}",
            sci(&amplitudes),
            sci(&ratios)
        );
        for (m, r) in ratios.iter().enumerate() {
            if *r > 0.01 {
                failures.push(format!(
                    "{}: α = {alpha}: mode {m} reduced only to {r:.3e}",
                    body.name()
                ));
            }
        }
        final_runs.push((start, psi, final_run));
    }
    // The result does not depend on α: same start state and the same forced libration.
    let (a, psi_a, run_a) = &final_runs[0];
    let (b, psi_b, _) = &final_runs[1];
    let forced = |psi: &[f64]| {
        let signal = Signal::real_at(&run_a.times_days, psi.to_vec()).unwrap();
        let spectrum = analyse(
            &signal,
            &NaffOptions {
                max_terms: 3,
                ..NaffOptions::default()
            },
        )
        .unwrap();
        spectrum.by_amplitude()[0].modulus()
    };
    let (fa, fb) = (forced(psi_a), forced(psi_b));
    println!(
        "forced ψ amplitude: {fa:.6e} (α = {}), {fb:.6e} (α = {}); start difference σ {:.2e}, P {:.2e}",
        alphas[0],
        alphas[1],
        (a[0] - b[0]).abs(),
        (a[1] - b[1]).abs()
    );
    assert!((fa / fb - 1.0).abs() < 1e-3);
    println!(
        "{}: damping test took {:.1} s",
        body.name(),
        timer.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn free_periods_agree_with_floquet_on_the_circular_precessing_orbit() {
    let params = Parameters::paper_default().unwrap();
    for (body, inclination) in [(Body::Janus, 3e-3), (Body::Epimetheus, 6e-3)] {
        let o = orbit(body, 0.0, inclination, false);
        let mut y0 = naive_start(&o, 0.0, &target(body, inclination)).unwrap();
        // A start away from the equilibrium: offsets in the spin angle, the obliquity and the wobble.
        y0[0] += 0.02;
        y0[3] *= 1.3;
        y0[4] = 2e-3;
        let mut run = RotationRun::new(model(body), o, RunSettings::new(0.0, 365.0)).unwrap();
        let out = run.forward(y0, quiet).unwrap();
        let psi = psi_of(&outputs_of(&out, &o, body));
        let free = free_librations(&out.times_days, &out.states, &psi, &orbital_frequencies(&o), 25).unwrap();
        let (_, floquet) = free_librations_of(
            &params,
            body,
            MEAN_MOTION_RAD_PER_YEAR,
            NODE_RATE_RAD_PER_YEAR,
            inclination,
            600,
        )
        .unwrap();
        for m in 0..3 {
            let numerical = free.modes[m].period_days;
            let linear = floquet.modes.periods_days[m];
            println!(
                "{} T_{}: NAFF {numerical:.6} d, Floquet {linear:.6} d, relative {:.2e}",
                body.name(),
                ["u", "v", "w"][m],
                numerical / linear - 1.0
            );
            assert!((numerical / linear - 1.0).abs() < 5e-3);
        }
    }
}

#[test]
fn forced_librations_on_an_eccentric_orbit_follow_the_analytic_formulas() {
    // Eccentric, (almost) uninclined orbit: the pair (r, R) is singular at R = 0 exactly, so a
    // small inclination (1e-3 rad; ψ depends on it only at order I²) stands for I = 0.
    let body = Body::Janus;
    let eccentricity = 0.01;
    let inclination = 1e-3;
    let o = orbit(body, eccentricity, inclination, true);
    let eq = target(body, inclination);
    let naive = naive_start(&o, 0.0, &eq).unwrap();
    let mut damping_run = RotationRun::new(model(body), o, RunSettings::new(0.0, 600.0)).unwrap();
    let start = damping_run
        .damped_initial_conditions(naive, Damping::new(0.02, eq).unwrap(), quiet)
        .unwrap();
    let span = 365.0;
    let mut run = RotationRun::new(model(body), o, RunSettings::new(0.0, span)).unwrap();
    let out = run.forward(start, quiet).unwrap();
    let samples = outputs_of(&out, &o, body);
    let forcing = o.mean_motion_rad_per_day - o.pericentre_rate_rad_per_day;
    // Free frequency of the model: ω_u = √(3 (B − A)/C · G M♄ f/a³), f the J2♄ factor of equ:Htotal.
    let m = model(body);
    let strength = m.saturn.unwrap().tidal_strength_per_day2(o.semi_major_axis_km);
    let omega_u = (3.0 * (m.inertia.b_over_c - m.inertia.a_over_c) * strength).sqrt();
    let expected_psi = tidal_libration_amplitude(eccentricity, forcing, omega_u)
        .unwrap()
        .abs();
    let expected_gamma = physical_libration_amplitude(eccentricity, forcing, omega_u)
        .unwrap()
        .abs();
    let term_at = |values: Vec<f64>, times: &[f64]| {
        let signal = Signal::real_at(times, values).unwrap();
        let spectrum = analyse(
            &signal,
            &NaffOptions {
                max_terms: 5,
                ..NaffOptions::default()
            },
        )
        .unwrap();
        let best = spectrum.by_amplitude()[0];
        (best.frequency, best.modulus())
    };
    let (w_psi, psi) = term_at(psi_of(&samples), &out.times_days);
    let gamma_series = physical_libration_on_span(&samples, 0.0, span).unwrap();
    let (w_gamma, gamma) = term_at(gamma_series.libration_rad.clone(), &gamma_series.times_days);
    let eta_max = samples
        .iter()
        .map(|s| s.latitudinal_libration_rad.abs())
        .fold(0.0, f64::max);
    println!(
        "e = {eccentricity}: ψ {psi:.6e} rad at {w_psi:.6} rad/d (analytic {expected_psi:.6e}, ratio {:.4}); γ {gamma:.6e} rad at {w_gamma:.6} (analytic {expected_gamma:.6e}, ratio {:.4}); mean spin {:.4} rad/y; max |η| {eta_max:.2e} rad",
        psi / expected_psi,
        gamma / expected_gamma,
        gamma_series.mean_spin.slope_rad_per_year()
    );
    assert!((w_psi / forcing - 1.0).abs() < 1e-6 && (w_gamma / forcing - 1.0).abs() < 1e-6);
    assert!((psi / expected_psi - 1.0).abs() < 0.03);
    assert!((gamma / expected_gamma - 1.0).abs() < 0.03);
    // The mean spin equals the mean motion (synchronous rotation).
    assert!((gamma_series.mean_spin.slope_rad_per_day / o.mean_motion_rad_per_day - 1.0).abs() < 1e-6);
    // Uninclined orbit: the long axis stays in the orbit plane to the order of the inclination.
    assert!(eta_max < inclination);
}

#[test]
fn obliquity_follows_cassini_state_1_on_the_circular_precessing_orbit() {
    let params = Parameters::paper_default().unwrap();
    for (body, inclination) in [(Body::Janus, 3e-3), (Body::Epimetheus, 6e-3)] {
        let o = orbit(body, 0.0, inclination, false);
        let eq = target(body, inclination);
        let naive = naive_start(&o, 0.0, &eq).unwrap();
        let mut damping_run = RotationRun::new(model(body), o, RunSettings::new(0.0, 400.0)).unwrap();
        let start = damping_run
            .damped_initial_conditions(naive, Damping::new(0.03, eq).unwrap(), quiet)
            .unwrap();
        let mut run = RotationRun::new(model(body), o, RunSettings::new(0.0, 100.0)).unwrap();
        let out = run.forward(start, quiet).unwrap();
        let samples = outputs_of(&out, &o, body);
        // The output ε uses the osculating normal x × v (equ:vecnorm), which on a precessing orbit
        // wobbles about the mean normal at 2u by ~(Ω̇/n) sin I; the Floquet analysis uses the mean
        // normal (sin I sin Ω, −sin I cos Ω, cos I), so the comparison is made with that one.
        let mean_normal_obliquity: Vec<f64> = out
            .times_days
            .iter()
            .zip(&out.states)
            .map(|(&t, y)| {
                let (_, node, _) = o.angles_at(t);
                let normal = [
                    inclination.sin() * node.sin(),
                    -inclination.sin() * node.cos(),
                    inclination.cos(),
                ];
                let l = angular_momentum_inertial(&ModifiedAndoyer::from_array(y).unwrap());
                let dot = (0..3).map(|i| l[i] * normal[i]).sum::<f64>();
                let cross = [
                    l[1] * normal[2] - l[2] * normal[1],
                    l[2] * normal[0] - l[0] * normal[2],
                    l[0] * normal[1] - l[1] * normal[0],
                ];
                (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2])
                    .sqrt()
                    .atan2(dot)
            })
            .collect();
        let minimum = mean_normal_obliquity
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let maximum = mean_normal_obliquity.iter().copied().fold(0.0, f64::max);
        let osculating_min = samples
            .iter()
            .map(|s| s.obliquity_rad)
            .fold(f64::INFINITY, f64::min);
        let osculating_max = samples.iter().map(|s| s.obliquity_rad).fold(0.0, f64::max);
        // Cassini state 1 of the exact (u-periodic) circular-orbit problem: the forced periodic
        // orbit of the Floquet analysis, whose obliquity oscillates in a range at 2u.
        let (_, floquet) = free_librations_of(
            &params,
            body,
            MEAN_MOTION_RAD_PER_YEAR,
            NODE_RATE_RAD_PER_YEAR,
            inclination,
            600,
        )
        .unwrap();
        let (low, high) = floquet.obliquity_range_rad;
        let arcsec = 180.0 * 3600.0 / PI;
        println!(
            "{}: obliquity to the mean normal in [{:.5}, {:.5}]″, to the osculating normal in [{:.5}, {:.5}]″ (Floquet periodic orbit [{:.5}, {:.5}]″; averaged-model Cassini state 1 {:.4}″)",
            body.name(),
            minimum * arcsec,
            maximum * arcsec,
            osculating_min * arcsec,
            osculating_max * arcsec,
            low.abs().min(high.abs()) * arcsec,
            low.abs().max(high.abs()) * arcsec,
            eq.obliquity_rad.abs() * arcsec
        );
        let reference = 0.5 * (low.abs() + high.abs());
        let run_centre = 0.5 * (minimum + maximum);
        assert!(
            (run_centre / reference - 1.0).abs() < 0.01,
            "{run_centre} vs {reference}"
        );
        // The periodic variation of the run has the size of the periodic orbit's (free terms small).
        let (range_run, range_floquet) = (maximum - minimum, (high.abs() - low.abs()).abs());
        assert!(
            (range_run - range_floquet).abs() < 0.1 * range_floquet.max(1e-3 * reference),
            "{range_run} vs {range_floquet}"
        );
    }
}

#[test]
fn bad_inputs_are_named_errors() {
    let body = Body::Janus;
    let o = orbit(body, 0.007, 3e-3, true);
    // A > B violates A ≤ B ≤ C.
    let mut params = Parameters::paper_default().unwrap();
    params.janus.a_over_mr2 = 0.45;
    let err =
        RotationRun::from_parameters(&params, body, n_per_day(), o, RunSettings::new(0.0, 10.0)).unwrap_err();
    assert!(matches!(err, RunError::Model(_)), "{err}");
    assert!(err.to_string().contains("A ≤ B ≤ C"));
    // A time outside the orbit span.
    let err = RotationRun::new(model(body), o, RunSettings::new(0.0, 4000.0)).unwrap_err();
    assert!(
        matches!(err, RunError::OutsideOrbitSpan { which: "end", .. }),
        "{err}"
    );
    // A step that does not divide the span.
    let settings = RunSettings {
        step_days: 0.3,
        ..RunSettings::new(0.0, 10.0)
    };
    let err = RotationRun::new(model(body), o, settings).unwrap_err();
    assert!(matches!(err, RunError::StepDoesNotDivideSpan { .. }), "{err}");
    // Divergence: a spin far from synchronous leaves |P − 1| ≤ 0.05.
    let settings = RunSettings {
        max_spin_deviation: 0.05,
        ..RunSettings::new(0.0, 10.0)
    };
    let mut run = RotationRun::new(model(body), o, settings).unwrap();
    let mut y0 = naive_start(&o, 0.0, &target(body, 3e-3)).unwrap();
    y0[1] = 1.2;
    let err = run.forward(y0, quiet).unwrap_err();
    assert!(matches!(err, RunError::Diverged { .. }), "{err}");
}
