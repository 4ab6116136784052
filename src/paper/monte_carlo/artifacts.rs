//! The report's artifacts of the Monte Carlo study (module [`super`]): `text:uncertainty_mc`
//! (the statistics per body and quantity, keyed, with their order-statistic intervals, the
//! failure count, a table beside the closed-form propagation of `tab:uncert`, and notes on the
//! method, the failures, unsteady librations and the observed γ) and `fig:uncertainty_mc` (the
//! |γ| distribution of Epimetheus, and |γ| against (B − A)/C for every sample over the closed
//! formula of `fig:errepime`: `equ:libfor` with `equ:omegu`). Built in four steps: compute (the
//! statistics and the propagated bars), values, rows, notes; then the figure.

use super::sample::{SampleRecord, StudyPlan, UNSTEADY_PLATEAU_FRACTION};
use super::statistics::{
    consistent_interval, quantity_statistics, QuantileEstimate, QuantileLevel, StudyQuantity, StudyStatistics,
};
use crate::analytic::librations::{free_longitudinal_frequency, physical_libration_amplitude};
use crate::key::Label;
use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, RegeneratedValue, Section, Series, SeriesStyle, TableRows,
};
use crate::paper::discussion::{propagated_uncertainties, PropagatedUncertainty};
use crate::paper::validations::{OrbitInputs, ValidationError};
use crate::params::{Body, Parameters};
use crate::units::{Unit, ARCSEC_PER_RAD, DEG_PER_RAD};

/// A value of the published tables shown beside the study (display only: read by the stage
/// from `data/published/`, never an input of a computation): the paper's `tab:uncert` cell or
/// an observation, as (value, minus, plus) in its unit.
pub type ShownInterval = (f64, f64, f64);

/// The observation the study is held against, per body [Janus, Epimetheus].
#[derive(Debug, Clone, Default)]
pub struct ShownBeside {
    /// The observed γ (deg) of `data/parameters.toml` (Tiscareno et al. 2009, quoted in
    /// `tab:compobserv`): (value, minus, plus).
    pub observed_gamma_deg: [Option<ShownInterval>; 2],
}

/// What the artifacts show, computed once from the records: the statistics of each body's
/// sweep and the closed-form propagation of the same bars (`tab:uncert`), [Janus, Epimetheus].
struct Computed<'a> {
    records: &'a [Vec<SampleRecord>; 2],
    statistics: [StudyStatistics; 2],
    propagated: [PropagatedUncertainty; 2],
}

/// The label of the study's numbers.
const MC_LABEL: &str = "text:uncertainty_mc";

fn compute<'a>(
    params: &Parameters,
    orbits: &OrbitInputs,
    records: &'a [Vec<SampleRecord>; 2],
) -> Result<Computed<'a>, ValidationError> {
    Ok(Computed {
        records,
        statistics: [0, 1].map(|b| quantity_statistics(Body::BOTH[b], &records[b])),
        propagated: propagated_uncertainties(params, orbits)?,
    })
}

/// The keyed values of `text:uncertainty_mc`: per body the sample and failure counts, then per
/// quantity each quantile with the ends of its 95 % interval that N bounds.
fn values(computed: &Computed) -> Vec<RegeneratedValue> {
    let label = Label::new(MC_LABEL);
    let mut out = vec![];
    for (body, stats) in Body::BOTH.into_iter().zip(&computed.statistics) {
        let name = body.name();
        out.push(RegeneratedValue::new(
            label.qualified_key(name, "samples", "count"),
            stats.samples as f64,
            Unit::One,
        ));
        out.push(RegeneratedValue::new(
            label.qualified_key(name, "failures", "count"),
            stats.failures.len() as f64,
            Unit::One,
        ));
        for q in &stats.quantities {
            for (level, e) in QuantileLevel::ALL.iter().zip(&q.quantiles) {
                let stat = level.key_name();
                let key = |suffix: &str| {
                    label.qualified_key(name, q.quantity.key_name(), format!("{stat}{suffix}"))
                };
                out.push(RegeneratedValue::new(key(""), e.value, q.unit));
                if let Some(v) = e.lower {
                    out.push(RegeneratedValue::new(key("_ci95_low"), v, q.unit));
                }
                if let Some(v) = e.upper {
                    out.push(RegeneratedValue::new(key("_ci95_high"), v, q.unit));
                }
            }
        }
    }
    out
}

/// "value [lower, upper]" of a quantile, "unbounded" for a side N does not bound.
fn fmt_quantile(q: &QuantileEstimate, decimals: usize) -> String {
    let side = |b: Option<f64>| b.map_or("unbounded".to_string(), |v| format!("{v:.decimals$}"));
    format!("{:.decimals$} [{}, {}]", q.value, side(q.lower), side(q.upper))
}

/// The closed-form propagation's cell of a quantity: centre [bar ends], in the quantity's unit
/// (none for T_u, which `tab:uncert` does not propagate; the mean obliquity for Janus only).
fn propagated_cell(propagated: &PropagatedUncertainty, quantity: StudyQuantity) -> Option<String> {
    let abs_deg = |i: &crate::analytic::error_propagation::AsymmetricInterval| {
        format!(
            "{:.3} [{:.3}, {:.3}]",
            i.value.abs() * DEG_PER_RAD,
            i.upper.abs().min(i.lower.abs()) * DEG_PER_RAD,
            i.upper.abs().max(i.lower.abs()) * DEG_PER_RAD
        )
    };
    match quantity {
        StudyQuantity::AbsGamma => Some(abs_deg(&propagated.gamma_rad)),
        StudyQuantity::AbsPsi => Some(abs_deg(&propagated.psi_rad)),
        StudyQuantity::MeanObliquity => propagated.mean_obliquity_rad.map(|i| {
            format!(
                "{:.3} [{:.3}, {:.3}]",
                i.value * ARCSEC_PER_RAD,
                i.lower * ARCSEC_PER_RAD,
                i.upper * ARCSEC_PER_RAD
            )
        }),
        StudyQuantity::FreePeriodU => None,
    }
}

/// Our full table: per body and quantity the median, the 16–84 % and 2.5–97.5 % quantiles with
/// their intervals, and the closed-form propagation beside them.
fn rows(computed: &Computed) -> TableRows {
    let mut rows = vec![];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        for q in &computed.statistics[b].quantities {
            let d = if q.unit == Unit::Day { 5 } else { 3 };
            let range = |lo: QuantileLevel, hi: QuantileLevel| {
                format!("{} – {}", fmt_quantile(q.at(lo), d), fmt_quantile(q.at(hi), d))
            };
            rows.push(vec![
                format!("{} {} ({})", body.name(), q.quantity, q.unit),
                fmt_quantile(q.at(QuantileLevel::Median), d),
                range(QuantileLevel::Q16, QuantileLevel::Q84),
                range(QuantileLevel::Q2_5, QuantileLevel::Q97_5),
                propagated_cell(&computed.propagated[b], q.quantity).unwrap_or_else(|| "-".into()),
            ]);
        }
    }
    TableRows {
        header: [
            "quantity",
            "median [95 % interval]",
            "16 % – 84 % quantiles [95 % intervals]",
            "2.5 % – 97.5 % quantiles [95 % intervals]",
            "ours, closed formulas (tab:uncert): centre [bar ends]",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// How each sample is drawn, run and measured.
fn method_note(plan: &StudyPlan) -> String {
    format!(
        "Beyond the paper, which judged this too costly: every sample is a run of the full model (equ:Htotal, ABM10, step \
         1/96 d) along the spline of the ephemeris of section 2, with (B − A)/C drawn in its tab:observ bar (split normal, \
         the printed half-widths as 1σ each side, truncated at 3σ), and for Janus (C − A)/C from semi-axes drawn in their \
         bars through equ:cma (shifted to the tab:param value, as tab:uncert reads it); for Epimetheus (C − A)/C is not \
         drawn (equ:cma does not hold for it): B and C of tab:param are kept and A follows (B − A)/C. J2 and C22 follow \
         the moments, and every varied parameter set passes the validation of data/parameters.toml. Each run: damped \
         pass of {} d at {}/d and undamped pass back (as fig:errepime), then a final run {:.1}–{:.1} (three swaps). \
         |γ| and |ψ| are the mean over the two plateaus of tab:forlongi of the main short-period line (NAFF), the mean \
         obliquity the time mean of ε over the final run, T_u the period of the free line of ψ in an excited run of {} d \
         that the damped run does not show. A longer final run (`report sweep --final-end-year`) leaves |γ|, |ψ| and \
         T_u as they are (they are measured on the fixed plateaus and on the excited run, which it does not change); \
         only the mean obliquity, a time mean over the whole final run, depends on the run's length, and such a sweep \
         measures by how much.",
        plan.damping_days,
        plan.damping_rate_per_day,
        plan.final_span_years.0,
        plan.final_span_years.1,
        plan.excited_days
    )
}

/// What N bounds, and how to raise it.
fn sample_count_note(n_samples: usize) -> String {
    format!(
        "N = {n_samples} samples per body. In our full table each quantile is the interpolated order statistic; in brackets, the \
         distribution-free 95 % interval of the true quantile (order statistics X_(r), X_(s) with binomial ranks): it \
         states the sampling error of N honestly, and \"unbounded\" says that N is too small to bound that side (the \
         2.5/97.5 % quantiles need N ≥ 146 for two-sided bounds). More samples: report --mc-samples N, or a sharded \
         `report sweep` (README)."
    )
}

/// Per body, its failed samples (the first eight with their errors), or that none failed.
fn failure_notes(computed: &Computed) -> Vec<String> {
    Body::BOTH
        .into_iter()
        .zip(&computed.statistics)
        .map(|(body, stats)| {
            let name = body.name();
            if stats.failures.is_empty() {
                return format!("{name}: no failed sample out of {}.", stats.samples);
            }
            let list: Vec<String> = stats
                .failures
                .iter()
                .take(8)
                .map(|f| format!("#{} at (B − A)/C = {:.4}: {}", f.index, f.b_minus_a_over_c, f.error))
                .collect();
            format!(
                "{name}: {} failed sample(s) out of {}, kept out of the quantiles (which are therefore conditional on a \
                 synchronous libration): {}.",
                stats.failures.len(),
                stats.samples,
                list.join("; ")
            )
        })
        .collect()
}

/// Per body, the successful samples whose two plateaus disagree (a libration that is not a
/// steady forced response), when there are any.
fn unsteady_notes(computed: &Computed) -> Vec<String> {
    let mut notes = vec![];
    for (body, records) in Body::BOTH.into_iter().zip(computed.records) {
        let unsteady: Vec<(u64, f64, [f64; 2])> = records
            .iter()
            .filter_map(|r| {
                let o = r.outputs()?;
                let [g0, g1] = o.gamma_plateaus_deg;
                ((g0 - g1).abs() > UNSTEADY_PLATEAU_FRACTION * o.abs_gamma_deg).then_some((
                    r.index,
                    r.inputs.b_minus_a_over_c,
                    o.gamma_plateaus_deg,
                ))
            })
            .collect();
        if unsteady.is_empty() {
            continue;
        }
        let list: Vec<String> = unsteady
            .iter()
            .take(8)
            .map(|(k, x, g)| format!("#{k} at (B − A)/C = {x:.4}: {:.2}° and {:.2}°", g[0], g[1]))
            .collect();
        notes.push(format!(
            "{}: {} successful sample(s) whose |γ| differs by more than {:.0} % between the two plateaus (kept in the \
             quantiles): {}. For Janus these sit near (B − A)/C = 1/12, where ω_u = n/2 (T_u twice the orbital \
             period): a 2:1 secondary resonance of the model that the closed formulas do not have.",
            body.name(),
            unsteady.len(),
            100.0 * UNSTEADY_PLATEAU_FRACTION,
            list.join("; ")
        ));
    }
    notes
}

/// The observed γ of Epimetheus against the full model: the (B − A)/C interval its band
/// allows, beside the `tab:observ` bar.
fn observed_gamma_note(params: &Parameters, computed: &Computed, shown: &ShownBeside) -> Option<String> {
    let (v, minus, plus) = shown.observed_gamma_deg[1]?;
    let band = (v.abs() - plus, v.abs() + minus);
    let (lo, hi) = consistent_interval(&computed.records[1], band);
    let at = |x: Option<f64>, side: &str| {
        x.map_or(format!("beyond the sampled range ({side})"), |x| {
            format!("{x:.4}")
        })
    };
    let bar = params.observed(Body::Epimetheus).b_minus_a_over_c;
    Some(format!(
        "The observed γ of Epimetheus (tab:compobserv, Tiscareno et al. 2009: {v} ± {minus}°, shown, not an input) \
         against the full model: |γ| lies in [{:.1}°, {:.1}°] for (B − A)/C between {} and {}, by interpolation of \
         the samples sorted by (B − A)/C; the tab:observ bar is [{:.3}, {:.3}] about {:.3}. The rest of the bar gives \
         a larger |γ| than observed.",
        band.0,
        band.1,
        at(lo, "low end"),
        at(hi, "high end"),
        bar.lower(),
        bar.upper(),
        bar.value
    ))
}

/// The notes of `text:uncertainty_mc`, in the order the report prints them.
fn notes(params: &Parameters, plan: &StudyPlan, shown: &ShownBeside, computed: &Computed) -> Vec<String> {
    let mut notes = vec![
        method_note(plan),
        sample_count_note(computed.statistics[1].samples),
    ];
    notes.extend(failure_notes(computed));
    notes.extend(unsteady_notes(computed));
    notes.extend(observed_gamma_note(params, computed, shown));
    notes
}

/// Epimetheus' samples: ((B − A)/C, |γ|) of the successful ones, (B − A)/C of the failed ones.
fn epimetheus_points(computed: &Computed) -> (Vec<(f64, f64)>, Vec<f64>) {
    let records = &computed.records[1];
    let done = records
        .iter()
        .filter_map(|r| r.outputs().map(|o| (r.inputs.b_minus_a_over_c, o.abs_gamma_deg)))
        .collect();
    let failed = records
        .iter()
        .filter(|r| r.error().is_some())
        .map(|r| r.inputs.b_minus_a_over_c)
        .collect();
    (done, failed)
}

/// The histogram of |γ| of Epimetheus (16 bins over the sampled range) with its 16 %, median and
/// 84 % quantiles as vertical lines labelled with their values.
fn gamma_histogram_panel(computed: &Computed) -> Panel {
    let gammas: Vec<f64> = epimetheus_points(computed).0.iter().map(|p| p.1).collect();
    let (gmin, gmax) = gammas
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| {
            (a.min(g), b.max(g))
        });
    let bins = 16usize;
    let width = if gmax > gmin {
        (gmax - gmin) / bins as f64
    } else {
        1.0
    };
    let mut counts = vec![0usize; bins];
    for g in &gammas {
        counts[(((g - gmin) / width) as usize).min(bins - 1)] += 1;
    }
    let bin_centres: Vec<f64> = (0..bins).map(|k| gmin + (k as f64 + 0.5) * width).collect();
    let peak = counts.iter().copied().max().unwrap_or(1) as f64;
    let gamma = computed.statistics[1].of(StudyQuantity::AbsGamma);
    let mut series = vec![Series {
        name: format!("|γ| of Epimetheus, {} full-model samples", gammas.len()),
        x: bin_centres,
        y: counts.iter().map(|&c| c as f64).collect(),
        style: SeriesStyle::Bars { width },
    }];
    for (label, level) in [
        ("16 %", QuantileLevel::Q16),
        ("median", QuantileLevel::Median),
        ("84 %", QuantileLevel::Q84),
    ] {
        let q = gamma.at(level);
        series.push(Series {
            name: format!("{label}: {:.2}°", q.value),
            x: vec![q.value],
            y: vec![peak],
            style: SeriesStyle::VerticalLine,
        });
    }
    Panel {
        title: "Distribution of |γ| of Epimetheus (full model)".into(),
        x_label: "|γ| (deg)".into(),
        y_label: "samples per bin".into(),
        series,
        frame: PanelFrame::Axes,
    }
}

/// |γ| of Epimetheus' samples against (B − A)/C over the closed formula (`equ:libfor` with
/// `equ:omegu`, drawn up to twice the largest sample: it diverges at 1/3), the failed samples at
/// 0 and the observed band.
fn gamma_against_moments_panel(
    orbits: &OrbitInputs,
    shown: &ShownBeside,
    computed: &Computed,
) -> Result<Panel, ValidationError> {
    let (done, failed_x) = epimetheus_points(computed);
    let gammas: Vec<f64> = done.iter().map(|p| p.1).collect();
    let orbit = orbits.body(Body::Epimetheus);
    let (n, e) = (orbit.mean_motion_rad_per_year, orbit.eccentricity);
    let (xlo, xhi) = done
        .iter()
        .map(|p| p.0)
        .chain(failed_x.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (xlo, xhi) = if xlo.is_finite() {
        (xlo, xhi.min(1.0 / 3.0 - 2e-3))
    } else {
        (0.25, 0.33)
    };
    let cap = 2.0 * gammas.iter().copied().fold(10.0, f64::max);
    let (mut curve_x, mut curve_y) = (Vec::with_capacity(200), Vec::with_capacity(200));
    for x in (0..200).map(|k| xlo + (xhi - xlo) * k as f64 / 199.0) {
        let y = physical_libration_amplitude(e, n, free_longitudinal_frequency(n, x)?)?.abs() * DEG_PER_RAD;
        if y <= cap {
            curve_x.push(x);
            curve_y.push(y);
        }
    }
    let mut series = vec![
        Series::line(
            "|γ|, closed formula of the forced libration (the sensitivity figure's curve)",
            curve_x,
            curve_y,
        ),
        Series::points(
            "|γ| full-model samples",
            done.iter().map(|p| p.0).collect(),
            gammas,
        ),
    ];
    if !failed_x.is_empty() {
        let zeros = vec![0.0; failed_x.len()];
        series.push(Series::points("failed samples (at |γ| = 0)", failed_x, zeros));
    }
    if let Some((v, minus, plus)) = shown.observed_gamma_deg[1] {
        for (label, level) in [
            ("observed |γ| − 1σ", v.abs() - plus),
            ("observed |γ| + 1σ", v.abs() + minus),
        ] {
            series.push(Series::line(
                format!("{label} (Tiscareno et al. 2009)"),
                vec![xlo, xhi],
                vec![level, level],
            ));
        }
    }
    Ok(Panel {
        title: "|γ| of Epimetheus against (B − A)/C".into(),
        x_label: "(B − A)/C".into(),
        y_label: "|γ| (deg)".into(),
        series,
        frame: PanelFrame::Axes,
    })
}

/// `fig:uncertainty_mc`: the two panels side by side.
fn figure_artifact(
    orbits: &OrbitInputs,
    shown: &ShownBeside,
    computed: &Computed,
) -> Result<Artifact, ValidationError> {
    let mut fig = Artifact::new(
        "fig:uncertainty_mc",
        "Uncertainties from the full model: |γ| of Epimetheus",
        Section::Discussion,
    );
    fig.figure = Some(Figure {
        panels: vec![
            gamma_histogram_panel(computed),
            gamma_against_moments_panel(orbits, shown, computed)?,
        ],
        columns: 2,
    });
    fig.note("Each point is one sample of text:uncertainty_mc; the curve is equ:libfor with equ:omegu (fig:errepime). The full model saturates below the linear formula near the upper end of the bar (the pendulum detunes from the forcing).");
    Ok(fig)
}

/// The artifacts of the section "Uncertainties from the full model": `text:uncertainty_mc` and
/// `fig:uncertainty_mc` (see the module).
pub fn uncertainty_mc_artifacts(
    params: &Parameters,
    orbits: &OrbitInputs,
    records: &[Vec<SampleRecord>; 2],
    plan: &StudyPlan,
    shown: &ShownBeside,
) -> Result<Vec<Artifact>, ValidationError> {
    let computed = compute(params, orbits, records)?;
    let mut art = Artifact::new(
        Label::new(MC_LABEL),
        "Uncertainties from the full model (beyond the paper)",
        Section::Discussion,
    );
    let every_value = art.label.all_keys();
    art.beyond_paper(every_value);
    art.values = values(&computed);
    art.table = Some(rows(&computed));
    art.notes = notes(params, plan, shown, &computed);
    Ok(vec![art, figure_artifact(orbits, shown, &computed)?])
}

#[cfg(test)]
mod tests {
    use super::super::sample::{SampleError, SampleOutcome, SampleOutputs};
    use super::super::sampling::{draw_inputs, sample_rng, Sampling};
    use super::*;
    use crate::paper::validations::BodyOrbitInputs;

    /// Epimetheus-like orbit inputs for both bodies (n, e of the paper's orbit, Ω̇ < 0).
    fn orbits() -> OrbitInputs {
        let body = BodyOrbitInputs {
            mean_motion_rad_per_year: 3305.0,
            node_rate_rad_per_year: -2.26,
            pericentre_rate_rad_per_year: 2.27,
            inclination_rad: 0.0061,
            eccentricity: 0.0098,
            semi_major_axis_km: 151_410.0,
        };
        OrbitInputs { bodies: [body, body] }
    }

    /// `n` records of each body with their drawn inputs; |γ| from the closed formula's shape,
    /// and every fourth sample failed.
    fn records(params: &Parameters, n: u64) -> [Vec<SampleRecord>; 2] {
        Body::BOTH.map(|body| {
            (0..n)
                .map(|k| {
                    let (inputs, _) =
                        draw_inputs(params, body, Sampling::SplitNormal, &mut sample_rng(3, body, k))
                            .unwrap();
                    let x = inputs.b_minus_a_over_c;
                    let g = (2.0 * 0.0098 * 3.0 * x / (1.0 - 3.0 * x)).abs().to_degrees();
                    let outcome = if k % 4 == 3 {
                        SampleOutcome::Failed {
                            error: SampleError::NoFreeLine,
                        }
                    } else {
                        SampleOutcome::Done(SampleOutputs {
                            abs_gamma_deg: g,
                            gamma_plateaus_deg: [g, g],
                            abs_psi_deg: 0.5 * g,
                            mean_obliquity_arcsec: 5.0 + x,
                            free_period_u_days: 0.7 / x.sqrt(),
                        })
                    };
                    SampleRecord {
                        body,
                        index: k,
                        master_seed: 3,
                        seed: String::new(),
                        sampling: Sampling::SplitNormal,
                        inputs,
                        outcome,
                    }
                })
                .collect()
        })
    }

    #[test]
    fn the_values_hold_every_quantile_and_only_the_interval_ends_that_n_bounds() {
        let params = Parameters::paper_default().unwrap();
        let records = records(&params, 20);
        let computed = compute(&params, &orbits(), &records).unwrap();
        let values = values(&computed);
        let value_at = |key: crate::key::ResultKey| values.iter().find(|v| v.key == key).map(|v| v.value);
        let value = |key: &str| value_at(key.parse().unwrap());
        assert_eq!(value("text:uncertainty_mc/Epimetheus:samples/count"), Some(20.0));
        assert_eq!(value("text:uncertainty_mc/Janus:failures/count"), Some(5.0));
        // 15 successes: the median is bounded on both sides, the 2.5 % quantile on neither.
        for suffix in ["", "_ci95_low", "_ci95_high"] {
            let key = Label::new(MC_LABEL).qualified_key("Janus", "T_u", format!("median{suffix}"));
            assert!(value_at(key).is_some());
        }
        assert!(value("text:uncertainty_mc/Janus:abs_gamma/q2.5").is_some());
        assert!(value("text:uncertainty_mc/Janus:abs_gamma/q2.5_ci95_low").is_none());
        let median = value("text:uncertainty_mc/Epimetheus:abs_gamma/median").unwrap();
        let stats = &computed.statistics[1];
        assert_eq!(
            median,
            stats.of(StudyQuantity::AbsGamma).at(QuantileLevel::Median).value
        );
        // Each quantity's row beside its closed form; T_u has none, Epimetheus no obliquity.
        let table = rows(&computed);
        assert_eq!(table.rows.len(), 8);
        assert!(table.rows[3][4] == "-" && table.rows[6][4] == "-" && table.rows[7][4] == "-");
        assert!(table.rows[2][4] != "-" && table.rows[2][1].contains('['));
    }

    #[test]
    fn the_notes_name_the_failures_and_the_figure_shows_every_sample() {
        let params = Parameters::paper_default().unwrap();
        let records = records(&params, 12);
        let shown = ShownBeside {
            observed_gamma_deg: [None, Some((-5.9, 1.2, 1.2))],
        };
        let artifacts =
            uncertainty_mc_artifacts(&params, &orbits(), &records, &StudyPlan::default(), &shown).unwrap();
        let notes = &artifacts[0].notes;
        let failures = notes
            .iter()
            .find(|n| n.starts_with("Epimetheus: 3 failed sample(s) out of 12"))
            .expect("the failure note");
        assert!(
            failures.contains("#3 at (B − A)/C = ")
                && failures.contains(&SampleError::NoFreeLine.to_string())
        );
        assert!(notes
            .iter()
            .any(|n| n.starts_with("The observed γ of Epimetheus")));
        let figure = artifacts[1].figure.as_ref().unwrap();
        let histogram: f64 = figure.panels[0].series[0].y.iter().sum();
        assert_eq!(histogram, 9.0);
        let failed = figure.panels[1]
            .series
            .iter()
            .find(|s| s.name.starts_with("failed samples"))
            .unwrap();
        assert_eq!(failed.x.len(), 3);
    }

    #[test]
    fn a_side_that_n_does_not_bound_reads_unbounded() {
        let q = QuantileEstimate {
            probability: 0.025,
            value: 1.23456,
            lower: None,
            upper: Some(2.0),
        };
        assert_eq!(fmt_quantile(&q, 3), "1.235 [unbounded, 2.000]");
    }
}
