//! Built-in N-body model: Saturn (oblate: J2, J4, J6), Janus and Epimetheus, integrated
//! in a Saturn-centred frame (Saturn's equator as xy-plane) with a 15th-order Gauss–Radau
//! collocation scheme. This replaces the JPL HORIZONS orbits that the paper interpolates
//! (§2.3, "Using the ephemerides in the numerical computations").
//!
//! # Forces
//!
//! Saturn's exterior potential per unit mass (positive convention), reference radius R =
//! equatorial radius, s = z/r:
//!
//! U(r) = GM/r · [1 − Σₙ Jₙ (R/r)ⁿ Pₙ(s)],  n = 2, 4, 6,
//!
//! whose gradient is, for each zonal term,
//!
//! ∇Uₙ = GM Jₙ Rⁿ / r^{n+2} · [((n+1) Pₙ(s) + s Pₙ′(s)) r̂ − Pₙ′(s) ẑ].
//!
//! Write g(r) = ∇U(r) for the field of Saturn at a point r relative to Saturn's centre.
//! In an inertial frame satellite i feels g(rᵢ) plus the attraction of the other satellite,
//! and by action–reaction Saturn feels −Σᵢ (mᵢ/M) g(rᵢ): the satellites pull on Saturn's
//! oblate figure exactly as hard as it pulls on them (the torque on Saturn's figure is
//! neglected; its spin axis is held fixed along z). Subtracting Saturn's acceleration gives
//! the Saturn-centred equations (the indirect terms are the last two):
//!
//! r̈ᵢ = (1 + mᵢ/M) g(rᵢ) + G mⱼ (rⱼ − rᵢ)/|rⱼ − rᵢ|³ + (mⱼ/M) g(rⱼ),  j ≠ i.
//!
//! With the monopole alone this reduces to the familiar −G(M + mᵢ) rᵢ/rᵢ³ − G mⱼ rⱼ/rⱼ³;
//! the J-terms add the reaction of Saturn's oblate field. These equations derive from the
//! barycentric Lagrangian ½ Σ m V² + Σᵢ mᵢ U(rᵢ) + G m₁ m₂/r₁₂, so the barycentric energy
//! ([`SaturnSystemModel::barycentric_energy`]) and, Saturn's field being axisymmetric, the
//! z-component of the total angular momentum
//! ([`SaturnSystemModel::barycentric_angular_momentum_z`]) are exact invariants.
//!
//! Distant perturbers (Mimas … Iapetus and the Sun of `tab:lapla`) enter, when switched on
//! (`[ephemeris_model] perturber_rings`, the default), as their secular field: each is averaged into a ring
//! on its orbit ([`super::rings`]). The ring field is added to Saturn's g(r) above (the rings
//! are centred on Saturn), so the same indirect terms and the same invariants hold, with the
//! rings' potential in the energy.
//!
//! # Integrator
//!
//! [`GaussRadau15`] is an implicit Runge–Kutta–Nyström collocation method for ẍ = f(t, x):
//! the acceleration over a step is the degree-7 polynomial through its values at the eight
//! Gauss–Radau nodes of [0, 1] (0 included), integrated twice exactly. All coefficients are
//! computed at construction from the nodes (roots of P₇ + P₈) by Gauss–Legendre quadrature
//! of the Lagrange basis, in double-double arithmetic. The implicit node equations are
//! solved by Gauss–Seidel fixed-point sweeps started from the previous step's polynomial,
//! either until round-off convergence or, with [`Propagator::with_sweep_tolerance`], until a
//! sweep changes the node accelerations by less than a given fraction (the ephemeris default,
//! 1e-9: 2 sweeps per step at the 30-min step, 1 at 15 min); state updates use compensated
//! (Kahan) summation to keep round-off growth low over millions of steps.
//!
//! Cost: the force ([`SaturnSystemModel::accelerations`]) is about half of the run time; the
//! zonal fields of both satellites are evaluated in one lane-wise pass
//! ([`ZonalGravity::acceleration_pair_km_s2`]) that the compiler maps onto two-lane SIMD. The
//! perturber rings add a polynomial of ten terms per point, also for both points in one pass
//! and inlined into the force (not inlined, the call cost 50 % of the run time; inlined, the
//! rings add 24 %).
//!
//! Round-off behaviour (measured, see `tests/ephemeris.rs`): the energy error is not a pure
//! random walk but a slow linear drift whose rate is proportional to the step, about
//! 2e-17 (n h)² per step (n the mean motion), of either sign depending on the node family.
//! Forming τⱼh and h² exactly removed about a third of it; double-double weights, more
//! sweeps, Jacobi instead of Gauss–Seidel sweeps, a double-double force or compensated
//! stage positions did not change it. Its origin is not identified. It amounts to a relative
//! energy drift of ≈ 6e-13 per century at a 15-min step and ≈ 1.2e-12 at the default 30-min
//! step.

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

use super::rings::{RingError, RingField};
use crate::elements::{elements_to_cartesian, CartesianState, ElementsError, OsculatingElements};
use crate::numerics::roots::{bisect_infallible, Bracket, FULL_PRECISION_HALVINGS};
use crate::numerics::sums::kahan_add;
use crate::params::{Body, Parameters};

/// Number of Gauss–Radau nodes (including τ = 0).
const RADAU_NODES: usize = 8;
/// Maximum number of fixed-point iterations per step.
const MAX_ITERATIONS: usize = 30;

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

/// Saturn's axisymmetric gravity field: monopole plus zonal harmonics J2, J4, J6.
#[derive(Debug, Clone, PartialEq)]
pub struct ZonalGravity {
    /// GM of Saturn (km³/s²).
    pub gm_km3_s2: f64,
    /// Reference (equatorial) radius of the harmonics (km).
    pub reference_radius_km: f64,
    /// J2, J4, J6 (unnormalised, positive J2 for an oblate planet).
    pub j2_j4_j6: [f64; 3],
}

impl ZonalGravity {
    /// Legendre polynomials P0..P6 and their derivatives at s.
    fn legendre(s: f64) -> ([f64; 7], [f64; 7]) {
        let mut p = [0.0; 7];
        let mut dp = [0.0; 7];
        p[0] = 1.0;
        p[1] = s;
        dp[1] = 1.0;
        for n in 1..6 {
            let nf = n as f64;
            p[n + 1] = ((2.0 * nf + 1.0) * s * p[n] - nf * p[n - 1]) / (nf + 1.0);
            dp[n + 1] = (nf + 1.0) * p[n] + s * dp[n];
        }
        (p, dp)
    }

    /// Field g = ∇U (km/s²) at a point `r_km` relative to Saturn's centre.
    ///
    /// Uses the explicit polynomials of P2, P4, P6 in s = z/r: with Rₙ = (n+1)Pₙ + sPₙ′,
    /// g = GM/r² [(−1 + Σ Jₙ ρⁿ Rₙ) r̂ − (Σ Jₙ ρⁿ Pₙ′) ẑ], ρ = R/r.
    pub fn acceleration_km_s2(&self, r_km: &[f64; 3]) -> [f64; 3] {
        let r2 = r_km[0] * r_km[0] + r_km[1] * r_km[1] + r_km[2] * r_km[2];
        let inv_r2 = 1.0 / r2;
        let inv_r = inv_r2.sqrt();
        let s = r_km[2] * inv_r;
        let s2 = s * s;
        let rho2 = self.reference_radius_km * self.reference_radius_km * inv_r2;
        let [j2, j4, j6] = self.j2_j4_j6;
        let c2 = j2 * rho2;
        let c4 = j4 * rho2 * rho2;
        let c6 = j6 * rho2 * rho2 * rho2;
        // Rₙ(s) = (n+1)Pₙ + sPₙ′ and Pₙ′(s)/s, as polynomials in s².
        let radial_2 = 7.5 * s2 - 1.5;
        let radial_4 = (39.375 * s2 - 26.25) * s2 + 1.875;
        let radial_6 = ((187.6875 * s2 - 216.5625) * s2 + 59.0625) * s2 - 2.1875;
        let dp_2 = 3.0;
        let dp_4 = 17.5 * s2 - 7.5;
        let dp_6 = (86.625 * s2 - 78.75) * s2 + 13.125;
        let radial = -1.0 + (c2 * radial_2 + (c4 * radial_4 + c6 * radial_6));
        let along_z = -s * (c2 * dp_2 + c4 * dp_4 + c6 * dp_6);
        let scale = self.gm_km3_s2 * inv_r2;
        let radial_over_r = scale * radial * inv_r;
        [
            radial_over_r * r_km[0],
            radial_over_r * r_km[1],
            radial_over_r * r_km[2] + scale * along_z,
        ]
    }

    /// [`ZonalGravity::acceleration_km_s2`] at two points at once, with the same operations
    /// in the same order (bit-identical results), written lane by lane so that the compiler
    /// can evaluate both points in two-lane SIMD registers (one division and one square root
    /// for both).
    pub fn acceleration_pair_km_s2(&self, r_km: &[[f64; 3]; 2]) -> [[f64; 3]; 2] {
        let (mut inv_r2, mut inv_r, mut s, mut s2, mut rho2) =
            ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        let radius2 = self.reference_radius_km * self.reference_radius_km;
        for k in 0..2 {
            let r2 = r_km[k][0] * r_km[k][0] + r_km[k][1] * r_km[k][1] + r_km[k][2] * r_km[k][2];
            inv_r2[k] = 1.0 / r2;
        }
        for k in 0..2 {
            inv_r[k] = inv_r2[k].sqrt();
            rho2[k] = radius2 * inv_r2[k];
        }
        for k in 0..2 {
            s[k] = r_km[k][2] * inv_r[k];
            s2[k] = s[k] * s[k];
        }
        let [j2, j4, j6] = self.j2_j4_j6;
        let mut out = [[0.0; 3]; 2];
        for k in 0..2 {
            let c2 = j2 * rho2[k];
            let c4 = j4 * rho2[k] * rho2[k];
            let c6 = j6 * rho2[k] * rho2[k] * rho2[k];
            let radial_2 = 7.5 * s2[k] - 1.5;
            let radial_4 = (39.375 * s2[k] - 26.25) * s2[k] + 1.875;
            let radial_6 = ((187.6875 * s2[k] - 216.5625) * s2[k] + 59.0625) * s2[k] - 2.1875;
            let dp_4 = 17.5 * s2[k] - 7.5;
            let dp_6 = (86.625 * s2[k] - 78.75) * s2[k] + 13.125;
            let radial = -1.0 + (c2 * radial_2 + (c4 * radial_4 + c6 * radial_6));
            let along_z = -s[k] * (c2 * 3.0 + c4 * dp_4 + c6 * dp_6);
            let scale = self.gm_km3_s2 * inv_r2[k];
            let radial_over_r = scale * radial * inv_r[k];
            out[k] = [
                radial_over_r * r_km[k][0],
                radial_over_r * r_km[k][1],
                radial_over_r * r_km[k][2] + scale * along_z,
            ];
        }
        out
    }

    /// Field by the Legendre recurrence (reference implementation for tests).
    pub fn acceleration_by_recurrence_km_s2(&self, r_km: &[f64; 3]) -> [f64; 3] {
        let r2 = r_km[0] * r_km[0] + r_km[1] * r_km[1] + r_km[2] * r_km[2];
        let r = r2.sqrt();
        let inv_r = 1.0 / r;
        let s = r_km[2] * inv_r;
        let (p, dp) = Self::legendre(s);
        let rho = self.reference_radius_km * inv_r;
        let rho2 = rho * rho;
        let mut radial = -1.0;
        let mut along_z = 0.0;
        let mut rho_n = rho2;
        for (idx, &jn) in self.j2_j4_j6.iter().enumerate() {
            let n = 2 * (idx + 1);
            let nf = n as f64;
            radial += jn * rho_n * ((nf + 1.0) * p[n] + s * dp[n]);
            along_z -= jn * rho_n * dp[n];
            rho_n *= rho2;
        }
        let scale = self.gm_km3_s2 * inv_r * inv_r;
        let radial_over_r = scale * radial * inv_r;
        [
            radial_over_r * r_km[0],
            radial_over_r * r_km[1],
            radial_over_r * r_km[2] + scale * along_z,
        ]
    }

    /// Potential U (km²/s², positive convention) at `r_km`.
    pub fn potential_km2_s2(&self, r_km: &[f64; 3]) -> f64 {
        let r = (r_km[0] * r_km[0] + r_km[1] * r_km[1] + r_km[2] * r_km[2]).sqrt();
        let s = r_km[2] / r;
        let (p, _) = Self::legendre(s);
        let rho2 = (self.reference_radius_km / r).powi(2);
        let mut sum = 0.0;
        let mut rho_n = rho2;
        for (idx, &jn) in self.j2_j4_j6.iter().enumerate() {
            sum += jn * rho_n * p[2 * (idx + 1)];
            rho_n *= rho2;
        }
        self.gm_km3_s2 / r * (1.0 - sum)
    }
}

/// Saturn + Janus + Epimetheus, Saturn-centred (positions: Janus xyz then Epimetheus xyz).
#[derive(Debug, Clone, PartialEq)]
pub struct SaturnSystemModel {
    /// Saturn's field.
    pub saturn: ZonalGravity,
    /// G m of Janus and Epimetheus (km³/s²), in [`Body::BOTH`] order.
    pub satellite_gm_km3_s2: [f64; 2],
    /// Secular field of the distant perturbers, if switched on.
    pub rings: Option<RingField>,
}

impl SaturnSystemModel {
    /// The model with the paper's inputs (`tab:param`: Saturn GM, R_eq, J2; J4, J6; satellite
    /// GMs), and the perturber rings of `tab:lapla` when `[ephemeris_model] perturber_rings`.
    pub fn from_parameters(params: &Parameters) -> Result<Self, NbodyError> {
        let s = &params.saturn;
        let model = Self::new(
            ZonalGravity {
                gm_km3_s2: s.gm_km3_s2,
                reference_radius_km: s.radius_equatorial_km,
                j2_j4_j6: [s.j2, s.j4, s.j6],
            },
            [params.janus.gm_km3_s2, params.epimetheus.gm_km3_s2],
        )?;
        Ok(if params.ephemeris_model.perturber_rings {
            model.with_rings(RingField::from_perturbers(&params.laplace.perturber)?)
        } else {
            model
        })
    }

    /// The same model with the secular field of perturber rings added.
    pub fn with_rings(self, rings: RingField) -> Self {
        SaturnSystemModel {
            rings: Some(rings),
            ..self
        }
    }

    /// The field of Saturn (and of the rings, when present) at a Saturn-centred point (km/s²).
    pub fn central_field_km_s2(&self, r_km: &[f64; 3]) -> [f64; 3] {
        let mut g = self.saturn.acceleration_km_s2(r_km);
        if let Some(rings) = &self.rings {
            let extra = rings.acceleration_km_s2(r_km);
            for c in 0..3 {
                g[c] += extra[c];
            }
        }
        g
    }

    /// Potential (positive convention, km²/s²) of Saturn and of the rings at a point.
    fn central_potential_km2_s2(&self, r_km: &[f64; 3]) -> f64 {
        self.saturn.potential_km2_s2(r_km)
            - self
                .rings
                .as_ref()
                .map_or(0.0, |rings| rings.potential_km2_s2(r_km))
    }

    /// A model from explicit values, validated.
    pub fn new(saturn: ZonalGravity, satellite_gm_km3_s2: [f64; 2]) -> Result<Self, NbodyError> {
        let check = |parameter, value: f64, ok: bool, reason| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(NbodyError::InvalidParameter {
                    parameter,
                    value,
                    reason,
                })
            }
        };
        check(
            "saturn.gm_km3_s2",
            saturn.gm_km3_s2,
            saturn.gm_km3_s2 > 0.0,
            "must be positive",
        )?;
        check(
            "saturn.radius_equatorial_km",
            saturn.reference_radius_km,
            saturn.reference_radius_km > 0.0,
            "must be positive",
        )?;
        for (name, value) in ["saturn.j2", "saturn.j4", "saturn.j6"]
            .into_iter()
            .zip(saturn.j2_j4_j6)
        {
            check(name, value, true, "must be finite")?;
        }
        for (name, value) in ["janus.gm_km3_s2", "epimetheus.gm_km3_s2"]
            .into_iter()
            .zip(satellite_gm_km3_s2)
        {
            check(name, value, value >= 0.0, "must be non-negative")?;
        }
        Ok(SaturnSystemModel {
            saturn,
            satellite_gm_km3_s2,
            rings: None,
        })
    }

    /// μ = G(M♄ + m) of the two-body problem of one satellite, for osculating elements.
    pub fn two_body_mu_km3_s2(&self, body: Body) -> f64 {
        self.saturn.gm_km3_s2 + self.satellite_gm_km3_s2[body_index(body)]
    }

    /// Saturn-centred accelerations (km/s²) of both satellites; see the module header.
    pub fn accelerations(&self, positions_km: &[f64; 6]) -> [f64; 6] {
        let r1 = [positions_km[0], positions_km[1], positions_km[2]];
        let r2 = [positions_km[3], positions_km[4], positions_km[5]];
        let [mut g1, mut g2] = self.saturn.acceleration_pair_km_s2(&[r1, r2]);
        if let Some(rings) = &self.rings {
            let [e1, e2] = rings.acceleration_pair_km_s2(&[r1, r2]);
            for c in 0..3 {
                g1[c] += e1[c];
                g2[c] += e2[c];
            }
        }
        let [gm1, gm2] = self.satellite_gm_km3_s2;
        let ratio1 = gm1 / self.saturn.gm_km3_s2;
        let ratio2 = gm2 / self.saturn.gm_km3_s2;
        let d = [r2[0] - r1[0], r2[1] - r1[1], r2[2] - r1[2]];
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let inv_d3 = 1.0 / (d2 * d2.sqrt());
        let mut out = [0.0; 6];
        for c in 0..3 {
            out[c] = (1.0 + ratio1) * g1[c] + ratio2 * g2[c] + gm2 * d[c] * inv_d3;
            out[c + 3] = (1.0 + ratio2) * g2[c] + ratio1 * g1[c] - gm1 * d[c] * inv_d3;
        }
        out
    }

    /// Barycentric positions and velocities of Saturn, Janus, Epimetheus from Saturn-centred ones.
    fn barycentric(&self, state: &[f64; 12]) -> [[f64; 6]; 3] {
        let [gm1, gm2] = self.satellite_gm_km3_s2;
        let total = self.saturn.gm_km3_s2 + gm1 + gm2;
        let mut saturn = [0.0; 6];
        for c in 0..6 {
            saturn[c] = -(gm1 * state[c] + gm2 * state[6 + c]) / total;
        }
        let mut janus = [0.0; 6];
        let mut epimetheus = [0.0; 6];
        for c in 0..6 {
            janus[c] = state[c] + saturn[c];
            epimetheus[c] = state[6 + c] + saturn[c];
        }
        [saturn, janus, epimetheus]
    }

    /// G × total energy (km⁵/s⁴) of the three bodies in the barycentric frame, including
    /// Saturn's J-field potential and the mutual potential; `state` is the 12-component
    /// Saturn-centred state (Janus r, v; Epimetheus r, v).
    pub fn barycentric_energy(&self, state: &[f64; 12]) -> f64 {
        let bary = self.barycentric(state);
        let gms = [
            self.saturn.gm_km3_s2,
            self.satellite_gm_km3_s2[0],
            self.satellite_gm_km3_s2[1],
        ];
        let mut kinetic = 0.0;
        for (body, gm) in bary.iter().zip(gms) {
            kinetic += 0.5 * gm * (body[3] * body[3] + body[4] * body[4] + body[5] * body[5]);
        }
        let r1 = [state[0], state[1], state[2]];
        let r2 = [state[6], state[7], state[8]];
        let d = ((r2[0] - r1[0]).powi(2) + (r2[1] - r1[1]).powi(2) + (r2[2] - r1[2]).powi(2)).sqrt();
        let potential = -gms[1] * self.central_potential_km2_s2(&r1)
            - gms[2] * self.central_potential_km2_s2(&r2)
            - gms[1] * gms[2] / d;
        kinetic + potential
    }

    /// G × z-component of the total barycentric angular momentum (km⁵/s³).
    pub fn barycentric_angular_momentum_z(&self, state: &[f64; 12]) -> f64 {
        let bary = self.barycentric(state);
        let gms = [
            self.saturn.gm_km3_s2,
            self.satellite_gm_km3_s2[0],
            self.satellite_gm_km3_s2[1],
        ];
        bary.iter()
            .zip(gms)
            .map(|(b, gm)| gm * (b[0] * b[4] - b[1] * b[3]))
            .sum()
    }

    /// The 12-component Saturn-centred state of two bodies given by osculating elements
    /// (each with its own μ = G(M♄ + m)).
    pub fn state_from_elements(
        &self,
        janus: &OsculatingElements,
        epimetheus: &OsculatingElements,
    ) -> Result<[f64; 12], NbodyError> {
        let mut out = [0.0; 12];
        for (i, (body, el)) in Body::BOTH.into_iter().zip([janus, epimetheus]).enumerate() {
            let s = elements_to_cartesian(el, self.two_body_mu_km3_s2(body)).map_err(|source| {
                NbodyError::Elements {
                    body: body.name(),
                    source,
                }
            })?;
            out[6 * i..6 * i + 3].copy_from_slice(&s.position_km);
            out[6 * i + 3..6 * i + 6].copy_from_slice(&s.velocity_km_s);
        }
        Ok(out)
    }
}

impl AccelerationModel<6> for SaturnSystemModel {
    fn acceleration(&self, _time_s: f64, position: &[f64; 6]) -> [f64; 6] {
        self.accelerations(position)
    }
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
    /// Low parts of the nodes (see [`Propagator::step`] on why node times are kept exact).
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

/// Minimal double-double arithmetic (≈ 32 significant digits) for the scheme coefficients.
mod double_double {
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// hi + lo with |lo| ≤ ulp(hi)/2.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Dd {
        pub hi: f64,
        pub lo: f64,
    }

    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    fn quick_two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        Dd {
            hi: s,
            lo: b - (s - a),
        }
    }

    impl Dd {
        pub fn new(x: f64) -> Self {
            Dd { hi: x, lo: 0.0 }
        }
        pub fn to_f64(self) -> f64 {
            self.hi + self.lo
        }
    }

    impl Add for Dd {
        type Output = Dd;
        fn add(self, b: Dd) -> Dd {
            let (s, e) = two_sum(self.hi, b.hi);
            let (t, f) = two_sum(self.lo, b.lo);
            let r = quick_two_sum(s, e + t);
            quick_two_sum(r.hi, r.lo + f)
        }
    }
    impl Neg for Dd {
        type Output = Dd;
        fn neg(self) -> Dd {
            Dd {
                hi: -self.hi,
                lo: -self.lo,
            }
        }
    }
    impl Sub for Dd {
        type Output = Dd;
        fn sub(self, b: Dd) -> Dd {
            self + (-b)
        }
    }
    impl Mul for Dd {
        type Output = Dd;
        fn mul(self, b: Dd) -> Dd {
            let p = self.hi * b.hi;
            let e = self.hi.mul_add(b.hi, -p);
            quick_two_sum(p, e + (self.hi * b.lo + self.lo * b.hi))
        }
    }
    impl Div for Dd {
        type Output = Dd;
        fn div(self, b: Dd) -> Dd {
            let q1 = self.hi / b.hi;
            let r = self - b * Dd::new(q1);
            let q2 = r.hi / b.hi;
            let r = r - b * Dd::new(q2);
            let q3 = r.hi / b.hi;
            quick_two_sum(q1, q2) + Dd::new(q3)
        }
    }
}

use double_double::Dd;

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
        // Radau nodes on [−1, 1] with −1 included: −1 and the 7 roots of P7 + P8.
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
        // 8-point Gauss–Legendre rule on [0, 1]: exact for the degree ≤ 8 integrands below.
        let gauss: Vec<(Dd, Dd)> = bracketed_roots(|x| legendre_pair(8, x).0)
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
            .collect();
        let lagrange = |l: usize, t: Dd| -> Dd {
            let mut v = Dd::new(1.0);
            for m in 0..RADAU_NODES {
                if m != l {
                    v = v * (t - nodes_dd[m]) / (nodes_dd[l] - nodes_dd[m]);
                }
            }
            v
        };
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

impl Default for GaussRadau15 {
    fn default() -> Self {
        Self::new()
    }
}

/// Work counters of a propagation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PropagationStats {
    /// Steps taken.
    pub steps: u64,
    /// Force evaluations.
    pub force_evaluations: u64,
    /// Fixed-point iterations (summed over steps).
    pub iterations: u64,
}

/// Fixed-step propagation of ẍ = f(t, x) with [`GaussRadau15`].
#[derive(Debug, Clone)]
pub struct Propagator<'a, M, const D: usize> {
    model: &'a M,
    scheme: &'a GaussRadau15,
    step_s: f64,
    start_time_s: f64,
    steps_done: u64,
    position: [f64; D],
    velocity: [f64; D],
    position_compensation: [f64; D],
    velocity_compensation: [f64; D],
    /// Acceleration at the current state (node 0 of the next step).
    start_acceleration: [f64; D],
    /// Node accelerations of the previous step (for the predictor).
    previous_nodes: [[f64; D]; RADAU_NODES],
    has_history: bool,
    stats: PropagationStats,
    /// Relative change of the node accelerations below which a step stops sweeping
    /// (`None`: sweep until round-off convergence).
    sweep_tolerance: Option<f64>,
}

impl<'a, M: AccelerationModel<D>, const D: usize> Propagator<'a, M, D> {
    /// Starts at `start_time_s` from (position, velocity) with a fixed step `step_s`
    /// (negative to integrate backwards).
    pub fn new(
        model: &'a M,
        scheme: &'a GaussRadau15,
        start_time_s: f64,
        position: [f64; D],
        velocity: [f64; D],
        step_s: f64,
    ) -> Result<Self, NbodyError> {
        if !(step_s.is_finite() && step_s != 0.0) {
            return Err(NbodyError::InvalidParameter {
                parameter: "step_s",
                value: step_s,
                reason: "must be finite and non-zero",
            });
        }
        let a0 = model.acceleration(start_time_s, &position);
        Ok(Propagator {
            model,
            scheme,
            step_s,
            start_time_s,
            steps_done: 0,
            position,
            velocity,
            position_compensation: [0.0; D],
            velocity_compensation: [0.0; D],
            start_acceleration: a0,
            previous_nodes: [a0; RADAU_NODES],
            has_history: false,
            stats: PropagationStats {
                force_evaluations: 1,
                ..Default::default()
            },
            sweep_tolerance: None,
        })
    }

    /// Stops the Gauss–Seidel sweeps of a step as soon as one changes the node accelerations
    /// by at most `relative_change` (relative to the largest acceleration), instead of sweeping
    /// until the change reaches round-off. Each further sweep shrinks the remaining error by
    /// about (n h)², so the error left is far below `relative_change`; whether it matters is a
    /// question of measurement (see [`crate::ephemeris::SweepPolicy`]).
    pub fn with_sweep_tolerance(mut self, relative_change: f64) -> Self {
        self.sweep_tolerance = Some(relative_change);
        self
    }

    /// Current time (s).
    pub fn time_s(&self) -> f64 {
        self.start_time_s + self.steps_done as f64 * self.step_s
    }
    /// Current position.
    pub fn position(&self) -> &[f64; D] {
        &self.position
    }
    /// Current velocity.
    pub fn velocity(&self) -> &[f64; D] {
        &self.velocity
    }
    /// Work counters so far.
    pub fn stats(&self) -> PropagationStats {
        self.stats
    }

    /// Advances by one step.
    ///
    /// The products τⱼ·h and h² are formed exactly (as f64 pairs, with fused multiply-add):
    /// a rounded τⱼ·h would put every stage position a fixed fraction of an ulp along the
    /// velocity, and a rounded h² would scale every acceleration increment by a fixed factor,
    /// both at every step with the same sign. Measured here, such fixed rounding errors
    /// produce a secular energy drift growing like the step size (≈ 2e-17 (nh)² per step).
    pub fn step(&mut self) -> Result<(), NbodyError> {
        let h = self.step_s;
        let h2 = h * h;
        let h2_low = h.mul_add(h, -h2);
        let t0 = self.time_s();
        let sc = self.scheme;
        let a0 = self.start_acceleration;
        let mut acc = [a0; RADAU_NODES];
        if self.has_history {
            let prev = &self.previous_nodes;
            for j in 1..RADAU_NODES {
                let mut guess = [0.0; D];
                for (l, pl) in prev.iter().enumerate() {
                    let w = sc.predictor_matrix[j][l];
                    for c in 0..D {
                        guess[c] += w * pl[c];
                    }
                }
                acc[j] = guess;
            }
        }
        // The compensated velocity (stored value minus its pending correction), and the
        // velocity part τⱼh·v of each node position (as high and low products), which the
        // sweeps do not change.
        let mut v = [0.0; D];
        for c in 0..D {
            v[c] = self.velocity[c] - self.velocity_compensation[c];
        }
        let mut drift_high = [[0.0; D]; RADAU_NODES];
        let mut drift_low = [[0.0; D]; RADAU_NODES];
        for j in 1..RADAU_NODES {
            let tau = sc.nodes[j];
            let tau_h = tau * h;
            let tau_h_low = tau.mul_add(h, -tau_h) + sc.nodes_low[j] * h;
            for c in 0..D {
                drift_high[j][c] = tau_h * v[c];
                drift_low[j][c] = tau_h_low * v[c];
            }
        }
        let mut previous_change = f64::INFINITY;
        let mut converged = false;
        let mut last_relative = f64::INFINITY;
        for iteration in 0..MAX_ITERATIONS {
            let mut change = 0.0f64;
            let mut scale = 0.0f64;
            // Gauss–Seidel sweep: each node uses the freshest accelerations of the others.
            for j in 1..RADAU_NODES {
                let row = &sc.node_position_matrix[j];
                let mut x = [0.0; D];
                for c in 0..D {
                    let mut sum = 0.0;
                    for l in 0..RADAU_NODES {
                        sum += row[l] * acc[l][c];
                    }
                    x[c] =
                        self.position[c] + (drift_high[j][c] + (drift_low[j][c] + (h2 * sum + h2_low * sum)));
                }
                let a_new = self.model.acceleration(t0 + sc.nodes[j] * h, &x);
                for c in 0..D {
                    change = change.max((a_new[c] - acc[j][c]).abs());
                    scale = scale.max(a_new[c].abs());
                }
                acc[j] = a_new;
            }
            self.stats.force_evaluations += (RADAU_NODES - 1) as u64;
            self.stats.iterations += 1;
            last_relative = change / scale;
            if !last_relative.is_finite() {
                return Err(NbodyError::NonFiniteState { time_s: t0 });
            }
            // Converged at round-off level, or no longer improving (round-off floor reached).
            if last_relative <= 1e-15 || (iteration >= 2 && change >= previous_change) {
                converged = true;
                break;
            }
            // The requested tolerance is reached.
            if self
                .sweep_tolerance
                .is_some_and(|tolerance| last_relative <= tolerance)
            {
                converged = true;
                break;
            }
            previous_change = change;
        }
        if !converged && last_relative > 1e-13 {
            return Err(NbodyError::NoConvergence {
                time_s: t0,
                relative_change: last_relative,
            });
        }
        for c in 0..D {
            let (mut dx_acc, mut dx_low) = (0.0, 0.0);
            let (mut dv_acc, mut dv_low) = (0.0, 0.0);
            for l in 0..RADAU_NODES {
                dx_acc += sc.position_weights[l] * acc[l][c];
                dx_low += sc.position_weights_low[l] * acc[l][c];
                dv_acc += sc.velocity_weights[l] * acc[l][c];
                dv_low += sc.velocity_weights_low[l] * acc[l][c];
            }
            let dx_acc = dx_acc + dx_low;
            let dv_acc = dv_acc + dv_low;
            let dx = h * v[c] + (h2 * dx_acc + h2_low * dx_acc);
            let dv = h * dv_acc;
            kahan_add(&mut self.position[c], &mut self.position_compensation[c], dx);
            kahan_add(&mut self.velocity[c], &mut self.velocity_compensation[c], dv);
        }
        self.steps_done += 1;
        self.stats.steps += 1;
        let t1 = self.time_s();
        let a_end = self.model.acceleration(t1, &self.position);
        self.stats.force_evaluations += 1;
        if a_end.iter().chain(self.position.iter()).any(|v| !v.is_finite()) {
            return Err(NbodyError::NonFiniteState { time_s: t1 });
        }
        self.previous_nodes = acc;
        self.start_acceleration = a_end;
        self.has_history = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::{kepler_advance, ClassicalElements};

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
        // truncation error dominates round-off (measured: 3.9e-7 at 16, 3.3e-11 at 32 steps/orbit).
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
