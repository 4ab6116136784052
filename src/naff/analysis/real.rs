//! NAFF of a real signal: the model is a sum of cos ωτ and sin ωτ terms about the centre
//! of the span (a constant is the cosine at ω = 0), fitted by the even and odd normal
//! equations; the search runs on ω ≥ 0.

use super::*;

/// State of a real analysis: frequencies (ω ≥ 0, ω = 0 for a constant) and the
/// coefficients of cos ωτ and sin ωτ about the centre of the span.
struct Model {
    freqs: Vec<f64>,
    cos_coef: Vec<f64>,
    sin_coef: Vec<f64>,
    /// <f, cos ω τ> and <f, sin ω τ> of the signal, cached per frequency.
    rhs: Vec<(f64, f64)>,
}

fn solve(window: &HanningWindow, m: &mut Model) -> Result<(), NaffError> {
    let k = m.freqs.len();
    let wt = |x: f64| window.transform(x);
    // Even block: cosines (a constant is the cosine at ω = 0).
    let g_even = DMatrix::from_fn(k, k, |i, j| {
        0.5 * (wt(m.freqs[i] - m.freqs[j]) + wt(m.freqs[i] + m.freqs[j]))
    });
    let b_even = DVector::from_fn(k, |i, _| m.rhs[i].0);
    let c = solve_symmetric(g_even, b_even)?;
    // Odd block: sines, for ω > 0 only.
    let odd: Vec<usize> = (0..k).filter(|&i| m.freqs[i] > 0.0).collect();
    let ko = odd.len();
    let g_odd = DMatrix::from_fn(ko, ko, |a, b| {
        let (i, j) = (odd[a], odd[b]);
        0.5 * (wt(m.freqs[i] - m.freqs[j]) - wt(m.freqs[i] + m.freqs[j]))
    });
    let b_odd = DVector::from_fn(ko, |a, _| m.rhs[odd[a]].1);
    let s = if ko > 0 {
        solve_symmetric(g_odd, b_odd)?
    } else {
        DVector::zeros(0)
    };
    m.cos_coef = c.iter().copied().collect();
    m.sin_coef = vec![0.0; k];
    for (a, &i) in odd.iter().enumerate() {
        m.sin_coef[i] = s[a];
    }
    Ok(())
}

fn residual(window: &HanningWindow, signal: &[f64], m: &Model, out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(signal);
    fourier::add_real_terms(window, out, &m.freqs, &m.cos_coef, &m.sin_coef, -1.0);
}

/// Locates the frequency of the strongest sinusoid of `data` plus `added` (a term
/// (ω, cos coefficient, sin coefficient) whose projection is added in closed form), near `seed`.
fn refine(
    window: &HanningWindow,
    data: &[f64],
    added: Option<(f64, f64, f64)>,
    seed: f64,
    half_width: f64,
    tolerance: f64,
) -> NewtonResult<fourier::RealProjection> {
    let resolution = window.grid().frequency_resolution();
    let lo = (seed - half_width).max(1e-3 * resolution);
    let hi = seed + half_width;
    newton_maximise(lo, hi, seed, resolution, tolerance, |w| {
        let mut sums = fourier::real_sums_with_derivatives(window, data, w);
        if let Some((frequency, c, s)) = added {
            sums = sums.plus(&fourier::CosSinSums::of_term(window, w, frequency, c, s));
        }
        let p = fourier::RealProjection::from_sums(window, w, sums);
        (p.d1, p.d2, p)
    })
}

/// Σ over the model's terms (all but `skip`) of their windowed sums against cos ωτ and
/// sin ωτ, in closed form: <cos ω_j τ, cos ωτ> = ½[W(ω−ω_j) + W(ω+ω_j)],
/// <sin ω_j τ, sin ωτ> = ½[W(ω−ω_j) − W(ω+ω_j)], and the cross sums vanish because the
/// grid and the window are symmetric about the centre.
fn model_sums(window: &HanningWindow, m: &Model, skip: Option<usize>, omega: f64) -> (f64, f64) {
    let (mut c, mut s) = (0.0, 0.0);
    for j in (0..m.freqs.len()).filter(|&j| Some(j) != skip) {
        let (minus, plus) = (
            window.transform(omega - m.freqs[j]),
            window.transform(omega + m.freqs[j]),
        );
        c += m.cos_coef[j] * 0.5 * (minus + plus);
        s += m.sin_coef[j] * 0.5 * (minus - plus);
    }
    (c, s)
}

/// <signal, cos ωτ> and <signal, sin ωτ> at the frequency `found` located on
/// data = signal − (model terms other than `skip`): the search's last projection of the
/// data, carried to the frequency by Taylor expansion, plus the removed terms in closed
/// form. Falls back to a pass over the signal if the last projection is too far away.
fn signal_sums(
    window: &HanningWindow,
    signal: &[f64],
    m: &Model,
    skip: Option<usize>,
    found: &NewtonResult<fourier::RealProjection>,
) -> (f64, f64) {
    let omega = found.frequency;
    let delta = omega - found.evaluated_at;
    if delta.abs() > TAYLOR_REACH * window.grid().frequency_resolution() {
        return fourier::real_cos_sin_sums(window, signal, omega);
    }
    let (dc, ds) = found.evaluation.sums_shifted_by(delta);
    let (mc, ms) = model_sums(window, m, skip, omega);
    (dc + mc, ds + ms)
}

fn weighted_power(window: &HanningWindow, data: &[f64]) -> f64 {
    window.weights().iter().zip(data).map(|(w, d)| w * d * d).sum()
}

/// Re-locates each frequency on the signal with every other term removed, then
/// re-projects; repeats until no frequency moves (at most `sweeps` times).
fn refine_all(
    window: &HanningWindow,
    signal: &[f64],
    m: &mut Model,
    r: &mut Vec<f64>,
    sweeps: usize,
) -> Result<(), NaffError> {
    let resolution = window.grid().frequency_resolution();
    residual(window, signal, m, r);
    for _ in 0..sweeps {
        let mut largest_change: f64 = 0.0;
        let mut new_freqs = m.freqs.clone();
        let mut new_rhs = m.rhs.clone();
        for i in 0..m.freqs.len() {
            if m.freqs[i] == 0.0 {
                continue;
            }
            // The remainder with term i put back (in closed form).
            let term = (m.freqs[i], m.cos_coef[i], m.sin_coef[i]);
            let found = refine(
                window,
                r,
                Some(term),
                m.freqs[i],
                0.5 * resolution,
                FINE_TOLERANCE,
            );
            largest_change = largest_change.max((found.frequency - m.freqs[i]).abs() / resolution);
            new_freqs[i] = found.frequency;
            new_rhs[i] = signal_sums(window, signal, m, Some(i), &found);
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
    signal: &[f64],
    options: &NaffOptions,
) -> Result<Extraction, NaffError> {
    let grid = window.grid();
    let resolution = grid.frequency_resolution();
    let mut seeder = SpectrumSeeder::new(grid.n);
    let mut m = Model {
        freqs: vec![],
        cos_coef: vec![],
        sin_coef: vec![],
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
        let (seed, bin) = seeder.strongest_real(window, &r);
        // A peak in the first bin is the constant part of the signal.
        let (w, rhs) = if seed < 0.5 * bin {
            (0.0, fourier::real_cos_sin_sums(window, signal, 0.0))
        } else {
            let found = refine(window, &r, None, seed, 2.0 * bin, search_tolerance);
            (found.frequency, signal_sums(window, signal, &m, None, &found))
        };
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
        let last = m.freqs.len() - 1;
        let modulus = m.cos_coef[last].hypot(m.sin_coef[last]);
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
    // cos/sin coefficients about the centre → complex amplitude A with term = Re(A e^{iωτ}).
    let terms = (0..m.freqs.len())
        .map(|i| (m.freqs[i], Complex64::new(m.cos_coef[i], -m.sin_coef[i])))
        .collect();
    Ok((terms, stop, rel))
}
