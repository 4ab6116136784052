//! States of Janus and Epimetheus from local JPL SPK kernels, read with the `anise` crate
//! (cargo feature `spk`; `anise` is built with `default-features = false`, so it never downloads).
//!
//! The paper's orbits come from the JPL satellite kernels (section 2: "NAIF kernels SAT299 for Janus
//! and Epimetheus, and SAT317 for Saturn"). Those kernels give Janus (NAIF 610) and Epimetheus (611)
//! relative to the Saturn system barycentre (6), and Saturn's body centre (699) relative to the same
//! barycentre. `anise` walks that tree, so a query of 610 relative to 699 subtracts the 699 − 6 leg
//! itself: the states returned are Saturn-centred, as in the paper. They come in the kernels' J2000
//! frame (the ICRF, [`FrameId::Icrf`]) and are rotated into Saturn's equatorial frame of J2000
//! ([`FrameId::SaturnEquatorJ2000`], see [`crate::frames`]).
//!
//! Each kernel is first checked and put in the machine's byte order in memory by
//! [`crate::ephemeris_io::daf`] (a `BIG-IEEE` kernel such as the Cassini archive's is converted;
//! a transfer file, another DAF kind, a truncated file or a summary pointing past the end is
//! refused with its own message), then parsed by `anise` from those bytes ([`OpenedKernels`]).
//! The bodies are checked from the segment summaries before any state is computed: a kernel that
//! does not join 610 or 611 to 699 is refused naming the missing bodies and what it holds, with
//! each body's centre and coverage windows in calendar dates ([`SpkError::MissingBodies`]).
//!
//! # How to run it
//! 1. Get a Saturn satellite kernel holding 610, 611 and 699 (e.g. `sat441.bsp`, or the paper's
//!    `sat299.bsp` with `sat317.bsp`) from NAIF's generic kernels, on a machine with network access.
//! 2. Build with `cargo build --release --features spk`.
//! 3. Call [`read_spk_janus_epimetheus`] with the kernel paths and a [`UniformSampling`], e.g.
//!    [`UniformSampling::hourly_1950_to_2050`] for the paper's one-hour grid over 1950–2050:
//!    ```ignore
//!    use janus_epimetheus::ephemeris_io::spk::{read_spk_janus_epimetheus, UniformSampling};
//!    let kernels = vec![std::path::PathBuf::from("/data/naif/sat441.bsp")];
//!    let pair = read_spk_janus_epimetheus(&kernels, &UniformSampling::hourly_1950_to_2050())?;
//!    ```
//!    The kernel must cover the whole grid for 610, 611 and the legs joining them to 699, or
//!    [`SpkError::OutsideCoverage`] says which body falls short.

use std::path::PathBuf;

use anise::almanac::Almanac;
use anise::frames::Frame;
use anise::naif::SPK;
use anise::time::Epoch;
use thiserror::Error;

use crate::frames::FrameId;
use crate::units::SECONDS_PER_DAY;

use super::daf::{body_label, calendar_tdb, open_spk, DafError, SegmentSummary};
use super::{JanusEpimetheusTables, StateTable, EPIMETHEUS_NAIF_ID, JANUS_NAIF_ID, SATURN_NAIF_ID};

/// A uniform time grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformSampling {
    /// First time, TDB days from J2000.
    pub start_tdb_days_from_j2000: f64,
    /// Step, days (positive).
    pub step_days: f64,
    /// Number of epochs (at least one).
    pub epochs: usize,
}

impl UniformSampling {
    /// The paper's sampling: one hour, from 1950.0 to 2050.0 (J2000 ± 50 Julian years), both ends
    /// included (876,601 epochs).
    pub fn hourly_1950_to_2050() -> Self {
        let half_span_days = 50.0 * crate::units::DAYS_PER_JULIAN_YEAR;
        let epochs_per_day = 24;
        UniformSampling {
            start_tdb_days_from_j2000: -half_span_days,
            step_days: 1.0 / epochs_per_day as f64,
            epochs: (2.0 * half_span_days * epochs_per_day as f64).round() as usize + 1,
        }
    }

    /// The sampling times, TDB days from J2000.
    pub fn times_tdb_days_from_j2000(&self) -> Vec<f64> {
        (0..self.epochs)
            .map(|i| self.start_tdb_days_from_j2000 + i as f64 * self.step_days)
            .collect()
    }

    /// Last time of the grid, TDB days from J2000.
    pub fn end_tdb_days_from_j2000(&self) -> f64 {
        self.start_tdb_days_from_j2000 + self.epochs.saturating_sub(1) as f64 * self.step_days
    }

    /// Checks that the grid is usable (finite start, positive finite step, at least one epoch).
    pub fn validate(&self) -> Result<(), SpkError> {
        let invalid = |parameter, reason| SpkError::InvalidSampling { parameter, reason };
        if !self.start_tdb_days_from_j2000.is_finite() {
            return Err(invalid("start_tdb_days_from_j2000", "must be finite"));
        }
        if !(self.step_days.is_finite() && self.step_days > 0.0) {
            return Err(invalid("step_days", "must be finite and positive"));
        }
        if self.epochs == 0 {
            return Err(invalid("epochs", "must be at least 1"));
        }
        Ok(())
    }
}

/// Errors of the SPK reader; each names the kernel file(s), body or parameter involved.
#[derive(Debug, Error)]
pub enum SpkError {
    /// No kernel path was given.
    #[error("no SPK kernel given")]
    NoKernel,
    /// A kernel file does not exist.
    #[error("{}: SPK kernel not found", path.display())]
    MissingFile {
        /// The path given.
        path: PathBuf,
    },
    /// `anise` could not load a kernel.
    #[error("{}: cannot load SPK kernel: {message}", path.display())]
    Load {
        /// The kernel.
        path: PathBuf,
        /// anise's message.
        message: String,
    },
    /// A requested body is not a satellite of Saturn (NAIF 601–698).
    #[error("body {naif_id} is not a satellite of Saturn (NAIF ids 601–698); Janus is 610, Epimetheus 611")]
    NotASaturnSatellite {
        /// The id asked for.
        naif_id: i32,
    },
    /// A kernel is not a readable SPK (see [`DafError`]: transfer file, other DAF kind, byte
    /// order, truncation, summary addresses, digest).
    #[error(transparent)]
    Daf(#[from] DafError),
    /// The kernels lack a body needed for the query (or Saturn, 699, to refer it to).
    #[error("kernels {} hold no {}: they hold {}", list_paths(kernels), missing.join(", "), held.join("; "))]
    MissingBodies {
        /// The kernels loaded.
        kernels: Vec<PathBuf>,
        /// The bodies missing, labelled (e.g. `Janus (610)`, or `Saturn (699) to refer Janus (610) to`).
        missing: Vec<String>,
        /// What the kernels hold: each body with its centre and coverage windows in calendar dates.
        held: Vec<String>,
    },
    /// The kernels hold the bodies, but at no common epoch.
    #[error("kernels {} give {} relative to Saturn (699) at no common epoch: they hold {}", list_paths(kernels), bodies.join(", "), held.join("; "))]
    NoCommonCoverage {
        /// The kernels loaded.
        kernels: Vec<PathBuf>,
        /// The bodies asked for, labelled.
        bodies: Vec<String>,
        /// What the kernels hold (as in [`SpkError::MissingBodies`]).
        held: Vec<String>,
    },
    /// The grid reaches outside the kernels' coverage of a body.
    #[error("kernels {} cover {} relative to Saturn (699) from {covered_from} to {covered_to} at most, not the requested {requested_from} to {requested_to}", list_paths(kernels), body_label(*naif_id))]
    OutsideCoverage {
        /// The kernels loaded.
        kernels: Vec<PathBuf>,
        /// The body.
        naif_id: i32,
        /// Start of coverage.
        covered_from: String,
        /// End of coverage.
        covered_to: String,
        /// First requested epoch.
        requested_from: String,
        /// Last requested epoch.
        requested_to: String,
    },
    /// An invalid sampling parameter.
    #[error("sampling parameter `{parameter}` {reason}")]
    InvalidSampling {
        /// The parameter.
        parameter: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// A state query failed inside `anise`.
    #[error("kernels {kernels:?}: state of NAIF {naif_id} w.r.t. 699 at TDB day {time_tdb_days_from_j2000} failed: {message}")]
    Query {
        /// The kernels loaded.
        kernels: Vec<PathBuf>,
        /// The body.
        naif_id: i32,
        /// The epoch.
        time_tdb_days_from_j2000: f64,
        /// anise's message.
        message: String,
    },
}

/// Reads Janus (610) and Epimetheus (611) relative to Saturn (699) on `sampling`, in Saturn's
/// equatorial frame of J2000.
pub fn read_spk_janus_epimetheus(
    kernel_paths: &[PathBuf],
    sampling: &UniformSampling,
) -> Result<JanusEpimetheusTables, SpkError> {
    OpenedKernels::open(kernel_paths)?.janus_epimetheus(sampling)
}

/// Reads the Saturn-centred states of each body of `satellite_naif_ids` (each a satellite of
/// Saturn) on `sampling`, in Saturn's equatorial frame of J2000; one table per body, in order.
pub fn read_spk_saturn_satellites(
    kernel_paths: &[PathBuf],
    satellite_naif_ids: &[i32],
    sampling: &UniformSampling,
) -> Result<Vec<StateTable>, SpkError> {
    for &naif_id in satellite_naif_ids {
        check_saturn_satellite(naif_id)?;
    }
    sampling.validate()?;
    let opened = OpenedKernels::open(kernel_paths)?;
    opened.check_bodies(satellite_naif_ids)?;
    opened.check_coverage(satellite_naif_ids, sampling)?;
    satellite_naif_ids
        .iter()
        .map(|&naif_id| sample_relative_to_saturn(&opened.almanac, kernel_paths, naif_id, sampling))
        .collect()
}

/// `[a.bsp, b.bsp]`, for messages.
fn list_paths(paths: &[PathBuf]) -> String {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    format!("[{}]", names.join(", "))
}

/// SPK kernels checked by [`crate::ephemeris_io::daf`], put in the machine's byte order in
/// memory (no temporary file) and loaded into one `anise` almanac, with the segment summaries
/// of each.
pub struct OpenedKernels {
    /// The kernel files, in load order.
    pub paths: Vec<PathBuf>,
    /// Every segment of every kernel, in file order.
    pub segments: Vec<SegmentSummary>,
    almanac: Almanac,
}

/// The coverage of one body relative to one centre: merged windows, TDB seconds past J2000.
fn leg_windows(segments: &[SegmentSummary], target: i32, centre: i32) -> Vec<(f64, f64)> {
    let mut windows: Vec<(f64, f64)> = segments
        .iter()
        .filter(|s| s.target == target && s.centre == centre)
        .map(|s| (s.start_tdb_s, s.end_tdb_s))
        .collect();
    windows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (start, end) in windows {
        match merged.last_mut() {
            Some(last) if start <= last.1 => last.1 = last.1.max(end),
            _ => merged.push((start, end)),
        }
    }
    merged
}

/// The windows common to two sets of windows.
fn intersect_windows(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut common = Vec::new();
    for &(a0, a1) in a {
        for &(b0, b1) in b {
            let (start, end) = (a0.max(b0), a1.min(b1));
            if start <= end {
                common.push((start, end));
            }
        }
    }
    common
}

impl OpenedKernels {
    /// Checks and loads each kernel (any DAF refusal names its file).
    pub fn open(kernel_paths: &[PathBuf]) -> Result<Self, SpkError> {
        if kernel_paths.is_empty() {
            return Err(SpkError::NoKernel);
        }
        if let Some(path) = kernel_paths.iter().find(|p| !p.is_file()) {
            return Err(SpkError::MissingFile { path: path.clone() });
        }
        let mut almanac = Almanac::default();
        let mut segments = Vec::new();
        for path in kernel_paths {
            let kernel = open_spk(path)?;
            segments.extend(kernel.segments);
            let spk = SPK::parse(kernel.native_bytes).map_err(|e| SpkError::Load {
                path: path.clone(),
                message: e.to_string(),
            })?;
            almanac = almanac.with_spk_as(spk, Some(path.display().to_string()));
        }
        Ok(OpenedKernels {
            paths: kernel_paths.to_vec(),
            segments,
            almanac,
        })
    }

    /// The centre of `body` in the kernels (that of its first segment).
    fn centre_of(&self, body: i32) -> Option<i32> {
        self.segments.iter().find(|s| s.target == body).map(|s| s.centre)
    }

    /// `body`, its centre, the centre's centre … as far as the kernels go.
    fn chain(&self, body: i32) -> Vec<i32> {
        let mut chain = vec![body];
        while let Some(centre) = self.centre_of(*chain.last().expect("non-empty")) {
            if chain.contains(&centre) || chain.len() > 16 {
                break;
            }
            chain.push(centre);
        }
        chain
    }

    /// The legs (target, centre) joining `body` to Saturn (699), or `None` when the kernels do
    /// not join them.
    fn legs_to_saturn(&self, body: i32) -> Option<Vec<(i32, i32)>> {
        let (from_body, from_saturn) = (self.chain(body), self.chain(SATURN_NAIF_ID));
        let meeting = from_body.iter().position(|n| from_saturn.contains(n))?;
        let on_saturn_side = from_saturn.iter().position(|n| *n == from_body[meeting])?;
        let legs = |chain: &[i32], up_to: usize| -> Vec<(i32, i32)> {
            chain[..=up_to].windows(2).map(|w| (w[0], w[1])).collect()
        };
        let mut all = legs(&from_body, meeting);
        all.extend(legs(&from_saturn, on_saturn_side));
        Some(all)
    }

    /// Refuses kernels in which a body of `naif_ids` (or Saturn, to refer it to) is missing,
    /// naming what the kernels hold.
    pub fn check_bodies(&self, naif_ids: &[i32]) -> Result<(), SpkError> {
        let mut missing = Vec::new();
        for &body in naif_ids {
            if self.centre_of(body).is_none() {
                missing.push(body_label(body));
            } else if self.legs_to_saturn(body).is_none() {
                missing.push(format!(
                    "{} to refer {} to",
                    body_label(SATURN_NAIF_ID),
                    body_label(body)
                ));
            }
        }
        if missing.is_empty() {
            return Ok(());
        }
        missing.dedup();
        Err(SpkError::MissingBodies {
            kernels: self.paths.clone(),
            missing,
            held: self.holdings(),
        })
    }

    /// Each (body, centre) the kernels hold with its coverage windows in calendar dates.
    pub fn holdings(&self) -> Vec<String> {
        let mut pairs: Vec<(i32, i32)> = self.segments.iter().map(|s| (s.target, s.centre)).collect();
        pairs.sort_unstable();
        pairs.dedup();
        if pairs.is_empty() {
            return vec!["no segment".to_string()];
        }
        pairs
            .into_iter()
            .map(|(target, centre)| {
                let windows: Vec<String> = leg_windows(&self.segments, target, centre)
                    .iter()
                    .map(|&(a, b)| format!("{} to {}", calendar_tdb(a), calendar_tdb(b)))
                    .collect();
                format!(
                    "{} relative to {}: {}",
                    body_label(target),
                    body_label(centre),
                    windows.join(", ")
                )
            })
            .collect()
    }

    /// The longest window (TDB days from J2000) over which the kernels give every body of
    /// `naif_ids` relative to Saturn, every leg of the chain covered. Refuses kernels that lack a
    /// body ([`OpenedKernels::check_bodies`]) or whose windows have no epoch in common.
    pub fn common_window_days(&self, naif_ids: &[i32]) -> Result<(f64, f64), SpkError> {
        self.check_bodies(naif_ids)?;
        let mut common = vec![(f64::NEG_INFINITY, f64::INFINITY)];
        for &body in naif_ids {
            for (target, centre) in self.legs_to_saturn(body).unwrap_or_default() {
                common = intersect_windows(&common, &leg_windows(&self.segments, target, centre));
            }
        }
        common
            .into_iter()
            .filter(|w| w.0.is_finite() && w.1.is_finite())
            .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
            .map(|(a, b)| (a / SECONDS_PER_DAY, b / SECONDS_PER_DAY))
            .ok_or_else(|| SpkError::NoCommonCoverage {
                kernels: self.paths.clone(),
                bodies: naif_ids.iter().map(|&b| body_label(b)).collect(),
                held: self.holdings(),
            })
    }

    /// Checks that every leg joining each body of `naif_ids` to Saturn covers the whole grid,
    /// from the segments' own epochs (exact TDB seconds, as the SPK lookup compares them).
    fn check_coverage(&self, naif_ids: &[i32], sampling: &UniformSampling) -> Result<(), SpkError> {
        let (from_s, to_s) = (
            sampling.start_tdb_days_from_j2000 * SECONDS_PER_DAY,
            sampling.end_tdb_days_from_j2000() * SECONDS_PER_DAY,
        );
        for &naif_id in naif_ids {
            let mut windows = vec![(f64::NEG_INFINITY, f64::INFINITY)];
            for (target, centre) in self.legs_to_saturn(naif_id).unwrap_or_default() {
                windows = intersect_windows(&windows, &leg_windows(&self.segments, target, centre));
            }
            if windows.iter().any(|&(a, b)| a <= from_s && to_s <= b) {
                continue;
            }
            let (covered_from, covered_to) = windows
                .iter()
                .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
                .map(|&(a, b)| (calendar_tdb(a), calendar_tdb(b)))
                .unwrap_or_else(|| ("nothing".to_string(), "nothing".to_string()));
            return Err(SpkError::OutsideCoverage {
                kernels: self.paths.clone(),
                naif_id,
                covered_from,
                covered_to,
                requested_from: calendar_tdb(from_s),
                requested_to: calendar_tdb(to_s),
            });
        }
        Ok(())
    }

    /// Janus and Epimetheus relative to Saturn on `sampling`, in Saturn's equatorial frame.
    pub fn janus_epimetheus(&self, sampling: &UniformSampling) -> Result<JanusEpimetheusTables, SpkError> {
        let ids = [JANUS_NAIF_ID, EPIMETHEUS_NAIF_ID];
        sampling.validate()?;
        self.check_bodies(&ids)?;
        self.check_coverage(&ids, sampling)?;
        Ok(JanusEpimetheusTables {
            janus: sample_relative_to_saturn(&self.almanac, &self.paths, JANUS_NAIF_ID, sampling)?,
            epimetheus: sample_relative_to_saturn(&self.almanac, &self.paths, EPIMETHEUS_NAIF_ID, sampling)?,
        })
    }
}

/// Refuses ids that are not Saturn satellites (6xx with xx in 01–98).
pub fn check_saturn_satellite(naif_id: i32) -> Result<(), SpkError> {
    if (601..=698).contains(&naif_id) {
        Ok(())
    } else {
        Err(SpkError::NotASaturnSatellite { naif_id })
    }
}

/// The epoch at which `anise` evaluates an SPK for a time in TDB days from J2000.
///
/// SPK segments are indexed by SPICE's "ET", which is TDB in seconds past J2000, and `anise`
/// looks them up with `Epoch::to_et_seconds`. `hifitime` models ET and TDB with different series
/// (they part by 3e-8 s at J2000 and 1.6e-5 s at 1950, i.e. 25 cm along Janus' track), so the
/// epoch is built from ET seconds: the kernel is then read at exactly the TDB time asked for. The
/// query itself runs on an f64 of seconds (as in SPICE), resolving 2.4e-7 s at 1950 (4 mm).
fn epoch_of(time_tdb_days_from_j2000: f64) -> Epoch {
    Epoch::from_et_seconds(time_tdb_days_from_j2000 * SECONDS_PER_DAY)
}

/// Samples one body relative to Saturn's centre and rotates it into Saturn's equatorial frame.
fn sample_relative_to_saturn(
    almanac: &Almanac,
    kernel_paths: &[PathBuf],
    naif_id: i32,
    sampling: &UniformSampling,
) -> Result<StateTable, SpkError> {
    let target = Frame::from_ephem_j2000(naif_id);
    let observer = Frame::from_ephem_j2000(SATURN_NAIF_ID);
    let times = sampling.times_tdb_days_from_j2000();
    let mut positions_km = Vec::with_capacity(times.len());
    let mut velocities_km_s = Vec::with_capacity(times.len());
    for &t in &times {
        let state = almanac
            .translate(target, observer, epoch_of(t), None)
            .map_err(|e| SpkError::Query {
                kernels: kernel_paths.to_vec(),
                naif_id,
                time_tdb_days_from_j2000: t,
                message: e.to_string(),
            })?;
        let (r, v) = (state.radius_km, state.velocity_km_s);
        positions_km.push([r.x, r.y, r.z]);
        velocities_km_s.push([v.x, v.y, v.z]);
    }
    let table = StateTable {
        body: format!("NAIF {naif_id}"),
        centre: format!("Saturn ({SATURN_NAIF_ID})"),
        frame: FrameId::Icrf,
        times_tdb_days_from_j2000: times,
        positions_km,
        velocities_km_s,
    };
    Ok(table.rotated_to(FrameId::SaturnEquatorJ2000))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hourly_day() -> UniformSampling {
        UniformSampling {
            start_tdb_days_from_j2000: 0.0,
            step_days: 1.0 / 24.0,
            epochs: 25,
        }
    }

    #[test]
    fn missing_kernel_is_named() {
        let path = PathBuf::from("/nonexistent/dir/sat441.bsp");
        match read_spk_janus_epimetheus(std::slice::from_ref(&path), &hourly_day()) {
            Err(err @ SpkError::MissingFile { .. }) => {
                assert!(err.to_string().contains("/nonexistent/dir/sat441.bsp"));
            }
            other => panic!("expected MissingFile, got {other:?}"),
        }
    }

    #[test]
    fn only_saturn_satellites_are_accepted() {
        let kernels = [PathBuf::from("/nonexistent/sat441.bsp")];
        for bad in [699, 6, 10, 399, 599, 600, 699 + 1] {
            match read_spk_saturn_satellites(&kernels, &[610, bad], &hourly_day()) {
                Err(SpkError::NotASaturnSatellite { naif_id }) => assert_eq!(naif_id, bad),
                other => panic!("{bad}: expected NotASaturnSatellite, got {other:?}"),
            }
        }
        assert!(check_saturn_satellite(610).is_ok() && check_saturn_satellite(611).is_ok());
    }

    #[test]
    fn invalid_grids_and_empty_kernel_lists_are_refused() {
        let kernels = [PathBuf::from("/nonexistent/sat441.bsp")];
        let bad_step = UniformSampling {
            step_days: 0.0,
            ..hourly_day()
        };
        assert!(matches!(
            read_spk_saturn_satellites(&kernels, &[610], &bad_step),
            Err(SpkError::InvalidSampling {
                parameter: "step_days",
                ..
            })
        ));
        let no_epoch = UniformSampling {
            epochs: 0,
            ..hourly_day()
        };
        assert!(matches!(
            read_spk_saturn_satellites(&kernels, &[610], &no_epoch),
            Err(SpkError::InvalidSampling {
                parameter: "epochs",
                ..
            })
        ));
        assert!(matches!(
            read_spk_janus_epimetheus(&[], &hourly_day()),
            Err(SpkError::NoKernel)
        ));
    }

    #[test]
    fn a_file_that_is_not_a_kernel_fails_to_load_with_its_path() {
        let dir = std::env::temp_dir().join(format!("spk-not-a-kernel-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("not-a-kernel.bsp");
        std::fs::write(&path, b"this is not a DAF file").unwrap();
        let result = read_spk_janus_epimetheus(std::slice::from_ref(&path), &hourly_day());
        std::fs::remove_dir_all(&dir).ok();
        match result {
            Err(SpkError::Daf(DafError::NotDaf { file, found })) => {
                assert_eq!((file, found.as_str()), (path, "this is "));
            }
            other => panic!("expected NotDaf, got {other:?}"),
        }
    }

    /// A minimal SPK file (DAF, little-endian) of type-8 segments (Lagrange, equal steps), written
    /// from the DAF and SPK layouts of NAIF's "DAF Required Reading" and "SPK Required Reading".
    mod synthetic_kernel {
        /// One segment: `target` relative to `centre`, J2000 frame, states every `step_s` seconds
        /// of TDB from `first_epoch_tdb_s`.
        pub struct Segment {
            pub target: i32,
            pub centre: i32,
            pub first_epoch_tdb_s: f64,
            pub step_s: f64,
            pub states: Vec<[f64; 6]>,
        }

        const RECORD_BYTES: usize = 1024;
        const J2000_FRAME_ID: i32 = 1;
        const LAGRANGE_EQUAL_STEP_TYPE: i32 = 8;
        const LAGRANGE_DEGREE: f64 = 7.0;

        fn padded_record(mut bytes: Vec<u8>, fill: u8) -> Vec<u8> {
            bytes.resize(RECORD_BYTES, fill);
            bytes
        }

        /// The bytes of a DAF/SPK file holding `segments` (at most 25, one summary record).
        pub fn spk_bytes(segments: &[Segment]) -> Vec<u8> {
            // Records: 1 file record, 2 summaries, 3 names, 4… data. Addresses count 8-byte words
            // from 1 at the start of the file.
            let mut data: Vec<f64> = Vec::new();
            let mut summaries = Vec::new();
            let first_data_address = 3 * RECORD_BYTES / 8 + 1;
            for segment in segments {
                let start = first_data_address + data.len();
                for state in &segment.states {
                    data.extend_from_slice(state);
                }
                data.extend_from_slice(&[
                    segment.first_epoch_tdb_s,
                    segment.step_s,
                    LAGRANGE_DEGREE,
                    segment.states.len() as f64,
                ]);
                let end = first_data_address + data.len() - 1;
                let last_epoch =
                    segment.first_epoch_tdb_s + (segment.states.len() - 1) as f64 * segment.step_s;
                let mut summary = Vec::new();
                summary.extend_from_slice(&segment.first_epoch_tdb_s.to_le_bytes());
                summary.extend_from_slice(&last_epoch.to_le_bytes());
                for integer in [
                    segment.target,
                    segment.centre,
                    J2000_FRAME_ID,
                    LAGRANGE_EQUAL_STEP_TYPE,
                    start as i32,
                    end as i32,
                ] {
                    summary.extend_from_slice(&integer.to_le_bytes());
                }
                summaries.push(summary);
            }
            let free_address = first_data_address + data.len();

            let mut file_record = Vec::new();
            file_record.extend_from_slice(b"DAF/SPK ");
            file_record.extend_from_slice(&2u32.to_le_bytes()); // ND: two doubles per summary
            file_record.extend_from_slice(&6u32.to_le_bytes()); // NI: six integers per summary
            file_record.extend_from_slice(format!("{:<60}", "synthetic test kernel").as_bytes());
            file_record.extend_from_slice(&2u32.to_le_bytes()); // first summary record
            file_record.extend_from_slice(&2u32.to_le_bytes()); // last summary record
            file_record.extend_from_slice(&(free_address as u32).to_le_bytes());
            file_record.extend_from_slice(b"LTL-IEEE");
            file_record.resize(file_record.len() + 603, 0);
            file_record.extend_from_slice(b"FTPSTR:\r:\n:\r\n:\r\x00:\x81:\x10\xce:ENDFTP");
            let file_record = padded_record(file_record, 0);

            let mut summary_record = Vec::new();
            for control in [0.0_f64, 0.0, segments.len() as f64] {
                summary_record.extend_from_slice(&control.to_le_bytes());
            }
            for summary in &summaries {
                summary_record.extend_from_slice(summary);
            }
            let summary_record = padded_record(summary_record, 0);

            let mut name_record = Vec::new();
            for segment in segments {
                let name = format!("{} WRT {}", segment.target, segment.centre);
                name_record.extend_from_slice(format!("{name:<40}").as_bytes());
            }
            let name_record = padded_record(name_record, b' ');

            let mut bytes = [file_record, summary_record, name_record].concat();
            for value in data {
                bytes.extend_from_slice(&value.to_le_bytes());
            }
            let padded_len = bytes.len().div_ceil(RECORD_BYTES) * RECORD_BYTES;
            bytes.resize(padded_len, 0);
            bytes
        }
    }

    use synthetic_kernel::{spk_bytes, Segment};

    /// Circular motion of radius `radius_km` and angular rate `rate_rad_s` in a plane tilted by
    /// `tilt_rad` about x, as a 6-vector (km, km/s) at TDB second `t_s`.
    fn circular_state(radius_km: f64, rate_rad_s: f64, tilt_rad: f64, phase_rad: f64, t_s: f64) -> [f64; 6] {
        let (s, c) = (rate_rad_s * t_s + phase_rad).sin_cos();
        let (st, ct) = tilt_rad.sin_cos();
        let (x, y) = (radius_km * c, radius_km * s);
        let (vx, vy) = (-radius_km * rate_rad_s * s, radius_km * rate_rad_s * c);
        [x, y * ct, y * st, vx, vy * ct, vy * st]
    }

    const STEP_S: f64 = 600.0;
    const FIRST_EPOCH_S: f64 = -2.0 * 86_400.0;
    const KERNEL_EPOCHS: usize = 6 * 24 * 4 + 1; // four days every 10 minutes

    fn janus_wrt_barycentre(t: f64) -> [f64; 6] {
        circular_state(151_460.0, 1.0476e-4, 0.4, 0.3, t)
    }
    fn epimetheus_wrt_barycentre(t: f64) -> [f64; 6] {
        circular_state(151_410.0, 1.0481e-4, 0.41, 2.9, t)
    }
    /// Saturn's centre around the system barycentre: a Titan-like reflex of ~290 km, 16 days.
    fn saturn_wrt_barycentre(t: f64) -> [f64; 6] {
        circular_state(
            290.0,
            2.0 * std::f64::consts::PI / (15.95 * 86_400.0),
            0.45,
            1.0,
            t,
        )
    }

    fn segment(target: i32, state: fn(f64) -> [f64; 6]) -> Segment {
        Segment {
            target,
            centre: 6,
            first_epoch_tdb_s: FIRST_EPOCH_S,
            step_s: STEP_S,
            states: (0..KERNEL_EPOCHS)
                .map(|i| state(FIRST_EPOCH_S + i as f64 * STEP_S))
                .collect(),
        }
    }

    fn write_kernel(name: &str, segments: &[Segment]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("janus-spk-tests-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, spk_bytes(segments)).unwrap();
        path
    }

    #[test]
    fn synthetic_kernel_gives_saturn_centred_states_in_saturn_frame() {
        let path = write_kernel(
            "full.bsp",
            &[
                segment(610, janus_wrt_barycentre),
                segment(611, epimetheus_wrt_barycentre),
                segment(699, saturn_wrt_barycentre),
            ],
        );
        // Hourly grid inside the kernel, on and between its 10-minute nodes.
        let sampling = UniformSampling {
            start_tdb_days_from_j2000: -1.0 + 1.0 / 1440.0,
            step_days: 1.0 / 24.0,
            epochs: 48,
        };
        let started = std::time::Instant::now();
        let pair = read_spk_janus_epimetheus(std::slice::from_ref(&path), &sampling).unwrap();
        let elapsed = started.elapsed();
        let to_saturn_frame = crate::frames::rotation_between(FrameId::Icrf, FrameId::SaturnEquatorJ2000);
        let mut worst_km = 0.0_f64;
        let mut worst_km_s = 0.0_f64;
        for (table, body) in [
            (&pair.janus, janus_wrt_barycentre as fn(f64) -> [f64; 6]),
            (&pair.epimetheus, epimetheus_wrt_barycentre),
        ] {
            assert_eq!(table.frame, FrameId::SaturnEquatorJ2000);
            for (i, &t) in table.times_tdb_days_from_j2000.iter().enumerate() {
                let t_s = t * 86_400.0;
                let (b, s) = (body(t_s), saturn_wrt_barycentre(t_s));
                let relative_r = [b[0] - s[0], b[1] - s[1], b[2] - s[2]];
                let relative_v = [b[3] - s[3], b[4] - s[4], b[5] - s[5]];
                let expected_r = crate::frames::rotate_vector(&to_saturn_frame, relative_r);
                let expected_v = crate::frames::rotate_vector(&to_saturn_frame, relative_v);
                for k in 0..3 {
                    worst_km = worst_km.max((table.positions_km[i][k] - expected_r[k]).abs());
                    worst_km_s = worst_km_s.max((table.velocities_km_s[i][k] - expected_v[k]).abs());
                }
            }
        }
        eprintln!(
            "synthetic SPK: 2 x {} states in {:.2} ms; max error {worst_km:.3e} km, {worst_km_s:.3e} km/s",
            sampling.epochs,
            elapsed.as_secs_f64() * 1e3
        );
        // Degree-7 Lagrange on 10-minute nodes of a 16.7-h circle: truncation error about
        // r (ωh)^8 / 8! times the node product (≲ 40 mid-window), i.e. a few 1e-8 km.
        assert!(worst_km < 1e-6, "position error {worst_km} km");
        assert!(worst_km_s < 1e-9, "velocity error {worst_km_s} km/s");
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn kernel_without_a_body_or_coverage_is_refused_before_sampling() {
        let no_epimetheus = write_kernel(
            "no-611.bsp",
            &[
                segment(610, janus_wrt_barycentre),
                segment(699, saturn_wrt_barycentre),
            ],
        );
        let inside = UniformSampling {
            start_tdb_days_from_j2000: 0.0,
            step_days: 1.0 / 24.0,
            epochs: 24,
        };
        let refusal = read_spk_janus_epimetheus(std::slice::from_ref(&no_epimetheus), &inside).unwrap_err();
        assert!(
            matches!(refusal, SpkError::MissingBodies { ref missing, .. } if missing == &["Epimetheus (611)"])
        );
        let window = "1999-12-30 12:00 TDB to 2000-01-03 12:00 TDB";
        assert_eq!(
            refusal.to_string(),
            format!(
                "kernels [{}] hold no Epimetheus (611): they hold Janus (610) relative to Saturn barycentre (6): {window}; Saturn (699) relative to Saturn barycentre (6): {window}",
                no_epimetheus.display()
            )
        );
        let no_saturn = write_kernel(
            "no-699.bsp",
            &[
                segment(610, janus_wrt_barycentre),
                segment(611, epimetheus_wrt_barycentre),
            ],
        );
        match read_spk_janus_epimetheus(std::slice::from_ref(&no_saturn), &inside) {
            Err(SpkError::MissingBodies { missing, held, .. }) => {
                assert_eq!(
                    missing,
                    [
                        "Saturn (699) to refer Janus (610) to",
                        "Saturn (699) to refer Epimetheus (611) to"
                    ]
                );
                assert_eq!(held.len(), 2);
            }
            other => panic!("expected MissingBodies, got {other:?}"),
        }
        let full = write_kernel(
            "coverage.bsp",
            &[
                segment(610, janus_wrt_barycentre),
                segment(611, epimetheus_wrt_barycentre),
                segment(699, saturn_wrt_barycentre),
            ],
        );
        // The kernel covers days −2 … +2; a grid to day 3 runs past it.
        let too_long = UniformSampling {
            epochs: 24 * 3 + 1,
            ..inside
        };
        assert!(matches!(
            read_spk_janus_epimetheus(std::slice::from_ref(&full), &too_long),
            Err(SpkError::OutsideCoverage { naif_id: 610, .. })
        ));
        for p in [no_epimetheus, no_saturn, full] {
            std::fs::remove_file(p).ok();
        }
    }

    #[test]
    fn grid_epochs_reach_anise_as_exact_et_seconds() {
        // anise evaluates kernels at `to_et_seconds()`; it must give back t · 86400 exactly.
        for t in [-18_262.5, -1.0 + 1.0 / 1440.0, 0.0, 0.5, 1.0, 18_262.5] {
            assert_eq!(epoch_of(t).to_et_seconds(), t * SECONDS_PER_DAY, "t = {t} d");
        }
        let grid = hourly_day();
        assert!((grid.end_tdb_days_from_j2000() - 1.0).abs() < 1e-15);
        // The paper's grid ends exactly at 2050.0 = J2000 + 18262.5 d.
        let paper = UniformSampling::hourly_1950_to_2050();
        assert_eq!(paper.epochs, 876_601);
        assert!((paper.end_tdb_days_from_j2000() - 18_262.5).abs() < 1e-9);
    }
}
