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
    write_through_temporary(path, |out| {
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

/// Writes a file atomically: `write` fills a temporary file next to `path` (buffered), which is
/// synced and renamed onto `path` when complete, and removed on any error.
pub fn write_through_temporary<T>(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<T>,
) -> std::io::Result<T> {
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    let temp = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = (|| -> std::io::Result<T> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&temp)?);
        let value = write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        Ok(value)
    })();
    match result.and_then(|value| std::fs::rename(&temp, path).map(|_| value)) {
        Ok(value) => Ok(value),
        Err(source) => {
            let _ = std::fs::remove_file(&temp);
            Err(source)
        }
    }
}

/// Default step between the states of `ephemeris --export-spk`: 1 h, the paper's sampling.
/// The interpolation error measured at the halfway epochs (`tests/spk_kernels.rs`, 60 days of
/// the built-in ephemeris from 2003.0) is about 1 mm at 1 h, 0.3 m at 1.5 h and 28 m at 2 h:
/// the eccentricity harmonics (2n, 3n, 4n of the mean motion n) dominate the 16th derivative,
/// and the worst epochs are the first and last half steps, where the window is one-sided.
pub const SPK_DEFAULT_STEP: &str = "1h";

/// States per interpolation window of the exported SPK segments (type 13, Hermite of degree
/// 2·8 − 1 = 15 in time through positions and velocities).
pub const SPK_WINDOW_SIZE: usize = 8;

/// The built-in ephemeris as SPK type-13 segments, with the interpolation error measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SpkExport {
    /// Janus (610) and Epimetheus (611) relative to Saturn (699), J2000 (ICRF) frame.
    pub segments: Vec<crate::ephemeris_io::daf::Type13Segment>,
    /// Largest distance between the Hermite interpolation of the exported states and the
    /// integration's own states at the epochs halfway between exported ones, km.
    pub max_interpolation_error_km: f64,
    /// The same for the velocity, km/s.
    pub max_interpolation_error_km_s: f64,
    /// Number of halfway epochs compared (per body).
    pub checked_epochs: usize,
    /// Step between exported states, days.
    pub step_days: f64,
}

/// SPK segments of the epochs `rows.start(), rows.start() + 2, …` of `eph` (an ephemeris sampled
/// at half the export step), rotated from Saturn's equator to the ICRF (the SPK J2000 frame);
/// the epochs in between, which are not written, measure the interpolation error
/// ([`SpkExport::max_interpolation_error_km`]).
pub fn spk_export_from_half_steps(
    eph: &SampledEphemeris,
    rows: std::ops::RangeInclusive<usize>,
) -> Result<SpkExport, ExportError> {
    use crate::ephemeris_io::daf::{Type13Segment, J2000_FRAME_ID};
    use crate::ephemeris_io::{EPIMETHEUS_NAIF_ID, JANUS_NAIF_ID, SATURN_NAIF_ID};
    use crate::frames::{rotate_vector, rotation_between, FrameId};
    let (first, last) = (*rows.start(), (*rows.end()).min(eph.len().saturating_sub(1)));
    let exported: Vec<usize> = (first..=last).step_by(2).collect();
    if exported.len() < SPK_WINDOW_SIZE {
        return Err(ExportError::BadValue {
            flag: "--export-spk",
            value: format!("{} epochs", exported.len()),
            reason: format!("an SPK type-13 segment needs at least {SPK_WINDOW_SIZE} states"),
        });
    }
    let to_icrf = rotation_between(FrameId::SaturnEquatorJ2000, FrameId::Icrf);
    let icrf_state = |i: usize, body: usize| -> [f64; 6] {
        let s = eph.states()[i];
        let r = rotate_vector(&to_icrf, [s[6 * body], s[6 * body + 1], s[6 * body + 2]]);
        let v = rotate_vector(&to_icrf, [s[6 * body + 3], s[6 * body + 4], s[6 * body + 5]]);
        [r[0], r[1], r[2], v[0], v[1], v[2]]
    };
    let epoch_s = |i: usize| eph.time_days(i) * SECONDS_PER_DAY;
    let mut export = SpkExport {
        segments: Vec::new(),
        max_interpolation_error_km: 0.0,
        max_interpolation_error_km_s: 0.0,
        checked_epochs: 0,
        step_days: 2.0 * eph.grid().step_days(),
    };
    for (body, (naif_id, name)) in [(JANUS_NAIF_ID, "JANUS"), (EPIMETHEUS_NAIF_ID, "EPIMETHEUS")]
        .into_iter()
        .enumerate()
    {
        let segment = Type13Segment {
            target: naif_id,
            centre: SATURN_NAIF_ID,
            frame: J2000_FRAME_ID,
            name: format!("{name} ({naif_id}) JANUS-EPIMETHEUS N-BODY"),
            epochs_tdb_s: exported.iter().map(|&i| epoch_s(i)).collect(),
            states: exported.iter().map(|&i| icrf_state(i, body)).collect(),
            window_size: SPK_WINDOW_SIZE,
        };
        let halfway: Vec<usize> = (first + 1..*exported.last().expect("non-empty"))
            .step_by(2)
            .collect();
        for &i in &halfway {
            let truth = icrf_state(i, body);
            let interpolated = segment.hermite_state(epoch_s(i)).expect("inside the segment");
            let distance = |offset: usize| {
                (0..3)
                    .map(|k| (interpolated[offset + k] - truth[offset + k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            export.max_interpolation_error_km = export.max_interpolation_error_km.max(distance(0));
            export.max_interpolation_error_km_s = export.max_interpolation_error_km_s.max(distance(3));
        }
        export.checked_epochs = halfway.len();
        export.segments.push(segment);
    }
    Ok(export)
}

/// The built-in ephemeris from `initial_state` (at J2000) as SPK segments with states every
/// `step_days` on the grid J2000 + k·step inside [`from_days`, `to_days`]: integrated with
/// outputs at half the step (integration step at most that of [`EphemerisConfig::default`]),
/// every second output written, the others measuring the interpolation error
/// ([`spk_export_from_half_steps`]).
pub fn builtin_spk_export(
    model: &SaturnSystemModel,
    initial_state: &[f64; super::STATE_COMPONENTS],
    from_days: f64,
    to_days: f64,
    step_days: f64,
) -> Result<SpkExport, ExportError> {
    let half_step_days = step_days / 2.0;
    let span = ExportSpan {
        from_days,
        to_days,
        step_days: half_step_days,
    };
    let default = EphemerisConfig::default();
    let max_integration_step_days = default.output_step_days / default.steps_per_output as f64;
    let (config, rows) = span.integration(max_integration_step_days)?;
    // Exported epochs on J2000 + k·step: start at an even half-step index.
    let first_half_step = (config.start_days / half_step_days).round() as i64 + *rows.start() as i64;
    let first_row = *rows.start() + first_half_step.rem_euclid(2) as usize;
    let (eph, _) = super::integrate_ephemeris(model, initial_state, 0.0, &config).map_err(|e| {
        ExportError::BadValue {
            flag: "--export-spk",
            value: format!("{from_days} to {to_days} d"),
            reason: format!("the integration failed: {e}"),
        }
    })?;
    spk_export_from_half_steps(&eph, first_row..=*rows.end())
}

/// The comment area of the exported SPK kernel: what the model is, how its initial state was
/// fitted, the frame, the sampling and the measured interpolation error.
pub fn spk_comments(model: &SaturnSystemModel, fit: &super::fit::FitResult, export: &SpkExport) -> String {
    let first = export.segments[0].epochs_tdb_s[0];
    let last = *export.segments[0].epochs_tdb_s.last().expect("non-empty");
    let [a, l, z, zeta] = fit.final_rms_by_family_km;
    let body_lines = |index: usize, name: &str, gm: f64, elements: &[f64; 6]| {
        format!(
            "  {name}: GM {gm} km^3/s^2; fitted osculating elements at J2000 (Saturn equator of J2000): a {:.6} km, lambda {:.9} rad, k {:.9}, h {:.9}, q {:.9}, p {:.9} (fit parameters {}-{})",
            elements[0], elements[1], elements[2], elements[3], elements[4], elements[5], 6 * index + 1, 6 * index + 6
        )
    };
    [
        "Janus (610) and Epimetheus (611) relative to Saturn (699): the built-in ephemeris of janus-epimetheus,".to_string(),
        "a reproduction of B. Noyelles, \"Theory of the rotation of Janus and Epimetheus\". This is NOT a JPL ephemeris.".to_string(),
        String::new(),
        "Model: an N-body integration (Gauss-Radau, 15th order) of Janus and Epimetheus about Saturn.".to_string(),
        format!("Forces: {}.", forces_description(model)),
        format!(
            "Saturn: GM {} km^3/s^2, reference radius {} km, J2 {}, J4 {}, J6 {}.",
            model.saturn.gm_km3_s2,
            model.saturn.reference_radius_km,
            model.saturn.j2_j4_j6[0],
            model.saturn.j2_j4_j6[1],
            model.saturn.j2_j4_j6[2]
        ),
        "Initial state: fitted at J2000 TDB to the orbital representation the paper publishes (its series of".to_string(),
        "semi-major axis, mean longitude and eccentricity/inclination variables), by least squares over stages of".to_string(),
        "growing span (janus-epimetheus `ephemeris --fit`, data/ephemeris-fit.toml).".to_string(),
        body_lines(0, "Janus", model.satellite_gm_km3_s2[0], &fit.fitted.janus),
        body_lines(1, "Epimetheus", model.satellite_gm_km3_s2[1], &fit.fitted.epimetheus),
        format!(
            "  residual rms of the fit to the published series: a {a:.3} km, a0*dlambda {l:.3} km, a0*dz {z:.3} km, 2*a0*dzeta {zeta:.3} km"
        ),
        "  (the published series are truncated, so these residuals measure the representation as much as the fit).".to_string(),
        String::new(),
        "Frame: J2000 (ICRF), NAIF frame 1; states rotated from Saturn's mean equator of J2000 (pole".to_string(),
        "alpha0 = 40.589 deg, delta0 = 83.537 deg, IAU WGCCRE 2006, held fixed), in which they were integrated.".to_string(),
        format!(
            "Segments: SPK type 13 (Hermite, {} states per window), states every {} h from {} to {} (TDB).",
            SPK_WINDOW_SIZE,
            export.step_days * 24.0,
            crate::ephemeris_io::daf::calendar_tdb(first),
            crate::ephemeris_io::daf::calendar_tdb(last)
        ),
        format!(
            "Interpolation error, measured against the integration's own states at the {} epochs halfway between",
            export.checked_epochs
        ),
        format!(
            "written states: at most {:.3e} km in position, {:.3e} km/s in velocity.",
            export.max_interpolation_error_km, export.max_interpolation_error_km_s
        ),
        String::new(),
        "The last comment line holds the SHA-256 of the kernel's numbers (its file-record pointers and every record".to_string(),
        "from the first summary record on, little-endian); janus-epimetheus refuses the kernel if they differ.".to_string(),
    ]
    .join("\n")
    .chars()
    .map(ascii_spelling)
    .collect()
}

/// The comment area of a DAF holds ASCII: dashes and powers of the force description spelled so.
fn ascii_spelling(c: char) -> String {
    match c {
        '–' | '—' | '−' => "-".to_string(),
        '²' => "^2".to_string(),
        '³' => "^3".to_string(),
        c if c.is_ascii() => c.to_string(),
        _ => "?".to_string(),
    }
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
