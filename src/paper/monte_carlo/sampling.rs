//! The draws of the Monte Carlo study (module [`super`]): the seed and random stream of each
//! sample, the split normal (or uniform) draw of a `tab:observ` value within its bars, and the
//! inputs of one sample: (B − A)/C, for Janus the semi-axes into (C − A)/C through `equ:cma`,
//! and the moments, J2 and C22 that follow (`equ:moments`). Nothing here runs the model.

use crate::analytic::error_propagation::c_minus_a_over_c_ellipsoid;
use crate::params::{
    Body, ObservedBody, Parameters, ParamsError, Satellite, Uncertain, OBSERVATION_AGREEMENT_SIGMAS,
};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// How a `tab:observ` value is drawn within its bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Split normal, σ− = minus and σ+ = plus, truncated at ±3σ (the default; see [`super`]).
    SplitNormal,
    /// Uniform on [value − minus, value + plus].
    Uniform,
}

/// A sampling name that is neither `split-normal` nor `uniform`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown sampling `{0}`; expected split-normal or uniform")]
pub struct UnknownSampling(pub String);

impl std::str::FromStr for Sampling {
    type Err = UnknownSampling;
    fn from_str(s: &str) -> Result<Self, UnknownSampling> {
        match s {
            "split-normal" => Ok(Sampling::SplitNormal),
            "uniform" => Ok(Sampling::Uniform),
            _ => Err(UnknownSampling(s.to_string())),
        }
    }
}

impl std::fmt::Display for Sampling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Sampling::SplitNormal => "split-normal",
            Sampling::Uniform => "uniform",
        })
    }
}

/// The 32-byte seed of sample `index` of `body`: SHA-256 of a tag, the master seed, the body's
/// name and the index (little-endian).
pub fn sample_seed(master_seed: u64, body: Body, index: u64) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(b"janus-epimetheus/uncertainty_mc/v1");
    h.update(master_seed.to_le_bytes());
    h.update(body.name().as_bytes());
    h.update(index.to_le_bytes());
    h.finalize().into()
}

/// The random stream of one sample.
pub fn sample_rng(master_seed: u64, body: Body, index: u64) -> ChaCha20Rng {
    ChaCha20Rng::from_seed(sample_seed(master_seed, body, index))
}

/// A uniform number in (0, 1] (53 random bits).
fn unit_open_closed(rng: &mut impl RngCore) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

/// |z| of a standard normal z conditioned on |z| ≤ `bound` (Box–Muller, rejection).
pub(super) fn half_normal_within(rng: &mut impl RngCore, bound: f64) -> f64 {
    loop {
        let (u1, u2) = (unit_open_closed(rng), unit_open_closed(rng));
        let z = ((-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()).abs();
        if z <= bound {
            return z;
        }
    }
}

/// One draw of `u` by `sampling`.
pub fn draw(u: &Uncertain, sampling: Sampling, rng: &mut impl RngCore) -> f64 {
    match sampling {
        Sampling::Uniform => u.lower() + (u.plus + u.minus) * (1.0 - unit_open_closed(rng)),
        Sampling::SplitNormal => {
            // The two halves share the peak density, so the lower one holds σ−/(σ− + σ+).
            let lower_side = (1.0 - unit_open_closed(rng)) * (u.plus + u.minus) < u.minus;
            let z = half_normal_within(rng, OBSERVATION_AGREEMENT_SIGMAS);
            if lower_side {
                u.value - u.minus * z
            } else {
                u.value + u.plus * z
            }
        }
    }
}

/// The drawn inputs of one sample and the moments derived from them (moments in units of MR²,
/// the ratios and J2, C22 dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleInputs {
    pub b_minus_a_over_c: f64,
    pub c_minus_a_over_c: f64,
    /// The semi-axes drawn for `equ:cma` (Janus only).
    pub semi_axes_km: Option<[f64; 3]>,
    pub a_over_mr2: f64,
    pub b_over_mr2: f64,
    pub c_over_mr2: f64,
    pub j2: f64,
    pub c22: f64,
}

/// Sets the moments of `sat` to the ratios (B − A)/C = `x` and, for Janus, (C − A)/C = `k`,
/// with J2 and C22 from the moments: Janus keeps its C, Epimetheus its B and C (its (C − A)/C
/// follows x). Shared by the Monte Carlo draws and the inversion's forward runs.
pub fn set_moment_ratios(sat: &mut Satellite, body: Body, x: f64, k: f64) {
    match body {
        Body::Janus => {
            sat.a_over_mr2 = sat.c_over_mr2 * (1.0 - k);
            sat.b_over_mr2 = sat.a_over_mr2 + x * sat.c_over_mr2;
        }
        Body::Epimetheus => sat.a_over_mr2 = sat.b_over_mr2 - x * sat.c_over_mr2,
    }
    sat.j2 = sat.j2_from_moments();
    sat.c22 = sat.c22_from_moments();
}

/// Janus' (C − A)/C of one sample: semi-axes drawn in their bars (redrawn until a ≥ b ≥ c, the
/// central ones after 1000 tries) through `equ:cma`, shifted to the model's `base` value.
/// Returns (C − A)/C (NaN when `equ:cma` refuses the axes) and the axes.
fn drawn_c_minus_a_over_c(
    observed: &ObservedBody,
    base: f64,
    sampling: Sampling,
    rng: &mut impl RngCore,
) -> (f64, [f64; 3]) {
    let mut axes = None;
    for _ in 0..1000 {
        let abc = [
            draw(&observed.a_km, sampling, rng),
            draw(&observed.b_km, sampling, rng),
            draw(&observed.c_km, sampling, rng),
        ];
        if abc[0] >= abc[1] && abc[1] >= abc[2] {
            axes = Some(abc);
            break;
        }
    }
    let abc = axes.unwrap_or([observed.a_km.value, observed.b_km.value, observed.c_km.value]);
    let central = c_minus_a_over_c_ellipsoid(observed.a_km.value, observed.b_km.value, observed.c_km.value);
    let drawn = c_minus_a_over_c_ellipsoid(abc[0], abc[1], abc[2]);
    let k = match (central, drawn) {
        (Ok(c0), Ok(c1)) => base + (c1 - c0),
        _ => f64::NAN,
    };
    (k, abc)
}

/// Draws the inputs of one sample (see [`super`]) and returns them with the varied parameter
/// set, validated like `data/parameters.toml` (a set that fails is returned with its inputs and
/// the validation's error).
pub fn draw_inputs(
    params: &Parameters,
    body: Body,
    sampling: Sampling,
    rng: &mut impl RngCore,
) -> Result<(SampleInputs, Parameters), (SampleInputs, Box<ParamsError>)> {
    let observed = params.observed(body).clone();
    let x = draw(&observed.b_minus_a_over_c, sampling, rng);
    let mut varied = params.clone();
    let base = params.satellite(body).clone();
    let (k, axes) = match body {
        Body::Janus => {
            let (k, abc) = drawn_c_minus_a_over_c(&observed, base.c_minus_a_over_c(), sampling, rng);
            (k, Some(abc))
        }
        Body::Epimetheus => ((base.c_over_mr2 - base.b_over_mr2) / base.c_over_mr2 + x, None),
    };
    let sat = varied.satellite_mut(body);
    set_moment_ratios(sat, body, x, k);
    let inputs = SampleInputs {
        b_minus_a_over_c: x,
        c_minus_a_over_c: k,
        semi_axes_km: axes,
        a_over_mr2: sat.a_over_mr2,
        b_over_mr2: sat.b_over_mr2,
        c_over_mr2: sat.c_over_mr2,
        j2: sat.j2,
        c22: sat.c22,
    };
    match varied.validate(&format!("uncertainty sample of {}", body.name())) {
        Ok(()) => Ok((inputs, varied)),
        Err(e) => Err((inputs, Box::new(e))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sampling_reads_its_own_name_and_refuses_another() {
        for s in [Sampling::SplitNormal, Sampling::Uniform] {
            assert_eq!(s.to_string().parse::<Sampling>().unwrap(), s);
        }
        assert_eq!(
            "gaussian".parse::<Sampling>().unwrap_err().to_string(),
            "unknown sampling `gaussian`; expected split-normal or uniform"
        );
    }

    #[test]
    fn split_normal_puts_the_right_mass_on_each_side_and_truncates() {
        let u = Uncertain {
            value: 0.296,
            plus: 0.019,
            minus: 0.027,
        };
        let mut rng = ChaCha20Rng::from_seed([3; 32]);
        let draws: Vec<f64> = (0..40_000)
            .map(|_| draw(&u, Sampling::SplitNormal, &mut rng))
            .collect();
        let below = draws.iter().filter(|&&x| x < u.value).count() as f64 / draws.len() as f64;
        assert!((below - 0.027 / 0.046).abs() < 0.01, "lower mass {below}");
        assert!(draws
            .iter()
            .all(|&x| x >= u.value - 3.0 * u.minus && x <= u.value + 3.0 * u.plus));
        // Below the lower 1σ end: the lower side's share times P(1 < |z| ≤ 3)/P(|z| ≤ 3) = 0.3155.
        let tail = draws.iter().filter(|&&x| x < u.lower()).count() as f64 / draws.len() as f64;
        assert!(
            (tail - 0.027 / 0.046 * 0.315_45).abs() < 0.006,
            "lower tail {tail}"
        );
        let tail = draws.iter().filter(|&&x| x > u.upper()).count() as f64 / draws.len() as f64;
        assert!(
            (tail - 0.019 / 0.046 * 0.315_45).abs() < 0.006,
            "upper tail {tail}"
        );
        let mut rng = ChaCha20Rng::from_seed([4; 32]);
        assert!((0..1000)
            .map(|_| draw(&u, Sampling::Uniform, &mut rng))
            .all(|x| x >= u.lower() && x <= u.upper()));
    }

    #[test]
    fn a_sample_draws_the_same_inputs_whatever_the_order() {
        let params = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            let forward: Vec<SampleInputs> = (0..40)
                .map(|k| {
                    draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(11, body, k))
                        .unwrap()
                        .0
                })
                .collect();
            for k in (0..40).rev().step_by(3) {
                let again = draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(11, body, k))
                    .unwrap()
                    .0;
                assert_eq!(again, forward[k as usize]);
            }
            assert_ne!(forward[0], forward[1]);
        }
    }

    #[test]
    fn drawn_moments_are_consistent() {
        let params = Parameters::paper_default().unwrap();
        for body in Body::BOTH {
            for k in 0..50 {
                let (i, varied) =
                    draw_inputs(&params, body, Sampling::SplitNormal, &mut sample_rng(1, body, k)).unwrap();
                let s = varied.satellite(body);
                assert!((s.b_minus_a_over_c() - i.b_minus_a_over_c).abs() < 1e-14);
                assert!((s.c_minus_a_over_c() - i.c_minus_a_over_c).abs() < 1e-14);
                assert_eq!(s.c_over_mr2, params.satellite(body).c_over_mr2);
                assert!((s.c22 - (s.b_over_mr2 - s.a_over_mr2) / 4.0).abs() < 1e-15);
            }
        }
    }
}
