//! NAIF Double Precision Array Files (DAF) as used by SPK ephemeris kernels: the checks that tell
//! what a file is before any state is read, the conversion of a big-endian (`BIG-IEEE`) kernel to
//! the machine's order in memory, and a writer of little- or big-endian SPK kernels of type 13.
//!
//! No equation of the paper is computed here; this is the input side of its section 2 (orbits of
//! Janus and Epimetheus from JPL kernels). The layout follows NAIF's "DAF Required Reading"
//! (`daf.req`, SPICE Toolkit N0067) and the type-13 segment layout of NAIF's "SPK Required
//! Reading" (`spk.req`), both published with the SPICE Toolkit:
//! * a file is a sequence of 1024-byte records, numbered from 1; an *address* counts 8-byte words
//!   from 1 at the first byte of the file;
//! * record 1, the *file record*: ID word (8 characters, `DAF/SPK ` for an ephemeris), ND and NI
//!   (numbers of doubles and of integers per array summary, 32-bit integers), internal file name
//!   (60 characters), FWARD and BWARD (first and last summary records), FREE (first free address),
//!   the binary format (`LTL-IEEE` or `BIG-IEEE`), 603 NUL bytes, the 28-byte FTP validation
//!   string, 297 NUL bytes;
//! * records 2 to FWARD − 1: the comment area, 1000 characters per record, lines ended by NUL,
//!   the text ended by EOT (ASCII 4);
//! * each summary record: NEXT, PREV and NSUM as doubles, then NSUM summaries of ND doubles
//!   followed by NI integers packed two to a word (SS = ND + (NI + 1)/2 words each); the record
//!   after it is its *name record* (characters); NEXT = 0 ends the chain;
//! * for an SPK (ND = 2, NI = 6) a summary is start and end epoch (TDB seconds past J2000), then
//!   target, centre, frame, SPK type, first and last address of the segment's data, which are
//!   doubles.
//!
//! The byte-order conversion swaps exactly those numbers (file-record integers, summary doubles
//! and integers, data doubles) and leaves characters (internal name, name records, comments)
//! alone. It is its own inverse, so it also makes the big-endian copies of the tests.
//!
//! Kernels written here ([`spk_type13_bytes`]) carry in their comment area the SHA-256 of their
//! numbers (file-record counts and pointers, every record from FWARD on, in little-endian order);
//! [`open_spk`] checks it when the internal file name is this crate's
//! ([`EXPORT_INTERNAL_NAME`]), so an altered exported kernel is refused rather than read. Kernels
//! from elsewhere carry no such digest and are read as they are.

mod write;

pub use write::{spk_type13_bytes, write_spk_type13, DafWriteError, Type13Segment};

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// Bytes of a DAF record.
pub const RECORD_BYTES: usize = 1024;
/// Bytes of a DAF word (an address unit, a double).
pub const WORD_BYTES: usize = 8;
/// Words of a DAF record.
pub const WORDS_PER_RECORD: usize = RECORD_BYTES / WORD_BYTES;
/// Characters of comment held by one comment record.
pub const COMMENT_CHARS_PER_RECORD: usize = 1000;
/// Doubles per SPK array summary (start and end epoch).
pub const SPK_ND: usize = 2;
/// Integers per SPK array summary (target, centre, frame, type, first and last address).
pub const SPK_NI: usize = 6;
/// NAIF id of the J2000 (ICRF) inertial frame.
pub const J2000_FRAME_ID: i32 = 1;
/// SPK type 13: Hermite interpolation, unequal time steps.
pub const SPK_TYPE_HERMITE_UNEQUAL_STEPS: i32 = 13;
/// Internal file name of the kernels exported by this crate; such a kernel must carry its digest.
pub const EXPORT_INTERNAL_NAME: &str = "janus-epimetheus built-in ephemeris";
/// Start of the comment line holding the digest of an exported kernel.
pub const DIGEST_LABEL: &str = "janus-epimetheus data SHA-256: ";

/// The FTP validation string of the file record (DAF Required Reading), at byte 699.
const FTP_VALIDATION_STRING: &[u8; 28] = b"FTPSTR:\r:\n:\r\n:\r\x00:\x81:\x10\xce:ENDFTP";
const FTP_OFFSET: usize = 699;
const END_OF_COMMENTS: u8 = 4;
/// Characters of a segment name in an SPK name record (8 × SS).
const SPK_NAME_CHARS: usize = 8 * (SPK_ND + SPK_NI.div_ceil(2));

/// Byte order of a DAF's numbers, as its file record names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ByteOrder {
    /// `LTL-IEEE`: IEEE numbers, least significant byte first.
    LittleIeee,
    /// `BIG-IEEE`: IEEE numbers, most significant byte first (e.g. the Cassini archive's kernels).
    BigIeee,
}

impl ByteOrder {
    /// The order of this machine.
    pub fn native() -> Self {
        if cfg!(target_endian = "big") {
            ByteOrder::BigIeee
        } else {
            ByteOrder::LittleIeee
        }
    }

    /// The name in the file record.
    pub fn format_name(self) -> &'static str {
        match self {
            ByteOrder::LittleIeee => "LTL-IEEE",
            ByteOrder::BigIeee => "BIG-IEEE",
        }
    }

    fn i32_at(self, bytes: &[u8], offset: usize) -> i32 {
        let word: [u8; 4] = bytes[offset..offset + 4].try_into().expect("4 bytes");
        match self {
            ByteOrder::LittleIeee => i32::from_le_bytes(word),
            ByteOrder::BigIeee => i32::from_be_bytes(word),
        }
    }

    fn f64_at(self, bytes: &[u8], offset: usize) -> f64 {
        let word: [u8; 8] = bytes[offset..offset + 8].try_into().expect("8 bytes");
        match self {
            ByteOrder::LittleIeee => f64::from_le_bytes(word),
            ByteOrder::BigIeee => f64::from_be_bytes(word),
        }
    }

    fn i32_bytes(self, value: i32) -> [u8; 4] {
        match self {
            ByteOrder::LittleIeee => value.to_le_bytes(),
            ByteOrder::BigIeee => value.to_be_bytes(),
        }
    }

    fn f64_bytes(self, value: f64) -> [u8; 8] {
        match self {
            ByteOrder::LittleIeee => value.to_le_bytes(),
            ByteOrder::BigIeee => value.to_be_bytes(),
        }
    }
}

/// Why a file is not a readable SPK kernel; each names the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DafError {
    /// The file could not be read.
    #[error("{}: cannot read the kernel: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A DAF transfer file (text), not a binary kernel.
    #[error("{}: a DAF transfer file (`DAFETF`, text for moving kernels between machines), not a binary kernel; convert it with NAIF's `tobin` first", file.display())]
    TransferFormat {
        /// The file.
        file: PathBuf,
    },
    /// The file does not start like a DAF.
    #[error("{}: not a DAF kernel: it starts with `{found}`, where a DAF file record has an ID word such as `DAF/SPK`", file.display())]
    NotDaf {
        /// The file.
        file: PathBuf,
        /// Its first 8 bytes, escaped.
        found: String,
    },
    /// A DAF of another kind than SPK.
    #[error("{}: a DAF of kind `{kind}` ({what}), not an SPK ephemeris (`DAF/SPK`)", file.display())]
    OtherKind {
        /// The file.
        file: PathBuf,
        /// The ID word, trimmed (e.g. `DAF/PCK`).
        kind: String,
        /// What such a file holds.
        what: &'static str,
    },
    /// Neither `LTL-IEEE` nor `BIG-IEEE`.
    #[error("{}: the file record's binary format is `{found}`, neither `LTL-IEEE` nor `BIG-IEEE` (convert the kernel with NAIF's `bingo` or `toxfr`/`tobin` on the machine that wrote it)", file.display())]
    UnknownByteOrder {
        /// The file.
        file: PathBuf,
        /// The 8 characters found, escaped.
        found: String,
    },
    /// The FTP validation string is damaged.
    #[error("{}: the file record's FTP validation string is damaged (`{found}`): the file went through a text-mode (ASCII) transfer; fetch it again in binary mode", file.display())]
    FtpDamaged {
        /// The file.
        file: PathBuf,
        /// The 28 bytes found, escaped.
        found: String,
    },
    /// ND and NI are not those of an SPK.
    #[error("{}: the file record gives ND = {nd} doubles and NI = {ni} integers per summary; an SPK has ND = 2 and NI = 6", file.display())]
    SummaryLayout {
        /// The file.
        file: PathBuf,
        /// Doubles per summary.
        nd: i32,
        /// Integers per summary.
        ni: i32,
    },
    /// The file is shorter than its file record says.
    #[error("{}: truncated: {file_bytes} bytes hold {whole_records} whole 1024-byte records{}, but the file record's first free address (word {free_address}) needs {needed_records} records", file.display(), if *partial_bytes > 0 { format!(" and {partial_bytes} bytes of a partial one") } else { String::new() })]
    Truncated {
        /// The file.
        file: PathBuf,
        /// Its length.
        file_bytes: usize,
        /// Whole records in it.
        whole_records: usize,
        /// Bytes past the last whole record.
        partial_bytes: usize,
        /// FREE of the file record.
        free_address: i64,
        /// Records FREE implies.
        needed_records: usize,
    },
    /// The chain of summary records is broken.
    #[error("{}: summary record chain: {reason}", file.display())]
    SummaryChain {
        /// The file.
        file: PathBuf,
        /// What is wrong, with the record numbers.
        reason: String,
    },
    /// A segment's summary is unusable (addresses past the end of the file, reversed, epochs).
    #[error("{}: summary record {record}, segment {index} ({target} relative to {centre}): {reason}", file.display())]
    SegmentSummary {
        /// The file.
        file: PathBuf,
        /// The summary record (1-based).
        record: usize,
        /// The segment within it (1-based).
        index: usize,
        /// Its target id.
        target: i32,
        /// Its centre id.
        centre: i32,
        /// What is wrong.
        reason: String,
    },
    /// An exported kernel's digest is missing from its comment area.
    #[error("{}: the internal file name says the kernel was exported by janus-epimetheus, but its comment area has no `{DIGEST_LABEL}` line: the comments were altered", file.display())]
    DigestMissing {
        /// The file.
        file: PathBuf,
    },
    /// An exported kernel's numbers do not match its digest.
    #[error("{}: the numbers of this kernel exported by janus-epimetheus do not match the SHA-256 of its comment area ({recorded} recorded, {computed} computed): the kernel was altered after export", file.display())]
    DigestMismatch {
        /// The file.
        file: PathBuf,
        /// The digest in the comments.
        recorded: String,
        /// The digest of the bytes read.
        computed: String,
    },
}

/// One segment of an SPK kernel, as its summary and name say.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSummary {
    /// NAIF id of the body whose states the segment gives.
    pub target: i32,
    /// NAIF id of the body they are relative to.
    pub centre: i32,
    /// NAIF id of the frame (1 = J2000).
    pub frame: i32,
    /// SPK data type.
    pub data_type: i32,
    /// First epoch covered, TDB seconds past J2000.
    pub start_tdb_s: f64,
    /// Last epoch covered, TDB seconds past J2000.
    pub end_tdb_s: f64,
    /// First address of the data (words from 1).
    pub start_address: usize,
    /// Last address of the data.
    pub end_address: usize,
    /// The segment's name (trimmed).
    pub name: String,
}

impl std::fmt::Display for SegmentSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} relative to {}, {} to {} (type {})",
            body_label(self.target),
            body_label(self.centre),
            calendar_tdb(self.start_tdb_s),
            calendar_tdb(self.end_tdb_s),
            self.data_type
        )
    }
}

/// Whether an exported kernel's digest was checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DigestCheck {
    /// The kernel is this crate's and its digest matched.
    Verified,
    /// The kernel is not this crate's: it has no digest to check.
    NotRecorded,
}

/// An SPK kernel checked and put in the machine's byte order, ready for an SPK library.
#[derive(Debug, Clone, PartialEq)]
pub struct SpkKernel {
    /// The file read.
    pub file: PathBuf,
    /// The byte order on disk.
    pub order_on_disk: ByteOrder,
    /// The internal file name (trimmed).
    pub internal_name: String,
    /// The segments, in file order.
    pub segments: Vec<SegmentSummary>,
    /// The comment area as text (NUL-ended lines as newlines).
    pub comments: String,
    /// Whether the crate's digest was checked.
    pub digest: DigestCheck,
    /// The whole file in the machine's byte order (file record's format rewritten to match).
    pub native_bytes: Vec<u8>,
}

/// The validated layout of a DAF file record and summary chain.
#[derive(Debug, Clone)]
struct Layout {
    order: ByteOrder,
    first_summary_record: usize,
    summary_records: Vec<usize>,
    records: usize,
}

/// Summary words of an SPK (SS = ND + (NI + 1)/2).
const SPK_SUMMARY_WORDS: usize = SPK_ND + SPK_NI.div_ceil(2);
/// Most summaries a summary record holds.
const SUMMARIES_PER_RECORD: usize = (WORDS_PER_RECORD - 3) / SPK_SUMMARY_WORDS;

fn escaped(bytes: &[u8]) -> String {
    bytes
        .iter()
        .flat_map(|&b| std::ascii::escape_default(b))
        .map(char::from)
        .collect()
}

/// What a DAF of a given ID word holds (for the refusal message).
fn daf_kind_description(kind: &str) -> &'static str {
    match kind {
        "DAF/PCK" => "binary PCK: orientation of a body",
        "DAF/CK" => "C-kernel: attitude of a spacecraft or instrument",
        "DAF/EK" => "events kernel",
        _ => "not an ephemeris",
    }
}

/// Reads the file record and the summary chain of `bytes`, in the order the file declares.
fn read_layout(file: &Path, bytes: &[u8]) -> Result<Layout, DafError> {
    check_spk_id_word(file, bytes)?;
    let order = declared_byte_order(file, bytes)?;
    check_ftp_string(file, bytes)?;
    let (nd, ni) = (order.i32_at(bytes, 8), order.i32_at(bytes, 12));
    if (nd, ni) != (SPK_ND as i32, SPK_NI as i32) {
        return Err(DafError::SummaryLayout {
            file: file.to_path_buf(),
            nd,
            ni,
        });
    }
    let pointers = ChainPointers::read(bytes, order);
    let whole_records = check_extent(file, bytes.len(), pointers.free)?;
    let summary_records = walk_summary_chain(file, bytes, order, pointers, whole_records)?;
    Ok(Layout {
        order,
        first_summary_record: pointers.first as usize,
        summary_records,
        records: whole_records,
    })
}

/// Refuses a transfer file, a file that does not start like a DAF, one shorter than its file
/// record, and a DAF of another kind than SPK.
fn check_spk_id_word(file: &Path, bytes: &[u8]) -> Result<(), DafError> {
    let file = || file.to_path_buf();
    if bytes.starts_with(b"DAFETF") {
        return Err(DafError::TransferFormat { file: file() });
    }
    let id_word = &bytes[..bytes.len().min(8)];
    let looks_like_daf = id_word.starts_with(b"DAF/") || id_word == b"NAIF/DAF";
    if !looks_like_daf {
        return Err(DafError::NotDaf {
            file: file(),
            found: escaped(id_word),
        });
    }
    if bytes.len() < RECORD_BYTES {
        return Err(DafError::Truncated {
            file: file(),
            file_bytes: bytes.len(),
            whole_records: 0,
            partial_bytes: bytes.len(),
            free_address: 0,
            needed_records: 1,
        });
    }
    let kind = String::from_utf8_lossy(id_word).trim_end().to_string();
    if kind != "DAF/SPK" && kind != "NAIF/DAF" {
        return Err(DafError::OtherKind {
            file: file(),
            what: daf_kind_description(&kind),
            kind,
        });
    }
    Ok(())
}

/// The byte order the file record declares (`LTL-IEEE` or `BIG-IEEE`).
fn declared_byte_order(file: &Path, bytes: &[u8]) -> Result<ByteOrder, DafError> {
    match &bytes[88..96] {
        b"LTL-IEEE" => Ok(ByteOrder::LittleIeee),
        b"BIG-IEEE" => Ok(ByteOrder::BigIeee),
        other => Err(DafError::UnknownByteOrder {
            file: file.to_path_buf(),
            found: escaped(other),
        }),
    }
}

/// Refuses a damaged FTP validation string (a text-mode transfer). Files written before the
/// FTP string was introduced have NUL bytes there.
fn check_ftp_string(file: &Path, bytes: &[u8]) -> Result<(), DafError> {
    let ftp = &bytes[FTP_OFFSET..FTP_OFFSET + FTP_VALIDATION_STRING.len()];
    if ftp.iter().any(|&b| b != 0) && ftp != FTP_VALIDATION_STRING {
        return Err(DafError::FtpDamaged {
            file: file.to_path_buf(),
            found: escaped(ftp),
        });
    }
    Ok(())
}

/// The file record's pointers: the first and last summary records (FWARD, BWARD) and the first
/// free address (FREE).
#[derive(Debug, Clone, Copy)]
struct ChainPointers {
    first: i64,
    last: i64,
    free: i64,
}

impl ChainPointers {
    fn read(bytes: &[u8], order: ByteOrder) -> Self {
        ChainPointers {
            first: order.i32_at(bytes, 76) as i64,
            last: order.i32_at(bytes, 80) as i64,
            free: order.i32_at(bytes, 84) as i64,
        }
    }
}

/// The number of whole records of a file of `file_bytes` bytes, checked to hold every record
/// up to the first free address `free`.
fn check_extent(file: &Path, file_bytes: usize, free: i64) -> Result<usize, DafError> {
    let whole_records = file_bytes / RECORD_BYTES;
    let partial_bytes = file_bytes % RECORD_BYTES;
    if free < 2 {
        return Err(DafError::SummaryChain {
            file: file.to_path_buf(),
            reason: format!("the file record's first free address is {free}, below the first word after it"),
        });
    }
    let needed_records = ((free - 1) as usize).div_ceil(WORDS_PER_RECORD);
    if needed_records > whole_records || partial_bytes > 0 {
        return Err(DafError::Truncated {
            file: file.to_path_buf(),
            file_bytes,
            whole_records,
            partial_bytes,
            free_address: free,
            needed_records,
        });
    }
    Ok(whole_records)
}

/// The summary records from the first to the last, following each record's NEXT pointer: every
/// record within the file, none reached twice, each holding a possible number of summaries, and
/// the chain ending where the file record says.
fn walk_summary_chain(
    file: &Path,
    bytes: &[u8],
    order: ByteOrder,
    pointers: ChainPointers,
    whole_records: usize,
) -> Result<Vec<usize>, DafError> {
    let broken = |reason: String| DafError::SummaryChain {
        file: file.to_path_buf(),
        reason,
    };
    let ChainPointers {
        first: fward,
        last: bward,
        ..
    } = pointers;
    let in_file = |record: i64| record >= 2 && record < whole_records as i64;
    if !in_file(fward) || !in_file(bward) {
        return Err(broken(format!(
            "the file record names summary records {fward} (first) and {bward} (last); a summary record and its name record must lie within records 2–{whole_records}"
        )));
    }
    let mut summary_records = Vec::new();
    let mut record = fward as usize;
    loop {
        if summary_records.contains(&record) {
            return Err(broken(format!("record {record} is reached twice (a loop)")));
        }
        let next = summary_record_next(bytes, order, record).map_err(broken)?;
        summary_records.push(record);
        if next == 0.0 {
            break;
        }
        if !(next.fract() == 0.0 && in_file(next as i64) && next < i32::MAX as f64) {
            return Err(broken(format!(
                "summary record {record} points to record {next} next, outside records 2–{}",
                whole_records - 1
            )));
        }
        record = next as usize;
    }
    if record as i64 != bward {
        return Err(broken(format!(
            "the chain from record {fward} ends at record {record}, but the file record names {bward} as the last"
        )));
    }
    Ok(summary_records)
}

/// The NEXT pointer of summary record `record` (0 for the last), its summary count checked.
fn summary_record_next(bytes: &[u8], order: ByteOrder, record: usize) -> Result<f64, String> {
    let base = (record - 1) * RECORD_BYTES;
    let next = order.f64_at(bytes, base);
    let count = order.f64_at(bytes, base + 2 * WORD_BYTES);
    if !(count.fract() == 0.0 && (0.0..=SUMMARIES_PER_RECORD as f64).contains(&count)) {
        return Err(format!(
            "summary record {record} says it holds {count} summaries (at most {SUMMARIES_PER_RECORD} fit)"
        ));
    }
    Ok(next)
}

fn reverse_words(bytes: &mut [u8], word_bytes: usize) {
    for word in bytes.chunks_exact_mut(word_bytes) {
        word.reverse();
    }
}

/// Converts `bytes` (of the validated `layout`) to `target` order in place; characters stay.
fn convert_in_place(bytes: &mut [u8], layout: &Layout, target: ByteOrder) {
    if layout.order != target {
        reverse_words(&mut bytes[8..16], 4);
        reverse_words(&mut bytes[76..88], 4);
        let name_records: Vec<usize> = layout.summary_records.iter().map(|r| r + 1).collect();
        for record in layout.first_summary_record..=layout.records {
            let range = (record - 1) * RECORD_BYTES..record * RECORD_BYTES;
            let body = &mut bytes[range];
            if layout.summary_records.contains(&record) {
                reverse_words(&mut body[..3 * WORD_BYTES], WORD_BYTES);
                let mut offset = 3 * WORD_BYTES;
                for _ in 0..SUMMARIES_PER_RECORD {
                    let doubles_end = offset + SPK_ND * WORD_BYTES;
                    reverse_words(&mut body[offset..doubles_end], WORD_BYTES);
                    let integers_end = doubles_end + SPK_NI.div_ceil(2) * WORD_BYTES;
                    reverse_words(&mut body[doubles_end..integers_end], 4);
                    offset = integers_end;
                }
                reverse_words(&mut body[offset..], WORD_BYTES);
            } else if !name_records.contains(&record) {
                reverse_words(body, WORD_BYTES);
            }
        }
    }
    bytes[88..96].copy_from_slice(target.format_name().as_bytes());
}

/// The same kernel with its numbers in `target` order (characters untouched, the file record's
/// format rewritten): `BIG-IEEE` ↔ `LTL-IEEE`, in memory.
pub fn to_byte_order(file: &Path, bytes: &[u8], target: ByteOrder) -> Result<Vec<u8>, DafError> {
    let layout = read_layout(file, bytes)?;
    let mut out = bytes.to_vec();
    convert_in_place(&mut out, &layout, target);
    Ok(out)
}

/// Reads the segment summaries and names of a kernel in `order` and checks their addresses and
/// epochs.
fn read_segments(file: &Path, bytes: &[u8], layout: &Layout) -> Result<Vec<SegmentSummary>, DafError> {
    let order = ByteOrder::native();
    let file_words = layout.records * WORDS_PER_RECORD;
    let mut segments = Vec::new();
    for &record in &layout.summary_records {
        let base = (record - 1) * RECORD_BYTES;
        let names = &bytes[record * RECORD_BYTES..(record + 1) * RECORD_BYTES];
        let count = order.f64_at(bytes, base + 2 * WORD_BYTES) as usize;
        for index in 0..count {
            let at = base + (3 + index * SPK_SUMMARY_WORDS) * WORD_BYTES;
            let (start_tdb_s, end_tdb_s) = (order.f64_at(bytes, at), order.f64_at(bytes, at + 8));
            let integer = |k: usize| order.i32_at(bytes, at + 16 + 4 * k);
            let (target, centre, frame, data_type) = (integer(0), integer(1), integer(2), integer(3));
            let (first, last) = (integer(4) as i64, integer(5) as i64);
            let refuse = |reason: String| DafError::SegmentSummary {
                file: file.to_path_buf(),
                record,
                index: index + 1,
                target,
                centre,
                reason,
            };
            // The data of a segment follow its summary's name record.
            let first_data_word = (record + 1) * WORDS_PER_RECORD + 1;
            if !(first >= first_data_word as i64 && first <= last && last <= file_words as i64) {
                return Err(refuse(format!(
                    "its data addresses {first}–{last} are not an increasing range between word {first_data_word} (after its name record) and the end of the file (word {file_words})"
                )));
            }
            if !(start_tdb_s.is_finite() && end_tdb_s.is_finite() && start_tdb_s <= end_tdb_s) {
                return Err(refuse(format!(
                    "its epochs {start_tdb_s} to {end_tdb_s} s past J2000 are not an increasing finite span"
                )));
            }
            let name = &names[index * SPK_NAME_CHARS..(index + 1) * SPK_NAME_CHARS];
            segments.push(SegmentSummary {
                target,
                centre,
                frame,
                data_type,
                start_tdb_s,
                end_tdb_s,
                start_address: first as usize,
                end_address: last as usize,
                name: String::from_utf8_lossy(name).trim().to_string(),
            });
        }
    }
    Ok(segments)
}

/// The comment area (records 2 … FWARD − 1) as text: NUL ends a line, EOT the text.
fn read_comments(bytes: &[u8], layout: &Layout) -> String {
    let mut text = Vec::new();
    'records: for record in 2..layout.first_summary_record {
        let start = (record - 1) * RECORD_BYTES;
        for &b in &bytes[start..start + COMMENT_CHARS_PER_RECORD] {
            match b {
                END_OF_COMMENTS => break 'records,
                0 => text.push(b'\n'),
                _ => text.push(b),
            }
        }
    }
    String::from_utf8_lossy(&text).into_owned()
}

/// SHA-256 (hex) of a kernel's numbers in little-endian order: ND, NI, FWARD, BWARD, FREE and
/// every record from FWARD on (not the characters of the file record nor the comments, which
/// hold the digest).
fn numbers_digest(little_endian: &[u8], first_summary_record: usize) -> String {
    let mut hasher = Sha256::new();
    hasher.update(&little_endian[8..16]);
    hasher.update(&little_endian[76..88]);
    hasher.update(&little_endian[(first_summary_record - 1) * RECORD_BYTES..]);
    hasher.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Checks the bytes of an SPK kernel (`file` names it in errors) and returns it in the
/// machine's byte order with its segments: refuses a transfer file, a non-DAF, a DAF of another
/// kind, an unknown binary format, a damaged FTP string, a non-SPK summary layout, a truncated
/// file, a broken summary chain, a segment whose addresses leave the file, and an exported kernel
/// whose digest does not match. An old-style `NAIF/DAF` ID word with the SPK layout (ND = 2,
/// NI = 6) is read as an SPK (the returned bytes say `DAF/SPK`).
pub fn open_spk_bytes(file: &Path, bytes: &[u8]) -> Result<SpkKernel, DafError> {
    let layout = read_layout(file, bytes)?;
    let mut native_bytes = bytes.to_vec();
    convert_in_place(&mut native_bytes, &layout, ByteOrder::native());
    native_bytes[..8].copy_from_slice(b"DAF/SPK ");
    let segments = read_segments(file, &native_bytes, &layout)?;
    let comments = read_comments(&native_bytes, &layout);
    let internal_name = String::from_utf8_lossy(&native_bytes[16..76]).trim().to_string();
    let digest = if internal_name == EXPORT_INTERNAL_NAME {
        let recorded = comments
            .lines()
            .find_map(|line| line.strip_prefix(DIGEST_LABEL))
            .ok_or_else(|| DafError::DigestMissing {
                file: file.to_path_buf(),
            })?
            .trim()
            .to_string();
        let computed = if ByteOrder::native() == ByteOrder::LittleIeee {
            numbers_digest(&native_bytes, layout.first_summary_record)
        } else {
            let mut little = native_bytes.clone();
            let native_layout = Layout {
                order: ByteOrder::native(),
                ..layout.clone()
            };
            convert_in_place(&mut little, &native_layout, ByteOrder::LittleIeee);
            numbers_digest(&little, layout.first_summary_record)
        };
        if recorded != computed {
            return Err(DafError::DigestMismatch {
                file: file.to_path_buf(),
                recorded,
                computed,
            });
        }
        DigestCheck::Verified
    } else {
        DigestCheck::NotRecorded
    };
    Ok(SpkKernel {
        file: file.to_path_buf(),
        order_on_disk: layout.order,
        internal_name,
        segments,
        comments,
        digest,
        native_bytes,
    })
}

/// Reads and checks an SPK kernel file ([`open_spk_bytes`]); no temporary file is written.
pub fn open_spk(file: &Path) -> Result<SpkKernel, DafError> {
    let bytes = std::fs::read(file).map_err(|e| DafError::Io {
        file: file.to_path_buf(),
        message: e.to_string(),
    })?;
    open_spk_bytes(file, &bytes)
}

/// Name of a NAIF body id of the Saturn system and its neighbours (NAIF's "NAIF IDs Required
/// Reading"), for messages.
pub fn naif_body_name(naif_id: i32) -> Option<&'static str> {
    Some(match naif_id {
        0 => "Solar System barycentre",
        5 => "Jupiter barycentre",
        6 => "Saturn barycentre",
        10 => "Sun",
        399 => "Earth",
        601 => "Mimas",
        602 => "Enceladus",
        603 => "Tethys",
        604 => "Dione",
        605 => "Rhea",
        606 => "Titan",
        607 => "Hyperion",
        608 => "Iapetus",
        609 => "Phoebe",
        610 => "Janus",
        611 => "Epimetheus",
        612 => "Helene",
        613 => "Telesto",
        614 => "Calypso",
        615 => "Atlas",
        616 => "Prometheus",
        617 => "Pandora",
        618 => "Pan",
        699 => "Saturn",
        -82 => "Cassini",
        _ => return None,
    })
}

/// `Janus (610)`, or `NAIF 1234` for an id without a name here.
pub fn body_label(naif_id: i32) -> String {
    match naif_body_name(naif_id) {
        Some(name) => format!("{name} ({naif_id})"),
        None => format!("NAIF {naif_id}"),
    }
}

/// A TDB epoch (seconds past J2000) as a proleptic Gregorian date and time of TDB to the minute,
/// e.g. `1950-01-01 00:00 TDB`. The day count to date conversion is H. Hinnant's "civil from
/// days" (chrono-compatible low-level date algorithms); J2000 is 2000-01-01 12:00 TDB.
pub fn calendar_tdb(tdb_s: f64) -> String {
    const SECONDS_FROM_1970_TO_J2000_MIDNIGHT: f64 = 10_957.0 * 86_400.0;
    let minutes = ((tdb_s + 43_200.0 + SECONDS_FROM_1970_TO_J2000_MIDNIGHT) / 60.0).round();
    if !(minutes.abs() < 1e12) {
        return format!("{tdb_s:e} s past J2000 TDB");
    }
    let minutes = minutes as i64;
    let (days, minute_of_day) = (minutes.div_euclid(1440), minutes.rem_euclid(1440));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z - era * 146_097;
    let year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let month_index = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * month_index + 2) / 5 + 1;
    let month = if month_index < 10 {
        month_index + 3
    } else {
        month_index - 9
    };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02} TDB",
        minute_of_day / 60,
        minute_of_day % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(t: f64) -> [f64; 6] {
        let w = 1.05e-4;
        let (s, c) = (w * t).sin_cos();
        [
            151_000.0 * c,
            151_000.0 * s,
            10.0,
            -151_000.0 * w * s,
            151_000.0 * w * c,
            0.0,
        ]
    }

    fn segment(target: i32, epochs: usize) -> Type13Segment {
        let epochs_tdb_s: Vec<f64> = (0..epochs).map(|k| -3600.0 * 50.0 + 3600.0 * k as f64).collect();
        Type13Segment {
            target,
            centre: 699,
            frame: J2000_FRAME_ID,
            name: format!("{target} test"),
            states: epochs_tdb_s.iter().map(|&t| circle(t)).collect(),
            epochs_tdb_s,
            window_size: 8,
        }
    }

    fn kernel(order: ByteOrder) -> Vec<u8> {
        spk_type13_bytes(
            &[segment(610, 250), segment(611, 120)],
            "a test kernel\nsecond line",
            order,
        )
        .unwrap()
    }

    #[test]
    fn written_kernel_reads_back_with_its_segments_comments_and_digest() {
        let bytes = kernel(ByteOrder::LittleIeee);
        let k = open_spk_bytes(Path::new("t.bsp"), &bytes).unwrap();
        assert_eq!(k.order_on_disk, ByteOrder::LittleIeee);
        assert_eq!(k.digest, DigestCheck::Verified);
        assert_eq!(k.internal_name, EXPORT_INTERNAL_NAME);
        assert!(k.comments.starts_with("a test kernel\nsecond line\n"));
        assert_eq!(k.segments.len(), 2);
        let s = &k.segments[0];
        assert_eq!((s.target, s.centre, s.frame, s.data_type), (610, 699, 1, 13));
        assert_eq!((s.start_tdb_s, s.end_tdb_s), (-180_000.0, 3600.0 * 199.0));
        // 250 states: 6·250 + 250 epochs + 2 directory entries + 2 trailer words.
        assert_eq!(s.end_address - s.start_address + 1, 7 * 250 + 2 + 2);
        assert_eq!(k.segments[1].start_address, s.end_address + 1);
        assert_eq!(k.segments[1].name, "611 test");
        assert_eq!(k.native_bytes, bytes);
    }

    #[test]
    fn big_endian_copy_converts_back_to_the_same_bytes() {
        let little = kernel(ByteOrder::LittleIeee);
        let big = kernel(ByteOrder::BigIeee);
        assert_eq!(&big[88..96], b"BIG-IEEE");
        assert_ne!(little, big);
        // Characters untouched: internal name, comments, name record.
        assert_eq!(little[16..76], big[16..76]);
        assert_eq!(little[1024..2048], big[1024..2048]);
        assert_eq!(
            to_byte_order(Path::new("b"), &big, ByteOrder::LittleIeee).unwrap(),
            little
        );
        let k = open_spk_bytes(Path::new("big.bsp"), &big).unwrap();
        assert_eq!(k.order_on_disk, ByteOrder::BigIeee);
        assert_eq!(k.digest, DigestCheck::Verified);
        assert_eq!(k.native_bytes, little);
    }

    #[test]
    fn calendar_dates_of_tdb_epochs() {
        assert_eq!(calendar_tdb(0.0), "2000-01-01 12:00 TDB");
        assert_eq!(calendar_tdb(-50.0 * 365.25 * 86_400.0), "1950-01-01 00:00 TDB");
        assert_eq!(calendar_tdb(50.0 * 365.25 * 86_400.0), "2050-01-01 00:00 TDB");
        assert_eq!(calendar_tdb(59.0 * 86_400.0), "2000-02-29 12:00 TDB");
        assert_eq!(calendar_tdb(f64::NAN), "NaN s past J2000 TDB");
    }

    #[test]
    fn writer_refuses_unusable_segments() {
        let mut odd = segment(610, 20);
        odd.window_size = 7;
        assert!(spk_type13_bytes(&[odd], "", ByteOrder::LittleIeee)
            .unwrap_err()
            .to_string()
            .contains("window size 7"));
        let mut unordered = segment(610, 20);
        unordered.epochs_tdb_s[5] = unordered.epochs_tdb_s[4];
        assert_eq!(
            spk_type13_bytes(&[unordered], "", ByteOrder::LittleIeee)
                .unwrap_err()
                .to_string(),
            "SPK segment `610 test`: epoch 5 does not follow epoch 4 (not increasing)"
        );
    }
}
