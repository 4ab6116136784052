//! The free librations of a rotation run (`tab:freqlib`): the free periods T_u, T_v, T_w by
//! frequency analysis (NAFF, `crate::naff`) of the signals ψ (u, longitude), R (v, obliquity) and
//! ξ_q (w, wobble) of a run of [`crate::rotation::runs`] — the forced terms are integer
//! combinations of the orbital frequencies, the free ones are not ([`free_librations`],
//! [`free_librations_by_contrast`]) — and the amplitudes of the free terms of a run at given
//! free frequencies ([`free_term_amplitudes`], [`amplitude_at_frequency`]).

use crate::naff::{analyse, CombinationSpace, Fundamental, NaffOptions, Signal};
use crate::rotation::runs::{RunError, RunOutput};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The orbital frequencies the forced terms are combinations of (rad/day).
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitalFrequencies {
    /// Named frequencies with the largest |k| searched for each, e.g. ("lambda", n, 3),
    /// ("Omega", Ω̇, 1), ("varpi", ϖ̇, 1). Keep the node and pericentre multiples small: their
    /// rates nearly cancel, so wide bounds fill the frequency axis with combinations.
    pub fundamentals: Vec<(String, f64, i32)>,
    /// Frequency tolerance of the match (rad/day).
    pub tolerance_rad_per_day: f64,
}

impl OrbitalFrequencies {
    /// Whether `frequency` (sign ignored) is within the tolerance of a combination of the
    /// orbital frequencies and of the free frequencies `known_free` (each used at most once: the
    /// node and pericentre rates nearly cancel, so wide bounds would make the combinations dense).
    pub fn is_combination(&self, frequency: f64, known_free: &[f64]) -> bool {
        let mut fundamentals: Vec<Fundamental> = self
            .fundamentals
            .iter()
            .map(|(name, w, _)| Fundamental {
                name: name.clone(),
                frequency: *w,
                phase_rad: 0.0,
            })
            .collect();
        let mut bounds: Vec<(i32, i32)> = self.fundamentals.iter().map(|(_, _, k)| (-*k, *k)).collect();
        for (k, w) in known_free.iter().enumerate() {
            fundamentals.push(Fundamental {
                name: format!("free{k}"),
                frequency: *w,
                phase_rad: 0.0,
            });
            bounds.push((-1, 1));
        }
        let space = CombinationSpace::new(fundamentals, bounds);
        space
            .identify(frequency.abs(), None, self.tolerance_rad_per_day)
            .is_some()
    }

    /// Whether `frequency` (sign ignored) is a combination of the orbital frequencies alone.
    pub fn is_forced(&self, frequency: f64) -> bool {
        self.is_combination(frequency, &[])
    }
}

/// The signals of the three free modes: ψ for u (longitude), R for v (obliquity), ξ_q for w (wobble).
fn mode_signals(states: &[[f64; 6]], tidal_libration_rad: &[f64]) -> [(&'static str, Vec<f64>); 3] {
    [
        ("psi", tidal_libration_rad.to_vec()),
        ("R", states.iter().map(|y| y[3]).collect()),
        ("xi_q", states.iter().map(|y| y[4]).collect()),
    ]
}

/// A free term found by the frequency analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeTerm {
    /// Frequency (rad/day, positive).
    pub frequency_rad_per_day: f64,
    /// Period (days).
    pub period_days: f64,
    /// Amplitude in the unit of the mode's signal (rad for ψ, nC-units for R and ξ_q).
    pub amplitude: f64,
}

/// The free terms of the three modes, in the order (u, v, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeLibrations {
    /// T_u, T_v, T_w terms.
    pub modes: [FreeTerm; 3],
}

/// NAFF of ψ, R and ξ_q of a run (uniform sampling, chronological). In ψ, the strongest term
/// that is not a combination of the orbital frequencies is the free term u; in R (then ξ_q), the
/// strongest term that is not a combination of the orbital frequencies and of the free
/// frequencies already found is v (then w): the coupling puts lines of ω_u into R and ξ_q.
pub fn free_librations(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    orbital: &OrbitalFrequencies,
    max_terms: usize,
) -> Result<FreeLibrations, RunError> {
    strongest_free_lines(
        times_days,
        states,
        tidal_libration_rad,
        orbital,
        max_terms,
        |_, _, _| true,
    )
}

/// Free terms by contrast with a run without free librations: NAFF of ψ, R and ξ_q of a run
/// started away from the equilibrium (`excited`), keeping in each signal the strongest line
/// (i) that the reference run (same orbit and span, free librations damped) does not show —
/// its amplitude there is below `contrast` times its amplitude in the excited run — and (ii) that
/// is not a combination of the orbital frequencies with the free frequencies already found.
/// Forced lines are the same in both runs whatever their frequency, so (i) needs no catalogue of
/// forced combinations; (ii) discards the modulations of a free line found earlier (for Janus,
/// ω_v + ϖ̇ − Ω̇ lies 0.025 rad/d from ω_w in ξ_q); (iii) lines within `sideband_half_width` of a
/// free frequency already found are that mode's own sidebands (a slow modulation of the orbit,
/// such as the swaps, spreads a free line over a band: for Epimetheus, whose ω_u changes between
/// swaps, lines 0.005 rad/d from ω_u carry a third of its amplitude).
#[allow(clippy::too_many_arguments)]
pub fn free_librations_by_contrast(
    excited: &RunOutput,
    excited_psi: &[f64],
    reference: &RunOutput,
    reference_psi: &[f64],
    orbital: &OrbitalFrequencies,
    contrast: f64,
    sideband_half_width_rad_per_day: f64,
    max_terms: usize,
) -> Result<FreeLibrations, RunError> {
    let count = excited.times_days.len().min(reference.times_days.len());
    let reference_signals = mode_signals(&reference.states[..count], &reference_psi[..count]);
    let reference_times = &reference.times_days[..count];
    strongest_free_lines(
        &excited.times_days,
        &excited.states,
        excited_psi,
        orbital,
        max_terms,
        |mode, term, found| {
            let w = term.frequency.abs();
            found
                .iter()
                .all(|f| (w - f).abs() > sideband_half_width_rad_per_day)
                && amplitude_at_frequency(reference_times, &reference_signals[mode].1, w)
                    < contrast * term.modulus()
        },
    )
}

/// In each mode signal (ψ, R, ξ_q in turn), the strongest NAFF line that is not the constant,
/// not a combination of the orbital frequencies with the free frequencies found so far, and that
/// `accept(mode, line, found)` keeps.
fn strongest_free_lines(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    orbital: &OrbitalFrequencies,
    max_terms: usize,
    accept: impl Fn(usize, &crate::naff::Term, &[f64]) -> bool,
) -> Result<FreeLibrations, RunError> {
    let signals = mode_signals(states, tidal_libration_rad);
    let mut modes = [FreeTerm {
        frequency_rad_per_day: 0.0,
        period_days: 0.0,
        amplitude: 0.0,
    }; 3];
    let mut found: Vec<f64> = Vec::with_capacity(3);
    for (mode, (slot, (name, values))) in modes.iter_mut().zip(signals).enumerate() {
        let signal =
            Signal::real_at(times_days, values).map_err(|source| RunError::Naff { signal: name, source })?;
        let options = NaffOptions {
            max_terms,
            epoch: times_days[0],
            ..NaffOptions::default()
        };
        let spectrum =
            analyse(&signal, &options).map_err(|source| RunError::Naff { signal: name, source })?;
        let free = spectrum
            .by_amplitude()
            .into_iter()
            .filter(|term| {
                term.frequency.abs() > spectrum.resolution && !orbital.is_combination(term.frequency, &found)
            })
            .find(|term| accept(mode, term, &found))
            .ok_or(RunError::NoFreeTerm { signal: name })?;
        let w = free.frequency.abs();
        found.push(w);
        *slot = FreeTerm {
            frequency_rad_per_day: w,
            period_days: 2.0 * PI / w,
            amplitude: free.modulus(),
        };
    }
    Ok(FreeLibrations { modes })
}

/// Amplitude of the sinusoid of frequency ω in a real, uniformly sampled signal, by projection
/// on e^{iωt} with a Hanning window (the weighted mean removed first). Leakage from a term at
/// distance Δω falls as (resolution/Δω)³, negligible for the well separated free terms here.
pub fn amplitude_at_frequency(times_days: &[f64], values: &[f64], frequency_rad_per_day: f64) -> f64 {
    let count = values.len();
    if count < 2 {
        return 0.0;
    }
    let t0 = times_days[0];
    let span = times_days[count - 1] - t0;
    let weights: Vec<f64> = times_days
        .iter()
        .map(|t| 1.0 - (2.0 * PI * (t - t0) / span).cos())
        .collect();
    let total: f64 = weights.iter().sum();
    let mean = weights.iter().zip(values).map(|(w, v)| w * v).sum::<f64>() / total;
    let sum: Complex64 = times_days
        .iter()
        .zip(values)
        .zip(&weights)
        .map(|((t, v), w)| Complex64::from_polar(w * (v - mean), -frequency_rad_per_day * (t - t0)))
        .sum();
    2.0 * sum.norm() / total
}

/// Amplitudes of the free terms (u, v, w) of a run at the given free frequencies, measured in
/// the same signals as [`free_librations`] (ψ, R, ξ_q).
pub fn free_term_amplitudes(
    times_days: &[f64],
    states: &[[f64; 6]],
    tidal_libration_rad: &[f64],
    frequencies_rad_per_day: [f64; 3],
) -> [f64; 3] {
    let signals = mode_signals(states, tidal_libration_rad);
    let mut out = [0.0; 3];
    for ((slot, (_, values)), w) in out.iter_mut().zip(signals).zip(frequencies_rad_per_day) {
        *slot = amplitude_at_frequency(times_days, &values, w);
    }
    out
}
