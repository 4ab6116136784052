//! The input-rounding allowance of the numerical free periods (`tab:freqlib`, printed again in
//! the "Numerical" column of `tab:companafrek`): how far the rounding of the printed inputs
//! moves T_u, T_v and T_w as the runs measure them.
//!
//! The runs read from `tab:param` the moments of the body, which its printed J2, C22 and C/MR²
//! fix (A and B follow from them, [`crate::params::Satellite::with_printed_inputs_moved`]). Each
//! of the three is moved down and up by half a unit of its last printed digit, the others kept,
//! and the measurement of the free periods of [`super::run_body`] is repeated on the same
//! ephemeris ([`free_periods_at`]): naive start at the moved body's Cassini state 1, damped and
//! reverse passes, an undamped run from the excited start and the damped run over
//! `free_run_days`, NAFF of both and the free lines by contrast. The allowance of a period is the
//! sum over the three inputs of the larger of its two relative changes: the largest change over
//! the corners of the box of the three inputs when the response is linear in them, which the
//! averaged linearised model checks at the same time (its largest change over the 8 corners
//! beside the sum of its one-at-a-time changes). The corners themselves are not rerun
//! numerically: at one of them (Epimetheus with J2 and C/MR² up and C22 down) the excited run
//! leaves the Andoyer chart about five years in (R, hence the angle K of the angular momentum to
//! the inertial axis, reaching 0), a case not analysed here. Saturn's printed inputs are not
//! moved: GM to eight digits, J2 and R to five, they move the tidal factor of `equ:Htotal` by
//! less than 2e-7.
//!
//! The averaged linearised model ([`crate::rotation::linear`], the "HS 2004" column of
//! `tab:companafrek`) is moved alike, on the circular orbit of the regenerated n, Ω̇ and I: input
//! by input, the ratio of the numerical change to the linear one says how alike the two respond
//! (the table's notes give it). They do not respond alike everywhere (Epimetheus' T_u, near its
//! secondary resonance, moves about 0.6 times as much as the linear one), which is why the
//! allowance is the numerical change itself, not a linear sensitivity.

use super::{
    body_setting, damped_start, excited_start, free_lines, run_settings, tidal_libration_of,
    RotationSectionError, RotationSetup,
};
use crate::ephemeris::SampledEphemeris;
use crate::paper::orbital_motion::OrbitalSummary;
use crate::params::{Body, Parameters, PRINTED_ROUNDING_CORNERS};
use crate::rotation::equilibrium::naive_start;
use crate::rotation::outputs::PolarMotionScale;
use crate::rotation::runs::RotationRun;
use serde::{Deserialize, Serialize};

/// The printed inputs moved, in the order of [`crate::params::Satellite::with_printed_inputs_moved`].
pub const MOVED_INPUTS: [&str; 3] = ["J2", "C22", "C/MR²"];

/// A linear change below this (relative) is not compared: J2 does not enter T_u, which follows
/// B − A = 4 C22, and both models give it at round-off.
const SMALLEST_COMPARED_CHANGE: f64 = 1e-6;

/// The relative change of T_u, T_v, T_w when one printed input is moved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputMove {
    /// Index of the input in [`MOVED_INPUTS`].
    pub input: usize,
    /// The move in halves of a unit of the last printed digit (−1 or +1).
    pub halves: f64,
    /// T(moved)/T − 1 of the numerical periods.
    pub numerical_rel: [f64; 3],
    /// The same for the averaged linearised model.
    pub linear_rel: [f64; 3],
}

/// The free periods measured again with each printed input moved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FreePeriodRounding {
    /// T_u, T_v, T_w (days) at the printed inputs, which the moves are compared with.
    pub central_days: [f64; 3],
    /// Each input moved down, then up.
    pub moves: Vec<InputMove>,
    /// The largest relative change of the linear T_u, T_v, T_w over the 8 corners of the box.
    pub linear_corner_rel: [f64; 3],
}

impl FreePeriodRounding {
    /// Σ over the inputs of the larger |change| of its two moves.
    fn summed(&self, change: impl Fn(&InputMove) -> [f64; 3]) -> [f64; 3] {
        let mut out = [0.0_f64; 3];
        for input in 0..MOVED_INPUTS.len() {
            for (m, slot) in out.iter_mut().enumerate() {
                *slot += self
                    .moves
                    .iter()
                    .filter(|x| x.input == input)
                    .map(|x| change(x)[m].abs())
                    .fold(0.0, f64::max);
            }
        }
        out
    }

    /// The allowance of T_u, T_v, T_w, relative: the sum over the inputs of the larger numerical
    /// change of their two moves.
    pub fn numerical_rel(&self) -> [f64; 3] {
        self.summed(|x| x.numerical_rel)
    }

    /// The same sum for the averaged linearised model.
    pub fn linear_rel(&self) -> [f64; 3] {
        self.summed(|x| x.linear_rel)
    }

    /// For each period, the ratio of the numerical change to the linear one when each input is
    /// moved up (signed: positive when both move the same way), by input; inputs whose linear
    /// change is below 1e-6 are left out.
    pub fn response_ratios(&self) -> [Vec<(usize, f64)>; 3] {
        [0, 1, 2].map(|m| {
            self.moves
                .iter()
                .filter(|x| x.halves > 0.0 && x.linear_rel[m].abs() >= SMALLEST_COMPARED_CHANGE)
                .map(|x| (x.input, x.numerical_rel[m] / x.linear_rel[m]))
                .collect()
        })
    }
}

/// T_u, T_v, T_w (days) of `body` measured as [`super::run_body`] measures them, with the
/// parameters `params`, on the ephemeris `eph`.
pub fn free_periods_at(
    params: &Parameters,
    eph: &SampledEphemeris,
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
) -> Result<[f64; 3], RotationSectionError> {
    let name = body.name();
    let run_error = |source| RotationSectionError::Run { body: name, source };
    let (model, target, orbit) = body_setting(params, eph, summary, body)?;
    let start = setup.final_span_days.map_or(eph.time_days(0), |(start, _)| start);
    let polar = PolarMotionScale::from_satellite(params.satellite(body))
        .map_err(|source| RotationSectionError::Output { body: name, source })?;
    let naive = naive_start(&orbit, start, &target)
        .map_err(|source| RotationSectionError::Equilibrium { body: name, source })?;
    let initial_state = damped_start(body, model, &orbit, target, setup, start, naive, &mut |_, _| {})?;
    let mut run = RotationRun::new(
        model,
        orbit.clone(),
        run_settings(setup, start, start + setup.free_run_days),
    )
    .map_err(run_error)?;
    let reference = run.forward(initial_state, |_| {}).map_err(run_error)?;
    let reference_psi = tidal_libration_of(body, &reference, &orbit, &polar)?;
    let excited = run.forward(excited_start(naive), |_| {}).map_err(run_error)?;
    let excited_psi = tidal_libration_of(body, &excited, &orbit, &polar)?;
    let free = free_lines(
        summary,
        body,
        setup,
        (&excited, &excited_psi),
        (&reference, &reference_psi),
    )?;
    Ok(free.modes.map(|m| m.period_days))
}

/// The averaged linearised free periods (days) of `body` on the circular orbit of the
/// regenerated n, Ω̇ and I of `summary`.
fn linear_periods(
    params: &Parameters,
    summary: &OrbitalSummary,
    body: Body,
) -> Result<[f64; 3], RotationSectionError> {
    let node = if body == Body::Janus { "Omega_J" } else { "Omega_E" };
    crate::rotation::linear::averaged_free_periods_of(
        params,
        body,
        summary.frequency_rad_per_year("lambda")?,
        summary.frequency_rad_per_year(node)?,
        summary.inclination_at_j2000_rad[OrbitalSummary::index(body)],
    )
    .map_err(|source| RotationSectionError::Linear {
        body: body.name(),
        source,
    })
}

fn relative_change(moved: [f64; 3], central: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|m| moved[m] / central[m] - 1.0)
}

/// The free periods of `body` measured again with each printed input moved down and up,
/// against `central_days`, the periods measured at the printed inputs; `progress(fraction)`
/// after each move.
pub fn free_period_rounding(
    params: &Parameters,
    eph: &SampledEphemeris,
    summary: &OrbitalSummary,
    body: Body,
    setup: &RotationSetup,
    central_days: [f64; 3],
    progress: &mut dyn FnMut(f64),
) -> Result<FreePeriodRounding, RotationSectionError> {
    let linear_central = linear_periods(params, summary, body)?;
    let mut moves = Vec::with_capacity(2 * MOVED_INPUTS.len());
    for input in 0..MOVED_INPUTS.len() {
        for halves in [-1.0, 1.0] {
            let mut shift = [0.0; 3];
            shift[input] = halves;
            let moved = params.with_printed_inputs_moved(body, shift);
            let numerical = free_periods_at(&moved, eph, summary, body, setup)?;
            moves.push(InputMove {
                input,
                halves,
                numerical_rel: relative_change(numerical, central_days),
                linear_rel: relative_change(linear_periods(&moved, summary, body)?, linear_central),
            });
            progress(moves.len() as f64 / (2 * MOVED_INPUTS.len()) as f64);
        }
    }
    let mut linear_corner_rel = [0.0_f64; 3];
    for corner in 0..PRINTED_ROUNDING_CORNERS {
        let moved = params.at_printed_rounding_corner(body, corner);
        let change = relative_change(linear_periods(&moved, summary, body)?, linear_central);
        for (slot, c) in linear_corner_rel.iter_mut().zip(change) {
            *slot = slot.max(c.abs());
        }
    }
    Ok(FreePeriodRounding {
        central_days,
        moves,
        linear_corner_rel,
    })
}
