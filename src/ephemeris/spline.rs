//! Natural cubic spline interpolation on a uniform time grid, for many components at
//! once (paper §2.3: the orbits are interpolated in cartesian coordinates with GSL's
//! natural cubic spline before entering the rotation model, `equ:equhamil`).
//!
//! Between nodes tᵢ and tᵢ₊₁ = tᵢ + Δ, with u = (t − tᵢ)/Δ and Mᵢ the second derivatives,
//!
//! S(t) = (1−u) yᵢ + u yᵢ₊₁ + Δ²/6 · [((1−u)³ − (1−u)) Mᵢ + (u³ − u) Mᵢ₊₁],
//!
//! and continuity of S′ gives, on a uniform grid, Mᵢ₋₁ + 4Mᵢ + Mᵢ₊₁ = 6(yᵢ₊₁ − 2yᵢ + yᵢ₋₁)/Δ²
//! with the natural end conditions M₀ = M_last = 0. The tridiagonal system is the same for
//! every component, so its elimination factors are computed once. Cell lookup is O(1).
//! The interpolation error is O(Δ⁴) away from the ends.
//!
//! [`cubic_hermite`] is the alternative that also uses the sampled derivatives (for
//! positions: the velocities). At the middle of an interior cell both interpolants have the
//! same leading error, Δ⁴ f⁗/384 (the spline's slopes at the nodes are themselves accurate to
//! O(Δ⁴)); they differ at the next order and near the ends, where the natural condition
//! M = 0 makes the spline only O(Δ²).

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

/// Errors of the uniform grid and the spline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplineError {
    /// The requested time lies outside the sampled span.
    #[error("time {time_days} d is outside the grid [{start_days}, {end_days}] d")]
    OutsideGrid {
        time_days: f64,
        start_days: f64,
        end_days: f64,
    },
    /// The grid definition is unusable.
    #[error("invalid grid parameter `{parameter}` = {value}: {reason}")]
    InvalidGrid {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// Fewer than two samples.
    #[error("a spline needs at least 2 samples, got {samples}")]
    TooFewSamples { samples: usize },
    /// The number of sample rows does not match the grid.
    #[error("grid has {grid_len} epochs but {values_len} sample rows were given")]
    LengthMismatch { grid_len: usize, values_len: usize },
    /// A sample is NaN or infinite.
    #[error("sample {index}, component {component} is not finite ({value})")]
    NonFiniteSample {
        index: usize,
        component: usize,
        value: f64,
    },
}

/// A uniform time grid tᵢ = start + i·step, i = 0..len, in days from J2000 (TDB).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformGrid {
    start_days: f64,
    step_days: f64,
    len: usize,
}

impl UniformGrid {
    /// A grid of `len` epochs from `start_days` with spacing `step_days` (> 0).
    pub fn new(start_days: f64, step_days: f64, len: usize) -> Result<Self, SplineError> {
        if !start_days.is_finite() {
            return Err(SplineError::InvalidGrid {
                parameter: "start_days",
                value: start_days,
                reason: "must be finite",
            });
        }
        if !(step_days.is_finite() && step_days > 0.0) {
            return Err(SplineError::InvalidGrid {
                parameter: "step_days",
                value: step_days,
                reason: "must be positive and finite",
            });
        }
        if len == 0 {
            return Err(SplineError::InvalidGrid {
                parameter: "len",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(UniformGrid {
            start_days,
            step_days,
            len,
        })
    }
    /// First epoch (days from J2000).
    pub fn start_days(&self) -> f64 {
        self.start_days
    }
    /// Spacing (days).
    pub fn step_days(&self) -> f64 {
        self.step_days
    }
    /// Number of epochs.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether the grid is empty (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// Last epoch (days from J2000).
    pub fn end_days(&self) -> f64 {
        self.time_days(self.len - 1)
    }
    /// Epoch of index `i` (days from J2000).
    pub fn time_days(&self, i: usize) -> f64 {
        self.start_days + i as f64 * self.step_days
    }
    /// The cell [tᵢ, tᵢ₊₁] holding `time_days` and the fraction u ∈ [0, 1] inside it
    /// (the last cell is closed on the right). Needs at least two epochs.
    pub fn locate(&self, time_days: f64) -> Result<(usize, f64), SplineError> {
        let outside = || SplineError::OutsideGrid {
            time_days,
            start_days: self.start_days,
            end_days: self.end_days(),
        };
        if self.len < 2 || !time_days.is_finite() {
            return Err(outside());
        }
        let x = (time_days - self.start_days) / self.step_days;
        let last_cell = (self.len - 2) as f64;
        // Tolerate a rounding-level overshoot of the ends.
        let slack = 1e-9;
        if x < -slack || x > last_cell + 1.0 + slack {
            return Err(outside());
        }
        let cell = x.floor().clamp(0.0, last_cell);
        let u = (x - cell).clamp(0.0, 1.0);
        Ok((cell as usize, u))
    }
}

/// Natural cubic spline of `N` components sampled on a [`UniformGrid`].
#[derive(Debug, Clone)]
pub struct NaturalCubicSpline<const N: usize> {
    grid: UniformGrid,
    values: Vec<[f64; N]>,
    second_derivatives: Vec<[f64; N]>,
}

impl<const N: usize> NaturalCubicSpline<N> {
    /// Builds the spline through `values[i]` at `grid.time_days(i)`.
    pub fn new(grid: UniformGrid, values: Vec<[f64; N]>) -> Result<Self, SplineError> {
        if values.len() != grid.len() {
            return Err(SplineError::LengthMismatch {
                grid_len: grid.len(),
                values_len: values.len(),
            });
        }
        if values.len() < 2 {
            return Err(SplineError::TooFewSamples {
                samples: values.len(),
            });
        }
        for (index, row) in values.iter().enumerate() {
            if let Some(component) = row.iter().position(|v| !v.is_finite()) {
                return Err(SplineError::NonFiniteSample {
                    index,
                    component,
                    value: row[component],
                });
            }
        }
        let n = values.len();
        let mut second = vec![[0.0; N]; n];
        if n > 2 {
            let scale = 6.0 / (grid.step_days() * grid.step_days());
            // Forward elimination of (1, 4, 1) rows 1..n-2; `factor[i]` = c'ᵢ.
            let mut factor = vec![0.0; n];
            let mut previous_factor = 0.0;
            for i in 1..n - 1 {
                let pivot = 4.0 - previous_factor;
                let inv = 1.0 / pivot;
                factor[i] = inv;
                let (before, rest) = second.split_at_mut(i);
                let prev_row = &before[i - 1];
                let row = &mut rest[0];
                for c in 0..N {
                    let rhs = scale * (values[i + 1][c] - 2.0 * values[i][c] + values[i - 1][c]);
                    row[c] = (rhs - prev_row[c]) * inv;
                }
                previous_factor = inv;
            }
            // Back substitution (second[n-1] = 0 by the natural condition; second[0] = 0).
            for i in (1..n - 1).rev() {
                let next = second[i + 1];
                let f = factor[i];
                for c in 0..N {
                    second[i][c] -= f * next[c];
                }
            }
            second[0] = [0.0; N];
        }
        Ok(NaturalCubicSpline {
            grid,
            values,
            second_derivatives: second,
        })
    }

    /// The sampling grid.
    pub fn grid(&self) -> &UniformGrid {
        &self.grid
    }

    /// The sampled values.
    pub fn values(&self) -> &[[f64; N]] {
        &self.values
    }

    /// Spline value of every component at `time_days`.
    pub fn evaluate(&self, time_days: f64) -> Result<[f64; N], SplineError> {
        let (i, u) = self.grid.locate(time_days)?;
        let w = 1.0 - u;
        let h2_6 = self.grid.step_days() * self.grid.step_days() / 6.0;
        let c_left = h2_6 * (w * w * w - w);
        let c_right = h2_6 * (u * u * u - u);
        let (y0, y1) = (&self.values[i], &self.values[i + 1]);
        let (m0, m1) = (&self.second_derivatives[i], &self.second_derivatives[i + 1]);
        let mut out = [0.0; N];
        for c in 0..N {
            out[c] = w * y0[c] + u * y1[c] + c_left * m0[c] + c_right * m1[c];
        }
        Ok(out)
    }

    /// Spline values and first derivatives (per day) of every component at `time_days`.
    pub fn evaluate_with_derivative(&self, time_days: f64) -> Result<([f64; N], [f64; N]), SplineError> {
        let (i, u) = self.grid.locate(time_days)?;
        let w = 1.0 - u;
        let step = self.grid.step_days();
        let h2_6 = step * step / 6.0;
        let h_6 = step / 6.0;
        let c_left = h2_6 * (w * w * w - w);
        let c_right = h2_6 * (u * u * u - u);
        let d_left = -h_6 * (3.0 * w * w - 1.0);
        let d_right = h_6 * (3.0 * u * u - 1.0);
        let (y0, y1) = (&self.values[i], &self.values[i + 1]);
        let (m0, m1) = (&self.second_derivatives[i], &self.second_derivatives[i + 1]);
        let mut value = [0.0; N];
        let mut derivative = [0.0; N];
        for c in 0..N {
            value[c] = w * y0[c] + u * y1[c] + c_left * m0[c] + c_right * m1[c];
            derivative[c] = (y1[c] - y0[c]) / step + d_left * m0[c] + d_right * m1[c];
        }
        Ok((value, derivative))
    }
}

/// Cubic Hermite interpolation on one cell of length `step` from the values `y0`, `y1` and
/// derivatives `dy0`, `dy1` at its ends; `u` ∈ [0, 1] is the fraction of the cell.
/// Returns the value and the derivative (per unit of `step`'s time).
pub fn cubic_hermite(y0: f64, dy0: f64, y1: f64, dy1: f64, step: f64, u: f64) -> (f64, f64) {
    let u2 = u * u;
    let u3 = u2 * u;
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = u3 - 2.0 * u2 + u;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = u3 - u2;
    let value = h00 * y0 + h10 * step * dy0 + h01 * y1 + h11 * step * dy1;
    let d00 = 6.0 * u2 - 6.0 * u;
    let d10 = 3.0 * u2 - 4.0 * u + 1.0;
    let d01 = -6.0 * u2 + 6.0 * u;
    let d11 = 3.0 * u2 - 2.0 * u;
    let derivative = (d00 * y0 + d01 * y1) / step + d10 * dy0 + d11 * dy1;
    (value, derivative)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(step: f64, len: usize, f: impl Fn(f64) -> f64) -> NaturalCubicSpline<1> {
        let grid = UniformGrid::new(0.0, step, len).unwrap();
        NaturalCubicSpline::new(grid, (0..len).map(|i| [f(grid.time_days(i))]).collect()).unwrap()
    }

    #[test]
    fn interpolates_nodes_and_reproduces_straight_lines() {
        let s = sampled(0.5, 11, |t| 3.0 - 2.0 * t);
        for i in 0..11 {
            let t = 0.5 * i as f64;
            assert!((s.evaluate(t).unwrap()[0] - (3.0 - 2.0 * t)).abs() < 1e-14);
        }
        let (v, d) = s.evaluate_with_derivative(1.234).unwrap();
        assert!((v[0] - (3.0 - 2.0 * 1.234)).abs() < 1e-14 && (d[0] + 2.0).abs() < 1e-13);
        let wiggly = sampled(0.1, 40, |t| (3.0 * t).sin());
        for i in 0..40 {
            let t = wiggly.grid().time_days(i);
            assert!((wiggly.evaluate(t).unwrap()[0] - (3.0 * t).sin()).abs() < 1e-15);
        }
    }

    #[test]
    fn second_derivative_is_continuous_and_natural() {
        // Natural ends: zero curvature at both ends; C² inside (checked by one-sided differences).
        let s = sampled(0.2, 30, |t| (t * t).cos());
        assert_eq!(s.second_derivatives[0][0], 0.0);
        assert_eq!(s.second_derivatives[29][0], 0.0);
        // First derivative continuous across every interior node: evaluate just left of the
        // node (left cell) and at the node (right cell).
        for i in 1..29 {
            let t = s.grid().time_days(i);
            let (_, left) = s.evaluate_with_derivative(t - 1e-12).unwrap();
            let (_, right) = s.evaluate_with_derivative(t).unwrap();
            assert!(
                (left[0] - right[0]).abs() < 1e-9,
                "node {i}: {} vs {}",
                left[0],
                right[0]
            );
        }
        // Second derivative continuous: one-sided second differences on each side of a node agree.
        let t = s.grid().time_days(10);
        let e = 1e-4;
        let left = (s.evaluate(t).unwrap()[0] - 2.0 * s.evaluate(t - e).unwrap()[0]
            + s.evaluate(t - 2.0 * e).unwrap()[0])
            / (e * e);
        let right = (s.evaluate(t + 2.0 * e).unwrap()[0] - 2.0 * s.evaluate(t + e).unwrap()[0]
            + s.evaluate(t).unwrap()[0])
            / (e * e);
        assert!(
            (left - s.second_derivatives[10][0]).abs() < 1e-2
                && (right - s.second_derivatives[10][0]).abs() < 1e-2
        );
    }

    #[test]
    fn hermite_is_exact_on_cubics() {
        let f = |t: f64| 1.0 + t - 2.0 * t * t + 0.5 * t * t * t;
        let df = |t: f64| 1.0 - 4.0 * t + 1.5 * t * t;
        let (a, b) = (0.3, 0.8);
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let (v, d) = cubic_hermite(f(a), df(a), f(b), df(b), b - a, u);
            let t = a + u * (b - a);
            assert!((v - f(t)).abs() < 1e-14 && (d - df(t)).abs() < 1e-13);
        }
    }

    #[test]
    fn out_of_grid_is_an_error() {
        let s = sampled(1.0, 5, |t| t);
        assert!(matches!(s.evaluate(-0.5), Err(SplineError::OutsideGrid { .. })));
        assert!(matches!(s.evaluate(4.5), Err(SplineError::OutsideGrid { .. })));
        assert!(matches!(
            s.evaluate(f64::NAN),
            Err(SplineError::OutsideGrid { .. })
        ));
        assert!(s.evaluate(4.0).is_ok() && s.evaluate(0.0).is_ok());
        let grid = UniformGrid::new(0.0, 1.0, 3).unwrap();
        assert!(matches!(
            NaturalCubicSpline::new(grid, vec![[0.0], [f64::NAN], [1.0]]),
            Err(SplineError::NonFiniteSample {
                index: 1,
                component: 0,
                ..
            })
        ));
        assert!(matches!(
            NaturalCubicSpline::new(grid, vec![[0.0]]),
            Err(SplineError::LengthMismatch { .. })
        ));
        assert!(UniformGrid::new(0.0, -1.0, 3).is_err());
    }
}
