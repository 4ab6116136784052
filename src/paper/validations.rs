//! Section 3.5 of the paper, "Analytical validations", regenerated: the Cassini states of both
//! satellites (`tab:lescassini`: α of `equ:alfa2`, α/Ω̇, the critical ratio, the four roots of
//! `equ:csavant`, beside `equ:oblikhs`), the free periods (`tab:companafrek`: `equ:omegu`,
//! `equ:tv`, `equ:tv2`, and the linearised 3-degree-of-freedom model of
//! [`crate::rotation::linear`] for the "HS 2004" column) and the forced longitudinal librations
//! (`tab:compamplibra`: `equ:libfor`, `equ:libtid`).
//!
//! Inputs: the moments and gravity coefficients of `tab:param` ([`crate::params`]), the orbital
//! quantities regenerated in section 2 ([`OrbitInputs`], built from
//! [`crate::paper::orbital_motion::OrbitalSummary`]) and, for the "Numerical" columns and the
//! cells that need a numerical period or obliquity, the rotation results of section 3
//! ([`RotationSummary`]). When those are not available the cells are declared owed with the
//! reason, and every analytical cell is still produced. No published result enters a
//! computation here.

use crate::analytic::cassini::{
    c_minus_a_over_c_from_gravity, cassini_state1_hs2004, cassini_states, cassini_states_small_angle,
    critical_precession_ratio, precession_constant_synchronous, precession_ratio, CassiniStates,
};
use crate::analytic::librations::{
    free_longitudinal_frequency, free_obliquity_period_days, free_obliquity_period_from_obliquity_days,
    frequency_rad_per_year, period_days, physical_libration_amplitude,
    physical_libration_sensitivity_to_free_period, tidal_libration_amplitude,
};
use crate::analytic::AnalyticError;
use crate::paper::artifact::{Artifact, RegeneratedValue, Section, TableRows};
use crate::paper::orbital_motion::{OrbitalAnalysisError, OrbitalSummary};
use crate::paper::rotation::{BodyRotationSummary, RotationSummary};
use crate::params::{Body, Parameters};
use crate::rotation::linear::{free_librations_of, LinearError};
use crate::units::{ARCMIN_PER_RAD, ARCSEC_PER_RAD, DEG_PER_RAD};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Errors of the validation, discussion and Laplace-plane sections; each names what failed.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    /// An analytical formula rejected its inputs.
    #[error("analytical theory: {0}")]
    Analytic(#[from] AnalyticError),
    /// The linearised rotation model (HS 2004 column) failed.
    #[error("linearised rotation model for {body}: {source}")]
    Linear { body: &'static str, source: LinearError },
    /// A proper mode needed as input is absent from the orbital summary.
    #[error("orbital summary: {0}")]
    Orbital(#[from] OrbitalAnalysisError),
    /// A numerical rotation run (the beyond-paper points of `fig:errepime`) failed.
    #[error("numerical rotation run at (B − A)/C = {b_minus_a_over_c}: {reason}")]
    RotationRun { b_minus_a_over_c: f64, reason: String },
    /// An orbital input is not a finite number of the expected sign.
    #[error("orbital input `{parameter}` of {body} = {value} is invalid: {reason}")]
    InvalidOrbit {
        body: &'static str,
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// The orbital quantities of one satellite that the analytical formulas take (regenerated in
/// section 2, never published).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyOrbitInputs {
    /// Mean motion n (rad/y): the frequency of the proper mode λ.
    pub mean_motion_rad_per_year: f64,
    /// Node rate Ω̇ on Saturn's equator (rad/y): the proper mode Ω_J or Ω_E.
    pub node_rate_rad_per_year: f64,
    /// Pericentre rate ϖ̇ (rad/y): the proper mode ϖ_J or ϖ_E.
    pub pericentre_rate_rad_per_year: f64,
    /// Inclination I on Saturn's equator at J2000 (rad), from the linear drift fit.
    pub inclination_rad: f64,
    /// Eccentricity at J2000, from the linear drift fit.
    pub eccentricity: f64,
    /// Mean semi-major axis (km): the constant term of the semi-major axis series.
    pub semi_major_axis_km: f64,
}

/// The orbital inputs of both satellites, [Janus, Epimetheus].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitInputs {
    pub bodies: [BodyOrbitInputs; 2],
}

impl OrbitInputs {
    /// The inputs of one body.
    pub fn body(&self, body: Body) -> &BodyOrbitInputs {
        &self.bodies[OrbitalSummary::index(body)]
    }

    /// Reads the inputs from the section-2 summary: n from λ, Ω̇ from Ω_J / Ω_E, e and I at
    /// J2000 from the drift fits, a from the constant term of the semi-major axis. Checks
    /// n > 0, Ω̇ < 0 (the retrograde node the Cassini-state labelling assumes), 0 < I < π/2,
    /// 0 ≤ e < 1 and a > 0.
    pub fn from_orbital_summary(summary: &OrbitalSummary) -> Result<Self, ValidationError> {
        let n = summary.frequency_rad_per_year("lambda")?;
        let nodes = [
            summary.frequency_rad_per_year("Omega_J")?,
            summary.frequency_rad_per_year("Omega_E")?,
        ];
        let pericentres = [
            summary.frequency_rad_per_year("varpi_J")?,
            summary.frequency_rad_per_year("varpi_E")?,
        ];
        let bodies = [0, 1].map(|b| BodyOrbitInputs {
            mean_motion_rad_per_year: n,
            node_rate_rad_per_year: nodes[b],
            pericentre_rate_rad_per_year: pericentres[b],
            inclination_rad: summary.inclination_at_j2000_rad[b],
            eccentricity: summary.eccentricity_at_j2000[b],
            semi_major_axis_km: summary.mean_semi_major_axis_km[b],
        });
        let inputs = OrbitInputs { bodies };
        inputs.validate()?;
        Ok(inputs)
    }

    /// Checks every input (see [`OrbitInputs::from_orbital_summary`]).
    pub fn validate(&self) -> Result<(), ValidationError> {
        for body in Body::BOTH {
            let o = self.body(body);
            let checks = [
                (
                    "mean_motion_rad_per_year",
                    o.mean_motion_rad_per_year,
                    o.mean_motion_rad_per_year > 0.0,
                    "must be positive",
                ),
                (
                    "node_rate_rad_per_year",
                    o.node_rate_rad_per_year,
                    o.node_rate_rad_per_year < 0.0,
                    "must be negative (retrograde node)",
                ),
                (
                    "pericentre_rate_rad_per_year",
                    o.pericentre_rate_rad_per_year,
                    o.pericentre_rate_rad_per_year.abs() < o.mean_motion_rad_per_year,
                    "must be finite and slower than n",
                ),
                (
                    "inclination_rad",
                    o.inclination_rad,
                    o.inclination_rad > 0.0 && o.inclination_rad < PI / 2.0,
                    "must lie in (0, π/2)",
                ),
                (
                    "eccentricity",
                    o.eccentricity,
                    (0.0..1.0).contains(&o.eccentricity),
                    "must lie in [0, 1)",
                ),
                (
                    "semi_major_axis_km",
                    o.semi_major_axis_km,
                    o.semi_major_axis_km > 0.0,
                    "must be positive",
                ),
            ];
            for (parameter, value, ok, reason) in checks {
                if !(value.is_finite() && ok) {
                    return Err(ValidationError::InvalidOrbit {
                        body: body.name(),
                        parameter,
                        value,
                        reason,
                    });
                }
            }
        }
        Ok(())
    }
}

/// The numerical rotation results of section 3, or the reason they are not available.
pub type NumericalRotation<'a> = Result<&'a RotationSummary, &'a str>;

/// The numerical results of one body, if available.
fn numerical_of<'a>(numerical: NumericalRotation<'a>, body: Body) -> Option<&'a BodyRotationSummary> {
    numerical.ok().map(|s| &s.bodies[OrbitalSummary::index(body)])
}

/// (C − A)/C of the model, (J2 + 2 C22)/(C/MR²) from `tab:param` (second form of `equ:alfa`).
pub fn model_c_minus_a_over_c(params: &Parameters, body: Body) -> Result<f64, ValidationError> {
    let s = params.satellite(body);
    Ok(c_minus_a_over_c_from_gravity(s.j2, s.c22, s.c_over_mr2)?)
}

/// Formats a number for a display table with `decimals` digits after the point.
fn cell(value: f64, decimals: usize) -> String {
    format!("{value:.decimals$}")
}

/// Text of the "owed" reason of a numerical cell.
fn numerical_owed_reason(reason: &str) -> String {
    format!("needs the numerical rotation results of section 3, not available: {reason}")
}

// ---------------------------------------------------------------------------------------------
// tab:lescassini
// ---------------------------------------------------------------------------------------------

/// The Cassini states of one satellite from its regenerated orbit (appendix "The Cassini
/// states").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CassiniStatesOfBody {
    /// α of `equ:alfa2` (rad/y).
    pub alpha_rad_per_year: f64,
    /// α/Ω̇ (negative: retrograde node).
    pub precession_ratio: f64,
    /// The critical ratio (sin^{2/3} I + cos^{2/3} I)^{3/2}, with the sign of α/Ω̇ as printed.
    pub critical_ratio_signed: f64,
    /// The four roots of `equ:csavant` (rad, in [−π, π)).
    pub states: CassiniStates,
    /// Cassini state 1 of Henrard & Schwanen 2004, `equ:oblikhs` (rad).
    pub state1_hs2004_rad: f64,
    /// The small-angle forms of states 1–4 (rad).
    pub small_angle_rad: [f64; 4],
}

impl CassiniStatesOfBody {
    /// State 3 in degrees, mapped into [0°, 360°) as printed (near 180°).
    pub fn state3_deg(&self) -> f64 {
        self.states.state3_rad.rem_euclid(2.0 * PI) * DEG_PER_RAD
    }
}

/// Cassini states of one body: α from `equ:alfa2` with the regenerated n and the (J2 + 2 C22)/(C/MR²)
/// of `tab:param`, α/Ω̇ with the regenerated node rate, the roots of `equ:csavant` at the
/// regenerated inclination, and `equ:oblikhs` beside.
pub fn cassini_states_of(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
) -> Result<CassiniStatesOfBody, ValidationError> {
    let sat = params.satellite(body);
    let k = model_c_minus_a_over_c(params, body)?;
    let alpha = precession_constant_synchronous(orbit.mean_motion_rad_per_year, k)?;
    let ratio = precession_ratio(alpha, orbit.node_rate_rad_per_year)?;
    let critical = critical_precession_ratio(orbit.inclination_rad)?;
    let states = cassini_states(ratio, orbit.inclination_rad)?;
    let hs = cassini_state1_hs2004(
        orbit.mean_motion_rad_per_year,
        orbit.node_rate_rad_per_year,
        orbit.inclination_rad,
        sat.j2,
        sat.c22,
        sat.c_over_mr2,
    )?;
    Ok(CassiniStatesOfBody {
        alpha_rad_per_year: alpha,
        precession_ratio: ratio,
        critical_ratio_signed: critical * ratio.signum(),
        states,
        state1_hs2004_rad: hs,
        small_angle_rad: cassini_states_small_angle(ratio, orbit.inclination_rad)?,
    })
}

/// How far our α (equ:alfa2) may sit from the paper's: the paper's α is slightly larger than
/// equ:alfa2 gives with any mean motion it prints; the mean motions it prints span 3302.8 to
/// 3305.2 rad/y (tab:meanmotion), and the moments of tab:param are printed to three digits
/// (half a unit of the third digit of C/MR² = 0.470 is 0.1 %): 0.3 % in all.
pub const ALPHA_REACH: f64 = 3e-3;

/// How far a quantity ∝ I may sit from the paper's: our I at J2000 is fitted to the ζ series
/// (text:drift) and its slope differs from the paper's by up to 7 % per century, i.e. 0.3 %
/// of I over the half span; 0.5 % in all.
pub const INCLINATION_REACH: f64 = 5e-3;

/// How far a quantity ∝ e may sit from the paper's: e is fitted to the z series through the
/// initial state (text:drift); its slope differs from the paper's by 1.3 % per century, i.e.
/// 0.2 % of e over the half span, and the fit's choice of cost moves it further (ephemeris::fit);
/// 0.5 % in all.
pub const ECCENTRICITY_REACH: f64 = 5e-3;

/// How far our numerical free periods may sit from the paper's (tab:freqlib): the free
/// periods follow from the moments of tab:param, printed to three digits (0.1 % each), and
/// from the mean orbit: 0.5 %.
pub const NUMERICAL_FREE_PERIOD_REACH: f64 = 5e-3;

/// How far our own linearisation (rotation::linear) may sit from Henrard & Schwanen's series
/// expansion, which it does not reproduce term by term: the terms of order e² and I² that the
/// expansion truncates, and the averaging over the argument of latitude, ≈ 3 %.
pub const HS_LINEARISATION_REACH: f64 = 3e-2;

/// The artifact `tab:lescassini`: the Cassini states of both satellites, and the numerical mean
/// obliquities beside (owed when the rotation results are not available).
pub fn cassini_states_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Artifact, ValidationError> {
    let mut art = Artifact::new(
        "tab:lescassini",
        "Theoretical Cassini states and numerical mean obliquities",
        Section::Validations,
    );
    let mut results = vec![];
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let c = cassini_states_of(params, body, orbit)?;
        let name = body.name();
        let key = |row: &str| format!("tab:lescassini/{row}/{name}");
        let i_arcmin = orbit.inclination_rad * ARCMIN_PER_RAD;
        let alpha_reason = format!(
            "α = (3/2) n (J2 + 2C22)/(C/MR²) (equ:alfa2) with our n = {:.4} rad/y (proper mode λ) and tab:param; the paper's α is slightly larger than this formula gives with any mean motion the paper prints (the n it used for α is not identified).",
            orbit.mean_motion_rad_per_year
        );
        let inclination_reason = format!(
            "ε1 ≈ sin I/(|α/Ω̇| − cos I) and the critical ratio depend on I: our I at J2000 from the drift fit of section 2 is {i_arcmin:.4} arcmin (compare text:drift/{name}:I/value_at_J2000); with the paper's own α/Ω̇ and I as inputs the same root finder gives the printed digits (tests/validations.rs)."
        );
        // States 2 and 4 move by ≈ δ(1/|α/Ω̇|) rad = ALPHA_REACH/|α/Ω̇| rad when α moves by
        // ALPHA_REACH, relative to their ≈ 90° distance from 0.
        let far_states_reach = ALPHA_REACH / c.precession_ratio.abs() / std::f64::consts::FRAC_PI_2;
        let far_states_reason = "States 2 and 4 sit at ∓90° ± (1/|α/Ω̇|) rad: the α row's small difference moves them by a few 1e-4 degrees, at the printed last digit; with the paper's α/Ω̇ and I as inputs the same root finder gives the printed digits (tests/validations.rs).";
        art.push(
            RegeneratedValue::new(key("alpha"), c.alpha_rad_per_year, "y^-1")
                .because(ALPHA_REACH, alpha_reason.clone()),
        );
        art.push(
            RegeneratedValue::new(key("alpha_over_Omegadot"), c.precession_ratio, "1")
                .because(ALPHA_REACH, alpha_reason),
        );
        art.push(
            RegeneratedValue::new(key("alpha_over_Omegadot_crit"), c.critical_ratio_signed, "1")
                .because(INCLINATION_REACH, inclination_reason.clone()),
        );
        let state1 = c.states.state1_rad.ok_or(AnalyticError::Numerical {
            routine: "cassini_states_artifact",
            reason: format!("{name}: |α/Ω̇| below the critical ratio, no Cassini state 1"),
        })?;
        let state4 = c.states.state4_rad.ok_or(AnalyticError::Numerical {
            routine: "cassini_states_artifact",
            reason: format!("{name}: |α/Ω̇| below the critical ratio, no Cassini state 4"),
        })?;
        art.push(
            RegeneratedValue::new(key("Cassini State 1"), state1 * ARCSEC_PER_RAD, "arcsec")
                .because(INCLINATION_REACH, inclination_reason),
        );
        art.push(
            RegeneratedValue::new(key("Cassini State 2"), c.states.state2_rad * DEG_PER_RAD, "deg")
                .because(far_states_reach, far_states_reason),
        );
        art.push(
            RegeneratedValue::new(key("Cassini State 3"), c.state3_deg(), "deg")
                .because(far_states_reach, far_states_reason),
        );
        art.push(
            RegeneratedValue::new(key("Cassini State 4"), state4 * DEG_PER_RAD, "deg")
                .because(far_states_reach, far_states_reason),
        );
        match numerical_of(numerical, body) {
            Some(r) => {
                art.push(RegeneratedValue::new(
                    key("Numerical simulations"),
                    r.mean_obliquity_arcsec,
                    "arcsec",
                ));
            }
            None => {
                art.owe(
                    key("Numerical simulations"),
                    numerical_owed_reason(numerical.err().unwrap_or_default()),
                );
            }
        }
        results.push((
            c,
            state1,
            state4,
            numerical_of(numerical, body).map(|r| r.mean_obliquity_arcsec),
        ));
    }
    let row =
        |label: &str, f: &dyn Fn(usize) -> String| -> Vec<String> { vec![label.to_string(), f(0), f(1)] };
    let rows = vec![
        row("α (rad/y), equ:alfa2", &|b| {
            cell(results[b].0.alpha_rad_per_year, 2)
        }),
        row("α/Ω̇", &|b| cell(results[b].0.precession_ratio, 3)),
        row("(α/Ω̇)_crit", &|b| cell(results[b].0.critical_ratio_signed, 4)),
        row("Cassini State 1 (arcsec), root of equ:csavant", &|b| {
            cell(results[b].1 * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 1 (arcsec), equ:oblikhs (HS 2004)", &|b| {
            cell(results[b].0.state1_hs2004_rad * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 1 (arcsec), small-angle form", &|b| {
            cell(results[b].0.small_angle_rad[0] * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 2 (deg)", &|b| {
            cell(results[b].0.states.state2_rad * DEG_PER_RAD, 4)
        }),
        row("Cassini State 3 (deg)", &|b| cell(results[b].0.state3_deg(), 4)),
        row("Cassini State 4 (deg)", &|b| cell(results[b].2 * DEG_PER_RAD, 4)),
        row("Numerical simulations (arcsec)", &|b| {
            results[b].3.map_or("owed".into(), |v| cell(v, 3))
        }),
        row("input: n (rad/y)", &|b| {
            cell(orbits.bodies[b].mean_motion_rad_per_year, 4)
        }),
        row("input: Ω̇ (rad/y)", &|b| {
            cell(orbits.bodies[b].node_rate_rad_per_year, 4)
        }),
        row("input: I at J2000 (arcmin)", &|b| {
            cell(orbits.bodies[b].inclination_rad * ARCMIN_PER_RAD, 4)
        }),
    ];
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "Janus".into(), "Epimetheus".into()],
        rows,
    });
    art.note(
        "Inputs: n is the frequency of the proper mode λ, Ω̇ the proper node rate of each body, I the inclination at J2000 \
         of the drift fit (all regenerated in section 2); (J2 + 2C22)/(C/MR²) from tab:param. The states are the roots of \
         equ:csavant found by bracketing and bisection; state 3 is shown in [0°, 360°).",
    );
    art.note(
        "Finding: with n = the λ frequency, α comes out about 0.15 % (Janus) and 0.12 % (Epimetheus) below the printed α; \
         the two ratios differ, so no single mean motion explains both, and the printed (J2, C22, C/MR²) are exactly those \
         derived from the moments. The convention behind the printed α is not identified; α/Ω̇ inherits the difference.",
    );
    Ok(art)
}

// ---------------------------------------------------------------------------------------------
// tab:companafrek
// ---------------------------------------------------------------------------------------------

/// Steps per forcing period of the RK4 monodromy integration of the Floquet analysis (its
/// periods change by less than 1e-8 between 500 and 1000 steps, see `rotation::linear`).
pub const FLOQUET_STEPS_PER_PERIOD: usize = 600;

/// The free periods of one satellite (days), analytical and linearised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreePeriodsOfBody {
    /// T_u = 2π/ω_u with ω_u of `equ:omegu` ("Analytical 1").
    pub t_u_equ_omegu_days: f64,
    /// T_v of `equ:tv` with α of `equ:alfa2` ("Analytical 1").
    pub t_v_equ_tv_days: f64,
    /// T_v of `equ:tv2` with the analytical Cassini state 1 as ε0 (equal to `equ:tv` at small
    /// angles; shown beside "Analytical 2").
    pub t_v_equ_tv2_cassini_days: f64,
    /// T_v of `equ:tv2` with the numerical mean obliquity as ε0 ("Analytical 2"), when available.
    pub t_v_equ_tv2_numerical_days: Option<f64>,
    /// T_u, T_v, T_w of the averaged linearised 3-degree-of-freedom model ("HS 2004").
    pub linear_averaged_days: [f64; 3],
    /// T_u, T_v, T_w of the Floquet analysis of the same model on the exact circular orbit.
    pub linear_floquet_days: [f64; 3],
    /// T_u, T_v, T_w of the numerical rotation runs ("Numerical"), when available.
    pub numerical_days: Option<[f64; 3]>,
}

/// The free periods of one body: `equ:omegu` with the (B − A)/C of `tab:param`, `equ:tv` and
/// `equ:tv2`, and the linearised model of [`crate::rotation::linear`] on the circular orbit of
/// the regenerated n, Ω̇ and I.
pub fn free_periods_of(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    numerical: Option<&BodyRotationSummary>,
) -> Result<FreePeriodsOfBody, ValidationError> {
    let sat = params.satellite(body);
    let n = orbit.mean_motion_rad_per_year;
    let omega_u = free_longitudinal_frequency(n, sat.b_minus_a_over_c())?;
    let cassini = cassini_states_of(params, body, orbit)?;
    let t_v = free_obliquity_period_days(
        cassini.alpha_rad_per_year,
        orbit.node_rate_rad_per_year,
        orbit.inclination_rad,
    )?;
    let state1 = cassini.states.state1_rad.unwrap_or(cassini.small_angle_rad[0]);
    let t_v2_cassini = free_obliquity_period_from_obliquity_days(
        state1,
        orbit.node_rate_rad_per_year,
        orbit.inclination_rad,
    )?;
    let t_v2_numerical = numerical
        .map(|r| {
            free_obliquity_period_from_obliquity_days(
                r.mean_obliquity_arcsec / ARCSEC_PER_RAD,
                orbit.node_rate_rad_per_year,
                orbit.inclination_rad,
            )
        })
        .transpose()?;
    let (averaged, floquet) = free_librations_of(
        params,
        body,
        n,
        orbit.node_rate_rad_per_year,
        orbit.inclination_rad,
        FLOQUET_STEPS_PER_PERIOD,
    )
    .map_err(|source| ValidationError::Linear {
        body: body.name(),
        source,
    })?;
    Ok(FreePeriodsOfBody {
        t_u_equ_omegu_days: period_days(omega_u)?,
        t_v_equ_tv_days: t_v,
        t_v_equ_tv2_cassini_days: t_v2_cassini,
        t_v_equ_tv2_numerical_days: t_v2_numerical,
        linear_averaged_days: averaged.modes.periods_days,
        linear_floquet_days: floquet.modes.periods_days,
        numerical_days: numerical.map(|r| r.free_periods_days),
    })
}

/// The artifact `tab:companafrek`: Numerical (section 3), HS 2004 (linearised averaged model),
/// Analytical 1 (`equ:omegu`, `equ:tv`) and Analytical 2 (`equ:tv2` with the numerical
/// obliquity), for both bodies; the Floquet periods of the linearised model are shown beside.
pub fn free_periods_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Artifact, ValidationError> {
    let mut art = Artifact::new(
        "tab:companafrek",
        "Free periods: numerical and analytical",
        Section::Validations,
    );
    let mut rows = vec![];
    let hs_reason = "The HS 2004 column is regenerated from our own linearisation (rotation::linear): the full Hamiltonian equ:Htotal on a circular orbit of the regenerated n, Ω̇ and I, averaged over the argument of latitude, with Saturn's J2 in the tidal strength; Henrard & Schwanen's series expansion is not reproduced term by term.";
    for body in Body::BOTH {
        let name = body.name();
        let orbit = orbits.body(body);
        let p = free_periods_of(params, body, orbit, numerical_of(numerical, body))?;
        let key = |row: &str, column: &str| format!("tab:companafrek/{name}:{row}/{column}");
        art.push(RegeneratedValue::new(
            key("T_u", "Analytical 1"),
            p.t_u_equ_omegu_days,
            "d",
        ));
        art.push(
            RegeneratedValue::new(key("T_v", "Analytical 1"), p.t_v_equ_tv_days, "d").because(ALPHA_REACH, format!(
                "T_v = 2π/(α + Ω̇ cos I) (equ:tv): α carries the small difference of tab:lescassini (our α = {:.2} rad/y).",
                cassini_states_of(params, body, orbit)?.alpha_rad_per_year
            )),
        );
        for (m, row) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
            art.push(
                RegeneratedValue::new(key(row, "HS 2004"), p.linear_averaged_days[m], "d")
                    .because(HS_LINEARISATION_REACH, hs_reason),
            );
        }
        match (p.numerical_days, p.t_v_equ_tv2_numerical_days) {
            (Some(days), Some(t_v2)) => {
                for (m, row) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
                    art.push(RegeneratedValue::new(key(row, "Numerical"), days[m], "d"));
                }
                art.push(RegeneratedValue::new(key("T_v", "Analytical 2"), t_v2, "d"));
            }
            _ => {
                let reason = numerical_owed_reason(numerical.err().unwrap_or_default());
                for row in ["T_u", "T_v", "T_w"] {
                    art.owe(key(row, "Numerical"), reason.clone());
                }
                art.owe(
                    key("T_v", "Analytical 2"),
                    format!("equ:tv2 with the numerical mean obliquity: {reason}"),
                );
            }
        }
        let owed = || "owed".to_string();
        let num = |m: usize| p.numerical_days.map_or_else(owed, |d| cell(d[m], 5));
        rows.push(vec![
            format!("{name} T_u"),
            num(0),
            cell(p.linear_averaged_days[0], 5),
            cell(p.t_u_equ_omegu_days, 5),
            "-".into(),
            cell(p.linear_floquet_days[0], 5),
        ]);
        rows.push(vec![
            format!("{name} T_v"),
            num(1),
            cell(p.linear_averaged_days[1], 5),
            cell(p.t_v_equ_tv_days, 5),
            p.t_v_equ_tv2_numerical_days.map_or_else(owed, |t| cell(t, 5)),
            cell(p.linear_floquet_days[1], 5),
        ]);
        rows.push(vec![
            format!("{name} T_w"),
            num(2),
            cell(p.linear_averaged_days[2], 5),
            "-".into(),
            "-".into(),
            cell(p.linear_floquet_days[2], 5),
        ]);
        rows.push(vec![
            format!("{name} T_v, equ:tv2 with the analytical Cassini state 1"),
            "-".into(),
            "-".into(),
            "-".into(),
            cell(p.t_v_equ_tv2_cassini_days, 5),
            "-".into(),
        ]);
    }
    art.table = Some(TableRows {
        header: [
            "period (d)",
            "Numerical",
            "HS 2004 (linearised, averaged)",
            "Analytical 1",
            "Analytical 2",
            "Floquet (beyond the paper)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    art.note(
        "Analytical 1: T_u = 2π/ω_u with ω_u = n √(3(B − A)/C) (equ:omegu, (B − A)/C of tab:param) and T_v = 2π/(α + Ω̇ cos I) \
         (equ:tv, α of equ:alfa2); Analytical 2: T_v = −2π ε0/(Ω̇ sin I) (equ:tv2) with ε0 the numerical mean obliquity. \
         n, Ω̇ and I are those regenerated in section 2.",
    );
    art.note(format!(
        "HS 2004 column: {hs_reason} Its T_u is equ:omegu shortened by about 0.13 %: with Saturn's J2 the orbit of mean motion n \
         has a slightly larger radius but a stronger tidal field, G M♄ (1 + (5/2) J2 (R♄/a)²)/a³ ≈ n² (1 + J2 (R♄/a)²). \
         The last column is the Floquet analysis of the same circular orbit without averaging: on an inclined orbit the \
         Hamiltonian keeps a modulation at twice the argument of latitude, which lengthens T_v and T_w by 9–22 % but leaves \
         T_u unchanged to 1e-6. The numerical runs of section 3 follow the unaveraged dynamics, so their T_v and T_w are to be \
         compared with the Floquet periods; most of the gap between the printed HS 2004 and Numerical columns is this averaging."
    ));
    art.note(
        "Where our linearisation and the printed HS 2004 column part (rows below): our T_u and T_v come out about 0.5 % longer \
         for both bodies, a common factor such as a different mean motion or time scale in the printed computation would give \
         (not identified; Henrard & Schwanen's expansion is not available here to check), and T_w about 0.8 % (Janus) and \
         2.3 % (Epimetheus) longer, a difference whose origin is not identified either. The linearisation itself is checked \
         against equ:omegu and equ:tv in the limit I → 0 and against full-model runs (rotation::linear, tests/rotation_runs.rs).",
    );
    Ok(art)
}

// ---------------------------------------------------------------------------------------------
// tab:compamplibra
// ---------------------------------------------------------------------------------------------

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
    /// The numerical amplitudes ("Numerical"): γ = −(mean of the two spans' |γ|), ψ = −max |ψ|.
    pub gamma_numerical_rad: Option<f64>,
    pub psi_numerical_rad: Option<f64>,
}

/// γ and ψ of `equ:libfor`, `equ:libtid` for a given free frequency.
fn librations_for(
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
        gamma_numerical_rad: numerical.map(numerical_gamma_rad),
        psi_numerical_rad: numerical.map(|r| -r.tidal_libration_max_deg.abs() / DEG_PER_RAD),
    })
}

/// The signed numerical γ: minus the mean of the two spans' amplitudes (both satellites librate
/// below the secondary resonance, where `equ:libfor` is negative; the runs give magnitudes).
pub fn numerical_gamma_rad(r: &BodyRotationSummary) -> f64 {
    -0.5 * (r.physical_libration_amplitude_deg[0].abs() + r.physical_libration_amplitude_deg[1].abs())
        / DEG_PER_RAD
}

/// The artifact `tab:compamplibra`.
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
        let name = body.name();
        let orbit = orbits.body(body);
        let numerical_body = numerical_of(numerical, body);
        let l = libration_amplitudes_of(params, body, orbit, numerical_body)?;
        let key = |row: &str, column: &str| format!("tab:compamplibra/{name}:{row}/{column}");
        let mut e_reason = format!(
            "γ and ψ are proportional to e: our e at J2000 from the drift fit of section 2 is {:.5e} (compare text:drift/{name}:e/value_at_J2000, which the paper used).",
            orbit.eccentricity
        );
        let mut e_reach = ECCENTRICITY_REACH;
        if body == Body::Epimetheus {
            e_reach += 0.4e-2;
            e_reason.push_str(
                " Besides, the printed Analytical 2 of Epimetheus corresponds to ω_u = 2π/T_u with the printed Analytical 1 T_u of \
                 tab:companafrek, not to equ:omegu with the tab:param moments used here (which gives a T_u 0.02 % shorter and, so \
                 close to the resonance, a |γ| about 0.4 % larger).",
            );
        }
        art.push(
            RegeneratedValue::new(
                key("gamma", "Analytical 2"),
                l.gamma_equ_omegu_rad * DEG_PER_RAD,
                "deg",
            )
            .because(e_reach, e_reason.clone()),
        );
        art.push(
            RegeneratedValue::new(
                key("psi", "Analytical 2"),
                l.psi_equ_omegu_rad * DEG_PER_RAD,
                "deg",
            )
            .because(e_reach, e_reason.clone()),
        );
        let sensitivity = format!(
            "Near the secondary resonance a {:.2} % change of T_u changes γ by {:.2} %.",
            100.0 * FREE_PERIOD_PERTURBATION,
            100.0 * l.gamma_relative_change_per_period_perturbation.abs()
        );
        match (
            l.gamma_numerical_t_u_rad,
            l.psi_numerical_t_u_rad,
            l.gamma_numerical_rad,
            l.psi_numerical_rad,
        ) {
            (Some(g1), Some(p1), Some(gn), Some(pn)) => {
                let t_u_days = numerical_body.map_or(f64::NAN, |r| r.free_periods_days[0]);
                // The deviation T_u's own reach carries through the resonance factor, plus e's.
                let t_u_reach = l.gamma_relative_change_per_period_perturbation.abs()
                    / FREE_PERIOD_PERTURBATION
                    * NUMERICAL_FREE_PERIOD_REACH
                    + e_reach;
                let reason = format!(
                    "Analytical 1 uses our numerical T_u, {t_u_days:.5} d (compare tab:companafrek/{name}:T_u/Numerical). {sensitivity} {e_reason}"
                );
                art.push(
                    RegeneratedValue::new(key("gamma", "Analytical 1"), g1 * DEG_PER_RAD, "deg")
                        .because(t_u_reach, reason.clone()),
                );
                art.push(
                    RegeneratedValue::new(key("psi", "Analytical 1"), p1 * DEG_PER_RAD, "deg")
                        .because(t_u_reach, reason),
                );
                art.push(RegeneratedValue::new(
                    key("gamma", "Numerical"),
                    gn * DEG_PER_RAD,
                    "deg",
                ));
                art.push(RegeneratedValue::new(
                    key("psi", "Numerical"),
                    pn * DEG_PER_RAD,
                    "deg",
                ));
            }
            _ => {
                let reason = numerical_owed_reason(numerical.err().unwrap_or_default());
                for row in ["gamma", "psi"] {
                    art.owe(key(row, "Numerical"), reason.clone());
                    art.owe(
                        key(row, "Analytical 1"),
                        format!("equ:libfor / equ:libtid with the numerical T_u: {reason}"),
                    );
                }
            }
        }
        let deg = |x: Option<f64>| x.map_or("owed".to_string(), |v| cell(v * DEG_PER_RAD, 5));
        rows.push(vec![
            format!("{name} γ (deg)"),
            deg(l.gamma_numerical_rad),
            deg(l.gamma_numerical_t_u_rad),
            cell(l.gamma_equ_omegu_rad * DEG_PER_RAD, 5),
        ]);
        rows.push(vec![
            format!("{name} ψ (deg)"),
            deg(l.psi_numerical_rad),
            deg(l.psi_numerical_t_u_rad),
            cell(l.psi_equ_omegu_rad * DEG_PER_RAD, 5),
        ]);
        rows.push(vec![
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
        ]);
        rows.push(vec![
            format!("{name}: input e at J2000"),
            "-".into(),
            "-".into(),
            format!("{:.5e}", orbit.eccentricity),
        ]);
    }
    art.table = Some(TableRows {
        header: ["", "Numerical", "Analytical 1", "Analytical 2"]
            .map(String::from)
            .to_vec(),
        rows,
    });
    art.note(
        "γ = 2e/(1 − (n/ω_u)²) (equ:libfor) and ψ = −2e/(1 − (ω_u/n)²) (equ:libtid), signed amplitudes of sin(nt + φ), with \
         our e at J2000 and n of section 2. Analytical 1: ω_u = 2π/T_u with our numerical T_u; Analytical 2: ω_u of equ:omegu \
         with (B − A)/C of tab:param. Numerical: minus the mean of the two spans' |γ| (tab:forlongi) and minus the largest |ψ| (tab:err).",
    );
    art.note(
        "Epimetheus is close to the 1:1 secondary resonance ω_u = n ((B − A)/C = 1/3), so its γ is hypersensitive to T_u \
         (see the sensitivity row): the Analytical 1 cell depends on the numerical T_u to 0.03 % and on e linearly. \
         With the paper's own printed T_u and e as inputs the same formulas reproduce its Analytical 1 column to the printed \
         digits (tests/validations.rs); the Epimetheus Analytical 2 cell as printed corresponds to ω_u = 2π/T_u with the \
         printed Analytical 1 T_u of tab:companafrek rather than to equ:omegu with the tab:param moments.",
    );
    Ok(art)
}

/// All artifacts of section 3.5: `tab:lescassini`, `tab:companafrek`, `tab:compamplibra`.
pub fn validation_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Vec<Artifact>, ValidationError> {
    Ok(vec![
        cassini_states_artifact(params, orbits, numerical)?,
        free_periods_artifact(params, orbits, numerical)?,
        libration_amplitudes_artifact(params, orbits, numerical)?,
    ])
}

/// Placeholder artifacts that owe every value of the given (label, title) pairs with one
/// reason, for a stage whose inputs (e.g. the orbital summary of section 2) are not available.
pub fn owed_artifacts(labels: &[(&str, &str)], section: Section, reason: &str) -> Vec<Artifact> {
    labels
        .iter()
        .map(|(label, title)| {
            let mut art = Artifact::new(*label, *title, section);
            art.owe(format!("{label}/"), reason);
            art
        })
        .collect()
}

/// The labels and titles of the section-3.5 artifacts, as [`validation_artifacts`] produces them.
pub const VALIDATION_LABELS: [(&str, &str); 3] = [
    (
        "tab:lescassini",
        "Theoretical Cassini states and numerical mean obliquities",
    ),
    ("tab:companafrek", "Free periods: numerical and analytical"),
    (
        "tab:compamplibra",
        "Longitudinal librations: numerical and analytical",
    ),
];
