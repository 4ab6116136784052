//! The sign of the forced longitudinal librations, read off the runs.
//!
//! `equ:libfor` gives the physical libration γ = 2e/(1 − (n/ω_u)²) sin(nt + φ) and `equ:libtid`
//! the tidal libration ψ = −2e/(1 − (ω_u/n)²) sin(nt + φ), where 2e sin(nt + φ) = γ − ψ is the
//! optical libration: the equation of the centre, nt + φ standing for the mean anomaly
//! M = λ − ϖ. The sign of each amplitude tells whether the libration follows its forcing
//! 2e sin M (+, in phase) or opposes it (−, in anti-phase): with n < ω_u both are in phase, with
//! ω_u < n (both satellites) both are in anti-phase.
//!
//! The runs give the lines of γ and ψ with their phases; the forcing is computed from the
//! osculating elements of the ephemeris the runs follow, 2e sin M = 2 (k sin λ − h cos λ), and
//! analysed the same way. The phase of the response's main line minus that of the forcing's line
//! of the same frequency, both taken at one time, is near 0° for a response in phase and near
//! 180° for one in anti-phase; near ±90° no sign is read ([`forced_response_sign`]).

use super::*;

/// Lines faster than this (rad/y) are short-period: the orbital lines near n (≈ 3300 rad/y),
/// against the swap harmonics and the secular lines below 20 rad/y.
pub const SHORT_PERIOD_FLOOR_RAD_PER_YEAR: f64 = 100.0;

/// Terms of the frequency analysis of the forcing: its main line and the strongest of the swap
/// sidebands λ ± kφ − ϖ (over the century run the main line of ψ may be one of those), so that
/// the response's main line finds its own line among them.
pub const FORCING_TERMS: usize = 8;

/// Half-width (deg) of the band about quadrature (±90°) in which no sign is read.
///
/// An undamped linear response to a line of the forcing lies exactly at 0° or 180° from it
/// (`equ:libfor`, `equ:libtid` have no phase lag). The measured phase departs from these only
/// through what pulls the measured line: the swap sidebands λ ± kφ − ϖ that a span of 3.2 years
/// does not split from λ − ϖ (as the paper says of `tab:forlongi`), the remnant of the free
/// libration, and the frequency error of the analyses carried to the time of comparison; each
/// moves the phase by a few degrees at most here. A phase within 30° of quadrature is then not
/// the response that the sign describes: no sign is read from it rather than one that a few
/// tens of degrees more would reverse.
pub const UNDETERMINED_HALF_WIDTH_DEG: f64 = 30.0;

/// Whether a forced libration follows its forcing 2e sin M or opposes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ForcedResponseSign {
    /// In phase with the forcing: a positive amplitude of sin M.
    InPhase,
    /// In anti-phase with the forcing: a negative amplitude of sin M.
    AntiPhase,
}

impl ForcedResponseSign {
    /// +1 in phase, −1 in anti-phase: the factor of the amplitude of sin M.
    pub fn factor(self) -> f64 {
        match self {
            ForcedResponseSign::InPhase => 1.0,
            ForcedResponseSign::AntiPhase => -1.0,
        }
    }
}

/// Why no sign was read from a measured phase.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ForcedPhaseError {
    #[error(
        "the main line lies {phase_to_forcing_deg:.1}° from its forcing 2e sin M, within {UNDETERMINED_HALF_WIDTH_DEG}° of quadrature: neither in phase nor in anti-phase"
    )]
    Undetermined { phase_to_forcing_deg: f64 },
    #[error(
        "the two spans between swaps give opposite signs (main lines {first_deg:.1}° and {second_deg:.1}° from their forcing 2e sin M)"
    )]
    SpansDisagree { first_deg: f64, second_deg: f64 },
}

/// `angle_deg` brought into (−180°, 180°].
pub fn wrap_deg(angle_deg: f64) -> f64 {
    crate::units::wrap_pi(angle_deg / DEG_PER_RAD) * DEG_PER_RAD
}

/// The sign of a forced response from the phase (deg) of its line to the forcing's line: in
/// phase within 90° of 0°, in anti-phase within 90° of 180°, none within
/// [`UNDETERMINED_HALF_WIDTH_DEG`] of ±90° (nor for a non-finite phase).
pub fn forced_response_sign(phase_to_forcing_deg: f64) -> Result<ForcedResponseSign, ForcedPhaseError> {
    let phase = wrap_deg(phase_to_forcing_deg);
    let off_quadrature_deg = (phase.abs() - 90.0).abs();
    if !(off_quadrature_deg > UNDETERMINED_HALF_WIDTH_DEG) {
        return Err(ForcedPhaseError::Undetermined {
            phase_to_forcing_deg: phase,
        });
    }
    Ok(if phase.abs() < 90.0 {
        ForcedResponseSign::InPhase
    } else {
        ForcedResponseSign::AntiPhase
    })
}

/// The direction (deg, in (−180°, 180°]) of the mean of the unit vectors at `angles_deg`.
pub fn circular_mean_deg(angles_deg: &[f64]) -> f64 {
    let (sin_sum, cos_sum) = angles_deg.iter().fold((0.0, 0.0), |(s, c), a| {
        let (sin, cos) = (a / DEG_PER_RAD).sin_cos();
        (s + sin, c + cos)
    });
    sin_sum.atan2(cos_sum) * DEG_PER_RAD
}

/// The sign read on the two spans between swaps from their phases (deg): each span must give
/// a sign, and the same.
pub fn sign_on_spans(phases_to_forcing_deg: [f64; 2]) -> Result<ForcedResponseSign, ForcedPhaseError> {
    let [first, second] = phases_to_forcing_deg.map(forced_response_sign);
    let (first, second) = (first?, second?);
    if first != second {
        return Err(ForcedPhaseError::SpansDisagree {
            first_deg: wrap_deg(phases_to_forcing_deg[0]),
            second_deg: wrap_deg(phases_to_forcing_deg[1]),
        });
    }
    Ok(first)
}

/// The same line written with a non-negative frequency: a real signal's term at −ω is the
/// term at +ω with the opposite phase.
fn with_positive_frequency(term: Term) -> Term {
    if term.frequency < 0.0 {
        Term {
            frequency: -term.frequency,
            amplitude: term.amplitude.conj(),
        }
    } else {
        term
    }
}

/// Phase (rad) at `time` of a real line of a spectrum whose phases are given at `epoch`:
/// the argument of |a| cos(ω (t − epoch) + arg a).
pub fn line_phase_at_rad(term: &Term, epoch: f64, time: f64) -> f64 {
    let term = with_positive_frequency(*term);
    term.phase_rad() + term.frequency * (time - epoch)
}

/// The strongest short-period line of a spectrum (frequency beyond
/// [`SHORT_PERIOD_FLOOR_RAD_PER_YEAR`], rad/y).
pub fn main_short_period_line(spectrum: &Spectrum) -> Option<Term> {
    spectrum
        .by_amplitude()
        .into_iter()
        .find(|t| t.frequency.abs() > SHORT_PERIOD_FLOOR_RAD_PER_YEAR)
}

/// The line of `forcing` that is the line at `frequency` of a response: the nearest in
/// frequency, if within one resolution of the forcing's analysis.
pub fn matching_forcing_line(forcing: &Spectrum, frequency: f64) -> Option<Term> {
    forcing
        .terms
        .iter()
        .map(|t| with_positive_frequency(*t))
        .filter(|t| (t.frequency - frequency.abs()).abs() <= forcing.resolution)
        .min_by(|a, b| {
            (a.frequency - frequency.abs())
                .abs()
                .total_cmp(&(b.frequency - frequency.abs()).abs())
        })
}

/// Phase (deg, in (−180°, 180°]) of a response line to a forcing line, both taken at `time`
/// (each with the epoch of its spectrum).
pub fn phase_to_forcing_deg(
    response: &Term,
    response_epoch: f64,
    forcing: &Term,
    forcing_epoch: f64,
    time: f64,
) -> f64 {
    let difference =
        line_phase_at_rad(response, response_epoch, time) - line_phase_at_rad(forcing, forcing_epoch, time);
    crate::units::wrap_pi(difference) * DEG_PER_RAD
}

/// The phase (deg) of ψ as `equ:libtid` orients it from the phase of the runs' ψ.
///
/// The runs' ψ ([`crate::rotation::outputs`]) is positive when the sub-Saturn end of the long
/// axis is displaced along the motion: on an equatorial orbit ψ = λ + π − p, p the longitude of
/// the axis and λ the body's (true) longitude. The paper's is ψ = γ − 2e sin M (the text of
/// `equ:libtid`), with γ = p − π − λ_mean and 2e sin M = λ − λ_mean: ψ = p − π − λ, the opposite
/// angle. Its lines are those of the runs' ψ turned by 180°.
pub fn tidal_phase_in_paper_orientation_deg(runs_phase_deg: f64) -> f64 {
    wrap_deg(runs_phase_deg + 180.0)
}

/// The forcing 2e sin M = 2 (k sin λ − h cos λ) (deg) of `body` at the ephemeris samples with
/// start ≤ t ≤ end (days), from their osculating elements (μ = G(M♄ + m)), and the sample times
/// in Julian years from J2000.
pub fn eccentric_forcing_deg(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    (start_days, end_days): (f64, f64),
) -> Result<(Vec<f64>, Vec<f64>), RotationSectionError> {
    let (times_years, forcing_deg) =
        super::librations::osculating_elements_on(eph, model, body, (start_days, end_days))?
            .into_iter()
            .map(|(t, elements)| {
                let (sin_l, cos_l) = elements.mean_longitude_rad.sin_cos();
                (t, 2.0 * (elements.k * sin_l - elements.h * cos_l) * DEG_PER_RAD)
            })
            .unzip();
    Ok((times_years, forcing_deg))
}

/// The frequency analysis ([`FORCING_TERMS`] terms, phases at J2000 as the responses') of the
/// forcing 2e sin M of `body` on [start, end] (days).
pub fn forcing_spectrum(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    window_days: (f64, f64),
) -> Result<Spectrum, RotationSectionError> {
    let (t, forcing) = eccentric_forcing_deg(eph, model, body, window_days)?;
    naff_of(
        body,
        "2e sin M",
        real_signal(body, "2e sin M", &t, forcing)?,
        FORCING_TERMS,
    )
}

/// Phase (deg) of the response line `response` (phases at `response_epoch`, years) to its line
/// in the forcing of `body` on `window_days`, at the middle of that window.
pub(super) fn measured_phase_to_forcing_deg(
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
    body: Body,
    signal: &'static str,
    (response, response_epoch): (&Term, f64),
    window_days: (f64, f64),
) -> Result<f64, RotationSectionError> {
    let forcing = forcing_spectrum(eph, model, body, window_days)?;
    let line =
        matching_forcing_line(&forcing, response.frequency).ok_or(RotationSectionError::ForcingLine {
            body: body.name(),
            signal,
            frequency_rad_per_year: response.frequency,
            tolerance_rad_per_year: forcing.resolution,
        })?;
    let middle_years = 0.5 * (window_days.0 + window_days.1) / DAYS_PER_JULIAN_YEAR;
    Ok(phase_to_forcing_deg(
        response,
        response_epoch,
        &line,
        forcing.epoch,
        middle_years,
    ))
}

/// The measured phases of one body: γ on each span between swaps (its main line on the span
/// against the forcing on the same span) and ψ over the final run (its main line over the run
/// against the forcing over the run, in the orientation of `equ:libtid`).
pub(super) fn forced_phases_of(
    run: &BodyRotationRuns,
    gamma_main_lines: &[Term; 2],
    psi_spectrum: &Spectrum,
    eph: &SampledEphemeris,
    model: &SaturnSystemModel,
) -> Result<([f64; 2], f64), RotationSectionError> {
    let body = run.body;
    let mut gamma_deg = [0.0; 2];
    for (s, span) in SPANS_BETWEEN_SWAPS_YEARS.into_iter().enumerate() {
        gamma_deg[s] = measured_phase_to_forcing_deg(
            eph,
            model,
            body,
            "gamma",
            (&gamma_main_lines[s], 0.0),
            span_days(span),
        )?;
    }
    let psi_line = main_short_period_line(psi_spectrum).ok_or(RotationSectionError::Naff {
        body: body.name(),
        signal: "psi",
        source: NaffError::BadOption {
            name: "terms",
            reason: "no short-period term found in ψ".into(),
        },
    })?;
    let run_window_days = (
        run.outputs.first().map_or(f64::NAN, |s| s.time_days),
        run.outputs.last().map_or(f64::NAN, |s| s.time_days),
    );
    let psi_runs_deg = measured_phase_to_forcing_deg(
        eph,
        model,
        body,
        "psi",
        (&psi_line, psi_spectrum.epoch),
        run_window_days,
    )?;
    Ok((gamma_deg, tidal_phase_in_paper_orientation_deg(psi_runs_deg)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::librations::{physical_libration_amplitude, tidal_libration_amplitude};
    use crate::naff::{analyse, NaffOptions, Signal};

    /// γ and the forcing 2e sin(nt) of the linearised libration γ'' = −ω_u² (γ − 2e sin nt)
    /// (the equation `equ:libfor` solves), lightly damped so that the free libration started
    /// from rest dies out, integrated by RK4 from rest; sampled over the last fifth of the run.
    fn forced_oscillator(e: f64, n: f64, omega_u: f64) -> (f64, f64, Vec<f64>, Vec<f64>) {
        let damping = 0.01 * omega_u;
        let step = 2.0 * std::f64::consts::PI / n.max(omega_u) / 64.0;
        let steps = 200_000;
        let acceleration =
            |t: f64, g: f64, v: f64| -omega_u * omega_u * (g - 2.0 * e * (n * t).sin()) - 2.0 * damping * v;
        let (mut g, mut v) = (0.0, 0.0);
        let (mut gamma, mut forcing) = (vec![], vec![]);
        let kept_from = steps - steps / 5;
        for i in 0..steps {
            let t = i as f64 * step;
            if i >= kept_from {
                gamma.push(g);
                forcing.push(2.0 * e * (n * t).sin());
            }
            let (k1g, k1v) = (v, acceleration(t, g, v));
            let (k2g, k2v) = (
                v + 0.5 * step * k1v,
                acceleration(t + 0.5 * step, g + 0.5 * step * k1g, v + 0.5 * step * k1v),
            );
            let (k3g, k3v) = (
                v + 0.5 * step * k2v,
                acceleration(t + 0.5 * step, g + 0.5 * step * k2g, v + 0.5 * step * k2v),
            );
            let (k4g, k4v) = (
                v + step * k3v,
                acceleration(t + step, g + step * k3g, v + step * k3v),
            );
            g += step / 6.0 * (k1g + 2.0 * k2g + 2.0 * k3g + k4g);
            v += step / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        (kept_from as f64 * step, step, gamma, forcing)
    }

    /// The sign the phase measurement reads on a response sampled at `start + j·step`.
    fn measured_sign(start: f64, step: f64, response: &[f64], forcing: &[f64]) -> (ForcedResponseSign, f64) {
        let options = NaffOptions {
            max_terms: FORCING_TERMS,
            epoch: start,
            ..NaffOptions::default()
        };
        let spectrum =
            |values: &[f64]| analyse(&Signal::real(start, step, values.to_vec()).unwrap(), &options).unwrap();
        let (response, forcing) = (spectrum(response), spectrum(forcing));
        let main = response.by_amplitude()[0];
        let line = matching_forcing_line(&forcing, main.frequency).expect("the forcing line");
        let middle = 0.5 * (response.span.0 + response.span.1);
        let phase = phase_to_forcing_deg(&main, response.epoch, &line, forcing.epoch, middle);
        (forced_response_sign(phase).unwrap(), phase)
    }

    fn expected(amplitude: f64) -> ForcedResponseSign {
        if amplitude > 0.0 {
            ForcedResponseSign::InPhase
        } else {
            ForcedResponseSign::AntiPhase
        }
    }

    #[test]
    fn the_measured_sign_of_a_forced_libration_is_the_sign_of_equ_libfor_and_equ_libtid() {
        // n = 1; ω_u on both sides of the secondary resonance, among them the ratios of Janus
        // (ω_u/n ≈ 0.55) and Epimetheus (≈ 0.93), where both librations oppose the forcing.
        let (e, n) = (0.01, 1.0);
        for omega_u in [0.55, 0.93, 1.5, 3.0] {
            let (start, step, gamma, forcing) = forced_oscillator(e, n, omega_u);
            let gamma_formula = physical_libration_amplitude(e, n, omega_u).unwrap();
            let psi_formula = tidal_libration_amplitude(e, n, omega_u).unwrap();
            let (sign, phase) = measured_sign(start, step, &gamma, &forcing);
            assert_eq!(
                sign,
                expected(gamma_formula),
                "γ, ω_u/n = {omega_u}: phase {phase}°"
            );
            // Light damping shifts the phase by atan(2ζ ω_u n/|ω_u² − n²|): under 10° here.
            assert!(
                wrap_deg(phase - if gamma_formula > 0.0 { 0.0 } else { 180.0 }).abs() < 10.0,
                "{phase}"
            );
            // ψ of equ:libtid, γ − 2e sin M, and the runs' orientation of it, its opposite.
            let psi: Vec<f64> = gamma.iter().zip(&forcing).map(|(g, f)| g - f).collect();
            let (sign, phase) = measured_sign(start, step, &psi, &forcing);
            assert_eq!(
                sign,
                expected(psi_formula),
                "ψ, ω_u/n = {omega_u}: phase {phase}°"
            );
            let runs_psi: Vec<f64> = psi.iter().map(|p| -p).collect();
            let (_, runs_phase) = measured_sign(start, step, &runs_psi, &forcing);
            assert_eq!(
                forced_response_sign(tidal_phase_in_paper_orientation_deg(runs_phase)).unwrap(),
                expected(psi_formula),
                "runs' ψ, ω_u/n = {omega_u}"
            );
        }
    }

    #[test]
    fn no_sign_is_read_near_quadrature_and_the_spans_must_agree() {
        for phase in [61.0, 90.0, 119.0, -61.0, -90.0, -119.0, f64::NAN] {
            assert!(forced_response_sign(phase).is_err(), "{phase}");
        }
        for (phase, sign) in [
            (0.0, ForcedResponseSign::InPhase),
            (59.0, ForcedResponseSign::InPhase),
            (-59.0, ForcedResponseSign::InPhase),
            (121.0, ForcedResponseSign::AntiPhase),
            (180.0, ForcedResponseSign::AntiPhase),
            (-179.0, ForcedResponseSign::AntiPhase),
            (540.0, ForcedResponseSign::AntiPhase),
        ] {
            assert_eq!(forced_response_sign(phase), Ok(sign), "{phase}");
        }
        assert_eq!(sign_on_spans([179.0, -178.0]), Ok(ForcedResponseSign::AntiPhase));
        assert!(matches!(
            sign_on_spans([170.0, 10.0]),
            Err(ForcedPhaseError::SpansDisagree { .. })
        ));
        assert!((circular_mean_deg(&[179.0, -177.0]).abs() - 179.0).abs() < 1e-9);
    }

    #[test]
    fn the_runs_tidal_libration_is_the_opposite_angle_of_the_papers() {
        // Circular equatorial orbit at longitude λ, long axis at p = λ + π + δ, no wobble: the
        // paper's ψ = γ − 2e sin M = p − π − λ = δ; the runs' ψ is −δ.
        use crate::rotation::andoyer::AndoyerVariables;
        use crate::rotation::orbit_input::BodyOrbitState;
        use crate::rotation::outputs::{output_sample, PolarMotionScale};
        let polar =
            PolarMotionScale::from_satellite(Parameters::paper_default().unwrap().satellite(Body::Janus))
                .unwrap();
        let lambda: f64 = 1.1;
        let (a, v) = (150_000.0, 1.3e6);
        let orbit = BodyOrbitState {
            position_km: [a * lambda.cos(), a * lambda.sin(), 0.0],
            velocity_km_per_day: [-v * lambda.sin(), v * lambda.cos(), 0.0],
        };
        for delta in [-0.1, 0.02, 0.2] {
            let state = AndoyerVariables::from_angles(
                0.0,
                lambda + std::f64::consts::PI + delta,
                0.0,
                1.0,
                0.0,
                1e-9,
            )
            .unwrap()
            .to_modified()
            .unwrap()
            .to_array();
            let runs_psi = output_sample(0.0, &state, &orbit, &polar)
                .unwrap()
                .tidal_libration_rad;
            assert!((runs_psi + delta).abs() < 1e-8, "{runs_psi} vs −{delta}");
        }
        // So a line of the runs' ψ at phase θ is a line of the paper's ψ at θ + 180°.
        assert!((tidal_phase_in_paper_orientation_deg(10.0) + 170.0).abs() < 1e-12);
        assert!((tidal_phase_in_paper_orientation_deg(-170.0) - 10.0).abs() < 1e-12);
    }
}
