//! Forces of the built-in N-body model: Saturn's zonal field (J2, J4, J6), the secular rings
//! of the distant perturbers, and the Saturn-centred equations of motion of Janus and
//! Epimetheus with their exact invariants (barycentric energy and z angular momentum).
//! Tested by `tests/ephemeris.rs` (energy and angular momentum conservation) and the field
//! tests of [`super`] (gradients against finite differences of the potential).
//!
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
//! on its orbit ([`crate::ephemeris::rings`]). The ring field is added to Saturn's g(r) above (the rings
//! are centred on Saturn), so the same indirect terms and the same invariants hold, with the
//! rings' potential in the energy.
//!
//!
//! Cost: the force ([`SaturnSystemModel::accelerations`]) is about half of the run time; the
//! zonal fields of both satellites are evaluated in one lane-wise pass
//! ([`ZonalGravity::acceleration_pair_km_s2`]) that the compiler maps onto two-lane SIMD. The
//! perturber rings add a polynomial of ten terms per point, also for both points in one pass
//! and inlined into the force (not inlined, the call cost 50 % of the run time; inlined, the
//! rings add 24 %).
//!

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

use super::{body_index, AccelerationModel, NbodyError};
use crate::elements::{elements_to_cartesian, OsculatingElements};
use crate::ephemeris::rings::RingField;
use crate::params::{Body, Parameters};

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
