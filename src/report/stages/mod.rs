//! The report's stages: glue between the report's [`Context`] (parameters, cache, choice of
//! ephemeris, progress) and the section computations of `crate::paper`, which stay pure
//! functions of their inputs. One file per stage; this module holds what several stages share:
//!
//! * [`hourly_ephemeris`]: the ephemeris the whole paper runs on (built-in N-body integration,
//!   HORIZONS tables or an SPK kernel), states every hour over 1950–2050, computed once per
//!   process; the built-in one is also kept in the disk cache as a binary entry
//!   ([`cached_builtin_ephemeris`]), for later report runs and the notebooks;
//! * [`orbital_summary`]: the regenerated orbital quantities of section 2 (proper modes,
//!   e and I at J2000, mean semi-major axes) that the later sections use as inputs, read from
//!   the cache of the orbital-motion stage (or computed by it).

pub mod appendix;
pub mod discussion;
pub mod orbital_motion;
pub mod rotation;
pub mod validations;

use super::{Context, EphemerisChoice, SectionError};
use crate::cache::{Cache, CacheOutcome};
use crate::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use crate::ephemeris::{EphemerisConfig, SampledEphemeris};
use crate::params::Parameters;
use crate::paper::orbital_motion::OrbitalSummary;
use std::sync::{Arc, Mutex};

/// Sampling step of the ephemeris handed to the sections: 1 hour, as the paper's spline input
/// (section "Using the ephemerides in the numerical computations").
pub const EPHEMERIS_STEP_DAYS: f64 = 1.0 / 24.0;

/// Reads `janus.txt` and `epimetheus.txt` (HORIZONS vector tables) from a directory, rotated
/// to Saturn's equator of J2000.
pub fn horizons_ephemeris(dir: &std::path::Path) -> Result<SampledEphemeris, SectionError> {
    let (j, e) = (dir.join("janus.txt"), dir.join("epimetheus.txt"));
    let tables = crate::ephemeris_io::horizons::read_janus_epimetheus(&j, &e)?;
    let to_saturn = crate::ephemeris_io::JanusEpimetheusTables {
        janus: tables.janus.rotated_to(crate::frames::FrameId::SaturnEquatorJ2000),
        epimetheus: tables.epimetheus.rotated_to(crate::frames::FrameId::SaturnEquatorJ2000),
    };
    Ok(crate::ephemeris_io::to_sampled_ephemeris(&to_saturn)?)
}

/// Identity of an ephemeris: its source and the parameters it was integrated with.
fn ephemeris_identity(ctx: &Context) -> Result<String, SectionError> {
    Ok(format!("{}|{}", ctx.ephemeris, serde_json::to_string(&ctx.params)?))
}

static EPHEMERIS_MEMO: Mutex<Option<(String, Arc<SampledEphemeris>)>> = Mutex::new(None);

/// The built-in ephemeris of `config` through the disk cache: a binary entry (raw f64, see
/// [`Cache::store_f64s`]) under a key hashing the source (`builtin`), the parameters, the
/// committed fit file, the code revision of the integration and the sampling. A corrupt entry
/// is detected by its checksum and recomputed. Returns how the value was obtained.
pub fn cached_builtin_ephemeris(cache: &Cache, params: &Parameters, config: &EphemerisConfig) -> Result<(SampledEphemeris, CacheOutcome), SectionError> {
    let sampling = (config.start_days, config.end_days, config.output_step_days, config.steps_per_output);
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
/// 1950–2050). Computed once per process and shared by the stages; the built-in one is read
/// from the disk cache when a valid entry exists (a binary read of ≈ 84 MB, well under the
/// integration time).
pub fn hourly_ephemeris(ctx: &Context) -> Result<Arc<SampledEphemeris>, SectionError> {
    let identity = ephemeris_identity(ctx)?;
    let mut memo = EPHEMERIS_MEMO.lock().map_err(|_| "ephemeris memo poisoned by a panic in another stage")?;
    if let Some((id, eph)) = memo.as_ref() {
        if *id == identity {
            return Ok(Arc::clone(eph));
        }
    }
    let eph = match &ctx.ephemeris {
        EphemerisChoice::Builtin => {
            let config = EphemerisConfig { output_step_days: EPHEMERIS_STEP_DAYS, ..Default::default() };
            cached_builtin_ephemeris(&ctx.cache, &ctx.params, &config)?.0
        }
        EphemerisChoice::Horizons(dir) => horizons_ephemeris(dir)?,
        EphemerisChoice::Spk(path) => spk_ephemeris(path)?,
    };
    let eph = Arc::new(eph);
    *memo = Some((identity, Arc::clone(&eph)));
    Ok(eph)
}

/// The section-2 quantities later sections take as inputs (regenerated, never published).
pub fn orbital_summary(ctx: &Context) -> Result<OrbitalSummary, SectionError> {
    Ok(orbital_motion::section_two(ctx)?.1)
}
