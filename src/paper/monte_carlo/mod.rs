//! Beyond the paper: the Monte Carlo study of the uncertainties through the full model, the
//! rigorous way that section 4.1 ("Uncertainties") names and declines as too costly. Instead of
//! carrying the `tab:observ` error bars through the closed formulas (`equ:libfor`, `equ:libtid`,
//! `equ:cma` into `tab:uncert`: the closed-form propagation of
//! [`crate::paper::discussion::propagated_uncertainties`]), each sample of the observed
//! parameters is a run of the full rotation model (`equ:Htotal`, ABM10) along the spline of the
//! real ephemeris of section 2, analysed like section 3.
//!
//! - [`sampling`]: the seeds and draws. (B − A)/C is drawn within its `tab:observ` bar. The
//!   default is a split normal whose two halves have the printed half-widths as standard
//!   deviations (the bars of Tiscareno et al. 2009 are 1σ), truncated at 3σ, the bound
//!   [`crate::params`] accepts ([`crate::params::OBSERVATION_AGREEMENT_SIGMAS`]); the
//!   alternative is uniform within the bar. The split normal reads the bars as what they are
//!   (1σ, with tails): a uniform draw would claim the value cannot lie outside 1σ. For a
//!   monotone response the images of the bar's ends (the interval of `tab:uncert`, through the
//!   linear formula) are quantiles of the output: with σ− ≠ σ+ the lower end holds
//!   σ−/(σ− + σ+) × 31.5 % of the mass below it (18.5 % for Epimetheus' −0.027/+0.019), the
//!   upper end 13.1 % above it; the 16/84 % quantiles of the study are therefore a little wider
//!   than the images of the bar ends.
//!
//!   Moments: C/MR² of `tab:param` is kept for both bodies. Janus: (C − A)/C follows the
//!   semi-axes a, b, c (each drawn like (B − A)/C, independently, redrawn until a ≥ b ≥ c)
//!   through `equ:cma`, shifted to the model's (C − A)/C: k = k_model + (k_cma(a, b, c) −
//!   k_cma(a₀, b₀, c₀)), the reading that reproduces the paper's bars of `tab:uncert` (its note);
//!   then A = C (1 − k), B = A + C (B − A)/C. Epimetheus: the paper declines `equ:cma` (the body
//!   is not an ellipsoid), so (C − A)/C is not drawn; as in `fig:errepime`, B and C of
//!   `tab:param` are kept and A = B − C (B − A)/C, so (C − A)/C = (C − B)/C + (B − A)/C follows
//!   the sample. J2 = (C − (A + B)/2)/MR² and C22 = (B − A)/(4 MR²) are derived from the moments,
//!   and the varied parameter set must pass [`crate::params::Parameters::validate`], like
//!   `data/parameters.toml`.
//!
//!   Determinism: sample k of body b draws from a ChaCha20 stream seeded by SHA-256 of (master
//!   seed, body, k) ([`sampling::sample_seed`]): its result does not depend on how a sweep is
//!   split.
//! - [`sample`]: one sample ([`sample::run_sample`]). The damped-initial-condition procedure of
//!   section 3 (damped pass, undamped reverse pass; [`crate::paper::full_model_run`], shared
//!   with `fig:errepime`), then an undamped final run over [`sample::StudyPlan::final_span_years`]
//!   (1997.5–2006.5: three swaps, the two plateaus of `tab:forlongi` inside), then: |γ| = the
//!   mean over the two plateaus of the amplitude of the main short-period line (n − ϖ̇) of γ,
//!   exactly as `tab:forlongi`; |ψ| = the same for the tidal libration ψ; the mean obliquity =
//!   the time mean of ε over the final run; T_u = the period of the strongest line of ψ in an
//!   excited run that the damped final run does not show and that is not a combination of the
//!   orbital frequencies (section 3's contrast). A longer final run (`report sweep
//!   --final-end-year 2015.5`) checks that the statistics do not depend on the run's length.
//!
//!   Failures are records with their typed error ([`sample::SampleError`]), never dropped: a
//!   parameter set that fails validation, a run that diverges (|P − 1| > 0.5: the spin left
//!   synchronism), a non-finite state, γ beyond 90° (no longer a libration), a damping that did
//!   not remove the free libration, no free line found.
//! - [`statistics`]: median, 16/84 % and 2.5/97.5 % quantiles of the successful samples (linear
//!   interpolation between order statistics), each with the distribution-free 95 % confidence
//!   interval of the order statistics (binomial ranks, [`crate::numerics::order_statistics`]).
//! - [`artifacts`]: `text:uncertainty_mc` and `fig:uncertainty_mc` of the report.
//!
//! The sweep at scale (shards, merge) is [`crate::report::sweep`]; the pipeline's stage is
//! [`crate::pipeline::uncertainty_mc`].

pub mod artifacts;
pub mod sample;
pub mod sampling;
pub mod statistics;

pub use artifacts::{uncertainty_mc_artifacts, ShownBeside, ShownInterval};
pub use sample::{
    run_sample, RecordedCause, SampleError, SampleOutcome, SampleOutputs, SampleRecord, StudyContext,
    StudyError, StudyPlan, MAX_LIBRATION_DEG,
};
pub use sampling::{
    draw, draw_inputs, sample_rng, sample_seed, set_moment_ratios, SampleInputs, Sampling, UnknownSampling,
};
pub use statistics::{quantity_statistics, StudyQuantity, StudyStatistics};
