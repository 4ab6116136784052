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
/// obliquities beside (owed when the rotation results are not available). Per body: the states
/// computed, then their values; then the table of both columns and the notes.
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
    let mut columns = vec![];
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let column = CassiniColumn::of(params, body, orbit, numerical)?;
        push_cassini_values(&mut art, body, orbit, &column, numerical);
        columns.push(column);
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "Janus".into(), "Epimetheus".into()],
        rows: cassini_rows(&columns, orbits),
    });
    add_cassini_notes(&mut art);
    Ok(art)
}

/// One body's column of `tab:lescassini`.
struct CassiniColumn {
    states: CassiniStatesOfBody,
    /// States 1 and 4 (rad), which exist above the critical ratio.
    state1_rad: f64,
    state4_rad: f64,
    /// The mean obliquity of the numerical runs (arcsec), when available.
    numerical_arcsec: Option<f64>,
}

impl CassiniColumn {
    fn of(
        params: &Parameters,
        body: Body,
        orbit: &BodyOrbitInputs,
        numerical: NumericalRotation,
    ) -> Result<Self, ValidationError> {
        let states = cassini_states_of(params, body, orbit)?;
        let name = body.name();
        let missing = |state: u8| AnalyticError::Numerical {
            routine: "cassini_states_artifact",
            reason: format!("{name}: |α/Ω̇| below the critical ratio, no Cassini state {state}"),
        };
        Ok(CassiniColumn {
            state1_rad: states.states.state1_rad.ok_or_else(|| missing(1))?,
            state4_rad: states.states.state4_rad.ok_or_else(|| missing(4))?,
            states,
            numerical_arcsec: numerical_of(numerical, body).map(|r| r.mean_obliquity_arcsec),
        })
    }
}

/// The values of one body, each with its remark: α and α/Ω̇ (they follow n), the critical ratio
/// and state 1 (they follow I), states 2–4 (far from the pole, moved at the last digit), and the
/// numerical mean obliquity or its reason owed.
fn push_cassini_values(
    art: &mut Artifact,
    body: Body,
    orbit: &BodyOrbitInputs,
    column: &CassiniColumn,
    numerical: NumericalRotation,
) {
    let name = body.name();
    let label = art.label.clone();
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
    let c = &column.states;
    let values = [
        RegeneratedValue::new(key("alpha"), c.alpha_rad_per_year, Unit::PerYear).noting(alpha_reason.clone()),
        RegeneratedValue::new(key("alpha_over_Omegadot"), c.precession_ratio, Unit::One).noting(alpha_reason),
        RegeneratedValue::new(
            key("alpha_over_Omegadot_crit"),
            c.critical_ratio_signed,
            Unit::One,
        )
        .noting(inclination_reason.clone()),
        RegeneratedValue::new(
            key("Cassini State 1"),
            column.state1_rad * ARCSEC_PER_RAD,
            Unit::Arcsec,
        )
        .noting(inclination_reason),
        RegeneratedValue::new(
            key("Cassini State 2"),
            c.states.state2_rad * DEG_PER_RAD,
            Unit::Deg,
        )
        .noting(far_states_reason),
        RegeneratedValue::new(key("Cassini State 3"), c.state3_deg(), Unit::Deg).noting(far_states_reason),
        RegeneratedValue::new(key("Cassini State 4"), column.state4_rad * DEG_PER_RAD, Unit::Deg)
            .noting(far_states_reason),
    ];
    art.values.extend(values);
    match column.numerical_arcsec {
        Some(obliquity_arcsec) => {
            art.push(RegeneratedValue::new(
                key("Numerical simulations"),
                obliquity_arcsec,
                Unit::Arcsec,
            ));
        }
        None => {
            art.owe(key("Numerical simulations"), numerical_owed_reason(numerical));
        }
    }
}

/// The display rows of `tab:lescassini`: one cell per body's column, then the orbital inputs.
fn cassini_rows(columns: &[CassiniColumn], orbits: &OrbitInputs) -> Vec<Vec<String>> {
    let row = |label: &str, f: &dyn Fn(&CassiniColumn) -> String| -> Vec<String> {
        let mut row = vec![label.to_string()];
        row.extend(columns.iter().map(f));
        row
    };
    let input = |label: &str, f: &dyn Fn(&BodyOrbitInputs) -> String| -> Vec<String> {
        let mut row = vec![label.to_string()];
        row.extend(orbits.bodies.iter().map(f));
        row
    };
    vec![
        row("α (rad/y), equ:alfa2", &|c| cell(c.states.alpha_rad_per_year, 2)),
        row("α/Ω̇", &|c| cell(c.states.precession_ratio, 3)),
        row("(α/Ω̇)_crit", &|c| cell(c.states.critical_ratio_signed, 4)),
        row("Cassini State 1 (arcsec), root of equ:csavant", &|c| {
            cell(c.state1_rad * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 1 (arcsec), equ:oblikhs (HS 2004)", &|c| {
            cell(c.states.state1_hs2004_rad * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 1 (arcsec), small-angle form", &|c| {
            cell(c.states.small_angle_rad[0] * ARCSEC_PER_RAD, 4)
        }),
        row("Cassini State 2 (deg)", &|c| {
            cell(c.states.states.state2_rad * DEG_PER_RAD, 4)
        }),
        row("Cassini State 3 (deg)", &|c| cell(c.states.state3_deg(), 4)),
        row("Cassini State 4 (deg)", &|c| cell(c.state4_rad * DEG_PER_RAD, 4)),
        row("Numerical simulations (arcsec)", &|c| {
            c.numerical_arcsec.map_or("owed".into(), |v| cell(v, 3))
        }),
        input("input: n (rad/y)", &|o| cell(o.mean_motion_rad_per_year, 4)),
        input("input: Ω̇ (rad/y)", &|o| cell(o.node_rate_rad_per_year, 4)),
        input("input: I at J2000 (arcmin)", &|o| {
            cell(o.inclination_rad * ARCMIN_PER_RAD, 4)
        }),
    ]
}

/// The notes of `tab:lescassini`: the inputs and the root finding, and what is found of α.
fn add_cassini_notes(art: &mut Artifact) {
    art.note(
        "Inputs: n is the frequency of the proper mode λ, Ω̇ the proper node rate of each body, I the inclination at J2000 \
         of the drift fit (all regenerated in section 2); (J2 + 2C22)/(C/MR²) from tab:param. The states are the roots of \
         equ:csavant found by bracketing and bisection; state 3 is shown in [0°, 360°).",
    );
    art.note(
        "Finding: with n = the λ frequency, α comes out below the printed α for both bodies (the α rows give by how much), \
         by fractions that differ, so no single mean motion explains both, and the printed (J2, C22, C/MR²) are exactly those \
         derived from the moments. The convention behind the printed α is not identified; α/Ω̇ inherits the difference.",
    );
}

// ---------------------------------------------------------------------------------------------
