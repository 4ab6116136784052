//! The pipeline's ephemeris source: which orbits of Janus and Epimetheus the whole paper runs on
//! ([`EphemerisChoice`]: the built-in N-body integration, HORIZONS tables or an SPK kernel), the
//! loaders of each, the identity the stage caches key an ephemeris by, and the spans the stages
//! need. It computes no physics: the integration is `crate::ephemeris`, the readers
//! `crate::ephemeris_io`.
//!
//! It lives in `pipeline/` and not in `ephemeris/source.rs` because it depends on layers above
//! the ephemeris: the disk cache (the built-in ephemeris is a cache entry) and the sections whose
//! spans it checks ([`ephemeris_span_requirements`] reads `paper::rotation`'s run settings);
//! under `ephemeris/` those imports would point up the layer map.
//!
//! * [`hourly_ephemeris`]: the ephemeris of a choice, states every hour over 1950–2050
//!   (section "Using the ephemerides in the numerical computations"); the built-in one is kept
//!   in the disk cache as a binary entry ([`cached_builtin_ephemeris`]);
//! * [`ephemeris_cache_identity`]: the SHA-256 of the bytes of the input files (HORIZONS
//!   tables, SPK kernel), so that an edited table is never served from a stale entry and a
//!   deleted one is an error naming it;
//! * [`ephemeris_span_requirements`]: the span each stage needs, checked against every external
//!   ephemeris before use ([`crate::ephemeris_io::check_span`]).

use crate::cache::{Cache, CacheError, CacheOutcome, CachedComputeError};
use crate::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements, BuiltinError};
use crate::ephemeris::{EphemerisConfig, EphemerisError, SampledEphemeris};
use crate::ephemeris_io::horizons::{HorizonsError, PAIR_TIME_TOLERANCE_DAYS};
use crate::ephemeris_io::{check_span, file_sha256, ConversionError, SpanError, SpanRequirement};
use crate::paper::rotation::{RotationSetup, SPANS_BETWEEN_SWAPS_YEARS};
use crate::params::Parameters;
use crate::units::DAYS_PER_JULIAN_YEAR;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Where the orbits of Janus and Epimetheus come from (`--ephemeris`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EphemerisChoice {
    /// The crate's own N-body integration (the default).
    Builtin,
    /// A JPL HORIZONS vector table (text file).
    Horizons(PathBuf),
    /// A JPL SPK kernel (binary `.bsp`).
    Spk(PathBuf),
}

/// A `--ephemeris` argument that is not `builtin`, `horizons:PATH` or `spk:PATH`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid ephemeris `{given}`: expected builtin, horizons:PATH or spk:PATH")]
pub struct EphemerisChoiceError {
    pub given: String,
}

impl FromStr for EphemerisChoice {
    type Err = EphemerisChoiceError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let error = || EphemerisChoiceError {
            given: text.to_string(),
        };
        if text == "builtin" {
            return Ok(EphemerisChoice::Builtin);
        }
        let (kind, path) = text.split_once(':').ok_or_else(error)?;
        if path.is_empty() {
            return Err(error());
        }
        match kind {
            "horizons" => Ok(EphemerisChoice::Horizons(PathBuf::from(path))),
            "spk" => Ok(EphemerisChoice::Spk(PathBuf::from(path))),
            _ => Err(error()),
        }
    }
}

impl fmt::Display for EphemerisChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EphemerisChoice::Builtin => f.write_str("builtin"),
            EphemerisChoice::Horizons(p) => write!(f, "horizons:{}", p.display()),
            EphemerisChoice::Spk(p) => write!(f, "spk:{}", p.display()),
        }
    }
}

/// Errors of the ephemeris source; each names the file or the `--ephemeris` argument.
#[derive(Debug, thiserror::Error)]
pub enum EphemerisSourceError {
    /// A HORIZONS table could not be read or parsed.
    #[error(transparent)]
    Horizons(#[from] HorizonsError),
    /// An SPK kernel could not be read to compute its digest.
    #[error("--ephemeris spk:{}: cannot read the kernel", path.display())]
    SpkUnreadable {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// This build has no SPK reader.
    #[error(
        "--ephemeris spk:{}: this build cannot read SPK kernels; rebuild with the cargo feature `spk` (cargo run --release --features spk --bin report -- --ephemeris spk:PATH)",
        path.display()
    )]
    SpkFeatureMissing { path: PathBuf },
    /// The SPK reader failed (boxed: the reader's error is large).
    #[cfg(feature = "spk")]
    #[error(transparent)]
    Spk(Box<crate::ephemeris_io::spk::SpkError>),
    /// The read tables could not be turned into a sampled ephemeris.
    #[error("{origin}: the tables do not form one ephemeris")]
    Conversion {
        origin: String,
        #[source]
        source: ConversionError,
    },
    /// An external ephemeris is too short for a stage.
    #[error(transparent)]
    Span(#[from] SpanError),
    /// The built-in N-body integration (or its committed fit file).
    #[error("built-in ephemeris")]
    Builtin(#[from] BuiltinError),
    /// A cached built-in ephemeris did not decode.
    #[error("cached built-in ephemeris")]
    Decode(#[from] EphemerisError),
    /// The parameters could not be serialised into the ephemeris' identity.
    #[error("parameters of the ephemeris identity")]
    Identity(#[from] serde_json::Error),
    /// The on-disk cache.
    #[error(transparent)]
    Cache(#[from] CacheError),
}

/// Sampling step of the ephemeris handed to the sections: 1 hour, as the paper's spline input
/// (section "Using the ephemerides in the numerical computations").
pub const EPHEMERIS_STEP_DAYS: f64 = 1.0 / 24.0;

/// The two files of a HORIZONS ephemeris directory: `janus.txt` and `epimetheus.txt`.
pub fn horizons_files(dir: &Path) -> [PathBuf; 2] {
    [dir.join("janus.txt"), dir.join("epimetheus.txt")]
}

/// What the stage caches key an ephemeris by: `builtin` for the built-in one (its own entry is
/// keyed by the parameters and the code), else the source followed by the SHA-256 of each input
/// file's bytes ([`crate::ephemeris_io::file_sha256`]). A file that cannot be read is an error
/// naming it (for HORIZONS, [`HorizonsError::Io`]).
pub fn ephemeris_cache_identity(choice: &EphemerisChoice) -> Result<String, EphemerisSourceError> {
    let digest = |file: &Path| -> Result<String, EphemerisSourceError> {
        let hex = file_sha256(file).map_err(|source| HorizonsError::Io {
            file: file.to_path_buf(),
            source,
        })?;
        Ok(format!("{} sha256 {hex}", file.display()))
    };
    Ok(match choice {
        EphemerisChoice::Builtin => "builtin".to_string(),
        EphemerisChoice::Horizons(dir) => {
            let [j, e] = horizons_files(dir);
            format!("{choice}|{}|{}", digest(&j)?, digest(&e)?)
        }
        EphemerisChoice::Spk(path) => {
            let hex = file_sha256(path).map_err(|source| EphemerisSourceError::SpkUnreadable {
                path: path.clone(),
                source,
            })?;
            format!("{choice}|{} sha256 {hex}", path.display())
        }
    })
}

/// The spans of the ephemeris the stages need (days from J2000):
/// * `orbital-motion` (section 2), and so every stage that reads its summary: the whole
///   1950–2050 of the paper's element analysis (the span of [`EphemerisConfig::default`]), which
///   resolves the slow proper frequencies;
/// * `rotation` (section 3): the spans between swaps whose librations it analyses
///   ([`SPANS_BETWEEN_SWAPS_YEARS`]) and, from the ephemeris' start, the longest of its runs
///   (damped pass, free runs of [`RotationSetup::default`]).
pub fn ephemeris_span_requirements() -> Vec<SpanRequirement> {
    let paper = EphemerisConfig::default();
    let setup = RotationSetup::default();
    let to_days = |year: f64| (year - 2000.0) * DAYS_PER_JULIAN_YEAR;
    let first = SPANS_BETWEEN_SWAPS_YEARS
        .iter()
        .map(|s| s.0)
        .fold(f64::INFINITY, f64::min);
    let last = SPANS_BETWEEN_SWAPS_YEARS
        .iter()
        .map(|s| s.1)
        .fold(f64::NEG_INFINITY, f64::max);
    vec![
        SpanRequirement {
            stage: "orbital-motion",
            purpose: "section 2 analyses the elements over the paper's 100 years".to_string(),
            start_days: paper.start_days,
            end_days: paper.end_days,
            min_length_days: paper.end_days - paper.start_days,
        },
        SpanRequirement {
            stage: "rotation",
            purpose: format!(
                "the librations between swaps, and runs of {} d (damped) and {} d (free) from the start",
                setup.damping_span_days, setup.free_run_days
            ),
            start_days: to_days(first),
            end_days: to_days(last),
            min_length_days: setup.damping_span_days.max(setup.free_run_days),
        },
    ]
}

/// Checks an external ephemeris against [`ephemeris_span_requirements`]; `origin` names it.
pub fn check_ephemeris_span(origin: &str, eph: &SampledEphemeris) -> Result<(), SpanError> {
    let n = eph.len();
    let covered = if n == 0 {
        (f64::NAN, f64::NAN)
    } else {
        (eph.time_days(0), eph.time_days(n - 1))
    };
    check_span(
        origin,
        covered,
        &ephemeris_span_requirements(),
        PAIR_TIME_TOLERANCE_DAYS,
    )
}

/// Reads `janus.txt` and `epimetheus.txt` (HORIZONS vector tables) from a directory, rotated
/// to Saturn's equator of J2000.
pub fn horizons_ephemeris(dir: &Path) -> Result<SampledEphemeris, EphemerisSourceError> {
    let [j, e] = horizons_files(dir);
    let tables = crate::ephemeris_io::horizons::read_janus_epimetheus(&j, &e)?;
    let to_saturn = crate::ephemeris_io::JanusEpimetheusTables {
        janus: tables
            .janus
            .rotated_to(crate::frames::FrameId::SaturnEquatorJ2000),
        epimetheus: tables
            .epimetheus
            .rotated_to(crate::frames::FrameId::SaturnEquatorJ2000),
    };
    crate::ephemeris_io::to_sampled_ephemeris(&to_saturn).map_err(|source| EphemerisSourceError::Conversion {
        origin: format!("horizons:{}", dir.display()),
        source,
    })
}

/// The built-in ephemeris of `config` through the disk cache: a binary entry (raw f64, see
/// [`Cache::store_f64s`]) under a key hashing the source (`builtin`), the parameters, the
/// committed fit file, the code revision of the integration and the sampling. A corrupt entry
/// is detected by its checksum and recomputed. Returns how the value was obtained.
pub fn cached_builtin_ephemeris(
    cache: &Cache,
    params: &Parameters,
    config: &EphemerisConfig,
) -> Result<(SampledEphemeris, CacheOutcome), EphemerisSourceError> {
    let sampling = (
        config.start_days,
        config.end_days,
        config.output_step_days,
        config.steps_per_output,
    );
    let key = Cache::key("builtin-ephemeris", &("builtin", sampling), params)?;
    let (flat, outcome) = cache
        .get_or_compute_f64s(&key, || -> Result<Vec<f64>, BuiltinError> {
            let init = committed_initial_elements()?;
            Ok(builtin_ephemeris(params, &init, config)?.0.to_flat_f64())
        })
        .map_err(|e| match e {
            CachedComputeError::Cache(e) => EphemerisSourceError::Cache(e),
            CachedComputeError::Compute(e) => EphemerisSourceError::Builtin(e),
        })?;
    Ok((SampledEphemeris::from_flat_f64(&flat)?, outcome))
}

/// Reads an SPK kernel (cargo feature `spk`) on the paper's hourly 1950–2050 grid, in Saturn's
/// equatorial frame of J2000. Before any state is computed the kernel is checked
/// ([`crate::ephemeris_io::daf`]: a big-endian kernel is converted in memory), its bodies
/// (610, 611 and Saturn, else a refusal naming what it holds) and the window they share against
/// the stages' spans ([`ephemeris_span_requirements`], the refusal of a short HORIZONS table).
#[cfg(feature = "spk")]
pub fn spk_ephemeris(path: &Path) -> Result<SampledEphemeris, EphemerisSourceError> {
    use crate::ephemeris_io::spk::{OpenedKernels, UniformSampling};
    use crate::ephemeris_io::{EPIMETHEUS_NAIF_ID, JANUS_NAIF_ID};
    let origin = format!("spk:{}", path.display());
    let spk = |e| EphemerisSourceError::Spk(Box::new(e));
    let kernels = OpenedKernels::open(&[path.to_path_buf()]).map_err(spk)?;
    let window = kernels
        .common_window_days(&[JANUS_NAIF_ID, EPIMETHEUS_NAIF_ID])
        .map_err(spk)?;
    check_span(
        &origin,
        window,
        &ephemeris_span_requirements(),
        PAIR_TIME_TOLERANCE_DAYS,
    )?;
    let tables = kernels
        .janus_epimetheus(&UniformSampling::hourly_1950_to_2050())
        .map_err(spk)?;
    crate::ephemeris_io::to_sampled_ephemeris(&tables)
        .map_err(|source| EphemerisSourceError::Conversion { origin, source })
}

/// Without the cargo feature `spk` an SPK kernel cannot be read: an error saying how to enable it.
#[cfg(not(feature = "spk"))]
pub fn spk_ephemeris(path: &Path) -> Result<SampledEphemeris, EphemerisSourceError> {
    Err(EphemerisSourceError::SpkFeatureMissing {
        path: path.to_path_buf(),
    })
}

/// The hourly ephemeris of `choice` over its whole span (the built-in one: 1950–2050, read from
/// the disk cache when a valid entry exists; an external one must cover
/// [`ephemeris_span_requirements`]).
pub fn hourly_ephemeris(
    choice: &EphemerisChoice,
    cache: &Cache,
    params: &Parameters,
) -> Result<SampledEphemeris, EphemerisSourceError> {
    let eph = match choice {
        EphemerisChoice::Builtin => {
            let config = EphemerisConfig {
                output_step_days: EPHEMERIS_STEP_DAYS,
                ..Default::default()
            };
            return Ok(cached_builtin_ephemeris(cache, params, &config)?.0);
        }
        EphemerisChoice::Horizons(dir) => horizons_ephemeris(dir)?,
        EphemerisChoice::Spk(path) => spk_ephemeris(path)?,
    };
    check_ephemeris_span(&choice.to_string(), &eph)?;
    Ok(eph)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ephemeris_choice_parses_and_prints_back() {
        for text in ["builtin", "horizons:data/j.txt", "spk:/tmp/sat.bsp"] {
            assert_eq!(text.parse::<EphemerisChoice>().unwrap().to_string(), text);
        }
        assert_eq!(
            "spk:x".parse::<EphemerisChoice>().unwrap(),
            EphemerisChoice::Spk("x".into())
        );
        for bad in ["", "horizons:", "jpl:x", "built-in"] {
            assert!(bad.parse::<EphemerisChoice>().is_err(), "{bad}");
        }
    }
}
