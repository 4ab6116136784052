//! Initial conditions without free librations (section "Numerical integrations" of the paper,
//! the damping of the free librations before the final run).
//!
//! * [`EquilibriumTarget`]: the approximate equilibrium x* — synchronous spin, Cassini state 1
//!   obliquity, no wobble — from [`crate::rotation::linear::find_equilibrium`] on the circular,
//!   uniformly precessing orbit with the body's mean motion, node rate and inclination.
//! * [`naive_start`]: that equilibrium placed on the actual orbit at the start time: the
//!   angular momentum in the plane of the orbit normal and e3 at the Cassini obliquity, the
//!   long axis f1 pointing at Saturn (p = λ + π for a synchronous body), no wobble.
//! * [`DampedRotation`]: Hamilton's equations `equ:equhamil` with −α(x − x*) added to each
//!   equation. The angles p and r circulate, so they are not damped towards a fixed value: the
//!   damped quantities are σ = p − p*(t), with p*(t) the angle p that points f1 at Saturn at
//!   time t (σ = p − λ − π on a circular orbit), and ρ = r − r*(t) with r*(t) = −Ω(t), the node
//!   of the orbit (ρ = r + Ω). Both differences are wrapped to (−π, π]. P is damped towards
//!   the equilibrium P*, R towards P(1 − cos K*), K* = I(t) + ε* the inclination of the Cassini
//!   state on e3, and ξ_q, η_q towards 0.
//!
//! α must be small against every free frequency (adiabatic damping): then the forced response
//! is changed only by O(α/ω), while the free terms decay as e^{−αt}. The reverse, undamped
//! integration that follows ([`crate::rotation::runs::RotationRun::damped_initial_conditions`])
//! removes the remaining O(α/ω) offset of the forced part at the end of the damped run.

use crate::rotation::abm::OdeSystem;
use crate::rotation::andoyer::inertial_to_body_matrix;
use crate::rotation::hamiltonian::{RotationEquations, RotationError, RotationModel};
use crate::rotation::linear::{find_equilibrium, CircularPrecessingOrbit, LinearError};
use crate::rotation::orbit_input::{OrbitInput, OrbitInputError};
use crate::units::wrap_pi;
use std::f64::consts::PI;

/// Errors of the equilibrium and damping set-up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// The linear analysis (Cassini state 1 on the circular orbit) failed.
    #[error("approximate equilibrium: {0}")]
    Linear(#[from] LinearError),
    /// The orbit input failed.
    #[error("approximate equilibrium: orbit input: {0}")]
    Orbit(#[from] OrbitInputError),
    /// The orbit state has no plane (x × v = 0).
    #[error("approximate equilibrium: degenerate orbit at t = {time_days} d")]
    DegenerateOrbit { time_days: f64 },
    /// A damping setting is invalid.
    #[error("damping parameter `{parameter}` = {value} is invalid: {reason}")]
    InvalidDamping {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// The approximate equilibrium x* of the damping and of the naive start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumTarget {
    /// P* = G/(nC) at the equilibrium.
    pub p_momentum: f64,
    /// ε*: signed obliquity of Cassini state 1 relative to the orbit normal, positive away from
    /// e3 (angle(e3, angular momentum) = I + ε*), as in [`crate::rotation::linear`].
    pub obliquity_rad: f64,
}

impl EquilibriumTarget {
    /// Cassini state 1 of the averaged model on the circular orbit of mean motion n, node rate Ω̇
    /// (both rad/day) and inclination I > 0 on Saturn's equator.
    pub fn cassini_state_1(
        model: &RotationModel,
        mean_motion_rad_per_day: f64,
        node_rate_rad_per_day: f64,
        inclination_rad: f64,
    ) -> Result<Self, EquilibriumError> {
        let field = model.saturn.ok_or(LinearError::NoForcing)?;
        let circular = CircularPrecessingOrbit::from_mean_motion(
            mean_motion_rad_per_day,
            node_rate_rad_per_day,
            inclination_rad,
            &field,
        )?;
        let equilibrium = find_equilibrium(model, &circular)?;
        Ok(Self {
            p_momentum: equilibrium.state[1],
            obliquity_rad: equilibrium.obliquity_rad,
        })
    }
}

/// Inclination I and node Ω of the osculating orbit plane at `t_days` (normal
/// (sin I sin Ω, −sin I cos Ω, cos I)), and the unit vector from the body to Saturn.
pub fn orbit_plane_and_saturn<O: OrbitInput>(
    orbit: &O,
    t_days: f64,
) -> Result<(f64, f64, [f64; 3]), EquilibriumError> {
    let state = orbit.body_state(t_days)?;
    let x = state.position_km;
    let v = state.velocity_km_per_day;
    let h = [
        x[1] * v[2] - x[2] * v[1],
        x[2] * v[0] - x[0] * v[2],
        x[0] * v[1] - x[1] * v[0],
    ];
    let h_norm = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
    let d = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    if !(h_norm > 0.0 && d > 0.0) {
        return Err(EquilibriumError::DegenerateOrbit { time_days: t_days });
    }
    let sin_i = (h[0] * h[0] + h[1] * h[1]).sqrt() / h_norm;
    let inclination = sin_i.atan2(h[2] / h_norm);
    let node = if sin_i > 0.0 { h[0].atan2(-h[1]) } else { 0.0 };
    Ok((inclination, node, [-x[0] / d, -x[1] / d, -x[2] / d]))
}

/// The angle p that points the long axis f1 at the unit vector `towards` for zero wobble and the
/// given (P, r, R): f1 = cos p V₀ + sin p V₁ with V₀, V₁ the first two rows of the node rotation.
pub fn spin_angle_facing(p_momentum: f64, r_rad: f64, r_momentum: f64, towards: &[f64; 3]) -> f64 {
    let v = inertial_to_body_matrix(&[0.0, p_momentum, r_rad, r_momentum, 0.0, 0.0]);
    let along_first = v[0][0] * towards[0] + v[0][1] * towards[1] + v[0][2] * towards[2];
    let along_second = v[1][0] * towards[0] + v[1][1] * towards[1] + v[1][2] * towards[2];
    along_second.atan2(along_first)
}

/// The node angle r* and momentum R* of the Cassini state for an orbit plane (I, Ω): the angular
/// momentum lies in the plane of the orbit normal and e3, at K* = I + ε* from e3.
fn node_target(
    target: &EquilibriumTarget,
    p_momentum: f64,
    inclination_rad: f64,
    node_rad: f64,
) -> (f64, f64) {
    let k = inclination_rad + target.obliquity_rad;
    // h = Ω when K* > 0, h = Ω + π when the momentum sits on the other side of e3; r = −h.
    let (k_abs, h) = if k >= 0.0 {
        (k, node_rad)
    } else {
        (-k, node_rad + PI)
    };
    (wrap_pi(-h), p_momentum * (1.0 - k_abs.cos()))
}

/// The naive start near the equilibrium at `t_days`: state (p, P, r, R, ξ_q, η_q).
pub fn naive_start<O: OrbitInput>(
    orbit: &O,
    t_days: f64,
    target: &EquilibriumTarget,
) -> Result<[f64; 6], EquilibriumError> {
    let (inclination, node, towards) = orbit_plane_and_saturn(orbit, t_days)?;
    let big_p = target.p_momentum;
    let (r, big_r) = node_target(target, big_p, inclination, node);
    let p = spin_angle_facing(big_p, r, big_r, &towards);
    Ok([p, big_p, r, big_r, 0.0, 0.0])
}

/// The damping of the free librations: rate α and target x*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// α (1/day).
    pub rate_per_day: f64,
    /// The approximate equilibrium.
    pub target: EquilibriumTarget,
}

impl Damping {
    /// Checks 0 < α < ∞.
    pub fn new(rate_per_day: f64, target: EquilibriumTarget) -> Result<Self, EquilibriumError> {
        if !(rate_per_day.is_finite() && rate_per_day > 0.0) {
            return Err(EquilibriumError::InvalidDamping {
                parameter: "rate_per_day",
                value: rate_per_day,
                reason: "must be positive and finite",
            });
        }
        Ok(Self { rate_per_day, target })
    }

    /// The differences x − x* at (t, y), with the angles wrapped: (σ, P − P*, ρ, R − R*, ξ_q, η_q).
    pub fn deviation<O: OrbitInput>(
        &self,
        orbit: &O,
        t_days: f64,
        y: &[f64; 6],
    ) -> Result<[f64; 6], EquilibriumError> {
        let (inclination, node, towards) = orbit_plane_and_saturn(orbit, t_days)?;
        let (r_target, big_r_target) = node_target(&self.target, y[1], inclination, node);
        let p_target = spin_angle_facing(y[1], y[2], y[3], &towards);
        Ok([
            wrap_pi(y[0] - p_target),
            y[1] - self.target.p_momentum,
            wrap_pi(y[2] - r_target),
            y[3] - big_r_target,
            y[4],
            y[5],
        ])
    }
}

/// Hamilton's equations plus the damping terms −α(x − x*), as a system for the integrator.
#[derive(Debug)]
pub struct DampedRotation<'a, O: OrbitInput> {
    /// The undamped equations.
    pub equations: &'a mut RotationEquations<O>,
    /// Rate and target.
    pub damping: Damping,
}

impl<O: OrbitInput> OdeSystem for DampedRotation<'_, O> {
    type Error = RotationError;

    fn dimension(&self) -> usize {
        6
    }

    fn derivative(&mut self, time: f64, state: &[f64], derivative: &mut [f64]) -> Result<(), RotationError> {
        self.equations.fast_derivative(time, state, derivative)?;
        let y: [f64; 6] = state.try_into().map_err(|_| RotationError::WrongLength {
            slice: "y",
            got: state.len(),
        })?;
        let deviation = self
            .damping
            .deviation(&self.equations.orbit, time, &y)
            .map_err(|e| match e {
                EquilibriumError::Orbit(o) => RotationError::Orbit(o),
                _ => RotationError::InvalidParameter {
                    parameter: "orbit",
                    value: time,
                    reason: "degenerate orbit plane in the damping target",
                },
            })?;
        for (d, x) in derivative.iter_mut().zip(deviation) {
            *d -= self.damping.rate_per_day * x;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Body, Parameters};
    use crate::rotation::andoyer::{angular_momentum_inertial, long_axis_inertial, ModifiedAndoyer};
    use crate::rotation::orbit_input::KeplerianPrecessingOrbit;

    fn orbit() -> KeplerianPrecessingOrbit {
        KeplerianPrecessingOrbit {
            semi_major_axis_km: 151_450.0,
            eccentricity: 0.007,
            inclination_rad: 3e-3,
            mean_motion_rad_per_day: 3304.0 / 365.25,
            mean_longitude_at_epoch_rad: 0.4,
            node_at_epoch_rad: 1.2,
            node_rate_rad_per_day: -13.04 / 365.25,
            pericentre_at_epoch_rad: -0.5,
            pericentre_rate_rad_per_day: 13.09 / 365.25,
            epoch_days: 0.0,
            span_days: (-10.0, 10.0),
        }
    }

    #[test]
    fn naive_start_points_at_saturn_with_the_cassini_obliquity() {
        let params = Parameters::paper_default().unwrap();
        let o = orbit();
        let model = RotationModel::from_parameters(&params, Body::Janus, o.mean_motion_rad_per_day).unwrap();
        let target = EquilibriumTarget::cassini_state_1(
            &model,
            o.mean_motion_rad_per_day,
            o.node_rate_rad_per_day,
            o.inclination_rad,
        )
        .unwrap();
        for t in [0.0, 3.3] {
            let y = naive_start(&o, t, &target).unwrap();
            let state = ModifiedAndoyer::from_array(&y).unwrap();
            let (inclination, node, towards) = orbit_plane_and_saturn(&o, t).unwrap();
            let f1 = long_axis_inertial(&state);
            // With zero wobble f1 lies in the plane normal to the angular momentum L: it points at
            // the projection of Saturn's direction on that plane (Saturn is out of it by ~ε*).
            let l = angular_momentum_inertial(&state);
            let l_unit: Vec<f64> = l.iter().map(|c| c / y[1]).collect();
            let out_of_plane: f64 = (0..3).map(|i| towards[i] * l_unit[i]).sum();
            let projection: Vec<f64> = (0..3).map(|i| towards[i] - out_of_plane * l_unit[i]).collect();
            let projection_norm = projection.iter().map(|c| c * c).sum::<f64>().sqrt();
            let miss = (0..3)
                .map(|i| (f1[i] - projection[i] / projection_norm).abs())
                .fold(0.0, f64::max);
            assert!(
                miss < 1e-14,
                "f1 misses the projected Saturn direction by {miss:e}"
            );
            assert!(out_of_plane.abs() < 2.0 * target.obliquity_rad.abs());
            // The momentum is in the plane (e3, orbit normal), at I + ε* from e3.
            let k = (l[2] / y[1]).acos();
            assert!((k - (inclination + target.obliquity_rad)).abs() < 1e-12);
            let h = l[0].atan2(-l[1]);
            assert!(wrap_pi(h - node).abs() < 1e-9);
            // The damping deviation vanishes at the naive start.
            let damping = Damping::new(0.01, target).unwrap();
            let deviation = damping.deviation(&o, t, &y).unwrap();
            assert!(deviation.iter().all(|d| d.abs() < 1e-12), "{deviation:?}");
        }
        assert!(matches!(
            Damping::new(-1.0, target),
            Err(EquilibriumError::InvalidDamping { .. })
        ));
    }
}
