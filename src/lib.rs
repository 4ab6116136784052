//! # janus_epimetheus
//!
//! A reproduction, from its inputs, of every computation of Noyelles,
//! *Theory of the rotation of Janus and Epimetheus* (LaTeX source in `../shared/paper/`).
//! Equation and table labels of that source (e.g. `equ:Htotal`, `tab:freqlib`) are cited in
//! the doc comments of the code that computes them.
//!
//! ## From a notebook
//!
//! ```text
//! :dep janus_epimetheus = { path = "..", package = "janus-epimetheus" }
//! use janus_epimetheus::notebook::{NotebookChoices, NotebookSession, SectionRun};
//! let choices = NotebookChoices { ephemeris_source: "builtin".into(), use_report_cache: true,
//!     parameters_file: None, published_dir: "../data/published".into() };
//! let (params, ephemeris, published, pipeline) = NotebookSession::open(&choices)?.into_parts();
//! let (artifacts, labels, rows) = SectionRun::of(&pipeline, &published, Section::OrbitalMotion,
//!     &[StageId::OrbitalMotion])?.show_summary().into_parts();   // as the report compares them
//! let summary = pipeline.orbital_summary()?;   // what sections 3 and 4 take from section 2
//! ```
//!
//! ## Layers
//!
//! Imports only point down this chain, or stay inside one layer (`ARCHITECTURE.md` states the
//! invariants; `tests/architecture.rs` checks them):
//!
//! bin → polars_frames → notebook → report → {pipeline, comparison} → {paper, inversion} → rotation → ephemeris_io → ephemeris → {naff, analytic, elements, frames} → {params, units, numerics, cache, error_chain, atomic_file, key}
//!
//! | layer | what it holds |
//! |---|---|
//! | [`params`], [`units`], [`numerics`], [`cache`], [`error_chain`], [`atomic_file`], [`key`] | the paper's inputs (`tab:param`, `tab:lapla`) validated; unit constants and the typed [`units::Unit`] of published and regenerated values; bracketed bisection, straight-line fit, binning for figures, compensated sums, order statistics; the on-disk stage cache (one entry per stage) and the hex encoding; an error's cause chain as text; the one atomic write-then-rename of a file; the typed result keys, labels and columns |
//! | [`naff`], [`analytic`], [`elements`], [`frames`] | the frequency analysis `equ:naff` (real and complex signals), combinations, series; the closed formulas: Cassini states `equ:csavant`, librations `equ:libfor`/`equ:libtid`, `equ:omegu`, `equ:tv`, Laplace plane `equ:izero`; osculating elements ↔ Cartesian states; reference frames |
//! | [`ephemeris`], [`ephemeris_io`] | the built-in N-body ephemeris (forces, Gauss–Radau, propagator, fit); above it, the HORIZONS/SPK readers that fill its sampled form |
//! | [`rotation`] | the rotation model `equ:Htotal`, its ABM10 integration, equilibria and linearisation |
//! | [`paper`] | each section of the paper regenerated as artifacts (tables, figures, passages); the [`paper::catalog`] of what the paper prints; a section imports only the shared modules of `paper` and the sections before it |
//! | [`pipeline`], [`comparison`] | the [`pipeline::Pipeline`]: parameters, ephemeris source, the stages and their memoised results, what each stage needs; tolerances, print checks, the judgement of regenerated against published values |
//! | [`report`] | the HTML/LaTeX report of a pipeline's results and the model's equations in it, `--check`, the sharded sweep |
//! | [`notebook`], `polars_frames` (feature `polars`) | the notebook display; DataFrames of the results |
//!
//! ## Per paper label, the function that computes it
//!
//! | label | function |
//! |---|---|
//! | `text:introduction`, `text:horseshoe` | [`paper::orbital_motion::horseshoe_artifact`] |
//! | `tab:propmod` | [`paper::orbital_motion::proper_modes_artifact`] |
//! | `tab:smajan`, `tab:smaepim`, `tab:lambjan`, `tab:zjan`, `tab:zetajan`, `tab:lambepim`, `tab:zepim`, `tab:zetaepim` | [`paper::orbital_motion::orbital_motion_artifacts`] (term tables of `orbital_motion::tables`) |
//! | `text:drift` | [`paper::orbital_motion::drift_artifact`] |
//! | `text:swap`, `fig:swap` | [`paper::orbital_motion::swap_artifact`], [`paper::orbital_motion::swap_figure_artifact`] |
//! | `fig:distance`, `text:distance` | [`paper::orbital_motion::distance_figure_artifact`] |
//! | `text:interpolation` | [`paper::orbital_motion::interpolation_artifact`] |
//! | `fig01` (a schematic drawn from `equ:passage`, no run) | [`paper::rotation::andoyer_figure::andoyer_figure_artifact`] |
//! | `tab:meanmotion`, `fig:tidlongi`, `text:tidlongi`, `fig:forlongi`, `text:forlongi`, `tab:forlongi` | [`paper::rotation::rotation_artifacts`] (`rotation::librations`: `mean_motion_table`, `tidal_figure`, `physical_libration_artifacts`) |
//! | `tab:freqlib`, `tab:longijan`, `tab:latijan`, `tab:longiepi`, `tab:latiepi`, `tab:obli2`, `text:obliquity`, `tab:err`, `tab:wobijan`, `tab:wobiepi` | [`paper::rotation::rotation_artifacts`] (`rotation::tables`: `free_period_table`, `body_term_tables`, `obliquity_table`, `obliquity_slope_artifact`, `error_table`) |
//! | `tab:lescassini` | [`paper::validations::cassini_states_artifact`] |
//! | `tab:companafrek` | [`paper::validations::free_periods_artifact`] |
//! | `tab:compamplibra` | [`paper::validations::libration_amplitudes_artifact`] |
//! | `tab:observ`, `tab:uncert`, `fig:errepime`, `tab:compobserv` | [`paper::discussion::observations_artifact`], [`paper::discussion::propagated_uncertainty_artifact`], [`paper::discussion::errepime_figure_artifact`], [`paper::discussion::comparison_with_observations_artifact`] |
//! | `tab:lapla`, `text:laplace` | [`paper::laplace_plane::laplace_plane_artifacts`] |
//! | `fig:cs` | [`paper::cassini_states::figure_cassini_states_artifact`] |
//! | `text:uncertainty_mc`, `fig:uncertainty_mc` (beyond the paper: the `tab:observ` bars through the full model) | [`paper::monte_carlo::uncertainty_mc_artifacts`] (`monte_carlo::artifacts`) |

pub mod analytic;
pub mod atomic_file;
pub mod cache;
pub mod comparison;
pub mod elements;
pub mod ephemeris;
pub mod ephemeris_io;
pub mod error_chain;
pub mod frames;
pub mod inversion;
pub mod key;
pub mod naff;
pub mod notebook;
pub mod numerics;
pub mod paper;
pub mod params;
pub mod pipeline;
#[cfg(feature = "polars")]
pub mod polars_frames;
pub mod report;
pub mod rotation;
pub mod units;
