//! Cost of one sample of the full-model uncertainty study (src/paper/monte_carlo/):
//! the damped start, the 9-year final run on the spline of the built-in ephemeris, the excited
//! run for T_u and the frequency analyses. Prints seconds per sample on one thread and the
//! throughput on all cores (rayon), for each body.
//!
//! `cargo bench --bench uncertainty_sample [-- SAMPLES]` (default 8 per body). The ephemeris and
//! section 2 come from the report's cache (.cache/), computed first when absent.

use janus_epimetheus::paper::monte_carlo::{run_sample, SampleOutcome, Sampling, StudyPlan};
use janus_epimetheus::params::Body;
use janus_epimetheus::pipeline::Pipeline;
use rayon::prelude::*;

fn main() {
    let samples: u64 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(8);
    let cache = janus_epimetheus::report::default_cache_dir();
    let clock = std::time::Instant::now();
    let pipeline = Pipeline::paper_default().expect("the paper's parameters");
    pipeline.orbital_summary().expect("ephemeris and section 2");
    println!(
        "inputs (ephemeris + section 2, from {}): {:.1} s",
        cache.display(),
        clock.elapsed().as_secs_f64()
    );
    for body in Body::BOTH {
        let study = pipeline
            .study_context(body, 1, Sampling::SplitNormal, StudyPlan::default())
            .expect("study");
        let t = std::time::Instant::now();
        let serial: Vec<_> = (0..samples).map(|k| run_sample(&study, k)).collect();
        let one_thread = t.elapsed().as_secs_f64() / samples as f64;
        let t = std::time::Instant::now();
        let parallel: Vec<_> = (samples..2 * samples)
            .into_par_iter()
            .map(|k| run_sample(&study, k))
            .collect();
        let all = t.elapsed().as_secs_f64();
        let failed = serial
            .iter()
            .chain(&parallel)
            .filter(|r| matches!(r.outcome, SampleOutcome::Failed { .. }))
            .count();
        println!(
            "{}: {one_thread:.3} s per sample on one thread; {:.2} samples/s on {} threads ({failed} of {} failed, a failure stops early)",
            body.name(),
            samples as f64 / all,
            rayon::current_num_threads(),
            2 * samples
        );
    }
}
