//! Free librations of the obliquity about Cassini state 1 (appendix "Free librations of the
//! obliquity", `equ:hamilk` … `equ:tv2`).
//!
//! The spin axis s (unit vector) obeys `equ:ward`, ds/dt = α (s·n)(s×n) + Ω̇ (s×k), written in the
//! frame that precesses with the orbit, where the orbit normal n and the reference normal k are
//! fixed. It is the flow ds/dt = ∇H × s of the Hamiltonian `equ:hamilk`,
//! H = −(α/2)(s·n)² − Ω̇ (s·k), which on the Cassini plane (s, n, k coplanar, angle I + ε from k)
//! is `equ:hamilk2`, H = −(α/2) cos²ε − Ω̇ cos(I + ε).
//!
//! Canonical pair: the obliquity ε is not canonical (the paper's remark before `equ:hamilk5`).
//! A canonical pair is (φ, X) with X = s·k = cos(angle from k) the momentum and φ the azimuth of s
//! about k the coordinate: φ̇ = ∂H/∂X, Ẋ = −∂H/∂φ. [`canonical_hamiltonian`] gives H(φ, X).
//!
//! Numerically, the vector equation is integrated directly (classical RK4, no canonical choice
//! needed) and the free frequency is read from the zero crossings of the out-of-plane component.
//! The linearisation of `equ:ward` about the exact state 1 (ε0) gives
//! ω_lin² = (α cos 2ε0 + Ω̇ cos(I + ε0)) (α cos²ε0 + Ω̇ cos(I + ε0)), which reduces to
//! ω_v = α + Ω̇ cos I of `equ:tv` when ε0 → 0; they differ at second order in ε0 (and I).

use super::cassini::{cassini_states, precession_ratio};
use super::{require_finite, require_positive, AnalyticError};
use std::f64::consts::PI;

/// A 3-vector in the frame precessing with the orbit: z along k, the orbit normal in the x–z plane.
pub type Vector3 = nalgebra::Vector3<f64>;

/// The reference normal k (z axis).
pub const REFERENCE_NORMAL: Vector3 = Vector3::new(0.0, 0.0, 1.0);

/// The orbit normal n at inclination I on the reference plane, (sin I, 0, cos I).
pub fn orbit_normal(inclination_rad: f64) -> Vector3 {
    let (s, c) = inclination_rad.sin_cos();
    Vector3::new(s, 0.0, c)
}

/// The spin axis on the Cassini plane at obliquity ε (angle I + ε from k, the paper's convention):
/// (sin(I + ε), 0, cos(I + ε)).
pub fn spin_axis_from_obliquity(obliquity_rad: f64, inclination_rad: f64) -> Vector3 {
    let (s, c) = (inclination_rad + obliquity_rad).sin_cos();
    Vector3::new(s, 0.0, c)
}

/// Right-hand side of `equ:ward`, ds/dt = α (s·n)(s×n) + Ω̇ (s×k), in the unit of α and Ω̇.
pub fn spin_axis_rate(
    spin_axis: Vector3,
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Vector3 {
    let n = orbit_normal(inclination_rad);
    let a = alpha_rad_per_year * spin_axis.dot(&n);
    let term_n = spin_axis.cross(&n);
    let term_k = spin_axis.cross(&REFERENCE_NORMAL);
    term_n * a + term_k * node_rate_rad_per_year
}

/// The obliquity Hamiltonian `equ:hamilk`, H = −(α/2)(s·n)² − Ω̇ (s·k).
pub fn obliquity_hamiltonian(
    spin_axis: Vector3,
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> f64 {
    let sn = spin_axis.dot(&orbit_normal(inclination_rad));
    -0.5 * alpha_rad_per_year * sn * sn - node_rate_rad_per_year * spin_axis[2]
}

/// `equ:hamilk2`: H on the Cassini plane, −(α/2) cos²ε − Ω̇ cos(I + ε).
pub fn obliquity_hamiltonian_coplanar(
    obliquity_rad: f64,
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> f64 {
    -0.5 * alpha_rad_per_year * obliquity_rad.cos().powi(2)
        - node_rate_rad_per_year * (inclination_rad + obliquity_rad).cos()
}

/// The unit spin axis of canonical coordinates (φ, X), |X| ≤ 1.
pub fn spin_axis_from_canonical(azimuth_rad: f64, momentum: f64) -> Vector3 {
    let rho = (1.0 - momentum * momentum).max(0.0).sqrt();
    Vector3::new(rho * azimuth_rad.cos(), rho * azimuth_rad.sin(), momentum)
}

/// `equ:hamilk` in the canonical pair (φ, X): H = −(α/2)(√(1 − X²) cos φ sin I + X cos I)² − Ω̇ X.
pub fn canonical_hamiltonian(
    azimuth_rad: f64,
    momentum: f64,
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> f64 {
    obliquity_hamiltonian(
        spin_axis_from_canonical(azimuth_rad, momentum),
        alpha_rad_per_year,
        node_rate_rad_per_year,
        inclination_rad,
    )
}

/// Frequency of the linearised motion of `equ:ward` about an equilibrium ε0 on the Cassini plane:
/// ω_lin = √((α cos 2ε0 + Ω̇ cos(I + ε0))(α cos²ε0 + Ω̇ cos(I + ε0))) (rad/y). At ε0 = 0 it is
/// α + Ω̇ cos I, `equ:tv`. Errors if the equilibrium is not elliptic (the product is negative).
pub fn linearised_frequency(
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    equilibrium_obliquity_rad: f64,
) -> Result<f64, AnalyticError> {
    let (alpha, node) = (
        require_finite("alpha_rad_per_year", alpha_rad_per_year)?,
        require_finite("node_rate_rad_per_year", node_rate_rad_per_year)?,
    );
    let eps0 = require_finite("equilibrium_obliquity_rad", equilibrium_obliquity_rad)?;
    let k_term = node * (inclination_rad + eps0).cos();
    let in_plane = alpha * (2.0 * eps0).cos() + k_term;
    let out_of_plane = alpha * eps0.cos().powi(2) + k_term;
    let product = in_plane * out_of_plane;
    if product <= 0.0 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "equilibrium_obliquity_rad",
            value: eps0,
            reason: "the equilibrium is hyperbolic (no oscillation)",
        });
    }
    Ok(product.sqrt())
}

/// One classical Runge–Kutta step of `equ:ward`.
pub fn rk4_step(
    spin_axis: Vector3,
    step_years: f64,
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Vector3 {
    let f = |s: Vector3| spin_axis_rate(s, alpha_rad_per_year, node_rate_rad_per_year, inclination_rad);
    let k1 = f(spin_axis);
    let k2 = f(spin_axis + k1 * (0.5 * step_years));
    let k3 = f(spin_axis + k2 * (0.5 * step_years));
    let k4 = f(spin_axis + k3 * step_years);
    let mut out = spin_axis;
    for i in 0..3 {
        out[i] += step_years / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// Result of [`measure_free_obliquity_frequency`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeObliquityMeasurement {
    /// Exact Cassini state 1 about which the spin axis oscillates (rad).
    pub equilibrium_obliquity_rad: f64,
    /// Frequency measured from the zero crossings (rad/y).
    pub measured_frequency_rad_per_year: f64,
    /// Linearised frequency about the exact state 1 ([`linearised_frequency`]), rad/y.
    pub linearised_frequency_rad_per_year: f64,
    /// ω_v = α + Ω̇ cos I of `equ:tv`, rad/y.
    pub equ_tv_frequency_rad_per_year: f64,
    /// Number of full periods between the first and last upward crossings used.
    pub periods_measured: usize,
    /// Largest |‖s‖ − 1| along the run (integration check).
    pub max_norm_error: f64,
    /// Largest |H − H0| / |H0| along the run (integration check).
    pub max_relative_energy_error: f64,
}

/// Upward zero of the cubic Hermite interpolant of y on [0, h] (values y0 < 0 ≤ y1, slopes d0, d1),
/// found by bisection; returns the offset from the left end.
fn hermite_zero(y0: f64, y1: f64, d0: f64, d1: f64, h: f64) -> Result<f64, AnalyticError> {
    let p = |t: f64| {
        let u = t / h;
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * y0
            + (u3 - 2.0 * u2 + u) * h * d0
            + (-2.0 * u3 + 3.0 * u2) * y1
            + (u3 - u2) * h * d1
    };
    super::bisect_to_full_precision(p, 0.0, h, "measure_free_obliquity_frequency (crossing)")
}

/// Integrates `equ:ward` from the exact Cassini state 1 displaced by `amplitude_rad` in obliquity
/// (on the Cassini plane) for `periods` free periods with `steps_per_period` RK4 steps each, and
/// measures the oscillation frequency from the upward zero crossings of the out-of-plane
/// component s_y (each crossing located on the cubic Hermite interpolant of s_y and ds_y/dt).
pub fn measure_free_obliquity_frequency(
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    amplitude_rad: f64,
    steps_per_period: usize,
    periods: usize,
) -> Result<FreeObliquityMeasurement, AnalyticError> {
    let alpha = require_positive("alpha_rad_per_year", alpha_rad_per_year)?;
    let node = require_finite("node_rate_rad_per_year", node_rate_rad_per_year)?;
    let inc = require_finite("inclination_rad", inclination_rad)?;
    let amplitude = require_positive("amplitude_rad", amplitude_rad)?;
    if steps_per_period < 8 || periods < 2 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "steps_per_period",
            value: steps_per_period as f64,
            reason: "need at least 8 steps per period and 2 periods",
        });
    }
    let eps0 = cassini_states(precession_ratio(alpha, node)?, inc)?
        .state1_rad
        .ok_or(AnalyticError::InvalidArgument {
            parameter: "alpha_rad_per_year",
            value: alpha,
            reason: "Cassini state 1 does not exist for this α/Ω̇",
        })?;
    let omega_lin = linearised_frequency(alpha, node, inc, eps0)?;
    let omega_v = alpha + node * inc.cos();
    let h = 2.0 * PI / omega_lin / steps_per_period as f64;
    let total_steps = steps_per_period * (periods + 1);

    let mut s = spin_axis_from_obliquity(eps0 + amplitude, inc);
    let h0 = obliquity_hamiltonian(s, alpha, node, inc);
    let energy_scale = h0.abs().max(f64::MIN_POSITIVE);
    let (mut max_norm_error, mut max_energy_error) = (0.0_f64, 0.0_f64);
    let mut crossings = Vec::new();
    let mut rate = spin_axis_rate(s, alpha, node, inc);
    for k in 0..total_steps {
        let next = rk4_step(s, h, alpha, node, inc);
        let next_rate = spin_axis_rate(next, alpha, node, inc);
        if s[1] < 0.0 && next[1] >= 0.0 {
            let dt = hermite_zero(s[1], next[1], rate[1], next_rate[1], h)?;
            crossings.push(k as f64 * h + dt);
        }
        s = next;
        rate = next_rate;
        max_norm_error = max_norm_error.max((s.norm() - 1.0).abs());
        max_energy_error =
            max_energy_error.max((obliquity_hamiltonian(s, alpha, node, inc) - h0).abs() / energy_scale);
    }
    if crossings.len() < 2 {
        return Err(AnalyticError::Numerical {
            routine: "measure_free_obliquity_frequency",
            reason: format!("only {} upward crossings in {periods} periods", crossings.len()),
        });
    }
    let periods_measured = crossings.len() - 1;
    let span = crossings[periods_measured] - crossings[0];
    Ok(FreeObliquityMeasurement {
        equilibrium_obliquity_rad: eps0,
        measured_frequency_rad_per_year: 2.0 * PI * periods_measured as f64 / span,
        linearised_frequency_rad_per_year: omega_lin,
        equ_tv_frequency_rad_per_year: omega_v,
        periods_measured,
        max_norm_error,
        max_relative_energy_error: max_energy_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Janus-like inputs: α ≈ 1162 rad/y, Ω̇ ≈ −13.04 rad/y, I ≈ 2.87e-3 rad.
    const JANUS_LIKE: (f64, f64, f64) = (1161.7, -13.0387, 2.87e-3);

    #[test]
    fn ward_equation_is_the_hamiltonian_flow_in_the_canonical_pair() {
        // φ̇ = ∂H/∂X and Ẋ = −∂H/∂φ, checked by central differences of H(φ, X) against equ:ward.
        let (alpha, node, inc) = (50.0, -13.0, 0.2);
        for &(phi, x) in &[(0.3, 0.9), (-1.2, 0.2), (2.5, -0.6)] {
            let s = spin_axis_from_canonical(phi, x);
            let v = spin_axis_rate(s, alpha, node, inc);
            let rho2 = s[0] * s[0] + s[1] * s[1];
            let phi_dot = (s[0] * v[1] - s[1] * v[0]) / rho2;
            let x_dot = v[2];
            let d = 1e-6;
            let dh_dx = (canonical_hamiltonian(phi, x + d, alpha, node, inc)
                - canonical_hamiltonian(phi, x - d, alpha, node, inc))
                / (2.0 * d);
            let dh_dphi = (canonical_hamiltonian(phi + d, x, alpha, node, inc)
                - canonical_hamiltonian(phi - d, x, alpha, node, inc))
                / (2.0 * d);
            assert!(
                (phi_dot - dh_dx).abs() < 1e-7 * (1.0 + dh_dx.abs()),
                "φ̇ {phi_dot} vs ∂H/∂X {dh_dx}"
            );
            assert!(
                (x_dot + dh_dphi).abs() < 1e-7 * (1.0 + dh_dphi.abs()),
                "Ẋ {x_dot} vs −∂H/∂φ {}",
                -dh_dphi
            );
        }
    }

    #[test]
    fn coplanar_hamiltonian_matches_the_vector_form() {
        let (alpha, node, inc) = JANUS_LIKE;
        for &eps in &[0.0, 1e-4, 0.3, -1.0] {
            let a = obliquity_hamiltonian(spin_axis_from_obliquity(eps, inc), alpha, node, inc);
            let b = obliquity_hamiltonian_coplanar(eps, alpha, node, inc);
            assert!((a - b).abs() < 1e-12 * alpha);
        }
    }

    #[test]
    fn cassini_state1_is_a_fixed_point_of_ward() {
        let (alpha, node, inc) = JANUS_LIKE;
        let eps0 = cassini_states(alpha / node, inc).unwrap().state1_rad.unwrap();
        let v = spin_axis_rate(spin_axis_from_obliquity(eps0, inc), alpha, node, inc);
        assert!(v.norm() < 1e-12 * alpha);
    }

    #[test]
    fn small_oscillation_frequency_matches_equ_tv_for_janus_like_inputs() {
        // "Small": amplitude 1e-4 rad (≈ 20 arcsec, a few times ε0), where the amplitude-dependent
        // shift (∝ A², about 1e-9 relative) is far below the 1e-6 tolerance; the ε0² difference
        // between the exact linearisation and equ:tv is ~5e-10 relative here.
        let (alpha, node, inc) = JANUS_LIKE;
        let m = measure_free_obliquity_frequency(alpha, node, inc, 1e-4, 2000, 100).unwrap();
        let rel = (m.measured_frequency_rad_per_year - m.equ_tv_frequency_rad_per_year).abs()
            / m.equ_tv_frequency_rad_per_year;
        assert!(rel < 1e-6, "relative difference to α + Ω̇ cos I: {rel:e}");
        assert!(
            m.max_norm_error < 1e-12 && m.max_relative_energy_error < 1e-12,
            "{m:?}"
        );
    }

    #[test]
    fn measured_frequency_matches_the_exact_linearisation_where_it_differs_from_equ_tv() {
        // Large ε0 (α/Ω̇ = −3, I = 0.3): the linearisation about the exact state 1 and α + Ω̇ cos I
        // differ at O(ε0²); the measurement must side with the linearisation.
        let (alpha, node, inc) = (39.0, -13.0, 0.3);
        let m = measure_free_obliquity_frequency(alpha, node, inc, 1e-5, 2000, 60).unwrap();
        let to_lin = (m.measured_frequency_rad_per_year / m.linearised_frequency_rad_per_year - 1.0).abs();
        let lin_vs_tv = (m.linearised_frequency_rad_per_year / m.equ_tv_frequency_rad_per_year - 1.0).abs();
        assert!(to_lin < 1e-8, "measured vs linearised: {to_lin:e}");
        assert!(
            lin_vs_tv > 1e-3,
            "the two expressions should differ here: {lin_vs_tv:e}"
        );
    }

    #[test]
    fn frequency_error_shrinks_with_amplitude_squared() {
        let (alpha, node, inc) = (39.0, -13.0, 0.3);
        let shift = |a: f64| {
            let m = measure_free_obliquity_frequency(alpha, node, inc, a, 2000, 60).unwrap();
            m.measured_frequency_rad_per_year / m.linearised_frequency_rad_per_year - 1.0
        };
        let (s1, s2, s3) = (shift(0.008), shift(0.004), shift(0.002));
        for (big, small) in [(s1, s2), (s2, s3)] {
            let ratio = big / small;
            assert!(
                (ratio - 4.0).abs() < 0.1,
                "halving the amplitude divides the shift by {ratio} (expected 4)"
            );
        }
    }
}
