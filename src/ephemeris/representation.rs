//! The quasi-periodic representation of the orbits (section 2 of the paper): for each
//! body, series for the semi-major axis a, the mean longitude λ, z = e e^{iϖ} and
//! ζ = sin(I/2) e^{iΩ}, time in Julian years from J2000, frequencies in rad/y.
//!
//! This is what the built-in ephemeris is fitted to. The ephemeris layer only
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

/// Number of terms kept in each series of a body's representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeriesLengths {
    /// a (the constant term counts as one).
    pub semi_major_axis: usize,
    /// λ after its linear part.
    pub mean_longitude: usize,
    pub eccentricity_vector: usize,
    pub inclination_vector: usize,
}

impl BodyRepresentation {
    /// The representation with each series cut to its `lengths` strongest terms.
    pub fn truncated(&self, lengths: &SeriesLengths) -> Self {
        BodyRepresentation {
            body: self.body,
            semi_major_axis_km: self.semi_major_axis_km.truncated(lengths.semi_major_axis),
            mean_longitude_rad: self.mean_longitude_rad.truncated(lengths.mean_longitude),
            eccentricity_vector: self.eccentricity_vector.truncated(lengths.eccentricity_vector),
            inclination_vector: self.inclination_vector.truncated(lengths.inclination_vector),
        }
    }
}

impl OrbitalRepresentation {
    /// The representation with the series of each body cut to `lengths` ([Janus, Epimetheus]).
    pub fn truncated(&self, lengths: &[SeriesLengths; 2], origin: impl Into<String>) -> Self {
        OrbitalRepresentation {
            janus: self.janus.truncated(&lengths[0]),
            epimetheus: self.epimetheus.truncated(&lengths[1]),
            origin: origin.into(),
        }
    }

    pub fn body(&self, body: Body) -> &BodyRepresentation {
        match body {
            Body::Janus => &self.janus,
            Body::Epimetheus => &self.epimetheus,
        }
    }
}
