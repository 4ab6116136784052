//! The Hamiltonian of the rotation, `equ:Htotal`, and Hamilton's equations `equ:equhamil`.
//!
//! H = T + V with the kinetic part `equ:kinrj` (γ1, γ2 of `equ:gama1`, `equ:gama2`) and the
//! potential of Saturn as an oblate perturber, `equ:Vpert1` + `equ:Vpert2`:
//! V = −(3/(2n)) (G M♄/d³) (1 + (5/2) J2♄ (R♄/d)²) [γ1 (x² + y²) + γ2 (x² − y²)],
//! with (x, y) the first two body-frame components of the unit vector towards Saturn,
//! obtained from the inertial direction by the `equ:passage` matrix.
//!
//! Normalisation: like the paper, H is the physical Hamiltonian divided by n C, and the
//! momenta are divided by n C (P = G/(nC)). The canonical structure is kept, and H has the
//! dimension of a frequency. **Time unit: the day.** n is in rad/day and G M♄ in km³/day²;
//! R♄ is Saturn's equatorial radius (the one its J2 is normalised with), in km.
//!
//! The partial derivatives of H are obtained in two ways, equal to rounding (test
//! `hand_gradient_equals_automatic_differentiation`):
//!
//! * by forward-mode automatic differentiation (`num-dual`), through the smooth form of the
//!   `equ:passage` matrix of [`crate::rotation::andoyer::inertial_to_body_matrix`]
//!   ([`RotationModel::hamiltonian_and_gradient`], [`RotationEquations::derivative`]);
//! * written out by hand ([`hamiltonian_gradient_by_hand`], [`RotationEquations::fast_derivative`],
//!   [`FastRotationEquations`]), faster (the ratio is measured by `benches/rotation_speed.rs`): the
//!   right-hand side of the long runs.

use crate::params::{Body, Parameters, Saturn};
use crate::rotation::abm::OdeSystem;
use crate::rotation::andoyer::{
    inertial_to_body_matrix, mat_vec, AdScalar, AndoyerError, InertiaError, InertiaRatios, Mat3,
    ModifiedAndoyer,
};
use crate::rotation::orbit_input::{OrbitInput, OrbitInputError, SaturnGeometry};
use crate::units::SECONDS_PER_DAY;
use nalgebra::SVector;
use num_dual::{gradient, DualSVec64};

/// Errors of the rotation model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotationError {
    /// The orbit input failed (e.g. time outside its span).
    #[error("orbit input: {0}")]
    Orbit(#[from] OrbitInputError),
    /// The state is not a valid set of modified Andoyer variables.
    #[error("rotation state: {0}")]
    State(#[from] AndoyerError),
    /// Invalid moments of inertia.
    #[error("rotation model: {0}")]
    Inertia(#[from] InertiaError),
    /// A state or derivative slice has the wrong length.
    #[error("slice `{slice}` has length {got}, expected 6 (p, P, r, R, xi_q, eta_q)")]
    WrongLength { slice: &'static str, got: usize },
    /// A model constant is invalid.
    #[error("rotation model parameter `{parameter}` = {value} is invalid: {reason}")]
    InvalidParameter {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// Saturn as an oblate perturber (`equ:Vpert1`, `equ:Vpert2`), in day-based units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturnField {
    /// G M♄ (km³/day²).
    pub gm_km3_per_day2: f64,
    /// J2♄ (normalised with the equatorial radius).
    pub j2: f64,
    /// Equatorial radius R♄ (km).
    pub equatorial_radius_km: f64,
}

impl SaturnField {
    /// From `tab:param` (G M♄ given in km³/s²).
    pub fn from_saturn(saturn: &Saturn) -> Self {
        Self {
            gm_km3_per_day2: saturn.gm_km3_s2 * SECONDS_PER_DAY * SECONDS_PER_DAY,
            j2: saturn.j2,
            equatorial_radius_km: saturn.radius_equatorial_km,
        }
    }

    /// The factor (G M♄/d³)(1 + (5/2) J2♄ (R♄/d)²) of `equ:Htotal`, in 1/day².
    pub fn tidal_strength_per_day2(&self, distance_km: f64) -> f64 {
        let ratio = self.equatorial_radius_km / distance_km;
        self.gm_km3_per_day2 / distance_km.powi(3) * (1.0 + 2.5 * self.j2 * ratio * ratio)
    }
}

/// The rotation model of section 3.1: a rigid triaxial satellite forced by Saturn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationModel {
    /// Moments of inertia.
    pub inertia: InertiaRatios,
    /// The n of P = G/(nC), which also scales H (rad/day).
    pub normalising_mean_motion_rad_per_day: f64,
    /// Saturn's field; `None` gives the torque-free rigid body.
    pub saturn: Option<SaturnField>,
}

impl RotationModel {
    /// A model with explicit constants; n must be positive.
    pub fn new(
        inertia: InertiaRatios,
        normalising_mean_motion_rad_per_day: f64,
        saturn: Option<SaturnField>,
    ) -> Result<Self, RotationError> {
        let n = normalising_mean_motion_rad_per_day;
        if !(n.is_finite() && n > 0.0) {
            return Err(RotationError::InvalidParameter {
                parameter: "normalising_mean_motion_rad_per_day",
                value: n,
                reason: "must be positive and finite",
            });
        }
        Ok(Self {
            inertia,
            normalising_mean_motion_rad_per_day: n,
            saturn,
        })
    }

    /// The model of one satellite of the paper, forced by Saturn (`tab:param`).
    pub fn from_parameters(
        params: &Parameters,
        body: Body,
        normalising_mean_motion_rad_per_day: f64,
    ) -> Result<Self, RotationError> {
        let inertia = InertiaRatios::from_satellite(params.satellite(body))?;
        Self::new(
            inertia,
            normalising_mean_motion_rad_per_day,
            Some(SaturnField::from_saturn(&params.saturn)),
        )
    }

    /// Kinetic energy divided by nC, Eq. `equ:kinrj` (rad/day). State order (p, P, r, R, ξ_q, η_q).
    pub fn kinetic<T: AdScalar>(&self, y: &[T; 6]) -> T {
        let n = self.normalising_mean_motion_rad_per_day;
        let g1 = self.inertia.gamma1();
        let g2 = self.inertia.gamma2();
        let big_p = y[1];
        let xi2 = y[4] * y[4];
        let eta2 = y[5] * y[5];
        let coefficient_xi = (g1 + g2) / (1.0 - g1 - g2);
        let coefficient_eta = (g1 - g2) / (1.0 - g1 + g2);
        big_p * big_p * (n / 2.0)
            + (big_p * 4.0 - xi2 - eta2) * (xi2 * coefficient_xi + eta2 * coefficient_eta) * (n / 8.0)
    }

    /// Potential of Saturn divided by nC, `equ:Vpert1` + `equ:Vpert2` as in `equ:Htotal` (rad/day).
    /// Zero for the torque-free model.
    pub fn potential<T: AdScalar>(&self, y: &[T; 6], saturn: &SaturnGeometry) -> T {
        let Some(field) = self.saturn else {
            return T::from(0.0);
        };
        let n = self.normalising_mean_motion_rad_per_day;
        let g1 = self.inertia.gamma1();
        let g2 = self.inertia.gamma2();
        let m = inertial_to_body_matrix(y);
        let s = saturn.direction_inertial.map(T::from);
        let body = mat_vec(&m, &s);
        let x2 = body[0] * body[0];
        let y2 = body[1] * body[1];
        let strength = field.tidal_strength_per_day2(saturn.distance_km);
        (x2 * (g1 + g2) + y2 * (g1 - g2)) * (-1.5 * strength / n)
    }

    /// The total Hamiltonian `equ:Htotal` divided by nC (rad/day).
    pub fn hamiltonian<T: AdScalar>(&self, y: &[T; 6], saturn: &SaturnGeometry) -> T {
        self.kinetic(y) + self.potential(y, saturn)
    }

    /// H and its six partial derivatives ∂H/∂(p, P, r, R, ξ_q, η_q), by forward-mode AD.
    pub fn hamiltonian_and_gradient(&self, y: &[f64; 6], saturn: &SaturnGeometry) -> (f64, [f64; 6]) {
        let x = SVector::<f64, 6>::from(*y);
        let (value, grad) = gradient(
            |v: SVector<DualSVec64<6>, 6>| {
                let state = [v[0], v[1], v[2], v[3], v[4], v[5]];
                self.hamiltonian(&state, saturn)
            },
            &x,
        );
        (value, [grad[0], grad[1], grad[2], grad[3], grad[4], grad[5]])
    }

    /// Hamilton's equations `equ:equhamil` at a state for a given Saturn geometry.
    pub fn hamilton_equations(&self, y: &[f64; 6], saturn: &SaturnGeometry) -> [f64; 6] {
        let (_, g) = self.hamiltonian_and_gradient(y, saturn);
        canonical_flow(&g)
    }
}

/// Maps ∂H/∂(p, P, r, R, ξ_q, η_q) to the time derivatives of `equ:equhamil`:
/// (∂H/∂P, −∂H/∂p, ∂H/∂R, −∂H/∂r, ∂H/∂η_q, −∂H/∂ξ_q).
pub fn canonical_flow(gradient: &[f64; 6]) -> [f64; 6] {
    [
        gradient[1],
        -gradient[0],
        gradient[3],
        -gradient[2],
        gradient[5],
        -gradient[4],
    ]
}

/// The right-hand side of the rotation equations along an orbit input, for an integrator.
///
/// Its [`RotationEquations::dimension`] and [`RotationEquations::derivative`] have the shape of
/// a first-order system dy/dt = f(t, y) over slices (t in days).
#[derive(Debug, Clone)]
pub struct RotationEquations<O: OrbitInput> {
    /// The model.
    pub model: RotationModel,
    /// Where Saturn is.
    pub orbit: O,
    /// Number of right-hand-side evaluations so far.
    pub evaluations: u64,
}

impl<O: OrbitInput> RotationEquations<O> {
    /// Couples a model and an orbit input.
    pub fn new(model: RotationModel, orbit: O) -> Self {
        Self {
            model,
            orbit,
            evaluations: 0,
        }
    }

    /// The dimension of the state, 6.
    pub fn dimension(&self) -> usize {
        6
    }

    /// Writes dy/dt at (t_days, y) into `dydt`, with the gradient by automatic differentiation
    /// ([`RotationModel::hamilton_equations`]); fails outside the orbit span or on an invalid state.
    pub fn derivative(&mut self, t_days: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RotationError> {
        self.derivative_with(t_days, y, dydt, RotationModel::hamilton_equations)
    }

    /// Writes dy/dt at (t_days, y) into `dydt`, with the hand-written gradient
    /// ([`hamiltonian_gradient_by_hand`], the right-hand side of the long runs); same checks as
    /// [`RotationEquations::derivative`].
    pub fn fast_derivative(&mut self, t_days: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RotationError> {
        self.derivative_with(t_days, y, dydt, |model, state, saturn| {
            canonical_flow(&hamiltonian_gradient_by_hand(model, state, saturn))
        })
    }

    /// Checks the state, finds Saturn at t_days, writes `flow` into `dydt` and counts the evaluation.
    fn derivative_with(
        &mut self,
        t_days: f64,
        y: &[f64],
        dydt: &mut [f64],
        flow: impl Fn(&RotationModel, &[f64; 6], &SaturnGeometry) -> [f64; 6],
    ) -> Result<(), RotationError> {
        let state: [f64; 6] = y.try_into().map_err(|_| RotationError::WrongLength {
            slice: "y",
            got: y.len(),
        })?;
        if dydt.len() != 6 {
            return Err(RotationError::WrongLength {
                slice: "dydt",
                got: dydt.len(),
            });
        }
        ModifiedAndoyer::from_array(&state)?;
        let saturn = self.orbit.saturn_geometry(t_days)?;
        dydt.copy_from_slice(&flow(&self.model, &state, &saturn));
        self.evaluations += 1;
        Ok(())
    }

    /// H (divided by nC) at (t_days, y).
    pub fn energy(&self, t_days: f64, y: &[f64; 6]) -> Result<f64, RotationError> {
        let saturn = self.orbit.saturn_geometry(t_days)?;
        Ok(self.model.hamiltonian(y, &saturn))
    }
}

impl<O: OrbitInput> OdeSystem for RotationEquations<O> {
    type Error = RotationError;
    fn dimension(&self) -> usize {
        RotationEquations::dimension(self)
    }
    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), Self::Error> {
        RotationEquations::derivative(self, time, state, derivative)
    }
}

/// [`RotationEquations`] with the hand-written gradient ([`RotationEquations::fast_derivative`]),
/// as a system for the integrator.
#[derive(Debug)]
pub struct FastRotationEquations<'a, O: OrbitInput>(pub &'a mut RotationEquations<O>);

impl<O: OrbitInput> OdeSystem for FastRotationEquations<'_, O> {
    type Error = RotationError;
    fn dimension(&self) -> usize {
        6
    }
    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), RotationError> {
        self.0.fast_derivative(time, state, derivative)
    }
}

// ---------------------------------------------------------------------------------------
// The gradient written out by hand (the right-hand side of the long runs)
// ---------------------------------------------------------------------------------------

/// The gradient ∂H/∂(p, P, r, R, ξ_q, η_q) of `equ:Htotal` (divided by nC) written out by hand.
///
/// Same Hamiltonian as [`RotationModel::hamiltonian`]: the body-frame direction of Saturn is
/// b = W(P, ξ_q, η_q) R3(−p) V(P, r, R) ŝ (the factorisation of
/// [`crate::rotation::andoyer::inertial_to_body_matrix`]); V = k (a1 b_x² + a2 b_y²) with
/// k = −(3/(2n)) G M♄ f/d³, a1 = γ1 + γ2, a2 = γ1 − γ2, so ∂V/∂q = 2k (a1 b_x ∂b_x/∂q + a2 b_y ∂b_y/∂q),
/// and ∂b/∂q follows from the partial derivatives of the three factors. It gives the same values
/// as the automatic differentiation of the model (checked to ~1e-13 in the tests), faster, which the
/// 100-year runs need (`benches/rotation_speed.rs` measures the ratio).
pub fn hamiltonian_gradient_by_hand(
    model: &RotationModel,
    y: &[f64; 6],
    saturn: &SaturnGeometry,
) -> [f64; 6] {
    let n = model.normalising_mean_motion_rad_per_day;
    let g1 = model.inertia.gamma1();
    let g2 = model.inertia.gamma2();
    let mut grad = kinetic_gradient(y, n, g1, g2);
    let Some(field) = model.saturn else {
        return grad;
    };
    let k = -1.5 * field.tidal_strength_per_day2(saturn.distance_km) / n;
    let potential = potential_gradient(y, &saturn.direction_inertial, k, (g1 + g2, g1 - g2));
    for (g, v) in grad.iter_mut().zip(potential) {
        *g += v;
    }
    grad
}

/// The gradient of the kinetic part `equ:kinrj`, with the normalising mean motion `n` and γ1, γ2.
#[inline]
fn kinetic_gradient(y: &[f64; 6], n: f64, g1: f64, g2: f64) -> [f64; 6] {
    let (big_p, xi, eta) = (y[1], y[4], y[5]);
    let cx = (g1 + g2) / (1.0 - g1 - g2);
    let ce = (g1 - g2) / (1.0 - g1 + g2);
    let r2 = xi * xi + eta * eta;
    let mix = xi * xi * cx + eta * eta * ce;
    [
        0.0,
        big_p * n + mix * n / 2.0,
        0.0,
        0.0,
        (-2.0 * xi * mix + (4.0 * big_p - r2) * 2.0 * xi * cx) * n / 8.0,
        (-2.0 * eta * mix + (4.0 * big_p - r2) * 2.0 * eta * ce) * n / 8.0,
    ]
}

/// The gradient of the potential V = k (a1 b_x² + a2 b_y²), `(a1, a2)` = (γ1 + γ2, γ1 − γ2),
/// with b = W R3(−p) V ŝ the body-frame direction of Saturn (`direction` = ŝ, inertial), through
/// the partials of the three factors.
#[inline]
fn potential_gradient(y: &[f64; 6], direction: &[f64; 3], k: f64, (a1, a2): (f64, f64)) -> [f64; 6] {
    let (p, big_p, r, big_r, xi, eta) = (y[0], y[1], y[2], y[3], y[4], y[5]);
    let wobble = WobbleAndPartials::new(big_p, xi, eta);
    let node = NodeAndPartials::new(big_r / big_p, r);
    let (spin, dspin_dp) = spin_and_partial(p);
    let u = mat_vec(&node.v, direction);
    let spun = mat_vec(&spin, &u);
    let b = mat_vec(&wobble.w, &spun);
    let dv_of = |db: [f64; 3]| 2.0 * k * (a1 * b[0] * db[0] + a2 * b[1] * db[1]);
    let through_node = |dv: &Mat3<f64>| mat_vec(&wobble.w, &mat_vec(&spin, &mat_vec(dv, direction)));
    let db_dc = through_node(&node.dv_dc);
    let db_dp_spin = mat_vec(&wobble.w, &mat_vec(&dspin_dp, &u));
    let db_dr = through_node(&node.dv_dr);
    let dw_spun = mat_vec(&wobble.dw_dp, &spun);
    let db_dbig_p = [
        dw_spun[0] - db_dc[0] * big_r / (big_p * big_p),
        dw_spun[1] - db_dc[1] * big_r / (big_p * big_p),
        dw_spun[2] - db_dc[2] * big_r / (big_p * big_p),
    ];
    [
        dv_of(db_dp_spin),
        dv_of(db_dbig_p),
        dv_of(db_dr),
        dv_of([db_dc[0] / big_p, db_dc[1] / big_p, db_dc[2] / big_p]),
        dv_of(mat_vec(&wobble.dw_dxi, &spun)),
        dv_of(mat_vec(&wobble.dw_deta, &spun)),
    ]
}

/// W = R3(q) R1(−J) R3(−q) (the wobble factor of [`inertial_to_body_matrix`]) and its partials
/// in P, ξ_q and η_q.
struct WobbleAndPartials {
    w: Mat3<f64>,
    dw_dp: Mat3<f64>,
    dw_dxi: Mat3<f64>,
    dw_deta: Mat3<f64>,
}

impl WobbleAndPartials {
    #[inline]
    fn new(big_p: f64, xi: f64, eta: f64) -> Self {
        let r2 = xi * xi + eta * eta;
        let i = 0.5 / big_p;
        let di_dp = -2.0 * i * i;
        let s = (1.0 / big_p - r2 * i * i).sqrt();
        let ds_dp = (-1.0 / (big_p * big_p) - 2.0 * r2 * i * di_dp) / (2.0 * s);
        let ds_dxi = -xi * i * i / s;
        let ds_deta = -eta * i * i / s;
        WobbleAndPartials {
            w: [
                [1.0 - xi * xi * i, xi * eta * i, -xi * s],
                [xi * eta * i, 1.0 - eta * eta * i, eta * s],
                [xi * s, -eta * s, 1.0 - r2 * i],
            ],
            dw_dp: [
                [-xi * xi * di_dp, xi * eta * di_dp, -xi * ds_dp],
                [xi * eta * di_dp, -eta * eta * di_dp, eta * ds_dp],
                [xi * ds_dp, -eta * ds_dp, -r2 * di_dp],
            ],
            dw_dxi: [
                [-2.0 * xi * i, eta * i, -s - xi * ds_dxi],
                [eta * i, 0.0, eta * ds_dxi],
                [s + xi * ds_dxi, -eta * ds_dxi, -2.0 * xi * i],
            ],
            dw_deta: [
                [0.0, xi * i, -xi * ds_deta],
                [xi * i, -2.0 * eta * i, s + eta * ds_deta],
                [xi * ds_deta, -s - eta * ds_deta, -2.0 * eta * i],
            ],
        }
    }
}

/// V = R3(−r) R1(−K) R3(r) (the node factor of [`inertial_to_body_matrix`]) with c = 1 − cos K
/// = R/P, and its partials in c and r.
struct NodeAndPartials {
    v: Mat3<f64>,
    dv_dc: Mat3<f64>,
    dv_dr: Mat3<f64>,
}

impl NodeAndPartials {
    #[inline]
    fn new(c: f64, r: f64) -> Self {
        let sk = (c * (2.0 - c)).sqrt();
        let dsk_dc = (1.0 - c) / sk;
        let (sr, cr) = r.sin_cos();
        let cos_2r = cr * cr - sr * sr;
        NodeAndPartials {
            v: [
                [1.0 - c * sr * sr, -c * sr * cr, sk * sr],
                [-c * sr * cr, 1.0 - c * cr * cr, sk * cr],
                [-sk * sr, -sk * cr, 1.0 - c],
            ],
            dv_dc: [
                [-sr * sr, -sr * cr, dsk_dc * sr],
                [-sr * cr, -cr * cr, dsk_dc * cr],
                [-dsk_dc * sr, -dsk_dc * cr, -1.0],
            ],
            dv_dr: [
                [-2.0 * c * sr * cr, -c * cos_2r, sk * cr],
                [-c * cos_2r, 2.0 * c * cr * sr, -sk * sr],
                [-sk * cr, sk * sr, 0.0],
            ],
        }
    }
}

/// R3(−p), the spin factor, and its derivative in p.
#[inline]
fn spin_and_partial(p: f64) -> (Mat3<f64>, Mat3<f64>) {
    let (sp, cp) = p.sin_cos();
    (
        [[cp, sp, 0.0], [-sp, cp, 0.0], [0.0, 0.0, 1.0]],
        [[-sp, cp, 0.0], [-cp, -sp, 0.0], [0.0, 0.0, 0.0]],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::andoyer::{angular_momentum_body, angular_velocity_body, ModifiedAndoyer};

    fn janus_model() -> RotationModel {
        let params = Parameters::paper_default().unwrap();
        RotationModel::from_parameters(&params, Body::Janus, 3304.0143 / 365.25).unwrap()
    }

    fn random_states(count: usize) -> Vec<[f64; 6]> {
        let mut x = 0.271_828_f64;
        let mut next = move || {
            x = (x * 7919.0 + 0.377).fract();
            x
        };
        (0..count)
            .map(|_| {
                let big_p = 0.9 + 0.2 * next();
                [
                    6.0 * next() - 3.0,
                    big_p,
                    6.0 * next() - 3.0,
                    big_p * (0.01 + 0.5 * next()),
                    0.6 * next() - 0.3,
                    0.6 * next() - 0.3,
                ]
            })
            .collect()
    }

    fn geometry(k: usize) -> SaturnGeometry {
        let a = 0.7 * k as f64 + 0.2;
        let b = 0.3 * k as f64 - 0.1;
        SaturnGeometry {
            direction_inertial: [a.cos() * b.cos(), a.sin() * b.cos(), b.sin()],
            distance_km: 151_000.0 + 500.0 * k as f64,
        }
    }

    #[test]
    fn gradient_matches_central_differences() {
        let model = janus_model();
        let mut worst_relative = 0.0_f64;
        for (k, y) in random_states(12).iter().enumerate() {
            let sat = geometry(k);
            let (_, grad) = model.hamiltonian_and_gradient(y, &sat);
            let scale = grad.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
            for i in 0..6 {
                // Richardson-extrapolated central differences (error O(h⁴)).
                let fd = |h: f64| {
                    let mut plus = *y;
                    let mut minus = *y;
                    plus[i] += h;
                    minus[i] -= h;
                    (model.hamiltonian(&plus, &sat) - model.hamiltonian(&minus, &sat)) / (2.0 * h)
                };
                // H depends on R through sin K ∝ √R: the step must be small relative to R itself.
                let h = if i == 3 { 1e-3 * y[3] } else { 1e-3 };
                let estimate = (4.0 * fd(h / 2.0) - fd(h)) / 3.0;
                let err = (estimate - grad[i]).abs();
                worst_relative = worst_relative.max(err / grad[i].abs().max(1e-3 * scale));
                assert!(
                    err <= 1e-7 * grad[i].abs().max(1e-3 * scale),
                    "state {k}, variable {i}: AD {} vs FD {estimate}",
                    grad[i]
                );
            }
        }
        println!("AD vs finite differences: worst relative difference {worst_relative:.2e}");
    }

    #[test]
    fn kinetic_energy_equals_half_omega_dot_g() {
        let model = janus_model();
        let n = model.normalising_mean_motion_rad_per_day;
        for y in random_states(10) {
            let state = ModifiedAndoyer::from_array(&y).unwrap();
            let g = angular_momentum_body(&state);
            let w = angular_velocity_body(&state, &model.inertia, n);
            // T/(nC) = ½ ω·G / (nC), with G in units of nC already.
            let half_w_dot_g = 0.5 * (w[0] * g[0] + w[1] * g[1] + w[2] * g[2]);
            let t = model.kinetic(&y);
            assert!(
                (t - half_w_dot_g).abs() < 1e-12 * t.abs(),
                "{t} vs {half_w_dot_g}"
            );
        }
    }

    #[test]
    fn potential_is_maccullagh_quadratic_form() {
        // V/(nC) must equal (3/(2n)) (GM f/d³) (A x² + B y² + C z²)/C up to the constant −(3/(2n)) GM f/d³.
        let model = janus_model();
        let n = model.normalising_mean_motion_rad_per_day;
        for (k, y) in random_states(6).iter().enumerate() {
            let sat = geometry(k);
            let m = inertial_to_body_matrix(y);
            let b = mat_vec(&m, &sat.direction_inertial);
            let strength = model.saturn.unwrap().tidal_strength_per_day2(sat.distance_km);
            let quad =
                model.inertia.a_over_c * b[0] * b[0] + model.inertia.b_over_c * b[1] * b[1] + b[2] * b[2];
            let expected = 1.5 * strength / n * (quad - 1.0);
            let v = model.potential(y, &sat);
            assert!((v - expected).abs() < 1e-12 * expected.abs().max(1e-12));
        }
    }

    #[test]
    fn torque_free_flow_keeps_the_angular_momentum_fixed() {
        // Without Saturn, H does not depend on p, r, R: P, R and r are constant, i.e. the
        // angular momentum vector (G, K, h) is fixed in the inertial frame.
        let mut model = janus_model();
        model.saturn = None;
        let sat = geometry(0);
        for y in random_states(5) {
            let f = model.hamilton_equations(&y, &sat);
            assert_eq!(f[1], 0.0);
            assert_eq!(f[2], 0.0);
            assert_eq!(f[3], 0.0);
        }
    }

    #[test]
    fn wrong_lengths_are_reported() {
        let model = janus_model();
        let orbit = crate::rotation::orbit_input::KeplerianPrecessingOrbit {
            semi_major_axis_km: 151_450.0,
            eccentricity: 0.0,
            inclination_rad: 0.0,
            mean_motion_rad_per_day: 9.0,
            mean_longitude_at_epoch_rad: 0.0,
            node_at_epoch_rad: 0.0,
            node_rate_rad_per_day: 0.0,
            pericentre_at_epoch_rad: 0.0,
            pericentre_rate_rad_per_day: 0.0,
            epoch_days: 0.0,
            span_days: (0.0, 1.0),
        };
        let mut eq = RotationEquations::new(model, orbit);
        let mut out = [0.0; 6];
        let err = eq.derivative(0.0, &[0.0; 5], &mut out).unwrap_err();
        assert!(matches!(err, RotationError::WrongLength { slice: "y", got: 5 }));
        let err = eq
            .derivative(2.0, &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0], &mut out)
            .unwrap_err();
        assert!(matches!(
            err,
            RotationError::Orbit(OrbitInputError::OutsideSpan { .. })
        ));
    }

    #[test]
    fn hand_gradient_equals_automatic_differentiation() {
        let params = Parameters::paper_default().unwrap();
        let mut x = 0.412_345_f64;
        let mut next = move || {
            x = (x * 7919.0 + 0.377).fract();
            x
        };
        let mut worst = 0.0_f64;
        for body in Body::BOTH {
            let model = RotationModel::from_parameters(&params, body, 9.05).unwrap();
            for k in 0..40 {
                let big_p = 0.9 + 0.2 * next();
                let y = [
                    6.0 * next() - 3.0,
                    big_p,
                    6.0 * next() - 3.0,
                    big_p * (1e-6 + 0.5 * next()),
                    0.6 * next() - 0.3,
                    0.6 * next() - 0.3,
                ];
                let (a, b) = (0.7 * k as f64 + 0.2, 0.3 * k as f64 - 0.1);
                let saturn = SaturnGeometry {
                    direction_inertial: [a.cos() * b.cos(), a.sin() * b.cos(), b.sin()],
                    distance_km: 151_000.0 + 300.0 * k as f64,
                };
                let (_, ad) = model.hamiltonian_and_gradient(&y, &saturn);
                let hand = hamiltonian_gradient_by_hand(&model, &y, &saturn);
                let scale = ad.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
                for i in 0..6 {
                    let relative = (hand[i] - ad[i]).abs() / scale;
                    worst = worst.max(relative);
                    assert!(
                        relative < 1e-12,
                        "{body:?} state {k} component {i}: hand {} vs AD {}",
                        hand[i],
                        ad[i]
                    );
                }
            }
        }
        println!("hand gradient vs AD: worst difference {worst:.2e} of the largest component");
    }
}
