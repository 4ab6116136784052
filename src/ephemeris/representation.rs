//! The quasi-periodic representation of the orbits (section 2 of the paper): for each
//! body, series for the semi-major axis a, the mean longitude λ, z = e e^{iϖ} and
//! ζ = sin(I/2) e^{iΩ}, time in Julian years from J2000, frequencies in rad/y.
//!
//! This is what the built-in ephemeris is fitted to (issue 3). The ephemeris layer only
//! receives it as an argument; where it comes from (the paper's tables, or a NAFF of
//! another ephemeris) is decided by the caller.

use crate::elements::{elements_to_cartesian, ElementsError, OsculatingElements};
use crate::naff::series::QuasiPeriodicSeries;
use crate::params::Body;
use crate::units::wrap_pi;
use serde::{Deserialize, Serialize};

/// The four element series of one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyRepresentation {
    pub body: Body,
    /// a(t), km (cosine series with its constant term).
    pub semi_major_axis_km: QuasiPeriodicSeries,
    /// λ(t), rad (linear part plus a sine series).
    pub mean_longitude_rad: QuasiPeriodicSeries,
    /// z(t) = k + i h (exponential series).
    pub eccentricity_vector: QuasiPeriodicSeries,
    /// ζ(t) = q + i p (exponential series).
    pub inclination_vector: QuasiPeriodicSeries,
}

impl BodyRepresentation {
    /// The osculating elements the four series give at `t_years` (Julian years from J2000);
    /// λ is wrapped to (−π, π].
    pub fn elements_at(&self, t_years: f64) -> OsculatingElements {
        let z = self.eccentricity_vector.evaluate(t_years);
        let zeta = self.inclination_vector.evaluate(t_years);
        OsculatingElements {
            semi_major_axis_km: self.semi_major_axis_km.evaluate_real(t_years),
            mean_longitude_rad: wrap_pi(self.mean_longitude_rad.evaluate_real(t_years)),
            k: z.re,
            h: z.im,
            q: zeta.re,
            p: zeta.im,
        }
    }

    /// Saturn-centred position (km) rebuilt from the series at `t_years`, the elements being
    /// read as two-body elements of gravitational parameter `mu_km3_s2` (km³/s²).
    pub fn position_km(&self, t_years: f64, mu_km3_s2: f64) -> Result<[f64; 3], ElementsError> {
        Ok(elements_to_cartesian(&self.elements_at(t_years), mu_km3_s2)?.position_km)
    }
}

/// The representation of both bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitalRepresentation {
    pub janus: BodyRepresentation,
    pub epimetheus: BodyRepresentation,
    /// Where it comes from (shown in reports).
    pub origin: String,
}

impl OrbitalRepresentation {
    pub fn body(&self, body: Body) -> &BodyRepresentation {
        match body {
            Body::Janus => &self.janus,
            Body::Epimetheus => &self.epimetheus,
        }
    }
}
