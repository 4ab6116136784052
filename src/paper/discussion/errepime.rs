//! `fig:errepime` of section 4: the sensitivity of Epimetheus' forced libration γ (`equ:libfor`)
//! and tidal libration ψ (`equ:libtid`, both with `equ:omegu`) to (B − A)/C across the
//! `tab:observ` bar up to the secondary resonance 1/3; beyond the paper, short runs of the full
//! rotation model (`equ:Htotal`) across the bar and `equ:libfor` with the model's own frequencies.

use super::*;

/// Points of the analytical curve of `fig:errepime`.
pub const ERREPIME_CURVE_SAMPLES: usize = 401;

/// The (B − A)/C window of `fig:errepime`: from 0.02 below the lower bound of `tab:observ` to
/// just below the resonance 1/3 (where |γ| diverges), or 0.01 beyond the upper bound if that
/// comes first.
pub fn errepime_window(b_minus_a_over_c: &AsymmetricInterval) -> (f64, f64) {
    let lo = (b_minus_a_over_c.lower - 0.02).max(1e-3);
    let hi = (b_minus_a_over_c.upper + 0.01).min(1.0 / 3.0 - 2e-3);
    (lo, hi)
}

/// Span (days) over which γ is measured in each beyond-paper run.
pub const ERREPIME_MEASURE_DAYS: f64 = 200.0;

/// One beyond-paper point of `fig:errepime`: the full rotation model (`equ:Htotal`, ABM10) of
/// Epimetheus with (B − A)/C set to `b_minus_a_over_c` (A moved, B and C of `tab:param` kept, so
/// that A ≤ B ≤ C holds across the bar), on a Keplerian orbit of the regenerated n, e, I, Ω̇ and
/// ϖ̇ (no co-orbital swap). Free librations are removed by the paper's damped/undamped passes;
/// returns the amplitude (rad) of γ at the anomalistic frequency n − ϖ̇, measured by projection
/// over [`ERREPIME_MEASURE_DAYS`].
pub fn numerical_physical_libration_rad(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    b_minus_a_over_c: f64,
) -> Result<f64, ValidationError> {
    let fail = |failure: RotationRunFailure| ValidationError::RotationRun {
        b_minus_a_over_c,
        source: failure,
    };
    let mut varied = params.clone();
    let sat = varied.satellite_mut(body);
    sat.a_over_mr2 = sat.b_over_mr2 - b_minus_a_over_c * sat.c_over_mr2;
    sat.j2 = sat.j2_from_moments();
    sat.c22 = sat.c22_from_moments();
    let per_day = |w: f64| w / DAYS_PER_JULIAN_YEAR;
    let (n, node, pericentre) = (
        per_day(orbit.mean_motion_rad_per_year),
        per_day(orbit.node_rate_rad_per_year),
        per_day(orbit.pericentre_rate_rad_per_year),
    );
    let model = RotationModel::from_parameters(&varied, body, n).map_err(|e| fail(e.into()))?;
    let field = model
        .saturn
        .ok_or_else(|| fail(RotationRunFailure::NoSaturnField))?;
    let circular = CircularPrecessingOrbit::from_mean_motion(n, node, orbit.inclination_rad, &field)
        .map_err(|e| fail(e.into()))?;
    let kepler = KeplerianPrecessingOrbit {
        semi_major_axis_km: circular.radius_km,
        eccentricity: orbit.eccentricity,
        inclination_rad: orbit.inclination_rad,
        mean_motion_rad_per_day: n,
        mean_longitude_at_epoch_rad: 0.0,
        node_at_epoch_rad: 0.0,
        node_rate_rad_per_day: node,
        pericentre_at_epoch_rad: 0.0,
        pericentre_rate_rad_per_day: pericentre,
        epoch_days: 0.0,
        span_days: (-1.0, ERREPIME_DAMPING_DAYS.max(ERREPIME_MEASURE_DAYS) + 1.0),
    };
    let plan = FullModelPlan {
        start_days: 0.0,
        damping_days: ERREPIME_DAMPING_DAYS,
        damping_rate_per_day: ERREPIME_DAMPING_RATE_PER_DAY,
        final_days: ERREPIME_MEASURE_DAYS,
        output_every_steps: RunSettings::new(0.0, 1.0).output_every_steps,
    };
    let run = full_model_run(&varied, body, n, node, orbit.inclination_rad, kepler, &plan)
        .map_err(|e| fail(e.into()))?;
    let gamma =
        physical_libration_on_span(&run.outputs, 0.0, ERREPIME_MEASURE_DAYS).map_err(|e| fail(e.into()))?;
    Ok(amplitude_at_frequency(
        &gamma.times_days,
        &gamma.libration_rad,
        n - pericentre,
    ))
}

/// |γ| (rad) with the forcing and free frequency of the full model of
/// [`numerical_physical_libration_rad`] (forcing at n − ϖ̇, ω_u² = 3 (B − A)/C · G M♄ (1 + (5/2)
/// J2 (R♄/a)²)/a³ for the orbit radius a of mean motion n about the oblate Saturn): `equ:libfor`
/// (linear) and its first harmonic balance (the pendulum's amplitude-dependent frequency), as
/// (linear, harmonic balance).
pub fn model_physical_libration_rad(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    b_minus_a_over_c: f64,
) -> Result<(f64, f64), ValidationError> {
    let fail = |failure: RotationRunFailure| ValidationError::RotationRun {
        b_minus_a_over_c,
        source: failure,
    };
    let per_day = |w: f64| w / DAYS_PER_JULIAN_YEAR;
    let n = per_day(orbit.mean_motion_rad_per_year);
    let model = RotationModel::from_parameters(params, body, n).map_err(|e| fail(e.into()))?;
    let field = model
        .saturn
        .ok_or_else(|| fail(RotationRunFailure::NoSaturnField))?;
    let circular = CircularPrecessingOrbit::from_mean_motion(
        n,
        per_day(orbit.node_rate_rad_per_year),
        orbit.inclination_rad,
        &field,
    )
    .map_err(|e| fail(e.into()))?;
    let omega_u = (3.0 * b_minus_a_over_c * field.tidal_strength_per_day2(circular.radius_km)).sqrt();
    let forcing = n - per_day(orbit.pericentre_rate_rad_per_year);
    Ok((
        physical_libration_amplitude(orbit.eccentricity, forcing, omega_u)?.abs(),
        physical_libration_amplitude_harmonic_balance(orbit.eccentricity, forcing, omega_u)?.abs(),
    ))
}

/// The (B − A)/C of the beyond-paper points: the ends and centre of the `tab:observ` bar and the
/// midpoints between them.
pub fn errepime_numerical_abscissae(b_minus_a_over_c: &AsymmetricInterval) -> [f64; 5] {
    let (lo, mid, hi) = (
        b_minus_a_over_c.lower,
        b_minus_a_over_c.value,
        b_minus_a_over_c.upper,
    );
    [lo, 0.5 * (lo + mid), mid, 0.5 * (mid + hi), hi]
}

/// The closed-form curves of `fig:errepime` over `ERREPIME_CURVE_SAMPLES` points of a
/// (B − A)/C window, amplitudes in degrees.
struct ErrepimeCurves {
    b_minus_a_over_c: Vec<f64>,
    /// |γ| of `equ:libfor` with `equ:omegu`.
    gamma_deg: Vec<f64>,
    /// |ψ| of `equ:libtid` with `equ:omegu`.
    psi_deg: Vec<f64>,
    /// |γ| of `equ:libfor` with the full model's own frequencies, linear and harmonic balance.
    gamma_model_deg: Vec<f64>,
    gamma_balance_deg: Vec<f64>,
}

/// |γ| (deg) of `equ:libfor` with ω_u of `equ:omegu` at (B − A)/C = `xi`, our e and n.
fn closed_form_gamma_deg(e: f64, n: f64, xi: f64) -> Result<f64, ValidationError> {
    Ok(physical_libration_amplitude(e, n, free_longitudinal_frequency(n, xi)?)?.abs() * DEG_PER_RAD)
}

/// The curves of `fig:errepime` for `body` over the window (`lo`, `hi`) of (B − A)/C.
fn errepime_curves(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    (lo, hi): (f64, f64),
) -> Result<ErrepimeCurves, ValidationError> {
    let (n, e) = (orbit.mean_motion_rad_per_year, orbit.eccentricity);
    let x: Vec<f64> = (0..ERREPIME_CURVE_SAMPLES)
        .map(|k| lo + (hi - lo) * k as f64 / (ERREPIME_CURVE_SAMPLES - 1) as f64)
        .collect();
    let mut curves = ErrepimeCurves {
        b_minus_a_over_c: vec![],
        gamma_deg: Vec::with_capacity(x.len()),
        psi_deg: Vec::with_capacity(x.len()),
        gamma_model_deg: Vec::with_capacity(x.len()),
        gamma_balance_deg: Vec::with_capacity(x.len()),
    };
    for &xi in &x {
        let wu = free_longitudinal_frequency(n, xi)?;
        curves
            .gamma_deg
            .push(physical_libration_amplitude(e, n, wu)?.abs() * DEG_PER_RAD);
        curves
            .psi_deg
            .push(tidal_libration_amplitude(e, n, wu)?.abs() * DEG_PER_RAD);
        let (linear, balance) = model_physical_libration_rad(params, body, orbit, xi)?;
        curves.gamma_model_deg.push(linear * DEG_PER_RAD);
        curves.gamma_balance_deg.push(balance * DEG_PER_RAD);
    }
    curves.b_minus_a_over_c = x;
    Ok(curves)
}

/// The beyond-paper points of `fig:errepime`: (B − A)/C, |γ| of the full-model runs (deg) and
/// `equ:libfor` with the model's frequencies (rad, linear and harmonic balance).
struct ErrepimeRuns {
    b_minus_a_over_c: [f64; 5],
    gamma_deg: Vec<f64>,
    model_rad: Vec<(f64, f64)>,
}

/// Runs the full model at [`errepime_numerical_abscissae`] of the observed bar.
fn errepime_runs(
    params: &Parameters,
    body: Body,
    orbit: &BodyOrbitInputs,
    bar: &AsymmetricInterval,
) -> Result<ErrepimeRuns, ValidationError> {
    let x = errepime_numerical_abscissae(bar);
    let gamma_deg = x
        .iter()
        .map(|&xi| Ok(numerical_physical_libration_rad(params, body, orbit, xi)? * DEG_PER_RAD))
        .collect::<Result<Vec<f64>, ValidationError>>()?;
    let model_rad = x
        .iter()
        .map(|&xi| model_physical_libration_rad(params, body, orbit, xi))
        .collect::<Result<Vec<(f64, f64)>, ValidationError>>()?;
    Ok(ErrepimeRuns {
        b_minus_a_over_c: x,
        gamma_deg,
        model_rad,
    })
}

/// The panel of `fig:errepime`: the curves, the marks of the observed bar at (`marks`,
/// `marked_y`), the resonance line and the runs.
fn errepime_panel(
    e: f64,
    curves: ErrepimeCurves,
    (marks, marked_y): ([f64; 3], Vec<f64>),
    runs: &ErrepimeRuns,
) -> Panel {
    let y_max = curves
        .gamma_deg
        .iter()
        .chain(&curves.psi_deg)
        .chain(&curves.gamma_model_deg)
        .cloned()
        .fold(0.0, f64::max);
    let x = curves.b_minus_a_over_c;
    Panel {
        title: format!("Epimetheus, e = {e:.5}"),
        x_label: "(B − A)/C".into(),
        y_label: "amplitude (deg)".into(),
        series: vec![
            Series::line(
                "|γ|, closed formula of the forced libration",
                x.clone(),
                curves.gamma_deg,
            ),
            Series::line(
                "|ψ|, closed formula of the tidal libration",
                x.clone(),
                curves.psi_deg,
            ),
            // Raised above the run dots by the renderer (highlighted markers are drawn last).
            Series {
                name: "observed bar of (B − A)/C: lower end, centre, upper end".into(),
                x: marks.to_vec(),
                y: marked_y,
                style: SeriesStyle::Highlighted,
            },
            Series {
                name: "resonance ω_u = n, (B − A)/C = 1/3".into(),
                x: vec![1.0 / 3.0],
                y: vec![y_max],
                style: SeriesStyle::VerticalLine,
            },
            Series::line(
                "|γ|, same formula at n − dϖ/dt with Saturn's J2 (beyond the paper)",
                x.clone(),
                curves.gamma_model_deg,
            ),
            Series::line(
                "|γ|, same, nonlinear (harmonic balance)",
                x,
                curves.gamma_balance_deg,
            ),
            Series::points(
                "|γ|, full-model runs (beyond the paper)",
                runs.b_minus_a_over_c.to_vec(),
                runs.gamma_deg.clone(),
            ),
        ],
        frame: PanelFrame::Axes,
    }
}

/// The table of `fig:errepime`: per run, |γ| of `equ:libfor`, with the model's frequencies
/// (linear and harmonic balance) and of the run.
fn errepime_table(e: f64, n: f64, runs: &ErrepimeRuns) -> Result<TableRows, ValidationError> {
    let mut rows = vec![];
    for (xi, (g, (linear, balance))) in runs
        .b_minus_a_over_c
        .iter()
        .zip(runs.gamma_deg.iter().zip(&runs.model_rad))
    {
        rows.push(vec![
            format!("{xi:.4}"),
            format!("{:.3}", closed_form_gamma_deg(e, n, *xi)?),
            format!("{:.3}", linear * DEG_PER_RAD),
            format!("{:.3}", balance * DEG_PER_RAD),
            format!("{g:.3}"),
        ]);
    }
    Ok(TableRows {
        header: [
            "(B − A)/C",
            "|γ| equ:libfor (deg)",
            "|γ| equ:libfor, model frequencies (deg)",
            "|γ| harmonic balance, model frequencies (deg)",
            "|γ| full-model run (deg)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    })
}

/// The note of `fig:errepime` on the runs: how they are made, the two effects the closed form
/// leaves out, and |γ| at the upper end of the bar in the runs (`run_deg`) and by `equ:libfor`
/// (`closed_form_deg`).
fn errepime_runs_note(run_deg: f64, closed_form_deg: f64) -> String {
    format!(
        "Beyond the paper (which judged runs across the bar too costly): each point is a run of the full rotation model of \
         Epimetheus with A moved to give the (B − A)/C shown, on a Keplerian orbit of our n, e, I, dΩ/dt and dϖ/dt (no \
         co-orbital swap), damped for {ERREPIME_DAMPING_DAYS} d at {ERREPIME_DAMPING_RATE_PER_DAY}/d and integrated back, then \
         measured over {ERREPIME_MEASURE_DAYS} d at the anomalistic frequency n − dϖ/dt. Two effects the paper's curve leaves \
         out: (1) the model's own frequencies (forcing n − dϖ/dt, Saturn's J2 in the tidal strength) move the resonance below \
         1/3, raising the linear curve; (2) the libration is a pendulum whose frequency drops with amplitude, which detunes it \
         from the forcing: the first harmonic balance, f² G = ω_u² J1(2(G − 2e)), follows the runs (the harmonic-balance column of the figure's numbers), and at the \
         upper end of the bar |γ| is {run_deg:.1}° in the runs against {closed_form_deg:.1}° from equ:libfor. The lower bound of tab:uncert for \
         Epimetheus, taken from the linear formula, is therefore too far from the centre."
    )
}

/// The artifact `fig:errepime`: |γ| and |ψ| of Epimetheus against (B − A)/C from `equ:libfor`,
/// `equ:libtid` with `equ:omegu`, our e and n; the `tab:observ` interval marked, the resonance
/// (B − A)/C = 1/3 as a vertical line; beyond the paper, |γ| of short runs of the full model
/// across the bar with, for them, `equ:libfor` evaluated with the model's own frequencies.
pub fn errepime_figure_artifact(
    params: &Parameters,
    orbits: &OrbitInputs,
) -> Result<Artifact, ValidationError> {
    let body = Body::Epimetheus;
    let orbit = orbits.body(body);
    let (n, e) = (orbit.mean_motion_rad_per_year, orbit.eccentricity);
    let bar = propagated_uncertainty_of(params, body, orbit)?.b_minus_a_over_c;
    let curves = errepime_curves(params, body, orbit, errepime_window(&bar))?;
    let marks = [bar.lower, bar.value, bar.upper];
    let marked_y = marks
        .iter()
        .map(|&xi| closed_form_gamma_deg(e, n, xi))
        .collect::<Result<Vec<f64>, _>>()?;
    let runs = errepime_runs(params, body, orbit, &bar)?;
    let panel = errepime_panel(e, curves, (marks, marked_y), &runs);
    let mut art = Artifact::new(
        "fig:errepime",
        "Sensitivity of the librations of Epimetheus to (B − A)/C",
        Section::Discussion,
    );
    art.figure = Some(Figure {
        panels: vec![panel],
        columns: 1,
    });
    art.table = Some(errepime_table(e, n, &runs)?);
    art.note(
        "Analytical curve: γ = 2e·3x/(3x − 1) with x = (B − A)/C (equ:libfor with equ:omegu), independent of n; it diverges at \
         the secondary resonance x = 1/3, which the upper error bar of tab:observ approaches.",
    );
    let upper = runs.b_minus_a_over_c[4];
    art.note(errepime_runs_note(
        runs.gamma_deg[4],
        closed_form_gamma_deg(e, n, upper)?,
    ));
    Ok(art)
}
