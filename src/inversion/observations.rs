//! The observed physical librations the inversion inverts (`data/observations.toml`): for each
//! body and each reference, the amplitude γ of the forced libration at the orbital period (the
//! quantity of `equ:libfor` and `tab:compobserv`), its 1σ error, the sign convention and the
//! reference. Read and validated like `data/parameters.toml` ([`crate::params`]): a bad entry is
//! refused with the file and the entry's id (or its position) named.

use crate::params::Body;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::Path;

/// The built-in observation file.
pub const DEFAULT_OBSERVATIONS_TOML: &str = include_str!("../../data/observations.toml");

/// Why an observation file is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservationsError {
    #[error("cannot read observation file {path}: {message}")]
    Io { path: String, message: String },
    #[error("observation file {origin}: {message}")]
    Parse { origin: String, message: String },
    #[error("observation file {origin}: entry `{entry}`: {reason}")]
    Invalid {
        origin: String,
        entry: String,
        reason: String,
    },
}

/// One entry as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLibration {
    id: String,
    set: String,
    body: String,
    gamma_deg: f64,
    sigma_deg: f64,
    sign_convention: String,
    reference: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    libration: Vec<RawLibration>,
}

/// One observed libration, validated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObservedLibration {
    pub id: String,
    /// The observation set (one reference) the entry belongs to, e.g. `ttb2009`.
    pub set: String,
    pub body: Body,
    /// Signed amplitude of the sin M term (deg), negative in anti-phase with the forcing.
    pub gamma_deg: f64,
    /// 1σ error (deg), positive.
    pub sigma_deg: f64,
    pub sign_convention: String,
    pub reference: String,
}

/// The validated observation file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observations {
    pub entries: Vec<ObservedLibration>,
}

impl Observations {
    /// The built-in `data/observations.toml`.
    pub fn paper_default() -> Result<Self, ObservationsError> {
        Self::from_toml_str(DEFAULT_OBSERVATIONS_TOML, "data/observations.toml (built in)")
    }

    /// Reads and validates an observation file.
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<Self, ObservationsError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ObservationsError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates; `origin` names the text in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ObservationsError> {
        let raw: RawFile = toml::from_str(text).map_err(|e| ObservationsError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        let invalid = |entry: &str, reason: String| ObservationsError::Invalid {
            origin: origin.to_string(),
            entry: entry.to_string(),
            reason,
        };
        let mut ids = BTreeSet::new();
        let mut pairs = BTreeSet::new();
        let mut entries = Vec::with_capacity(raw.libration.len());
        for (k, r) in raw.libration.into_iter().enumerate() {
            let name = if r.id.trim().is_empty() {
                format!("#{} (no id)", k + 1)
            } else {
                r.id.clone()
            };
            if r.id.trim().is_empty() {
                return Err(invalid(&name, "`id` must not be empty".into()));
            }
            if !ids.insert(r.id.clone()) {
                return Err(invalid(&name, "duplicate id".into()));
            }
            let body = match r.body.as_str() {
                "Janus" => Body::Janus,
                "Epimetheus" => Body::Epimetheus,
                other => {
                    return Err(invalid(
                        &name,
                        format!("unknown body `{other}`; expected Janus or Epimetheus"),
                    ))
                }
            };
            if !r.gamma_deg.is_finite() {
                return Err(invalid(
                    &name,
                    format!("`gamma_deg` must be finite, got {}", r.gamma_deg),
                ));
            }
            if !(r.sigma_deg.is_finite() && r.sigma_deg > 0.0) {
                return Err(invalid(
                    &name,
                    format!(
                        "`sigma_deg` must be a positive finite number, got {}",
                        r.sigma_deg
                    ),
                ));
            }
            for (field, text) in [
                ("set", &r.set),
                ("sign_convention", &r.sign_convention),
                ("reference", &r.reference),
            ] {
                if text.trim().is_empty() {
                    return Err(invalid(&name, format!("`{field}` must not be empty")));
                }
            }
            if !pairs.insert((r.set.clone(), body)) {
                return Err(invalid(
                    &name,
                    format!("a second entry for {} in set `{}`", body.name(), r.set),
                ));
            }
            entries.push(ObservedLibration {
                id: r.id,
                set: r.set,
                body,
                gamma_deg: r.gamma_deg,
                sigma_deg: r.sigma_deg,
                sign_convention: r.sign_convention,
                reference: r.reference,
            });
        }
        Ok(Observations { entries })
    }

    /// The observation sets, in file order of their first entry.
    pub fn sets(&self) -> Vec<String> {
        let mut out: Vec<String> = vec![];
        for e in &self.entries {
            if !out.contains(&e.set) {
                out.push(e.set.clone());
            }
        }
        out
    }

    /// The entry of `body` in `set`.
    pub fn of(&self, set: &str, body: Body) -> Option<&ObservedLibration> {
        self.entries.iter().find(|e| e.set == set && e.body == body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_edit(from: &str, to: &str) -> Result<Observations, ObservationsError> {
        let text = DEFAULT_OBSERVATIONS_TOML.replacen(from, to, 1);
        assert_ne!(text, DEFAULT_OBSERVATIONS_TOML, "edit {from} not applied");
        Observations::from_toml_str(&text, "edited.toml")
    }

    #[test]
    fn the_built_in_file_holds_both_sets_for_both_bodies() {
        let obs = Observations::paper_default().unwrap();
        assert_eq!(obs.sets(), vec!["ttb2009".to_string(), "lainey2023".to_string()]);
        let e = obs.of("lainey2023", Body::Epimetheus).unwrap();
        assert_eq!((e.gamma_deg, e.sigma_deg), (-6.0, 0.6));
        let j = obs.of("ttb2009", Body::Janus).unwrap();
        assert_eq!((j.gamma_deg, j.sigma_deg), (-0.3, 0.9));
    }

    #[test]
    fn zero_sigma_is_refused_naming_the_entry() {
        let err = with_edit("sigma_deg = 0.16", "sigma_deg = 0.0").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `lainey2023-janus`: `sigma_deg` must be a positive finite number, got 0"
        );
    }

    #[test]
    fn negative_sigma_is_refused_naming_the_entry() {
        let err = with_edit("sigma_deg = 1.2", "sigma_deg = -1.2").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `ttb2009-epimetheus`: `sigma_deg` must be a positive finite number, got -1.2"
        );
    }

    #[test]
    fn nan_gamma_is_refused_naming_the_entry() {
        let err = with_edit("gamma_deg = -6.0", "gamma_deg = nan").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `lainey2023-epimetheus`: `gamma_deg` must be finite, got NaN"
        );
    }

    #[test]
    fn unknown_body_is_refused_naming_the_entry() {
        let err = with_edit("body = \"Janus\"", "body = \"Pandora\"").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `ttb2009-janus`: unknown body `Pandora`; expected Janus or Epimetheus"
        );
    }

    #[test]
    fn duplicate_id_is_refused_naming_the_entry() {
        let err = with_edit("id = \"lainey2023-janus\"", "id = \"ttb2009-janus\"").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `ttb2009-janus`: duplicate id"
        );
    }

    #[test]
    fn two_entries_for_one_body_in_one_set_are_refused() {
        let err = with_edit("set = \"lainey2023\"", "set = \"ttb2009\"").unwrap_err();
        assert_eq!(
            err.to_string(),
            "observation file edited.toml: entry `lainey2023-janus`: a second entry for Janus in set `ttb2009`"
        );
    }

    #[test]
    fn unknown_field_and_missing_file_name_the_file() {
        let text = DEFAULT_OBSERVATIONS_TOML.replacen("sigma_deg = 0.9", "sigma_deg = 0.9\nsgima = 1", 1);
        let err = Observations::from_toml_str(&text, "typo.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("observation file typo.toml: ") && err.contains("sgima"),
            "{err}"
        );
        let err = Observations::from_toml_file("/nonexistent/obs.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("cannot read observation file /nonexistent/obs.toml"),
            "{err}"
        );
    }
}
