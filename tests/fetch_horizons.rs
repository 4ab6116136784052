//! `scripts/fetch-horizons.sh` asks HORIZONS for what `report --ephemeris horizons:DIR` reads.
//!
//! There is no network here, so the script is checked two ways:
//! 1. its `--print-request` output (the requests it would send, chunk by chunk) against what the
//!    report needs: Janus (610) in `janus.txt`, Epimetheus (611) in `epimetheus.txt`, Saturn's body
//!    centre, one uniform hourly TDB grid ([`EPHEMERIS_STEP_DAYS`]) covering every span the stages
//!    require ([`ephemeris_span_requirements`]), and chunks under HORIZONS' 90 024-line cap;
//! 2. a run on a short span with a stand-in `curl` on `PATH` that answers each request with the
//!    table HORIZONS writes for those parameters (the header entries each parameter produces:
//!    `Target body name`, `Center body name`, `Center-site name`, `Reference frame`,
//!    `Output units`, the `JDTDB` column), the states of a synthetic circular orbit. The joined
//!    files must then be read by the crate's own reader (`read_janus_epimetheus`, which validates
//!    each of those header fields) on one grid without a repeated epoch.

use janus_epimetheus::ephemeris_io::check_span;
use janus_epimetheus::ephemeris_io::horizons::read_janus_epimetheus;
use janus_epimetheus::pipeline::ephemeris::{ephemeris_span_requirements, EPHEMERIS_STEP_DAYS};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const J2000_JD: f64 = 2_451_545.0;
/// HORIZONS' cap on the lines of one table.
const HORIZONS_MAX_LINES: f64 = 90_024.0;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/fetch-horizons.sh")
}

/// One request: the body id, the file it goes to, and its parameters (values unquoted).
#[derive(Debug, Clone)]
struct Request {
    body: String,
    file: String,
    params: BTreeMap<String, String>,
}

impl Request {
    fn get(&self, key: &str) -> &str {
        self.params
            .get(key)
            .unwrap_or_else(|| panic!("request for {} has no {key}", self.file))
    }
    /// START_TIME / STOP_TIME as JD.
    fn jd(&self, key: &str) -> f64 {
        let text = self.get(key);
        text.strip_prefix("JD ")
            .unwrap_or_else(|| panic!("{key} = {text} is not `JD <number>`"))
            .parse()
            .unwrap()
    }
    /// STEP_SIZE in days (`N h`, `N m` or `N d`).
    fn step_days(&self) -> f64 {
        let text = self.get("STEP_SIZE");
        let (n, unit) = text.split_once(' ').expect("STEP_SIZE is `N unit`");
        let n: f64 = n.parse().unwrap();
        n * match unit {
            "h" => 1.0 / 24.0,
            "m" => 1.0 / 1440.0,
            "d" => 1.0,
            other => panic!("unknown step unit {other}"),
        }
    }
}

fn print_requests(extra: &[&str]) -> Vec<Request> {
    let out = Command::new("bash")
        .arg(script())
        .arg("--print-request")
        .args(extra)
        .output()
        .expect("runs bash");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|line| {
            let mut fields = line.split('\t');
            let body = fields.next().unwrap().to_string();
            let file = fields.next().unwrap().to_string();
            let params = fields
                .map(|pair| {
                    let (k, v) = pair.split_once('=').expect("KEY=VALUE");
                    (k.to_string(), v.trim_matches('\'').to_string())
                })
                .collect();
            Request { body, file, params }
        })
        .collect()
}

#[test]
fn requests_ask_for_what_the_report_reads() {
    let requests = print_requests(&[]);
    for (body, file) in [("610", "janus.txt"), ("611", "epimetheus.txt")] {
        let chunks: Vec<&Request> = requests.iter().filter(|r| r.file == file).collect();
        assert!(chunks.len() > 1, "{file}: the century is asked for in chunks");
        for r in &chunks {
            assert_eq!(r.body, body);
            assert_eq!(r.get("COMMAND"), body, "{file}: the target is NAIF {body}");
            // Geometric state vectors relative to Saturn's body centre (site 500 of body 699).
            assert_eq!(r.get("EPHEM_TYPE"), "VECTORS");
            assert_eq!(r.get("CENTER"), "500@699");
            assert_eq!(r.get("VEC_CORR"), "NONE");
            assert_eq!(r.get("VEC_TABLE"), "2");
            assert_eq!(r.get("OUT_UNITS"), "KM-S");
            assert_eq!(r.get("TIME_TYPE"), "TDB");
            assert_eq!((r.get("REF_PLANE"), r.get("REF_SYSTEM")), ("FRAME", "ICRF"));
            assert_eq!(r.get("format"), "text");
            assert!(
                (r.step_days() - EPHEMERIS_STEP_DAYS).abs() < 1e-12,
                "the report's hourly step"
            );
            let epochs = (r.jd("STOP_TIME") - r.jd("START_TIME")) / r.step_days() + 1.0;
            assert!(
                epochs + 40.0 < HORIZONS_MAX_LINES,
                "{file}: a chunk of {epochs} epochs (with its header) passes HORIZONS' cap"
            );
        }
        // The chunks abut (each starts where the previous ends) on one grid of whole steps.
        for pair in chunks.windows(2) {
            assert_eq!(pair[0].jd("STOP_TIME"), pair[1].jd("START_TIME"));
            let steps = (pair[1].jd("START_TIME") - chunks[0].jd("START_TIME")) / EPHEMERIS_STEP_DAYS;
            assert!(
                (steps - steps.round()).abs() < 1e-6,
                "chunk boundary off the hourly grid"
            );
        }
        // Together they cover every span a stage of the report needs.
        let covered = (
            chunks[0].jd("START_TIME") - J2000_JD,
            chunks.last().unwrap().jd("STOP_TIME") - J2000_JD,
        );
        check_span(file, covered, &ephemeris_span_requirements(), 1e-8).unwrap();
        // 1950-01-01 00:00 to 2050-01-01 00:00 TDB.
        assert_eq!(covered, (-18_262.5, 18_262.5));
    }
}

/// The header entries HORIZONS writes for a request's parameters (what each parameter turns into).
fn header_for(r: &Request) -> Vec<String> {
    let target = match r.get("COMMAND") {
        "610" => "Janus (610)",
        "611" => "Epimetheus (611)",
        other => panic!("unexpected target {other}"),
    };
    let (site, centre) = r.get("CENTER").split_once('@').expect("site@body");
    let centre_name = match centre {
        "699" => "Saturn (699)",
        "6" => "Saturn Barycenter (6)",
        other => panic!("unexpected centre {other}"),
    };
    let site_name = if site == "500" {
        "BODY CENTER"
    } else {
        "a site on the body"
    };
    let frame = match (r.get("REF_PLANE"), r.get("REF_SYSTEM")) {
        ("FRAME", "ICRF") => "ICRF",
        ("ECLIPTIC", "ICRF") => "Ecliptic of J2000.0",
        other => panic!("unexpected frame {other:?}"),
    };
    let scale = r.get("TIME_TYPE");
    assert_eq!(r.get("CSV_FORMAT"), "YES");
    let stars = "*".repeat(79);
    vec![
        stars.clone(),
        format!("Target body name: {target:<32}{{source: SAT441}}"),
        format!("Center body name: {centre_name:<32}{{source: DE441}}"),
        format!("Center-site name: {site_name}"),
        stars.clone(),
        format!("Output units    : {}", r.get("OUT_UNITS")),
        "Output type     : GEOMETRIC cartesian states".into(),
        format!("Reference frame : {frame}"),
        stars.clone(),
        format!("JD{scale}, Calendar Date ({scale}), X, Y, Z, VX, VY, VZ,"),
        stars,
    ]
}

/// The answer to one request: header, records of a circular orbit of radius `radius_km`, footer.
fn answer_for(r: &Request) -> String {
    let radius_km: f64 = if r.body == "610" { 151_460.0 } else { 151_410.0 };
    let gm = 3.793_127_2e7_f64;
    let n = (gm / radius_km.powi(3)).sqrt();
    let (sin_i, cos_i) = 0.3_f64.to_radians().sin_cos();
    let mut lines = header_for(r);
    lines.push("$$SOE".into());
    let (start, stop, step) = (r.jd("START_TIME"), r.jd("STOP_TIME"), r.step_days());
    let count = ((stop - start) / step).round() as usize;
    for k in 0..=count {
        let jd = start + k as f64 * step;
        let angle = n * (jd - J2000_JD) * 86_400.0;
        let (s, c) = angle.sin_cos();
        let (r_km, v_km_s) = (
            [radius_km * c, radius_km * s * cos_i, radius_km * s * sin_i],
            [
                -radius_km * n * s,
                radius_km * n * c * cos_i,
                radius_km * n * c * sin_i,
            ],
        );
        let number = |x: f64| format!("{x:.15E}");
        lines.push(format!(
            "{jd:.9}, A.D. calendar date TDB, {}, {}, {}, {}, {}, {},",
            number(r_km[0]),
            number(r_km[1]),
            number(r_km[2]),
            number(v_km_s[0]),
            number(v_km_s[1]),
            number(v_km_s[2])
        ));
    }
    lines.push("$$EOE".into());
    lines.push("*".repeat(79));
    lines.push("TDB output was requested.".into());
    lines.join("\n") + "\n"
}

/// A `curl` that logs the URL and writes the prepared answer to the request (chosen by body and
/// start time) to the `-o` file.
const FAKE_CURL: &str = r#"#!/usr/bin/env bash
set -euo pipefail
out=""; url=""
while [ $# -gt 0 ]; do
    case "$1" in
        -o) out="$2"; shift 2 ;;
        --retry) shift 2 ;;
        -*) shift ;;
        *) url="$1"; shift ;;
    esac
done
echo "$url" >> "$FAKE_HORIZONS/requests.log"
query="${url#*\?}"
decoded="$(printf '%b' "${query//%/\\x}")"
command="$(tr '&' '\n' <<< "$decoded" | sed -n "s/^COMMAND='\(.*\)'$/\1/p")"
start="$(tr '&' '\n' <<< "$decoded" | sed -n "s/^START_TIME='JD \(.*\)'$/\1/p")"
cp "$FAKE_HORIZONS/$command-$start.txt" "$out"
"#;

#[test]
fn chunks_fetched_through_curl_join_into_tables_the_reader_accepts() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fetch-horizons");
    let _ = std::fs::remove_dir_all(&dir);
    let (bin, answers, out) = (dir.join("bin"), dir.join("answers"), dir.join("jpl"));
    for d in [&bin, &answers] {
        std::fs::create_dir_all(d).unwrap();
    }
    // Three days around J2000 in chunks of one day: 73 hourly epochs per body.
    let span = [
        "--start-jd",
        "2451543.5",
        "--stop-jd",
        "2451546.5",
        "--chunk-days",
        "1",
    ];
    let requests = print_requests(&span);
    assert_eq!(requests.len(), 6);
    for r in &requests {
        let start = r.get("START_TIME").trim_start_matches("JD ").to_string();
        std::fs::write(answers.join(format!("{}-{start}.txt", r.body)), answer_for(r)).unwrap();
    }
    let curl = bin.join("curl");
    std::fs::write(&curl, FAKE_CURL).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&curl, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let run = Command::new("bash")
        .arg(script())
        .args(span)
        .arg(&out)
        .env("PATH", path)
        .env("FAKE_HORIZONS", &answers)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    // The URLs sent carry the printed parameters, percent-encoded.
    let log = std::fs::read_to_string(answers.join("requests.log")).unwrap();
    assert_eq!(log.lines().count(), 6);
    assert!(log
        .lines()
        .all(|u| u.starts_with("https://ssd.jpl.nasa.gov/api/horizons.api?format=text&COMMAND=")));
    assert!(log.contains("CENTER=%27500%40699%27") && log.contains("STEP_SIZE=%271%20h%27"));
    // The crate's reader accepts both files (target, centre, site, frame, units, time scale), on one
    // grid, every epoch once.
    let tables = read_janus_epimetheus(out.join("janus.txt"), out.join("epimetheus.txt")).unwrap();
    let times = &tables.janus.times_tdb_days_from_j2000;
    assert_eq!(times.len(), 73);
    assert!((times[0] + 1.5).abs() < 1e-9 && (times[72] - 1.5).abs() < 1e-9);
    assert!(times
        .windows(2)
        .all(|w| ((w[1] - w[0]) - EPHEMERIS_STEP_DAYS).abs() < 1e-8));
    // No temporary file left beside the tables.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["epimetheus.txt", "janus.txt"]);
}
