//! Physics and numerics checks of the built-in ephemeris: conservation laws
//! of the Saturn–Janus–Epimetheus integration, step-halving convergence, the horseshoe
//! (orbital swap) behaviour, the element conversions and the spline interpolation.
//!
//! All states are synthetic (a plausible Janus/Epimetheus-like horseshoe); measured numbers
//! are printed (run with `--nocapture`).

use janus_epimetheus::elements::{
    cartesian_to_elements, elements_to_cartesian, kepler_advance, CartesianState, ClassicalElements,
    OsculatingElements,
};
use janus_epimetheus::ephemeris::nbody::{
    body_state, synthetic_horseshoe_elements, SaturnSystemModel, ZonalGravity,
};
use janus_epimetheus::ephemeris::{
    integrate_ephemeris, EphemerisConfig, EphemerisError, NaturalCubicSpline, SampledEphemeris, UniformGrid,
};
use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::units::{DAYS_PER_JULIAN_YEAR, SECONDS_PER_DAY};
use std::sync::OnceLock;

mod common;

fn model() -> SaturnSystemModel {
    SaturnSystemModel::from_parameters(&Parameters::paper_default().unwrap()).unwrap()
}

fn initial_state(model: &SaturnSystemModel) -> [f64; 12] {
    let [janus, epimetheus] = synthetic_horseshoe_elements();
    model.state_from_elements(&janus, &epimetheus).unwrap()
}

/// The default ephemeris (1950–2050, 1 h output, default step), computed once per test binary.
fn century() -> &'static SampledEphemeris {
    static RUN: OnceLock<SampledEphemeris> = OnceLock::new();
    RUN.get_or_init(|| {
        let m = model();
        let start = std::time::Instant::now();
        let (eph, summary) = integrate_ephemeris(&m, &initial_state(&m), 0.0, &EphemerisConfig::default()).unwrap();
        eprintln!(
            "century run: {} epochs, step {} s, {} steps, {} force evaluations, {:.2} iterations/step, {:.2} s wall",
            eph.len(),
            summary.step_s,
            summary.stats.steps,
            summary.stats.force_evaluations,
            summary.stats.iterations as f64 / summary.stats.steps as f64,
            start.elapsed().as_secs_f64()
        );
        eph
    })
}

fn distance_km(a: &[f64], b: &[f64]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn default_grid_spans_1950_to_2050_hourly() {
    let eph = century();
    assert_eq!(eph.len(), 876_601);
    assert!((eph.time_days(0) + 50.0 * DAYS_PER_JULIAN_YEAR).abs() < 1e-9);
    assert!((eph.time_days(eph.len() - 1) - 50.0 * DAYS_PER_JULIAN_YEAR).abs() < 1e-9);
    // J2000 is an epoch of the grid and holds the initial state exactly.
    let m = model();
    let j2000 = (50.0 * DAYS_PER_JULIAN_YEAR * 24.0).round() as usize;
    assert_eq!(eph.state(j2000).unwrap(), &initial_state(&m));
}

#[test]
fn element_series_starts_from_the_initial_elements() {
    let m = model();
    let eph = century();
    let j2000 = (50.0 * DAYS_PER_JULIAN_YEAR * 24.0).round() as usize;
    for (body, el) in Body::BOTH.into_iter().zip(synthetic_horseshoe_elements()) {
        let series = eph.osculating_elements(body, m.two_body_mu_km3_s2(body)).unwrap();
        assert_eq!(series.len(), eph.len());
        let at_j2000 = series[j2000];
        assert!((at_j2000.semi_major_axis_km - el.semi_major_axis_km).abs() < 1e-8);
        assert!((at_j2000.z() - el.z()).norm() < 1e-12 && (at_j2000.zeta() - el.zeta()).norm() < 1e-12);
        // λ advances at ≈ n: after one hour by n·3600 s (mod 2π), to within the short-period terms.
        let n = el.mean_motion_rad_per_s(m.two_body_mu_km3_s2(body));
        let advance = janus_epimetheus::elements::angle_difference_rad(
            series[j2000 + 1].mean_longitude_rad,
            at_j2000.mean_longitude_rad,
        );
        assert!(
            (advance / (n * 3600.0) - 1.0).abs() < 0.02,
            "{body:?}: {advance} rad in 1 h"
        );
    }
}

#[test]
fn barycentric_energy_is_conserved_over_the_century() {
    let m = model();
    let eph = century();
    let e0 = m.barycentric_energy(&initial_state(&m));
    let worst = eph
        .states()
        .iter()
        .map(|s| ((m.barycentric_energy(s) - e0) / e0).abs())
        .fold(0.0f64, f64::max);
    eprintln!("max relative energy deviation over 100 y: {worst:.3e}");
    assert!(worst <= 1e-11, "relative energy drift {worst:e}");
}

#[test]
fn z_angular_momentum_is_conserved_over_the_century() {
    // Saturn's field is axisymmetric about z, so L_z of the three bodies is an exact invariant.
    let m = model();
    let eph = century();
    let l0 = m.barycentric_angular_momentum_z(&initial_state(&m));
    let worst = eph
        .states()
        .iter()
        .map(|s| ((m.barycentric_angular_momentum_z(s) - l0) / l0).abs())
        .fold(0.0f64, f64::max);
    eprintln!("max relative L_z deviation over 100 y: {worst:.3e}");
    assert!(worst <= 1e-11, "relative L_z drift {worst:e}");
}

/// Osculating semi-major axes (km) of both bodies, averaged over consecutive windows of
/// `window` samples (≈ one orbital period) to remove the short-period terms.
fn mean_semi_major_axes(
    m: &SaturnSystemModel,
    eph: &SampledEphemeris,
    first: usize,
    window: usize,
    samples: usize,
) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut i = first;
    while i + window <= first + samples {
        let mut acc = [0.0; 2];
        for k in i..i + window {
            for (b, body) in Body::BOTH.into_iter().enumerate() {
                let el = cartesian_to_elements(
                    &body_state(eph.state(k).unwrap(), body),
                    m.two_body_mu_km3_s2(body),
                )
                .unwrap();
                acc[b] += el.semi_major_axis_km;
            }
        }
        out.push([acc[0] / window as f64, acc[1] / window as f64]);
        i += window;
    }
    out
}

#[test]
fn satellites_swap_orbits_in_a_horseshoe_with_the_mass_ratio() {
    let m = model();
    let eph = century();
    let j2000 = (50.0 * DAYS_PER_JULIAN_YEAR * 24.0).round() as usize;
    let twenty_years = (20.0 * DAYS_PER_JULIAN_YEAR * 24.0) as usize;
    // Orbital period ≈ 16.7 h: average over 1-day windows of 24 samples (≈ 1.44 orbits).
    let means = mean_semi_major_axes(&m, eph, j2000, 24, twenty_years);
    // Count sign changes of a_J − a_E with a hysteresis of 10 km.
    let mut side = 0i32;
    let mut swaps = Vec::new();
    for (day, a) in means.iter().enumerate() {
        let d = a[0] - a[1];
        let s = if d > 10.0 {
            1
        } else if d < -10.0 {
            -1
        } else {
            0
        };
        if s != 0 && side != 0 && s != side {
            swaps.push(day);
        }
        if s != 0 {
            side = s;
        }
    }
    eprintln!("swaps in 20 y at days {swaps:?}");
    assert!(
        swaps.len() >= 3 && swaps.len() <= 8,
        "expected a few swaps in 20 y, got {}",
        swaps.len()
    );
    // Across a swap the semi-major axes move in opposite directions with m_J Δa_J ≈ −m_E Δa_E
    // (the Keplerian energy Σ −G M m/2a is conserved while the bodies are far apart, and
    // a_J ≈ a_E): compare the plateaus 100–300 days before and after each swap.
    let gm_ratio = m.satellite_gm_km3_s2[0] / m.satellite_gm_km3_s2[1];
    let plateau = |from: usize, to: usize| {
        let n = (to - from) as f64;
        let sum = means[from..to]
            .iter()
            .fold([0.0, 0.0], |acc, a| [acc[0] + a[0], acc[1] + a[1]]);
        [sum[0] / n, sum[1] / n]
    };
    for &day in swaps.iter().filter(|&&d| d >= 300 && d + 300 < means.len()) {
        let before = plateau(day - 300, day - 100);
        let after = plateau(day + 100, day + 300);
        let (da_j, da_e) = (after[0] - before[0], after[1] - before[1]);
        let ratio = -da_e / da_j;
        eprintln!("swap at day {day}: Δa_J = {da_j:.2} km, Δa_E = {da_e:.2} km, −Δa_E/Δa_J = {ratio:.3} (m_J/m_E = {gm_ratio:.3})");
        assert!(
            (ratio / gm_ratio - 1.0).abs() < 0.01,
            "swap at day {day}: ratio {ratio} vs mass ratio {gm_ratio}"
        );
    }
}

#[test]
fn halving_the_step_moves_positions_by_less_than_10_m_after_50_years() {
    let m = model();
    let init = initial_state(&m);
    let base = EphemerisConfig::default();
    // Output every 12 h to keep memory small; the integration step is the default one, then half.
    let default_outputs_per_half_day = (0.5 / base.output_step_days).round() as u32;
    let run = |steps_per_default_output: u32| {
        let config = EphemerisConfig {
            start_days: 0.0,
            end_days: 50.0 * DAYS_PER_JULIAN_YEAR,
            output_step_days: 0.5,
            steps_per_output: steps_per_default_output * default_outputs_per_half_day,
        };
        integrate_ephemeris(&m, &init, 0.0, &config).unwrap().0
    };
    let coarse = run(base.steps_per_output);
    let fine = run(2 * base.steps_per_output);
    let mut worst = [0.0f64; 2];
    for (a, b) in coarse.states().iter().zip(fine.states()) {
        worst[0] = worst[0].max(distance_km(&a[0..3], &b[0..3]));
        worst[1] = worst[1].max(distance_km(&a[6..9], &b[6..9]));
    }
    eprintln!(
        "step halving, max position difference over 50 y: Janus {:.3} m, Epimetheus {:.3} m",
        worst[0] * 1e3,
        worst[1] * 1e3
    );
    assert!(worst[0] <= 0.010 && worst[1] <= 0.010, "{worst:?} km");
}

#[test]
fn kepler_limit_keeps_elements_constant() {
    // No J-terms, a massless second body far out: Janus must follow the analytic Kepler
    // orbit with μ = G(M + m_J) (this also checks the μ convention of the elements).
    let gm_saturn = 3.7931272e7;
    let m = SaturnSystemModel::new(
        ZonalGravity {
            gm_km3_s2: gm_saturn,
            reference_radius_km: 60_330.0,
            j2_j4_j6: [0.0; 3],
        },
        [0.1266, 0.0],
    )
    .unwrap();
    let janus = OsculatingElements::from_classical(&ClassicalElements {
        semi_major_axis_km: 151_460.0,
        eccentricity: 0.007,
        inclination_rad: 0.003,
        longitude_of_pericentre_rad: 1.0,
        ascending_node_rad: -0.5,
        mean_longitude_rad: 0.2,
    });
    let far = OsculatingElements {
        semi_major_axis_km: 3.0e7,
        mean_longitude_rad: 0.0,
        k: 0.0,
        h: 0.0,
        q: 0.0,
        p: 0.0,
    };
    let init = m.state_from_elements(&janus, &far).unwrap();
    let config = EphemerisConfig {
        start_days: 0.0,
        end_days: 365.0,
        output_step_days: 1.0,
        steps_per_output: 48,
    };
    let (eph, _) = integrate_ephemeris(&m, &init, 0.0, &config).unwrap();
    let mu = m.two_body_mu_km3_s2(Body::Janus);
    let mut worst = 0.0f64;
    for i in 0..eph.len() {
        let exact = elements_to_cartesian(
            &kepler_advance(&janus, mu, eph.time_days(i) * SECONDS_PER_DAY),
            mu,
        )
        .unwrap();
        let got = eph.body_state(i, Body::Janus).unwrap();
        worst = worst.max(distance_km(&got.position_km, &exact.position_km));
    }
    eprintln!("Kepler limit, 1 y: max position error {:.3e} km", worst);
    // Using μ = GM instead of G(M + m_J) would shift Janus along its orbit by ½ (m_J/M) n t a ≈ 0.8 km
    // after a year; the integration must agree with the two-body solution far better than that.
    let wrong_mu_offset_km = m.satellite_gm_km3_s2[0] / gm_saturn
        * 0.5
        * janus.mean_motion_rad_per_s(mu)
        * 365.0
        * SECONDS_PER_DAY
        * 151_460.0;
    eprintln!("  (offset a wrong μ = GM would cause: {wrong_mu_offset_km:.2} km)");
    assert!(worst < 1e-3, "{worst} km");
}

/// A reproducible pseudo-random stream (SplitMix64) for synthetic states.
struct SplitMix(u64);
impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

fn relative_state_error(a: &CartesianState, b: &CartesianState) -> (f64, f64) {
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (
        distance_km(&a.position_km, &b.position_km) / norm(&b.position_km),
        distance_km(&a.velocity_km_s, &b.velocity_km_s) / norm(&b.velocity_km_s),
    )
}

#[test]
fn elements_round_trip_to_1e_12_including_near_circular_and_near_equatorial() {
    let mu = 3.7931272e7 + 0.1266;
    let mut rng = SplitMix(2027);
    let mut worst = (0.0f64, 0.0f64);
    for case in 0..3000 {
        // Thirds: general ellipses; near-circular (e down to 1e-12 and exactly 0); near-equatorial
        // (I down to 1e-12 and exactly 0).
        let (e, inc) = match case % 3 {
            0 => (rng.range(0.0, 0.9), rng.range(0.0, 3.0)),
            1 => (
                if case % 30 == 1 {
                    0.0
                } else {
                    10f64.powf(rng.range(-12.0, -2.0))
                },
                rng.range(0.0, 0.01),
            ),
            _ => (
                rng.range(0.0, 0.02),
                if case % 30 == 2 {
                    0.0
                } else {
                    10f64.powf(rng.range(-12.0, -2.0))
                },
            ),
        };
        let el = OsculatingElements::from_classical(&ClassicalElements {
            semi_major_axis_km: rng.range(1e5, 2e5),
            eccentricity: e,
            inclination_rad: inc,
            longitude_of_pericentre_rad: rng.range(-3.2, 3.2),
            ascending_node_rad: rng.range(-3.2, 3.2),
            mean_longitude_rad: rng.range(-3.2, 3.2),
        });
        let state = elements_to_cartesian(&el, mu).unwrap();
        let back = elements_to_cartesian(&cartesian_to_elements(&state, mu).unwrap(), mu).unwrap();
        let (dp, dv) = relative_state_error(&back, &state);
        worst = (worst.0.max(dp), worst.1.max(dv));
        // The regular elements themselves are recovered (no 0/0 at e = 0 or I = 0).
        let again = cartesian_to_elements(&state, mu).unwrap();
        assert!(
            (again.k - el.k).abs() < 1e-11 && (again.h - el.h).abs() < 1e-11,
            "case {case}: z"
        );
        assert!(
            (again.q - el.q).abs() < 1e-12 && (again.p - el.p).abs() < 1e-12,
            "case {case}: zeta"
        );
    }
    eprintln!(
        "element round trip: max relative position error {:.2e}, velocity {:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "{worst:?}");
}

#[test]
fn spline_error_falls_by_16_when_the_step_is_halved() {
    // Smooth two-component signal; errors measured at cell midpoints in the central half,
    // away from the natural end conditions (which are only second order).
    let f = |t: f64| [(1.3 * t).sin(), (0.7 * t + 0.4).cos() * 2.0];
    let error = |step: f64| {
        let len = (40.0 / step).round() as usize + 1;
        let grid = UniformGrid::new(0.0, step, len).unwrap();
        let spline = NaturalCubicSpline::new(grid, (0..len).map(|i| f(grid.time_days(i))).collect()).unwrap();
        let mut worst = 0.0f64;
        for i in len / 4..3 * len / 4 {
            let t = grid.time_days(i) + 0.5 * step;
            let s = spline.evaluate(t).unwrap();
            let exact = f(t);
            worst = worst.max((s[0] - exact[0]).abs()).max((s[1] - exact[1]).abs());
        }
        worst
    };
    let (e1, e2, e3) = (error(0.4), error(0.2), error(0.1));
    eprintln!(
        "spline convergence: {e1:.3e} {e2:.3e} {e3:.3e}, ratios {:.2} {:.2}",
        e1 / e2,
        e2 / e3
    );
    for ratio in [e1 / e2, e2 / e3] {
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }
}

#[test]
fn spline_derivative_of_positions_matches_velocities() {
    // d/dt of the position spline (per day) must approach the integrated velocity (km/s).
    let eph = century();
    let j2000 = (50.0 * DAYS_PER_JULIAN_YEAR * 24.0).round() as usize;
    let local = SampledEphemeris::new(
        UniformGrid::new(eph.time_days(j2000 - 2000), eph.grid().step_days(), 4001).unwrap(),
        eph.states()[j2000 - 2000..j2000 + 2001].to_vec(),
    )
    .unwrap();
    let spline = local.to_spline().unwrap();
    let mut worst = 0.0f64;
    for i in 1000..3000 {
        let t = local.time_days(i);
        let (_, d) = spline.evaluate_with_derivative(t).unwrap();
        let s = local.state(i).unwrap();
        for o in [0, 6] {
            let speed = (s[o + 3].powi(2) + s[o + 4].powi(2) + s[o + 5].powi(2)).sqrt();
            for c in o..o + 3 {
                worst = worst.max((d[c] / SECONDS_PER_DAY - s[c + 3]).abs() / speed);
            }
        }
    }
    eprintln!("spline velocity at nodes: max relative error {worst:.2e}");
    // At the nodes the spline derivative is fourth-order accurate: ~ (nΔ)^4/180 ≈ 1e-4.
    assert!(worst < 3e-4, "{worst}");
    assert!(matches!(
        spline.evaluate(local.time_days(0) - 1.0),
        Err(janus_epimetheus::ephemeris::SplineError::OutsideGrid { .. })
    ));
}

#[test]
fn held_out_interpolation_errors_at_3_h_and_1_h_steps() {
    // As in the paper (§2.3): build the spline on a grid of step Δ, evaluate it at the dates
    // left out (midpoints), compare with the integrator there. Needs the states every 30 min.
    let m = model();
    let base = EphemerisConfig::default();
    let step_s = base.output_step_days * SECONDS_PER_DAY / base.steps_per_output as f64;
    let half_hour_steps = ((1800.0 / step_s).round() as u32).max(1);
    let config = EphemerisConfig {
        output_step_days: 1.0 / 48.0,
        steps_per_output: half_hour_steps,
        ..base
    };
    let (dense, _) = integrate_ephemeris(&m, &initial_state(&m), 0.0, &config).unwrap();
    let mut report = Vec::new();
    for (hours, stride) in [(3.0, 6usize), (1.0, 2usize)] {
        let coarse = dense.subsample(0, stride).unwrap();
        let spline = coarse.to_spline().unwrap();
        // The natural end conditions (zero curvature) are wrong for an orbit and spoil the
        // first and last cells (an O(Δ²) error decaying like 0.27 per cell): report the whole
        // span and the span without its first and last 2 days separately.
        let mut spline_all = [0.0f64; 2];
        let mut spline_worst = [0.0f64; 2];
        let mut hermite_worst = [0.0f64; 2];
        let margin_days = 2.0;
        for i in (stride / 2..dense.len()).step_by(stride) {
            let t = dense.time_days(i);
            if t > coarse.grid().end_days() {
                break;
            }
            let interior =
                t > coarse.grid().start_days() + margin_days && t < coarse.grid().end_days() - margin_days;
            let truth = dense.state(i).unwrap();
            let s = spline.evaluate(t).unwrap();
            let h = coarse.hermite_positions_km(t).unwrap();
            for b in 0..2 {
                let e = distance_km(&s[6 * b..6 * b + 3], &truth[6 * b..6 * b + 3]);
                spline_all[b] = spline_all[b].max(e);
                if interior {
                    spline_worst[b] = spline_worst[b].max(e);
                }
                hermite_worst[b] = hermite_worst[b].max(distance_km(&h[b], &truth[6 * b..6 * b + 3]));
            }
        }
        eprintln!(
            "held-out at {hours} h: spline max error Janus {:.3} km, Epimetheus {:.3} km (with the end cells: {:.1}, {:.1} km); cubic Hermite {:.4} km, {:.4} km",
            spline_worst[0], spline_worst[1], spline_all[0], spline_all[1], hermite_worst[0], hermite_worst[1]
        );
        report.push((spline_worst, hermite_worst));
    }
    let (s3, h3) = report[0];
    let (s1, h1) = report[1];
    let [janus, epimetheus] = synthetic_horseshoe_elements();
    for (b, el) in [janus, epimetheus].iter().enumerate() {
        // Leading-order midpoint error of both interpolants: Δ⁴ |x⁗| / 384 with |x⁗| ≈ n⁴ a for
        // a near-circular orbit; eccentricity adds terms at 2n of relative size ≈ 2⁴ e.
        let n = el.mean_motion_rad_per_s(m.two_body_mu_km3_s2(Body::BOTH[b]));
        let theory_km = (n * 3600.0).powi(4) * el.semi_major_axis_km / 384.0;
        let e = el.eccentricity();
        for (name, value) in [("spline", s1[b]), ("Hermite", h1[b])] {
            let r = value / theory_km;
            eprintln!("  body {b}: {name} 1 h error / (nΔ)⁴a/384 = {r:.3}");
        }
        // Hermite: leading term within its eccentricity (≈ 2⁴ e) and J2 (< 2 %) corrections.
        let r = h1[b] / theory_km;
        assert!(
            r > 1.0 && r < 1.0 + 16.0 * e + 0.02,
            "body {b}: Hermite {} km vs {theory_km} km",
            h1[b]
        );
        // Spline: same leading term as Hermite at midpoints; they differ at the next order.
        assert!(
            (s1[b] / h1[b] - 1.0).abs() < 0.1,
            "body {b}: spline {} km vs Hermite {} km",
            s1[b],
            h1[b]
        );
        // Hermite is fourth order (its next term is O(Δ⁶)): 3 h / 1 h ≈ 3⁴ = 81.
        let ratio_h = h3[b] / h1[b];
        assert!(
            ratio_h > 70.0 && ratio_h < 90.0,
            "body {b}: Hermite error ratio = {ratio_h}"
        );
        // At 3 h (nΔ ≈ 1.1 rad) the spline is past its asymptotic regime: worse than 81×.
        assert!(
            s3[b] / s1[b] > 81.0,
            "body {b}: spline 3 h / 1 h = {}",
            s3[b] / s1[b]
        );
    }
}

#[test]
fn bad_configurations_are_errors_naming_the_setting() {
    let m = model();
    let init = initial_state(&m);
    let off_grid = EphemerisConfig {
        start_days: 0.0,
        end_days: 1.0,
        output_step_days: 0.3,
        steps_per_output: 1,
    };
    let err = integrate_ephemeris(&m, &init, 0.0, &off_grid).unwrap_err();
    assert!(
        matches!(
            err,
            EphemerisError::InvalidConfig {
                parameter: "end_days",
                ..
            }
        ),
        "{err}"
    );
    let bad_epoch = EphemerisConfig {
        start_days: 0.0,
        end_days: 1.0,
        output_step_days: 0.25,
        steps_per_output: 1,
    };
    let err = integrate_ephemeris(&m, &init, 0.1, &bad_epoch).unwrap_err();
    assert!(err.to_string().contains("initial_epoch_days"), "{err}");
    let mut nan = init;
    nan[4] = f64::NAN;
    assert!(integrate_ephemeris(&m, &nan, 0.0, &bad_epoch).is_err());
    let zero_steps = EphemerisConfig {
        steps_per_output: 0,
        ..bad_epoch
    };
    assert!(integrate_ephemeris(&m, &init, 0.0, &zero_steps)
        .unwrap_err()
        .to_string()
        .contains("steps_per_output"));
}

/// Runs the `ephemeris` binary in `dir` (no fit file there: it uses the committed fit).
fn run_ephemeris_binary(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_ephemeris"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn binary_exports_csv_states_and_the_initial_state_json() {
    use janus_epimetheus::ephemeris::builtin::committed_initial_elements;
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("states.csv");
    let out = run_ephemeris_binary(
        dir.path(),
        &[
            "--export",
            csv.to_str().unwrap(),
            "--step",
            "10min",
            "--from",
            "1999.995",
            "--to",
            "2000.005",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_tdb_days_from_j2000,body,x,y,z,vx,vy,vz"));
    let rows: Vec<(f64, String, [f64; 6])> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 8, "{l}");
            let mut v = [0.0; 6];
            for c in 0..6 {
                v[c] = f[2 + c].parse().unwrap();
            }
            (f[0].parse().unwrap(), f[1].to_string(), v)
        })
        .collect();
    // Epochs J2000 + k·10 min inside ±0.005 y, each with Janus then Epimetheus.
    let step = 10.0 / 1440.0;
    let span = 0.005 * DAYS_PER_JULIAN_YEAR;
    let expected_epochs = 2 * (span / step).floor() as usize + 1;
    assert_eq!(rows.len(), 2 * expected_epochs);
    for (i, pair) in rows.chunks(2).enumerate() {
        assert_eq!((pair[0].1.as_str(), pair[1].1.as_str()), ("Janus", "Epimetheus"));
        assert_eq!(pair[0].0, pair[1].0);
        let k = pair[0].0 / step;
        assert!(
            (k - k.round()).abs() < 1e-6 && pair[0].0.abs() <= span + 1e-9,
            "row {i}: t = {}",
            pair[0].0
        );
    }
    // At J2000 the rows are the committed fitted state (to the printed mm and µm/s).
    let m = model();
    let state = committed_initial_elements().unwrap().state(&m).unwrap();
    let j2000 = rows.iter().position(|r| r.0 == 0.0).unwrap();
    for b in 0..2 {
        let v = rows[j2000 + b].2;
        for c in 0..3 {
            assert!(
                (v[c] - state[6 * b + c]).abs() <= 5e-7 && (v[3 + c] - state[6 * b + 3 + c]).abs() <= 5e-10
            );
        }
    }
    // The velocity column is the time derivative of the position column: a 4th-order central
    // difference over 10-min spacing agrees to its truncation error, ≈ (nΔ)⁴/30 relative.
    let n_delta = 2.0 * std::f64::consts::PI / (16.7 * 60.0) * 10.0;
    let bound = 2.0 * n_delta.powi(4) / 30.0;
    let mut worst = 0.0f64;
    for b in 0..2 {
        let body_rows: Vec<&[f64; 6]> = rows.iter().skip(b).step_by(2).map(|r| &r.2).collect();
        for i in 2..body_rows.len() - 2 {
            let speed = (body_rows[i][3].powi(2) + body_rows[i][4].powi(2) + body_rows[i][5].powi(2)).sqrt();
            for c in 0..3 {
                let d = (-body_rows[i + 2][c] + 8.0 * body_rows[i + 1][c] - 8.0 * body_rows[i - 1][c]
                    + body_rows[i - 2][c])
                    / (12.0 * step * SECONDS_PER_DAY);
                worst = worst.max((d - body_rows[i][3 + c]).abs() / speed);
            }
        }
    }
    eprintln!("CSV export: velocity vs differentiated positions, max relative difference {worst:.2e} (bound {bound:.2e})");
    assert!(worst < bound, "{worst}");

    // --initial-state: the JSON state turns back into the fitted elements with the JSON's GM values.
    let out = run_ephemeris_binary(dir.path(), &["--initial-state"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["epoch_jd_tdb"], 2_451_545.0);
    assert_eq!(json["time_scale"], "TDB");
    let gm_saturn = json["saturn_gm_km3_s2"].as_f64().unwrap();
    assert!(json["j2"].as_f64().unwrap() > 0.0 && json["frame"].as_str().unwrap().contains("equator"));
    for (b, body) in json["bodies"].as_array().unwrap().iter().enumerate() {
        let vec3 = |k: &str| -> [f64; 3] {
            let a = body[k].as_array().unwrap();
            [
                a[0].as_f64().unwrap(),
                a[1].as_f64().unwrap(),
                a[2].as_f64().unwrap(),
            ]
        };
        let st = CartesianState {
            position_km: vec3("position_km"),
            velocity_km_s: vec3("velocity_km_s"),
        };
        let el = cartesian_to_elements(&st, gm_saturn + body["gm_km3_s2"].as_f64().unwrap()).unwrap();
        let fitted: Vec<f64> = body["fitted_elements"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert!((el.semi_major_axis_km - fitted[0]).abs() < 1e-8, "{b}: a");
        assert!(
            janus_epimetheus::elements::angle_difference_rad(el.mean_longitude_rad, fitted[1]).abs() < 1e-12
        );
        for (got, want) in [el.k, el.h, el.q, el.p].iter().zip(&fitted[2..]) {
            assert!((got - want).abs() < 1e-12);
        }
        assert_eq!(st.position_km, [state[6 * b], state[6 * b + 1], state[6 * b + 2]]);
    }
}

#[test]
fn binary_rejects_bad_flags_naming_them_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("never.csv");
    let path = csv.to_str().unwrap();
    for (args, flag) in [
        (vec!["--export", path, "--step", "0h"], "--step `0h`"),
        (
            vec!["--export", path, "--step", "1 fortnight"],
            "--step `1 fortnight`",
        ),
        (vec!["--export", path, "--from", "19x0"], "--from `19x0`"),
        (vec!["--export", path, "--from", "2001", "--to", "2000"], "--to"),
        (
            vec![
                "--export", path, "--from", "2000.001", "--to", "2000.002", "--step", "1d",
            ],
            "--step",
        ),
    ] {
        let out = run_ephemeris_binary(dir.path(), &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
    assert!(
        std::fs::read_dir(dir.path()).unwrap().next().is_none(),
        "a file was left behind"
    );
    let out = run_ephemeris_binary(dir.path(), &[]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn hourly_ephemeris_disk_cache_reuses_detects_corruption_and_keys_on_the_parameters() {
    use janus_epimetheus::cache::{Cache, CacheOutcome};
    use janus_epimetheus::pipeline::ephemeris::cached_builtin_ephemeris;
    let dir = tempfile::tempdir().unwrap();
    let cache = Cache::in_directory(dir.path(), false);
    let params = Parameters::paper_default().unwrap();
    let config = EphemerisConfig {
        start_days: -30.0,
        end_days: 30.0,
        ..EphemerisConfig::default()
    };
    let same = |a: &SampledEphemeris, b: &SampledEphemeris| {
        a.len() == b.len()
            && a.grid() == b.grid()
            && a.states()
                .iter()
                .zip(b.states())
                .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()))
    };
    let (first, outcome) = cached_builtin_ephemeris(&cache, &params, &config).unwrap();
    assert_eq!(outcome, CacheOutcome::Computed);
    assert_eq!(first.len(), 60 * 24 + 1);
    let (second, outcome) = cached_builtin_ephemeris(&cache, &params, &config).unwrap();
    assert_eq!(outcome, CacheOutcome::Hit);
    assert!(
        same(&first, &second),
        "the cached ephemeris must be bit-identical"
    );
    // Flip one bit in the middle of the stored states: detected, recomputed, rewritten.
    let entry: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "f64"))
        .collect();
    assert_eq!(entry.len(), 1);
    let mut bytes = std::fs::read(&entry[0]).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x01;
    std::fs::write(&entry[0], &bytes).unwrap();
    let (third, outcome) = cached_builtin_ephemeris(&cache, &params, &config).unwrap();
    assert!(
        matches!(outcome, CacheOutcome::RecomputedCorrupt(ref r) if r.to_string().contains("checksum")),
        "{outcome:?}"
    );
    assert!(same(&first, &third));
    assert_eq!(
        cached_builtin_ephemeris(&cache, &params, &config).unwrap().1,
        CacheOutcome::Hit
    );
    // Another J2 is another key: computed afresh, and different.
    let mut other = params.clone();
    other.saturn.j2 *= 1.0 + 1e-6;
    let (changed, outcome) = cached_builtin_ephemeris(&cache, &other, &config).unwrap();
    assert_eq!(outcome, CacheOutcome::Computed);
    assert!(!same(&first, &changed));
}

#[test]
fn flat_layout_round_trips_and_rejects_inconsistent_arrays() {
    let eph = century().subsample(0, 10_000).unwrap();
    let flat = eph.to_flat_f64();
    let back = SampledEphemeris::from_flat_f64(&flat).unwrap();
    assert_eq!(back.states(), eph.states());
    assert_eq!(back.grid(), eph.grid());
    assert!(SampledEphemeris::from_flat_f64(&flat[..flat.len() - 1]).is_err());
    assert!(SampledEphemeris::from_flat_f64(&flat[..2]).is_err());
    let mut bad_count = flat.clone();
    bad_count[2] = 1.5;
    assert!(SampledEphemeris::from_flat_f64(&bad_count)
        .unwrap_err()
        .to_string()
        .contains("epoch count"));
}

/// The committed fit and the published representation it was fitted to.
fn committed_fit_and_representation() -> (
    janus_epimetheus::ephemeris::fit::FitResult,
    janus_epimetheus::ephemeris::representation::OrbitalRepresentation,
) {
    use janus_epimetheus::ephemeris::builtin::{parse_fit, EMBEDDED_FIT_TOML};
    use janus_epimetheus::paper::orbital_representation::published_orbital_representation;
    let fit = parse_fit(EMBEDDED_FIT_TOML, "data/ephemeris-fit.toml").unwrap();
    (
        fit,
        published_orbital_representation(common::published_set()).unwrap(),
    )
}

/// Asserts that `rerun` lies within the committed 1σ of `committed` in every parameter.
fn assert_within_committed_sigma(
    committed: &janus_epimetheus::ephemeris::fit::FitResult,
    rerun: &janus_epimetheus::ephemeris::fit::InitialElements,
) {
    let flat = |e: &janus_epimetheus::ephemeris::fit::InitialElements| [e.janus, e.epimetheus].concat();
    for (j, ((a, b), s)) in flat(rerun)
        .iter()
        .zip(flat(&committed.fitted))
        .zip(committed.sigma)
        .enumerate()
    {
        eprintln!("parameter {j}: moved by {:.3e} ({:.3} σ)", a - b, (a - b) / s);
        assert!((a - b).abs() <= s, "parameter {j} moved by {} > σ = {s}", a - b);
    }
}

#[test]
fn the_committed_fit_was_made_with_the_shipped_force_model() {
    // The fitted state only reproduces the published representation under the force model it
    // was fitted with; the parameter file and the fit file must agree on the perturber rings.
    let (committed, _) = committed_fit_and_representation();
    let shipped = Parameters::paper_default()
        .unwrap()
        .ephemeris_model
        .perturber_rings;
    assert_eq!(
        committed.perturber_rings, shipped,
        "data/ephemeris-fit.toml vs [ephemeris_model] in data/parameters.toml"
    );
}

#[test]
fn an_iteration_from_the_committed_fit_stays_within_its_uncertainty() {
    // Cheap form of the rerun check: the committed state solves the element-wise equations of
    // the final stage (±50 y, every 2.5 d, swaps excluded), so one more iteration there must not
    // move it beyond its 1σ, and the residuals there are the committed ones.
    use janus_epimetheus::ephemeris::fit::{fit_to_representation, FitOptions};
    let (committed, rep) = committed_fit_and_representation();
    let last = committed.stages.last().unwrap();
    let options = FitOptions {
        stage_half_spans_years: vec![last.half_span_years],
        max_iterations_per_stage: 1,
        ..FitOptions::default()
    };
    let clock = std::time::Instant::now();
    let rerun =
        fit_to_representation(&model(), &rep, committed.fitted, &options, |p| eprintln!("{p}")).unwrap();
    let stage = &rerun.stages[0];
    eprintln!(
        "one iteration on ±{} y: rms {:.4} → {:.4} km (committed {:.4} km), {:.0} s",
        last.half_span_years,
        stage.rms_start_km,
        stage.rms_end_km,
        last.rms_end_km,
        clock.elapsed().as_secs_f64()
    );
    assert_eq!(stage.compared_epochs, last.compared_epochs);
    // The cost at the committed state is the committed final cost (same objective, same state).
    assert!((stage.rms_start_km / last.rms_end_km - 1.0).abs() < 1e-6);
    assert!((stage.rms_end_km / stage.rms_start_km - 1.0).abs() < 1e-3);
    assert_within_committed_sigma(&committed, &rerun.fitted);
}

#[test]
fn the_full_fit_rerun_from_the_committed_starting_guess_lands_on_the_committed_state() {
    // The committed state was made as the binary makes it: `ephemeris --fit` (the staged fit)
    // then `ephemeris --refine` (the last stage iterated again until its steps are below
    // 0.3σ). The whole fit takes minutes (the Jacobian columns run in parallel).
    use janus_epimetheus::ephemeris::fit::{fit_to_representation, refine_fit, FitOptions};
    let (committed, rep) = committed_fit_and_representation();
    let staged = fit_to_representation(
        &model(),
        &rep,
        committed.initial_guess,
        &FitOptions::default(),
        |p| eprintln!("{p}"),
    )
    .unwrap();
    let rerun = refine_fit(&model(), &rep, &staged, &FitOptions::default(), |p| {
        eprintln!("refinement {p}")
    })
    .unwrap();
    assert_within_committed_sigma(&committed, &rerun.fitted);
    let (a, b) = (
        rerun.stages.last().unwrap().rms_end_km,
        committed.stages.last().unwrap().rms_end_km,
    );
    assert!((a / b - 1.0).abs() < 1e-3, "final rms {a} vs committed {b}");
}

#[cfg(not(feature = "spk"))]
#[test]
fn spk_source_without_the_feature_is_an_error_saying_how_to_enable_it() {
    let err = janus_epimetheus::pipeline::ephemeris::spk_ephemeris(std::path::Path::new("/data/sat441.bsp"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("spk:/data/sat441.bsp") && err.contains("--features spk"),
        "{err}"
    );
}

#[test]
fn perturber_rings_change_the_node_rate_as_the_laplace_plane_formula_says() {
    // The ring field changes the node rate of a circular orbit by (A″ + 2A′/ρ)/(2n); to first
    // order in the masses this is the classical secular rate −(1/4) n (mᵢ/M♄) α² b_{3/2}^{(1)}(α)
    // of equ:omegi, computed independently in analytic::laplace (Laplace coefficient by
    // quadrature). That formula assumes Kepler's n² ρ³ = GM♄, so both use Kepler's n here.
    use janus_epimetheus::analytic::laplace::perturber_node_rate;
    use janus_epimetheus::ephemeris::rings::RingField;
    let params = Parameters::paper_default().unwrap();
    let rings = RingField::from_perturbers(&params.laplace.perturber).unwrap();
    for rho_km in [149_500.0, 151_460.0, 154_000.0] {
        let n_rad_s = (params.saturn.gm_km3_s2 / (rho_km * rho_km * rho_km)).sqrt();
        let n_rad_y = n_rad_s * DAYS_PER_JULIAN_YEAR * SECONDS_PER_DAY;
        let ring_rate =
            rings.node_rate_change_rad_s(rho_km, n_rad_s) * DAYS_PER_JULIAN_YEAR * SECONDS_PER_DAY;
        let formula: f64 = params
            .laplace
            .perturber
            .iter()
            .map(|p| {
                perturber_node_rate(
                    n_rad_y,
                    p.gm_km3_s2,
                    params.saturn.gm_km3_s2,
                    rho_km,
                    p.semi_major_axis_km,
                )
                .unwrap()
            })
            .sum();
        eprintln!("ρ = {rho_km} km: ring field {ring_rate:.9e} rad/y, equ:omegi {formula:.9e} rad/y");
        // Agreement to the truncation of the tabulated field (1e-7 of its largest coefficient).
        assert!(
            ring_rate < 0.0 && (ring_rate / formula - 1.0).abs() < 1e-6,
            "{ring_rate} vs {formula}"
        );
    }
}

#[test]
fn perturber_rings_are_a_switch_and_conserve_the_invariants() {
    // On in data/parameters.toml (the committed fit is made with them); the switch off drops the
    // ring field, a small static outward pull; on, the model keeps the energy and L_z invariants.
    let with = model();
    assert!(with.rings.is_some());
    let mut params = Parameters::paper_default().unwrap();
    params.ephemeris_model.perturber_rings = false;
    let without = SaturnSystemModel::from_parameters(&params).unwrap();
    assert!(without.rings.is_none());
    let r = [151_460.0, 0.0, 0.0];
    let (a, b) = (
        with.central_field_km_s2(&r)[0],
        without.central_field_km_s2(&r)[0],
    );
    let relative = (a - b) / b;
    eprintln!("radial field change by the rings at 151,460 km: {relative:.3e}");
    assert!(relative < 0.0 && relative > -1e-5, "{relative}");
    let start = initial_state(&with);
    let config = EphemerisConfig {
        start_days: 0.0,
        end_days: 10.0 * DAYS_PER_JULIAN_YEAR,
        output_step_days: 0.5,
        steps_per_output: 24,
    };
    let (eph, _) = integrate_ephemeris(&with, &start, 0.0, &config).unwrap();
    let (e0, l0) = (
        with.barycentric_energy(&start),
        with.barycentric_angular_momentum_z(&start),
    );
    let worst_e = eph
        .states()
        .iter()
        .map(|s| ((with.barycentric_energy(s) - e0) / e0).abs())
        .fold(0.0f64, f64::max);
    let worst_l = eph
        .states()
        .iter()
        .map(|s| ((with.barycentric_angular_momentum_z(s) - l0) / l0).abs())
        .fold(0.0f64, f64::max);
    eprintln!("with rings, 10 y: max relative energy deviation {worst_e:.2e}, L_z {worst_l:.2e}");
    assert!(worst_e <= 1e-12 && worst_l <= 1e-12, "{worst_e:e} {worst_l:e}");
}
