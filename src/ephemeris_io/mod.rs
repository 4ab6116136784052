//! Readers of real JPL ephemeris data for Janus and Epimetheus.
//!
//! The paper takes its orbits from JPL HORIZONS (section 2, "Orbital dynamics"): Saturn-centred
//! cartesian states in Saturn's equatorial frame of J2000 (see [`crate::frames`]). This module holds
//! the neutral output of the readers, [`StateTable`], and the checks shared by them:
//! * [`horizons`]: HORIZONS vector tables (plain and CSV layouts);
//! * [`daf`]: the checks, byte-order conversion and writer of DAF/SPK kernels (no feature);
//! * `spk` (cargo feature `spk`): SPK kernels read with the `anise` crate;
//! * [`spk_export`]: the built-in ephemeris as SPK segments (`ephemeris --export-spk`).
//!
//! Integrity of the input data, checked here so that every reader refuses the same things:
//! * [`check_states`]: the states look like a satellite of Saturn sampled finely enough for the
//!   cubic splines of `crate::ephemeris` (no record whose radius or speed jumps from its
//!   neighbours, bound Keplerian states, at least [`MIN_SAMPLES_PER_ORBIT`] samples per orbit);
//! * [`check_span`]: the span covered against what the requested stages need
//!   ([`SpanRequirement`], [`SpanError`]);
//! * [`file_sha256`]: the SHA-256 of an input file, for cache keys that follow the contents of
//!   the files rather than their names.

pub mod daf;
pub mod horizons;
#[cfg(feature = "spk")]
pub mod spk;
pub mod spk_export;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

use crate::elements::{cartesian_to_elements, CartesianState, ElementsError};
use crate::frames::{rotate_vector, rotation_between, FrameId};
use crate::units::{DAYS_PER_JULIAN_YEAR, SECONDS_PER_DAY};

/// NAIF id of Janus.
pub const JANUS_NAIF_ID: i32 = 610;
/// NAIF id of Epimetheus.
pub const EPIMETHEUS_NAIF_ID: i32 = 611;
/// NAIF id of Saturn's body centre.
pub const SATURN_NAIF_ID: i32 = 699;
/// NAIF id of the Saturn system barycentre.
pub const SATURN_BARYCENTRE_NAIF_ID: i32 = 6;

/// Largest relative difference between any time step and the first one for a grid to count as
/// uniform.
pub const UNIFORM_STEP_RELATIVE_TOLERANCE: f64 = 1e-6;

/// GM of Saturn (km³/s², `tab:param`) used by the plausibility checks of read states
/// ([`check_states`]): the orbital period of the sampling check and the bound-orbit test. The
/// checks need only its order of magnitude; the computations take GM from the parameters.
pub const SATURN_GM_FOR_CHECKS_KM3_S2: f64 = 3.7931272e7;

/// Fewest samples per orbital period a table must have. Every consumer interpolates the states
/// with natural cubic splines (`crate::ephemeris::SampledEphemeris::to_spline`, the rotation's
/// orbit input), whose error on a circular motion of period T sampled every h is of order
/// (2π h/T)⁴/384 of the radius: about 8 km on Janus' 151,000 km at the paper's hourly step
/// (16.7 samples per orbit), 30 km at 12 samples, and ruinous below (a daily table has fewer
/// than one sample per orbit, under the Nyquist limit of two). The period is Kepler's,
/// 2π √(r³/GM), from the radius r of the first state.
pub const MIN_SAMPLES_PER_ORBIT: f64 = 12.0;

/// Largest relative change of the radius or of the speed between consecutive records. On a
/// Keplerian orbit of eccentricity e both change by at most about 2π e h/T between samples h
/// apart (T the period), so at most 0.52 e at the coarsest accepted step T/12: below 5e-3 for
/// Janus and Epimetheus (e < 0.01). 5 % is ten times that, and still catches a record set to
/// 0 km, to 1000 km, or with a wrong leading digit.
pub const MAX_NEIGHBOUR_RELATIVE_JUMP: f64 = 0.05;

/// What is wrong with the states of a table ([`check_states`]); indices are 0-based.
#[derive(Debug, Clone, PartialEq)]
pub enum StateDefect {
    /// The radius or the speed of record `index` differs from that of its neighbour(s) by more
    /// than [`MAX_NEIGHBOUR_RELATIVE_JUMP`] (relative).
    Jump {
        /// The offending record.
        index: usize,
        /// `"radius"` (km) or `"speed"` (km/s).
        quantity: &'static str,
        /// Its value at the record.
        value: f64,
        /// Its value at the neighbour it was compared with.
        neighbour_value: f64,
        /// |value/neighbour − 1|.
        relative_jump: f64,
        /// True when the record jumps from both its neighbours (an isolated outlier); false when
        /// the table changes level there (the record jumps from the previous one only).
        isolated: bool,
    },
    /// The state of record `index` has no elliptic elements about Saturn.
    Elements {
        /// The offending record.
        index: usize,
        /// Why the conversion failed.
        source: ElementsError,
    },
    /// The step exceeds the orbital period divided by [`MIN_SAMPLES_PER_ORBIT`].
    CoarseSampling {
        /// The table's step, days.
        step_days: f64,
        /// Kepler period at the first state's radius, days.
        period_days: f64,
        /// Radius of the first state, km.
        first_radius_km: f64,
    },
}

/// Checks that a table's states are those of a satellite of Saturn (GM `gm_km3_s2`) sampled
/// finely enough: no radius or speed jump between records ([`MAX_NEIGHBOUR_RELATIVE_JUMP`]),
/// every state bound and convertible to elements ([`crate::elements::cartesian_to_elements`]),
/// at least [`MIN_SAMPLES_PER_ORBIT`] samples per orbit. Returns the first defect found, in that
/// order (so that an outlier is reported as one rather than as the unbound state it may give).
pub fn check_states(table: &StateTable, gm_km3_s2: f64) -> Result<(), StateDefect> {
    let radii: Vec<f64> = table
        .positions_km
        .iter()
        .map(|&r| Vector3::from(r).norm())
        .collect();
    let speeds: Vec<f64> = table
        .velocities_km_s
        .iter()
        .map(|&v| Vector3::from(v).norm())
        .collect();
    for (quantity, values) in [("radius", &radii), ("speed", &speeds)] {
        if let Some(defect) = first_jump(quantity, values) {
            return Err(defect);
        }
    }
    for (index, (&position_km, &velocity_km_s)) in
        table.positions_km.iter().zip(&table.velocities_km_s).enumerate()
    {
        cartesian_to_elements(
            &CartesianState {
                position_km,
                velocity_km_s,
            },
            gm_km3_s2,
        )
        .map_err(|source| StateDefect::Elements { index, source })?;
    }
    if let (Some(&first_radius_km), Some(step_days)) = (
        radii.first(),
        table
            .times_tdb_days_from_j2000
            .get(1)
            .map(|t1| t1 - table.times_tdb_days_from_j2000[0]),
    ) {
        let period_days =
            2.0 * std::f64::consts::PI * (first_radius_km.powi(3) / gm_km3_s2).sqrt() / SECONDS_PER_DAY;
        if !(step_days <= period_days / MIN_SAMPLES_PER_ORBIT) {
            return Err(StateDefect::CoarseSampling {
                step_days,
                period_days,
                first_radius_km,
            });
        }
    }
    Ok(())
}

/// The first record whose value jumps from its neighbour(s), see [`StateDefect::Jump`].
fn first_jump(quantity: &'static str, values: &[f64]) -> Option<StateDefect> {
    let relative = |a: f64, b: f64| {
        if b == 0.0 {
            f64::INFINITY
        } else {
            (a / b - 1.0).abs()
        }
    };
    let jumps = |a: f64, b: f64| !(relative(a, b) <= MAX_NEIGHBOUR_RELATIVE_JUMP);
    let k = (1..values.len()).find(|&k| jumps(values[k], values[k - 1]))?;
    // Record k differs from record k−1: k is the outlier when it also differs from k+1, record 0
    // is when it is the first pair and k agrees with k+1; otherwise the level changes at k.
    let next_jumps = values.get(k + 1).map(|&next| jumps(values[k], next));
    let (index, neighbour, isolated) = match next_jumps {
        Some(true) => (k, k - 1, true),
        Some(false) if k == 1 => (0, 1, true),
        _ => (k, k - 1, false),
    };
    Some(StateDefect::Jump {
        index,
        quantity,
        value: values[index],
        neighbour_value: values[neighbour],
        relative_jump: relative(values[index], values[neighbour]),
        isolated,
    })
}

/// A span of the ephemeris that a stage needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanRequirement {
    /// The stage (as named in the report, e.g. `orbital-motion`).
    pub stage: &'static str,
    /// Why it needs the span.
    pub purpose: String,
    /// Earliest epoch the ephemeris must cover, days from J2000.
    pub start_days: f64,
    /// Latest epoch the ephemeris must cover, days from J2000.
    pub end_days: f64,
    /// Least length of the covered span, days (runs that start at the ephemeris' start).
    pub min_length_days: f64,
}

/// Decimal year of a time in days from J2000 (2000.0 taken as J2000, as the paper's plots).
fn decimal_year(days: f64) -> f64 {
    2000.0 + days / DAYS_PER_JULIAN_YEAR
}

impl SpanRequirement {
    /// True when `[start, end]` (days) covers the requirement, within `tolerance_days`.
    pub fn is_met_by(&self, (start, end): (f64, f64), tolerance_days: f64) -> bool {
        start <= self.start_days + tolerance_days
            && end >= self.end_days - tolerance_days
            && end - start >= self.min_length_days - tolerance_days
    }
}

impl std::fmt::Display for SpanRequirement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "stage `{}` needs {:.2}–{:.2} ({:.1} to {:.1} d from J2000)",
            self.stage,
            decimal_year(self.start_days),
            decimal_year(self.end_days),
            self.start_days,
            self.end_days
        )?;
        if self.min_length_days > self.end_days - self.start_days {
            write!(f, " and a span of at least {} d", self.min_length_days)?;
        }
        write!(f, " ({})", self.purpose)
    }
}

/// The ephemeris does not cover what the requested stages need.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{origin} covers {:.4}–{:.4} ({:.4} to {:.4} d from J2000), too short: {}",
    decimal_year(covered_days.0), decimal_year(covered_days.1), covered_days.0, covered_days.1,
    unmet.iter().map(|r| r.to_string()).collect::<Vec<_>>().join("; ")
)]
pub struct SpanError {
    /// The ephemeris (e.g. `horizons:DIR`).
    pub origin: String,
    /// Its first and last epochs, days from J2000.
    pub covered_days: (f64, f64),
    /// The requirements it does not meet (at least one).
    pub unmet: Vec<SpanRequirement>,
}

/// Checks a covered span against requirements: an error listing every unmet one. A span
/// shorter by at most `tolerance_days` at either end counts as covering.
pub fn check_span(
    origin: &str,
    covered_days: (f64, f64),
    requirements: &[SpanRequirement],
    tolerance_days: f64,
) -> Result<(), SpanError> {
    let unmet: Vec<SpanRequirement> = requirements
        .iter()
        .filter(|r| !r.is_met_by(covered_days, tolerance_days))
        .cloned()
        .collect();
    if unmet.is_empty() {
        Ok(())
    } else {
        Err(SpanError {
            origin: origin.to_string(),
            covered_days,
            unmet,
        })
    }
}

/// Size, modification time and SHA-256 of the files hashed so far in this process.
/// A file's size, modification time and digest, as last read.
type FileStamp = (u64, SystemTime, String);

static FILE_DIGESTS: Mutex<Option<HashMap<PathBuf, FileStamp>>> = Mutex::new(None);

/// A file modified less than this long before it is hashed is not memoised by [`file_sha256`]:
/// file times tick in steps of a few milliseconds, so a second write of the same size inside
/// one tick would keep the time (git's "racy clean" rule, with a wide margin).
pub const DIGEST_MEMO_MIN_AGE: std::time::Duration = std::time::Duration::from_secs(2);

/// Hex SHA-256 of a file's bytes (`crate::cache::sha256_hex`), for cache keys that change when
/// the contents change. Within one process a file whose size and modification time are those
/// of its last hashing is not read again (a fast path for the several keys of one run), unless
/// it was then younger than [`DIGEST_MEMO_MIN_AGE`]; across processes every call hashes. A
/// missing or unreadable file is the I/O error.
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    let metadata = std::fs::metadata(path)?;
    let stamp = (metadata.len(), metadata.modified()?);
    if let Ok(memo) = FILE_DIGESTS.lock() {
        if let Some((len, modified, digest)) = memo.as_ref().and_then(|m| m.get(path)) {
            if (*len, *modified) == stamp {
                return Ok(digest.clone());
            }
        }
    }
    let bytes = std::fs::read(path)?;
    let digest = crate::cache::sha256_hex(&bytes);
    // The stamp of the bytes read: taken again, so a write between metadata and read is not memoised.
    let metadata = std::fs::metadata(path)?;
    let old_enough = SystemTime::now()
        .duration_since(stamp.1)
        .is_ok_and(|age| age >= DIGEST_MEMO_MIN_AGE);
    if old_enough && (metadata.len(), metadata.modified()?) == stamp && metadata.len() == bytes.len() as u64 {
        if let Ok(mut memo) = FILE_DIGESTS.lock() {
            memo.get_or_insert_with(HashMap::new)
                .insert(path.to_path_buf(), (stamp.0, stamp.1, digest.clone()));
        }
    }
    Ok(digest)
}

/// Sampled cartesian states of one body relative to a centre, in one frame.
///
/// Times are TDB days from J2000 (JD 2451545.0 TDB); positions in km, velocities in km/s.
/// The three vectors have the same length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateTable {
    /// The body whose states these are, as named by the source (e.g. `"Janus (610)"`).
    pub body: String,
    /// The centre the states are relative to (e.g. `"Saturn (699)"`).
    pub centre: String,
    /// The frame of the components.
    pub frame: FrameId,
    /// Sampling times, TDB days from J2000.
    pub times_tdb_days_from_j2000: Vec<f64>,
    /// Positions, km.
    pub positions_km: Vec<[f64; 3]>,
    /// Velocities, km/s.
    pub velocities_km_s: Vec<[f64; 3]>,
}

impl StateTable {
    /// Number of epochs.
    pub fn len(&self) -> usize {
        self.times_tdb_days_from_j2000.len()
    }

    /// True when the table holds no epoch.
    pub fn is_empty(&self) -> bool {
        self.times_tdb_days_from_j2000.is_empty()
    }

    /// First and last epochs, days from J2000 (`None` for an empty table).
    pub fn span_days(&self) -> Option<(f64, f64)> {
        Some((
            *self.times_tdb_days_from_j2000.first()?,
            *self.times_tdb_days_from_j2000.last()?,
        ))
    }

    /// The same states with their components in `target` (a constant rotation: positions and
    /// velocities turn alike).
    pub fn rotated_to(&self, target: FrameId) -> StateTable {
        let rotation = rotation_between(self.frame, target);
        StateTable {
            body: self.body.clone(),
            centre: self.centre.clone(),
            frame: target,
            times_tdb_days_from_j2000: self.times_tdb_days_from_j2000.clone(),
            positions_km: self
                .positions_km
                .iter()
                .map(|p| rotate_vector(&rotation, *p))
                .collect(),
            velocities_km_s: self
                .velocities_km_s
                .iter()
                .map(|v| rotate_vector(&rotation, *v))
                .collect(),
        }
    }
}

/// Janus and Epimetheus sampled on one common time grid, in one frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JanusEpimetheusTables {
    /// States of Janus.
    pub janus: StateTable,
    /// States of Epimetheus, at the same times as `janus`.
    pub epimetheus: StateTable,
}

impl JanusEpimetheusTables {
    /// The span both tables cover, days from J2000 (`None` when either is empty).
    pub fn span_days(&self) -> Option<(f64, f64)> {
        let (j, e) = (self.janus.span_days()?, self.epimetheus.span_days()?);
        Some((j.0.max(e.0), j.1.min(e.1)))
    }
}

/// What is wrong with a time column, at which index (0-based) of the column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GridDefect {
    /// `times[index]` is not later than `times[index - 1]`.
    NotIncreasing {
        /// Index of the offending time.
        index: usize,
        /// The earlier time, days.
        previous_days: f64,
        /// The offending time, days.
        time_days: f64,
    },
    /// The step ending at `times[index]` differs from the first step by more than
    /// [`UNIFORM_STEP_RELATIVE_TOLERANCE`] (relative).
    Gap {
        /// Index of the time that ends the offending step.
        index: usize,
        /// The offending step, days.
        step_days: f64,
        /// The first step of the column, days.
        first_step_days: f64,
    },
}

/// Checks that `times_days` increases with a uniform step; returns the first defect found.
/// Columns of zero or one time are accepted.
pub fn check_uniform_grid(times_days: &[f64]) -> Result<(), GridDefect> {
    let Some(first_step_days) = times_days.get(1).map(|t1| t1 - times_days[0]) else {
        return Ok(());
    };
    for (index, pair) in times_days.windows(2).enumerate().map(|(i, w)| (i + 1, w)) {
        let step_days = pair[1] - pair[0];
        if step_days <= 0.0 || step_days.is_nan() {
            return Err(GridDefect::NotIncreasing {
                index,
                previous_days: pair[0],
                time_days: pair[1],
            });
        }
        if (step_days - first_step_days).abs() > UNIFORM_STEP_RELATIVE_TOLERANCE * first_step_days {
            return Err(GridDefect::Gap {
                index,
                step_days,
                first_step_days,
            });
        }
    }
    Ok(())
}

/// First index where two time columns differ by more than `tolerance_days`, or where one ends
/// before the other (then the index is the shorter length).
pub fn first_misaligned_epoch(a_days: &[f64], b_days: &[f64], tolerance_days: f64) -> Option<usize> {
    let common = a_days.len().min(b_days.len());
    (0..common)
        .find(|&i| (a_days[i] - b_days[i]).abs() > tolerance_days)
        .or(if a_days.len() == b_days.len() {
            None
        } else {
            Some(common)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_grid_checks_order_and_step() {
        let uniform: Vec<f64> = (0..50).map(|i| -100.0 + i as f64 / 24.0).collect();
        assert_eq!(check_uniform_grid(&uniform), Ok(()));
        let mut repeated = uniform.clone();
        repeated.insert(11, uniform[10]);
        assert!(matches!(
            check_uniform_grid(&repeated),
            Err(GridDefect::NotIncreasing { index: 11, .. })
        ));
        let mut reversed = uniform.clone();
        reversed.reverse();
        assert!(matches!(
            check_uniform_grid(&reversed),
            Err(GridDefect::NotIncreasing { index: 1, .. })
        ));
        let mut gapped = uniform.clone();
        gapped.remove(20);
        assert!(matches!(
            check_uniform_grid(&gapped),
            Err(GridDefect::Gap { index: 20, .. })
        ));
        // A step change just inside the tolerance passes, just outside fails.
        let h = 1.0 / 24.0;
        let inside = [0.0, h, 2.0 * h + 0.9e-6 * h];
        let outside = [0.0, h, 2.0 * h + 1.1e-6 * h];
        assert_eq!(check_uniform_grid(&inside), Ok(()));
        assert!(matches!(
            check_uniform_grid(&outside),
            Err(GridDefect::Gap { index: 2, .. })
        ));
    }

    #[test]
    fn misalignment_is_found_at_first_differing_or_missing_epoch() {
        let a = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(first_misaligned_epoch(&a, &a, 1e-9), None);
        assert_eq!(first_misaligned_epoch(&a, &[0.0, 1.0, 2.5, 3.0], 1e-9), Some(2));
        assert_eq!(first_misaligned_epoch(&a, &a[..3], 1e-9), Some(3));
    }
}

/// Errors turning read tables into a sampled ephemeris.
#[derive(Debug, thiserror::Error)]
pub enum ConversionError {
    #[error("the {body} table is in frame {frame}, not Saturn's equator")]
    WrongFrame { body: String, frame: &'static str },
    #[error("the two tables have different lengths ({janus} and {epimetheus} epochs)")]
    Lengths { janus: usize, epimetheus: usize },
    #[error("{0}")]
    Grid(#[from] crate::ephemeris::SplineError),
    #[error("{0}")]
    Ephemeris(#[from] crate::ephemeris::EphemerisError),
}

/// The aligned Janus and Epimetheus tables (in Saturn's equatorial frame) as the
/// [`crate::ephemeris::SampledEphemeris`] every downstream computation uses.
pub fn to_sampled_ephemeris(
    tables: &JanusEpimetheusTables,
) -> Result<crate::ephemeris::SampledEphemeris, ConversionError> {
    for t in [&tables.janus, &tables.epimetheus] {
        if t.frame != FrameId::SaturnEquatorJ2000 {
            return Err(ConversionError::WrongFrame {
                body: t.body.clone(),
                frame: t.frame.name(),
            });
        }
    }
    let (j, e) = (&tables.janus, &tables.epimetheus);
    if j.len() != e.len() {
        return Err(ConversionError::Lengths {
            janus: j.len(),
            epimetheus: e.len(),
        });
    }
    let n = j.len();
    let times = &j.times_tdb_days_from_j2000;
    let step = if n > 1 {
        (times[n - 1] - times[0]) / (n as f64 - 1.0)
    } else {
        1.0
    };
    let grid = crate::ephemeris::UniformGrid::new(times[0], step, n)?;
    let states = (0..n)
        .map(|i| {
            let (rj, vj, re, ve) = (
                j.positions_km[i],
                j.velocities_km_s[i],
                e.positions_km[i],
                e.velocities_km_s[i],
            );
            [
                rj[0], rj[1], rj[2], vj[0], vj[1], vj[2], re[0], re[1], re[2], ve[0], ve[1], ve[2],
            ]
        })
        .collect();
    Ok(crate::ephemeris::SampledEphemeris::new(grid, states)?)
}
