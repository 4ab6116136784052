//! The oracle of the rotation model: an independent formulation of the same physics.
//!
//! The model integrates Hamilton's equations `equ:equhamil` of `equ:Htotal` in modified
//! Andoyer variables. The oracle integrates Euler's rigid-body equations with a quaternion
//! attitude under the gravity-gradient torque of Saturn, 3 (G M♄/d³)(1 + (5/2) J2♄ (R♄/d)²)
//! (ŝ × I ŝ) — the torque of the potential `equ:Vpert1` + `equ:Vpert2` — with ŝ the
//! body-frame unit vector towards Saturn. Both start from the same state (Andoyer →
//! attitude + angular velocity) and see the same Keplerian orbit; their long axes f1 must
//! agree. Both are integrated by the same classical RK4 with a small fixed step, whose own
//! error is measured by step halving.

use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::rotation::andoyer::{
    angular_momentum_inertial, angular_velocity_body, inertial_to_body_matrix, long_axis_equ_f1,
    long_axis_inertial, transpose, AndoyerVariables, InertiaRatios, ModifiedAndoyer,
};
use janus_epimetheus::rotation::hamiltonian::{RotationEquations, RotationModel, SaturnField};
use janus_epimetheus::rotation::orbit_input::{KeplerianPrecessingOrbit, OrbitInput};
use std::f64::consts::PI;

const DAYS_PER_YEAR: f64 = 365.25;

/// Classical fourth-order Runge–Kutta with a fixed step; `observe` is called at every step.
fn rk4<F, O>(mut f: F, t0: f64, y0: &[f64], step: f64, steps: usize, mut observe: O) -> Vec<f64>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(usize, f64, &[f64]),
{
    let n = y0.len();
    let mut y = y0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    let mut t = t0;
    observe(0, t, &y);
    for i in 0..steps {
        f(t, &y, &mut k1);
        for j in 0..n {
            tmp[j] = y[j] + 0.5 * step * k1[j];
        }
        f(t + 0.5 * step, &tmp, &mut k2);
        for j in 0..n {
            tmp[j] = y[j] + 0.5 * step * k2[j];
        }
        f(t + 0.5 * step, &tmp, &mut k3);
        for j in 0..n {
            tmp[j] = y[j] + step * k3[j];
        }
        f(t + step, &tmp, &mut k4);
        for j in 0..n {
            y[j] += step / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        t = t0 + (i + 1) as f64 * step;
        observe(i + 1, t, &y);
    }
    y
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn angle_between(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let c = cross(a, b);
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    norm(&c).atan2(dot)
}

/// Rotation matrix (body → inertial) of a quaternion (w, x, y, z), normalised first.
fn quaternion_to_matrix(q: &[f64]) -> [[f64; 3]; 3] {
    let s = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (w, x, y, z) = (q[0] / s, q[1] / s, q[2] / s, q[3] / s);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Quaternion of a rotation matrix (Shepperd's branch choice).
fn matrix_to_quaternion(m: &[[f64; 3]; 3]) -> [f64; 4] {
    let trace = m[0][0] + m[1][1] + m[2][2];
    let candidates = [trace, m[0][0], m[1][1], m[2][2]];
    let largest = (0..4)
        .max_by(|&i, &j| candidates[i].total_cmp(&candidates[j]))
        .unwrap();
    match largest {
        0 => {
            let w = 0.5 * (1.0 + trace).sqrt();
            [
                w,
                (m[2][1] - m[1][2]) / (4.0 * w),
                (m[0][2] - m[2][0]) / (4.0 * w),
                (m[1][0] - m[0][1]) / (4.0 * w),
            ]
        }
        1 => {
            let x = 0.5 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
            [
                (m[2][1] - m[1][2]) / (4.0 * x),
                x,
                (m[0][1] + m[1][0]) / (4.0 * x),
                (m[0][2] + m[2][0]) / (4.0 * x),
            ]
        }
        2 => {
            let y = 0.5 * (1.0 - m[0][0] + m[1][1] - m[2][2]).sqrt();
            [
                (m[0][2] - m[2][0]) / (4.0 * y),
                (m[0][1] + m[1][0]) / (4.0 * y),
                y,
                (m[1][2] + m[2][1]) / (4.0 * y),
            ]
        }
        _ => {
            let z = 0.5 * (1.0 - m[0][0] - m[1][1] + m[2][2]).sqrt();
            [
                (m[1][0] - m[0][1]) / (4.0 * z),
                (m[0][2] + m[2][0]) / (4.0 * z),
                (m[1][2] + m[2][1]) / (4.0 * z),
                z,
            ]
        }
    }
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// Euler's equations with a quaternion attitude; state (w, x, y, z, ω1, ω2, ω3), ω in rad/day
/// in the body frame, moments in units of C.
struct EulerOracle<O: OrbitInput> {
    inertia: InertiaRatios,
    saturn: Option<SaturnField>,
    orbit: O,
}

impl<O: OrbitInput> EulerOracle<O> {
    fn derivative(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (w, x, yy, z) = (y[0], y[1], y[2], y[3]);
        let omega = [y[4], y[5], y[6]];
        // q̇ = ½ q ⊗ (0, ω)
        dy[0] = -0.5 * (x * omega[0] + yy * omega[1] + z * omega[2]);
        dy[1] = 0.5 * (w * omega[0] + yy * omega[2] - z * omega[1]);
        dy[2] = 0.5 * (w * omega[1] + z * omega[0] - x * omega[2]);
        dy[3] = 0.5 * (w * omega[2] + x * omega[1] - yy * omega[0]);
        let moments = [self.inertia.a_over_c, self.inertia.b_over_c, 1.0];
        let l = [
            moments[0] * omega[0],
            moments[1] * omega[1],
            moments[2] * omega[2],
        ];
        let gyro = cross(&omega, &l);
        let mut torque = [0.0; 3];
        if let Some(field) = self.saturn {
            let g = self.orbit.saturn_geometry(t).expect("orbit span covers the test");
            let body_to_inertial = quaternion_to_matrix(&y[0..4]);
            let s = mat_t_vec(&body_to_inertial, &g.direction_inertial);
            let is = [moments[0] * s[0], moments[1] * s[1], moments[2] * s[2]];
            let c = cross(&s, &is);
            let k = 3.0 * field.tidal_strength_per_day2(g.distance_km);
            torque = [k * c[0], k * c[1], k * c[2]];
        }
        for i in 0..3 {
            dy[4 + i] = (torque[i] - gyro[i]) / moments[i];
        }
    }
}

fn janus_orbit() -> KeplerianPrecessingOrbit {
    KeplerianPrecessingOrbit {
        semi_major_axis_km: 151_450.0,
        eccentricity: 0.0068,
        inclination_rad: 3.0e-3,
        mean_motion_rad_per_day: 3304.0143 / DAYS_PER_YEAR,
        mean_longitude_at_epoch_rad: 0.4,
        node_at_epoch_rad: 1.3,
        node_rate_rad_per_day: -13.04 / DAYS_PER_YEAR,
        pericentre_at_epoch_rad: -0.9,
        pericentre_rate_rad_per_day: 13.1 / DAYS_PER_YEAR,
        epoch_days: 0.0,
        span_days: (0.0, 31.0),
    }
}

/// A state near the synchronous equilibrium but with every degree of freedom excited:
/// longitude offset 0.05 rad, spin 1 % fast, K = 0.02 rad, wobble J = 0.01 rad.
fn initial_state(orbit: &KeplerianPrecessingOrbit) -> ModifiedAndoyer {
    let (lambda, node, _) = orbit.angles_at(0.0);
    let l: f64 = 0.7;
    let h = node + 0.2;
    let p = lambda + PI + 0.05;
    let g = p - l - h;
    AndoyerVariables::from_angles(l, g, h, 1.01, 0.01, 0.02)
        .unwrap()
        .to_modified()
        .unwrap()
}

struct Comparison {
    model_seconds: f64,
    model_evaluations: u64,
    max_f1_angle_rad: f64,
    max_momentum_direction_angle_rad: f64,
    final_model: Vec<f64>,
}

fn compare(
    model: RotationModel,
    orbit: KeplerianPrecessingOrbit,
    start: ModifiedAndoyer,
    step: f64,
    days: f64,
) -> Comparison {
    let steps = (days / step).round() as usize;
    let sample_every = (0.25 / step).round() as usize;
    // The model.
    let mut equations = RotationEquations::new(model, orbit);
    let mut model_f1 = Vec::new();
    let mut model_momentum = Vec::new();
    let timer = std::time::Instant::now();
    let final_model = rk4(
        |t, y, dy| equations.derivative(t, y, dy).expect("model right-hand side"),
        0.0,
        &start.to_array(),
        step,
        steps,
        |i, _t, y| {
            if i % sample_every == 0 {
                let state = ModifiedAndoyer::from_array(&y.try_into().unwrap()).unwrap();
                model_f1.push(long_axis_inertial(&state));
                model_momentum.push(angular_momentum_inertial(&state));
            }
        },
    );
    let model_seconds = timer.elapsed().as_secs_f64();
    let model_evaluations = equations.evaluations;
    // The oracle, from the same initial attitude and angular velocity.
    let inertial_to_body = inertial_to_body_matrix(&start.to_array());
    let q0 = matrix_to_quaternion(&transpose(&inertial_to_body));
    let n = model.normalising_mean_motion_rad_per_day;
    let omega0 = angular_velocity_body(&start, &model.inertia, n);
    let oracle = EulerOracle {
        inertia: model.inertia,
        saturn: model.saturn,
        orbit,
    };
    let y0 = [q0[0], q0[1], q0[2], q0[3], omega0[0], omega0[1], omega0[2]];
    let mut max_f1 = 0.0_f64;
    let mut max_momentum = 0.0_f64;
    let mut sample = 0;
    rk4(
        |t, y, dy| oracle.derivative(t, y, dy),
        0.0,
        &y0,
        step,
        steps,
        |i, _t, y| {
            if i % sample_every == 0 {
                let m = quaternion_to_matrix(&y[0..4]);
                let f1 = [m[0][0], m[1][0], m[2][0]];
                max_f1 = max_f1.max(angle_between(&f1, &model_f1[sample]));
                let moments = [model.inertia.a_over_c, model.inertia.b_over_c, 1.0];
                let lb = [
                    moments[0] * y[4] / n,
                    moments[1] * y[5] / n,
                    moments[2] * y[6] / n,
                ];
                let li = [
                    m[0][0] * lb[0] + m[0][1] * lb[1] + m[0][2] * lb[2],
                    m[1][0] * lb[0] + m[1][1] * lb[1] + m[1][2] * lb[2],
                    m[2][0] * lb[0] + m[2][1] * lb[1] + m[2][2] * lb[2],
                ];
                max_momentum = max_momentum.max(angle_between(&li, &model_momentum[sample]));
                sample += 1;
            }
        },
    );
    Comparison {
        model_seconds,
        model_evaluations,
        max_f1_angle_rad: max_f1,
        max_momentum_direction_angle_rad: max_momentum,
        final_model,
    }
}

fn janus_model(with_saturn: bool) -> RotationModel {
    let params = Parameters::paper_default().unwrap();
    let mut model = RotationModel::from_parameters(&params, Body::Janus, 3304.0143 / DAYS_PER_YEAR).unwrap();
    if !with_saturn {
        model.saturn = None;
    }
    model
}

#[test]
fn printed_equ_f1_agrees_with_the_model_long_axis() {
    // equ:f1 is written with l, J, K; the model builds f1 from the smooth passage matrix.
    let orbit = janus_orbit();
    let state = initial_state(&orbit);
    let classical = state.to_classical().unwrap();
    let printed = long_axis_equ_f1(
        state.p_rad,
        state.r_rad,
        classical.l_rad,
        state.wobble_j_rad(),
        state.obliquity_k_rad(),
    );
    let model = long_axis_inertial(&state);
    assert!(angle_between(&printed, &model) < 1e-14);
}

#[test]
fn torque_free_model_agrees_with_euler_and_conserves_energy_and_momentum() {
    let orbit = janus_orbit();
    let start = initial_state(&orbit);
    let model = janus_model(false);
    let c = compare(model, orbit, start, 2e-4, 10.0);
    println!(
        "torque-free: max f1 angle {:.3e} rad, max momentum-direction angle {:.3e} rad",
        c.max_f1_angle_rad, c.max_momentum_direction_angle_rad
    );
    assert!(c.max_f1_angle_rad < 1e-8);
    assert!(c.max_momentum_direction_angle_rad < 1e-12);
    // Energy (H = T/(nC)) and the angular momentum vector (P, R, r) are conserved by the model.
    let end: [f64; 6] = c.final_model.clone().try_into().unwrap();
    let h0 = model.kinetic(&start.to_array());
    let h1 = model.kinetic(&end);
    println!(
        "torque-free: relative energy drift {:.3e}; wobble moved from ({:.6e}, {:.6e}) to ({:.6e}, {:.6e})",
        (h1 - h0).abs() / h0,
        start.xi_q,
        start.eta_q,
        end[4],
        end[5]
    );
    assert!((h1 - h0).abs() < 1e-12 * h0);
    let l0 = angular_momentum_inertial(&start);
    let l1 = angular_momentum_inertial(&ModifiedAndoyer::from_array(&end).unwrap());
    assert!(angle_between(&l0, &l1) < 1e-14 && (norm(&l0) - norm(&l1)).abs() < 1e-14);
}

#[test]
fn forced_model_agrees_with_euler_oracle_over_30_days() {
    let orbit = janus_orbit();
    let start = initial_state(&orbit);
    let model = janus_model(true);
    let timer = std::time::Instant::now();
    let fine = compare(model, orbit, start, 1e-4, 30.0);
    let elapsed = timer.elapsed().as_secs_f64();
    let coarse = compare(model, orbit, start, 2e-4, 30.0);
    // RK4 error of the fine run, from step halving: |y_h − y_{h/2}| · 16/15.
    let integration_error = fine
        .final_model
        .iter()
        .zip(&coarse.final_model)
        .map(|(a, b)| (a - b).abs() * 16.0 / 15.0)
        .fold(0.0, f64::max);
    println!(
        "forced, 30 d: max f1 angle {:.3e} rad (step 1e-4 d), {:.3e} rad (step 2e-4 d); max L-direction angle {:.3e} rad; RK4 error estimate of the model state {:.3e}; model + oracle at 1e-4 d took {:.2} s",
        fine.max_f1_angle_rad, coarse.max_f1_angle_rad, fine.max_momentum_direction_angle_rad, integration_error, elapsed
    );
    println!(
        "model right-hand side: {} evaluations in {:.2} s ({:.2} µs each)",
        fine.model_evaluations,
        fine.model_seconds,
        1e6 * fine.model_seconds / fine.model_evaluations as f64
    );
    assert!(
        integration_error < 1e-9,
        "the integrator itself must be well below the 1e-8 rad target"
    );
    assert!(fine.max_f1_angle_rad < 1e-8);
    assert!(fine.max_momentum_direction_angle_rad < 1e-8);
    // The forcing did act: the angular momentum moved by far more than the agreement threshold.
    let end = ModifiedAndoyer::from_array(&fine.final_model.clone().try_into().unwrap()).unwrap();
    assert!(
        angle_between(
            &angular_momentum_inertial(&start),
            &angular_momentum_inertial(&end)
        ) > 1e-4
    );
}

/// Resonant variables (σ, Σ, ρ, Ρ, ξ_q, η_q) of a model state at time t on a circular orbit
/// whose mean longitude and node are λ(t) and Ω(t): σ = p − λ + π, ρ = r + Ω.
fn to_resonant(y: &[f64], lambda: f64, node: f64) -> [f64; 6] {
    [
        janus_epimetheus::units::wrap_pi(y[0] - lambda + PI),
        y[1],
        janus_epimetheus::units::wrap_pi(y[2] + node),
        y[3],
        y[4],
        y[5],
    ]
}

#[test]
fn floquet_periodic_orbit_and_monodromy_hold_in_the_full_model() {
    use janus_epimetheus::rotation::linear::{
        averaged_free_librations, floquet_free_librations, CircularPrecessingOrbit,
    };
    let n = 3304.0143 / DAYS_PER_YEAR;
    let model = janus_model(true);
    let circular =
        CircularPrecessingOrbit::from_mean_motion(n, -13.04 / DAYS_PER_YEAR, 3e-3, &model.saturn.unwrap())
            .unwrap();
    let averaged = averaged_free_librations(&model, &circular).unwrap();
    let floquet = floquet_free_librations(&model, &circular, &averaged, 1000).unwrap();
    // The same orbit as a Keplerian input of the full model (e = 0), with u = λ − Ω = 0 at t = 0.
    let node0 = 0.8;
    let orbit = KeplerianPrecessingOrbit {
        semi_major_axis_km: circular.radius_km,
        eccentricity: 0.0,
        inclination_rad: circular.inclination_rad,
        mean_motion_rad_per_day: n,
        mean_longitude_at_epoch_rad: node0,
        node_at_epoch_rad: node0,
        node_rate_rad_per_day: circular.node_rate_rad_per_day,
        pericentre_at_epoch_rad: 0.0,
        pericentre_rate_rad_per_day: 0.0,
        epoch_days: 0.0,
        span_days: (0.0, 10.0),
    };
    let periods = 3;
    let steps_per_period = 4000;
    let period = floquet.forcing_period_days;
    let step = period / steps_per_period as f64;
    let z0 = floquet.periodic_orbit_start;
    let to_model = |z: &[f64; 6]| [z[0] + node0 - PI, z[1], z[2] - node0, z[3], z[4], z[5]];
    let run = |z: &[f64; 6]| {
        let mut equations = RotationEquations::new(model, orbit);
        let end = rk4(
            |t, y, dy| equations.derivative(t, y, dy).expect("model right-hand side"),
            0.0,
            &to_model(z),
            step,
            periods * steps_per_period,
            |_, _, _| {},
        );
        let (lambda, node, _) = orbit.angles_at(periods as f64 * period);
        to_resonant(&end, lambda, node)
    };
    // 1. The forced periodic orbit of the resonant Hamiltonian is periodic in the full model.
    let back = run(&z0);
    let scales = [1.0, 1.0, 1.0, z0[3], 1.0, 1.0];
    for i in 0..6 {
        let miss = (back[i] - z0[i]).abs() / scales[i];
        assert!(
            miss < 1e-9,
            "component {i}: relative miss {miss:e} after {periods} forcing periods"
        );
    }
    // 2. A small perturbation evolves as monodromy^periods · δ.
    let delta = [1e-7, 2e-8, 3e-5, 1e-9, 1e-7, -1e-7];
    let perturbed: [f64; 6] = std::array::from_fn(|i| z0[i] + delta[i]);
    let after = run(&perturbed);
    let mut predicted = nalgebra::Vector6::from(delta);
    for _ in 0..periods {
        predicted = floquet.monodromy * predicted;
    }
    let measured: [f64; 6] = std::array::from_fn(|i| after[i] - back[i]);
    let size = (0..6)
        .map(|i| (predicted[i] / scales[i]).abs())
        .fold(0.0, f64::max);
    let worst = (0..6)
        .map(|i| ((measured[i] - predicted[i]) / scales[i]).abs())
        .fold(0.0, f64::max);
    println!(
        "Floquet check: periodic-orbit return {:.3e}; linear response error {:.3e} of {:.3e}",
        (0..6)
            .map(|i| ((back[i] - z0[i]) / scales[i]).abs())
            .fold(0.0, f64::max),
        worst,
        size
    );
    // The neglected nonlinear terms are smaller than the linear ones by a factor of order the
    // (scaled) size of δ itself, here δΡ/Ρ ≈ 2e-4.
    let delta_scaled = (0..6).map(|i| (delta[i] / scales[i]).abs()).fold(0.0, f64::max);
    assert!(
        worst < delta_scaled * size,
        "{worst:e} vs {:e}",
        delta_scaled * size
    );
}

#[test]
fn free_periods_of_janus_and_epimetheus() {
    use janus_epimetheus::rotation::linear::{
        averaged_free_librations, floquet_free_librations, model_precession_constant_rad_per_day,
        CircularPrecessingOrbit,
    };
    let params = Parameters::paper_default().unwrap();
    let n = 3304.0143 / DAYS_PER_YEAR;
    let node_rate = -13.04 / DAYS_PER_YEAR;
    for (body, inclination) in [(Body::Janus, 3e-3), (Body::Epimetheus, 6e-3)] {
        let model = RotationModel::from_parameters(&params, body, n).unwrap();
        let circular =
            CircularPrecessingOrbit::from_mean_motion(n, node_rate, inclination, &model.saturn.unwrap())
                .unwrap();
        let averaged = averaged_free_librations(&model, &circular).unwrap();
        let floquet = floquet_free_librations(&model, &circular, &averaged, 1000).unwrap();
        let sat = params.satellite(body);
        // equ:omegu and equ:tv with equ:alfa2 (n² for the tidal strength), from the inputs only.
        let omega_u = n * (3.0 * sat.b_minus_a_over_c()).sqrt();
        let alpha_paper = 1.5 * n * (sat.j2 + 2.0 * sat.c22) / sat.c_over_mr2;
        let alpha_model = model_precession_constant_rad_per_day(&model, &circular).unwrap();
        let t_v_paper = 2.0 * PI / (alpha_paper + node_rate * inclination.cos());
        println!(
            "{}: I = {inclination}, a = {:.1} km, forcing period {:.5} d, obliquity {:.4} arcsec, alpha (equ:alfa2) {:.2} rad/y, alpha (model) {:.2} rad/y",
            body.name(),
            circular.radius_km,
            floquet.forcing_period_days,
            averaged.equilibrium.obliquity_rad * janus_epimetheus::units::ARCSEC_PER_RAD,
            alpha_paper * DAYS_PER_YEAR,
            alpha_model * DAYS_PER_YEAR
        );
        println!(
            "  averaged (HS 2004-like): T_u {:.5} d, T_v {:.5} d, T_w {:.5} d",
            averaged.modes.periods_days[0], averaged.modes.periods_days[1], averaged.modes.periods_days[2]
        );
        println!(
            "  Floquet (exact circular orbit): T_u {:.5} d, T_v {:.5} d, T_w {:.5} d; obliquity along the periodic orbit {:.3}..{:.3} arcsec",
            floquet.modes.periods_days[0],
            floquet.modes.periods_days[1],
            floquet.modes.periods_days[2],
            floquet.obliquity_range_rad.0 * janus_epimetheus::units::ARCSEC_PER_RAD,
            floquet.obliquity_range_rad.1 * janus_epimetheus::units::ARCSEC_PER_RAD
        );
        println!(
            "  Floquet dominant-harmonic power share {:?}; representative nearest to the averaged frequency: {:?} d",
            floquet.dominant_harmonic_share, floquet.nearest_to_averaged.periods_days
        );
        println!(
            "  analytic: T_u (equ:omegu) {:.5} d, T_v (equ:tv, equ:alfa2) {:.5} d",
            2.0 * PI / omega_u,
            t_v_paper
        );
        println!("  participation averaged {:?}", averaged.participation);
        println!("  participation Floquet {:?}", floquet.participation);
        // Physics checks: linearly stable, modes dominated by their own pair, and the averaged
        // T_u within O(J2♄ (R♄/a)²) of equ:omegu (the tidal factor of equ:Htotal).
        assert!(averaged.max_relative_real_part < 1e-9 && floquet.max_multiplier_modulus_defect < 1e-9);
        for m in 0..3 {
            assert!(averaged.participation[m][m] > 0.99 && floquet.participation[m][m] > 0.9);
            // The detected line of each Floquet mode carries most of its power.
            assert!(floquet.dominant_harmonic_share[m] > 0.9);
        }
        let j2_term = model.saturn.unwrap().j2
            * (model.saturn.unwrap().equatorial_radius_km / circular.radius_km).powi(2);
        assert!((averaged.modes.periods_days[0] * omega_u / (2.0 * PI) - 1.0).abs() < j2_term);
    }
}

#[test]
fn forced_model_agrees_with_euler_oracle_on_a_strongly_tilted_eccentric_orbit() {
    // Large eccentricity and inclination, large wobble and tilt: every term of equ:passage and of
    // the potential is exercised far from the small-angle regime.
    let mut orbit = janus_orbit();
    orbit.eccentricity = 0.1;
    orbit.inclination_rad = 0.3;
    let (lambda, node, _) = orbit.angles_at(0.0);
    let start = AndoyerVariables::from_angles(-1.1, lambda + PI - 0.1 + 1.1 - node, node, 0.97, 0.2, 0.4)
        .unwrap()
        .to_modified()
        .unwrap();
    let model = janus_model(true);
    let fine = compare(model, orbit, start, 1e-4, 10.0);
    let coarse = compare(model, orbit, start, 2e-4, 10.0);
    let integration_error = fine
        .final_model
        .iter()
        .zip(&coarse.final_model)
        .map(|(a, b)| (a - b).abs() * 16.0 / 15.0)
        .fold(0.0, f64::max);
    println!(
        "strongly tilted, 10 d: max f1 angle {:.3e} rad, max L-direction angle {:.3e} rad, RK4 error estimate {:.3e}",
        fine.max_f1_angle_rad, fine.max_momentum_direction_angle_rad, integration_error
    );
    assert!(integration_error < 1e-9);
    assert!(fine.max_f1_angle_rad < 1e-8 && fine.max_momentum_direction_angle_rad < 1e-8);
}

#[test]
fn free_frequencies_seen_in_the_full_model_match_floquet_not_averaging() {
    // Each Floquet mode, excited alone in the full model (RotationEquations on a circular
    // Keplerian orbit), must oscillate at the Floquet frequency: zero crossings of the mode's own
    // coordinate (σ, ρ or ξ_q, minus the forced periodic orbit) are counted over 80 forcing periods.
    use janus_epimetheus::rotation::linear::{free_librations_of, CircularPrecessingOrbit};
    let params = Parameters::paper_default().unwrap();
    let n = 3304.0143 / DAYS_PER_YEAR;
    for (body, inclination) in [(Body::Janus, 3e-3), (Body::Epimetheus, 6e-3)] {
        let (averaged, floquet) =
            free_librations_of(&params, body, 3304.0143, -13.04, inclination, 1000).unwrap();
        let model = RotationModel::from_parameters(&params, body, n).unwrap();
        let circular = CircularPrecessingOrbit::from_mean_motion(
            n,
            -13.04 / DAYS_PER_YEAR,
            inclination,
            &model.saturn.unwrap(),
        )
        .unwrap();
        let node0 = 0.8;
        let orbit = KeplerianPrecessingOrbit {
            semi_major_axis_km: circular.radius_km,
            eccentricity: 0.0,
            inclination_rad: inclination,
            mean_motion_rad_per_day: n,
            mean_longitude_at_epoch_rad: node0,
            node_at_epoch_rad: node0,
            node_rate_rad_per_day: circular.node_rate_rad_per_day,
            pericentre_at_epoch_rad: 0.0,
            pericentre_rate_rad_per_day: 0.0,
            epoch_days: 0.0,
            span_days: (0.0, 80.0),
        };
        let periods = 80;
        let steps_per_period = 500;
        let period = floquet.forcing_period_days;
        let total_days = periods as f64 * period;
        let z_star = floquet.periodic_orbit_start;
        let scales = [1.0, 1.0, 1.0, z_star[3], 1.0, 1.0];
        let run = |z: &[f64; 6]| -> Vec<[f64; 6]> {
            let mut equations = RotationEquations::new(model, orbit);
            let mut out = Vec::new();
            rk4(
                |t, y, dy| equations.derivative(t, y, dy).expect("model right-hand side"),
                0.0,
                &[z[0] + node0 - PI, z[1], z[2] - node0, z[3], z[4], z[5]],
                period / steps_per_period as f64,
                periods * steps_per_period,
                |_, t, y| {
                    let (lambda, node, _) = orbit.angles_at(t);
                    out.push(to_resonant(y, lambda, node));
                },
            );
            out
        };
        let forced = run(&z_star);
        for mode in 0..3 {
            let x0 = floquet.mode_vectors[mode];
            let size = (0..6).map(|i| x0[i].re.abs() / scales[i]).fold(0.0, f64::max);
            let delta: [f64; 6] = std::array::from_fn(|i| 1e-6 * x0[i].re / size);
            let start: [f64; 6] = std::array::from_fn(|i| z_star[i] + delta[i]);
            let free = run(&start);
            let coordinate = 2 * mode;
            let mut crossings = 0;
            let mut previous = 0.0_f64;
            for (a, b) in free.iter().zip(&forced) {
                let d = janus_epimetheus::units::wrap_pi(a[coordinate] - b[coordinate]);
                if previous != 0.0 && d != 0.0 && d.signum() != previous.signum() {
                    crossings += 1;
                }
                if d != 0.0 {
                    previous = d;
                }
            }
            let counted = PI * crossings as f64 / total_days;
            let resolution = 2.0 * PI / total_days; // ±2 crossings
            let floquet_w = floquet.modes.frequencies_rad_per_day[mode];
            let averaged_w = averaged.modes.frequencies_rad_per_day[mode];
            println!(
                "{} mode {}: {crossings} crossings in {total_days:.2} d -> {counted:.4} rad/d (T {:.4} d); Floquet {floquet_w:.4} rad/d (T {:.5} d); averaged {averaged_w:.4} rad/d (T {:.5} d); resolution ±{resolution:.4}",
                body.name(),
                ["u", "v", "w"][mode],
                2.0 * PI / counted,
                2.0 * PI / floquet_w,
                2.0 * PI / averaged_w
            );
            assert!((counted - floquet_w).abs() <= resolution, "mode {mode}");
            if mode > 0 {
                // For v and w the averaged frequency is not what the full model shows.
                assert!((counted - averaged_w).abs() > resolution, "mode {mode}");
            }
        }
    }
}
