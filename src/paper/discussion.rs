//! Section 4 of the paper, "Discussion", regenerated: the propagation of the observed error bars
//! of `tab:observ` into the librations and the mean obliquity (`tab:uncert`: `equ:libfor`,
//! `equ:libtid` with ω_u of `equ:omegu`; (C − A)/C from the ellipsoid relation `equ:cma` into the
//! Cassini state 1 of `equ:csavant`), the comparison with the observations (`tab:compobserv`)
//! and the sensitivity of Epimetheus' libration to (B − A)/C near the secondary resonance
//! (`fig:errepime`, in the child module `errepime`, re-exported here).
//!
//! Inputs: `tab:observ` and `tab:param` ([`crate::params`]), the regenerated orbit of section 2
//! ([`OrbitInputs`]) and the numerical rotation results of section 3 when available.

use crate::analytic::error_propagation::{
    c_minus_a_over_c_ellipsoid_interval, cassini_state1_obliquity_interval, physical_libration_interval,
    tidal_libration_interval, AsymmetricInterval, EllipsoidInterval,
};
use crate::analytic::librations::{
    free_longitudinal_frequency, physical_libration_amplitude, physical_libration_amplitude_harmonic_balance,
    tidal_libration_amplitude,
};
use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, SeriesStyle, TableRows,
};
use crate::paper::full_model_run::{
    full_model_run, FullModelPlan, ERREPIME_DAMPING_DAYS, ERREPIME_DAMPING_RATE_PER_DAY,
};
use crate::paper::orbital_motion::OrbitalSummary;
use crate::paper::rotation::BodyRotationSummary;
use crate::paper::validations::{
    model_c_minus_a_over_c, numerical_gamma_rad, numerical_gamma_spread_deg, BodyOrbitInputs,
    NumericalRotation, OrbitInputs, RotationRunFailure, ValidationError,
};
use crate::params::{Body, Parameters};
use crate::rotation::free_modes::amplitude_at_frequency;
use crate::rotation::hamiltonian::RotationModel;
use crate::rotation::linear::CircularPrecessingOrbit;
use crate::rotation::orbit_input::KeplerianPrecessingOrbit;
use crate::rotation::outputs::physical_libration_on_span;
use crate::rotation::runs::RunSettings;
use crate::units::{Unit, ARCSEC_PER_RAD, DAYS_PER_JULIAN_YEAR, DEG_PER_RAD};

mod errepime;
pub use errepime::*;

/// The closed-form propagation of the `tab:observ` bars of one body (`tab:uncert`), angles in
/// rad. The Monte Carlo counterpart through the full model is [`crate::paper::monte_carlo`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropagatedUncertainty {
    /// (B − A)/C of `tab:observ` with its bars.
    pub b_minus_a_over_c: AsymmetricInterval,
    /// γ over that interval (`equ:libfor` with `equ:omegu`).
    pub gamma_rad: AsymmetricInterval,
    /// ψ over that interval (`equ:libtid`).
    pub psi_rad: AsymmetricInterval,
    /// (C − A)/C of `equ:cma` at the central semi-axes, with its extremes over the error box.
    pub c_minus_a_over_c_ellipsoid: EllipsoidInterval,
    /// (C − A)/C of the model (`tab:param` moments).
    pub c_minus_a_over_c_model: f64,
    /// Mean obliquity (Cassini state 1): at the model's (C − A)/C, bounded by the ellipsoid box
    /// extremes. Only for Janus (the paper: the ellipsoid relation does not hold for Epimetheus).
    pub mean_obliquity_rad: Option<AsymmetricInterval>,
    /// The same, but centred on the ellipsoid relation's own central (C − A)/C.
    pub mean_obliquity_ellipsoid_centred_rad: Option<AsymmetricInterval>,
}

/// The closed-form propagation of one body: the (B − A)/C bars into γ and ψ; for Janus, the box
/// of the semi-axes into (C − A)/C by `equ:cma` and into the Cassini-state-1 obliquity.
pub fn propagated_uncertainty_of(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
) -> Result<PropagatedUncertainty, ValidationError> {
    let observed = params.observed(body);
    let x = AsymmetricInterval::from_uncertain(observed.b_minus_a_over_c);
    let (n, e) = (orbit.mean_motion_rad_per_year, orbit.eccentricity);
    let gamma = physical_libration_interval(n, e, x)?;
    let psi = tidal_libration_interval(n, e, x)?;
    let ellipsoid = c_minus_a_over_c_ellipsoid_interval(observed.a_km, observed.b_km, observed.c_km)?;
    let model = model_c_minus_a_over_c(params, body)?;
    let obliquity_over = |value: f64| {
        let k = AsymmetricInterval {
            value,
            lower: ellipsoid.interval.lower,
            upper: ellipsoid.interval.upper,
        };
        cassini_state1_obliquity_interval(n, orbit.node_rate_rad_per_year, orbit.inclination_rad, k)
    };
    let (mean_obliquity, centred) = match body {
        Body::Janus => (
            Some(obliquity_over(model)?),
            Some(obliquity_over(ellipsoid.interval.value)?),
        ),
        Body::Epimetheus => (None, None),
    };
    Ok(PropagatedUncertainty {
        b_minus_a_over_c: x,
        gamma_rad: gamma,
        psi_rad: psi,
        c_minus_a_over_c_ellipsoid: ellipsoid,
        c_minus_a_over_c_model: model,
        mean_obliquity_rad: mean_obliquity,
        mean_obliquity_ellipsoid_centred_rad: centred,
    })
}

/// The closed-form propagation for both bodies, [Janus, Epimetheus].
pub fn propagated_uncertainties(
    params: &Parameters,
    orbits: &OrbitInputs,
) -> Result<[PropagatedUncertainty; 2], ValidationError> {
    Ok([
        propagated_uncertainty_of(params, Body::Janus, orbits.body(Body::Janus))?,
        propagated_uncertainty_of(params, Body::Epimetheus, orbits.body(Body::Epimetheus))?,
    ])
}

/// "value +plus −minus" of an interval scaled by `scale`.
fn interval_cell(i: &AsymmetricInterval, scale: f64, decimals: usize) -> String {
    format!(
        "{:.d$} +{:.d$} −{:.d$}",
        i.value * scale,
        i.plus() * scale,
        i.minus() * scale,
        d = decimals
    )
}

/// The values of `tab:uncert` of one body: γ and ψ with their bars and, for Janus, the mean
/// obliquity with its bars, each with the orbital element it is proportional to.
fn push_uncertainty_values(
    art: &mut Artifact,
    body: Body,
    s: &PropagatedUncertainty,
    orbit: &BodyOrbitInputs,
) {
    let label = art.label.clone();
    let name = body.name();
    let e_reason = format!(
        "γ, ψ ∝ e: our e at J2000 from the drift fit of section 2 is {:.5e} (compare text:drift/{name}:e/value_at_J2000).",
        orbit.eccentricity
    );
    art.push(
        RegeneratedValue::new(
            label.key("gamma", name),
            s.gamma_rad.value * DEG_PER_RAD,
            Unit::Deg,
        )
        .noting(e_reason.clone()),
    );
    art.push(
        RegeneratedValue::new(label.key("psi", name), s.psi_rad.value * DEG_PER_RAD, Unit::Deg)
            .noting(e_reason),
    );
    // The bars: the interval of the closed formulas over the tab:observ bars (equ:libfor,
    // equ:libtid, equ:csavant with equ:cma), below and above the central value.
    for (row, interval) in [("gamma", &s.gamma_rad), ("psi", &s.psi_rad)] {
        art.push_interval_bars(
            &label.key(row, name),
            Unit::Deg,
            interval.minus() * DEG_PER_RAD,
            interval.plus() * DEG_PER_RAD,
        );
    }
    if let Some(eps) = s.mean_obliquity_rad {
        let key = label.key("Mean obliquity", name);
        art.push_interval_bars(
            &key,
            Unit::Arcsec,
            eps.minus() * ARCSEC_PER_RAD,
            eps.plus() * ARCSEC_PER_RAD,
        );
        art.push(
            RegeneratedValue::new(key, eps.value * ARCSEC_PER_RAD, Unit::Arcsec).noting(format!(
                "The obliquity is Cassini state 1 (∝ I): our I at J2000 is {:.4} arcmin (compare text:drift/{name}:I/value_at_J2000); see tab:lescassini.",
                orbit.inclination_rad * crate::units::ARCMIN_PER_RAD
            )),
        );
    }
}

/// The display rows of `tab:uncert`: each propagated quantity of Janus (`j`) and Epimetheus (`e`).
fn uncertainty_rows(j: &PropagatedUncertainty, e: &PropagatedUncertainty) -> Vec<Vec<String>> {
    let obliquity =
        |i: Option<AsymmetricInterval>| i.map_or("-".into(), |i| interval_cell(&i, ARCSEC_PER_RAD, 3));
    vec![
        vec![
            "(B − A)/C (tab:observ)".into(),
            interval_cell(&j.b_minus_a_over_c, 1.0, 3),
            interval_cell(&e.b_minus_a_over_c, 1.0, 3),
        ],
        vec![
            "γ (deg)".into(),
            interval_cell(&j.gamma_rad, DEG_PER_RAD, 3),
            interval_cell(&e.gamma_rad, DEG_PER_RAD, 2),
        ],
        vec![
            "ψ (deg)".into(),
            interval_cell(&j.psi_rad, DEG_PER_RAD, 3),
            interval_cell(&e.psi_rad, DEG_PER_RAD, 2),
        ],
        vec![
            "(C − A)/C, equ:cma over the a, b, c box".into(),
            interval_cell(&j.c_minus_a_over_c_ellipsoid.interval, 1.0, 4),
            format!(
                "{} (not used)",
                interval_cell(&e.c_minus_a_over_c_ellipsoid.interval, 1.0, 4)
            ),
        ],
        vec![
            "(C − A)/C of the model (tab:param moments)".into(),
            format!("{:.5}", j.c_minus_a_over_c_model),
            format!("{:.5}", e.c_minus_a_over_c_model),
        ],
        vec![
            "Mean obliquity (arcsec): model (C − A)/C, box extremes".into(),
            obliquity(j.mean_obliquity_rad),
            "-".into(),
        ],
        vec![
            "Mean obliquity (arcsec): centred on equ:cma".into(),
            obliquity(j.mean_obliquity_ellipsoid_centred_rad),
            "-".into(),
        ],
    ]
}

/// The finding of `tab:uncert` on Janus: the ellipsoid relation against the model's (C − A)/C,
/// and which reading of the box the keyed bars are.
fn ellipsoid_finding_note(j: &PropagatedUncertainty) -> String {
    let jc = &j.c_minus_a_over_c_ellipsoid.interval;
    format!(
        "Finding: the ellipsoid relation at the central semi-axes gives (C − A)/C = {:.4}, not the model's {:.4} \
         (tab:param moments); its box extremes are [{:.4}, {:.4}], i.e. {:.4} +{:.4} −{:.4} about the model's value. The paper's \
         bars are reproduced by the second reading (box extremes taken about the moments' value), which is the one keyed here; \
         the obliquity interval centred on equ:cma is the last row of our full table.",
        jc.value,
        j.c_minus_a_over_c_model,
        jc.lower,
        jc.upper,
        j.c_minus_a_over_c_model,
        jc.upper - j.c_minus_a_over_c_model,
        j.c_minus_a_over_c_model - jc.lower
    )
}

/// The artifact `tab:uncert`; the bars are in the table and the notes (a regenerated value
/// carries the central value only).
pub fn propagated_uncertainty_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
) -> Result<Artifact, ValidationError> {
    let study = propagated_uncertainties(params, orbits)?;
    let mut art = Artifact::new(
        "tab:uncert",
        "Uncertainty of the librations and of the obliquity",
        Section::Discussion,
    );
    for (body, s) in Body::BOTH.into_iter().zip(&study) {
        push_uncertainty_values(&mut art, body, s, orbits.body(body));
    }
    let [j, e] = &study;
    art.table = Some(TableRows {
        header: ["", "Janus", "Epimetheus"].map(String::from).to_vec(),
        rows: uncertainty_rows(j, e),
    });
    art.note(
        "Each map is monotone on its interval, so an interval's image is bounded by the images of its ends: γ and ψ over \
         the (B − A)/C bars of tab:observ with ω_u = n √(3(B − A)/C), our e at J2000 and n; the mean obliquity (root of \
         equ:csavant) over the extremes of (C − A)/C = (a² − c²)/(a² + b²) (equ:cma) on the 8 corners of the a, b, c error box.",
    );
    art.note(ellipsoid_finding_note(j));
    art.note(format!(
        "Epimetheus: equ:cma gives (C − A)/C = {:.4} against {:.4} from the tab:param moments, confirming the paper's remark \
         that the body is far from a homogeneous ellipsoid; its mean obliquity is therefore not propagated (as in the paper).",
        e.c_minus_a_over_c_ellipsoid.interval.value, e.c_minus_a_over_c_model
    ));
    Ok(art)
}

/// The observed and closed-form columns of `tab:compobserv` of one body: the quoted
/// observations, γ and the mean obliquity of the uncertainty study with their bars, and the
/// offsets (0 in the model).
fn push_mean_values(art: &mut Artifact, body: Body, s: &PropagatedUncertainty, orbit: &BodyOrbitInputs) {
    let label = art.label.clone();
    let name = body.name();
    let key = |row: &str, column: &str| label.qualified_key(name, row, column);
    for row in ["gamma", "Longitudinal offset", "Latitudinal offset"] {
        art.quote(key(row, "ttb2009"), "an observation of Tiscareno et al. (2009), quoted by the paper beside its results: nothing here computes it (data/parameters.toml holds the tab:observ shape inputs only)");
    }
    let e_reason = format!(
        "γ ∝ e: our e at J2000 is {:.5e} (compare text:drift/{name}:e/value_at_J2000).",
        orbit.eccentricity
    );
    let mean_reason = match body {
        Body::Janus => e_reason,
        Body::Epimetheus => format!(
            "{e_reason} The uncertainty study gives the same γ as tab:uncert/gamma/Epimetheus; the paper prints a different value here than in its own tab:uncert (not reproduced: the same inputs give one value)."
        ),
    };
    art.push(
        RegeneratedValue::new(
            key("gamma", "Mean values"),
            s.gamma_rad.value * DEG_PER_RAD,
            Unit::Deg,
        )
        .noting(mean_reason),
    );
    art.push_interval_bars(
        &key("gamma", "Mean values"),
        Unit::Deg,
        s.gamma_rad.minus() * DEG_PER_RAD,
        s.gamma_rad.plus() * DEG_PER_RAD,
    );
    if let Some(eps) = s.mean_obliquity_rad {
        art.push_interval_bars(
            &key("Obliquity epsilon", "Mean values"),
            Unit::Arcsec,
            eps.minus() * ARCSEC_PER_RAD,
            eps.plus() * ARCSEC_PER_RAD,
        );
        art.push(
            RegeneratedValue::new(
                key("Obliquity epsilon", "Mean values"),
                eps.value * ARCSEC_PER_RAD,
                Unit::Arcsec,
            )
            .noting("Cassini state 1 at our I; see tab:uncert and tab:lescassini."),
        );
    }
    for row in ["Longitudinal offset", "Latitudinal offset"] {
        art.push(RegeneratedValue::new(key(row, "Mean values"), 0.0, Unit::Deg));
    }
}

/// The numerical column of `tab:compobserv` of one body: γ (signed on the runs, with its
/// spread) and the mean obliquity of section 3, or their debts when the runs are absent.
fn push_simulated_values(
    art: &mut Artifact,
    body: Body,
    r: Option<&BodyRotationSummary>,
    numerical: NumericalRotation,
) {
    let label = art.label.clone();
    let key = |row: &str| label.qualified_key(body.name(), row, "Our simulations");
    let Some(r) = r else {
        let reason = crate::paper::validations::numerical_owed_reason(numerical);
        art.owe(key("gamma"), reason.clone());
        art.owe(key("Obliquity epsilon"), reason);
        return;
    };
    match numerical_gamma_rad(r) {
        Ok(gamma) => {
            art.push(RegeneratedValue::new(
                key("gamma"),
                gamma * DEG_PER_RAD,
                Unit::Deg,
            ));
        }
        Err(e) => {
            art.owe(
                key("gamma"),
                format!("the sign of the amplitude is not measured: {e}"),
            );
        }
    }
    art.push_sigma(&key("gamma"), Unit::Deg, numerical_gamma_spread_deg(r));
    art.push(RegeneratedValue::new(
        key("Obliquity epsilon"),
        r.mean_obliquity_arcsec,
        Unit::Arcsec,
    ));
}

/// The display rows of `tab:compobserv` of one body.
fn comparison_rows(
    body: Body,
    s: &PropagatedUncertainty,
    r: Option<&BodyRotationSummary>,
) -> [Vec<String>; 3] {
    let name = body.name();
    let sims_gamma = r.map_or("owed".to_string(), |r| {
        let spread = numerical_gamma_spread_deg(r);
        numerical_gamma_rad(r).map_or("owed (sign not measured)".to_string(), |gamma| {
            format!("{:.3} ± {:.3}", gamma * DEG_PER_RAD, spread)
        })
    });
    [
        vec![
            format!("{name} γ (deg)"),
            "see published".into(),
            sims_gamma,
            interval_cell(&s.gamma_rad, DEG_PER_RAD, 2),
        ],
        vec![
            format!("{name} obliquity ε (arcsec)"),
            "-".into(),
            r.map_or("owed".to_string(), |r| format!("{:.2}", r.mean_obliquity_arcsec)),
            s.mean_obliquity_rad
                .map_or("-".into(), |i| interval_cell(&i, ARCSEC_PER_RAD, 2)),
        ],
        vec![
            format!("{name} longitudinal / latitudinal offset (deg)"),
            "see published".into(),
            "-".into(),
            "0 / 0 (model)".into(),
        ],
    ]
}

/// The artifact `tab:compobserv`: our numerical results (section 3) and the closed-form propagation
/// beside the observations of Tiscareno et al. 2009 (shown from the published table only; they
/// are not inputs of any computation here). The model has no offset of the sub-Saturn point:
/// its principal axes are the geometric ones, so both offsets are 0 by construction.
pub fn comparison_with_observations_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Artifact, ValidationError> {
    let study = propagated_uncertainties(params, orbits)?;
    let mut art = Artifact::new(
        "tab:compobserv",
        "Comparison with the observations of Tiscareno et al. 2009",
        Section::Discussion,
    );
    let mut rows = vec![];
    for (body, s) in Body::BOTH.into_iter().zip(&study) {
        push_mean_values(&mut art, body, s, orbits.body(body));
        let r = numerical
            .ok()
            .map(|summary| &summary.bodies[OrbitalSummary::index(body)]);
        push_simulated_values(&mut art, body, r, numerical);
        rows.extend(comparison_rows(body, s, r));
    }
    art.table = Some(TableRows {
        header: ["", "ttb2009", "Our simulations", "Mean values"]
            .map(String::from)
            .to_vec(),
        rows,
    });
    art.note(
        "Our simulations: γ is the mean of the two spans' amplitudes with the sign measured on the runs (the phase of its main line to its forcing 2e sin M, see tab:compamplibra) (± half the range of the amplitude over the orbital cycles of both spans, as read on fig:forlongi), ε the mean obliquity \
         of the runs (section 3). Mean values: the uncertainty study (tab:uncert). The offsets of the sub-Saturn point are 0 \
         in the model, whose principal axes of inertia are aligned with the figure axes by construction.",
    );
    Ok(art)
}

/// All artifacts of section 4: `tab:observ` (inputs), `tab:uncert`, `tab:compobserv`, `fig:errepime`.
pub fn discussion_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
    numerical: NumericalRotation,
) -> Result<Vec<Artifact>, ValidationError> {
    Ok(vec![
        observations_artifact(params),
        propagated_uncertainty_artifact(params, orbits)?,
        comparison_with_observations_artifact(params, orbits, numerical)?,
        errepime_figure_artifact(params, orbits)?,
    ])
}

/// The artifact `tab:observ`: the observed inputs whose bars section 4.1 propagates, as this crate reads
/// them from `data/parameters.toml` (inputs, echoed so the report shows they match the print).
pub fn observations_artifact(params: &Parameters) -> Artifact {
    let mut art = Artifact::new(
        "tab:observ",
        "Parameters derived from Cassini observations (inputs)",
        Section::Discussion,
    );
    let mut rows = vec![];
    for body in Body::BOTH {
        let o = params.observed(body);
        let name = body.name();
        let cells = [
            ("B_minus_A_over_C", o.b_minus_a_over_c, Unit::One),
            ("a", o.a_km, Unit::Km),
            ("b", o.b_km, Unit::Km),
            ("c", o.c_km, Unit::Km),
        ];
        let mut row = vec![name.to_string()];
        for (column, u, unit) in cells {
            let observed = art.label.key(name, column);
            art.push(RegeneratedValue::new(observed.clone(), u.value, unit));
            art.push_interval_bars(&observed, unit, u.minus, u.plus);
            row.push(format!("{} +{} −{}", u.value, u.plus, u.minus));
        }
        rows.push(row);
    }
    art.table = Some(TableRows {
        header: ["", "(B − A)/C", "a (km)", "b (km)", "c (km)"]
            .map(String::from)
            .to_vec(),
        rows,
    });
    art.note("Inputs (data/parameters.toml, Tiscareno et al. 2009), not results: shown so the report can check the transcription.");
    art
}

/// The labels and titles of the section-4 artifacts that need the orbit of section 2.
pub const DISCUSSION_ORBIT_LABELS: [(&str, &str); 3] = [
    ("tab:uncert", "Uncertainty of the librations and of the obliquity"),
    (
        "tab:compobserv",
        "Comparison with the observations of Tiscareno et al. 2009",
    ),
    (
        "fig:errepime",
        "Sensitivity of the librations of Epimetheus to (B − A)/C",
    ),
];
