//! The known deviations (`data/known-deviations.toml`): cells that lie outside their tolerance
//! with no cause found, listed with the value they had when listed and what was tried. Like a
//! strict expected failure, a listed cell passes `report --check` only while its value stays
//! where it was listed (within the golden snapshot's tolerance) and it still deviates without a
//! cause; an unlisted unexplained deviation fails, and so does a listing that no longer matches.

use super::golden::{GOLDEN_ABS_FLOOR, GOLDEN_REL};
use crate::key::ResultKey;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One listed deviation.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnownDeviation {
    /// The result key of the cell.
    pub key: ResultKey,
    /// Our value when it was listed, in the published unit.
    pub value: f64,
    /// What was tried to find the cause, with the numbers measured.
    pub tried: String,
}

impl KnownDeviation {
    /// Whether `value` is still the listed one (the golden snapshot's tolerance).
    pub fn still_at(&self, value: f64) -> bool {
        let d = (value - self.value).abs();
        d <= GOLDEN_REL * value.abs().max(self.value.abs()) || d <= GOLDEN_ABS_FLOOR
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct KnownFile {
    #[serde(rename = "deviation", default)]
    deviations: Vec<KnownDeviation>,
}

/// Errors of the known-deviations file.
#[derive(Debug, thiserror::Error)]
pub enum KnownError {
    #[error("cannot read known deviations {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("known deviations {path}: {message}")]
    Parse { path: PathBuf, message: String },
}

/// The listed deviations, by key.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KnownDeviations {
    pub path: PathBuf,
    pub by_key: BTreeMap<ResultKey, KnownDeviation>,
}

/// The default place of the file: `known-deviations.toml` beside the policy file.
pub fn default_known_path(policy_path: &Path) -> PathBuf {
    policy_path
        .parent()
        .unwrap_or(Path::new("."))
        .join("known-deviations.toml")
}

impl KnownDeviations {
    /// Reads the file; a missing file lists nothing.
    pub fn load(path: &Path) -> Result<Self, KnownError> {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(KnownDeviations {
                    path: path.to_path_buf(),
                    by_key: BTreeMap::new(),
                })
            }
            Err(source) => {
                return Err(KnownError::Io {
                    path: path.to_path_buf(),
                    source,
                })
            }
        };
        Self::parse(&text, path)
    }

    /// Parses the text of the file (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, KnownError> {
        let parse_error = |message: String| KnownError::Parse {
            path: path.to_path_buf(),
            message,
        };
        let file: KnownFile = toml::from_str(text).map_err(|e| parse_error(e.to_string()))?;
        let mut by_key = BTreeMap::new();
        for d in file.deviations {
            if d.tried.trim().len() < 20 {
                return Err(parse_error(format!(
                    "`{}`: say what was tried (at least a sentence)",
                    d.key
                )));
            }
            if !d.value.is_finite() {
                return Err(parse_error(format!(
                    "`{}`: the listed value must be finite",
                    d.key
                )));
            }
            if let Some(old) = by_key.insert(d.key.clone(), d) {
                return Err(parse_error(format!("`{}` is listed twice", old.key)));
            }
        }
        Ok(KnownDeviations {
            path: path.to_path_buf(),
            by_key,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_need_a_reason_and_a_single_listing() {
        let path = Path::new("known.toml");
        let ok = "[[deviation]]\nkey = \"tab:x/r/c\"\nvalue = 1.5\ntried = \"two conventions, both computed here\"\n";
        let known = KnownDeviations::parse(ok, path).unwrap();
        assert!(known.by_key[&"tab:x/r/c".parse::<ResultKey>().unwrap()].still_at(1.5 * (1.0 + 1e-12)));
        assert!(!known.by_key[&"tab:x/r/c".parse::<ResultKey>().unwrap()].still_at(1.5 * (1.0 + 1e-6)));
        let terse = ok.replace("two conventions, both computed here", "none");
        assert!(KnownDeviations::parse(&terse, path).is_err());
        let twice = format!("{ok}{ok}");
        assert!(KnownDeviations::parse(&twice, path)
            .unwrap_err()
            .to_string()
            .contains("twice"));
    }
}
