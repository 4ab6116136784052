//! Beyond the paper: the inversion its conclusion hopes for, from the observed physical
//! librations (`data/observations.toml`: Tiscareno, Thomas & Burns 2009; Lainey et al. 2023)
//! back to (B − A)/C, through the full model of section 3 (`equ:Htotal`, ABM10, on the spline
//! of the ephemeris) and, beside it, through the closed formula `equ:libfor`.
//!
//! - [`observations`]: the observation file, validated;
//! - [`forward`]: the forward models (full-model |γ| at a given (B − A)/C and nuisance input,
//!   with the ABM step chosen by a convergence measurement; `equ:libfor` and its inverse);
//! - [`likelihood`]: priors, likelihood and the posterior on a 1-D grid in (B − A)/C, the
//!   importance reweighting of the prior sweep, the statistics;
//! - the shard files of the grid (`crate::report::invert_sweep`): the grid of forward runs, seeded and sharded like the uncertainty sweep.
//!
//! **Method, and why.** The unknown is one number per body, (B − A)/C; the only other input
//! the study draws is (C − A)/C of Janus (from the semi-axes through `equ:cma`), whose effect on
//! γ is small. A 1-D problem is best done on a grid: the forward runs are made once per body at
//! fixed nodes of (B − A)/C (each node with the same M nuisance draws: common random numbers),
//! |γ| is interpolated linearly between nodes for each draw, and the likelihood, averaged over
//! the draws (the nuisance marginalised by Monte Carlo), is integrated against each prior on a
//! fine sub-grid. The grid's cost does not grow with the narrowness of the data, unlike an
//! importance reweighting of the prior sweep: with σ = 0.6° on Epimetheus and a sweep that
//! spreads |γ| over 4–12°, only a few of the 128 sweep samples carry weight (their effective
//! sample size is reported beside each posterior as a cross-check by an independent route:
//! other runs, the default step, the study's own draws). MCMC would spend thousands of runs on
//! what 100 nodes resolve. The nodes, the draws and so every number are fixed by (seed, body):
//! the observation set and the prior only enter after the runs, so one grid serves both sets
//! and both priors.
//!
//! **Divergences.** A forward run that fails (left synchronism, |P − 1| > 1/2, moments refused
//! by the validation, |γ| > 90°) is a recorded outcome. The observed body librates about
//! synchronism, so the probability of the observed γ under a failed run is zero: the
//! likelihood is 0 there, and on the sub-grid between a failed node and its neighbours (no
//! |γ| is interpolated across a failure). The posterior is therefore conditional on a
//! librating body, which is what an observed libration says.
//!
//! **Sign.** The observed γ are negative (anti-phase, see the file). Below the 1:1 secondary
//! resonance both `equ:libfor` and the runs of section 3 (their measured forced phase,
//! `tab:compamplibra`) give an anti-phase libration, so the model's signed γ is −|γ|; the
//! priors stop at (B − A)/C = 1/3, except the shape-model bars of Epimetheus, whose upper 3σ
//! end passes 1/3: the runs there diverge or leave the anti-phase regime and weigh nothing.

pub mod forward;
pub mod grid;
pub mod likelihood;
pub mod observations;
