//! The analytical theory of the paper, the parts that need no numerical rotation run:
//!
//! - [`cassini`]: the precession constant α (`equ:alfa`, `equ:alfa2`), the four Cassini states as
//!   roots of `equ:csavant`, their small-angle forms and the HS 2004 obliquity (`equ:oblikhs`);
//! - [`laplace`]: the Laplace coefficient b_{3/2}^{(1)} (`equ:laplacoeff`), the nodal precession rates
//!   (`equ:omegsat`, `equ:omegi`, `equ:omegsun`) and the bound on the Laplace-plane inclination
//!   (`equ:izero`);
//! - [`librations`]: the free longitudinal frequency (`equ:omegu`), the forced longitudinal
//!   librations (`equ:libfor`, `equ:libtid`) and the free obliquity period (`equ:tv`, `equ:tv2`);
//! - [`obliquity_free`]: the obliquity Hamiltonian (`equ:hamilk` … `equ:hamilk5`) and a numerical
//!   integration of the spin-axis equation `equ:ward` that measures the free obliquity frequency;
//! - [`error_propagation`]: (C−A)/C from the ellipsoid relation `equ:cma` and the propagation of the
//!   observed error bars (`tab:observ`) into γ, ψ and the Cassini-state-1 obliquity.
//!
//! Every function takes its physical inputs (mean motion, node rate, inclination, eccentricity,
//! moments) as arguments: nothing here reads a published result. Frequencies are in rad per
//! Julian year unless a name says otherwise.

pub mod cassini;
pub mod error_propagation;
pub mod laplace;
pub mod librations;
pub mod obliquity_free;

use crate::numerics::roots::{bisect_infallible, Bracket, FULL_PRECISION_HALVINGS};

/// Errors of the analytical theory; each names the offending argument.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalyticError {
    /// An argument is not a finite number or lies outside its physical domain.
    #[error("invalid argument `{parameter}` = {value}: {reason}")]
    InvalidArgument {
        /// Name of the argument.
        parameter: &'static str,
        /// The value received.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A forced response is evaluated exactly on (or across) a resonance where it diverges.
    #[error("resonance: {what} diverges at {parameter} = {value}")]
    Resonance {
        /// Name of the argument that hits the resonance.
        parameter: &'static str,
        /// The value (or interval bound) at the resonance.
        value: f64,
        /// Which quantity diverges.
        what: &'static str,
    },
    /// A root finder or an integration could not deliver a result.
    #[error("numerical failure in {routine}: {reason}")]
    Numerical {
        /// The routine that failed.
        routine: &'static str,
        /// What went wrong.
        reason: String,
    },
}

/// Checks that `value` is finite; the error names `parameter`.
pub(crate) fn require_finite(parameter: &'static str, value: f64) -> Result<f64, AnalyticError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AnalyticError::InvalidArgument {
            parameter,
            value,
            reason: "must be a finite number",
        })
    }
}

/// Checks that `value` is finite and strictly positive; the error names `parameter`.
pub(crate) fn require_positive(parameter: &'static str, value: f64) -> Result<f64, AnalyticError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnalyticError::InvalidArgument {
            parameter,
            value,
            reason: "must be a positive finite number",
        })
    }
}

/// Checks that `value` is finite and non-negative; the error names `parameter`.
pub(crate) fn require_non_negative(parameter: &'static str, value: f64) -> Result<f64, AnalyticError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(AnalyticError::InvalidArgument {
            parameter,
            value,
            reason: "must be a non-negative finite number",
        })
    }
}

/// Checks that `value` is finite and non-zero; the error names `parameter`.
pub(crate) fn require_non_zero(parameter: &'static str, value: f64) -> Result<f64, AnalyticError> {
    if value.is_finite() && value != 0.0 {
        Ok(value)
    } else {
        Err(AnalyticError::InvalidArgument {
            parameter,
            value,
            reason: "must be a non-zero finite number",
        })
    }
}

/// Finds a root of `f` in `[lo, hi]`, where `f(lo)` and `f(hi)` have opposite signs (or one is
/// zero), by bisection down to adjacent floating-point numbers. Returns the end with the smaller
/// |f| of the final bracket.
pub(crate) fn bisect_to_full_precision(
    f: impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    routine: &'static str,
) -> Result<f64, AnalyticError> {
    let f_lo = f(lo);
    let f_hi = f(hi);
    if f_lo == 0.0 {
        return Ok(lo);
    }
    if f_hi == 0.0 {
        return Ok(hi);
    }
    if f_lo.signum() == f_hi.signum() || !f_lo.is_finite() || !f_hi.is_finite() {
        return Err(AnalyticError::Numerical {
            routine,
            reason: format!("no sign change on [{lo}, {hi}] (f = {f_lo}, {f_hi})"),
        });
    }
    let bracket = Bracket { lo, hi, f_lo, f_hi };
    Ok(bisect_infallible(bracket, FULL_PRECISION_HALVINGS, f).end_with_smaller_residual())
}
