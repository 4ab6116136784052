//! Reader of JPL HORIZONS vector tables (the paper's source of orbits, section 2).
//!
//! HORIZONS answers a "Vector Table" request with a text header, then the states between the
//! markers `$$SOE` and `$$EOE`, in one of two layouts:
//!
//! * plain: per epoch a line `2451545.000000000 = A.D. 2000-Jan-01 12:00:00.0000 TDB`, then
//!   ` X = ... Y = ... Z = ...`, ` VX= ... VY= ... VZ= ...`, and optionally ` LT= ... RG= ... RR= ...`;
//! * CSV (`CSV_FORMAT=YES`): per epoch one line `JDTDB, Calendar Date (TDB), X, Y, Z, VX, VY, VZ,`
//!   possibly followed by `LT, RG, RR,`; the column names are read from the header when present.
//!
//! From the header we read the target (`Target body name`), the centre (`Center body name`,
//! `Center-site name`), the frame (`Reference frame`, and the older `Coordinate systm` line), the
//! units (`Output units`: KM-S, KM-D or AU-D, converted to km and km/s with the IAU 2012
//! astronomical unit) and the time scale (the `JD...` column name and the scale printed after each
//! calendar date: only TDB is accepted, which is HORIZONS' default for vector tables and the time
//! argument of the paper's ephemeris).
//!
//! The centre must be Saturn's body centre, NAIF 699 (`Saturn (699)`): section 2 of the paper
//! derives its elements from states relative to Saturn's own centre of mass. The Saturn system
//! barycentre (NAIF 6) is refused: it is offset from Saturn's centre by a few hundred km, mostly by
//! Titan (GM ratio 2.4e-4 times 1.22e6 km ≈ 290 km), which would bias Saturn's direction seen from
//! Janus by about 2 mrad.
//!
//! Every problem is reported with the file and 1-based line; a table is returned whole or not at all.
//! Beyond the format, a table must hold the states of a satellite of Saturn sampled finely enough
//! for the cubic splines downstream ([`super::check_states`]): every CSV row has as many fields as
//! the column names; no record's radius or speed jumps from its neighbours by more than
//! [`super::MAX_NEIGHBOUR_RELATIVE_JUMP`]; every state converts to elliptic elements about Saturn;
//! the step gives at least [`super::MIN_SAMPLES_PER_ORBIT`] samples per orbit.
//! JD values are parsed digit by digit (integer and fractional parts apart), so a time keeps the full
//! precision HORIZONS prints (1e-9 day) instead of losing about 5e-10 day to the size of a JD.

mod header;
mod records;

use header::*;
use records::*;

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::frames::FrameId;
use crate::units::{J2000_JD, SECONDS_PER_DAY};

use super::{
    check_states, check_uniform_grid, first_misaligned_epoch, GridDefect, JanusEpimetheusTables, StateDefect,
    StateTable, EPIMETHEUS_NAIF_ID, JANUS_NAIF_ID, MAX_NEIGHBOUR_RELATIVE_JUMP, MIN_SAMPLES_PER_ORBIT,
    SATURN_BARYCENTRE_NAIF_ID, SATURN_GM_FOR_CHECKS_KM3_S2, SATURN_NAIF_ID,
};
use crate::elements::ElementsError;

/// The astronomical unit in km (IAU 2012 Resolution B2), as HORIZONS uses it for AU-D output.
pub const ASTRONOMICAL_UNIT_KM: f64 = 149_597_870.7;

/// Two tables are on the same grid when their times agree within this many days at every epoch
/// (ten times the 1e-9 day resolution of the JD printed by HORIZONS).
pub const PAIR_TIME_TOLERANCE_DAYS: f64 = 1e-8;

/// Errors of the HORIZONS reader. Each names the file and, where there is one, the 1-based line.
#[derive(Debug, Error)]
pub enum HorizonsError {
    /// The file could not be read.
    #[error("{}: cannot read HORIZONS file: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A `$$SOE` or `$$EOE` marker is missing; `line` is the last line of the file.
    #[error("{}:{line}: no `{marker}` marker found (end of file reached)", file.display())]
    MissingMarker {
        /// The file.
        file: PathBuf,
        /// Last line of the file.
        line: usize,
        /// `$$SOE` or `$$EOE`.
        marker: &'static str,
    },
    /// The header lacks a required entry; `line` is the `$$SOE` line that ends the header.
    #[error("{}:{line}: the header (ending here) has no `{entry}` entry", file.display())]
    MissingHeader {
        /// The file.
        file: PathBuf,
        /// Line of `$$SOE`.
        line: usize,
        /// The missing entry, e.g. `Center body name`.
        entry: &'static str,
    },
    /// The centre is not Saturn's body centre (NAIF 699).
    #[error("{}:{line}: centre `{found}` is not accepted: {reason}", file.display())]
    WrongCentre {
        /// The file.
        file: PathBuf,
        /// Line of the `Center body name` (or `Center-site name`) entry.
        line: usize,
        /// The centre as written.
        found: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The target is not the body the caller asked for.
    #[error("{}:{line}: target `{found}` is not {expected}", file.display())]
    WrongTarget {
        /// The file.
        file: PathBuf,
        /// Line of the `Target body name` entry.
        line: usize,
        /// The target as written.
        found: String,
        /// The body that was expected.
        expected: &'static str,
    },
    /// The reference frame is neither the ICRF nor the ecliptic of J2000.
    #[error("{}:{line}: unknown reference frame `{found}` (expected `ICRF` or `Ecliptic of J2000.0`)", file.display())]
    UnknownFrame {
        /// The file.
        file: PathBuf,
        /// Line of the frame entry.
        line: usize,
        /// The frame as written.
        found: String,
    },
    /// The output units are not KM-S, KM-D or AU-D.
    #[error("{}:{line}: unsupported output units `{found}` (expected KM-S, KM-D or AU-D)", file.display())]
    UnsupportedUnits {
        /// The file.
        file: PathBuf,
        /// Line of the `Output units` entry.
        line: usize,
        /// The units as written.
        found: String,
    },
    /// The time scale is not TDB.
    #[error("{}:{line}: unsupported time scale `{found}` (request TDB, HORIZONS' default for vectors)", file.display())]
    UnsupportedTimeScale {
        /// The file.
        file: PathBuf,
        /// Line where the scale is written.
        line: usize,
        /// The scale as written.
        found: String,
    },
    /// The CSV column names lack a required column.
    #[error("{}:{line}: the CSV column names have no `{column}` column", file.display())]
    MissingColumn {
        /// The file.
        file: PathBuf,
        /// Line of the column names.
        line: usize,
        /// The missing column.
        column: &'static str,
    },
    /// A line ends before the field `expected`.
    #[error("{}:{line}: truncated line, `{expected}` is missing", file.display())]
    TruncatedLine {
        /// The file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// The first field that is missing.
        expected: String,
    },
    /// A record stops before its velocity (or position) line.
    #[error("{}:{line}: the record that starts at line {record_line} is incomplete (no `{expected}` line)", file.display())]
    TruncatedRecord {
        /// The file.
        file: PathBuf,
        /// The line where the missing line was expected.
        line: usize,
        /// First line of the record.
        record_line: usize,
        /// The first field of the missing line.
        expected: &'static str,
    },
    /// A line does not have the expected fields.
    #[error("{}:{line}: expected field `{expected}`, found `{found}`", file.display())]
    UnexpectedField {
        /// The file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// The field expected at that place.
        expected: String,
        /// What was found.
        found: String,
    },
    /// A field that should be a number is not one.
    #[error("{}:{line}: field `{field}` is not a number: `{text}`", file.display())]
    NonNumericField {
        /// The file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// Name of the field.
        field: String,
        /// Its text.
        text: String,
    },
    /// There is no epoch between the markers.
    #[error("{}:{line}: no state between `$$SOE` and `$$EOE`", file.display())]
    EmptyTable {
        /// The file.
        file: PathBuf,
        /// Line of `$$EOE`.
        line: usize,
    },
    /// A time is not later than the one before it.
    #[error("{}:{line}: time JD {jd_tdb} is not later than the previous one, JD {previous_jd_tdb}", file.display())]
    NonMonotonicTime {
        /// The file.
        file: PathBuf,
        /// Line of the offending record.
        line: usize,
        /// The previous time, JD TDB.
        previous_jd_tdb: f64,
        /// The offending time, JD TDB.
        jd_tdb: f64,
    },
    /// The step to this epoch differs from the first step by more than 1e-6 (relative).
    #[error("{}:{line}: time step {step_days} d differs from the first step {first_step_days} d (gap or irregular grid)", file.display())]
    GappedTime {
        /// The file.
        file: PathBuf,
        /// Line of the record that ends the offending step.
        line: usize,
        /// The offending step, days.
        step_days: f64,
        /// The first step, days.
        first_step_days: f64,
    },
    /// A CSV row has more (or fewer) fields than the column names.
    #[error("{}:{line}: {found} fields where the column names (line {names_line}) give {expected}", file.display())]
    FieldCount {
        /// The file.
        file: PathBuf,
        /// The row's line.
        line: usize,
        /// Line of the column names (0 when the header has none and HORIZONS' default is assumed).
        names_line: usize,
        /// Number of columns named.
        expected: usize,
        /// Number of fields in the row.
        found: usize,
    },
    /// The radius or speed of a record jumps from its neighbours (a corrupt record).
    #[error(
        "{}:{line}: record at JD {jd_tdb}: {quantity} {value} {unit} differs by {:.3} % from {} record's {neighbour_value} {unit} (more than {:.0} %: a corrupt record)",
        file.display(), 100.0 * relative_jump, if *isolated { "each neighbouring" } else { "the previous" }, 100.0 * MAX_NEIGHBOUR_RELATIVE_JUMP,
        unit = if *quantity == "radius" { "km" } else { "km/s" }
    )]
    Outlier {
        /// The file.
        file: PathBuf,
        /// Line of the record.
        line: usize,
        /// Its epoch, JD TDB.
        jd_tdb: f64,
        /// `radius` (km) or `speed` (km/s).
        quantity: &'static str,
        /// Its value at the record.
        value: f64,
        /// Its value at the neighbour compared with.
        neighbour_value: f64,
        /// |value/neighbour − 1|.
        relative_jump: f64,
        /// True when the record jumps from both neighbours.
        isolated: bool,
    },
    /// A state does not convert to elliptic elements about Saturn.
    #[error("{}:{line}: record at JD {jd_tdb} has no elliptic elements about Saturn: {source}", file.display())]
    Elements {
        /// The file.
        file: PathBuf,
        /// Line of the record.
        line: usize,
        /// Its epoch, JD TDB.
        jd_tdb: f64,
        /// Why the conversion failed.
        source: ElementsError,
    },
    /// The table is sampled too coarsely for the splines.
    #[error(
        "{}:{line}: step {:.4} h is too coarse: the orbital period at the first state's radius {first_radius_km:.0} km (GM of Saturn {gm_km3_s2} km³/s²) is {:.3} h, so the step must not exceed period/{min_samples_per_orbit} = {:.4} h (the splines need many samples per orbit)",
        file.display(), step_days * 24.0, period_days * 24.0, period_days * 24.0 / min_samples_per_orbit
    )]
    CoarseSampling {
        /// The file.
        file: PathBuf,
        /// Line of the second record (the end of the first step).
        line: usize,
        /// The step, days.
        step_days: f64,
        /// Kepler period at the first state's radius, days.
        period_days: f64,
        /// Radius of the first state, km.
        first_radius_km: f64,
        /// The GM of the period.
        gm_km3_s2: f64,
        /// [`MIN_SAMPLES_PER_ORBIT`].
        min_samples_per_orbit: f64,
    },
    /// Two tables that should share a time grid do not.
    #[error(
        "{}:{janus_line} and {}:{epimetheus_line}: the time grids differ at epoch {epoch_index} (0-based)",
        janus_file.display(), epimetheus_file.display()
    )]
    MisalignedPair {
        /// The Janus file.
        janus_file: PathBuf,
        /// Line of the epoch in the Janus file (or its `$$EOE` if it has ended).
        janus_line: usize,
        /// The Epimetheus file.
        epimetheus_file: PathBuf,
        /// Line of the epoch in the Epimetheus file (or its `$$EOE` if it has ended).
        epimetheus_line: usize,
        /// Index of the first epoch that differs.
        epoch_index: usize,
    },
}

/// Layout of the state records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableLayout {
    /// Labelled `X = ...` lines, three or four lines per epoch.
    Plain,
    /// One comma-separated line per epoch (`CSV_FORMAT=YES`).
    Csv,
}

/// Units of the states in the file (`Output units`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputUnits {
    /// km and km/s.
    KmS,
    /// km and km/day.
    KmD,
    /// au and au/day.
    AuD,
}

impl OutputUnits {
    /// Factor from the file's length unit to km.
    pub fn km_per_length_unit(self) -> f64 {
        match self {
            OutputUnits::KmS | OutputUnits::KmD => 1.0,
            OutputUnits::AuD => ASTRONOMICAL_UNIT_KM,
        }
    }

    /// Factor from the file's velocity unit to km/s.
    pub fn km_s_per_velocity_unit(self) -> f64 {
        match self {
            OutputUnits::KmS => 1.0,
            OutputUnits::KmD => 1.0 / SECONDS_PER_DAY,
            OutputUnits::AuD => ASTRONOMICAL_UNIT_KM / SECONDS_PER_DAY,
        }
    }
}

/// What the header of a HORIZONS vector table says.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonsHeader {
    /// Target as written, e.g. `Janus (610)`.
    pub target_body: String,
    /// NAIF id in parentheses after the target name, if any.
    pub target_naif_id: Option<i32>,
    /// Line of the `Target body name` entry.
    pub target_body_line: usize,
    /// Centre as written, e.g. `Saturn (699)`.
    pub centre_body: String,
    /// Frame of the states in the file.
    pub frame: FrameId,
    /// Units of the states in the file.
    pub units: OutputUnits,
    /// Layout of the records.
    pub layout: TableLayout,
}

/// A HORIZONS table as read: header, states (in km, km/s and in the file's frame) and where each
/// epoch sits in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonsTable {
    /// The header.
    pub header: HorizonsHeader,
    /// The states, converted to km and km/s, in `header.frame`.
    pub states: StateTable,
    /// First line (1-based) of each epoch's record.
    pub record_lines: Vec<usize>,
    /// Line of the `$$EOE` marker.
    pub end_marker_line: usize,
}

/// Reads a HORIZONS vector table; states stay in the file's frame (converted to km, km/s).
pub fn read_horizons_file(path: impl AsRef<Path>) -> Result<HorizonsTable, HorizonsError> {
    let file = path.as_ref();
    let text = std::fs::read_to_string(file).map_err(|source| HorizonsError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    parse_horizons_vectors(&text, file)
}

/// Reads a HORIZONS vector table and rotates its states into Saturn's equatorial frame of J2000
/// (the paper's frame, [`FrameId::SaturnEquatorJ2000`]).
pub fn read_horizons_saturn_equatorial(path: impl AsRef<Path>) -> Result<StateTable, HorizonsError> {
    let table = read_horizons_file(path)?;
    Ok(table.states.rotated_to(FrameId::SaturnEquatorJ2000))
}

/// Reads Janus and Epimetheus from two HORIZONS files into Saturn's equatorial frame, checking
/// that each file holds the right target (NAIF 610 and 611) and that both share one time grid.
pub fn read_janus_epimetheus(
    janus_path: impl AsRef<Path>,
    epimetheus_path: impl AsRef<Path>,
) -> Result<JanusEpimetheusTables, HorizonsError> {
    let (janus_file, epimetheus_file) = (janus_path.as_ref(), epimetheus_path.as_ref());
    let janus = read_horizons_file(janus_file)?;
    check_target(&janus.header, janus_file, JANUS_NAIF_ID, "Janus")?;
    let epimetheus = read_horizons_file(epimetheus_file)?;
    check_target(
        &epimetheus.header,
        epimetheus_file,
        EPIMETHEUS_NAIF_ID,
        "Epimetheus",
    )?;
    if let Some(epoch_index) = first_misaligned_epoch(
        &janus.states.times_tdb_days_from_j2000,
        &epimetheus.states.times_tdb_days_from_j2000,
        PAIR_TIME_TOLERANCE_DAYS,
    ) {
        let line_of = |t: &HorizonsTable| {
            t.record_lines
                .get(epoch_index)
                .copied()
                .unwrap_or(t.end_marker_line)
        };
        return Err(HorizonsError::MisalignedPair {
            janus_file: janus_file.to_path_buf(),
            janus_line: line_of(&janus),
            epimetheus_file: epimetheus_file.to_path_buf(),
            epimetheus_line: line_of(&epimetheus),
            epoch_index,
        });
    }
    Ok(JanusEpimetheusTables {
        janus: janus.states.rotated_to(FrameId::SaturnEquatorJ2000),
        epimetheus: epimetheus.states.rotated_to(FrameId::SaturnEquatorJ2000),
    })
}

/// Checks that a header's target is the body with NAIF id `naif_id` (by id, or by name when the
/// header gives no id).
fn check_target(
    header: &HorizonsHeader,
    file: &Path,
    naif_id: i32,
    name: &'static str,
) -> Result<(), HorizonsError> {
    let matches = match header.target_naif_id {
        Some(id) => id == naif_id,
        None => body_name_part(&header.target_body).eq_ignore_ascii_case(name),
    };
    if matches {
        Ok(())
    } else {
        Err(HorizonsError::WrongTarget {
            file: file.to_path_buf(),
            line: header.target_body_line,
            found: header.target_body.clone(),
            expected: name,
        })
    }
}

/// Parses the text of a HORIZONS vector table; `file` is used in error messages only.
pub fn parse_horizons_vectors(text: &str, file: &Path) -> Result<HorizonsTable, HorizonsError> {
    let lines: Vec<&str> = text.lines().collect();
    let ctx = Context { file };
    let start_index =
        find_marker(&lines, 0, "$$SOE").ok_or_else(|| ctx.missing_marker(lines.len(), "$$SOE"))?;
    let end_index = find_marker(&lines, start_index + 1, "$$EOE")
        .ok_or_else(|| ctx.missing_marker(lines.len(), "$$EOE"))?;
    let header_entries = parse_header(&ctx, &lines[..start_index], start_index + 1)?;
    let data_lines: Vec<(usize, &str)> = (start_index + 1..end_index)
        .map(|i| (i + 1, lines[i]))
        .filter(|(_, l)| !l.trim().is_empty())
        .collect();
    let end_marker_line = end_index + 1;
    let layout = match data_lines.first() {
        None => {
            return Err(HorizonsError::EmptyTable {
                file: file.to_path_buf(),
                line: end_marker_line,
            })
        }
        Some((_, l)) if l.contains(',') => TableLayout::Csv,
        Some(_) => TableLayout::Plain,
    };
    let raw = match layout {
        TableLayout::Plain => parse_plain_records(&ctx, &data_lines, end_marker_line)?,
        TableLayout::Csv => parse_csv_records(&ctx, &data_lines, header_entries.column_names.as_ref())?,
    };
    check_time_column(&ctx, &raw)?;

    let header = HorizonsHeader {
        target_body: header_entries.target_body,
        target_naif_id: header_entries.target_naif_id,
        target_body_line: header_entries.target_body_line,
        centre_body: header_entries.centre_body,
        frame: header_entries.frame,
        units: header_entries.units,
        layout,
    };
    let length_factor = header.units.km_per_length_unit();
    let velocity_factor = header.units.km_s_per_velocity_unit();
    let states = StateTable {
        body: header.target_body.clone(),
        centre: header.centre_body.clone(),
        frame: header.frame,
        times_tdb_days_from_j2000: raw.iter().map(|r| r.time_days_from_j2000).collect(),
        positions_km: raw
            .iter()
            .map(|r| r.position.map(|c| c * length_factor))
            .collect(),
        velocities_km_s: raw
            .iter()
            .map(|r| r.velocity.map(|c| c * velocity_factor))
            .collect(),
    };
    check_physical_states(&ctx, &states, &raw)?;
    Ok(HorizonsTable {
        header,
        states,
        record_lines: raw.iter().map(|r| r.line).collect(),
        end_marker_line,
    })
}

/// [`check_states`] on the converted states, naming the file and line of the defect.
fn check_physical_states(ctx: &Context, states: &StateTable, raw: &[RawRecord]) -> Result<(), HorizonsError> {
    let jd = |index: usize| states.times_tdb_days_from_j2000[index] + J2000_JD;
    match check_states(states, SATURN_GM_FOR_CHECKS_KM3_S2) {
        Ok(()) => Ok(()),
        Err(StateDefect::Jump {
            index,
            quantity,
            value,
            neighbour_value,
            relative_jump,
            isolated,
        }) => Err(HorizonsError::Outlier {
            file: ctx.path(),
            line: raw[index].line,
            jd_tdb: jd(index),
            quantity,
            value,
            neighbour_value,
            relative_jump,
            isolated,
        }),
        Err(StateDefect::Elements { index, source }) => Err(HorizonsError::Elements {
            file: ctx.path(),
            line: raw[index].line,
            jd_tdb: jd(index),
            source,
        }),
        Err(StateDefect::CoarseSampling {
            step_days,
            period_days,
            first_radius_km,
        }) => Err(HorizonsError::CoarseSampling {
            file: ctx.path(),
            line: raw[1].line,
            step_days,
            period_days,
            first_radius_km,
            gm_km3_s2: SATURN_GM_FOR_CHECKS_KM3_S2,
            min_samples_per_orbit: MIN_SAMPLES_PER_ORBIT,
        }),
    }
}

/// File name carried through the parser for error messages.
struct Context<'a> {
    file: &'a Path,
}

impl Context<'_> {
    fn path(&self) -> PathBuf {
        self.file.to_path_buf()
    }
    fn missing_marker(&self, line: usize, marker: &'static str) -> HorizonsError {
        HorizonsError::MissingMarker {
            file: self.path(),
            line,
            marker,
        }
    }
    fn truncated(&self, line: usize, expected: &str) -> HorizonsError {
        HorizonsError::TruncatedLine {
            file: self.path(),
            line,
            expected: expected.to_string(),
        }
    }
    fn non_numeric(&self, line: usize, field: &str, text: &str) -> HorizonsError {
        HorizonsError::NonNumericField {
            file: self.path(),
            line,
            field: field.to_string(),
            text: text.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jd_parse_keeps_fraction_digits() {
        let d = parse_jd_as_days_from_j2000("2451545.041666667").unwrap();
        assert!((d - 0.041666667).abs() < 1e-17);
        assert_eq!(parse_jd_as_days_from_j2000("2433282.500000000"), Some(-18262.5));
        assert_eq!(parse_jd_as_days_from_j2000("2451545"), Some(0.0));
        assert_eq!(parse_jd_as_days_from_j2000("24515x5.0"), None);
        assert_eq!(parse_jd_as_days_from_j2000("-1.5"), None);
    }

    #[test]
    fn key_value_pairs_handle_glued_signs_and_missing_values() {
        let pairs = key_value_pairs(" X =-1.5E+05 Y = 2.0E+04 Z =");
        assert_eq!(pairs[0], ("X", Some("-1.5E+05")));
        assert_eq!(pairs[1], ("Y", Some("2.0E+04")));
        assert_eq!(pairs[2], ("Z", None));
        let pairs = key_value_pairs(" VX= 1.0E+01 VY=-2.0E+00 VZ= 3.0E-01");
        assert_eq!(pairs.len(), 3);
        assert_eq!(pairs[1], ("VY", Some("-2.0E+00")));
        assert_eq!(parse_number("1.5D+02"), Some(150.0));
        assert_eq!(parse_number("NaN"), None);
    }

    #[test]
    fn naif_ids_and_units_are_recognised() {
        assert_eq!(naif_id_in_parentheses("Saturn (699)"), Some(699));
        assert_eq!(naif_id_in_parentheses("Saturn Barycenter (6)"), Some(6));
        assert_eq!(naif_id_in_parentheses("Saturn"), None);
        assert_eq!(parse_units("AU-D"), Some(OutputUnits::AuD));
        assert_eq!(parse_units("KM-H"), None);
        // 1 au/day in km/s.
        let v = OutputUnits::AuD.km_s_per_velocity_unit();
        assert!((v - 149_597_870.7 / 86_400.0).abs() < 1e-9);
        assert_eq!(OutputUnits::KmD.km_s_per_velocity_unit(), 1.0 / 86_400.0);
        assert_eq!(OutputUnits::KmD.km_per_length_unit(), 1.0);
    }
}
