//! The inversion of the observed librations (src/inversion/): a synthetic γ made by the full
//! model at a known (B − A)/C is recovered within the posterior's 1σ; with `equ:libfor` in place
//! of the full model at the grid nodes, the posterior is the closed-form inversion; the sharded
//! grid merges to the same bytes whatever the split, and a killed shard resumes; a bad
//! observation file is refused with the entry named.

use janus_epimetheus::inversion::forward::{
    full_model_gamma, inversion_step, linear_b_minus_a_over_c, linear_gamma_deg, nominal_c_minus_a_over_c,
    ForwardOutcome,
};
use janus_epimetheus::inversion::grid::{GridDefinition, UnitRecord};
use janus_epimetheus::inversion::likelihood::{posterior, trapezoid, GammaCurves, Prior};
use janus_epimetheus::inversion::observations::Observations;
use janus_epimetheus::paper::monte_carlo::{Sampling, StudyPlan};
use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::pipeline::Pipeline;
use janus_epimetheus::report::invert_sweep::{merge, merged_file, run_shard, shard_file};
use janus_epimetheus::report::sweep::Shard;

#[test]
fn a_synthetic_gamma_of_the_full_model_is_recovered_within_its_posterior_sigma() {
    let pipeline = Pipeline::paper_default().expect("the paper's parameters");
    let body = Body::Epimetheus;
    let ctx = pipeline
        .study_context(body, 1, Sampling::SplitNormal, StudyPlan::default())
        .expect("study");
    let k = nominal_c_minus_a_over_c(pipeline.params(), body);
    let step = inversion_step(body);
    let truth = 0.2735;
    let observed = -full_model_gamma(&ctx, truth, k, step)
        .abs_gamma_deg()
        .expect("a libration");
    let nodes: Vec<f64> = (0..6).map(|j| 0.255 + 0.008 * j as f64).collect();
    let row: Vec<Option<f64>> = nodes
        .iter()
        .map(|&x| full_model_gamma(&ctx, x, k, step).abs_gamma_deg())
        .collect();
    assert!(row.iter().all(Option::is_some), "{row:?}");
    let curves = GammaCurves {
        nodes,
        abs_gamma_deg: vec![row],
    };
    let sigma = 0.1;
    let shape = pipeline.params().observed(body).b_minus_a_over_c;
    for prior in Prior::BOTH {
        let post = posterior(prior, &shape, |x| curves.likelihood(observed, sigma, x)).unwrap();
        assert!((trapezoid(&post.x, &post.density) - 1.0).abs() < 1e-12);
        let s = post.summary();
        println!("{prior:?}: truth {truth}, γ = {observed:.4}° ± {sigma}°, posterior {s:?}");
        assert!(s.q16 <= truth && truth <= s.q84, "{prior:?}: {s:?}");
        assert!(
            s.q84 - s.q16 < 0.01,
            "{prior:?}: σ = 0.1° should pin (B − A)/C: {s:?}"
        );
    }
}

#[test]
fn with_equ_libfor_at_the_nodes_the_posterior_is_the_closed_form_inversion() {
    let params = Parameters::paper_default().unwrap();
    let e = 0.0098;
    for (body, observed, sigma) in [(Body::Epimetheus, -6.0, 0.02), (Body::Janus, -0.39, 0.002)] {
        let def = GridDefinition::default_for(&params, body, 1);
        let row: Vec<Option<f64>> = def.nodes.iter().map(|&x| Some(-linear_gamma_deg(e, x))).collect();
        let curves = GammaCurves {
            nodes: def.nodes.clone(),
            abs_gamma_deg: vec![row],
        };
        let shape = params.observed(body).b_minus_a_over_c;
        let post = posterior(Prior::BroadUniform, &shape, |x| {
            curves.likelihood(observed, sigma, x)
        })
        .unwrap();
        let s = post.summary();
        let centre = linear_b_minus_a_over_c(e, observed).unwrap();
        // 68 % of a Gaussian in γ: γ ± 0.9945σ, mapped through the closed-form inverse.
        let lo = linear_b_minus_a_over_c(e, observed - 0.994_458 * sigma).unwrap();
        let hi = linear_b_minus_a_over_c(e, observed + 0.994_458 * sigma).unwrap();
        let half = 0.5 * (hi - lo).abs();
        println!(
            "{}: closed form {centre:.6} [{lo:.6}, {hi:.6}], posterior {s:?}",
            body.name()
        );
        assert!((s.median - centre).abs() < 0.02 * half, "{s:?} against {centre}");
        assert!((s.q16 - lo.min(hi)).abs() < 0.03 * half, "{s:?} against {lo}");
        assert!((s.q84 - lo.max(hi)).abs() < 0.03 * half, "{s:?} against {hi}");
    }
}

/// A cheap stand-in for the run of one unit: |γ| of equ:libfor, a failure above 0.33.
fn stub_unit(def: &GridDefinition, unit: u64) -> UnitRecord {
    let (node, draw) = def.node_and_draw(unit);
    let x = def.nodes[node];
    UnitRecord {
        body: def.body,
        master_seed: def.master_seed,
        unit,
        node,
        draw,
        b_minus_a_over_c: x,
        c_minus_a_over_c: 0.2 + 0.001 * draw as f64,
        outcome: if x > 0.33 {
            ForwardOutcome::Failed {
                reason: "stub: past the resonance".into(),
            }
        } else {
            let g = -linear_gamma_deg(0.0098, x) * (1.0 + 0.01 * draw as f64);
            ForwardOutcome::Librating {
                abs_gamma_deg: g,
                plateaus_deg: [g, g],
            }
        },
    }
}

#[test]
fn three_shards_merge_to_the_single_shard_bytes_and_a_killed_shard_resumes() {
    let params = Parameters::paper_default().unwrap();
    let def = GridDefinition::default_for(&params, Body::Janus, 5);
    let single = tempfile::tempdir().unwrap();
    run_shard(single.path(), &def, Shard::ALL, &|u| stub_unit(&def, u)).unwrap();
    merge(single.path()).unwrap();
    let split = tempfile::tempdir().unwrap();
    for index in 0..3 {
        let shard = Shard { index, count: 3 };
        run_shard(split.path(), &def, shard, &|u| stub_unit(&def, u)).unwrap();
    }
    // Kill shard 1 mid-line, then resume it: only the lost units are computed again.
    let file = shard_file(split.path(), Body::Janus, Shard { index: 1, count: 3 });
    let text = std::fs::read_to_string(&file).unwrap();
    let cut = text.len() - text.lines().last().unwrap().len() / 2 - 1;
    std::fs::write(&file, &text[..cut]).unwrap();
    let (_, computed) = run_shard(split.path(), &def, Shard { index: 1, count: 3 }, &|u| {
        stub_unit(&def, u)
    })
    .unwrap();
    assert_eq!(computed, 1);
    merge(split.path()).unwrap();
    let a = std::fs::read(merged_file(single.path(), Body::Janus)).unwrap();
    let b = std::fs::read(merged_file(split.path(), Body::Janus)).unwrap();
    assert_eq!(a, b);
    // A missing shard is named.
    std::fs::remove_file(shard_file(
        split.path(),
        Body::Janus,
        Shard { index: 2, count: 3 },
    ))
    .unwrap();
    let err = merge(split.path()).unwrap_err().to_string();
    assert!(err.contains("Janus: ") && err.contains("units missing"), "{err}");
}

#[test]
fn a_bad_observation_file_is_refused_naming_the_file_and_the_entry() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("obs.toml");
    let text = janus_epimetheus::inversion::observations::DEFAULT_OBSERVATIONS_TOML.replacen(
        "sigma_deg = 0.6",
        "sigma_deg = -0.6",
        1,
    );
    std::fs::write(&path, text).unwrap();
    let err = Observations::from_toml_file(&path).unwrap_err().to_string();
    assert_eq!(
        err,
        format!(
            "observation file {}: entry `lainey2023-epimetheus`: `sigma_deg` must be a positive finite number, got -0.6",
            path.display()
        )
    );
}
