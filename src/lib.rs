//! # janus_epimetheus
//!
//! A reproduction, from its inputs, of every computation of Noyelles,
//! *Theory of the rotation of Janus and Epimetheus* (LaTeX source in
//! `../shared/paper/`). Equation and table labels of that source (e.g.
//! `equ:Htotal`, `tab:freqlib`) are cited in the doc comments of the code
//! that computes them.
//!
//! Layers only point down:
//! `bin → report → paper → rotation → ephemeris → {naff, analytic, elements, frames} → {params, units}`.

pub mod analytic;
pub mod cache;
pub mod comparison;
pub mod elements;
pub mod ephemeris;
pub mod ephemeris_io;
pub mod frames;
pub mod naff;
pub mod notebook;
pub mod numerics;
pub mod paper;
pub mod params;
#[cfg(feature = "polars")]
pub mod polars_frames;
pub mod report;
pub mod rotation;
pub mod units;
