//! Naming the terms of a frequency analysis: each frequency is matched to an integer
//! combination Σ k_i ω_i of fundamental frequencies (the proper modes of `tab:propmod`,
//! regenerated), and its phase to Σ k_i θ_i, which tells apart modes whose frequencies a
//! 100-year span cannot separate (ϖ_J and ϖ_E, Ω_J and Ω_E), as the paper does.
//!
//! Also folds a term into the printed convention of the paper's tables: a cosine, sine or
//! complex-exponential series whose amplitude carries a sign, the phase being that of the
//! combination (a minus sign standing for a half-turn).

use crate::units::wrap_pi;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// A fundamental frequency with its phase at the epoch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fundamental {
    /// ASCII name used in result keys (`lambda`, `phi`, `varpi_J`, ...).
    pub name: String,
    /// rad per time unit.
    pub frequency: f64,
    /// Phase at the epoch, rad.
    pub phase_rad: f64,
}

/// The integer combinations to search: one inclusive range per fundamental.
#[derive(Debug, Clone, PartialEq)]
pub struct CombinationSpace {
    pub fundamentals: Vec<Fundamental>,
    pub bounds: Vec<(i32, i32)>,
}

/// The combination given to a term.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// k_i, in the order of the fundamentals.
    pub coefficients: Vec<i32>,
    /// Σ k_i ω_i.
    pub predicted_frequency: f64,
    /// Observed minus predicted frequency.
    pub residual: f64,
    /// Σ k_i θ_i, wrapped to (−π, π].
    pub predicted_phase_rad: f64,
    /// Candidates that fitted the frequency tolerance (1 means unambiguous).
    pub candidates: usize,
}

impl Identification {
    /// The combination as a key fragment, e.g. `1,0,-1`.
    pub fn key(&self) -> String {
        self.coefficients
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }
    /// Sum of |k_i|.
    pub fn order(&self) -> i32 {
        self.coefficients.iter().map(|k| k.abs()).sum()
    }
}

/// Largest phase mismatch (modulo a half-turn) accepted when phases decide between candidates.
pub const PHASE_TOLERANCE_RAD: f64 = 20.0 * PI / 180.0;

impl CombinationSpace {
    /// A search space; `bounds` must have one range per fundamental.
    pub fn new(fundamentals: Vec<Fundamental>, bounds: Vec<(i32, i32)>) -> Self {
        assert_eq!(
            fundamentals.len(),
            bounds.len(),
            "one integer range per fundamental"
        );
        CombinationSpace { fundamentals, bounds }
    }

    fn for_each_combination(&self, mut visit: impl FnMut(&[i32])) {
        let n = self.bounds.len();
        if n == 0 {
            return;
        }
        let mut k: Vec<i32> = self.bounds.iter().map(|b| b.0).collect();
        loop {
            visit(&k);
            let mut i = 0;
            loop {
                if k[i] < self.bounds[i].1 {
                    k[i] += 1;
                    break;
                }
                k[i] = self.bounds[i].0;
                i += 1;
                if i == n {
                    return;
                }
            }
        }
    }

    /// Names a term of frequency `frequency` (and, if known, phase `phase_rad`).
    ///
    /// Candidates are the combinations within `tolerance` of the frequency. When a phase is
    /// given, those whose phase agrees modulo a half-turn within [`PHASE_TOLERANCE_RAD`] are
    /// preferred. Among the rest the lowest order Σ|k_i| wins, then the best phase, then the
    /// smallest frequency residual.
    pub fn identify(&self, frequency: f64, phase_rad: Option<f64>, tolerance: f64) -> Option<Identification> {
        let mut found: Vec<(Vec<i32>, f64, f64)> = vec![];
        self.for_each_combination(|k| {
            let f: f64 = k
                .iter()
                .zip(&self.fundamentals)
                .map(|(&ki, m)| ki as f64 * m.frequency)
                .sum();
            if (frequency - f).abs() <= tolerance {
                let ph: f64 = k
                    .iter()
                    .zip(&self.fundamentals)
                    .map(|(&ki, m)| ki as f64 * m.phase_rad)
                    .sum();
                found.push((k.to_vec(), f, wrap_pi(ph)));
            }
        });
        if found.is_empty() {
            return None;
        }
        let candidates = found.len();
        let mismatch = |ph: f64| phase_rad.map(|p| half_turn_mismatch(p, ph)).unwrap_or(0.0);
        if phase_rad.is_some() && found.iter().any(|c| mismatch(c.2) <= PHASE_TOLERANCE_RAD) {
            found.retain(|c| mismatch(c.2) <= PHASE_TOLERANCE_RAD);
        }
        let order = |k: &[i32]| k.iter().map(|x| x.abs()).sum::<i32>();
        found.sort_by(|a, b| {
            order(&a.0)
                .cmp(&order(&b.0))
                .then(mismatch(a.2).total_cmp(&mismatch(b.2)))
                .then((frequency - a.1).abs().total_cmp(&(frequency - b.1).abs()))
                .then(a.0.cmp(&b.0))
        });
        let (k, f, ph) = found.swap_remove(0);
        Some(Identification {
            coefficients: k,
            predicted_frequency: f,
            residual: frequency - f,
            predicted_phase_rad: ph,
            candidates,
        })
    }
}

/// |θ − θ_ref| modulo a half-turn, in [0, π/2].
pub fn half_turn_mismatch(theta: f64, reference: f64) -> f64 {
    let d = wrap_pi(theta - reference).abs();
    d.min(PI - d)
}

/// The kind of series a paper table prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SeriesConvention {
    /// Σ A cos(ωt + θ): real signals.
    Cosine,
    /// Σ A sin(ωt + θ): real signals.
    Sine,
    /// Σ A e^{i(ωt + θ)}: complex signals.
    Exponential,
}

/// A term written as the paper's tables write it: a signed amplitude and a phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignedTerm {
    /// ± modulus; negative when the phase is half a turn from the reference.
    pub amplitude: f64,
    /// Phase in the convention, rad, within a quarter-turn of the reference.
    pub phase_rad: f64,
}

/// Folds a term (modulus, phase of the cosine or exponential form, rad) into the signed
/// convention of a table, relative to a reference phase (that of its combination).
pub fn fold_to_convention(
    modulus: f64,
    phase_rad: f64,
    convention: SeriesConvention,
    reference_phase_rad: f64,
) -> SignedTerm {
    // |A| cos(x + θ) = |A| sin(x + θ + π/2).
    let theta = match convention {
        SeriesConvention::Sine => phase_rad + FRAC_PI_2,
        SeriesConvention::Cosine | SeriesConvention::Exponential => phase_rad,
    };
    if wrap_pi(theta - reference_phase_rad).abs() <= FRAC_PI_2 {
        SignedTerm {
            amplitude: modulus,
            phase_rad: wrap_pi(theta),
        }
    } else {
        SignedTerm {
            amplitude: -modulus,
            phase_rad: wrap_pi(theta + PI),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> CombinationSpace {
        CombinationSpace::new(
            vec![
                Fundamental {
                    name: "lambda".into(),
                    frequency: 3304.0,
                    phase_rad: -2.0,
                },
                Fundamental {
                    name: "phi".into(),
                    frequency: 0.78,
                    phase_rad: 3.1,
                },
                Fundamental {
                    name: "varpi_J".into(),
                    frequency: 13.0909,
                    phase_rad: 2.25,
                },
                Fundamental {
                    name: "varpi_E".into(),
                    frequency: 13.0929,
                    phase_rad: -2.12,
                },
            ],
            vec![(-1, 1), (-25, 25), (-1, 1), (-1, 1)],
        )
    }

    #[test]
    fn identifies_an_exact_combination() {
        let s = space();
        let id = s.identify(3304.0 - 3.0 * 0.78 - 13.0909, None, 1e-4).unwrap();
        assert_eq!(id.coefficients, vec![1, -3, -1, 0]);
        assert!(id.residual.abs() < 1e-9);
    }

    #[test]
    fn phases_separate_modes_of_almost_equal_frequency() {
        let s = space();
        // λ − ϖ_E: the frequency alone cannot tell it from λ − ϖ_J within this tolerance.
        let phase = wrap_pi(-2.0 - (-2.12));
        let id = s.identify(3304.0 - 13.0929, Some(phase), 0.01).unwrap();
        assert_eq!(id.coefficients, vec![1, 0, 0, -1]);
        assert!(id.candidates >= 2);
        // Half a turn away (a negative amplitude) is the same identification.
        let id2 = s
            .identify(3304.0 - 13.0929, Some(wrap_pi(phase + PI)), 0.01)
            .unwrap();
        assert_eq!(id2.coefficients, vec![1, 0, 0, -1]);
    }

    #[test]
    fn folding_gives_negative_amplitude_for_a_half_turn() {
        let t = fold_to_convention(2.0, 0.1 + PI, SeriesConvention::Cosine, 0.1);
        assert!((t.amplitude + 2.0).abs() < 1e-15 && (t.phase_rad - 0.1).abs() < 1e-12);
        // cos(x + θ) with θ = −π/2 is sin(x): a sine series with reference phase 0 reads +A.
        let s = fold_to_convention(3.0, -FRAC_PI_2, SeriesConvention::Sine, 0.0);
        assert!((s.amplitude - 3.0).abs() < 1e-15 && s.phase_rad.abs() < 1e-12);
    }
}
