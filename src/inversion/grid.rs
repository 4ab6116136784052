//! The grid of forward runs of one body (module [`super`]): the nodes of (B − A)/C, the
//! nuisance draws, and one run per (node, draw), each a deterministic function of (seed, body,
//! unit index). The unit u = j M + m is node j with draw m; the draw's (C − A)/C comes from a
//! ChaCha20 stream seeded by SHA-256 of (tag, seed, body, m) ([`nuisance_seed`]), so the same M
//! draws sit at every node (common random numbers: the curves |γ|(x) of one draw are smooth) and
//! no result depends on how the units are split into shards.

use super::forward::{draw_nuisance, full_model_gamma, inversion_step, ForwardOutcome, StepMultiple};
use super::likelihood::{GammaCurves, Prior, BROAD_PRIOR_RANGE};
use crate::paper::monte_carlo::{StudyContext, StudyPlan};
use crate::params::{Body, Parameters};
use crate::rotation::orbit_input::OrbitInput;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// Master seed of the report's inversion.
pub const INVERSION_MASTER_SEED: u64 = 20_230_125;

/// Nodes spread evenly over the broad prior (0.02 apart).
pub const BROAD_NODES: usize = 17;
/// Nodes spread evenly over the shape-model prior's support, per body (Epimetheus: 0.0115
/// apart, about σ of (B − A)/C that σ = 0.6° of γ gives near 0.27; Janus 0.009).
pub fn shape_nodes(body: Body) -> usize {
    match body {
        Body::Janus => 9,
        Body::Epimetheus => 13,
    }
}
/// Nuisance draws per node for Janus ((C − A)/C from the semi-axes); Epimetheus draws nothing.
/// Their spread of |γ| is reported beside the posterior (a small fraction of σ).
pub const JANUS_NUISANCE_DRAWS: u64 = 3;

/// Everything the runs of one body's grid depend on (besides the parameters and the ephemeris).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridDefinition {
    pub version: String,
    pub body: Body,
    pub master_seed: u64,
    pub nuisance_draws: u64,
    /// Nodes of (B − A)/C, increasing.
    pub nodes: Vec<f64>,
    pub step: StepMultiple,
    pub plan: StudyPlan,
}

impl GridDefinition {
    /// The report's grid of `body`: [`BROAD_NODES`] over the broad prior, [`shape_nodes`] over
    /// the shape prior, merged.
    pub fn default_for(params: &Parameters, body: Body, master_seed: u64) -> Self {
        GridDefinition {
            version: "inversion/v1".into(),
            body,
            master_seed,
            nuisance_draws: match body {
                Body::Janus => JANUS_NUISANCE_DRAWS,
                Body::Epimetheus => 1,
            },
            nodes: nodes(params, body, BROAD_NODES, shape_nodes(body)),
            step: inversion_step(body),
            plan: StudyPlan::default(),
        }
    }

    /// The same grid with `broad` nodes over the broad prior and `shape` over the shape prior.
    pub fn with_node_counts(mut self, params: &Parameters, broad: usize, shape: usize) -> Self {
        self.nodes = nodes(params, self.body, broad.max(2), shape.max(2));
        self
    }

    /// Units of the grid (nodes × draws).
    pub fn units(&self) -> u64 {
        self.nodes.len() as u64 * self.nuisance_draws
    }

    /// (node j, draw m) of unit `u`.
    pub fn node_and_draw(&self, unit: u64) -> (usize, u64) {
        ((unit / self.nuisance_draws) as usize, unit % self.nuisance_draws)
    }
}

/// `broad` nodes evenly over the broad prior (its last 1e-3 below the resonance left out, where
/// |γ| of `equ:libfor` diverges), `shape` evenly over the shape prior's support, merged.
fn nodes(params: &Parameters, body: Body, broad: usize, shape: usize) -> Vec<f64> {
    let bar = params.observed(body).b_minus_a_over_c;
    let mut nodes = even(BROAD_PRIOR_RANGE.0, BROAD_PRIOR_RANGE.1 - 1e-3, broad);
    let (lo, hi) = Prior::ShapeModel.support(&bar);
    nodes.extend(even(lo, hi, shape));
    nodes.sort_by(f64::total_cmp);
    nodes.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    nodes
}

fn even(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The 32-byte seed of nuisance draw `m` of `body`.
pub fn nuisance_seed(master_seed: u64, body: Body, m: u64) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(b"janus-epimetheus/inversion/nuisance/v1");
    h.update(master_seed.to_le_bytes());
    h.update(body.name().as_bytes());
    h.update(m.to_le_bytes());
    h.finalize().into()
}

/// (C − A)/C of nuisance draw `m`.
pub fn nuisance_value(params: &Parameters, body: Body, master_seed: u64, m: u64) -> f64 {
    let mut rng = ChaCha20Rng::from_seed(nuisance_seed(master_seed, body, m));
    draw_nuisance(params, body, &mut rng)
}

/// One unit's run, as stored on a line of a shard file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitRecord {
    pub body: Body,
    pub master_seed: u64,
    pub unit: u64,
    pub node: usize,
    pub draw: u64,
    pub b_minus_a_over_c: f64,
    pub c_minus_a_over_c: f64,
    pub outcome: ForwardOutcome,
}

/// Runs unit `u` of `definition` (the study context supplies the orbit and the parameters).
pub fn run_unit<O: OrbitInput + Clone>(
    ctx: &StudyContext<O>,
    definition: &GridDefinition,
    unit: u64,
) -> UnitRecord {
    let (node, draw) = definition.node_and_draw(unit);
    let x = definition.nodes[node];
    let k = nuisance_value(&ctx.params, definition.body, definition.master_seed, draw);
    UnitRecord {
        body: definition.body,
        master_seed: definition.master_seed,
        unit,
        node,
        draw,
        b_minus_a_over_c: x,
        c_minus_a_over_c: k,
        outcome: full_model_gamma(ctx, x, k, definition.step),
    }
}

/// The curves of a complete grid (records of every unit, any order).
pub fn curves_of(definition: &GridDefinition, records: &[UnitRecord]) -> GammaCurves {
    let m = definition.nuisance_draws as usize;
    let mut abs_gamma_deg = vec![vec![None; definition.nodes.len()]; m];
    for r in records {
        abs_gamma_deg[r.draw as usize][r.node] = r.outcome.abs_gamma_deg();
    }
    GammaCurves {
        nodes: definition.nodes.clone(),
        abs_gamma_deg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_grid_covers_both_priors_with_increasing_nodes() {
        let p = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            let g = GridDefinition::default_for(&p, body, 1);
            assert!(g.nodes.windows(2).all(|w| w[1] > w[0]));
            let shape = p.observed(body).b_minus_a_over_c;
            let (lo, hi) = Prior::ShapeModel.support(&shape);
            assert!(g.nodes.contains(&lo) && g.nodes.contains(&hi));
            assert_eq!(g.nodes[0], BROAD_PRIOR_RANGE.0);
            let (j, m) = g.node_and_draw(g.units() - 1);
            assert_eq!((j, m), (g.nodes.len() - 1, g.nuisance_draws - 1));
        }
    }

    #[test]
    fn nuisance_draws_are_reproducible_and_spread_for_janus_only() {
        let p = Parameters::paper_default().unwrap();
        let a = nuisance_value(&p, Body::Janus, 7, 3);
        assert_eq!(a, nuisance_value(&p, Body::Janus, 7, 3));
        assert_ne!(a, nuisance_value(&p, Body::Janus, 7, 4));
        let e = p.satellite(Body::Epimetheus).c_minus_a_over_c();
        assert_eq!(nuisance_value(&p, Body::Epimetheus, 7, 3), e);
    }
}
