//! The rotation of Janus and Epimetheus (section 3 of the paper): the rigid triaxial body
//! forced by Saturn, in modified Andoyer variables, integrated over 100 years.
//!
//! * [`andoyer`]: Andoyer and modified Andoyer variables, `equ:modified`, `equ:passage`, `equ:f1`;
//! * [`orbit_input`]: where Saturn is seen from the body (trait + Keplerian precessing orbit);
//! * [`hamiltonian`]: `equ:Htotal` and Hamilton's equations `equ:equhamil` (time unit: day), with
//!   the gradient of H by automatic differentiation and by hand;
//! * [`linear`]: equilibrium and free periods on a circular precessing orbit (the "HS 2004" check);
//! * [`equilibrium`]: the naive start near Cassini state 1 and the damping of the free librations;
//! * [`outputs`]: ψ, η, ε, Q1, Q2 and γ from a state and the orbit;
//! * [`spline_orbit`]: the spline-interpolated sampled ephemeris as orbit input (the paper's runs);
//! * [`runs`]: the run driver and the damped initial conditions;
//! * [`free_modes`]: the free periods and amplitudes of a run by frequency analysis (NAFF);
//! * [`abm`]: the fixed-step 10th-order Adams–Bashforth–Moulton predictor–corrector used for
//!   the integrations, with its self-starting phase.

pub mod abm;
pub mod andoyer;
pub mod equilibrium;
pub mod free_modes;
pub mod hamiltonian;
pub mod linear;
pub mod orbit_input;
pub mod outputs;
pub mod runs;
pub mod spline_orbit;
