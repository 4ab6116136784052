//! Coefficients of the 15th-order Gauss–Radau collocation scheme used by the ephemeris
//! integrator ([`super::Propagator`]), for ẍ = f(t, x) over one step.
//!
//!
//! [`GaussRadau15`] is an implicit Runge–Kutta–Nyström collocation method for ẍ = f(t, x):
//! the acceleration over a step is the degree-7 polynomial through its values at the eight
//! Gauss–Radau nodes of [0, 1] (0 included), integrated twice exactly. All coefficients are
//! computed at construction from the nodes (roots of P₇ + P₈) by Gauss–Legendre quadrature
//! of the Lagrange basis, in double-double arithmetic. The implicit node equations are
//! solved by Gauss–Seidel fixed-point sweeps started from the previous step's polynomial,
//! either until round-off convergence or, with [`super::Propagator::with_sweep_tolerance`], until a
//! sweep changes the node accelerations by less than a given fraction (the ephemeris default,
//! 1e-9: 2 sweeps per step at the 30-min step, 1 at 15 min); state updates use compensated
//! (Kahan) summation to keep round-off growth low over millions of steps.
//!
//!
//! Shown by the tests of [`super`] (the scheme integrates polynomials of degree ≤ 15
//! exactly, and a Kepler orbit to round-off).

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

use crate::numerics::roots::{bisect_infallible, Bracket, FULL_PRECISION_HALVINGS};

/// Number of Gauss–Radau nodes (including τ = 0).
pub(super) const RADAU_NODES: usize = 8;

/// Coefficients of the 8-node Gauss–Radau collocation scheme on [0, 1] (order 15).
///
/// All coefficients are computed in double-double arithmetic (≈ 32 digits). The weights of
/// the state update are kept as unevaluated sums `high + low` of two f64, so that the
/// quadrature identities they satisfy (Σ b = 1, Σ b̄ = 1/2, …) hold far below f64 rounding:
/// a weight reused at every step must not carry a fixed rounding error.
#[derive(Debug, Clone)]
pub struct GaussRadau15 {
    /// Nodes τ₀ = 0 < τ₁ < … < τ₇ < 1 (high parts).
    pub nodes: [f64; RADAU_NODES],
    /// Low parts of the nodes (see [`super::Propagator::step`] on why node times are kept exact).
    pub nodes_low: [f64; RADAU_NODES],
    /// v(1) = v₀ + h Σ b_l a_l (high parts).
    pub velocity_weights: [f64; RADAU_NODES],
    /// Low parts of the velocity weights.
    pub velocity_weights_low: [f64; RADAU_NODES],
    /// x(1) = x₀ + h v₀ + h² Σ b̄_l a_l (high parts).
    pub position_weights: [f64; RADAU_NODES],
    /// Low parts of the position weights.
    pub position_weights_low: [f64; RADAU_NODES],
    /// x(τⱼ) = x₀ + τⱼ h v₀ + h² Σ A_{jl} a_l.
    pub node_position_matrix: [[f64; RADAU_NODES]; RADAU_NODES],
    /// Extrapolation of the previous step's polynomial to this step's nodes, a(1 + τⱼ).
    pub predictor_matrix: [[f64; RADAU_NODES]; RADAU_NODES],
}

use crate::numerics::double_double::Dd;

/// Legendre polynomial P_n(x) and P_{n−1}(x) in double-double.
fn legendre_pair_dd(n: usize, x: Dd) -> (Dd, Dd) {
    let (mut prev, mut cur) = (Dd::new(1.0), x);
    if n == 0 {
        return (Dd::new(1.0), Dd::new(0.0));
    }
    for k in 1..n {
        let kf = k as f64;
        let next = (Dd::new(2.0 * kf + 1.0) * x * cur - Dd::new(kf) * prev) / Dd::new(kf + 1.0);
        prev = cur;
        cur = next;
    }
    (cur, prev)
}

/// dP_n/dx from P_n and P_{n−1}: n (x P_n − P_{n−1}) / (x² − 1).
fn legendre_derivative_dd(n: usize, x: Dd, pn: Dd, pn_1: Dd) -> Dd {
    Dd::new(n as f64) * (x * pn - pn_1) / (x * x - Dd::new(1.0))
}

/// Legendre polynomial P_n(x) and P_{n−1}(x).
fn legendre_pair(n: usize, x: f64) -> (f64, f64) {
    let (a, b) = legendre_pair_dd(n, Dd::new(x));
    (a.to_f64(), b.to_f64())
}

/// Roots in (−1, 1) of a function with simple, well-separated roots (grid scan + bisection).
fn bracketed_roots(f: impl Fn(f64) -> f64) -> Vec<f64> {
    let samples = 4000;
    let mut roots = Vec::new();
    let mut x0 = -1.0 + 1e-9;
    let mut f0 = f(x0);
    for i in 1..=samples {
        let x1 = -1.0 + 2.0 * i as f64 / samples as f64 - if i == samples { 1e-9 } else { 0.0 };
        let f1 = f(x1);
        if f0 == 0.0 || f0 * f1 < 0.0 {
            let bracket = Bracket {
                lo: x0,
                hi: x1,
                f_lo: f0,
                f_hi: f1,
            };
            roots.push(bisect_infallible(bracket, FULL_PRECISION_HALVINGS, &f).midpoint());
        }
        x0 = x1;
        f0 = f1;
    }
    roots
}

/// Newton polishing of a root in double-double; `f` returns (value, derivative).
fn polish_root(x: f64, f: impl Fn(Dd) -> (Dd, Dd)) -> Dd {
    let mut x = Dd::new(x);
    for _ in 0..3 {
        let (value, derivative) = f(x);
        x = x - value / derivative;
    }
    x
}

impl GaussRadau15 {
    /// Builds the scheme (nodes and all weights) from first principles.
    pub fn new() -> Self {
        let nodes_dd = radau_nodes_dd();
        // 8-point Gauss–Legendre rule on [0, 1]: exact for the degree ≤ 8 integrands below.
        let gauss = gauss_legendre_unit_interval();
        let lagrange = |l: usize, t: Dd| lagrange_basis(&nodes_dd, l, t);
        let one = Dd::new(1.0);
        let mut scheme = GaussRadau15 {
            nodes: nodes_dd.map(|x| x.hi),
            nodes_low: nodes_dd.map(|x| x.lo),
            velocity_weights: [0.0; RADAU_NODES],
            velocity_weights_low: [0.0; RADAU_NODES],
            position_weights: [0.0; RADAU_NODES],
            position_weights_low: [0.0; RADAU_NODES],
            node_position_matrix: [[0.0; RADAU_NODES]; RADAU_NODES],
            predictor_matrix: [[0.0; RADAU_NODES]; RADAU_NODES],
        };
        for l in 0..RADAU_NODES {
            let mut velocity = Dd::new(0.0);
            let mut position = Dd::new(0.0);
            for &(t, w) in &gauss {
                let basis = lagrange(l, t);
                velocity = velocity + w * basis;
                position = position + w * (one - t) * basis;
            }
            scheme.velocity_weights[l] = velocity.hi;
            scheme.velocity_weights_low[l] = velocity.lo;
            scheme.position_weights[l] = position.hi;
            scheme.position_weights_low[l] = position.lo;
            for j in 0..RADAU_NODES {
                let tj = nodes_dd[j];
                // ∫₀^{τj} (τj − τ) L_l(τ) dτ = τj² ∫₀¹ (1 − s) L_l(τj s) ds.
                let mut integral = Dd::new(0.0);
                for &(s, w) in &gauss {
                    integral = integral + w * (one - s) * lagrange(l, tj * s);
                }
                scheme.node_position_matrix[j][l] = (tj * tj * integral).to_f64();
                scheme.predictor_matrix[j][l] = lagrange(l, one + tj).to_f64();
            }
        }
        scheme
    }
}

/// The Gauss–Radau nodes on [0, 1] in double-double: 0 and the images of the 7 roots of
/// P7 + P8 in (−1, 1) (the nodes on [−1, 1] with −1 included).
fn radau_nodes_dd() -> [Dd; RADAU_NODES] {
    let radau_function = |x: Dd| {
        let (p8, p7) = legendre_pair_dd(8, x);
        let (_, p6) = legendre_pair_dd(7, x);
        let derivative = legendre_derivative_dd(8, x, p8, p7) + legendre_derivative_dd(7, x, p7, p6);
        (p7 + p8, derivative)
    };
    let radau: Vec<Dd> = bracketed_roots(|x| {
        let (p8, p7) = legendre_pair(8, x);
        p7 + p8
    })
    .into_iter()
    .map(|x| polish_root(x, radau_function))
    .collect();
    // The root count of P7 + P8 in (−1, 1) is a mathematical fact (7), not an input.
    debug_assert_eq!(radau.len(), RADAU_NODES - 1);
    let half = Dd::new(0.5);
    let mut nodes_dd = [Dd::new(0.0); RADAU_NODES];
    for (i, x) in radau.iter().take(RADAU_NODES - 1).enumerate() {
        nodes_dd[i + 1] = half * (*x + Dd::new(1.0));
    }
    nodes_dd
}

/// The 8-point Gauss–Legendre rule on [0, 1] in double-double: (node, weight) pairs.
fn gauss_legendre_unit_interval() -> Vec<(Dd, Dd)> {
    let half = Dd::new(0.5);
    bracketed_roots(|x| legendre_pair(8, x).0)
        .into_iter()
        .map(|x0| {
            let x = polish_root(x0, |x| {
                let (p8, p7) = legendre_pair_dd(8, x);
                (p8, legendre_derivative_dd(8, x, p8, p7))
            });
            let (p8, p7) = legendre_pair_dd(8, x);
            let dp8 = legendre_derivative_dd(8, x, p8, p7);
            let weight = Dd::new(1.0) / ((Dd::new(1.0) - x * x) * dp8 * dp8);
            (half * (x + Dd::new(1.0)), weight)
        })
        .collect()
}

/// The Lagrange basis polynomial L_l of the nodes at `t`.
fn lagrange_basis(nodes: &[Dd; RADAU_NODES], l: usize, t: Dd) -> Dd {
    let mut v = Dd::new(1.0);
    for m in 0..RADAU_NODES {
        if m != l {
            v = v * (t - nodes[m]) / (nodes[l] - nodes[m]);
        }
    }
    v
}

impl Default for GaussRadau15 {
    fn default() -> Self {
        Self::new()
    }
}
