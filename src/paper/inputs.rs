//! The inputs of the model, gathered once: `tab:param` as `data/parameters.toml` holds it, with
//! the moons' J2 and C22 recomputed from their moments (the paper derives them so, by
//! `Satellite::j2_from_moments` and `c22_from_moments`, `equ:gama1`/`equ:gama2`); the constants the paper uses without printing
//! them (Saturn's J4 and J6, the polar radii that turn polar motion into metres); and the orbit
//! source of the run, with the fit status of the built-in ephemeris.

use crate::ephemeris::builtin::{parse_fit, EMBEDDED_FIT_TOML};
use crate::ephemeris::export::forces_description;
use crate::ephemeris::nbody::SaturnSystemModel;
use crate::paper::artifact::{Artifact, RegeneratedValue, Section, TableRows};
use crate::params::{Body, Parameters};
use crate::units::Unit;

/// The sentence that says where the orbits of this run come from and, for the built-in
/// ephemeris, what it integrates and how well it was fitted (from `data/ephemeris-fit.toml`).
pub fn orbit_source_note(params: &Parameters, ephemeris: &str) -> String {
    if ephemeris != "builtin" {
        return format!(
            "Orbits of this run: {ephemeris}, read and rotated into Saturn's equatorial frame, then splined (section 2)."
        );
    }
    let forces = SaturnSystemModel::from_parameters(params)
        .map(|model| forces_description(&model))
        .unwrap_or_else(|e| format!("(the force model could not be built: {e})"));
    let fit = match parse_fit(EMBEDDED_FIT_TOML, "data/ephemeris-fit.toml") {
        Ok(fit) => {
            let [a, lambda, z, zeta] = fit.final_rms_by_family_km;
            format!(
                " The fit's residual rms against the published series, by element family: a {a:.1} km, a₀Δλ {lambda:.0} km, \
                 a₀Δz {z:.0} km, 2a₀Δζ {zeta:.1} km."
            )
        }
        Err(e) => format!(" The fit file could not be read: {e}."),
    };
    format!(
        "Orbits of this run: the built-in ephemeris, an N-body integration (forces: {forces}) whose initial elements are fitted \
         element by element to the paper's orbital representation (data/ephemeris-fit.toml: the initial a, λ, z and ζ to the \
         published series of tab:smajan to tab:zetaepim). It stands in for the HORIZONS data the paper used, so the tables it \
         is fitted to agree partly by construction and are counted as calibrated, not independent.{fit}"
    )
}

/// The artifact `tab:param` (and the notes of the inputs section).
pub fn parameters_artifact(params: &Parameters, ephemeris: &str) -> Artifact {
    let mut art = Artifact::new(
        "tab:param",
        "Physical parameters of Saturn, Janus and Epimetheus",
        Section::Inputs,
    );
    let label = art.label.clone();
    let key = |body: &str, row: &str| label.qualified_key(body, row, "value");
    let s = &params.saturn;
    for (row, value, unit) in [
        ("R_mean", s.radius_mean_km, Unit::Km),
        ("R_equatorial", s.radius_equatorial_km, Unit::Km),
        ("J2", s.j2, Unit::One),
        ("GM", s.gm_km3_s2, Unit::Km3PerS2),
    ] {
        art.push(RegeneratedValue::new(key("Saturn", row), value, unit));
    }
    let mut rows = vec![];
    for body in Body::BOTH {
        let b = params.satellite(body);
        let name = body.name();
        let (j2, c22) = (b.j2_from_moments(), b.c22_from_moments());
        for (row, value, unit) in [
            ("GM", b.gm_km3_s2, Unit::Km3PerS2),
            ("R", b.mean_radius_km, Unit::Km),
            ("A_over_MR2", b.a_over_mr2, Unit::One),
            ("B_over_MR2", b.b_over_mr2, Unit::One),
            ("C_over_MR2", b.c_over_mr2, Unit::One),
            ("J2", j2, Unit::One),
            ("C22", c22, Unit::One),
        ] {
            art.push(RegeneratedValue::new(key(name, row), value, unit));
        }
        rows.push(vec![
            name.to_string(),
            format!("{j2:.6}"),
            format!("{:.6}", b.j2),
            format!("{c22:.6}"),
            format!("{:.6}", b.c22),
            format!("{}", b.polar_radius_km),
        ]);
    }
    art.table = Some(TableRows {
        header: [
            "",
            "J2 from A, B, C",
            "J2 used",
            "C22 from A, B, C",
            "C22 used",
            "polar radius (km)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    art.note(
        "Printed inputs are shown back from data/parameters.toml and counted as inputs; the moons' J2 and C22 are recomputed \
         from their moments A, B, C, as the caption of tab:param says they were.",
    );
    art.note(format!(
        "Constants the model uses that tab:param does not print: Saturn's J4 = {} and J6 = {} ({}); the polar radii of \
         Janus ({} km) and Epimetheus ({} km), the c of tab:observ, which turn the polar motion of tab:wobijan and \
         tab:wobiepi into metres; the GM, semi-major axes and inclinations of the perturbers of tab:lapla.",
        s.j4,
        s.j6,
        s.source,
        params.satellite(Body::Janus).polar_radius_km,
        params.satellite(Body::Epimetheus).polar_radius_km,
    ));
    art.note(orbit_source_note(params, ephemeris));
    art
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A satellite of the paper's inputs with its moments A, B, C (in MR²) replaced.
    fn with_moments(a: f64, b: f64, c: f64) -> crate::params::Satellite {
        let mut sat = Parameters::paper_default()
            .unwrap()
            .satellite(Body::Janus)
            .clone();
        (sat.a_over_mr2, sat.b_over_mr2, sat.c_over_mr2) = (a, b, c);
        sat
    }

    #[test]
    fn gravity_coefficients_follow_from_the_moments() {
        // In units of MR²: J2 = C − (A + B)/2 and C22 = (B − A)/4.
        let body = with_moments(0.3, 0.4, 0.5);
        assert!((body.j2_from_moments() - 0.15).abs() < 1e-15);
        assert!((body.c22_from_moments() - 0.025).abs() < 1e-15);
        // An axisymmetric body about its axis of largest moment has no C22.
        assert_eq!(with_moments(0.4, 0.4, 0.5).c22_from_moments(), 0.0);
        // A sphere has neither.
        assert_eq!(with_moments(0.4, 0.4, 0.4).j2_from_moments(), 0.0);
    }

    #[test]
    fn the_inputs_reproduce_the_printed_gravity_coefficients() {
        let params = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            let b = params.satellite(body);
            let (j2, c22) = (b.j2_from_moments(), b.c22_from_moments());
            assert!(
                (j2 - b.j2).abs() <= 0.5 * b.j2_printed_unit,
                "{body:?} J2 {j2} vs {}",
                b.j2
            );
            assert!(
                (c22 - b.c22).abs() <= 0.5 * b.c22_printed_unit,
                "{body:?} C22 {c22} vs {}",
                b.c22
            );
        }
    }
}
