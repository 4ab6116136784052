//! Osculating elliptic elements ↔ Saturn-centred cartesian states (paper §2.1,
//! the list of elements before `equ:naff`).
//!
//! The paper describes each orbit by the classical elliptic elements a (semi-major
//! axis), λ (mean longitude), z = k + i h = e exp(iϖ) and ζ = q + i p = sin(I/2) exp(iΩ),
//! with the two-body gravitational parameter μ = G(M♄ + m). The conversions here work
//! in those regular variables throughout, so circular (e = 0) and equatorial (I = 0)
//! orbits are handled without special cases:
//!
//! * the orbit normal gives ζ directly;
//! * the state is rotated into the orbital plane by the rotation of angle I about the
//!   line of nodes, which keeps longitudes measured from the reference x axis;
//! * in that plane the eccentricity vector gives (k, h), and the eccentric longitude
//!   F = E + ϖ follows from a 2×2 linear solve, without dividing by e;
//! * λ = F − k sin F + h cos F (Kepler's equation in longitudes).
//!
//! Only bound (elliptic) prograde-or-inclined orbits are representable: an exactly
//! retrograde equatorial orbit (I = π) makes ζ undefined and is rejected.

// `!(x < y)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::Vector3;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Errors of the element conversions; each names the offending quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElementsError {
    /// μ must be positive and finite.
    #[error("gravitational parameter mu = {mu_km3_s2} km^3/s^2 must be positive and finite")]
    InvalidMu { mu_km3_s2: f64 },
    /// A state component is NaN or infinite.
    #[error("cartesian state component {component} is not finite ({value})")]
    NonFiniteState { component: &'static str, value: f64 },
    /// The state is not bound (energy ≥ 0): no elliptic elements exist.
    #[error("state is not elliptic: 2/r - v^2/mu = {inverse_semi_major_axis_per_km} per km (must be > 0)")]
    NotElliptic { inverse_semi_major_axis_per_km: f64 },
    /// Zero angular momentum (rectilinear motion): the orbit plane is undefined.
    #[error("angular momentum is zero (rectilinear motion): orbital plane undefined")]
    ZeroAngularMomentum,
    /// I = π: ζ = sin(I/2) exp(iΩ) does not define Ω.
    #[error("retrograde equatorial orbit (I = pi): node longitude undefined in zeta")]
    RetrogradeEquatorial,
    /// An element is out of its domain (e ≥ 1, a ≤ 0, |ζ| ≥ 1, NaN...).
    #[error("element `{element}` = {value} is out of its domain ({reason})")]
    InvalidElement {
        element: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// Kepler's equation did not converge (only for pathological inputs).
    #[error("Kepler's equation did not converge for lambda = {mean_longitude_rad} rad, e = {eccentricity}")]
    KeplerNoConvergence {
        mean_longitude_rad: f64,
        eccentricity: f64,
    },
}

/// A Saturn-centred cartesian state (km, km/s) in the Saturn-equator frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianState {
    /// Position (km).
    pub position_km: [f64; 3],
    /// Velocity (km/s).
    pub velocity_km_s: [f64; 3],
}

/// Osculating elliptic elements in the paper's regular variables (§2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OsculatingElements {
    /// Semi-major axis a (km).
    pub semi_major_axis_km: f64,
    /// Mean longitude λ = M + ϖ (rad), in (−π, π].
    pub mean_longitude_rad: f64,
    /// k = e cos ϖ.
    pub k: f64,
    /// h = e sin ϖ.
    pub h: f64,
    /// q = sin(I/2) cos Ω.
    pub q: f64,
    /// p = sin(I/2) sin Ω.
    pub p: f64,
}

/// Classical (singular) elements: useful for building states and for printing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassicalElements {
    /// Semi-major axis a (km).
    pub semi_major_axis_km: f64,
    /// Eccentricity e.
    pub eccentricity: f64,
    /// Inclination I (rad) on Saturn's equator.
    pub inclination_rad: f64,
    /// Longitude of pericentre ϖ = ω + Ω (rad).
    pub longitude_of_pericentre_rad: f64,
    /// Longitude of the ascending node Ω (rad).
    pub ascending_node_rad: f64,
    /// Mean longitude λ (rad).
    pub mean_longitude_rad: f64,
}

impl OsculatingElements {
    /// z = k + i h = e exp(iϖ).
    pub fn z(&self) -> Complex64 {
        Complex64::new(self.k, self.h)
    }
    /// ζ = q + i p = sin(I/2) exp(iΩ).
    pub fn zeta(&self) -> Complex64 {
        Complex64::new(self.q, self.p)
    }
    /// Eccentricity e = |z|.
    pub fn eccentricity(&self) -> f64 {
        self.k.hypot(self.h)
    }
    /// Longitude of pericentre ϖ = arg z (rad, 0 when e = 0).
    pub fn longitude_of_pericentre_rad(&self) -> f64 {
        self.h.atan2(self.k)
    }
    /// Inclination I = 2 asin |ζ| (rad).
    pub fn inclination_rad(&self) -> f64 {
        2.0 * self.q.hypot(self.p).min(1.0).asin()
    }
    /// Longitude of the ascending node Ω = arg ζ (rad, 0 when I = 0).
    pub fn ascending_node_rad(&self) -> f64 {
        self.p.atan2(self.q)
    }
    /// Mean motion n = sqrt(μ/a³) (rad/s) for the given μ.
    pub fn mean_motion_rad_per_s(&self, mu_km3_s2: f64) -> f64 {
        (mu_km3_s2 / self.semi_major_axis_km.powi(3)).sqrt()
    }
    /// The classical elements equivalent to these.
    pub fn to_classical(&self) -> ClassicalElements {
        ClassicalElements {
            semi_major_axis_km: self.semi_major_axis_km,
            eccentricity: self.eccentricity(),
            inclination_rad: self.inclination_rad(),
            longitude_of_pericentre_rad: self.longitude_of_pericentre_rad(),
            ascending_node_rad: self.ascending_node_rad(),
            mean_longitude_rad: self.mean_longitude_rad,
        }
    }
    /// Regular elements from classical ones.
    pub fn from_classical(c: &ClassicalElements) -> Self {
        let half_sin_i = (0.5 * c.inclination_rad).sin();
        OsculatingElements {
            semi_major_axis_km: c.semi_major_axis_km,
            mean_longitude_rad: crate::units::wrap_pi(c.mean_longitude_rad),
            k: c.eccentricity * c.longitude_of_pericentre_rad.cos(),
            h: c.eccentricity * c.longitude_of_pericentre_rad.sin(),
            q: half_sin_i * c.ascending_node_rad.cos(),
            p: half_sin_i * c.ascending_node_rad.sin(),
        }
    }

    fn validate(&self) -> Result<(), ElementsError> {
        let invalid = |element, value, reason| {
            Err(ElementsError::InvalidElement {
                element,
                value,
                reason,
            })
        };
        if !(self.semi_major_axis_km.is_finite() && self.semi_major_axis_km > 0.0) {
            return invalid(
                "semi_major_axis_km",
                self.semi_major_axis_km,
                "must be positive and finite",
            );
        }
        if !self.mean_longitude_rad.is_finite() {
            return invalid("mean_longitude_rad", self.mean_longitude_rad, "must be finite");
        }
        let e = self.eccentricity();
        if !(e < 1.0) {
            return invalid("eccentricity |k + i h|", e, "must be < 1 for an ellipse");
        }
        let s = self.q.hypot(self.p);
        if !(s < 1.0) {
            return invalid(
                "|q + i p| = sin(I/2)",
                s,
                "must be < 1 (I = pi is not representable)",
            );
        }
        Ok(())
    }
}

/// Rotation matrix (columns = images of the orbital-plane axes) taking orbital-plane
/// coordinates to the reference frame: rotation of angle I about the node line,
/// written with q, p and χ = cos(I/2).
fn plane_to_reference(q: f64, p: f64) -> [[f64; 3]; 3] {
    let chi = (1.0 - q * q - p * p).max(0.0).sqrt();
    [
        [1.0 - 2.0 * p * p, 2.0 * p * q, 2.0 * p * chi],
        [2.0 * p * q, 1.0 - 2.0 * q * q, -2.0 * q * chi],
        [-2.0 * p * chi, 2.0 * q * chi, 1.0 - 2.0 * (p * p + q * q)],
    ]
}

fn mat_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

fn check_mu(mu_km3_s2: f64) -> Result<(), ElementsError> {
    if mu_km3_s2.is_finite() && mu_km3_s2 > 0.0 {
        Ok(())
    } else {
        Err(ElementsError::InvalidMu { mu_km3_s2 })
    }
}

/// In-plane coefficients of the ellipse in complex form:
/// (X + iY)/a = A e^{iF} + B e^{−iF} − z, with A = 1 − β e²/2, B = β z²/2, β = 1/(1 + √(1−e²)).
fn ellipse_coefficients(z: Complex64) -> (f64, Complex64) {
    let e2 = z.norm_sqr();
    let beta = 1.0 / (1.0 + (1.0 - e2).sqrt());
    (1.0 - 0.5 * beta * e2, 0.5 * beta * z * z)
}

/// Osculating elements of a state, with μ = G(M♄ + m) in km³/s².
pub fn cartesian_to_elements(
    state: &CartesianState,
    mu_km3_s2: f64,
) -> Result<OsculatingElements, ElementsError> {
    check_mu(mu_km3_s2)?;
    check_finite_state(state)?;
    let r = &state.position_km;
    let v = &state.velocity_km_s;
    let r_norm = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let inverse_a = 2.0 / r_norm - v2 / mu_km3_s2;
    if !(inverse_a > 0.0) || r_norm == 0.0 {
        return Err(ElementsError::NotElliptic {
            inverse_semi_major_axis_per_km: inverse_a,
        });
    }
    let a = 1.0 / inverse_a;
    let (q, p) = pole_q_p(r, v)?;
    // Into the orbital plane (third component vanishes up to rounding).
    let rot = plane_to_reference(q, p);
    let rp = mat_t_vec(&rot, r);
    let vp = mat_t_vec(&rot, v);
    let (k, h) = in_plane_eccentricity_vector(&rp, &vp, r_norm, v2, mu_km3_s2);
    if !(Complex64::new(k, h).norm() < 1.0) {
        return Err(ElementsError::NotElliptic {
            inverse_semi_major_axis_per_km: inverse_a,
        });
    }
    Ok(OsculatingElements {
        semi_major_axis_km: a,
        mean_longitude_rad: crate::units::wrap_pi(mean_longitude_in_plane(&rp, a, k, h)),
        k,
        h,
        q,
        p,
    })
}

/// Refuses a state with a component that is not finite, naming it.
fn check_finite_state(state: &CartesianState) -> Result<(), ElementsError> {
    const NAMES: [&str; 6] = ["x", "y", "z", "vx", "vy", "vz"];
    for (i, value) in state
        .position_km
        .iter()
        .chain(state.velocity_km_s.iter())
        .enumerate()
    {
        if !value.is_finite() {
            return Err(ElementsError::NonFiniteState {
                component: NAMES[i],
                value: *value,
            });
        }
    }
    Ok(())
}

/// ζ = (q, p) = sin(I/2) (cos Ω, sin Ω) of the orbit normal r × v.
fn pole_q_p(r: &[f64; 3], v: &[f64; 3]) -> Result<(f64, f64), ElementsError> {
    let g = Vector3::from(*r).cross(&Vector3::from(*v));
    let g_norm = g.norm();
    if g_norm == 0.0 {
        return Err(ElementsError::ZeroAngularMomentum);
    }
    let w = [g[0] / g_norm, g[1] / g_norm, g[2] / g_norm];
    let two_cos_half_i_sq = 2.0 * (1.0 + w[2]);
    if !(two_cos_half_i_sq > 1e-300) {
        return Err(ElementsError::RetrogradeEquatorial);
    }
    let denom = two_cos_half_i_sq.sqrt();
    Ok((-w[1] / denom, w[0] / denom))
}

/// The eccentricity vector (k, h) in the orbital plane, ((v² − μ/r) r − (r·v) v)/μ, from the
/// in-plane position `rp` and velocity `vp`.
fn in_plane_eccentricity_vector(
    rp: &[f64; 3],
    vp: &[f64; 3],
    r_norm: f64,
    v2: f64,
    mu_km3_s2: f64,
) -> (f64, f64) {
    let rv = rp[0] * vp[0] + rp[1] * vp[1];
    let c1 = v2 - mu_km3_s2 / r_norm;
    let k = (c1 * rp[0] - rv * vp[0]) / mu_km3_s2;
    let h = (c1 * rp[1] - rv * vp[1]) / mu_km3_s2;
    (k, h)
}

/// The mean longitude λ = F − k sin F + h cos F (not wrapped) of the in-plane position `rp` on
/// the ellipse of semi-major axis `a` and eccentricity vector (k, h), through the eccentric
/// longitude F: w = (X+iY)/a + z = A u + B ū with u = e^{iF}, a 2×2 linear system.
fn mean_longitude_in_plane(rp: &[f64; 3], a: f64, k: f64, h: f64) -> f64 {
    let z = Complex64::new(k, h);
    let (coef_a, coef_b) = ellipse_coefficients(z);
    let wc = Complex64::new(rp[0], rp[1]) / a + z;
    let u = (coef_a * wc - coef_b * wc.conj()) / (coef_a * coef_a - coef_b.norm_sqr());
    let eccentric_longitude = u.im.atan2(u.re);
    let (sin_f, cos_f) = eccentric_longitude.sin_cos();
    eccentric_longitude - k * sin_f + h * cos_f
}

/// Solves λ = F − k sin F + h cos F for the eccentric longitude F (Newton's method).
pub fn eccentric_longitude_rad(mean_longitude_rad: f64, k: f64, h: f64) -> Result<f64, ElementsError> {
    let lambda = crate::units::wrap_pi(mean_longitude_rad);
    let mut f = lambda;
    for _ in 0..100 {
        let (s, c) = f.sin_cos();
        let residual = f - k * s + h * c - lambda;
        let derivative = 1.0 - k * c - h * s;
        let step = residual / derivative;
        // Limit the step for very eccentric orbits so Newton cannot jump far away.
        let step = step.clamp(-1.0, 1.0);
        f -= step;
        if step.abs() <= 1e-15 * (1.0 + f.abs()) {
            return Ok(f);
        }
    }
    let (s, c) = f.sin_cos();
    if (f - k * s + h * c - lambda).abs() < 1e-13 {
        return Ok(f);
    }
    Err(ElementsError::KeplerNoConvergence {
        mean_longitude_rad,
        eccentricity: k.hypot(h),
    })
}

/// Cartesian state of osculating elements, with μ = G(M♄ + m) in km³/s².
pub fn elements_to_cartesian(
    elements: &OsculatingElements,
    mu_km3_s2: f64,
) -> Result<CartesianState, ElementsError> {
    check_mu(mu_km3_s2)?;
    elements.validate()?;
    let a = elements.semi_major_axis_km;
    let z = elements.z();
    let f = eccentric_longitude_rad(elements.mean_longitude_rad, elements.k, elements.h)?;
    let u = Complex64::from_polar(1.0, f);
    let (coef_a, coef_b) = ellipse_coefficients(z);
    let pos = a * (coef_a * u + coef_b * u.conj() - z);
    // dF/dt = n / (1 − k cos F − h sin F).
    let n = elements.mean_motion_rad_per_s(mu_km3_s2);
    let f_dot = n / (1.0 - elements.k * f.cos() - elements.h * f.sin());
    let vel = a * f_dot * Complex64::i() * (coef_a * u - coef_b * u.conj());
    let rot = plane_to_reference(elements.q, elements.p);
    Ok(CartesianState {
        position_km: mat_vec(&rot, &[pos.re, pos.im, 0.0]),
        velocity_km_s: mat_vec(&rot, &[vel.re, vel.im, 0.0]),
    })
}

/// Mean longitude advanced along the unperturbed Kepler orbit by `dt_s` seconds.
pub fn kepler_advance(elements: &OsculatingElements, mu_km3_s2: f64, dt_s: f64) -> OsculatingElements {
    let mut out = *elements;
    out.mean_longitude_rad =
        crate::units::wrap_pi(elements.mean_longitude_rad + elements.mean_motion_rad_per_s(mu_km3_s2) * dt_s);
    out
}

/// Difference of two angles wrapped into (−π, π].
pub fn angle_difference_rad(a: f64, b: f64) -> f64 {
    let d = (a - b) % (2.0 * PI);
    crate::units::wrap_pi(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.7931272e7;

    #[test]
    fn circular_equatorial_orbit_has_zero_z_and_zeta() {
        let r = 150_000.0;
        let v = (MU / r).sqrt();
        let state = CartesianState {
            position_km: [0.0, r, 0.0],
            velocity_km_s: [-v, 0.0, 0.0],
        };
        let el = cartesian_to_elements(&state, MU).unwrap();
        assert!((el.semi_major_axis_km - r).abs() < 1e-9 * r);
        assert!(el.eccentricity() < 1e-14 && el.q.hypot(el.p) < 1e-15);
        assert!((el.mean_longitude_rad - PI / 2.0).abs() < 1e-14);
    }

    #[test]
    fn pericentre_and_node_are_recovered_from_classical_elements() {
        let c = ClassicalElements {
            semi_major_axis_km: 151_000.0,
            eccentricity: 0.2,
            inclination_rad: 0.4,
            longitude_of_pericentre_rad: 1.1,
            ascending_node_rad: -2.0,
            mean_longitude_rad: 0.3,
        };
        let el = OsculatingElements::from_classical(&c);
        let back = cartesian_to_elements(&elements_to_cartesian(&el, MU).unwrap(), MU)
            .unwrap()
            .to_classical();
        assert!((back.eccentricity - 0.2).abs() < 1e-13);
        assert!((back.inclination_rad - 0.4).abs() < 1e-13);
        assert!(angle_difference_rad(back.longitude_of_pericentre_rad, 1.1).abs() < 1e-12);
        assert!(angle_difference_rad(back.ascending_node_rad, -2.0).abs() < 1e-12);
        // At the ascending node the body crosses z = 0 going up: check sign convention of ζ
        // by placing the body at λ such that it is at the node (argument of latitude 0).
        let at_node = OsculatingElements::from_classical(&ClassicalElements {
            eccentricity: 0.0,
            mean_longitude_rad: -2.0,
            ..c
        });
        let s = elements_to_cartesian(&at_node, MU).unwrap();
        assert!(s.position_km[2].abs() < 1e-9 * 151_000.0 && s.velocity_km_s[2] > 0.0);
        assert!((s.position_km[1].atan2(s.position_km[0]) + 2.0).abs() < 1e-12);
    }

    #[test]
    fn hyperbolic_and_bad_inputs_are_errors() {
        let state = CartesianState {
            position_km: [1e5, 0.0, 0.0],
            velocity_km_s: [0.0, 100.0, 0.0],
        };
        assert!(matches!(
            cartesian_to_elements(&state, MU),
            Err(ElementsError::NotElliptic { .. })
        ));
        let radial = CartesianState {
            position_km: [1e5, 0.0, 0.0],
            velocity_km_s: [1.0, 0.0, 0.0],
        };
        assert_eq!(
            cartesian_to_elements(&radial, MU),
            Err(ElementsError::ZeroAngularMomentum)
        );
        let nan = CartesianState {
            position_km: [f64::NAN, 0.0, 0.0],
            velocity_km_s: [0.0, 1.0, 0.0],
        };
        assert!(matches!(
            cartesian_to_elements(&nan, MU),
            Err(ElementsError::NonFiniteState { component: "x", .. })
        ));
        let bad = OsculatingElements {
            semi_major_axis_km: 1e5,
            mean_longitude_rad: 0.0,
            k: 0.8,
            h: 0.8,
            q: 0.0,
            p: 0.0,
        };
        assert!(matches!(
            elements_to_cartesian(&bad, MU),
            Err(ElementsError::InvalidElement { .. })
        ));
        assert!(matches!(
            cartesian_to_elements(&radial, -1.0),
            Err(ElementsError::InvalidMu { .. })
        ));
    }
}
