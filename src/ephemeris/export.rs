//! Export of the built-in ephemeris for use outside this crate (the `ephemeris`
//! binary): sampled states as CSV (`--export`), and the fitted initial state with the force
//! model's constants as JSON (`--initial-state`).
//!
//! Times are TDB days from J2000 (JD 2451545.0); a decimal year Y means J2000 + (Y − 2000)
//! Julian years of 365.25 days, so 1950 and 2050 are the ends of the paper's span. The output
//! epochs are those of the grid J2000 + k·step inside [from, to], so that J2000, where the
//! integration starts, is always an epoch of the integration grid.

use super::fit::InitialElements;
use super::nbody::SaturnSystemModel;
use super::{EphemerisConfig, SampledEphemeris};
use crate::units::{DAYS_PER_JULIAN_YEAR, SECONDS_PER_DAY};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Errors of the export settings and of writing the files; each names the flag or file.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A command-line value is unusable.
    #[error("{flag} `{value}`: {reason}")]
    BadValue {
        flag: &'static str,
        value: String,
        reason: String,
    },
    /// The output file could not be written.
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    /// The fitted elements give no state.
    #[error(transparent)]
    State(super::fit::FitError),
    /// The integration failed.
    #[error(transparent)]
    Integration(super::EphemerisError),
}

/// Parses a duration such as `1h`, `30min`, `15m`, `90s`, `0.5d` into days (a bare number is
/// read as hours). `flag` names the option in errors.
pub fn parse_duration_days(text: &str, flag: &'static str) -> Result<f64, ExportError> {
    let bad = |reason: &str| ExportError::BadValue {
        flag,
        value: text.to_string(),
        reason: reason.to_string(),
    };
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number
        .trim()
        .parse()
        .map_err(|_| bad("expected a number followed by s, min (or m), h or d, e.g. 1h"))?;
    let units_per_day = match unit.trim() {
        "s" => SECONDS_PER_DAY,
        "min" | "m" => 1440.0,
        "h" | "" => 24.0,
        "d" => 1.0,
        _ => return Err(bad("unknown unit (use s, min, m, h or d)")),
    };
    let days = value / units_per_day;
    if !(days.is_finite() && days > 0.0) {
        return Err(bad("the step must be positive and finite"));
    }
    Ok(days)
}

/// Parses a decimal year (e.g. `1950`, `2004.5`) into TDB days from J2000.
pub fn parse_year_days(text: &str, flag: &'static str) -> Result<f64, ExportError> {
    let year: f64 = text.trim().parse().map_err(|_| ExportError::BadValue {
        flag,
        value: text.to_string(),
        reason: "expected a decimal year such as 1950 or 2004.5".into(),
    })?;
    if !year.is_finite() {
        return Err(ExportError::BadValue {
            flag,
            value: text.to_string(),
            reason: "must be finite".into(),
        });
    }
    Ok((year - 2000.0) * DAYS_PER_JULIAN_YEAR)
}

/// What to export: [from, to] (days from J2000) sampled every `step_days`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportSpan {
    pub from_days: f64,
    pub to_days: f64,
    pub step_days: f64,
}

impl ExportSpan {
    /// The integration to run (it always contains J2000, where the fitted state is given, and
    /// its step is at most `max_integration_step_days`) and the index range of its epochs to
    /// write.
    pub fn integration(
        &self,
        max_integration_step_days: f64,
    ) -> Result<(EphemerisConfig, std::ops::RangeInclusive<usize>), ExportError> {
        // Also rejects a NaN bound.
        if self
            .to_days
            .partial_cmp(&self.from_days)
            .is_none_or(|order| order.is_lt())
        {
            return Err(ExportError::BadValue {
                flag: "--to",
                value: format!("{}", 2000.0 + self.to_days / DAYS_PER_JULIAN_YEAR),
                reason: "must not be before --from".into(),
            });
        }
        let first_k = (self.from_days / self.step_days - 1e-9).ceil();
        let last_k = (self.to_days / self.step_days + 1e-9).floor();
        if last_k < first_k {
            return Err(ExportError::BadValue {
                flag: "--step",
                value: format!("{} d", self.step_days),
                reason: "no epoch J2000 + k·step falls between --from and --to".into(),
            });
        }
        let (start_k, end_k) = (first_k.min(0.0), last_k.max(0.0));
        let epochs = end_k - start_k + 1.0;
        if epochs > 5.0e7 {
            return Err(ExportError::BadValue {
                flag: "--step",
                value: format!("{} d", self.step_days),
                reason: format!("{epochs:.0} epochs is too many"),
            });
        }
        let steps_per_output = (self.step_days / max_integration_step_days - 1e-9)
            .ceil()
            .max(1.0) as u32;
        let config = EphemerisConfig {
            start_days: start_k * self.step_days,
            end_days: end_k * self.step_days,
            output_step_days: self.step_days,
            steps_per_output,
        };
        let first = (first_k - start_k) as usize;
        let last = (last_k - start_k) as usize;
        Ok((config, first..=last))
    }
}

/// Header line of the CSV export (positions km, velocities km/s).
pub const CSV_HEADER: &str = "t_tdb_days_from_j2000,body,x,y,z,vx,vy,vz";

/// Writes the epochs `rows` of `eph` as CSV (one line per epoch and body, Janus first),
/// atomically: a temporary file next to `path`, renamed when complete.
pub fn write_states_csv(
    eph: &SampledEphemeris,
    rows: std::ops::RangeInclusive<usize>,
    path: &Path,
) -> Result<usize, ExportError> {
    let write_error = |source| ExportError::Write {
        path: path.to_path_buf(),
        source,
    };
    crate::atomic_file::write_atomically_with(path, |out| {
        writeln!(out, "{CSV_HEADER}")?;
        let mut lines = 0;
        for i in rows {
            let Some(s) = eph.state(i) else { break };
            let t = eph.time_days(i);
            for (b, name) in ["Janus", "Epimetheus"].into_iter().enumerate() {
                let o = 6 * b;
                writeln!(
                    out,
                    "{t},{name},{:.6},{:.6},{:.6},{:.9},{:.9},{:.9}",
                    s[o],
                    s[o + 1],
                    s[o + 2],
                    s[o + 3],
                    s[o + 4],
                    s[o + 5]
                )?;
                lines += 1;
            }
        }
        Ok(lines)
    })
    .map_err(write_error)
}

/// What [`export_states_csv`] did: the lines written and the integration step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvExport {
    /// Lines written (one per epoch and body), the header left out.
    pub lines: usize,
    /// The integration step (s).
    pub step_s: f64,
}

/// `--export`: integrates the built-in ephemeris from the `fitted` elements (at J2000) over
/// `span` ([`ExportSpan::integration`], with an integration step at most that of
/// [`EphemerisConfig::default`]) and writes the span's epochs to `path` ([`write_states_csv`]).
pub fn export_states_csv(
    model: &SaturnSystemModel,
    fitted: &InitialElements,
    span: &ExportSpan,
    path: &Path,
) -> Result<CsvExport, ExportError> {
    let default = EphemerisConfig::default();
    let max_step_days = default.output_step_days / default.steps_per_output as f64;
    let (config, rows) = span.integration(max_step_days)?;
    let state = fitted.state(model).map_err(ExportError::State)?;
    let (eph, summary) =
        super::integrate_ephemeris(model, &state, 0.0, &config).map_err(ExportError::Integration)?;
    let lines = write_states_csv(&eph, rows, path)?;
    debug_assert!(summary.step_s <= max_step_days * SECONDS_PER_DAY * (1.0 + 1e-9));
    Ok(CsvExport {
        lines,
        step_s: summary.step_s,
    })
}

/// One body of the `--initial-state` JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InitialBodyState {
    pub name: &'static str,
    /// G·m (km³/s²).
    pub gm_km3_s2: f64,
    pub position_km: [f64; 3],
    pub velocity_km_s: [f64; 3],
    /// The fitted osculating elements [a (km), λ (rad), k, h, q, p], μ = G(M♄ + m).
    pub fitted_elements: [f64; 6],
    /// Their 1σ from the fit.
    pub fitted_elements_sigma: [f64; 6],
}

/// The `--initial-state` JSON: what someone needs to rerun the integration elsewhere.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InitialStateReport {
    pub epoch: &'static str,
    pub epoch_jd_tdb: f64,
    pub frame: &'static str,
    pub time_scale: &'static str,
    pub saturn_gm_km3_s2: f64,
    pub saturn_reference_radius_km: f64,
    pub j2: f64,
    pub j4: f64,
    pub j6: f64,
    pub forces: String,
    pub bodies: Vec<InitialBodyState>,
}

impl InitialStateReport {
    /// The report of the fitted `initial` elements (with their 1σ `sigma`) under `model`.
    pub fn new(
        model: &SaturnSystemModel,
        initial: &InitialElements,
        sigma: &[f64; 12],
    ) -> Result<Self, super::fit::FitError> {
        let state = initial.state(model)?;
        let body = |b: usize, name: &'static str, elements: [f64; 6]| {
            let mut s = [0.0; 6];
            s.copy_from_slice(&sigma[6 * b..6 * b + 6]);
            InitialBodyState {
                name,
                gm_km3_s2: model.satellite_gm_km3_s2[b],
                position_km: [state[6 * b], state[6 * b + 1], state[6 * b + 2]],
                velocity_km_s: [state[6 * b + 3], state[6 * b + 4], state[6 * b + 5]],
                fitted_elements: elements,
                fitted_elements_sigma: s,
            }
        };
        let [j2, j4, j6] = model.saturn.j2_j4_j6;
        Ok(InitialStateReport {
            epoch: "J2000",
            epoch_jd_tdb: 2_451_545.0,
            frame: "Saturn-centred; xy-plane Saturn's equator, x axis the ascending node of that equator on the J2000 ecliptic (crate::frames::FrameId::SaturnEquatorJ2000)",
            time_scale: "TDB",
            saturn_gm_km3_s2: model.saturn.gm_km3_s2,
            saturn_reference_radius_km: model.saturn.reference_radius_km,
            j2,
            j4,
            j6,
            forces: forces_description(model),
            bodies: vec![body(0, "Janus", initial.janus), body(1, "Epimetheus", initial.epimetheus)],
        })
    }
}

/// The force model in words, with the perturber rings (name, GM in km³/s², radius in km) when on.
pub fn forces_description(model: &SaturnSystemModel) -> String {
    let mut text =
        "Saturn monopole + zonal J2, J4, J6 (spin axis fixed along z), Janus–Epimetheus mutual attraction, \
                    indirect terms of the Saturn-centred frame"
            .to_string();
    if let Some(rings) = &model.rings {
        let list: Vec<String> = rings
            .rings
            .iter()
            .map(|r| format!("{} (GM {}, a {} km)", r.name, r.gm_km3_s2, r.radius_km))
            .collect();
        text.push_str(&format!(
            "; secular field of perturbers averaged into rings in Saturn's equator: {}",
            list.join(", ")
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_years_parse_with_their_units() {
        assert_eq!(parse_duration_days("1h", "--step").unwrap(), 1.0 / 24.0);
        assert_eq!(parse_duration_days("30min", "--step").unwrap(), 30.0 / 1440.0);
        assert_eq!(parse_duration_days("2d", "--step").unwrap(), 2.0);
        assert_eq!(parse_duration_days("3600s", "--step").unwrap(), 3600.0 / 86400.0);
        for bad in ["0h", "-1h", "h", "1 week", "abc"] {
            let e = parse_duration_days(bad, "--step").unwrap_err().to_string();
            assert!(e.contains("--step") && e.contains(bad), "{e}");
        }
        assert_eq!(parse_year_days("1950", "--from").unwrap(), -50.0 * 365.25);
        assert!(parse_year_days("19x0", "--from")
            .unwrap_err()
            .to_string()
            .contains("--from `19x0`"));
    }

    #[test]
    fn export_grid_contains_j2000_and_covers_the_span() {
        // 2010–2011 at 7 h: the integration starts at J2000 (k = 0) and the rows are the
        // epochs J2000 + k·7 h inside the span.
        let step = 7.0 / 24.0;
        let span = ExportSpan {
            from_days: 10.0 * 365.25,
            to_days: 11.0 * 365.25,
            step_days: step,
        };
        let (config, rows) = span.integration(0.25 / 24.0).unwrap();
        assert_eq!(config.start_days, 0.0);
        assert_eq!(config.steps_per_output, 28);
        let first = config.start_days + *rows.start() as f64 * step;
        let last = config.start_days + *rows.end() as f64 * step;
        assert!(first >= span.from_days && first - step < span.from_days);
        assert!(last <= span.to_days && last + step > span.to_days);
        let reversed = ExportSpan {
            from_days: 1.0,
            to_days: 0.0,
            step_days: step,
        };
        assert!(reversed
            .integration(0.01)
            .unwrap_err()
            .to_string()
            .contains("--to"));
    }
}
