//! The output variables of a rotation run (section "The output variables" of the paper),
//! computed from a state (p, P, r, R, ξ_q, η_q) and the body's orbit at the same time:
//!
//! * the long axis f1 in the inertial frame (`equ:f1`, via the `equ:passage` matrix);
//! * the orbit normal n = x × v/|x × v| (`equ:vecnorm`) and the along-track direction
//!   t = n × x/|n × x| (`equ:vectang`);
//! * the tidal longitudinal libration ψ (`equ:psicross`) and the latitudinal libration η
//!   (`equ:etacross`). The paper writes them as the dot products t·f1 and n·f1, i.e. the sines of
//!   the angles. Here they are returned as angles: ψ = atan2(t·f1, −x̂·f1), the angle in the
//!   orbit plane between the sub-Saturn direction −x̂ and the projection of f1, with the sign of
//!   t·f1 (positive when the sub-Saturn end of the axis is displaced along the motion; on an
//!   equatorial orbit ψ = −(p − λ − π), λ the body's longitude), and η = asin(n·f1), the
//!   latitude of f1 above the orbit plane. For the
//!   few-degree librations of the paper these differ from the dot products by O(angle³/6); the
//!   dot products are kept in [`OutputSample`] as well. Of the two ends of the long axis, the one
//!   facing Saturn is used;
//! * the obliquity ε, the angle between the angular momentum and the orbit normal;
//! * the polar motion Q1, Q2 (`equ:Q1`, `equ:Q2`), multiplied by the polar radius, in metres;
//! * the physical libration γ: the inertial longitude of the long axis minus a straight line
//!   (mean spin) fitted by least squares on a given span ([`physical_libration_on_span`]).

use crate::params::Satellite;
use crate::rotation::andoyer::{
    angular_momentum_inertial, long_axis_inertial, AndoyerError, ModifiedAndoyer,
};
use crate::rotation::orbit_input::{BodyOrbitState, OrbitInput, OrbitInputError};

/// Errors of the output computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OutputError {
    /// The state is not a valid set of modified Andoyer variables.
    #[error("output variables: invalid rotation state at t = {time_days} d: {source}")]
    State { time_days: f64, source: AndoyerError },
    /// The orbit input failed.
    #[error("output variables: orbit input: {0}")]
    Orbit(#[from] OrbitInputError),
    /// Position and velocity are parallel or zero: no orbit plane.
    #[error("output variables: degenerate orbit state at t = {time_days} d (|x × v| = 0)")]
    DegenerateOrbit { time_days: f64 },
    /// Two series that must match have different lengths.
    #[error("output variables: `{what}` has {found} entries, expected {expected}")]
    LengthMismatch {
        what: &'static str,
        found: usize,
        expected: usize,
    },
    /// A span contains too few samples for a fit.
    #[error(
        "output variables: span [{start_days}, {end_days}] d holds {found} samples, at least 2 are needed"
    )]
    SpanTooShort {
        start_days: f64,
        end_days: f64,
        found: usize,
    },
    /// A polar-motion parameter is invalid.
    #[error("output variables: parameter `{parameter}` = {value} is invalid: {reason}")]
    InvalidParameter {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// The constants of `equ:Q1` and `equ:Q2` for one satellite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarMotionScale {
    /// 1 + (J2 + 2 C22)/C (C in units of M R²).
    pub factor_q1: f64,
    /// 1 + (J2 − 2 C22)/C.
    pub factor_q2: f64,
    /// Polar radius (km) by which the unit-vector components are multiplied.
    pub polar_radius_km: f64,
}

impl PolarMotionScale {
    /// From the satellite's J2, C22, C/MR² and polar radius (`tab:param` and the text after `equ:Q2`).
    pub fn from_satellite(satellite: &Satellite) -> Result<Self, OutputError> {
        let c = satellite.c_over_mr2;
        if !(c.is_finite() && c > 0.0) {
            return Err(OutputError::InvalidParameter {
                parameter: "c_over_mr2",
                value: c,
                reason: "must be positive",
            });
        }
        let radius = satellite.polar_radius_km;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(OutputError::InvalidParameter {
                parameter: "polar_radius_km",
                value: radius,
                reason: "must be positive",
            });
        }
        Ok(Self {
            factor_q1: 1.0 + (satellite.j2 + 2.0 * satellite.c22) / c,
            factor_q2: 1.0 + (satellite.j2 - 2.0 * satellite.c22) / c,
            polar_radius_km: radius,
        })
    }
}

/// The output variables at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSample {
    /// Time (days from J2000).
    pub time_days: f64,
    /// Tidal longitudinal libration ψ as an angle (rad), see the module notes.
    pub tidal_libration_rad: f64,
    /// Latitudinal libration η = asin(n·f1) (rad).
    pub latitudinal_libration_rad: f64,
    /// The dot product t·f1 of `equ:psicross` (sub-Saturn end of the axis).
    pub tidal_libration_dot: f64,
    /// The dot product n·f1 of `equ:etacross`.
    pub latitudinal_libration_dot: f64,
    /// Obliquity ε: angle between the angular momentum and the orbit normal (rad).
    pub obliquity_rad: f64,
    /// Q1 of `equ:Q1` times the polar radius (m).
    pub polar_motion_q1_m: f64,
    /// Q2 of `equ:Q2` times the polar radius (m).
    pub polar_motion_q2_m: f64,
    /// Inertial longitude of the long axis f1, atan2(f1_y, f1_x) in (−π, π] (rad).
    pub long_axis_longitude_rad: f64,
    /// Wobble angle J (rad).
    pub wobble_rad: f64,
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn scaled(a: &[f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Unit normal `equ:vecnorm` and unit along-track vector `equ:vectang` of an orbit state.
pub fn orbit_frame(orbit: &BodyOrbitState, time_days: f64) -> Result<([f64; 3], [f64; 3]), OutputError> {
    let h = cross(&orbit.position_km, &orbit.velocity_km_per_day);
    let h_norm = norm(&h);
    if !(h_norm.is_finite() && h_norm > 0.0) {
        return Err(OutputError::DegenerateOrbit { time_days });
    }
    let normal = scaled(&h, 1.0 / h_norm);
    let t = cross(&normal, &orbit.position_km);
    let t_norm = norm(&t);
    if !(t_norm.is_finite() && t_norm > 0.0) {
        return Err(OutputError::DegenerateOrbit { time_days });
    }
    Ok((normal, scaled(&t, 1.0 / t_norm)))
}

/// The output variables of the state `state` (order p, P, r, R, ξ_q, η_q) at `time_days`,
/// with the body's orbit state at that time.
pub fn output_sample(
    time_days: f64,
    state: &[f64; 6],
    orbit: &BodyOrbitState,
    polar: &PolarMotionScale,
) -> Result<OutputSample, OutputError> {
    let andoyer =
        ModifiedAndoyer::from_array(state).map_err(|source| OutputError::State { time_days, source })?;
    let (normal, along_track) = orbit_frame(orbit, time_days)?;
    let distance = norm(&orbit.position_km);
    let towards_saturn = scaled(&orbit.position_km, -1.0 / distance);
    let mut f1 = long_axis_inertial(&andoyer);
    if dot(&f1, &towards_saturn) < 0.0 {
        f1 = scaled(&f1, -1.0);
    }
    let along = dot(&along_track, &f1);
    let radial = dot(&towards_saturn, &f1);
    let out_of_plane = dot(&normal, &f1);
    let momentum = angular_momentum_inertial(&andoyer);
    let obliquity_rad = norm(&cross(&momentum, &normal)).atan2(dot(&momentum, &normal));
    let classical = andoyer
        .to_classical()
        .map_err(|source| OutputError::State { time_days, source })?;
    // sin J from 1 − cos J = Q/P without the cancellation of acos near J = 0.
    let one_minus_cos_j = andoyer.wobble_momentum() / andoyer.p_momentum;
    let sin_j = (one_minus_cos_j * (2.0 - one_minus_cos_j)).max(0.0).sqrt();
    let wobble = sin_j.atan2(1.0 - one_minus_cos_j);
    let (sin_l, cos_l) = classical.l_rad.sin_cos();
    let metres = polar.polar_radius_km * 1000.0;
    let long_axis = long_axis_inertial(&andoyer);
    Ok(OutputSample {
        time_days,
        tidal_libration_rad: along.atan2(radial),
        latitudinal_libration_rad: out_of_plane.clamp(-1.0, 1.0).asin(),
        tidal_libration_dot: along,
        latitudinal_libration_dot: out_of_plane,
        obliquity_rad,
        polar_motion_q1_m: sin_j * sin_l * polar.factor_q1 * metres,
        polar_motion_q2_m: sin_j * cos_l * polar.factor_q2 * metres,
        long_axis_longitude_rad: long_axis[1].atan2(long_axis[0]),
        wobble_rad: wobble,
    })
}

/// The output variables along a sampled run.
pub fn output_series<O: OrbitInput>(
    times_days: &[f64],
    states: &[[f64; 6]],
    orbit: &O,
    polar: &PolarMotionScale,
) -> Result<Vec<OutputSample>, OutputError> {
    if times_days.len() != states.len() {
        return Err(OutputError::LengthMismatch {
            what: "states",
            found: states.len(),
            expected: times_days.len(),
        });
    }
    times_days
        .iter()
        .zip(states)
        .map(|(&t, y)| output_sample(t, y, &orbit.body_state(t)?, polar))
        .collect()
}

/// Removes the 2π jumps of a sampled angle (each step is brought into (−π, π]).
pub fn unwrap_angles(angles_rad: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(angles_rad.len());
    let mut offset = 0.0;
    let mut previous: Option<f64> = None;
    for &a in angles_rad {
        if let Some(p) = previous {
            let jump = crate::units::wrap_pi(a + offset - p);
            offset = p + jump - a;
        }
        let value = a + offset;
        out.push(value);
        previous = Some(value);
    }
    out
}

/// A straight line θ(t) = value_at_epoch + slope (t − epoch) fitted to an angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearFit {
    /// Slope (rad/day).
    pub slope_rad_per_day: f64,
    /// Value at the epoch (rad).
    pub value_at_epoch_rad: f64,
    /// Epoch of the fit: the mean of the sample times (days).
    pub epoch_days: f64,
}

impl LinearFit {
    /// The slope in rad per Julian year.
    pub fn slope_rad_per_year(&self) -> f64 {
        crate::units::rad_per_day_to_rad_per_year(self.slope_rad_per_day)
    }

    /// Value of the line at `time_days`.
    pub fn at(&self, time_days: f64) -> f64 {
        self.value_at_epoch_rad + self.slope_rad_per_day * (time_days - self.epoch_days)
    }
}

/// Least-squares straight line through (t_i, θ_i) (θ already unwrapped), in the centred form of
/// [`crate::numerics::fit::centred_line`].
pub fn fit_line(times_days: &[f64], values_rad: &[f64]) -> Result<LinearFit, OutputError> {
    if times_days.len() != values_rad.len() {
        return Err(OutputError::LengthMismatch {
            what: "values_rad",
            found: values_rad.len(),
            expected: times_days.len(),
        });
    }
    let count = times_days.len();
    if count < 2 {
        let start = times_days.first().copied().unwrap_or(f64::NAN);
        return Err(OutputError::SpanTooShort {
            start_days: start,
            end_days: start,
            found: count,
        });
    }
    let line = crate::numerics::fit::centred_line(times_days, values_rad);
    if line.sum_squared_deviations_t <= 0.0 {
        return Err(OutputError::SpanTooShort {
            start_days: times_days[0],
            end_days: times_days[count - 1],
            found: count,
        });
    }
    Ok(LinearFit {
        slope_rad_per_day: line.slope,
        value_at_epoch_rad: line.mean_y,
        epoch_days: line.mean_t,
    })
}

/// Physical libration on a span: the samples of `series` with start ≤ t ≤ end, the line fitted
/// there to the unwrapped long-axis longitude (the mean spin), and γ = longitude − line.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalLibration {
    /// Sample times (days).
    pub times_days: Vec<f64>,
    /// γ (rad).
    pub libration_rad: Vec<f64>,
    /// The fitted mean spin.
    pub mean_spin: LinearFit,
}

/// γ on [start_days, end_days] with the mean spin fitted on that span.
pub fn physical_libration_on_span(
    series: &[OutputSample],
    start_days: f64,
    end_days: f64,
) -> Result<PhysicalLibration, OutputError> {
    let inside: Vec<&OutputSample> = series
        .iter()
        .filter(|s| s.time_days >= start_days && s.time_days <= end_days)
        .collect();
    if inside.len() < 2 {
        return Err(OutputError::SpanTooShort {
            start_days,
            end_days,
            found: inside.len(),
        });
    }
    let times: Vec<f64> = inside.iter().map(|s| s.time_days).collect();
    let longitudes = unwrap_angles(
        &inside
            .iter()
            .map(|s| s.long_axis_longitude_rad)
            .collect::<Vec<_>>(),
    );
    let mean_spin = fit_line(&times, &longitudes)?;
    let libration_rad = times
        .iter()
        .zip(&longitudes)
        .map(|(&t, &theta)| theta - mean_spin.at(t))
        .collect();
    Ok(PhysicalLibration {
        times_days: times,
        libration_rad,
        mean_spin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Body, Parameters};
    use crate::rotation::andoyer::AndoyerVariables;

    fn circular_orbit_state(longitude: f64) -> BodyOrbitState {
        let a = 150_000.0;
        let v = 1.3e6;
        BodyOrbitState {
            position_km: [a * longitude.cos(), a * longitude.sin(), 0.0],
            velocity_km_per_day: [-v * longitude.sin(), v * longitude.cos(), 0.0],
        }
    }

    fn polar() -> PolarMotionScale {
        PolarMotionScale::from_satellite(Parameters::paper_default().unwrap().satellite(Body::Janus)).unwrap()
    }

    #[test]
    fn a_tilted_long_axis_gives_the_constructed_angles() {
        // Equatorial orbit, zero wobble, tiny K: f1 at longitude p. The body is at longitude λ, so
        // Saturn is at λ + π; f1 = −(x̂ cos δ + t sin δ) with δ = p − λ − π, hence ψ = −δ.
        let lambda = 0.7;
        for offset in [-0.2, 0.05, 0.3] {
            let andoyer = AndoyerVariables::from_angles(
                0.0,
                lambda + std::f64::consts::PI + offset,
                0.0,
                1.0,
                0.0,
                1e-9,
            )
            .unwrap();
            let y = andoyer.to_modified().unwrap().to_array();
            let s = output_sample(0.0, &y, &circular_orbit_state(lambda), &polar()).unwrap();
            assert!(
                (s.tidal_libration_rad + offset).abs() < 1e-8,
                "{} vs {offset}",
                s.tidal_libration_rad
            );
            assert!((s.tidal_libration_dot + offset.sin()).abs() < 1e-8);
            assert!(s.latitudinal_libration_rad.abs() < 1e-8);
            assert!(s.obliquity_rad < 1e-8 && s.polar_motion_q1_m.abs() < 1e-9);
        }
        // An obliquity K with node h = 0 tilts the angular momentum towards −e2 by K.
        let k = 0.01;
        let y = AndoyerVariables::from_angles(0.0, 0.0, 0.0, 1.0, 0.0, k)
            .unwrap()
            .to_modified()
            .unwrap()
            .to_array();
        let s = output_sample(0.0, &y, &circular_orbit_state(0.0), &polar()).unwrap();
        assert!((s.obliquity_rad - k).abs() < 1e-14);
    }

    #[test]
    fn polar_motion_is_the_scaled_wobble() {
        // J = 1e-3: the construction G(1 − cos J) keeps ~1e-10 relative accuracy on sin J.
        let j = 1e-3;
        let l = 0.4;
        let y = AndoyerVariables::from_angles(l, 0.1, 0.0, 1.0, j, 0.01)
            .unwrap()
            .to_modified()
            .unwrap()
            .to_array();
        let scale = polar();
        let s = output_sample(0.0, &y, &circular_orbit_state(0.0), &scale).unwrap();
        let metres = scale.polar_radius_km * 1000.0;
        assert!(
            (s.polar_motion_q1_m - j.sin() * l.sin() * scale.factor_q1 * metres).abs() < 1e-9 * metres * j
        );
        assert!(
            (s.polar_motion_q2_m - j.sin() * l.cos() * scale.factor_q2 * metres).abs() < 1e-9 * metres * j
        );
        // (J2 + 2 C22)/C = (C − A)/C when J2 and C22 follow from the moments.
        let sat = Parameters::paper_default()
            .unwrap()
            .satellite(Body::Janus)
            .clone();
        let c = sat.c_over_mr2;
        assert!(
            ((sat.j2_from_moments() + 2.0 * sat.c22_from_moments()) / c - sat.c_minus_a_over_c()).abs()
                < 1e-15
        );
    }

    #[test]
    fn unwrap_and_fit_recover_a_line() {
        let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let true_slope = 9.05;
        let wrapped: Vec<f64> = times
            .iter()
            .map(|t| crate::units::wrap_pi(0.3 + true_slope * t + 0.01 * (2.0 * t).sin()))
            .collect();
        let unwrapped = unwrap_angles(&wrapped);
        let fit = fit_line(&times, &unwrapped).unwrap();
        assert!((fit.slope_rad_per_day - true_slope).abs() < 1e-3);
        assert!(matches!(
            fit_line(&times[..1], &unwrapped[..1]),
            Err(OutputError::SpanTooShort { .. })
        ));
    }
}
