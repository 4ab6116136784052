//! The built-in ephemeris: the N-body integration (`nbody`) started from the initial
//! elements fitted to the paper's orbital representation (`fit`), committed as
//! `data/ephemeris-fit.toml` and rerun by `cargo run --release --bin ephemeris -- --fit`.

use super::fit::{FitError, FitResult, InitialElements};
use super::nbody::{NbodyError, SaturnSystemModel};
use super::{integrate_ephemeris, EphemerisConfig, EphemerisError, IntegrationSummary, SampledEphemeris};
use crate::params::Parameters;

/// The committed fit, embedded at build time.
pub const EMBEDDED_FIT_TOML: &str = include_str!("../../data/ephemeris-fit.toml");

/// Errors of the built-in ephemeris.
#[derive(Debug, thiserror::Error)]
pub enum BuiltinError {
    #[error("fit file {origin}: {source}")]
    Fit {
        origin: String,
        #[source]
        source: toml::de::Error,
    },
    #[error("{0}")]
    Ephemeris(#[from] EphemerisError),
    /// The Saturn-system model of the parameters.
    #[error("{0}")]
    Model(#[source] NbodyError),
    /// The Cartesian state of the initial elements.
    #[error("{0}")]
    InitialState(#[source] FitError),
}

/// Parses a fit file.
pub fn parse_fit(text: &str, origin: &str) -> Result<FitResult, BuiltinError> {
    toml::from_str(text).map_err(|source| BuiltinError::Fit {
        origin: origin.into(),
        source,
    })
}

/// The committed fitted initial elements.
pub fn committed_initial_elements() -> Result<InitialElements, BuiltinError> {
    Ok(parse_fit(EMBEDDED_FIT_TOML, "data/ephemeris-fit.toml (built in)")?.fitted)
}

/// Integrates the built-in ephemeris from `initial` over `config` (default 1950–2050 at 1 h).
pub fn builtin_ephemeris(
    params: &Parameters,
    initial: &InitialElements,
    config: &EphemerisConfig,
) -> Result<(SampledEphemeris, IntegrationSummary, SaturnSystemModel), BuiltinError> {
    let model = SaturnSystemModel::from_parameters(params).map_err(BuiltinError::Model)?;
    let state = initial.state(&model).map_err(BuiltinError::InitialState)?;
    let (eph, summary) = integrate_ephemeris(&model, &state, 0.0, config)?;
    Ok((eph, summary, model))
}
