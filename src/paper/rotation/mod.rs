//! Section 3 of the paper, "The rotation", regenerated on an ephemeris.
//!
//! For each body: the rotation model `equ:Htotal` with the body's `tab:param` moments, along the
//! spline-interpolated ephemeris ([`SplineOrbit`]); a naive start at Cassini state 1 of the
//! averaged model (regenerated n, Ω̇ and I of section 2); the paper's damped forward pass and
//! undamped reverse pass (section "Numerical integrations"); the final undamped run over the
//! whole ephemeris span (1950–2050), integrated by ABM10 (`equ:equhamil`). Then:
//!
//! * `tab:freqlib`: the free periods T_u, T_v, T_w from an undamped run started away from the
//!   equilibrium (NAFF; the forced lines are the combinations of the orbital frequencies), with
//!   their input-rounding allowance: the same measurement repeated with each printed J2, C22
//!   and C/MR² moved by half a unit of its last digit ([`free_period_rounding`]), and their
//!   analysis-window allowance: the same lines found on the first and the last shares of the same
//!   runs ([`free_period_window`]);
//! * the output variables of the final run: ψ (`equ:psicross`), η (`equ:etacross`), ε,
//!   Q1 + iQ2 (`equ:Q1`, `equ:Q2`) and their quasi-periodic tables `tab:longijan`, `tab:latijan`,
//!   `tab:longiepi`, `tab:latiepi`, `tab:obli2` (after the removal of a fitted slope, as its
//!   caption says), `tab:wobijan`, `tab:wobiepi`; `tab:err` and `fig:tidlongi` (the residuals of
//!   the quasi-periodic representation of ψ);
//! * the free-libration probe of `tab:err`: the final run again from its start with the angular
//!   momentum tilted by [`FREE_LIBRATION_PROBE_TILT_ARCSEC`], which measures how the error of the
//!   representation of ε and its excursion answer a free libration that the damped start leaves out;
//! * `tab:meanmotion` (slopes of the osculating mean longitudes between swaps), the physical
//!   librations γ on those spans with their fitted mean spins (`fig:forlongi`, `tab:forlongi`);
//! * the phases of the main lines of γ and ψ to their forcing 2e sin M, whose signs are those
//!   of the amplitudes of `equ:libfor` and `equ:libtid` ([`forced_phase`]).
//!
//! Every number is computed from the ephemeris, the parameters and the orbital summary of
//! section 2; nothing published enters.

use crate::elements::cartesian_to_elements;
use crate::ephemeris::nbody::{body_state, SaturnSystemModel};
use crate::ephemeris::SampledEphemeris;
use crate::key::Column;
use crate::naff::combination::{Fundamental, SeriesConvention};
use crate::naff::{analyse, NaffError, NaffOptions, Signal, Spectrum, Term};
use crate::numerics::binning::{max_per_bin, min_max_band};
use crate::numerics::fit::LineFit;
use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, TableRows,
};
use crate::paper::orbital_motion::{OrbitalAnalysisError, OrbitalSummary};
use crate::paper::term_tables::{as_modulus_and_phase, name_terms, NamedTerm};
use crate::params::{Body, Parameters};
use crate::rotation::equilibrium::{naive_start, Damping, EquilibriumError, EquilibriumTarget};
use crate::rotation::free_modes::{
    free_librations_by_contrast, free_term_amplitudes, FreeLibrations, OrbitalFrequencies,
};
use crate::rotation::hamiltonian::{RotationError, RotationModel};
use crate::rotation::outputs::{
    fit_line, output_series, physical_libration_on_span, unwrap_angles, OutputError, OutputSample,
    PolarMotionScale,
};
use crate::rotation::runs::{Progress, RotationRun, RunError, RunOutput, RunSettings, DEFAULT_STEP_DAYS};
use crate::rotation::spline_orbit::SplineOrbit;
use crate::units::{ARCMIN_PER_DEG, ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

pub mod andoyer_figure;
pub mod forced_phase;
pub mod free_period_rounding;
pub mod free_period_window;
mod librations;
mod tables;

pub use librations::*;
pub use tables::*;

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
    #[error("{body}: linearised model: {source}")]
    Linear {
        body: &'static str,
        source: crate::rotation::linear::LinearError,
    },
    #[error("{body}: ephemeris: {source}")]
    Ephemeris {
        body: &'static str,
        source: crate::ephemeris::spline::SplineError,
    },
    #[error("{body}: ephemeris: {source}")]
    Elements {
        body: &'static str,
        source: crate::elements::ElementsError,
    },
    #[error(
        "{body}: no line of the forcing 2e sin M within {tolerance_rad_per_year} rad/y of the main line of {signal} at {frequency_rad_per_year} rad/y"
    )]
    ForcingLine {
        body: &'static str,
        signal: &'static str,
        frequency_rad_per_year: f64,
        tolerance_rad_per_year: f64,
    },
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
    pub free: crate::rotation::free_modes::FreeLibrations,
    /// The free periods measured again at the corners of the box of the printed inputs: their
    /// input-rounding allowance.
    pub free_period_rounding: free_period_rounding::FreePeriodRounding,
    /// The free periods found again on shifted windows of the same runs: their window allowance.
    pub free_period_window: free_period_window::FreePeriodWindow,
    /// Amplitudes of the free terms (signals ψ rad, R, ξ_q) in the naive run, the excited run and
    /// the first `free_run_days` of the final run.
    pub free_amplitudes_naive: [f64; 3],
    pub free_amplitudes_excited: [f64; 3],
    pub free_amplitudes_final: [f64; 3],
    /// Initial state of the final run (from the damped and reverse passes).
    pub initial_state: [f64; 6],
    /// The output variables of the final run.
    pub outputs: Vec<OutputSample>,
    /// The obliquity of the free-libration probe at the samples of `outputs`.
    pub free_libration_probe: FreeLibrationProbe,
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
    let orbit = SplineOrbit::from_ephemeris(eph, body)
        .map_err(|source| RotationSectionError::Ephemeris { body: name, source })?;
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

/// Tilt δK of the angular momentum that starts the free-libration probe (`tab:err`): 0.1″,
/// small against the mean obliquities (6″ and 11″), so that the free libration it starts stays
/// in the linear regime, and five times the short-period variations of the obliquity of Janus
/// (0.02″), so that Janus' response is that of its free line.
pub const FREE_LIBRATION_PROBE_TILT_ARCSEC: f64 = 0.1;

/// The final run restarted from its initial state with the angular momentum tilted by
/// [`FREE_LIBRATION_PROBE_TILT_ARCSEC`]: a free libration of the obliquity of that amplitude
/// on top of the forced solution. How `tab:err` answers a free libration is measured on it.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeLibrationProbe {
    pub tilt_rad: f64,
    /// ε (rad) at the sample times of the final run.
    pub obliquity_rad: Vec<f64>,
}

/// `state` (p, P, r, R, ξ_q, η_q) with the angle K between the angular momentum and the
/// inertial axis e3 raised by `tilt_rad` (R = P(1 − cos K)), the other variables kept: the
/// angular momentum moved by `tilt_rad` in the plane of e3, that is off its equilibrium by that
/// angle in the obliquity.
pub fn momentum_tilted(state: [f64; 6], tilt_rad: f64) -> Result<[f64; 6], RotationSectionError> {
    let (p_momentum, r_momentum) = (state[1], state[3]);
    let cos_k = 1.0 - r_momentum / p_momentum;
    let tilted_k = cos_k.clamp(-1.0, 1.0).acos() + tilt_rad;
    if !(p_momentum > 0.0 && (0.0..=std::f64::consts::PI).contains(&tilted_k)) {
        return Err(RotationSectionError::Setup {
            setting: "free-libration probe tilt (rad)",
            value: tilt_rad,
            reason: "the tilted angle K must stay within [0, π] and P must be positive",
        });
    }
    let mut tilted = state;
    tilted[3] = p_momentum * (1.0 - tilted_k.cos());
    Ok(tilted)
}

/// ψ of a run, the signal of the free mode u.
fn tidal_libration_of(
    body: Body,
    run: &RunOutput,
    orbit: &SplineOrbit,
    polar: &PolarMotionScale,
) -> Result<Vec<f64>, RotationSectionError> {
    let samples = output_series(&run.times_days, &run.states, orbit, polar).map_err(|source| {
        RotationSectionError::Output {
            body: body.name(),
            source,
        }
    })?;
    Ok(samples.iter().map(|s| s.tidal_libration_rad).collect())
}

/// The paper's initial conditions from `naive`: a damped pass toward `target`, then the undamped
/// reverse pass back to `start`.
#[allow(clippy::too_many_arguments)]
fn damped_start(
    body: Body,
    model: RotationModel,
    orbit: &SplineOrbit,
    target: EquilibriumTarget,
    setup: &RotationSetup,
    start: f64,
    naive: [f64; 6],
    progress: &mut dyn FnMut(&'static str, f64),
) -> Result<[f64; 6], RotationSectionError> {
    let name = body.name();
    let run_error = |source| RotationSectionError::Run { body: name, source };
    let damping = Damping::new(setup.damping_rate_per_day, target)
        .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let mut damping_run = RotationRun::new(
        model,
        orbit.clone(),
        run_settings(setup, start, start + setup.damping_span_days),
    )
    .map_err(run_error)?;
    damping_run
        .damped_initial_conditions(naive, damping, |p: Progress| progress(p.pass, p.fraction))
        .map_err(run_error)
}

/// The free terms of the run `excited` (with its ψ) by contrast with `reference` (with its ψ),
/// a run from the same start time whose free librations are damped
/// ([`free_librations_by_contrast`]).
fn free_lines(
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    excited: (&RunOutput, &[f64]),
    reference: (&RunOutput, &[f64]),
) -> Result<crate::rotation::free_modes::FreeLibrations, RotationSectionError> {
    let orbital = orbital_frequencies(summary, body, setup.free_run_days)?;
    // Sidebands of a free line: within the band of the swap harmonics searched, ±8 φ.
    let sideband_half_width = 8.0 * summary.frequency_rad_per_year("phi")?.abs() / DAYS_PER_JULIAN_YEAR;
    free_librations_by_contrast(
        excited.0,
        excited.1,
        reference.0,
        reference.1,
        &orbital,
        FREE_LINE_CONTRAST,
        sideband_half_width,
        25,
    )
    .map_err(|source| RotationSectionError::Run {
        body: body.name(),
        source,
    })
}

/// The final span (days) of the setup inside the ephemeris span, with the damping span and the
/// free run inside it; an error names the setting that is not.
fn final_span_days(
    eph: &SampledEphemeris,
    setup: &RotationSetup,
) -> Result<(f64, f64), RotationSectionError> {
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
    Ok((start, end))
}

/// The amplitudes of the free terms of `frequencies` (signals ψ rad, R, ξ_q) in the first
/// `count` samples of a run with its tidal libration `psi`.
fn free_amplitudes_of(run: &RunOutput, psi: &[f64], count: usize, frequencies: [f64; 3]) -> [f64; 3] {
    free_term_amplitudes(
        &run.times_days[..count],
        &run.states[..count],
        &psi[..count],
        frequencies,
    )
}

/// The free lines of the excited run against the reference run (`free_lines`), and how far they
/// move over shifted windows of the same runs ([`free_period_window`]).
fn free_lines_and_window(
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    excited: (&RunOutput, &[f64]),
    reference: (&RunOutput, &[f64]),
) -> Result<(FreeLibrations, free_period_window::FreePeriodWindow), RotationSectionError> {
    let free = free_lines(summary, body, setup, excited, reference)?;
    let window = free_period_window::free_period_window(
        summary,
        body,
        setup,
        excited,
        reference,
        free.modes.map(|m| m.period_days),
    )?;
    Ok((free, window))
}

/// The final run again from its start with the angular momentum tilted by
/// [`FREE_LIBRATION_PROBE_TILT_ARCSEC`]: its obliquity at the samples of the final run.
fn free_libration_probe_of(
    body: Body,
    final_run: &mut RotationRun<SplineOrbit>,
    initial_state: [f64; 6],
    orbit: &SplineOrbit,
    polar: &PolarMotionScale,
    progress: &mut dyn FnMut(&'static str, f64),
) -> Result<FreeLibrationProbe, RotationSectionError> {
    let name = body.name();
    let tilt_rad = FREE_LIBRATION_PROBE_TILT_ARCSEC / ARCSEC_PER_RAD;
    let probe_pass = final_run
        .forward(momentum_tilted(initial_state, tilt_rad)?, |p: Progress| {
            progress("free-libration probe", p.fraction)
        })
        .map_err(|source| RotationSectionError::Run { body: name, source })?;
    let obliquity_rad = output_series(&probe_pass.times_days, &probe_pass.states, orbit, polar)
        .map_err(|source| RotationSectionError::Output { body: name, source })?
        .iter()
        .map(|s| s.obliquity_rad)
        .collect();
    Ok(FreeLibrationProbe {
        tilt_rad,
        obliquity_rad,
    })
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
    let (start, end) = final_span_days(eph, setup)?;
    let polar = PolarMotionScale::from_satellite(params.satellite(body))
        .map_err(|source| RotationSectionError::Output { body: name, source })?;
    let naive = naive_start(&orbit, start, &target)
        .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let psi_of = |run: &RunOutput, orbit: &SplineOrbit| tidal_libration_of(body, run, orbit, &polar);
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
    let naive_psi = psi_of(&naive_run, &orbit)?;
    let initial_state = damped_start(body, model, &orbit, target, setup, start, naive, progress)?;
    // The final undamped run.
    let mut final_run =
        RotationRun::new(model, orbit.clone(), run_settings(setup, start, end)).map_err(run_error)?;
    let final_pass = final_run
        .forward(initial_state, |p: Progress| progress("final", p.fraction))
        .map_err(run_error)?;
    let outputs = output_series(&final_pass.times_days, &final_pass.states, &orbit, &polar)
        .map_err(|source| RotationSectionError::Output { body: name, source })?;
    let free_libration_probe =
        free_libration_probe_of(body, &mut final_run, initial_state, &orbit, &polar, progress)?;
    let head = naive_run.times_days.len().min(outputs.len());
    let final_psi: Vec<f64> = outputs[..head].iter().map(|s| s.tidal_libration_rad).collect();
    // The free periods: the lines of a run started away from the equilibrium that the final
    // run does not show.
    let excited = free_run
        .forward(excited_start(naive), |p: Progress| {
            progress("excited", p.fraction)
        })
        .map_err(run_error)?;
    let excited_psi = psi_of(&excited, &orbit)?;
    let (free, free_period_window) = free_lines_and_window(
        summary,
        body,
        setup,
        (&excited, &excited_psi),
        (&final_pass, &final_psi),
    )?;
    let free_frequencies = free.modes.map(|m| m.frequency_rad_per_day);
    let free_amplitudes_excited =
        free_amplitudes_of(&excited, &excited_psi, excited.times_days.len(), free_frequencies);
    let free_amplitudes_naive = free_amplitudes_of(
        &naive_run,
        &naive_psi,
        naive_run.times_days.len(),
        free_frequencies,
    );
    let free_amplitudes_final = free_amplitudes_of(&final_pass, &final_psi, head, free_frequencies);
    let free_period_rounding = free_period_rounding::free_period_rounding(
        params,
        eph,
        summary,
        body,
        setup,
        free.modes.map(|m| m.period_days),
        &mut |fraction| progress("input rounding", fraction),
    )?;
    Ok(BodyRotationRuns {
        body,
        target,
        free,
        free_period_rounding,
        free_period_window,
        free_amplitudes_naive,
        free_amplitudes_excited,
        free_amplitudes_final,
        initial_state,
        outputs,
        free_libration_probe,
        final_pass_seconds: final_pass.elapsed_seconds,
        all_passes_seconds: timer.elapsed().as_secs_f64(),
    })
}

/// The numerical rotation results of one body that later sections compare with analytical
/// formulas and observations (`tab:lescassini`, `tab:companafrek`, `tab:compamplibra`,
/// `tab:compobserv`). Every field is measured on the runs, none is published.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyRotationSummary {
    /// Free periods T_u, T_v, T_w (days) from the frequency analysis of an undamped run from a
    /// start away from the equilibrium (`tab:freqlib`).
    pub free_periods_days: [f64; 3],
    /// How far the rounding of the printed inputs moves T_u, T_v, T_w, relative: the largest
    /// change over the corners of the box of J2, C22 and C/MR², measured by the same runs.
    pub free_periods_input_rounding_rel: [f64; 3],
    /// How far T_u, T_v, T_w move when the analysed window moves, relative: the larger change
    /// over the first and the last shares of the same runs ([`free_period_window`]).
    pub free_periods_window_rel: [f64; 3],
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
    /// Phase (deg, in (−180°, 180°]) of the main line of γ on each span between swaps to the
    /// line of the same frequency of its forcing 2e sin M on that span ([`forced_phase`]).
    pub physical_libration_phase_to_forcing_deg: [f64; 2],
    /// Phase (deg) of the main line of ψ over the final run to its line of the forcing over the
    /// run, ψ oriented as in `equ:libtid` (ψ = γ − 2e sin M).
    pub tidal_libration_phase_to_forcing_deg: f64,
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
    let mut phases = [([0.0; 2], 0.0); 2];
    for (b, (run, spec)) in runs.iter().zip(&spectra).enumerate() {
        phases[b] = forced_phase::forced_phases_of(
            run,
            &physical.main_lines[b],
            &spec.tidal_libration_deg,
            eph,
            model,
        )?;
    }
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
            free_periods_input_rounding_rel: run.free_period_rounding.numerical_rel(),
            free_periods_window_rel: run.free_period_window.allowance_rel,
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
            physical_libration_phase_to_forcing_deg: phases[b].0,
            tidal_libration_phase_to_forcing_deg: phases[b].1,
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
    arts.push(andoyer_figure::andoyer_figure_artifact());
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
