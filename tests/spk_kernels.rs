//! SPK kernels made here: the built-in ephemeris exported as SPK type 13 and read
//! back; big-endian copies; kernels refused with their own message (no Janus, truncated,
//! corrupted summary, transfer format); bytes flipped at random.
//!
//! The tests of the DAF layer (`janus_epimetheus::ephemeris_io::daf`) run in every build; those
//! that read states through `anise` need the cargo feature `spk`
//! (`cargo test --release --locked --features spk --test spk_kernels`).

use std::path::Path;
use std::sync::OnceLock;

use janus_epimetheus::ephemeris::builtin::{parse_fit, EMBEDDED_FIT_TOML};
use janus_epimetheus::ephemeris::fit::FitResult;
use janus_epimetheus::ephemeris::nbody::SaturnSystemModel;
use janus_epimetheus::ephemeris_io::daf::{
    open_spk_bytes, spk_type13_bytes, to_byte_order, ByteOrder, DafError, DigestCheck, RECORD_BYTES,
};
use janus_epimetheus::ephemeris_io::spk_export::{builtin_spk_export, spk_comments, SpkExport};
use janus_epimetheus::params::Parameters;
use janus_epimetheus::units::DAYS_PER_JULIAN_YEAR;

fn model_and_fit() -> &'static (SaturnSystemModel, FitResult) {
    static CELL: OnceLock<(SaturnSystemModel, FitResult)> = OnceLock::new();
    CELL.get_or_init(|| {
        let params = Parameters::paper_default().unwrap();
        let model = SaturnSystemModel::from_parameters(&params).unwrap();
        let fit = parse_fit(EMBEDDED_FIT_TOML, "built-in fit").unwrap();
        (model, fit)
    })
}

/// The built-in ephemeris exported over `days` days from 2003.0 (a span the fitted state was
/// integrated across), states every `step_hours`.
fn export(days: f64, step_hours: f64) -> SpkExport {
    let (model, fit) = model_and_fit();
    let state = fit.fitted.state(model).unwrap();
    let from = 3.0 * DAYS_PER_JULIAN_YEAR;
    builtin_spk_export(model, &state, from, from + days, step_hours / 24.0).unwrap()
}

fn kernel_bytes(export: &SpkExport, order: ByteOrder) -> Vec<u8> {
    let (model, fit) = model_and_fit();
    spk_type13_bytes(&export.segments, &spk_comments(model, fit, export), order).unwrap()
}

/// The export used by the reading tests: 60 days every hour (the default step).
fn two_month_export() -> &'static SpkExport {
    static CELL: OnceLock<SpkExport> = OnceLock::new();
    CELL.get_or_init(|| export(60.0, 1.0))
}

#[test]
fn interpolation_error_of_the_export_step_converges_and_is_below_a_metre_at_one_hour() {
    // Hermite of degree 15 through 8 states: the error at the halfway epochs falls steeply
    // with the step (printed below for 60 days from 2003.0, Janus and Epimetheus).
    let errors_m: Vec<(f64, f64)> = [4.0, 3.0, 2.0, 1.5, 1.0]
        .iter()
        .map(|&h| (h, export(60.0, h).max_interpolation_error_km * 1e3))
        .collect();
    for (h, e) in &errors_m {
        eprintln!("SPK step {h} h: max interpolation error {e:.3e} m");
    }
    for pair in errors_m.windows(2) {
        assert!(pair[1].1 < pair[0].1, "no convergence: {errors_m:?}");
    }
    let at_default = errors_m[4].1;
    assert!(at_default <= 1.0, "1 h step: {at_default} m");
    assert_eq!(two_month_export().max_interpolation_error_km * 1e3, at_default);
}

#[test]
fn exported_kernel_reads_back_its_segments_in_both_byte_orders() {
    let export = two_month_export();
    let little = kernel_bytes(export, ByteOrder::LittleIeee);
    let big = kernel_bytes(export, ByteOrder::BigIeee);
    assert_eq!(
        to_byte_order(Path::new("big"), &little, ByteOrder::BigIeee).unwrap(),
        big
    );
    let (a, b) = (
        open_spk_bytes(Path::new("little.bsp"), &little).unwrap(),
        open_spk_bytes(Path::new("big.bsp"), &big).unwrap(),
    );
    assert_eq!(
        (a.order_on_disk, b.order_on_disk),
        (ByteOrder::LittleIeee, ByteOrder::BigIeee)
    );
    assert_eq!(
        (a.digest, b.digest),
        (DigestCheck::Verified, DigestCheck::Verified)
    );
    assert_eq!(a.native_bytes, b.native_bytes);
    assert_eq!(a.segments, b.segments);
    let ids: Vec<(i32, i32, i32, i32)> = a
        .segments
        .iter()
        .map(|s| (s.target, s.centre, s.frame, s.data_type))
        .collect();
    assert_eq!(ids, [(610, 699, 1, 13), (611, 699, 1, 13)]);
    assert!(
        a.comments.contains("This is NOT a JPL ephemeris"),
        "{}",
        a.comments
    );
    assert!(
        a.comments.contains("Interpolation error, measured"),
        "{}",
        a.comments
    );
}

#[test]
fn binary_writes_the_kernel_in_either_byte_order_with_the_measured_error_in_its_comments() {
    let dir = tempfile::tempdir().unwrap();
    let mut kernels = Vec::new();
    for (name, extra) in [("little.bsp", None), ("big.bsp", Some("--spk-big-endian"))] {
        let path = dir.path().join(name);
        let mut args = vec![
            "--export-spk",
            path.to_str().unwrap(),
            "--from",
            "2000",
            "--to",
            "2000.02",
        ];
        args.extend(extra);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_ephemeris"))
            .args(&args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(
            err.contains("interpolation error at the 175 halfway epochs: at most"),
            "{err}"
        );
        kernels.push(open_spk_bytes(&path, &std::fs::read(&path).unwrap()).unwrap());
    }
    let (little, big) = (&kernels[0], &kernels[1]);
    assert_eq!(
        (little.order_on_disk, big.order_on_disk),
        (ByteOrder::LittleIeee, ByteOrder::BigIeee)
    );
    assert_eq!(little.native_bytes, big.native_bytes);
    // 2000.0 to 2000.02 (7.305 d) every hour: 176 states from J2000.
    assert_eq!(little.segments[0].start_tdb_s, 0.0);
    assert_eq!(little.segments[0].end_tdb_s, 175.0 * 3600.0);
    assert!(
        little
            .comments
            .contains("states every 1 h from 2000-01-01 12:00 TDB to 2000-01-08 19:00 TDB"),
        "{}",
        little.comments
    );
    // No temporary file is left beside the kernels.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["big.bsp", "little.bsp"]);
}

/// A copy of `bytes` whose first summary's end address points past the end of the file.
fn with_summary_past_the_end(bytes: &[u8]) -> (Vec<u8>, usize) {
    let kernel = open_spk_bytes(Path::new("k"), bytes).unwrap();
    let fward = i32::from_le_bytes(bytes[76..80].try_into().unwrap()) as usize;
    let first_summary = (fward - 1) * RECORD_BYTES + 3 * 8;
    let end_address_offset = first_summary + 16 + 5 * 4;
    let past = (bytes.len() / 8 + 10) as i32;
    let mut corrupted = bytes.to_vec();
    corrupted[end_address_offset..end_address_offset + 4].copy_from_slice(&past.to_le_bytes());
    assert_eq!(
        kernel.segments[0].end_address + 1,
        kernel.segments[1].start_address
    );
    (corrupted, fward)
}

#[test]
fn truncated_corrupted_and_transfer_files_are_refused_each_with_its_own_message() {
    let bytes = kernel_bytes(two_month_export(), ByteOrder::LittleIeee);
    let records = bytes.len() / RECORD_BYTES;
    let file = Path::new("/data/k.bsp");

    let truncated = &bytes[..bytes.len() - RECORD_BYTES - 100];
    assert_eq!(
        open_spk_bytes(file, truncated).unwrap_err().to_string(),
        format!(
            "/data/k.bsp: truncated: {} bytes hold {} whole 1024-byte records and 924 bytes of a partial one, but the file record's first free address (word {}) needs {records} records",
            truncated.len(),
            records - 2,
            i32::from_le_bytes(bytes[84..88].try_into().unwrap())
        )
    );

    let (corrupted, fward) = with_summary_past_the_end(&bytes);
    let err = open_spk_bytes(file, &corrupted).unwrap_err();
    let first_data_word = (fward + 1) * 128 + 1;
    assert_eq!(
        err.to_string(),
        format!(
            "/data/k.bsp: summary record {fward}, segment 1 (610 relative to 699): its data addresses {first_data_word}–{} are not an increasing range between word {first_data_word} (after its name record) and the end of the file (word {})",
            bytes.len() / 8 + 10,
            bytes.len() / 8
        )
    );

    let transfer = b"DAFETF NAIF DAF ENCODED TRANSFER FILE\n'DAF/SPK '\n'2'\n'6'\n";
    assert_eq!(
        open_spk_bytes(file, transfer).unwrap_err().to_string(),
        "/data/k.bsp: a DAF transfer file (`DAFETF`, text for moving kernels between machines), not a binary kernel; convert it with NAIF's `tobin` first"
    );

    let mut pck = bytes.clone();
    pck[..8].copy_from_slice(b"DAF/PCK ");
    assert_eq!(
        open_spk_bytes(file, &pck).unwrap_err().to_string(),
        "/data/k.bsp: a DAF of kind `DAF/PCK` (binary PCK: orientation of a body), not an SPK ephemeris (`DAF/SPK`)"
    );
    let mut vax = bytes.clone();
    vax[88..96].copy_from_slice(b"VAX-GFLT");
    assert_eq!(
        open_spk_bytes(file, &vax).unwrap_err().to_string(),
        "/data/k.bsp: the file record's binary format is `VAX-GFLT`, neither `LTL-IEEE` nor `BIG-IEEE` (convert the kernel with NAIF's `bingo` or `toxfr`/`tobin` on the machine that wrote it)"
    );
    assert!(matches!(
        open_spk_bytes(file, b"%PDF-1.5 not a kernel"),
        Err(DafError::NotDaf { found, .. }) if found == "%PDF-1.5"
    ));
    // A number changed after export: the digest of the comment area no longer matches.
    let mut altered = bytes.clone();
    let last_data_byte = bytes.len() - RECORD_BYTES / 2;
    altered[last_data_byte] ^= 0x01;
    assert!(matches!(
        open_spk_bytes(file, &altered),
        Err(DafError::DigestMismatch { .. })
    ));
}

/// Flips one byte (XOR with a non-zero value) at a position drawn from a seeded generator.
fn flipped(bytes: &[u8], case: u64) -> (Vec<u8>, usize, u8) {
    // SplitMix64 (Steele, Lea, Flood 2014): a fixed sequence per case.
    let mut z = case.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    let position = (z % bytes.len() as u64) as usize;
    let mask = ((z >> 40) % 255 + 1) as u8;
    let mut out = bytes.to_vec();
    out[position] ^= mask;
    (out, position, mask)
}

#[test]
fn daf_layer_never_panics_on_a_flipped_byte_and_accepts_only_harmless_flips() {
    // A short kernel (1 day every 2 h) so that the flips spread over every record kind.
    let export = export(1.0, 2.0);
    let bytes = kernel_bytes(&export, ByteOrder::LittleIeee);
    let reference = open_spk_bytes(Path::new("k"), &bytes).unwrap();
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..5000 {
        let (mutated, position, mask) = flipped(&bytes, case);
        match open_spk_bytes(Path::new("k"), &mutated) {
            Ok(kernel) => {
                accepted += 1;
                // Whatever is accepted has the reference's numbers: a flip in characters only.
                assert_eq!(
                    kernel
                        .segments
                        .iter()
                        .map(|s| (
                            s.target,
                            s.centre,
                            s.start_address,
                            s.end_address,
                            s.start_tdb_s.to_bits(),
                            s.end_tdb_s.to_bits()
                        ))
                        .collect::<Vec<_>>(),
                    reference
                        .segments
                        .iter()
                        .map(|s| (
                            s.target,
                            s.centre,
                            s.start_address,
                            s.end_address,
                            s.start_tdb_s.to_bits(),
                            s.end_tdb_s.to_bits()
                        ))
                        .collect::<Vec<_>>(),
                    "case {case}: byte {position} ^ {mask:#x}"
                );
                let fward = i32::from_le_bytes(bytes[76..80].try_into().unwrap()) as usize;
                assert_eq!(
                    kernel.native_bytes[(fward - 1) * RECORD_BYTES..],
                    reference.native_bytes[(fward - 1) * RECORD_BYTES..],
                    "case {case}: byte {position}"
                );
            }
            Err(_) => refused += 1,
        }
    }
    eprintln!("DAF flips: {accepted} accepted (characters), {refused} refused of 5000");
    assert!(accepted > 0 && refused > 0);
}

#[cfg(feature = "spk")]
mod through_anise {
    use super::*;
    use janus_epimetheus::ephemeris::export::ExportSpan;
    use janus_epimetheus::ephemeris::integrate_ephemeris;
    use std::path::PathBuf;

    fn temp_kernel(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }
    use janus_epimetheus::ephemeris_io::spk::{
        read_spk_janus_epimetheus, OpenedKernels, SpkError, UniformSampling,
    };
    use janus_epimetheus::ephemeris_io::JanusEpimetheusTables;
    use janus_epimetheus::frames::{rotate_vector, rotation_between, FrameId};

    /// Every half step of the export's span: its nodes and the halfway epochs.
    fn hourly_inside(export: &SpkExport) -> UniformSampling {
        let epochs = &export.segments[0].epochs_tdb_s;
        UniformSampling {
            start_tdb_days_from_j2000: epochs[0] / 86_400.0,
            step_days: export.step_days / 2.0,
            epochs: 2 * (epochs.len() - 1) + 1,
        }
    }

    fn states(tables: &JanusEpimetheusTables) -> Vec<[f64; 6]> {
        let mut out = Vec::new();
        for t in [&tables.janus, &tables.epimetheus] {
            for (r, v) in t.positions_km.iter().zip(&t.velocities_km_s) {
                out.push([r[0], r[1], r[2], v[0], v[1], v[2]]);
            }
        }
        out
    }

    #[test]
    fn round_trip_through_anise_agrees_with_the_hermite_of_the_export_and_the_integration() {
        let export = two_month_export();
        let dir = tempfile::tempdir().unwrap();
        let path = temp_kernel(
            dir.path(),
            "builtin.bsp",
            &kernel_bytes(export, ByteOrder::LittleIeee),
        );
        let sampling = hourly_inside(export);
        let read = read_spk_janus_epimetheus(std::slice::from_ref(&path), &sampling).unwrap();
        let to_saturn = rotation_between(FrameId::Icrf, FrameId::SaturnEquatorJ2000);
        let (mut from_own_hermite_km, mut from_integration_km) = (0.0_f64, 0.0_f64);
        let times = sampling.times_tdb_days_from_j2000();
        for (body, table) in [&read.janus, &read.epimetheus].into_iter().enumerate() {
            let segment = &export.segments[body];
            for (i, &t) in times.iter().enumerate() {
                let own = segment.hermite_state(t * 86_400.0).unwrap();
                let own_r = rotate_vector(&to_saturn, [own[0], own[1], own[2]]);
                let d: f64 = (0..3)
                    .map(|k| (table.positions_km[i][k] - own_r[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                from_own_hermite_km = from_own_hermite_km.max(d);
            }
        }
        // Against the integration the export was made from (outputs every 30 min, the same
        // configuration as `builtin_spk_export` chooses): nodes and halfway epochs alike.
        let (model, fit) = model_and_fit();
        let from = 3.0 * DAYS_PER_JULIAN_YEAR;
        let span = ExportSpan {
            from_days: from,
            to_days: from + 60.0,
            step_days: 1.0 / 48.0,
        };
        let (config, _) = span.integration(1.0 / 48.0).unwrap();
        let (eph, _) = integrate_ephemeris(model, &fit.fitted.state(model).unwrap(), 0.0, &config).unwrap();
        let mut compared = 0;
        for (body, table) in [&read.janus, &read.epimetheus].into_iter().enumerate() {
            for (i, &t) in times.iter().enumerate() {
                let k = ((t - eph.time_days(0)) * 48.0).round() as usize;
                assert!((eph.time_days(k) - t).abs() < 1e-9);
                let s = eph.states()[k];
                let d: f64 = (0..3)
                    .map(|c| (table.positions_km[i][c] - s[6 * body + c]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                from_integration_km = from_integration_km.max(d);
                compared += 1;
            }
        }
        eprintln!("anise vs integration at {compared} half-hourly epochs: {from_integration_km:.3e} km");
        eprintln!(
            "anise vs own Hermite: {from_own_hermite_km:.3e} km; measured interpolation error {:.3e} km",
            export.max_interpolation_error_km
        );
        assert!(from_own_hermite_km < 1e-6, "{from_own_hermite_km} km");
        assert!(from_integration_km <= export.max_interpolation_error_km + from_own_hermite_km);
        assert!(from_integration_km <= 1e-3, "{from_integration_km} km");
    }

    #[test]
    fn big_endian_copy_reads_to_bit_identical_states() {
        let export = two_month_export();
        let dir = tempfile::tempdir().unwrap();
        let little = kernel_bytes(export, ByteOrder::LittleIeee);
        let big_by_writer = kernel_bytes(export, ByteOrder::BigIeee);
        let big_by_converter = to_byte_order(Path::new("little"), &little, ByteOrder::BigIeee).unwrap();
        assert_eq!(big_by_writer, big_by_converter);
        assert_eq!(&big_by_writer[88..96], b"BIG-IEEE");
        let little_path = temp_kernel(dir.path(), "little.bsp", &little);
        let big_path = temp_kernel(dir.path(), "big.bsp", &big_by_writer);
        let sampling = hourly_inside(export);
        let a = read_spk_janus_epimetheus(&[little_path], &sampling).unwrap();
        let b = read_spk_janus_epimetheus(&[big_path], &sampling).unwrap();
        let (sa, sb) = (states(&a), states(&b));
        assert_eq!(sa.len(), 2 * sampling.epochs);
        for (x, y) in sa.iter().zip(&sb) {
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
        }
    }

    #[test]
    fn kernel_without_janus_is_refused_naming_what_it_holds() {
        let export = two_month_export();
        let (model, fit) = model_and_fit();
        let only_epimetheus = spk_type13_bytes(
            &export.segments[1..],
            &spk_comments(model, fit, export),
            ByteOrder::BigIeee,
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = temp_kernel(dir.path(), "no-janus.bsp", &only_epimetheus);
        let err = read_spk_janus_epimetheus(std::slice::from_ref(&path), &hourly_inside(export)).unwrap_err();
        assert!(matches!(err, SpkError::MissingBodies { .. }));
        assert_eq!(
            err.to_string(),
            format!(
                "kernels [{}] hold no Janus (610): they hold Epimetheus (611) relative to Saturn (699): 2003-01-01 06:00 TDB to 2003-03-02 06:00 TDB",
                path.display()
            )
        );
        // The window of the full kernel, in days from J2000.
        let full = temp_kernel(
            dir.path(),
            "full.bsp",
            &kernel_bytes(export, ByteOrder::LittleIeee),
        );
        let opened = OpenedKernels::open(&[full]).unwrap();
        let (start, end) = opened.common_window_days(&[610, 611]).unwrap();
        assert_eq!(
            (start, end),
            (
                export.segments[0].epochs_tdb_s[0] / 86_400.0,
                export.segments[0].epochs_tdb_s.last().unwrap() / 86_400.0
            )
        );
    }

    #[test]
    fn report_path_refuses_a_kernel_too_short_for_the_stages() {
        let export = two_month_export();
        let dir = tempfile::tempdir().unwrap();
        let path = temp_kernel(dir.path(), "short.bsp", &kernel_bytes(export, ByteOrder::BigIeee));
        let err = janus_epimetheus::pipeline::ephemeris::spk_ephemeris(&path).unwrap_err();
        let text = err.to_string();
        assert!(
            text.starts_with(&format!(
                "spk:{} covers 2003.0000–2003.1643 (1095.7500 to 1155.7500 d from J2000), too short:",
                path.display()
            )),
            "{text}"
        );
        assert!(
            text.contains("too short: stage `orbital-motion` needs 1950.00–2050.00"),
            "{text}"
        );
    }

    #[test]
    fn a_flipped_byte_never_panics_nor_gives_a_wrong_state() {
        let export = export(1.0, 2.0);
        let bytes = kernel_bytes(&export, ByteOrder::LittleIeee);
        let dir = tempfile::tempdir().unwrap();
        let sampling = hourly_inside(&export);
        let reference = states(
            &read_spk_janus_epimetheus(&[temp_kernel(dir.path(), "ref.bsp", &bytes)], &sampling).unwrap(),
        );
        let (mut same, mut refused) = (0, 0);
        for case in 0..400 {
            let (mutated, position, mask) = flipped(&bytes, 1_000_000 + case);
            let path = temp_kernel(dir.path(), "flipped.bsp", &mutated);
            match read_spk_janus_epimetheus(std::slice::from_ref(&path), &sampling) {
                Ok(tables) => {
                    let got = states(&tables);
                    assert!(
                        got.iter()
                            .zip(&reference)
                            .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits)),
                        "case {case}: byte {position} ^ {mask:#x} gave different states without an error"
                    );
                    same += 1;
                }
                Err(_) => refused += 1,
            }
        }
        eprintln!("flipped kernels through anise: {same} read identical states, {refused} refused, of 400");
        assert!(same > 0 && refused > 0);
    }
}
