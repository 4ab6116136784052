//! Numerical building blocks shared by the physics layers: a bracketed root finder
//! ([`roots`]), the straight-line least-squares fit ([`fit`]), the downsampling of long
//! series for figures ([`binning`]), compensated sums ([`sums`]), double-double arithmetic
//! ([`double_double`]) and the order statistics of a sample ([`order_statistics`]). Nothing here knows the
//! paper; each piece is tested on cases with known answers.

pub mod binning;
pub mod double_double;
pub mod fit;
pub mod order_statistics;
pub mod roots;
pub mod sums;
