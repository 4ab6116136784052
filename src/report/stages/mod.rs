//! The report's stages: glue between the report's [`Context`] (parameters, cache, choice of
//! ephemeris, progress) and the section computations of `crate::paper`, which stay pure
//! functions of their inputs. One file per stage; this module holds what several stages share:
//!
//! * [`hourly_ephemeris`]: the ephemeris the whole paper runs on (built-in N-body integration,
//!   or HORIZONS tables), states every hour over 1950–2050, computed once per process;
//! * [`orbital_summary`]: the regenerated orbital quantities of section 2 (proper modes,
//!   e and I at J2000, mean semi-major axes) that the later sections use as inputs, read from
//!   the cache of the orbital-motion stage (or computed by it).

pub mod appendix;
pub mod discussion;
pub mod orbital_motion;
pub mod rotation;
pub mod validations;

use super::{Context, EphemerisChoice, SectionError};
use crate::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
use crate::ephemeris::{EphemerisConfig, SampledEphemeris};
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

/// The hourly ephemeris of the context's source over its whole span (the built-in one:
/// 1950–2050). Computed once per process and shared by the stages (a 100-year integration
/// takes seconds; reading it back from a JSON cache would take longer).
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
            let init = committed_initial_elements()?;
            let config = EphemerisConfig { output_step_days: EPHEMERIS_STEP_DAYS, ..Default::default() };
            builtin_ephemeris(&ctx.params, &init, &config)?.0
        }
        EphemerisChoice::Horizons(dir) => horizons_ephemeris(dir)?,
        EphemerisChoice::Spk(path) => {
            return Err(format!(
                "{}: SPK kernels are read by crate::ephemeris_io::spk (cargo feature `spk`); the report does not wire them yet",
                path.display()
            )
            .into())
        }
    };
    let eph = Arc::new(eph);
    *memo = Some((identity, Arc::clone(&eph)));
    Ok(eph)
}

/// The section-2 quantities later sections take as inputs (regenerated, never published).
pub fn orbital_summary(ctx: &Context) -> Result<OrbitalSummary, SectionError> {
    Ok(orbital_motion::section_two(ctx)?.1)
}
