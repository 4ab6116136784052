//! Appendix "Approximation of the mean Laplace Plane", regenerated: the nodal precession budget
//! of Janus (`equ:ascjanus`: Saturn's oblateness `equ:omegsat`, the eight major satellites
//! `equ:omegi`, the Sun `equ:omegsun`, with b_{3/2}^{(1)} of `equ:laplacoeff`), shown as
//! `tab:lapla`, and the bound on the inclination i0 of the Laplace plane on Saturn's equator
//! (`equ:izero`, `text:laplace`).
//!
//! Two conventions are computed (see [`crate::analytic::laplace`]):
//!
//! * consistent: every ω in rad/y (the perturber rates carry the factor n/4 of the classical
//!   secular theory), whose sum is the node rate and whose weighted mean of sin i_k is i0;
//! * as printed: the perturber rows as −(M_i/M♄)(a/a_i)² b_{3/2}^{(1)}(a/a_i) (no n, no 1/4,
//!   dimensionless) beside Saturn's row in rad/y, which is the mixture the printed ω column and
//!   the printed bound come from.
//!
//! The `tab:lapla` ω keys (printed without unit) take the as-printed quantity, the only one that
//! can be compared with them; the i0 key takes the consistent bound, and the note gives both.
//! Inputs: GM, a and sin i of `tab:lapla` and Saturn's J2 and radius (`crate::params`), Janus'
//! regenerated mean motion and mean semi-major axis (section 2).

use crate::analytic::laplace::{laplace_plane_budget, laplace_plane_budget_as_printed, LaplacePlaneBudget};
use crate::paper::artifact::{Artifact, RegeneratedValue, Section, TableRows};
use crate::paper::validations::{BodyOrbitInputs, OrbitInputs, ValidationError};
use crate::params::{Body, Parameters};
use crate::units::Unit;

/// Both budgets of one satellite.
#[derive(Debug, Clone, PartialEq)]
pub struct LaplacePlaneBudgets {
    /// Every rate in rad/y (`equ:omegi`, `equ:omegsun` with the factor n/4).
    pub consistent: LaplacePlaneBudget,
    /// The convention of the printed table (perturbers dimensionless, Saturn in rad/y).
    pub as_printed: LaplacePlaneBudget,
}

/// The two budgets for a satellite of mean motion n and mean semi-major axis a.
pub fn laplace_plane_budgets(
    params: &Parameters,
    orbit: &BodyOrbitInputs,
) -> Result<LaplacePlaneBudgets, ValidationError> {
    let (n, a) = (orbit.mean_motion_rad_per_year, orbit.semi_major_axis_km);
    let (j2, r) = (params.saturn.j2, params.saturn.radius_equatorial_km);
    Ok(LaplacePlaneBudgets {
        consistent: laplace_plane_budget(&params.laplace, n, a, j2, r)?,
        as_printed: laplace_plane_budget_as_printed(&params.laplace, n, a, j2, r)?,
    })
}

/// The artifacts `tab:lapla` (ω column as printed, input columns echoed) and `text:laplace`
/// (the bound i0), for Janus (the table's a is Janus' mean semi-major axis); Epimetheus'
/// consistent budget is shown beside.
pub fn laplace_plane_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
) -> Result<Vec<Artifact>, ValidationError> {
    let orbit = orbits.body(Body::Janus);
    let budgets = laplace_plane_budgets(params, orbit)?;
    let epimetheus = laplace_plane_budgets(params, orbits.body(Body::Epimetheus))?;
    Ok(vec![
        budget_table_artifact(params, orbit, &budgets, &epimetheus),
        inclination_bound_artifact(orbit, &budgets),
    ])
}

/// `tab:lapla`: the values of the perturbers and of Saturn, the display rows and the notes.
fn budget_table_artifact(
    params: &Parameters,
    orbit: &BodyOrbitInputs,
    budgets: &LaplacePlaneBudgets,
    epimetheus: &LaplacePlaneBudgets,
) -> Artifact {
    let mut table = Artifact::new(
        "tab:lapla",
        "Determination of the Laplace plane",
        Section::Appendix,
    );
    push_perturber_values(&mut table, params, budgets);
    push_saturn_values(&mut table, params, budgets);
    table.table = Some(TableRows {
        header: [
            "",
            "ω as printed (Janus)",
            "ω (rad/y), Janus",
            "ω (rad/y), Epimetheus",
            "sin i_k",
        ]
        .map(String::from)
        .to_vec(),
        rows: budget_rows(params, budgets, epimetheus),
    });
    add_budget_notes(&mut table, params, orbit, budgets);
    table
}

/// Each perturber's row of `tab:lapla`: its ω as printed, and its inputs GM, a and sin i echoed.
fn push_perturber_values(table: &mut Artifact, params: &Parameters, budgets: &LaplacePlaneBudgets) {
    let printed_reason = "As-printed convention: −(M_i/M♄)(a/a_i)² b(a/a_i), b the Laplace coefficient of equ:laplacoeff (s = 3/2, index 1), with a our mean semi-major axis of Janus (equ:omegi without its 1/4 and without n); the consistent rate in rad/y is shown beside.";
    for (printed, input) in budgets
        .as_printed
        .perturbers
        .iter()
        .zip(&params.laplace.perturber)
    {
        let key = |column: &str| table.label.key(&printed.name, column);
        let values = [
            RegeneratedValue::new(key("omega"), printed.node_rate, Unit::Unprinted).noting(printed_reason),
            RegeneratedValue::new(key("GM"), input.gm_km3_s2, Unit::Km3PerS2),
            RegeneratedValue::new(key("a"), input.semi_major_axis_km, Unit::Km),
            RegeneratedValue::new(key("sin_i"), input.sin_inclination, Unit::One),
        ];
        table.values.extend(values);
    }
}

/// Saturn's row of `tab:lapla`: `equ:omegsat` is a rate in rad/y in both conventions; the
/// printed column has no unit, so the value is keyed in that column's (absent) unit.
fn push_saturn_values(table: &mut Artifact, params: &Parameters, budgets: &LaplacePlaneBudgets) {
    table.push(
        RegeneratedValue::new(
            "tab:lapla/Saturn/omega",
            budgets.consistent.saturn_node_rate_rad_per_year,
            Unit::Unprinted,
        )
        .noting("equ:omegsat, −(3/2) J2 n (R♄/a)², in rad/y with our n and a of Janus."),
    );
    table.push(RegeneratedValue::new(
        "tab:lapla/Saturn/GM",
        params.laplace.saturn_gm_km3_s2,
        Unit::Km3PerS2,
    ));
    table.push(RegeneratedValue::new("tab:lapla/Saturn/a", 0.0, Unit::Km));
    table.push(RegeneratedValue::new("tab:lapla/Saturn/sin_i", 0.0, Unit::One));
}

/// The display rows of `tab:lapla`: the perturbers, Saturn, the sum and the bound on i0.
fn budget_rows(
    params: &Parameters,
    budgets: &LaplacePlaneBudgets,
    epimetheus: &LaplacePlaneBudgets,
) -> Vec<Vec<String>> {
    let mut rows: Vec<Vec<String>> = budgets
        .as_printed
        .perturbers
        .iter()
        .zip(&budgets.consistent.perturbers)
        .zip(&epimetheus.consistent.perturbers)
        .zip(&params.laplace.perturber)
        .map(|(((printed, consistent), epimetheus), input)| {
            vec![
                printed.name.clone(),
                format!("{:.4e}", printed.node_rate),
                format!("{:.4e}", consistent.node_rate),
                format!("{:.4e}", epimetheus.node_rate),
                format!("{}", input.sin_inclination),
            ]
        })
        .collect();
    let saturn = budgets.consistent.saturn_node_rate_rad_per_year;
    rows.push(vec![
        "Saturn (equ:omegsat)".into(),
        format!("{saturn:.4}"),
        format!("{saturn:.4}"),
        format!("{:.4}", epimetheus.consistent.saturn_node_rate_rad_per_year),
        "0".into(),
    ]);
    rows.push(vec![
        "sum (equ:ascjanus)".into(),
        "(mixed units)".into(),
        format!("{:.4}", budgets.consistent.total_node_rate),
        format!("{:.4}", epimetheus.consistent.total_node_rate),
        "".into(),
    ]);
    rows.push(vec![
        "bound on i0 (rad), equ:izero".into(),
        format!("{:.3e}", budgets.as_printed.inclination_bound_rad),
        format!("{:.3e}", budgets.consistent.inclination_bound_rad),
        format!("{:.3e}", epimetheus.consistent.inclination_bound_rad),
        "".into(),
    ]);
    rows
}

/// The notes of `tab:lapla`: the convention found for the printed ω, and the node rate of
/// `equ:ascjanus` against the proper node rate of section 2, with the J4 term beside.
fn add_budget_notes(
    table: &mut Artifact,
    params: &Parameters,
    orbit: &BodyOrbitInputs,
    budgets: &LaplacePlaneBudgets,
) {
    table.note(format!(
        "Finding: the printed ω of the perturbers are −(M_i/M♄)(a/a_i)² b(a/a_i), with b the Laplace coefficient of equ:laplacoeff (s = 3/2, index 1), dimensionless: equ:omegi taken \
         literally has a factor 1/4 and no n, and the rate in rad/y has both (n/4); neither reproduces the print, this form does. \
         Saturn's printed row is equ:omegsat in rad/y. Here a = {:.3} km and n = {:.4} rad/y (Janus, section 2); GM, a_i and \
         sin i_k are the table's input columns (echoed). b by the trapezoidal rule, checked against its \
         hypergeometric series to 1e-12.",
        orbit.semi_major_axis_km, orbit.mean_motion_rad_per_year
    ));
    let saturn = budgets.consistent.saturn_node_rate_rad_per_year;
    let ratio = params.saturn.radius_equatorial_km / orbit.semi_major_axis_km;
    let j4_term = 3.75 * params.saturn.j4 * orbit.mean_motion_rad_per_year * ratio.powi(4);
    table.note(format!(
        "In consistent units the satellites and the Sun add {:.4e} rad/y to Saturn's {:.4} rad/y: the node rate of \
         equ:ascjanus is {:.4} rad/y, against the proper node rate Ω_J = {:.4} rad/y regenerated in section 2. equ:ascjanus \
         keeps only Saturn's J2; the J4 term of the classical expansion, (15/4) J4 n (R♄/a)⁴ = {j4_term:.4} rad/y, accounts \
         for most of the gap (J2², J6 and the co-orbital partner are not evaluated here).",
        budgets.consistent.total_node_rate - saturn,
        saturn,
        budgets.consistent.total_node_rate,
        orbit.node_rate_rad_per_year
    ));
}

/// `text:laplace`: the bound on i0 in both conventions, both computed; the keyed one is the
/// consistent bound, whose cause covers a printed bound between the two.
fn inclination_bound_artifact(orbit: &BodyOrbitInputs, budgets: &LaplacePlaneBudgets) -> Artifact {
    let mut text = Artifact::new(
        "text:laplace",
        "Bound on the inclination of the Laplace plane (equ:izero)",
        Section::Appendix,
    );
    let (printed_bound, consistent_bound) = (
        budgets.as_printed.inclination_bound_rad,
        budgets.consistent.inclination_bound_rad,
    );
    let mas = |rad: f64| rad * crate::units::ARCSEC_PER_RAD * 1e3;
    text.push(RegeneratedValue::new("text:laplace/i0/upper_bound_rad", consistent_bound, Unit::Rad).because_between(
        printed_bound,
        format!(
        "Keyed: the bound with every ω in rad/y, {consistent_bound:.3e} rad ({:.2} mas). The printed bound comes from the \
         as-printed mixture (dimensionless perturber terms against Saturn's rad/y): that convention gives {printed_bound:.3e} rad \
         here, which reproduces the print. The consistent bound is {:.0} times larger.",
        mas(consistent_bound),
        consistent_bound / printed_bound
    )));
    text.table = Some(TableRows {
        header: ["convention", "sin i0 bound → i0 (rad)", "i0 (mas)"]
            .map(String::from)
            .to_vec(),
        rows: vec![
            vec![
                "consistent (rad/y)".into(),
                format!("{consistent_bound:.4e}"),
                format!("{:.3}", mas(consistent_bound)),
            ],
            vec![
                "as printed (mixed)".into(),
                format!("{printed_bound:.4e}"),
                format!("{:.5}", mas(printed_bound)),
            ],
        ],
    });
    text.note(format!(
        "The two bounds differ by a factor {:.0}: in consistent units the Laplace plane of Janus may lie up to {:.0} mas \
         ({consistent_bound:.2e} rad) from Saturn's equator, not about 1 mas. Janus' own inclination on the equator \
         ({:.2e} rad at J2000) is still {:.0} times larger than the consistent bound, so Saturn's equator remains an \
         acceptable reference plane, with a margin smaller than the paper states.",
        consistent_bound / printed_bound,
        mas(consistent_bound),
        orbit.inclination_rad,
        orbit.inclination_rad / consistent_bound
    ));
    text
}

/// The labels and titles of the Laplace-plane artifacts, as [`laplace_plane_artifacts`] produces them.
pub const LAPLACE_PLANE_LABELS: [(&str, &str); 2] = [
    ("tab:lapla", "Determination of the Laplace plane"),
    (
        "text:laplace",
        "Bound on the inclination of the Laplace plane (equ:izero)",
    ),
];
