//! Time scales and units used across the crate.
//!
//! Time is TDB, counted from J2000 (JD 2451545.0 TDB), in days or in Julian
//! years of 365.25 days. Frequencies are given in rad per time unit; at the
//! edges of the crate (tables, reports) they are in rad per Julian year, as
//! the paper prints them (e.g. `tab:propmod`).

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

/// Scale of a unit in a base unit of its dimension, and the dimension's name.
fn unit_scale(unit: &str) -> Option<(&'static str, f64)> {
    use std::f64::consts::PI;
    let deg = PI / 180.0;
    Some(match unit {
        "rad" => ("angle", 1.0),
        "deg" => ("angle", deg),
        "arcmin" => ("angle", deg / 60.0),
        "arcsec" => ("angle", deg / 3600.0),
        "mas" => ("angle", deg / 3.6e6),
        "km" => ("length", 1.0),
        "m" => ("length", 1e-3),
        "d" => ("time", 1.0),
        "y" => ("time", 365.25),
        "month" => ("time", 365.25 / 12.0),
        "h" => ("time", 1.0 / 24.0),
        "rad/y" => ("rate", 1.0),
        "y^-1" => ("rate", 1.0),
        "rad/d" => ("rate", 365.25),
        "arcsec/y" => ("angle-rate", deg / 3600.0),
        "arcmin/y" => ("angle-rate", deg / 60.0),
        "deg/y" => ("angle-rate", deg),
        "1" => ("ratio", 1.0),
        "1e-3" => ("ratio", 1e-3),
        "km^3/s^2" => ("gm", 1.0),
        _ => return None,
    })
}

/// Converts `value` from unit `from` to unit `to` (the unit names of `data/published/`); `None` when they do not share a dimension.
/// The unit `unprinted` (a column whose unit the paper does not print) converts only to itself.
pub fn convert(value: f64, from: &str, to: &str) -> Option<f64> {
    if from == to {
        return Some(value);
    }
    let (df, sf) = unit_scale(from)?;
    let (dt, st) = unit_scale(to)?;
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
        assert!((convert(1.0, "deg", "arcmin").unwrap() - 60.0).abs() < 1e-12);
        assert!((convert(2.0, "y", "d").unwrap() - 730.5).abs() < 1e-12);
        assert!((convert(1.0, "rad", "arcsec").unwrap() - ARCSEC_PER_RAD).abs() < 1e-6);
        assert!((convert(6.64720e-3, "1", "1e-3").unwrap() - 6.64720).abs() < 1e-12);
        assert_eq!(convert(1.0, "km", "deg"), None);
        assert_eq!(convert(1.0, "unprinted", "1"), None);
        assert_eq!(convert(3.0, "unprinted", "unprinted"), Some(3.0));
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
