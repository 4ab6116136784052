//! The writer of SPK kernels of type 13 (Hermite interpolation, unequal steps) in either byte
//! order, and the type-13 interpolation itself, following the layouts cited in the parent module
//! (NAIF's DAF and SPK Required Reading). It computes no equation of the paper: it carries the
//! built-in ephemeris of section 2 out to SPICE tools.

use std::path::{Path, PathBuf};

use super::{
    numbers_digest, to_byte_order, ByteOrder, COMMENT_CHARS_PER_RECORD, DIGEST_LABEL, END_OF_COMMENTS,
    EXPORT_INTERNAL_NAME, FTP_OFFSET, FTP_VALIDATION_STRING, RECORD_BYTES, SPK_NAME_CHARS, SPK_ND, SPK_NI,
    SPK_TYPE_HERMITE_UNEQUAL_STEPS, SUMMARIES_PER_RECORD, WORDS_PER_RECORD,
};

/// One SPK segment of type 13 (Hermite interpolation, unequal steps) to write.
#[derive(Debug, Clone, PartialEq)]
pub struct Type13Segment {
    /// NAIF id of the body.
    pub target: i32,
    /// NAIF id of the centre.
    pub centre: i32,
    /// NAIF id of the frame of the states.
    pub frame: i32,
    /// Segment name (at most 40 ASCII characters).
    pub name: String,
    /// Epochs, TDB seconds past J2000, strictly increasing.
    pub epochs_tdb_s: Vec<f64>,
    /// States at the epochs: x, y, z (km), vx, vy, vz (km/s).
    pub states: Vec<[f64; 6]>,
    /// Number of states each interpolation uses (even, 2–16).
    pub window_size: usize,
}

/// Why a kernel cannot be written; each names the parameter or the file.
#[derive(Debug, thiserror::Error)]
pub enum DafWriteError {
    /// A segment or the comments are unusable.
    #[error("SPK segment `{segment}`: {reason}")]
    BadSegment {
        /// The segment name (or `comments`).
        segment: String,
        /// What is wrong.
        reason: String,
    },
    /// The file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
}

impl Type13Segment {
    fn check(&self) -> Result<(), DafWriteError> {
        let bad = |reason: String| DafWriteError::BadSegment {
            segment: self.name.clone(),
            reason,
        };
        if !(self.name.is_ascii() && self.name.len() <= SPK_NAME_CHARS) {
            return Err(bad(format!(
                "the name must be at most {SPK_NAME_CHARS} ASCII characters"
            )));
        }
        if !(self.window_size.is_multiple_of(2) && (2..=16).contains(&self.window_size)) {
            return Err(bad(format!(
                "window size {} is not even in 2–16",
                self.window_size
            )));
        }
        if self.epochs_tdb_s.len() != self.states.len() || self.states.len() < self.window_size {
            return Err(bad(format!(
                "{} epochs and {} states: they must be equal in number and at least the window size {}",
                self.epochs_tdb_s.len(),
                self.states.len(),
                self.window_size
            )));
        }
        if let Some(k) = (1..self.epochs_tdb_s.len())
            .find(|&k| !(self.epochs_tdb_s[k] > self.epochs_tdb_s[k - 1] && self.epochs_tdb_s[k].is_finite()))
        {
            return Err(bad(format!(
                "epoch {k} does not follow epoch {} (not increasing)",
                k - 1
            )));
        }
        if self.states.iter().flatten().any(|v| !v.is_finite()) {
            return Err(bad("a state is not finite".to_string()));
        }
        Ok(())
    }

    /// The state at `tdb_s` interpolated as an SPK type-13 reader does (SPK Required Reading):
    /// the Hermite polynomial of degree 2W − 1 through the positions and velocities of the W
    /// epochs around `tdb_s` (W/2 on each side, shifted inwards at the ends), its derivative for
    /// the velocity. `None` outside the segment's epochs.
    pub fn hermite_state(&self, tdb_s: f64) -> Option<[f64; 6]> {
        let epochs = &self.epochs_tdb_s;
        let (first_epoch, last_epoch) = (*epochs.first()?, *epochs.last()?);
        if !(tdb_s >= first_epoch && tdb_s <= last_epoch) {
            return None;
        }
        let w = self.window_size;
        let after = epochs.partition_point(|&e| e <= tdb_s);
        let start = after.saturating_sub(w / 2).min(epochs.len() - w);
        let origin = epochs[start];
        // Doubled nodes z_0 = z_1 = t_0, z_2 = z_3 = t_1, …, relative to the window's first epoch.
        let nodes: Vec<f64> = (0..2 * w).map(|j| epochs[start + j / 2] - origin).collect();
        let x = tdb_s - origin;
        let mut out = [0.0; 6];
        for component in 0..3 {
            let value = |i: usize| self.states[start + i][component];
            let slope = |i: usize| self.states[start + i][component + 3];
            // Divided differences in place: after pass `order`, entry j ≥ order holds
            // f[z_{j−order}, …, z_j]; a doubled node takes the slope (Hermite).
            let mut differences: Vec<f64> = (0..2 * w).map(|j| value(j / 2)).collect();
            let mut coefficients = vec![differences[0]];
            for order in 1..2 * w {
                for j in (order..2 * w).rev() {
                    let span = nodes[j] - nodes[j - order];
                    differences[j] = if span == 0.0 {
                        slope(j / 2)
                    } else {
                        (differences[j] - differences[j - 1]) / span
                    };
                }
                coefficients.push(differences[order]);
            }
            // Newton form and its derivative by Horner's scheme from the highest order.
            let (mut p, mut dp) = (coefficients[2 * w - 1], 0.0);
            for k in (0..2 * w - 1).rev() {
                dp = dp * (x - nodes[k]) + p;
                p = p * (x - nodes[k]) + coefficients[k];
            }
            out[component] = p;
            out[component + 3] = dp;
        }
        Some(out)
    }

    /// The segment's data: states, epochs, the epoch directory (every 100th epoch), window size
    /// − 1 and the number of states (SPK Required Reading, type 13).
    fn data(&self) -> Vec<f64> {
        let n = self.states.len();
        let mut data: Vec<f64> = self.states.iter().flatten().copied().collect();
        data.extend_from_slice(&self.epochs_tdb_s);
        data.extend((1..=(n - 1) / 100).map(|k| self.epochs_tdb_s[100 * k - 1]));
        data.push((self.window_size - 1) as f64);
        data.push(n as f64);
        data
    }
}

/// The bytes of an SPK kernel holding `segments` (type 13, at most 25), with `comments` (ASCII)
/// followed by the digest line, in `order`.
pub fn spk_type13_bytes(
    segments: &[Type13Segment],
    comments: &str,
    order: ByteOrder,
) -> Result<Vec<u8>, DafWriteError> {
    check_kernel_inputs(segments, comments)?;
    let placeholder = "0".repeat(64);
    let comment_text = format!("{}\n{DIGEST_LABEL}{placeholder}\n", comments.trim_end());
    let comment_records = (comment_text.len() + 1).div_ceil(COMMENT_CHARS_PER_RECORD);
    let fward = 2 + comment_records;
    let first_data_address = (fward + 1) * WORDS_PER_RECORD + 1;
    // Built little-endian, converted at the end.
    let (summary_record, name_record, data) = summary_name_and_data(segments, first_data_address);
    let free = first_data_address + data.len();
    if free > i32::MAX as usize {
        return Err(DafWriteError::BadSegment {
            segment: "all".to_string(),
            reason: format!("{free} words exceed the 32-bit addresses of a DAF"),
        });
    }
    let mut bytes = file_record(fward, free);
    bytes.resize(fward.saturating_sub(1) * RECORD_BYTES, 0);
    bytes.extend_from_slice(&summary_record);
    bytes.extend_from_slice(&name_record);
    for value in data {
        bytes.extend_from_slice(&ByteOrder::LittleIeee.f64_bytes(value));
    }
    bytes.resize(bytes.len().div_ceil(RECORD_BYTES) * RECORD_BYTES, 0);
    let digest = numbers_digest(&bytes, fward);
    write_comment_area(&mut bytes, &comment_text.replace(&placeholder, &digest));
    if order != ByteOrder::LittleIeee {
        bytes = to_byte_order(Path::new("<kernel being written>"), &bytes, order)
            .expect("a kernel just written has a valid layout");
    }
    Ok(bytes)
}

/// Refuses a kernel of no segment or more than one summary record holds, an unusable segment,
/// and comments other than printable ASCII and newlines.
fn check_kernel_inputs(segments: &[Type13Segment], comments: &str) -> Result<(), DafWriteError> {
    if segments.is_empty() || segments.len() > SUMMARIES_PER_RECORD {
        return Err(DafWriteError::BadSegment {
            segment: format!("{} segments", segments.len()),
            reason: format!("a kernel here holds 1–{SUMMARIES_PER_RECORD} segments (one summary record)"),
        });
    }
    for segment in segments {
        segment.check()?;
    }
    if !comments.bytes().all(|b| b == b'\n' || (32..127).contains(&b)) {
        return Err(DafWriteError::BadSegment {
            segment: "comments".to_string(),
            reason: "the comment area takes printable ASCII and newlines only".to_string(),
        });
    }
    Ok(())
}

/// The summary record and the name record of `segments` (little-endian, one record each), and
/// the segments' data, which starts at word `first_data_address`.
fn summary_name_and_data(
    segments: &[Type13Segment],
    first_data_address: usize,
) -> (Vec<u8>, Vec<u8>, Vec<f64>) {
    let little = ByteOrder::LittleIeee;
    let mut data: Vec<f64> = Vec::new();
    let mut summary_record = Vec::with_capacity(RECORD_BYTES);
    for value in [0.0, 0.0, segments.len() as f64] {
        summary_record.extend_from_slice(&little.f64_bytes(value));
    }
    let mut name_record = Vec::with_capacity(RECORD_BYTES);
    for segment in segments {
        let start = first_data_address + data.len();
        data.extend(segment.data());
        let end = first_data_address + data.len() - 1;
        summary_record.extend_from_slice(&little.f64_bytes(segment.epochs_tdb_s[0]));
        summary_record.extend_from_slice(&little.f64_bytes(*segment.epochs_tdb_s.last().expect("checked")));
        for integer in [
            segment.target,
            segment.centre,
            segment.frame,
            SPK_TYPE_HERMITE_UNEQUAL_STEPS,
            start as i32,
            end as i32,
        ] {
            summary_record.extend_from_slice(&little.i32_bytes(integer));
        }
        name_record.extend_from_slice(format!("{:<width$}", segment.name, width = SPK_NAME_CHARS).as_bytes());
    }
    summary_record.resize(RECORD_BYTES, 0);
    name_record.resize(RECORD_BYTES, b' ');
    (summary_record, name_record, data)
}

/// The file record (little-endian) of a kernel whose summary chain is record `fward` alone and
/// whose first free address is `free`.
fn file_record(fward: usize, free: usize) -> Vec<u8> {
    let little = ByteOrder::LittleIeee;
    let mut file_record = Vec::with_capacity(RECORD_BYTES);
    file_record.extend_from_slice(b"DAF/SPK ");
    file_record.extend_from_slice(&little.i32_bytes(SPK_ND as i32));
    file_record.extend_from_slice(&little.i32_bytes(SPK_NI as i32));
    file_record.extend_from_slice(format!("{EXPORT_INTERNAL_NAME:<60}").as_bytes());
    for pointer in [fward, fward, free] {
        file_record.extend_from_slice(&little.i32_bytes(pointer as i32));
    }
    file_record.extend_from_slice(little.format_name().as_bytes());
    file_record.resize(FTP_OFFSET, 0);
    file_record.extend_from_slice(FTP_VALIDATION_STRING);
    file_record.resize(RECORD_BYTES, 0);
    file_record
}

/// Writes `comment_text` into the comment records (from record 2): newlines as NUL, ended by
/// the end-of-comments mark.
fn write_comment_area(bytes: &mut [u8], comment_text: &str) {
    let mut comment_bytes: Vec<u8> = comment_text
        .bytes()
        .map(|b| if b == b'\n' { 0 } else { b })
        .collect();
    comment_bytes.push(END_OF_COMMENTS);
    for (k, chunk) in comment_bytes.chunks(COMMENT_CHARS_PER_RECORD).enumerate() {
        let start = (k + 1) * RECORD_BYTES;
        bytes[start..start + chunk.len()].copy_from_slice(chunk);
    }
}

/// Writes an SPK kernel ([`spk_type13_bytes`]) atomically (temporary file, then rename).
pub fn write_spk_type13(
    path: &Path,
    segments: &[Type13Segment],
    comments: &str,
    order: ByteOrder,
) -> Result<usize, DafWriteError> {
    let bytes = spk_type13_bytes(segments, comments, order)?;
    crate::atomic_file::write_atomically_with(path, |out| {
        use std::io::Write;
        out.write_all(&bytes)
    })
    .map_err(|source| DafWriteError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(bytes.len())
}
