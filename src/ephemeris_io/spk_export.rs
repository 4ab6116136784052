//! The built-in ephemeris of Janus and Epimetheus (section 2's orbits, `crate::ephemeris`) as
//! SPK type-13 segments for `ephemeris --export-spk`: states every step in the J2000 frame, the
//! interpolation error of the step measured against the integration itself, and the comment
//! area saying what the model is and how it was fitted. The kernel is written by
//! [`super::daf::write_spk_type13`].

use crate::ephemeris::export::{forces_description, ExportError, ExportSpan};
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::ephemeris::{EphemerisConfig, SampledEphemeris};
use crate::units::SECONDS_PER_DAY;

/// Default step between the states of `ephemeris --export-spk`: 1 h, the paper's sampling.
/// The interpolation error at the halfway epochs falls steeply with the step (a Hermite of
/// degree 15: as the 16th power of the step once it resolves the eccentricity harmonics 2n, 3n,
/// 4n of the mean motion n, which dominate the 16th derivative); the worst epochs are the first
/// and last half steps, where the window is one-sided. `tests/spk_kernels.rs` measures it over
/// 60 days of the built-in ephemeris at steps from 4 h to 1 h, prints it, and checks that it
/// converges and stays below a metre at this step.
pub const SPK_DEFAULT_STEP: &str = "1h";

/// States per interpolation window of the exported SPK segments (type 13, Hermite of degree
/// 2·8 − 1 = 15 in time through positions and velocities).
pub const SPK_WINDOW_SIZE: usize = 8;

/// The built-in ephemeris as SPK type-13 segments, with the interpolation error measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SpkExport {
    /// Janus (610) and Epimetheus (611) relative to Saturn (699), J2000 (ICRF) frame.
    pub segments: Vec<super::daf::Type13Segment>,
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
    use super::daf::{Type13Segment, J2000_FRAME_ID};
    use super::{EPIMETHEUS_NAIF_ID, JANUS_NAIF_ID, SATURN_NAIF_ID};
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
    initial_state: &[f64; crate::ephemeris::STATE_COMPONENTS],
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
    let (eph, _) =
        crate::ephemeris::integrate_ephemeris(model, initial_state, 0.0, &config).map_err(|e| {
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
pub fn spk_comments(
    model: &SaturnSystemModel,
    fit: &crate::ephemeris::fit::FitResult,
    export: &SpkExport,
) -> String {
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
            super::daf::calendar_tdb(first),
            super::daf::calendar_tdb(last)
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
