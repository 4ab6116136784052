//! The paper as an object of comparison: the numbers it publishes
//! (`published`, read from `data/published/`, one file per table label such as
//! `tab:propmod`). The modules regenerating each section will live beside it.
//!
//! Published values are references only: nothing here feeds a computation.

pub mod artifact;
pub mod cassini_states;
pub mod catalog;
pub mod discussion;
pub mod full_model_run;
pub mod inputs;
pub mod inversion;
pub mod laplace_plane;
pub mod monte_carlo;
pub mod orbital_motion;
pub mod orbital_representation;
pub mod published;
pub mod rotation;
pub mod term_tables;
pub mod validations;
