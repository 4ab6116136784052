//! The NAFF iteration itself (`equ:naff` … `equ:poids`), written once for real and complex
//! samples: locate the strongest frequency of the remainder, refine it, solve the windowed
//! normal equations of all the frequencies found so far, subtract, repeat; then re-locate each
//! frequency with the other terms removed. What depends on the sample type — the basis
//! (cos ωτ and sin ωτ, or e^{iωτ}), its normal equations and its projections — is the
//! [`Sample`] trait, implemented for `f64` in `real.rs` and for `Complex64` in `complex.rs`.

use super::*;

/// What the iteration needs of a sample type: the model's amplitudes, the projections of the
/// data on the basis at one frequency, the Newton search of a peak, and the remainder.
pub(super) trait Sample: Copy {
    /// The amplitudes of all the terms of the model.
    type Amplitudes: Default;
    /// The amplitude of one term.
    type Amplitude: Copy;
    /// The projections of the signal on the basis at one frequency (right-hand side of the
    /// normal equations).
    type Sums: Copy;
    /// A projection with its derivatives in ω, as the Newton search evaluates it.
    type Projection;

    /// Solves the normal equations of the terms at `freqs` with right-hand sides `rhs`.
    fn solve(
        window: &HanningWindow,
        freqs: &[f64],
        rhs: &[Self::Sums],
    ) -> Result<Self::Amplitudes, NaffError>;
    /// Term `i` of `amplitudes`.
    fn amplitude(amplitudes: &Self::Amplitudes, i: usize) -> Self::Amplitude;
    /// Subtracts the model (`freqs`, `amplitudes`) from `out`, sample by sample.
    fn subtract_model(window: &HanningWindow, out: &mut [Self], freqs: &[f64], amplitudes: &Self::Amplitudes);
    /// Locates the frequency of the strongest term of `data` plus `added` (a term (ω,
    /// amplitude) whose projection is added in closed form), within `half_width` of `seed`.
    fn refine(
        window: &HanningWindow,
        data: &[Self],
        added: Option<(f64, Self::Amplitude)>,
        seed: f64,
        half_width: f64,
        tolerance: f64,
    ) -> NewtonResult<Self::Projection>;
    /// The projections of `signal` at the frequency `found` located on data = signal − (model
    /// terms other than `skip`): the search's last projection carried to the frequency by Taylor
    /// expansion plus the removed terms in closed form, or a pass over the signal if the last
    /// projection is too far away.
    fn signal_sums(
        window: &HanningWindow,
        signal: &[Self],
        freqs: &[f64],
        amplitudes: &Self::Amplitudes,
        skip: Option<usize>,
        found: &NewtonResult<Self::Projection>,
    ) -> Self::Sums;
    /// Σ w_j |d_j|², the window-weighted power of `data`.
    fn weighted_power(window: &HanningWindow, data: &[Self]) -> f64;
    /// The frequency of the largest peak of the windowed spectrum of `data`, and the bin width.
    fn strongest(seeder: &mut SpectrumSeeder, window: &HanningWindow, data: &[Self]) -> (f64, f64);
    /// The projections of the constant part of `signal` when the peak at `seed` (bins of
    /// width `bin`) is the constant, `None` when it is a frequency to refine.
    fn constant_sums(window: &HanningWindow, signal: &[Self], seed: f64, bin: f64) -> Option<Self::Sums>;
    /// Whether a term at `frequency` is re-located by the final refinement.
    fn is_refined(frequency: f64) -> bool;
    /// |amplitude| of a term, in the signal's unit.
    fn modulus(amplitude: Self::Amplitude) -> f64;
    /// The complex amplitude A about the centre of the span (a real term is Re(A e^{iωτ})).
    fn complex_amplitude(amplitude: Self::Amplitude) -> Complex64;
}

/// State of an analysis: the frequencies found, their amplitudes, and the projections of the
/// signal at each (cached).
struct Model<S: Sample> {
    freqs: Vec<f64>,
    amplitudes: S::Amplitudes,
    rhs: Vec<S::Sums>,
}

impl<S: Sample> Model<S> {
    fn solve(&mut self, window: &HanningWindow) -> Result<(), NaffError> {
        self.amplitudes = S::solve(window, &self.freqs, &self.rhs)?;
        Ok(())
    }

    /// `out` = signal − model.
    fn residual(&self, window: &HanningWindow, signal: &[S], out: &mut Vec<S>) {
        out.clear();
        out.extend_from_slice(signal);
        S::subtract_model(window, out, &self.freqs, &self.amplitudes);
    }

    fn signal_sums(
        &self,
        window: &HanningWindow,
        signal: &[S],
        skip: Option<usize>,
        found: &NewtonResult<S::Projection>,
    ) -> S::Sums {
        S::signal_sums(window, signal, &self.freqs, &self.amplitudes, skip, found)
    }
}

/// Re-locates each frequency on the signal with every other term removed, then
/// re-projects; repeats until no frequency moves (at most `sweeps` times).
fn refine_all<S: Sample>(
    window: &HanningWindow,
    signal: &[S],
    m: &mut Model<S>,
    r: &mut Vec<S>,
    sweeps: usize,
) -> Result<(), NaffError> {
    let resolution = window.grid().frequency_resolution();
    m.residual(window, signal, r);
    for _ in 0..sweeps {
        let mut largest_change: f64 = 0.0;
        let mut new_freqs = m.freqs.clone();
        let mut new_rhs = m.rhs.clone();
        for i in 0..m.freqs.len() {
            if !S::is_refined(m.freqs[i]) {
                continue;
            }
            // The remainder with term i put back (in closed form).
            let term = (m.freqs[i], S::amplitude(&m.amplitudes, i));
            let found = S::refine(
                window,
                r,
                Some(term),
                m.freqs[i],
                0.5 * resolution,
                FINE_TOLERANCE,
            );
            largest_change = largest_change.max((found.frequency - m.freqs[i]).abs() / resolution);
            new_freqs[i] = found.frequency;
            new_rhs[i] = m.signal_sums(window, signal, Some(i), &found);
        }
        m.freqs = new_freqs;
        m.rhs = new_rhs;
        m.solve(window)?;
        m.residual(window, signal, r);
        if largest_change < SWEEP_CONVERGED {
            break;
        }
    }
    Ok(())
}

/// NAFF of `signal` on the grid of `window`: the terms (ω, complex amplitude about the centre
/// of the span), why the iteration stopped, and the relative residual.
pub(super) fn run<S: Sample>(
    window: &HanningWindow,
    signal: &[S],
    options: &NaffOptions,
) -> Result<Extraction, NaffError> {
    let mut search = Search::new(window, signal, options);
    let stop = search.find_terms()?;
    if search.model.freqs.is_empty() {
        return Ok((vec![], stop, 1.0));
    }
    search.finish(stop)
}

/// An analysis under way: the signal, the model of the terms found so far and the remainder
/// (signal − model).
struct Search<'a, S: Sample> {
    window: &'a HanningWindow,
    signal: &'a [S],
    options: &'a NaffOptions,
    seeder: SpectrumSeeder,
    model: Model<S>,
    remainder: Vec<S>,
    /// Σ w |signal|², the scale of the remainder's power.
    signal_power: f64,
}

impl<'a, S: Sample> Search<'a, S> {
    fn new(window: &'a HanningWindow, signal: &'a [S], options: &'a NaffOptions) -> Self {
        Search {
            window,
            signal,
            options,
            seeder: SpectrumSeeder::new(window.grid().n),
            model: Model {
                freqs: vec![],
                amplitudes: S::Amplitudes::default(),
                rhs: vec![],
            },
            remainder: signal.to_vec(),
            signal_power: S::weighted_power(window, signal),
        }
    }

    /// Adds the strongest term of the remainder, one at a time, until a stop: the term count,
    /// an exhausted remainder, a frequency not resolved from one found (after one refinement of
    /// all the terms, which may remove the leftover of a coarsely located one), or a term
    /// below the amplitude floor.
    fn find_terms(&mut self) -> Result<StopReason, NaffError> {
        let mut retried = false;
        loop {
            if let Some(stop) = self.stop_before_search() {
                return Ok(stop);
            }
            let (w, rhs) = self.strongest_remaining();
            if let Some((near, sep)) = self.unresolved_from_found(w) {
                if !retried && self.options.refinement_sweeps > 0 {
                    retried = true;
                    self.refine_all(self.options.refinement_sweeps)?;
                    continue;
                }
                return Ok(StopReason::CloseFrequencies {
                    candidate: w,
                    existing: near,
                    separation_resolutions: sep,
                });
            }
            retried = false;
            if let Some(stop) = self.add_term(w, rhs)? {
                return Ok(stop);
            }
        }
    }

    /// The term count reached, or nothing left above round-off in the remainder.
    fn stop_before_search(&self) -> Option<StopReason> {
        if self.model.freqs.len() >= self.options.max_terms {
            return Some(StopReason::MaxTerms);
        }
        if S::weighted_power(self.window, &self.remainder) <= ROUND_OFF_POWER * self.signal_power {
            return Some(StopReason::Exhausted);
        }
        None
    }

    /// The frequency of the strongest peak of the remainder (0 for the constant), located with
    /// the coarse tolerance when a final refinement follows, and the signal's projections there.
    fn strongest_remaining(&mut self) -> (f64, S::Sums) {
        let search_tolerance = if self.options.refinement_sweeps > 0 {
            SEARCH_TOLERANCE
        } else {
            FINE_TOLERANCE
        };
        let (window, signal) = (self.window, self.signal);
        let (seed, bin) = S::strongest(&mut self.seeder, window, &self.remainder);
        match S::constant_sums(window, signal, seed, bin) {
            Some(rhs) => (0.0, rhs),
            None => {
                let found = S::refine(window, &self.remainder, None, seed, 2.0 * bin, search_tolerance);
                (
                    found.frequency,
                    self.model.signal_sums(window, signal, None, &found),
                )
            }
        }
    }

    /// The found frequency nearest to `w` and their separation in resolution units, when it is
    /// below the separation required.
    fn unresolved_from_found(&self, w: f64) -> Option<(f64, f64)> {
        let resolution = self.window.grid().frequency_resolution();
        let &near = self
            .model
            .freqs
            .iter()
            .min_by(|a, b| (*a - w).abs().total_cmp(&(*b - w).abs()))?;
        let sep = (near - w).abs() / resolution;
        (sep < self.options.min_separation_resolutions).then_some((near, sep))
    }

    /// Adds the term at `w` (projections `rhs`) to the model and the remainder; drops it again
    /// and stops when its amplitude is below the floor.
    fn add_term(&mut self, w: f64, rhs: S::Sums) -> Result<Option<StopReason>, NaffError> {
        let m = &mut self.model;
        m.freqs.push(w);
        m.rhs.push(rhs);
        m.solve(self.window)?;
        let last = m.freqs.len() - 1;
        let modulus = S::modulus(S::amplitude(&m.amplitudes, last));
        if modulus < self.options.amplitude_floor {
            m.freqs.pop();
            m.rhs.pop();
            m.solve(self.window)?;
            return Ok(Some(StopReason::AmplitudeFloor {
                frequency: w,
                modulus,
            }));
        }
        m.residual(self.window, self.signal, &mut self.remainder);
        Ok(None)
    }

    /// [`refine_all`] on this search's model and remainder.
    fn refine_all(&mut self, sweeps: usize) -> Result<(), NaffError> {
        refine_all(
            self.window,
            self.signal,
            &mut self.model,
            &mut self.remainder,
            sweeps,
        )
    }

    /// The final refinement, then the terms, `stop` and the relative residual.
    fn finish(mut self, stop: StopReason) -> Result<Extraction, NaffError> {
        self.refine_all(self.options.refinement_sweeps)?;
        let rel = (S::weighted_power(self.window, &self.remainder) / self.signal_power).sqrt();
        let m = &self.model;
        let terms = (0..m.freqs.len())
            .map(|i| (m.freqs[i], S::complex_amplitude(S::amplitude(&m.amplitudes, i))))
            .collect();
        Ok((terms, stop, rel))
    }
}
