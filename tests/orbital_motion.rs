//! Section 2 regenerated from the built-in ephemeris: proper
//! modes, semi-major-axis terms, drifts, swaps and interpolation errors against the paper.

use janus_epimetheus::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use janus_epimetheus::ephemeris::EphemerisConfig;
use janus_epimetheus::paper::artifact::{Artifact, SeriesStyle};
use janus_epimetheus::paper::orbital_motion::{
    circular_orbit_osculating_a_km, element_series, interpolation_artifact, orbital_motion_artifacts,
    swap_epochs_years,
};
use janus_epimetheus::params::{Body, Parameters};

mod common;
use common::published_in;

fn value(arts: &[Artifact], key: &str) -> f64 {
    common::regenerated(arts, key).value
}

#[test]
fn section_two_from_the_built_in_ephemeris() {
    let params = Parameters::paper_default().unwrap();
    let init = committed_initial_elements().unwrap();
    let config = EphemerisConfig {
        output_step_days: 3.0 / 24.0,
        steps_per_output: 12,
        ..Default::default()
    };
    let (eph, _, model) = builtin_ephemeris(&params, &init, &config).unwrap();
    let (arts, _) = orbital_motion_artifacts(&eph, &model, 1, &Default::default()).unwrap();
    let rel = |key: &str, unit: &str| {
        let (ours, theirs) = (value(&arts, key), published_in(key, unit));
        println!(
            "{key}: {ours:.7} vs {theirs:.7} (rel {:.2e})",
            (ours - theirs) / theirs
        );
        ((ours - theirs) / theirs).abs()
    };
    assert!(rel("tab:propmod/lambda/frequency", "rad/y") <= 2e-5);
    assert!(rel("tab:propmod/phi/frequency", "rad/y") <= 5e-3);
    let phase = value(&arts, "tab:propmod/phi/phase") - published_in("tab:propmod/phi/phase", "deg");
    assert!(phase.abs() <= 2.0, "phi phase off by {phase}°");
    for m in ["varpi_J", "varpi_E", "Omega_J", "Omega_E"] {
        assert!(rel(&format!("tab:propmod/{m}/frequency"), "rad/y") <= 3e-3, "{m}");
    }
    let (a_j, a_e) = (
        value(&arts, "tab:smajan/0,1,0/amplitude"),
        value(&arts, "tab:smaepim/0,1,0/amplitude"),
    );
    assert!(rel("tab:smajan/0,1,0/amplitude", "km") <= 0.03);
    assert!(rel("tab:smaepim/0,1,0/amplitude", "km") <= 0.03);
    let mass_ratio = params.janus.gm_km3_s2 / params.epimetheus.gm_km3_s2;
    assert!(
        ((-a_e / a_j) / mass_ratio - 1.0).abs() <= 0.03,
        "amplitude ratio {} vs mass ratio {mass_ratio}",
        -a_e / a_j
    );
    // text:swap: the swap amplitude is the φ term of a, and half the plateau jump is π/4 of it,
    // as for a square wave (within the rounding of its corners by the finite swap duration).
    assert_eq!(value(&arts, "text:swap/Janus/amplitude_km"), a_j.abs());
    let swap_text = arts
        .iter()
        .find(|a| a.label == "text:swap")
        .unwrap()
        .table
        .as_ref()
        .unwrap();
    let half_jump: Vec<f64> = swap_text.rows[1][1]
        .split(" / ")
        .map(|v| v.parse().unwrap())
        .collect();
    for (jump, phi_term) in half_jump.iter().zip([a_j.abs(), a_e.abs()]) {
        println!(
            "half plateau jump {jump:.3} km, φ term {phi_term:.3} km, ratio {:.4} (π/4 = 0.7854)",
            jump / phi_term
        );
        assert!((jump / phi_term / (std::f64::consts::PI / 4.0) - 1.0).abs() < 0.05);
    }
    // The built-in model has no slow mode ω: the ζ and λ tables are still named with the other
    // modes (a 0 in ω's place), and only the rows that need ω are owed.
    assert!(value(&arts, "tab:zetajan/1,0/amplitude") > 0.0);
    assert!(value(&arts, "tab:zetaepim/0,1,0/amplitude") > 0.0);
    assert!(value(&arts, "tab:lambjan/1,0/amplitude").abs() > 0.1);
    let zetajan = arts.iter().find(|a| a.label == "tab:zetajan").unwrap();
    assert!(
        zetajan.values.iter().all(|v| v.key.row != "0,1"),
        "an ω row regenerated without ω"
    );
    assert!(zetajan.missing.iter().any(|m| m.reason.contains("slow mode ω")));
    // The constant terms are the osculating a of the circular orbit of the λ frequency under
    // the same field (closed form), to within the second-order effects of e and the swaps.
    let lambda = value(&arts, "tab:propmod/lambda/frequency");
    for (key, body) in [
        ("tab:smajan/0,0,0/amplitude", Body::Janus),
        ("tab:smaepim/0,0,0/amplitude", Body::Epimetheus),
    ] {
        let closed = circular_orbit_osculating_a_km(&model, body, lambda).unwrap();
        println!("{key}: {:.3} km, closed form {closed:.3} km", value(&arts, key));
        assert!((value(&arts, key) - closed).abs() < 1.0);
    }
    // The constant terms: the mean a of our force model, a few km from the printed ones (the offset
    // is printed; 7 km bounds it).
    for (key, unit) in [
        ("tab:smajan/0,0,0/amplitude", "km"),
        ("tab:smaepim/0,0,0/amplitude", "km"),
    ] {
        let d = value(&arts, key) - published_in(key, unit);
        println!("{key}: offset {d:.2} km");
        assert!(d.abs() <= 7.0);
    }
    for b in ["Janus", "Epimetheus"] {
        assert!(
            rel(&format!("text:drift/{b}:e/value_at_J2000"), "1") <= 0.03,
            "{b} e"
        );
        assert!(
            rel(&format!("text:drift/{b}:I/value_at_J2000"), "arcmin") <= 0.03,
            "{b} I"
        );
    }
    // About an axisymmetric Saturn the pair keeps its z angular momentum; in the linear secular
    // regime e and I are exchanged separately: m_J X_J dX_J/dt + m_E X_E dX_E/dt = 0 (the law the
    // comparison holds the printed slopes to, data/tolerances.toml `secular_exchange`).
    let (m_j, m_e) = (
        params.satellite(Body::Janus).gm_km3_s2,
        params.satellite(Body::Epimetheus).gm_km3_s2,
    );
    for (quantity, limit) in [("I", 2e-3), ("e", 2e-2)] {
        let term = |b: &str, m: f64| {
            m * value(&arts, &format!("text:drift/{b}:{quantity}/value_at_J2000"))
                * value(&arts, &format!("text:drift/{b}:{quantity}/slope_per_year"))
        };
        let (janus, epimetheus) = (term("Janus", m_j), term("Epimetheus", m_e));
        let residual = (janus + epimetheus) / janus.abs();
        println!("exchange of {quantity}: residual {residual:.2e} of the Janus term");
        assert!(
            janus * epimetheus < 0.0 && residual.abs() <= limit,
            "{quantity}: {residual:e}"
        );
    }
    // Swaps in January 2002, 2006, 2010 (± 1 month), as observed.
    let series = [
        element_series(&eph, &model, Body::Janus, 8).unwrap(),
        element_series(&eph, &model, Body::Epimetheus, 8).unwrap(),
    ];
    let swaps = swap_epochs_years(&series, 30.0);
    for year in [2002.0, 2006.0, 2010.0] {
        let nearest = swaps
            .iter()
            .map(|s| 2000.0 + s)
            .min_by(|a, b| {
                (a - year - 1.0 / 24.0)
                    .abs()
                    .total_cmp(&(b - year - 1.0 / 24.0).abs())
            })
            .unwrap();
        println!("swap near {year}: {nearest:.3}");
        assert!(
            nearest >= year && nearest <= year + 1.0 / 12.0,
            "swap at {nearest}, expected January {year}"
        );
    }
    figures_of_section_two(&arts, &swaps);
    // Held-out interpolation errors (paper: 850 km at 3 h, 9 km at 1 h).
    let fine = EphemerisConfig {
        start_days: -365.25,
        end_days: 365.25,
        output_step_days: 1.0 / 48.0,
        steps_per_output: 2,
    };
    let (fine_eph, _, _) = builtin_ephemeris(&params, &init, &fine).unwrap();
    let interp = [interpolation_artifact(&fine_eph).unwrap()];
    let (e3, e1) = (
        value(&interp, "text:interpolation/3h/max_error_km"),
        value(&interp, "text:interpolation/1h/max_error_km"),
    );
    let e3_every_half_hour = value(&interp, "text:interpolation/3h_every_half_hour/max_error_km");
    println!("interpolation: {e3:.1} km at 3 h (hourly checks), {e3_every_half_hour:.1} km (every half hour), {e1:.2} km at 1 h");
    assert!((600.0..=1100.0).contains(&e3) && (6.0..=12.0).contains(&e1));
    // A cubic spline's error goes as s²(1 − s)² across an interval: at a third of it (the hourly
    // checks of a 3-h spline) (4/81)/(1/16) = 0.79 of the mid-point error, asymptotically.
    let thirds_over_middle = e3 / e3_every_half_hour;
    assert!((0.75..=0.9).contains(&thirds_over_middle), "{thirds_over_middle}");
}

/// fig:swap and fig:distance, from the artifacts of the century run.
fn figures_of_section_two(arts: &[Artifact], swaps_years: &[f64]) {
    let figure = |label: &str| {
        arts.iter()
            .find(|a| a.label == label)
            .and_then(|a| a.figure.clone())
            .unwrap_or_else(|| panic!("{label} has no figure"))
    };
    for label in ["fig:swap", "fig:distance"] {
        for panel in figure(label).panels {
            for s in &panel.series {
                assert!(
                    s.x.len() == s.y.len() && !s.x.is_empty() && s.x.len() <= 4000,
                    "{label} {}: {} points",
                    panel.title,
                    s.x.len()
                );
                assert!(
                    s.x.windows(2).all(|w| w[0] < w[1]),
                    "{label} {}: time not increasing",
                    panel.title
                );
            }
        }
    }
    let swap = figure("fig:swap");
    assert_eq!(swap.panels.len(), 4);
    // (a) and (c): the plateaus of a_E and a_J are on opposite sides, the jumps in the mass ratio
    // (each panel is the min–max band of the samples per bin, so its spread is the swap jump plus
    // the plateau thickness).
    let spread = |p: usize| {
        let series = &swap.panels[p].series[0];
        let SeriesStyle::Band { upper } = &series.style else {
            panic!("fig:swap panel {p} is not a min–max band");
        };
        upper.iter().copied().fold(f64::MIN, f64::max) - series.y.iter().copied().fold(f64::MAX, f64::min)
    };
    println!(
        "fig:swap spreads: a_E {:.1} km, a_J {:.1} km",
        spread(0),
        spread(2)
    );
    assert!(spread(0) > 2.5 * spread(2), "a_E must swing more than a_J");
    // (b) is the zoom: it spans 1.2 y and contains the swap.
    let zoom = &swap.panels[1].series[0];
    let first_after = swaps_years.iter().copied().find(|&t| t > 0.0).unwrap() + 2000.0;
    assert!(zoom.x[0] < first_after && *zoom.x.last().unwrap() > first_after);
    assert!((zoom.x.last().unwrap() - zoom.x[0] - 1.2).abs() < 0.01);
    // (d): a fitted line through λ_E over 100 y has the slope of the proper mode λ: the
    // sawtooth and the short periods average out to far below 1e-6 relative.
    let slope = value(arts, "text:swap/Epimetheus/lambda_slope_removed_rad_per_year");
    let lambda = value(arts, "tab:propmod/lambda/frequency");
    println!("fig:swap (d): slope {slope:.8} rad/y, proper λ {lambda:.8} rad/y");
    assert!(((slope - lambda) / lambda).abs() < 1e-6);
    let months = value(arts, "text:swap/transition/duration_months");
    let months_2_98 = value(arts, "text:swap/transition_2_to_98/duration_months");
    println!("swap duration (10-90 %): {months:.2} months; 2-98 %: {months_2_98:.2} months");
    assert!(months > 1.0 && months < 12.0);
    // a reaches its plateaus slowly (as 1/t in the horseshoe encounter): the 2–98 % time is
    // well over the 10–90 % one (a tanh step would give atanh(0.96)/atanh(0.8) = 1.77 times).
    assert!(
        months_2_98 > 1.77 * months && months_2_98 < 12.0,
        "{months_2_98} vs {months}"
    );
    // fig:distance: the representation errors come from the truncated series of the horseshoe
    // libration, whose amplitudes in a and λ scale like the other body's mass: with the same
    // number of λ terms for both bodies, Epimetheus is worse represented than Janus by about
    // the mass ratio m_J/m_E, and the error falls as λ terms are added.
    let dist = arts.iter().find(|a| a.label == "fig:distance").unwrap();
    let (d_j, d_e) = (
        value(arts, "text:distance/Janus/max_qp_error_km"),
        value(arts, "text:distance/Epimetheus/max_qp_error_km"),
    );
    let table = dist.table.as_ref().unwrap();
    let far: Vec<f64> = table.rows[..2].iter().map(|r| r[2].parse().unwrap()).collect();
    println!("fig:distance (paper's table lengths): max Janus {d_j:.0} km, Epimetheus {d_e:.0} km; away from swaps {:.0}, {:.0} km", far[0], far[1]);
    assert!(
        far.iter().zip([d_j, d_e]).all(|(f, d)| *f <= d.round()),
        "the table rounds to the km"
    );
    let mass_ratio = Parameters::paper_default()
        .map(|p| p.janus.gm_km3_s2 / p.epimetheus.gm_km3_s2)
        .unwrap();
    let study: Vec<(f64, f64)> = table.rows[2..]
        .iter()
        .map(|r| {
            let (j, e) = r[1].split_once(" / ").unwrap();
            (j.parse().unwrap(), e.parse().unwrap())
        })
        .collect();
    println!("fig:distance, λ truncation study (Janus / Epimetheus km): {study:?}");
    assert!(study.len() >= 4);
    for (j, e) in &study {
        assert!(
            ((e / j) / mass_ratio - 1.0).abs() < 0.1,
            "error ratio {} vs mass ratio {mass_ratio}",
            e / j
        );
    }
    assert!(
        study.windows(2).all(|w| w[1].0 < w[0].0 && w[1].1 < w[0].1),
        "the error must fall as λ terms are added"
    );
    assert!(
        (1_000.0..=30_000.0).contains(&d_e),
        "Epimetheus QP error {d_e} km not of the paper's order"
    );
    let least = value(arts, "text:distance/Janus-Epimetheus/least_distance_km");
    println!("least Janus-Epimetheus distance: {least:.0} km");
    assert!(least > 1_000.0 && least < 30_000.0);
}
