//! The paper layer of the analytical validations (`tab:lescassini`,
//! `tab:companafrek`, `tab:compamplibra`), the discussion (`tab:uncert`, `tab:compobserv`,
//! `fig:errepime`) and the Laplace-plane appendix (`tab:lapla`, `text:laplace`), checked three ways:
//!
//! * the targets reached with the orbital inputs regenerated from the built-in ephemeris
//!   (built once per test binary);
//! * the arithmetic of each formula checked with the paper's own printed inputs (printed α/Ω̇,
//!   I, e, numerical T_u), which is where the printed digits must come back exactly;
//! * physics: the optical-libration identity, the resonance pole of `fig:errepime`, the n/4
//!   between the two Laplace-plane conventions, the J2 shortening of the linearised T_u, and the
//!   numerical columns filled from a hand-built rotation summary.

use janus_epimetheus::analytic::cassini::{cassini_states, critical_precession_ratio};
use janus_epimetheus::analytic::librations::{
    frequency_rad_per_year, physical_libration_amplitude, tidal_libration_amplitude,
};
use janus_epimetheus::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use janus_epimetheus::ephemeris::EphemerisConfig;
use janus_epimetheus::key::KeyPrefix;
use janus_epimetheus::paper::artifact::Artifact;
use janus_epimetheus::paper::discussion::{
    discussion_artifacts, model_physical_libration_rad, propagated_uncertainties, propagated_uncertainty_of,
};
use janus_epimetheus::paper::laplace_plane::{laplace_plane_artifacts, laplace_plane_budgets};
use janus_epimetheus::paper::orbital_motion::orbital_motion_artifacts;
use janus_epimetheus::paper::rotation::{BodyRotationSummary, RotationSummary};
use janus_epimetheus::paper::validations::{
    free_periods_of, libration_amplitudes_of, validation_artifacts, BodyOrbitInputs, OrbitInputs,
};
use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::rotation::hamiltonian::RotationModel;
use janus_epimetheus::rotation::linear::CircularPrecessingOrbit;
use janus_epimetheus::units::{ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The orbital inputs regenerated from the built-in ephemeris (3-hour samples, ≈ 15 s).
fn regenerated_orbits() -> &'static OrbitInputs {
    static ORBITS: OnceLock<OrbitInputs> = OnceLock::new();
    ORBITS.get_or_init(|| {
        let params = Parameters::paper_default().unwrap();
        let init = committed_initial_elements().unwrap();
        let config = EphemerisConfig {
            output_step_days: 3.0 / 24.0,
            steps_per_output: 12,
            ..Default::default()
        };
        let (eph, _, model) = builtin_ephemeris(&params, &init, &config).unwrap();
        let (_, summary) = orbital_motion_artifacts(&eph, &model, 1, &Default::default()).unwrap();
        let orbits = OrbitInputs::from_orbital_summary(&summary).unwrap();
        println!("regenerated orbital inputs: {orbits:?}");
        orbits
    })
}

mod common;
use common::{key_of, published_in as printed, published_set, regenerated_in as value};

fn is_owed(arts: &[Artifact], key: &str) -> bool {
    let key = key_of(key);
    arts.iter()
        .flat_map(|a| a.missing.iter())
        .any(|m| m.key_prefix.matches(&key))
}

/// |ours/theirs − 1|, printed.
fn rel(label: &str, ours: f64, theirs: f64) -> f64 {
    let r = ours / theirs - 1.0;
    println!("{label}: {ours:.7} vs printed {theirs:.7} (rel {r:+.3e})");
    r.abs()
}

/// The paper's own orbital inputs (printed results of its section 2), for the arithmetic checks.
fn papers_orbit(body: Body) -> BodyOrbitInputs {
    let (name, node, pericentre) = match body {
        Body::Janus => ("Janus", "Omega_J", "varpi_J"),
        Body::Epimetheus => ("Epimetheus", "Omega_E", "varpi_E"),
    };
    BodyOrbitInputs {
        mean_motion_rad_per_year: printed("tab:propmod/lambda/frequency", "rad/y"),
        node_rate_rad_per_year: printed(&format!("tab:propmod/{node}/frequency"), "rad/y"),
        pericentre_rate_rad_per_year: printed(&format!("tab:propmod/{pericentre}/frequency"), "rad/y"),
        inclination_rad: printed(&format!("text:drift/{name}:I/value_at_J2000"), "rad"),
        eccentricity: printed(&format!("text:drift/{name}:e/value_at_J2000"), "1"),
        semi_major_axis_km: printed("tab:smajan/0,0,0/amplitude", "km"),
    }
}

const NOT_AVAILABLE: &str = "rotation results withheld by the test";

/// The error that stands for rotation results the test withholds.
fn withheld() -> std::io::Error {
    std::io::Error::other(NOT_AVAILABLE)
}

#[test]
fn analytic_targets_reached_with_the_regenerated_orbit() {
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let arts = validation_artifacts(&params, orbits, Err(&withheld())).unwrap();
    for b in ["Janus", "Epimetheus"] {
        let k = |row: &str| format!("tab:lescassini/{row}/{b}");
        assert!(
            rel(
                &k("alpha"),
                value(&arts, &k("alpha"), "y^-1"),
                printed(&k("alpha"), "y^-1")
            ) < 3e-3
        );
        assert!(
            rel(
                &k("alpha_over_Omegadot"),
                value(&arts, &k("alpha_over_Omegadot"), "1"),
                printed(&k("alpha_over_Omegadot"), "1")
            ) < 3e-3
        );
        let state3 = value(&arts, &k("Cassini State 3"), "deg") - printed(&k("Cassini State 3"), "deg");
        assert!(state3.abs() < 5e-4, "{b} state 3 off by {state3}°");
        let k = |row: &str, column: &str| format!("tab:companafrek/{b}:{row}/{column}");
        let key = k("T_u", "Analytical 1");
        assert!(rel(&key, value(&arts, &key, "d"), printed(&key, "d")) < 1e-3);
        let key = k("T_v", "Analytical 1");
        assert!(rel(&key, value(&arts, &key, "d"), printed(&key, "d")) < 5e-3);
    }
    for row in ["gamma", "psi"] {
        let key = format!("tab:compamplibra/Janus:{row}/Analytical 2");
        assert!(rel(&key, value(&arts, &key, "deg"), printed(&key, "deg")) < 5e-3);
    }
    // The cells that miss their tolerance, with their cause verified: ε1 and the critical ratio
    // follow I, the Epimetheus librations follow e (γ, ψ ∝ e). Rescaled by the paper's I or e
    // they come back within the target.
    for (body, b) in [(Body::Janus, "Janus"), (Body::Epimetheus, "Epimetheus")] {
        let ours = orbits.body(body);
        let theirs = papers_orbit(body);
        let key = format!("tab:lescassini/Cassini State 1/{b}");
        let eps1 = value(&arts, &key, "arcsec");
        rel(&format!("{key} (regenerated I)"), eps1, printed(&key, "arcsec"));
        assert!(
            rel(
                &format!("{key} × I_paper/I_ours"),
                eps1 * theirs.inclination_rad / ours.inclination_rad,
                printed(&key, "arcsec")
            ) < 5e-3
        );
    }
    let key = "tab:compamplibra/Epimetheus:gamma/Analytical 2";
    let e_ratio = papers_orbit(Body::Epimetheus).eccentricity / orbits.body(Body::Epimetheus).eccentricity;
    rel(key, value(&arts, key, "deg"), printed(key, "deg"));
    assert!(
        rel(
            &format!("{key} × e_paper/e_ours"),
            value(&arts, key, "deg") * e_ratio,
            printed(key, "deg")
        ) < 5e-3
    );
    // Numerical cells are owed, analytical ones are all there.
    for key in [
        "tab:lescassini/Numerical simulations/Janus",
        "tab:companafrek/Epimetheus:T_w/Numerical",
        "tab:compamplibra/Janus:gamma/Analytical 1",
    ] {
        assert!(is_owed(&arts, key), "{key} should be owed");
    }
    let reasons: Vec<&str> = arts
        .iter()
        .flat_map(|a| a.missing.iter())
        .map(|m| m.reason.as_str())
        .collect();
    assert!(reasons.iter().all(|r| r.contains(NOT_AVAILABLE)));
}

#[test]
fn uncertainty_targets_reached_with_the_regenerated_orbit() {
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let [janus, epimetheus] = propagated_uncertainties(&params, orbits).unwrap();
    let bars = |key: &str| {
        let p = published_set().get(&key_of(key)).unwrap();
        (p.sigma.or(p.plus).unwrap(), p.sigma.or(p.minus).unwrap())
    };
    for (label, interval, scale, unit) in [
        ("gamma", janus.gamma_rad, DEG_PER_RAD, "deg"),
        ("psi", janus.psi_rad, DEG_PER_RAD, "deg"),
    ] {
        let key = format!("tab:uncert/{label}/Janus");
        assert!(rel(&key, interval.value * scale, printed(&key, unit)) < 0.02);
        let (plus, minus) = bars(&key);
        assert!(rel(&format!("{key} +bar"), interval.plus() * scale, plus) < 0.10);
        assert!(rel(&format!("{key} −bar"), interval.minus() * scale, minus) < 0.10);
    }
    // Epimetheus: the bars are reached; the central values carry our e (2 % above the paper's).
    for (label, interval) in [("gamma", epimetheus.gamma_rad), ("psi", epimetheus.psi_rad)] {
        let key = format!("tab:uncert/{label}/Epimetheus");
        rel(&key, interval.value * DEG_PER_RAD, printed(&key, "deg"));
        let (plus, minus) = bars(&key);
        assert!(rel(&format!("{key} +bar"), interval.plus() * DEG_PER_RAD, plus) < 0.10);
        assert!(rel(&format!("{key} −bar"), interval.minus() * DEG_PER_RAD, minus) < 0.10);
    }
    // (C − A)/C of equ:cma for Janus: 0.234 printed in the text (not a keyed value).
    let ellipsoid = janus.c_minus_a_over_c_ellipsoid.interval;
    println!(
        "(C−A)/C: ellipsoid {:.5} [{:.5}, {:.5}], model {:.5}",
        ellipsoid.value, ellipsoid.lower, ellipsoid.upper, janus.c_minus_a_over_c_model
    );
    assert!((ellipsoid.value / 0.234 - 1.0).abs() < 0.02);
    // The printed bars +0.032 −0.025 are the box extremes about the moments' value.
    assert!(
        rel(
            "(C−A)/C +bar about the model",
            ellipsoid.upper - janus.c_minus_a_over_c_model,
            0.032
        ) < 0.10
    );
    assert!(
        rel(
            "(C−A)/C −bar about the model",
            janus.c_minus_a_over_c_model - ellipsoid.lower,
            0.025
        ) < 0.10
    );
    let eps = janus.mean_obliquity_rad.unwrap();
    let (plus, minus) = bars("tab:uncert/Mean obliquity/Janus");
    rel(
        "tab:uncert/Mean obliquity/Janus",
        eps.value * ARCSEC_PER_RAD,
        printed("tab:uncert/Mean obliquity/Janus", "arcsec"),
    );
    assert!(rel("mean obliquity +bar", eps.plus() * ARCSEC_PER_RAD, plus) < 0.10);
    assert!(rel("mean obliquity −bar", eps.minus() * ARCSEC_PER_RAD, minus) < 0.10);
    assert!(epimetheus.mean_obliquity_rad.is_none());
}

#[test]
fn laplace_plane_targets_reached_with_the_regenerated_orbit() {
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let arts = laplace_plane_artifacts(&params, orbits).unwrap();
    let mut names: Vec<String> = params.laplace.perturber.iter().map(|p| p.name.clone()).collect();
    names.push("Saturn".into());
    for name in &names {
        let key = format!("tab:lapla/{name}/omega");
        assert!(rel(&key, value(&arts, &key, "unprinted"), printed(&key, "unprinted")) < 0.02);
    }
    let budgets = laplace_plane_budgets(&params, orbits.body(Body::Janus)).unwrap();
    let i0 = printed("text:laplace/i0/upper_bound_rad", "rad");
    assert!(
        rel(
            "i0 bound, as-printed convention",
            budgets.as_printed.inclination_bound_rad,
            i0
        ) < 0.05
    );
    // The keyed bound is the consistent one, and the report says both.
    let keyed = value(&arts, "text:laplace/i0/upper_bound_rad", "rad");
    assert_eq!(keyed, budgets.consistent.inclination_bound_rad);
    println!(
        "i0 bound: consistent {keyed:.4e} rad, as printed {:.4e} rad",
        budgets.as_printed.inclination_bound_rad
    );
    let reason = arts[1].values[0]
        .explanation
        .as_ref()
        .map(|e| e.text.as_str())
        .unwrap();
    assert!(
        reason.contains(&format!("{keyed:.3e}"))
            && reason.contains(&format!("{:.3e}", budgets.as_printed.inclination_bound_rad))
    );
    // Janus' inclination dominates the consistent bound (Saturn's equator is a fair reference).
    assert!(orbits.body(Body::Janus).inclination_rad > 100.0 * keyed);
}

#[test]
fn cassini_arithmetic_reproduces_the_printed_digits_with_the_papers_inputs() {
    // Inputs: the printed α/Ω̇ and the printed I at J2000; outputs to the printed digits.
    for (body, b) in [(Body::Janus, "Janus"), (Body::Epimetheus, "Epimetheus")] {
        let k = |row: &str| format!("tab:lescassini/{row}/{b}");
        let ratio = printed(&k("alpha_over_Omegadot"), "1");
        let inclination = papers_orbit(body).inclination_rad;
        let states = cassini_states(ratio, inclination).unwrap();
        let round = |x: f64, decimals: i32| (x * 10f64.powi(decimals)).round() / 10f64.powi(decimals);
        let crit = -critical_precession_ratio(inclination).unwrap();
        println!("{b}: crit {crit:.5}, states {:?}", states.labelled());
        assert_eq!(round(crit, 3), printed(&k("alpha_over_Omegadot_crit"), "1"));
        assert_eq!(
            round(states.state2_rad * DEG_PER_RAD, 3),
            printed(&k("Cassini State 2"), "deg")
        );
        assert_eq!(
            round(states.state3_rad.rem_euclid(2.0 * PI) * DEG_PER_RAD, 3),
            printed(&k("Cassini State 3"), "deg")
        );
        assert_eq!(
            round(states.state4_rad.unwrap() * DEG_PER_RAD, 3),
            printed(&k("Cassini State 4"), "deg")
        );
        assert!(
            rel(
                &k("Cassini State 1"),
                states.state1_rad.unwrap() * ARCSEC_PER_RAD,
                printed(&k("Cassini State 1"), "arcsec")
            ) < 5e-4
        );
    }
}

#[test]
fn libration_arithmetic_reproduces_the_printed_digits_with_the_papers_inputs() {
    let params = Parameters::paper_default().unwrap();
    for (body, b) in [(Body::Janus, "Janus"), (Body::Epimetheus, "Epimetheus")] {
        let orbit = papers_orbit(body);
        // Analytical 1: the paper's numerical T_u (tab:freqlib), through the same code path as the report.
        let numerical = BodyRotationSummary {
            free_periods_days: [printed(&format!("tab:freqlib/T_u/{b}"), "d"), 2.0, 2.0],
            free_periods_input_rounding_rel: [1e-3; 3],
            free_periods_window_rel: [2e-4; 3],
            mean_obliquity_arcsec: 6.0,
            physical_libration_amplitude_deg: [0.3, 0.3],
            physical_libration_cycle_range_deg: (0.29, 0.31),
            tidal_libration_max_deg: 1.0,
            mean_motion_rad_per_year: [3304.0, 3304.0],
            physical_libration_phase_to_forcing_deg: [180.0, 180.0],
            tidal_libration_phase_to_forcing_deg: 180.0,
        };
        let l = libration_amplitudes_of(&params, body, &orbit, Some(&numerical)).unwrap();
        let k = |row: &str, column: &str| format!("tab:compamplibra/{b}:{row}/{column}");
        assert!(
            rel(
                &k("gamma", "Analytical 1"),
                l.gamma_numerical_t_u_rad.unwrap() * DEG_PER_RAD,
                printed(&k("gamma", "Analytical 1"), "deg")
            ) < 1e-4
        );
        assert!(
            rel(
                &k("psi", "Analytical 1"),
                l.psi_numerical_t_u_rad.unwrap() * DEG_PER_RAD,
                printed(&k("psi", "Analytical 1"), "deg")
            ) < 1e-4
        );
        // The hypersensitivity near the secondary resonance: +0.03 % in T_u.
        println!(
            "{b}: γ changes by {:+.3} % for +0.03 % in T_u",
            100.0 * l.gamma_relative_change_per_period_perturbation
        );
        match body {
            Body::Janus => {
                // Analytical 2: equ:omegu with the tab:param moments, exact to the printed digits.
                assert!(
                    rel(
                        &k("gamma", "Analytical 2"),
                        l.gamma_equ_omegu_rad * DEG_PER_RAD,
                        printed(&k("gamma", "Analytical 2"), "deg")
                    ) < 1e-5
                );
                assert!(
                    rel(
                        &k("psi", "Analytical 2"),
                        l.psi_equ_omegu_rad * DEG_PER_RAD,
                        printed(&k("psi", "Analytical 2"), "deg")
                    ) < 1e-5
                );
                assert!(l.gamma_relative_change_per_period_perturbation.abs() < 1e-3);
            }
            Body::Epimetheus => {
                // The printed Analytical 2 comes from ω_u = 2π/T_u with the printed Analytical 1 T_u.
                let omega_u =
                    frequency_rad_per_year(printed("tab:companafrek/Epimetheus:T_u/Analytical 1", "d"))
                        .unwrap();
                let (e, n) = (orbit.eccentricity, orbit.mean_motion_rad_per_year);
                let gamma = physical_libration_amplitude(e, n, omega_u).unwrap() * DEG_PER_RAD;
                let psi = tidal_libration_amplitude(e, n, omega_u).unwrap() * DEG_PER_RAD;
                assert!(
                    rel(
                        "Epimetheus γ, Analytical 2 via the printed T_u",
                        gamma,
                        printed(&k("gamma", "Analytical 2"), "deg")
                    ) < 1e-4
                );
                assert!(
                    rel(
                        "Epimetheus ψ, Analytical 2 via the printed T_u",
                        psi,
                        printed(&k("psi", "Analytical 2"), "deg")
                    ) < 1e-4
                );
                // equ:omegu with the moments: 0.4 % away, within the target but not to the digits.
                let via_moments = l.gamma_equ_omegu_rad * DEG_PER_RAD;
                let r = rel(
                    "Epimetheus γ, Analytical 2 via equ:omegu",
                    via_moments,
                    printed(&k("gamma", "Analytical 2"), "deg"),
                );
                assert!(r > 1e-3 && r < 5e-3);
                // Near the secondary resonance γ is steep in T_u: 0.03 % in T_u moves it by 0.3–1 %.
                let s = l.gamma_relative_change_per_period_perturbation.abs();
                assert!(s > 3e-3 && s < 1e-2, "sensitivity {s}");
            }
        }
    }
}

#[test]
fn uncertainty_arithmetic_reproduces_the_printed_table_with_the_papers_inputs() {
    let params = Parameters::paper_default().unwrap();
    let orbits = OrbitInputs {
        bodies: [papers_orbit(Body::Janus), papers_orbit(Body::Epimetheus)],
    };
    let [janus, epimetheus] = propagated_uncertainties(&params, &orbits).unwrap();
    let check = |key: &str,
                 interval: janus_epimetheus::analytic::error_propagation::AsymmetricInterval,
                 scale: f64,
                 unit: &str| {
        let p = published_set().get(&key_of(key)).unwrap();
        assert!(rel(key, interval.value * scale, printed(key, unit)) < 0.02);
        assert!(
            rel(
                &format!("{key} +bar"),
                interval.plus() * scale,
                p.sigma.or(p.plus).unwrap()
            ) < 0.10
        );
        assert!(
            rel(
                &format!("{key} −bar"),
                interval.minus() * scale,
                p.sigma.or(p.minus).unwrap()
            ) < 0.10
        );
    };
    check("tab:uncert/gamma/Janus", janus.gamma_rad, DEG_PER_RAD, "deg");
    check("tab:uncert/psi/Janus", janus.psi_rad, DEG_PER_RAD, "deg");
    check(
        "tab:uncert/gamma/Epimetheus",
        epimetheus.gamma_rad,
        DEG_PER_RAD,
        "deg",
    );
    check(
        "tab:uncert/psi/Epimetheus",
        epimetheus.psi_rad,
        DEG_PER_RAD,
        "deg",
    );
    check(
        "tab:uncert/Mean obliquity/Janus",
        janus.mean_obliquity_rad.unwrap(),
        ARCSEC_PER_RAD,
        "arcsec",
    );
}

fn synthetic_summary(params: &Parameters, orbits: &OrbitInputs) -> RotationSummary {
    // Free periods at the analytical values, obliquity at the analytical Cassini state 1: a
    // rotation summary for which the numerical and analytical columns must agree.
    let body_summary = |body: Body| {
        let p = free_periods_of(params, body, orbits.body(body), None).unwrap();
        let u = propagated_uncertainty_of(params, body, orbits.body(body)).unwrap();
        let eps = janus_epimetheus::paper::validations::cassini_states_of(params, body, orbits.body(body))
            .unwrap()
            .states
            .state1_rad
            .unwrap();
        BodyRotationSummary {
            free_periods_days: [
                p.t_u_equ_omegu_days,
                p.linear_floquet_days[1],
                p.linear_floquet_days[2],
            ],
            free_periods_input_rounding_rel: [1e-3; 3],
            free_periods_window_rel: [2e-4; 3],
            mean_obliquity_arcsec: eps * ARCSEC_PER_RAD,
            physical_libration_amplitude_deg: [
                u.gamma_rad.value.abs() * DEG_PER_RAD * 0.99,
                u.gamma_rad.value.abs() * DEG_PER_RAD * 1.01,
            ],
            physical_libration_cycle_range_deg: (
                u.gamma_rad.value.abs() * DEG_PER_RAD * 0.9,
                u.gamma_rad.value.abs() * DEG_PER_RAD * 1.1,
            ),
            tidal_libration_max_deg: u.psi_rad.value.abs() * DEG_PER_RAD,
            mean_motion_rad_per_year: [orbits.body(body).mean_motion_rad_per_year; 2],
            // Both satellites have ω_u < n: γ and ψ oppose their forcing (equ:libfor, equ:libtid).
            physical_libration_phase_to_forcing_deg: [178.0, -179.0],
            tidal_libration_phase_to_forcing_deg: 179.5,
        }
    };
    RotationSummary {
        bodies: [body_summary(Body::Janus), body_summary(Body::Epimetheus)],
    }
}

#[test]
fn numerical_columns_are_filled_from_a_rotation_summary() {
    let params = Parameters::paper_default().unwrap();
    let orbits = OrbitInputs {
        bodies: [papers_orbit(Body::Janus), papers_orbit(Body::Epimetheus)],
    };
    let summary = synthetic_summary(&params, &orbits);
    let mut arts = validation_artifacts(&params, &orbits, Ok(&summary)).unwrap();
    arts.extend(discussion_artifacts(&params, &orbits, Ok(&summary)).unwrap());
    // Nothing is owed; the observations of Tiscareno et al. are quoted, not regenerated.
    for a in &arts {
        if let Some(m) = a.missing.first() {
            panic!("{} still owed: {}", m.key_prefix, m.reason);
        }
    }
    let quoted: Vec<&KeyPrefix> = arts
        .iter()
        .flat_map(|a| a.quoted.iter())
        .map(|m| &m.key_prefix)
        .collect();
    assert_eq!(quoted.len(), 6, "{quoted:?}");
    assert!(
        quoted
            .iter()
            .all(|k| k.column.as_ref().is_some_and(|c| *c == "ttb2009")),
        "{quoted:?}"
    );
    for (b, body) in ["Janus", "Epimetheus"].into_iter().zip(Body::BOTH) {
        let s = &summary.bodies[if body == Body::Janus { 0 } else { 1 }];
        let orbit = orbits.body(body);
        for (m, row) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
            let key = format!("tab:companafrek/{b}:{row}/Numerical");
            assert_eq!(value(&arts, &key, "d"), s.free_periods_days[m]);
            // The repeat of tab:freqlib carries the allowance the rotation runs measured.
            let cell = arts
                .iter()
                .flat_map(|a| a.values.iter())
                .find(|v| v.key.to_string() == key)
                .unwrap();
            assert_eq!(
                cell.input_rounding_rel,
                Some(s.free_periods_input_rounding_rel[m])
            );
            assert_eq!(cell.analysis_window_rel, Some(s.free_periods_window_rel[m]));
        }
        assert_eq!(
            value(
                &arts,
                &format!("tab:lescassini/Numerical simulations/{b}"),
                "arcsec"
            ),
            s.mean_obliquity_arcsec
        );
        // With T_u = 2π/ω_u of equ:omegu the two analytical columns coincide.
        for row in ["gamma", "psi"] {
            let a1 = value(&arts, &format!("tab:compamplibra/{b}:{row}/Analytical 1"), "deg");
            let a2 = value(&arts, &format!("tab:compamplibra/{b}:{row}/Analytical 2"), "deg");
            assert!((a1 / a2 - 1.0).abs() < 1e-12, "{b} {row}: {a1} vs {a2}");
        }
        // equ:tv2 with the exact state 1 as ε0 agrees with equ:tv to second order in the angles.
        let tv2 = value(&arts, &format!("tab:companafrek/{b}:T_v/Analytical 2"), "d");
        let tv = value(&arts, &format!("tab:companafrek/{b}:T_v/Analytical 1"), "d");
        let eps = s.mean_obliquity_arcsec / ARCSEC_PER_RAD;
        assert!(
            (tv2 / tv - 1.0).abs() < 2.0 * (orbit.inclination_rad + eps).powi(2),
            "{b}: {tv2} vs {tv}"
        );
        // Numerical γ: the measured sign (anti-phase here) times the mean of the spans; compobserv
        // repeats it, and the study's γ.
        let gamma = value(&arts, &format!("tab:compamplibra/{b}:gamma/Numerical"), "deg");
        assert!(
            (gamma + 0.5 * (s.physical_libration_amplitude_deg[0] + s.physical_libration_amplitude_deg[1]))
                .abs()
                < 1e-14
        );
        assert_eq!(
            value(&arts, &format!("tab:compobserv/{b}:gamma/Our simulations"), "deg"),
            gamma
        );
        assert_eq!(
            value(&arts, &format!("tab:compobserv/{b}:gamma/Mean values"), "deg"),
            value(&arts, &format!("tab:uncert/gamma/{b}"), "deg")
        );
        assert_eq!(
            value(&arts, &format!("tab:compamplibra/{b}:psi/Numerical"), "deg"),
            -s.tidal_libration_max_deg
        );
    }
}

#[test]
fn numerical_signs_follow_the_phases_measured_on_the_runs() {
    // The Numerical γ and ψ take the sign read from the phase of their main line to the forcing
    // 2e sin M: + near 0°, − near 180°, owed near quadrature; the phases are kept beyond the paper.
    let params = Parameters::paper_default().unwrap();
    let orbits = OrbitInputs {
        bodies: [papers_orbit(Body::Janus), papers_orbit(Body::Epimetheus)],
    };
    let mut summary = synthetic_summary(&params, &orbits);
    summary.bodies[0].physical_libration_phase_to_forcing_deg = [3.0, -2.0];
    summary.bodies[0].tidal_libration_phase_to_forcing_deg = 1.0;
    summary.bodies[1].physical_libration_phase_to_forcing_deg = [178.0, 95.0];
    summary.bodies[1].tidal_libration_phase_to_forcing_deg = -80.0;
    let mut arts = validation_artifacts(&params, &orbits, Ok(&summary)).unwrap();
    arts.extend(discussion_artifacts(&params, &orbits, Ok(&summary)).unwrap());
    let janus = &summary.bodies[0];
    let gamma = value(&arts, "tab:compamplibra/Janus:gamma/Numerical", "deg");
    let magnitude =
        0.5 * (janus.physical_libration_amplitude_deg[0] + janus.physical_libration_amplitude_deg[1]);
    assert!((gamma - magnitude).abs() < 1e-14, "{gamma} vs +{magnitude}");
    assert_eq!(
        value(&arts, "tab:compobserv/Janus:gamma/Our simulations", "deg"),
        gamma
    );
    assert_eq!(
        value(&arts, "tab:compamplibra/Janus:psi/Numerical", "deg"),
        janus.tidal_libration_max_deg
    );
    let phase = value(&arts, "tab:compamplibra/Janus:gamma/phase_to_forcing_deg", "deg");
    assert!((phase - 0.5).abs() < 1e-3, "{phase}");
    for key in [
        "tab:compamplibra/Epimetheus:gamma/Numerical",
        "tab:compamplibra/Epimetheus:psi/Numerical",
        "tab:compobserv/Epimetheus:gamma/Our simulations",
    ] {
        assert!(is_owed(&arts, key), "{key} must be owed");
    }
    assert_eq!(
        value(
            &arts,
            "tab:compamplibra/Epimetheus:psi/phase_to_forcing_deg",
            "deg"
        ),
        -80.0
    );
    let table = arts.iter().find(|a| a.label == "tab:compamplibra").unwrap();
    for b in ["Janus", "Epimetheus"] {
        for row in ["gamma", "psi"] {
            let key = table.label.qualified_key(b, row, "phase_to_forcing_deg");
            assert!(table.beyond_paper.iter().any(|p| p.matches(&key)), "{key}");
        }
    }
}

#[test]
fn optical_libration_identity_holds_in_every_analytical_cell() {
    // γ − ψ = 2e (the optical libration), whatever ω_u: a check that both columns use one e and n.
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let summary = synthetic_summary(&params, orbits);
    let arts = validation_artifacts(&params, orbits, Ok(&summary)).unwrap();
    let study = propagated_uncertainties(&params, orbits).unwrap();
    for (k, (b, body)) in ["Janus", "Epimetheus"].into_iter().zip(Body::BOTH).enumerate() {
        let two_e = 2.0 * orbits.body(body).eccentricity;
        for column in ["Analytical 1", "Analytical 2"] {
            let g = value(&arts, &format!("tab:compamplibra/{b}:gamma/{column}"), "rad");
            let p = value(&arts, &format!("tab:compamplibra/{b}:psi/{column}"), "rad");
            assert!((g - p - two_e).abs() < 1e-14, "{b} {column}");
        }
        let s = &study[k];
        for (g, p) in [
            (s.gamma_rad.value, s.psi_rad.value),
            (s.gamma_rad.lower, s.psi_rad.lower),
            (s.gamma_rad.upper, s.psi_rad.upper),
        ] {
            assert!((g - p - two_e).abs() < 1e-14);
        }
    }
}

#[test]
fn errepime_curve_grows_towards_the_secondary_resonance() {
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let arts = discussion_artifacts(&params, orbits, Err(&withheld())).unwrap();
    let fig = arts
        .iter()
        .find(|a| a.label == "fig:errepime")
        .unwrap()
        .figure
        .as_ref()
        .unwrap();
    let gamma = &fig.panels[0].series[0];
    assert!(
        gamma.y.windows(2).all(|w| w[1] > w[0]),
        "|γ| must increase towards (B − A)/C = 1/3"
    );
    // Near the pole, |γ| = (2e/3)(1 − 3d)/d with d = 1/3 − x (a simple pole of residue 2e/3).
    let e = orbits.body(Body::Epimetheus).eccentricity;
    let (x, y) = (*gamma.x.last().unwrap(), *gamma.y.last().unwrap());
    let d = 1.0 / 3.0 - x;
    let pole = (2.0 * e / 3.0) * (1.0 - 3.0 * d) / d * DEG_PER_RAD;
    assert!((y / pole - 1.0).abs() < 1e-12, "{y} vs {pole}");
    // The marked points are the tab:uncert interval of Epimetheus.
    let u = propagated_uncertainties(&params, orbits).unwrap()[1];
    let marks = &fig.panels[0].series[2];
    assert_eq!(
        marks.x,
        vec![
            u.b_minus_a_over_c.lower,
            u.b_minus_a_over_c.value,
            u.b_minus_a_over_c.upper
        ]
    );
    assert!((marks.y[1] - u.gamma_rad.value.abs() * DEG_PER_RAD).abs() < 1e-12);
    assert!((marks.y[0] - u.gamma_rad.upper.abs() * DEG_PER_RAD).abs() < 1e-12);
    assert!((marks.y[2] - u.gamma_rad.lower.abs() * DEG_PER_RAD).abs() < 1e-12);
    // The asymmetry of tab:uncert: the bar towards the resonance is the longer one.
    assert!(u.gamma_rad.minus() > 2.0 * u.gamma_rad.plus());
    // Beyond the paper: runs of the full model across the bar. They follow the harmonic balance
    // of the pendulum with the model's own frequencies, and fall well below the linear formula
    // near the resonance (the libration's frequency drops with its amplitude).
    let runs = fig.panels[0]
        .series
        .iter()
        .find(|s| s.name.contains("full-model runs"))
        .unwrap();
    assert_eq!(runs.x.len(), 5);
    for (&x, &y) in runs.x.iter().zip(&runs.y) {
        let (linear, balance) =
            model_physical_libration_rad(&params, Body::Epimetheus, orbits.body(Body::Epimetheus), x)
                .unwrap();
        let (linear, balance) = (linear * DEG_PER_RAD, balance * DEG_PER_RAD);
        println!("(B−A)/C = {x:.4}: run {y:.4}°, harmonic balance {balance:.4}°, linear {linear:.4}°");
        assert!(
            (y / balance - 1.0).abs() < 5e-3,
            "x = {x}: run {y} vs balance {balance}"
        );
    }
    let (x_top, y_top) = (runs.x[4], runs.y[4]);
    let (linear_top, _) =
        model_physical_libration_rad(&params, Body::Epimetheus, orbits.body(Body::Epimetheus), x_top)
            .unwrap();
    assert!(y_top < 0.7 * linear_top * DEG_PER_RAD);
}

#[test]
fn the_two_laplace_conventions_differ_by_n_over_four() {
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    let janus = orbits.body(Body::Janus);
    let budgets = laplace_plane_budgets(&params, janus).unwrap();
    for (consistent, printed) in budgets
        .consistent
        .perturbers
        .iter()
        .zip(&budgets.as_printed.perturbers)
    {
        let ratio = consistent.node_rate / printed.node_rate;
        assert!(
            (ratio / (janus.mean_motion_rad_per_year / 4.0) - 1.0).abs() < 1e-14,
            "{}",
            consistent.name
        );
    }
    // Saturn's row is the same rate in both, and equ:izero is the weighted mean of sin i_k.
    assert_eq!(
        budgets.consistent.saturn_node_rate_rad_per_year,
        budgets.as_printed.saturn_node_rate_rad_per_year
    );
    let (num, den) = budgets.consistent.perturbers.iter().fold(
        (0.0, budgets.consistent.saturn_node_rate_rad_per_year),
        |(n, d), t| (n + t.sin_inclination * t.node_rate, d + t.node_rate),
    );
    assert!(((num / den).asin() / budgets.consistent.inclination_bound_rad - 1.0).abs() < 1e-12);
    // Mixing units shrinks the weights of the perturbers by n/4 ≈ 826: so does the bound.
    let shrink = budgets.consistent.inclination_bound_rad / budgets.as_printed.inclination_bound_rad;
    println!("consistent / as-printed bound: {shrink:.1}");
    assert!((shrink / (janus.mean_motion_rad_per_year / 4.0) - 1.0).abs() < 1e-3);
}

#[test]
fn linearised_t_u_is_equ_omegu_shortened_by_saturns_oblateness() {
    // The HS 2004 column (averaged linear model): T_u = 2π/√(3(B − A)/C · G M♄ (1 + (5/2) J2 (R/a)²)/a³)
    // with a from n² = G M♄ (1 + (3/2) J2 (R/a)²)/a³, i.e. equ:omegu × √((1 + 1.5x)/(1 + 2.5x)),
    // x = J2 (R/a)², up to the O(I²) coupling with the tilt.
    let params = Parameters::paper_default().unwrap();
    let orbits = regenerated_orbits();
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let p = free_periods_of(&params, body, orbit, None).unwrap();
        let n_per_day = orbit.mean_motion_rad_per_year / DAYS_PER_JULIAN_YEAR;
        let model = RotationModel::from_parameters(&params, body, n_per_day).unwrap();
        let field = model.saturn.unwrap();
        let circular = CircularPrecessingOrbit::from_mean_motion(
            n_per_day,
            orbit.node_rate_rad_per_year / DAYS_PER_JULIAN_YEAR,
            orbit.inclination_rad,
            &field,
        )
        .unwrap();
        let x = field.j2 * (field.equatorial_radius_km / circular.radius_km).powi(2);
        let expected = p.t_u_equ_omegu_days * ((1.0 + 1.5 * x) / (1.0 + 2.5 * x)).sqrt();
        let deviation = (p.linear_averaged_days[0] / expected - 1.0).abs();
        println!("{body:?}: averaged T_u {:.6} d, expected {expected:.6} d (x = {x:.4e}), deviation {deviation:.2e}", p.linear_averaged_days[0]);
        assert!(
            deviation < orbit.inclination_rad.powi(2),
            "{body:?}: {deviation:e}"
        );
        // The Floquet T_u equals the averaged one (σ is not modulated at first order).
        assert!((p.linear_floquet_days[0] / p.linear_averaged_days[0] - 1.0).abs() < 1e-6);
        println!(
            "{body:?}: averaged T_v {:.5}, T_w {:.5}; Floquet T_v {:.5}, T_w {:.5}",
            p.linear_averaged_days[1],
            p.linear_averaged_days[2],
            p.linear_floquet_days[1],
            p.linear_floquet_days[2]
        );
    }
}

#[test]
fn bad_orbital_inputs_are_errors_naming_the_parameter() {
    use janus_epimetheus::paper::validations::ValidationError;
    let mut orbits = OrbitInputs {
        bodies: [papers_orbit(Body::Janus), papers_orbit(Body::Epimetheus)],
    };
    assert!(orbits.validate().is_ok());
    orbits.bodies[1].node_rate_rad_per_year = 13.0;
    match orbits.validate() {
        Err(ValidationError::InvalidOrbit {
            body: "Epimetheus",
            parameter: "node_rate_rad_per_year",
            ..
        }) => {}
        other => panic!("expected an InvalidOrbit error naming the node rate, got {other:?}"),
    }
    orbits.bodies[1] = papers_orbit(Body::Epimetheus);
    orbits.bodies[0].eccentricity = f64::NAN;
    assert!(matches!(
        orbits.validate(),
        Err(ValidationError::InvalidOrbit {
            body: "Janus",
            parameter: "eccentricity",
            ..
        })
    ));
    // A (B − A)/C that puts A above B cannot be run: the error names the value.
    let params = Parameters::paper_default().unwrap();
    let err = janus_epimetheus::paper::discussion::numerical_physical_libration_rad(
        &params,
        Body::Epimetheus,
        &papers_orbit(Body::Epimetheus),
        -0.1,
    )
    .unwrap_err();
    assert!(
        matches!(err, ValidationError::RotationRun { b_minus_a_over_c, .. } if b_minus_a_over_c == -0.1),
        "{err}"
    );
}

/// The input-rounding allowance of the linearised free periods follows the moments that the
/// printed digits leave free: C − B = J2 − 2 C22 is fixed to ½ u(J2) + u(C22), and T_w of
/// Epimetheus (C − B = 0.007 M R²) is the period it moves most, by about half that relative
/// spread (T_w ∝ (C − B)^(−1/2)); T_u, which follows (B − A)/C, moves far less.
#[test]
fn the_rounding_of_the_printed_moments_moves_t_w_of_epimetheus_most() {
    use janus_epimetheus::paper::validations::input_rounding_of_linear_periods;
    let params = Parameters::paper_default().unwrap();
    let sat = params.satellite(Body::Epimetheus);
    let spread =
        input_rounding_of_linear_periods(&params, Body::Epimetheus, &papers_orbit(Body::Epimetheus)).unwrap();
    let c_minus_b = sat.j2 - 2.0 * sat.c22;
    let estimate = 0.5 * (0.5 * sat.j2_printed_unit + sat.c22_printed_unit) / c_minus_b;
    assert!(
        spread[2] > 0.5 * estimate && spread[2] < 2.0 * estimate,
        "T_w spread {:.3e} against the estimate {estimate:.3e}",
        spread[2]
    );
    assert!(
        spread[0] < 0.2 * spread[2],
        "T_u {:.3e} vs T_w {:.3e}",
        spread[0],
        spread[2]
    );
}
