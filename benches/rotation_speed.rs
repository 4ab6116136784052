//! Speed of a rotation run: one body (Epimetheus, the fastest free mode), 100 years on a
//! Keplerian precessing orbit, ABM10 at the default step, hourly output. Target ≤ 10 s on one core.
//!
//! Run with `cargo bench --bench rotation_speed` (optionally `-- YEARS` for a shorter span).
//!
//! `cargo bench --bench rotation_speed -- section` times the whole of section 3 instead, on the
//! built-in ephemeris: the ephemeris and section 2 (its inputs), then for each body the naive,
//! damped, reverse, final and excited passes, then all the analyses. Target ≤ 60 s.
//!
//! `cargo bench --bench rotation_speed -- gradient` times the right-hand side alone, by automatic
//! differentiation and by the hand-written gradient, in turns on the same states, and prints the
//! ratio of their times (the speed-up the long runs get from the hand gradient).

use janus_epimetheus::params::{Body, Parameters};
use janus_epimetheus::rotation::equilibrium::{naive_start, EquilibriumTarget};
use janus_epimetheus::rotation::hamiltonian::RotationModel;
use janus_epimetheus::rotation::linear::CircularPrecessingOrbit;
use janus_epimetheus::rotation::orbit_input::KeplerianPrecessingOrbit;
use janus_epimetheus::rotation::runs::{RotationRun, RunSettings, DEFAULT_STEP_DAYS};

/// Times section 3 (see the module notes) and prints each phase.
fn section() {
    use janus_epimetheus::ephemeris::builtin::{builtin_ephemeris, committed_initial_elements};
    use janus_epimetheus::ephemeris::EphemerisConfig;
    use janus_epimetheus::paper::orbital_motion::{orbital_motion_artifacts, TermBudget};
    use janus_epimetheus::paper::rotation::{rotation_artifacts, run_body, RotationSetup};
    let params = Parameters::paper_default().expect("built-in parameters");
    let clock = std::time::Instant::now();
    let (eph, _, model) = builtin_ephemeris(
        &params,
        &committed_initial_elements().expect("fit"),
        &EphemerisConfig::default(),
    )
    .expect("ephemeris");
    let (_, summary) = orbital_motion_artifacts(&eph, &model, 3, &TermBudget::default()).expect("section 2");
    let inputs = clock.elapsed().as_secs_f64();
    let setup = RotationSetup::default();
    let mut runs = vec![];
    let mut run_seconds = vec![];
    for body in Body::BOTH {
        let t = std::time::Instant::now();
        runs.push(run_body(&params, &eph, &summary, body, &setup, &mut |_, _| {}).expect("runs"));
        run_seconds.push(t.elapsed().as_secs_f64());
    }
    let t = std::time::Instant::now();
    let runs: [_; 2] = [runs[0].clone(), runs[1].clone()];
    let (artifacts, _) = rotation_artifacts(&runs, &eph, &model, &summary).expect("analyses");
    let analyses = t.elapsed().as_secs_f64();
    println!("section 3 inputs (ephemeris + section 2): {inputs:.1} s");
    for (run, seconds) in runs.iter().zip(&run_seconds) {
        println!(
            "{}: all passes {seconds:.1} s (final 100-year pass {:.1} s)",
            run.body.name(),
            run.final_pass_seconds
        );
    }
    println!("analyses ({} artifacts): {analyses:.1} s", artifacts.len());
    println!(
        "section 3 on one core: {:.1} s (target ≤ 60 s; the report runs the two bodies on two threads)",
        run_seconds.iter().sum::<f64>() + analyses
    );
}

/// Times the two right-hand sides of the same model and orbit, alternating batches so that a
/// noisy machine slows both alike, and prints each per evaluation and their ratio.
fn gradient(model: RotationModel, orbit: KeplerianPrecessingOrbit, start: [f64; 6]) {
    use janus_epimetheus::rotation::hamiltonian::RotationEquations;
    let mut equations = RotationEquations::new(model, orbit);
    let mut dydt = [0.0; 6];
    let (mut automatic_s, mut hand_s, batches, per_batch) = (0.0, 0.0, 20, 5_000);
    for _ in 0..batches {
        let t = std::time::Instant::now();
        for k in 0..per_batch {
            equations
                .derivative(k as f64 * 0.01, &start, &mut dydt)
                .expect("derivative");
        }
        automatic_s += t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        for k in 0..per_batch {
            equations
                .fast_derivative(k as f64 * 0.01, &start, &mut dydt)
                .expect("derivative");
        }
        hand_s += t.elapsed().as_secs_f64();
    }
    let count = f64::from(batches * per_batch);
    println!(
        "right-hand side: automatic differentiation {:.3} µs, hand gradient {:.3} µs per evaluation; ratio {:.2}",
        1e6 * automatic_s / count,
        1e6 * hand_s / count,
        automatic_s / hand_s
    );
}

fn main() {
    if std::env::args().any(|a| a == "section") {
        section();
        return;
    }
    let years: f64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(100.0);
    let body = Body::Epimetheus;
    let n = 3304.0143 / 365.25;
    let node_rate = -13.04 / 365.25;
    let inclination = 6e-3;
    let params = Parameters::paper_default().expect("built-in parameters");
    let model = RotationModel::from_parameters(&params, body, n).expect("model");
    let circular = CircularPrecessingOrbit::from_mean_motion(
        n,
        node_rate,
        inclination,
        &model.saturn.expect("Saturn field"),
    )
    .expect("orbit");
    let span_days = (years * 365.25 / DEFAULT_STEP_DAYS / 24.0).round() * 24.0 * DEFAULT_STEP_DAYS;
    let orbit = KeplerianPrecessingOrbit {
        semi_major_axis_km: circular.radius_km,
        eccentricity: 0.01,
        inclination_rad: inclination,
        mean_motion_rad_per_day: n,
        mean_longitude_at_epoch_rad: 0.3,
        node_at_epoch_rad: 1.1,
        node_rate_rad_per_day: node_rate,
        pericentre_at_epoch_rad: -0.7,
        pericentre_rate_rad_per_day: 13.09 / 365.25,
        epoch_days: 0.0,
        span_days: (0.0, span_days),
    };
    let target = EquilibriumTarget::cassini_state_1(&model, n, node_rate, inclination).expect("equilibrium");
    let start = naive_start(&orbit, 0.0, &target).expect("start");
    if std::env::args().any(|a| a == "gradient") {
        gradient(model, orbit, start);
        return;
    }
    let mut settings = RunSettings::new(0.0, span_days);
    settings.output_every_steps = (1.0 / 24.0 / DEFAULT_STEP_DAYS).round() as u64;
    let mut run = RotationRun::new(model, orbit, settings).expect("run settings");
    let mut last_percent = 0;
    let out = run
        .forward(start, |p| {
            let percent = (p.fraction * 10.0).floor() as i32;
            if percent > last_percent {
                last_percent = percent;
                eprint!("{}% ", percent * 10);
            }
        })
        .expect("run");
    eprintln!();
    println!(
        "rotation run, {} over {:.1} years (step {:.6} d, {} samples): {:.2} s, {} right-hand-side evaluations ({:.3} µs each)",
        body.name(),
        span_days / 365.25,
        DEFAULT_STEP_DAYS,
        out.times_days.len(),
        out.elapsed_seconds,
        out.evaluations,
        1e6 * out.elapsed_seconds / out.evaluations as f64
    );
}
