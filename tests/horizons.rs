//! Tests of the HORIZONS vector-table reader and of the frame rotation into Saturn's equator.
//!
//! The fixtures are written here, in HORIZONS' text formats, from synthetic Keplerian orbits given
//! in Saturn's equatorial frame. They are turned into ICRF (or J2000 ecliptic) components with an
//! axis construction made in this file — pole vector from (α0, δ0), node = ecliptic pole × Saturn
//! pole — independent of the matrices of `frames.rs`, so reading them back checks the whole chain.

use std::path::{Path, PathBuf};
use std::time::Instant;

use janus_epimetheus::ephemeris_io::horizons::{
    parse_horizons_vectors, read_horizons_saturn_equatorial, read_janus_epimetheus, HorizonsError,
    TableLayout,
};
use janus_epimetheus::frames::FrameId;

const J2000_JD: f64 = 2_451_545.0;
const AU_KM: f64 = 149_597_870.7;
const SATURN_GM_KM3_S2: f64 = 3.793_127_2e7;

/// Keplerian orbit in Saturn's equatorial frame (angles in radians).
#[derive(Clone, Copy)]
struct Orbit {
    semi_major_axis_km: f64,
    eccentricity: f64,
    inclination_rad: f64,
    node_rad: f64,
    argument_of_pericentre_rad: f64,
    mean_anomaly_at_j2000_rad: f64,
}

impl Orbit {
    fn janus_like() -> Self {
        Orbit {
            semi_major_axis_km: 151_460.0,
            eccentricity: 0.0068,
            inclination_rad: 0.163_f64.to_radians(),
            node_rad: 0.7,
            argument_of_pericentre_rad: 2.1,
            mean_anomaly_at_j2000_rad: 0.4,
        }
    }
    fn epimetheus_like() -> Self {
        Orbit {
            semi_major_axis_km: 151_410.0,
            eccentricity: 0.0098,
            inclination_rad: 0.351_f64.to_radians(),
            node_rad: -1.9,
            argument_of_pericentre_rad: 0.3,
            mean_anomaly_at_j2000_rad: 3.0,
        }
    }

    /// Position (km) and velocity (km/s) at `t_days` from J2000.
    fn state(&self, t_days: f64) -> ([f64; 3], [f64; 3]) {
        let a = self.semi_major_axis_km;
        let e = self.eccentricity;
        let n = (SATURN_GM_KM3_S2 / a.powi(3)).sqrt();
        let mean_anomaly = self.mean_anomaly_at_j2000_rad + n * t_days * 86_400.0;
        let mut ecc_anomaly = mean_anomaly;
        for _ in 0..30 {
            ecc_anomaly -=
                (ecc_anomaly - e * ecc_anomaly.sin() - mean_anomaly) / (1.0 - e * ecc_anomaly.cos());
        }
        let (sin_e, cos_e) = ecc_anomaly.sin_cos();
        let b = a * (1.0 - e * e).sqrt();
        let edot = n / (1.0 - e * cos_e);
        let perifocal_r = [a * (cos_e - e), b * sin_e, 0.0];
        let perifocal_v = [-a * sin_e * edot, b * cos_e * edot, 0.0];
        let rotate = |p: [f64; 3]| {
            let (so, co) = self.argument_of_pericentre_rad.sin_cos();
            let (sn, cn) = self.node_rad.sin_cos();
            let (si, ci) = self.inclination_rad.sin_cos();
            let x1 = co * p[0] - so * p[1];
            let y1 = so * p[0] + co * p[1];
            let (y2, z2) = (ci * y1, si * y1);
            [cn * x1 - sn * y2, sn * x1 + cn * y2, z2]
        };
        (rotate(perifocal_r), rotate(perifocal_v))
    }
}

type V3 = [f64; 3];
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalise(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}
fn distance(a: V3, b: V3) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d).sqrt()
}

/// Axes of Saturn's equatorial frame in ICRF components, built from the IAU pole (α0 = 40.589°,
/// δ0 = 83.537°) and the J2000 ecliptic pole (obliquity 84381.448″).
fn saturn_axes_in_icrf() -> [V3; 3] {
    let (alpha, delta) = (40.589_f64.to_radians(), 83.537_f64.to_radians());
    let z = [delta.cos() * alpha.cos(), delta.cos() * alpha.sin(), delta.sin()];
    let eps = (84_381.448 / 3600.0_f64).to_radians();
    let ecliptic_pole = [0.0, -eps.sin(), eps.cos()];
    let x = normalise(cross(ecliptic_pole, z));
    let y = cross(z, x);
    [x, y, z]
}

/// Axes of the J2000 ecliptic frame in ICRF components.
fn ecliptic_axes_in_icrf() -> [V3; 3] {
    let eps = (84_381.448 / 3600.0_f64).to_radians();
    [
        [1.0, 0.0, 0.0],
        [0.0, eps.cos(), eps.sin()],
        [0.0, -eps.sin(), eps.cos()],
    ]
}

/// Components in ICRF of a vector whose components on `axes` are `v`.
fn from_axes(axes: &[V3; 3], v: V3) -> V3 {
    let mut out = [0.0; 3];
    for k in 0..3 {
        for (axis, vk) in axes.iter().zip(v) {
            out[k] += axis[k] * vk;
        }
    }
    out
}

/// Components on `axes` of an ICRF vector.
fn onto_axes(axes: &[V3; 3], v: V3) -> V3 {
    [dot(axes[0], v), dot(axes[1], v), dot(axes[2], v)]
}

/// HORIZONS-style number: 16 significant digits and a two-digit signed exponent.
fn horizons_number(value: f64) -> String {
    let text = format!("{value:.15E}");
    let (mantissa, exponent) = text.split_once('E').unwrap();
    let exponent: i32 = exponent.parse().unwrap();
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}E{sign}{:02}", exponent.abs())
}

/// JD written with nine decimals, as HORIZONS prints it.
fn horizons_jd(t_days: f64) -> String {
    let jd = J2000_JD + t_days;
    let whole = jd.floor();
    let mut nanodays = ((jd - whole) * 1e9).round() as i64;
    let mut whole = whole as i64;
    if nanodays == 1_000_000_000 {
        whole += 1;
        nanodays = 0;
    }
    format!("{whole}.{nanodays:09}")
}

/// Gregorian calendar date of a JD (Meeus' algorithm), HORIZONS style.
fn calendar_date(t_days: f64) -> String {
    let jd = J2000_JD + t_days + 0.5;
    let z = jd.floor();
    let f = jd - z;
    let alpha = ((z - 1_867_216.25) / 36_524.25).floor();
    let a = z + 1.0 + alpha - (alpha / 4.0).floor();
    let b = a + 1524.0;
    let c = ((b - 122.1) / 365.25).floor();
    let d = (365.25 * c).floor();
    let e = ((b - d) / 30.6001).floor();
    let day = b - d - (30.6001 * e).floor();
    let month = if e < 14.0 { e - 1.0 } else { e - 13.0 };
    let year = if month > 2.0 { c - 4716.0 } else { c - 4715.0 };
    let seconds_of_day = f * 86_400.0;
    let months = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    format!(
        "A.D. {:04}-{}-{:02} {:02}:{:02}:{:07.4}",
        year as i64,
        months[month as usize - 1],
        day as i64,
        (seconds_of_day / 3600.0).floor() as i64,
        ((seconds_of_day % 3600.0) / 60.0).floor() as i64,
        seconds_of_day % 60.0
    )
}

#[derive(Clone, Copy, PartialEq)]
enum FixtureFrame {
    Icrf,
    Ecliptic,
}

#[derive(Clone, Copy, PartialEq)]
enum FixtureUnits {
    KmS,
    AuD,
}

/// What to write.
#[derive(Clone)]
struct Fixture {
    orbit: Orbit,
    target: &'static str,
    layout: TableLayout,
    frame: FixtureFrame,
    units: FixtureUnits,
    with_light_time: bool,
    start_days: f64,
    step_days: f64,
    epochs: usize,
}

impl Fixture {
    fn janus(layout: TableLayout) -> Self {
        Fixture {
            orbit: Orbit::janus_like(),
            target: "Janus (610)",
            layout,
            frame: FixtureFrame::Icrf,
            units: FixtureUnits::KmS,
            with_light_time: true,
            start_days: -3.0,
            step_days: 1.0 / 24.0,
            epochs: 240,
        }
    }

    fn times_days(&self) -> Vec<f64> {
        (0..self.epochs)
            .map(|i| self.start_days + i as f64 * self.step_days)
            .collect()
    }

    /// Saturn-frame states the file encodes.
    fn saturn_frame_states(&self) -> Vec<(V3, V3)> {
        self.times_days().iter().map(|&t| self.orbit.state(t)).collect()
    }

    /// The file text.
    fn text(&self) -> String {
        let saturn = saturn_axes_in_icrf();
        let ecliptic = ecliptic_axes_in_icrf();
        let (length_unit, velocity_unit) = match self.units {
            FixtureUnits::KmS => (1.0, 1.0),
            FixtureUnits::AuD => (AU_KM, AU_KM / 86_400.0),
        };
        let in_file_frame = |v: V3| {
            let icrf = from_axes(&saturn, v);
            match self.frame {
                FixtureFrame::Icrf => icrf,
                FixtureFrame::Ecliptic => onto_axes(&ecliptic, icrf),
            }
        };
        let frame_name = match self.frame {
            FixtureFrame::Icrf => "ICRF",
            FixtureFrame::Ecliptic => "Ecliptic of J2000.0",
        };
        let units_name = match self.units {
            FixtureUnits::KmS => "KM-S",
            FixtureUnits::AuD => "AU-D",
        };
        let times = self.times_days();
        let stars = "*".repeat(79);
        let mut out = String::new();
        let mut push = |line: String| {
            out.push_str(&line);
            out.push('\n');
        };
        push(stars.clone());
        push("Ephemeris / API_USER Sat Dec 12 20:00:00 2026 Pasadena, USA      / Horizons".into());
        push(stars.clone());
        push(format!(
            "Target body name: {:<32}{{source: synthetic}}",
            self.target
        ));
        push(format!(
            "Center body name: {:<32}{{source: synthetic}}",
            "Saturn (699)"
        ));
        push("Center-site name: BODY CENTER".into());
        push(stars.clone());
        push(format!("Start time      : {} TDB", calendar_date(times[0])));
        push(format!(
            "Stop  time      : {} TDB",
            calendar_date(*times.last().unwrap())
        ));
        push(format!(
            "Step-size       : {} minutes",
            (self.step_days * 1440.0).round()
        ));
        push(stars.clone());
        push("Center geodetic : 0.0,0.0,0.0                     {E-lon(deg),Lat(deg),Alt(km)}".into());
        push("Center radii    : 60268.0, 60268.0, 54364.0 km    {Equator_a, b, pole_c}".into());
        push(format!("Output units    : {units_name}"));
        push("Calendar mode   : Mixed Julian/Gregorian".into());
        push("Output type     : GEOMETRIC cartesian states".into());
        push("Output format   : 3 (position, velocity, LT, range, range-rate)".into());
        push(format!("Reference frame : {frame_name}"));
        push(stars.clone());
        let extra_names = if self.with_light_time {
            ["LT", "RG", "RR"].as_slice()
        } else {
            &[]
        };
        match self.layout {
            TableLayout::Plain => {
                push("JDTDB".into());
                push("   X     Y     Z".into());
                push("   VX    VY    VZ".into());
                if self.with_light_time {
                    push("   LT    RG    RR".into());
                }
            }
            TableLayout::Csv => {
                let mut names = vec!["JDTDB", "Calendar Date (TDB)", "X", "Y", "Z", "VX", "VY", "VZ"];
                names.extend_from_slice(extra_names);
                push(names.iter().map(|n| format!("{n:>22},")).collect::<String>());
            }
        }
        push(stars.clone());
        push("$$SOE".into());
        for (&t, (r, v)) in times.iter().zip(self.saturn_frame_states()) {
            let r = in_file_frame(r).map(|c| c / length_unit);
            let v = in_file_frame(v).map(|c| c / velocity_unit);
            let range = dot(r, r).sqrt();
            let light_time = range * length_unit / 299_792.458 / (length_unit / velocity_unit);
            let range_rate = dot(r, v) / range;
            let n = |x: f64| horizons_number(x);
            match self.layout {
                TableLayout::Plain => {
                    push(format!("{} = {} TDB ", horizons_jd(t), calendar_date(t)));
                    push(format!(
                        " X ={:>22} Y ={:>22} Z ={:>22}",
                        n(r[0]),
                        n(r[1]),
                        n(r[2])
                    ));
                    push(format!(
                        " VX={:>22} VY={:>22} VZ={:>22}",
                        n(v[0]),
                        n(v[1]),
                        n(v[2])
                    ));
                    if self.with_light_time {
                        push(format!(
                            " LT={:>22} RG={:>22} RR={:>22}",
                            n(light_time),
                            n(range),
                            n(range_rate)
                        ));
                    }
                }
                TableLayout::Csv => {
                    let mut fields = vec![horizons_jd(t), format!(" {}", calendar_date(t))];
                    fields.extend(r.iter().chain(&v).map(|&c| n(c)));
                    if self.with_light_time {
                        fields.extend([n(light_time), n(range), n(range_rate)]);
                    }
                    push(fields.iter().map(|f| format!("{f:>22},")).collect::<String>());
                }
            }
        }
        push("$$EOE".into());
        push(stars.clone());
        push("TIME".into());
        push("  Barycentric Dynamical Time (\"TDB\" or T_eph) output was requested.".into());
        out
    }
}

/// A per-test scratch directory under the target directory.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("horizons-tests")
        .join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Largest position (km) and velocity (km/s) differences between a read table and the states a
/// fixture encodes.
fn max_errors(read: &janus_epimetheus::ephemeris_io::StateTable, fixture: &Fixture) -> (f64, f64, f64) {
    let expected = fixture.saturn_frame_states();
    assert_eq!(read.len(), expected.len());
    assert_eq!(read.frame, FrameId::SaturnEquatorJ2000);
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    for (i, (r, v)) in expected.iter().enumerate() {
        worst.0 = worst.0.max(distance(read.positions_km[i], *r));
        worst.1 = worst.1.max(distance(read.velocities_km_s[i], *v));
        let t_expected = fixture.times_days()[i];
        worst.2 = worst
            .2
            .max((read.times_tdb_days_from_j2000[i] - t_expected).abs());
    }
    worst
}

const MILLIMETRE_KM: f64 = 1e-6;
/// 1 µm/s: far above the 16-digit print precision of ~10 km/s velocities (~1e-15 km/s).
const MICROMETRE_PER_SECOND_KM_S: f64 = 1e-9;
/// Half a unit of the ninth decimal of the JD, plus the rounding of the fixture's own times.
const JD_PRINT_RESOLUTION_DAYS: f64 = 1e-9;

#[test]
fn plain_icrf_table_reads_back_into_saturn_frame_to_a_millimetre() {
    let dir = scratch_dir("plain_icrf");
    let fixture = Fixture {
        epochs: 20_000,
        ..Fixture::janus(TableLayout::Plain)
    };
    let path = write(&dir, "janus.txt", &fixture.text());
    let started = Instant::now();
    let read = read_horizons_saturn_equatorial(&path).unwrap();
    let elapsed = started.elapsed();
    let (dr, dv, dt) = max_errors(&read, &fixture);
    eprintln!(
        "plain ICRF: {} epochs read in {:.1} ms; max |Δr| = {dr:.3e} km, |Δv| = {dv:.3e} km/s, |Δt| = {dt:.3e} d",
        read.len(),
        elapsed.as_secs_f64() * 1e3
    );
    assert!(dr <= MILLIMETRE_KM, "max position error {dr} km");
    assert!(dv <= MICROMETRE_PER_SECOND_KM_S, "max velocity error {dv} km/s");
    assert!(dt <= JD_PRINT_RESOLUTION_DAYS, "max time error {dt} d");
    assert_eq!(read.body, "Janus (610)");
    assert_eq!(read.centre, "Saturn (699)");
}

#[test]
fn csv_icrf_table_reads_back_into_saturn_frame_to_a_millimetre() {
    let dir = scratch_dir("csv_icrf");
    let fixture = Fixture {
        epochs: 20_000,
        ..Fixture::janus(TableLayout::Csv)
    };
    let path = write(&dir, "janus.csv", &fixture.text());
    let started = Instant::now();
    let read = read_horizons_saturn_equatorial(&path).unwrap();
    let elapsed = started.elapsed();
    let (dr, dv, dt) = max_errors(&read, &fixture);
    eprintln!(
        "CSV ICRF: {} epochs read in {:.1} ms; max |Δr| = {dr:.3e} km, |Δv| = {dv:.3e} km/s, |Δt| = {dt:.3e} d",
        read.len(),
        elapsed.as_secs_f64() * 1e3
    );
    assert!(dr <= MILLIMETRE_KM, "max position error {dr} km");
    assert!(dv <= MICROMETRE_PER_SECOND_KM_S, "max velocity error {dv} km/s");
    assert!(dt <= JD_PRINT_RESOLUTION_DAYS, "max time error {dt} d");
}

#[test]
fn ecliptic_frame_au_units_and_layouts_without_light_time_agree() {
    let dir = scratch_dir("ecliptic_au");
    let cases = [
        (
            TableLayout::Plain,
            FixtureFrame::Ecliptic,
            FixtureUnits::AuD,
            false,
        ),
        (TableLayout::Csv, FixtureFrame::Ecliptic, FixtureUnits::KmS, false),
        (TableLayout::Csv, FixtureFrame::Icrf, FixtureUnits::AuD, true),
        (TableLayout::Plain, FixtureFrame::Icrf, FixtureUnits::KmS, false),
    ];
    for (k, (layout, frame, units, with_light_time)) in cases.into_iter().enumerate() {
        let fixture = Fixture {
            frame,
            units,
            with_light_time,
            ..Fixture::janus(layout)
        };
        let text = fixture.text();
        let path = write(&dir, &format!("case{k}.txt"), &text);
        let table = parse_horizons_vectors(&text, &path).unwrap();
        assert_eq!(table.header.layout, layout);
        let expected_frame = match frame {
            FixtureFrame::Icrf => FrameId::Icrf,
            FixtureFrame::Ecliptic => FrameId::EclipticJ2000,
        };
        assert_eq!(table.header.frame, expected_frame);
        let read = table.states.rotated_to(FrameId::SaturnEquatorJ2000);
        let (dr, dv, _) = max_errors(&read, &fixture);
        eprintln!("case {k}: max |Δr| = {dr:.3e} km, |Δv| = {dv:.3e} km/s");
        assert!(dr <= MILLIMETRE_KM, "case {k}: max position error {dr} km");
        assert!(
            dv <= MICROMETRE_PER_SECOND_KM_S,
            "case {k}: max velocity error {dv} km/s"
        );
    }
}

#[test]
fn old_style_ecliptic_header_reads_like_the_new_one() {
    // Older HORIZONS headers say "ICRF/J2000.0" plus a "Coordinate systm" line for the ecliptic.
    let fixture = Fixture {
        frame: FixtureFrame::Ecliptic,
        ..Fixture::janus(TableLayout::Plain)
    };
    let text = fixture.text();
    let frame_line = line_number_of(&text, |l| l.starts_with("Reference frame"), 0);
    for system_key in ["Coordinate systm", "Coordinate system"] {
        let old_style = edit_line(&text, frame_line, |_| {
            Some(format!(
                "Reference frame : ICRF/J2000.0\n{system_key}: Ecliptic and Mean Equinox of Reference Epoch"
            ))
        });
        let old = parse_horizons_vectors(&old_style, Path::new("old.txt")).unwrap();
        let new = parse_horizons_vectors(&text, Path::new("new.txt")).unwrap();
        assert_eq!(old.header.frame, FrameId::EclipticJ2000);
        assert_eq!(old.states.positions_km, new.states.positions_km);
        assert_eq!(old.states.velocities_km_s, new.states.velocities_km_s);
    }
}

#[test]
fn equatorial_orbit_stays_in_saturn_equator_and_keeps_its_energy() {
    // An orbit in Saturn's equator (I = 0) must read back with z = 0 and vz = 0; its Kepler energy
    // v²/2 − μ/r must be the same at every epoch (the rotation is a constant orthogonal map).
    let dir = scratch_dir("equatorial");
    let orbit = Orbit {
        inclination_rad: 0.0,
        ..Orbit::janus_like()
    };
    let fixture = Fixture {
        orbit,
        ..Fixture::janus(TableLayout::Csv)
    };
    let path = write(&dir, "janus.csv", &fixture.text());
    let read = read_horizons_saturn_equatorial(&path).unwrap();
    let energy = |r: V3, v: V3| 0.5 * dot(v, v) - SATURN_GM_KM3_S2 / dot(r, r).sqrt();
    let e0 = energy(read.positions_km[0], read.velocities_km_s[0]);
    for (r, v) in read.positions_km.iter().zip(&read.velocities_km_s) {
        assert!(r[2].abs() <= MILLIMETRE_KM, "z = {} km", r[2]);
        assert!(v[2].abs() <= MICROMETRE_PER_SECOND_KM_S, "vz = {} km/s", v[2]);
        assert!(((energy(*r, *v) - e0) / e0).abs() < 1e-13);
    }
}

#[test]
fn janus_and_epimetheus_files_pair_on_one_grid() {
    let dir = scratch_dir("pair");
    let janus = Fixture::janus(TableLayout::Plain);
    let epimetheus = Fixture {
        orbit: Orbit::epimetheus_like(),
        target: "Epimetheus (611)",
        ..Fixture::janus(TableLayout::Csv)
    };
    let janus_path = write(&dir, "janus.txt", &janus.text());
    let epimetheus_path = write(&dir, "epimetheus.csv", &epimetheus.text());
    let pair = read_janus_epimetheus(&janus_path, &epimetheus_path).unwrap();
    assert_eq!(
        pair.janus.times_tdb_days_from_j2000,
        pair.epimetheus.times_tdb_days_from_j2000
    );
    assert!(max_errors(&pair.janus, &janus).0 <= MILLIMETRE_KM);
    assert!(max_errors(&pair.epimetheus, &epimetheus).0 <= MILLIMETRE_KM);

    // Swapped files: the Janus slot holds Epimetheus. The error names the target line (line 4).
    match read_janus_epimetheus(&epimetheus_path, &janus_path) {
        Err(HorizonsError::WrongTarget {
            file, line, expected, ..
        }) => {
            assert_eq!(file, epimetheus_path);
            assert_eq!(line, 4);
            assert_eq!(expected, "Janus");
        }
        other => panic!("expected WrongTarget, got {other:?}"),
    }

    // Epimetheus starting one step later: misaligned at epoch 0, at each file's first record.
    let shifted = Fixture {
        start_days: epimetheus.start_days + epimetheus.step_days,
        ..epimetheus.clone()
    };
    let shifted_path = write(&dir, "epimetheus_shifted.csv", &shifted.text());
    let first_record = |text: &str| line_after_marker(text, 1);
    match read_janus_epimetheus(&janus_path, &shifted_path) {
        Err(HorizonsError::MisalignedPair {
            janus_line,
            epimetheus_line,
            epoch_index,
            ..
        }) => {
            assert_eq!(epoch_index, 0);
            assert_eq!(janus_line, first_record(&janus.text()));
            assert_eq!(epimetheus_line, first_record(&shifted.text()));
        }
        other => panic!("expected MisalignedPair, got {other:?}"),
    }

    // Epimetheus one epoch shorter: misaligned at the missing epoch, named by its $$EOE line.
    let short = Fixture {
        epochs: epimetheus.epochs - 1,
        ..epimetheus.clone()
    };
    let short_text = short.text();
    let short_path = write(&dir, "epimetheus_short.csv", &short_text);
    match read_janus_epimetheus(&janus_path, &short_path) {
        Err(HorizonsError::MisalignedPair {
            epimetheus_line,
            epoch_index,
            ..
        }) => {
            assert_eq!(epoch_index, short.epochs);
            assert_eq!(
                epimetheus_line,
                line_number_of(&short_text, |l| l.trim() == "$$EOE", 0)
            );
        }
        other => panic!("expected MisalignedPair, got {other:?}"),
    }
}

/// 1-based number of the `nth` (0-based) line satisfying `predicate`.
fn line_number_of(text: &str, predicate: impl Fn(&str) -> bool, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| predicate(l))
        .nth(nth)
        .map(|(i, _)| i + 1)
        .expect("line not found")
}

/// 1-based number of the line `offset` lines after `$$SOE`.
fn line_after_marker(text: &str, offset: usize) -> usize {
    line_number_of(text, |l| l.trim() == "$$SOE", 0) + offset
}

/// 1-based number of the JD line of record `k` in a plain-layout text.
fn plain_record_line(text: &str, k: usize) -> usize {
    line_number_of(text, |l| l.contains(" = A.D. "), k)
}

/// The text with line `line` (1-based) replaced by `f(old line)`; `None` removes it.
fn edit_line(text: &str, line: usize, f: impl Fn(&str) -> Option<String>) -> String {
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        let new = if i + 1 == line { f(l) } else { Some(l.to_string()) };
        if let Some(new) = new {
            out.push_str(&new);
            out.push('\n');
        }
    }
    out
}

fn parse(text: &str) -> Result<(), HorizonsError> {
    parse_horizons_vectors(text, Path::new("fixture.txt")).map(|_| ())
}

#[test]
fn missing_markers_are_reported_at_end_of_file() {
    let text = Fixture::janus(TableLayout::Plain).text();
    let total_lines = text.lines().count();
    for marker in ["$$SOE", "$$EOE"] {
        let line = line_number_of(&text, |l| l.trim() == marker, 0);
        let broken = edit_line(&text, line, |_| None);
        match parse(&broken) {
            Err(HorizonsError::MissingMarker {
                line,
                marker: m,
                file,
            }) => {
                assert_eq!(m, marker);
                assert_eq!(line, total_lines - 1);
                assert_eq!(file, Path::new("fixture.txt"));
            }
            other => panic!("{marker}: expected MissingMarker, got {other:?}"),
        }
    }
}

#[test]
fn truncated_lines_and_records_name_their_line() {
    // Plain: the position line of record 7 lost its Z field.
    let plain = Fixture::janus(TableLayout::Plain).text();
    let position_line = plain_record_line(&plain, 7) + 1;
    let cut = edit_line(&plain, position_line, |l| {
        Some(l[..l.find(" Z =").unwrap()].to_string())
    });
    match parse(&cut) {
        Err(HorizonsError::TruncatedLine { line, expected, .. }) => {
            assert_eq!((line, expected.as_str()), (position_line, "Z"));
        }
        other => panic!("expected TruncatedLine, got {other:?}"),
    }
    // Plain: a value missing after its `=`.
    let cut = edit_line(&plain, position_line, |l| {
        Some(l[..l.find(" Y =").unwrap() + 4].to_string())
    });
    match parse(&cut) {
        Err(HorizonsError::TruncatedLine { line, expected, .. }) => {
            assert_eq!((line, expected.as_str()), (position_line, "Y"));
        }
        other => panic!("expected TruncatedLine, got {other:?}"),
    }
    // Plain: the file stops after the position line of the last record.
    let fixture = Fixture {
        with_light_time: false,
        ..Fixture::janus(TableLayout::Plain)
    };
    let text = fixture.text();
    let last_record = plain_record_line(&text, fixture.epochs - 1);
    let cut = edit_line(&text, last_record + 2, |_| None);
    let end_line = line_number_of(&cut, |l| l.trim() == "$$EOE", 0);
    match parse(&cut) {
        Err(HorizonsError::TruncatedRecord {
            line,
            record_line,
            expected,
            ..
        }) => {
            assert_eq!((line, record_line, expected), (end_line, last_record, "VX"));
        }
        other => panic!("expected TruncatedRecord, got {other:?}"),
    }
    // CSV: row 12 stops after VX.
    let csv = Fixture::janus(TableLayout::Csv).text();
    let row = line_after_marker(&csv, 13);
    let cut = edit_line(&csv, row, |l| {
        Some(l.split(',').take(6).collect::<Vec<_>>().join(","))
    });
    match parse(&cut) {
        Err(HorizonsError::TruncatedLine { line, expected, .. }) => {
            assert_eq!((line, expected.as_str()), (row, "VY"));
        }
        other => panic!("expected TruncatedLine, got {other:?}"),
    }
}

#[test]
fn non_numeric_fields_name_field_and_line() {
    let plain = Fixture::janus(TableLayout::Plain).text();
    let velocity_line = plain_record_line(&plain, 3) + 2;
    let broken = edit_line(&plain, velocity_line, |l| {
        let start = l.find("VY=").unwrap() + 3;
        Some(format!(
            "{} 1.2.3E+00 {}",
            &l[..start],
            &l[l.find(" VZ=").unwrap()..]
        ))
    });
    match parse(&broken) {
        Err(HorizonsError::NonNumericField {
            line, field, text, ..
        }) => {
            assert_eq!(
                (line, field.as_str(), text.as_str()),
                (velocity_line, "VY", "1.2.3E+00")
            );
        }
        other => panic!("expected NonNumericField, got {other:?}"),
    }
    let csv = Fixture::janus(TableLayout::Csv).text();
    let row = line_after_marker(&csv, 5);
    let broken = edit_line(&csv, row, |l| Some(l.replacen("245154", "24x154", 1)));
    match parse(&broken) {
        Err(HorizonsError::NonNumericField { line, field, .. }) => {
            assert_eq!((line, field.as_str()), (row, "JDTDB"));
        }
        other => panic!("expected NonNumericField, got {other:?}"),
    }
}

#[test]
fn repeated_and_missing_epochs_are_refused_at_their_record() {
    // A repeated epoch (as when two HORIZONS chunks overlap): non-monotonic at the repeat.
    let csv = Fixture::janus(TableLayout::Csv).text();
    let row = line_after_marker(&csv, 31);
    let repeated = edit_line(&csv, row, |l| Some(format!("{l}\n{l}")));
    match parse(&repeated) {
        Err(HorizonsError::NonMonotonicTime {
            line,
            previous_jd_tdb,
            jd_tdb,
            ..
        }) => {
            assert_eq!(line, row + 1);
            assert_eq!(previous_jd_tdb, jd_tdb);
        }
        other => panic!("expected NonMonotonicTime, got {other:?}"),
    }
    // Records in decreasing order from the start.
    let plain = Fixture::janus(TableLayout::Plain).text();
    let lines: Vec<&str> = plain.lines().collect();
    let (first, second) = (plain_record_line(&plain, 0), plain_record_line(&plain, 1));
    let mut swapped: Vec<&str> = lines[..first - 1].to_vec();
    swapped.extend_from_slice(&lines[second - 1..second + 3]);
    swapped.extend_from_slice(&lines[first - 1..first + 3]);
    swapped.extend_from_slice(&lines[second + 3..]);
    match parse(&(swapped.join("\n") + "\n")) {
        Err(HorizonsError::NonMonotonicTime { line, .. }) => assert_eq!(line, second),
        other => panic!("expected NonMonotonicTime, got {other:?}"),
    }
    // A missing epoch (plain record 50 removed): gap at the record that follows it.
    let record_50 = plain_record_line(&plain, 50);
    let mut gapped = plain.clone();
    for _ in 0..4 {
        gapped = edit_line(&gapped, record_50, |_| None);
    }
    match parse(&gapped) {
        Err(HorizonsError::GappedTime {
            line,
            step_days,
            first_step_days,
            ..
        }) => {
            assert_eq!(line, record_50);
            assert!((step_days / first_step_days - 2.0).abs() < 1e-6);
        }
        other => panic!("expected GappedTime, got {other:?}"),
    }
}

#[test]
fn header_problems_name_their_line() {
    let text = Fixture::janus(TableLayout::Plain).text();
    let centre_line = line_number_of(&text, |l| l.starts_with("Center body name"), 0);
    for centre in ["Saturn Barycenter (6)", "Sun (10)", "Titan"] {
        let broken = edit_line(&text, centre_line, |_| {
            Some(format!("Center body name: {centre}"))
        });
        match parse(&broken) {
            Err(HorizonsError::WrongCentre { line, found, .. }) => {
                assert_eq!((line, found.as_str()), (centre_line, centre));
            }
            other => panic!("{centre}: expected WrongCentre, got {other:?}"),
        }
    }
    // Saturn without its id is accepted.
    let plain_name = edit_line(&text, centre_line, |_| Some("Center body name: Saturn".into()));
    assert!(parse(&plain_name).is_ok());

    let site_line = line_number_of(&text, |l| l.starts_with("Center-site name"), 0);
    let topocentric = edit_line(&text, site_line, |_| {
        Some("Center-site name: (user defined site below)".into())
    });
    assert!(matches!(parse(&topocentric), Err(HorizonsError::WrongCentre { line, .. }) if line == site_line));

    let frame_line = line_number_of(&text, |l| l.starts_with("Reference frame"), 0);
    let broken = edit_line(&text, frame_line, |_| {
        Some("Reference frame : FK4/B1950.0".into())
    });
    match parse(&broken) {
        Err(HorizonsError::UnknownFrame { line, found, .. }) => {
            assert_eq!((line, found.as_str()), (frame_line, "FK4/B1950.0"));
        }
        other => panic!("expected UnknownFrame, got {other:?}"),
    }
    // Old-style header: ICRF/J2000.0 plus a coordinate-system line (ecliptic accepted, body
    // equator of date refused).
    let old_style = edit_line(&text, frame_line, |_| {
        Some("Reference frame : ICRF/J2000.0\nCoordinate systm: Body mean equator and node of date".into())
    });
    match parse(&old_style) {
        Err(HorizonsError::UnknownFrame { line, .. }) => assert_eq!(line, frame_line + 1),
        other => panic!("expected UnknownFrame, got {other:?}"),
    }

    let units_line = line_number_of(&text, |l| l.starts_with("Output units"), 0);
    let broken = edit_line(&text, units_line, |_| Some("Output units    : AU-S".into()));
    match parse(&broken) {
        Err(HorizonsError::UnsupportedUnits { line, found, .. }) => {
            assert_eq!((line, found.as_str()), (units_line, "AU-S"));
        }
        other => panic!("expected UnsupportedUnits, got {other:?}"),
    }

    let record_line = plain_record_line(&text, 9);
    let broken = edit_line(&text, record_line, |l| Some(l.replace(" TDB", " TT")));
    match parse(&broken) {
        Err(HorizonsError::UnsupportedTimeScale { line, found, .. }) => {
            assert_eq!((line, found.as_str()), (record_line, "TT"));
        }
        other => panic!("expected UnsupportedTimeScale, got {other:?}"),
    }
    let label_line = line_number_of(&text, |l| l.trim() == "JDTDB", 0);
    let broken = edit_line(&text, label_line, |_| Some("JDUT".into()));
    assert!(
        matches!(parse(&broken), Err(HorizonsError::UnsupportedTimeScale { line, .. }) if line == label_line)
    );

    let soe_line = line_number_of(&text, |l| l.trim() == "$$SOE", 0);
    let no_centre = edit_line(&text, centre_line, |_| None);
    match parse(&no_centre) {
        Err(HorizonsError::MissingHeader { line, entry, .. }) => {
            assert_eq!((line, entry), (soe_line - 1, "Center body name"));
        }
        other => panic!("expected MissingHeader, got {other:?}"),
    }
}

#[test]
fn unreadable_file_names_its_path() {
    let path = scratch_dir("missing").join("no-such-file.txt");
    match read_horizons_saturn_equatorial(&path) {
        Err(err @ HorizonsError::Io { .. }) => {
            assert!(err.to_string().contains("no-such-file.txt"))
        }
        other => panic!("expected Io, got {other:?}"),
    }
}

/// The CSV text with the numeric fields of every data row mapped by `f(column index, value)`
/// (columns counted from 0: JDTDB, calendar date, X, Y, Z, VX, VY, VZ, ...).
fn map_csv_numbers(text: &str, f: impl Fn(usize, f64) -> f64) -> String {
    let (start, end) = (
        line_number_of(text, |l| l.trim() == "$$SOE", 0),
        line_number_of(text, |l| l.trim() == "$$EOE", 0),
    );
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        let number = i + 1;
        if number > start && number < end {
            let fields: Vec<String> = l
                .split(',')
                .enumerate()
                .map(|(c, field)| match field.trim().parse::<f64>() {
                    Ok(v) if c >= 2 => format!("{:>22}", horizons_number(f(c, v))),
                    _ => field.to_string(),
                })
                .collect();
            out.push_str(&fields.join(","));
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    out
}

#[test]
fn csv_row_with_a_stray_comma_is_refused_naming_both_counts() {
    let fixture = Fixture::janus(TableLayout::Csv);
    let text = fixture.text();
    let names_line = line_after_marker(&text, 0) - 2;
    let row = line_after_marker(&text, 12);
    // A comma typed inside X: `-1.234E+05` becomes `-1.2,34E+05`, shifting every later column.
    let shifted = edit_line(&text, row, |l| {
        let fields: Vec<&str> = l.split(',').collect();
        let x = fields[2].trim();
        let broken_x = format!("{},{}", &x[..4], &x[4..]);
        let mut out: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
        out[2] = broken_x;
        Some(out.join(","))
    });
    match parse(&shifted) {
        Err(HorizonsError::FieldCount {
            file,
            line,
            names_line: n,
            expected,
            found,
        }) => {
            assert_eq!(file, Path::new("fixture.txt"));
            assert_eq!((line, n, expected, found), (row, names_line, 11, 12));
        }
        other => panic!("expected FieldCount, got {other:?}"),
    }
}

#[test]
fn daily_sampling_is_refused_naming_step_and_period() {
    // The orbital period is 16.7 h: a daily table has fewer than two samples per orbit.
    let daily = Fixture {
        step_days: 1.0,
        epochs: 40,
        ..Fixture::janus(TableLayout::Csv)
    };
    let text = daily.text();
    match parse(&text) {
        Err(
            ref error @ HorizonsError::CoarseSampling {
                line,
                step_days,
                period_days,
                first_radius_km,
                min_samples_per_orbit,
                ..
            },
        ) => {
            assert_eq!(line, line_after_marker(&text, 2));
            assert_eq!(step_days, 1.0);
            let hours = period_days * 24.0;
            assert!((16.0..17.5).contains(&hours), "period {hours} h");
            assert!((first_radius_km / 151_460.0 - 1.0).abs() < 0.01);
            assert_eq!(
                min_samples_per_orbit,
                janus_epimetheus::ephemeris_io::MIN_SAMPLES_PER_ORBIT
            );
            let message = error.to_string();
            assert!(
                message.contains("24.0000 h") && message.contains("km³/s²"),
                "{message}"
            );
        }
        other => panic!("expected CoarseSampling, got {other:?}"),
    }
    // The paper's hourly step and a 30-min step pass; 2 h (8.3 samples per orbit) does not.
    for (step_hours, accepted) in [(0.5, true), (1.0, true), (2.0, false)] {
        let fixture = Fixture {
            step_days: step_hours / 24.0,
            epochs: 60,
            ..Fixture::janus(TableLayout::Plain)
        };
        let result = parse(&fixture.text());
        assert_eq!(result.is_ok(), accepted, "{step_hours} h: {result:?}");
    }
}

#[test]
fn one_record_at_zero_or_thousand_km_is_refused_at_its_line_and_epoch() {
    let fixture = Fixture::janus(TableLayout::Plain);
    let text = fixture.text();
    for (k, radius_km) in [(30, 0.0), (30, 1000.0), (0, 1000.0), (fixture.epochs - 1, 0.0)] {
        let record_line = plain_record_line(&text, k);
        let edited = edit_line(&text, record_line + 1, |_| {
            let x = horizons_number(radius_km);
            let zero = horizons_number(0.0);
            Some(format!(" X ={x:>22} Y ={zero:>22} Z ={zero:>22}"))
        });
        match parse(&edited) {
            Err(HorizonsError::Outlier {
                line,
                jd_tdb,
                quantity,
                value,
                isolated,
                ..
            }) => {
                assert_eq!(line, record_line, "record {k}");
                assert!((jd_tdb - (J2000_JD + fixture.times_days()[k])).abs() < 1e-6);
                assert_eq!((quantity, value), ("radius", radius_km));
                assert_eq!(isolated, k != fixture.epochs - 1, "record {k}");
            }
            other => panic!("record {k} at {radius_km} km: expected Outlier, got {other:?}"),
        }
    }
    // A speed outlier in the CSV layout: record 17's velocity doubled.
    let csv = Fixture::janus(TableLayout::Csv).text();
    let row = line_after_marker(&csv, 18);
    let fast = edit_line(&csv, row, |l| {
        let mut fields: Vec<String> = l.split(',').map(|f| f.to_string()).collect();
        for field in &mut fields[5..8] {
            *field = horizons_number(2.0 * field.trim().parse::<f64>().unwrap());
        }
        Some(fields.join(","))
    });
    match parse(&fast) {
        Err(HorizonsError::Outlier { line, quantity, .. }) => assert_eq!((line, quantity), (row, "speed")),
        other => panic!("expected a speed Outlier, got {other:?}"),
    }
}

#[test]
fn unbound_states_name_file_line_and_epoch() {
    // Every velocity × 1.5: v² = 2.25 GM/a > 2 GM/r, no jump between records, no elliptic
    // elements from the first record on.
    let text = map_csv_numbers(&Fixture::janus(TableLayout::Csv).text(), |c, v| {
        if (5..8).contains(&c) {
            1.5 * v
        } else {
            v
        }
    });
    match parse_horizons_vectors(&text, Path::new("dir/janus.txt")) {
        Err(
            ref error @ HorizonsError::Elements {
                ref file,
                line,
                jd_tdb,
                ref source,
            },
        ) => {
            assert_eq!(file, Path::new("dir/janus.txt"));
            assert_eq!(line, line_after_marker(&text, 1));
            assert!((jd_tdb - (J2000_JD - 3.0)).abs() < 1e-6);
            assert!(matches!(
                source,
                janus_epimetheus::elements::ElementsError::NotElliptic { .. }
            ));
            let message = error.to_string();
            assert!(
                message.starts_with(&format!("dir/janus.txt:{line}:")),
                "{message}"
            );
        }
        other => panic!("expected Elements, got {other:?}"),
    }
}

#[test]
fn a_short_table_says_which_stage_needs_how_much() {
    use janus_epimetheus::ephemeris_io::to_sampled_ephemeris;
    use janus_epimetheus::pipeline::ephemeris::{check_ephemeris_span, ephemeris_span_requirements};
    let dir = scratch_dir("short_span");
    let janus = Fixture::janus(TableLayout::Csv);
    let epimetheus = Fixture {
        orbit: Orbit::epimetheus_like(),
        target: "Epimetheus (611)",
        ..Fixture::janus(TableLayout::Csv)
    };
    let j = write(&dir, "janus.txt", &janus.text());
    let e = write(&dir, "epimetheus.txt", &epimetheus.text());
    let tables = read_janus_epimetheus(&j, &e).unwrap();
    let (start, end) = tables.span_days().unwrap();
    assert_eq!(start, janus.times_days()[0]);
    assert!((end - janus.times_days()[janus.epochs - 1]).abs() < 1e-9);
    let eph = to_sampled_ephemeris(&tables).unwrap();
    let error = check_ephemeris_span("horizons:short", &eph).unwrap_err();
    let stages: Vec<&str> = error.unmet.iter().map(|r| r.stage).collect();
    assert_eq!(stages, ["orbital-motion", "rotation"]);
    assert_eq!(error.unmet, ephemeris_span_requirements());
    let message = error.to_string();
    assert!(
        message.starts_with("horizons:short covers")
            && message.contains("stage `orbital-motion` needs 1950.00–2050.00")
            && message.contains("stage `rotation` needs 1998.50–2005.70"),
        "{message}"
    );
    // A span covering the requirements passes.
    let requirements = ephemeris_span_requirements();
    let paper = (requirements[0].start_days, requirements[0].end_days);
    assert!(janus_epimetheus::ephemeris_io::check_span("x", paper, &requirements, 1e-8).is_ok());
    let short_by_a_day = (paper.0 + 1.0, paper.1);
    let error =
        janus_epimetheus::ephemeris_io::check_span("x", short_by_a_day, &requirements, 1e-8).unwrap_err();
    assert_eq!(error.unmet.len(), 1);
    assert_eq!(error.unmet[0].stage, "orbital-motion");
}

#[test]
fn cache_identity_follows_the_files_contents_and_names_a_deleted_file() {
    use janus_epimetheus::pipeline::ephemeris::{ephemeris_cache_identity, EphemerisSourceError};
    use janus_epimetheus::pipeline::EphemerisChoice;
    let dir = scratch_dir("cache_identity");
    let janus = Fixture::janus(TableLayout::Csv);
    let epimetheus = Fixture {
        orbit: Orbit::epimetheus_like(),
        target: "Epimetheus (611)",
        ..Fixture::janus(TableLayout::Csv)
    };
    let j = write(&dir, "janus.txt", &janus.text());
    let e = write(&dir, "epimetheus.txt", &epimetheus.text());
    let choice = EphemerisChoice::Horizons(dir.clone());
    let original = ephemeris_cache_identity(&choice).unwrap();
    assert_eq!(ephemeris_cache_identity(&choice).unwrap(), original);
    // Same size, one digit changed (the fast path on size and time must not hide it).
    let text = janus.text();
    let edited = text.replacen("E+05", "E+04", 1);
    assert_eq!(edited.len(), text.len());
    std::fs::write(&j, &edited).unwrap();
    let after_edit = ephemeris_cache_identity(&choice).unwrap();
    assert_ne!(after_edit, original);
    std::fs::write(&j, "garbage\n").unwrap();
    let after_garbage = ephemeris_cache_identity(&choice).unwrap();
    assert_ne!(after_garbage, original);
    assert_ne!(after_garbage, after_edit);
    std::fs::write(&j, &text).unwrap();
    assert_eq!(ephemeris_cache_identity(&choice).unwrap(), original);
    // Deleted: an error naming the file.
    std::fs::remove_file(&e).unwrap();
    let error = ephemeris_cache_identity(&choice).unwrap_err();
    match &error {
        EphemerisSourceError::Horizons(HorizonsError::Io { file, .. }) => assert_eq!(file, &e),
        _ => panic!("expected HorizonsError::Io, got {error}"),
    }
    assert!(error.to_string().contains(&e.display().to_string()), "{error}");
}
