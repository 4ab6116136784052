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
    Invalid {
        origin: String,
        parameter: String,
        reason: String,
    },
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

/// A name that is not one of the two bodies (parsing a [`Body`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown body `{0}`; expected {names}", names = Body::BOTH.map(Body::name).join(" or "))]
pub struct UnknownBody(pub String);

impl std::str::FromStr for Body {
    type Err = UnknownBody;
    /// The name as printed ([`Body::name`]) or in lower case ([`Body::key`]).
    fn from_str(text: &str) -> Result<Self, UnknownBody> {
        Body::BOTH
            .into_iter()
            .find(|b| text == b.name() || text == b.key())
            .ok_or_else(|| UnknownBody(text.to_string()))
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
    /// One unit of the last printed digit of A/MR², B/MR², C/MR² (tab:param prints 0.360, ...).
    pub moments_printed_unit: f64,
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
    /// The satellite with its printed inputs J2, C22 and C/MR² moved by `halves[i]` times half a
    /// unit of their last printed digit (e.g. `[1.0, 0.0, -1.0]`: J2 up, C22 kept, C/MR² down).
    /// A and B follow (A = C − J2 − 2 C22, B = C − J2 + 2 C22 in units of M R², `equ:gama1`,
    /// `equ:gama2`), so that a model that reads the moments sees the rounding of the printed
    /// inputs. J2 and C22 carry more digits than A and B, so they fix the moments more closely
    /// than A and B's own digits would.
    pub fn with_printed_inputs_moved(&self, halves: [f64; 3]) -> Satellite {
        let j2 = self.j2 + halves[0] * 0.5 * self.j2_printed_unit;
        let c22 = self.c22 + halves[1] * 0.5 * self.c22_printed_unit;
        let c = self.c_over_mr2 + halves[2] * 0.5 * self.moments_printed_unit;
        Satellite {
            a_over_mr2: c - j2 - 2.0 * c22,
            b_over_mr2: c - j2 + 2.0 * c22,
            c_over_mr2: c,
            j2,
            c22,
            ..self.clone()
        }
    }

    /// The satellite at one corner of the box of its printed inputs J2, C22 and C/MR², each moved
    /// by half a unit of its last printed digit ([`Satellite::with_printed_inputs_moved`];
    /// `corner` in 0..[`PRINTED_ROUNDING_CORNERS`]: bit 0 the sign of J2's move, bit 1 C22's,
    /// bit 2 C/MR²'s, set for +).
    pub fn at_printed_rounding_corner(&self, corner: usize) -> Satellite {
        let sign = |bit: usize| if corner >> bit & 1 == 1 { 1.0 } else { -1.0 };
        self.with_printed_inputs_moved([sign(0), sign(1), sign(2)])
    }
}

/// The number of corners of the box of the printed inputs J2, C22 and C/MR² of a satellite
/// ([`Satellite::at_printed_rounding_corner`]).
pub const PRINTED_ROUNDING_CORNERS: usize = 8;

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
    /// Observed amplitude of the physical longitudinal libration γ (deg, 1σ), Tiscareno et al.
    /// (2009), as the paper quotes it in `tab:compobserv`; signed as the paper prints it. An
    /// observation the full-model uncertainty study is held against, never a model input.
    pub libration_gamma_deg: Uncertain,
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
    /// relative) and the fit's ζ residuals from 47.7 to 10.7 km rms.
    #[serde(default = "default_perturber_rings")]
    pub perturber_rings: bool,
}

fn default_perturber_rings() -> bool {
    true
}

impl Default for EphemerisModelOptions {
    fn default() -> Self {
        EphemerisModelOptions {
            perturber_rings: default_perturber_rings(),
        }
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
        let text = std::fs::read_to_string(path).map_err(|source| ParamsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates parameters; `origin` names the text in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ParamsError> {
        let params: Parameters = toml::from_str(text).map_err(|e| ParamsError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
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

    /// These parameters with `body` at one corner of the box of its printed inputs
    /// ([`Satellite::at_printed_rounding_corner`]).
    pub fn at_printed_rounding_corner(&self, body: Body, corner: usize) -> Parameters {
        let mut moved = self.clone();
        *moved.satellite_mut(body) = self.satellite(body).at_printed_rounding_corner(corner);
        moved
    }

    /// These parameters with the printed inputs of `body` moved ([`Satellite::with_printed_inputs_moved`]).
    pub fn with_printed_inputs_moved(&self, body: Body, halves: [f64; 3]) -> Parameters {
        let mut moved = self.clone();
        *moved.satellite_mut(body) = self.satellite(body).with_printed_inputs_moved(halves);
        moved
    }

    /// The observations of one satellite (`tab:observ`).
    pub fn observed(&self, body: Body) -> &ObservedBody {
        match body {
            Body::Janus => &self.observations.janus,
            Body::Epimetheus => &self.observations.epimetheus,
        }
    }

    /// Checks every field against ranges with physical reasons (see the constants of this
    /// module); the error names the offending parameter by its TOML path and the file.
    pub fn validate(&self, origin: &str) -> Result<(), ParamsError> {
        Validator { origin }.parameters(self)
    }
}

/// Newton's constant in km³ kg⁻¹ s⁻² (CODATA 2018), to turn GM into a mass for the density check.
pub const GRAVITATIONAL_CONSTANT_KM3_KG_S2: f64 = 6.674_30e-20;

/// Bulk densities (kg/m³) a satellite may have. Small icy moons measured by spacecraft lie
/// between about 300 (porous rubble piles) and 2000; 100 is below any measured body and 8000
/// (iron) above any rock, so a density outside means a GM or a radius in the wrong unit.
pub const SATELLITE_DENSITY_RANGE_KG_M3: (f64, f64) = (100.0, 8000.0);

/// Largest principal moment over M R² (R the mean radius): 2/3 is the thin spherical shell, all
/// the mass on the mean surface. A homogeneous ellipsoid with the axes of `tab:observ` gives
/// 0.33–0.48, and a density that does not increase outward gives less.
pub const MAX_MOMENT_OVER_MR2: f64 = 2.0 / 3.0;

/// Largest J2 of Saturn. For a rotating fluid planet J2 ≈ k2 q/3 with the fluid Love number
/// k2 ≤ 3/2 (homogeneous body) and the rotation parameter q = ω²R³/GM below 0.3 (0.155 for
/// Saturn; a faster spin sheds mass at the equator): J2 < 0.15.
pub const MAX_SATURN_J2: f64 = 0.15;

/// Smallest ratio of Saturn's mean to equatorial radius: an oblate planet of flattening f has a
/// mean radius R_eq (1 − f)^{1/3}; rotating fluid bodies stay below f ≈ 0.42 (the Maclaurin
/// spheroids' loss of stability), which gives 0.83. Saturn, the flattest planet, has f ≈ 0.1.
pub const MIN_SATURN_MEAN_OVER_EQUATORIAL_RADIUS: f64 = 0.8;

/// Largest relative difference between the two GM of Saturn, `saturn.gm_km3_s2` (`tab:param`)
/// and `laplace.saturn_gm_km3_s2` (`tab:lapla`): two determinations of one quantity, printed
/// 1.7e-6 apart; 1e-4 still catches a wrong digit among the first four.
pub const SATURN_GM_AGREEMENT: f64 = 1e-4;

/// Agreement, in 1σ bars of `tab:observ`, required between a quantity of `tab:param` and its
/// observed counterpart: the mean radius against (a b c)^{1/3}, the polar radius against c,
/// (B − A)/C from the moments against the observed one. 3σ accepts any value the
/// observations allow and refuses a value in another unit or a mistyped digit.
pub const OBSERVATION_AGREEMENT_SIGMAS: f64 = 3.0;

/// A printed unit must leave at least this many units in the value (three significant digits,
/// as `tab:param` prints J2 and C22): the consistency check then tolerates at most 0.5 % of the
/// value, and a unit of 1e3 cannot switch it off.
pub const MIN_UNITS_IN_PRINTED_VALUE: f64 = 100.0;

/// The checks of [`Parameters::validate`], each naming its parameter.
struct Validator<'a> {
    origin: &'a str,
}

impl Validator<'_> {
    fn invalid(&self, parameter: impl Into<String>, reason: impl Into<String>) -> ParamsError {
        ParamsError::Invalid {
            origin: self.origin.to_string(),
            parameter: parameter.into(),
            reason: reason.into(),
        }
    }

    fn require(&self, ok: bool, parameter: &str, reason: impl FnOnce() -> String) -> Result<(), ParamsError> {
        if ok {
            Ok(())
        } else {
            Err(self.invalid(parameter, reason()))
        }
    }

    fn positive(&self, parameter: &str, v: f64) -> Result<(), ParamsError> {
        self.require(v.is_finite() && v > 0.0, parameter, || {
            format!("must be a positive finite number, got {v}")
        })
    }

    fn finite(&self, parameter: &str, v: f64) -> Result<(), ParamsError> {
        self.require(v.is_finite(), parameter, || format!("must be finite, got {v}"))
    }

    fn source(&self, parameter: &str, text: &str) -> Result<(), ParamsError> {
        self.require(!text.trim().is_empty(), parameter, || {
            "must name where the values come from".to_string()
        })
    }

    fn parameters(&self, p: &Parameters) -> Result<(), ParamsError> {
        self.saturn(&p.saturn)?;
        for body in Body::BOTH {
            self.observed(body.key(), p.observed(body))?;
            self.satellite(body.key(), p.satellite(body), p.observed(body))?;
        }
        self.laplace(&p.laplace, &p.saturn)
    }

    /// Saturn: positive GM and radii, a mean radius of an oblate planet, zonal coefficients of a
    /// rotating fluid planet (J2 > 0 below [`MAX_SATURN_J2`]; J4 ≤ 0, J6 ≥ 0, each smaller in
    /// magnitude than the one before: the hydrostatic series goes as (−1)^{n+1} q^n; zero is
    /// allowed, for a model without the term).
    fn saturn(&self, s: &Saturn) -> Result<(), ParamsError> {
        self.positive("saturn.gm_km3_s2", s.gm_km3_s2)?;
        self.positive("saturn.radius_equatorial_km", s.radius_equatorial_km)?;
        self.positive("saturn.radius_mean_km", s.radius_mean_km)?;
        let ratio = s.radius_mean_km / s.radius_equatorial_km;
        self.require(ratio <= 1.0, "saturn.radius_mean_km", || {
            format!(
                "mean radius {} km exceeds the equatorial radius {} km",
                s.radius_mean_km, s.radius_equatorial_km
            )
        })?;
        self.require(ratio >= MIN_SATURN_MEAN_OVER_EQUATORIAL_RADIUS, "saturn.radius_mean_km", || {
            format!(
                "mean radius {} km is {ratio:.3} of the equatorial radius {} km, below {MIN_SATURN_MEAN_OVER_EQUATORIAL_RADIUS} (flattening beyond any rotating fluid planet)",
                s.radius_mean_km, s.radius_equatorial_km
            )
        })?;
        self.positive("saturn.j2", s.j2)?;
        self.require(s.j2 < MAX_SATURN_J2, "saturn.j2", || {
            format!(
                "J2 = {} exceeds {MAX_SATURN_J2}, beyond a rotating fluid planet (k2 q/3)",
                s.j2
            )
        })?;
        self.finite("saturn.j4", s.j4)?;
        self.require(s.j4 <= 0.0 && s.j4.abs() < s.j2, "saturn.j4", || {
            format!("J4 = {} must be negative (or zero) and smaller in magnitude than J2 = {} (hydrostatic zonal series)", s.j4, s.j2)
        })?;
        self.finite("saturn.j6", s.j6)?;
        let j6_bound = if s.j4 != 0.0 { s.j4.abs() } else { s.j2 };
        self.require(s.j6 >= 0.0 && s.j6 < j6_bound, "saturn.j6", || {
            format!("J6 = {} must be positive (or zero) and smaller in magnitude than |J4| = {} (hydrostatic zonal series)", s.j6, s.j4.abs())
        })?;
        self.source("saturn.source", &s.source)
    }

    /// `tab:observ` of one body: positive values, 1σ bars non-negative and below the value,
    /// axes ordered a ≥ b ≥ c, (B − A)/C within (0, 1) (B ≤ C).
    fn observed(&self, k: &str, obs: &ObservedBody) -> Result<(), ParamsError> {
        for (name, u) in [
            ("b_minus_a_over_c", obs.b_minus_a_over_c),
            ("a_km", obs.a_km),
            ("b_km", obs.b_km),
            ("c_km", obs.c_km),
        ] {
            let path = format!("observations.{k}.{name}");
            self.positive(&format!("{path}.value"), u.value)?;
            for (bar, v) in [("plus", u.plus), ("minus", u.minus)] {
                self.require(
                    v.is_finite() && v >= 0.0 && v < u.value,
                    &format!("{path}.{bar}"),
                    || {
                        format!(
                            "a 1σ bar must be non-negative and below the value {}, got {v}",
                            u.value
                        )
                    },
                )?;
            }
        }
        let gamma = obs.libration_gamma_deg;
        let path = format!("observations.{k}.libration_gamma_deg");
        self.require(gamma.value.is_finite(), &format!("{path}.value"), || {
            format!(
                "the observed γ must be a finite angle in degrees, got {}",
                gamma.value
            )
        })?;
        for (bar, v) in [("plus", gamma.plus), ("minus", gamma.minus)] {
            self.require(v.is_finite() && v > 0.0, &format!("{path}.{bar}"), || {
                format!("a 1σ bar must be positive, got {v}")
            })?;
        }
        self.require(
            obs.b_minus_a_over_c.value < 1.0,
            &format!("observations.{k}.b_minus_a_over_c.value"),
            || {
                format!(
                    "(B − A)/C must be below 1 (B ≤ C), got {}",
                    obs.b_minus_a_over_c.value
                )
            },
        )?;
        self.require(
            obs.a_km.value >= obs.b_km.value,
            &format!("observations.{k}.b_km.value"),
            || {
                format!(
                    "semi-axes must be ordered a ≥ b ≥ c, got a = {} < b = {}",
                    obs.a_km.value, obs.b_km.value
                )
            },
        )?;
        self.require(
            obs.b_km.value >= obs.c_km.value,
            &format!("observations.{k}.c_km.value"),
            || {
                format!(
                    "semi-axes must be ordered a ≥ b ≥ c, got b = {} < c = {}",
                    obs.b_km.value, obs.c_km.value
                )
            },
        )?;
        self.source(&format!("observations.{k}.source"), &obs.source)
    }

    /// One satellite (`tab:param`) against physics and against its `tab:observ` entry: its bulk
    /// density, its radii, its moments, and the printed units of J2, C22 and the moments.
    fn satellite(&self, k: &str, sat: &Satellite, obs: &ObservedBody) -> Result<(), ParamsError> {
        let path = |name: &str| format!("{k}.{name}");
        self.satellite_density(&path, sat)?;
        self.satellite_radii(&path, sat, obs)?;
        self.satellite_moments(&path, sat, obs)?;
        self.satellite_printed_units(&path, sat)?;
        self.satellite_printed_coefficients(&path, sat)?;
        self.source(&path("source"), &sat.source)
    }

    /// Positive GM and radii, and a bulk density (from GM and the mean radius) within
    /// [`SATELLITE_DENSITY_RANGE_KG_M3`].
    fn satellite_density(&self, path: &dyn Fn(&str) -> String, sat: &Satellite) -> Result<(), ParamsError> {
        self.positive(&path("gm_km3_s2"), sat.gm_km3_s2)?;
        self.positive(&path("mean_radius_km"), sat.mean_radius_km)?;
        self.positive(&path("polar_radius_km"), sat.polar_radius_km)?;
        let volume_m3 = 4.0 / 3.0 * std::f64::consts::PI * (sat.mean_radius_km * 1e3).powi(3);
        let density = sat.gm_km3_s2 / GRAVITATIONAL_CONSTANT_KM3_KG_S2 / volume_m3;
        let (low, high) = SATELLITE_DENSITY_RANGE_KG_M3;
        self.require((low..=high).contains(&density), &path("gm_km3_s2"), || {
            format!(
                "GM {} km³/s² with the mean radius {} km gives a density of {density:.0} kg/m³, outside [{low}, {high}]",
                sat.gm_km3_s2, sat.mean_radius_km
            )
        })
    }

    /// Radii: c ≤ (abc)^{1/3} ≤ a for an ellipsoid, and agreement with `tab:observ` within
    /// [`OBSERVATION_AGREEMENT_SIGMAS`].
    fn satellite_radii(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
        obs: &ObservedBody,
    ) -> Result<(), ParamsError> {
        self.require(
            sat.polar_radius_km <= sat.mean_radius_km,
            &path("polar_radius_km"),
            || {
                format!(
                    "the polar radius {} km exceeds the mean radius {} km",
                    sat.polar_radius_km, sat.mean_radius_km
                )
            },
        )?;
        self.require(
            sat.mean_radius_km <= obs.a_km.value,
            &path("mean_radius_km"),
            || {
                format!(
                    "the mean radius {} km exceeds the largest semi-axis a = {} km (tab:observ)",
                    sat.mean_radius_km, obs.a_km.value
                )
            },
        )?;
        self.satellite_radii_as_observed(path, sat, obs)
    }

    /// The mean radius against (a b c)^{1/3} and the polar radius against c of `tab:observ`.
    fn satellite_radii_as_observed(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
        obs: &ObservedBody,
    ) -> Result<(), ParamsError> {
        let bar = |u: &Uncertain| u.plus.max(u.minus);
        let observed_mean = (obs.a_km.value * obs.b_km.value * obs.c_km.value).cbrt();
        let relative_sigma = ((bar(&obs.a_km) / obs.a_km.value).powi(2)
            + (bar(&obs.b_km) / obs.b_km.value).powi(2)
            + (bar(&obs.c_km) / obs.c_km.value).powi(2))
        .sqrt()
            / 3.0;
        self.require(
            (sat.mean_radius_km / observed_mean - 1.0).abs() <= OBSERVATION_AGREEMENT_SIGMAS * relative_sigma,
            &path("mean_radius_km"),
            || {
                format!(
                    "the mean radius {} km differs from (a b c)^(1/3) = {observed_mean:.2} km of tab:observ by more than {OBSERVATION_AGREEMENT_SIGMAS}σ ({:.2} km)",
                    sat.mean_radius_km,
                    OBSERVATION_AGREEMENT_SIGMAS * relative_sigma * observed_mean
                )
            },
        )?;
        self.require(
            (sat.polar_radius_km - obs.c_km.value).abs() <= OBSERVATION_AGREEMENT_SIGMAS * bar(&obs.c_km),
            &path("polar_radius_km"),
            || {
                format!(
                    "the polar radius {} km differs from c = {} ± {} km of tab:observ by more than {OBSERVATION_AGREEMENT_SIGMAS}σ",
                    sat.polar_radius_km,
                    obs.c_km.value,
                    bar(&obs.c_km)
                )
            },
        )
    }

    /// Moments: positive, at most a thin shell's, strictly ordered A < B < C (a triaxial body:
    /// γ2 = (B − A)/2C > 0 gives the libration its restoring torque, γ1 > 0 the obliquity
    /// its own; equ:gama1, equ:gama2), triangle inequality A + B ≥ C, and (B − A)/C as observed.
    fn satellite_moments(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
        obs: &ObservedBody,
    ) -> Result<(), ParamsError> {
        for (name, v) in [
            ("a_over_mr2", sat.a_over_mr2),
            ("b_over_mr2", sat.b_over_mr2),
            ("c_over_mr2", sat.c_over_mr2),
        ] {
            self.positive(&path(name), v)?;
            self.require(v <= MAX_MOMENT_OVER_MR2, &path(name), || {
                format!("{v} exceeds 2/3, the moment of a thin spherical shell of the mean radius")
            })?;
        }
        self.satellite_moments_ordered(path, sat)?;
        let u = obs.b_minus_a_over_c;
        let from_moments = sat.b_minus_a_over_c();
        let sigma = if from_moments > u.value { u.plus } else { u.minus };
        self.require(
            (from_moments - u.value).abs() <= OBSERVATION_AGREEMENT_SIGMAS * sigma,
            &path("b_over_mr2"),
            || {
                format!(
                    "(B − A)/C = {from_moments:.4} from the moments differs from tab:observ's {} (+{} −{}) by more than {OBSERVATION_AGREEMENT_SIGMAS}σ",
                    u.value, u.plus, u.minus
                )
            },
        )
    }

    /// A < B < C, and A + B ≥ C.
    fn satellite_moments_ordered(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
    ) -> Result<(), ParamsError> {
        self.require(sat.a_over_mr2 < sat.b_over_mr2, &path("a_over_mr2"), || {
            format!(
                "A < B required for a triaxial body (B − A > 0, equ:gama2), got A/MR² = {} ≥ B/MR² = {}",
                sat.a_over_mr2, sat.b_over_mr2
            )
        })?;
        self.require(sat.b_over_mr2 < sat.c_over_mr2, &path("b_over_mr2"), || {
            format!(
                "B < C required for a triaxial body (C − A > C − B > 0, equ:gama1), got B/MR² = {} ≥ C/MR² = {}",
                sat.b_over_mr2, sat.c_over_mr2
            )
        })?;
        self.require(
            sat.a_over_mr2 + sat.b_over_mr2 >= sat.c_over_mr2,
            &path("c_over_mr2"),
            || {
                format!(
                    "the moments violate the triangle inequality A + B ≥ C ({} + {} < {})",
                    sat.a_over_mr2, sat.b_over_mr2, sat.c_over_mr2
                )
            },
        )
    }

    /// Printed units: powers of ten leaving at least three significant digits.
    fn satellite_printed_units(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
    ) -> Result<(), ParamsError> {
        for (name, value_name, unit, value) in [
            ("j2", "j2", sat.j2_printed_unit, sat.j2),
            ("c22", "c22", sat.c22_printed_unit, sat.c22),
            ("moments", "c_over_mr2", sat.moments_printed_unit, sat.c_over_mr2),
        ] {
            let unit_path = path(&format!("{name}_printed_unit"));
            self.positive(&unit_path, unit)?;
            self.finite(&path(value_name), value)?;
            let exponent = unit.log10();
            self.require((exponent - exponent.round()).abs() < 1e-9, &unit_path, || {
                format!("a printed unit is a power of ten (one unit of the last printed digit), got {unit}")
            })?;
            self.require(unit * MIN_UNITS_IN_PRINTED_VALUE <= value.abs(), &unit_path, || {
                format!(
                    "a unit of {unit} leaves fewer than {MIN_UNITS_IN_PRINTED_VALUE} units in {name} = {value} (tab:param prints three or four digits)"
                )
            })?;
        }
        Ok(())
    }

    /// J2 and C22 as printed agree with the moments (`equ:gama1`, `equ:gama2`) to half a unit of
    /// their last printed digit.
    fn satellite_printed_coefficients(
        &self,
        path: &dyn Fn(&str) -> String,
        sat: &Satellite,
    ) -> Result<(), ParamsError> {
        let j2_moments = sat.j2_from_moments();
        self.require((j2_moments - sat.j2).abs() <= 0.5 * sat.j2_printed_unit * (1.0 + 1e-9), &path("j2"), || {
            format!(
                "J2 = {} is inconsistent with the moments (equ:gama1 gives {j2_moments:.6e}) beyond half a printed unit ({})",
                sat.j2, sat.j2_printed_unit
            )
        })?;
        let c22_moments = sat.c22_from_moments();
        self.require((c22_moments - sat.c22).abs() <= 0.5 * sat.c22_printed_unit * (1.0 + 1e-9), &path("c22"), || {
            format!(
                "C22 = {} is inconsistent with the moments (equ:gama2 gives {c22_moments:.6e}) beyond half a printed unit ({})",
                sat.c22, sat.c22_printed_unit
            )
        })
    }

    /// `tab:lapla`: Saturn's GM agreeing with `tab:param`'s ([`SATURN_GM_AGREEMENT`]), at least
    /// one perturber, each named once, with a positive GM, an orbit outside Saturn and a sine of
    /// inclination in [0, 1].
    fn laplace(&self, l: &LaplaceInputs, saturn: &Saturn) -> Result<(), ParamsError> {
        self.positive("laplace.saturn_gm_km3_s2", l.saturn_gm_km3_s2)?;
        self.require(
            (l.saturn_gm_km3_s2 / saturn.gm_km3_s2 - 1.0).abs() <= SATURN_GM_AGREEMENT,
            "laplace.saturn_gm_km3_s2",
            || {
                format!(
                    "Saturn's GM {} km³/s² differs from saturn.gm_km3_s2 = {} by more than {SATURN_GM_AGREEMENT} (relative)",
                    l.saturn_gm_km3_s2, saturn.gm_km3_s2
                )
            },
        )?;
        self.require(!l.perturber.is_empty(), "laplace.perturber", || {
            "at least one perturber is needed: the Laplace plane (tab:lapla) is set by them".to_string()
        })?;
        for (i, p) in l.perturber.iter().enumerate() {
            let path = |name: &str| format!("laplace.perturber[{i}].{name}");
            self.require(!p.name.trim().is_empty(), &path("name"), || {
                "must not be empty".to_string()
            })?;
            self.require(
                !l.perturber[..i].iter().any(|q| q.name == p.name),
                &path("name"),
                || format!("`{}` is listed twice (its field would count twice)", p.name),
            )?;
            self.positive(&path("gm_km3_s2"), p.gm_km3_s2)?;
            self.positive(&path("semi_major_axis_km"), p.semi_major_axis_km)?;
            self.require(
                p.semi_major_axis_km > saturn.radius_equatorial_km,
                &path("semi_major_axis_km"),
                || {
                    format!(
                        "{}: a = {} km lies inside Saturn (equatorial radius {} km)",
                        p.name, p.semi_major_axis_km, saturn.radius_equatorial_km
                    )
                },
            )?;
            self.require(
                (0.0..=1.0).contains(&p.sin_inclination),
                &path("sin_inclination"),
                || format!("{}: must lie in [0, 1], got {}", p.name, p.sin_inclination),
            )?;
        }
        self.source("laplace.source", &l.source)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_body_parses_from_its_name_and_an_unknown_name_lists_the_valid_ones() {
        for body in Body::BOTH {
            assert_eq!(body.name().parse::<Body>(), Ok(body));
            assert_eq!(body.key().parse::<Body>(), Ok(body));
        }
        let error = "Jupiter".parse::<Body>().unwrap_err();
        assert_eq!(
            error.to_string(),
            "unknown body `Jupiter`; expected Janus or Epimetheus"
        );
    }

    #[test]
    fn built_in_parameters_are_valid() {
        let p = Parameters::paper_default().expect("built-in parameters must validate");
        assert_eq!(p.laplace.perturber.len(), 9);
    }

    #[test]
    fn perturber_rings_are_on_unless_the_file_switches_them_off() {
        let shipped = DEFAULT_PARAMETERS_TOML;
        let without_section = shipped.split("[ephemeris_model]").next().unwrap();
        assert!(
            Parameters::from_toml_str(without_section, "no section")
                .unwrap()
                .ephemeris_model
                .perturber_rings
        );
        let empty_section = format!("{without_section}[ephemeris_model]\n");
        assert!(
            Parameters::from_toml_str(&empty_section, "empty section")
                .unwrap()
                .ephemeris_model
                .perturber_rings
        );
        let off = format!("{without_section}[ephemeris_model]\nperturber_rings = false\n");
        assert!(
            !Parameters::from_toml_str(&off, "off")
                .unwrap()
                .ephemeris_model
                .perturber_rings
        );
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
        let err = with_edit("a_over_mr2 = 0.360", "a_over_mr2 = 0.410")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("janus.a_over_mr2") && err.contains("edited.toml"),
            "{err}"
        );
    }

    #[test]
    fn inconsistent_j2_is_rejected() {
        let err = with_edit("j2 = 8.65e-2", "j2 = 8.70e-2").unwrap_err().to_string();
        assert!(err.contains("janus.j2"), "{err}");
    }

    #[test]
    fn negative_mass_is_rejected() {
        let err = with_edit("gm_km3_s2 = 0.03513", "gm_km3_s2 = -0.03513")
            .unwrap_err()
            .to_string();
        assert!(err.contains("epimetheus.gm_km3_s2"), "{err}");
    }

    #[test]
    fn unknown_field_is_a_parse_error_naming_the_file() {
        let text = DEFAULT_PARAMETERS_TOML.replacen("[janus]", "[janus]\nmass_typo = 1.0", 1);
        let err = Parameters::from_toml_str(&text, "typo.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("typo.toml") && err.contains("mass_typo"), "{err}");
    }

    #[test]
    fn missing_file_names_the_path() {
        let err = Parameters::from_toml_file("/nonexistent/params.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("/nonexistent/params.toml"), "{err}");
    }
}
