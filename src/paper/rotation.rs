//! Section 3 of the paper, "The rotation", regenerated on an ephemeris.
//!
//! For each body: the rotation model `equ:Htotal` with the body's `tab:param` moments, along the
//! spline-interpolated ephemeris ([`SplineOrbit`]); a naive start at Cassini state 1 of the
//! averaged model (regenerated n, Ω̇ and I of section 2); the paper's damped forward pass and
//! undamped reverse pass (section "Numerical integrations"); the final undamped run over the
//! whole ephemeris span (1950–2050), integrated by ABM10 (`equ:equhamil`). Then:
//!
//! * `tab:freqlib`: the free periods T_u, T_v, T_w from an undamped run started away from the
//!   equilibrium (NAFF; the forced lines are the combinations of the orbital frequencies);
//! * the output variables of the final run: ψ (`equ:psicross`), η (`equ:etacross`), ε,
//!   Q1 + iQ2 (`equ:Q1`, `equ:Q2`) and their quasi-periodic tables `tab:longijan`, `tab:latijan`,
//!   `tab:longiepi`, `tab:latiepi`, `tab:obli2` (after the removal of a fitted slope, as its
//!   caption says), `tab:wobijan`, `tab:wobiepi`; `tab:err` and `fig:tidlongi` (the residuals of
//!   the quasi-periodic representation of ψ);
//! * `tab:meanmotion` (slopes of the osculating mean longitudes between swaps), the physical
//!   librations γ on those spans with their fitted mean spins (`fig:forlongi`, `tab:forlongi`).
//!
//! Every number is computed from the ephemeris, the parameters and the orbital summary of
//! section 2; nothing published enters.

use crate::elements::cartesian_to_elements;
use crate::ephemeris::nbody::{body_state, SaturnSystemModel};
use crate::ephemeris::SampledEphemeris;
use crate::naff::combination::{Fundamental, SeriesConvention};
use crate::naff::{analyse, NaffError, NaffOptions, Signal, Spectrum};
use crate::numerics::binning::min_max_envelope;
use crate::numerics::fit::LineFit;
use crate::paper::artifact::{Artifact, Figure, Panel, RegeneratedValue, Section, Series, TableRows};
use crate::paper::orbital_motion::{OrbitalAnalysisError, OrbitalSummary};
use crate::paper::term_tables::{as_modulus_and_phase, name_terms, NamedTerm};
use crate::params::{Body, Parameters};
use crate::rotation::equilibrium::{naive_start, Damping, EquilibriumError, EquilibriumTarget};
use crate::rotation::hamiltonian::{RotationError, RotationModel};
use crate::rotation::outputs::{
    fit_line, output_series, physical_libration_on_span, unwrap_angles, OutputError, OutputSample,
    PolarMotionScale,
};
use crate::rotation::runs::{
    free_librations_by_contrast, free_term_amplitudes, OrbitalFrequencies, Progress, RotationRun, RunError,
    RunSettings, DEFAULT_STEP_DAYS,
};
use crate::rotation::spline_orbit::SplineOrbit;
use crate::units::{ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Errors of the rotation section.
#[derive(Debug, thiserror::Error)]
pub enum RotationSectionError {
    #[error("{body}: rotation run: {source}")]
    Run { body: &'static str, source: RunError },
    #[error("{body}: rotation model: {source}")]
    Model {
        body: &'static str,
        source: RotationError,
    },
    #[error("{body}: equilibrium: {source}")]
    Equilibrium {
        body: &'static str,
        source: EquilibriumError,
    },
    #[error("{body}: output variables: {source}")]
    Output { body: &'static str, source: OutputError },
    #[error("{body}: frequency analysis of {signal}: {source}")]
    Naff {
        body: &'static str,
        signal: &'static str,
        source: NaffError,
    },
    #[error("orbital summary: {0}")]
    Orbital(#[from] OrbitalAnalysisError),
    #[error("{body}: ephemeris: {message}")]
    Ephemeris { body: &'static str, message: String },
    #[error("rotation setup: `{setting}` = {value} is invalid: {reason}")]
    Setup {
        setting: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// The settings of the section's runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotationSetup {
    /// Integration step (days); see [`crate::rotation::runs`] for its choice (1/96 d).
    pub step_days: f64,
    /// Steps between kept samples (12 × 15 min = 3 h: 8 samples per shortest forced period).
    pub output_every_steps: u64,
    /// Damping rate α of the damped pass (1/day), small against every free frequency.
    pub damping_rate_per_day: f64,
    /// Length of the damped pass and of the reverse pass (days): the free terms decay as
    /// e^{−α t}, so 12/α reduces them by e^{−12}.
    pub damping_span_days: f64,
    /// Length of the undamped runs from the naive and the excited starts (days).
    pub free_run_days: f64,
    /// Span of the final run (days from J2000); `None`: the whole ephemeris.
    pub final_span_days: Option<(f64, f64)>,
}

impl Default for RotationSetup {
    fn default() -> Self {
        let damping_rate_per_day = 0.02;
        RotationSetup {
            step_days: DEFAULT_STEP_DAYS,
            output_every_steps: 12,
            damping_rate_per_day,
            damping_span_days: 600.0,
            free_run_days: 3652.5,
            final_span_days: None,
        }
    }
}

/// The two spans between swaps of the paper's physical librations and mean motions, in decimal
/// years, and as days from J2000 (decimal year 2000.0 taken as J2000).
pub const SPANS_BETWEEN_SWAPS_YEARS: [(f64, f64); 2] = [(1998.5, 2001.7), (2002.5, 2005.7)];

pub(crate) fn span_days(span_years: (f64, f64)) -> (f64, f64) {
    (
        (span_years.0 - 2000.0) * DAYS_PER_JULIAN_YEAR,
        (span_years.1 - 2000.0) * DAYS_PER_JULIAN_YEAR,
    )
}

fn span_label(span_years: (f64, f64)) -> String {
    format!("{}-{}", span_years.0, span_years.1)
}

/// The runs of one body and what they measured.
#[derive(Debug, Clone)]
pub struct BodyRotationRuns {
    pub body: Body,
    /// The Cassini-state target of the damping and of the naive start.
    pub target: EquilibriumTarget,
    /// Free terms (u, v, w) of the excited run.
    pub free: crate::rotation::runs::FreeLibrations,
    /// Amplitudes of the free terms (signals ψ rad, R, ξ_q) in the naive run, the excited run and
    /// the first `free_run_days` of the final run.
    pub free_amplitudes_naive: [f64; 3],
    pub free_amplitudes_excited: [f64; 3],
    pub free_amplitudes_final: [f64; 3],
    /// Initial state of the final run (from the damped and reverse passes).
    pub initial_state: [f64; 6],
    /// The output variables of the final run.
    pub outputs: Vec<OutputSample>,
    /// Wall-clock seconds of the final pass and of all passes.
    pub final_pass_seconds: f64,
    pub all_passes_seconds: f64,
}

/// The rotation model, the Cassini target and the orbit of one body.
fn body_setting(
    params: &Parameters,
    eph: &SampledEphemeris,
    summary: &OrbitalSummary,
    body: Body,
) -> Result<(RotationModel, EquilibriumTarget, SplineOrbit), RotationSectionError> {
    let name = body.name();
    let b = OrbitalSummary::index(body);
    let n_rad_per_day = summary.frequency_rad_per_year("lambda")? / DAYS_PER_JULIAN_YEAR;
    let node = if body == Body::Janus { "Omega_J" } else { "Omega_E" };
    let node_rate_rad_per_day = summary.frequency_rad_per_year(node)? / DAYS_PER_JULIAN_YEAR;
    let model = RotationModel::from_parameters(params, body, n_rad_per_day)
        .map_err(|source| RotationSectionError::Model { body: name, source })?;
    let target = EquilibriumTarget::cassini_state_1(
        &model,
        n_rad_per_day,
        node_rate_rad_per_day,
        summary.inclination_at_j2000_rad[b],
    )
    .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let orbit = SplineOrbit::from_ephemeris(eph, body).map_err(|e| RotationSectionError::Ephemeris {
        body: name,
        message: e.to_string(),
    })?;
    Ok((model, target, orbit))
}

/// The orbital frequencies (rad/day) the forced rotation lines are combinations of: λ up to
/// its third multiple, φ up to ±8 (the swap harmonics), ϖ and Ω once. With the free frequencies
/// (each once) these name the forced lines and their modulations of the free ones, e.g. the
/// line ω_v + ϖ̇ − Ω̇ that the v mode of Janus shows in ξ_q, close to its ω_w.
///
/// The match tolerance is a quarter of the resolution π/T of the run of length T: over a few
/// years the swap sidebands (±kφ) are barely resolved and pull the measured forced frequencies
/// by up to ~1e-4 rad/d.
pub(crate) fn orbital_frequencies(
    summary: &OrbitalSummary,
    body: Body,
    run_days: f64,
) -> Result<OrbitalFrequencies, RotationSectionError> {
    let names: [(&'static str, i32); 4] = if body == Body::Janus {
        [("lambda", 3), ("phi", 8), ("varpi_J", 1), ("Omega_J", 1)]
    } else {
        [("lambda", 3), ("phi", 8), ("varpi_E", 1), ("Omega_E", 1)]
    };
    let mut fundamentals = vec![];
    for (name, multiple) in names {
        fundamentals.push((
            name.to_string(),
            summary.frequency_rad_per_year(name)? / DAYS_PER_JULIAN_YEAR,
            multiple,
        ));
    }
    Ok(OrbitalFrequencies {
        fundamentals,
        tolerance_rad_per_day: 0.25 * std::f64::consts::PI / run_days,
    })
}

fn run_settings(setup: &RotationSetup, start_days: f64, end_days: f64) -> RunSettings {
    RunSettings {
        step_days: setup.step_days,
        output_every_steps: setup.output_every_steps,
        ..RunSettings::new(start_days, end_days)
    }
}

/// A line of the excited run is free when the final run shows it with less than this fraction
/// of its amplitude (the damping leaves ≤ 1 % of the free terms; forced lines keep ~100 %).
pub const FREE_LINE_CONTRAST: f64 = 0.1;

/// A start away from the equilibrium in the three modes: the naive start with its spin angle
/// turned by 0.02 rad, its obliquity momentum R raised by 10 % and a wobble ξ_q = 3e-4.
pub fn excited_start(naive: [f64; 6]) -> [f64; 6] {
    let mut excited = naive;
    excited[0] += 0.02;
    excited[3] *= 1.1;
    excited[4] = 3e-4;
    excited
}

/// All runs of one body: naive and excited free runs, damped and reverse passes, final run.
/// `progress(pass, fraction)` is called along the passes.
pub fn run_body(
    params: &Parameters,
    eph: &SampledEphemeris,
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    progress: &mut dyn FnMut(&'static str, f64),
) -> Result<BodyRotationRuns, RotationSectionError> {
    let name = body.name();
    let timer = std::time::Instant::now();
    let run_error = |source| RotationSectionError::Run { body: name, source };
    let (model, target, orbit) = body_setting(params, eph, summary, body)?;
    let (eph_start, eph_end) = (eph.time_days(0), eph.time_days(eph.len() - 1));
    let (start, end) = setup.final_span_days.unwrap_or((eph_start, eph_end));
    if !(start >= eph_start && end <= eph_end && start < end) {
        let value = if start < eph_start { start } else { end };
        return Err(RotationSectionError::Setup {
            setting: "final_span_days",
            value,
            reason: "the final span must be increasing and lie inside the ephemeris span",
        });
    }
    for (setting, value) in [
        ("damping_span_days", setup.damping_span_days),
        ("free_run_days", setup.free_run_days),
    ] {
        if !(value > 0.0 && value <= end - start) {
            return Err(RotationSectionError::Setup {
                setting,
                value,
                reason: "must be positive and within the final span",
            });
        }
    }
    let polar = PolarMotionScale::from_satellite(params.satellite(body))
        .map_err(|source| RotationSectionError::Output { body: name, source })?;
    let naive = naive_start(&orbit, start, &target)
        .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let psi_of =
        |times: &[f64], states: &[[f64; 6]], orbit: &SplineOrbit| -> Result<Vec<f64>, RotationSectionError> {
            let samples = output_series(times, states, orbit, &polar)
                .map_err(|source| RotationSectionError::Output { body: name, source })?;
            Ok(samples.iter().map(|s| s.tidal_libration_rad).collect())
        };
    // Undamped run from the naive start: the reference amplitudes of the free terms.
    let mut free_run = RotationRun::new(
        model,
        orbit.clone(),
        run_settings(setup, start, start + setup.free_run_days),
    )
    .map_err(run_error)?;
    let naive_run = free_run
        .forward(naive, |p: Progress| progress("naive", p.fraction))
        .map_err(run_error)?;
    let naive_psi = psi_of(&naive_run.times_days, &naive_run.states, &orbit)?;
    // The paper's initial conditions: damped pass, then undamped reverse pass to the start.
    let damping = Damping::new(setup.damping_rate_per_day, target)
        .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let mut damping_run = RotationRun::new(
        model,
        orbit.clone(),
        run_settings(setup, start, start + setup.damping_span_days),
    )
    .map_err(run_error)?;
    let initial_state = damping_run
        .damped_initial_conditions(naive, damping, |p: Progress| progress(p.pass, p.fraction))
        .map_err(run_error)?;
    // The final undamped run.
    let mut final_run =
        RotationRun::new(model, orbit.clone(), run_settings(setup, start, end)).map_err(run_error)?;
    let final_pass = final_run
        .forward(initial_state, |p: Progress| progress("final", p.fraction))
        .map_err(run_error)?;
    let outputs = output_series(&final_pass.times_days, &final_pass.states, &orbit, &polar)
        .map_err(|source| RotationSectionError::Output { body: name, source })?;
    let head = naive_run.times_days.len().min(outputs.len());
    let final_psi: Vec<f64> = outputs[..head].iter().map(|s| s.tidal_libration_rad).collect();
    // The free periods: the lines of a run started away from the equilibrium that the final
    // run does not show.
    let excited = free_run
        .forward(excited_start(naive), |p: Progress| {
            progress("excited", p.fraction)
        })
        .map_err(run_error)?;
    let excited_psi = psi_of(&excited.times_days, &excited.states, &orbit)?;
    let orbital = orbital_frequencies(summary, body, setup.free_run_days)?;
    // Sidebands of a free line: within the band of the swap harmonics searched, ±8 φ.
    let sideband_half_width = 8.0 * summary.frequency_rad_per_year("phi")?.abs() / DAYS_PER_JULIAN_YEAR;
    let free = free_librations_by_contrast(
        &excited,
        &excited_psi,
        &final_pass,
        &final_psi,
        &orbital,
        FREE_LINE_CONTRAST,
        sideband_half_width,
        25,
    )
    .map_err(run_error)?;
    let free_frequencies = free.modes.map(|m| m.frequency_rad_per_day);
    let free_amplitudes_excited = free_term_amplitudes(
        &excited.times_days,
        &excited.states,
        &excited_psi,
        free_frequencies,
    );
    let free_amplitudes_naive = free_term_amplitudes(
        &naive_run.times_days,
        &naive_run.states,
        &naive_psi,
        free_frequencies,
    );
    let free_amplitudes_final = free_term_amplitudes(
        &final_pass.times_days[..head],
        &final_pass.states[..head],
        &final_psi,
        free_frequencies,
    );
    Ok(BodyRotationRuns {
        body,
        target,
        free,
        free_amplitudes_naive,
        free_amplitudes_excited,
        free_amplitudes_final,
        initial_state,
        outputs,
        final_pass_seconds: final_pass.elapsed_seconds,
        all_passes_seconds: timer.elapsed().as_secs_f64(),
    })
}

// ---------------------------------------------------------------------------------------
// Frequency analyses of the output variables
// ---------------------------------------------------------------------------------------

/// Times of the outputs in Julian years from J2000.
fn times_years(outputs: &[OutputSample]) -> Vec<f64> {
    outputs
        .iter()
        .map(|s| s.time_days / DAYS_PER_JULIAN_YEAR)
        .collect()
}

fn naff_of(
    body: Body,
    signal: &'static str,
    values: Signal,
    max_terms: usize,
) -> Result<Spectrum, RotationSectionError> {
    analyse(
        &values,
        &NaffOptions {
            max_terms,
            epoch: 0.0,
            ..NaffOptions::default()
        },
    )
    .map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal,
        source,
    })
}

fn real_signal(
    body: Body,
    signal: &'static str,
    times_years: &[f64],
    values: Vec<f64>,
) -> Result<Signal, RotationSectionError> {
    Signal::real_at(times_years, values).map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal,
        source,
    })
}

/// The spectra of the output variables of one body's final run.
#[derive(Debug, Clone)]
pub struct OutputSpectra {
    /// ψ in degrees.
    pub tidal_libration_deg: Spectrum,
    /// η in arcseconds.
    pub latitudinal_libration_arcsec: Spectrum,
    /// ε in arcseconds, after removal of the fitted slope.
    pub obliquity_arcsec: Spectrum,
    /// The slope removed from ε (arcsec/y), fitted by least squares over the run.
    pub obliquity_slope_arcsec_per_year: f64,
    /// Q1 + i Q2 in metres.
    pub polar_motion_m: Spectrum,
    /// ψ − (its quasi-periodic series), deg, at every sample (`tab:err`, `fig:tidlongi`).
    pub tidal_residual_deg: Vec<f64>,
}

/// Terms kept per signal: more than the paper prints, so that its rows are all reached.
pub const TERMS_PER_SIGNAL: usize = 20;

/// NAFF of ψ, η, ε (slope removed) and Q1 + iQ2 of a final run.
pub fn output_spectra(body: Body, outputs: &[OutputSample]) -> Result<OutputSpectra, RotationSectionError> {
    let t = times_years(outputs);
    let psi: Vec<f64> = outputs
        .iter()
        .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
        .collect();
    let eta: Vec<f64> = outputs
        .iter()
        .map(|s| s.latitudinal_libration_rad * ARCSEC_PER_RAD)
        .collect();
    let epsilon: Vec<f64> = outputs.iter().map(|s| s.obliquity_rad * ARCSEC_PER_RAD).collect();
    let line = fit_line(&t, &epsilon).map_err(|source| RotationSectionError::Output {
        body: body.name(),
        source,
    })?;
    let slope = line.slope_rad_per_day; // the "days" of fit_line are the years of `t` here
    let epsilon_flat: Vec<f64> = t.iter().zip(&epsilon).map(|(ti, e)| e - slope * ti).collect();
    let q: Vec<Complex64> = outputs
        .iter()
        .map(|s| Complex64::new(s.polar_motion_q1_m, s.polar_motion_q2_m))
        .collect();
    let q_signal = Signal::complex_at(&t, q).map_err(|source| RotationSectionError::Naff {
        body: body.name(),
        signal: "Q1 + iQ2",
        source,
    })?;
    let tidal_libration_deg = naff_of(
        body,
        "psi",
        real_signal(body, "psi", &t, psi.clone())?,
        TERMS_PER_SIGNAL,
    )?;
    let tidal_residual_deg = residuals(&t, &psi, &tidal_libration_deg, 0.0);
    Ok(OutputSpectra {
        tidal_libration_deg,
        tidal_residual_deg,
        latitudinal_libration_arcsec: naff_of(
            body,
            "eta",
            real_signal(body, "eta", &t, eta)?,
            TERMS_PER_SIGNAL,
        )?,
        obliquity_arcsec: naff_of(
            body,
            "epsilon",
            real_signal(body, "epsilon", &t, epsilon_flat)?,
            TERMS_PER_SIGNAL,
        )?,
        obliquity_slope_arcsec_per_year: slope,
        polar_motion_m: naff_of(body, "Q1 + iQ2", q_signal, TERMS_PER_SIGNAL)?,
    })
}

// ---------------------------------------------------------------------------------------
// Artifacts
// ---------------------------------------------------------------------------------------

fn fundamentals_named(
    summary: &OrbitalSummary,
    names: &[&'static str],
    rename: &[(&str, &str)],
) -> Result<Vec<Fundamental>, RotationSectionError> {
    names
        .iter()
        .map(|&name| {
            let mut f = summary
                .mode(name)
                .cloned()
                .ok_or(OrbitalAnalysisError::ModeNotFound(name))?;
            if let Some((_, to)) = rename.iter().find(|(from, _)| *from == name) {
                f.name = (*to).to_string();
            }
            Ok(f)
        })
        .collect()
}

/// A term table artifact: amplitude, phase and period keys per identified combination (first,
/// i.e. strongest, term of each combination), every term in the display table.
fn term_table_artifact(
    label: &str,
    title: &str,
    section: Section,
    names: &[&str],
    terms: &[NamedTerm],
    amplitude_unit: &str,
) -> Artifact {
    let mut art = Artifact::new(label, title, section);
    let mut seen = std::collections::BTreeSet::new();
    let mut rows = vec![];
    for t in terms {
        let combo = t.combination_key();
        rows.push(vec![
            t.rank.to_string(),
            combo.clone().unwrap_or_else(|| "unidentified".into()),
            format!("{:.6}", t.frequency_rad_per_year),
            format!("{:.6}", t.amplitude),
            format!("{:.3}", t.phase_deg),
            if t.period_days.is_finite() {
                format!("{:.5}", t.period_days)
            } else {
                "∞".into()
            },
        ]);
        let Some(combo) = combo else { continue };
        if !seen.insert(combo.clone()) {
            continue;
        }
        art.push(RegeneratedValue::new(
            format!("{label}/{combo}/amplitude"),
            t.amplitude,
            amplitude_unit,
        ));
        if t.period_days.is_finite() {
            art.push(RegeneratedValue::new(
                format!("{label}/{combo}/phase"),
                t.phase_deg,
                "deg",
            ));
            art.push(RegeneratedValue::new(
                format!("{label}/{combo}/period"),
                t.period_days,
                "d",
            ));
        }
    }
    art.table = Some(TableRows {
        header: vec![
            "N".into(),
            format!("combination ({})", names.join(", ")),
            "frequency (rad/y)".into(),
            format!("amplitude ({amplitude_unit})"),
            "phase at J2000 (deg)".into(),
            "period (d)".into(),
        ],
        rows,
    });
    art
}

/// The names of the combination columns of the tables of one body.
struct BodyNames {
    varpi: &'static str,
    node: &'static str,
}

fn body_names(body: Body) -> BodyNames {
    match body {
        Body::Janus => BodyNames {
            varpi: "varpi_J",
            node: "Omega_J",
        },
        Body::Epimetheus => BodyNames {
            varpi: "varpi_E",
            node: "Omega_E",
        },
    }
}

/// Bounds of the combinations searched: λ ≥ 0 for real signals (a cosine is even), φ up to
/// ±8 (the swap harmonics), the pericentre and the node up to ±1.
fn bounds(real: bool, extra: usize) -> Vec<(i32, i32)> {
    let mut b = vec![if real { (0, 2) } else { (-2, 2) }, (-8, 8)];
    b.extend(std::iter::repeat_n((-1, 1), extra));
    b
}

/// Tolerance of the naming, in resolution units.
const NAMING_TOLERANCE_RESOLUTIONS: f64 = 0.25;

/// `tab:longijan`/`tab:longiepi`, `tab:latijan`/`tab:latiepi`, `tab:wobijan`/`tab:wobiepi`.
fn body_term_tables(
    body: Body,
    spectra: &OutputSpectra,
    summary: &OrbitalSummary,
) -> Result<Vec<Artifact>, RotationSectionError> {
    let n = body_names(body);
    let (longi, lati, wobble) = match body {
        Body::Janus => ("tab:longijan", "tab:latijan", "tab:wobijan"),
        Body::Epimetheus => ("tab:longiepi", "tab:latiepi", "tab:wobiepi"),
    };
    let name = body.name();
    let longi_names = ["lambda", "phi", n.varpi];
    let psi_terms = name_terms(
        &spectra.tidal_libration_deg,
        &fundamentals_named(summary, &longi_names, &[])?,
        bounds(true, 1),
        SeriesConvention::Sine,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    );
    let lati_names = ["lambda", "phi", n.node];
    let eta_terms = name_terms(
        &spectra.latitudinal_libration_arcsec,
        &fundamentals_named(summary, &lati_names, &[])?,
        bounds(true, 1),
        SeriesConvention::Sine,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    );
    let wobble_names: Vec<&str> = match body {
        Body::Janus => vec!["lambda", "phi", n.node],
        Body::Epimetheus => vec!["lambda", "phi", n.varpi, n.node],
    };
    let q_terms: Vec<NamedTerm> = name_terms(
        &spectra.polar_motion_m,
        &fundamentals_named(summary, &wobble_names, &[])?,
        bounds(false, wobble_names.len() - 2),
        SeriesConvention::Exponential,
        1.0,
        NAMING_TOLERANCE_RESOLUTIONS,
    )
    .iter()
    .map(as_modulus_and_phase)
    .collect();
    let mut longi_table = term_table_artifact(
        longi,
        &format!("Tidal longitudinal librations ψ of {name}"),
        Section::Rotation,
        &longi_names,
        &psi_terms,
        "deg",
    );
    let e_at_j2000 = summary.eccentricity_at_j2000[crate::ephemeris::nbody::body_index(body)];
    for v in longi_table
        .values
        .iter_mut()
        .filter(|v| v.key.ends_with("/amplitude") && v.explanation.is_none())
    {
        v.explanation = Some(crate::paper::artifact::Explanation {
            text: format!("ψ is forced by the eccentricity (equ:libtid: amplitude ∝ e): our e at J2000 is {e_at_j2000:.5e} (compare text:drift/{name}:e/value_at_J2000)."),
            covers_rel: crate::paper::validations::ECCENTRICITY_REACH,
        });
    }
    let mut arts = vec![
        longi_table,
        term_table_artifact(
            lati,
            &format!("Latitudinal librations η of {name}"),
            Section::Rotation,
            &lati_names,
            &eta_terms,
            "arcsec",
        ),
        term_table_artifact(
            wobble,
            &format!("Motion of the north pole of {name}'s rotation axis (Q1 + iQ2)"),
            Section::Supplemental,
            &wobble_names,
            &q_terms,
            "m",
        ),
    ];
    for a in arts.iter_mut() {
        a.note(format!(
            "NAFF of the final 100-year run sampled every 3 h ({TERMS_PER_SIGNAL} terms); each term named by the combination of the regenerated proper modes within {NAMING_TOLERANCE_RESOLUTIONS} resolution units of its frequency; the amplitude signed so that the phase lies within 90° of the combination's phase at J2000."
        ));
    }
    for a in arts.iter_mut().take(2) {
        a.note("Phases: where a printed phase differs from ours by 180° while the printed sign equals ours, the paper has written a negative amplitude without adding half a turn to its phase (it does so in some rows and not in others); the polar-motion tables, printed as moduli with their phases, show no such ambiguity.");
    }
    Ok(arts)
}

/// `tab:obli2`: the ε series of both bodies (columns Janus and Epimetheus), after the slope removal.
fn obliquity_table(
    spectra: &[OutputSpectra; 2],
    summary: &OrbitalSummary,
) -> Result<Artifact, RotationSectionError> {
    let mut art = Artifact::new("tab:obli2", "Orbital obliquity ε (arcsec)", Section::Rotation);
    let mut rows = vec![];
    let mut periods = std::collections::BTreeMap::new();
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let n = body_names(body);
        let fundamentals = fundamentals_named(summary, &["lambda", "phi", n.varpi], &[(n.varpi, "varpi")])?;
        let terms = name_terms(
            &spectra[b].obliquity_arcsec,
            &fundamentals,
            bounds(true, 1),
            SeriesConvention::Cosine,
            1.0,
            NAMING_TOLERANCE_RESOLUTIONS,
        );
        let mut seen = std::collections::BTreeSet::new();
        for t in &terms {
            let combo = t.combination_key();
            rows.push(vec![
                body.name().into(),
                combo.clone().unwrap_or_else(|| "unidentified".into()),
                format!("{:.6}", t.frequency_rad_per_year),
                format!("{:.4}", t.amplitude),
                format!("{:.5}", t.period_days),
            ]);
            let Some(combo) = combo else { continue };
            if seen.insert(combo.clone()) {
                art.push(RegeneratedValue::new(
                    format!("tab:obli2/{combo}/{}", body.name()),
                    t.amplitude,
                    "arcsec",
                ));
                if t.period_days.is_finite() {
                    periods.entry(combo).or_insert(t.period_days);
                }
            }
        }
    }
    for (combo, period) in periods {
        art.push(RegeneratedValue::new(
            format!("tab:obli2/{combo}/period"),
            period,
            "d",
        ));
    }
    art.table = Some(TableRows {
        header: vec![
            "body".into(),
            "combination (lambda, phi, varpi)".into(),
            "frequency (rad/y)".into(),
            "amplitude (arcsec)".into(),
            "period (d)".into(),
        ],
        rows,
    });
    art.note(format!(
        "A straight line fitted by least squares to ε over the run is removed before the analysis, as the caption of tab:obli2 asks; the slopes removed are {:.4e} arcsec/y (Janus) and {:.4e} arcsec/y (Epimetheus). The constant term is ε at J2000 of the line.",
        spectra[0].obliquity_slope_arcsec_per_year, spectra[1].obliquity_slope_arcsec_per_year
    ));
    Ok(art)
}

/// `text:obliquity`: the slope removed (the paper prints one number; the key gets Janus's).
fn obliquity_slope_artifact(spectra: &[OutputSpectra; 2]) -> Artifact {
    let mut art = Artifact::new(
        "text:obliquity",
        "Slope removed from the obliquity",
        Section::Rotation,
    );
    art.push(RegeneratedValue::new(
        "text:obliquity/slope_removed/arcsec_per_year",
        spectra[0].obliquity_slope_arcsec_per_year,
        "arcsec/y",
    ));
    art.table = Some(TableRows {
        header: vec!["body".into(), "slope of ε (arcsec/y)".into()],
        rows: Body::BOTH
            .iter()
            .zip(spectra)
            .map(|(b, s)| {
                vec![
                    b.name().into(),
                    format!("{:.4e}", s.obliquity_slope_arcsec_per_year),
                ]
            })
            .collect(),
    });
    art.note("The paper prints a single slope without saying for which body; the key carries Janus's, the table both.");
    art
}

/// Largest |x| and largest |x − QP(x)| of a real signal and its spectrum.
/// x − slope·t − QP(x) of a real signal at its sample times (years).
fn residuals(times_years: &[f64], values: &[f64], spectrum: &Spectrum, slope_per_year: f64) -> Vec<f64> {
    times_years
        .iter()
        .zip(values)
        .map(|(t, v)| v - slope_per_year * t - spectrum.evaluate(*t).re)
        .collect()
}

fn largest_magnitude(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// `tab:err`: maximum amplitude and maximum error of the quasi-periodic representations.
fn error_table(runs: &[BodyRotationRuns; 2], spectra: &[OutputSpectra; 2]) -> Artifact {
    let mut art = Artifact::new(
        "tab:err",
        "Maximum amplitudes and errors of the quasi-periodic representations",
        Section::Rotation,
    );
    let mut rows = vec![];
    for (run, spec) in runs.iter().zip(spectra) {
        let t = times_years(&run.outputs);
        let name = run.body.name();
        let psi: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
            .collect();
        let eta: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.latitudinal_libration_rad * ARCSEC_PER_RAD)
            .collect();
        let epsilon: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.obliquity_rad * ARCSEC_PER_RAD)
            .collect();
        let eta_residual = residuals(&t, &eta, &spec.latitudinal_libration_arcsec, 0.0);
        let epsilon_residual = residuals(
            &t,
            &epsilon,
            &spec.obliquity_arcsec,
            spec.obliquity_slope_arcsec_per_year,
        );
        let signals: [(&str, &str, &[f64], &[f64]); 3] = [
            ("psi", "deg", &psi, &spec.tidal_residual_deg),
            ("eta", "arcsec", &eta, &eta_residual),
            ("epsilon", "arcsec", &epsilon, &epsilon_residual),
        ];
        for (variable, unit, values, residual) in signals {
            let (amplitude, error) = (largest_magnitude(values), largest_magnitude(residual));
            art.push(RegeneratedValue::new(
                format!("tab:err/{name}:{variable}/amplitude"),
                amplitude,
                unit,
            ));
            art.push(RegeneratedValue::new(
                format!("tab:err/{name}:{variable}/error"),
                error,
                unit,
            ));
            rows.push(vec![
                format!("{name} {variable}"),
                format!("{amplitude:.4} {unit}"),
                format!("{error:.4} {unit}"),
            ]);
        }
    }
    art.table = Some(TableRows {
        header: vec![
            "variable".into(),
            "largest |x|".into(),
            "largest |x − QP(x)|".into(),
        ],
        rows,
    });
    art.note(format!("Measured on every 3-hour sample of the final runs, against the {TERMS_PER_SIGNAL}-term representations of the tables (the paper read its values off plots)."));
    art
}

/// Bins of the plotted envelopes (each keeps its minimum and maximum sample).
const PLOT_BINS: usize = crate::paper::orbital_motion::FIGURE_BINS;

fn decimal_years(outputs: &[OutputSample]) -> Vec<f64> {
    outputs
        .iter()
        .map(|s| 2000.0 + s.time_days / DAYS_PER_JULIAN_YEAR)
        .collect()
}

/// `fig:tidlongi` (ψ and its residual for both bodies) and `text:tidlongi` (largest residual of
/// Janus in the central 20 years and in the first and last 10 years).
fn tidal_figure(runs: &[BodyRotationRuns; 2], spectra: &[OutputSpectra; 2]) -> (Artifact, Artifact) {
    let mut fig = Artifact::new(
        "fig:tidlongi",
        "Tidal longitudinal librations ψ and their residuals",
        Section::Rotation,
    );
    let mut panels = vec![];
    let mut residual_janus = vec![];
    for (run, spec) in runs.iter().zip(spectra) {
        let x = decimal_years(&run.outputs);
        let psi: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
            .collect();
        let (px, py) = min_max_envelope(&x, &psi, PLOT_BINS);
        let residual_arcmin: Vec<f64> = spec.tidal_residual_deg.iter().map(|r| r * 60.0).collect();
        let (rx, ry) = min_max_envelope(&x, &residual_arcmin, PLOT_BINS);
        let name = run.body.name();
        panels.push(Panel {
            title: format!("ψ of {name} (min–max envelope per bin)"),
            x_label: "year".into(),
            y_label: "ψ (deg)".into(),
            series: vec![Series {
                name: "ψ".into(),
                x: px,
                y: py,
                points: true,
            }],
        });
        panels.push(Panel {
            title: format!("ψ − quasi-periodic series, {name} (envelope)"),
            x_label: "year".into(),
            y_label: "residual (arcmin)".into(),
            series: vec![Series {
                name: "residual".into(),
                x: rx,
                y: ry,
                points: true,
            }],
        });
        if run.body == Body::Janus {
            residual_janus = x.into_iter().zip(residual_arcmin).collect::<Vec<_>>();
        }
    }
    fig.figure = Some(Figure { panels, columns: 2 });
    fig.note("Each plotted series keeps the minimum and maximum of every bin of the 3-hourly samples, so the envelopes of the 0.7-day oscillations are drawn faithfully.");
    let mut text = Artifact::new(
        "text:tidlongi",
        "Residual of the quasi-periodic representation of ψ (Janus)",
        Section::Rotation,
    );
    let largest = |keep: &dyn Fn(f64) -> bool| {
        residual_janus
            .iter()
            .filter(|(x, _)| keep(*x))
            .map(|(_, r)| r.abs())
            .fold(0.0, f64::max)
    };
    let centre = largest(&|x| (1990.0..=2010.0).contains(&x));
    let edges = largest(&|x| !(1960.0..=2040.0).contains(&x));
    text.push(RegeneratedValue::new(
        "text:tidlongi/residual/centre_arcmin",
        centre,
        "arcmin",
    ));
    text.push(RegeneratedValue::new(
        "text:tidlongi/residual/edges_arcmin",
        edges,
        "arcmin",
    ));
    text.table = Some(TableRows {
        header: vec!["part of the span".into(), "largest |residual| (arcmin)".into()],
        rows: vec![
            vec!["1990–2010".into(), format!("{centre:.3}")],
            vec!["1950–1960 and 2040–2050".into(), format!("{edges:.3}")],
        ],
    });
    text.note("The paper reads \"centre\" and \"edges\" off its plot; here they are the central 20 years and the first and last 10 years.");
    (fig, text)
}

/// Mean motion on a span: slope of the unwrapped osculating mean longitude (rad/y) and its 1σ.
pub fn mean_motion_on_span(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    span_years: (f64, f64),
) -> Result<(f64, f64), RotationSectionError> {
    let (start, end) = span_days(span_years);
    let mu = model.two_body_mu_km3_s2(body);
    let mut times = vec![];
    let mut longitudes = vec![];
    for (i, state) in eph.states().iter().enumerate() {
        let t = eph.time_days(i);
        if t < start || t > end {
            continue;
        }
        let elements = cartesian_to_elements(&body_state(state, body), mu).map_err(|e| {
            RotationSectionError::Ephemeris {
                body: body.name(),
                message: e.to_string(),
            }
        })?;
        times.push(t / DAYS_PER_JULIAN_YEAR);
        longitudes.push(elements.mean_longitude_rad);
    }
    if times.len() < 3 {
        return Err(RotationSectionError::Setup {
            setting: "span between swaps",
            value: span_years.0,
            reason: "the ephemeris holds fewer than 3 samples on it",
        });
    }
    let unwrapped = unwrap_angles(&longitudes);
    let fit: LineFit = crate::numerics::fit::fit_line(&times, &unwrapped);
    Ok((fit.slope, fit.slope_sigma))
}

/// `tab:meanmotion`: the mean motions of both bodies on the two spans between swaps.
fn mean_motion_table(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
) -> Result<(Artifact, [[f64; 2]; 2]), RotationSectionError> {
    let mut art = Artifact::new(
        "tab:meanmotion",
        "Mean motions between two orbital swaps",
        Section::Rotation,
    );
    let mut rows = vec![];
    let mut out = [[0.0; 2]; 2];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let mut row = vec![body.name().to_string()];
        for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
            let (n, sigma) = mean_motion_on_span(eph, model, body, span)?;
            out[b][s] = n;
            art.push(RegeneratedValue::new(
                format!("tab:meanmotion/{}/{}", body.name(), span_label(span)),
                n,
                "rad/y",
            ));
            row.push(format!("{n:.5} ± {sigma:.3e}"));
        }
        rows.push(row);
    }
    art.table = Some(TableRows {
        header: vec![
            "body".into(),
            "[1998.5:2001.7] (rad/y)".into(),
            "[2002.5:2005.7] (rad/y)".into(),
        ],
        rows,
    });
    art.note("Least-squares slope of the osculating mean longitude (μ = G(M♄ + m)) of the hourly ephemeris on each span; the ± is the formal 1σ from the scatter about the line (short-period terms).");
    Ok((art, out))
}

/// γ on one span: its fitted mean spin (rad/y), and the strongest term of its frequency analysis.
pub(crate) struct SpanLibration {
    pub(crate) mean_spin_rad_per_year: f64,
    pub(crate) frequency_rad_per_year: f64,
    pub(crate) amplitude_deg: f64,
    /// Smallest and largest half peak-to-peak of γ over the whole cycles of the main term.
    pub(crate) cycle_amplitude_range_deg: (f64, f64),
    pub(crate) times_years: Vec<f64>,
    pub(crate) libration_deg: Vec<f64>,
}

/// Smallest and largest of `values` (∞, −∞ for none).
fn value_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Half the peak-to-peak of `values` over each whole cycle of length `period` (same unit as
/// `times`, which must increase), from the first sample on: the amplitude envelope of an
/// oscillation as one reads it on a plot. Cycles with fewer than 4 samples are skipped.
pub fn cycle_amplitudes(times: &[f64], values: &[f64], period: f64) -> Vec<f64> {
    let mut out = vec![];
    let (Some(&t0), true) = (times.first(), period > 0.0) else {
        return out;
    };
    let mut start = 0;
    while start < times.len() {
        let cycle_end = t0 + period * ((times[start] - t0) / period + 1.0).floor();
        let end = start + times[start..].iter().take_while(|&&t| t < cycle_end).count();
        let whole = end < times.len() || times[times.len() - 1] >= cycle_end;
        if whole && end - start >= 4 {
            let (lo, hi) = value_range(values[start..end].iter().copied());
            out.push(0.5 * (hi - lo));
        }
        start = end.max(start + 1);
    }
    out
}

pub(crate) fn span_libration(
    body: Body,
    outputs: &[OutputSample],
    span_years: (f64, f64),
) -> Result<SpanLibration, RotationSectionError> {
    let (start, end) = span_days(span_years);
    let gamma =
        physical_libration_on_span(outputs, start, end).map_err(|source| RotationSectionError::Output {
            body: body.name(),
            source,
        })?;
    let t: Vec<f64> = gamma
        .times_days
        .iter()
        .map(|d| d / DAYS_PER_JULIAN_YEAR)
        .collect();
    let deg: Vec<f64> = gamma.libration_rad.iter().map(|g| g * DEG_PER_RAD).collect();
    let spectrum = naff_of(body, "gamma", real_signal(body, "gamma", &t, deg.clone())?, 3)?;
    let main = spectrum
        .by_amplitude()
        .into_iter()
        .find(|term| term.frequency > 100.0)
        .ok_or(RotationSectionError::Naff {
            body: body.name(),
            signal: "gamma",
            source: NaffError::BadOption {
                name: "terms",
                reason: "no short-period term found in γ".into(),
            },
        })?;
    let cycles = cycle_amplitudes(&t, &deg, 2.0 * std::f64::consts::PI / main.frequency);
    let cycle_amplitude_range_deg = value_range(cycles);
    Ok(SpanLibration {
        mean_spin_rad_per_year: gamma.mean_spin.slope_rad_per_day * DAYS_PER_JULIAN_YEAR,
        frequency_rad_per_year: main.frequency,
        amplitude_deg: main.modulus(),
        cycle_amplitude_range_deg,
        times_years: gamma
            .times_days
            .iter()
            .map(|d| 2000.0 + d / DAYS_PER_JULIAN_YEAR)
            .collect(),
        libration_deg: deg,
    })
}

/// `tab:forlongi`, `fig:forlongi` and `text:forlongi` (mean spins) for both bodies and spans.
/// The artifacts of the physical librations and what the summary keeps of them, per body.
struct PhysicalLibrations {
    artifacts: Vec<Artifact>,
    /// Amplitude of the main term on each span (deg).
    amplitudes_deg: [[f64; 2]; 2],
    /// Smallest and largest per-cycle amplitude over both spans (deg).
    cycle_ranges_deg: [(f64, f64); 2],
}

fn physical_libration_artifacts(
    runs: &[BodyRotationRuns; 2],
) -> Result<PhysicalLibrations, RotationSectionError> {
    let mut table = Artifact::new(
        "tab:forlongi",
        "Longitudinal physical librations γ",
        Section::Rotation,
    );
    let mut spins = Artifact::new(
        "text:forlongi",
        "Mean spins removed from the long-axis longitude",
        Section::Rotation,
    );
    let mut figure = Artifact::new(
        "fig:forlongi",
        "Physical longitudinal librations γ",
        Section::Rotation,
    );
    let mut panels = vec![];
    let mut rows = vec![];
    let mut amplitudes = [[0.0; 2]; 2];
    let mut cycle_ranges = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    for (b, run) in runs.iter().enumerate() {
        let name = run.body.name();
        let mut row = vec![name.to_string()];
        for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
            let l = span_libration(run.body, &run.outputs, span)?;
            let label = span_label(span);
            amplitudes[b][s] = l.amplitude_deg;
            let (lo, hi) = l.cycle_amplitude_range_deg;
            cycle_ranges[b] = value_range([cycle_ranges[b].0, cycle_ranges[b].1, lo, hi]);
            table.push(RegeneratedValue::new(
                format!("tab:forlongi/{name}/frequency_{label}"),
                l.frequency_rad_per_year,
                "rad/y",
            ));
            table.push(RegeneratedValue::new(
                format!("tab:forlongi/{name}/amplitude_{label}"),
                l.amplitude_deg,
                "deg",
            ));
            spins.push(RegeneratedValue::new(
                format!("text:forlongi/{name}:{label}/mean_spin_rad_per_year"),
                l.mean_spin_rad_per_year,
                "rad/y",
            ));
            row.push(format!("{:.4}", l.frequency_rad_per_year));
            row.push(format!(
                "{:.4} (cycles {:.4}–{:.4})",
                l.amplitude_deg, l.cycle_amplitude_range_deg.0, l.cycle_amplitude_range_deg.1
            ));
            row.push(format!("{:.6}", l.mean_spin_rad_per_year));
            panels.push(Panel {
                title: format!(
                    "γ of {name}, [{}:{}], mean spin {:.6} rad/y removed",
                    span.0, span.1, l.mean_spin_rad_per_year
                ),
                x_label: "year".into(),
                y_label: "γ (deg)".into(),
                series: {
                    let (x, y) = min_max_envelope(&l.times_years, &l.libration_deg, PLOT_BINS);
                    vec![Series {
                        name: "γ".into(),
                        x,
                        y,
                        points: true,
                    }]
                },
            });
        }
        rows.push(row);
    }
    table.table = Some(TableRows {
        header: vec![
            "body".into(),
            "frequency [1998.5:2001.7] (rad/y)".into(),
            "amplitude (deg)".into(),
            "mean spin (rad/y)".into(),
            "frequency [2002.5:2005.7] (rad/y)".into(),
            "amplitude (deg)".into(),
            "mean spin (rad/y)".into(),
        ],
        rows,
    });
    table.note("γ is the inertial longitude of the long axis minus a straight line fitted on the span (the mean spin); the frequency and amplitude are those of the strongest short-period term of its frequency analysis on the span (3.2 years cannot split λ ± φ − ϖ from λ − ϖ, as the paper says).");
    figure.figure = Some(Figure { panels, columns: 2 });
    table.note("The amplitude column also gives, in brackets, the smallest and largest half peak-to-peak of γ over the whole cycles of its main term on the span: the variation of the amplitude one reads on fig:forlongi.");
    Ok(PhysicalLibrations {
        artifacts: vec![table, spins, figure],
        amplitudes_deg: amplitudes,
        cycle_ranges_deg: cycle_ranges,
    })
}

/// `tab:freqlib`, with the damping check in the notes.
fn free_period_table(runs: &[BodyRotationRuns; 2]) -> Artifact {
    let mut art = Artifact::new("tab:freqlib", "Periods of the free librations", Section::Rotation);
    let mut rows = vec![];
    for (m, mode) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
        let mut row = vec![mode.to_string()];
        for run in runs {
            let period = run.free.modes[m].period_days;
            art.push(RegeneratedValue::new(
                format!("tab:freqlib/{mode}/{}", run.body.name()),
                period,
                "d",
            ));
            row.push(format!("{period:.5}"));
        }
        rows.push(row);
    }
    art.table = Some(TableRows {
        header: vec!["period".into(), "Janus (d)".into(), "Epimetheus (d)".into()],
        rows,
    });
    art.note(format!("NAFF of ψ (u), R (v) and ξ_q (w) of a 10-year undamped run started away from the equilibrium (naive start with the spin angle turned by 0.02 rad, R raised by 10 %, ξ_q = 3e-4): in each signal, the strongest line that the final run (free librations damped) shows with less than {FREE_LINE_CONTRAST} of its amplitude, that is not a combination of the orbital frequencies with the free frequencies already found, and that lies farther than 8φ from them (their swap sidebands)."));
    for run in runs {
        let ratio = |m: usize| run.free_amplitudes_final[m] / run.free_amplitudes_naive[m];
        let ratio_excited = |m: usize| run.free_amplitudes_final[m] / run.free_amplitudes_excited[m];
        art.note(format!(
            "{}: amplitudes of the free terms (u in ψ, v in R, w in ξ_q) over the first 10 years of the final run, relative to the undamped run from the naive start: {:.2e}, {:.2e}, {:.2e} (relative to the excited run: {:.2e}, {:.2e}, {:.2e}).",
            run.body.name(), ratio(0), ratio(1), ratio(2), ratio_excited(0), ratio_excited(1), ratio_excited(2)
        ));
    }
    art
}

/// The numerical rotation results of one body that later sections compare with analytical
/// formulas and observations (`tab:lescassini`, `tab:companafrek`, `tab:compamplibra`,
/// `tab:compobserv`). Every field is measured on the runs, none is published.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyRotationSummary {
    /// Free periods T_u, T_v, T_w (days) from the frequency analysis of an undamped run from a
    /// start away from the equilibrium (`tab:freqlib`).
    pub free_periods_days: [f64; 3],
    /// Mean obliquity ε (arcsec): the constant term of the obliquity series (`tab:obli2`).
    pub mean_obliquity_arcsec: f64,
    /// Amplitude of the physical libration γ (deg) on the two spans between swaps
    /// [1998.5, 2001.7] and [2002.5, 2005.7] (`tab:forlongi`).
    pub physical_libration_amplitude_deg: [f64; 2],
    /// Smallest and largest half peak-to-peak of γ (deg) over the orbital cycles of both spans:
    /// the spread of the amplitude on `fig:forlongi`.
    pub physical_libration_cycle_range_deg: (f64, f64),
    /// Largest |ψ| over the final run (deg) (`tab:err`).
    pub tidal_libration_max_deg: f64,
    /// Mean motions (rad/y) fitted on the two spans (`tab:meanmotion`).
    pub mean_motion_rad_per_year: [f64; 2],
}

/// The numerical rotation results of both bodies, [Janus, Epimetheus].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotationSummary {
    pub bodies: [BodyRotationSummary; 2],
}

/// Everything of section 3 from the runs of both bodies: artifacts and summary.
pub fn rotation_artifacts(
    runs: &[BodyRotationRuns; 2],
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    summary: &OrbitalSummary,
) -> Result<(Vec<Artifact>, RotationSummary), RotationSectionError> {
    let spectra = [
        output_spectra(Body::Janus, &runs[0].outputs)?,
        output_spectra(Body::Epimetheus, &runs[1].outputs)?,
    ];
    let (mean_motions_art, mean_motions) = mean_motion_table(eph, model)?;
    let mut arts = vec![mean_motions_art, free_period_table(runs)];
    for (run, spec) in runs.iter().zip(&spectra) {
        arts.extend(body_term_tables(run.body, spec, summary)?);
    }
    arts.push(obliquity_table(&spectra, summary)?);
    arts.push(obliquity_slope_artifact(&spectra));
    arts.push(error_table(runs, &spectra));
    let (tidal_fig, tidal_text) = tidal_figure(runs, &spectra);
    arts.push(tidal_fig);
    arts.push(tidal_text);
    let physical = physical_libration_artifacts(runs)?;
    arts.extend(physical.artifacts);
    let bodies = [0, 1].map(|b| {
        let (run, spec) = (&runs[b], &spectra[b]);
        let mean_obliquity = spec
            .obliquity_arcsec
            .terms
            .iter()
            .find(|t| t.frequency == 0.0)
            .map(|t| t.amplitude.re);
        let mean_obliquity = mean_obliquity.unwrap_or_else(|| {
            run.outputs
                .iter()
                .map(|s| s.obliquity_rad * ARCSEC_PER_RAD)
                .sum::<f64>()
                / run.outputs.len().max(1) as f64
        });
        BodyRotationSummary {
            free_periods_days: run.free.modes.map(|m| m.period_days),
            mean_obliquity_arcsec: mean_obliquity,
            physical_libration_amplitude_deg: physical.amplitudes_deg[b],
            physical_libration_cycle_range_deg: physical.cycle_ranges_deg[b],
            tidal_libration_max_deg: run
                .outputs
                .iter()
                .map(|s| s.tidal_libration_rad.abs())
                .fold(0.0, f64::max)
                * DEG_PER_RAD,
            mean_motion_rad_per_year: mean_motions[b],
        }
    });
    for run in runs {
        let (start, end) = (
            run.outputs[0].time_days,
            run.outputs[run.outputs.len() - 1].time_days,
        );
        arts[1].note(format!(
            "{}: final run {:.1}–{:.1} ({} samples), ABM10 at {:.4} d: {:.1} s for the final pass, {:.1} s for all passes.",
            run.body.name(),
            2000.0 + start / DAYS_PER_JULIAN_YEAR,
            2000.0 + end / DAYS_PER_JULIAN_YEAR,
            run.outputs.len(),
            DEFAULT_STEP_DAYS,
            run.final_pass_seconds,
            run.all_passes_seconds
        ));
    }
    Ok((arts, RotationSummary { bodies }))
}

#[cfg(test)]
mod tests {
    use super::cycle_amplitudes;
    use std::f64::consts::PI;

    #[test]
    fn cycle_amplitudes_follow_an_amplitude_modulation() {
        // A(t) = 2 (1 + 0.1 cos(2π t / 40)) sin(2π t): 200 whole cycles sampled 50 times each;
        // the per-cycle half peak-to-peak follows A within the change of A over one cycle.
        let times: Vec<f64> = (0..10_000).map(|i| i as f64 / 50.0).collect();
        let envelope = |t: f64| 2.0 * (1.0 + 0.1 * (2.0 * PI * t / 40.0).cos());
        let values: Vec<f64> = times
            .iter()
            .map(|&t| envelope(t) * (2.0 * PI * t).sin())
            .collect();
        let cycles = cycle_amplitudes(&times, &values, 1.0);
        assert_eq!(
            cycles.len(),
            199,
            "the last cycle is cut by the end of the samples"
        );
        for (k, a) in cycles.iter().enumerate() {
            let expected = envelope(k as f64 + 0.5);
            assert!((a - expected).abs() < 0.02, "cycle {k}: {a} vs {expected}");
        }
        let (lo, hi) = super::value_range(cycles.iter().copied());
        assert!((lo - 1.8).abs() < 0.01 && (hi - 2.2).abs() < 0.01, "{lo} {hi}");
    }
}
