//! `tab:companafrek`: the free periods of both satellites, numerical (the runs of section 3),
//! from the linearised 3-degree-of-freedom model (the "HS 2004" column), and from `equ:omegu`,
//! `equ:tv` and `equ:tv2`.

use super::*;
use crate::units::Unit;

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
    /// Their input-rounding allowance, measured by the same runs, relative.
    pub numerical_input_rounding_rel: Option<[f64; 3]>,
    /// Their analysis-window allowance, as measured by section 3.
    pub numerical_window_rel: Option<[f64; 3]>,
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
        numerical_input_rounding_rel: numerical.map(|r| r.free_periods_input_rounding_rel),
        numerical_window_rel: numerical.map(|r| r.free_periods_window_rel),
    })
}

/// How far the rounding of the printed inputs moves the free periods of the averaged linearised
/// model, relative, for T_u, T_v, T_w: the largest change over the corners of the box of J2,
/// C22 and C/MR² each moved by half a unit of its last printed digit (tab:param), with A and B
/// following from them ([`crate::params::Satellite::at_printed_rounding_corner`]). The moments
/// enter the model only through A/C and B/C (equ:gama1, equ:gama2).
pub fn input_rounding_of_linear_periods(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
) -> Result<[f64; 3], ValidationError> {
    let periods = |p: &Parameters| {
        crate::rotation::linear::averaged_free_periods_of(
            p,
            body,
            orbit.mean_motion_rad_per_year,
            orbit.node_rate_rad_per_year,
            orbit.inclination_rad,
        )
        .map_err(|source| ValidationError::Linear {
            body: body.name(),
            source,
        })
    };
    let central = periods(params)?;
    let mut spread = [0.0_f64; 3];
    for corner in 0..crate::params::PRINTED_ROUNDING_CORNERS {
        let t = periods(&params.at_printed_rounding_corner(body, corner))?;
        for m in 0..3 {
            spread[m] = spread[m].max((t[m] / central[m] - 1.0).abs());
        }
    }
    Ok(spread)
}

/// What the HS 2004 column is here: our own linearisation, not Henrard & Schwanen's expansion.
const HS_2004_REASON: &str = "The HS 2004 column is a substitute theory: our own linearisation of the full Hamiltonian equ:Htotal on a circular orbit of the regenerated n, Ω̇ and I, averaged over the argument of latitude, with Saturn's J2 in the tidal strength. Henrard & Schwanen's series expansion is not implemented here, so a difference from their printed periods has no cause found.";

/// The artifact `tab:companafrek`: Numerical (section 3), HS 2004 (linearised averaged model),
/// Analytical 1 (`equ:omegu`, `equ:tv`) and Analytical 2 (`equ:tv2` with the numerical
/// obliquity), for both bodies; the Floquet periods of the linearised model are shown beside.
/// Per body: the periods computed, their values and their display rows; then the table and the
/// notes.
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
    let mut periods = vec![];
    for body in Body::BOTH {
        let orbit = orbits.body(body);
        let p = free_periods_of(params, body, orbit, numerical_of(numerical, body))?;
        push_analytical_and_linear_periods(&mut art, params, body, orbit, &p)?;
        push_numerical_periods(&mut art, body, &p, numerical);
        rows.extend(free_period_rows(body.name(), &p));
        periods.push(p);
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
    add_free_period_notes(&mut art, &periods);
    Ok(art)
}

/// The Analytical 1 periods of one body, and its HS 2004 periods with the input-rounding
/// allowance of the linearised model ([`input_rounding_of_linear_periods`]).
fn push_analytical_and_linear_periods(
    art: &mut Artifact,
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    p: &FreePeriodsOfBody,
) -> Result<(), ValidationError> {
    let label = art.label.clone();
    let key = |row: &str, column: &str| label.qualified_key(body.name(), row, column);
    art.push(RegeneratedValue::new(
        key("T_u", "Analytical 1"),
        p.t_u_equ_omegu_days,
        Unit::Day,
    ));
    art.push(
        RegeneratedValue::new(key("T_v", "Analytical 1"), p.t_v_equ_tv_days, Unit::Day).noting(format!(
            "T_v = 2π/(α + Ω̇ cos I) (equ:tv): α carries the small difference of tab:lescassini (our α = {:.2} rad/y).",
            cassini_states_of(params, body, orbit)?.alpha_rad_per_year
        )),
    );
    let rounding = input_rounding_of_linear_periods(params, body, orbit)?;
    for (m, row) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
        art.push(
            RegeneratedValue::new(key(row, "HS 2004"), p.linear_averaged_days[m], Unit::Day)
                .noting(HS_2004_REASON)
                .with_input_rounding(rounding[m]),
        );
    }
    Ok(())
}

/// The Numerical periods of one body with the input-rounding allowance the runs measured, and
/// its Analytical 2 T_v; owed with the reason when the runs are not available.
fn push_numerical_periods(
    art: &mut Artifact,
    body: Body,
    p: &FreePeriodsOfBody,
    numerical: NumericalRotation,
) {
    let label = art.label.clone();
    let key = |row: &str, column: &str| label.qualified_key(body.name(), row, column);
    match (p.numerical_days, p.t_v_equ_tv2_numerical_days) {
        (Some(days), Some(t_v2)) => {
            let rounding = p.numerical_input_rounding_rel.unwrap_or_default();
            let window = p.numerical_window_rel.unwrap_or_default();
            for (m, row) in ["T_u", "T_v", "T_w"].into_iter().enumerate() {
                art.push(
                    RegeneratedValue::new(key(row, "Numerical"), days[m], Unit::Day)
                        .with_input_rounding(rounding[m])
                        .with_analysis_window(window[m]),
                );
            }
            art.push(RegeneratedValue::new(key("T_v", "Analytical 2"), t_v2, Unit::Day));
        }
        _ => {
            let reason = numerical_owed_reason(numerical);
            for row in ["T_u", "T_v", "T_w"] {
                art.owe(key(row, "Numerical"), reason.clone());
            }
            art.owe(
                key("T_v", "Analytical 2"),
                format!("equ:tv2 with the numerical mean obliquity: {reason}"),
            );
        }
    }
}

/// The display rows of one body: T_u, T_v and T_w in every column, then T_v of `equ:tv2` with
/// the analytical Cassini state 1.
fn free_period_rows(name: &str, p: &FreePeriodsOfBody) -> Vec<Vec<String>> {
    let owed = || "owed".to_string();
    let num = |m: usize| p.numerical_days.map_or_else(owed, |d| cell(d[m], 5));
    vec![
        vec![
            format!("{name} T_u"),
            num(0),
            cell(p.linear_averaged_days[0], 5),
            cell(p.t_u_equ_omegu_days, 5),
            "-".into(),
            cell(p.linear_floquet_days[0], 5),
        ],
        vec![
            format!("{name} T_v"),
            num(1),
            cell(p.linear_averaged_days[1], 5),
            cell(p.t_v_equ_tv_days, 5),
            p.t_v_equ_tv2_numerical_days.map_or_else(owed, |t| cell(t, 5)),
            cell(p.linear_floquet_days[1], 5),
        ],
        vec![
            format!("{name} T_w"),
            num(2),
            cell(p.linear_averaged_days[2], 5),
            "-".into(),
            "-".into(),
            cell(p.linear_floquet_days[2], 5),
        ],
        vec![
            format!("{name} T_v, equ:tv2 with the analytical Cassini state 1"),
            "-".into(),
            "-".into(),
            "-".into(),
            cell(p.t_v_equ_tv2_cassini_days, 5),
            "-".into(),
        ],
    ]
}

/// How our averaged linearisation and its Floquet analysis differ, over both bodies (`periods`,
/// in the order of [`Body::BOTH`]): the relative change of the averaged T_u against equ:omegu,
/// the range of the Floquet T_v and T_w against the averaged ones, and the largest change of T_u.
fn linearisation_differences(periods: &[FreePeriodsOfBody]) -> ([f64; 2], (f64, f64), f64) {
    let rel = |a: f64, b: f64| a / b - 1.0;
    let averaged_t_u = [0, 1].map(|b| rel(periods[b].linear_averaged_days[0], periods[b].t_u_equ_omegu_days));
    let floquet: Vec<f64> = periods
        .iter()
        .flat_map(|p| [1, 2].map(|m| rel(p.linear_floquet_days[m], p.linear_averaged_days[m])))
        .collect();
    let range = floquet
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(*x), hi.max(*x))
        });
    let t_u = periods
        .iter()
        .map(|p| rel(p.linear_floquet_days[0], p.linear_averaged_days[0]).abs())
        .fold(0.0, f64::max);
    (averaged_t_u, range, t_u)
}

/// The notes of `tab:companafrek`: the analytical formulas, what the HS 2004 and Floquet columns
/// are, and where our linearisation and the printed HS 2004 column part.
fn add_free_period_notes(art: &mut Artifact, periods: &[FreePeriodsOfBody]) {
    let hs_reason = HS_2004_REASON;
    let (averaged_t_u, (floquet_low, floquet_high), floquet_t_u) = linearisation_differences(periods);
    let percent = |x: f64| format!("{:.2} %", 100.0 * x);
    art.note(
        "Analytical 1: T_u = 2π/ω_u with ω_u = n √(3(B − A)/C) (equ:omegu, (B − A)/C of tab:param) and T_v = 2π/(α + Ω̇ cos I) \
         (equ:tv, α of equ:alfa2); Analytical 2: T_v = −2π ε0/(Ω̇ sin I) (equ:tv2) with ε0 the numerical mean obliquity. \
         n, Ω̇ and I are those regenerated in section 2.",
    );
    art.note(format!(
        "HS 2004 column: {hs_reason} Its T_u differs from equ:omegu by {} (Janus) and {} (Epimetheus): with Saturn's J2 the orbit of mean motion n \
         has a slightly larger radius but a stronger tidal field, G M♄ (1 + (5/2) J2 (R♄/a)²)/a³ ≈ n² (1 + J2 (R♄/a)²). \
         The Floquet column of our full table is the analysis of the same circular orbit without averaging: on an inclined orbit the \
         Hamiltonian keeps a modulation at twice the argument of latitude, which changes T_v and T_w by {} to {} but T_u by \
         {:.1e} at most. The numerical runs of section 3 follow the unaveraged dynamics, so their T_v and T_w are to be \
         compared with the Floquet periods; most of the gap between the printed HS 2004 and Numerical columns is this averaging.",
        percent(averaged_t_u[0]),
        percent(averaged_t_u[1]),
        percent(floquet_low),
        percent(floquet_high),
        floquet_t_u,
    ));
    art.note(
        "Where our linearisation and the printed HS 2004 column part (the deviations of the HS 2004 cells): our T_u and T_v come out longer \
         for both bodies by a similar fraction, which a common factor such as a different mean motion or time scale in the printed computation would give \
         (not identified; Henrard & Schwanen's expansion is not available here to check), and T_w longer by more, and by more for \
         Epimetheus than for Janus, a difference whose origin is not identified either. The linearisation itself is checked \
         against equ:omegu and equ:tv in the limit I → 0 and against full-model runs (in the project's tests of the rotation runs).",
    );
}

// ---------------------------------------------------------------------------------------------
