//! NAFF of a complex signal: the model is a sum of complex exponentials a e^{iωτ} about
//! the centre of the span, fitted by one symmetric system solved for the real and the imaginary
//! parts; the search runs on both signs of ω.

use super::*;

struct Model {
    freqs: Vec<f64>,
    amps: Vec<Complex64>,
    rhs: Vec<Complex64>,
}

fn solve(window: &HanningWindow, m: &mut Model) -> Result<(), NaffError> {
    let k = m.freqs.len();
    let g = DMatrix::from_fn(k, k, |i, j| window.transform(m.freqs[i] - m.freqs[j]));
    let re = solve_symmetric(g.clone(), DVector::from_fn(k, |i, _| m.rhs[i].re))?;
    let im = solve_symmetric(g, DVector::from_fn(k, |i, _| m.rhs[i].im))?;
    m.amps = (0..k).map(|i| Complex64::new(re[i], im[i])).collect();
    Ok(())
}

fn residual(window: &HanningWindow, signal: &[Complex64], m: &Model, out: &mut Vec<Complex64>) {
    out.clear();
    out.extend_from_slice(signal);
    fourier::add_complex_terms(window, out, &m.freqs, &m.amps, -1.0);
}

/// Locates the frequency of the strongest exponential of `data` plus `added` (a term
/// (ω, amplitude) whose projection is added in closed form), near `seed`.
fn refine(
    window: &HanningWindow,
    data: &[Complex64],
    added: Option<(f64, Complex64)>,
    seed: f64,
    half_width: f64,
    tolerance: f64,
) -> NewtonResult<fourier::ComplexProjection> {
    let resolution = window.grid().frequency_resolution();
    newton_maximise(
        seed - half_width,
        seed + half_width,
        seed,
        resolution,
        tolerance,
        |w| {
            let mut p = fourier::complex_projection(window, data, w);
            if let Some((frequency, a)) = added {
                p = p.plus_term(window, w, frequency, a);
            }
            (p.slope(), p.curvature(), p)
        },
    )
}

/// <signal, e^{iωτ}> at the frequency `found` located on data = signal − (model terms
/// other than `skip`): the last projection of the data carried to the frequency by Taylor
/// expansion, plus the removed terms in closed form, <a_j e^{iω_j τ}, e^{iωτ}> = a_j W(ω − ω_j).
/// Falls back to a pass over the signal if the last projection is too far away.
fn signal_sum(
    window: &HanningWindow,
    signal: &[Complex64],
    m: &Model,
    skip: Option<usize>,
    found: &NewtonResult<fourier::ComplexProjection>,
) -> Complex64 {
    let omega = found.frequency;
    let delta = omega - found.evaluated_at;
    if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
        return fourier::complex_projection(window, signal, omega).value;
    }
    let removed: Complex64 = (0..m.freqs.len())
        .filter(|&j| Some(j) != skip)
        .map(|j| m.amps[j] * window.transform(omega - m.freqs[j]))
        .sum();
    found.evaluation.value_shifted_by(delta) + removed
}

fn weighted_power(window: &HanningWindow, data: &[Complex64]) -> f64 {
    window
        .weights()
        .iter()
        .zip(data)
        .map(|(w, d)| w * d.norm_sqr())
        .sum()
}

/// Re-locates each frequency on the signal with every other term removed, then
/// re-projects; repeats until no frequency moves (at most `sweeps` times).
fn refine_all(
    window: &HanningWindow,
    signal: &[Complex64],
    m: &mut Model,
    r: &mut Vec<Complex64>,
    sweeps: usize,
) -> Result<(), NaffError> {
    let resolution = window.grid().frequency_resolution();
    residual(window, signal, m, r);
    for _ in 0..sweeps {
        let mut largest_change: f64 = 0.0;
        let mut new_freqs = m.freqs.clone();
        let mut new_rhs = m.rhs.clone();
        for i in 0..m.freqs.len() {
            // The remainder with term i put back (in closed form).
            let found = refine(
                window,
                r,
                Some((m.freqs[i], m.amps[i])),
                m.freqs[i],
                0.5 * resolution,
                FINE_TOLERANCE,
            );
            largest_change = largest_change.max((found.frequency - m.freqs[i]).abs() / resolution);
            new_freqs[i] = found.frequency;
            new_rhs[i] = signal_sum(window, signal, m, Some(i), &found);
        }
        m.freqs = new_freqs;
        m.rhs = new_rhs;
        solve(window, m)?;
        residual(window, signal, m, r);
        if largest_change < SWEEP_CONVERGED {
            break;
        }
    }
    Ok(())
}

pub(super) fn run(
    window: &HanningWindow,
    signal: &[Complex64],
    options: &NaffOptions,
) -> Result<Extraction, NaffError> {
    let grid = window.grid();
    let resolution = grid.frequency_resolution();
    let mut seeder = SpectrumSeeder::new(grid.n);
    let mut m = Model {
        freqs: vec![],
        amps: vec![],
        rhs: vec![],
    };
    let mut r = signal.to_vec();
    let signal_power = weighted_power(window, signal);
    let search_tolerance = if options.refinement_sweeps > 0 {
        SEARCH_TOLERANCE
    } else {
        FINE_TOLERANCE
    };
    let stop;
    let mut retried = false;
    loop {
        if m.freqs.len() >= options.max_terms {
            stop = StopReason::MaxTerms;
            break;
        }
        if weighted_power(window, &r) <= ROUND_OFF_POWER * signal_power {
            stop = StopReason::Exhausted;
            break;
        }
        let (seed, bin) = seeder.strongest_complex(window, &r);
        let found = refine(window, &r, None, seed, 2.0 * bin, search_tolerance);
        let w = found.frequency;
        let rhs = signal_sum(window, signal, &m, None, &found);
        if let Some(&near) = m
            .freqs
            .iter()
            .min_by(|a, b| (*a - w).abs().total_cmp(&(*b - w).abs()))
        {
            let sep = (near - w).abs() / resolution;
            if sep < options.min_separation_resolutions {
                // Perhaps only the leftover of a term located with the coarse search
                // tolerance: refine everything once and search again before giving up.
                if !retried && options.refinement_sweeps > 0 {
                    retried = true;
                    refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
                    continue;
                }
                stop = StopReason::CloseFrequencies {
                    candidate: w,
                    existing: near,
                    separation_resolutions: sep,
                };
                break;
            }
        }
        retried = false;
        m.freqs.push(w);
        m.rhs.push(rhs);
        solve(window, &mut m)?;
        let modulus = m.amps[m.freqs.len() - 1].norm();
        if modulus < options.amplitude_floor {
            m.freqs.pop();
            m.rhs.pop();
            solve(window, &mut m)?;
            stop = StopReason::AmplitudeFloor {
                frequency: w,
                modulus,
            };
            break;
        }
        residual(window, signal, &m, &mut r);
    }
    if m.freqs.is_empty() {
        return Ok((vec![], stop, 1.0));
    }
    refine_all(window, signal, &mut m, &mut r, options.refinement_sweeps)?;
    let rel = (weighted_power(window, &r) / signal_power).sqrt();
    Ok((
        m.freqs.iter().copied().zip(m.amps.iter().copied()).collect(),
        stop,
        rel,
    ))
}
