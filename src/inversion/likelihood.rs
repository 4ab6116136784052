//! Priors, likelihood and posterior of (B − A)/C on a 1-D grid (see [`super`] for the method).
//!
//! - **Priors** ([`Prior`]): the shape-model bars of `tab:observ` as the uncertainty study draws
//!   them (split normal, the printed half-widths as 1σ each side, truncated at 3σ: the density
//!   of [`crate::paper::monte_carlo::draw`]), or uniform on [`BROAD_PRIOR_RANGE`], below
//!   the 1:1 secondary resonance (B − A)/C = 1/3 of `equ:omegu` (ω_u = n).
//! - **Likelihood**: the observed signed γ is Gaussian about the model's −|γ| with the observed
//!   1σ; averaged over the nuisance draws; zero where a run failed (module [`super`]).
//! - **Posterior** ([`posterior`]): prior × likelihood on [`FINE_POINTS`] equally spaced points
//!   of the prior's support, normalised by the trapezoid rule; quantiles from the cumulative
//!   integral, linearly interpolated.
//! - **Importance reweighting** ([`reweighted_sweep`]): the samples of the prior sweep weighted
//!   by the likelihood, with their effective sample size (Σw)²/Σw² (Kish).

use crate::params::Uncertain;
use serde::{Deserialize, Serialize};

/// The broad prior: uniform in (B − A)/C from 0.01 (an equatorial section rounder than a/b =
/// 1.01; the shapes of both bodies have a/b ≥ 1.09, `tab:observ`) to the 1:1 secondary
/// resonance 1/3 (`equ:omegu`: ω_u = n), above which the forced libration changes sign.
pub const BROAD_PRIOR_RANGE: (f64, f64) = (0.01, 1.0 / 3.0);

/// Points of the sub-grid on which prior × likelihood is integrated.
pub const FINE_POINTS: usize = 8001;

/// Truncation of the shape-model prior, in σ (as the study draws it).
pub const SHAPE_PRIOR_SIGMAS: f64 = crate::params::OBSERVATION_AGREEMENT_SIGMAS;

/// Which prior on (B − A)/C.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Prior {
    /// The `tab:observ` bars, drawn as the sweep draws them.
    ShapeModel,
    /// Uniform on [`BROAD_PRIOR_RANGE`].
    BroadUniform,
}

impl Prior {
    pub const BOTH: [Prior; 2] = [Prior::ShapeModel, Prior::BroadUniform];

    /// The name used in keys and files.
    pub fn slug(self) -> &'static str {
        match self {
            Prior::ShapeModel => "shape_prior",
            Prior::BroadUniform => "uniform_prior",
        }
    }

    /// The support [lo, hi] of the prior, given the shape model's (B − A)/C.
    pub fn support(self, shape: &Uncertain) -> (f64, f64) {
        match self {
            Prior::ShapeModel => (
                shape.value - SHAPE_PRIOR_SIGMAS * shape.minus,
                shape.value + SHAPE_PRIOR_SIGMAS * shape.plus,
            ),
            Prior::BroadUniform => BROAD_PRIOR_RANGE,
        }
    }

    /// The prior density at `x` (normalised on its support).
    pub fn density(self, shape: &Uncertain, x: f64) -> f64 {
        let (lo, hi) = self.support(shape);
        if !(x >= lo && x <= hi) {
            return 0.0;
        }
        match self {
            Prior::BroadUniform => 1.0 / (hi - lo),
            Prior::ShapeModel => {
                // Equal peak density on both sides; each half holds σ_side/(σ− + σ+) of the mass.
                let sigma = if x < shape.value { shape.minus } else { shape.plus };
                let z = (x - shape.value) / sigma;
                let half_mass = erf(SHAPE_PRIOR_SIGMAS / std::f64::consts::SQRT_2)
                    * (shape.minus + shape.plus)
                    * 0.5
                    * (2.0 * std::f64::consts::PI).sqrt();
                (-0.5 * z * z).exp() / half_mass
            }
        }
    }
}

/// erf by Abramowitz & Stegun 7.1.26 refined: here only the truncation mass of the shape prior
/// (a constant factor of the prior, which the normalised posterior does not see), and the
/// normal CDF of the tests. Accurate to 1.5e-7.
pub fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let y = 1.0 - poly * (-x * x).exp();
    if x >= 0.0 {
        y
    } else {
        -y
    }
}

/// Gaussian density of the observed γ (deg) given the model's signed γ (deg).
pub fn gaussian_likelihood(observed_deg: f64, sigma_deg: f64, model_signed_deg: f64) -> f64 {
    let z = (observed_deg - model_signed_deg) / sigma_deg;
    (-0.5 * z * z).exp() / (sigma_deg * (2.0 * std::f64::consts::PI).sqrt())
}

/// The model's signed γ from its |γ|: anti-phase (−) below the 1:1 resonance (B − A)/C = 1/3,
/// in phase (+) above, as `equ:libfor` changes sign there (module [`super`]).
pub fn signed_gamma_deg(b_minus_a_over_c: f64, abs_gamma_deg: f64) -> f64 {
    if b_minus_a_over_c < 1.0 / 3.0 {
        -abs_gamma_deg
    } else {
        abs_gamma_deg
    }
}

/// The full-model |γ| at the grid nodes, one row per nuisance draw (`None`: a failed run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GammaCurves {
    /// Nodes of (B − A)/C, increasing.
    pub nodes: Vec<f64>,
    /// `abs_gamma_deg[m][j]`: draw m at node j.
    pub abs_gamma_deg: Vec<Vec<Option<f64>>>,
}

impl GammaCurves {
    /// |γ| of draw `m` at `x`: 1/|γ| linear in 1/x between the two nodes around x (exact for
    /// `equ:libfor`, where 1/γ = (1/(3x) − 1)/(2e)); `None` outside the nodes or next to a failed
    /// node.
    pub fn abs_gamma_at(&self, m: usize, x: f64) -> Option<f64> {
        let n = &self.nodes;
        if n.len() < 2 || !(x >= n[0] && x <= n[n.len() - 1]) {
            return None;
        }
        let j = n.partition_point(|&v| v <= x).clamp(1, n.len() - 1) - 1;
        let row = &self.abs_gamma_deg[m];
        let (g0, g1) = (row[j]?, row[j + 1]?);
        if g0 <= 0.0 || g1 <= 0.0 {
            return None;
        }
        let f = (1.0 / x - 1.0 / n[j]) / (1.0 / n[j + 1] - 1.0 / n[j]);
        Some(1.0 / (1.0 / g0 + f * (1.0 / g1 - 1.0 / g0)))
    }

    /// The likelihood of `observed` at `x`, averaged over the draws (a failed draw counts 0).
    pub fn likelihood(&self, observed_deg: f64, sigma_deg: f64, x: f64) -> f64 {
        let m = self.abs_gamma_deg.len();
        let sum: f64 = (0..m)
            .filter_map(|k| self.abs_gamma_at(k, x))
            .map(|g| gaussian_likelihood(observed_deg, sigma_deg, signed_gamma_deg(x, g)))
            .sum();
        sum / m.max(1) as f64
    }

    /// Effective number of forward runs the posterior rests on: Kish's (Σw)²/Σw² of the
    /// posterior mass each run (node j, draw m) carries (the sub-grid points nearest to node j,
    /// draw m's share of the likelihood there).
    pub fn effective_runs(&self, post: &Posterior, observed_deg: f64, sigma_deg: f64) -> f64 {
        let (nodes, m) = (&self.nodes, self.abs_gamma_deg.len());
        let mut mass = vec![0.0; nodes.len() * m];
        let dx = post.x[1] - post.x[0];
        for (i, &x) in post.x.iter().enumerate() {
            if post.prior[i] == 0.0 {
                continue;
            }
            let j = nearest(nodes, x);
            for k in 0..m {
                if let Some(g) = self.abs_gamma_at(k, x) {
                    mass[j * m + k] += post.prior[i]
                        * gaussian_likelihood(observed_deg, sigma_deg, signed_gamma_deg(x, g))
                        * dx;
                }
            }
        }
        kish(&mass)
    }
}

fn nearest(nodes: &[f64], x: f64) -> usize {
    let j = nodes.partition_point(|&v| v < x);
    match j {
        0 => 0,
        j if j >= nodes.len() => nodes.len() - 1,
        j if (x - nodes[j - 1]) <= (nodes[j] - x) => j - 1,
        j => j,
    }
}

/// (Σw)²/Σw².
pub fn kish(weights: &[f64]) -> f64 {
    let (s, s2) = weights.iter().fold((0.0, 0.0), |(a, b), w| (a + w, b + w * w));
    if s2 > 0.0 {
        s * s / s2
    } else {
        0.0
    }
}

/// A posterior on the sub-grid, with its prior and likelihood there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Posterior {
    pub x: Vec<f64>,
    pub prior: Vec<f64>,
    pub likelihood: Vec<f64>,
    /// Normalised: its trapezoid integral is 1.
    pub density: Vec<f64>,
    /// ∫ prior × likelihood (the evidence, in 1/deg).
    pub evidence: f64,
}

/// Why no posterior: the data have no weight where the prior has mass.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the likelihood vanishes on the whole support [{lo:.4}, {hi:.4}] of the prior")]
pub struct NoPosterior {
    pub lo: f64,
    pub hi: f64,
}

/// prior × likelihood on [`FINE_POINTS`] points of the prior's support, normalised.
pub fn posterior(
    prior: Prior,
    shape: &Uncertain,
    likelihood: impl Fn(f64) -> f64,
) -> Result<Posterior, NoPosterior> {
    let (lo, hi) = prior.support(shape);
    let x: Vec<f64> = (0..FINE_POINTS)
        .map(|i| lo + (hi - lo) * i as f64 / (FINE_POINTS - 1) as f64)
        .collect();
    let p: Vec<f64> = x.iter().map(|&v| prior.density(shape, v)).collect();
    let l: Vec<f64> = x.iter().map(|&v| likelihood(v)).collect();
    let joint: Vec<f64> = p.iter().zip(&l).map(|(a, b)| a * b).collect();
    let evidence = trapezoid(&x, &joint);
    if !(evidence > 0.0 && evidence.is_finite()) {
        return Err(NoPosterior { lo, hi });
    }
    Ok(Posterior {
        density: joint.iter().map(|v| v / evidence).collect(),
        x,
        prior: p,
        likelihood: l,
        evidence,
    })
}

/// Trapezoid rule.
pub fn trapezoid(x: &[f64], y: &[f64]) -> f64 {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(xs, ys)| 0.5 * (xs[1] - xs[0]) * (ys[0] + ys[1]))
        .sum()
}

impl Posterior {
    /// The cumulative integral at each point (0 at the first, 1 at the last).
    pub fn cumulative(&self) -> Vec<f64> {
        let mut c = Vec::with_capacity(self.x.len());
        let mut total = 0.0;
        c.push(0.0);
        for i in 1..self.x.len() {
            total += 0.5 * (self.x[i] - self.x[i - 1]) * (self.density[i] + self.density[i - 1]);
            c.push(total);
        }
        c
    }

    /// Quantile p, linear in the cumulative integral.
    pub fn quantile(&self, p: f64) -> f64 {
        let c = self.cumulative();
        let i = c.partition_point(|&v| v < p).clamp(1, c.len() - 1);
        let (c0, c1) = (c[i - 1], c[i]);
        let f = if c1 > c0 { (p - c0) / (c1 - c0) } else { 0.0 };
        self.x[i - 1] + f * (self.x[i] - self.x[i - 1])
    }

    /// Median, 68 % and 95 % central intervals.
    pub fn summary(&self) -> Summary {
        Summary {
            median: self.quantile(0.5),
            q16: self.quantile(0.16),
            q84: self.quantile(0.84),
            q2_5: self.quantile(0.025),
            q97_5: self.quantile(0.975),
        }
    }
}

/// Median and central intervals of a distribution of (B − A)/C.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub median: f64,
    pub q16: f64,
    pub q84: f64,
    pub q2_5: f64,
    pub q97_5: f64,
}

impl Summary {
    /// (median − value) in units of the posterior's half-width on the side of `value` (the
    /// 68 % interval's end toward it): how many σ of the inference separate it from `value`.
    pub fn sigmas_from(&self, value: f64) -> f64 {
        if value < self.median {
            (self.median - value) / (self.median - self.q16)
        } else {
            (value - self.median) / (self.q84 - self.median)
        }
    }
}

/// The separation of the median from the shape model's value in units of the quadrature sum of
/// the posterior's half-width and the shape model's own bar, each on the side facing the other:
/// how many σ apart the two determinations are when both errors count.
pub fn sigmas_between(sm: &Summary, shape: &Uncertain) -> f64 {
    let (post, bar) = if shape.value < sm.median {
        (sm.median - sm.q16, shape.plus)
    } else {
        (sm.q84 - sm.median, shape.minus)
    };
    (sm.median - shape.value).abs() / (post * post + bar * bar).sqrt()
}

/// The prior sweep reweighted by the likelihood: the weighted quantiles and Kish's effective
/// sample size. `samples` are ((B − A)/C, |γ| or `None` for a failed sample).
pub fn reweighted_sweep(
    samples: &[(f64, Option<f64>)],
    observed_deg: f64,
    sigma_deg: f64,
) -> (Option<Summary>, f64) {
    let mut w: Vec<(f64, f64)> = samples
        .iter()
        .map(|&(x, g)| {
            let w = g.map_or(0.0, |g| {
                gaussian_likelihood(observed_deg, sigma_deg, signed_gamma_deg(x, g))
            });
            (x, w)
        })
        .collect();
    let ess = kish(&w.iter().map(|p| p.1).collect::<Vec<_>>());
    w.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = w.iter().map(|p| p.1).sum();
    if total.is_nan() || total <= 0.0 {
        return (None, ess);
    }
    // Weighted quantile: the x where the cumulative weight (mid-point rule) reaches p.
    let mut cum = Vec::with_capacity(w.len());
    let mut run = 0.0;
    for p in &w {
        cum.push((run + 0.5 * p.1) / total);
        run += p.1;
    }
    let xs: Vec<f64> = w.iter().map(|p| p.0).collect();
    let q = |p: f64| {
        let i = cum.partition_point(|&c| c < p);
        if i == 0 {
            xs[0]
        } else if i >= xs.len() {
            xs[xs.len() - 1]
        } else {
            let f = (p - cum[i - 1]) / (cum[i] - cum[i - 1]);
            xs[i - 1] + f * (xs[i] - xs[i - 1])
        }
    };
    (
        Some(Summary {
            median: q(0.5),
            q16: q(0.16),
            q84: q(0.84),
            q2_5: q(0.025),
            q97_5: q(0.975),
        }),
        ess,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn epimetheus_shape() -> Uncertain {
        Uncertain {
            value: 0.296,
            plus: 0.019,
            minus: 0.027,
        }
    }

    #[test]
    fn both_priors_are_normalised_on_their_support() {
        let shape = epimetheus_shape();
        for prior in Prior::BOTH {
            let (lo, hi) = prior.support(&shape);
            let x: Vec<f64> = (0..20001).map(|i| lo + (hi - lo) * i as f64 / 20000.0).collect();
            let y: Vec<f64> = x.iter().map(|&v| prior.density(&shape, v)).collect();
            assert!(
                (trapezoid(&x, &y) - 1.0).abs() < 1e-6,
                "{prior:?}: {}",
                trapezoid(&x, &y)
            );
        }
    }

    #[test]
    fn the_shape_prior_puts_sigma_minus_over_the_sum_below_its_centre() {
        let shape = epimetheus_shape();
        let x: Vec<f64> = (0..20001)
            .map(|i| 0.215 + (0.296 - 0.215) * i as f64 / 20000.0)
            .collect();
        let y: Vec<f64> = x.iter().map(|&v| Prior::ShapeModel.density(&shape, v)).collect();
        assert!((trapezoid(&x, &y) - 0.027 / 0.046).abs() < 1e-5);
    }

    #[test]
    fn the_posterior_is_normalised_and_a_gaussian_likelihood_gives_its_quantiles() {
        // Linear |γ| = a x on the nodes: a Gaussian likelihood in x of centre μ and width s.
        let (a, mu, s) = (20.0, 0.2, 0.004);
        let nodes: Vec<f64> = (0..=40)
            .map(|j| 0.01 + j as f64 * (1.0 / 3.0 - 0.01) / 40.0)
            .collect();
        let curves = GammaCurves {
            abs_gamma_deg: vec![nodes.iter().map(|x| Some(a * x)).collect()],
            nodes,
        };
        let post = posterior(Prior::BroadUniform, &epimetheus_shape(), |x| {
            curves.likelihood(-a * mu, a * s, x)
        })
        .unwrap();
        assert!((trapezoid(&post.x, &post.density) - 1.0).abs() < 1e-12);
        let sm = post.summary();
        assert!((sm.median - mu).abs() < 1e-6, "{sm:?}");
        assert!((sm.q84 - sm.q16 - 2.0 * 0.994_457_9 * s).abs() < 2e-5, "{sm:?}");
        assert!((sm.q97_5 - sm.q2_5 - 2.0 * 1.959_964 * s).abs() < 2e-5, "{sm:?}");
    }

    #[test]
    fn a_failed_node_weighs_nothing_between_its_neighbours() {
        let curves = GammaCurves {
            nodes: vec![0.1, 0.2, 0.3],
            abs_gamma_deg: vec![vec![Some(1.0), None, Some(3.0)]],
        };
        assert_eq!(curves.abs_gamma_at(0, 0.15), None);
        assert_eq!(curves.likelihood(-1.5, 0.1, 0.25), 0.0);
    }

    #[test]
    fn reweighting_counts_the_effective_samples() {
        let equal: Vec<(f64, Option<f64>)> = (0..10).map(|k| (0.1 + k as f64 * 0.01, Some(5.0))).collect();
        let (s, ess) = reweighted_sweep(&equal, -5.0, 1.0);
        assert!((ess - 10.0).abs() < 1e-12);
        assert!((s.unwrap().median - 0.145).abs() < 1e-12);
        let mut one_failed = equal.clone();
        one_failed[3].1 = None;
        assert!((reweighted_sweep(&one_failed, -5.0, 1.0).1 - 9.0).abs() < 1e-12);
    }
}
