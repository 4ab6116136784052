//! Andoyer variables and the modified Andoyer variables of the rotation model
//! (section 3.1 of the paper).
//!
//! * classical Andoyer angles (l, g, h) and momenta (L, G, H), with the two
//!   auxiliary angles J (L = G cos J) and K (H = G cos K);
//! * the modified canonical set (p, P, r, R, ξ_q, η_q) of `equ:modified`;
//! * the elementary rotations R1, R3 (`equ:r1`, `equ:r3`), the inertial → body
//!   matrix of `equ:passage` and the long axis f1 of `equ:f1`;
//! * the body-frame angular momentum and angular velocity (used by the oracle).
//!
//! Momenta are expressed in units of n C (n: the normalising mean motion, C:
//! the polar moment of inertia), so that P = G/(nC) is dimensionless and close
//! to 1 for a synchronous rotator; the same unit is used for L, G, H here.
//!
//! The inertial → body matrix is also given as a function of the modified
//! variables written without any angle l or J (see [`inertial_to_body_matrix`]):
//! it stays smooth at zero wobble (ξ_q = η_q = 0), where l is undefined, so
//! that it can be differentiated there by forward-mode automatic differentiation.

use nalgebra::Matrix3;
use num_dual::DualNum;

/// Scalar types accepted by the generic functions of the rotation model:
/// `f64` and the dual numbers of `num-dual` built on `f64`.
pub trait AdScalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> AdScalar for T {}

/// A 3×3 matrix stored by rows, generic over the scalar (so that dual numbers can flow through it).
pub type Mat3<T> = [[T; 3]; 3];

/// Errors raised when a set of (modified) Andoyer variables does not describe a rotation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AndoyerError {
    /// A variable is NaN or infinite.
    #[error("Andoyer variable `{variable}` is not finite ({value})")]
    NotFinite { variable: &'static str, value: f64 },
    /// The norm of the angular momentum must be positive.
    #[error("Andoyer variable `{variable}` must be positive (the angular momentum norm), got {value}")]
    NonPositiveMomentum { variable: &'static str, value: f64 },
    /// A momentum lies outside the range allowed by the norm of the angular momentum.
    #[error("Andoyer variable `{variable}` = {value} is outside its allowed range [{lower}, {upper}]")]
    OutOfRange {
        variable: &'static str,
        value: f64,
        lower: f64,
        upper: f64,
    },
}

fn finite(variable: &'static str, value: f64) -> Result<f64, AndoyerError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AndoyerError::NotFinite { variable, value })
    }
}

/// Classical Andoyer variables: angles in radians, momenta in units of n C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AndoyerVariables {
    /// Angle l: rotation of the body about its axis f3, from the node of the body equator on the plane normal to G.
    pub l_rad: f64,
    /// Angle g: between the two nodes on the plane normal to the angular momentum.
    pub g_rad: f64,
    /// Angle h: longitude of the node of the plane normal to G on the inertial (e1, e2) plane.
    pub h_rad: f64,
    /// L = G cos J, projection of the angular momentum on the body axis f3 (units of nC).
    pub l_momentum: f64,
    /// G, norm of the angular momentum (units of nC).
    pub g_momentum: f64,
    /// H = G cos K, projection of the angular momentum on the inertial axis e3 (units of nC).
    pub h_momentum: f64,
}

impl AndoyerVariables {
    /// Builds the variables from the three angles, the norm G and the two angles J and K.
    pub fn from_angles(
        l_rad: f64,
        g_rad: f64,
        h_rad: f64,
        g_momentum: f64,
        wobble_j_rad: f64,
        obliquity_k_rad: f64,
    ) -> Result<Self, AndoyerError> {
        let v = Self {
            l_rad,
            g_rad,
            h_rad,
            l_momentum: g_momentum * wobble_j_rad.cos(),
            g_momentum,
            h_momentum: g_momentum * obliquity_k_rad.cos(),
        };
        v.validate()?;
        Ok(v)
    }

    /// Checks finiteness, G > 0, |L| ≤ G and |H| ≤ G.
    pub fn validate(&self) -> Result<(), AndoyerError> {
        finite("l", self.l_rad)?;
        finite("g", self.g_rad)?;
        finite("h", self.h_rad)?;
        finite("L", self.l_momentum)?;
        finite("H", self.h_momentum)?;
        let g = finite("G", self.g_momentum)?;
        if g <= 0.0 {
            return Err(AndoyerError::NonPositiveMomentum {
                variable: "G",
                value: g,
            });
        }
        for (variable, value) in [("L", self.l_momentum), ("H", self.h_momentum)] {
            if value.abs() > g {
                return Err(AndoyerError::OutOfRange {
                    variable,
                    value,
                    lower: -g,
                    upper: g,
                });
            }
        }
        Ok(())
    }

    /// The angle J ∈ [0, π] between the angular momentum and the body axis f3 (L = G cos J).
    pub fn wobble_j_rad(&self) -> f64 {
        (self.l_momentum / self.g_momentum).clamp(-1.0, 1.0).acos()
    }

    /// The angle K ∈ [0, π] between the angular momentum and the inertial axis e3 (H = G cos K).
    pub fn obliquity_k_rad(&self) -> f64 {
        (self.h_momentum / self.g_momentum).clamp(-1.0, 1.0).acos()
    }

    /// The modified variables of `equ:modified` (p = l + g + h, r = −h, q = −l, Q = G − L).
    pub fn to_modified(&self) -> Result<ModifiedAndoyer, AndoyerError> {
        self.validate()?;
        let q = -self.l_rad;
        let q_momentum = self.g_momentum - self.l_momentum;
        let radius = (2.0 * q_momentum).max(0.0).sqrt();
        let m = ModifiedAndoyer {
            p_rad: self.l_rad + self.g_rad + self.h_rad,
            p_momentum: self.g_momentum,
            r_rad: -self.h_rad,
            r_momentum: self.g_momentum - self.h_momentum,
            xi_q: radius * q.sin(),
            eta_q: radius * q.cos(),
        };
        Ok(m)
    }
}

/// The modified Andoyer variables of `equ:modified`, momenta in units of n C.
///
/// Canonical pairs: (p, P), (r, R), (ξ_q, η_q) with ξ_q the coordinate and η_q its momentum
/// (`equ:equhamil`). The state-vector order used everywhere is (p, P, r, R, ξ_q, η_q).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModifiedAndoyer {
    /// p = l + g + h (rad).
    pub p_rad: f64,
    /// P = G/(nC).
    pub p_momentum: f64,
    /// r = −h (rad).
    pub r_rad: f64,
    /// R = (G − H)/(nC) = P (1 − cos K).
    pub r_momentum: f64,
    /// ξ_q = √(2Q/(nC)) sin q, with q = −l and Q = G − L.
    pub xi_q: f64,
    /// η_q = √(2Q/(nC)) cos q.
    pub eta_q: f64,
}

impl ModifiedAndoyer {
    /// From a state vector ordered (p, P, r, R, ξ_q, η_q); checks the ranges.
    pub fn from_array(y: &[f64; 6]) -> Result<Self, AndoyerError> {
        let m = Self {
            p_rad: y[0],
            p_momentum: y[1],
            r_rad: y[2],
            r_momentum: y[3],
            xi_q: y[4],
            eta_q: y[5],
        };
        m.validate()?;
        Ok(m)
    }

    /// The state vector (p, P, r, R, ξ_q, η_q).
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.p_rad,
            self.p_momentum,
            self.r_rad,
            self.r_momentum,
            self.xi_q,
            self.eta_q,
        ]
    }

    /// Checks finiteness, P > 0, 0 ≤ R ≤ 2P and 0 ≤ (ξ_q² + η_q²)/2 ≤ 2P.
    pub fn validate(&self) -> Result<(), AndoyerError> {
        for (name, v) in [
            ("p", self.p_rad),
            ("P", self.p_momentum),
            ("r", self.r_rad),
            ("R", self.r_momentum),
            ("xi_q", self.xi_q),
            ("eta_q", self.eta_q),
        ] {
            finite(name, v)?;
        }
        let p = self.p_momentum;
        if p <= 0.0 {
            return Err(AndoyerError::NonPositiveMomentum {
                variable: "P",
                value: p,
            });
        }
        if !(0.0..=2.0 * p).contains(&self.r_momentum) {
            return Err(AndoyerError::OutOfRange {
                variable: "R",
                value: self.r_momentum,
                lower: 0.0,
                upper: 2.0 * p,
            });
        }
        let q_momentum = self.wobble_momentum();
        if q_momentum > 2.0 * p {
            return Err(AndoyerError::OutOfRange {
                variable: "(xi_q^2 + eta_q^2)/2",
                value: q_momentum,
                lower: 0.0,
                upper: 2.0 * p,
            });
        }
        Ok(())
    }

    /// Q/(nC) = (ξ_q² + η_q²)/2 = P (1 − cos J).
    pub fn wobble_momentum(&self) -> f64 {
        0.5 * (self.xi_q * self.xi_q + self.eta_q * self.eta_q)
    }

    /// The wobble angle J ∈ [0, π].
    pub fn wobble_j_rad(&self) -> f64 {
        (1.0 - self.wobble_momentum() / self.p_momentum)
            .clamp(-1.0, 1.0)
            .acos()
    }

    /// The angle K ∈ [0, π] between the angular momentum and e3.
    pub fn obliquity_k_rad(&self) -> f64 {
        (1.0 - self.r_momentum / self.p_momentum).clamp(-1.0, 1.0).acos()
    }

    /// Back to the classical variables. At zero wobble, where l is undefined, l = 0 is returned.
    pub fn to_classical(&self) -> Result<AndoyerVariables, AndoyerError> {
        self.validate()?;
        let q = if self.wobble_momentum() > 0.0 {
            self.xi_q.atan2(self.eta_q)
        } else {
            0.0
        };
        let l = -q;
        let h = -self.r_rad;
        let g = self.p_rad - l - h;
        Ok(AndoyerVariables {
            l_rad: l,
            g_rad: g,
            h_rad: h,
            l_momentum: self.p_momentum - self.wobble_momentum(),
            g_momentum: self.p_momentum,
            h_momentum: self.p_momentum - self.r_momentum,
        })
    }
}

/// R1(φ), rotation by φ about the first axis, Eq. `equ:r1`.
pub fn r1<T: AdScalar>(phi: T) -> Mat3<T> {
    let (s, c) = phi.sin_cos();
    let zero = T::from(0.0);
    let one = T::from(1.0);
    [[one, zero, zero], [zero, c, -s], [zero, s, c]]
}

/// R3(φ), rotation by φ about the third axis, Eq. `equ:r3`.
pub fn r3<T: AdScalar>(phi: T) -> Mat3<T> {
    let (s, c) = phi.sin_cos();
    let zero = T::from(0.0);
    let one = T::from(1.0);
    [[c, -s, zero], [s, c, zero], [zero, zero, one]]
}

/// Product of two 3×3 matrices.
pub fn mat_mul<T: AdScalar>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut m = [[T::from(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// Matrix–vector product.
pub fn mat_vec<T: AdScalar>(a: &Mat3<T>, v: &[T; 3]) -> [T; 3] {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// Transposed matrix.
pub fn transpose<T: AdScalar>(a: &Mat3<T>) -> Mat3<T> {
    let mut m = *a;
    for (i, row) in a.iter().enumerate() {
        for (j, value) in row.iter().enumerate() {
            m[j][i] = *value;
        }
    }
    m
}

/// Converts a row-stored matrix to nalgebra.
pub fn to_matrix3(a: &Mat3<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| a[i][j])
}

/// Inertial → body matrix written literally as in `equ:passage`:
/// R3(−l) R1(−J) R3(−g) R1(−K) R3(−h).
pub fn passage_matrix_classical(
    l_rad: f64,
    wobble_j_rad: f64,
    g_rad: f64,
    obliquity_k_rad: f64,
    h_rad: f64,
) -> Mat3<f64> {
    let m = mat_mul(&r3(-l_rad), &r1(-wobble_j_rad));
    let m = mat_mul(&m, &r3(-g_rad));
    let m = mat_mul(&m, &r1(-obliquity_k_rad));
    mat_mul(&m, &r3(-h_rad))
}

/// Inertial → body matrix of `equ:passage` expressed with the modified variables, state order
/// (p, P, r, R, ξ_q, η_q).
///
/// Writing g = p + q + r (q = −l, h = −r), the product of `equ:passage` regroups as
/// W · R3(−p) · V with W = R3(q) R1(−J) R3(−q) and V = R3(−r) R1(−K) R3(r). W is the rotation by
/// −J about (cos q, sin q, 0); with 1 − cos J = (ξ_q² + η_q²)/(2P) its entries are polynomials in
/// ξ_q, η_q times s = √(1/P − (ξ_q² + η_q²)/(4P²)) = sin J/√(2Q/(nC)), so no angle l is needed.
pub fn inertial_to_body_matrix<T: AdScalar>(y: &[T; 6]) -> Mat3<T> {
    let w = wobble_rotation(y[1], y[4], y[5]);
    let v = node_rotation(y[1], y[2], y[3]);
    mat_mul(&mat_mul(&w, &r3(-y[0])), &v)
}

/// W = R3(q) R1(−J) R3(−q) in terms of P, ξ_q, η_q (see [`inertial_to_body_matrix`]).
fn wobble_rotation<T: AdScalar>(p_momentum: T, xi: T, eta: T) -> Mat3<T> {
    let one = T::from(1.0);
    let inv_2p = (p_momentum * 2.0).recip();
    let radius2 = xi * xi + eta * eta;
    let s = (p_momentum.recip() - radius2 * inv_2p * inv_2p).sqrt();
    [
        [one - xi * xi * inv_2p, xi * eta * inv_2p, -xi * s],
        [xi * eta * inv_2p, one - eta * eta * inv_2p, eta * s],
        [xi * s, -eta * s, one - radius2 * inv_2p],
    ]
}

/// V = R3(−r) R1(−K) R3(r): rotation by −K about (cos r, −sin r, 0), with cos K = 1 − R/P.
fn node_rotation<T: AdScalar>(p_momentum: T, r: T, r_momentum: T) -> Mat3<T> {
    let one_minus_cos_k = r_momentum / p_momentum;
    let cos_k = T::from(1.0) - one_minus_cos_k;
    let sin_k = (one_minus_cos_k * (T::from(2.0) - one_minus_cos_k)).sqrt();
    let (sin_r, cos_r) = r.sin_cos();
    [
        [
            cos_k + one_minus_cos_k * cos_r * cos_r,
            -one_minus_cos_k * cos_r * sin_r,
            sin_k * sin_r,
        ],
        [
            -one_minus_cos_k * sin_r * cos_r,
            cos_k + one_minus_cos_k * sin_r * sin_r,
            sin_k * cos_r,
        ],
        [-sin_k * sin_r, -sin_k * cos_r, cos_k],
    ]
}

/// The long axis f1 in the inertial frame, transcribed from `equ:f1`
/// (arguments: p, r, l, J, K in radians).
pub fn long_axis_equ_f1(
    p_rad: f64,
    r_rad: f64,
    l_rad: f64,
    wobble_j_rad: f64,
    obliquity_k_rad: f64,
) -> [f64; 3] {
    let (sr, cr) = r_rad.sin_cos();
    let (sl, cl) = l_rad.sin_cos();
    let (sj, cj) = wobble_j_rad.sin_cos();
    let (sk, ck) = obliquity_k_rad.sin_cos();
    let (sg, cg) = (p_rad + r_rad - l_rad).sin_cos();
    let first = cg * cl - sg * cj * sl;
    let second = ck * (sg * cl + cg * cj * sl) - sk * sj * sl;
    [
        cr * first + sr * second,
        -sr * first + cr * second,
        sk * (sg * cl + cg * cj * sl) + ck * sj * sl,
    ]
}

/// The long axis f1 in the inertial frame from the modified variables: first column of the
/// transpose of the `equ:passage` matrix (first row of that matrix).
pub fn long_axis_inertial(state: &ModifiedAndoyer) -> [f64; 3] {
    let m = inertial_to_body_matrix(&state.to_array());
    m[0]
}

/// Principal moments of inertia relative to C (A ≤ B ≤ C), with γ1, γ2 of `equ:gama1`, `equ:gama2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaRatios {
    /// A/C.
    pub a_over_c: f64,
    /// B/C.
    pub b_over_c: f64,
}

/// Errors on the moments of inertia.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InertiaError {
    /// The ratios violate the ordering or the triangle inequality.
    #[error("moments of inertia must satisfy 0 < A ≤ B ≤ C and A + B ≥ C (equ:inertie), got A/C = {a_over_c}, B/C = {b_over_c}")]
    Invalid { a_over_c: f64, b_over_c: f64 },
}

impl InertiaRatios {
    /// From A/C and B/C, checking 0 < A ≤ B ≤ C and the triangle inequality.
    pub fn new(a_over_c: f64, b_over_c: f64) -> Result<Self, InertiaError> {
        let ok = a_over_c.is_finite()
            && b_over_c.is_finite()
            && a_over_c > 0.0
            && a_over_c <= b_over_c
            && b_over_c <= 1.0
            && a_over_c + b_over_c >= 1.0;
        if ok {
            Ok(Self { a_over_c, b_over_c })
        } else {
            Err(InertiaError::Invalid { a_over_c, b_over_c })
        }
    }

    /// From the parameters of a satellite (`tab:param`).
    pub fn from_satellite(sat: &crate::params::Satellite) -> Result<Self, InertiaError> {
        Self::new(sat.a_over_mr2 / sat.c_over_mr2, sat.b_over_mr2 / sat.c_over_mr2)
    }

    /// γ1 = (2C − A − B)/(2C), Eq. `equ:gama1`.
    pub fn gamma1(&self) -> f64 {
        (2.0 - self.a_over_c - self.b_over_c) / 2.0
    }

    /// γ2 = (B − A)/(2C), Eq. `equ:gama2`.
    pub fn gamma2(&self) -> f64 {
        (self.b_over_c - self.a_over_c) / 2.0
    }
}

/// Angular momentum in the body frame, in units of nC: G (sin J sin l, sin J cos l, cos J),
/// obtained by applying the `equ:passage` matrix to the inertial vector.
pub fn angular_momentum_body(state: &ModifiedAndoyer) -> [f64; 3] {
    let m = inertial_to_body_matrix(&state.to_array());
    mat_vec(&m, &angular_momentum_inertial(state))
}

/// Angular momentum in the inertial frame, in units of nC: G (sin K sin h, −sin K cos h, cos K).
pub fn angular_momentum_inertial(state: &ModifiedAndoyer) -> [f64; 3] {
    let p = state.p_momentum;
    let k = state.obliquity_k_rad();
    let h = -state.r_rad;
    [p * k.sin() * h.sin(), -p * k.sin() * h.cos(), p * k.cos()]
}

/// Angular velocity in the body frame (rad per time unit of `normalising_mean_motion`):
/// ω_i = G_i / I_i, i.e. n (P_1 C/A, P_2 C/B, P_3) with P_i the body components of G/(nC).
pub fn angular_velocity_body(
    state: &ModifiedAndoyer,
    inertia: &InertiaRatios,
    normalising_mean_motion: f64,
) -> [f64; 3] {
    let g = angular_momentum_body(state);
    [
        normalising_mean_motion * g[0] / inertia.a_over_c,
        normalising_mean_motion * g[1] / inertia.b_over_c,
        normalising_mean_motion * g[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_states() -> Vec<AndoyerVariables> {
        // Deterministic pseudo-random angles, generic (non-degenerate) J and K.
        let mut out = Vec::new();
        let mut x = 0.123_456_789_f64;
        let mut next = || {
            x = (x * 9301.0 + 0.2113).fract();
            x
        };
        for _ in 0..20 {
            let l = 6.0 * next() - 3.0;
            let g = 6.0 * next() - 3.0;
            let h = 6.0 * next() - 3.0;
            let big_g = 0.5 + next();
            let j = 0.05 + 2.9 * next();
            let k = 0.05 + 2.9 * next();
            out.push(AndoyerVariables::from_angles(l, g, h, big_g, j, k).unwrap());
        }
        out
    }

    fn wrap(a: f64) -> f64 {
        crate::units::wrap_pi(a)
    }

    #[test]
    fn classical_modified_round_trip() {
        for v in sample_states() {
            let m = v.to_modified().unwrap();
            let back = m.to_classical().unwrap();
            assert!(wrap(back.l_rad - v.l_rad).abs() < 1e-12);
            assert!(wrap(back.g_rad - v.g_rad).abs() < 1e-12);
            assert!(wrap(back.h_rad - v.h_rad).abs() < 1e-12);
            assert!((back.l_momentum - v.l_momentum).abs() < 1e-12);
            assert!((back.g_momentum - v.g_momentum).abs() < 1e-15);
            assert!((back.h_momentum - v.h_momentum).abs() < 1e-12);
            // R = P(1 − cos K) and Q = P(1 − cos J), as stated under equ:modified.
            assert!((m.r_momentum - m.p_momentum * (1.0 - v.obliquity_k_rad().cos())).abs() < 1e-12);
            assert!((m.wobble_momentum() - m.p_momentum * (1.0 - v.wobble_j_rad().cos())).abs() < 1e-12);
            let again = ModifiedAndoyer::from_array(&m.to_array()).unwrap();
            assert_eq!(again, m);
        }
    }

    #[test]
    fn modified_matrix_equals_literal_equ_passage() {
        for v in sample_states() {
            let m = v.to_modified().unwrap();
            let smooth = inertial_to_body_matrix(&m.to_array());
            let literal =
                passage_matrix_classical(v.l_rad, v.wobble_j_rad(), v.g_rad, v.obliquity_k_rad(), v.h_rad);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((smooth[i][j] - literal[i][j]).abs() < 1e-12, "entry {i}{j}");
                }
            }
            // orthogonal with determinant +1
            let mm = to_matrix3(&smooth);
            assert!((mm * mm.transpose() - Matrix3::identity()).norm() < 1e-12);
            assert!((mm.determinant() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn equ_f1_is_first_column_of_transposed_passage() {
        for v in sample_states() {
            let m = v.to_modified().unwrap();
            let printed = long_axis_equ_f1(m.p_rad, m.r_rad, v.l_rad, v.wobble_j_rad(), v.obliquity_k_rad());
            let literal =
                passage_matrix_classical(v.l_rad, v.wobble_j_rad(), v.g_rad, v.obliquity_k_rad(), v.h_rad);
            let column = transpose(&literal);
            for i in 0..3 {
                assert!(
                    (printed[i] - column[i][0]).abs() < 1e-12,
                    "component {i}: {} vs {}",
                    printed[i],
                    column[i][0]
                );
            }
        }
    }

    #[test]
    fn angular_momentum_has_andoyer_projections() {
        for v in sample_states() {
            let m = v.to_modified().unwrap();
            let body = angular_momentum_body(&m);
            let (sj, cj) = v.wobble_j_rad().sin_cos();
            let (sl, cl) = v.l_rad.sin_cos();
            let g = v.g_momentum;
            let expected = [g * sj * sl, g * sj * cl, g * cj];
            for i in 0..3 {
                assert!((body[i] - expected[i]).abs() < 1e-12);
            }
            // L is the projection on f3, H the projection on e3.
            assert!((body[2] - v.l_momentum).abs() < 1e-12);
            assert!((angular_momentum_inertial(&m)[2] - v.h_momentum).abs() < 1e-12);
        }
    }

    #[test]
    fn out_of_range_variables_are_rejected_by_name() {
        let bad = ModifiedAndoyer::from_array(&[0.0, 1.0, 0.0, 2.5, 0.0, 0.0]).unwrap_err();
        assert!(matches!(bad, AndoyerError::OutOfRange { variable: "R", .. }));
        let bad = ModifiedAndoyer::from_array(&[0.0, -1.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(matches!(
            bad,
            AndoyerError::NonPositiveMomentum { variable: "P", .. }
        ));
        let bad = ModifiedAndoyer::from_array(&[f64::NAN, 1.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(matches!(bad, AndoyerError::NotFinite { variable: "p", .. }));
        assert!(InertiaRatios::new(0.9, 0.8).is_err());
    }
}
