//! The paper's published orbital representation (`tab:propmod` with the series of
//! `tab:smajan`, `tab:smaepim`, `tab:lambjan`, `tab:lambepim`, `tab:zjan`, `tab:zepim`,
//! `tab:zetajan`, `tab:zetaepim`), assembled into element series.
//!
//! This is the one place where published numbers are turned into an *input*: the built-in
//! ephemeris stands in for the JPL HORIZONS data the paper used and is calibrated to this
//! representation. Results regenerated from the built-in ephemeris are therefore
//! not independent of these tables; with a real HORIZONS table or SPK kernel they are.

use crate::ephemeris::representation::{BodyRepresentation, OrbitalRepresentation};
use crate::key::{Column, Label};
use crate::naff::combination::SeriesConvention;
use crate::naff::series::{QuasiPeriodicSeries, SeriesTerm};
use crate::paper::published::{PublishedSet, SeriesKind};
use crate::params::Body;
use crate::units::{convert, Unit};
use std::collections::BTreeMap;

/// Errors assembling the representation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RepresentationError {
    #[error("published table `{0}` is missing")]
    MissingTable(String),
    #[error("published value `{0}` is missing")]
    MissingValue(String),
    #[error("`{key}`: {reason}")]
    Bad { key: String, reason: String },
}

/// Sign relating the paper's sine tables to A sin(Σ k_i (ω_i t + θ_i)) with the phases θ_i
/// of `tab:propmod`.
///
/// Kepler's third law ties the slow part of the mean longitude to that of the semi-major
/// axis: δλ = −(3/2)(n/a)∫δa dt. With a_J ∋ +13.182 cos φ (`tab:smajan`) it requires
/// λ_J ∋ −0.548 sin φ, while `tab:lambjan` prints +0.55346; with a_E ∋ −47.500 cos φ it
/// requires λ_E ∋ +1.97 sin φ, while `tab:lambepim` prints −1.99423. The magnitudes agree
/// to 1 %, the signs are opposite in both tables, and the mean motions of `tab:meanmotion`
/// (Janus faster than λ before the 2002 swap) side with the cosine tables. So the sine
/// tables are read as −A sin(...).
pub const PAPER_SINE_SIGN: f64 = -1.0;

/// Proper modes of `tab:propmod`: name → (frequency rad/y, phase rad at J2000).
pub fn published_proper_modes(
    published: &PublishedSet,
) -> Result<BTreeMap<String, (f64, f64)>, RepresentationError> {
    let mut modes = BTreeMap::new();
    for name in [
        "lambda", "phi", "varpi_J", "varpi_E", "Omega_J", "Omega_E", "omega",
    ] {
        let get = |column: Column, unit: Unit| -> Result<f64, RepresentationError> {
            let key = Label::new("tab:propmod").key(name, column);
            let v = published
                .get(&key)
                .ok_or_else(|| RepresentationError::MissingValue(key.to_string()))?;
            convert(v.value, v.unit, unit).ok_or(RepresentationError::Bad {
                key: key.to_string(),
                reason: format!("unit {} is not {unit}", v.unit),
            })
        };
        modes.insert(
            name.to_string(),
            (
                get(Column::Frequency, Unit::RadPerYear)?,
                get(Column::Phase, Unit::Rad)?,
            ),
        );
    }
    Ok(modes)
}

fn series_from_table(
    published: &PublishedSet,
    label: &str,
    amplitude_unit: Unit,
    modes: &BTreeMap<String, (f64, f64)>,
) -> Result<QuasiPeriodicSeries, RepresentationError> {
    let table = published
        .table(label)
        .ok_or_else(|| RepresentationError::MissingTable(label.into()))?;
    let names = table.combination.clone().ok_or(RepresentationError::Bad {
        key: label.into(),
        reason: "not a term table".into(),
    })?;
    let convention = match table.series {
        Some(SeriesKind::Cosine) => SeriesConvention::Cosine,
        Some(SeriesKind::Sine) => SeriesConvention::Sine,
        Some(SeriesKind::Complex) => SeriesConvention::Exponential,
        None => {
            return Err(RepresentationError::Bad {
                key: label.into(),
                reason: "series kind not given".into(),
            })
        }
    };
    let mut series = QuasiPeriodicSeries::new(convention, 0.0);
    for v in table.values.iter().filter(|v| v.column == Column::Amplitude) {
        let k = v.combination_multipliers().ok_or(RepresentationError::Bad {
            key: v.key.to_string(),
            reason: "row is not an integer combination".into(),
        })?;
        let (mut frequency, mut phase_rad) = (0.0, 0.0);
        for (ki, name) in k.iter().zip(&names) {
            let (w, th) = modes.get(name).ok_or(RepresentationError::Bad {
                key: v.key.to_string(),
                reason: format!("unknown mode {name}"),
            })?;
            frequency += *ki as f64 * w;
            phase_rad += *ki as f64 * th;
        }
        let printed = convert(v.value, v.unit, amplitude_unit).ok_or(RepresentationError::Bad {
            key: v.key.to_string(),
            reason: format!("unit {} is not {amplitude_unit}", v.unit),
        })?;
        let amplitude = match convention {
            SeriesConvention::Sine => PAPER_SINE_SIGN * printed,
            _ => printed,
        };
        series.terms.push(SeriesTerm {
            frequency,
            amplitude,
            phase_rad,
        });
    }
    Ok(series)
}

/// The tables of the paper's orbital representation, which the built-in ephemeris is fitted to
/// (`tab:propmod` and the a, λ, z, ζ series of both bodies).
pub const FITTED_TABLES: [&str; 9] = [
    "tab:propmod",
    "tab:smajan",
    "tab:smaepim",
    "tab:lambjan",
    "tab:lambepim",
    "tab:zjan",
    "tab:zepim",
    "tab:zetajan",
    "tab:zetaepim",
];

/// The representation printed in the paper, for both bodies.
pub fn published_orbital_representation(
    published: &PublishedSet,
) -> Result<OrbitalRepresentation, RepresentationError> {
    let modes = published_proper_modes(published)?;
    let (lambda_rate, lambda_phase) = modes["lambda"];
    let body = |b: Body| -> Result<BodyRepresentation, RepresentationError> {
        let (sma, lam, z, zeta, longitude_offset) = match b {
            Body::Janus => ("tab:smajan", "tab:lambjan", "tab:zjan", "tab:zetajan", 0.0),
            // tab:lambepim is the mean longitude of Epimetheus after removal of λ − π.
            Body::Epimetheus => (
                "tab:smaepim",
                "tab:lambepim",
                "tab:zepim",
                "tab:zetaepim",
                -std::f64::consts::PI,
            ),
        };
        let mut mean_longitude_rad = series_from_table(published, lam, Unit::Rad, &modes)?;
        mean_longitude_rad.linear_rate = lambda_rate;
        mean_longitude_rad.linear_offset = lambda_phase + longitude_offset;
        Ok(BodyRepresentation {
            body: b,
            semi_major_axis_km: series_from_table(published, sma, Unit::Km, &modes)?,
            mean_longitude_rad,
            eccentricity_vector: series_from_table(published, z, Unit::One, &modes)?,
            inclination_vector: series_from_table(published, zeta, Unit::One, &modes)?,
        })
    };
    Ok(OrbitalRepresentation {
        janus: body(Body::Janus)?,
        epimetheus: body(Body::Epimetheus)?,
        origin: "the paper's published orbital representation (tab:propmod and the a, λ, z, ζ tables)".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn representation_is_assembled_from_the_published_tables() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data/published");
        let set = crate::paper::published::load_published_dir(dir).unwrap();
        let rep = published_orbital_representation(&set).unwrap();
        // Both semi-major axes have their constant term and a slow libration term; the
        // Janus one has 21 printed terms and the Epimetheus one 18 (the duplicated N = 15).
        assert_eq!(rep.janus.semi_major_axis_km.terms.len(), 21);
        assert_eq!(rep.epimetheus.semi_major_axis_km.terms.len(), 18);
        // The coorbital pair: mean longitudes half a turn apart on average, a within 1 km.
        let a_j = rep.janus.semi_major_axis_km.terms[0].amplitude;
        let a_e = rep.epimetheus.semi_major_axis_km.terms[0].amplitude;
        assert!((a_j - a_e).abs() < 1.0 && a_j > 1.5e5);
        let e = rep.janus.eccentricity_vector.evaluate(0.0).norm();
        assert!(e > 1e-3 && e < 2e-2, "Janus e at J2000 = {e}");
    }
}
