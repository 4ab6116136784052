//! `tab:lescassini`: the Cassini states of both satellites from their regenerated orbits (α of
//! `equ:alfa2`, α/Ω̇, the critical ratio, the four roots of `equ:csavant`, beside `equ:oblikhs`
//! and the mean obliquities of the numerical runs).

use super::*;
use crate::units::Unit;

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
    let label = art.label.clone();
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let c = cassini_states_of(params, body, orbit)?;
        let name = body.name();
        let key = |row: &str| label.key(row, name);
        let i_arcmin = orbit.inclination_rad * ARCMIN_PER_RAD;
        let alpha_reason = format!(
            "α = (3/2) n (J2 + 2C22)/(C/MR²) (equ:alfa2) with our n = {:.4} rad/y (proper mode λ) and tab:param; the paper's α is slightly larger than this formula gives with any mean motion the paper prints (the n it used for α is not identified).",
            orbit.mean_motion_rad_per_year
        );
        let inclination_reason = format!(
            "ε1 ≈ sin I/(|α/Ω̇| − cos I) and the critical ratio depend on I: our I at J2000 from the drift fit of section 2 is {i_arcmin:.4} arcmin (compare text:drift/{name}:I/value_at_J2000); with the paper's own α/Ω̇ and I as inputs the same root finder gives the printed digits (tests/validations.rs)."
        );
        let far_states_reason = "States 2 and 4 sit at ∓90° ± (1/|α/Ω̇|) rad: the α row's small difference moves them by a few 1e-4 degrees, at the printed last digit; with the paper's α/Ω̇ and I as inputs the same root finder gives the printed digits (tests/validations.rs).";
        art.push(
            RegeneratedValue::new(key("alpha"), c.alpha_rad_per_year, Unit::PerYear)
                .noting(alpha_reason.clone()),
        );
        art.push(
            RegeneratedValue::new(key("alpha_over_Omegadot"), c.precession_ratio, Unit::One)
                .noting(alpha_reason),
        );
        art.push(
            RegeneratedValue::new(
                key("alpha_over_Omegadot_crit"),
                c.critical_ratio_signed,
                Unit::One,
            )
            .noting(inclination_reason.clone()),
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
            RegeneratedValue::new(key("Cassini State 1"), state1 * ARCSEC_PER_RAD, Unit::Arcsec)
                .noting(inclination_reason),
        );
        art.push(
            RegeneratedValue::new(
                key("Cassini State 2"),
                c.states.state2_rad * DEG_PER_RAD,
                Unit::Deg,
            )
            .noting(far_states_reason),
        );
        art.push(
            RegeneratedValue::new(key("Cassini State 3"), c.state3_deg(), Unit::Deg)
                .noting(far_states_reason),
        );
        art.push(
            RegeneratedValue::new(key("Cassini State 4"), state4 * DEG_PER_RAD, Unit::Deg)
                .noting(far_states_reason),
        );
        match numerical_of(numerical, body) {
            Some(r) => {
                art.push(RegeneratedValue::new(
                    key("Numerical simulations"),
                    r.mean_obliquity_arcsec,
                    Unit::Arcsec,
                ));
            }
            None => {
                art.owe(key("Numerical simulations"), numerical_owed_reason(numerical));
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
