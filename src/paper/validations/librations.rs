//! `tab:compamplibra`: the forced longitudinal librations γ and ψ of `equ:libfor` and
//! `equ:libtid` with the numerical and the analytical T_u, beside the amplitudes of the runs.
//!
//! The amplitudes of `equ:libfor` and `equ:libtid` are signed: + for a libration in phase with
//! its forcing 2e sin M, − for one in anti-phase. The runs give magnitudes (the amplitude of the
//! main line of γ, the largest |ψ|) and, separately, the phase of each main line to its forcing
//! ([`crate::paper::rotation::forced_phase`]); the "Numerical" cells are the sign read from
//! that phase times the magnitude.

use super::*;
use crate::paper::rotation::forced_phase::{forced_response_sign, sign_on_spans, ForcedPhaseError};
use crate::units::Unit;

/// Relative change of the free period T_u used to show the sensitivity of γ near the secondary
/// resonance (3e-4, i.e. 0.03 %).
pub const FREE_PERIOD_PERTURBATION: f64 = 3e-4;

/// The forced longitudinal librations of one body (rad, signed amplitudes of sin(nt + φ)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LibrationAmplitudesOfBody {
    /// γ and ψ with ω_u from `equ:omegu` ("Analytical 2").
    pub gamma_equ_omegu_rad: f64,
    pub psi_equ_omegu_rad: f64,
    /// γ and ψ with ω_u = 2π/T_u of the numerical runs ("Analytical 1"), when available.
    pub gamma_numerical_t_u_rad: Option<f64>,
    pub psi_numerical_t_u_rad: Option<f64>,
    /// Relative change of γ ("Analytical 1" when available, else "Analytical 2") for a relative
    /// change [`FREE_PERIOD_PERTURBATION`] of T_u (first order, from dγ/dT_u).
    pub gamma_relative_change_per_period_perturbation: f64,
    /// The numerical amplitudes ("Numerical"): γ = the measured sign times the mean of the two
    /// spans' |γ|, ψ = the measured sign times max |ψ|.
    pub gamma_numerical: Option<MeasuredLibration>,
    pub psi_numerical: Option<MeasuredLibration>,
}

/// A numerical forced libration with its sign measured on the runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredLibration {
    /// Phase (deg) of its main line to the forcing 2e sin M (for γ, the mean direction of the
    /// two spans').
    pub phase_to_forcing_deg: f64,
    /// The signed amplitude (rad): the sign read from the phase times the magnitude of the
    /// runs; the reason when no sign could be read.
    pub signed_rad: Result<f64, ForcedPhaseError>,
}

/// γ and ψ of `equ:libfor`, `equ:libtid` for a given free frequency.
pub(super) fn librations_for(
    orbit: &BodyOrbitInputs,
    free_frequency_rad_per_year: f64,
) -> Result<(f64, f64), ValidationError> {
    let (e, n) = (orbit.eccentricity, orbit.mean_motion_rad_per_year);
    Ok((
        physical_libration_amplitude(e, n, free_frequency_rad_per_year)?,
        tidal_libration_amplitude(e, n, free_frequency_rad_per_year)?,
    ))
}

/// The librations of one body from `equ:libfor`, `equ:libtid` with the regenerated e and n, with
/// ω_u from `equ:omegu` and, when the numerical results are given, from their T_u.
pub fn libration_amplitudes_of(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    numerical: Option<&BodyRotationSummary>,
) -> Result<LibrationAmplitudesOfBody, ValidationError> {
    let n = orbit.mean_motion_rad_per_year;
    let omega_u = free_longitudinal_frequency(n, params.satellite(body).b_minus_a_over_c())?;
    let (gamma2, psi2) = librations_for(orbit, omega_u)?;
    let analytical_1 = numerical
        .map(|r| librations_for(orbit, frequency_rad_per_year(r.free_periods_days[0])?))
        .transpose()?;
    let (t_u, gamma_ref) = match (numerical, analytical_1) {
        (Some(r), Some((g, _))) => (r.free_periods_days[0], g),
        _ => (period_days(omega_u)?, gamma2),
    };
    let dgamma_dt = physical_libration_sensitivity_to_free_period(orbit.eccentricity, n, t_u)?;
    Ok(LibrationAmplitudesOfBody {
        gamma_equ_omegu_rad: gamma2,
        psi_equ_omegu_rad: psi2,
        gamma_numerical_t_u_rad: analytical_1.map(|x| x.0),
        psi_numerical_t_u_rad: analytical_1.map(|x| x.1),
        gamma_relative_change_per_period_perturbation: dgamma_dt * FREE_PERIOD_PERTURBATION * t_u / gamma_ref,
        gamma_numerical: numerical.map(numerical_gamma),
        psi_numerical: numerical.map(numerical_psi),
    })
}

/// d ln|γ| / d ln T_u and d ln|ψ| / d ln T_u of `equ:libfor` and `equ:libtid` at the free
/// period `t_u_days`, by a central difference of relative step [`FREE_PERIOD_PERTURBATION`].
pub fn log_sensitivities_to_free_period(
    orbit: &BodyOrbitInputs,
    t_u_days: f64,
) -> Result<(f64, f64), ValidationError> {
    let h = FREE_PERIOD_PERTURBATION;
    let at = |scale: f64| -> Result<(f64, f64), ValidationError> {
        librations_for(orbit, frequency_rad_per_year(t_u_days * scale)?)
    };
    let ((g_hi, p_hi), (g_lo, p_lo)) = (at(1.0 + h)?, at(1.0 - h)?);
    let step = (1.0 + h).ln() - (1.0 - h).ln();
    let slope = |hi: f64, lo: f64| (hi.abs().ln() - lo.abs().ln()) / step;
    Ok((slope(g_hi, g_lo), slope(p_hi, p_lo)))
}

/// The magnitude of the numerical γ (rad): the mean of the two spans' amplitudes.
pub fn numerical_gamma_magnitude_rad(r: &BodyRotationSummary) -> f64 {
    0.5 * (r.physical_libration_amplitude_deg[0].abs() + r.physical_libration_amplitude_deg[1].abs())
        / DEG_PER_RAD
}

/// The variation of the numerical γ's amplitude over the runs (deg): half the range of its
/// per-cycle amplitudes over both spans between swaps, the ± one reads on `fig:forlongi`.
pub fn numerical_gamma_spread_deg(r: &BodyRotationSummary) -> f64 {
    0.5 * (r.physical_libration_cycle_range_deg.1 - r.physical_libration_cycle_range_deg.0)
}

/// The magnitude of the numerical ψ (rad): the largest |ψ| of the final run.
pub fn numerical_psi_magnitude_rad(r: &BodyRotationSummary) -> f64 {
    r.tidal_libration_max_deg.abs() / DEG_PER_RAD
}

/// The numerical γ: the sign read on both spans between swaps (they must agree) times
/// [`numerical_gamma_magnitude_rad`].
pub fn numerical_gamma(r: &BodyRotationSummary) -> MeasuredLibration {
    MeasuredLibration {
        phase_to_forcing_deg: crate::paper::rotation::forced_phase::circular_mean_deg(
            &r.physical_libration_phase_to_forcing_deg,
        ),
        signed_rad: sign_on_spans(r.physical_libration_phase_to_forcing_deg)
            .map(|sign| sign.factor() * numerical_gamma_magnitude_rad(r)),
    }
}

/// The numerical ψ: the sign read over the final run times [`numerical_psi_magnitude_rad`].
pub fn numerical_psi(r: &BodyRotationSummary) -> MeasuredLibration {
    MeasuredLibration {
        phase_to_forcing_deg: r.tidal_libration_phase_to_forcing_deg,
        signed_rad: forced_response_sign(r.tidal_libration_phase_to_forcing_deg)
            .map(|sign| sign.factor() * numerical_psi_magnitude_rad(r)),
    }
}

/// The signed numerical γ (rad) of [`numerical_gamma`], or why its sign is not known.
pub fn numerical_gamma_rad(r: &BodyRotationSummary) -> Result<f64, ForcedPhaseError> {
    numerical_gamma(r).signed_rad
}

/// The artifact `tab:compamplibra`: for each body the librations computed
/// ([`libration_amplitudes_of`]), their values and their display rows; then the table and the
/// notes.
pub fn libration_amplitudes_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Artifact, ValidationError> {
    let mut art = Artifact::new(
        "tab:compamplibra",
        "Longitudinal librations: numerical and analytical",
        Section::Validations,
    );
    let mut rows = vec![];
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let librations = libration_amplitudes_of(params, body, orbit, numerical_of(numerical, body))?;
        push_libration_values(&mut art, body, orbit, numerical, &librations)?;
        rows.extend(libration_rows(body.name(), orbit, &librations));
    }
    art.table = Some(TableRows {
        header: ["", "Numerical", "Analytical 1", "Analytical 2"]
            .map(String::from)
            .to_vec(),
        rows,
    });
    add_libration_notes(&mut art);
    Ok(art)
}

/// The keys `tab:compamplibra/<body>:<row>/<column>` of one body.
struct BodyKeys {
    label: Label,
    body: &'static str,
}

impl BodyKeys {
    fn at(&self, row: &str, column: &str) -> crate::key::ResultKey {
        self.label.qualified_key(self.body, row, column)
    }
}

/// The values of one body: the phases declared beyond the paper, the Analytical 2 cells, then
/// the Analytical 1 and Numerical cells when the runs are available, or those cells owed.
fn push_libration_values(
    art: &mut Artifact,
    body: Body,
    orbit: &BodyOrbitInputs,
    numerical: NumericalRotation,
    l: &LibrationAmplitudesOfBody,
) -> Result<(), ValidationError> {
    let keys = BodyKeys {
        label: art.label.clone(),
        body: body.name(),
    };
    for row in ["gamma", "psi"] {
        art.beyond_paper(keys.at(row, "phase_to_forcing_deg"));
    }
    let e_remark = eccentricity_remark(body, orbit);
    for (row, value_rad) in [("gamma", l.gamma_equ_omegu_rad), ("psi", l.psi_equ_omegu_rad)] {
        art.push(
            RegeneratedValue::new(keys.at(row, "Analytical 2"), value_rad * DEG_PER_RAD, Unit::Deg)
                .noting(e_remark.clone()),
        );
    }
    match (
        numerical_of(numerical, body),
        l.gamma_numerical_t_u_rad.zip(l.psi_numerical_t_u_rad),
        l.gamma_numerical.zip(l.psi_numerical),
    ) {
        (Some(run), Some(analytical_1_rad), Some((gamma, psi))) => {
            push_analytical_1(art, &keys, orbit, run, analytical_1_rad, l, &e_remark)?;
            push_numerical(art, &keys, [("gamma", gamma), ("psi", psi)]);
            art.push_sigma(
                &keys.at("gamma", "Numerical"),
                Unit::Deg,
                numerical_gamma_spread_deg(run),
            );
        }
        _ => owe_numerical(art, &keys, numerical),
    }
    Ok(())
}

/// The remark on the Analytical cells of one body: γ and ψ follow e, and for Epimetheus the
/// printed Analytical 2 follows another ω_u than `equ:omegu`.
fn eccentricity_remark(body: Body, orbit: &BodyOrbitInputs) -> String {
    let name = body.name();
    let mut remark = format!(
        "γ and ψ are proportional to e: our e at J2000 from the drift fit of section 2 is {:.5e} (compare text:drift/{name}:e/value_at_J2000, which the paper used).",
        orbit.eccentricity
    );
    if body == Body::Epimetheus {
        remark.push_str(
            " Besides, the printed Analytical 2 of Epimetheus corresponds to ω_u = 2π/T_u with the printed Analytical 1 T_u of \
             tab:companafrek, not to equ:omegu with the tab:param moments used here (compare the Analytical 1 T_u of Epimetheus in \
             tab:companafrek with its print: so close to the resonance, a small change of T_u moves |γ| much more).",
        );
    }
    remark
}

/// The Analytical 1 cells (γ, ψ in rad, from the numerical T_u of `run`): each follows our
/// numerical T_u, so the comparison carries T_u's own deviation from its print into it, through
/// the sensitivity measured here.
fn push_analytical_1(
    art: &mut Artifact,
    keys: &BodyKeys,
    orbit: &BodyOrbitInputs,
    run: &BodyRotationSummary,
    (gamma_rad, psi_rad): (f64, f64),
    l: &LibrationAmplitudesOfBody,
    e_remark: &str,
) -> Result<(), ValidationError> {
    let t_u_days = run.free_periods_days[0];
    let (gamma_sensitivity, psi_sensitivity) = log_sensitivities_to_free_period(orbit, t_u_days)?;
    let sensitivity = format!(
        "Near the secondary resonance a {:.2} % change of T_u changes γ by {:.2} %.",
        100.0 * FREE_PERIOD_PERTURBATION,
        100.0 * l.gamma_relative_change_per_period_perturbation.abs()
    );
    let reason = format!(
        "Analytical 1 uses our numerical T_u, {t_u_days:.5} d (tab:freqlib/T_u/{}). {sensitivity} {e_remark}",
        keys.body
    );
    let t_u_key = Label::new("tab:freqlib").key("T_u", keys.body);
    art.push(
        RegeneratedValue::new(
            keys.at("gamma", "Analytical 1"),
            gamma_rad * DEG_PER_RAD,
            Unit::Deg,
        )
        .propagated_from(t_u_key.clone(), gamma_sensitivity, reason.clone()),
    );
    art.push(
        RegeneratedValue::new(keys.at("psi", "Analytical 1"), psi_rad * DEG_PER_RAD, Unit::Deg)
            .propagated_from(t_u_key, psi_sensitivity, reason),
    );
    Ok(())
}

/// The Numerical cells of each row: its phase to the forcing, and the signed amplitude, or the
/// cell owed when no sign could be read.
fn push_numerical(art: &mut Artifact, keys: &BodyKeys, measured: [(&str, MeasuredLibration); 2]) {
    for (row, measured) in measured {
        art.push(RegeneratedValue::new(
            keys.at(row, "phase_to_forcing_deg"),
            measured.phase_to_forcing_deg,
            Unit::Deg,
        ));
        match measured.signed_rad {
            Ok(v) => {
                art.push(RegeneratedValue::new(
                    keys.at(row, "Numerical"),
                    v * DEG_PER_RAD,
                    Unit::Deg,
                ));
            }
            Err(e) => {
                art.owe(
                    keys.at(row, "Numerical"),
                    format!("the sign of the amplitude is not measured: {e}"),
                );
            }
        }
    }
}

/// The Numerical and Analytical 1 cells owed, with the reason the runs are not available.
fn owe_numerical(art: &mut Artifact, keys: &BodyKeys, numerical: NumericalRotation) {
    let reason = numerical_owed_reason(numerical);
    for row in ["gamma", "psi"] {
        art.owe(keys.at(row, "Numerical"), reason.clone());
        art.owe(
            keys.at(row, "Analytical 1"),
            format!("equ:libfor / equ:libtid with the numerical T_u: {reason}"),
        );
    }
}

/// A display cell in degrees of an amplitude in rad, or "owed".
fn degrees_or_owed(amplitude_rad: Option<f64>) -> String {
    amplitude_rad.map_or("owed".to_string(), |v| cell(v * DEG_PER_RAD, 5))
}

/// A display cell of a measured libration: its signed amplitude (deg), or "owed", with its
/// phase to the forcing.
fn measured_cell(measured: Option<MeasuredLibration>) -> String {
    measured.map_or("owed".to_string(), |m| match m.signed_rad {
        Ok(v) => format!(
            "{} (phase to 2e sin M {:.1}°)",
            cell(v * DEG_PER_RAD, 5),
            m.phase_to_forcing_deg
        ),
        Err(_) => format!("owed (phase to 2e sin M {:.1}°)", m.phase_to_forcing_deg),
    })
}

/// The display rows of one body: γ and ψ in the three columns, the relative change of γ for
/// the perturbation of T_u, and the input e.
fn libration_rows(name: &str, orbit: &BodyOrbitInputs, l: &LibrationAmplitudesOfBody) -> Vec<Vec<String>> {
    vec![
        vec![
            format!("{name} γ (deg)"),
            measured_cell(l.gamma_numerical),
            degrees_or_owed(l.gamma_numerical_t_u_rad),
            cell(l.gamma_equ_omegu_rad * DEG_PER_RAD, 5),
        ],
        vec![
            format!("{name} ψ (deg)"),
            measured_cell(l.psi_numerical),
            degrees_or_owed(l.psi_numerical_t_u_rad),
            cell(l.psi_equ_omegu_rad * DEG_PER_RAD, 5),
        ],
        vec![
            format!(
                "{name}: relative change of γ for +{:.2} % in T_u",
                100.0 * FREE_PERIOD_PERTURBATION
            ),
            "-".into(),
            "-".into(),
            format!(
                "{:+.3} %",
                100.0 * l.gamma_relative_change_per_period_perturbation
            ),
        ],
        vec![
            format!("{name}: input e at J2000"),
            "-".into(),
            "-".into(),
            format!("{:.5e}", orbit.eccentricity),
        ],
    ]
}

/// The notes of `tab:compamplibra`: the formulas and columns, how the signs are measured, and
/// the resonance of Epimetheus.
fn add_libration_notes(art: &mut Artifact) {
    art.note(
        "γ = 2e/(1 − (n/ω_u)²) (equ:libfor) and ψ = −2e/(1 − (ω_u/n)²) (equ:libtid), signed amplitudes of sin(nt + φ), with \
         our e at J2000 and n of section 2. Analytical 1: ω_u = 2π/T_u with our numerical T_u; Analytical 2: ω_u of equ:omegu \
         with (B − A)/C of tab:param. Numerical: the measured sign times the mean of the two spans' |γ| (tab:forlongi) and times the largest |ψ| (tab:err).",
    );
    art.note(format!(
        "The sign of each Numerical cell is measured, not imposed: the phase of the main line of γ (on each span between swaps) and of ψ \
         (over the final run, ψ oriented as in equ:libtid, ψ = γ − 2e sin M) minus the phase of the line of the same frequency of the \
         forcing 2e sin M = 2(k sin λ − h cos λ), from the osculating elements of the ephemeris the runs follow, analysed alike \
         and compared at the middle of the span. Within 90° of 0° the libration is in phase with its forcing (+), within 90° \
         of 180° in anti-phase (−); within {:.0}° of quadrature no sign is read and the cell is owed. γ's two spans must agree; \
         its phase_to_forcing_deg is the mean direction of the two. The phases are given beyond the paper \
         (tab:compamplibra/<body>:<row>/phase_to_forcing_deg).",
        crate::paper::rotation::forced_phase::UNDETERMINED_HALF_WIDTH_DEG
    ));
    art.note(
        "Epimetheus is close to the 1:1 secondary resonance ω_u = n ((B − A)/C = 1/3), so its γ is hypersensitive to T_u \
         (the row \"relative change of γ\" of our full table): the Analytical 1 cell depends on the numerical T_u to 0.03 % and on e linearly. \
         With the paper's own printed T_u and e as inputs the same formulas reproduce its Analytical 1 column to the printed \
         digits (tests/validations.rs); the Epimetheus Analytical 2 cell as printed corresponds to ω_u = 2π/T_u with the \
         printed Analytical 1 T_u of tab:companafrek rather than to equ:omegu with the tab:param moments.",
    );
}
