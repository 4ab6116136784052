//! The report's stages: glue between the report's [`Context`] (parameters, cache, choice of
//! ephemeris, progress) and the section computations of `crate::paper`, which stay pure
//! functions of their inputs. One file per stage; this module holds what several stages share:
//!
//! * [`hourly_ephemeris`]: the ephemeris the whole paper runs on (built-in N-body integration,
//!   HORIZONS tables or an SPK kernel), states every hour over 1950–2050, computed once per
//!   process; the built-in one is also kept in the disk cache as a binary entry
//!   ([`cached_builtin_ephemeris`]), for later report runs and the notebooks;
//! * [`ephemeris_cache_identity`]: what the stage caches key an ephemeris by: the SHA-256 of
//!   the bytes of its input files (HORIZONS tables, SPK kernel), so that an edited table is
//!   never served from a stale entry and a deleted one is an error naming it;
//! * [`ephemeris_span_requirements`]: the span each stage needs, checked against every
//!   external ephemeris before use ([`crate::ephemeris_io::check_span`]);
//! * [`orbital_summary`]: the regenerated orbital quantities of section 2 (proper modes,
//!   e and I at J2000, mean semi-major axes) that the later sections use as inputs, read from
//!   the cache of the orbital-motion stage (or computed by it).

pub mod appendix;
pub mod discussion;
pub mod orbital_motion;
pub mod rotation;
pub mod uncertainty_mc;
pub mod validations;

use super::{Context, EphemerisChoice, SectionError};
use crate::cache::{Cache, CacheOutcome};
use crate::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use crate::ephemeris::{EphemerisConfig, SampledEphemeris};
use crate::ephemeris_io::horizons::{HorizonsError, PAIR_TIME_TOLERANCE_DAYS};
use crate::ephemeris_io::{check_span, file_sha256, SpanError, SpanRequirement};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::paper::rotation::{RotationSetup, SPANS_BETWEEN_SWAPS_YEARS};
use crate::params::Parameters;
use crate::units::DAYS_PER_JULIAN_YEAR;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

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
pub fn ephemeris_cache_identity(choice: &EphemerisChoice) -> Result<String, SectionError> {
    let digest = |file: &Path| -> Result<String, SectionError> {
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
            let hex = file_sha256(path).map_err(|e| -> SectionError {
                format!("--ephemeris spk:{}: cannot read the kernel: {e}", path.display()).into()
            })?;
            format!("{choice}|{} sha256 {hex}", path.display())
        }
    })
}

/// [`ephemeris_cache_identity`] of the context's ephemeris.
pub fn context_ephemeris_identity(ctx: &Context) -> Result<String, SectionError> {
    ephemeris_cache_identity(&ctx.ephemeris)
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
pub fn horizons_ephemeris(dir: &std::path::Path) -> Result<SampledEphemeris, SectionError> {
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
    Ok(crate::ephemeris_io::to_sampled_ephemeris(&to_saturn)?)
}

/// Identity of an ephemeris: its source (with the digests of its files) and the parameters it
/// was integrated with.
fn ephemeris_identity(ctx: &Context) -> Result<String, SectionError> {
    Ok(format!(
        "{}|{}",
        context_ephemeris_identity(ctx)?,
        serde_json::to_string(&ctx.params)?
    ))
}

static EPHEMERIS_MEMO: Mutex<Option<(String, Arc<SampledEphemeris>)>> = Mutex::new(None);

/// The built-in ephemeris of `config` through the disk cache: a binary entry (raw f64, see
/// [`Cache::store_f64s`]) under a key hashing the source (`builtin`), the parameters, the
/// committed fit file, the code revision of the integration and the sampling. A corrupt entry
/// is detected by its checksum and recomputed. Returns how the value was obtained.
pub fn cached_builtin_ephemeris(
    cache: &Cache,
    params: &Parameters,
    config: &EphemerisConfig,
) -> Result<(SampledEphemeris, CacheOutcome), SectionError> {
    let sampling = (
        config.start_days,
        config.end_days,
        config.output_step_days,
        config.steps_per_output,
    );
    let key = Cache::key("builtin-ephemeris", &("builtin", sampling), params)?;
    let (flat, outcome) = cache
        .get_or_compute_f64s(&key, || -> Result<Vec<f64>, SectionError> {
            let init = committed_initial_elements()?;
            Ok(builtin_ephemeris(params, &init, config)?.0.to_flat_f64())
        })
        .map_err(|e| -> SectionError { e.to_string().into() })?;
    Ok((SampledEphemeris::from_flat_f64(&flat)?, outcome))
}

/// Reads an SPK kernel (cargo feature `spk`) on the paper's hourly 1950–2050 grid, in Saturn's
/// equatorial frame of J2000.
#[cfg(feature = "spk")]
pub fn spk_ephemeris(path: &std::path::Path) -> Result<SampledEphemeris, SectionError> {
    use crate::ephemeris_io::spk::{read_spk_janus_epimetheus, UniformSampling};
    let tables = read_spk_janus_epimetheus(&[path.to_path_buf()], &UniformSampling::hourly_1950_to_2050())?;
    Ok(crate::ephemeris_io::to_sampled_ephemeris(&tables)?)
}

/// Without the cargo feature `spk` an SPK kernel cannot be read: an error saying how to enable it.
#[cfg(not(feature = "spk"))]
pub fn spk_ephemeris(path: &std::path::Path) -> Result<SampledEphemeris, SectionError> {
    Err(format!(
        "--ephemeris spk:{}: this build cannot read SPK kernels; rebuild with the cargo feature `spk` (cargo run --release --features spk --bin report -- --ephemeris spk:PATH)",
        path.display()
    )
    .into())
}

/// The hourly ephemeris of the context's source over its whole span (the built-in one:
/// 1950–2050; an external one must cover [`ephemeris_span_requirements`]). Computed once per process and shared by the stages; the built-in one is read
/// from the disk cache when a valid entry exists (a binary read of ≈ 84 MB, well under the
/// integration time).
pub fn hourly_ephemeris(ctx: &Context) -> Result<Arc<SampledEphemeris>, SectionError> {
    let identity = ephemeris_identity(ctx)?;
    let mut memo = EPHEMERIS_MEMO
        .lock()
        .map_err(|_| "ephemeris memo poisoned by a panic in another stage")?;
    if let Some((id, eph)) = memo.as_ref() {
        if *id == identity {
            return Ok(Arc::clone(eph));
        }
    }
    let eph = match &ctx.ephemeris {
        EphemerisChoice::Builtin => {
            let config = EphemerisConfig {
                output_step_days: EPHEMERIS_STEP_DAYS,
                ..Default::default()
            };
            cached_builtin_ephemeris(&ctx.cache, &ctx.params, &config)?.0
        }
        EphemerisChoice::Horizons(dir) => horizons_ephemeris(dir)?,
        EphemerisChoice::Spk(path) => spk_ephemeris(path)?,
    };
    if ctx.ephemeris != EphemerisChoice::Builtin {
        check_ephemeris_span(&ctx.ephemeris.to_string(), &eph)?;
    }
    let eph = Arc::new(eph);
    *memo = Some((identity, Arc::clone(&eph)));
    Ok(eph)
}

/// The section-2 quantities later sections take as inputs (regenerated, never published).
pub fn orbital_summary(ctx: &Context) -> Result<OrbitalSummary, SectionError> {
    Ok(orbital_motion::section_two(ctx)?.1)
}
