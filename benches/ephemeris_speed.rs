//! Time of the built-in ephemeris: Saturn (J2, J4, J6, perturber rings) + Janus + Epimetheus, 1950–2050 at
//! 1 h output, from the committed fitted state at J2000 (target: ≤ 3 s on one core).
//!
//! `cargo bench --bench ephemeris_speed` times the default configuration and, as the baseline, a
//! 15-min step with sweeps until round-off convergence, and prints their ratio. Variants: `-- 4:converge 2:1e-9 3:1e-12 ...` (integration steps per output hour : sweep
//! tolerance or `converge`). With `ACCURACY=1` each variant also reports the accuracy
//! measures: the largest relative energy deviation over the century and the largest position
//! difference against the same run at half the step over 50 years. No assertion: timings
//! depend on the machine; the accuracy bars are asserted in tests/ephemeris.rs.

use janus_epimetheus::ephemeris::builtin::committed_initial_elements;
use janus_epimetheus::ephemeris::nbody::SaturnSystemModel;
use janus_epimetheus::ephemeris::{
    integrate_ephemeris_with, EphemerisConfig, SampledEphemeris, SweepPolicy, DEFAULT_SWEEP_POLICY,
};
use janus_epimetheus::params::Parameters;
use janus_epimetheus::units::DAYS_PER_JULIAN_YEAR;
use std::time::Instant;

/// CPU time (user + system) of this process in seconds, from /proc/self/stat (Linux, 100 Hz
/// ticks); `None` elsewhere. On a shared machine it is a better measure than wall time.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after_name = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let user: f64 = fields.get(11)?.parse().ok()?;
    let system: f64 = fields.get(12)?.parse().ok()?;
    Some((user + system) / 100.0)
}

/// One configuration to time.
#[derive(Debug, Clone, Copy)]
struct Variant {
    steps_per_hour: u32,
    sweeps: SweepPolicy,
}

impl Variant {
    fn parse(text: &str) -> Option<Variant> {
        let (steps, sweeps) = text.split_once(':')?;
        let sweeps = if sweeps == "converge" {
            SweepPolicy::UntilConverged
        } else {
            SweepPolicy::Tolerance(sweeps.parse().ok()?)
        };
        Some(Variant {
            steps_per_hour: steps.parse().ok()?,
            sweeps,
        })
    }
    fn label(&self) -> String {
        let sweeps = match self.sweeps {
            SweepPolicy::UntilConverged => "sweeps until converged".to_string(),
            SweepPolicy::Tolerance(t) => format!("sweeps until a change ≤ {t:e}"),
        };
        format!("step {:.0} min, {sweeps}", 60.0 / self.steps_per_hour as f64)
    }
}

/// Times the century run; returns (CPU s or wall s when CPU time is unavailable, the run).
fn time_century(model: &SaturnSystemModel, initial: &[f64; 12], v: Variant) -> (f64, SampledEphemeris) {
    let config = EphemerisConfig {
        steps_per_output: v.steps_per_hour,
        ..EphemerisConfig::default()
    };
    let wall = Instant::now();
    let cpu = process_cpu_seconds();
    let (eph, summary) =
        integrate_ephemeris_with(model, initial, 0.0, &config, v.sweeps).unwrap_or_else(|e| {
            eprintln!("integration failed: {e}");
            std::process::exit(1)
        });
    let wall_s = wall.elapsed().as_secs_f64();
    let cpu_s = cpu.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    println!(
        "{}: {:.2} s CPU, {wall_s:.2} s wall ({} epochs, {} steps, {:.2} sweeps/step, {} force evaluations)",
        v.label(),
        cpu_s.unwrap_or(f64::NAN),
        eph.len(),
        summary.stats.steps,
        summary.stats.iterations as f64 / summary.stats.steps as f64,
        summary.stats.force_evaluations
    );
    (cpu_s.unwrap_or(wall_s), eph)
}

/// The accuracy measures for a variant (energy drift over the century run `eph`;
/// position difference after 50 y against the same policy at half the step).
fn accuracy(model: &SaturnSystemModel, initial: &[f64; 12], v: Variant, eph: &SampledEphemeris) {
    let e0 = model.barycentric_energy(initial);
    let drift = eph
        .states()
        .iter()
        .map(|s| ((model.barycentric_energy(s) - e0) / e0).abs())
        .fold(0.0, f64::max);
    let run = |steps_per_hour: u32, sweeps: SweepPolicy| {
        let config = EphemerisConfig {
            start_days: 0.0,
            end_days: 50.0 * DAYS_PER_JULIAN_YEAR,
            output_step_days: 0.5,
            steps_per_output: 12 * steps_per_hour,
        };
        integrate_ephemeris_with(model, initial, 0.0, &config, sweeps)
            .expect("50-year run")
            .0
    };
    let largest_difference_km = |a: &SampledEphemeris, b: &SampledEphemeris| {
        let mut worst: f64 = 0.0;
        for (a, b) in a.states().iter().zip(b.states()) {
            for o in [0, 6] {
                worst = worst.max(
                    ((a[o] - b[o]).powi(2) + (a[o + 1] - b[o + 1]).powi(2) + (a[o + 2] - b[o + 2]).powi(2))
                        .sqrt(),
                );
            }
        }
        worst
    };
    let coarse = run(v.steps_per_hour, v.sweeps);
    let half_step = largest_difference_km(&coarse, &run(2 * v.steps_per_hour, v.sweeps));
    // An independent reference: a 7.5-min step with sweeps to round-off convergence.
    let reference = largest_difference_km(&coarse, &run(8, SweepPolicy::UntilConverged));
    println!(
        "    max |ΔE/E| over 100 y: {drift:.2e}; position difference over 50 y: {:.2} m against half the step, {:.2} m against a 7.5-min converged run",
        half_step * 1e3,
        reference * 1e3
    );
}

/// Times a store and a load of the century run as a binary cache entry (what the report does
/// on its second run), in a temporary directory.
fn time_disk_cache(eph: &SampledEphemeris) {
    use janus_epimetheus::cache::{Cache, Lookup};
    let dir = std::env::temp_dir().join(format!("ephemeris-speed-cache-{}", std::process::id()));
    let cache = Cache::in_directory(&dir, false);
    let key = Cache::key("bench-ephemeris", &0u8, &()).expect("key");
    let start = Instant::now();
    cache.store_f64s(&key, &eph.to_flat_f64()).expect("store");
    let store_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let loaded = match cache.load_f64s(&key) {
        Lookup::Hit(values) => SampledEphemeris::from_flat_f64(&values).expect("layout"),
        other => panic!("cache entry not read back: {other:?}"),
    };
    let load_s = start.elapsed().as_secs_f64();
    let bytes = std::fs::metadata(cache.binary_entry_path(&key).expect("path"))
        .map(|m| m.len())
        .unwrap_or(0);
    println!(
        "binary cache entry ({:.1} MB): store {store_s:.2} s, load and check {load_s:.2} s wall ({} epochs)",
        bytes as f64 / 1e6,
        loaded.len()
    );
    let _ = std::fs::remove_dir_all(dir);
}

fn main() {
    let params = Parameters::paper_default().expect("built-in parameters");
    let model = SaturnSystemModel::from_parameters(&params).expect("model");
    let initial = committed_initial_elements()
        .expect("committed fit")
        .state(&model)
        .expect("initial state");
    let with_accuracy = std::env::var("ACCURACY").is_ok();
    let variants: Vec<Variant> = std::env::args()
        .skip(1)
        .filter_map(|a| Variant::parse(&a))
        .collect();
    if !variants.is_empty() {
        for v in variants {
            let (_, eph) = time_century(&model, &initial, v);
            if with_accuracy {
                accuracy(&model, &initial, v, &eph);
            }
        }
        return;
    }
    let default = Variant {
        steps_per_hour: EphemerisConfig::default().steps_per_output,
        sweeps: DEFAULT_SWEEP_POLICY,
    };
    let baseline = Variant {
        steps_per_hour: 4,
        sweeps: SweepPolicy::UntilConverged,
    };
    let (t_default, eph) = time_century(&model, &initial, default);
    if with_accuracy {
        accuracy(&model, &initial, default, &eph);
    }
    time_disk_cache(&eph);
    drop(eph);
    let (t_baseline, _) = time_century(&model, &initial, baseline);
    println!(
        "default / baseline time ratio: {:.3} (target: default ≤ 3 s)",
        t_default / t_baseline
    );
    // The cost of the perturber rings (`[ephemeris_model] perturber_rings`): the default run
    // above against the same configuration with the switch flipped.
    let mut flipped = params.clone();
    flipped.ephemeris_model.perturber_rings = model.rings.is_none();
    let other = SaturnSystemModel::from_parameters(&flipped).expect("model with the rings switch flipped");
    print!(
        "{} the perturber rings: ",
        if other.rings.is_some() { "with" } else { "without" }
    );
    let (t_other, _) = time_century(&other, &initial, default);
    let (t_rings, t_bare) = if other.rings.is_some() {
        (t_other, t_default)
    } else {
        (t_default, t_other)
    };
    println!("with / without rings time ratio: {:.3}", t_rings / t_bare);
}
