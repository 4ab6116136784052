//! Beyond the paper: "The moments of inertia from the observed librations", the report's
//! artifacts of the inversion of [`crate::inversion`] (the paper's conclusion hopes for it).
//! For each body, observation set (`data/observations.toml`) and prior: the posterior of
//! (B − A)/C through the full model (`equ:Htotal`), beside the same inversion through the
//! closed formula `equ:libfor` (posterior with the same prior and data, and the direct inverse
//! x(γ) = 1/(3 (1 − 2e/γ)) of the observed γ and of γ ± σ), the importance reweighting of the
//! prior sweep of `text:uncertainty_mc` (shape prior only: it is what the sweep draws) and the
//! shape-model value of `tab:observ`, with the number of σ separating the inference from it.
//!
//! Keys: `text:inversion/<Body>:b_minus_a_over_c_<set>_<prior>/<statistic>` (full model),
//! `…_linear_<set>_<prior>/…` (closed formula), `…_reweighted_<set>_shape_prior/…`,
//! `…_closed_form_<set>/…`, `…_shape/value`; all beyond the paper.

use crate::inversion::forward::{linear_b_minus_a_over_c, linear_gamma_deg};
use crate::inversion::grid::{curves_of, GridDefinition, UnitRecord};
use crate::inversion::likelihood::{
    gaussian_likelihood, posterior, reweighted_sweep, sigmas_between, GammaCurves, NoPosterior, Posterior,
    Prior, Summary,
};
use crate::inversion::observations::Observations;
use crate::key::qualified_row;
use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, SeriesStyle, TableRows,
};
use crate::paper::monte_carlo::{SampleOutcome, SampleRecord};
use crate::paper::validations::OrbitInputs;
use crate::params::{Body, Parameters};
use crate::units::Unit;

/// The label and title of the stage's artifacts.
pub const INVERSION_LABELS: [(&str, &str); 2] = [
    (
        "text:inversion",
        "The moments of inertia from the observed librations (beyond the paper)",
    ),
    (
        "fig:inversion",
        "The moments of inertia from the observed librations: prior, likelihood, posterior",
    ),
];

/// One inversion: body × observation set × prior.
#[derive(Debug, Clone)]
pub struct Inversion {
    pub body: Body,
    pub set: String,
    pub prior: Prior,
    pub observed_deg: f64,
    pub sigma_deg: f64,
    pub full: Result<(Posterior, Summary), NoPosterior>,
    /// Forward runs the full-model posterior rests on (Kish).
    pub effective_runs: f64,
    pub linear: Result<(Posterior, Summary), NoPosterior>,
    /// The sweep reweighted (shape prior only): its summary and effective sample size.
    pub reweighted: Option<(Option<Summary>, f64)>,
}

/// Every inversion of the observation file on the grids (Janus, Epimetheus) and the sweeps.
pub fn invert_all(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    grids: &[(GridDefinition, Vec<UnitRecord>); 2],
    sweeps: &[Vec<SampleRecord>; 2],
) -> Vec<Inversion> {
    let mut out = vec![];
    for ((definition, records), sweep) in grids.iter().zip(sweeps) {
        out.extend(invert_body(
            params,
            orbits,
            observations,
            definition,
            records,
            Some(sweep),
        ));
    }
    out
}

/// The inversions of one body's grid (and of its prior sweep, when given).
pub fn invert_body(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    definition: &GridDefinition,
    records: &[UnitRecord],
    sweep: Option<&[SampleRecord]>,
) -> Vec<Inversion> {
    let mut out = vec![];
    {
        let body = definition.body;
        let curves = curves_of(definition, records);
        let shape = params.observed(body).b_minus_a_over_c;
        let e = orbits.body(body).eccentricity;
        let samples: Vec<(f64, Option<f64>)> = sweep
            .unwrap_or(&[])
            .iter()
            .map(|r| {
                let g = match &r.outcome {
                    SampleOutcome::Done(o) => Some(o.abs_gamma_deg),
                    SampleOutcome::Failed { .. } => None,
                };
                (r.inputs.b_minus_a_over_c, g)
            })
            .collect();
        for set in observations.sets() {
            let Some(obs) = observations.of(&set, body) else {
                continue;
            };
            let (g, s) = (obs.gamma_deg, obs.sigma_deg);
            for prior in Prior::BOTH {
                let full = posterior(prior, &shape, |x| curves.likelihood(g, s, x)).map(|p| {
                    let sm = p.summary();
                    (p, sm)
                });
                let effective_runs = full.as_ref().map_or(0.0, |(p, _)| curves.effective_runs(p, g, s));
                let linear = posterior(prior, &shape, |x| {
                    gaussian_likelihood(g, s, linear_gamma_deg(e, x))
                })
                .map(|p| {
                    let sm = p.summary();
                    (p, sm)
                });
                let reweighted =
                    (prior == Prior::ShapeModel && sweep.is_some()).then(|| reweighted_sweep(&samples, g, s));
                out.push(Inversion {
                    body,
                    set: set.clone(),
                    prior,
                    observed_deg: g,
                    sigma_deg: s,
                    full,
                    effective_runs,
                    linear,
                    reweighted,
                });
            }
        }
    }
    out
}

/// One line per inversion of one body's grid (for `report invert --merge`).
pub fn posterior_lines(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    definition: &GridDefinition,
    records: &[UnitRecord],
) -> Vec<String> {
    let shape = params.observed(definition.body).b_minus_a_over_c.value;
    invert_body(params, orbits, observations, definition, records, None)
        .iter()
        .map(|inv| {
            let full = match &inv.full {
                Ok((_, sm)) => format!(
                    "full model {} (runs {:.1}, {:+.2}σ from the shape value {shape:.3})",
                    interval(sm),
                    inv.effective_runs,
                    sm.sigmas_from(shape) * (sm.median - shape).signum()
                ),
                Err(e) => format!("full model: {e}"),
            };
            let linear = match &inv.linear {
                Ok((_, sm)) => format!("equ:libfor {}", interval(sm)),
                Err(e) => format!("equ:libfor: {e}"),
            };
            format!("{} {}: {full}; {linear}", inv.set, inv.prior.slug())
        })
        .collect()
}

fn push_summary(art: &mut Artifact, quantity: &str, sm: &Summary) {
    let label = art.label.clone();
    for (stat, v) in [
        ("median", sm.median),
        ("q16", sm.q16),
        ("q84", sm.q84),
        ("q2.5", sm.q2_5),
        ("q97.5", sm.q97_5),
    ] {
        art.push(RegeneratedValue::new(label.key(quantity, stat), v, Unit::One));
    }
}

fn interval(sm: &Summary) -> String {
    format!(
        "{:.4} [{:.4}, {:.4}] [{:.4}, {:.4}]",
        sm.median, sm.q16, sm.q84, sm.q2_5, sm.q97_5
    )
}

/// The artifacts: `text:inversion` (values, table, notes) and `fig:inversion`. Every inversion
/// is computed first ([`invert_all`]); then come the shape values and direct inverses of each
/// body, each inversion's values and row, the table, the notes and the figure.
pub fn inversion_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    grids: &[(GridDefinition, Vec<UnitRecord>); 2],
    sweeps: &[Vec<SampleRecord>; 2],
) -> Vec<Artifact> {
    let inversions = invert_all(params, orbits, observations, grids, sweeps);
    let mut art = Artifact::new(INVERSION_LABELS[0].0, INVERSION_LABELS[0].1, Section::Discussion);
    let label = art.label.clone();
    art.beyond_paper(&label);
    for body in Body::BOTH {
        push_shape_and_direct_inverses(&mut art, params, orbits, observations, body);
    }
    for inv in &inversions {
        push_inversion_values(&mut art, params, inv);
    }
    art.table = Some(inversion_table(
        inversions.iter().map(|inv| inversion_row(params, inv)).collect(),
    ));
    notes(&mut art, params, grids, &inversions);
    vec![art, figure(params, orbits, observations, grids, &inversions)]
}

/// The shape-model value of `body` and, for each observation set, the direct inverse of
/// `equ:libfor` at the observed γ and at γ ∓ σ (owed where γ has no preimage).
fn push_shape_and_direct_inverses(
    art: &mut Artifact,
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    body: Body,
) {
    let label = art.label.clone();
    let name = body.name();
    let e = orbits.body(body).eccentricity;
    art.push(RegeneratedValue::new(
        label.qualified_key(name, "b_minus_a_over_c_shape", "value"),
        params.observed(body).b_minus_a_over_c.value,
        Unit::One,
    ));
    for set in observations.sets() {
        let Some(obs) = observations.of(&set, body) else {
            continue;
        };
        let q = qualified_row(name, &format!("b_minus_a_over_c_closed_form_{set}"));
        for (stat, g) in [
            ("value", obs.gamma_deg),
            ("at_gamma_minus_sigma", obs.gamma_deg - obs.sigma_deg),
            ("at_gamma_plus_sigma", obs.gamma_deg + obs.sigma_deg),
        ] {
            match linear_b_minus_a_over_c(e, g) {
                Some(x) => {
                    art.push(RegeneratedValue::new(label.key(&q, stat), x, Unit::One));
                }
                None => {
                    art.owe(
                        label.key(&q, stat),
                        format!("γ = {g:.2}° ≥ 0 has no preimage below the 1:1 resonance in equ:libfor"),
                    );
                }
            }
        }
    }
}

/// The rows of the keys of one inversion: full model, closed formula, reweighted sweep.
struct InversionRows {
    full: String,
    linear: String,
    reweighted: String,
}

impl InversionRows {
    fn of(inv: &Inversion) -> Self {
        let name = inv.body.name();
        let (set, prior) = (&inv.set, inv.prior.slug());
        InversionRows {
            full: qualified_row(name, &format!("b_minus_a_over_c_{set}_{prior}")),
            linear: qualified_row(name, &format!("b_minus_a_over_c_linear_{set}_{prior}")),
            reweighted: qualified_row(name, &format!("b_minus_a_over_c_reweighted_{set}_shape_prior")),
        }
    }
}

/// The values of one inversion: the full-model posterior (summary, runs carrying it, σ from
/// the shape value without and with its bar), the same through `equ:libfor`, and the
/// reweighted sweep; a posterior that does not exist is owed with its reason.
fn push_inversion_values(art: &mut Artifact, params: &Parameters, inv: &Inversion) {
    let label = art.label.clone();
    let bar = params.observed(inv.body).b_minus_a_over_c;
    let rows = InversionRows::of(inv);
    let push_separations = |art: &mut Artifact, row: &str, sm: &Summary| {
        art.push(RegeneratedValue::new(
            label.key(row, "sigmas_from_shape"),
            sm.sigmas_from(bar.value),
            Unit::One,
        ));
        art.push(RegeneratedValue::new(
            label.key(row, "sigmas_from_shape_with_its_bar"),
            sigmas_between(sm, &bar),
            Unit::One,
        ));
    };
    match &inv.full {
        Ok((_, sm)) => {
            push_summary(art, &rows.full, sm);
            art.push(RegeneratedValue::new(
                label.key(&rows.full, "ess_runs"),
                inv.effective_runs,
                Unit::One,
            ));
            push_separations(art, &rows.full, sm);
        }
        Err(e) => {
            art.owe(label.row_keys(&rows.full), e.to_string());
        }
    }
    match &inv.linear {
        Ok((_, sm)) => {
            push_summary(art, &rows.linear, sm);
            push_separations(art, &rows.linear, sm);
        }
        Err(e) => {
            art.owe(label.row_keys(&rows.linear), e.to_string());
        }
    }
    if let Some((Some(sm), ess)) = &inv.reweighted {
        push_summary(art, &rows.reweighted, sm);
        art.push(RegeneratedValue::new(
            label.key(&rows.reweighted, "ess"),
            *ess,
            Unit::One,
        ));
    }
}

/// The display row of one inversion, in the columns of [`inversion_table`].
fn inversion_row(params: &Parameters, inv: &Inversion) -> Vec<String> {
    let bar = params.observed(inv.body).b_minus_a_over_c;
    let separations = |sm: &Summary| {
        format!(
            "{:.2} ({:.2})",
            sm.sigmas_from(bar.value),
            sigmas_between(sm, &bar)
        )
    };
    let mut row = vec![format!(
        "{} {} ({:.2}° ± {:.2}°) {}",
        inv.body.name(),
        inv.set,
        inv.observed_deg,
        inv.sigma_deg,
        inv.prior.slug().replace('_', " ")
    )];
    match &inv.full {
        Ok((_, sm)) => row.extend([
            interval(sm),
            format!("{:.1}", inv.effective_runs),
            separations(sm),
        ]),
        Err(_) => row.extend(["-".into(), "-".into(), "-".into()]),
    }
    match &inv.linear {
        Ok((_, sm)) => row.extend([interval(sm), separations(sm)]),
        Err(_) => row.extend(["-".into(), "-".into()]),
    }
    row.push(match &inv.reweighted {
        Some((Some(sm), ess)) => format!("{:.4} [{:.4}, {:.4}], ESS {:.1}", sm.median, sm.q16, sm.q84, ess),
        Some((None, _)) => "no sample carries weight".into(),
        None => "-".into(),
    });
    row.push(format!("{:.3}", bar.value));
    row
}

/// The display table of `text:inversion` with its `rows`.
fn inversion_table(rows: Vec<Vec<String>>) -> TableRows {
    TableRows {
        header: [
            "body, observation set (γ ± 1σ), prior",
            "full model: median [68 %] [95 %]",
            "full model: runs carrying the posterior (Kish)",
            "full model: σ from the shape value (with the shape bar in quadrature)",
            "equ:libfor: median [68 %] [95 %]",
            "equ:libfor: σ from the shape value (with the shape bar in quadrature)",
            "prior sweep reweighted: median [68 %], ESS",
            "shape model (tab:observ)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// The notes of `text:inversion`: the method, the failed forward runs of each body, what the
/// σ from the shape value means, and what the data constrain for Janus.
fn notes(
    art: &mut Artifact,
    params: &Parameters,
    grids: &[(GridDefinition, Vec<UnitRecord>); 2],
    inversions: &[Inversion],
) {
    art.note(method_note(grids));
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        art.note(failed_runs_note(body, &grids[b].1));
    }
    art.note(
        "σ from the shape value: |median − shape value| over the posterior's half-width on the side of the shape value \
         (the data's σ, the prior's included); in brackets, with the shape model's own bar of tab:observ added in \
         quadrature (the two determinations compared as independent). The shape value is that of a homogeneous body \
         (tab:observ, Tiscareno et al. 2009): a (B − A)/C below it is a body whose mass is less spread along its long \
         axis than its shape says, e.g. denser towards the centre; the numbers go no further than the separation.",
    );
    for note in janus_constraint_notes(params, &grids[0], inversions) {
        art.note(note);
    }
}

/// The note on the method: the grids, their runs and steps, the likelihood, the priors and the
/// checks beside the full model.
fn method_note(grids: &[(GridDefinition, Vec<UnitRecord>); 2]) -> String {
    let (d0, _) = &grids[0];
    format!(
        "Beyond the paper, whose conclusion hopes for it: (B − A)/C inferred from the observed γ \
         (data/observations.toml) through the full model. One grid of forward runs per body (seed {}, {} nodes for Janus \
         with {} draws of its (C − A)/C from the semi-axes through equ:cma, {} nodes for Epimetheus, which draws nothing \
         else), each run the damped start and 1997.5–2006.5 run of text:uncertainty_mc at an ABM step of {:.0} min for \
         Janus and {:.0} min for Epimetheus (the longest steps that keep |γ| within 1e-4 of the 15-min value; at longer \
         steps the damped pass fails: tests/inversion_step.rs prints the table), 1/|γ| linear in 1/((B − A)/C) between \
         nodes for each draw (exact for equ:libfor), the likelihood (Gaussian in the signed γ, model γ = −|γ| below the 1:1 \
         resonance) averaged over the draws and integrated against each prior on {} points. A failed run (diverged, \
         left synchronism) has likelihood 0: the observed body librates. Priors: the tab:observ bar as the sweep draws \
         it (split normal, truncated at 3σ), or uniform on [0.01, 1/3). Beside it, the same posterior with equ:libfor as \
         the forward model (e of section 2) and the direct inverse 1/(3 (1 − 2e/γ)); the prior sweep of text:uncertainty_mc \
         reweighted by the likelihood is an independent check (other runs, the 15-min step) of the shape-prior \
         posterior, with its effective sample size.",
        d0.master_seed,
        d0.nodes.len(),
        d0.nuisance_draws,
        grids[1].0.nodes.len(),
        d0.step.step_days() * 1440.0,
        grids[1].0.step.step_days() * 1440.0,
        crate::inversion::likelihood::FINE_POINTS
    )
}

/// The note on the forward runs of `body` that failed (likelihood 0), with where they failed.
fn failed_runs_note(body: Body, records: &[UnitRecord]) -> String {
    let mut failed: Vec<String> = records
        .iter()
        .filter(|r| r.outcome.abs_gamma_deg().is_none())
        .map(|r| format!("{:.4}", r.b_minus_a_over_c))
        .collect();
    let count = failed.len();
    failed.dedup();
    format!(
        "{}: {count} of {} forward runs failed (likelihood 0){}",
        body.name(),
        records.len(),
        if failed.is_empty() {
            ".".to_string()
        } else {
            format!(", at (B − A)/C = {}.", failed.join(", "))
        }
    )
}

/// For each full-model posterior of Janus under the uniform prior: the share of the prior's
/// range its 68 % interval spans, and how far the draws of (C − A)/C move |γ| at its median
/// (what the data constrain and what they do not).
fn janus_constraint_notes(
    params: &Parameters,
    (definition, records): &(GridDefinition, Vec<UnitRecord>),
    inversions: &[Inversion],
) -> Vec<String> {
    let curves = curves_of(definition, records);
    let prior_width = Prior::BroadUniform
        .support(&params.observed(Body::Janus).b_minus_a_over_c)
        .1
        - 0.01;
    let c_minus_a = || records.iter().map(|r| r.c_minus_a_over_c);
    inversions
        .iter()
        .filter(|i| i.body == Body::Janus && i.prior == Prior::BroadUniform)
        .filter_map(|inv| inv.full.as_ref().ok().map(|(_, sm)| (inv, sm)))
        .map(|(inv, sm)| {
            let spread = nuisance_spread(&curves, sm.median);
            format!(
                "Janus, {} (σ = {}°), uniform prior: the 68 % interval spans {:.0} % of the prior's range; at the median, \
                 the draws of (C − A)/C ({} draws, {:.4}–{:.4}) move |γ| by {:.1e}°, {:.1e} of σ: the libration \
                 constrains (B − A)/C and says nothing of (C − A)/C.",
                inv.set,
                inv.sigma_deg,
                100.0 * ((sm.q84 - sm.q16) / prior_width),
                definition.nuisance_draws,
                c_minus_a().fold(f64::INFINITY, f64::min),
                c_minus_a().fold(f64::NEG_INFINITY, f64::max),
                spread,
                spread / inv.sigma_deg
            )
        })
        .collect()
}

/// max − min over the draws of |γ| at `x`.
fn nuisance_spread(curves: &GammaCurves, x: f64) -> f64 {
    let g: Vec<f64> = (0..curves.abs_gamma_deg.len())
        .filter_map(|m| curves.abs_gamma_at(m, x))
        .collect();
    g.iter().copied().fold(f64::NEG_INFINITY, f64::max) - g.iter().copied().fold(f64::INFINITY, f64::min)
}

fn thinned(p: &Posterior, values: &[f64], every: usize) -> (Vec<f64>, Vec<f64>) {
    p.x.iter()
        .zip(values)
        .step_by(every)
        .map(|(a, b)| (*a, *b))
        .unzip()
}

/// A polyline of a figure panel.
fn line(name: impl Into<String>, (x, y): (Vec<f64>, Vec<f64>)) -> Series {
    Series {
        name: name.into(),
        x,
        y,
        style: SeriesStyle::Line,
    }
}

/// `fig:inversion`: for each body, the panel of its posteriors and the panel of γ against
/// (B − A)/C.
fn figure(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    grids: &[(GridDefinition, Vec<UnitRecord>); 2],
    inversions: &[Inversion],
) -> Artifact {
    let mut fig = Artifact::new(INVERSION_LABELS[1].0, INVERSION_LABELS[1].1, Section::Discussion);
    let mut panels = vec![];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        panels.push(posterior_panel(body, observations, inversions));
        panels.push(gamma_panel(params, orbits, observations, &grids[b], body));
    }
    fig.figure = Some(Figure { panels, columns: 2 });
    fig.note(
        "Left: the posteriors of text:inversion (both observation sets, both priors), the shape-model prior and the \
         likelihood under the uniform prior (scaled). Right: the signed γ of the grid's full-model runs (one series per \
         nuisance draw of Janus), equ:libfor, the observed ±1σ bands and the shape-model value.",
    );
    fig
}

/// The panel of the full-model posteriors of `body`, with the shape-model prior (once) and the
/// likelihood of each set under the uniform prior, scaled to the posterior's peak.
fn posterior_panel(body: Body, observations: &Observations, inversions: &[Inversion]) -> Panel {
    let mut series = vec![];
    for inv in inversions.iter().filter(|i| i.body == body) {
        let Ok((p, _)) = &inv.full else {
            continue;
        };
        series.push(line(
            format!("posterior, {} {}", inv.set, inv.prior.slug().replace('_', " ")),
            thinned(p, &p.density, 20),
        ));
        if inv.prior == Prior::ShapeModel && inv.set == observations.sets()[0] {
            series.push(line("shape-model prior (tab:observ)", thinned(p, &p.prior, 20)));
        }
        if inv.prior == Prior::BroadUniform {
            let peak = p.density.iter().copied().fold(0.0, f64::max);
            let lmax = p.likelihood.iter().copied().fold(0.0, f64::max);
            if lmax > 0.0 {
                let scaled: Vec<f64> = p.likelihood.iter().map(|l| l / lmax * peak).collect();
                series.push(line(
                    format!("likelihood, {} (scaled to the posterior's peak)", inv.set),
                    thinned(p, &scaled, 20),
                ));
            }
        }
    }
    Panel {
        frame: PanelFrame::Axes,
        title: format!("{}: prior, likelihood and posterior of (B − A)/C", body.name()),
        x_label: "(B − A)/C".into(),
        y_label: "density".into(),
        series,
    }
}

/// The panel of γ against (B − A)/C of `body`: the grid's full-model runs, `equ:libfor`, the
/// observed ±1σ levels and the shape-model value.
fn gamma_panel(
    params: &Parameters,
    orbits: &OrbitInputs,
    observations: &Observations,
    (definition, records): &(GridDefinition, Vec<UnitRecord>),
    body: Body,
) -> Panel {
    let mut series = grid_gamma_series(&curves_of(definition, records));
    let ymin = series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold(0.0, f64::min);
    let e = orbits.body(body).eccentricity;
    series.push(line(
        "equ:libfor",
        (0..200)
            .map(|i| 0.01 + (1.0 / 3.0 - 0.012) * i as f64 / 199.0)
            .map(|x| (x, linear_gamma_deg(e, x)))
            .filter(|(_, g)| *g >= 1.5 * ymin)
            .unzip(),
    ));
    for set in observations.sets() {
        if let Some(obs) = observations.of(&set, body) {
            for (label, level) in [
                ("−1σ", obs.gamma_deg - obs.sigma_deg),
                ("+1σ", obs.gamma_deg + obs.sigma_deg),
            ] {
                series.push(line(
                    format!("observed γ {label}, {set}"),
                    (vec![0.01, 1.0 / 3.0], vec![level, level]),
                ));
            }
        }
    }
    let shape = params.observed(body).b_minus_a_over_c.value;
    series.push(line(
        "shape-model (B − A)/C",
        (vec![shape, shape], vec![1.5 * ymin, 0.0]),
    ));
    Panel {
        frame: PanelFrame::Axes,
        title: format!("{}: γ against (B − A)/C, with the observed bands", body.name()),
        x_label: "(B − A)/C".into(),
        y_label: "γ (deg)".into(),
        series,
    }
}

/// The signed γ (deg) of the grid's full-model runs below the 1:1 resonance, one series of
/// points per nuisance draw.
fn grid_gamma_series(curves: &GammaCurves) -> Vec<Series> {
    (0..curves.abs_gamma_deg.len())
        .map(|m| {
            let (x, y): (Vec<f64>, Vec<f64>) = curves
                .nodes
                .iter()
                .zip(&curves.abs_gamma_deg[m])
                .filter_map(|(x, g)| g.map(|g| (*x, -g)))
                .filter(|(x, _)| *x < 1.0 / 3.0)
                .unzip();
            Series {
                name: if m == 0 {
                    "full model γ (grid runs)".into()
                } else {
                    format!("full model γ, nuisance draw {m}")
                },
                x,
                y,
                style: SeriesStyle::Points,
            }
        })
        .collect()
}
