//! Time scales and units used across the crate.
//!
//! Time is TDB, counted from J2000 (JD 2451545.0 TDB), in days or in Julian
//! years of 365.25 days. Frequencies are given in rad per time unit; at the
//! edges of the crate (tables, reports) they are in rad per Julian year, as
//! the paper prints them (e.g. `tab:propmod`).
//!
//! [`Unit`] is the typed vocabulary of units of the published and regenerated values
//! (`data/published/`, `results.json`), parsed from and written as the same names, and
//! [`convert`] converts between two units of one [`Dimension`].

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// Julian date of the J2000 epoch (TDB).
pub const J2000_JD: f64 = 2_451_545.0;
/// Days in a Julian year.
pub const DAYS_PER_JULIAN_YEAR: f64 = 365.25;
/// Seconds in a day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;
/// Seconds in a Julian year.
pub const SECONDS_PER_JULIAN_YEAR: f64 = DAYS_PER_JULIAN_YEAR * SECONDS_PER_DAY;
/// Arcseconds per radian.
pub const ARCSEC_PER_RAD: f64 = 180.0 * 3600.0 / std::f64::consts::PI;
/// Arcminutes per radian.
pub const ARCMIN_PER_RAD: f64 = 180.0 * 60.0 / std::f64::consts::PI;
/// Degrees per radian.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
/// Arcminutes per degree.
pub const ARCMIN_PER_DEG: f64 = 60.0;

/// Converts a time in days from J2000 to Julian years from J2000.
pub fn days_to_years(days: f64) -> f64 {
    days / DAYS_PER_JULIAN_YEAR
}

/// Converts a time in Julian years from J2000 to days from J2000.
pub fn years_to_days(years: f64) -> f64 {
    years * DAYS_PER_JULIAN_YEAR
}

/// Converts a calendar-like decimal year (e.g. 1998.5) to Julian years from J2000.
/// The paper's spans such as `[1998.5:2001.7]` are read this way.
pub fn decimal_year_to_years_from_j2000(decimal_year: f64) -> f64 {
    decimal_year - 2000.0
}

/// Converts a frequency in rad/day to rad/(Julian year).
pub fn rad_per_day_to_rad_per_year(w: f64) -> f64 {
    w * DAYS_PER_JULIAN_YEAR
}

/// Converts a frequency in rad/(Julian year) to rad/day.
pub fn rad_per_year_to_rad_per_day(w: f64) -> f64 {
    w / DAYS_PER_JULIAN_YEAR
}

/// Period in the time unit of a frequency given in rad per that unit.
pub fn period_from_frequency(w: f64) -> f64 {
    2.0 * std::f64::consts::PI / w
}

/// Wraps an angle in radians into (-π, π].
pub fn wrap_pi(angle: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut a = angle % two_pi;
    if a <= -std::f64::consts::PI {
        a += two_pi;
    } else if a > std::f64::consts::PI {
        a -= two_pi;
    }
    a
}

/// The physical dimension of a [`Unit`]: two units convert into each other only when they share
/// one. Frequencies in rad per time (`rad/y`, `y^-1`, `rad/d`) are [`Dimension::Rate`]; the
/// precession-like rates printed in angle per time (`arcsec/y`, ...) are
/// [`Dimension::AngleRate`], kept apart as in the published files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dimension {
    /// Angles (base: rad).
    Angle,
    /// Lengths (base: km).
    Length,
    /// Durations (base: d).
    Time,
    /// Frequencies in rad per time (base: rad/y).
    Rate,
    /// Angle per time (base: rad/y).
    AngleRate,
    /// Pure numbers (base: 1).
    Ratio,
    /// Gravitational parameters GM (base: km^3/s^2).
    Gm,
}

/// A unit of the published values (`data/published/`) and of the regenerated ones. Its text
/// (`Display`, `FromStr`, serde) is the unit's name in those files, unchanged: `rad`, `deg`,
/// `arcmin`, `arcsec`, `mas`, `km`, `m`, `d`, `y`, `month`, `h`, `rad/y`, `y^-1`, `rad/d`,
/// `arcsec/y`, `arcmin/y`, `deg/y`, `1`, `1e-3`, `km^3/s^2` and `unprinted` (a column whose
/// unit the paper does not print; it converts only to itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unit {
    /// `rad`.
    Rad,
    /// `deg`.
    Deg,
    /// `arcmin`.
    Arcmin,
    /// `arcsec`.
    Arcsec,
    /// `mas` (milliarcseconds).
    Mas,
    /// `km`.
    Km,
    /// `m`.
    M,
    /// `d` (days).
    Day,
    /// `y` (Julian years of 365.25 d).
    Year,
    /// `month` (a twelfth of a Julian year).
    Month,
    /// `h` (hours).
    Hour,
    /// `rad/y`.
    RadPerYear,
    /// `y^-1` (a frequency in rad/y written as an inverse year).
    PerYear,
    /// `rad/d`.
    RadPerDay,
    /// `arcsec/y`.
    ArcsecPerYear,
    /// `arcmin/y`.
    ArcminPerYear,
    /// `deg/y`.
    DegPerYear,
    /// `1` (a pure number).
    One,
    /// `1e-3` (a pure number printed in thousandths).
    Thousandth,
    /// `km^3/s^2`.
    Km3PerS2,
    /// `unprinted`: the paper prints no unit for the column.
    Unprinted,
}

/// A unit name that is not one of [`Unit::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown unit `{0}` (known: rad, deg, arcmin, arcsec, mas, km, m, d, y, month, h, rad/y, y^-1, rad/d, arcsec/y, arcmin/y, deg/y, 1, 1e-3, km^3/s^2, unprinted)")]
pub struct UnknownUnit(pub String);

impl Unit {
    /// Every unit, in the order of the enum.
    pub const ALL: [Unit; 21] = [
        Unit::Rad,
        Unit::Deg,
        Unit::Arcmin,
        Unit::Arcsec,
        Unit::Mas,
        Unit::Km,
        Unit::M,
        Unit::Day,
        Unit::Year,
        Unit::Month,
        Unit::Hour,
        Unit::RadPerYear,
        Unit::PerYear,
        Unit::RadPerDay,
        Unit::ArcsecPerYear,
        Unit::ArcminPerYear,
        Unit::DegPerYear,
        Unit::One,
        Unit::Thousandth,
        Unit::Km3PerS2,
        Unit::Unprinted,
    ];

    /// The unit's name, as written in `data/published/` and in `results.json`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Unit::Rad => "rad",
            Unit::Deg => "deg",
            Unit::Arcmin => "arcmin",
            Unit::Arcsec => "arcsec",
            Unit::Mas => "mas",
            Unit::Km => "km",
            Unit::M => "m",
            Unit::Day => "d",
            Unit::Year => "y",
            Unit::Month => "month",
            Unit::Hour => "h",
            Unit::RadPerYear => "rad/y",
            Unit::PerYear => "y^-1",
            Unit::RadPerDay => "rad/d",
            Unit::ArcsecPerYear => "arcsec/y",
            Unit::ArcminPerYear => "arcmin/y",
            Unit::DegPerYear => "deg/y",
            Unit::One => "1",
            Unit::Thousandth => "1e-3",
            Unit::Km3PerS2 => "km^3/s^2",
            Unit::Unprinted => "unprinted",
        }
    }

    /// The dimension of the unit and its scale in the base unit of that dimension; `None` for
    /// [`Unit::Unprinted`].
    pub fn scale(self) -> Option<(Dimension, f64)> {
        use std::f64::consts::PI;
        let deg = PI / 180.0;
        Some(match self {
            Unit::Rad => (Dimension::Angle, 1.0),
            Unit::Deg => (Dimension::Angle, deg),
            Unit::Arcmin => (Dimension::Angle, deg / 60.0),
            Unit::Arcsec => (Dimension::Angle, deg / 3600.0),
            Unit::Mas => (Dimension::Angle, deg / 3.6e6),
            Unit::Km => (Dimension::Length, 1.0),
            Unit::M => (Dimension::Length, 1e-3),
            Unit::Day => (Dimension::Time, 1.0),
            Unit::Year => (Dimension::Time, 365.25),
            Unit::Month => (Dimension::Time, 365.25 / 12.0),
            Unit::Hour => (Dimension::Time, 1.0 / 24.0),
            Unit::RadPerYear => (Dimension::Rate, 1.0),
            Unit::PerYear => (Dimension::Rate, 1.0),
            Unit::RadPerDay => (Dimension::Rate, 365.25),
            Unit::ArcsecPerYear => (Dimension::AngleRate, deg / 3600.0),
            Unit::ArcminPerYear => (Dimension::AngleRate, deg / 60.0),
            Unit::DegPerYear => (Dimension::AngleRate, deg),
            Unit::One => (Dimension::Ratio, 1.0),
            Unit::Thousandth => (Dimension::Ratio, 1e-3),
            Unit::Km3PerS2 => (Dimension::Gm, 1.0),
            Unit::Unprinted => return None,
        })
    }

    /// The dimension of the unit; `None` for [`Unit::Unprinted`].
    pub fn dimension(self) -> Option<Dimension> {
        self.scale().map(|(dimension, _)| dimension)
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl FromStr for Unit {
    type Err = UnknownUnit;
    fn from_str(s: &str) -> Result<Self, UnknownUnit> {
        Unit::ALL
            .into_iter()
            .find(|u| u.as_str() == s)
            .ok_or_else(|| UnknownUnit(s.to_string()))
    }
}

impl Serialize for Unit {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Unit {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// Converts `value` from unit `from` to unit `to`; `None` when they do not share a dimension.
/// [`Unit::Unprinted`] converts only to itself.
pub fn convert(value: f64, from: Unit, to: Unit) -> Option<f64> {
    if from == to {
        return Some(value);
    }
    let (df, sf) = from.scale()?;
    let (dt, st) = to.scale()?;
    (df == dt).then(|| value * sf / st)
}

/// A number for display: up to 7 significant digits, scientific outside [1e-3, 1e6).
pub fn format_number(value: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let magnitude = value.abs();
    if (1e-3..1e6).contains(&magnitude) {
        let decimals = (6 - magnitude.log10().floor() as i32).max(0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{value:.6e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn angle_and_time_units_convert() {
        assert!((convert(1.0, Unit::Deg, Unit::Arcmin).unwrap() - 60.0).abs() < 1e-12);
        assert!((convert(2.0, Unit::Year, Unit::Day).unwrap() - 730.5).abs() < 1e-12);
        assert!((convert(1.0, Unit::Rad, Unit::Arcsec).unwrap() - ARCSEC_PER_RAD).abs() < 1e-6);
        assert!((convert(6.64720e-3, Unit::One, Unit::Thousandth).unwrap() - 6.64720).abs() < 1e-12);
        assert_eq!(convert(1.0, Unit::Km, Unit::Deg), None);
        assert_eq!(convert(1.0, Unit::Unprinted, Unit::One), None);
        assert_eq!(convert(3.0, Unit::Unprinted, Unit::Unprinted), Some(3.0));
    }
    #[test]
    fn unit_names_round_trip_and_unknown_names_are_errors() {
        for unit in Unit::ALL {
            assert_eq!(unit.to_string().parse::<Unit>(), Ok(unit));
            let json = serde_json::to_string(&unit).unwrap();
            assert_eq!(json, format!("\"{unit}\""));
            assert_eq!(serde_json::from_str::<Unit>(&json).unwrap(), unit);
        }
        let err = "parsec".parse::<Unit>().unwrap_err();
        assert!(err.to_string().contains("`parsec`"), "{err}");
        assert!(serde_json::from_str::<Unit>("\"furlong\"")
            .unwrap_err()
            .to_string()
            .contains("`furlong`"));
        assert_eq!(Unit::Arcsec.dimension(), Some(Dimension::Angle));
        assert_eq!(Unit::Unprinted.dimension(), None);
    }
    #[test]
    fn wrap_pi_maps_into_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_pi(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }
    #[test]
    fn year_day_round_trip() {
        assert_eq!(years_to_days(days_to_years(1234.5)), 1234.5);
        assert_eq!(rad_per_day_to_rad_per_year(1.0), 365.25);
    }
}
