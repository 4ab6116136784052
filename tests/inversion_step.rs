//! The ABM step of the inversion's forward runs (src/inversion/forward.rs): the full-model |γ|
//! of one sample per body (the `tab:param` moments) and of Epimetheus near the top of its
//! prior, at every step multiple that keeps the 3-hour outputs, against the default 1/96 d.
//! Prints the table of step against |γ| and the cost of a run; asserts that the step the
//! inversion uses for each body is the longest candidate that converges |γ| to 1e-4 relative at
//! both of the body's points (a failed run is not converged).
//! The ephemeris and section 2 come from the report's cache (.cache/), computed when absent.

use janus_epimetheus::inversion::forward::{
    full_model_gamma, inversion_step, nominal_c_minus_a_over_c, StepMultiple, STEP_CONVERGENCE_RELATIVE,
};
use janus_epimetheus::paper::monte_carlo::{Sampling, StudyPlan};
use janus_epimetheus::params::Body;
use janus_epimetheus::pipeline::Pipeline;

#[test]
fn the_inversion_step_converges_gamma_to_1e_4() {
    let pipeline = Pipeline::paper_default().expect("the paper's parameters");
    let mut longest = [StepMultiple(12); 2];
    let points = [
        (Body::Janus, 0.100),
        (Body::Janus, 0.130),
        (Body::Epimetheus, 0.296),
        (Body::Epimetheus, 0.320),
    ];
    println!("step (min)  body        (B−A)/C   |γ| (deg)          relative to 15 min   s/run");
    for (body, x) in points {
        let ctx = pipeline
            .study_context(body, 1, Sampling::SplitNormal, StudyPlan::default())
            .expect("study");
        let k = nominal_c_minus_a_over_c(pipeline.params(), body);
        let mut reference = None;
        let mut converged_up_to = StepMultiple(1);
        let mut unbroken = true;
        for m in StepMultiple::CANDIDATES {
            let t = std::time::Instant::now();
            let outcome = full_model_gamma(&ctx, x, k, m);
            let seconds = t.elapsed().as_secs_f64();
            let Some(g) = outcome.abs_gamma_deg() else {
                println!(
                    "{:>9.0}   {:<10}  {x:.3}     failed: {outcome:?}",
                    m.step_days() * 1440.0,
                    body.name()
                );
                unbroken = false;
                continue;
            };
            let r = *reference.get_or_insert(g);
            let relative = (g - r).abs() / r;
            println!(
                "{:>9.0}   {:<10}  {x:.3}     {g:.12}   {relative:.2e}            {seconds:.3}",
                m.step_days() * 1440.0,
                body.name()
            );
            unbroken &= relative <= STEP_CONVERGENCE_RELATIVE;
            if unbroken {
                converged_up_to = m;
            }
        }
        let b = Body::BOTH.iter().position(|c| *c == body).unwrap();
        longest[b] = longest[b].min(converged_up_to);
    }
    for (b, body) in Body::BOTH.into_iter().enumerate() {
        println!(
            "{}: longest step converged to {STEP_CONVERGENCE_RELATIVE:e} at both points: {} min",
            body.name(),
            longest[b].step_days() * 1440.0
        );
        assert_eq!(inversion_step(body), longest[b], "{}", body.name());
    }
}
