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

/// Index of the first line at or after `from` whose trimmed text is `marker`.
fn find_marker(lines: &[&str], from: usize, marker: &str) -> Option<usize> {
    (from..lines.len()).find(|&i| lines[i].trim() == marker)
}

/// The header entries the reader needs, validated.
struct HeaderEntries {
    target_body: String,
    target_naif_id: Option<i32>,
    target_body_line: usize,
    centre_body: String,
    frame: FrameId,
    units: OutputUnits,
    /// CSV column names and their line, when the header lists them.
    column_names: Option<(usize, Vec<String>)>,
}

/// Parses and validates the header (`header_lines` are the lines before `$$SOE`, whose line number
/// is `start_marker_line`).
fn parse_header(
    ctx: &Context,
    header_lines: &[&str],
    start_marker_line: usize,
) -> Result<HeaderEntries, HorizonsError> {
    let entry = |key: &str| -> Option<(usize, String)> {
        header_lines.iter().enumerate().find_map(|(i, line)| {
            let (k, v) = line.split_once(':')?;
            (k.trim().eq_ignore_ascii_case(key)).then(|| (i + 1, strip_source_note(v)))
        })
    };
    let missing = |entry: &'static str| HorizonsError::MissingHeader {
        file: ctx.path(),
        line: start_marker_line,
        entry,
    };

    let (target_body_line, target_body) =
        entry("Target body name").ok_or_else(|| missing("Target body name"))?;
    let (centre_line, centre_body) = entry("Center body name").ok_or_else(|| missing("Center body name"))?;
    check_centre(ctx, centre_line, &centre_body)?;
    if let Some((site_line, site)) = entry("Center-site name") {
        if !site.eq_ignore_ascii_case("BODY CENTER") {
            return Err(HorizonsError::WrongCentre {
                file: ctx.path(),
                line: site_line,
                found: site,
                reason: "the centre site must be the body centre, not a site on Saturn",
            });
        }
    }
    let frame_entry = entry("Reference frame").ok_or_else(|| missing("Reference frame"))?;
    let frame = parse_frame(
        ctx,
        frame_entry,
        entry("Coordinate systm").or_else(|| entry("Coordinate system")),
    )?;
    let (units_line, units_text) = entry("Output units").ok_or_else(|| missing("Output units"))?;
    let units = parse_units(&units_text).ok_or_else(|| HorizonsError::UnsupportedUnits {
        file: ctx.path(),
        line: units_line,
        found: units_text.clone(),
    })?;
    let column_names = find_column_names(ctx, header_lines)?;
    Ok(HeaderEntries {
        target_naif_id: naif_id_in_parentheses(&target_body),
        target_body,
        target_body_line,
        centre_body,
        frame,
        units,
        column_names,
    })
}

/// The value of a header entry without HORIZONS' trailing `{source: ...}` note.
fn strip_source_note(value: &str) -> String {
    value.split('{').next().unwrap_or("").trim().to_string()
}

/// The NAIF id written in parentheses at the end of a body name, e.g. 699 in `Saturn (699)`.
fn naif_id_in_parentheses(body: &str) -> Option<i32> {
    let open = body.rfind('(')?;
    let close = body[open..].find(')')? + open;
    body[open + 1..close].trim().parse().ok()
}

/// A body name without its parenthesised id.
fn body_name_part(body: &str) -> &str {
    body.split('(').next().unwrap_or("").trim()
}

/// Accepts only Saturn's body centre (see the module documentation).
fn check_centre(ctx: &Context, line: usize, centre: &str) -> Result<(), HorizonsError> {
    let name = body_name_part(centre);
    let refuse = |reason| HorizonsError::WrongCentre {
        file: ctx.path(),
        line,
        found: centre.to_string(),
        reason,
    };
    match naif_id_in_parentheses(centre) {
        Some(SATURN_NAIF_ID) => Ok(()),
        Some(SATURN_BARYCENTRE_NAIF_ID) => Err(refuse(
            "the Saturn system barycentre (6) is ~290 km from Saturn's centre; request centre 699 (@699)",
        )),
        Some(_) => Err(refuse(
            "states must be relative to Saturn's body centre, NAIF 699 (@699)",
        )),
        None if name.eq_ignore_ascii_case("Saturn") => Ok(()),
        None => Err(refuse(
            "states must be relative to Saturn's body centre, NAIF 699 (@699)",
        )),
    }
}

/// Frame from the `Reference frame` entry and, in older HORIZONS headers, `Coordinate systm`.
fn parse_frame(
    ctx: &Context,
    (frame_line, frame_text): (usize, String),
    coordinate_system: Option<(usize, String)>,
) -> Result<FrameId, HorizonsError> {
    let unknown = |line: usize, found: &str| HorizonsError::UnknownFrame {
        file: ctx.path(),
        line,
        found: found.to_string(),
    };
    let reference = frame_text.to_ascii_lowercase();
    let base = if reference == "icrf" || reference == "icrf/j2000.0" || reference == "j2000" {
        FrameId::Icrf
    } else if reference == "ecliptic of j2000.0" {
        FrameId::EclipticJ2000
    } else {
        return Err(unknown(frame_line, &frame_text));
    };
    let Some((system_line, system_text)) = coordinate_system else {
        return Ok(base);
    };
    let system = system_text.to_ascii_lowercase();
    match (base, system.as_str()) {
        (_, "ecliptic and mean equinox of reference epoch") => Ok(FrameId::EclipticJ2000),
        (FrameId::Icrf, "earth mean equator and equinox of reference epoch") => Ok(FrameId::Icrf),
        _ => Err(unknown(system_line, &system_text)),
    }
}

/// Units from the `Output units` entry.
fn parse_units(text: &str) -> Option<OutputUnits> {
    match text.trim().to_ascii_uppercase().as_str() {
        "KM-S" => Some(OutputUnits::KmS),
        "KM-D" => Some(OutputUnits::KmD),
        "AU-D" => Some(OutputUnits::AuD),
        _ => None,
    }
}

/// The column-name line of the header (it starts with the time column, `JDTDB`), checked for the
/// time scale. Returns its line and its comma-separated names when it has commas (CSV layout).
fn find_column_names(
    ctx: &Context,
    header_lines: &[&str],
) -> Result<Option<(usize, Vec<String>)>, HorizonsError> {
    let found = header_lines.iter().enumerate().rev().find(|(_, l)| {
        let t = l.trim_start();
        t.starts_with("JD") && t[2..].starts_with(|c: char| c.is_ascii_uppercase())
    });
    let Some((index, line)) = found else {
        return Ok(None);
    };
    let names: Vec<String> = line
        .split(',')
        .map(|n| n.trim().to_string())
        .filter(|n| !n.is_empty())
        .collect();
    let time_name = names.first().map(String::as_str).unwrap_or("");
    if time_name != "JDTDB" {
        return Err(HorizonsError::UnsupportedTimeScale {
            file: ctx.path(),
            line: index + 1,
            found: time_name.trim_start_matches("JD").to_string(),
        });
    }
    Ok(line.contains(',').then_some((index + 1, names)))
}

/// One epoch as read, before unit conversion.
struct RawRecord {
    line: usize,
    time_days_from_j2000: f64,
    position: [f64; 3],
    velocity: [f64; 3],
}

/// Parses a JD written in decimal into days from J2000, keeping the integer and fractional parts
/// apart so that no digit of the fraction is lost.
fn parse_jd_as_days_from_j2000(text: &str) -> Option<f64> {
    let text = text.trim();
    let (integer, fraction) = text.split_once('.').unwrap_or((text, ""));
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if integer.is_empty() || !digits(integer) || !digits(fraction) || integer.len() > 15 {
        return None;
    }
    let whole_days = integer.parse::<i64>().ok()? - J2000_JD as i64;
    let fraction_days = if fraction.is_empty() {
        0.0
    } else {
        format!("0.{fraction}").parse::<f64>().ok()?
    };
    Some(whole_days as f64 + fraction_days)
}

/// Parses a number field; Fortran-style `D` exponents are accepted.
fn parse_number(text: &str) -> Option<f64> {
    let text = text.trim();
    let value: f64 = match text.parse() {
        Ok(value) => value,
        Err(_) if text.contains(['D', 'd']) => text.replace(['D', 'd'], "E").parse().ok()?,
        Err(_) => return None,
    };
    value.is_finite().then_some(value)
}

/// Splits a plain-layout line `X = 1.0 Y =-2.0 Z = 3.0` into (key, value) pairs; a key whose value
/// is missing gets `None`.
fn key_value_pairs(line: &str) -> Vec<(&str, Option<&str>)> {
    let mut tokens: Vec<&str> = Vec::with_capacity(9);
    for word in line.split_whitespace() {
        let mut rest = word;
        while let Some(position) = rest.find('=') {
            if position > 0 {
                tokens.push(&rest[..position]);
            }
            tokens.push("=");
            rest = &rest[position + 1..];
        }
        if !rest.is_empty() {
            tokens.push(rest);
        }
    }
    let mut pairs = Vec::with_capacity(3);
    let mut i = 0;
    while i < tokens.len() {
        let key = tokens[i];
        if tokens.get(i + 1) == Some(&"=") {
            let value = tokens.get(i + 2).copied().filter(|v| *v != "=");
            i += if value.is_some() { 3 } else { 2 };
            pairs.push((key, value));
        } else {
            pairs.push((key, None));
            i += 1;
        }
    }
    pairs
}

/// True when a plain-layout line starts with a field name (`X`, `VX`, `LT`) rather than a JD.
fn is_field_line(line: &str) -> bool {
    line.trim_start().starts_with(|c: char| c.is_ascii_alphabetic())
}

/// Reads the three numbers named `keys` from a plain-layout line.
fn parse_labelled_triple(
    ctx: &Context,
    line_number: usize,
    line: &str,
    keys: [&str; 3],
) -> Result<[f64; 3], HorizonsError> {
    let pairs = key_value_pairs(line);
    let mut values = [0.0; 3];
    for (k, key) in keys.iter().enumerate() {
        let Some((found_key, value)) = pairs.get(k) else {
            return Err(ctx.truncated(line_number, key));
        };
        if found_key != key {
            return Err(HorizonsError::UnexpectedField {
                file: ctx.path(),
                line: line_number,
                expected: key.to_string(),
                found: found_key.to_string(),
            });
        }
        let text = value.as_deref().ok_or_else(|| ctx.truncated(line_number, key))?;
        values[k] = parse_number(text).ok_or_else(|| ctx.non_numeric(line_number, key, text))?;
    }
    if let Some((extra, _)) = pairs.get(3) {
        return Err(HorizonsError::UnexpectedField {
            file: ctx.path(),
            line: line_number,
            expected: "end of line".to_string(),
            found: extra.to_string(),
        });
    }
    Ok(values)
}

/// Parses a plain-layout epoch line `JD = A.D. date time TDB` into days from J2000.
fn parse_epoch_line(ctx: &Context, line_number: usize, line: &str) -> Result<f64, HorizonsError> {
    let (jd_text, calendar) = line.split_once('=').unwrap_or((line, ""));
    let jd_text = jd_text.trim();
    let days =
        parse_jd_as_days_from_j2000(jd_text).ok_or_else(|| ctx.non_numeric(line_number, "JDTDB", jd_text))?;
    let scale = calendar.split_whitespace().last();
    match scale {
        None => Err(ctx.truncated(line_number, "calendar date and time scale")),
        Some("TDB") => Ok(days),
        Some(s) if s.chars().all(|c| c.is_ascii_alphabetic()) => Err(HorizonsError::UnsupportedTimeScale {
            file: ctx.path(),
            line: line_number,
            found: s.to_string(),
        }),
        Some(_) => Err(ctx.truncated(line_number, "time scale after the calendar date")),
    }
}

/// Parses the records of the plain layout.
fn parse_plain_records(
    ctx: &Context,
    data_lines: &[(usize, &str)],
    end_marker_line: usize,
) -> Result<Vec<RawRecord>, HorizonsError> {
    let mut records = Vec::new();
    let mut i = 0;
    while i < data_lines.len() {
        let (record_line, epoch_text) = data_lines[i];
        if is_field_line(epoch_text) {
            return Err(HorizonsError::UnexpectedField {
                file: ctx.path(),
                line: record_line,
                expected: "JDTDB".to_string(),
                found: key_value_pairs(epoch_text)
                    .first()
                    .map(|p| p.0.to_string())
                    .unwrap_or_default(),
            });
        }
        let time_days_from_j2000 = parse_epoch_line(ctx, record_line, epoch_text)?;
        let next_field_line = |offset: usize, expected: &'static str| {
            match data_lines.get(i + offset) {
                Some(&(n, text)) if is_field_line(text) => Ok((n, text)),
                Some(&(n, _)) => Err((n, expected)),
                None => Err((end_marker_line, expected)),
            }
            .map_err(|(line, expected)| HorizonsError::TruncatedRecord {
                file: ctx.path(),
                line,
                record_line,
                expected,
            })
        };
        let (position_line, position_text) = next_field_line(1, "X")?;
        let position = parse_labelled_triple(ctx, position_line, position_text, ["X", "Y", "Z"])?;
        let (velocity_line, velocity_text) = next_field_line(2, "VX")?;
        let velocity = parse_labelled_triple(ctx, velocity_line, velocity_text, ["VX", "VY", "VZ"])?;
        i += 3;
        if let Some(&(extra_line, extra_text)) = data_lines.get(i) {
            if is_field_line(extra_text) {
                parse_labelled_triple(ctx, extra_line, extra_text, ["LT", "RG", "RR"])?;
                i += 1;
            }
        }
        records.push(RawRecord {
            line: record_line,
            time_days_from_j2000,
            position,
            velocity,
        });
    }
    Ok(records)
}

/// Positions in a CSV row of the columns the reader needs.
struct CsvColumns {
    count: usize,
    names_line: usize,
    /// Without column names in the header: the row may also carry HORIZONS' `LT, RG, RR`.
    default_names: bool,
    names: Vec<String>,
    time: usize,
    position: [usize; 3],
    velocity: [usize; 3],
    extra_numeric: Vec<usize>,
}

/// Locates the needed columns among the header's names (or HORIZONS' default order).
fn csv_columns(
    ctx: &Context,
    column_names: Option<&(usize, Vec<String>)>,
) -> Result<CsvColumns, HorizonsError> {
    let default_names = ["JDTDB", "Calendar Date (TDB)", "X", "Y", "Z", "VX", "VY", "VZ"];
    let (names_line, names): (usize, Vec<String>) = match column_names {
        Some((line, names)) => (*line, names.clone()),
        None => (0, default_names.iter().map(|s| s.to_string()).collect()),
    };
    let index_of = |column: &'static str| {
        names
            .iter()
            .position(|n| n == column)
            .ok_or(HorizonsError::MissingColumn {
                file: ctx.path(),
                line: names_line,
                column,
            })
    };
    let time = index_of("JDTDB")?;
    let position = [index_of("X")?, index_of("Y")?, index_of("Z")?];
    let velocity = [index_of("VX")?, index_of("VY")?, index_of("VZ")?];
    let extra_numeric = ["LT", "RG", "RR"]
        .iter()
        .filter_map(|c| names.iter().position(|n| n == c))
        .collect();
    Ok(CsvColumns {
        count: names.len(),
        names_line,
        default_names: column_names.is_none(),
        names,
        time,
        position,
        velocity,
        extra_numeric,
    })
}

/// Parses the records of the CSV layout.
fn parse_csv_records(
    ctx: &Context,
    data_lines: &[(usize, &str)],
    column_names: Option<&(usize, Vec<String>)>,
) -> Result<Vec<RawRecord>, HorizonsError> {
    let columns = csv_columns(ctx, column_names)?;
    let mut records = Vec::with_capacity(data_lines.len());
    for &(line, text) in data_lines {
        let mut fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.last() == Some(&"") {
            fields.pop();
        }
        if fields.len() < columns.count {
            return Err(ctx.truncated(line, &columns.names[fields.len()]));
        }
        // HORIZONS' layout with light time adds three numeric columns to the default eight.
        let default_with_light_time = columns.default_names && fields.len() == columns.count + 3;
        if fields.len() > columns.count && !default_with_light_time {
            return Err(HorizonsError::FieldCount {
                file: ctx.path(),
                line,
                names_line: columns.names_line,
                expected: columns.count,
                found: fields.len(),
            });
        }
        let number = |index: usize| {
            parse_number(fields[index])
                .ok_or_else(|| ctx.non_numeric(line, &columns.names[index], fields[index]))
        };
        let time_days_from_j2000 = parse_jd_as_days_from_j2000(fields[columns.time])
            .ok_or_else(|| ctx.non_numeric(line, "JDTDB", fields[columns.time]))?;
        let position = [
            number(columns.position[0])?,
            number(columns.position[1])?,
            number(columns.position[2])?,
        ];
        let velocity = [
            number(columns.velocity[0])?,
            number(columns.velocity[1])?,
            number(columns.velocity[2])?,
        ];
        for &index in &columns.extra_numeric {
            number(index)?;
        }
        if default_with_light_time {
            for (name, text) in ["LT", "RG", "RR"].iter().zip(&fields[columns.count..]) {
                parse_number(text).ok_or_else(|| ctx.non_numeric(line, name, text))?;
            }
        }
        records.push(RawRecord {
            line,
            time_days_from_j2000,
            position,
            velocity,
        });
    }
    Ok(records)
}

/// Checks that the times increase on a uniform grid, naming the line of the first bad record.
fn check_time_column(ctx: &Context, records: &[RawRecord]) -> Result<(), HorizonsError> {
    let times: Vec<f64> = records.iter().map(|r| r.time_days_from_j2000).collect();
    match check_uniform_grid(&times) {
        Ok(()) => Ok(()),
        Err(GridDefect::NotIncreasing {
            index,
            previous_days,
            time_days,
        }) => Err(HorizonsError::NonMonotonicTime {
            file: ctx.path(),
            line: records[index].line,
            previous_jd_tdb: previous_days + J2000_JD,
            jd_tdb: time_days + J2000_JD,
        }),
        Err(GridDefect::Gap {
            index,
            step_days,
            first_step_days,
        }) => Err(HorizonsError::GappedTime {
            file: ctx.path(),
            line: records[index].line,
            step_days,
            first_step_days,
        }),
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
