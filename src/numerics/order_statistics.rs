//! Order statistics of a sample: the quantile of sorted values by linear interpolation, and
//! the ranks of the order statistics that bound a quantile with a given confidence (from the
//! binomial distribution of the number of values below it). Generic: the full-model
//! uncertainty study and the rotation section's medians use them. Nothing here knows the paper.

/// Quantile p of sorted values, by linear interpolation between order statistics
/// (position (N − 1) p).
pub fn quantile_of_sorted(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Binomial(N, p) cumulative probabilities F(k) = P(B ≤ k), k = 0..N (computed in log space).
fn binomial_cdf(n: usize, p: f64) -> Vec<f64> {
    let mut cdf = Vec::with_capacity(n + 1);
    let (lp, lq) = (p.ln(), (1.0 - p).ln());
    let mut log_pmf = n as f64 * lq;
    let mut total = 0.0;
    for k in 0..=n {
        if k > 0 {
            log_pmf += ((n - k + 1) as f64 / k as f64).ln() + lp - lq;
        }
        total += log_pmf.exp();
        cdf.push(total.min(1.0));
    }
    cdf
}

/// 1-based ranks (r, s) with P(X_(r) ≤ ξ_p ≤ X_(s)) ≥ `confidence` (each tail ≤ (1 − c)/2).
pub fn order_statistic_ranks(n: usize, p: f64, confidence: f64) -> (Option<usize>, Option<usize>) {
    let tail = 0.5 * (1.0 - confidence);
    let cdf = binomial_cdf(n, p);
    // P(X_(r) > ξ_p) = F(r − 1): the largest r ≥ 1 with F(r − 1) ≤ tail.
    let lower = (1..=n).rev().find(|&r| cdf[r - 1] <= tail);
    // P(X_(s) < ξ_p) = 1 − F(s − 1): the smallest s ≤ N with F(s − 1) ≥ 1 − tail.
    let upper = (1..=n).find(|&s| cdf[s - 1] >= 1.0 - tail);
    (lower, upper)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_statistic_ranks_match_the_binomial() {
        // N = 100, median: the classical 95 % ranks are 40 and 61.
        assert_eq!(order_statistic_ranks(100, 0.5, 0.95), (Some(40), Some(61)));
        // N = 20, 2.5 % quantile: no lower bound exists.
        assert_eq!(order_statistic_ranks(20, 0.025, 0.95).0, None);
    }

    #[test]
    fn quantile_interpolates_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile_of_sorted(&v, 0.5), 3.0);
        assert_eq!(quantile_of_sorted(&v, 0.125), 1.5);
        assert_eq!(quantile_of_sorted(&v, 1.0), 5.0);
    }
}
