//! Physical parameters of the paper: `tab:param` (Saturn, Janus, Epimetheus), the input
//! columns of `tab:lapla` and `tab:observ`, plus Saturn's J4 and J6.
//!
//! Parameters are read from `data/parameters.toml` (embedded at build time as the
//! built-in default, or read from any path) and validated: every error names the
//! parameter (`janus.b_over_mr2`) and, for a file, the file. The derived quantities
//! γ1 and γ2 follow `equ:gama1` and `equ:gama2`.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The parameter file shipped with the crate (the paper's inputs).
pub const DEFAULT_PARAMETERS_TOML: &str = include_str!("../data/parameters.toml");

/// Errors raised while reading or validating parameters.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    #[error("cannot read parameter file {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("parameter file {origin}: {message}")]
    Parse { origin: String, message: String },
    #[error("parameter file {origin}: invalid parameter `{parameter}`: {reason}")]
    Invalid { origin: String, parameter: String, reason: String },
}

/// Saturn's constants (`tab:param`; J4, J6 from the same source).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saturn {
    pub gm_km3_s2: f64,
    pub radius_equatorial_km: f64,
    pub radius_mean_km: f64,
    pub j2: f64,
    pub j4: f64,
    pub j6: f64,
    pub source: String,
}

/// Which of the two coorbital satellites.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Body {
    Janus,
    Epimetheus,
}

impl Body {
    /// Both bodies, Janus first (the paper's order).
    pub const BOTH: [Body; 2] = [Body::Janus, Body::Epimetheus];
    /// The name as printed in the paper's tables.
    pub fn name(self) -> &'static str {
        match self {
            Body::Janus => "Janus",
            Body::Epimetheus => "Epimetheus",
        }
    }
    /// Lower-case name, used for parameter paths.
    pub fn key(self) -> &'static str {
        match self {
            Body::Janus => "janus",
            Body::Epimetheus => "epimetheus",
        }
    }
}

/// A rigid satellite (`tab:param`), moments normalised by M R² with R the mean radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Satellite {
    pub gm_km3_s2: f64,
    pub mean_radius_km: f64,
    pub polar_radius_km: f64,
    pub a_over_mr2: f64,
    pub b_over_mr2: f64,
    pub c_over_mr2: f64,
    pub j2: f64,
    pub c22: f64,
    pub j2_printed_unit: f64,
    pub c22_printed_unit: f64,
    pub source: String,
}

impl Satellite {
    /// γ1 = (2C − A − B)/(2C), Eq. `equ:gama1`, from the moments.
    pub fn gamma1(&self) -> f64 {
        (2.0 * self.c_over_mr2 - self.a_over_mr2 - self.b_over_mr2) / (2.0 * self.c_over_mr2)
    }
    /// γ2 = (B − A)/(2C), Eq. `equ:gama2`, from the moments.
    pub fn gamma2(&self) -> f64 {
        (self.b_over_mr2 - self.a_over_mr2) / (2.0 * self.c_over_mr2)
    }
    /// J2 implied by the moments: (2C − A − B)/(2 M R²) (`equ:gama1`).
    pub fn j2_from_moments(&self) -> f64 {
        (2.0 * self.c_over_mr2 - self.a_over_mr2 - self.b_over_mr2) / 2.0
    }
    /// C22 implied by the moments: (B − A)/(4 M R²) (`equ:gama2`).
    pub fn c22_from_moments(&self) -> f64 {
        (self.b_over_mr2 - self.a_over_mr2) / 4.0
    }
    /// (B − A)/C.
    pub fn b_minus_a_over_c(&self) -> f64 {
        (self.b_over_mr2 - self.a_over_mr2) / self.c_over_mr2
    }
    /// (C − A)/C.
    pub fn c_minus_a_over_c(&self) -> f64 {
        (self.c_over_mr2 - self.a_over_mr2) / self.c_over_mr2
    }
}

/// A value with an asymmetric 1σ interval (both bounds positive), as in `tab:observ`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uncertain {
    pub value: f64,
    pub plus: f64,
    pub minus: f64,
}

impl Uncertain {
    pub fn upper(&self) -> f64 {
        self.value + self.plus
    }
    pub fn lower(&self) -> f64 {
        self.value - self.minus
    }
}

/// Observed shape and (B − A)/C of one body (`tab:observ`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservedBody {
    pub b_minus_a_over_c: Uncertain,
    pub a_km: Uncertain,
    pub b_km: Uncertain,
    pub c_km: Uncertain,
    pub source: String,
}

/// `tab:observ` for both bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Observations {
    pub janus: ObservedBody,
    pub epimetheus: ObservedBody,
}

/// A distant perturber of the Laplace-plane appendix (input columns of `tab:lapla`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perturber {
    pub name: String,
    pub gm_km3_s2: f64,
    pub semi_major_axis_km: f64,
    pub sin_inclination: f64,
}

/// Inputs of the Laplace-plane appendix (`tab:lapla`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaplaceInputs {
    pub source: String,
    pub saturn_gm_km3_s2: f64,
    pub perturber: Vec<Perturber>,
}

/// All inputs of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    pub saturn: Saturn,
    pub janus: Satellite,
    pub epimetheus: Satellite,
    pub observations: Observations,
    pub laplace: LaplaceInputs,
    /// Force-model switches of the built-in ephemeris (absent: the defaults).
    #[serde(default)]
    pub ephemeris_model: EphemerisModelOptions,
}

/// Force-model switches of the built-in ephemeris (`[ephemeris_model]` in the parameter file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EphemerisModelOptions {
    /// Adds the secular field of the `[[laplace.perturber]]` bodies, each averaged into a ring
    /// on its orbit (`ephemeris::rings`). On by default (also when the parameter file has no
    /// `[ephemeris_model]`): measured with the committed fit, which was made with it, it
    /// brings the regenerated node and apse rates to the published ones (2.4e-4 → 3–4e-5
    /// relative) and the fit's ζ residuals from 47.7 to 10.7 km rms (issue 3).
    #[serde(default = "default_perturber_rings")]
    pub perturber_rings: bool,
}

fn default_perturber_rings() -> bool {
    true
}

impl Default for EphemerisModelOptions {
    fn default() -> Self {
        EphemerisModelOptions { perturber_rings: default_perturber_rings() }
    }
}

impl Parameters {
    /// The paper's inputs as shipped in `data/parameters.toml`.
    pub fn paper_default() -> Result<Self, ParamsError> {
        Self::from_toml_str(DEFAULT_PARAMETERS_TOML, "data/parameters.toml (built in)")
    }

    /// Reads and validates a parameter file.
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<Self, ParamsError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|source| ParamsError::Io { path: path.to_path_buf(), source })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates parameters; `origin` names the text in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ParamsError> {
        let params: Parameters = toml::from_str(text)
            .map_err(|e| ParamsError::Parse { origin: origin.to_string(), message: e.to_string() })?;
        params.validate(origin)?;
        Ok(params)
    }

    /// The parameters of one satellite.
    pub fn satellite(&self, body: Body) -> &Satellite {
        match body {
            Body::Janus => &self.janus,
            Body::Epimetheus => &self.epimetheus,
        }
    }

    /// Mutable access to one satellite, for parameter studies.
    pub fn satellite_mut(&mut self, body: Body) -> &mut Satellite {
        match body {
            Body::Janus => &mut self.janus,
            Body::Epimetheus => &mut self.epimetheus,
        }
    }

    /// The observations of one satellite (`tab:observ`).
    pub fn observed(&self, body: Body) -> &ObservedBody {
        match body {
            Body::Janus => &self.observations.janus,
            Body::Epimetheus => &self.observations.epimetheus,
        }
    }

    /// Checks physical consistency; the error names the offending parameter.
    pub fn validate(&self, origin: &str) -> Result<(), ParamsError> {
        let invalid = |parameter: String, reason: String| ParamsError::Invalid {
            origin: origin.to_string(),
            parameter,
            reason,
        };
        let positive = |name: &str, v: f64| -> Result<(), ParamsError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(name.to_string(), format!("must be a positive finite number, got {v}")))
            }
        };
        let s = &self.saturn;
        positive("saturn.gm_km3_s2", s.gm_km3_s2)?;
        positive("saturn.radius_equatorial_km", s.radius_equatorial_km)?;
        positive("saturn.radius_mean_km", s.radius_mean_km)?;
        positive("saturn.j2", s.j2)?;
        for (name, v) in [("saturn.j4", s.j4), ("saturn.j6", s.j6)] {
            if !v.is_finite() {
                return Err(invalid(name.into(), format!("must be finite, got {v}")));
            }
        }
        if s.radius_mean_km > s.radius_equatorial_km {
            return Err(invalid(
                "saturn.radius_mean_km".into(),
                format!(
                    "mean radius {} km exceeds the equatorial radius {} km",
                    s.radius_mean_km, s.radius_equatorial_km
                ),
            ));
        }
        for body in Body::BOTH {
            let sat = self.satellite(body);
            let k = body.key();
            positive(&format!("{k}.gm_km3_s2"), sat.gm_km3_s2)?;
            positive(&format!("{k}.mean_radius_km"), sat.mean_radius_km)?;
            positive(&format!("{k}.polar_radius_km"), sat.polar_radius_km)?;
            positive(&format!("{k}.a_over_mr2"), sat.a_over_mr2)?;
            positive(&format!("{k}.b_over_mr2"), sat.b_over_mr2)?;
            positive(&format!("{k}.c_over_mr2"), sat.c_over_mr2)?;
            positive(&format!("{k}.j2_printed_unit"), sat.j2_printed_unit)?;
            positive(&format!("{k}.c22_printed_unit"), sat.c22_printed_unit)?;
            if sat.a_over_mr2 > sat.b_over_mr2 {
                return Err(invalid(
                    format!("{k}.a_over_mr2"),
                    format!("A ≤ B required (equ:inertie), got A/MR² = {} > B/MR² = {}", sat.a_over_mr2, sat.b_over_mr2),
                ));
            }
            if sat.b_over_mr2 > sat.c_over_mr2 {
                return Err(invalid(
                    format!("{k}.b_over_mr2"),
                    format!("B ≤ C required (equ:inertie), got B/MR² = {} > C/MR² = {}", sat.b_over_mr2, sat.c_over_mr2),
                ));
            }
            if sat.a_over_mr2 + sat.b_over_mr2 < sat.c_over_mr2 {
                return Err(invalid(
                    format!("{k}.c_over_mr2"),
                    format!(
                        "the moments violate the triangle inequality A + B ≥ C ({} + {} < {})",
                        sat.a_over_mr2, sat.b_over_mr2, sat.c_over_mr2
                    ),
                ));
            }
            // J2 and C22 as printed must agree with the moments to half a unit of their last digit.
            let j2_moments = sat.j2_from_moments();
            if (j2_moments - sat.j2).abs() > 0.5 * sat.j2_printed_unit * (1.0 + 1e-9) {
                return Err(invalid(
                    format!("{k}.j2"),
                    format!(
                        "J2 = {} is inconsistent with the moments (equ:gama1 gives {j2_moments:.6e}) beyond half a printed unit ({})",
                        sat.j2, sat.j2_printed_unit
                    ),
                ));
            }
            let c22_moments = sat.c22_from_moments();
            if (c22_moments - sat.c22).abs() > 0.5 * sat.c22_printed_unit * (1.0 + 1e-9) {
                return Err(invalid(
                    format!("{k}.c22"),
                    format!(
                        "C22 = {} is inconsistent with the moments (equ:gama2 gives {c22_moments:.6e}) beyond half a printed unit ({})",
                        sat.c22, sat.c22_printed_unit
                    ),
                ));
            }
            let obs = self.observed(body);
            for (name, u) in [
                ("b_minus_a_over_c", obs.b_minus_a_over_c),
                ("a_km", obs.a_km),
                ("b_km", obs.b_km),
                ("c_km", obs.c_km),
            ] {
                let path = format!("observations.{k}.{name}");
                positive(&format!("{path}.value"), u.value)?;
                if !(u.plus.is_finite() && u.plus >= 0.0 && u.minus.is_finite() && u.minus >= 0.0) {
                    return Err(invalid(path, format!("error bars must be non-negative, got +{} -{}", u.plus, u.minus)));
                }
            }
        }
        positive("laplace.saturn_gm_km3_s2", self.laplace.saturn_gm_km3_s2)?;
        for (i, p) in self.laplace.perturber.iter().enumerate() {
            let path = format!("laplace.perturber[{i}] ({})", p.name);
            positive(&format!("{path}.gm_km3_s2"), p.gm_km3_s2)?;
            positive(&format!("{path}.semi_major_axis_km"), p.semi_major_axis_km)?;
            if !(0.0..=1.0).contains(&p.sin_inclination) {
                return Err(invalid(
                    format!("{path}.sin_inclination"),
                    format!("must lie in [0, 1], got {}", p.sin_inclination),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_parameters_are_valid() {
        let p = Parameters::paper_default().expect("built-in parameters must validate");
        assert_eq!(p.laplace.perturber.len(), 9);
    }

    #[test]
    fn perturber_rings_are_on_unless_the_file_switches_them_off() {
        let shipped = DEFAULT_PARAMETERS_TOML;
        let without_section = shipped.split("[ephemeris_model]").next().unwrap();
        assert!(Parameters::from_toml_str(without_section, "no section").unwrap().ephemeris_model.perturber_rings);
        let empty_section = format!("{without_section}[ephemeris_model]\n");
        assert!(Parameters::from_toml_str(&empty_section, "empty section").unwrap().ephemeris_model.perturber_rings);
        let off = format!("{without_section}[ephemeris_model]\nperturber_rings = false\n");
        assert!(!Parameters::from_toml_str(&off, "off").unwrap().ephemeris_model.perturber_rings);
    }

    #[test]
    fn gammas_follow_their_definitions() {
        let p = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            let s = p.satellite(body);
            // equ:gama1 and equ:gama2: γ1 = J2 MR²/C and γ2 = 2 C22 MR²/C with J2, C22 from the moments.
            assert!((s.gamma1() - s.j2_from_moments() / s.c_over_mr2).abs() < 1e-15);
            assert!((s.gamma2() - 2.0 * s.c22_from_moments() / s.c_over_mr2).abs() < 1e-15);
            assert!(s.gamma1() > 0.0 && s.gamma2() > 0.0 && s.gamma2() < s.gamma1());
        }
    }

    fn with_edit(from: &str, to: &str) -> Result<Parameters, ParamsError> {
        let text = DEFAULT_PARAMETERS_TOML.replacen(from, to, 1);
        assert_ne!(text, DEFAULT_PARAMETERS_TOML, "edit {from} not applied");
        Parameters::from_toml_str(&text, "edited.toml")
    }

    #[test]
    fn a_greater_than_b_is_rejected_naming_the_parameter() {
        let err = with_edit("a_over_mr2 = 0.360", "a_over_mr2 = 0.410").unwrap_err().to_string();
        assert!(err.contains("janus.a_over_mr2") && err.contains("edited.toml"), "{err}");
    }

    #[test]
    fn inconsistent_j2_is_rejected() {
        let err = with_edit("j2 = 8.65e-2", "j2 = 8.70e-2").unwrap_err().to_string();
        assert!(err.contains("janus.j2"), "{err}");
    }

    #[test]
    fn negative_mass_is_rejected() {
        let err = with_edit("gm_km3_s2 = 0.03513", "gm_km3_s2 = -0.03513").unwrap_err().to_string();
        assert!(err.contains("epimetheus.gm_km3_s2"), "{err}");
    }

    #[test]
    fn unknown_field_is_a_parse_error_naming_the_file() {
        let text = DEFAULT_PARAMETERS_TOML.replacen("[janus]", "[janus]\nmass_typo = 1.0", 1);
        let err = Parameters::from_toml_str(&text, "typo.toml").unwrap_err().to_string();
        assert!(err.contains("typo.toml") && err.contains("mass_typo"), "{err}");
    }

    #[test]
    fn missing_file_names_the_path() {
        let err = Parameters::from_toml_file("/nonexistent/params.toml").unwrap_err().to_string();
        assert!(err.contains("/nonexistent/params.toml"), "{err}");
    }
}
