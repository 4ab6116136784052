//! The orbital input of the rotation model: where Saturn is, seen from the satellite.
//!
//! The Hamiltonian `equ:Htotal` needs, at each time, the unit vector from the body to
//! Saturn in the inertial frame (mean Saturnian equator of J2000) and the distance d♄;
//! the output variables (`equ:vecnorm`, `equ:vectang`) need the body's position and
//! velocity about Saturn. [`OrbitInput`] provides both; it is fallible because a
//! tabulated ephemeris only covers a time span.
//!
//! [`KeplerianPrecessingOrbit`] is an analytic input: a Keplerian ellipse whose node and
//! pericentre precess uniformly. It serves the tests and the analytic checks; the
//! spline-interpolated ephemeris implements the same trait elsewhere.
//!
//! Time unit: days from J2000 (TDB); lengths in km; velocities in km/day.

use crate::rotation::andoyer::{mat_mul, mat_vec, r1, r3};

/// Errors of an orbit input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrbitInputError {
    /// The requested time lies outside the span covered by the input.
    #[error("time {t_days} d is outside the orbit input span [{start_days}, {end_days}] d")]
    OutsideSpan {
        t_days: f64,
        start_days: f64,
        end_days: f64,
    },
    /// An orbital element is invalid.
    #[error("orbital element `{element}` = {value} is invalid: {reason}")]
    InvalidElement {
        element: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The solution of Kepler's equation did not converge.
    #[error("Kepler's equation did not converge at t = {t_days} d (mean anomaly {mean_anomaly_rad} rad, e = {eccentricity})")]
    KeplerNoConvergence {
        t_days: f64,
        mean_anomaly_rad: f64,
        eccentricity: f64,
    },
}

/// Position and velocity of the satellite relative to Saturn, inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyOrbitState {
    /// Position of the body relative to Saturn (km).
    pub position_km: [f64; 3],
    /// Velocity of the body relative to Saturn (km/day).
    pub velocity_km_per_day: [f64; 3],
}

/// Saturn as seen from the body: the quantities `equ:Htotal` depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturnGeometry {
    /// Unit vector from the body's centre of mass to Saturn's, inertial frame.
    pub direction_inertial: [f64; 3],
    /// Distance d♄ between the two centres (km).
    pub distance_km: f64,
}

/// A source of the satellite's orbit about Saturn.
pub trait OrbitInput {
    /// The time span [start, end] covered, in days from J2000.
    fn span_days(&self) -> (f64, f64);

    /// Position and velocity of the body relative to Saturn at `t_days`.
    fn body_state(&self, t_days: f64) -> Result<BodyOrbitState, OrbitInputError>;

    /// Direction and distance of Saturn from the body at `t_days`.
    fn saturn_geometry(&self, t_days: f64) -> Result<SaturnGeometry, OrbitInputError> {
        let state = self.body_state(t_days)?;
        Ok(saturn_geometry_from_position(&state.position_km))
    }

    /// Checks that `t_days` lies in the span.
    fn check_time(&self, t_days: f64) -> Result<(), OrbitInputError> {
        let (start_days, end_days) = self.span_days();
        if t_days.is_finite() && t_days >= start_days && t_days <= end_days {
            Ok(())
        } else {
            Err(OrbitInputError::OutsideSpan {
                t_days,
                start_days,
                end_days,
            })
        }
    }
}

/// A borrowed orbit input is an orbit input: many runs (the samples of the uncertainty study)
/// can share one large spline without copying it.
impl<T: OrbitInput + ?Sized> OrbitInput for &T {
    fn span_days(&self) -> (f64, f64) {
        (**self).span_days()
    }
    fn body_state(&self, t_days: f64) -> Result<BodyOrbitState, OrbitInputError> {
        (**self).body_state(t_days)
    }
    fn saturn_geometry(&self, t_days: f64) -> Result<SaturnGeometry, OrbitInputError> {
        (**self).saturn_geometry(t_days)
    }
    fn check_time(&self, t_days: f64) -> Result<(), OrbitInputError> {
        (**self).check_time(t_days)
    }
}

/// Saturn's direction and distance from the body's position relative to Saturn.
pub fn saturn_geometry_from_position(position_km: &[f64; 3]) -> SaturnGeometry {
    let d = norm(position_km);
    SaturnGeometry {
        direction_inertial: [-position_km[0] / d, -position_km[1] / d, -position_km[2] / d],
        distance_km: d,
    }
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A Keplerian ellipse with uniformly precessing node and pericentre.
///
/// The mean longitude λ = λ0 + n (t − t0) advances at the mean motion n; the node
/// Ω = Ω0 + Ω̇ (t − t0) and the longitude of pericentre ϖ = ϖ0 + ϖ̇ (t − t0) drift
/// uniformly; the inclination I and eccentricity e are fixed. The mean anomaly is
/// λ − ϖ, the argument of pericentre ϖ − Ω. The position is
/// R3(Ω) R1(I) R3(ϖ − Ω) (a(cos E − e), a√(1−e²) sin E, 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerianPrecessingOrbit {
    /// Semi-major axis a (km).
    pub semi_major_axis_km: f64,
    /// Eccentricity e ∈ [0, 1).
    pub eccentricity: f64,
    /// Inclination I on the inertial (e1, e2) plane (rad).
    pub inclination_rad: f64,
    /// Mean motion n = dλ/dt (rad/day).
    pub mean_motion_rad_per_day: f64,
    /// Mean longitude at the epoch (rad).
    pub mean_longitude_at_epoch_rad: f64,
    /// Longitude of the ascending node at the epoch (rad).
    pub node_at_epoch_rad: f64,
    /// Node rate dΩ/dt (rad/day).
    pub node_rate_rad_per_day: f64,
    /// Longitude of pericentre at the epoch (rad).
    pub pericentre_at_epoch_rad: f64,
    /// Pericentre rate dϖ/dt (rad/day).
    pub pericentre_rate_rad_per_day: f64,
    /// Epoch t0 (days from J2000).
    pub epoch_days: f64,
    /// Span covered (days from J2000).
    pub span_days: (f64, f64),
}

impl KeplerianPrecessingOrbit {
    /// Checks the elements (a > 0, 0 ≤ e < 1, everything finite, non-empty span).
    pub fn validate(&self) -> Result<(), OrbitInputError> {
        let elements = [
            ("semi_major_axis_km", self.semi_major_axis_km),
            ("eccentricity", self.eccentricity),
            ("inclination_rad", self.inclination_rad),
            ("mean_motion_rad_per_day", self.mean_motion_rad_per_day),
            ("mean_longitude_at_epoch_rad", self.mean_longitude_at_epoch_rad),
            ("node_at_epoch_rad", self.node_at_epoch_rad),
            ("node_rate_rad_per_day", self.node_rate_rad_per_day),
            ("pericentre_at_epoch_rad", self.pericentre_at_epoch_rad),
            ("pericentre_rate_rad_per_day", self.pericentre_rate_rad_per_day),
            ("epoch_days", self.epoch_days),
            ("span_days.0", self.span_days.0),
            ("span_days.1", self.span_days.1),
        ];
        for (element, value) in elements {
            if !value.is_finite() {
                return Err(OrbitInputError::InvalidElement {
                    element,
                    value,
                    reason: "not finite",
                });
            }
        }
        if self.semi_major_axis_km <= 0.0 {
            return Err(OrbitInputError::InvalidElement {
                element: "semi_major_axis_km",
                value: self.semi_major_axis_km,
                reason: "must be positive",
            });
        }
        if !(0.0..1.0).contains(&self.eccentricity) {
            return Err(OrbitInputError::InvalidElement {
                element: "eccentricity",
                value: self.eccentricity,
                reason: "must lie in [0, 1)",
            });
        }
        if self.span_days.1 < self.span_days.0 {
            return Err(OrbitInputError::InvalidElement {
                element: "span_days.1",
                value: self.span_days.1,
                reason: "span end precedes its start",
            });
        }
        Ok(())
    }

    /// The mean longitude, node and pericentre longitude at `t_days` (rad).
    pub fn angles_at(&self, t_days: f64) -> (f64, f64, f64) {
        let dt = t_days - self.epoch_days;
        (
            self.mean_longitude_at_epoch_rad + self.mean_motion_rad_per_day * dt,
            self.node_at_epoch_rad + self.node_rate_rad_per_day * dt,
            self.pericentre_at_epoch_rad + self.pericentre_rate_rad_per_day * dt,
        )
    }

    /// Solves Kepler's equation E − e sin E = M by Newton's method.
    fn eccentric_anomaly(&self, t_days: f64, mean_anomaly_rad: f64) -> Result<f64, OrbitInputError> {
        let e = self.eccentricity;
        let m = crate::units::wrap_pi(mean_anomaly_rad);
        let mut big_e = if e < 0.8 {
            m
        } else {
            std::f64::consts::PI.copysign(m)
        };
        for _ in 0..50 {
            let f = big_e - e * big_e.sin() - m;
            let step = f / (1.0 - e * big_e.cos());
            big_e -= step;
            if step.abs() < 1e-15 {
                return Ok(big_e + (mean_anomaly_rad - m));
            }
        }
        Err(OrbitInputError::KeplerNoConvergence {
            t_days,
            mean_anomaly_rad,
            eccentricity: e,
        })
    }
}

impl OrbitInput for KeplerianPrecessingOrbit {
    fn span_days(&self) -> (f64, f64) {
        self.span_days
    }

    fn body_state(&self, t_days: f64) -> Result<BodyOrbitState, OrbitInputError> {
        self.validate()?;
        self.check_time(t_days)?;
        let (lambda, node, pericentre) = self.angles_at(t_days);
        let a = self.semi_major_axis_km;
        let e = self.eccentricity;
        let big_e = self.eccentric_anomaly(t_days, lambda - pericentre)?;
        let (sin_e, cos_e) = big_e.sin_cos();
        let root = (1.0 - e * e).sqrt();
        let in_plane = [a * (cos_e - e), a * root * sin_e, 0.0];
        // dE/dt from Kepler's equation, with dM/dt = n − dϖ/dt.
        let mean_anomaly_rate = self.mean_motion_rad_per_day - self.pericentre_rate_rad_per_day;
        let e_rate = mean_anomaly_rate / (1.0 - e * cos_e);
        let in_plane_velocity = [-a * sin_e * e_rate, a * root * cos_e * e_rate, 0.0];
        let argument_of_pericentre = pericentre - node;
        let argument_rate = self.pericentre_rate_rad_per_day - self.node_rate_rad_per_day;
        let orientation = mat_mul(
            &mat_mul(&r3(node), &r1(self.inclination_rad)),
            &r3(argument_of_pericentre),
        );
        let position_km = mat_vec(&orientation, &in_plane);
        // d/dt [R3(Ω) R1(I) R3(ω) x] = R (ẋ + ω̇ e3 × x) + Ω̇ e3 × (R x).
        let e3 = [0.0, 0.0, 1.0];
        let turned = cross(&e3, &in_plane);
        let local = [
            in_plane_velocity[0] + argument_rate * turned[0],
            in_plane_velocity[1] + argument_rate * turned[1],
            0.0,
        ];
        let rotated = mat_vec(&orientation, &local);
        let node_term = cross(&e3, &position_km);
        let velocity_km_per_day = [
            rotated[0] + self.node_rate_rad_per_day * node_term[0],
            rotated[1] + self.node_rate_rad_per_day * node_term[1],
            rotated[2] + self.node_rate_rad_per_day * node_term[2],
        ];
        Ok(BodyOrbitState {
            position_km,
            velocity_km_per_day,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orbit(e: f64) -> KeplerianPrecessingOrbit {
        KeplerianPrecessingOrbit {
            semi_major_axis_km: 151_450.0,
            eccentricity: e,
            inclination_rad: 0.05,
            mean_motion_rad_per_day: 9.05,
            mean_longitude_at_epoch_rad: 0.3,
            node_at_epoch_rad: 1.1,
            node_rate_rad_per_day: -0.0357,
            pericentre_at_epoch_rad: -0.7,
            pericentre_rate_rad_per_day: 0.0357,
            epoch_days: 0.0,
            span_days: (-10.0, 40.0),
        }
    }

    #[test]
    fn velocity_is_the_time_derivative_of_position() {
        for e in [0.0, 0.01, 0.3] {
            let o = orbit(e);
            for t in [-3.0, 0.0, 1.234, 17.5] {
                let v = o.body_state(t).unwrap().velocity_km_per_day;
                let speed = norm(&v);
                let central = |h: f64, i: usize| {
                    let plus = o.body_state(t + h).unwrap().position_km;
                    let minus = o.body_state(t - h).unwrap().position_km;
                    (plus[i] - minus[i]) / (2.0 * h)
                };
                for i in 0..3 {
                    // Richardson extrapolation: error O(h⁴ n⁴) ~ 1e-11 relative for h = 1e-3 d.
                    let h = 1e-3;
                    let fd = (4.0 * central(h / 2.0, i) - central(h, i)) / 3.0;
                    assert!(
                        (fd - v[i]).abs() < 1e-9 * speed,
                        "e = {e}, t = {t}, component {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn distance_and_orbit_plane_follow_the_elements() {
        let o = orbit(0.2);
        for t in [0.0, 2.0, 9.0] {
            let s = o.body_state(t).unwrap();
            let r = norm(&s.position_km);
            let a = o.semi_major_axis_km;
            assert!(r >= a * (1.0 - 0.2) - 1e-6 && r <= a * (1.0 + 0.2) + 1e-6);
            // The orbit normal makes the angle I with e3 and its node is Ω(t).
            let h = cross(&s.position_km, &s.velocity_km_per_day);
            let (_, node, _) = o.angles_at(t);
            let expected = [
                o.inclination_rad.sin() * node.sin(),
                -o.inclination_rad.sin() * node.cos(),
                o.inclination_rad.cos(),
            ];
            // With precession the osculating plane is not exactly the mean plane; the direction
            // of r × v differs from the mean normal by O(Ω̇/n) only in the node-rate term.
            let hn = norm(&h);
            let dot: f64 = (0..3).map(|i| h[i] / hn * expected[i]).sum();
            assert!((1.0 - dot).abs() < 1e-4);
            // The position itself lies in the mean plane exactly.
            let pd: f64 = (0..3).map(|i| s.position_km[i] * expected[i]).sum();
            assert!(pd.abs() < 1e-9 * r);
            let g = o.saturn_geometry(t).unwrap();
            assert!((g.distance_km - r).abs() < 1e-9);
            assert!((norm(&g.direction_inertial) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn times_outside_the_span_are_errors() {
        let o = orbit(0.0);
        let err = o.body_state(41.0).unwrap_err();
        assert!(matches!(err, OrbitInputError::OutsideSpan { .. }));
        assert!(err.to_string().contains("41"));
        let mut bad = orbit(0.0);
        bad.eccentricity = 1.2;
        assert!(matches!(
            bad.body_state(0.0).unwrap_err(),
            OrbitInputError::InvalidElement {
                element: "eccentricity",
                ..
            }
        ));
    }
}
