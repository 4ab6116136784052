//! Built-in N-body model: Saturn (oblate: J2, J4, J6), Janus and Epimetheus, integrated
//! in a Saturn-centred frame (Saturn's equator as xy-plane) with a 15th-order Gauss–Radau
//! collocation scheme. This replaces the JPL HORIZONS orbits that the paper interpolates
//! (§2.3, "Using the ephemerides in the numerical computations").
//!
//! The model is split at its seams: [`forces`] (Saturn's zonal field, the perturber rings,
//! the Saturn-centred equations of motion and their invariants), [`radau`] (the coefficients
//! of the 15th-order Gauss–Radau scheme) and [`propagator`] (the fixed-step propagation with
//! its implicit sweeps). Their items are re-exported here.
//!
//! Round-off behaviour: the energy error is not a pure random walk but a slow linear drift
//! whose rate grows with the step, of either sign depending on the node family; the products
//! τⱼh and h² are formed exactly because a rounded one adds a drift of the same kind
//! ([`Propagator::step`]). Its origin is not identified. `tests/ephemeris.rs`
//! (`barycentric_energy_is_conserved_over_the_century`) prints the largest energy deviation over
//! a century of the default ephemeris and bounds it.

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

pub mod forces;
pub mod propagator;
pub mod radau;

pub use forces::*;
pub use propagator::*;
pub use radau::*;

use super::rings::RingError;
use crate::elements::{CartesianState, ElementsError, OsculatingElements};
use crate::params::Body;

/// Errors of the N-body model and its integrator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NbodyError {
    /// A model parameter is unusable.
    #[error("invalid N-body parameter `{parameter}` = {value}: {reason}")]
    InvalidParameter {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The state became non-finite (collision or blow-up).
    #[error("integration produced a non-finite state at t = {time_s} s from the start epoch (a close encounter, or a body outside the interval {lo}-{hi} km from Saturn on which the perturber rings are tabulated)", lo = super::rings::RING_DOMAIN_KM.0, hi = super::rings::RING_DOMAIN_KM.1)]
    NonFiniteState { time_s: f64 },
    /// The implicit step equations did not converge.
    #[error("Gauss-Radau iteration did not converge at t = {time_s} s (relative change {relative_change:e}); reduce the step")]
    NoConvergence { time_s: f64, relative_change: f64 },
    /// Building a state from elements failed.
    #[error("initial elements of {body}: {source}")]
    Elements {
        body: &'static str,
        source: ElementsError,
    },
    /// The perturber rings could not be built.
    #[error("perturber rings: {0}")]
    Rings(#[from] RingError),
}

/// A conservative second-order system ẍ = f(t, x) of dimension `D`.
pub trait AccelerationModel<const D: usize> {
    /// Acceleration at time `time_s` (seconds from the start epoch) and position `position`.
    fn acceleration(&self, time_s: f64, position: &[f64; D]) -> [f64; D];
}

/// Index of a body in the 2-satellite arrays.
pub fn body_index(body: Body) -> usize {
    match body {
        Body::Janus => 0,
        Body::Epimetheus => 1,
    }
}

/// One body's state out of a 12-component system state.
pub fn body_state(state: &[f64; 12], body: Body) -> CartesianState {
    let o = 6 * body_index(body);
    CartesianState {
        position_km: [state[o], state[o + 1], state[o + 2]],
        velocity_km_s: [state[o + 3], state[o + 4], state[o + 5]],
    }
}

/// A synthetic Janus/Epimetheus-like horseshoe configuration at J2000 (not from the
/// paper, for tests and benchmarks until a fitted initial state exists): osculating
/// semi-major axes 151,460 and 151,410 km, e = 0.007 and 0.010, I = 0.003 rad, the two
/// bodies on opposite sides of Saturn.
pub fn synthetic_horseshoe_elements() -> [OsculatingElements; 2] {
    use crate::elements::ClassicalElements;
    let janus = ClassicalElements {
        semi_major_axis_km: 151_460.0,
        eccentricity: 0.007,
        inclination_rad: 0.003,
        longitude_of_pericentre_rad: 2.25,
        ascending_node_rad: 0.8,
        mean_longitude_rad: -2.0,
    };
    let epimetheus = ClassicalElements {
        semi_major_axis_km: 151_410.0,
        eccentricity: 0.010,
        inclination_rad: 0.003,
        longitude_of_pericentre_rad: -1.0,
        ascending_node_rad: 2.9,
        mean_longitude_rad: -2.0 + std::f64::consts::PI,
    };
    [
        OsculatingElements::from_classical(&janus),
        OsculatingElements::from_classical(&epimetheus),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::{elements_to_cartesian, kepler_advance, ClassicalElements};

    struct Kepler {
        mu: f64,
    }
    impl AccelerationModel<3> for Kepler {
        fn acceleration(&self, _t: f64, x: &[f64; 3]) -> [f64; 3] {
            let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
            let f = -self.mu / (r2 * r2.sqrt());
            [f * x[0], f * x[1], f * x[2]]
        }
    }

    fn kepler_error(steps_per_orbit: u32, orbits: u32, e: f64) -> f64 {
        let mu = 1.0;
        let el = OsculatingElements::from_classical(&ClassicalElements {
            semi_major_axis_km: 1.0,
            eccentricity: e,
            inclination_rad: 0.3,
            longitude_of_pericentre_rad: 0.5,
            ascending_node_rad: 1.0,
            mean_longitude_rad: 0.5, // start at pericentre
        });
        let s0 = elements_to_cartesian(&el, mu).unwrap();
        let period = 2.0 * std::f64::consts::PI;
        let h = period / steps_per_orbit as f64;
        let scheme = GaussRadau15::new();
        let model = Kepler { mu };
        let mut prop = Propagator::new(&model, &scheme, 0.0, s0.position_km, s0.velocity_km_s, h).unwrap();
        for _ in 0..steps_per_orbit * orbits {
            prop.step().unwrap();
        }
        let exact = elements_to_cartesian(&kepler_advance(&el, mu, prop.time_s()), mu).unwrap();
        (0..3)
            .map(|c| (prop.position()[c] - exact.position_km[c]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    #[test]
    fn global_error_on_an_eccentric_kepler_orbit_shows_order_about_15() {
        // e = 0.5, 10 orbits, against the analytic Kepler solution; steps chosen so that the
        // truncation error dominates round-off at both (the order below is measured on them).
        let coarse = kepler_error(16, 10, 0.5);
        let fine = kepler_error(32, 10, 0.5);
        let order = (coarse / fine).log2();
        assert!(
            order > 13.0 && order < 17.0,
            "observed order {order} ({coarse:e} -> {fine:e})"
        );
        // With a small step the error reaches the round-off floor of 10 orbits.
        assert!(kepler_error(64, 10, 0.01) < 1e-13);
    }

    #[test]
    fn radau_rule_is_exact_to_degree_14_and_stage_matrix_integrates_degree_7() {
        let sc = GaussRadau15::new();
        assert_eq!(sc.nodes[0], 0.0);
        for m in 0..=14 {
            let q: f64 = (0..8)
                .map(|l| (sc.velocity_weights[l] + sc.velocity_weights_low[l]) * sc.nodes[l].powi(m))
                .sum();
            assert!((q - 1.0 / (m as f64 + 1.0)).abs() < 2e-16, "degree {m}: {q}");
        }
        for j in 1..8 {
            let t = sc.nodes[j];
            for m in 0..=7 {
                let q: f64 = (0..8)
                    .map(|l| sc.node_position_matrix[j][l] * sc.nodes[l].powi(m))
                    .sum();
                let exact = t.powi(m + 2) / ((m as f64 + 1.0) * (m as f64 + 2.0));
                assert!((q - exact).abs() < 1e-15, "node {j}, degree {m}: {q} vs {exact}");
            }
            // The predictor reproduces polynomials of degree 7 at 1 + τⱼ.
            let p: f64 = (0..8)
                .map(|l| sc.predictor_matrix[j][l] * sc.nodes[l].powi(7))
                .sum();
            assert!((p - (1.0 + t).powi(7)).abs() < 1e-11 * (1.0 + t).powi(7));
        }
    }

    #[test]
    fn bad_step_is_an_error() {
        let sc = GaussRadau15::new();
        let model = Kepler { mu: 1.0 };
        assert!(Propagator::new(&model, &sc, 0.0, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0).is_err());
        assert!(Propagator::new(&model, &sc, 0.0, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], f64::NAN).is_err());
    }
}

#[cfg(test)]
mod field_tests {
    use super::*;

    fn saturn_like() -> ZonalGravity {
        ZonalGravity {
            gm_km3_s2: 3.79e7,
            reference_radius_km: 60_330.0,
            j2_j4_j6: [1.63e-2, -9.2e-4, 1.0e-4],
        }
    }

    #[test]
    fn closed_form_field_matches_legendre_recurrence() {
        let g = saturn_like();
        for r in [
            [151_000.0, 2_000.0, 400.0],
            [70_000.0, -30_000.0, 40_000.0],
            [1e3, 2e3, 8e4],
        ] {
            let a = g.acceleration_km_s2(&r);
            let b = g.acceleration_by_recurrence_km_s2(&r);
            let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() < 1e-14 * norm, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn paired_field_is_bit_identical_to_the_single_point_field() {
        let g = saturn_like();
        let points = [
            [151_000.0, 2_000.0, 400.0],
            [70_000.0, -30_000.0, 40_000.0],
            [-1e5, 3e4, -2e3],
            [1.2e5, -9e4, 1.0],
        ];
        for pair in points.windows(2) {
            let both = g.acceleration_pair_km_s2(&[pair[0], pair[1]]);
            for k in 0..2 {
                let single = g.acceleration_km_s2(&pair[k]);
                assert_eq!(
                    both[k].map(f64::to_bits),
                    single.map(f64::to_bits),
                    "{:?}",
                    pair[k]
                );
            }
        }
    }

    #[test]
    fn field_is_the_gradient_of_the_potential() {
        // Central differences of U (4th-order stencil) against the analytic gradient.
        let g = saturn_like();
        let r = [120_000.0, -50_000.0, 30_000.0];
        let a = g.acceleration_km_s2(&r);
        let d = 1.0;
        for c in 0..3 {
            let shifted = |k: f64| {
                let mut x = r;
                x[c] += k * d;
                g.potential_km2_s2(&x)
            };
            let grad =
                (-shifted(2.0) + 8.0 * shifted(1.0) - 8.0 * shifted(-1.0) + shifted(-2.0)) / (12.0 * d);
            assert!(
                (grad - a[c]).abs() < 1e-9 * a[c].abs().max(1e-6),
                "component {c}: {grad} vs {}",
                a[c]
            );
        }
    }
}
