//! Numerical building blocks shared by the physics layers: a bracketed root finder
//! ([`roots`]), the straight-line least-squares fit ([`fit`]), the downsampling of long
//! series for figures ([`binning`]) and compensated sums ([`sums`]). Nothing here knows the
//! paper; each piece is tested on cases with known answers.

pub mod binning;
pub mod fit;
pub mod roots;
pub mod sums;
