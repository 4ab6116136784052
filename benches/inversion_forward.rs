//! Cost of one forward run of the inversion (src/inversion/forward.rs): the damped start and the
//! 9-year run at the body's inversion step, |γ| on the two plateaus. Prints seconds per run on
//! one thread for each body.
//!
//! `cargo bench --bench inversion_forward [-- RUNS]` (default 4 per body). The ephemeris and
//! section 2 come from the report's cache (.cache/), computed first when absent.

use janus_epimetheus::inversion::forward::{full_model_gamma, inversion_step, nominal_c_minus_a_over_c};
use janus_epimetheus::paper::monte_carlo::{Sampling, StudyPlan};
use janus_epimetheus::params::Body;
use janus_epimetheus::pipeline::Pipeline;

fn main() {
    let runs: usize = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(4);
    let pipeline = Pipeline::paper_default().expect("the paper's parameters");
    for body in Body::BOTH {
        let ctx = pipeline
            .study_context(body, 1, Sampling::SplitNormal, StudyPlan::default())
            .expect("study");
        let x = pipeline.params().observed(body).b_minus_a_over_c.value;
        let k = nominal_c_minus_a_over_c(pipeline.params(), body);
        let step = inversion_step(body);
        let t = std::time::Instant::now();
        let mut gamma = None;
        for _ in 0..runs {
            gamma = full_model_gamma(&ctx, x, k, step).abs_gamma_deg();
        }
        println!(
            "{}: {:.3} s per forward run on one thread (step {:.0} min, |γ| = {gamma:?}°)",
            body.name(),
            t.elapsed().as_secs_f64() / runs as f64,
            step.step_days() * 1440.0
        );
    }
}
