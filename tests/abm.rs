//! Measured behaviour of the Adams–Bashforth–Moulton integrator (`rotation::abm`):
//! convergence order on a Kepler orbit, accuracy of the start, conservation laws of the
//! torque-free rigid body in modified Andoyer variables (`equ:modified`, `equ:kinrj`,
//! `equ:equhamil`), time reversal, error reporting, allocation-free stepping and cost.
//!
//! Run with `cargo test --release --test abm -- --nocapture` to see the measured numbers.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::convert::Infallible;
use std::f64::consts::PI;
use std::time::Instant;

use num_complex::Complex64;

use janus_epimetheus::rotation::abm::{
    adams_bashforth_weights, adams_moulton_weights, AbmConfig, AbmError, AbmIntegrator, CorrectorOrder,
    FnSystem, OdeSystem,
};

// ---------------------------------------------------------------------------------------
// Allocation counter (per thread, so parallel tests do not disturb each other)
// ---------------------------------------------------------------------------------------

struct CountingAllocator;

thread_local! {
    static ALLOCATIONS_ON_THIS_THREAD: Cell<u64> = const { Cell::new(0) };
}

fn count_allocation() {
    let _ = ALLOCATIONS_ON_THIS_THREAD.try_with(|count| count.set(count.get() + 1));
}

fn allocations_on_this_thread() -> u64 {
    ALLOCATIONS_ON_THIS_THREAD.with(|count| count.get())
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_allocation();
        // SAFETY: forwarded unchanged; the caller upholds `GlobalAlloc::alloc`'s contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator, with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_allocation();
        // SAFETY: as for `dealloc`; the caller upholds `GlobalAlloc::realloc`'s contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

// ---------------------------------------------------------------------------------------
// Kepler problem (μ = 1, a = 1, mean motion 1, periapsis at t = 0)
// ---------------------------------------------------------------------------------------

/// Planar two-body problem, state (x, y, vx, vy).
struct KeplerProblem;

impl OdeSystem for KeplerProblem {
    type Error = Infallible;

    fn dimension(&self) -> usize {
        4
    }

    fn derivative(&mut self, _time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Infallible> {
        let radius_squared = state[0] * state[0] + state[1] * state[1];
        let inverse_radius_cubed = 1.0 / (radius_squared * radius_squared.sqrt());
        derivative[0] = state[2];
        derivative[1] = state[3];
        derivative[2] = -state[0] * inverse_radius_cubed;
        derivative[3] = -state[1] * inverse_radius_cubed;
        Ok(())
    }
}

/// Exact Kepler state at time `time` (Kepler's equation solved by Newton's method).
fn kepler_exact_state(time: f64, eccentricity: f64) -> [f64; 4] {
    let mean_anomaly = time;
    let mut eccentric_anomaly = mean_anomaly + eccentricity * mean_anomaly.sin();
    for _ in 0..50 {
        let correction = (eccentric_anomaly - eccentricity * eccentric_anomaly.sin() - mean_anomaly)
            / (1.0 - eccentricity * eccentric_anomaly.cos());
        eccentric_anomaly -= correction;
        if correction.abs() < 1e-17 * (1.0 + eccentric_anomaly.abs()) {
            break;
        }
    }
    let (sin_e, cos_e) = eccentric_anomaly.sin_cos();
    let semi_minor = (1.0 - eccentricity * eccentricity).sqrt();
    let radial_factor = 1.0 / (1.0 - eccentricity * cos_e);
    [
        cos_e - eccentricity,
        semi_minor * sin_e,
        -sin_e * radial_factor,
        semi_minor * cos_e * radial_factor,
    ]
}

fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

const KEPLER_ECCENTRICITY: f64 = 0.1;

/// Global error (max norm over the state) after integrating `periods` orbits with
/// `steps_per_period` steps, forward from t = 0 or backward from the end to t = 0.
fn kepler_global_error(
    integrator: &AbmIntegrator,
    steps_per_period: u64,
    periods: u64,
    backward: bool,
) -> f64 {
    let period = 2.0 * PI;
    let step = period / steps_per_period as f64;
    let n_steps = steps_per_period * periods;
    let end_time = periods as f64 * period;
    let (start_time, signed_step) = if backward { (end_time, -step) } else { (0.0, step) };
    let start_state = kepler_exact_state(start_time, KEPLER_ECCENTRICITY);
    let run = integrator
        .integrate(
            &mut KeplerProblem,
            start_time,
            &start_state,
            signed_step,
            n_steps,
            n_steps,
            |_, _, _: &[f64]| {},
        )
        .expect("Kepler run");
    max_abs_difference(run.state(), &kepler_exact_state(run.time(), KEPLER_ECCENTRICITY))
}

/// Pairs (error with h, error with h/2) for each entry of `steps_per_period`.
fn kepler_halving_ratios(
    integrator: &AbmIntegrator,
    coarse_steps_per_period: &[u64],
    backward: bool,
) -> Vec<(u64, f64, f64)> {
    coarse_steps_per_period
        .iter()
        .map(|&n| {
            let coarse = kepler_global_error(integrator, n, 3, backward);
            let fine = kepler_global_error(integrator, 2 * n, 3, backward);
            (n, coarse, fine)
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Weakly coupled forced linear problem (Prothero–Robinson type)
// ---------------------------------------------------------------------------------------

/// `y' = λ (y − φ(t)) + φ'(t)` with `φ(t) = (cos ωt, sin ωt)`: the exact solution through
/// `y(t_0) = φ(t_0)` is `φ`. With a small |λ| the PECE coupling term (∝ h λ) is negligible
/// and the global error is governed by the corrector's error constant, so the asymptotic
/// order is visible well above round-off.
struct ForcedLinearProblem {
    coupling_rate: f64,
    forcing_frequency: f64,
}

impl ForcedLinearProblem {
    fn exact(&self, time: f64) -> [f64; 2] {
        let (sin, cos) = (self.forcing_frequency * time).sin_cos();
        [cos, sin]
    }
}

impl OdeSystem for ForcedLinearProblem {
    type Error = Infallible;

    fn dimension(&self) -> usize {
        2
    }

    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Infallible> {
        let (sin, cos) = (self.forcing_frequency * time).sin_cos();
        let w = self.forcing_frequency;
        derivative[0] = self.coupling_rate * (state[0] - cos) - w * sin;
        derivative[1] = self.coupling_rate * (state[1] - sin) + w * cos;
        Ok(())
    }
}

const FORCED_SPAN: f64 = 10.0;

fn forced_problem() -> ForcedLinearProblem {
    ForcedLinearProblem {
        coupling_rate: -0.1,
        forcing_frequency: 3.0,
    }
}

/// Global error (Euclidean norm) over [0, 10] (or back from 10 to 0) with `n_steps`
/// steps, and the largest Milne local error estimate of the run.
fn forced_global_error(integrator: &AbmIntegrator, n_steps: u64, backward: bool) -> (f64, f64) {
    let mut problem = forced_problem();
    let step = FORCED_SPAN / n_steps as f64;
    let (start_time, signed_step) = if backward {
        (FORCED_SPAN, -step)
    } else {
        (0.0, step)
    };
    let start_state = problem.exact(start_time);
    let run = integrator
        .integrate(
            &mut problem,
            start_time,
            &start_state,
            signed_step,
            n_steps,
            n_steps,
            |_, _, _: &[f64]| {},
        )
        .expect("forced linear run");
    let exact = problem.exact(run.time());
    let error = (run.state()[0] - exact[0]).hypot(run.state()[1] - exact[1]);
    let estimate = run
        .max_local_error_estimates()
        .iter()
        .copied()
        .fold(0.0, f64::max);
    (error, estimate)
}

/// Error left when truncation is negligible (N = 1600 and 3200 steps over the span).
fn forced_round_off_floor(integrator: &AbmIntegrator, backward: bool) -> f64 {
    forced_global_error(integrator, 1600, backward)
        .0
        .max(forced_global_error(integrator, 3200, backward).0)
}

/// A step pair is usable when round-off is at most 3 % of the finer error, so that it
/// moves the ratio by a few per cent at most.
fn assert_above_round_off(fine_error: f64, round_off_floor: f64, n_steps: u64) {
    assert!(
        fine_error >= round_off_floor / 0.03,
        "pair N={n_steps}: finer error {fine_error:e} is within 3 % of round-off ({round_off_floor:e})"
    );
}

fn assert_ratio_near(ratio: f64, expected: f64, what: &str) {
    assert!(
        (ratio / expected - 1.0).abs() <= 0.3,
        "{what}: ratio {ratio:.1} is not within 30 % of {expected}"
    );
}

// ---------------------------------------------------------------------------------------
// 1. Convergence order
// ---------------------------------------------------------------------------------------

#[test]
fn tenth_order_convergence_on_forced_linear_problem_forward_and_backward() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    // h ω from 0.3 down to 0.094.
    for backward in [false, true] {
        let floor = forced_round_off_floor(&integrator, backward);
        for n_steps in [100_u64, 120, 140, 160] {
            let (coarse, _) = forced_global_error(&integrator, n_steps, backward);
            let (fine, _) = forced_global_error(&integrator, 2 * n_steps, backward);
            let ratio = coarse / fine;
            println!(
                "forced linear, order 10, backward={backward}: N={n_steps} err={coarse:.3e} -> N={} err={fine:.3e}, \
                 ratio {ratio:.1} (2^10 = 1024); round-off floor {floor:.1e}",
                2 * n_steps
            );
            assert_above_round_off(fine, floor, n_steps);
            assert_ratio_near(ratio, 1024.0, "order-10 PECE, forced linear problem");
        }
    }
}

#[test]
fn eleventh_order_convergence_with_the_higher_corrector() {
    let integrator = AbmIntegrator::new(AbmConfig {
        corrector: CorrectorOrder::OneAbovePredictor,
        ..AbmConfig::default()
    })
    .unwrap();
    assert_eq!(integrator.order(), 11);
    for backward in [false, true] {
        let floor = forced_round_off_floor(&integrator, backward);
        for n_steps in [100_u64, 120, 140] {
            let (coarse, _) = forced_global_error(&integrator, n_steps, backward);
            let (fine, _) = forced_global_error(&integrator, 2 * n_steps, backward);
            let ratio = coarse / fine;
            println!(
                "forced linear, order 11, backward={backward}: N={n_steps} err={coarse:.3e} -> err={fine:.3e}, \
                 ratio {ratio:.1} (2^11 = 2048); round-off floor {floor:.1e}"
            );
            assert_above_round_off(fine, floor, n_steps);
            assert_ratio_near(ratio, 2048.0, "order-11 PECE, forced linear problem");
        }
    }
}

#[test]
fn milne_estimate_scales_as_the_local_error() {
    // The local error of an order-10 method is O(h^11): halving h divides the estimate by 2^11.
    let integrator = AbmIntegrator::tenth_order().unwrap();
    for n_steps in [100_u64, 200] {
        let (_, coarse) = forced_global_error(&integrator, n_steps, false);
        let (_, fine) = forced_global_error(&integrator, 2 * n_steps, false);
        println!(
            "Milne local error estimate: N={n_steps} {coarse:.3e} -> {fine:.3e}, ratio {:.1}",
            coarse / fine
        );
        assert_ratio_near(coarse / fine, 2048.0, "Milne estimate");
    }
}

#[test]
fn tenth_order_convergence_on_kepler_orbit_forward_and_backward() {
    // e = 0.1, three periods. The finest grids (N = 384 and 512 per period) give the
    // round-off floor; a pair is used only when round-off is at most 3 % of its finer error.
    let integrator = AbmIntegrator::tenth_order().unwrap();
    for backward in [false, true] {
        let floor = kepler_global_error(&integrator, 512, 3, backward).max(kepler_global_error(
            &integrator,
            384,
            3,
            backward,
        ));
        for (n, coarse, fine) in kepler_halving_ratios(&integrator, &[48, 64, 96], backward) {
            let ratio = coarse / fine;
            println!(
                "Kepler e=0.1, 3 periods, backward={backward}: N={n} err={coarse:.3e} -> N={} err={fine:.3e}, ratio {ratio:.1}; round-off floor {floor:.1e}",
                2 * n
            );
            assert_above_round_off(fine, floor, n);
            assert_ratio_near(ratio, 1024.0, "order-10 PECE, Kepler");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Starting phase
// ---------------------------------------------------------------------------------------

#[test]
fn start_phase_is_accurate_to_round_off() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    for steps_per_period in [48_u64, 128] {
        let step = 2.0 * PI / steps_per_period as f64;
        let start = kepler_exact_state(0.0, KEPLER_ECCENTRICITY);
        let mut worst_start_error: f64 = 0.0;
        let run = integrator
            .integrate(
                &mut KeplerProblem,
                0.0,
                &start,
                step,
                9,
                1,
                |_, time: f64, state: &[f64]| {
                    let error = max_abs_difference(state, &kepler_exact_state(time, KEPLER_ECCENTRICITY));
                    worst_start_error = worst_start_error.max(error);
                },
            )
            .unwrap();
        let diagnostics = run.diagnostics();
        let global_error = kepler_global_error(&integrator, steps_per_period, 3, false);
        println!(
            "start phase, h = 2π/{steps_per_period}: worst error over the 9 start nodes {worst_start_error:.2e}, \
             estimate {:.2e}, substeps {}, {} evaluations; global error after 3 periods {global_error:.2e}",
            diagnostics.starter_max_relative_error_estimate,
            diagnostics.starter_max_substeps,
            diagnostics.derivative_evaluations,
        );
        assert_eq!(diagnostics.starter_steps, 9);
        assert!(
            diagnostics.starter_max_relative_error_estimate <= integrator.config().starter.relative_tolerance
        );
        // The state is O(1): the start meets its relative tolerance in absolute terms too,
        // and is far below the error the Adams steps make, so it cannot limit the order.
        assert!(
            worst_start_error <= integrator.config().starter.relative_tolerance,
            "start error {worst_start_error:e}"
        );
        assert!(worst_start_error < 1e-3 * global_error);
    }
}

// ---------------------------------------------------------------------------------------
// 2. Torque-free rigid body in modified Andoyer variables
// ---------------------------------------------------------------------------------------

/// Free rotation with kinetic energy `equ:kinrj` (n = 1), state (p, P, r, R, ξ_q, η_q).
/// Hamilton's equations `equ:equhamil`: the energy depends on P, ξ_q, η_q only, so
/// dP/dt = dR/dt = dr/dt = 0 exactly.
struct TorqueFreeRigidBody {
    mean_motion: f64,
    /// (γ1 + γ2)/(1 − γ1 − γ2), coefficient of ξ_q² in `equ:kinrj`.
    xi_coefficient: f64,
    /// (γ1 − γ2)/(1 − γ1 + γ2), coefficient of η_q² in `equ:kinrj`.
    eta_coefficient: f64,
}

impl TorqueFreeRigidBody {
    /// Janus-like moments of inertia A/MR² = 0.360, B/MR² = 0.407, C/MR² = 0.470.
    fn janus_like() -> Self {
        let (a, b, c) = (0.360, 0.407, 0.470);
        let gamma_1 = (2.0 * c - a - b) / (2.0 * c); // equ:gama1
        let gamma_2 = (b - a) / (2.0 * c); // equ:gama2
        TorqueFreeRigidBody {
            mean_motion: 1.0,
            xi_coefficient: (gamma_1 + gamma_2) / (1.0 - gamma_1 - gamma_2),
            eta_coefficient: (gamma_1 - gamma_2) / (1.0 - gamma_1 + gamma_2),
        }
    }

    /// Kinetic energy `equ:kinrj`.
    fn kinetic_energy(&self, state: &[f64]) -> f64 {
        let momentum = state[1];
        self.mean_motion * momentum * momentum / 2.0 + self.wobble_energy(state)
    }

    /// The part of `equ:kinrj` that depends on the wobble (ξ_q, η_q): T − nP²/2. Since P is
    /// constant, it is conserved on its own, and it is the part the integration can spoil.
    fn wobble_energy(&self, state: &[f64]) -> f64 {
        let (momentum, xi, eta) = (state[1], state[4], state[5]);
        self.mean_motion / 8.0
            * (4.0 * momentum - xi * xi - eta * eta)
            * (self.xi_coefficient * xi * xi + self.eta_coefficient * eta * eta)
    }
}

impl OdeSystem for TorqueFreeRigidBody {
    type Error = Infallible;

    fn dimension(&self) -> usize {
        6
    }

    fn derivative(&mut self, _time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Infallible> {
        let (momentum, xi, eta) = (state[1], state[4], state[5]);
        let n = self.mean_motion;
        let shape = self.xi_coefficient * xi * xi + self.eta_coefficient * eta * eta;
        let bracket = 4.0 * momentum - xi * xi - eta * eta;
        // Partial derivatives of equ:kinrj, by hand.
        let dt_dmomentum = n * momentum + n / 2.0 * shape;
        let dt_dxi = n / 8.0 * (-2.0 * xi * shape + bracket * 2.0 * self.xi_coefficient * xi);
        let dt_deta = n / 8.0 * (-2.0 * eta * shape + bracket * 2.0 * self.eta_coefficient * eta);
        derivative[0] = dt_dmomentum; // dp/dt = ∂T/∂P
        derivative[1] = 0.0; // dP/dt = −∂T/∂p
        derivative[2] = 0.0; // dr/dt = ∂T/∂R
        derivative[3] = 0.0; // dR/dt = −∂T/∂r
        derivative[4] = dt_deta; // dξ/dt = ∂T/∂η
        derivative[5] = -dt_dxi; // dη/dt = −∂T/∂ξ
        Ok(())
    }
}

const RIGID_BODY_START: [f64; 6] = [0.0, 1.0, 0.3, 0.02, 0.1, 0.08];

#[test]
fn torque_free_rigid_body_conserves_energy_and_momenta() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let mut body = TorqueFreeRigidBody::janus_like();
    let initial_energy = body.kinetic_energy(&RIGID_BODY_START);
    let initial_wobble_energy = body.wobble_energy(&RIGID_BODY_START);
    let n_steps = 100_000;
    let step = 0.05;
    let mut worst_relative_energy_error: f64 = 0.0;
    let mut worst_relative_wobble_energy_error: f64 = 0.0;
    let mut momenta_bit_identical = true;
    let mut observed = 0_u64;
    let observer_body = TorqueFreeRigidBody::janus_like();
    let run = integrator
        .integrate(
            &mut body,
            0.0,
            &RIGID_BODY_START,
            step,
            n_steps,
            10,
            |_, _, state: &[f64]| {
                observed += 1;
                let relative = (observer_body.kinetic_energy(state) / initial_energy - 1.0).abs();
                worst_relative_energy_error = worst_relative_energy_error.max(relative);
                let relative = (observer_body.wobble_energy(state) / initial_wobble_energy - 1.0).abs();
                worst_relative_wobble_energy_error = worst_relative_wobble_energy_error.max(relative);
                for component in [1, 2, 3] {
                    momenta_bit_identical &=
                        state[component].to_bits() == RIGID_BODY_START[component].to_bits();
                }
            },
        )
        .unwrap();
    let wobble_frequency = (body.xi_coefficient * body.eta_coefficient).sqrt();
    println!(
        "rigid body: h = {step}, {n_steps} steps (t = {}, ~{:.0} wobble periods, h ω_wobble = {:.3}); \
         max relative error of T {worst_relative_energy_error:.2e}, of its wobble part T - nP²/2 \
         {worst_relative_wobble_energy_error:.2e} (wobble part / T = {:.1e}); P, r, R bit-identical: {momenta_bit_identical}",
        run.time(),
        run.time() * wobble_frequency / (2.0 * PI),
        step * wobble_frequency,
        initial_wobble_energy / initial_energy
    );
    assert_eq!(observed, n_steps / 10 + 1);
    assert!(momenta_bit_identical);
    assert!(
        worst_relative_energy_error <= 1e-12,
        "{worst_relative_energy_error:e}"
    );
    assert!(
        worst_relative_wobble_energy_error <= 1e-12,
        "{worst_relative_wobble_energy_error:e}"
    );
    // The wobble stays a wobble: ξ² + η² is bounded by its initial scale.
    let wobble = run.state()[4].hypot(run.state()[5]);
    assert!(wobble > 0.01 && wobble < 0.2, "wobble amplitude {wobble}");
}

// ---------------------------------------------------------------------------------------
// 3. Time reversal
// ---------------------------------------------------------------------------------------

#[test]
fn forward_then_backward_returns_to_the_start() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let n_steps = 1024;
    let step = 2.0 * PI / 512.0;
    let start = kepler_exact_state(0.0, KEPLER_ECCENTRICITY);
    let forward = integrator
        .integrate(
            &mut KeplerProblem,
            0.0,
            &start,
            step,
            n_steps,
            n_steps,
            |_, _, _: &[f64]| {},
        )
        .unwrap();
    let mut backward = forward.reversed(&mut KeplerProblem).unwrap();
    backward
        .advance(&mut KeplerProblem, n_steps, n_steps, |_, _, _: &[f64]| {})
        .unwrap();
    let return_error = max_abs_difference(backward.state(), &start);
    println!(
        "forward {n_steps} steps (2 periods, h = 2π/512) then back: |y - y0|_max = {return_error:.2e}, final time {:e}",
        backward.time()
    );
    assert_eq!(backward.time(), 0.0);
    assert!(return_error <= 1e-13, "{return_error:e}");

    // Same for the rigid body over 10^4 steps.
    let mut body = TorqueFreeRigidBody::janus_like();
    let forward = integrator
        .integrate(
            &mut body,
            0.0,
            &RIGID_BODY_START,
            0.05,
            10_000,
            10_000,
            |_, _, _: &[f64]| {},
        )
        .unwrap();
    let mut backward = forward.reversed(&mut body).unwrap();
    backward
        .advance(&mut body, 10_000, 10_000, |_, _, _: &[f64]| {})
        .unwrap();
    let return_error = max_abs_difference(backward.state(), &RIGID_BODY_START);
    println!("rigid body 10^4 steps there and back: |y - y0|_max = {return_error:.2e} (p reaches ~500 rad)");
    assert!(return_error <= 1e-12, "{return_error:e}");
}

// ---------------------------------------------------------------------------------------
// 4. Error reporting
// ---------------------------------------------------------------------------------------

/// `y' = −y`, except that the derivative is NaN from `poison_time` on.
struct DecayPoisonedAfter {
    poison_time: f64,
}

impl OdeSystem for DecayPoisonedAfter {
    type Error = Infallible;

    fn dimension(&self) -> usize {
        1
    }

    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Infallible> {
        derivative[0] = if time >= self.poison_time {
            f64::NAN
        } else {
            -state[0]
        };
        Ok(())
    }
}

fn decay_with_nan_after(poison_time: f64) -> DecayPoisonedAfter {
    DecayPoisonedAfter { poison_time }
}

#[test]
fn non_finite_derivative_is_reported_with_its_step() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    // Adams phase: the first evaluation at t ≥ 5.05 is the prediction of node 51 (t = 5.1).
    let mut system = decay_with_nan_after(5.05);
    let mut run = integrator.begin(&mut system, 0.0, &[1.0], 0.1).unwrap();
    let error = run
        .advance(&mut system, 100, 1, |_, _, _: &[f64]| {})
        .unwrap_err();
    match error {
        AbmError::NonFiniteDerivative {
            step,
            time,
            component,
            value,
        } => {
            assert_eq!(step, 51);
            assert_eq!(time, 0.1 * 51.0);
            assert_eq!(component, 0);
            assert!(value.is_nan());
        }
        other => panic!("unexpected error {other}"),
    }
    assert_eq!(run.step_index(), 50, "the run stays at the last completed node");
    assert!((run.state()[0] - (-5.0_f64).exp()).abs() < 1e-12);
    // The message names the step.
    let mut system = decay_with_nan_after(5.05);
    let message = integrator
        .integrate(&mut system, 0.0, &[1.0], 0.1, 100, 1, |_, _, _: &[f64]| {})
        .unwrap_err()
        .to_string();
    assert!(message.contains("step 51"), "{message}");

    // Starting phase: poison inside (0.2, 0.3], so inside the computation of node 3.
    let mut system = decay_with_nan_after(0.26);
    let error = integrator
        .integrate(&mut system, 0.0, &[1.0], 0.1, 100, 1, |_, _, _: &[f64]| {})
        .unwrap_err();
    match error {
        AbmError::NonFiniteDerivative { step, time, .. } => {
            assert_eq!(step, 3);
            assert!((0.26..=3.0 * 0.1).contains(&time), "time {time}");
        }
        other => panic!("unexpected error {other}"),
    }
}

#[derive(Debug, thiserror::Error)]
#[error("time {time} outside the ephemeris span [{start}, {end}]")]
struct OutsideSpan {
    time: f64,
    start: f64,
    end: f64,
}

#[test]
fn right_hand_side_failure_is_reported_with_its_step() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let (start, end) = (-5.0, 10.0);
    let mut system = FnSystem::new(1, move |time: f64, state: &[f64], derivative: &mut [f64]| {
        if time < start || time > end {
            return Err(OutsideSpan { time, start, end });
        }
        derivative[0] = -state[0];
        Ok(())
    });
    for (step_size, expected_step) in [(0.3, 34_u64), (-0.3, 17)] {
        let error = integrator
            .integrate(&mut system, 0.0, &[1.0], step_size, 1000, 1, |_, _, _: &[f64]| {})
            .unwrap_err();
        match error {
            AbmError::RightHandSide { step, time, source } => {
                assert_eq!(step, expected_step, "h = {step_size}");
                assert_eq!(time, step_size * expected_step as f64);
                assert_eq!(source.time, time);
            }
            other => panic!("unexpected error {other}"),
        }
    }
    // Bad inputs name the parameter.
    let bad = integrator.integrate(&mut system, 0.0, &[1.0, 2.0], 0.1, 10, 1, |_, _, _: &[f64]| {});
    assert!(matches!(
        bad,
        Err(AbmError::DimensionMismatch {
            parameter: "initial_state",
            expected: 1,
            found: 2
        })
    ));
    let bad = integrator.integrate(&mut system, 0.0, &[1.0], 0.0, 10, 1, |_, _, _: &[f64]| {});
    assert!(matches!(bad, Err(AbmError::InvalidStepSize { .. })));
    let bad = integrator.integrate(&mut system, 0.0, &[f64::NAN], 0.1, 10, 1, |_, _, _: &[f64]| {});
    assert!(matches!(
        bad,
        Err(AbmError::NonFiniteInitialState { component: 0, .. })
    ));
    let bad = integrator.integrate(&mut system, 1e20, &[1.0], 1e-10, 10, 1, |_, _, _: &[f64]| {});
    assert!(matches!(bad, Err(AbmError::StepBelowTimeResolution { .. })));
    let bad = integrator.integrate(&mut system, 0.0, &[1.0], 0.1, 10, 0, |_, _, _: &[f64]| {});
    assert!(matches!(bad, Err(AbmError::ZeroOutputInterval)));
}

#[test]
fn overflowing_state_is_reported_with_its_step_and_time() {
    // h ω = 0.3 is far outside the stability interval: the oscillation grows by a constant
    // factor per step until the state overflows.
    let step = 0.3;
    let mut oscillator = FnSystem::new(2, |_time: f64, y: &[f64], dydt: &mut [f64]| {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        Ok::<(), Infallible>(())
    });
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let mut run = integrator.begin(&mut oscillator, 0.0, &[1.0, 0.0], step).unwrap();
    let error = run
        .advance(&mut oscillator, 100_000, 1, |_, _, _| {})
        .unwrap_err();
    match error {
        AbmError::NonFiniteState {
            step: failing_step,
            time,
            value,
            ..
        } => {
            println!("unstable oscillator overflowed at step {failing_step} (t = {time})");
            assert_eq!(time, step * failing_step as f64);
            assert!(value.is_infinite());
            assert_eq!(run.step_index(), failing_step - 1);
            assert!(run.state().iter().all(|v| v.is_finite()));
            assert!(run.state()[0].hypot(run.state()[1]) > 1e300);
        }
        other => panic!("unexpected error {other}"),
    }
}

// ---------------------------------------------------------------------------------------
// Long runs: continuation, decimation, allocation, cost
// ---------------------------------------------------------------------------------------

#[test]
fn continued_run_is_bit_identical_to_a_single_run() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let mut body = TorqueFreeRigidBody::janus_like();
    let single = integrator
        .integrate(
            &mut body,
            0.0,
            &RIGID_BODY_START,
            0.05,
            3000,
            1000,
            |_, _, _: &[f64]| {},
        )
        .unwrap();
    let mut pieces = integrator.begin(&mut body, 0.0, &RIGID_BODY_START, 0.05).unwrap();
    let mut observed_steps = Vec::new();
    for n in [5_u64, 995, 2000] {
        pieces
            .advance(&mut body, n, 1000, |step: u64, _, _: &[f64]| {
                observed_steps.push(step)
            })
            .unwrap();
    }
    assert_eq!(observed_steps, [1000, 2000, 3000]);
    assert_eq!(pieces.step_index(), 3000);
    assert_eq!(pieces.time(), single.time());
    for (a, b) in pieces.state().iter().zip(single.state()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn stepping_allocates_nothing() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let mut body = TorqueFreeRigidBody::janus_like();
    let mut run = integrator.begin(&mut body, 0.0, &RIGID_BODY_START, 0.05).unwrap();
    let mut sum = 0.0;
    let before = allocations_on_this_thread();
    // Includes the 9 starting steps and 10^4 Adams steps.
    run.advance(&mut body, 10_000, 100, |_, _, state: &[f64]| sum += state[4])
        .unwrap();
    let after = allocations_on_this_thread();
    assert_eq!(after - before, 0, "allocations during advance");
    assert!(sum.is_finite());
}

#[test]
fn cost_per_step_for_a_six_dimensional_system() {
    let integrator = AbmIntegrator::tenth_order().unwrap();
    let mut body = TorqueFreeRigidBody::janus_like();
    let n_steps = 1_000_000_u64;
    let clock = Instant::now();
    let run = integrator
        .integrate(
            &mut body,
            0.0,
            &RIGID_BODY_START,
            0.01,
            n_steps,
            1000,
            |_, _, _: &[f64]| {},
        )
        .unwrap();
    let elapsed = clock.elapsed().as_secs_f64();
    let nanoseconds_per_step = elapsed / n_steps as f64 * 1e9;
    println!(
        "cost: {n_steps} PECE steps of a 6-dimensional system in {elapsed:.3} s = {nanoseconds_per_step:.0} ns/step \
         ({} evaluations); 3.65e6 steps (100 years at 0.01 d) would take {:.2} s plus the right-hand side's own cost",
        run.diagnostics().derivative_evaluations,
        nanoseconds_per_step * 3.65e6 * 1e-9
    );
    let relative_energy_error =
        (body.kinetic_energy(run.state()) / body.kinetic_energy(&RIGID_BODY_START) - 1.0).abs();
    assert!(relative_energy_error <= 1e-12, "{relative_energy_error:e}");
}

// ---------------------------------------------------------------------------------------
// Stability on the imaginary axis (what limits the step of the rotation runs)
// ---------------------------------------------------------------------------------------

/// Roots of the characteristic polynomial of the PECE scheme applied to `y' = λ y`,
/// `z = h λ`, from the exact Adams weights: with `y_n = ζ^n`,
/// `ζ^k = (1 + z c_0) ζ^{k−1} + z² c_0 Σ_i b_i ζ^{k−1−i} + z Σ_{i≥1} c_i ζ^{k−i}`
/// (`b`: predictor weights, `c`: corrector weights). Durand–Kerner iteration.
fn pece_characteristic_roots(z: Complex64, order: usize) -> Vec<Complex64> {
    let predictor: Vec<f64> = adams_bashforth_weights(order)
        .unwrap()
        .iter()
        .map(|w| w.to_f64())
        .collect();
    let corrector: Vec<f64> = adams_moulton_weights(order)
        .unwrap()
        .iter()
        .map(|w| w.to_f64())
        .collect();
    // Monic polynomial ζ^k + a_{k−1} ζ^{k−1} + … + a_0, stored as coefficients[power].
    let mut coefficients = vec![Complex64::new(0.0, 0.0); order + 1];
    coefficients[order] = Complex64::new(1.0, 0.0);
    coefficients[order - 1] -= 1.0 + z * corrector[0];
    for (i, &b) in predictor.iter().enumerate() {
        coefficients[order - 1 - i] -= z * z * corrector[0] * b;
    }
    for (i, &c) in corrector.iter().enumerate().skip(1) {
        coefficients[order - i] -= z * c;
    }
    let evaluate = |x: Complex64| {
        coefficients
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &a| acc * x + a)
    };
    let seed = Complex64::new(0.4, 0.9);
    let mut roots: Vec<Complex64> = (0..order).map(|k| seed.powu(k as u32)).collect();
    for _ in 0..2000 {
        for k in 0..order {
            let denominator = (0..order)
                .filter(|&m| m != k)
                .fold(Complex64::new(1.0, 0.0), |acc, m| acc * (roots[k] - roots[m]));
            let correction = evaluate(roots[k]) / denominator;
            roots[k] -= correction;
        }
    }
    roots
}

fn largest_root_modulus(step_times_frequency: f64) -> f64 {
    pece_characteristic_roots(Complex64::new(0.0, step_times_frequency), 10)
        .iter()
        .map(|root| root.norm())
        .fold(0.0, f64::max)
}

/// Amplitude of a unit harmonic oscillator after `n_steps` steps of size `step`
/// (infinite if the integration overflowed).
fn oscillator_amplitude_after(step: f64, n_steps: u64) -> f64 {
    let mut oscillator = FnSystem::new(2, |_time: f64, y: &[f64], dydt: &mut [f64]| {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        Ok::<(), Infallible>(())
    });
    let integrator = AbmIntegrator::tenth_order().unwrap();
    match integrator.integrate(
        &mut oscillator,
        0.0,
        &[1.0, 0.0],
        step,
        n_steps,
        n_steps,
        |_, _, _: &[f64]| {},
    ) {
        Ok(run) => run.state()[0].hypot(run.state()[1]),
        Err(AbmError::NonFiniteState { .. }) | Err(AbmError::NonFiniteDerivative { .. }) => f64::INFINITY,
        Err(other) => panic!("unexpected error {other}"),
    }
}

#[test]
fn stability_limit_on_the_imaginary_axis_agrees_with_the_characteristic_roots() {
    // Bisection on h ω for the largest root modulus crossing 1 (from above 0.05, where the
    // scheme is certainly stable, to 0.5, where it is certainly not).
    assert!(largest_root_modulus(0.05) <= 1.0);
    assert!(largest_root_modulus(0.5) > 1.0);
    let (mut stable, mut unstable) = (0.05, 0.5);
    for _ in 0..40 {
        let middle = 0.5 * (stable + unstable);
        if largest_root_modulus(middle) <= 1.0 {
            stable = middle;
        } else {
            unstable = middle;
        }
    }
    let limit = 0.5 * (stable + unstable);
    // The integrator itself, over 2·10^4 steps, just below and just above the limit.
    let below = oscillator_amplitude_after(limit - 0.005, 20_000);
    let above = oscillator_amplitude_after(limit + 0.005, 20_000);
    println!(
        "stability limit of PECE AB10/AM10 on the imaginary axis: h ω = {limit:.4} \
         (amplitude after 2e4 steps: {below:.6} at h ω = {:.4}, {above:.3e} at {:.4}); \
         for a spin rate of about 9.04 rad/d (a period of about 0.695 d) this means h < {:.4} d",
        limit - 0.005,
        limit + 0.005,
        limit / 9.04
    );
    assert!((below - 1.0).abs() < 1e-6, "amplitude {below}");
    assert!(above > 10.0, "amplitude {above}");
}
