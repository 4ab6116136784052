//! The statistics of a Monte Carlo sweep (module [`super`]): for each quantity a sample
//! measures, the median, 16/84 % and 2.5/97.5 % quantiles of the successful samples (linear
//! interpolation between order statistics), each with the distribution-free 95 % confidence
//! interval of the true quantile (binomial ranks, [`crate::numerics::order_statistics`]); the
//! failed samples listed with their errors; the (B − A)/C interval over which |γ| lies in a band.

use super::sample::{SampleError, SampleOutputs, SampleRecord};
use crate::numerics::order_statistics::{order_statistic_ranks, quantile_of_sorted};
use crate::params::Body;
use crate::units::Unit;
use serde::{Deserialize, Serialize};

/// A quantity each successful sample measures, with its unit. Its key name (`abs_gamma`,
/// `abs_psi`, `mean_obliquity`, `T_u`) is its name in the report's keys and in the statistics
/// files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StudyQuantity {
    /// |γ| (deg), [`SampleOutputs::abs_gamma_deg`].
    #[serde(rename = "abs_gamma")]
    AbsGamma,
    /// |ψ| (deg), [`SampleOutputs::abs_psi_deg`].
    #[serde(rename = "abs_psi")]
    AbsPsi,
    /// The mean obliquity (arcsec), [`SampleOutputs::mean_obliquity_arcsec`].
    #[serde(rename = "mean_obliquity")]
    MeanObliquity,
    /// T_u (days), [`SampleOutputs::free_period_u_days`].
    #[serde(rename = "T_u")]
    FreePeriodU,
}

impl StudyQuantity {
    /// Every quantity, in the order of the report.
    pub const ALL: [StudyQuantity; 4] = [
        StudyQuantity::AbsGamma,
        StudyQuantity::AbsPsi,
        StudyQuantity::MeanObliquity,
        StudyQuantity::FreePeriodU,
    ];

    /// The name in keys and files.
    pub fn key_name(self) -> &'static str {
        match self {
            StudyQuantity::AbsGamma => "abs_gamma",
            StudyQuantity::AbsPsi => "abs_psi",
            StudyQuantity::MeanObliquity => "mean_obliquity",
            StudyQuantity::FreePeriodU => "T_u",
        }
    }

    /// The unit of its values.
    pub fn unit(self) -> Unit {
        match self {
            StudyQuantity::AbsGamma | StudyQuantity::AbsPsi => Unit::Deg,
            StudyQuantity::MeanObliquity => Unit::Arcsec,
            StudyQuantity::FreePeriodU => Unit::Day,
        }
    }

    /// Its value in the outputs of a sample, in [`StudyQuantity::unit`].
    pub fn of(self, out: &SampleOutputs) -> f64 {
        match self {
            StudyQuantity::AbsGamma => out.abs_gamma_deg,
            StudyQuantity::AbsPsi => out.abs_psi_deg,
            StudyQuantity::MeanObliquity => out.mean_obliquity_arcsec,
            StudyQuantity::FreePeriodU => out.free_period_u_days,
        }
    }
}

impl std::fmt::Display for StudyQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key_name())
    }
}

/// A quantile the statistics report, with its key name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuantileLevel {
    Q2_5,
    Q16,
    Median,
    Q84,
    Q97_5,
}

impl QuantileLevel {
    /// Every level, lowest first: the order of [`QuantityStatistics::quantiles`].
    pub const ALL: [QuantileLevel; 5] = [
        QuantileLevel::Q2_5,
        QuantileLevel::Q16,
        QuantileLevel::Median,
        QuantileLevel::Q84,
        QuantileLevel::Q97_5,
    ];

    /// The name in keys (`q2.5`, `q16`, `median`, `q84`, `q97.5`).
    pub fn key_name(self) -> &'static str {
        match self {
            QuantileLevel::Q2_5 => "q2.5",
            QuantileLevel::Q16 => "q16",
            QuantileLevel::Median => "median",
            QuantileLevel::Q84 => "q84",
            QuantileLevel::Q97_5 => "q97.5",
        }
    }

    /// The probability p of the quantile.
    pub fn probability(self) -> f64 {
        match self {
            QuantileLevel::Q2_5 => 0.025,
            QuantileLevel::Q16 => 0.16,
            QuantileLevel::Median => 0.5,
            QuantileLevel::Q84 => 0.84,
            QuantileLevel::Q97_5 => 0.975,
        }
    }
}

/// Confidence of the order-statistic interval of each quantile.
pub const QUANTILE_CONFIDENCE: f64 = 0.95;

/// A sample quantile with the distribution-free confidence interval of the true quantile, in
/// the unit of its quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuantileEstimate {
    pub probability: f64,
    pub value: f64,
    /// Order statistics X_(r) ≤ ξ_p ≤ X_(s) with probability ≥ [`QUANTILE_CONFIDENCE`];
    /// `None` when N is too small for a bound on that side.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
}

/// The quantiles of [`QuantileLevel::ALL`] of `values` with their confidence intervals.
pub fn quantiles_with_errors(values: &[f64]) -> Vec<QuantileEstimate> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    QuantileLevel::ALL
        .iter()
        .map(|level| {
            let p = level.probability();
            let (r, s) = order_statistic_ranks(sorted.len(), p, QUANTILE_CONFIDENCE);
            QuantileEstimate {
                probability: p,
                value: quantile_of_sorted(&sorted, p),
                lower: r.map(|r| sorted[r - 1]),
                upper: s.map(|s| sorted[s - 1]),
            }
        })
        .collect()
}

/// The statistics of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuantityStatistics {
    pub quantity: StudyQuantity,
    pub unit: Unit,
    /// One estimate per level of [`QuantileLevel::ALL`], in that order.
    pub quantiles: Vec<QuantileEstimate>,
}

impl QuantityStatistics {
    /// The estimate of one level.
    pub fn at(&self, level: QuantileLevel) -> &QuantileEstimate {
        &self.quantiles[level as usize]
    }
}

/// A failed sample, as the statistics list it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedSample {
    pub index: u64,
    pub b_minus_a_over_c: f64,
    pub error: SampleError,
}

/// The statistics of a body's sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyStatistics {
    pub body: Body,
    pub samples: usize,
    pub succeeded: usize,
    pub failures: Vec<FailedSample>,
    /// One entry per quantity of [`StudyQuantity::ALL`], in that order.
    pub quantities: Vec<QuantityStatistics>,
}

impl StudyStatistics {
    /// The statistics of one quantity.
    pub fn of(&self, quantity: StudyQuantity) -> &QuantityStatistics {
        &self.quantities[quantity as usize]
    }
}

/// The statistics of the records of one body (in any order: they are sorted by index first).
pub fn quantity_statistics(body: Body, records: &[SampleRecord]) -> StudyStatistics {
    let mut sorted: Vec<&SampleRecord> = records.iter().filter(|r| r.body == body).collect();
    sorted.sort_by_key(|r| r.index);
    let done: Vec<&SampleOutputs> = sorted.iter().filter_map(|r| r.outputs()).collect();
    let failures = sorted
        .iter()
        .filter_map(|r| {
            r.error().map(|error| FailedSample {
                index: r.index,
                b_minus_a_over_c: r.inputs.b_minus_a_over_c,
                error: error.clone(),
            })
        })
        .collect();
    let quantities = StudyQuantity::ALL
        .iter()
        .map(|&quantity| {
            let values: Vec<f64> = done.iter().map(|o| quantity.of(o)).collect();
            QuantityStatistics {
                quantity,
                unit: quantity.unit(),
                quantiles: quantiles_with_errors(&values),
            }
        })
        .collect();
    StudyStatistics {
        body,
        samples: sorted.len(),
        succeeded: done.len(),
        failures,
        quantities,
    }
}

/// The (B − A)/C interval over which the full model's |γ| lies within [lo, hi] (deg), by linear
/// interpolation of the successful samples sorted by (B − A)/C (|γ| grows with (B − A)/C below
/// the resonance); `None` when no crossing is bracketed by the samples. Returns the two ends,
/// each `None` when the band extends beyond the sampled range on that side.
pub fn consistent_interval(
    records: &[SampleRecord],
    abs_gamma_band_deg: (f64, f64),
) -> (Option<f64>, Option<f64>) {
    let mut points: Vec<(f64, f64)> = records
        .iter()
        .filter_map(|r| r.outputs().map(|o| (r.inputs.b_minus_a_over_c, o.abs_gamma_deg)))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let crossing = |level: f64| -> Option<f64> {
        points.windows(2).find_map(|w| {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            ((y0 - level) * (y1 - level) <= 0.0 && y1 != y0)
                .then(|| x0 + (level - y0) * (x1 - x0) / (y1 - y0))
        })
    };
    (crossing(abs_gamma_band_deg.0), crossing(abs_gamma_band_deg.1))
}

#[cfg(test)]
mod tests {
    use super::super::sample::SampleOutcome;
    use super::super::sampling::{half_normal_within, SampleInputs, Sampling};
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use rand_chacha::ChaCha20Rng;

    #[test]
    fn quantiles_of_a_known_normal_distribution() {
        // 20,000 standard normal draws: the quantiles must be within their stated errors of
        // Φ⁻¹(p), and the intervals must contain the true quantiles.
        let mut rng = ChaCha20Rng::from_seed([7; 32]);
        let values: Vec<f64> = (0..20_000)
            .map(|_| {
                let z = half_normal_within(&mut rng, f64::INFINITY);
                if rng.next_u32() & 1 == 0 {
                    z
                } else {
                    -z
                }
            })
            .collect();
        let truth = [-1.959_964, -0.994_458, 0.0, 0.994_458, 1.959_964];
        for (q, t) in quantiles_with_errors(&values).iter().zip(truth) {
            let (lo, hi) = (q.lower.unwrap(), q.upper.unwrap());
            assert!(
                lo <= t && t <= hi,
                "p = {}: {t} outside [{lo}, {hi}]",
                q.probability
            );
            assert!(
                (q.value - t).abs() < 0.05,
                "p = {}: {} vs {t}",
                q.probability,
                q.value
            );
            assert!(hi - lo < 0.1, "interval too wide at N = 20000");
        }
    }

    /// A record of Epimetheus at (B − A)/C = `x`: |γ| = 100 x (deg) when it succeeds.
    fn record(index: u64, x: f64, fails: bool) -> SampleRecord {
        let g = 100.0 * x;
        SampleRecord {
            body: Body::Epimetheus,
            index,
            master_seed: 0,
            seed: String::new(),
            sampling: Sampling::Uniform,
            inputs: SampleInputs {
                b_minus_a_over_c: x,
                c_minus_a_over_c: 0.3,
                semi_axes_km: None,
                a_over_mr2: 0.2,
                b_over_mr2: 0.25,
                c_over_mr2: 0.3,
                j2: 0.05,
                c22: 0.0125,
            },
            outcome: if fails {
                SampleOutcome::Failed {
                    error: SampleError::NoFreeLine,
                }
            } else {
                SampleOutcome::Done(SampleOutputs {
                    abs_gamma_deg: g,
                    gamma_plateaus_deg: [g, g],
                    abs_psi_deg: g + 1.0,
                    mean_obliquity_arcsec: 2.0,
                    free_period_u_days: 0.7,
                })
            },
        }
    }

    #[test]
    fn statistics_keep_failures_out_of_the_quantiles_and_list_them() {
        // Nine samples at x = 0.21 … 0.29 in shuffled order, the one at 0.25 failed: the median
        // of |γ| is that of the eight others, 25 deg, and the failure is listed by index.
        let records: Vec<SampleRecord> = [4u64, 0, 8, 2, 6, 1, 7, 3, 5]
            .iter()
            .map(|&k| record(k, 0.21 + 0.01 * k as f64, k == 4))
            .collect();
        let stats = quantity_statistics(Body::Epimetheus, &records);
        assert_eq!((stats.samples, stats.succeeded), (9, 8));
        assert_eq!(stats.failures.len(), 1);
        assert_eq!(stats.failures[0].index, 4);
        assert_eq!(stats.failures[0].error, SampleError::NoFreeLine);
        let gamma = stats.of(StudyQuantity::AbsGamma);
        assert_eq!(gamma.quantity, StudyQuantity::AbsGamma);
        assert_eq!(gamma.unit, Unit::Deg);
        assert!((gamma.at(QuantileLevel::Median).value - 25.0).abs() < 1e-12);
        // Eight values bound no 2.5 % quantile from below at 95 %.
        assert_eq!(gamma.at(QuantileLevel::Q2_5).lower, None);
        let psi = stats.of(StudyQuantity::AbsPsi).at(QuantileLevel::Median).value;
        assert!((psi - 26.0).abs() < 1e-12);
        assert!(
            quantity_statistics(Body::Janus, &records).quantities[0].quantiles[0]
                .value
                .is_nan()
        );
    }

    #[test]
    fn the_consistent_interval_interpolates_between_samples() {
        let records: Vec<SampleRecord> = (0..9).map(|k| record(k, 0.21 + 0.01 * k as f64, false)).collect();
        let (lo, hi) = consistent_interval(&records, (22.5, 27.5));
        assert!((lo.unwrap() - 0.225).abs() < 1e-12 && (hi.unwrap() - 0.275).abs() < 1e-12);
        // Beyond the sampled |γ| on the upper side.
        assert_eq!(consistent_interval(&records, (22.5, 40.0)).1, None);
    }

    #[test]
    fn a_quantity_and_a_level_have_one_name_each() {
        let names: Vec<&str> = StudyQuantity::ALL.iter().map(|q| q.key_name()).collect();
        assert_eq!(names, ["abs_gamma", "abs_psi", "mean_obliquity", "T_u"]);
        for q in StudyQuantity::ALL {
            assert_eq!(serde_json::to_string(&q).unwrap(), format!("\"{q}\""));
        }
        let p: Vec<f64> = QuantileLevel::ALL.iter().map(|l| l.probability()).collect();
        assert!(p.windows(2).all(|w| w[0] < w[1]) && p[2] == 0.5);
    }
}
