//! Artifacts: what each paper section regenerates. An artifact is one table, figure or
//! set of text numbers of the paper (keyed by its LaTeX label), holding the regenerated
//! values under the result keys `<label>/<row>/<column>` used by `data/published/`, the
//! rows for its CSV export, its figure data, and written notes (for instance why a value
//! deviates from the printed one). Artifacts never contain published numbers: the
//! comparison with `data/published/` is made afterwards, in `crate::report::compare`.

use serde::{Deserialize, Serialize};

/// The paper's sections, in order (also the `--only` names of the report).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Section {
    OrbitalMotion,
    Rotation,
    Validations,
    Discussion,
    Appendix,
    Supplemental,
}

impl Section {
    pub const ALL: [Section; 6] = [
        Section::OrbitalMotion,
        Section::Rotation,
        Section::Validations,
        Section::Discussion,
        Section::Appendix,
        Section::Supplemental,
    ];
    /// Name used on the command line and in file names.
    pub fn slug(self) -> &'static str {
        match self {
            Section::OrbitalMotion => "orbital-motion",
            Section::Rotation => "rotation",
            Section::Validations => "validations",
            Section::Discussion => "discussion",
            Section::Appendix => "appendix",
            Section::Supplemental => "supplemental",
        }
    }
    /// Heading as in the paper.
    pub fn title(self) -> &'static str {
        match self {
            Section::OrbitalMotion => "2. An analysis of the orbital motion",
            Section::Rotation => "3. The rotation",
            Section::Validations => "3.5 Analytical validations",
            Section::Discussion => "4. Discussion",
            Section::Appendix => "Appendices A–C",
            Section::Supplemental => "Supplemental material",
        }
    }
    /// Parses a slug.
    pub fn from_slug(s: &str) -> Option<Section> {
        Section::ALL.into_iter().find(|x| x.slug() == s)
    }
}

/// One regenerated number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegeneratedValue {
    /// `<label>/<row>/<column>` (same key as the published value it answers).
    pub key: String,
    pub value: f64,
    /// Unit of `value` (same vocabulary as `data/published/`: km, deg, arcmin, arcsec,
    /// rad, rad/y, y^-1, d, y, m, 1, 1e-3, month, ...).
    pub unit: String,
    /// Written explanation of a deviation from the printed value, with the largest deviation
    /// it accounts for: a deviation beyond that range is unexplained.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explanation: Option<Explanation>,
}

/// Why a regenerated value may differ from the printed one, and by how much at most.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Explanation {
    /// The cause, in words (with the numbers it rests on).
    pub text: String,
    /// The largest relative deviation |x − p| / |p| this cause accounts for.
    pub covers_rel: f64,
}

impl RegeneratedValue {
    pub fn new(key: impl Into<String>, value: f64, unit: impl Into<String>) -> Self {
        RegeneratedValue {
            key: key.into(),
            value,
            unit: unit.into(),
            explanation: None,
        }
    }
    /// Attaches the cause of a deviation from the printed value and the largest relative
    /// deviation it accounts for (`covers_rel`, e.g. 0.01 for "up to 1 %"); the comparison
    /// counts a larger deviation as unexplained.
    pub fn because(mut self, covers_rel: f64, reason: impl Into<String>) -> Self {
        self.explanation = Some(Explanation {
            text: reason.into(),
            covers_rel,
        });
        self
    }
}

/// A value the artifact cannot give yet, with the reason (e.g. the computation it waits for).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissingValue {
    /// A key, or a key prefix such as `tab:freqlib/` for a whole table.
    pub key_prefix: String,
    pub reason: String,
}

/// A line series of a figure panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Draw as points instead of a line.
    #[serde(default)]
    pub points: bool,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// Data of a figure (rendering is the report's business).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    pub panels: Vec<Panel>,
    /// Panels per row in the rendered figure.
    pub columns: usize,
}

/// A regenerated table in row form, for CSV export and display.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRows {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// One table, figure or group of text numbers of the paper, regenerated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Artifact {
    /// LaTeX label (`tab:propmod`, `fig:cs`) or `text:<topic>`.
    pub label: String,
    pub title: String,
    pub section: Section,
    pub values: Vec<RegeneratedValue>,
    #[serde(default)]
    pub missing: Vec<MissingValue>,
    /// Printed values that the paper quotes from other works (observations, literature fits)
    /// rather than computes: shown beside our results, never regenerated. The reason names the
    /// source.
    #[serde(default)]
    pub quoted: Vec<MissingValue>,
    /// Key prefixes of regenerated values that go beyond the paper (no published counterpart:
    /// a Floquet column, full-model points of a figure): kept in the golden snapshot.
    #[serde(default)]
    pub beyond_paper: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<TableRows>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub figure: Option<Figure>,
    /// Notes shown with the artifact (method, conventions found, caveats).
    #[serde(default)]
    pub notes: Vec<String>,
}

impl Artifact {
    pub fn new(label: impl Into<String>, title: impl Into<String>, section: Section) -> Self {
        Artifact {
            label: label.into(),
            title: title.into(),
            section,
            values: vec![],
            missing: vec![],
            quoted: vec![],
            beyond_paper: vec![],
            table: None,
            figure: None,
            notes: vec![],
        }
    }
    /// Adds a regenerated value.
    pub fn push(&mut self, value: RegeneratedValue) -> &mut Self {
        self.values.push(value);
        self
    }
    /// Declares values not produced yet.
    pub fn owe(&mut self, key_prefix: impl Into<String>, reason: impl Into<String>) -> &mut Self {
        self.missing.push(MissingValue {
            key_prefix: key_prefix.into(),
            reason: reason.into(),
        });
        self
    }
    /// Declares printed values quoted by the paper from another work (`source` names it):
    /// they are compared with nothing and counted apart (status `quoted`).
    pub fn quote(&mut self, key_prefix: impl Into<String>, source: impl Into<String>) -> &mut Self {
        self.quoted.push(MissingValue {
            key_prefix: key_prefix.into(),
            reason: source.into(),
        });
        self
    }
    /// Declares the values under `key_prefix` as going beyond the paper (nothing printed to
    /// compare them with).
    pub fn beyond_paper(&mut self, key_prefix: impl Into<String>) -> &mut Self {
        self.beyond_paper.push(key_prefix.into());
        self
    }
    /// Adds a note.
    pub fn note(&mut self, text: impl Into<String>) -> &mut Self {
        self.notes.push(text.into());
        self
    }
}
