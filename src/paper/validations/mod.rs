//! Section 3.5 of the paper, "Analytical validations", regenerated: the Cassini states of both
//! satellites (`tab:lescassini`: α of `equ:alfa2`, α/Ω̇, the critical ratio, the four roots of
//! `equ:csavant`, beside `equ:oblikhs`), the free periods (`tab:companafrek`: `equ:omegu`,
//! `equ:tv`, `equ:tv2`, and the linearised 3-degree-of-freedom model of
//! [`crate::rotation::linear`] for the "HS 2004" column) and the forced longitudinal librations
//! (`tab:compamplibra`: `equ:libfor`, `equ:libtid`).
//!
//! Inputs: the moments and gravity coefficients of `tab:param` ([`crate::params`]), the orbital
//! quantities regenerated in section 2 ([`OrbitInputs`], built from
//! [`crate::paper::orbital_motion::OrbitalSummary`]) and, for the "Numerical" columns and the
//! cells that need a numerical period or obliquity, the rotation results of section 3
//! ([`RotationSummary`]). When those are not available the cells are declared owed with the
//! reason, and every analytical cell is still produced. No published result enters a
//! computation here.

use crate::analytic::cassini::{
    c_minus_a_over_c_from_gravity, cassini_state1_hs2004, cassini_states, cassini_states_small_angle,
    critical_precession_ratio, precession_constant_synchronous, precession_ratio, CassiniStates,
};
use crate::analytic::librations::{
    free_longitudinal_frequency, free_obliquity_period_days, free_obliquity_period_from_obliquity_days,
    frequency_rad_per_year, period_days, physical_libration_amplitude,
    physical_libration_sensitivity_to_free_period, tidal_libration_amplitude,
};
use crate::analytic::AnalyticError;
use crate::key::Label;
use crate::paper::artifact::{Artifact, RegeneratedValue, Section, TableRows};
use crate::paper::orbital_motion::{OrbitalAnalysisError, OrbitalSummary};
use crate::paper::rotation::{BodyRotationSummary, RotationSummary};
use crate::params::{Body, Parameters};
use crate::rotation::linear::{free_librations_of, LinearError};
use crate::units::{ARCMIN_PER_RAD, ARCSEC_PER_RAD, DEG_PER_RAD};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

mod cassini;
mod free_periods;
mod librations;

pub use cassini::*;
pub use free_periods::*;
pub use librations::*;

/// Errors of the validation, discussion and Laplace-plane sections; each names what failed.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    /// An analytical formula rejected its inputs.
    #[error("analytical theory: {0}")]
    Analytic(#[from] AnalyticError),
    /// The linearised rotation model (HS 2004 column) failed.
    #[error("linearised rotation model for {body}: {source}")]
    Linear { body: &'static str, source: LinearError },
    /// A proper mode needed as input is absent from the orbital summary.
    #[error("orbital summary: {0}")]
    Orbital(#[from] OrbitalAnalysisError),
    /// A numerical rotation run (the beyond-paper points of `fig:errepime`) failed.
    #[error("numerical rotation run at (B − A)/C = {b_minus_a_over_c}: {source}")]
    RotationRun {
        b_minus_a_over_c: f64,
        #[source]
        source: RotationRunFailure,
    },
    /// An orbital input is not a finite number of the expected sign.
    #[error("orbital input `{parameter}` of {body} = {value} is invalid: {reason}")]
    InvalidOrbit {
        body: &'static str,
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// What failed in a numerical rotation run of `fig:errepime` ([`ValidationError::RotationRun`]).
#[derive(Debug, thiserror::Error)]
pub enum RotationRunFailure {
    /// The rotation model of the varied parameters.
    #[error("{0}")]
    Model(#[from] crate::rotation::hamiltonian::RotationError),
    /// The model has no Saturn field to set the orbit radius with.
    #[error("the model has no Saturn field")]
    NoSaturnField,
    /// The circular precessing orbit of the mean motion.
    #[error("{0}")]
    Orbit(#[from] LinearError),
    /// The damped initial conditions or the final run.
    #[error("{0}")]
    Run(#[from] crate::paper::full_model_run::FullModelRunError),
    /// The physical libration of the run.
    #[error("{0}")]
    Libration(#[from] crate::rotation::outputs::OutputError),
}

/// The orbital quantities of one satellite that the analytical formulas take (regenerated in
/// section 2, never published).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyOrbitInputs {
    /// Mean motion n (rad/y): the frequency of the proper mode λ.
    pub mean_motion_rad_per_year: f64,
    /// Node rate Ω̇ on Saturn's equator (rad/y): the proper mode Ω_J or Ω_E.
    pub node_rate_rad_per_year: f64,
    /// Pericentre rate ϖ̇ (rad/y): the proper mode ϖ_J or ϖ_E.
    pub pericentre_rate_rad_per_year: f64,
    /// Inclination I on Saturn's equator at J2000 (rad), from the linear drift fit.
    pub inclination_rad: f64,
    /// Eccentricity at J2000, from the linear drift fit.
    pub eccentricity: f64,
    /// Mean semi-major axis (km): the constant term of the semi-major axis series.
    pub semi_major_axis_km: f64,
}

/// The orbital inputs of both satellites, [Janus, Epimetheus].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitInputs {
    pub bodies: [BodyOrbitInputs; 2],
}

impl OrbitInputs {
    /// The inputs of one body.
    pub fn body(&self, body: Body) -> &BodyOrbitInputs {
        &self.bodies[OrbitalSummary::index(body)]
    }

    /// Reads the inputs from the section-2 summary: n from λ, Ω̇ from Ω_J / Ω_E, e and I at
    /// J2000 from the drift fits, a from the constant term of the semi-major axis. Checks
    /// n > 0, Ω̇ < 0 (the retrograde node the Cassini-state labelling assumes), 0 < I < π/2,
    /// 0 ≤ e < 1 and a > 0.
    pub fn from_orbital_summary(summary: &OrbitalSummary) -> Result<Self, ValidationError> {
        let n = summary.frequency_rad_per_year("lambda")?;
        let nodes = [
            summary.frequency_rad_per_year("Omega_J")?,
            summary.frequency_rad_per_year("Omega_E")?,
        ];
        let pericentres = [
            summary.frequency_rad_per_year("varpi_J")?,
            summary.frequency_rad_per_year("varpi_E")?,
        ];
        let bodies = [0, 1].map(|b| BodyOrbitInputs {
            mean_motion_rad_per_year: n,
            node_rate_rad_per_year: nodes[b],
            pericentre_rate_rad_per_year: pericentres[b],
            inclination_rad: summary.inclination_at_j2000_rad[b],
            eccentricity: summary.eccentricity_at_j2000[b],
            semi_major_axis_km: summary.mean_semi_major_axis_km[b],
        });
        let inputs = OrbitInputs { bodies };
        inputs.validate()?;
        Ok(inputs)
    }

    /// Checks every input (see [`OrbitInputs::from_orbital_summary`]).
    pub fn validate(&self) -> Result<(), ValidationError> {
        for body in Body::BOTH {
            let o = self.body(body);
            let checks = [
                (
                    "mean_motion_rad_per_year",
                    o.mean_motion_rad_per_year,
                    o.mean_motion_rad_per_year > 0.0,
                    "must be positive",
                ),
                (
                    "node_rate_rad_per_year",
                    o.node_rate_rad_per_year,
                    o.node_rate_rad_per_year < 0.0,
                    "must be negative (retrograde node)",
                ),
                (
                    "pericentre_rate_rad_per_year",
                    o.pericentre_rate_rad_per_year,
                    o.pericentre_rate_rad_per_year.abs() < o.mean_motion_rad_per_year,
                    "must be finite and slower than n",
                ),
                (
                    "inclination_rad",
                    o.inclination_rad,
                    o.inclination_rad > 0.0 && o.inclination_rad < PI / 2.0,
                    "must lie in (0, π/2)",
                ),
                (
                    "eccentricity",
                    o.eccentricity,
                    (0.0..1.0).contains(&o.eccentricity),
                    "must lie in [0, 1)",
                ),
                (
                    "semi_major_axis_km",
                    o.semi_major_axis_km,
                    o.semi_major_axis_km > 0.0,
                    "must be positive",
                ),
            ];
            for (parameter, value, ok, reason) in checks {
                if !(value.is_finite() && ok) {
                    return Err(ValidationError::InvalidOrbit {
                        body: body.name(),
                        parameter,
                        value,
                        reason,
                    });
                }
            }
        }
        Ok(())
    }
}

/// The numerical rotation results of section 3, or the error that kept them from being
/// computed (its cause chain, [`crate::error_chain::cause_line`], is the reason of the owed
/// numerical cells).
pub type NumericalRotation<'a> = Result<&'a RotationSummary, &'a (dyn std::error::Error + 'static)>;

/// The numerical results of one body, if available.
fn numerical_of<'a>(numerical: NumericalRotation<'a>, body: Body) -> Option<&'a BodyRotationSummary> {
    numerical.ok().map(|s| &s.bodies[OrbitalSummary::index(body)])
}

/// (C − A)/C of the model, (J2 + 2 C22)/(C/MR²) from `tab:param` (second form of `equ:alfa`).
pub fn model_c_minus_a_over_c(params: &Parameters, body: Body) -> Result<f64, ValidationError> {
    let s = params.satellite(body);
    Ok(c_minus_a_over_c_from_gravity(s.j2, s.c22, s.c_over_mr2)?)
}

/// Formats a number for a display table with `decimals` digits after the point.
fn cell(value: f64, decimals: usize) -> String {
    format!("{value:.decimals$}")
}

/// Text of the "owed" reason of a numerical cell: the cause chain of the error that kept the
/// numerical results from being computed.
pub(crate) fn numerical_owed_reason(numerical: NumericalRotation) -> String {
    let reason = numerical
        .err()
        .map(crate::error_chain::cause_line)
        .unwrap_or_default();
    format!("needs the numerical rotation results of section 3, not available: {reason}")
}

/// All artifacts of section 3.5: `tab:lescassini`, `tab:companafrek`, `tab:compamplibra`.
pub fn validation_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Vec<Artifact>, ValidationError> {
    Ok(vec![
        cassini_states_artifact(params, orbits, numerical)?,
        free_periods_artifact(params, orbits, numerical)?,
        libration_amplitudes_artifact(params, orbits, numerical)?,
    ])
}

/// Placeholder artifacts that owe every value of the given (label, title) pairs with one
/// reason, for a stage whose inputs (e.g. the orbital summary of section 2) are not available.
pub fn owed_artifacts(labels: &[(&str, &str)], section: Section, reason: &str) -> Vec<Artifact> {
    labels
        .iter()
        .map(|(label, title)| {
            let mut art = Artifact::new(*label, *title, section);
            let all = art.label.all_keys();
            art.owe(all, reason);
            art
        })
        .collect()
}

/// The labels and titles of the section-3.5 artifacts, as [`validation_artifacts`] produces them.
pub const VALIDATION_LABELS: [(&str, &str); 3] = [
    (
        "tab:lescassini",
        "Theoretical Cassini states and numerical mean obliquities",
    ),
    ("tab:companafrek", "Free periods: numerical and analytical"),
    (
        "tab:compamplibra",
        "Longitudinal librations: numerical and analytical",
    ),
];
