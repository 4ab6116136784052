//! Analytical free frequencies and forced librations (section "Analytical validations"):
//!
//! - the free longitudinal frequency ω_u = n √(3(B − A)/C) = 2n √(3 C22/(C/MR²)), `equ:omegu`
//!   (small-amplitude limit of the pendulum `equ:goldreich`, `equ:goldreich2`);
//! - the physical libration γ = 2e/(1 − (n/ω_u)²) of `equ:libfor` and the tidal libration
//!   ψ = −2e/(1 − (ω_u/n)²) of `equ:libtid` (signed amplitudes of the sin(nt + φ) term, as the
//!   paper prints them; γ − ψ = 2e, the optical libration);
//! - the free obliquity frequency ω_v = α + Ω̇ cos I and period T_v, `equ:tv`, and the period from
//!   the equilibrium obliquity, T_v = −2π ε0/(Ω̇ sin I), `equ:tv2`;
//! - the sensitivity dγ/dT_u that makes Epimetheus' libration fragile near the 1:1 secondary
//!   resonance ω_u = n.
//!
//! Frequencies in rad/y; periods returned in days (Julian years of 365.25 d, `crate::units`).

use super::{require_finite, require_non_negative, require_non_zero, require_positive, AnalyticError};
use crate::numerics::roots::{midpoint_by_sign, FULL_PRECISION_HALVINGS};
use crate::units::DAYS_PER_JULIAN_YEAR;
use std::f64::consts::PI;

/// Free longitudinal frequency ω_u = n √(3 (B − A)/C), Eq. `equ:omegu`, in the unit of n.
pub fn free_longitudinal_frequency(
    mean_motion_rad_per_year: f64,
    b_minus_a_over_c: f64,
) -> Result<f64, AnalyticError> {
    let n = require_positive("mean_motion_rad_per_year", mean_motion_rad_per_year)?;
    let x = require_non_negative("b_minus_a_over_c", b_minus_a_over_c)?;
    Ok(n * (3.0 * x).sqrt())
}

/// Free longitudinal frequency from the gravity field, ω_u = 2n √(3 C22/(C/MR²)), the second form
/// of `equ:omegu`.
pub fn free_longitudinal_frequency_from_c22(
    mean_motion_rad_per_year: f64,
    c22: f64,
    c_over_mr2: f64,
) -> Result<f64, AnalyticError> {
    let c22 = require_non_negative("c22", c22)?;
    let c = require_positive("c_over_mr2", c_over_mr2)?;
    free_longitudinal_frequency(mean_motion_rad_per_year, 4.0 * c22 / c)
}

/// Period in days of a frequency in rad/y: 2π/ω × 365.25.
pub fn period_days(frequency_rad_per_year: f64) -> Result<f64, AnalyticError> {
    let w = require_non_zero("frequency_rad_per_year", frequency_rad_per_year)?;
    Ok(2.0 * PI / w * DAYS_PER_JULIAN_YEAR)
}

/// Frequency in rad/y of a period in days (inverse of [`period_days`]).
pub fn frequency_rad_per_year(period_days: f64) -> Result<f64, AnalyticError> {
    let t = require_non_zero("period_days", period_days)?;
    Ok(2.0 * PI * DAYS_PER_JULIAN_YEAR / t)
}

fn check_libration_inputs(e: f64, n: f64, omega_u: f64) -> Result<(), AnalyticError> {
    require_non_negative("eccentricity", e)?;
    require_positive("mean_motion_rad_per_year", n)?;
    require_positive("free_frequency_rad_per_year", omega_u)?;
    if omega_u == n {
        return Err(AnalyticError::Resonance {
            parameter: "free_frequency_rad_per_year",
            value: omega_u,
            what: "the forced longitudinal libration (ω_u = n)",
        });
    }
    Ok(())
}

/// Signed amplitude of the physical libration γ = 2e/(1 − (n/ω_u)²), Eq. `equ:libfor`, in rad
/// (coefficient of sin(nt + φ)). Negative below the resonance (ω_u < n), as for both satellites.
pub fn physical_libration_amplitude(
    eccentricity: f64,
    mean_motion_rad_per_year: f64,
    free_frequency_rad_per_year: f64,
) -> Result<f64, AnalyticError> {
    let q = mean_motion_rad_per_year / free_frequency_rad_per_year;
    forced_libration_amplitude(
        eccentricity,
        mean_motion_rad_per_year,
        free_frequency_rad_per_year,
        q,
    )
}

/// Signed amplitude of the tidal libration ψ = −2e/(1 − (ω_u/n)²), Eq. `equ:libtid`, in rad.
pub fn tidal_libration_amplitude(
    eccentricity: f64,
    mean_motion_rad_per_year: f64,
    free_frequency_rad_per_year: f64,
) -> Result<f64, AnalyticError> {
    let q = free_frequency_rad_per_year / mean_motion_rad_per_year;
    let amplitude = forced_libration_amplitude(
        eccentricity,
        mean_motion_rad_per_year,
        free_frequency_rad_per_year,
        q,
    )?;
    Ok(-amplitude)
}

/// 2e/(1 − q²), the common form of `equ:libfor` (q = n/ω_u) and `equ:libtid` (q = ω_u/n, sign
/// flipped), after [`check_libration_inputs`].
fn forced_libration_amplitude(
    eccentricity: f64,
    mean_motion_rad_per_year: f64,
    free_frequency_rad_per_year: f64,
    q: f64,
) -> Result<f64, AnalyticError> {
    check_libration_inputs(
        eccentricity,
        mean_motion_rad_per_year,
        free_frequency_rad_per_year,
    )?;
    Ok(2.0 * eccentricity / (1.0 - q * q))
}

/// dγ/dT_u in rad per day: the derivative of `equ:libfor` with respect to the free period
/// T_u = 2π/ω_u (days). With q = n T_u/(2π), γ = 2e/(1 − q²) and dγ/dT_u = 4e q²/((1 − q²)² T_u).
pub fn physical_libration_sensitivity_to_free_period(
    eccentricity: f64,
    mean_motion_rad_per_year: f64,
    free_period_days: f64,
) -> Result<f64, AnalyticError> {
    let t = require_positive("free_period_days", free_period_days)?;
    let omega_u = frequency_rad_per_year(t)?;
    check_libration_inputs(eccentricity, mean_motion_rad_per_year, omega_u)?;
    let q = mean_motion_rad_per_year / omega_u;
    let d = 1.0 - q * q;
    Ok(4.0 * eccentricity * q * q / (d * d * t))
}

/// dγ/d((B − A)/C) in rad per unit of (B − A)/C: with ω_u from `equ:omegu`, `equ:libfor` reads
/// γ = 2e · 3x/(3x − 1) with x = (B − A)/C, independent of n, so dγ/dx = −6e/(3x − 1)². It grows
/// without bound at the secondary resonance x = 1/3 (`fig:errepime`).
pub fn physical_libration_sensitivity_to_b_minus_a_over_c(
    eccentricity: f64,
    b_minus_a_over_c: f64,
) -> Result<f64, AnalyticError> {
    let e = require_non_negative("eccentricity", eccentricity)?;
    let x = require_positive("b_minus_a_over_c", b_minus_a_over_c)?;
    let d = 3.0 * x - 1.0;
    if d == 0.0 {
        return Err(AnalyticError::Resonance {
            parameter: "b_minus_a_over_c",
            value: x,
            what: "dγ/d((B − A)/C) (ω_u = n)",
        });
    }
    Ok(-6.0 * e / (d * d))
}

/// Bessel function of the first kind J1(x), by its power series (accurate to rounding for
/// |x| ≤ 4, the range of [`physical_libration_amplitude_harmonic_balance`]).
pub fn bessel_j1(x: f64) -> Result<f64, AnalyticError> {
    let x = require_finite("x", x)?;
    if x.abs() > 4.0 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "x",
            value: x,
            reason: "the power series is used for |x| ≤ 4 only",
        });
    }
    let q = -0.25 * x * x;
    let (mut term, mut sum) = (0.5 * x, 0.0);
    for k in 1..60 {
        sum += term;
        term *= q / (k as f64 * (k as f64 + 1.0));
        if term.abs() <= f64::EPSILON * sum.abs() * 1e-2 {
            break;
        }
    }
    Ok(sum + term)
}

/// Signed amplitude G (rad) of the physical libration at the forcing frequency beyond the linear
/// `equ:libfor`: the first harmonic balance of the pendulum γ̈ = −(ω_u²/2) sin 2ψ (`equ:goldreich`
/// in the tidal angle ψ = γ − 2e sin(ft), the optical libration being 2e sin(ft)). With
/// γ = G sin(ft), the first harmonic of sin(2Ψ sin ft) is 2 J1(2Ψ) sin(ft), so
/// f² G = ω_u² J1(2(G − 2e)); as Ψ grows the pendulum's frequency drops, which detunes a
/// forcing above ω_u and caps the amplitude near the secondary resonance. Reduces to `equ:libfor`
/// as e → 0. Solved by bisection on the branch continued from the linear solution, for
/// 0 < ω_u < f (below the resonance, the case of both satellites).
pub fn physical_libration_amplitude_harmonic_balance(
    eccentricity: f64,
    forcing_frequency: f64,
    free_frequency: f64,
) -> Result<f64, AnalyticError> {
    check_libration_inputs(eccentricity, forcing_frequency, free_frequency)?;
    if free_frequency > forcing_frequency {
        return Err(AnalyticError::InvalidArgument {
            parameter: "free_frequency",
            value: free_frequency,
            reason: "the harmonic balance is solved below the resonance only (ω_u < forcing frequency)",
        });
    }
    let (e, f2, w2) = (
        eccentricity,
        forcing_frequency * forcing_frequency,
        free_frequency * free_frequency,
    );
    if e == 0.0 {
        return Ok(0.0);
    }
    let balance =
        |g: f64| -> Result<f64, AnalyticError> { Ok(f2 * g - w2 * bessel_j1(2.0 * (g - 2.0 * e))?) };
    // Bracket: at the linear solution f² G_lin = ω_u² Ψ_lin with Ψ_lin < 0, and J1(2Ψ) > Ψ for
    // Ψ < 0, so balance(G_lin) < 0; balance(0) = ω_u² J1(4e) > 0. The lower end is capped where
    // |2Ψ| reaches the range of the J1 series.
    let linear = 2.0 * e / (1.0 - f2 / w2);
    let lower = linear.max(2.0 * e - 2.0);
    let (lo, hi) = (lower, 0.0_f64);
    let (f_lo, f_hi) = (balance(lo)?, balance(hi)?);
    if f_lo.signum() == f_hi.signum() {
        return Err(AnalyticError::Numerical {
            routine: "physical_libration_amplitude_harmonic_balance",
            reason: format!("no sign change on [{lo}, 0] (balance {f_lo:e}, {f_hi:e})"),
        });
    }
    midpoint_by_sign(lo, hi, f_lo, FULL_PRECISION_HALVINGS, balance)
}

/// Free obliquity frequency ω_v = α + Ω̇ cos I, Eq. `equ:tv` (rad/y).
pub fn free_obliquity_frequency(
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Result<f64, AnalyticError> {
    let alpha = require_finite("alpha_rad_per_year", alpha_rad_per_year)?;
    let node = require_finite("node_rate_rad_per_year", node_rate_rad_per_year)?;
    let inc = require_finite("inclination_rad", inclination_rad)?;
    Ok(alpha + node * inc.cos())
}

/// Free obliquity period T_v = 2π/(α + Ω̇ cos I), Eq. `equ:tv`, in days.
pub fn free_obliquity_period_days(
    alpha_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Result<f64, AnalyticError> {
    period_days(free_obliquity_frequency(
        alpha_rad_per_year,
        node_rate_rad_per_year,
        inclination_rad,
    )?)
}

/// Free obliquity period from the equilibrium obliquity ε0, T_v = −2π ε0/(Ω̇ sin I), Eq. `equ:tv2`,
/// in days (equal to `equ:tv` when ε0 is the small-angle Cassini state 1).
pub fn free_obliquity_period_from_obliquity_days(
    equilibrium_obliquity_rad: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Result<f64, AnalyticError> {
    let eps0 = require_finite("equilibrium_obliquity_rad", equilibrium_obliquity_rad)?;
    let node = require_non_zero("node_rate_rad_per_year", node_rate_rad_per_year)?;
    let inc = require_non_zero("inclination_rad", inclination_rad)?;
    Ok(-2.0 * PI * eps0 / (node * inc.sin()) * DAYS_PER_JULIAN_YEAR)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn omega_u_forms_agree() {
        // (B − A)/C = 4 C22/(C/MR²) by equ:gama2, so both forms of equ:omegu coincide.
        let (n, c22, c) = (3304.0, 0.01175, 0.47);
        let a = free_longitudinal_frequency(n, 4.0 * c22 / c).unwrap();
        let b = free_longitudinal_frequency_from_c22(n, c22, c).unwrap();
        assert!((a - b).abs() < 1e-12 * a);
        // (B − A)/C = 1/3 puts ω_u exactly on n.
        assert!((free_longitudinal_frequency(n, 1.0 / 3.0).unwrap() - n).abs() < 1e-12 * n);
    }

    #[test]
    fn optical_libration_is_the_difference() {
        // γ − ψ = 2e for every ω_u (the optical libration of the section).
        let (e, n) = (0.0101621, 3304.0);
        for &x in &[0.05, 0.1, 0.2, 0.296, 0.32, 0.4, 0.9] {
            let wu = free_longitudinal_frequency(n, x).unwrap();
            let g = physical_libration_amplitude(e, n, wu).unwrap();
            let p = tidal_libration_amplitude(e, n, wu).unwrap();
            assert!((g - p - 2.0 * e).abs() < 1e-13, "x={x}");
        }
    }

    #[test]
    fn libration_limits() {
        let (e, n) = (7.3e-3, 3304.0);
        // Rigid limit ω_u → ∞: the body keeps facing the planet, γ → 2e and ψ → 0.
        let g = physical_libration_amplitude(e, n, 1e9 * n).unwrap();
        assert!((g - 2.0 * e).abs() < 1e-15);
        // No restoring torque ω_u → 0: uniform rotation, γ → 0 and ψ → −2e.
        let p = tidal_libration_amplitude(e, n, 1e-9 * n).unwrap();
        assert!((p + 2.0 * e).abs() < 1e-15);
        // Resonance is rejected.
        assert!(matches!(
            physical_libration_amplitude(e, n, n),
            Err(AnalyticError::Resonance { .. })
        ));
    }

    #[test]
    fn sensitivity_matches_a_central_difference() {
        let (e, n) = (0.0101621, 3304.0143);
        let t = period_days(free_longitudinal_frequency(n, 0.296).unwrap()).unwrap();
        let gamma_at =
            |tu: f64| physical_libration_amplitude(e, n, frequency_rad_per_year(tu).unwrap()).unwrap();
        let h = 1e-6 * t;
        let fd = (gamma_at(t + h) - gamma_at(t - h)) / (2.0 * h);
        let analytic = physical_libration_sensitivity_to_free_period(e, n, t).unwrap();
        // Central difference error O(h²γ''') ≈ 1e-12 relative here.
        assert!(((fd - analytic) / analytic).abs() < 1e-7, "{fd} vs {analytic}");
    }

    #[test]
    fn moment_sensitivity_matches_a_central_difference() {
        let (e, n) = (0.0101621, 3304.0143);
        let gamma_at =
            |x: f64| physical_libration_amplitude(e, n, free_longitudinal_frequency(n, x).unwrap()).unwrap();
        for &x in &[0.1, 0.296, 0.33] {
            let h = 1e-7;
            let fd = (gamma_at(x + h) - gamma_at(x - h)) / (2.0 * h);
            let analytic = physical_libration_sensitivity_to_b_minus_a_over_c(e, x).unwrap();
            assert!(
                ((fd - analytic) / analytic).abs() < 1e-6,
                "x={x}: {fd} vs {analytic}"
            );
        }
    }

    #[test]
    fn tv_forms_agree_at_the_small_angle_state1() {
        // With ε0 = −Ω̇ sin I/(α + Ω̇ cos I) (state 1, small-angle form) equ:tv2 reduces to equ:tv.
        let (alpha, node, inc): (f64, f64, f64) = (1161.7, -13.04, 2.87e-3);
        let eps0 = -node * inc.sin() / (alpha + node * inc.cos());
        let t1 = free_obliquity_period_days(alpha, node, inc).unwrap();
        let t2 = free_obliquity_period_from_obliquity_days(eps0, node, inc).unwrap();
        assert!(((t1 - t2) / t1).abs() < 1e-14);
    }

    #[test]
    fn bessel_j1_values_and_derivative_at_zero() {
        // J1(x) = x/2 − x³/16 + …; a reference value J1(1) = 0.44005058574493355; first zero 3.8317059702075125.
        assert!((bessel_j1(1e-4).unwrap() - (0.5e-4 - 1e-12 / 16.0)).abs() < 1e-20);
        assert!((bessel_j1(1.0).unwrap() - 0.440_050_585_744_933_55).abs() < 1e-15);
        assert!(bessel_j1(3.831_705_970_207_512_5).unwrap().abs() < 1e-14);
        assert!(bessel_j1(5.0).is_err());
    }

    #[test]
    fn harmonic_balance_tends_to_the_linear_formula_and_caps_the_amplitude() {
        let (n, wu) = (3290.0, 3200.0);
        // Small e: the relative difference from equ:libfor is O(Ψ²) (J1(2Ψ)/Ψ = 1 − Ψ²/2 + …).
        let mut previous = f64::NAN;
        for e in [1e-4, 5e-5, 2.5e-5] {
            let linear = physical_libration_amplitude(e, n, wu).unwrap();
            let nonlinear = physical_libration_amplitude_harmonic_balance(e, n, wu).unwrap();
            let r = (nonlinear / linear - 1.0).abs();
            if previous.is_finite() {
                assert!(
                    (previous / r - 4.0).abs() < 0.05,
                    "e = {e}: ratio {}",
                    previous / r
                );
            }
            previous = r;
        }
        // Large response: |G| is smaller than the linear one and satisfies the balance.
        let e = 0.0104;
        let g = physical_libration_amplitude_harmonic_balance(e, n, wu).unwrap();
        let linear = physical_libration_amplitude(e, n, wu).unwrap();
        assert!(g < 0.0 && g.abs() < linear.abs());
        let residual = n * n * g - wu * wu * bessel_j1(2.0 * (g - 2.0 * e)).unwrap();
        assert!(residual.abs() < 1e-9 * n * n * g.abs());
        assert!(physical_libration_amplitude_harmonic_balance(e, wu, n).is_err());
    }

    #[test]
    fn period_round_trip() {
        let w = 1809.7;
        assert!((frequency_rad_per_year(period_days(w).unwrap()).unwrap() - w).abs() < 1e-12 * w);
    }
}
