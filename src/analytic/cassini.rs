//! Cassini states of a synchronous satellite whose orbit has a constant inclination I on the
//! reference (Laplace) plane and whose node precesses uniformly at Ω̇ (appendix "The Cassini
//! states"):
//!
//! - the precession constant α of `equ:alfa`, and its synchronous form `equ:alfa2`;
//! - the critical ratio |α/Ω̇| = (sin^{2/3} I + cos^{2/3} I)^{3/2} below which only two states exist;
//! - the equilibria as roots of `equ:csavant`, (α/(2Ω̇)) sin 2ε + sin(I + ε) = 0, found by bracketing
//!   and bisection to full double precision, and labelled 1–4 as in the paper;
//! - the small-angle forms of the four states printed after `fig:cs`;
//! - the Cassini-state-1 obliquity of Henrard & Schwanen 2004, `equ:oblikhs`;
//! - the curve of `equ:csavant` on a grid, the data of `fig:cs`.
//!
//! Sign convention (the paper's): ε is the angle from the orbit normal n to the spin axis s,
//! counted so that the angle from the reference normal k to s is I + ε. For a retrograde node
//! (Ω̇ < 0, α > 0, so α/Ω̇ < 0) state 1 is near 0, state 4 near π/2, state 3 near π and state 2
//! near −π/2; states 1 and 4 merge and vanish when |α/Ω̇| falls below the critical ratio.

use super::{bisect_to_full_precision, require_finite, require_positive, AnalyticError};
use std::f64::consts::PI;

/// Precession constant α = (3/2) ((C − A)/C) n²/ω, Eq. `equ:alfa`, in the unit of `mean_motion`
/// (rad/y in, rad/y out). `spin_rate` is the rotation rate ω of the body in the same unit.
pub fn precession_constant(
    mean_motion_rad_per_year: f64,
    spin_rate_rad_per_year: f64,
    c_minus_a_over_c: f64,
) -> Result<f64, AnalyticError> {
    let n = require_positive("mean_motion_rad_per_year", mean_motion_rad_per_year)?;
    let omega = require_positive("spin_rate_rad_per_year", spin_rate_rad_per_year)?;
    let k = require_positive("c_minus_a_over_c", c_minus_a_over_c)?;
    Ok(1.5 * k * n * n / omega)
}

/// Precession constant of a synchronous rotator (ω = n), α = (3/2) n (C − A)/C, Eq. `equ:alfa2`,
/// in rad/y for `mean_motion_rad_per_year` in rad/y.
pub fn precession_constant_synchronous(
    mean_motion_rad_per_year: f64,
    c_minus_a_over_c: f64,
) -> Result<f64, AnalyticError> {
    precession_constant(
        mean_motion_rad_per_year,
        mean_motion_rad_per_year,
        c_minus_a_over_c,
    )
}

/// (C − A)/C = (J2 + 2 C22)/(C/MR²), the second form of `equ:alfa` (J2, C22 normalised by the
/// same M R² as C).
pub fn c_minus_a_over_c_from_gravity(j2: f64, c22: f64, c_over_mr2: f64) -> Result<f64, AnalyticError> {
    let j2 = require_finite("j2", j2)?;
    let c22 = require_finite("c22", c22)?;
    let c = require_positive("c_over_mr2", c_over_mr2)?;
    Ok((j2 + 2.0 * c22) / c)
}

/// The ratio α/Ω̇ that governs `equ:csavant` (dimensionless; negative for a retrograde node).
pub fn precession_ratio(alpha_rad_per_year: f64, node_rate_rad_per_year: f64) -> Result<f64, AnalyticError> {
    let alpha = require_finite("alpha_rad_per_year", alpha_rad_per_year)?;
    let node_rate = super::require_non_zero("node_rate_rad_per_year", node_rate_rad_per_year)?;
    Ok(alpha / node_rate)
}

/// Critical magnitude of α/Ω̇, (sin^{2/3} I + cos^{2/3} I)^{3/2} (appendix "The Cassini states",
/// after `fig:cs`): four Cassini states exist when |α/Ω̇| exceeds it, two when it is below.
/// Returned positive; the paper prints it with the sign of α/Ω̇ (negative for Janus and
/// Epimetheus). Valid for 0 ≤ I ≤ π/2.
pub fn critical_precession_ratio(inclination_rad: f64) -> Result<f64, AnalyticError> {
    let inc = require_finite("inclination_rad", inclination_rad)?;
    if !(0.0..=PI / 2.0).contains(&inc) {
        return Err(AnalyticError::InvalidArgument {
            parameter: "inclination_rad",
            value: inc,
            reason: "must lie in [0, π/2]",
        });
    }
    Ok((inc.sin().powf(2.0 / 3.0) + inc.cos().powf(2.0 / 3.0)).powf(1.5))
}

/// Left-hand side of `equ:csavant`, (r/2) sin 2ε + sin(I + ε), with r = α/Ω̇.
pub fn cassini_equation(obliquity_rad: f64, precession_ratio: f64, inclination_rad: f64) -> f64 {
    0.5 * precession_ratio * (2.0 * obliquity_rad).sin() + (inclination_rad + obliquity_rad).sin()
}

/// Derivative of [`cassini_equation`] with respect to ε: r cos 2ε + cos(I + ε).
pub fn cassini_equation_derivative(obliquity_rad: f64, precession_ratio: f64, inclination_rad: f64) -> f64 {
    precession_ratio * (2.0 * obliquity_rad).cos() + (inclination_rad + obliquity_rad).cos()
}

/// The Cassini states (obliquities ε in rad, in [−π, π)) for one ratio α/Ω̇ and inclination I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CassiniStates {
    /// State 1, near 0 (absent below the critical ratio).
    pub state1_rad: Option<f64>,
    /// State 2, near −π/2 (always present).
    pub state2_rad: f64,
    /// State 3, near π (always present).
    pub state3_rad: f64,
    /// State 4, near π/2 (absent below the critical ratio).
    pub state4_rad: Option<f64>,
}

impl CassiniStates {
    /// Number of equilibria (2 or 4).
    pub fn count(&self) -> usize {
        2 + usize::from(self.state1_rad.is_some()) + usize::from(self.state4_rad.is_some())
    }

    /// The states present, as (label, ε) pairs in label order.
    pub fn labelled(&self) -> Vec<(u8, f64)> {
        let mut out = Vec::with_capacity(4);
        if let Some(e) = self.state1_rad {
            out.push((1, e));
        }
        out.push((2, self.state2_rad));
        out.push((3, self.state3_rad));
        if let Some(e) = self.state4_rad {
            out.push((4, e));
        }
        out
    }
}

/// Number of samples of the derivative used to bracket the extrema of `equ:csavant`'s left side.
const EXTREMUM_SCAN_SAMPLES: usize = 4096;

/// Maps an angle into [−π, π).
fn wrap_minus_pi_to_pi(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(2.0 * PI) - PI;
    if a >= PI {
        a - 2.0 * PI
    } else {
        a
    }
}

/// All roots of `equ:csavant` on one period, in [−π, π), in increasing order.
///
/// Method: the extrema of the left side are bracketed on a uniform scan of its derivative and
/// refined by bisection; between two consecutive extrema the function is monotone, so it has a
/// root exactly when it changes sign there, which bisection then locates to adjacent doubles.
/// This resolves the two close roots just above the critical ratio, which a plain scan of the
/// function would miss.
pub fn cassini_equation_roots(
    precession_ratio: f64,
    inclination_rad: f64,
) -> Result<Vec<f64>, AnalyticError> {
    let r = require_finite("precession_ratio", precession_ratio)?;
    let inc = require_finite("inclination_rad", inclination_rad)?;
    let f = |e: f64| cassini_equation(e, r, inc);
    let df = |e: f64| cassini_equation_derivative(e, r, inc);
    let start = -PI;
    let step = 2.0 * PI / EXTREMUM_SCAN_SAMPLES as f64;
    let mut extrema = Vec::new();
    let mut x0 = start;
    let mut d0 = df(x0);
    for k in 1..=EXTREMUM_SCAN_SAMPLES {
        let x1 = start + k as f64 * step;
        let d1 = df(x1);
        if d0 == 0.0 {
            extrema.push(x0);
        } else if d0.signum() != d1.signum() && d1 != 0.0 {
            extrema.push(bisect_to_full_precision(
                df,
                x0,
                x1,
                "cassini_equation_roots (extrema)",
            )?);
        }
        x0 = x1;
        d0 = d1;
    }
    if extrema.len() < 2 {
        return Err(AnalyticError::Numerical {
            routine: "cassini_equation_roots",
            reason: format!(
                "found {} extrema of equ:csavant on one period, expected at least 2",
                extrema.len()
            ),
        });
    }
    let mut roots = Vec::new();
    let m = extrema.len();
    for i in 0..m {
        let lo = extrema[i];
        let hi = if i + 1 < m {
            extrema[i + 1]
        } else {
            extrema[0] + 2.0 * PI
        };
        let (f_lo, f_hi) = (f(lo), f(hi));
        if f_lo == 0.0 {
            roots.push(wrap_minus_pi_to_pi(lo));
        } else if f_hi != 0.0 && f_lo.signum() != f_hi.signum() {
            let root = bisect_to_full_precision(f, lo, hi, "cassini_equation_roots (roots)")?;
            roots.push(wrap_minus_pi_to_pi(root));
        }
    }
    roots.sort_by(|a, b| a.total_cmp(b));
    Ok(roots)
}

/// Cyclic distance between two angles, in [0, π].
fn angular_distance(a: f64, b: f64) -> f64 {
    wrap_minus_pi_to_pi(a - b).abs()
}

/// The Cassini states for a ratio r = α/Ω̇ < 0 (retrograde node, the case of the paper) and an
/// inclination I, as roots of `equ:csavant` labelled with the paper's convention.
///
/// Labelling: state 3 is the root nearest π (it never merges); going round the circle in the
/// direction of increasing ε from it, the next roots are states 2, 1 and 4 when four exist, state
/// 2 alone when two exist (states 1 and 4 are the pair that annihilates at the critical ratio).
pub fn cassini_states(precession_ratio: f64, inclination_rad: f64) -> Result<CassiniStates, AnalyticError> {
    if !(precession_ratio.is_finite() && precession_ratio < 0.0) {
        return Err(AnalyticError::InvalidArgument {
            parameter: "precession_ratio",
            value: precession_ratio,
            reason: "the labelling follows the paper's case α/Ω̇ < 0 (retrograde node precession)",
        });
    }
    let inc = require_finite("inclination_rad", inclination_rad)?;
    if !(0.0..PI / 2.0).contains(&inc) {
        return Err(AnalyticError::InvalidArgument {
            parameter: "inclination_rad",
            value: inc,
            reason: "must lie in [0, π/2)",
        });
    }
    let roots = cassini_equation_roots(precession_ratio, inc)?;
    if roots.len() != 2 && roots.len() != 4 {
        return Err(AnalyticError::Numerical {
            routine: "cassini_states",
            reason: format!("equ:csavant has {} roots, expected 2 or 4", roots.len()),
        });
    }
    let i3 = (0..roots.len())
        .min_by(|&a, &b| angular_distance(roots[a], PI).total_cmp(&angular_distance(roots[b], PI)))
        .ok_or_else(|| AnalyticError::Numerical {
            routine: "cassini_states",
            reason: "no root".into(),
        })?;
    let next = |k: usize| roots[(i3 + k) % roots.len()];
    Ok(if roots.len() == 4 {
        CassiniStates {
            state1_rad: Some(next(2)),
            state2_rad: next(1),
            state3_rad: next(0),
            state4_rad: Some(next(3)),
        }
    } else {
        CassiniStates {
            state1_rad: None,
            state2_rad: next(1),
            state3_rad: next(0),
            state4_rad: None,
        }
    })
}

/// Small-angle approximations of the four states for |α/Ω̇| ≫ 1 (appendix, after `fig:cs`), in
/// the order [state 1, state 2, state 3, state 4], in rad:
/// ε1 ≈ −sin I/(r + cos I), ε2 ≈ −π/2 + cos I/(sin I − r), ε3 ≈ π + sin I/(r − cos I),
/// ε4 ≈ π/2 + cos I/(sin I + r), with r = α/Ω̇.
pub fn cassini_states_small_angle(
    precession_ratio: f64,
    inclination_rad: f64,
) -> Result<[f64; 4], AnalyticError> {
    let r = require_finite("precession_ratio", precession_ratio)?;
    let inc = require_finite("inclination_rad", inclination_rad)?;
    let (s, c) = inc.sin_cos();
    Ok([
        -s / (r + c),
        -PI / 2.0 + c / (s - r),
        PI + s / (r - c),
        PI / 2.0 + c / (s + r),
    ])
}

/// Cassini-state-1 obliquity of Henrard & Schwanen (2004), Eq. `equ:oblikhs`:
/// ε = −I / (1 + (3/2)(n/Ω̇)(J2 + 2 C22)/(C/MR²)), in rad (small-I form of `equ:Khs`).
pub fn cassini_state1_hs2004(
    mean_motion_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    j2: f64,
    c22: f64,
    c_over_mr2: f64,
) -> Result<f64, AnalyticError> {
    let n = require_positive("mean_motion_rad_per_year", mean_motion_rad_per_year)?;
    let node_rate = super::require_non_zero("node_rate_rad_per_year", node_rate_rad_per_year)?;
    let inc = require_finite("inclination_rad", inclination_rad)?;
    let k = c_minus_a_over_c_from_gravity(j2, c22, c_over_mr2)?;
    Ok(-inc / (1.0 + 1.5 * (n / node_rate) * k))
}

/// Exact Cassini-state-1 obliquity (root of `equ:csavant`) from the physical inputs of a
/// synchronous satellite: α from `equ:alfa2`, then the labelled root. Errors when state 1 does not
/// exist (|α/Ω̇| below the critical ratio) or Ω̇ ≥ 0.
pub fn cassini_state1_obliquity(
    mean_motion_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    c_minus_a_over_c: f64,
) -> Result<f64, AnalyticError> {
    let alpha = precession_constant_synchronous(mean_motion_rad_per_year, c_minus_a_over_c)?;
    let ratio = precession_ratio(alpha, node_rate_rad_per_year)?;
    cassini_states(ratio, inclination_rad)?
        .state1_rad
        .ok_or(AnalyticError::InvalidArgument {
            parameter: "c_minus_a_over_c",
            value: c_minus_a_over_c,
            reason: "|α/Ω̇| is below the critical ratio: Cassini state 1 does not exist",
        })
}

/// One panel of `fig:cs`: the left side of `equ:csavant` sampled on a grid, with its roots.
#[derive(Debug, Clone, PartialEq)]
pub struct CassiniCurve {
    /// The ratio α/Ω̇ of the panel.
    pub precession_ratio: f64,
    /// The orbital inclination I (rad).
    pub inclination_rad: f64,
    /// Grid of obliquities ε (rad), increasing, over one period starting at the window start.
    pub obliquity_rad: Vec<f64>,
    /// (α/(2Ω̇)) sin 2ε + sin(I + ε) on the grid.
    pub value: Vec<f64>,
    /// The labelled states, each mapped into the window of the grid, as (label, ε).
    pub states: Vec<(u8, f64)>,
}

/// Samples `equ:csavant` on `samples` points of [start, start + 2π] and attaches its labelled
/// roots, each mapped into that window (data of one panel of `fig:cs`).
pub fn cassini_curve(
    precession_ratio: f64,
    inclination_rad: f64,
    window_start_rad: f64,
    samples: usize,
) -> Result<CassiniCurve, AnalyticError> {
    if samples < 2 {
        return Err(AnalyticError::InvalidArgument {
            parameter: "samples",
            value: samples as f64,
            reason: "need at least 2 grid points",
        });
    }
    let states = cassini_states(precession_ratio, inclination_rad)?;
    let lo = require_finite("window_start_rad", window_start_rad)?;
    let hi = lo + 2.0 * PI;
    let obliquity_rad: Vec<f64> = (0..samples)
        .map(|k| lo + (hi - lo) * k as f64 / (samples - 1) as f64)
        .collect();
    let value = obliquity_rad
        .iter()
        .map(|&e| cassini_equation(e, precession_ratio, inclination_rad))
        .collect();
    let mut labelled: Vec<(u8, f64)> = states
        .labelled()
        .into_iter()
        .map(|(label, e)| (label, lo + (e - lo).rem_euclid(2.0 * PI)))
        .collect();
    labelled.sort_by(|a, b| a.1.total_cmp(&b.1));
    Ok(CassiniCurve {
        precession_ratio,
        inclination_rad,
        obliquity_rad,
        value,
        states: labelled,
    })
}

/// Start of the ε window of [`figure_cassini_states`]: −π/8 lies between states 2 and 1 for both
/// panels, so the states read 1, 4, 3, 2 from left to right as in the caption of `fig:cs`.
pub const FIGURE_WINDOW_START_RAD: f64 = -PI / 8.0;

/// The two panels of `fig:cs`: α/Ω̇ = −100 and −1.3 with I = 0.01 rad (the figure's own inputs).
pub fn figure_cassini_states(samples: usize) -> Result<[CassiniCurve; 2], AnalyticError> {
    Ok([
        cassini_curve(-100.0, 0.01, FIGURE_WINDOW_START_RAD, samples)?,
        cassini_curve(-1.3, 0.01, FIGURE_WINDOW_START_RAD, samples)?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inclinations and ratios spanning the satellites' regime and the near-critical one.
    const INCLINATIONS: [f64; 4] = [1e-4, 2.87e-3, 0.01, 0.3];

    #[test]
    fn roots_satisfy_the_cassini_equation_to_1e_14() {
        for &inc in &INCLINATIONS {
            for &r in &[-1.0e4, -118.3, -89.1, -10.0, -2.0, -1.3, -0.5, -0.01] {
                let states = cassini_states(r, inc).unwrap();
                for (label, e) in states.labelled() {
                    let residual = cassini_equation(e, r, inc);
                    // The equation is checked normalised by its scale 1 + |r|: at the best double ε
                    // the residual is |f'| ulp(ε) ≈ |r| · 4e-16, so an absolute 1e-14 is out of reach
                    // for |r| ≫ 10, while the normalised residual stays at a few ulp.
                    assert!(
                        residual.abs() / (1.0 + r.abs()) < 1e-14,
                        "r={r} I={inc} state {label}: {residual:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn states_lie_near_their_multiples_of_half_pi_for_large_ratio() {
        let s = cassini_states(-100.0, 0.01).unwrap();
        assert_eq!(s.count(), 4);
        assert!(s.state1_rad.unwrap().abs() < 0.02);
        assert!((s.state2_rad + PI / 2.0).abs() < 0.02);
        assert!((s.state3_rad.abs() - PI).abs() < 0.02);
        assert!((s.state4_rad.unwrap() - PI / 2.0).abs() < 0.02);
        // Paper's sign convention for a retrograde node: state 1 has ε > 0 (s tilted away from k).
        assert!(s.state1_rad.unwrap() > 0.0);
    }

    #[test]
    fn critical_ratio_is_the_bifurcation() {
        for &inc in &INCLINATIONS {
            let crit = critical_precession_ratio(inc).unwrap();
            for &rel in &[1e-3, 1e-6] {
                let below = cassini_states(-crit * (1.0 - rel), inc).unwrap();
                let above = cassini_states(-crit * (1.0 + rel), inc).unwrap();
                assert_eq!(below.count(), 2, "I={inc} rel={rel}");
                assert_eq!(above.count(), 4, "I={inc} rel={rel}");
            }
            // Just above the bifurcation states 1 and 4 are close, separated by O(sqrt(distance)).
            let above = cassini_states(-crit * (1.0 + 1e-6), inc).unwrap();
            let gap = above.state4_rad.unwrap() - above.state1_rad.unwrap();
            assert!(gap > 0.0 && gap < 0.05, "I={inc} gap={gap}");
        }
    }

    #[test]
    fn critical_ratio_limits() {
        assert!((critical_precession_ratio(0.0).unwrap() - 1.0).abs() < 1e-15);
        // At I = π/4, sin = cos = 2^{-1/2}, so the ratio is (2 · 2^{-1/3})^{3/2} = 2^{(2/3)(3/2)} = 2.
        assert!((critical_precession_ratio(PI / 4.0).unwrap() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn small_angle_forms_agree_to_second_order() {
        // The approximations neglect terms of order 1/r² relative to the O(1/r) offsets from the
        // multiples of π/2: the error must scale like 1/r² (ratio ≈ 100 for r × 10).
        let inc = 0.01;
        for state in 0..4 {
            let err_at = |r: f64| {
                let exact = cassini_states(r, inc).unwrap();
                let exact = [
                    exact.state1_rad.unwrap(),
                    exact.state2_rad,
                    exact.state3_rad,
                    exact.state4_rad.unwrap(),
                ];
                let approx = cassini_states_small_angle(r, inc).unwrap();
                wrap_minus_pi_to_pi(exact[state] - approx[state]).abs()
            };
            let (e1, e2) = (err_at(-100.0), err_at(-1000.0));
            assert!(e1 < 1.5 / 100.0f64.powi(2), "state {} err {e1:e}", state + 1);
            let order = (e1 / e2).log10();
            // Whatever the state, the error must drop by at least 10² per decade of r.
            assert!(order > 1.9, "state {} error order {order}", state + 1);
        }
    }

    #[test]
    fn state1_tends_to_its_asymptote() {
        let inc = 2.87e-3;
        for &r in &[-1e2, -1e3, -1e4] {
            let exact = cassini_states(r, inc).unwrap().state1_rad.unwrap();
            let asym = -inc.sin() / (r + inc.cos());
            // The next term is O(ε³ r) ≈ O(I³/r²) relative to ε ≈ I/r, i.e. relative error O(I²).
            assert!(
                ((exact - asym) / asym).abs() < 2.0 * inc * inc,
                "r={r}: {exact:e} vs {asym:e}"
            );
        }
    }

    #[test]
    fn hs2004_matches_state1_for_small_inclination() {
        // equ:oblikhs equals ε1 ≈ −sin I/(r + cos I) with sin I → I, cos I → 1 and α from equ:alfa2.
        let (n, node, inc) = (3304.0, -13.04, 2.87e-3);
        let (j2, c22, c) = (0.0865, 0.01175, 0.47);
        let hs = cassini_state1_hs2004(n, node, inc, j2, c22, c).unwrap();
        let k = c_minus_a_over_c_from_gravity(j2, c22, c).unwrap();
        let exact = cassini_state1_obliquity(n, node, inc, k).unwrap();
        let alpha = precession_constant_synchronous(n, k).unwrap();
        let r = alpha / node;
        // Relative difference of the two forms: (1 − cos I)/(r + 1) plus O(I²) from sin I → I.
        assert!(
            ((hs - exact) / exact).abs() < 2.0 * inc * inc + (1.0 - inc.cos()) / (r + 1.0).abs(),
            "{hs:e} vs {exact:e}"
        );
    }

    #[test]
    fn figure_panels_have_four_states_in_the_papers_order() {
        for panel in figure_cassini_states(2001).unwrap() {
            let labels: Vec<u8> = panel.states.iter().map(|s| s.0).collect();
            assert_eq!(labels, vec![1, 4, 3, 2], "ratio {}", panel.precession_ratio);
            // The curve changes sign once near each root.
            let sign_changes = panel
                .value
                .windows(2)
                .filter(|w| w[0].signum() != w[1].signum())
                .count();
            assert_eq!(sign_changes, 4);
        }
    }

    #[test]
    fn positive_ratio_is_rejected() {
        assert!(matches!(
            cassini_states(5.0, 0.01),
            Err(AnalyticError::InvalidArgument {
                parameter: "precession_ratio",
                ..
            })
        ));
    }
}
