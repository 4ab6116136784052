//! Equilibrium and free librations of the rotation on a circular, uniformly precessing orbit
//! (the independent check of the free periods, the "HS 2004" column of `tab:companafrek`).
//!
//! On a circular orbit of mean motion n, inclination I and node rate Ω̇ (about the inertial
//! e3 axis, Saturn's equator), the resonant angles σ = p − λ + π and ρ = r + Ω (section 3.1,
//! after `equ:quadra`) come from the time-dependent generating function
//! Σ (p − λ + π) + Ρ (r + Ω), so that the Hamiltonian in (σ, Σ = P, ρ, Ρ = R, ξ_q, η_q) is
//! K = H − n Σ + Ω̇ Ρ with H of `equ:Htotal`.
//!
//! K is *not* autonomous: through Saturn's direction it keeps a dependence on the argument of
//! latitude u = λ − Ω, with terms of order sin I and sin K (and, at quadratic order in the
//! tilt, a modulation at 2u of the restoring force on the obliquity). Two treatments are given:
//!
//! * [`averaged_resonant_hamiltonian`]: K averaged over u (exactly, by a trapezoidal rule: K is
//!   a trigonometric polynomial of degree 4 in u). It is autonomous; its equilibrium
//!   (synchronous spin, Cassini state 1, zero wobble to roundoff) is found by Newton's method on the
//!   gradient, and the eigenvalues ±iω of J·Hessian give the free frequencies ω_u, ω_v, ω_w.
//!   This is the kind of model of the analytic theory compared in `tab:companafrek`.
//! * [`floquet_free_librations`]: the exact u-periodic K. Its forced periodic orbit is found by
//!   Newton on the return map, and the free frequencies come from the Floquet multipliers of the
//!   monodromy matrix. A multiplier fixes a frequency only modulo 2π/T (T the forcing period);
//!   the integer is chosen as the harmonic of the Floquet mode carrying the most power in the
//!   mode's own variables, i.e. the line a frequency analysis of those variables would detect.
//!
//! Time unit: the day (as in [`crate::rotation::hamiltonian`]). Free-mode identification:
//! u is the longitude mode (σ, Σ), v the obliquity mode (ρ, Ρ), w the wobble mode (ξ_q, η_q).

use crate::rotation::andoyer::{AdScalar, AndoyerError};
use crate::rotation::hamiltonian::{RotationModel, SaturnField};
use nalgebra::{Complex, Matrix6, SVector, Vector6};
use num_dual::{hessian, Dual2SVec64};
use std::f64::consts::PI;

/// Number of nodes of the trapezoidal average over u (exact for the degree-4 trigonometric polynomial).
pub const AVERAGING_NODES: usize = 16;

/// Errors of the linear analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    /// An orbital parameter is invalid.
    #[error("circular orbit parameter `{parameter}` = {value} is invalid: {reason}")]
    InvalidOrbit {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The model has no Saturn field, so there is no equilibrium.
    #[error("the rotation model has no Saturn field: no synchronous equilibrium exists")]
    NoForcing,
    /// Newton's method did not converge.
    #[error("{what}: Newton's method did not converge in {iterations} iterations (last correction {last_step:.3e})")]
    NoConvergence {
        what: &'static str,
        iterations: usize,
        last_step: f64,
    },
    /// The linear system of a Newton step is singular.
    #[error("{what}: singular Jacobian")]
    Singular { what: &'static str },
    /// The equilibrium left the domain of the variables.
    #[error("equilibrium search left the domain of the modified Andoyer variables: {0}")]
    State(#[from] AndoyerError),
    /// The rotation model could not be built.
    #[error("rotation model: {0}")]
    Model(#[from] crate::rotation::hamiltonian::RotationError),
    /// The eigenvectors do not single out one canonical pair per mode.
    #[error("{what}: the free modes cannot be assigned one-to-one to the pairs (σ,Σ), (ρ,Ρ), (ξ,η)")]
    AmbiguousModes { what: &'static str },
    /// The linearised motion is not elliptic (an eigenvalue has a real part).
    #[error("the equilibrium is not linearly stable: eigenvalue {re:.3e} + {im:.3e} i")]
    NotElliptic { re: f64, im: f64 },
}

/// A circular orbit with uniformly precessing node (inertial frame: Saturn's equator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircularPrecessingOrbit {
    /// Mean motion n = dλ/dt (rad/day).
    pub mean_motion_rad_per_day: f64,
    /// Node rate dΩ/dt (rad/day).
    pub node_rate_rad_per_day: f64,
    /// Inclination I (rad).
    pub inclination_rad: f64,
    /// Orbital radius a (km).
    pub radius_km: f64,
}

impl CircularPrecessingOrbit {
    /// The orbit of mean motion n about an oblate Saturn: a solves n² = (G M♄/a³)(1 + (3/2) J2♄ (R♄/a)²),
    /// the mean motion of a circular equatorial orbit to first order in J2.
    pub fn from_mean_motion(
        mean_motion_rad_per_day: f64,
        node_rate_rad_per_day: f64,
        inclination_rad: f64,
        saturn: &SaturnField,
    ) -> Result<Self, LinearError> {
        if !(mean_motion_rad_per_day.is_finite() && mean_motion_rad_per_day > 0.0) {
            return Err(LinearError::InvalidOrbit {
                parameter: "mean_motion_rad_per_day",
                value: mean_motion_rad_per_day,
                reason: "must be positive",
            });
        }
        let n2 = mean_motion_rad_per_day * mean_motion_rad_per_day;
        let mut a = (saturn.gm_km3_per_day2 / n2).cbrt();
        for _ in 0..100 {
            let ratio = saturn.equatorial_radius_km / a;
            let next = (saturn.gm_km3_per_day2 * (1.0 + 1.5 * saturn.j2 * ratio * ratio) / n2).cbrt();
            let done = (next - a).abs() < 1e-12 * a;
            a = next;
            if done {
                break;
            }
        }
        let orbit = Self {
            mean_motion_rad_per_day,
            node_rate_rad_per_day,
            inclination_rad,
            radius_km: a,
        };
        orbit.validate()?;
        Ok(orbit)
    }

    /// Checks n > 0, a > 0, 0 ≤ I < π/2 and finiteness.
    pub fn validate(&self) -> Result<(), LinearError> {
        let checks = [
            (
                "mean_motion_rad_per_day",
                self.mean_motion_rad_per_day,
                self.mean_motion_rad_per_day > 0.0,
                "must be positive",
            ),
            (
                "node_rate_rad_per_day",
                self.node_rate_rad_per_day,
                true,
                "must be finite",
            ),
            (
                "inclination_rad",
                self.inclination_rad,
                (0.0..PI / 2.0).contains(&self.inclination_rad),
                "must lie in [0, π/2)",
            ),
            (
                "radius_km",
                self.radius_km,
                self.radius_km > 0.0,
                "must be positive",
            ),
        ];
        for (parameter, value, ok, reason) in checks {
            if !(value.is_finite() && ok) {
                return Err(LinearError::InvalidOrbit {
                    parameter,
                    value,
                    reason,
                });
            }
        }
        Ok(())
    }

    /// Rate of the argument of latitude u = λ − Ω (rad/day); 2π over it is the forcing period.
    pub fn argument_of_latitude_rate_rad_per_day(&self) -> f64 {
        self.mean_motion_rad_per_day - self.node_rate_rad_per_day
    }

    /// Unit normal to the orbit in the frame where Ω = 0.
    pub fn normal(&self) -> [f64; 3] {
        [0.0, -self.inclination_rad.sin(), self.inclination_rad.cos()]
    }
}

/// The resonant Hamiltonian K(σ, Σ, ρ, Ρ, ξ_q, η_q; u) = H − nΣ + Ω̇Ρ at argument of latitude u.
///
/// By the symmetry of the problem about e3, K depends on time only through u: it is evaluated
/// in the frame where Ω = 0, so that p = σ + u − π, r = ρ and Saturn is seen from the body in the
/// direction −(cos u, cos I sin u, sin I sin u) at distance a.
pub fn resonant_hamiltonian<T: AdScalar>(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    z: &[T; 6],
    argument_of_latitude_rad: f64,
) -> T {
    let u = argument_of_latitude_rad;
    let (sin_i, cos_i) = orbit.inclination_rad.sin_cos();
    let saturn = crate::rotation::orbit_input::SaturnGeometry {
        direction_inertial: [-u.cos(), -cos_i * u.sin(), -sin_i * u.sin()],
        distance_km: orbit.radius_km,
    };
    let y = [z[0] + (u - PI), z[1], z[2], z[3], z[4], z[5]];
    model.hamiltonian(&y, &saturn) - z[1] * orbit.mean_motion_rad_per_day + z[3] * orbit.node_rate_rad_per_day
}

/// The resonant Hamiltonian averaged over the argument of latitude u (autonomous).
pub fn averaged_resonant_hamiltonian<T: AdScalar>(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    z: &[T; 6],
) -> T {
    let mut sum = T::from(0.0);
    for k in 0..AVERAGING_NODES {
        let u = 2.0 * PI * k as f64 / AVERAGING_NODES as f64;
        sum += resonant_hamiltonian(model, orbit, z, u);
    }
    sum * (1.0 / AVERAGING_NODES as f64)
}

fn to_array<T: Copy>(v: &SVector<T, 6>) -> [T; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// Value, gradient and Hessian of the averaged K.
fn averaged_derivatives(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    z: &[f64; 6],
) -> (f64, Vector6<f64>, Matrix6<f64>) {
    let x = Vector6::from(*z);
    hessian(
        |v: SVector<Dual2SVec64<6>, 6>| averaged_resonant_hamiltonian(model, orbit, &to_array(&v)),
        &x,
    )
}

/// The symplectic matrix of `equ:equhamil` in the order (σ, Σ, ρ, Ρ, ξ_q, η_q): ż = J ∇K.
pub fn symplectic_matrix() -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    for pair in 0..3 {
        j[(2 * pair, 2 * pair + 1)] = 1.0;
        j[(2 * pair + 1, 2 * pair)] = -1.0;
    }
    j
}

/// An equilibrium of the averaged resonant Hamiltonian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResonantEquilibrium {
    /// (σ, Σ, ρ, Ρ, ξ_q, η_q) at the equilibrium.
    pub state: [f64; 6],
    /// Obliquity ε: signed angle from the orbit normal to the angular momentum, positive away
    /// from e3 (the convention of the Cassini-state appendix: angle(e3, L) = I + ε when coplanar).
    pub obliquity_rad: f64,
    /// Angle K between the angular momentum and e3 (rad).
    pub inclination_of_momentum_rad: f64,
    /// Wobble angle J (rad).
    pub wobble_rad: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Max-norm of ∇K at the solution (rad/day).
    pub gradient_norm: f64,
}

/// Signed obliquity of the angular momentum of state z with respect to the orbit normal.
pub fn obliquity_of_state(orbit: &CircularPrecessingOrbit, z: &[f64; 6]) -> f64 {
    let cos_k = (1.0 - z[3] / z[1]).clamp(-1.0, 1.0);
    let sin_k = (1.0 - cos_k * cos_k).max(0.0).sqrt();
    let h = -z[2];
    let s = [sin_k * h.sin(), -sin_k * h.cos(), cos_k];
    let n = orbit.normal();
    // Axis e3 × n, normalised (orbit normal tilted towards −e2, so the axis is +e1 when I > 0).
    let axis = [1.0, 0.0, 0.0];
    let n_cross_s = [
        n[1] * s[2] - n[2] * s[1],
        n[2] * s[0] - n[0] * s[2],
        n[0] * s[1] - n[1] * s[0],
    ];
    let sine = n_cross_s[0] * axis[0] + n_cross_s[1] * axis[1] + n_cross_s[2] * axis[2];
    let cosine = n[0] * s[0] + n[1] * s[1] + n[2] * s[2];
    sine.atan2(cosine)
}

/// Newton's method on ∇K̄ = 0 from the synchronous, zero-wobble state with the angular
/// momentum along the orbit normal (σ = 0, Σ = 1, ρ = 0, Ρ = 1 − cos I). Needs I > 0.
pub fn find_equilibrium(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
) -> Result<ResonantEquilibrium, LinearError> {
    orbit.validate()?;
    if model.saturn.is_none() {
        return Err(LinearError::NoForcing);
    }
    if orbit.inclination_rad <= 0.0 {
        // At I = 0 the equilibrium has K = 0, where the polar pair (ρ, Ρ) is singular.
        return Err(LinearError::InvalidOrbit {
            parameter: "inclination_rad",
            value: orbit.inclination_rad,
            reason: "must be positive: the pair (ρ, Ρ) is singular at the I = 0 equilibrium Ρ = 0",
        });
    }
    let mut z = Vector6::new(0.0, 1.0, 0.0, 1.0 - orbit.inclination_rad.cos(), 0.0, 0.0);
    let max_iterations = 60;
    let mut last_step = f64::INFINITY;
    let mut converged_steps = 0;
    for iteration in 1..=max_iterations {
        let (_, g, h) = averaged_derivatives(model, orbit, &to_array(&z));
        let step = h
            .lu()
            .solve(&g)
            .ok_or(LinearError::Singular { what: "equilibrium" })?;
        // Keep Ρ inside (0, 2Σ): damp a step that would cross Ρ = 0.
        let mut factor = 1.0;
        while z[3] - factor * step[3] <= 0.0 && factor > 1e-6 {
            factor *= 0.5;
        }
        z -= step * factor;
        crate::rotation::andoyer::ModifiedAndoyer::from_array(&to_array(&z))?;
        last_step = step.amax();
        // Quadratic convergence: once the correction is at 1e-13, one more step reaches roundoff.
        if last_step < 1e-13 {
            converged_steps += 1;
        }
        if converged_steps >= 2 {
            let state = to_array(&z);
            let (_, g, _) = averaged_derivatives(model, orbit, &state);
            let p = state[1];
            let q = 0.5 * (state[4] * state[4] + state[5] * state[5]);
            return Ok(ResonantEquilibrium {
                state,
                obliquity_rad: obliquity_of_state(orbit, &state),
                inclination_of_momentum_rad: (1.0 - state[3] / p).clamp(-1.0, 1.0).acos(),
                wobble_rad: (1.0 - q / p).clamp(-1.0, 1.0).acos(),
                iterations: iteration,
                gradient_norm: g.amax(),
            });
        }
    }
    Err(LinearError::NoConvergence {
        what: "equilibrium",
        iterations: max_iterations,
        last_step,
    })
}

/// Free frequencies and periods of the three modes, in the order (u, v, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeModes {
    /// ω_u, ω_v, ω_w (rad/day).
    pub frequencies_rad_per_day: [f64; 3],
    /// T = 2π/ω (days).
    pub periods_days: [f64; 3],
}

impl FreeModes {
    fn from_frequencies(frequencies_rad_per_day: [f64; 3]) -> Self {
        Self {
            frequencies_rad_per_day,
            periods_days: frequencies_rad_per_day.map(|w| 2.0 * PI / w),
        }
    }
}

/// The linear analysis of the averaged resonant Hamiltonian.
#[derive(Debug, Clone, PartialEq)]
pub struct AveragedFreeLibrations {
    /// The equilibrium linearised about.
    pub equilibrium: ResonantEquilibrium,
    /// Eigen-frequencies of J·Hessian, assigned to (u, v, w).
    pub modes: FreeModes,
    /// Frequencies of the three uncoupled 2×2 diagonal blocks (σ,Σ), (ρ,Ρ), (ξ,η), used to
    /// assign the eigenvalues to the modes.
    pub uncoupled_frequencies_rad_per_day: [f64; 3],
    /// `participation[m][b]`: share of pair b (σΣ, ρΡ, ξη) in the eigenvector of mode m (u, v, w).
    pub participation: [[f64; 3]; 3],
    /// Largest |Re λ|/|λ| over the eigenvalues (0 for an elliptic equilibrium, up to roundoff).
    pub max_relative_real_part: f64,
}

/// Equilibrium and free librations of the averaged model.
pub fn averaged_free_librations(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
) -> Result<AveragedFreeLibrations, LinearError> {
    let equilibrium = find_equilibrium(model, orbit)?;
    let (_, _, h) = averaged_derivatives(model, orbit, &equilibrium.state);
    let a = symplectic_matrix() * h;
    let eigenvalues = a.complex_eigenvalues();
    let mut max_relative_real_part = 0.0_f64;
    let mut positive = Vec::new();
    for lambda in eigenvalues.iter() {
        let modulus = lambda.norm();
        max_relative_real_part = max_relative_real_part.max(lambda.re.abs() / modulus);
        if lambda.re.abs() > 1e-6 * modulus {
            return Err(LinearError::NotElliptic {
                re: lambda.re,
                im: lambda.im,
            });
        }
        if lambda.im > 0.0 {
            positive.push(*lambda);
        }
    }
    if positive.len() != 3 {
        return Err(LinearError::NotElliptic { re: 0.0, im: 0.0 });
    }
    let mut uncoupled = [0.0; 3];
    for (block, value) in uncoupled.iter_mut().enumerate() {
        let i = 2 * block;
        let det = a[(i, i)] * a[(i + 1, i + 1)] - a[(i, i + 1)] * a[(i + 1, i)];
        *value = det.max(0.0).sqrt();
    }
    let (owner, participation) =
        modes_by_participation(&a, &positive).ok_or(LinearError::AmbiguousModes {
            what: "averaged model",
        })?;
    let frequencies = owner.map(|k| positive[k].im);
    Ok(AveragedFreeLibrations {
        equilibrium,
        modes: FreeModes::from_frequencies(frequencies),
        uncoupled_frequencies_rad_per_day: uncoupled,
        participation,
        max_relative_real_part,
    })
}

/// Participation of the canonical pairs (σ,Σ), (ρ,Ρ), (ξ_q,η_q) in the eigenvector of `a` for the
/// eigenvalue `lambda` (found by inverse iteration). The weight of a pair is |Im(x̄_q x_p)|, its
/// share of the symplectic form ω(x̄, x); it does not depend on how each pair is scaled, which
/// matters here because Ρ and ρ have very different magnitudes. The weights sum to 1.
pub fn pair_participation(a: &Matrix6<f64>, lambda: Complex<f64>) -> Option<[f64; 3]> {
    let x = eigenvector(a, lambda)?;
    let mut weights = [0.0; 3];
    for (pair, w) in weights.iter_mut().enumerate() {
        *w = (x[2 * pair].conj() * x[2 * pair + 1]).im.abs();
    }
    let total: f64 = weights.iter().sum();
    if total > 0.0 {
        Some(weights.map(|w| w / total))
    } else {
        None
    }
}

/// Unit eigenvector of `a` for the (simple) eigenvalue `lambda`, by inverse iteration.
fn eigenvector(a: &Matrix6<f64>, lambda: Complex<f64>) -> Option<Vector6<Complex<f64>>> {
    let shift = lambda + Complex::new(1e-9 * lambda.norm(), 1e-9 * lambda.norm());
    let m = a.map(|x| Complex::new(x, 0.0)) - Matrix6::<Complex<f64>>::identity() * shift;
    let lu = m.lu();
    let mut x = Vector6::from_fn(|i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3 - 0.05 * i as f64));
    for _ in 0..4 {
        x = lu.solve(&x)?;
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x = x.unscale(norm);
    }
    Some(x)
}

/// The dominant harmonic of a Floquet mode: with x(t) = Φ(t) x0 for the eigenvector x0 of the
/// monodromy matrix (multiplier e^{iθ}), x(t) e^{−iθt/T} is T-periodic; its Fourier coefficient
/// of largest power, summed over the two coordinates of the mode's own canonical pair (each
/// normalised by its total power), fixes the integer k of the frequency (θ + 2πk)/T that a
/// frequency analysis of those coordinates would detect. Returns (|frequency|, power share).
fn dominant_harmonic(
    flow_samples: &[Matrix6<f64>],
    x0: &Vector6<Complex<f64>>,
    theta: f64,
    pair: usize,
    period: f64,
) -> (f64, f64) {
    let n = flow_samples.len();
    let max_k = 8_i32;
    let mut power = vec![0.0; (2 * max_k + 1) as usize];
    for coordinate in [2 * pair, 2 * pair + 1] {
        let samples: Vec<Complex<f64>> = flow_samples
            .iter()
            .enumerate()
            .map(|(j, phi_t)| {
                let value = (phi_t.map(|x| Complex::new(x, 0.0)) * x0)[coordinate];
                value * Complex::from_polar(1.0, -theta * j as f64 / n as f64)
            })
            .collect();
        let total: f64 = samples.iter().map(|c| c.norm_sqr()).sum::<f64>() / n as f64;
        for (slot, k) in (-max_k..=max_k).enumerate() {
            let coefficient: Complex<f64> = samples
                .iter()
                .enumerate()
                .map(|(j, c)| c * Complex::from_polar(1.0, -2.0 * PI * k as f64 * j as f64 / n as f64))
                .sum::<Complex<f64>>()
                / n as f64;
            power[slot] += 0.5 * coefficient.norm_sqr() / total;
        }
    }
    let (slot, share) = power
        .iter()
        .enumerate()
        .fold((0, 0.0), |best, (i, &p)| if p > best.1 { (i, p) } else { best });
    let k = slot as i32 - max_k;
    (((theta + 2.0 * PI * k as f64) / period).abs(), share)
}

/// For three eigenvalues (one per conjugate pair), the mode (0 = u, 1 = v, 2 = w) each belongs
/// to, by largest participation; `None` when that is not a one-to-one assignment.
fn modes_by_participation(
    a: &Matrix6<f64>,
    eigenvalues: &[Complex<f64>],
) -> Option<([usize; 3], [[f64; 3]; 3])> {
    let mut owner = [usize::MAX; 3];
    let mut table = [[0.0; 3]; 3];
    for (k, lambda) in eigenvalues.iter().enumerate() {
        let w = pair_participation(a, *lambda)?;
        let best = (0..3).max_by(|&i, &j| w[i].total_cmp(&w[j]))?;
        if owner[best] != usize::MAX {
            return None;
        }
        owner[best] = k;
        table[best] = w;
    }
    Some((owner, table))
}

/// The Floquet analysis of the exact (u-periodic) resonant Hamiltonian.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetFreeLibrations {
    /// Initial state (u = 0) of the forced periodic orbit.
    pub periodic_orbit_start: [f64; 6],
    /// Peak-to-peak range of the obliquity along the periodic orbit (rad).
    pub obliquity_range_rad: (f64, f64),
    /// Free frequencies: for each mode, the Floquet frequency (θ + 2πk)/T whose harmonic carries
    /// the most power in the mode's own canonical pair (what a frequency analysis would detect).
    pub modes: FreeModes,
    /// Share of the power of the mode's own pair carried by that dominant harmonic.
    pub dominant_harmonic_share: [f64; 3],
    /// For comparison: the representative (±θ + 2πk)/T closest to the averaged frequency.
    pub nearest_to_averaged: FreeModes,
    /// Unit eigenvectors of the monodromy matrix for the modes (u, v, w) (multiplier with Im μ > 0),
    /// order (σ, Σ, ρ, Ρ, ξ_q, η_q) at u = 0.
    pub mode_vectors: [[Complex<f64>; 6]; 3],
    /// Forcing period 2π/(n − Ω̇) (days).
    pub forcing_period_days: f64,
    /// `participation[m][b]`: share of pair b in the monodromy eigenvector of mode m.
    pub participation: [[f64; 3]; 3],
    /// Largest ||μ| − 1| over the multipliers (0 for a linearly stable periodic orbit).
    pub max_multiplier_modulus_defect: f64,
    /// Newton iterations on the return map.
    pub iterations: usize,
    /// The monodromy matrix ∂z(T)/∂z(0) on the periodic orbit, order (σ, Σ, ρ, Ρ, ξ_q, η_q).
    pub monodromy: Matrix6<f64>,
}

/// Integrates ż = J∇K(z, u(t)) together with the variational equations over one forcing period.
fn monodromy(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    z0: &Vector6<f64>,
    steps_per_period: usize,
    mut observe: impl FnMut(&Vector6<f64>, &Matrix6<f64>),
) -> (Vector6<f64>, Matrix6<f64>) {
    let j = symplectic_matrix();
    let u_rate = orbit.argument_of_latitude_rate_rad_per_day();
    let period = 2.0 * PI / u_rate;
    let h = period / steps_per_period as f64;
    let field = |t: f64, z: &Vector6<f64>, phi: &Matrix6<f64>| -> (Vector6<f64>, Matrix6<f64>) {
        let u = u_rate * t;
        let (_, g, hess) = hessian(
            |v: SVector<Dual2SVec64<6>, 6>| resonant_hamiltonian(model, orbit, &to_array(&v), u),
            z,
        );
        (j * g, j * hess * phi)
    };
    let mut z = *z0;
    let mut phi = Matrix6::identity();
    observe(&z, &phi);
    for step in 0..steps_per_period {
        let t = step as f64 * h;
        let (k1, m1) = field(t, &z, &phi);
        let (k2, m2) = field(t + 0.5 * h, &(z + k1 * (0.5 * h)), &(phi + m1 * (0.5 * h)));
        let (k3, m3) = field(t + 0.5 * h, &(z + k2 * (0.5 * h)), &(phi + m2 * (0.5 * h)));
        let (k4, m4) = field(t + h, &(z + k3 * h), &(phi + m3 * h));
        z += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        phi += (m1 + m2 * 2.0 + m3 * 2.0 + m4) * (h / 6.0);
        observe(&z, &phi);
    }
    (z, phi)
}

/// Forced periodic orbit of the exact circular-orbit problem and its Floquet frequencies,
/// integrated by RK4 with `steps_per_period` steps per forcing period.
pub fn floquet_free_librations(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    averaged: &AveragedFreeLibrations,
    steps_per_period: usize,
) -> Result<FloquetFreeLibrations, LinearError> {
    let start = Vector6::from(averaged.equilibrium.state);
    let (z0, iterations) = periodic_orbit_start(model, orbit, start, steps_per_period)?;
    let flow = periodic_orbit_flow(model, orbit, &z0, steps_per_period);
    let phi = flow.monodromy;
    let period = 2.0 * PI / orbit.argument_of_latitude_rate_rad_per_day();
    let multipliers = FloquetMultipliers::of(&phi)?;
    let modes = (0..3)
        .map(|mode| {
            let mu = multipliers.upper[multipliers.owner[mode]];
            let averaged_frequency = averaged.modes.frequencies_rad_per_day[mode];
            floquet_mode(&phi, mu, mode, averaged_frequency, &flow.samples, period)
        })
        .collect::<Result<Vec<FloquetMode>, LinearError>>()?;
    Ok(FloquetFreeLibrations {
        periodic_orbit_start: to_array(&z0),
        obliquity_range_rad: flow.obliquity_range_rad,
        modes: FreeModes::from_frequencies(std::array::from_fn(|m| modes[m].dominant_rad_per_day)),
        dominant_harmonic_share: std::array::from_fn(|m| modes[m].dominant_share),
        nearest_to_averaged: FreeModes::from_frequencies(std::array::from_fn(|m| {
            modes[m].nearest_rad_per_day
        })),
        mode_vectors: std::array::from_fn(|m| modes[m].vector),
        forcing_period_days: period,
        max_multiplier_modulus_defect: multipliers.max_modulus_defect,
        participation: multipliers.participation,
        iterations,
        monodromy: phi,
    })
}

/// The start of the forced periodic orbit, by Newton's method on the return map from `start`
/// (to steps below 1e-12, at most 30 iterations), and the iterations taken.
fn periodic_orbit_start(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    start: Vector6<f64>,
    steps_per_period: usize,
) -> Result<(Vector6<f64>, usize), LinearError> {
    let mut z0 = start;
    let max_iterations = 30;
    let mut last_step = f64::INFINITY;
    for iteration in 1..=max_iterations {
        let (z1, phi) = monodromy(model, orbit, &z0, steps_per_period, |_, _| {});
        let residual = z1 - z0;
        let jac = phi - Matrix6::identity();
        let step = jac.lu().solve(&residual).ok_or(LinearError::Singular {
            what: "periodic orbit",
        })?;
        z0 -= step;
        last_step = step.amax();
        if last_step < 1e-12 {
            return Ok((z0, iteration));
        }
    }
    Err(LinearError::NoConvergence {
        what: "periodic orbit",
        iterations: max_iterations,
        last_step,
    })
}

/// One forcing period along the periodic orbit.
struct PeriodicOrbitFlow {
    /// Φ(T), the monodromy matrix.
    monodromy: Matrix6<f64>,
    /// Φ(t) at the RK4 steps, one period long without repeating its end point.
    samples: Vec<Matrix6<f64>>,
    /// Smallest and largest obliquity along the orbit (rad).
    obliquity_range_rad: (f64, f64),
}

/// The flow and the obliquity range along the periodic orbit starting at `z0`.
fn periodic_orbit_flow(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
    z0: &Vector6<f64>,
    steps_per_period: usize,
) -> PeriodicOrbitFlow {
    let mut obliquity_min = f64::INFINITY;
    let mut obliquity_max = f64::NEG_INFINITY;
    let mut samples: Vec<Matrix6<f64>> = Vec::with_capacity(steps_per_period + 1);
    let (_, phi) = monodromy(model, orbit, z0, steps_per_period, |z, phi_t| {
        samples.push(*phi_t);
        let e = obliquity_of_state(orbit, &to_array(z));
        obliquity_min = obliquity_min.min(e);
        obliquity_max = obliquity_max.max(e);
    });
    samples.truncate(steps_per_period);
    PeriodicOrbitFlow {
        monodromy: phi,
        samples,
        obliquity_range_rad: (obliquity_min, obliquity_max),
    }
}

/// The Floquet multipliers of a monodromy matrix: one per conjugate pair (Im μ > 0), each
/// assigned to a mode by its eigenvector.
struct FloquetMultipliers {
    /// The multipliers with Im μ > 0.
    upper: Vec<Complex<f64>>,
    /// `owner[mode]`: the index in `upper` of the mode's multiplier.
    owner: [usize; 3],
    /// `participation[m][b]`: share of pair b in the eigenvector of mode m.
    participation: [[f64; 3]; 3],
    /// Largest ||μ| − 1| over all the multipliers.
    max_modulus_defect: f64,
}

impl FloquetMultipliers {
    fn of(phi: &Matrix6<f64>) -> Result<Self, LinearError> {
        let multipliers = phi.complex_eigenvalues();
        let max_defect = multipliers
            .iter()
            .fold(0.0_f64, |m, mu| m.max((mu.norm() - 1.0).abs()));
        let upper: Vec<Complex<f64>> = multipliers.iter().filter(|mu| mu.im > 0.0).copied().collect();
        if upper.len() != 3 {
            return Err(LinearError::NotElliptic {
                re: max_defect,
                im: upper.len() as f64,
            });
        }
        let (owner, participation) =
            modes_by_participation(phi, &upper).ok_or(LinearError::AmbiguousModes {
                what: "Floquet multipliers",
            })?;
        Ok(FloquetMultipliers {
            upper,
            owner,
            participation,
            max_modulus_defect: max_defect,
        })
    }
}

/// One Floquet mode: its frequencies and its eigenvector of the monodromy matrix.
struct FloquetMode {
    /// The representative (±θ + 2πk)/T closest to the averaged frequency.
    nearest_rad_per_day: f64,
    /// The frequency of the dominant harmonic in the mode's own pair.
    dominant_rad_per_day: f64,
    /// That harmonic's share of the pair's power.
    dominant_share: f64,
    /// The unit eigenvector, order (σ, Σ, ρ, Ρ, ξ_q, η_q) at u = 0.
    vector: [Complex<f64>; 6],
}

/// Mode `mode` of multiplier `mu` on the monodromy matrix `phi`, over one period of `flow_samples`.
fn floquet_mode(
    phi: &Matrix6<f64>,
    mu: Complex<f64>,
    mode: usize,
    averaged_rad_per_day: f64,
    flow_samples: &[Matrix6<f64>],
    period: f64,
) -> Result<FloquetMode, LinearError> {
    let theta = mu.im.atan2(mu.re);
    let nearest = lift_floquet_angle(theta, averaged_rad_per_day, period);
    let x0 = eigenvector(phi, mu).ok_or(LinearError::AmbiguousModes {
        what: "Floquet eigenvector",
    })?;
    let (frequency, share) = dominant_harmonic(flow_samples, &x0, theta, mode, period);
    Ok(FloquetMode {
        nearest_rad_per_day: nearest,
        dominant_rad_per_day: frequency,
        dominant_share: share,
        vector: [x0[0], x0[1], x0[2], x0[3], x0[4], x0[5]],
    })
}

/// Lifts a Floquet angle θ ∈ (0, π) of a multiplier to the frequency (±θ + 2πk)/T closest to
/// the averaged frequency of the same mode (the multiplier fixes the frequency only modulo 2π/T).
fn lift_floquet_angle(theta: f64, averaged_rad_per_day: f64, period: f64) -> f64 {
    let mut best = f64::NAN;
    let mut best_distance = f64::INFINITY;
    for sign in [1.0, -1.0] {
        for k in -6..=6 {
            let candidate = (sign * theta + 2.0 * PI * k as f64) / period;
            let distance = (candidate - averaged_rad_per_day).abs();
            if candidate > 0.0 && distance < best_distance {
                best_distance = distance;
                best = candidate;
            }
        }
    }
    best
}

/// The precession constant of the model for a synchronous body on a circular orbit of radius a:
/// α = (3/2) ((C − A)/C) (G M♄/a³)(1 + (5/2) J2♄ (R♄/a)²)/n (`equ:alfa2` with the tidal factor of
/// `equ:Htotal` in place of n²), in rad/day.
pub fn model_precession_constant_rad_per_day(
    model: &RotationModel,
    orbit: &CircularPrecessingOrbit,
) -> Result<f64, LinearError> {
    let field = model.saturn.ok_or(LinearError::NoForcing)?;
    let strength = field.tidal_strength_per_day2(orbit.radius_km);
    Ok(1.5 * (1.0 - model.inertia.a_over_c) * strength / orbit.mean_motion_rad_per_day)
}

/// Both analyses for one satellite of the paper, with the frequencies at the edges in rad/y as the
/// paper prints them: mean motion n, node rate Ω̇ (about Saturn's equator) and inclination I; the
/// orbit radius follows from n by [`CircularPrecessingOrbit::from_mean_motion`].
pub fn free_librations_of(
    params: &crate::params::Parameters,
    body: crate::params::Body,
    mean_motion_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
    steps_per_period: usize,
) -> Result<(AveragedFreeLibrations, FloquetFreeLibrations), LinearError> {
    let n = crate::units::rad_per_year_to_rad_per_day(mean_motion_rad_per_year);
    let node_rate = crate::units::rad_per_year_to_rad_per_day(node_rate_rad_per_year);
    let model = RotationModel::from_parameters(params, body, n)?;
    let field = model.saturn.ok_or(LinearError::NoForcing)?;
    let orbit = CircularPrecessingOrbit::from_mean_motion(n, node_rate, inclination_rad, &field)?;
    let averaged = averaged_free_librations(&model, &orbit)?;
    let floquet = floquet_free_librations(&model, &orbit, &averaged, steps_per_period)?;
    Ok((averaged, floquet))
}

/// The free periods (days) of the averaged model alone (no Floquet analysis), for the same
/// orbit as [`free_librations_of`].
pub fn averaged_free_periods_of(
    params: &crate::params::Parameters,
    body: crate::params::Body,
    mean_motion_rad_per_year: f64,
    node_rate_rad_per_year: f64,
    inclination_rad: f64,
) -> Result<[f64; 3], LinearError> {
    let n = crate::units::rad_per_year_to_rad_per_day(mean_motion_rad_per_year);
    let node_rate = crate::units::rad_per_year_to_rad_per_day(node_rate_rad_per_year);
    let model = RotationModel::from_parameters(params, body, n)?;
    let field = model.saturn.ok_or(LinearError::NoForcing)?;
    let orbit = CircularPrecessingOrbit::from_mean_motion(n, node_rate, inclination_rad, &field)?;
    Ok(averaged_free_librations(&model, &orbit)?.modes.periods_days)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Body, Parameters};

    const DAYS_PER_YEAR: f64 = crate::units::DAYS_PER_JULIAN_YEAR;

    fn setup(body: Body, inclination: f64, saturn_j2: bool) -> (RotationModel, CircularPrecessingOrbit) {
        let params = Parameters::paper_default().unwrap();
        let n = 3304.0143 / DAYS_PER_YEAR;
        let mut model = RotationModel::from_parameters(&params, body, n).unwrap();
        if !saturn_j2 {
            model.saturn.as_mut().unwrap().j2 = 0.0;
        }
        let orbit = CircularPrecessingOrbit::from_mean_motion(
            n,
            -13.04 / DAYS_PER_YEAR,
            inclination,
            &model.saturn.unwrap(),
        )
        .unwrap();
        (model, orbit)
    }

    /// 2π/ω_u of `equ:omegu`, with n² replaced by the tidal strength G M♄ f/a³ of the model
    /// (f = 1 + (5/2) J2♄ (R♄/a)²); equal to `equ:omegu` itself when J2♄ = 0 and a³ = G M♄/n².
    fn analytic_t_u_days(model: &RotationModel, orbit: &CircularPrecessingOrbit) -> f64 {
        let strength = model.saturn.unwrap().tidal_strength_per_day2(orbit.radius_km);
        2.0 * PI / (strength.sqrt() * (3.0 * (model.inertia.b_over_c - model.inertia.a_over_c)).sqrt())
    }

    #[test]
    fn zero_inclination_and_torque_free_models_are_errors() {
        let (model, orbit) = setup(Body::Janus, 0.0, true);
        let err = find_equilibrium(&model, &orbit).unwrap_err();
        assert!(matches!(
            err,
            LinearError::InvalidOrbit {
                parameter: "inclination_rad",
                ..
            }
        ));
        let (mut model, orbit) = setup(Body::Janus, 1e-3, true);
        model.saturn = None;
        assert_eq!(
            find_equilibrium(&model, &orbit).unwrap_err(),
            LinearError::NoForcing
        );
    }

    #[test]
    fn t_u_tends_to_equ_omegu_at_zero_inclination() {
        let mut previous = f64::NAN;
        for inclination in [4e-3, 2e-3, 1e-3] {
            let (model, orbit) = setup(Body::Janus, inclination, false);
            let lin = averaged_free_librations(&model, &orbit).unwrap();
            let n = orbit.mean_motion_rad_per_day;
            let omegu_days =
                2.0 * PI / (n * (3.0 * (model.inertia.b_over_c - model.inertia.a_over_c)).sqrt());
            // With J2♄ = 0 the orbit radius obeys a³ = GM/n², so the tidal strength is n².
            assert!((analytic_t_u_days(&model, &orbit) / omegu_days - 1.0).abs() < 1e-14);
            let deviation = (lin.modes.periods_days[0] / omegu_days - 1.0).abs();
            assert!(
                deviation < inclination * inclination,
                "I = {inclination}: deviation {deviation:e}"
            );
            if previous.is_finite() {
                // The coupling to the tilt enters at order I²: halving I divides the deviation by 4.
                let ratio = previous / deviation;
                assert!((ratio - 4.0).abs() < 0.1, "I = {inclination}: ratio {ratio}");
            }
            previous = deviation;
        }
        // With Saturn's J2 the limit is the same formula with the model's tidal strength.
        for inclination in [2e-3, 1e-3] {
            let (model, orbit) = setup(Body::Epimetheus, inclination, true);
            let lin = averaged_free_librations(&model, &orbit).unwrap();
            let deviation = (lin.modes.periods_days[0] / analytic_t_u_days(&model, &orbit) - 1.0).abs();
            assert!(
                deviation < inclination * inclination,
                "I = {inclination}: deviation {deviation:e}"
            );
        }
    }

    #[test]
    fn equilibrium_is_cassini_state_1_and_t_v_follows_equ_tv() {
        for body in Body::BOTH {
            for saturn_j2 in [false, true] {
                for inclination in [6e-3, 3e-3, 1e-3] {
                    let (model, orbit) = setup(body, inclination, saturn_j2);
                    let lin = averaged_free_librations(&model, &orbit).unwrap();
                    let eq = lin.equilibrium;
                    // Synchronous, long axis towards Saturn, coplanar with the orbit normal and e3, no wobble.
                    assert!(eq.state[0].abs() < 1e-12 && eq.state[2].abs() < 1e-12 && eq.wobble_rad < 1e-12);
                    assert!(eq.gradient_norm < 1e-13);
                    let alpha = model_precession_constant_rad_per_day(&model, &orbit).unwrap();
                    // Cassini state 1, the labelled root of equ:csavant of crate::analytic::cassini.
                    let ratio = alpha / orbit.node_rate_rad_per_day;
                    let cassini = crate::analytic::cassini::cassini_states(ratio, inclination)
                        .unwrap()
                        .state1_rad
                        .unwrap();
                    let relative = (eq.obliquity_rad / cassini - 1.0).abs();
                    // equ:csavant neglects terms of relative order K² ~ I².
                    assert!(
                        relative < inclination * inclination,
                        "{body:?} I = {inclination}: {relative:e}"
                    );
                    // equ:tv: ω_v = α + Ω̇ cos I.
                    let t_v = 2.0 * PI / (alpha + orbit.node_rate_rad_per_day * inclination.cos());
                    let relative_v = (lin.modes.periods_days[1] / t_v - 1.0).abs();
                    assert!(
                        relative_v < inclination * inclination,
                        "{body:?} I = {inclination}: T_v {relative_v:e}"
                    );
                    assert!(lin.max_relative_real_part < 1e-9);
                }
            }
        }
    }

    #[test]
    fn floquet_frequencies_converge_with_the_step_and_multipliers_are_unimodular() {
        let (model, orbit) = setup(Body::Janus, 3e-3, true);
        let lin = averaged_free_librations(&model, &orbit).unwrap();
        let coarse = floquet_free_librations(&model, &orbit, &lin, 500).unwrap();
        let fine = floquet_free_librations(&model, &orbit, &lin, 1000).unwrap();
        for m in 0..3 {
            // RK4: error ∝ h⁴, so the coarse error is ≈ 16/15 of the difference; require it tiny.
            let difference = (coarse.modes.periods_days[m] / fine.modes.periods_days[m] - 1.0).abs();
            assert!(difference < 1e-8, "mode {m}: {difference:e}");
        }
        // A Hamiltonian flow has a symplectic monodromy matrix: stable multipliers lie on |μ| = 1.
        assert!(fine.max_multiplier_modulus_defect < 1e-9);
        // The modes are dominated by their own canonical pair.
        for m in 0..3 {
            assert!(fine.participation[m][m] > 0.9);
        }
        // T_u is hardly changed by the u-dependence (σ is not modulated at first order)...
        assert!((fine.modes.periods_days[0] / lin.modes.periods_days[0] - 1.0).abs() < 1e-6);
    }
}
