//! Orbital ephemerides of Janus and Epimetheus sampled on a uniform TDB grid (paper §2.3).
//!
//! The paper samples JPL HORIZONS over 1950–2050 at 1 h and interpolates the cartesian
//! states with natural cubic splines. Offline, the default source here is the built-in
//! N-body integration of [`nbody`] (Saturn with J2, J4, J6 + Janus + Epimetheus), started
//! from a state at an epoch of the grid (normally J2000) and integrated backwards and
//! forwards. The product, [`SampledEphemeris`], holds Saturn-centred states in the frame
//! of Saturn's equator: x, y, z (km), vx, vy, vz (km/s) of Janus then Epimetheus, at times
//! in days from J2000 (TDB). [`spline`] interpolates it.

// Index loops over small fixed-size state arrays read closer to the formulas.
#![allow(clippy::needless_range_loop)]

pub mod builtin;
pub mod export;
pub mod fit;
pub mod nbody;
pub mod representation;
pub mod rings;
pub mod spline;

use crate::elements::{cartesian_to_elements, CartesianState, ElementsError, OsculatingElements};
use crate::params::Body;
use crate::units::{DAYS_PER_JULIAN_YEAR, SECONDS_PER_DAY};
use nbody::{body_state, GaussRadau15, NbodyError, PropagationStats, Propagator, SaturnSystemModel};
pub use spline::{cubic_hermite, NaturalCubicSpline, SplineError, UniformGrid};

/// Number of state components per epoch: (r, v) of Janus, then of Epimetheus.
pub const STATE_COMPONENTS: usize = 12;

/// Errors of ephemeris construction and look-up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EphemerisError {
    /// A configuration value is unusable.
    #[error("invalid ephemeris setting `{parameter}` = {value}: {reason}")]
    InvalidConfig {
        parameter: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The integrator failed.
    #[error("N-body integration: {0}")]
    Integration(#[from] NbodyError),
    /// Interpolation failed (e.g. a time outside the ephemeris).
    #[error("ephemeris interpolation: {0}")]
    Spline(#[from] SplineError),
    /// A flat array (see [`SampledEphemeris::to_flat_f64`]) does not describe an ephemeris.
    #[error("flat ephemeris array: {reason}")]
    BadFlatLayout { reason: String },
    /// A sampled state has no elliptic elements.
    #[error("osculating elements of {body} at epoch {index} ({time_days} d): {source}")]
    Elements {
        body: &'static str,
        index: usize,
        time_days: f64,
        source: ElementsError,
    },
}

/// Time span, output sampling and integration step of the built-in ephemeris.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EphemerisConfig {
    /// First output epoch (days from J2000 TDB); default 1950.0 = −50 Julian years.
    pub start_days: f64,
    /// Last output epoch (days from J2000 TDB); default 2050.0.
    pub end_days: f64,
    /// Output spacing (days); default 1 h.
    pub output_step_days: f64,
    /// Integration steps per output interval (integration step = output step / this).
    pub steps_per_output: u32,
}

impl Default for EphemerisConfig {
    /// 1950.0–2050.0 at 1 h, 2 integration steps per hour (30-min step), with the sweeps of
    /// [`DEFAULT_SWEEP_POLICY`].
    ///
    /// Accuracy bars: relative energy drift ≤ 1e-11 over 100 y, half-step position
    /// difference ≤ 10 m after 50 y; `tests/ephemeris.rs` holds them on the synthetic horseshoe
    /// state, and `ACCURACY=1 cargo bench --bench ephemeris_speed` measures them (with the run
    /// times and the cost of the perturber rings) for this step and its alternatives on the
    /// committed fitted state. The error left is the round-off drift described in [`nbody`],
    /// which grows in proportion to the step, so the half-step difference understates the
    /// error of the coarser run.
    fn default() -> Self {
        EphemerisConfig {
            start_days: -50.0 * DAYS_PER_JULIAN_YEAR,
            end_days: 50.0 * DAYS_PER_JULIAN_YEAR,
            output_step_days: 1.0 / 24.0,
            steps_per_output: 2,
        }
    }
}

impl EphemerisConfig {
    /// The output grid, checking that `start`, `end` and the initial epoch lie on it.
    /// Returns the grid and the index of the initial epoch.
    pub fn grid_with_initial_epoch(
        &self,
        initial_epoch_days: f64,
    ) -> Result<(UniformGrid, usize), EphemerisError> {
        let bad = |parameter, value, reason| {
            Err(EphemerisError::InvalidConfig {
                parameter,
                value,
                reason,
            })
        };
        if !(self.output_step_days.is_finite() && self.output_step_days > 0.0) {
            return bad(
                "output_step_days",
                self.output_step_days,
                "must be positive and finite",
            );
        }
        if !(self.start_days.is_finite() && self.end_days.is_finite() && self.end_days >= self.start_days) {
            return bad(
                "end_days",
                self.end_days,
                "must be finite and not before start_days",
            );
        }
        if self.steps_per_output == 0 {
            return bad("steps_per_output", 0.0, "must be at least 1");
        }
        if !(initial_epoch_days >= self.start_days && initial_epoch_days <= self.end_days) {
            return bad(
                "initial_epoch_days",
                initial_epoch_days,
                "must lie inside [start_days, end_days]",
            );
        }
        let on_grid = |t: f64| {
            let x = (t - self.start_days) / self.output_step_days;
            ((x - x.round()).abs() < 1e-6).then_some(x.round() as usize)
        };
        let last = match on_grid(self.end_days) {
            Some(i) => i,
            None => {
                return bad(
                    "end_days",
                    self.end_days,
                    "end_days - start_days must be a multiple of output_step_days",
                )
            }
        };
        let initial = match on_grid(initial_epoch_days) {
            Some(i) => i,
            None => {
                return bad(
                    "initial_epoch_days",
                    initial_epoch_days,
                    "the initial epoch must be an epoch of the output grid",
                )
            }
        };
        let grid = UniformGrid::new(self.start_days, self.output_step_days, last + 1)?;
        Ok((grid, initial))
    }
}

/// Saturn-centred states of Janus and Epimetheus on a uniform grid of TDB days from J2000.
#[derive(Debug, Clone)]
pub struct SampledEphemeris {
    grid: UniformGrid,
    states: Vec<[f64; STATE_COMPONENTS]>,
}

impl SampledEphemeris {
    /// Wraps states sampled on `grid` (one row per epoch, [`STATE_COMPONENTS`] components).
    pub fn new(grid: UniformGrid, states: Vec<[f64; STATE_COMPONENTS]>) -> Result<Self, EphemerisError> {
        if states.len() != grid.len() {
            return Err(SplineError::LengthMismatch {
                grid_len: grid.len(),
                values_len: states.len(),
            }
            .into());
        }
        Ok(SampledEphemeris { grid, states })
    }
    /// The sampling grid.
    pub fn grid(&self) -> &UniformGrid {
        &self.grid
    }
    /// Number of epochs.
    pub fn len(&self) -> usize {
        self.states.len()
    }
    /// Whether there are no epochs (never for a constructed ephemeris).
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
    /// Epoch `i` in days from J2000 (TDB).
    pub fn time_days(&self, i: usize) -> f64 {
        self.grid.time_days(i)
    }
    /// All rows.
    pub fn states(&self) -> &[[f64; STATE_COMPONENTS]] {
        &self.states
    }
    /// The 12-component state at epoch `i`, if it exists.
    pub fn state(&self, i: usize) -> Option<&[f64; STATE_COMPONENTS]> {
        self.states.get(i)
    }
    /// One body's state at epoch `i`, if it exists.
    pub fn body_state(&self, i: usize, body: Body) -> Option<CartesianState> {
        self.states.get(i).map(|s| body_state(s, body))
    }
    /// Osculating elements (paper §2.1: a, λ, z, ζ) of one body at every epoch, with
    /// μ = G(M♄ + m) of that body (e.g. [`SaturnSystemModel::two_body_mu_km3_s2`]).
    pub fn osculating_elements(
        &self,
        body: Body,
        mu_km3_s2: f64,
    ) -> Result<Vec<OsculatingElements>, EphemerisError> {
        self.states
            .iter()
            .enumerate()
            .map(|(index, s)| {
                cartesian_to_elements(&body_state(s, body), mu_km3_s2).map_err(|source| {
                    EphemerisError::Elements {
                        body: body.name(),
                        index,
                        time_days: self.grid.time_days(index),
                        source,
                    }
                })
            })
            .collect()
    }

    /// Number of leading values of [`SampledEphemeris::to_flat_f64`]: start (days from
    /// J2000), step (days), number of epochs.
    pub const FLAT_HEADER_VALUES: usize = 3;

    /// The ephemeris as one flat array, for binary storage (the disk cache): start day,
    /// step (days), number of epochs, then the [`STATE_COMPONENTS`] values of each epoch.
    pub fn to_flat_f64(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(Self::FLAT_HEADER_VALUES + STATE_COMPONENTS * self.len());
        out.extend([self.grid.start_days(), self.grid.step_days(), self.len() as f64]);
        for s in &self.states {
            out.extend_from_slice(s);
        }
        out
    }

    /// Rebuilds an ephemeris from [`SampledEphemeris::to_flat_f64`], checking the layout.
    pub fn from_flat_f64(values: &[f64]) -> Result<Self, EphemerisError> {
        let bad = |reason: String| Err(EphemerisError::BadFlatLayout { reason });
        let [start, step, count] = match values.get(..Self::FLAT_HEADER_VALUES) {
            Some(&[a, b, c]) => [a, b, c],
            _ => {
                return bad(format!(
                    "{} values, fewer than the {}-value header",
                    values.len(),
                    Self::FLAT_HEADER_VALUES
                ))
            }
        };
        if !(count >= 1.0 && count.fract() == 0.0 && count <= usize::MAX as f64) {
            return bad(format!("epoch count {count} is not a positive integer"));
        }
        let epochs = count as usize;
        let body = &values[Self::FLAT_HEADER_VALUES..];
        if body.len() != epochs * STATE_COMPONENTS {
            return bad(format!(
                "{} state values for {epochs} epochs of {STATE_COMPONENTS}",
                body.len()
            ));
        }
        let grid = UniformGrid::new(start, step, epochs)?;
        let states = body
            .chunks_exact(STATE_COMPONENTS)
            .map(|c| {
                let mut row = [0.0; STATE_COMPONENTS];
                row.copy_from_slice(c);
                row
            })
            .collect();
        Ok(SampledEphemeris { grid, states })
    }

    /// The sub-ephemeris of every `stride`-th epoch starting at `offset`.
    pub fn subsample(&self, offset: usize, stride: usize) -> Result<SampledEphemeris, EphemerisError> {
        if stride == 0 || offset >= self.len() {
            return Err(EphemerisError::InvalidConfig {
                parameter: "stride/offset",
                value: stride as f64,
                reason: "stride must be ≥ 1 and offset inside the ephemeris",
            });
        }
        let states: Vec<_> = self.states.iter().skip(offset).step_by(stride).copied().collect();
        let grid = UniformGrid::new(
            self.grid.time_days(offset),
            self.grid.step_days() * stride as f64,
            states.len(),
        )?;
        Ok(SampledEphemeris { grid, states })
    }
    /// Natural cubic spline of all 12 components (derivatives per day).
    pub fn to_spline(&self) -> Result<NaturalCubicSpline<STATE_COMPONENTS>, EphemerisError> {
        Ok(NaturalCubicSpline::new(self.grid, self.states.clone())?)
    }
    /// Positions (km) of both bodies at `time_days` by cubic Hermite interpolation of the
    /// sampled positions and velocities.
    pub fn hermite_positions_km(&self, time_days: f64) -> Result<[[f64; 3]; 2], EphemerisError> {
        let (i, u) = self.grid.locate(time_days)?;
        let (s0, s1) = (&self.states[i], &self.states[i + 1]);
        let mut out = [[0.0; 3]; 2];
        for (b, row) in out.iter_mut().enumerate() {
            for c in 0..3 {
                let p = 6 * b + c;
                let (value, _) = cubic_hermite(
                    s0[p],
                    s0[p + 3] * SECONDS_PER_DAY,
                    s1[p],
                    s1[p + 3] * SECONDS_PER_DAY,
                    self.grid.step_days(),
                    u,
                );
                row[c] = value;
            }
        }
        Ok(out)
    }
}

/// How the implicit stage equations of each Gauss–Radau step are solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepPolicy {
    /// Gauss–Seidel sweeps until the node accelerations stop changing (round-off level).
    UntilConverged,
    /// Sweeps until one changes the node accelerations by at most this much, relative (see
    /// [`Propagator::with_sweep_tolerance`]).
    Tolerance(f64),
}

/// The policy of [`integrate_ephemeris`]: stop sweeping once a sweep changes the node
/// accelerations by ≤ 1e-9 relative (the sweeps a run took are counted in its
/// [`PropagationStats`]); the accuracy bars are in [`EphemerisConfig::default`].
pub const DEFAULT_SWEEP_POLICY: SweepPolicy = SweepPolicy::Tolerance(1e-9);

/// Work and timing summary of a built-in ephemeris run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegrationSummary {
    /// Integration step (s).
    pub step_s: f64,
    /// Counters of the backward and forward halves together.
    pub stats: PropagationStats,
}

/// Integrates the Saturn–Janus–Epimetheus system from `initial_state` (12 components,
/// Saturn-centred, km and km/s) at `initial_epoch_days` (days from J2000 TDB, an epoch of
/// the output grid) backwards to `config.start_days` and forwards to `config.end_days`.
pub fn integrate_ephemeris(
    model: &SaturnSystemModel,
    initial_state: &[f64; STATE_COMPONENTS],
    initial_epoch_days: f64,
    config: &EphemerisConfig,
) -> Result<(SampledEphemeris, IntegrationSummary), EphemerisError> {
    integrate_ephemeris_with(
        model,
        initial_state,
        initial_epoch_days,
        config,
        DEFAULT_SWEEP_POLICY,
    )
}

/// [`integrate_ephemeris`] with an explicit [`SweepPolicy`] (for measurements).
pub fn integrate_ephemeris_with(
    model: &SaturnSystemModel,
    initial_state: &[f64; STATE_COMPONENTS],
    initial_epoch_days: f64,
    config: &EphemerisConfig,
    sweeps: SweepPolicy,
) -> Result<(SampledEphemeris, IntegrationSummary), EphemerisError> {
    if let Some(value) = initial_state.iter().find(|v| !v.is_finite()) {
        return Err(EphemerisError::InvalidConfig {
            parameter: "initial_state",
            value: *value,
            reason: "all components must be finite",
        });
    }
    let (grid, initial_index) = config.grid_with_initial_epoch(initial_epoch_days)?;
    let step_s = config.output_step_days * SECONDS_PER_DAY / config.steps_per_output as f64;
    let scheme = GaussRadau15::new();
    let mut states = vec![[0.0; STATE_COMPONENTS]; grid.len()];
    states[initial_index] = *initial_state;
    let position = [
        initial_state[0],
        initial_state[1],
        initial_state[2],
        initial_state[6],
        initial_state[7],
        initial_state[8],
    ];
    let velocity = [
        initial_state[3],
        initial_state[4],
        initial_state[5],
        initial_state[9],
        initial_state[10],
        initial_state[11],
    ];
    let mut stats = PropagationStats::default();
    let start_s = initial_epoch_days * SECONDS_PER_DAY;
    for direction in [-1.0, 1.0] {
        let mut propagator =
            Propagator::new(model, &scheme, start_s, position, velocity, direction * step_s)?;
        if let SweepPolicy::Tolerance(relative_change) = sweeps {
            propagator = propagator.with_sweep_tolerance(relative_change);
        }
        let indices: Box<dyn Iterator<Item = usize>> = if direction < 0.0 {
            Box::new((0..initial_index).rev())
        } else {
            Box::new(initial_index + 1..grid.len())
        };
        for index in indices {
            for _ in 0..config.steps_per_output {
                propagator.step()?;
            }
            let (x, v) = (propagator.position(), propagator.velocity());
            states[index] = [
                x[0], x[1], x[2], v[0], v[1], v[2], x[3], x[4], x[5], v[3], v[4], v[5],
            ];
        }
        let s = propagator.stats();
        stats.steps += s.steps;
        stats.force_evaluations += s.force_evaluations;
        stats.iterations += s.iterations;
    }
    Ok((
        SampledEphemeris { grid, states },
        IntegrationSummary { step_s, stats },
    ))
}
