//! Compensated summation: Kahan's running update (the state of the ephemeris integrator over
//! millions of steps) and Neumaier's sum (the trapezoidal rule of `equ:laplacoeff`), which
//! carry the rounding error of each addition in a second word.

/// Compensated addition `sum += increment` (Kahan); `compensation` carries the lost low part
/// and must start at 0.
pub fn kahan_add(sum: &mut f64, compensation: &mut f64, increment: f64) {
    let y = increment - *compensation;
    let t = *sum + y;
    *compensation = (t - *sum) - y;
    *sum = t;
}

/// A running sum with Neumaier's compensation (also exact when a term is larger than the
/// sum so far).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NeumaierSum {
    sum: f64,
    compensation: f64,
}

impl NeumaierSum {
    /// Adds `term`.
    pub fn add(&mut self, term: f64) {
        let t = self.sum + term;
        self.compensation += if self.sum.abs() >= term.abs() {
            (self.sum - t) + term
        } else {
            (term - t) + self.sum
        };
        self.sum = t;
    }

    /// The compensated total.
    pub fn total(&self) -> f64 {
        self.sum + self.compensation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neumaier_keeps_what_plain_summation_loses() {
        let terms = [1.0, 1e100, 1.0, -1e100];
        let mut s = NeumaierSum::default();
        terms.iter().for_each(|&t| s.add(t));
        assert_eq!(s.total(), 2.0);
        assert_eq!(terms.iter().sum::<f64>(), 0.0);
    }

    #[test]
    fn kahan_adds_many_small_increments_exactly_enough() {
        let (mut sum, mut c) = (1.0, 0.0);
        for _ in 0..1_000_000 {
            kahan_add(&mut sum, &mut c, 1e-16);
        }
        assert!((sum - (1.0 + 1e-10)).abs() < 1e-15, "{sum}");
    }
}
