//! Closed-form propagation of the observational uncertainties of `tab:observ` through the analytical formulae
//! (section "Uncertainty of the solutions", `tab:uncert`):
//!
//! - (C − A)/C ≈ (a² − c²)/(a² + b²) for a homogeneous ellipsoid of semi-axes a ≥ b ≥ c,
//!   Eq. `equ:cma` (from `equ:moments`), with its interval over the box of the a, b, c error bars;
//! - the asymmetric bars of (B − A)/C carried into the physical and tidal librations γ, ψ
//!   (`equ:libfor`, `equ:libtid` with ω_u = n √(3(B − A)/C), `equ:omegu`);
//! - the bars of (C − A)/C carried into the Cassini-state-1 obliquity (root of `equ:csavant` with α
//!   from `equ:alfa2`).
//!
//! Every map used here is monotone on the interval it is applied to (checked, or an error is
//! returned), so the image of an interval is the interval between the images of its ends.

use super::cassini::cassini_state1_obliquity;
use super::librations::{
    free_longitudinal_frequency, physical_libration_amplitude, tidal_libration_amplitude,
};
use super::{require_positive, AnalyticError};
use crate::params::Uncertain;

/// A central value with an asymmetric interval [lower, upper] (lower ≤ value ≤ upper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsymmetricInterval {
    /// Central value.
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl AsymmetricInterval {
    /// upper − value (the "+" bar).
    pub fn plus(&self) -> f64 {
        self.upper - self.value
    }
    /// value − lower (the "−" bar).
    pub fn minus(&self) -> f64 {
        self.value - self.lower
    }
    /// True when lower ≤ value ≤ upper.
    pub fn brackets_value(&self) -> bool {
        self.lower <= self.value && self.value <= self.upper
    }
    /// The interval of an [`Uncertain`] input: [value − minus, value + plus].
    pub fn from_uncertain(u: Uncertain) -> Self {
        Self {
            value: u.value,
            lower: u.lower(),
            upper: u.upper(),
        }
    }
    /// Image under a monotone map `f` (either direction): value ↦ f(value), bounds sorted.
    fn map_monotone(self, f: impl Fn(f64) -> Result<f64, AnalyticError>) -> Result<Self, AnalyticError> {
        let (v, a, b) = (f(self.value)?, f(self.lower)?, f(self.upper)?);
        Ok(Self {
            value: v,
            lower: a.min(b),
            upper: a.max(b),
        })
    }
}

/// (C − A)/C ≈ (a² − c²)/(a² + b²), Eq. `equ:cma`, for a homogeneous ellipsoid of semi-axes a, b, c
/// (km, any common unit).
pub fn c_minus_a_over_c_ellipsoid(a_km: f64, b_km: f64, c_km: f64) -> Result<f64, AnalyticError> {
    let a = require_positive("a_km", a_km)?;
    let b = require_positive("b_km", b_km)?;
    let c = require_positive("c_km", c_km)?;
    Ok((a * a - c * c) / (a * a + b * b))
}

/// Which end of each semi-axis' error bar a corner of the box uses: `true` for value + plus.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoxCorner {
    /// a at its upper end?
    pub a_upper: bool,
    /// b at its upper end?
    pub b_upper: bool,
    /// c at its upper end?
    pub c_upper: bool,
}

/// (C − A)/C over the error box of a, b, c (`tab:observ`) with `equ:cma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipsoidInterval {
    /// `equ:cma` at the central semi-axes, with its extremes over the 8 corners of the box.
    pub interval: AsymmetricInterval,
    /// The corner giving the lower bound.
    pub lower_corner: BoxCorner,
    /// The corner giving the upper bound.
    pub upper_corner: BoxCorner,
}

/// Extremes of `equ:cma` over the box [a ± da] × [b ± db] × [c ± dc]. The map increases with a and
/// decreases with b and c (∂/∂a = 2a(b² + c²)/(a² + b²)², ∂/∂b < 0, ∂/∂c < 0), so the extremes sit
/// on corners; all 8 are evaluated and the extreme ones reported.
pub fn c_minus_a_over_c_ellipsoid_interval(
    a_km: Uncertain,
    b_km: Uncertain,
    c_km: Uncertain,
) -> Result<EllipsoidInterval, AnalyticError> {
    let value = c_minus_a_over_c_ellipsoid(a_km.value, b_km.value, c_km.value)?;
    let pick = |u: Uncertain, upper: bool| if upper { u.upper() } else { u.lower() };
    let mut lowest: Option<(f64, BoxCorner)> = None;
    let mut highest: Option<(f64, BoxCorner)> = None;
    for bits in 0..8u8 {
        let corner = BoxCorner {
            a_upper: bits & 1 != 0,
            b_upper: bits & 2 != 0,
            c_upper: bits & 4 != 0,
        };
        let v = c_minus_a_over_c_ellipsoid(
            pick(a_km, corner.a_upper),
            pick(b_km, corner.b_upper),
            pick(c_km, corner.c_upper),
        )?;
        if lowest.is_none_or(|(l, _)| v < l) {
            lowest = Some((v, corner));
        }
        if highest.is_none_or(|(h, _)| v > h) {
            highest = Some((v, corner));
        }
    }
    let ((lower, lower_corner), (upper, upper_corner)) =
        (lowest.expect("8 corners"), highest.expect("8 corners"));
    Ok(EllipsoidInterval {
        interval: AsymmetricInterval { value, lower, upper },
        lower_corner,
        upper_corner,
    })
}

/// Checks that an interval of (B − A)/C does not contain the resonance 1/3 (ω_u = n), where γ and
/// ψ diverge; on either side of it the libration maps are monotone.
fn require_no_resonance(b_minus_a_over_c: AsymmetricInterval) -> Result<(), AnalyticError> {
    let third = 1.0 / 3.0;
    let below = b_minus_a_over_c.upper < third;
    let above = b_minus_a_over_c.lower > third;
    if !(below || above) {
        return Err(AnalyticError::Resonance {
            parameter: "b_minus_a_over_c",
            value: third,
            what: "the longitudinal libration (the interval contains (B − A)/C = 1/3, ω_u = n)",
        });
    }
    Ok(())
}

/// Physical libration amplitude γ (rad, signed, `equ:libfor`) over an interval of (B − A)/C,
/// with ω_u = n √(3(B − A)/C) (`equ:omegu`). n in rad/y. Errors if the interval reaches 1/3.
pub fn physical_libration_interval(
    mean_motion_rad_per_year: f64,
    eccentricity: f64,
    b_minus_a_over_c: AsymmetricInterval,
) -> Result<AsymmetricInterval, AnalyticError> {
    libration_interval(
        mean_motion_rad_per_year,
        eccentricity,
        b_minus_a_over_c,
        physical_libration_amplitude,
    )
}

/// Tidal libration amplitude ψ (rad, signed, `equ:libtid`) over an interval of (B − A)/C.
pub fn tidal_libration_interval(
    mean_motion_rad_per_year: f64,
    eccentricity: f64,
    b_minus_a_over_c: AsymmetricInterval,
) -> Result<AsymmetricInterval, AnalyticError> {
    libration_interval(
        mean_motion_rad_per_year,
        eccentricity,
        b_minus_a_over_c,
        tidal_libration_amplitude,
    )
}

/// `amplitude(e, n, ω_u)` over an interval of (B − A)/C, with ω_u = n √(3(B − A)/C) (`equ:omegu`);
/// errors if the interval reaches 1/3.
fn libration_interval(
    mean_motion_rad_per_year: f64,
    eccentricity: f64,
    b_minus_a_over_c: AsymmetricInterval,
    amplitude: fn(f64, f64, f64) -> Result<f64, AnalyticError>,
) -> Result<AsymmetricInterval, AnalyticError> {
    require_no_resonance(b_minus_a_over_c)?;
    b_minus_a_over_c.map_monotone(|x| {
        let wu = free_longitudinal_frequency(mean_motion_rad_per_year, x)?;
        amplitude(eccentricity, mean_motion_rad_per_year, wu)
    })
}

/// Cassini-state-1 obliquity (rad) over an interval of (C − A)/C: α = (3/2) n (C − A)/C
/// (`equ:alfa2`), then the exact root of `equ:csavant`. The obliquity decreases as (C − A)/C grows
/// (stiffer body, tighter coupling to the orbit normal). n and Ω̇ in rad/y, I in rad.
pub fn cassini_state1_obliquity_interval(
    mean_motion_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    c_minus_a_over_c: AsymmetricInterval,
) -> Result<AsymmetricInterval, AnalyticError> {
    c_minus_a_over_c.map_monotone(|k| {
        cassini_state1_obliquity(
            mean_motion_rad_per_year,
            node_rate_rad_per_year,
            inclination_rad,
            k,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Parameters;

    const N: f64 = 3304.0143;
    const E_JANUS: f64 = 7.3e-3;

    fn interval(value: f64, lower: f64, upper: f64) -> AsymmetricInterval {
        AsymmetricInterval { value, lower, upper }
    }

    #[test]
    fn ellipsoid_relation_limits() {
        // Sphere: no flattening. Oblate spheroid a = b > c: (a² − c²)/(2a²).
        assert_eq!(c_minus_a_over_c_ellipsoid(10.0, 10.0, 10.0).unwrap(), 0.0);
        assert!((c_minus_a_over_c_ellipsoid(10.0, 10.0, 8.0).unwrap() - 36.0 / 200.0).abs() < 1e-15);
    }

    #[test]
    fn ellipsoid_interval_uses_the_expected_corners_and_brackets_the_centre() {
        let p = Parameters::paper_default().unwrap();
        for body in crate::params::Body::BOTH {
            let o = p.observed(body);
            let r = c_minus_a_over_c_ellipsoid_interval(o.a_km, o.b_km, o.c_km).unwrap();
            assert!(r.interval.brackets_value() && r.interval.plus() > 0.0 && r.interval.minus() > 0.0);
            // Monotonicity: the maximum has a large, b and c small; the minimum the opposite.
            assert_eq!(
                r.upper_corner,
                BoxCorner {
                    a_upper: true,
                    b_upper: false,
                    c_upper: false
                }
            );
            assert_eq!(
                r.lower_corner,
                BoxCorner {
                    a_upper: false,
                    b_upper: true,
                    c_upper: true
                }
            );
        }
    }

    #[test]
    fn libration_intervals_bracket_and_are_monotone() {
        let x = interval(0.100, 0.088, 0.112);
        let g = physical_libration_interval(N, E_JANUS, x).unwrap();
        let p = tidal_libration_interval(N, E_JANUS, x).unwrap();
        assert!(g.brackets_value() && p.brackets_value());
        // Below the resonance γ < 0 and |γ| grows as (B − A)/C approaches 1/3.
        assert!(g.upper < 0.0);
        let gamma = |v: f64| {
            physical_libration_interval(N, E_JANUS, interval(v, v, v))
                .unwrap()
                .value
        };
        let mut previous = gamma(0.01);
        for k in 2..33 {
            let current = gamma(0.01 * k as f64);
            assert!(
                current < previous,
                "γ must decrease (grow in magnitude) towards 1/3"
            );
            previous = current;
        }
        // γ − ψ = 2e holds at every point, so the intervals are translates of each other.
        assert!(
            (g.lower - p.lower - 2.0 * E_JANUS).abs() < 1e-14
                && (g.upper - p.upper - 2.0 * E_JANUS).abs() < 1e-14
        );
    }

    #[test]
    fn libration_diverges_at_one_third() {
        // γ = 2e · 3x/(3x − 1): with x = 1/3 − d, γ = −(2e/3)(1 − 3d)/d, a simple pole at 1/3
        // whose relative distance to −(2e/3)/d is 3d.
        let e = 0.0101621;
        for &d in &[1e-3, 1e-5, 1e-7] {
            let x = 1.0 / 3.0 - d;
            let g = physical_libration_interval(N, e, interval(x, x, x))
                .unwrap()
                .value;
            let limit = -(2.0 * e / 3.0) / d;
            assert!(((g - limit) / limit).abs() < 4.0 * d, "d={d}: {g} vs {limit}");
        }
        let across = interval(0.296, 0.269, 0.34);
        assert!(matches!(
            physical_libration_interval(N, e, across),
            Err(AnalyticError::Resonance { .. })
        ));
    }

    #[test]
    fn obliquity_interval_brackets_and_decreases_with_stiffness() {
        let (node, inc) = (-13.0387, 2.87e-3);
        let k = interval(0.234, 0.209, 0.266);
        let eps = cassini_state1_obliquity_interval(N, node, inc, k).unwrap();
        assert!(eps.brackets_value() && eps.lower > 0.0);
        let at = |v: f64| {
            cassini_state1_obliquity_interval(N, node, inc, interval(v, v, v))
                .unwrap()
                .value
        };
        assert!(at(0.209) > at(0.234) && at(0.234) > at(0.266));
        // ε ∝ 1/α to first order: the relative bars follow those of (C − A)/C.
        assert!(((at(0.209) / at(0.266)) / (0.266 / 0.209) - 1.0).abs() < 0.02);
    }
}
