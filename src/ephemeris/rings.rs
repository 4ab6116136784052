//! Secular field of the distant perturbers of `tab:lapla` (the major satellites Mimas …
//! Iapetus and the Sun) on Janus and Epimetheus, for the built-in ephemeris (its
//! optional perturbers).
//!
//! Each perturber is replaced by its orbit-averaged mass: a circular ring of radius aᵢ (its
//! semi-major axis about Saturn, input column of `tab:lapla`) in Saturn's equatorial plane,
//! centred on Saturn. This is the secular approximation under which the appendix derives the
//! node rates `equ:omegi` and `equ:omegsun`; the short-period (synodic) terms of the real
//! perturbers and the perturbers' inclinations are left out. The ring average of the direct
//! and indirect terms of a perturber is the ring's potential alone (the indirect term is linear
//! in the perturber's position and averages to zero).
//!
//! # Potential
//!
//! In the plane, at cylindrical radius ρ < aᵢ, the ring average of −G mᵢ/|r − rᵢ| is
//!
//! A(ρ) = −G mᵢ/(2aᵢ) · b_{1/2}^{(0)}(ρ/aᵢ),  b_{1/2}^{(0)}(α) = (1/π) ∫₀^{2π} (1 − 2α cos ψ + α²)^{−1/2} dψ
//!
//! (the Laplace coefficient, by the trapezoidal rule, which converges geometrically for this
//! periodic integrand). Off the plane, to second order in z, the field is that of
//!
//! Φ(ρ, z) = A(ρ) + ½ B(ρ) z²,  B(ρ) = −(A″ + A′/ρ),
//!
//! B being fixed by Laplace's equation (the perturbers lie outside the region). The neglected
//! z⁴ term is of relative order (z/(aᵢ − ρ))², below 1e-3 of the ring's node rate for Mimas
//! at z = 1,000 km. The field is −∇Φ and the energy of the model includes Φ, so the
//! integration keeps its energy and z angular momentum invariants.
//!
//! For a circular orbit the ring changes n² by A′/ρ and the vertical frequency squared by B,
//! hence the node rate by (A″ + 2A′/ρ)/(2n): to first order in the mass ratio this is the
//! −(1/4) n (mᵢ/M♄) α² b_{3/2}^{(1)}(α) of `equ:omegi`, which tests/ephemeris.rs checks.
//!
//! # Evaluation
//!
//! A is even in ρ (b_{1/2}^{(0)} is a series in α²), so every quantity is a smooth function of
//! u = ρ² = x² + y², and the field needs neither a square root nor a division:
//!
//! −∇Φ = −(A′/ρ + z² B′/(2ρ)) (x, y, 0) − B z ẑ,
//!
//! with A′/ρ, B and B′/(2ρ) (= dB/du) summed over the rings and tabulated once as Chebyshev
//! interpolants in u on the radial interval [`RING_DOMAIN_KM`], which holds every orbit of the
//! co-orbitals with a wide margin; outside it the field is NaN, which stops an integration
//! with a non-finite state instead of extrapolating.

use crate::params::Perturber;

/// Radial interval (km) on which the ring field is tabulated. The fitted orbits of Janus and
/// Epimetheus stay within 149,800–153,100 km of Saturn over 1950–2050; the interval leaves room
/// for other initial states (e up to ≈ 0.03 at the same a). The narrower it is relative to
/// its distance from Mimas' ring (185,539 km), the faster the interpolants converge (here by
/// about a factor 6 per coefficient), and the cheaper the force.
pub const RING_DOMAIN_KM: (f64, f64) = (144_000.0, 159_000.0);

/// Chebyshev coefficients computed per tabulated function.
const CHEBYSHEV_NODES: usize = 32;
/// Trailing coefficients below this fraction of the largest are dropped. The ring field is
/// ≈ 6e-7 of Saturn's at the co-orbitals, so this keeps it to ≈ 1e-13 of the total field, and
/// the node rate it adds (3.6e-3 rad/y) to ≈ 1e-10 rad/y, far below what the averaging into
/// rings neglects; each coefficient less is a multiply-add less in every force evaluation.
const CHEBYSHEV_TRUNCATION: f64 = 1e-7;
/// Most polynomial coefficients the force keeps (see [`FieldSeries`]).
const MAX_FIELD_TERMS: usize = 16;
/// Points of the trapezoidal rule for the Laplace coefficient and its derivatives.
const QUADRATURE_POINTS: usize = 2048;

/// Errors building the ring field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RingError {
    #[error("perturber `{name}`: {parameter} = {value} {reason}")]
    BadPerturber {
        name: String,
        parameter: &'static str,
        value: f64,
        reason: String,
    },
}

/// One perturber as a ring.
#[derive(Debug, Clone, PartialEq)]
pub struct PerturberRing {
    pub name: String,
    pub gm_km3_s2: f64,
    pub radius_km: f64,
}

/// b_{1/2}^{(0)}(α) and its first three derivatives in α, by the trapezoidal rule.
fn laplace_b12_0_with_derivatives(alpha: f64) -> [f64; 4] {
    let mut sums = [0.0f64; 4];
    for k in 0..QUADRATURE_POINTS {
        let psi = 2.0 * std::f64::consts::PI * k as f64 / QUADRATURE_POINTS as f64;
        let c = psi.cos();
        let d = 1.0 - 2.0 * alpha * c + alpha * alpha;
        let g = alpha - c;
        let inv_sqrt = 1.0 / d.sqrt();
        let d_m3 = inv_sqrt / d; // D^{-3/2}
        let d_m5 = d_m3 / d;
        let d_m7 = d_m5 / d;
        sums[0] += inv_sqrt;
        sums[1] -= g * d_m3;
        sums[2] += 3.0 * g * g * d_m5 - d_m3;
        sums[3] += 9.0 * g * d_m5 - 15.0 * g * g * g * d_m7;
    }
    // (1/π) ∫₀^{2π} f dψ ≈ (1/π)(2π/N) Σ f = (2/N) Σ f.
    sums.map(|s| 2.0 * s / QUADRATURE_POINTS as f64)
}

/// In-plane potential A and its ρ-derivatives A′, A″, A‴ of one ring at radius ρ (km, km/s²…).
fn ring_plane_potential_derivatives(ring: &PerturberRing, rho_km: f64) -> [f64; 4] {
    let a = ring.radius_km;
    let b = laplace_b12_0_with_derivatives(rho_km / a);
    let scale = -ring.gm_km3_s2 / (2.0 * a);
    [
        scale * b[0],
        scale * b[1] / a,
        scale * b[2] / (a * a),
        scale * b[3] / (a * a * a),
    ]
}

/// A Chebyshev interpolant on an interval.
#[derive(Debug, Clone, PartialEq)]
struct Chebyshev {
    lo: f64,
    hi: f64,
    coefficients: Vec<f64>,
}

impl Chebyshev {
    /// Interpolates `values` given at the Chebyshev points of the first kind x_j = cos(π(j+½)/N),
    /// dropping trailing coefficients below `truncation` times the largest.
    fn from_values(lo: f64, hi: f64, values: &[f64], truncation: f64) -> Self {
        let n = values.len();
        let mut coefficients: Vec<f64> = (0..n)
            .map(|k| {
                let s: f64 = values
                    .iter()
                    .enumerate()
                    .map(|(j, v)| v * (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / n as f64).cos())
                    .sum();
                s * if k == 0 { 1.0 } else { 2.0 } / n as f64
            })
            .collect();
        let largest = coefficients.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        while coefficients.len() > 1
            && coefficients
                .last()
                .is_some_and(|c| c.abs() < truncation * largest)
        {
            coefficients.pop();
        }
        Chebyshev { lo, hi, coefficients }
    }

    /// The j-th of the n Chebyshev points of the first kind, mapped onto [lo, hi].
    fn node(lo: f64, hi: f64, j: usize, n: usize) -> f64 {
        let x = (std::f64::consts::PI * (j as f64 + 0.5) / n as f64).cos();
        0.5 * (lo + hi) + 0.5 * (hi - lo) * x
    }

    /// Value at `u` (Clenshaw); NaN outside the interval.
    fn evaluate(&self, u: f64) -> f64 {
        if !(self.lo..=self.hi).contains(&u) {
            return f64::NAN;
        }
        let x = (2.0 * u - self.lo - self.hi) / (self.hi - self.lo);
        let (mut b1, mut b2) = (0.0, 0.0);
        for &c in self.coefficients.iter().skip(1).rev() {
            let b0 = 2.0 * x * b1 - b2 + c;
            b2 = b1;
            b1 = b0;
        }
        x * b1 - b2 + self.coefficients[0]
    }
}

/// A′/ρ, B and dB/du as polynomials in the scaled variable x ∈ [−1, 1] of u = ρ² (monomial
/// coefficients converted from the truncated Chebyshev series, zero-padded to one degree), so
/// that the force evaluates the three by Horner's rule in one pass.
#[derive(Debug, Clone, PartialEq)]
struct FieldSeries {
    lo: f64,
    hi: f64,
    /// Monomial coefficients, constant term first: (A′/ρ, B, dB/du, 0) for each degree (the
    /// fourth lane pads the group to two SIMD registers).
    coefficients: [[f64; 4]; MAX_FIELD_TERMS],
    terms: usize,
}

/// Monomial coefficients (constant first) of Σ c_k T_k(x).
fn chebyshev_to_monomial(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut out = vec![0.0; n];
    let (mut previous, mut current) = (vec![0.0; n], vec![0.0; n]);
    previous[0] = 1.0; // T0
    if n > 1 {
        current[1] = 1.0; // T1
    }
    for (k, &ck) in c.iter().enumerate() {
        let t = if k == 0 { &previous } else { &current };
        for (o, tk) in out.iter_mut().zip(t) {
            *o += ck * tk;
        }
        if k >= 1 && k + 1 < n {
            // T_{k+1} = 2x T_k − T_{k−1}
            let mut next = vec![0.0; n];
            for i in 0..n - 1 {
                next[i + 1] += 2.0 * current[i];
            }
            for i in 0..n {
                next[i] -= previous[i];
            }
            previous = std::mem::replace(&mut current, next);
        }
    }
    out
}

impl FieldSeries {
    fn new(series: [&Chebyshev; 3]) -> Self {
        let terms = series
            .iter()
            .map(|c| c.coefficients.len())
            .max()
            .unwrap_or(1)
            .min(MAX_FIELD_TERMS);
        let monomials = series.map(|c| {
            let mut padded = c.coefficients.clone();
            padded.resize(terms, 0.0);
            chebyshev_to_monomial(&padded)
        });
        let mut coefficients = [[0.0; 4]; MAX_FIELD_TERMS];
        for (k, c) in coefficients.iter_mut().enumerate().take(terms) {
            *c = [monomials[0][k], monomials[1][k], monomials[2][k], 0.0];
        }
        FieldSeries {
            lo: series[0].lo,
            hi: series[0].hi,
            coefficients,
            terms,
        }
    }

    /// (A′/ρ, B, dB/du) at two values of u = ρ² at once, by Horner's rule on both points in one
    /// loop (so that the two chains of multiply-adds overlap); NaN outside the interval.
    #[inline(always)]
    fn evaluate_pair(&self, u_km2: [f64; 2]) -> [[f64; 3]; 2] {
        let scale = 2.0 / (self.hi - self.lo);
        let centre = 0.5 * (self.lo + self.hi);
        let (x0, x1) = ((u_km2[0] - centre) * scale, (u_km2[1] - centre) * scale);
        let (mut p0, mut p1) = ([0.0; 4], [0.0; 4]);
        for c in self.coefficients[..self.terms].iter().rev() {
            for i in 0..4 {
                p0[i] = p0[i] * x0 + c[i];
                p1[i] = p1[i] * x1 + c[i];
            }
        }
        let pick = |p: [f64; 4], x: f64| {
            if x.abs() <= 1.0 {
                [p[0], p[1], p[2]]
            } else {
                [f64::NAN; 3]
            }
        };
        [pick(p0, x0), pick(p1, x1)]
    }
}

/// The summed secular field of the perturber rings; see the module header.
#[derive(Debug, Clone, PartialEq)]
pub struct RingField {
    pub rings: Vec<PerturberRing>,
    potential: Chebyshev,
    vertical_curvature: Chebyshev,
    field: FieldSeries,
}

impl RingField {
    /// The rings of the `tab:lapla` perturbers (their GM and semi-major axis).
    pub fn from_perturbers(perturbers: &[Perturber]) -> Result<Self, RingError> {
        let rings = perturbers
            .iter()
            .map(|p| PerturberRing {
                name: p.name.clone(),
                gm_km3_s2: p.gm_km3_s2,
                radius_km: p.semi_major_axis_km,
            })
            .collect();
        Self::new(rings)
    }

    /// The field of the given rings, each outside [`RING_DOMAIN_KM`].
    pub fn new(rings: Vec<PerturberRing>) -> Result<Self, RingError> {
        let (lo, hi) = RING_DOMAIN_KM;
        for ring in &rings {
            let bad = |parameter, value, reason: &str| RingError::BadPerturber {
                name: ring.name.clone(),
                parameter,
                value,
                reason: reason.into(),
            };
            if !(ring.gm_km3_s2.is_finite() && ring.gm_km3_s2 >= 0.0) {
                return Err(bad(
                    "gm_km3_s2",
                    ring.gm_km3_s2,
                    "must be finite and non-negative",
                ));
            }
            if !(ring.radius_km.is_finite() && ring.radius_km > 1.05 * hi) {
                return Err(bad(
                    "semi_major_axis_km",
                    ring.radius_km,
                    &format!("must lie beyond the ring domain's outer edge {hi} km by 5 %"),
                ));
            }
        }
        let n = CHEBYSHEV_NODES;
        let (u_lo, u_hi) = (lo * lo, hi * hi);
        let mut columns = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for j in 0..n {
            let rho = Chebyshev::node(u_lo, u_hi, j, n).sqrt();
            let mut d = [0.0f64; 4];
            for ring in &rings {
                let r = ring_plane_potential_derivatives(ring, rho);
                for (acc, v) in d.iter_mut().zip(r) {
                    *acc += v;
                }
            }
            let [potential, slope, second, third] = d;
            let curvature = -(second + slope / rho);
            let curvature_slope = -(third + second / rho - slope / (rho * rho));
            columns[0][j] = potential;
            columns[1][j] = slope / rho;
            columns[2][j] = curvature;
            columns[3][j] = curvature_slope / (2.0 * rho);
        }
        // The potential (energy checks only) is kept to round-off, the force to CHEBYSHEV_TRUNCATION.
        let [potential, vertical_curvature_exact] =
            [&columns[0], &columns[2]].map(|values| Chebyshev::from_values(u_lo, u_hi, values, 1e-16));
        let [slope_over_rho, vertical_curvature, curvature_per_u] = [&columns[1], &columns[2], &columns[3]]
            .map(|values| Chebyshev::from_values(u_lo, u_hi, values, CHEBYSHEV_TRUNCATION));
        let field = FieldSeries::new([&slope_over_rho, &vertical_curvature, &curvature_per_u]);
        Ok(RingField {
            rings,
            potential,
            vertical_curvature: vertical_curvature_exact,
            field,
        })
    }

    /// Potential Φ (km²/s², negative convention: the field is −∇Φ) at a Saturn-centred point.
    pub fn potential_km2_s2(&self, r_km: &[f64; 3]) -> f64 {
        let u = r_km[0] * r_km[0] + r_km[1] * r_km[1];
        self.potential.evaluate(u) + 0.5 * self.vertical_curvature.evaluate(u) * r_km[2] * r_km[2]
    }

    /// Field −∇Φ (km/s²) at a Saturn-centred point.
    pub fn acceleration_km_s2(&self, r_km: &[f64; 3]) -> [f64; 3] {
        self.acceleration_pair_km_s2(&[*r_km, *r_km])[0]
    }

    /// Field −∇Φ (km/s²) at two Saturn-centred points (the force of the two co-orbitals).
    #[inline(always)]
    pub fn acceleration_pair_km_s2(&self, r_km: &[[f64; 3]; 2]) -> [[f64; 3]; 2] {
        let u = r_km.map(|r| r[0] * r[0] + r[1] * r[1]);
        let series = self.field.evaluate_pair(u);
        let mut out = [[0.0; 3]; 2];
        for k in 0..2 {
            let [slope_over_rho, curvature, curvature_per_u] = series[k];
            let radial_over_rho = -(slope_over_rho + curvature_per_u * r_km[k][2] * r_km[k][2]);
            out[k] = [
                radial_over_rho * r_km[k][0],
                radial_over_rho * r_km[k][1],
                -curvature * r_km[k][2],
            ];
        }
        out
    }

    /// Node-rate change (rad/s) of a circular equatorial orbit of radius ρ and mean motion n
    /// (rad/s), to first order in the ring field: (A″ + 2A′/ρ)/(2n) = (A′/ρ − B)/(2n).
    pub fn node_rate_change_rad_s(&self, rho_km: f64, mean_motion_rad_s: f64) -> f64 {
        let [slope_over_rho, curvature, _] = self.field.evaluate_pair([rho_km * rho_km; 2])[0];
        (slope_over_rho - curvature) / (2.0 * mean_motion_rad_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mimas() -> PerturberRing {
        PerturberRing {
            name: "Mimas".into(),
            gm_km3_s2: 2.5026,
            radius_km: 185_539.0,
        }
    }

    #[test]
    fn laplace_coefficient_matches_its_power_series_and_derivatives_match_finite_differences() {
        // b_{1/2}^{(0)}(α) = Σ_k [(1/2)_k / k!]² 2 α^{2k}, the classical series.
        let alpha: f64 = 0.3;
        let mut term = 1.0;
        let mut series = 0.0;
        for k in 0..60 {
            series += 2.0 * term * term * alpha.powi(2 * k);
            term *= (0.5 + k as f64) / (k as f64 + 1.0);
        }
        let b = laplace_b12_0_with_derivatives(alpha);
        assert!((b[0] - series).abs() < 1e-14, "{} vs {series}", b[0]);
        let h = 1e-4;
        for order in 1..4 {
            let plus = laplace_b12_0_with_derivatives(0.82 + h)[order - 1];
            let minus = laplace_b12_0_with_derivatives(0.82 - h)[order - 1];
            let centre = laplace_b12_0_with_derivatives(0.82)[order];
            assert!(
                ((plus - minus) / (2.0 * h) / centre - 1.0).abs() < 1e-6,
                "order {order}"
            );
        }
    }

    #[test]
    fn the_field_is_the_gradient_of_the_potential_and_nan_outside_the_domain() {
        let field = RingField::new(vec![mimas()]).unwrap();
        let r = [126_000.0, 85_000.0, 700.0];
        let g = field.acceleration_km_s2(&r);
        for c in 0..3 {
            let h = 1.0;
            let (mut p, mut m) = (r, r);
            p[c] += h;
            m[c] -= h;
            let numeric = -(field.potential_km2_s2(&p) - field.potential_km2_s2(&m)) / (2.0 * h);
            // Central differences of the round-off-accurate potential against the force
            // truncated at 1e-7 of its largest coefficient.
            assert!(
                (numeric - g[c]).abs() < 1e-6 * g.iter().fold(0.0f64, |a, v| a.max(v.abs())),
                "component {c}: {numeric} vs {}",
                g[c]
            );
        }
        assert!(field.acceleration_km_s2(&[160_000.0, 0.0, 0.0])[0].is_nan());
        assert!(field.acceleration_km_s2(&[0.0, 143_000.0, 0.0])[1].is_nan());
    }

    #[test]
    fn monomial_form_equals_the_chebyshev_series() {
        let c = [0.7, -0.2, 0.05, 0.01, -0.003];
        let series = Chebyshev {
            lo: -1.0,
            hi: 1.0,
            coefficients: c.to_vec(),
        };
        let m = chebyshev_to_monomial(&c);
        for x in [-1.0, -0.3, 0.0, 0.45, 1.0] {
            let horner = m.iter().rev().fold(0.0, |acc, v| acc * x + v);
            assert!((horner - series.evaluate(x)).abs() < 1e-15, "{x}");
        }
    }

    #[test]
    fn the_pair_evaluation_is_two_single_evaluations() {
        let field = RingField::new(vec![mimas()]).unwrap();
        let (a, b) = ([150_000.0, 2_000.0, -300.0], [-100_000.0, 114_000.0, 800.0]);
        assert_eq!(
            field.acceleration_pair_km_s2(&[a, b]),
            [field.acceleration_km_s2(&a), field.acceleration_km_s2(&b)]
        );
        eprintln!("polynomial terms: {}", field.field.terms);
    }

    #[test]
    fn a_ring_inside_the_domain_is_refused_with_its_name() {
        let err = RingField::new(vec![PerturberRing {
            name: "Pandora".into(),
            gm_km3_s2: 1e-3,
            radius_km: 141_700.0,
        }])
        .unwrap_err();
        assert!(
            err.to_string().contains("Pandora") && err.to_string().contains("semi_major_axis_km"),
            "{err}"
        );
    }
}
