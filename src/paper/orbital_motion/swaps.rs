//! Section 2.2 of the paper: the linear drifts of e and I (`text:drift`), the orbital swaps
//! (epochs, amplitudes and durations, `text:swap`, `fig:swap`) and the horseshoe period
//! (`text:horseshoe`, with the mass ratio of `text:introduction`).

use super::*;
use crate::units::Unit;

/// The linear drift fits of e and of I (arcmin) of one body: (slope, σ, value at J2000, σ) each.
pub fn drift_fits(s: &ElementSeries) -> (LineFit, LineFit) {
    let t: Vec<f64> = (0..s.len()).map(|i| s.time_years(i)).collect();
    let e: Vec<f64> = s.eccentricity_vector.iter().map(|z| z.norm()).collect();
    let inc_arcmin: Vec<f64> = s
        .inclination_vector
        .iter()
        .map(|z| 2.0 * z.norm().min(1.0).asin() * DEG_PER_RAD * 60.0)
        .collect();
    (fit_line(&t, &e), fit_line(&t, &inc_arcmin))
}

/// Why e at J2000 of the built-in ephemeris can stand off the paper's (shown only when it does).
pub const ECCENTRICITY_FIT_REASON: &str = "e is not fitted directly: the built-in ephemeris starts from initial elements fitted element by \
     element (ephemeris::fit), the initial z of each body to the published z series, so e at J2000 of the drift fit carries the \
     truncation error of that series and the forced short-period terms of our force model (J2, J4, J6, the mutual attraction and the \
     perturber rings), which differ from those of the paper's HORIZONS orbits. Fitting a, λ, z and ζ with one cost instead would let the λ \
     residuals of the truncated series near the swaps pull e. With a real HORIZONS table \
     (--ephemeris horizons:DIR) e is read, not fitted.";

/// Drifts of e and I (the linear fits of section 2.1), keys `text:drift/...`.
pub fn drift_artifact(series: &[ElementSeries; 2]) -> Artifact {
    let mut art = Artifact::new("text:drift", "Linear drifts of e and I", Section::OrbitalMotion);
    let mut rows = vec![];
    for s in series {
        let name = s.body.name();
        let (e_fit, i_fit) = drift_fits(s);
        let (es, ess, ev, evs) = (
            e_fit.slope,
            e_fit.slope_sigma,
            e_fit.intercept,
            e_fit.intercept_sigma,
        );
        let (is, iss, iv, ivs) = (
            i_fit.slope,
            i_fit.slope_sigma,
            i_fit.intercept,
            i_fit.intercept_sigma,
        );
        let label = art.label.clone();
        let key = |quantity: &str, column: &str| label.qualified_key(name, quantity, column);
        art.push(RegeneratedValue::new(
            key("e", "slope_per_year"),
            es,
            Unit::PerYear,
        ));
        art.push_sigma(&key("e", "slope_per_year"), Unit::PerYear, ess);
        art.push(
            RegeneratedValue::new(key("e", "value_at_J2000"), ev, Unit::One).noting(ECCENTRICITY_FIT_REASON),
        );
        art.push_sigma(&key("e", "value_at_J2000"), Unit::One, evs);
        art.push(RegeneratedValue::new(
            key("I", "slope_per_year"),
            is,
            Unit::ArcminPerYear,
        ));
        art.push_sigma(&key("I", "slope_per_year"), Unit::ArcminPerYear, iss);
        art.push(RegeneratedValue::new(
            key("I", "value_at_J2000"),
            iv,
            Unit::Arcmin,
        ));
        art.push_sigma(&key("I", "value_at_J2000"), Unit::Arcmin, ivs);
        rows.push(vec![
            name.into(),
            format!("({es:.5e} ± {ess:.3e}) t + {ev:.5e} ± {evs:.3e}"),
            format!("({is:.5e} ± {iss:.3e}) t + {iv:.5} ± {ivs:.3e} arcmin"),
        ]);
    }
    art.table = Some(TableRows {
        header: vec!["body".into(), "e (t in years from J2000)".into(), "I".into()],
        rows,
    });
    art.note("Least-squares straight lines through the osculating e and I sampled over the whole span; the 1σ come from the scatter about the line (the short-period and swap terms), as a formal error.");
    art
}

/// Running-mean window (days) of a_J − a_E when locating the swaps.
pub const SWAP_SMOOTHING_DAYS: f64 = 30.0;

/// Swap epochs (years from J2000): sign changes of the smoothed a_J − a_E.
pub fn swap_epochs_years(series: &[ElementSeries; 2], smoothing_days: f64) -> Vec<f64> {
    let [j, e] = series;
    let w = ((smoothing_days / DAYS_PER_JULIAN_YEAR) / j.step_years)
        .round()
        .max(1.0) as usize;
    let diff: Vec<f64> = (0..j.len())
        .map(|i| j.semi_major_axis_km[i] - e.semi_major_axis_km[i])
        .collect();
    // Running mean over w samples.
    let mut smooth = vec![0.0; diff.len().saturating_sub(w)];
    let mut acc: f64 = diff[..w].iter().sum();
    for i in 0..smooth.len() {
        smooth[i] = acc / w as f64;
        acc += diff[i + w] - diff[i];
    }
    let mut swaps = vec![];
    for i in 1..smooth.len() {
        if smooth[i - 1].signum() != smooth[i].signum() {
            let f = smooth[i - 1] / (smooth[i - 1] - smooth[i]);
            swaps.push(j.time_years(i - 1) + (f + 0.5 * w as f64) * j.step_years);
        }
    }
    swaps
}

/// Half the jump of a between the 1-year plateau means either side of each swap, mean over the
/// swaps whose plateaus lie inside the span, [Janus, Epimetheus] (km).
fn mean_half_jumps_km(series: &[ElementSeries; 2], swaps: &[f64]) -> [f64; 2] {
    series.each_ref().map(|s| {
        let mean_around = |t0: f64, t1: f64| -> f64 {
            let vals: Vec<f64> = (0..s.len())
                .filter(|&i| s.time_years(i) >= t0 && s.time_years(i) <= t1)
                .map(|i| s.semi_major_axis_km[i])
                .collect();
            vals.iter().sum::<f64>() / vals.len().max(1) as f64
        };
        let mut half_jumps = vec![];
        for &t in swaps {
            let before = mean_around(t - 1.5, t - 0.5);
            let after = mean_around(t + 0.5, t + 1.5);
            if t - 1.5 > s.time_years(0) && t + 1.5 < s.time_years(s.len() - 1) {
                half_jumps.push(0.5 * (after - before).abs());
            }
        }
        half_jumps.iter().sum::<f64>() / half_jumps.len().max(1) as f64
    })
}

/// The modulus of the strongest term of `spec` within a quarter of its resolution of φ.
fn phi_term_modulus(spec: &Spectrum, phi: &Fundamental) -> Option<f64> {
    spec.terms
        .iter()
        .filter(|t| (t.frequency - phi.frequency).abs() < 0.25 * spec.resolution)
        .map(|t| t.modulus())
        .reduce(f64::max)
}

/// The swap amplitude values (the φ terms of a_J and a_E and their ratio), or their debts.
fn push_swap_amplitudes(art: &mut Artifact, phi_terms: [Option<f64>; 2]) -> Option<Vec<String>> {
    let keys = [
        "text:swap/Janus/amplitude_km",
        "text:swap/Epimetheus/amplitude_km",
        "text:swap/Epimetheus_over_Janus/amplitude_ratio",
    ];
    let [Some(aj), Some(ae)] = phi_terms else {
        for key in keys {
            art.owe(key, "no φ term in the semi-major axis spectrum");
        }
        return None;
    };
    for (key, value, unit) in [
        (keys[0], aj, Unit::Km),
        (keys[1], ae, Unit::Km),
        (keys[2], ae / aj, Unit::One),
    ] {
        art.push(RegeneratedValue::new(key, value, unit));
    }
    Some(vec![
        "φ term of a (km), Janus / Epimetheus".into(),
        format!("{aj:.3} / {ae:.3}"),
    ])
}

/// Swaps: epochs, amplitudes and their ratio. The amplitude of the swap of each body is the
/// modulus of the φ term of its semi-major axis (`semi_major_axis[b]`, the fundamental of the
/// square wave the swaps draw in a); the table also gives half the jump between the 1-year
/// plateau means either side of each swap, which for a square wave is π/4 of it.
pub fn swap_artifact(
    series: &[ElementSeries; 2],
    swaps: &[f64],
    semi_major_axis: &[Spectrum; 2],
    phi: &Fundamental,
) -> Artifact {
    let mut art = Artifact::new("text:swap", "The orbital swaps", Section::OrbitalMotion);
    let [half_jump_j, half_jump_e] = mean_half_jumps_km(series, swaps);
    let phi_terms = semi_major_axis.each_ref().map(|spec| phi_term_modulus(spec, phi));
    let mut rows: Vec<Vec<String>> = push_swap_amplitudes(&mut art, phi_terms).into_iter().collect();
    rows.push(vec![
        "half jump of the 1-year plateau means (km), Janus / Epimetheus".into(),
        format!("{half_jump_j:.3} / {half_jump_e:.3}"),
    ]);
    for t in swaps {
        rows.push(vec![
            "swap epoch (decimal year, smoothed a_J = a_E)".into(),
            format!("{:.3}", 2000.0 + t),
        ]);
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art.note(format!(
        "{} swaps found. The swap amplitude is the modulus of the φ term of a (the fundamental of the square wave of the swaps; the paper's values and their ratio match its tab:smajan and tab:smaepim φ terms). Half the jump of the plateau means, mean over the swaps: Janus {half_jump_j:.2} km, Epimetheus {half_jump_e:.2} km, about π/4 of the φ term as for a square wave.",
        swaps.len()
    ));
    art
}

/// `text:horseshoe` (the period 2π/φ of the horseshoe libration, two swaps) and
/// `text:introduction` (the mass ratio of the pair, from the GM of `tab:param`).
pub fn horseshoe_artifact(modes: &ProperModes, model: &SaturnSystemModel) -> Artifact {
    let mut art = Artifact::new(
        "text:horseshoe",
        "Period of the horseshoe libration and mass ratio",
        Section::OrbitalMotion,
    );
    let [gm_janus, gm_epimetheus] = model.satellite_gm_km3_s2;
    let ratio = gm_janus / gm_epimetheus;
    art.push(RegeneratedValue::new(
        "text:introduction/Janus_over_Epimetheus/mass_ratio",
        ratio,
        Unit::One,
    ));
    let mut rows = vec![vec![
        "m_Janus / m_Epimetheus (tab:param GM)".into(),
        format!("{ratio:.4}"),
    ]];
    if let Some(phi) = mode(modes, "phi") {
        let period_years = 2.0 * PI / phi.frequency;
        art.push(RegeneratedValue::new(
            "text:horseshoe/phi/period_years",
            period_years,
            Unit::Year,
        ));
        rows.push(vec![
            "2π/φ, period of the horseshoe libration (y)".into(),
            format!("{period_years:.4}"),
        ]);
    } else {
        art.owe("text:horseshoe/", "the proper mode φ was not found");
    }
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art
}

/// Running mean of `values` over `window` samples, centred: entry i averages samples
/// i − window/2 … i − window/2 + window − 1 (shorter windows at the ends).
pub(super) fn centred_running_mean(values: &[f64], window: usize) -> Vec<f64> {
    let n = values.len();
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + values[i];
    }
    (0..n)
        .map(|i| {
            let lo = i.saturating_sub(window / 2);
            let hi = (lo + window).min(n);
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Running-mean window (days) of a in the swap durations: long against the 0.35–0.7 d
/// short-period terms, short against the transition.
const TRANSITION_SMOOTHING_DAYS: f64 = 10.0;
const MONTHS_PER_YEAR: f64 = 12.0;
/// Fraction of the jump at which the rise time starts (and one minus it, where it ends).
const RISE_LEVEL: f64 = 0.1;
/// The smallest departure from a plateau a plotted panel shows, as a fraction of the jump.
const VISIBLE_LEVEL: f64 = 0.02;

/// The smoothed semi-major axis around one swap and its two plateaus.
struct SwapProfile {
    /// Epochs (years from J2000) of the window swap ± 1.5 y.
    time_years: Vec<f64>,
    /// Running mean of a over the smoothing window (km).
    smooth_km: Vec<f64>,
    /// Mean of the unsmoothed a over 0.5–1.5 y before and after the swap (km).
    before_km: f64,
    after_km: f64,
}

impl SwapProfile {
    /// `None` when the plateaus are not both inside the series or a does not jump.
    fn around(s: &ElementSeries, swap_years: f64, smoothing_days: f64) -> Option<Self> {
        let index_of = |t: f64| ((t - s.start_years) / s.step_years).round();
        let (first, last) = (index_of(swap_years - 1.5), index_of(swap_years + 1.5));
        if first < 0.0 || last >= s.len() as f64 {
            return None;
        }
        let (first, last) = (first as usize, last as usize);
        let window = ((smoothing_days / DAYS_PER_JULIAN_YEAR) / s.step_years)
            .round()
            .max(1.0) as usize;
        let raw = &s.semi_major_axis_km[first..=last];
        let smooth_km = centred_running_mean(raw, window);
        let time_years: Vec<f64> = (0..raw.len()).map(|i| s.time_years(first + i)).collect();
        let plateau_mean = |t0: f64, t1: f64| {
            let inside: Vec<f64> = (0..raw.len())
                .filter(|&i| time_years[i] >= t0 && time_years[i] <= t1)
                .map(|i| raw[i])
                .collect();
            inside.iter().sum::<f64>() / inside.len().max(1) as f64
        };
        let before_km = plateau_mean(swap_years - 1.5, swap_years - 0.5);
        let after_km = plateau_mean(swap_years + 0.5, swap_years + 1.5);
        (after_km != before_km).then_some(SwapProfile {
            time_years,
            smooth_km,
            before_km,
            after_km,
        })
    }

    /// Fraction of the jump made at each epoch.
    fn fraction(&self) -> Vec<f64> {
        let jump = self.after_km - self.before_km;
        self.smooth_km
            .iter()
            .map(|v| (v - self.before_km) / jump)
            .collect()
    }

    /// First epoch (interpolated) at which the fraction of the jump passes `level`.
    fn crossing_years(&self, level: f64) -> Option<f64> {
        let fraction = self.fraction();
        (1..fraction.len())
            .find(|&i| fraction[i - 1] < level && fraction[i] >= level)
            .map(|i| {
                let f = (level - fraction[i - 1]) / (fraction[i] - fraction[i - 1]);
                self.time_years[i - 1] + f * (self.time_years[i] - self.time_years[i - 1])
            })
    }
}

/// Duration (years) of one swap of a semi-major-axis series: the time the running mean over
/// `smoothing_days` takes to go from `level` to `1 − level` of its jump between the plateau
/// levels (the means over 0.5–1.5 y before and after the swap at `swap_years`); `level = 0.1`
/// is the 10–90 % rise time. `None` when the plateaus are not both inside the series.
pub fn swap_transition_years(
    s: &ElementSeries,
    swap_years: f64,
    smoothing_days: f64,
    level: f64,
) -> Option<f64> {
    let profile = SwapProfile::around(s, swap_years, smoothing_days)?;
    Some(profile.crossing_years(1.0 - level)? - profile.crossing_years(level)?)
}

/// Bins of the zoom of `fig:swap` (b) over its 1.2 years: 1.46 d each, two orbits of Epimetheus
/// (0.69 d), so that every bin holds the whole swing of the short-period terms and the band keeps
/// its width (finer bins of a few 3-hourly samples would each catch only part of it).
const ZOOM_BINS: usize = 300;

/// Epochs of a series as decimal years (TDB).
fn decimal_years(s: &ElementSeries) -> Vec<f64> {
    (0..s.len()).map(|i| 2000.0 + s.time_years(i)).collect()
}

/// A series drawn as the filled range between the smallest and largest sample of each of
/// `bins` time bins, so that a plateau reads as one band whose width is the short-period
/// oscillation (its two edges drawn as points would read as two levels).
fn binned_band(name: &str, t: &[f64], y: &[f64], bins: usize) -> Series {
    let (x, lower, upper) = min_max_band(t, y, bins);
    Series::band(name, x, lower, upper)
}

/// A panel of `fig:swap` against the year.
fn year_panel(title: String, y_label: &str, series: Series) -> Panel {
    Panel {
        title,
        x_label: "year (TDB)".into(),
        y_label: y_label.into(),
        series: vec![series],
        frame: PanelFrame::Axes,
    }
}

/// The swap panel (b) zooms on: the first after J2000, or the one nearest J2000.
fn zoomed_swap(swaps_years: &[f64]) -> Option<f64> {
    swaps_years.iter().copied().find(|&t| t > 0.0).or_else(|| {
        swaps_years
            .iter()
            .copied()
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
    })
}

/// Panel (b) of `fig:swap`: a_E over ±0.6 y around `centre_years` (from J2000).
fn zoom_panel(epimetheus: &ElementSeries, centre_years: f64, title: String) -> Panel {
    let t_e = decimal_years(epimetheus);
    let idx: Vec<usize> = (0..epimetheus.len())
        .filter(|&i| (epimetheus.time_years(i) - centre_years).abs() <= 0.6)
        .collect();
    let zoom_t: Vec<f64> = idx.iter().map(|&i| t_e[i]).collect();
    let zoom_a: Vec<f64> = idx.iter().map(|&i| epimetheus.semi_major_axis_km[i]).collect();
    let band = binned_band("a_E (min–max per bin)", &zoom_t, &zoom_a, ZOOM_BINS);
    year_panel(title, "a (km)", band)
}

/// λ_E minus its least-squares line over the whole span (our own slope), and that line.
fn detrended_longitude(epimetheus: &ElementSeries) -> (LineFit, Vec<f64>) {
    let t_rel: Vec<f64> = (0..epimetheus.len()).map(|i| epimetheus.time_years(i)).collect();
    let line = fit_line(&t_rel, &epimetheus.mean_longitude_rad);
    let detrended = t_rel
        .iter()
        .zip(&epimetheus.mean_longitude_rad)
        .map(|(t, l)| l - (line.slope * t + line.intercept))
        .collect();
    (line, detrended)
}

/// Mean duration (months) over the swaps of the rise of a_E from `level` to `1 − level` of its
/// jump, with the number of swaps measured; `None` if none has both plateaus in the span.
fn mean_transition_months(
    epimetheus: &ElementSeries,
    swaps_years: &[f64],
    level: f64,
) -> Option<(f64, usize)> {
    let d: Vec<f64> = swaps_years
        .iter()
        .filter_map(|&t| swap_transition_years(epimetheus, t, TRANSITION_SMOOTHING_DAYS, level))
        .collect();
    (!d.is_empty()).then(|| (d.iter().sum::<f64>() / d.len() as f64 * MONTHS_PER_YEAR, d.len()))
}

/// The swap duration values (10–90 %, with the 2–98 % reading as its cause and beyond the
/// paper) and their rows.
///
/// The regenerated duration is the 10–90 % rise time. The a profile reaches its plateaus only
/// as 1/t (horseshoe encounter: the jump made goes as √(1 − θ_min/θ) while the separation θ
/// grows linearly in t), so a duration read off a plot depends on the smallest departure from a
/// plateau the plot shows; the 2–98 % time bounds what a panel resolves (about 1 mm of its 5 cm
/// height for the jump), and the spread between the two is the cause's reach.
fn push_transition(
    art: &mut Artifact,
    (rise_months, count): (f64, usize),
    visible_months: f64,
) -> [Vec<String>; 2] {
    art.push(
        RegeneratedValue::new("text:swap/transition/duration_months", rise_months, Unit::Month).because_between(
            visible_months,
            format!(
                "The paper reads the duration off its plot. a approaches its plateaus only as 1/t (in the horseshoe encounter the jump made goes as √(1 − θ_min/θ) while the separation θ grows linearly), so the reading depends on the smallest departure the plot shows: our swaps take {rise_months:.2} months from 10 % to 90 % of the jump and {visible_months:.2} months from 2 % to 98 % (about the 1 mm of a 5-cm panel that a plot can show); a reading anywhere between the two is this transition."
            ),
        ),
    );
    art.beyond_paper("text:swap/transition_2_to_98/");
    art.push(RegeneratedValue::new(
        "text:swap/transition_2_to_98/duration_months",
        visible_months,
        Unit::Month,
    ));
    [
        vec![
            "swap duration of a_E, 10–90 % of the jump (months)".into(),
            format!("{rise_months:.2} (mean of {count} swaps)"),
        ],
        vec![
            "same, 2–98 % of the jump (months, beyond the paper)".into(),
            format!("{visible_months:.2}"),
        ],
    ]
}

/// The swap duration of `fig:swap` (b) and its rows, or its debt when no swap has both
/// plateaus inside the span (a span without swaps owes it from the zoom already).
fn swap_duration(art: &mut Artifact, epimetheus: &ElementSeries, swaps_years: &[f64]) -> Vec<Vec<String>> {
    let rise = mean_transition_months(epimetheus, swaps_years, RISE_LEVEL);
    let visible = mean_transition_months(epimetheus, swaps_years, VISIBLE_LEVEL);
    if let (Some(rise), Some((visible_months, _))) = (rise, visible) {
        return push_transition(art, rise, visible_months).to_vec();
    }
    if rise.is_none() && !swaps_years.is_empty() {
        art.owe(
            "text:swap/transition/",
            "no swap has both of its 1-year plateaus inside the ephemeris span",
        );
    }
    vec![]
}

/// `fig:swap`: (a) the semi-major axis of Epimetheus over the whole span, (b) a zoom on the
/// first swap after J2000, (c) the semi-major axis of Janus, (d) the mean longitude of
/// Epimetheus minus its least-squares straight line. Values: the fitted slope of (d) (key
/// `text:swap/Epimetheus/lambda_slope_removed_rad_per_year`) and the swap duration of (b)
/// (`text:swap/transition/duration_months`, plateau to plateau, mean over the swaps).
pub fn swap_figure_artifact(
    series: &[ElementSeries; 2],
    swaps_years: &[f64],
) -> Result<Artifact, OrbitalAnalysisError> {
    let [janus, epimetheus] = series;
    if epimetheus.len() < 3 {
        return Err(OrbitalAnalysisError::TooShort("fig:swap needs at least 3 epochs"));
    }
    let mut art = Artifact::new("fig:swap", "The orbital swap", Section::OrbitalMotion);
    let (t_e, t_j) = (decimal_years(epimetheus), decimal_years(janus));
    let band = |name: &str, t: &[f64], y: &[f64]| binned_band(name, t, y, FIGURE_BINS);
    let panel_a = year_panel(
        "(a) semi-major axis of Epimetheus".into(),
        "a (km)",
        band("a_E (min–max per bin)", &t_e, &epimetheus.semi_major_axis_km),
    );
    // (b): without a swap in the span, around its middle, so that the figure keeps its four panels.
    let panel_b = match zoomed_swap(swaps_years) {
        Some(t0) => zoom_panel(
            epimetheus,
            t0,
            format!("(b) zoom on the swap of {:.2}", 2000.0 + t0),
        ),
        None => {
            art.owe("text:swap/transition/", "no swap inside the ephemeris span");
            let middle = 0.5 * (epimetheus.time_years(0) + epimetheus.time_years(epimetheus.len() - 1));
            zoom_panel(
                epimetheus,
                middle,
                "(b) no swap in the span: ±0.6 y around its middle".into(),
            )
        }
    };
    let panel_c = year_panel(
        "(c) semi-major axis of Janus".into(),
        "a (km)",
        band("a_J (min–max per bin)", &t_j, &janus.semi_major_axis_km),
    );
    let (line, detrended) = detrended_longitude(epimetheus);
    let (slope, slope_sigma) = (line.slope, line.slope_sigma);
    let panel_d = year_panel(
        format!("(d) mean longitude of Epimetheus minus {slope:.8} rad/y · t"),
        "λ_E − fitted line (rad)",
        band("λ_E detrended (min–max per bin)", &t_e, &detrended),
    );
    art.figure = Some(Figure {
        panels: vec![panel_a, panel_b, panel_c, panel_d],
        columns: 2,
    });
    art.push(RegeneratedValue::new(
        "text:swap/Epimetheus/lambda_slope_removed_rad_per_year",
        slope,
        Unit::RadPerYear,
    ));
    let mut rows = vec![vec![
        "slope removed from λ_E (rad/y)".to_string(),
        format!("{slope:.8} ± {slope_sigma:.1e}"),
    ]];
    rows.extend(swap_duration(&mut art, epimetheus, swaps_years));
    art.table = Some(TableRows {
        header: vec!["quantity".into(), "value".into()],
        rows,
    });
    art.note("All panels: the analysed samples reduced to the smallest and largest value of each of 1,800 time bins, so the plateau thickness (short-period terms) is drawn at its true width; (a)–(c) as points.");
    art.note("The slope removed in (d) is the least-squares line through the unwrapped mean longitude of Epimetheus over the whole span (1σ from the scatter about it). The swap duration is the time the 10-day running mean of a_E takes from 10 % to 90 % of its jump between the 1-year plateau means either side of each swap (mean over the swaps); beside it, beyond the paper, the same from 2 % to 98 %.");
    Ok(art)
}
