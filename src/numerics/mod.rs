//! Numerical building blocks shared by the physics layers: a bracketed root finder
//! ([`roots`]), the straight-line least-squares fit ([`fit`]), the downsampling of long
//! series for figures ([`binning`]), compensated sums ([`sums`]) and double-double arithmetic
//! ([`double_double`]). Nothing here knows the
//! paper; each piece is tested on cases with known answers.

pub mod binning;
pub mod double_double;
pub mod fit;
pub mod roots;
pub mod sums;
