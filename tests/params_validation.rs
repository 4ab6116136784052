//! Validation of the parameter file (`tab:param`, `tab:observ`, `tab:lapla` inputs): each probe
//! edits the shipped `data/parameters.toml` and must be refused at load,
//! with the error naming the parameter by its TOML path and the file.

use janus_epimetheus::params::{Parameters, ParamsError, DEFAULT_PARAMETERS_TOML};

const ORIGIN: &str = "edited-parameters.toml";

/// The shipped file with each `(from, to)` edit applied once (each must apply).
fn edited(edits: &[(&str, &str)]) -> String {
    let mut text = DEFAULT_PARAMETERS_TOML.to_string();
    for (from, to) in edits {
        let next = text.replacen(from, to, 1);
        assert_ne!(next, text, "edit `{from}` not applied");
        text = next;
    }
    text
}

/// The parameter an edited file is refused for; panics when it loads or fails otherwise.
fn refused_parameter(text: &str) -> (String, String) {
    match Parameters::from_toml_str(text, ORIGIN) {
        Err(
            ref error @ ParamsError::Invalid {
                ref origin,
                ref parameter,
                ..
            },
        ) => {
            assert_eq!(origin, ORIGIN);
            let message = error.to_string();
            assert!(
                message.contains(ORIGIN) && message.contains(parameter.as_str()),
                "{message}"
            );
            (parameter.clone(), message)
        }
        Ok(_) => panic!("the edited file was accepted"),
        Err(other) => panic!("expected ParamsError::Invalid, got {other}"),
    }
}

#[test]
fn shipped_parameters_load() {
    let p = Parameters::from_toml_str(DEFAULT_PARAMETERS_TOML, "data/parameters.toml").unwrap();
    assert_eq!(p, Parameters::paper_default().unwrap());
    let from_file =
        Parameters::from_toml_file(concat!(env!("CARGO_MANIFEST_DIR"), "/data/parameters.toml")).unwrap();
    assert_eq!(from_file, p);
}

#[test]
fn a_printed_unit_of_1e3_no_longer_switches_the_j2_check_off() {
    let text = edited(&[
        ("j2 = 8.65e-2", "j2 = 5.0"),
        ("j2_printed_unit = 1e-4", "j2_printed_unit = 1e3"),
    ]);
    let (parameter, message) = refused_parameter(&text);
    assert_eq!(parameter, "janus.j2_printed_unit");
    assert!(message.contains("fewer than 100 units"), "{message}");
    // A unit that is not a power of ten is refused too; a finer unit keeps the J2 check on.
    let (parameter, _) = refused_parameter(&edited(&[("j2_printed_unit = 1e-4", "j2_printed_unit = 3e-4")]));
    assert_eq!(parameter, "janus.j2_printed_unit");
    let (parameter, _) = refused_parameter(&edited(&[("j2 = 8.65e-2", "j2 = 5.0")]));
    assert_eq!(parameter, "janus.j2");
    let (parameter, _) = refused_parameter(&edited(&[("c22_printed_unit = 1e-5", "c22_printed_unit = 1.0")]));
    assert_eq!(parameter, "janus.c22_printed_unit");
}

#[test]
fn an_empty_perturber_list_is_refused() {
    let shipped = DEFAULT_PARAMETERS_TOML;
    let (before, rest) = shipped.split_once("[[laplace.perturber]]").unwrap();
    let after = &rest[rest.find("[ephemeris_model]").unwrap()..];
    let text = format!("{before}perturber = []\n\n{after}");
    let (parameter, message) = refused_parameter(&text);
    assert_eq!(parameter, "laplace.perturber");
    assert!(message.contains("at least one perturber"), "{message}");
}

#[test]
fn a_perturber_listed_twice_is_refused() {
    let block_start = DEFAULT_PARAMETERS_TOML
        .find("[[laplace.perturber]]\nname = \"Titan\"")
        .unwrap();
    let block_end = block_start + DEFAULT_PARAMETERS_TOML[block_start..].find("\n\n").unwrap() + 2;
    let titan = &DEFAULT_PARAMETERS_TOML[block_start..block_end];
    let text = DEFAULT_PARAMETERS_TOML.replacen(titan, &format!("{titan}{titan}"), 1);
    let (parameter, message) = refused_parameter(&text);
    assert_eq!(parameter, "laplace.perturber[6].name");
    assert!(message.contains("Titan"), "{message}");
}

#[test]
fn a_polar_radius_above_the_mean_radius_is_refused() {
    let (parameter, message) =
        refused_parameter(&edited(&[("polar_radius_km = 76.3", "polar_radius_km = 200")]));
    assert_eq!(parameter, "janus.polar_radius_km");
    assert!(message.contains("exceeds the mean radius 89.5 km"), "{message}");
    // Below the mean radius but away from c of tab:observ (76.3 ± 1.2 km) by more than 3σ.
    let (parameter, message) =
        refused_parameter(&edited(&[("polar_radius_km = 76.3", "polar_radius_km = 70.0")]));
    assert_eq!(parameter, "janus.polar_radius_km");
    assert!(message.contains("tab:observ"), "{message}");
    // The mean radius against the axes: above the largest semi-axis, and off (a b c)^(1/3).
    let (parameter, _) = refused_parameter(&edited(&[("mean_radius_km = 89.5", "mean_radius_km = 120.0")]));
    assert_eq!(parameter, "janus.mean_radius_km");
    let (parameter, _) = refused_parameter(&edited(&[("mean_radius_km = 89.5", "mean_radius_km = 95.0")]));
    assert_eq!(parameter, "janus.mean_radius_km");
}

#[test]
fn equal_moments_are_refused_before_they_reach_the_rotation() {
    let spherical = [
        ("a_over_mr2 = 0.360", "a_over_mr2 = 0.4"),
        ("b_over_mr2 = 0.407", "b_over_mr2 = 0.4"),
        ("c_over_mr2 = 0.470", "c_over_mr2 = 0.4"),
    ];
    let (parameter, message) = refused_parameter(&edited(&spherical));
    assert_eq!(parameter, "janus.a_over_mr2");
    assert!(message.contains("triaxial"), "{message}");
    // B = C (A < B): refused on B.
    let (parameter, _) = refused_parameter(&edited(&[("b_over_mr2 = 0.407", "b_over_mr2 = 0.470")]));
    assert_eq!(parameter, "janus.b_over_mr2");
    // Above a thin shell's 2/3.
    let (parameter, _) = refused_parameter(&edited(&[("c_over_mr2 = 0.470", "c_over_mr2 = 0.7")]));
    assert_eq!(parameter, "janus.c_over_mr2");
    // (B − A)/C away from tab:observ's 0.100 ± 0.012 (the J2, C22 printed would follow).
    let (parameter, message) = refused_parameter(&edited(&[("b_over_mr2 = 0.407", "b_over_mr2 = 0.437")]));
    assert_eq!(parameter, "janus.b_over_mr2");
    assert!(message.contains("tab:observ"), "{message}");
}

#[test]
fn saturn_zonal_coefficients_keep_physical_magnitudes() {
    for (edit, parameter) in [
        (("j4 = -9.15e-4", "j4 = 1e10"), "saturn.j4"),
        (("j4 = -9.15e-4", "j4 = 9.15e-4"), "saturn.j4"),
        (("j6 = 1.03e-4", "j6 = 1e-2"), "saturn.j6"),
        (("j6 = 1.03e-4", "j6 = -1.03e-4"), "saturn.j6"),
        (("j2 = 1.6298e-2", "j2 = 0.5"), "saturn.j2"),
        (
            ("radius_mean_km = 58232.0", "radius_mean_km = 30000.0"),
            "saturn.radius_mean_km",
        ),
    ] {
        let (found, _) = refused_parameter(&edited(&[edit]));
        assert_eq!(found, parameter, "{edit:?}");
    }
    // A model without J4 and J6 is allowed.
    let text = edited(&[("j4 = -9.15e-4", "j4 = 0.0"), ("j6 = 1.03e-4", "j6 = 0.0")]);
    assert!(Parameters::from_toml_str(&text, ORIGIN).is_ok());
}

#[test]
fn masses_gms_and_observations_are_checked_against_each_other() {
    for (edit, parameter) in [
        // Janus' GM in m³/s² units by mistake: a density of 6e11 kg/m³.
        (("gm_km3_s2 = 0.12660", "gm_km3_s2 = 1.2660e8"), "janus.gm_km3_s2"),
        (
            ("saturn_gm_km3_s2 = 3.7931208e7", "saturn_gm_km3_s2 = 3.8931208e7"),
            "laplace.saturn_gm_km3_s2",
        ),
        (
            ("b_km = { value = 92.5", "b_km = { value = 102.5"),
            "observations.janus.b_km.value",
        ),
        (
            (
                "c_km = { value = 76.3, plus = 1.2",
                "c_km = { value = 76.3, plus = 80.0",
            ),
            "observations.janus.c_km.plus",
        ),
        (
            ("semi_major_axis_km = 185539.0", "semi_major_axis_km = 18553.9"),
            "laplace.perturber[0].semi_major_axis_km",
        ),
        (
            ("sin_inclination = 0.26", "sin_inclination = 1.26"),
            "laplace.perturber[7].sin_inclination",
        ),
        (("name = \"Mimas\"", "name = \"\""), "laplace.perturber[0].name"),
    ] {
        let (found, _) = refused_parameter(&edited(&[edit]));
        assert_eq!(found, parameter, "{edit:?}");
    }
}
