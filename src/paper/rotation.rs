//! Section 3 of the paper, "The rotation", regenerated on an ephemeris: the damped initial
//! conditions and the final 100-year runs of both bodies (`equ:equhamil`, ABM10), the free
//! periods (`tab:freqlib`), the output variables (`equ:psicross`, `equ:etacross`, ε, `equ:Q1`,
//! `equ:Q2`, γ) and their quasi-periodic tables.

use serde::{Deserialize, Serialize};

/// The numerical rotation results of one body that later sections compare with analytical
/// formulas and observations (`tab:lescassini`, `tab:companafrek`, `tab:compamplibra`,
/// `tab:compobserv`). Every field is measured on the runs, none is published.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyRotationSummary {
    /// Free periods T_u, T_v, T_w (days) from the frequency analysis of an undamped run from the
    /// naive start (`tab:freqlib`).
    pub free_periods_days: [f64; 3],
    /// Mean obliquity ε (arcsec): the constant term of the obliquity series (`tab:obli2`).
    pub mean_obliquity_arcsec: f64,
    /// Amplitude of the physical libration γ (deg) on the two spans between swaps
    /// [1998.5, 2001.7] and [2002.5, 2005.7] (`tab:forlongi`).
    pub physical_libration_amplitude_deg: [f64; 2],
    /// Largest |ψ| over the final run (deg) (`tab:err`).
    pub tidal_libration_max_deg: f64,
    /// Mean motions (rad/y) fitted on the two spans (`tab:meanmotion`).
    pub mean_motion_rad_per_year: [f64; 2],
}

/// The numerical rotation results of both bodies, [Janus, Epimetheus].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotationSummary {
    pub bodies: [BodyRotationSummary; 2],
}
