//! The rotation of Janus and Epimetheus (section 3 of the paper): the rigid triaxial body
//! forced by Saturn, in modified Andoyer variables, integrated over 100 years.
//!
//! * [`andoyer`]: Andoyer and modified Andoyer variables, `equ:modified`, `equ:passage`, `equ:f1`;
//! * [`orbit_input`]: where Saturn is seen from the body (trait + Keplerian precessing orbit);
//! * [`hamiltonian`]: `equ:Htotal` and Hamilton's equations `equ:equhamil` (time unit: day);
//! * [`linear`]: equilibrium and free periods on a circular precessing orbit (the "HS 2004" check);
//! * [`equilibrium`]: the naive start near Cassini state 1 and the damping of the free librations;
//! * [`outputs`]: ψ, η, ε, Q1, Q2 and γ from a state and the orbit;
//! * [`spline_orbit`]: the spline-interpolated sampled ephemeris as orbit input (the paper's runs);
//! * [`runs`]: the run driver, the damped initial conditions and the free periods by NAFF;
//! * [`abm`]: the fixed-step 10th-order Adams–Bashforth–Moulton predictor–corrector used for
//!   the integrations, with its self-starting phase.

pub mod abm;
pub mod andoyer;
pub mod equilibrium;
pub mod hamiltonian;
pub mod linear;
pub mod orbit_input;
pub mod outputs;
pub mod runs;
pub mod spline_orbit;

impl<O: orbit_input::OrbitInput> abm::OdeSystem for hamiltonian::RotationEquations<O> {
    type Error = hamiltonian::RotationError;
    fn dimension(&self) -> usize {
        hamiltonian::RotationEquations::dimension(self)
    }
    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Self::Error> {
        hamiltonian::RotationEquations::derivative(self, time, state, derivative)
    }
}
