//! Approximation of the mean Laplace plane of Janus and Epimetheus (appendix "Approximation of the
//! mean Laplace Plane", `tab:lapla`):
//!
//! - the Laplace coefficient b_{3/2}^{(1)}(x) of `equ:laplacoeff`, by the trapezoidal rule on the
//!   full period (exponentially convergent for this smooth periodic integrand) and, independently,
//!   by its hypergeometric series 3x ₂F₁(3/2, 5/2; 2; x²);
//! - the nodal precession rates due to Saturn's oblateness (`equ:omegsat`), to an outer satellite
//!   (`equ:omegi`) and to the Sun (`equ:omegsun`), whose sum is the node rate `equ:ascjanus`;
//! - the upper bound on the inclination i0 of the Laplace plane on Saturn's equator (`equ:izero`).
//!
//! Units: the rates are in the unit of the mean motion passed in (rad/y at the crate's edges).
//! `equ:omegi` and `equ:omegsun` are printed without the mean motion n; the classical secular
//! rate (e.g. Murray & Dermott's B_jj term) carries the factor n, and so do
//! [`perturber_node_rate`] and [`laplace_plane_budget`]. The paper's printed ω column follows
//! another convention, reproduced by [`omega_as_printed_convention`] and
//! [`laplace_plane_budget_as_printed`] (see their docs).

use super::{require_finite, require_non_negative, require_positive, AnalyticError};
use crate::numerics::sums::NeumaierSum;
use crate::params::LaplaceInputs;
use std::f64::consts::PI;

/// Checks 0 ≤ x < 1, the domain of the interior Laplace coefficient.
fn require_ratio_below_one(x: f64) -> Result<f64, AnalyticError> {
    if x.is_finite() && (0.0..1.0).contains(&x) {
        Ok(x)
    } else {
        Err(AnalyticError::InvalidArgument {
            parameter: "semi_major_axis_ratio",
            value: x,
            reason: "the Laplace coefficient needs 0 ≤ a/a' < 1",
        })
    }
}

/// The `nodes`-point trapezoidal sum of `equ:laplacoeff` (compensated, Neumaier) and the same sum
/// of absolute values (the scale of its rounding error).
fn trapezoid_sum_and_scale(x: f64, nodes: usize) -> (f64, f64) {
    let one_plus_x2 = 1.0 + x * x;
    let (mut sum, mut abs_sum) = (NeumaierSum::default(), 0.0_f64);
    for k in 0..nodes {
        let c = (2.0 * PI * k as f64 / nodes as f64).cos();
        let term = c / (one_plus_x2 - 2.0 * x * c).powf(1.5);
        sum.add(term);
        abs_sum += term.abs();
    }
    (2.0 * sum.total() / nodes as f64, 2.0 * abs_sum / nodes as f64)
}

/// b_{3/2}^{(1)}(x) by the `nodes`-point trapezoidal rule on the full period of `equ:laplacoeff`:
/// (2/π)∫_0^π cos θ (1 − 2x cos θ + x²)^{−3/2} dθ = (2/N) Σ_k cos θ_k (1 − 2x cos θ_k + x²)^{−3/2},
/// θ_k = 2πk/N. The integrand is analytic and 2π-periodic, so the error falls like x^N.
pub fn laplace_coefficient_b32_1_trapezoid(
    semi_major_axis_ratio: f64,
    nodes: usize,
) -> Result<f64, AnalyticError> {
    let x = require_ratio_below_one(semi_major_axis_ratio)?;
    if nodes < 1 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "nodes",
            value: 0.0,
            reason: "need at least one node",
        });
    }
    Ok(trapezoid_sum_and_scale(x, nodes).0)
}

/// Largest number of trapezoid nodes tried by [`laplace_coefficient_b32_1`].
const MAX_TRAPEZOID_NODES: usize = 1 << 22;

/// b_{3/2}^{(1)}(x), Eq. `equ:laplacoeff`, to full double precision: the trapezoidal rule with the
/// number of nodes doubled from 8 until two successive values agree to the rounding level of the
/// sum (8 ulps of the mean |integrand|: each term carries a few ulps of evaluation error, and
/// cancellation makes b small compared with that scale as x → 0).
pub fn laplace_coefficient_b32_1(semi_major_axis_ratio: f64) -> Result<f64, AnalyticError> {
    let x = require_ratio_below_one(semi_major_axis_ratio)?;
    let mut nodes = 8;
    let (mut previous, _) = trapezoid_sum_and_scale(x, nodes);
    while nodes < MAX_TRAPEZOID_NODES {
        nodes *= 2;
        let (value, scale) = trapezoid_sum_and_scale(x, nodes);
        if (value - previous).abs() <= 8.0 * f64::EPSILON * scale {
            return Ok(value);
        }
        previous = value;
    }
    Err(AnalyticError::Numerical {
        routine: "laplace_coefficient_b32_1",
        reason: format!("trapezoidal rule not converged with {MAX_TRAPEZOID_NODES} nodes at x = {x}"),
    })
}

/// b_{3/2}^{(1)}(x) = 3x ₂F₁(3/2, 5/2; 2; x²) by summing the hypergeometric series until its
/// terms fall below the rounding of the sum. An independent check of `equ:laplacoeff`.
pub fn laplace_coefficient_b32_1_series(semi_major_axis_ratio: f64) -> Result<f64, AnalyticError> {
    let x = require_ratio_below_one(semi_major_axis_ratio)?;
    let x2 = x * x;
    let (mut term, mut sum) = (1.0_f64, 1.0_f64);
    for k in 0..10_000_000_u64 {
        let kf = k as f64;
        term *= (1.5 + kf) * (2.5 + kf) / ((2.0 + kf) * (1.0 + kf)) * x2;
        sum += term;
        // The terms decrease geometrically once k ≫ 1; stop when they no longer change the sum,
        // allowing for the tail (bounded by term · x²/(1 − x²) for decreasing ratios).
        if kf > 2.0 && term * (1.0 + x2 / (1.0 - x2)) <= 0.25 * f64::EPSILON * sum {
            return Ok(3.0 * x * sum);
        }
    }
    Err(AnalyticError::Numerical {
        routine: "laplace_coefficient_b32_1_series",
        reason: format!("not converged at x = {x}"),
    })
}

/// Node rate due to Saturn's oblateness, ω_♄ = −(3/2) J2 n (R_♄/a)², Eq. `equ:omegsat`, in the unit
/// of `mean_motion` (R_♄ is the equatorial radius).
pub fn saturn_oblateness_node_rate(
    saturn_j2: f64,
    mean_motion_rad_per_year: f64,
    saturn_equatorial_radius_km: f64,
    semi_major_axis_km: f64,
) -> Result<f64, AnalyticError> {
    let j2 = require_finite("saturn_j2", saturn_j2)?;
    let n = require_positive("mean_motion_rad_per_year", mean_motion_rad_per_year)?;
    let r = require_positive("saturn_equatorial_radius_km", saturn_equatorial_radius_km)?;
    let a = require_positive("semi_major_axis_km", semi_major_axis_km)?;
    Ok(-1.5 * j2 * n * (r / a).powi(2))
}

/// Node rate due to an exterior perturber of mass ratio M_i/M_♄ on a circular coplanar orbit,
/// ω_i = −(1/4) n (M_i/M_♄) (a/a_i)² b_{3/2}^{(1)}(a/a_i), Eq. `equ:omegi` (and `equ:omegsun` for
/// the Sun, with Saturn's heliocentric semi-major axis) written with the factor n that makes it a
/// rate: the result is in the unit of `mean_motion`.
pub fn perturber_node_rate(
    mean_motion_rad_per_year: f64,
    perturber_gm_km3_s2: f64,
    saturn_gm_km3_s2: f64,
    semi_major_axis_km: f64,
    perturber_semi_major_axis_km: f64,
) -> Result<f64, AnalyticError> {
    let n = require_positive("mean_motion_rad_per_year", mean_motion_rad_per_year)?;
    Ok(0.25
        * n
        * omega_as_printed_convention(
            perturber_gm_km3_s2,
            saturn_gm_km3_s2,
            semi_major_axis_km,
            perturber_semi_major_axis_km,
        )?)
}

/// The quantity printed in the ω column of `tab:lapla` for a perturber:
/// −(M_i/M_♄)(a/a_i)² b_{3/2}^{(1)}(a/a_i), dimensionless, i.e. 4 ω_i/n with ω_i from
/// [`perturber_node_rate`].
///
/// Why it exists: `equ:omegi` taken literally has a factor 1/4 and no n, and the consistent rate
/// has both; neither reproduces the printed column. This form does, for all nine perturbers, to
/// the three printed digits, with a equal to the constant term of Janus' semi-major axis
/// in `tab:smajan`). It is offered only to regenerate that column and the printed bound
/// i0 < 4.63e-9 rad (see [`laplace_plane_budget_as_printed`]); physics should use
/// [`perturber_node_rate`].
pub fn omega_as_printed_convention(
    perturber_gm_km3_s2: f64,
    saturn_gm_km3_s2: f64,
    semi_major_axis_km: f64,
    perturber_semi_major_axis_km: f64,
) -> Result<f64, AnalyticError> {
    let gm_i = require_non_negative("perturber_gm_km3_s2", perturber_gm_km3_s2)?;
    let gm_s = require_positive("saturn_gm_km3_s2", saturn_gm_km3_s2)?;
    let a = require_positive("semi_major_axis_km", semi_major_axis_km)?;
    let a_i = require_positive("perturber_semi_major_axis_km", perturber_semi_major_axis_km)?;
    let x = a / a_i;
    Ok(-(gm_i / gm_s) * x * x * laplace_coefficient_b32_1(x)?)
}

/// Bound on the Laplace-plane inclination, Eq. `equ:izero`: i0 with
/// sin i0 = |Σ_k sin i_k ω_k / Σ_k ω_k| over the given (sin i_k, ω_k) terms (Saturn's own term has
/// sin i = 0 and enters only the denominator). Returns i0 in rad.
pub fn laplace_plane_inclination_bound(terms: &[(f64, f64)]) -> Result<f64, AnalyticError> {
    let mut numerator = 0.0;
    let mut denominator = 0.0;
    for &(sin_i, omega) in terms {
        require_finite("sin_inclination", sin_i)?;
        require_finite("node_rate", omega)?;
        numerator += sin_i * omega;
        denominator += omega;
    }
    if denominator == 0.0 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "node_rate",
            value: 0.0,
            reason: "the rates sum to zero",
        });
    }
    let sin_i0 = (numerator / denominator).abs();
    if sin_i0 > 1.0 {
        return Err(AnalyticError::Numerical {
            routine: "laplace_plane_inclination_bound",
            reason: format!("sin i0 = {sin_i0} > 1"),
        });
    }
    Ok(sin_i0.asin())
}

/// One row of the Laplace-plane budget (`tab:lapla`).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeRateTerm {
    /// Name of the perturber as in `data/parameters.toml` ("Mimas", …, "Sun").
    pub name: String,
    /// Its contribution ω_k to the node rate (unit: see the function that built the budget).
    pub node_rate: f64,
    /// sin i_k of the perturber on Saturn's equator (input).
    pub sin_inclination: f64,
}

/// The nodal precession budget of a satellite and the bound on its Laplace-plane inclination.
#[derive(Debug, Clone, PartialEq)]
pub struct LaplacePlaneBudget {
    /// Perturber rows, in the order of the inputs.
    pub perturbers: Vec<NodeRateTerm>,
    /// Saturn's oblateness term ω_♄ (`equ:omegsat`), rad/y.
    pub saturn_node_rate_rad_per_year: f64,
    /// Sum of all terms, the node rate of `equ:ascjanus` (meaningful only for the consistent
    /// budget).
    pub total_node_rate: f64,
    /// i0 from `equ:izero`, rad.
    pub inclination_bound_rad: f64,
}

fn budget_from_terms(
    perturbers: Vec<NodeRateTerm>,
    saturn_node_rate_rad_per_year: f64,
) -> Result<LaplacePlaneBudget, AnalyticError> {
    let mut terms: Vec<(f64, f64)> = perturbers
        .iter()
        .map(|t| (t.sin_inclination, t.node_rate))
        .collect();
    terms.push((0.0, saturn_node_rate_rad_per_year));
    let total_node_rate = terms.iter().map(|t| t.1).sum();
    let inclination_bound_rad = laplace_plane_inclination_bound(&terms)?;
    Ok(LaplacePlaneBudget {
        perturbers,
        saturn_node_rate_rad_per_year,
        total_node_rate,
        inclination_bound_rad,
    })
}

/// The budget of `tab:lapla` in one consistent unit (rad/y): ω_♄ from `equ:omegsat`, each
/// perturber's ω_i from [`perturber_node_rate`] (`equ:omegi`, `equ:omegsun` with the factor n), and
/// the bound `equ:izero`. `semi_major_axis_km` is the satellite's semi-major axis a and
/// `mean_motion_rad_per_year` its n.
pub fn laplace_plane_budget(
    inputs: &LaplaceInputs,
    mean_motion_rad_per_year: f64,
    semi_major_axis_km: f64,
    saturn_j2: f64,
    saturn_equatorial_radius_km: f64,
) -> Result<LaplacePlaneBudget, AnalyticError> {
    budget_with_perturber_rates(
        inputs,
        mean_motion_rad_per_year,
        semi_major_axis_km,
        saturn_j2,
        saturn_equatorial_radius_km,
        |gm, a_i| {
            perturber_node_rate(
                mean_motion_rad_per_year,
                gm,
                inputs.saturn_gm_km3_s2,
                semi_major_axis_km,
                a_i,
            )
        },
    )
}

/// Saturn's row from `equ:omegsat` (rad/y), one row per perturber of `inputs` with the rate
/// `rate(GM_i, a_i)`, and the bound `equ:izero` of their sum.
fn budget_with_perturber_rates(
    inputs: &LaplaceInputs,
    mean_motion_rad_per_year: f64,
    semi_major_axis_km: f64,
    saturn_j2: f64,
    saturn_equatorial_radius_km: f64,
    rate: impl Fn(f64, f64) -> Result<f64, AnalyticError>,
) -> Result<LaplacePlaneBudget, AnalyticError> {
    let saturn = saturn_oblateness_node_rate(
        saturn_j2,
        mean_motion_rad_per_year,
        saturn_equatorial_radius_km,
        semi_major_axis_km,
    )?;
    let perturbers = perturber_terms(inputs, rate)?;
    budget_from_terms(perturbers, saturn)
}

/// One [`NodeRateTerm`] per perturber of `inputs`, its rate given by `rate(GM_i, a_i)`.
fn perturber_terms(
    inputs: &LaplaceInputs,
    rate: impl Fn(f64, f64) -> Result<f64, AnalyticError>,
) -> Result<Vec<NodeRateTerm>, AnalyticError> {
    inputs
        .perturber
        .iter()
        .map(|p| {
            Ok(NodeRateTerm {
                name: p.name.clone(),
                node_rate: rate(p.gm_km3_s2, p.semi_major_axis_km)?,
                sin_inclination: p.sin_inclination,
            })
        })
        .collect()
}

/// The budget as printed in `tab:lapla`: perturber rows from [`omega_as_printed_convention`]
/// (dimensionless, 4ω_i/n) next to Saturn's row from `equ:omegsat` in rad/y, and the bound
/// `equ:izero` computed from that mixture, which is how the printed i0 < 4.63e-9 rad comes out.
/// The mixed units make `total_node_rate` and the bound physically meaningless: this exists only
/// to regenerate the printed numbers (the consistent bound is [`laplace_plane_budget`]'s).
pub fn laplace_plane_budget_as_printed(
    inputs: &LaplaceInputs,
    mean_motion_rad_per_year: f64,
    semi_major_axis_km: f64,
    saturn_j2: f64,
    saturn_equatorial_radius_km: f64,
) -> Result<LaplacePlaneBudget, AnalyticError> {
    budget_with_perturber_rates(
        inputs,
        mean_motion_rad_per_year,
        semi_major_axis_km,
        saturn_j2,
        saturn_equatorial_radius_km,
        |gm, a_i| omega_as_printed_convention(gm, inputs.saturn_gm_km3_s2, semi_major_axis_km, a_i),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Parameters;

    #[test]
    fn trapezoid_agrees_with_hypergeometric_series_to_1e_12() {
        for &x in &[1e-4, 0.1, 0.3, 0.5, 0.6433, 0.8195, 0.9, 0.95] {
            let quad = laplace_coefficient_b32_1(x).unwrap();
            let series = laplace_coefficient_b32_1_series(x).unwrap();
            assert!(
                (quad - series).abs() <= 1e-12 * series.abs(),
                "x={x}: {quad} vs {series}"
            );
        }
        // At x = 0 the coefficient vanishes; the quadrature leaves only the rounding of Σ cos θ_k.
        assert_eq!(laplace_coefficient_b32_1_series(0.0).unwrap(), 0.0);
        assert!(laplace_coefficient_b32_1(0.0).unwrap().abs() < 4.0 * f64::EPSILON);
    }

    #[test]
    fn small_argument_limit() {
        // b_{3/2}^{(1)}(x) = 3x (1 + (15/8) x² + O(x⁴)).
        let x = 1e-3;
        let b = laplace_coefficient_b32_1(x).unwrap();
        assert!((b / (3.0 * x) - (1.0 + 15.0 / 8.0 * x * x)).abs() < 1e-11);
    }

    #[test]
    fn trapezoid_converges_exponentially() {
        // Error of the N-node rule ∝ x^N (nearest singularity of the integrand at |e^{iθ}| = 1/x):
        // each extra node divides it by 1/x. Check the decay rate between N = 16 and N = 32.
        let x = 0.5;
        let exact = laplace_coefficient_b32_1_series(x).unwrap();
        let e16 = (laplace_coefficient_b32_1_trapezoid(x, 16).unwrap() - exact).abs();
        let e32 = (laplace_coefficient_b32_1_trapezoid(x, 32).unwrap() - exact).abs();
        let rate_per_node = (e16 / e32).ln() / 16.0;
        assert!(
            (rate_per_node - (1.0 / x).ln()).abs() < 0.1 * (1.0 / x).ln(),
            "rate {rate_per_node}"
        );
        // Algebraic rules would gain a fixed factor per doubling; here the doubling gains ~2^16.
        assert!(e16 / e32 > 1e4);
    }

    #[test]
    fn out_of_domain_ratio_is_rejected() {
        assert!(matches!(
            laplace_coefficient_b32_1(1.0),
            Err(AnalyticError::InvalidArgument {
                parameter: "semi_major_axis_ratio",
                ..
            })
        ));
        assert!(laplace_coefficient_b32_1_series(-0.1).is_err());
    }

    #[test]
    fn exterior_perturber_rate_tends_to_the_quadrupole_limit() {
        // For a ≪ a_i, b ≈ 3x, so ω_i → −(3/4) n (M_i/M) (a/a_i)³: the classical distant-perturber
        // precession rate.
        let (n, gm_i, gm_s, a, a_i) = (3304.0, 1.0e3, 3.79e7, 1.5e5, 1.5e9);
        let w = perturber_node_rate(n, gm_i, gm_s, a, a_i).unwrap();
        let limit = -0.75 * n * gm_i / gm_s * (a / a_i).powi(3);
        assert!(((w - limit) / limit).abs() < 2.0 * (a / a_i).powi(2));
    }

    #[test]
    fn bound_is_a_weighted_mean_of_the_inclinations() {
        // With all rates of one sign, sin i0 is a weighted mean of the sin i_k, so it lies within
        // their range (Saturn's zero included).
        let p = Parameters::paper_default().unwrap();
        let b = laplace_plane_budget(
            &p.laplace,
            3304.0,
            151_460.0,
            p.saturn.j2,
            p.saturn.radius_equatorial_km,
        )
        .unwrap();
        assert!(b.perturbers.iter().all(|t| t.node_rate < 0.0) && b.saturn_node_rate_rad_per_year < 0.0);
        let max_sin = p
            .laplace
            .perturber
            .iter()
            .map(|q| q.sin_inclination)
            .fold(0.0, f64::max);
        assert!(b.inclination_bound_rad > 0.0 && b.inclination_bound_rad.sin() < max_sin);
        // Saturn dominates the node rate by orders of magnitude, so the plane is near the equator.
        let others: f64 = b.perturbers.iter().map(|t| t.node_rate).sum();
        assert!(others.abs() < 1e-3 * b.saturn_node_rate_rad_per_year.abs());
    }
}
