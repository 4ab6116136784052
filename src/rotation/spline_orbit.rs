//! The orbit input of the paper's rotation runs: the Cartesian positions and velocities of one
//! satellite about Saturn, sampled on a uniform grid (HORIZONS tables in the paper, our
//! ephemeris here) and interpolated by natural cubic splines (section "Using the ephemerides in
//! the numerical computations"; the paper used GSL's splines at a 1-hour step). The position
//! feeds `equ:Htotal` through Saturn's direction and distance, the velocity the orbit normal
//! of `equ:vecnorm`.
//!
//! Positions and velocities are interpolated separately, as the paper did: the interpolated
//! velocity is not exactly the derivative of the interpolated position (they differ by the
//! interpolation error, ~1e-4 relative at 1 h).

use crate::ephemeris::spline::{NaturalCubicSpline, SplineError};
use crate::ephemeris::SampledEphemeris;
use crate::params::Body;
use crate::rotation::orbit_input::{BodyOrbitState, OrbitInput, OrbitInputError, SaturnGeometry};
use crate::units::SECONDS_PER_DAY;

/// One body's orbit as splines of its sampled state (km and km/day, time in days from J2000).
#[derive(Debug, Clone)]
pub struct SplineOrbit {
    body: Body,
    spline: NaturalCubicSpline<6>,
}

impl SplineOrbit {
    /// The splines of `body`'s position and velocity in `eph`.
    pub fn from_ephemeris(eph: &SampledEphemeris, body: Body) -> Result<Self, SplineError> {
        let offset = 6 * crate::ephemeris::nbody::body_index(body);
        let rows: Vec<[f64; 6]> = eph
            .states()
            .iter()
            .map(|s| {
                let mut row = [0.0; 6];
                row[..3].copy_from_slice(&s[offset..offset + 3]);
                for c in 0..3 {
                    row[3 + c] = s[offset + 3 + c] * SECONDS_PER_DAY;
                }
                row
            })
            .collect();
        Ok(Self {
            body,
            spline: NaturalCubicSpline::new(*eph.grid(), rows)?,
        })
    }

    /// The body whose orbit this is.
    pub fn body(&self) -> Body {
        self.body
    }

    fn outside(&self, t_days: f64) -> OrbitInputError {
        let (start_days, end_days) = self.span_days();
        OrbitInputError::OutsideSpan {
            t_days,
            start_days,
            end_days,
        }
    }
}

impl OrbitInput for SplineOrbit {
    fn span_days(&self) -> (f64, f64) {
        (self.spline.grid().start_days(), self.spline.grid().end_days())
    }

    fn body_state(&self, t_days: f64) -> Result<BodyOrbitState, OrbitInputError> {
        let v = self.spline.evaluate(t_days).map_err(|_| self.outside(t_days))?;
        Ok(BodyOrbitState {
            position_km: [v[0], v[1], v[2]],
            velocity_km_per_day: [v[3], v[4], v[5]],
        })
    }

    fn saturn_geometry(&self, t_days: f64) -> Result<SaturnGeometry, OrbitInputError> {
        let v = self.spline.evaluate(t_days).map_err(|_| self.outside(t_days))?;
        Ok(crate::rotation::orbit_input::saturn_geometry_from_position(&[
            v[0], v[1], v[2],
        ]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ephemeris::spline::UniformGrid;
    use crate::rotation::orbit_input::KeplerianPrecessingOrbit;

    fn kepler() -> KeplerianPrecessingOrbit {
        KeplerianPrecessingOrbit {
            semi_major_axis_km: 151_450.0,
            eccentricity: 0.01,
            inclination_rad: 0.003,
            mean_motion_rad_per_day: 9.046,
            mean_longitude_at_epoch_rad: 0.3,
            node_at_epoch_rad: 1.1,
            node_rate_rad_per_day: -0.0357,
            pericentre_at_epoch_rad: -0.7,
            pericentre_rate_rad_per_day: 0.0358,
            epoch_days: 0.0,
            span_days: (-1.0, 30.0),
        }
    }

    /// A sampled ephemeris whose Janus row follows `kepler()` (Epimetheus: the same, shifted).
    fn sampled(step_days: f64) -> SampledEphemeris {
        let o = kepler();
        let count = (20.0 / step_days).round() as usize + 1;
        let grid = UniformGrid::new(0.0, step_days, count).unwrap();
        let states = (0..count)
            .map(|i| {
                let s = o.body_state(grid.time_days(i)).unwrap();
                let mut row = [0.0; 12];
                for b in 0..2 {
                    for c in 0..3 {
                        row[6 * b + c] = s.position_km[c];
                        row[6 * b + 3 + c] = s.velocity_km_per_day[c] / SECONDS_PER_DAY;
                    }
                }
                row
            })
            .collect();
        SampledEphemeris::new(grid, states).unwrap()
    }

    fn worst_position_error_km(step_days: f64) -> f64 {
        let o = kepler();
        let spline = SplineOrbit::from_ephemeris(&sampled(step_days), Body::Janus).unwrap();
        // A dense set of times (every 36 s over 10 days) away from the natural end conditions.
        (0..24_000)
            .map(|k| 5.0 + k as f64 * (10.0 / 24_000.0))
            .map(|t| {
                let (a, b) = (
                    spline.body_state(t).unwrap().position_km,
                    o.body_state(t).unwrap().position_km,
                );
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn interpolation_error_falls_as_the_fourth_power_of_the_step() {
        let coarse = worst_position_error_km(1.0 / 24.0);
        let fine = worst_position_error_km(0.5 / 24.0);
        let ratio = coarse / fine;
        assert!(
            (ratio / 16.0 - 1.0).abs() < 0.15,
            "error ratio {ratio} for a halved step (coarse {coarse} km)"
        );
    }

    #[test]
    fn outside_the_grid_is_an_error_naming_the_time() {
        let spline = SplineOrbit::from_ephemeris(&sampled(1.0 / 24.0), Body::Epimetheus).unwrap();
        let err = spline.saturn_geometry(25.0).unwrap_err();
        assert!(matches!(err, OrbitInputError::OutsideSpan { .. }) && err.to_string().contains("25"));
        assert_eq!(spline.body(), Body::Epimetheus);
    }
}
