//! Result keys `<label>/<row>/<column>`: the one name a number has in `data/published/`, in
//! the sections' artifacts and in `results.json` (e.g. `tab:propmod/phi/frequency`). The error
//! bar printed with a number is keyed `<label>/<row>/<column>/<part>`, the part `sigma` (±),
//! `plus` or `minus` (an asymmetric pair). A key is parsed once, where it enters, and carried
//! typed from there on.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// A parsed result key.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ResultKey {
    /// LaTeX label (`tab:smajan`, `fig:errepime`) or `text:<topic>`.
    pub label: String,
    /// Row name, or the integer combination of a term-table row (`1,-1,0`).
    pub row: String,
    /// Column name.
    pub column: String,
    /// The part of the number's printed error bar this key names, if it names one.
    pub bar: Option<BarPart>,
}

pub use crate::paper::published::BarPart;

/// A key that is not `<label>/<row>/<column>` with three non-empty parts.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("result key `{given}` is not <label>/<row>/<column>[/sigma|plus|minus] with non-empty parts")]
pub struct KeyError {
    pub given: String,
}

impl ResultKey {
    pub fn new(label: impl Into<String>, row: impl Into<String>, column: impl Into<String>) -> Self {
        ResultKey {
            label: label.into(),
            row: row.into(),
            column: column.into(),
            bar: None,
        }
    }

    /// The key of the part `bar` of this number's printed error bar.
    pub fn with_bar(&self, bar: BarPart) -> Self {
        ResultKey {
            bar: Some(bar),
            ..self.clone()
        }
    }
}

impl FromStr for ResultKey {
    type Err = KeyError;
    fn from_str(text: &str) -> Result<Self, KeyError> {
        let error = || KeyError {
            given: text.to_string(),
        };
        let mut parts = text.splitn(4, '/');
        let (Some(label), Some(row), Some(column)) = (parts.next(), parts.next(), parts.next()) else {
            return Err(error());
        };
        if label.is_empty() || row.is_empty() || column.is_empty() {
            return Err(error());
        }
        let bar = match parts.next() {
            None => None,
            Some(part) => Some(BarPart::parse(part).ok_or_else(error)?),
        };
        Ok(ResultKey {
            bar,
            ..ResultKey::new(label, row, column)
        })
    }
}

impl fmt::Display for ResultKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}/{}", self.label, self.row, self.column)?;
        match self.bar {
            Some(bar) => write!(f, "/{}", bar.as_str()),
            None => Ok(()),
        }
    }
}

impl Serialize for ResultKey {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for ResultKey {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_and_print_back() {
        for text in [
            "tab:propmod/phi/frequency",
            "tab:smajan/1,-1,-1/amplitude",
            "text:drift/Janus:e/value_at_J2000",
            "tab:uncert/gamma/Epimetheus/plus",
            "text:drift/Janus:e/value_at_J2000/sigma",
        ] {
            let key: ResultKey = text.parse().unwrap();
            assert_eq!(key.to_string(), text);
        }
        let key: ResultKey = "tab:compamplibra/Epimetheus:gamma/Analytical 1".parse().unwrap();
        assert_eq!(
            (key.label.as_str(), key.row.as_str(), key.column.as_str()),
            ("tab:compamplibra", "Epimetheus:gamma", "Analytical 1")
        );
        let bar: ResultKey = "tab:uncert/gamma/Janus/sigma".parse().unwrap();
        assert_eq!(bar.bar, Some(BarPart::Sigma));
        assert_eq!(
            bar,
            ResultKey::new("tab:uncert", "gamma", "Janus").with_bar(BarPart::Sigma)
        );
        for bad in [
            "",
            "tab:x",
            "tab:x/row",
            "tab:x//col",
            "/r/c",
            "tab:x/r/c/d",
            "tab:x/r/c/sigma/plus",
        ] {
            assert!(bad.parse::<ResultKey>().is_err(), "{bad}");
        }
    }
}
