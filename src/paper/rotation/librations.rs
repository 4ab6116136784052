//! Section 3 of the paper, its figures and spans: the tidal librations ψ and their residuals
//! (`fig:tidlongi`, `text:tidlongi`), the mean motions between swaps (`tab:meanmotion`) and
//! the physical librations γ on those spans with their fitted mean spins (`fig:forlongi`,
//! `text:forlongi`, `tab:forlongi`).

use super::*;
use crate::units::Unit;

/// Bins of the plotted envelopes (each keeps its minimum and maximum sample).
pub(super) const PLOT_BINS: usize = crate::paper::orbital_motion::FIGURE_BINS;

/// The letter of the `index`-th panel as the captions name them: (a), (b), … row by row.
pub(super) fn panel_letter(index: usize) -> char {
    char::from(b'a' + (index % 26) as u8)
}

pub(super) fn decimal_years(outputs: &[OutputSample]) -> Vec<f64> {
    outputs
        .iter()
        .map(|s| 2000.0 + s.time_days / DAYS_PER_JULIAN_YEAR)
        .collect()
}

/// `fig:tidlongi` (ψ and its residual against its series cut to the printed rows, both bodies)
/// and `text:tidlongi` (the level of the residual band of Janus in the central 20 years and in
/// the first and last 10 years; beside it, the same against every term analysed and the
/// largest residual there).
pub(super) fn tidal_figure(
    runs: &[BodyRotationRuns; 2],
    spectra: &[OutputSpectra; 2],
) -> (Artifact, Artifact) {
    let mut panels = vec![];
    let mut janus = JanusResidual::default();
    for (run, spec) in runs.iter().zip(spectra) {
        let plot = TidalLibrationPlot::of(run, spec);
        panels.push(plot.psi_panel(panels.len()));
        panels.push(plot.residual_panel(panels.len()));
        if run.body == Body::Janus {
            janus = JanusResidual::of(plot, spec);
        }
    }
    (tidal_figure_artifact(panels), tidal_text_artifact(&janus))
}

/// ψ of one body and its residual against its series cut to the printed rows, as plotted.
struct TidalLibrationPlot {
    body: Body,
    /// The sample times (decimal years).
    years: Vec<f64>,
    psi_deg: Vec<f64>,
    residual_arcmin: Vec<f64>,
}

impl TidalLibrationPlot {
    fn of(run: &BodyRotationRuns, spec: &OutputSpectra) -> Self {
        let psi_deg: Vec<f64> = run
            .outputs
            .iter()
            .map(|s| s.tidal_libration_rad * DEG_PER_RAD)
            .collect();
        let (_, rows) = PRINTED_OUTPUT_ROWS[run.body as usize][0];
        let t = times_years(&run.outputs);
        let residual_arcmin = residuals_at_printed_length(&t, &psi_deg, &spec.tidal_libration_deg, 0.0, rows)
            .into_iter()
            .map(|r| r * ARCMIN_PER_DEG)
            .collect();
        TidalLibrationPlot {
            body: run.body,
            years: decimal_years(&run.outputs),
            psi_deg,
            residual_arcmin,
        }
    }

    /// The panel of ψ, the `index`-th of the figure.
    fn psi_panel(&self, index: usize) -> Panel {
        let (x, low, high) = min_max_band(&self.years, &self.psi_deg, PLOT_BINS);
        Panel {
            title: format!("({}) ψ of {}", panel_letter(index), self.body.name()),
            x_label: "year".into(),
            y_label: "ψ (deg)".into(),
            series: vec![Series::band("ψ (min–max per bin)", x, low, high)],
            frame: PanelFrame::Axes,
        }
    }

    /// The panel of the residual, the `index`-th of the figure. It is drawn as a filled min–max
    /// band: the residual oscillates through zero within every bin, and the bin extremes alone
    /// (drawn as points) would leave a blank band around zero.
    fn residual_panel(&self, index: usize) -> Panel {
        let (table, rows) = PRINTED_OUTPUT_ROWS[self.body as usize][0];
        let (x, low, high) = min_max_band(&self.years, &self.residual_arcmin, PLOT_BINS);
        Panel {
            title: format!(
                "({}) ψ − its {rows} terms of {table}, {}",
                panel_letter(index),
                self.body.name()
            ),
            x_label: "year".into(),
            y_label: "residual (arcmin)".into(),
            series: vec![Series::band("residual (min–max per bin)", x, low, high)],
            frame: PanelFrame::Axes,
        }
    }
}

/// The residuals of ψ of Janus (arcmin) against its series cut to the printed rows (the
/// figure's) and against every term analysed (beyond the paper), with the largest |residual| of
/// each plotted bin of both.
#[derive(Default)]
struct JanusResidual {
    years: Vec<f64>,
    printed_length_arcmin: Vec<f64>,
    /// (bin centres in years, largest |residual| of the bin) for each representation.
    printed_length_bins: (Vec<f64>, Vec<f64>),
    every_term_bins: (Vec<f64>, Vec<f64>),
}

/// The residual of ψ in one part of the span (arcmin).
struct ResidualLevels {
    /// The level of the band against the series cut to the printed rows.
    level: f64,
    /// The same against every term analysed.
    level_every_term: f64,
    /// The largest |residual| against the series cut to the printed rows.
    largest: f64,
}

impl JanusResidual {
    fn of(plot: TidalLibrationPlot, spec: &OutputSpectra) -> Self {
        let every_term_arcmin: Vec<f64> = spec
            .tidal_residual_deg
            .iter()
            .map(|r| r * ARCMIN_PER_DEG)
            .collect();
        let binned = |residual: &[f64]| {
            let magnitude: Vec<f64> = residual.iter().map(|r| r.abs()).collect();
            max_per_bin(&plot.years, &magnitude, PLOT_BINS)
        };
        JanusResidual {
            printed_length_bins: binned(&plot.residual_arcmin),
            every_term_bins: binned(&every_term_arcmin),
            years: plot.years,
            printed_length_arcmin: plot.residual_arcmin,
        }
    }

    /// The levels in the part of the span whose years `keep` accepts. The paper reads a level
    /// off the plotted residual: the band the envelope fills, with the isolated spikes at the
    /// swaps (the Gibbs error it names separately) standing out of it. The regenerated level is
    /// the median, over the plotted bins of the part, of each bin's largest |residual|; the
    /// largest |residual| itself is kept beside it.
    fn levels(&self, keep: &dyn Fn(f64) -> bool) -> ResidualLevels {
        let band_level = |(bin_years, bin_largest): &(Vec<f64>, Vec<f64>)| {
            let mut levels: Vec<f64> = bin_years
                .iter()
                .zip(bin_largest.iter())
                .filter(|(x, _)| keep(**x))
                .map(|(_, r)| *r)
                .collect();
            levels.sort_by(f64::total_cmp);
            crate::numerics::order_statistics::quantile_of_sorted(&levels, 0.5)
        };
        ResidualLevels {
            level: band_level(&self.printed_length_bins),
            level_every_term: band_level(&self.every_term_bins),
            largest: self
                .years
                .iter()
                .zip(&self.printed_length_arcmin)
                .filter(|(x, _)| keep(**x))
                .map(|(_, r)| r.abs())
                .fold(0.0, f64::max),
        }
    }
}

/// The artifact `fig:tidlongi` of the panels.
fn tidal_figure_artifact(panels: Vec<Panel>) -> Artifact {
    let mut fig = Artifact::new(
        "fig:tidlongi",
        "Tidal longitudinal librations ψ and their residuals",
        Section::Rotation,
    );
    fig.figure = Some(Figure { panels, columns: 2 });
    fig.note("Each plotted series keeps the minimum and maximum of every bin of the 3-hourly samples, so the envelopes of the oscillations at the orbital period are drawn faithfully.");
    fig
}

/// The artifact `text:tidlongi`: the residual levels of Janus in the central 20 years and in the
/// first and last 10 years, their values, table and note.
fn tidal_text_artifact(janus: &JanusResidual) -> Artifact {
    let mut text = Artifact::new(
        "text:tidlongi",
        "Residual of the quasi-periodic representation of ψ (Janus)",
        Section::Rotation,
    );
    let centre = janus.levels(&|x: f64| (1990.0..=2010.0).contains(&x));
    let edges = janus.levels(&|x: f64| !(1960.0..=2040.0).contains(&x));
    push_residual_values(&mut text, &centre, &edges);
    text.table = Some(residual_table(&centre, &edges));
    let (table, rows) = PRINTED_OUTPUT_ROWS[Body::Janus as usize][0];
    text.note(format!("The paper reads \"centre\" and \"edges\" off its plot; here they are the central 20 years and the first and last 10 years. The residual is ψ minus its series cut to the {rows} largest terms, as many as {table} prints (as in tab:err and the figure). The level of the band is the median, over the {PLOT_BINS} plotted bins of the whole run that fall in the part, of each bin's largest |residual|: what the eye reads as the band's height, the isolated spikes at the swaps (the Gibbs error) standing out of it. The largest |residual| includes those spikes."));
    text
}

/// The values of `text:tidlongi`: the printed levels, each explained by the spread to the level
/// against every term, then the levels against every term and the largest residuals (beyond the
/// paper).
fn push_residual_values(text: &mut Artifact, centre: &ResidualLevels, edges: &ResidualLevels) {
    let (table, rows) = PRINTED_OUTPUT_ROWS[Body::Janus as usize][0];
    let cause = |part: &str, ours: f64, every_term: f64| {
        format!(
            "The level depends on the length of the representation: {ours:.2}′ in the {part} with the {rows} terms {table} prints (the representation of the figure), {every_term:.2}′ with the {TERMS_PER_SIGNAL} terms analysed here; a reading between the two is this residual."
        )
    };
    for (part, levels) in [("centre", centre), ("edges", edges)] {
        let key = text.label.key("residual", format!("{part}_arcmin"));
        text.push(
            RegeneratedValue::new(key, levels.level, Unit::Arcmin).because_between(
                levels.level_every_term,
                cause(part, levels.level, levels.level_every_term),
            ),
        );
    }
    text.beyond_paper("text:tidlongi/residual_every_term/");
    text.beyond_paper("text:tidlongi/largest_residual/");
    for (row, column, value) in [
        ("residual_every_term", "centre_arcmin", centre.level_every_term),
        ("residual_every_term", "edges_arcmin", edges.level_every_term),
        ("largest_residual", "centre_arcmin", centre.largest),
        ("largest_residual", "edges_arcmin", edges.largest),
    ] {
        let key = text.label.key(row, column);
        text.push(RegeneratedValue::new(key, value, Unit::Arcmin));
    }
}

/// The display table of `text:tidlongi`.
fn residual_table(centre: &ResidualLevels, edges: &ResidualLevels) -> TableRows {
    let (_, rows) = PRINTED_OUTPUT_ROWS[Body::Janus as usize][0];
    let cells = |part: &str, levels: &ResidualLevels| {
        vec![
            part.into(),
            format!("{:.3}", levels.level),
            format!("{:.3}", levels.level_every_term),
            format!("{:.3}", levels.largest),
        ]
    };
    TableRows {
        header: vec![
            "part of the span".into(),
            format!("level of the residual band, {rows} terms (arcmin)"),
            format!("same, {TERMS_PER_SIGNAL} terms (beyond the paper)"),
            "largest |residual| (arcmin, beyond the paper)".into(),
        ],
        rows: vec![
            cells("1990–2010", centre),
            cells("1950–1960 and 2040–2050", edges),
        ],
    }
}

/// The osculating elements (μ = G(M♄ + m)) of `body` at the ephemeris samples with start ≤ t ≤
/// end (days), each with its time in Julian years from J2000.
pub(super) fn osculating_elements_on(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    (start_days, end_days): (f64, f64),
) -> Result<Vec<(f64, crate::elements::OsculatingElements)>, RotationSectionError> {
    let mu = model.two_body_mu_km3_s2(body);
    let mut out = vec![];
    for (i, state) in eph.states().iter().enumerate() {
        let t = eph.time_days(i);
        if t < start_days || t > end_days {
            continue;
        }
        let elements = cartesian_to_elements(&body_state(state, body), mu).map_err(|source| {
            RotationSectionError::Elements {
                body: body.name(),
                source,
            }
        })?;
        out.push((t / DAYS_PER_JULIAN_YEAR, elements));
    }
    Ok(out)
}

/// Mean motion on a span: slope of the unwrapped osculating mean longitude (rad/y) and its 1σ.
pub fn mean_motion_on_span(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    span_years: (f64, f64),
) -> Result<(f64, f64), RotationSectionError> {
    let (times, longitudes): (Vec<f64>, Vec<f64>) =
        osculating_elements_on(eph, model, body, span_days(span_years))?
            .into_iter()
            .map(|(t, elements)| (t, elements.mean_longitude_rad))
            .unzip();
    if times.len() < 3 {
        return Err(RotationSectionError::Setup {
            setting: "span between swaps",
            value: span_years.0,
            reason: "the ephemeris holds fewer than 3 samples on it",
        });
    }
    let unwrapped = unwrap_angles(&longitudes);
    let fit: LineFit = crate::numerics::fit::fit_line(&times, &unwrapped);
    Ok((fit.slope, fit.slope_sigma))
}

/// `tab:meanmotion`: the mean motions of both bodies on the two spans between swaps.
pub(super) fn mean_motion_table(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
) -> Result<(Artifact, [[f64; 2]; 2]), RotationSectionError> {
    let mut art = Artifact::new(
        "tab:meanmotion",
        "Mean motions between two orbital swaps",
        Section::Rotation,
    );
    let mut rows = vec![];
    let mut out = [[0.0; 2]; 2];
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        let mut row = vec![body.name().to_string()];
        for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
            let (n, sigma) = mean_motion_on_span(eph, model, body, span)?;
            out[b][s] = n;
            let mean_motion_key = art.label.key(body.name(), span_label(span));
            art.push(RegeneratedValue::new(
                mean_motion_key.clone(),
                n,
                Unit::RadPerYear,
            ));
            art.push_sigma(&mean_motion_key, Unit::RadPerYear, sigma);
            row.push(format!("{n:.5} ± {sigma:.3e}"));
        }
        rows.push(row);
    }
    art.table = Some(TableRows {
        header: vec![
            "body".into(),
            "[1998.5:2001.7] (rad/y)".into(),
            "[2002.5:2005.7] (rad/y)".into(),
        ],
        rows,
    });
    art.note("Least-squares slope of the osculating mean longitude (μ = G(M♄ + m)) of the hourly ephemeris on each span; the ± is the formal 1σ from the scatter about the line (short-period terms).");
    Ok((art, out))
}

/// γ on one span: its fitted mean spin (rad/y), and the strongest term of its frequency analysis.
pub(crate) struct SpanLibration {
    pub(crate) mean_spin_rad_per_year: f64,
    pub(crate) frequency_rad_per_year: f64,
    pub(crate) amplitude_deg: f64,
    /// That term (deg, phase at J2000).
    pub(crate) main_line: Term,
    /// Smallest and largest half peak-to-peak of γ over the whole cycles of the main term.
    pub(crate) cycle_amplitude_range_deg: (f64, f64),
    pub(crate) times_years: Vec<f64>,
    pub(crate) libration_deg: Vec<f64>,
}

/// Smallest and largest of `values` (∞, −∞ for none).
pub(super) fn value_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Half the peak-to-peak of `values` over each whole cycle of length `period` (same unit as
/// `times`, which must increase), from the first sample on: the amplitude envelope of an
/// oscillation as one reads it on a plot. Cycles with fewer than 4 samples are skipped.
pub fn cycle_amplitudes(times: &[f64], values: &[f64], period: f64) -> Vec<f64> {
    let mut out = vec![];
    let (Some(&t0), true) = (times.first(), period > 0.0) else {
        return out;
    };
    let mut start = 0;
    while start < times.len() {
        let cycle_end = t0 + period * ((times[start] - t0) / period + 1.0).floor();
        let end = start + times[start..].iter().take_while(|&&t| t < cycle_end).count();
        let whole = end < times.len() || times[times.len() - 1] >= cycle_end;
        if whole && end - start >= 4 {
            let (lo, hi) = value_range(values[start..end].iter().copied());
            out.push(0.5 * (hi - lo));
        }
        start = end.max(start + 1);
    }
    out
}

pub(crate) fn span_libration(
    body: Body,
    outputs: &[OutputSample],
    span_years: (f64, f64),
) -> Result<SpanLibration, RotationSectionError> {
    let (start, end) = span_days(span_years);
    let gamma =
        physical_libration_on_span(outputs, start, end).map_err(|source| RotationSectionError::Output {
            body: body.name(),
            source,
        })?;
    let t: Vec<f64> = gamma
        .times_days
        .iter()
        .map(|d| d / DAYS_PER_JULIAN_YEAR)
        .collect();
    let deg: Vec<f64> = gamma.libration_rad.iter().map(|g| g * DEG_PER_RAD).collect();
    let spectrum = naff_of(body, "gamma", real_signal(body, "gamma", &t, deg.clone())?, 3)?;
    let main = spectrum
        .by_amplitude()
        .into_iter()
        .find(|term| term.frequency > 100.0)
        .ok_or(RotationSectionError::Naff {
            body: body.name(),
            signal: "gamma",
            source: NaffError::BadOption {
                name: "terms",
                reason: "no short-period term found in γ".into(),
            },
        })?;
    let cycles = cycle_amplitudes(&t, &deg, 2.0 * std::f64::consts::PI / main.frequency);
    let cycle_amplitude_range_deg = value_range(cycles);
    Ok(SpanLibration {
        mean_spin_rad_per_year: gamma.mean_spin.slope_rad_per_day * DAYS_PER_JULIAN_YEAR,
        frequency_rad_per_year: main.frequency,
        amplitude_deg: main.modulus(),
        main_line: main,
        cycle_amplitude_range_deg,
        times_years: gamma
            .times_days
            .iter()
            .map(|d| 2000.0 + d / DAYS_PER_JULIAN_YEAR)
            .collect(),
        libration_deg: deg,
    })
}

/// The artifacts of the physical librations and what the summary keeps of them, per body.
pub(super) struct PhysicalLibrations {
    pub(super) artifacts: Vec<Artifact>,
    /// Amplitude of the main term on each span (deg).
    pub(super) amplitudes_deg: [[f64; 2]; 2],
    /// The main term on each span (deg, phase at J2000).
    pub(super) main_lines: [[Term; 2]; 2],
    /// Smallest and largest per-cycle amplitude over both spans (deg).
    pub(super) cycle_ranges_deg: [(f64, f64); 2],
}

/// `tab:forlongi`, `fig:forlongi` and `text:forlongi` (mean spins) for both bodies and spans:
/// γ on each span ([`span_libration`]) gives its values, its cells of the table and its panel;
/// then the table, its notes and the figure.
pub(super) fn physical_libration_artifacts(
    runs: &[BodyRotationRuns; 2],
) -> Result<PhysicalLibrations, RotationSectionError> {
    let mut table = Artifact::new(
        "tab:forlongi",
        "Longitudinal physical librations γ",
        Section::Rotation,
    );
    let mut spins = Artifact::new(
        "text:forlongi",
        "Mean spins removed from the long-axis longitude",
        Section::Rotation,
    );
    let mut panels = vec![];
    let mut rows = vec![];
    let mut amplitudes = [[0.0; 2]; 2];
    let mut main_lines = [[Term {
        frequency: 0.0,
        amplitude: Complex64::new(0.0, 0.0),
    }; 2]; 2];
    let mut cycle_ranges = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    for (b, run) in runs.iter().enumerate() {
        let name = run.body.name();
        let mut row = vec![name.to_string()];
        for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
            let l = span_libration(run.body, &run.outputs, span)?;
            amplitudes[b][s] = l.amplitude_deg;
            main_lines[b][s] = l.main_line;
            let (lo, hi) = l.cycle_amplitude_range_deg;
            cycle_ranges[b] = (cycle_ranges[b].0.min(lo), cycle_ranges[b].1.max(hi));
            push_span_libration_values(&mut table, &mut spins, name, span, &l);
            row.extend(span_libration_cells(&l));
            panels.push(span_libration_panel(name, span, &l, panels.len()));
        }
        rows.push(row);
    }
    table.table = Some(physical_libration_table(rows));
    add_physical_libration_notes(&mut table);
    let mut figure = Artifact::new(
        "fig:forlongi",
        "Physical longitudinal librations γ",
        Section::Rotation,
    );
    figure.figure = Some(Figure { panels, columns: 2 });
    Ok(PhysicalLibrations {
        artifacts: vec![table, spins, figure],
        amplitudes_deg: amplitudes,
        main_lines,
        cycle_ranges_deg: cycle_ranges,
    })
}

/// The values of γ of `body` on one span: the frequency and amplitude of its main term with the
/// ± of the amplitude (half the range of the per-cycle amplitudes on the span) in `tab:forlongi`,
/// its mean spin in `text:forlongi`.
fn push_span_libration_values(
    table: &mut Artifact,
    spins: &mut Artifact,
    body: &str,
    span: (f64, f64),
    l: &SpanLibration,
) {
    let label = span_label(span);
    let frequency_key = table.label.key(body, format!("frequency_{label}"));
    table.push(RegeneratedValue::new(
        frequency_key,
        l.frequency_rad_per_year,
        Unit::RadPerYear,
    ));
    let amplitude_key = table.label.key(body, format!("amplitude_{label}"));
    table.push(RegeneratedValue::new(
        amplitude_key.clone(),
        l.amplitude_deg,
        Unit::Deg,
    ));
    let (lo, hi) = l.cycle_amplitude_range_deg;
    table.push_sigma(&amplitude_key, Unit::Deg, 0.5 * (hi - lo));
    let spin_key = spins.label.qualified_key(body, label, "mean_spin_rad_per_year");
    spins.push(RegeneratedValue::new(
        spin_key,
        l.mean_spin_rad_per_year,
        Unit::RadPerYear,
    ));
}

/// The cells of one span in a row of `tab:forlongi`: frequency, amplitude (with its per-cycle
/// range), mean spin.
fn span_libration_cells(l: &SpanLibration) -> [String; 3] {
    [
        format!("{:.4}", l.frequency_rad_per_year),
        format!(
            "{:.4} (cycles {:.4}–{:.4})",
            l.amplitude_deg, l.cycle_amplitude_range_deg.0, l.cycle_amplitude_range_deg.1
        ),
        format!("{:.6}", l.mean_spin_rad_per_year),
    ]
}

/// The panel of γ of `body` on one span, the `index`-th of `fig:forlongi`.
fn span_libration_panel(body: &str, span: (f64, f64), l: &SpanLibration, index: usize) -> Panel {
    let (x, low, high) = min_max_band(&l.times_years, &l.libration_deg, PLOT_BINS);
    Panel {
        title: format!(
            "({}) {body}, {}–{}, less {:.6} rad/y",
            panel_letter(index),
            span.0,
            span.1,
            l.mean_spin_rad_per_year
        ),
        x_label: "year".into(),
        y_label: "γ, mean spin removed (deg)".into(),
        series: vec![Series::band("γ (min–max per bin)", x, low, high)],
        frame: PanelFrame::Axes,
    }
}

/// The display table of `tab:forlongi` with its `rows`.
fn physical_libration_table(rows: Vec<Vec<String>>) -> TableRows {
    TableRows {
        header: vec![
            "body".into(),
            "frequency [1998.5:2001.7] (rad/y)".into(),
            "amplitude (deg)".into(),
            "mean spin (rad/y)".into(),
            "frequency [2002.5:2005.7] (rad/y)".into(),
            "amplitude (deg)".into(),
            "mean spin (rad/y)".into(),
        ],
        rows,
    }
}

/// The notes of `tab:forlongi`: what γ and its columns are.
fn add_physical_libration_notes(table: &mut Artifact) {
    table.note("γ is the inertial longitude of the long axis minus a straight line fitted on the span (the mean spin); the frequency and amplitude are those of the strongest short-period term of its frequency analysis on the span (3.2 years cannot split λ ± φ − ϖ from λ − ϖ, as the paper says).");
    table.note("In our full table the amplitude column also gives, in parentheses after \"cycles\", the smallest and largest half peak-to-peak of γ over the whole cycles of its main term on the span: the variation of the amplitude one reads on fig:forlongi.");
}
