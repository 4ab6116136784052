//! Quasi-periodic series Σ A_k e^{i(ω_k (t − epoch) + θ_k)} (complex) or their real parts
//! (cosine or sine series), plus an optional linear part — the synthetic representation
//! the paper gives of its signals (e.g. `tab:smajan`, `tab:lambjan`) and that NAFF returns.

use super::combination::SeriesConvention;
use super::Spectrum;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// One term: amplitude (signed, as printed), frequency (rad per time unit), phase (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeriesTerm {
    pub frequency: f64,
    pub amplitude: f64,
    pub phase_rad: f64,
}

/// A quasi-periodic series in one of the paper's conventions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuasiPeriodicSeries {
    pub convention: SeriesConvention,
    pub epoch: f64,
    pub terms: Vec<SeriesTerm>,
    /// Linear part `rate · (t − epoch) + offset` added to the real part (e.g. the proper
    /// mode λ removed from a mean longitude before its analysis).
    pub linear_rate: f64,
    pub linear_offset: f64,
}

impl QuasiPeriodicSeries {
    /// An empty series.
    pub fn new(convention: SeriesConvention, epoch: f64) -> Self {
        QuasiPeriodicSeries {
            convention,
            epoch,
            terms: vec![],
            linear_rate: 0.0,
            linear_offset: 0.0,
        }
    }

    /// Value at t: complex for an exponential series, real part only otherwise.
    pub fn evaluate(&self, t: f64) -> Complex64 {
        let dt = t - self.epoch;
        let mut z = Complex64::new(self.linear_rate * dt + self.linear_offset, 0.0);
        for term in &self.terms {
            let arg = term.frequency * dt + term.phase_rad;
            z += match self.convention {
                SeriesConvention::Cosine => Complex64::new(term.amplitude * arg.cos(), 0.0),
                SeriesConvention::Sine => Complex64::new(term.amplitude * arg.sin(), 0.0),
                SeriesConvention::Exponential => Complex64::from_polar(term.amplitude, arg),
            };
        }
        z
    }

    /// Real value at t (the real part).
    pub fn evaluate_real(&self, t: f64) -> f64 {
        self.evaluate(t).re
    }

    /// Time derivative at t.
    pub fn derivative(&self, t: f64) -> Complex64 {
        let dt = t - self.epoch;
        let mut z = Complex64::new(self.linear_rate, 0.0);
        for term in &self.terms {
            let arg = term.frequency * dt + term.phase_rad;
            let w = term.frequency * term.amplitude;
            z += match self.convention {
                SeriesConvention::Cosine => Complex64::new(-w * arg.sin(), 0.0),
                SeriesConvention::Sine => Complex64::new(w * arg.cos(), 0.0),
                SeriesConvention::Exponential => Complex64::new(0.0, 1.0) * Complex64::from_polar(w, arg),
            };
        }
        z
    }

    /// The same series keeping only its `count` terms of largest amplitude (in their order);
    /// the linear part is kept.
    pub fn truncated(&self, count: usize) -> Self {
        let mut ranked: Vec<usize> = (0..self.terms.len()).collect();
        ranked.sort_by(|&a, &b| {
            self.terms[b]
                .amplitude
                .abs()
                .total_cmp(&self.terms[a].amplitude.abs())
        });
        ranked.truncate(count);
        ranked.sort_unstable();
        QuasiPeriodicSeries {
            terms: ranked.into_iter().map(|i| self.terms[i]).collect(),
            ..self.clone()
        }
    }

    /// The series of a NAFF spectrum (real spectra as cosines with positive amplitudes).
    pub fn from_spectrum(spectrum: &Spectrum) -> Self {
        let convention = match spectrum.kind {
            super::SignalKind::Real => SeriesConvention::Cosine,
            super::SignalKind::Complex => SeriesConvention::Exponential,
        };
        let terms = spectrum
            .terms
            .iter()
            .map(|t| SeriesTerm {
                frequency: t.frequency,
                amplitude: t.modulus(),
                phase_rad: t.phase_rad(),
            })
            .collect();
        QuasiPeriodicSeries {
            convention,
            epoch: spectrum.epoch,
            terms,
            linear_rate: 0.0,
            linear_offset: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_and_cosine_conventions_agree_with_a_quarter_turn() {
        let mut c = QuasiPeriodicSeries::new(SeriesConvention::Cosine, 0.0);
        c.terms.push(SeriesTerm {
            frequency: 2.0,
            amplitude: 1.5,
            phase_rad: 0.3 - std::f64::consts::FRAC_PI_2,
        });
        let mut s = QuasiPeriodicSeries::new(SeriesConvention::Sine, 0.0);
        s.terms.push(SeriesTerm {
            frequency: 2.0,
            amplitude: 1.5,
            phase_rad: 0.3,
        });
        for &t in &[0.0, 0.7, -3.2] {
            assert!((c.evaluate_real(t) - s.evaluate_real(t)).abs() < 1e-14);
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let mut e = QuasiPeriodicSeries::new(SeriesConvention::Exponential, 1.0);
        e.terms.push(SeriesTerm {
            frequency: -13.0,
            amplitude: 1e-3,
            phase_rad: 2.0,
        });
        e.terms.push(SeriesTerm {
            frequency: 0.05,
            amplitude: 8e-6,
            phase_rad: -2.1,
        });
        e.linear_rate = 0.5;
        let h = 1e-6;
        let fd = (e.evaluate(0.4 + h) - e.evaluate(0.4 - h)) / (2.0 * h);
        assert!((fd - e.derivative(0.4)).norm() < 1e-9);
    }

    #[test]
    fn truncation_keeps_the_strongest_terms_in_order_and_the_linear_part() {
        let mut e = QuasiPeriodicSeries::new(SeriesConvention::Sine, 0.0);
        for (frequency, amplitude) in [(1.0, 0.5), (3.0, -0.06), (5.0, 0.02), (7.0, -0.3)] {
            e.terms.push(SeriesTerm {
                frequency,
                amplitude,
                phase_rad: 0.1,
            });
        }
        e.linear_rate = 2.0;
        let cut = e.truncated(2);
        assert_eq!(
            cut.terms.iter().map(|t| t.frequency).collect::<Vec<_>>(),
            vec![1.0, 7.0]
        );
        assert_eq!(cut.linear_rate, 2.0);
        // What the cut leaves out is exactly the sum of the dropped terms.
        let t = 0.37;
        let dropped = -0.06 * (3.0 * t + 0.1_f64).sin() + 0.02 * (5.0 * t + 0.1_f64).sin();
        assert!((e.evaluate_real(t) - cut.evaluate_real(t) - dropped).abs() < 1e-15);
        assert_eq!(e.truncated(10), e);
    }
}
